"""ARPA tracker on synthetic detections: convergence on a constant-velocity target, false alarms, loss."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.sensors.radar.arpa import ArpaCfg, ArpaTracker

SCAN_S = 2.5
SIGMA_M = 10.0


def target_at(t: float, speed: float = 6.0, course_deg: float = 60.0) -> np.ndarray:
    """Analytic constant-velocity target: 2 km north, 1 km east at t = 0."""
    c = math.radians(course_deg)
    return np.array([2000.0 + speed * math.cos(c) * t, 1000.0 + speed * math.sin(c) * t])


def test_constant_velocity_target_speed_and_course_converge():
    rng = np.random.default_rng(1)
    tracker = ArpaTracker(ArpaCfg(position_sigma_m=SIGMA_M, bearing_sigma_rad=0.0))
    confirmed_at = None
    for k in range(60):
        t = k * SCAN_S
        tracks = tracker.update(t, target_at(t)[None] + rng.normal(0.0, SIGMA_M, (1, 2)))
        if tracks and confirmed_at is None:
            confirmed_at = k
    assert confirmed_at == 2  # third scan: M = 3 of N = 5
    (track,) = tracks
    # after 60 scans (150 s) of 10 m noise: speed within 0.3 m/s, course within 3 deg, position within 15 m
    assert abs(track.sog - 6.0) < 0.3, track.sog
    assert abs(math.degrees(math.remainder(track.cog - math.radians(60.0), 2 * math.pi))) < 3.0, track.cog
    assert np.hypot(*(track.position - target_at(59 * SCAN_S))) < 15.0
    assert track.psi == track.cog  # ARPA has no heading


def test_false_alarms_do_not_start_tracks():
    rng = np.random.default_rng(2)
    tracker = ArpaTracker(ArpaCfg(position_sigma_m=SIGMA_M, bearing_sigma_rad=0.0))
    for k in range(40):
        t = k * SCAN_S
        clutter = rng.uniform(-5000.0, 5000.0, (3, 2))  # three false alarms per scan anywhere in 10 x 10 km
        dets = np.vstack([target_at(t)[None] + rng.normal(0.0, SIGMA_M, (1, 2)), clutter])
        tracks = tracker.update(t, dets)
    assert len(tracks) == 1  # only the real target
    assert abs(tracks[0].sog - 6.0) < 0.5
    # one isolated detection: a tentative track, dropped once M of N can no longer be reached
    lone = ArpaTracker()
    assert lone.update(0.0, np.array([[100.0, 100.0]])) == []
    assert len(lone.tracks_all) == 1
    for k in range(1, 4):
        assert lone.update(k * SCAN_S, np.zeros((0, 2))) == []
    assert lone.tracks_all == []


def test_track_lost_after_missed_scans_and_two_targets_keep_their_order():
    cfg = ArpaCfg(position_sigma_m=SIGMA_M, bearing_sigma_rad=0.0, max_misses=3)
    tracker = ArpaTracker(cfg)
    other = lambda t: np.array([-1500.0 + 4.0 * t, -800.0])  # noqa: E731 - a second target heading north
    for k in range(20):
        t = k * SCAN_S
        tracks = tracker.update(t, np.vstack([target_at(t), other(t)]))
    assert len(tracks) == 2
    assert np.hypot(*(tracks[0].position - target_at(19 * SCAN_S))) < 5.0  # confirmed in input order
    assert abs(tracks[1].sog - 4.0) < 0.2 and abs(tracks[1].cog) < math.radians(2.0)
    for k in range(20, 23):  # the first target is no longer seen: coasting, then dropped
        t = k * SCAN_S
        tracks = tracker.update(t, other(t)[None])
        assert len(tracks) == (2 if k < 22 else 1)
    assert abs(tracks[0].sog - 4.0) < 0.2


def test_bad_settings_and_input_are_named():
    with pytest.raises(ValueError, match="confirm_m"):
        ArpaCfg(confirm_m=6, confirm_n=5)
    with pytest.raises(ValueError, match="gate_chi2"):
        ArpaCfg(gate_chi2=0.0)
    tracker = ArpaTracker()
    tracker.update(10.0, np.zeros((0, 2)))
    with pytest.raises(ValueError, match="t_s"):
        tracker.update(5.0, np.zeros((0, 2)))
    with pytest.raises(ValueError, match="positions_n"):
        tracker.update(12.0, np.array([[np.nan, 0.0]]))
    assert tracker.t_s == 10.0  # rejected scans change nothing
