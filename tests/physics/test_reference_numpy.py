"""The jitted RHS against the independent vectorised NumPy implementation (issue item 9, last bullet)."""

from __future__ import annotations

import numpy as np
import pytest

from rotor_env.config import load_preset
from rotor_env.physics.kernel import rotor_rhs
from rotor_env.physics.reference_numpy import rotor_rhs_numpy
from rotor_env.sim.simulator import FlightCondition, Simulator


@pytest.mark.parametrize("preset, kw", [
    ("mi8_v1", {}),
    ("mi8_v1", {"lock_model": "hydraulic", "inflow_model": "momentum"}),
    ("mi8_v1", {"lift_mode": "linear", "inflow_model": "uniform", "tip_loss": False}),
    ("hingeless_6blade", {}),
    ("light_3blade", {}),
])
def test_jitted_rhs_matches_numpy_reference_on_random_states(preset, kw):
    p = load_preset(preset)
    sim = Simulator(p, FlightCondition.level(p, 300 / 3.6), **kw)
    rng = np.random.default_rng(11)
    y0 = sim.y.copy()
    for k in range(20):
        y = y0 + rng.normal(size=y0.size) * np.maximum(np.abs(y0), 1e-3) * 0.5
        y[-1] = abs(y[-1])
        cb = rng.uniform(0.0, 1.2 * sim.c_max, size=sim.n_blades)
        t = rng.uniform(0.0, 1.0)
        a = rotor_rhs(y, t, cb, sim.P)
        b = rotor_rhs_numpy(y, t, cb, sim.P)
        # relative 1e-10, per block scale (accelerations, rates, lock-moment rates, inflow)
        scale = np.maximum(np.abs(b), 1e-9 * np.max(np.abs(b)))
        assert np.max(np.abs(a - b) / scale) < 1e-10, k
