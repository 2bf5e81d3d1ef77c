"""Simulator: collisions (quay, bridge clearance, shoal, vessel-vessel), snapshot/restore, traffic
determinism, sensor scheduling, command validation and scenario errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.dynamics import VesselDynamics
from asvsim.sim import Simulator, VesselSpec, parse_scenario
from asvsim.vessels import get_vessel
from asvsim.world.environments import build_world, load_world
from asvsim.world.scene import SemanticClass

FULL = ([1.0, 1.0], [0.5, 0.5])  # MilliAmpere: both azimuth thrusters full ahead, straight


def _channel(**extra):
    """A 40 m wide channel along x (y in [-20, 20]) with quay walls, as a [world] table."""
    world = {"water": {"box": [100.0, 0.0, 200.0, 40.0, 0.0]}, "depth_m": 5.0, "quay_thickness_m": 2.0,
             "shore_margin_m": 20.0}  # fmt: skip
    world.update(extra)
    return build_world(world, default_name="channel")


def _run_until(sim, name, seconds, stop_on_collision=True):
    for _ in range(int(round(seconds / sim.physics_dt))):
        sim.step()
        if stop_on_collision and sim.collision_info(name).has_collided:
            return True
    return sim.collision_info(name).has_collided


def test_bow_into_quay_at_speed():
    sim = Simulator(_channel(), [VesselSpec("ego", "milliampere", (100.0, 0.0, math.pi / 2))], physics_dt=0.02)
    sim.set_controls("ego", *FULL)
    assert _run_until(sim, "ego", 40.0)
    info = sim.collision_info("ego")
    assert info.object_name == "quay_wall" and info.semantic == SemanticClass.QUAY_WALL
    assert info.position_n[1] == pytest.approx(20.0, abs=0.6)  # at the quay face y = 20
    assert np.allclose(info.normal_n, [0.0, -1.0, 0.0], atol=0.05)  # from the wall towards the hull
    assert 0.0 < info.penetration_m < 0.5 and info.time_s > 5.0
    st = sim.vessel_state("ego")
    assert st.speed_mps == 0.0 and st.eta_n[1] < 20.0  # "stop": put back before the wall
    # Latched until read with clear=True.
    assert sim.collision_info("ego", clear=True).has_collided
    assert not sim.collision_info("ego").has_collided


@pytest.mark.parametrize(("air_draft", "hits"), [(2.0, False), (5.0, True)])
def test_bridge_clearance(air_draft, hits):
    scene = load_world("canal")  # bridge_low at x = 1600 with 3 m clearance, no piers
    sim = Simulator(scene, [VesselSpec("ego", "milliampere", (1570.0, 0.0, 0.0), air_draft_m=air_draft)],
                    physics_dt=0.02)  # fmt: skip
    sim.set_controls("ego", *FULL)
    hit = _run_until(sim, "ego", 30.0)
    assert hit == hits
    if hits:
        assert sim.collision_info("ego").object_name == "bridge_low"
        assert sim.vessel_state("ego").eta_n[0] < 1600.0
    else:
        assert sim.vessel_state("ego").eta_n[0] > 1610.0  # passed under the deck


def test_bridge_pier_is_hit_even_with_clearance():
    scene = load_world("canal")  # bridge_high piers at y = +-13 (x 498..502)
    sim = Simulator(scene, [VesselSpec("ego", "milliampere", (480.0, 13.0, 0.0), air_draft_m=2.0)], physics_dt=0.02)
    sim.set_controls("ego", *FULL)
    assert _run_until(sim, "ego", 30.0)
    assert sim.collision_info("ego").object_name == "bridge_high_pier_0"


def test_grounding_on_shoal():
    scene = _channel(shoals=[{"box": [150.0, 0.0, 20.0, 30.0, 0.0], "depth_m": 0.3}])
    assert scene.depth_at(np.array([150.0, 0.0])) == pytest.approx(0.3)
    sim = Simulator(scene, [VesselSpec("ego", "milliampere", (120.0, 0.0, 0.0))], physics_dt=0.02)
    sim.set_controls("ego", *FULL)
    assert _run_until(sim, "ego", 30.0)
    info = sim.collision_info("ego")
    # The grid is bilinear: the bottom rises from 5 m to 0.3 m over one 2 m cell at x = 138..140.
    assert info.object_name == "seabed" and 0.0 < info.penetration_m < 0.2
    assert info.position_n[2] == pytest.approx(0.5 - info.penetration_m)
    assert 138.0 <= info.position_n[0] <= 140.0
    assert sim.vessel_state("ego").eta_n[0] < 140.0 + 2.5 + 0.5


def test_two_vessels_meeting_head_on():
    vessels = [VesselSpec("a", "milliampere", (60.0, 0.0, 0.0)), VesselSpec("b", "milliampere", (100.0, 0.0, math.pi))]
    sim = Simulator(_channel(), vessels, physics_dt=0.02)
    sim.set_controls("a", *FULL)
    sim.set_controls("b", *FULL)
    assert _run_until(sim, "a", 30.0)
    assert sim.collision_info("a").object_name == "b"
    assert sim.collision_info("b").object_name == "a"
    assert sim.collision_info("a").semantic == SemanticClass.VESSEL
    xa, xb = sim.vessel_state("a").eta_n[0], sim.vessel_state("b").eta_n[0]
    assert 75.0 < xa < xb < 85.0


def test_matches_dynamics_directly_in_open_water():
    """With nothing to hit, the simulator is the dynamics' own RK4 with the same dt."""
    scene = load_world("lake")
    sim = Simulator(scene, [VesselSpec("ego", "milliampere", (0.0, 0.0, 0.3))], physics_dt=0.01)
    sim.set_controls("ego", [0.8, 0.6], [0.55, 0.45])
    sim.step(300)
    dyn = VesselDynamics(get_vessel("milliampere"))
    x = dyn.initial_state(1, eta_n=[0.0, 0.0, 0.3])
    th, an = dyn.validate_controls([[0.8, 0.6]], [[0.55, 0.45]])
    from asvsim.dynamics import Disturbances

    for k in range(300):
        x = dyn.step(x, th, an, Disturbances(depth=scene.depth_at(x[:, :2])), 0.01, t=k * 0.01)
    assert np.array_equal(sim.vessel_state("ego").eta_n, x[0, :3])
    assert sim.time_s == pytest.approx(3.0)


