"""The Foxglove messages `McapSink` builds as bytes decode, with the Foxglove protobuf schemas, to
the values they were built from and to the messages the Foxglove SDK encodes itself."""

from __future__ import annotations

import functools
import math

import foxglove
import numpy as np
import pytest
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

from asvsim.viz import foxglove_wire as wire
from asvsim.viz.kernels import POINT, packed_points

m = foxglove.messages


@functools.cache
def decoder(name: str):
    """The protobuf class of foxglove.<name>, built from the SDK's schema (a FileDescriptorSet)."""
    schema = wire.schema(name)
    assert schema.name == f"foxglove.{name}" and schema.encoding == "protobuf"
    pool = descriptor_pool.DescriptorPool()
    for f in descriptor_pb2.FileDescriptorSet.FromString(schema.data).file:
        pool.Add(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(schema.name))


def decode(name: str, data: bytes):
    msg = decoder(name)()
    msg.ParseFromString(data)
    return msg


def stamp(ns: int):
    return m.Timestamp(sec=ns // 1_000_000_000, nsec=ns % 1_000_000_000)


def test_varints_are_base_128_little_groups():
    assert wire.varint(0) == b"\x00" and wire.varint(1) == b"\x01" and wire.varint(127) == b"\x7f"
    assert wire.varint(128) == b"\x80\x01" and wire.varint(300) == b"\xac\x02"
    big = 12_345_678_901_234
    got = sum((b & 0x7F) << (7 * k) for k, b in enumerate(wire.varint(big)))
    assert got == big


@pytest.mark.parametrize("ns", [0, 1, 999_999_999, 1_000_000_000, 61_234_567_891])
def test_frame_transforms_and_pose_decode_to_their_values_and_to_the_sdks_message(ns):
    q = (0.0, 0.0, math.sin(0.35), math.cos(0.35))
    got = decode("FrameTransforms", wire.frame_transforms(ns, "world_ned", "ego", (12.5, -3.25, 0.0), q))
    tf = got.transforms[0]
    assert (tf.timestamp.seconds, tf.timestamp.nanos) == divmod(ns, 1_000_000_000)
    assert (tf.parent_frame_id, tf.child_frame_id) == ("world_ned", "ego")
    assert (tf.translation.x, tf.translation.y, tf.translation.z) == (12.5, -3.25, 0.0)
    assert (tf.rotation.x, tf.rotation.y, tf.rotation.z, tf.rotation.w) == q
    rot = m.Quaternion(x=q[0], y=q[1], z=q[2], w=q[3])
    sdk = m.FrameTransforms(transforms=[m.FrameTransform(
        timestamp=stamp(ns), parent_frame_id="world_ned", child_frame_id="ego",
        translation=m.Vector3(x=12.5, y=-3.25, z=0.0), rotation=rot)])  # fmt: skip
    assert got == decode("FrameTransforms", sdk.encode())

    pose = decode("PoseInFrame", wire.pose_in_frame(ns, "world_ned", (1.0, 2.0, 3.0), q))
    sdk_pose = m.PoseInFrame(timestamp=stamp(ns), frame_id="world_ned", pose=m.Pose(
        position=m.Vector3(x=1.0, y=2.0, z=3.0), orientation=m.Quaternion(x=q[0], y=q[1], z=q[2], w=q[3])))  # fmt: skip
    assert pose == decode("PoseInFrame", sdk_pose.encode())
    assert pose.pose.position.z == 3.0 and pose.frame_id == "world_ned"


def test_scene_update_cubes_decode_to_the_arrays_they_came_from():
    rng = np.random.default_rng(1)
    n = 9
    centre, size, psi = rng.normal(0, 100, (n, 3)), rng.uniform(0.5, 40, (n, 3)), rng.uniform(-4, 4, n)
    rgba = np.c_[rng.random((n, 3)), np.ones(n)]
    data = wire.scene_update(1_500_000_000, "world_ned", "vessels", wire.cube_rows(centre, size, psi, rgba))
    got = decode("SceneUpdate", data)
    (entity,) = got.entities
    assert (entity.frame_id, entity.id, entity.timestamp.seconds, entity.timestamp.nanos) == ("world_ned", "vessels", 1,
                                                                                             500_000_000)  # fmt: skip
    assert len(entity.cubes) == n
    for k, c in enumerate(entity.cubes):
        assert (c.pose.position.x, c.pose.position.y, c.pose.position.z) == tuple(centre[k])
        o = c.pose.orientation
        assert (o.x, o.y, o.z, o.w) == (0.0, 0.0, math.sin(0.5 * psi[k]), math.cos(0.5 * psi[k]))
        assert (c.size.x, c.size.y, c.size.z) == tuple(size[k])
        assert (c.color.r, c.color.g, c.color.b, c.color.a) == tuple(rgba[k])
    # the same as the SDK's message with the same values
    cubes = [m.CubePrimitive(
        pose=m.Pose(position=m.Vector3(x=x, y=y, z=z), orientation=m.Quaternion(x=0.0, y=0.0, z=math.sin(0.5 * a),
                                                                                w=math.cos(0.5 * a))),
        size=m.Vector3(x=sx, y=sy, z=sz), color=m.Color(r=r, g=g, b=b, a=al))
        for (x, y, z), (sx, sy, sz), a, (r, g, b, al) in zip(centre.tolist(), size.tolist(), psi.tolist(),
                                                              rgba.tolist(), strict=True)]  # fmt: skip
    sdk = m.SceneUpdate(entities=[m.SceneEntity(timestamp=stamp(1_500_000_000), frame_id="world_ned", id="vessels",
                                                cubes=cubes)])  # fmt: skip
    assert got == decode("SceneUpdate", sdk.encode())
    empty = decode("SceneUpdate", wire.scene_update(0, "world_ned", "vessels", b""))
    assert len(empty.entities) == 1 and len(empty.entities[0].cubes) == 0


def test_point_cloud_fields_and_data_decode_to_the_lidar_arrays():
    from asvsim.viz.mcap_sink import CLOUD_FIELDS

    rng = np.random.default_rng(4)
    pts = rng.normal(0, 80, (2048, 3))
    pts[rng.random(2048) < 0.5] = np.nan
    sem = rng.integers(0, 14, 2048).astype(np.uint8)
    head = wire.point_cloud_head("world_ned", CLOUD_FIELDS, POINT.itemsize)
    got = decode("PointCloud", wire.point_cloud(2_000_000_000, head, packed_points(pts, sem)))
    assert got.frame_id == "world_ned" and got.point_stride == 16 and got.timestamp.seconds == 2
    assert (got.pose.orientation.w, got.pose.position.x) == (1.0, 0.0)
    f32, u8 = int(m.PackedElementFieldNumericType.Float32), int(m.PackedElementFieldNumericType.Uint8)
    assert [(f.name, f.offset, f.type) for f in got.fields] == [("x", 0, f32), ("y", 4, f32), ("z", 8, f32),
                                                                ("semantic", 12, u8)]  # fmt: skip
    raw = np.frombuffer(got.data, np.uint8).reshape(-1, got.point_stride)
    ok = np.isfinite(pts).all(axis=1)
    for f in got.fields:
        kind = "<f4" if f.type == f32 else "u1"
        col = raw[:, f.offset : f.offset + np.dtype(kind).itemsize].copy().view(kind).ravel()
        want = sem[ok] if f.name == "semantic" else pts[ok, "xyz".index(f.name)].astype(np.float32)
        np.testing.assert_array_equal(col, want)
    fields = [m.PackedElementField(name=n, offset=o, type=m.PackedElementFieldNumericType.Float32 if t == wire.FLOAT32
                                   else m.PackedElementFieldNumericType.Uint8) for n, o, t in CLOUD_FIELDS]  # fmt: skip
    sdk = m.PointCloud(timestamp=stamp(2_000_000_000), frame_id="world_ned", pose=m.Pose(
        position=m.Vector3(x=0.0, y=0.0, z=0.0), orientation=m.Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)),
        point_stride=16, fields=fields, data=packed_points(pts, sem))  # fmt: skip
    assert got == decode("PointCloud", sdk.encode())


