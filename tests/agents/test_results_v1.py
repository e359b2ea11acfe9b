"""The v1 results pipeline (agents.results_v1, agents.report_v1, agents.behaviour_v1) and the shipped learned agents
(issue "learned agents", items 2-4).

* The goal's tests on synthetic scores with known answers: an agent at reference + 10 % of the gap on every
  condition has a normalised IQM of exactly 1.1 and beats the reference; one equal to the reference does not; the
  paired gain over the paper's law is the closed-form mean difference.
* The sensitivity study of a linear policy equals its weights summed over each group (closed form).
* Every shipped v1 agent: its files match the manifest's SHA-256, it is the validation-best run of its set-up in
  learned_medium.json (selected on validation only), and flown again on the first test conditions it reproduces
  its row of learned_medium.json within ``REPRO_TOL``.
"""

from __future__ import annotations

import json
import re
import zipfile
from pathlib import Path

import numpy as np
import pytest

from agents import behaviour_v1, report_v1, results_v1
from agents.ship_v1 import sha256

ROOT = Path(__file__).resolve().parents[2]
V1 = ROOT / "agents" / "policies" / "mi8_v1" / "v1"
LEARNED = V1 / "learned_medium.json"
# the same code, conditions and seed as the JSON's evaluation; only the batch of rotors differs (50 there, a few
# here), which changes nothing rotor by rotor but may move the float32 policy network's last bits
REPRO_TOL = 1e-6
N_REPRO = 3


def _task(n: int = 40, gain: float = 0.1, agent_exceedance: float = 0.0) -> dict:
    rng = np.random.default_rng(1)
    h = -1.0 - rng.random(n)
    r = h + 0.2 + 0.3 * rng.random(n)
    sector = h - 0.5
    agent = np.stack([r + gain * (r - h)] * 3)
    m = lambda x, ex=0.0: {"score": list(map(float, x)), "root_moment_exceedance": [ex] * n,  # noqa: E731
                           "dynamic_stall_area_fraction": [0.01] * n, "transient_cost": [0.1] * n}
    return {"reference": "fourier", "fixed": {"hinged": m(h), "sector": m(sector, 1e-3), "fourier": m(r, 4e-5)},
            "learned": {"ppo": {"algo": "ppo", "metrics": {k: [m(a, agent_exceedance)[k] for a in agent]
                                                           for k in m(h)}}}}


def test_goal_on_synthetic_scores_with_known_answers():
    g = report_v1.goal_of(_task(gain=0.1), {}, "ppo", n_boot=300)
    assert g["iqm"]["value"] == pytest.approx(1.1, abs=1e-12)
    assert g["iqm"]["ci_low"] == pytest.approx(1.1, abs=1e-12)    # identical normalised score everywhere
    assert g["beats_reference"]
    t = _task(gain=0.1)
    h = np.array(t["fixed"]["hinged"]["score"])
    r = np.array(t["fixed"]["fourier"]["score"])
    assert g["paper"]["medium"]["value"] == pytest.approx(float(np.mean(r + 0.1 * (r - h) - (h - 0.5))), abs=1e-12)
    assert g["beats_paper"] and g["exceedance_ok"]
    # an agent exceeding the root moment a little more than the reference fails the third test (4.5e-5 > 4e-5)
    assert not report_v1.goal_of(_task(agent_exceedance=4.5e-5), {}, "ppo", n_boot=300)["exceedance_ok"]
    tie = report_v1.goal_of(_task(gain=0.0), {}, "ppo", n_boot=300)
    assert tie["iqm"]["value"] == pytest.approx(1.0, abs=1e-12) and not tie["beats_reference"]


def test_paired_gain_interval_brackets_the_mean():
    rng = np.random.default_rng(0)
    law = rng.normal(size=(1, 200))
    agent = law + 0.05 + 0.1 * rng.normal(size=(4, 200))
    e = report_v1.paired_gain(agent, law, n_boot=500)
    assert e["value"] == pytest.approx(float((agent.mean(axis=0) - law[0]).mean()), abs=1e-12)
    assert e["ci_low"] < e["value"] < e["ci_high"]
    assert e["ci_low"] > 0.0           # 0.05 with a standard error of 0.1 / sqrt(800) ≈ 0.0035


class _Linear:
    def __init__(self, w):
        self.w = np.asarray(w, dtype=float)           # (n_actions, n_obs)

    def __call__(self, x):
        return np.asarray(x) @ self.w.T


