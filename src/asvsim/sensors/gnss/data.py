"""GNSS report container (AirSim `GpsData` / `GnssReport`)."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np


class GnssFixType(enum.IntEnum):
    """AirSim's GnssFixType values."""

    NO_FIX = 0
    TIME_ONLY = 1
    FIX_2D = 2
    FIX_3D = 3


@dataclass(frozen=True)
class GnssData:
    """One GNSS report of each of N vessels' receivers (AirSim `GpsData`).

    Attributes:
        time_s: simulation time the report describes (output time minus latency), seconds.
        is_valid: False before the first report (start-up delay plus latency).
        latitude_deg, longitude_deg: (N,) WGS84 degrees.
        altitude_m: (N,) metres above the WGS84 ellipsoid.
        velocity_n: (N, 3) ground velocity, world NED, m/s.
        eph_m, epv_m: reported horizontal / vertical accuracy, metres.
        fix_type: `GnssFixType`.
        time_utc_us: receiver UTC time, microseconds (AirSim: simulation clock / 1e3).
        p_n: (N, 3) antenna position the report was computed from (including any noise), world NED.
    """

    time_s: float
    is_valid: bool
    latitude_deg: np.ndarray
    longitude_deg: np.ndarray
    altitude_m: np.ndarray
    velocity_n: np.ndarray
    eph_m: float
    epv_m: float
    fix_type: GnssFixType
    time_utc_us: int
    p_n: np.ndarray
