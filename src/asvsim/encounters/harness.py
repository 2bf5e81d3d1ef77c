"""Run one encounter case: own ship under a COLAV planner, guided target ships, the rule monitor.

`run_case(case, planner="dwa", seed=0)` builds the case's world (`encounters.world.case_scene`) in a
`Simulator` with the own ship (a registry vessel) and the targets as guided traffic
(`TrafficObject(motion="guided")`: the vessel model with LOS guidance and an autopilot in the world
core), then repeats until the goal is reached or `duration_factor` (1.25) times the case's duration has
passed (the cases last as long as the straight run to the goal; the margin leaves room for a detour):

- the own ship sails its route (the case's `own.route_n`, then the goal): a waypoint is passed within
  `goal_radius_lengths` ship lengths or once the ship is past it along its leg;
- every `plan_period_s`: the planner (`asvsim.planning.colav`) sees the own ship and the targets as
  ground-truth `ShipTrack`s (AIS-like) or, with `targets_from="radar"`, the targets as ARPA tracks of
  the own ship's radar (`encounters.radar_targets`), and returns a course and speed;
- every `control_period_s`: the own ship's autopilot (`asvsim.dynamics.autopilot`) turns them into
  thruster commands, and the world core steps (physics, guided targets, contacts);
- every `monitor_period_s`: the `RuleMonitor` is updated and a trajectory row is kept (in channel
  cases with the channel's centre line, so Rule 9 is scored too).

Periods scale with the own ship: `EncounterRunConfig.for_length` takes them for a 50 m ship and
multiplies by sqrt(L / 50) (Froude). Seeds: seed 0 sails the case as designed; seed k > 0 perturbs
each target once at the start (start shifted along its course by up to +-`jitter_frac` of its
distance to the own ship, speed x U(1 - jitter_frac, 1 + jitter_frac), heading +-2 deg) from
`numpy.random.default_rng([k, case index, suite id])` — the same run for the same (case, seed) on
any machine and worker.
Targets without a registry vessel in the case sail as the own ship's vessel type; a constant-course
target slower or faster than that model can sail steadily (`model_holds_speed`: the Mariner below
half its service speed circles) keeps its designed course and speed kinematically instead. A target's
behaviour is the case's: "constant" (course and speed), "waypoints" (LOS along its route) or
"reactive" (its route or course, giving way and standing on by `encounters.targets.colreg_policy`,
unless it `ignores_rules`); `cases.with_target_behaviour` sets it for a whole case, with a seeded
share that ignores the rules.
Units: m, s, rad (world NED).
"""

from __future__ import annotations

import math
import time
import zlib
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from asvsim.colreg.monitor import RuleMonitor
from asvsim.colreg.params import REFERENCE_LENGTH_M, ColregParams
from asvsim.colreg.track import ShipTrack
from asvsim.dynamics.autopilot import SteeringLayout, autopilot_commands, default_gains, steady_propulsion
from asvsim.encounters.cases import EncounterCase, ShipSpec, with_target_behaviour
from asvsim.encounters.radar_targets import RadarTargets, check_target_source, radar_rng
from asvsim.encounters.targets import colreg_policy, track_of
from asvsim.encounters.world import case_scene, channel_geometry
from asvsim.planning.colav import PLANNERS, make_planner
from asvsim.sim.npc import ship_records, vessel_record
from asvsim.sim.scenario import VesselSpec
from asvsim.sim.simulator import Simulator
from asvsim.sim.types import CollisionInfo
from asvsim.world.scene import SemanticClass
from asvsim.world.traffic import Behaviour, TrafficObject

OWN = "own"


