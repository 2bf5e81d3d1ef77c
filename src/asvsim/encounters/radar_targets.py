"""Targets known from the own ship's radar (ARPA) instead of ground truth: `--targets-from radar`.

`RadarTargets(sim, own_name, length_m, params, rng)` carries a marine radar (`asvsim.sensors.radar`,
paper mode, clutter and receiver noise from the seeded generator, the clutter wind the
simulator's) on the own ship and an `ArpaTracker` (`asvsim.sensors.radar.arpa`). `update(sim)` scans
one revolution at the simulator's time, feeds the blob centroids to the tracker and returns the
confirmed tracks as `ShipTrack`s — what the planners get from ground truth (`targets.track_of`)
otherwise. The harness calls it once per plan.

The radar is sized to the encounter (`encounter_radar_cfg`): instrumented range 1.1 x the pair's
stage-2 range for two ships of the own ship's length (where the rules start to apply; 8.9 km for
the Mariner), the antenna 2 m above the own hull's air draft (it would otherwise see only its own
superstructure), the blind zone 0.75 x own length (its own hull), 4,096 scan azimuths (a ray every
0.088 deg: 13.6 m apart at the Mariner's 8.9 km, so a 23 m beam seen bow-on is hit; 1,024 miss it
beyond ~4 km), only the default scan's channels at or below the horizon (the antenna is above every
ship; 9 of 16) and a coarser display than the defaults (1,024 PPI azimuth bins, 512 x 512 image).

Limits: the tracks are listed in the order they were confirmed and the planners key their encounter
memory on that index, so a dropped track shifts the ones confirmed after it; ARPA gives no heading
(the track's heading is its course over ground) and no length beyond the blob extent; echoes of land
or quays become stationary tracks. Units SI, world NED.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from asvsim.colreg.params import ColregParams
from asvsim.colreg.track import ShipTrack
from asvsim.sensors.frames import SensorMount
from asvsim.sensors.radar import Radar, RadarCfg
from asvsim.sensors.radar.arpa import ArpaCfg, ArpaTracker
from asvsim.sensors.radar.config import DEFAULT_SCAN_ELEVATIONS_DEG

#: where the planners' targets come from: ground truth (AIS-like) or the own ship's radar (ARPA).
TARGET_SOURCES = ("truth", "radar")


def check_target_source(name: str) -> str:
    """`name` if it is one of `TARGET_SOURCES`, else ValueError naming the option."""
    if name not in TARGET_SOURCES:
        raise ValueError(f"targets_from must be one of {', '.join(TARGET_SOURCES)}; got {name!r}")
    return name


def encounter_radar_cfg(length_m: float, air_draft_m: float, params: ColregParams | None = None) -> RadarCfg:
    """The radar of an own ship of `length_m` (m) and air draft `air_draft_m` (m) (module docstring)."""
    p = (params if params is not None else ColregParams()).scaled(length_m)
    down = tuple(math.radians(e) for e in DEFAULT_SCAN_ELEVATIONS_DEG if e <= 0.0)
    return RadarCfg(
        name="arpa_radar", range_m=1.1 * p.r_colregs_2_m, min_range_m=0.75 * length_m, scan_azimuths=4096,
        scan_elevations_rad=down, n_azimuth_bins=1024, image_size_px=512,
        mount=SensorMount(p_bs_b=(0.0, 0.0, -(air_draft_m + 2.0))),
    )  # fmt: skip


class RadarTargets:
    """The own ship's radar and ARPA tracker; `update(sim)` returns the confirmed target tracks."""

    def __init__(
        self, sim: Any, own_name: str, length_m: float, air_draft_m: float, params: ColregParams | None,
        rng: np.random.Generator, arpa: ArpaCfg | None = None,
    ) -> None:  # fmt: skip
        self.own_name = own_name
        self.cfg = encounter_radar_cfg(length_m, air_draft_m, params)
        self.radar = Radar(self.cfg, rng=rng)
        base = arpa if arpa is not None else ArpaCfg()
        self.tracker = ArpaTracker(replace(base, beamwidth_rad=self.cfg.horizontal_beamwidth_rad,
                                           position_sigma_m=max(base.position_sigma_m, self.cfg.metres_per_pixel),
                                           min_length_m=max(base.min_length_m, 0.1 * length_m)))  # fmt: skip
        self.scans = 0

    def update(self, sim: Any) -> list[ShipTrack]:
        """Scan at the simulator's time and update the tracks; the confirmed ones as `ShipTrack`s."""
        t = float(sim.time_s)
        self.radar.update(sim, self.own_name, t)
        data = self.radar.data
        assert data is not None  # set by update
        det = data.detections[0]
        self.scans += 1
        return self.tracker.update(t, det.position_n, origin_n=data.p_radar_n[0, :2], extent_m=det.extent_m)


def radar_rng(seed: int, case_index: int, suite_crc: int) -> np.random.Generator:
    """The radar's clutter and noise generator of one run (seeded like the harness's perturbations)."""
    return np.random.default_rng([seed, case_index, suite_crc, 3])


__all__ = ["TARGET_SOURCES", "RadarTargets", "check_target_source", "encounter_radar_cfg", "radar_rng"]
