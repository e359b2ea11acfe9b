"""Seed and hyper-parameter sweeps on Ray Tune (train.py --sweep FILE).

The sweep file is TOML: a ``[grid]`` table of ``"section.key" = [values…]`` (every combination is a trial,
Ray Tune's grid search) and an optional ``[set]`` table of fixed ``"section.key" = value`` overrides. A
trial trains one seed (``train.seed`` in the grid, default the config's first seed) with
agents.training.train_one, or agents.training_v1.train_one_v1 for a RotorSLES-v1 config (agents/configs/
ppo_v1.toml: each trial's ``best_mean_reward`` is then its best mean window score on the validation split, the
sweep's selection metric; the test split is never flown). Locally by default (``ray.init()`` on this machine); on
a cluster with ``--ray-address``. ``python -m agents.sweep SWEEP_FILE OUT_DIR`` tabulates a finished v1 sweep by its
trials' validation curves (docs/agents_v1.md's sweep tables).
"""

from __future__ import annotations

import itertools
import sys
import tomllib
from pathlib import Path
from typing import Any

from .training import check_config, read_config, train_one
from .training_v1 import check_config_v1, is_v1_config, train_one_v1


def load_any_config(path: str | Path | None, overrides: list[str]) -> tuple[dict[str, Any], Any]:
    """(checked config, its one-seed training function): v0's or v1's by the config's [env].env_id."""
    cfg = read_config(path, overrides)
    if is_v1_config(cfg):
        return check_config_v1(cfg), train_one_v1
    return check_config(cfg), train_one


def _toml_value(v: Any) -> str:
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(v)


def read_sweep(path: str | Path) -> tuple[list[dict[str, Any]], list[str]]:
    """(grid points, fixed overrides) of a sweep file; each grid point maps "section.key" to a value."""
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"sweep file {str(p)!r} does not exist")
    data = tomllib.loads(p.read_text())
    unknown = sorted(set(data) - {"grid", "set"})
    if unknown:
        raise ValueError(f"sweep file {p.name}: unknown table(s) {unknown}; allowed: 'grid', 'set'")
    grid = data.get("grid", {})
    for k, v in grid.items():
        if "." not in k or not isinstance(v, list) or not v:
            raise ValueError(f"sweep file {p.name}: grid entry {k!r} must be \"section.key\" = [values…]")
    keys = sorted(grid)
    points = [dict(zip(keys, combo, strict=True)) for combo in itertools.product(*(grid[k] for k in keys))]
    fixed = [f"{k}={_toml_value(v)}" for k, v in data.get("set", {}).items()]
    return points or [{}], fixed


def trial_name(point: dict[str, Any]) -> str:
    """A grid point's folder under the sweep's --out (``key-value`` of each entry, sorted by key)."""
    return "_".join(f"{k.split('.')[-1]}-{v}" for k, v in sorted(point.items())) or "base"


def table(sweep_file: str | Path, out_dir: str | Path) -> str:
    """A markdown table of a finished v1 sweep: each trial's validation curve (the mean window score on the
    validation conditions at each evaluation, agents.curves.load_curve), its best, and its gain over the base law
    (the curve's entry at step 0), best trial first. Trials without a finished run are listed as missing."""
    from .curves import load_curve

    points, _ = read_sweep(sweep_file)
    keys = sorted({k for p in points for k in p})
    rows, missing = [], []
    for p in points:
        runs = sorted(Path(out_dir).glob(f"{trial_name(p)}/seed_*"))
        if not runs or not (runs[0] / "summary.json").is_file() or not (runs[0] / "eval" / "evaluations.npz").is_file():
            missing.append(trial_name(p))
            continue
        steps, mean, base = load_curve(runs[0])
        rows.append((float(mean.max()), p, steps, mean, base, runs[0].name))
    if not rows:
        raise ValueError(f"{out_dir}: none of the {len(points)} trials of {Path(sweep_file).name} has a finished run")
    rows.sort(key=lambda r: -r[0])
    grid = rows[0][2]
    head = [k.split(".")[-1] for k in keys] + ["seed"] + [f"{x / 1e6:.2f} M" for x in grid] + ["best", "best − base"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for best, p, steps, mean, base, seed in rows:
        at = dict(zip(steps.tolist(), mean.tolist(), strict=True))
        cells = [str(p.get(k, "")) for k in keys] + [seed.split("_")[-1]]
        cells += [f"{at[x]:.4f}" if x in at else "" for x in grid] + [f"{best:.4f}", f"{best - base:+.4f}"]
        out.append("| " + " | ".join(cells) + " |")
    if missing:
        out.append(f"\nNot finished: {', '.join(missing)}")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    import argparse

    ap = argparse.ArgumentParser(description="Tabulate a finished v1 sweep's trials by their validation curves "
                                             "(train.py --sweep runs them).")
    ap.add_argument("sweep_file", help="the sweep's TOML file, e.g. agents/configs/sweep_v1.toml")
    ap.add_argument("out_dir", help="the folder given to train.py --sweep --out")
    a = ap.parse_args(argv)
    try:
        print(table(a.sweep_file, a.out_dir))
    except ValueError as exc:
        print(f"agents.sweep: error: {exc}", file=sys.stderr)
        return 2
    return 0


def run_sweep(sweep_file: str | Path, *, config_path: str | Path | None, overrides: list[str], out_dir: str | Path,
              ray_address: str | None = None, cpus_per_trial: float = 1.0) -> list[dict[str, Any]]:
    """Run every grid point as a Ray Tune trial; returns each trial's summary."""
    import ray
    from ray import tune

    points, fixed = read_sweep(sweep_file)
    base = list(overrides) + fixed
    load_any_config(config_path, base)                   # fail early on a bad config
    out_dir = Path(out_dir).resolve()
    config_path = str(Path(config_path).resolve()) if config_path else None

    def trial(point: dict[str, Any]) -> dict[str, Any]:
        p = dict(point["point"])
        seed = int(p.pop("train.seed", -1))
        cfg, train_fn = load_any_config(config_path, base + [f"{k}={_toml_value(v)}" for k, v in p.items()])
        if seed < 0:
            seed = int(cfg["train"]["seeds"][0])
        name = trial_name(point["point"])
        run_dir = out_dir / name / f"seed_{seed}" if train_fn is train_one_v1 else out_dir / name
        summary = train_fn(cfg, run_dir, seed, progress_bar=False)
        best = summary["best_mean_reward"]          # None (strict JSON) until an evaluation ran: worst for Tune
        return {"best_mean_reward": float("-inf") if best is None else best, "seed": seed,
                "run_dir": str(run_dir)}

    ray.init(address=ray_address, include_dashboard=False, ignore_reinit_error=True, log_to_driver=False,
             **({} if ray_address else {"num_cpus": None}))
    try:
        tuner = tune.Tuner(tune.with_resources(trial, {"cpu": cpus_per_trial}),
                           param_space={"point": tune.grid_search(points)},
                           run_config=tune.RunConfig(storage_path=str(out_dir / "ray"), name="sweep", verbose=0))
        results = tuner.fit()
        rows = []
        for r in results:
            if r.error:
                raise RuntimeError(f"a sweep trial failed: {r.error}")
            rows.append({"point": r.config["point"], **r.metrics})
        return rows
    finally:
        ray.shutdown()


if __name__ == "__main__":
    raise SystemExit(main())
