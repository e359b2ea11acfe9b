"""The per-revolution pilot (trim issue, item 4): re-convergence after the sector law switches on (with
its fade-in, seed 000 unit 30) and after a step in collective demand, and robustness over the lock
stiffness range (the issue's rigid-blade prototype: locks stiffer than 2e6 N·m/rad doubled the
sensitivity and left a unit-gain loop barely damped)."""

import numpy as np
import pytest

from rotor_env.sim import trim as T
from rotor_env.sim.pilot import Pilot, loop_spectral_radius, sector_command
from rotor_env.sim.simulator import Simulator

V330 = 330.0 / 3.6


@pytest.fixture(scope="module")
def trims(trims330):
    return trims330   # tests/conftest.py


def _settle_rev(residuals, tol):
    """Revolutions until every later revolution's residuals stay inside the tolerances."""
    ok = [bool(np.all(np.abs(r) <= tol)) for r in residuals]
    return max([i for i, o in enumerate(ok) if not o], default=-1) + 1


def test_reconverges_after_sector_switch_on(mi8, trims):
    h, s = trims["hinged"], trims["sector"]
    sim = Simulator(mi8, h.flight(mi8))           # the real preset: the sector law fades in over 5 revs
    sim.set_state(h.state)
    pilot = Pilot(sim, h.targets, s.jacobian)     # J of the rotor trimmed WITH the law (pilot docstring)
    res = pilot.fly(sector_command(sim, sim.t), 20)
    # measured: 10 revolutions (fade-in 5 + 5); stated bound 12
    assert _settle_rev(res, pilot.tolerances.vector()) <= 12
    # and it lands on the sector trim (same targets, same law): within 0.3° on every control
    assert np.max(np.abs(np.degrees(pilot.controls - s.control_vector))) < 0.3


@pytest.mark.parametrize("law", ["hinged", "sector"])
def test_reconverges_after_collective_demand_step(mi8, trims, law):
    r = trims[law]
    sim, _ = T.simulate_trimmed(mi8, r, n_revs=1)
    pilot = Pilot(sim, r.targets.replace(vertical_N=1.03 * r.targets.vertical_N), r.jacobian)
    cmd = (lambda s: np.zeros(5)) if law == "hinged" else sector_command(sim, -1e3)   # law long on
    res = pilot.fly(cmd, 12)
    assert abs(res[0][0]) > 0.5 * 0.03 * r.targets.vertical_N     # the step is seen in the first rev
    # measured: 3 revolutions (hinged and sector); stated bound 7
    assert _settle_rev(res, pilot.tolerances.vector()) <= 7


def test_robust_over_stiffness_range(mi8, trims):
    # quasi-static error map I − g S J⁻¹ with S trimmed at rigid laws C = 0.5e6 … 3e6 N·m/rad
    s, h = trims["sector"], trims["hinged"]
    rigid = [T.trimmed_state(mi8, V330, "rigid", stiffness_Nm_per_rad=c, store=False).jacobian
             for c in (5e5, 3e6)]
    for S in [h.jacobian, s.jacobian, *rigid]:
        assert loop_spectral_radius(S, s.jacobian, 0.5) < 0.9      # the default pilot: measured <= 0.86
    # the prototype's finding reproduced: a unit-gain loop built on the HINGED rotor's J is unstable
    # for stiff locks (measured spectral radius 5-6)
    assert loop_spectral_radius(rigid[1], h.jacobian, 1.0) > 1.5


def test_pilot_bad_input(mi8, trims):
    sim = Simulator(mi8, trims["hinged"].flight(mi8))
    with pytest.raises(ValueError, match="gain"):
        Pilot(sim, trims["hinged"].targets, trims["hinged"].jacobian, gain=0.0)
    with pytest.raises(ValueError, match="singular"):
        Pilot(sim, trims["hinged"].targets, np.zeros((4, 4)))
