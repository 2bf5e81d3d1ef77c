"""Packet tracing (`rtcIntersect8` from a compiled loop) against analytic hits and embreex's single rays."""

from __future__ import annotations

import math

import numpy as np
import pytest
from tests.sensors._sensor_meshes import box

from asvsim.sensors import embree_packets
from asvsim.sensors.frames import BodyPose, SensorMount
from asvsim.sensors.lidar.config import LidarCfg
from asvsim.sensors.lidar.sensor import Lidar
from asvsim.sensors.raycast import MISS_INDEX, MeshCaster
from asvsim.world.environments import load_world
from asvsim.world.scene import TriangleMesh

pytestmark = pytest.mark.skipif(not embree_packets.available(), reason="Embree library of embreex not found")


def test_partial_packets_hit_a_box_at_the_analytic_distance() -> None:
    """13 rays (one full packet of 8 and a partial one of 5) from x = 0 towards a box face at x = 10."""
    mesh = box((10.0, -50.0, -50.0), (20.0, 50.0, 50.0), object_index=3)
    caster = MeshCaster(mesh, packets=True)
    assert caster.packets
    y = np.linspace(-40.0, 40.0, 13)
    d = np.column_stack([np.full(13, 10.0), y, np.zeros(13)])
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    hits = caster.cast(np.zeros((13, 3)), d, 1000.0, normals=True)
    np.testing.assert_allclose(hits.distance, np.hypot(10.0, y), rtol=1e-6)
    np.testing.assert_array_equal(hits.object_index, 3)
    np.testing.assert_allclose(hits.normal_n, np.tile([-1.0, 0.0, 0.0], (13, 1)), atol=1e-12)
    # rays pointing away, and rays whose range ends before the face, miss
    away = caster.cast(np.zeros((11, 3)), -d[:11], 1000.0)
    short = caster.cast(np.zeros((13, 3)), d, 9.0)
    for h in (away, short):
        assert not h.hit.any()
        np.testing.assert_array_equal(h.object_index, MISS_INDEX)


def test_ray_inside_a_box_skips_its_back_face_as_before() -> None:
    inner = box((-5.0, -5.0, -5.0), (5.0, 5.0, 5.0), object_index=1)
    outer = box((30.0, -50.0, -50.0), (40.0, 50.0, 50.0), object_index=2)
    caster = MeshCaster(TriangleMesh.concatenate([inner, outer]), packets=True)
    hits = caster.cast(np.zeros((9, 3)), np.tile([1.0, 0.0, 0.0], (9, 1)), 100.0)
    np.testing.assert_allclose(hits.distance, 30.0, rtol=1e-6)
    np.testing.assert_array_equal(hits.object_index, 2)


def test_packets_agree_with_embreex_single_rays_on_a_port_scan() -> None:
    scene = load_world("port")
    mesh = scene.static_mesh()
    lidar = Lidar(LidarCfg(channels=32, measurements_per_cycle=2048, range_m=1000.0,
                           vertical_fov_upper_rad=math.radians(10), vertical_fov_lower_rad=math.radians(-15),
                           mount=SensorMount(p_bs_b=(0.0, 0.0, -5.0))))  # fmt: skip
    o, d, _, _ = lidar.rays_n(BodyPose.from_eta(np.array([[0.0, 0.0, 0.3]])))
    o, d = o.reshape(-1, 3), d.reshape(-1, 3)
    packet = MeshCaster(mesh, packets=True).cast(o, d, 1000.0, normals=True)
    single = MeshCaster(mesh, packets=False).cast(o, d, 1000.0, normals=True)
    assert 0.2 < packet.hit.mean() < 0.95  # the scan sees both the port and open sky
    same = packet.object_index == single.object_index
    # Embree's 8-wide and single-ray kernels may differ only for rays grazing a shared edge
    assert (~same).sum() <= len(o) * 1e-4
    both = same & packet.hit
    np.testing.assert_allclose(packet.distance[both], single.distance[both], rtol=2e-6)
    np.testing.assert_array_equal(np.isinf(packet.distance[same]), np.isinf(single.distance[same]))


def test_switch_off_falls_back_to_embreex(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(embree_packets.ENV_SWITCH, "0")
    assert not embree_packets.available()
    caster = MeshCaster(box((1.0, -1.0, -1.0), (2.0, 1.0, 1.0)))
    assert not caster.packets
    assert caster.cast(np.zeros((1, 3)), np.array([[1.0, 0.0, 0.0]]), 10.0).distance[0] == pytest.approx(1.0)


def test_closed_scene_and_empty_mesh_are_refused() -> None:
    scene = embree_packets.PacketScene(np.eye(3), np.array([[0, 1, 2]]))
    scene.close()
    with pytest.raises(RuntimeError, match="after close"):
        scene.run(np.zeros((1, 3), np.float32), np.ones((1, 3), np.float32), np.ones(1, np.float32))
    with pytest.raises(ValueError, match="triangles: at least one"):
        embree_packets.PacketScene(np.eye(3), np.zeros((0, 3)))
