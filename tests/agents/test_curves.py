"""agents.curves: the learning-curve band over seeds (synthetic histories with a known mean and spread)."""

from __future__ import annotations

import numpy as np
import pytest

from agents.curves import band, plot


def _run(tmp_path, name, results):
    d = tmp_path / name / "eval"
    d.mkdir(parents=True)
    np.savez(d / "evaluations.npz", timesteps=np.array([0, 10, 20]), results=np.array(results),
             ep_lengths=np.full((3, 2), 864))
    return d.parent


def test_band_is_the_seed_mean_with_a_bootstrap_interval_inside_the_seed_range(tmp_path):
    runs = [_run(tmp_path, f"s{k}", [[-1.0, -1.0], [-0.9 + 0.1 * k, -0.9 + 0.1 * k], [-0.5, -0.7]])
            for k in range(3)]
    b = band(runs)
    np.testing.assert_array_equal(b["env_steps"], [0, 360, 720])            # decisions x 36 env steps
    np.testing.assert_allclose(b["mean"], [-1.0, -0.8, -0.6])
    assert b["base"] == -1.0 and b["seeds"] == 3
    assert b["low"][1] >= -0.9 - 1e-12 and b["high"][1] <= -0.7 + 1e-12 and b["low"][1] < -0.8 < b["high"][1]
    assert b["low"][0] == b["high"][0] == -1.0                                # no spread at the start
    assert plot({"x": runs}, tmp_path / "c.png").stat().st_size > 1000


def test_runs_on_different_grids_are_refused(tmp_path):
    a = _run(tmp_path, "a", [[-1.0], [-0.9], [-0.8]])
    b = tmp_path / "b" / "eval"
    b.mkdir(parents=True)
    np.savez(b / "evaluations.npz", timesteps=np.array([0, 5, 20]), results=np.zeros((3, 1)),
             ep_lengths=np.zeros((3, 1)))
    with pytest.raises(ValueError, match="different grids"):
        band([a, b.parent])
