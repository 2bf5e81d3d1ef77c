"""Recording runs for the Rerun viewer (`rerun-sdk`): save, spawn or serve.

Save an `.rrd`, spawn the viewer, or serve it (gRPC on 127.0.0.1 plus the web viewer) for
headless machines.

Everything is logged on the `sim_time` timeline (simulation seconds). Entity paths:

    world                       view coordinates FRD (world NED: x north, y east, z down)
    world/static/<class>        the scene's objects of one semantic class as one mesh (static)
    world/static/water          the water surface at z = 0 (static)
    world/vessels               vessels and traffic as oriented boxes, labelled with their names
    world/<ego>/trail           the ego's trail (line strip)
    world/<ego>/lidar           LiDAR returns, class ids with the class annotation context
    world/events                a marker where each event happened
    radar/<ego>                 radar display image
    camera/<ego>/<name>/rgb     camera RGB images
    camera/<ego>/<name>/depth   camera planar depth (m; sky and no return: 0, Rerun's "no depth")
    camera/<ego>/<name>/segmentation  semantic class per pixel, with the class annotation context
    plots/<ego>/motion          speed over ground (m/s), heading (deg), yaw rate (deg/s)
    plots/<ego>/commands        thrust and angle command of each thruster
    plots/<ego>/gnss            GNSS latitude and longitude (deg), altitude (m)
    plots/<ego>/imu/gyro        IMU angular velocity, body frame (rad/s)
    plots/<ego>/imu/accel       IMU specific force, body frame (m/s^2)
    plots/<ego>/planner/<name>  the run's named series (planner: chosen speed, yaw rate, cost;
                                cross-track error to the current leg, m)
    events                      collisions, waypoints reached and other events (text log)

Per-sample data (vessel boxes, LiDAR returns, the plots) are collected and sent in columns
(`send_columns`) every `batch` samples, at the first sample `FLUSH_S` wall seconds after the last
send, and at `close`: a live viewer sees them at most about a second late. Images, the trail
and events are logged as they come.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence
from functools import lru_cache
from typing import Any

import numpy as np

from asvsim.viz import palette
from asvsim.viz.kernels import POINT
from asvsim.viz.recorder import Capture, NewData
from asvsim.world.scene import Scene, SemanticClass

#: The trail (a line strip of all past positions) is logged with every TRAIL_EVERY-th capture.
TRAIL_EVERY = 10
#: Most samples collected before they are sent in columns.
BATCH = 100
#: Longest wall time collected samples wait before they are sent, s (what a live viewer lags by).
FLUSH_S = 1.0
#: Radius of the LiDAR points in the viewer, m.
LIDAR_RADIUS_M = 0.15


class _Columns:
    """One entity's rows waiting to be sent in columns: sample times and per-field row arrays.

    Fields given once per row (`unit`) are sent with one value per row; the others are
    partitioned by their rows' lengths.
    """

    def __init__(
        self, archetype: Any, unit: dict[str, Any] | None = None, finish: Callable[[dict], dict] | None = None
    ) -> None:
        self.archetype = archetype
        self.unit = dict(unit or {})
        self.finish = finish
        self.times: list[float] = []
        self.rows: dict[str, list[Any]] = {}

    def add(self, t: float, **fields: Any) -> None:
        self.times.append(t)
        for k, v in fields.items():
            self.rows.setdefault(k, []).append(v)

    def send(self, rr: Any, rec: Any, entity: str) -> None:
        if not self.times:
            return
        n = len(self.times)
        lengths = [len(v) for v in next(iter(self.rows.values()))]
        data = {k: (np.concatenate(v) if not isinstance(v[0], list) else [x for r in v for x in r])
                for k, v in self.rows.items()}  # fmt: skip
        if self.finish is not None:
            data = self.finish(data)
        columns = list(self.archetype.columns(**data).partition(lengths))
        if self.unit:
            columns += list(self.archetype.columns(**{k: [v] * n for k, v in self.unit.items()}))
        rec.send_columns(entity, indexes=[rr.TimeColumn("sim_time", duration=np.asarray(self.times))], columns=columns)
        self.times, self.rows = [], {}


class RerunSink:
    """Logs captures to a Rerun recording.

    Args:
        scene: the world (logged once, static).
        save_path: write the recording to this `.rrd` file (None: not).
        spawn: also stream to a Rerun viewer started on this machine.
        serve: also serve the recording over gRPC on 127.0.0.1 (`grpc_port`, 0: any free port) and
            the web viewer (`web_port`); `uri` and `web_url` then tell where.
        recording_id: id of the recording (the same id for the same run keeps files comparable).
        batch: most samples collected before they are sent (1: each sample at once).
    """

    def __init__(
        self,
        scene: Scene,
        *,
        save_path: str | os.PathLike | None = None,
        spawn: bool = False,
        serve: bool = False,
        grpc_port: int = 0,
        web_port: int = 0,
        recording_id: str = "asvsim-run",
        batch: int = BATCH,
    ) -> None:
        try:
            import rerun as rr
        except ImportError as exc:
            raise ValueError("Rerun recordings need the Rerun SDK: pip install 'asvsim[viz]'") from exc

        from asvsim.viz.video import check_writable

        if save_path is None and not spawn and not serve:
            raise ValueError("rerun: give a save_path, spawn=True or serve=True")
        self._rr = rr
        self.rec = rr.RecordingStream("asvsim", recording_id=recording_id)
        sinks: list[Any] = []
        self.uri: str | None = None
        self.web_url: str | None = None
        if save_path is not None:
            path = check_writable(save_path)
            path.parent.mkdir(parents=True, exist_ok=True)
            sinks.append(rr.FileSink(str(path)))
        if serve:
            server = rr.GrpcServerSink(bind_ip="127.0.0.1", port=int(grpc_port) or _free_port())
            sinks.append(server)
            self.uri = server.uri
        if sinks:
            self.rec.set_sinks(*sinks, default_blueprint=default_blueprint())
        if spawn:
            self.rec.spawn(connect=True)
        if serve:
            port = int(web_port) or _free_port()
            rr.serve_web_viewer(web_port=port, open_browser=False, connect_to=self.uri)
            self.web_url = f"http://127.0.0.1:{port}/?url={self.uri}"
        if isinstance(batch, bool) or not isinstance(batch, int) or batch < 1:
            raise ValueError(f"rerun batch: must be an integer >= 1, got {batch!r}")
        self.batch = batch
        self._is_new = NewData()
        self._plot_names: set[str] = set()
        self._captures = 0
        self._pending: dict[str, _Columns] = {}
        self._now = 0.0
        self._time_at: float | None = None
        self._waiting = 0
        self._sent_at = time.monotonic()
        self._static_classes = [int(o.semantic) for o in scene.objects]
        self._log_static(scene)

    def _log_static(self, scene: Scene) -> None:
        rr, rec = self._rr, self.rec
        rec.log("world", rr.ViewCoordinates.FRD, static=True)
        classes = rr.AnnotationContext([(int(c), c.name.lower(), palette.class_colour(c)) for c in SemanticClass])
        rec.log("world", classes, static=True)
        rec.log("camera", classes, static=True)
        mesh = scene.static_mesh()
        for cls in sorted({int(o.semantic) for o in scene.objects}):
            ids = [i for i, o in enumerate(scene.objects) if int(o.semantic) == cls]
            tri = mesh.triangles[np.isin(mesh.object_index, ids)]
            if len(tri) == 0:
                continue
            rec.log(
                f"world/static/{SemanticClass(cls).name.lower()}",
                rr.Mesh3D(
                    vertex_positions=mesh.vertices_n.astype(np.float32),
                    triangle_indices=tri,
                    albedo_factor=palette.class_colour(cls),
                ),
                static=True,
            )
        water = scene.water_mesh()
        if len(water.triangles):
            rec.log(
                "world/static/water",
                rr.Mesh3D(
                    vertex_positions=water.vertices_n.astype(np.float32),
                    triangle_indices=water.triangles,
                    albedo_factor=palette.WATER,
                ),
                static=True,
            )

    def _columns(
        self,
        entity: str,
        archetype: Any,
        unit: dict[str, Any] | None = None,
        finish: Callable[[dict], dict] | None = None,
    ) -> _Columns:
        if entity not in self._pending:
            self._pending[entity] = _Columns(archetype, unit, finish)
        return self._pending[entity]

    def _log(self, entity: str, archetype: Any) -> None:
        """`rec.log` at the current sample's time (the timeline is set once per sample, when needed)."""
        if self._time_at != self._now:
            self.rec.set_time("sim_time", duration=self._now)
            self._time_at = self._now
        self.rec.log(entity, archetype)

    def _series_names(self, entity: str, names: Sequence[str]) -> None:
        if entity not in self._plot_names:
            self._plot_names.add(entity)
            self.rec.log(entity, self._rr.SeriesLines(names=names), static=True)

    def _scalars(self, entity: str, t: float, names: Sequence[str], values: Any) -> None:
        self._series_names(entity, names)
        self._columns(entity, self._rr.Scalars).add(t, scalars=np.asarray(values, np.float64).reshape(-1))

    def write(self, capture: Capture) -> None:
        """Log one capture at its simulation time (per-sample rows go out every `batch` samples)."""
        rr = self._rr
        f = capture.frame
        ego = f.ego_name
        t = float(f.time_s)
        self._now = t
        if f.hulls:
            boxes = capture.boxes
            colours, labels = capture.hull_style
            solid = rr.components.FillMode.Solid  # "solid", without the SDK's name matching per row
            self._columns("world/vessels", rr.Boxes3D, {"fill_mode": solid}, _boxes_from_headings).add(
                t, centers=boxes.centre_n, sizes=boxes.size_m, psi=boxes.psi_rad, colors=colours,
                labels=labels,
            )  # fmt: skip
        self._captures += 1
        if f.trail_n is not None and len(f.trail_n) > 1 and self._captures % TRAIL_EVERY == 1:
            trail = np.zeros((1, len(f.trail_n), 3))  # one strip as a (1, T, 3) array: the SDK's fast path
            trail[0, :, :2] = f.trail_n
            self._log(f"world/{ego}/trail", rr.LineStrips3D(trail, colors=[palette.TRAIL]))
        if self._is_new("lidar", capture.lidar):
            rec = np.frombuffer(capture.lidar_packed or b"", dtype=POINT)  # the finite returns, float32
            self._columns(f"world/{ego}/lidar", rr.Points3D, {"radii": LIDAR_RADIUS_M}, _class_ids_u16).add(
                t, positions=rec["p"], class_ids=rec["s"]
            )
        radar = capture.radar_picture if self._is_new("radar", capture.radar) else None
        if radar is not None:
            self._log(f"radar/{ego}", rr.Image(radar))
        for name, cam in capture.cameras.items():
            if self._is_new(f"camera/{name}", cam):
                self._camera(f"camera/{ego}/{name}", cam, f)
        psi = float(f.ego_eta_n[2])
        motion = [f.speed_over_ground_mps, float(np.degrees(psi)) % 360.0, float(np.degrees(f.ego_nu_b[2]))]
        self._scalars(f"plots/{ego}/motion", t, ["SOG m/s", "heading deg", "yaw rate deg/s"], motion)
        if f.commands:
            names = _command_names(len(f.commands))
            self._scalars(f"plots/{ego}/commands", t, names, [v for pair in f.commands for v in pair])
        g = capture.gnss
        if g is not None and self._is_new("gnss", g) and getattr(g, "is_valid", True):
            fix = [np.ravel(g.latitude_deg)[0], np.ravel(g.longitude_deg)[0], np.ravel(g.altitude_m)[0]]
            self._scalars(f"plots/{ego}/gnss", t, ["latitude deg", "longitude deg", "altitude m"], fix)
        imu = capture.imu
        if imu is not None and self._is_new("imu", imu):
            gyro, accel = np.ravel(imu.angular_velocity_b)[:3], np.ravel(imu.linear_acceleration_b)[:3]
            self._scalars(f"plots/{ego}/imu/gyro", t, ["p rad/s", "q rad/s", "r rad/s"], gyro)
            self._scalars(f"plots/{ego}/imu/accel", t, ["x m/s2", "y m/s2", "z m/s2"], accel)
        for key, value in capture.values.items():
            self._scalars(f"plots/{ego}/planner/{key}", t, [key], [value])
        for text in capture.events:
            level = rr.TextLogLevel.WARN if text.startswith("collision") else rr.TextLogLevel.INFO
            self._log("events", rr.TextLog(text, level=level))
            x, y = (float(v) for v in f.ego_eta_n[:2])
            colour = (255, 64, 64) if level == rr.TextLogLevel.WARN else (64, 160, 255)
            self._log("world/events", rr.Points3D([[x, y, 0.0]], radii=1.0, labels=[text], colors=[colour]))
        self._waiting += 1
        if self._waiting >= self.batch or time.monotonic() - self._sent_at >= FLUSH_S:
            self._flush()

    def _camera(self, entity: str, cam: Any, f: Any) -> None:
        rr = self._rr
        if cam.rgb is not None:
            self._log(f"{entity}/rgb", rr.Image(cam.rgb))
        if cam.depth_planar is not None:
            d = np.asarray(cam.depth_planar, np.float32)
            self._log(f"{entity}/depth", rr.DepthImage(np.where(np.isfinite(d), d, 0.0).astype(np.float32), meter=1.0))
        if cam.ids is not None:
            classes = np.array([int(SemanticClass.SKY), int(SemanticClass.WATER), *self._static_classes,
                                *(int(h.semantic) for h in f.hulls)], np.uint16)  # fmt: skip
            ids = np.asarray(cam.ids)
            ok = (ids >= 0) & (ids < len(classes))
            seg = np.where(ok, classes[np.clip(ids, 0, len(classes) - 1)], int(SemanticClass.UNKNOWN)).astype(np.uint16)
            self._log(f"{entity}/segmentation", rr.SegmentationImage(seg))

    def _flush(self) -> None:
        for entity, cols in self._pending.items():
            cols.send(self._rr, self.rec, entity)
        self._waiting = 0
        self._sent_at = time.monotonic()

    def flush(self) -> None:
        """Send the rows collected so far and wait until the SDK has written them."""
        self._flush()
        self.rec.flush()

    def close(self) -> None:
        """Send what is collected, flush and finish the recording.

        A served viewer stays up while the process runs.
        """
        self._flush()
        self.rec.flush()
        if self.uri is None:
            self.rec.disconnect()


