"""Recordings (issue 14 §2): the MCAP reads back with the `mcap` reader with the expected topics,
schemas and message counts and replays into a video; the `.rrd` reads back with the Rerun SDK
with the expected entity paths."""

from __future__ import annotations

from pathlib import Path

import av
import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory
from sinks import Keep

from asvsim.sensors.lidar.config import LidarCfg
from asvsim.sensors.lidar.sensor import Lidar
from asvsim.sim import Simulator
from asvsim.viz.mcap_sink import McapSink, read_topics
from asvsim.viz.recorder import RunRecorder
from asvsim.viz.replay import RecordingError, mcap_frames, replay_to_video
from asvsim.viz.rerun_sink import RerunSink, rrd_entity_paths

RUN_S = 2.0
RATE_HZ = 5.0
SAMPLES = int(RUN_S * RATE_HZ) + 1  # t = 0, 0.2, ..., 2.0 s


def record(tmp: Path, sinks) -> Simulator:
    sim = Simulator.from_scenario("port", seed=0)
    ego = sim.vessel_names[0]
    sim.attach_sensor(ego, Lidar(LidarCfg()))
    sim.set_controls(ego, 0.9, 0.6)
    rec = RunRecorder(sim, sinks(sim), rate_hz=RATE_HZ)
    rec.capture()
    while sim.time_s < RUN_S - 1e-9:
        sim.step(rec.steps_to_next_frame())
        rec.capture()
    rec.close()
    assert rec.captures == SAMPLES
    return sim


@pytest.fixture(scope="module")
def mcap_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("mcap")
    path = tmp / "run.mcap"
    sim = record(tmp, lambda s: [McapSink(s.scene, path)])
    return path, sim


def test_mcap_topics_schemas_and_counts(mcap_run):
    path, sim = mcap_run
    ego = sim.vessel_names[0]
    topics = read_topics(path)
    expected = {
        "/tf_static": ("foxglove.FrameTransforms", 1),
        "/scene/static": ("foxglove.SceneUpdate", 1),
        "/asvsim/scene": ("asvsim.Scene", 1),
        "/tf": ("foxglove.FrameTransforms", SAMPLES),
        "/scene/vessels": ("foxglove.SceneUpdate", SAMPLES),
        f"/{ego}/pose": ("foxglove.PoseInFrame", SAMPLES),
        "/asvsim/frame": ("asvsim.Frame", SAMPLES),
    }
    for topic, value in expected.items():
        assert topics[topic] == value, topic
    schema, n_lidar = topics[f"/{ego}/lidar"]
    assert schema == "foxglove.PointCloud" and 1 <= n_lidar <= SAMPLES  # each scan once


