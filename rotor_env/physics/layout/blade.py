"""Columns of the per-blade, per-step output array ``blade`` (n_steps, n_blades, N). Sign conventions:
rotor_env.physics.loads."""

PSI = 0            # blade azimuth, rad in [0, 2π)
BETA = 1           # flap angle at the hinge (root slope), rad; hingeless: w_tip/(R − e)
W_TIP = 2          # tip flap deflection, m
V_TIP = 3          # tip lag deflection, m (positive against rotation)
PHI_TIP = 4        # tip elastic torsion, rad
PITCH = 5          # control pitch at 0.75R θ_0.75 + θ_1c cos ψ + θ_1s sin ψ, rad
M_ROOT = 6         # flapwise moment at the root: lock moment (articulated) / flexure root (hingeless), N·m
M_054 = 7          # flapwise moment at r/R = 0.54 (force summation), N·m
M_HINGE = 8        # feathering-hinge (control) moment K_pl φ(e), N·m
S_Z = 9            # vertical force the blade puts on the hub (aero − inertia − weight), N
ROLL = 10          # roll moment the blade puts on the hub, N·m
PITCH_M = 11       # pitch moment the blade puts on the hub, N·m
H = 12             # aft in-plane hub force of the blade, N
Y = 13             # side in-plane hub force of the blade, N
TORQUE = 14        # shaft torque of the blade's aerodynamic drag, N·m
C_B = 15           # actual lock stiffness C_b, N·m/rad
N = 16