def default_blueprint() -> Any:
    """The viewer's layout: the 3-D world large on the left; radar, cameras and plots on the right."""
    import rerun.blueprint as rrb

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="/world", name="world"),
            rrb.Vertical(
                rrb.Spatial2DView(origin="/radar", name="radar"),
                rrb.Spatial2DView(origin="/camera", name="cameras"),
                rrb.TimeSeriesView(origin="/plots", name="plots"),
                rrb.TextLogView(origin="/events", name="events"),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def _boxes_from_headings(data: dict) -> dict:
    """The vessel rows' sizes as half sizes and headings (rad, about z down) as quaternions (x, y, z, w).

    In one pass over all rows (not per sample).
    """
    data["half_sizes"] = 0.5 * data.pop("sizes")
    psi = data.pop("psi")
    data["quaternions"] = np.c_[np.zeros((len(psi), 2)), np.sin(0.5 * psi), np.cos(0.5 * psi)]
    return data


@lru_cache(maxsize=8)
def _command_names(n: int) -> tuple[str, ...]:
    """Series names of `n` thrusters' commands: thrust_0, angle_0, thrust_1, ..."""
    return tuple(f"{q}_{k}" for k in range(n) for q in ("thrust", "angle"))


def _class_ids_u16(data: dict) -> dict:
    """The LiDAR rows' classes (uint8) as the uint16 class ids Rerun takes, in one pass over all rows."""
    data["class_ids"] = data["class_ids"].astype(np.uint16)
    return data


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def rrd_entity_paths(path: str | os.PathLike) -> dict[str, int]:
    """Entity path -> number of chunks in an `.rrd` file (read back with the Rerun SDK)."""
    from rerun.chunk import RrdReader

    out: dict[str, int] = {}
    for chunk in RrdReader(str(path)).store().stream():
        out[chunk.entity_path] = out.get(chunk.entity_path, 0) + 1
    return out
