"""The batched env (Gymnasium VectorEnv and the SB3 VecEnv adapter) against N single envs (issue 6)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

from rotor_env.envs.rotor_sles import RotorSLESEnv
from rotor_env.envs.vector_env import RotorSLESSB3VecEnv, RotorSLESVectorEnv

FAST = {"speed_range_kmh": (300.0, 330.0), "episode_revs": 1}   # 36 steps: episodes end inside the tests
N = 3


def _actions(n_steps: int) -> np.ndarray:
    return np.random.default_rng(0).uniform(-1.2, 1.2, (n_steps, N, 5)).astype(np.float32)


@pytest.mark.parametrize("parallel", [False, True, None])
def test_vector_env_next_step_equals_single_envs(parallel):
    venv = RotorSLESVectorEnv(N, parallel=parallel, **FAST)
    sync = gym.vector.SyncVectorEnv([lambda: RotorSLESEnv(**FAST) for _ in range(N)],
                                    autoreset_mode=AutoresetMode.NEXT_STEP)
    o1, _ = venv.reset(seed=4)
    o2, _ = sync.reset(seed=4)
    assert np.array_equal(o1, o2)
    for a in _actions(80):
        r1 = venv.step(a)
        r2 = sync.step(a)
        for x, y in zip(r1[:4], r2[:4], strict=True):
            assert np.array_equal(x, y)
    assert venv.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP


def test_vector_env_same_step_final_obs():
    venv = RotorSLESVectorEnv(N, autoreset_mode=AutoresetMode.SAME_STEP, **FAST)
    sync = gym.vector.SyncVectorEnv([lambda: RotorSLESEnv(**FAST) for _ in range(N)],
                                    autoreset_mode=AutoresetMode.SAME_STEP)
    venv.reset(seed=9)
    sync.reset(seed=9)
    for k, a in enumerate(_actions(40)):
        o1, r1, t1, u1, i1 = venv.step(a)
        o2, r2, t2, u2, i2 = sync.step(a)
        assert np.array_equal(o1, o2) and np.array_equal(r1, r2) and np.array_equal(u1, u2)
        if k == 35:
            assert u1.all() and np.array_equal(np.stack(i1["final_obs"]), np.stack(i2["final_obs"]))


def test_make_vec_uses_the_native_vector_env():
    v = gym.make_vec("rotor_env:RotorSLES-v0", num_envs=2, speed_range_kmh=(300.0, 330.0))
    assert isinstance(v.unwrapped, RotorSLESVectorEnv)
    obs, _ = v.reset(seed=0)
    assert v.observation_space.contains(obs)
    v.step(v.action_space.sample())
    v.close()


def test_async_vector_env_two_workers():
    venv = gym.vector.AsyncVectorEnv([lambda: gym.make("rotor_env:RotorSLES-v0", speed_range_kmh=(300.0, 330.0))] * 2)
    obs, _ = venv.reset(seed=1)
    obs, rew, term, trunc, _ = venv.step(venv.action_space.sample())
    assert obs.shape == (2, 55) and np.all(np.isfinite(rew))
    venv.close()


def test_sb3_adapter_equals_single_envs():
    venv = RotorSLESSB3VecEnv(N, **FAST)
    venv.seed(21)
    obs = venv.reset()
    singles = [RotorSLESEnv(**FAST) for _ in range(N)]
    so = np.stack([e.reset(seed=21 + i)[0] for i, e in enumerate(singles)])
    assert np.array_equal(obs, so)
    for k, a in enumerate(_actions(40)):
        obs, rew, dones, infos = venv.step(a)
        assert rew.dtype == np.float32 and dones.dtype == np.bool_
        for i, e in enumerate(singles):
            o, r, te, tr, _ = e.step(a[i])
            assert np.float32(r) == rew[i] and (te or tr) == dones[i]
            if te or tr:
                assert np.array_equal(infos[i]["terminal_observation"], o)
                assert infos[i]["TimeLimit.truncated"] == (tr and not te)
                o, _ = e.reset()
            assert np.array_equal(o, obs[i])
        if k == 35:
            assert dones.all()


def test_ppo_smoke_on_the_batched_env():
    from stable_baselines3 import PPO
    venv = RotorSLESSB3VecEnv(4, **FAST)
    venv.seed(0)
    model = PPO("MlpPolicy", venv, n_steps=128, batch_size=128, n_epochs=2, seed=0, device="cpu", verbose=0)
    model.learn(total_timesteps=2048)
    obs = venv.reset()
    act, _ = model.predict(obs, deterministic=True)
    assert act.shape == (4, 5)


def test_adaptive_batch_step_runs_the_faster_kernel_and_bounds_its_probes(monkeypatch):
    """The default batch (parallel=None) picks the serial or the threaded kernel by their measured step times
    (the threaded one collapses when another process holds a core: docs/environment.md): with a kernel 20 times
    slower than the other it settles on the fast one, spends at most 1/PROBE_BUDGET (+ one probe) of the time
    probing the slow one, and follows a swap of the two. The kernels' times are scripted on a simulated clock (the
    module's ``time.perf_counter``), so the host's load cannot add to them."""
    import types

    from rotor_env.envs import advance
    from rotor_env.envs.batch import AdaptiveAdvance

    clock = {"t": 0.0}
    monkeypatch.setattr(advance, "time", types.SimpleNamespace(perf_counter=lambda: clock["t"]))
    cost = {"a": 0.0002, "b": 0.004}
    spent = {"a": 0.0, "b": 0.0}

    def make(name):
        def f(*args):
            clock["t"] += cost[name]
            spent[name] += cost[name]
        return f

    adv = AdaptiveAdvance()
    adv._fns = (make("a"), make("b"))
    for _ in range(400):
        adv()
    assert adv.mode == 0
    assert spent["b"] <= spent["a"] / adv.PROBE_BUDGET + 3 * cost["b"]
    cost["a"], cost["b"] = cost["b"], cost["a"]                 # the load changes: "b" is now the fast one
    for _ in range(400):
        adv()
    assert adv.mode == 1


def test_adaptive_batch_step_is_not_moved_by_single_slow_steps(monkeypatch):
    """A step of the fast kernel that is descheduled once in a while (here every 10th takes 30 times its usual
    time, as a serial step under contention does: 0.3 ms usual, up to 25 ms measured) must not send the batch to
    the slower kernel. A running mean (weight 0.3 on the newest step, the rule before) crossed the slow kernel's
    time at every such step and then ran the slow kernel until re-probing the fast one; the median of the last
    WINDOW steps ignores isolated outliers, so the slow kernel only gets its probes: at most 1/PROBE_BUDGET of
    the time, plus the initial timing and one probe. The kernels' times are scripted on a simulated clock (the
    module's ``time.perf_counter``): busy-waiting on the real one failed whenever other jobs loaded the host, which
    adds deschedules the script did not ask for."""
    import types

    from rotor_env.envs import advance
    from rotor_env.envs.batch import AdaptiveAdvance

    clock = {"t": 0.0}
    monkeypatch.setattr(advance, "time", types.SimpleNamespace(perf_counter=lambda: clock["t"]))
    cost = {"a": 0.0002, "b": 0.001}
    spent = {"a": 0.0, "b": 0.0}
    calls = {"a": 0}

    def fast(*args):
        calls["a"] += 1
        c = cost["a"] * (30.0 if calls["a"] % 10 == 0 else 1.0)
        clock["t"] += c
        spent["a"] += c

    def slow(*args):
        clock["t"] += cost["b"]
        spent["b"] += cost["b"]

    adv = AdaptiveAdvance()
    adv._fns = (fast, slow)
    for _ in range(600):
        adv()
    assert adv.mode == 0
    assert spent["b"] <= spent["a"] / adv.PROBE_BUDGET + 3 * cost["b"]
    assert spent["b"] > 0.0                                  # the slow kernel was timed and probed at all
