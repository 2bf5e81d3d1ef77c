"""The original ASVSim radar image (`Vessel/simulate_radar.py`, reference `asvsim-rpc-api.md` §5).

Reproduces its arithmetic: a 900 x 900 grid, radar at pixel (450, 450), per-axis min-max
normalisation of the points `round((p - min) / (max - min) (G - 1)) + 1` (x -> column, y -> row,
aspect ratio not preserved), per point the bearing angle `atan2(d_x, -d_y)` and the half-axes
`a = max(3, round(r 0.2 900 / 15000))` along the range direction and
`b = max(2, round(r 0.2 900 / 5000))` across it (r in pixels), a filled ellipse of value 1 in the
PSF map and a filled radius-1 dot in the LiDAR map, both stacked to 3 channels x 255 with a green
filled radius-5 circle at (450, 450).

The original draws with OpenCV (`cv2.ellipse`, `cv2.circle`), which fills a polygon
approximation; here the ellipse and discs are exact analytic fills of pixel centres, so edge
pixels can differ from OpenCV's. A degenerate axis (all points share one x or one y), where the
original divides by zero, maps to pixel 1.
"""

from __future__ import annotations

import numpy as np

GRID = 900
CENTRE = (450, 450)
ELLIPSE_WIDTH = 15000.0
ELLIPSE_HEIGHT = 5000.0
RANGE_FACTOR = 0.2


def normalise_points(points_xy: np.ndarray, grid: int = GRID) -> np.ndarray:
    """(N, 2) int pixel coordinates (column, row) of the original's min-max normalisation."""
    p = np.asarray(points_xy, dtype=float).reshape(-1, 2)
    lo, hi = p.min(axis=0), p.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    q = np.where(hi > lo, (p - lo) / span, 0.0)
    return (np.round(q * (grid - 1)) + 1).astype(np.int64)


def _fill_disc(img: np.ndarray, cx: int, cy: int, radius: float, value: np.ndarray | float) -> None:
    r = int(np.ceil(radius))
    ys, xs = np.mgrid[cy - r : cy + r + 1, cx - r : cx + r + 1]
    m = (
        ((xs - cx) ** 2 + (ys - cy) ** 2 <= radius**2)
        & (xs >= 0)
        & (ys >= 0)
        & (xs < img.shape[1])
        & (ys < img.shape[0])
    )
    img[ys[m], xs[m]] = value


def simulate_psf(points_xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(radar_psf (900, 900, 3) uint8, lidar (900, 900, 3) uint8) as the original returns them."""
    psf = np.zeros((GRID, GRID), np.float32)
    dots = np.zeros((GRID, GRID), np.float32)
    pts = np.asarray(points_xy, dtype=float).reshape(-1, 2)
    if len(pts):
        pix = normalise_points(pts)
        d = pix - np.array(CENTRE)
        ang = np.arctan2(d[:, 0], -d[:, 1])  # radians of the original's degrees
        r = np.hypot(d[:, 0], d[:, 1])
        a = np.maximum(3, np.round(r * RANGE_FACTOR * GRID / ELLIPSE_WIDTH))  # along range
        b = np.maximum(2, np.round(r * RANGE_FACTOR * GRID / ELLIPSE_HEIGHT))  # across range
        # first ellipse axis (half-length b) points along (cos ang, sin ang) in (column, row)
        hb = int(np.max(np.ceil(np.maximum(a, b)))) + 1
        off = np.arange(-hb, hb + 1)
        step = max(1, 2_000_000 // (len(off) ** 2))
        for s in range(0, len(pts), step):
            sl = slice(s, s + step)
            cols = pix[sl, 0, None, None] + off[None, None, :]
            rows = pix[sl, 1, None, None] + off[None, :, None]
            dx = cols - pix[sl, 0, None, None]
            dy = rows - pix[sl, 1, None, None]
            c, sn = np.cos(ang[sl])[:, None, None], np.sin(ang[sl])[:, None, None]
            e1 = dx * c + dy * sn
            e2 = -dx * sn + dy * c
            inside = (e1 / b[sl, None, None]) ** 2 + (e2 / a[sl, None, None]) ** 2 <= 1.0
            inside &= (rows >= 0) & (rows < GRID) & (cols >= 0) & (cols < GRID)
            psf[np.broadcast_to(rows, inside.shape)[inside], np.broadcast_to(cols, inside.shape)[inside]] = 1.0
        # radius-1 filled dots: the centre and its 4-neighbours, all points at once
        cross = np.array([[0, 0], [1, 0], [-1, 0], [0, 1], [0, -1]])
        q = (pix[:, None, :] + cross[None]).reshape(-1, 2)
        ok = (q[:, 0] >= 0) & (q[:, 0] < GRID) & (q[:, 1] >= 0) & (q[:, 1] < GRID)
        dots[q[ok, 1], q[ok, 0]] = 1.0
    out = []
    for img in (psf, dots):
        rgb = np.repeat(img[:, :, None], 3, axis=2) * 255.0
        _fill_disc(rgb, CENTRE[0], CENTRE[1], 5.0, np.array([0.0, 255.0, 0.0]))
        out.append(rgb.astype(np.uint8))
    return out[0], out[1]
