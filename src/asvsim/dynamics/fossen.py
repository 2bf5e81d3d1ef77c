"""Fossen 3-DoF manoeuvring model of the small vessels (paper eqs. 1-7, reference §2).

    M nu_r_dot + C(nu_r) nu_r + D(nu_r) nu_r = tau + tau_wind,   nu_r = nu - nu_c,
    eta_dot = R(psi) nu,   nu_dot = nu_r_dot + d(nu_c)/dt.

State (per vessel): x_n, y_n, psi, u, v, r (body frame, over ground), then the K filtered
normalised thrust commands s_k and the K filtered normalised angle commands a_k (first-order
filters, s_dot = (s_cmd - s)/tau_thrust, a_dot = (a_cmd - a)/tau_angle).
"""

from __future__ import annotations

import math

from ._jit import njit_inline as njit
from .current import current_body_rate
from .hydro import coriolis_force, damping_force
from .thrusters import thruster_force
from .wind import wind_force_load, wind_load

# layout of the packed geometry vector `geo`
GEO_L, GEO_AF, GEO_AL, GEO_CX, GEO_CY, GEO_CN = 0, 1, 2, 3, 4, 5
# layout of the per-vessel disturbance vector `env`
ENV_VCX, ENV_VCY, ENV_WIND_SPEED, ENV_WIND_FROM, ENV_WIND_FORCE, ENV_FORCE_DIR, ENV_DEPTH = range(7)
ENV_SIZE = 7


@njit
def fossen_xdot(x, cmd, env, M, Minv, damp, thr, geo, t: float, original: bool, shallow: float, out) -> None:
    """Time derivative of one small-vessel state vector.

    Args:
        x: (6 + 2K,) state. cmd: (2K,) normalised commands (thrusts then angles).
        env: (7,) disturbances (ENV_* layout). M, Minv: (3, 3) mass matrix and inverse.
        damp: (17,) damping coefficients. thr: (K, 5) [x, y, F_max, F_min, theta_max] per thruster
        plus (K, 2) time constants in columns 5, 6. geo: (6,) GEO_* layout.
        t: time, s (only the original's gust factor reads it). original: `asvsim` mode quirks.
        shallow: shallow-water factor on the sway/yaw derivatives. out: (6 + 2K,) written in place.
    """
    K = thr.shape[0]
    psi, u, v, r = x[2], x[3], x[4], x[5]
    vcx, vcy = env[ENV_VCX], env[ENV_VCY]
    c, s = math.cos(psi), math.sin(psi)
    ucb, vcb = c * vcx + s * vcy, -s * vcx + c * vcy
    ur, vr = u - ucb, v - vcb
    cx, cy, cn = coriolis_force(M[0, 0], M[1, 1], M[1, 2], M[2, 1], ur, vr, r)
    dx, dy, dn = damping_force(damp, shallow, ur, vr, r)
    tx, ty, tn = -cx - dx, -cy - dy, -cn - dn
    for k in range(K):
        fx, fy, fn = thruster_force(x[6 + k], x[6 + K + k], thr[k, 0], thr[k, 1], thr[k, 2], thr[k, 3],
                                    thr[k, 4], not original)
        tx += fx
        ty += fy
        tn += fn
    L = geo[GEO_L]
    if env[ENV_WIND_SPEED] > 0.0:
        fx, fy, fn = wind_load(psi, u, v, env[ENV_WIND_SPEED], env[ENV_WIND_FROM], geo[GEO_AF], geo[GEO_AL], L,
                               geo[GEO_CX], geo[GEO_CY], geo[GEO_CN])
        tx += fx
        ty += fy
        tn += fn
    if env[ENV_WIND_FORCE] != 0.0:
        fx, fy, fn = wind_force_load(psi, env[ENV_WIND_FORCE], env[ENV_FORCE_DIR], L, t, original)
        tx += fx
        ty += fy
        tn += fn
    ncu, ncv = current_body_rate(psi, c, s, r, vcx, vcy, original)
    out[3] = Minv[0, 0] * tx + Minv[0, 1] * ty + Minv[0, 2] * tn + ncu
    out[4] = Minv[1, 0] * tx + Minv[1, 1] * ty + Minv[1, 2] * tn + ncv
    out[5] = Minv[2, 0] * tx + Minv[2, 1] * ty + Minv[2, 2] * tn
    out[0] = c * u - s * v
    out[1] = s * u + c * v
    out[2] = r
    for k in range(K):
        out[6 + k] = (cmd[k] - x[6 + k]) / thr[k, 5]
        out[6 + K + k] = (cmd[K + k] - x[6 + K + k]) / thr[k, 6]
