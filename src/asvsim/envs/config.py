"""Configuration of the port-navigation task (the paper's RL experiment, Table 5) and its variants.

Everything is a frozen, keyword-only dataclass validated on construction: a wrong value raises
ValueError naming the field and the allowed values. `default_config()` is the paper's set-up;
variants are built with `dataclasses.replace` or the named factories below.

Units: SI (m, s, rad) except the normalised thruster commands (thrust s, angle a with 0.5 =
straight ahead, as `asvsim.dynamics.VesselDynamics.validate_controls`); the LiDAR is an
`asvsim.sensors.lidar_cfg.LidarCfg` (the one sensor configuration type), read back in degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from asvsim.dynamics import MODES, PhysicsMode
from asvsim.sensors.frames import SensorMount
from asvsim.sensors.lidar.config import LidarCfg

ActionKind = Literal["paper", "bow", "reverse", "bow_reverse"]
ACTION_KINDS: tuple[str, ...] = ("paper", "bow", "reverse", "bow_reverse")


def _check_finite(name: str, v: object, lo: float = -math.inf, hi: float = math.inf, lo_open: bool = False) -> None:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ValueError(f"{name}: must be a finite number, got {v!r}")
    if v < lo or v > hi or (lo_open and v == lo):
        br = "(" if lo_open else "["
        raise ValueError(f"{name}: must be in {br}{lo}, {hi}], got {v!r}")


def _pair(name: str, v: object, lo: float = -math.inf, hi: float = math.inf) -> tuple[float, float]:
    if not isinstance(v, (tuple, list)) or len(v) != 2:
        raise ValueError(f"{name}: must be a (min, max) pair, got {v!r}")
    _check_finite(f"{name}[0]", v[0], lo, hi)
    _check_finite(f"{name}[1]", v[1], lo, hi)
    if v[0] > v[1]:
        raise ValueError(f"{name}: min {v[0]} > max {v[1]}")
    return float(v[0]), float(v[1])


def _int(name: str, v: object, lo: int) -> None:
    if isinstance(v, bool) or not isinstance(v, int) or v < lo:
        raise ValueError(f"{name}: must be an integer >= {lo}, got {v!r}")


def paper_lidar() -> LidarCfg:
    """The agent's LiDAR of the paper's Table 5.

    8 channels x 450 steps over the full circle, 1 km, -10..-2 deg, 1 m above the water line (the
    height is not given by the paper; 1 m keeps buoys and quay walls in view down to 0 m); one
    revolution per decision at 4 Hz.
    """
    return LidarCfg(
        name="lidar", channels=8, measurements_per_cycle=450, range_m=1000.0, rotations_per_s=4.0,
        horizontal_fov_start_rad=-math.pi, horizontal_fov_end_rad=math.pi, vertical_fov_upper_rad=math.radians(-2.0),
        vertical_fov_lower_rad=math.radians(-10.0), mount=SensorMount(p_bs_b=(0.0, 0.0, -1.0)),
    )  # fmt: skip


@dataclass(frozen=True, kw_only=True)
class LidarSpec:
    """The agent's LiDAR (a `asvsim.sensors.lidar_cfg.LidarCfg`) and its pooling into sectors.

    Attributes:
        sensor: the LiDAR configuration (default `paper_lidar()`); the task needs a full-circle
            scan, downward channels (both FOV bounds < 0) and a mount at most 50 m above the water.
            Its `rotations_per_s` is replaced by the task's `control_hz` (one scan per decision).
        sectors: number of equal azimuth sectors the ranges are min-pooled into (36 = 10 deg).

    The LiDAR's fields read through: `channels`, `measurements_per_cycle`, `range_m`,
    `vertical_fov_deg` ((lower, upper), degrees, positive up), `mount_z_m` (NED, negative = above
    the water line), `n_rays`.
    """

    sensor: LidarCfg = field(default_factory=paper_lidar)
    sectors: int = 36

    def __post_init__(self) -> None:
        if not isinstance(self.sensor, LidarCfg):
            raise ValueError(f"lidar.sensor: must be a LidarCfg, got {type(self.sensor).__name__}")
        _int("lidar.sectors", self.sectors, 1)
        c = self.sensor
        if not (math.isclose(c.horizontal_fov_start_rad, -math.pi) and math.isclose(c.horizontal_fov_end_rad, math.pi)):
            raise ValueError("lidar.sensor: horizontal FOV must be the full circle (-180..180 deg)")
        if c.measurements_per_cycle < 2:
            raise ValueError(f"lidar.sensor.measurements_per_cycle: must be >= 2, got {c.measurements_per_cycle}")
        lo, hi = self.vertical_fov_deg
        _pair("lidar.vertical_fov_deg", (lo, hi), -89.0, -0.01)
        _check_finite("lidar.mount_z_m", self.mount_z_m, -50.0, 0.0)
        if self.sectors > c.measurements_per_cycle - 1:
            raise ValueError(
                f"lidar.sectors: must be <= measurements_per_cycle - 1 ({c.measurements_per_cycle - 1}), "
                f"got {self.sectors}"
            )

    @property
    def channels(self) -> int:
        """Lasers."""
        return self.sensor.channels

    @property
    def measurements_per_cycle(self) -> int:
        """Azimuth steps per channel, both ends of the FOV measured."""
        return self.sensor.measurements_per_cycle

    @property
    def range_m(self) -> float:
        """Maximum range along the ray, m."""
        return self.sensor.range_m

    @property
    def vertical_fov_deg(self) -> tuple[float, float]:
        """(lower, upper) elevation of the lowest and highest channel, degrees, positive up."""
        return (math.degrees(self.sensor.vertical_fov_lower_rad), math.degrees(self.sensor.vertical_fov_upper_rad))

    @property
    def mount_z_m(self) -> float:
        """Sensor height in the body frame, m, NED (negative = above the water line)."""
        return float(self.sensor.mount.p_bs_b[2])

    @property
    def n_rays(self) -> int:
        """Rays per scan (channels x measurements)."""
        return self.channels * self.measurements_per_cycle


@dataclass(frozen=True, kw_only=True)
class WorldSpec:
    """The procedural port channels (`asvsim.world.pcg.PortParams`) and the traffic in them.

    Attributes:
        segments: (min, max) number of channel sections (= waypoints) per port, drawn uniformly.
            The paper does not give it; 4 sections of 30-60 m fit the 800-step limit at the
            0.7-thrust cruise speed (about 1.5 m/s).
        length_m, angle_deg, width_m: PortParams ranges (section length, turn, width).
        static_obstacles: buoys per episode (4); dynamic_obstacles: moving vessels (2).
        traffic_speed_mps: (min, max) speed of the moving vessels, m/s.
        regen_every: episodes per port (10).
    """

    segments: tuple[int, int] = (4, 4)
    length_m: tuple[float, float] = (30.0, 60.0)
    angle_deg: tuple[float, float] = (-45.0, 45.0)
    width_m: tuple[float, float] = (25.0, 45.0)
    static_obstacles: int = 4
    dynamic_obstacles: int = 2
    traffic_speed_mps: tuple[float, float] = (0.5, 2.0)
    regen_every: int = 10

    def __post_init__(self) -> None:
        s = self.segments
        if not isinstance(s, (tuple, list)) or len(s) != 2 or not all(isinstance(v, int) for v in s):
            raise ValueError(f"world.segments: must be a (min, max) pair of integers, got {s!r}")
        if s[0] < 1 or s[0] > s[1]:
            raise ValueError(f"world.segments: need 1 <= min <= max, got {s!r}")
        object.__setattr__(self, "segments", (int(s[0]), int(s[1])))
        object.__setattr__(self, "length_m", _pair("world.length_m", self.length_m, 1.0))
        object.__setattr__(self, "angle_deg", _pair("world.angle_deg", self.angle_deg, -90.0, 90.0))
        object.__setattr__(self, "width_m", _pair("world.width_m", self.width_m, 8.0))
        object.__setattr__(self, "traffic_speed_mps", _pair("world.traffic_speed_mps", self.traffic_speed_mps, 0.0))
        _int("world.static_obstacles", self.static_obstacles, 0)
        _int("world.dynamic_obstacles", self.dynamic_obstacles, 0)
        _int("world.regen_every", self.regen_every, 1)


@dataclass(frozen=True, kw_only=True)
class RandomizationSpec:
    """Domain randomisation per episode (all off by default; the paper randomises only the world).

    Attributes:
        mass_scale: (min, max) factor on the mass matrix.
        damping_scale: (min, max) factor on every damping coefficient.
        current_speed_mps: (min, max) current speed, m/s; direction uniform.
        wind_speed_mps: (min, max) wind speed, m/s; direction uniform.
    """

    mass_scale: tuple[float, float] = (1.0, 1.0)
    damping_scale: tuple[float, float] = (1.0, 1.0)
    current_speed_mps: tuple[float, float] = (0.0, 0.0)
    wind_speed_mps: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass_scale", _pair("randomization.mass_scale", self.mass_scale, 0.1, 10.0))
        object.__setattr__(self, "damping_scale", _pair("randomization.damping_scale", self.damping_scale, 0.1, 10.0))
        object.__setattr__(
            self, "current_speed_mps", _pair("randomization.current_speed_mps", self.current_speed_mps, 0.0, 5.0)
        )
        object.__setattr__(
            self, "wind_speed_mps", _pair("randomization.wind_speed_mps", self.wind_speed_mps, 0.0, 40.0)
        )

    @property
    def params_randomized(self) -> bool:
        """True when mass or damping vary (the vessel model changes per episode)."""
        return self.mass_scale != (1.0, 1.0) or self.damping_scale != (1.0, 1.0)

    @property
    def enabled(self) -> bool:
        """True when anything is randomised."""
        return self.params_randomized or self.current_speed_mps != (0.0, 0.0) or self.wind_speed_mps != (0.0, 0.0)


@dataclass(frozen=True, kw_only=True)
class PortNavConfig:
    """The port-navigation task (paper Sec. V-B2 and Table 5).

    Attributes:
        vessel: registry name of the vessel (MilliAmpere: rear thruster 0, bow thruster 1).
        action: "paper" (rear thrust in [0, 0.7], rear angle in [0.48, 0.52]); "bow" adds a
            sideways bow thrust in [-bow_max, bow_max]; "reverse" lets the rear thrust run in
            [-0.7, 0.7]; "bow_reverse" both.
        thrust_max: upper bound of the rear thrust command (0.7).
        angle_range: (min, max) rear angle command (0.48, 0.52).
        bow_max: bow thrust bound for the "bow" action spaces.
        control_hz: agent decisions per second (4).
        physics_dt_s: physics step, s (RK4); 0.05 s keeps 5 steps per decision.
        max_steps: decisions before truncation (800).
        waypoint_radius_m: a waypoint counts as reached inside this distance, m (10).
        progress_weight, time_penalty, goal_reward, collision_penalty: eqs. 18-19.
        mode: physics mode ("paper" or "asvsim").
        lidar, world, randomization: sub-configurations.
    """

    vessel: str = "milliampere"
    action: ActionKind = "paper"
    thrust_max: float = 0.7
    angle_range: tuple[float, float] = (0.48, 0.52)
    bow_max: float = 0.5
    control_hz: float = 4.0
    physics_dt_s: float = 0.05
    max_steps: int = 800
    waypoint_radius_m: float = 10.0
    progress_weight: float = 1.0
    time_penalty: float = 0.1
    goal_reward: float = 500.0
    collision_penalty: float = 100.0
    mode: PhysicsMode = "paper"
    lidar: LidarSpec = field(default_factory=LidarSpec)
    world: WorldSpec = field(default_factory=WorldSpec)
    randomization: RandomizationSpec = field(default_factory=RandomizationSpec)

    def __post_init__(self) -> None:
        if self.action not in ACTION_KINDS:
            raise ValueError(f"action: must be one of {', '.join(ACTION_KINDS)}, got {self.action!r}")
        if self.mode not in MODES:
            raise ValueError(f"mode: must be 'paper' or 'asvsim', got {self.mode!r}")
        if not isinstance(self.vessel, str) or not self.vessel:
            raise ValueError(f"vessel: must be a registry name, got {self.vessel!r}")
        _check_finite("thrust_max", self.thrust_max, 0.0, 1.0, lo_open=True)
        object.__setattr__(self, "angle_range", _pair("angle_range", self.angle_range, 0.0, 1.0))
        _check_finite("bow_max", self.bow_max, 0.0, 1.0, lo_open=True)
        _check_finite("control_hz", self.control_hz, 0.0, 100.0, lo_open=True)
        _check_finite("physics_dt_s", self.physics_dt_s, 0.0, 0.5, lo_open=True)
        n = self.control_dt_s / self.physics_dt_s
        if abs(n - round(n)) > 1e-9 or round(n) < 1:
            raise ValueError(
                f"physics_dt_s: 1 / control_hz ({self.control_dt_s} s) must be a whole multiple of it, "
                f"got {self.physics_dt_s}"
            )
        _int("max_steps", self.max_steps, 1)
        _check_finite("waypoint_radius_m", self.waypoint_radius_m, 0.0, lo_open=True)
        for name in ("progress_weight", "time_penalty", "goal_reward", "collision_penalty"):
            _check_finite(name, getattr(self, name))
        for name, cls in (("lidar", LidarSpec), ("world", WorldSpec), ("randomization", RandomizationSpec)):
            if not isinstance(getattr(self, name), cls):
                raise ValueError(f"{name}: must be a {cls.__name__}, got {type(getattr(self, name)).__name__}")

    @property
    def control_dt_s(self) -> float:
        """Seconds per agent decision."""
        return 1.0 / self.control_hz

    @property
    def substeps(self) -> int:
        """Physics steps per decision."""
        return int(round(self.control_dt_s / self.physics_dt_s))

    @property
    def uses_bow(self) -> bool:
        """The action space includes the bow thruster."""
        return self.action in ("bow", "bow_reverse")

    @property
    def uses_reverse(self) -> bool:
        """The rear thrust may be negative (astern)."""
        return self.action in ("reverse", "bow_reverse")


def default_config() -> PortNavConfig:
    """The paper's task: MilliAmpere, rear thruster only, Table 5 values."""
    return PortNavConfig()


