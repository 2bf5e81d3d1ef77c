"""Scene model: meshes are closed with outward normals, depth interpolation, hash stability."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.world.scene import (
    Bathymetry,
    Scene,
    SceneObject,
    SemanticClass,
    extrude,
    hull_footprint,
    hull_mesh,
)


def signed_volume(m) -> float:
    v = m.vertices_n[m.triangles]
    return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)


def test_extrude_volume_with_hole_and_nonconvex():
    outer = np.array([[0, 0], [20, 0], [20, 10], [10, 4], [0, 10]], float)  # non-convex (notch)
    hole = np.array([[2, 1], [4, 1], [4, 3], [2, 3]], float)
    m = extrude(outer, -2.0, 3.0, object_index=7, holes_n=[hole])
    area = 20 * 10 - 0.5 * 20 * 6 - 4
    assert signed_volume(m) == pytest.approx(area * 5.0)
    assert set(m.object_index.tolist()) == {7}
    # Closed surface: the vector area vanishes.
    v = m.vertices_n[m.triangles]
    assert np.allclose(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]).sum(axis=0), 0.0, atol=1e-9)


def test_extrude_top_faces_up_in_ned():
    m = extrude(np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float), -1.0, 0.5)
    v = m.vertices_n[m.triangles]
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    top = np.all(v[:, :, 2] == -1.0, axis=1)
    assert top.any() and np.all(n[top, 2] < 0)  # NED: up is -z


def test_extrude_rejects_bad_z():
    with pytest.raises(ValueError, match="z_top"):
        extrude(np.array([[0, 0], [1, 0], [1, 1]], float), 1.0, 0.0)


@pytest.mark.parametrize("psi", [0.0, 0.7, -2.5, math.pi])
def test_hull_mesh_volume_and_pose(psi):
    L, B = 12.0, 4.0
    m = hull_mesh(L, B, 2.0, np.array([5.0, -3.0, psi]), draft=1.0, object_index=3)
    area = L * B - 0.5 * (0.25 * L) * B
    assert signed_volume(m) == pytest.approx(area * 3.0)
    fp = hull_footprint(L, B, np.array([5.0, -3.0, psi]))
    bow = np.array([5 + 0.5 * L * math.cos(psi), -3 + 0.5 * L * math.sin(psi)])
    assert np.min(np.hypot(*(fp - bow).T)) < 1e-9


def test_hull_footprint_batched_matches_single():
    eta = np.array([[0, 0, 0.1], [3, 4, -1.0]])
    both = hull_footprint(10, 3, eta, shape="box")
    assert both.shape == (2, 4, 2)
    assert np.allclose(both[1], hull_footprint(10, 3, eta[1], shape="box"))


def test_bathymetry_bilinear_and_clamped():
    d = np.array([[1.0, 3.0], [5.0, 7.0]])  # depth = 1 + 4*x/10 + 2*y/10 on a 10 m cell
    b = Bathymetry((0.0, 0.0), 10.0, d)
    xy = np.array([[0, 0], [10, 10], [5, 5], [2.5, 7.5], [-100, 0], [100, 100]], float)
    exp = 1 + 0.4 * np.clip(xy[:, 0], 0, 10) + 0.2 * np.clip(xy[:, 1], 0, 10)
    assert np.allclose(b.depth_at(xy), exp)
    with pytest.raises(ValueError, match="depth_m"):
        Bathymetry((0.0, 0.0), 1.0, np.array([[1.0, -1.0], [1.0, 1.0]]))


def _scene(dx: float = 0.0) -> Scene:
    water = np.array([[0, 0], [100, 0], [100, 40], [0, 40]], float)
    quay = SceneObject(
        1,
        "quay",
        SemanticClass.QUAY_WALL,
        np.array([[0, 40], [100, 40], [100, 45], [0, 45]]) + [dx, 0],
        -2.0,
        8.0,
    )
    deck = SceneObject(
        2, "bridge", SemanticClass.BRIDGE, np.array([[50, 0], [55, 0], [55, 40], [50, 40]], float), -7.0, -5.0
    )
    return Scene("t", (quay, deck), water, depth=6.0)


def test_scene_hash_stable_and_sensitive():
    a, b = _scene(), _scene()
    assert a.geometry_hash() == b.geometry_hash()
    assert a.geometry_hash() != _scene(dx=0.01).geometry_hash()
    assert a.geometry_hash() == _scene(dx=0.0001).geometry_hash()  # below the mm rounding
    # A fixed value guards against accidental changes of the hashed representation.
    assert a.geometry_hash() == "c661540e7a096fbbe7fd51c5057213dbd7dfeca5a67447e722a121c9d019865f"


def test_scene_free_water_bridge_clearance():
    s = _scene()
    low = s.free_water(max_z=-4.0)  # hull 4 m above water: fits under the 5 m clearance
    high = s.free_water(max_z=-6.0)  # 6 m air draft: the deck blocks
    assert low.area == pytest.approx(100 * 40)
    assert high.area == pytest.approx(100 * 40 - 5 * 40)
    assert s.depth_at(np.zeros((3, 2))).tolist() == [6.0, 6.0, 6.0]


def test_scene_static_mesh_indices_and_lookups():
    s = _scene()
    m = s.static_mesh()
    assert set(m.object_index.tolist()) == {0, 1}
    assert signed_volume(m) == pytest.approx(100 * 5 * 10 + 5 * 40 * 2)
    assert s.object_by_name("bridge").instance_id == 2
    assert s.object_by_id(1).name == "quay"
    with pytest.raises(KeyError, match="nope"):
        s.object_by_name("nope")
    w = s.water_mesh()
    assert np.all(w.vertices_n[:, 2] == 0) and set(w.object_index.tolist()) == {-1}
    s2 = s.with_objects(
        [SceneObject(0, "buoy", SemanticClass.BUOY, np.array([[10, 10], [11, 10], [11, 11]], float), -1, 1)]
    )
    assert s2.object_by_name("buoy").instance_id == 3


def test_scene_rejects_duplicate_names():
    o = SceneObject(1, "a", SemanticClass.LAND)
    with pytest.raises(ValueError, match="unique"):
        Scene("x", (o, SceneObject(2, "a", SemanticClass.LAND)), np.zeros((0, 2)))


def test_water_object_matches_water_mesh():
    s = _scene()
    w = s.water_object()
    assert w.semantic == SemanticClass.WATER and w.instance_id == 0 and w.name == "water"
    assert all(o.instance_id != 0 for o in s.objects)
    area = sum(
        0.5 * abs(np.cross(t[1] - t[0], t[2] - t[0])[2]) for t in s.water_mesh().vertices_n[s.water_mesh().triangles]
    )
    assert area == pytest.approx(w.polygon().area)
