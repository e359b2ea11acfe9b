"""agents.baselines: the open-loop ceiling's lockstep CMA-ES never scores below its start and improves a poor start
on the conditions it is tuned on, and the report renders every section from a results document."""

from __future__ import annotations

import numpy as np

from agents import baselines as B
from agents.schedules import ScheduledSectorLaw
from agents.tune_v1 import BatchScorer
from rotor_env.envs.v1.conditions import load_split


def test_ceiling_is_never_below_its_start_and_improves_a_poor_one():
    conds = load_split("mi8_v1", "level", "medium", "validation")[:2]
    sc = BatchScorer("RotorSLES-v1", conds, batch=2)
    feats = sc.features()
    start = ScheduledSectorLaw.from_sector(180.0, 360.0, 30.0, 0.95, feats).bind(sc.ctx)   # the paper's law
    f0 = sc.scores(start)
    best = B.ceiling(sc, start, f0, budget=13, seed=0)       # two generations of 6 per condition
    assert best.shape == (2,) and np.all(best >= f0)
    assert best.mean() > f0.mean() + 0.05                    # the paper's law is far from the best on v1


def test_markdown_renders_every_section():
    pol = {"value": 1.0, "ci_low": 0.5, "ci_high": 1.5}
    ss = {"kept_conditions": 9, "n_conditions": 10, "reference_worse_than_hinged": [3],
          "policies": {"hinged": {"iqm": pol, "mean": pol}, "advancing": {"iqm": pol, "mean": pol}},
          "probability_of_improvement": {"hinged": {"advancing": {"value": 0.2}},
                                         "advancing": {"hinged": {"value": 0.8}}}}
    task = {"env_id": "RotorSLES-v1", "difficulty": "medium", "reference": "advancing", "steady_state": ss,
            "transient": {"policies": {"hinged": {"iqm": pol}, "advancing": {"iqm": pol}}},
            "validation_mean": {"hinged": -0.3, "advancing": -0.2}, "test_mean": {"hinged": -0.31, "advancing": -0.21},
            "test_transient_cost_mean": {"hinged": 0.5, "advancing": 2.0}}
    doc = {"command": "python -m agents.baselines", "tasks": {"level": task},
           "stall_free": {"grid_kmh": [250.0, 370.0, 5.0], "limit": 0.005, "pairs": 100,
                          "laws": {"hinged": {"text": "< 250 km/h"}}}}
    md = B.markdown([doc])
    for s in ("| level | medium | `advancing` | -0.210 | -0.310 | — | — |", "reference `advancing`", "9 of 10 conditions kept", "| advancing | -0.200 | -0.210 | 1.00 [0.50, 1.50]",
              "P(row > column)", "| hinged |  | 0.20 |", "Stall-free speed", "< 250 km/h"):
        assert s in md, s


def test_ceiling_in_the_fourier_family_keeps_the_gains_and_never_falls_below_its_start():
    from agents.schedules import FourierLaw
    conds = load_split("mi8_v1", "level", "medium", "validation")[2:4]
    sc = BatchScorer("RotorSLES-v1", conds, batch=2)
    coef = np.zeros((5, 4))
    coef[0, 0], coef[2, 0], coef[1, 1] = -1.0, -3.0, 0.4           # a gain the search must keep
    start = FourierLaw(coef, sc.features()).bind(sc.ctx)
    f0 = sc.scores(start)
    best = B.ceiling(sc, start, f0, budget=7, seed=1)
    assert np.all(best >= f0)