def test_mixed_types_grouped_and_controls_validated():
    vessels = [VesselSpec("m1", "milliampere", (0, 0, 0)), VesselSpec("q", "qiuxin", (0, 30, 0)),
               VesselSpec("m2", "milliampere", (0, -30, 0))]  # fmt: skip
    sim = Simulator(load_world("lake"), vessels)
    assert sim.vessel_names == ("m1", "q", "m2")
    sim.set_controls("m2", 0.7, 0.5)  # one value for all thrusters
    assert sim.vessel_state("m2").thrust_cmd.tolist() == [0.7, 0.7]
    with pytest.raises(ValueError, match="thrust"):
        sim.set_controls("m2", [2.0, 0.5], [0.5, 0.5])
    with pytest.raises(ValueError, match="angle"):
        sim.set_controls("m2", [0.1, 0.1], [0.5, 1.5])
    assert sim.vessel_state("m2").thrust_cmd.tolist() == [0.7, 0.7]  # unchanged
    with pytest.raises(KeyError, match="no vessel"):
        sim.set_controls("nobody", 0.0, 0.5)
    sim.step(50)
    assert sim.vessel_state("m2").nu_b[0] > 0 and sim.vessel_state("m1").nu_b[0] == 0.0
    with pytest.raises(ValueError, match="unknown"):
        sim.set_disturbances(current=1.0)
    with pytest.raises(ValueError, match="current_speed_mps"):
        sim.set_disturbances(current_speed_mps=-1.0)
    sim.set_disturbances("q", current_speed_mps=0.5, current_dir_rad=math.pi / 2)
    assert sim.disturbances("q").current_speed_mps == 0.5 and sim.disturbances("m1").current_speed_mps == 0.0


def test_current_drifts_a_vessel_east():
    sim = Simulator(load_world("lake"), [VesselSpec("ego", "milliampere", (0.0, 0.0, 0.0))], physics_dt=0.05)
    sim.set_disturbances(current_speed_mps=0.5, current_dir_rad=math.pi / 2)
    sim.run_for(60.0)
    st = sim.vessel_state("ego")
    assert st.eta_n[1] > 10.0 and abs(st.eta_n[0]) < 2.0