@dataclass(frozen=True)
class EncounterRunConfig:
    """Periods (s) and options of a run; see the module docstring."""

    physics_dt_s: float = 0.1
    control_period_s: float = 1.0
    plan_period_s: float = 5.0
    monitor_period_s: float = 2.0
    goal_radius_lengths: float = 2.0
    jitter_frac: float = 0.05
    duration_factor: float = 1.25

    @classmethod
    def for_length(cls, length_m: float, **overrides: Any) -> EncounterRunConfig:
        """The periods for a 50 m ship scaled by sqrt(L / 50 m); physics_dt within [0.01, 0.2] s."""
        k = math.sqrt(length_m / REFERENCE_LENGTH_M)
        base = cls()
        dt = min(0.2, max(0.01, base.physics_dt_s * k))
        control = max(dt, round(base.control_period_s * k / dt) * dt)
        cfg = cls(physics_dt_s=dt, control_period_s=control, plan_period_s=base.plan_period_s * k,
                  monitor_period_s=base.monitor_period_s * k)  # fmt: skip
        return replace(cfg, **overrides)


@dataclass(frozen=True)
class EncounterResult:
    """What one run gives: the monitor's report plus path and timing.

    Attributes:
        case: "suite:index". planner: its name. seed: the seed. own_vessel: registry name.
        collision, near_miss: from the monitor (ranges below the pair's r_col / r_nm) or a hull contact
            with a target reported by the world core.
        min_cpa_m: smallest realised range to any target, m. rule_scores: per rule, mean over targets.
        mean_rule_score: their mean. path_length_m: own ship's sailed distance, m. duration_s: simulated
        time, s. reached_goal: within `goal_radius_lengths` ship lengths of the goal. wall_s: wall time.
        report: the full monitor report. trajectory: rows (t_s, ship, x_n, y_n, psi_rad).
        static_contact: the first contact with the world (quay, shore, seabed: "name at t = ..."), or None.
    """

    case: str
    planner: str
    seed: int
    own_vessel: str
    collision: bool
    near_miss: bool
    min_cpa_m: float
    rule_scores: dict[str, float]
    mean_rule_score: float
    path_length_m: float
    duration_s: float
    reached_goal: bool
    wall_s: float
    report: dict[str, Any]
    trajectory: list[tuple[float, str, float, float, float]]
    static_contact: str | None = None

    def summary(self) -> dict[str, Any]:
        """The JSON object of `asvsim encounters run --json` (no trajectory)."""
        return {
            "case": self.case, "planner": self.planner, "seed": self.seed, "own_vessel": self.own_vessel,
            "collision": self.collision, "near_miss": self.near_miss, "min_cpa_m": round(self.min_cpa_m, 3),
            "rule_scores": {k: round(v, 4) for k, v in self.rule_scores.items()},
            "mean_rule_score": round(self.mean_rule_score, 4), "path_length_m": round(self.path_length_m, 2),
            "duration_s": round(self.duration_s, 2), "reached_goal": self.reached_goal,
            "static_contact": self.static_contact, "wall_s": round(self.wall_s, 3),
        }  # fmt: skip


def perturbed(case: EncounterCase, seed: int, jitter_frac: float) -> EncounterCase:
    """The case with its targets perturbed for seed > 0 (module docstring); seed 0: unchanged."""
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    if seed == 0 or not case.targets:
        return case
    rng = np.random.default_rng([seed, case.index, zlib.crc32(case.suite.encode())])
    out = []
    for t in case.targets:
        dist = math.hypot(t.x_n - case.own.x_n, t.y_n - case.own.y_n)
        shift = rng.uniform(-jitter_frac, jitter_frac) * dist
        speed = t.speed_mps * rng.uniform(1.0 - jitter_frac, 1.0 + jitter_frac)
        dpsi = math.radians(rng.uniform(-2.0, 2.0))
        dx, dy = shift * math.cos(t.psi), shift * math.sin(t.psi)
        route = tuple((x + dx, y + dy) for x, y in t.route_n)
        out.append(replace(t, x_n=t.x_n + dx, y_n=t.y_n + dy, psi=t.psi + dpsi, speed_mps=speed, route_n=route))
    return replace(case, targets=tuple(out))


