"""Modal (Galerkin/Ritz) blade dynamics with a time-varying flap-hinge spring, and the rotor RHS kernel.

Ritz basis (physics.md, "Blade structure"; seeds 001/002 eq. 1). The lock turns a hinged blade into a
cantilevered one within a revolution, so hinged modes alone would converge slowly towards the locked
blade. The flap basis therefore spans both ends: the lowest ``n_flap`` flap modes of the rotating-beam FE
model (:mod:`rotor_env.physics.structure`) at each stiffness in ``basis_stiffnesses`` (default C = 0 and
C = C_max), stacked, mass-orthonormalised (near-dependent directions dropped) and rotated to the modes
of the C = 0 blade, so that M_q = I and K_q = diag(ω_i²). The lock spring enters as the rank-one
generalised stiffness C_b(t)·g·gᵀ, g_i = φ_i'(e) the root slope of basis vector i (seed 000 eq. 5,
C_yy' = C f(ψ)). Lag and torsion use their lowest FE modes (the lag damper as c_d·h·hᵀ on the lag root
slopes h). Flap, lag and torsion are coupled through the aerodynamics (α, U_P, U_T depend on all three).

Per blade the state is (q, q̇, M_lock); the rotor adds the uniform inflow λ_0 (:mod:`rotor_env.physics.inflow`):
    q̈ = Q_aero(q, q̇, ψ) + Q_grav − K_q q − D_q q̇ + g·M_lock,
    spring:    M_lock = −C_b(t) (gᵀq − β_ref)        (algebraic; the state slot stays 0)
    hydraulic: dM_lock/dt = −C_b(t) gᵀq̇ − (1 − C_b/C_max)⁺ M_lock/τ_bleed   (rotor_env.physics.locks).
Not modelled (stated in docs/simulator.md): flap-lag Coriolis coupling, pitch-rate aerodynamics,
dynamic stall, chordwise offsets (none in the presets), the in-plane gravity component.

:func:`rotor_rhs` is the pure right-hand side ``dy = f(y, t, C_b, P)`` on flat float64 arrays; ``P`` is the
tuple of packed parameter arrays built once by :class:`rotor_env.sim.simulator.Simulator`; the independent
NumPy implementation (rotor_env.physics.reference_numpy) reads the same ``P``. Layout of ``P`` (n_el elements,
n_f/n_l/n_t basis vectors; every flight-condition quantity is in P[0], so rotors of one preset share the
rest):

    0 sc (S.N,) scalars (class S)          1 el (n_el, E_N) r, dr, chord, twist − twist(0.75R), airfoil, r·dr,
                                             cos Λ, sin Λ, aerodynamic-centre offset aft (swept tip)
    2 φ_w (n_f, n_el)   3 φ_w' (n_f, n_el)   4 φ_v (n_l, n_el)   5 φ_φ (n_t, n_el)   (basis at the elements)
    6 ω² (n_q,)         7 g root slopes (n_f,)   8 damping (n_q, n_q)   9 weight per unit g (n_f,)
    10 airfoil table (n_af, n_mach, n_alpha, 3)   11 (α0, 1/Δα, 1/ΔM)   12 table Mach nodes
    13, 14 α_crit, α_crit,neg (n_af, n_mach_fine) on the CRIT_DMACH grid
    15 r_s, 16 m_s·ds (n_s,), 17 φ_w at r_s (n_s, n_f): structural quadrature for the loads
    18 φ_w(R) (n_f), 19 φ_v(R) (n_l), 20 φ_φ(R) (n_t), 21 φ_φ(e) (n_t), 22 φ_w(0.54R) (n_f)

With a quasi-static last flap vector (RitzBasis.n_qs = 1, see build_basis) its state slots stay 0 and its
value is solved in each evaluation (static condensation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numba import njit

from ..config import ConfigError
from .aero import atan2_fast, linear_element_loads, lookup_fast, tip_loss_exponent, tip_loss_from_exponent
from .inflow import drees_coefficients, inflow_rate
from .loads import BL, EL, ROT, stall_flags
from .locks import actuator_step, sector_law_stiffness
from .structure import FEModel

__all__ = ["RitzBasis", "build_basis", "basis_flap_frequencies", "rotor_rhs", "rotor_eval",
           "rk4_advance", "rk4_advance_batch", "S", "state_size", "N_WORK", "LAW_HOLD", "LAW_SECTOR"]


# ---------------------------------------------------------------------------------------------------
# Ritz basis (built once, NumPy/SciPy)
# ---------------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class RitzBasis:
    """Mass-orthonormal Ritz basis of one blade.

    Attributes:
        shapes: (n_dof, n_q) basis vectors in the FE DOF space; columns flap (n_f), lag (n_l), torsion (n_t).
        omega2: (n_q,) ω_i² of the basis at C = 0 ((rad/s)²); K_q = diag(omega2), M_q = I.
        g: (n_f,) root flap slope of each flap vector, rad per unit modal coordinate (zeros if hingeless).
        h_lag: (n_l,) root lag slope of each lag vector.
        n_f, n_l, n_t: counts per motion.
        model: the FE model the basis comes from.
        n_qs: 1 when the last (stiffest) flap vector is treated quasi-statically, else 0.
    """

    shapes: np.ndarray
    omega2: np.ndarray
    g: np.ndarray
    h_lag: np.ndarray
    n_f: int
    n_l: int
    n_t: int
    model: FEModel
    n_qs: int = 0

    @property
    def n_q(self) -> int:
        return self.n_f + self.n_l + self.n_t


def _block(model: FEModel, dofs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return model.stiffness[np.ix_(dofs, dofs)], model.mass[np.ix_(dofs, dofs)]


def _orthonormal_modes(K: np.ndarray, M: np.ndarray, B: np.ndarray, rel_tol: float = 1e-8
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Mass-orthonormalise the columns of B (dropping near-dependent ones) and diagonalise K on them."""
    G = B.T @ M @ B
    w, V = np.linalg.eigh(0.5 * (G + G.T))
    keep = w > rel_tol * w.max()
    T = V[:, keep] / np.sqrt(w[keep])
    B2 = B @ T
    Kr = B2.T @ K @ B2
    lam, U = np.linalg.eigh(0.5 * (Kr + Kr.T))
    return B2 @ U, lam


