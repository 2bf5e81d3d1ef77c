"""Compiled (numba, GIL released) passes for the recordings: radar picture, hull boxes, LiDAR cloud.

Each computes the same values as the NumPy code it stands in for (`asvsim.viz.panels.radar_rgb`,
`asvsim.viz.frame.hull_boxes`, the finite rows of a scan packed as `McapSink` writes them), in one
pass instead of many small array operations, and without the GIL, so that a recording thread and
the simulation overlap.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from itertools import accumulate

import numpy as np
from numba import njit

from asvsim.viz import palette
from asvsim.viz.frame import HullBoxes
from asvsim.viz.panels import RADAR_MAX_PX, radar_rgb
from asvsim.world.scene import SceneObject

_ECHO = np.asarray(palette.RADAR_ECHO, np.float32)
#: The packed point layout is written as little-endian words (as the PointCloud fields say).
_LITTLE = sys.byteorder == "little"


@njit(cache=True, nogil=True)
def _radar_half_rgb(a: np.ndarray, echo: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """(2H, 2W) float32 display -> (H, W, 3) uint8: the 2 x 2 box filter then the echo colour.

    float32 throughout, in `panels._half`'s order: each row's pair averaged (halves added), then
    the two rows' results averaged; a pixel > 0 is coloured min(v, 1) * echo (truncated), NaN and
    pixels <= 0 are black. Without branches (each row's levels clipped to [0, 1] first, 0 giving
    black), so that the loops vectorise.
    """
    h, w = a.shape[0] // 2, a.shape[1] // 2
    out = np.empty((h, w, 3), np.uint8)
    half = np.float32(0.5)
    one = np.float32(1.0)
    zero = np.float32(0.0)
    e0, e1, e2 = echo[0], echo[1], echo[2]
    level = np.empty(w, np.float32)
    for i in range(h):
        r0, r1 = a[2 * i], a[2 * i + 1]
        for j in range(w):
            top = r0[2 * j] * half + r0[2 * j + 1] * half
            bottom = r1[2 * j] * half + r1[2 * j + 1] * half
            v = top * half + bottom * half
            v = v if v > zero else zero  # NaN too
            level[j] = v if v < one else one
        row = out[i]
        for j in range(w):
            v = level[j]
            row[j, 0] = np.uint8(v * e0)
            row[j, 1] = np.uint8(v * e1)
            row[j, 2] = np.uint8(v * e2)
    return out


@njit(cache=True, nogil=True)
def _radar_rgb_same(a: np.ndarray, echo: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """(H, W) float32 display -> (H, W, 3) uint8 in the echo colour, not scaled."""
    h, w = a.shape
    out = np.zeros((h, w, 3), np.uint8)
    one = np.float32(1.0)
    for i in range(h):
        for j in range(w):
            v = a[i, j]
            if v > np.float32(0.0):
                if v > one:
                    v = one
                out[i, j, 0] = np.uint8(v * echo[0])
                out[i, j, 1] = np.uint8(v * echo[1])
                out[i, j, 2] = np.uint8(v * echo[2])
    return out


def radar_picture(image: np.ndarray, max_px: int = RADAR_MAX_PX) -> np.ndarray:
    """`panels.radar_rgb(image, max_px)`, the same uint8 values; float displays in one compiled pass.

    A (G, G) float display of at most `max_px` or exactly 2 * `max_px` wide is done here; other
    shapes and RGB displays go to `radar_rgb`.
    """
    a = np.asarray(image)
    if a.ndim == 2 and a.size:
        a = np.ascontiguousarray(a, dtype=np.float32)
        h, w = a.shape
        if max(h, w) <= max_px:
            return _radar_rgb_same(a, _ECHO)
        if w == 2 * max_px and h % 2 == 0:
            return _radar_half_rgb(a, _ECHO)
    return radar_rgb(a, max_px)


@njit(cache=True, nogil=True)
def _boxes(
    fp: np.ndarray, start: np.ndarray, z: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # pragma: no cover - compiled
    """Oriented boxes of N outlines stored one after another in fp (P, 2).

    Outline k is rows start[k]:start[k + 1], its z range z[k] = (top, bottom); see `frame.hull_boxes`.
    """
    n = start.shape[0] - 1
    centre = np.zeros((n, 3))
    size = np.zeros((n, 3))
    psi = np.zeros(n)
    for k in range(n):
        a, b = start[k], start[k + 1]
        if b <= a:
            continue
        x0 = x1 = fp[a, 0]
        y0 = y1 = fp[a, 1]
        for i in range(a + 1, b):
            x, y = fp[i, 0], fp[i, 1]
            x0, x1 = min(x0, x), max(x1, x)
            y0, y1 = min(y0, y), max(y1, y)
        mx, my = 0.5 * (x1 + x0), 0.5 * (y1 + y0)
        sxx = sxy = syy = 0.0
        for i in range(a, b):
            dx, dy = fp[i, 0] - mx, fp[i, 1] - my
            sxx += dx * dx
            sxy += dx * dy
            syy += dy * dy
        angle = 0.5 * math.atan2(2.0 * sxy, sxx - syy)
        c, s = math.cos(angle), math.sin(angle)
        a0 = b0 = np.inf
        a1 = b1 = -np.inf
        for i in range(a, b):
            dx, dy = fp[i, 0] - mx, fp[i, 1] - my
            along = dx * c + dy * s
            across = dx * -s + dy * c
            a0, a1 = min(a0, along), max(a1, along)
            b0, b1 = min(b0, across), max(b1, across)
        z_top = z[k, 0]
        z_bottom = max(z[k, 1], z_top + 0.1)
        ca, cb = 0.5 * (a0 + a1), 0.5 * (b0 + b1)
        centre[k, 0] = mx + ca * c - cb * s
        centre[k, 1] = my + ca * s + cb * c
        centre[k, 2] = 0.5 * (z_top + z_bottom)
        size[k, 0] = a1 - a0
        size[k, 1] = b1 - b0
        size[k, 2] = z_bottom - z_top
        psi[k] = angle
    return centre, size, psi


def hull_boxes(hulls: Sequence[SceneObject]) -> HullBoxes:
    """`frame.hull_boxes(hulls)` in one compiled pass over all outlines (the same boxes to rounding)."""
    n = len(hulls)
    if n == 0:
        return HullBoxes(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0))
    fps = [h.footprint_n for h in hulls]
    start = np.array([0, *accumulate(len(f) for f in fps)], np.int64)  # Python sums: no NumPy call per step
    z = np.array([(h.z_top, h.z_bottom) for h in hulls], float)
    centre, size, psi = _boxes(np.concatenate(fps).astype(float, copy=False).reshape(-1, 2), start, z)
    return HullBoxes(centre, size, psi)


@njit(cache=True, nogil=True)
def _pack_points(pts: np.ndarray, sem: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """The finite rows of (M, 3) points as 16-byte records: x, y, z float32, class uint8, 3 zero bytes.

    Returned as (K, 4) uint32 words (little-endian host: the record's bytes), a view of the first
    K rows of an (M, 4) array filled in one pass (every word of those rows written).
    """
    m = pts.shape[0]
    words = np.empty((m, 4), np.uint32)
    f = words.reshape(-1).view(np.float32)
    j = 0
    for i in range(m):
        x, y, z = pts[i, 0], pts[i, 1], pts[i, 2]
        if np.isfinite(x + y + z):
            f[4 * j] = x
            f[4 * j + 1] = y
            f[4 * j + 2] = z
            words[j, 3] = sem[i]
            j += 1
    return words[:j]


#: One LiDAR point of the point cloud: x, y, z (float32, world NED), semantic class (uint8), padding.
POINT = np.dtype([("p", "<f4", 3), ("s", "u1"), ("pad", "u1", 3)])


def packed_points(points_n: np.ndarray, semantic: np.ndarray) -> bytes:
    """The finite rows of (M, 3) points and their (M,) classes as `POINT` records, as bytes.

    A row is finite when the sum of its coordinates is (`frame.finite_rows`).
    """
    pts = np.ascontiguousarray(points_n, dtype=np.float64).reshape(-1, 3)
    sem = np.ascontiguousarray(semantic, dtype=np.uint8).reshape(-1)
    if _LITTLE:
        return _pack_points(pts, sem).tobytes()
    ok = np.isfinite(pts[:, 0] + pts[:, 1] + pts[:, 2])
    rec = np.zeros(int(ok.sum()), dtype=POINT)
    rec["p"], rec["s"] = pts[ok], sem[ok]
    return rec.tobytes()
