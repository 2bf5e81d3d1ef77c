"""Lekkas & Fossen path-following errors on analytic paths equal their closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.planning.metrics import circle_errors, segment_errors, summarize, waypoint_errors


def test_straight_line_recovers_path_frame_coordinates():
    rng = np.random.default_rng(3)
    a = np.array([10.0, -4.0])
    alpha = math.radians(35.0)
    t = np.array([math.cos(alpha), math.sin(alpha)])
    n = np.array([-math.sin(alpha), math.cos(alpha)])  # starboard of the path direction in NED
    s_true = rng.uniform(-20, 120, 200)
    e_true = rng.uniform(-30, 30, 200)
    dpsi = rng.uniform(-3, 3, 200)
    p = a + s_true[:, None] * t + e_true[:, None] * n
    err = segment_errors(p, alpha + dpsi, a, a + 100.0 * t)
    np.testing.assert_allclose(err.along_track_m, s_true, atol=1e-9)
    np.testing.assert_allclose(err.along_track_error_m, s_true - 100.0, atol=1e-9)
    np.testing.assert_allclose(err.cross_track_m, e_true, atol=1e-9)
    np.testing.assert_allclose(err.heading_error_rad, dpsi, atol=1e-12)


def test_parallel_track_has_constant_offset_and_sign_convention():
    # path due north; a vessel 3 m east (starboard) of it, steering 10 deg to starboard
    x = np.linspace(0, 50, 11)
    p = np.stack([x, np.full_like(x, 3.0)], axis=1)
    err = segment_errors(p, np.full_like(x, math.radians(10)), [0.0, 0.0], [100.0, 0.0])
    np.testing.assert_allclose(err.cross_track_m, 3.0)
    np.testing.assert_allclose(err.heading_error_rad, math.radians(10))
    s = summarize(err)
    assert s["max_cross_track_m"] == pytest.approx(3.0) and s["rms_cross_track_m"] == pytest.approx(3.0)
    assert s["max_heading_error_deg"] == pytest.approx(10.0)


@pytest.mark.parametrize("clockwise", [True, False])
def test_circle_concentric_track(clockwise):
    c, radius, offset = np.array([5.0, 7.0]), 40.0, 2.5
    theta = np.linspace(-3.0, 3.0, 50)
    p = c + (radius + offset) * np.stack([np.cos(theta), np.sin(theta)], axis=1)
    sign = 1.0 if clockwise else -1.0
    tangent = theta + sign * math.pi / 2  # heading along the circle in the direction of travel
    err = circle_errors(p, tangent + 0.1, c, radius, clockwise=clockwise)
    # outside the circle is to port when turning to starboard (clockwise), to starboard otherwise
    np.testing.assert_allclose(err.cross_track_m, -sign * offset, atol=1e-9)
    np.testing.assert_allclose(err.heading_error_rad, 0.1, atol=1e-12)
    arc = np.mod(sign * theta, 2 * math.pi) * radius
    np.testing.assert_allclose(err.along_track_m, arc, atol=1e-9)


def test_circle_matches_segment_errors_locally():
    # at the closest point the circle's path frame is the tangent line's
    c, radius = np.array([0.0, 0.0]), 100.0
    p = np.array([[0.0, -97.0]])  # west of the centre, 3 m inside
    circ = circle_errors(p, np.array([0.2]), c, radius, clockwise=True)
    # clockwise at theta = -90 deg (west) the path heads north: tangent line x from -1 to +1 at y=-100
    seg = segment_errors(p, np.array([0.2]), [-1.0, -100.0], [1.0, -100.0])
    np.testing.assert_allclose(circ.cross_track_m, seg.cross_track_m, atol=1e-9)
    np.testing.assert_allclose(circ.heading_error_rad, seg.heading_error_rad, atol=1e-12)


def test_waypoint_errors_follow_active_leg():
    path = np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 100.0]])
    p = np.array([[50.0, 2.0], [95.0, 50.0], [99.0, 120.0]])
    err = waypoint_errors(p, np.zeros(3), path, np.array([1, 2, 5]))
    np.testing.assert_allclose(err.cross_track_m, [2.0, 5.0, 1.0])  # leg 2 runs east: starboard is south
    np.testing.assert_allclose(err.heading_error_rad, [0.0, -math.pi / 2, -math.pi / 2])
    with pytest.raises(ValueError, match="path_n"):
        waypoint_errors(p, np.zeros(3), path[:1], np.array([1, 1, 1]))
