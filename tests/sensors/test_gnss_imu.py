"""GNSS (geodetic round trip, eph/epv convergence, fix type, rate, latency) and IMU (gravity,
kinematics, noise statistics against AirSim's parameters), plus the frame helpers."""

from __future__ import annotations

import math

import numpy as np
import pymap3d
import pytest

from asvsim.sensors.frames import BodyPose, SensorMount, quaternion_from_euler, rotation_from_euler
from asvsim.sensors.gnss.config import GeoOrigin, GnssCfg
from asvsim.sensors.gnss.data import GnssFixType
from asvsim.sensors.gnss.sensor import Gnss, accuracy_at, fix_type_for, geodetic_to_ned, ned_to_geodetic
from asvsim.sensors.imu.config import GRAVITY, ImuCfg
from asvsim.sensors.imu.sensor import Imu, kinematics_3dof

ORIGIN = GeoOrigin(latitude_deg=51.2194, longitude_deg=4.4025, altitude_m=10.0)  # Antwerp


def test_geodetic_round_trip_to_millimetres():
    rng = np.random.default_rng(0)
    p = rng.uniform([-5000, -5000, -50], [5000, 5000, 5], (200, 3))
    lat, lon, alt = ned_to_geodetic(p, ORIGIN)
    np.testing.assert_allclose(geodetic_to_ned(lat, lon, alt, ORIGIN), p, atol=1e-3)
    # independent check at one point: 1 km north is 1 km / (meridian radius) in latitude
    lat1, lon1, _ = ned_to_geodetic(np.array([1000.0, 0.0, 0.0]), ORIGIN)
    e2 = 6.69437999014e-3
    m = 6378137.0 * (1 - e2) / (1 - e2 * math.sin(math.radians(ORIGIN.latitude_deg)) ** 2) ** 1.5
    assert float(lat1) - ORIGIN.latitude_deg == pytest.approx(math.degrees(1000.0 / m), rel=1e-4)
    assert float(lon1) == pytest.approx(ORIGIN.longitude_deg, abs=1e-9)
    assert pymap3d.ned2geodetic(0, 0, 0, 51.2194, 4.4025, 10.0)[2] == pytest.approx(10.0)


def test_eph_epv_convergence_and_fix_type():
    cfg = GnssCfg()
    assert accuracy_at(cfg, 0.0) == (100.0, 100.0)
    eph, _ = accuracy_at(cfg, 0.9)
    assert eph == pytest.approx(0.1 + 99.9 * math.exp(-1))
    # the discrete first-order filter of AirSim reproduces the closed form at every sample
    y, dt = cfg.eph_initial_m, 0.003
    a = math.exp(-dt / cfg.eph_time_constant_s)
    for _ in range(1000):
        y = y * a + cfg.eph_final_m * (1 - a)
    assert accuracy_at(cfg, 3.0)[0] == pytest.approx(y, rel=1e-9)
    assert fix_type_for(cfg, 5.0) == GnssFixType.NO_FIX
    assert fix_type_for(cfg, 3.5) == GnssFixType.FIX_2D
    assert fix_type_for(cfg, 3.0) == GnssFixType.FIX_3D


def test_gnss_rate_startup_latency_and_lever_arm():
    cfg = GnssCfg(origin=ORIGIN, mount=SensorMount(p_bs_b=(2.0, 0.0, -1.0)))
    gnss = Gnss(cfg)
    dt = 0.01
    out = []
    for k in range(501):
        t = k * dt
        pose = BodyPose.from_eta(np.array([[t * 3.0, 0.0, math.pi / 2]]))
        out.append(gnss.measure(time_s=t, pose=pose, velocity_n=np.array([[3.0, 0.0, 0.0]])))
    valid = [o for o in out if o.is_valid]
    first = next(k for k, o in enumerate(out) if o.is_valid)
    assert first * dt == pytest.approx(cfg.startup_delay_s + cfg.update_latency_s, abs=dt + 1e-9)
    stamps = sorted({o.time_s for o in valid})
    np.testing.assert_allclose(np.diff(stamps), 1 / 50, atol=1e-9)
    last = out[-1]
    assert last.time_s == pytest.approx(5.0 - 0.2, abs=0.02 + 1e-9)
    p = geodetic_to_ned(last.latitude_deg, last.longitude_deg, last.altitude_m, ORIGIN)[0]
    # body heading east: the antenna 2 m forward is 2 m east, 1 m up
    np.testing.assert_allclose(p, [last.time_s * 3.0, 2.0, -1.0], atol=1e-3)
    assert last.fix_type == GnssFixType.FIX_3D and last.eph_m == pytest.approx(accuracy_at(cfg, last.time_s)[0])
    np.testing.assert_allclose(last.velocity_n, [[3.0, 0.0, 0.0]])


