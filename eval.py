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
    p.add_argument("--speed-kmh", type=float, nargs="+", required=True, metavar="V", help="flight speeds, km/h")
    p.add_argument("--episodes", type=int, default=4, help="episodes per policy and speed (default 4)")
    p.add_argument("--seed", type=int, default=0, help="seed of the first episode (default 0)")
    p.add_argument("--policies", nargs="+", default=["hinged", "sector"], metavar="NAME", help="policies to compare")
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
    if args.episodes < 1:
        p.error("--episodes must be >= 1")
    if args.warmup_revs < 0 or args.warmup_revs >= args.episode_revs:
        p.error(f"--warmup-revs must be within [0, --episode-revs) = [0, {args.episode_revs})")

    from agents.evaluate import evaluate, summarize
    from rotor_env.config import ConfigError
    from rotor_env.io_utils import atomic_write_json, atomic_write_text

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
    if args.json:
        j = Path(args.json)
        atomic_write_json(j, result)
        atomic_write_text(j.with_suffix(".md"), md)
        atomic_write_text(j.with_suffix(".csv"), csv_text(rows))
    if args.plots:
        for f in comparison_plots(records, Path(args.plots)):
            print(f"wrote {f}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
