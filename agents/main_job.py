"""The README's main job (``make run`` = ``python -m agents run``; also ``rotor-env run``): on the embedded
default (mi8_v1), the blade's
modes and fan plot, the trimmed rotor hinged and with the sector law at 330 km/h, a short PPO training
run and an evaluation of it against the paper's sector law, written as ``OUT/report.md`` with its plots.
Everything is written atomically; each stage prints a progress line (training shows a progress bar).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from rotor_env.config import load_preset
from rotor_env.io_utils import atomic_write_text
from rotor_env.physics.constants import KMH_PER_M_S

# The embedded default: small enough for about 5 minutes on 2 cores, big enough to show every stage.
MAIN_JOB = {"speed_kmh": 330.0, "eval_speeds_kmh": (320.0, 330.0), "train_timesteps": 65536, "n_envs": 8,
            "episodes": 2, "episode_revs": 12, "warmup_revs": 6, "seed": 0}


def _progress(step: int, total: int, what: str) -> None:
    print(f"[{step}/{total}] {what}", flush=True)


def run_main_job(args: argparse.Namespace) -> int:
    from rotor_env.cli.simulate import summarize as sim_summary
    from rotor_env.cli.structure import run_fan
    from rotor_env.physics.modes import solve_modes
    from rotor_env.sim.trim import simulate_trimmed, trimmed_state

    from .evaluate import evaluate, summarize
    from .reporting import comparison_plots, markdown_table, policy_factory
    from .training import load_config, train_one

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

    _progress(3, total, f"short PPO training ({job['train_timesteps']} env steps, blade-symmetric policy)")
    cfg = load_config(None, [f"train.total_timesteps={job['train_timesteps']}", f"train.n_envs={job['n_envs']}",
                             f'env.preset="{args.preset}"', f"env.episode_revs={job['episode_revs']}"])
    summary = train_one(cfg, out / "ppo", job["seed"], resume=getattr(args, "resume", False))

    speeds = ", ".join(f"{s:g}" for s in job["eval_speeds_kmh"])
    _progress(4, total, f"evaluation against the sector law at {speeds} km/h")
    factories = {"hinged": policy_factory("hinged", args.preset), "sector": policy_factory("sector", args.preset),
                 "ppo (this run)": policy_factory(f"ppo:{out / 'ppo'}", args.preset)}
    records = evaluate(factories, env_kwargs={"preset": args.preset, "episode_revs": job["episode_revs"]},
                       speeds_kmh=job["eval_speeds_kmh"], episodes=job["episodes"], seed=100,
                       warmup_revs=job["warmup_revs"], render=True)
    rows = summarize(records)
    plots = comparison_plots(records, out)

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
    lines += ["", f"## Short PPO run ({summary['total_timesteps']} env steps, {summary['wall_time_s']:.0f} s)", "",
              "A smoke-sized run, not a result: docs/results.md holds the trained policies' evaluation.", "",
              "## Evaluation (identical seeded episodes, warm-up not scored)", "", markdown_table(rows)]
    lines += [f"![{p.stem}]({p.name})" for p in plots]
    lines += ["", f"_Made in {time.perf_counter() - t0:.0f} s by `rotor-env run`._", ""]
    report = atomic_write_text(out / "report.md", "\n".join(lines))
    atomic_write_text(out / "results.json", json.dumps({"results": rows}, indent=2) + "\n")
    print(f"wrote {report}")
    return 0
