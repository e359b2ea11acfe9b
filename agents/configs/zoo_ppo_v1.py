"""RL Baselines3 Zoo hyper-parameters of the project's PPO on the three RotorSLES-v1 tasks (agents/configs/ppo_v1.toml,
the set-up of docs/agents_v1.md), for

    python -m rl_zoo3.train --algo ppo --env RotorSLES-v1 --gym-packages rotor_env \
        --conf-file agents/configs/zoo_ppo_v1.py

(also --env RotorSLESTurbulence-v1 or RotorSLESManoeuvre-v1). Run from the repository root with the project
installed (`pip install -e .`) and rl_zoo3 installed (`pip install rl_zoo3`; not a dependency of the project).

The zoo counts model steps: here one decision a revolution (36 env steps) of each of the 32 agents; n_envs = 64
single envs are the 32 agents and their 32 twins (agents.zoo.paired_revolution). The values and budgets are those of
docs/results.md's PPO runs (tests/agents/test_zoo.py checks them against the runs' recorded configurations): level
flight's are ppo_v1.toml's, chosen by its Ray Tune sweep (agents/configs/sweep_v1_level.toml), 663,552 env steps
(18,432 decisions); turbulence and manoeuvres take the manoeuvre sweep's learning rate and gSDE scale
(agents/configs/sweep_v1.toml), 995,328 env steps (27,648 decisions). All chosen on the validation split
(docs/agents_v1.md).
"""

_PPO = dict(
    policy="MlpPolicy",
    n_envs=64,
    n_timesteps=18432,
    n_steps=24,
    batch_size=256,
    n_epochs=5,
    learning_rate=1e-4,
    gamma=0.93,
    gae_lambda=0.95,
    clip_range=0.2,
    ent_coef=0.0,
    vf_coef=0.5,
    max_grad_norm=0.5,
    use_sde=True,
    sde_sample_freq=-1,
    policy_kwargs="dict(log_std_init=-3.0, net_arch=[64, 64])",
    normalize="{'norm_obs': True, 'norm_reward': True, 'clip_obs': 10.0}",
    vec_env_wrapper=[{"agents.zoo.paired_revolution": {"base_law": "reference"}}],
    callback="agents.zoo.ZeroActionHead",
)

_DISTURBANCE = dict(_PPO, n_timesteps=27648, learning_rate=1e-3,
                    policy_kwargs="dict(log_std_init=-2.0, net_arch=[64, 64])")

hyperparams = {"RotorSLES-v1": dict(_PPO), "RotorSLESTurbulence-v1": dict(_DISTURBANCE),
               "RotorSLESManoeuvre-v1": dict(_DISTURBANCE)}
