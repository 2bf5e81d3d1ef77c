"""IMU configuration (AirSim `SensorType` 2, `ImuSimple`).

Defaults are AirSim's `ImuSimpleParams` (MPU-6000 class, after Greenheck 2009): gyro angular random
walk 0.3 deg/sqrt(h), bias stability 4.6 deg/h with tau 500 s; accelerometer velocity random walk
0.24 mg/sqrt(Hz), bias stability 36 ug with tau 800 s; internal sample time 1 ms. SI inside:
`from_airsim_settings` converts AirSim's units (deg/sqrt(h), deg/h, mg, ug) exactly as AirSim does.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from asvsim.sensors.frames import SensorMount

#: standard gravity AirSim uses, m/s^2.
GRAVITY = 9.80665


@dataclass(frozen=True, kw_only=True)
class ImuCfg:
    """An IMU.

    Attributes:
        name: sensor name.
        generate_noise: add white noise and bias random walks (AirSim settings `GenerateNoise`).
        gyro_arw: gyro angular random walk, rad/sqrt(s); white noise sigma = arw / sqrt(dt).
        gyro_bias_stability: gyro bias stability, rad/s; bias walk sigma per step
            = stability / sqrt(tau) * sqrt(dt).
        gyro_tau_s: gyro bias correlation time, s.
        accel_vrw: accelerometer velocity random walk, m/s^2 * sqrt(s); sigma = vrw / sqrt(dt).
        accel_bias_stability: accelerometer bias stability, m/s^2.
        accel_tau_s: accelerometer bias correlation time, s.
        gyro_turn_on_bias, accel_turn_on_bias: initial biases (rad/s, m/s^2), body frame.
        min_sample_time_s: lower bound of dt in the noise formulas (AirSim: 1 ms).
        update_frequency_hz: output rate (AirSim updates every physics tick), Hz.
        mount: IMU pose on the vessel (the lever arm adds the rotational accelerations).
    """

    name: str = "imu"
    generate_noise: bool = False
    gyro_arw: float = 0.30 / math.sqrt(3600.0) * math.pi / 180.0
    gyro_bias_stability: float = 4.6 / 3600.0 * math.pi / 180.0
    gyro_tau_s: float = 500.0
    accel_vrw: float = 0.24 * GRAVITY / 1.0e3
    accel_bias_stability: float = 36.0e-6 * GRAVITY
    accel_tau_s: float = 800.0
    gyro_turn_on_bias: tuple[float, float, float] = (0.0, 0.0, 0.0)
    accel_turn_on_bias: tuple[float, float, float] = (0.0, 0.0, 0.0)
    min_sample_time_s: float = 1e-3
    update_frequency_hz: float = 100.0
    mount: SensorMount = field(default_factory=SensorMount)

    def __post_init__(self) -> None:
        """Validate every field; raises ValueError naming the field and the allowed values."""
        err = []
        for nm in ("gyro_arw", "gyro_bias_stability", "accel_vrw", "accel_bias_stability"):
            v = getattr(self, nm)
            if not (math.isfinite(v) and v >= 0):
                err.append(f"{nm} must be a finite number >= 0, got {v!r}")
        for nm in ("gyro_tau_s", "accel_tau_s", "min_sample_time_s", "update_frequency_hz"):
            v = getattr(self, nm)
            if not (math.isfinite(v) and v > 0):
                err.append(f"{nm} must be a finite number > 0, got {v!r}")
        for nm in ("gyro_turn_on_bias", "accel_turn_on_bias"):
            v = getattr(self, nm)
            if len(v) != 3 or not all(math.isfinite(x) for x in v):
                err.append(f"{nm} must be three finite numbers, got {v!r}")
        if err:
            raise ValueError("ImuCfg: " + "; ".join(err))

    @property
    def update_period_s(self) -> float:
        """Seconds between outputs."""
        return 1.0 / self.update_frequency_hz

    @staticmethod
    def from_airsim_settings(name: str, block: Mapping[str, Any]) -> ImuCfg:
        """Build from an AirSim settings.json sensor block (AirSim units, converted as AirSim does)."""
        d = ImuCfg()

        def num(key: str) -> float | None:
            v = block.get(key)
            if v is None:
                return None
            if isinstance(v, bool) or not isinstance(v, int | float):
                raise ValueError(f"Sensors.{name}.{key} must be a number, got {v!r}")
            return float(v)

        arw, gbs, vrw, abs_ = (
            num(k) for k in ("AngularRandomWalk", "GyroBiasStability", "VelocityRandomWalk", "AccelBiasStability")
        )
        gtau, atau = num("GyroBiasStabilityTau"), num("AccelBiasStabilityTau")
        return ImuCfg(
            name=name,
            generate_noise=bool(block.get("GenerateNoise", False)),
            gyro_arw=d.gyro_arw if arw is None else arw / math.sqrt(3600.0) * math.pi / 180.0,
            gyro_bias_stability=d.gyro_bias_stability if gbs is None else gbs / 3600.0 * math.pi / 180.0,
            gyro_tau_s=d.gyro_tau_s if gtau is None else gtau,
            accel_vrw=d.accel_vrw if vrw is None else vrw * GRAVITY / 1.0e3,
            accel_bias_stability=d.accel_bias_stability if abs_ is None else abs_ * 1e-6 * GRAVITY,
            accel_tau_s=d.accel_tau_s if atau is None else atau,
            mount=SensorMount(p_bs_b=(num("X") or 0.0, num("Y") or 0.0, num("Z") or 0.0)),
        )