def build_basis(model: FEModel, n_flap: int = 4, n_lag: int = 2, n_torsion: int = 2,
                basis_stiffnesses: tuple[float, ...] = (0.0, 1e6), n_lock: int = 1,
                quasi_static: bool = True) -> RitzBasis:
    """Ritz basis from the FE model: hinged flap modes plus locked-blade modes, lag, torsion.

    Args:
        model: the blade's FE model (``rotor_env.physics.structure.build_fe_model``).
        n_flap: flap modes of the free-hinge blade (C = 0), >= 1.
        n_lag, n_torsion: lag and torsion modes (>= 0).
        basis_stiffnesses: lock stiffnesses C (N·m/rad, >= 0) whose flap modes span the basis; the lowest
            ``n_flap`` modes are taken at C = 0 and the lowest ``n_lock`` at every C > 0 (default one: the
            locked blade's first mode, which carries the root curvature the hinged modes lack). Ignored
            for a hingeless blade (clamped modes only). With hinged 4 + locked 1 (condensed, below) the
            first three flap frequencies stay within 0.5 % of the FE eigen-analysis from C = 0 to
            3 C_max for mi8_v1, mi8_v2 and light_3blade (hinged 3 + locked 1: up to 3.6 %).
        n_lock: locked modes per nonzero basis stiffness (0 or 1 with ``quasi_static``).
        quasi_static: treat the stiffest flap vector (the one the locked mode adds: root curvature, about
            12/rev at C = 0 and 18/rev at C_max for mi8_v1) quasi-statically, by static condensation in the
            kernel. It is a constraint direction, not a mode of the blade (the FE blade's F3, F4 lie at
            9 and 14/rev); as a dynamic coordinate it would ring at a Ritz-overestimated 18/rev that RK4
            at Δψ = 5° cannot follow (Δψ-halving changed the r/R = 0.54 moment by 30 %). Condensed,
            F0-F2 stay within 1 % of the FE eigen-analysis (tests/test_simulator_validation.py).
    """
    for name, v, lo in (("n_flap", n_flap, 1), ("n_lag", n_lag, 0), ("n_torsion", n_torsion, 0),
                        ("n_lock", n_lock, 0)):
        if isinstance(v, bool) or int(v) != v or not lo <= v <= 12:
            raise ConfigError(f"{name} = {v!r} is out of range: must be an integer in [{lo}, 12]")
    fd = model.flap_dofs
    Kf, Mf = _block(model, fd)
    cols = []
    if model.root_flap_slope_dof is None:
        cs: tuple[float, ...] = (0.0,)
        j = None
    else:
        cs = tuple(basis_stiffnesses)
        if 0.0 not in cs:
            cs = (0.0, *cs)
        j = int(np.flatnonzero(fd == model.root_flap_slope_dof)[0])
    for c in cs:
        if not (c >= 0.0):
            raise ConfigError(f"basis_stiffnesses must be >= 0 N·m/rad, got {c!r}")
        K = Kf.copy()
        if j is not None:
            K[j, j] += min(c, 1e15)
        n_c = n_flap if c == 0.0 else n_lock
        if n_c == 0:
            continue
        _, v = scipy.linalg.eigh(K, Mf, subset_by_index=[0, min(n_c, fd.size) - 1])
        cols.append(v)
    psi_f, lam_f = _orthonormal_modes(Kf, Mf, np.hstack(cols))
    blocks = [(fd, psi_f, lam_f)]
    for dofs, n in ((model.lag_dofs, n_lag), (model.torsion_dofs, n_torsion)):
        if n == 0:
            blocks.append((dofs, np.zeros((dofs.size, 0)), np.zeros(0)))
            continue
        K, M = _block(model, dofs)
        lam, v = scipy.linalg.eigh(K, M, subset_by_index=[0, n - 1])
        blocks.append((dofs, v, lam))
    nq = sum(b[1].shape[1] for b in blocks)
    shapes = np.zeros((model.n_dof, nq))
    omega2 = np.zeros(nq)
    k = 0
    for dofs, v, lam in blocks:
        shapes[dofs, k:k + v.shape[1]] = v
        omega2[k:k + v.shape[1]] = np.clip(lam, 0.0, None)
        k += v.shape[1]
    n_f, n_l = psi_f.shape[1], blocks[1][1].shape[1]
    g = np.zeros(n_f) if j is None else shapes[model.root_flap_slope_dof, :n_f].copy()
    from .structure import interpolation_matrix
    e = model.hinge_offset_m
    # the lag damper acts on the lag slope at the lag hinge (outboard of the flap hinge on articulated hubs)
    e_lag = getattr(model, "lag_hinge_offset_m", e)
    h = (interpolation_matrix(model, np.array([e_lag]), "lag", 1) @ shapes[:, n_f:n_f + n_l])[0]
    n_qs = 0
    if quasi_static and j is not None and n_lock >= 1 and any(c > 0 for c in cs):
        if n_lock > 1:
            raise ConfigError("n_lock > 1 with quasi_static: one flap vector is condensed, use n_lock = 1 "
                              "(or quasi_static=False)")
        n_qs = 1
    return RitzBasis(shapes, omega2, g, h, n_f, n_l, nq - n_f - n_l, model, n_qs)


def basis_flap_frequencies(basis: RitzBasis, stiffness_Nm_per_rad: float) -> np.ndarray:
    """Flap frequencies (rad/s, ascending) of the reduced model at a fixed lock stiffness C.

    K = diag(ω²) + C g gᵀ over the flap vectors; with a quasi-static last vector it is condensed out:
    K_dd − K_ds K_ss⁻¹ K_sd over the dynamic ones (what the kernel integrates).
    """
    nf = basis.n_f
    K = np.diag(basis.omega2[:nf]) + stiffness_Nm_per_rad * np.outer(basis.g, basis.g)
    if basis.n_qs:
        d = nf - basis.n_qs
        K = K[:d, :d] - np.outer(K[:d, d], K[d, :d]) / K[d, d]
    return np.sqrt(np.clip(np.linalg.eigvalsh(K), 0.0, None))


