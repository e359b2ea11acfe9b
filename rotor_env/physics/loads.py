"""Loads bookkeeping: the ONE stall metric, output channel indices and the periodicity measure.

The stall metric (issue item 6) is :func:`stall_flags`, used by the simulator kernel, the reward and the
evaluation alike: an element is in *retreating-blade stall* when it lies on the retreating side
(ψ ∈ [180°, 360°)), sees U_T > 0.1 ΩR and α > α_crit(M). ``stall_area_fraction`` is the share of the
blade-swept annulus (root cut-out to tip) weighted by r·dr·dψ of such elements: per step Σ_b Σ_e flag·r dr
/ (N_b Σ_e r dr), averaged over the steps of a revolution. Reported beside it, never mixed in: positive
stall at all azimuths (``stall_area_fraction_total``), negative stall α < α_crit,neg(M)
(``negative_stall_area_fraction``, same U_T filter) and reverse flow U_T < 0
(``reverse_flow_area_fraction``).

Sign conventions of the hub loads (hub/shaft axes, x aft to the ψ = 0 blade, y to the advancing side
ψ = 90°, z up along the shaft; independent of the sense of rotation):
thrust and vertical force up; H along +x (aft, a drag); Y along +y; roll moment about +x (positive lifts
the advancing side, so a locked retreating blade pulling up gives a negative roll moment); pitch moment
about +y (positive nose-up: lifts the front, ψ = 180°); shaft torque positive when the rotor needs power.
Flapwise bending moments positive tip-up; the feathering-hinge moment positive nose-up.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .constants import UT_MIN_OVER_TIP

__all__ = [
    "stall_flags", "STALL_RETREATING", "STALL_ANY", "STALL_NEGATIVE", "REVERSE_FLOW",
    "BL", "ROT", "EL", "periodicity",
]

STALL_RETREATING = 1
STALL_ANY = 2
STALL_NEGATIVE = 4
REVERSE_FLOW = 8


@njit(cache=True)
def stall_flags(alpha: float, alpha_crit: float, alpha_crit_neg: float, u_t_over_tip: float,
                sin_psi: float) -> int:
    """Bit flags of one element: 1 retreating stall, 2 stall (any ψ), 4 negative stall, 8 reverse flow.

    α, α_crit(M), α_crit,neg(M) in rad; U_T / ΩR; sin ψ of the blade azimuth (retreating side:
    sin ψ < 0, i.e. 180° < ψ < 360°; the two edge azimuths have zero area).
    """
    f = 0
    if u_t_over_tip < 0.0:
        f |= REVERSE_FLOW
    if u_t_over_tip > UT_MIN_OVER_TIP:
        if alpha > alpha_crit:
            f |= STALL_ANY
            if sin_psi < 0.0:
                f |= STALL_RETREATING
        if alpha < alpha_crit_neg:
            f |= STALL_NEGATIVE
    return f


class BL:
    """Column indices of the per-blade, per-step output array ``blade`` (n_steps, n_blades, BL.N)."""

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


class ROT:
    """Column indices of the per-step rotor output array ``rotor`` (n_steps, ROT.N)."""

    THRUST = 0         # aerodynamic thrust along the shaft, N
    FZ = 1             # hub vertical force incl. blade inertia and weight, N
    H = 2
    Y = 3
    ROLL = 4
    PITCH = 5
    TORQUE = 6
    POWER = 7          # W
    LAMBDA0 = 8        # uniform induced inflow ratio λ_0 (total λ for the prescribed-inflow model)
    STALL = 9          # stall_area_fraction at this step
    STALL_TOTAL = 10
    STALL_NEG = 11
    REVERSE = 12
    CT = 13
    N = 14


class EL:
    """Channel indices of the per-element output array ``element`` (n_steps, n_blades, n_el, EL.N)."""

    ALPHA = 0          # angle of attack, rad
    MARGIN = 1         # stall margin α_crit(M) − α, rad
    MACH = 2
    UT = 3             # U_T / ΩR
    FLAGS = 4          # stall_flags bits (as float)
    N = 5


def periodicity(x: np.ndarray, steps_per_rev: int) -> float:
    """max over channels of max_t |x(t) − x(t − T)| / range(x) over the last revolution.

    ``x`` is (n_steps, ...) with at least two revolutions; channels with zero range count as periodic.
    Returns a number >= 0 (0: exactly periodic).
    """
    x = np.asarray(x, float)
    n = steps_per_rev
    if x.shape[0] < 2 * n:
        return math.inf
    a = x[-n:].reshape(n, -1)
    b = x[-2 * n:-n].reshape(n, -1)
    rng = np.ptp(x[-2 * n:].reshape(2 * n, -1), axis=0)
    diff = np.max(np.abs(a - b), axis=0)
    ok = rng > 1e-12 * (1.0 + np.max(np.abs(a), axis=0))
    if not np.any(ok):
        return 0.0
    return float(np.max(diff[ok] / rng[ok]))
