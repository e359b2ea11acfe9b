"""Conformance of RotorSLES-v0 (issue 6): checkers, determinism, pickling, validation, wrappers, fuzzing.

Most tests use 300-330 km/h (FAST) to keep the suite short; the default range (300-360 km/h, where the
shipped trimmed-state grid converges for mi8_v1 at 12 t) is exercised by
test_default_env_resets_across_its_whole_speed_range and the acceptance check env-conformance.
"""

from __future__ import annotations

import math
import pickle
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rotor_env import ConfigError
from rotor_env.envs.batch import _template
from rotor_env.envs.config import DEFAULT_REWARD_WEIGHTS, OBS_BLADE_NAMES, OBS_ROTOR_NAMES
from rotor_env.envs.rotor_sles import RotorSLESEnv

FAST = {"speed_range_kmh": (300.0, 330.0)}


@pytest.fixture(scope="module")
def env() -> RotorSLESEnv:
    return RotorSLESEnv(**FAST)


def rollout(e: gym.Env, seed: int, n: int = 100, action_seed: int = 0):
    obs, _ = e.reset(seed=seed)
    rng = np.random.default_rng(action_seed)
    out = [obs]
    rews = []
    for _ in range(n):
        obs, r, term, trunc, _ = e.step(rng.uniform(-1, 1, e.action_space.shape).astype(np.float32))
        out.append(obs)
        rews.append(r)
        if term or trunc:
            obs, _ = e.reset()
    return np.array(out), np.array(rews)


def test_make_in_fresh_process_without_import():
    code = ("import gymnasium as gym; e = gym.make('rotor_env:RotorSLES-v0', speed_range_kmh=(300, 330)); "
            "o, _ = e.reset(seed=0); o, r, te, tr, i = e.step(e.action_space.sample()); "
            "assert e.observation_space.contains(o) and isinstance(r, float); "
            "assert e.spec.max_episode_steps is None; print('ok')")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.strip().endswith("ok")


def test_import_registers_and_exports():
    import rotor_env
    assert "RotorSLES-v0" in gym.registry
    spec = gym.spec("RotorSLES-v0")
    # no registered TimeLimit: the env truncates at its own horizon (test_registered_horizon_is_the_envs)
    assert spec.max_episode_steps is None and spec.vector_entry_point is not None
    assert rotor_env.RotorSLESEnv is RotorSLESEnv


@pytest.mark.parametrize("mode", ["continuous", "binary"])
def test_gymnasium_and_sb3_checkers_no_warnings(mode):
    from gymnasium.utils.env_checker import check_env as gym_check
    from stable_baselines3.common.env_checker import check_env as sb3_check
    e = gym.make("rotor_env:RotorSLES-v0", action_mode=mode, **FAST).unwrapped
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        gym_check(e)
        sb3_check(e, warn=True)
    assert [str(x.message) for x in w] == []


def test_spaces_and_layout(env):
    nb = env.n_blades
    assert env.observation_space.shape == (env.obs_per_blade * nb + env.obs_rotor_width,)
    assert env.observation_space.dtype == np.float32
    assert env.obs_per_blade == len(OBS_BLADE_NAMES) and env.obs_rotor_width == len(OBS_ROTOR_NAMES)
    assert len(env.obs_names) == env.observation_space.shape[0]
    obs, _ = env.reset(seed=3)
    for b in range(nb):
        blk = obs[b * env.obs_per_blade:(b + 1) * env.obs_per_blade]
        assert blk[0] ** 2 + blk[1] ** 2 == pytest.approx(1.0, abs=1e-5)
    assert obs[-1] == 1.0                          # time left at the start


def test_same_seed_bit_identical_and_different_seeds_differ(env):
    a, ra = rollout(env, 7)
    b, rb = rollout(env, 7)
    c, _ = rollout(env, 8)
    assert np.array_equal(a, b) and np.array_equal(ra, rb)
    assert not np.array_equal(a, c)


