"""The paper's DWA (`asvsim.planning.dwa`) with moving targets and COLREG terms.

Targets beyond the pair's stage-2 range are ignored (no rule applies there yet). Candidates are the
DWA's dynamic window (`dynamic_window`, sampled with `n_speeds` x `n_yaw_rates` points), with the
window scaled to the ship: v in [(1 + `speed_floor_margin`) x min_speed, cruise] (min_speed: the
slowest speed the vessel model sails steadily at), omega within cruise / (turn_radius_lengths x L),
accelerations reaching the cruise speed in `accel_time_s` and the largest yaw rate in
`yaw_accel_time_s`. Candidate (v, omega) commands the speed v and the course psi + omega T_p (the
heading the DWA's constant-(v, omega) arc reaches at the horizon T_p), and is predicted as the
autopilot sails that command (`prediction.predict_turn_and_hold`, compiled with the ranges to the
targets in `dwa_kernel.candidate_clearances`): the speed changes with the time
constant `speed_time_s` (the Mariner: 45-70 s to 63 % of a speed step; the window's acceleration,
reaching the cruise speed in seconds, is far quicker than the ship); the yaw rate goes from the
present one (the heading change since the last plan) towards the rate of a turn of
`turn_radius_lengths` L at the present speed, times `steerage` (falling to 0 at the slowest steady
speed, full at (1 + `steerage_margin`) x it), with the time constant `yaw_time_s`; the heading stops
at the commanded course and holds it; targets keep their velocity. The Mariner model under its
autopilot (90 deg course step from steady speed; fitted rate, lag): 0.76 deg/s, 7 s at U0 (7.7 m/s);
0.49 deg/s, 19 s at 0.78 U0; 0.31 deg/s, 41 s at 0.66 U0; 0.17 deg/s, 84 s at 0.6 U0 (and it stops
at 48 deg); at 0.5 U0 a turn stalls after ~15 deg and drifts back to port, and a course held at
0.50-0.52 U0 drifts 10-20 deg in 10 minutes. The model here (5 L, margin 0.4, 20 s x sqrt(L / 50 m)
= 36 s) is at or below those rates, and the speed floor (0.6 U0) keeps the ship where it still
answers its rudder: a DWA free to slow to 0.5 U0 asked for turns the ship could not make (the
collisions of trafficgen 13, 24 and 28).

Each candidate's cost adds, to the DWA's goal and speed terms (eq. 16 of the paper, weights
G_goal, G_speed):

- hysteresis: `G_hold` x |course - last command| / pi, so near-equal choices (pass a target on either
  side) do not alternate from plan to plan; the last command's course and the goal's bearing are
  candidates too (the grid's course steps are ~12 deg for the Mariner: between them the course held
  crept by the autopilot's error, plan after plan);
- moving obstacles over the horizon: `G_obstacle` x r_pref / d_min, d_min the smallest predicted range
  to a target, taken over the planned turn and over the same command turned at once at
  `fast_turn_factor` x the radius (at or above the Mariner's rates above: a return to the route
  across a target's bow comes closer when the real turn is quicker than the planned one);
- beyond the horizon: the CPA of the candidate's end state (straight on at its end heading and speed)
  with each target: `G_cpa` x max(0, 1 - CPA / r_pref) while TCPA > 0, so action is taken early
  (Rule 8) and the DWA's horizon still sees ships kilometres away;
- COLREG terms for targets in an encounter (roles kept from its start, `RoleMemory`):
  * every give-way role (Rule 8): `G_apparent` for a course change (from the course when the
    encounter started) between 2 deg and the pair's `delta_course_app` (30 deg), or a speed below
    0.95 x cruise without a course change of 30 deg, at more than half speed (a small slow-down kept
    the course of a crossing give-way ship, and the rule scores low);
  * give-way in head-on and crossing (Rules 14-16): `G_port` when the commanded course is to
    port of the course when the encounter started, and
    `G_ahead` when its end state passes the target on own ship's starboard side (ahead of a crossing
    target, or starboard-to-starboard head-on);
  * a stand-on ship that may act in a crossing pays `G_port` for a port alteration too (Rule 17(c));
  * stand-on (Rule 17): only `G_stand_on` x (|course change from the course when the encounter
    started| / pi + |speed change| / cruise) until the ship may act (`roles.stand_on_may_act`, its
    Rule 17(b) room for a turn at the radius / steerage of the present speed); then the terms above.

Clearance is a hard constraint: the cheapest candidate whose d_min stays at or above the pair's
r_min (the minimum acceptable passing distance) from every target is taken. When none does, the
cheapest of those whose d_min / r_min is within `fallback_band` of the best is taken (the paper's
DWA takes the farthest candidate when none is free; the band lets the rule terms choose among
near-equal escapes). Times are for a 50 m ship and scale with sqrt(L / 50) (Froude), as
`ColregParams.scaled`. Units: m, s, rad (NED, clockwise from north).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from asvsim.colreg.geometry import wrap_pi
from asvsim.colreg.params import REFERENCE_LENGTH_M, ColregParams
from asvsim.colreg.track import ShipTrack
from asvsim.planning.colav.base import ColavCommand, check_fields, target_arrays
from asvsim.planning.colav.dwa_kernel import candidate_clearances, candidate_costs
from asvsim.planning.colav.prediction import steerage
from asvsim.planning.colav.roles import RoleMemory, stand_on_may_act
from asvsim.planning.dwa import DWAConfig, dynamic_window


@dataclass(frozen=True)
class ColregDWAConfig:
    """COLREG-DWA settings (times for a 50 m ship; see the module docstring)."""

    cruise_speed_mps: float
    min_speed_mps: float = 0.0
    horizon_s: float = 120.0
    dt_s: float = 2.0
    turn_radius_lengths: float = 5.0
    accel_time_s: float = 20.0
    yaw_accel_time_s: float = 2.0
    n_speeds: int = 5
    n_yaw_rates: int = 21
    cpa_horizon_s: float = 900.0
    goal_weight: float = 1.0
    speed_weight: float = 0.5
    obstacle_weight: float = 1.0
    cpa_weight: float = 4.0
    port_weight: float = 2.0
    ahead_weight: float = 4.0
    stand_on_weight: float = 5.0
    apparent_weight: float = 1.0
    hold_weight: float = 0.3
    fast_turn_factor: float = 0.6
    steerage_margin: float = 0.4
    yaw_time_s: float = 20.0
    speed_time_s: float = 30.0
    speed_floor_margin: float = 0.2
    fallback_band: float = 0.05

    def __post_init__(self) -> None:
        check_fields(self, ("cruise_speed_mps", "horizon_s", "dt_s", "turn_radius_lengths", "accel_time_s",
                            "yaw_accel_time_s", "cpa_horizon_s", "steerage_margin", "speed_time_s"),
                     ("min_speed_mps", "goal_weight", "speed_weight", "obstacle_weight", "cpa_weight", "port_weight",
                      "ahead_weight", "stand_on_weight", "apparent_weight", "hold_weight",
                      "fallback_band", "speed_floor_margin", "yaw_time_s"))  # fmt: skip
        for name in ("fast_turn_factor",):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0.0 < v <= 1.0:
                raise ValueError(f"{name} must be a number in (0, 1], got {v!r}")
        for name in ("n_speeds", "n_yaw_rates"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or not 2 <= v <= 200:
                raise ValueError(f"{name} must be an integer in [2, 200], got {v!r}")


@dataclass
class ColregDWAPlanner:
    """DWA with moving targets and COLREG terms (`name` "dwa")."""

    config: ColregDWAConfig
    params: ColregParams = field(default_factory=ColregParams)
    name: str = "dwa"

    def __post_init__(self) -> None:
        self.memory = RoleMemory(self.params)
        self._configs: dict[float, DWAConfig] = {}  # dwa_config per own length (m)
        c = self.config
        self._weights = np.array([c.goal_weight, c.speed_weight, c.hold_weight, c.stand_on_weight, c.obstacle_weight,
                                  c.cpa_weight, c.port_weight, c.apparent_weight, c.ahead_weight])  # fmt: skip
        self.yaw_rate = 0.0
        self.last_course: float | None = None
        self.last_heading: tuple[float, float] | None = None  # (t_s, psi) at the last plan

    def reset(self) -> None:
        """Forget roles, the last yaw rate and the last command."""
        self.memory.reset()
        self.yaw_rate = 0.0
        self.last_course = None
        self.last_heading = None

    def dwa_config(self, length_m: float) -> DWAConfig:
        """The DWA window of a ship of `length_m` (m), times scaled by sqrt(L / 50 m)."""
        c = self.config
        kt = math.sqrt(length_m / REFERENCE_LENGTH_M)
        w_max = c.cruise_speed_mps / (c.turn_radius_lengths * length_m)
        dt = c.dt_s * kt
        return DWAConfig(
            max_speed_mps=c.cruise_speed_mps,
            min_speed_mps=min(c.min_speed_mps * (1.0 + c.speed_floor_margin), c.cruise_speed_mps),
            max_yaw_rate_rad_s=w_max,
            max_accel_mps2=c.cruise_speed_mps / (c.accel_time_s * kt),
            max_yaw_accel_rad_s2=w_max / (c.yaw_accel_time_s * kt),
            speed_resolution_mps=c.cruise_speed_mps / (c.n_speeds - 1) * 0.999,
            yaw_rate_resolution_rad_s=2 * w_max / (c.n_yaw_rates - 1) * 0.999,
            dt_s=dt, horizon_s=c.horizon_s * kt, goal_weight=c.goal_weight, speed_weight=0.0,
            vessel_width_m=length_m / 6, vessel_length_m=length_m, goal_radius_m=length_m,
        )  # fmt: skip

    def plan(self, t_s: float, own: ShipTrack, targets: Sequence[ShipTrack], goal_n: np.ndarray) -> ColavCommand:
        """The cheapest clear candidate as a course and speed (see the module docstring)."""
        c = self.config
        cfg = self._configs.get(own.length_m)
        if cfg is None:
            cfg = self._configs[own.length_m] = self.dwa_config(own.length_m)
        v_lo, v_hi, w_lo, w_hi = dynamic_window(own.sog, self.yaw_rate, cfg)
        # linspace (not the paper's arange) so the window's ends, the present speed and omega = 0 are candidates
        speeds = _sorted_unique(np.concatenate([np.linspace(v_lo, v_hi, c.n_speeds), [min(max(own.sog, v_lo), v_hi)]]))
        times = (np.arange(cfg.n_steps) + 1) * cfg.dt_s
        # the grid, omega = 0, and the omegas that command the goal's bearing and the last command's course
        extra = [0.0, float(wrap_pi(math.atan2(goal_n[1] - own.y_n, goal_n[0] - own.x_n) - own.psi)) / times[-1]]
        if self.last_course is not None:
            extra.append(float(wrap_pi(self.last_course - own.psi)) / times[-1])
        extra_in = [w for w in extra if w_lo <= w <= w_hi]
        yaw_rates = _sorted_unique(np.concatenate([np.linspace(w_lo, w_hi, c.n_yaw_rates), extra_in]))
        change = yaw_rates * times[-1]  # the commanded heading change of each candidate
        radius = c.turn_radius_lengths * own.length_m
        v_min = min(c.min_speed_mps, c.cruise_speed_mps)
        kt = math.sqrt(own.length_m / REFERENCE_LENGTH_M)
        r0 = 0.0  # the present yaw rate, from the heading at the last plan
        if self.last_heading is not None and 0.0 < t_s - self.last_heading[0] <= 20.0 * c.dt_s * kt:
            r0 = float(wrap_pi(own.psi - self.last_heading[1])) / (t_s - self.last_heading[0])
        self.last_heading = (t_s, own.psi)
        t_u = c.speed_time_s * kt
        p_t, v_t, _ = target_arrays(targets)
        near = [i for i, tgt in enumerate(targets) if self.memory.in_range(own, tgt)]  # the others are ignored
        p_near = np.ascontiguousarray(p_t[near], float).reshape(-1, 2)
        v_near = np.ascontiguousarray(v_t[near], float).reshape(-1, 2)
        # the nominal prediction and the same commands turning faster and at once (the ship's real turn may
        # be quicker than planned): end states, and the smallest range to each target over both
        x_end, y_end, psi_end, d_mins = candidate_clearances(
            own.x_n, own.y_n, own.psi, own.sog, speeds, change, float(cfg.dt_s), len(times), radius,
            c.fast_turn_factor * radius, t_u, v_min, c.steerage_margin, r0, c.yaw_time_s * kt, p_near, v_near,
        )  # fmt: skip
        course = own.psi + change  # the commanded course of each heading change
        roles = self.memory.update(own, targets)
        # Rule 17(b): the stand-on ship keeps room for its own turn, at the radius it has at its present speed
        slow_radius = c.turn_radius_lengths / max(float(steerage(np.array(own.sog), v_min, c.steerage_margin)), 0.25)
        n = len(near)
        r_min, r_pref, delta_app, horizon, start = (np.empty(n) for _ in range(5))
        role = np.empty(n, np.int64)
        locked = np.empty(n, np.bool_)
        for k, i in enumerate(near):
            tgt = targets[i]
            pp = self.memory.pair_params(own, tgt)
            r_min[k], r_pref[k], delta_app[k] = pp.r_min_m, pp.r_pref_m, pp.delta_course_app_rad
            horizon[k] = c.cpa_horizon_s * math.sqrt(pp.length_m / REFERENCE_LENGTH_M)
            start[k] = self.memory.start_course.get(i, own.cog)
            role[k] = int(roles[i])
            locked[k] = roles[i].stand_on and not stand_on_may_act(own, tgt, pp, slow_radius)
        cost, clearance = candidate_costs(
            speeds, course, x_end, y_end, psi_end, float(goal_n[0]), float(goal_n[1]), own.psi, own.sog,
            c.cruise_speed_mps, math.nan if self.last_course is None else self.last_course, d_mins,
            p_near, v_near, float(times[-1]), r_min, r_pref, delta_app, horizon, start, role, locked, self._weights,
        )  # fmt: skip
        clear = clearance >= 1.0
        if clear.any():
            flat = int(np.argmin(np.where(clear, cost, np.inf)))
        else:  # no candidate keeps r_min: the cheapest of those that come (nearly) as far as the best
            best = float(clearance.max())
            flat = int(np.argmin(np.where(clearance >= best - c.fallback_band, cost, np.inf)))
        iv, iw = np.unravel_index(flat, cost.shape)
        self.yaw_rate = float(yaw_rates[iw])
        self.last_course = float(course[iw])
        return ColavCommand(self.last_course, float(speeds[iv]))


def _sorted_unique(values: np.ndarray) -> np.ndarray:
    """`np.unique` of a small 1-D float array (sorted, exact duplicates removed), without its overhead."""
    a = np.sort(values)
    keep = np.empty(len(a), bool)
    keep[:1] = True
    np.not_equal(a[1:], a[:-1], out=keep[1:])
    return a[keep]
