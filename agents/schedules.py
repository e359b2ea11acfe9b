"""Fixed lock schedules for RotorSLES-v1 beyond the sector law (issue "fixed baselines"): gain-scheduled laws, whose
shape in azimuth is fixed by a few parameters that are smooth functions of the flight condition the aircraft knows,
and the random policy.

The condition features (what a gain schedule reads, all in the observation's rotor part, rotor_env.envs.v1.env):
advance ratio μ (``advance_ratio``), C_W/σ (``weight_coefficient``) and the density ratio (``density_ratio``), each
standardised with the centre and scale stored with the law (the train split's means and standard deviations at
reset, agents.tune_v1): f = (x − centre) / scale, 3 numbers, 0 at the train split's mean condition.

* :class:`ScheduledSectorLaw` (``scheduled``): a sector law (agents.laws.SectorLaw's shape: locked on
  [start, start + width] at level·C_max with cosine ramps) whose four numbers are smooth functions of f: each is
  lo + (hi − lo)·σ(a_0 + a·f), σ the logistic function, (a_0, a) 4 coefficients per number, 16 in all.
* :class:`FourierLaw` (``fourier``): the stiffness fraction c(ψ)/C_max = σ(g(ψ)), g = a_0 + Σ_{k=1..K} (a_k cos kψ +
  b_k sin kψ) with K = 2, each of the 2K + 1 coefficients affine in f (5 × 4 = 20 numbers).
* :class:`RandomLaw` (``random``): uniform actions in the action space, drawn with the episode's seed.

Every law evaluates the azimuth at the middle of the coming control interval, as agents.laws.SectorLaw does.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numba import njit

from rotor_env.physics.locks import sector_shape

from .base import Policy, PolicyContext

__all__ = ["FEATURES", "Features", "ScheduledSectorLaw", "FourierLaw", "RandomLaw", "SECTOR_BOUNDS",
           "logit", "sigmoid", "law_from_dict"]

#: the observation's rotor entries a gain schedule reads (rotor_env.envs.v1.env: rotor part indices 2, 3, 4)
FEATURES = ("advance_ratio", "weight_coefficient", "density_ratio")
_FEATURE_INDEX = (2, 3, 4)
#: (lo, hi) of the scheduled sector law's numbers: start edge deg, width deg, ramp width deg, level (fraction of C_max)
SECTOR_BOUNDS = (("start_deg", 0.0, 360.0), ("width_deg", 10.0, 360.0), ("ramp_width_deg", 0.0, 90.0),
                 ("level", 0.0, 1.0))
FOURIER_HARMONICS = 2


def sigmoid(z: np.ndarray | float) -> np.ndarray | float:
    return 1.0 / (1.0 + np.exp(-np.asarray(z, dtype=float)))


def logit(p: float) -> float:
    p = min(max(float(p), 1e-6), 1.0 - 1e-6)
    return math.log(p / (1.0 - p))


@dataclass(frozen=True)
class Features:
    """Centre and scale of the three condition features (the train split's, stored with a law)."""

    centre: tuple[float, float, float]
    scale: tuple[float, float, float]

    def __post_init__(self) -> None:
        if len(self.centre) != 3 or len(self.scale) != 3 or not all(s > 0 and math.isfinite(s) for s in self.scale):
            raise ValueError(f"features: centre and scale must be 3 numbers each, scales > 0 (got {self!r})")

    def of(self, obs: np.ndarray, ctx: PolicyContext) -> np.ndarray:
        """f of each observation row, shape (..., 3)."""
        o = np.asarray(obs, dtype=np.float64)
        base = ctx.n_blades * ctx.obs_per_blade
        x = o[..., [base + k for k in _FEATURE_INDEX]]
        return (x - np.asarray(self.centre)) / np.asarray(self.scale)

    def rebase(self, coef: np.ndarray, to: Features) -> np.ndarray:
        """``coef`` (rows: intercept and three gains on these features) re-expressed on the features ``to``, the
        same affine function of the raw condition: a + g·(x − c)/s = a' + g'·(x − c')/s' with g' = g·s'/s and
        a' = a + Σ g·(c' − c)/s. A law tuned at one difficulty thus starts another difficulty's search unchanged
        (agents.tune_v1 --start-from)."""
        c = np.array(coef, dtype=float, copy=True)
        c0, s0 = np.asarray(self.centre), np.asarray(self.scale)
        c1, s1 = np.asarray(to.centre), np.asarray(to.scale)
        g = c[:, 1:4]
        c[:, 0] += g @ ((c1 - c0) / s0)
        c[:, 1:4] = g * (s1 / s0)
        return c


@njit(cache=True)
def _sector_stiffness(psi: np.ndarray, v: np.ndarray, c_max: float) -> np.ndarray:
    """level · C_max · sector_shape(ψ, start, start + width, ramp) per row of ``v`` (start, width, ramp in degrees,
    level): the scalar law in one compiled loop (a Python loop over 64 rotors x 5 blades cost about a quarter of a
    training step), the same arithmetic in the same order, so bit-identical to it (tests/agents/test_schedules.py)."""
    out = np.empty(psi.size)
    d2r = math.pi / 180.0                      # math.radians' factor: x · (π / 180)
    for i in range(psi.size):
        s, w, r, lev = v[i, 0], v[i, 1], v[i, 2], v[i, 3]
        out[i] = lev * c_max * sector_shape(psi[i], s * d2r, (s + w) * d2r, r * d2r)
    return out


def _azimuths(ctx: PolicyContext, obs: np.ndarray) -> np.ndarray:
    # the azimuth at the middle of the coming control interval (as agents.laws.SectorLaw)
    return ctx.blade_azimuths(obs) + 0.5 * math.radians(ctx.control_interval_deg)


@dataclass
class ScheduledSectorLaw(Policy):
    """The gain-scheduled sector law (module docstring). ``coef`` (4, 4): per number (start, width, ramp, level)
    the logit-space intercept and the three feature gains."""

    coef: np.ndarray
    features: Features
    name: str = "scheduled"
    ctx: Any = field(default=None, repr=False)

    def __post_init__(self) -> None:
        self.coef = np.asarray(self.coef, dtype=float).reshape(4, 4)
        if not np.all(np.isfinite(self.coef)):
            raise ValueError("scheduled: coef must be 16 finite numbers (4 numbers x (intercept, 3 gains))")

    #: the number of logit-space offsets ``act(obs, dz)`` takes (one per number: start, width, ramp, level)
    n_offsets = 4

    def numbers(self, f: np.ndarray, dz: np.ndarray | None = None) -> np.ndarray:
        """(..., 4): start deg, width deg, ramp deg, level at features f (..., 3); ``dz`` (..., 4) adds to the
        logits (a learned residual, agents.revolution)."""
        z = self.coef[:, 0] + np.asarray(f) @ self.coef[:, 1:].T
        if dz is not None:
            z = z + dz
        lo = np.array([b[1] for b in SECTOR_BOUNDS])
        hi = np.array([b[2] for b in SECTOR_BOUNDS])
        return lo + (hi - lo) * sigmoid(z)

    def act(self, obs: np.ndarray, dz: np.ndarray | None = None) -> np.ndarray:
        ctx = self.ctx
        psi = _azimuths(ctx, obs)
        v = self.numbers(self.features.of(obs, ctx), dz)
        v = np.broadcast_to(v[..., None, :], psi.shape + (4,)).reshape(-1, 4)
        out = _sector_stiffness(np.ascontiguousarray(psi, dtype=np.float64).ravel(), np.ascontiguousarray(v),
                                float(ctx.c_max_Nm_per_rad))
        return ctx.stiffness_to_action(out.reshape(psi.shape))

    def to_dict(self) -> dict[str, Any]:
        return {"kind": "scheduled", "coef": self.coef.tolist(), "features": {"centre": list(self.features.centre),
                                                                             "scale": list(self.features.scale)}}

    @classmethod
    def from_sector(cls, start_deg: float, end_deg: float, ramp_width_deg: float, level: float, features: Features,
                    name: str = "scheduled") -> ScheduledSectorLaw:
        """The unscheduled sector law (all gains 0) as a start point."""
        vals = (start_deg % 360.0, end_deg - start_deg, ramp_width_deg, level)
        coef = np.zeros((4, 4))
        for k, ((_, lo, hi), v) in enumerate(zip(SECTOR_BOUNDS, vals, strict=True)):
            coef[k, 0] = logit((v - lo) / (hi - lo))
        return cls(coef, features, name)


@dataclass
class FourierLaw(Policy):
    """The gain-scheduled azimuthal Fourier schedule (module docstring). ``coef`` (2K + 1, 4): per coefficient
    (a_0, a_1, b_1, ..., a_K, b_K) the intercept and the three feature gains."""

    coef: np.ndarray
    features: Features
    name: str = "fourier"
    ctx: Any = field(default=None, repr=False)

    def __post_init__(self) -> None:
        self.coef = np.asarray(self.coef, dtype=float).reshape(2 * FOURIER_HARMONICS + 1, 4)
        if not np.all(np.isfinite(self.coef)):
            raise ValueError(f"fourier: coef must be {4 * (2 * FOURIER_HARMONICS + 1)} finite numbers")

    #: the number of logit-space offsets ``act(obs, dz)`` takes (one per coefficient a_0, a_1, b_1, ...)
    n_offsets = 2 * FOURIER_HARMONICS + 1

    def fraction(self, psi: np.ndarray, f: np.ndarray, dz: np.ndarray | None = None) -> np.ndarray:
        """c/C_max at azimuths ψ (..., n_b) for features f (..., 3); ``dz`` (..., 2K + 1) adds to the
        coefficients (a learned residual, agents.revolution)."""
        a = self.coef[:, 0] + np.asarray(f) @ self.coef[:, 1:].T        # (..., 2K + 1)
        if dz is not None:
            a = a + dz
        g = a[..., :1] + 0.0 * psi
        for k in range(1, FOURIER_HARMONICS + 1):
            g = g + a[..., 2 * k - 1:2 * k] * np.cos(k * psi) + a[..., 2 * k:2 * k + 1] * np.sin(k * psi)
        return sigmoid(g)

    def act(self, obs: np.ndarray, dz: np.ndarray | None = None) -> np.ndarray:
        ctx = self.ctx
        psi = _azimuths(ctx, obs)
        frac = self.fraction(psi, self.features.of(obs, ctx), dz)
        return ctx.stiffness_to_action(frac * ctx.c_max_Nm_per_rad)

    def to_dict(self) -> dict[str, Any]:
        return {"kind": "fourier", "coef": self.coef.tolist(), "features": {"centre": list(self.features.centre),
                                                                           "scale": list(self.features.scale)}}


class RandomLaw(Policy):
    """Uniform random actions (the action space's box, or 0/1 for a binary env), drawn with the episode's seed."""

    name = "random"

    def __init__(self) -> None:
        self._rng = np.random.default_rng(0)

    def reset(self, seed: int | None = None) -> None:
        self._rng = np.random.default_rng(seed)

    def act(self, obs: np.ndarray) -> np.ndarray:
        ctx = self.ctx
        shape = np.asarray(obs).shape[:-1] + (ctx.n_blades,)
        if ctx.action_map.mode == "binary":
            return self._rng.integers(0, 2, shape).astype(np.int8)
        return self._rng.uniform(-1.0, 1.0, shape).astype(np.float32)


def law_from_dict(d: Mapping[str, Any], name: str | None = None) -> Policy:
    """A scheduled or Fourier law from its parameter file's ``[law]`` table (agents.tune_v1 writes them)."""
    feats = Features(tuple(d["features"]["centre"]), tuple(d["features"]["scale"]))
    kind = d.get("kind")
    if kind == "scheduled":
        return ScheduledSectorLaw(np.array(d["coef"]), feats, name or "scheduled")
    if kind == "fourier":
        return FourierLaw(np.array(d["coef"]), feats, name or "fourier")
    raise ValueError(f"law kind = {kind!r} is not allowed: 'scheduled' or 'fourier'")

