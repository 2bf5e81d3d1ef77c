"""Compiled passes of the camera's static-mesh culling (`asvsim.sensors.camera.culling`).

`front_runs` walks the triangles of the chunks a view draws and keeps those that can face the
camera: with back faces culled, a triangle whose plane has the camera behind it gives no fragment,
so leaving it out changes no pixel, and llvmpipe spends about as long on a back face it culls (three
vertices shaded, the triangle set up) as on a small triangle it draws. Walls of prisms are about half
of what a chart view draws, and about half of them face away.

Frames: world NED, metres.
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: A triangle is kept when the camera lies less than this far behind its plane (m), plus
#: `BACK_FACE_MARGIN_REL` of the camera's distance to its chunk: near edge-on, the GPU's float32
#: face orientation decides.
BACK_FACE_MARGIN_M = 0.01
BACK_FACE_MARGIN_REL = 1e-5


def plane_of_triangles(vertices_n: np.ndarray, triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit outward normals (T, 3) and offsets (T,) of the triangles' planes (n . x = d, world NED, m).

    The normal follows the winding (right hand: outward for the meshes of `asvsim.world.scene`);
    a degenerate triangle gets n = 0, d = 0 (the camera is then never behind it: it is kept).
    """
    p = np.asarray(vertices_n, dtype=np.float64)[np.asarray(triangles, dtype=np.int64)]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    length = np.linalg.norm(n, axis=1)
    ok = length > 0
    n[ok] /= length[ok, None]
    n[~ok] = 0.0
    d = np.einsum("ij,ij->i", n, p[:, 0])
    return np.ascontiguousarray(n), np.ascontiguousarray(d)


