"""LiDAR scan pattern as pure functions of the configuration (no world needed).

Angle formulas of AirSim/ASVSim's `UnrealLidarSensor` (reference `asvsim-rpc-api.md` §3.3):
azimuth `h_i = start + i (end - start) / (N - 1)` for i = 0..N-1 (both ends; N = 1 gives `start`),
channel elevation `v_k = upper - k (upper - lower) / (C - 1)` (C = 1 gives `upper`). A ray is the
sensor x axis turned by pitch `v_k` then yaw `h_i`; in the sensor frame (x forward, y right,
z down) its direction is `(cos v cos h, cos v sin h, -sin v)`. Ray order is azimuth-major,
channel-minor: ray index `C * i + k`.
"""

from __future__ import annotations

import numpy as np

from asvsim.sensors.lidar.config import LidarCfg


def azimuths_rad(cfg: LidarCfg) -> np.ndarray:
    """(N,) azimuth of each measurement, rad, clockwise from the sensor x axis."""
    n = cfg.measurements_per_cycle
    if n == 1:
        return np.array([cfg.horizontal_fov_start_rad])
    i = np.arange(n)
    return cfg.horizontal_fov_start_rad + i * (cfg.horizontal_fov_end_rad - cfg.horizontal_fov_start_rad) / (n - 1)


def elevations_rad(cfg: LidarCfg) -> np.ndarray:
    """(C,) elevation of each channel, rad, positive up (`channel_elevations_rad` if given)."""
    if cfg.channel_elevations_rad is not None:
        return np.asarray(cfg.channel_elevations_rad, dtype=float)
    c = cfg.channels
    if c == 1:
        return np.array([cfg.vertical_fov_upper_rad])
    k = np.arange(c)
    return cfg.vertical_fov_upper_rad - k * (cfg.vertical_fov_upper_rad - cfg.vertical_fov_lower_rad) / (c - 1)


def scan_pattern(cfg: LidarCfg) -> tuple[np.ndarray, np.ndarray]:
    """Ray starts and unit directions of one revolution in the sensor frame.

    Returns:
        (ray_starts_s (R, 3), ray_dirs_s (R, 3)) with R = C * N, metres / unitless, sensor frame,
        ray index `C * i + k` (azimuth i, channel k). Starts are the sensor origin (zeros).
    """
    h = azimuths_rad(cfg)
    v = elevations_rad(cfg)
    hh, vv = np.meshgrid(h, v, indexing="ij")  # (N, C): azimuth-major
    dirs = np.stack([np.cos(vv) * np.cos(hh), np.cos(vv) * np.sin(hh), -np.sin(vv)], axis=-1).reshape(-1, 3)
    return np.zeros_like(dirs), dirs


def ray_angles_rad(cfg: LidarCfg) -> tuple[np.ndarray, np.ndarray]:
    """(azimuth (R,), elevation (R,)) of every ray in scan order, rad."""
    h = azimuths_rad(cfg)
    v = elevations_rad(cfg)
    hh, vv = np.meshgrid(h, v, indexing="ij")
    return hh.reshape(-1), vv.reshape(-1)
