"""Evaluation of lock policies on identical seeded conditions (the agents issue, eval.py).

Every policy runs the same episodes: episode k at speed V is reset with seed ``seed + k`` and
``options={"speed_kmh": V}``, so the flight condition (mass, altitude) and the start state are the same
for every policy. The first ``warmup_revs`` revolutions of each episode are flown but not scored, so each
policy, fixed or learned, is measured on its own trimmed periodic state rather than on the transient from
the reset state (the sector law's benefit arrives only after the pilot re-trims, seed 000 sec. 2).

Statistics: per (policy, speed) the mean scored reward per step with a Student-t 95 % interval over
episodes; across training seeds (learned policies) the interquartile mean with stratified-bootstrap 95 %
intervals and the probability of improvement over the sector law — the method of Agarwal et al. (2021),
"Deep RL at the edge of the statistical precipice", computed with ``scipy.stats.bootstrap`` (which
resamples each task's runs independently: a stratified bootstrap) and ``scipy.stats.trim_mean``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np
from scipy import stats

from .base import Policy, PolicyContext

# Info keys the env reports per step that evaluation reads (rotor_env.envs.rotor_sles.RotorSLESEnv docstring).
_STATIONS = ("0.91", "0.98")


@dataclass
class EpisodeRecord:
    """Scored figures of one episode (after the warm-up) and the traces of its last revolution."""

    policy: str
    speed_kmh: float
    seed: int
    reward_per_step: float
    stall_area_fraction: float
    stall_area_fraction_total: float
    negative_stall_area_fraction: float
    max_alpha_deg: dict[str, float]
    root_moment_exceedance: float
    root_moment_peak_Nm: float
    hub_roll_moment_Nm: float
    pilot_effort: float
    terminated: bool
    traces: dict[str, np.ndarray] = field(default_factory=dict, repr=False)


def run_episode(env: gym.Env, policy: Policy, *, seed: int, speed_kmh: float, warmup_revs: int) -> EpisodeRecord:
    """Fly one episode; score the steps after ``warmup_revs`` revolutions."""
    ctx: PolicyContext = policy.ctx
    steps_per_rev = int(round(360.0 / ctx.control_interval_deg))
    n_warm = warmup_revs * steps_per_rev
    obs, info = env.reset(seed=seed, options={"speed_kmh": float(speed_kmh)})
    policy.reset(seed)
    rows: list[dict[str, Any]] = []
    rewards: list[float] = []
    k = 0
    terminated = truncated = False
    while not (terminated or truncated):
        action = policy.act(obs)
        obs, reward, terminated, truncated, info = env.step(action)
        if k >= n_warm:
            rewards.append(float(reward))
            rows.append(info)
        k += 1
    if env.render_mode == "rgb_array":
        disk_map = env.render()                # the stall-margin disk map of the last revolution
    if not rows:
        raise ValueError(f"warmup_revs = {warmup_revs} leaves no scored step in an episode of {k} steps "
                         f"({k / steps_per_rev:g} revolutions): lower it or lengthen episode_revs")

    def col(key: str) -> np.ndarray:
        return np.array([r[key] for r in rows], dtype=float)

    psi = np.array([r["blade_azimuth_deg"] for r in rows])                  # (n, n_b)
    retreating = (psi >= 180.0) & (psi < 360.0)
    max_alpha = {}
    for s in _STATIONS:
        a = np.array([r[f"alpha_deg_{s}"] for r in rows])
        max_alpha[s] = float(np.max(np.where(retreating, a, -np.inf)))
    last = slice(max(0, len(rows) - steps_per_rev), len(rows))
    traces = {"blade_azimuth_deg": psi[last],
              "lock_stiffness_Nm_per_rad": np.array([r["lock_stiffness_Nm_per_rad"] for r in rows[last]]),
              "root_moment_Nm": np.array([r["root_moment_Nm"] for r in rows[last]]),
              "roll_moment_per_blade_Nm": np.array([r["roll_moment_per_blade_Nm"] for r in rows[last]])}
    for s in _STATIONS:
        traces[f"alpha_deg_{s}"] = np.array([r[f"alpha_deg_{s}"] for r in rows[last]])
    if env.render_mode == "rgb_array":
        traces["disk_map"] = disk_map
    return EpisodeRecord(
        policy=policy.name, speed_kmh=float(speed_kmh), seed=int(seed),
        reward_per_step=float(np.mean(rewards)),
        stall_area_fraction=float(col("stall_area_fraction").mean()),
        stall_area_fraction_total=float(col("stall_area_fraction_total").mean()),
        negative_stall_area_fraction=float(col("negative_stall_area_fraction").mean()),
        max_alpha_deg=max_alpha,
        root_moment_exceedance=float(col("root_moment_exceedance").mean()),
        root_moment_peak_Nm=float(np.max(np.abs(np.array([r["root_moment_Nm"] for r in rows])))),
        hub_roll_moment_Nm=float(col("hub_roll_moment_Nm").mean()),
        pilot_effort=float(col("pilot_effort_rad").mean()),
        terminated=bool(terminated), traces=traces)


def t_interval95(x: Sequence[float]) -> float:
    """Half-width of the Student-t 95 % interval of the mean (0 for a single value)."""
    x = np.asarray(x, dtype=float)
    if x.size < 2:
        return 0.0
    return float(stats.t.ppf(0.975, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size))


def summarize(records: Sequence[EpisodeRecord]) -> list[dict[str, Any]]:
    """One row per (policy, speed) with the fixed JSON names of eval.py."""
    groups: dict[tuple[str, float], list[EpisodeRecord]] = {}
    for r in records:
        groups.setdefault((r.policy, r.speed_kmh), []).append(r)
    rows = []
    for (pol, v), recs in groups.items():
        rew = [r.reward_per_step for r in recs]
        rows.append({
            "policy": pol, "speed_kmh": v, "episodes": len(recs),
            "reward_mean": float(np.mean(rew)), "reward_ci95": t_interval95(rew),
            "stall_area_fraction": float(np.mean([r.stall_area_fraction for r in recs])),
            "stall_area_fraction_total": float(np.mean([r.stall_area_fraction_total for r in recs])),
            "negative_stall_area_fraction": float(np.mean([r.negative_stall_area_fraction for r in recs])),
            "max_alpha_deg": {s: float(np.mean([r.max_alpha_deg[s] for r in recs])) for s in _STATIONS},
            "root_moment_exceedance": float(np.mean([r.root_moment_exceedance for r in recs])),
            "root_moment_peak_Nm": float(np.max([r.root_moment_peak_Nm for r in recs])),
            "hub_roll_moment_Nm": float(np.mean([r.hub_roll_moment_Nm for r in recs])),
            "pilot_effort": float(np.mean([r.pilot_effort for r in recs])),
            "terminated_episodes": int(sum(r.terminated for r in recs)),
        })
    return rows


def evaluate(policies: Mapping[str, Callable[[PolicyContext], Policy]], *, env_kwargs: Mapping[str, Any],
             speeds_kmh: Sequence[float], episodes: int, seed: int, warmup_revs: int,
             progress: Callable[[str], None] | None = None, render: bool = False) -> list[EpisodeRecord]:
    """Run every policy on the same seeded episodes at every speed; returns the episode records
    (``render``: keep each episode's final disk map, rotor_env.envs.render, in ``traces['disk_map']``)."""
    if episodes < 1:
        raise ValueError(f"episodes = {episodes!r} must be >= 1")
    lo = min(speeds_kmh)
    hi = max(speeds_kmh)
    env = gym.make("rotor_env:RotorSLES-v0", **{**env_kwargs, "speed_range_kmh": (lo, hi)},
                   render_mode="rgb_array" if render else None)
    ctx = PolicyContext.from_env(env)
    records = []
    for name, factory in policies.items():
        policy = factory(ctx)
        policy.name = name
        for v in speeds_kmh:
            for k in range(episodes):
                if progress:
                    progress(f"{name} at {v:g} km/h, episode {k + 1}/{episodes}")
                records.append(run_episode(env, policy, seed=seed + k, speed_kmh=v, warmup_revs=warmup_revs))
    env.close()
    return records


# --- across training seeds (rliable's method, Agarwal et al. 2021) ----------------------------------

def iqm(scores: np.ndarray) -> float:
    """Interquartile mean of all runs pooled (trim 25 % at each end)."""
    return float(stats.trim_mean(np.ravel(scores), 0.25))


def iqm_interval(per_task: Sequence[np.ndarray], n_resamples: int = 2000, seed: int = 0) -> tuple[float, float]:
    """Stratified-bootstrap 95 % interval of the IQM: each task's runs (one array per speed) resampled
    independently, the IQM taken over the pooled resample."""
    data = [np.asarray(x, dtype=float) for x in per_task]
    if min(x.size for x in data) < 2:
        v = iqm(np.concatenate(data))
        return v, v
    res = stats.bootstrap(data, lambda *xs: stats.trim_mean(np.concatenate(xs), 0.25), n_resamples=n_resamples,
                          vectorized=False, method="percentile", random_state=seed)
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


def probability_of_improvement(x_per_task: Sequence[np.ndarray], y_per_task: Sequence[np.ndarray]) -> float:
    """P(X > Y) averaged over tasks (ties count one half): the chance that a run of X beats a run of Y."""
    ps = []
    for x, y in zip(x_per_task, y_per_task, strict=True):
        x, y = np.asarray(x, float)[:, None], np.asarray(y, float)[None, :]
        ps.append(float(np.mean((x > y) + 0.5 * (x == y))))
    return float(np.mean(ps))
