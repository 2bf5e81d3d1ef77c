"""`EncounterVectorEnv`: N `asvsim/Encounter-v0` episodes sailed in one world core with N worlds.

Gymnasium `VectorEnv` API (`gymnasium.make_vec("asvsim/Encounter-v0", num_envs=N,
vectorization_mode="vector_entry_point")`), same-step autoreset as `PortNavigationVectorEnv`: when an
episode ends, `step` returns the first observation of the next one, and `info["final_obs"]` /
`info["final_info"]` (masks `info["_final_obs"]`, `info["_final_info"]`) hold the last observation and
the single env's info (with "report" and "result") of the finished one.

Each sub-environment's episode is an `envs.encounter.EncounterRun` as in `EncounterEnv` (the harness's
`EncounterEpisode`: route, monitor, contacts), with its own ship and targets moved into world i of
one `asvsim.sim.core.WorldCore(B = N)`: the own ships of every world are integrated in one call per
chunk, their autopilots in one compiled pass, the contact screen for all worlds at once, the
guided targets' chunks fused up to their next control update. A step holds every env's command for
the plan period (control period by control period); a world whose episode ends within it is no
longer commanded or read (the batch steps it on until the step's end, then it is reset).
Observation, command, reward and termination are `EncounterRun`'s, the same code as the single env.

All cases must sail with one own vessel (the core has one physics step): the default suites
(trafficgen, imazu) sail the Mariner; mixing in the channel suite (MilliAmpere) needs `own_vessel`.
Sub-environment i is seeded with `seed + i` (as Gymnasium's SyncVectorEnv), so for the same seeds it
sails the same episodes as N `EncounterEnv`s; `tests/envs/test_encounter_vector.py` checks that
they agree. Units: m, s, rad (world NED).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from asvsim.colreg.params import ColregParams
from asvsim.dynamics import VesselDynamics
from asvsim.dynamics.autopilot import SteeringLayout, autopilot_commands, default_gains
from asvsim.encounters.harness import OWN, EncounterRunConfig
from asvsim.encounters.suites import get_case
from asvsim.envs.encounter import EncounterRun, case_keys, check_action, draw_case, spaces
from asvsim.sim.core import VesselSlot, WorldCore
from asvsim.vessels import get_vessel


def _one_vessel(keys: Sequence[str], own_vessel: str | None) -> str:
    """The own vessel every case sails with (ValueError when the cases need several)."""
    if own_vessel is not None:
        get_vessel(own_vessel)  # names the known types when unknown
        return own_vessel
    names = sorted({get_case(k).own.vessel or "mariner" for k in keys})
    if len(names) != 1:
        raise ValueError(f"own_vessel: the vector env sails every case with one vessel; the suites' cases use "
                         f"{', '.join(names)}; pass own_vessel= one of them")  # fmt: skip
    return names[0]


class EncounterVectorEnv(VectorEnv):
    """N encounter environments as one batch (see the module docstring).

    Args:
        num_envs: N. suites, own_vessel, target_behaviour, ignore_share: as `EncounterEnv`.
        render_mode: only None.
    """

    single_observation_space: gym.spaces.Box
    single_action_space: gym.spaces.Box

    metadata: dict[str, Any] = {"render_modes": [], "autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, num_envs: int = 8, suites: tuple[str, ...] = ("trafficgen", "imazu"),
                 own_vessel: str | None = None, target_behaviour: str | None = None, ignore_share: float = 0.0,
                 render_mode: str | None = None) -> None:  # fmt: skip
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs: must be an integer >= 1, got {num_envs!r}")
        if render_mode is not None:
            raise ValueError(f"render_mode: only None is supported, got {render_mode!r}")
        self.keys = case_keys(suites)
        self.own_vessel = own_vessel
        self.vessel = _one_vessel(self.keys, own_vessel)
        self.target_behaviour = target_behaviour
        self.ignore_share = ignore_share
        self.num_envs = num_envs
        self.render_mode = None
        self.single_observation_space, self.single_action_space = spaces()
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.params = ColregParams()
        p = get_vessel(self.vessel)
        self.cfg = EncounterRunConfig.for_length(float(p.length_m))
        dt = self.cfg.physics_dt_s
        self._dyn = VesselDynamics(p, mode="paper")
        self._slot = VesselSlot(OWN, self._dyn, max(1.5, 0.2 * float(p.length_m)))
        gains = default_gains(p, "paper")
        self._gains, self._layout = gains, SteeringLayout.of(p, "paper", gains)
        self._steps = max(1, int(round(self.cfg.control_period_s / dt)))
        self._control_dt = self._steps * dt
        self._core = WorldCore(num_envs, [OWN], physics_dt=dt, mode="paper", collision_response="none")
        self._core.set_guided_control_period(self._control_dt)  # as `encounters.harness.build_simulator`
        self._core.set_max_chunk(self._control_dt)
        self._rngs = [seeding.np_random(None)[0] for _ in range(num_envs)]
        self._runs: list[EncounterRun | None] = [None] * num_envs
        self._has_reset = False

    # ------------------------------------------------------------------ episodes
    def _start(self, i: int, opts: dict[str, Any]) -> None:
        """A new episode in world i: drawn as `EncounterEnv.reset` draws it, its ships moved into world i."""
        key, pert = draw_case(self._rngs[i], self.keys, opts)
        run = EncounterRun(key, pert, self.own_vessel, self.target_behaviour, self.ignore_share, self.params)
        ep = run.episode
        if ep.vessel != self.vessel or ep.cfg != self.cfg:
            raise ValueError(f"case {key}: sails {ep.vessel}, the batch {self.vessel}")
        src = ep.sim.core  # the harness built the world (B = 1): take its scene, own-ship state and targets
        core = self._core
        S, K = self._dyn.state_size, self._dyn.n_thrusters
        core.set_world(i, src.worlds[0])  # type: ignore[arg-type]
        core.set_vessel(i, 0, self._slot)
        core.reset_world(i, src.x[0:1, 0:3])
        core.x[i, :S] = src.x[0, :S]
        core.thrust[i, :K] = src.thrust[0, :K]
        core.angle[i, :K] = src.angle[0, :K]
        core.set_disturbances(i, src.dist[0])
        core.npc_dist[i] = src.npc_dist[0]
        core.npc[i] = {}
        core.set_traffic(i, src.traffic[0])
        core.forget_broad_phase([i])
        ep.core, ep.world = core, i
        self._runs[i] = run

    @staticmethod
    def _per_env(opts: dict[str, Any], i: int) -> dict[str, Any]:
        """Env i's reset options: a list value gives one per env, a scalar the same to all."""
        return {k: (v[i] if isinstance(v, (list, tuple)) else v) for k, v in opts.items()}

    def reset(self, *, seed: int | Sequence[int] | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:  # fmt: skip
        """Reset every environment; `seed` (int: sub-env i gets seed + i, or one per env).

        `options`: "case" / "case_seed" as `EncounterEnv.reset`, one value for all or a list (one per env).
        """
        if seed is not None:
            seeds = [seed + i for i in range(self.num_envs)] if isinstance(seed, (int, np.integer)) else list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed: need {self.num_envs} seeds, got {len(seeds)}")
            self._rngs = [seeding.np_random(int(s))[0] for s in seeds]
        opts = options or {}
        for k, v in opts.items():
            if isinstance(v, (list, tuple)) and len(v) != self.num_envs:
                raise ValueError(f"options[{k!r}]: need one value per environment ({self.num_envs}), got {len(v)}")
        for i in range(self.num_envs):
            self._start(i, self._per_env(opts, i))
        self._has_reset = True
        runs = self._all()
        obs = np.stack([r.observation() for r in runs])
        return obs, {"case": np.array([r.key for r in runs], dtype=object), "_case": np.ones(self.num_envs, bool)}

    def _all(self) -> list[EncounterRun]:
        if not self._has_reset or any(r is None for r in self._runs):
            raise RuntimeError("call reset() before step()")
        return self._runs  # type: ignore[return-value]

    # ------------------------------------------------------------------ step
    def _sail(self, courses: np.ndarray, speeds: np.ndarray, plan_every: int) -> None:
        """Hold every env's course and speed for up to plan_every control periods (ended episodes drop out)."""
        runs = self._all()
        core = self._core
        S, K = self._dyn.state_size, self._dyn.n_thrusters
        for _ in range(plan_every):
            rows = np.array([i for i, r in enumerate(runs) if not r.episode.done], np.int64)
            if len(rows) == 0:
                return
            memory = np.vstack([runs[i].episode.memory for i in rows])
            thrust, angle, memory = autopilot_commands(self._layout, self._gains, core.x[rows, :S], courses[rows],
                                                       speeds[rows], memory, self._control_dt)  # fmt: skip
            thrust, angle = self._dyn.validate_controls(thrust, angle, len(rows))
            core.thrust[rows, :K] = thrust
            core.angle[rows, :K] = angle
            core.step(self._steps)
            for j, i in enumerate(rows.tolist()):
                ep = runs[i].episode
                ep.memory = memory[j : j + 1]
                ep.after_control()

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """Step all environments; finished ones are reset in the same call (see the module docstring)."""
        runs = self._all()
        n = self.num_envs
        a_all = np.asarray(actions, dtype=float)
        if a_all.shape != (n, 2):
            raise ValueError(f"actions: must be ({n}, 2) finite numbers in [-1, 1], got shape {a_all.shape}")
        acts = [check_action(a_all[i]) for i in range(n)]
        cmds = [r.command(a) for r, a in zip(runs, acts, strict=True)]
        plans = {r.plan_every for r in runs}
        if len(plans) != 1:
            raise RuntimeError(f"the batch's episodes have different plan periods: {sorted(plans)}")
        self._sail(np.array([c[0] for c in cmds]), np.array([c[1] for c in cmds]), plans.pop())
        reward = np.zeros(n)
        terminated = np.zeros(n, bool)
        truncated = np.zeros(n, bool)
        infos: list[dict[str, Any]] = []
        for i, (run, a, c) in enumerate(zip(runs, acts, cmds, strict=True)):
            reward[i], terminated[i], truncated[i], inf = run.outcome(a, c[2])
            infos.append(inf)
        obs = np.stack([r.observation() for r in runs])
        info: dict[str, Any] = {
            "case": np.array([inf["case"] for inf in infos], dtype=object), "_case": np.ones(n, bool),
            "colreg": np.array([inf["colreg"] for inf in infos], dtype=object), "_colreg": np.ones(n, bool),
        }  # fmt: skip
        done = terminated | truncated
        if np.any(done):
            final_obs = np.empty(n, dtype=object)
            final_info = np.empty(n, dtype=object)
            for i in np.flatnonzero(done).tolist():
                final_obs[i] = obs[i].copy()
                final_info[i] = infos[i]
                self._start(i, {})
                obs[i] = self._runs[i].observation()  # type: ignore[union-attr]
            info.update(final_obs=final_obs, _final_obs=done.copy(), final_info=final_info, _final_info=done.copy())
        return obs, reward, terminated, truncated, info

    def close_extras(self, **kwargs: Any) -> None:
        """Nothing to release."""

    # ------------------------------------------------------------------ inspection
    @property
    def core(self) -> WorldCore:
        """The world core with the N worlds (for tests and tools)."""
        return self._core

    def run(self, i: int) -> EncounterRun:
        """Sub-environment i's episode (for tests and tools)."""
        return self._all()[i]


def make_encounter_vector_env(num_envs: int = 8, **kwargs: Any) -> gym.vector.VectorEnv:
    """Factory used as the `vector_entry_point` of `asvsim/Encounter-v0`."""
    return EncounterVectorEnv(num_envs=num_envs, **kwargs)
