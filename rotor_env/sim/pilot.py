"""The per-revolution pilot: holds the four trim targets while a simulation runs (trim issue, item 4).

Every lock schedule, learned ones included, is flown by this pilot, so no policy can win by unloading the
rotor (physics.md, "Trim"). Once per revolution it averages the hub loads of the revolution just flown,
turns them into the trim residuals r_k (rotor_env.sim.trim.wind_axis_loads: vertical and propulsive force in
wind axes, hub roll and pitch moments) and moves the controls x = (θ_0.75, θ_1c, θ_1s, α_s) by

    x_{k+1} = x_k − clip(g · J⁻¹ · r_k, ±Δx_max)                       (integral action only)

with J the sensitivity matrix of a trimmed rotor (rotor_env.sim.trim.TrimResult.jacobian).

Gains (measured, docs/trim.md; tests/test_pilot.py):

* ``gain`` g = 0.5 (:data:`DEFAULT_GAIN`). With a perfect J the quasi-static loop error contracts by
  (1 − g) per revolution: g = 1 would be dead-beat, but the measured revolution lags the control change
  (the flap and inflow transients take about a revolution, rotor_env.sim.trim), and when the rotor's true
  sensitivity S differs from J the error map is I − g·S·J⁻¹, stable while every eigenvalue of S·J⁻¹
  lies inside (0, 2/g). A rigid-blade prototype found locks stiffer than 2e6 N·m/rad double S, which
  leaves g = 1 on the stability edge; g = 0.5 keeps a margin for a factor of up to 4 (and the lag).
* No proportional term: the measurement is a revolution old, so a proportional term only adds phase lag
  (the prototype found it made the loop worse).
* ``max_step_rad`` Δx_max = 1° per revolution per control (:data:`DEFAULT_MAX_STEP_RAD`): an authority rate
  of the order of a pilot's or an autopilot's, and a guard against a step that lands in deep stall.
* J: by default the Jacobian of the rotor trimmed WITH the law that will be flown (for the sector law, the
  sector trim; for an arbitrary learned schedule, the sector trim is the representative "SLES on" rotor).

The shaft pitch α_s is the fourth control: it stands for the fuselage attitude, which settles
quasi-statically in a real helicopter as the pilot holds the force balance.

The pilot changes the controls of the running simulator in place (rotor_env.sim.trim.set_controls).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..config import ConfigError, check_integer, check_number
from ..physics.loads import ROT
from ..physics.locks import sector_law_params, sector_law_stiffness
from .simulator import SimResult, Simulator
from .trim import (
    CONTROL_LIMIT_RAD,
    RESIDUAL_NAMES,
    TrimTargets,
    TrimTolerances,
    blade_weight_N,
    default_tolerances,
    get_controls,
    set_controls,
    wind_axis_loads,
)

__all__ = ["Pilot", "DEFAULT_GAIN", "DEFAULT_MAX_STEP_RAD", "sector_command", "loop_spectral_radius"]

DEFAULT_GAIN = 0.5
DEFAULT_MAX_STEP_RAD = math.radians(1.0)


def loop_spectral_radius(true_jacobian: np.ndarray, pilot_jacobian: np.ndarray, gain: float = DEFAULT_GAIN
                         ) -> float:
    """Spectral radius of the quasi-static error map I − g·S·J⁻¹ (< 1: the loop converges, ignoring the
    one-revolution lag); S the rotor's true sensitivity, J the pilot's."""
    m = np.eye(4) - gain * np.asarray(true_jacobian) @ np.linalg.inv(np.asarray(pilot_jacobian))
    return float(np.max(np.abs(np.linalg.eigvals(m))))


def control_update(x: np.ndarray, residual: np.ndarray, jinv: np.ndarray, gain: float,
                   max_step_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """One per-revolution pilot update: dx = clip(−gain·J⁻¹·r, ±max_step_rad), x_new = x + dx kept within
    the control box ±CONTROL_LIMIT_RAD. Returns (x_new, dx). Used by :class:`Pilot` and by the
    environment's batched rotors (rotor_env.envs.rotor_sles)."""
    dx = np.clip(-gain * (jinv @ residual), -max_step_rad, max_step_rad)
    return np.clip(x + dx, -CONTROL_LIMIT_RAD, CONTROL_LIMIT_RAD), dx


