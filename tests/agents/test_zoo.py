"""The RL Baselines3 Zoo adapter (agents.zoo, agents/configs/zoo_ppo_v1.py): on the zoo's DummyVecEnv of single
RotorSLES-v1 envs, the paired revolution wrapper exposes half of them as agents, a zero action earns exactly 0 (the
agent flies its twin's base law on the same condition and seed), and the zoo callback zeroes the action head so a
fresh PPO starts at the base law. rl_zoo3 itself is not needed here (nor a dependency)."""

from __future__ import annotations

import importlib.util
import json
import tomllib
from pathlib import Path

import gymnasium as gym
import numpy as np
from stable_baselines3 import PPO
from stable_baselines3.common.env_util import make_vec_env

from agents.zoo import ZeroActionHead, paired_revolution

ROOT = Path(__file__).resolve().parents[2]


def _venv(n):
    return make_vec_env(lambda: gym.make("rotor_env:RotorSLES-v1"), n_envs=n, seed=0)


def test_zero_offsets_earn_exactly_zero_on_the_zoo_vec_env():
    env = paired_revolution(_venv(4), base_law="reference")
    assert env.num_envs == 2 and env.action_space.shape == (4,)          # best_sector: four offsets
    obs = env.reset()
    assert obs.shape == (2, 126)                                         # level flight: no task extras
    obs, r, done, _ = env.step(np.zeros((2, 4), dtype=np.float32))
    assert np.array_equal(r, np.zeros(2, dtype=np.float32)) and not done.any()
    _, r, _, _ = env.step(np.full((2, 4), 0.5, dtype=np.float32))       # an offset changes the agent only
    assert np.all(np.isfinite(r)) and np.any(r != 0.0)


def test_zoo_callback_zeroes_the_action_head_and_the_file_names_every_task():
    env = paired_revolution(_venv(2), base_law="reference")
    model = PPO("MlpPolicy", env, n_steps=2, batch_size=2, n_epochs=1, seed=0, device="cpu")
    cb = ZeroActionHead()
    cb.init_callback(model)
    cb.on_training_start(locals(), globals())
    assert float(model.policy.action_net.weight.detach().abs().sum()) == 0.0
    act, _ = model.predict(env.reset(), deterministic=True)
    assert np.array_equal(act, np.zeros_like(act))
    spec = importlib.util.spec_from_file_location("zoo_ppo_v1", ROOT / "agents" / "configs" / "zoo_ppo_v1.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert set(mod.hyperparams) == {"RotorSLES-v1", "RotorSLESTurbulence-v1", "RotorSLESManoeuvre-v1"}
    # level flight's values are train.py's default configuration's (agents/configs/ppo_v1.toml) ...
    cfg = tomllib.loads((ROOT / "agents" / "configs" / "ppo_v1.toml").read_text())
    level = mod.hyperparams["RotorSLES-v1"]
    assert {k: level[k] for k in cfg["ppo"]} == cfg["ppo"]
    assert eval(level["policy_kwargs"], {}) == cfg["policy_kwargs"]          # noqa: S307 (the file's literal)
    # ... and every task's values and budget are those its committed PPO runs were trained with (learned_medium.json)
    learned = json.loads((ROOT / "agents" / "policies" / "mi8_v1" / "v1" / "learned_medium.json").read_text())
    for task, t in learned["tasks"].items():
        hp = mod.hyperparams[t["env_id"]]
        for run in t["learned"]["ppo"]["runs"]:
            rc = run["config"]
            assert {k: hp[k] for k in rc["ppo"]} == rc["ppo"], (task, run["seed"])
            assert eval(hp["policy_kwargs"], {}) == rc["policy_kwargs"], task   # noqa: S307
            assert hp["n_envs"] == 2 * rc["train"]["n_envs"]                  # agents and their twins
            assert hp["n_timesteps"] * 36 == run["env_steps"], task
