"""The ONE map between an agent's action and the lock stiffness it commands, and its inverse.

The env (:class:`rotor_env.envs.rotor_sles.RotorSLESEnv`, docstring "Action Space"), the batched vector env and
every policy (agents.base.PolicyContext) use this one object, so a fixed law's C → action → C round trip is the
same map both ways:

- ``continuous`` (``Box(-1, 1, (N_b,))``): u = (clip(a, −1, 1) + 1)/2 ∈ [0, 1], then C = C_max·u (``linear``)
  or C = C_max·(10^(d·u) − 1)/(10^d − 1) (``log``, d = ``log_decades``: equal action steps are equal stiffness
  ratios over the top d decades, still exactly 0 at a = −1 and C_max at a = +1);
- ``binary`` (``MultiBinary(N_b)``): u = a ∈ {0, 1}, C = C_max·u (the hydraulic lock's on/off valve).
NaN, infinity or a wrong shape is a clear ValueError; out-of-box continuous values are clipped (Gymnasium
practice, like ``ClipAction``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..config import check_choice, check_number

__all__ = ["ActionMap", "ACTION_MODES", "ACTION_MAPPINGS"]

ACTION_MODES = ("continuous", "binary")
ACTION_MAPPINGS = ("linear", "log")


@dataclass(frozen=True)
class ActionMap:
    """Action ↔ normalised command u ∈ [0, 1] ↔ commanded stiffness C (N·m/rad) of one env configuration."""

    mode: str                     # 'continuous' | 'binary'
    mapping: str                  # 'linear' | 'log' (continuous mode)
    log_decades: float
    c_max_Nm_per_rad: float

    def __post_init__(self) -> None:
        check_choice("action_mode", self.mode, ACTION_MODES)
        check_choice("action_mapping", self.mapping, ACTION_MAPPINGS)
        check_number("log_decades", self.log_decades, 0.5, 8.0)
        check_number("c_max_Nm_per_rad", self.c_max_Nm_per_rad, 0.0, 1e9)

    @property
    def _log(self) -> bool:
        return self.mode == "continuous" and self.mapping == "log"

    def unit_command(self, action: Any, n_blades: int, batch: int | None = None) -> np.ndarray:
        """The checked normalised command u ∈ [0, 1] of an action of shape (n_blades,) or (batch, n_blades)."""
        shape = (n_blades,) if batch is None else (batch, n_blades)
        raw = np.asarray(action)
        # real numbers only: strings, complex numbers (their imaginary part would be dropped) and, in the
        # continuous mode, booleans are refused rather than converted
        allowed = "fiu" if self.mode == "continuous" else "fiub"
        if raw.dtype.kind not in allowed:
            raise ValueError(f"action = {action!r} must be an array of shape {shape} of real numbers "
                             f"(got dtype {raw.dtype})")
        a = raw.astype(np.float64)
        if a.shape != shape:
            if batch is None and a.size == n_blades and a.ndim <= 1:
                a = a.reshape(n_blades)
            else:
                raise ValueError(f"action has shape {a.shape}: it must have shape {shape} (one entry per blade)")
        if not np.all(np.isfinite(a)):
            raise ValueError("action contains NaN or infinity: every entry must be a finite number")
        if self.mode == "binary":
            if not np.all((a == 0.0) | (a == 1.0)):
                raise ValueError("action must be 0 (lock open) or 1 (locked) per blade in the 'binary' action_mode")
            return a
        return 0.5 * (np.clip(a, -1.0, 1.0) + 1.0)

    def stiffness(self, u: np.ndarray) -> np.ndarray:
        """Normalised commands u ∈ [0, 1] → commanded stiffness, N·m/rad."""
        if self._log:
            d = self.log_decades
            return self.c_max_Nm_per_rad * (np.power(10.0, d * u) - 1.0) / (10.0 ** d - 1.0)
        return self.c_max_Nm_per_rad * u

    def action_for(self, c_Nm_per_rad: Any) -> np.ndarray:
        """The inverse: the action that commands stiffness C (clipped to [0, C_max]); float32 for the continuous
        Box, int8 (C ≥ C_max/2 locks) for the binary mode."""
        x = np.clip(np.asarray(c_Nm_per_rad, dtype=np.float64) / max(self.c_max_Nm_per_rad, 1e-300), 0.0, 1.0)
        if self.mode == "binary":
            return (x >= 0.5).astype(np.int8)
        if self._log:
            d = self.log_decades
            x = np.log10(1.0 + x * (10.0 ** d - 1.0)) / d
        return (2.0 * x - 1.0).astype(np.float32)
