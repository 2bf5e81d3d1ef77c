"""Value types of the world core and the `Simulator` API: collision info and vessel ground truth.

Frames and units: world NED (x north, y east, z down), body x forward / y starboard, SI units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from asvsim.world.scene import SemanticClass


@dataclass(frozen=True)
class CollisionInfo:
    """The latest contact of a vessel (AirSim CollisionInfo), world NED.

    Attributes:
        has_collided: True once a contact happened since the last clear.
        object_name, object_id: what was hit ("seabed" / -1 for grounding).
        semantic: its semantic class.
        position_n: (3,) impact point, m; normal_n: (3,) unit normal from the obstacle to the hull.
        penetration_m: penetration depth, m; time_s: simulation time of the contact, s.
        collision_count: number of steps with a contact since the last clear.
    """

    has_collided: bool = False
    object_name: str = ""
    object_id: int = -1
    semantic: SemanticClass = SemanticClass.UNKNOWN
    position_n: np.ndarray = field(default_factory=lambda: np.zeros(3))
    normal_n: np.ndarray = field(default_factory=lambda: np.zeros(3))
    penetration_m: float = 0.0
    time_s: float = 0.0
    collision_count: int = 0


@dataclass(frozen=True)
class VesselState:
    """Ground truth of one vessel at `time_s` (world NED / body frame, SI).

    Attributes:
        eta_n: (3,) x_n, y_n (m), psi (rad).
        nu_b: (3,) u, v (m/s, over ground; Mariner: u is U0 + the perturbation), r (rad/s).
        nu_dot_b: (3,) body-frame acceleration u_dot, v_dot (m/s^2), r_dot (rad/s^2).
        velocity_n: (3,) world velocity x_dot, y_dot (m/s), 0 (no heave).
        acceleration_n: (3,) world acceleration (m/s^2), z = 0.
        thrust, angle: (K,) filtered normalised actuator states (Mariner angle: delta in rad).
        thrust_cmd, angle_cmd: (K,) the commands in force.
        thruster_angles_rad: (K,) physical thruster angles.
    """

    name: str
    type: str
    time_s: float
    eta_n: np.ndarray
    nu_b: np.ndarray
    nu_dot_b: np.ndarray
    velocity_n: np.ndarray
    acceleration_n: np.ndarray
    thrust: np.ndarray
    angle: np.ndarray
    thrust_cmd: np.ndarray
    angle_cmd: np.ndarray
    thruster_angles_rad: np.ndarray

    @property
    def speed_mps(self) -> float:
        """Horizontal speed over ground, m/s."""
        return float(math.hypot(self.velocity_n[0], self.velocity_n[1]))
