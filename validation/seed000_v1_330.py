"""Seed 000 (SLES), Version I (mi8_v1) at 330 km/h: the hinged rotor against the half-disk sector law, figs. 8-15."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from rotor_env.config import load_preset
from rotor_env.sim.analysis import alpha_budget

from .report import Ctx, Row, case, kNm, pct, table
from .runs import sector_variant, trimmed_run

V1_RUNS = (("hinged", "hinged", None), ("sector, spring", "sector", "spring"),
           ("sector, hydraulic", "sector", "hydraulic"))


@case("v1_330", "Seed 000, Version I (mi8_v1) at 330 km/h: hinged rotor against the half-disk sector law, "
      "figs. 8-15")
def case_v1_330(ctx: Ctx) -> tuple[str, list[Row]]:
    """mi8_v1 at 330 km/h: hinged, sector law with the spring and the hydraulic lock; figs. 8-15.

    Longer than 120 lines on purpose: a case reads top to bottom as its report section (runs, figures, the
    rows with their criteria, the prose); the row texts and the body template are most of it, and splitting
    them would only pass their dozens of shared numbers around."""
    from rotor_env.cli.simulate import write_plots
    p = load_preset("mi8_v1")
    C = p.lock.c_max_Nm_per_rad
    out, runs = {}, []
    for lab, law, lm in V1_RUNS:
        tr, sim, res, m = trimmed_run(p, 330.0, law, lm)
        out[lab] = (tr, sim, res, m)
        runs.append((lab, res, sim))
    h, sp, hy = (out[k][3] for k in ("hinged", "sector, spring", "sector, hydraulic"))
    trs = {k: v[0] for k, v in out.items()}
    conv = all(t.trim_converged for t in trs.values())
    plots = Path(write_plots(runs, ctx.tmp / "v1", f"mi8_v1, {p.helicopter.mass_kg:.0f} kg, 330 km/h, trimmed; "
                             f"sector C = {C:.0e} N·m/rad")[0]).parent
    figs = {}
    for name in ("alpha_098", "alpha_091", "flapping", "pitch", "root_moment", "moment_054", "hinge_moment",
                 "roll_moment"):
        figs[name] = ctx.copy_plot(plots / f"sim_{name}.png", f"v1_330_{name}")
    for lab in ("hinged", "sectorspring", "sectorhydraulic"):
        figs[f"disk_{lab}"] = ctx.copy_plot(plots / f"sim_disk_margin_{lab}.png", f"v1_330_disk_margin_{lab}")

    # α budget at the azimuths of the worst tip margins (why the tip stays stalled)
    bud = {lab: {ps: alpha_budget(p, out[lab][0], out[lab][1], out[lab][2], ps) for ps in (270.0, 300.0)}
           for lab in out}
    dth = bud["sector, spring"][270.0]["theta"] - bud["hinged"][270.0]["theta"]
    din = bud["sector, spring"][270.0]["inflow"] - bud["hinged"][270.0]["inflow"]
    dal = bud["sector, spring"][270.0]["alpha"] - bud["hinged"][270.0]["alpha"]
    d_th1c = math.degrees(trs["sector, spring"].controls["cyclic_lateral_rad"]
                          - trs["hinged"].controls["cyclic_lateral_rad"])
    d_th1s = math.degrees(trs["sector, spring"].controls["cyclic_longitudinal_rad"]
                          - trs["hinged"].controls["cyclic_longitudinal_rad"])
    # sensitivity: the same half disk 30° earlier in phase (the sweeps section varies this systematically)
    _, _, _, mph = trimmed_run(sector_variant(p, start_deg=150.0, end_deg=330.0), 330.0, "sector", "spring",
                               warm=trs["hinged"], ladder=True)
    ph_txt = ("" if mph is None else
              f" The same law 30° earlier (150°-330°) gives margin {mph['stall_margin_min_deg']['0.98']:+.1f}° and "
              f"stall area {pct(mph['stall_area_fraction'])} (root {kNm(mph['root_moment_peak_Nm'])}): the "
              f"sector's phase matters more than its level.")

    rows: list[Row] = []
    mh98, ms98, my98 = (x["stall_margin_min_deg"]["0.98"] for x in (h, sp, hy))
    mh91, ms91, my91 = (x["stall_margin_min_deg"]["0.91"] for x in (h, sp, hy))
    rows.append(Row("000 fig. 8", "hinged rotor at 330 km/h: retreating tip (r/R 0.98) in deep stall",
                    "deep stall (α well above α_crit near ψ = 270°)",
                    f"α_max {h['max_alpha_deg']['0.98']:.1f}°, margin {mh98:+.1f}° at ψ = "
                    f"{h['psi_min_margin_deg']['0.98']:.0f}°; stall area {pct(h['stall_area_fraction'])}",
                    "yes" if mh98 <= -2.0 else ("partly" if mh98 < 0 else "no"),
                    "criterion: margin ≤ −2° (deep). The 12,000 kg mass was chosen in the trim issue for this "
                    "(docs/trim.md: 11,100 kg gives −1.9°)."))
    for lab, m_, mm in (("spring", sp, ms98), ("hydraulic", hy, my98)):
        rows.append(Row("000 fig. 8", f"sector law C = 1e6 ({lab} lock): the tip leaves the stall",
                        "margin ≥ 0 at C = 1e6",
                        f"α_max {m_['max_alpha_deg']['0.98']:.1f}°, margin {mm:+.1f}° (hinged {mh98:+.1f}°); "
                        f"stall area {pct(m_['stall_area_fraction'])} (hinged {pct(h['stall_area_fraction'])})",
                        "yes" if mm >= 0 else ("partly" if mm > mh98 + 0.25 else "no"),
                        (f"the valve freezes the hinge at its angle on entry (near the coning), so it carries "
                         f"only the moment of the flapping away from that angle (root peak "
                         f"{kNm(m_['root_moment_peak_Nm'])}, against {kNm(sp['root_moment_peak_Nm'])} for the "
                         f"spring); the margin improves by {mm - mh98:+.1f}°"
                         if lab == "hydraulic" else
                         f"the trim moves θ1c by {d_th1c:+.1f}° and θ1s by {d_th1s:+.1f}°; at ψ = 270° the pitch "
                         f"at r/R 0.98 falls {dth:+.1f}° but the inflow angle falls {din:+.1f}° (the locked blade "
                         f"no longer flaps up on the retreating side, the relief seed 000 sec. 1 describes), "
                         f"net α {dal:+.1f}° there; the worst margin moves from ψ = "
                         f"{h['psi_min_margin_deg']['0.98']:.0f}° to {m_['psi_min_margin_deg']['0.98']:.0f}°. "
                         "Stiffer locks do not remove it (section 'sweeps')." + ph_txt)))
    rows.append(Row("000 fig. 9", "r/R 0.91 (high-lift section) also leaves the stall with SLES",
                    "margin ≥ 0 with SLES",
                    f"margin hinged {mh91:+.1f}°, spring {ms91:+.1f}°, hydraulic {my91:+.1f}°",
                    "yes" if min(ms91, my91) >= 0 and mh91 < 0 else ("partly" if max(ms91, my91) >= 0 else "no"),
                    "the 0.91 station is only just stalled on the hinged rotor (α_crit of the NACA 23012 "
                    "stand-in is higher than the tip section's), so the lock's small α change suffices there"))
    rows.append(Row("000 figs. 8-9", "the tip (0.98) is deeper in stall than 0.91", "yes (both laws)",
                    f"margin 0.98 − 0.91: hinged {mh98 - mh91:+.1f}°, spring {ms98 - ms91:+.1f}°, "
                    f"hydraulic {my98 - my91:+.1f}°",
                    "yes" if max(mh98 - mh91, ms98 - ms91, my98 - my91) < 0 else "no",
                    "lower α_crit of the tip section at the same Mach, and α peaks near the tip"))
    fr = {k: out[k][3] for k in out}
    rows.append(Row("000 fig. 10", "SLES reduces the flapping drastically (spring lock)",
                    "drastic reduction",
                    f"peak-to-peak over the revolution {h['flap_peak_to_peak_deg']:.1f}° → "
                    f"{sp['flap_peak_to_peak_deg']:.1f}°; on the locked half {h['flap_ptp_retreating_deg']:.1f}° → "
                    f"{sp['flap_ptp_retreating_deg']:.1f}°, mean {h['flap_mean_deg']:.1f}° → "
                    f"{sp['flap_mean_deg']:.1f}°",
                    "yes" if sp["flap_peak_to_peak_deg"] < 0.5 * h["flap_peak_to_peak_deg"] else "no",
                    "the spring holds the blade about the hub plane (β_ref = 0): on the locked half it is pulled "
                    f"from the coning (~{h['flap_mean_deg']:.0f}°) to ~0°, and released at the sector's end it "
                    "swings up on the advancing side; the seed's calculation presumably holds it about a reference "
                    "near the coning (its eq. 5 leaves the reference open)"))
    rows.append(Row("000 fig. 10", "SLES reduces the flapping drastically (hydraulic lock)",
                    "drastic reduction",
                    f"peak-to-peak over the revolution {h['flap_peak_to_peak_deg']:.1f}° → "
                    f"{hy['flap_peak_to_peak_deg']:.1f}°; on the locked half {h['flap_ptp_retreating_deg']:.1f}° → "
                    f"{hy['flap_ptp_retreating_deg']:.1f}°",
                    "yes" if hy["flap_peak_to_peak_deg"] < 0.5 * h["flap_peak_to_peak_deg"] else
                    ("partly" if hy["flap_ptp_retreating_deg"] < 0.5 * h["flap_ptp_retreating_deg"] else "no"),
                    "the valve freezes the hinge at its angle on entry, so the flapping on the locked half all "
                    "but stops; the free half flaps as before, so the full-revolution peak-to-peak stays"))
    pit = [(k, out[k][0].controls["collective_rad"], fr[k]["pitch_270_deg"], fr[k]["pitch_max_deg"]) for k in out]
    dcol = [math.degrees(c - pit[0][1]) for _, c, _, _ in pit[1:]]
    rows.append(Row("000 fig. 11", "the required blade settings (pitch) decrease with SLES", "decrease",
                    "θ_0.75 " + ", ".join(f"{k} {math.degrees(c):.2f}°" for k, c, _, _ in pit)
                    + "; pitch at ψ = 270° " + ", ".join(f"{x:.1f}°" for _, _, x, _ in pit)
                    + "; peak pitch " + ", ".join(f"{x:.1f}°" for _, _, _, x in pit),
                    "yes" if max(dcol) < 0 and all(pit[0][2] > x for _, _, x, _ in pit[1:]) else "partly",
                    f"collective {dcol[0]:+.2f}° / {dcol[1]:+.2f}° and retreating-side pitch down, as the seed "
                    f"says; but the larger lateral cyclic (θ1c {d_th1c:+.1f}°, spring) raises the pitch near "
                    f"ψ ≈ {sp['pitch_max_psi_deg']:.0f}°, so the peak setting grows for the spring lock"))
    for nm, key, seedtxt in (("root", "root_moment_peak_Nm", "increases significantly (fig. 12)"),
                             ("r/R 0.54", "moment_054_peak_Nm", "increases slightly (fig. 13)")):
        rows.append(Row("000 figs. 12-13", f"flapwise moment at the {nm} with SLES", seedtxt,
                        f"peak hinged {kNm(h[key])}, spring {kNm(sp[key])}, hydraulic {kNm(hy[key])}",
                        "", ""))
    dr = [sp["root_moment_peak_Nm"] - h["root_moment_peak_Nm"], hy["root_moment_peak_Nm"] - h["root_moment_peak_Nm"]]
    d54 = [sp["moment_054_peak_Nm"] - h["moment_054_peak_Nm"], hy["moment_054_peak_Nm"] - h["moment_054_peak_Nm"]]
    rows[-2].agree = "yes" if min(dr) > 5e3 else ("partly" if max(dr) > 5e3 else "no")
    rows[-2].why = (f"a free hinge carries no moment; the lock takes {kNm(dr[0])} (spring) and {kNm(dr[1])} "
                    "(hydraulic: only the moment of the flapping away from the frozen angle). Criterion: > 5 kN·m")
    r54 = [d / max(x, 1.0) for d, x in zip(d54, dr, strict=True)]
    rows[-1].agree = "yes" if all(0 <= d and rr < 0.25 for d, rr in zip(d54, r54, strict=True)) else (
        "partly" if any(0 <= d for d in d54) else "no")
    rows[-1].why = (f"increase {kNm(d54[0])} (spring, {100 * d54[0] / h['moment_054_peak_Nm']:+.0f} %), "
                    f"{kNm(d54[1])} (hydraulic, {100 * d54[1] / h['moment_054_peak_Nm']:+.0f} %); criterion "
                    "'slight': ≥ 0 and under a quarter of the root's increase")
    hh = [x["hinge_moment_peak_Nm"] for x in (h, sp, hy)]
    har = [np.array(x["hinge_harmonics_Nm"]) for x in (h, sp, hy)]
    dh = max(abs(hh[1] / hh[0] - 1), abs(hh[2] / hh[0] - 1))
    dharm = max(float(np.max(np.abs(har[k][1:4] - har[0][1:4]) / max(har[0][1:4].max(), 1.0))) for k in (1, 2))
    rows.append(Row("000 fig. 14", "feathering-hinge (control) moment: insignificant change in magnitude and "
                    "harmonic content", "insignificant",
                    f"peak hinged {hh[0]:.0f}, spring {hh[1]:.0f}, hydraulic {hh[2]:.0f} N·m; 1-3/rev amplitudes "
                    + "; ".join("/".join(f"{v:.0f}" for v in a[1:4]) for a in har) + " N·m",
                    "yes" if dh < 0.15 and dharm < 0.25 else ("partly" if dh < 0.3 else "no"),
                    f"criterion: peak within 15 % (here {100 * dh:.0f} %) and the 1-3/rev amplitudes within 25 % of "
                    f"the largest (here {100 * dharm:.0f} %). The hinge moment is K_pl·φ(e): torsion is driven by "
                    "c_m and the propeller moment, which the lock barely changes"))
    rr = [x["roll_moment_per_blade_270_Nm"] for x in (h, sp, hy)]
    rows.append(Row("000 fig. 15", "roll moment per blade: SLES adds a significant moment from the retreating "
                    "toward the advancing side", "significant, retreating → advancing (negative here)",
                    f"at ψ = 270°: hinged {kNm(rr[0])}, spring {kNm(rr[1])}, hydraulic {kNm(rr[2])}; mean "
                    "over the retreating half " + ", ".join(kNm(x["roll_per_blade_retreating_mean_Nm"])
                                                          for x in (h, sp, hy)),
                    "yes" if rr[1] < 1.5 * rr[0] and rr[2] < 1.5 * rr[0] else
                    ("partly" if min(rr[1:]) < 1.5 * rr[0] else "no"),
                    "sign: the roll moment is about +x, positive lifting the advancing side, so a moment acting "
                    "from the retreating toward the advancing side is negative (docs/simulator.md). Criterion: at "
                    "least 1.5 × the hinged value (which comes from the hinge offset alone) for both lock models; "
                    f"spring {rr[1] / rr[0]:.2f}×, hydraulic {rr[2] / rr[0]:.2f}× (the valve holds the coning angle "
                    "and so transmits only the moment of deviations). The hub mean stays trimmed to 0"))

    budget_rows = []
    for lab in out:
        for ps in (270.0, 300.0):
            b = bud[lab][ps]
            budget_rows.append([lab, f"{ps:.0f}", f"{b['theta']:.2f}", f"{b['phi']:+.2f}", f"{b['inflow']:.2f}",
                                f"{b['alpha']:.2f}", f"{b['beta']:.2f}"])
    ctrl_rows = [[lab, *(f"{math.degrees(t.controls[k]):.2f}" for k in
                        ("collective_rad", "cyclic_lateral_rad", "cyclic_longitudinal_rad", "shaft_pitch_rad")),
                  "yes" if t.trim_converged else "**no**",
                  ", ".join(f"{v:.0f}" for v in t.residual_vector), f"{fr[lab]['power_kW']:.0f}"]
                 for lab, t in trs.items()]
    body = f"""mi8_v1 at {p.helicopter.mass_kg:.0f} kg, 330 km/h, every rotor trimmed (rotor_env.sim.trim: vertical and
propulsive force, hub roll and pitch moment), the sector law 180°-360° with
{p.sector_law.ramp_width_deg:.0f}° cosine ramps at C = {C:.0e} N·m/rad, fully faded in; the spring lock about the
hub plane and the hydraulic lock (valve model,
docs/simulator.md). Last of two revolutions from the trimmed periodic state, blade 0 in the curves. All trims
converged: **{'yes' if conv else 'NO'}**.