def min_steady_speed(vessel: str) -> float:
    """The slowest speed (m/s) the vessel model sails steadily at: half the Mariner's service speed, else 0."""
    from asvsim.vessels import get_vessel

    p = get_vessel(vessel)
    return 0.5 * p.design_speed_mps if p.model == "mariner" else 0.0


def model_holds_speed(vessel: str, speed_mps: float) -> bool:
    """Can the vessel model sail steadily at this speed? The Mariner's fitted range is [0.5, 1.3] U0.

    Below half its service speed the Mariner polynomial leaves its fitted range (it neither slows
    further nor keeps its heading: it circles); the other registry models hold any speed up to 1.3x
    their design speed.
    """
    from asvsim.vessels import get_vessel

    return min_steady_speed(vessel) <= speed_mps <= 1.3 * get_vessel(vessel).design_speed_mps


def _target_object(t: ShipSpec, vessel: str, params: ColregParams | None) -> TrafficObject:
    from asvsim.vessels import get_vessel

    p = get_vessel(vessel)
    behaviour: Behaviour = t.behaviour if t.behaviour != "waypoints" or t.route_n else "constant"
    route = np.asarray(t.route_n, float).reshape(-1, 2) if t.behaviour != "constant" else np.zeros((0, 2))
    if behaviour == "constant" and not model_holds_speed(vessel, t.speed_mps):
        # the designed constant course and speed, kinematically, with the case's hull size
        length = float(t.length_m or p.length_m)
        beam = float(t.beam_m or p.beam_m)
        return TrafficObject(name=t.name, semantic=SemanticClass.VESSEL, motion="straight",
                             eta0_n=np.array([t.x_n, t.y_n, t.psi]), speed_mps=float(t.speed_mps), length_m=length,
                             beam_m=beam, height_m=max(1.5, 0.2 * length), draft_m=float(p.draft_m))  # fmt: skip
    return TrafficObject(
        name=t.name, semantic=SemanticClass.VESSEL, motion="guided", eta0_n=np.array([t.x_n, t.y_n, t.psi]),
        speed_mps=float(t.speed_mps), length_m=float(p.length_m), beam_m=float(p.beam_m),
        height_m=max(1.5, 0.2 * float(p.length_m)), draft_m=float(p.draft_m), waypoints_n=route,
        model_type=vessel, behaviour=behaviour, ignores_rules=bool(t.ignores_rules) and behaviour == "reactive",
        policy=colreg_policy(params, min_steady_speed(vessel)) if behaviour == "reactive" else None,
    )  # fmt: skip


def _passed(own: ShipTrack, route: list[np.ndarray], leg: int, radius_m: float) -> bool:
    """The own ship is within radius_m of route[leg], or past it along the leg (then the next leg is active)."""
    p = np.array([own.x_n, own.y_n])
    wp = route[leg]
    if np.hypot(*(wp - p)) <= radius_m:
        return True
    start = route[leg - 1] if leg > 0 else None
    if start is None:
        return False
    d = wp - start
    return float(np.dot(p - start, d)) >= float(np.dot(d, d))


def _channel_rule9(case: EncounterCase) -> dict[str, Any]:
    """Rule 9 for a channel case: the monitor's centre line and half width (junctions: the main channel)."""
    if case.world.kind not in ("channel", "junction"):
        return {}
    port, _branch = channel_geometry(case.world)
    return {"channel_centreline": np.asarray(port.centre_n, float), "channel_half_width_m": 0.5 * case.world.width_m}