def test_mcap_messages_decode_to_the_simulated_values(mcap_run):
    path, sim = mcap_run
    ego = sim.vessel_names[0]
    poses = []
    with open(path, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        for _s, channel, msg, decoded in reader.iter_decoded_messages(topics=[f"/{ego}/pose", f"/{ego}/lidar"]):
            if channel.topic.endswith("/pose"):
                poses.append((msg.log_time, decoded.pose.position.x, decoded.pose.position.y))
            else:
                assert decoded.point_stride == 16 and len(decoded.data) % 16 == 0
                pts = np.frombuffer(decoded.data, dtype=[("p", "<f4", 3), ("s", "u1"), ("pad", "u1", 3)])
                assert np.isfinite(pts["p"]).all() and len(pts) > 0
    assert [t for t, _, _ in poses] == [int(round(k / RATE_HZ * 1e9)) for k in range(SAMPLES)]
    final = sim.vessel_state(ego).eta_n
    assert poses[-1][1:] == pytest.approx((final[0], final[1]), abs=1e-6)


def test_mcap_replays_into_a_video(mcap_run, tmp_path: Path):
    path, sim = mcap_run
    scene, frames = mcap_frames(path)
    assert scene.geometry_hash() == sim.scene.geometry_hash()
    first = next(frames)
    assert first.time_s == 0.0 and first.ego_name == sim.vessel_names[0]
    n = replay_to_video(path, tmp_path / "replay.mp4", size=(640, 360))
    assert n == SAMPLES
    with av.open(str(tmp_path / "replay.mp4")) as c:
        decoded = [f for f in c.decode(video=0)]
    assert len(decoded) == SAMPLES and (decoded[0].width, decoded[0].height) == (640, 360)


def test_replay_refuses_what_is_not_an_asvsim_recording(tmp_path: Path):
    with pytest.raises(RecordingError, match="does not exist"):
        mcap_frames(tmp_path / "none.mcap")
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file at all")
    with pytest.raises(RecordingError, match="not a readable MCAP"):
        mcap_frames(junk)


def test_mcap_does_not_overwrite_a_file(tmp_path: Path):
    p = tmp_path / "keep.mcap"
    p.write_bytes(b"mine")
    sim = Simulator.from_scenario("lake", seed=0)
    with pytest.raises(ValueError, match="exists"):
        McapSink(sim.scene, p)
    assert p.read_bytes() == b"mine"


def test_rrd_reads_back_with_the_expected_entity_paths(tmp_path: Path):
    path = tmp_path / "run.rrd"
    sim = record(tmp_path, lambda s: [RerunSink(s.scene, save_path=path)])
    ego = sim.vessel_names[0]
    paths = rrd_entity_paths(path)
    for entity in ("/world", "/world/vessels", f"/world/{ego}/lidar", f"/world/{ego}/trail",
                   f"/plots/{ego}/motion", f"/plots/{ego}/commands", "/world/static/land",
                   "/world/static/water"):  # fmt: skip
        assert entity in paths, (entity, sorted(paths))


# ---- content: what the recordings hold at each sample equals what the simulator had then -------------


def rrd_rows(path: Path, entity: str, component: str) -> list[tuple[float, object]]:
    """(sim_time s, value) of every row of `component` under `entity`, in time order."""
    from rerun.chunk import RrdReader

    rows = []
    for chunk in RrdReader(str(path)).store().stream():
        if chunk.entity_path != entity:
            continue
        rb = chunk.to_record_batch()
        if component not in rb.schema.names or "sim_time" not in rb.schema.names:
            continue
        times = rb.column("sim_time").to_pylist()
        rows += [(t.total_seconds(), v) for t, v in zip(times, rb.column(component).to_pylist(), strict=True)]
    return sorted(rows, key=lambda r: r[0])


def rich_sim() -> Simulator:
    """The port with a LiDAR, cameras (RGB, depth, segmentation), GNSS and IMU on the ego."""
    from asvsim.sensors.camera.sensor import CameraSensor
    from asvsim.sensors.gnss.sensor import Gnss
    from asvsim.sensors.imu.sensor import Imu

    sim = Simulator.from_scenario("port", seed=0)
    ego = sim.vessel_names[0]
    sim.attach_sensor(ego, Lidar(LidarCfg()))
    sim.attach_sensor(ego, CameraSensor(width=64, height=48, capture_on_update=True, update_period_s=0.5))
    sim.attach_sensor(ego, Gnss())
    sim.attach_sensor(ego, Imu())
    sim.set_controls(ego, 0.9, 0.6)
    return sim


def record_sim(sim: Simulator, sinks, waypoints_n=None) -> Keep:
    keep = Keep()
    rec = RunRecorder(sim, [*sinks, keep], rate_hz=RATE_HZ, waypoints_n=waypoints_n)
    rec.capture(values={"v_mps": 1.5})
    while sim.time_s < RUN_S - 1e-9:
        sim.step(rec.steps_to_next_frame())
        rec.capture(values={"v_mps": 1.5})
    rec.close()
    return keep


@pytest.fixture(scope="module")
def rich_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("rich")
    sim = rich_sim()
    ego = sim.vessel_names[0]
    start = sim.vessel_state(ego).eta_n[:2]
    waypoints = np.array([start + (0.5, 0.0), start + (60.0, 0.0)])  # the first is reached at once
    keep = record_sim(sim, [McapSink(sim.scene, tmp / "run.mcap"), RerunSink(sim.scene, save_path=tmp / "run.rrd")],
                      waypoints_n=waypoints)  # fmt: skip
    return tmp, sim, keep


def test_rrd_rows_have_the_sample_times_and_values_of_the_captures(rich_run):
    from asvsim.viz.frame import hull_boxes

    tmp, sim, keep = rich_run
    ego = sim.vessel_names[0]
    caps = keep.captures
    times = [c.frame.time_s for c in caps]
    assert times == pytest.approx([k / RATE_HZ for k in range(SAMPLES)], abs=1e-9)
    rrd = tmp / "run.rrd"
    boxes = rrd_rows(rrd, "/world/vessels", "Boxes3D:centers")
    assert [t for t, _ in boxes] == pytest.approx(times, abs=1e-9)
    quats = rrd_rows(rrd, "/world/vessels", "Boxes3D:quaternions")
    for (_, got), (_, q), cap in zip(boxes, quats, caps, strict=True):
        want = hull_boxes(cap.frame.hulls)
        np.testing.assert_allclose(np.asarray(got), want.centre_n, atol=1e-3)  # float32
        half = 0.5 * want.psi_rad
        np.testing.assert_allclose(np.asarray(q), np.c_[0 * half, 0 * half, np.sin(half), np.cos(half)], atol=1e-6)
    motion = rrd_rows(rrd, f"/plots/{ego}/motion", "Scalars:scalars")
    assert [t for t, _ in motion] == pytest.approx(times, abs=1e-9)
    for (_, got), cap in zip(motion, caps, strict=True):
        f = cap.frame
        want = [f.speed_over_ground_mps, np.degrees(f.ego_eta_n[2]) % 360.0, np.degrees(f.ego_nu_b[2])]
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
    scans = rrd_rows(rrd, f"/world/{ego}/lidar", "Points3D:positions")
    new_scans = [c for k, c in enumerate(caps) if c.lidar is not None and (k == 0 or c.lidar is not caps[k - 1].lidar)]
    assert [t for t, _ in scans] == pytest.approx([c.frame.time_s for c in new_scans], abs=1e-9)
    for (_, got), cap in zip(scans, new_scans, strict=True):
        pts = np.asarray(cap.lidar.points_n)[0].reshape(-1, 3)
        np.testing.assert_allclose(np.asarray(got), pts[np.isfinite(pts).all(axis=1)], atol=1e-3)
    planner = rrd_rows(rrd, f"/plots/{ego}/planner/v_mps", "Scalars:scalars")
    assert [v for _, v in planner] == [[1.5]] * SAMPLES


def test_rrd_has_camera_depth_segmentation_gnss_imu_and_events(rich_run):
    tmp, sim, keep = rich_run
    ego = sim.vessel_names[0]
    rrd = tmp / "run.rrd"
    paths = rrd_entity_paths(rrd)
    cams = {name for c in keep.captures for name in c.cameras}
    assert cams, "the camera sensor captured nothing"
    for name in cams:
        for kind in ("rgb", "depth", "segmentation"):
            assert f"/camera/{ego}/{name}/{kind}" in paths, (name, kind, sorted(paths))
    for entity in (f"/plots/{ego}/gnss", f"/plots/{ego}/imu/gyro", f"/plots/{ego}/imu/accel", "/events",
                   "/world/events", f"/plots/{ego}/planner/cross_track_m"):  # fmt: skip
        assert entity in paths, (entity, sorted(paths))
    texts = [v for _, v in rrd_rows(rrd, "/events", "TextLog:text")]
    assert ["waypoint 0 reached"] in texts
    # the segmentation holds semantic classes: water (1) and sky (2) at least, nothing outside the enum
    from asvsim.world.scene import SemanticClass

    name = sorted(cams)[0]
    seg = rrd_rows(rrd, f"/camera/{ego}/{name}/segmentation", "SegmentationImage:buffer")
    assert seg
    values = set(np.frombuffer(bytes(seg[-1][1][0]), np.uint16).tolist())  # one buffer of uint16 class ids
    assert {int(SemanticClass.WATER), int(SemanticClass.SKY)} <= values <= {int(c) for c in SemanticClass}


def test_mcap_rows_have_the_sample_times_and_values_of_the_captures(rich_run):
    from asvsim.viz.frame import hull_boxes

    tmp, sim, keep = rich_run
    ego = sim.vessel_names[0]
    caps = keep.captures
    got: dict[str, list] = {}
    with open(tmp / "run.mcap", "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        for _s, channel, msg, decoded in reader.iter_decoded_messages(
            topics=[f"/{ego}/pose", "/scene/vessels", f"/{ego}/lidar", f"/{ego}/gnss", "/events"]
        ):
            got.setdefault(channel.topic, []).append((msg.log_time * 1e-9, decoded))
    times = [c.frame.time_s for c in caps]
    assert [t for t, _ in got[f"/{ego}/pose"]] == pytest.approx(times, abs=1e-9)
    for (_, pose), cap in zip(got[f"/{ego}/pose"], caps, strict=True):
        assert (pose.pose.position.x, pose.pose.position.y) == pytest.approx(tuple(cap.frame.ego_eta_n[:2]), abs=1e-12)
    for (_, upd), cap in zip(got["/scene/vessels"], caps, strict=True):
        centres = [(c.pose.position.x, c.pose.position.y, c.pose.position.z) for c in upd.entities[0].cubes]
        np.testing.assert_allclose(centres, hull_boxes(cap.frame.hulls).centre_n, atol=1e-12)
    n_points = [len(d.data) // 16 for _, d in got[f"/{ego}/lidar"]]
    new_scans = [c for k, c in enumerate(caps) if c.lidar is not None and (k == 0 or c.lidar is not caps[k - 1].lidar)]
    want = [int(np.isfinite(np.asarray(c.lidar.points_n)[0].reshape(-1, 3)).all(axis=1).sum()) for c in new_scans]
    assert n_points == want
    assert got[f"/{ego}/gnss"], "no location fix"
    assert any(d.message == "waypoint 0 reached" for _, d in got["/events"])


def test_frame_json_text_is_the_frame_json_value_also_when_its_hulls_repeat():
    import json

    from asvsim.viz.codec import frame_json_text, frame_to_json
    from asvsim.viz.frame import from_simulator

    sim = Simulator.from_scenario("port", seed=0)
    sim.set_controls(sim.vessel_names[0], 0.9, 0.6)
    for _ in range(3):  # the buoys repeat from the second frame on, the vessels move
        f = from_simulator(sim)
        assert json.loads(frame_json_text(f)) == frame_to_json(f)
        sim.step(50)


def test_mcap_bulk_built_messages_hold_the_captures_arrays(rich_run):
    """Transforms, cubes (pose, size, colour), point clouds and frames, decoded with the file's schemas."""
    import json
    import math

    from asvsim.viz import palette
    from asvsim.viz.codec import frame_to_json
    from asvsim.viz.frame import hull_boxes

    tmp, sim, keep = rich_run
    ego = sim.vessel_names[0]
    caps = keep.captures
    got: dict[str, list] = {}
    with open(tmp / "run.mcap", "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        for _s, channel, msg, decoded in reader.iter_decoded_messages(
            topics=["/tf", "/scene/vessels", f"/{ego}/lidar"]
        ):
            got.setdefault(channel.topic, []).append((msg.log_time, decoded))
        fh.seek(0)
        frames = [json.loads(msg.data) for _s, _c, msg in make_reader(fh).iter_messages(topics=["/asvsim/frame"])]
    for (ns, tf), cap in zip(got["/tf"], caps, strict=True):
        (t,) = tf.transforms
        x, y, psi = cap.frame.ego_eta_n
        assert ns == int(round(cap.frame.time_s * 1e9)) and (t.timestamp.seconds * 10**9 + t.timestamp.nanos) == ns
        assert (t.parent_frame_id, t.child_frame_id) == ("world_ned", ego)
        assert (t.translation.x, t.translation.y, t.translation.z) == (x, y, 0.0)
        assert (t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w) == (0.0, 0.0, math.sin(psi / 2),
                                                                            math.cos(psi / 2))  # fmt: skip
    for (_, upd), cap in zip(got["/scene/vessels"], caps, strict=True):
        want = hull_boxes(cap.frame.hulls)
        cubes = upd.entities[0].cubes
        assert len(cubes) == len(cap.frame.hulls)
        np.testing.assert_allclose([(c.size.x, c.size.y, c.size.z) for c in cubes], want.size_m, rtol=0, atol=1e-12)
        np.testing.assert_allclose([(c.pose.orientation.z, c.pose.orientation.w) for c in cubes],
                                   np.c_[np.sin(want.psi_rad / 2), np.cos(want.psi_rad / 2)], rtol=0, atol=1e-12)
        colours = [palette.EGO if h.name == ego else palette.class_colour(h.semantic) for h in cap.frame.hulls]
        np.testing.assert_array_equal([(c.color.r, c.color.g, c.color.b, c.color.a) for c in cubes],
                                      [(r / 255, g / 255, b / 255, 1.0) for r, g, b in colours])  # fmt: skip
    new_scans = [c for k, c in enumerate(caps) if c.lidar is not None and (k == 0 or c.lidar is not caps[k - 1].lidar)]
    assert len(got[f"/{ego}/lidar"]) == len(new_scans)
    for (_, cloud), cap in zip(got[f"/{ego}/lidar"], new_scans, strict=True):
        pts = np.asarray(cap.lidar.points_n)[0].reshape(-1, 3)
        ok = np.isfinite(pts).all(axis=1)
        rec = np.frombuffer(cloud.data, dtype=[("p", "<f4", 3), ("s", "u1"), ("pad", "u1", 3)])
        np.testing.assert_array_equal(rec["p"], pts[ok].astype(np.float32))
        np.testing.assert_array_equal(rec["s"], np.asarray(cap.lidar.semantic)[0].reshape(-1)[ok])
    assert len(frames) == len(caps)
    for d, cap in zip(frames, caps, strict=True):
        assert d == frame_to_json(cap.frame)


def test_rrd_trail_and_lidar_classes_are_the_captures(rich_run):
    from asvsim.viz.rerun_sink import TRAIL_EVERY

    tmp, sim, keep = rich_run
    ego = sim.vessel_names[0]
    caps = keep.captures
    rrd = tmp / "run.rrd"
    trails = rrd_rows(rrd, f"/world/{ego}/trail", "LineStrips3D:strips")
    logged = [c for k, c in enumerate(caps) if k % TRAIL_EVERY == 0 and len(c.frame.trail_n) > 1]
    assert [t for t, _ in trails] == pytest.approx([c.frame.time_s for c in logged], abs=1e-9)
    for (_, strips), cap in zip(trails, logged, strict=True):
        (strip,) = strips
        np.testing.assert_allclose(np.asarray(strip), np.c_[cap.frame.trail_n, np.zeros(len(cap.frame.trail_n))],
                                   rtol=0, atol=1e-4)  # float32 in the file
    classes = rrd_rows(rrd, f"/world/{ego}/lidar", "Points3D:class_ids")
    new_scans = [c for k, c in enumerate(caps) if c.lidar is not None and (k == 0 or c.lidar is not caps[k - 1].lidar)]
    for (_, got), cap in zip(classes, new_scans, strict=True):
        pts = np.asarray(cap.lidar.points_n)[0].reshape(-1, 3)
        np.testing.assert_array_equal(got, np.asarray(cap.lidar.semantic)[0].reshape(-1)[np.isfinite(pts).all(axis=1)])


def test_mcap_camera_gnss_and_events_hold_the_captures_values(rich_run):
    import io

    from PIL import Image

    tmp, sim, keep = rich_run
    ego = sim.vessel_names[0]
    caps = keep.captures
    cams = sorted({name for c in caps for name in c.cameras})
    topics = [f"/{ego}/camera/{name}" for name in cams] + [f"/{ego}/gnss", "/events"]
    with open(tmp / "run.mcap", "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        got: dict[str, list] = {}
        for _s, channel, msg, decoded in reader.iter_decoded_messages(topics=topics):
            got.setdefault(channel.topic, []).append((msg.log_time, decoded))
    assert cams
    for name in cams:
        images = got[f"/{ego}/camera/{name}"]
        shots = [c for k, c in enumerate(caps) if name in c.cameras
                 and (k == 0 or caps[k - 1].cameras.get(name) is not c.cameras[name])]  # fmt: skip
        assert len(images) == len(shots)
        for (ns, img), cap in zip(images, shots, strict=True):
            assert img.format == "png" and img.frame_id == f"{ego}/{name}" and ns == round(cap.frame.time_s * 1e9)
            np.testing.assert_array_equal(np.asarray(Image.open(io.BytesIO(img.data)).convert("RGB")),
                                          cap.cameras[name].rgb)  # lossless
    fixes = got[f"/{ego}/gnss"]
    seen = [c.gnss for k, c in enumerate(caps) if c.gnss is not None and (k == 0 or c.gnss is not caps[k - 1].gnss)]
    assert len(fixes) == len(seen)
    for (_, fix), g in zip(fixes, seen, strict=True):
        assert (fix.latitude, fix.longitude, fix.altitude) == (float(np.ravel(g.latitude_deg)[0]),
                                                               float(np.ravel(g.longitude_deg)[0]),
                                                               float(np.ravel(g.altitude_m)[0]))  # fmt: skip
    texts = [(ns, log.message, log.name, log.level) for ns, log in got["/events"]]
    want = [(round(c.frame.time_s * 1e9), e, "asvsim", 3 if e.startswith("collision") else 2) for c in caps
            for e in c.events]  # fmt: skip
    assert texts == want and ("waypoint 0 reached" in [t for _, t, _, _ in texts])
