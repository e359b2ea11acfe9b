"""Hub loads and the root flap moment recomputed independently of the kernel's own sums.

One revolution of mi8_v1 at 330 km/h (first-guess controls) after ten revolutions under the sector-law
command (no fade-in), stepped one azimuth step at a time so the modal state is read before every step.
From the RECORDED per-element α, Mach and U_T/ΩR (SimResult.element), the recorded λ_0 and the preset
(chord, twist, airfoil of each station, element layout, mass distribution), the tests rebuild the section
loads with rotor_env.physics.airfoils.lookup (the plain bilinear table, not the kernel's fast table) and
Prandtl's tip loss, and integrate them over r with the element widths themselves.

U_P's magnitude is √((M a)² − U_T²); its sign is taken as the one that puts α + φ nearest the rigid pitch
plus a linear share of the recorded tip torsion (it only matters where |φ| is below that estimate's error,
where U_P is small): the source of the torque tolerance.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotor_env.physics.aero import element_edges
from rotor_env.physics.airfoils import lookup
from rotor_env.physics.loads import BL, EL, ROT
from rotor_env.physics.locks import sector_law_params, sector_shape
from rotor_env.physics.structure import interpolation_matrix
from rotor_env.sim.simulator import FlightCondition, Simulator


@pytest.fixture(scope="module")
def rollout(mi8):
    p = mi8
    fc = FlightCondition.level(p, 330 / 3.6)
    sim = Simulator(p, fc)
    c, s0, s1, w, _ = sector_law_params(p)
    nb, n = sim.n_blades, sim.steps_per_rev
    ys, recs = [], []
    for _ in range(11 * n):
        psi = sim.omega * (sim.t + 0.5 * sim.dt) + 2 * math.pi * np.arange(nb) / nb
        ys.append(sim.y.copy())
        recs.append(sim.step(np.array([c * sector_shape(x, s0, s1, w) for x in psi]), 1))
    last = slice(10 * n, 11 * n)
    el = np.concatenate([r.element for r in recs[last]])
    bl = np.concatenate([r.blade for r in recs[last]])
    rot = np.concatenate([r.rotor for r in recs[last]])
    prev_beta = np.concatenate([r.blade for r in recs[9 * n:10 * n]])[:, :, BL.BETA]
    assert np.max(np.abs(prev_beta - bl[:, :, BL.BETA])) < 1e-4      # periodic: spectral derivatives below
    # section loads from the recorded element channels
    R, om, e = p.rotor.radius_m, p.rotor.omega_rad_s, p.rotor.hinge_offset_m
    edges = element_edges(p.rotor.root_cutout_m, R, sim.r_el_m.size)
    r, dr = 0.5 * (edges[1:] + edges[:-1]), np.diff(edges)
    np.testing.assert_allclose(r, sim.r_el_m, rtol=1e-14)
    b_ = p.blade
    st, names = np.asarray(b_.r_over_R), sorted(set(b_.airfoil))
    iaf = [names.index(b_.airfoil[k]) for k in np.clip(np.searchsorted(st, r / R, side="right") - 1, 0, st.size - 1)]
    pk = sim.airfoils
    chord = np.interp(r / R, st, b_.chord_m)
    tw = np.radians(np.interp(r / R, st, b_.twist_deg) - np.interp(0.75, st, b_.twist_deg))
    th75, th1c, th1s, a_s = fc.controls()
    tip, a_snd = om * R, fc.speed_of_sound_m_s
    mu_z = -fc.speed_m_s * math.sin(a_s) / tip
    fz = np.zeros(el.shape[:3])
    fx = np.zeros(el.shape[:3])
    for i in range(n):
        lam = mu_z + rot[i, ROT.LAMBDA0]
        tipf = 2 / math.pi * np.arccos(np.minimum(np.exp(-0.5 * nb * (1 - r / R) / max(abs(lam), 0.005)), 1.0))
        for b in range(nb):
            ps = bl[i, b, BL.PSI]
            th = th75 + th1c * math.cos(ps) + th1s * math.sin(ps) + tw + bl[i, b, BL.PHI_TIP] * (r - e) / (R - e)
            for k in range(r.size):
                al, mach, ut = el[i, b, k, EL.ALPHA], el[i, b, k, EL.MACH], el[i, b, k, EL.UT] * tip
                u = mach * a_snd
                upa = math.sqrt(max(u * u - ut * ut, 0.0))
                up = min((upa, -upa), key=lambda v, al=al, ut=ut, t=th[k]:
                         abs((al + math.atan2(v, ut) - t + math.pi) % (2 * math.pi) - math.pi))
                cl, cd, _ = lookup(pk.coef, pk.alpha_rad, pk.mach, iaf[k], al, mach)
                qd = 0.5 * fc.density_kg_m3 * chord[k] * u * dr[k]
                fz[i, b, k] = qd * (cl * tipf[k] * ut - cd * up)
                fx[i, b, k] = qd * (cl * tipf[k] * up + cd * ut)
    return {"sim": sim, "p": p, "fc": fc, "el": el, "bl": bl, "rot": rot, "fz": fz, "fx": fx, "r": r,
            "y": np.array(ys[last])}


def test_thrust_and_torque_from_an_independent_quadrature_of_the_element_forces(rollout):
    """Σ_b Σ_e f_z,e (and f_x,e r_e) from the recorded element flow against the kernel's ROT.THRUST and
    ROT.TORQUE, every step of the revolution. Tolerance: thrust 1e-5 of its peak (3.7e-7 seen: the U_P
    sign only enters through the drag term); torque 1e-3 of its peak (3.3e-4 seen: the sign of U_P enters
    the induced term c_l U_P where |φ| is below the pitch estimate's error)."""
    rot, fz, fx, r = rollout["rot"], rollout["fz"], rollout["fx"], rollout["r"]
    thrust = fz.sum(axis=(1, 2))
    torque = (fx * r).sum(axis=(1, 2))
    assert np.max(np.abs(thrust - rot[:, ROT.THRUST])) < 1e-5 * np.abs(rot[:, ROT.THRUST]).max()
    assert np.max(np.abs(torque - rot[:, ROT.TORQUE])) < 1e-3 * np.abs(rot[:, ROT.TORQUE]).max()


def test_root_moment_from_force_summation_has_the_known_deviation_from_the_lock_moment(rollout):
    """KNOWN DEVIATION. The kernel records the articulated blade's root moment as the lock moment
    M_root = C_b (β − β_ref). Here it is rebuilt by force summation about the flap hinge from recorded
    quantities: M = Σ_e f_z,e (r_e − e) − ∫ m ẅ (r − e) dr − Ω² ∫ m r w dr − g cos α_s ∫ m (r − e) dr (tip
    mass included), w(r, t) from the recorded modal state (the condensed quasi-static vector from the
    recorded β), evaluated with the FE interpolation on 2001 points, ẅ by spectral differentiation over the
    periodic revolution. Lag and torsion couplings of the flap equation are not in this sum.

    Measured (mi8_v1, 330 km/h, sector command): rms deviation 1.37 kN·m against a peak lock moment of
    30.8 kN·m (4.5 %), mean deviation 0.02 kN·m. Asserted: rms within [1.0, 3.0] kN·m and mean below
    0.2 kN·m. The couplings issue fixes its cause; when it does, this test fails and the band becomes an
    upper bound."""
    sim, p, fc, bl = rollout["sim"], rollout["p"], rollout["fc"], rollout["bl"]
    R, om, e = p.rotor.radius_m, p.rotor.omega_rad_s, p.rotor.hinge_offset_m
    bs = sim.basis
    nq, nf, nd, nb = bs.n_q, bs.n_f, bs.n_f - bs.n_qs, sim.n_blades
    stride = 2 * nq + 1
    y = rollout["y"]
    n = y.shape[0]
    q = np.stack([y[:, b * stride:b * stride + nf] for b in range(nb)], 1)
    qd = np.stack([y[:, b * stride + nq:b * stride + nq + nf] for b in range(nb)], 1)
    g = np.asarray(bs.g)
    qs = (bl[:, :, BL.BETA] - q[:, :, :nd] @ g[:nd]) / g[nd] if bs.n_qs else None
    if qs is not None:
        q = q.copy()
        q[:, :, nd] = qs
    xs = np.linspace(e, R, 2001)
    wq = np.full(xs.size, xs[1] - xs[0])
    wq[[0, -1]] *= 0.5
    mw = np.append(np.interp(xs / R, p.blade.r_over_R, p.blade.mass_kg_per_m) * wq, p.blade.tip_mass_kg)
    rs = np.append(xs, R)
    phi = interpolation_matrix(bs.model, rs, "flap") @ bs.shapes[:, :nf]
    k = np.fft.rfftfreq(n, d=1.0 / n) * om

    def ddt(x, order=1):
        return np.fft.irfft(np.fft.rfft(x, axis=0) * ((1j * k[:, None, None]) ** order), n=n, axis=0)

    qdd = ddt(qd)
    if qs is not None:
        qdd[:, :, nd] = ddt(qs[:, :, None], 2)[:, :, 0]
    m_aero = (rollout["fz"] * (rollout["r"] - e)).sum(-1)
    m_inertia = (qdd @ phi.T * (mw * (rs - e))).sum(-1)
    m_cf = om ** 2 * (q @ phi.T * (mw * rs)).sum(-1)
    m_weight = 9.80665 * math.cos(fc.shaft_pitch_rad) * np.sum(mw * (rs - e))
    m_fs = m_aero - m_inertia - m_cf - m_weight
    m_lock = bl[:, :, BL.C_B] * (bl[:, :, BL.BETA] - sim.beta_ref_rad)
    d = m_fs - m_lock
    rms = float(np.sqrt(np.mean(d ** 2)))
    assert np.abs(m_lock).max() > 2e4                       # the lock does carry load here
    assert 1.0e3 < rms < 3.0e3, rms
    assert abs(float(d.mean())) < 0.2e3, d.mean()
