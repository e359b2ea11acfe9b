"""The Gymnasium environment ``RotorSLES-v0``: learn per-blade flapping-hinge lock schedules (SLES, seed 000).

The class docstring is the reference (Gymnasium style); docs/environment.md explains the reward scales
and records the benchmark. The physics runs in :mod:`rotor_env.envs.kernel` (one jitted call per step for
one or many rotors); :class:`RotorBatch` holds the arrays of a batch of rotors and is shared with the
natively batched vector env (:mod:`rotor_env.envs.vector_env`), so N single envs and one batch of N run the
same code.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ..config import ConfigError, Preset, load_preset
from ..physics.atmosphere import isa
from ..physics.kernel import work_shape
from ..physics.layout import flight as F
from ..physics.loads import BL, EL, ROT
from ..sim import trim_cache as cache
from ..sim.pilot import DEFAULT_GAIN, DEFAULT_MAX_STEP_RAD, control_update
from ..sim.simulator import DEFAULT_DPSI_DEG, FlightCondition, Simulator, pack_flight
from ..sim.trim import (
    RESIDUAL_NAMES,
    blade_weight_N,
    condition_preset,
    trim_targets,
    trimmed_state,
    wind_axis_loads,
)
from . import kernel as K

__all__ = ["RotorSLESEnv", "RotorBatch", "EnvConfig", "DEFAULT_REWARD_WEIGHTS", "ACTION_MODES", "ACTION_MAPPINGS",
           "SCENARIOS", "OBS_BLADE_NAMES", "OBS_ROTOR_NAMES", "TRIM_GRID_SPEEDS_KMH", "STATIONS_R_OVER_R"]

#: frozen with the v0 id: a change of any weight is a new env version (docs/environment.md, "Reward")
DEFAULT_REWARD_WEIGHTS: Mapping[str, float] = {"stall": 10.0, "exceedance": 100.0, "pilot": 1.0, "actuation": 0.0}
ACTION_MODES = ("continuous", "binary")
ACTION_MAPPINGS = ("linear", "log")
SCENARIOS = ("level", "pullup", "gust")
#: speeds of the trimmed states a reset interpolates between (the trim issue's shipped grid), km/h
TRIM_GRID_SPEEDS_KMH: tuple[float, ...] = tuple(float(v) for v in range(250, 421, 10))
#: radial stations of the stall-margin observations (seed 000 figs. 8-11 plot r/R = 0.91 and 0.98)
STATIONS_R_OVER_R = (0.75, 0.91, 0.98)

# observation scales (every entry order one; the table is in RotorSLESEnv's docstring)
MARGIN_SCALE_RAD = math.radians(10.0)
BETA_SCALE_RAD = 0.1
CONTROL_SCALE_RAD = math.radians(10.0)
CW_SIGMA_SCALE = 0.1
RHO_SL = 1.225
OBS_BOUND = 10.0

OBS_BLADE_NAMES = ("sin_psi", "cos_psi", "margin_075", "margin_091", "margin_098", "flap_angle", "flap_rate",
                   "root_moment", "lock_stiffness")
OBS_ROTOR_NAMES = ("hub_roll", "hub_pitch", "advance_ratio", "weight_coefficient", "density_ratio",
                   "shaft_pitch", "collective", "cyclic_lateral", "cyclic_longitudinal", "time_left")
assert len(OBS_BLADE_NAMES) == K.OBS_PER_BLADE


# ---------------------------------------------------------------------------------------------------
# Configuration and its validation
# ---------------------------------------------------------------------------------------------------


def _number(name: str, v: Any, lo: float, hi: float, *, lo_open: bool = False) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise ConfigError(f"{name} = {v!r} must be a number in {'(' if lo_open else '['}{lo:g}, {hi:g}]")
    v = float(v)
    if not (math.isfinite(v) and (v > lo if lo_open else v >= lo) and v <= hi):
        raise ConfigError(f"{name} = {v!r} is out of range: must be a finite number in "
                          f"{'(' if lo_open else '['}{lo:g}, {hi:g}]")
    return v


def _integer(name: str, v: Any, lo: int, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not lo <= int(v) <= hi:
        raise ConfigError(f"{name} = {v!r} is out of range: must be an integer in [{lo}, {hi}]")
    return int(v)


def _choice(name: str, v: Any, choices: Sequence[str]) -> str:
    if v not in choices:
        raise ConfigError(f"{name} = {v!r} is not allowed: one of {', '.join(map(repr, choices))}")
    return v


@dataclasses.dataclass(frozen=True)
class EnvConfig:
    """The validated keyword arguments of :class:`RotorSLESEnv` (see its docstring for each)."""

    preset: Preset
    speed_range_kmh: tuple[float, float]
    masses_kg: tuple[float, ...]
    altitudes_m: tuple[float, ...]
    lock_model: str
    action_mode: str
    action_mapping: str
    log_decades: float
    control_interval_deg: float
    reward_weights: Mapping[str, float]
    episode_revs: int
    scenario: str
    pullup_collective_deg: float
    pullup_start_rev: int
    gust_speed_m_s: float
    gust_start_rev: int
    gust_length_revs: float
    pilot_gain: float
    max_episode_steps: int | None

    @classmethod
    def make(cls, preset: str | Preset = "mi8_v1", *, speed_range_kmh: Sequence[float] = (300.0, 360.0),
             masses_kg: Sequence[float] | None = None, altitudes_m: Sequence[float] | None = None,
             lock_model: str | None = None, action_mode: str = "continuous", action_mapping: str = "linear",
             log_decades: float = 3.0, control_interval_deg: float = 10.0,
             reward_weights: Mapping[str, float] | None = None, episode_revs: int = 20, scenario: str = "level",
             pullup_collective_deg: float = 1.0, pullup_start_rev: int = 2, gust_speed_m_s: float = 5.0,
             gust_start_rev: int = 2, gust_length_revs: float = 1.0, pilot_gain: float = DEFAULT_GAIN,
             max_episode_steps: int | None = None) -> EnvConfig:
        if isinstance(preset, str):
            try:
                preset_obj = load_preset(preset)
            except ConfigError as exc:
                raise ConfigError(f"preset = {preset!r}: {exc}") from None
        elif isinstance(preset, Preset):
            preset_obj = preset
        else:
            raise ConfigError(f"preset = {preset!r} must be a preset name (str) or a rotor_env.config.Preset")
        g_lo, g_hi = TRIM_GRID_SPEEDS_KMH[0], TRIM_GRID_SPEEDS_KMH[-1]
        try:
            lo, hi = (float(v) for v in speed_range_kmh)
        except (TypeError, ValueError):
            raise ConfigError(f"speed_range_kmh = {speed_range_kmh!r} must be a pair (low, high) of speeds in km/h "
                              f"within [{g_lo:g}, {g_hi:g}]") from None
        if not (math.isfinite(lo) and math.isfinite(hi) and g_lo <= lo <= hi <= g_hi):
            raise ConfigError(f"speed_range_kmh = {tuple(speed_range_kmh)!r} is out of range: low <= high, both "
                              f"within [{g_lo:g}, {g_hi:g}] km/h (the trimmed-state grid)")
        h = preset_obj.helicopter
        masses = (h.mass_kg,) if masses_kg is None else masses_kg
        if isinstance(masses, (str, bytes)) or not isinstance(masses, Sequence) or len(masses) == 0:
            raise ConfigError(f"masses_kg = {masses_kg!r} must be a non-empty sequence of masses in kg")
        masses = tuple(_number(f"masses_kg[{i}]", m, 0.5 * h.mass_kg, 1.5 * h.mass_kg) for i, m in enumerate(masses))
        alts = (h.altitude_m,) if altitudes_m is None else altitudes_m
        if isinstance(alts, (str, bytes)) or not isinstance(alts, Sequence) or len(alts) == 0:
            raise ConfigError(f"altitudes_m = {altitudes_m!r} must be a non-empty sequence of altitudes in m")
        alts = tuple(_number(f"altitudes_m[{i}]", a, -500.0, 6000.0) for i, a in enumerate(alts))
        lm = preset_obj.lock.model if lock_model is None else _choice("lock_model", lock_model,
                                                                      ("spring", "hydraulic"))
        am = _choice("action_mode", action_mode, ACTION_MODES)
        amap = _choice("action_mapping", action_mapping, ACTION_MAPPINGS)
        dec = _number("log_decades", log_decades, 0.5, 8.0)
        ci = _number("control_interval_deg", control_interval_deg, DEFAULT_DPSI_DEG, 360.0)
        n_sub = ci / DEFAULT_DPSI_DEG
        if abs(n_sub - round(n_sub)) > 1e-9 or abs(360.0 / ci - round(360.0 / ci)) > 1e-9:
            raise ConfigError(f"control_interval_deg = {control_interval_deg!r} is not allowed: a multiple of the "
                              f"simulator step {DEFAULT_DPSI_DEG:g} deg that divides 360 deg (e.g. 5, 10, 15, 20, 30)")
        w = dict(DEFAULT_REWARD_WEIGHTS)
        if reward_weights is not None:
            if not isinstance(reward_weights, Mapping):
                raise ConfigError(f"reward_weights = {reward_weights!r} must be a mapping with keys "
                                  f"{sorted(DEFAULT_REWARD_WEIGHTS)}")
            bad = sorted(set(reward_weights) - set(DEFAULT_REWARD_WEIGHTS))
            if bad:
                raise ConfigError(f"reward_weights: unknown key(s) {bad}; allowed: {sorted(DEFAULT_REWARD_WEIGHTS)}")
            for k, v in reward_weights.items():
                w[k] = _number(f"reward_weights[{k!r}]", v, 0.0, 1e6)
        er = _integer("episode_revs", episode_revs, 1, 1000)
        sc = _choice("scenario", scenario, SCENARIOS)
        pc = _number("pullup_collective_deg", pullup_collective_deg, -5.0, 5.0)
        ps = _integer("pullup_start_rev", pullup_start_rev, 0, 1000)
        gs = _number("gust_speed_m_s", gust_speed_m_s, -20.0, 20.0)
        gst = _integer("gust_start_rev", gust_start_rev, 0, 1000)
        gl = _number("gust_length_revs", gust_length_revs, 0.0, 100.0, lo_open=True)
        pg = _number("pilot_gain", pilot_gain, 0.0, 1.5)
        mes = None if max_episode_steps is None else _integer("max_episode_steps", max_episode_steps, 1, 10 ** 9)
        return cls(preset=preset_obj, speed_range_kmh=(lo, hi), masses_kg=masses, altitudes_m=alts, lock_model=lm,
                   action_mode=am, action_mapping=amap, log_decades=dec, control_interval_deg=ci, reward_weights=w,
                   episode_revs=er, scenario=sc, pullup_collective_deg=pc, pullup_start_rev=ps, gust_speed_m_s=gs,
                   gust_start_rev=gst, gust_length_revs=gl, pilot_gain=pg, max_episode_steps=mes)

    @property
    def n_sub(self) -> int:
        """RK4 steps of the simulator per env step."""
        return int(round(self.control_interval_deg / DEFAULT_DPSI_DEG))

    @property
    def steps_per_rev(self) -> int:
        """Env steps per rotor revolution."""
        return int(round(360.0 / self.control_interval_deg))

    @property
    def episode_steps(self) -> int:
        n = self.episode_revs * self.steps_per_rev
        return n if self.max_episode_steps is None else min(n, self.max_episode_steps)


# ---------------------------------------------------------------------------------------------------
# Per-process memo of simulator templates and trimmed states (cheap to rebuild; never pickled)
# ---------------------------------------------------------------------------------------------------

_TEMPLATES: dict[tuple, Simulator] = {}
_TRIMS: dict[tuple, tuple] = {}
_COND_PRESETS: dict[tuple, Preset] = {}
_PRESET_KEYS: dict[int, tuple[Preset, str]] = {}


def _preset_key(p: Preset) -> str:
    """Content hash of a preset (memoised by identity): equal presets share templates and trims."""
    hit = _PRESET_KEYS.get(id(p))
    if hit is None or hit[0] is not p:
        hit = (p, cache.cache_key(kind="env-preset", preset=p))
        _PRESET_KEYS[id(p)] = hit
    return hit[1]


def _template(cfg: EnvConfig) -> Simulator:
    """A simulator of the preset (built once per process and configuration): the packed parameters the
    kernel shares across rotors; the flight-dependent ones are re-packed per reset (:func:`_pack_flight`)."""
    key = (_preset_key(cfg.preset), cfg.lock_model)
    sim = _TEMPLATES.get(key)
    if sim is None:
        p = cfg.preset
        flight = FlightCondition.level(p, 0.5 * sum(cfg.speed_range_kmh) / 3.6)
        sim = Simulator(p, flight, lock_model=cfg.lock_model)
        _TEMPLATES[key] = sim
    return sim


def _cond_preset(p: Preset, mass_kg: float, altitude_m: float) -> Preset:
    key = (_preset_key(p), mass_kg, altitude_m)
    cp = _COND_PRESETS.get(key)
    if cp is None:
        h = p.helicopter
        cp = condition_preset(p, None if mass_kg == h.mass_kg else mass_kg,
                              None if altitude_m == h.altitude_m else altitude_m)
        _COND_PRESETS[key] = cp
    return cp


def _trim_point(cfg: EnvConfig, mass_kg: float, altitude_m: float, speed_kmh: float, load_only: bool = False
                ) -> tuple | None:
    """(y, act, t, controls (4,), jacobian (4, 4)) at a grid speed: the hinged trim's periodic state and
    controls (the episode starts with the locks open) and the sector trim's sensitivity (the pilot's J,
    rotor_env.sim.pilot: the representative SLES-on rotor). From the trim cache (the user folder, then the
    shipped grid); trimmed and stored on a miss, unless ``load_only`` (then None on a miss)."""
    key = (_preset_key(cfg.preset), cfg.lock_model, mass_kg, altitude_m, speed_kmh)
    hit = _TRIMS.get(key)
    if hit is not None:
        return hit
    cp = _cond_preset(cfg.preset, mass_kg, altitude_m)
    v = speed_kmh / 3.6
    if load_only:
        from ..sim.trim import TrimResult, trim_cache_key
        arrays = [cache.load(trim_cache_key(cp, v, law, lm)) for law, lm in (("hinged", None),
                                                                            ("sector", cfg.lock_model))]
        if any(a is None for a in arrays):
            return None
        hinged, sector = (TrimResult.from_arrays(a) for a in arrays)
        if not hinged.trim_converged:
            return None
    else:
        # the hinged trim does not depend on the lock model (C = 0: no lock moment in either model), and
        # the shipped grid holds it for the preset's model only
        hinged = trimmed_state(cp, v, "hinged", None)
        if not hinged.trim_converged:
            raise RuntimeError(f"no converged trimmed state of {cfg.preset.name} at {speed_kmh:g} km/h (mass "
                               f"{mass_kg:g} kg, altitude {altitude_m:g} m), needed for a reset in speed_range_kmh "
                               f"= {cfg.speed_range_kmh}: {hinged.message}")
        sector = trimmed_state(cp, v, "sector", cfg.lock_model)
    jac = sector.jacobian if sector.trim_converged and np.all(np.isfinite(sector.jacobian)) else hinged.jacobian
    hit = (np.array(hinged.state["y"], float), np.array(hinged.state["act"], float), float(hinged.state["t"]),
           hinged.control_vector.astype(float), np.array(jac, float))
    _TRIMS[key] = hit
    return hit


def _preload(cfg: EnvConfig) -> None:
    """Load every cached trimmed state the configured distribution can reach (a few ms per grid point,
    once per process), so that even the first reset of a fresh process only interpolates. Grid points
    missing from the cache are left to the reset that needs them (it trims and stores them)."""
    lo, hi = cfg.speed_range_kmh
    g = np.asarray(TRIM_GRID_SPEEDS_KMH)
    i0 = max(int(np.searchsorted(g, lo, side="right")) - 1, 0)
    i1 = min(int(np.searchsorted(g, hi, side="left")), g.size - 1)
    for m in cfg.masses_kg:
        for a in cfg.altitudes_m:
            for v in g[i0:i1 + 1]:
                _trim_point(cfg, m, a, float(v), load_only=True)


def _pack_flight(fl: np.ndarray, template: Simulator, speed_m_s: float, rho: float, a: float, x: np.ndarray,
                 gust_m_s: float = 0.0) -> None:
    """One rotor's flight record (rotor_env.sim.simulator.pack_flight, with the template's tip speed and gravity)."""
    pack_flight(fl, template.tip_speed_m_s, speed_m_s, rho, a, x, template.gravity, gust_up_m_s=gust_m_s)


# ---------------------------------------------------------------------------------------------------
# A batch of rotors
# ---------------------------------------------------------------------------------------------------


class RotorBatch:
    """State arrays and bookkeeping of ``n`` independent rotors of one configuration.

    Used by :class:`RotorSLESEnv` (n = 1) and :class:`rotor_env.envs.vector_env.RotorSLESVectorEnv`. Every
    per-rotor random draw uses the generator passed to :meth:`reset_one`, so a rotor's trajectory depends
    only on its own seed and actions.
    """

    def __init__(self, cfg: EnvConfig, n: int, parallel: bool | None = None) -> None:
        self.cfg = cfg
        self.n = n
        self.parallel = (n > 1) if parallel is None else bool(parallel)
        self._build()

    # --- construction (also after unpickling)
    def _build(self) -> None:
        cfg, n = self.cfg, self.n
        tpl = _template(cfg)
        self.tpl = tpl
        self.model = tpl.model                  # the shared kernel parameters (rotor_env.physics.kernel.RotorModel)
        self.actuator = tpl.actuator
        nb, ny, nel = tpl.n_blades, tpl.n_y, tpl.r_el_m.size
        self.nb = nb
        self.dt = tpl.dt
        self.omega = tpl.omega
        self.c_max = tpl.c_max
        h = cfg.preset.helicopter
        self.m_allow = h.root_moment_allow_Nm
        self.w_blades = blade_weight_N(tpl)
        R = tpl.radius_m
        self.tip_speed = tpl.omega * R
        chord = float(np.mean(cfg.preset.blade.chord_m))
        self.sigma = nb * chord / (math.pi * R)
        self.disk_area = math.pi * R * R
        self.obs_dim = K.OBS_PER_BLADE * nb + len(OBS_ROTOR_NAMES)
        self.rotor_off = K.OBS_PER_BLADE * nb
        if not hasattr(self, "Y"):
            self.Y = np.zeros((n, ny))
            self.ACT = np.zeros((n, nb, 2))
            self.T0 = np.zeros(n)
            self.NSUB = np.zeros(n, np.int64)
            self.FL = np.zeros((n, F.N))
            self.KB = np.zeros((n, 5, ny))
            self.CBW = np.zeros((n, 3, nb))
            self.ELB = np.zeros((n, nb, nel, EL.N))
            self.BLB = np.zeros((n, nb, BL.N))
            self.ROTB = np.zeros((n, ROT.N))
            self.ACC = np.zeros((n, K.acc_size(nb)))
            self.REV = np.zeros((n, ROT.N + 1))
            self.STATUS = np.zeros(n, np.int64)
            self.OBS = np.zeros((n, self.obs_dim), np.float32)
            self.CMD = np.zeros((n, nb))
            self.U_PREV = np.zeros((n, nb))           # previous normalised command (actuation term)
            self.X = np.zeros((n, 4))                 # controls θ_0.75, θ_1c, θ_1s, α_s, rad
            self.JINV = np.zeros((n, 4, 4))
            self.JAC = np.zeros((n, 4, 4))
            self.TARGET = np.zeros((n, 4))
            self.TOL = np.ones((n, 4))
            self.COND = np.zeros((n, 6))              # speed m/s, mass kg, altitude m, rho, a, weight N
            self.STEP = np.zeros(n, np.int64)         # env steps in the episode
            self.PILOT_COST = np.zeros(n)
            self.RESID = np.zeros((n, 4))
            self.PILOT_EFFORT = np.zeros(n)
            self.GUST = np.zeros(n)
        self.WORK = np.zeros((n, *work_shape(nb, nel)))
        # the kernel's grouped views of the arrays above (the same memory; rebuilt after unpickling)
        self.state = K.BatchState(self.Y, self.ACT, self.T0, self.NSUB, self.CMD, self.FL, self.STATUS)
        self.scratch = K.BatchScratch(self.KB, self.CBW, self.WORK)
        self.outputs = K.BatchOutputs(self.ELB, self.BLB, self.ROTB, self.ACC, self.REV, self.OBS)
        # observation parameters: scales and the stations' element pairs, weights and airfoils
        op = np.zeros(K.OP_N + 3 * len(STATIONS_R_OVER_R))
        op[K.OP_M_ALLOW_INV] = 1.0 / self.m_allow
        op[K.OP_C_MAX_INV] = 1.0 / max(self.c_max, 1e-9)
        op[K.OP_MARGIN_INV] = 1.0 / MARGIN_SCALE_RAD
        op[K.OP_BETA_INV] = 1.0 / BETA_SCALE_RAD
        op[K.OP_OMEGA] = tpl.omega
        op[K.OP_HUB_INV] = 1.0 / (nb * self.m_allow)
        op[K.OP_BOUND] = OBS_BOUND
        op[K.OP_N_STATIONS] = len(STATIONS_R_OVER_R)
        x = tpl.r_el_m / R
        for s, r in enumerate(STATIONS_R_OVER_R):
            i = int(np.clip(np.searchsorted(x, r) - 1, 0, x.size - 2))
            op[K.OP_N + 3 * s] = i
            op[K.OP_N + 3 * s + 1] = (r - x[i]) / (x[i + 1] - x[i])
            op[K.OP_N + 3 * s + 2] = tpl.station_airfoil_index(r)
        self.OP = op
        self._all = np.ones(n, np.bool_)
        self._advance = K.advance_batch if self.parallel else K.advance_serial
        w = cfg.reward_weights
        self.w_stall, self.w_exceed = float(w["stall"]), float(w["exceedance"])
        self.w_pilot, self.w_act = float(w["pilot"]), float(w["actuation"])
        _preload(cfg)
        # load the jitted kernels now (numba's on-disk cache), not in the first reset or step: a no-op call
        none = np.zeros(n, np.bool_)
        self._prime(none)
        self._step_kernel(none)

    def __getstate__(self) -> dict:
        d = self.__dict__.copy()
        for k in ("tpl", "model", "actuator", "_advance", "WORK", "state", "scratch", "outputs"):
            d.pop(k, None)
        return d

    def __setstate__(self, d: dict) -> None:
        self.__dict__.update(d)
        self._build()

    # --- flight condition and controls
    def _repack(self, i: int) -> None:
        c = self.COND[i]
        _pack_flight(self.FL[i], self.tpl, c[0], c[3], c[4], self.X[i], self.GUST[i])

    def _prime(self, mask: np.ndarray) -> None:
        K.prime_batch(mask, self.dt, self.state, self.scratch, self.outputs, self.model, self.OP)

    def _step_kernel(self, active: np.ndarray) -> None:
        # one env step of the rotors with active[i] (rotor_env.envs.kernel.advance_batch / advance_serial)
        self._advance(active, self.dt, self.cfg.n_sub, self.state, self.scratch, self.outputs, self.model,
                      self.actuator, self.OP, 1.0 / self.m_allow)

    def _rotor_obs(self, idx: np.ndarray | slice) -> None:
        o = self.rotor_off + 2
        c = self.COND[idx]
        x = self.X[idx]
        obs = self.OBS[idx]
        obs[..., o] = c[..., 0] * np.cos(x[..., 3]) / self.tip_speed
        obs[..., o + 1] = c[..., 5] / (c[..., 3] * self.disk_area * self.tip_speed ** 2 * self.sigma) / CW_SIGMA_SCALE
        obs[..., o + 2] = c[..., 3] / RHO_SL
        obs[..., o + 3] = x[..., 3] / CONTROL_SCALE_RAD
        obs[..., o + 4] = x[..., 0] / CONTROL_SCALE_RAD
        obs[..., o + 5] = x[..., 1] / CONTROL_SCALE_RAD
        obs[..., o + 6] = x[..., 2] / CONTROL_SCALE_RAD
        obs[..., o + 7] = 1.0 - self.STEP[idx] / self.cfg.episode_steps
        np.clip(obs, -OBS_BOUND, OBS_BOUND, out=obs)
        self.OBS[idx] = obs

    def reset_one(self, i: int, rng: np.random.Generator, options: Mapping[str, Any] | None = None
                  ) -> dict[str, Any]:
        """Draw rotor ``i``'s flight condition with ``rng`` and start it from the trimmed periodic state.

        ``options`` may pin ``speed_kmh``, ``mass_kg`` (one of ``masses_kg``) or ``altitude_m`` (one of
        ``altitudes_m``). Returns the reset info.
        """
        cfg = self.cfg
        lo, hi = cfg.speed_range_kmh
        v_kmh = float(rng.uniform(lo, hi))
        mass = cfg.masses_kg[int(rng.integers(len(cfg.masses_kg)))]
        alt = cfg.altitudes_m[int(rng.integers(len(cfg.altitudes_m)))]
        if options:
            bad = sorted(set(options) - {"speed_kmh", "mass_kg", "altitude_m"})
            if bad:
                raise ValueError(f"reset options: unknown key(s) {bad}; allowed: "
                                 "['altitude_m', 'mass_kg', 'speed_kmh']")
            if "speed_kmh" in options:
                v_kmh = _number("options['speed_kmh']", options["speed_kmh"], TRIM_GRID_SPEEDS_KMH[0],
                                TRIM_GRID_SPEEDS_KMH[-1])
            if "mass_kg" in options:
                mass = _choice("options['mass_kg']", float(options["mass_kg"]), cfg.masses_kg)
            if "altitude_m" in options:
                alt = _choice("options['altitude_m']", float(options["altitude_m"]), cfg.altitudes_m)
        grid = TRIM_GRID_SPEEDS_KMH
        j = int(np.clip(np.searchsorted(grid, v_kmh, side="right") - 1, 0, len(grid) - 2))
        g0, g1 = grid[j], grid[j + 1]
        f = (v_kmh - g0) / (g1 - g0)
        y0, act0, t0, x0, j0 = _trim_point(cfg, mass, alt, g0)
        if f > 0.0:
            y1, act1, t1, x1, j1 = _trim_point(cfg, mass, alt, g1)
            period = 2.0 * math.pi / self.omega
            if abs(((t1 - t0) / period) - round((t1 - t0) / period)) > 1e-6:
                f = float(round(f))       # different azimuth phases: take the nearer state, never a blend
            y = (1.0 - f) * y0 + f * y1
            act = (1.0 - f) * act0 + f * act1
            x = (1.0 - f) * x0 + f * x1
            jac = (1.0 - f) * j0 + f * j1
        else:
            y, act, x, jac = y0, act0, x0, j0
        rho, a, _ = isa(alt)
        cp = _cond_preset(cfg.preset, mass, alt)
        tg = trim_targets(cp, v_kmh / 3.6)
        self.Y[i] = y
        self.ACT[i] = act
        self.T0[i] = t0
        self.NSUB[i] = 0
        self.X[i] = x
        self.JAC[i] = jac
        self.JINV[i] = np.linalg.inv(jac)
        self.TARGET[i] = tg.vector()
        # the pilot term's scales (docs/environment.md): 10 % of the weight for the forces, the moment of
        # all blades at M_allow for the hub moments
        self.TOL[i] = (0.1 * tg.weight_N, 0.1 * tg.weight_N, self.nb * self.m_allow, self.nb * self.m_allow)
        self.COND[i] = (v_kmh / 3.6, mass, alt, rho, a, tg.vertical_N)
        self.STEP[i] = 0
        self.REV[i] = 0.0
        self.PILOT_COST[i] = 0.0
        self.RESID[i] = 0.0
        self.PILOT_EFFORT[i] = 0.0
        self.GUST[i] = 0.0
        self.U_PREV[i] = self.ACT[i, :, 1] / max(self.c_max, 1e-9)
        self.STATUS[i] = 0
        self._repack(i)
        m = np.zeros(self.n, np.bool_)
        m[i] = True
        self._prime(m)
        self._rotor_obs(slice(i, i + 1))
        return {"speed_kmh": v_kmh, "mass_kg": mass, "altitude_m": alt,
                "controls_deg": np.degrees(x).tolist()}

    # --- actions
    def command(self, u: np.ndarray) -> np.ndarray:
        """Normalised commands u ∈ [0, 1] (n, n_b) → stiffness N·m/rad, by the configured mapping."""
        if self.cfg.action_mode == "continuous" and self.cfg.action_mapping == "log":
            d = self.cfg.log_decades
            return self.c_max * (np.power(10.0, d * u) - 1.0) / (10.0 ** d - 1.0)
        return self.c_max * u

    # --- one step of the active rotors
    def step(self, u: np.ndarray, active: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
        """Advance the rotors by one control interval with normalised commands ``u`` (n, n_b) in [0, 1].

        Returns (reward, terminated, truncated) arrays; per-rotor details stay in the arrays (:meth:`info`).
        """
        cfg = self.cfg
        act_mask = self._all if active is None else active
        self.CMD[:] = self.command(u)
        if cfg.scenario != "level":
            self._scenario_events(act_mask)
        self._step_kernel(act_mask)
        self.STEP += act_mask
        diverged = self.STATUS != 0
        # the pilot, once per revolution (every rotor's revolution ends on the same step of its episode)
        spr = cfg.steps_per_rev
        rev_end = act_mask & (self.STEP % spr == 0) & ~diverged
        if cfg.pilot_gain > 0.0 and rev_end.any():
            for i in np.flatnonzero(rev_end):
                self._pilot(i)
            self._prime(rev_end)
        elif rev_end.any():
            for i in np.flatnonzero(rev_end):
                self._measure(i)
        self._rotor_obs(slice(None))
        acc = self.ACC
        stall = acc[:, K.ACC_STALL]
        exceed = np.maximum(acc[:, K.ACC_PEAK0:] - 1.0, 0.0).sum(axis=1)
        act_amount = np.abs(u - self.U_PREV).sum(axis=1)
        self.U_PREV[act_mask] = u[act_mask]
        reward = -(self.w_stall * stall + self.w_exceed * exceed + self.w_pilot * self.PILOT_COST
                   + self.w_act * act_amount)
        bad = ~np.isfinite(reward)
        if bad.any():
            reward[bad] = 0.0
            diverged = diverged | bad
            self.STATUS[bad & (self.STATUS == 0)] = 1
        self._last = (stall, exceed, act_amount)
        truncated = (self.STEP >= cfg.episode_steps) & ~diverged
        return reward, diverged, truncated

    def _measure(self, i: int) -> np.ndarray:
        rev = self.REV[i]
        mean = rev[:ROT.N] / max(rev[ROT.N], 1.0)
        r = wind_axis_loads(mean, self.X[i, 3], self.w_blades)[:4] - self.TARGET[i]
        self.RESID[i] = r
        self.PILOT_COST[i] = float(np.sum(np.abs(r) / self.TOL[i]))
        rev[:] = 0.0
        return r

    def _pilot(self, i: int) -> None:
        # the pilot's update rule (rotor_env.sim.pilot.control_update) on this rotor's arrays
        self.X[i], dx = control_update(self.X[i], self._measure(i), self.JINV[i], self.cfg.pilot_gain,
                                       DEFAULT_MAX_STEP_RAD)
        self.PILOT_EFFORT[i] = float(np.sum(np.abs(dx)))
        self._repack(i)

    def _scenario_events(self, act_mask: np.ndarray) -> None:
        cfg, spr = self.cfg, self.cfg.steps_per_rev
        changed = np.zeros(self.n, np.bool_)
        if cfg.scenario == "pullup":
            hit = act_mask & (self.STEP == cfg.pullup_start_rev * spr)
            for i in np.flatnonzero(hit):
                # seed 001's collective pull-up: the collective steps at once; the pilot's vertical-force
                # target rises by what that step gives at trim (J's first column), so it is held, not undone
                step = math.radians(cfg.pullup_collective_deg)
                self.X[i, 0] += step
                self.TARGET[i] += self.JAC[i][:, 0] * step * np.array([1.0, 0.0, 0.0, 0.0])
                self._repack(i)
                changed[i] = True
        else:  # gust: a 1 − cos vertical gust, held over each env step
            t_s = cfg.gust_start_rev * spr
            length = cfg.gust_length_revs * spr
            k = self.STEP - t_s
            inside = act_mask & (k >= 0) & (k <= length)
            for i in np.flatnonzero(inside | (act_mask & (self.GUST != 0.0))):
                kk = float(k[i]) + 0.5
                g = 0.5 * cfg.gust_speed_m_s * (1.0 - math.cos(2.0 * math.pi * kk / length)) if 0 <= kk <= length \
                    else 0.0
                if g != self.GUST[i]:
                    self.GUST[i] = g
                    self._repack(i)
                    changed[i] = True
        if changed.any():
            self._prime(changed)

    def info(self, i: int) -> dict[str, Any]:
        """The step info of rotor ``i`` (Python floats)."""
        stall, exceed, act_amount = self._last
        acc = self.ACC[i]
        d = {
            "reward_stall": -self.w_stall * float(stall[i]),
            "reward_exceedance": -self.w_exceed * float(exceed[i]),
            "reward_pilot": -self.w_pilot * float(self.PILOT_COST[i]),
            "reward_actuation": -self.w_act * float(act_amount[i]),
            "stall_area_fraction": float(acc[K.ACC_STALL]),
            "stall_area_fraction_total": float(acc[K.ACC_STALL_TOTAL]),
            "negative_stall_area_fraction": float(acc[K.ACC_STALL_NEG]),
            "reverse_flow_area_fraction": float(acc[K.ACC_REVERSE]),
            "root_moment_exceedance": float(exceed[i]),
            "peak_root_moment_ratio": float(acc[K.ACC_PEAK0:].max()),
            "pilot_residual": float(self.PILOT_COST[i]),
            "pilot_effort_rad": float(self.PILOT_EFFORT[i]),
            "actuation": float(act_amount[i]),
            "revolution": float(self.STEP[i] / self.cfg.steps_per_rev),
        }
        if self.STATUS[i] != 0:
            d["termination_reason"] = ("the rotor state became non-finite" if self.STATUS[i] == 1 else
                                       "a blade tip deflection exceeded 0.5 R") + " (SimulationDiverged)"
        return d

    def detail(self, i: int) -> dict[str, Any]:
        """Per-blade values of rotor ``i`` at the end of the step, for evaluation and plots (seed 000
        figs. 8-15): blade azimuths, α at r/R 0.91 and 0.98, root flap moment, roll moment per blade,
        actual lock stiffness, and the hub roll moment. Arrays of shape (n_blades,), SI except the degrees."""
        el, bl, op = self.ELB[i], self.BLB[i], self.OP
        d: dict[str, Any] = {"blade_azimuth_deg": np.degrees(bl[:, BL.PSI])}
        for s, r in enumerate(STATIONS_R_OVER_R):
            if r in (0.91, 0.98):
                j, w = int(op[K.OP_N + 3 * s]), op[K.OP_N + 3 * s + 1]
                d[f"alpha_deg_{r:.2f}"] = np.degrees((1.0 - w) * el[:, j, EL.ALPHA] + w * el[:, j + 1, EL.ALPHA])
        d["root_moment_Nm"] = bl[:, BL.M_ROOT].copy()
        d["roll_moment_per_blade_Nm"] = bl[:, BL.ROLL].copy()
        d["lock_stiffness_Nm_per_rad"] = bl[:, BL.C_B].copy()
        d["hub_roll_moment_Nm"] = float(self.ROTB[i, ROT.ROLL])
        return d


# ---------------------------------------------------------------------------------------------------
# The single environment
# ---------------------------------------------------------------------------------------------------


def validate_action(action: Any, mode: str, nb: int, batch: int | None = None) -> np.ndarray:
    """Checked, clipped normalised command u ∈ [0, 1] from an action ((n_b,) or (batch, n_b))."""
    shape = (nb,) if batch is None else (batch, nb)
    try:
        a = np.asarray(action, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"action = {action!r} must be an array of shape {shape} of numbers") from None
    if a.shape != shape:
        if batch is None and a.size == nb and a.ndim <= 1:
            a = a.reshape(nb)
        else:
            raise ValueError(f"action has shape {a.shape}: it must have shape {shape} (one entry per blade)")
    if not np.all(np.isfinite(a)):
        raise ValueError("action contains NaN or infinity: every entry must be a finite number")
    if mode == "binary":
        if not np.all((a == 0.0) | (a == 1.0)):
            raise ValueError("action must be 0 (lock open) or 1 (locked) per blade in the 'binary' action_mode")
        return a
    # continuous: out-of-bounds values are clipped to [-1, 1] (documented), then mapped to [0, 1]
    return 0.5 * (np.clip(a, -1.0, 1.0) + 1.0)


class RotorSLESEnv(gym.Env):
    """## Description

    A helicopter main rotor in high-speed level flight (seed 000: an Mi-8-type helicopter with five
    Mi-38-type elastic blades at 300–400 km/h) suffers retreating-blade stall. Each blade's flapping
    hinge carries a controllable hydraulic lock (SLES): a spring whose stiffness C can go from 0 (free
    hinge) to C_max (hinge locked). Locking the retreating blades lets the pilot's cyclic offload them
    and shrinks the stall zone, at the price of root bending moment. The agent chooses every blade's lock
    stiffness once per control interval (10° of azimuth by default) while a per-revolution autopilot
    (rotor_env.sim.pilot) holds the helicopter's force and moment balance, so no policy wins by unloading
    the rotor. The physics is the project's aeroelastic rotor model (rotor_env.sim.simulator: elastic flap,
    lag and torsion, blade-element aerodynamics with airfoil tables and stall, Drees inflow), advanced
    by jitted RK4 steps of 5°.

    ## Action Space

    ``action_mode='continuous'`` (default): ``Box(-1, 1, (N_b,), float32)``, one entry per blade in
    blade order. Entry a_b maps to the commanded stiffness C_b = C_max·(a_b + 1)/2 (``action_mapping=
    'linear'``) or C_b = C_max·(10^(d·u) − 1)/(10^d − 1), u = (a_b + 1)/2, d = ``log_decades``
    (``'log'``: equal action steps are equal stiffness ratios over the top d decades, still exactly 0 at
    a = −1 and C_max at a = +1). Values outside [−1, 1] are clipped to it (Gymnasium practice, like
    ``ClipAction``). ``action_mode='binary'``: ``MultiBinary(N_b)``, 0 = open (C = 0), 1 = locked
    (C = C_max), as the real valve works. The command passes the lock actuator (rate limit, lag: the
    preset's lock data) before it reaches the blade. NaN or infinite entries, a wrong shape, or binary
    entries other than 0/1 raise ``ValueError``.

    ## Observation Space

    ``Box(-10, 10, (9·N_b + 10,), float32)``, every entry order one and clipped to ±10. Blade by blade
    first (blade b occupies ``obs[b*obs_per_blade:(b+1)*obs_per_blade]``, the same layout for every
    blade so a policy can share weights across blades), then the rotor part (``obs[-obs_rotor_width:]``).
    All values at the END of the step.

    | index (per blade b) | name | meaning | scale |
    |---|---|---|---|
    | 0 | sin_psi | sin ψ_b, blade azimuth from the tail, direction of rotation | 1 |
    | 1 | cos_psi | cos ψ_b | 1 |
    | 2 | margin_075 | stall margin α_crit(M) − α at r/R = 0.75 | / 10° |
    | 3 | margin_091 | stall margin at r/R = 0.91 (seed 000's high-lift section) | / 10° |
    | 4 | margin_098 | stall margin at r/R = 0.98 (tip section) | / 10° |
    | 5 | flap_angle | flap angle at the hinge β (positive up) | / 0.1 rad |
    | 6 | flap_rate | dβ/dψ = β̇/Ω (dynamic flap coordinates) | / 0.1 rad |
    | 7 | root_moment | flapwise root (lock) moment M_root / M_allow (signed) | 1 |
    | 8 | lock_stiffness | actual lock stiffness C_b / C_max (after the actuator) | 1 |

    | index (rotor, from 9·N_b) | name | meaning | scale |
    |---|---|---|---|
    | +0 | hub_roll | hub roll moment (rotor_env.physics.loads sign convention) | / (N_b·M_allow) |
    | +1 | hub_pitch | hub pitch moment, positive nose-up | / (N_b·M_allow) |
    | +2 | advance_ratio | μ = V cos α_s / ΩR | 1 |
    | +3 | weight_coefficient | C_W/σ = W / (ρ A (ΩR)² σ) | / 0.1 |
    | +4 | density_ratio | ρ / 1.225 kg/m³ | 1 |
    | +5 | shaft_pitch | α_s (pilot), positive nose-up | / 10° |
    | +6 | collective | θ_0.75 (pilot) | / 10° |
    | +7 | cyclic_lateral | θ_1c (pilot) | / 10° |
    | +8 | cyclic_longitudinal | θ_1s (pilot) | / 10° |
    | +9 | time_left | remaining fraction of the episode (finite horizon) | 1 |

    Attributes ``obs_per_blade`` (9), ``obs_rotor_width`` (10), ``n_blades``, ``obs_names`` expose it.

    ## Rewards

    Per step r = −w_stall·s − w_exceedance·E − w_pilot·P − w_actuation·A with

    * s: ``stall_area_fraction`` over the step (rotor_env.physics.loads, the simulator's one metric: retreating
      side, U_T > 0.1 ΩR, α > α_crit(M), area-weighted over the annulus; mean of the step's samples);
    * E = Σ_b max(0, |M_root,b|/M_allow − 1), |M_root,b| the peak over the step's samples;
    * P: the trim residual of the last completed revolution, Σ_i |r_i|/s_i over the pilot's four targets,
      s = (0.1·W, 0.1·W, N_b·M_allow, N_b·M_allow) for vertical force, propulsive force, hub roll and
      pitch moment (0 during the first revolution);
    * A = Σ_b |u_b − u_b,prev|, u = (a + 1)/2 ∈ [0, 1] (lock switching; off by default).

    Default weights (frozen with v0): stall 10, exceedance 100, pilot 1, actuation 0. docs/environment.md
    shows the scales and why exceeding M_allow never pays for itself with these weights. ``info`` carries
    every term and ``stall_area_fraction_total``, ``negative_stall_area_fraction``,
    ``reverse_flow_area_fraction``, ``root_moment_exceedance``, ``peak_root_moment_ratio``,
    ``pilot_residual``, ``pilot_effort_rad``, ``actuation``, ``revolution``. The single env's ``info`` also
    carries, at the end of the step and per blade (arrays of shape (N_b,)): ``blade_azimuth_deg``,
    ``alpha_deg_0.91``, ``alpha_deg_0.98``, ``root_moment_Nm``, ``roll_moment_per_blade_Nm``,
    ``lock_stiffness_Nm_per_rad``, and the scalar ``hub_roll_moment_Nm`` (what eval.py plots).

    ## Starting State

    ``reset`` draws the speed uniformly from ``speed_range_kmh``, the mass from ``masses_kg`` and the
    altitude from ``altitudes_m`` with the env's ``np_random``, and starts from the trimmed periodic
    state of the hinged rotor (locks open), interpolated linearly between the two neighbouring speeds of
    the trimmed-state grid (TRIM_GRID_SPEEDS_KMH, 10 km/h apart; shipped with the package or cached on
    disk, rotor_env.sim.trim.trimmed_state), with the pilot's sensitivity matrix from the sector-law trim.
    ``options`` may pin ``speed_kmh``, ``mass_kg``, ``altitude_m``.

    ## Episode End

    Truncation after ``episode_revs`` revolutions (or ``max_episode_steps``). Termination only on
    physical divergence (non-finite state or a tip deflection beyond 0.5 R: the simulator's
    ``SimulationDiverged``), with ``info['termination_reason']``.

    ## Arguments

    ``gymnasium.make("rotor_env:RotorSLES-v0", **kwargs)``; every argument is validated and a bad one
    raises ``rotor_env.config.ConfigError`` naming it and its allowed range:

    * ``preset`` (str | Preset, 'mi8_v1'); ``lock_model`` ('spring' | 'hydraulic', default the preset's);
    * ``speed_range_kmh`` ((300, 360): the preset mass does not trim above 360 km/h in this model; within
      the grid 250–420); ``masses_kg``, ``altitudes_m``
      (sequences of choices; default the preset's mass and altitude);
    * ``action_mode`` ('continuous' | 'binary'), ``action_mapping`` ('linear' | 'log'), ``log_decades`` (3);
    * ``control_interval_deg`` (10: a multiple of 5 that divides 360);
    * ``reward_weights`` (a mapping with any of 'stall', 'exceedance', 'pilot', 'actuation');
    * ``episode_revs`` (20); ``max_episode_steps`` (None);
    * ``scenario``: 'level'; 'pullup' (seed 001's collective pull-up: at revolution ``pullup_start_rev``
      (2) the collective steps by ``pullup_collective_deg`` (1°) and the pilot's vertical-force target
      rises by what that step gives); 'gust' (a 1 − cos vertical gust of ``gust_speed_m_s`` (5 m/s, up)
      from revolution ``gust_start_rev`` (2) over ``gust_length_revs`` (1));
    * ``pilot_gain`` (0.5, rotor_env.sim.pilot.DEFAULT_GAIN; 0 holds the trimmed controls);
    * ``render_mode`` (None | 'rgb_array': a disk map, rotor_env.envs.render).

    ## Version History

    * v0: initial version (this project): reward weights stall 10, exceedance 100, pilot 1,
      actuation 0; observation layout as above.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, preset: str | Preset = "mi8_v1", *, render_mode: str | None = None, **kwargs: Any) -> None:
        self.cfg = EnvConfig.make(preset, **kwargs)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError(f"render_mode = {render_mode!r} is not allowed: None or 'rgb_array'")
        self.render_mode = render_mode
        self._b = RotorBatch(self.cfg, 1, parallel=False)
        nb = self._b.nb
        self.n_blades = nb
        self.obs_per_blade = K.OBS_PER_BLADE
        self.obs_rotor_width = len(OBS_ROTOR_NAMES)
        self.obs_names = tuple(f"blade{b}.{n}" for b in range(nb) for n in OBS_BLADE_NAMES) + OBS_ROTOR_NAMES
        if self.cfg.action_mode == "continuous":
            self.action_space = spaces.Box(-1.0, 1.0, (nb,), np.float32)
        else:
            self.action_space = spaces.MultiBinary(nb)
        self.observation_space = spaces.Box(-OBS_BOUND, OBS_BOUND, (self._b.obs_dim,), np.float32)
        self._needs_reset = True
        self._u = np.zeros((1, nb))
        self._renderer = None

    # Gymnasium API
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        info = self._b.reset_one(0, self.np_random, options)
        self._needs_reset = False
        if self.render_mode == "rgb_array":
            from .render import DiskRenderer
            if self._renderer is None:
                self._renderer = DiskRenderer(self._b)
            self._renderer.clear()
            self._renderer.record(self._b, 0)
        return self._b.OBS[0].copy(), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self._needs_reset:
            raise RuntimeError("call reset() before step() (and after an episode ends)")
        self._u[0] = validate_action(action, self.cfg.action_mode, self.n_blades)
        rew, term, trunc = self._b.step(self._u)
        info = self._b.info(0)
        info.update(self._b.detail(0))
        terminated, truncated = bool(term[0]), bool(trunc[0])
        if terminated or truncated:
            self._needs_reset = True
        if self._renderer is not None:
            self._renderer.record(self._b, 0)
        return self._b.OBS[0].copy(), float(rew[0]), terminated, truncated, info

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        from .render import DiskRenderer
        if self._renderer is None:
            self._renderer = DiskRenderer(self._b)
            self._renderer.record(self._b, 0)
        return self._renderer.frame(self._b, 0)

    # pickling: the arrays and the generator travel; the simulator template is rebuilt (memoised per process)
    def __getstate__(self) -> dict:
        d = self.__dict__.copy()
        d["_renderer"] = None
        return d

    def __setstate__(self, d: dict) -> None:
        self.__dict__.update(d)

    @property
    def flight_condition(self) -> dict[str, float]:
        """The current episode's condition: speed km/h, mass kg, altitude m."""
        c = self._b.COND[0]
        return {"speed_kmh": float(c[0] * 3.6), "mass_kg": float(c[1]), "altitude_m": float(c[2])}

    @property
    def controls_rad(self) -> np.ndarray:
        """The pilot's current controls (θ_0.75, θ_1c, θ_1s, α_s), rad."""
        return self._b.X[0].copy()

    @property
    def trim_residuals(self) -> dict[str, float]:
        """The last completed revolution's trim residuals (N, N, N·m, N·m)."""
        return dict(zip(RESIDUAL_NAMES, map(float, self._b.RESID[0]), strict=True))
