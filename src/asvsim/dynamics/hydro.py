"""Rigid-body + added-mass Coriolis C(nu_r) and damping D(nu_r) (reference §2.1, §2.2).

All functions take the relative velocity nu_r = (u, v, r) in the body frame (m/s, m/s, rad/s)
and return the *force* C(nu_r) nu_r or D(nu_r) nu_r (N, N, N m); the dynamics subtract them.
"""

from __future__ import annotations

from ._jit import njit_inline as njit


@njit
def coriolis_force(
    m11: float, m22: float, m23: float, m32: float, u: float, v: float, r: float
) -> tuple[float, float, float]:
    """C(nu_r) nu_r with C skew-symmetric, built from M (so nu_r . C nu_r = 0).

    c13 = -m22 v - (m23 + m32) r / 2, c23 = m11 u, C = [[0,0,c13],[0,0,c23],[-c13,-c23,0]].
    """
    c13 = -m22 * v - 0.5 * (m23 + m32) * r
    c23 = m11 * u
    return c13 * r, c23 * r, -c13 * u - c23 * v


@njit
def damping_force(d, sway_yaw_factor: float, u: float, v: float, r: float) -> tuple[float, float, float]:
    """D(nu_r) nu_r with linear, |.|-quadratic and cubic terms (reference §2.2).

    Args:
        d: the 17 coefficients in `params.DAMPING_FIELDS` order.
        sway_yaw_factor: shallow-water factor multiplying every sway and yaw coefficient (1 in
            deep water; see `shallow_water`).
        u, v, r: relative velocity, body frame.
    """
    X_u, X_uu, X_uuu = d[0], d[1], d[2]
    Y_v, Y_vv, Y_rv, Y_vvv, Y_r, Y_vr, Y_rr = d[3], d[4], d[5], d[6], d[7], d[8], d[9]
    N_v, N_vv, N_rv, N_r, N_vr, N_rr, N_rrr = d[10], d[11], d[12], d[13], d[14], d[15], d[16]
    au, av, ar = abs(u), abs(v), abs(r)
    f = sway_yaw_factor
    d11 = -X_u - X_uu * au - X_uuu * u * u
    d22 = f * (-Y_v - Y_vv * av - Y_rv * ar - Y_vvv * v * v)
    d23 = f * (-Y_r - Y_vr * av - Y_rr * ar)
    d32 = f * (-N_v - N_vv * av - N_rv * ar)
    d33 = f * (-N_r - N_vr * av - N_rr * ar - N_rrr * r * r)
    return d11 * u, d22 * v + d23 * r, d32 * v + d33 * r