# ---------------------------------------------------------------------------------------------------
# Packed-parameter layout and the kernels
# ---------------------------------------------------------------------------------------------------


class S:
    """Indices into the scalar parameter array ``sc`` (P[0])."""

    OMEGA = 0          # rotor speed Ω, rad/s
    RADIUS = 1         # R, m
    RHO = 2            # air density, kg/m³
    A_SOUND = 3        # speed of sound, m/s
    V_INPLANE = 4      # V cos α_s, m/s
    MU = 5             # μ = V cos α_s / ΩR
    MU_Z = 6           # μ_z = −V sin α_s / ΩR (through-flow of the free stream, positive down)
    THETA75 = 7        # collective at 0.75R, rad
    THETA1C = 8        # lateral cyclic (cos ψ), rad
    THETA1S = 9        # longitudinal cyclic (sin ψ), rad
    N_BLADES = 10
    INFLOW = 11        # inflow model code (rotor_env.physics.inflow)
    LOCK = 12          # 0 spring, 1 hydraulic
    BETA_REF = 13      # spring reference angle, rad
    C_MAX = 14         # lock C_max, N·m/rad (hydraulic bleed law)
    TAU_BLEED = 15     # s
    G_NORMAL = 16      # g cos α_s, m/s² (0: no gravity)
    LIFT_MODE = 17     # 0 tables, 1 linear lift
    LIFT_SLOPE = 18    # a, per rad (linear lift)
    CD0 = 19           # c_d0 (linear lift)
    TIP_LOSS = 20      # 1 Prandtl tip loss on, 0 off
    E = 21             # hinge offset / clamp radius, m
    K_PITCH = 22       # pitch-link stiffness, N·m/rad
    N_F = 23
    N_L = 24
    N_T = 25
    R054 = 26          # radius of the mid-span moment station, m
    HINGED = 27        # 1 articulated, 0 hingeless
    MAX_DEFL = 28      # divergence bound on |w_tip|, |v_tip| (m)
    N_QS = 29          # quasi-static flap vectors (0 or 1: the last flap vector)
    N = 30


# columns of the element-property array (P[1])
E_R, E_DR, E_CHORD, E_TWIST, E_AF, E_AREA = 0, 1, 2, 3, 4, 5
# swept tip (seed 000 sec. 5.3, simple sweep theory; see rotor_eval): cos Λ, sin Λ of the element's
# quarter-chord sweep (1, 0 on a straight element) and the aft offset of its aerodynamic centre from the
# (straight) feathering axis, m
E_SWEEP_COS, E_SWEEP_SIN, E_AC_AFT = 6, 7, 8
E_N = 9

LAW_HOLD = 0       # stiffness command held (array per blade)
LAW_SECTOR = 1     # the half-disk sector law (rotor_env.physics.locks.sector_law_stiffness)


# numba reads module-level integer constants at compile time (class attributes it cannot): the same
# values as the classes S, BL, EL, ROT
BL_BETA = BL.BETA
BL_C_B = BL.C_B
BL_H = BL.H
BL_M_054 = BL.M_054
BL_M_HINGE = BL.M_HINGE
BL_M_ROOT = BL.M_ROOT
BL_N = BL.N
BL_PHI_TIP = BL.PHI_TIP
BL_PITCH = BL.PITCH
BL_PITCH_M = BL.PITCH_M
BL_PSI = BL.PSI
BL_ROLL = BL.ROLL
BL_S_Z = BL.S_Z
BL_TORQUE = BL.TORQUE
BL_V_TIP = BL.V_TIP
BL_W_TIP = BL.W_TIP
BL_Y = BL.Y
EL_ALPHA = EL.ALPHA
EL_FLAGS = EL.FLAGS
EL_MACH = EL.MACH
EL_MARGIN = EL.MARGIN
EL_N = EL.N
EL_UT = EL.UT
ROT_CT = ROT.CT
ROT_FZ = ROT.FZ
ROT_H = ROT.H
ROT_LAMBDA0 = ROT.LAMBDA0
ROT_N = ROT.N
ROT_PITCH = ROT.PITCH
ROT_POWER = ROT.POWER
ROT_REVERSE = ROT.REVERSE
ROT_ROLL = ROT.ROLL
ROT_STALL = ROT.STALL
ROT_STALL_NEG = ROT.STALL_NEG
ROT_STALL_TOTAL = ROT.STALL_TOTAL
ROT_THRUST = ROT.THRUST
ROT_TORQUE = ROT.TORQUE
ROT_Y = ROT.Y
S_A_SOUND = S.A_SOUND
S_BETA_REF = S.BETA_REF
S_CD0 = S.CD0
S_C_MAX = S.C_MAX
S_E = S.E
S_G_NORMAL = S.G_NORMAL
S_HINGED = S.HINGED
S_INFLOW = S.INFLOW
S_K_PITCH = S.K_PITCH
S_LIFT_MODE = S.LIFT_MODE
S_LIFT_SLOPE = S.LIFT_SLOPE
S_LOCK = S.LOCK
S_MAX_DEFL = S.MAX_DEFL
S_N_QS = S.N_QS
S_MU = S.MU
S_MU_Z = S.MU_Z
S_N_BLADES = S.N_BLADES
S_N_F = S.N_F
S_N_L = S.N_L
S_N_T = S.N_T
S_OMEGA = S.OMEGA
S_R054 = S.R054
S_RADIUS = S.RADIUS
S_RHO = S.RHO
S_TAU_BLEED = S.TAU_BLEED
S_THETA1C = S.THETA1C
S_THETA1S = S.THETA1S
S_THETA75 = S.THETA75
S_TIP_LOSS = S.TIP_LOSS
S_V_INPLANE = S.V_INPLANE


N_WORK = 21               # scratch rows per element used by rotor_eval (rows 17-20: modal integrals)
CRIT_DMACH = 0.0025      # Mach step of the resampled stall-onset table (P[13], P[14])
# fast-math without 'nnan'/'ninf', so that non-finite values still propagate to the divergence check
_FASTMATH = {"contract", "reassoc", "arcp", "afn", "nsz"}


