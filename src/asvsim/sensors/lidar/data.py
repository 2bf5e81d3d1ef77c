"""LiDAR measurement containers: the typed array form and the AirSim `LidarData` form."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from asvsim.world.scene import SemanticClass

#: AirSim's ground-truth label for a ray without a hit.
OUT_OF_RANGE = "out_of_range"
#: label of a return from the water surface (when water returns are enabled).
WATER_LABEL = "water"


@dataclass(frozen=True)
class AirSimLidarData:
    """One revolution as AirSim's `LidarData` struct carries it (for the RPC server).

    Attributes:
        time_stamp_ns: simulation time of the scan, nanoseconds.
        point_cloud: (3 R,) float32 flattened `[x, y, z, ...]`, sensor frame, metres; misses (0, 0, 0).
        groundtruth: R labels: the hit object's name, `"out_of_range"` for a miss.
        position: (3,) sensor position relative to the vehicle body, metres.
        orientation_wxyz: (4,) sensor orientation relative to the vehicle body (w, x, y, z).
    """

    time_stamp_ns: int
    point_cloud: np.ndarray
    groundtruth: tuple[str, ...]
    position: np.ndarray
    orientation_wxyz: np.ndarray


@dataclass(frozen=True)
class LidarData:
    """One revolution of a LiDAR carried by each of N vessels (R rays each).

    Every (N, R) field is in scan order (ray `C * i + k`: azimuth i, channel k). Misses are `inf`
    in the geometric fields and -1 / `SemanticClass.UNKNOWN` in the label fields.

    Attributes:
        time_s: simulation time of the scan, seconds.
        ranges_m: (N, R) distance from the sensor origin to the hit, metres.
        points_s: (N, R, 3) hit points in the sensor frame (x forward, y right, z down), metres.
        points_n: (N, R, 3) hit points in the world NED frame, metres.
        object_index: (N, R) int32 index into `object_names` (-1 miss, -2 water surface).
        instance_id: (N, R) int32 instance id of the hit object (-1 miss or water).
        semantic: (N, R) uint8 `SemanticClass` of the hit (UNKNOWN on a miss, WATER on water).
        azimuth_rad: (R,) azimuth of each ray in the sensor frame, rad.
        elevation_rad: (R,) elevation of each ray, rad, positive up.
        p_ns_n: (N, 3) sensor origin, world NED, metres.
        R_ns: (N, 3, 3) rotation sensor → world.
        p_bs_b: (3,) sensor origin relative to the body, metres.
        q_bs: (4,) sensor orientation relative to the body (w, x, y, z).
        object_names: names of the objects `object_index` refers to.
        normals_n: (N, R, 3) unit outward surface normals of the hits, world NED (0 on a miss), or
            None when not requested.
    """

    time_s: float
    ranges_m: np.ndarray
    points_s: np.ndarray
    points_n: np.ndarray
    object_index: np.ndarray
    instance_id: np.ndarray
    semantic: np.ndarray
    azimuth_rad: np.ndarray
    elevation_rad: np.ndarray
    p_ns_n: np.ndarray
    R_ns: np.ndarray  # noqa: N815 (frame name)
    p_bs_b: np.ndarray
    q_bs: np.ndarray
    object_names: tuple[str, ...]
    normals_n: np.ndarray | None = None

    @property
    def hit(self) -> np.ndarray:
        """(N, R) bool: the ray returned."""
        return np.isfinite(self.ranges_m)

    def labels(self, vessel: int = 0) -> list[str]:
        """R labels of one vessel's scan: object name, `"water"` or `"out_of_range"`."""
        names = np.array((*self.object_names, WATER_LABEL, OUT_OF_RANGE), dtype=object)
        idx = np.asarray(self.object_index[vessel], dtype=np.int64)
        idx = np.where(idx == -2, len(self.object_names), np.where(idx == -1, len(self.object_names) + 1, idx))
        return names[idx].tolist()

    def planar_ranges_m(self, vessel: int = 0) -> np.ndarray:
        """(R,) horizontal range `||(x_s, y_s)||` of each return, metres (inf on a miss)."""
        p = self.points_s[vessel]
        return np.hypot(p[:, 0], p[:, 1])

    def to_airsim(self, vessel: int = 0) -> AirSimLidarData:
        """The AirSim `LidarData` form of one vessel's scan (fixed size, misses at the origin)."""
        pts = np.where(self.hit[vessel][:, None], self.points_s[vessel], 0.0).astype(np.float32)
        return AirSimLidarData(
            time_stamp_ns=int(round(self.time_s * 1e9)),
            point_cloud=pts.reshape(-1),
            groundtruth=tuple(self.labels(vessel)),
            position=np.asarray(self.p_bs_b, dtype=np.float32),
            orientation_wxyz=np.asarray(self.q_bs, dtype=np.float32),
        )

    def semantic_of(self, vessel: int = 0) -> list[SemanticClass]:
        """R semantic classes of one vessel's scan as enum members."""
        return [SemanticClass(int(s)) for s in self.semantic[vessel]]
