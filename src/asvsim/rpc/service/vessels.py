"""The vessels: state, controls, disturbances, wind, poses, collisions and ground truth."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from asvsim.dynamics.kinematics import wrap_angle
from asvsim.rpc import structs
from asvsim.rpc.service.common import (
    GRAVITY,
    MAX_CURRENT_MPS,
    MAX_WIND_FORCE_N,
    MAX_WIND_MPS,
    check_world_xy,
    vec3,
    wire_arg,
    yaw_quaternion,
)
from asvsim.rpc.service.core import ServiceCore


class VesselMethods(ServiceCore):
    """The vessels: state, controls, disturbances, wind, poses, collisions and ground truth."""

    def getVesselState(self, vehicle_name: Any) -> structs.VesselState:  # noqa: N802
        """Speed over ground (m/s), kinematics (NED m from the player start, m/s, m/s^2, rad/s), stamp (ns)."""
        with self.lock:
            name = self._vehicle(vehicle_name)
            st = self.sim.vessel_state(name)
            return structs.VesselState(
                speed=st.speed_mps, kinematics_estimated=self._kinematics(name), timestamp=self.stamp_ns()
            )

    def setVesselControls(self, vehicle_name: Any, controls: Any) -> None:  # noqa: N802
        """Set the 10-slot normalised controls; the first K slots drive the K thrusters.

        The values are clipped to the allowed range as the original clips them (thrust [0, 1]
        ([-1, 1] for reversible thrusters in paper mode), angle [0, 1]).
        """
        c = structs.VesselControls.from_wire(controls, "controls")
        with self.lock:
            name = self._vehicle(vehicle_name)
            params = self.sim.vessel_params(name)
            k = params.n_thrusters
            lo = np.array([-1.0 if (t.reversible and self.config.mode == "paper") else 0.0 for t in params.thrusters])
            thrust = np.clip(np.array(c.thruster_forces[:k]), lo, 1.0)
            angle = np.clip(np.array(c.thruster_angles[:k]), 0.0, 1.0)
            self.sim.set_controls(name, thrust, angle)

    def setDisturbanceControls(self, vehicle_name: Any, controls: Any) -> None:  # noqa: N802
        """Wind force (N) towards `wind_angle` and current (m/s) towards `current_angle` (rad, world)."""
        d = structs.DisturbanceControls.from_wire(controls, "controls")
        if abs(d.wind_force) > MAX_WIND_FORCE_N:
            raise ValueError(
                f"controls.wind_force must be in [-{MAX_WIND_FORCE_N:g}, {MAX_WIND_FORCE_N:g}] N, got {d.wind_force:g}"
            )
        if abs(d.current_velocity) > MAX_CURRENT_MPS:
            raise ValueError(
                f"controls.current_velocity must be in [-{MAX_CURRENT_MPS:g}, {MAX_CURRENT_MPS:g}] m/s, "
                f"got {d.current_velocity:g}"
            )
        speed, direction = d.current_velocity, d.current_angle
        if speed < 0:
            speed, direction = -speed, direction + math.pi
        wind, wdir = d.wind_force, d.wind_angle
        if wind < 0:
            wind, wdir = -wind, wdir + math.pi
        with self.lock:
            name = self._vehicle(vehicle_name)
            self.sim.set_disturbances(
                name,
                wind_force_n=wind,
                wind_force_dir_rad=float(wrap_angle(wdir)),
                current_speed_mps=speed,
                current_dir_rad=float(wrap_angle(direction)),
            )

    def simSetWind(self, wind: Any) -> None:  # noqa: N802
        """Wind velocity (NED m/s, the direction the air moves) for every vessel."""
        w = structs.Vector3r.from_wire(wind, "wind").as_array()
        if not (np.all(np.isfinite(w)) and math.hypot(*w) <= MAX_WIND_MPS):
            raise ValueError(f"wind must be finite with a speed <= {MAX_WIND_MPS:g} m/s, got {w.tolist()}")
        with self.lock:
            speed = float(math.hypot(w[0], w[1]))
            wdir = math.atan2(-w[1], -w[0]) if speed > 0 else 0.0
            self.sim.set_disturbances(None, wind_speed_mps=speed, wind_dir_rad=wdir)
            self._wind_n = w

    def simGetCollisionInfo(self, vehicle_name: Any) -> structs.CollisionInfo:  # noqa: N802
        """The latched collision info; reading it clears the flag (as the original)."""
        with self.lock:
            name = self._vehicle(vehicle_name)
            info = self.sim.collision_info(name, clear=True)
            st = self.sim.vessel_state(name)
            if not info.has_collided:
                return structs.CollisionInfo(position=vec3(*self._ned(np.array([*st.eta_n[:2], 0.0]))))
            return structs.CollisionInfo(
                has_collided=True,
                penetration_depth=info.penetration_m,
                time_stamp=self.stamp_ns(info.time_s),
                normal=vec3(*info.normal_n),
                impact_point=vec3(*self._ned(info.position_n)),
                position=vec3(*self._ned(np.array([*st.eta_n[:2], 0.0]))),
                object_name=info.object_name,
                object_id=int(info.object_id),
            )

    def simGetVehiclePose(self, vehicle_name: Any) -> structs.Pose:  # noqa: N802
        """The vessel's pose: position NED (m from the player start, z 0) and heading quaternion."""
        with self.lock:
            st = self.sim.vessel_state(self._vehicle(vehicle_name))
            return structs.Pose(vec3(*self._ned(np.array([*st.eta_n[:2], 0.0]))), yaw_quaternion(st.eta_n[2]))

    def simSetVehiclePose(self, pose: Any, ignore_collision: Any, vehicle_name: Any) -> None:  # noqa: N802
        """Teleport (NED m; NaN components keep the current value); velocities are zeroed."""
        p = structs.Pose.from_wire(pose, "pose")
        wire_arg("bool", ignore_collision, "ignore_collision")
        with self.lock:
            name = self._vehicle(vehicle_name)
            st = self.sim.vessel_state(name)
            q = p.orientation
            x = p.position.x_val + self.origin_n[0] if math.isfinite(p.position.x_val) else st.eta_n[0]
            y = p.position.y_val + self.origin_n[1] if math.isfinite(p.position.y_val) else st.eta_n[1]
            check_world_xy(x, y)
            qv = (q.w_val, q.x_val, q.y_val, q.z_val)
            psi = q.yaw() if all(math.isfinite(c) for c in qv) and any(qv) else st.eta_n[2]
            self.sim.set_pose(name, x, y, psi)

    def simGetGroundTruthKinematics(self, vehicle_name: Any) -> structs.KinematicsState:  # noqa: N802
        """The vessel's true kinematics: NED m from the player start, m/s, m/s^2; yaw rate (rad/s)."""
        with self.lock:
            return self._kinematics(self._vehicle(vehicle_name))

    def simGetGroundTruthEnvironment(self, vehicle_name: Any) -> structs.EnvironmentState:  # noqa: N802
        """Position NED (m from the player start), geodetic point (deg, deg, m), gravity (NED m/s^2)."""
        import pymap3d

        with self.lock:
            st = self.sim.vessel_state(self._vehicle(vehicle_name))
        s = self.settings
        lat, lon, alt = pymap3d.ned2geodetic(
            st.eta_n[0] - self.origin_n[0],
            st.eta_n[1] - self.origin_n[1],
            0.0,
            s.origin_latitude,
            s.origin_longitude,
            s.origin_altitude,
        )
        return structs.EnvironmentState(
            position=vec3(*self._ned(np.array([*st.eta_n[:2], 0.0]))),
            geo_point=structs.GeoPoint(float(lat), float(lon), float(alt)),
            gravity=vec3(0.0, 0.0, GRAVITY),
        )

    def getHomeGeoPoint(self, vehicle_name: Any) -> structs.GeoPoint:  # noqa: N802
        """The settings' OriginGeopoint (the original leaves it at zeros for vessels)."""
        with self.lock:
            self._vehicle(vehicle_name)
        s = self.settings
        return structs.GeoPoint(s.origin_latitude, s.origin_longitude, s.origin_altitude)
