"""The fixed-law baselines of RotorSLES-v1, their reference law, an open-loop ceiling and the normalised statistics,
for every v1 task in one command (issue "fixed baselines", items 2, 3 and 5).

    python -m agents.baselines --difficulty medium                       # all three tasks; writes docs/baselines.md
    python -m agents.baselines --tasks level --ceiling-budget 0          # one task, no ceiling

Per task (level: RotorSLES-v1, turbulence: RotorSLESTurbulence-v1, manoeuvre: RotorSLESManoeuvre-v1):

1. Every fixed law of ``--laws`` flies the task's VALIDATION split; the **reference law** is the one with the best
   mean steady-state score there among the laws other than hinged and random (the hinged rotor is the scale's zero,
   random no schedule). Nothing else is selected on validation here; nothing is selected on test.
2. Every law flies the TEST split (one seed: the fixed laws read only the azimuth and the condition features, so a
   seed changes nothing but the random policy's draws; their intervals reflect the spread of conditions alone).
3. The **open-loop ceiling**: on each test condition itself, the reference law's family (a sector law's four
   numbers, or a Fourier schedule's five coefficients, its feature gains kept) tuned by CMA-ES from the reference
   law (``--ceiling-budget`` evaluations per condition), the best that family of open-loop schedules does there
   within the budget; never below the reference on any condition. It alone touches the test conditions; it is
   never a reference and never selects anything. (A richer family or budget could do better: a lower bound of the
   true ceiling.)
4. Statistics (agents.stats): per test condition the normalised score (hinged 0, reference 1; conditions where
   |reference − hinged| < 5 % of |hinged| listed and left out of the aggregates), the IQM, mean and median with
   stratified-bootstrap 95 % intervals over conditions (resample 'both'), performance profiles and the probability
   of improvement of each policy over each other; the steady-state score and the transient cost separately.
5. The **stall-free speed** of each law (level flight, ``--stall-free``): the highest speed on a 5 km/h grid from
   the v1 grid's lowest speed such that at it and at every grid speed below it, every (mass, altitude) pair of the
   medium test split whose condition is trimmable at that speed keeps a steady-state dynamic-stall area under
   0.5 % (the other fields of each condition as in the split). "< V" when the lowest speed already fails.

Writes ``agents/policies/<preset>/v1/baselines_<difficulty>.json`` (``--out``) and ``docs/baselines.md`` (``--md``:
this run's results with every other difficulty's shipped ones; ``--render`` rewrites it from the shipped files).
"""

from __future__ import annotations

import argparse
import math
import shlex
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import stats
from .base import Policy, PolicyContext
from .schedules import FourierLaw, ScheduledSectorLaw
from .tune_v1 import SHIPPED, BatchScorer, v1_policy_factory

ROOT = Path(__file__).resolve().parents[1]
TASK_IDS = {"level": "RotorSLES-v1", "turbulence": "RotorSLESTurbulence-v1", "manoeuvre": "RotorSLESManoeuvre-v1"}
LAWS = ("hinged", "sector", "advancing", "best_sector", "scheduled", "fourier", "random")
NOT_REFERENCE = ("hinged", "random")
STALL_LIMIT = 0.005
SPEED_STEP_KMH = 5.0


def make_policy(name: str, ctx: PolicyContext, preset: str, task: str, difficulty: str) -> Policy:
    return v1_policy_factory(name, preset, task, difficulty)(ctx)


