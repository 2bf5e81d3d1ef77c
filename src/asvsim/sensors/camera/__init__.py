"""Cameras: `CameraConfig` (config), `CameraSensor` / `CameraRig` (sensor), `CameraData` (a capture).

Modules: `config` (`CameraConfig`, `CaptureCfg`, `ImageType`, the vessel's five cameras), `sensor`,
`data` (`CameraData`, `CameraCaptures`, the segmentation colour map), `render` (the moderngl / EGL
renderer), `labels` (2-D and 3-D boxes, masks).
"""

from asvsim.sensors.camera.config import CameraConfig, CaptureCfg, ImageType, default_vessel_cameras
from asvsim.sensors.camera.data import CameraCaptures, CameraData, segmentation_colormap
from asvsim.sensors.camera.sensor import CameraRig, CameraSensor

__all__ = [
    "CameraCaptures", "CameraConfig", "CameraData", "CameraRig", "CameraSensor", "CaptureCfg", "ImageType",
    "default_vessel_cameras", "segmentation_colormap",
]  # fmt: skip
