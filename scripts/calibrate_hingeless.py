"""Fit the hingeless_6blade blade distributions to seed 002 Tab. 2 at 100 % AND 90 % rotor speed.

One set of distributions serves both speeds: there are no per-mode or per-speed factors. The blade is
described by a few smooth parameters (a root value held to r/R = 0.08, a blade value from 0.2 to 0.7,
linear to a tip value), each bounded by the plausibility range stated in PARAMS (and in
docs/structure.md). ``scipy.optimize.least_squares`` minimises the log errors of the 16 Tab. 2 entries
(8 modes x 2 speeds) from several starts; the best fit is rounded to 4 significant digits, checked
again at the default mesh, printed, and with ``--write`` written into
rotor_env/data/presets/hingeless_6blade.toml (comments kept).

    .venv/bin/python scripts/calibrate_hingeless.py            # fit and print
    .venv/bin/python scripts/calibrate_hingeless.py --write    # fit, print and update the preset
    .venv/bin/python scripts/calibrate_hingeless.py --check    # only evaluate the preset as it is

Why the torsion modes cannot both match: the uncoupled model's propeller moment gives
ν_T² = ω_T0²/Ω² + 1 exactly (Southwell coefficient 1), while Tab. 2's change from 100 % to 90 % implies
a coefficient of about 6 for T0 and T1; the best the physics allows is a balanced error of about
±1.3 % on each. The flap modes change even less with speed than a beam of plausible EI allows, which is
why the fit ends on the lower EI bound and the tip-mass upper bound (docs/structure.md).
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass

import numpy as np
from calibrate_common import blade_checks, build, load_toml, sig, write_values
from scipy.optimize import least_squares

from rotor_env.config import Preset, load_preset
from rotor_env.physics.modes import solve_modes
from rotor_env.physics.structure import DEFAULT_N_ELEMENTS

PRESET = "hingeless_6blade"

#: seed 002 Tab. 2, frequencies per rev at 100 % and 90 % of Ω = 44.4 rad/s.
TAB2: dict[float, dict[str, float]] = {
    1.0: dict(F0=1.072, F1=2.659, F2=4.941, F3=7.497, C0=0.616, C1=3.884, T0=4.553, T1=11.191),
    0.9: dict(F0=1.076, F1=2.682, F2=4.963, F3=7.519, C0=0.675, C1=4.101, T0=4.913, T1=12.094),
}

#: Stations r/R of the preset; chord, twist and airfoil at them (chord: seed 002 Tab. 1).
STATIONS = (0.0, 0.08, 0.2, 0.4, 0.7, 0.9, 1.0)
TWIST_DEG = (0.0, 0.0, -1.0, -3.0, -6.0, -8.0, -9.0)
AIRFOIL = ("naca23012",) * 4 + ("naca0012",) * 3
#: Control points of every distribution: root value to 0.08 R, blade value 0.2 R to 0.7 R, tip at 1.0.
CONTROL_X = (0.0, 0.08, 0.2, 0.7, 1.0)


@dataclass(frozen=True)
class Param:
    name: str
    initial: float
    lo: float
    hi: float
    unit: str
    why: str


#: The fit's parameters with their plausibility bounds (docs/structure.md gives the sources).
PARAMS: tuple[Param, ...] = (
    Param("clamp_radius", 0.25, 0.12, 0.40, "m", "hub arm / flexure root of a 4.9 m hingeless hub"),
    Param("m_root", 15.0, 5.0, 40.0, "kg/m", "root fitting and flexure, e..0.08 R"),
    Param("m_blade", 6.0, 3.0, 10.0, "kg/m", "Lock number 4..10 for c = 0.264 m, R = 4.91 m"),
    Param("m_tip_ratio", 0.9, 0.6, 1.3, "-", "tip mass per length over blade value"),
    Param("tip_mass", 1.0, 0.01, 3.0, "kg", "tip (tuning) weight <= ~10 % of the blade mass"),
    Param("ei_flap_root", 2.0e4, 3.0e3, 1.0e5, "N·m²", "flap flexure of the hingeless root"),
    Param("ei_flap_blade", 2.0e4, 1.0e4, 6.0e4, "N·m²", "GFRP section, c = 0.264 m, t/c = 0.12"),
    Param("ei_flap_tip_ratio", 0.7, 0.4, 1.2, "-", "tip over blade value"),
    Param("ei_lag_root", 2.0e5, 3.0e4, 3.0e6, "N·m²", "lag flexure of the root"),
    Param("ei_lag_blade", 3.0e5, 1.0e5, 2.0e6, "N·m²", "10..40 x flap EI (chord / thickness)"),
    Param("ei_lag_tip_ratio", 0.7, 0.4, 1.2, "-", "tip over blade value"),
    Param("gj_root", 1.0e4, 2.0e3, 1.0e5, "N·m²", "root (tension-torsion strap region)"),
    Param("gj_blade", 1.0e4, 3.0e3, 5.0e4, "N·m²", "closed GFRP section, 0.3..1 x flap EI"),
    Param("gj_tip_ratio", 0.8, 0.4, 1.2, "-", "tip over blade value"),
    Param("itheta_root", 0.08, 0.01, 0.3, "kg·m²/m", "root fitting / pitch housing"),
    Param("itheta_blade", 0.02, 0.008, 0.05, "kg·m²/m", "m k², k = 0.2..0.3 c about the elastic axis"),
    Param("itheta_tip_ratio", 0.8, 0.4, 1.2, "-", "tip over blade value"),
    Param("pitch_link", 2.0e4, 3.0e3, 3.0e5, "N·m/rad", "control-system stiffness at the feathering hinge"),
)
NAMES = tuple(p.name for p in PARAMS)
LO = np.array([p.lo for p in PARAMS])
HI = np.array([p.hi for p in PARAMS])


def distributions(p: np.ndarray, rounded: bool = False) -> tuple[dict, dict]:
    """([rotor] entries, [blade] entries) for a parameter vector (in PARAMS order, physical units).

    ``rounded``: 4 significant digits, as written to the preset (not while fitting: rounding would hide
    the finite-difference steps of the Jacobian)."""
    rnd = sig if rounded else float

    def _profile(root: float, blade: float, tip_ratio: float) -> list[float]:
        return [rnd(v) for v in np.interp(STATIONS, CONTROL_X, [root, root, blade, blade, blade * tip_ratio])]

    v = dict(zip(NAMES, p, strict=True))
    rotor = {"hinge_offset_m": rnd(v["clamp_radius"]), "pitch_link_stiffness_Nm_per_rad": rnd(v["pitch_link"])}
    blade = {
        "r_over_R": list(STATIONS),
        "mass_kg_per_m": _profile(v["m_root"], v["m_blade"], v["m_tip_ratio"]),
        "ei_flap_Nm2": _profile(v["ei_flap_root"], v["ei_flap_blade"], v["ei_flap_tip_ratio"]),
        "ei_lag_Nm2": _profile(v["ei_lag_root"], v["ei_lag_blade"], v["ei_lag_tip_ratio"]),
        "gj_Nm2": _profile(v["gj_root"], v["gj_blade"], v["gj_tip_ratio"]),
        "torsion_inertia_kgm2_per_m": _profile(v["itheta_root"], v["itheta_blade"], v["itheta_tip_ratio"]),
        "tip_mass_kg": rnd(v["tip_mass"]),
        "chord_m": [0.264] * len(STATIONS),
        "twist_deg": list(TWIST_DEG),
        "airfoil": list(AIRFOIL),
    }
    return rotor, blade


def model_table(preset: Preset, n_elements: int = DEFAULT_N_ELEMENTS) -> dict[float, dict[str, float]]:
    """{omega_fraction: {label: per_rev}} for the Tab. 2 labels."""
    out = {}
    for frac, ref in TAB2.items():
        got = solve_modes(preset, omega_fraction=frac, n_elements=n_elements, n_per_motion=5).by_label()
        out[frac] = {k: got.get(k, float("nan")) for k in ref}
    return out


def residuals(q: np.ndarray, base: dict, n_elements: int) -> np.ndarray:
    """log(model / Tab. 2) for the 16 entries; q = log of the parameters."""
    rotor, blade = distributions(np.exp(q))
    table = model_table(build(base, rotor, blade), n_elements)
    return np.array([np.log(table[f][k] / v) if table[f][k] > 0 else 5.0
                     for f, ref in TAB2.items() for k, v in ref.items()])


def fit(starts: int, n_elements: int, seed: int = 0) -> np.ndarray:
    """Best parameter vector over ``starts`` least-squares runs (the first from PARAMS' initial values)."""
    base = load_toml(PRESET)
    rng = np.random.default_rng(seed)
    lo, hi = np.log(LO), np.log(HI)
    best_q, best_worst = None, np.inf
    for k in range(starts):
        q0 = np.log([p.initial for p in PARAMS]) if k == 0 else lo + rng.uniform(0.2, 0.8, lo.size) * (hi - lo)
        t0 = time.perf_counter()
        r = least_squares(residuals, q0, bounds=(lo, hi), diff_step=1e-3, max_nfev=2000,
                          args=(base, n_elements))
        worst = float(np.max(np.abs(np.expm1(r.fun))))
        print(f"start {k}: worst error {100 * worst:.2f} %, {r.nfev} evaluations, "
              f"{time.perf_counter() - t0:.1f} s", flush=True)
        if worst < best_worst:
            best_q, best_worst = r.x, worst
    return np.exp(best_q)


def report(preset: Preset) -> float:
    """Print model vs Tab. 2 at both speeds; return the worst relative error."""
    table = model_table(preset)
    worst = 0.0
    head = f"{'Tab.2':>10s} {'model':>7s} {'err %':>6s}  "
    print(f"\n{'':5s} {'100 % speed':^26s} {'90 % speed':^26s}\n{'mode':5s} {head}{head}")
    for k in TAB2[1.0]:
        row = f"{k:5s}"
        for f in (1.0, 0.9):
            ref, got = TAB2[f][k], table[f][k]
            err = (got - ref) / ref
            worst = max(worst, abs(err))
            row += f" {ref:10.3f} {got:7.3f} {100 * err:+6.2f}  "
        print(row)
    print(f"worst error {100 * worst:.2f} % (bar 3 %)")
    print(blade_checks(preset))
    return worst


def plot(preset: Preset, path: str) -> None:
    """Model vs Tab. 2 at both speeds (left) and the Tab. 2 mode shapes at 100 % (right)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rotor_env.physics.structure import interpolation_matrix

    table = model_table(preset)
    labels = list(TAB2[1.0])
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 5))
    x = np.arange(len(labels))
    for f, dx, col in ((1.0, -0.12, "tab:blue"), (0.9, 0.12, "tab:orange")):
        err = [100 * (table[f][k] - TAB2[f][k]) / TAB2[f][k] for k in labels]
        ax1.bar(x + dx, err, width=0.24, color=col, label=f"{100 * f:.0f} % speed")
    ax1.axhline(3, color="r", lw=0.8, ls="--")
    ax1.axhline(-3, color="r", lw=0.8, ls="--", label="acceptance ±3 %")
    ax1.axhline(0, color="k", lw=0.6)
    ax1.set_xticks(x, labels)
    ax1.set_ylabel("model - Tab. 2, % of Tab. 2")
    ax1.set_title("hingeless_6blade against seed 002 Tab. 2 (one blade, both speeds)")
    ax1.legend(fontsize=8)
    res = solve_modes(preset, n_per_motion=4)
    r = np.linspace(res.model.hinge_offset_m, res.model.radius_m, 300)
    style = {"flap": "-", "lag": "--", "torsion": "-."}
    for lab in labels:
        i = res.index(lab)
        y = interpolation_matrix(res.model, r, res.motions[i]) @ res.shapes[:, i]
        y = y / y[np.argmax(np.abs(y))]
        ax2.plot(r / res.model.radius_m, y, ls=style[res.motions[i]], label=f"{lab} {res.per_rev[i]:.2f}/rev")
    ax2.axhline(0, color="k", lw=0.6)
    ax2.set_xlabel("r/R")
    ax2.set_ylabel("mode shape (w, v or φ), max = 1")
    ax2.set_title("Tab. 2 modes at 100 % speed (digit = nodes)")
    ax2.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--write", action="store_true", help="write the fitted values into the preset file")
    ap.add_argument("--check", action="store_true", help="only evaluate the preset as it is")
    ap.add_argument("--starts", type=int, default=3, help="least-squares starts (default 3)")
    ap.add_argument("--n-elements", type=int, default=30, help="mesh used while fitting (default 30)")
    ap.add_argument("--plot", metavar="PNG", help="with --check: draw model vs Tab. 2 and the mode shapes")
    args = ap.parse_args(argv)
    if args.check:
        worst = report(load_preset(PRESET))
        if args.plot:
            plot(load_preset(PRESET), args.plot)
        return 0 if worst <= 0.03 else 1
    p = fit(args.starts, args.n_elements)
    print(f"\n{'parameter':18s} {'value':>11s}  {'bounds':>22s}  unit      why")
    for par, v in zip(PARAMS, p, strict=True):
        at = "  (at bound)" if min(v / par.lo, par.hi / v) < 1.02 else ""
        print(f"{par.name:18s} {sig(v):11.4g}  [{par.lo:9.3g}, {par.hi:9.3g}]  {par.unit:8s}  {par.why}{at}")
    rotor, blade = distributions(p, rounded=True)
    print("\n[rotor]")
    for k, v in rotor.items():
        print(f"{k} = {v}")
    print("[blade]")
    for k, v in blade.items():
        print(f"{k} = {v}")
    preset = build(load_toml(PRESET), rotor, blade)
    worst = report(preset)
    if args.write:
        path = write_values(PRESET, {**rotor, **{k: v for k, v in blade.items()}})
        print(f"wrote {path}")
        worst = report(load_preset(PRESET))
    return 0 if worst <= 0.03 else 1


if __name__ == "__main__":
    sys.exit(main())
