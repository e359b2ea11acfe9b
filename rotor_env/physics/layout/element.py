"""Columns of the element-property array ``RotorModel.el`` (n_el, N), elements root to tip."""

R = 0              # radius of the element's mid-point, m
DR = 1             # element width, m
CHORD = 2          # m
TWIST = 3          # twist − twist(0.75R), rad
AF = 4             # airfoil index (float) into the packed tables
AREA = 5           # r·dr, m² (stall-area weight)
# swept tip (seed 000 sec. 5.3, simple sweep theory; rotor_env.physics.kernel): cos Λ, sin Λ of the element's
# quarter-chord sweep (1, 0 on a straight element) and the aft offset of its aerodynamic centre from the
# (straight) feathering axis, m
SWEEP_COS = 6
SWEEP_SIN = 7
AC_AFT = 8
N = 9
