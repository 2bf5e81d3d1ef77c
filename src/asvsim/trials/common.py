"""Shared pieces of the manoeuvring trials: a fixed-step run loop and the helm-order mapping.

Helm order convention (`rudder_deg`, the `--rudder` flag): positive = a turn to starboard
(r > 0), as MSS's `ui`. It is realised per vessel as
- Mariner: delta_c = -rudder (MSS: delta_c = -ui), i.e. angle a = 0.5 - rudder / 80 deg;
- steerable thrusters: theta = -rudder on units aft of the CG, +rudder on units forward of it;
- fixed thrusters only (Qiuxin): differential thrust, the inner-side unit at 1 - |rudder|/90 deg.
In `asvsim` mode the same commands are sent and the original's quirks decide the turn (Qiuxin's
flipped yaw arm turns it the other way).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from asvsim.dynamics import CALM, Disturbances, PhysicsMode, VesselDynamics
from asvsim.dynamics.limits import check_duration, check_finite_state, check_range
from asvsim.dynamics.params import VesselParams
from asvsim.vessels import get_vessel
from asvsim.viz.progress import progress_bar


def default_dt(params: VesselParams) -> float:
    """Default physics step of the trials, s: 0.1 for the Mariner (as MSS), 0.02 otherwise."""
    return 0.1 if params.model == "mariner" else 0.02


@dataclass
class Track:
    """A recorded run: time (T,), s; eta (T, 3) world NED; nu (T, 3) body frame; speed (T,) m/s."""

    t: np.ndarray
    eta: np.ndarray
    nu: np.ndarray
    speed: np.ndarray


def make_dynamics(vessel: str, mode: PhysicsMode, integrator: str = "rk4") -> VesselDynamics:
    """VesselDynamics for a registered vessel name."""
    return VesselDynamics(get_vessel(vessel), mode=mode, integrator=integrator)


#: Shortest trial step, s (a smaller one only burns time: 1e-9 s would never finish).
MIN_TRIAL_DT_S = 1.0e-4
#: Most physics steps one trial may take (about 15 min of one core).
MAX_TRIAL_STEPS = 1.0e8
#: Most points a trial track keeps: longer runs record less often (memory stays bounded).
MAX_TRACK_POINTS = 100_000


def check_dt(dt: float) -> float:
    """Validate the --dt flag: a step in [1e-4, 1] s."""
    return check_range("dt", dt, MIN_TRIAL_DT_S, 1.0, "s")


def speed_over_water(dyn: VesselDynamics, x: np.ndarray) -> np.ndarray:
    """Speed through the water U = sqrt(u^2 + v^2) (Mariner: U0 + u perturbation), m/s."""
    return np.hypot(dyn.speed_through_water(x), x[:, 4])


def helm_commands(params: VesselParams, rudder_deg: float, thrust: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Normalised (thrust (K,), angle (K,)) that realise a helm order (see the module docstring)."""
    K = params.n_thrusters
    s = np.full(K, float(thrust))
    a = np.full(K, 0.5)
    if params.model == "mariner":
        limit = math.degrees(params.thrusters[0].max_angle_rad)
        if abs(rudder_deg) > limit:
            raise ValueError(f"rudder must be within +-{limit:g} deg for {params.display_name}, got {rudder_deg}")
        a[0] = 0.5 - rudder_deg / (2.0 * limit)
        return s, a
    steerable = [k for k, t in enumerate(params.thrusters) if t.max_angle_rad > 0]
    if steerable:
        limit = min(math.degrees(params.thrusters[k].max_angle_rad) for k in steerable)
        if abs(rudder_deg) > limit:
            raise ValueError(f"rudder must be within +-{limit:g} deg for {params.display_name}, got {rudder_deg}")
        for k in steerable:
            t = params.thrusters[k]
            theta = math.radians(rudder_deg) * (-1.0 if t.x_m < 0 else 1.0)
            a[k] = 0.5 + theta / (2.0 * t.max_angle_rad)
        return s, a
    if abs(rudder_deg) > 90:
        raise ValueError(f"rudder must be within +-90 deg for {params.display_name} (differential thrust), "
                         f"got {rudder_deg}")
    for k, t in enumerate(params.thrusters):
        inner = (t.y_m > 0 and rudder_deg > 0) or (t.y_m < 0 and rudder_deg < 0)
        if inner:
            s[k] = thrust * (1.0 - abs(rudder_deg) / 90.0)
    return s, a


def service_state(dyn: VesselDynamics) -> np.ndarray:
    """State (1, S) at service speed on heading 0: full thrust, straight, filters settled."""
    p = dyn.params
    if p.model == "mariner":
        return dyn.initial_state(1)
    thrust = np.ones(p.n_thrusters)
    x = dyn.initial_state(1, nu_b=np.array([p.design_speed_mps, 0.0, 0.0]), thrust=thrust)
    # settle to the exact steady state of this mode (cheap: a few hundred seconds of one vessel)
    x = dyn.step(x, thrust[None], np.full((1, p.n_thrusters), 0.5), CALM, dt=0.05, nsteps=4000)
    x[:, 0:3] = 0.0
    return x


def run(dyn: VesselDynamics, x0: np.ndarray, duration_s: float, dt: float, commands, env: Disturbances = CALM,
        record_every_s: float = 0.5) -> tuple[np.ndarray, Track]:
    """Integrate from x0 for `duration_s`; returns the final state and the track.

    `commands(t) -> (thrust (K,), angle (K,))` is read at each recording interval (so command changes
    take effect on that grid).
    """
    check_duration(duration_s)
    if duration_s / dt > MAX_TRIAL_STEPS:
        raise ValueError(
            f"duration / dt = {duration_s / dt:.3g} steps exceeds {MAX_TRIAL_STEPS:.0e}; "
            "use a longer dt or a shorter run"
        )
    record_every_s = max(record_every_s, duration_s / MAX_TRACK_POINTS)
    n_rec = max(1, int(round(record_every_s / dt)))
    rec_dt = n_rec * dt
    n_chunks = int(math.ceil(duration_s / rec_dt - 1e-9))
    x = x0.copy()
    t = 0.0
    ts, etas, nus, speeds = [0.0], [x[0, :3].copy()], [x[0, 3:6].copy()], [speed_over_water(dyn, x)[0]]
    with progress_bar(duration_s, desc=f"trial {dyn.params.name}", unit="sim-s") as bar:
        for _ in range(n_chunks):
            thrust, angle = commands(t, x)
            x = dyn.step(x, np.asarray(thrust)[None], np.asarray(angle)[None], env, dt=dt, t=t, nsteps=n_rec)
            t += rec_dt
            check_finite_state(x, t, dyn.params.display_name)
            ts.append(t)
            etas.append(x[0, :3].copy())
            nus.append(x[0, 3:6].copy())
            speeds.append(speed_over_water(dyn, x)[0])
            bar.update(rec_dt)
    return x, Track(np.array(ts), np.array(etas), np.array(nus), np.array(speeds))
