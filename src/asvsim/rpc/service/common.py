"""Constants, the serve configuration and the wire helpers every part of the service uses."""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from asvsim import __version__
from asvsim.dynamics import limits
from asvsim.dynamics.model import PhysicsMode
from asvsim.rpc import structs
from asvsim.rpc.clock import ClockMode
from asvsim.rpc.settings import Settings
from asvsim.rpc.structs import decode_value

log = logging.getLogger("asvsim.rpc")

SERVER_VERSION = 3
MIN_CLIENT_VERSION = 3
GRAVITY = 9.80665
#: Most pixels one simGetImages call may ask for (all requests together).
MAX_IMAGE_PIXELS = 4096 * 4096
#: Largest |coordinate| a pose may have, m (the physical limits of `asvsim.dynamics.limits`).
MAX_POSITION_M = limits.MAX_POSITION_M
#: Largest wind force (N), current (m/s) and wind speed (m/s) accepted (as the dynamics accept them).
MAX_WIND_FORCE_N = 1.0e7
MAX_CURRENT_MPS = limits.MAX_CURRENT_SPEED_MPS
MAX_WIND_MPS = limits.MAX_WIND_SPEED_MPS
#: Most obstacles simAddObstacle may add.
MAX_OBSTACLES = 1000


@dataclass(frozen=True, kw_only=True)
class ServeConfig:
    """How `asvsim serve` runs.

    Attributes:
        settings: the parsed settings.json (default: `default_settings()`).
        scenario: scenario name or file for the world (default "port").
        clock: "realtime" (physics thread, ClockSpeed) or "lockstep" (advance only when asked).
        clock_speed: overrides the settings' ClockSpeed when given.
        physics_dt: physics step, s (default: the scenario's).
        mode: physics mode "paper" or "asvsim".
        seed: seed of everything random (traffic, obstacle placement, sensor noise).
        output_dir: the only folder a method may write to (None: no method writes files).
    """

    settings: Settings | None = None
    scenario: str | Path = "port"
    clock: ClockMode = "realtime"
    clock_speed: float | None = None
    physics_dt: float | None = None
    mode: PhysicsMode = "paper"
    seed: int = 0
    output_dir: Path | None = None


def wire_arg(kind: Any, value: Any, what: str) -> Any:
    """A received argument checked like msgpack-c (`structs.decode_value`; `what` names it)."""
    return decode_value(kind, value, what)


def vec3(x: float, y: float, z: float) -> structs.Vector3r:
    """A wire Vector3r of three numbers."""
    return structs.Vector3r(float(x), float(y), float(z))


def yaw_quaternion(psi: float) -> structs.Quaternionr:
    """The wire quaternion of a heading `psi` (rad, about NED z)."""
    return structs.Quaternionr(math.cos(psi / 2), 0.0, 0.0, math.sin(psi / 2))


def wire_location(value: Any, what: str) -> structs.Vector2r:
    """A received Vector2r location (m) that must be finite and within +-MAX_POSITION_M."""
    loc = structs.Vector2r.from_wire(value, what)
    if not all(math.isfinite(c) and abs(c) <= MAX_POSITION_M for c in (loc.x_val, loc.y_val)):
        raise ValueError(f"{what} must be finite and within +-{MAX_POSITION_M:g} m, got ({loc.x_val}, {loc.y_val})")
    return loc


def check_world_xy(x: float, y: float) -> None:
    """Reject a world position (m) outside +-MAX_POSITION_M."""
    if abs(x) > MAX_POSITION_M or abs(y) > MAX_POSITION_M:
        raise ValueError(f"pose.position must be within +-{MAX_POSITION_M:g} m")


def nan_pose() -> structs.Pose:
    """The pose the original answers for an unknown object (every component NaN)."""
    nan = math.nan
    return structs.Pose(vec3(nan, nan, nan), structs.Quaternionr(nan, nan, nan, nan))


def encode_png(img: np.ndarray) -> bytes:
    """PNG bytes of an (H, W, 3) uint8 image."""
    import imageio.v3 as iio

    return bytes(iio.imwrite("<bytes>", img, extension=".png"))


def server_version_string() -> str:
    """What `asvsim serve` prints at start."""
    return f"asvsim {__version__} (ASVSim RPC API version {SERVER_VERSION})"