def state_size(n_blades: int, n_q: int) -> int:
    """Length of the flat rotor state: per blade (q, q̇, M_lock), then λ_0."""
    return n_blades * (2 * n_q + 1) + 1


@njit(cache=True)
def stall_angles_fast(crit, crit_neg, i_af, mach):
    """(α_crit(M), α_crit,neg(M)), rad, from the uniform Mach resampling of the airfoils' stall onsets made
    by the simulator (``CRIT_DMACH`` steps from M = 0, held beyond the ends). The resampling grid
    contains every Mach node of the shipped tables, so it equals airfoils.stall_onset exactly there and,
    the onset being linear between nodes, everywhere."""
    n = crit.shape[1]
    x = mach / CRIT_DMACH
    if not x > 0.0:          # also NaN: clamped, never an out-of-range index
        return crit[i_af, 0], crit_neg[i_af, 0]
    i = int(x)
    if i >= n - 1:
        return crit[i_af, n - 1], crit_neg[i_af, n - 1]
    f = x - i
    return (crit[i_af, i] + f * (crit[i_af, i + 1] - crit[i_af, i]),
            crit_neg[i_af, i] + f * (crit_neg[i_af, i + 1] - crit_neg[i_af, i]))


@njit(cache=True, fastmath=_FASTMATH, error_model="numpy")
def rotor_eval(y, t, c_b, P, dy, rec, out_el, out_bl, out_rot, work):
    """Evaluate the rotor RHS into ``dy``; if ``rec``, also fill the output rows.

    y: (n_y,) state; t: time s (rotor azimuth of blade 0 is Ω t); c_b: (n_blades,) lock stiffness N·m/rad;
    P: packed parameters; out_el (n_blades, n_el, EL_N), out_bl (n_blades, BL_N), out_rot (ROT_N);
    work: (N_WORK, n_el) scratch (at least 17 rows; with fewer than N_WORK, or a basis wider than n_el,
    the recorded loads use the direct quadrature sum instead of the modal integrals: same values).
    """
    (sc, el, phw, phws, phv, pht, kdiag, gvec, dmat, qgrav1, tab, tab_grid, _unused, a_crit, a_crit_neg,
     rs, ms, phw_s, tip_w, tip_v, tip_t, root_t, phw_054) = P
    om = sc[S_OMEGA]
    R = sc[S_RADIUS]
    tip = om * R
    rho = sc[S_RHO]
    inv_a = 1.0 / sc[S_A_SOUND]
    a0_tab = tab_grid[0]
    inv_da = tab_grid[1]
    inv_dm = tab_grid[2]
    vc = sc[S_V_INPLANE]
    mu = sc[S_MU]
    mu_z = sc[S_MU_Z]
    nb = int(sc[S_N_BLADES])
    infl = int(sc[S_INFLOW])
    lock = int(sc[S_LOCK])
    nf = int(sc[S_N_F])
    nl = int(sc[S_N_L])
    nt = int(sc[S_N_T])
    nq = nf + nl + nt
    # P[9] is the generalised weight per unit normal gravity (−Σ m φ_w ds); g cos α_s is in sc, so every
    # flight-condition quantity lives in sc and a batch of rotors shares the rest of P
    g_nrm = sc[S_G_NORMAL]
    nqs = int(sc[S_N_QS])
    nd = nf - nqs
    lift_mode = int(sc[S_LIFT_MODE])
    a_lin = sc[S_LIFT_SLOPE]
    cd0 = sc[S_CD0]
    e = sc[S_E]
    r054 = sc[S_R054]
    n_el = el.shape[0]
    stride = 2 * nq + 1
    lam0 = y[nb * stride]
    lam_mean = lam0 if infl == 0 else mu_z + lam0
    kx = 0.0
    ky = 0.0
    if infl == 2:
        kx, ky = drees_coefficients(mu, lam_mean)
    # Prandtl factor per element into the scratch row: the same on every blade (disk-mean inflow)
    # scratch rows (work is (N_WORK, n_el)): per-element constants of this evaluation, contiguous so that
    # the element loops below vectorise, then per-blade kinematics and loads
    tipf = work[0]
    w_ws = work[1]
    w_wd = work[2]
    w_vd = work[3]
    w_ph = work[4]
    w_fz = work[5]
    w_fx = work[6]
    w_m = work[7]
    c_r = work[8]
    c_omr = work[9]
    c_tw = work[10]
    c_hq = work[11]
    w_ut = work[12]
    w_up = work[13]
    w_al = work[14]
    w_u = work[15]
    w_un = work[16]
    tl = sc[S_TIP_LOSS] > 0.5
    # first swept element (elements run root to tip; the swept tip is the outboard part)
    j_sw = n_el
    for j in range(n_el - 1, -1, -1):
        if el[j, E_SWEEP_COS] != 1.0:
            j_sw = j
    # force-summation loads (rec): the inertia and weight sums over the structural quadrature points are
    # linear in q and q̈, so their modal integrals A_k = Σ m φ_k, B_k = Σ m r φ_k (and over r > 0.54R)
    # are formed once per evaluation (rows 17-20 of work) instead of per blade and point; the direct sum
    # remains for a work array without those rows or a basis wider than n_el (test: both agree). Rows are
    # indexed directly: a view variable assigned in a branch (or an array passed to a call that is not
    # inlined) defeats numba's reference-count pruning, and the ~60 atomic increments and decrements of
    # the arguments then cost ~1/4 of an evaluation.
    quad_fast = rec and work.shape[0] >= N_WORK and nf <= n_el
    q_m0 = 0.0
    q_m1 = 0.0
    q_m0_54 = 0.0
    q_m1_54 = 0.0
    if quad_fast:
        for i in range(rs.shape[0]):
            mri = ms[i] * rs[i]
            q_m0 += ms[i]
            q_m1 += mri
            if rs[i] > r054:
                q_m0_54 += ms[i]
                q_m1_54 += mri
        for k in range(nf):
            # scalar accumulators (no stores inside the loop: no aliasing checks)
            sa = 0.0
            sb = 0.0
            sa54 = 0.0
            sb54 = 0.0
            for i in range(rs.shape[0]):
                mv = ms[i] * phw_s[i, k]
                out54 = 1.0 if rs[i] > r054 else 0.0      # a select: the loop stays branch-free
                sa += mv
                sb += mv * rs[i]
                sa54 += out54 * mv
                sb54 += out54 * mv * rs[i]
            work[17, k] = sa
            work[18, k] = sb
            work[19, k] = sa54
            work[20, k] = sb54
    for j in range(n_el):
        r = el[j, E_R]
        c_r[j] = r
        c_omr[j] = om * r
        c_tw[j] = el[j, E_TWIST]
        c_hq[j] = 0.5 * rho * el[j, E_CHORD] * el[j, E_DR]     # ½ρc·dr: loads per element
        tipf[j] = tip_loss_exponent(r / R, nb, lam_mean) if tl else 1.0
    if tl:
        for j in range(n_el):       # the acos part of aero.prandtl_tip_loss, vectorised
            tipf[j] = tip_loss_from_exponent(tipf[j])
    thrust = 0.0
    area_sum = 0.0
    st_ret = 0.0
    st_tot = 0.0
    st_neg = 0.0
    st_rev = 0.0
    h_tot = 0.0
    y_tot = 0.0
    roll_tot = 0.0
    pitch_tot = 0.0
    fz_tot = 0.0
    torque_tot = 0.0
    c_step = math.cos(2.0 * math.pi / nb)
    s_step = math.sin(2.0 * math.pi / nb)
    cp = 1.0
    sp = 0.0
    for b in range(nb):
        o = b * stride
        psi = om * t + 2.0 * math.pi * b / nb
        if b == 0:
            cp = math.cos(psi)
            sp = math.sin(psi)
        else:
            # blade b = blade b−1 turned by 2π/N_b: one rotation instead of a sin and a cos (error ~b ulp)
            cp, sp = cp * c_step - sp * s_step, sp * c_step + cp * s_step
        th_ctrl = sc[S_THETA75] + sc[S_THETA1C] * cp + sc[S_THETA1S] * sp
        for k in range(nq):
            dy[o + k] = y[o + nq + k]
        sfz = 0.0
        sfzr = 0.0
        sfz54 = 0.0
        sfzr54 = 0.0
        sfx = 0.0
        sfxr = 0.0
        srad = 0.0
        # (a) modal sums for all elements at once (contiguous rows: vectorised over elements)
        for j in range(n_el):
            w_ws[j] = 0.0
            w_wd[j] = 0.0
            w_vd[j] = 0.0
            w_ph[j] = 0.0
        for k in range(nd):
            qk = y[o + k]
            qdk = y[o + nq + k]
            for j in range(n_el):
                w_ws[j] += phws[k, j] * qk
                w_wd[j] += phw[k, j] * qdk
        for k in range(nl):
            qdk = y[o + nq + nf + k]
            for j in range(n_el):
                w_vd[j] += phv[k, j] * qdk
        for k in range(nt):
            qk = y[o + nf + nl + k]
            for j in range(n_el):
                w_ph[j] += pht[k, j] * qk
        # (b) the nonlinear element loop: kinematics, α, tables, loads
        lam_a = mu_z + lam0 if infl != 0 else lam0
        lam_b = 0.0
        if infl == 2:
            lam_b = lam0 * (kx * cp + ky * sp) / R      # Drees: λ = μ_z + λ0 + λ0 (k_x cos ψ + k_y sin ψ) r/R
        vcs = vc * sp
        ur = vc * cp
        if lift_mode == 1:
            for j in range(n_el):
                r = c_r[j]
                ut = c_omr[j] + vcs - w_vd[j]
                up = (lam_a + lam_b * r) * tip + w_wd[j] + ur * w_ws[j]
                fz, fx, mphi, alpha, mach = linear_element_loads(ut, up, th_ctrl + c_tw[j] + w_ph[j],
                                                                 el[j, E_CHORD], rho, inv_a, a_lin, cd0, tipf[j])
                w_ut[j] = ut
                w_al[j] = alpha
                w_u[j] = mach * sc[S_A_SOUND]
                w_fz[j] = fz * el[j, E_DR]
                w_fx[j] = fx * el[j, E_DR]
                w_m[j] = mphi * el[j, E_DR]
        else:
            # (b1) kinematics, α and |U| of every element: no call and no branch (atan2_fast, selects),
            # so LLVM vectorises it over the elements (atan2 was ~1/5 of an evaluation as a libm call)
            for j in range(n_el):
                ut = c_omr[j] + vcs - w_vd[j]
                up = (lam_a + lam_b * c_r[j]) * tip + w_wd[j] + ur * w_ws[j]
                a = th_ctrl + c_tw[j] + w_ph[j] - atan2_fast(up, ut)
                # |θ| < π/2 and atan2 ∈ (−π, π]: one shift to [−π, π) is enough
                a = a - 2.0 * math.pi if a >= math.pi else a
                a = a + 2.0 * math.pi if a < -math.pi else a
                u = math.sqrt(ut * ut + up * up)
                w_ut[j] = ut
                w_un[j] = ut
                w_up[j] = up
                w_al[j] = a
                w_u[j] = u
            # (b1') swept tip (seed 000 sec. 5.3; simple sweep theory, Leishman, Principles of Helicopter
            # Aerodynamics, ch. 7): the section sees the in-plane component normal to its swept quarter-chord
            # line, U_N = U_T cos Λ − U_R sin Λ (U_R outward; the component along the line is dropped, as
            # U_R is on a straight blade), so Mach, dynamic pressure and inflow angle come from (U_N, U_P);
            # the sections are the preset's streamwise ones, so the normal-section pitch is
            # atan(tan θ / cos Λ). Straight elements (j < j_sw) are not touched: bit-for-bit the same.
            for j in range(j_sw, n_el):
                cs = el[j, E_SWEEP_COS]
                un = w_ut[j] * cs - ur * el[j, E_SWEEP_SIN]
                up = w_up[j]
                th_n = math.atan(math.tan(th_ctrl + c_tw[j] + w_ph[j]) / cs)
                a = th_n - atan2_fast(up, un)
                a = a - 2.0 * math.pi if a >= math.pi else a
                a = a + 2.0 * math.pi if a < -math.pi else a
                w_un[j] = un
                w_al[j] = a
                w_u[j] = math.sqrt(un * un + up * up)
            # (b2) the table lookup and the sectional loads (aero.element_loads' formulas, with ½ρc·dr per
            # element precomputed); independent elements, so their lookups overlap in the pipeline
            for j in range(n_el):
                un = w_un[j]
                up = w_up[j]
                u = w_u[j]
                cl, cd, cm = lookup_fast(tab, a0_tab, inv_da, inv_dm, int(el[j, E_AF]), w_al[j], u * inv_a)
                cl *= tipf[j]
                q = c_hq[j] * u
                fz = q * (cl * un - cd * up)
                w_fz[j] = fz
                # swept: the in-plane force acts normal to the quarter-chord line, so F_x (against rotation)
                # is its cos Λ part (the sin Λ part points inboard: the hub sums below); the section moment
                # (about the swept line, normal chord c cos Λ over the length dr / cos Λ) has the cos² Λ
                # part about the feathering axis, and the lift at the aerodynamic centre, e_ac aft of
                # that axis, adds −F_z e_ac (nose-down). cos Λ = 1, e_ac = 0 on a straight element: exact.
                cs = el[j, E_SWEEP_COS]
                w_fx[j] = q * (cl * up + cd * un) * cs
                w_m[j] = q * u * el[j, E_CHORD] * cm * (cs * cs) - fz * el[j, E_AC_AFT]
        for j in range(n_el):
            sfz += w_fz[j]
        if rec:
            for j in range(n_el):
                r = c_r[j]
                fz = w_fz[j]
                fx = w_fx[j]
                ut = w_ut[j]
                alpha = w_al[j]
                mach = w_u[j] * inv_a
                sfzr += fz * r
                if r > r054:
                    sfz54 += fz
                    sfzr54 += fz * r
                sfx += fx
                sfxr += fx * r
                srad -= fz * w_ws[j] + fx * (el[j, E_SWEEP_SIN] / el[j, E_SWEEP_COS])
                ac, acn = stall_angles_fast(a_crit, a_crit_neg, int(el[j, E_AF]), mach)
                fl = stall_flags(alpha, ac, acn, ut / tip, sp)
                wa = el[j, E_AREA]
                area_sum += wa
                if fl & 1:
                    st_ret += wa
                if fl & 2:
                    st_tot += wa
                if fl & 4:
                    st_neg += wa
                if fl & 8:
                    st_rev += wa
                out_el[b, j, EL_ALPHA] = alpha
                out_el[b, j, EL_MARGIN] = ac - alpha
                out_el[b, j, EL_MACH] = mach
                out_el[b, j, EL_UT] = ut / tip
                out_el[b, j, EL_FLAGS] = fl
        # (c) generalised forces: projections of the element loads on the basis
        for k in range(nf):
            acc = 0.0
            for j in range(n_el):
                acc += phw[k, j] * w_fz[j]
            dy[o + nq + k] = acc
        for k in range(nl):
            acc = 0.0
            for j in range(n_el):
                acc += phv[k, j] * w_fx[j]
            dy[o + nq + nf + k] = acc
        for k in range(nt):
            acc = 0.0
            for j in range(n_el):
                acc += pht[k, j] * w_m[j]
            dy[o + nq + nf + nl + k] = acc
        thrust += sfz
        # structural terms: q̈ = Q − K q − D q̇ + Q_g + g M_lock
        # flap dynamic coordinates k < nd; with n_qs = 1 the last flap vector (the root-curvature
        # constraint vector, ~12-18/rev) is quasi-static: its inertia and its own aerodynamic feedback are
        # dropped and it is solved from its static equation each evaluation (static condensation).
        beta_d = 0.0
        betad_d = 0.0
        for k in range(nd):
            beta_d += gvec[k] * y[o + k]
            betad_d += gvec[k] * y[o + nq + k]
        cbb = c_b[b]
        qs = 0.0
        if lock == 0:
            if nqs == 1:
                gs = gvec[nd]
                qs = ((dy[o + nq + nd] + g_nrm * qgrav1[nd] - cbb * gs * (beta_d - sc[S_BETA_REF]))
                      / (kdiag[nd] + cbb * gs * gs))
            beta = beta_d + (gvec[nd] * qs if nqs == 1 else 0.0)
            m_lock = -cbb * (beta - sc[S_BETA_REF])
            dy[o + 2 * nq] = 0.0
        else:
            m_lock = y[o + 2 * nq]
            opening = 1.0 - cbb / sc[S_C_MAX]
            if opening < 0.0:
                opening = 0.0
            bleed = opening * m_lock / sc[S_TAU_BLEED]
            betad = betad_d
            beta = beta_d
            if nqs == 1:
                gs = gvec[nd]
                qs = (dy[o + nq + nd] + g_nrm * qgrav1[nd] + gs * m_lock) / kdiag[nd]
                beta += gs * qs
                # d/dt of the static equation with the aerodynamic rate neglected: ω_s² q̇_s = g_s dM/dt
                qsd = gs * (-cbb * betad_d - bleed) / (kdiag[nd] + cbb * gs * gs)
                betad += gs * qsd
            dy[o + 2 * nq] = -cbb * betad - bleed
        for k in range(nq):
            if k >= nd and k < nf:
                dy[o + k] = 0.0          # quasi-static slot: stays 0 in the state (value is qs)
                dy[o + nq + k] = 0.0
                continue
            acc = dy[o + nq + k] - kdiag[k] * y[o + k]
            for m in range(nq):
                acc -= dmat[k, m] * y[o + nq + m]
            if k < nf:
                acc += g_nrm * qgrav1[k] + gvec[k] * m_lock
            dy[o + nq + k] = acc
        if rec:
            gn = sc[S_G_NORMAL]
            # inertia and weight at the structural quadrature points (force summation)
            s_in = 0.0
            s_in_r = 0.0
            s_in54 = 0.0
            s_in54_r = 0.0
            cf_m0 = 0.0
            cf_m54 = 0.0
            w054 = 0.0
            for k in range(nd):
                w054 += phw_054[k] * y[o + k]
            if nqs == 1:
                w054 += phw_054[nd] * qs
            if quad_fast:
                # the sums below are linear in q and q̈: the modal integrals (computed once per evaluation)
                s_in = gn * q_m0
                s_in_r = gn * q_m1
                s_in54 = gn * q_m0_54
                s_in54_r = gn * q_m1_54
                for k in range(nd):
                    qdd = dy[o + nq + k]
                    s_in += work[17, k] * qdd
                    s_in_r += work[18, k] * qdd
                    s_in54 += work[19, k] * qdd
                    s_in54_r += work[20, k] * qdd
                    cf_m0 += work[18, k] * y[o + k]
                    cf_m54 += work[20, k] * y[o + k]
                if nqs == 1:
                    cf_m0 += work[18, nd] * qs
                    cf_m54 += work[20, nd] * qs
                om2 = om * om
                cf_m0 *= om2
                cf_m54 = om2 * (cf_m54 - w054 * q_m1_54)
                cf_rad = om2 * q_m1
            else:
                cf_rad = 0.0
                for i in range(rs.shape[0]):
                    wi = 0.0
                    wdd = 0.0
                    for k in range(nd):
                        wi += phw_s[i, k] * y[o + k]
                        wdd += phw_s[i, k] * dy[o + nq + k]
                    if nqs == 1:
                        wi += phw_s[i, nd] * qs
                    fi = ms[i] * (wdd + gn)
                    cfi = ms[i] * om * om * rs[i]
                    s_in += fi
                    s_in_r += fi * rs[i]
                    cf_m0 += cfi * wi
                    cf_rad += cfi
                    if rs[i] > r054:
                        s_in54 += fi
                        s_in54_r += fi * rs[i]
                        cf_m54 += cfi * (wi - w054)
            s_z = sfz - s_in
            if sc[S_HINGED] > 0.5:
                m_root = -m_lock
            else:
                m_root = (sfzr - e * sfz) - (s_in_r - e * s_in) - cf_m0
            m54 = (sfzr54 - r054 * sfz54) - (s_in54_r - r054 * s_in54) - cf_m54
            w_tip = 0.0
            for k in range(nd):
                w_tip += tip_w[k] * y[o + k]
            if nqs == 1:
                w_tip += tip_w[nd] * qs
            v_tip = 0.0
            for k in range(nl):
                v_tip += tip_v[k] * y[o + nf + k]
            phi_tip = 0.0
            phi_root = 0.0
            for k in range(nt):
                phi_tip += tip_t[k] * y[o + nf + nl + k]
                phi_root += root_t[k] * y[o + nf + nl + k]
            mom = e * s_z + m_root
            f_rad = cf_rad + srad
            out_bl[b, BL_PSI] = psi % (2.0 * math.pi)
            out_bl[b, BL_BETA] = beta if sc[S_HINGED] > 0.5 else w_tip / (R - e)
            out_bl[b, BL_W_TIP] = w_tip
            out_bl[b, BL_V_TIP] = v_tip
            out_bl[b, BL_PHI_TIP] = phi_tip
            out_bl[b, BL_PITCH] = th_ctrl
            out_bl[b, BL_M_ROOT] = m_root
            out_bl[b, BL_M_054] = m54
            out_bl[b, BL_M_HINGE] = sc[S_K_PITCH] * phi_root
            out_bl[b, BL_S_Z] = s_z
            out_bl[b, BL_ROLL] = mom * sp
            out_bl[b, BL_PITCH_M] = -mom * cp
            out_bl[b, BL_H] = f_rad * cp + sfx * sp
            out_bl[b, BL_Y] = f_rad * sp - sfx * cp
            out_bl[b, BL_TORQUE] = sfxr
            out_bl[b, BL_C_B] = c_b[b]
            fz_tot += s_z
            h_tot += f_rad * cp + sfx * sp
            y_tot += f_rad * sp - sfx * cp
            roll_tot += mom * sp
            pitch_tot += -mom * cp
            torque_tot += sfxr
    ct = 0.0
    if rho > 0.0:
        ct = thrust / (rho * math.pi * R * R * tip * tip)
    dy[nb * stride] = om * inflow_rate(infl, lam0, ct, mu, mu_z) if rho > 0.0 else 0.0
    if rec:
        out_rot[ROT_THRUST] = thrust
        out_rot[ROT_FZ] = fz_tot
        out_rot[ROT_H] = h_tot
        out_rot[ROT_Y] = y_tot
        out_rot[ROT_ROLL] = roll_tot
        out_rot[ROT_PITCH] = pitch_tot
        out_rot[ROT_TORQUE] = torque_tot
        out_rot[ROT_POWER] = torque_tot * om
        out_rot[ROT_LAMBDA0] = lam0
        out_rot[ROT_STALL] = st_ret / area_sum
        out_rot[ROT_STALL_TOTAL] = st_tot / area_sum
        out_rot[ROT_STALL_NEG] = st_neg / area_sum
        out_rot[ROT_REVERSE] = st_rev / area_sum
        out_rot[ROT_CT] = ct


