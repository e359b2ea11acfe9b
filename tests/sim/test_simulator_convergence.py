"""Discretisation convergence (issue item 9): halving Δψ and doubling the elements change the reported
peaks by less than the tolerances below. This fixes the default discretisation: Δψ = 5°, 20 cosine-spaced
elements, 4 hinged flap modes + 1 quasi-static locked vector, 2 lag, 2 torsion modes (docs/simulator.md).

Measured (mi8_v1 at 12,000 kg, 330 km/h, trimmed controls, spring lock about the hub plane, sector law):
Δψ 5° → 2.5°: α_max(0.98) +0.03°, root moment +0.4 %, r/R 0.54 moment +0.7 %, hinge moment −0.8 %;
20 → 40 elements: α_max(0.98) −0.07°, root −0.7 %, 0.54 moment −1.5 %, hinge moment +0.9 %,
stall area −9 % (a thresholded count: its element resolution is the weakest; stated, not hidden).
"""

from __future__ import annotations

import pytest

from rotor_env.cli.simulate import summarize
from rotor_env.config import load_preset
from rotor_env.sim.simulator import Simulator
from rotor_env.sim.trim import trimmed_state

TOL_DEG = 0.2            # α and stall margin, deg
TOL_REL = {"flap_peak_to_peak_deg": 0.03, "root_moment_peak_Nm": 0.03, "moment_054_peak_Nm": 0.03,
           "hinge_moment_peak_Nm": 0.03, "thrust_N": 0.01, "power_kW": 0.01}
TOL_STALL_AREA = 0.15    # relative, stall_area_fraction


def _summary(law, lock_model, **kw):
    # At the trimmed controls of the default discretisation (rotor_env.sim.trim, read from the shipped grid):
    # every result in this project is a trimmed rotor, and the question is what the discretisation does
    # there. (At untrimmed first-guess controls the rotor sits deeper in stall and the feathering-hinge
    # moment peak moved 3.7 % on halving the step: the stall break of the static tables excites torsion.)
    p = load_preset("mi8_v1")
    flight = trimmed_state(p, 330 / 3.6, law, lock_model).flight(p)
    sim = Simulator(p, flight, lock_model=lock_model, **kw)
    return summarize(sim.run(law, 12), sim)


@pytest.mark.parametrize("law, lock_model", [("hinged", "spring"), ("sector", "spring"), ("sector", "hydraulic")])
def test_halving_dpsi_and_doubling_elements(law, lock_model):
    base = _summary(law, lock_model)
    for kw in ({"dpsi_deg": 2.5}, {"n_elements": 40}):
        fine = _summary(law, lock_model, **kw)
        for key in ("max_alpha_deg", "stall_margin_min_deg"):
            for st in ("0.91", "0.98"):
                assert abs(fine[key][st] - base[key][st]) < TOL_DEG, (kw, key, st, base[key][st], fine[key][st])
        for key, tol in TOL_REL.items():
            ref = max(abs(fine[key]), 1.0)
            assert abs(fine[key] - base[key]) <= tol * ref, (kw, key, base[key], fine[key])
        if fine["stall_area_fraction"] > 1e-3:
            assert abs(base["stall_area_fraction"] / fine["stall_area_fraction"] - 1) < TOL_STALL_AREA, kw