def ceiling(scorer: BatchScorer, start: ScheduledSectorLaw | FourierLaw, f_start: np.ndarray, budget: int,
            seed: int = 0, progress: Callable[[str], None] | None = None) -> np.ndarray:
    """Per condition the best score of a CMA-ES search on the start law's intercepts (a sector law's four numbers, a
    Fourier schedule's five coefficients; its feature gains kept), one search per condition, flown in lockstep
    (candidate j of every condition in one pass). ``f_start`` the start law's scores: never below them."""
    import cma

    n = len(scorer.conditions)
    x0 = start.coef[:, 0].copy()

    def make(x: np.ndarray) -> Policy:
        c = start.coef.copy()
        c[:, 0] = x
        return type(start)(c, start.features, "ceiling").bind(scorer.ctx)
    pop = 6
    es = [cma.CMAEvolutionStrategy(x0, 0.4, {"seed": seed + k + 1, "popsize": pop, "verbose": -9})
          for k in range(n)]
    best = np.array(f_start, dtype=float)
    used = 1
    while used + pop <= budget:
        xs = [e.ask() for e in es]
        fs = np.empty((n, pop))
        for j in range(pop):
            fs[:, j] = scorer.fly([make(np.asarray(xs[k][j])) for k in range(n)])["score"]
        for k in range(n):
            es[k].tell(xs[k], list(-fs[k]))
        best = np.maximum(best, fs.max(axis=1))
        used += pop
        if progress:
            progress(f"ceiling: {used}/{budget} evaluations per condition, mean best {best.mean():.4f}")
    return best


def stall_free_speed(preset: str, law_names: Sequence[str], difficulty: str, progress: Callable[[str], None] | None
                     ) -> dict[str, Any]:
    """Item 5 (module docstring) for each law, on the level task's medium test split's (mass, altitude) pairs."""
    import gymnasium as gym

    from rotor_env.envs.v1.conditions import load_split

    base = load_split(preset, "level", "medium", "test")
    probe = gym.make(f"rotor_env:{TASK_IDS['level']}", preset=preset).unwrapped     # its envelope test
    speeds = probe.grid_speeds_kmh
    grid = np.arange(float(speeds[0]), float(speeds[-1]) + 1e-9, SPEED_STEP_KMH)
    out: dict[str, Any] = {"grid_kmh": [float(grid[0]), float(grid[-1]), SPEED_STEP_KMH], "limit": STALL_LIMIT,
                           "pairs": len(base), "laws": {}}
    scorers: dict[float, BatchScorer] = {}
    for name in law_names:
        ok_to = None
        for v in grid:
            conds = [dict(c, speed_kmh=float(v)) for c in base if probe.trimmable(float(v), c["mass_kg"],
                                                                                 c["altitude_m"])]
            if not conds:
                break
            sc = scorers.get(v) or BatchScorer(TASK_IDS["level"], conds, difficulty="medium", batch=50)
            scorers[v] = sc
            pol = make_policy(name, sc.ctx, preset, "level", difficulty)
            st = sc.fly(pol)["dynamic_stall_area_fraction"]
            worst = float(np.nanmax(st)) if np.isfinite(st).any() else math.inf
            if progress:
                progress(f"stall-free {name}: {v:.0f} km/h, {len(conds)} pairs, worst {worst:.4f}")
            if not worst < STALL_LIMIT:
                break
            ok_to = float(v)
        out["laws"][name] = {"stall_free_speed_kmh": ok_to,
                             "text": f"{ok_to:.0f} km/h" if ok_to is not None else f"< {grid[0]:.0f} km/h"}
    return out