def build_simulator(
    case: EncounterCase, own_vessel: str, cfg: EncounterRunConfig, params: ColregParams | None = None
) -> Simulator:
    """The case's world with the own ship at its start speed and the targets as guided traffic."""
    sim = Simulator(case_scene(case), [VesselSpec(OWN, own_vessel, (case.own.x_n, case.own.y_n, case.own.psi))],
                    physics_dt=cfg.physics_dt_s, collision_response="none")  # fmt: skip
    core = sim.core
    dyn = core.vessel(0).dyn
    p = dyn.params
    layout = SteeringLayout.of(p, dyn.mode, default_gains(p, dyn.mode))
    speed = case.own.speed_mps
    s_ff = float(np.clip(steady_propulsion(layout, np.array([speed]))[0], layout.low.max(), 1.0))
    u0 = speed - p.design_speed_mps if p.model == "mariner" else speed  # the Mariner's state is U0 + u
    core.x[0, : dyn.state_size] = dyn.initial_state(
        1, eta_n=np.array([[case.own.x_n, case.own.y_n, case.own.psi]]), nu_b=np.array([[u0, 0.0, 0.0]]),
        thrust=np.full(dyn.n_thrusters, s_ff),
    )[0]
    core.thrust[0, : dyn.n_thrusters] = dyn.thrust_state(core.x[0:1, : dyn.state_size])[0]
    sim.set_traffic([_target_object(t, t.vessel or own_vessel, params) for t in case.targets])
    steps = max(1, int(round(cfg.control_period_s / cfg.physics_dt_s)))
    core.set_guided_control_period(steps * cfg.physics_dt_s)  # the targets' autopilots at the own ship's period
    core.set_max_chunk(steps * cfg.physics_dt_s)  # one compiled call per control period in open water
    return sim


