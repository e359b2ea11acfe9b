"""Shared helpers for the calibration scripts (scripts/calibrate_*.py).

Load a preset's TOML, build a modified preset, and write numeric values back into the TOML text without
touching its comments."""

from __future__ import annotations

import copy
import re
import tomllib
from pathlib import Path

from rotor_env.config import Preset, preset_from_dict
from rotor_env.physics.constants import LIFT_SLOPE_PER_RAD, RHO_SL_KG_M3

PRESET_DIR = Path(__file__).resolve().parents[1] / "rotor_env" / "data" / "presets"


def load_toml(name: str) -> dict:
    """The raw TOML table of a shipped preset."""
    return tomllib.loads((PRESET_DIR / f"{name}.toml").read_text())


def build(base: dict, rotor: dict, blade: dict) -> Preset:
    """A validated preset: ``base`` with the given [rotor] and [blade] entries replaced."""
    d = copy.deepcopy(base)
    d["rotor"].update(rotor)
    d["blade"].update(blade)
    return preset_from_dict(d, source="calibration")


def blade_checks(preset: Preset) -> str:
    """Blade mass (hinge to tip, kg), flap inertia about the hinge I_b (kg·m²) and Lock number
    γ = ρ a c R⁴ / I_b (sea level ρ = RHO_SL_KG_M3, lift slope a = LIFT_SLOPE_PER_RAD: rotor_env.physics.constants; mean
    chord)."""
    import numpy as np

    b, R, e = preset.blade, preset.rotor.radius_m, preset.rotor.hinge_offset_m
    r = np.linspace(e, R, 20001)
    m = np.interp(r / R, b.r_over_R, b.mass_kg_per_m)
    mass = float(np.trapezoid(m, r)) + b.tip_mass_kg
    ib = float(np.trapezoid(m * (r - e) ** 2, r)) + b.tip_mass_kg * (R - e) ** 2
    gamma = RHO_SL_KG_M3 * LIFT_SLOPE_PER_RAD * float(np.mean(b.chord_m)) * R**4 / ib
    return f"blade mass (hinge to tip) {mass:.1f} kg, I_b {ib:.0f} kg·m², Lock number {gamma:.2f}"


def sig(x: float, digits: int = 4) -> float:
    """Round to ``digits`` significant digits (what gets written to the preset)."""
    return float(f"{x:.{digits}g}")


def _fmt(v) -> str:
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, float):
        # up to 6 significant digits (callers round first; 6 keeps exact multiples such as 1.5 x a
        # 4-digit value), scientific notation for large and small magnitudes
        if v != 0.0 and (abs(v) >= 1e4 or abs(v) < 1e-3):
            mant, exp = f"{v:.5e}".split("e")
            mant = mant.rstrip("0")
            return f"{mant}0e{int(exp)}" if mant.endswith(".") else f"{mant}e{int(exp)}"
        return repr(sig(v, 6))
    return repr(v)


def write_values(name: str, values: dict[str, object]) -> Path:
    """Replace ``key = value`` (scalar or one-line list) for each key in the preset file, keeping comments.

    Each key must occur exactly once in the file (true of every structural key in the shipped presets).
    """
    path = PRESET_DIR / f"{name}.toml"
    text = path.read_text()
    for key, val in values.items():
        if isinstance(val, (list, tuple)):
            new = "[" + ", ".join(_fmt(v) for v in val) + "]"
            pat = re.compile(rf"^({re.escape(key)}\s*=\s*)\[[^\]]*\]", re.M)
        else:
            new = _fmt(val)
            pat = re.compile(rf"^({re.escape(key)}\s*=\s*)[^\s#]+", re.M)
        text, n = pat.subn(lambda m, new=new: m.group(1) + new, text)
        if n != 1:
            raise RuntimeError(f"{path.name}: expected one '{key} = ...' line, found {n}")
    path.write_text(text)
    return path
