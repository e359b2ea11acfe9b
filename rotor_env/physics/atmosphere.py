"""International Standard Atmosphere (ISA, ICAO Doc 7488) in the troposphere, 0-11 km.

T = T0 - L h, p = p0 (T/T0)^(g/(L R)), ρ = p/(R T); a = sqrt(γ R T). Used for density and the speed of
sound (the blade-element Mach number) at the preset's altitude.
"""

from __future__ import annotations

import math

T0_K = 288.15          # sea-level temperature, K
P0_PA = 101_325.0      # sea-level pressure, Pa
LAPSE_K_PER_M = 0.0065  # tropospheric lapse rate, K/m
R_AIR = 287.05287      # specific gas constant of dry air, J/(kg·K)
GAMMA_AIR = 1.4
G0 = 9.80665           # standard gravity, m/s²


def isa(altitude_m: float) -> tuple[float, float, float]:
    """(density kg/m³, speed of sound m/s, temperature K) at a pressure altitude in [-500, 11000] m."""
    if not (math.isfinite(altitude_m) and -500.0 <= altitude_m <= 11_000.0):
        raise ValueError(f"altitude_m = {altitude_m!r} is out of range: must be within [-500, 11000] m (troposphere)")
    t = T0_K - LAPSE_K_PER_M * altitude_m
    p = P0_PA * (t / T0_K) ** (G0 / (LAPSE_K_PER_M * R_AIR))
    return p / (R_AIR * t), math.sqrt(GAMMA_AIR * R_AIR * t), t
