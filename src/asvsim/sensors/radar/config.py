"""Marine radar configuration (PSF emulation over a LiDAR-like scan, paper section III).

Defaults describe a Furuno DRS12A-class X-band pulse radar, the unit the paper mimics: 36 RPM,
a 20 deg vertical beam (the scan's elevation span, as in the paper), 1.8 deg horizontal beamwidth
(4 ft open array class), 12 kW peak power, 9.41 GHz, shortest pulse 0.08 us (range resolution
c tau / 2 = 12 m), a 5 km instrumented range (the paper's choice). These are class values for
simulation, not a vendor specification.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

from asvsim.sensors.config_check import BlockReader
from asvsim.sensors.frames import SensorMount

#: default elevations of the radar's emulating scan, degrees (clipped to the vertical beam).
DEFAULT_SCAN_ELEVATIONS_DEG = (10.0, 6.0, 3.0, 1.5, 0.8, 0.4, 0.2, 0.0, -0.1, -0.2, -0.4, -0.8, -1.5, -3.0, -6.0, -10.0)
#: speed of light, m/s.
C_LIGHT = 299_792_458.0


@dataclass(frozen=True, kw_only=True)
class ClutterCfg:
    """Sea clutter and receiver noise.

    Model (documented in `asvsim.sensors.radar.clutter`): mean reflectivity sigma0 from the GIT
    model (Horst, Dyer & Tuley 1978) driven by wind speed and the look direction relative to the
    wind; K-distributed intensity (gamma texture x exponential speckle, Ward 1981; Ward, Tough &
    Watts 2013) with the shape parameter of Ward et al.'s empirical formula (grazing angle,
    resolution cell area, polarisation); radar equation for the clutter-to-noise ratio; thermal
    receiver noise with exponential intensity (Rayleigh amplitude).

    Attributes:
        sea_clutter: draw sea clutter.
        receiver_noise: draw receiver noise.
        wind_speed_mps: wind speed over the water, m/s (drives sigma0); 0 gives no clutter.
        wind_from_rad: direction the wind comes from, world frame, clockwise from north, rad.
        polarisation: "H" (marine radars) or "V".
        swell_term: include Ward's aspect term -cos(2 theta_sw)/3 with the swell along the wind.
        shape_override: fixed K shape nu (> 0) instead of the empirical formula (None: formula).
        stc_range_m: sensitivity time control: clutter power times min(1, (r / stc_range_m)^4)
            (0 = off), metres.
    """

    sea_clutter: bool = True
    receiver_noise: bool = True
    wind_speed_mps: float = 5.0
    wind_from_rad: float = 0.0
    polarisation: Literal["H", "V"] = "H"
    swell_term: bool = False
    shape_override: float | None = None
    stc_range_m: float = 0.0

    def __post_init__(self) -> None:
        """Validate the fields."""
        if not (self.wind_speed_mps >= 0 and math.isfinite(self.wind_speed_mps)):
            raise ValueError(
                f"ClutterCfg.wind_speed_mps must be a finite number >= 0 (m/s), got {self.wind_speed_mps!r}"
            )
        if self.polarisation not in ("H", "V"):
            raise ValueError(f"ClutterCfg.polarisation must be 'H' or 'V', got {self.polarisation!r}")
        if self.shape_override is not None and not self.shape_override > 0:
            raise ValueError(f"ClutterCfg.shape_override must be > 0 or None, got {self.shape_override!r}")
        if not self.stc_range_m >= 0:
            raise ValueError(f"ClutterCfg.stc_range_m must be >= 0 (metres), got {self.stc_range_m!r}")


@dataclass(frozen=True, kw_only=True)
class RadarCfg:
    """A rotating marine pulse radar emulated from a ray-cast scan.

    Attributes:
        name: sensor name.
        mode: "paper" (world-scale PSF, resolution from beamwidth and pulse length, clutter and
            noise) or "asvsim" (the original `simulate_radar.py` image: 900 x 900, per-frame
            min-max normalisation, divisors 15000 / 5000, range factor 0.2).
        range_m: instrumented range (image half-width), metres.
        min_range_m: blind range around the antenna (own hull, mast), metres.
        rotations_per_min: antenna speed; `update_period_s = 60 / rotations_per_min`.
        horizontal_beamwidth_rad: azimuth beamwidth alpha (-3 dB), rad.
        vertical_beamwidth_rad: elevation span of the emulating scan (paper: 20 deg), rad,
            symmetric about the horizon.
        pulse_length_s: transmitted pulse length tau, s (range resolution c tau / 2).
        range_beta_rad: the paper's beta: when set, the range semi-axis is r tan(beta / 2)
            (eq. 14) instead of c tau / 4.
        frequency_hz, peak_power_w, noise_figure_db, losses_db: radar equation terms.
        scan_elevations_rad: elevations of the emulating scan's channels, rad, within the vertical
            beam; None: `DEFAULT_SCAN_ELEVATIONS_DEG` clipped to the beam (dense near the horizon,
            where distant objects subtend fractions of a degree; a uniform 20 deg fan misses them).
        scan_azimuths: azimuth rays of the emulating scan per revolution.
        image_size_px: G, the Cartesian image is G x G pixels, 2 range_m wide.
        n_range_bins: PPI range bins (None: G // 2); n_azimuth_bins: PPI azimuth bins.
        orientation: "north_up" (display up = north) or "head_up" (up = antenna x axis).
        reflectivity: "ideal" (every reflector shows at full intensity, the paper's binary PSF) or
            "cosine" (echo power proportional to the cosine of the incidence angle, shown
            log-compressed: 1 + 10 log10(cos) / dynamic_range_db; flat land and decks seen at grazing
            incidence appear dimmer than walls facing the radar).
        display_threshold_db: echo power above mean noise that shows as 0 on the display, dB.
        dynamic_range_db: power span from display 0 to display 1 (saturation), dB.
        detection_threshold: image value a pixel needs to belong to a detection (0..1].
        min_detection_area_m2: smallest blob reported, square metres.
        clutter: sea clutter and noise configuration.
        mount: antenna pose on the vessel (z negative: above the water line).
    """

    name: str = "radar"
    mode: Literal["paper", "asvsim"] = "paper"
    range_m: float = 5000.0
    min_range_m: float = 20.0
    rotations_per_min: float = 36.0
    horizontal_beamwidth_rad: float = math.radians(1.8)
    vertical_beamwidth_rad: float = math.radians(20.0)
    pulse_length_s: float = 0.08e-6
    range_beta_rad: float | None = None
    frequency_hz: float = 9.41e9
    peak_power_w: float = 12e3
    noise_figure_db: float = 5.0
    losses_db: float = 6.0
    scan_elevations_rad: tuple[float, ...] | None = None
    scan_azimuths: int = 2048
    image_size_px: int = 1024
    n_range_bins: int | None = None
    n_azimuth_bins: int = 2048
    orientation: Literal["north_up", "head_up"] = "north_up"
    reflectivity: Literal["ideal", "cosine"] = "ideal"
    display_threshold_db: float = 6.0
    dynamic_range_db: float = 40.0
    detection_threshold: float = 0.5
    min_detection_area_m2: float = 0.0
    clutter: ClutterCfg = field(default_factory=ClutterCfg)
    mount: SensorMount = field(default_factory=lambda: SensorMount(p_bs_b=(0.0, 0.0, -5.0)))

    def __post_init__(self) -> None:
        """Validate every field; raises ValueError naming the field and the allowed values."""
        err = []

        def positive(nm: str) -> None:
            v = getattr(self, nm)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                err.append(f"{nm} must be a finite number > 0, got {v!r}")

        if self.mode not in ("paper", "asvsim"):
            err.append(f"mode must be 'paper' or 'asvsim', got {self.mode!r}")
        if self.reflectivity not in ("ideal", "cosine"):
            err.append(f"reflectivity must be 'ideal' or 'cosine', got {self.reflectivity!r}")
        if self.orientation not in ("north_up", "head_up"):
            err.append(f"orientation must be 'north_up' or 'head_up', got {self.orientation!r}")
        for nm in (
            "range_m",
            "rotations_per_min",
            "horizontal_beamwidth_rad",
            "vertical_beamwidth_rad",
            "pulse_length_s",
            "frequency_hz",
            "peak_power_w",
            "dynamic_range_db",
        ):
            positive(nm)
        if not (0 <= self.min_range_m < self.range_m):
            err.append(f"min_range_m must be in [0, range_m), got {self.min_range_m!r}")
        if self.range_beta_rad is not None and not (0 < self.range_beta_rad < math.pi):
            err.append(f"range_beta_rad must be in (0, pi) or None, got {self.range_beta_rad!r}")
        if self.scan_elevations_rad is not None and (
            len(self.scan_elevations_rad) == 0
            or any(abs(e) > self.vertical_beamwidth_rad / 2 + 1e-12 for e in self.scan_elevations_rad)
        ):
            err.append("scan_elevations_rad must be a non-empty tuple of angles within +-vertical_beamwidth_rad/2")
        for nm in ("scan_azimuths", "image_size_px", "n_azimuth_bins"):
            v = getattr(self, nm)
            if not isinstance(v, int) or v < 1:
                err.append(f"{nm} must be an integer >= 1, got {v!r}")
        if self.n_range_bins is not None and (not isinstance(self.n_range_bins, int) or self.n_range_bins < 1):
            err.append(f"n_range_bins must be an integer >= 1 or None, got {self.n_range_bins!r}")
        if not (0 < self.detection_threshold <= 1):
            err.append(f"detection_threshold must be in (0, 1], got {self.detection_threshold!r}")
        if err:
            raise ValueError("RadarCfg: " + "; ".join(err))

    @property
    def scan_elevations(self) -> tuple[float, ...]:
        """Elevations (rad) of the emulating scan's channels."""
        if self.scan_elevations_rad is not None:
            return tuple(self.scan_elevations_rad)
        half = self.vertical_beamwidth_rad / 2.0
        return tuple(e for e in (math.radians(d) for d in DEFAULT_SCAN_ELEVATIONS_DEG) if abs(e) <= half + 1e-12)

    @property
    def update_period_s(self) -> float:
        """Seconds per antenna revolution."""
        return 60.0 / self.rotations_per_min

    @property
    def range_resolution_m(self) -> float:
        """Range resolution c tau / 2, metres."""
        return C_LIGHT * self.pulse_length_s / 2.0

    @property
    def metres_per_pixel(self) -> float:
        """Cartesian image scale, metres per pixel."""
        return 2.0 * self.range_m / self.image_size_px

    @property
    def range_bins(self) -> int:
        """Number of PPI range bins."""
        return self.n_range_bins if self.n_range_bins is not None else max(1, self.image_size_px // 2)

    @property
    def wavelength_m(self) -> float:
        """Carrier wavelength, metres."""
        return C_LIGHT / self.frequency_hz

    @classmethod
    def from_table(cls, name: str, table: Mapping[str, Any], *, path: str | None = None) -> RadarCfg:
        """A `RadarCfg` from a scenario-file table.

        The table has the field names in SI units, `horizontal_beamwidth_deg` /
        `vertical_beamwidth_deg` for the beam angles in degrees, an optional `X, Y, Z` mount (m,
        default z -5) and a `clutter` sub-table of `ClutterCfg` fields (`wind_from_deg` in degrees).
        Keys `type` and `name` are the table's own. Unknown keys raise ValueError naming the key.
        """
        where = path if path is not None else f"sensors.{name}"
        fields = {f.name for f in dataclasses.fields(cls)} - {"name", "clutter", "mount"}
        deg = {
            "horizontal_beamwidth_deg": "horizontal_beamwidth_rad",
            "vertical_beamwidth_deg": "vertical_beamwidth_rad",
        }
        r = BlockReader(table, where, fields | set(deg) | {"type", "name", "clutter", "X", "Y", "Z"}, strict=True)
        kw: dict[str, Any] = {k: v for k, v in table.items() if k in fields}
        for k, rad in deg.items():
            if k in table:
                kw[rad] = math.radians(r.number(k, 0.0))
        if kw.get("scan_elevations_rad") is not None:
            kw["scan_elevations_rad"] = tuple(float(e) for e in kw["scan_elevations_rad"])
        cfields = {f.name for f in dataclasses.fields(ClutterCfg)}
        cr = BlockReader(r.obj_of("clutter"), f"{where}.clutter", cfields | {"wind_from_deg"}, strict=True)
        ckw = {k: v for k, v in cr.obj.items() if k in cfields}
        if "wind_from_deg" in cr.obj:
            ckw["wind_from_rad"] = math.radians(cr.number("wind_from_deg", 0.0))
        mount = SensorMount(p_bs_b=(r.number("X", 0.0), r.number("Y", 0.0), r.number("Z", -5.0)))
        try:
            return cls(name=name, clutter=ClutterCfg(**ckw), mount=mount, **kw)
        except TypeError as exc:  # a wrong type inside a dataclass
            raise ValueError(f"{where}: {exc}") from exc
