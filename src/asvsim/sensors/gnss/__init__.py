"""GNSS: `GnssCfg` / `GeoOrigin` (config), `Gnss` (sensor), `GnssData` (a fix)."""

from asvsim.sensors.gnss.config import GeoOrigin, GnssCfg
from asvsim.sensors.gnss.data import GnssData, GnssFixType
from asvsim.sensors.gnss.sensor import Gnss

__all__ = ["GeoOrigin", "Gnss", "GnssCfg", "GnssData", "GnssFixType"]
