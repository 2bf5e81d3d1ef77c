"""LiDAR: scan pattern formulas, analytic ranges, labels, AirSim form, agreement with a 2-D caster."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _sensor_meshes import box, signed_volume

from asvsim.sensors.frames import BodyPose, SensorMount
from asvsim.sensors.lidar.config import LidarCfg
from asvsim.sensors.lidar.pattern import azimuths_rad, elevations_rad, ray_angles_rad, scan_pattern
from asvsim.sensors.lidar.sensor import Lidar
from asvsim.sensors.raycast import SceneCaster
from asvsim.world.scene import SceneObject, SemanticClass, TriangleMesh

ORIGIN = BodyPose.from_eta(np.zeros((1, 3)))


def test_box_helper_is_closed_and_outward():
    assert signed_volume(box((0, 0, 0), (2, 3, 4))) == pytest.approx(24.0)


def test_angles_follow_airsim_formulas_both_ends_included():
    cfg = LidarCfg(channels=5, measurements_per_cycle=7, horizontal_fov_start_rad=math.radians(-180),
                   horizontal_fov_end_rad=math.radians(180), vertical_fov_upper_rad=math.radians(-2),
                   vertical_fov_lower_rad=math.radians(-10))  # fmt: skip
    h = azimuths_rad(cfg)
    v = elevations_rad(cfg)
    np.testing.assert_allclose(np.degrees(h), [-180 + i * 360 / 6 for i in range(7)], atol=1e-12)
    np.testing.assert_allclose(np.degrees(v), [-2 - k * 8 / 4 for k in range(5)], atol=1e-12)
    az, el = ray_angles_rad(cfg)
    # ray index C * i + k: azimuth-major, channel-minor
    i, k = 3, 2
    assert az[5 * i + k] == pytest.approx(h[i]) and el[5 * i + k] == pytest.approx(v[k])
    _, dirs = scan_pattern(cfg)
    d = dirs[5 * i + k]
    np.testing.assert_allclose(d, [math.cos(v[k]) * math.cos(h[i]), math.cos(v[k]) * math.sin(h[i]), -math.sin(v[k])])
    np.testing.assert_allclose(np.linalg.norm(dirs, axis=1), 1.0)


def test_single_channel_and_single_measurement():
    cfg = LidarCfg(channels=1, measurements_per_cycle=1, horizontal_fov_start_rad=0.3, vertical_fov_upper_rad=0.1)
    np.testing.assert_allclose(azimuths_rad(cfg), [0.3])
    np.testing.assert_allclose(elevations_rad(cfg), [0.1])
    assert scan_pattern(cfg)[1].shape == (1, 3)


def test_range_to_wall_matches_geometry_to_1cm():
    # wall face at x = 30 m, sensor 2 m above the water at the origin, vessel heading 0
    mesh = box((30, -200, -20), (35, 200, 5))
    cfg = LidarCfg(channels=4, measurements_per_cycle=61, range_m=200, horizontal_fov_start_rad=math.radians(-60),
                   horizontal_fov_end_rad=math.radians(60), vertical_fov_upper_rad=math.radians(8),
                   vertical_fov_lower_rad=math.radians(-3), mount=SensorMount(p_bs_b=(0, 0, -2)))  # fmt: skip
    d = Lidar(cfg).measure(SceneCaster(mesh), ORIGIN, [SceneObject(0, "wall", SemanticClass.QUAY_WALL)])
    az, el = ray_angles_rad(cfg)
    expected = 30.0 / (np.cos(az) * np.cos(el))
    assert d.hit.all()
    np.testing.assert_allclose(d.ranges_m[0], expected, atol=0.01)
    np.testing.assert_allclose(d.points_n[0][:, 0], 30.0, atol=0.01)
    assert set(d.labels()) == {"wall"}
    assert (d.semantic[0] == SemanticClass.QUAY_WALL).all() and (d.instance_id[0] == 0).all()


def test_rotated_vessel_and_mount_yaw():
    # vessel heading 90 deg (east), lidar yawed +90 deg on the vessel: its x axis points south
    mesh = box((-45, -5, -10), (-40, 5, 5))
    cfg = LidarCfg(channels=1, measurements_per_cycle=1, vertical_fov_upper_rad=0.0, range_m=100,
                   mount=SensorMount(p_bs_b=(1.0, 0.0, -1.0), yaw_rad=math.pi / 2))  # fmt: skip
    pose = BodyPose.from_eta(np.array([[0.0, 0.0, math.pi / 2]]))
    d = Lidar(cfg).measure(SceneCaster(mesh), pose, [SceneObject(3, "block", SemanticClass.BUILDING)])
    # sensor at body (1, 0) -> world (0, 1); ray towards -x (south) hits x = -40
    np.testing.assert_allclose(d.p_ns_n[0], [0.0, 1.0, -1.0], atol=1e-12)
    assert d.ranges_m[0, 0] == pytest.approx(40.0, abs=0.01)
    np.testing.assert_allclose(d.points_s[0, 0], [40.0, 0.0, 0.0], atol=0.01)


def test_labels_follow_the_object_hit_and_airsim_form():
    mesh = TriangleMesh.concatenate([box((20, -5, -5), (22, 5, 5), 0), box((-5, 20, -5), (5, 22, 5), 1)])
    objs = [SceneObject(7, "north_block", SemanticClass.BUILDING), SceneObject(9, "east_boat", SemanticClass.VESSEL)]
    cfg = LidarCfg(channels=1, measurements_per_cycle=4, horizontal_fov_start_rad=0.0,
                   horizontal_fov_end_rad=math.radians(270), vertical_fov_upper_rad=0.0, range_m=50)  # fmt: skip
    d = Lidar(cfg).measure(SceneCaster(mesh), ORIGIN, objs, time_s=1.5)
    assert d.labels() == ["north_block", "east_boat", "out_of_range", "out_of_range"]
    np.testing.assert_array_equal(d.instance_id[0], [7, 9, -1, -1])
    np.testing.assert_array_equal(d.semantic[0], [SemanticClass.BUILDING, SemanticClass.VESSEL, 0, 0])
    a = d.to_airsim()
    assert a.point_cloud.dtype == np.float32 and a.point_cloud.shape == (12,)
    np.testing.assert_allclose(a.point_cloud[:6], [20, 0, 0, 0, 20, 0], atol=0.01)
    np.testing.assert_array_equal(a.point_cloud[6:], 0.0)
    assert a.groundtruth[2:] == ("out_of_range", "out_of_range")
    assert a.time_stamp_ns == 1_500_000_000
    assert np.isinf(d.ranges_m[0, 2:]).all() and np.isinf(d.points_n[0, 2:]).all()


def test_water_returns_optional():
    cfg = LidarCfg(channels=1, measurements_per_cycle=1, vertical_fov_upper_rad=math.radians(-30), range_m=50,
                   mount=SensorMount(p_bs_b=(0, 0, -3)))  # fmt: skip
    empty = SceneCaster(TriangleMesh.empty())
    assert not Lidar(cfg).measure(empty, ORIGIN, []).hit.any()
    wet = Lidar(LidarCfg(**{**cfg.__dict__, "water_returns": True})).measure(empty, ORIGIN, [])
    assert wet.ranges_m[0, 0] == pytest.approx(6.0)
    assert wet.labels() == ["water"] and wet.semantic[0, 0] == SemanticClass.WATER


def test_sensor_inside_a_solid_sees_beyond_it():
    inner = box((-2, -2, -4), (2, 2, 1), 0)  # the own hull, the sensor inside it
    outer = box((10, -50, -20), (12, 50, 5), 1)
    cfg = LidarCfg(channels=1, measurements_per_cycle=1, vertical_fov_upper_rad=0.0, range_m=100,
                   mount=SensorMount(p_bs_b=(0, 0, -1)))  # fmt: skip
    objs = [SceneObject(0, "own", SemanticClass.VESSEL), SceneObject(1, "quay", SemanticClass.QUAY_WALL)]
    d = Lidar(cfg).measure(SceneCaster(TriangleMesh.concatenate([inner, outer])), ORIGIN, objs)
    assert d.labels() == ["quay"] and d.ranges_m[0, 0] == pytest.approx(10.0, abs=0.01)


@pytest.mark.parametrize("merge_below", [0, 20_000])  # separate or merged Embree scenes
def test_dynamic_mesh_is_nearest_and_replaceable(merge_below):
    caster = SceneCaster(box((50, -10, -10), (52, 10, 5), 0), merge_below=merge_below)
    assert caster.merge == (merge_below > 0)
    cfg = LidarCfg(channels=1, measurements_per_cycle=1, vertical_fov_upper_rad=0.0, range_m=100)
    objs = [SceneObject(0, "quay", SemanticClass.QUAY_WALL), SceneObject(1, "boat", SemanticClass.VESSEL)]
    lidar = Lidar(cfg)
    caster.set_dynamic(box((20, -1, -2), (25, 1, 1), 1))
    assert lidar.measure(caster, ORIGIN, objs).labels() == ["boat"]
    caster.set_dynamic(box((60, -1, -2), (65, 1, 1), 1))
    assert lidar.measure(caster, ORIGIN, objs).labels() == ["quay"]
    caster.set_dynamic(None)
    assert lidar.measure(caster, ORIGIN, objs).ranges_m[0, 0] == pytest.approx(50.0)


def test_range_noise_statistics():
    mesh = box((40, -500, -50), (45, 500, 50))
    cfg = LidarCfg(channels=8, measurements_per_cycle=2000, range_m=100, horizontal_fov_start_rad=-0.05,
                   horizontal_fov_end_rad=0.05, vertical_fov_upper_rad=0.01, vertical_fov_lower_rad=-0.01,
                   generate_noise=True, min_noise_std_m=0.05, noise_distance_scale=3.0)  # fmt: skip
    d = Lidar(cfg, rng=np.random.default_rng(3)).measure(SceneCaster(mesh), ORIGIN, [SceneObject(0, "w", 4)])
    az, el = ray_angles_rad(cfg)
    err = d.ranges_m[0] - 40.0 / (np.cos(az) * np.cos(el))
    sigma = 0.05 * (1 + 40.0 / 100.0 * (3.0 - 1.0))
    assert abs(err.mean()) < 4 * sigma / math.sqrt(err.size)
    assert err.std() == pytest.approx(sigma, rel=0.05)
    with pytest.raises(ValueError, match="rng"):
        Lidar(cfg)


def _segment_caster_2d(o: np.ndarray, d: np.ndarray, segs: np.ndarray, max_r: float) -> np.ndarray:
    """Independent reference: nearest ray/segment intersection in the plane (inf when none)."""
    p, q = segs[:, 0], segs[:, 1]
    e = q - p
    denom = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]
    w = p[None] - o[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[..., 0] * e[None, :, 1] - w[..., 1] * e[None, :, 0]) / denom
        s = (w[..., 0] * d[:, None, 1] - w[..., 1] * d[:, None, 0]) / denom
    ok = (np.abs(denom) > 1e-12) & (t > 0) & (s >= 0) & (s <= 1) & (t <= max_r)
    return np.where(ok, t, np.inf).min(axis=1)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_embree_agrees_with_2d_segment_caster_on_random_worlds(seed):
    rng = np.random.default_rng(seed)
    meshes, segs = [], []
    for k in range(25):
        c = rng.uniform(-150, 150, 2)
        if np.hypot(*c) < 15:
            continue
        half = rng.uniform(1, 12, 2)
        lo, hi = c - half, c + half
        meshes.append(box((lo[0], lo[1], -10), (hi[0], hi[1], 3), k))
        corners = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
        segs += [[corners[i], corners[(i + 1) % 4]] for i in range(4)]
    cfg = LidarCfg(channels=1, measurements_per_cycle=3600, range_m=200, horizontal_fov_start_rad=-math.pi,
                   horizontal_fov_end_rad=math.pi, vertical_fov_upper_rad=0.0)  # fmt: skip
    pose = BodyPose.from_eta(np.array([[rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)]]))
    objs = [SceneObject(k, f"b{k}", SemanticClass.BUILDING) for k in range(25)]
    data = Lidar(cfg).measure(SceneCaster(TriangleMesh.concatenate(meshes)), pose, objs)
    o, dirs, _, _ = Lidar(cfg).rays_n(pose)
    ref = _segment_caster_2d(o[0, :, :2], dirs[0, :, :2], np.array(segs), 200.0)
    got = data.ranges_m[0]
    with np.errstate(invalid="ignore"):
        agree = (np.isinf(ref) & np.isinf(got)) | (np.abs(ref - got) < 1e-3)
    assert agree.mean() >= 0.995
    assert np.isfinite(ref).mean() > 0.3  # the world is not empty


def test_config_validation_and_airsim_settings():
    with pytest.raises(ValueError, match="channels"):
        LidarCfg(channels=0)
    with pytest.raises(ValueError, match="range_m"):
        LidarCfg(range_m=-1.0)
    with pytest.raises(ValueError, match="channel_elevations_rad"):
        LidarCfg(channels=2, channel_elevations_rad=(0.0,))
    cfg = LidarCfg.from_airsim_settings("lidar1", {
        "SensorType": 6, "Enabled": True, "NumberOfChannels": 1, "RotationsPerSecond": 1, "MeasurementsPerCycle": 450,
        "X": 0, "Y": 0, "Z": -3.2, "Yaw": 90, "VerticalFOVUpper": -2, "VerticalFOVLower": -3,
        "HorizontalFOVStart": -180, "HorizontalFOVEnd": 180, "GenerateNoise": False,
    })  # fmt: skip
    assert cfg.n_rays == 450 and cfg.update_period_s == 1.0
    assert cfg.mount.p_bs_b == (0.0, 0.0, -3.2) and cfg.mount.yaw_rad == pytest.approx(math.pi / 2)
    assert cfg.horizontal_fov_start_rad == pytest.approx(-math.pi) and cfg.range_m == 100.0
    with pytest.raises(ValueError, match="NumberOfChannels"):
        LidarCfg.from_airsim_settings("l", {"NumberOfChannels": 2.5})


def test_threaded_scene_cast_equals_serial_cast():
    """The chunked multi-threaded path returns exactly the single-threaded hits (ranges, labels, normals)."""
    rng = np.random.default_rng(4)
    meshes = []
    for k in range(30):
        c = rng.uniform(-100, 100, 2)
        half = rng.uniform(1, 8, 2)
        meshes.append(box((c[0] - half[0], c[1] - half[1], -8), (c[0] + half[0], c[1] + half[1], 2), k))
    mesh = TriangleMesh.concatenate(meshes)
    m = 3 * 65536 + 123  # several chunks and a ragged tail
    o = np.column_stack([rng.uniform(-5, 5, (m, 2)), np.full(m, -3.0)])
    d = rng.normal(size=(m, 3))
    r = rng.uniform(5.0, 300.0, m)
    serial = SceneCaster(mesh).cast(o, d, r, water=True, normals=True)
    threaded = SceneCaster(mesh, threads=2)
    try:
        par = threaded.cast(o, d, r, water=True, normals=True)
        scalar = threaded.cast(o, d, 150.0)
    finally:
        threaded.close()
    assert np.array_equal(serial.distance, par.distance) and np.array_equal(serial.object_index, par.object_index)
    assert np.array_equal(serial.normal_n, par.normal_n)
    assert 0.05 < np.isfinite(par.distance).mean() < 0.95  # rays both hit and miss
    ref = SceneCaster(mesh).cast(o, d, 150.0)
    assert np.array_equal(ref.distance, scalar.distance) and np.array_equal(ref.object_index, scalar.object_index)
