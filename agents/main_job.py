"""The README's main job (``make run`` = ``python -m agents run``; also ``rotor-env run``): on the embedded
default (mi8_v1), the blade's modes and fan plot, the trimmed rotor hinged and with the sector law at 330 km/h, a
short training run on RotorSLES-v1 (level flight, medium difficulty: the revolution-level PPO agent on the task's
reference fixed law, agents.training_v1) and an evaluation of it on the first test conditions against the hinged
rotor, the paper's sector law and the reference fixed law, written as ``OUT/report.md`` with its plots (the
learning curve on the validation split, the window score per test condition, and each policy's stiffness against
azimuth). Everything is written atomically; each stage prints a progress line (training shows a progress bar).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from rotor_env.config import load_preset
from rotor_env.io_utils import atomic_write_text
from rotor_env.physics.constants import KMH_PER_M_S

# The embedded default: small enough for a few minutes on 2 cores, big enough to show every stage. The training
# budget is 8 PPO updates of 32 rotors x 24 revolutions (221,184 env steps), a smoke-sized run, not a result.
MAIN_JOB = {"speed_kmh": 330.0, "env_id": "RotorSLES-v1", "difficulty": "medium", "train_timesteps": 221184,
            "n_envs": 32, "eval_conditions": 10, "test_conditions": 6, "seed": 0}


def _progress(step: int, total: int, what: str) -> None:
    print(f"[{step}/{total}] {what}", flush=True)


def run_main_job(args: argparse.Namespace) -> int:
    from rotor_env.cli.simulate import summarize as sim_summary
    from rotor_env.cli.structure import run_fan
    from rotor_env.envs.v1.conditions import SPLITS, load_split
    from rotor_env.physics.modes import solve_modes
    from rotor_env.sim.trim import simulate_trimmed, trimmed_state

    from . import curves
    from .evaluate_v1 import evaluate_v1, markdown_table_v1, summarize_v1
    from .training import read_config
    from .training_v1 import DEFAULT_CONFIG_V1, check_config_v1, train_one_v1
    from .tune_v1 import task_of, v1_policy_factory

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    preset = load_preset(args.preset)
    job = dict(MAIN_JOB)
    if getattr(args, "train_timesteps", None):
        job["train_timesteps"] = int(args.train_timesteps)
    t0 = time.perf_counter()
    total = 5

    _progress(1, total, f"blade modes of {preset.name}, free and locked, and the fan plot (seed 000 fig. 7)")
    free = solve_modes(preset, stiffness_Nm_per_rad=0.0)
    locked = solve_modes(preset, stiffness_Nm_per_rad=preset.lock.c_max_Nm_per_rad)
    fan_png = out / f"fan_{preset.name}.png"
    run_fan(argparse.Namespace(preset=args.preset, out=str(fan_png), json=False))

    v = job["speed_kmh"]
    _progress(2, total, f"trimmed rotor at {v:g} km/h, hinged and with the sector law")
    trims = {}
    for law in ("hinged", "sector"):
        tr = trimmed_state(preset, v / KMH_PER_M_S, law)
        sim, res = simulate_trimmed(preset, tr, n_revs=2)
        trims[law] = (tr, sim_summary(res, sim))

    _progress(3, total, f"short training on {job['env_id']} ({job['train_timesteps']} env steps, one decision a "
                        "revolution on the reference fixed law)")
    cfg = check_config_v1(read_config(DEFAULT_CONFIG_V1, [
        f"train.total_timesteps={job['train_timesteps']}", f"train.n_envs={job['n_envs']}",
        f"train.eval_conditions={job['eval_conditions']}", f"train.eval_freq={job['train_timesteps'] // 4}",
        f"train.checkpoint_freq={job['train_timesteps'] // 4}", f'env.preset="{args.preset}"',
        f'env.env_id="{job["env_id"]}"', f'env.difficulty="{job["difficulty"]}"']))
    summary = train_one_v1(cfg, out / "ppo_v1" / "seed_0", job["seed"], resume=getattr(args, "resume", False),
                           command="python -m agents run")
    reference = summary["env"]["base_law_name"]

    n_test = job["test_conditions"]
    _progress(4, total, f"evaluation on the first {n_test} test conditions: hinged, the paper's sector law, the "
                        f"reference law {reference} and this run's agent")
    task = task_of(job["env_id"])
    conds = load_split(args.preset, task, job["difficulty"], SPLITS[2])[:n_test]
    names = {"hinged": "hinged", "sector (paper)": "sector", f"{reference} (reference)": reference,
             "ppo (this run)": f"ppo:{out / 'ppo_v1' / 'seed_0'}"}
    factories = {label: v1_policy_factory(name, args.preset, task, job["difficulty"]) for label, name in names.items()}
    records = evaluate_v1(factories, env_id=job["env_id"], env_kwargs={"preset": args.preset,
                                                                      "difficulty": job["difficulty"]},
                          conditions=conds, seeds=[0])
    rows = summarize_v1(records)
    plots = [curves.plot({"ppo (this run)": [out / "ppo_v1" / "seed_0"]}, out / "learning_curve.png",
                         "this run's learning curve on the validation split"),
             v1_score_plot(records, out / "scores_by_condition.png"),
             v1_schedule_plot(factories, job["env_id"], job["difficulty"], args.preset, conds[0],
                              out / "stiffness_vs_azimuth.png")]

    _progress(5, total, "report")
    lines = [f"# rotor-sles report: {preset.name}", "", preset.description, "",
             "## Blade frequencies (per rev, Hz in brackets)", "", "| mode | C = 0 | C = C_max |", "|---|---|---|"]
    locked_by_label = dict(zip(locked.labels, zip(locked.per_rev, locked.freq_hz, strict=True), strict=True))
    for label, nu, hz in zip(free.labels, free.per_rev, free.freq_hz, strict=True):
        lk = locked_by_label.get(label)
        lines.append(f"| {label} | {nu:.3f} ({hz:.2f} Hz) | " + (f"{lk[0]:.3f} ({lk[1]:.2f} Hz) |" if lk else "- |"))
    lines += ["", f"![fan plot]({fan_png.name})", "", f"## Trimmed rotor at {v:g} km/h", "",
              "| law | θ0.75 ° | θ1c ° | θ1s ° | α_s ° | stall area | margin 0.98 ° | peak root moment kN·m "
              "| converged |",
              "|---|---|---|---|---|---|---|---|---|"]
    for law, (tr, s) in trims.items():
        c = s["controls"]
        lines.append(f"| {law} | {c['collective_deg']:.2f} | {c['cyclic_lateral_deg']:.2f} | "
                     f"{c['cyclic_longitudinal_deg']:.2f} | {c['shaft_pitch_deg']:.2f} | "
                     f"{s['stall_area_fraction']:.4f} | "
                     f"{s['stall_margin_min_deg']['0.98']:.2f} | {s['root_moment_peak_Nm'] / 1e3:.1f} | "
                     f"{tr.trim_converged} |")
    lines += ["", f"## Short training run on {job['env_id']} ({summary['env_steps']} env steps, "
              f"{summary['wall_time_s']:.0f} s)", "",
              f"PPO sets offsets on the reference fixed law `{reference}` once a revolution (agents/revolution.py); at "
              f"step 0 it is that law exactly (validation score {summary['base_law_validation_score']:.4f}; the "
              f"best checkpoint scored {summary['best_mean_reward']:.4f} on the validation split's first "
              f"{job['eval_conditions']} conditions). A smoke-sized run, not a result: docs/results.md and "
              "docs/baselines.md hold the results.", "",
              f"## Evaluation on the first {n_test} test conditions ({job['difficulty']}, window: the last 12 of 24 "
              "revolutions)", "", markdown_table_v1(rows)]
    lines += [f"![{p.stem}]({p.name})" for p in plots]
    lines += ["", f"_Made in {time.perf_counter() - t0:.0f} s by `rotor-env run`._", ""]
    report = atomic_write_text(out / "report.md", "\n".join(lines))
    atomic_write_text(out / "results.json", json.dumps({"env_id": job["env_id"], "difficulty": job["difficulty"],
                                                        "results": rows}, indent=2, default=str) + "\n")
    print(f"wrote {report}")
    return 0


def v1_score_plot(records, path: Path) -> Path:
    """The window score of each policy on each test condition (lines join one policy's conditions)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rotor_env.io_utils import atomic_savefig

    fig, ax = plt.subplots(figsize=(7, 4))
    for name in dict.fromkeys(r.policy for r in records):
        rs = sorted((r for r in records if r.policy == name), key=lambda r: r.condition_index)
        ax.plot([r.condition_index for r in rs], [r.reward_mean for r in rs], "o-", label=name)
    ax.set_xlabel("test condition")
    ax.set_ylabel("window score per step (higher is better)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    atomic_savefig(fig, path, dpi=110)
    plt.close(fig)
    return path


def v1_schedule_plot(factories, env_id: str, difficulty: str, preset: str, condition: dict, path: Path) -> Path:
    """Blade 1's commanded stiffness against its azimuth over the episode's last revolution, each policy flown on
    one condition: what each schedule does physically."""
    import math

    import gymnasium as gym
    import matplotlib
    import numpy as np
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rotor_env.io_utils import atomic_savefig

    from .base import PolicyContext
    from .revolution import steps_per_revolution

    env = gym.make(f"rotor_env:{env_id}", preset=preset, difficulty=difficulty)
    ctx = PolicyContext.from_env(env)
    am, nb = ctx.action_map, ctx.n_blades
    per_rev = steps_per_revolution(ctx)
    fig, ax = plt.subplots(figsize=(7, 4))
    for (name, make), ls in zip(factories.items(), ("-", "--", "-.", ":", "-", "--"), strict=False):
        pol = make(ctx)
        obs, _ = env.reset(seed=0, options={"condition": dict(condition)})
        pol.reset(0)
        trace = []
        for _ in range(env.unwrapped.episode_steps):
            a = pol.act(obs)
            psi = float(ctx.blade_azimuths(obs)[0]) + 0.5 * math.radians(ctx.control_interval_deg)
            trace.append((math.degrees(psi) % 360.0, float(am.stiffness(am.unit_command(a, nb))[0])))
            obs, _, term, trunc, _ = env.step(a)
            if term or trunc:
                break
        last = sorted(trace[-per_rev:])
        ax.step([p for p, _ in last], [c / 1e3 for _, c in last], where="mid", ls=ls, lw=2 if ls == "-" else 1.5,
                label=name)
    env.close()
    ax.set_xlabel("blade azimuth ψ, deg (0 = tail, 90 = advancing)")
    ax.set_ylabel("commanded lock stiffness, kN·m/rad")
    ax.set_xticks(np.arange(0, 361, 90))
    ax.legend(fontsize=8)
    fig.tight_layout()
    atomic_savefig(fig, path, dpi=110)
    plt.close(fig)
    return path
