"""Encounter geometry on batched ship states: range, bearings, CPA and TCPA.

Frames and units: positions `p_*` are (..., 2) arrays [x_n, y_n] in the world NED frame (m, x north,
y east); velocities `v_*` are (..., 2) arrays [v_n, v_e] over ground (m/s); headings and courses are
rad, clockwise from north. Leading axes broadcast against each other (one own ship against N
targets, or N x N pairs), so a function written for one pair works for many.

CPA (closest point of approach) assumes both ships hold their velocity: the relative position
`d(t) = d0 + v_rel t` (target minus own) is closest at `TCPA = -(d0 . v_rel) / |v_rel|^2`, and
`CPA = |d0 + v_rel TCPA|`. TCPA < 0 means the CPA lies in the past (the range is opening); CPA is
then the distance of that past closest point of the straight tracks. With zero relative velocity
(|v_rel| below `V_REL_EPS`) the range never changes: TCPA = 0 and CPA = the current range.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from asvsim.colreg._checks import finite_array

TWO_PI = 2.0 * np.pi
V_REL_EPS = 1e-9
"""Relative speed (m/s) below which two ships count as moving together (TCPA = 0, CPA = range)."""


def wrap_pi(angle: ArrayLike) -> NDArray[np.float64]:
    """Angles wrapped to (-pi, pi], rad."""
    a = np.asarray(angle, dtype=np.float64)
    return np.pi - np.mod(np.pi - a, TWO_PI)


def wrap_2pi(angle: ArrayLike) -> NDArray[np.float64]:
    """Angles wrapped to [0, 2 pi), rad."""
    a = np.mod(np.asarray(angle, dtype=np.float64), TWO_PI)
    return np.where(a >= TWO_PI, 0.0, a)


def wrap_2pi_one(angle: float) -> float:
    """`wrap_2pi` of one angle (rad), in scalar arithmetic: [0, 2 pi)."""
    a = angle % TWO_PI
    return 0.0 if a >= TWO_PI else a


def velocity_ned(sog: ArrayLike, cog: ArrayLike) -> NDArray[np.float64]:
    """Velocity over ground (..., 2) [v_n, v_e] in m/s from speed `sog` (m/s) and course `cog` (rad)."""
    s = finite_array(sog, "sog")
    c = finite_array(cog, "cog")
    return np.stack(np.broadcast_arrays(s * np.cos(c), s * np.sin(c)), axis=-1)


def range_m(p_own: ArrayLike, p_tgt: ArrayLike) -> NDArray[np.float64]:
    """Distance between own and target positions (m); shape: the broadcast leading axes."""
    d = finite_array(p_tgt, "p_tgt", 2) - finite_array(p_own, "p_own", 2)
    return np.hypot(d[..., 0], d[..., 1])


def true_bearing(p_own: ArrayLike, p_tgt: ArrayLike) -> NDArray[np.float64]:
    """True bearing of the target from own (rad, [0, 2 pi), clockwise from north)."""
    d = finite_array(p_tgt, "p_tgt", 2) - finite_array(p_own, "p_own", 2)
    return wrap_2pi(np.arctan2(d[..., 1], d[..., 0]))


def relative_bearing(p_own: ArrayLike, psi_own: ArrayLike, p_tgt: ArrayLike) -> NDArray[np.float64]:
    """Bearing of the target relative to own bow (rad, [0, 2 pi)): 0 dead ahead, pi/2 starboard beam."""
    psi = finite_array(psi_own, "psi_own")
    return wrap_2pi(true_bearing(p_own, p_tgt) - psi)


def cpa_tcpa(
    p_own: ArrayLike, v_own: ArrayLike, p_tgt: ArrayLike, v_tgt: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """CPA distance (m) and TCPA (s) of own and target at constant velocity (see the module docstring).

    Returns:
        (cpa_m, tcpa_s), each with the broadcast leading shape. TCPA < 0: the CPA has passed.
    """
    d = finite_array(p_tgt, "p_tgt", 2) - finite_array(p_own, "p_own", 2)
    w = finite_array(v_tgt, "v_tgt", 2) - finite_array(v_own, "v_own", 2)
    d, w = np.broadcast_arrays(d, w)
    w2 = np.einsum("...i,...i->...", w, w)
    moving = w2 > V_REL_EPS**2
    tcpa = np.where(moving, -np.einsum("...i,...i->...", d, w) / np.where(moving, w2, 1.0), 0.0)
    closest = d + w * tcpa[..., None]
    return np.hypot(closest[..., 0], closest[..., 1]), tcpa


def pair_cpa_tcpa(dx_m: float, dy_m: float, wx_mps: float, wy_mps: float) -> tuple[float, float]:
    """`cpa_tcpa` of one pair in scalar arithmetic: target minus own position (m) and velocity (m/s), NED.

    Returns (cpa_m, tcpa_s); TCPA = 0 and CPA = range when the relative speed is below `V_REL_EPS`.
    """
    w2 = wx_mps * wx_mps + wy_mps * wy_mps
    tcpa = -(dx_m * wx_mps + dy_m * wy_mps) / w2 if w2 > V_REL_EPS**2 else 0.0
    return math.hypot(dx_m + wx_mps * tcpa, dy_m + wy_mps * tcpa), tcpa