def test_image_fix_and_log_decode_to_the_sdks_messages():
    img = decode("CompressedImage", wire.compressed_image(7, "ego/cam", b"\xff\xd8 jpeg bytes", "jpeg"))
    assert img == decode("CompressedImage", m.CompressedImage(timestamp=stamp(7), frame_id="ego/cam",
                                                              data=b"\xff\xd8 jpeg bytes", format="jpeg").encode())
    fix = decode("LocationFix", wire.location_fix(3_000_000_001, "ego", 59.91, 10.75, -1.5))
    assert fix == decode("LocationFix", m.LocationFix(timestamp=stamp(3_000_000_001), frame_id="ego", latitude=59.91,
                                                      longitude=10.75, altitude=-1.5).encode())
    assert (fix.latitude, fix.longitude, fix.altitude) == (59.91, 10.75, -1.5)
    for level, sdk_level in ((wire.LOG_INFO, m.LogLevel.Info), (wire.LOG_WARNING, m.LogLevel.Warning)):
        log = decode("Log", wire.log(5, level, "collision of ego with quay", "asvsim"))
        sdk = m.Log(timestamp=stamp(5), level=sdk_level, message="collision of ego with quay", name="asvsim", file="",
                    line=0)  # fmt: skip
        assert log == decode("Log", sdk.encode())


def test_templates_fill_their_slots_in_order():
    t = wire.Template(wire.vector3(1) + wire.doubles(2))
    assert t.slots == 4 and t.size == 2 + 27 + 9
    one = t.one(1.0, 2.0, 3.0, 4.0)
    assert t.rows(np.array([[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]])) == one + t.one(5.0, 6.0, 7.0, 8.0)
    with pytest.raises(ValueError):
        t.one(1.0, 2.0)
