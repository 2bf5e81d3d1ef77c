"""Traffic spawning and motion: determinism, free water, separation, kinematics."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import Polygon

from asvsim.world.pcg import generate_port
from asvsim.world.traffic import TrafficConfig, spawn_traffic


def _spawn(seed, **kw):
    port = generate_port(segments=10, seed=1)
    cfg = TrafficConfig(**kw)
    return port, spawn_traffic(port.scene, port.centre_n, cfg, np.random.default_rng(seed))


def test_deterministic_and_seed_dependent():
    _, a = _spawn(4)
    _, b = _spawn(4)
    _, c = _spawn(5)
    assert [o.name for o in a] == ["buoy_0", "buoy_1", "buoy_2", "buoy_3", "traffic_vessel_0", "traffic_vessel_1"]
    assert all(np.array_equal(x.eta0_n, y.eta0_n) and x.speed_mps == y.speed_mps for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0].eta0_n, c[0].eta0_n)


@pytest.mark.parametrize("seed", range(20))
def test_spawned_in_free_water_and_apart(seed):
    port, objs = _spawn(seed, static=5, dynamic=3, min_separation_m=2.0)
    water = port.scene.free_water()
    polys = [Polygon(o.footprint_at(0.0)) for o in objs]
    for p in polys:
        assert water.contains(p)
    for i in range(len(polys)):
        for j in range(i + 1, len(polys)):
            assert polys[i].distance(polys[j]) >= 2.0 - 1e-9
    start = port.centre_n[0]
    assert all(np.hypot(*(o.eta0_n[:2] - start)) > 20.0 - 10.0 - 1e-9 for o in objs)


def test_motion_straight_and_waypoints():
    _, objs = _spawn(2, static=1, dynamic=1, speed_mps=(1.5, 1.5))
    buoy, boat = objs
    assert np.array_equal(buoy.pose_at(100.0), buoy.pose_at(0.0))
    p0, p10 = boat.pose_at(0.0), boat.pose_at(10.0)
    assert np.hypot(*(p10[:2] - p0[:2])) == pytest.approx(15.0)
    assert math.atan2(p10[1] - p0[1], p10[0] - p0[0]) == pytest.approx(p0[2])
    port, objs = _spawn(2, static=0, dynamic=1, motion="waypoints", speed_mps=(2.0, 2.0))
    boat = objs[0]
    wp = boat.waypoints_n
    assert np.allclose(wp[-1], port.centre_n[-1])
    total = np.sum(np.hypot(*np.diff(wp, axis=0).T))
    assert np.allclose(boat.pose_at(total / 2.0)[:2], wp[-1])  # reaches the end, then turns back
    assert np.allclose(boat.pose_at(total)[:2], wp[0])


def test_impossible_traffic_raises():
    port = generate_port(segments=2, seed=0, length_m=(30.0, 30.0))
    with pytest.raises(ValueError, match="static=50"):
        spawn_traffic(port.scene, port.centre_n, TrafficConfig(static=50, min_separation_m=10.0, max_tries=50),
                      np.random.default_rng(0))  # fmt: skip
    with pytest.raises(ValueError, match="speed_mps"):
        TrafficConfig(speed_mps=(2.0, 1.0))
