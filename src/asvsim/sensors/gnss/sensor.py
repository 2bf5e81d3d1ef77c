"""GNSS receiver after AirSim's `GpsSimple`.

- eph and epv follow AirSim's first-order filter from their initial to their final value:
  `eph(t) = final + (initial - final) exp(-t / tau)`, t since reset (the discrete filter
  `y <- y a + x (1 - a)`, `a = exp(-dt / tau)`, gives exactly this at every sample).
- fix type: 3-D if eph <= eph_min_3d, else 2-D if eph <= eph_min_2d, else no fix.
- Reports are taken at `update_frequency_hz` after `startup_delay_s` and come out `update_latency_s`
  later (a delay line); before the first one comes out, `is_valid` is False.
- Geodetic position from the world NED position with pymap3d (WGS84, exact; AirSim uses its own
  flat-Earth approximation around the home point, which departs by centimetres at 1 km).
- Velocity: ground-truth NED velocity of the antenna. Optional position noise (`position_noise`).
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any

import numpy as np
import pymap3d

from asvsim.sensors.base import SensorBase
from asvsim.sensors.frames import BodyPose
from asvsim.sensors.gnss.config import GeoOrigin, GnssCfg
from asvsim.sensors.gnss.data import GnssData, GnssFixType
from asvsim.sensors.world_view import body_pose


def ned_to_geodetic(p_n: np.ndarray, origin: GeoOrigin) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(latitude deg, longitude deg, altitude m) of world NED points (..., 3) around `origin` (WGS84)."""
    p = np.asarray(p_n, dtype=float)
    lat, lon, alt = pymap3d.ned2geodetic(
        p[..., 0], p[..., 1], p[..., 2], origin.latitude_deg, origin.longitude_deg, origin.altitude_m
    )
    return np.asarray(lat, float), np.asarray(lon, float), np.asarray(alt, float)


def geodetic_to_ned(lat_deg: np.ndarray, lon_deg: np.ndarray, alt_m: np.ndarray, origin: GeoOrigin) -> np.ndarray:
    """World NED points (..., 3) of geodetic coordinates (WGS84) around `origin`."""
    n, e, d = pymap3d.geodetic2ned(
        lat_deg, lon_deg, alt_m, origin.latitude_deg, origin.longitude_deg, origin.altitude_m
    )
    return np.stack([np.asarray(n, float), np.asarray(e, float), np.asarray(d, float)], axis=-1)


def accuracy_at(cfg: GnssCfg, t_since_reset_s: float) -> tuple[float, float]:
    """(eph, epv) in metres `t_since_reset_s` seconds after reset (AirSim's first-order convergence)."""
    t = max(0.0, t_since_reset_s)
    eph = cfg.eph_final_m + (cfg.eph_initial_m - cfg.eph_final_m) * math.exp(-t / cfg.eph_time_constant_s)
    epv = cfg.epv_final_m + (cfg.epv_initial_m - cfg.epv_final_m) * math.exp(-t / cfg.epv_time_constant_s)
    return eph, epv


def fix_type_for(cfg: GnssCfg, eph_m: float) -> GnssFixType:
    """AirSim's fix type for a horizontal accuracy."""
    if eph_m <= cfg.eph_min_3d_m:
        return GnssFixType.FIX_3D
    if eph_m <= cfg.eph_min_2d_m:
        return GnssFixType.FIX_2D
    return GnssFixType.NO_FIX


class Gnss(SensorBase[GnssData]):
    """GNSS receivers of configuration `cfg` on each of N vessels.

    Args:
        cfg: configuration (default `GnssCfg()`).
        rng: generator for the optional position noise (required when `cfg.position_noise`).

    Call `measure(time_s=..., pose=..., velocity_n=...)` (or `update(sim, vessel, t)` inside a
    Simulator) at least every `update_period_s`; `data` is the report that is due (latency applied).
    """

    _state_attrs = ("_t0", "_next_sample", "_line")

    def __init__(self, cfg: GnssCfg | None = None, *, rng: np.random.Generator | None = None) -> None:
        self.cfg = cfg if cfg is not None else GnssCfg()
        if self.cfg.position_noise and rng is None:
            raise ValueError("rng: a numpy.random.Generator is required when cfg.position_noise is True")
        self.rng = rng
        self.reset()

    def reset(self, time_s: float = 0.0) -> None:
        """Restart convergence, start-up delay and delay line at `time_s`."""
        self._t0 = float(time_s)
        self._next_sample = self._t0 + self.cfg.startup_delay_s
        self._line: deque[GnssData] = deque()
        self._data: GnssData | None = None

    def _report(self, time_s: float, pose: BodyPose, velocity_n: np.ndarray) -> GnssData:
        cfg = self.cfg
        p = pose.p_nb_n + np.einsum("nij,j->ni", pose.R_nb, np.asarray(cfg.mount.p_bs_b, float))
        eph, epv = accuracy_at(cfg, time_s - self._t0)
        if cfg.position_noise:
            assert self.rng is not None  # required at construction when position_noise
            noise = self.rng.standard_normal(p.shape) * np.array([eph / math.sqrt(2), eph / math.sqrt(2), epv])
            p = p + noise
        lat, lon, alt = ned_to_geodetic(p, cfg.origin)
        return GnssData(
            time_s=float(time_s),
            is_valid=True,
            latitude_deg=lat,
            longitude_deg=lon,
            altitude_m=alt,
            velocity_n=np.asarray(velocity_n, float).reshape(p.shape),
            eph_m=eph,
            epv_m=epv,
            fix_type=fix_type_for(cfg, eph),
            time_utc_us=int(round(time_s * 1e6)),
            p_n=p,
        )

    def update(self, sim: Any, vessel_name: str, t: float) -> None:
        """Sample vessel `vessel_name` of simulator `sim` at time t (s)."""
        st = sim.vessel_state(vessel_name)
        self.measure(time_s=t, pose=body_pose(sim, vessel_name), velocity_n=np.asarray(st.velocity_n, float)[None])

    def measure(self, *, time_s: float, pose: BodyPose, velocity_n: np.ndarray) -> GnssData:
        """Sample (if a report is due) and output the report whose latency has elapsed.

        Args:
            time_s: current simulation time, seconds.
            pose: the N carrying bodies.
            velocity_n: (N, 3) ground velocity of the bodies, world NED, m/s.
        """
        cfg = self.cfg
        if time_s + 1e-12 >= self._next_sample:
            self._line.append(self._report(time_s, pose, velocity_n))
            # next sample on the update grid after now
            k = math.floor((time_s - self._next_sample) / cfg.update_period_s + 1e-9) + 1
            self._next_sample += k * cfg.update_period_s
        while self._line and self._line[0].time_s + cfg.update_latency_s <= time_s + 1e-12:
            self._data = self._line.popleft()
        if self._data is None:
            n = pose.n
            nan = np.full(n, np.nan)
            eph, epv = accuracy_at(cfg, time_s - self._t0)
            return GnssData(
                float(time_s),
                False,
                nan,
                nan.copy(),
                nan.copy(),
                np.zeros((n, 3)),
                eph,
                epv,
                GnssFixType.NO_FIX,
                0,
                np.full((n, 3), np.nan),
            )
        return self._data
