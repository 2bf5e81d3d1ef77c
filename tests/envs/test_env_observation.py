"""Observation of the port-navigation task: layout, units and frames against the docstring table."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import shapely

from asvsim.envs import observation as ob
from asvsim.envs.episode import make_world
from asvsim.envs.vector import PortNavigationVectorEnv
from asvsim.world.scene import SemanticClass


def test_layout_names_and_size():
    names = ob.obs_names(2)
    assert len(names) == ob.obs_size(2) == 54  # the paper's 54 values
    assert names[:16] == ob.OBS_NAMES_KINEMATIC
    assert names[16:18] == ("prev_action_0", "prev_action_1")
    assert names[18] == "lidar_0" and names[-1] == "lidar_35"
    assert ob.obs_size(3) == 55 and len(ob.obs_names(3, sectors=12)) == 31
    # Every name of the table in the module docstring, in order, with its unit.
    table = ob.__doc__[ob.__doc__.index("=======") :]
    at = 0
    units = {"prev_wp_dx": "m", "wp_dist": "m", "heading_error": "rad", "u": "m/s", "u_dot": "m/s^2"}
    for name in ob.OBS_NAMES_KINEMATIC:
        m = re.compile(rf"(?<![\w_]){name}(?![\w_])").search(table, at)
        assert m is not None, name
        at = m.end()
        if name in units:
            rest = [t.strip(",") for t in table[at:].split("\n")[0].split()]
            unit = next(t for t in rest if t and t not in ob.OBS_NAMES_KINEMATIC)
            assert unit == units[name], name


def test_port_observation_hand_built_values():
    psi = math.radians(30.0)
    eta = np.array([[10.0, 20.0, psi]])
    nu = np.array([[1.5, -0.2, 0.05]])
    nu_dot = np.array([[0.1, 0.3, -0.02]])
    prev, cur, nxt = np.array([[10.0, 10.0]]), np.array([[13.0, 24.0]]), np.array([[10.0, 60.0]])
    act = np.array([[0.6, 0.51]])
    lidar = np.arange(36, dtype=float)[None] + 100.0
    o = ob.port_observation(eta, nu, nu_dot, prev, cur, nxt, act, lidar)[0]
    assert o.dtype == np.float32 and o.shape == (54,)
    np.testing.assert_allclose(o[0:3], [0.0, -10.0, 10.0], atol=1e-6)
    np.testing.assert_allclose(o[3:6], [3.0, 4.0, 5.0], atol=1e-6)
    np.testing.assert_allclose(o[6:9], [0.0, 40.0, 40.0], atol=1e-5)
    # bearing of (3, 4) from north, clockwise: atan2(4, 3) = 53.13 deg; minus psi = 30 deg
    np.testing.assert_allclose(o[9], math.atan2(4.0, 3.0) - psi, atol=1e-6)
    np.testing.assert_allclose(o[10:12], [0.5, math.cos(psi)], atol=1e-6)
    np.testing.assert_allclose(o[12:14], [1.5, -0.2], atol=1e-6)
    np.testing.assert_allclose(o[14:16], [0.1, -0.02], atol=1e-6)  # surge and yaw accelerations (not sway)
    np.testing.assert_allclose(o[16:18], [0.6, 0.51], atol=1e-6)
    np.testing.assert_allclose(o[18:], lidar[0], atol=1e-4)


def test_heading_error_wraps_to_half_open_interval():
    eta = np.array([[0.0, 0.0, math.radians(170.0)], [0.0, 0.0, math.radians(-170.0)]])
    wp = np.array([[-10.0, -1.0], [-10.0, 1.0]])  # bearings about -174 and +174 deg
    o = ob.port_observation(eta, np.zeros((2, 3)), np.zeros((2, 3)), wp, wp, wp, np.zeros((2, 2)), np.zeros((2, 36)))
    err = o[:, 9]
    assert np.all(np.abs(err) < math.radians(20.0))
    assert err[0] > 0 > err[1]  # the waypoint is clockwise (starboard) of a 170 deg heading
    assert ob.wrap_angle(np.array([math.pi]))[0] == pytest.approx(math.pi)
    assert ob.wrap_angle(np.array([-math.pi]))[0] == pytest.approx(math.pi)


def test_waypoint_triplet_start_and_goal_repeat():
    wps = np.array([[[10.0, 0.0], [20.0, 0.0], [30.0, 0.0]]] * 3)
    start = np.zeros((3, 2)) - 5.0
    prev, cur, nxt = ob.waypoint_triplet(wps, np.array([3, 3, 3]), np.array([0, 1, 5]), start)
    np.testing.assert_array_equal(prev, [[-5.0, -5.0], [10.0, 0.0], [20.0, 0.0]])
    np.testing.assert_array_equal(cur, [[10.0, 0.0], [20.0, 0.0], [30.0, 0.0]])
    np.testing.assert_array_equal(nxt, [[20.0, 0.0], [30.0, 0.0], [30.0, 0.0]])


def test_pool_sectors_min_and_sector_convention():
    az = np.linspace(-math.pi, math.pi, 37)[:-1] + 0.01  # one ray per sector, just after its start
    ranges = np.full((1, 36), np.inf)
    ranges[0, 18] = 12.0  # the ray just starboard of the bow: sector 18 spans [0, 10) deg
    ranges[0, 0] = 2000.0  # beyond the range: clipped
    out = ob.pool_sectors(ranges, az, 36, 1000.0)
    assert out[0, 18] == 12.0 and out[0, 0] == 1000.0 and out[0, 5] == 1000.0
    assert ob.sector_index(np.array([-math.pi, -1e-6, 0.0, math.pi]), 36).tolist() == [0, 17, 18, 35]
    with pytest.raises(ValueError, match="ordered"):
        ob.pool_sectors(ranges, az[::-1], 36, 1000.0)
    with pytest.raises(ValueError, match="hold no ray"):
        ob.pool_sectors(np.ones((1, 2)), np.array([0.0, 0.1]), 36, 1000.0)


def test_env_observation_matches_state_and_lidar_sees_the_quay():
    """Observation entries of a running env against its state; the nearest LiDAR sector against geometry."""
    venv = PortNavigationVectorEnv(2)
    venv.reset(seed=11)
    act = np.array([[0.5, 0.51], [0.3, 0.49]], np.float32)
    for _ in range(12):
        obs, *_ = venv.step(act)
    for i in range(2):
        st = venv.state(i)
        o = obs[i]
        x, y, psi = st["eta_n"]
        world = make_world(venv.cfg, st["plan"].world_seed, st["plan"].segments)
        wp = world.waypoints_n[st["waypoint"]]
        np.testing.assert_allclose(o[3:5], wp - [x, y], atol=1e-3)
        np.testing.assert_allclose(o[5], math.hypot(*(wp - [x, y])), atol=1e-3)
        np.testing.assert_allclose(o[10:12], [math.sin(psi), math.cos(psi)], atol=1e-6)
        np.testing.assert_allclose(o[12:14], st["nu_b"][:2], atol=1e-5)
        np.testing.assert_allclose(o[16:18], act[i], atol=1e-6)
        lidar = o[18:]
        assert np.all((lidar > 0) & (lidar <= 1000.0))
        quay = next(ob_ for ob_ in world.port.scene.objects if ob_.semantic == SemanticClass.QUAY_WALL)
        ring = shapely.LinearRing(quay.holes_n[0])
        d_quay = ring.distance(shapely.Point(x, y))
        near = shapely.ops.nearest_points(ring, shapely.Point(x, y))[0]
        d_traffic = min(
            (shapely.Polygon(t.footprint_at(st["time_s"])).distance(shapely.Point(x, y)) for t in st["traffic"]),
            default=np.inf,
        )
        # Every return lies on an obstacle: no sector is nearer than the nearest obstacle ...
        assert lidar.min() >= min(d_quay, d_traffic) - 1e-3
        if d_quay < d_traffic:
            # ... and the quay's nearest point is seen (0.8 deg ray spacing), in the sector of its bearing.
            assert lidar.min() <= d_quay + 0.2
            bearing = ob.wrap_angle(np.array([math.atan2(near.y - y, near.x - x) - psi]))
            j = ob.sector_index(bearing, 36)[0]
            assert lidar[j] <= d_quay + 0.2