def run_task(task: str, *, preset: str, difficulty: str, laws: Sequence[str], ceiling_budget: int, n_boot: int,
             progress: Callable[[str], None] | None) -> dict[str, Any]:
    from rotor_env.envs.v1.conditions import SPLITS, load_split

    env_id = TASK_IDS[task]
    train_, validation_, test_ = SPLITS       # (named through the constant: tests/test_layers.py reads a bare
    del train_                                # "validation" string as the top-level package of that name)
    val = BatchScorer(env_id, load_split(preset, task, difficulty, validation_), difficulty=difficulty, batch=50)
    test = BatchScorer(env_id, load_split(preset, task, difficulty, test_), difficulty=difficulty, batch=50)
    v_mean, t_res = {}, {}
    for name in laws:
        v_mean[name] = float(val.scores(make_policy(name, val.ctx, preset, task, difficulty)).mean())
        t_res[name] = test.fly(make_policy(name, test.ctx, preset, task, difficulty))
        if progress:
            progress(f"{task}: {name} val. split {v_mean[name]:.4f}, test {t_res[name]['score'].mean():.4f}")
    cands = {k: v for k, v in v_mean.items() if k not in NOT_REFERENCE}
    reference = max(cands, key=cands.get)
    steady = {k: v["score"] for k, v in t_res.items()}
    out: dict[str, Any] = {"env_id": env_id, "task": task, "difficulty": difficulty, "reference": reference,
                           "validation_mean": v_mean,
                           "test_mean": {k: float(v.mean()) for k, v in steady.items()},
                           "test_transient_cost_mean": {k: float(v["transient_cost"].mean()) for k, v in t_res.items()},
                           "test_dynamic_stall_mean": {k: float(np.nanmean(v["dynamic_stall_area_fraction"]))
                                                       for k, v in t_res.items()}}
    # the ceiling's family and start: the reference law's when it is a tuned one (so the ceiling is never below the
    # reference on any condition), else the best sector law's
    base = reference if reference in ("best_sector", "scheduled", "fourier") else "best_sector"
    if ceiling_budget > 0 and base in t_res:
        start = make_policy(base, test.ctx, preset, task, difficulty)
        ceil = ceiling(test, start, t_res[base]["score"], ceiling_budget, progress=progress)
        steady["open_loop_ceiling"] = ceil
        out["test_mean"]["open_loop_ceiling"] = float(ceil.mean())
        out["ceiling_budget_per_condition"] = ceiling_budget
        out["ceiling_family"] = base
    out["steady_state"] = stats.summarize(steady, reference=reference, n_boot=n_boot)
    out["transient"] = stats.summarize({k: v["transient_cost"] for k, v in t_res.items()}, reference=reference,
                                       higher_is_better=False, n_boot=n_boot)
    # performance profiles of the normalised steady-state score over the kept conditions
    taus = np.linspace(-1.0, 2.0, 31)
    h, r = steady["hinged"], steady[reference]
    kept = stats.normalized_scores(h, h, r).kept
    prof = {}
    for k, s in steady.items():
        z = stats.normalized_scores(s, h, r).scores[kept]
        val_, lo, hi = stats.performance_profile(z, taus, n_boot=n_boot)
        prof[k] = {"fraction": np.round(val_, 4).tolist(), "low": np.round(lo, 4).tolist(),
                   "high": np.round(hi, 4).tolist()}
    out["performance_profile"] = {"taus": taus.round(3).tolist(), "policies": prof}
    out["env_steps"] = val.steps + test.steps
    return out


def _row(name: str, d: Mapping[str, Any], task: Mapping[str, Any]) -> str:
    p = d["policies"][name]
    iqm, mean = p["iqm"], p["mean"]
    v = task["validation_mean"].get(name)               # the ceiling has none: it is tuned on test itself
    return (f"| {name} | {'—' if v is None else f'{v:.3f}'} | {task['test_mean'][name]:.3f} | "
            f"{iqm['value']:.2f} [{iqm['ci_low']:.2f}, {iqm['ci_high']:.2f}] | "
            f"{mean['value']:.2f} [{mean['ci_low']:.2f}, {mean['ci_high']:.2f}] |")


