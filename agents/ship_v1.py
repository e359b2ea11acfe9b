"""Ship a trained RotorSLES-v1 agent: pick, on the VALIDATION split only, the best checkpoint of the best run, and copy
it with its normalisation statistics and a manifest into ``agents/policies/<preset>/v1/<task>_<difficulty>_<name>/``
(issue "learned agents", item 2). eval.py then flies it as the policy ``<name>`` (``ppo`` by default).

    python -m agents.ship_v1 runs/v1/level/seed_*            # the best of these seeds' best checkpoints
    python -m agents.ship_v1 runs/v1/level/seed_3 --name ppo --dest /tmp/agent

Selection: each run's ``best/`` is its checkpoint with the highest mean window score on the validation conditions
(agents.training_v1: the same conditions and seed at every evaluation, the start included); among the runs, the one
whose best is highest ships. No test-split episode is flown here. The manifest states every file's SHA-256, the env
record the agent was trained on (preset, task, difficulty, observation names, base law, offset scale, algorithm), the
run's summary (seed, budget in env steps, wall time, validation scores), the selection, and the command that
trained it.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import shlex
import sys
from pathlib import Path
from typing import Any

from .tune_v1 import SHIPPED, task_of


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def relative_command(command: str | None, run: Path) -> str | None:
    """A run's recorded train.py command with its output folder written as the run was named here (``run``'s
    parent, e.g. runs/v1/level_ppo) instead of the absolute path train.py saw: no machine's paths are shipped."""
    if command is None:
        return None
    for full in (Path(run).resolve().parent, Path(run).absolute().parent):    # through a symlink, and not
        command = command.replace(str(full), str(Path(run).parent))
    return command


def run_record(run: Path) -> dict[str, Any]:
    """A finished run's summary and its best checkpoint (refused, naming what is missing, otherwise)."""
    s, b = run / "summary.json", run / "best" / "best.json"
    for f in (s, b, run / "best" / "best_model.zip", run / "best" / "vecnormalize.pkl"):
        if not f.is_file():
            raise ValueError(f"{run}: {f.relative_to(run)} is missing (a finished run of train.py with a v1 config "
                             "has summary.json and best/)")
    summary = json.loads(s.read_text())
    if summary.get("env", {}).get("decision") != "revolution":
        raise ValueError(f"{run}: not a RotorSLES-v1 revolution-level run (its env record: {summary.get('env')})")
    return {"run": run, "summary": summary, "best": json.loads(b.read_text())}


def copy_for_inference(src: Path, dst: Path) -> None:
    """``src``'s model zip at ``dst`` with every optimizer's state emptied (Adam's moment estimates are two copies
    of the weights, 6.6 MB of a RecurrentPPO's 10 MB; they matter only to further training): loaded, its optimizers'
    ``state`` cleared, its TensorBoard folder dropped, saved atomically. The network's weights, the saved env record
    and every other entry are kept,
    so the agent's actions are unchanged (tests/agents/test_results_v1.py reflies it)."""
    import os

    from .revolution import saved_record
    from .training_v1 import algo_class

    model = algo_class(saved_record(src).get("algo", "ppo")).load(str(src), device="cpu")
    for attr in model._get_torch_save_params()[0]:
        obj = model
        for part in attr.split("."):
            obj = getattr(obj, part)
        if hasattr(obj, "state") and hasattr(obj, "param_groups"):      # a torch optimizer
            obj.state.clear()
    model.tensorboard_log = None          # the training run's log folder: a path of the machine that trained it
    tmp = dst.with_name(dst.name + ".partial.zip")
    model.save(str(tmp))
    os.replace(tmp, dst)


def ship(runs: list[Path], name: str = "ppo", dest: Path | None = None) -> dict[str, Any]:
    """Copy the validation-best run's best checkpoint to ``dest`` with a manifest; returns the manifest."""
    from rotor_env.io_utils import atomic_copy, atomic_write_json

    recs = [run_record(Path(r)) for r in runs]
    envs = {(r["summary"]["env"]["env_id"], r["summary"]["env"]["difficulty"], r["summary"]["env"]["preset"])
            for r in recs}
    if len(envs) != 1:
        raise ValueError(f"the runs were trained on different tasks or difficulties: {sorted(envs)}")
    env_id, difficulty, preset = envs.pop()
    # the runs' bests are comparable only on the same validation conditions: the same number of them, and one seed
    ev = {r["summary"]["config"]["train"]["eval_conditions"] for r in recs}
    if len(ev) != 1:
        raise ValueError(f"the runs validated on different numbers of conditions ({sorted(ev)}): their scores do not "
                         "compare")
    chosen = max(recs, key=lambda r: r["best"]["mean_reward"])
    run, s = chosen["run"], chosen["summary"]
    dest = Path(dest) if dest else SHIPPED / preset / "v1" / f"{task_of(env_id)}_{difficulty}_{name}"
    dest.mkdir(parents=True, exist_ok=True)
    atomic_copy(run / "best" / "vecnormalize.pkl", dest / "vecnormalize.pkl")
    copy_for_inference(run / "best" / "best_model.zip", dest / "model.zip")
    steps = int(s["steps_per_decision"])
    manifest = {
        "name": name, "env_id": env_id, "task": task_of(env_id), "difficulty": difficulty, "preset": preset,
        "files": {f: sha256(dest / f) for f in ("model.zip", "vecnormalize.pkl")},
        # the run's own checkpoint, before its optimizer state was emptied (copy_for_inference)
        "source_sha256": {"model.zip": sha256(run / "best" / "best_model.zip"),
                          "vecnormalize.pkl": sha256(run / "best" / "vecnormalize.pkl")},
        "env": s["env"], "algo": s["env"].get("algo", "ppo"),
        "selected": {"by": "the best mean window score on the validation split's first "
                           f"{s['config']['train']['eval_conditions']} conditions, among {len(recs)} run(s)",
                     "seed": s["seed"], "decision": int(chosen["best"]["timesteps"]),
                     "env_steps": int(chosen["best"]["timesteps"]) * steps,
                     "validation_score": float(chosen["best"]["mean_reward"]),
                     "base_law_validation_score": s.get("base_law_validation_score"),
                     "candidates": {str(r["run"]): float(r["best"]["mean_reward"]) for r in recs}},
        "training": {"env_steps": s["env_steps"], "wall_time_s": s["wall_time_s"], "seed": s["seed"],
                     "config": s["config"], "command": relative_command(s.get("command"), run)},
        "command": "python -m agents.ship_v1 " + shlex.join(str(r) for r in runs) + f" --name {name}",
    }
    atomic_write_json(dest / "manifest.json", manifest)
    return manifest


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="run folders (train.py --out OUT: OUT/seed_N)")
    ap.add_argument("--name", default="ppo", help="the eval.py policy name it ships as (default ppo)")
    ap.add_argument("--dest", default=None, help="the folder (default agents/policies/PRESET/v1/TASK_DIFF_NAME)")
    a = ap.parse_args(argv)
    try:
        m = ship([Path(r) for r in a.runs], a.name, Path(a.dest) if a.dest else None)
    except ValueError as exc:
        print(f"ship_v1: error: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(m["selected"], indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
