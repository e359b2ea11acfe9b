"""The learned agents of RotorSLES-v1 against the fixed laws on the TEST split (issue "learned agents", items 2-4):
the evaluation that makes ``learned_<difficulty>.json``, from which docs/results.md is rendered (agents.report_v1).

    python -m agents.results_v1                          # docs/results.md + plots from the committed JSON (seconds)
    python -m agents.results_v1 --evaluate runs/v1       # fly every finished run under runs/v1 first (minutes)

``--evaluate ROOT`` reads every finished run folder under ROOT (``ROOT/<name>/seed_N``, train.py's layout with a v1
config), groups them by (task, algorithm), and flies on each task's TEST split (one seed, 0, as agents.baselines):

* the fixed laws (hinged, the paper's sector law, best_sector, scheduled, fourier; their test means are checked
  against the shipped baselines file, so the scale is the one of the fixed-baselines issue),
* every run's **validation-best checkpoint** (``best/``: selected on the validation split during training; nothing
  is selected here), so a group of seeds is the set-up's distribution over training seeds,
* the shipped agents (``<task>_<difficulty>_<name>/``, agents.ship_v1: the validation-best run of a group),
* and each shipped agent, trained at ``--difficulty``, on the other difficulties' test splits beside the hinged
  rotor, the paper's law and that difficulty's reference law (the goal's "every difficulty": a generalisation test).

Per policy and condition it stores the steady-state score, the transient cost, and the window means of the dynamic-
stall area and the root-moment exceedance (agents.tune_v1.BatchScorer.fly), and per run its budget, wall time and
validation learning curve (``run.json`` records, copied from the run folders). Nothing is tuned or selected on
test; the runs and their selection happened before this is run.

Writes ``agents/policies/<preset>/v1/learned_<difficulty>.json`` (``--out``), then renders docs/results.md.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .baselines import TASK_IDS
from .tune_v1 import SHIPPED, BatchScorer, task_of, v1_policy_factory

FIXED = ("hinged", "sector", "best_sector", "scheduled", "fourier")
DIFFICULTIES = ("easy", "medium", "hard")
METRICS = ("score", "transient_cost", "dynamic_stall_area_fraction", "root_moment_exceedance")
#: the shipped name of each algorithm's selected agent (eval.py flies it under this name)
SHIPPED_NAME = {"ppo": "ppo", "sac": "sac", "recurrent_ppo": "recurrent_ppo"}
BASELINE_TOL = 1e-9      # the fixed laws' test means here against the shipped baselines file (same code, same seed)


def learned_path(preset: str, difficulty: str) -> Path:
    return SHIPPED / preset / "v1" / f"learned_{difficulty}.json"


def baselines_of(preset: str, difficulty: str) -> dict[str, Any]:
    p = SHIPPED / preset / "v1" / f"baselines_{difficulty}.json"
    if not p.is_file():
        raise ValueError(f"{p.name} is missing: run `python -m agents.baselines --difficulty {difficulty}` first")
    return json.loads(p.read_text())


def run_json(run: Path) -> dict[str, Any]:
    """A finished run's record for the results (its summary's budget, wall time and env record, its best
    checkpoint, and its validation curve in env steps)."""
    from .curves import load_curve
    from .ship_v1 import relative_command, run_record, sha256

    rec = run_record(run)
    s = rec["summary"]
    steps, mean, base = load_curve(run)
    return {"seed": int(s["seed"]), "algo": s["env"].get("algo", "ppo"), "env_id": s["env"]["env_id"],
            "difficulty": s["env"]["difficulty"], "preset": s["env"]["preset"],
            "env_steps": int(s["env_steps"]), "simulated_env_steps": int(s["env_steps"]) * (
                2 if s["config"]["train"].get("paired_baseline") else 1),
            "wall_time_s": float(s["wall_time_s"]), "resumed_from": s.get("resumed_from"),
            "best": {"env_steps": int(rec["best"]["timesteps"]) * int(s["steps_per_decision"]),
                     "validation_score": float(rec["best"]["mean_reward"])},
            "base_law": s["env"].get("base_law_name"), "base_law_validation_score": s.get("base_law_validation_score"),
            "curve": {"env_steps": [int(x) for x in steps], "validation_mean": [float(y) for y in mean],
                      "base": base},
            "best_model_sha256": sha256(run / "best" / "best_model.zip"),
            "config": s["config"], "command": relative_command(s.get("command"), run),
            "folder": f"{run.parent.name}/{run.name}"}


def find_runs(root: Path) -> dict[tuple[str, str, str], list[Path]]:
    """{(task, difficulty, algo): run folders} of the finished v1 runs under ``root`` (``*/seed_*``), seeds sorted."""
    groups: dict[tuple[str, str, str], list[Path]] = {}
    for s in sorted(Path(root).glob("*/seed_*/summary.json")):
        summ = json.loads(s.read_text())
        env = summ.get("env", {})
        if env.get("decision") != "revolution" or not (s.parent / "best" / "best_model.zip").is_file():
            continue
        key = (task_of(env["env_id"]), env["difficulty"], env.get("algo", "ppo"))
        groups.setdefault(key, []).append(s.parent)
    for key, runs in groups.items():
        runs.sort(key=lambda r: int(r.name.split("_")[-1]))
        seeds = [r.name for r in runs]
        if len(set(seeds)) != len(seeds):       # two folders of one set-up (another budget?): not one distribution
            raise ValueError(f"{key}: the same seed in several run folders ({', '.join(map(str, runs))}): give "
                             "--evaluate a root holding one folder per set-up")
    return groups


def _metrics(res: dict[str, np.ndarray]) -> dict[str, list[float | None]]:
    return {k: [float(x) if np.isfinite(x) else None for x in res[k]] for k in METRICS}


def _fly(scorer: BatchScorer, policy: Any) -> dict[str, list[float | None]]:
    return _metrics(scorer.fly(policy.bind(scorer.ctx)))


def _agent(model_dir: Path, task: str, preset: str = "mi8_v1", difficulty: str = "medium") -> Any:
    """The revolution-level agent of a run folder (its best/) or a shipped folder, refused if trained on another
    task (agents.tune_v1's ``ppo:PATH`` loader)."""
    from .tune_v1 import _v1_agent

    return _v1_agent(f"ppo:{model_dir}", preset, task, difficulty)


def test_scorer(preset: str, task: str, difficulty: str, n_conditions: int | None = None) -> BatchScorer:
    """The test split's scorer (all its conditions, or the first ``n_conditions``: a smoke run or a test)."""
    from rotor_env.envs.v1.conditions import SPLITS, load_split

    conds = load_split(preset, task, difficulty, SPLITS[2])
    return BatchScorer(TASK_IDS[task], conds[:n_conditions], difficulty=difficulty, batch=50)


def evaluate_task(task: str, groups: dict[str, list[Path]], *, preset: str, difficulty: str,
                  progress: Callable[[str], None], n_conditions: int | None = None) -> dict[str, Any]:
    """One task's fixed laws, runs and shipped agents on its test split (module docstring); ``n_conditions`` flies
    only the split's first conditions (no check against the baselines file then)."""
    base = baselines_of(preset, difficulty)["tasks"][task]
    scorer = test_scorer(preset, task, difficulty, n_conditions)
    out: dict[str, Any] = {"env_id": TASK_IDS[task], "reference": base["reference"],
                           "n_conditions": len(scorer.conditions), "fixed": {}, "learned": {}, "shipped": {}}
    for law in FIXED:
        out["fixed"][law] = m = _fly(scorer, v1_policy_factory(law, preset, task, difficulty)(scorer.ctx))
        shipped_mean = base["test_mean"].get(law)
        mean = float(np.mean(m["score"]))
        if n_conditions is None and shipped_mean is not None and abs(mean - shipped_mean) > BASELINE_TOL:
            raise RuntimeError(f"{task}: {law} scores {mean:.12f} on the test split here but {shipped_mean:.12f} in "
                               f"baselines_{difficulty}.json: the fixed-baselines scale moved; rerun agents.baselines")
        progress(f"{task}: {law} test {mean:.4f}")
    for algo, runs in sorted(groups.items()):
        g: dict[str, Any] = {"algo": algo, "seeds": [], "runs": [], "metrics": {k: [] for k in METRICS}}
        for run in runs:
            rec = run_json(run)
            m = _fly(scorer, _agent(run, task, preset, difficulty))
            g["seeds"].append(rec["seed"])
            g["runs"].append(rec)
            for k in METRICS:
                g["metrics"][k].append(m[k])
            progress(f"{task}: {algo} seed {rec['seed']} test {np.mean(m['score']):.4f} (validation best "
                     f"{rec['best']['validation_score']:.4f})")
        out["learned"][algo] = g
    for algo, name in SHIPPED_NAME.items():
        d = SHIPPED / preset / "v1" / f"{task}_{difficulty}_{name}"
        if (d / "manifest.json").is_file():
            man = json.loads((d / "manifest.json").read_text())
            out["shipped"][name] = {"algo": man.get("algo", algo), "seed": man["selected"]["seed"],
                                    "validation_score": man["selected"]["validation_score"],
                                    "metrics": _fly(scorer, _agent(d, task, preset, difficulty))}
            progress(f"{task}: shipped {name} test {np.mean(out['shipped'][name]['metrics']['score']):.4f}")
    if "ppo" in out["shipped"]:
        out["behaviour"] = behaviour(task, scorer.conditions, preset=preset, difficulty=difficulty,
                                     reference=base["reference"])
        progress(f"{task}: behaviour of the shipped ppo recorded")
    return out


def behaviour(task: str, conditions: list[dict], *, preset: str, difficulty: str, reference: str) -> dict[str, Any]:
    """The shipped PPO agent's stiffness against azimuth on three test conditions beside the reference and paper's
    laws, and its sensitivity study on the first 50 test conditions (agents.behaviour_v1)."""
    import gymnasium as gym

    from . import behaviour_v1 as bv

    agent_dir = SHIPPED / preset / "v1" / f"{task}_{difficulty}_ppo"
    picks = bv.profile_conditions(conditions)
    sub = BatchScorer(TASK_IDS[task], [conditions[i] for i in picks], difficulty=difficulty, batch=len(picks))
    laws = {law: v1_policy_factory(law, preset, task, difficulty)(sub.ctx) for law in dict.fromkeys(
        (reference, "sector"))}
    prof = bv.stiffness_profiles(sub, {**laws, "ppo": _agent(agent_dir, task, preset, difficulty)})
    first = conditions[:50]
    probe = BatchScorer(TASK_IDS[task], first, difficulty=difficulty, batch=len(first))
    agent = _agent(agent_dir, task, preset, difficulty)
    one = gym.make(f"rotor_env:{TASK_IDS[task]}", difficulty=difficulty, preset=preset)
    names = list(one.unwrapped.obs_names)
    one.close()
    sens = None if agent.predict.recurrent else bv.sensitivity(agent, bv.decision_states(probe, agent), names)
    return {"conditions": [{"index": i, **{k: conditions[i][k] for k in ("speed_kmh", "mass_kg", "altitude_m")
                                           if k in conditions[i]}} for i in picks],
            "stiffness": prof, "sensitivity": sens, "offsets": offset_names(agent.base)}


def offset_names(base: Any) -> list[str]:
    """What each action entry of a revolution-level agent offsets (agents.revolution: logits of the base law's
    numbers)."""
    from .schedules import FourierLaw

    if isinstance(base, FourierLaw):
        k = (base.n_offsets - 1) // 2
        return ["a0"] + [f"{ab}{j}" for j in range(1, k + 1) for ab in ("a", "b")]
    return ["start edge", "width", "ramp width", "level"]


def generalisation(task: str, *, preset: str, trained: str, progress: Callable[[str], None],
                   n_conditions: int | None = None) -> dict[str, Any]:
    """The task's shipped agents (trained at ``trained``) on every other difficulty's test split, beside the hinged
    rotor, the paper's law and that difficulty's reference law."""
    out: dict[str, Any] = {}
    agents = {name: SHIPPED / preset / "v1" / f"{task}_{trained}_{name}" for name in SHIPPED_NAME.values()}
    agents = {k: v for k, v in agents.items() if (v / "manifest.json").is_file()}
    for diff in DIFFICULTIES:
        if diff == trained or not agents:
            continue
        ref = baselines_of(preset, diff)["tasks"][task]["reference"]
        scorer = test_scorer(preset, task, diff, n_conditions)
        entry: dict[str, Any] = {"reference": ref, "fixed": {}, "agents": {}}
        for law in dict.fromkeys(("hinged", "sector", ref)):
            entry["fixed"][law] = _fly(scorer, v1_policy_factory(law, preset, task, diff)(scorer.ctx))
        for name, d in agents.items():
            agent = _agent(d, task, preset, diff)
            entry["agents"][name] = _fly(scorer, agent)
            if name == "ppo":      # the law it offsets (the trained difficulty's reference) alone: the residual's share
                entry["base_law"] = {"name": f"{trained} {agent.base.name}", "metrics": _fly(scorer, agent.base)}
            fx = entry["fixed"]
            progress(f"{task} at {diff}: {name} {np.mean(entry['agents'][name]['score']):.4f}, sector "
                     f"{np.mean(fx['sector']['score']):.4f}, {ref} {np.mean(fx[ref]['score']):.4f}")
        out[diff] = entry
    return out


def evaluate(root: Path, *, preset: str, difficulty: str, stall_free: bool, progress: Callable[[str], None],
             n_conditions: int | None = None, tasks: Sequence[str] = tuple(TASK_IDS)) -> dict[str, Any]:
    t0 = time.perf_counter()
    found = find_runs(root)
    doc: dict[str, Any] = {"command": "python -m agents.results_v1 " + shlex.join(sys.argv[1:]), "preset": preset,
                           "difficulty": difficulty, "n_conditions": n_conditions, "tasks": {}, "generalisation": {}}
    for task in tasks:
        groups = {algo: runs for (t, d, algo), runs in found.items() if t == task and d == difficulty}
        doc["tasks"][task] = evaluate_task(task, groups, preset=preset, difficulty=difficulty, progress=progress,
                                           n_conditions=n_conditions)
        doc["generalisation"][task] = generalisation(task, preset=preset, trained=difficulty, progress=progress,
                                                     n_conditions=n_conditions)
    if stall_free:
        from .baselines import stall_free_speed
        names = [n for n in SHIPPED_NAME.values() if (SHIPPED / preset / "v1" / f"level_{difficulty}_{n}" /
                                                     "manifest.json").is_file()]
        doc["stall_free"] = stall_free_speed(preset, names, difficulty, progress)
    doc["wall_s"] = round(time.perf_counter() - t0, 1)
    return doc


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        description="Fly the learned RotorSLES-v1 agents and the fixed laws on the test split (--evaluate), and "
                    "render docs/results.md from learned_<difficulty>.json.",
        epilog="python -m agents.results_v1                      # render only (seconds)\n"
               "python -m agents.results_v1 --evaluate runs/v1 --stall-free   # every finished run (minutes)\n"
               "SB3 model files are pickles: evaluate only trusted runs.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--evaluate", metavar="ROOT", default=None,
                    help="fly every finished run under ROOT (ROOT/NAME/seed_N) and the shipped agents on the test "
                         "split first, writing the JSON (minutes); without it, only render")
    ap.add_argument("--preset", default="mi8_v1")
    ap.add_argument("--difficulty", default="medium", choices=DIFFICULTIES, help="the runs' training difficulty")
    ap.add_argument("--stall-free", action="store_true", help="with --evaluate: the level agents' stall-free speed")
    ap.add_argument("--behaviour", action="store_true",
                    help="re-fly only the shipped PPO agents' behaviour study (agents.behaviour_v1) of --tasks into "
                         "the existing JSON")
    ap.add_argument("--tasks", nargs="+", choices=tuple(TASK_IDS), default=tuple(TASK_IDS),
                    help="with --evaluate: only these tasks (the JSON's other tasks are kept)")
    ap.add_argument("--out", default=None, help="the JSON (default agents/policies/PRESET/v1/learned_DIFF.json)")
    ap.add_argument("--md", default=None, help="the page (default docs/results.md)")
    ap.add_argument("--n-boot", type=int, default=2000, help="bootstrap replicates of every interval")
    a = ap.parse_args(argv)
    from rotor_env.config import ConfigError, check_integer
    from rotor_env.io_utils import atomic_write_json

    try:
        check_integer("--n-boot", a.n_boot, 100, 1_000_000)
    except ConfigError as exc:
        print(f"results_v1: error: {exc}", file=sys.stderr)
        return 2
    from . import report_v1
    out = Path(a.out) if a.out else learned_path(a.preset, a.difficulty)
    if a.evaluate is not None:
        root = Path(a.evaluate)
        if not root.is_dir():
            print(f"results_v1: error: --evaluate: {root} is not a folder", file=sys.stderr)
            return 2

        def progress(msg: str) -> None:
            print(msg, file=sys.stderr, flush=True)
        doc = evaluate(root, preset=a.preset, difficulty=a.difficulty, stall_free=a.stall_free, progress=progress,
                       tasks=a.tasks)
        if out.is_file() and set(a.tasks) != set(TASK_IDS):        # one task re-flown: keep the others'
            old = json.loads(out.read_text())
            for key in ("tasks", "generalisation"):
                doc[key] = {**old.get(key, {}), **doc[key]}
            doc["wall_s"] = {**(old.get("wall_s") if isinstance(old.get("wall_s"), dict) else {}),
                             **{t: doc["wall_s"] for t in a.tasks}}
            doc.setdefault("stall_free", old.get("stall_free"))
            if doc["stall_free"] is None:
                del doc["stall_free"]
            doc["command"] = {**(old.get("command") if isinstance(old.get("command"), dict) else {}),
                              **{t: doc["command"] for t in a.tasks}}
        atomic_write_json(out, doc)
        print(f"wrote {out}", file=sys.stderr)
    if not out.is_file():
        print(f"results_v1: error: {out} is missing: run with --evaluate ROOT first", file=sys.stderr)
        return 2
    if a.behaviour:
        from rotor_env.envs.v1.conditions import SPLITS, load_split

        doc = json.loads(out.read_text())
        for task in a.tasks:
            t = doc["tasks"][task]
            t["behaviour"] = behaviour(task, load_split(a.preset, task, a.difficulty, SPLITS[2]), preset=a.preset,
                                       difficulty=a.difficulty, reference=t["reference"])
            print(f"{task}: behaviour of the shipped ppo re-flown", file=sys.stderr)
        atomic_write_json(out, doc)
    md = Path(a.md) if a.md else report_v1.DOC
    report_v1.render(json.loads(out.read_text()), md, n_boot=a.n_boot)
    print(f"wrote {md} (and its plots in {md.parent / 'img'})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
