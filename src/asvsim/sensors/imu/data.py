"""IMU output container (AirSim `ImuData`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ImuData:
    """One IMU output of each of N vessels.

    Attributes:
        time_s: simulation time, seconds.
        orientation_wxyz: (N, 4) body orientation in the world NED frame, quaternion (w, x, y, z)
            (AirSim reports the true orientation, no noise).
        angular_velocity_b: (N, 3) angular velocity, body frame, rad/s (with noise and bias).
        linear_acceleration_b: (N, 3) specific force (acceleration minus gravity), body frame,
            m/s^2: a vessel at rest reads (0, 0, -9.80665).
        gyro_bias_b, accel_bias_b: (N, 3) the bias states used for this output (ground truth).
    """

    time_s: float
    orientation_wxyz: np.ndarray
    angular_velocity_b: np.ndarray
    linear_acceleration_b: np.ndarray
    gyro_bias_b: np.ndarray
    accel_bias_b: np.ndarray