class Pilot:
    """Integral, once-per-revolution trim pilot flying a :class:`Simulator` (see the module docstring).

    Args:
        sim: the simulator (its controls are changed in place).
        targets: the four targets (rotor_env.sim.trim.trim_targets); :meth:`set_targets` changes them.
        jacobian: (4, 4) sensitivity ∂(vertical N, propulsive N, roll N·m, pitch N·m)/∂(θ_0.75, θ_1c, θ_1s,
            α_s) per rad, e.g. ``TrimResult.jacobian``.
        gain: integral gain g in (0, 1.5].
        max_step_rad: largest change of any control per revolution, rad (> 0).
        tolerances: for :attr:`within_tolerance` (default rotor_env.sim.trim.default_tolerances).
    """

    def __init__(self, sim: Simulator, targets: TrimTargets, jacobian: np.ndarray, *, gain: float = DEFAULT_GAIN,
                 max_step_rad: float = DEFAULT_MAX_STEP_RAD, tolerances: TrimTolerances | None = None) -> None:
        if not isinstance(sim, Simulator):
            raise ConfigError(f"sim must be a rotor_env.sim.simulator.Simulator, got {type(sim).__name__}")
        check_number("gain", gain, 0.0, 1.5, lo_open=True)
        check_number("max_step_rad", max_step_rad, 0.0, math.inf, lo_open=True, unit="rad")
        jac = np.asarray(jacobian, float)
        if jac.shape != (4, 4) or not np.all(np.isfinite(jac)):
            raise ConfigError(f"jacobian must be a finite (4, 4) array, got shape {jac.shape}")
        cond = np.linalg.cond(jac)
        if not cond < 1e12:
            raise ConfigError(f"jacobian is singular (condition number {cond:.3g}): trim the rotor first")
        self.sim = sim
        self.jacobian = jac
        self._jinv = np.linalg.inv(jac)
        self.gain = float(gain)
        self.max_step_rad = float(max_step_rad)
        self.targets = targets
        self.tolerances = default_tolerances(targets) if tolerances is None else tolerances
        self._w_b = blade_weight_N(sim)
        self._acc = np.zeros(ROT.N)
        self._n = 0
        self.n_updates = 0
        self.last_residual: np.ndarray | None = None
        #: one row per revolution: (controls before the update (4,), residual of that revolution (4,))
        self.history: list[tuple[np.ndarray, np.ndarray]] = []

    # ------------------------------------------------------------------------------------------------
    def set_targets(self, targets: TrimTargets) -> None:
        """New targets (e.g. a step in the collective demand: a new vertical-force target)."""
        self.targets = targets

    @property
    def controls(self) -> np.ndarray:
        return get_controls(self.sim)

    @property
    def within_tolerance(self) -> bool:
        """True when the last revolution's residuals all lie inside the tolerances."""
        return self.last_residual is not None and bool(np.all(np.abs(self.last_residual) <= self.tolerances.vector()))

    def residual_dict(self) -> dict[str, float] | None:
        if self.last_residual is None:
            return None
        return dict(zip(RESIDUAL_NAMES, map(float, self.last_residual), strict=True))

    # ------------------------------------------------------------------------------------------------
    def observe(self, res: SimResult) -> bool:
        """Take the rotor outputs of the steps just simulated (``SimResult`` of ``sim.step``/``sim.run``,
        recorded); at each full revolution update the controls. Returns True if an update happened."""
        n_rev = self.sim.steps_per_rev
        updated = False
        rows = res.rotor
        i = 0
        while i < rows.shape[0]:
            take = min(n_rev - self._n, rows.shape[0] - i)
            self._acc += rows[i:i + take].sum(axis=0)
            self._n += take
            i += take
            if self._n == n_rev:
                self._update(self._acc / n_rev)
                self._acc[:] = 0.0
                self._n = 0
                updated = True
        return updated

    def _update(self, rotor_mean: np.ndarray) -> None:
        x = get_controls(self.sim)
        r = wind_axis_loads(rotor_mean, x[3], self._w_b)[:4] - self.targets.vector()
        self.last_residual = r
        self.history.append((x.copy(), r.copy()))
        x_new, _ = control_update(x, r, self._jinv, self.gain, self.max_step_rad)
        set_controls(self.sim, x_new)
        self.n_updates += 1

    def step(self, stiffness_cmd_per_blade: np.ndarray, n_steps: int = 1) -> SimResult:
        """``sim.step`` under the pilot: what the environment calls each control interval."""
        res = self.sim.step(stiffness_cmd_per_blade, n_steps)
        self.observe(res)
        return res

    def fly(self, command: Callable[[Simulator], np.ndarray], n_revs: int, n_steps: int = 1) -> list[np.ndarray]:
        """Fly ``n_revs`` revolutions with the per-blade command ``command(sim)`` (N·m/rad) evaluated every
        ``n_steps`` steps; returns the residual of every revolution flown."""
        check_integer("n_revs", n_revs, 1, math.inf)
        n = self.sim.steps_per_rev
        if n % n_steps:
            raise ConfigError(f"n_steps = {n_steps} must divide the {n} steps of a revolution")
        start = len(self.history)
        for _ in range(int(n_revs) * n // n_steps):
            self.step(command(self.sim), n_steps)
        return [h[1] for h in self.history[start:]]


def sector_command(sim: Simulator, t_on_s: float, c_max_Nm_per_rad: float | None = None) -> Callable[[Simulator],
                                                                                                      np.ndarray]:
    """The half-disk sector law of rotor_env.physics.locks as a per-step command for :meth:`Pilot.fly`, switched on
    at time ``t_on_s`` with the preset's fade-in (seed 000 unit 30). The command of a step is the law at
    the step's end, as the simulator's own LAW_SECTOR kernel does."""
    c, s, e, w, fade = sector_law_params(sim.preset, c_max_Nm_per_rad, sim.omega)
    nb = sim.n_blades

    def command(s_: Simulator) -> np.ndarray:
        t1 = s_.t + s_.dt
        return np.array([sector_law_stiffness(s_.omega * t1 + 2.0 * math.pi * b / nb, t1 - t_on_s, c, s, e, w, fade)
                         for b in range(nb)])
    return command
