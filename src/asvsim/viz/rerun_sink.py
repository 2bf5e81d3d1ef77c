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
    radar/<ego>                 radar display image
    camera/<ego>/<name>         camera RGB images
    plots/<ego>/motion          speed over ground (m/s), heading (deg), yaw rate (deg/s)
    plots/<ego>/commands        thrust and angle command of each thruster
    events                      collisions and other events (text log)
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from asvsim.viz import palette
from asvsim.viz.frame import hull_boxes
from asvsim.viz.panels import radar_rgb
from asvsim.viz.recorder import Capture, NewData
from asvsim.world.scene import Scene, SemanticClass

#: The trail (a line strip of all past positions) is logged with every TRAIL_EVERY-th capture.
TRAIL_EVERY = 10


class RerunSink:
    """Logs captures to a Rerun recording.

    Args:
        scene: the world (logged once, static).
        save_path: write the recording to this `.rrd` file (None: not).
        spawn: also stream to a Rerun viewer started on this machine.
        serve: also serve the recording over gRPC on 127.0.0.1 (`grpc_port`, 0: any free port) and
            the web viewer (`web_port`); `uri` and `web_url` then tell where.
        recording_id: id of the recording (the same id for the same run keeps files comparable).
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
        self._is_new = NewData()
        self._plot_names: set[str] = set()
        self._captures = 0
        self._log_static(scene)

    def _log_static(self, scene: Scene) -> None:
        rr, rec = self._rr, self.rec
        rec.log("world", rr.ViewCoordinates.FRD, static=True)
        rec.log(
            "world",
            rr.AnnotationContext([(int(c), c.name.lower(), palette.class_colour(c)) for c in SemanticClass]),
            static=True,
        )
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

    def write(self, capture: Capture) -> None:
        """Log one capture at its simulation time."""
        rr, rec = self._rr, self.rec
        f = capture.frame
        ego = f.ego_name
        rec.set_time("sim_time", duration=float(f.time_s))
        if f.hulls:
            boxes = hull_boxes(f.hulls)
            quats = np.c_[np.zeros((len(boxes.psi_rad), 2)), np.sin(0.5 * boxes.psi_rad), np.cos(0.5 * boxes.psi_rad)]
            colours = [palette.EGO if h.name == ego else palette.class_colour(h.semantic) for h in f.hulls]
            rec.log(
                "world/vessels",
                rr.Boxes3D(
                    centers=boxes.centre_n, half_sizes=0.5 * boxes.size_m, quaternions=quats,
                    colors=colours, labels=[h.name for h in f.hulls], fill_mode="solid",
                ),
            )  # fmt: skip
        self._captures += 1
        if f.trail_n is not None and len(f.trail_n) > 1 and self._captures % TRAIL_EVERY == 1:
            trail = np.c_[f.trail_n, np.zeros(len(f.trail_n))]
            rec.log(f"world/{ego}/trail", rr.LineStrips3D([trail], colors=[palette.TRAIL]))
        if self._is_new("lidar", capture.lidar):
            pts = np.asarray(capture.lidar.points_n)[0].reshape(-1, 3)
            sem = np.asarray(capture.lidar.semantic)[0].reshape(-1)
            ok = np.isfinite(pts).all(axis=1)
            rec.log(f"world/{ego}/lidar", rr.Points3D(pts[ok], class_ids=sem[ok].astype(np.uint16), radii=0.15))
        if f.radar_image is not None and self._is_new("radar", capture.radar):
            rec.log(f"radar/{ego}", rr.Image(radar_rgb(f.radar_image)))
        for name, cam in capture.cameras.items():
            if self._is_new(f"camera/{name}", cam):
                rec.log(f"camera/{ego}/{name}", rr.Image(cam.rgb))
        psi = float(f.ego_eta_n[2])
        rec.log(f"plots/{ego}/motion", rr.Scalars([f.speed_over_ground_mps, float(np.degrees(psi)) % 360.0,
                                                   float(np.degrees(f.ego_nu_b[2]))]))  # fmt: skip
        if f.commands:
            rec.log(f"plots/{ego}/commands", rr.Scalars([v for pair in f.commands for v in pair]))
        if ego not in self._plot_names:
            self._plot_names.add(ego)
            rec.log(f"plots/{ego}/motion", rr.SeriesLines(names=["SOG m/s", "heading deg", "yaw rate deg/s"]),
                    static=True)  # fmt: skip
            names = [f"{q}_{k}" for k in range(len(f.commands)) for q in ("thrust", "angle")]
            if names:
                rec.log(f"plots/{ego}/commands", rr.SeriesLines(names=names), static=True)
        for text in capture.events:
            rec.log("events", rr.TextLog(text, level=rr.TextLogLevel.WARN))

    def close(self) -> None:
        """Flush and finish the recording (the served viewer stays up while the process runs)."""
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
