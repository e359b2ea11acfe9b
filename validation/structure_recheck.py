"""The structural statements (seed 000 fig. 7, seed 002 Tab. 2): a short recheck of docs/structure.md with the current
code.
"""

from __future__ import annotations

from rotor_env.config import load_preset

from .report import Ctx, Row, case, table

TAB2 = {1.0: {"F0": 1.072, "F1": 2.659, "F2": 4.941, "F3": 7.497, "C0": 0.616, "C1": 3.884, "T0": 4.553, "T1": 11.191},
        0.9: {"F0": 1.076, "F1": 2.682, "F2": 4.963, "F3": 7.519, "C0": 0.675, "C1": 4.101, "T0": 4.913, "T1": 12.094}}


@case("structure", "Blade structure: seed 000 fig. 7 (resonances of the locked blade) and seed 002 Tab. 2 (recheck)")
def case_structure(ctx: Ctx) -> tuple[str, list[Row]]:
    from rotor_env.physics.modes import fan_crossings, solve_modes
    p = load_preset("mi8_v1")
    _x, _c, cr = fan_crossings(p, harmonics=[5, 8], n_per_motion=5)
    f2 = [c["c_Nm_per_rad"] for c in cr if c["label"] == "F2" and c["harmonic"] == 5]
    f3 = [c["c_Nm_per_rad"] for c in cr if c["label"] == "F3" and c["harmonic"] == 8]
    ok = bool(f2 and f3 and 1e6 < f2[0] < 1.5e6 and 1e6 < f3[0] < 1.5e6)
    rows = [Row("000 fig. 7", "F2 and F3 (2nd, 3rd flap bending) reach 5/rev and 8/rev at a stiffness slightly above "
                "1e6 N·m/rad", "slightly above 1e6",
                f"F2 = 5/rev at {f2[0]:.3g}, F3 = 8/rev at {f3[0]:.3g} N·m/rad" if f2 and f3 else "no crossing",
                "yes" if ok else "no", "fitted by scripts/calibrate_mi8.py (docs/structure.md § 3): a calibration "
                "target, so agreement is by construction; criterion 1e6 < C < 1.5e6")]
    hl = load_preset("hingeless_6blade")
    errs, trows = [], []
    for frac, tab in TAB2.items():
        got = solve_modes(hl, omega_fraction=frac).by_label()
        for lab, ref in tab.items():
            e = got[lab] / ref - 1.0
            errs.append(abs(e))
            trows.append([f"{frac:.0%}", lab, f"{ref:.3f}", f"{got[lab]:.3f}", f"{100 * e:+.2f} %"])
    worst = max(errs)
    rows.append(Row("002 Tab. 2", "modal frequencies F0-F3, C0, C1, T0, T1 at 100 % and 90 % rotor speed",
                    "Tab. 2", f"worst error {100 * worst:.2f} % over the 16 entries", "yes" if worst <= 0.03 else "no",
                    "fitted within physical bounds (docs/structure.md § 3, criterion 3 %); the torsion modes' speed "
                    "dependence cannot be followed exactly (propeller moment gives a Southwell coefficient of 1)"))
    body = f"""A recheck of docs/structure.md with the current code: the fan crossings of mi8_v1
(rotor_env.physics.modes.fan_crossings) and Tab. 2 of seed 002 for hingeless_6blade (solve_modes at 100 % and
90 % rotor
speed).

{table(['Ω', 'mode', 'Tab. 2', 'model', 'error'], trows)}
"""
    return body, rows
