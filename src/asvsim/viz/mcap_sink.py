"""Recording runs as MCAP with Foxglove schemas (`foxglove-sdk`), for Foxglove and Lichtblick.

Topics (log times are simulation time in nanoseconds from the run's start):

    /tf_static            foxglove.FrameTransforms  map (ENU, z up) -> world_ned, once
    /tf                   foxglove.FrameTransforms  world_ned -> each vessel's body frame (x fwd, y stbd, z down)
    /scene/static         foxglove.SceneUpdate      the world's objects as prisms in class colours, once
    /scene/vessels        foxglove.SceneUpdate      vessels and traffic as oriented boxes at their poses
    /<ego>/pose           foxglove.PoseInFrame      the ego's pose in world_ned
    /<ego>/lidar          foxglove.PointCloud       LiDAR returns in world_ned: x, y, z (float32), semantic (uint8)
    /<ego>/radar          foxglove.CompressedImage  radar display (JPEG, at most 512 px)
    /<ego>/camera/<name>  foxglove.CompressedImage  camera RGB (PNG)
    /<ego>/gnss           foxglove.LocationFix      GNSS fix (each fix once)
    /events               foxglove.Log              collisions (warning), waypoints reached and other events (info)
    /asvsim/scene         JSON                      the map as `asvsim.viz.codec.scene_to_json`, once
    /asvsim/frame         JSON                      each frame as `asvsim.viz.codec.frame_to_json` (for replay)

The messages written once are the SDK's message objects; the per-sample ones are built as protobuf
bytes from arrays and templates (`asvsim.viz.foxglove_wire`) and logged on channels with the SDK's
schemas for those messages, so a reader sees the same schemas and decodes the same values. The
LiDAR records, hull boxes, hull colours and the radar picture and its JPEG are made once per sample
for all sinks (`Capture`). Chunks are LZ4-compressed on the writing thread by default (`compression`).
"""

from __future__ import annotations

import io
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from asvsim.viz import foxglove_wire as wire
from asvsim.viz import palette
from asvsim.viz.codec import scene_to_json
from asvsim.viz.frame_json import FrameText
from asvsim.viz.kernels import POINT
from asvsim.viz.recorder import Capture, NewData
from asvsim.world.scene import Scene, SceneObject, extrude

#: map (ENU) -> world_ned: a half turn about (1, 1, 0) / sqrt(2) (x, y, z, w).
NED_IN_ENU_XYZW = (math.sqrt(0.5), math.sqrt(0.5), 0.0, 0.0)
WORLD_FRAME = "world_ned"
#: One LiDAR point of the point cloud: x, y, z (float32, world NED), semantic class (uint8), padding.
_POINT = POINT
#: Its PackedElementFields: name, byte offset, numeric type.
CLOUD_FIELDS = (("x", 0, wire.FLOAT32), ("y", 4, wire.FLOAT32), ("z", 8, wire.FLOAT32), ("semantic", 12, wire.UINT8))
#: Chunk compression of recordings (readers: the `mcap` package, Foxglove, Lichtblick).
COMPRESSION = "lz4"
#: Schema names of the JSON topics.
JSON_SCHEMAS = {"/asvsim/scene": "asvsim.Scene", "/asvsim/frame": "asvsim.Frame"}


def _png(rgb: np.ndarray) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgb)).save(buf, format="PNG", compress_level=1)
    return buf.getvalue()


