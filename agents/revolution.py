"""Revolution-level residual control on RotorSLES-v1 (issue "learned agents", item 1): the agent sets a fixed law's
parameters once per rotor revolution, as offsets on top of a tuned fixed law.

Why (issue "learned agents"): a lock's benefit arrives only after the pilot has re-trimmed, 12–15 revolutions
(430–540 env steps) later. A per-step agent with γ = 0.99 sees about 3 revolutions ahead, and per-step residuals on
the CMA-ES law ended below that law on v0. Here one decision spans one revolution (36 env steps of 10°), so an
episode is 24 decisions and γ = 0.93 looks 14 revolutions ahead; and the learned part is an offset ``dz`` on the
base law's logit-space numbers (agents.schedules: a sector law's start, width, ramp and level, or a Fourier
schedule's 2K + 1 coefficients), so a zero offset is the base law exactly: the deterministic agent starts at the
fixed law's score and can only move from there by what the offsets win.

* :class:`RevolutionVecEnv`: an SB3 ``VecEnvWrapper`` over the natively batched v1 adapter
  (rotor_env.envs.vector_env.RotorSLESV1SB3VecEnv). ``step(a)``: a (n_envs, n_offsets) in [−1, 1], dz = scale · a,
  then one revolution of env steps with the base law's actions at those offsets; the reward is the revolution's
  mean env reward (the env's weighted reward: its pre-window weight included), so an episode's return is its env
  return / 36. An episode that terminates inside a revolution (a divergence) ends that decision; the rotor is then
  reset again at the revolution's end, so every episode starts on a decision boundary.
* :class:`RevolutionPolicy`: the same controller as an agents.base.Policy (eval.py, agents.tune_v1.BatchScorer):
  a model's deterministic offsets read every 36th step from the observation normalised with the run's
  VecNormalize statistics, the base law's actions in between.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

from .base import Policy, PolicyContext


def steps_per_revolution(ctx: PolicyContext) -> int:
    """Env steps in one revolution (360° / the control interval), refused when it is not whole."""
    s = 360.0 / ctx.control_interval_deg
    if abs(s - round(s)) > 1e-9:
        raise ValueError(f"control_interval_deg = {ctx.control_interval_deg} does not divide 360: a revolution-level "
                         "agent needs whole revolutions of steps")
    return int(round(s))


#: the default offset per unit action of a sector-family law's numbers in their own units (start edge deg, width
#: deg, ramp width deg, level as a fraction of C_max), and of a Fourier schedule's coefficients (logits: a unit
#: offset on a coefficient moves the lock fraction σ(g) by at most 0.25 of it, so 0.2 moves it by ≤ 0.05)
SECTOR_UNIT_ACTION = (10.0, 10.0, 10.0, 0.1)
FOURIER_UNIT_ACTION = 0.2


def default_scale(base: Policy) -> np.ndarray:
    """Logit units per unit action for each of the base law's offsets (train.action_scale = "auto"). A sector
    law's logits are very unequally sensitive at a tuned point (the mi8 level law: 11.6° of start edge but 87° of
    width per logit unit), so one logit scale for all made a 0.22-unit exploration cost 1.5 per step in the window
    against 0.23 at zero offsets; here a unit action moves each number by SECTOR_UNIT_ACTION to first order at the
    law's mean condition (the logistic's slope at its intercepts): a number near its bound moves less toward it and
    more away (the mi8 level law's level sits at 0.98 of C_max: +1 unit moves it by 0.02, −1 by about 0.75)."""
    from .schedules import SECTOR_BOUNDS, FourierLaw, ScheduledSectorLaw, sigmoid

    if isinstance(base, FourierLaw):
        return np.full(base.n_offsets, FOURIER_UNIT_ACTION)
    if isinstance(base, ScheduledSectorLaw):
        p = np.asarray(sigmoid(base.coef[:, 0]))
        span = np.array([hi - lo for _, lo, hi in SECTOR_BOUNDS])
        slope = np.maximum(span * p * (1.0 - p), 1e-3 * span)      # number per logit unit
        return np.asarray(SECTOR_UNIT_ACTION) / slope
    raise ValueError(f"base law {base.name!r}: no default offset scale (a sector-family or Fourier law)")


def check_scale(scale: Any, k: int) -> np.ndarray:
    """A scale (one number, or one per offset) as a (k,) array of finite numbers > 0."""
    a = np.broadcast_to(np.asarray(scale, dtype=float), (k,)) if np.ndim(scale) == 0 else np.asarray(scale, float)
    if a.shape != (k,) or not np.all(np.isfinite(a)) or not np.all(a > 0):
        raise ValueError(f"action scale = {scale!r} must be a number or {k} numbers, each finite and > 0 (logit "
                         "units per unit action)")
    return np.array(a, dtype=float)


def _offsets_of(base: Policy) -> int:
    n = getattr(base, "n_offsets", None)
    if n is None:
        raise ValueError(f"base law {base.name!r} takes no offsets: the revolution-level agent needs a tuned law "
                         "(best_sector, scheduled or fourier; agents.schedules)")
    return int(n)


class RevolutionVecEnv(VecEnvWrapper):
    """One decision per revolution on top of ``base`` (module docstring). ``venv``: a RotorSLESV1SB3VecEnv (its
    ``info_keys=()`` is enough); ``base``: a tuned law bound to the env's PolicyContext; ``scale``: logit units per
    unit action (one number, or one per offset: :func:`default_scale`)."""

    def __init__(self, venv: Any, base: Policy, ctx: PolicyContext, scale: Any) -> None:
        self.base, self.ctx = base, ctx
        self.k = _offsets_of(base)
        self.scale = check_scale(scale, self.k)
        self.steps = steps_per_revolution(ctx)
        super().__init__(venv, observation_space=venv.observation_space,
                         action_space=spaces.Box(-1.0, 1.0, (self.k,), dtype=np.float32))
        self._obs: np.ndarray | None = None
        self._actions = np.zeros((self.num_envs, self.k))

    def reset(self) -> np.ndarray:
        self._obs = np.asarray(self.venv.reset())
        return self._obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.clip(np.asarray(actions, dtype=np.float64).reshape(self.num_envs, self.k), -1.0, 1.0)

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict]]:
        n = self.num_envs
        dz = self.scale * self._actions
        obs = self._obs
        total = np.zeros(n)
        ended = np.zeros(n, bool)
        infos: list[dict] = [{} for _ in range(n)]
        for j in range(self.steps):
            obs, r, done, inf = self.venv.step(self.base.act(obs, dz).astype(np.float32))
            total += np.where(ended, 0.0, r)
            for i in np.flatnonzero(done & ~ended):
                infos[i] = dict(inf[i])
                ended[i] = True
                if j < self.steps - 1:
                    infos[i]["ended_mid_revolution"] = True
        obs = np.array(obs, copy=True)
        for i in np.flatnonzero(ended):
            if infos[i].get("ended_mid_revolution"):
                # its autoreset's episode has run with this decision's offsets: start it again on the boundary
                o, _ = self.venv.env_method("reset", indices=[int(i)])[0]
                obs[i] = o
        self._obs = obs
        return obs, (total / self.steps).astype(np.float32), ended, infos