class EncounterEpisode:
    """One case being sailed: the world, the own ship's autopilot and route, the monitor (stepwise).

    `run_case` drives it with a COLAV planner; `asvsim.envs.EncounterEnv` with an agent's actions.

        ep = EncounterEpisode(case, vessel, cfg)
        own, targets = ep.tracks()                 # ShipTracks now
        ep.sail(command, n_controls)               # hold a ColavCommand for n control periods
        ep.done, ep.reached, ep.result(planner, seed)

    The ships sail in world `ep.world` of `ep.core` (its own Simulator's core, world 0);
    `envs.encounter_vector` moves them into a batch, steps it and calls `ep.after_control()`.
    """

    def __init__(self, case: EncounterCase, vessel: str, cfg: EncounterRunConfig,
                 params: ColregParams | None = None, keep_trajectory: bool = True) -> None:  # fmt: skip
        from asvsim.vessels import get_vessel

        self.case, self.vessel, self.cfg, self.keep_trajectory = case, vessel, cfg, keep_trajectory
        self.length = float(get_vessel(vessel).length_m)
        self.t_wall = time.perf_counter()
        self.sim = build_simulator(case, vessel, cfg, params)
        self.core, self.world = self.sim.core, 0  # where the ships sail (`envs.encounter_vector` moves them)
        self.dyn = self.sim.core.vessel(0).dyn
        self.gains = default_gains(self.dyn.params, self.dyn.mode)
        self.layout = SteeringLayout.of(self.dyn.params, self.dyn.mode, self.gains)
        self.monitor = RuleMonitor(params or ColregParams(), live_scores=False, **_channel_rule9(case))
        self.goal = np.asarray(case.goal_n, float)
        self.route = [np.asarray(p, float) for p in case.own.route_n] or [self.goal]
        if np.hypot(*(self.route[-1] - self.goal)) > 1e-6:
            self.route.append(self.goal)
        self.leg = 0
        self.names = [t.name for t in case.targets]
        self.steps_per_control = max(1, int(round(cfg.control_period_s / cfg.physics_dt_s)))
        self.control_dt = self.steps_per_control * cfg.physics_dt_s
        self.monitor_every = max(1, int(round(cfg.monitor_period_s / self.control_dt)))
        self.n_control = int(math.ceil(cfg.duration_factor * case.duration_s / self.control_dt))
        self.k = 0
        self.memory = np.zeros((1, 2))
        self.trajectory: list[tuple[float, str, float, float, float]] = []
        self.path_m = 0.0
        self._last_xy = np.array([case.own.x_n, case.own.y_n])
        self.contact = False
        self.static_contact: str | None = None
        self.reached = False
        self.live: dict[str, Any] = {}
        self._last_monitor_t = -math.inf
        self._targets: list[ShipTrack] | None = None
        self._observe(force_monitor=True)

    @property
    def done(self) -> bool:
        """Goal reached or time up."""
        return self.reached or self.k >= self.n_control

    @property
    def waypoint(self) -> np.ndarray:
        """The active waypoint [x_n, y_n], m."""
        return self.route[self.leg]

    def tracks(self) -> tuple[ShipTrack, list[ShipTrack]]:
        """The own ship and the targets now (ground truth, AIS-like)."""
        if self._targets is None:  # read when asked (between monitor updates only the own ship is)
            recs = ship_records(self.core, self.world)
            self._targets = [track_of(recs[n]) for n in self.names]
        return self._own, self._targets

    def _observe(self, force_monitor: bool = False) -> None:
        self._own = track_of(vessel_record(self.core, self.world, 0))
        self._targets = None
        t = self.t_s = self.core.time_s(self.world)
        if (force_monitor or self.k % self.monitor_every == 0) and t > self._last_monitor_t:
            recs = ship_records(self.core, self.world)
            self._targets = [track_of(recs[n]) for n in self.names]
            self.live = self.monitor.update(t, self._own, dict(zip(self.names, self._targets, strict=True)))
            self._last_monitor_t = t
            if self.keep_trajectory:
                self.trajectory.extend((t, n, r.x_n, r.y_n, r.psi) for n, r in recs.items()
                                       if n == OWN or n in self.names)  # fmt: skip
        own = self._own
        radius = self.cfg.goal_radius_lengths * self.length
        if math.hypot(self.goal[0] - own.x_n, self.goal[1] - own.y_n) <= radius:
            self.reached = True
        while self.leg < len(self.route) - 1 and _passed(own, self.route, self.leg, radius):
            self.leg += 1

    def sail(self, course_rad: float, speed_mps: float, n_controls: int = 1) -> None:
        """Hold (course, speed) with the autopilot for up to n control periods (stops when done)."""
        for _ in range(n_controls):
            if self.done:
                return
            x = self.sim.core.x[0:1, : self.dyn.state_size]
            chi, speed = np.array([course_rad]), np.array([speed_mps])
            thrust, angle, self.memory = autopilot_commands(self.layout, self.gains, x, chi, speed, self.memory,
                                                            self.control_dt)  # fmt: skip
            # the autopilot's commands are in range by construction: into the core directly, as the
            # guided targets' are (`Simulator.set_controls` would check them again every control period)
            self.sim.core.thrust[0, : self.dyn.n_thrusters] = thrust[0]
            self.sim.core.angle[0, : self.dyn.n_thrusters] = angle[0]
            self.sim.step(self.steps_per_control)
            self.after_control()

    def after_control(self) -> None:
        """Book-keeping after one control period was stepped: path, contacts (read and cleared), monitor."""
        self.k += 1
        s = self.core.slot(self.world, 0)
        xy = self.core.x[s, 0:2]
        self.path_m += float(np.hypot(*(xy - self._last_xy)))
        self._last_xy = xy.copy()
        hit = self.core.info[s]
        self.core.info[s], self.core.hit[s] = CollisionInfo(), False
        if hit.has_collided:
            if hit.semantic == SemanticClass.VESSEL:
                self.contact = True
            elif self.static_contact is None:
                self.static_contact = f"{hit.object_name} at t = {hit.time_s:.1f} s"
        self._observe(force_monitor=self.done)

    def result(self, planner: str, seed: int) -> EncounterResult:
        """The run's result so far (the monitor's report, path, timing)."""
        rep = self.monitor.report()
        min_cpa = rep["min_cpa_m"] if rep["min_cpa_m"] is not None else math.inf
        return EncounterResult(
            case=f"{self.case.suite}:{self.case.index}", planner=planner, seed=seed, own_vessel=self.vessel,
            collision=bool(rep["collision"] or self.contact), near_miss=bool(rep["near_miss"]),
            min_cpa_m=float(min_cpa), rule_scores=dict(rep["rule_scores"]),
            mean_rule_score=float(rep["mean_rule_score"]), path_length_m=self.path_m, duration_s=self.t_s,
            reached_goal=self.reached, wall_s=time.perf_counter() - self.t_wall, report=rep,
            trajectory=self.trajectory, static_contact=self.static_contact,
        )  # fmt: skip


