"""COLREG-reactive ships: give way with an apparent starboard turn, stand on, resume; purity and bad inputs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from colreg_kinematic import (
    CROSSING_OWN,
    CROSSING_TGT,
    HEAD_ON_OWN,
    HEAD_ON_TGT,
    OVERTAKE_OWN,
    OVERTAKE_TGT,
    hold,
    run,
)

from asvsim.colreg.geometry import wrap_pi
from asvsim.colreg.monitor import RuleMonitor
from asvsim.colreg.params import ColregParams
from asvsim.colreg.reactive import ReactiveMemory, reactive_command
from asvsim.colreg.track import ShipTrack

P = ColregParams()


class Reactive:
    """A reactive ship's command for the kinematic runner, logging what it decided."""

    def __init__(self, params: ColregParams = P):
        self.memory = ReactiveMemory()
        self.params = params
        self.log: list[tuple[float, tuple[float, float] | None]] = []

    def __call__(self, t, me, other):
        cmd, self.memory = reactive_command(me, [other], self.memory, self.params)
        self.log.append((t, cmd))
        return cmd

    def first_turn(self):
        return next(((t, c) for t, c in self.log if c is not None), None)

    def resumed(self):
        """Time of the first None after a command (the ship went back to its plan)."""
        acting = False
        for t, c in self.log:
            acting = acting or c is not None
            if acting and c is None:
                return t
        return None


def test_crossing_give_way_turns_apparently_to_starboard_then_resumes():
    gw, so = Reactive(), Reactive()
    mon, own, tgt = run(CROSSING_OWN, CROSSING_TGT, gw, so)
    t_turn, (course, speed) = gw.first_turn()
    change = float(wrap_pi(course - CROSSING_OWN[2]))
    assert math.radians(30.0) - 1e-9 <= change <= math.radians(90.0)
    assert speed == pytest.approx(CROSSING_OWN[3])
    # it acted as soon as the encounter began (stage 2), far beyond stage 3
    r_turn = math.hypot(*(tgt[int(t_turn)][:2] - own[int(t_turn)][:2]))
    assert r_turn > P.r_colregs_3_m
    assert so.first_turn() is None  # the stand-on ship kept to its plan
    assert gw.resumed() is not None
    rep = mon.report()
    assert rep["targets"]["t1"]["encounter"] == "CROSSING_GIVE_WAY"
    assert rep["min_cpa_m"] >= P.r_pref_m * 0.9
    assert rep["rule_scores"]["rule_8"] == pytest.approx(1.0) and rep["rule_scores"]["rule_15"] > 0.9


def test_head_on_both_turn_to_starboard_and_pass_port_to_port():
    a, b = Reactive(), Reactive()
    mon, _, _ = run(HEAD_ON_OWN, HEAD_ON_TGT, a, b)
    for ship, start in ((a, HEAD_ON_OWN), (b, HEAD_ON_TGT)):
        _, (course, _) = ship.first_turn()
        assert wrap_pi(course - start[2]) >= math.radians(30.0) - 1e-9
    rep = mon.report()
    assert rep["targets"]["t1"]["encounter"] == "HEAD_ON"
    assert rep["rule_scores"]["rule_14"] > 0.9
    assert not rep["near_miss"] and not rep["collision"]


def test_overtaking_ship_keeps_clear_and_overtaken_stands_on():
    over, slow = Reactive(), Reactive()
    mon, _, _ = run(OVERTAKE_OWN, OVERTAKE_TGT, over, slow, t_end=1200.0)
    assert over.first_turn() is not None
    assert slow.first_turn() is None
    rep = mon.report()
    assert rep["targets"]["t1"]["encounter"] == "OVERTAKING"
    assert rep["rule_scores"]["rule_13"] > 0.9


def test_stand_on_acts_only_in_stage_4_against_a_ship_that_ignores_the_rules():
    so = Reactive()
    # own (stand-on, westbound) against a northbound give-way ship that holds its course into a collision
    _, own, tgt = run(CROSSING_TGT, CROSSING_OWN, so, hold)
    t_turn, (course, _) = so.first_turn()
    r_turn = math.hypot(*(tgt[int(t_turn)][:2] - own[int(t_turn)][:2]))
    assert r_turn <= P.r_colregs_4_m
    assert wrap_pi(course - CROSSING_TGT[2]) > 0.0  # to starboard (Rule 17(c))
    assert np.min(np.hypot(*(own[:, :2] - tgt[:, :2]).T)) > P.r_col_m


def test_no_others_and_far_ships_keep_the_plan():
    me = ShipTrack(0.0, 0.0, 0.0, 5.0, 0.0, 50.0)
    assert reactive_command(me, [], ReactiveMemory(), P) == (None, ReactiveMemory())
    far = ShipTrack(9000.0, 0.0, math.pi, 5.0, math.pi, 50.0)
    assert reactive_command(me, {"own": far}, ReactiveMemory(), P) == (None, ReactiveMemory())


def test_pure_and_keyed_by_name():
    me = ShipTrack(0.0, 0.0, 0.0, 5.0, 0.0, 50.0)
    other = ShipTrack(2000.0, 10.0, math.pi, 5.0, math.pi, 50.0)
    mem = ReactiveMemory()
    first = reactive_command(me, {"own": other}, mem, P)
    again = reactive_command(me, {"own": other}, mem, P)
    assert first == again and mem == ReactiveMemory()
    cmd, new = first
    assert cmd is not None and new.giving_way_to == ("own",) and new.active
    # the held course survives a call where the other ship has moved on but not yet passed
    held, _ = reactive_command(me, {"own": other}, new, P)
    assert held == cmd
    # and is dropped when the ship is gone
    assert reactive_command(me, {"x": ShipTrack(9000.0, 0.0, 0.0, 1.0, 0.0, 50.0)}, new, P) == (None, ReactiveMemory())


