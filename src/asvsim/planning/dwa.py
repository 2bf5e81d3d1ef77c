"""Dynamic Window Approach (Fox, Burgard & Thrun 1997), vectorised over all candidates at once.

This is the local planner of the ASVSim paper's channel experiment (section V-B1, eq. 16, Appendix A,
Table 4), which used PythonRobotics' ``dwa_control`` and reports a median of 1.3 s per planning step.
Here every candidate (v, omega) of the window is predicted and scored in a handful of array operations,
and the obstacle term reads a precomputed distance transform (:class:`~asvsim.planning.ObstacleMap`)
instead of measuring distances to every obstacle point.

Steps, named as in the paper:

1. **Dynamic window** (:func:`dynamic_window`): the velocities allowed by the limits
   ``[v_min, v_max] x [-omega_max, omega_max]`` intersected with those reachable within one control
   period ``dt`` from the current (v, omega) with the accelerations ``a_max``, ``omega_dot_max``.
2. **Candidates** (:func:`candidate_grid`): ``numpy.arange`` over the window with resolutions
   ``dv``, ``d_omega`` (the full window of Table 4 gives 80 x 60 = 4,800 pairs).
3. **Prediction** (:func:`predict_linear`): constant (v, omega) over the horizon ``T_p`` with the
   PythonRobotics motion model, heading first, then position, in NED
   (``psi += omega dt; x_n += v cos(psi) dt; y_e += v sin(psi) dt``), ``T_p / dt`` = 40 states. The
   heading sequence depends on omega only and the position is ``v`` times a cumulative sum that depends on
   omega only, so the 4,800 x 40 trajectories are one broadcast product. :func:`predict_model` (in
   :mod:`asvsim.planning.model_prediction`) replaces this with batched rollouts of the vessel model.
4. **Cost** (eq. 16, :func:`evaluate`): ``C = C_goal + C_obstacle + C_speed`` with

   - ``C_goal = G_goal * |wrap(psi_goal - psi_end)|``, ``psi_goal`` the bearing from the last predicted
     position to the goal and ``psi_end`` the last predicted heading. The paper writes
     ``arctan(sin/cos)``; that is the two-argument arctangent (as in PythonRobotics), whose absolute value
     is taken so that turning either way off the goal costs the same.
   - ``C_obstacle = G_obstacle / d_min``, or ``+inf`` when ``d_min <= d_threshold``; ``d_min`` is the
     smallest obstacle distance over the 40 predicted positions (the current position is not counted).
   - ``C_speed = G_speed * (v_max - v)``.

5. **Choice**: the candidate with the lowest cost, the first one in (v outer, omega inner) order on
   ties. When every candidate collides, the one with the largest ``d_min`` is returned and
   :attr:`DWAResult.feasible` is False.

Units: m, s, rad; frames: world NED, heading clockwise from north, omega > 0 turns to starboard.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, fields, replace
from typing import Literal

import numpy as np

from asvsim.dynamics.kinematics import wrap_angle
from asvsim.planning.obstacle_map import ObstacleMap

__all__ = [
    "DWAConfig",
    "DWAResult",
    "DWAPlanner",
    "Prediction",
    "dynamic_window",
    "candidate_grid",
    "predict_linear",
    "evaluate",
    "plan",
    "wrap_angle",
]


@dataclass(frozen=True, kw_only=True)
class DWAConfig:
    """DWA parameters; the defaults are the paper's Table 4 (Appendix A).

    The paper notes these were tuned for the search space and are not the MilliAmpere's physical limits
    (25 m/s is far beyond its top speed). All values are SI (m, s, rad).

    Attributes:
        max_speed_mps: v_max (25.0 m/s).
        min_speed_mps: v_min (1.0 m/s).
        max_yaw_rate_rad_s: omega_max (30 deg/s).
        max_accel_mps2: a_max (20 m/s^2).
        max_yaw_accel_rad_s2: omega_dot_max (30 deg/s^2).
        speed_resolution_mps: dv (0.3 m/s).
        yaw_rate_resolution_rad_s: d_omega (1 deg/s).
        dt_s: prediction step and control period used for the dynamic window (0.1 s).
        horizon_s: prediction horizon T_p (4.0 s), so T_p / dt = 40 predicted states.
        goal_weight: G_goal (0.5).
        speed_weight: G_speed (0.2).
        obstacle_weight: G_obstacle (1.0).
        vessel_width_m: W of the bounding box (4 m).
        vessel_length_m: L of the bounding box (8 m).
        goal_radius_m: r_goal, distance (m) at which a waypoint counts as reached (10 m).
        collision_distance_m: d_threshold (m); ``None`` means the radius of the circle around the
            L x W bounding box, ``hypot(L, W) / 2`` (4.47 m), so that ``d_min > d_threshold`` keeps the
            whole box clear of obstacle cells.
    """

    max_speed_mps: float = 25.0
    min_speed_mps: float = 1.0
    max_yaw_rate_rad_s: float = math.radians(30.0)
    max_accel_mps2: float = 20.0
    max_yaw_accel_rad_s2: float = math.radians(30.0)
    speed_resolution_mps: float = 0.3
    yaw_rate_resolution_rad_s: float = math.radians(1.0)
    dt_s: float = 0.1
    horizon_s: float = 4.0
    goal_weight: float = 0.5
    speed_weight: float = 0.2
    obstacle_weight: float = 1.0
    vessel_width_m: float = 4.0
    vessel_length_m: float = 8.0
    goal_radius_m: float = 10.0
    collision_distance_m: float | None = None

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """Raise ValueError naming every field that is out of range."""
        problems: list[str] = []
        positive = (
            "max_speed_mps",
            "max_yaw_rate_rad_s",
            "max_accel_mps2",
            "max_yaw_accel_rad_s2",
            "speed_resolution_mps",
            "yaw_rate_resolution_rad_s",
            "dt_s",
            "horizon_s",
            "vessel_width_m",
            "vessel_length_m",
            "goal_radius_m",
        )
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "collision_distance_m" and value is None:
                continue
            if not isinstance(value, int | float) or isinstance(value, bool) or math.isnan(value):
                problems.append(f"{f.name}: must be a number, got {value!r}")
                continue
            if f.name in positive and not value > 0:
                problems.append(f"{f.name}: must be > 0, got {value!r}")
        if not problems:
            if not 0 <= self.min_speed_mps < self.max_speed_mps:
                problems.append(
                    f"min_speed_mps: must be in [0, max_speed_mps={self.max_speed_mps}), got {self.min_speed_mps}"
                )
            for name in ("goal_weight", "speed_weight", "obstacle_weight"):
                if not 0 <= getattr(self, name) < math.inf:
                    problems.append(f"{name}: must be finite and >= 0, got {getattr(self, name)}")
            if self.collision_distance_m is not None and not 0 <= self.collision_distance_m < math.inf:
                problems.append(f"collision_distance_m: must be None or finite >= 0, got {self.collision_distance_m}")
            steps = self.horizon_s / self.dt_s
            if abs(steps - round(steps)) > 1e-6 or round(steps) < 1:
                problems.append(f"horizon_s: must be a positive multiple of dt_s={self.dt_s}, got {self.horizon_s}")
        if problems:
            raise ValueError("invalid DWAConfig: " + "; ".join(problems))

    @property
    def n_steps(self) -> int:
        """Predicted states per trajectory, T_p / dt (40 for Table 4)."""
        return int(round(self.horizon_s / self.dt_s))

    @property
    def d_threshold_m(self) -> float:
        """Collision distance d_threshold (m) of eq. 16."""
        if self.collision_distance_m is not None:
            return float(self.collision_distance_m)
        return 0.5 * math.hypot(self.vessel_length_m, self.vessel_width_m)

    def full_window(self) -> DWAConfig:
        """A copy whose acceleration limits never bind: the worst case of Appendix A (4,800 candidates)."""
        return replace(self, max_accel_mps2=1e9, max_yaw_accel_rad_s2=1e9)


def dynamic_window(speed_mps: float, yaw_rate_rad_s: float, config: DWAConfig) -> tuple[float, float, float, float]:
    """The dynamic window (v_lo, v_hi, omega_lo, omega_hi) in m/s and rad/s.

    The velocity limits intersected with what the accelerations reach within ``dt_s`` of the current
    speed ``speed_mps`` and yaw rate ``yaw_rate_rad_s``. When the current speed lies so far outside the
    limits that the intersection is empty, the window collapses onto the nearest reachable limit.
    """
    c = config
    dv = c.max_accel_mps2 * c.dt_s
    dw = c.max_yaw_accel_rad_s2 * c.dt_s
    v_lo = max(c.min_speed_mps, speed_mps - dv)
    v_hi = min(c.max_speed_mps, speed_mps + dv)
    w_lo = max(-c.max_yaw_rate_rad_s, yaw_rate_rad_s - dw)
    w_hi = min(c.max_yaw_rate_rad_s, yaw_rate_rad_s + dw)
    if v_hi < v_lo:
        v_lo = v_hi = min(max(speed_mps, c.min_speed_mps), c.max_speed_mps)
    if w_hi < w_lo:
        w_lo = w_hi = min(max(yaw_rate_rad_s, -c.max_yaw_rate_rad_s), c.max_yaw_rate_rad_s)
    return v_lo, v_hi, w_lo, w_hi


def _arange(lo: float, hi: float, step: float) -> np.ndarray:
    """``numpy.arange(lo, hi, step)``, with the single value ``lo`` for an empty window."""
    grid = np.arange(lo, hi, step, dtype=np.float64)
    if grid.size == 0:
        grid = np.array([lo], dtype=np.float64)
    return grid


def candidate_grid(speed_mps: float, yaw_rate_rad_s: float, config: DWAConfig) -> tuple[np.ndarray, np.ndarray]:
    """Candidate speeds (Nv,) [m/s] and yaw rates (Nw,) [rad/s]: ``arange`` over the dynamic window."""
    v_lo, v_hi, w_lo, w_hi = dynamic_window(speed_mps, yaw_rate_rad_s, config)
    return _arange(v_lo, v_hi, config.speed_resolution_mps), _arange(w_lo, w_hi, config.yaw_rate_resolution_rad_s)


@dataclass(frozen=True)
class Prediction:
    """Predicted candidate trajectories, world NED.

    Attributes:
        x_n, y_e: (Nv, Nw, K) positions (m) after steps 1..K (the start is not included).
        psi: (Nv or 1, Nw, K) headings (rad); the linear model's headings do not depend on v.
        speed_end_mps: (Nv or 1, Nw or 1) speed at the end of the horizon (m/s), used by C_speed.
    """

    x_n: np.ndarray
    y_e: np.ndarray
    psi: np.ndarray
    speed_end_mps: np.ndarray


def predict_linear(
    eta_n: np.ndarray, speeds_mps: np.ndarray, yaw_rates_rad_s: np.ndarray, config: DWAConfig
) -> Prediction:
    """Constant-(v, omega) trajectories with the PythonRobotics motion model, all candidates at once.

    ``eta_n`` = [x_n, y_e, psi] (m, m, rad) is the start pose; ``speeds_mps`` (Nv,), ``yaw_rates_rad_s``
    (Nw,). Heading k is ``psi_0 + sum_{j<=k} omega dt``, position k is
    ``p_0 + v dt sum_{j<=k} [cos psi_j, sin psi_j]``: the sums depend on omega only, so the (Nv, Nw, K)
    positions are one outer product.
    """
    eta = np.asarray(eta_n, dtype=np.float64).reshape(-1)
    v = np.asarray(speeds_mps, dtype=np.float64).reshape(-1)
    w = np.asarray(yaw_rates_rad_s, dtype=np.float64).reshape(-1)
    dt = config.dt_s
    k = config.n_steps
    psi = eta[2] + np.cumsum(np.broadcast_to((w * dt)[:, None], (w.size, k)), axis=1)  # (Nw, K)
    cum_cos = np.cumsum(np.cos(psi), axis=1)
    cum_sin = np.cumsum(np.sin(psi), axis=1)
    step = (v * dt)[:, None, None]
    x_n = eta[0] + step * cum_cos[None]
    y_e = eta[1] + step * cum_sin[None]
    return Prediction(x_n=x_n, y_e=y_e, psi=psi[None], speed_end_mps=v[:, None])


@dataclass(frozen=True)
class DWAResult:
    """The outcome of one DWA planning step.

    Attributes:
        speed_mps, yaw_rate_rad_s: the chosen command (v, omega).
        index: (iv, iw) of the chosen candidate in ``speeds_mps`` / ``yaw_rates_rad_s``.
        cost: its total cost (``inf`` when infeasible).
        feasible: False when every candidate's d_min <= d_threshold.
        speeds_mps: (Nv,) candidate speeds; yaw_rates_rad_s: (Nw,) candidate yaw rates.
        cost_total, cost_goal, cost_obstacle, cost_speed, d_min_m: (Nv, Nw) per-candidate terms.
        prediction: the predicted trajectories of all candidates.
        trajectory_n: (K + 1, 3) chosen trajectory [x_n, y_e, psi] including the start pose.
    """

    speed_mps: float
    yaw_rate_rad_s: float
    index: tuple[int, int]
    cost: float
    feasible: bool
    speeds_mps: np.ndarray
    yaw_rates_rad_s: np.ndarray
    cost_total: np.ndarray = field(repr=False)
    cost_goal: np.ndarray = field(repr=False)
    cost_obstacle: np.ndarray = field(repr=False)
    cost_speed: np.ndarray = field(repr=False)
    d_min_m: np.ndarray = field(repr=False)
    prediction: Prediction = field(repr=False)
    trajectory_n: np.ndarray = field(repr=False)

    @property
    def n_candidates(self) -> int:
        """Number of (v, omega) pairs evaluated."""
        return int(self.speeds_mps.size * self.yaw_rates_rad_s.size)


def evaluate(
    prediction: Prediction, goal_n: np.ndarray, obstacle_map: ObstacleMap | None, config: DWAConfig
) -> dict[str, np.ndarray]:
    """Eq. 16 for every candidate: dict of (Nv, Nw) arrays goal, obstacle, speed, total, d_min."""
    goal = np.asarray(goal_n, dtype=np.float64).reshape(-1)
    x_end = prediction.x_n[..., -1]
    y_end = prediction.y_e[..., -1]
    psi_end = prediction.psi[..., -1]
    bearing = np.arctan2(goal[1] - y_end, goal[0] - x_end)
    err = np.abs(np.mod(bearing - psi_end + np.pi, 2.0 * np.pi) - np.pi)
    c_goal = config.goal_weight * err
    shape = x_end.shape
    c_speed = np.broadcast_to(config.speed_weight * (config.max_speed_mps - prediction.speed_end_mps), shape)
    if obstacle_map is None:
        d_min = np.full(shape, np.inf)
    else:
        d_min = obstacle_map.distance_xy(prediction.x_n, prediction.y_e).min(axis=-1)
    with np.errstate(divide="ignore"):
        c_obs = np.where(d_min > config.d_threshold_m, config.obstacle_weight / d_min, np.inf)
    total = c_goal + c_speed + c_obs
    return {
        "goal": c_goal,
        "obstacle": c_obs,
        "speed": np.ascontiguousarray(c_speed),
        "total": total,
        "d_min": d_min,
    }


Predictor = Callable[[np.ndarray, float, float, np.ndarray, np.ndarray, DWAConfig], Prediction]
"""``predictor(eta_n, speed_mps, yaw_rate_rad_s, speeds (Nv,), yaw_rates (Nw,), config) -> Prediction``."""


def plan(
    eta_n: np.ndarray,
    speed_mps: float,
    yaw_rate_rad_s: float,
    goal_n: np.ndarray,
    obstacle_map: ObstacleMap | None,
    config: DWAConfig | None = None,
    *,
    predictor: Predictor | None = None,
) -> DWAResult:
    """One DWA step: choose (v, omega) for a vessel at pose ``eta_n`` heading for ``goal_n``.

    Args:
        eta_n: (3,) pose [x_n (m), y_e (m), psi (rad)] in the world NED frame.
        speed_mps: current forward speed v (m/s), e.g. the surge speed or speed over ground.
        yaw_rate_rad_s: current yaw rate omega (rad/s).
        goal_n: (2,) goal [x_n, y_e] (m), the active waypoint.
        obstacle_map: obstacles; ``None`` for open water.
        config: parameters (default: Table 4).
        predictor: trajectory model; default :func:`predict_linear`.

    Returns:
        :class:`DWAResult` with the command and every candidate's costs.
    """
    cfg = config if config is not None else DWAConfig()
    eta = np.asarray(eta_n, dtype=np.float64).reshape(-1)
    if eta.shape != (3,) or not np.all(np.isfinite(eta)):
        raise ValueError(f"eta_n: expected 3 finite numbers [x_n, y_e, psi], got {eta_n!r}")
    goal = np.asarray(goal_n, dtype=np.float64).reshape(-1)[:2]
    if goal.shape != (2,) or not np.all(np.isfinite(goal)):
        raise ValueError(f"goal_n: expected 2 finite numbers [x_n, y_e], got {goal_n!r}")
    if not (math.isfinite(speed_mps) and math.isfinite(yaw_rate_rad_s)):
        raise ValueError(f"speed_mps / yaw_rate_rad_s: must be finite, got {speed_mps!r}, {yaw_rate_rad_s!r}")
    speeds, yaw_rates = candidate_grid(float(speed_mps), float(yaw_rate_rad_s), cfg)
    if predictor is None:
        pred = predict_linear(eta, speeds, yaw_rates, cfg)
    else:
        pred = predictor(eta, float(speed_mps), float(yaw_rate_rad_s), speeds, yaw_rates, cfg)
    costs = evaluate(pred, goal, obstacle_map, cfg)
    total = costs["total"]
    flat = int(np.argmin(total))
    feasible = bool(np.isfinite(total.reshape(-1)[flat]))
    if not feasible:
        flat = int(np.argmax(costs["d_min"]))
    iv_np, iw_np = np.unravel_index(flat, total.shape)
    iv, iw = int(iv_np), int(iw_np)
    psi = np.broadcast_to(pred.psi, pred.x_n.shape)
    traj = np.empty((cfg.n_steps + 1, 3))
    traj[0] = eta
    traj[1:, 0] = pred.x_n[iv, iw]
    traj[1:, 1] = pred.y_e[iv, iw]
    traj[1:, 2] = wrap_angle(psi[iv, iw])
    return DWAResult(
        speed_mps=float(speeds[iv]),
        yaw_rate_rad_s=float(yaw_rates[iw]),
        index=(iv, iw),
        cost=float(total[iv, iw]),
        feasible=feasible,
        speeds_mps=speeds,
        yaw_rates_rad_s=yaw_rates,
        cost_total=total,
        cost_goal=costs["goal"],
        cost_obstacle=costs["obstacle"],
        cost_speed=costs["speed"],
        d_min_m=costs["d_min"],
        prediction=pred,
        trajectory_n=traj,
    )


@dataclass
class DWAPlanner:
    """A DWA planner bound to a configuration and a trajectory model (see :func:`plan`).

    ``prediction`` is ``"linear"`` (the paper's model) or ``"model"``, in which case ``predictor`` must be
    given (e.g. :class:`asvsim.planning.model_prediction.ModelPredictor`).
    """

    config: DWAConfig = field(default_factory=DWAConfig)
    prediction: Literal["linear", "model"] = "linear"
    predictor: Predictor | None = None

    def __post_init__(self) -> None:
        if self.prediction not in ("linear", "model"):
            raise ValueError(f"prediction: must be 'linear' or 'model', got {self.prediction!r}")
        if self.prediction == "model" and self.predictor is None:
            raise ValueError("predictor: required when prediction='model'")

    def plan(
        self,
        eta_n: np.ndarray,
        speed_mps: float,
        yaw_rate_rad_s: float,
        goal_n: np.ndarray,
        obstacle_map: ObstacleMap | None,
    ) -> DWAResult:
        """One planning step; see :func:`plan`."""
        pred = self.predictor if self.prediction == "model" else None
        return plan(eta_n, speed_mps, yaw_rate_rad_s, goal_n, obstacle_map, self.config, predictor=pred)
