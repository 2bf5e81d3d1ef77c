"""The Mariner-class cargo ship: Fossen's MSS `mariner.m` (Chislett & Strom-Tejsen 1965, Hy-5).

State (per vessel): x_n, y_n, psi, u (surge *perturbation* about U0, m/s), v (m/s), r (rad/s),
s (filtered propulsion command), delta (rudder angle, rad). Reference §3.4 and §7 give the
equations; the coefficients are the nondimensional prime-system values of §1.4.

Rudder (paper mode, MSS semantics): delta_c = (a - 0.5) * 2 * 40 deg (a > 0.5 gives a port turn,
the same sign as an aft thruster angle), saturated at +-40 deg; delta_dot = delta_c - delta
saturated at +-5 deg/s. In `asvsim` mode delta = a - 0.5 rad applied instantly (reference §4.2).

Propulsion (paper mode; MSS and ASVSim have none): the MSS polynomial is a perturbation model
about service speed U0, in which the propeller thrust at service RPM is already balanced against
the resistance. asvsim adds the thrust change Delta X = R0 (s|s| - 1) with thrust proportional to
the square of the propeller command s (s = 1: service RPM, steady speed U0) and R0 the resistance
at U0 estimated from the surge derivative, R0 = -X_u' (rho/2) L^2 U0^2 / 2 (R ~ U^2 gives
dR/du = 2 R0 / U0) = 727 kN. Steady speed is then close to s*U0 for s in [0.5, 1]; below s = 0.4
the polynomial is outside its fitted range and the ship does not stop.

Current and wind (paper mode): the hydrodynamics act on the motion relative to the water, so a
constant current adds its world velocity to eta_dot; wind loads are added to X', Y', N' after
nondimensionalisation with (rho/2) L^2 U^2 (and L^3 for N).
"""

from __future__ import annotations

import math

from ._jit import njit_inline as njit
from .kinematics import world_to_body
from .wind import wind_force_load, wind_load

RHO_WATER = 1025.0
"""Sea-water density used by the prime system, kg/m^3."""

MAX_RUDDER_RAD = math.radians(40.0)
MAX_RUDDER_RATE_RADPS = math.radians(5.0)

# index of each coefficient in the packed vector (params.MARINER_FIELDS order)
_M, _IZ, _XG, _XUD, _YVD, _YRD, _NVD, _NRD = 0, 1, 2, 3, 4, 5, 6, 7


@njit
def mariner_forces(c, up: float, vp: float, rp: float, d: float, shallow: float) -> tuple[float, float, float]:
    """Nondimensional X', Y', N' of mariner.m for primed states (u', v', r') and rudder d (rad).

    `shallow` multiplies the linear sway/yaw derivatives (Y_v, Y_r, N_v, N_r and their u terms).
    """
    X = (
        c[8] * up + c[9] * up * up + c[10] * up ** 3 + c[11] * vp * vp + c[12] * rp * rp
        + c[13] * rp * vp + c[14] * d * d + c[15] * up * d * d + c[16] * vp * d + c[17] * up * vp * d
    )
    Y = (
        shallow * (c[18] * vp + c[19] * rp + c[22] * vp * up + c[23] * rp * up)
        + c[20] * vp ** 3 + c[21] * vp * vp * rp + c[24] * d + c[25] * d ** 3 + c[26] * up * d
        + c[27] * up * up * d + c[28] * vp * d * d + c[29] * vp * vp * d
        + (c[30] + c[31] * up + c[32] * up * up)
    )
    N = (
        shallow * (c[33] * vp + c[34] * rp + c[37] * vp * up + c[38] * rp * up)
        + c[35] * vp ** 3 + c[36] * vp * vp * rp + c[39] * d + c[40] * d ** 3 + c[41] * up * d
        + c[42] * up * up * d + c[43] * vp * d * d + c[44] * vp * vp * d
        + (c[45] + c[46] * up + c[47] * up * up)
    )
    return X, Y, N


@njit
def mariner_xdot(x, cmd, env, coef, geo, t: float, original: bool, shallow: float, out) -> None:
    """Time derivative of one Mariner state vector (see the module docstring for the layout).

    Args:
        x: (8,) state. cmd: (2,) normalised (thrust s, angle a). env: (7,) disturbances
        (current vx, vy, wind speed, wind from-dir, wind force, force towards-dir, depth).
        coef: (48,) nondimensional coefficients. geo: (8,) [L, U0, R0, tau_s, A_F, A_L, c_x, c_y, c_n]
        packed as documented in `VesselDynamics`. out: (8,) derivative, written in place.
    """
    L, U0, R0, tau_s = geo[0], geo[1], geo[2], geo[3]
    psi, u, v, r, s, delta = x[2], x[3], x[4], x[5], x[6], x[7]
    U = math.sqrt((U0 + u) ** 2 + v * v)
    if U < 1e-6:
        U = 1e-6
    if original:
        d = cmd[1] - 0.5
        if d > MAX_RUDDER_RAD:
            d = MAX_RUDDER_RAD
        elif d < -MAX_RUDDER_RAD:
            d = -MAX_RUDDER_RAD
    else:
        d = delta
    up, vp, rp = u / U, v / U, r * L / U
    X, Y, N = mariner_forces(coef, up, vp, rp, d, shallow)
    vx, vy = 0.0, 0.0
    if not original:
        q = 0.5 * RHO_WATER * L * L * U * U
        vx, vy = env[0], env[1]
        ucx, vcx = world_to_body(psi, vx, vy)
        fx = R0 * (s * abs(s) - 1.0)
        fy = 0.0
        fn = 0.0
        if env[2] > 0.0:
            wx, wy, wn = wind_load(psi, U0 + u + ucx, v + vcx, env[2], env[3], geo[4], geo[5], L,
                                   geo[6], geo[7], geo[8])
            fx += wx
            fy += wy
            fn += wn
        if env[4] != 0.0:
            wx, wy, wn = wind_force_load(psi, env[4], env[5], L, t, False)
            fx += wx
            fy += wy
            fn += wn
        X += fx / q
        Y += fy / q
        N += fn / (q * L)
    m11 = coef[_M] - coef[_XUD]
    m22 = coef[_M] - coef[_YVD]
    m23 = coef[_M] * coef[_XG] - coef[_YRD]
    m32 = coef[_M] * coef[_XG] - coef[_NVD]
    m33 = coef[_IZ] - coef[_NRD]
    det = m22 * m33 - m23 * m32
    out[3] = X * (U * U / L) / m11
    out[4] = -(-m33 * Y + m23 * N) * (U * U / L) / det
    out[5] = (-m32 * Y + m22 * N) * (U * U / (L * L)) / det
    c, sn = math.cos(psi), math.sin(psi)
    out[0] = (c * (U0 / U + up) - sn * vp) * U + vx
    out[1] = (sn * (U0 / U + up) + c * vp) * U + vy
    out[2] = r
    if original:
        out[6] = 0.0
        out[7] = 0.0
    else:
        out[6] = (cmd[0] - s) / tau_s
        dc = (cmd[1] - 0.5) * 2.0 * MAX_RUDDER_RAD
        rate = dc - delta
        if rate > MAX_RUDDER_RATE_RADPS:
            rate = MAX_RUDDER_RATE_RADPS
        elif rate < -MAX_RUDDER_RATE_RADPS:
            rate = -MAX_RUDDER_RATE_RADPS
        out[7] = rate
