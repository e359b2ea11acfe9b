"""Fixed lock laws and the evaluation statistics (agents/)."""

import math

import numpy as np
import pytest

from agents.base import PolicyContext
from agents.evaluate import iqm, iqm_interval, probability_of_improvement, t_interval95
from agents.laws import SectorLaw, SectorParams, make_law
from rotor_env.config import load_preset
from rotor_env.envs.action_map import ActionMap


def _ctx(action_mode="continuous", action_mapping="linear", log_decades=3.0, c_max_Nm_per_rad=1e6, **kw):
    base = dict(n_blades=5, obs_per_blade=9, obs_rotor_width=10,
                action_map=ActionMap(action_mode, action_mapping, log_decades, c_max_Nm_per_rad),
                sector_law=load_preset("mi8_v1").sector_law, control_interval_deg=10.0, episode_revs=20,
                preset_name="mi8_v1")
    base.update(kw)
    return PolicyContext(**base)


def _obs(ctx, psi_deg, time_left=1.0):
    o = np.zeros(ctx.n_blades * ctx.obs_per_blade + ctx.obs_rotor_width, np.float32)
    for b, p in enumerate(psi_deg):
        o[b * ctx.obs_per_blade] = math.sin(math.radians(p))
        o[b * ctx.obs_per_blade + 1] = math.cos(math.radians(p))
    o[-1] = time_left
    return o


def test_azimuths_and_inverse_action_mapping():
    ctx = _ctx()
    psi = [0.0, 72.0, 144.0, 216.0, 288.0]
    np.testing.assert_allclose(np.degrees(ctx.blade_azimuths(_obs(ctx, psi))), psi, atol=1e-4)
    c = np.array([0.0, 1e5, 5e5, 1e6])
    np.testing.assert_allclose(ctx.stiffness_to_action(c), [-1.0, -0.8, 0.0, 1.0], atol=1e-7)
    # log mapping: C = C_max (10^(d u) - 1)/(10^d - 1), u = (a+1)/2 (rotor_env.envs.rotor_sles docstring), inverted
    lg = _ctx(action_mapping="log")
    a = lg.stiffness_to_action(c).astype(float)
    u = (a + 1) / 2
    np.testing.assert_allclose(1e6 * (10 ** (3 * u) - 1) / (10 ** 3 - 1), c, rtol=1e-5, atol=1e-2)
    assert list(_ctx(action_mode="binary").stiffness_to_action(c)) == [0, 0, 1, 1]


def test_sector_law_stiffness_is_the_seed_definition_at_hand_picked_azimuths():
    """The agent's sector law against seed 000's definition, evaluated by hand (not through the
    rotor_env function it wraps): C_max on the retreating half ψ ∈ [180°, 360°), cosine ramps
    ½(1 − cos πx) of the preset's 30° width centred on both edges (seed 000 fig. 6, unit 29), fully faded
    in after the preset's 5 revolutions (unit 30); the agent evaluates it at the middle of the coming
    10° interval. Blades at 170°, 185°, 260°, 355°, 20° -> mid 175°, 190°, 265°, 0°, 25°: C/C_max =
    ½(1 − cos(π/3)) = 0.25, ½(1 − cos(5π/6)) = 0.933, 1, 0.5 (on the edge), 0. Action = 2 C/C_max − 1.
    Tolerance 1e-6 (float32 actions)."""
    ctx = _ctx()
    law = SectorLaw().bind(ctx)
    s = load_preset("mi8_v1").sector_law
    assert (s.start_deg, s.end_deg, s.ramp_width_deg, s.fade_in_revs) == (180.0, 360.0, 30.0, 5.0)
    psi = [170.0, 185.0, 260.0, 355.0, 20.0]
    expect = [0.25, 0.5 * (1 - math.cos(5 * math.pi / 6)), 1.0, 0.5, 0.0]
    act = law.act(_obs(ctx, psi, time_left=0.5))           # 10 of 20 revolutions elapsed: faded in
    np.testing.assert_allclose(act, [2 * c - 1 for c in expect], atol=1e-6)


