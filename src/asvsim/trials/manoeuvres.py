"""Standard manoeuvring trials (IMO MSC.137(76) terms) on the asvsim dynamics.

- `speed_trial`: all thrusters at s, angles straight, from rest: steady speed, t63, t95.
- `turning_circle`: MSS turncircle / ExTurnCircle protocol: heading 0 at service speed, helm order
  executed at t = 100 s (from round(t) >= 100, as MSS), 700 s in all; at a 90 deg heading change the
  advance (along the initial heading, from the execute position, IMO) and the transfer (across it,
  from the starting track, as MSS), tactical diameter (across, from the starting track) at 180 deg,
  steady radius U/|r| at the end.
- `zigzag`: helm +a until the heading has changed by +a, then -a until -a, and so on; the first and
  second overshoot angles and the period (time between the first and third helm reversals).
- `free_run`: fixed normalised commands from rest at the origin heading north.
"""

from __future__ import annotations

import math

import numpy as np

from asvsim.dynamics import CALM, Disturbances, PhysicsMode, wrap_angle

from .common import Track, check_dt, default_dt, helm_commands, make_dynamics, run, service_state


def _unwrapped_heading(track: Track) -> np.ndarray:
    return np.unwrap(track.eta[:, 2])


def speed_trial(vessel: str, thrust: float = 1.0, mode: PhysicsMode = "paper", dt: float | None = None,
                duration_s: float | None = None) -> tuple[dict, Track]:
    """Acceleration from rest (Mariner: from service speed) with all thrusters at `thrust`."""
    dyn = make_dynamics(vessel, mode)
    p = dyn.params
    dt = check_dt(default_dt(p) if dt is None else dt)
    K = p.n_thrusters
    s = np.full(K, float(thrust))
    dyn.validate_controls(s, np.full(K, 0.5))
    x0 = dyn.initial_state(1)
    slowest = max(max(t.tau_thrust_s for t in p.thrusters), 1.0)
    duration = duration_s or (1500.0 if p.model == "mariner" else max(300.0, 60 * slowest))
    _, track = run(dyn, x0, duration, dt, lambda t, x: (s, np.full(K, 0.5)), record_every_s=max(dt, 0.1))
    u = track.speed
    steady = float(u[-1])
    u0 = float(u[0])

    def crossing(frac: float) -> float:
        target = u0 + frac * (steady - u0)
        above = (u - target) * np.sign(steady - u0 or 1.0) >= 0
        idx = int(np.argmax(above))
        if idx == 0:
            return 0.0
        t0, t1, v0, v1 = track.t[idx - 1], track.t[idx], u[idx - 1], u[idx]
        return float(t0 + (target - v0) * (t1 - t0) / (v1 - v0))

    return {"steady_speed_mps": steady, "t63_s": crossing(0.63), "t95_s": crossing(0.95)}, track


def turning_circle(vessel: str, rudder_deg: float, mode: PhysicsMode = "paper", dt: float | None = None,
                   depth_m: float = math.inf, execute_s: float = 100.0,
                   duration_s: float = 700.0) -> tuple[dict, Track]:
    """The MSS turning-circle protocol; rudder_deg > 0 turns to starboard (see `common`)."""
    dyn = make_dynamics(vessel, mode)
    p = dyn.params
    dt = check_dt(default_dt(p) if dt is None else dt)
    env = Disturbances(depth=depth_m)
    if math.isfinite(depth_m):
        from asvsim.dynamics import shallow_water_factor

        shallow_water_factor(p.draft_m, depth_m, p.block_coefficient, p.beam_m)  # raises outside validity
    straight = helm_commands(p, 0.0)
    helm = helm_commands(p, rudder_deg)
    x0 = service_state(dyn)
    _, track = run(dyn, x0, duration_s, dt, lambda t, x: helm if round(t) >= execute_s else straight, env,
                   record_every_s=dt)
    psi = _unwrapped_heading(track)
    dpsi = np.abs(psi - psi[0])
    result = {
        "advance_m": math.nan, "transfer_m": math.nan, "tactical_diameter_m": math.nan,
        "steady_radius_m": float(track.speed[-1] / max(abs(track.nu[-1, 2]), 1e-12)),
        "final_speed_mps": float(track.speed[-1]), "final_yaw_rate_dps": float(math.degrees(track.nu[-1, 2])),
    }
    i90 = np.argmax(dpsi >= math.pi / 2)
    if dpsi[i90] >= math.pi / 2:
        i_exec = int(np.argmax(track.t >= execute_s - 0.5))
        result["advance_m"] = float(track.eta[i90, 0] - track.eta[i_exec, 0])
        result["transfer_m"] = float(abs(track.eta[i90, 1] - track.eta[0, 1]))
    i180 = np.argmax(dpsi >= math.pi)
    if dpsi[i180] >= math.pi:
        result["tactical_diameter_m"] = float(abs(track.eta[i180, 1] - track.eta[0, 1]))
    return result, track