def test_pickle_round_trip_reproduces_rollout(env):
    env.reset(seed=11)
    for _ in range(5):
        env.step(np.zeros(env.n_blades, np.float32))
    clone = pickle.loads(pickle.dumps(env))
    acts = np.random.default_rng(1).uniform(-1, 1, (30, env.n_blades))
    r1 = [env.step(a)[:2] for a in acts]
    r2 = [clone.step(a)[:2] for a in acts]
    for (o1, x1), (o2, x2) in zip(r1, r2, strict=True):
        assert np.array_equal(o1, o2) and x1 == x2


def test_reward_is_sum_of_terms_and_info_complete(env):
    env.reset(seed=0)
    for _ in range(40):
        _, r, _, _, info = env.step(env.action_space.sample())
    assert r == pytest.approx(info["reward_stall"] + info["reward_exceedance"] + info["reward_pilot"]
                              + info["reward_actuation"], rel=1e-12, abs=1e-12)
    for k in ("stall_area_fraction", "stall_area_fraction_total", "negative_stall_area_fraction",
              "reverse_flow_area_fraction", "root_moment_exceedance", "peak_root_moment_ratio", "pilot_residual"):
        assert isinstance(info[k], float) and math.isfinite(info[k])
    assert info["reward_stall"] == pytest.approx(-DEFAULT_REWARD_WEIGHTS["stall"] * info["stall_area_fraction"])


def test_truncation_after_episode_revs():
    e = RotorSLESEnv(episode_revs=1, **FAST)
    e.reset(seed=0)
    for k in range(36):
        _, _, term, trunc, _ = e.step(np.zeros(5, np.float32))
        assert not term
        assert trunc == (k == 35)
    with pytest.raises(RuntimeError, match="reset"):
        e.step(np.zeros(5, np.float32))


@pytest.mark.parametrize("kwargs, name", [
    ({"preset": "no_such_preset"}, "preset"),
    ({"speed_range_kmh": (100, 200)}, "speed_range_kmh"),
    ({"speed_range_kmh": "fast"}, "speed_range_kmh"),
    ({"masses_kg": [1.0]}, "masses_kg"),
    ({"altitudes_m": [1e5]}, "altitudes_m"),
    ({"lock_model": "glue"}, "lock_model"),
    ({"action_mode": "discrete"}, "action_mode"),
    ({"action_mapping": "cubic"}, "action_mapping"),
    ({"log_decades": -1}, "log_decades"),
    ({"control_interval_deg": 7}, "control_interval_deg"),
    ({"control_interval_deg": float("nan")}, "control_interval_deg"),
    ({"reward_weights": {"stal": 1.0}}, "reward_weights"),
    ({"reward_weights": {"stall": -1.0}}, "reward_weights"),
    ({"episode_revs": 0}, "episode_revs"),
    ({"episode_revs": 2.5}, "episode_revs"),
    ({"scenario": "hover"}, "scenario"),
    ({"pullup_collective_deg": 30}, "pullup_collective_deg"),
    ({"gust_speed_m_s": 1e3}, "gust_speed_m_s"),
    ({"gust_length_revs": 0}, "gust_length_revs"),
    ({"pilot_gain": 3}, "pilot_gain"),
    ({"render_mode": "human"}, "render_mode"),
])
def test_bad_kwargs_rejected_with_their_name(kwargs, name):
    with pytest.raises(ConfigError, match=name):
        RotorSLESEnv(**{**FAST, **kwargs})


def test_bad_actions_raise_and_out_of_bounds_clipped(env):
    env.reset(seed=1)
    with pytest.raises(ValueError, match="NaN"):
        env.step(np.full(5, np.nan))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(4))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros((2, 5)))
    clone = pickle.loads(pickle.dumps(env))
    o1 = env.step(np.array([5.0, -7.0, 1.0, -1.0, 100.0]))[0]
    o2 = clone.step(np.array([1.0, -1.0, 1.0, -1.0, 1.0]))[0]
    assert np.array_equal(o1, o2)
    b = RotorSLESEnv(action_mode="binary", **FAST)
    b.reset(seed=0)
    with pytest.raises(ValueError, match="binary"):
        b.step(np.full(5, 0.5))