def test_turn_grows_until_cpa_clears():
    # a target close on the starboard bow needs more than the minimum 30 deg
    me = ShipTrack(0.0, 0.0, 0.0, 5.0, 0.0, 50.0)
    close = ShipTrack(300.0, 300.0, -math.pi / 2, 5.0, -math.pi / 2, 50.0)
    (course, _), _ = reactive_command(me, [close], ReactiveMemory(), P)
    assert course > math.radians(30.0) + 1e-9


def test_small_ships_scale():
    me = ShipTrack(0.0, 0.0, 0.0, 1.5, 0.0, 5.0)
    other = ShipTrack(300.0, 1.0, math.pi, 1.5, math.pi, 5.0)  # inside 2500 m, outside the scaled 250 m
    assert reactive_command(me, [other], ReactiveMemory(), P)[0] is None
    other = ShipTrack(200.0, 1.0, math.pi, 1.5, math.pi, 5.0)
    assert reactive_command(me, [other], ReactiveMemory(), P)[0] is not None


def test_bad_inputs_name_the_field():
    me = ShipTrack(0.0, 0.0, 0.0, 5.0, 0.0, 50.0)
    with pytest.raises(ValueError, match="me"):
        reactive_command((0, 0), [], ReactiveMemory(), P)
    with pytest.raises(ValueError, match="memory"):
        reactive_command(me, [], None, P)
    with pytest.raises(ValueError, match="params"):
        reactive_command(me, [], ReactiveMemory(), None)
    with pytest.raises(ValueError, match=r"others\[0\]"):
        reactive_command(me, [(1.0, 2.0)], ReactiveMemory(), P)


def test_monitor_and_reactive_agree_on_roles():
    mon = RuleMonitor()
    me = ShipTrack(0.0, 0.0, 0.0, 5.0, 0.0, 50.0)
    other = ShipTrack(1500.0, 1500.0, -math.pi / 2, 5.0, -math.pi / 2, 50.0)
    assert mon.update(0.0, me, [other])["0"]["encounter"] == "CROSSING_GIVE_WAY"
    assert reactive_command(me, [other], ReactiveMemory(), P)[0] is not None
    assert reactive_command(other, [me], ReactiveMemory(), P)[0] is None


def _cpa(p_me, v_me, p_tgt, v_tgt):
    """Closest range (m) and its time (s) of two straight tracks, written out independently."""
    dp = np.subtract(p_tgt, p_me)
    dv = np.subtract(v_tgt, v_me)
    t = -float(dp @ dv) / float(dv @ dv)
    return float(np.linalg.norm(dp + dv * max(t, 0.0))), t


def test_slackens_speed_when_no_turn_clears():
    """Rule 8(e): a fast target close on the starboard bow; no starboard turn up to 90 deg clears at 5 m/s."""
    me = ShipTrack(0.0, 0.0, 0.0, 5.0, 0.0, 50.0)
    tgt = ShipTrack(100.0, 200.0, -0.5, 5.0, -0.5, 50.0)
    for deg in np.arange(30.0, 90.01, 0.5):
        c = math.radians(deg)
        r, t = _cpa([0.0, 0.0], [5.0 * math.cos(c), 5.0 * math.sin(c)], [100.0, 200.0], tgt.velocity)
        assert t > 0.0 and r < P.r_pref_m  # a turn alone never clears at full speed
    (course, speed), memory = reactive_command(me, [tgt], ReactiveMemory(), P, min_speed_mps=2.0)
    assert speed == pytest.approx(2.5)  # the apparent reduction: min(5 m/s, 0.5 x 5 m/s)
    assert math.radians(30.0) - 1e-9 <= course <= math.radians(90.0) + 1e-9
    r, t = _cpa([0.0, 0.0], [speed * math.cos(course), speed * math.sin(course)], [100.0, 200.0], tgt.velocity)
    assert r >= P.r_pref_m or t <= 0.0
    assert memory.speed_mps == pytest.approx(2.5)
    # held while giving way, and never below the model's steady minimum
    assert reactive_command(me, [tgt], memory, P, min_speed_mps=2.0)[0] == (course, speed)
    (_, slow), _ = reactive_command(me, [tgt], ReactiveMemory(), P, min_speed_mps=4.0)
    assert slow == pytest.approx(4.0)
    # a turn that clears at full speed keeps the speed (Rule 16)
    (_, kept), _ = reactive_command(me, [ShipTrack(1500.0, 1500.0, -math.pi / 2, 5.0, -math.pi / 2, 50.0)],
                                    ReactiveMemory(), P, min_speed_mps=2.0)  # fmt: skip
    assert kept == pytest.approx(5.0)


@pytest.mark.parametrize("bad", [-1.0, math.inf, math.nan, "2"])
def test_min_speed_must_be_a_finite_speed(bad):
    me = ShipTrack(0.0, 0.0, 0.0, 5.0, 0.0, 50.0)
    with pytest.raises(ValueError, match="min_speed_mps"):
        reactive_command(me, [], ReactiveMemory(), P, min_speed_mps=bad)
