"""The trim cache: keys change with every input, entries round-trip exactly, writes are atomic."""

import numpy as np
import pytest

from rotor_env import load_preset
from rotor_env.sim import trim_cache as cache


def test_key_depends_on_every_input():
    p = load_preset("mi8_v1")
    base = cache.cache_key(preset=p, speed_kmh=330.0, law="sector")
    assert base == cache.cache_key(preset=p, speed_kmh=330.0, law="sector")
    assert base != cache.cache_key(preset=p, speed_kmh=330.0000001, law="sector")
    assert base != cache.cache_key(preset=p, speed_kmh=330.0, law="hinged")
    heavier = p.replace(helicopter=type(p.helicopter)(**{**p.helicopter.__dict__, "mass_kg": 11101.0}))
    assert base != cache.cache_key(preset=heavier, speed_kmh=330.0, law="sector")


def test_round_trip_and_lookup_order(tmp_path, monkeypatch):
    monkeypatch.setenv("ROTOR_ENV_CACHE_DIR", str(tmp_path))
    key = cache.cache_key(x=1)
    assert cache.load(key) is None
    state = np.random.default_rng(0).normal(size=(5, 12))
    path = cache.store(key, {"state": state, "controls": [0.1, 0.2, 0.3, 0.4]})
    assert path.parent == tmp_path and not list(tmp_path.glob("*.tmp"))
    got = cache.load(key)
    np.testing.assert_array_equal(got["state"], state)   # bit-exact round trip
    np.testing.assert_array_equal(got["controls"], [0.1, 0.2, 0.3, 0.4])


def test_unhashable_input_is_an_error():
    with pytest.raises(TypeError, match="cannot hash"):
        cache.cache_key(x=object())


def test_numba_cache_folder_is_keyed_by_the_sources():
    # A kernel that inlines code from another module must never be served stale from numba's cache:
    # the cache folder's name is the hash of every rotor_env/*.py file (rotor_env/_numba_cache.py).
    import os
    from pathlib import Path

    from rotor_env import _numba_cache

    folder = Path(os.environ["NUMBA_CACHE_DIR"])
    assert folder.name == _numba_cache.source_hash()
    assert _numba_cache.configure() == folder          # idempotent, also in worker processes
