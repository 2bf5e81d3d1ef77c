"""Marine radar emulated from a ray-cast scan with the paper's PSF (section III).

Sea clutter, receiver noise and an ARPA-like detector complete it.

Pipeline per revolution: (1) a LiDAR-like scan (360 deg azimuth, the vertical beam as elevation
span, `range_m`) against the scene; hits on the water surface stop a ray and are dropped, hits
closer than `min_range_m` are dropped (blind zone, own hull); shadowing behind solid objects is
therefore exact. (2) The points are rasterised on the PPI grid and spread by the PSF
(`asvsim.sensors.radar.psf`). (3) Sea clutter (K-distributed, GIT mean) and receiver noise are
drawn per PPI cell (`asvsim.sensors.radar.clutter`); clutter exists only over water in front of
the first return of each azimuth (shadowed behind it). (4) Display values: reflector cells are 1
(the paper's ideal reflectors), clutter and noise are log-compressed
`clip((10 log10(P / N) - threshold_db) / dynamic_range_db, 0, 1)`. (5) The PPI is resampled to
the G x G Cartesian image, and blobs of the image become detections.

`mode="asvsim"` instead returns the original `simulate_radar.py` images of the planar scan points
(sensor frame x, y), for comparison with ASVSim results.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from asvsim.sensors.base import SensorBase
from asvsim.sensors.frames import BodyPose
from asvsim.sensors.lidar.config import LidarCfg
from asvsim.sensors.lidar.sensor import Lidar
from asvsim.sensors.radar.asvsim_image import simulate_psf
from asvsim.sensors.radar.clutter import clutter_to_noise, sample_k_intensity, upwind_ratio, ward_k_shape
from asvsim.sensors.radar.config import ClutterCfg, RadarCfg
from asvsim.sensors.radar.data import RadarData
from asvsim.sensors.radar.detect import RadarDetections, detect_blobs
from asvsim.sensors.radar.psf import polar_lookup, polar_to_cartesian, render_polar
from asvsim.sensors.raycast import WATER_INDEX, SceneCaster
from asvsim.sensors.world_view import CasterCache, body_pose
from asvsim.world.scene import SceneObject


def scan_cfg(cfg: RadarCfg) -> LidarCfg:
    """The LiDAR-like scan that emulates the radar's beam (no duplicate azimuth at 360 deg)."""
    n = cfg.scan_azimuths
    return LidarCfg(
        name=cfg.name + "/scan",
        channels=len(cfg.scan_elevations),
        measurements_per_cycle=n,
        range_m=cfg.range_m,
        rotations_per_s=cfg.rotations_per_min / 60.0,
        horizontal_fov_start_rad=0.0,
        horizontal_fov_end_rad=2.0 * math.pi * (n - 1) / n if n > 1 else 0.0,
        vertical_fov_upper_rad=cfg.vertical_beamwidth_rad / 2.0,
        vertical_fov_lower_rad=-cfg.vertical_beamwidth_rad / 2.0,
        channel_elevations_rad=cfg.scan_elevations,
        mount=cfg.mount,
        water_returns=True,
    )


