"""`asvsim/Encounter-v0`: the own ship against 1-3 targets from the encounter suites, judged by COLREGs.

Each episode sails one case (`asvsim.encounters`: trafficgen, Imazu, channel or random; drawn with
the env's generator, or `options={"case": "imazu:3"}`) with a perturbation seed drawn from the same
generator (`options={"case_seed": 0}`: the case as designed), in the world
core (`encounters.harness.EncounterEpisode`: guided targets, the own ship's autopilot, the rule
monitor). One step holds the agent's command for the harness's plan period (5 s for a 50 m ship,
x sqrt(L / 50 m)).

Action (Box [-1, 1]^2): a0 x 90 deg off the bearing to the active waypoint as the course, and
(a1 + 1) / 2 x the case's cruise speed.

Observation (float32, 8 + 15 x 3 = 53):
    own (8): speed / cruise, sin and cos of the bearing to the waypoint relative to the heading,
        distance to the goal / the start distance, sin and cos of the heading, time left (fraction),
        1 if the last waypoint is active;
    per target slot (15, zeros when fewer targets): present, range / stage-2 range (clipped to 1),
        sin and cos of its relative bearing, sin and cos of its course relative to own heading,
        speed / cruise, CPA / preferred CPA (clipped to 2), TCPA / 600 s (clipped to [-1, 1]), and the
        role of own ship as one-hot over the six `Encounter` values (as the monitor classified it).
Reward per step: 10 x progress towards the goal (fraction of the start distance); -0.05 x |a0| when
standing on for some target (Rule 17: keep course); -0.05 when turning to port (a0 < -0.1) while giving
way in a head-on or crossing (Rules 14-16); -10 and the episode ends on a collision; -1 once per near
miss; +10 at the goal. Truncated when the run's time is up.
`info["colreg"]`: the monitor's live values per target; at the end `info["report"]`: its episode
report and `info["result"]`: the harness summary.

`EncounterVectorEnv` (`envs.encounter_vector`; `gymnasium.make_vec("asvsim/Encounter-v0", num_envs=N,
vectorization_mode="vector_entry_point")`) sails N episodes in one world core with N worlds; both
envs run the observation, command, reward and termination of `EncounterRun` below.
Units: m, s, rad (world NED).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np

from asvsim.colreg.classify import Encounter
from asvsim.colreg.params import ColregParams
from asvsim.encounters.harness import EncounterEpisode, prepare_case
from asvsim.encounters.suites import get_case, get_suite

N_TARGETS = 3
OWN_DIM = 8
TARGET_DIM = 15
ROLES = tuple(e.name for e in Encounter)


def case_keys(suites: Sequence[str]) -> list[str]:
    """Every "suite:index" of the suites (ValueError when there is none)."""
    keys = [f"{s}:{c.index}" for s in suites for c in get_suite(s)]
    if not keys:
        raise ValueError("suites: name at least one suite with cases")
    return keys


def draw_case(rng: np.random.Generator, keys: Sequence[str], opts: dict[str, Any]) -> tuple[str, int]:
    """The episode's case key and perturbation seed: `opts["case"]` / `opts["case_seed"]`, else drawn from rng."""
    key = opts.get("case") or keys[int(rng.integers(len(keys)))]
    pert = int(opts["case_seed"]) if opts.get("case_seed") is not None else int(rng.integers(0, 1_000_000))
    return str(key), pert


def check_action(action: Any) -> np.ndarray:
    """The action as 2 floats clipped to [-1, 1] (ValueError naming it otherwise)."""
    a = np.clip(np.asarray(action, float).reshape(-1), -1.0, 1.0)
    if a.shape != (2,) or not np.all(np.isfinite(a)):
        raise ValueError(f"action must be 2 finite numbers in [-1, 1], got {action!r}")
    return a


