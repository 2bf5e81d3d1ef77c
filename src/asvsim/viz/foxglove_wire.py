"""Foxglove protobuf messages built as bytes, from arrays and byte templates.

`McapSink` writes the per-sample messages this way instead of one SDK object per field: the
protobuf wire format is simple (key bytes, varints, 8-byte little-endian doubles, length-prefixed
sub-messages), and the messages of a run repeat the same shape, so each is a template of constant
bytes where only the timestamp and the doubles (poses, sizes) change. Repeated primitives (the
vessels' cubes) are rows of one template filled from (N, k) float64 arrays in one NumPy pass.

All double fields of a template are written, zeros too (a decoder reads the same values as from
the SDK's encoding, which leaves zeros out). Field numbers are those of the Foxglove schemas
(`foxglove.messages.<Name>.get_schema()`); the tests decode these bytes with those schemas.
"""

from __future__ import annotations

import struct
import sys
from collections.abc import Sequence
from functools import cache, lru_cache
from typing import Any

import numpy as np
from numba import njit

#: Doubles are written as the host's bytes (little-endian, as protobuf has them) where that holds.
_LITTLE = sys.byteorder == "little"
#: A double field's value slot in a layout.
SLOT = None
Layout = list[bytes | None]

_VARINT, _DOUBLE, _LEN, _FIXED32 = 0, 1, 2, 5  # wire types

#: google.protobuf.Timestamp / Log.Level / PackedElementField.NumericType values.
LOG_INFO, LOG_WARNING = 2, 3
UINT8, FLOAT32 = 1, 7


def varint(n: int) -> bytes:
    """Protobuf base-128 varint of an integer >= 0."""
    if n < 0x80:
        return bytes((n,))
    out = bytearray()
    while n >= 0x80:
        out.append((n & 0x7F) | 0x80)
        n >>= 7
    out.append(n)
    return bytes(out)


@cache
def key(field: int, wire: int) -> bytes:
    """The key of field number `field` with wire type `wire` (kept: the schemas have few)."""
    return varint((field << 3) | wire)


def ld(field: int, payload: bytes) -> bytes:
    """A length-delimited field: sub-message, string or bytes."""
    return key(field, _LEN) + varint(len(payload)) + payload


@lru_cache(maxsize=256)
def text(field: int, value: str) -> bytes:
    """A string field (UTF-8); the last ones kept (frame ids, formats, names repeat every sample)."""
    return ld(field, value.encode("utf-8"))


def enum(field: int, value: int) -> bytes:
    """A varint field (enum, bool, uint32 >= 0), written also when 0."""
    return key(field, _VARINT) + varint(int(value))


def fixed32(field: int, value: int) -> bytes:
    """A fixed32 field (the schemas' offsets, strides and line numbers), written also when 0."""
    return key(field, _FIXED32) + struct.pack("<I", int(value))


@lru_cache(maxsize=16)
def timestamp(field: int, ns: int) -> bytes:
    """A google.protobuf.Timestamp field of `ns` nanoseconds (>= 0).

    The last ones are kept: the messages of one sample share their timestamp.
    """
    sec, nsec = divmod(int(ns), 1_000_000_000)
    return ld(field, b"\x08" + varint(sec) + b"\x10" + varint(nsec))


# ---- layouts: constant bytes and double slots ------------------------------------------------------


def doubles(*fields: int) -> Layout:
    """Double fields `fields` (in this order), each a slot."""
    out: Layout = []
    for f in fields:
        out += [key(f, _DOUBLE), SLOT]
    return out


def size(layout: Layout) -> int:
    """Bytes of a layout once filled."""
    return sum(8 if p is None else len(p) for p in layout)


def sub(field: int, layout: Layout) -> Layout:
    """`layout` as the sub-message field `field`."""
    return [key(field, _LEN) + varint(size(layout)), *layout]


def vector3(field: int) -> Layout:
    """foxglove.Vector3 / Point3 (x, y, z)."""
    return sub(field, doubles(1, 2, 3))


