"""ISA against the published standard-atmosphere table (ICAO Doc 7488 / U.S. Standard Atmosphere 1976)."""

import pytest

from rotor_env.physics.atmosphere import isa


@pytest.mark.parametrize(
    ("h_m", "rho", "a"),
    [(0.0, 1.2250, 340.29), (1000.0, 1.1117, 336.43), (3000.0, 0.90925, 328.58), (5000.0, 0.73643, 320.53)],
)
def test_isa_table(h_m, rho, a):
    # Table values of the 1976 U.S. Standard Atmosphere (identical to ISA below 11 km); 0.05 % tolerance.
    got_rho, got_a, _ = isa(h_m)
    assert got_rho == pytest.approx(rho, rel=5e-4)
    assert got_a == pytest.approx(a, rel=5e-4)


@pytest.mark.parametrize("bad", [-1000.0, 12000.0, float("nan")])
def test_isa_rejects_out_of_range(bad):
    with pytest.raises(ValueError, match="altitude_m"):
        isa(bad)
