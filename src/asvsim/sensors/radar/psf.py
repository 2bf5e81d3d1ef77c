"""Radar point spread function (PSF) emulation, paper eqs. 8-15, in world scale.

Every reflector point i at range r_i (metres, from the antenna) is drawn as a filled ellipse
(eq. 13) centred on the point, oriented by its bearing theta_i (eq. 11), with

- semi-axis across the line of sight (azimuth smear, eq. 12 with G / dp = 1 / metres-per-pixel):
  `a_i = r_i tan(alpha / 2)`, alpha the horizontal beamwidth;
- semi-axis along the line of sight (range smear): `b_i = c tau / 4` (half the range resolution
  c tau / 2), or the paper's `b_i = r_i tan(beta / 2)` (eq. 14) when beta is configured,

and the image is the maximum of all ellipse indicators (eq. 15). Differences from the paper's text,
by design: the image has a fixed scale (`2 range / G` metres per pixel, radar at the centre)
instead of the per-frame min-max normalisation of eq. 8 (which changes the scale with the scene
and stretches x and y differently); the beamwidth smear is put across the line of sight, where
a beamwidth acts (eq. 12 pairs a_i with the along-bearing axis of eq. 13; the original code also
draws its larger half-axis across range).

Two renderers:
- `render_cartesian`: the literal per-point ellipse test on the G x G image (reference, exact).
- `render_polar` + `polar_to_cartesian`: the same PSF on the PPI grid (range x azimuth), where it
  is a fixed ellipse footprint (a_i / r_i = tan(alpha / 2) does not depend on range), applied as a
  separable max filter; then resampled to the Cartesian image. Much faster; agrees with the
  reference to within a bin.

Display frame: "u" is the display's up axis (north, or the antenna x axis for head-up), "v" its
right axis; pixel (row i, column j) has its centre at u = (G/2 - i - 1/2) m_px, v = (j + 1/2 - G/2)
m_px relative to the antenna.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from asvsim.sensors.radar.config import C_LIGHT


def semi_axes_m(
    range_m: np.ndarray,
    *,
    beamwidth_rad: float,
    pulse_length_s: float,
    beta_rad: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """(across-range a, along-range b) PSF semi-axes in metres for ranges `range_m` (metres)."""
    r = np.asarray(range_m, dtype=float)
    a = r * np.tan(beamwidth_rad / 2.0)
    if beta_rad is None:
        b = np.full_like(r, C_LIGHT * pulse_length_s / 4.0)
    else:
        b = r * np.tan(beta_rad / 2.0)
    return a, b


def pixel_centres_m(g: int, m_px: float) -> tuple[np.ndarray, np.ndarray]:
    """(u (G,), v (G,)) display coordinates of row and column centres, metres from the antenna."""
    idx = np.arange(g) + 0.5
    return (g / 2.0 - idx) * m_px, (idx - g / 2.0) * m_px


def render_cartesian(
    uv_m: np.ndarray,
    *,
    image_size_px: int,
    metres_per_pixel: float,
    beamwidth_rad: float,
    pulse_length_s: float,
    beta_rad: float | None = None,
    max_pixels_per_batch: int = 4_000_000,
) -> np.ndarray:
    """Binary PSF image P (G, G) float32 of reflector points, eqs. 11-15 evaluated per pixel.

    Args:
        uv_m: (P, 2) reflector positions in the display frame (up, right) relative to the antenna,
            metres.
        image_size_px: G.
        metres_per_pixel: image scale.
        beamwidth_rad, pulse_length_s, beta_rad: PSF parameters (see `semi_axes_m`).
        max_pixels_per_batch: memory bound of the vectorised evaluation.
    """
    g = int(image_size_px)
    img = np.zeros((g, g), np.float32)
    uv = np.asarray(uv_m, dtype=float).reshape(-1, 2)
    if len(uv) == 0:
        return img
    r = np.hypot(uv[:, 0], uv[:, 1])
    a, b = semi_axes_m(r, beamwidth_rad=beamwidth_rad, pulse_length_s=pulse_length_s, beta_rad=beta_rad)
    with np.errstate(invalid="ignore", divide="ignore"):
        er = np.where(r[:, None] > 0, uv / r[:, None], np.array([1.0, 0.0]))
    # continuous pixel coordinates of the points
    row_c = g / 2.0 - 0.5 - uv[:, 0] / metres_per_pixel
    col_c = uv[:, 1] / metres_per_pixel + g / 2.0 - 0.5
    # bounding half-extent of each ellipse in pixels (axis-aligned box of a rotated ellipse)
    hu = np.sqrt((b * er[:, 0]) ** 2 + (a * er[:, 1]) ** 2) / metres_per_pixel
    hv = np.sqrt((b * er[:, 1]) ** 2 + (a * er[:, 0]) ** 2) / metres_per_pixel
    hr = np.ceil(hu).astype(np.int64) + 1
    hc = np.ceil(hv).astype(np.int64) + 1
    # own pixel always set (an ellipse smaller than a pixel still shows)
    r0 = np.round(row_c).astype(np.int64)
    c0 = np.round(col_c).astype(np.int64)
    ok = (r0 >= 0) & (r0 < g) & (c0 >= 0) & (c0 < g)
    img[r0[ok], c0[ok]] = 1.0
    # group points by box size (rounded up to a coarse ladder) and test every pixel of the box
    ladder = np.array([1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256, 384, 512, 1024, 2048, 4096])
    kr = np.searchsorted(ladder, hr)
    kc = np.searchsorted(ladder, hc)
    key = kr * len(ladder) + kc
    for k in np.unique(key):
        sel = np.flatnonzero(key == k)
        hr_k, hc_k = (
            int(ladder[min(k // len(ladder), len(ladder) - 1)]),
            int(ladder[min(k % len(ladder), len(ladder) - 1)]),
        )
        dr = np.arange(-hr_k, hr_k + 1)
        dc = np.arange(-hc_k, hc_k + 1)
        box = len(dr) * len(dc)
        step = max(1, max_pixels_per_batch // box)
        for s in range(0, len(sel), step):
            ids = sel[s : s + step]
            rows = r0[ids, None, None] + dr[None, :, None]
            cols = c0[ids, None, None] + dc[None, None, :]
            # display offsets (metres) of the pixel centres from the point
            du = (row_c[ids, None, None] - rows) * metres_per_pixel
            dv = (cols - col_c[ids, None, None]) * metres_per_pixel
            eu, ev = er[ids, 0, None, None], er[ids, 1, None, None]
            along = du * eu + dv * ev
            across = -du * ev + dv * eu
            inside = (along / b[ids, None, None]) ** 2 + (across / a[ids, None, None]) ** 2 <= 1.0
            inside &= (rows >= 0) & (rows < g) & (cols >= 0) & (cols < g)
            rr = np.broadcast_to(rows, inside.shape)[inside]
            cc = np.broadcast_to(cols, inside.shape)[inside]
            img[rr, cc] = 1.0
    return img


def polar_bins(
    uv_m: np.ndarray, *, range_m: float, n_range: int, n_azimuth: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """PPI bin of each display-frame point: (range bin (P,), azimuth bin (P,), inside (P,) bool).

    Range bin k covers [k, k + 1) * range_m / n_range; azimuth bin j is centred on
    j * 2 pi / n_azimuth, clockwise from the display's up axis.
    """
    uv = np.asarray(uv_m, dtype=float).reshape(-1, 2)
    r = np.hypot(uv[:, 0], uv[:, 1])
    th = np.arctan2(uv[:, 1], uv[:, 0])
    k = np.floor(r / (range_m / n_range)).astype(np.int64)
    j = np.mod(np.round(th / (2.0 * np.pi / n_azimuth)).astype(np.int64), n_azimuth)
    inside = (k >= 0) & (k < n_range)
    return k, j, inside


def polar_footprint_widths(
    *, range_bin_m: float, azimuth_bin_rad: float, beamwidth_rad: float, range_semi_axis_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Rows of the PSF footprint on the PPI grid: (range offsets dk (K,), azimuth half-widths (K,)).

    The footprint is the ellipse (dk dr / b)^2 + (dj dtheta / (alpha / 2))^2 <= 1 in bin units.
    """
    kmax = int(np.floor(range_semi_axis_m / range_bin_m))
    dk = np.arange(-kmax, kmax + 1)
    frac = np.sqrt(np.clip(1.0 - (dk * range_bin_m / range_semi_axis_m) ** 2, 0.0, 1.0))
    w = np.floor(frac * (beamwidth_rad / 2.0) / azimuth_bin_rad + 1e-9).astype(np.int64)
    return dk, w


