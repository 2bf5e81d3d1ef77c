"""Dataset sizes and summaries (issue 13 §3): every size has a limit named in its error, placement
that cannot succeed says so at once, a huge frame count costs no memory up front, and the streamed
summary files are byte for byte what `json.dumps` gives."""

from __future__ import annotations

import json
import math
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from render_check import needs_egl

from asvsim.datasets.generate import DatasetConfig, DatasetWorld, generate_dataset
from asvsim.datasets.merge import write_json_stream
from asvsim.datasets.workers import count_done, todo_chunks


@pytest.mark.parametrize(
    ("field", "value", "allowed"),
    [
        ("frames", 1_000_001, "[1, 1000000]"),
        ("frames", 0, "[1, 1000000]"),
        ("traffic", 10**6, "[0, 50]"),
        ("buoys", 10**6, "[0, 1000]"),
        ("width", 10**6, "[1, 8192]"),
        ("frame_dt_s", math.inf, "(0, 3600]"),
        ("frame_dt_s", math.nan, "(0, 3600]"),
        ("speed_mps", 1e300, "(0, 50]"),
        ("visibility_m", -1.0, "(0, 1e+06]"),
    ],
)
def test_each_size_has_a_named_limit(field, value, allowed):
    kwargs = {"scenario": "pcg:3:4", "frames": 1, field: value}
    with pytest.raises(ValueError, match=rf"dataset {field} must be .*{re.escape(allowed)}, got"):
        DatasetConfig(**kwargs)


def test_buoys_that_cannot_fit_fail_at_once():
    t0 = time.monotonic()
    with pytest.raises(ValueError, match=r"dataset buoys: the free water of 'pcg:3:4' holds about \d+ buoys"):
        DatasetWorld(DatasetConfig(scenario="pcg:3:4", frames=1, buoys=1000, lidar=False, radar=False))
    assert time.monotonic() - t0 < 10.0


def test_todo_is_lazy_and_skips_done_frames():
    done = {0, 1, 5}
    chunks = todo_chunks(lambda k: k in done, 10**12, 3)  # a lazy generator: no list of 10**12 frames
    assert next(chunks) == [2, 3, 4]
    assert next(chunks) == [6, 7, 8]


def test_count_done_counts_only_frames_in_range(tmp_path: Path):
    (tmp_path / "labels").mkdir()
    for name in ("000000.json", "000003.json", "000009.json", "notes.json", "000001.txt"):
        (tmp_path / "labels" / name).write_text("{}")
    assert count_done(tmp_path, 5) == 2
    assert count_done(tmp_path / "missing", 5) == 0


json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=5),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=4), inner, max_size=4),
    max_leaves=20,
)


@settings(max_examples=200, deadline=None)
@given(
    fixed=st.dictionaries(st.text(max_size=6), json_values, max_size=4),
    lazy_items=st.dictionaries(st.text(max_size=6), st.lists(json_values, max_size=4), max_size=3),
)
def test_streamed_json_is_byte_identical_to_json_dumps(fixed, lazy_items):
    import io

    fixed = {k: v for k, v in fixed.items() if k not in lazy_items}
    buf = io.StringIO()
    write_json_stream(buf, fixed, {k: (lambda v=v: iter(v)) for k, v in lazy_items.items()})
    assert buf.getvalue() == json.dumps({**fixed, **lazy_items}, sort_keys=True, indent=1) + "\n"


@needs_egl
def test_summary_files_round_trip_in_the_canonical_format(tmp_path: Path):
    cfg = DatasetConfig(scenario="pcg:3:4", frames=3, seed=2, width=64, height=48, traffic=2, lidar=False, radar=False)
    generate_dataset(cfg, tmp_path, progress_bar=False)
    text = (tmp_path / "annotations" / "coco.json").read_text()
    coco = json.loads(text)
    assert text == json.dumps(coco, sort_keys=True, indent=1) + "\n"
    assert [im["id"] for im in coco["images"]] == [1, 2, 3]
    assert [a["id"] for a in coco["annotations"]] == list(range(1, len(coco["annotations"]) + 1))
    rows = (tmp_path / "nav.csv").read_text().splitlines()
    assert len(rows) == 4 and rows[0].startswith("frame,time_s,")


def _peak_rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024.0
    raise AssertionError("no VmHWM")


def _peak_rss_when_first_frame_done(tmp: Path, frames: int) -> float:
    cmd = [sys.executable, "-m", "asvsim.cli.main", "dataset", "--scenario", "pcg:3:4", "--frames", str(frames)]
    cmd += ["--width", "64", "--height", "48", "--no-lidar", "--no-radar", "--quiet", "--out", str(tmp)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not (tmp / "labels" / "000001.json").exists():
            assert proc.poll() is None or frames == 2
            time.sleep(0.05)
        peak = _peak_rss_mb(proc.pid) if proc.poll() is None else math.nan
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    return peak


@needs_egl
@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs Linux /proc")
def test_a_million_frames_cost_no_memory_up_front(tmp_path: Path):
    small = _peak_rss_when_first_frame_done(tmp_path / "small", 50)
    huge = _peak_rss_when_first_frame_done(tmp_path / "huge", 1_000_000)
    assert huge - small < 15.0, f"peak RSS {huge:.0f} MB with 10^6 frames vs {small:.0f} MB with 50"
