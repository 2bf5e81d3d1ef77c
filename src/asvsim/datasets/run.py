"""The simulated run behind `asvsim dataset --poses run`: one trajectory, frame k at t = k * frame_dt_s.

The ego is a real vessel of `asvsim.sim.Simulator` in the dataset's world (the scenario's scene with
the dataset's buoys), with the dataset's traffic spawned by the simulator along the scenario's path
(`TrafficConfig(static=0, dynamic=cfg.traffic, heading="along", motion="waypoints", corridor_m=0)`:
on the path, back and forth, so the same vessels move consistently from frame to frame; they are
kinematic and pass through each other). The ego starts at the path's first point (in its lane), heading
along its first leg at surge speed `speed_mps` (its thrusters still at rest), and follows the path
closed loop:

- guidance: line of sight on the active leg, psi_d = alpha - atan((e - d) / Delta) (alpha the
  leg's direction, e the cross-track error (m, positive to starboard of the leg), d the lane offset
  (`lane_offset`: with traffic, which sails on the path itself, the ego keeps to a lane to
  starboard, clear of the traffic's hulls and of the banks; 0 without traffic), Delta the lookahead,
  `LOOKAHEAD_LENGTHS` ego lengths, at least `MIN_LOOKAHEAD_M`); the next leg becomes active within
  Delta of the leg's end; at the path's end the path is sailed backwards, and so on;
- yaw rate setpoint omega_d = clip(K_PSI * wrap(psi_d - psi), +-MAX_YAW_RATE), speed setpoint
  v_d = speed_mps * max(0, cos(psi_d - psi)) (slows down to turn);
- `asvsim.planning.control.SpeedYawRateController` turns (v_d, omega_d) into thruster commands every
  `CONTROL_STEPS` physics steps (so the ego must have azimuth thrusters: the milliampere).

Collisions use the simulator's default response ("stop"). Physics runs at `PHYSICS_DT_S`; frame k is
physics step k * (frame_dt_s / PHYSICS_DT_S), which must be whole.

Determinism: the state at frame k depends only on the dataset config. The simulator is always
advanced frame by frame, in the same physics-step chunks, whichever frames a worker makes; a worker
asked for an earlier frame than its current one restores the latest checkpoint at or before it
(`Simulator.snapshot`, taken every `CHECKPOINT_EVERY` frames, at most `MAX_CHECKPOINTS` kept plus
frame 0) and steps on, which repeats the run bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from asvsim.dynamics import VesselDynamics
from asvsim.sensors.camera.sensor import SEG_OBJECT_OFFSET
from asvsim.sim import SimSnapshot, Simulator, VesselSpec
from asvsim.world.scene import Scene, SceneObject
from asvsim.world.traffic import TrafficConfig

#: Physics step of the run, s.
PHYSICS_DT_S = 0.01
#: Physics steps between controller updates (0.1 s).
CONTROL_STEPS = 10
#: Line-of-sight lookahead in ego lengths, and its minimum, m.
LOOKAHEAD_LENGTHS = 3.0
MIN_LOOKAHEAD_M = 10.0
#: Clearance between the ego's lane and the traffic on the centre line, and to the banks, m.
LANE_MARGIN_M = 1.5
BANK_MARGIN_M = 1.0
#: Heading gain, 1/s, and the largest commanded yaw rate, rad/s.
K_PSI = 0.6
MAX_YAW_RATE = 0.25
#: Frames between checkpoints, and how many checkpoints a worker keeps (besides frame 0).
CHECKPOINT_EVERY = 32
MAX_CHECKPOINTS = 16


def physics_steps_per_frame(frame_dt_s: float) -> int:
    """Whole physics steps per frame; ValueError naming frame_dt_s if it is not a multiple of PHYSICS_DT_S."""
    n = frame_dt_s / PHYSICS_DT_S
    if round(n) < 1 or abs(n - round(n)) > 1e-6 * max(1.0, n):
        raise ValueError(
            f"dataset frame_dt_s: poses 'run' needs a whole number of {PHYSICS_DT_S:g} s physics steps, "
            f"got {frame_dt_s!r}"
        )
    return int(round(n))


@dataclass(frozen=True, eq=False)
class RunTraffic:
    """One traffic vessel of the run at one frame: its simulator name, hull (m), pose and speed."""

    sim_name: str
    length_m: float
    beam_m: float
    height_m: float
    draft_m: float
    eta_n: tuple[float, float, float]
    speed_mps: float

    @property
    def velocity_n(self) -> list[float]:
        """World NED velocity (m/s): the speed along the heading (kinematic traffic)."""
        c, s = math.cos(self.eta_n[2]), math.sin(self.eta_n[2])
        return [self.speed_mps * c, self.speed_mps * s, 0.0]


@dataclass(frozen=True, eq=False)
class RunState:
    """The run at one frame.

    Time (s), ego pose eta_n (x, y, psi), body velocity nu_b (u, v, r), world velocity velocity_n
    (m/s), body acceleration a_b of the body origin (m/s^2, no gravity), the contact flag of the last
    frame interval, and the traffic.
    """

    time_s: float
    eta_n: np.ndarray
    nu_b: np.ndarray
    velocity_n: np.ndarray
    a_b: np.ndarray
    contact: bool
    traffic: tuple[RunTraffic, ...]


def _wrap(a: float) -> float:
    return math.remainder(a, 2 * math.pi)


class LosGuidance:
    """Line-of-sight heading along a polyline sailed back and forth (see the module docstring).

    The lane followed lies `lane_offset_m` to starboard of the polyline (in the direction sailed).
    """

    def __init__(self, path_n: np.ndarray, lookahead_m: float, lane_offset_m: float = 0.0) -> None:
        p = np.asarray(path_n, float).reshape(-1, 2)
        keep = np.r_[True, np.hypot(*np.diff(p, axis=0).T) > 1e-6]
        self.path = p[keep]
        if len(self.path) < 2:
            raise ValueError("dataset scenario: the path of poses 'run' needs two distinct points")
        self.lookahead_m = float(lookahead_m)
        self.lane_offset_m = float(lane_offset_m)
        self.leg = 1  # active leg runs from path[leg - 1] to path[leg] (in the current direction)
        self.forward = True

    def _points(self) -> np.ndarray:
        return self.path if self.forward else self.path[::-1]

    def state(self) -> tuple[int, bool]:
        """The guidance state (active leg, direction), for checkpoints."""
        return self.leg, self.forward

    def set_state(self, state: tuple[int, bool]) -> None:
        """Return to a `state()` value."""
        self.leg, self.forward = state

    def heading(self, p_n: np.ndarray) -> float:
        """Desired heading (rad) at position p_n (x, y); advances the active leg as it is reached."""
        while True:
            pts = self._points()
            a, b = pts[self.leg - 1], pts[self.leg]
            d = b - a
            length = float(np.hypot(d[0], d[1]))
            along = float(np.dot(p_n[:2] - a, d)) / length
            if along < length - self.lookahead_m:
                break
            if self.leg + 1 < len(pts):
                self.leg += 1
            elif along >= length - 0.5 * self.lookahead_m:
                self.forward, self.leg = not self.forward, 1
            else:
                break
        alpha = math.atan2(d[1], d[0])
        cross = (-(p_n[0] - a[0]) * math.sin(alpha)) + (p_n[1] - a[1]) * math.cos(alpha)
        return _wrap(alpha - math.atan2(cross - self.lane_offset_m, self.lookahead_m))


def _run_traffic_cfg(traffic: int) -> TrafficConfig | None:
    """The simulator's traffic of a run with `traffic` vessels (None for none)."""
    if not traffic:
        return None
    return TrafficConfig(static=0, dynamic=traffic, heading="along", motion="waypoints", corridor_m=0.0)


