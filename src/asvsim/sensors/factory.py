"""Build sensors from configuration tables: AirSim settings.json sensor blocks and scenario files.

- `sensor_from_airsim(name, block, ...)`: a `Vehicles.<v>.Sensors.<name>` block of settings.json
  (SensorType 2 IMU, 3 GPS, 6 LiDAR; AirSim units and key names, as `*Cfg.from_airsim_settings`).
- `sensor_from_table(table, ...)`: one entry of a scenario file's `[[vessels.sensors]]` list:
  `type = "lidar" | "gnss" | "imu"` with the AirSim keys of that sensor (e.g. `NumberOfChannels`,
  `Range`, `X`, `Z`, `Yaw` in degrees), or `type = "radar"` with `RadarCfg` field names in SI units
  (`range_m`, `image_size_px`, `horizontal_beamwidth_deg` in degrees, ...), optional `X, Y, Z` mount
  and a `clutter` sub-table of `ClutterCfg` fields (`wind_from_deg` in degrees). `name` defaults to
  the type. Unknown keys raise ValueError naming the key and the allowed ones.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from asvsim.sensors.frames import SensorMount
from asvsim.sensors.gnss import Gnss
from asvsim.sensors.gnss_cfg import GeoOrigin, GnssCfg
from asvsim.sensors.imu import Imu
from asvsim.sensors.imu_cfg import ImuCfg
from asvsim.sensors.lidar import Lidar
from asvsim.sensors.lidar_cfg import LidarCfg
from asvsim.sensors.radar import Radar
from asvsim.sensors.radar_cfg import ClutterCfg, RadarCfg
from asvsim.sensors.world_view import CasterCache

_POSE = {"X", "Y", "Z", "Roll", "Pitch", "Yaw"}
_COMMON = {"SensorType", "Enabled", "External", "ExternalLocal", "DrawSensor", "DrawDebugPoints"}
AIRSIM_KEYS: dict[str, set[str]] = {
    "lidar": _POSE | _COMMON | {
        "NumberOfChannels", "Range", "MeasurementsPerCycle", "RotationsPerSecond", "HorizontalFOVStart",
        "HorizontalFOVEnd", "VerticalFOVUpper", "VerticalFOVLower", "UpdateFrequency", "LimitPoints",
        "GenerateNoise", "MinNoiseStandardDeviation", "NoiseDistanceScale", "ExternalController", "DataFrame",
    },
    "gnss": _POSE | _COMMON | {
        "EphInitial", "EpvInitial", "EphFinal", "EpvFinal", "EPH_TimeConstant", "EPV_TimeConstant", "EphMin3d",
        "EphMin2d", "UpdateFrequency", "UpdateLatency", "StartupDelay",
    },
    "imu": _POSE | _COMMON | {
        "GenerateNoise", "AngularRandomWalk", "GyroBiasStabilityTau", "GyroBiasStability", "VelocityRandomWalk",
        "AccelBiasStabilityTau", "AccelBiasStability",
    },
}  # fmt: skip
_TYPE_BY_ID = {2: "imu", 3: "gnss", 6: "lidar"}


def _check_keys(where: str, table: Mapping[str, Any], allowed: set[str]) -> None:
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")


def sensor_from_airsim(
    name: str,
    block: Mapping[str, Any],
    *,
    rng: np.random.Generator | None = None,
    origin: GeoOrigin | None = None,
    casters: CasterCache | None = None,
) -> Lidar | Gnss | Imu:
    """A sensor from an AirSim settings.json sensor block (SensorType 2, 3 or 6)."""
    st = block.get("SensorType")
    if st not in _TYPE_BY_ID or isinstance(st, bool):
        raise ValueError(f"Sensors.{name}.SensorType must be one of 2 (imu), 3 (gps), 6 (lidar); got {st!r}")
    return _build(_TYPE_BY_ID[st], name, block, rng=rng, origin=origin, casters=casters)


def _build(
    kind: str,
    name: str,
    block: Mapping[str, Any],
    *,
    rng: np.random.Generator | None,
    origin: GeoOrigin | None,
    casters: CasterCache | None,
) -> Lidar | Gnss | Imu:
    if kind == "lidar":
        return Lidar(LidarCfg.from_airsim_settings(name, block), rng=rng, casters=casters)
    if kind == "gnss":
        return Gnss(GnssCfg.from_airsim_settings(name, block, origin), rng=rng)
    return Imu(ImuCfg.from_airsim_settings(name, block), rng=rng)


def radar_cfg_from_table(name: str, table: Mapping[str, Any]) -> RadarCfg:
    """A `RadarCfg` from a scenario table (SI field names, `*_deg` variants for the angles)."""
    where = f"sensors.{name}"
    fields = {f.name for f in dataclasses.fields(RadarCfg)} - {"name", "clutter", "mount"}
    deg = {"horizontal_beamwidth_deg": "horizontal_beamwidth_rad", "vertical_beamwidth_deg": "vertical_beamwidth_rad"}
    allowed = fields | set(deg) | {"type", "name", "clutter", "X", "Y", "Z"}
    _check_keys(where, table, allowed)
    kw: dict[str, Any] = {k: v for k, v in table.items() if k in fields}
    for k, rad in deg.items():
        if k in table:
            kw[rad] = math.radians(float(table[k]))
    if "scan_elevations_rad" in kw and kw["scan_elevations_rad"] is not None:
        kw["scan_elevations_rad"] = tuple(float(e) for e in kw["scan_elevations_rad"])
    cl = table.get("clutter", {})
    if not isinstance(cl, Mapping):
        raise ValueError(f"{where}.clutter must be a table")
    cfields = {f.name for f in dataclasses.fields(ClutterCfg)}
    _check_keys(f"{where}.clutter", cl, cfields | {"wind_from_deg"})
    ckw = {k: v for k, v in cl.items() if k in cfields}
    if "wind_from_deg" in cl:
        ckw["wind_from_rad"] = math.radians(float(cl["wind_from_deg"]))
    mount = SensorMount(p_bs_b=tuple(float(table.get(k, d)) for k, d in (("X", 0.0), ("Y", 0.0), ("Z", -5.0))))
    try:
        return RadarCfg(name=name, clutter=ClutterCfg(**ckw), mount=mount, **kw)
    except TypeError as exc:  # a wrong type inside a dataclass
        raise ValueError(f"{where}: {exc}") from exc


def sensor_from_table(
    table: Mapping[str, Any],
    *,
    rng: np.random.Generator | None = None,
    origin: GeoOrigin | None = None,
    casters: CasterCache | None = None,
) -> Lidar | Radar | Gnss | Imu:
    """A sensor from one scenario-file table (see the module docstring)."""
    kind = table.get("type")
    kinds = ("lidar", "radar", "gnss", "imu")
    if kind not in kinds:
        raise ValueError(f"sensors: type must be one of {', '.join(kinds)}; got {kind!r}")
    name = table.get("name", kind)
    if not isinstance(name, str) or not name:
        raise ValueError(f"sensors.{kind}.name must be a non-empty string, got {name!r}")
    if kind == "radar":
        return Radar(radar_cfg_from_table(name, table), rng=rng, casters=casters)
    block = {k: v for k, v in table.items() if k not in ("type", "name")}
    _check_keys(f"sensors.{name}", block, AIRSIM_KEYS[kind])
    return _build(kind, name, block, rng=rng, origin=origin, casters=casters)
