"""One path from configuration to sensors: AirSim settings blocks, scenario tables, Python configs.

Every entry point builds the sensor's one typed config (`LidarCfg`, `GnssCfg`, `ImuCfg`,
`RadarCfg`), which holds the one validation, and `sensor_from_cfg` turns a config into a sensor:

- `sensor_cfg_from_airsim(name, block, ...)`: a `Vehicles.<v>.Sensors.<name>` block of settings.json
  (SensorType 2 IMU, 3 GPS, 6 LiDAR; AirSim units and key names, as `*Cfg.from_airsim_settings`).
  `asvsim.rpc.settings` parses settings.json with it.
- `sensor_cfg_from_table(table, ...)`: one entry of a scenario file's `[[vessels.sensors]]` list:
  `type = "lidar" | "gnss" | "imu"` with the AirSim keys of that sensor (e.g. `NumberOfChannels`,
  `Range`, `X`, `Z`, `Yaw` in degrees), or `type = "radar"` with `RadarCfg` field names in SI units
  (`range_m`, `image_size_px`, `horizontal_beamwidth_deg` in degrees, ...), optional `X, Y, Z` mount
  and a `clutter` sub-table of `ClutterCfg` fields (`wind_from_deg` in degrees). `name` defaults to
  the type. Unknown keys raise ValueError naming the key and the allowed ones.
- Python: construct the config (`LidarCfg(channels=16, ...)`); the same limits apply.

`sensor_from_airsim` and `sensor_from_table` are the two first followed by `sensor_from_cfg`;
`sensors_from_tables` builds a vessel's whole list (what a scenario file's vessel declares).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from asvsim.sensors.config_check import COMMON_KEYS, SENSOR_IGNORED_KEYS
from asvsim.sensors.gnss import config as gnss_cfg
from asvsim.sensors.gnss.config import GeoOrigin, GnssCfg
from asvsim.sensors.gnss.sensor import Gnss
from asvsim.sensors.imu import config as imu_cfg
from asvsim.sensors.imu.config import ImuCfg
from asvsim.sensors.imu.sensor import Imu
from asvsim.sensors.lidar import config as lidar_cfg
from asvsim.sensors.lidar.config import LidarCfg
from asvsim.sensors.lidar.sensor import Lidar
from asvsim.sensors.radar.config import RadarCfg
from asvsim.sensors.radar.sensor import Radar
from asvsim.sensors.world_view import CasterCache

#: Every key an AirSim block (or a scenario table) of each sensor type may have.
AIRSIM_KEYS: dict[str, frozenset[str]] = {
    "lidar": lidar_cfg.AIRSIM_KEYS | lidar_cfg.AIRSIM_IGNORED_KEYS | COMMON_KEYS,
    "gnss": gnss_cfg.AIRSIM_KEYS | SENSOR_IGNORED_KEYS | COMMON_KEYS,
    "imu": imu_cfg.AIRSIM_KEYS | SENSOR_IGNORED_KEYS | COMMON_KEYS,
}
#: AirSim SensorType id of each modelled sensor.
SENSOR_TYPE_IDS = {2: "imu", 3: "gnss", 6: "lidar"}

SensorCfg = LidarCfg | GnssCfg | ImuCfg | RadarCfg
Sensor = Lidar | Gnss | Imu | Radar


def _airsim_cfg(
    kind: str,
    name: str,
    block: Mapping[str, Any],
    *,
    origin: GeoOrigin | None,
    path: str | None,
    notes: dict[str, list[str]] | None,
    strict: bool,
) -> LidarCfg | GnssCfg | ImuCfg:
    if kind == "lidar":
        return LidarCfg.from_airsim_settings(name, block, path=path, notes=notes, strict=strict)
    if kind == "gnss":
        return GnssCfg.from_airsim_settings(name, block, origin, path=path, notes=notes, strict=strict)
    return ImuCfg.from_airsim_settings(name, block, path=path, notes=notes, strict=strict)


def sensor_cfg_from_airsim(
    name: str,
    block: Mapping[str, Any],
    *,
    origin: GeoOrigin | None = None,
    path: str | None = None,
    notes: dict[str, list[str]] | None = None,
) -> LidarCfg | GnssCfg | ImuCfg:
    """The config of an AirSim settings.json sensor block (SensorType 2, 3 or 6).

    Args:
        name: sensor name (the key under `Sensors`).
        block: the block.
        origin: geodetic point of the NED origin (GNSS only).
        path: key path for messages (default "Sensors.<name>").
        notes: collects ignored / unknown key paths ({"ignored": [], "unknown": []}).
    """
    where = path if path is not None else f"Sensors.{name}"
    st = block.get("SensorType")
    if isinstance(st, bool) or st not in SENSOR_TYPE_IDS:
        raise ValueError(f"{where}.SensorType must be one of 2 (imu), 3 (gps), 6 (lidar); got {st!r}")
    return _airsim_cfg(SENSOR_TYPE_IDS[st], name, block, origin=origin, path=where, notes=notes, strict=False)


def sensor_cfg_from_table(
    table: Mapping[str, Any], *, origin: GeoOrigin | None = None, path: str = "sensors"
) -> SensorCfg:
    """The config of one scenario-file sensor table (see the module docstring)."""
    if not isinstance(table, Mapping):
        raise ValueError(f"{path}: each sensor must be a table, got {type(table).__name__}")
    kind = table.get("type")
    kinds = ("lidar", "radar", "gnss", "imu")
    if kind not in kinds:
        raise ValueError(f"{path}: type must be one of {', '.join(kinds)}; got {kind!r}")
    name = table.get("name", kind)
    if not isinstance(name, str) or not name:
        raise ValueError(f"{path}.{kind}.name must be a non-empty string, got {name!r}")
    where = f"{path}.{name}"
    if kind == "radar":
        return RadarCfg.from_table(name, table, path=where)
    block = {k: v for k, v in table.items() if k not in ("type", "name")}
    return _airsim_cfg(kind, name, block, origin=origin, path=where, notes=None, strict=True)


def sensor_from_cfg(
    cfg: SensorCfg, *, rng: np.random.Generator | None = None, casters: CasterCache | None = None
) -> Sensor:
    """The sensor of a config (`rng` for noise and clutter, `casters` shared by ray-casting sensors)."""
    if isinstance(cfg, LidarCfg):
        return Lidar(cfg, rng=rng, casters=casters)
    if isinstance(cfg, RadarCfg):
        return Radar(cfg, rng=rng, casters=casters)
    if isinstance(cfg, GnssCfg):
        return Gnss(cfg, rng=rng)
    if isinstance(cfg, ImuCfg):
        return Imu(cfg, rng=rng)
    raise ValueError(f"cfg must be a LidarCfg, RadarCfg, GnssCfg or ImuCfg, got {type(cfg).__name__}")


def sensor_from_airsim(
    name: str,
    block: Mapping[str, Any],
    *,
    rng: np.random.Generator | None = None,
    origin: GeoOrigin | None = None,
    casters: CasterCache | None = None,
) -> Lidar | Gnss | Imu:
    """A sensor from an AirSim settings.json sensor block (SensorType 2, 3 or 6)."""
    sensor = sensor_from_cfg(sensor_cfg_from_airsim(name, block, origin=origin), rng=rng, casters=casters)
    assert not isinstance(sensor, Radar)  # no AirSim SensorType is a radar
    return sensor


def radar_cfg_from_table(name: str, table: Mapping[str, Any]) -> RadarCfg:
    """A `RadarCfg` from a scenario table (`RadarCfg.from_table`)."""
    return RadarCfg.from_table(name, table)


def sensor_from_table(
    table: Mapping[str, Any],
    *,
    rng: np.random.Generator | None = None,
    origin: GeoOrigin | None = None,
    casters: CasterCache | None = None,
) -> Sensor:
    """A sensor from one scenario-file table (see the module docstring)."""
    return sensor_from_cfg(sensor_cfg_from_table(table, origin=origin), rng=rng, casters=casters)


def sensors_from_tables(
    tables: Sequence[Mapping[str, Any]],
    *,
    rng: np.random.Generator,
    origin: GeoOrigin | None = None,
    casters: CasterCache | None = None,
    path: str = "sensors",
) -> list[Sensor]:
    """The sensors of one vessel's scenario tables, in order, each with its own generator.

    The generators are drawn from `rng` (so adding a sensor does not change the noise of the others
    before it). All tables are checked before any sensor is made; two sensors of one name raise
    ValueError.
    """
    cfgs = [sensor_cfg_from_table(t, origin=origin, path=f"{path}[{i}]") for i, t in enumerate(tables)]
    names = [c.name for c in cfgs]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"{path}: sensor names must be unique on a vessel, got {dup} more than once")
    seeds = rng.integers(0, 2**63 - 1, size=len(cfgs))
    return [
        sensor_from_cfg(c, rng=np.random.default_rng(int(s)), casters=casters) for c, s in zip(cfgs, seeds, strict=True)
    ]
