"""Wind loads tau_wind (N, N, N m) in the body frame.

Two forms:
- physical (`wind_load`): wind speed V_w (m/s) and the world direction beta_w it comes *from*
  (rad, meteorological convention: 0 = a northerly wind blowing towards the south), with air
  density rho_a, projected areas A_F, A_L and the coefficient shapes of Fossen (2021), *Handbook of
  Marine Craft Hydrodynamics and Motion Control*, 2nd ed., §10.1.1, which approximate the
  Isherwood (1972) wind-tunnel data: C_X = -c_x cos(g), C_Y = -c_y sin(g), C_N = -c_n sin(2g),
  g = angle of the apparent wind's origin from the bow (positive from starboard).
- force (`wind_force_load`): the original's form, a force F (N) pushing *towards* the world
  direction beta_f (rad); yaw F*L/4*sin(2*gamma), gamma = beta_f - psi (reference §2.4). In
  `paper` mode it rotates correctly; in `asvsim` mode the sway is mirrored and the gust factor
  g(t) = 1 + sin(t_ns) applies, as in the original code.
"""

from __future__ import annotations

import math

from ._jit import njit_inline as njit

RHO_AIR = 1.225
"""Air density at 15 degC, sea level, kg/m^3."""


@njit
def wind_load(
    psi: float, u: float, v: float, speed: float, from_dir: float,
    frontal_area: float, lateral_area: float, length: float, c_x: float, c_y: float, c_n: float,
) -> tuple[float, float, float]:
    """Physical wind load on a hull moving with over-ground body velocity (u, v)."""
    # wind velocity (blowing towards from_dir + pi) in the world, then air velocity relative to the hull
    wx = -speed * math.cos(from_dir)
    wy = -speed * math.sin(from_dir)
    c, s = math.cos(psi), math.sin(psi)
    ua = c * wx + s * wy - u
    va = -s * wx + c * wy - v
    q = 0.5 * RHO_AIR * (ua * ua + va * va)
    if q == 0.0:
        return 0.0, 0.0, 0.0
    g = math.atan2(-va, -ua)
    return (
        -q * c_x * math.cos(g) * frontal_area,
        -q * c_y * math.sin(g) * lateral_area,
        -q * c_n * math.sin(2.0 * g) * lateral_area * length,
    )


@njit
def wind_force_load(
    psi: float, force: float, towards_dir: float, length: float, t_s: float, original: bool
) -> tuple[float, float, float]:
    """The original's force-in-newtons wind (reference §2.4); `original` keeps its quirks."""
    gamma = towards_dir - psi
    if original:
        gust = 1.0 + math.sin(t_s * 1e9)
        return (
            force * math.cos(gamma) * gust,
            -force * math.sin(gamma) * gust,
            force * math.sin(2.0 * gamma) * gust * length / 4.0,
        )
    return force * math.cos(gamma), force * math.sin(gamma), force * math.sin(2.0 * gamma) * length / 4.0
