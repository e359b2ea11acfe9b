"""The revolution-level residual agent on RotorSLES-v1 (agents.revolution, agents.training_v1, train.py --config
agents/configs/ppo_v1.toml): at zero offsets the wrapper flies the base law exactly; an offset is the base law with
shifted logits; the eval-time policy equals the training wrapper; a tiny training run starts at the base law's
validation score, writes its artefacts, resumes, and its saved agent reproduces its validation score."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from agents.base import PolicyContext
from agents.revolution import RevolutionPolicy, RevolutionVecEnv, policy_from_run
from agents.schedules import Features, FourierLaw, ScheduledSectorLaw
from rotor_env.envs.v1.conditions import load_split
from rotor_env.envs.vector_env import RotorSLESV1SB3VecEnv

ROOT = Path(__file__).resolve().parents[2]
FEATS = Features((0.31, 0.085, 0.85), (0.03, 0.01, 0.1))
FOURIER = FourierLaw(np.r_[[-1.0, 0, 0, 0], [0.0] * 4, [-3.0, 0, 0, 0], [0.0] * 8], FEATS)


@pytest.fixture(scope="module")
def ctx():
    e = gym.make("rotor_env:RotorSLES-v1")
    c = PolicyContext.from_env(e)
    e.close()
    return c


def _inner(conds):
    v = RotorSLESV1SB3VecEnv(len(conds), info_keys=())
    v.seed(0)
    v.set_options([{"condition": c} for c in conds])
    return v


def test_zero_offsets_fly_the_base_law_and_rewards_are_revolution_means(ctx):
    conds = load_split("mi8_v1", "level", "medium", "train")[:2]
    law = FOURIER.bind(ctx)
    ref = _inner(conds)
    obs = ref.reset()
    per_step = []
    for _ in range(2 * 36):
        obs, r, _, _ = ref.step(law.act(obs).astype(np.float32))
        per_step.append(r)
    want = np.array(per_step).reshape(2, 36, 2).mean(axis=1)          # (revolution, env)
    w = RevolutionVecEnv(_inner(conds), law, ctx, scale=1.0)
    w.reset()
    got = []
    for _ in range(2):
        w.step_async(np.zeros((2, w.k)))
        o, r, d, _ = w.step_wait()
        got.append(r)
        assert not d.any()
    np.testing.assert_allclose(np.array(got), want, rtol=1e-6, atol=1e-7)   # float32 rewards
    np.testing.assert_array_equal(o, obs)                                    # the same state after 72 steps
    assert w.action_space.shape == (5,) and w.steps == 36


def test_an_offset_is_the_base_law_with_shifted_logits_and_the_policy_equals_the_wrapper(ctx):
    from agents.tune_v1 import BatchScorer

    conds = load_split("mi8_v1", "level", "medium", "train")[:2]
    sc = BatchScorer("RotorSLES-v1", conds, batch=2)
    a = np.array([0.4, -0.3, 0.2, -0.5])
    base = ScheduledSectorLaw.from_sector(348.0, 517.0, 30.0, 0.9, FEATS, "best_sector")
    shifted = ScheduledSectorLaw(base.coef + np.c_[0.5 * a, np.zeros((4, 3))], FEATS)
    pol = RevolutionPolicy(lambda o: np.broadcast_to(a, o.shape[:-1] + (4,)), lambda o: o, base, scale=0.5)
    got = sc.scores(pol.bind(sc.ctx))
    np.testing.assert_array_equal(got, sc.scores(shifted.bind(sc.ctx)))
    assert not np.allclose(got, sc.scores(base.bind(sc.ctx)))       # the offset did change the law
    # the wrapper with the same constant action: the same episode, so the same window (revolutions 12-24)
    w = RevolutionVecEnv(_inner(conds), base.bind(ctx), ctx, scale=0.5)
    w.reset()
    r = []
    for _ in range(24):
        w.step_async(np.tile(a, (2, 1)))
        _, rew, done, _ = w.step_wait()
        r.append(rew)
    assert done.all()
    np.testing.assert_allclose(np.array(r)[12:].mean(axis=0), got, rtol=1e-5, atol=1e-6)   # window weight 1


def test_config_errors_name_the_field():
    from agents.training import read_config
    from agents.training_v1 import DEFAULT_CONFIG_V1, check_config_v1

    for item, msg in (("env.env_id='RotorSLES-v9'", r"env\.env_id = 'RotorSLES-v9' is not allowed"),
                      ("train.base_law='hinged'", r"train\.base_law = 'hinged' is not allowed"),
                      ("train.action_scale=0", r"train\.action_scale = 0 must be 'auto', a number in \(0, 10\]"),
                      ("env.pre_window_weight=2", r"env\.pre_window_weight = 2 must be a number in \[0, 1\]"),
                      ("train.eval_conditions=0", r"train\.eval_conditions = 0 must be an integer >= 1"),
                      ("env.difficulty='extreme'", r"env\.difficulty = 'extreme' is not allowed")):
        with pytest.raises(ValueError, match=msg):
            check_config_v1(read_config(DEFAULT_CONFIG_V1, [item]))


TINY = ["--config", str(ROOT / "agents" / "configs" / "ppo_v1.toml"), "--set", "train.n_envs=2",
        "--set", "ppo.batch_size=48", "--set", "ppo.n_epochs=2", "--set", "train.eval_conditions=2",
        "--set", "train.eval_freq=1728", "--set", "train.checkpoint_freq=1728", "--no-progress"]


def test_tiny_run_starts_at_the_base_law_resumes_and_reproduces(tmp_path):
    out = tmp_path / "run"
    run = [sys.executable, str(ROOT / "train.py"), "--out", str(out), *TINY]
    res = subprocess.run([*run, "--total-timesteps", "3456"], capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    d = out / "seed_0"
    s = json.loads((d / "summary.json").read_text())
    assert s["env_steps"] == 3456 and s["total_timesteps"] == 96 and s["steps_per_decision"] == 36
    assert s["env"]["base_law_name"] == "best_sector" and s["env"]["decision"] == "revolution"
    with np.load(d / "eval" / "evaluations.npz") as h:
        t, r = h["timesteps"], h["results"]
    # step 0: the residual is zero, so the agent is the base law (the same validation conditions and seed)
    assert t[0] == 0 and r[0].mean() == pytest.approx(s["base_law_validation_score"], abs=1e-12)
    np.testing.assert_array_equal(t, [0, 48, 96])
    # the saved best agent reproduces its validation entry (the eval-time policy is the trained controller)
    from agents.tune_v1 import BatchScorer
    best = json.loads((d / "best" / "best.json").read_text())
    pol = policy_from_run(str(d / "best" / "best_model.zip"), str(d / "best" / "vecnormalize.pkl"))
    sc = BatchScorer("RotorSLES-v1", load_split("mi8_v1", "level", "medium", "validation")[:2], seed=10_000)
    assert sc.scores(pol.bind(sc.ctx)).mean() == pytest.approx(best["mean_reward"], abs=1e-9)
    # eval.py's name for it: ppo:RUN_FOLDER (its best model); an agent of another task is refused
    from agents.tune_v1 import v1_policy_factory
    by_name = v1_policy_factory(f"ppo:{d}", "mi8_v1", "level", "medium")(sc.ctx)
    assert sc.scores(by_name).mean() == pytest.approx(best["mean_reward"], abs=1e-9)
    # shipped: the manifest's hashes are the files', and the shipped agent flies as ppo:DEST with the same score
    from agents.ship_v1 import sha256, ship
    m = ship([d], dest=tmp_path / "shipped")
    assert m["files"]["model.zip"] == sha256(tmp_path / "shipped" / "model.zip")
    assert m["selected"]["validation_score"] == best["mean_reward"] and "train.py" in m["training"]["command"]
    shipped = v1_policy_factory(f"ppo:{tmp_path / 'shipped'}", "mi8_v1", "level", "medium")(sc.ctx)
    assert sc.scores(shipped).mean() == pytest.approx(best["mean_reward"], abs=1e-9)
    turb = BatchScorer("RotorSLESTurbulence-v1", load_split("mi8_v1", "turbulence", "medium", "train")[:1])
    with pytest.raises(ValueError, match="was trained on RotorSLES-v1, not on the .turbulence. task"):
        v1_policy_factory(f"ppo:{d}", "mi8_v1", "turbulence", "medium")(turb.ctx)
    # more steps: the run resumes from its newest checkpoint and extends the history
    res = subprocess.run([*run, "--total-timesteps", "5184", "--resume"], capture_output=True, text=True, cwd=ROOT,
                         timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    s2 = json.loads((d / "summary.json").read_text())
    assert s2["env_steps"] == 5184 and s2["resumed_from"] == 48          # the last checkpoint (none after the final update)
    # the wall time is what the seed cost: the first call's plus the extension's
    assert s2["wall_time_runs_s"][0] == s["wall_time_s"] and len(s2["wall_time_runs_s"]) == 2
    assert s2["wall_time_s"] == pytest.approx(sum(s2["wall_time_runs_s"]), rel=1e-12)
    assert s2["wall_time_s"] > s["wall_time_s"]
    with np.load(d / "eval" / "evaluations.npz") as h:
        np.testing.assert_array_equal(h["timesteps"], [0, 48, 96, 144])


@pytest.mark.parametrize("algo", ["sac", "recurrent_ppo"])
def test_sac_and_recurrent_agents_start_at_the_base_law_and_reproduce(tmp_path, algo):
    # SAC's actor mean and RecurrentPPO's action head start at zero as PPO's does; the saved agent (a recurrent one
    # with its LSTM state carried from revolution to revolution) reproduces its validation entry
    from agents.tune_v1 import BatchScorer, v1_policy_factory

    out = tmp_path / algo
    res = subprocess.run([sys.executable, str(ROOT / "train.py"), "--out", str(out), *TINY, "--set",
                          f'train.algo="{algo}"', "--set", "sac.learning_starts=16", "--set",
                          "recurrent_ppo.batch_size=48", "--total-timesteps", "3456"],
                         capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    d = out / "seed_0"
    s = json.loads((d / "summary.json").read_text())
    assert s["env"]["algo"] == algo
    with np.load(d / "eval" / "evaluations.npz") as h:
        assert h["timesteps"][0] == 0
        assert h["results"][0].mean() == pytest.approx(s["base_law_validation_score"], abs=1e-12)
        last = h["results"][-1].mean()
    sc = BatchScorer("RotorSLES-v1", load_split("mi8_v1", "level", "medium", "validation")[:2], seed=10_000)
    final = v1_policy_factory(f"ppo:{d / 'final' / 'model.zip'}", "mi8_v1", "level", "medium")(sc.ctx)
    assert sc.scores(final).mean() == pytest.approx(last, abs=1e-9)        # the final model is the last evaluated


def test_paired_env_rewards_the_improvement_over_the_base_law_on_the_same_episode(ctx):
    from agents.revolution import PairedRevolutionVecEnv

    train = load_split("mi8_v1", "level", "medium", "train")
    law = ScheduledSectorLaw.from_sector(348.0, 517.0, 30.0, 0.9, FEATS, "best_sector").bind(ctx)
    inner = RotorSLESV1SB3VecEnv(4, info_keys=())
    w = PairedRevolutionVecEnv(inner, law, ctx, 0.5, train, seed=0)
    assert w.num_envs == 2 and w.reset().shape == (2, inner.observation_space.shape[0])
    c = inner.get_attr("flight_condition")
    assert c[0] == c[2] and c[1] == c[3] and c[0] != c[1]          # each agent and its twin share a condition
    a = np.array([[0.0, 0.0, 0.0, 0.0], [0.4, -0.3, 0.2, -0.5]])
    r = []
    for _ in range(24):
        w.step_async(a)
        _, rew, done, info = w.step_wait()
        r.append(rew)
    r = np.array(r)
    assert np.all(r[:, 0] == 0.0)                                     # zero offsets: exactly the twin's rewards
    assert np.abs(r[:, 1]).max() > 1e-4 and done.all() and "terminal_observation" in info[1]
    assert inner.get_attr("flight_condition")[0] == inner.get_attr("flight_condition")[2]   # re-paired after the end
    with pytest.raises(ValueError, match="even number"):
        PairedRevolutionVecEnv(RotorSLESV1SB3VecEnv(3, info_keys=()), law, ctx, 0.5, train)


def test_v1_sweep_file_reads_and_every_point_is_a_valid_config():
    from agents.sweep import _toml_value, load_any_config, read_sweep
    from agents.training_v1 import DEFAULT_CONFIG_V1, train_one_v1

    for name, n in (("sweep_v1.toml", 12), ("sweep_v1_short.toml", 9)):
        points, fixed = read_sweep(ROOT / "agents" / "configs" / name)
        assert len(points) == n, name
        for p in points:
            cfg, fn = load_any_config(DEFAULT_CONFIG_V1, fixed + [f"{k}={_toml_value(v)}" for k, v in p.items()])
            assert fn is train_one_v1 and cfg["train"]["paired_baseline"] is True


class _Scripted:
    """A stand-in for the batched env: rotor j's reward is rewards[j] each step, done where ``ends`` says
    (step -> {rotor: truncated?}); observations are zeros (the base law below ignores them)."""

    def __init__(self, rewards, ends, obs_dim):
        from gymnasium import spaces
        self.num_envs = len(rewards)
        self.rewards, self.ends, self.t = np.asarray(rewards, float), ends, 0
        self.observation_space = spaces.Box(-np.inf, np.inf, (obs_dim,), np.float32)
        self.action_space = spaces.Box(-1, 1, (5,), np.float32)
        self.resets = []
        self.render_mode = None

    def reset(self):
        return np.zeros((self.num_envs, self.observation_space.shape[0]), np.float32)

    def step(self, actions):
        self.t += 1
        done = np.zeros(self.num_envs, bool)
        infos = [{} for _ in range(self.num_envs)]
        r = self.rewards.copy()
        for j, trunc in self.ends.get(self.t, {}).items():
            done[j] = True
            infos[j] = {"terminal_observation": np.zeros(self.observation_space.shape[0]), "TimeLimit.truncated": trunc}
            if not trunc:
                r[j] = -20.0 * 100                          # the env's penalty for the unflown steps
        return self.reset(), r, done, infos

    def env_method(self, name, *args, indices=None, **kw):
        self.resets.append((indices[0], kw.get("seed"), kw["options"]["condition"]["speed_kmh"]))
        return [(np.zeros(self.observation_space.shape[0]), {})]

    def get_attr(self, name, indices=None):
        return [getattr(self, name)] * self.num_envs

    def close(self):
        pass


class _Zero:
    name, n_offsets = "zero", 4

    def act(self, obs, dz=None):
        return np.zeros((len(obs), 5), np.float32)


def test_paired_accounting_when_a_rotor_diverges(ctx):
    from agents.revolution import PairedRevolutionVecEnv

    # rotors 0, 1 agents (rewards -1, -2), 2, 3 their twins (-1.5, -1.0). At step 10 agent 0 diverges; at step 20
    # twin 3 (agent 1's) diverges. Over the 36-step decision: pair 0 keeps 10 steps with the agent's penalty, pair 1
    # keeps 19 steps and neither rotor's step 20
    env = _Scripted([-1.0, -2.0, -1.5, -1.0], {10: {0: False}, 20: {3: False}}, 126)
    w = PairedRevolutionVecEnv(env, _Zero(), ctx, 0.1, [{"speed_kmh": 300.0}, {"speed_kmh": 310.0}], seed=0)
    w.reset()
    w.step_async(np.zeros((2, 4)))
    _, rew, done, info = w.step_wait()
    want0 = (9 * (-1.0 - -1.5) + (-2000.0 - -1.5)) / 36
    want1 = 19 * (-2.0 - -1.0) / 36
    np.testing.assert_allclose(rew, [want0, want1], rtol=1e-6)
    assert done.all() and not info[0].get("TimeLimit.truncated") and info[1]["TimeLimit.truncated"]
    assert info[1]["twin_diverged"] and "terminal_observation" in info[1]
    # both pairs re-reset on one shared condition and seed each (2 pairs x 2 rotors, after the 4 at reset)
    later = env.resets[4:]
    assert sorted(j for j, _, _ in later) == [0, 1, 2, 3]
    by = {j: (s, v) for j, s, v in later}
    assert by[0] == by[2] and by[1] == by[3]


def test_resume_with_another_algorithm_is_refused_and_leaves_the_run(tmp_path):
    out = tmp_path / "run"
    run = [sys.executable, str(ROOT / "train.py"), "--out", str(out), *TINY]
    res = subprocess.run([*run, "--total-timesteps", "3456"], capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    before = (out / "seed_0" / "eval" / "evaluations.npz").read_bytes()
    res = subprocess.run([*run, "--total-timesteps", "5184", "--resume", "--set", 'train.algo="sac"'],
                         capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert res.returncode == 2 and "another set-up" in res.stderr and "'algo'" in res.stderr, res.stderr[-800:]
    assert (out / "seed_0" / "eval" / "evaluations.npz").read_bytes() == before
