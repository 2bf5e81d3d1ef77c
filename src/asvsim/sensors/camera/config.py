"""Camera configuration: image types, capture settings and the camera's mount.

This is the config of the camera's config / sensor / data triple; `camera.CameraSensor` and
`camera_data.CameraData` are the other two.

- `CameraConfig` (frozen): name, resolution, horizontal FOV, mount pose on the vessel (body frame).
  `CameraConfig.from_settings` reads an AirSim camera block and one CaptureSettings entry;
  `CameraConfig.from_mount` builds one from a `SensorMount` and a `CaptureCfg`.
- `CaptureCfg` (frozen): one AirSim CaptureSettings entry (image type, pixels, FOV);
  `CaptureCfg.from_airsim_settings` reads it.
- `default_vessel_cameras()` gives ASVSim's five vessel cameras (reference rpc-api §3.2):
  `front_center` ("0", "", "fpv"), `front_right` ("1"), `front_left` ("2"), `bottom_center` ("3"),
  `back_center` ("4"); `resolve_camera_name()` maps the aliases.

Frames: vessel body x forward, y starboard, z down; camera frame x forward (optical axis), y right,
z down (AirSim). A mount rotation is roll-pitch-yaw (rad) of the camera frame relative to the body
frame, `R_bc = Rz(yaw) Ry(pitch) Rx(roll)` (`asvsim.sensors.frames.rotation_from_euler`: a positive
pitch raises the optical axis, a positive yaw turns it to starboard, as AirSim's); `bottom_center`
has pitch -pi/2 and looks straight down. One validation (`CameraConfig.problems`, shared with
`CaptureCfg`) holds the limits whichever way a config is built.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from asvsim.sensors.config_check import BlockReader, build_with_keys, is_finite_number, raise_problems
from asvsim.sensors.frames import SensorMount, rotation_from_euler

#: Largest image side, pixels.
MAX_IMAGE_SIDE = 8192
#: Largest horizontal field of view, degrees.
MAX_FOV_DEG = 179.0


class ImageType(enum.IntEnum):
    """AirSim/ASVSim image type ids (reference rpc-api §3.4)."""

    SCENE = 0
    DEPTH_PLANAR = 1
    DEPTH_PERSPECTIVE = 2
    DEPTH_VIS = 3
    DISPARITY_NORMALIZED = 4
    SEGMENTATION = 5
    SURFACE_NORMALS = 6
    INFRARED = 7
    OPTICAL_FLOW = 8
    OPTICAL_FLOW_VIS = 9
    ANNOTATION = 10


SUPPORTED_IMAGE_TYPES = (
    ImageType.SCENE,
    ImageType.DEPTH_PLANAR,
    ImageType.DEPTH_PERSPECTIVE,
    ImageType.DEPTH_VIS,
    ImageType.SEGMENTATION,
    ImageType.SURFACE_NORMALS,
)

# Canonical camera name -> aliases (reference rpc-api §3.2).
CAMERA_ALIASES: dict[str, tuple[str, ...]] = {
    "front_center": ("0", "", "fpv"),
    "front_right": ("1",),
    "front_left": ("2",),
    "bottom_center": ("3",),
    "back_center": ("4",),
}


def resolve_camera_name(name: str) -> str:
    """The canonical name of a built-in camera alias ("0" -> "front_center"); other names unchanged."""
    for canon, aliases in CAMERA_ALIASES.items():
        if name == canon or name in aliases:
            return canon
    return name


def _image_problems(width: Any, height: Any, fov_rad: Any) -> list[tuple[str, str]]:
    """Problems of a resolution (pixels) and horizontal FOV (rad): the one check of both configs."""
    out: list[tuple[str, str]] = []
    for nm, val in (("width", width), ("height", height)):
        if isinstance(val, bool) or not isinstance(val, int | np.integer) or not 1 <= val <= MAX_IMAGE_SIDE:
            out.append((nm, f"must be an integer in [1, {MAX_IMAGE_SIDE}] pixels, got {val!r}"))
    if not (is_finite_number(fov_rad) and 0.0 < fov_rad <= math.radians(MAX_FOV_DEG) + 1e-12):
        got = f"{math.degrees(fov_rad):g} deg" if is_finite_number(fov_rad) else repr(fov_rad)
        out.append(("fov_rad", f"must be in (0, {MAX_FOV_DEG:g}] deg, got {got}"))
    return out


@dataclass(frozen=True, kw_only=True)
class CaptureCfg:
    """One AirSim CaptureSettings entry: what one image type of a camera looks like.

    Attributes:
        image_type: AirSim/ASVSim image type id (0..10).
        width, height: pixels, in [1, 8192] (AirSim default 256 x 144).
        fov_rad: horizontal field of view, rad, in (0, 179 deg] (AirSim FOV_Degrees 90 -> pi/2).
    """

    image_type: int = 0
    width: int = 256
    height: int = 144
    fov_rad: float = math.pi / 2

    def __post_init__(self) -> None:
        """Validate the fields; raises `FieldProblems` (a ValueError) naming them."""
        out = _image_problems(self.width, self.height, self.fov_rad)
        if isinstance(self.image_type, bool) or self.image_type not in ImageType._value2member_map_:
            out.insert(0, ("image_type", f"must be an integer in [0, 10], got {self.image_type!r}"))
        raise_problems("CaptureCfg", out)

    @property
    def fov(self) -> float:
        """Horizontal field of view, rad (the name `rpc.settings.CaptureSettings` had)."""
        return self.fov_rad

    @classmethod
    def from_airsim_settings(
        cls, item: Mapping[str, Any], path: str = "CaptureSettings", notes: dict[str, list[str]] | None = None
    ) -> CaptureCfg:
        """One CaptureSettings entry (ImageType, Width, Height, FOV_Degrees).

        Lens and exposure keys are accepted and noted as ignored.
        """
        r = BlockReader(item, path, CAPTURE_KEYS, CAPTURE_IGNORED_KEYS, notes)
        d = cls()
        image_type = r.integer("ImageType", d.image_type)
        width = r.integer("Width", d.width)
        height = r.integer("Height", d.height)
        fov = math.radians(r.number("FOV_Degrees", math.degrees(d.fov_rad)))
        return build_with_keys(
            lambda: cls(image_type=image_type, width=width, height=height, fov_rad=fov), path, CAPTURE_KEY_OF_FIELD
        )


CAPTURE_KEY_OF_FIELD = {"image_type": "ImageType", "width": "Width", "height": "Height", "fov_rad": "FOV_Degrees"}
#: Keys of a CaptureSettings entry that asvsim reads.
CAPTURE_KEYS = frozenset(CAPTURE_KEY_OF_FIELD.values())
#: Keys of a CaptureSettings entry that asvsim accepts without effect (Unreal's lens and exposure).
CAPTURE_IGNORED_KEYS = frozenset({
    "AutoExposureSpeed", "AutoExposureBias", "AutoExposureMaxBrightness", "AutoExposureMinBrightness",
    "MotionBlurAmount", "MotionBlurMax", "TargetGamma", "ProjectionMode", "OrthoWidth", "ChromaticAberrationScale",
    "IgnoreMarked", "LumenGIEnable", "LumenReflectionEnable", "LumenFinalQuality", "LumenSceneDetail",
    "LumenSceneLightningDetail",
})  # fmt: skip


@dataclass(frozen=True)
class CameraConfig:
    """One camera: resolution, field of view and mount pose on the vessel.

    Attributes:
        name: camera name (canonical or any string for extra cameras).
        width, height: image size, pixels, in [1, 8192] (AirSim default 256 x 144).
        fov_rad: horizontal field of view, rad, in (0, 179 deg] (AirSim FOV_Degrees 90 -> pi/2).
        p_sensor_b: mount position in the vessel body frame (x fwd, y starboard, z down), metres.
        rpy_rad: mount roll, pitch, yaw of the camera relative to the body, rad. AirSim sign
            convention: positive pitch raises the optical axis, positive yaw turns it to starboard.
        near_m, far_m: render clip distances, metres (meshes beyond far_m are not drawn; water and
            sky are unbounded).
    """

    name: str = "front_center"
    width: int = 256
    height: int = 144
    fov_rad: float = math.pi / 2
    p_sensor_b: tuple[float, float, float] = (0.0, 0.0, -2.0)
    rpy_rad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    near_m: float = 0.05
    far_m: float = 20000.0

    def __post_init__(self) -> None:
        """Validate every field; raises `FieldProblems` (a ValueError) naming the fields and the limits."""
        raise_problems("CameraConfig", self.problems())

    def problems(self) -> list[tuple[str, str]]:
        """(field, what is wrong) for every field outside its limits (the one camera validation)."""
        out = _image_problems(self.width, self.height, self.fov_rad)
        for fname in ("p_sensor_b", "rpy_rad"):
            raw = getattr(self, fname)
            try:
                val = np.asarray(raw, dtype=float)
            except (TypeError, ValueError):
                val = np.full(1, np.nan)
            if val.shape != (3,) or not np.all(np.isfinite(val)):
                out.append((fname, f"must be 3 finite numbers, got {raw!r}"))
        if not (is_finite_number(self.near_m) and is_finite_number(self.far_m) and 0.0 < self.near_m < self.far_m):
            out.append(("near_m", f"and far_m must satisfy 0 < near_m < far_m, got {self.near_m!r}, {self.far_m!r}"))
        return out

    @property
    def mount(self) -> SensorMount:
        """The mount as a `SensorMount` (position m, roll/pitch/yaw rad)."""
        r, p, y = self.rpy_rad
        x, yy, z = self.p_sensor_b
        return SensorMount(p_bs_b=(float(x), float(yy), float(z)), roll_rad=r, pitch_rad=p, yaw_rad=y)

    @classmethod
    def from_mount(cls, name: str, mount: SensorMount, capture: CaptureCfg | None = None) -> CameraConfig:
        """A camera at `mount` with the resolution and FOV of `capture` (default AirSim's)."""
        cap = capture if capture is not None else CaptureCfg()
        return cls(
            name=name,
            width=cap.width,
            height=cap.height,
            fov_rad=cap.fov_rad,
            p_sensor_b=(float(mount.p_bs_b[0]), float(mount.p_bs_b[1]), float(mount.p_bs_b[2])),
            rpy_rad=(mount.roll_rad, mount.pitch_rad, mount.yaw_rad),
        )

    @classmethod
    def from_settings(cls, name: str, cam: Mapping[str, Any], capture: Mapping[str, Any] | None = None) -> CameraConfig:
        """From an AirSim settings.json camera block and a CaptureSettings entry.

        The camera block gives X, Y, Z in m (Z default -2) and Roll, Pitch, Yaw in degrees, the
        CaptureSettings entry Width, Height and FOV_Degrees. Missing keys take AirSim's defaults; a
        wrong value raises ValueError naming the camera and the key.
        """
        path = f"camera {name!r}"
        r = BlockReader(cam, path, frozenset(cam), frozenset())
        cap = CaptureCfg.from_airsim_settings(capture or {}, f"{path}.CaptureSettings")
        return cls.from_mount(name, r.mount(z_default=-2.0), cap)

    def rotation_bc(self) -> np.ndarray:
        """(3, 3) rotation from the camera frame to the vessel body frame."""
        roll, pitch, yaw = self.rpy_rad
        return rotation_from_euler(roll, pitch, yaw)

    def with_resolution(self, width: int, height: int, fov_rad: float | None = None) -> CameraConfig:
        """A copy with another resolution (and optionally FOV)."""
        return CameraConfig(
            self.name,
            width,
            height,
            self.fov_rad if fov_rad is None else fov_rad,
            self.p_sensor_b,
            self.rpy_rad,
            self.near_m,
            self.far_m,
        )


def default_vessel_cameras(
    width: int = 256,
    height: int = 144,
    fov_rad: float = math.pi / 2,
    length_m: float = 5.0,
    mast_height_m: float = 2.0,
) -> tuple[CameraConfig, ...]:
    """ASVSim's five built-in vessel cameras for a hull of `length_m`.

    front_center at the bow (x = 0.4 L) at `mast_height_m` above the water, looking ahead;
    front_right / front_left 0.25 m to either side of it (a stereo pair, same orientation);
    bottom_center amidships looking straight down; back_center at the stern (x = -0.4 L) looking aft.
    """
    h = -float(mast_height_m)
    xf, xb = 0.4 * length_m, -0.4 * length_m
    mk = lambda n, p, rpy: CameraConfig(n, width, height, fov_rad, p, rpy)  # noqa: E731
    return (
        mk("front_center", (xf, 0.0, h), (0.0, 0.0, 0.0)),
        mk("front_right", (xf, 0.25, h), (0.0, 0.0, 0.0)),
        mk("front_left", (xf, -0.25, h), (0.0, 0.0, 0.0)),
        mk("bottom_center", (0.0, 0.0, h), (0.0, -math.pi / 2, 0.0)),
        mk("back_center", (xb, 0.0, h), (0.0, 0.0, math.pi)),
    )


