"""`asvsim bench recording`: its methods time both sides of the same run, and refuse bad arguments."""

from __future__ import annotations

import pytest

from asvsim.cli.bench import recording


@pytest.mark.parametrize("method", ["interleaved", "alternated"])
def test_each_method_times_a_plain_and_a_recorded_run_of_the_same_length(method):
    out = recording.one_repetition(1.0, ("none",), method, 2)
    assert out["none_plain_wall_s"] > 0 and out["none_wall_s"] > 0
    assert -0.9 < out["none_wall_overhead"] < 5.0  # the same simulated second on both sides
    base = {"none_wall_overhead", "none_cpu_overhead", "none_plain_wall_s", "none_wall_s"}
    assert set(out) == (base | {"none_recording_share", "none_steps_change"} if method == "interleaved" else base)
    if method == "interleaved":  # the two parts add up to the overhead
        assert abs(out["none_recording_share"] + out["none_steps_change"] - out["none_wall_overhead"]) < 1e-9


def test_the_interleaved_slices_advance_both_simulators_to_the_run_length():
    seen = []

    class Note:
        def write(self, capture) -> None:
            seen.append(capture.frame.time_s)

        def close(self) -> None:
            pass

    recording.interleaved_run(1.0, lambda sim: [Note()], segments=4)
    assert seen[0] == 0.0 and abs(seen[-1] - 1.0) < 1e-9 and len(seen) == 11  # 10 Hz over 1 s, both ends


def test_bad_arguments_are_refused_naming_the_field():
    with pytest.raises(ValueError, match="method"):
        recording.run_benchmark(run_s=1.0, repeats=1, method="fast")
    with pytest.raises(ValueError, match="segments"):
        recording.run_benchmark(run_s=1.0, repeats=1, segments=1)
    with pytest.raises(ValueError, match="sinks"):
        recording.run_benchmark(run_s=1.0, repeats=1, sinks=("csv",))
