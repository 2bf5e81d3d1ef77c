"""Course-and-speed autopilot: a desired heading and speed to normalised thruster commands, batched.

For N vessels of one type (one `VesselParams` in one physics mode), `autopilot_commands` turns a
desired course chi_d (rad, world NED, clockwise from north) and speed U_d (m/s) into the normalised
commands of `VesselDynamics.step` (thrust s in [low, 1], angle a in [0, 1], 0.5 straight). It is a
pure function: the controller memory (the two integrators) goes in and comes out as an (N, 2) array.

Heading loop (PID with yaw-rate feedback; the heading is steered to the course, so in a turn the
course differs from the heading by the sideslip):

    e = wrap(chi_d - psi),   I_psi <- clamp(I_psi + e dt, +-integral_limit)
                             (frozen while steer saturates or |e| >= integral_band_rad: no wind-up in turns)
    steer = clip(k_p e + k_i I_psi - k_d r, -1, 1)                           (steer > 0: to starboard)

Speed loop (feed-forward from the model's own steady-state speed curve plus PI on surge speed u,
through the water for the Mariner, U0 + u):

    s0 = s_ff(U_d) + k_u (U_d - u) + k_iu I_u,   I_u <- clamp(I_u + (U_d - u) dt, +-speed_integral_limit)

`s_ff` solves the steady surge balance at v = r = 0: for Fossen vessels the thrust that balances
the damping, d11(U) U = s sum_k F_max,k cos(theta_k) (theta_k the commanded steering angles); for the
Mariner the propulsion model of `asvsim.dynamics.mariner`, R0 (s|s| - 1) + X'(u') q = 0.

Allocation of steer by the thruster layout (`SteeringLayout.of`):
    rudder        (Mariner): rudder angle delta_c = -steer max_steer_rad (a > 0.5 is a port turn);
                  in `asvsim` mode delta = a - 0.5 rad, applied as such.
    angle         (thrusters with max_angle_rad > 0 off the yaw axis: MilliAmpere's two azimuths,
                  CyberShip II's rudder-propeller): theta_k = sign(x_k) steer min(max_steer_rad,
                  max_angle_k); the fore and aft azimuths turn opposite ways, a pure yaw moment.
                  With steering units both fore and aft, a common angle -k_v v (clipped to
                  max_steer_rad) adds a side force against the sway velocity v (the MilliAmpere's
                  weak sway damping otherwise lets it slip sideways by up to 1 m/s in turns).
    differential  (fixed thrusters beside the centre line: Qiuxin No.5): s_k = s0 + sign_k steer
                  diff_thrust, sign_k from the yaw arm of the physics mode (paper: -sign(y_k); the
                  original code's mirrored arm in `asvsim` mode: +sign(y_k)).

Gains per vessel type are `AUTOPILOT_GAINS` (registry names); `default_gains` returns the entry of
a vessel or, for a vessel added to the registry without one, gains placed on a first-order Nomoto
model identified on the vessel itself (`nomoto_gains`). The table was tuned on a 30 deg course step
at 0.8 U0 (paper mode, physics 0.05 s, control 0.1 s): a grid over k_p and k_d around the Nomoto
placement, taking the fastest settling with an overshoot of at most about 5 %. CyberShip II (with
ASVSim's coefficients) is directionally unstable, so its Nomoto placement fails and it needs a large
k_d; the Mariner's constant Y0, N0 terms need k_i (otherwise a 1.6 deg steady error); the small
vessels get a small k_i against steady loads. Measured settling to +-1.5 deg / overshoot: Mariner
104 s / 5.0 %, MilliAmpere 5.9 s / 2.1 %, Qiuxin 8.4 s / 1.1 %, CyberShip II 9.6 s / 2.1 %
(tests/dynamics/test_autopilot.py holds the bounds).

Units SI; frames world NED (psi) and body (u, r).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ._jit import njit
from .mariner import MAX_RUDDER_RAD, RHO_WATER
from .model import CALM, PhysicsMode, VesselDynamics, mariner_service_resistance
from .params import VesselParams

__all__ = [
    "AUTOPILOT_GAINS", "AutopilotGains", "SteeringLayout", "autopilot_commands", "default_gains",
    "nomoto_gains", "nomoto_identify", "steady_propulsion",
]

SteeringKind = Literal["rudder", "angle", "differential"]


@dataclass(frozen=True, kw_only=True)
class AutopilotGains:
    """Gains of one vessel type's autopilot (validated on construction).

    Attributes:
        k_p: steer per rad of heading error, 1/rad.
        k_d: steer per rad/s of yaw rate, s/rad.
        k_i: steer per rad s of integrated heading error, 1/(rad s).
        integral_limit: clamp of the heading-error integral, rad s.
        integral_band_rad: the heading-error integral grows only while |e| is below this, rad.
        k_u: propulsion per m/s of speed error, s/m.
        k_iu: propulsion per m of integrated speed error, 1/m.
        speed_integral_limit: clamp of the speed-error integral, m.
        max_steer_rad: steering angle at steer = 1 (rudder or thruster angle), rad.
        diff_thrust: thrust difference at steer = 1 for differential steering (normalised).
        k_v: common thruster angle per m/s of sway velocity (fore and aft azimuths), rad s/m.
    """

    k_p: float
    k_d: float
    k_i: float = 0.0
    integral_limit: float = 1.0
    integral_band_rad: float = math.radians(5.0)
    k_u: float = 0.5
    k_iu: float = 0.05
    speed_integral_limit: float = 5.0
    max_steer_rad: float = math.radians(35.0)
    diff_thrust: float = 0.5
    k_v: float = 0.0

    def __post_init__(self) -> None:
        for name in ("k_p", "k_d", "k_i", "integral_limit", "integral_band_rad", "k_u", "k_iu",
                     "speed_integral_limit", "diff_thrust", "k_v"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise ValueError(f"autopilot {name}: must be a finite number >= 0, got {v!r}")
        v = self.max_steer_rad
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (0 < v <= math.pi / 2):
            raise ValueError(f"autopilot max_steer_rad: must be in (0, pi/2] rad, got {v!r}")


#: Gains per registry vessel (see `default_gains` and the module docstring for how they were chosen).
AUTOPILOT_GAINS: dict[str, AutopilotGains] = {
    "mariner": AutopilotGains(k_p=6.0, k_d=200.0, k_i=0.02, integral_limit=10.0, k_u=0.3, k_iu=0.002,
                              speed_integral_limit=50.0, max_steer_rad=math.radians(20.0)),
    "milliampere": AutopilotGains(k_p=2.0, k_d=5.0, k_i=0.1, max_steer_rad=math.radians(35.0), k_v=1.0),
    "qiuxin": AutopilotGains(k_p=3.0, k_d=1.0, k_i=0.1, diff_thrust=0.4),
    "cybership2": AutopilotGains(k_p=3.0, k_d=16.0, k_i=0.1, max_steer_rad=math.radians(30.0)),
}


@dataclass(frozen=True, eq=False)
class SteeringLayout:
    """How one vessel type in one physics mode steers and propels (constants of the allocation).

    Attributes:
        params: the vessel. mode: the physics mode.
        kind: "rudder", "angle" or "differential" (module docstring).
        sign: (K,) yaw sign per thruster (angle: sign(x_k); differential: the arm's sign; rudder: 1).
        steer_max: (K,) largest steering angle per thruster at steer = 1, rad (0: not steering).
        max_angle: (K,) the thrusters' max_angle_rad (angle normalisation), rad.
        low: (K,) lowest normalised thrust per thruster in this mode.
        sway_control: steering units both fore and aft (a side force without a yaw moment).
    """

    params: VesselParams
    mode: PhysicsMode
    kind: SteeringKind
    sign: np.ndarray
    steer_max: np.ndarray
    max_angle: np.ndarray
    low: np.ndarray
    sway_control: bool = False

    @classmethod
    def of(cls, params: VesselParams, mode: PhysicsMode, gains: AutopilotGains) -> SteeringLayout:
        """The layout of `params` in `mode`; ValueError when the vessel has no way to steer."""
        th = params.thrusters
        K = len(th)
        original = mode == "asvsim"
        low = np.array([-1.0 if (t.reversible and not original) else 0.0 for t in th])
        max_angle = np.array([t.max_angle_rad for t in th], float)
        if params.model == "mariner":
            steer = min(gains.max_steer_rad, MAX_RUDDER_RAD)
            return cls(params, mode, "rudder", np.ones(K), np.full(K, steer), max_angle, low)
        sign = np.zeros(K)
        steer_max = np.zeros(K)
        for k, t in enumerate(th):
            if t.max_angle_rad > 0 and t.x_m != 0:
                sign[k] = math.copysign(1.0, t.x_m)
                steer_max[k] = min(gains.max_steer_rad, t.max_angle_rad)
        if np.any(steer_max > 0):
            both = bool(np.any((steer_max > 0) & (sign > 0)) and np.any((steer_max > 0) & (sign < 0)))
            return cls(params, mode, "angle", sign, steer_max, max_angle, low, both)
        for k, t in enumerate(th):
            if t.y_m != 0:
                sign[k] = math.copysign(1.0, t.y_m) * (1.0 if original else -1.0)
        if np.any(sign > 0) and np.any(sign < 0):
            return cls(params, mode, "differential", sign, steer_max, max_angle, low)
        raise ValueError(f"autopilot: {params.display_name} has no steering thruster (an angle off the yaw axis "
                         "or fixed thrusters on both sides)")


def steady_propulsion(layout: SteeringLayout, speed_mps: np.ndarray, theta_rad: np.ndarray | None = None) -> np.ndarray:
    """Normalised propulsion s (N,) that holds surge speed `speed_mps` (N,) steady at v = r = 0.

    theta_rad: (N, K) steering angles of the thrusters (their thrust along the hull is F cos theta);
    None for straight. The result may lie outside the thrust range (the caller clips).
    """
    p = layout.params
    U = np.asarray(speed_mps, float)
    if p.model == "mariner":
        L, U0 = p.length_m, p.design_speed_mps
        c = p.mariner
        Ud = np.maximum(U, 0.1 * U0)
        up = (Ud - U0) / Ud
        X = c["X_u"] * up + c["X_uu"] * up * up + c["X_uuu"] * up**3
        q = 0.5 * RHO_WATER * L * L * Ud * Ud
        s2 = 1.0 - X * q / mariner_service_resistance(p)
        return np.sign(s2) * np.sqrt(np.abs(s2))
    d = p.damping
    force = (-d["X_u"] - d["X_uu"] * np.abs(U) - d["X_uuu"] * U * U) * U
    fmax = np.array([t.max_thrust_n for t in p.thrusters], float)
    if theta_rad is None:
        along = np.full(U.shape, fmax.sum())
    else:
        along = np.maximum((fmax * np.cos(theta_rad)).sum(axis=-1), 0.2 * fmax.sum())
    return force / along


def autopilot_commands(
    layout: SteeringLayout,
    gains: AutopilotGains,
    x: np.ndarray,
    course_rad: np.ndarray,
    speed_mps: np.ndarray,
    memory: np.ndarray,
    dt: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Commands for N vessels of one type towards desired courses and speeds.

    Args:
        layout: the vessel type's `SteeringLayout`. gains: its `AutopilotGains`.
        x: (N, S) vessel states (`VesselDynamics` layout).
        course_rad: (N,) desired course, rad, world NED. speed_mps: (N,) desired speed, m/s (>= 0).
        memory: (N, 2) controller memory [I_psi (rad s), I_u (m)]; zeros for a fresh controller.
        dt: control period, s (the commands are held that long).

    Returns:
        thrust (N, K), angle (N, K) normalised commands in range, and the new memory (N, 2).

    The loops of the module docstring run in one compiled pass over the N vessels (`_commands`); a
    call costs a few microseconds, so the world core can steer every guided ship each control period.
    """
    consts = _kernel_constants(layout, gains)
    n = len(x)
    x = np.ascontiguousarray(x, dtype=float)
    mem = np.ascontiguousarray(memory, dtype=float)
    return _commands(x, _per_vessel(course_rad, n), _per_vessel(speed_mps, n), mem, float(dt), *consts)


def _per_vessel(value: np.ndarray | float, n: int) -> np.ndarray:
    """`value` as a contiguous (n,) float array (a scalar or a length-1 array broadcast)."""
    a = np.asarray(value, float)
    if a.shape == (n,) and a.flags.c_contiguous:
        return a
    return np.ascontiguousarray(np.broadcast_to(a, (n,)))


_KIND_CODE = {"rudder": 0, "angle": 1, "differential": 2}


def _kernel_constants(layout: SteeringLayout, gains: AutopilotGains) -> tuple:
    """The scalars and (K,) arrays `_commands` reads, computed once per (layout, gains) pair."""
    key = id(gains)
    cached = layout.__dict__.get("_consts")
    if cached is not None and cached[0] == key:
        return cached[1]
    p = layout.params
    mariner = p.model == "mariner"
    if mariner:
        c = p.mariner
        r0 = mariner_service_resistance(p)
        prop = np.array([p.length_m, p.design_speed_mps, c["X_u"], c["X_uu"], c["X_uuu"], r0])
    else:
        d = p.damping
        prop = np.array([0.0, 0.0, d["X_u"], d["X_uu"], d["X_uuu"], 0.0])
    fmax = np.array([t.max_thrust_n for t in p.thrusters], float)
    g = np.array([gains.k_p, gains.k_i, gains.k_d, gains.integral_limit, gains.integral_band_rad, gains.k_v,
                  gains.k_u, gains.k_iu, gains.speed_integral_limit, gains.diff_thrust])  # fmt: skip
    consts = (g, _KIND_CODE[layout.kind], layout.sign.astype(float), layout.steer_max.astype(float),
              layout.max_angle.astype(float), layout.low.astype(float), bool(layout.sway_control),
              layout.mode == "asvsim", mariner, prop, fmax, MAX_RUDDER_RAD, RHO_WATER)  # fmt: skip
    object.__setattr__(layout, "_consts", (key, consts))
    return consts


@njit
def _commands(x, chi_d, U_d, memory, dt, g, kind, sign, steer_max, max_angle, low, sway_control, original,
              mariner, prop, fmax, max_rudder, rho):  # noqa: ANN001, ANN202 - compiled kernel  # pragma: no cover
    n = x.shape[0]
    K = sign.shape[0]
    k_p, k_i, k_d, i_lim, band, k_v, k_u, k_iu, u_lim, diff = g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], g[8], g[9]
    thrust = np.empty((n, K))
    angle = np.full((n, K), 0.5)
    mem = np.empty((n, 2))
    low_max = low.max()
    lim_v = steer_max.max()
    f_sum = fmax.sum()
    theta = np.zeros(K)
    for i in range(n):
        psi, r = x[i, 2], x[i, 5]
        u = x[i, 3] + prop[1] if mariner else x[i, 3]
        e = np.remainder(chi_d[i] - psi + np.pi, 2 * np.pi) - np.pi
        i_psi, i_u = memory[i, 0], memory[i, 1]
        raw = k_p * e + k_i * i_psi - k_d * r
        steer = min(1.0, max(-1.0, raw))
        if raw == steer and abs(e) < band:
            i_psi = min(i_lim, max(-i_lim, i_psi + e * dt))
        if kind == 1:
            for k in range(K):
                theta[k] = sign[k] * steer_max[k] * steer
            if k_v > 0 and sway_control:
                common = min(lim_v, max(-lim_v, -k_v * x[i, 4]))
                for k in range(K):
                    theta[k] = min(steer_max[k], max(-steer_max[k], theta[k] + common))
        ud = U_d[i]
        if mariner:
            L, U0 = prop[0], prop[1]
            Ud = max(ud, 0.1 * U0)
            up = (Ud - U0) / Ud
            X = prop[2] * up + prop[3] * up * up + prop[4] * up**3
            s2 = 1.0 - X * (0.5 * rho * L * L * Ud * Ud) / prop[5]
            s_ff = np.sign(s2) * np.sqrt(abs(s2))
        else:
            force = (-prop[2] - prop[3] * abs(ud) - prop[4] * ud * ud) * ud
            along = f_sum
            if kind == 1:
                along = 0.0
                for k in range(K):
                    along += fmax[k] * np.cos(theta[k])
                along = max(along, 0.2 * f_sum)
            s_ff = force / along
        err_u = ud - u
        s0 = s_ff + k_u * err_u + k_iu * i_u
        s0c = min(1.0, max(low_max, s0))
        if s0 == s0c:
            i_u = min(u_lim, max(-u_lim, i_u + err_u * dt))
        for k in range(K):
            th = s0c
            if kind == 2:
                th += sign[k] * diff * steer
            thrust[i, k] = min(1.0, max(low[k], th))
        if kind == 0:
            delta = -steer * steer_max[0]
            a0 = 0.5 + (delta if original else delta / (2 * max_rudder))
            angle[i, 0] = min(1.0, max(0.0, a0))
        elif kind == 1:
            for k in range(K):
                if steer_max[k] > 0:
                    angle[i, k] = min(1.0, max(0.0, 0.5 + theta[k] / (2 * max_angle[k])))
        mem[i, 0] = i_psi
        mem[i, 1] = i_u
    return thrust, angle, mem


