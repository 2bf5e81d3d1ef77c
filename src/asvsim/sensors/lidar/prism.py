"""2.5-D LiDAR backend for extruded worlds: exact planar ranges without a 3-D ray caster.

Every obstacle of an extruded world (PCG ports, buoys, hulls) is a vertical prism: a footprint
polygon between `z_top` (negative = above the water) and `z_bottom` (NED, metres). A LiDAR ray of
elevation `e < 0` from height `z0` is at depth `z(t) = z0 + t tan(-e)` after planar distance t, so
it hits a prism where its planar path is inside the footprint *and* z(t) lies in [z_top, z_bottom].
Per (azimuth, object) the planar path gives the entry and exit distances of the footprint
(2-D ray/edge crossings); every channel then only clips that interval with its own depth window.

This is the same geometry that `asvsim.sensors.lidar.Lidar` casts with Embree against the
extruded meshes (no water returns, the own hull skipped), reduced to 2-D, so the two agree to
Embree's float32 precision (tests compare them). Assumptions: full-circle scans
(HFOV -180..180 deg, both ends measured as AirSim does), downward channels only (e < 0),
obstacles whose first footprint interval along a ray is the one hit (exact for convex objects and
for a quay ring whose top is above the sensor, as in the PCG ports).

Only the edges a ray can cross are tested: each edge is projected onto the azimuth grid and paired
with the rays inside its angular span (a compiled loop), so the cost grows with edges + crossings,
not edges x rays.

API
---
    lid = PrismLidar.from_cfg(lidar_cfg)                  # a LidarCfg with a full-circle scan
    lid.scan_objects(eta_n, objects) -> (measurements,)   # nearest planar range per azimuth, m
    t_in, t_out = lid.crossings(origin_n, psi, p_n, q_n, env, slot, n_slots)   # batched worlds
    lid.planar_min_ranges(t_in, t_out, z_top, z_bottom, z0) / lid.planar_ranges(...)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numba import njit

from asvsim.sensors.lidar.pattern import ray_angles_rad

if TYPE_CHECKING:
    from asvsim.sensors.lidar.config import LidarCfg
    from asvsim.world.scene import SceneObject

_EPS_S = 1e-9


@njit(cache=True, nogil=True)
def _crossings_kernel(ox, oy, psi, px, py, qx, qy, env, slot, n_slots, u, step, cos_r, sin_r, t_min, t_max,
                      farthest):  # pragma: no cover - compiled
    two_pi = 2.0 * math.pi
    for e in range(len(px)):
        i = env[e]
        ax, ay = px[e] - ox[i], py[e] - oy[i]
        bx, by = qx[e] - ox[i], qy[e] - oy[i]
        th_a = math.atan2(ay, ax) - psi[i]
        th_b = math.atan2(by, bx) - psi[i]
        span = (th_b - th_a + math.pi) % two_pi - math.pi
        lo = th_a if span >= 0 else th_b
        lo = (lo + math.pi) % two_pi - math.pi
        width = abs(span)
        i_lo = int(math.ceil((lo + math.pi) / step - 1e-9))
        i_hi = int(math.floor((lo + width + math.pi) / step + 1e-9))
        if i_hi < i_lo:
            continue
        c, s = math.cos(psi[i]), math.sin(psi[i])
        ex, ey = bx - ax, by - ay
        base = (i * n_slots + slot[e]) * u
        for j in range(i_lo, i_hi + 1):
            ray = j % u
            dx = c * cos_r[ray] - s * sin_r[ray]
            dy = s * cos_r[ray] + c * sin_r[ray]
            den = dx * ey - dy * ex
            if abs(den) <= 1e-15:
                continue
            t = (ax * ey - ay * ex) / den
            sp = (ax * dy - ay * dx) / den
            if t > 0 and sp >= -1e-9 and sp <= 1 + 1e-9:
                k = base + ray
                if t < t_min[k]:
                    t_min[k] = t
                if farthest and t > t_max[k]:
                    t_max[k] = t


class PrismLidar:
    """Planar ranges of a full-circle, downward multi-channel LiDAR over batches of prism worlds.

    Args:
        measurements: azimuth steps per channel (AirSim: first and last at -180 and +180 deg).
        elevations_rad: (C,) channel elevations, rad, all < 0 (positive up).
        range_m: maximum range along the ray, m.
    """

    def __init__(self, measurements: int, elevations_rad: np.ndarray, range_m: float) -> None:
        el = np.asarray(elevations_rad, dtype=float)
        if np.any(el >= 0):
            raise ValueError("elevations_rad: PrismLidar needs downward channels (all elevations < 0)")
        if measurements < 3:
            raise ValueError(f"measurements: must be >= 3, got {measurements}")
        self.measurements = int(measurements)
        self.unique = self.measurements - 1  # the last azimuth (+180) repeats the first (-180)
        self.step = 2.0 * math.pi / self.unique
        self.azimuth = -math.pi + np.arange(self.measurements) * self.step
        self.slope = np.tan(-el)  # (C,) depth gained per metre of planar travel
        self.max_planar = range_m * np.cos(el)  # (C,)
        self.channels = len(el)
        a = self.azimuth[: self.unique]
        self._cos, self._sin = np.cos(a), np.sin(a)

    @classmethod
    def from_cfg(cls, cfg: LidarCfg) -> PrismLidar:
        """The prism backend of a LiDAR configuration (full circle, channels from the top down)."""
        if not (math.isclose(cfg.horizontal_fov_start_rad, -math.pi) and math.isclose(cfg.horizontal_fov_end_rad,
                                                                                        math.pi)):
            raise ValueError("lidar: the prism backend needs a full-circle scan (horizontal FOV -180..180 deg)")
        _az, el = ray_angles_rad(cfg)
        channels = el[: cfg.channels]
        if not np.allclose(np.sort(channels)[::-1], channels):
            raise ValueError("lidar: the prism backend needs the channels ordered from the top one down")
        return cls(cfg.measurements_per_cycle, channels, cfg.range_m)

    def scan_objects(self, eta_n: np.ndarray, objects: Sequence[SceneObject], z0: float) -> np.ndarray:
        """Nearest planar range over the channels per azimuth (measurements,), m (inf: no return).

        The sensor is at body pose eta_n (x, y, psi; world NED) and depth z0 (NED, m) among extruded
        objects (`SceneObject` footprints with holes; an object with holes is entered through its
        hole rings and left through its outline, one without through its outline).
        """
        objs, found = self._object_crossings(eta_n, objects)
        if found is None:
            return np.full(self.measurements, np.inf)
        t_in, t_far, z_top, z_bot = found
        return self.planar_min_ranges(t_in, t_far, z_top, z_bot, float(z0))[0]

    def scan_rays(
        self, eta_n: np.ndarray, objects: Sequence[SceneObject], z0: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """Planar range and hit object of every ray, scan order (azimuth-major, channel-minor).

        Returns:
            (ranges (measurements * channels,) m, inf = no return; object (same,) int: the index
            into `objects` of the object hit, -1 none).
        """
        objs, found = self._object_crossings(eta_n, objects)
        size = self.measurements * self.channels
        if found is None:
            return np.full(size, np.inf), np.full(size, -1, np.int64)
        t_in, t_far, z_top, z_bot = found
        ranges, slot = self.planar_ranges_labelled(t_in, t_far, z_top, z_bot, float(z0))
        index = np.array([i for i, o in enumerate(objects) if len(o.footprint_n) >= 3], np.int64)
        return ranges[0], np.where(slot[0] >= 0, index[np.maximum(slot[0], 0)], -1)

    def _object_crossings(
        self, eta_n: np.ndarray, objects: Sequence[SceneObject]
    ) -> tuple[list[SceneObject], tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None]:
        """Entry / exit distances (1, K, unique) and depth ranges (1, K) of the objects with footprints."""
        origin = np.asarray(eta_n, float)[None, :2]
        psi = np.asarray(eta_n, float)[2:3]
        objs = [o for o in objects if len(o.footprint_n) >= 3]
        n = len(objs)
        if n == 0:
            return objs, None
        p_in, q_in, s_in, p_out, q_out, s_out = [], [], [], [], [], []
        for k, o in enumerate(objs):
            rings = [np.asarray(h, float) for h in o.holes_n] if o.holes_n else [np.asarray(o.footprint_n, float)]
            for r in rings:
                p_in.append(r)
                q_in.append(np.roll(r, -1, axis=0))
                s_in.append(np.full(len(r), k))
            if o.holes_n:
                r = np.asarray(o.footprint_n, float)
                p_out.append(r)
                q_out.append(np.roll(r, -1, axis=0))
                s_out.append(np.full(len(r), k))
        p, q, s = np.concatenate(p_in), np.concatenate(q_in), np.concatenate(s_in)
        t_in, t_far = self.crossings(origin, psi, p, q, np.zeros(len(p), np.int64), s, n)
        assert t_far is not None
        if p_out:
            po, qo, so = np.concatenate(p_out), np.concatenate(q_out), np.concatenate(s_out)
            t_exit, _ = self.crossings(origin, psi, po, qo, np.zeros(len(po), np.int64), so, n, farthest=False)
            holed = np.array([bool(o.holes_n) for o in objs])
            t_far = np.where(holed[None, :, None], t_exit, t_far)
        z_top = np.array([[o.z_top for o in objs]], float)
        z_bot = np.array([[o.z_bottom for o in objs]], float)
        return objs, (t_in, t_far, z_top, z_bot)

    def crossings(
        self,
        origin_n: np.ndarray,
        psi: np.ndarray,
        p_n: np.ndarray,
        q_n: np.ndarray,
        env: np.ndarray,
        slot: np.ndarray,
        n_slots: int,
        farthest: bool = True,
        out: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> tuple[np.ndarray, np.ndarray | None]:
        """Nearest and farthest crossing of every (env, slot, azimuth) with the given edges.

        Args:
            origin_n: (N, 2) sensor positions, world NED. psi: (N,) headings, rad.
            p_n, q_n: (E, 2) edge end points. env: (E,) environment of each edge.
            slot: (E,) object slot of each edge (0..n_slots-1).

            farthest: also compute t_max (False: None is returned in its place).
            out: optional float64 buffers (t_min, t_max) of N * n_slots * unique values to fill
                (saves the allocation in loops; the returned arrays are views of them).

        Returns:
            (t_min, t_max): (N, n_slots, unique azimuths) planar distances, m (inf / -inf: none).
        """
        n = len(origin_n)
        u = self.unique
        size = n * n_slots * u
        if out is not None and out[0].size >= size and out[1].size >= size:
            t_min = out[0].reshape(-1)[:size]
            t_min.fill(np.inf)
            t_max = out[1].reshape(-1)[:size] if farthest else None
            if t_max is not None:
                t_max.fill(-np.inf)
        else:
            t_min = np.full(size, np.inf)
            t_max = np.full(size, -np.inf) if farthest else None

        def shaped() -> tuple[np.ndarray, np.ndarray | None]:
            return t_min.reshape(n, n_slots, u), None if t_max is None else t_max.reshape(n, n_slots, u)

        if len(p_n) == 0:
            return shaped()
        tmax = t_max if t_max is not None else np.empty(0)
        _crossings_kernel(
            np.ascontiguousarray(origin_n[:, 0], float), np.ascontiguousarray(origin_n[:, 1], float),
            np.ascontiguousarray(psi, float), np.ascontiguousarray(p_n[:, 0], float),
            np.ascontiguousarray(p_n[:, 1], float), np.ascontiguousarray(q_n[:, 0], float),
            np.ascontiguousarray(q_n[:, 1], float), np.ascontiguousarray(env, np.int64),
            np.ascontiguousarray(slot, np.int64), int(n_slots), u, self.step, self._cos, self._sin, t_min, tmax,
            t_max is not None,
        )  # fmt: skip
        return shaped()

    def planar_ranges(
        self,
        t_in: np.ndarray,
        t_out: np.ndarray,
        z_top: np.ndarray,
        z_bottom: np.ndarray,
        z0: float,
    ) -> np.ndarray:
        """Planar range of every ray (N, measurements * channels), scan order (azimuth-major).

        Args:
            t_in, t_out: (N, K, unique) entry / exit distance of each object slot's footprint
                (inf entry = not crossed).
            z_top, z_bottom: (N, K) depth range of each slot (NED, m; unused slots: anything with
                t_in = inf).
            z0: sensor depth (NED, m; negative above the water).
        """
        return self.planar_ranges_labelled(t_in, t_out, z_top, z_bottom, z0)[0]

    def planar_ranges_labelled(
        self,
        t_in: np.ndarray,
        t_out: np.ndarray,
        z_top: np.ndarray,
        z_bottom: np.ndarray,
        z0: float,
    ) -> tuple[np.ndarray, np.ndarray]:
        """`planar_ranges` and, per ray, the object slot that returned it ((N, measurements * channels), -1 none)."""
        n, n_slots, u = t_in.shape
        tin = np.ascontiguousarray(np.swapaxes(t_in, 1, 2)).reshape(-1)
        idx = np.flatnonzero(np.isfinite(tin))
        r = np.full((n * u, self.channels), np.inf)
        slot = np.full((n * u, self.channels), -1, np.int64)
        if len(idx):
            e = idx // (u * n_slots)
            ray = idx // n_slots
            kk = idx % n_slots
            tout = np.swapaxes(t_out, 1, 2).reshape(-1)[idx]
            k = self.slope[None, :]
            ta = (z_top[e, kk][:, None] - z0) / k
            tb = (z_bottom[e, kk][:, None] - z0) / k
            hit = np.maximum(tin[idx][:, None], ta)
            ok = (hit <= np.minimum(tout[:, None], tb)) & (hit <= self.max_planar[None, :])
            val = np.where(ok, hit, np.inf)
            starts = np.flatnonzero(np.r_[True, ray[1:] != ray[:-1]])
            best = np.minimum.reduceat(val, starts, axis=0)  # (G, C)
            r[ray[starts]] = best
            group = np.repeat(np.arange(len(starts)), np.diff(np.r_[starts, len(val)]))
            ent, ch = np.nonzero((val == best[group]) & np.isfinite(val))
            slot[ray[starts][group[ent]], ch] = kk[ent]
        r = r.reshape(n, u, self.channels)
        slot = slot.reshape(n, u, self.channels)
        r = np.concatenate([r, r[:, :1]], axis=1)  # +180 deg repeats -180 deg
        slot = np.concatenate([slot, slot[:, :1]], axis=1)
        return r.reshape(n, -1), slot.reshape(n, -1)

    def planar_min_ranges(
        self,
        t_in: np.ndarray,
        t_out: np.ndarray,
        z_top: np.ndarray,
        z_bottom: np.ndarray,
        z0: float,
    ) -> np.ndarray:
        """Nearest planar range over the channels of every azimuth (N, measurements), m (inf: no return).

        Equals `planar_ranges(...)` reshaped (N, measurements, channels) and min-reduced over the
        channels (what sector min-pooling needs), faster: for an object whose top is above the
        sensor every channel enters at the footprint (`t_in`), so one threshold per object (the
        farthest distance at which some channel is still above its bottom and within range)
        decides all channels at once; only objects lower than the sensor are clipped per channel.
        """
        k = self.slope[None, None, :]
        tall = z_top <= z0  # (N, K): every channel meets the prism at its footprint
        tb = (z_bottom[:, :, None] - z0) / k  # (N, K, C) planar distance at which each ray passes below
        reach = np.where(tall, np.max(np.minimum(tb, self.max_planar[None, None, :]), axis=2), -np.inf)
        r = np.where(t_in <= reach[:, :, None], t_in, np.inf).min(axis=1)  # (N, U)
        low = np.argwhere(~tall & np.any(np.isfinite(t_in), axis=2))  # (L, 2) env, slot
        if len(low):
            e, s = low[:, 0], low[:, 1]
            ta = (z_top[e, s][:, None] - z0) / self.slope[None, :]  # (L, C)
            ti, to = t_in[e, s][..., None], t_out[e, s][..., None]  # (L, U, 1)
            hit = np.maximum(ti, ta[:, None, :])
            ok = (hit <= np.minimum(to, tb[e, s][:, None, :])) & (hit <= self.max_planar)
            best = np.where(ok, hit, np.inf).min(axis=2)  # (L, U)
            np.minimum.at(r, e, best)
        return np.concatenate([r, r[:, :1]], axis=1)  # +180 deg repeats -180 deg
