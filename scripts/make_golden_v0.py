"""Record the RotorSLES-v0 golden rollout (tests/envs/data/golden_v0_rollout.npz).

Three 100-step rollouts of ``gymnasium.make("rotor_env:RotorSLES-v0")``, each from ``reset(seed=3)``:

* ``linear``: the default env, actions ``np.random.default_rng(0).uniform(-1.2, 1.2, (100, N_b))`` as float32
  (outside the box on purpose: the env clips);
* ``log``: the same actions with ``action_mapping="log"``;
* ``binary``: ``action_mode="binary"`` with ``np.random.default_rng(0).integers(0, 2, (100, N_b))``.

For each the file holds ``<name>_actions``, ``<name>_obs`` (101 rows: the reset observation, then one per
step), ``<name>_rewards``, ``<name>_terminated``, ``<name>_truncated``; an episode that ends early is reset
(no seed) and the rollout goes on. ``host_cpu`` is llvmlite's host CPU name at recording time: the test
asserts bit-identity on that CPU type and a tight tolerance elsewhere (tests/envs/test_golden_v0.py).

v0 is pinned (docs/environment.md, "RotorSLES-v0 is pinned"): re-record only for a deliberate, documented
change of v0, never to make the golden test pass. Usage::

    python scripts/make_golden_v0.py [--out tests/envs/data/golden_v0_rollout.npz]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

N_STEPS = 100
SEED = 3
#: rollout name -> env keyword arguments
ROLLOUTS: dict[str, dict] = {
    "linear": {},
    "log": {"action_mapping": "log"},
    "binary": {"action_mode": "binary"},
}


def actions_for(name: str, n_blades: int) -> np.ndarray:
    rng = np.random.default_rng(0)
    if name == "binary":
        return rng.integers(0, 2, (N_STEPS, n_blades))
    return rng.uniform(-1.2, 1.2, (N_STEPS, n_blades)).astype(np.float32)


def rollout(name: str) -> dict[str, np.ndarray]:
    import gymnasium as gym

    env = gym.make("rotor_env:RotorSLES-v0", **ROLLOUTS[name])
    try:
        obs, _ = env.reset(seed=SEED)
        acts = actions_for(name, env.action_space.shape[0])
        o, r, te, tr = [obs], [], [], []
        for a in acts:
            obs, rew, term, trunc, _ = env.step(a)
            o.append(obs)
            r.append(rew)
            te.append(term)
            tr.append(trunc)
            if term or trunc:
                obs, _ = env.reset()
        return {f"{name}_actions": acts, f"{name}_obs": np.asarray(o), f"{name}_rewards": np.asarray(r, np.float64),
                f"{name}_terminated": np.asarray(te, bool), f"{name}_truncated": np.asarray(tr, bool)}
    finally:
        env.close()


def host_cpu() -> str:
    """The CPU numba compiles for: ``NUMBA_CPU_NAME`` if set, else llvmlite's host CPU name."""
    import llvmlite.binding as llvm
    from numba.core import config

    return str(config.CPU_NAME or llvm.get_host_cpu_name())


def record() -> dict[str, np.ndarray]:
    data: dict[str, np.ndarray] = {}
    for name in ROLLOUTS:
        data.update(rollout(name))
    data["host_cpu"] = np.array(host_cpu())
    return data


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "tests" / "envs" / "data"
                    / "golden_v0_rollout.npz")
    args = ap.parse_args(argv)
    import rotor_env

    print(f"rotor_env from {Path(rotor_env.__file__).parent}")
    data = record()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(args.out, **data)
    print(f"wrote {args.out} (host CPU {data['host_cpu']})")


if __name__ == "__main__":
    main()
