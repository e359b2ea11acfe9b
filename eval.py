#!/usr/bin/env python
"""Evaluate lock policies against the paper's half-disk sector law on identical seeded conditions.

    python eval.py --preset mi8_v1 --speed-kmh 330 360 --episodes 4 --seed 1 --policies sector ppo --json r.json

NAME is ``hinged``, ``rigid``, ``sector`` (seed 000's law with the preset's data), ``advancing`` (locked on
ψ 0-180°), ``optimized`` (the CMA-ES-tuned sector law shipped for the preset), ``ppo`` (the shipped
pretrained policy for the preset) or ``ppo:PATH`` (a run folder of train.py, or a model .zip with its
vecnormalize.pkl beside it). Every policy flies the same episodes (seed + k, k = 0..episodes-1); the first
``--warmup-revs`` revolutions of each are flown but not scored. ``--json`` also writes a markdown table and
a CSV beside it; ``--plots`` writes the seed 000 figs. 8-9, 12, 15 and fig. 6 analogues per speed.
SB3 model files are pickles: load only trusted ones.

RotorSLES-v1 (``--env-id RotorSLES-v1``, or the disturbance tasks RotorSLESTurbulence-v1 and
RotorSLESManoeuvre-v1, each with its own splits): every policy flies the conditions of ``--split`` (the shipped train,
validation or test set of ``--difficulty``; the first N with ``--episodes N``) or of ``--conditions FILE`` (a JSON
list of conditions in the schema of rotor_env.envs.v1.conditions), each with every seed of ``--seeds``. Scored in
the env's fixed window (the last 12 of 24 revolutions): ``reward_mean`` / ``reward_ci95`` are the steady-state
figures, ``transient_cost_mean`` the first 12 revolutions'; rows per policy and condition, and per policy over all
conditions (``"condition": "all"``, with the paired difference against the sector law). A condition fixes the
episode but for the sensor noise, which the seed draws: a fixed law (which reads only the azimuth) flies the same
episode for every seed, so its intervals come from the conditions. The test split is for reporting only. On v1,
NAME also takes the laws tuned on the task's train split (``best_sector``, ``scheduled``, ``fourier``: their files
in agents/policies/<preset>/v1 for the task and ``--difficulty``), ``random``, ``ppo`` (the shipped v1 agent of the
task and difficulty, agents.ship_v1) and ``ppo:PATH`` (a v1 run folder: its best checkpoint; docs/agents_v1.md).

    python eval.py --env-id RotorSLES-v1 --split test --episodes 8 --policies hinged sector --json r.json
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))   # agents/ beside this script

from agents.reporting import comparison_plots, csv_text, markdown_table, policy_factory  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Evaluate lock policies against the paper's half-disk sector law.",
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("--preset", default="mi8_v1", help="preset (default mi8_v1)")
    p.add_argument("--env-id", default=None, metavar="ID",
                   help="evaluate on this env id (RotorSLES-v1, RotorSLESTurbulence-v1, RotorSLESManoeuvre-v1); "
                        "without it, RotorSLES-v0 at --speed-kmh as before")
    p.add_argument("--difficulty", choices=("easy", "medium", "hard"), default="medium",
                   help="v1: the difficulty whose split is flown (default medium)")
    p.add_argument("--split", choices=("train", "validation", "test"), default=None,
                   help="v1: fly every condition of this shipped split (the first N with --episodes N)")
    p.add_argument("--conditions", default=None, metavar="FILE",
                   help="v1: fly the conditions of this JSON file (a list of condition dicts)")
    p.add_argument("--seeds", type=int, nargs="+", default=[0], metavar="S",
                   help="v1: seeds of the repeated episodes per condition (default 0)")
    p.add_argument("--speed-kmh", type=float, nargs="+", default=None, metavar="V",
                   help="v0: flight speeds, km/h (required without --env-id; exclusive with --split/--conditions)")
    p.add_argument("--episodes", type=int, default=None,
                   help="v0: episodes per policy and speed (default 4); v1: the first N conditions of the split")
    p.add_argument("--seed", type=int, default=0, help="seed of the first episode (default 0)")
    p.add_argument("--policies", nargs="+", default=["hinged", "sector"], metavar="NAME",
                   help="policies to compare: hinged, rigid, sector (the paper's), advancing, optimized (v0's CMA-ES "
                        "law), ppo, ppo:PATH; v1 also best_sector, scheduled, fourier (tuned on the task's train "
                        "split: agents.tune_v1) and random")
    p.add_argument("--lock-model", choices=("spring", "hydraulic"), default=None, help="lock model (default preset's)")
    p.add_argument("--episode-revs", type=int, default=12, help="revolutions per episode (default 12)")
    p.add_argument("--warmup-revs", type=int, default=6,
                   help="unscored revolutions at the start of each episode (default 6: the pilot re-trims and the "
                        "sector law fades in within them)")
    p.add_argument("--json", default=None, metavar="FILE", help="write the results JSON (+ .md and .csv beside it)")
    p.add_argument("--plots", default=None, metavar="DIR", help="write comparison plots (PNG) into DIR")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.add_argument("--trained-without-normalization", action="store_true",
                   help="accept a ppo:PATH model with no VecNormalize statistics beside it (only if it was trained "
                        "without observation normalisation; otherwise eval.py refuses it)")
    args = p.parse_args(argv)
    if args.speed_kmh is not None and (args.split or args.conditions):
        p.error("--speed-kmh is exclusive with --split and --conditions")
    if args.split and args.conditions:
        p.error("--split and --conditions are exclusive")
    if args.episodes is not None and args.episodes < 1:
        p.error("--episodes must be >= 1")
    if args.env_id is not None:
        return _main_v1(p, args)
    if args.speed_kmh is None:
        p.error("--speed-kmh is required without --env-id")
    if args.split or args.conditions:
        p.error("--split and --conditions need --env-id (RotorSLES-v1)")
    args.episodes = 4 if args.episodes is None else args.episodes
    if args.warmup_revs < 0 or args.warmup_revs >= args.episode_revs:
        p.error(f"--warmup-revs must be within [0, --episode-revs) = [0, {args.episode_revs})")

    from agents.evaluate import evaluate, summarize
    from rotor_env.config import ConfigError

    env_kwargs = {"preset": args.preset, "episode_revs": args.episode_revs}
    if args.lock_model:
        env_kwargs["lock_model"] = args.lock_model
    try:
        factories = {name: policy_factory(name, args.preset,
                                          trained_without_normalization=args.trained_without_normalization)
                     for name in args.policies}
    except ValueError as exc:
        print(f"eval.py: error: {exc}", file=sys.stderr)
        return 2
    progress = None if args.quiet else (lambda msg: print(f"[eval] {msg}", file=sys.stderr, flush=True))
    try:
        records = evaluate(factories, env_kwargs=env_kwargs, speeds_kmh=args.speed_kmh, episodes=args.episodes,
                           seed=args.seed, warmup_revs=args.warmup_revs, progress=progress,
                           render=bool(args.plots))
    except ConfigError as exc:
        print(f"eval.py: error: {exc}", file=sys.stderr)
        return 2
    rows = summarize(records)
    result = {"preset": args.preset, "lock_model": args.lock_model or "preset default", "episodes": args.episodes,
              "seed": args.seed, "warmup_revs": args.warmup_revs, "episode_revs": args.episode_revs,
              "results": rows}
    md = markdown_table(rows)
    print(md)
    _write(args.json, result, md, csv_text(rows))
    if args.plots:
        for f in comparison_plots(records, Path(args.plots)):
            print(f"wrote {f}", file=sys.stderr)
    return 0


def _main_v1(p: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    import json

    from agents.evaluate_v1 import evaluate_v1, markdown_table_v1, summarize_v1
    from agents.tune_v1 import task_of, v1_policy_factory
    from rotor_env.config import ConfigError
    from rotor_env.envs.v1.conditions import load_split

    if args.speed_kmh is not None:
        p.error("--speed-kmh is for RotorSLES-v0: with --env-id give --split or --conditions")
    if not (args.split or args.conditions):
        p.error("--env-id needs --split or --conditions")
    try:
        if args.conditions:
            try:
                conds = json.loads(Path(args.conditions).read_text())
            except (OSError, ValueError) as exc:
                raise ConfigError(f"--conditions {args.conditions!r}: {exc}") from None
            if isinstance(conds, dict) and "conditions" in conds:
                conds = conds["conditions"]
            if not isinstance(conds, list) or not conds:
                raise ConfigError(f"--conditions {args.conditions!r} must hold a non-empty JSON list of conditions")
        else:
            conds = load_split(args.preset, task_of(args.env_id), args.difficulty, args.split)
        if args.episodes is not None:
            conds = conds[:args.episodes]
        env_kwargs = {"preset": args.preset, "difficulty": args.difficulty}
        if args.lock_model:
            env_kwargs["lock_model"] = args.lock_model
        task = task_of(args.env_id)
        factories = {name: v1_policy_factory(name, args.preset, task, args.difficulty,
                                             trained_without_normalization=args.trained_without_normalization)
                     for name in args.policies}
        progress = None if args.quiet else (lambda msg: print(f"[eval] {msg}", file=sys.stderr, flush=True))
        records = evaluate_v1(factories, env_id=args.env_id, env_kwargs=env_kwargs, conditions=conds,
                              seeds=args.seeds, progress=progress)
    except (ConfigError, ValueError) as exc:
        print(f"eval.py: error: {exc}", file=sys.stderr)
        return 2
    rows = summarize_v1(records)
    result = {"env_id": args.env_id, "preset": args.preset, "difficulty": args.difficulty,
              "split": args.split, "conditions_file": args.conditions, "seeds": list(args.seeds),
              "lock_model": args.lock_model or "preset default",
              "scoring": "steady state: mean unweighted reward per step over the last 12 of 24 revolutions "
                         "(the manoeuvre task: its manoeuvre window, the same revolutions, which hold every "
                         "manoeuvre from its start to its end); transient cost: minus the mean over the first 12",
              "results": rows}
    md = markdown_table_v1(rows)
    print(md)
    _write(args.json, result, md, None)
    return 0


def _write(path: str | None, result: dict, md: str, csv: str | None) -> None:
    """The results JSON at ``path`` and the markdown (and CSV) beside it, each written atomically."""
    if not path:
        return
    from rotor_env.io_utils import atomic_write_json, atomic_write_text
    j = Path(path)
    atomic_write_json(j, result)
    atomic_write_text(j.with_suffix(".md"), md)
    if csv is not None:
        atomic_write_text(j.with_suffix(".csv"), csv)


if __name__ == "__main__":
    sys.exit(main())
