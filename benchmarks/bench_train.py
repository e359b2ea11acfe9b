"""Training speed: stable-baselines3 PPO on RotorSLES-v1, end to end (rollouts through the natively batched SB3
adapter, rotor_env.envs.vector_env.RotorSLESV1SB3VecEnv, with VecNormalize, and the policy updates).

    python benchmarks/bench_train.py [--json] [--n-envs N] [--timesteps N] [--n-steps N] [--batch-size N]
                                     [--epochs N] [--torch-threads N]

One warm-up ``learn`` (numba's kernels load, torch initialises), then ``--timesteps`` env-steps timed (65,536: two
autoresets of every one of 32 rotors inside the timing). Prints one JSON line with --json: {"train_steps_per_s",
"n_envs", "env_id", "config"}.

The default training configuration (issue 16, item 4): 32 rotors, n_steps 256 (8,192 samples an update), batch 2,048,
2 epochs, VecNormalize, one torch thread, the SB3 adapter's ``info_keys=()`` (PPO reads only terminal_observation and
TimeLimit.truncated). Measured on the 2-core host while other jobs shared it (load average about 4.3), five runs:
11,800 / 14,700 / 14,800 env-steps/s (min / median / max); main before issue 16's changes 3,870 / 3,960 / 4,010 in
the same runs. The other configurations tried (docs/environment_v1.md, "Training on v1") were no faster: more
epochs cost the update time, and 64 or 128 rotors gained nothing on a loaded machine. Keep ``--torch-threads 1``:
two torch threads fell to 850 env-steps/s (torch's OpenMP pool waits on the core numba and the others hold).
train.py still trains on v0, so this configuration is the benchmark's own until the fast-training issue makes it
the default.
"""

from __future__ import annotations

import argparse
import json
import time

import numba
import torch


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON line")
    ap.add_argument("--n-envs", type=int, default=32, help="batched rotors (default 32)")
    ap.add_argument("--timesteps", type=int, default=65536, help="env-steps timed (default 65536)")
    ap.add_argument("--n-steps", type=int, default=256, help="PPO rollout length per rotor (default 256)")
    ap.add_argument("--batch-size", type=int, default=2048, help="PPO minibatch (default 2048)")
    ap.add_argument("--epochs", type=int, default=2, help="PPO epochs per update (default 2)")
    ap.add_argument("--torch-threads", type=int, default=1, help="torch threads (default 1: numba has the cores)")
    ap.add_argument("--decision", choices=("step", "revolution"), default="step",
                    help="step: per-step PPO with the options above; revolution: train.py's v1 configuration "
                         "(agents/configs/ppo_v1.toml: one decision a revolution on the level reference law), its "
                         "n_envs and PPO numbers, timing as many env steps")
    a = ap.parse_args()
    if a.decision == "revolution":
        return _revolution(a)
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from rotor_env.envs.vector_env import RotorSLESV1SB3VecEnv

    torch.set_num_threads(a.torch_threads)
    # info_keys=(): PPO reads only SB3's terminal_observation / TimeLimit.truncated (rotor_env.envs.sb3_info)
    venv = VecNormalize(RotorSLESV1SB3VecEnv(a.n_envs, info_keys=()))
    venv.seed(0)
    model = PPO("MlpPolicy", venv, n_steps=a.n_steps, batch_size=a.batch_size, n_epochs=a.epochs, seed=0,
                device="cpu", verbose=0)
    model.learn(a.n_envs * a.n_steps)                      # warm-up: one rollout and one update
    t0 = time.perf_counter()
    model.learn(a.timesteps, reset_num_timesteps=False)
    sps = a.timesteps / (time.perf_counter() - t0)
    out = {"train_steps_per_s": round(sps, 1), "n_envs": a.n_envs, "env_id": "RotorSLES-v1",
           "config": {"algo": "PPO", "policy": "MlpPolicy", "n_steps": a.n_steps, "batch_size": a.batch_size,
                      "n_epochs": a.epochs, "vecnormalize": True, "torch_threads": a.torch_threads,
                      "numba_threads": numba.get_num_threads(), "timesteps": a.timesteps}}
    if a.json:
        print(json.dumps(out))
    else:
        print(f"PPO on RotorSLES-v1: {sps:.0f} env-steps/s end to end ({a.n_envs} rotors, n_steps {a.n_steps}, "
              f"batch {a.batch_size}, {a.epochs} epochs)")
    return 0


def _revolution(a: argparse.Namespace) -> int:
    """train.py's RotorSLES-v1 default (agents.training_v1): RevolutionVecEnv + VecNormalize + PPO, as configured."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from agents.revolution import steps_per_revolution
    from agents.training import read_config
    from agents.training_v1 import DEFAULT_CONFIG_V1, base_law_of, check_config_v1, training_env
    from agents.tune_v1 import BatchScorer
    from rotor_env.envs.v1.conditions import load_split

    torch.set_num_threads(a.torch_threads)
    cfg = check_config_v1(read_config(DEFAULT_CONFIG_V1))
    n = int(cfg["train"]["n_envs"])
    name, base = base_law_of(cfg)
    ctx = BatchScorer("RotorSLES-v1", load_split("mi8_v1", "level", "medium", "train")[:1]).ctx
    # train.py's env (agents.training_v1.training_env: the paired twins included, so 2n rotors fly) and PPO; the
    # validation passes, a few per cent of a run, are not timed
    venv = VecNormalize(training_env(cfg, base.bind(ctx), ctx, 0)[0], gamma=cfg["ppo"]["gamma"])
    model = PPO("MlpPolicy", venv, seed=0, device="cpu", verbose=0, policy_kwargs=dict(cfg["policy_kwargs"]),
                **cfg["ppo"])
    per_update = n * int(cfg["ppo"]["n_steps"])                    # decisions
    model.learn(per_update)                                       # warm-up
    spr = steps_per_revolution(ctx)                               # env steps per decision
    decisions = max(per_update, -(-a.timesteps // spr // per_update) * per_update)
    t0 = time.perf_counter()
    model.learn(decisions, reset_num_timesteps=False)
    sps = decisions * spr / (time.perf_counter() - t0)        # the agents' env steps (the twins' not counted)
    out = {"train_steps_per_s": round(sps, 1), "n_envs": n, "env_id": "RotorSLES-v1",
           "config": {"algo": "PPO", "policy": "MlpPolicy", "decision": "revolution", "base_law": name,
                      "paired_baseline": bool(cfg["train"]["paired_baseline"]),
                      **{k: cfg["ppo"][k] for k in ("n_steps", "batch_size", "n_epochs", "gamma")},
                      "vecnormalize": True, "torch_threads": a.torch_threads,
                      "numba_threads": numba.get_num_threads(), "timesteps": decisions * spr}}
    print(json.dumps(out) if a.json else f"PPO on RotorSLES-v1, one decision a revolution: {sps:.0f} env-steps/s "
          f"end to end ({n} rotors, {per_update} decisions an update)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