def test_snapshot_restore_bit_identical():
    sim = Simulator.from_scenario("pcg_port", seed=3)
    name = sim.vessel_names[0]
    sim.set_controls(name, [0.6, 0.6], [0.55, 0.5])
    sim.step(200)
    snap = sim.snapshot()
    sim.step(300)
    sim.set_controls(name, [0.3, 0.9], [0.4, 0.6])
    sim.step(200)
    first = (sim.vessel_state(name), sim.collision_info(name), [o.footprint_at(sim.time_s) for o in sim.traffic])
    sim.restore(snap)
    assert sim.step_count == 200
    sim.step(300)
    sim.set_controls(name, [0.3, 0.9], [0.4, 0.6])
    sim.step(200)
    again = (sim.vessel_state(name), sim.collision_info(name), [o.footprint_at(sim.time_s) for o in sim.traffic])
    for f in ("eta_n", "nu_b", "nu_dot_b", "thrust", "angle"):
        assert np.array_equal(getattr(first[0], f), getattr(again[0], f)), f
    assert first[1].has_collided == again[1].has_collided and first[1].time_s == again[1].time_s
    assert all(np.array_equal(a, b) for a, b in zip(first[2], again[2], strict=True))


def test_traffic_deterministic_and_clear_of_land():
    a = Simulator.from_scenario("pcg_port", seed=5)
    b = Simulator.from_scenario("pcg_port", seed=5)
    c = Simulator.from_scenario("pcg_port", seed=6)
    assert len(a.traffic) == 6 and sum(o.is_buoy for o in a.traffic) == 4
    assert all(np.array_equal(x.eta0_n, y.eta0_n) for x, y in zip(a.traffic, b.traffic, strict=True))
    assert not all(np.array_equal(x.eta0_n, y.eta0_n) for x, y in zip(a.traffic, c.traffic, strict=True))
    a.reset(seed=5)
    assert all(np.array_equal(x.eta0_n, y.eta0_n) for x, y in zip(a.traffic, b.traffic, strict=True))
    a.reset()  # continues the generator: new traffic
    assert not all(np.array_equal(x.eta0_n, y.eta0_n) for x, y in zip(a.traffic, b.traffic, strict=True))


def test_dynamic_objects_and_meshes():
    sim = Simulator.from_scenario("pcg_port")
    objs = sim.all_objects()
    dyn = sim.dynamic_objects()
    assert len(dyn) == 1 + 6 and dyn[0].name == sim.vessel_names[0]
    ids = [o.instance_id for o in objs]
    assert len(set(ids)) == len(ids)
    m = sim.dynamic_meshes()
    assert set(m.object_index.tolist()) == set(range(len(sim.scene.objects), len(objs)))
    m2 = sim.dynamic_meshes(exclude=sim.vessel_names[0])
    assert len(sim.scene.objects) not in set(m2.object_index.tolist())
    # Vessel mesh spans -air_draft .. draft.
    own = m.vertices_n[m.triangles[m.object_index == len(sim.scene.objects)].ravel()]
    assert own[:, 2].min() == pytest.approx(-sim.air_draft(sim.vessel_names[0]))
    assert own[:, 2].max() == pytest.approx(0.5)


class CountingSensor:
    def __init__(self, name, period):
        self.name, self.update_period_s, self.times, self.resets = name, period, [], 0

    def update(self, sim, vessel_name, t):
        assert sim.time_s == t and vessel_name in sim.vessel_names
        self.times.append(t)

    def reset(self):
        self.resets += 1