class PairedRevolutionVecEnv(RevolutionVecEnv):
    """:class:`RevolutionVecEnv` whose reward is the agent's improvement over the base law on the same episode:
    ``venv`` holds 2n rotors; rotor i + n (the twin) flies rotor i's condition and reset seed with zero offsets in
    lockstep, and the reward is rotor i's revolution mean minus its twin's. The subtracted term does not depend on
    the agent's actions, so the optimal policy is unchanged; what it removes is the condition's share of the return
    (the window score ranges over −0.1 … −1 per step across conditions, the offsets move it by about 0.01), which
    otherwise swamps the advantage. The wrapper draws the conditions itself (uniformly from ``conditions``, with
    its own generator seeded by ``seed``) so that a pair always shares one. A pair's episode ends when either
    rotor's does. The reward is action-independent as far as neither rotor diverges: an agent's divergence keeps
    the env's penalty (R_MIN for each unflown step) less the twin's reward up to that step; a twin's divergence
    (the base law's, rare) ends the pair at the step before it, the agent's episode truncated
    (``TimeLimit.truncated``), so the twin's penalty never becomes the agent's windfall."""

    def __init__(self, venv: Any, base: Policy, ctx: PolicyContext, scale: Any, conditions: Sequence[Mapping],
                 seed: int = 0) -> None:
        if venv.num_envs % 2 or venv.num_envs < 2:
            raise ValueError(f"a paired env needs an even number of rotors (agents and twins), got {venv.num_envs}")
        super().__init__(venv, base, ctx, scale)
        self.n = venv.num_envs // 2
        VecEnv.__init__(self, self.n, venv.observation_space, self.action_space)     # n agents seen from outside
        self.conditions = [dict(c) for c in conditions]
        if not self.conditions:
            raise ValueError("a paired env needs the conditions to draw from")
        self.rng = np.random.default_rng(seed)
        self._actions = np.zeros((self.n, self.k))
        self._all: np.ndarray | None = None

    def _pair_reset(self, i: int, obs_all: np.ndarray) -> None:
        c = self.conditions[int(self.rng.integers(len(self.conditions)))]
        s = int(self.rng.integers(2**31 - 1))
        for j in (i, i + self.n):
            obs_all[j] = self.venv.env_method("reset", seed=s, options={"condition": dict(c)}, indices=[j])[0][0]

    def reset(self) -> np.ndarray:
        obs = np.array(self.venv.reset(), copy=True)
        for i in range(self.n):
            self._pair_reset(i, obs)
        self._all = obs
        return obs[:self.n].copy()

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict]]:
        n = self.n
        dz = np.concatenate([self.scale * self._actions, np.zeros((n, self.k))])
        obs = self._all
        total = np.zeros(2 * n)
        ended = np.zeros(2 * n, bool)
        infos: list[dict] = [{} for _ in range(n)]
        twin_died = np.zeros(n, bool)
        for _ in range(self.steps):
            obs, r, done, inf = self.venv.step(self.base.act(obs, dz).astype(np.float32))
            live = ~(ended[:n] | ended[n:])                    # the pair still flying together
            # a twin that terminates (diverges) here, its agent still flying: neither rotor's reward of this step
            tw = done[n:] & ~np.array([bool(inf[n + i].get("TimeLimit.truncated", False)) for i in range(n)])
            tw &= live & ~done[:n]
            keep = np.concatenate([live & ~tw, live & ~tw])
            total += np.where(keep, r, 0.0)
            twin_died |= tw
            for i in np.flatnonzero(done & ~ended):
                ended[i] = True
                if i < n:
                    infos[i] = dict(inf[i])
            # a pair whose agent or twin ended: the other rotor's later steps are not scored
            gone = ended[:n] | ended[n:]
            ended[:n] |= gone
            ended[n:] |= gone
        obs = np.array(obs, copy=True)
        pair_end = ended[:n]
        for i in np.flatnonzero(pair_end):
            if "terminal_observation" not in infos[i]:     # the twin's episode ended first: the agent's is cut here
                infos[i] = {"terminal_observation": obs[i].copy(), "TimeLimit.truncated": True, "twin_ended": True,
                            "twin_diverged": bool(twin_died[i])}
            self._pair_reset(int(i), obs)
        self._all = obs
        return obs[:n].copy(), ((total[:n] - total[n:]) / self.steps).astype(np.float32), pair_end, infos


