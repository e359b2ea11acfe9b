"""Channels of the per-element output array ``element`` (n_steps, n_blades, n_el, N)."""

ALPHA = 0          # angle of attack, rad
MARGIN = 1         # stall margin α_crit(M) − α, rad
MACH = 2
UT = 3             # U_T / ΩR
FLAGS = 4          # stall_flags bits (as float; rotor_env.physics.loads)
N = 5
