"""IMU after AirSim's `ImuSimple` (noise model of Woodman 2007, sec. 3.2).

Output: true orientation; angular velocity + white noise + bias; specific force
`R_nb^T (a_n - g_n)` (g_n = (0, 0, 9.80665) NED) + white noise + bias. With dt the time since the
previous output (at least `min_sample_time_s`): white sigma = arw / sqrt(dt) (vrw / sqrt(dt));
after each output the bias takes a random-walk step of sigma = stability / sqrt(tau) * sqrt(dt).
An IMU mounted off the body origin also feels the lever-arm terms omega_dot x p + omega x (omega x p).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from asvsim.sensors.base import SensorBase
from asvsim.sensors.frames import BodyPose, quaternion_from_rotation
from asvsim.sensors.imu.config import GRAVITY, ImuCfg
from asvsim.sensors.imu.data import ImuData
from asvsim.sensors.world_view import body_pose


def kinematics_3dof(nu_b: np.ndarray, nu_dot_b: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """3-DOF vessel kinematics for the IMU: (omega_b (N,3), omega_dot_b (N,3), a_b (N,3)).

    `nu_b` = [u, v, r] and `nu_dot_b` = d/dt [u, v, r] (body frame); the acceleration of the body
    origin in body components is a_b = [u_dot - v r, v_dot + u r, 0].
    """
    nu = np.atleast_2d(np.asarray(nu_b, float))
    nd = np.atleast_2d(np.asarray(nu_dot_b, float))
    n = nu.shape[0]
    omega = np.zeros((n, 3))
    omega[:, 2] = nu[:, 2]
    omega_dot = np.zeros((n, 3))
    omega_dot[:, 2] = nd[:, 2]
    a = np.zeros((n, 3))
    a[:, 0] = nd[:, 0] - nu[:, 1] * nu[:, 2]
    a[:, 1] = nd[:, 1] + nu[:, 0] * nu[:, 2]
    return omega, omega_dot, a


class Imu(SensorBase[ImuData]):
    """IMUs of configuration `cfg` on each of N vessels.

    Args:
        cfg: configuration (default `ImuCfg()`).
        rng: generator for the noise (required when `cfg.generate_noise`).
    """

    _state_attrs = ("_gyro_bias", "_accel_bias", "_last_t")

    def __init__(self, cfg: ImuCfg | None = None, *, rng: np.random.Generator | None = None) -> None:
        self.cfg = cfg if cfg is not None else ImuCfg()
        if self.cfg.generate_noise and rng is None:
            raise ValueError("rng: a numpy.random.Generator is required when cfg.generate_noise is True")
        self.rng = rng
        self._gyro_bias: np.ndarray | None = None
        self._accel_bias: np.ndarray | None = None
        self._last_t: float | None = None
        self._data: ImuData | None = None

    def reset(self, time_s: float = 0.0) -> None:
        """Biases back to their turn-on values; the noise clock restarts at `time_s`."""
        self._gyro_bias = None
        self._accel_bias = None
        self._last_t = float(time_s)
        self._data = None

    def update(self, sim: Any, vessel_name: str, t: float) -> None:
        """One output for vessel `vessel_name` of simulator `sim` at time t (s)."""
        st = sim.vessel_state(vessel_name)
        pose = body_pose(sim, vessel_name)
        omega = np.array([[0.0, 0.0, float(st.nu_b[2])]])
        omega_dot = np.array([[0.0, 0.0, float(st.nu_dot_b[2])]])
        a_b = np.einsum("nji,j->ni", pose.R_nb, np.asarray(st.acceleration_n, float))  # world -> body
        self.measure(time_s=t, pose=pose, omega_b=omega, a_b=a_b, omega_dot_b=omega_dot)

    def measure(
        self,
        *,
        time_s: float,
        pose: BodyPose,
        omega_b: np.ndarray,
        a_b: np.ndarray,
        omega_dot_b: np.ndarray | None = None,
    ) -> ImuData:
        """One output.

        Args:
            time_s: simulation time, seconds.
            pose: the N bodies (orientation R_nb).
            omega_b: (N, 3) body angular velocity, rad/s.
            a_b: (N, 3) acceleration of the body origin, body components, m/s^2 (no gravity).
            omega_dot_b: (N, 3) angular acceleration, rad/s^2 (for the lever arm; default 0).
        """
        cfg = self.cfg
        n = pose.n
        omega = np.asarray(omega_b, float).reshape(n, 3)
        acc = np.asarray(a_b, float).reshape(n, 3)
        p = np.asarray(cfg.mount.p_bs_b, float)
        if np.any(p != 0.0):
            wd = np.zeros((n, 3)) if omega_dot_b is None else np.asarray(omega_dot_b, float).reshape(n, 3)
            acc = acc + np.cross(wd, p) + np.cross(omega, np.cross(omega, p))
        g_b = np.einsum("nji,j->ni", pose.R_nb, np.array([0.0, 0.0, GRAVITY]))
        specific = acc - g_b
        r_bs = cfg.mount.R_bs
        gyro = omega @ r_bs  # body -> sensor axes: R_bs^T v
        accel = specific @ r_bs
        if self._gyro_bias is None or self._gyro_bias.shape[0] != n:
            self._gyro_bias = np.tile(np.asarray(cfg.gyro_turn_on_bias, float), (n, 1))
            self._accel_bias = np.tile(np.asarray(cfg.accel_turn_on_bias, float), (n, 1))
        gb, ab = self._gyro_bias, self._accel_bias
        assert gb is not None and ab is not None  # set just above
        if cfg.generate_noise:
            last = self._last_t if self._last_t is not None else time_s
            dt = max(time_s - last, cfg.min_sample_time_s)
            sq = math.sqrt(dt)
            assert self.rng is not None  # required at construction when generate_noise
            z = self.rng.standard_normal((4, n, 3))
            gyro = gyro + z[0] * (cfg.gyro_arw / sq) + gb
            accel = accel + z[2] * (cfg.accel_vrw / sq) + ab
            self._gyro_bias = gb + z[1] * (cfg.gyro_bias_stability / math.sqrt(cfg.gyro_tau_s) * sq)
            self._accel_bias = ab + z[3] * (cfg.accel_bias_stability / math.sqrt(cfg.accel_tau_s) * sq)
        else:
            gyro = gyro + gb
            accel = accel + ab
        self._last_t = float(time_s)
        self._data = ImuData(
            time_s=float(time_s),
            orientation_wxyz=quaternion_from_rotation(pose.R_nb @ r_bs),
            angular_velocity_b=gyro,
            linear_acceleration_b=accel,
            gyro_bias_b=gb,
            accel_bias_b=ab,
        )
        return self._data
