"""Cameras and images: one `asvsim.sensors.camera.CameraSensor` per vessel.

The sensors are built from the settings' camera configs and render on the service's one render
thread (GL contexts belong to the thread that made them).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from asvsim.rpc import structs
from asvsim.rpc.server import MethodError
from asvsim.rpc.service.common import (
    MAX_IMAGE_PIXELS,
    encode_png,
    vec3,
    wire_arg,
)
from asvsim.rpc.service.core import ServiceCore


class CameraMethods(ServiceCore):
    """Cameras and images: one `CameraSensor` per vessel, rendered on the one render thread."""

    def _camera_sensor(self, vehicle: str) -> Any:
        """The vessel's `CameraSensor` with the settings' cameras (made at the first image request)."""
        if vehicle in self._cameras:
            return self._cameras[vehicle]
        try:
            from asvsim.sensors.camera.sensor import CameraSensor
        except ImportError as exc:
            raise MethodError(f"cameras are not available in this asvsim build ({exc})") from exc
        cams = [c.config_for(0) for c in self._vehicles[vehicle].cameras]
        sensor = CameraSensor(cams, name="cameras")
        try:
            sensor.rig(self.sim, vehicle)
        except Exception as exc:  # noqa: BLE001 - no GL context, etc.
            raise MethodError(f"camera rendering is not available on this machine: {exc}") from exc
        self._cameras[vehicle] = sensor
        return sensor

    def _camera_settings(self, vehicle: str, camera: str) -> Any:
        for c in self._vehicles[vehicle].cameras:
            if camera == c.name or camera in c.aliases:
                return c
        return None

    def _render(self, vehicle: str, req: structs.ImageRequest) -> structs.ImageResponse:
        from asvsim.sensors.camera.sensor import SUPPORTED_IMAGE_TYPES

        cam = self._camera_settings(vehicle, req.camera_name)
        if cam is None:
            return structs.ImageResponse(
                camera_name=req.camera_name,
                image_type=req.image_type,
                message="camera is not set",
                compress=req.compress,
                pixels_as_float=req.pixels_as_float,
                time_stamp=self.stamp_ns(),
            )
        if req.image_type not in [int(t) for t in SUPPORTED_IMAGE_TYPES]:
            return structs.ImageResponse(
                camera_name=req.camera_name,
                image_type=req.image_type,
                message=f"image type {req.image_type} is not rendered by asvsim; "
                f"supported: {[int(t) for t in SUPPORTED_IMAGE_TYPES]}",
                compress=req.compress,
                pixels_as_float=req.pixels_as_float,
                time_stamp=self.stamp_ns(),
            )
        sensor = self._camera_sensor(vehicle)
        try:
            rig = sensor.rig(self.sim, vehicle)
            want = cam.config_for(req.image_type)
            cfg = rig.config(cam.name)
            if (cfg.width, cfg.height, cfg.fov_rad) != (want.width, want.height, want.fov_rad):
                rig.set_camera(cfg.with_resolution(want.width, want.height, want.fov_rad))
            data = sensor.capture(self.sim, vehicle, cam.name, (req.image_type,))
        except Exception as exc:  # a GL failure: drop the renderers so that the next call starts afresh
            self._cameras.pop(vehicle, None)
            sensor.release()
            raise MethodError(f"rendering camera {cam.name} failed: {type(exc).__name__}: {exc}") from exc
        q = data.orientation_wxyz
        common: dict[str, Any] = dict(
            camera_name=req.camera_name,
            image_type=req.image_type,
            compress=req.compress,
            pixels_as_float=req.pixels_as_float,
            time_stamp=self.stamp_ns(),
            camera_position=vec3(*self._ned(np.asarray(data.view.position_n, float))),
            camera_orientation=structs.Quaternionr(*(float(c) for c in q)),
            annotation_name=req.annotation_name,
        )
        if req.pixels_as_float:
            img = np.asarray(data.image_float(req.image_type), dtype=np.float32)
            h, w = img.shape[:2]
            img = np.where(np.isfinite(img), img, np.float32(65504.0)) if img.dtype == np.float32 else img
            return structs.ImageResponse(
                image_data_float=img.reshape(h, w, -1)[:, :, 0].reshape(-1), width=w, height=h, **common
            )
        img = np.asarray(data.image(req.image_type))
        if img.dtype != np.uint8:
            img = np.clip(img, 0, 255).astype(np.uint8)
        if img.ndim == 2:
            img = np.repeat(img[:, :, None], 3, axis=2)
        h, w = img.shape[:2]
        payload = encode_png(img) if req.compress else np.ascontiguousarray(img[:, :, :3]).tobytes()
        return structs.ImageResponse(image_data_uint8=payload, width=w, height=h, **common)

    def simGetImages(self, requests: Any, vehicle_name: Any) -> list[structs.ImageResponse]:  # noqa: N802
        """One `ImageResponse` per request (at most 64, `MAX_IMAGE_PIXELS` pixels in all per call)."""
        reqs = wire_arg(("list", structs.ImageRequest), requests, "requests")
        if len(reqs) > 64:
            raise ValueError(f"at most 64 image requests per call, got {len(reqs)}")
        with self.lock:
            vehicle = self._vehicle(vehicle_name)
            pixels = 0
            for r in reqs:
                cam = self._camera_settings(vehicle, r.camera_name)
                if cam is not None:
                    cap = cam.capture_for(r.image_type)
                    pixels += cap.width * cap.height
            if pixels > MAX_IMAGE_PIXELS:
                raise ValueError(f"the requests ask for {pixels} pixels; at most {MAX_IMAGE_PIXELS} per call")
            return self._on_render_thread(lambda: [self._render(vehicle, r) for r in reqs])

    def simGetImage(self, camera_name: Any, image_type: Any, vehicle_name: Any, annotation_name: Any) -> bytes:  # noqa: N802
        """PNG bytes of one image of `camera_name`; one zero byte if the camera or type is not rendered."""
        req = structs.ImageRequest(
            camera_name=wire_arg("str", camera_name, "camera_name"),
            image_type=wire_arg("int", image_type, "image_type"),
            compress=True,
            annotation_name=wire_arg("str", annotation_name, "annotation_name"),
        )
        (resp,) = self.simGetImages([req.to_wire()], vehicle_name)
        return resp.image_data_uint8 or b"\0" if resp.message else resp.image_data_uint8

    def simGetCameraInfo(self, camera_name: Any, vehicle_name: Any) -> structs.CameraInfo:  # noqa: N802
        """Camera pose (NED m from the player start), horizontal FOV (deg) and projection matrix."""
        cam_name = wire_arg("str", camera_name, "camera_name")
        with self.lock:
            vehicle = self._vehicle(vehicle_name)
            cam = self._camera_settings(vehicle, cam_name)
            if cam is None:
                raise MethodError(f"Camera with name {cam_name} was not found on vehicle {vehicle}")
            from asvsim.sensors.camera.sensor import camera_pose_n
            from asvsim.sensors.frames import quaternion_from_rotation

            p_n, r_nc = camera_pose_n(cam.config_for(0), self.sim.vessel_state(vehicle).eta_n)
            p = self._ned(p_n)
            q = structs.Quaternionr(*(float(v) for v in quaternion_from_rotation(r_nc)))
            cap = cam.capture_for(0)
            fov = cap.fov_rad
            f = 1.0 / math.tan(fov / 2)
            aspect = cap.width / cap.height
            proj = (
                (f, 0.0, 0.0, 0.0),
                (0.0, f * aspect, 0.0, 0.0),
                (0.0, 0.0, 0.0, 1.0),
                (0.0, 0.0, 1.0, 0.0),
            )
            return structs.CameraInfo(
                pose=structs.Pose(vec3(*p), q), fov=math.degrees(fov), proj_mat=structs.ProjectionMatrix(proj)
            )