def zigzag(vessel: str, angle_deg: float = 10.0, mode: PhysicsMode = "paper", dt: float | None = None,
           max_duration_s: float | None = None) -> tuple[dict, Track]:
    """Zig-zag angle/angle test from service speed; raises if it does not complete in time."""
    if not (0 < angle_deg <= 90):
        raise ValueError(f"angle must be in (0, 90] deg, got {angle_deg!r}")
    dyn = make_dynamics(vessel, mode)
    p = dyn.params
    dt = check_dt(default_dt(p) if dt is None else dt)
    a = math.radians(angle_deg)
    sign = [1.0]  # current helm side (+1 starboard first), mutated by `commands`
    rev: list[float] = []  # times of the helm reversals, s
    helms = {1.0: helm_commands(p, angle_deg), -1.0: helm_commands(p, -angle_deg)}

    def commands(t: float, x: np.ndarray):
        psi = float(wrap_angle(x[0, 2]))
        if sign[0] > 0 and psi >= a:
            sign[0] = -1.0
            rev.append(t)
        elif sign[0] < 0 and psi <= -a:
            sign[0] = 1.0
            rev.append(t)
        return helms[sign[0]]

    duration = max_duration_s or (3000.0 if p.model == "mariner" else 600.0)
    _, track = run(dyn, service_state(dyn), duration, dt, commands, record_every_s=dt)
    if len(rev) < 3:
        raise ValueError(f"zig-zag {angle_deg:g}/{angle_deg:g} did not complete 3 helm reversals in "
                         f"{duration:g} s for {p.display_name} ({mode} mode)")
    psi = _unwrapped_heading(track)
    t = track.t
    first = psi[(t >= rev[0]) & (t <= rev[1])]
    second = psi[(t >= rev[1]) & (t <= rev[2])]
    return {
        "first_overshoot_deg": float(math.degrees(first.max() - a)),
        "second_overshoot_deg": float(math.degrees(-a - second.min())),
        "period_s": float(rev[2] - rev[0]),
    }, track


def free_run(vessel: str, thrusts: list[float], angles: list[float], duration_s: float,
             mode: PhysicsMode = "paper", dt: float | None = None, env: Disturbances = CALM) -> tuple[dict, Track]:
    """Fixed normalised commands from rest at the origin heading north (Mariner: at service speed)."""
    dyn = make_dynamics(vessel, mode)
    dt = check_dt(default_dt(dyn.params) if dt is None else dt)
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise ValueError(f"duration must be > 0 s, got {duration_s!r}")
    s, a = dyn.validate_controls(thrusts, angles)
    x, track = run(dyn, dyn.initial_state(1), duration_s, dt, lambda t, x: (s[0], a[0]), env,
                   record_every_s=max(dt, 0.1))
    return {
        "x_m": float(x[0, 0]), "y_m": float(x[0, 1]), "psi_deg": float(math.degrees(wrap_angle(x[0, 2]))),
        "u_mps": float(dyn.speed_through_water(x)[0]), "v_mps": float(x[0, 4]), "r_dps": float(math.degrees(x[0, 5])),
    }, track
