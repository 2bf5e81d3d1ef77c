"""COLAV planners in the four basic encounters, judged by the rule monitor (kinematic test bed)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from kinematic import CASES, CRUISE, run

from asvsim.colreg.params import ColregParams
from asvsim.planning.colav import PLANNERS, ColavCommand, make_planner

R_MIN = ColregParams().r_min_m  # 100 m for the 50 m ships here
AVOIDING = ("dwa", "sbmpc", "vo")


def test_no_avoidance_meets_the_designed_collision():
    for name in ("head_on", "crossing_give_way", "crossing_stand_on"):
        rep = run("none", CASES[name])
        assert rep["collision"], name


@pytest.mark.parametrize("planner", AVOIDING)
@pytest.mark.parametrize("case", list(CASES))
def test_avoiding_planners_keep_the_minimum_distance(planner: str, case: str):
    rep = run(planner, CASES[case])
    assert not rep["collision"] and not rep["near_miss"], rep
    assert rep["min_range_m"] > R_MIN, (planner, case, rep["min_range_m"])


@pytest.mark.parametrize("planner", AVOIDING)
def test_head_on_turns_to_starboard(planner: str):
    rep = run(planner, CASES["head_on"])
    turn = rep["courses_before_cpa_deg"]
    first = turn[np.flatnonzero(np.abs(turn) > 5.0)[0]]
    assert first > 0.0 and turn.max() > 10.0, (first, turn.max())
    assert rep["rule_scores"]["rule_14"] > 0.6, rep["rule_scores"]


@pytest.mark.parametrize("planner", AVOIDING)
def test_crossing_give_way_passes_astern_to_starboard(planner: str):
    rep = run(planner, CASES["crossing_give_way"])
    turn = rep["courses_before_cpa_deg"]
    first = turn[np.flatnonzero(np.abs(turn) > 5.0)[0]]
    assert first > 0.0 and turn.max() > 10.0, (first, turn.max())
    assert rep["rule_scores"]["rule_15"] > 0.6, rep["rule_scores"]


@pytest.mark.parametrize("planner", AVOIDING)
def test_stand_on_keeps_course_until_it_must_act(planner: str):
    rep = run(planner, CASES["crossing_stand_on"], duration_s=100.0)  # range still > 1.4 km (stage 3: 1.1 km)
    assert np.abs(np.degrees(rep["courses"])).max() < 3.0
    rep = run(planner, CASES["crossing_stand_on"])  # the give-way target never acts: own must, not to port
    turn = rep["courses_before_cpa_deg"]
    assert turn.min() > -5.0 and not rep["collision"], (turn.min(), rep["min_range_m"])


def test_planner_names_and_bad_values():
    assert set(PLANNERS) == {"dwa", "sbmpc", "vo", "mppi", "none"}
    with pytest.raises(ValueError, match="planner must be one of"):
        make_planner("rrt", CRUISE)
    with pytest.raises(ValueError, match="cruise_speed_mps"):
        make_planner("vo", -1.0)
    with pytest.raises(ValueError, match="speed_mps"):
        ColavCommand(0.0, math.nan)
