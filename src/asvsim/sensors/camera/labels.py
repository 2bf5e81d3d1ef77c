"""Ground-truth labels from camera captures: 2-D boxes, instance masks, 3-D boxes, projection.

- `boxes_from_ids(ids, depth)`: one axis-aligned box per segmentation id present in the image, as
  ASVSim's `bounding_boxes.py` builds them (reference rpc-api §6): exact-equality mask per id,
  box = min/max of the mask's columns and rows (inclusive pixel indices), kept only if x1 < x2 and
  y1 < y2; `distance_m` is the nearest depth inside the box rectangle (as the original, which may
  be a foreground object's), `mask_distance_m` the nearest depth of the object's own pixels.
- `instance_masks(ids, wanted)`: boolean masks.
- `box3d_from_mesh(mesh, object_index, yaw)`: the oriented 3-D box of one object's triangles
  (centre in world NED, size length / width / height, yaw about z) and `box3d_corners()`.
- `project_points(view, points_n)`: pixel coordinates of world points in a camera view.

Pixel coordinates: x = column, y = row, top-left pixel (0, 0); a box covers columns x1..x2 and rows
y1..y2 inclusive.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from asvsim.sensors.camera.render import View
from asvsim.world.scene import TriangleMesh


@dataclass(frozen=True)
class Box2D:
    """A 2-D box of one segmentation id.

    Attributes:
        seg_id: segmentation id.
        x1, y1, x2, y2: inclusive column/row bounds, pixels.
        area_px: number of pixels of the object.
        distance_m: nearest depth inside the box rectangle, metres (inf if no depth given).
        mask_distance_m: nearest depth over the object's own pixels, metres.
    """

    seg_id: int
    x1: int
    y1: int
    x2: int
    y2: int
    area_px: int
    distance_m: float
    mask_distance_m: float

    @property
    def xywh(self) -> tuple[int, int, int, int]:
        """COCO box (x, y, width, height) in pixels, covering the inclusive pixel range."""
        return (self.x1, self.y1, self.x2 - self.x1 + 1, self.y2 - self.y1 + 1)


def boxes_from_ids(
    ids: np.ndarray,
    depth: np.ndarray | None = None,
    exclude: Iterable[int] = (0, 1),
    min_extent: bool = True,
) -> list[Box2D]:
    """2-D boxes of every id in a segmentation id image, sorted by id.

    Args:
        ids: (H, W) integer segmentation ids.
        depth: (H, W) depth in metres for the distances, or None.
        exclude: ids that get no box (default sky 0 and water 1).
        min_extent: drop boxes with x1 == x2 or y1 == y2, as the original does.
    """
    ids = np.asarray(ids)
    if ids.ndim != 2:
        raise ValueError(f"ids must be a 2-D (H, W) array, got shape {ids.shape}")
    if depth is not None and np.shape(depth) != ids.shape:
        raise ValueError(f"depth shape {np.shape(depth)} must equal ids shape {ids.shape}")
    flat = ids.ravel()
    order = np.argsort(flat, kind="stable")
    sorted_ids = flat[order]
    uniq, starts, counts = np.unique(sorted_ids, return_index=True, return_counts=True)
    w = ids.shape[1]
    rows_all, cols_all = np.divmod(order, w)
    excl = set(int(e) for e in exclude)
    out = []
    for k, s, c in zip(uniq.tolist(), starts.tolist(), counts.tolist(), strict=True):
        if k in excl:
            continue
        rows, cols = rows_all[s : s + c], cols_all[s : s + c]
        x1, x2, y1, y2 = int(cols.min()), int(cols.max()), int(rows.min()), int(rows.max())
        if min_extent and not (x1 < x2 and y1 < y2):
            continue
        if depth is not None:
            dist = float(np.min(depth[y1 : y2 + 1, x1 : x2 + 1]))
            mdist = float(np.min(np.asarray(depth).ravel()[order[s : s + c]]))
        else:
            dist = mdist = float("inf")
        out.append(Box2D(k, x1, y1, x2, y2, c, dist, mdist))
    return out


def instance_masks(ids: np.ndarray, wanted: Iterable[int]) -> dict[int, np.ndarray]:
    """{id: (H, W) bool mask} for each wanted id (all-False masks for ids not in the image)."""
    ids = np.asarray(ids)
    return {int(k): ids == int(k) for k in wanted}


@dataclass(frozen=True)
class Box3D:
    """An oriented 3-D box in world NED.

    Attributes:
        center_n: (3,) centre, metres.
        size: (length along yaw, width across, height in z), metres.
        yaw: heading of the length axis, rad, clockwise from north.
    """

    center_n: tuple[float, float, float]
    size: tuple[float, float, float]
    yaw: float


def box3d_from_mesh(mesh: TriangleMesh, object_index: int, yaw: float | None = None) -> Box3D | None:
    """The tight box around the triangles of one object, aligned with `yaw` (rad).

    If `yaw` is None the box is aligned with the principal axis of its vertices' (x, y). None if the
    object has no triangles.
    """
    tri = np.asarray(mesh.triangles)[np.asarray(mesh.object_index) == object_index]
    if len(tri) == 0:
        return None
    v = np.asarray(mesh.vertices_n, dtype=float)[np.unique(tri)]
    if yaw is None:
        xy = v[:, :2] - v[:, :2].mean(axis=0)
        evals, evecs = np.linalg.eigh(xy.T @ xy)
        ax = evecs[:, int(np.argmax(evals))]
        yaw = float(np.arctan2(ax[1], ax[0]))
    c, s = np.cos(yaw), np.sin(yaw)
    loc = np.c_[c * v[:, 0] + s * v[:, 1], -s * v[:, 0] + c * v[:, 1], v[:, 2]]
    lo, hi = loc.min(axis=0), loc.max(axis=0)
    mid = 0.5 * (lo + hi)
    center = (c * mid[0] - s * mid[1], s * mid[0] + c * mid[1], mid[2])
    size = hi - lo
    return Box3D(
        (float(center[0]), float(center[1]), float(center[2])),
        (float(size[0]), float(size[1]), float(size[2])),
        float(yaw),
    )


def box3d_corners(box: Box3D) -> np.ndarray:
    """(8, 3) corners of a 3-D box in world NED."""
    half = np.asarray(box.size) / 2.0
    sgn = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], dtype=float)
    loc = sgn * half
    c, s = np.cos(box.yaw), np.sin(box.yaw)
    return np.c_[c * loc[:, 0] - s * loc[:, 1], s * loc[:, 0] + c * loc[:, 1], loc[:, 2]] + box.center_n


def project_points(view: View, points_n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Project world NED points into a view.

    Returns:
        uv: (M, 2) image coordinates (x = column, y = row; pixel (i, j) has centre (j + .5, i + .5)).
        depth: (M,) planar depth, metres (<= 0: behind the camera; uv is then meaningless).
    """
    p = np.asarray(points_n, dtype=float).reshape(-1, 3) - np.asarray(view.position_n)
    pc = p @ np.asarray(view.rotation_nc)  # world -> camera: R^T p
    f = view.focal_px
    with np.errstate(divide="ignore", invalid="ignore"):
        u = view.width / 2.0 + f * pc[:, 1] / pc[:, 0]
        v = view.height / 2.0 + f * pc[:, 2] / pc[:, 0]
    return np.c_[u, v], pc[:, 0]
