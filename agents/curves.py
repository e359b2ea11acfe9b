"""Learning curves of v1 runs with confidence bands (issue "learned agents", item 1): the validation history of every
seed (``eval/evaluations.npz``: the mean window score on the validation conditions at each evaluation, agents.
training_v1), against env steps, as the mean over seeds with a percentile-bootstrap 95 % band over seeds, beside the
base law's validation score (every run's entry at step 0).

    python -m agents.curves runs/v1/level_ppo/seed_* --label "PPO" --out docs/figures/curves_level.png

Only the validation split is read: the curves select and compare training set-ups, never report a result.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np


def load_curve(run: Path) -> tuple[np.ndarray, np.ndarray, float]:
    """(env steps, mean validation score per evaluation, the base law's validation score) of one run."""
    run = Path(run)
    with np.load(run / "eval" / "evaluations.npz") as h:
        t, r = h["timesteps"], h["results"]
    steps = 36
    s = run / "summary.json"
    if s.is_file():
        steps = int(json.loads(s.read_text()).get("steps_per_decision", 36))
    base = float(r[0].mean()) if len(t) and t[0] == 0 else float("nan")
    return t.astype(np.int64) * steps, r.mean(axis=1), base


def band(runs: Sequence[Path], n_boot: int = 2000, seed: int = 0) -> dict[str, Any]:
    """The seeds' curves on their common evaluation grid (the shortest run's): mean, 2.5 and 97.5 percentiles of
    the bootstrap mean over seeds, and the base law's score."""
    return band_of([load_curve(r) for r in runs], n_boot, seed)


def band_of(curves: Sequence[tuple[np.ndarray, np.ndarray, float]], n_boot: int = 2000, seed: int = 0
            ) -> dict[str, Any]:
    """:func:`band` of curves already read: (env steps, mean validation score per evaluation, base score) each."""
    curves = [(np.asarray(c[0]), np.asarray(c[1], dtype=float), float(c[2])) for c in curves]
    if not curves:
        raise ValueError("no runs given")
    n = min(len(c[0]) for c in curves)
    x = curves[0][0][:n]
    for c in curves:
        if not np.array_equal(c[0][:n], x):
            raise ValueError("the runs evaluate on different grids (eval_freq, n_envs or n_steps differ)")
    y = np.stack([c[1][:n] for c in curves])                  # (seeds, evals)
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, len(y), (n_boot, len(y)))
    boot = y[idx].mean(axis=1)                                 # (n_boot, evals)
    return {"env_steps": x, "mean": y.mean(axis=0), "low": np.percentile(boot, 2.5, axis=0),
            "high": np.percentile(boot, 97.5, axis=0), "base": float(np.nanmean([c[2] for c in curves])),
            "seeds": len(y)}


def plot(groups: dict[str, Sequence[Path]], out: Path, title: str = "") -> Path:
    """The bands of ``groups`` ({label: run folders}) in one PNG."""
    return plot_bands({label: band(runs) for label, runs in groups.items()}, out, title)


def plot_bands(bands: dict[str, dict[str, Any]], out: Path, title: str = "", ylabel: str = "") -> Path:
    """Each band of ``bands`` ({label: :func:`band_of`'s result}) against env steps, with the base law's score."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rotor_env.io_utils import atomic_savefig

    fig, ax = plt.subplots(figsize=(7, 4))
    base = None
    for label, b in bands.items():
        ax.plot(b["env_steps"] / 1e6, b["mean"], label=f"{label} ({b['seeds']} seeds)")
        ax.fill_between(b["env_steps"] / 1e6, b["low"], b["high"], alpha=0.25)
        base = b["base"]
    if base is not None:
        ax.axhline(base, color="k", ls="--", lw=1, label="base law (step 0)")
    ax.set_xlabel("env steps (millions)")
    ax.set_ylabel(ylabel or "validation window score per step")
    ax.set_title(title or "learning curves on the validation split (95 % bootstrap band over seeds)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic_savefig(fig, out, dpi=110)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="run folders (OUT/seed_N of train.py)")
    ap.add_argument("--label", default="agent")
    ap.add_argument("--out", required=True, help="the PNG")
    a = ap.parse_args(argv)
    print(plot({a.label: [Path(r) for r in a.runs]}, Path(a.out)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
