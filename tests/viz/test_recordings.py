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