def test_fade_in_and_other_laws():
    ctx = _ctx()
    law = SectorLaw().bind(ctx)
    start = law.act(_obs(ctx, [265.0] * 5, time_left=1.0))            # just after reset: fading in
    assert np.all(start < -0.99)
    assert np.all(make_law("hinged", ctx).act(_obs(ctx, [0, 90, 180, 270, 300])) == -1.0)
    assert np.all(make_law("rigid", ctx).act(_obs(ctx, [0, 90, 180, 270, 300])) == 1.0)
    adv = make_law("advancing", ctx).act(_obs(ctx, [85, 95, 265, 275, 275], time_left=0.0))
    assert list(np.round(adv)) == [1, 1, -1, -1, -1]
    with pytest.raises(ValueError, match="law"):
        make_law("teeter", ctx)
    with pytest.raises(ValueError, match="level"):
        SectorParams(level=1.5)


def test_batched_observations():
    ctx = _ctx()
    law = SectorLaw().bind(ctx)
    batch = np.stack([_obs(ctx, [0, 72, 144, 216, 288], 0.5), _obs(ctx, [36, 108, 180, 252, 324], 0.5)])
    out = law.act(batch)
    assert out.shape == (2, 5)
    np.testing.assert_array_equal(out[1], law.act(batch[1]))


def test_statistics_closed_forms():
    assert iqm(np.arange(1, 9)) == pytest.approx(4.5)               # mean of 3, 4, 5, 6
    assert probability_of_improvement([np.array([3.0, 4.0])], [np.array([1.0, 2.0])]) == 1.0
    assert probability_of_improvement([np.array([1.0, 2.0])], [np.array([1.0, 2.0])]) == 0.5
    rng = np.random.default_rng(0)
    tasks = [rng.normal(1.0, 0.1, 10), rng.normal(2.0, 0.1, 10)]
    lo, hi = iqm_interval(tasks, n_resamples=500)
    assert lo < iqm(np.concatenate(tasks)) < hi
    # Student-t: n = 2, s = sqrt(2)/... : t(0.975, 1) = 12.706
    assert t_interval95([0.0, 2.0]) == pytest.approx(12.706 * math.sqrt(2) / math.sqrt(2), rel=1e-3)


def test_policies_fly_the_sector_law_and_lock_cap_of_the_env_they_act_in():
    """A user's preset (here Preset.replace of mi8_v1: the name stays 'mi8_v1', sector moved to 150-330 deg, C_max
    halved) must reach the policy from the env itself. Before the fix the paper's law re-loaded the SHIPPED preset
    by name (180-360 deg at 1e6), so at psi = 165 deg it commanded 0 where the env's sector is fully locked."""
    import dataclasses

    import gymnasium as gym

    p = load_preset("mi8_v1")
    user = dataclasses.replace(p, sector_law=dataclasses.replace(p.sector_law, start_deg=150.0, end_deg=330.0,
                                                                  fade_in_revs=0.0),
                               lock=dataclasses.replace(p.lock, c_max_Nm_per_rad=5e5))
    assert user.name == "mi8_v1"
    env = gym.make("rotor_env:RotorSLES-v0", preset=user, speed_range_kmh=(320.0, 330.0))
    ctx = PolicyContext.from_env(env)
    assert ctx.c_max_Nm_per_rad == 5e5 and ctx.sector_law.start_deg == 150.0
    law = make_law("sector", ctx)
    # 165 deg: half a ramp (30 deg wide, centred on the edge) past the start of the user's sector -> fully locked
    c = law.stiffness(np.radians([165.0, 100.0]), np.array([10.0, 10.0]))
    assert c[0] == pytest.approx(5e5) and c[1] == 0.0
    env.close()