def test_log_mapping_endpoints():
    e = RotorSLESEnv(action_mapping="log", **FAST)
    am = e.action_map
    c = am.stiffness(np.array([[0.0, 0.5, 1.0]]))
    cmax = e.cfg.preset.lock.c_max_Nm_per_rad
    # C = C_max (10^(d u) - 1)/(10^d - 1): 0 and C_max at the ends, (10^1.5 - 1)/(10^3 - 1) C_max at u = 1/2
    assert c[0, 0] == 0.0 and c[0, 2] == pytest.approx(cmax)
    assert c[0, 1] == pytest.approx(cmax * (10 ** 1.5 - 1) / 999, rel=1e-12)


def test_common_wrappers(env):
    from gymnasium.wrappers import ClipAction, FlattenObservation, NormalizeObservation, RecordEpisodeStatistics
    e = RecordEpisodeStatistics(NormalizeObservation(ClipAction(FlattenObservation(
        RotorSLESEnv(episode_revs=1, **FAST)))))
    e.reset(seed=0)
    info = {}
    for _ in range(36):
        obs, r, term, trunc, info = e.step(e.action_space.sample() * 3)
        assert np.all(np.isfinite(obs))
    assert trunc and "episode" in info and info["episode"]["l"] == 36


actions = st.lists(st.lists(st.floats(-1e6, 1e6, allow_nan=False, width=32), min_size=5, max_size=5),
                   min_size=1, max_size=12)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seq=actions, pattern=st.sampled_from(["as_is", "extreme", "switching"]), seed=st.integers(0, 2 ** 16))
def test_fuzz_actions_keep_observations_finite_and_inside(env, seq, pattern, seed):
    env.reset(seed=seed)
    for k, a in enumerate(seq * 3):
        a = np.asarray(a, np.float64)
        if pattern == "extreme":
            a = np.sign(a) + (a == 0)
        elif pattern == "switching":
            a = np.full(5, 1.0 if k % 2 else -1.0)
        obs, r, term, trunc, info = env.step(a)
        assert env.observation_space.contains(obs) and np.all(np.isfinite(obs))
        assert math.isfinite(r)
        if term or trunc:
            break


def test_render_rgb_array():
    e = RotorSLESEnv(render_mode="rgb_array", episode_revs=1, **FAST)
    e.reset(seed=0)
    for _ in range(10):
        e.step(np.ones(5, np.float32))
    img = e.render()
    assert img.shape == (256, 256, 3) and img.dtype == np.uint8
    assert RotorSLESEnv.metadata["render_fps"] > 0


@pytest.mark.parametrize("scenario", ["pullup", "gust"])
def test_scenarios_run(scenario):
    e = RotorSLESEnv(scenario=scenario, pullup_start_rev=1, gust_start_rev=1, episode_revs=3, **FAST)
    e.reset(seed=0)
    x0 = e.controls_rad.copy()
    for _ in range(3 * 36):
        obs, r, term, trunc, _ = e.step(np.zeros(5, np.float32))
        assert np.all(np.isfinite(obs)) and not term
    if scenario == "pullup":
        assert e.controls_rad[0] > x0[0] + 0.5 * math.radians(1.0)