def dilate_polar(targets: np.ndarray, dk: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """Max-filter a PPI grid (n_range, n_azimuth) with the footprint rows (dk, widths); azimuth wraps."""
    out = np.zeros_like(targets)
    filtered: dict[int, np.ndarray] = {}
    n_r = targets.shape[0]
    for d, w in zip(dk.tolist(), widths.tolist(), strict=True):
        if w not in filtered:
            filtered[w] = targets if w == 0 else ndimage.maximum_filter1d(targets, 2 * w + 1, axis=1, mode="wrap")
        src = filtered[w]
        # out[k] = max(out[k], src[k - d])
        if d >= 0:
            np.maximum(out[d:], src[: n_r - d], out=out[d:])
        else:
            np.maximum(out[: n_r + d], src[-d:], out=out[: n_r + d])
    return out


def render_polar(
    uv_m: np.ndarray,
    *,
    range_m: float,
    n_range: int,
    n_azimuth: int,
    beamwidth_rad: float,
    pulse_length_s: float,
    intensity: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """PSF on the PPI grid: (dilated image (n_range, n_azimuth) float32, raw hits of the points).

    `intensity` (P,) gives each point's value (default 1); the PSF takes the maximum.
    """
    k, j, inside = polar_bins(uv_m, range_m=range_m, n_range=n_range, n_azimuth=n_azimuth)
    raw = np.zeros((n_range, n_azimuth), np.float32)
    if intensity is None:
        raw[k[inside], j[inside]] = 1.0
    else:
        np.maximum.at(raw, (k[inside], j[inside]), np.asarray(intensity, np.float32)[inside])
    b = C_LIGHT * pulse_length_s / 4.0
    dk, w = polar_footprint_widths(
        range_bin_m=range_m / n_range,
        azimuth_bin_rad=2.0 * np.pi / n_azimuth,
        beamwidth_rad=beamwidth_rad,
        range_semi_axis_m=max(b, 1e-9),
    )
    return dilate_polar(raw, dk, w), raw


def polar_lookup(
    *, image_size_px: int, metres_per_pixel: float, range_m: float, n_range: int, n_azimuth: int
) -> np.ndarray:
    """(G, G) int64 flat PPI index of every Cartesian pixel centre; `n_range * n_azimuth` outside range."""
    u, v = pixel_centres_m(image_size_px, metres_per_pixel)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    k, j, inside = polar_bins(
        np.stack([uu.ravel(), vv.ravel()], axis=1), range_m=range_m, n_range=n_range, n_azimuth=n_azimuth
    )
    flat = np.where(inside, k * n_azimuth + j, n_range * n_azimuth)
    return flat.reshape(image_size_px, image_size_px)


def polar_to_cartesian(ppi: np.ndarray, lookup: np.ndarray) -> np.ndarray:
    """Resample a PPI grid onto the Cartesian image through `polar_lookup` (nearest bin; 0 outside)."""
    ext = np.concatenate([ppi.ravel(), np.zeros(1, ppi.dtype)])
    return ext[lookup]
