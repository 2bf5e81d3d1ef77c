"""Camera rendering checks: analytic depth, Embree ray-cast depth and ids, image types, config."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.sensors.camera.render import Lighting, Renderer, View, egl_available
from asvsim.sensors.camera.sensor import (
    SEG_OBJECT_OFFSET,
    SEG_SKY,
    SEG_WATER,
    CameraConfig,
    CameraRig,
    ImageType,
    camera_pose_n,
    default_vessel_cameras,
    outputs_for,
    resolve_camera_name,
    segmentation_colormap,
    segmentation_names,
)
from asvsim.world.scene import SceneObject, SemanticClass, TriangleMesh

HAVE_EGL = egl_available()

needs_egl = pytest.mark.skipif(not HAVE_EGL, reason="no EGL/OpenGL 3.3 context on this machine")


def box_mesh(center, size, index: int) -> TriangleMesh:
    """Closed axis-aligned box, outward normals."""
    c = np.asarray(center, float)
    h = np.asarray(size, float) / 2.0
    v = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float) * h + c
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tri = []
    for a, b, cc, d in quads:
        tri += [(a, b, cc), (a, cc, d)]
    t = np.array(tri, np.int32)
    return TriangleMesh(v, t, np.full(len(t), index, np.int32))


def embree_cast(mesh: TriangleMesh, origin: np.ndarray, dirs: np.ndarray):
    """Reference: nearest hit distance (along unit dirs) and object index per ray, Embree + the
    analytic plane z = 0 (index -2); misses are (inf, -1)."""
    from embreex import rtcore_scene as rtcs
    from embreex.mesh_construction import TriangleMesh as EmbreeMesh

    scene = rtcs.EmbreeScene()
    tri = np.asarray(mesh.vertices_n)[mesh.triangles].astype(np.float32)
    EmbreeMesh(scene, tri)
    d = dirs / np.linalg.norm(dirs, axis=1, keepdims=True)
    o = np.broadcast_to(origin, d.shape)
    res = scene.run(o.astype(np.float32), d.astype(np.float32), output=1)
    prim = np.asarray(res["primID"])
    dist = np.where(prim >= 0, np.asarray(res["tfar"], float), np.inf)
    idx = np.where(prim >= 0, np.asarray(mesh.object_index)[np.maximum(prim, 0)], -1)
    with np.errstate(divide="ignore", invalid="ignore"):
        tw = -origin[2] / d[:, 2]
    water = (tw > 0) & (tw < dist)
    dist = np.where(water, tw, dist)
    idx = np.where(water, -2, idx)
    return dist, idx


def random_scene(rng: np.random.Generator, n: int = 25) -> tuple[TriangleMesh, list[SceneObject]]:
    meshes, objs = [], []
    for i in range(n):
        r = rng.uniform(15, 120)
        a = rng.uniform(-1.2, 1.2)
        size = rng.uniform([2, 2, 1], [12, 12, 15])
        c = (r * math.cos(a), r * math.sin(a), -size[2] / 2 + rng.uniform(0, 2))
        meshes.append(box_mesh(c, size, i))
        objs.append(SceneObject(i, f"box_{i}", SemanticClass.BUILDING))
    return TriangleMesh.concatenate(meshes), objs


@needs_egl
def test_depth_matches_embree_and_ids_match_central_ray():
    rng = np.random.default_rng(3)
    mesh, objs = random_scene(rng)
    cam = CameraConfig("c", 320, 240, math.radians(80), (0.0, 0.0, -3.0), (0.0, math.radians(-8), 0.3))
    rig = CameraRig(mesh, objs, [cam])
    eta = np.array([2.0, -1.0, 0.2])
    data = rig.capture("c", eta, image_types=(ImageType.DEPTH_PLANAR, ImageType.SEGMENTATION))
    view = data.view
    rays_n = view.rays_c().reshape(-1, 3) @ np.asarray(view.rotation_nc).T
    dist, idx = embree_cast(mesh, np.asarray(view.position_n), rays_n)
    ref_planar = dist / np.linalg.norm(rays_n, axis=1)  # unit-distance -> planar (ray has x_c = 1)
    got = data.depth_planar.ravel().astype(float)
    finite = np.isfinite(ref_planar)
    assert np.array_equal(np.isfinite(got), finite) or np.mean(np.isfinite(got) == finite) > 0.999
    both = finite & np.isfinite(got)
    rel = np.abs(got[both] - ref_planar[both]) / ref_planar[both]
    assert np.mean(rel <= 0.01) >= 0.99
    ref_ids = np.where(idx == -2, SEG_WATER, np.where(idx == -1, SEG_SKY, idx + SEG_OBJECT_OFFSET))
    assert np.mean(data.ids.ravel() == ref_ids) >= 0.995
    assert len(np.unique(data.ids)) > 5  # the view really sees several boxes


@needs_egl
def test_analytic_plane_and_face_depth():
    # Camera 3 m above water looking north; a wall facing it 30 m ahead, top at 10 m above water.
    wall = box_mesh((31.0, 0.0, -5.0), (2.0, 200.0, 10.0), 0)
    w, h = 160, 120
    with Renderer(w, h) as r:
        r.set_static(wall, np.full(12, 7), np.full((12, 3), 0.5))
        view = View(np.array([0.0, 0.0, -3.0]), np.eye(3), w, h, math.pi / 2)
        out = r.render(view, outputs=("rgb", "ids", "depth", "normals"))
    f = view.focal_px
    v = (np.arange(h) + 0.5 - h / 2) / f  # ray z per row (x = 1)
    z_hit = -3.0 + 30.0 * v  # z at the wall plane x = 30
    for i in range(h):
        if z_hit[i] < -10.0 - 1e-3:
            assert np.all(out.ids[i] == 0) and np.all(np.isinf(out.depth_planar[i]))
        elif z_hit[i] < -1e-3:
            assert np.all(out.ids[i] == 7)
            np.testing.assert_allclose(out.depth_planar[i], 30.0, rtol=1e-5)
            np.testing.assert_allclose(out.normals_n[i], np.tile([-1.0, 0, 0], (w, 1)), atol=1e-5)
        elif v[i] > 0 and 3.0 / v[i] < 30.0 - 1e-3:  # water before the wall
            assert np.all(out.ids[i] == 1)
            np.testing.assert_allclose(out.depth_planar[i], 3.0 / v[i], rtol=1e-5)
            np.testing.assert_allclose(out.normals_n[i], np.tile([0, 0, -1.0], (w, 1)), atol=1e-6)
    assert out.rgb.shape == (h, w, 3) and out.rgb.dtype == np.uint8
    # Sky is brighter than water, and blue-ish.
    sky = out.rgb[0].astype(float).mean(axis=0)
    water = out.rgb[-1].astype(float).mean(axis=0)
    assert sky.sum() > water.sum() and sky[2] > sky[0]


@needs_egl
def test_image_types_and_dynamic_mesh():
    objs = [SceneObject(0, "quay", SemanticClass.QUAY_WALL), SceneObject(1, "boat", SemanticClass.VESSEL)]
    static = box_mesh((50.0, 0.0, -2.0), (4.0, 40.0, 8.0), 0)
    cams = default_vessel_cameras(96, 64)
    rig = CameraRig(static, objs, cams)
    boat = box_mesh((20.0, 0.0, -1.0), (6.0, 3.0, 2.0), 1)
    types = (0, 1, 2, 3, 5, 6)
    d = rig.capture("0", np.zeros(3), time_s=1.5, dynamic_mesh=boat, image_types=types)
    assert d.camera_name == "front_center"
    assert {1 + SEG_OBJECT_OFFSET, SEG_OBJECT_OFFSET}.issubset(set(np.unique(d.ids).tolist()))
    persp = d.image(ImageType.DEPTH_PERSPECTIVE)
    np.testing.assert_allclose(persp, d.depth_planar * np.linalg.norm(d.view.rays_c(), axis=-1), rtol=1e-6)
    assert np.all(persp[np.isfinite(persp)] >= d.depth_planar[np.isfinite(persp)])
    vis = d.image(ImageType.DEPTH_VIS)
    assert vis.dtype == np.uint8 and vis.shape == (64, 96, 3)
    np.testing.assert_allclose(d.image_float(ImageType.DEPTH_VIS), np.clip(d.depth_planar / 100, 0, 1))
    seg = d.image(ImageType.SEGMENTATION)
    cmap = segmentation_colormap(10)
    assert np.array_equal(seg, cmap[d.ids])
    normals = d.image(ImageType.SURFACE_NORMALS)
    assert normals.shape == (64, 96, 3)
    # back camera looks aft: it does not see the boat ahead
    back = rig.capture("back_center", np.zeros(3), dynamic_mesh=boat, image_types=(5,))
    assert 1 + SEG_OBJECT_OFFSET not in back.ids
    # bottom camera looks straight down: the centre pixel sees the water 2 m below
    bottom = rig.capture("3", np.array([100.0, 100.0, 0.5]), image_types=(1,))
    assert bottom.depth_planar[32, 48] == pytest.approx(2.0, rel=1e-4)
    with pytest.raises(ValueError, match="image_type"):
        d.image(7)
    with pytest.raises(ValueError, match="unknown camera"):
        rig.capture("nope", np.zeros(3))
    rig.release()


@needs_egl
def test_lighting_changes_scene_not_labels():
    mesh, objs = random_scene(np.random.default_rng(0), 5)
    rig = CameraRig(mesh, objs, [CameraConfig("c", 64, 48)])
    a = rig.capture("c", np.zeros(3), lighting=Lighting.at(12.0))
    b = rig.capture("c", np.zeros(3), lighting=Lighting.at(20.5, visibility_m=200.0))
    assert np.array_equal(a.ids, b.ids) and np.array_equal(a.depth_planar, b.depth_planar)
    assert b.rgb.astype(float).mean() < a.rgb.astype(float).mean()
    c = rig.capture("c", np.zeros(3), lighting=Lighting.at(12.0))
    assert np.array_equal(a.rgb, c.rgb)  # deterministic


def test_camera_pose_and_mount():
    cfg = CameraConfig("c", p_sensor_b=(1.0, 0.5, -2.0), rpy_rad=(0.0, 0.0, math.pi / 2))
    pos, rot = camera_pose_n(cfg, np.array([10.0, 20.0, math.pi / 2]))
    np.testing.assert_allclose(pos, [10.0 - 0.5, 21.0, -2.0], atol=1e-12)
    np.testing.assert_allclose(rot[:, 0], [-1.0, 0.0, 0.0], atol=1e-12)  # looks south
    down = CameraConfig("d", rpy_rad=(0.0, -math.pi / 2, 0.0))
    np.testing.assert_allclose(down.rotation_bc()[:, 0], [0.0, 0.0, 1.0], atol=1e-12)
    up = CameraConfig("u", rpy_rad=(0.0, 0.3, 0.0))
    assert up.rotation_bc()[2, 0] < 0  # positive pitch raises the optical axis


def test_config_validation_and_names():
    with pytest.raises(ValueError, match="width"):
        CameraConfig(width=0)
    with pytest.raises(ValueError, match="fov_rad"):
        CameraConfig(fov_rad=4.0)
    with pytest.raises(ValueError, match="p_sensor_b"):
        CameraConfig(p_sensor_b=(0.0, float("nan"), 0.0))
    capture = {"Width": 640, "Height": 480, "FOV_Degrees": 60}
    cfg = CameraConfig.from_settings("x", {"X": 1, "Pitch": -90}, capture)
    assert (cfg.width, cfg.height) == (640, 480) and cfg.fov_rad == pytest.approx(math.pi / 3)
    assert cfg.rpy_rad[1] == pytest.approx(-math.pi / 2)
    names = [c.name for c in default_vessel_cameras()]
    assert names == ["front_center", "front_right", "front_left", "bottom_center", "back_center"]
    assert [resolve_camera_name(a) for a in ("0", "", "fpv", "1", "2", "3", "4")] == ["front_center"] * 3 + [
        "front_right",
        "front_left",
        "bottom_center",
        "back_center",
    ]
    assert outputs_for([0, 2, 3]) == ("depth", "rgb")
    with pytest.raises(ValueError, match="image_type"):
        outputs_for([99])


def test_colormap_documented_rows_and_distinct():
    cm = segmentation_colormap(5000)
    assert cm[:3].tolist() == [[255, 255, 255], [255, 255, 127], [255, 127, 255]]
    assert cm[8].tolist() == [255, 255, 191]
    assert len(np.unique(cm, axis=0)) == 5000
    with pytest.raises(ValueError, match="rows of the colour map"):
        segmentation_colormap(140**3 + 1)


def test_colormap_is_the_clients_colormap_row_for_row():
    utils = pytest.importorskip("cosysairsim.utils")
    reference = utils.load_colormap()  # ASVSim's colormap.npy, shipped with its client
    assert np.array_equal(segmentation_colormap(len(reference)), reference)
    assert segmentation_names([SceneObject(0, "a", SemanticClass.BUOY)]) == ["Sky", "Water", "a"]


@needs_egl
def test_camera_inside_a_closed_hull_sees_out():
    hull = box_mesh((0.0, 0.0, -1.0), (10.0, 4.0, 6.0), 0)  # camera at z = -2 is inside it
    target = box_mesh((40.0, 0.0, -2.0), (2.0, 2.0, 4.0), 1)
    objs = [SceneObject(0, "own", SemanticClass.VESSEL), SceneObject(1, "buoy", SemanticClass.BUOY)]
    rig = CameraRig(target, objs, [CameraConfig("c", 64, 48, p_sensor_b=(0.0, 0.0, -2.0))])
    d = rig.capture("c", np.zeros(3), dynamic_mesh=hull, image_types=(1, 5))
    assert d.ids[24, 32] == 1 + SEG_OBJECT_OFFSET
    assert d.depth_planar[24, 32] == pytest.approx(39.0, rel=1e-5)
    assert SEG_OBJECT_OFFSET not in d.ids  # the hull's inside is not drawn
    with Renderer(64, 48, cull_back_faces=False) as r:
        r.set_static(hull, np.full(12, 5), np.full((12, 3), 0.5))
        out = r.render(d.view, outputs=("ids",))
    # drawing both sides, the inside of the hull fills the view above the water line
    assert np.all(out.ids[:24] == 5) and np.all(np.isin(out.ids, [1, 5]))