def test_sensitivity_of_a_linear_policy_is_its_summed_weights():
    names = ["blade0.margin_075", "blade0.sep_point_075", "blade0.vortex_time_075", "residual_roll",
             "airspeed_sensor", "vertical_gust_sensor"]
    w = np.array([[0.01, 0.02, -0.03, 0.05, 0.1, 0.2], [0.0, 0.0, 0.0, -0.04, 0.0, 0.0]])
    agent = type("A", (), {"predict": _Linear(w)})()
    states = np.random.default_rng(0).normal(scale=0.5, size=(50, len(names)))
    states[:, 2] = 0.3                                   # an entry that never varies is not probed
    s = behaviour_v1.sensitivity(agent, states.astype(np.float32), names)
    g = s["groups"]
    assert g["stall margins"]["mean_abs_delta"] == pytest.approx([0.01, 0.0], abs=1e-5)
    assert g["dynamic-stall state"]["entries"] == 1                      # the vortex time is constant here
    assert g["dynamic-stall state"]["mean_abs_delta"] == pytest.approx([0.02, 0.0], abs=1e-5)
    assert g["pilot's trim residuals"]["mean_abs_delta"] == pytest.approx([0.05, 0.04], abs=1e-5)
    # per entry: the mean over the group's entries (0.1 and 0.2), its largest 0.2 (the vertical gust sensor)
    assert g["gust and airspeed sensors"]["mean_abs_delta"] == pytest.approx([0.15, 0.0], abs=1e-5)
    assert g["gust and airspeed sensors"]["max_abs_delta"] == pytest.approx([0.2, 0.0], abs=1e-5)
    assert g["gust and airspeed sensors"]["largest_entry"][0] == "vertical_gust_sensor"
    assert "root moments" not in g                       # no such entries among the names


def test_profile_conditions_spread_over_speed():
    conds = [{"speed_kmh": v} for v in (300, 250, 350, 275, 320)]
    assert behaviour_v1.profile_conditions(conds) == [1, 0, 2]        # slowest 250, median 300, fastest 350


# --- the shipped agents -----------------------------------------------------------------------------------------

def _shipped():
    return sorted(p.parent for p in V1.glob("*_medium_*/manifest.json"))


def test_every_task_ships_a_ppo_agent_with_results():
    doc = json.loads(LEARNED.read_text())
    for task in ("level", "turbulence", "manoeuvre"):
        assert (V1 / f"{task}_medium_ppo" / "manifest.json").is_file(), task
        assert "ppo" in doc["tasks"][task]["shipped"], task
        assert len(doc["tasks"][task]["learned"]["ppo"]["seeds"]) >= 10, task


@pytest.mark.parametrize("folder", _shipped(), ids=lambda p: p.name)
def test_shipped_agent_is_the_validation_best_and_matches_its_manifest(folder):
    man = json.loads((folder / "manifest.json").read_text())
    for f, digest in man["files"].items():
        assert sha256(folder / f) == digest, f
    doc = json.loads(LEARNED.read_text())
    group = doc["tasks"][man["task"]]["learned"][man["algo"]]
    best = max(group["runs"], key=lambda r: r["best"]["validation_score"])
    assert man["selected"]["seed"] == best["seed"]
    assert man["source_sha256"]["model.zip"] == best["best_model_sha256"]    # the run's validation-best checkpoint
    # nothing shipped names a folder of the machine that trained or shipped it
    data = zipfile.ZipFile(folder / "model.zip").read("data").decode()
    for text in (data, (folder / "manifest.json").read_text()):
        assert not re.search(r'"/[^"]*"|\s/(?:work|home|tmp|root)/', text), folder.name


@pytest.mark.parametrize("folder", _shipped(), ids=lambda p: p.name)
def test_shipped_agent_reproduces_its_results_row(folder):
    man = json.loads((folder / "manifest.json").read_text())
    row = json.loads(LEARNED.read_text())["tasks"][man["task"]]["shipped"][man["name"]]["metrics"]
    scorer = results_v1.test_scorer("mi8_v1", man["task"], "medium", N_REPRO)
    got = results_v1._fly(scorer, results_v1._agent(folder, man["task"]))
    for k in ("score", "root_moment_exceedance", "dynamic_stall_area_fraction"):
        assert np.allclose(got[k], row[k][:N_REPRO], rtol=0, atol=REPRO_TOL), (k, got[k], row[k][:N_REPRO])


def test_docs_results_page_is_rendered_from_the_committed_json(tmp_path):
    """docs/results.md is what `python -m agents.results_v1` renders from the committed artifacts (seeded bootstrap:
    the same page every time), so the page cannot drift from the JSON."""
    page = report_v1.render(json.loads(LEARNED.read_text()), tmp_path / "results.md")
    assert page == (ROOT / "docs" / "results.md").read_text()
    assert {p.name for p in (tmp_path / "img").glob("*.png")} >= {f"results_v1_{k}_{t}.png" for k in (
        "curves", "profile", "stiffness") for t in ("level", "turbulence", "manoeuvre")}
