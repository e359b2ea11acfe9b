#!/usr/bin/env python
"""PPO training of flapping-hinge lock schedules on RotorSLES-v0 and the RotorSLES-v1 tasks (stable-baselines3).

    python train.py                                   # the default config, seed 0 (agents/configs/ppo.toml)
    python train.py --config agents/configs/ppo_v1.toml --seeds 0 1 --out runs/v1   # RotorSLES-v1, revolution level
    python train.py --seeds 0 1 2 --total-timesteps 50000 --out runs/ppo
    python train.py --set ppo.learning_rate=1e-4 --set train.policy='"mlp"'
    python train.py --resume --out runs/ppo           # continue an interrupted run from its last checkpoint
    python train.py --sweep sweep.toml                # seeds x hyper-parameters on Ray Tune (local)

Each seed writes OUT/seed_N/: checkpoints/ (model + VecNormalize statistics), eval/evaluations.npz (the
validation history: the same validation episodes at every evaluation, the final policy included), best/ (the
best validated model with its statistics and best.json), final/model.zip + final/vecnormalize.pkl, tb/
(TensorBoard), summary.json (written last). Every file is written atomically: a run killed at any moment
resumes with --resume from its newest intact checkpoint, its history and best model as of that checkpoint.
SB3 model files are pickles: load only trusted ones.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from pathlib import Path


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description="PPO training of lock schedules on RotorSLES-v0 and v1 (SB3).",
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("--config", default=None, help="TOML config (default agents/configs/ppo.toml)")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="override a config entry (value parsed as TOML); repeatable")
    p.add_argument("--seeds", type=int, nargs="+", default=None, help="training seeds (default: the config's)")
    p.add_argument("--total-timesteps", type=int, default=None, help="env steps per seed (default: the config's)")
    p.add_argument("--out", default="runs/ppo", help="output folder (default runs/ppo)")
    p.add_argument("--resume", action="store_true", help="continue each seed from its newest checkpoint")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--sweep", default=None, metavar="FILE", help="run a Ray Tune sweep described by FILE (TOML)")
    p.add_argument("--ray-address", default=None, help="Ray cluster address for --sweep (default: local)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from agents.training import check_config, read_config, train_one
    from agents.training_v1 import check_config_v1, is_v1_config, train_one_v1

    overrides = list(args.set)
    if args.total_timesteps is not None:
        overrides.append(f"train.total_timesteps={args.total_timesteps}")
    try:
        cfg = read_config(args.config, overrides)
        v1 = is_v1_config(cfg)                 # [env].env_id: a RotorSLES-v1 task (agents/configs/ppo_v1.toml)
        cfg = check_config_v1(cfg) if v1 else check_config(cfg)
    except ValueError as exc:
        print(f"train.py: error: {exc}", file=sys.stderr)
        return 2
    out = Path(args.out)
    if args.resume and not out.is_dir():
        # used to start a fresh run silently (reliability issue, item 7): a typo in --out must not cost a run
        print(f"train.py: error: --resume: there is no run folder {str(out)!r} to resume (drop --resume to start "
              "a new run there)", file=sys.stderr)
        return 2
    if args.sweep:
        from agents.sweep import run_sweep

        rows = run_sweep(args.sweep, config_path=args.config, overrides=overrides, out_dir=out,
                         ray_address=args.ray_address)
        print(json.dumps(rows, indent=2, default=str))
        return 0
    seeds = args.seeds if args.seeds is not None else list(cfg["train"]["seeds"])
    for s in seeds:
        print(f"training seed {s} -> {out / f'seed_{s}'}", flush=True)
        try:
            kw = {"command": "python train.py " + shlex.join(sys.argv[1:] if argv is None else argv)} if v1 else {}
            summary = (train_one_v1 if v1 else train_one)(cfg, out / f"seed_{s}", s, resume=args.resume,
                                                         progress_bar=False if args.no_progress else None, **kw)
        except ValueError as exc:                     # a config the env refuses, a run trained on another env
            print(f"train.py: error: {exc}", file=sys.stderr)
            return 2
        best = summary["best_mean_reward"]
        if v1:
            print(f"seed {s}: {summary['env_steps']} env steps in {summary['wall_time_s']:.0f} s, best validation "
                  f"score {'(no evaluation yet)' if best is None else f'{best:.4f}'} at decision "
                  f"{summary['best_timesteps']} (the base law {summary['env']['base_law_name']}: "
                  f"{summary['base_law_validation_score']:.4f})", flush=True)
            continue
        print(f"seed {s}: {summary['total_timesteps']} steps in {summary['wall_time_s']:.0f} s, best validation "
              f"reward {'(no evaluation yet)' if best is None else f'{best:.3f}'}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
