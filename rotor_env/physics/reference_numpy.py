"""Independent, vectorised NumPy implementation of the rotor right-hand side (issue item 9, last bullet).

Written from the equations in rotor_env.physics.kernel / aero / inflow (not the jitted code with the JIT
off): whole-rotor arrays (n_blades, n_elements), ``np.arctan2``, a bilinear table lookup through
``np.searchsorted`` on the reconstructed grids, matrix products for the modal sums and projections. It
reads the same packed parameters ``P`` as the kernel, so tests/test_simulator_reference.py can compare the
two on random states (agreement to 1e-10 relative), and benchmarks/bench_sim.py times both.
"""

from __future__ import annotations

import math

import numpy as np

from .kernel import E_AF, E_CHORD, E_DR, E_R, E_TWIST, S

__all__ = ["rotor_rhs_numpy", "rk4_numpy"]


def _bilinear(tab: np.ndarray, grid: np.ndarray, i_af: np.ndarray, alpha: np.ndarray, mach: np.ndarray):
    """c_l, c_d, c_m from the (n_af, n_mach, n_alpha, 3) table: grids rebuilt from (α0, 1/dα, 1/dM)."""
    n_af, n_m, n_a, _ = tab.shape
    a_grid = grid[0] + np.arange(n_a) / grid[1]
    m_grid = np.arange(n_m) / grid[2]
    ia = np.clip(np.searchsorted(a_grid, alpha, side="right") - 1, 0, n_a - 2)
    fa = (alpha - a_grid[ia]) / (a_grid[ia + 1] - a_grid[ia])
    mc = np.clip(mach, m_grid[0], m_grid[-1])
    im = np.clip(np.searchsorted(m_grid, mc, side="right") - 1, 0, n_m - 2)
    fm = (mc - m_grid[im]) / (m_grid[im + 1] - m_grid[im])
    v00 = tab[i_af, im, ia]
    v01 = tab[i_af, im, ia + 1]
    v10 = tab[i_af, im + 1, ia]
    v11 = tab[i_af, im + 1, ia + 1]
    fa, fm = fa[..., None], fm[..., None]
    v = (1 - fm) * ((1 - fa) * v00 + fa * v01) + fm * ((1 - fa) * v10 + fa * v11)
    return v[..., 0], v[..., 1], v[..., 2]