class RadarRenderer:
    """Turns reflector points into PPI / Cartesian images (precomputes the polar lookup table)."""

    def __init__(self, cfg: RadarCfg) -> None:
        self.cfg = cfg
        self.n_range = cfg.range_bins
        self.n_azimuth = cfg.n_azimuth_bins
        self.lookup = polar_lookup(
            image_size_px=cfg.image_size_px,
            metres_per_pixel=cfg.metres_per_pixel,
            range_m=cfg.range_m,
            n_range=self.n_range,
            n_azimuth=self.n_azimuth,
        )
        dr = cfg.range_m / self.n_range
        self.range_centres_m = (np.arange(self.n_range) + 0.5) * dr
        self.azimuth_centres_rad = np.arange(self.n_azimuth) * 2.0 * math.pi / self.n_azimuth

    def render(
        self,
        uv_m: np.ndarray,
        *,
        rng: np.random.Generator | None = None,
        antenna_height_m: float = 5.0,
        display_heading_rad: float = 0.0,
        clutter: ClutterCfg | None = None,
        intensity: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """(ppi display (n_r, n_az), Cartesian image (G, G), echo power (n_r, n_az) or None).

        Args:
            uv_m: (P, 2) reflectors in the display frame (up, right) from the antenna, metres.
            rng: generator for clutter and noise (required when either is enabled).
            antenna_height_m: antenna height above the water, metres (grazing angle).
            display_heading_rad: world heading of the display's up axis (for the wind direction).
            clutter: clutter / noise settings for this frame (default `cfg.clutter`).
            intensity: (P,) display value of each reflector in [0, 1] (default 1: ideal reflectors).
        """
        cfg = self.cfg
        targets, raw = render_polar(
            uv_m,
            range_m=cfg.range_m,
            n_range=self.n_range,
            n_azimuth=self.n_azimuth,
            beamwidth_rad=cfg.horizontal_beamwidth_rad,
            pulse_length_s=cfg.pulse_length_s,
            intensity=intensity,
        )
        cl = cfg.clutter if clutter is None else clutter
        power = None
        if cl.sea_clutter or cl.receiver_noise:
            if rng is None:
                raise ValueError("rng: a numpy.random.Generator is required for sea clutter / receiver noise")
            power = np.zeros((self.n_range, self.n_azimuth), np.float32)
            if cl.sea_clutter and cl.wind_speed_mps > 0:
                self._add_clutter(power, raw, rng, antenna_height_m, display_heading_rad, cl)
            if cl.receiver_noise:
                power += rng.standard_exponential(power.shape, dtype=np.float32)
            # log display only where the echo exceeds the threshold (elsewhere it shows as 0)
            above = np.flatnonzero(power > np.float32(10.0 ** (cfg.display_threshold_db / 10.0)))
            disp = np.zeros(power.size, np.float32)
            disp[above] = (10.0 * np.log10(power.ravel()[above]) - cfg.display_threshold_db) / cfg.dynamic_range_db
            ppi = np.maximum(targets, np.minimum(disp, 1.0).reshape(power.shape))
        else:
            ppi = targets
        return ppi, polar_to_cartesian(ppi, self.lookup), power

    def _add_clutter(
        self,
        power: np.ndarray,
        raw: np.ndarray,
        rng: np.random.Generator,
        h: float,
        heading: float,
        cl: ClutterCfg,
    ) -> None:
        cfg = self.cfg
        # clutter exists in front of the first solid return of each azimuth, beyond the blind zone
        has = raw > 0
        first = np.where(has.any(axis=0), np.argmax(has, axis=0), self.n_range)
        k0 = int(np.searchsorted(self.range_centres_m, cfg.min_range_m))
        look = self.azimuth_centres_rad + heading - cl.wind_from_rad
        r = self.range_centres_m
        # range terms on a 1-D grid looking upwind (the maximum over azimuth), the look direction
        # enters through the GIT factor A_u only (see `upwind_ratio`)
        cnr0, psi, cell = clutter_to_noise(
            r,
            antenna_height_m=h,
            wavelength_m=cfg.wavelength_m,
            peak_power_w=cfg.peak_power_w,
            pulse_length_s=cfg.pulse_length_s,
            beamwidth_rad=cfg.horizontal_beamwidth_rad,
            vertical_beamwidth_rad=cfg.vertical_beamwidth_rad,
            noise_figure_db=cfg.noise_figure_db,
            losses_db=cfg.losses_db,
            wind_speed_mps=cl.wind_speed_mps,
            look_from_upwind_rad=0.0,
            polarisation=cl.polarisation,
        )
        if cl.stc_range_m > 0:
            cnr0 = cnr0 * np.minimum(1.0, (r / cl.stc_range_m) ** 4)
        # draw only where the clutter can show (> -20 dB of the noise)
        significant = np.flatnonzero(cnr0 > 1e-2)
        kmax = int(significant.max()) + 1 if significant.size else 0
        if kmax <= k0:
            return
        rows = slice(k0, kmax)
        mean = cnr0[rows, None] * upwind_ratio(psi[rows, None], look[None, :], cfg.wavelength_m)
        if cl.shape_override is not None:
            nu = np.full(mean.shape, cl.shape_override)
        else:
            nu = ward_k_shape(
                psi[rows, None],
                cell[rows, None],
                polarisation=cl.polarisation,
                swell_aspect_rad=look[None, :] if cl.swell_term else None,
            )
        sample = sample_k_intensity(rng, mean, np.broadcast_to(nu, mean.shape)).astype(np.float32)
        ks = np.arange(k0, kmax)[:, None]
        sample[ks >= first[None, :]] = 0.0
        power[k0:kmax] += sample


class Radar(SensorBase[RadarData]):
    """A marine radar of configuration `cfg` carried by each of N vessels.

    Args:
        cfg: configuration (default `RadarCfg()`).
        rng: generator for clutter and noise (required in paper mode when either is enabled).
        casters: scene caster cache used by `update`.

    Lifecycle: `reset()`, `update(sim, vessel_name, t)` or `measure(caster, pose, objects)`, `data`.
    Inside a simulator the clutter wind is the vessel's disturbance wind.
    """

    def __init__(
        self,
        cfg: RadarCfg | None = None,
        *,
        rng: np.random.Generator | None = None,
        casters: CasterCache | None = None,
    ) -> None:
        self.cfg = cfg if cfg is not None else RadarCfg()
        self.casters = casters if casters is not None else CasterCache()
        if (
            self.cfg.mode == "paper"
            and (self.cfg.clutter.sea_clutter or self.cfg.clutter.receiver_noise)
            and rng is None
        ):
            raise ValueError("rng: a numpy.random.Generator is required when clutter or receiver noise is enabled")
        self.rng = rng
        self.scanner = Lidar(scan_cfg(self.cfg))
        self.renderer = RadarRenderer(self.cfg) if self.cfg.mode == "paper" else None
        self._data: RadarData | None = None

    def update(self, sim: Any, vessel_name: str, t: float) -> None:
        """One revolution from vessel `vessel_name` of simulator `sim` at time t (s)."""
        dist = sim.disturbances(vessel_name)
        self.measure(
            self.casters.for_sim(sim), body_pose(sim, vessel_name), sim.all_objects(), time_s=t,
            wind_speed_mps=float(dist.wind_speed_mps), wind_from_rad=float(dist.wind_dir_rad),
        )  # fmt: skip

    def measure(
        self,
        caster: SceneCaster,
        pose: BodyPose,
        objects: Sequence[SceneObject],
        *,
        time_s: float = 0.0,
        wind_speed_mps: float | None = None,
        wind_from_rad: float | None = None,
    ) -> RadarData:
        """Scan, render and detect for every vessel; stores and returns `data`.

        `wind_speed_mps` / `wind_from_rad` override the configured clutter wind (e.g. the
        simulator's disturbances).
        """
        cfg = self.cfg
        cosine = cfg.reflectivity == "cosine"
        scan = self.scanner.measure(caster, pose, objects, time_s=time_s, normals=cosine)
        keep = scan.hit & (scan.object_index != WATER_INDEX) & (scan.ranges_m >= cfg.min_range_m)
        cl = replace(
            cfg.clutter,
            wind_speed_mps=cfg.clutter.wind_speed_mps if wind_speed_mps is None else float(wind_speed_mps),
            wind_from_rad=cfg.clutter.wind_from_rad if wind_from_rad is None else float(wind_from_rad),
        )
        images, ppis, powers, lidar_imgs, points, dets, heads = [], [], [], [], [], [], []
        for i in range(pose.n):
            pts_n = scan.points_n[i][keep[i]]
            points.append(pts_n)
            r_ns = scan.R_ns[i]
            heading = math.atan2(r_ns[1, 0], r_ns[0, 0])
            if cfg.mode == "asvsim":
                psf, dots = simulate_psf(scan.points_s[i][keep[i]][:, :2])
                images.append(psf)
                lidar_imgs.append(dots)
                dets.append(_no_detections())
                heads.append(heading)
                continue
            assert self.renderer is not None  # made for paper mode
            rel = pts_n[:, :2] - scan.p_ns_n[i, :2]
            up_heading = 0.0 if cfg.orientation == "north_up" else heading
            c, s = math.cos(up_heading), math.sin(up_heading)
            uv = np.stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]], axis=1)
            intensity = None
            if cosine:
                assert scan.normals_n is not None  # asked for with normals=cosine
                ray = pts_n - scan.p_ns_n[i]
                ray /= np.linalg.norm(ray, axis=1, keepdims=True)
                cos_inc = np.abs(np.einsum("ij,ij->i", scan.normals_n[i][keep[i]], ray))
                # a dim reflector still shadows: keep it above 0
                intensity = np.clip(1.0 + 10.0 * np.log10(np.maximum(cos_inc, 1e-12)) / cfg.dynamic_range_db, 1e-3, 1.0)
            ppi, img, power = self.renderer.render(
                uv,
                rng=self.rng,
                antenna_height_m=max(-float(scan.p_ns_n[i, 2]), 0.0),
                display_heading_rad=up_heading,
                clutter=cl,
                intensity=intensity,
            )
            images.append(img)
            ppis.append(ppi)
            powers.append(power)
            heads.append(up_heading)
            dets.append(
                detect_blobs(
                    img,
                    metres_per_pixel=cfg.metres_per_pixel,
                    p_radar_n=scan.p_ns_n[i],
                    display_heading_rad=up_heading,
                    threshold=cfg.detection_threshold,
                    min_area_m2=cfg.min_detection_area_m2,
                )
            )
        paper = cfg.mode == "paper"
        self._data = RadarData(
            time_s=float(time_s),
            mode=cfg.mode,
            image=np.stack(images),
            ppi=np.stack(ppis) if paper else None,
            echo_power=np.stack([p for p in powers if p is not None]) if paper and powers[0] is not None else None,
            lidar_image=None if paper else np.stack(lidar_imgs),
            points_n=tuple(points),
            p_radar_n=scan.p_ns_n,
            display_heading_rad=np.asarray(heads),
            metres_per_pixel=cfg.metres_per_pixel,
            detections=tuple(dets),
        )
        return self._data


def _no_detections() -> RadarDetections:
    e = np.zeros(0)
    return RadarDetections(np.zeros((0, 2)), e, e, e, np.zeros((0, 2)), e, e, e)
