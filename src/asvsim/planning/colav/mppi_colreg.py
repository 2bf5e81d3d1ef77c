"""MPPI (Williams et al. 2016) with moving targets and COLREG terms (`name` "mppi").

The planner keeps a nominal sequence U of K = horizon / dt (speed v_k, yaw rate omega_k) pairs, each
held for dt, and every plan:

1. samples `n_samples` sequences U + eps from its seeded `numpy.random.Generator`; the noise is
   Gaussian and correlated in time (AR(1), coefficient `noise_correlation`, so that a sample can
   hold a turn), with standard deviations `sigma_speed` x cruise and `sigma_yaw_rate` x omega_max;
   v is clipped to [min_speed, cruise], omega to +-omega_max = cruise / (turn_radius_lengths x L).
   A few samples are structured: the nominal (no noise), "keep heading and speed" (omega = 0, v = the
   present speed), constant turns at +-omega_max and +-omega_max / 2 (the DWA's candidates), and
   "steer to a course and hold it" (at omega_max, then 0) for the bearing to the goal and for the course
   a stand-on ship keeps (the course at the encounter's start). These give exact absolute courses: the
   autopilot's integrator makes a ship told to hold its present heading at every plan creep off it;
   told the course of the encounter's start, it keeps it;
2. rolls every sequence out with the DWA's motion model (`asvsim.planning.dwa.predict_linear`, the
   PythonRobotics unicycle: psi_k = psi_0 + sum_{j<=k} omega_j dt, p_k = p_0 + sum_{j<=k} v_j dt
   [cos psi_j, sin psi_j]; here with controls that change along the horizon, `rollout`), from the own
   ship's heading (the autopilot steers the heading to the commanded course, as the DWA's command);
   targets move at constant velocity (`prediction.predict_targets`);
3. scores each rollout (terms below) and moves U by the noise weighted with exp(-(S - S_min) / lambda);
   when the updated U scores worse than the best sample, the best sample becomes U (MPPI's weighted
   mean of a port and a starboard evasion can be a straight course into the target);
4. returns as the command the course the new U reaches after `lookahead_s` and its first speed;
   U is kept and, at the next plan, shifted by the time that has passed (warm start).

Cost of one rollout (targets beyond the pair's stage-2 range are ignored; distances from
`ColregParams.for_pair`, i.e. `ColregParams.scaled` to the longer ship):

- goal: `goal_weight` x (1 - progress), progress the approach to the goal over the horizon relative to
  cruise x horizon, plus the DWA's heading term `heading_weight` x |bearing to goal - end heading| / pi
  (unless the rollout comes within two ship lengths of the goal);
  speed: `speed_weight` x mean (cruise - v) / cruise;
- predicted ranges to each target: `collision_cost` when the range falls below r_col, `near_miss_cost`
  below r_nm, `min_cpa_cost` when the closest approach (in the horizon or, beyond it, straight on at the
  end heading and speed for `cpa_horizon_s`) is below r_min, `cpa_weight` x max(0, 1 - closest / r_pref)
  and the DWA's `obstacle_weight` x r_pref / d_min;
- COLREG terms, roles from `roles.RoleMemory` (kept from the start of each encounter; course changes
  judged against the course at that start, over the rollout up to the closest approach):
  * starboard preference: `port_weight` for a port alteration (> 2 deg) in head-on, crossing give-way and
    a crossing stand-on ship that may act (Rules 14, 15, 17(c)); a tenth of it with no encounter yet;
  * Rule 8: every give-way role pays `apparent_weight` for an alteration between 2 deg and the pair's
    readily-apparent `delta_course_app` at more than half the cruise speed;
  * no crossing ahead: `ahead_weight` when the rollout crosses the target's track ahead of its bow
    (closer than `ahead_range_pref` x r_pref) in head-on, crossing give-way and overtaking (returning
    across an overtaken ship's bow), or when at the closest approach (below 2 r_pref) own is in the
    target's "ahead" sector (`ColregParams.alpha_ahead_cr_*`, as the rule monitor scores a crossing) or,
    head-on, on the target's starboard side;
  * stand-on (Rule 17) until it may act (`roles.stand_on_may_act`), and a ship the bearings alone
    (`classify.sector`) make stand-on while no encounter has started (CPA between r_risk and
    2 r_risk): only `stand_on_weight` x (mean |course change| / pi + mean |speed change| / cruise,
    the course change from the course at the encounter's start, or from the present heading)
    and the collision and near-miss costs within the first `stand_on_guard_s` of the horizon (the
    stand-on ship keeps a collision course that the give-way ship has to resolve; it acts when
    `stand_on_may_act` says so).

Times (horizon, dt, lookahead, CPA horizon) are for a 50 m ship and scale with sqrt(L / 50 m) (Froude,
as `ColregParams.scaled`). Units: m, s, rad (NED, clockwise from north).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from asvsim.colreg.classify import Encounter, sector
from asvsim.colreg.geometry import cpa_tcpa, relative_bearing, wrap_pi
from asvsim.colreg.params import REFERENCE_LENGTH_M, ColregParams
from asvsim.colreg.track import ShipTrack
from asvsim.planning.colav.base import ColavCommand, check_fields, target_arrays
from asvsim.planning.colav.prediction import predict_targets
from asvsim.planning.colav.roles import RoleMemory, stand_on_may_act
from asvsim.planning.colav.vo import min_distance

#: a seed for `numpy.random.default_rng`: an int >= 0 or a sequence of them.
Seed = int | Sequence[int]

_TWO_DEG = math.radians(2.0)


@dataclass(frozen=True)
class ColregMPPIConfig:
    """COLREG-MPPI settings (times for a 50 m ship; see the module docstring)."""

    cruise_speed_mps: float
    min_speed_mps: float = 0.0
    n_samples: int = 256
    horizon_s: float = 240.0
    dt_s: float = 8.0
    cpa_horizon_s: float = 900.0
    lookahead_s: float = 24.0
    turn_radius_lengths: float = 5.0
    sigma_speed: float = 0.15
    sigma_yaw_rate: float = 0.8
    noise_correlation: float = 0.9
    temperature: float = 0.05
    goal_weight: float = 1.0
    heading_weight: float = 1.0
    speed_weight: float = 0.5
    obstacle_weight: float = 0.25
    cpa_weight: float = 4.0
    port_weight: float = 2.0
    ahead_weight: float = 4.0
    stand_on_weight: float = 5.0
    apparent_weight: float = 1.0
    min_cpa_cost: float = 10.0
    near_miss_cost: float = 100.0
    collision_cost: float = 1000.0
    ahead_range_pref: float = 3.0
    stand_on_guard_s: float = 60.0

    def __post_init__(self) -> None:
        check_fields(self, ("cruise_speed_mps", "horizon_s", "dt_s", "cpa_horizon_s", "lookahead_s",
                            "turn_radius_lengths", "temperature", "ahead_range_pref", "stand_on_guard_s"),
                     ("min_speed_mps", "sigma_speed", "sigma_yaw_rate", "goal_weight", "heading_weight",
                      "speed_weight", "obstacle_weight", "cpa_weight", "port_weight", "ahead_weight",
                      "stand_on_weight", "apparent_weight", "min_cpa_cost", "near_miss_cost",
                      "collision_cost"))  # fmt: skip
        if isinstance(self.n_samples, bool) or not isinstance(self.n_samples, int) or not 8 <= self.n_samples <= 8192:
            raise ValueError(f"n_samples must be an integer in [8, 8192], got {self.n_samples!r}")
        if not 0.0 <= self.noise_correlation < 1.0:
            raise ValueError(f"noise_correlation must be in [0, 1), got {self.noise_correlation!r}")
        if not 1 <= round(self.horizon_s / self.dt_s) <= 500:
            raise ValueError(f"horizon_s / dt_s must give 1 to 500 steps, got {self.horizon_s} / {self.dt_s}")


@lru_cache(maxsize=16)
def _ar1_filter(k: int, rho: float) -> np.ndarray:
    """(K, K) lower-triangular F with (F xi)_j = rho (F xi)_{j-1} + sqrt(1 - rho^2) xi_j, (F xi)_0 = xi_0.

    Unit-variance white noise xi becomes stationary AR(1) noise of unit variance.
    """
    j = np.arange(k)
    lag = j[:, None] - j[None, :]
    f = np.where(lag >= 0, rho ** np.maximum(lag, 0), 0.0) * math.sqrt(1.0 - rho * rho)
    f[:, 0] = rho ** j  # the first sample already has unit variance
    f.setflags(write=False)
    return f


def _sector_role(own: ShipTrack, tgt: ShipTrack, params: ColregParams) -> Encounter:
    """The role the bearings alone give (`classify.sector`), or SAFE.

    SAFE unless the ships close in (TCPA > 0) and pass within 2 r_risk.
    """
    cpa, tcpa = cpa_tcpa(own.position, own.velocity, tgt.position, tgt.velocity)
    if not (float(tcpa) > 0.0 and float(cpa) < 2.0 * params.r_risk_m):
        return Encounter.SAFE
    beta = relative_bearing(own.position, own.psi, tgt.position)
    alpha = relative_bearing(tgt.position, tgt.psi, own.position)
    return Encounter(int(sector(beta, alpha, params)))


def rollout(
    start: tuple[float, float, float], speeds_mps: np.ndarray, yaw_rates_rad_s: np.ndarray, dt_s: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Headings, x_n and y_e (each (N, K); rad, m, m) of N control sequences from `start` (x_n, y_e, psi).

    The motion model of `asvsim.planning.dwa.predict_linear` (heading first, then position) with
    controls that change per step: speeds_mps and yaw_rates_rad_s are (N, K) (m/s, rad/s), held dt_s
    each. With constant controls it gives `predict_linear`'s trajectories.
    """
    psi = start[2] + np.cumsum(yaw_rates_rad_s * dt_s, axis=-1)
    step = speeds_mps * dt_s
    x = start[0] + np.cumsum(step * np.cos(psi), axis=-1)
    y = start[1] + np.cumsum(step * np.sin(psi), axis=-1)
    return psi, x, y


