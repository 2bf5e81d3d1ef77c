"""Batched LiDAR for extruded (2.5-D) worlds: exact planar ranges without a 3-D ray caster.

The vector environment's LiDAR. Every obstacle of a PCG port is a vertical prism: a footprint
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
with the rays inside its angular span, so the cost grows with edges + crossings, not edges x rays.
"""

from __future__ import annotations

import math

import numpy as np

_EPS_S = 1e-9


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
    ) -> tuple[np.ndarray, np.ndarray | None]:
        """Nearest and farthest crossing of every (env, slot, azimuth) with the given edges.

        Args:
            origin_n: (N, 2) sensor positions, world NED. psi: (N,) headings, rad.
            p_n, q_n: (E, 2) edge end points. env: (E,) environment of each edge.
            slot: (E,) object slot of each edge (0..n_slots-1).

            farthest: also compute t_max (False: None is returned in its place).

        Returns:
            (t_min, t_max): (N, n_slots, unique azimuths) planar distances, m (inf / -inf: none).
        """
        n = len(origin_n)
        u = self.unique
        t_min = np.full(n * n_slots * u, np.inf)
        t_max = np.full(n * n_slots * u, -np.inf) if farthest else None

        def shaped() -> tuple[np.ndarray, np.ndarray | None]:
            return t_min.reshape(n, n_slots, u), None if t_max is None else t_max.reshape(n, n_slots, u)

        if len(p_n) == 0:
            return shaped()
        o = origin_n[env]
        a = p_n - o
        b = q_n - o
        th_a = np.arctan2(a[:, 1], a[:, 0]) - psi[env]
        th_b = np.arctan2(b[:, 1], b[:, 0]) - psi[env]
        span = np.mod(th_b - th_a + math.pi, 2 * math.pi) - math.pi
        lo = np.where(span >= 0, th_a, th_b)
        lo = np.mod(lo + math.pi, 2 * math.pi) - math.pi  # [-pi, pi)
        width = np.abs(span)
        i_lo = np.ceil((lo + math.pi) / self.step - 1e-9).astype(np.int64)
        i_hi = np.floor((lo + width + math.pi) / self.step + 1e-9).astype(np.int64)
        counts = np.maximum(i_hi - i_lo + 1, 0)
        total = int(counts.sum())
        if total == 0:
            return shaped()
        edge = np.repeat(np.arange(len(p_n)), counts)
        first = np.repeat(np.cumsum(counts) - counts, counts)
        ray = (i_lo[edge] + (np.arange(total) - first)) % u
        e_env = env[edge]
        c, s = np.cos(psi[e_env]), np.sin(psi[e_env])
        rc, rs = self._cos[ray], self._sin[ray]
        dx = c * rc - s * rs  # world direction of the ray
        dy = s * rc + c * rs
        ax, ay = a[edge, 0], a[edge, 1]
        ex, ey = b[edge, 0] - ax, b[edge, 1] - ay
        den = dx * ey - dy * ex
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (ax * ey - ay * ex) / den
            sp = (ax * dy - ay * dx) / den
        ok = (np.abs(den) > 1e-15) & (t > 0) & (sp >= -_EPS_S) & (sp <= 1 + _EPS_S)
        flat = (e_env * n_slots + slot[edge]) * u + ray
        np.minimum.at(t_min, flat[ok], t[ok])
        if t_max is not None:
            np.maximum.at(t_max, flat[ok], t[ok])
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
        n, n_slots, u = t_in.shape
        # Only the (env, azimuth, slot) triples whose footprint is crossed can return: gather them,
        # sorted by (env, azimuth), clip with every channel's depth window, and min-reduce per ray.
        tin = np.ascontiguousarray(np.swapaxes(t_in, 1, 2)).reshape(-1)  # (N * U * K,) env, azimuth, slot
        idx = np.flatnonzero(np.isfinite(tin))
        r = np.full((n * u, self.channels), np.inf)
        if len(idx):
            e = idx // (u * n_slots)
            ray = idx // n_slots  # env * U + azimuth
            kk = idx % n_slots
            tout = np.swapaxes(t_out, 1, 2).reshape(-1)[idx]
            k = self.slope[None, :]
            ta = (z_top[e, kk][:, None] - z0) / k  # (M, C)
            tb = (z_bottom[e, kk][:, None] - z0) / k
            hit = np.maximum(tin[idx][:, None], ta)
            ok = (hit <= np.minimum(tout[:, None], tb)) & (hit <= self.max_planar[None, :])
            val = np.where(ok, hit, np.inf)
            starts = np.flatnonzero(np.r_[True, ray[1:] != ray[:-1]])
            r[ray[starts]] = np.minimum.reduceat(val, starts, axis=0)
        r = r.reshape(n, u, self.channels)
        r = np.concatenate([r, r[:, :1]], axis=1)  # +180 deg repeats -180 deg
        return r.reshape(n, -1)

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
