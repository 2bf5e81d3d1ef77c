"""Helpers with the names of the original client's ``utils`` (angles, image decoding, files)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from asvsim.client.types import Quaternionr


def to_quaternion(pitch: float, roll: float, yaw: float) -> Quaternionr:
    """Quaternion of a Z-Y-X rotation (rad); argument order (pitch, roll, yaw) as in AirSim."""
    cy, sy = math.cos(yaw * 0.5), math.sin(yaw * 0.5)
    cr, sr = math.cos(roll * 0.5), math.sin(roll * 0.5)
    cp, sp = math.cos(pitch * 0.5), math.sin(pitch * 0.5)
    return Quaternionr(
        x_val=cy * sr * cp - sy * cr * sp,
        y_val=cy * cr * sp + sy * sr * cp,
        z_val=sy * cr * cp - cy * sr * sp,
        w_val=cy * cr * cp + sy * sr * sp,
    )


def to_eularian_angles(q: Quaternionr) -> tuple[float, float, float]:
    """(pitch, roll, yaw) in rad of a quaternion (the inverse of `to_quaternion`)."""
    z, y, x, w = q.z_val, q.y_val, q.x_val, q.w_val
    ysqr = y * y
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + ysqr))
    t2 = max(-1.0, min(1.0, 2.0 * (w * y - z * x)))
    pitch = math.asin(t2)
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (ysqr + z * z))
    return pitch, roll, yaw


def string_to_uint8_array(bstr: bytes) -> np.ndarray:
    """Image bytes as a flat uint8 array."""
    return np.frombuffer(bstr, dtype=np.uint8)


def string_to_float_array(bstr: bytes) -> np.ndarray:
    """Bytes as a flat float32 array."""
    return np.frombuffer(bstr, dtype=np.float32)


def list_to_2d_float_array(flst: Any, width: int, height: int) -> np.ndarray:
    """A flat float list (e.g. `ImageResponse.image_data_float`) as a (height, width) array."""
    return np.reshape(np.asarray(flst, dtype=np.float32), (height, width))


def get_pfm_array(response: Any) -> np.ndarray:
    """The float image of a response as (height, width)."""
    return list_to_2d_float_array(response.image_data_float, response.width, response.height)


def write_file(filename: str | Path, bstr: bytes) -> None:
    """Write bytes to a file."""
    Path(filename).write_bytes(bstr)


def write_png(filename: str | Path, image: np.ndarray) -> None:
    """Write an (H, W, 3) or (H, W) uint8 array as PNG."""
    import imageio.v3 as iio

    iio.imwrite(str(filename), np.asarray(image, dtype=np.uint8), extension=".png")


def segmentation_colormap(n: int = 65536) -> np.ndarray:
    """(n, 3) uint8: row i is the instance-segmentation colour of object i, as the server paints it."""
    from asvsim.sensors.camera.sensor import segmentation_colormap as _colormap

    return np.array(_colormap(n), dtype=np.int32)
