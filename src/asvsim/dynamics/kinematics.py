"""Kinematics eta_dot = R(psi) nu (paper eq. 1) and angle helpers.

eta_n = [x_n, y_n, psi] in the world NED frame (m, m, rad); nu_b = [u, v, r] in the body frame
(m/s, m/s, rad/s). psi is clockwise from north; r > 0 turns to starboard.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import njit


@njit
def body_to_world(psi: float, u: float, v: float) -> tuple[float, float]:
    """Rotate a body-frame planar vector (u, v) into the world frame: R(psi) [u, v]."""
    c = math.cos(psi)
    s = math.sin(psi)
    return c * u - s * v, s * u + c * v


@njit
def world_to_body(psi: float, x: float, y: float) -> tuple[float, float]:
    """Rotate a world-frame planar vector (x, y) into the body frame: R(psi)^T [x, y]."""
    c = math.cos(psi)
    s = math.sin(psi)
    return c * x + s * y, -s * x + c * y


def wrap_angle(angle: np.ndarray | float) -> np.ndarray | float:
    """Wrap angles to (-pi, pi], rad; a scalar gives a float, an array an array.

    Examples:
        >>> wrap_angle(3 * np.pi / 2)  # 270 deg is -90 deg
        -1.5707963267948966
        >>> wrap_angle(-np.pi)  # the interval is open at -pi
        3.141592653589793
        >>> wrap_angle(np.array([0.0, 2 * np.pi + 0.5]))
        array([0. , 0.5])
    """
    wrapped = np.pi - np.mod(np.pi - np.asarray(angle, dtype=float), 2.0 * np.pi)
    return float(wrapped) if np.ndim(wrapped) == 0 else wrapped


def rotation_matrix(psi: np.ndarray) -> np.ndarray:
    """R(psi) of paper eq. (1), batched: (..., 3, 3)."""
    psi = np.asarray(psi, dtype=float)
    c, s = np.cos(psi), np.sin(psi)
    R = np.zeros(psi.shape + (3, 3))
    R[..., 0, 0], R[..., 0, 1], R[..., 1, 0], R[..., 1, 1], R[..., 2, 2] = c, -s, s, c, 1.0
    return R
