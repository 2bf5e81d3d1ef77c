"""Encounter classification on hand-built encounters, at the sector boundaries, and its symmetry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.colreg.classify import Encounter, classify, classify_one, classify_tracks, sector
from asvsim.colreg.geometry import velocity_ned
from asvsim.colreg.params import ColregParams
from asvsim.colreg.track import ShipTrack

P = ColregParams()
E = Encounter


def collision_course(beta_deg: float, rng_m: float = 1500.0, u_own: float = 5.0, closing: float = 6.0):
    """Own at origin heading north; a target at true bearing beta on a constant-bearing collision course."""
    b = math.radians(beta_deg)
    d = np.array([math.cos(b), math.sin(b)])
    p_t = rng_m * d
    v_o = np.array([u_own, 0.0])
    v_t = v_o - closing * d
    psi_t = math.atan2(v_t[1], v_t[0])
    return (np.zeros(2), 0.0, v_o), (p_t, psi_t, v_t)


def role(own, tgt, params=P):
    return classify_one(own[0], own[1], own[2], tgt[0], tgt[1], tgt[2], params)


def test_head_on_reciprocal_courses():
    own = (np.zeros(2), 0.0, velocity_ned(5.0, 0.0))
    tgt = (np.array([1500.0, 20.0]), math.pi, velocity_ned(5.0, math.pi))
    assert role(own, tgt) == E.HEAD_ON
    assert role(tgt, own) == E.HEAD_ON


def test_crossing_from_starboard_is_give_way_and_other_stands_on():
    own, tgt = collision_course(60.0)
    assert role(own, tgt) == E.CROSSING_GIVE_WAY
    assert role(tgt, own) == E.CROSSING_STAND_ON


def test_overtaking_and_overtaken():
    own = (np.zeros(2), 0.0, velocity_ned(6.0, 0.0))
    tgt = (np.array([800.0, 30.0]), 0.0, velocity_ned(3.0, 0.0))
    assert role(own, tgt) == E.OVERTAKING
    assert role(tgt, own) == E.OVERTAKEN


@pytest.mark.parametrize(
    "beta, alpha, expected",
    [
        (12.9, 12.9, E.HEAD_ON),
        (-12.9, -12.9, E.HEAD_ON),
        (13.1, 0.0, E.CROSSING_GIVE_WAY),
        (0.0, 13.1, E.CROSSING_GIVE_WAY),  # target dead ahead but not heading at own: still give way
        (-13.1, 0.0, E.CROSSING_STAND_ON),
        (-9.9, 90.0, E.CROSSING_GIVE_WAY),
        (-10.1, 90.0, E.CROSSING_STAND_ON),
        (112.4, 0.0, E.CROSSING_GIVE_WAY),
        (112.5, 0.0, E.CROSSING_GIVE_WAY),
        (112.6, 0.0, E.OVERTAKEN),
        (112.6, 44.9, E.OVERTAKEN),
        (112.6, 45.1, E.CROSSING_STAND_ON),
        (247.4, 0.0, E.OVERTAKEN),
        (247.6, 0.0, E.CROSSING_STAND_ON),
        (180.0, -44.9, E.OVERTAKEN),
        (0.0, 180.0, E.OVERTAKING),
        (44.9, 112.6, E.OVERTAKING),
        (45.1, 112.6, E.CROSSING_GIVE_WAY),
        (-44.9, 247.4, E.OVERTAKING),
        (-44.9, 247.6, E.CROSSING_STAND_ON),
        (270.0, 90.0, E.CROSSING_STAND_ON),
    ],
)
def test_sector_boundaries(beta, alpha, expected):
    assert sector(math.radians(beta), math.radians(alpha), P) == expected


def test_gate_range_tcpa_cpa():
    own, tgt = collision_course(60.0, rng_m=P.r_colregs_2_m + 1.0)
    assert role(own, tgt) == E.SAFE
    own, tgt = collision_course(60.0, rng_m=P.r_colregs_2_m - 1.0)
    assert role(own, tgt) == E.CROSSING_GIVE_WAY
    # opening: the target moves away (reverse its relative velocity)
    o, t = collision_course(60.0)
    t_open = (t[0], t[1], 2 * o[2] - t[2])
    assert role(o, t_open) == E.SAFE
    # a head-on meeting offset by more than r_risk passes clear: no encounter
    own = (np.zeros(2), 0.0, velocity_ned(5.0, 0.0))
    wide = (np.array([1500.0, P.r_risk_m + 1.0]), math.pi, velocity_ned(5.0, math.pi))
    assert role(own, wide) == E.SAFE


def test_scaled_params_shrink_the_encounter_range():
    small = P.scaled(5.0)
    assert small.r_colregs_2_m == pytest.approx(250.0)
    own, tgt = collision_course(60.0, rng_m=400.0)
    assert role(own, tgt, small) == E.SAFE
    own, tgt = collision_course(60.0, rng_m=200.0, u_own=1.0, closing=1.5)
    assert role(own, tgt, small) == E.CROSSING_GIVE_WAY


def test_roles_complement_each_other_batched():
    ring = np.arange(1.25, 360.0, 2.5)  # off the exact sector boundaries
    # closing faster and slower than own speed: targets ahead are met head-on or overtaken by own
    betas = np.concatenate([ring, ring])
    closing = np.repeat([6.0, 3.0], ring.size)
    owns, tgts = zip(*(collision_course(b, closing=c) for b, c in zip(betas, closing, strict=True)), strict=True)
    p_o = np.array([o[0] for o in owns])
    psi_o = np.array([o[1] for o in owns])
    v_o = np.array([o[2] for o in owns])
    p_t = np.array([t[0] for t in tgts])
    psi_t = np.array([t[1] for t in tgts])
    v_t = np.array([t[2] for t in tgts])
    mine = classify(p_o, psi_o, v_o, p_t, psi_t, v_t, P)
    theirs = classify(p_t, psi_t, v_t, p_o, psi_o, v_o, P)
    assert mine.shape == betas.shape
    assert np.all(mine != E.SAFE) and np.all(theirs != E.SAFE)
    pairs = {(E.OVERTAKING, E.OVERTAKEN), (E.OVERTAKEN, E.OVERTAKING), (E.HEAD_ON, E.HEAD_ON)}
    for m, t in zip(mine, theirs, strict=True):
        if E(m) in (E.OVERTAKING, E.OVERTAKEN, E.HEAD_ON) or E(t) in (E.OVERTAKING, E.OVERTAKEN, E.HEAD_ON):
            assert (E(m), E(t)) in pairs
        else:
            # a crossing has at least one give-way ship
            assert E(m).give_way or E(t).give_way
    # every role occurs on this ring of collision courses
    assert set(mine.tolist()) == {1, 2, 3, 4, 5}


def test_roles():
    assert E.HEAD_ON.give_way and E.OVERTAKING.give_way and E.CROSSING_GIVE_WAY.give_way
    assert E.OVERTAKEN.stand_on and E.CROSSING_STAND_ON.stand_on
    assert not E.SAFE.give_way and not E.SAFE.stand_on


def test_bad_params_name_the_field():
    with pytest.raises(ValueError, match="r_col_m"):
        ColregParams(r_col_m=float("nan"))
    with pytest.raises(ValueError, match="r_col_m < r_nm_m"):
        ColregParams(r_col_m=60.0)
    with pytest.raises(ValueError, match="gamma_min"):
        ColregParams(gamma_min=0.5)
    with pytest.raises(ValueError, match="length_m"):
        P.scaled(-3.0)
    with pytest.raises(ValueError, match="length_target_m"):
        P.for_pair(5.0, 0.0)


def test_pair_scaling_uses_the_longer_ship():
    pair = P.for_pair(5.0, 160.93)
    assert pair.r_col_m == pytest.approx(30.0 * 160.93 / 50.0)
    assert pair.delta_speed_app_mps == pytest.approx(5.0 * math.sqrt(160.93 / 50.0))
    assert pair.theta_ho_rad == P.theta_ho_rad


@pytest.mark.parametrize("seed", range(4))
def test_scalar_classification_equals_the_batched_one(seed: int):
    # random pairs within a few stage-2 ranges, headings and courses apart: every code must agree
    rng = np.random.default_rng(seed)
    params = ColregParams().for_pair(160.0, 120.0)
    n = 3000
    own = [ShipTrack(*rng.uniform(-1e3, 1e3, 2), *rng.uniform(-4, 4, 1), *rng.uniform(0, 8, 1),
                     *rng.uniform(-4, 4, 1), 160.0) for _ in range(n)]  # fmt: skip
    spread = 2.5 * params.r_colregs_2_m
    tgt = [ShipTrack(o.x_n + rng.uniform(-spread, spread), o.y_n + rng.uniform(-spread, spread),
                     *rng.uniform(-4, 4, 1), *rng.uniform(0, 8, 1), *rng.uniform(-4, 4, 1), 120.0)
           for o in own]  # fmt: skip
    for k in range(0, n, 3):  # a third nearly reciprocal (head-on candidates): each heads at the other
        o, t = own[k], tgt[k]
        b = math.atan2(t.y_n - o.y_n, t.x_n - o.x_n)
        ho, ht = b + rng.normal(0, 0.1), b + math.pi + rng.normal(0, 0.1)
        own[k] = ShipTrack(o.x_n, o.y_n, ho, o.sog, ho, o.length_m)
        tgt[k] = ShipTrack(t.x_n, t.y_n, ht, t.sog, ht, t.length_m)
    for k in range(1, n, 3):  # a third on nearly the same course, one faster (overtaking candidates)
        o, t = own[k], tgt[k]
        b = math.atan2(t.y_n - o.y_n, t.x_n - o.x_n)
        turn = 0.0 if k % 2 else math.pi  # odd: own behind and faster; even: the target behind and faster
        ho, ht = b + turn + rng.normal(0, 0.2), b + turn + rng.normal(0, 0.2)
        own[k] = ShipTrack(o.x_n, o.y_n, ho, 8.0 if k % 2 else 3.0, ho, o.length_m)
        tgt[k] = ShipTrack(t.x_n, t.y_n, ht, 3.0 if k % 2 else 8.0, ht, t.length_m)
    want = classify(np.array([o.position for o in own]), np.array([o.psi for o in own]),
                    np.array([o.velocity for o in own]), np.array([t.position for t in tgt]),
                    np.array([t.psi for t in tgt]), np.array([t.velocity for t in tgt]), params)  # fmt: skip
    got = np.array([int(classify_tracks(o, t, params)) for o, t in zip(own, tgt, strict=True)])
    assert len(set(want.tolist())) == 6  # every encounter type (and SAFE) occurs among the pairs
    np.testing.assert_array_equal(got, want)
