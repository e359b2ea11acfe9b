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

# the output channel layouts (module namespaces, readable by numba: rotor_env.physics.layout)
from .layout import blade as BL
from .layout import element_out as EL
from .layout import rotor as ROT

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
