"""Occupancy grids and their distance transforms, the obstacle model of the local planners.

A planner asks "how far is this point from the nearest obstacle?" hundreds of thousands of times per
step (4,800 candidate trajectories x 40 predicted states for the paper's DWA). Instead of measuring the
distance from every trajectory point to every obstacle point, as PythonRobotics' ``dwa_control`` does,
an :class:`ObstacleMap` rasterises the obstacles once into a grid and precomputes the exact Euclidean
distance transform of that grid (``scipy.ndimage.distance_transform_edt``). A query is then one array
lookup per point.

Grid layout (world NED frame, metres):

- ``occupied[i, j]`` is the cell whose centre is at ``x_n = origin_n[0] + i * resolution_m`` (north) and
  ``y_e = origin_n[1] + j * resolution_m`` (east); axis 0 runs north, axis 1 runs east.
- ``distance_m[i, j]`` is the Euclidean distance (m) from that cell centre to the centre of the nearest
  occupied cell (0 on occupied cells, ``inf`` everywhere when no cell is occupied).
- A query point is snapped to the nearest cell centre (:meth:`ObstacleMap.snap`); points outside the
  grid take the nearest border cell. The lookup error is therefore at most ``resolution_m / sqrt(2)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.ndimage import distance_transform_edt

__all__ = ["ObstacleMap"]


@dataclass(frozen=True, eq=False)
class ObstacleMap:
    """An occupancy grid in the world NED frame with its Euclidean distance transform.

    Build one with :meth:`from_points` (radar / LiDAR returns, obstacle vertices) or
    :meth:`from_occupancy` (an existing boolean grid).

    Attributes:
        occupied: (n_north, n_east) bool, True where an obstacle is.
        origin_n: (2,) float, NED position [x_n, y_e] (m) of the centre of cell (0, 0).
        resolution_m: cell edge length (m).
        distance_m: (n_north, n_east) float64, distance (m) from each cell centre to the nearest
            occupied cell centre; computed on construction.
    """

    occupied: np.ndarray
    origin_n: np.ndarray
    resolution_m: float
    distance_m: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        occ = np.asarray(self.occupied)
        if occ.ndim != 2 or occ.shape[0] < 1 or occ.shape[1] < 1:
            raise ValueError(f"occupied: expected a non-empty 2-D boolean grid, got shape {occ.shape}")
        occ = occ.astype(bool, copy=True)
        origin = np.asarray(self.origin_n, dtype=np.float64).reshape(-1)
        if origin.shape != (2,) or not np.all(np.isfinite(origin)):
            raise ValueError(f"origin_n: expected 2 finite numbers [x_n, y_e] in m, got {self.origin_n!r}")
        res = float(self.resolution_m)
        if not (np.isfinite(res) and res > 0.0):
            raise ValueError(f"resolution_m: must be a finite number > 0 (m), got {self.resolution_m!r}")
        if occ.any():
            dist = distance_transform_edt(~occ, sampling=res).astype(np.float64)
        else:
            dist = np.full(occ.shape, np.inf)
        occ.setflags(write=False)
        origin.setflags(write=False)
        dist.setflags(write=False)
        object.__setattr__(self, "occupied", occ)
        object.__setattr__(self, "origin_n", origin)
        object.__setattr__(self, "resolution_m", res)
        object.__setattr__(self, "distance_m", dist)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_occupancy(cls, occupied: np.ndarray, origin_n: np.ndarray, resolution_m: float) -> ObstacleMap:
        """Wrap an existing boolean grid (axis 0 north, axis 1 east) whose cell (0, 0) is at ``origin_n``."""
        return cls(occupied=occupied, origin_n=origin_n, resolution_m=resolution_m)

    @classmethod
    def from_points(
        cls,
        points_n: np.ndarray,
        resolution_m: float,
        *,
        bounds_n: tuple[float, float, float, float] | None = None,
        margin_m: float = 20.0,
    ) -> ObstacleMap:
        """Rasterise obstacle points (e.g. radar or LiDAR returns in the world frame) into a grid.

        Args:
            points_n: (M, 2) or (M, 3) NED positions (m); only x_n, y_e are used. Non-finite rows
                (sensor misses marked ``inf`` / ``nan``) are ignored.
            resolution_m: cell edge length (m), > 0.
            bounds_n: (x_min, x_max, y_min, y_max) of the grid (m). Default: the points' bounding box
                grown by ``margin_m``.
            margin_m: free border (m) around the points when ``bounds_n`` is not given.

        Points outside ``bounds_n`` are dropped. Each point marks the cell it falls in.
        """
        pts = np.asarray(points_n, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] not in (2, 3):
            raise ValueError(f"points_n: expected shape (M, 2) or (M, 3), got {pts.shape}")
        pts = pts[:, :2]
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        res = float(resolution_m)
        if not (np.isfinite(res) and res > 0.0):
            raise ValueError(f"resolution_m: must be a finite number > 0 (m), got {resolution_m!r}")
        if bounds_n is None:
            if len(pts) == 0:
                raise ValueError("bounds_n: required when points_n holds no finite point")
            x0, y0 = pts.min(axis=0) - margin_m
            x1, y1 = pts.max(axis=0) + margin_m
        else:
            if len(bounds_n) != 4:
                raise ValueError(f"bounds_n: expected (x_min, x_max, y_min, y_max), got {bounds_n!r}")
            x0, x1, y0, y1 = (float(b) for b in bounds_n)
            if not (x1 > x0 and y1 > y0):
                raise ValueError(f"bounds_n: need x_max > x_min and y_max > y_min, got {bounds_n!r}")
        n_n = int(np.floor((x1 - x0) / res)) + 1
        n_e = int(np.floor((y1 - y0) / res)) + 1
        occ = np.zeros((n_n, n_e), dtype=bool)
        idx = np.rint((pts - np.array([x0, y0])) / res).astype(np.int64)
        keep = (idx[:, 0] >= 0) & (idx[:, 0] < n_n) & (idx[:, 1] >= 0) & (idx[:, 1] < n_e)
        occ[idx[keep, 0], idx[keep, 1]] = True
        return cls(occupied=occ, origin_n=np.array([x0, y0]), resolution_m=res)

    # ------------------------------------------------------------------ queries
    @property
    def shape(self) -> tuple[int, int]:
        """(n_north, n_east) cells."""
        n_north, n_east = self.occupied.shape
        return int(n_north), int(n_east)

    def cell_index(self, points_n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Indices (i north, j east) of the cell nearest to each point, clipped to the grid.

        ``points_n`` is (..., 2+) NED positions (m); returns two int arrays of shape (...).
        """
        p = np.asarray(points_n, dtype=np.float64)
        i = np.rint((p[..., 0] - self.origin_n[0]) / self.resolution_m).astype(np.int64)
        j = np.rint((p[..., 1] - self.origin_n[1]) / self.resolution_m).astype(np.int64)
        return np.clip(i, 0, self.occupied.shape[0] - 1), np.clip(j, 0, self.occupied.shape[1] - 1)

    def snap(self, points_n: np.ndarray) -> np.ndarray:
        """The centre (m, NED) of the cell each point is looked up in: (..., 2)."""
        i, j = self.cell_index(points_n)
        return np.stack([self.origin_n[0] + i * self.resolution_m, self.origin_n[1] + j * self.resolution_m], axis=-1)

    def distance(self, points_n: np.ndarray) -> np.ndarray:
        """Distance (m) from each point (snapped to its cell) to the nearest obstacle cell: shape (...)."""
        i, j = self.cell_index(points_n)
        return self.distance_m[i, j]

    def distance_xy(self, x_n: np.ndarray, y_e: np.ndarray) -> np.ndarray:
        """Like :meth:`distance` for separate north / east coordinate arrays of one shape (faster)."""
        res = self.resolution_m
        n_n, n_e = self.occupied.shape
        i = np.rint((x_n - self.origin_n[0]) / res).astype(np.int64)
        j = np.rint((y_e - self.origin_n[1]) / res).astype(np.int64)
        np.clip(i, 0, n_n - 1, out=i)
        np.clip(j, 0, n_e - 1, out=j)
        i *= n_e
        i += j
        return self.distance_m.reshape(-1).take(i)

    def obstacle_points(self) -> np.ndarray:
        """(M, 2) NED centres (m) of the occupied cells (the obstacle list a point-based planner uses)."""
        i, j = np.nonzero(self.occupied)
        return np.stack([self.origin_n[0] + i * self.resolution_m, self.origin_n[1] + j * self.resolution_m], axis=-1)

    def is_occupied(self, points_n: np.ndarray) -> np.ndarray:
        """Whether the cell of each point is occupied: bool (...)."""
        i, j = self.cell_index(points_n)
        return self.occupied[i, j]
