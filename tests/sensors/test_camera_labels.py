"""Label checks: boxes from synthetic masks are exact; 3-D boxes and projection are consistent."""

from __future__ import annotations

import math

import numpy as np

from asvsim.sensors.camera.labels import (
    Box3D,
    box3d_corners,
    box3d_from_mesh,
    boxes_from_ids,
    instance_masks,
    project_points,
)
from asvsim.sensors.camera.render import View
from asvsim.world.scene import hull_mesh


def test_boxes_from_synthetic_masks_are_exact():
    ids = np.zeros((40, 60), dtype=np.int32)
    ids[:20] = 0  # sky
    ids[20:] = 1  # water
    ids[5:12, 10:31] = 7  # rectangle: rows 5..11, cols 10..30
    ids[25, 40:45] = 9  # 1-px tall line: dropped (y1 == y2), as the original
    ids[30:36, 50] = 11  # 1-px wide: dropped
    ring = np.zeros_like(ids, bool)
    ring[14:19, 2:8] = True
    ring[15:18, 3:7] = False
    ids[ring] = 12  # hollow ring: box of the outline
    depth = np.full(ids.shape, 50.0, np.float32)
    depth[6, 12] = 3.0  # inside box 7 and its mask
    depth[16, 4] = 1.0  # inside ring 12's box but not its mask (the hole)
    boxes = {b.seg_id: b for b in boxes_from_ids(ids, depth)}
    assert set(boxes) == {7, 12}
    b7 = boxes[7]
    assert (b7.x1, b7.y1, b7.x2, b7.y2, b7.area_px) == (10, 5, 30, 11, 7 * 21)
    assert b7.xywh == (10, 5, 21, 7)
    assert b7.distance_m == 3.0 and b7.mask_distance_m == 3.0
    b12 = boxes[12]
    assert (b12.x1, b12.y1, b12.x2, b12.y2, b12.area_px) == (2, 14, 7, 18, int(ring.sum()))
    assert b12.distance_m == 1.0 and b12.mask_distance_m == 50.0
    kept = {b.seg_id for b in boxes_from_ids(ids, None, min_extent=False)}
    assert kept == {7, 9, 11, 12}
    masks = instance_masks(ids, [7, 99])
    assert masks[7].sum() == 147 and not masks[99].any()


def test_box3d_of_hull_and_projection():
    eta = np.array([30.0, -5.0, 0.6])
    mesh = hull_mesh(12.0, 4.0, 3.0, eta, draft=1.0, object_index=4, shape="box")
    b = box3d_from_mesh(mesh, 4, yaw=0.6)
    np.testing.assert_allclose(b.center_n, [30.0, -5.0, -1.0], atol=1e-9)
    np.testing.assert_allclose(b.size, [12.0, 4.0, 4.0], atol=1e-9)
    pca = box3d_from_mesh(mesh, 4)
    assert math.isclose(abs(math.cos(pca.yaw - 0.6)), 1.0, abs_tol=1e-9)
    np.testing.assert_allclose(pca.size, [12.0, 4.0, 4.0], atol=1e-9)
    assert box3d_from_mesh(mesh, 5) is None
    corners = box3d_corners(Box3D((0.0, 0.0, 0.0), (2.0, 4.0, 6.0), math.pi / 2))
    np.testing.assert_allclose(np.sort(np.abs(corners), axis=0)[0], [2.0, 1.0, 3.0], atol=1e-12)
    view = View(np.array([0.0, 0.0, -2.0]), np.eye(3), 200, 100, math.pi / 2)
    uv, d = project_points(view, np.array([[10.0, 0.0, -2.0], [10.0, 10.0, 3.0], [-5.0, 0.0, 0.0]]))
    np.testing.assert_allclose(uv[0], [100.0, 50.0])
    np.testing.assert_allclose(uv[1], [200.0, 100.0])  # 45 deg right = image edge; 5 m down = 50 px
    assert d[2] < 0