def prepare_case(
    case: EncounterCase, seed: int, own_vessel: str | None, config: EncounterRunConfig | None,
    target_behaviour: Behaviour | None, ignore_share: float,
) -> tuple[EncounterCase, str, EncounterRunConfig]:  # fmt: skip
    """The case as sailed for this seed (behaviour set, targets perturbed), the own vessel and the periods."""
    if target_behaviour is not None:
        rng = np.random.default_rng([seed, case.index, zlib.crc32(case.suite.encode()), 1])
        case = with_target_behaviour(case, target_behaviour, ignore_share=ignore_share, rng=rng)
    vessel = own_vessel or case.own.vessel or "mariner"
    from asvsim.vessels import get_vessel

    cfg = config if config is not None else EncounterRunConfig.for_length(float(get_vessel(vessel).length_m))
    return perturbed(case, seed, cfg.jitter_frac), vessel, cfg


def run_case(
    case: EncounterCase,
    planner: str = "dwa",
    seed: int = 0,
    *,
    own_vessel: str | None = None,
    config: EncounterRunConfig | None = None,
    params: ColregParams | None = None,
    keep_trajectory: bool = True,
    target_behaviour: Behaviour | None = None,
    ignore_share: float = 0.0,
    observer: Callable[[EncounterEpisode], None] | None = None,
    targets_from: str = "truth",
) -> EncounterResult:
    """Sail one case with a planner (one of `PLANNERS`); see the module docstring.

    `target_behaviour` (None: the case's) sets every target's behaviour; `ignore_share` is the share
    of reactive targets that ignore the rules, drawn from the run's seed. `observer(episode)` is
    called at the start and after every plan period (e.g. to draw a video frame); it must not change it.
    `targets_from`: "truth" (ground-truth tracks, AIS-like) or "radar" (ARPA tracks of the own ship's
    radar, one scan per plan; `encounters.radar_targets`).
    """
    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {', '.join(PLANNERS)}; got {planner!r}")
    check_target_source(targets_from)
    case, vessel, cfg = prepare_case(case, seed, own_vessel, config, target_behaviour, ignore_share)
    ep = EncounterEpisode(case, vessel, cfg, params, keep_trajectory)
    colav = make_planner(planner, max(case.own.speed_mps, 0.1), params, min_steady_speed(vessel),
                         seed=[seed, case.index, zlib.crc32(case.suite.encode()), 2])  # fmt: skip
    plan_every = max(1, int(round(cfg.plan_period_s / ep.control_dt)))
    radar = None
    if targets_from == "radar":
        radar = RadarTargets(ep.sim, OWN, ep.length, float(ep.sim.core.vessel(0).air_draft_m), params,
                             radar_rng(seed, case.index, zlib.crc32(case.suite.encode())))  # fmt: skip
    if observer is not None:
        observer(ep)
    while not ep.done:
        own, targets = ep.tracks()
        if radar is not None:
            targets = radar.update(ep.sim)
        cmd = colav.plan(ep.sim.time_s, own, targets, ep.waypoint)
        ep.sail(cmd.course_rad, cmd.speed_mps, plan_every)
        if observer is not None:
            observer(ep)
    return ep.result(planner, seed)