def rotor_rhs_numpy(y: np.ndarray, t: float, c_b: np.ndarray, P: tuple) -> np.ndarray:
    """dy/dt of the flat rotor state ``y`` at time ``t`` (s) with lock stiffness ``c_b`` (n_blades,)."""
    (sc, el, phw, phws, phv, pht, kdiag, gvec, dmat, qgrav1, tab, grid, _m, _c, _cn,
     _rs, _ms, _phws_s, _tw, _tv, _tt, _rt, _w54) = P
    om, R = sc[S.OMEGA], sc[S.RADIUS]
    tip = om * R
    nb = int(sc[S.N_BLADES])
    nf, nl, nt = int(sc[S.N_F]), int(sc[S.N_L]), int(sc[S.N_T])
    nq = nf + nl + nt
    infl = int(sc[S.INFLOW])
    mu, mu_z = sc[S.MU], sc[S.MU_Z]
    stride = 2 * nq + 1
    blades = y[:nb * stride].reshape(nb, stride)
    q, qd, m_state = blades[:, :nq], blades[:, nq:2 * nq], blades[:, 2 * nq]
    lam0 = y[nb * stride]

    psi = om * t + 2 * math.pi * np.arange(nb) / nb                   # (nb,)
    cp, sp = np.cos(psi)[:, None], np.sin(psi)[:, None]
    r = el[:, E_R][None, :]
    qgrav = sc[S.G_NORMAL] * qgrav1     # generalised weight
    nqs = int(sc[S.N_QS])
    nd = nf - nqs            # dynamic flap coordinates; a quasi-static last vector is condensed below
    # modal kinematics (nb, n_el)
    ws = q[:, :nd] @ phws[:nd]
    wd = qd[:, :nd] @ phw[:nd]
    vd = qd[:, nf:nf + nl] @ phv
    ph = q[:, nf + nl:] @ pht
    # inflow
    if infl == 0:
        lam = np.full((nb, r.shape[1]), lam0)
        lam_mean = lam0
    else:
        lam_mean = mu_z + lam0
        if infl == 2:
            chi = math.atan2(mu, max(lam_mean, 1e-9))
            if math.sin(chi) < 1e-6:
                kx = 0.0
            else:
                kx = 4.0 / 3.0 * (1 - math.cos(chi) - 1.8 * mu ** 2) / math.sin(chi)
            ky = -2.0 * mu
            lam = mu_z + lam0 * (1 + (kx * cp + ky * sp) * r / R)
        else:
            lam = np.full((nb, r.shape[1]), mu_z + lam0)
    if sc[S.TIP_LOSS] > 0.5:
        f = 0.5 * nb * (1 - el[:, E_R] / R) / max(abs(lam_mean), 0.005)
        tipf = 2 / math.pi * np.arccos(np.minimum(np.exp(-f), 1.0))
    else:
        tipf = np.ones(el.shape[0])
    vc = sc[S.V_INPLANE]
    ut = om * r + vc * sp - vd
    up = lam * tip + wd + vc * cp * ws
    theta = (sc[S.THETA75] + sc[S.THETA1C] * cp + sc[S.THETA1S] * sp) + el[:, E_TWIST][None, :] + ph
    chord = el[:, E_CHORD][None, :]
    rho = sc[S.RHO]
    if int(sc[S.LIFT_MODE]) == 1:
        lin = sc[S.LIFT_SLOPE] * (theta * ut - up) * tipf
        h = 0.5 * rho * chord
        fz = h * (lin * ut - sc[S.CD0] * up * ut)
        fx = h * (lin * up + sc[S.CD0] * ut ** 2)
        mphi = np.zeros_like(fz)
    else:
        alpha = np.mod(theta - np.arctan2(up, ut) + math.pi, 2 * math.pi) - math.pi
        u = np.hypot(ut, up)
        i_af = np.broadcast_to(el[:, E_AF].astype(int)[None, :], ut.shape)
        cl, cd, cm = _bilinear(tab, grid, i_af, alpha, u / sc[S.A_SOUND])
        cl = cl * tipf
        qdyn = 0.5 * rho * chord * u
        fz = qdyn * (cl * ut - cd * up)
        fx = qdyn * (cl * up + cd * ut)
        mphi = qdyn * u * chord * cm
    dr = el[:, E_DR][None, :]
    fz, fx, mphi = fz * dr, fx * dr, mphi * dr
    # generalised forces and the structural terms
    Q = np.concatenate([fz @ phw.T, fx @ phv.T, mphi @ pht.T], axis=1)
    g_d, k_d = gvec[:nd], kdiag[:nd]
    beta_d = q[:, :nd] @ g_d
    betad_d = qd[:, :nd] @ g_d
    if int(sc[S.LOCK]) == 0:
        if nqs:
            gs, ks = gvec[nd], kdiag[nd]
            qs = (Q[:, nd] + qgrav[nd] - c_b * gs * (beta_d - sc[S.BETA_REF])) / (ks + c_b * gs ** 2)
            beta = beta_d + gs * qs
        else:
            beta = beta_d
        m_lock = -c_b * (beta - sc[S.BETA_REF])
        dm = np.zeros(nb)
    else:
        m_lock = m_state
        bleed = np.maximum(1 - c_b / sc[S.C_MAX], 0.0) * m_lock / sc[S.TAU_BLEED]
        betad = betad_d
        if nqs:
            gs, ks = gvec[nd], kdiag[nd]
            betad = betad_d + gs * gs * (-c_b * betad_d - bleed) / (ks + c_b * gs ** 2)
        dm = -c_b * betad - bleed
    qdd = Q - q * kdiag[None, :] - qd @ dmat.T
    qdd[:, :nf] += qgrav[None, :] + m_lock[:, None] * gvec[None, :]
    if nqs:
        qdd[:, nd:nf] = 0.0
    del k_d
    dy = np.empty_like(y)
    out = dy[:nb * stride].reshape(nb, stride)
    out[:, :nq] = qd
    out[:, nd:nf] = 0.0
    out[:, nq:2 * nq] = qdd
    out[:, 2 * nq] = dm
    if rho > 0:
        ct = fz.sum() / (rho * math.pi * R ** 2 * tip ** 2)
        lam_t = mu_z + lam0
        vt = math.sqrt(mu ** 2 + lam_t ** 2)
        dy[nb * stride] = 0.0 if infl == 0 else om * (ct - 2 * vt * lam0) / (8 / (3 * math.pi))
    else:
        dy[nb * stride] = 0.0
    return dy


def rk4_numpy(y: np.ndarray, t0: float, dt: float, n_steps: int, c_b: np.ndarray, P: tuple) -> np.ndarray:
    """Classical RK4 with the NumPy RHS and a constant lock stiffness ``c_b`` (benchmark reference)."""
    y = y.copy()
    for i in range(n_steps):
        t = t0 + i * dt
        k1 = rotor_rhs_numpy(y, t, c_b, P)
        k2 = rotor_rhs_numpy(y + 0.5 * dt * k1, t + 0.5 * dt, c_b, P)
        k3 = rotor_rhs_numpy(y + 0.5 * dt * k2, t + 0.5 * dt, c_b, P)
        k4 = rotor_rhs_numpy(y + dt * k3, t + dt, c_b, P)
        y += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return y
