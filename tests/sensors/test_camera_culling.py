"""Camera renderer culling: the culled render is the unculled render bit for bit; what gets culled.

References: the same `Renderer` with `cull=False` (every static triangle drawn every frame, as
before culling existed) rendering the same view.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.sensors.camera.culling import StaticIndex
from asvsim.sensors.camera.render import Lighting, Renderer, View, egl_available
from asvsim.sensors.camera.sensor import SEG_SKY, SEG_WATER, CameraRig, mesh_ids_albedo
from asvsim.sensors.frames import rotation_from_euler
from asvsim.world.scene import SceneObject, SemanticClass, TriangleMesh, extrude

HAVE_EGL = egl_available()

needs_egl = pytest.mark.skipif(not HAVE_EGL, reason="no EGL/OpenGL 3.3 context on this machine")
OUTPUTS = ("rgb", "ids", "depth", "normals")


def camera_rotation(yaw: float, pitch: float = 0.0) -> np.ndarray:
    """Camera frame (x forward, y right, z down) to NED for a camera with this yaw and pitch (rad)."""
    return rotation_from_euler(0.0, pitch, yaw)


def render_pair(mesh, ids, albedo, views, objects=None, **kw):
    """Unculled and culled renders of each view (and the culled renderer's drawn triangle counts)."""
    out = []
    with (
        Renderer(64, 48, cull=False, **kw) as ref,
        Renderer(64, 48, cull=True, lod_px=None, cull_min_triangles=0, **kw) as cul,
    ):
        ref.set_static(mesh, ids, albedo, objects=objects)
        cul.set_static(mesh, ids, albedo, objects=objects)
        for v in views:
            a = ref.render(v, outputs=OUTPUTS, time_s=0.3)
            b = cul.render(v, outputs=OUTPUTS, time_s=0.3)
            out.append((a, b, cul.last_drawn_triangles))
    return out


def assert_same(a, b) -> None:
    np.testing.assert_array_equal(a.rgb, b.rgb)
    np.testing.assert_array_equal(a.ids, b.ids)
    np.testing.assert_array_equal(a.depth_planar, b.depth_planar)
    np.testing.assert_array_equal(a.normals_n, b.normals_n)


def scattered_scene(seed: int = 3) -> tuple[TriangleMesh, list[SceneObject]]:
    """Round towers (40-gon prisms, caps split off) and small boxes around the origin.

    Triples of towers overlap with the same roof height, two of them the very same prism (the
    drawing order decides which id wins where depths tie), and the mesh lists the objects in a
    shuffled order.
    """
    rng = np.random.default_rng(seed)
    objs = []
    for k in range(30):
        cx, cy = rng.uniform(-150, 150, 2)
        r = rng.uniform(2, 12) if k % 2 else rng.uniform(0.3, 1.0)
        n = 40 if k % 2 else 4
        a = np.linspace(0, 2 * math.pi, n, endpoint=False)
        top = -float(rng.uniform(1, 25))
        for dx in (0.0, 3.0, 0.0) if k % 3 == 1 else (0.0,):  # the third: the first again, exactly
            ring = np.c_[cx + dx + r * np.cos(a), cy + r * np.sin(a)]
            objs.append(SceneObject(len(objs) + 1, f"o{len(objs)}", SemanticClass.BUILDING, ring, top, 5.0, True))
    order = rng.permutation(len(objs))
    mesh = TriangleMesh.concatenate([extrude(objs[i].footprint_n, objs[i].z_top, objs[i].z_bottom, int(i))
                                     for i in order])  # fmt: skip
    return mesh, objs


@needs_egl
@pytest.mark.parametrize("cull_back_faces", [True, False])
def test_culled_equals_unculled_bit_for_bit(cull_back_faces):
    mesh, objs = scattered_scene()
    ids, albedo = mesh_ids_albedo(mesh, objs)
    fov = math.radians(70)
    views = [
        View(np.array([0.0, 0.0, -3.0]), camera_rotation(yaw), 64, 48, fov, far_m=far)
        for yaw in np.linspace(0, 2 * math.pi, 6, endpoint=False)
        for far in (20000.0, 60.0)
    ]
    views += [
        View(np.array([0.0, 0.0, -40.0]), camera_rotation(0.5, -0.6), 64, 48, fov),  # above the roofs, looking down
        View(np.array([-160.0, -160.0, -8.0]), camera_rotation(math.pi / 4), 64, 48, fov),  # between roof heights
        View(np.array([0.0, 0.0, 2.0]), camera_rotation(1.0, 0.3), 64, 48, fov),  # under water, looking up
    ]
    pairs = render_pair(mesh, ids, albedo, views, cull_back_faces=cull_back_faces)
    drawn = []
    for a, b, n in pairs:
        assert_same(a, b)
        drawn.append(n)
    assert len(set(a.ids.tobytes() for a, _b, _n in pairs)) > 5  # the views see different things
    # The culling did cull: every view drew less than the whole mesh, some much less.
    assert max(drawn) < len(mesh.triangles) and min(drawn) < 0.4 * len(mesh.triangles)


def test_horizontal_caps_facing_away_and_frustum():
    """Index-level checks: caps and walls seen from their back side and a chunk behind the camera are left out."""
    ring = np.c_[10.0 * np.cos(np.linspace(0, 2 * np.pi, 40, endpoint=False)),
                 10.0 * np.sin(np.linspace(0, 2 * np.pi, 40, endpoint=False))]  # fmt: skip
    tower = extrude(ring + [50.0, 0.0], -20.0, 4.0, 0)  # in front of a camera looking north
    behind = extrude(ring + [-50.0, 0.0], -20.0, 4.0, 1)
    mesh = TriangleMesh.concatenate([tower, behind])
    idx = StaticIndex(mesh.vertices_n, mesh.triangles, mesh.object_index)
    nt = 38  # cap triangles of a 40-gon

    def drawn(z: float, cull_back_faces: bool = True) -> set[int]:
        v = View(np.array([0.0, 0.0, z]), camera_rotation(0.0), 64, 48, math.radians(90))
        dl = idx.select(v, cull_back_faces)
        return {int(t) for f, c in zip(dl.first, dl.count, strict=True) for t in range(f, f + c)}

    tri_tower = set(range(len(tower.triangles)))
    top, bottom = set(range(nt)), set(range(nt, 2 * nt))
    # The tower's walls that face a camera on its axis' west side, from the 40-gon itself: wall k
    # spans the ring angles 2 pi k / 40 .. 2 pi (k + 1) / 40, its outward normal points at the middle
    # angle m_k and its plane lies 10 cos(pi / 40) m from the axis. (Each wall triangle is found by
    # its centroid's angle about the axis.)
    p = tower.vertices_n[tower.triangles]
    wall_ids = np.arange(2 * nt, len(tower.triangles))
    centroid = p[wall_ids].mean(axis=1)
    angle = np.arctan2(centroid[:, 1], centroid[:, 0] - 50.0) % (2 * np.pi)
    k = np.floor(angle / (2 * np.pi / 40)).astype(int)
    mid = (k + 0.5) * 2 * np.pi / 40
    normal = np.c_[np.cos(mid), np.sin(mid)]
    camera_side = normal @ np.array([-50.0, 0.0]) - 10.0 * math.cos(math.pi / 40)  # the camera at (0, 0)
    facing = {int(t) for t, s in zip(wall_ids, camera_side, strict=True) if s > 0}
    assert 0 < len(facing) < len(wall_ids) / 2  # from outside a convex prism, fewer than half
    # Between roof (-20) and bottom (4): neither cap faces the camera, only the walls turned to it;
    # nothing of the tower behind.
    assert drawn(-5.0) == facing
    # Above the roof the roof faces the camera; the bottom still does not.
    assert drawn(-30.0) == facing | top
    # Below the bottom cap (and inside the depth of nothing): the bottom faces it, the roof does not.
    assert drawn(10.0) == facing | bottom
    # Both sides drawn: no cap or wall is left out (the frustum still is).
    assert drawn(-5.0, cull_back_faces=False) == tri_tower


@needs_egl
def test_port_world_is_unchanged_with_the_default_renderer():
    """The port world with the default renderer (culling + level of detail) equals the unculled render."""
    from asvsim.world.environments import load_world

    scene = load_world("port")
    mesh = scene.static_mesh()
    rig = CameraRig(mesh, scene.objects)
    ids, albedo = mesh_ids_albedo(mesh, scene.objects)
    light = Lighting.at(11.0)
    x0, y0, x1, y1 = scene.bounds_n
    poses = [
        (1.0, 1.0, 0.3),
        (0.5 * (x0 + x1), 0.5 * (y0 + y1), 2.0),
        (x0 + 20, y0 + 20, 0.8),
        (x1 - 20, y1 - 20, -2.4),
    ]
    o = rig.origin_n
    with (
        Renderer(256, 144, origin_n=o, cull=False) as ref,
        Renderer(256, 144, origin_n=o) as new,
        Renderer(256, 144, origin_n=o, cull_min_triangles=0) as forced,
    ):
        ref.set_static(mesh, ids, albedo)
        assert new.cull and new.lod_px is not None  # the defaults
        for r in (new, forced):
            r.set_static(mesh, ids, albedo, objects=scene.objects)
        for eta in poses:
            for cam in ("front_center", "back_center"):
                v = rig.view(cam, np.array(eta))
                a = ref.render(v, light=light, water_id=SEG_WATER, sky_id=SEG_SKY, outputs=OUTPUTS)
                for r in (new, forced):
                    assert_same(a, r.render(v, light=light, water_id=SEG_WATER, sky_id=SEG_SKY, outputs=OUTPUTS))


@needs_egl
def test_renderers_alive_together_draw_their_own_scenes():
    """Each renderer makes its own GL context current (a camera rig holds one per image size)."""
    ring = np.array([[10.0, -5.0], [10.0, 5.0], [20.0, 5.0], [20.0, -5.0]])
    view = View(np.array([0.0, 0.0, -2.0]), np.eye(3), 64, 48, math.radians(90))
    with Renderer(64, 48) as first, Renderer(64, 48) as second:
        first.set_static(extrude(ring, -10.0, 1.0, 0), np.full(12, 7), np.full((12, 3), 0.5))
        second.set_static(extrude(ring + [0.0, 30.0], -10.0, 1.0, 0), np.full(12, 9), np.full((12, 3), 0.5))
        a, b = first.render(view).ids, second.render(view).ids
        assert (a == 7).sum() > 100 and not (a == 9).any()
        assert not (b == 7).any()  # the second box is outside the view
        np.testing.assert_array_equal(first.render(view).ids, a)


def test_lod_prism_is_the_scene_extrusion():
    """`culling.prism` (the coarser levels' meshes) builds the same closed prism as `scene.extrude`."""
    from shapely.geometry import Polygon

    from asvsim.sensors.camera.culling import prism

    outer = np.array([[0.0, 0.0], [30.0, 0.0], [30.0, 20.0], [12.0, 26.0], [0.0, 20.0]])
    hole = np.array([[10.0, 5.0], [10.0, 12.0], [18.0, 12.0], [18.0, 5.0]])
    for ring in (outer, outer[::-1]):
        a = prism(Polygon(ring, [hole]), -4.0, 3.0, 5)
        b = extrude(ring, -4.0, 3.0, 5, [hole])

        def faces(m: TriangleMesh) -> np.ndarray:
            p = m.vertices_n[m.triangles]
            n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
            rows = np.c_[p.mean(axis=1), n / np.linalg.norm(n, axis=1, keepdims=True)]
            return rows[np.lexsort(np.round(rows, 9).T[::-1])]

        np.testing.assert_allclose(faces(a), faces(b), atol=1e-9)
        assert set(a.object_index.tolist()) == {5}


def test_level_of_detail_follows_distance():
    """Coarser levels farther away, each within its pixel budget; a sub-pixel object is left out."""
    from asvsim.sensors.camera.culling import lod_levels

    rng = np.random.default_rng(4)
    a = np.linspace(0, 2 * math.pi, 300, endpoint=False)
    r = 60.0 * (1.0 + 0.05 * rng.standard_normal(300))
    island = SceneObject(1, "island", SemanticClass.LAND, np.c_[r * np.cos(a), r * np.sin(a)], -2.0, 20.0, True)
    buoy = SceneObject(2, "buoy", SemanticClass.BUOY, np.array([[0, 100.0], [0.5, 100], [0.5, 100.5]]), -1, 0.5, True)
    objs = [island, buoy]
    mesh = TriangleMesh.concatenate([extrude(o.footprint_n, o.z_top, o.z_bottom, i) for i, o in enumerate(objs)])
    lod, level, tol = lod_levels(mesh, objs)
    assert np.isfinite(tol[0, 1:]).sum() >= 3 and not np.isfinite(tol[1, 1:]).any()  # the triangle has no levels
    tri = np.r_[mesh.triangles, lod.mesh.triangles + len(mesh.vertices_n)]
    idx = StaticIndex(
        np.r_[mesh.vertices_n, lod.mesh.vertices_n], tri, np.r_[mesh.object_index, lod.mesh.object_index],
        np.r_[np.zeros(len(mesh.triangles), int), level], tol,
    )  # fmt: skip
    chosen, buoy_drawn = [], []
    for dist in (100.0, 400.0, 1600.0, 6400.0):
        v = View(np.array([-dist, 0.0, -3.0]), camera_rotation(0.0), 256, 144, math.radians(90))
        dl = idx.select(v, True, lod_px=1.0)
        drawn = np.concatenate([np.arange(f, f + c) for f, c in zip(dl.first, dl.count, strict=True)])
        obj = np.r_[mesh.object_index, lod.mesh.object_index][drawn]
        lv = np.r_[np.zeros(len(mesh.triangles), int), level][drawn]
        assert len(set(lv[obj == 0].tolist())) == 1  # one level of the island at a time
        k = int(lv[obj == 0][0])
        near = dist - 60.0 * 1.2  # a lower bound of the island's nearest depth
        assert v.focal_px * math.sqrt(1 + 1 + (72 / 128) ** 2) * tol[0, k] / near <= 1.0 * 1.2
        chosen.append(k)
        buoy_drawn.append(bool((obj == 1).any()))
    assert chosen == sorted(chosen) and chosen[0] == 0 and chosen[-1] >= 3
    assert buoy_drawn[0] and not buoy_drawn[-1]  # 0.7 m at 6.4 km: a tenth of a pixel
    full = idx.select(View(np.array([-6400.0, 0.0, -3.0]), camera_rotation(0.0), 256, 144, math.radians(90)), True)
    assert full.count.sum() > 0 and int((full.first + full.count).max()) <= len(mesh.triangles)  # level 0 only


def test_compiled_chunk_choice_equals_the_numpy_statement():
    """`select`'s compiled chunk pass picks the chunks `chunks_reference` (NumPy) picks, in the same order.

    Over random camera poses, fields of view and far planes, with and without back-face culling and
    with levels of detail (towers of 40 vertices get coarser levels), in and out of range.
    """
    from asvsim.sensors.camera.culling import lod_levels

    mesh, objs = scattered_scene(5)
    lod, level, tol = lod_levels(mesh, objs)
    tri = np.r_[mesh.triangles, lod.mesh.triangles + len(mesh.vertices_n)]
    idx = StaticIndex(
        np.r_[mesh.vertices_n, lod.mesh.vertices_n], tri, np.r_[mesh.object_index, lod.mesh.object_index],
        np.r_[np.zeros(len(mesh.triangles), int), level], tol,
    )  # fmt: skip
    plain = StaticIndex(mesh.vertices_n, mesh.triangles, mesh.object_index)
    rng = np.random.default_rng(8)
    seen = set()
    for _ in range(300):
        reach = 200.0 if rng.random() < 0.6 else 2500.0  # among the towers, or kilometres off
        pos = np.r_[rng.uniform(-reach, reach, 2), rng.uniform(-80.0, 10.0)]
        rot = rotation_from_euler(rng.uniform(-0.3, 0.3), rng.uniform(-0.8, 0.5), rng.uniform(-np.pi, np.pi))
        v = View(pos, rot, int(rng.integers(16, 300)), int(rng.integers(16, 200)), rng.uniform(0.3, 2.5),
                 far_m=float(rng.choice([50.0, 400.0, 20000.0])))  # fmt: skip
        for index in (idx, plain):
            for cull in (True, False):
                lod_px = None if rng.random() < 0.3 else float(rng.uniform(0.3, 4.0))
                want = index.chunks_reference(v, cull, lod_px)
                got = index._chunks_compiled(v, cull, lod_px)
                np.testing.assert_array_equal(got, want)
                seen.add(len(want) > 0)
    assert seen == {True, False}  # views that draw something and views that draw nothing