def _wanted_lane_offset(ego_beam_m: float, traffic: TrafficConfig) -> float:
    """Lane offset (m) that clears the widest traffic hull (beam = length / 3) by LANE_MARGIN_M."""
    return 0.5 * ego_beam_m + 0.5 * traffic.vessel_length_m[1] / 3.0 + LANE_MARGIN_M


def lane_offset(scene: Scene, path_n: np.ndarray, ego_beam_m: float, traffic: TrafficConfig | None) -> float:
    """How far to starboard of the path the ego sails, m (0 without traffic).

    The traffic sails on the path itself; the ego's lane clears the widest traffic hull (beam =
    length / 3) by `LANE_MARGIN_M`, but stays `BANK_MARGIN_M` off the banks where the water
    along the path (sampled every 2 m) is narrower.
    """
    if traffic is None:
        return 0.0
    from shapely.geometry import LineString

    wanted = _wanted_lane_offset(ego_beam_m, traffic)
    line = LineString(np.asarray(path_n, float))
    edge = scene.free_water(0.0).boundary
    room = min(edge.distance(line.interpolate(s)) for s in np.append(np.arange(0.0, line.length, 2.0), line.length))
    return float(max(0.0, min(wanted, room - 0.5 * ego_beam_m - BANK_MARGIN_M)))


