"""The COLREG MPPI planner ("mppi") on hand-built encounters (kinematic test bed) and its determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest
from kinematic import CASES, CRUISE, L_M, Ship, run

from asvsim.colreg.params import ColregParams
from asvsim.colreg.track import ShipTrack
from asvsim.planning.colav import PLANNERS, make_planner
from asvsim.planning.colav.mppi_colreg import ColregMPPIConfig, ColregMPPIPlanner, rollout
from asvsim.planning.dwa import DWAConfig, predict_linear

R_MIN = ColregParams().r_min_m  # 100 m for the 50 m ships of the test bed


def sail(target: Ship, *, act_at_s: float | None = None, act_turn_deg: float = 60.0, seed: int = 0,
         duration_s: float = 800.0) -> dict[str, np.ndarray]:  # fmt: skip
    """Own ship (bounded turn rate, as `kinematic.run`) under "mppi" against one target.

    The target keeps course and speed, or at `act_at_s` turns by `act_turn_deg` to starboard at
    1 deg/s (a give-way ship that acts). Returns the time series (1 s steps): own x, y, course,
    speed, target x, y, course.
    """
    planner = make_planner("mppi", CRUISE, seed=seed)
    x, y, chi, u = 0.0, 0.0, 0.0, CRUISE
    tx, ty, tc = target.x, target.y, math.radians(target.course_deg)
    tc_goal = tc + math.radians(act_turn_deg)
    goal = np.array([4000.0, 0.0])
    out: dict[str, list[float]] = {k: [] for k in ("x", "y", "chi", "u", "tx", "ty", "tc")}
    cmd = None
    for k in range(int(duration_s)):
        t = float(k)
        if act_at_s is not None and t >= act_at_s:
            tc = min(tc_goal, tc + math.radians(1.0))
        own = ShipTrack(x, y, chi, u, chi, L_M)
        tgt = ShipTrack(tx, ty, tc, target.speed, tc, L_M)
        if k % 5 == 0:
            cmd = planner.plan(t, own, [tgt], goal)
        assert cmd is not None
        rate = max(u, 0.5) / (3 * L_M)
        err = math.atan2(math.sin(cmd.course_rad - chi), math.cos(cmd.course_rad - chi))
        chi += max(-rate, min(rate, err))
        u += (cmd.speed_mps - u) / 20.0
        x, y = x + u * math.cos(chi), y + u * math.sin(chi)
        tx, ty = tx + target.speed * math.cos(tc), ty + target.speed * math.sin(tc)
        for key, val in zip(out, (x, y, chi, u, tx, ty, tc), strict=True):
            out[key].append(val)
    return {k: np.array(v) for k, v in out.items()}


def test_rollout_is_the_dwa_motion_model_for_constant_controls():
    cfg = DWAConfig(max_speed_mps=6.0, min_speed_mps=1.0, dt_s=2.0, horizon_s=60.0)
    speeds, rates = np.array([2.0, 5.0]), np.array([-0.02, 0.0, 0.03])
    eta = np.array([10.0, -20.0, 0.4])
    ref = predict_linear(eta, speeds, rates, cfg)
    v = np.repeat(speeds, 3)[:, None] * np.ones((1, cfg.n_steps))
    w = np.tile(rates, 2)[:, None] * np.ones((1, cfg.n_steps))
    psi, x, y = rollout((10.0, -20.0, 0.4), v, w, cfg.dt_s)
    np.testing.assert_allclose(x.reshape(2, 3, -1), ref.x_n, atol=1e-9)
    np.testing.assert_allclose(y.reshape(2, 3, -1), ref.y_e, atol=1e-9)
    np.testing.assert_allclose(psi.reshape(2, 3, -1), np.broadcast_to(ref.psi, (2, 3, cfg.n_steps)), atol=1e-12)


def test_head_on_turns_to_starboard_and_passes_beyond_r_min():
    rep = run("mppi", CASES["head_on"])
    turn = rep["courses_before_cpa_deg"]
    first = turn[np.flatnonzero(np.abs(turn) > 5.0)[0]]
    assert first > 0.0 and turn.max() > 10.0, (first, turn.max())
    assert not rep["collision"] and not rep["near_miss"] and rep["min_range_m"] > R_MIN, rep["min_range_m"]
    assert rep["rule_scores"]["rule_14"] > 0.6, rep["rule_scores"]


def test_crossing_give_way_passes_astern_of_the_target():
    tr = sail(CASES["crossing_give_way"])
    rx, ry = tr["x"] - tr["tx"], tr["y"] - tr["ty"]
    rng = np.hypot(rx, ry)
    k = int(np.argmin(rng))
    along = rx[k] * np.cos(tr["tc"][k]) + ry[k] * np.sin(tr["tc"][k])  # own ahead of the target's bow: > 0
    assert rng[k] > R_MIN, rng[k]
    assert along < 0.0, along
    chi = np.degrees(tr["chi"][:k])
    assert chi.min() > -2.0 and chi.max() > 10.0, (chi.min(), chi.max())  # a starboard turn, never to port


def test_stand_on_keeps_course_and_speed_while_the_give_way_ship_acts():
    # the target on own port bow gives way (60 deg to starboard at t = 30 s, astern of own); own stands on
    tr = sail(CASES["crossing_stand_on"], act_at_s=30.0, duration_s=400.0)  # to well past the CPA (t = 210 s)
    assert np.abs(np.degrees(tr["chi"])).max() < 1.0, np.abs(np.degrees(tr["chi"])).max()
    assert np.abs(tr["u"] - CRUISE).max() < 0.1, np.abs(tr["u"] - CRUISE).max()
    assert np.hypot(tr["x"] - tr["tx"], tr["y"] - tr["ty"]).min() > R_MIN


def test_same_seed_same_trajectory_and_reset_restarts():
    a = sail(CASES["head_on"], seed=7, duration_s=300.0)
    b = sail(CASES["head_on"], seed=7, duration_s=300.0)
    c = sail(CASES["head_on"], seed=8, duration_s=300.0)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])
    assert not np.array_equal(a["chi"], c["chi"])  # the seed is used
    planner = make_planner("mppi", CRUISE, seed=3)
    own = ShipTrack(0.0, 0.0, 0.0, CRUISE, 0.0, L_M)
    tgt = ShipTrack(3000.0, 0.0, math.pi, 5.0, math.pi, L_M)
    goal = np.array([4000.0, 0.0])
    first = [planner.plan(5.0 * k, own, [tgt], goal) for k in range(3)]
    planner.reset()
    assert [planner.plan(5.0 * k, own, [tgt], goal) for k in range(3)] == first


def test_name_registry_and_bad_config():
    assert "mppi" in PLANNERS and PLANNERS[0] == "dwa"
    planner = make_planner("mppi", CRUISE, seed=[1, 2, 3])
    assert isinstance(planner, ColregMPPIPlanner) and planner.name == "mppi"
    with pytest.raises(ValueError, match="n_samples"):
        ColregMPPIConfig(CRUISE, n_samples=2)
    with pytest.raises(ValueError, match="temperature"):
        ColregMPPIConfig(CRUISE, temperature=0.0)
    with pytest.raises(ValueError, match="noise_correlation"):
        ColregMPPIConfig(CRUISE, noise_correlation=1.0)
    with pytest.raises(ValueError, match="cruise_speed_mps"):
        make_planner("mppi", -1.0)
