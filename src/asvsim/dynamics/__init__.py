"""Vessel dynamics: pure functions on batched arrays (Fossen 3-DoF and MSS Mariner models).

Glossary (Fossen 2021 symbols):
    eta_n   [x_n, y_n, psi]: position north/east (m) and heading (rad) in the world NED frame
    nu_b    [u, v, r]: surge, sway (m/s) and yaw rate (rad/s) in the body frame
    nu_c    current velocity in the body frame; nu_r = nu - nu_c the relative velocity
    M       mass matrix (rigid body + added mass); C(nu_r) Coriolis-centripetal; D(nu_r) damping
    tau     thruster forces B(theta) f; tau_wind the wind load

Models return derivatives (`fossen.fossen_xdot`, `mariner.mariner_xdot`); integrators integrate
(`integrators`). `VesselDynamics` binds a `VesselParams` to a physics mode and steps N vessels.
"""

from .integrators import euler_step, rk4_step
from .kinematics import rotation_matrix, wrap_angle
from .model import CALM, MODES, Disturbances, PhysicsMode, VesselDynamics
from .params import ThrusterParams, VesselParams, WindParams
from .shallow_water import shallow_water_factor

__all__ = [
    "CALM", "MODES", "Disturbances", "PhysicsMode", "ThrusterParams", "VesselDynamics", "VesselParams",
    "WindParams", "euler_step", "rk4_step", "rotation_matrix", "shallow_water_factor", "wrap_angle",
]
