"""A plain content-hash store for trimmed periodic states (trim issue, item 5).

Key: SHA-256 of the canonical JSON of everything the stored result depends on (the preset, the flight
condition, the discretisation, the lock law and model, and ``MODEL_VERSION``). Value: a dictionary of
NumPy arrays and scalars, stored as ``.npz`` and written atomically. Lookup order: the user cache folder
(``$ROTOR_ENV_CACHE_DIR``, default ``~/.cache/rotor_env``), then the grid shipped in the package
(``rotor_env/data/trim_cache``). A stale entry cannot be hit: any change of the inputs, or of the model
(bump ``MODEL_VERSION``), changes the key.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import os
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from ..io_utils import atomic_write_bytes

# Bump whenever a change of the physics or the numerics changes a trimmed state for the same inputs.
MODEL_VERSION = 2
_SHIPPED = "data/trim_cache"


def _canonical(obj: Any) -> Any:
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: _canonical(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, dict):
        return {str(k): _canonical(v) for k, v in sorted(obj.items())}
    if isinstance(obj, (list, tuple)):
        return [_canonical(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return [_canonical(v) for v in obj.tolist()]
    if isinstance(obj, (np.floating, float)):
        return float(repr(float(obj))) if np.isfinite(obj) else repr(float(obj))
    if isinstance(obj, (np.integer, int, bool, str)) or obj is None:
        return obj.item() if isinstance(obj, np.generic) else obj
    raise TypeError(f"cannot hash a {type(obj).__name__} into a cache key")


def cache_key(**inputs: Any) -> str:
    """Hex SHA-256 of the canonical JSON of ``inputs`` plus ``MODEL_VERSION``."""
    payload = json.dumps({"model_version": MODEL_VERSION, **_canonical(inputs)}, sort_keys=True,
                         separators=(",", ":"))
    return hashlib.sha256(payload.encode("utf-8")).hexdigest()


def user_cache_dir() -> Path:
    return Path(os.environ.get("ROTOR_ENV_CACHE_DIR", Path.home() / ".cache" / "rotor_env"))


def shipped_cache_dir() -> Path:
    return Path(str(resources.files("rotor_env").joinpath(_SHIPPED)))


def load(key: str) -> dict[str, np.ndarray] | None:
    """The stored arrays for ``key`` (user cache first, then the shipped grid), or None."""
    for folder in (user_cache_dir(), shipped_cache_dir()):
        path = folder / f"{key}.npz"
        if path.is_file():
            with np.load(path, allow_pickle=False) as data:
                return {k: data[k] for k in data.files}
    return None


def store(key: str, arrays: dict[str, Any], folder: Path | None = None) -> Path:
    """Write ``arrays`` under ``key`` atomically (default: the user cache folder)."""
    buf = io.BytesIO()
    np.savez_compressed(buf, **{k: np.asarray(v) for k, v in arrays.items()})
    return atomic_write_bytes((folder or user_cache_dir()) / f"{key}.npz", buf.getvalue())