class EncounterRun:
    """One episode of Encounter-v0: the harness episode plus the env's observation, command and reward.

    `EncounterEnv` and `EncounterVectorEnv` both step through these methods (the vector env with the
    episode's ships moved into world i of its batch: `EncounterEpisode.core` / `.world`).
    """

    def __init__(self, key: str, seed: int, own_vessel: str | None, target_behaviour: str | None,
                 ignore_share: float, params: ColregParams) -> None:  # fmt: skip
        case, vessel, cfg = prepare_case(get_case(key, own_vessel=own_vessel), seed, None, None,
                                         target_behaviour, ignore_share)  # type: ignore[arg-type]
        if len(case.targets) > N_TARGETS:
            raise ValueError(f"case {key}: at most {N_TARGETS} targets, got {len(case.targets)}")
        self.params = params
        self.episode = EncounterEpisode(case, vessel, cfg, params, keep_trajectory=False)
        self.key, self.seed = key, seed
        self.cruise = max(case.own.speed_mps, 0.1)
        own, _ = self.episode.tracks()
        self.start_dist = max(1.0, math.hypot(case.goal_n[0] - own.x_n, case.goal_n[1] - own.y_n))
        self.plan_every = max(1, int(round(cfg.plan_period_s / self.episode.control_dt)))
        self.near = False
        self.dist = self.start_dist

    def info(self) -> dict[str, Any]:
        """The info of every step: the case and the monitor's live values per target."""
        return {"case": self.key, "colreg": self.episode.live}

    def observation(self) -> np.ndarray:
        """The observation now (layout in the module docstring)."""
        ep = self.episode
        own, targets = ep.tracks()
        wp = ep.waypoint
        rel = math.atan2(wp[1] - own.y_n, wp[0] - own.x_n) - own.psi
        goal = ep.goal
        out = np.zeros(OWN_DIM + TARGET_DIM * N_TARGETS, np.float32)
        out[:OWN_DIM] = (own.sog / self.cruise, math.sin(rel), math.cos(rel),
                         math.hypot(goal[0] - own.x_n, goal[1] - own.y_n) / self.start_dist, math.sin(own.psi),
                         math.cos(own.psi), 1.0 - ep.k / ep.n_control, float(ep.leg == len(ep.route) - 1))  # fmt: skip
        for i, (name, tgt) in enumerate(zip(ep.names, targets, strict=True)):
            p = self.params.for_pair(own.length_m, tgt.length_m)
            live = ep.live.get(name, {})
            dx, dy = tgt.x_n - own.x_n, tgt.y_n - own.y_n
            brg = math.atan2(dy, dx) - own.psi
            crs = tgt.cog - own.psi
            cpa = float(live.get("cpa_m", math.hypot(dx, dy)))
            tcpa = float(live.get("tcpa_s", 0.0))
            role = np.zeros(len(ROLES), np.float32)
            role[ROLES.index(str(live.get("encounter", "SAFE")))] = 1.0
            base = OWN_DIM + i * TARGET_DIM
            out[base : base + 9] = (1.0, min(1.0, math.hypot(dx, dy) / p.r_colregs_2_m), math.sin(brg), math.cos(brg),
                                    math.sin(crs), math.cos(crs), tgt.sog / self.cruise, min(2.0, cpa / p.r_pref_m),
                                    max(-1.0, min(1.0, tcpa / 600.0)))  # fmt: skip
            out[base + 9 : base + TARGET_DIM] = role
        return out

    def command(self, a: np.ndarray) -> tuple[float, float, list[str]]:
        """Course (rad) and speed (m/s) the action asks for, and the roles it was taken under."""
        ep = self.episode
        own, _ = ep.tracks()
        wp = ep.waypoint
        course = math.atan2(wp[1] - own.y_n, wp[0] - own.x_n) + a[0] * math.pi / 2
        speed = 0.5 * (a[1] + 1.0) * self.cruise
        roles = [str(v.get("encounter", "SAFE")) for v in ep.live.values()]
        return course, speed, roles

    def outcome(self, a: np.ndarray, roles: list[str]) -> tuple[float, bool, bool, dict[str, Any]]:
        """Reward, terminated, truncated and info after the action's plan period was sailed."""
        ep = self.episode
        own, _ = ep.tracks()
        dist = math.hypot(ep.goal[0] - own.x_n, ep.goal[1] - own.y_n)
        reward = 10.0 * (self.dist - dist) / self.start_dist
        self.dist = dist
        if any(Encounter[r].stand_on for r in roles):
            reward -= 0.05 * abs(float(a[0]))
        if a[0] < -0.1 and any(r in ("HEAD_ON", "CROSSING_GIVE_WAY") for r in roles):
            reward -= 0.05
        rep = ep.monitor.report()
        collided = bool(rep["collision"] or ep.contact)
        if rep["near_miss"] and not self.near:
            reward -= 1.0
            self.near = True
        terminated = collided or ep.reached
        if collided:
            reward -= 10.0
        elif ep.reached:
            reward += 10.0
        truncated = not terminated and ep.done
        info = self.info()
        if terminated or truncated:
            info["report"] = rep
            info["result"] = ep.result("agent", self.seed).summary()
        return float(reward), terminated, truncated, info


