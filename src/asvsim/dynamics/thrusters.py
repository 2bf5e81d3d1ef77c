"""Thruster forces tau = B(theta) f (paper eq. 4) and the normalised command mapping.

Normalised commands as the original: thrust s in [0, 1] (or [-1, 1] where reverse is allowed),
F = s*F_max for s >= 0 and s*|F_min| for s < 0; angle a in [0, 1], theta = (a - 0.5)*2*theta_max,
0.5 is straight ahead. theta > 0 points the thrust to starboard.
"""

from __future__ import annotations

import math

from ._jit import njit_inline as njit


@njit
def thruster_force(
    s: float, a: float, x_m: float, y_m: float, max_thrust: float, min_thrust: float, max_angle: float,
    paper_yaw_arm: bool,
) -> tuple[float, float, float]:
    """Body-frame force and yaw moment (N, N, N m) of one thruster at filtered commands (s, a).

    paper_yaw_arm: True uses the paper's yaw arm dx*sin(theta) - dy*cos(theta); False the
    original code's l_x*sin(theta) + l_y*cos(theta) (reference §6 item 1).
    """
    force = s * max_thrust if s >= 0.0 else s * (-min_thrust)
    theta = (a - 0.5) * 2.0 * max_angle
    if theta == 0.0:  # fixed or centred unit: skip the trigonometry
        fx = force
        fy = 0.0
    else:
        fx = force * math.cos(theta)
        fy = force * math.sin(theta)
    if paper_yaw_arm:
        n = x_m * fy - y_m * fx
    else:
        n = x_m * fy + y_m * fx
    return fx, fy, n
