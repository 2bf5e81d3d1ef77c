"""Radar measurement container."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from asvsim.sensors.radar.detect import RadarDetections


@dataclass(frozen=True)
class RadarData:
    """One antenna revolution of a radar carried by each of N vessels.

    Attributes:
        time_s: simulation time, seconds.
        mode: "paper" or "asvsim" (see `RadarCfg.mode`).
        image: paper mode: (N, G, G) float32 display image in [0, 1], radar at the centre,
            `metres_per_pixel` per pixel, rows from the display's top (north or bow) down, columns
            left to right (west to east for north-up). asvsim mode: (N, 900, 900, 3) uint8, the
            original's `radarPSF`.
        ppi: (N, n_range, n_azimuth) float32 display values on the polar grid (range bin k covers
            [k, k+1) range_m / n_range; azimuth bin j is centred on j 2 pi / n_azimuth clockwise
            from the display's up axis); None in asvsim mode.
        echo_power: (N, n_range, n_azimuth) float32 sea clutter plus receiver noise power relative to
            the mean noise power (linear); None in asvsim mode or when both are disabled.
        lidar_image: asvsim mode: (N, 900, 900, 3) uint8, the original's `lidar` dot image; else None.
        points_n: per vessel, the (P, 3) reflector points used (world NED, metres).
        p_radar_n: (N, 3) antenna position, world NED, metres.
        display_heading_rad: (N,) world heading of the display's up axis, rad.
        metres_per_pixel: image scale (paper mode), metres.
        detections: per vessel, the ARPA-like blobs (empty in asvsim mode).
    """

    time_s: float
    mode: str
    image: np.ndarray
    ppi: np.ndarray | None
    echo_power: np.ndarray | None
    lidar_image: np.ndarray | None
    points_n: tuple[np.ndarray, ...]
    p_radar_n: np.ndarray
    display_heading_rad: np.ndarray
    metres_per_pixel: float
    detections: tuple[RadarDetections, ...]
