"""Test-session isolation: trims solved by tests go to a temporary cache folder, never the developer's
~/.cache/rotor_env, so a test can neither be helped nor broken by what an earlier run left there (the
shipped grid in rotor_env/data/trim_cache is still read)."""

import os

import pytest


@pytest.fixture(autouse=True, scope="session")
def _isolated_trim_cache(tmp_path_factory):
    old = os.environ.get("ROTOR_ENV_CACHE_DIR")
    os.environ["ROTOR_ENV_CACHE_DIR"] = str(tmp_path_factory.mktemp("trim_cache"))
    yield
    if old is None:
        os.environ.pop("ROTOR_ENV_CACHE_DIR", None)
    else:
        os.environ["ROTOR_ENV_CACHE_DIR"] = old


# ---------------------------------------------------------------------------------------------------
# Shared builds: the default preset and the simulators several test files use
# ---------------------------------------------------------------------------------------------------

V330_M_S = 330.0 / 3.6


@pytest.fixture(scope="session")
def mi8():
    """The default preset mi8_v1 (a frozen dataclass: safe to share)."""
    from rotor_env.config import load_preset

    return load_preset("mi8_v1")


@pytest.fixture(scope="module")
def sim330(mi8):
    """mi8_v1 at 330 km/h with the first-guess controls (one per test module: tests reset it)."""
    from rotor_env.sim.simulator import FlightCondition, Simulator

    return Simulator(mi8, FlightCondition.level(mi8, V330_M_S))


@pytest.fixture(scope="module")
def trims330(mi8):
    """The trimmed states of mi8_v1 at 330 km/h, hinged and under the sector law (not stored in the cache)."""
    from rotor_env.sim import trim as T

    return {law: T.trimmed_state(mi8, V330_M_S, law, store=False) for law in ("hinged", "sector")}
