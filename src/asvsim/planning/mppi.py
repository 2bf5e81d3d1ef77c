"""Model Predictive Path Integral control (Williams et al. 2016) over the vessel's own dynamics.

A local planner beside the DWA, for the same channel experiment. It optimises a sequence of
``horizon_steps`` (v, omega) setpoints, each held for ``dt_s``:

1. Sample ``n_samples`` perturbed sequences ``U + eps``, ``eps ~ N(0, diag(sigma_v^2, sigma_omega^2))``,
   clipped to ``[v_min, v_max] x [-omega_max, omega_max]``.
2. Roll every sequence out as a closed loop — :class:`~asvsim.planning.control.SpeedYawRateController`
   tracking the setpoints, :class:`~asvsim.dynamics.VesselDynamics` integrating (one batch of
   ``n_samples`` vessels).
3. Score each rollout, summed over its states k = 1..K:

   - ``w_track * e_k^2``: squared cross-track error to the active leg (previous waypoint -> goal);
   - ``w_speed * (v_ref - u_k)^2``: speed regulation;
   - obstacles from the distance transform: ``w_obstacle / d_k`` and ``collision_cost`` when
     ``d_k <= collision_distance_m``;

   plus the terminal ``w_goal * |p_K - goal|`` and ``w_heading * |wrap(bearing_to_goal - psi_K)|``.
4. Weight the samples by ``exp(-(S - min S) / lambda)`` and move ``U`` by the weighted mean noise;
   return ``U[0]`` and shift ``U`` one step for the next call (warm start).

Units SI; frames world NED. Sampling uses the ``numpy.random.Generator`` given to the planner.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np

from asvsim.dynamics import CALM, Disturbances, VesselDynamics
from asvsim.planning.control import SpeedYawRateController, SpeedYawRateGains
from asvsim.planning.obstacle_map import ObstacleMap

__all__ = ["MPPIConfig", "MPPIResult", "MPPIPlanner"]


@dataclass(frozen=True, kw_only=True)
class MPPIConfig:
    """MPPI parameters (SI units); the defaults suit the MilliAmpere in a 50 m channel."""

    n_samples: int = 256
    horizon_steps: int = 30
    dt_s: float = 0.3
    sigma_speed_mps: float = 0.3
    sigma_yaw_rate_rad_s: float = 0.06
    temperature: float = 1.0
    min_speed_mps: float = 0.3
    max_speed_mps: float = 2.5
    max_yaw_rate_rad_s: float = 0.3
    reference_speed_mps: float = 2.0
    w_track: float = 0.02
    w_speed: float = 1.0
    w_obstacle: float = 5.0
    w_goal: float = 1.0
    w_heading: float = 5.0
    collision_cost: float = 1e4
    collision_distance_m: float = 4.0

    def __post_init__(self) -> None:
        problems = []
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in ("n_samples", "horizon_steps"):
                if not (isinstance(value, int) and value >= 1):
                    problems.append(f"{f.name}: must be an integer >= 1, got {value!r}")
                continue
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                problems.append(f"{f.name}: must be a finite number >= 0, got {value!r}")
        if not problems:
            for name in ("dt_s", "temperature", "max_speed_mps", "max_yaw_rate_rad_s"):
                if not getattr(self, name) > 0:
                    problems.append(f"{name}: must be > 0, got {getattr(self, name)!r}")
            if not self.min_speed_mps < self.max_speed_mps:
                problems.append(
                    f"min_speed_mps: must be < max_speed_mps={self.max_speed_mps}, got {self.min_speed_mps}"
                )
        if problems:
            raise ValueError("invalid MPPIConfig: " + "; ".join(problems))


@dataclass(frozen=True)
class MPPIResult:
    """One MPPI step.

    Attributes:
        speed_mps, yaw_rate_rad_s: the setpoint to apply now.
        cost: weighted mean rollout cost.
        min_cost: lowest sample cost.
        sequence: (K, 2) the updated setpoint sequence.
        rollouts_n: (n_samples, K, 2) sampled positions; weights: (n_samples,) normalised weights.
        trajectory_n: (K, 3) poses of the rollout of the lowest-cost sample.
    """

    speed_mps: float
    yaw_rate_rad_s: float
    cost: float
    min_cost: float
    sequence: np.ndarray = field(repr=False)
    rollouts_n: np.ndarray = field(repr=False)
    weights: np.ndarray = field(repr=False)
    trajectory_n: np.ndarray = field(repr=False)


class MPPIPlanner:
    """Stateful MPPI planner (keeps the warm-started setpoint sequence); see the module doc."""

    def __init__(
        self,
        dynamics: VesselDynamics,
        config: MPPIConfig | None = None,
        *,
        rng: np.random.Generator,
        gains: SpeedYawRateGains | None = None,
        env: Disturbances = CALM,
    ) -> None:
        if not isinstance(rng, np.random.Generator):
            raise ValueError("rng: a numpy.random.Generator is required")
        self.dynamics = dynamics
        self.config = config if config is not None else MPPIConfig()
        self.rng = rng
        self.gains = gains
        self.env = env
        self.reset()

    def reset(self) -> None:
        """Forget the warm start: the sequence restarts at (v_ref, 0)."""
        c = self.config
        self.sequence = np.tile([c.reference_speed_mps, 0.0], (c.horizon_steps, 1)).astype(np.float64)

    def plan(
        self,
        x: np.ndarray,
        goal_n: np.ndarray,
        obstacle_map: ObstacleMap | None,
        leg_start_n: np.ndarray | None = None,
        next_waypoint_n: np.ndarray | None = None,
    ) -> MPPIResult:
        """One MPPI iteration from the vessel's full dynamics state ``x`` (1, state_size).

        ``goal_n`` is the active waypoint, ``leg_start_n`` the previous one (the cross-track term is
        skipped without it); ``next_waypoint_n`` is accepted for interface symmetry and unused.
        """
        del next_waypoint_n
        c = self.config
        dyn = self.dynamics
        x0 = np.asarray(x, dtype=np.float64).reshape(1, -1)
        if x0.shape[1] != dyn.state_size:
            raise ValueError(f"x: expected {dyn.state_size} state values, got {x0.shape[1]}")
        goal = np.asarray(goal_n, dtype=np.float64).reshape(-1)[:2]
        n, k = c.n_samples, c.horizon_steps
        noise = self.rng.standard_normal((n, k, 2)) * np.array([c.sigma_speed_mps, c.sigma_yaw_rate_rad_s])
        noise[0] = 0.0  # keep the nominal sequence among the samples
        seq = self.sequence[None] + noise
        seq[..., 0] = np.clip(seq[..., 0], c.min_speed_mps, c.max_speed_mps)
        seq[..., 1] = np.clip(seq[..., 1], -c.max_yaw_rate_rad_s, c.max_yaw_rate_rad_s)
        noise = seq - self.sequence[None]

        ctrl = SpeedYawRateController(dyn, self.gains, n=n)
        state = np.repeat(x0, n, axis=0)
        pos = np.empty((n, k, 2))
        psi = np.empty((n, k))
        surge = np.empty((n, k))
        for step in range(k):
            thrust, angle = ctrl.command(state, seq[:, step, 0], seq[:, step, 1], c.dt_s)
            state = dyn.step(state, thrust, angle, self.env, dt=c.dt_s)
            pos[:, step] = state[:, 0:2]
            psi[:, step] = state[:, 2]
            surge[:, step] = state[:, 3]

        cost = c.w_speed * np.sum((c.reference_speed_mps - surge) ** 2, axis=1)
        if leg_start_n is not None:
            a = np.asarray(leg_start_n, dtype=np.float64).reshape(-1)[:2]
            d = goal - a
            length = math.hypot(d[0], d[1])
            if length > 0:
                e = (-(pos[..., 0] - a[0]) * d[1] + (pos[..., 1] - a[1]) * d[0]) / length
                cost += c.w_track * np.sum(e**2, axis=1)
        if obstacle_map is not None:
            dist = obstacle_map.distance_xy(pos[..., 0], pos[..., 1])
            hit = dist <= c.collision_distance_m
            with np.errstate(divide="ignore"):
                cost += np.sum(np.where(hit, c.collision_cost, c.w_obstacle / np.maximum(dist, 1e-6)), axis=1)
        end = pos[:, -1]
        cost += c.w_goal * np.hypot(goal[0] - end[:, 0], goal[1] - end[:, 1])
        bearing = np.arctan2(goal[1] - end[:, 1], goal[0] - end[:, 0])
        cost += c.w_heading * np.abs(np.mod(bearing - psi[:, -1] + np.pi, 2 * np.pi) - np.pi)

        best = int(np.argmin(cost))
        w = np.exp(-(cost - cost[best]) / c.temperature)
        w /= w.sum()
        self.sequence = self.sequence + np.einsum("n,nkc->kc", w, noise)
        self.sequence[:, 0] = np.clip(self.sequence[:, 0], c.min_speed_mps, c.max_speed_mps)
        self.sequence[:, 1] = np.clip(self.sequence[:, 1], -c.max_yaw_rate_rad_s, c.max_yaw_rate_rad_s)
        first = self.sequence[0].copy()
        updated = self.sequence.copy()
        self.sequence = np.vstack([self.sequence[1:], self.sequence[-1:]])
        traj = np.concatenate([pos[best], psi[best][:, None]], axis=1)
        return MPPIResult(
            speed_mps=float(first[0]),
            yaw_rate_rad_s=float(first[1]),
            cost=float(np.dot(w, cost)),
            min_cost=float(cost[best]),
            sequence=updated,
            rollouts_n=pos,
            weights=w,
            trajectory_n=traj,
        )