def test_gnss_position_noise_matches_eph():
    cfg = GnssCfg(origin=ORIGIN, position_noise=True, startup_delay_s=0.0, update_latency_s=0.0)
    gnss = Gnss(cfg, rng=np.random.default_rng(1))
    pose = BodyPose.from_eta(np.zeros((4000, 3)))
    d = gnss.measure(time_s=10.0, pose=pose, velocity_n=np.zeros((4000, 3)))
    p = geodetic_to_ned(d.latitude_deg, d.longitude_deg, d.altitude_m, ORIGIN)
    assert np.sqrt(np.mean(p[:, 0] ** 2 + p[:, 1] ** 2)) == pytest.approx(d.eph_m, rel=0.05)
    assert p[:, 2].std() == pytest.approx(d.epv_m, rel=0.05)
    with pytest.raises(ValueError, match="rng"):
        Gnss(cfg)


def test_gnss_settings_and_validation():
    cfg = GnssCfg.from_airsim_settings("gps", {"EphInitial": 25, "UpdateFrequency": 10, "EPH_TimeConstant": 2})
    assert cfg.eph_initial_m == 25.0 and cfg.update_period_s == pytest.approx(0.1) and cfg.eph_time_constant_s == 2
    with pytest.raises(ValueError, match="update_frequency_hz"):
        GnssCfg(update_frequency_hz=0.0)
    with pytest.raises(ValueError, match="latitude_deg"):
        GeoOrigin(latitude_deg=95.0)


def test_imu_at_rest_and_turning():
    imu = Imu()
    pose = BodyPose.from_eta(np.array([[0.0, 0.0, 1.0]]))
    d = imu.measure(time_s=0.0, pose=pose, omega_b=np.zeros((1, 3)), a_b=np.zeros((1, 3)))
    np.testing.assert_allclose(d.linear_acceleration_b, [[0.0, 0.0, -GRAVITY]])
    np.testing.assert_allclose(d.orientation_wxyz, [[math.cos(0.5), 0, 0, math.sin(0.5)]], atol=1e-12)
    # steady turn: u = 2 m/s, r = 0.1 rad/s -> centripetal 0.2 m/s^2 to starboard (body +y)
    w, wd, a = kinematics_3dof(np.array([[2.0, 0.0, 0.1]]), np.zeros((1, 3)))
    d = imu.measure(time_s=0.01, pose=pose, omega_b=w, a_b=a, omega_dot_b=wd)
    np.testing.assert_allclose(d.linear_acceleration_b, [[0.0, 0.2, -GRAVITY]], atol=1e-12)
    np.testing.assert_allclose(d.angular_velocity_b, [[0.0, 0.0, 0.1]])
    # an IMU 1 m forward of the pivot also feels -r^2 x 1 m
    lever = Imu(ImuCfg(mount=SensorMount(p_bs_b=(1.0, 0.0, 0.0))))
    d = lever.measure(time_s=0.0, pose=pose, omega_b=w, a_b=a)
    np.testing.assert_allclose(d.linear_acceleration_b[0, :2], [-0.01, 0.2], atol=1e-12)