class ModelPredictor:
    """An SB3 model's deterministic action, called once a revolution; a recurrent one (sb3-contrib RecurrentPPO)
    keeps its LSTM state between calls, cleared by ``reset()`` at an episode's start."""

    def __init__(self, model: Any) -> None:
        self.model = model
        self.recurrent = hasattr(model.policy, "lstm_actor")
        self.reset()

    def reset(self) -> None:
        self.state: Any = None
        self.start = True

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        if not self.recurrent:
            return self.model.predict(obs, deterministic=True)[0]
        n = obs.shape[0] if obs.ndim == 2 else 1
        a, self.state = self.model.predict(obs, state=self.state, episode_start=np.full(n, self.start),
                                           deterministic=True)
        self.start = False
        return a


class RevolutionPolicy(Policy):
    """A trained revolution-level agent as a Policy (module docstring). ``predict(obs_norm) -> actions`` is the
    model's deterministic action; ``normalize(obs) -> obs_norm`` the run's VecNormalize observation map."""

    def __init__(self, predict: Callable[[np.ndarray], np.ndarray], normalize: Callable[[np.ndarray], np.ndarray],
                 base: Policy, scale: Any, name: str = "ppo", obs_width: int | None = None) -> None:
        self.predict, self.normalize, self.base, self.name = predict, normalize, base, name
        self.scale = check_scale(scale, _offsets_of(base))
        self.obs_width = obs_width
        self._k = 0
        self._dz: np.ndarray | None = None

    def bind(self, ctx: PolicyContext) -> Policy:
        width = ctx.n_blades * ctx.obs_per_blade + ctx.obs_rotor_width
        if self.obs_width is not None and self.obs_width != width:
            raise ValueError(f"policy {self.name!r} was trained on {self.obs_width} observation entries; this env "
                             f"has {width} (another task's observation layout)")
        self.ctx = ctx
        self.base.bind(ctx)
        self.steps = steps_per_revolution(ctx)
        return self

    def reset(self, seed: int | None = None) -> None:
        self._k = 0
        self._dz = None
        if hasattr(self.predict, "reset"):
            self.predict.reset()

    def act(self, obs: np.ndarray) -> np.ndarray:
        if self._k % self.steps == 0:
            a = np.asarray(self.predict(self.normalize(np.asarray(obs, dtype=np.float32))), dtype=np.float64)
            self._dz = self.scale * np.clip(a, -1.0, 1.0)
        self._k += 1
        return self.base.act(obs, self._dz)