def test_sensor_schedule():
    sim = Simulator.from_scenario("lake")
    slow, every = CountingSensor("gnss", 0.1), CountingSensor("imu", 0.0)
    sim.attach_sensor("Vessel1", slow)
    sim.attach_sensor("Vessel1", every)
    sim.step(100)
    assert len(every.times) == 100
    assert len(slow.times) == 11 and slow.times[1:] == pytest.approx([0.1 * k for k in range(1, 11)])
    with pytest.raises(ValueError, match="already"):
        sim.attach_sensor("Vessel1", CountingSensor("imu", 0.1))
    with pytest.raises(ValueError, match="update_period_s"):
        sim.attach_sensor("Vessel1", CountingSensor("bad", -1.0))
    sim.reset()
    assert slow.resets == 1 and sim.time_s == 0.0


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"world": {"water": {"box": [0, 0, 10, 10, 0]}}, "vessels": [{"type": "milliampere"}], "colour": 1}, "colour"),
        ({"world": {"water": {"box": [0, 0, 10, 10, 0]}}, "vessels": [{"type": "titanic"}]}, r"vessels\[0\].type"),
        ({"world": {"water": {"box": [0, 0, 10, 10, 0]}}, "vessels": [{"pose": [0, 0]}]}, r"vessels\[0\].pose"),
        ({"world": {"water": {"box": [0, 0, 10, 10, 0]}, "depth_m": "deep"}, "vessels": [{}]}, "world.depth_m"),
        ({"world": {"water": {"box": [0, 0, 10, 10, 0]}, "depth_m": -2}, "vessels": [{}]}, "world.depth_m"),
        ({"world": {"pcg": {"segments": 5, "width_m": [50, 20]}}, "vessels": [{}]}, "width_m"),
        ({"world": {"pcg": {"segmnts": 5}}, "vessels": [{}]}, "segmnts"),
        ({"world": {"water": {"box": [0, 0, 10, 10, 0]}}, "vessels": [{}], "mode": "fast"}, "mode"),
        (
            {
                "world": {
                    "water": {"box": [0, 0, 10, 10, 0]},
                    "bridges": [{"name": "b", "deck": {"box": [0, 0, 1, 1, 0]}}],
                },
                "vessels": [{}],
            },
            r"bridges\[0\].clearance_m",
        ),  # fmt: skip
        ({"world": {"water": {"box": [0, 0, 10, 10, 0]}}, "vessels": [{}], "traffic": {"static": -1}}, "static"),
        ({"world": {"water": {"box": [0, 0, 10, 10, 0]}}, "vessels": [{}], "disturbances": {"wind": 3}}, "wind"),
    ],
)
def test_bad_scenarios_name_the_field(data, message):
    with pytest.raises(ValueError, match=message):
        parse_scenario(data)


def test_from_scenario_overrides_vessels_and_mode():
    sim = Simulator.from_scenario("port", vessels=[{"name": "ego", "type": "qiuxin", "pose": [10.0, 5.0, 90.0]}],
                                  mode="asvsim", seed=1, physics_dt=0.02)  # fmt: skip
    assert sim.vessel_names == ("ego",) and sim.mode == "asvsim" and sim.physics_dt == 0.02
    st = sim.vessel_state("ego")
    assert st.eta_n.tolist() == pytest.approx([10.0, 5.0, math.pi / 2])
    assert len(sim.traffic) == 6  # spawned along start -> goal
    assert np.allclose(sim.goal_n, [1000.0, 0.0])


def test_set_port_keeps_sensors_and_lines_up_vessels():
    from asvsim.world.pcg import generate_port

    vessels = [VesselSpec("a", "milliampere"), VesselSpec("b", "milliampere")]
    sim = Simulator(load_world("lake"), vessels)
    sensor = CountingSensor("gnss", 0.1)
    sim.attach_sensor("a", sensor)
    port = generate_port(segments=6, seed=11)
    sim.set_port(port, seed=2)
    assert sim.scene is port.scene and sim.port is port
    assert np.allclose(sim.goal_n, port.goal(6).centre_n)
    ea, eb = sim.vessel_state("a").eta_n, sim.vessel_state("b").eta_n
    assert np.allclose(ea, port.start_pose_n)
    assert np.hypot(*(ea[:2] - eb[:2])) == pytest.approx(10.0)  # one length + 5 m behind
    assert sensor.resets == 1 and "gnss" in sim.sensors("a")
    sim.step(10)
    assert not sim.collision_info("a").has_collided and not sim.collision_info("b").has_collided