class McapSink:
    """Writes captures to an MCAP file (radar pictures as JPEG: `uses_radar_jpeg`).

    Args:
        scene: the world (written once at the start).
        path: the .mcap file; an existing file is refused unless `overwrite`.
        t0_s: simulation time of the run's start, s (log times count from it).
        overwrite: replace an existing file.
        compression: of the file's chunks, "lz4", "zstd" (smaller, more CPU) or "none".
    """

    def __init__(
        self,
        scene: Scene,
        path: str | os.PathLike,
        *,
        t0_s: float = 0.0,
        overwrite: bool = False,
        compression: str = COMPRESSION,
    ) -> None:
        import foxglove
        from foxglove import channels as ch
        from foxglove.mcap import MCAPCompression, MCAPWriteOptions

        from asvsim.viz.video import check_writable

        kinds = {"zstd": MCAPCompression.Zstd, "lz4": MCAPCompression.Lz4, "none": None}
        if compression not in kinds:
            raise ValueError(f"mcap compression: must be one of {sorted(kinds)}, got {compression!r}")
        self.path = check_writable(path)
        if self.path.exists() and not overwrite:
            raise ValueError(f"mcap path {str(path)!r} exists; choose another file or remove it")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._t0 = float(t0_s)
        self.uses_radar_jpeg = True  # the recorder makes the radar JPEGs beside the simulation
        self._ctx = foxglove.Context()
        # compressed on the writing thread: the SDK's zstd worker threads cost more CPU in all
        options = MCAPWriteOptions(compression=kinds[compression], compression_threads=0)
        self._writer: Any = foxglove.open_mcap(self.path, allow_overwrite=overwrite, context=self._ctx,
                                               writer_options=options)  # fmt: skip
        self._ch = ch
        self._fg = foxglove
        self._channels: dict[str, Any] = {}
        self._bases: dict[str, Any] = {}
        self.messages = 0
        self._is_new = NewData()
        self._style_key: np.ndarray | None = None
        self._style = np.zeros((0, 4))
        self._frame_text = FrameText()
        self._frame_base: Any = None
        self._cloud_head = wire.point_cloud_head(WORLD_FRAME, CLOUD_FIELDS, _POINT.itemsize)
        self._write_static(scene)

    # ---- channels and messages ---------------------------------------------------------------
    def _channel(self, kind: str, topic: str) -> Any:
        key = f"{kind}:{topic}"
        if key not in self._channels:
            if kind == "json":
                name = JSON_SCHEMAS[topic]
                schema = self._fg.Schema(name=name, encoding="jsonschema", data=b'{"type": "object"}')
                self._channels[key] = self._fg.Channel(topic, message_encoding="json", schema=schema, context=self._ctx)
            else:
                self._channels[key] = getattr(self._ch, f"{kind}Channel")(topic, context=self._ctx)
        return self._channels[key]

    def _log(self, kind: str, topic: str, msg: Any, t_s: float) -> None:
        self._channel(kind, topic).log(msg, log_time=self._ns(t_s))
        self.messages += 1

    def _ns(self, t_s: float) -> int:
        return max(0, int(round((t_s - self._t0) * 1e9)))

    def _stamp(self, t_s: float) -> Any:
        ns = self._ns(t_s)
        return self._fg.messages.Timestamp(sec=ns // 1_000_000_000, nsec=ns % 1_000_000_000)

    def _yaw(self, psi: float) -> Any:
        """The rotation about world z (down) by the heading psi, rad."""
        return self._fg.messages.Quaternion(x=0.0, y=0.0, z=math.sin(psi / 2), w=math.cos(psi / 2))

    def _pose(self, x: float = 0.0, y: float = 0.0, z: float = 0.0, psi: float = 0.0) -> Any:
        m = self._fg.messages
        return m.Pose(position=m.Vector3(x=x, y=y, z=z), orientation=self._yaw(psi))

    def _prism(self, o: SceneObject, colour: palette.RGB, t_s: float) -> Any:
        """A scene entity: the object's footprint extruded over its z range, as a triangle list."""
        m = self._fg.messages
        z_top, z_bottom = float(o.z_top), float(o.z_bottom)
        if not z_top < z_bottom:
            z_bottom = z_top + 0.1
        mesh = extrude(np.asarray(o.footprint_n, float), z_top, z_bottom, 0, o.holes_n)
        tri = mesh.vertices_n[mesh.triangles.reshape(-1)]
        points = [m.Point3(x=x, y=y, z=z) for x, y, z in tri.tolist()]
        r, g, b = (c / 255.0 for c in colour)
        return m.SceneEntity(
            timestamp=self._stamp(t_s),
            frame_id=WORLD_FRAME,
            id=o.name,
            triangles=[m.TriangleListPrimitive(pose=self._pose(), points=points, color=m.Color(r=r, g=g, b=b, a=1.0))],
        )

    def _write_static(self, scene: Scene) -> None:
        m = self._fg.messages
        t = self._t0
        qx, qy, qz, qw = NED_IN_ENU_XYZW
        tf = m.FrameTransform(
            timestamp=self._stamp(t), parent_frame_id="map", child_frame_id=WORLD_FRAME,
            translation=m.Vector3(x=0.0, y=0.0, z=0.0), rotation=m.Quaternion(x=qx, y=qy, z=qz, w=qw),
        )  # fmt: skip
        self._log("FrameTransforms", "/tf_static", m.FrameTransforms(transforms=[tf]), t)
        entities = [
            self._prism(o, palette.class_colour(o.semantic), t) for o in scene.objects if len(o.footprint_n) >= 3
        ]
        self._log("SceneUpdate", "/scene/static", m.SceneUpdate(entities=entities), t)
        self._log("json", "/asvsim/scene", scene_to_json(scene), t)

    # ---- one capture ------------------------------------------------------------------------
    def _raw(self, name: str, topic: str) -> Any:
        """The channel of `topic` for protobuf bytes of Foxglove message `name` (its SDK schema)."""
        c = self._channels.get(topic)
        if c is None:
            c = self._channels[topic] = self._fg.Channel(
                topic, message_encoding="protobuf", schema=wire.schema(name), context=self._ctx
            )
        return c

    def _send(self, name: str, topic: str, data: bytes, ns: int) -> None:
        """Log the protobuf bytes of one Foxglove message `name` on `topic` at `ns` (the channel's base kept)."""
        base = self._bases.get(topic)
        if base is None:
            base = self._bases[topic] = self._raw(name, topic).base
        base.log(data, ns, None)
        self.messages += 1

    def _rgba(self, capture: Capture) -> np.ndarray:
        """(N, 4) colours in [0, 1] of the capture's hulls (kept while the style is the same)."""
        colours = capture.hull_style[0]
        if colours is not self._style_key:
            rgba = np.ones((len(colours), 4))
            rgba[:, :3] = colours / 255.0
            self._style_key, self._style = colours, rgba
        return self._style

    def write(self, capture: Capture) -> None:
        """Log one capture on every topic that has data (messages built as bytes: `foxglove_wire`)."""
        f = capture.frame
        t = f.time_s
        ns = self._ns(t)
        ego = f.ego_name
        x, y, psi = np.asarray(f.ego_eta_n[:3], float).tolist()
        q = (0.0, 0.0, math.sin(psi / 2), math.cos(psi / 2))
        self._send("FrameTransforms", "/tf", wire.frame_transforms(ns, WORLD_FRAME, ego, (x, y, 0.0), q), ns)
        boxes = capture.boxes
        cubes = wire.cube_rows(boxes.centre_n, boxes.size_m, boxes.psi_rad, self._rgba(capture)) if f.hulls else b""
        self._send("SceneUpdate", "/scene/vessels", wire.scene_update(ns, WORLD_FRAME, "vessels", cubes), ns)
        self._send("PoseInFrame", f"/{ego}/pose", wire.pose_in_frame(ns, WORLD_FRAME, (x, y, 0.0), q), ns)
        lidar = capture.lidar
        if lidar is not None and self._is_new("lidar", lidar):
            data = capture.lidar_packed or b""
            self._send("PointCloud", f"/{ego}/lidar", wire.point_cloud(ns, self._cloud_head, data), ns)
        if self._is_new("radar", capture.radar):
            jpeg = capture.radar_jpeg
            if jpeg is not None:
                self._send("CompressedImage", f"/{ego}/radar", wire.compressed_image(ns, ego, jpeg, "jpeg"), ns)
        for name, cam in capture.cameras.items():
            if cam.rgb is None or not self._is_new(f"camera/{name}", cam):
                continue
            img = wire.compressed_image(ns, f"{ego}/{name}", _png(cam.rgb), "png")
            self._send("CompressedImage", f"/{ego}/camera/{name}", img, ns)
        g = capture.gnss
        if g is not None and self._is_new("gnss", g):
            fix = wire.location_fix(ns, ego, float(np.ravel(g.latitude_deg)[0]), float(np.ravel(g.longitude_deg)[0]),
                                    float(np.ravel(g.altitude_m)[0]))  # fmt: skip
            self._send("LocationFix", f"/{ego}/gnss", fix, ns)
        for text in capture.events:
            level = wire.LOG_WARNING if text.startswith("collision") else wire.LOG_INFO
            self._send("Log", "/events", wire.log(ns, level, text, "asvsim"), ns)
        if self._frame_base is None:
            self._frame_base = self._channel("json", "/asvsim/frame").base
        self._frame_base.log(self._frame_text(f).encode("utf-8"), ns, None)
        self.messages += 1

    def flush(self) -> None:
        """Write the open chunk to the file (the file is complete only after `close`)."""
        if self._writer is not None:
            self._writer.flush()

    def close(self) -> None:
        """Finish the file."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None


def read_topics(path: str | os.PathLike) -> dict[str, tuple[str, int]]:
    """Topic -> (schema name, message count) of an MCAP file (read with the `mcap` reader)."""
    from mcap.reader import make_reader

    out: dict[str, tuple[str, int]] = {}
    with open(Path(path), "rb") as fh:
        for schema, channel, _msg in make_reader(fh).iter_messages():
            name, n = out.get(channel.topic, (schema.name if schema else "", 0))
            out[channel.topic] = (name, n + 1)
    return out
