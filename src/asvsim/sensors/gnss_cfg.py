"""GNSS receiver configuration (AirSim `SensorType` 3, `GpsSimple`).

Defaults are AirSim's `GpsSimpleParams`: eph/epv converge from 100 m to 0.1 m with time constant
0.9 s, 3-D fix once eph <= 3 m (2-D once eph <= 4 m), 50 Hz, 0.2 s latency, 1 s start-up delay.
The origin geopoint defaults to the one of AirSim's example settings.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from asvsim.sensors.frames import SensorMount


@dataclass(frozen=True, kw_only=True)
class GeoOrigin:
    """Geodetic point of the scenario's NED origin (WGS84).

    Attributes:
        latitude_deg, longitude_deg: degrees; altitude_m: metres above the ellipsoid.
    """

    latitude_deg: float = 47.641468
    longitude_deg: float = -122.140165
    altitude_m: float = 122.0

    def __post_init__(self) -> None:
        """Validate the fields."""
        if not (-90.0 <= self.latitude_deg <= 90.0):
            raise ValueError(f"GeoOrigin.latitude_deg must be in [-90, 90], got {self.latitude_deg!r}")
        if not (-180.0 <= self.longitude_deg <= 180.0):
            raise ValueError(f"GeoOrigin.longitude_deg must be in [-180, 180], got {self.longitude_deg!r}")
        if not math.isfinite(self.altitude_m):
            raise ValueError(f"GeoOrigin.altitude_m must be finite, got {self.altitude_m!r}")


@dataclass(frozen=True, kw_only=True)
class GnssCfg:
    """A GNSS receiver.

    Attributes:
        name: sensor name.
        origin: geodetic point of the NED origin.
        eph_time_constant_s, epv_time_constant_s: time constants of the eph/epv convergence, s.
        eph_initial_m, epv_initial_m: horizontal / vertical accuracy at start-up, metres.
        eph_final_m, epv_final_m: converged accuracy, metres.
        eph_min_3d_m, eph_min_2d_m: eph at or below which the fix is 3-D / 2-D, metres.
        update_frequency_hz: output rate, Hz.
        update_latency_s: age of a report when it is output, s.
        startup_delay_s: no output before this time, s.
        position_noise: add Gaussian position error with the current eph (per horizontal axis
            eph / sqrt 2) and epv (off in AirSim, which reports eph/epv but exact positions).
        mount: antenna position on the vessel.
    """

    name: str = "gps"
    origin: GeoOrigin = field(default_factory=GeoOrigin)
    eph_time_constant_s: float = 0.9
    epv_time_constant_s: float = 0.9
    eph_initial_m: float = 100.0
    epv_initial_m: float = 100.0
    eph_final_m: float = 0.1
    epv_final_m: float = 0.1
    eph_min_3d_m: float = 3.0
    eph_min_2d_m: float = 4.0
    update_frequency_hz: float = 50.0
    update_latency_s: float = 0.2
    startup_delay_s: float = 1.0
    position_noise: bool = False
    mount: SensorMount = field(default_factory=SensorMount)

    def __post_init__(self) -> None:
        """Validate every field; raises ValueError naming the field and the allowed values."""
        err = []
        for nm in ("eph_time_constant_s", "epv_time_constant_s", "update_frequency_hz"):
            v = getattr(self, nm)
            if not (math.isfinite(v) and v > 0):
                err.append(f"{nm} must be a finite number > 0, got {v!r}")
        for nm in (
            "eph_initial_m",
            "epv_initial_m",
            "eph_final_m",
            "epv_final_m",
            "eph_min_3d_m",
            "eph_min_2d_m",
            "update_latency_s",
            "startup_delay_s",
        ):
            v = getattr(self, nm)
            if not (math.isfinite(v) and v >= 0):
                err.append(f"{nm} must be a finite number >= 0, got {v!r}")
        if err:
            raise ValueError("GnssCfg: " + "; ".join(err))

    @property
    def update_period_s(self) -> float:
        """Seconds between reports."""
        return 1.0 / self.update_frequency_hz

    @staticmethod
    def from_airsim_settings(name: str, block: Mapping[str, Any], origin: GeoOrigin | None = None) -> GnssCfg:
        """Build from an AirSim settings.json sensor block (keys as AirSim's GpsSimpleParams reads them)."""
        d = GnssCfg()

        def num(key: str, default: float) -> float:
            v = block.get(key, default)
            if isinstance(v, bool) or not isinstance(v, int | float):
                raise ValueError(f"Sensors.{name}.{key} must be a number, got {v!r}")
            return float(v)

        return GnssCfg(
            name=name,
            origin=origin if origin is not None else GeoOrigin(),
            eph_time_constant_s=num("EPH_TimeConstant", d.eph_time_constant_s),
            epv_time_constant_s=num("EPV_TimeConstant", d.epv_time_constant_s),
            eph_initial_m=num("EphInitial", d.eph_initial_m),
            epv_initial_m=num("EpvInitial", d.epv_initial_m),
            eph_final_m=num("EphFinal", d.eph_final_m),
            epv_final_m=num("EpvFinal", d.epv_final_m),
            eph_min_3d_m=num("EphMin3d", d.eph_min_3d_m),
            eph_min_2d_m=num("EphMin2d", d.eph_min_2d_m),
            update_latency_s=num("UpdateLatency", d.update_latency_s),
            update_frequency_hz=num("UpdateFrequency", d.update_frequency_hz),
            startup_delay_s=num("StartupDelay", d.startup_delay_s),
            mount=SensorMount(p_bs_b=(num("X", 0.0), num("Y", 0.0), num("Z", 0.0))),
        )
