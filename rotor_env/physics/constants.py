"""The one home of the project's constants: the standard atmosphere, gravity, unit conversions, the 2-D
lift slope of the simple (mean blade-element and linear-lift) models, the stall metric's reverse-flow
cut-off and the radial stations the seeds report.

Every other module imports these names instead of writing the numbers again. Bottom layer: this module
imports nothing from the package.
"""

from __future__ import annotations

__all__ = [
    "T0_K", "P0_PA", "LAPSE_K_PER_M", "R_AIR", "GAMMA_AIR", "RHO_SL_KG_M3", "A_SL_M_S", "G0",
    "KMH_PER_M_S", "LIFT_SLOPE_PER_RAD", "UT_MIN_OVER_TIP",
    "COLLECTIVE_R_OVER_R", "ALPHA_STATIONS_R_OVER_R", "OBS_STATIONS_R_OVER_R", "MOMENT_STATION_R_OVER_R",
]

# ---------------------------------------------------------------------------------------------------
# International Standard Atmosphere, sea level (ICAO Doc 7488, Manual of the ICAO Standard Atmosphere;
# the same values as ISO 2533 and the U.S. Standard Atmosphere 1976 below 11 km)
# ---------------------------------------------------------------------------------------------------

T0_K = 288.15           # sea-level temperature, K
P0_PA = 101_325.0       # sea-level pressure, Pa
LAPSE_K_PER_M = 0.0065  # tropospheric lapse rate, K/m
R_AIR = 287.05287       # specific gas constant of dry air, J/(kg·K)
GAMMA_AIR = 1.4         # ratio of specific heats of air
#: tabulated ISA sea-level density, kg/m³ (P0/(R T0) = 1.2250000181: the table rounds it); the seeds'
#: computations are at sea level, and the env's density ratio and the Lock number quote this value
RHO_SL_KG_M3 = 1.225
#: tabulated ISA sea-level speed of sound, m/s (sqrt(γ R T0) = 340.29399)
A_SL_M_S = 340.294
G0 = 9.80665            # standard gravity, m/s² (ICAO Doc 7488; CGPM 1901)

# ---------------------------------------------------------------------------------------------------
# Units
# ---------------------------------------------------------------------------------------------------

#: km/h per m/s. Convert with ``v_kmh / KMH_PER_M_S`` and ``v_m_s * KMH_PER_M_S`` (the seeds quote
#: speeds in km/h; SI inside): dividing by 3.6 is what the code always did, so results stay bit-identical
#: (multiplying by a rounded 1/3.6 would not).
KMH_PER_M_S = 3.6

# ---------------------------------------------------------------------------------------------------
# Aerodynamics of the simple models
# ---------------------------------------------------------------------------------------------------

#: 2-D lift slope a, per rad, of the mean blade-element theory (rotor_env.sim.helicopter: first-guess
#: collective; rotor_env.sim.simulator: first-guess cyclic through the Lock number) and the default of the
#: linear-lift validation mode. a = 5.73 /rad = 0.1 /deg, the classical value of rotor theory (Bramwell,
#: Helicopter Dynamics, 1976; Johnson, Helicopter Theory, 1980, and Leishman, Principles of Helicopter
#: Aerodynamics, 2006, use it in their worked examples). The seeds give none; the table-lookup
#: simulation does not use it (its lift slope is the airfoil tables', docs/airfoils.md).
LIFT_SLOPE_PER_RAD = 5.73

#: Reverse- and slow-flow cut-off of the ONE stall metric (rotor_env.physics.loads.stall_flags): elements
#: with U_T / ΩR at or below this are never counted as stalled (issue item 6, the stall metric: "U_T >
#: 0.1 ΩR"; not from the seeds, which give no threshold: seed 001 figs. 10-11 map α − α_crit over the disk).
UT_MIN_OVER_TIP = 0.1

# ---------------------------------------------------------------------------------------------------
# Radial stations r/R
# ---------------------------------------------------------------------------------------------------

#: where the collective θ_0.75 is stated (the convention of Johnson and Leishman; seed 001 states no
#: reference radius for its 21.44°: docs/validation.md reads it three ways)
COLLECTIVE_R_OVER_R = 0.75
#: the angle-of-attack stations of seed 000: figs. 8, 16, 18 at r = 0.98 (the tip) and figs. 9, 17, 19 at
#: r = 0.91 ("the main TsAGI-3 high-lift airfoil")
ALPHA_STATIONS_R_OVER_R = (0.91, 0.98)
#: the stall-margin stations the env observes: the collective station and seed 000's two
OBS_STATIONS_R_OVER_R = (COLLECTIVE_R_OVER_R, *ALPHA_STATIONS_R_OVER_R)
#: the mid-span flapwise bending-moment station of seed 000 fig. 13 ("this increase in the middle of the
#: blade (r = 0.54) is slight")
MOMENT_STATION_R_OVER_R = 0.54