def test_kernel_matches_simulator_step():
    """The env kernel integrates exactly the simulator's RK4 (the cached first stage changes nothing)."""
    from rotor_env.sim.simulator import Simulator
    e = RotorSLESEnv(pilot_gain=0.0, **FAST)
    e.reset(seed=0, options={"speed_kmh": 320.0})
    b = e._b
    sim = Simulator(e.cfg.preset, _template(e.cfg).flight, lock_model=e.cfg.lock_model)
    sim.fl[:] = b.FL[0]        # the env rotor's flight record (controls as the env packed them)
    sim.set_state({"y": b.Y[0], "act": b.ACT[0], "t": b.T0[0]})
    cmd = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
    for _ in range(10):
        e.step(2 * cmd - 1)
        sim.step(cmd * b.c_max, 2, record=False)
    np.testing.assert_allclose(b.Y[0], sim.y, rtol=1e-9, atol=1e-9 * np.max(np.abs(sim.y)))


def test_checker_with_render_mode_no_warnings():
    from gymnasium.utils.env_checker import check_env as gym_check
    e = gym.make("rotor_env:RotorSLES-v0", render_mode="rgb_array", **FAST).unwrapped
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        gym_check(e)
    assert [str(x.message) for x in w] == []


def test_fresh_process_resets_from_the_cache_without_trimming():
    e = RotorSLESEnv(**FAST)
    for v in (300.0, 310.0, 320.0, 330.0):      # every grid point of the range is in the cache after this
        e.reset(seed=0, options={"speed_kmh": v})
    code = ("from rotor_env.sim import trim; from rotor_env.envs.rotor_sles import RotorSLESEnv; "
            "e = RotorSLESEnv(speed_range_kmh=(300, 330)); [e.reset(seed=s) for s in range(20)]; "
            "print(trim.SOLVE_COUNT)")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.strip().splitlines()[-1] == "0"


def test_default_env_resets_across_its_whole_speed_range():
    # The defaults must work as they ship: every speed of the default range has converged trims in the
    # shipped grid (the reset interpolates the two neighbouring grid speeds), up to its 360 km/h edge.
    e = gym.make("rotor_env:RotorSLES-v0")
    lo, hi = e.unwrapped.cfg.speed_range_kmh
    assert (lo, hi) == (300.0, 360.0)
    for k, v in enumerate((lo, 333.3, 355.0, hi)):
        obs, info = e.reset(seed=k, options={"speed_kmh": v})
        assert e.observation_space.contains(obs)
        obs, r, term, trunc, info = e.step(e.action_space.sample())
        assert np.isfinite(r) and not term
    for seed in range(5):                                 # drawn speeds
        obs, _ = e.reset(seed=100 + seed)
        assert lo <= e.unwrapped.flight_condition["speed_kmh"] <= hi
    e.close()


def test_registered_horizon_is_the_envs():
    """gym.make("rotor_env:RotorSLES-v0", episode_revs=21) used to truncate at the registered 720 steps while the
    time-left entry still read 0.05, and make_vec and the SB3 adapter capped it too (reliability issue, item 10).
    Now every path ends the episode at the env's own horizon, 21 revolutions x 36 steps = 756."""
    from rotor_env.envs.vector_env import RotorSLESSB3VecEnv

    kw = {"speed_range_kmh": (320.0, 330.0), "episode_revs": 21}
    e = gym.make("rotor_env:RotorSLES-v0", **kw)
    e.reset(seed=0)
    a = np.zeros(5, np.float32)
    n = 0
    while True:
        obs, _, term, trunc, _ = e.step(a)
        n += 1
        if term or trunc:
            break
    assert n == 756 and trunc and obs[-1] == pytest.approx(0.0)
    v = gym.make_vec("rotor_env:RotorSLES-v0", num_envs=2, vectorization_mode="vector_entry_point", **kw)
    v.reset(seed=0)
    for k in range(756):
        _, _, term, trunc, _ = v.step(np.zeros((2, 5), np.float32))
        assert trunc.all() == (k == 755)
    sb3 = RotorSLESSB3VecEnv(2, **kw)
    sb3.reset()
    for k in range(756):
        _, _, dones, _ = sb3.step(np.zeros((2, 5), np.float32))
        assert dones.all() == (k == 755)
