"""What `asvsim dataset` makes: `DatasetConfig` (validated on construction) and its limits."""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields

from asvsim.datasets.run import physics_steps_per_frame
from asvsim.sensors.camera.sensor import (
    default_vessel_cameras,
    resolve_camera_name,
)
from asvsim.world.scene import SemanticClass

FORMAT = "asvsim-dataset/1"
POSE_MODES = ("random", "path", "run")
#: Allowed ranges of the integer fields. Frames are named with six digits; a frame's traffic is
#: placed by rejection in the camera's view; buoys are kept 6 m apart.
INT_LIMITS = {
    "frames": (1, 1_000_000),
    "traffic": (0, 50),
    "buoys": (0, 1000),
    "width": (1, 8192),
    "height": (1, 8192),
}
#: Upper limits of the positive float fields (s, m/s, m).
FLOAT_LIMITS = {"frame_dt_s": 3600.0, "speed_mps": 50.0, "visibility_m": 1.0e6}


def _class_names() -> list[str]:
    return [c.name.lower() for c in SemanticClass]


@dataclass(frozen=True)
class DatasetConfig:
    """What `asvsim dataset` makes (validated on construction; the `--flags` in brackets).

    Attributes:
        scenario: scenario spec (`pcg:SEED[:SEGMENTS]`, an environment name or file) [--scenario].
        frames: number of frames, >= 1 [--frames].
        seed: seed of every random choice [--seed].
        camera: camera name or alias of the ego's five cameras (front_center = "0", ...) [--camera].
        width, height: image size, pixels [--width, --height].
        fov_deg: horizontal field of view, degrees, in (0, 180) [--fov].
        poses: "random" (a random free-water pose per frame), "path" (sail the scenario's path at
            `speed_mps`, one frame every `frame_dt_s`) or "run" (one simulated run along the path,
            frame k at t = k * frame_dt_s; `asvsim.datasets.run`) [--poses].
        vessel: ego vessel type (the vessel registry's name) [--vessel].
        traffic: traffic vessels placed in the camera's view per frame (poses "run": of the run), >= 0
            [--traffic].
        buoys: buoys added to the world, >= 0 [--buoys].
        frame_dt_s: simulated seconds between frames, > 0 (poses "run": a multiple of 0.01 s) [--frame-dt].
        speed_mps: ego speed along the path, m/s, > 0 [--speed].
        time_of_day_h: local solar time, hours in [0, 24) [--time-of-day].
        visibility_m: fog visibility, metres, > 0 [--visibility].
        lidar: also write LiDAR scans (when `asvsim.sensors.lidar.sensor` is available) [--no-lidar].
        radar: also write radar images (when `asvsim.sensors` provides a radar) [--no-radar].
        box_classes: semantic classes that get 2-D/3-D boxes, COCO and YOLO labels [--box-classes].
        randomize_light: draw each frame's time of day (uniform 06:30-17:30) and visibility
            (log-uniform 300 m - 20 km) instead of the fixed ones [--randomize-light].
    """

    scenario: str
    frames: int
    seed: int = 0
    camera: str = "front_center"
    width: int = 640
    height: int = 480
    fov_deg: float = 90.0
    poses: str = "random"
    vessel: str = "milliampere"
    traffic: int = 3
    buoys: int = 8
    frame_dt_s: float = 1.0
    speed_mps: float = 2.0
    time_of_day_h: float = 11.0
    visibility_m: float = 8000.0
    lidar: bool = True
    radar: bool = True
    box_classes: tuple[str, ...] = ("vessel", "buoy")
    randomize_light: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "box_classes", tuple(self.box_classes))
        object.__setattr__(self, "camera", resolve_camera_name(self.camera))
        for name, (lo, hi) in INT_LIMITS.items():
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
                raise ValueError(f"dataset {name} must be an integer in [{lo}, {hi}], got {v!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ValueError(f"dataset seed must be an integer >= 0, got {self.seed!r}")
        if self.poses not in POSE_MODES:
            raise ValueError(f"dataset poses must be one of {POSE_MODES}, got {self.poses!r}")
        if self.poses == "run":
            physics_steps_per_frame(self.frame_dt_s)
        if not 0.0 < self.fov_deg < 180.0:
            raise ValueError(f"dataset fov_deg must be in (0, 180) degrees, got {self.fov_deg!r}")
        for name, top in FLOAT_LIMITS.items():
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not 0 < v <= top:
                raise ValueError(f"dataset {name} must be in (0, {top:g}], got {v!r}")
        if not 0.0 <= self.time_of_day_h < 24.0:
            raise ValueError(f"dataset time_of_day_h must be in [0, 24) hours, got {self.time_of_day_h!r}")
        if self.camera not in {c.name for c in default_vessel_cameras()}:
            raise ValueError(
                f"dataset camera must be one of front_center (0), front_right (1), front_left "
                f"(2), bottom_center (3), back_center (4); got {self.camera!r}"
            )
        bad = [c for c in self.box_classes if c not in _class_names()]
        if bad:
            raise ValueError(f"dataset box_classes: unknown {bad}; allowed: {_class_names()}")

    def to_json(self) -> dict:
        """JSON-able dict of the fields."""
        d = asdict(self)
        d["box_classes"] = list(self.box_classes)
        return d

    @staticmethod
    def from_json(d: dict) -> DatasetConfig:
        """Inverse of `to_json` (unknown keys are an error naming them)."""
        names = {f.name for f in fields(DatasetConfig)}
        unknown = sorted(set(d) - names)
        if unknown:
            raise ValueError(f"dataset config: unknown keys {unknown}")
        return DatasetConfig(**{**d, "box_classes": tuple(d.get("box_classes", ("vessel", "buoy")))})