@njit(cache=True, nogil=True)
def front_runs(
    chunks: np.ndarray,
    first: np.ndarray,
    count: np.ndarray,
    centre: np.ndarray,
    ext: np.ndarray,
    normals: np.ndarray,
    offsets: np.ndarray,
    camera_n: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """(first, count) runs of the triangles of `chunks` (in that order) that can face `camera_n`.

    A triangle is left out when the camera lies behind its plane by more than the margin
    (`BACK_FACE_MARGIN_M` + `BACK_FACE_MARGIN_REL` x an upper bound of the camera's L1 distance to
    the chunk's triangles: to its box centre plus the box's half extents). Consecutive kept
    triangles are merged into one run, across chunks too.

    Args:
        chunks: (K,) chunk indices in drawing order.
        first, count: (C,) each chunk's first triangle and its number of triangles.
        centre, ext: (3, C) chunk box centres and half extents, world NED, m.
        normals, offsets: (T, 3) unit normals and (T,) plane offsets (`plane_of_triangles`).
        camera_n: (3,) camera position, world NED, m.
    """
    cx, cy, cz = camera_n[0], camera_n[1], camera_n[2]
    total = 0
    for k in range(chunks.shape[0]):
        total += count[chunks[k]]
    out_first = np.empty(total, dtype=np.int64)
    out_count = np.empty(total, dtype=np.int64)
    runs = 0
    end = -1  # one past the last kept triangle
    for k in range(chunks.shape[0]):
        c = chunks[k]
        dist = abs(cx - centre[0, c]) + abs(cy - centre[1, c]) + abs(cz - centre[2, c])
        dist += ext[0, c] + ext[1, c] + ext[2, c]
        margin = BACK_FACE_MARGIN_M + BACK_FACE_MARGIN_REL * dist
        a = first[c]
        for t in range(a, a + count[c]):
            s = normals[t, 0] * cx + normals[t, 1] * cy + normals[t, 2] * cz - offsets[t]
            if s < -margin:
                continue
            if t == end:
                out_count[runs - 1] += 1
            else:
                out_first[runs] = t
                out_count[runs] = 1
                runs += 1
            end = t + 1
    return out_first[:runs].copy(), out_count[:runs].copy()


@njit(cache=True, nogil=True, inline="always")
def _box_in_view(
    r: np.ndarray, cam_c: np.ndarray, centre: np.ndarray, ext: np.ndarray, i: int, margin: float, view: np.ndarray
) -> tuple[bool, float]:
    """(inside, nearest planar depth) of box i (as `StaticIndex._frustum`, one box)."""
    cx = r[0, 0] * centre[0, i] + r[1, 0] * centre[1, i] + r[2, 0] * centre[2, i] - cam_c[0]
    cy = r[0, 1] * centre[0, i] + r[1, 1] * centre[1, i] + r[2, 1] * centre[2, i] - cam_c[1]
    cz = r[0, 2] * centre[0, i] + r[1, 2] * centre[1, i] + r[2, 2] * centre[2, i] - cam_c[2]
    ex = abs(r[0, 0]) * ext[0, i] + abs(r[1, 0]) * ext[1, i] + abs(r[2, 0]) * ext[2, i]
    ey = abs(r[0, 1]) * ext[0, i] + abs(r[1, 1]) * ext[1, i] + abs(r[2, 1]) * ext[2, i]
    ez = abs(r[0, 2]) * ext[0, i] + abs(r[1, 2]) * ext[1, i] + abs(r[2, 2]) * ext[2, i]
    th, tv, near, far = view[0], view[1], view[2], view[3]
    x0 = cx - ex
    if cx + ex < near - margin or x0 > far * (1.0 + 1e-5) + margin:
        return False, x0
    reach = ey + th * ex + margin
    base = th * cx
    if cy - base > reach or base + cy < -reach:
        return False, x0
    reach = ez + tv * ex + margin
    base = tv * cx
    if cz - base > reach or base + cz < -reach:
        return False, x0
    return True, x0


@njit(cache=True, nogil=True)
def select_chunks(
    r: np.ndarray,
    position_n: np.ndarray,
    view: np.ndarray,
    obj_centre: np.ndarray,
    obj_ext: np.ndarray,
    obj_margin: np.ndarray,
    obj_ok: np.ndarray,
    obj_diag: np.ndarray,
    tolerance: np.ndarray,
    range_start: np.ndarray,
    range_end: np.ndarray,
    centre: np.ndarray,
    ext: np.ndarray,
    margin: np.ndarray,
    kind: np.ndarray,
    cap_lo: np.ndarray,
    cap_hi: np.ndarray,
    level: np.ndarray,
    draw_rank: np.ndarray,
    cap_margin: float,
) -> np.ndarray:
    """The chunks a view draws, in drawing order (`StaticIndex.select` before the back-face pass).

    Args:
        r: (3, 3) camera-to-world rotation (`View.rotation_nc`); position_n: (3,) camera, world NED, m.
        view: (th, tv, near_m, far_m, focal_px, lod_px, px_per_m_at_1m, cull_back_faces): the slopes of
            the image's half width and height (widened by 1e-4), clip distances (m), focal length
            (px), the level-of-detail budget (px; <= 0: full detail, no object left out), the pixels a
            metre spans at planar depth 1 m (`focal * sqrt(1 + th^2 + tv^2)` unwidened) and 1.0 when
            back faces are culled.
        The rest: the arrays of `StaticIndex` (objects, then chunks), `cap_margin` its `_CAP_MARGIN_M`.
    """
    cam_c = np.empty(3)
    for k in range(3):
        cam_c[k] = r[0, k] * position_n[0] + r[1, k] * position_n[1] + r[2, k] * position_n[2]
    near, lod_px, px_per_m1, cull = view[2], view[5], view[6], view[7] > 0.5
    n_lv = tolerance.shape[1]
    cz = position_n[2]
    out = np.empty(centre.shape[1], dtype=np.int64)
    n_out = 0
    for o in range(obj_centre.shape[1]):
        if not obj_ok[o]:
            continue
        inside, x0 = _box_in_view(r, cam_c, obj_centre, obj_ext, o, obj_margin[o], view)
        if not inside:
            continue
        lvl = 0
        if lod_px > 0.0:
            px_per_m = px_per_m1 / max(x0, near)
            for lv in range(n_lv - 1, 0, -1):
                if tolerance[o, lv] * px_per_m <= lod_px:
                    lvl = lv
                    break
            if not obj_diag[o] * px_per_m > lod_px:
                continue
        a, b = range_start[o, lvl], range_end[o, lvl]
        for c in range(a, b):
            if b - a > 1:  # an object of one chunk was tested whole
                keep, _x = _box_in_view(r, cam_c, centre, ext, c, margin[c], view)
                if not keep:
                    continue
            if cull:
                m = -cap_margin if level[c] > 0 else cap_margin
                if kind[c] == 1 and cz > cap_hi[c] + m:
                    continue
                if kind[c] == 2 and cz < cap_lo[c] - m:
                    continue
            out[n_out] = c
            n_out += 1
    chosen = out[:n_out]
    return chosen[np.argsort(draw_rank[chosen])]
