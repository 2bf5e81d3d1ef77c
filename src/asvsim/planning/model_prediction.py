"""DWA candidate prediction with the vessel's own dynamics model instead of the linear motion model.

The paper attributes the DWA's heading overshoot to the linearised motion model and suggests the
vessel model instead (section V-B1). :class:`ModelPredictor` rolls out every candidate (v, omega) as a
closed loop — :class:`~asvsim.planning.control.SpeedYawRateController` tracking the constant setpoint,
:class:`~asvsim.dynamics.VesselDynamics` integrating the vessel, actuator filters and sway included —
for all candidates as one batch of ``Nv * Nw`` vessels, ``T_p / dt`` steps of ``dt``.

Usage::

    predictor = ModelPredictor(dynamics)
    predictor.bind(x_full)           # the vessel's current dynamics state (1, state_size)
    result = plan(eta, u, r, goal, obstacle_map, config, predictor=predictor)
"""

from __future__ import annotations

import numpy as np

from asvsim.dynamics import CALM, Disturbances, VesselDynamics
from asvsim.planning.control import SpeedYawRateController, SpeedYawRateGains
from asvsim.planning.dwa import DWAConfig, Prediction

__all__ = ["ModelPredictor"]


class ModelPredictor:
    """A DWA ``predictor`` that simulates each candidate with the vessel model (see module doc).

    Args:
        dynamics: the vessel model used for the rollouts.
        gains: gains of the low-level controller inside the rollouts.
        env: disturbances assumed during the rollouts (default calm water).
        substeps: integration steps per prediction step ``dt``.
    """

    def __init__(
        self,
        dynamics: VesselDynamics,
        gains: SpeedYawRateGains | None = None,
        env: Disturbances = CALM,
        substeps: int = 1,
    ) -> None:
        if int(substeps) < 1:
            raise ValueError(f"substeps: must be >= 1, got {substeps!r}")
        self.dynamics = dynamics
        self.gains = gains
        self.env = env
        self.substeps = int(substeps)
        self._x0: np.ndarray | None = None

    def bind(self, x: np.ndarray) -> ModelPredictor:
        """Set the vessel's current full dynamics state (1, state_size) or (state_size,); returns self."""
        arr = np.asarray(x, dtype=np.float64).reshape(1, -1)
        if arr.shape[1] != self.dynamics.state_size:
            raise ValueError(f"x: expected {self.dynamics.state_size} state values, got {arr.shape[1]}")
        self._x0 = arr.copy()
        return self

    def __call__(
        self,
        eta_n: np.ndarray,
        speed_mps: float,
        yaw_rate_rad_s: float,
        speeds_mps: np.ndarray,
        yaw_rates_rad_s: np.ndarray,
        config: DWAConfig,
    ) -> Prediction:
        """Roll out every candidate; the pose in the bound state is replaced by ``eta_n``."""
        dyn = self.dynamics
        if self._x0 is None:
            x0 = dyn.initial_state(1, eta_n=eta_n, nu_b=np.array([speed_mps, 0.0, yaw_rate_rad_s]))
        else:
            x0 = self._x0.copy()
            x0[0, 0:3] = eta_n
        nv, nw = speeds_mps.size, yaw_rates_rad_s.size
        n = nv * nw
        v_d = np.repeat(speeds_mps, nw)
        w_d = np.tile(yaw_rates_rad_s, nv)
        x = np.repeat(x0, n, axis=0)
        ctrl = SpeedYawRateController(dyn, self.gains, n=n)
        k = config.n_steps
        xs = np.empty((n, k))
        ys = np.empty((n, k))
        psis = np.empty((n, k))
        h = config.dt_s / self.substeps
        for step in range(k):
            for _ in range(self.substeps):
                thrust, angle = ctrl.command(x, v_d, w_d, h)
                x = dyn.step(x, thrust, angle, self.env, dt=h)
            xs[:, step] = x[:, 0]
            ys[:, step] = x[:, 1]
            psis[:, step] = x[:, 2]
        return Prediction(
            x_n=xs.reshape(nv, nw, k),
            y_e=ys.reshape(nv, nw, k),
            psi=psis.reshape(nv, nw, k),
            speed_end_mps=x[:, 3].reshape(nv, nw),
        )