def quaternion(field: int) -> Layout:
    """foxglove.Quaternion (x, y, z, w); foxglove.Color (r, g, b, a) has the same layout."""
    return sub(field, doubles(1, 2, 3, 4))


def pose(field: int) -> Layout:
    """foxglove.Pose: position (x, y, z), orientation (x, y, z, w): 7 slots."""
    return sub(field, vector3(1) + quaternion(2))


class Template:
    """A layout compiled for filling: `one(*values)` for one message, `rows(values)` for N in a row.

    Args:
        layout: constant bytes and `SLOT`s (doubles), in wire order.
    """

    def __init__(self, layout: Layout) -> None:
        merged: list[bytes | None] = []
        for p in layout:
            if p is not None and merged and merged[-1] is not None:
                merged[-1] = merged[-1] + p
            else:
                merged.append(p)
        self.slots = sum(p is None for p in merged)
        fmt = "<" + "".join("d" if p is None else f"{len(p)}s" for p in merged)
        self._struct = struct.Struct(fmt)
        self._args: list[Any] = [p for p in merged]
        self._where = [k for k, p in enumerate(merged) if p is None]
        self.size = self._struct.size
        row = np.zeros(self.size, np.uint8)
        pos: list[int] = []
        at = 0
        for p in merged:
            if p is None:
                pos += range(at, at + 8)
                at += 8
            else:
                row[at : at + len(p)] = np.frombuffer(p, np.uint8)
                at += len(p)
        self.row = row
        self.pos = np.asarray(pos, np.intp)

    def one(self, *values: float) -> bytes:
        """The bytes with the slots set to `values` (as many as slots), in order."""
        args = self._args.copy()
        for k, v in zip(self._where, values, strict=True):
            args[k] = v
        return self._struct.pack(*args)

    def rows(self, values: np.ndarray) -> bytes:
        """N filled copies one after another, row k from values[k] ((N, slots) float64)."""
        v = np.ascontiguousarray(values, dtype="<f8").reshape(-1, self.slots)
        out = np.tile(self.row, (len(v), 1))
        out[:, self.pos] = v.view(np.uint8).reshape(len(v), -1)
        return out.tobytes()


# ---- the messages -----------------------------------------------------------------------------------


@cache
def schema(name: str) -> Any:
    """The `foxglove.Schema` of message `name` ("PointCloud", ...), as the SDK's typed channels have it."""
    import foxglove

    return getattr(foxglove.messages, name).get_schema()


#: FrameTransform after its timestamp and frame ids: translation (3 slots), rotation (4 slots).
_TRANSFORM = Template(vector3(4) + quaternion(5))
#: PoseInFrame's pose (7 slots).
_POSE = Template(pose(3))
#: One cube of a SceneEntity (field 8): pose (7), size (3), colour (4) = 14 slots.
CUBE = Template(sub(8, pose(1) + vector3(2) + quaternion(3)))
#: LocationFix latitude, longitude, altitude.
_FIX = Template(doubles(1, 2, 3))


def frame_transforms(ns: int, parent: str, child: str, xyz: Sequence[float], q_xyzw: Sequence[float]) -> bytes:
    """foxglove.FrameTransforms with one transform (translation m, rotation quaternion x, y, z, w)."""
    body = timestamp(1, ns) + text(2, parent) + text(3, child) + _TRANSFORM.one(*xyz, *q_xyzw)
    return ld(1, body)


def pose_in_frame(ns: int, frame_id: str, xyz: Sequence[float], q_xyzw: Sequence[float]) -> bytes:
    """foxglove.PoseInFrame."""
    return timestamp(1, ns) + text(2, frame_id) + _POSE.one(*xyz, *q_xyzw)


