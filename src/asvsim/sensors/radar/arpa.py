"""ARPA-like target tracking: radar detections (blob centroids) to tracks with position and velocity.

`ArpaTracker.update(t, positions, ...)` takes the detections of one antenna revolution (world NED
positions, m; e.g. `RadarDetections.position_n`) and keeps a list of tracks:

- filter: a constant-velocity Kalman filter per track, state [x_n, y_n, v_n, v_e] (m, m/s);
  process noise a white acceleration of spectral density `accel_psd` (m^2/s^3, the discrete
  Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]] per axis), measurement noise sigma_r = max(`position_sigma_m`,
  `bearing_sigma_rad` x range) isotropic (the radar's azimuth error grows with range);
- association: global nearest neighbour (`scipy.optimize.linear_sum_assignment`) on the squared
  Mahalanobis distance of each detection to each track's predicted position, gated at `gate_chi2`
  (chi-square, 2 degrees of freedom; 13.8 is the 99.9 % gate);
- initiation: an unassociated detection starts a tentative track at rest with velocity standard
  deviation `max_speed_mps` / 2; a track is confirmed once it has `confirm_m` hits in its last
  `confirm_n` scans (M of N) and dropped while tentative as soon as that can no longer happen;
- loss: a confirmed track that misses `max_misses` scans in a row is dropped (it coasts at constant
  velocity until then).

`tracks()` gives the confirmed tracks as `ShipTrack`s (heading = course over ground, as ARPA has no
heading; length from the blob extent, `ArpaTrack.length_m`) in the order they were confirmed; `ArpaTrack`
keeps the filter state and covariance. Units SI, frames world NED, times s.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

from asvsim.colreg.track import ShipTrack


@dataclass(frozen=True, kw_only=True)
class ArpaCfg:
    """Tracker settings (module docstring); SI units.

    Attributes:
        position_sigma_m: smallest measurement standard deviation per axis, m.
        bearing_sigma_rad: bearing standard deviation, rad (measurement sigma = max(position_sigma,
            bearing_sigma x range)).
        accel_psd: white-acceleration spectral density q of the constant-velocity model, m^2/s^3.
        max_speed_mps: largest target speed expected, m/s (velocity prior of a new track).
        gate_chi2: association gate on the squared Mahalanobis distance (2 degrees of freedom).
        confirm_m, confirm_n: M hits in the last N scans confirm a track.
        max_misses: consecutive missed scans after which a confirmed track is dropped.
        beamwidth_rad: the radar's horizontal beamwidth, rad (smears a blob by range x beamwidth
            across the line of sight; taken off the blob's length estimate).
        min_length_m: smallest length reported for a track, m.
    """

    position_sigma_m: float = 15.0
    bearing_sigma_rad: float = math.radians(0.5)
    accel_psd: float = 0.01
    max_speed_mps: float = 20.0
    gate_chi2: float = 13.8
    confirm_m: int = 3
    confirm_n: int = 5
    max_misses: int = 4
    beamwidth_rad: float = math.radians(1.8)
    min_length_m: float = 5.0

    def __post_init__(self) -> None:
        for name in ("position_sigma_m", "accel_psd", "max_speed_mps", "gate_chi2", "min_length_m"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
                raise ValueError(f"ArpaCfg.{name} must be a finite number > 0, got {v!r}")
        for name in ("bearing_sigma_rad", "beamwidth_rad"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v >= 0):
                raise ValueError(f"ArpaCfg.{name} must be a finite number >= 0, got {v!r}")
        for name in ("confirm_m", "confirm_n", "max_misses"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ValueError(f"ArpaCfg.{name} must be an integer >= 1, got {v!r}")
        if self.confirm_m > self.confirm_n:
            raise ValueError(f"ArpaCfg.confirm_m must be <= confirm_n={self.confirm_n}, got {self.confirm_m}")


@dataclass
class ArpaTrack:
    """One track: Kalman state x = [x_n, y_n, v_n, v_e] (m, m/s), covariance P (4, 4), bookkeeping."""

    track_id: int
    x: np.ndarray
    P: np.ndarray
    t_s: float
    hits: deque[bool]
    confirmed: bool = False
    misses: int = 0
    confirmed_order: int = -1
    length_m: float = 0.0
    n_length: int = 0
    history: list[tuple[float, float, float]] = field(default_factory=list)

    @property
    def sog(self) -> float:
        """Speed over ground, m/s."""
        return float(math.hypot(self.x[2], self.x[3]))

    @property
    def cog(self) -> float:
        """Course over ground, rad clockwise from north."""
        return float(math.atan2(self.x[3], self.x[2]))

    def ship_track(self, min_length_m: float) -> ShipTrack:
        """This track as a `ShipTrack` (heading = course over ground)."""
        cog = self.cog
        return ShipTrack(float(self.x[0]), float(self.x[1]), cog, self.sog, cog, max(self.length_m, min_length_m))


def _cv_matrices(dt: float, q: float) -> tuple[np.ndarray, np.ndarray]:
    """F (4, 4) and Q (4, 4) of the constant-velocity model over dt (s) with acceleration PSD q."""
    f = np.eye(4)
    f[0, 2] = f[1, 3] = dt
    q11, q12, q22 = q * dt**3 / 3.0, q * dt**2 / 2.0, q * dt
    qm = np.array([[q11, 0, q12, 0], [0, q11, 0, q12], [q12, 0, q22, 0], [0, q12, 0, q22]])
    return f, qm


class ArpaTracker:
    """Tracks targets from radar detections (module docstring); `update` once per antenna revolution."""

    def __init__(self, cfg: ArpaCfg | None = None) -> None:
        self.cfg = cfg if cfg is not None else ArpaCfg()
        self.reset()

    def reset(self) -> None:
        """Forget every track."""
        self.tracks_all: list[ArpaTrack] = []
        self._next_id = 0
        self._next_order = 0
        self.t_s: float | None = None

    def _sigma(self, positions: np.ndarray, origin: np.ndarray) -> np.ndarray:
        rng = np.hypot(positions[:, 0] - origin[0], positions[:, 1] - origin[1])
        return np.maximum(self.cfg.position_sigma_m, self.cfg.bearing_sigma_rad * rng)

    def update(
        self, t_s: float, positions_n: np.ndarray, *, origin_n: np.ndarray | None = None,
        extent_m: np.ndarray | None = None,
    ) -> list[ShipTrack]:  # fmt: skip
        """One scan at time t_s (s): detections (D, 2) world NED, m; returns `tracks()`.

        Args:
            t_s: scan time, s (not earlier than the last scan).
            positions_n: (D, 2) detection positions [x_n, y_n], m.
            origin_n: (2,) antenna position, m (for the range-dependent measurement noise; default the
                world origin).
            extent_m: (D, 2) blob principal-axis lengths (major, minor), m, for the length estimate.
        """
        c = self.cfg
        t = float(t_s)
        if not math.isfinite(t) or (self.t_s is not None and t < self.t_s):
            raise ValueError(f"t_s must be finite and not before the last scan ({self.t_s}), got {t_s!r}")
        z = np.asarray(positions_n, float).reshape(-1, 2)
        if not np.all(np.isfinite(z)):
            raise ValueError("positions_n must be finite")
        origin = np.zeros(2) if origin_n is None else np.asarray(origin_n, float).reshape(-1)[:2]
        sig = self._sigma(z, origin)
        ext = None if extent_m is None else np.asarray(extent_m, float).reshape(-1, 2)
        rng = np.hypot(z[:, 0] - origin[0], z[:, 1] - origin[1])
        # predict
        for tr in self.tracks_all:
            f, qm = _cv_matrices(t - tr.t_s, c.accel_psd)
            tr.x = f @ tr.x
            tr.P = f @ tr.P @ f.T + qm
            tr.t_s = t
        # associate (global nearest neighbour inside the gate)
        n_t, n_d = len(self.tracks_all), len(z)
        assigned: dict[int, int] = {}
        if n_t and n_d:
            cost = np.full((n_t, n_d), 1e9)
            for i, tr in enumerate(self.tracks_all):
                s_xy = tr.P[:2, :2][None] + (sig**2)[:, None, None] * np.eye(2)[None]  # (D, 2, 2)
                nu = z - tr.x[:2]
                d2 = np.einsum("di,dij,dj->d", nu, np.linalg.inv(s_xy), nu)
                cost[i] = np.where(d2 <= c.gate_chi2, d2, 1e9)
            rows, cols = linear_sum_assignment(cost)
            assigned = {int(r): int(k) for r, k in zip(rows, cols, strict=True) if cost[r, k] < 1e9}
        # update the associated tracks
        h = np.zeros((2, 4))
        h[0, 0] = h[1, 1] = 1.0
        for i, tr in enumerate(self.tracks_all):
            k = assigned.get(i)
            tr.hits.append(k is not None)
            if k is None:
                tr.misses += 1
                continue
            tr.misses = 0
            r = sig[k] ** 2 * np.eye(2)
            s_m = h @ tr.P @ h.T + r
            gain = tr.P @ h.T @ np.linalg.inv(s_m)
            tr.x = tr.x + gain @ (z[k] - tr.x[:2])
            tr.P = (np.eye(4) - gain @ h) @ tr.P
            tr.P = 0.5 * (tr.P + tr.P.T)
            if ext is not None:
                self._update_length(tr, ext[k], float(rng[k]))
            tr.history.append((t, float(z[k, 0]), float(z[k, 1])))
        # confirm, drop
        kept = []
        for tr in self.tracks_all:
            n_hits = sum(tr.hits)
            if not tr.confirmed and n_hits >= c.confirm_m:
                tr.confirmed, tr.confirmed_order = True, self._next_order
                self._next_order += 1
            if tr.confirmed and tr.misses >= c.max_misses:
                continue
            if not tr.confirmed and n_hits + (c.confirm_n - len(tr.hits)) < c.confirm_m:
                continue  # can no longer reach M hits within N scans
            kept.append(tr)
        # start tentative tracks from the unassociated detections
        used = set(assigned.values())
        for k in range(n_d):
            if k in used:
                continue
            p0 = np.diag([sig[k] ** 2, sig[k] ** 2, (c.max_speed_mps / 2) ** 2, (c.max_speed_mps / 2) ** 2])
            tr = ArpaTrack(self._next_id, np.array([z[k, 0], z[k, 1], 0.0, 0.0]), p0, t, deque([True], c.confirm_n))
            if ext is not None:
                self._update_length(tr, ext[k], float(rng[k]))
            tr.history.append((t, float(z[k, 0]), float(z[k, 1])))
            self._next_id += 1
            kept.append(tr)
        self.tracks_all = kept
        self.t_s = t
        return self.tracks()

    def _update_length(self, tr: ArpaTrack, extent: np.ndarray, range_m: float) -> None:
        """Running mean of the blob's major axis less the beam smear (range x beamwidth), >= its minor axis."""
        est = max(float(extent[0]) - range_m * self.cfg.beamwidth_rad, float(extent[1]))
        tr.n_length += 1
        tr.length_m += (est - tr.length_m) / tr.n_length

    def confirmed(self) -> list[ArpaTrack]:
        """The confirmed tracks, in the order they were confirmed."""
        return sorted((t for t in self.tracks_all if t.confirmed), key=lambda t: t.confirmed_order)

    def tracks(self) -> list[ShipTrack]:
        """The confirmed tracks as `ShipTrack`s, in the order they were confirmed."""
        return [t.ship_track(self.cfg.min_length_m) for t in self.confirmed()]
