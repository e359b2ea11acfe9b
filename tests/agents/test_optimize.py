"""The optimised fixed sector law (agents/optimize.py): CMA-ES on a tiny budget."""

import tomllib
from dataclasses import asdict

import numpy as np
import pytest

from agents.laws import SectorParams
from agents.optimize import SPACE, Objective, main, optimize, params_from_unit, unit_from_params


def test_unit_cube_maps_onto_valid_sector_laws():
    paper = SectorParams(180.0, 360.0, 30.0, 1.0, 5.0)
    x = unit_from_params(paper)
    np.testing.assert_allclose(x, [180 / 359, 170 / 350, 30 / 90, 1.0])
    back = params_from_unit(x, 5.0)
    assert asdict(back) == pytest.approx(asdict(paper))
    # every corner of the box (and beyond it: clipped) is a valid SectorParams
    for corner in np.ndindex(*(2,) * len(SPACE)):
        p = params_from_unit(np.array(corner, float) * 1.3 - 0.15, 5.0)
        assert 0.0 <= p.start_deg <= 359.0 and 0.0 <= p.level <= 1.0 and 0.0 <= p.ramp_width_deg <= 90.0
        assert 10.0 - 1e-9 <= p.end_deg - p.start_deg <= 360.0


def test_cma_respects_bounds_and_never_returns_worse_than_start(tmp_path):
    obj = Objective("mi8_v1", [330.0], episodes=1, seed=1000, warmup_revs=1, episode_revs=2)
    start = SectorParams(180.0, 360.0, 30.0, 1.0, 5.0)
    res = optimize(obj, start, budget=5, sigma0=0.3, popsize=4, seed=3)
    assert res["evaluations"] == 5 == obj.n_calls == len(res["history"])
    xs = np.array([h["x"] for h in res["history"]])
    assert np.all((xs >= 0.0) & (xs <= 1.0))
    rewards = [h["reward"] for h in res["history"]]
    assert res["start_objective_value"] == rewards[0]
    assert res["objective_value"] == max(rewards) >= res["start_objective_value"]
    assert np.all(np.isfinite(rewards)) and max(rewards) < 0.0        # the env's reward is a cost
    # the objective is deterministic (seeded episodes): the best law re-scores to the same value
    assert obj(res["params"]) == pytest.approx(res["objective_value"], abs=1e-12)
    obj.close()


def test_cli_writes_a_toml_that_eval_reads(tmp_path):
    out = tmp_path / "optimized_sector.toml"
    assert main(["--preset", "mi8_v1", "--speeds-kmh", "330", "--episodes", "1", "--budget", "3",
                 "--popsize", "2", "--warmup-revs", "1", "--episode-revs", "2", "--out", str(out), "--quiet"]) == 0
    doc = tomllib.loads(out.read_text())
    p = SectorParams(**doc["params"])                                # the keys of SectorParams, valid
    assert p.fade_in_revs == 5.0
    opt = doc["optimizer"]
    assert opt["budget"] == 3 and opt["evaluations"] == 3 and opt["wall_time_s"] > 0
    assert opt["objective_value"] >= opt["start_objective_value"]
    assert opt["command"].startswith("python -m agents.optimize --preset mi8_v1")
    assert (tmp_path / "optimized_sector_history.json").is_file()


def test_results_stall_free_speed_and_verdicts():
    from agents.results import _verdicts, stall_free_speed

    assert stall_free_speed([(300.0, 0.001), (310.0, 0.004), (320.0, 0.02), (330.0, 0.001)], 0.005) == 310.0
    assert stall_free_speed([(300.0, 0.01), (310.0, 0.001)], 0.005) is None

    def row(pol, v, rew, stall, exc=0.0, tot=None):
        return {"policy": pol, "speed_kmh": v, "reward_mean": rew, "stall_area_fraction": stall,
                "root_moment_exceedance": exc, "stall_area_fraction_total": stall if tot is None else tot}

    rows = [row("sector", 330.0, -0.4, 0.03), row("optimized", 330.0, -0.2, 0.01), row("ppo", 330.0, -0.3, 0.02),
            row("sector", 360.0, -1.4, 0.12), row("optimized", 360.0, -0.9, 0.08),
            row("ppo", 360.0, -0.8, 0.07, exc=0.01)]          # beats both on reward, but exceeds the root moment
    text = "\n".join(_verdicts(rows, [330.0, 360.0]))
    assert "| 330 | yes | yes | yes | yes | yes | **no** |" in text
    assert "| 360 | yes | yes | **no** | yes | **no** | yes |" in text
    assert "**not met**" in text and "at 1 of 2 speeds" in text
