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


def _wrap(a):
    return np.pi - np.mod(np.pi - a, 2 * np.pi)


def _costs_reference(speeds, course, x_end, y_end, psi_end, goal, own_psi, own_sog, cruise, last, d_min, p_t, v_t,
                     t_end, r_min, r_pref, delta_app, horizon, start, role, locked, w):  # fmt: skip
    """The NumPy cost terms the kernel replaced (`ColregDWAPlanner.plan` before it), on the same inputs."""
    from asvsim.planning.colav.vo import min_distance

    g, sp, hold, stand, obst, cpa_w, port, app, ahead = w
    nv, nw = x_end.shape
    course = np.broadcast_to(course[None, :], (nv, nw))
    cost = g * np.abs(_wrap(np.arctan2(goal[1] - y_end, goal[0] - x_end) - psi_end)) / math.pi
    cost = cost + sp * (cruise - speeds[:, None]) / cruise
    if last is not None:
        cost = cost + hold * np.abs(_wrap(course - last)) / math.pi
    v_end = np.stack([speeds[:, None] * np.cos(psi_end), speeds[:, None] * np.sin(psi_end)], axis=-1)
    turn = _wrap(course - own_psi)
    clearance = np.full(cost.shape, np.inf)
    for i in range(len(r_min)):
        clearance = np.minimum(clearance, d_min[i] / r_min[i])
        if locked[i]:
            dv = np.abs(speeds[:, None] - own_sog) / cruise
            cost = cost + stand * (np.abs(_wrap(course - start[i])) / math.pi + dv)
            continue
        cost = cost + obst * r_pref[i] / np.maximum(d_min[i], 1e-6)
        d_end = np.stack([p_t[i, 0] + v_t[i, 0] * t_end - x_end, p_t[i, 1] + v_t[i, 1] * t_end - y_end], -1)
        w_end = v_end - v_t[i]
        cpa = min_distance(d_end, w_end, np.asarray(horizon[i]))
        cost = cost + cpa_w * np.maximum(0.0, 1.0 - cpa / r_pref[i])
        alter = _wrap(course - start[i])
        if role[i] == 0:
            cost = cost + 0.1 * port * ((turn < -math.radians(2.0)) & (cpa < 2 * r_pref[i]))
        if role[i] in (1, 2, 4):
            small = (np.abs(alter) > math.radians(2.0)) | (speeds[:, None] < 0.95 * cruise)
            cost = cost + app * (small & (np.abs(alter) < delta_app[i]) & (speeds[:, None] > 0.5 * cruise))
        if role[i] in (1, 4, 5):
            cost = cost + port * (alter < -math.radians(2.0))
        if role[i] in (1, 4):
            stbd = (d_end[..., 0] * w_end[..., 1] - d_end[..., 1] * w_end[..., 0]) < 0.0
            cost = cost + ahead * (stbd & (cpa < 2 * r_pref[i]))
    return cost, clearance


@pytest.mark.parametrize("seed", range(12))
def test_candidate_costs_equal_the_numpy_terms(seed: int):
    from asvsim.planning.colav.dwa_kernel import candidate_costs

    rng = np.random.default_rng(100 + seed)
    nv, nw, nt = int(rng.integers(2, 7)), int(rng.integers(5, 25)), int(rng.integers(0, 4))
    speeds = np.sort(rng.uniform(3.0, 8.0, nv))
    own_psi = rng.uniform(-math.pi, math.pi)
    course = own_psi + np.linspace(-1.2, 1.2, nw)
    x_end, y_end = rng.uniform(-900, 900, (nv, nw)), rng.uniform(-900, 900, (nv, nw))
    psi_end = course[None, :] + rng.normal(0, 0.2, (nv, nw))
    goal = rng.uniform(-5000, 5000, 2)
    last = None if seed % 3 == 0 else float(own_psi + rng.normal(0, 0.3))
    d_min = rng.uniform(50, 3000, (nt, nv, nw))
    p_t, v_t = rng.uniform(-3000, 3000, (nt, 2)), rng.uniform(-8, 8, (nt, 2))
    r_min, r_pref = rng.uniform(200, 400, nt), rng.uniform(500, 900, nt)
    delta_app, horizon = np.full(nt, math.radians(30)), rng.uniform(600, 1600, nt)
    start = own_psi + rng.normal(0, 0.3, nt)
    role = rng.choice([0, 1, 2, 3, 4, 5], nt).astype(np.int64)
    locked = (role == 3) | ((role == 5) & (rng.random(nt) < 0.5))
    w = np.array([1.0, 0.5, 0.3, 5.0, 1.0, 4.0, 2.0, 1.0, 4.0])
    args = (speeds, course, x_end, y_end, psi_end)
    want = _costs_reference(*args, goal, own_psi, 6.0, 7.7, last, d_min, p_t, v_t, 240.0, r_min, r_pref,
                            delta_app, horizon, start, role, locked, w)  # fmt: skip
    got = candidate_costs(*args, float(goal[0]), float(goal[1]), own_psi, 6.0, 7.7,
                          math.nan if last is None else last, d_min, p_t, v_t, 240.0, r_min, r_pref, delta_app,
                          horizon, start, role, locked, w)  # fmt: skip
    np.testing.assert_allclose(got[0], want[0], rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(got[1], want[1])
