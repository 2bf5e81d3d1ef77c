"""The batched world core (`asvsim.sim.core`) and the defects fixed around it (issue 12)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.dynamics import VesselDynamics
from asvsim.sim import Simulator, VesselSpec, parse_scenario
from asvsim.sim.core import VesselSlot, WorldCore, WorldStatic
from asvsim.vessels import get_vessel
from asvsim.world.environments import build_world, load_world
from asvsim.world.scene import SemanticClass
from asvsim.world.traffic import TrafficObject


def _channel() -> object:
    """A 40 m wide channel along x (y in [-20, 20]) with quay walls."""
    world = {"water": {"box": [100.0, 0.0, 200.0, 40.0, 0.0]}, "depth_m": 5.0, "quay_thickness_m": 2.0,
             "shore_margin_m": 20.0}  # fmt: skip
    return build_world(world, default_name="channel")


def _boat(name: str, eta: tuple[float, float, float], speed: float, t0: float = 0.0) -> TrafficObject:
    return TrafficObject(name=name, semantic=SemanticClass.VESSEL, motion="straight", eta0_n=np.array(eta),
                         speed_mps=speed, length_m=6.0, beam_m=2.0, height_m=2.0, draft_m=0.5, t0_s=t0)  # fmt: skip


def _into_the_wall(chunk: int) -> list[np.ndarray]:
    sim = Simulator(_channel(), [VesselSpec("ego", "milliampere", (60.0, 0.0, 1.2))], physics_dt=0.01)
    sim.set_traffic([_boat("b", (140.0, 5.0, math.pi), 2.0)])
    sim.set_controls("ego", [1.0, 1.0], [0.5, 0.5])
    out = []
    for _ in range(1500 // chunk):
        sim.step(chunk)
        ci = sim.collision_info("ego")
        out.append(np.r_[sim.vessel_state("ego").eta_n, ci.collision_count, ci.penetration_m, ci.time_s])
    return out


def test_chunked_steps_equal_single_steps_bit_for_bit_contacts_included():
    """step(25) integrates in one call and re-runs only near contacts: the same numbers as step(1)."""
    a, b = _into_the_wall(1)[24::25], _into_the_wall(25)
    assert len(a) == len(b) == 60
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    assert b[-1][3] > 0  # it did hit the quay


def test_core_worlds_are_independent_simulators():
    """A 3-world core equals 3 one-world simulators stepped alone (worlds do not see each other)."""
    scene = _channel()
    dyn = VesselDynamics(get_vessel("milliampere"))
    core = WorldCore(3, ["ego"], physics_dt=0.05)
    starts = [(60.0, 0.0, 0.0), (60.0, 0.0, 1.4), (120.0, -10.0, -1.0)]
    for b in range(3):
        core.set_world(b, WorldStatic.of(scene))
        core.set_vessel(b, 0, VesselSlot("ego", dyn, 1.5))
        core.reset_world(b, np.array([starts[b]]))
        core.thrust[b, :2] = 1.0
    core.step(600)
    for b in range(3):
        sim = Simulator(scene, [VesselSpec("ego", "milliampere", starts[b], air_draft_m=1.5)], physics_dt=0.05)
        sim.set_controls("ego", [1.0, 1.0], [0.5, 0.5])
        sim.step(600)
        np.testing.assert_array_equal(core.x[b, 0:6], sim.core.x[0, 0:6])
        assert core.info[b].collision_count == sim.collision_info("ego").collision_count
    assert core.hit[1] and core.info[1].semantic == SemanticClass.QUAY_WALL


def test_traffic_poses_honour_t0():
    """An object added at t0 is at its start pose at t0 (the vector env used to ignore t0_s)."""
    core = WorldCore(1, ["ego"], physics_dt=0.1)
    core.set_world(0, WorldStatic.of(_channel()))
    late = _boat("late", (100.0, 0.0, 0.5), 2.0, t0=5.0)
    core.set_traffic(0, [late])
    for t in (0.0, 5.0, 7.5):
        np.testing.assert_allclose(core.traffic_poses(np.array([0]), np.array([t]))[0, 0], late.pose_at(t))
    np.testing.assert_allclose(late.pose_at(5.0), late.eta0_n)


def test_scenario_file_sensors_are_attached():
    data = {
        "world": {"water": {"box": [0, 0, 200, 200, 0]}},
        "vessels": [{"name": "ego", "type": "milliampere", "sensors": [
            {"type": "gnss", "name": "gps"},
            {"type": "lidar", "name": "lidar", "NumberOfChannels": 2, "MeasurementsPerCycle": 16},
        ]}],
    }  # fmt: skip
    sim = Simulator.from_scenario(parse_scenario(data))
    assert set(sim.sensors("ego")) == {"gps", "lidar"}
    sim.step(300)  # past the GNSS start-up delay
    assert sim.sensors("ego")["gps"].data is not None and sim.sensors("ego")["lidar"].data is not None
    with pytest.raises(ValueError, match="sensors"):
        bad = {**data, "vessels": [{"type": "milliampere", "sensors": [{"type": "sonar"}]}]}
        Simulator.from_scenario(parse_scenario(bad))


def test_unknown_model_traffic_type_names_the_field_and_changes_nothing():
    sim = Simulator(_channel(), [VesselSpec("ego", "milliampere", (60.0, 0.0, 0.0))])
    ghost = TrafficObject(name="ghost", semantic=SemanticClass.VESSEL, motion="model", eta0_n=np.zeros(3),
                          speed_mps=1.0, length_m=5.0, beam_m=2.0, height_m=2.0, draft_m=0.5,
                          model_type="titanic")  # fmt: skip
    with pytest.raises(ValueError, match="traffic model_type: unknown vessel 'titanic'"):
        sim.add_traffic(ghost)
    assert sim.traffic == ()
    with pytest.raises(ValueError, match=r"vessels\[0\].type: unknown vessel"):
        Simulator(_channel(), [VesselSpec("ego", "titanic")])


def test_scene_physics_dt_and_mode_are_read_only():
    sim = Simulator(load_world("lake"), [VesselSpec("ego", "milliampere")])
    for name, value in (("scene", _channel()), ("physics_dt", 0.05), ("mode", "asvsim")):
        with pytest.raises(AttributeError):
            setattr(sim, name, value)
    # set_scene is the way to change the world, and it rebuilds the collider: the new quay stops the hull
    sim.set_scene(_channel(), default_start_n=np.array([100.0, 15.0, math.pi / 2]))
    sim.set_controls("ego", [1.0, 1.0], [0.5, 0.5])
    sim.step(1000)
    assert sim.collision_info("ego").semantic == SemanticClass.QUAY_WALL


def test_attach_sensor_needs_the_sensor_protocol():
    sim = Simulator(load_world("lake"), [VesselSpec("ego", "milliampere")])

    class NoUpdate:
        name, update_period_s = "x", 0.1

        def reset(self) -> None: ...

    with pytest.raises(ValueError, match="sensor_protocol.Sensor"):
        sim.attach_sensor("ego", NoUpdate())  # type: ignore[arg-type]
    assert sim.sensors("ego") == {}


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"n_worlds": 0}, "n_worlds"),
        ({"vessel_names": ["a", "a"]}, "vessel_names"),
        ({"physics_dt": 0.0}, "physics_dt"),
        ({"mode": "fast"}, "mode"),
        ({"collision_response": "bounce"}, "collision_response"),
    ],
)
def test_core_rejects_bad_settings_naming_the_field(kwargs, message):
    args = {"n_worlds": 2, "vessel_names": ["ego"], "physics_dt": 0.05, **kwargs}
    with pytest.raises(ValueError, match=message):
        WorldCore(args.pop("n_worlds"), args.pop("vessel_names"), **args)