def _steer_angles(layout: SteeringLayout, steer: np.ndarray) -> np.ndarray | None:
    """(N, K) thruster angles theta (rad) of the "angle" layout for steer (N,); None otherwise."""
    if layout.kind != "angle":
        return None
    return layout.sign * layout.steer_max * steer[:, None]


def _allocate(layout: SteeringLayout, gains: AutopilotGains, steer: np.ndarray, s0: np.ndarray,
              theta: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """Normalised (thrust, angle) (N, K) for steer (N,) in [-1, 1] and propulsion s0 (N,)."""
    n, K = len(steer), len(layout.sign)
    angle = np.full((n, K), 0.5)
    if layout.kind == "rudder":
        delta = -steer * layout.steer_max[0]  # positive delta: a port turn
        angle[:, 0] = 0.5 + (delta if layout.mode == "asvsim" else delta / (2 * MAX_RUDDER_RAD))
    elif theta is not None:
        on = layout.steer_max > 0
        angle[:, on] = 0.5 + theta[:, on] / (2 * layout.max_angle[on])
    thrust = np.repeat(s0[:, None], K, axis=1)
    if layout.kind == "differential":
        thrust += layout.sign * gains.diff_thrust * steer[:, None]
    np.clip(thrust, layout.low, 1.0, out=thrust)
    np.clip(angle, 0.0, 1.0, out=angle)
    return thrust, angle


def default_gains(params: VesselParams, mode: PhysicsMode = "paper") -> AutopilotGains:
    """The gains of a vessel: its `AUTOPILOT_GAINS` entry, else `nomoto_gains`."""
    g = AUTOPILOT_GAINS.get(params.name)
    return g if g is not None else nomoto_gains(params, mode)


def nomoto_gains(params: VesselParams, mode: PhysicsMode = "paper", omega_n: float | None = None,
                 zeta: float = 1.0) -> AutopilotGains:
    """Gains placed on a first-order Nomoto model T r_dot + r = K steer identified on the vessel.

    The vessel runs straight at 0.8 of its design speed under a steer step of 0.2; K is the steady
    yaw rate per unit steer (rad/s) and T the time to 63 % of it (s). The closed loop
    T psi'' + (1 + K k_d) psi' + K k_p psi = K k_p chi_d gets natural frequency omega_n (default
    4 / (T + 4 L / U0): slower for long, slow-turning hulls) and damping zeta:
    k_p = omega_n^2 T / K, k_d = (2 zeta omega_n T - 1) / K (>= 0).
    """
    K, T = nomoto_identify(params, mode, AutopilotGains(k_p=0.0, k_d=0.0))
    U0 = params.design_speed_mps
    w = omega_n if omega_n is not None else 4.0 / (T + 4.0 * params.length_m / max(U0, 0.1))
    return AutopilotGains(k_p=w * w * T / K, k_d=max(0.0, (2 * zeta * w * T - 1) / K))


def nomoto_identify(params: VesselParams, mode: PhysicsMode, gains: AutopilotGains,
                    steer: float = 0.2) -> tuple[float, float]:
    """First-order Nomoto (K (rad/s per unit steer), T (s)) of a vessel at 0.8 of its design speed.

    Raises ValueError when the vessel does not turn under the steer step.
    """
    layout = SteeringLayout.of(params, mode, gains)
    dyn = VesselDynamics(params, mode=mode)
    U = 0.8 * params.design_speed_mps
    st = np.array([steer])
    theta = _steer_angles(layout, st)
    s_ff = np.clip(steady_propulsion(layout, np.array([U]), theta), float(layout.low.max()), 1.0)
    thrust, angle = _allocate(layout, gains, st, s_ff, theta)
    u0 = U - params.design_speed_mps if params.model == "mariner" else U
    x = dyn.initial_state(1, nu_b=np.array([u0, 0.0, 0.0]), thrust=thrust[0])
    dt = 0.05 * max(1.0, params.length_m / 5.0)
    n = int(40.0 * params.length_m / max(U, 0.05) / dt)
    r_hist = np.empty(n)
    for i in range(n):
        x = dyn.step(x, thrust, angle, CALM, dt)
        r_hist[i] = x[0, 5]
    K = float(r_hist[-1]) / steer
    if not K > 1e-9:
        raise ValueError(f"autopilot: {params.display_name} does not turn to starboard under a steer step")
    k63 = int(np.argmax(r_hist >= 0.632 * r_hist[-1]))
    return K, (k63 + 1) * dt