def test_add_traffic_during_run():
    from asvsim.world.traffic import TrafficObject

    sim = Simulator(_channel(), [VesselSpec("ego", "milliampere", (50.0, 0.0, 0.0))], physics_dt=0.02)
    sim.step(50)
    boat = TrafficObject(name="intruder", semantic=SemanticClass.VESSEL, motion="straight",
                         eta0_n=np.array([100.0, 0.0, math.pi]), speed_mps=2.0, length_m=6.0, beam_m=2.0,
                         height_m=2.0, draft_m=0.5, t0_s=sim.time_s)  # fmt: skip
    sim.add_traffic(boat)
    assert np.allclose(sim.traffic[0].pose_at(sim.time_s), boat.eta0_n)
    with pytest.raises(ValueError, match="unique"):
        sim.add_traffic(boat)
    sim.set_controls("ego", *FULL)
    assert _run_until(sim, "ego", 30.0)
    assert sim.collision_info("ego").object_name == "intruder"
    sim.reset()
    assert sim.traffic == ()


def test_broad_phase_misses_no_contact():
    """Step by step, the simulator's contacts equal a brute-force footprint test on every step."""
    from asvsim.world.collision import StaticCollider
    from asvsim.world.pcg import generate_port
    from asvsim.world.scene import hull_footprint

    port = generate_port(segments=4, seed=2, width_m=(12.0, 14.0))
    sim = Simulator(port.scene, [VesselSpec("ego", "milliampere", tuple(port.start_pose_n))], physics_dt=0.05,
                    collision_response="none")  # fmt: skip
    brute = StaticCollider(port.scene)
    rng = np.random.default_rng(0)
    hits = 0
    for k in range(1200):
        if k % 40 == 0:
            sim.set_controls("ego", rng.uniform(0.3, 1.0, 2), rng.uniform(0.3, 0.7, 2))
        before = sim.collision_info("ego").collision_count
        sim.step()
        new = sim.collision_info("ego").collision_count > before
        eta = sim.vessel_state("ego").eta_n
        expect = brute.check(hull_footprint(5.0, 2.8, eta), sim.air_draft("ego"), 0.5) is not None
        assert new == expect, (k, eta)
        hits += expect
    assert hits > 0  # the random drive did reach the quay


def test_scenario_environment_reference_keeps_pcg_port():
    sc = parse_scenario({"world": {"environment": "pcg_port"}, "vessels": [{"type": "milliampere"}],
                         "traffic": {"static": 2, "dynamic": 1}})  # fmt: skip
    assert sc.port is not None and sc.traffic_path_n is not None
    sim = Simulator.from_scenario(sc)
    assert np.allclose(sim.vessel_state("Vessel1").eta_n, sc.port.start_pose_n) and len(sim.traffic) == 3


def test_mariner_state_reports_total_speed():
    sim = Simulator(load_world("lake"), [VesselSpec("m", "mariner", (0.0, 0.0, 0.5))], physics_dt=0.05)
    st = sim.vessel_state("m")
    u0 = get_vessel("mariner").design_speed_mps
    assert st.nu_b[0] == pytest.approx(u0)
    assert st.velocity_n[:2] == pytest.approx([u0 * math.cos(0.5), u0 * math.sin(0.5)])


def test_model_driven_traffic_moves_and_restores():
    from asvsim.world.traffic import TrafficConfig

    traffic = {"static": 1, "dynamic": 2, "motion": "model", "model_thrust": 0.8, "heading": "along"}
    sim = Simulator.from_scenario({"world": {"environment": "pcg_port"}, "vessels": [{}], "traffic": traffic}, seed=4)
    npcs = [o for o in sim.traffic if o.motion == "model"]
    assert len(npcs) == 2 and npcs[0].length_m == pytest.approx(5.0)  # a MilliAmpere
    p0 = [o.eta0_n.copy() for o in npcs]
    sim.step(200)
    snap = sim.snapshot()
    sim.step(300)
    objs = {o.name: o for o in sim.dynamic_objects()}
    moved = [np.hypot(*(objs[o.name].footprint_n.mean(axis=0) - p[:2])) for o, p in zip(npcs, p0, strict=True)]
    assert all(m > 3.0 for m in moved)
    first = [objs[o.name].footprint_n.copy() for o in npcs]
    sim.restore(snap)
    sim.step(300)
    again = {o.name: o.footprint_n for o in sim.dynamic_objects()}
    assert all(np.array_equal(f, again[o.name]) for f, o in zip(first, npcs, strict=True))
    with pytest.raises(ValueError, match="model_type"):
        TrafficConfig(motion="model", model_type="ufo")
