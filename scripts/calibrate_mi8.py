"""Tune the Mi-8 blade (mi8_v1 and mi8_v2 share it) so that seed 000 fig. 7 holds.

Seed 000 sec. 5.2: "the 2nd and 3rd flapwise bending modes ... for the flapping hinge stiffness slightly
exceeding C = 10^6 N·m/rad are in resonance with the 5th and 8th harmonics". In Tab. 2's labelling
(seed 002) those are F2 and F3 (F0 is the rigid flap mode of the hinged blade). The script adjusts the
flap EI and the mass distribution of a reference blade, as smooth log-multipliers at a few control
stations, so that

* F2 reaches 5/rev and F3 reaches 8/rev at C* = 1.2e6 N·m/rad ("slightly exceeding 1e6"),
* the blade mass from the hinge to the tip is 140 kg (public Mi-8 data),

with a smoothness penalty on the multipliers (the reference shape is kept unless the targets need a
change) and bounds that keep the distributions within the plausibility ranges of docs/structure.md.
The result is rounded to 4 significant digits and, with ``--write``, written into mi8_v1.toml and
mi8_v2.toml (their [blade] must stay identical), and into mi8_v2_stiff_swept.toml with the flap EI
multiplied by STIFF_FACTOR.

    .venv/bin/python scripts/calibrate_mi8.py [--write] [--check]
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
from calibrate_common import blade_checks, build, load_toml, sig, write_values
from scipy.optimize import brentq, least_squares

from rotor_env.config import Preset, load_preset
from rotor_env.physics.modes import modal_analysis
from rotor_env.physics.structure import DEFAULT_N_ELEMENTS, build_fe_model

PRESETS = ("mi8_v1", "mi8_v2")
#: seed 000 sec. 5.3's "stiffer blade" variant of Version II: flap EI x STIFF_FACTOR (chosen), same mass.
STIFF_PRESET, STIFF_FACTOR = "mi8_v2_stiff_swept", 1.5
C_STAR = 1.2e6          # N·m/rad: "slightly exceeding 1e6" (seed 000 sec. 5.2)
TARGETS = (("F2", 5), ("F3", 8))
BLADE_MASS_KG = 140.0   # public Mi-8 data: blade mass about 140 kg

#: Reference distributions at the preset's stations (chosen within public Mi-8 data; docs/structure.md):
#: a steel root fitting, a duralumin D-spar with bonded honeycomb segments, a lighter tip.
STATIONS = (0.0, 0.05, 0.12, 0.2, 0.3, 0.5, 0.7, 0.92, 0.96, 1.0)
REF_MASS = (60.0, 40.0, 22.0, 14.0, 13.0, 12.5, 12.5, 12.5, 12.0, 11.0)
REF_EI_FLAP = (2.0e6, 1.2e6, 6.0e5, 3.0e5, 2.6e5, 2.4e5, 2.2e5, 2.0e5, 1.6e5, 1.2e5)
#: Control stations of the smooth log-multipliers (linear in r/R between them).
CONTROL_X = (0.0, 0.2, 0.5, 0.8, 1.0)
#: Bounds on each log-multiplier (a factor 0.25..2 of the reference) and on the tip mass (kg).
MULT_BOUNDS = (0.25, 2.0)
TIP_MASS_BOUNDS = (0.0, 5.0)
SMOOTHNESS = 0.3


def blade_values(q: np.ndarray, rounded: bool = False) -> dict:
    """[blade] entries for q = (5 EI log-multipliers, 5 mass log-multipliers, tip mass in kg).

    ``rounded``: 4 significant digits, as written to the presets (not while fitting: rounding would hide
    the finite-difference steps of the Jacobian)."""
    rnd = sig if rounded else float
    x = np.asarray(STATIONS)
    ei = np.asarray(REF_EI_FLAP) * np.exp(np.interp(x, CONTROL_X, q[0:5]))
    m = np.asarray(REF_MASS) * np.exp(np.interp(x, CONTROL_X, q[5:10]))
    return {"ei_flap_Nm2": [rnd(v) for v in ei], "mass_kg_per_m": [rnd(v) for v in m],
            "tip_mass_kg": rnd(max(float(q[10]), 0.0))}


def blade_mass_kg(preset: Preset) -> float:
    """Mass from the hinge to the tip (the part that flaps), kg."""
    b, R = preset.blade, preset.rotor.radius_m
    r = np.linspace(preset.rotor.hinge_offset_m, R, 4001)
    return float(np.trapezoid(np.interp(r / R, b.r_over_R, b.mass_kg_per_m), r) + b.tip_mass_kg)


def crossing_log10_c(preset: Preset, label: str, harmonic: int) -> float:
    """log10 C where mode ``label`` reaches ``harmonic`` per rev (extrapolated linearly if outside 2..10)."""
    model = build_fe_model(preset, None, DEFAULT_N_ELEMENTS)

    def f(lc: float) -> float:
        return modal_analysis(model, 10.0**lc, 6).by_label()[label] - harmonic

    lo, hi = f(2.0), f(10.0)
    if lo > 0:
        return 2.0 - lo
    if hi < 0:
        return 10.0 - hi
    return float(brentq(f, 2.0, 10.0, xtol=1e-7))


def residuals(q: np.ndarray, base: dict) -> np.ndarray:
    preset = build(base, {}, blade_values(q))
    hits = [crossing_log10_c(preset, lab, n) - np.log10(C_STAR) for lab, n in TARGETS]
    mass = 5.0 * (blade_mass_kg(preset) - BLADE_MASS_KG) / BLADE_MASS_KG
    smooth = SMOOTHNESS * np.concatenate([np.diff(q[0:5]), np.diff(q[5:10])])
    return np.concatenate([hits, [mass], smooth])


def report(preset: Preset) -> bool:
    """Print the crossings, mass and the modes at C = 0, 1e6 and clamped; True when fig. 7 holds."""
    ok = True
    for lab, n in TARGETS:
        c = 10.0 ** crossing_log10_c(preset, lab, n)
        holds = 1.0e6 < c < 2.0e6
        ok &= holds
        verdict = "slightly above 1e6" if holds else "NOT within 1e6..2e6"
        print(f"{lab} reaches {n}/rev at C = {c:.3g} N·m/rad ({verdict})")
    print(blade_checks(preset))
    model = build_fe_model(preset, None, DEFAULT_N_ELEMENTS)
    for c in (0.0, 1.0e6, float("inf")):
        res = modal_analysis(model, c, 6)
        row = ", ".join(f"{lab} {p:.3f}" for lab, p in zip(res.labels, res.per_rev, strict=True) if p < 12)
        print(f"C = {c:g}: {row}")
    return ok


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--write", action="store_true", help="write the result into mi8_v1.toml and mi8_v2.toml")
    ap.add_argument("--check", action="store_true", help="only evaluate the preset as it is")
    args = ap.parse_args(argv)
    if args.check:
        return 0 if report(load_preset(PRESETS[0])) else 1
    base = load_toml(PRESETS[0])
    lo_m, hi_m = np.log(MULT_BOUNDS[0]), np.log(MULT_BOUNDS[1])
    q0 = np.concatenate([np.full(5, np.log(0.5)), np.full(5, np.log(0.85)), [0.5]])
    lo = np.concatenate([np.full(10, lo_m), [TIP_MASS_BOUNDS[0]]])
    hi = np.concatenate([np.full(10, hi_m), [TIP_MASS_BOUNDS[1]]])
    sol = least_squares(residuals, q0, bounds=(lo, hi), diff_step=1e-4, args=(base,))
    values = blade_values(sol.x, rounded=True)
    print("multipliers EI:", np.round(np.exp(sol.x[0:5]), 3), " mass:", np.round(np.exp(sol.x[5:10]), 3),
          " tip mass kg:", values["tip_mass_kg"])
    for k, v in values.items():
        print(f"{k} = {v}")
    ok = report(build(base, {}, values))
    if args.write:
        for name in PRESETS:
            print(f"wrote {write_values(name, values)}")
        stiff = dict(values, ei_flap_Nm2=[STIFF_FACTOR * v for v in values["ei_flap_Nm2"]])
        print(f"wrote {write_values(STIFF_PRESET, stiff)}")
        ok = report(load_preset(PRESETS[0]))
        assert load_preset(PRESETS[0]).blade == load_preset(PRESETS[1]).blade
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
