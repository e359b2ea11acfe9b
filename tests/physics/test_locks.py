"""The sector law, the stiffness actuator and the lock-model selection (rotor_env.physics.locks)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotor_env.config import ConfigError, load_preset
from rotor_env.physics.locks import (
    actuator_step,
    lock_model_code,
    sector_law_params,
    sector_law_stiffness,
    sector_shape,
)

D = math.radians


def test_sector_shape_on_off_and_cosine_ramps():
    """Seed 000 fig. 6 / sec. 3: locked on [180°, 360°], cosine ramps of the stated width centred on edges."""
    s, e, w = D(180), D(360), D(30)
    assert sector_shape(D(270), s, e, w) == 1.0
    assert sector_shape(D(90), s, e, w) == 0.0
    assert sector_shape(D(196), s, e, w) == 1.0          # past the ramp (180 + 15)
    assert sector_shape(D(164), s, e, w) == 0.0          # before it
    assert sector_shape(D(180), s, e, w) == pytest.approx(0.5, abs=1e-12)   # centred on the edge
    assert sector_shape(D(360), s, e, w) == pytest.approx(0.5, abs=1e-12)
    assert sector_shape(D(0), s, e, w) == pytest.approx(0.5, abs=1e-12)     # same azimuth, wrapped
    # the ramp is ½(1 − cos πx), x across the ramp: at a quarter of the ramp 0.5(1 − cos π/4)
    assert sector_shape(D(172.5), s, e, w) == pytest.approx(0.5 * (1 - math.cos(math.pi / 4)), abs=1e-12)
    assert sector_shape(D(7.5), s, e, w) == pytest.approx(0.5 * (1 - math.cos(math.pi / 4)), abs=1e-12)
    assert sector_shape(D(720 + 270), s, e, w) == 1.0    # any revolution
    assert sector_shape(D(179.999), s, e, 0.0) == 0.0 and sector_shape(D(180.001), s, e, 0.0) == 1.0


def test_sector_law_fade_in_and_level():
    c, s, e, w, f = 1e6, D(180), D(360), D(30), 0.5
    assert sector_law_stiffness(D(270), -0.1, c, s, e, w, f) == 0.0          # not switched on yet
    assert sector_law_stiffness(D(270), 0.25, c, s, e, w, f) == pytest.approx(0.5e6)   # half-way
    assert sector_law_stiffness(D(270), 0.6, c, s, e, w, f) == 1e6
    assert sector_law_stiffness(D(90), 0.6, c, s, e, w, f) == 0.0


def test_sector_law_params_from_preset():
    p = load_preset("mi8_v1")
    c, s, e, w, f = sector_law_params(p)
    assert c == p.lock.c_max_Nm_per_rad
    assert (s, e, w) == pytest.approx((D(180), D(360), D(30)))
    assert f == pytest.approx(p.sector_law.fade_in_revs * 2 * math.pi / p.rotor.omega_rad_s)
    with pytest.raises(ConfigError, match="c_max_Nm_per_rad"):
        sector_law_params(p, c_max_Nm_per_rad=float("nan"))


def test_actuator_rate_limit_and_lag():
    """Seed 000 unit 29: the command reaches the blade through a rate limit and a first-order lag."""
    rate, tau, dt = 5e7, 0.005, 1e-3
    rl, cb = 0.0, 0.0
    hist = []
    for _ in range(40):
        rl, cb = actuator_step(1e6, rl, cb, dt, rate, tau)
        hist.append((rl, cb))
    hist = np.array(hist)
    # the rate-limited command ramps at exactly 5e7 N·m/rad/s until it reaches 1e6 (20 ms)
    np.testing.assert_allclose(hist[:19, 0], rate * dt * np.arange(1, 20))
    assert hist[25, 0] == 1e6
    # the lag: for a ramp input the exact first-order response lags the ramp by τ·slope in steady ramp
    assert hist[15, 1] == pytest.approx(hist[15, 0] - rate * tau * (1 - math.exp(-16 * dt / tau)), rel=1e-9)
    assert 0 < hist[-1, 1] <= 1e6 and hist[-1, 1] > 0.99e6
    # no lag: C_b equals the rate-limited command; negative commands clip at 0
    assert actuator_step(-5.0, 0.0, 0.0, dt, rate, 0.0) == (0.0, 0.0)


def test_lock_model_code():
    assert lock_model_code("spring") == 0 and lock_model_code("hydraulic") == 1
    with pytest.raises(ConfigError, match="lock_model"):
        lock_model_code("magnetic")
