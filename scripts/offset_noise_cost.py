"""What offsets on the level reference law cost in the window (docs/agents_v1.md, "Exploration"): constant offsets
of ±0.3 action units on each number, against per-revolution Gaussian noise of σ 0.22 units (and the same noise on
all four numbers with one logit scale for all, the first set-up's), on 16
train conditions drawn by the adaptor's seed 0 (medium difficulty), through agents.revolution.RevolutionVecEnv
with the default offset scale.

    python scripts/offset_noise_cost.py            # about 1 minute on 2 cores
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from agents.base import PolicyContext
from agents.revolution import RevolutionVecEnv, default_scale
from agents.tune_v1 import load_law
from rotor_env.envs.vector_env import RotorSLESV1SB3VecEnv

NAMES = ("start edge", "width", "ramp width", "level")


def main() -> int:
    env = gym.make("rotor_env:RotorSLES-v1")
    ctx = PolicyContext.from_env(env)
    law = load_law("mi8_v1", "level", "medium", "sector").bind(ctx)
    inner = RotorSLESV1SB3VecEnv(16, info_keys=())
    w = RevolutionVecEnv(inner, law, ctx, default_scale(law))

    def window(action, w=w, rng_seed=1) -> float:
        inner.seed(0)
        w.reset()
        rng = np.random.default_rng(rng_seed)
        r = []
        for _ in range(24):
            w.step_async(action(rng))
            r.append(w.step_wait()[1])
        return float(np.mean(r[12:]))                 # revolutions 12-24: weight 1, the score's window

    print(f"zero offsets: {window(lambda g: np.zeros((16, 4))):.4f} per step")
    for j, name in enumerate(NAMES):
        row = []
        for a in (-0.3, 0.3):
            x = np.zeros(4)
            x[j] = a
            row.append(window(lambda g, x=x: np.tile(x, (16, 1))))

        def noise(g, j=j):
            a = np.zeros((16, 4))
            a[:, j] = g.normal(0.0, 0.22, 16)
            return a
        print(f"{name:10s}: constant -0.3 {row[0]:.4f}, +0.3 {row[1]:.4f}; noise σ 0.22 a revolution "
              f"{window(noise):.4f}")
    one = RevolutionVecEnv(inner, law, ctx, 1.0)           # one logit scale for every number (the first set-up)
    print(f"one logit scale, noise σ 0.22 on all four numbers each revolution: "
          f"{window(lambda g: g.normal(0.0, 0.22, (16, 4)), w=one, rng_seed=0):.4f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
