"""The parts recordings are built from, against the reference code they stand in for.

Each fast path (compiled kernels, the world-core sampler, the Foxglove messages built as bytes)
must give the values of the plain code: `frame.from_simulator`, `frame.hull_boxes`,
`panels.radar_rgb`, the SDK's own Foxglove messages decoded with the Foxglove schemas.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from sinks import Keep

from asvsim.sim import Simulator
from asvsim.viz import kernels
from asvsim.viz.frame import finite_rows, from_simulator, hull_boxes
from asvsim.viz.panels import radar_rgb
from asvsim.viz.sampling import FrameSampler


def assert_frames_equal(got, want) -> None:
    for f in dataclasses.fields(want):
        a, b = getattr(got, f.name), getattr(want, f.name)
        if f.name == "hulls":
            assert len(a) == len(b)
            for ha, hb in zip(a, b, strict=True):
                for g in dataclasses.fields(hb):
                    va, vb = getattr(ha, g.name), getattr(hb, g.name)
                    if isinstance(vb, np.ndarray):
                        np.testing.assert_array_equal(va, vb)
                    else:
                        assert va == vb, (hb.name, g.name)
        elif isinstance(b, np.ndarray) or isinstance(a, np.ndarray):
            np.testing.assert_array_equal(a, b, err_msg=f.name)
        else:
            assert a == b, f.name


@pytest.mark.parametrize("scenario", ["port", "lake"])
def test_the_sampler_gives_from_simulators_frames_while_vessels_move_and_buoys_stay(scenario):
    sim = Simulator.from_scenario(scenario, seed=0)
    ego = sim.vessel_names[0]
    sim.set_controls(ego, 0.9, 0.6)
    sampler = FrameSampler(sim, ego)
    plan = np.array([[1.0, 2.0], [3.0, 4.0]])
    for k in range(6):
        got = sampler.frame(plan_n=plan, notes={"k": str(k)})
        want = from_simulator(sim, ego, plan_n=plan, notes={"k": str(k)})
        assert_frames_equal(got, want)
        sim.step(40)
    assert len(got.hulls) == len(sim.dynamic_objects())
    with_trail = sampler.frame(trail=lambda x, y: np.array([[x, y]]))
    np.testing.assert_array_equal(with_trail.trail_n, [sim.vessel_state(ego).eta_n[:2]])


def test_the_sampler_of_a_stopped_ego_keeps_its_hull_and_follows_a_new_pose():
    sim = Simulator.from_scenario("port", seed=0)
    ego = sim.vessel_names[0]
    sampler = FrameSampler(sim, ego)
    first = sampler.hulls()
    assert sampler.hulls()[0] is first[0]  # nothing moved: the same object
    x, y, psi = sim.vessel_state(ego).eta_n
    sim.set_pose(ego, x + 5.0, y, psi + 0.5)
    moved = sampler.hulls()
    assert moved[0] is not first[0]
    np.testing.assert_array_equal(moved[0].footprint_n, sim.dynamic_objects()[0].footprint_n)


def test_radar_picture_kernel_equals_radar_rgb_on_every_display_shape():
    rng = np.random.default_rng(5)
    shapes = (((1024, 1024), 0.02), ((1024, 1024), 0.9), ((512, 512), 0.3), ((300, 200), 0.5),
              ((1000, 1000), 0.02), ((2048, 1024), 0.05), ((1024, 1024), 0.0))  # fmt: skip
    for shape, density in shapes:
        img = np.where(rng.random(shape) < density, rng.uniform(-0.2, 1.3, shape), 0.0).astype(np.float32)
        img.flat[:4] = (np.nan, np.inf, -np.inf, 1.0)
        np.testing.assert_array_equal(kernels.radar_picture(img), radar_rgb(img), err_msg=str(shape))
    rgb = rng.integers(0, 255, (1024, 1024, 3)).astype(np.uint8)
    np.testing.assert_array_equal(kernels.radar_picture(rgb), radar_rgb(rgb))


def test_hull_boxes_kernel_equals_hull_boxes_for_the_port_hulls_and_odd_outlines():
    from asvsim.world.scene import SceneObject, SemanticClass

    sim = Simulator.from_scenario("port", seed=0)
    sim.set_controls(sim.vessel_names[0], 0.9, 0.6)
    odd = (SceneObject(90, "tri", SemanticClass.BUOY, np.array([[0.0, 0.0], [3.0, 1.0], [1.0, 4.0]]), 0.5, 0.2),
           SceneObject(91, "sq", SemanticClass.PIER, np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]),
                       -1.0, 3.0))  # fmt: skip
    for _ in range(4):
        hulls = sim.dynamic_objects() + odd
        got, want = kernels.hull_boxes(hulls), hull_boxes(hulls)
        np.testing.assert_allclose(got.centre_n, want.centre_n, rtol=0, atol=1e-12)
        np.testing.assert_allclose(got.size_m, want.size_m, rtol=0, atol=1e-12)
        np.testing.assert_allclose(got.psi_rad, want.psi_rad, rtol=0, atol=1e-12)
        sim.step(60)
    empty = kernels.hull_boxes(())
    assert empty.centre_n.shape == (0, 3) and empty.psi_rad.shape == (0,)


def test_packed_points_are_the_finite_rows_as_float32_and_class_records():
    rng = np.random.default_rng(2)
    pts = rng.normal(0.0, 50.0, (4096, 3))
    pts[rng.random(4096) < 0.7] = np.nan
    pts[3, 1], pts[4, 2] = np.inf, -np.inf
    sem = rng.integers(0, 14, 4096).astype(np.uint8)
    rec = np.frombuffer(kernels.packed_points(pts, sem), dtype=kernels.POINT)
    ok = finite_rows(pts)
    assert len(rec) == ok.sum() and not ok[3] and not ok[4]
    np.testing.assert_array_equal(rec["p"], pts[ok].astype(np.float32))
    np.testing.assert_array_equal(rec["s"], sem[ok])
    assert (rec["pad"] == 0).all()
    assert kernels.packed_points(np.full((5, 3), np.nan), np.zeros(5, np.uint8)) == b""


def test_frame_text_is_codecs_frame_json_text_for_moving_and_kept_hulls():
    import json

    from asvsim.viz.codec import frame_json_text, frame_to_json
    from asvsim.viz.frame_json import FrameText

    sim = Simulator.from_scenario("port", seed=0)
    ego = sim.vessel_names[0]
    sim.set_controls(ego, 0.9, 0.6)
    sampler, text = FrameSampler(sim, ego), FrameText(keep=4)  # a small store: entries are dropped too
    for k in range(8):
        f = sampler.frame(plan_n=np.array([[0.0, 1.0]]), notes={"n": str(k)})
        got = text(f)
        assert got == frame_json_text(f)
        assert json.loads(got) == frame_to_json(f)
        sim.step(30)


def test_hull_footprints_are_hull_footprint_of_each_size_and_pose_bit_for_bit():
    from asvsim.world.scene import hull_footprint, hull_footprints

    rng = np.random.default_rng(7)
    sizes = [(float(a), float(b)) for a, b in rng.uniform(0.5, 80.0, (40, 2))] + [(3, 1)]
    eta = np.c_[rng.uniform(-3e3, 3e3, (41, 2)), rng.uniform(-20.0, 20.0, 41)]
    for shape in ("hull", "box"):
        got = hull_footprints(sizes, eta, shape)
        want = np.stack([hull_footprint(lb[0], lb[1], e, shape) for lb, e in zip(sizes, eta, strict=True)])
        np.testing.assert_array_equal(got, want)
    with pytest.raises(ValueError, match="length and beam"):
        hull_footprints([(1.0, 0.0)], eta[:1])


def test_the_sampler_poses_are_the_cores_traffic_poses_and_ids():
    from asvsim.viz.sampling import _traffic_pose

    sim = Simulator.from_scenario("port", seed=0)
    core, sampler = sim.core, FrameSampler(sim, sim.vessel_names[0])
    for _ in range(3):
        t = core.time_s(0)
        for o in core.traffic[0]:
            np.testing.assert_array_equal(_traffic_pose(core, o, t), core.traffic_pose(0, o, t))
        assert {k: v[0] for k, v in sampler._ids().items()} == core.dynamic_ids(0)
        sim.step(50)


def test_moved_hull_text_is_hull_text_for_ships_buoys_holes_and_odd_numbers():
    import json

    from asvsim.viz.frame_json import hull_text, moved_hull_text, points_text
    from asvsim.world.scene import SceneObject, SemanticClass

    sim = Simulator.from_scenario("port", seed=0)
    sim.set_controls(sim.vessel_names[0], 0.9, 0.6)
    ring = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0]])
    odd = (SceneObject(7, 'q"uay', SemanticClass.PIER, ring * 1e-7, -2.5, 1e300, static=True),
           SceneObject(8, "nan", SemanticClass.BUOY, np.array([[np.nan, 1.0], [np.inf, -np.inf], [1.0, 2.0]]), 0, 1),
           SceneObject(9, "holed", SemanticClass.PIER, ring, 0.0, 1.0, holes_n=(ring[::-1] * 0.5,)),
           SceneObject(10, "ints", SemanticClass.BUOY, np.array([[1, 2], [3, 4], [5, 6]]), -1, 2),
           SceneObject(11, "none", SemanticClass.BUOY, np.zeros((0, 2)), -1.0, 2.0))  # fmt: skip
    for _ in range(3):
        for h in sim.dynamic_objects() + odd:
            assert moved_hull_text(h) == hull_text(h), h.name
        sim.step(40)
    rows = [[1.5, -2.25], [1e-9, 123456.789012345], [-0.0, 1e22]]
    assert points_text(np.array(rows)) == json.dumps(rows)
    assert points_text(np.zeros((0, 2))) is None and points_text(np.array([[1.0, np.nan]])) is None
    assert points_text(np.array([[1.0, np.inf]])) is None and points_text(np.ones((2, 3))) is None
    assert points_text(np.array([[1, 2]])) is None  # not float64


def test_the_recorders_trail_is_the_last_positions_and_frames_keep_theirs(monkeypatch):
    from asvsim.viz import recorder

    monkeypatch.setattr(recorder, "TRAIL_FRAMES", 3)
    sim = Simulator.from_scenario("port", seed=0)
    ego = sim.vessel_names[0]
    sim.set_controls(ego, 0.9, 0.6)
    keep = Keep()
    caps = keep.captures
    rec = recorder.RunRecorder(sim, [keep], rate_hz=10.0, background=False)
    seen = []
    for _ in range(17):  # the buffer (2 x 3 rows) is replaced several times
        seen.append(sim.vessel_state(ego).eta_n[:2].copy())
        rec.capture()
        sim.step(rec.steps_to_next_frame())
    rec.flush()  # the sinks on the recording thread get the captures in groups
    assert len(caps) == 17
    for k, cap in enumerate(caps):
        np.testing.assert_array_equal(cap.frame.trail_n, np.array(seen[max(0, k - 2) : k + 1]))
        assert not cap.frame.trail_n.flags.writeable


def test_the_rerun_vessels_fill_mode_is_the_solid_of_the_name():
    import rerun as rr

    by_name = rr.components.FillModeBatch(["solid"] * 3).as_arrow_array()
    assert rr.components.FillModeBatch([rr.components.FillMode.Solid] * 3).as_arrow_array() == by_name


def test_rrd_half_sizes_and_lidar_class_ids_made_at_send_are_the_captures(tmp_path):
    from rerun.chunk import RrdReader

    from asvsim.sensors.lidar.config import LidarCfg
    from asvsim.sensors.lidar.sensor import Lidar
    from asvsim.viz.recorder import RunRecorder
    from asvsim.viz.rerun_sink import RerunSink

    sim = Simulator.from_scenario("port", seed=0)
    ego = sim.vessel_names[0]
    sim.attach_sensor(ego, Lidar(LidarCfg()))
    sim.set_controls(ego, 0.9, 0.6)
    keep = Keep()
    caps = keep.captures
    path = tmp_path / "run.rrd"
    rec = RunRecorder(sim, [RerunSink(sim.scene, save_path=path, batch=4), keep], rate_hz=10.0)
    for _ in range(10):
        rec.capture()
        sim.step(rec.steps_to_next_frame())
    rec.close()

    def rows(entity: str, component: str) -> list:
        out = []
        for chunk in RrdReader(str(path)).store().stream():
            rb = chunk.to_record_batch()
            if chunk.entity_path == entity and component in rb.schema.names and "sim_time" in rb.schema.names:
                out += rb.column(component).to_pylist()
        return out

    half = rows("/world/vessels", "Boxes3D:half_sizes")
    assert len(half) == len(caps)
    for got, cap in zip(half, caps, strict=True):
        np.testing.assert_array_equal(np.asarray(got, np.float32), (0.5 * cap.boxes.size_m).astype(np.float32))
    classes = rows(f"/world/{ego}/lidar", "Points3D:class_ids")
    scans = [c for k, c in enumerate(caps) if c.lidar is not None and (k == 0 or c.lidar is not caps[k - 1].lidar)]
    assert len(classes) == len(scans) > 0
    for got, cap in zip(classes, scans, strict=True):
        want = np.frombuffer(cap.lidar_packed, dtype=kernels.POINT)["s"].astype(np.uint16)
        np.testing.assert_array_equal(np.asarray(got, np.uint16), want)


class _ListSink:
    def __init__(self, fail_at: int | None = None, gate=None) -> None:
        self.got: list = []
        self.closed = False
        self.fail_at, self.gate = fail_at, gate

    def write(self, cap) -> None:
        if self.gate is not None:
            self.gate.wait(5.0)
        if len(self.got) == self.fail_at:
            raise RuntimeError("sink failed")
        self.got.append(cap)

    def close(self) -> None:
        self.closed = True


def test_the_writer_hands_every_capture_over_in_order_and_raises_a_sinks_error():
    from asvsim.viz.recorder import _Writer

    sinks = [_ListSink(), _ListSink()]
    w = _Writer(sinks, depth=3, batch=2)
    for k in range(7):  # the last group (one capture) goes over at close
        w.put(k)
    w.close()
    assert all(s.got == list(range(7)) and s.closed for s in sinks)
    bad = _ListSink(fail_at=2)
    w = _Writer([bad], depth=8, batch=4)
    for k in range(5):
        w.put(k)
    with pytest.raises(RuntimeError, match="sink failed"):
        w.close()
    assert bad.got == [0, 1] and bad.closed


def test_the_writers_put_waits_while_depth_captures_are_not_written():
    import threading

    from asvsim.viz.recorder import _Writer

    gate = threading.Event()
    sink = _ListSink(gate=gate)
    w = _Writer([sink], depth=2, batch=1)
    w.put(0)  # being written (held by the gate)
    w.put(1)
    third = threading.Thread(target=w.put, args=(2,))
    third.start()
    third.join(0.2)
    assert third.is_alive()  # two captures in flight: the third waits
    gate.set()
    third.join(5.0)
    assert not third.is_alive()
    w.close()
    assert sink.got == [0, 1, 2]


class _ThreadSink(_ListSink):
    """Notes the thread of every write and counts flushes."""

    def __init__(self, overlaps: bool | None = None, fail_at: int | None = None) -> None:
        super().__init__(fail_at=fail_at)
        if overlaps is not None:
            self.overlaps = overlaps
        self.threads: set[int] = set()
        self.flushes = 0

    def write(self, cap) -> None:
        import threading

        self.threads.add(threading.get_ident())
        super().write(cap.frame.time_s)

    def flush(self) -> None:
        self.flushes += 1


def _recorded(sinks, samples: int = 9, **kw):
    sim = Simulator.from_scenario("port", seed=0)
    sim.set_controls(sim.vessel_names[0], 0.8, 0.5)
    from asvsim.viz.recorder import RunRecorder

    rec = RunRecorder(sim, sinks, rate_hz=10.0, **kw)
    times = []
    for _ in range(samples):
        times.append(float(sim.time_s))
        rec.capture()
        sim.step(rec.steps_to_next_frame())
    return rec, times


def test_sinks_that_overlap_write_on_a_background_thread_the_others_on_the_recording_thread():
    import threading

    here = threading.get_ident()
    inline, plain, behind = _ThreadSink(overlaps=False), _ThreadSink(), _ThreadSink(overlaps=True)
    rec, times = _recorded([inline, plain, behind])
    rec.flush()
    # After flush every capture is written, the recording goes on.
    assert inline.got == plain.got == behind.got == times
    assert inline.flushes == plain.flushes == behind.flushes == 1
    rec.close()
    assert inline.threads == plain.threads == {here}
    assert len(behind.threads) == 1 and here not in behind.threads
    assert inline.closed and plain.closed and behind.closed
    # Forced one way or the other.
    a, b = _ThreadSink(), _ThreadSink(overlaps=True)
    rec, _ = _recorded([a, b], background=False)
    rec.close()
    assert a.threads == b.threads == {here}
    a, b = _ThreadSink(), _ThreadSink(overlaps=True)
    rec, _ = _recorded([a, b], background=True)
    rec.close()
    assert here not in a.threads | b.threads and a.got == b.got
    with pytest.raises(ValueError, match="background"):
        _recorded([_ThreadSink()], samples=0, background="yes")


def test_a_failing_background_sink_still_lets_the_recording_thread_sinks_finish_their_files():
    """The error comes back in a later capture or in close; close still finishes every sink."""
    from asvsim.viz.recorder import RunRecorder

    sim = Simulator.from_scenario("port", seed=0)
    inline, behind = _ThreadSink(), _ThreadSink(overlaps=True, fail_at=3)
    rec = RunRecorder(sim, [inline, behind], rate_hz=10.0)
    for _ in range(12):
        try:
            rec.capture()
        except RuntimeError as exc:
            assert "sink failed" in str(exc)
            break
        sim.step(rec.steps_to_next_frame())
    with pytest.raises(RuntimeError, match="sink failed"):
        rec.close()
    assert inline.closed and behind.closed
    assert behind.got == inline.got[:3] and len(inline.got) >= 3


def test_flush_without_sinks_waits_for_the_writer_only():
    behind = _ThreadSink(overlaps=True)
    rec, times = _recorded([behind])
    rec.flush(sinks=False)
    assert behind.got == times and behind.flushes == 0
    rec.close()


def test_sinks_on_the_recording_thread_get_the_captures_in_groups_in_order():
    from asvsim.viz.recorder import INLINE_BATCH

    sink = _ThreadSink()
    rec, times = _recorded([sink], samples=INLINE_BATCH - 1)
    assert sink.got == []  # held until a group is full
    rec.capture()  # the group's last: written
    assert len(sink.got) == INLINE_BATCH and sink.got[: len(times)] == times
    rec.sim.step(rec.steps_to_next_frame())
    rec.capture()
    assert len(sink.got) == INLINE_BATCH
    rec.close()  # the rest, then closed
    assert len(sink.got) == INLINE_BATCH + 1 and sink.closed
    assert sink.got == sorted(sink.got)


def test_radar_pictures_made_beside_the_simulation_are_the_captures_own():
    """The picture thread's radar picture and JPEG equal `kernels.radar_picture` and `jpeg_bytes` of the frame."""
    from asvsim.cli.bench.video import port_sim
    from asvsim.viz.recorder import RunRecorder, jpeg_bytes

    sim = port_sim()  # with a radar
    keep = Keep()
    keep.uses_radar_jpeg = True  # as McapSink: the JPEG made on the picture thread too
    rec = RunRecorder(sim, [keep], rate_hz=10.0)
    for _ in range(40):
        rec.capture()
        sim.step(rec.steps_to_next_frame())
    rec.close()
    with_radar = [c for c in keep.captures if c.radar is not None]
    assert len({id(c.radar) for c in with_radar}) >= 2  # the antenna turned at least once
    for a, b in zip(with_radar, with_radar[1:], strict=False):
        assert (a.radar_products is b.radar_products) == (a.radar is b.radar)  # one picture per radar image
    for c in with_radar[:: max(1, len(with_radar) // 6)]:
        assert c.radar_products is not None and c.radar_products.result()[1] is not None
        want = kernels.radar_picture(c.frame.radar_image)
        np.testing.assert_array_equal(c.radar_picture, want)
        assert c.radar_jpeg == jpeg_bytes(want)
