"""Marine radar: `RadarCfg` / `ClutterCfg` (config), `Radar` (sensor), `RadarData` (one image).

Modules: `config`, `sensor` (`Radar`, `RadarRenderer`), `data`, `detect` (ARPA-like blobs), `psf`
(point-spread renderers), `clutter` (GIT sigma0, K-distribution), `asvsim_image` (the original's
dot image, asvsim mode).
"""

from asvsim.sensors.radar.config import ClutterCfg, RadarCfg
from asvsim.sensors.radar.data import RadarData
from asvsim.sensors.radar.detect import RadarDetections
from asvsim.sensors.radar.sensor import Radar

__all__ = ["ClutterCfg", "Radar", "RadarCfg", "RadarData", "RadarDetections"]
