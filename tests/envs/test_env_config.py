"""The task's LiDAR is a `LidarCfg` (one sensor configuration type); the task's own checks name the field."""

from __future__ import annotations

import dataclasses
import math

import pytest

from asvsim.envs.config import LidarSpec, PortNavConfig, paper_lidar
from asvsim.envs.port_navigation import lidar_cfg


def test_paper_lidar_reads_back_table_5():
    spec = LidarSpec()
    assert (spec.channels, spec.measurements_per_cycle, spec.range_m, spec.n_rays) == (8, 450, 1000.0, 3600)
    assert spec.vertical_fov_deg == pytest.approx((-10.0, -2.0))
    assert spec.mount_z_m == -1.0 and spec.sectors == 36
    cfg = lidar_cfg(PortNavConfig(control_hz=2.0, physics_dt_s=0.05))
    assert cfg.rotations_per_s == 2.0 and cfg.channels == 8  # one scan per decision


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"horizontal_fov_start_rad": 0.0}, "full circle"),
        ({"vertical_fov_upper_rad": math.radians(5.0)}, "vertical_fov_deg"),
        ({"measurements_per_cycle": 20}, "sectors"),
    ],
)
def test_lidar_spec_rejects_what_the_task_cannot_use(change, message):
    with pytest.raises(ValueError, match=message):
        LidarSpec(sensor=dataclasses.replace(paper_lidar(), **change))
    with pytest.raises(ValueError, match="lidar.sensor"):
        LidarSpec(sensor="lidar")  # type: ignore[arg-type]
