"""LiDAR configuration (AirSim `SensorType` 6, as ASVSim's settings.json describes it).

Internally SI (m, s, rad); `LidarCfg.from_airsim_settings` converts an AirSim sensor block
(degrees, Hz) at the edge. Defaults are AirSim's for a non-multirotor vehicle.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from asvsim.sensors.frames import SensorMount


@dataclass(frozen=True, kw_only=True)
class LidarCfg:
    """A rotating multi-channel LiDAR.

    Attributes:
        name: sensor name (AirSim: the key under `Sensors`).
        channels: number of lasers (NumberOfChannels), >= 1.
        measurements_per_cycle: azimuth steps per revolution (MeasurementsPerCycle), >= 1.
        range_m: maximum range (Range), metres, > 0.
        rotations_per_s: revolutions per second (RotationsPerSecond), > 0; one full revolution is
            cast at each update, so `update_period_s = 1 / rotations_per_s`.
        horizontal_fov_start_rad, horizontal_fov_end_rad: azimuth of the first and the last
            measurement (HorizontalFOVStart/End), rad, clockwise from the sensor x axis; both ends
            are measured (AirSim: `start + i (end - start) / (N - 1)`).
        vertical_fov_upper_rad, vertical_fov_lower_rad: elevation of the first and the last
            channel (VerticalFOVUpper/Lower), rad, positive up (channel k at
            `upper - k (upper - lower) / (C - 1)`).
        channel_elevations_rad: explicit elevation of every channel (rad, positive up), overriding
            `channels` and the vertical FOV formula (non-uniform layouts; the radar scan uses it to
            sample densely near the horizon). None: AirSim's uniform channels.
        mount: pose on the vessel (X, Y, Z, Roll, Pitch, Yaw).
        generate_noise: add Gaussian range noise (GenerateNoise).
        min_noise_std_m: noise standard deviation at range 0 (MinNoiseStandardDeviation), metres.
        noise_distance_scale: factor on the standard deviation at full range (NoiseDistanceScale):
            sigma(d) = min_noise_std_m * (1 + d / range_m * (noise_distance_scale - 1)).
        water_returns: the water surface reflects (off in the original: UE's water has no collision).
    """

    name: str = "lidar"
    channels: int = 16
    measurements_per_cycle: int = 512
    range_m: float = 100.0
    rotations_per_s: float = 10.0
    horizontal_fov_start_rad: float = 0.0
    horizontal_fov_end_rad: float = 2.0 * math.pi
    vertical_fov_upper_rad: float = math.radians(10.0)
    vertical_fov_lower_rad: float = math.radians(-10.0)
    channel_elevations_rad: tuple[float, ...] | None = None
    mount: SensorMount = field(default_factory=SensorMount)
    generate_noise: bool = False
    min_noise_std_m: float = 0.0
    noise_distance_scale: float = 1.0
    water_returns: bool = False

    def __post_init__(self) -> None:
        """Validate every field; raises ValueError naming the field and the allowed values."""
        errors = []
        if not isinstance(self.channels, int) or self.channels < 1:
            errors.append(f"channels must be an integer >= 1, got {self.channels!r}")
        if not isinstance(self.measurements_per_cycle, int) or self.measurements_per_cycle < 1:
            errors.append(f"measurements_per_cycle must be an integer >= 1, got {self.measurements_per_cycle!r}")
        if not (self.range_m > 0 and math.isfinite(self.range_m)):
            errors.append(f"range_m must be a finite number > 0 (metres), got {self.range_m!r}")
        if not (self.rotations_per_s > 0 and math.isfinite(self.rotations_per_s)):
            errors.append(f"rotations_per_s must be > 0, got {self.rotations_per_s!r}")
        for nm in ("horizontal_fov_start_rad", "horizontal_fov_end_rad"):
            if not math.isfinite(getattr(self, nm)):
                errors.append(f"{nm} must be finite (rad)")
        for nm in ("vertical_fov_upper_rad", "vertical_fov_lower_rad"):
            v = getattr(self, nm)
            if not (math.isfinite(v) and -math.pi / 2 <= v <= math.pi / 2):
                errors.append(f"{nm} must be in [-pi/2, pi/2] rad, got {v!r}")
        if self.channel_elevations_rad is not None:
            ce = self.channel_elevations_rad
            if len(ce) != self.channels or not all(math.isfinite(v) and abs(v) <= math.pi / 2 for v in ce):
                errors.append(
                    f"channel_elevations_rad must hold `channels` ({self.channels}) angles in [-pi/2, pi/2], got {ce!r}"
                )
        if not (self.min_noise_std_m >= 0):
            errors.append(f"min_noise_std_m must be >= 0 (metres), got {self.min_noise_std_m!r}")
        if not (self.noise_distance_scale >= 0):
            errors.append(f"noise_distance_scale must be >= 0, got {self.noise_distance_scale!r}")
        if errors:
            raise ValueError("LidarCfg: " + "; ".join(errors))

    @property
    def update_period_s(self) -> float:
        """Seconds between two updates (one revolution)."""
        return 1.0 / self.rotations_per_s

    @property
    def n_rays(self) -> int:
        """Rays per revolution, `channels * measurements_per_cycle`."""
        return self.channels * self.measurements_per_cycle

    @staticmethod
    def from_airsim_settings(name: str, block: Mapping[str, Any]) -> LidarCfg:
        """Build from an AirSim settings.json sensor block (degrees, metres; case-sensitive keys)."""

        def num(key: str, default: float) -> float:
            v = block.get(key, default)
            if isinstance(v, bool) or not isinstance(v, int | float):
                raise ValueError(f"Sensors.{name}.{key} must be a number, got {v!r}")
            return float(v)

        def integer(key: str, default: int) -> int:
            v = block.get(key, default)
            if isinstance(v, bool) or not isinstance(v, int):
                raise ValueError(f"Sensors.{name}.{key} must be an integer, got {v!r}")
            return v

        return LidarCfg(
            name=name,
            channels=integer("NumberOfChannels", 16),
            measurements_per_cycle=integer("MeasurementsPerCycle", 512),
            range_m=num("Range", 100.0),
            rotations_per_s=num("RotationsPerSecond", 10.0),
            horizontal_fov_start_rad=math.radians(num("HorizontalFOVStart", 0.0)),
            horizontal_fov_end_rad=math.radians(num("HorizontalFOVEnd", 360.0)),
            vertical_fov_upper_rad=math.radians(num("VerticalFOVUpper", 10.0)),
            vertical_fov_lower_rad=math.radians(num("VerticalFOVLower", -10.0)),
            mount=SensorMount(
                p_bs_b=(num("X", 0.0), num("Y", 0.0), num("Z", 0.0)),
                roll_rad=math.radians(num("Roll", 0.0)),
                pitch_rad=math.radians(num("Pitch", 0.0)),
                yaw_rad=math.radians(num("Yaw", 0.0)),
            ),
            generate_noise=bool(block.get("GenerateNoise", False)),
            min_noise_std_m=num("MinNoiseStandardDeviation", 0.0),
            noise_distance_scale=num("NoiseDistanceScale", 1.0),
        )
