"""Irrotational current, constant in the world frame (paper eqs. 2-3, reference §2.3, §6.2).

The current is given as a speed V_c (m/s) and the world NED direction beta_c it flows *towards*
(rad, 0 = north): v_c = V_c [cos beta_c, sin beta_c]. In the body frame nu_c = R(psi)^T v_c and
its derivative while turning is d(nu_c)/dt = r dR(psi)^T/dpsi v_c.
"""

from __future__ import annotations

import math

from ._jit import njit_inline as njit


@njit
def current_body_rate(psi: float, c: float, s: float, r: float, vx: float, vy: float,
                      original_bug: bool) -> tuple[float, float]:
    """d(nu_c)/dt in the body frame (m/s^2) for a constant world current (vx, vy).

    c, s: cos(psi), sin(psi) (passed in so the caller's trigonometry is reused).

    original_bug=True reproduces ASVSim's term: the quaternion z component sin(psi/2) used as the
    angle and a wrong sign in the (2,2) entry (reference §2.3, §6 item 2).
    """
    if original_bug:
        q = math.sin(0.5 * psi)
        sq, cq = math.sin(q), math.cos(q)
        return r * (-sq * vx + cq * vy), r * (-cq * vx + sq * vy)
    return r * (-s * vx + c * vy), r * (-c * vx - s * vy)
