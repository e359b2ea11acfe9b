"""The v1 fixed laws (agents.schedules) and their tuner's scorer (agents.tune_v1): closed forms of the scheduled
sector law and the Fourier schedule, the scheduled law with zero gains equal to the sector law, the features read
from the observation by name, the random policy's reproducibility, the parameter files' round trip, and the batched
scorer equal to the evaluation's own episode score."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from agents.base import PolicyContext
from agents.evaluate_v1 import run_episode_v1
from agents.laws import SectorLaw, SectorParams
from agents.schedules import (
    SECTOR_BOUNDS,
    Features,
    FourierLaw,
    RandomLaw,
    ScheduledSectorLaw,
    law_from_dict,
    sigmoid,
)
from rotor_env.envs.v1.conditions import load_split


@pytest.fixture(scope="module")
def env():
    e = gym.make("rotor_env:RotorSLES-v1")
    yield e
    e.close()


@pytest.fixture(scope="module")
def obs_batch(env):
    rows = []
    for s in range(3):
        o, _ = env.reset(seed=s)
        for _ in range(s * 7 + 1):
            o, *_ = env.step(np.zeros(env.action_space.shape, np.float32))
        rows.append(o)
    return np.array(rows)


FEATS = Features((0.37, 0.78, 0.94), (0.02, 0.04, 0.04))


def test_features_are_the_named_observation_entries(env, obs_batch):
    u = env.unwrapped
    names = u.obs_names
    idx = [names.index(n) for n in ("advance_ratio", "weight_coefficient", "density_ratio")]
    ctx = PolicyContext.from_env(env)
    want = (obs_batch[:, idx].astype(float) - np.array(FEATS.centre)) / np.array(FEATS.scale)
    np.testing.assert_allclose(FEATS.of(obs_batch, ctx), want, rtol=0, atol=1e-12)


def test_scheduled_law_with_zero_gains_is_the_sector_law(env, obs_batch):
    ctx = PolicyContext.from_env(env)
    for start, end, ramp, level in ((180.0, 360.0, 30.0, 0.8), (150.0, 330.0, 10.0, 0.5), (20.0, 200.0, 45.0, 0.3)):
        s = ScheduledSectorLaw.from_sector(start, end, ramp, level, FEATS).bind(ctx)
        np.testing.assert_allclose(s.numbers(np.zeros(3)), [start, end - start, ramp, level], rtol=1e-9, atol=1e-9)
        ref = SectorLaw(SectorParams(start, end, ramp, level, 0.0)).bind(ctx)
        np.testing.assert_allclose(s.act(obs_batch), ref.act(obs_batch), rtol=0, atol=1e-6)


def test_scheduled_numbers_are_logistic_in_the_features():
    coef = np.zeros((4, 4))
    coef[1, 0], coef[1, 2] = 0.3, -1.5                       # width: intercept 0.3, gain -1.5 on C_W/sigma
    law = ScheduledSectorLaw(coef, FEATS)
    f = np.array([0.7, 2.0, -1.0])
    lo, hi = SECTOR_BOUNDS[1][1], SECTOR_BOUNDS[1][2]
    assert law.numbers(f)[1] == pytest.approx(lo + (hi - lo) / (1.0 + math.exp(-(0.3 - 1.5 * 2.0))), rel=1e-12)
    assert law.numbers(f)[0] == pytest.approx(180.0, rel=1e-12)              # sigma(0) = 1/2 of [0, 360]


def test_fourier_fraction_closed_form():
    coef = np.zeros((5, 4))
    coef[0, 0], coef[2, 0], coef[3, 1], coef[4, 0] = -1.0, -3.0, 0.5, 0.25  # a0, b1, a2's gain on mu, b2
    law = FourierLaw(coef, FEATS)
    psi = np.array([[0.3, 2.0, 4.0]])
    f = np.array([[1.2, 0.0, 0.0]])
    g = -1.0 - 3.0 * np.sin(psi) + 0.5 * 1.2 * np.cos(2 * psi) + 0.25 * np.sin(2 * psi)
    np.testing.assert_allclose(law.fraction(psi, f), sigmoid(g), rtol=1e-12)


def test_random_law_is_reproducible_and_in_the_box(env, obs_batch):
    ctx = PolicyContext.from_env(env)
    a, b = RandomLaw().bind(ctx), RandomLaw().bind(ctx)
    a.reset(3)
    b.reset(3)
    xa, xb = a.act(obs_batch), b.act(obs_batch)
    np.testing.assert_array_equal(xa, xb)
    assert xa.shape == (3, ctx.n_blades) and np.all(np.abs(xa) <= 1.0) and xa.std() > 0.3


def test_law_files_round_trip(env, obs_batch):
    ctx = PolicyContext.from_env(env)
    rng = np.random.default_rng(1)
    for law in (ScheduledSectorLaw(rng.normal(size=(4, 4)), FEATS), FourierLaw(rng.normal(size=(5, 4)), FEATS)):
        back = law_from_dict(law.to_dict())
        np.testing.assert_array_equal(back.bind(ctx).act(obs_batch), law.bind(ctx).act(obs_batch))
    with pytest.raises(ValueError, match="kind"):
        law_from_dict({"kind": "spline", "coef": [], "features": FEATS.__dict__})


def test_batch_scorer_equals_the_evaluations_episode_score(env):
    """agents.tune_v1.BatchScorer flies the conditions in one vector env: the same window score as eval.py's
    run_episode_v1 (the physics is the same rotor by rotor: tests/envs/test_env_v1.py), to round-off."""
    from agents.tune_v1 import BatchScorer
    conds = load_split("mi8_v1", "level", "medium", "train")[:3]
    sc = BatchScorer("RotorSLES-v1", conds, batch=2)            # a padded last batch too
    law = FourierLaw(np.r_[[-1.0, 0, 0, 0], [0.0] * 4, [-3.0, 0, 0, 0], [0.0] * 8], FEATS)
    got = sc.scores(law.bind(sc.ctx))
    ctx = PolicyContext.from_env(env)
    want = [run_episode_v1(env, law.bind(ctx), seed=0, condition=c, index=k).reward_mean
            for k, c in enumerate(conds)]
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    assert sc.steps == 2 * 2 * env.unwrapped.episode_steps


def test_rebased_coefficients_are_the_same_law_of_the_raw_condition(env, obs_batch):
    # agents.tune_v1 --start-from: a law tuned on one split's features re-expressed on another's must act the same
    # on every observation (the affine map in Features.rebase is exact, so only rounding separates them)
    ctx = PolicyContext.from_env(env)
    rng = np.random.default_rng(3)
    a = Features((0.30, 0.09, 0.85), (0.04, 0.015, 0.1))
    b = Features((0.33, 0.08, 0.80), (0.03, 0.020, 0.2))
    for cls, rows in ((ScheduledSectorLaw, 4), (FourierLaw, 5)):
        coef = rng.normal(0.0, 1.0, (rows, 4))
        law_a = cls(coef, a).bind(ctx)
        law_b = cls(a.rebase(coef, b), b).bind(ctx)
        assert not np.allclose(a.rebase(coef, b), coef)               # the map did move the numbers
        np.testing.assert_allclose(law_b.act(obs_batch), law_a.act(obs_batch), rtol=0, atol=1e-9)
        np.testing.assert_allclose(b.rebase(a.rebase(coef, b), a), coef, rtol=0, atol=1e-12)


def test_compiled_sector_stiffness_is_the_scalar_law_bit_for_bit():
    # agents.schedules._sector_stiffness replaces a Python loop over rotors x blades: the same arithmetic in the same
    # order, so every shipped score (tuned laws, baselines) stays what it was
    from agents.schedules import _sector_stiffness
    from rotor_env.physics.locks import sector_shape
    rng = np.random.default_rng(5)
    psi = rng.uniform(0.0, 2 * math.pi, 4000)
    v = np.c_[rng.uniform(0, 360, 4000), rng.uniform(10, 360, 4000), rng.uniform(0, 90, 4000), rng.uniform(0, 1, 4000)]
    v[::7, 2] = 0.0                                                   # step edges too
    want = [lev * 1e6 * sector_shape(float(p), math.radians(s), math.radians(s + w), math.radians(r))
            for p, (s, w, r, lev) in zip(psi, v, strict=True)]
    np.testing.assert_array_equal(_sector_stiffness(psi, v, 1e6), want)
