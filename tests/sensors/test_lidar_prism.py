"""`PrismLidar`, the 2.5-D LiDAR backend: analytic prisms, the fast path against the full one, and
agreement with the Embree LiDAR in a PCG port with traffic."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.sensors.lidar.prism import PrismLidar

EL = np.radians(np.linspace(-2.0, -10.0, 8))  # top channel first


def _box(x0: float, x1: float, y0: float, y1: float) -> tuple[np.ndarray, np.ndarray]:
    p = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], float)
    return p, np.roll(p, -1, axis=0)


def _scan(lid: PrismLidar, box: tuple, z_top: float, z_bottom: float, z0: float = -1.0):
    p, q = box
    env = np.zeros(4, np.int64)
    t_in, t_out = lid.crossings(np.zeros((1, 2)), np.zeros(1), p, q, env, env, 1)
    zt, zb = np.array([[z_top]]), np.array([[z_bottom]])
    full = lid.planar_ranges(t_in, t_out, zt, zb, z0).reshape(1, lid.measurements, lid.channels)
    return t_in, t_out, full, lid.planar_min_ranges(t_in, t_out, zt, zb, z0)


def test_tall_prism_ahead_seen_by_the_channels_that_reach_it():
    lid = PrismLidar(450, EL, 1000.0)
    t_in, t_out, full, fast = _scan(lid, _box(20.0, 30.0, -5.0, 5.0), z_top=-3.0, z_bottom=2.0)
    bow = int(np.argmin(np.abs(lid.azimuth)))  # the ray nearest ahead (0.4 deg off: 449 steps)
    d_in, d_out = 20.0 / math.cos(lid.azimuth[bow]), 30.0 / math.cos(lid.azimuth[bow])
    np.testing.assert_allclose([t_in[0, 0, bow], t_out[0, 0, bow]], [d_in, d_out], rtol=1e-12)
    # channel c passes below the bottom (2 m) at (2 + 1) / tan(-e_c): -2 deg reaches 85.9 m, -10 deg only 17 m
    reach = 3.0 / np.tan(-EL)
    expect = np.where(reach >= d_in, d_in, np.inf)
    np.testing.assert_allclose(full[0, bow], expect, rtol=1e-12)
    assert np.isinf(expect[-1]) and np.isfinite(expect[0])
    assert fast[0, bow] == full[0, bow].min()
    # the edge at 45 deg: x = 20, y = 5 -> rays up to atan(5 / 20) = 14.04 deg see the face x = 20
    side = bow + int(10.0 / (360.0 / 449))
    assert math.isclose(fast[0, side], 20.0 / math.cos(lid.azimuth[side]), rel_tol=1e-12)
    assert np.isinf(fast[0, 0]) and np.isinf(fast[0, -1])  # astern: nothing


def test_low_prism_only_the_steep_channels_hit_it():
    lid = PrismLidar(450, EL, 1000.0)
    # top 0.5 m above the water, the sensor 1 m: ray c reaches depth -0.5 at 0.5 / tan(-e_c)
    _, _, full, fast = _scan(lid, _box(5.0, 8.0, -2.0, 2.0), z_top=-0.5, z_bottom=1.0)
    bow = int(np.argmin(np.abs(lid.azimuth)))
    c = math.cos(lid.azimuth[bow])
    ta = 0.5 / np.tan(-EL)
    hit = np.maximum(5.0 / c, ta)
    tb = 2.0 / np.tan(-EL)
    expect = np.where((hit <= 8.0 / c) & (hit <= tb), hit, np.inf)
    np.testing.assert_allclose(full[0, bow], expect, rtol=1e-12)
    assert np.isinf(expect[0]) and np.isfinite(expect[-1])  # the -2 deg channel passes over it
    assert fast[0, bow] == full[0, bow].min()


def test_fast_path_equals_full_min_over_channels_random():
    lid = PrismLidar(450, EL, 300.0)
    rng = np.random.default_rng(0)
    n, k, u = 4, 6, lid.unique
    t_in = np.where(rng.random((n, k, u)) < 0.5, rng.uniform(1.0, 400.0, (n, k, u)), np.inf)
    t_out = t_in + rng.uniform(0.0, 30.0, (n, k, u))
    z_top = rng.uniform(-3.0, 0.5, (n, k))
    z_bottom = z_top + rng.uniform(0.1, 5.0, (n, k))
    full = lid.planar_ranges(t_in, t_out, z_top, z_bottom, -1.0).reshape(n, lid.measurements, -1).min(axis=2)
    fast = lid.planar_min_ranges(t_in, t_out, z_top, z_bottom, -1.0)
    np.testing.assert_array_equal(fast, full)
    assert np.isfinite(fast).any() and np.isinf(fast).any()
    np.testing.assert_array_equal(fast[:, -1], fast[:, 0])  # +180 deg repeats -180 deg


def test_scan_objects_agrees_with_embree_in_a_pcg_port_with_traffic():
    from asvsim.sensors.frames import BodyPose, SensorMount
    from asvsim.sensors.lidar.config import LidarCfg
    from asvsim.sensors.lidar.sensor import Lidar
    from asvsim.sensors.world_view import CasterCache
    from asvsim.sim import Simulator

    cfg = LidarCfg(
        name="lidar", channels=8, measurements_per_cycle=450, range_m=1000.0, rotations_per_s=4.0,
        horizontal_fov_start_rad=-math.pi, horizontal_fov_end_rad=math.pi, vertical_fov_upper_rad=math.radians(-2),
        vertical_fov_lower_rad=math.radians(-10), mount=SensorMount(p_bs_b=(0.0, 0.0, -1.0)),
    )  # fmt: skip
    sim = Simulator.from_scenario("pcg_port", seed=3)
    ego = sim.vessel_names[0]
    sim.set_controls(ego, [0.6, 0.6], [0.52, 0.5])
    prism = PrismLidar.from_cfg(cfg)
    embree = Lidar(cfg, casters=CasterCache())
    hits = 0
    for _ in range(4):
        sim.step(300)
        eta = sim.vessel_state(ego).eta_n
        objs = [o for o in sim.all_objects() if o.name != ego]
        got = prism.scan_objects(eta, objs, z0=-1.0)
        data = embree.measure(embree.casters.for_sim(sim), BodyPose.from_eta(eta[None, :]), sim.all_objects(),
                              time_s=sim.time_s)  # fmt: skip
        planar = np.where(np.isfinite(data.ranges_m), np.hypot(data.points_s[..., 0], data.points_s[..., 1]), np.inf)
        ref = planar.reshape(-1)[: 450 * 8].reshape(450, 8).min(axis=1)
        both = np.isfinite(ref) & np.isfinite(got)
        assert np.array_equal(np.isfinite(ref), np.isfinite(got))
        np.testing.assert_allclose(got[both], ref[both], rtol=1e-5, atol=5e-3)
        hits += int(both.sum())
    assert hits > 1000


def test_prism_backend_of_any_lidar_matches_embree_in_a_simulator():
    """`LidarCfg(backend="prism")` on a Simulator vessel: the same returns as the Embree LiDAR."""
    from dataclasses import replace

    from asvsim.envs.config import paper_lidar
    from asvsim.sensors.lidar import Lidar
    from asvsim.sim import Simulator

    cfg = paper_lidar()
    sim = Simulator.from_scenario("pcg_port", seed=0)
    ego = sim.vessel_names[0]
    embree = Lidar(replace(cfg, name="embree"))
    prism = Lidar(replace(cfg, name="prism", backend="prism"))
    sim.attach_sensor(ego, embree)
    sim.attach_sensor(ego, prism)
    sim.set_controls(ego, 0.6, 0.55)
    for _ in range(3):
        sim.step(150)
        a, b = embree.data, prism.data
        assert a is not None and b is not None and a.time_s == b.time_s
        hit_a, hit_b = np.isfinite(a.ranges_m), np.isfinite(b.ranges_m)
        assert hit_a.sum() > 100
        assert np.array_equal(hit_a, hit_b)
        np.testing.assert_allclose(b.ranges_m[hit_b], a.ranges_m[hit_a], atol=1e-3)
        np.testing.assert_allclose(b.points_n[hit_b], a.points_n[hit_a], atol=1e-3)
        assert np.array_equal(a.instance_id, b.instance_id) and np.array_equal(a.semantic, b.semantic)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"horizontal_fov_start_rad": -1.0}, "full-circle scan"),
        ({"water_returns": True}, "no water returns"),
        ({"vertical_fov_upper_rad": 0.2}, "downward channels"),
        ({"backend": "raytrace"}, "must be one of embree, prism"),
    ],
)
def test_prism_backend_refuses_what_it_cannot_scan(changes, message):
    from dataclasses import replace

    from asvsim.envs.config import paper_lidar

    with pytest.raises(ValueError, match=message):
        replace(paper_lidar(), **({"backend": "prism"} | changes))