def test_imu_noise_statistics_match_airsim_parameters():
    cfg = ImuCfg(generate_noise=True, gyro_bias_stability=0.0, accel_bias_stability=0.0)
    imu = Imu(cfg, rng=np.random.default_rng(2))
    n, dt = 2000, 0.01
    pose = BodyPose.from_eta(np.zeros((n, 3)))  # 2000 IMUs at once
    imu.reset(0.0)
    d = imu.measure(time_s=dt, pose=pose, omega_b=np.zeros((n, 3)), a_b=np.zeros((n, 3)))
    gyro_sigma = 0.30 / 60.0 * math.pi / 180.0 / math.sqrt(dt)
    accel_sigma = 0.24 * GRAVITY / 1e3 / math.sqrt(dt)
    assert d.angular_velocity_b.std() == pytest.approx(gyro_sigma, rel=0.03)
    assert (d.linear_acceleration_b - [0, 0, -GRAVITY]).std() == pytest.approx(accel_sigma, rel=0.03)


def test_imu_bias_random_walk_variance():
    cfg = ImuCfg(generate_noise=True, gyro_arw=0.0, accel_vrw=0.0)
    imu = Imu(cfg, rng=np.random.default_rng(3))
    n, dt, steps = 3000, 0.1, 50
    pose = BodyPose.from_eta(np.zeros((n, 3)))
    imu.reset(0.0)
    for k in range(1, steps + 2):
        d = imu.measure(time_s=k * dt, pose=pose, omega_b=np.zeros((n, 3)), a_b=np.zeros((n, 3)))
    # after `steps` bias steps the bias variance is steps * (stability^2 / tau) * dt
    var_g = steps * cfg.gyro_bias_stability**2 / cfg.gyro_tau_s * dt
    var_a = steps * cfg.accel_bias_stability**2 / cfg.accel_tau_s * dt
    assert d.gyro_bias_b.var() == pytest.approx(var_g, rel=0.05)
    assert d.accel_bias_b.var() == pytest.approx(var_a, rel=0.05)
    np.testing.assert_allclose(d.angular_velocity_b, d.gyro_bias_b)


def test_imu_settings_conversion_and_validation():
    cfg = ImuCfg.from_airsim_settings("imu", {"AngularRandomWalk": 0.6, "GyroBiasStability": 9.2,
                                              "VelocityRandomWalk": 0.48, "AccelBiasStability": 72,
                                              "GyroBiasStabilityTau": 100, "GenerateNoise": True})  # fmt: skip
    d = ImuCfg()
    assert cfg.gyro_arw == pytest.approx(2 * d.gyro_arw) and cfg.gyro_bias_stability == pytest.approx(
        2 * d.gyro_bias_stability
    )
    assert cfg.accel_vrw == pytest.approx(2 * d.accel_vrw) and cfg.accel_bias_stability == pytest.approx(
        2 * d.accel_bias_stability
    )
    assert cfg.gyro_tau_s == 100 and cfg.accel_tau_s == 800 and cfg.generate_noise
    with pytest.raises(ValueError, match="gyro_tau_s"):
        ImuCfg(gyro_tau_s=0.0)
    with pytest.raises(ValueError, match="rng"):
        Imu(ImuCfg(generate_noise=True))


def test_rotation_and_quaternion_conventions():
    r = rotation_from_euler(0.0, math.radians(30), 0.0)
    np.testing.assert_allclose(r @ [1, 0, 0], [math.cos(math.radians(30)), 0, -0.5], atol=1e-12)  # nose up
    r = rotation_from_euler(0.0, 0.0, math.pi / 2)
    np.testing.assert_allclose(r @ [1, 0, 0], [0, 1, 0], atol=1e-12)  # yaw 90: east
    rng = np.random.default_rng(0)
    ang = rng.uniform(-3, 3, (100, 3)) * [0.5, 0.5, 1]
    q = quaternion_from_euler(ang[:, 0], ang[:, 1], ang[:, 2])
    w, x, y, z = q.T
    rq = np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], axis=1)  # fmt: skip
    np.testing.assert_allclose(rq, rotation_from_euler(ang[:, 0], ang[:, 1], ang[:, 2]), atol=1e-12)
    assert np.all(q[:, 0] >= 0)
