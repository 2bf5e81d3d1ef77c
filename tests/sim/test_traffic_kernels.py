"""The world core's compiled traffic loops against the NumPy expressions they replaced."""

from __future__ import annotations

import numpy as np
import pytest

from asvsim.sim.traffic_kernels import linear_poses, traffic_near


def _linear_reference(e0, speed, t0, t):
    d = speed * (t[:, None] - t0)
    out = e0.copy()
    moving = speed != 0.0
    out[..., 0] = np.where(moving, e0[..., 0] + d * np.cos(e0[..., 2]), e0[..., 0])
    out[..., 1] = np.where(moving, e0[..., 1] + d * np.sin(e0[..., 2]), e0[..., 1])
    return out


def _near_reference(p0, p1, radius, travel, start, end, speed, tr_radius, valid, V, span, margin):
    sailed = np.repeat(np.hypot(end[..., 0] - start[..., 0], end[..., 1] - start[..., 1]), V, axis=0)
    rep = lambda a: np.repeat(a, V, axis=0)  # noqa: E731
    reach = radius[:, None] + rep(tr_radius) + travel[:, None] + np.maximum(rep(speed) * span, sailed) + margin
    near = np.zeros(len(p0), bool)
    for pos, tp in ((p0, start), (p1, end)):
        tp = rep(tp)
        dist = np.hypot(tp[..., 0] - pos[:, None, 0], tp[..., 1] - pos[:, None, 1])
        near |= np.any((dist < reach) & rep(valid), axis=1)
    return near


@pytest.mark.parametrize("seed", range(5))
def test_linear_poses_equal_numpy(seed: int):
    rng = np.random.default_rng(seed)
    n, m = int(rng.integers(1, 5)), int(rng.integers(0, 6))
    e0 = rng.uniform(-500, 500, (n, m, 3))
    speed = np.where(rng.random((n, m)) < 0.3, 0.0, rng.uniform(-5, 5, (n, m)))
    t0, t = rng.uniform(0, 50, (n, m)), rng.uniform(0, 400, n)
    np.testing.assert_allclose(linear_poses(e0, speed, t0, t), _linear_reference(e0, speed, t0, t), rtol=1e-12,
                               atol=1e-9)  # fmt: skip


def test_traffic_near_equals_numpy():
    seen = set()
    for seed in range(40):
        rng = np.random.default_rng(seed)
        n, V, m = int(rng.integers(1, 4)), int(rng.integers(1, 3)), int(rng.integers(1, 5))
        p0 = rng.uniform(-200, 200, (n * V, 2))
        p1 = p0 + rng.uniform(-20, 20, (n * V, 2))
        radius, travel = rng.uniform(5, 40, n * V), np.hypot(*(p1 - p0).T)
        start = rng.uniform(-200, 200, (n, m, 3))
        end = start + rng.uniform(-30, 30, (n, m, 3))
        speed, tr_radius = rng.uniform(0, 8, (n, m)), rng.uniform(2, 60, (n, m))
        valid = rng.random((n, m)) < 0.8
        args = (p0, p1, radius, travel, start, end, speed, tr_radius, valid, V, 1.8, 1.0)
        want = _near_reference(*args)
        seen |= set(want.tolist())
        np.testing.assert_array_equal(traffic_near(*args), want)
    assert seen == {True, False}  # the draws hold near and clear rows
