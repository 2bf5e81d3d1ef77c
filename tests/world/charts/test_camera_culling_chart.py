"""A chart world through the culled camera renderer: exact culling is bit for bit the unculled image;
the default level of detail stays within its documented bound (`asvsim.sensors.camera.culling`).

The world: a synthetic approach-like cell written by GDAL's S-57 writer (noisy 300-point islands with
buildings and piers, lateral buoys, depth areas), 3 x 3 km.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.sensors.camera.render import DEFAULT_LOD_PX, Lighting, Renderer, View, egl_available
from asvsim.sensors.camera.sensor import SEG_SKY, SEG_WATER, CameraRig, mesh_ids_albedo
from asvsim.sensors.frames import rotation_from_euler

HAVE_EGL = egl_available()

pytestmark = pytest.mark.skipif(not HAVE_EGL, reason="no EGL/OpenGL 3.3 context on this machine")
OUTPUTS = ("rgb", "ids", "depth", "normals")


@pytest.fixture(scope="module", name="approach")
def approach_fixture(tmp_path_factory):
    from asvsim.world.charts import ChartOptions, build_chart_world
    from asvsim.world.charts.s57write import synthetic_cell

    cell = synthetic_cell(tmp_path_factory.mktemp("enc") / "SYNTEST1.000", 1500.0, 3, 40, 400, 300, 7)
    return build_chart_world([cell], ChartOptions()).scene


def views(scene) -> list[View]:
    """The bow camera at a few places and headings, a mast-top camera looking down, one far-clipped."""
    rig = CameraRig(scene.static_mesh(), scene.objects)
    out = [rig.view("front_center", np.array(eta)) for eta in
           [(1.0, 1.0, 0.3), (-900.0, 700.0, 2.2), (1200.0, -1300.0, -2.3), (0.0, -1400.0, 1.6)]]  # fmt: skip
    out.append(rig.view("back_center", np.array([300.0, 300.0, 4.0])))
    r = rotation_from_euler(0.0, -0.35, 0.8)
    out.append(View(np.array([-1400.0, -1400.0, -60.0]), r, 256, 144, math.radians(90)))
    out.append(View(np.array([0.0, 0.0, -3.0]), rotation_from_euler(0.0, 0.0, 2.0), 256, 144, math.radians(60),
                    far_m=400.0))  # fmt: skip
    return out


def silhouette(ids: np.ndarray) -> np.ndarray:
    """Pixels whose 3 x 3 neighbourhood holds another id than their own."""
    p = np.pad(ids, 1, mode="edge")
    h, w = ids.shape
    out = np.zeros(ids.shape, dtype=bool)
    for di in (0, 1, 2):
        for dj in (0, 1, 2):
            out |= p[di : di + h, dj : dj + w] != ids
    return out


def neighbourhood_range(depth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per pixel the min and max of the finite depths of its 3 x 3 neighbourhood."""
    h, w = depth.shape
    fin = np.isfinite(depth)
    out = []
    for fill, reduce in ((np.inf, np.min), (-np.inf, np.max)):
        p = np.pad(np.where(fin, depth, fill), 1, mode="edge")
        out.append(reduce(np.stack([p[i : i + h, j : j + w] for i in range(3) for j in range(3)]), axis=0))
    return out[0], out[1]


def test_exact_culling_and_the_level_of_detail_bound(approach):
    mesh = approach.static_mesh()
    rig = CameraRig(mesh, approach.objects)
    ids, albedo = mesh_ids_albedo(mesh, approach.objects)
    light = Lighting.at(11.0)
    kw = {"light": light, "water_id": SEG_WATER, "sky_id": SEG_SKY, "outputs": OUTPUTS, "time_s": 1.5}
    with (
        Renderer(256, 144, origin_n=rig.origin_n, cull=False) as ref,
        Renderer(256, 144, origin_n=rig.origin_n, cull=True, lod_px=None) as exact,
        Renderer(256, 144, origin_n=rig.origin_n) as lod,
    ):
        ref.set_static(mesh, ids, albedo)
        exact.set_static(mesh, ids, albedo, objects=approach.objects)
        lod.set_static(mesh, ids, albedo, objects=approach.objects)
        assert lod.lod_px == DEFAULT_LOD_PX == 1.0
        drawn_exact, drawn_lod = [], []
        for v in views(approach):
            a = ref.render(v, **kw)
            b = exact.render(v, **kw)
            drawn_exact.append(exact.last_drawn_triangles)
            # Exact culling: bit for bit.
            np.testing.assert_array_equal(a.rgb, b.rgb)
            np.testing.assert_array_equal(a.ids, b.ids)
            np.testing.assert_array_equal(a.depth_planar, b.depth_planar)
            np.testing.assert_array_equal(a.normals_n, b.normals_n)
            c = lod.render(v, **kw)
            drawn_lod.append(lod.last_drawn_triangles)
            # Level of detail: ids change only on silhouettes, in few pixels.
            diff = a.ids != c.ids
            assert diff.mean() <= 0.002
            assert np.all((silhouette(a.ids) | silhouette(c.ids))[diff])
            # Depth where the ids agree: the full-detail depth of a pixel within one pixel (3 x 3
            # range, 0.1 % slack: a sub-pixel shift of a surface), or within 0.5 % of its own.
            same = ~diff & np.isfinite(a.depth_planar)
            lo, hi = neighbourhood_range(a.depth_planar)
            da, dc_ = a.depth_planar[same], c.depth_planar[same]
            near = (dc_ >= lo[same] * 0.999) & (dc_ <= hi[same] * 1.001)
            assert np.all(near | (np.abs(dc_ - da) <= 0.005 * da))
            # Colour where the ids agree: merged wall faces shade a little differently, nothing else.
            dc = np.abs(c.rgb.astype(int) - a.rgb.astype(int)).max(axis=-1)[~diff]
            assert (dc > 8).mean() <= 0.002
    total = len(mesh.triangles)
    assert max(drawn_exact) < total  # the frustum culled
    assert all(n <= e for n, e in zip(drawn_lod, drawn_exact, strict=True))
    assert sum(drawn_lod) < 0.6 * sum(drawn_exact)  # the level of detail did something
