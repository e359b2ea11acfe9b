"""Seed 000 (SLES), Version II (mi8_v2) at 360 and 400 km/h, the stiffer blade with the swept tip (figs. 16-19), and
the headline: the speed to which each configuration stays out of stall.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from rotor_env.config import Preset, load_preset
from rotor_env.physics.loads import BL
from rotor_env.sim.analysis import stall_free_speed
from rotor_env.sim.simulator import FlightCondition, Simulator
from rotor_env.sim.trim import TRIM_GRID_SPEEDS_KMH, speed_march

from .report import Ctx, Row, case, pct, pyplot, save_png, table
from .runs import trimmed_run

V2_CONFIGS = ("mi8_v1", "mi8_v2", "mi8_v2_stiff_swept")
V2_LAWS = (("hinged", "hinged", None), ("SLES spring", "sector", "spring"), ("SLES hydraulic", "sector", "hydraulic"))


def _march(preset: Preset, speeds: list[float], law: str, lm: str | None, log, stop_after_fail: bool) -> dict:
    """{speed: (TrimResult, Simulator, SimResult, metrics)}: :func:`rotor_env.sim.trim.speed_march` of
    :func:`validation.runs.trimmed_run`; a speed counts as reached when its trim converged and its run did not
    diverge."""
    def step(v, prev):
        e = trimmed_run(preset, v, law, lm, warm=None if prev is None else prev[0])
        log(f"    {preset.name} {v:5.0f} km/h {law:6s} {lm or '':9s} {'ok' if ok(e) else 'FAILED'}")
        return e

    def ok(e):
        return e[0].trim_converged and e[3] is not None
    return speed_march(speeds, step, accept=ok, stop_after_fail=stop_after_fail)


@case("v2", "Seed 000, Version II (mi8_v2) at 360 and 400 km/h, the stiffer blade with the swept tip (figs. 16-19), "
      "and the headline: speed to which each configuration stays out of stall")
def case_v2(ctx: Ctx) -> tuple[str, list[Row]]:
    """mi8_v1, mi8_v2, mi8_v2_stiff_swept speed-marched over 250-420 km/h; figs. 16-19 and the headline.

    Longer than 120 lines on purpose: a case reads top to bottom as its report section (runs, figures, the
    rows with their criteria, the prose); the row texts and the body template are most of it, and splitting
    them would only pass their dozens of shared numbers around."""
    plt = pyplot()
    grid = list(TRIM_GRID_SPEEDS_KMH)
    speeds = {"mi8_v1": grid, "mi8_v2": grid,
              "mi8_v2_stiff_swept": [330.0, 360.0, 380.0, 400.0, 420.0] if ctx.quick else grid}
    data = {}
    for name in V2_CONFIGS:
        p = load_preset(name)
        for lab, law, lm in V2_LAWS:
            # the shipped grid holds mi8_v1 and mi8_v2; the stiff-swept variant is trimmed here (stop at its
            # first failed trim: the speeds above it cannot be flown)
            data[(name, lab)] = _march(p, speeds[name], law, lm, ctx.log,
                                       stop_after_fail=(name == "mi8_v2_stiff_swept"))

    def m_at(name, lab, v):
        e = data[(name, lab)].get(v)
        return e[3] if e is not None and e[0].trim_converged else None

    sw = load_preset("mi8_v2_stiff_swept")
    sim_sw = Simulator(sw, FlightCondition.level(sw, 100.0))
    swept_used = bool(np.any(sim_sw.swept_elements))

    # α curves at 360 and 400 km/h (figs. 16-19)
    figs = {}
    for v, members in ((360.0, [("mi8_v2", lab) for lab, _, _ in V2_LAWS]),
                       (400.0, [("mi8_v2", lab) for lab, _, _ in V2_LAWS]
                        + [("mi8_v2_stiff_swept", lab) for lab, _, _ in V2_LAWS])):
        for st in ("0.98", "0.91"):
            fig, ax = plt.subplots(figsize=(6.4, 3.8))
            crit_drawn = False
            for name, lab in members:
                e = data[(name, lab)].get(v)
                if e is None or e[3] is None:
                    continue
                tr, sim, res, _m = e
                sl = res.last_revs(1)
                a, mg = sim.station_alpha_margin(res, float(st))
                p_ = np.degrees(res.blade[sl, 0, BL.PSI])
                o = np.argsort(p_)
                ls = "-" if name == "mi8_v2" else "--"
                tag = "" if tr.trim_converged else " (trim FAILED)"
                line, = ax.plot(p_[o], np.degrees(a[sl, 0])[o], ls, lw=1.5, label=f"{name} {lab}{tag}")
                if not crit_drawn:
                    ax.plot(p_[o], np.degrees(a[sl, 0] + mg[sl, 0])[o], ":", color="k", lw=1, label="α_crit(M)")
                    crit_drawn = True
            ax.set_xlim(0, 360)
            ax.set_xticks(range(0, 361, 90))
            ax.set_xlabel("azimuth ψ, deg")
            ax.set_ylabel(f"α at r/R = {st}, deg")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
            fig_no = {(360.0, "0.98"): 16, (360.0, "0.91"): 17, (400.0, "0.98"): 18, (400.0, "0.91"): 19}[(v, st)]
            ax.set_title(f"{v:.0f} km/h, trimmed (seed 000 fig. {fig_no})", fontsize=9)
            figs[(v, st)] = save_png(fig, ctx.fig(f"v2_alpha_{st.replace('.', '')}_{v:.0f}"))

    # headline: margin at 0.98 against speed
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    head = {}
    for name in V2_CONFIGS:
        for lab, _, _ in V2_LAWS:
            d = data[(name, lab)]
            vs = sorted(d)
            mg98 = [(d[v][3]["stall_margin_min_deg"]["0.98"] if d[v][0].trim_converged and d[v][3] else None)
                    for v in vs]
            mg91 = [(d[v][3]["stall_margin_min_deg"]["0.91"] if d[v][0].trim_converged and d[v][3] else None)
                    for v in vs]
            sa = [(d[v][3]["stall_area_fraction"] if d[v][0].trim_converged and d[v][3] else None) for v in vs]
            head[(name, lab)] = (stall_free_speed(vs, mg98), stall_free_speed(vs, mg91),
                                 max([v for v, m in zip(vs, mg98, strict=True) if m is not None], default=None))
            ls = {"hinged": ":", "SLES spring": "-", "SLES hydraulic": "--"}[lab]
            col = {"mi8_v1": "C0", "mi8_v2": "C1", "mi8_v2_stiff_swept": "C2"}[name]
            ok = [(v, m, s) for v, m, s in zip(vs, mg98, sa, strict=True) if m is not None]
            if ok:
                axes[0].plot([x[0] for x in ok], [x[1] for x in ok], ls, color=col, marker=".", label=f"{name} {lab}")
                axes[1].plot([x[0] for x in ok], [100 * x[2] for x in ok], ls, color=col, marker=".")
    axes[0].axhline(0, color="k", lw=0.8)
    axes[0].set_ylim(-12, 6)
    axes[0].set_ylabel("min stall margin at r/R 0.98, deg")
    axes[1].set_ylabel("stall area fraction, %")
    axes[1].set_ylim(0, 15)
    for ax in axes:
        ax.set_xlabel("speed, km/h")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncol=1)
    axes[0].set_title("trimmed; SLES switched on from 300 km/h (preset)", fontsize=9)
    figs["headline"] = save_png(fig, ctx.fig("v2_headline"))

    # which of the two changes does what (the seed gives neither number): stiffness alone, sweep alone
    v2p = load_preset("mi8_v2")
    parts = {"mi8_v2": v2p,
             "sweep only": v2p.replace(blade=dataclasses.replace(v2p.blade, tip_sweep_deg=sw.blade.tip_sweep_deg,
                                                                 tip_sweep_start_r_over_R=sw.blade.tip_sweep_start_r_over_R)),
             "stiffer only": sw.replace(blade=dataclasses.replace(sw.blade, tip_sweep_deg=0.0)),
             "stiffer + swept": sw}
    dec, dec_rows = {}, []
    dec_speeds = [400.0] if ctx.quick else [340.0, 360.0, 380.0, 400.0]
    for nm, pp in parts.items():
        for lab, law, lm in V2_LAWS[:2]:
            d = _march(pp, [340.0] + dec_speeds if ctx.quick else dec_speeds, law, lm, ctx.log, stop_after_fail=True)
            dec[(nm, lab)] = d
            for v in dec_speeds:
                e = d.get(v)
                if e is None or e[3] is None or not e[0].trim_converged:
                    dec_rows.append([nm, lab, f"{v:.0f}", "no trim", "", "", "", ""])
                    continue
                m = e[3]
                dec_rows.append([nm, lab, f"{v:.0f}", f"{m['stall_margin_min_deg']['0.98']:+.1f}",
                                 f"{m['stall_margin_min_deg']['0.91']:+.1f}", pct(m["stall_area_fraction"], 1),
                                 f"{m['controls']['collective_deg']:.2f}", f"{m['power_kW']:.0f}"])

    def dm(nm, v=400.0, lab="SLES spring"):
        e = dec[(nm, lab)].get(v)
        return None if e is None or e[3] is None or not e[0].trim_converged else e[3]
    dtxt = "; ".join(f"{nm} {dm(nm)['stall_margin_min_deg']['0.98']:+.1f}°" for nm in parts if dm(nm) is not None)
    ms_h, m2_h = dm("sweep only", lab="hinged"), dm("mi8_v2", lab="hinged")
    dcol = ("" if ms_h is None or m2_h is None else
            f"{ms_h['controls']['collective_deg'] - m2_h['controls']['collective_deg']:+.1f}°")

    rows = []

    def mar(name, lab, v, st):
        m = m_at(name, lab, v)
        return None if m is None else m["stall_margin_min_deg"][st]

    def mtxt(name, lab, v):
        m = m_at(name, lab, v)
        if m is None:
            return "no trim"
        return (f"margin 0.98 {m['stall_margin_min_deg']['0.98']:+.1f}°, "
                f"0.91 {m['stall_margin_min_deg']['0.91']:+.1f}°, "
                f"α_max 0.98 {m['max_alpha_deg']['0.98']:.1f}°")

    h360 = mar("mi8_v2", "hinged", 360.0, "0.98")
    rows.append(Row("000 figs. 16-17", "mi8_v2 at 360 km/h without SLES: in retreating-blade stall (implied: 360 km/h "
                    "is reached 'due to the stall elimination')", "stalled", mtxt("mi8_v2", "hinged", 360.0),
                    "not yet" if h360 is None else ("yes" if h360 < 0 else "no"),
                    "criterion: margin < 0 at r/R 0.98"))
    for lab in ("SLES spring", "SLES hydraulic"):
        a98, a91 = mar("mi8_v2", lab, 360.0, "0.98"), mar("mi8_v2", lab, 360.0, "0.91")
        rows.append(Row("000 figs. 16-17", f"mi8_v2 at 360 km/h with SLES ({lab.split()[1]} lock): out of stall at "
                        "r/R 0.98 and 0.91", "margin ≥ 0 at both", mtxt("mi8_v2", lab, 360.0),
                        "not yet" if a98 is None else ("yes" if min(a98, a91) >= 0 else ("partly" if max(a98, a91) >= 0
                                                                                         else "no")),
                        "the 0.91 station clears, the tip does not: the same limited α reduction as at 330 km/h "
                        "(section v1_330: the locked blade loses its flap-velocity relief)"))
        b98 = mar("mi8_v2", lab, 400.0, "0.98")
        b91 = mar("mi8_v2", lab, 400.0, "0.91")
        rows.append(Row("000 figs. 18-19", f"mi8_v2 at 400 km/h with SLES ({lab.split()[1]}): stall at the tip and at "
                        "r/R 0.91", "stalled at both", mtxt("mi8_v2", lab, 400.0),
                        "not yet" if b98 is None else ("yes" if max(b98, b91) < 0 else "partly"),
                        "criterion: margin < 0 at both stations"))
    h400 = m_at("mi8_v2", "hinged", 400.0)
    rows.append(Row("000 sec. 5.3", "mi8_v2 at 400 km/h without SLES: 'angles of attack very great'", "very great",
                    mtxt("mi8_v2", "hinged", 400.0), "not yet" if h400 is None else
                    ("yes" if h400["stall_margin_min_deg"]["0.98"] < -5 else "partly"),
                    "criterion: margin below −5° at r/R 0.98"))
    for lab in ("SLES spring", "SLES hydraulic"):
        c98, c91 = mar("mi8_v2_stiff_swept", lab, 400.0, "0.98"), mar("mi8_v2_stiff_swept", lab, 400.0, "0.91")
        v98 = mar("mi8_v2", lab, 400.0, "0.98")
        rows.append(Row("000 figs. 18-19", f"stiffer blade + swept tip at 400 km/h with SLES ({lab.split()[1]}): the "
                        "blade leaves the stall", "margin ≥ 0",
                        mtxt("mi8_v2_stiff_swept", lab, 400.0)
                        + ("" if v98 is None or c98 is None else f" (mi8_v2: {v98:+.1f}°)"),
                        "not yet" if c98 is None else ("yes" if min(c98, c91) >= 0 else
                                                       ("partly" if v98 is not None and c98 > v98 + 0.5 else "no")),
                        ("swept tip modelled (simple sweep theory, docs/simulator.md: blade.tip_sweep_deg "
                         f"{sw.blade.tip_sweep_deg:.0f}° from r/R {sw.blade.tip_sweep_start_r_over_R:.2f}, "
                         f"{int(np.sum(sim_sw.swept_elements))} of {sim_sw.swept_elements.size} elements). "
                         if swept_used else "the simulator does not use blade.tip_sweep_deg yet. ")
                        + f"Split at 400 km/h (SLES spring, margin at 0.98): {dtxt}. The stiffer blade helps a little "
                        "(the seed's mechanism: a larger equivalent hinge offset); the sweep hurts: it relieves only "
                        "the "
                        "advancing tip (normal Mach, power), while its lift per streamwise α (∝ cos Λ) and normal-"
                        f"section dynamic pressure cost lift that the trim restores with collective ({dcol} at "
                        "400 km/h "
                        "hinged), raising the retreating α. Radial-flow stall delay, which swept tips are credited "
                        "with, is not modelled (docs/simulator.md). Neither the EI factor 1.5 nor the 20° sweep is "
                        "the seed's (chosen, docs/presets.md)"))
    seed_head = {("mi8_v1", "hinged"): "< 330 (deep stall at 330)", ("mi8_v1", "SLES spring"): "≥ 330",
                 ("mi8_v1", "SLES hydraulic"): "≥ 330", ("mi8_v2", "hinged"): "< 360 (implied)",
                 ("mi8_v2", "SLES spring"): "≥ 360, < 400", ("mi8_v2", "SLES hydraulic"): "≥ 360, < 400",
                 ("mi8_v2_stiff_swept", "hinged"): "not stated", ("mi8_v2_stiff_swept", "SLES spring"): "≥ 400",
                 ("mi8_v2_stiff_swept", "SLES hydraulic"): "≥ 400"}
    lo_hi = {("mi8_v1", "hinged"): (None, 330), ("mi8_v1", "SLES spring"): (330, None),
             ("mi8_v1", "SLES hydraulic"): (330, None), ("mi8_v2", "hinged"): (None, 360),
             ("mi8_v2", "SLES spring"): (360, 400), ("mi8_v2", "SLES hydraulic"): (360, 400),
             ("mi8_v2_stiff_swept", "hinged"): (None, None), ("mi8_v2_stiff_swept", "SLES spring"): (400, None),
             ("mi8_v2_stiff_swept", "SLES hydraulic"): (400, None)}
    head_rows = []
    for key, ((t98, x98), (t91, _x91), vmax) in head.items():
        lo, hi = lo_hi[key]
        if x98 is None and not t98.startswith("<"):
            ag = "not yet"
        elif lo is None and hi is None:
            ag = "-"
        else:
            val = x98 if x98 is not None else 0.0
            ok_lo = lo is None or val >= lo
            ok_hi = hi is None or val < hi
            ag = "yes" if ok_lo and ok_hi else "no"
        head_rows.append([key[0], key[1], t98, t91, "-" if vmax is None else f"{vmax:.0f}", seed_head[key], ag])
        if ag != "-":
            hinged_x = head[(key[0], "hinged")][0][1]
            gain = ("" if key[1] == "hinged" or x98 is None or hinged_x is None
                    else f"; SLES gain {x98 - hinged_x:+.0f} km/h")
            rows.append(Row("000 headline", f"{key[0]} {key[1]}: speed up to which the blade stays out of "
                            "retreating-blade stall", seed_head[key] + " km/h",
                            f"{t98} km/h (r/R 0.98), {t91} km/h (r/R 0.91){gain}", ag,
                            "threshold: the trimmed rotor's smallest stall margin at r/R 0.98 (the tip, deeper in "
                            "stall than 0.91) ≥ 0, linear between the 10 km/h trim points; SLES is switched on from "
                            "300 km/h. The SLES gain is small for the reason of section v1_330"
                            + ("; for the stiff-swept variant see the split of the two changes above"
                               if key[0] == "mi8_v2_stiff_swept" else "")))
    h1, h2 = load_preset("mi8_v1").helicopter, v2p.helicopter
    body = f"""Trimmed mi8_v1 ({h1.mass_kg:.0f} kg), mi8_v2 ({h2.mass_kg:.0f} kg, drag area {h2.drag_area_m2:g} m²) and
