"""`PrismLidar` (the 2.5-D LiDAR backend, used by the vector env) on analytic prisms; the per-azimuth fast path against the full one."""

from __future__ import annotations

import math

import numpy as np

from asvsim.sensors.lidar_prism import PrismLidar

EL = np.radians(np.linspace(-2.0, -10.0, 8))  # top channel first


def _box(x0: float, x1: float, y0: float, y1: float) -> tuple[np.ndarray, np.ndarray]:
    p = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], float)
    return p, np.roll(p, -1, axis=0)


def _scan(lid: PrismLidar, box: tuple, z_top: float, z_bottom: float, z0: float = -1.0):
    p, q = box
    env = np.zeros(4, np.int64)
    t_in, t_out = lid.crossings(np.zeros((1, 2)), np.zeros(1), p, q, env, env, 1)
    zt, zb = np.array([[z_top]]), np.array([[z_bottom]])
    full = lid.planar_ranges(t_in, t_out, zt, zb, z0).reshape(1, lid.measurements, lid.channels)
    return t_in, t_out, full, lid.planar_min_ranges(t_in, t_out, zt, zb, z0)


def test_tall_prism_ahead_seen_by_the_channels_that_reach_it():
    lid = PrismLidar(450, EL, 1000.0)
    t_in, t_out, full, fast = _scan(lid, _box(20.0, 30.0, -5.0, 5.0), z_top=-3.0, z_bottom=2.0)
    bow = int(np.argmin(np.abs(lid.azimuth)))  # the ray nearest ahead (0.4 deg off: 449 steps)
    d_in, d_out = 20.0 / math.cos(lid.azimuth[bow]), 30.0 / math.cos(lid.azimuth[bow])
    np.testing.assert_allclose([t_in[0, 0, bow], t_out[0, 0, bow]], [d_in, d_out], rtol=1e-12)
    # channel c passes below the bottom (2 m) at (2 + 1) / tan(-e_c): -2 deg reaches 85.9 m, -10 deg only 17 m
    reach = 3.0 / np.tan(-EL)
    expect = np.where(reach >= d_in, d_in, np.inf)
    np.testing.assert_allclose(full[0, bow], expect, rtol=1e-12)
    assert np.isinf(expect[-1]) and np.isfinite(expect[0])
    assert fast[0, bow] == full[0, bow].min()
    # the edge at 45 deg: x = 20, y = 5 -> rays up to atan(5 / 20) = 14.04 deg see the face x = 20
    side = bow + int(10.0 / (360.0 / 449))
    assert math.isclose(fast[0, side], 20.0 / math.cos(lid.azimuth[side]), rel_tol=1e-12)
    assert np.isinf(fast[0, 0]) and np.isinf(fast[0, -1])  # astern: nothing


def test_low_prism_only_the_steep_channels_hit_it():
    lid = PrismLidar(450, EL, 1000.0)
    # top 0.5 m above the water, the sensor 1 m: ray c reaches depth -0.5 at 0.5 / tan(-e_c)
    _, _, full, fast = _scan(lid, _box(5.0, 8.0, -2.0, 2.0), z_top=-0.5, z_bottom=1.0)
    bow = int(np.argmin(np.abs(lid.azimuth)))
    c = math.cos(lid.azimuth[bow])
    ta = 0.5 / np.tan(-EL)
    hit = np.maximum(5.0 / c, ta)
    tb = 2.0 / np.tan(-EL)
    expect = np.where((hit <= 8.0 / c) & (hit <= tb), hit, np.inf)
    np.testing.assert_allclose(full[0, bow], expect, rtol=1e-12)
    assert np.isinf(expect[0]) and np.isfinite(expect[-1])  # the -2 deg channel passes over it
    assert fast[0, bow] == full[0, bow].min()


def test_fast_path_equals_full_min_over_channels_random():
    lid = PrismLidar(450, EL, 300.0)
    rng = np.random.default_rng(0)
    n, k, u = 4, 6, lid.unique
    t_in = np.where(rng.random((n, k, u)) < 0.5, rng.uniform(1.0, 400.0, (n, k, u)), np.inf)
    t_out = t_in + rng.uniform(0.0, 30.0, (n, k, u))
    z_top = rng.uniform(-3.0, 0.5, (n, k))
    z_bottom = z_top + rng.uniform(0.1, 5.0, (n, k))
    full = lid.planar_ranges(t_in, t_out, z_top, z_bottom, -1.0).reshape(n, lid.measurements, -1).min(axis=2)
    fast = lid.planar_min_ranges(t_in, t_out, z_top, z_bottom, -1.0)
    np.testing.assert_array_equal(fast, full)
    assert np.isfinite(fast).any() and np.isinf(fast).any()
    np.testing.assert_array_equal(fast[:, -1], fast[:, 0])  # +180 deg repeats -180 deg
