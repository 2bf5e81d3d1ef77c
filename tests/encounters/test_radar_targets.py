"""Targets from the own ship's radar (ARPA tracks) in encounter runs."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest

from asvsim.colreg.params import ColregParams
from asvsim.encounters.harness import OWN, EncounterEpisode, prepare_case, run_case
from asvsim.encounters.radar_targets import RadarTargets, radar_rng
from asvsim.encounters.suites import get_case


def test_radar_tracks_follow_the_true_target():
    case, vessel, cfg = prepare_case(get_case("imazu:1"), 0, None, None, None, 0.0)  # head-on, one Mariner
    ep = EncounterEpisode(case, vessel, cfg, keep_trajectory=False)
    src = RadarTargets(ep.sim, OWN, ep.length, float(ep.sim.core.vessel(0).air_draft_m), None, radar_rng(0, 1, 0))
    assert src.cfg.range_m > ColregParams().scaled(ep.length).r_colregs_2_m  # sees where the rules start
    while True:  # the target starts 22 km away: straight on until it is well inside the radar's range
        own, (tgt,) = ep.tracks()
        if math.hypot(tgt.x_n - own.x_n, tgt.y_n - own.y_n) < 0.8 * src.cfg.range_m:
            break
        ep.sail(case.own.psi, case.own.speed_mps, 5)
    counts = []
    for _ in range(12):
        tracks = src.update(ep.sim)
        counts.append(len(tracks))
        ep.sail(case.own.psi, case.own.speed_mps, 5)  # straight on, one scan per plan period
    _, truth = ep.tracks()
    assert counts[:2] == [0, 0] and counts[2:] == [1] * 10  # confirmed on the third scan (3 of 5), one track
    (trk,) = src.update(ep.sim)
    (tgt,) = truth
    # the radar sees the hull's near side: within half a ship length plus a pixel of the centre
    assert math.hypot(trk.x_n - tgt.x_n, trk.y_n - tgt.y_n) < 0.5 * tgt.length_m + src.cfg.metres_per_pixel
    assert abs(trk.sog - tgt.sog) < 1.0, (trk.sog, tgt.sog)
    assert abs(math.remainder(trk.cog - tgt.cog, 2 * math.pi)) < math.radians(10.0), (trk.cog, tgt.cog)


def test_a_run_with_radar_targets_avoids_the_collision():
    case = get_case("imazu:5")  # crossing, own gives way
    res = run_case(case, "mppi", 0, targets_from="radar", keep_trajectory=False)
    r_min = ColregParams().for_pair(160.93, 160.93).r_min_m
    assert not res.collision and not res.near_miss and res.min_cpa_m > r_min, res.summary()
    none = run_case(case, "none", 0, keep_trajectory=False)
    assert none.collision  # the case is a collision course without avoidance


def test_unknown_target_source_is_named():
    with pytest.raises(ValueError, match="targets_from"):
        run_case(get_case("imazu:1"), "none", 0, targets_from="lidar")


def test_mppi_runs_are_deterministic_per_seed():
    case = get_case("imazu:2")
    a = run_case(case, "mppi", 3)
    b = run_case(case, "mppi", 3)
    assert a.trajectory == b.trajectory and a.summary()["rule_scores"] == b.summary()["rule_scores"]


def test_cli_rejects_an_unknown_target_source():
    for action in (["run", "imazu:1"], ["bench"]):
        cmd = [sys.executable, "-m", "asvsim.cli.main", "encounters", *action, "--targets-from", "sonar"]
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        assert out.returncode == 2 and "--targets-from" in out.stderr, out.stderr