mi8_v2_stiff_swept (flap EI × 1.5, {sw.blade.tip_sweep_deg:.0f}° tip sweep from r/R
{sw.blade.tip_sweep_start_r_over_R:.2f}; both chosen, seed 000 gives no numbers) at 250-420 km/h, hinged and with the
half-disk law at C = 1e6 N·m/rad (spring and hydraulic lock). mi8_v1 and mi8_v2 come from the shipped trim grid;
the stiff-swept variant is trimmed here ({'quick: 330-420 km/h only' if ctx.quick else 'every 10 km/h'}), each speed
warm-started from the last. Swept tip used by the simulator: **{'yes' if swept_used else 'no'}**. Note for the
stiff variant: its F2 reaches 5/rev already at C ≈ 1.9e5 N·m/rad (docs/structure.md), so C_max = 1e6 lies past that
crossing (F2 = 5.35/rev at 1e6), not below it as for Version I.

**Headline threshold** ("out of retreating-blade stall"): the trimmed rotor's smallest stall margin on the
retreating side at r/R 0.98 is ≥ 0 (the column for 0.91 uses the same rule at that station); the speed is
interpolated linearly between the 10 km/h points. "Trim limit": highest speed with a converged trim.

{table(['configuration', 'law', 'out of stall to (0.98), km/h', 'out of stall to (0.91), km/h', 'trim limit, km/h',
         "seed 000", 'agree?'], head_rows)}

![headline]({figs['headline']})

The two changes of the stiff-swept variant taken apart (trimmed, speed-marched; margin in degrees):

{table(['variant', 'law', 'km/h', 'margin 0.98', 'margin 0.91', 'stall area', 'θ_0.75, deg', 'power, kW'], dec_rows)}

![α 0.98 at 360]({figs[(360.0, '0.98')]}) ![α 0.91 at 360]({figs[(360.0, '0.91')]})
![α 0.98 at 400]({figs[(400.0, '0.98')]}) ![α 0.91 at 400]({figs[(400.0, '0.91')]})
"""
    return body, rows