def cube_rows(centre: np.ndarray, size_m: np.ndarray, psi: np.ndarray, rgba: np.ndarray) -> bytes:
    """N `CubePrimitive`s as SceneEntity cube fields (`CUBE` rows, filled in one compiled pass).

    centre (N, 3) m, size_m (N, 3) m, psi (N,) yaw about z, rad, rgba (N, 4) colours in [0, 1].
    """
    if not _LITTLE:
        v = np.c_[centre, np.zeros((len(psi), 2)), np.sin(0.5 * psi), np.cos(0.5 * psi), size_m, rgba]
        return CUBE.rows(v)
    return _cube_rows(np.ascontiguousarray(centre, float), np.ascontiguousarray(size_m, float),
                      np.ascontiguousarray(psi, float), np.ascontiguousarray(rgba, float), CUBE.row,
                      CUBE.pos).tobytes()  # fmt: skip


@njit(cache=True, nogil=True)
def _cube_rows(
    centre: np.ndarray, size_m: np.ndarray, psi: np.ndarray, rgba: np.ndarray, row: np.ndarray, pos: np.ndarray
) -> np.ndarray:  # pragma: no cover - compiled
    """`CUBE.rows` of the 14 slots (centre, quaternion (0, 0, sin psi/2, cos psi/2), size, colour)."""
    n = psi.shape[0]
    out = np.empty((n, row.shape[0]), np.uint8)
    v = np.empty(14)
    vb = v.view(np.uint8)
    for k in range(n):
        out[k, :] = row
        v[0], v[1], v[2] = centre[k, 0], centre[k, 1], centre[k, 2]
        v[3], v[4] = 0.0, 0.0
        v[5], v[6] = np.sin(0.5 * psi[k]), np.cos(0.5 * psi[k])
        v[7], v[8], v[9] = size_m[k, 0], size_m[k, 1], size_m[k, 2]
        v[10], v[11], v[12], v[13] = rgba[k, 0], rgba[k, 1], rgba[k, 2], rgba[k, 3]
        for j in range(pos.shape[0]):
            out[k, pos[j]] = vb[j]
    return out


def scene_update(ns: int, frame_id: str, entity_id: str, primitives: bytes) -> bytes:
    """foxglove.SceneUpdate with one SceneEntity holding the encoded `primitives` fields."""
    return ld(2, timestamp(1, ns) + text(2, frame_id) + text(3, entity_id) + primitives)


def point_cloud_head(frame_id: str, fields: Sequence[tuple[str, int, int]], stride: int) -> bytes:
    """The constant part of a foxglove.PointCloud after its timestamp.

    The frame, the identity pose, the point stride and the PackedElementFields (name, byte offset,
    numeric type).
    """
    out = text(2, frame_id) + Template(pose(3)).one(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0) + fixed32(4, stride)
    for name, offset, kind in fields:
        out += ld(5, text(1, name) + fixed32(2, offset) + enum(3, kind))
    return out


def point_cloud(ns: int, head: bytes, data: bytes) -> bytes:
    """foxglove.PointCloud: timestamp, the constant `head` (`point_cloud_head`) and the point bytes."""
    return b"".join((timestamp(1, ns), head, key(6, _LEN), varint(len(data)), data))  # `data` copied once


def compressed_image(ns: int, frame_id: str, data: bytes, fmt: str) -> bytes:
    """foxglove.CompressedImage (data: the encoded picture, fmt: "jpeg" or "png")."""
    return b"".join((timestamp(1, ns), ld(2, data), text(3, fmt), text(4, frame_id)))


def location_fix(ns: int, frame_id: str, latitude: float, longitude: float, altitude: float) -> bytes:
    """foxglove.LocationFix (deg, deg, m; no covariance)."""
    return _FIX.one(latitude, longitude, altitude) + timestamp(6, ns) + text(7, frame_id)


def log(ns: int, level: int, message: str, name: str) -> bytes:
    """foxglove.Log (file "" and line 0)."""
    return timestamp(1, ns) + enum(2, level) + text(3, message) + text(4, name) + text(5, "") + fixed32(6, 0)
