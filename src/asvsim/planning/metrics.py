"""Path-following errors after Lekkas & Fossen (2014), as the ASVSim paper reports them (Fig. 11).

Lekkas, A. M. and Fossen, T. I., "Minimization of cross-track and along-track errors for path tracking
of marine underactuated vehicles", ECC 2014. For a straight path from waypoint ``p_k`` to ``p_{k+1}``
with path-tangential angle ``alpha_k = atan2(y_{k+1} - y_k, x_{k+1} - x_k)`` the errors of a vessel at
``p`` are the coordinates of ``p - p_k`` in the path-tangential frame:

    [s, e]^T = R(alpha_k)^T (p - p_k),   R(a) = [[cos a, -sin a], [sin a, cos a]]

    s = (x - x_k) cos alpha_k + (y - y_k) sin alpha_k      along-track distance (m)
    e = -(x - x_k) sin alpha_k + (y - y_k) cos alpha_k     cross-track error (m)

and the heading error is ``wrap(psi - alpha_k)``. In the NED frame (x north, y east, psi clockwise from
north) ``e > 0`` means the vessel is to starboard of the path and a positive heading error means it
points to starboard of the path direction. The along-track error is ``s - |p_{k+1} - p_k|`` (negative
before the end of the segment). For a circular path the path-tangential frame sits at the closest point
on the circle (:func:`circle_errors`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from asvsim.dynamics.kinematics import wrap_angle

__all__ = [
    "PathErrors",
    "segment_errors",
    "circle_errors",
    "waypoint_errors",
    "summarize",
]


@dataclass(frozen=True)
class PathErrors:
    """Path-following errors for N samples.

    Attributes:
        along_track_m: (N,) along-track distance s from the segment start (m).
        along_track_error_m: (N,) s minus the segment length (m); not defined for circles (nan).
        cross_track_m: (N,) cross-track error e (m), > 0 to starboard of the path.
        heading_error_rad: (N,) wrap(psi - alpha) (rad), > 0 pointing to starboard of the path.
        path_angle_rad: (N,) path-tangential angle alpha (rad).
    """

    along_track_m: np.ndarray
    along_track_error_m: np.ndarray
    cross_track_m: np.ndarray
    heading_error_rad: np.ndarray
    path_angle_rad: np.ndarray


def _points(p_n: np.ndarray) -> np.ndarray:
    p = np.asarray(p_n, dtype=np.float64)
    if p.ndim == 1:
        p = p[None]
    if p.ndim != 2 or p.shape[1] < 2:
        raise ValueError(f"p_n: expected shape (N, 2) or (N, 3) [x_n, y_e(, psi)], got {p.shape}")
    return p[:, :2]


def segment_errors(p_n: np.ndarray, psi_rad: np.ndarray, start_n: np.ndarray, end_n: np.ndarray) -> PathErrors:
    """Errors to the straight segment ``start_n -> end_n``.

    Args:
        p_n: (N, 2) positions [x_n, y_e] (m).
        psi_rad: (N,) headings (rad).
        start_n, end_n: (2,) or (N, 2) segment ends (m); per-sample ends allow a switching active
            segment. Zero-length segments raise ValueError.
    """
    p = _points(p_n)
    a = np.broadcast_to(np.asarray(start_n, dtype=np.float64), p.shape)
    b = np.broadcast_to(np.asarray(end_n, dtype=np.float64), p.shape)
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])
    if np.any(length <= 0):
        raise ValueError("start_n / end_n: segments must have non-zero length")
    alpha = np.arctan2(d[:, 1], d[:, 0])
    c, s = np.cos(alpha), np.sin(alpha)
    dx, dy = p[:, 0] - a[:, 0], p[:, 1] - a[:, 1]
    along = dx * c + dy * s
    cross = -dx * s + dy * c
    heading = np.asarray(wrap_angle(np.asarray(psi_rad, dtype=np.float64).reshape(-1) - alpha))
    return PathErrors(along, along - length, cross, heading, alpha)


def circle_errors(
    p_n: np.ndarray, psi_rad: np.ndarray, center_n: np.ndarray, radius_m: float, *, clockwise: bool = True
) -> PathErrors:
    """Errors to a circle of ``radius_m`` around ``center_n``, travelled clockwise (a starboard turn in NED).

    The path-tangential frame sits at the closest point on the circle, angle ``theta`` around the
    centre: ``alpha = theta + pi/2`` clockwise (``theta - pi/2`` counter-clockwise). The cross-track
    error is then ``R - |p - c|`` clockwise (the centre is to starboard) and ``|p - c| - R``
    counter-clockwise; ``along_track_m`` is the arc length from the circle's northmost point in the
    direction of travel, in [0, 2 pi R).
    """
    if not radius_m > 0:
        raise ValueError(f"radius_m: must be > 0, got {radius_m!r}")
    p = _points(p_n)
    c = np.asarray(center_n, dtype=np.float64).reshape(2)
    rel = p - c
    dist = np.hypot(rel[:, 0], rel[:, 1])
    theta = np.arctan2(rel[:, 1], rel[:, 0])
    sign = 1.0 if clockwise else -1.0
    alpha = np.asarray(wrap_angle(theta + sign * 0.5 * np.pi))
    cross = sign * (radius_m - dist)
    arc = np.mod(sign * theta, 2.0 * np.pi) * radius_m
    heading = np.asarray(wrap_angle(np.asarray(psi_rad, dtype=np.float64).reshape(-1) - alpha))
    return PathErrors(arc, np.full_like(arc, np.nan), cross, heading, alpha)


def waypoint_errors(p_n: np.ndarray, psi_rad: np.ndarray, path_n: np.ndarray, active_index: np.ndarray) -> PathErrors:
    """Errors to the active leg of a waypoint path, sample by sample.

    ``path_n`` (P, 2) is the start followed by the waypoints; ``active_index`` (N,) int is the index in
    ``path_n`` of the waypoint being steered to at each sample (1..P-1), so the active leg runs from
    ``path_n[i - 1]`` to ``path_n[i]``. Indices past the last waypoint stay on the last leg.
    """
    path = np.asarray(path_n, dtype=np.float64)
    if path.ndim != 2 or path.shape[0] < 2 or path.shape[1] != 2:
        raise ValueError(f"path_n: expected shape (P >= 2, 2), got {path.shape}")
    idx = np.clip(np.asarray(active_index, dtype=np.int64).reshape(-1), 1, path.shape[0] - 1)
    return segment_errors(p_n, psi_rad, path[idx - 1], path[idx])


def summarize(errors: PathErrors) -> dict[str, float]:
    """Max |e|, RMS e (m), and max / RMS |heading error| (deg) over the samples."""
    e = errors.cross_track_m
    h = np.degrees(errors.heading_error_rad)
    return {
        "max_cross_track_m": float(np.max(np.abs(e))) if e.size else 0.0,
        "rms_cross_track_m": float(np.sqrt(np.mean(e**2))) if e.size else 0.0,
        "max_heading_error_deg": float(np.max(np.abs(h))) if h.size else 0.0,
        "rms_heading_error_deg": float(np.sqrt(np.mean(h**2))) if h.size else 0.0,
    }