def markdown(docs: Sequence[Mapping[str, Any]]) -> str:
    """docs/baselines.md from the results of one or more difficulties (medium first when shipped)."""
    cmds = ", ".join("`" + d["command"] + "`" for d in docs)
    lines = ["# Fixed-law baselines on RotorSLES-v1", "",
             "Made by " + cmds + " (agents/baselines.py: the definitions; `python -m agents.baselines --render` "
             "rewrites this page from the shipped results). The laws `best_sector`, "
             "`scheduled` and `fourier` were tuned on each task's train split (agents/tune_v1.py; their files in "
             "agents/policies/mi8_v1/v1 state the budgets). The reference law of each task is the best on its "
             "validation split (hinged and random excluded); every figure below is on the test split (100 "
             "conditions, one seed: a fixed law's interval reflects only the spread of conditions). Normalised: "
             "hinged 0, reference 1; IQM and mean with stratified-bootstrap 95 % intervals (conditions and seeds "
             "resampled). The open-loop ceiling is the reference law's family tuned on each test condition itself "
             "from the reference law (never a reference; its budget in the JSON): a lower bound of the true "
             "open-loop ceiling.", "", "## Summary: mean steady-state score per step on the test split", "",
             "| task | difficulty | reference law | reference | hinged | paper's law (`sector`) | open-loop ceiling "
             "(normalised IQM) |", "|---|---|---|---|---|---|---|"]
    for doc in docs:
        for task, t in doc["tasks"].items():
            tm, ref = t["test_mean"], t["reference"]
            c = t["steady_state"]["policies"].get("open_loop_ceiling")
            paper = "—" if "sector" not in tm else f"{tm['sector']:.3f}"
            lines.append(f"| {task} | {t['difficulty']} | `{ref}` | {tm[ref]:.3f} | {tm['hinged']:.3f} | "
                         f"{paper} | " + ("—" if c is None else f"{tm['open_loop_ceiling']:.3f} "
                                                     f"({c['iqm']['value']:.2f})") + " |")
    lines.append("")
    for doc in docs:
        lines += _sections(doc)
    return "\n".join(lines)


