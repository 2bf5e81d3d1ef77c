"""ARPA-like front end: connected blobs of the radar image → target position, extent, intensity."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from asvsim.sensors.radar.psf import pixel_centres_m


@dataclass(frozen=True)
class RadarDetections:
    """K blobs of one radar image (8-connected pixels at or above the detection threshold).

    Attributes:
        position_n: (K, 2) intensity-weighted centroid, world NED (x, y), metres.
        range_m: (K,) distance of the centroid from the antenna, metres.
        bearing_rad: (K,) bearing of the centroid, clockwise from north (true bearing), rad.
        area_m2: (K,) blob area, square metres.
        extent_m: (K, 2) full lengths of the blob's principal axes (major, minor), metres.
        orientation_rad: (K,) direction of the major axis, clockwise from north, in (-pi/2, pi/2].
        mean_intensity: (K,) mean image value over the blob (0..1).
        max_intensity: (K,) peak image value (0..1).
    """

    position_n: np.ndarray
    range_m: np.ndarray
    bearing_rad: np.ndarray
    area_m2: np.ndarray
    extent_m: np.ndarray
    orientation_rad: np.ndarray
    mean_intensity: np.ndarray
    max_intensity: np.ndarray

    def __len__(self) -> int:
        """Number of detections."""
        return int(len(self.range_m))


def detect_blobs(
    image: np.ndarray,
    *,
    metres_per_pixel: float,
    p_radar_n: np.ndarray,
    display_heading_rad: float = 0.0,
    threshold: float = 0.5,
    min_area_m2: float = 0.0,
) -> RadarDetections:
    """Blobs of a Cartesian radar image.

    Args:
        image: (G, G) display image (values 0..1), radar at the centre.
        metres_per_pixel: image scale.
        p_radar_n: (2,) or (3,) antenna position, world NED, metres.
        display_heading_rad: world heading of the display's up axis (0 for north-up; the antenna
            heading for head-up), rad.
        threshold: pixels with value >= threshold form blobs.
        min_area_m2: smaller blobs are dropped.
    """
    img = np.asarray(image, dtype=float)
    g = img.shape[0]
    mask = img >= threshold
    labels, n = ndimage.label(mask, structure=np.ones((3, 3), bool))
    empty = np.zeros(0)
    if n == 0:
        return RadarDetections(np.zeros((0, 2)), empty, empty, empty, np.zeros((0, 2)), empty, empty, empty)
    u, v = pixel_centres_m(g, metres_per_pixel)
    rows, cols = np.nonzero(labels)
    lab = labels[rows, cols] - 1
    w = img[rows, cols]
    uu, vv = u[rows], v[cols]
    cnt = np.bincount(lab, minlength=n).astype(float)
    sw = np.bincount(lab, weights=w, minlength=n)
    mu = np.bincount(lab, weights=w * uu, minlength=n) / sw
    mv = np.bincount(lab, weights=w * vv, minlength=n) / sw
    # second moments (unweighted) for the principal axes
    cu = np.bincount(lab, weights=uu, minlength=n) / cnt
    cv = np.bincount(lab, weights=vv, minlength=n) / cnt
    suu = np.bincount(lab, weights=(uu - cu[lab]) ** 2, minlength=n) / cnt + metres_per_pixel**2 / 12
    svv = np.bincount(lab, weights=(vv - cv[lab]) ** 2, minlength=n) / cnt + metres_per_pixel**2 / 12
    suv = np.bincount(lab, weights=(uu - cu[lab]) * (vv - cv[lab]), minlength=n) / cnt
    tr, det = suu + svv, suu * svv - suv**2
    disc = np.sqrt(np.maximum(tr**2 / 4 - det, 0.0))
    l1, l2 = tr / 2 + disc, np.maximum(tr / 2 - disc, 0.0)
    # a uniform ellipse of semi-axis s has variance s^2 / 4 along it: full length 4 sqrt(var)
    extent = np.stack([4 * np.sqrt(l1), 4 * np.sqrt(l2)], axis=1)
    orient_disp = 0.5 * np.arctan2(2 * suv, suu - svv)  # from the up axis towards the right axis
    order = np.argsort(lab, kind="stable")
    starts = np.searchsorted(lab[order], np.arange(n))
    mx = np.maximum.reduceat(w[order], starts)
    c, s = np.cos(display_heading_rad), np.sin(display_heading_rad)
    dx_n = c * mu - s * mv
    dy_n = s * mu + c * mv
    p = np.asarray(p_radar_n, dtype=float)[:2]
    area = cnt * metres_per_pixel**2
    keep = area >= min_area_m2
    orient = np.mod(orient_disp + display_heading_rad + np.pi / 2, np.pi) - np.pi / 2
    return RadarDetections(
        position_n=np.stack([p[0] + dx_n, p[1] + dy_n], axis=1)[keep],
        range_m=np.hypot(dx_n, dy_n)[keep],
        bearing_rad=np.arctan2(dy_n, dx_n)[keep],
        area_m2=area[keep],
        extent_m=extent[keep],
        orientation_rad=orient[keep],
        mean_intensity=(sw / cnt)[keep],
        max_intensity=np.asarray(mx, float)[keep],
    )
