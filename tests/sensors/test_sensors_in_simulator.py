"""Sensors driven by a real Simulator (the `update(sim, vessel, t)` protocol)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.sensors import CasterCache, Gnss, Imu, Lidar, LidarCfg, Radar, RadarCfg, SensorMount
from asvsim.sensors.gnss.sensor import geodetic_to_ned
from asvsim.sim import Simulator, VesselSpec
from asvsim.world.environments import build_world

pytestmark = pytest.mark.integration


def _channel_sim(heading: float = 0.0) -> Simulator:
    world = {"water": {"box": [100.0, 0.0, 200.0, 40.0, 0.0]}, "depth_m": 5.0, "quay_thickness_m": 2.0,
             "shore_margin_m": 20.0}  # fmt: skip
    vessels = [VesselSpec("ego", "milliampere", (100.0, 5.0, heading), air_draft_m=2.0),
               VesselSpec("other", "milliampere", (130.0, 5.0, 0.0), air_draft_m=2.0)]  # fmt: skip
    return Simulator(build_world(world, default_name="channel"), vessels, physics_dt=0.02)


def test_lidar_in_channel_sees_quays_other_vessel_and_own_hull():
    sim = _channel_sim()
    cfg = LidarCfg(name="lidar1", channels=1, measurements_per_cycle=4, horizontal_fov_start_rad=0.0,
                   horizontal_fov_end_rad=math.radians(270), vertical_fov_upper_rad=0.0, range_m=100,
                   mount=SensorMount(p_bs_b=(0.0, 0.0, -1.0)), rotations_per_s=10)  # fmt: skip
    down = LidarCfg(name="down", channels=1, measurements_per_cycle=1, vertical_fov_upper_rad=math.radians(-89),
                    range_m=20, mount=SensorMount(p_bs_b=(0.0, 0.0, -4.0)))  # fmt: skip
    shared = CasterCache()
    lidar, own = Lidar(cfg, casters=shared), Lidar(down, casters=shared)
    sim.attach_sensor("ego", lidar)
    sim.attach_sensor("ego", own)
    sim.step()
    d = lidar.data
    labels = d.labels()
    # forward: the other vessel (hull from x = 130 - L/2), starboard: quay face at y = 20, port: quay at y = -20
    assert labels[0] == "other"
    length = sim.vessel_params("other").length_m
    assert d.ranges_m[0, 0] == pytest.approx(130.0 - length / 2 - d.p_ns_n[0, 0], abs=0.3)
    assert d.ranges_m[0, 1] == pytest.approx(20.0 - d.p_ns_n[0, 1], abs=0.02)
    assert d.ranges_m[0, 3] == pytest.approx(20.0 + d.p_ns_n[0, 1], abs=0.02)
    assert sim.scene.object_by_name(labels[1]).semantic == sim.scene.object_by_name(labels[3]).semantic
    # looking straight down from above the hull: the own hull's deck, labelled with the vessel name
    assert own.data.labels() == ["ego"]
    assert own.data.ranges_m[0, 0] == pytest.approx(4.0 - 2.0, abs=0.05)


def test_gnss_imu_radar_follow_the_simulator():
    sim = _channel_sim()
    gnss, imu = Gnss(), Imu()
    radar = Radar(RadarCfg(range_m=500.0, image_size_px=256, n_azimuth_bins=512, scan_azimuths=512),
                  rng=np.random.default_rng(0))  # fmt: skip
    for s in (gnss, imu, radar):
        sim.attach_sensor("ego", s)
    sim.set_controls("ego", [1.0, 1.0], [0.5, 0.5])
    sim.step(int(round(2.0 / sim.physics_dt)))
    st = sim.vessel_state("ego")
    g = gnss.data
    assert g.is_valid and g.time_s == pytest.approx(sim.time_s - 0.2, abs=0.021)
    p = geodetic_to_ned(g.latitude_deg, g.longitude_deg, g.altitude_m, gnss.cfg.origin)
    assert p[0, 1] == pytest.approx(5.0, abs=0.01) and p[0, 2] == pytest.approx(0.0, abs=1e-3)
    assert 100.0 < p[0, 0] <= st.eta_n[0] + 1e-9
    a = imu.data.linear_acceleration_b[0]
    assert a[2] == pytest.approx(-9.80665) and a[0] == pytest.approx(st.nu_dot_b[0] - st.nu_b[1] * st.nu_b[2], abs=0.05)
    rd = radar.data
    assert rd.image.shape == (1, 256, 256) and len(rd.detections[0]) >= 1


def test_lidar_sees_a_teleported_vessel_without_a_step():
    sim = _channel_sim()
    lidar = Lidar(LidarCfg(channels=1, measurements_per_cycle=1, vertical_fov_upper_rad=0.0, range_m=100,
                           mount=SensorMount(p_bs_b=(0.0, 0.0, -1.0))))  # fmt: skip
    lidar.update(sim, "ego", sim.time_s)
    before = lidar.data.ranges_m[0, 0]
    sim.set_pose("other", 160.0, 5.0, 0.0)
    lidar.update(sim, "ego", sim.time_s)
    assert lidar.data.labels() == ["other"]
    assert lidar.data.ranges_m[0, 0] == pytest.approx(before + 30.0, abs=0.05)


def test_snapshot_restore_repeats_noisy_sensor_outputs():
    """GNSS noise, IMU noise and bias walks continue bit for bit after `restore` (sensor state in the snapshot)."""
    from asvsim.sensors import GnssCfg, ImuCfg

    sim = _channel_sim()
    gnss = Gnss(GnssCfg(position_noise=True), rng=np.random.default_rng(1))
    imu = Imu(ImuCfg(generate_noise=True), rng=np.random.default_rng(2))
    sim.attach_sensor("ego", gnss)
    sim.attach_sensor("ego", imu)
    sim.set_controls("ego", [0.8, 0.8], [0.5, 0.5])
    sim.step(150)
    snap = sim.snapshot()

    def record() -> list[np.ndarray]:
        out = []
        for _ in range(5):
            sim.step(10)
            out += [gnss.data.p_n.copy(), imu.data.angular_velocity_b.copy(), imu.data.gyro_bias_b.copy()]
        return out

    first = record()
    sim.restore(snap)
    second = record()
    assert all(np.array_equal(a, b) for a, b in zip(first, second, strict=True))
    # the noise is real: consecutive GNSS fixes differ by more than the motion alone
    assert not np.array_equal(first[1], first[4])