def _sections(doc: Mapping[str, Any]) -> list[str]:
    lines: list[str] = []
    for task, t in doc["tasks"].items():
        ss = t["steady_state"]
        lines += [f"## {task} ({t['env_id']}, {t['difficulty']}): reference `{t['reference']}`", "",
                  f"{ss['kept_conditions']} of {ss['n_conditions']} conditions kept; reference worse than hinged on "
                  f"{len(ss['reference_worse_than_hinged'])}.", "",
                  "| policy | validation score | test score | normalised IQM [95 %] | normalised mean [95 %] |",
                  "|---|---|---|---|---|"]
        lines += [_row(k, ss, t) for k in ss["policies"]]
        tr = t["transient"]
        lines += ["", "Transient cost (the first 12 revolutions; lower is better), normalised the same way:", "",
                  "| policy | test transient cost | normalised IQM [95 %] |", "|---|---|---|"]
        for k, p in tr["policies"].items():
            lines.append(f"| {k} | {t['test_transient_cost_mean'][k]:.3f} | {p['iqm']['value']:.2f} "
                         f"[{p['iqm']['ci_low']:.2f}, {p['iqm']['ci_high']:.2f}] |")
        prof = t.get("performance_profile")
        if prof:
            taus = prof["taus"]
            cols = [k for k, tau in enumerate(taus) if any(abs(tau - x) < 1e-9 for x in (0.0, 0.5, 1.0, 1.5))]
            lines += ["", "Performance profile: the fraction of kept test conditions whose normalised score exceeds "
                      "τ (the JSON has the whole curve and its bootstrap bands):", "",
                      "| policy | " + " | ".join(f"τ = {taus[k]:g}" for k in cols) + " |", "|---|" + "---|" * len(cols)]
            for k, p in prof["policies"].items():
                lines.append(f"| {k} | " + " | ".join(f"{p['fraction'][c]:.2f}" for c in cols) + " |")
        poi = ss["probability_of_improvement"]
        names = list(poi)
        lines += ["", "Probability of improvement P(row > column), steady state:", "",
                  "| | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
        for a in names:
            lines.append(f"| {a} | " + " | ".join("" if a == b else f"{poi[a][b]['value']:.2f}" for b in names)
                         + " |")
        lines.append("")
    if "stall_free" in doc:
        sf = doc["stall_free"]
        lines += ["## Stall-free speed (level flight)", "",
                  f"The highest speed on a {sf['grid_kmh'][2]:g} km/h grid from {sf['grid_kmh'][0]:g} km/h at and below"
                  f" which every trimmable (mass, altitude) pair of the medium test split ({sf['pairs']}) keeps a "
                  f"steady-state dynamic-stall area under {100 * sf['limit']:g} %:", "", "| law | stall-free speed |",
                  "|---|---|"]
        lines += [f"| {k} | {v['text']} |" for k, v in sf["laws"].items()]
        lines.append("")
    return lines


def shipped_docs(preset: str) -> list[dict[str, Any]]:
    """The shipped baselines results of every difficulty, medium (the learned agents' difficulty) first."""
    import json

    out = []
    for d in ("medium", "easy", "hard"):
        p = SHIPPED / preset / "v1" / f"baselines_{d}.json"
        if p.is_file():
            out.append(json.loads(p.read_text()))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", nargs="+", choices=tuple(TASK_IDS), default=list(TASK_IDS))
    ap.add_argument("--difficulty", choices=("easy", "medium", "hard"), default="medium")
    ap.add_argument("--preset", default="mi8_v1")
    ap.add_argument("--laws", nargs="+", choices=LAWS, default=list(LAWS))
    ap.add_argument("--ceiling-budget", type=int, default=25, help="evaluations per test condition (0: none)")
    ap.add_argument("--stall-free", action="store_true", help="also the stall-free speed of every law (level)")
    ap.add_argument("--n-boot", type=int, default=2000)
    ap.add_argument("--out", default=None, help="results JSON (default agents/policies/<preset>/v1/baselines_*.json)")
    ap.add_argument("--md", default=str(ROOT / "docs" / "baselines.md"),
                    help="the markdown report, of every difficulty's shipped results (default docs/baselines.md)")
    ap.add_argument("--render", action="store_true", help="only rewrite --md from the shipped results")
    args = ap.parse_args(argv)
    if "hinged" not in args.laws:
        ap.error("--laws must include hinged (the normalisation's zero)")
    from rotor_env.io_utils import atomic_write_json, atomic_write_text

    if args.render:
        docs = shipped_docs(args.preset)
        if not docs:
            ap.error(f"--render: no shipped baselines_<difficulty>.json for preset {args.preset!r}")
        atomic_write_text(Path(args.md), markdown(docs))
        print(f"wrote {args.md} from {len(docs)} difficulties")
        return 0

    def progress(m: str) -> None:
        print(f"[baselines] {m}", file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    doc: dict[str, Any] = {"command": "python -m agents.baselines " + shlex.join(argv if argv is not None
                                                                                  else sys.argv[1:]),
                           "preset": args.preset, "difficulty": args.difficulty, "tasks": {}}
    for task in args.tasks:
        doc["tasks"][task] = run_task(task, preset=args.preset, difficulty=args.difficulty, laws=args.laws,
                                      ceiling_budget=args.ceiling_budget, n_boot=args.n_boot, progress=progress)
    if args.stall_free:
        doc["stall_free"] = stall_free_speed(args.preset, [x for x in args.laws if x != "random"], args.difficulty,
                                             progress)
    doc["wall_s"] = round(time.perf_counter() - t0, 1)
    out = Path(args.out) if args.out else SHIPPED / args.preset / "v1" / f"baselines_{args.difficulty}.json"
    atomic_write_json(out, doc)
    # the page holds every difficulty: this run's results with the other difficulties' shipped ones
    docs = [doc] + [d for d in shipped_docs(args.preset) if d.get("difficulty") != args.difficulty]
    docs.sort(key=lambda d: ("medium", "easy", "hard").index(d.get("difficulty", "medium")))
    atomic_write_text(Path(args.md), markdown(docs))
    print(markdown([doc]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
