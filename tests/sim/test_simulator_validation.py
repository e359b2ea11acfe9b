"""Validation of the simulator kernel against closed-form results (issue item 9).

Every case runs through the production kernel (rotor_env.physics.kernel.rotor_eval) with the allowed
switches: linear lift, prescribed uniform inflow, central hinge, no tip loss, no gravity.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rotor_env.config import load_preset
from rotor_env.physics.loads import BL, ROT
from rotor_env.physics.modes import solve_modes
from rotor_env.sim.simulator import FlightCondition, Simulator, lock_number

A_LIFT = 5.73


def _rigid_central_hinge_preset(twist_deg: float):
    """mi8_v1 with a central hinge, no root cut-out and a linear twist (Johnson's rigid-blade model)."""
    p = load_preset("mi8_v1")
    rotor = dataclasses.replace(p.rotor, hinge_offset_m=0.0, root_cutout_m=0.0, lag_hinge_offset_m=None)
    st = np.asarray(p.blade.r_over_R)
    blade = dataclasses.replace(p.blade, twist_deg=tuple(float(twist_deg * x) for x in st))
    return p.replace(rotor=rotor, blade=blade)


def _johnson(mu, lam, th0, tw, th1c, th1s, gamma):
    """Rigid articulated blade, ν_β = 1, uniform inflow, linear lift, no root cut-out or tip loss.

    Johnson, Helicopter Theory (1980), sec. 5.3-5.4 (first-harmonic balance of β'' + β = γ M_F):
      β0  = γ [θ0/8 (1 + μ²) + θ_tw/10 (1 + 5/6 μ²) + μ θ1s/6 − λ/6]
      β1c = −[8/3 μ (θ0 − 3/4 λ + 3/4 θ_tw) + (1 + 3/2 μ²) θ1s] / (1 − μ²/2)
      β1s = θ1c − 4/3 μ β0 / (1 + μ²/2)
      CT/σ = a/2 [θ0/3 (1 + 3/2 μ²) + θ_tw/4 (1 + μ²) + μ θ1s/2 − λ/2]
    with θ0 the root pitch, θ_tw the linear twist over 0..R and β = β0 + β1c cos ψ + β1s sin ψ.
    """
    b0 = gamma * (th0 / 8 * (1 + mu**2) + tw / 10 * (1 + 5 / 6 * mu**2) + mu * th1s / 6 - lam / 6)
    b1c = -(8 / 3 * mu * (th0 - 0.75 * lam + 0.75 * tw) + (1 + 1.5 * mu**2) * th1s) / (1 - 0.5 * mu**2)
    b1s = th1c - 4 / 3 * mu * b0 / (1 + 0.5 * mu**2)
    ct_s = A_LIFT / 2 * (th0 / 3 * (1 + 1.5 * mu**2) + tw / 4 * (1 + mu**2) + mu * th1s / 2 - lam / 2)
    return b0, b1c, b1s, ct_s


@pytest.mark.parametrize("mu", [0.0, 0.1, 0.2, 0.3, 0.35])
def test_rigid_blade_flapping_matches_johnson_closed_form(mu):
    tw = math.radians(-8.0)
    p = _rigid_central_hinge_preset(math.degrees(tw))
    om, R = p.rotor.omega_rad_s, p.rotor.radius_m
    lam = 0.04
    th75, th1c, th1s = math.radians(9.0), math.radians(1.5), math.radians(-3.0)
    fc = FlightCondition(speed_m_s=mu * om * R, density_kg_m3=1.225, collective_rad=th75,
                         cyclic_lateral_rad=th1c, cyclic_longitudinal_rad=th1s, shaft_pitch_rad=0.0)
    sim = Simulator(p, fc, modes=(1, 0, 0), n_lock=0, n_elements=60, element_spacing="uniform",
                    inflow_model="uniform", prescribed_inflow=lam, lift_mode="linear", lift_slope=A_LIFT,
                    cd0=0.0, tip_loss=False, gravity=False, structural_damping=0.0)
    res = sim.run("hinged", n_revs=10)
    sl = res.last_revs(1)
    psi = res.psi[sl]
    beta = res.blade[sl, 0, BL.BETA]
    b0, b1c, b1s = beta.mean(), 2 * np.mean(beta * np.cos(psi)), 2 * np.mean(beta * np.sin(psi))
    sigma = p.rotor.n_blades * p.blade.chord_m[0] / (math.pi * R)
    ct_s = res.rotor[sl, ROT.CT].mean() / sigma
    gamma = lock_number(p, 1.225, A_LIFT)
    e0, e1c, e1s, ect = _johnson(mu, lam, th75 - 0.75 * tw, tw, th1c, th1s, gamma)
    tol = math.radians(0.2)     # issue item 9: 0.2 deg on the flapping coefficients
    assert abs(b0 - e0) < tol, (math.degrees(b0), math.degrees(e0))
    assert abs(b1c - e1c) < tol, (math.degrees(b1c), math.degrees(e1c))
    assert abs(b1s - e1s) < tol, (math.degrees(b1s), math.degrees(e1s))
    assert abs(ct_s / ect - 1) < 0.02, (ct_s, ect)   # 2 % on CT/σ


# ---------------------------------------------------------------------------------------------------
# Ritz basis and free decay in vacuum
# ---------------------------------------------------------------------------------------------------

C_CASES = [0.0, 1e4, 1e5, 3e5, 1e6]   # 0, intermediate (1e4...3e5) and C_max of mi8_v1, N·m/rad


def _fe_flap(p, c):
    res = solve_modes(p, c)
    idx = [i for i, lab in enumerate(res.labels) if lab.startswith("F")]
    return res, idx


@pytest.mark.parametrize("c", C_CASES + [3e6])
def test_basis_frequencies_match_full_eigen_analysis(c):
    """At any fixed C the reduced model diag(ω²) + C g gᵀ reproduces the FE flap frequencies (F0-F2)
    within 1 % (physics.md: 'at any fixed C, the basis's frequencies match the full eigen-analysis')."""
    from rotor_env.physics.basis import basis_flap_frequencies
    p = load_preset("mi8_v1")
    sim = Simulator(p, FlightCondition(speed_m_s=0.0, density_kg_m3=0.0))
    res, idx = _fe_flap(p, c)
    fe = res.per_rev[idx][:3]
    red = basis_flap_frequencies(sim.basis, c)[:3] / p.rotor.omega_rad_s
    np.testing.assert_allclose(red, fe, rtol=0.01)


def _vacuum_sim(p, **kw):
    fc = FlightCondition(speed_m_s=0.0, density_kg_m3=0.0, collective_rad=0.0)
    kw.setdefault("structural_damping", 0.0)
    return Simulator(p, fc, gravity=False, **kw)


def _peak_frequency(x, dt):
    """Dominant frequency (rad/s) of a sampled signal: Hann-windowed, zero-padded FFT with a parabolic
    refinement of the peak bin."""
    x = (x - x.mean()) * np.hanning(x.size)
    n = 64 * x.size
    spec = np.abs(np.fft.rfft(x, n))
    k = int(np.argmax(spec[1:])) + 1
    a, b, c = np.log(spec[k - 1:k + 2])
    k_ref = k + 0.5 * (a - c) / (a - 2 * b + c)
    return 2 * math.pi * k_ref / (n * dt)


@pytest.mark.parametrize("c", C_CASES)
@pytest.mark.parametrize("mode", [0, 1, 2])
def test_free_decay_rings_at_eigen_frequency(c, mode):
    """Release the blade from the FE mode shape at stiffness C in vacuum, C held: the tip deflection rings
    at the FE eigen-frequency within 1 % (issue item 9)."""
    p = dataclasses.replace(load_preset("mi8_v1"))
    p = p.replace(rotor=dataclasses.replace(p.rotor, lag_damper_Nms_per_rad=0.0))
    sim = _vacuum_sim(p)
    res, idx = _fe_flap(p, c)
    phi = res.shapes[:, idx[mode]]
    bs = sim.basis
    q0 = bs.shapes.T @ bs.model.mass @ phi          # M-orthogonal projection onto the basis
    q0[bs.n_f - bs.n_qs:bs.n_f] = 0.0               # the quasi-static vector is not a state
    scale = 0.01 / abs(sim.model.phi_w_tip @ q0[:bs.n_f])     # 1 cm tip deflection
    stride = 2 * sim.n_q + 1
    for b in range(sim.n_blades):
        sim.y[b * stride:b * stride + sim.n_q] = q0 * scale
    sim.set_lock_stiffness(c)
    n_revs = 12
    out = sim.run("rigid", n_revs=n_revs, stiffness_Nm_per_rad=c)
    w = out.blade[:, 0, BL.W_TIP]
    assert np.max(np.abs(w)) < 0.011       # vacuum, no damping: bounded by the initial amplitude
    f = _peak_frequency(w, sim.dt)
    expect = res.per_rev[idx[mode]] * p.rotor.omega_rad_s
    assert abs(f / expect - 1) < 0.01, (f / p.rotor.omega_rad_s, expect / p.rotor.omega_rad_s)


def test_energy_consistent_while_stiffness_varies():
    """Vacuum, no damping, spring lock about the hub plane with C_b(t) varying: the energy of the
    integrated (condensed) model E = ½|q̇|² + ½ qᵀKq + ½ C_eff β_d² changes only by the work of the
    stiffness change, dE/dt = ½ Ċ_eff β_d² (a time-varying spring is the only non-conservative term).
    With the quasi-static root vector condensed out, C_eff = C ω_s²/(ω_s² + C g_s²) acts on the dynamic
    root slope β_d. Checked to 1 % of E over 8 revolutions at Δψ = 1°."""
    p = load_preset("mi8_v1")
    p = p.replace(rotor=dataclasses.replace(p.rotor, lag_damper_Nms_per_rad=0.0))
    sim = _vacuum_sim(p, dpsi_deg=1.0)
    bs = sim.basis
    nq, nd = sim.n_q, bs.n_f - bs.n_qs
    assert bs.n_qs == 1
    gs, ks = bs.g[nd], bs.omega2[nd]
    rng = np.random.default_rng(3)
    sim.y[:nd] = rng.normal(size=nd) * 0.02
    sim.y[nq:nq + nd] = rng.normal(size=nd) * 0.02 * p.rotor.omega_rad_s

    def c_eff(c):
        return c * ks / (ks + c * gs * gs)

    def energy(y, cb):
        q, qd = y[:nd], y[nq:nq + nd]
        beta = bs.g[:nd] @ q
        return 0.5 * qd @ qd + 0.5 * np.sum(bs.omega2[:nd] * q * q) + 0.5 * c_eff(cb) * beta ** 2, beta

    e0, beta = energy(sim.y, 0.0)
    work = 0.0
    cb_prev = sim.act[0, 1]
    n = 8 * sim.steps_per_rev
    for i in range(n):
        cmd = 0.5 * p.lock.c_max_Nm_per_rad * (1 - math.cos(2 * math.pi * i / 37.0))
        sim.step(np.full(sim.n_blades, cmd), 1, record=False)
        cb = sim.act[0, 1]
        e1, beta1 = energy(sim.y, cb)
        # ∫ ½ Ċ_eff β² dt over the step (C_b linear in the step; trapezoid in β²)
        work += 0.5 * (c_eff(cb) - c_eff(cb_prev)) * 0.5 * (beta ** 2 + beta1 ** 2)
        beta, cb_prev = beta1, cb
    # the varying stiffness pumps the blade (parametric excitation): compare with the energy level reached
    assert abs(e1 - e0 - work) < 0.01 * max(e0, e1), (e0, e1, work)
    assert abs(work) > 0.1 * e0         # the test is not vacuous: the stiffness did work


def test_hydraulic_lock_holds_engagement_angle_and_bleeds():
    """Hydraulic model: engaged with the blade flapped, the lock is a spring about the engagement angle
    (not the hub plane); with C_b = 0 its moment decays as exp(−t/τ_bleed) exactly."""
    p = load_preset("mi8_v1")
    p = p.replace(rotor=dataclasses.replace(p.rotor, lag_damper_Nms_per_rad=0.0))
    sim = _vacuum_sim(p, lock_model="hydraulic", structural_damping=0.05)
    bs = sim.basis
    nq, stride = sim.n_q, 2 * sim.n_q + 1
    # a static flap of 3 deg in the first hinged mode, at rest
    q1 = np.zeros(nq)
    q1[0] = math.radians(3.0) / bs.g[0]
    for b in range(sim.n_blades):
        sim.y[b * stride:b * stride + nq] = q1
    beta_eng = bs.g @ q1[:bs.n_f]
    c_max = p.lock.c_max_Nm_per_rad
    sim.set_lock_stiffness(c_max)
    out = sim.step(np.full(sim.n_blades, c_max), 4 * sim.steps_per_rev)
    beta = out.blade[-sim.steps_per_rev:, 0, BL.BETA]
    # With C_b = C_max held, the hydraulic lock is a spring about the engagement angle, so the blade
    # settles where K_q q = C g β_eng; a spring about the hub plane (or a free hinge) would settle at 0.
    nf = bs.n_f
    k = np.diag(bs.omega2[:nf]) + c_max * np.outer(bs.g, bs.g)
    beta_static = bs.g @ np.linalg.solve(k, c_max * bs.g * beta_eng)   # condensation is exact in statics
    assert beta_static > 0.3 * beta_eng
    assert abs(beta.mean() - beta_static) < math.radians(0.15), (beta.mean(), beta_static)
    # valve open: C_b -> 0 at once (no rate limit in the state set), the moment bleeds with τ
    m0 = sim.y[2 * nq]
    sim.set_lock_stiffness(0.0)
    tau = p.lock.bleed_time_constant_s
    n = 3
    sim.step(np.zeros(sim.n_blades), n, record=False)
    t = n * sim.dt
    assert abs(m0) > 1.0
    assert abs(sim.y[2 * nq] / m0 - math.exp(-t / tau)) < 1e-4
