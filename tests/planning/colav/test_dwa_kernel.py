"""The DWA's compiled candidate pass against the NumPy prediction it stands in for, and an analytic case."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.colreg.track import ShipTrack
from asvsim.planning.colav.dwa_kernel import candidate_clearances
from asvsim.planning.colav.prediction import predict_turn_and_hold


def _reference(own, speeds, changes, times, radius, fast_radius, t_u, v_min, margin, r0, t_yaw, p_t, v_t):
    x_n, y_n, psi = predict_turn_and_hold(own, speeds, changes, times, radius, t_u, v_min, margin, r0, t_yaw)
    x_f, y_f, _ = predict_turn_and_hold(own, speeds, changes, times, fast_radius, t_u, v_min, margin)
    d = []
    for p, v in zip(p_t, v_t, strict=True):
        tx, ty = p[0] + v[0] * times, p[1] + v[1] * times
        d.append(np.minimum(np.hypot(x_n - tx, y_n - ty).min(-1), np.hypot(x_f - tx, y_f - ty).min(-1)))
    return x_n[..., -1], y_n[..., -1], psi[..., -1], np.array(d).reshape(len(p_t), *x_n.shape[:2])


@pytest.mark.parametrize("seed", range(6))
def test_kernel_equals_the_numpy_prediction(seed: int):
    rng = np.random.default_rng(seed)
    own = ShipTrack(rng.uniform(-500, 500), rng.uniform(-500, 500), rng.uniform(-math.pi, math.pi),
                    rng.uniform(0.0, 8.0), 0.0, 160.0)  # fmt: skip
    speeds = np.unique(rng.uniform(3.0, 8.0, 6))
    changes = np.unique(np.concatenate([rng.uniform(-1.5, 1.5, 20), [0.0]]))
    dt, n = rng.uniform(1.0, 4.0), int(rng.integers(20, 80))
    times = (np.arange(n) + 1) * dt
    n_t = int(rng.integers(0, 4))
    p_t, v_t = rng.uniform(-3000, 3000, (n_t, 2)), rng.uniform(-8, 8, (n_t, 2))
    args = (800.0, 480.0, 50.0, 3.8 if seed % 2 else 0.0, 0.4, rng.uniform(-0.01, 0.01), 36.0 * (seed % 3 > 0))
    want = _reference(own, speeds, changes, times, *args, p_t, v_t)
    got = candidate_clearances(own.x_n, own.y_n, own.psi, own.sog, speeds, changes, float(dt), n, *args,
                               p_t.reshape(-1, 2), v_t.reshape(-1, 2))  # fmt: skip
    for g, w in zip(got, want, strict=True):
        assert g.shape == w.shape
        np.testing.assert_allclose(g, w, rtol=1e-9, atol=1e-6)


def test_straight_candidate_and_a_target_abeam_at_constant_range():
    # own at 5 m/s north, no turn; a target 300 m to starboard at the same velocity: range 300 m throughout
    x, y, psi, d = candidate_clearances(0.0, 0.0, 0.0, 5.0, np.array([5.0]), np.array([0.0]), 2.0, 30, 250.0,
                                        150.0, 30.0, 0.0, 0.4, 0.0, 0.0, np.array([[0.0, 300.0]]),
                                        np.array([[5.0, 0.0]]))  # fmt: skip
    assert x[0, 0] == pytest.approx(300.0) and y[0, 0] == pytest.approx(0.0) and psi[0, 0] == 0.0
    assert d[0, 0, 0] == pytest.approx(300.0)


def test_sorted_unique_equals_numpy_unique():
    from asvsim.planning.colav.dwa_colreg import _sorted_unique

    rng = np.random.default_rng(3)
    for n in (1, 2, 7, 30):
        x = np.round(rng.uniform(-2, 2, n), 1)  # rounded: duplicates occur
        np.testing.assert_array_equal(_sorted_unique(x), np.unique(x))
