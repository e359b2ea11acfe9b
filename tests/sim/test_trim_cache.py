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


# --- the model-options record of every key (rotor_env.sim.trim_cache.V0_MODEL_OPTIONS) ----------------------


def test_v0_model_options_are_the_simulators_defaults_and_cover_all_its_options():
    # a changed default or a new Simulator option must be recorded here, so no new model reuses v0's entries
    import inspect

    from rotor_env.sim.simulator import Simulator
    params = inspect.signature(Simulator.__init__).parameters
    options = {k: p.default for k, p in params.items()
               if k not in ("self", "preset", "flight", "dpsi_deg", "n_elements", "lock_model")}
    assert {k: cache._canonical(v) for k, v in options.items()} == \
        {k: cache._canonical(v) for k, v in cache.V0_MODEL_OPTIONS.items()}


def test_v0_options_give_todays_keys_and_any_other_option_a_new_key():
    from rotor_env.sim.trim import trim_cache_key
    p = load_preset("mi8_v1")
    v = 330 / 3.6
    base = trim_cache_key(p, v, "sector", "spring")
    assert base == trim_cache_key(p, v, "sector", "spring", model_options=dict(cache.V0_MODEL_OPTIONS))
    assert base == trim_cache_key(p, v, "sector", "spring", model_options={"inflow_model": "drees"})
    others = [{"inflow_model": "momentum"}, {"lift_mode": "linear"}, {"lock_reference": "precone"},
              {"modes": (5, 2, 2)}, {"structural_damping": 0.02}, {"tip_loss": False}]
    keys = {trim_cache_key(p, v, "sector", "spring", model_options=o) for o in others}
    assert base not in keys and len(keys) == len(others)
    # an option v0 does not have enters the key whatever its value (payload only; the trim itself refuses it)
    assert cache.cache_key(x=1) != cache.cache_key(x=1, model_options={"aerodynamics": "quasi_steady"})
    assert cache.cache_key(x=1) == cache.cache_key(x=1, model_options={"lift_mode": "table"})


def test_unknown_model_option_is_refused():
    from rotor_env.config import ConfigError
    from rotor_env.sim.trim import trim_cache_key
    with pytest.raises(ConfigError, match="not Simulator options"):
        trim_cache_key(load_preset("mi8_v1"), 90.0, "hinged", model_options={"no_such_option": 1})


def test_shipped_grid_is_still_hit_by_the_v0_model(tmp_path, monkeypatch):
    # mi8_v1 at 330 km/h, hinged and sector (both lock models): served from rotor_env/data/trim_cache without
    # a solve (empty user cache), with and without the v0 options spelled out
    from rotor_env.sim import trim as trim_mod
    monkeypatch.setenv("ROTOR_ENV_CACHE_DIR", str(tmp_path))
    p = load_preset("mi8_v1")
    n0 = trim_mod.SOLVE_COUNT
    for law, lm in (("hinged", None), ("sector", "spring"), ("sector", "hydraulic")):
        for opts in (None, dict(cache.V0_MODEL_OPTIONS)):
            tr = trim_mod.trimmed_state(p, 330 / 3.6, law, lm, model_options=opts)
            assert tr.from_cache and tr.trim_converged, (law, lm)
    assert trim_mod.SOLVE_COUNT == n0
    assert not list(tmp_path.iterdir())


def test_a_corrupt_user_entry_is_moved_aside_and_the_lookup_goes_on(tmp_path, monkeypatch):
    """A truncated entry in the user folder used to break every later call with a raw zip error (reliability
    issue, item 9): now it is reported once, moved aside as .corrupt, and the lookup falls through to the
    shipped grid (mi8_v1 330 km/h sector is shipped), so trimmed_state answers without solving."""
    import warnings

    from rotor_env import load_preset
    from rotor_env.sim import trim as T

    monkeypatch.setenv("ROTOR_ENV_CACHE_DIR", str(tmp_path))
    p = load_preset("mi8_v1")
    key = T.trim_cache_key(p, 330.0 / 3.6, "sector")
    assert (cache.shipped_cache_dir() / f"{key}.npz").is_file()
    bad = tmp_path / f"{key}.npz"
    bad.write_bytes(b"PK\x03\x04 truncated")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        arrays = cache.load(key)
    assert arrays is not None and len(arrays) > 0
    assert any("cannot be read" in str(w.message) for w in caught)
    assert not bad.exists() and (tmp_path / f"{key}.npz.corrupt").exists()
    n0 = T.SOLVE_COUNT
    tr = T.trimmed_state(p, 330.0 / 3.6, "sector")
    assert tr.trim_converged and T.SOLVE_COUNT == n0