@njit(cache=True)
def rotor_rhs(y, t, c_b, P):
    """Pure right-hand side: returns dy/dt (n_y,) for state y at time t (s) with lock stiffness c_b."""
    dy = np.empty_like(y)
    dummy_el = np.empty((1, 1, EL_N))
    dummy_bl = np.empty((1, BL_N))
    dummy_rot = np.empty(ROT_N)
    rotor_eval(y, t, c_b, P, dy, False, dummy_el, dummy_bl, dummy_rot, np.empty((N_WORK, P[1].shape[0])))
    return dy


@njit(cache=True)
def _check_state(y, P):
    """0 if the state is finite and inside the deflection bound, 1 non-finite, 2 too large."""
    sc = P[0]
    tip_w = P[18]
    tip_v = P[19]
    nb = int(sc[S_N_BLADES])
    nf = int(sc[S_N_F])
    nl = int(sc[S_N_L])
    nt = int(sc[S_N_T])
    nq = nf + nl + nt
    stride = 2 * nq + 1
    for i in range(y.shape[0]):
        if not math.isfinite(y[i]):
            return 1
    bound = sc[S_MAX_DEFL]
    for b in range(nb):
        o = b * stride
        w = 0.0
        for k in range(nf):
            w += tip_w[k] * y[o + k]
        v = 0.0
        for k in range(nl):
            v += tip_v[k] * y[o + nf + k]
        if abs(w) > bound or abs(v) > bound:
            return 2
    return 0


