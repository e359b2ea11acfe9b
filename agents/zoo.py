"""RL Baselines3 Zoo adapter: the revolution-level, paired-baseline set-up of train.py (agents.revolution) for
``python -m rl_zoo3.train`` (issue "learned agents", item 2). The zoo file is agents/configs/zoo_ppo_v1.py:

    pip install rl_zoo3          # not a dependency of this project
    python -m rl_zoo3.train --algo ppo --env RotorSLES-v1 --gym-packages rotor_env \\
        --conf-file agents/configs/zoo_ppo_v1.py

The zoo builds a DummyVecEnv of single RotorSLES-v1 envs (``n_envs`` of them: agents and twins), then applies
``vec_env_wrapper`` (:func:`paired_revolution`: half of them become the twins that fly the base law on their agent's
condition and seed; the agent decides once a revolution) and VecNormalize; ``callback`` (:class:`ZeroActionHead`)
zeroes the action head before the first rollout, so the agent starts at the base law exactly, as train.py's does.
What the zoo does not reproduce is train.py's selection on the validation split (its EvalCallback flies its own
episodes) and the ``rotor_sles_env`` record in the model zip that eval.py reads; train.py remains the project's
way to train an agent it ships.
"""

from __future__ import annotations

from typing import Any

from stable_baselines3.common.callbacks import BaseCallback


def paired_revolution(venv: Any, base_law: str = "reference", action_scale: Any = "auto", seed: int = 0) -> Any:
    """The zoo's ``vec_env_wrapper``: ``venv`` (2n single envs of one v1 task) → n agents that set offsets on
    ``base_law`` once a revolution, rewarded by their improvement over their twin (agents.revolution.
    PairedRevolutionVecEnv), conditions drawn from the task's TRAIN split."""
    import gymnasium as gym

    from rotor_env.envs.v1.conditions import SPLITS, load_split

    from .base import PolicyContext
    from .revolution import PairedRevolutionVecEnv
    from .training_v1 import base_law_of, run_scale
    from .tune_v1 import task_of

    spec = venv.get_attr("spec")[0]
    v1cfg = venv.get_attr("v1cfg")[0]                  # the zoo's env_kwargs (difficulty, preset) as built
    preset, diff = v1cfg.base.preset.name, v1cfg.difficulty
    one = gym.make(spec.id, difficulty=diff, preset=preset)
    ctx = PolicyContext.from_env(one)
    one.close()
    cfg = {"env": {"env_id": spec.id, "preset": preset, "difficulty": diff},
           "train": {"base_law": base_law, "action_scale": action_scale}}
    _, base = base_law_of(cfg)
    base.bind(ctx)
    return PairedRevolutionVecEnv(venv, base, ctx, run_scale(cfg, base),
                                  load_split(preset, task_of(spec.id), diff, SPLITS[0]), seed=seed)


class ZeroActionHead(BaseCallback):
    """Zeroes the policy's action head before the first rollout: the deterministic agent is the base law."""

    def _on_training_start(self) -> None:
        import torch

        if self.num_timesteps:          # a resumed or continued run keeps what it learned
            return
        head = self.model.policy.action_net
        with torch.no_grad():
            head.weight.zero_()
            head.bias.zero_()

    def _on_step(self) -> bool:
        return True
