"""The world a dataset worker renders.

`DatasetWorld` makes all the files of frame k of a `DatasetConfig`: a pure function of the seed and
k, or of the simulated run for `poses="run"`.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from asvsim.datasets.config import DatasetConfig, _class_names
from asvsim.datasets.io import (
    encode_npz,
    encode_ply,
    encode_png,
)
from asvsim.datasets.run import RunTrack, run_buoy_area, run_labels
from asvsim.datasets.scenarios import scenario_world
from asvsim.dynamics import VesselDynamics
from asvsim.sensors.camera.labels import Box3D, box3d_corners, box3d_from_mesh, boxes_from_ids, project_points
from asvsim.sensors.camera.render import Lighting
from asvsim.sensors.camera.sensor import (
    SEG_OBJECT_OFFSET,
    CameraConfig,
    CameraRig,
    default_vessel_cameras,
    segmentation_colormap,
    segmentation_names,
)
from asvsim.sim.core import VesselSlot, WorldCore, WorldStatic
from asvsim.world.scene import SceneObject, SemanticClass, TriangleMesh
from asvsim.world.traffic import TrafficObject

FRAME_FILES = ("rgb", "depth", "segmentation", "instance", "semantic")
RADAR_RANGE_M = 400.0
RADAR_IMAGE_PX = 512
#: Buoys are placed at least this far apart, m.
BUOY_SPACING_M = 6.0
#: Density at which random sequential placement of discs saturates (about 0.547).
_RSA_JAMMING = 0.547


# --------------------------------------------------------------------------------------------
# The world a worker renders


@dataclass(frozen=True)
class Traffic:
    """One traffic vessel in one frame: hull size (m) and pose eta = (x, y, psi)."""

    length_m: float
    beam_m: float
    height_m: float
    draft_m: float
    eta_n: tuple[float, float, float]


def _circle(c: np.ndarray, r: float, n: int = 12) -> np.ndarray:
    a = np.arange(n) * (2 * math.pi / n)
    return np.c_[c[0] + r * np.cos(a), c[1] + r * np.sin(a)]


def _sample_in(poly, rng: np.random.Generator, tries: int = 200) -> np.ndarray | None:  # noqa: ANN001
    """A uniform point of a (multi)polygon by rejection in its bounds (None after `tries`)."""
    if poly.is_empty:
        return None
    x0, y0, x1, y1 = poly.bounds
    shapely.prepare(poly)
    for _ in range(tries):
        p = rng.uniform([x0, y0], [x1, y1])
        if poly.contains(Point(p)):
            return p
    return None


def _traffic_object(
    name: str, length: float, beam: float, height: float, draft: float, eta: np.ndarray
) -> TrafficObject:
    """A traffic vessel standing at pose eta (x, y, psi) for one frame."""
    return TrafficObject(name=name, semantic=SemanticClass.VESSEL, motion="static", eta0_n=np.asarray(eta, float),
                         speed_mps=0.0, length_m=length, beam_m=beam, height_m=height, draft_m=draft)  # fmt: skip


class DatasetWorld:
    """Everything one worker needs to make frames of a `DatasetConfig` (built once per process)."""

    def __init__(self, cfg: DatasetConfig) -> None:
        self.cfg = cfg
        sw = scenario_world(cfg.scenario)
        scene = sw.scene
        self.path_n = sw.path_n
        if cfg.poses in ("path", "run") and (self.path_n is None or len(self.path_n) < 2):
            raise ValueError(f"dataset poses {cfg.poses!r}: scenario {cfg.scenario!r} has no path; use poses 'random'")
        from asvsim.vessels import get_vessel

        vp = get_vessel(cfg.vessel)
        self.ego_length, self.ego_beam, self.ego_draft = float(vp.length_m), float(vp.beam_m), float(vp.draft_m)
        self.mast_m = max(2.0, 0.08 * self.ego_length)
        self.ego_height = 0.5 * self.mast_m
        # Buoys: fixed for the whole dataset.
        water = scene.free_water(0.0)
        rng_b = np.random.default_rng(np.random.SeedSequence([cfg.seed, 1]))
        inner = water.buffer(-3.0)
        if cfg.poses == "run":
            inner = run_buoy_area(inner, self.path_n, vp.beam_m, cfg.traffic)
        capacity = int(_RSA_JAMMING * inner.area / (math.pi * (0.5 * BUOY_SPACING_M) ** 2))
        if cfg.buoys > capacity:
            raise ValueError(
                f"dataset buoys: the free water of {cfg.scenario!r} holds about {capacity} buoys "
                f"{BUOY_SPACING_M:g} m apart, got {cfg.buoys}"
            )
        buoys = []
        placed = np.empty((0, 2))
        for j in range(cfg.buoys):
            for _ in range(20):
                p = _sample_in(inner, rng_b)
                if p is None:
                    break
                d = p - placed
                if np.all(np.hypot(d[:, 0], d[:, 1]) > BUOY_SPACING_M):
                    placed = np.vstack([placed, p])
                    buoys.append(
                        SceneObject(0, f"Buoy_{j:02d}", SemanticClass.BUOY, _circle(p, 0.5), z_top=-1.4, z_bottom=0.8)
                    )
                    break
        if len(buoys) < cfg.buoys:
            raise ValueError(
                f"dataset buoys: placed only {len(buoys)} of {cfg.buoys} buoys {BUOY_SPACING_M:g} m apart in "
                f"the free water of {cfg.scenario!r}; ask for fewer"
            )
        scene = scene.with_objects(buoys)
        self.scene = scene
        n = len(scene.objects)
        self.ego_index = n
        # The frame's world is the simulator's world core (one world, the ego its vessel, the frame's
        # traffic its traffic): hulls, object ids and meshes come from there.
        self.core = WorldCore(1, [cfg.vessel], physics_dt=0.01)
        self.core.set_world(0, WorldStatic.of(scene))
        self.core.set_vessel(0, 0, VesselSlot(cfg.vessel, VesselDynamics(vp), self.ego_height))
        self.core.reset_world(0, np.zeros((1, 3)))
        self._traffic_names = [f"Vessel_{j:02d}" for j in range(cfg.traffic)]
        self._set_frame(np.zeros(3), [None] * cfg.traffic)
        ids = self.core.dynamic_ids(0)
        ego = SceneObject(ids[cfg.vessel], cfg.vessel, SemanticClass.VESSEL, static=False)
        traffic = [SceneObject(ids[nm], nm, SemanticClass.VESSEL, static=False) for nm in self._traffic_names]
        self.objects: list[SceneObject] = list(scene.objects) + [ego] + traffic
        self.static_mesh = scene.static_mesh()
        self.free_water = scene.free_water(0.0)
        self.ego_area = self.free_water.buffer(-0.75 * self.ego_length)
        shapely.prepare(self.free_water)
        cams = {
            c.name: c
            for c in default_vessel_cameras(
                cfg.width, cfg.height, math.radians(cfg.fov_deg), self.ego_length, self.mast_m
            )
        }
        self.camera: CameraConfig = cams[cfg.camera]
        self.lighting = Lighting.at(cfg.time_of_day_h, cfg.visibility_m)
        self.rig = CameraRig(self.static_mesh, self.objects, [self.camera], self.lighting)
        self.static_boxes3d: dict[int, Box3D] = {}
        for i, o in enumerate(scene.objects):
            if o.semantic.name.lower() in cfg.box_classes:
                b = box3d_from_mesh(self.static_mesh, i)
                if b is not None:
                    self.static_boxes3d[i] = b
        self._lidar = self._make_lidar() if cfg.lidar else None
        self._radar = self._make_radar() if cfg.radar else None
        self._nav = self._make_nav()
        self.run = (
            RunTrack(scene, self.path_n, cfg.vessel, cfg.seed, cfg.traffic, cfg.speed_mps, cfg.frame_dt_s)
            if cfg.poses == "run" and self.path_n is not None
            else None
        )

    def _make_lidar(self):  # noqa: ANN202
        try:
            from asvsim.sensors.frames import SensorMount
            from asvsim.sensors.lidar.config import LidarCfg
            from asvsim.sensors.lidar.sensor import Lidar
            from asvsim.sensors.raycast import SceneCaster
        except ImportError:
            return None
        lidar = Lidar(LidarCfg(mount=SensorMount(p_bs_b=(0.0, 0.0, -self.mast_m))))
        return lidar, SceneCaster(self.static_mesh)

    def _make_radar(self):  # noqa: ANN202
        try:
            from asvsim.sensors.frames import SensorMount
            from asvsim.sensors.radar.config import RadarCfg
            from asvsim.sensors.radar.sensor import Radar
            from asvsim.sensors.raycast import SceneCaster
        except ImportError:
            return None
        rcfg = RadarCfg(
            range_m=RADAR_RANGE_M,
            min_range_m=5.0,
            image_size_px=RADAR_IMAGE_PX,
            mount=SensorMount(p_bs_b=(0.0, 0.0, -self.mast_m - 0.5)),
        )
        return rcfg, Radar, SceneCaster(self.static_mesh)

    def _make_nav(self):  # noqa: ANN202
        try:
            from asvsim.sensors.gnss.config import GnssCfg
            from asvsim.sensors.gnss.sensor import ned_to_geodetic
            from asvsim.sensors.imu.sensor import Imu
        except ImportError:
            return None
        return ned_to_geodetic, GnssCfg().origin, Imu

    # --- frame state (pure functions of seed and k) ------------------------------------------
    def ego_pose(self, k: int, rng: np.random.Generator) -> np.ndarray:
        """Ego eta (x, y, psi) of frame k."""
        cfg = self.cfg
        if self.run is not None:
            return self.run.state_at(k).eta_n.copy()
        if cfg.poses == "path":
            assert self.path_n is not None  # checked in __init__
            path = np.asarray(self.path_n, float)
            seg = np.diff(path, axis=0)
            seg_len = np.hypot(seg[:, 0], seg[:, 1])
            total = float(seg_len.sum())
            s = (k * cfg.frame_dt_s * cfg.speed_mps) % (2 * total)
            back = s > total
            s = 2 * total - s if back else s
            i = min(int(np.searchsorted(np.cumsum(seg_len), s, side="right")), len(seg) - 1)
            s0 = float(np.sum(seg_len[:i]))
            p = path[i] + seg[i] * ((s - s0) / seg_len[i])
            psi = math.atan2(seg[i, 1], seg[i, 0]) + (math.pi if back else 0.0)
            return np.array([p[0], p[1], math.remainder(psi, 2 * math.pi)])
        p = _sample_in(self.ego_area if not self.ego_area.is_empty else self.free_water, rng, 1000)
        if p is None:
            raise ValueError(f"scenario {cfg.scenario!r}: no free water for a {self.ego_length} m vessel")
        return np.array([p[0], p[1], rng.uniform(-math.pi, math.pi)])

    def traffic(self, ego: np.ndarray, rng: np.random.Generator) -> list[Traffic | None]:
        """Traffic vessels of a frame, placed in the camera's view (None: no room found)."""
        cfg = self.cfg
        out: list[Traffic | None] = []
        taken = [Polygon(self.core.vessel(0).hull(ego)).buffer(2.0)]
        cam_heading = ego[2] + self.camera.rpy_rad[2]
        half_fov = math.radians(cfg.fov_deg) * 0.45
        for _ in range(cfg.traffic):
            length = float(rng.uniform(5.0, 25.0))
            beam = length / float(rng.uniform(3.0, 4.5))
            height = float(rng.uniform(1.5, 5.0))
            placed = None
            for _try in range(60):
                r = float(rng.uniform(max(10.0, length), 120.0))
                b = cam_heading + float(rng.uniform(-half_fov, half_fov))
                # Half of the tries sail along the camera's line of sight (fits narrow channels).
                psi = b + (
                    rng.choice([0.0, math.pi]) + rng.normal(0.0, 0.2) if _try % 2 else rng.uniform(-math.pi, math.pi)
                )
                eta = np.array([ego[0] + r * math.cos(b), ego[1] + r * math.sin(b), math.remainder(psi, 2 * math.pi)])
                poly = Polygon(_traffic_object("", length, beam, 1.0, 1.0, eta).footprint_at_pose(eta))
                if self.free_water.contains(poly) and not any(poly.intersects(t) for t in taken):
                    taken.append(poly.buffer(1.0))
                    pose = (float(eta[0]), float(eta[1]), float(eta[2]))
                    placed = Traffic(length, beam, height, 0.1 * length**0.8, pose)
                    break
            out.append(placed)
        return out

    def _set_frame(self, ego: np.ndarray, traffic: Sequence[Traffic | None]) -> list[str]:
        """Put the frame's ego pose and traffic into the core; return the empty traffic slots.

        The returned names are those of the traffic slots left empty (kept in place, at the ego, so
        that object indices stay fixed).
        """
        self.core.x[0, 0:3] = ego
        objs, empty = [], []
        for name, t in zip(self._traffic_names, traffic, strict=True):
            if t is None:
                empty.append(name)
                objs.append(_traffic_object(name, 1.0, 1.0, 1.0, 0.1, np.asarray(ego, float)))
            else:
                objs.append(_traffic_object(name, t.length_m, t.beam_m, t.height_m, t.draft_m, np.asarray(t.eta_n)))
        self.core.set_traffic(0, objs)
        return empty

    def dynamic_mesh(self, ego: np.ndarray, traffic: Sequence[Traffic | None]) -> TriangleMesh:
        """Hull meshes of the ego and the traffic (object indices into `objects`), from the core."""
        empty = self._set_frame(ego, traffic)
        return self.core.dynamic_meshes(0, exclude=empty)

    # --- making a frame ---------------------------------------------------------------------
    def make_frame(self, k: int) -> dict[str, bytes]:
        """All files of frame k: {relative path: bytes}; the labels JSON is the last item."""
        cfg = self.cfg
        rng = np.random.default_rng(np.random.SeedSequence([cfg.seed, 2, k]))
        t = k * cfg.frame_dt_s
        run = self.run.state_at(k) if self.run is not None else None
        if run is not None:
            ego = run.eta_n.copy()
            traffic: list[Traffic | None] = [
                Traffic(o.length_m, o.beam_m, o.height_m, o.draft_m, o.eta_n) for o in run.traffic
            ]
        else:
            ego = self.ego_pose(k, rng)
            traffic = self.traffic(ego, rng)
        light, tod, vis = self.lighting, cfg.time_of_day_h, cfg.visibility_m
        if cfg.randomize_light:
            tod = float(rng.uniform(6.5, 17.5))
            vis = float(math.exp(rng.uniform(math.log(300.0), math.log(20000.0))))
            light = Lighting.at(tod, vis)
        dyn = self.dynamic_mesh(ego, traffic)
        data = self.rig.capture(
            self.camera.name, ego, time_s=t, dynamic_mesh=dyn, image_types=(0, 1, 5), lighting=light
        )
        name = f"{k:06d}"
        if data.ids is None or data.depth_planar is None or data.rgb is None:
            raise RuntimeError("camera capture without RGB, depth or segmentation ids")
        ids = data.ids
        depth = data.depth_planar
        sem_table = np.array(
            [int(SemanticClass.SKY), int(SemanticClass.WATER)] + [int(o.semantic) for o in self.objects], dtype=np.uint8
        )
        depth_cm = np.where(np.isfinite(depth), np.round(depth.astype(np.float64) * 100.0), 65535.0)
        files: dict[str, bytes] = {
            f"rgb/{name}.png": encode_png(data.rgb),
            f"depth/{name}.png": encode_png(np.clip(depth_cm, 0, 65535).astype(np.uint16)),
            f"segmentation/{name}.png": encode_png(segmentation_colormap(len(self.objects) + 2)[ids]),
            f"instance/{name}.png": encode_png(ids.astype(np.uint16)),
            f"semantic/{name}.png": encode_png(sem_table[ids]),
        }
        # 2-D boxes of the labelled classes, masks as COCO RLE.
        from pycocotools import mask as mask_util

        want = set(cfg.box_classes)
        boxes = []
        names = segmentation_names(self.objects)
        yolo = []
        cls_names = _class_names()
        for b in boxes_from_ids(ids, depth):
            oi = b.seg_id - SEG_OBJECT_OFFSET
            obj = self.objects[oi]
            cname = obj.semantic.name.lower()
            if cname not in want:
                continue
            rle = mask_util.encode(np.asfortranarray((ids == b.seg_id).astype(np.uint8)))
            box = {
                "seg_id": b.seg_id,
                "name": names[b.seg_id],
                "class": cname,
                "class_id": int(obj.semantic),
                "bbox_xyxy": [b.x1, b.y1, b.x2, b.y2],
                "area_px": b.area_px,
                "distance_m": _none_if_not_finite(b.distance_m),
                "mask_distance_m": _none_if_not_finite(b.mask_distance_m),
                "rle": {"size": [int(s) for s in rle["size"]], "counts": rle["counts"].decode()},
            }
            b3 = self._box3d(oi, traffic)
            if b3 is not None:
                uv, dz = project_points(data.view, np.vstack([b3.center_n, box3d_corners(b3)]))
                box["box3d"] = {
                    "center_n": list(b3.center_n),
                    "size_lwh": list(b3.size),
                    "yaw": b3.yaw,
                    "center_uv": [float(uv[0, 0]), float(uv[0, 1])],
                    "center_depth_m": float(dz[0]),
                    "corners_uv": [
                        [float(a), float(b)] if d > 0 else None for (a, b), d in zip(uv[1:], dz[1:], strict=True)
                    ],
                }
            boxes.append(box)
            x, y, w, h = b.xywh
            yolo.append(
                f"{cls_names.index(cname)} {(x + w / 2) / cfg.width:.6f} {(y + h / 2) / cfg.height:.6f} "
                f"{w / cfg.width:.6f} {h / cfg.height:.6f}"
            )
        files[f"yolo/{name}.txt"] = ("\n".join(yolo) + ("\n" if yolo else "")).encode()
        lidar_info = self._lidar_files(name, ego, dyn, t, files)
        radar_info = self._radar_files(name, ego, dyn, t, files, k)
        u = cfg.speed_mps if cfg.poses == "path" else 0.0
        labels = {
            "frame": k,
            "time_s": t,
            "image": {"file_name": f"rgb/{name}.png", "width": cfg.width, "height": cfg.height},
            "camera": {
                "name": self.camera.name,
                "fov_rad": self.camera.fov_rad,
                "focal_px": data.view.focal_px,
                "position_n": [float(x) for x in data.view.position_n],
                "orientation_wxyz": [float(x) for x in data.orientation_wxyz],
            },
            "light": {"time_of_day_h": tod, "visibility_m": vis},
            "ego": {"name": cfg.vessel, "eta_n": [float(x) for x in ego], "nu_b": [u, 0.0, 0.0]},
            "traffic": [None if tr is None else asdict(tr) for tr in traffic],
            "boxes": boxes,
            "lidar": lidar_info,
            "radar": radar_info,
            "nav": self._nav_row(ego, u, t),
        }
        if run is not None:
            run_labels(labels, k, t, run, self.objects, self.ego_index + 1, self._nav)
        files[f"labels/{name}.json"] = (json.dumps(labels, sort_keys=True, indent=1) + "\n").encode()
        return files

    def _box3d(self, oi: int, traffic: Sequence[Traffic | None]) -> Box3D | None:
        if oi in self.static_boxes3d:
            return self.static_boxes3d[oi]
        j = oi - self.ego_index - 1
        tr = traffic[j] if 0 <= j < len(traffic) else None
        if tr is not None:
            zc = 0.5 * (tr.draft_m - tr.height_m)
            return Box3D(
                (tr.eta_n[0], tr.eta_n[1], zc), (tr.length_m, tr.beam_m, tr.height_m + tr.draft_m), tr.eta_n[2]
            )
        return None

    def _lidar_files(self, name: str, ego: np.ndarray, dyn: TriangleMesh, t: float, files: dict) -> dict | None:
        if self._lidar is None:
            return None
        from asvsim.sensors.frames import BodyPose

        lidar, caster = self._lidar
        caster.set_dynamic(dyn)
        scan = lidar.measure(caster, BodyPose.from_eta(ego[None]), self.objects, time_s=t)
        hit = scan.hit[0]
        pts = scan.points_s[0][hit].astype(np.float32)
        inst = scan.instance_id[0][hit].astype(np.int32)
        sem = scan.semantic[0][hit].astype(np.uint8)
        oi = scan.object_index[0][hit].astype(np.int32)
        files[f"lidar/{name}.npz"] = encode_npz(points_s=pts, instance_id=inst, semantic=sem, object_index=oi)
        files[f"lidar/{name}.ply"] = encode_ply(pts, oi)
        return {
            "points": int(hit.sum()),
            "rays": int(hit.size),
            "frame": "sensor (x fwd, y right, z down)",
            "p_ns_n": [float(x) for x in scan.p_ns_n[0]],
        }

    def _radar_files(self, name: str, ego: np.ndarray, dyn: TriangleMesh, t: float, files: dict, k: int) -> dict | None:
        if self._radar is None:
            return None
        from asvsim.sensors.frames import BodyPose

        rcfg, radar_cls, caster = self._radar
        # A fresh radar per frame, its clutter / noise drawn from the frame's own stream.
        radar = radar_cls(rcfg, rng=np.random.default_rng(np.random.SeedSequence([self.cfg.seed, 3, k])))
        caster.set_dynamic(dyn)
        rd = radar.measure(caster, BodyPose.from_eta(ego[None]), self.objects, time_s=t)
        det = rd.detections[0]
        img = np.round(np.clip(np.asarray(rd.image[0], dtype=np.float64), 0.0, 1.0) * 255.0).astype(np.uint8)
        files[f"radar/{name}.png"] = encode_png(img)
        files[f"radar/{name}.npz"] = encode_npz(
            position_n=np.asarray(det.position_n, np.float64),
            range_m=np.asarray(det.range_m, np.float64),
            bearing_rad=np.asarray(det.bearing_rad, np.float64),
            area_m2=np.asarray(det.area_m2, np.float64),
            max_intensity=np.asarray(det.max_intensity, np.float64),
        )
        return {
            "mode": rd.mode,
            "range_m": rcfg.range_m,
            "metres_per_pixel": float(rd.metres_per_pixel),
            "display_heading_rad": float(rd.display_heading_rad[0]),
            "p_radar_n": [float(x) for x in rd.p_radar_n[0]],
            "detections": int(len(det.range_m)),
        }

    def _nav_row(self, ego: np.ndarray, u: float, t: float) -> dict | None:
        """Ground-truth GNSS fix and noise-free IMU output of the ego.

        The fix is the lat/lon/alt of the body origin; the ego is in straight, steady motion at surge
        `u` (path mode) or at rest (random poses).
        """
        if self._nav is None:
            return None
        from asvsim.sensors.frames import BodyPose

        to_geo, origin, imu_cls = self._nav
        pose = BodyPose.from_eta(ego[None])
        lat, lon, alt = to_geo(pose.p_nb_n, origin)
        imu = imu_cls().measure(time_s=t, pose=pose, omega_b=np.zeros((1, 3)), a_b=np.zeros((1, 3)))
        c, s = math.cos(ego[2]), math.sin(ego[2])
        return {
            "latitude_deg": float(np.ravel(lat)[0]),
            "longitude_deg": float(np.ravel(lon)[0]),
            "altitude_m": float(np.ravel(alt)[0]),
            "velocity_n": [u * c, u * s, 0.0],
            "imu_angular_velocity_b": [float(x) for x in imu.angular_velocity_b[0]],
            "imu_linear_acceleration_b": [float(x) for x in imu.linear_acceleration_b[0]],
            "imu_orientation_wxyz": [float(x) for x in imu.orientation_wxyz[0]],
        }


def _none_if_not_finite(x: float) -> float | None:
    """`x` as a float, or None (JSON null) when it is not finite."""
    return float(x) if math.isfinite(x) else None
