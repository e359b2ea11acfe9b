"""The jitted RHS against the independent vectorised NumPy implementation (issue item 9, last bullet).

The reference builds its own inputs from the preset, the flight condition, the airfoil tables and the Ritz
basis (rotor_env.physics.reference_numpy.reference_rotor), never from the kernel's packed parameters, so
the agreement checks the packing as well as the right-hand side. Tolerance: 1e-10 relative per entry
(floor 1e-9 of the largest entry); the two differ by rounding only (up to ~4e-12 seen): summation order, and
the kernel's table resampled on a uniform Mach grid against the reference's bilinear lookup between the
airfoils' own nodes, which is the same piecewise-linear function because every node is on that grid.
"""

from __future__ import annotations

import numpy as np
import pytest

from rotor_env.config import load_preset
from rotor_env.physics.kernel import rotor_rhs
from rotor_env.physics.reference_numpy import reference_rotor, rk4_numpy, rotor_rhs_numpy
from rotor_env.sim.simulator import FlightCondition, Simulator


def _rel_err(a, b):
    scale = np.maximum(np.abs(b), 1e-9 * np.max(np.abs(b)))
    return float(np.max(np.abs(a - b) / scale))


@pytest.mark.parametrize("preset, kw", [
    ("mi8_v1", {}),
    ("mi8_v1", {"lock_model": "hydraulic", "inflow_model": "momentum"}),
    ("mi8_v1", {"lift_mode": "linear", "inflow_model": "uniform", "tip_loss": False}),
    ("mi8_v1", {"gravity": False, "structural_damping": 0.03, "n_elements": 14, "element_spacing": "uniform"}),
    ("hingeless_6blade", {}),
    ("light_3blade", {}),
])
def test_jitted_rhs_matches_numpy_reference_on_random_states(preset, kw):
    p = load_preset(preset)
    sim = Simulator(p, FlightCondition.level(p, 300 / 3.6), **kw)
    ref = reference_rotor(sim, **{k: v for k, v in kw.items() if k not in ("lock_model", "inflow_model")})
    rng = np.random.default_rng(11)
    y0 = sim.y.copy()
    for k in range(20):
        y = y0 + rng.normal(size=y0.size) * np.maximum(np.abs(y0), 1e-3) * 0.5
        y[-1] = abs(y[-1])
        cb = rng.uniform(0.0, 1.2 * sim.c_max, size=sim.n_blades)
        t = rng.uniform(0.0, 1.0)
        a = rotor_rhs(y, t, cb, sim.fl, sim.model)
        b = rotor_rhs_numpy(y, t, cb, ref)
        # relative 1e-10, per block scale (accelerations, rates, lock-moment rates, inflow)
        assert _rel_err(a, b) < 1e-10, k


def test_reference_follows_new_controls_and_integrates_like_the_simulator():
    """After ``set_controls`` a freshly built reference sees the new controls (it reads ``sim.flight``);
    a hinged revolution with the NumPy RK4 ends where the simulator's does (1e-10 relative; ~2e-13 seen)."""
    p = load_preset("mi8_v1")
    sim = Simulator(p, FlightCondition.level(p, 300 / 3.6))
    th = sim.flight.controls()
    sim.set_controls(th[0] + 0.02, th[1] - 0.01, th[2] + 0.01, th[3] - 0.02)
    ref = reference_rotor(sim)
    assert ref.theta75 == pytest.approx(th[0] + 0.02) and ref.mu == pytest.approx(
        sim.flight.speed_m_s * np.cos(th[3] - 0.02) / (p.rotor.omega_rad_s * p.rotor.radius_m))
    y0 = sim.y.copy()
    yn = rk4_numpy(y0, sim.t, sim.dt, sim.steps_per_rev, np.zeros(sim.n_blades), ref)
    sim.run("hinged", 1, record=False)
    assert _rel_err(yn, sim.y) < 1e-10


def test_reference_refuses_the_swept_tip():
    p = load_preset("mi8_v2_stiff_swept")
    sim = Simulator(p, FlightCondition.level(p, 300 / 3.6))
    with pytest.raises(ValueError, match="swept"):
        reference_rotor(sim)