def obs_normalizer(obs_rms: Any, clip_obs: float, epsilon: float) -> Callable[[np.ndarray], np.ndarray]:
    """VecNormalize's observation map with frozen statistics (stable_baselines3 VecNormalize.normalize_obs)."""
    mean, var = np.asarray(obs_rms.mean), np.asarray(obs_rms.var)

    def normalize(obs: np.ndarray) -> np.ndarray:
        return np.clip((obs - mean) / np.sqrt(var + epsilon), -clip_obs, clip_obs).astype(np.float32)
    return normalize


def saved_record(model_zip: Any) -> dict[str, Any]:
    """The ``rotor_sles_env`` record saved in an SB3 model zip (its ``data`` entry; {} when it has none), read
    without building the model."""
    import json
    import zipfile

    with zipfile.ZipFile(model_zip) as z:
        data = json.loads(z.read("data"))
    rec = data.get("rotor_sles_env")
    if isinstance(rec, dict) and ":serialized:" in rec:         # SB3 pickles what JSON cannot hold
        from stable_baselines3.common.save_util import json_to_data
        rec = json_to_data(json.dumps({"r": rec}))["r"]
    return dict(rec) if isinstance(rec, dict) else {}


def policy_from_run(model_zip: str, vecnormalize_pkl: str, name: str = "ppo") -> RevolutionPolicy:
    """A saved revolution-level agent (agents.training_v1's artefacts: the model zip, whose ``rotor_sles_env``
    record holds the base law and scale, and its VecNormalize statistics)."""
    import pickle

    from .schedules import law_from_dict
    from .training_v1 import algo_class

    meta: Mapping[str, Any] = saved_record(model_zip)
    if meta.get("decision") != "revolution":
        raise ValueError(f"{model_zip}: not a revolution-level RotorSLES-v1 agent (its record: {dict(meta)})")
    model = algo_class(meta.get("algo", "ppo")).load(model_zip, device="cpu")
    with open(vecnormalize_pkl, "rb") as fh:
        vn = pickle.load(fh)
    base = law_from_dict(meta["base_law"], meta.get("base_law_name"))
    predict = ModelPredictor(model)
    return RevolutionPolicy(predict, obs_normalizer(vn.obs_rms, vn.clip_obs, vn.epsilon), base, meta["scale"], name,
                            obs_width=int(model.observation_space.shape[0]))
