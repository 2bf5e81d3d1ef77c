"""Rotating LiDAR: casts one full revolution per update against the scene (Embree).

Model (as ASVSim/AirSim's `UnrealLidarSensor`): rays from the sensor origin along the scan pattern
of `asvsim.sensors.lidar.pattern`, nearest hit within `range_m`, label = the hit object's name
(the carrying vessel's own hull is labelled with its own name, it is not excluded), optional
Gaussian range noise `sigma(d) = min_std (1 + d / range (scale - 1))` along the ray. Differences
from the original, by design: the revolution is cast at one instant (no motion smear inside a
revolution, no `LimitPoints` spreading over ticks), and several vessels can carry the same LiDAR
(batched, leading vessel axis).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from asvsim.sensors.base import SensorBase
from asvsim.sensors.frames import BodyPose
from asvsim.sensors.lidar.config import LidarCfg
from asvsim.sensors.lidar.data import LidarData
from asvsim.sensors.lidar.pattern import ray_angles_rad, scan_pattern
from asvsim.sensors.raycast import MISS_INDEX, WATER_INDEX, SceneCaster
from asvsim.sensors.world_view import CasterCache, body_pose
from asvsim.world.scene import SceneObject, SemanticClass


def object_tables(objects: Sequence[SceneObject]) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
    """(names, instance ids (K,) int32, semantic classes (K,) uint8) of an object list."""
    names = tuple(o.name for o in objects)
    ids = np.array([o.instance_id for o in objects], dtype=np.int32)
    sem = np.array([int(o.semantic) for o in objects], dtype=np.uint8)
    return names, ids, sem


class Lidar(SensorBase[LidarData]):
    """A LiDAR of configuration `cfg` carried by each of N vessels.

    Args:
        cfg: configuration (default `LidarCfg()`).
        rng: random generator for the range noise; required when `cfg.generate_noise`.
        casters: scene caster cache used by `update` (share one between sensors of a simulator).

    Lifecycle: `reset()`, `update(sim, vessel_name, t)` (the simulator's sensor protocol) or
    `measure(caster, pose, objects)` (no simulator), `data` (last scan or None).
    """

    def __init__(
        self,
        cfg: LidarCfg | None = None,
        *,
        rng: np.random.Generator | None = None,
        casters: CasterCache | None = None,
    ) -> None:
        self.cfg = cfg if cfg is not None else LidarCfg()
        self.casters = casters if casters is not None else CasterCache()
        if self.cfg.generate_noise and rng is None:
            raise ValueError("rng: a numpy.random.Generator is required when cfg.generate_noise is True")
        self.rng = rng
        _, self._dirs_s = scan_pattern(self.cfg)
        self._azimuth, self._elevation = ray_angles_rad(self.cfg)
        self._data: LidarData | None = None
        self._prism: Any = None  # the prism backend, made on the first prism scan

    def update(self, sim: Any, vessel_name: str, t: float) -> None:
        """Scan from vessel `vessel_name` of simulator `sim` at time t (s).

        The Embree backend sees the vessel's own hull too; the prism backend leaves it out.
        """
        if self.cfg.backend == "prism":
            objects = [o for o in sim.all_objects() if o.name != vessel_name]
            self.measure_prism(body_pose(sim, vessel_name), objects, time_s=t)
            return
        self.measure(self.casters.for_sim(sim), body_pose(sim, vessel_name), sim.all_objects(), time_s=t)

    def rays_n(self, pose: BodyPose) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """World rays of every vessel: (origins (N, R, 3), dirs (N, R, 3), p_ns_n (N, 3), R_ns (N, 3, 3))."""
        p_ns, r_ns = pose.sensor_pose(self.cfg.mount)
        dirs = np.einsum("nij,rj->nri", r_ns, self._dirs_s)
        origins = np.broadcast_to(p_ns[:, None, :], dirs.shape)
        return origins, dirs, p_ns, r_ns

    def measure(
        self,
        caster: SceneCaster,
        pose: BodyPose,
        objects: Sequence[SceneObject],
        *,
        time_s: float = 0.0,
        normals: bool = False,
    ) -> LidarData:
        """Cast one revolution for every vessel and store it as `data`.

        Args:
            caster: the scene (static + current dynamic meshes, world NED).
            pose: the N carrying bodies.
            objects: the objects the meshes' `object_index` refers to.
            time_s: simulation time, seconds.
            normals: also fill `LidarData.normals_n` (surface normals of the hits).
        """
        cfg = self.cfg
        origins, dirs, p_ns, r_ns = self.rays_n(pose)
        n, r = dirs.shape[:2]
        hits = caster.cast(
            origins.reshape(-1, 3), dirs.reshape(-1, 3), cfg.range_m, water=cfg.water_returns, normals=normals
        )
        dist = hits.distance.reshape(n, r)
        normals_n = None if hits.normal_n is None else hits.normal_n.reshape(n, r, 3)
        obj = hits.object_index.reshape(n, r)
        return self._finish(dist, obj, origins, dirs, p_ns, r_ns, objects, time_s, normals_n)

    def measure_prism(self, pose: BodyPose, objects: Sequence[SceneObject], *, time_s: float = 0.0) -> LidarData:
        """One revolution with the 2.5-D prism backend (`cfg.backend == "prism"`), stored as `data`.

        `objects` are the extruded objects the rays may hit (leave the carrying vessel out); the
        result has the same fields as the Embree scan (no normals).
        """
        from asvsim.sensors.lidar.prism import PrismLidar

        cfg = self.cfg
        if self._prism is None:
            self._prism = PrismLidar.from_cfg(cfg)
        origins, dirs, p_ns, r_ns = self.rays_n(pose)
        n, r = dirs.shape[:2]
        cos_el = np.cos(self._elevation)
        dist = np.empty((n, r))
        obj = np.empty((n, r), np.int64)
        psi = np.arctan2(r_ns[:, 1, 0], r_ns[:, 0, 0])  # heading of the level sensor
        for i in range(n):
            eta = np.array([p_ns[i, 0], p_ns[i, 1], psi[i]])
            planar, hit_obj = self._prism.scan_rays(eta, objects, float(p_ns[i, 2]))
            dist[i] = planar / cos_el
            obj[i] = hit_obj
        obj = np.where(np.isfinite(dist), obj, MISS_INDEX)
        return self._finish(dist, obj, origins, dirs, p_ns, r_ns, objects, time_s, None)

    def _finish(
        self,
        dist: np.ndarray,
        obj: np.ndarray,
        origins: np.ndarray,
        dirs: np.ndarray,
        p_ns: np.ndarray,
        r_ns: np.ndarray,
        objects: Sequence[SceneObject],
        time_s: float,
        normals_n: np.ndarray | None,
    ) -> LidarData:
        """Noise, points, labels and the `LidarData` of ranges `dist` (N, R) hitting objects `obj`."""
        cfg = self.cfg
        if cfg.generate_noise and cfg.min_noise_std_m > 0:
            hit = np.isfinite(dist)
            sigma = cfg.min_noise_std_m * (
                1.0 + np.where(hit, dist, 0.0) / cfg.range_m * (cfg.noise_distance_scale - 1.0)
            )
            assert self.rng is not None  # required at construction when generate_noise
            noise = self.rng.standard_normal(dist.shape) * sigma
            dist = np.where(hit, dist + noise, np.inf)
        hit = np.isfinite(dist)
        pts_n = np.where(hit[..., None], origins + dirs * np.where(hit, dist, 0.0)[..., None], np.inf)
        pts_s = np.where(hit[..., None], self._dirs_s[None] * np.where(hit, dist, 0.0)[..., None], np.inf)
        names, ids, sem = object_tables(objects)
        if obj.size and obj.max(initial=-1) >= len(names):
            raise ValueError(f"objects: a mesh refers to object {int(obj.max())} but only {len(names)} are given")
        inst = np.full(obj.shape, -1, np.int32)
        semantic = np.full(obj.shape, int(SemanticClass.UNKNOWN), np.uint8)
        on_obj = obj >= 0
        inst[on_obj] = ids[obj[on_obj]]
        semantic[on_obj] = sem[obj[on_obj]]
        semantic[obj == WATER_INDEX] = int(SemanticClass.WATER)
        obj = np.where(hit, obj, MISS_INDEX).astype(np.int32)
        self._data = LidarData(
            time_s=float(time_s),
            ranges_m=dist,
            points_s=pts_s,
            points_n=pts_n,
            object_index=obj,
            instance_id=inst,
            semantic=semantic,
            azimuth_rad=self._azimuth,
            elevation_rad=self._elevation,
            p_ns_n=p_ns,
            R_ns=r_ns,
            p_bs_b=np.asarray(cfg.mount.p_bs_b, float),
            q_bs=cfg.mount.q_bs,
            object_names=names,
            normals_n=normals_n,
        )
        return self._data
