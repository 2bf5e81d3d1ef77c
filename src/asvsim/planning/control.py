"""Low-level controller: a planner's (v, omega) command to normalised thruster commands.

The DWA and MPPI planners output a forward speed ``v`` (m/s) and a yaw rate ``omega`` (rad/s). This
module turns them into the normalised commands of :meth:`asvsim.dynamics.VesselDynamics.step` for a
vessel with azimuth thrusters (the MilliAmpere: two full-azimuth units 1.8 m fore and aft), batched
over N vessels:

1. **Speed and yaw-rate control** (per vessel, body frame). Feed-forward of the model's own damping at
   the setpoint plus a proportional term scaled by the inertia and a bounded integral term:

       X = -d_u(v_d) + m_11 (k_u (v_d - u) + k_iu I_u),   d_u(u) = X_u u + X_uu |u| u + X_uuu u^3
       N = -d_r(omega_d) + m_33 (k_r (omega_d - r) + k_ir I_r),   d_r(r) = N_r r + N_rr |r| r + N_rrr r^3
       Y = -m_22 k_v v   (sway is damped towards 0, so the vessel moves along its heading)

   The sway term uses the azimuth thrusters' side force: without it the MilliAmpere model slips
   sideways at up to 1 m/s in gentle turns (its ``m u r`` term against weak sway damping), far from the
   planners' motion along the heading. ``k_v = 0`` requests no sway force.

   with the integrators ``I_u``, ``I_r`` of the errors clamped to +-``integral_limit``.
2. **Thrust allocation.** The generalised force ``tau = [X, Y, N]`` is distributed over the K thrusters
   with the minimum-norm solution ``f = B^+ tau`` of ``B f = tau``, where ``f`` stacks each thruster's
   body force (fx_k, fy_k) and ``B`` has columns ``[1, 0, -y_k]`` and ``[0, 1, x_k]`` (yaw moment
   ``x fy - y fx``). If a thruster would exceed ``max_thrust_n``, the sway-and-yaw part is kept and the
   surge part scaled down until every thruster fits (yaw priority); if the sway-and-yaw part alone does
   not fit it is scaled too.
3. **Normalisation.** ``s_k = |f_k| / max_thrust_n``, ``theta_k = atan2(fy_k, fx_k)``,
   ``a_k = 0.5 + theta_k / (2 max_angle_rad)``.

Only vessels whose thrusters all turn a full circle (``max_angle_rad >= pi``) and that use the Fossen
model are supported; others raise ValueError. Units SI; frames body (x forward, y starboard).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from asvsim.dynamics import VesselDynamics

__all__ = ["SpeedYawRateGains", "SpeedYawRateController"]


@dataclass(frozen=True, kw_only=True)
class SpeedYawRateGains:
    """Gains of :class:`SpeedYawRateController` (1/s and 1/s^2), and the integral clamp."""

    k_u: float = 0.8
    k_iu: float = 0.05
    k_r: float = 2.0
    k_ir: float = 0.2
    k_v: float = 1.0
    integral_limit: float = 2.0

    def __post_init__(self) -> None:
        for name in ("k_u", "k_iu", "k_r", "k_ir", "k_v", "integral_limit"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise ValueError(f"{name}: must be a finite number >= 0, got {value!r}")


class SpeedYawRateController:
    """Map (v_d, omega_d) setpoints to normalised thruster commands for N vessels (see module doc).

    The controller keeps the two integrator states (N, 2); :meth:`reset` clears them.
    """

    def __init__(self, dynamics: VesselDynamics, gains: SpeedYawRateGains | None = None, n: int = 1) -> None:
        params = dynamics.params
        if params.model != "fossen":
            raise ValueError(f"dynamics: the controller needs a Fossen-model vessel, got model {params.model!r}")
        bad = [k for k, t in enumerate(params.thrusters) if t.max_angle_rad < math.pi - 1e-9]
        if bad:
            raise ValueError(
                f"dynamics: thrusters {bad} of {params.display_name} do not turn a full circle "
                "(max_angle_rad < pi); the allocation needs azimuth thrusters"
            )
        self.dynamics = dynamics
        self.gains = gains if gains is not None else SpeedYawRateGains()
        m = np.asarray(params.mass_matrix, dtype=np.float64)
        self._m11 = float(m[0, 0])
        self._m22 = float(m[1, 1])
        self._m33 = float(m[2, 2])
        d = params.damping
        self._xu = (float(d["X_u"]), float(d["X_uu"]), float(d["X_uuu"]))
        self._nr = (float(d["N_r"]), float(d["N_rr"]), float(d["N_rrr"]))
        k = len(params.thrusters)
        b = np.zeros((3, 2 * k))
        for i, t in enumerate(params.thrusters):
            b[:, 2 * i] = (1.0, 0.0, -t.y_m)
            b[:, 2 * i + 1] = (0.0, 1.0, t.x_m)
        self._b_pinv = np.linalg.pinv(b)  # (2K, 3)
        self._fmax = np.array([t.max_thrust_n for t in params.thrusters])
        self._amax = np.array([t.max_angle_rad for t in params.thrusters])
        self._k = k
        self.integral = np.zeros((int(n), 2))

    def reset(self, n: int | None = None) -> None:
        """Zero the integrators (and resize them to ``n`` vessels if given)."""
        self.integral = np.zeros((self.integral.shape[0] if n is None else int(n), 2))

    def generalized_force(
        self, nu_b: np.ndarray, v_d: np.ndarray, omega_d: np.ndarray, dt: float, integral: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(X, Y, N (each (N,)), new integral (N, 2)) for body velocities ``nu_b`` (N, 3) and setpoints."""
        g = self.gains
        u, r = nu_b[:, 0], nu_b[:, 2]
        e_u = v_d - u
        e_r = omega_d - r
        integ = np.clip(integral + dt * np.stack([e_u, e_r], axis=1), -g.integral_limit, g.integral_limit)
        xu, xuu, xuuu = self._xu
        nr, nrr, nrrr = self._nr
        damp_u = xu * v_d + xuu * np.abs(v_d) * v_d + xuuu * v_d**3
        damp_r = nr * omega_d + nrr * np.abs(omega_d) * omega_d + nrrr * omega_d**3
        force_x = -damp_u + self._m11 * (g.k_u * e_u + g.k_iu * integ[:, 0])
        moment_n = -damp_r + self._m33 * (g.k_r * e_r + g.k_ir * integ[:, 1])
        force_y = -self._m22 * g.k_v * nu_b[:, 1]
        return force_x, force_y, moment_n, integ

    def allocate(self, force_x: np.ndarray, moment_n: np.ndarray, force_y: np.ndarray | None = None) -> np.ndarray:
        """Thruster forces (N, K, 2) [fx, fy] (N) for the requested body forces and moment.

        Surge force ``force_x``, yaw moment ``moment_n`` and sway force ``force_y`` (default 0), each (N,).

        Minimum-norm allocation with sway-and-yaw priority under ``max_thrust_n`` (module doc, step 2).
        """
        n = force_x.shape[0]
        zeros = np.zeros(n)
        fy = zeros if force_y is None else force_y
        f_yaw = (np.stack([zeros, fy, moment_n], axis=1) @ self._b_pinv.T).reshape(n, self._k, 2)
        f_surge = (np.stack([force_x, zeros, zeros], axis=1) @ self._b_pinv.T).reshape(n, self._k, 2)
        fmax = self._fmax[None, :]
        # scale the yaw part alone into the limits first
        yaw_mag = np.hypot(f_yaw[..., 0], f_yaw[..., 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            yaw_scale = np.min(np.where(yaw_mag > fmax, fmax / yaw_mag, 1.0), axis=1)
        f_yaw *= yaw_scale[:, None, None]
        # largest lam in [0, 1] with |f_yaw + lam f_surge| <= fmax for every thruster
        aa = np.sum(f_yaw * f_yaw, axis=-1)
        ab = np.sum(f_yaw * f_surge, axis=-1)
        bb = np.sum(f_surge * f_surge, axis=-1)
        disc = np.maximum(ab * ab - bb * (aa - fmax**2), 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            lam_k = np.where(bb > 0, (-ab + np.sqrt(disc)) / bb, 1.0)
        lam = np.clip(np.min(lam_k, axis=1), 0.0, 1.0)
        return f_yaw + lam[:, None, None] * f_surge

    def normalise(self, forces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Thruster forces (N, K, 2) to normalised (thrust s (N, K) in [0, 1], angle a (N, K) in [0, 1])."""
        mag = np.hypot(forces[..., 0], forces[..., 1])
        theta = np.arctan2(forces[..., 1], forces[..., 0])
        thrust = np.clip(mag / self._fmax[None, :], 0.0, 1.0)
        angle = np.clip(0.5 + theta / (2.0 * self._amax[None, :]), 0.0, 1.0)
        return thrust, angle

    def command(
        self, x: np.ndarray, v_d: np.ndarray | float, omega_d: np.ndarray | float, dt: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """Normalised (thrust (N, K), angle (N, K)) for dynamics states ``x`` (N, state_size).

        ``v_d`` (m/s) and ``omega_d`` (rad/s) broadcast to (N,); ``dt`` (s) is the control period used by
        the integrators, which this call advances.
        """
        nu = self.dynamics.nu(x)
        n = nu.shape[0]
        if self.integral.shape[0] != n:
            self.reset(n)
        v = np.broadcast_to(np.asarray(v_d, dtype=np.float64), (n,))
        w = np.broadcast_to(np.asarray(omega_d, dtype=np.float64), (n,))
        force_x, force_y, moment_n, self.integral = self.generalized_force(nu, v, w, dt, self.integral)
        return self.normalise(self.allocate(force_x, moment_n, force_y))