{table(['rotor', 'θ_0.75, deg', 'θ1c, deg', 'θ1s, deg', 'α_s, deg', 'trimmed', 'residuals N, N, N·m, N·m',
         'power, kW'], ctrl_rows)}

Why the tip does not leave the stall — α at r/R 0.98 of blade 0 split as α = θ + φ − φ_inflow (seed 001 eq. 2;
θ: control pitch with twist at 0.98, φ: elastic tip torsion, φ_inflow = atan(U_P/U_T), which carries the flapping
velocity):

{table(['rotor', 'ψ, deg', 'θ(0.98), deg', 'φ_tip, deg', 'φ_inflow, deg', 'α, deg', 'β, deg'], budget_rows)}

On the hinged rotor the blade flaps up through the retreating side (β rises from its minimum near ψ ≈ 200°
to its maximum near 300°); that upward velocity is part of U_P and keeps α lower (seed 000 sec. 1: "the
flapping motion results in such a redistribution ..."). The locked blade loses this relief, and the trimmed
cyclic does not take back more pitch than the relief it lost. The trim puts most of the change into lateral
cyclic θ1c (cos ψ, acting at ψ = 0°/180°), not into the sin ψ offload of ψ = 270°.

![α 0.98]({figs['alpha_098']}) ![α 0.91]({figs['alpha_091']})
![flapping]({figs['flapping']}) ![pitch]({figs['pitch']})
![root moment]({figs['root_moment']}) ![0.54 moment]({figs['moment_054']})
![hinge moment]({figs['hinge_moment']}) ![roll moment]({figs['roll_moment']})

Stall-margin disk maps (seed 001 style; red = stalled; blank = reverse flow): hinged, spring, hydraulic.

![hinged]({figs['disk_hinged']}) ![spring]({figs['disk_sectorspring']}) ![hydraulic]({figs['disk_sectorhydraulic']})
"""
    return body, rows