@dataclass
class ColregMPPIPlanner:
    """MPPI with moving targets and COLREG terms (`name` "mppi"); `seed` seeds its sampling."""

    config: ColregMPPIConfig
    params: ColregParams = field(default_factory=ColregParams)
    seed: Seed = 0
    name: str = "mppi"

    def __post_init__(self) -> None:
        self.memory = RoleMemory(self.params)
        self.reset()

    def reset(self) -> None:
        """Forget roles and the nominal sequence; restart the generator from the seed."""
        self.memory.reset()
        self.rng = np.random.default_rng(self.seed)
        self.sequence: np.ndarray | None = None  # (K, 2) nominal (v, omega)
        self.t_last: float | None = None

    def _steps(self, length_m: float) -> tuple[float, int, float]:
        """(dt s, K steps, omega_max rad/s) for a ship of length_m (m)."""
        c = self.config
        kt = math.sqrt(length_m / REFERENCE_LENGTH_M)
        return c.dt_s * kt, int(round(c.horizon_s / c.dt_s)), c.cruise_speed_mps / (c.turn_radius_lengths * length_m)

    def _warm_start(self, t_s: float, own: ShipTrack, k: int, dt: float) -> np.ndarray:
        """The nominal sequence shifted by the time since the last plan (first plan: present speed, omega 0)."""
        c = self.config
        v0 = min(max(own.sog, c.min_speed_mps), c.cruise_speed_mps)
        if self.sequence is None or self.t_last is None or self.sequence.shape[0] != k or t_s < self.t_last:
            return np.tile([v0, 0.0], (k, 1))
        times = np.arange(k) * dt
        shifted = times + (t_s - self.t_last)
        return np.stack([np.interp(shifted, times, self.sequence[:, j]) for j in range(2)], axis=1)

    def _samples(
        self, nominal: np.ndarray, own: ShipTrack, w_max: float, dt: float, courses: Sequence[float]
    ) -> tuple[np.ndarray, np.ndarray]:
        """Sampled speeds and yaw rates, each (N, K), clipped to the limits (module docstring, step 1).

        `courses` (rad): courses to steer to and hold (structured samples after the constant turns).
        """
        c = self.config
        n, k = c.n_samples, nominal.shape[0]
        white = self.rng.standard_normal((2, n, k))
        noise = white @ _ar1_filter(k, c.noise_correlation).T  # e_j = rho e_{j-1} + sqrt(1 - rho^2) xi_j
        v = nominal[None, :, 0] + c.sigma_speed * c.cruise_speed_mps * noise[0]
        w = nominal[None, :, 1] + c.sigma_yaw_rate * w_max * noise[1]
        v0 = min(max(own.sog, c.min_speed_mps), c.cruise_speed_mps)
        v[0], w[0] = nominal[:, 0], nominal[:, 1]
        v[1], w[1] = v0, 0.0
        for i, frac in enumerate((1.0, -1.0, 0.5, -0.5)):
            v[2 + i], w[2 + i] = c.cruise_speed_mps, frac * w_max
        reach = w_max * dt * np.arange(k + 1)  # the largest turn after j steps
        for i, chi in enumerate(courses[: n - 6]):
            turned = np.clip(float(wrap_pi(chi - own.psi)), -reach, reach)
            v[6 + i], w[6 + i] = v0, np.diff(turned) / dt
        lo = min(c.min_speed_mps, c.cruise_speed_mps)
        return np.clip(v, lo, c.cruise_speed_mps), np.clip(w, -w_max, w_max)

    def costs(
        self, own: ShipTrack, targets: Sequence[ShipTrack], roles: Sequence[Encounter], goal_n: np.ndarray,
        speeds: np.ndarray, yaw_rates: np.ndarray,
    ) -> np.ndarray:  # fmt: skip
        """The cost (N,) of N sequences of speeds and yaw rates (each (N, K); module docstring)."""
        c = self.config
        kt = math.sqrt(own.length_m / REFERENCE_LENGTH_M)
        dt, _, _ = self._steps(own.length_m)
        k = speeds.shape[1]
        chi0 = own.psi  # the autopilot steers the heading to the commanded course
        psi, x, y = rollout((own.x_n, own.y_n, chi0), speeds, yaw_rates, dt)
        horizon = k * dt
        goal = np.asarray(goal_n, float)
        d0 = math.hypot(goal[0] - own.x_n, goal[1] - own.y_n)
        to_goal = np.hypot(goal[0] - x, goal[1] - y).min(axis=1)
        progress = (d0 - to_goal) / (c.cruise_speed_mps * horizon)
        cost = c.goal_weight * (1.0 - progress)
        bearing = np.arctan2(goal[1] - y[:, -1], goal[0] - x[:, -1])
        away = to_goal > 2.0 * own.length_m  # the goal is not reached in the horizon
        cost += c.heading_weight * away * np.abs(wrap_pi(bearing - psi[:, -1])) / math.pi
        cost += c.speed_weight * np.mean(c.cruise_speed_mps - speeds, axis=1) / c.cruise_speed_mps
        if not targets:
            return cost
        p_t, v_t, _ = target_arrays(targets)
        times = (np.arange(k) + 1) * dt
        tracks = predict_targets(p_t, v_t, times)  # (T, K, 2)
        v_end = np.stack([speeds[:, -1] * np.cos(psi[:, -1]), speeds[:, -1] * np.sin(psi[:, -1])], axis=-1)
        steps = np.arange(k)
        for i, tgt in enumerate(targets):
            if not self.memory.in_range(own, tgt):
                continue
            pp = self.memory.pair_params(own, tgt)
            rx, ry = x - tracks[i, :, 0], y - tracks[i, :, 1]  # own relative to the target, (N, K)
            d = np.hypot(rx, ry)
            k_min = d.argmin(axis=1)
            d_min = d[np.arange(len(d)), k_min]
            r_end = np.stack([rx[:, -1], ry[:, -1]], axis=-1)
            w_rel = v_end - v_t[i]
            cpa_end = min_distance(-r_end, w_rel, np.asarray(c.cpa_horizon_s * kt))
            closest = np.minimum(d_min, cpa_end)
            hard = c.collision_cost * (d_min < pp.r_col_m) + c.near_miss_cost * (d_min < pp.r_nm_m)
            role = roles[i]
            # no encounter yet (no risk of collision): a ship that would stand on keeps course and speed too
            would = role if role is not Encounter.SAFE else _sector_role(own, tgt, pp)
            if would.stand_on and not stand_on_may_act(own, tgt, pp):
                keep = self.memory.start_course.get(i, chi0) if role.stand_on else chi0
                change = np.mean(np.abs(wrap_pi(psi - keep)), axis=1) / math.pi
                change += np.mean(np.abs(speeds - own.sog), axis=1) / c.cruise_speed_mps
                guard = times <= c.stand_on_guard_s * kt  # a collision course is kept, up to the last minute
                d_guard = np.where(guard[None, :], d, np.inf).min(axis=1)
                cost += c.stand_on_weight * change
                cost += c.collision_cost * (d_guard < pp.r_col_m) + c.near_miss_cost * (d_guard < pp.r_nm_m)
                continue
            cost += hard + c.min_cpa_cost * (closest < pp.r_min_m)
            cost += c.cpa_weight * np.maximum(0.0, 1.0 - closest / pp.r_pref_m)
            cost += c.obstacle_weight * pp.r_pref_m / np.maximum(d_min, 1e-6)
            # the rollout up to the closest approach (all of it when that lies beyond the horizon)
            before = np.where((cpa_end < d_min)[:, None], True, steps[None, :] <= k_min[:, None])
            dev = wrap_pi(psi - self.memory.start_course.get(i, chi0))
            port = -np.min(np.where(before, dev, 0.0), axis=1)
            near = closest < 2.0 * pp.r_pref_m
            if role is Encounter.SAFE:
                cost += 0.1 * c.port_weight * ((port > _TWO_DEG) & near)
                continue
            if role.give_way:
                turn = np.max(np.where(before, np.abs(dev), 0.0), axis=1)
                small = (turn > _TWO_DEG) & (turn < pp.delta_course_app_rad)
                cost += c.apparent_weight * (small & (np.mean(speeds, axis=1) > 0.5 * c.cruise_speed_mps))
            if role in (Encounter.HEAD_ON, Encounter.CROSSING_GIVE_WAY, Encounter.CROSSING_STAND_ON):
                cost += c.port_weight * (port > _TWO_DEG)
            if role in (Encounter.HEAD_ON, Encounter.CROSSING_GIVE_WAY, Encounter.OVERTAKING):
                cost += c.ahead_weight * self._ahead(tgt, pp, rx, ry, r_end, w_rel, d_min, cpa_end, k_min, role)
        return cost

    def _ahead(
        self, tgt: ShipTrack, pp: ColregParams, rx: np.ndarray, ry: np.ndarray, r_end: np.ndarray,
        w_rel: np.ndarray, d_min: np.ndarray, cpa_end: np.ndarray, k_min: np.ndarray, role: Encounter,
    ) -> np.ndarray:  # fmt: skip
        """1 where a rollout passes ahead of the target's bow (module docstring), else 0; (N,)."""
        ux, uy = math.cos(tgt.cog), math.sin(tgt.cog)
        along = rx * ux + ry * uy  # own ahead of the target's bow: > 0
        side = ux * ry - uy * rx  # own on the target's starboard side: > 0
        reach = self.config.ahead_range_pref * pp.r_pref_m
        flips = (side[:, :-1] * side[:, 1:] < 0.0) & (along[:, :-1] > 0.0) & (along[:, :-1] < reach)
        crossed = flips.any(axis=1)
        # beyond the horizon, straight on: the relative track crosses the target's track line at t0
        s_end = ux * r_end[:, 1] - uy * r_end[:, 0]
        s_rate = ux * w_rel[:, 1] - uy * w_rel[:, 0]
        t0 = np.where(np.abs(s_rate) > 1e-9, -s_end / np.where(np.abs(s_rate) > 1e-9, s_rate, 1.0), -1.0)
        a0 = (r_end[:, 0] + w_rel[:, 0] * t0) * ux + (r_end[:, 1] + w_rel[:, 1] * t0) * uy
        horizon = self.config.cpa_horizon_s * math.sqrt(pp.length_m / REFERENCE_LENGTH_M)
        crossed |= (t0 > 0.0) & (t0 < horizon) & (a0 > 0.0) & (a0 < reach)
        if role is Encounter.OVERTAKING:
            return crossed.astype(float)
        # own's position relative to the target at the closest approach
        n = len(rx)
        w2 = np.maximum(np.einsum("ij,ij->i", w_rel, w_rel), 1e-12)
        t_star = np.clip(-np.einsum("ij,ij->i", r_end, w_rel) / w2, 0.0, horizon)
        beyond = cpa_end < d_min
        ax = np.where(beyond, r_end[:, 0] + w_rel[:, 0] * t_star, rx[np.arange(n), k_min])
        ay = np.where(beyond, r_end[:, 1] + w_rel[:, 1] * t_star, ry[np.arange(n), k_min])
        alpha = np.arctan2(ux * ay - uy * ax, ax * ux + ay * uy)  # own's bearing from the target's bow
        near = np.minimum(d_min, cpa_end) < 2.0 * pp.r_pref_m
        if role is Encounter.HEAD_ON:
            wrong = alpha > 0.0  # starboard-to-starboard
        else:
            wrong = (alpha > pp.alpha_ahead_cr_min_rad) & (alpha < pp.alpha_ahead_cr_max_rad)
        return (crossed | (wrong & near)).astype(float)

    def plan(self, t_s: float, own: ShipTrack, targets: Sequence[ShipTrack], goal_n: np.ndarray) -> ColavCommand:
        """One MPPI iteration; the course after `lookahead_s` and the first speed of the new sequence."""
        c = self.config
        dt, k, w_max = self._steps(own.length_m)
        roles = self.memory.update(own, targets)
        nominal = self._warm_start(t_s, own, k, dt)
        # structured samples: steer to the goal, and back to the course a stand-on ship keeps
        courses = [math.atan2(float(goal_n[1]) - own.y_n, float(goal_n[0]) - own.x_n)]
        courses += [self.memory.start_course[i] for i, r in enumerate(roles) if r.stand_on]
        v, w = self._samples(nominal, own, w_max, dt, courses)
        cost = self.costs(own, targets, roles, goal_n, v, w)
        best = int(np.argmin(cost))
        weights = np.exp(-(cost - cost[best]) / c.temperature)
        weights /= weights.sum()
        mean = np.stack([weights @ v, weights @ w], axis=1)
        mean_cost = self.costs(own, targets, roles, goal_n, mean[None, :, 0], mean[None, :, 1])[0]
        self.sequence = mean if mean_cost <= cost[best] else np.stack([v[best], w[best]], axis=1)
        self.t_last = t_s
        kt = math.sqrt(own.length_m / REFERENCE_LENGTH_M)
        n_look = min(k, max(1, int(round(c.lookahead_s * kt / dt))))
        chi0 = own.psi  # the autopilot steers the heading to the commanded course
        course = chi0 + float(np.sum(self.sequence[:n_look, 1])) * dt
        return ColavCommand(float(wrap_pi(course)), float(self.sequence[0, 0]))