@njit(cache=True, inline="always")
def rk4_stages(y, yt, t, dt, k1, k2, k3, k4, cbm, cb1, P, d_el, d_bl, d_rot, work):
    """Stages 2-4 of one classical RK4 step from ``y`` at ``t`` whose first stage ``k1`` is given; writes
    the new state into ``yt``. The lock stiffness is ``cbm`` at mid-step and ``cb1`` at the end (the
    actuator's exact path). Shared by :func:`rk4_advance` and the env's kernel (rotor_env.envs.kernel), which
    caches ``k1`` from the previous step's recorded evaluation."""
    n = y.shape[0]
    for m in range(n):
        yt[m] = y[m] + 0.5 * dt * k1[m]
    rotor_eval(yt, t + 0.5 * dt, cbm, P, k2, False, d_el, d_bl, d_rot, work)
    for m in range(n):
        yt[m] = y[m] + 0.5 * dt * k2[m]
    rotor_eval(yt, t + 0.5 * dt, cbm, P, k3, False, d_el, d_bl, d_rot, work)
    for m in range(n):
        yt[m] = y[m] + dt * k3[m]
    rotor_eval(yt, t + dt, cb1, P, k4, False, d_el, d_bl, d_rot, work)
    for m in range(n):
        yt[m] = y[m] + dt / 6.0 * (k1[m] + 2.0 * k2[m] + 2.0 * k3[m] + k4[m])


