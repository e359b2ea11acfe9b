"""The optimised fixed sector law: a parametrised sector law tuned with CMA-ES on training conditions.

    python -m agents.optimize --preset mi8_v1                         # speeds 300 330 360, budget 60
    python -m agents.optimize --preset mi8_v2 --speeds-kmh 300 330 360 400 --budget 60

Search space (agents.laws.SectorParams): the sector's start edge ``start_deg`` in [0, 360), its width
(``end_deg = start_deg + width``, width in [10, 360]), ``ramp_width_deg`` in [0, 90] and ``level`` (fraction
of C_max) in [0, 1]; ``fade_in_revs`` stays the preset's. CMA-ES (the ``cma`` package) searches the four
numbers scaled to [0, 1] with its own box handling; the start point is the paper's half-disk law.

Objective (maximised): the env's mean scored reward per step, through agents.evaluate (the code every
policy is evaluated with), over ``--episodes`` seeded episodes at each of ``--speeds-kmh``, each episode's
first ``--warmup-revs`` revolutions flown but not scored. The training conditions use episode seeds
``--seed`` + k (default 1000 + k), disjoint from the evaluation seeds of docs/results_v0.md (1 + k), so the
law is scored on conditions it was not tuned on. One law serves every speed (no speed schedule).

Writes ``agents/policies/<preset>/optimized_sector.toml`` (``--out``): a ``[params]`` table with the keys of
SectorParams (read by ``eval.py --policies optimized``) and an ``[optimizer]`` table with the command, the
budget, the wall time and the objective values of the result and of the start point.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from .laws import SectorLaw, SectorParams

ROOT = Path(__file__).resolve().parents[1]
# (name, low, high) of the searched coordinates; x in [0, 1] maps linearly onto [low, high]
SPACE = (("start_deg", 0.0, 359.0), ("width_deg", 10.0, 360.0), ("ramp_width_deg", 0.0, 90.0),
         ("level", 0.0, 1.0))
OBJECTIVE = "mean scored reward per step (env reward, after the warm-up) over the training episodes and speeds"


def params_from_unit(x: Sequence[float], fade_in_revs: float) -> SectorParams:
    """SectorParams from the unit-cube coordinates (clipped into the box)."""
    v = {n: lo + float(np.clip(xi, 0.0, 1.0)) * (hi - lo) for (n, lo, hi), xi in zip(SPACE, x, strict=True)}
    start = v["start_deg"]
    return SectorParams(start_deg=start, end_deg=start + v["width_deg"], ramp_width_deg=v["ramp_width_deg"],
                        level=v["level"], fade_in_revs=fade_in_revs)


def unit_from_params(p: SectorParams) -> np.ndarray:
    v = {"start_deg": p.start_deg, "width_deg": p.end_deg - p.start_deg, "ramp_width_deg": p.ramp_width_deg,
         "level": p.level}
    return np.array([(v[n] - lo) / (hi - lo) for n, lo, hi in SPACE])


class Objective:
    """Mean scored reward per step of a sector law on fixed seeded training conditions (deterministic)."""

    def __init__(self, preset: str, speeds_kmh: Sequence[float], *, episodes: int = 2, seed: int = 1000,
                 warmup_revs: int = 6, episode_revs: int = 12, lock_model: str | None = None) -> None:
        import gymnasium as gym

        from .base import PolicyContext

        self.speeds = [float(v) for v in speeds_kmh]
        self.episodes, self.seed, self.warmup_revs = int(episodes), int(seed), int(warmup_revs)
        kw: dict[str, Any] = {"preset": preset, "episode_revs": int(episode_revs),
                              "speed_range_kmh": (min(self.speeds), max(self.speeds))}
        if lock_model:
            kw["lock_model"] = lock_model
        self.env = gym.make("rotor_env:RotorSLES-v0", **kw)
        self.ctx = PolicyContext.from_env(self.env)
        self.n_calls = 0

    def __call__(self, params: SectorParams) -> float:
        from .evaluate import run_episode

        law = SectorLaw(params, name="optimized").bind(self.ctx)
        rewards = [run_episode(self.env, law, seed=self.seed + k, speed_kmh=v, warmup_revs=self.warmup_revs)
                   .reward_per_step for v in self.speeds for k in range(self.episodes)]
        self.n_calls += 1
        return float(np.mean(rewards))

    def close(self) -> None:
        self.env.close()


def optimize(objective: Objective, start: SectorParams, *, budget: int = 60, sigma0: float = 0.25,
             popsize: int | None = None, seed: int = 1, verbose: bool = False) -> dict[str, Any]:
    """CMA-ES on the unit cube from ``start``; at most ``budget`` objective evaluations (the start point's
    included). Returns the best law found (never worse than ``start`` on the objective) and the history."""
    import cma

    if budget < 2:
        raise ValueError(f"budget = {budget!r} must be >= 2 (the start point and one candidate)")
    t0 = time.perf_counter()
    x0 = np.clip(unit_from_params(start), 0.0, 1.0)
    f_start = objective(start)
    history = [{"x": x0.tolist(), "reward": f_start}]
    best = (f_start, start)
    opts: dict[str, Any] = {"bounds": [0.0, 1.0], "seed": int(seed), "maxfevals": int(budget) - 1,
                            "verbose": -9}
    if popsize:
        opts["popsize"] = int(popsize)
    es = cma.CMAEvolutionStrategy(x0.tolist(), sigma0, opts)
    n = 1
    while not es.stop() and n < budget:
        xs = es.ask()
        xs = xs[: budget - n]
        fs = []
        for x in xs:
            p = params_from_unit(x, start.fade_in_revs)
            f = objective(p)
            n += 1
            fs.append(-f)                                   # cma minimises
            history.append({"x": np.clip(x, 0, 1).tolist(), "reward": f})
            if f > best[0]:
                best = (f, p)
        if len(xs) < es.popsize:                            # budget cut the last generation short
            break
        es.tell(xs, fs)
        if verbose:
            print(f"[optimize] {n} evaluations: best reward/step {best[0]:.4f} "
                  f"({_fmt(best[1])})", file=sys.stderr, flush=True)
    return {"params": best[1], "objective_value": best[0], "start_objective_value": f_start,
            "evaluations": n, "wall_time_s": time.perf_counter() - t0, "history": history,
            "popsize": int(es.popsize), "sigma0": float(sigma0), "cma_seed": int(seed)}


def _fmt(p: SectorParams) -> str:
    return (f"start {p.start_deg:.1f}°, end {p.end_deg:.1f}°, ramp {p.ramp_width_deg:.1f}°, "
            f"level {p.level:.3f}")


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int | float):
        return repr(float(v)) if isinstance(v, float) else str(v)
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    s = str(v).replace("\\", "\\\\").replace('"', '\\"')
    return f'"{s}"'


def to_toml(result: dict[str, Any], meta: dict[str, Any]) -> str:
    p: SectorParams = result["params"]
    lines = ["# The optimised fixed sector law (agents/optimize.py): CMA-ES on training conditions.",
             "# Read by `eval.py --policies optimized`; regenerate with the command below.", "", "[params]"]
    lines += [f"{k} = {_toml_value(float(v))}" for k, v in asdict(p).items()]
    lines += ["", "[optimizer]"]
    for k in ("command", "objective", "budget", "evaluations", "popsize", "sigma0", "cma_seed", "wall_time_s",
              "objective_value", "start_objective_value", "start_params", "preset", "lock_model", "speeds_kmh",
              "episodes", "seed", "warmup_revs", "episode_revs"):
        v = meta.get(k, result.get(k))
        if v is not None:
            lines.append(f"{k} = {_toml_value(v)}")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Tune a fixed sector law with CMA-ES on training conditions.",
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--preset", default="mi8_v1")
    ap.add_argument("--speeds-kmh", type=float, nargs="+", default=[300.0, 330.0, 360.0], metavar="V")
    ap.add_argument("--episodes", type=int, default=2, help="training episodes per speed (default 2)")
    ap.add_argument("--seed", type=int, default=1000, help="seed of the first training episode (default 1000)")
    ap.add_argument("--budget", type=int, default=60, help="objective evaluations, start point included (60)")
    ap.add_argument("--sigma0", type=float, default=0.25, help="CMA-ES initial step on the unit cube (0.25)")
    ap.add_argument("--popsize", type=int, default=None, help="CMA-ES population (default cma's: 8 for 4 dims)")
    ap.add_argument("--cma-seed", type=int, default=1)
    ap.add_argument("--warmup-revs", type=int, default=6)
    ap.add_argument("--episode-revs", type=int, default=12)
    ap.add_argument("--lock-model", choices=("spring", "hydraulic", "relief"), default=None)
    ap.add_argument("--out", default=None, help="output TOML (default agents/policies/<preset>/optimized_sector.toml)")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    if args.episodes < 1 or args.budget < 2:
        ap.error("--episodes must be >= 1 and --budget >= 2")

    from rotor_env.config import load_preset
    from rotor_env.io_utils import atomic_write_json, atomic_write_text

    s = load_preset(args.preset).sector_law
    start = SectorParams(s.start_deg, s.end_deg, s.ramp_width_deg, 1.0, s.fade_in_revs)
    obj = Objective(args.preset, args.speeds_kmh, episodes=args.episodes, seed=args.seed,
                    warmup_revs=args.warmup_revs, episode_revs=args.episode_revs, lock_model=args.lock_model)
    res = optimize(obj, start, budget=args.budget, sigma0=args.sigma0, popsize=args.popsize, seed=args.cma_seed,
                   verbose=not args.quiet)
    obj.close()
    out = Path(args.out) if args.out else ROOT / "agents" / "policies" / args.preset / "optimized_sector.toml"
    cmd = "python -m agents.optimize " + " ".join(argv if argv is not None else sys.argv[1:])
    meta = {"command": cmd.strip(), "objective": OBJECTIVE, "budget": args.budget, "preset": args.preset,
            "lock_model": args.lock_model or "preset default", "speeds_kmh": list(args.speeds_kmh),
            "episodes": args.episodes, "seed": args.seed, "warmup_revs": args.warmup_revs,
            "episode_revs": args.episode_revs, "start_params": [start.start_deg, start.end_deg,
                                                                start.ramp_width_deg, start.level]}
    atomic_write_text(out, to_toml(res, meta))
    atomic_write_json(out.with_name(out.stem + "_history.json"),
                      {"space": [list(t) for t in SPACE], "history": res["history"]})
    print(f"{res['evaluations']} evaluations in {res['wall_time_s']:.0f} s: reward/step {res['objective_value']:.4f} "
          f"(start {res['start_objective_value']:.4f}); {_fmt(res['params'])} -> {out}")
    return 0 if math.isfinite(res["objective_value"]) else 1


if __name__ == "__main__":
    sys.exit(main())
