"""International Standard Atmosphere (ISA, ICAO Doc 7488) in the troposphere, 0-11 km.

T = T0 - L h, p = p0 (T/T0)^(g/(L R)), ρ = p/(R T); a = sqrt(γ R T). Used for density and the speed of
sound (the blade-element Mach number) at the preset's altitude.
"""

from __future__ import annotations

import math

from ..config import check_number
from .constants import G0, GAMMA_AIR, LAPSE_K_PER_M, P0_PA, R_AIR, T0_K

__all__ = ["isa", "G0"]


def isa(altitude_m: float) -> tuple[float, float, float]:
    """(density kg/m³, speed of sound m/s, temperature K) at a pressure altitude in [-500, 11000] m."""
    check_number("altitude_m", altitude_m, -500.0, 11_000.0, unit="m (troposphere)")
    t = T0_K - LAPSE_K_PER_M * altitude_m
    p = P0_PA * (t / T0_K) ** (G0 / (LAPSE_K_PER_M * R_AIR))
    return p / (R_AIR * t), math.sqrt(GAMMA_AIR * R_AIR * t), t
