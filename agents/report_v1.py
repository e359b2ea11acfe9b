"""docs/results.md from ``learned_<difficulty>.json`` (agents.results_v1) and the shipped baselines files: the
learned agents beside the fixed laws on the TEST split of every v1 task (issue "learned agents", items 3 and 4).

Statistics (agents.stats, Agarwal et al. 2021): per test condition the normalised score (hinged 0, the task's
reference law 1; conditions where |reference − hinged| < 5 % of |hinged| are left out of the aggregates, as in
docs/baselines.md), the IQM and mean over seeds × kept conditions with stratified-bootstrap 95 % intervals
(conditions resampled, then seeds within each: ``resample="both"``), performance profiles, and the probability of
improvement on the raw scores of all conditions. A learned set-up is all its seeds (each seed's validation-best
checkpoint); the shipped agent is one of them (the validation-best seed).

The goal's three tests (issue "learned agents", item 4), stated as computed:

1. *beats the reference*: the set-up's normalised IQM above 1 with the whole 95 % interval above 1;
2. *beats the paper's law*: the mean over conditions of (agent − paper's sector law), the agent's seeds averaged per
   condition, with its percentile-bootstrap 95 % interval over conditions entirely above 0; at the other
   difficulties the shipped agent (trained at medium) flies their test split;
3. *root moment*: the window-mean root-moment exceedance, averaged over conditions, no more than that of the
   reference law and of the paper's law (the laws it is compared with; ``EXCEEDANCE_TOL`` absorbs only rounding).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from . import stats

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "results.md"
IMG = ROOT / "docs" / "img"
EXCEEDANCE_TOL = 1e-12
LABEL = {"hinged": "hinged", "sector": "paper's sector law", "best_sector": "best_sector", "scheduled": "scheduled",
         "fourier": "fourier", "ppo": "PPO", "sac": "SAC", "recurrent_ppo": "RecurrentPPO"}


def _arr(x: Any) -> np.ndarray:
    return np.array([[np.nan if v is None else v for v in row] for row in np.atleast_2d(np.array(x, dtype=object))],
                     dtype=float)


def task_scores(t: dict[str, Any], metric: str = "score") -> dict[str, np.ndarray]:
    """{policy: (n_seeds, n_conditions)} of one task's entry: the fixed laws, every learned set-up (its seeds) and
    each shipped agent (``<name> shipped``)."""
    out = {law: _arr([m[metric]]) for law, m in t["fixed"].items()}
    for algo, g in t["learned"].items():
        out[algo] = _arr(g["metrics"][metric])
    for name, s in t.get("shipped", {}).items():
        out[f"{name} shipped"] = _arr([s["metrics"][metric]])
    return out


def _label(p: str, t: dict[str, Any]) -> str:
    """A policy's printed name in one task's tables (a shipped agent with its seed)."""
    if p.endswith(" shipped"):
        name = p[:-len(" shipped")]
        return f"{LABEL.get(name, name)} shipped (seed {t['shipped'][name]['seed']})"
    return LABEL.get(p, p)


def paired_gain(agent: np.ndarray, law: np.ndarray, n_boot: int, seed: int = 0) -> dict[str, float]:
    """Mean over conditions of (the agent's seed mean − the law) with a percentile-bootstrap 95 % interval over
    conditions (agents.stats' bootstrap, conditions resampled)."""
    d = np.nanmean(agent, axis=0) - law.mean(axis=0)
    e = stats.stratified_bootstrap_ci(d[None, :], stats.aggregate_mean, n_boot, seed=seed, resample="conditions")
    return {"value": float(e.value), "ci_low": float(e.low), "ci_high": float(e.high)}


def _ci(e: dict[str, float], f: str = "{:.3f}") -> str:
    return f"{f.format(e['value'])} [{f.format(e['ci_low'])}, {f.format(e['ci_high'])}]"


def goal_of(t: dict[str, Any], gen: dict[str, Any], algo: str, n_boot: int,
            summ: dict[str, Any] | None = None) -> dict[str, Any]:
    """The goal's three tests (module docstring) for one task and learned set-up; ``summ`` the task's
    stats.summarize of :func:`task_scores` when already computed (it is the same for every set-up of the task)."""
    sc = task_scores(t)
    summ = summ or stats.summarize(sc, reference=t["reference"], n_boot=n_boot)
    iqm = summ["policies"][algo]["iqm"]
    ex = task_scores(t, "root_moment_exceedance")
    ex_mean = {k: float(np.nanmean(v)) for k, v in ex.items()}
    paper = {"medium": paired_gain(sc[algo], sc["sector"], n_boot)}
    name = f"{algo} shipped"
    for diff, e in gen.items():
        if algo in e["agents"]:
            paper[diff] = paired_gain(_arr([e["agents"][algo]["score"]]), _arr([e["fixed"]["sector"]["score"]]),
                                      n_boot)
    return {"iqm": iqm, "beats_reference": iqm["ci_low"] > 1.0,
            "paper": paper, "beats_paper": all(p["ci_low"] > 0 for p in paper.values()),
            "exceedance": {k: ex_mean[k] for k in (algo, name, t["reference"], "sector") if k in ex_mean},
            "exceedance_ok": ex_mean[algo] <= min(ex_mean[t["reference"]], ex_mean["sector"]) + EXCEEDANCE_TOL,
            "summary": summ}


def _curve_plot(task: str, t: dict[str, Any], val_scale: tuple[float, float], out: Path, n_boot: int) -> Path:
    from .curves import band_of, plot_bands

    h, r = val_scale
    bands = {}
    for algo, g in t["learned"].items():
        curves = [(c["curve"]["env_steps"], (np.array(c["curve"]["validation_mean"]) - h) / (r - h),
                   (c["curve"]["base"] - h) / (r - h)) for c in g["runs"]]
        bands[LABEL.get(algo, algo)] = band_of(curves, n_boot)
    return plot_bands(bands, out, f"{task}: validation learning curves (95 % bootstrap band over seeds)",
                      "normalised validation score (hinged 0, reference 1)")


def _profile_plot(task: str, sc: dict[str, np.ndarray], t: dict[str, Any], out: Path,
                  n_boot: int) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rotor_env.io_utils import atomic_savefig

    ref = t["reference"]
    h, r = sc["hinged"].mean(axis=0), sc[ref].mean(axis=0)
    kept = stats.normalized_scores(h, h, r).kept
    zs = {p: stats.normalized_scores(sc[p], h, r).scores[:, kept] for p in ("sector", ref, *t["learned"])}
    # the thresholds span where the learned set-ups and the reference lie (2nd-98th percentile, 10 % margin)
    pool = np.concatenate([zs[p].ravel() for p in (ref, *t["learned"])])
    lo, hi = np.nanpercentile(pool, [2, 98])
    pad = 0.1 * max(hi - lo, 0.1)
    taus = np.linspace(lo - pad, hi + pad, 61)
    fig, ax = plt.subplots(figsize=(7, 4))
    for p, z in zs.items():
        e = stats.performance_profile(z, taus, n_boot=n_boot, resample="both")
        ax.plot(taus, e.value, label=f"{LABEL.get(p, p)} ({sc[p].shape[0]} seed{'s' if sc[p].shape[0] > 1 else ''})")
        ax.fill_between(taus, e.low, e.high, alpha=0.2)
    ax.axvline(1.0, color="k", ls=":", lw=1)
    ax.set_xlabel("normalised test score τ (hinged 0, reference 1)")
    ax.set_ylabel("fraction of runs with score > τ")
    ax.set_title(f"{task}: performance profiles on the test split ({int(kept.sum())} kept conditions)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    atomic_savefig(fig, out, dpi=110)
    plt.close(fig)
    return out


def _stiffness_plot(task: str, b: dict[str, Any], out: Path) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rotor_env.io_utils import atomic_savefig

    conds = b["conditions"]
    fig, axes = plt.subplots(1, len(conds), figsize=(4 * len(conds), 3.4), sharey=True, squeeze=False)
    for j, c in enumerate(conds):
        ax = axes[0, j]
        for name, prof in b["stiffness"].items():
            ax.plot(prof["psi_deg"][j], prof["c_over_cmax"][j], label=LABEL.get(name, name))
        ax.set_title(f"test condition {c['index']}: " + ", ".join(
            f"{c[k]:.0f} {u}" for k, u in (("speed_kmh", "km/h"), ("mass_kg", "kg"), ("altitude_m", "m")) if k in c),
            fontsize=8)
        ax.set_xlabel("blade azimuth ψ (deg)")
        ax.set_xticks([0, 90, 180, 270, 360])
    axes[0, 0].set_ylabel("lock stiffness C / C_max (blade 0)")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"{task}: the lock schedule over the episode's last revolution", fontsize=9)
    fig.tight_layout()
    atomic_savefig(fig, out, dpi=110)
    plt.close(fig)
    return out


def _behaviour_lines(task: str, b: dict[str, Any], img_rel: str) -> list[str]:
    lines = ["What the shipped PPO schedule does (agents.behaviour_v1): blade 0's lock stiffness against azimuth over "
             "the last revolution on three test conditions (the slowest, median and fastest speed), beside the "
             "reference and the paper's law:", "", f"![stiffness]({img_rel}/results_v1_stiffness_{task}.png)", ""]
    sens = b.get("sensitivity")
    if sens:
        offs = b.get("offsets") or [str(k) for k in range(len(sens["action_std"]))]
        lines += [f"What it reacts to: the mean |Δ action| when ONE observation entry is raised by one standard "
                  f"deviation, over its {sens['n_states']} decision states on the first 50 test conditions, averaged "
                  "over the group's entries (entries that never vary there left out), and the group's most "
                  "influential entry (action units: one unit is agents.revolution.default_scale's offset of that "
                  "number; first row: the action's own spread over those states):", "",
                  "| observations | entries | " + " | ".join(offs) + " | largest single entry: its |Δ| (on) |",
                  "|---|---|" + "---|" * (len(offs) + 1),
                  "| (spread of the action: its std) | | " + " | ".join(f"{x:.4f}" for x in sens["action_std"]) +
                  " | |"]
        for g, e in sens["groups"].items():
            k = int(np.argmax(e.get("max_abs_delta", e["mean_abs_delta"])))
            big = (f"`{e['largest_entry'][k]}`: {e['max_abs_delta'][k]:.4f} ({offs[k]})" if "largest_entry" in e
                   else "")
            lines.append(f"| {g} | {e['entries']} | " + " | ".join(f"{x:.4f}" for x in e["mean_abs_delta"]) +
                         f" | {big} |")
        lines.append("")
    return lines


def _task_section(task: str, t: dict[str, Any], goal: dict[str, Any], base: dict[str, Any], diff: str,
                  img_rel: str) -> list[str]:
    summ = goal["summary"]
    sc = task_scores(t)
    ex = task_scores(t, "root_moment_exceedance")
    ds = task_scores(t, "dynamic_stall_area_fraction")
    ref = t["reference"]
    ceil = base["steady_state"]["policies"].get("open_loop_ceiling")
    lines = [f"## {task} ({t['env_id']}, {diff})", "",
             f"Reference law: `{ref}`. {summ['kept_conditions']} of {summ['n_conditions']} test conditions kept "
             f"(reference worse than hinged on {len(summ['reference_worse_than_hinged'])} of them).", "",
             "| policy | seeds | normalised IQM [95 % CI] | normalised mean [95 % CI] | raw score per step | "
             "P(X > reference) | dynamic stall area | root-moment exceedance |", "|---|---|---|---|---|---|---|---|"]
    for p, v in sc.items():
        e = summ["policies"][p]
        poi = summ["probability_of_improvement"][p].get(ref)
        lines.append(f"| {_label(p, t)} | {v.shape[0]} | {_ci(e['iqm'])} | {_ci(e['mean'])} | "
                     f"{np.mean(v):.4f} | {_ci(poi, '{:.2f}') if poi else '—'} | {np.nanmean(ds[p]):.4f} | "
                     f"{np.nanmean(ex[p]):.1e} |")
    if ceil:
        lines.append(f"| open-loop ceiling (docs/baselines.md) | 1 | {_ci(ceil['iqm'])} | {_ci(ceil['mean'])} | "
                     f"{base['test_mean']['open_loop_ceiling']:.4f} | | | |")
    lines += ["", f"![profiles]({img_rel}/results_v1_profile_{task}.png) "
                  f"![curves]({img_rel}/results_v1_curves_{task}.png)", ""]
    lines += ["Training budget per set-up (each seed's validation-best checkpoint is what flies above):", "",
              "| set-up | seeds | env steps per seed (simulated, with the twins) | wall time per seed, s (median, "
              "range; an extended run's calls summed) | best checkpoint at, env steps (median) | validation: last − "
              "best earlier evaluation (normalised) | validation: gain per interval over the last three "
              "(normalised) | learning rate, log_std_init |", "|---|---|---|---|---|---|---|---|"]
    vh, vr = base["validation_mean"]["hinged"], base["validation_mean"][ref]
    for algo, g in t["learned"].items():
        walls = [r["wall_time_s"] for r in g["runs"]]
        steps = {r["env_steps"] for r in g["runs"]}
        sim = {r["simulated_env_steps"] for r in g["runs"]}
        tail = [(c["curve"]["validation_mean"][-1] - max(c["curve"]["validation_mean"][:-1])) / (vr - vh)
                for c in g["runs"]]
        # the curve's slope at the end: a flattened curve gains about nothing per evaluation interval
        slope = [(c["curve"]["validation_mean"][-1] - c["curve"]["validation_mean"][-4]) / 3 / (vr - vh)
                 for c in g["runs"] if len(c["curve"]["validation_mean"]) >= 4]
        lines.append(f"| {LABEL.get(algo, algo)} | {len(g['runs'])} | {', '.join(f'{s:,}' for s in sorted(steps))} "
                     f"({', '.join(f'{s:,}' for s in sorted(sim))}) | {np.median(walls):.0f} ({min(walls):.0f}–"
                     f"{max(walls):.0f}) | {np.median([r['best']['env_steps'] for r in g['runs']]):,.0f} | "
                     f"{np.mean(tail):+.3f} (mean over seeds) | "
                     f"{f'{np.mean(slope):+.3f} (mean over seeds)' if slope else '—'} | "
                     f"{'; '.join(sorted({_hyper(r['config'], algo) for r in g['runs']}))} |")
    if t.get("behaviour"):
        lines += [""] + _behaviour_lines(task, t["behaviour"], img_rel)
    return lines + [""]


def _hyper(config: dict[str, Any], algo: str) -> str:
    """A run's learning rate and exploration scale, the two numbers the sweeps chose (docs/agents_v1.md)."""
    lr, ls = config.get(algo, {}).get("learning_rate"), config.get("policy_kwargs", {}).get("log_std_init")
    return ", ".join(f"{v:g}" if isinstance(v, (int, float)) else "default" for v in (lr, ls))


def render(doc: dict[str, Any], md: Path | None = None, n_boot: int = 2000) -> str:
    """Write docs/results.md (``md``) and its plots from a learned_<difficulty>.json document; returns the page."""
    from rotor_env.io_utils import atomic_write_text

    from .results_v1 import baselines_of

    md = Path(md) if md else DOC
    img = md.parent / "img"
    img.mkdir(parents=True, exist_ok=True)
    diff, preset = doc["difficulty"], doc["preset"]
    shipped_baselines = baselines_of(preset, diff)
    bases = shipped_baselines["tasks"]
    goals: dict[str, dict[str, Any]] = {}
    sections: list[str] = []
    for task, t in doc["tasks"].items():
        summ = stats.summarize(task_scores(t), reference=t["reference"], n_boot=n_boot) if t["learned"] else None
        goals[task] = {algo: goal_of(t, doc["generalisation"].get(task, {}), algo, n_boot, summ)
                       for algo in t["learned"]}
        b = bases[task]
        if t["learned"]:
            _curve_plot(task, t, (b["validation_mean"]["hinged"], b["validation_mean"][t["reference"]]),
                        img / f"results_v1_curves_{task}.png", n_boot)
            first = next(iter(goals[task].values()))
            _profile_plot(task, task_scores(t), t, img / f"results_v1_profile_{task}.png", n_boot)
            if t.get("behaviour"):
                _stiffness_plot(task, t["behaviour"], img / f"results_v1_stiffness_{task}.png")
            sections += _task_section(task, t, first, b, diff, "img")
    head = ["# Results: learned lock schedules against the best fixed law on RotorSLES-v1", "",
            "Regenerated by one command from committed artifacts: **`python -m agents.results_v1`** (renders this "
            f"page from `agents/policies/{preset}/v1/learned_{diff}.json` and the baselines files); "
            "`python -m agents.results_v1 --evaluate RUNS` first flies every finished training run under RUNS and "
            "the shipped agents on the test split (the runs' commands are in the JSON). v0's results: "
            "[results_v0.md](results_v0.md).", "",
            "Every number here is on the **test split** (conditions no training, tuning or checkpoint selection saw),"
            " in the fixed window (the last 12 of 24 revolutions), one evaluation seed. "
            "The methods are in agents/report_v1.py's docstring; the learning set-up in docs/agents_v1.md.", "",
            "## The goal (issue \"learned agents\", item 4)", "",
            "| task | set-up | normalised IQM [95 % CI] | beats the reference | gain over the paper's law per step, "
            "by difficulty [95 % CI] | beats the paper's law everywhere | root-moment exceedance: agent / reference / "
            "paper's | no more than the reference and the paper's law |", "|---|---|---|---|---|---|---|---|"]
    for task, gs in goals.items():
        ref = doc["tasks"][task]["reference"]
        for algo, g in gs.items():
            order = ("easy", "medium", "hard")
            gains = "; ".join(f"{d} {_ci(g['paper'][d], '{:+.3f}')}" for d in order if d in g["paper"])
            e = g["exceedance"]
            lines_ok = "yes" if g["exceedance_ok"] else "**no**"
            head.append(f"| {task} | {LABEL.get(algo, algo)} | {_ci(g['iqm'])} | "
                        f"{'yes' if g['beats_reference'] else '**no**'} | {gains} | "
                        f"{'yes' if g['beats_paper'] else '**no**'} | {e[algo]:.1e} / {e[ref]:.1e} / "
                        f"{e['sector']:.1e} | {lines_ok} |")
    head.append("")
    page = "\n".join(head + sections + _tail(doc, shipped_baselines.get("stall_free"), n_boot)) + "\n"
    atomic_write_text(md, page)
    return page


def _tail(doc: dict[str, Any], fixed_stall_free: dict[str, Any] | None, n_boot: int) -> list[str]:
    lines = ["## Other difficulties: the agents trained at medium on the easy and hard test splits", "",
             "An agent carries its base law (the medium reference law, the same for every agent of a task) with "
             "it; that law alone is shown too, so the residual's own effect is the difference.", "",
             "| task | difficulty | agent | agent's score | its base law alone | paper's law | hinged | that "
             "difficulty's reference | agent − paper's law [95 % CI] |", "|---|---|---|---|---|---|---|---|---|"]
    for task, gen in doc["generalisation"].items():
        for diff, e in gen.items():
            for name, m in e["agents"].items():
                bl = e.get("base_law")
                gain = paired_gain(_arr([m["score"]]), _arr([e["fixed"]["sector"]["score"]]), n_boot)
                alone = f"`{bl['name']}` {np.mean(bl['metrics']['score']):.4f}" if bl else "-"
                lines.append(f"| {task} | {diff} | {LABEL.get(name, name)} | {np.mean(m['score']):.4f} | "
                             f"{alone} | {np.mean(e['fixed']['sector']['score']):.4f} | "
                             f"{np.mean(e['fixed']['hinged']['score']):.4f} | "
                             f"`{e['reference']}` {np.mean(e['fixed'][e['reference']]['score']):.4f} | "
                             f"{_ci(gain, '{:+.3f}')} |")
    sf = doc.get("stall_free")
    if sf:
        laws = {**(fixed_stall_free or {}).get("laws", {}), **sf["laws"]}
        lines += ["", "## Stall-free speed in level flight", "",
                  f"The highest speed on a {sf['grid_kmh'][2]:g} km/h grid from {sf['grid_kmh'][0]:g} km/h at and "
                  f"below which every one of the medium test split's {sf['pairs']} (mass, altitude) pairs that trims "
                  f"keeps its steady-state dynamic-stall area under {100 * sf['limit']:g} % (agents.baselines' "
                  "definition; the fixed laws' from docs/baselines.md):", "",
                  "| policy | stall-free speed |", "|---|---|"] + [
            f"| {LABEL.get(k, k)} | {v['text']} |" for k, v in laws.items()]
    wall, cmd = doc.get("wall_s", 0), doc["command"]
    walls = wall if isinstance(wall, dict) else {"all tasks": wall}
    cmds = cmd if isinstance(cmd, dict) else {"all tasks": cmd}
    lines += ["", "Evaluation (the test split flown by every policy): " + "; ".join(
        f"{k}: `{cmds.get(k, '')}`, {float(v):.0f} s" for k, v in walls.items()) + ".", ""]
    return lines