@njit(cache=True)
def rk4_advance(y, t0, dt, n_steps, law, c_hold, law_par, act, P, out_el, out_bl, out_rot, record):
    """Advance one rotor ``n_steps`` RK4 steps of ``dt`` s from time ``t0`` (state ``y`` updated in place).

    law: LAW_HOLD (command ``c_hold`` per blade) or LAW_SECTOR (``law_par`` = C_max, start rad, end rad,
    ramp rad, fade-in s, switch-on time s); act: (n_blades, 2) actuator state (rate-limited command, C_b)
    with actuator parameters in ``law_par[6:8]`` (rate limit N·m/rad/s, lag τ s), updated in place.
    Outputs at the START of each step (from the first RK4 stage, no extra evaluation) go into
    out_el[i], out_bl[i], out_rot[i] when ``record``. Returns (steps done, status): status 0 ok,
    1 non-finite state, 2 deflection beyond the bound (divergence).
    """
    nb = act.shape[0]
    n = y.shape[0]
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    yt = np.empty(n)
    cb0 = np.empty(nb)
    cb1 = np.empty(nb)
    cbm = np.empty(nb)
    work = np.empty((N_WORK, P[1].shape[0]))
    om = P[0][S_OMEGA]
    d_el = np.empty((1, 1, EL_N))
    d_bl = np.empty((1, BL_N))
    d_rot = np.empty(ROT_N)
    for i in range(n_steps):
        t = t0 + i * dt
        for b in range(nb):
            cb0[b] = act[b, 1]
            if law == 1:
                psi_b = om * (t + dt) + 2.0 * math.pi * b / nb
                cmd = sector_law_stiffness(psi_b, t + dt - law_par[5], law_par[0], law_par[1], law_par[2],
                                           law_par[3], law_par[4])
            else:
                cmd = c_hold[b]
            rl, cb = actuator_step(cmd, act[b, 0], act[b, 1], dt, law_par[6], law_par[7])
            act[b, 0] = rl
            act[b, 1] = cb
            cb1[b] = cb
            cbm[b] = 0.5 * (cb0[b] + cb)
        if record:
            rotor_eval(y, t, cb0, P, k1, True, out_el[i], out_bl[i], out_rot[i], work)
        else:
            rotor_eval(y, t, cb0, P, k1, False, d_el, d_bl, d_rot, work)
        rk4_stages(y, yt, t, dt, k1, k2, k3, k4, cbm, cb1, P, d_el, d_bl, d_rot, work)
        status = _check_state(yt, P)
        if status != 0:
            return i, status
        for m in range(n):
            y[m] = yt[m]
    return n_steps, 0


@njit(cache=True)
def rk4_advance_batch(Y, t0, dt, n_steps, law, C_hold, law_par, ACT, P, SC, out_el, out_bl, out_rot, record):
    """Advance many rotors of one preset (a leading batch axis) by calling :func:`rk4_advance` per rotor.

    Y (n_rot, n_y) states, t0 (n_rot,) times, C_hold (n_rot, n_blades), ACT (n_rot, n_blades, 2) and
    SC (n_rot, S.N) per-rotor scalars (flight condition, controls, lock model...) replace P[0]; the other
    packed arrays are shared. Outputs (n_rot, n_steps, ...) when ``record``. Returns (n_rot, 2) int64:
    steps done and status per rotor (see rk4_advance); a diverged rotor stops, the others go on.
    """
    n_rot = Y.shape[0]
    res = np.zeros((n_rot, 2), dtype=np.int64)
    rest = P[1:]
    for r in range(n_rot):
        Pr = (SC[r],) + rest
        done, status = rk4_advance(Y[r], t0[r], dt, n_steps, law, C_hold[r], law_par, ACT[r], Pr,
                                   out_el[r], out_bl[r], out_rot[r], record)
        res[r, 0] = done
        res[r, 1] = status
    return res