def spaces() -> tuple[gym.spaces.Box, gym.spaces.Box]:
    """Observation and action space of one environment."""
    obs = gym.spaces.Box(-np.inf, np.inf, (OWN_DIM + TARGET_DIM * N_TARGETS,), np.float32)
    return obs, gym.spaces.Box(-1.0, 1.0, (2,), np.float32)


class EncounterEnv(gym.Env):
    """See the module docstring.

    Args:
        suites: suites to draw cases from (default trafficgen and imazu).
        own_vessel: the own ship's vessel (cases scaled to it by length); None: the case's.
        target_behaviour: every target's behaviour (None: the case's; "reactive": COLREG-abiding).
        ignore_share: share of reactive targets that ignore the rules.
    """

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(self, suites: tuple[str, ...] = ("trafficgen", "imazu"), own_vessel: str | None = None,
                 target_behaviour: str | None = None, ignore_share: float = 0.0) -> None:  # fmt: skip
        self.keys = case_keys(suites)
        self.own_vessel = own_vessel
        self.target_behaviour = target_behaviour
        self.ignore_share = ignore_share
        self.observation_space, self.action_space = spaces()
        self.params = ColregParams()
        self.run: EncounterRun | None = None

    @property
    def episode(self) -> EncounterEpisode | None:
        """The harness episode being sailed (None before the first reset)."""
        return None if self.run is None else self.run.episode

    @property
    def key(self) -> str:
        """The case of the episode ("suite:index")."""
        return _started(self.run).key

    @property
    def seed_used(self) -> int:
        """The episode's perturbation seed."""
        return _started(self.run).seed

    @property
    def plan_every(self) -> int:
        """Control periods per step."""
        return _started(self.run).plan_every

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        """A new episode: a case (drawn, or `options["case"]`) and a perturbation seed from the generator."""
        super().reset(seed=seed)
        key, pert = draw_case(self.np_random, self.keys, options or {})
        self.run = EncounterRun(key, pert, self.own_vessel, self.target_behaviour, self.ignore_share, self.params)
        return self.run.observation(), self.run.info()

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        """Hold the action's course and speed for one plan period."""
        if self.run is None:
            raise RuntimeError("call reset() before step()")
        run = self.run
        a = check_action(action)
        course, speed, roles = run.command(a)
        run.episode.sail(course, speed, run.plan_every)
        reward, terminated, truncated, info = run.outcome(a, roles)
        return run.observation(), reward, terminated, truncated, info


def _started(run: EncounterRun | None) -> EncounterRun:
    if run is None:
        raise RuntimeError("call reset() before step()")
    return run