def extended_config() -> PortNavConfig:
    """The paper's task with the bow thruster and reverse thrust in the action space."""
    return PortNavConfig(action="bow_reverse")


def randomized_config() -> PortNavConfig:
    """The paper's task with domain randomisation of mass, damping, current and wind."""
    return PortNavConfig(
        randomization=RandomizationSpec(
            mass_scale=(0.8, 1.2), damping_scale=(0.8, 1.2), current_speed_mps=(0.0, 0.3), wind_speed_mps=(0.0, 6.0)
        )
    )


def bow_config() -> PortNavConfig:
    """The paper's task with a sideways bow thrust added to the action space."""
    return PortNavConfig(action="bow")


def reverse_config() -> PortNavConfig:
    """The paper's task with astern thrust allowed on the rear unit."""
    return PortNavConfig(action="reverse")


#: named task variants (the registered ids' `variant` argument).
VARIANTS = {
    "paper": default_config,
    "bow": bow_config,
    "reverse": reverse_config,
    "extended": extended_config,
    "randomized": randomized_config,
}


def config_for(variant: str = "paper", config: PortNavConfig | None = None) -> PortNavConfig:
    """`config` if given, else the named variant's configuration."""
    if config is not None:
        if not isinstance(config, PortNavConfig):
            raise ValueError(f"config: must be a PortNavConfig, got {type(config).__name__}")
        return config
    if variant not in VARIANTS:
        raise ValueError(f"variant: must be one of {', '.join(VARIANTS)}, got {variant!r}")
    return VARIANTS[variant]()
