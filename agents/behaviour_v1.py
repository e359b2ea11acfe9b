"""What a learned RotorSLES-v1 schedule does physically (issue "learned agents", item 3): the lock stiffness against
azimuth on chosen test conditions beside the reference law's, and what the agent reacts to (a sensitivity study).

* ``stiffness_profiles``: blade 0's actual lock stiffness C/C_max (observation ``blade0.lock_stiffness``, after the
  actuator) against its azimuth ψ (from ``blade0.sin_psi``/``cos_psi``) over the episode's last revolution, inside
  the scored window, for each policy on the same conditions and seed.
* ``sensitivity``: at the decision states an agent visits on test conditions (the observation at each revolution's
  start, normalised by the agent's own VecNormalize statistics), the change of its deterministic action when ONE
  observation entry is raised by one standard deviation (+1 in normalised units), entry by entry, summarised per
  group of entries (rotor_env's OBS names): the gust and airspeed sensors, the pilot's trim residuals, the
  dynamic-stall state (separation points and vortex times), the stall margins, the root moments, the flight
  condition, the pilot's controls, the manoeuvre stick inputs. Per group: the mean over its entries of the mean
  |Δ action| over the states (a per-entry figure, so groups of 2 and of 30 entries compare) and the largest entry's.
  Entries that do not vary over the visited states (e.g. the stick inputs outside the manoeuvre task) are left out:
  a +1 step there is outside anything the agent saw. In action units (the offsets' scale:
  agents.revolution.default_scale), beside the spread (standard deviation) of the action itself over the states. A
  recurrent agent's action depends on its LSTM state too: it is left out (only feed-forward agents are probed).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

#: an entry whose normalised value varies less than this over the visited states is not probed
VARIES = 1e-3
#: observation groups probed by :func:`sensitivity`: a name → a predicate on OBS names
GROUPS = {
    "gust and airspeed sensors": lambda n: n in ("airspeed_sensor", "vertical_gust_sensor"),
    "pilot's trim residuals": lambda n: n.startswith("residual_"),
    "dynamic-stall state": lambda n: ".sep_point_" in n or ".vortex_time_" in n,
    "stall margins": lambda n: ".margin_" in n,
    "root moments": lambda n: n.endswith(".root_moment"),
    "flight condition": lambda n: n in ("advance_ratio", "weight_coefficient", "density_ratio"),
    "pilot's controls": lambda n: n in ("collective", "cyclic_lateral", "cyclic_longitudinal", "shaft_pitch"),
    "manoeuvre stick inputs": lambda n: n.startswith("stick_"),
}


class _Recorder:
    """Wraps a RevolutionPolicy's ``predict``: keeps every normalised decision state it is asked about."""

    def __init__(self, predict: Any) -> None:
        self.inner, self.states = predict, []

    def reset(self) -> None:
        if hasattr(self.inner, "reset"):
            self.inner.reset()

    def __call__(self, x: np.ndarray) -> np.ndarray:
        self.states.append(np.array(x, dtype=np.float32, copy=True))
        return self.inner(x)


def stiffness_profiles(scorer: Any, policies: dict[str, Any]) -> dict[str, Any]:
    """{policy: {"psi_deg": [...], "c_over_cmax": [[per condition]]}} over the last revolution of each of the
    scorer's conditions (flown together; the scorer's seed)."""
    from .revolution import steps_per_revolution

    ctx = scorer.ctx
    spr = steps_per_revolution(ctx)
    n = len(scorer.conditions)
    out: dict[str, Any] = {}
    for name, pol in policies.items():
        pol = pol.bind(ctx)
        pol.reset(scorer.seed)
        venv = scorer.venv
        obs, _ = venv.reset(seed=[scorer.seed] * scorer.batch,
                            options=[{"condition": c} for c in (scorer.conditions + [scorer.conditions[-1]] *
                                                                (scorer.batch - n))])
        c_hist, psi_hist = [], []
        for k in range(scorer.h):
            obs, _, term, trunc, _ = venv.step(pol.act(obs))
            if k >= scorer.h - spr:
                psi_hist.append(np.degrees(np.arctan2(obs[:n, 0], obs[:n, 1])) % 360.0)
                c_hist.append(obs[:n, 8].astype(float))
        psi = np.stack(psi_hist, axis=1)                          # (n, spr)
        c = np.stack(c_hist, axis=1)
        order = np.argsort(psi, axis=1)
        out[name] = {"psi_deg": np.take_along_axis(psi, order, 1).round(3).tolist(),
                     "c_over_cmax": np.take_along_axis(c, order, 1).round(5).tolist()}
    return out


def decision_states(scorer: Any, agent: Any) -> np.ndarray:
    """The agent's normalised decision states on the scorer's conditions (every revolution's start)."""
    rec = _Recorder(agent.predict)
    agent.predict = rec
    try:
        scorer.fly(agent.bind(scorer.ctx))
    finally:
        agent.predict = rec.inner
    n = len(scorer.conditions)
    return np.concatenate([s[:n] if s.ndim == 2 else s[None] for s in rec.states])


def sensitivity(agent: Any, states: np.ndarray, obs_names: Sequence[str]) -> dict[str, Any]:
    """Mean |Δ action| per observation group at ``states`` (module docstring), and the action's spread."""
    predict = agent.predict
    base = np.clip(np.asarray(predict(states), dtype=float), -1.0, 1.0)
    out: dict[str, Any] = {"n_states": int(len(states)), "action_std": base.std(axis=0).round(5).tolist(),
                           "action_mean": base.mean(axis=0).round(5).tolist(), "groups": {}}
    varies = states.std(axis=0) > VARIES
    for g, pred in GROUPS.items():
        idx = [i for i, n in enumerate(obs_names) if pred(n) and varies[i]]
        if not idx:
            continue
        per = np.empty((len(idx), base.shape[1]))
        for j, i in enumerate(idx):
            x = states.copy()
            x[:, i] += 1.0
            per[j] = np.abs(np.clip(np.asarray(predict(x), dtype=float), -1.0, 1.0) - base).mean(axis=0)
        out["groups"][g] = {"entries": len(idx), "mean_abs_delta": per.mean(axis=0).round(5).tolist(),
                            "max_abs_delta": per.max(axis=0).round(5).tolist(),
                            "largest_entry": [obs_names[idx[int(k)]] for k in per.argmax(axis=0)]}
    return out


def profile_conditions(conditions: Sequence[dict], k: int = 3) -> list[int]:
    """Indices of ``k`` conditions spread over the split's speeds, slowest first (the slowest, the median, the
    fastest)."""
    v = np.array([c["speed_kmh"] for c in conditions], dtype=float)
    order = np.argsort(v, kind="stable")
    return list(dict.fromkeys(int(order[int(round(q * (len(v) - 1)))]) for q in np.linspace(0.0, 1.0, k)))