class RunTrack:
    """The dataset's simulated run; `state_at(k)` is the world at frame k (see the module docstring).

    Args:
        scene: the dataset's world (with its buoys).
        path_n: (M >= 2, 2) path to follow, world NED, m.
        vessel: ego vessel type (registry name); its thrusters must turn a full circle.
        seed: dataset seed (the traffic is drawn from SeedSequence([seed, 4])).
        traffic: number of traffic vessels.
        speed_mps: ego speed setpoint, m/s.
        frame_dt_s: time between frames, a whole number of PHYSICS_DT_S steps, s.
    """

    def __init__(
        self,
        scene: Scene,
        path_n: np.ndarray,
        vessel: str,
        seed: int,
        traffic: int,
        speed_mps: float,
        frame_dt_s: float,
    ) -> None:
        from asvsim.planning.control import SpeedYawRateController
        from asvsim.vessels import get_vessel

        self.steps_per_frame = physics_steps_per_frame(frame_dt_s)
        vp = get_vessel(vessel)
        try:
            self.controller = SpeedYawRateController(VesselDynamics(vp))
        except ValueError as exc:
            raise ValueError(
                f"dataset vessel: poses 'run' steers {vessel!r} with planning.control.SpeedYawRateController, "
                f"which it cannot drive ({exc}); use milliampere"
            ) from None
        self.name = vessel
        self.speed_mps = float(speed_mps)
        tcfg = _run_traffic_cfg(traffic)
        offset = lane_offset(scene, path_n, float(vp.beam_m), tcfg)
        self.guidance = LosGuidance(path_n, max(MIN_LOOKAHEAD_M, LOOKAHEAD_LENGTHS * float(vp.length_m)), offset)
        p = self.guidance.path
        alpha = math.atan2(p[1, 1] - p[0, 1], p[1, 0] - p[0, 0])
        start = (float(p[0, 0] - offset * math.sin(alpha)), float(p[0, 1] + offset * math.cos(alpha)), alpha)
        sim_seed = int(np.random.SeedSequence([seed, 4]).generate_state(1)[0])
        try:
            self.sim = Simulator(
                scene, [VesselSpec(vessel, vessel, start)], physics_dt=PHYSICS_DT_S, seed=sim_seed,
                traffic=tcfg, traffic_path_n=p,
            )  # fmt: skip
        except ValueError as exc:
            raise ValueError(f"dataset traffic: the run's traffic cannot be placed along the path: {exc}") from None
        self._state_size = self.sim.core.vessel(0).dyn.state_size
        self.sim.core.x[0, 3] = self.speed_mps  # start under way: surge u = speed_mps (Fossen state [eta, nu, ...])
        self.frame = 0
        self._contact = False
        self._checkpoints: dict[int, tuple] = {0: self._checkpoint()}

    def _checkpoint(self) -> tuple[SimSnapshot, np.ndarray, tuple[int, bool], bool]:
        return self.sim.snapshot(), self.controller.integral.copy(), self.guidance.state(), self._contact

    def _restore(self, k: int) -> None:
        snap, integral, guide, contact = self._checkpoints[k]
        self.sim.restore(snap)
        self.controller.integral = integral.copy()
        self.guidance.set_state(guide)
        self._contact = contact
        self.frame = k

    def _control(self) -> None:
        x = self.sim.core.x[0:1, : self._state_size]
        eta = x[0, 0:3]
        psi_d = self.guidance.heading(eta[:2])
        err = _wrap(psi_d - float(eta[2]))
        omega_d = float(np.clip(K_PSI * err, -MAX_YAW_RATE, MAX_YAW_RATE))
        v_d = self.speed_mps * max(0.0, math.cos(err))
        thrust, angle = self.controller.command(x, v_d, omega_d, CONTROL_STEPS * PHYSICS_DT_S)
        self.sim.set_controls(self.name, thrust[0], angle[0])

    def _advance_one_frame(self) -> None:
        n = self.frame * self.steps_per_frame
        end = n + self.steps_per_frame
        self.sim.collision_info(self.name, clear=True)
        while n < end:
            if n % CONTROL_STEPS == 0:
                self._control()
            j = min(end, (n // CONTROL_STEPS + 1) * CONTROL_STEPS) - n
            self.sim.step(j)
            n += j
        self._contact = bool(self.sim.collision_info(self.name).has_collided)
        self.frame += 1
        if self.frame % CHECKPOINT_EVERY == 0:
            self._checkpoints[self.frame] = self._checkpoint()
            old = sorted(k for k in self._checkpoints if k != 0)
            for k in old[: max(0, len(old) - MAX_CHECKPOINTS)]:
                del self._checkpoints[k]

    def state_at(self, k: int) -> RunState:
        """The run at frame k (k >= 0)."""
        if k < self.frame:
            self._restore(max(c for c in self._checkpoints if c <= k))
        while self.frame < k:
            self._advance_one_frame()
        st = self.sim.vessel_state(self.name)
        u, v, r = (float(q) for q in st.nu_b)
        nd = st.nu_dot_b
        a_b = np.array([nd[0] - r * v, nd[1] + r * u, 0.0])
        t = self.sim.time_s
        traffic = tuple(
            RunTraffic(o.name, float(o.length_m), float(o.beam_m), float(o.height_m), float(o.draft_m),
                       tuple(float(q) for q in self.sim.core.traffic_pose(0, o, t)), float(o.speed_mps))  # type: ignore[arg-type]
            for o in self.sim.traffic
        )  # fmt: skip
        return RunState(t, st.eta_n.copy(), st.nu_b.copy(), st.velocity_n.copy(), a_b, self._contact, traffic)


def run_labels(
    labels: dict,
    k: int,
    t: float,
    state: RunState,
    objects: Sequence[SceneObject],
    first_traffic: int,
    nav: tuple | None,
) -> None:
    """Put the run's sequence fields, simulated ego motion and traffic identities into frame k's labels.

    Args:
        labels: the frame's labels dict (its "ego", "nav" and "traffic" entries are replaced).
        k, t: frame index and time, s.
        state: the run at that frame.
        objects: the dataset's objects (segmentation id of objects[i] = i + SEG_OBJECT_OFFSET).
        first_traffic: index in `objects` of traffic slot 0 (slot j = the simulator's traffic vessel j).
        nav: the dataset world's GNSS/IMU tools (see `nav_row`).
    """
    labels["sequence"] = {"run": 0, "index": k, "time_s": t, "contact": state.contact}
    labels["ego"]["nu_b"] = [float(x) for x in state.nu_b]
    labels["nav"] = nav_row(nav, state.eta_n, t, state)
    labels["traffic"] = [
        {"length_m": o.length_m, "beam_m": o.beam_m, "height_m": o.height_m, "draft_m": o.draft_m,
         "eta_n": list(o.eta_n), "name": obj.name, "sim_name": o.sim_name, "instance_id": int(obj.instance_id),
         "seg_id": first_traffic + j + SEG_OBJECT_OFFSET, "speed_mps": o.speed_mps, "velocity_n": o.velocity_n}
        for j, (o, obj) in enumerate(zip(state.traffic, objects[first_traffic:], strict=True))
    ]  # fmt: skip


def nav_row(nav: tuple | None, eta_n: np.ndarray, t: float, state: RunState) -> dict | None:
    """Ground-truth GNSS fix and noise-free IMU output of the ego from the run's simulated motion.

    `nav` is the dataset world's (ned_to_geodetic, origin, Imu class), None without the sensors.
    """
    if nav is None:
        return None
    from asvsim.sensors.frames import BodyPose

    to_geo, origin, imu_cls = nav
    pose = BodyPose.from_eta(np.asarray(eta_n, float)[None])
    lat, lon, alt = to_geo(pose.p_nb_n, origin)
    omega_b = np.array([[0.0, 0.0, float(state.nu_b[2])]])
    imu = imu_cls().measure(time_s=t, pose=pose, omega_b=omega_b, a_b=state.a_b[None])
    return {
        "latitude_deg": float(np.ravel(lat)[0]),
        "longitude_deg": float(np.ravel(lon)[0]),
        "altitude_m": float(np.ravel(alt)[0]),
        "velocity_n": [float(x) for x in state.velocity_n],
        "imu_angular_velocity_b": [float(x) for x in imu.angular_velocity_b[0]],
        "imu_linear_acceleration_b": [float(x) for x in imu.linear_acceleration_b[0]],
        "imu_orientation_wxyz": [float(x) for x in imu.orientation_wxyz[0]],
    }


#: Buoys of a run keep this far (m) from the path, beyond half the ego's beam, so the ego's path is clear.
BUOY_PATH_CLEARANCE_M = 3.0


def run_buoy_area(area, path_n: np.ndarray | None, ego_beam_m: float, traffic: int):  # noqa: ANN001, ANN201
    """Where a run's buoys may go (shapely geometries): `area` without a band around the path.

    The band holds the traffic (on the path) and the ego's lane on either side (the path is sailed
    both ways): half-width = the largest lane offset + 0.5 ego beam + `BUOY_PATH_CLEARANCE_M`; a
    buoy in it would stop the run.
    """
    if path_n is None or len(path_n) < 2:
        return area
    from shapely.geometry import LineString

    tcfg = _run_traffic_cfg(traffic)
    lane = 0.0 if tcfg is None else _wanted_lane_offset(ego_beam_m, tcfg)
    half = lane + 0.5 * ego_beam_m + BUOY_PATH_CLEARANCE_M
    return area.difference(LineString(np.asarray(path_n, float)).buffer(half))
