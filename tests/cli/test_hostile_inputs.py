"""Hostile files and arguments (issue 13 §3-§5): each ends in a named error within seconds, with
nothing written; what `scenario validate` accepts runs and what it refuses does not."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ALIAS_BOMB = "\n".join(
    ["a: &a [" + ",".join(['"lol"'] * 9) + "]"]
    + [f"{c}: &{c} [" + ",".join([f"*{p}"] * 9) + "]" for p, c in zip("abcdefgh", "bcdefghi", strict=True)]
)

OPEN_WATER = """
name = "t"
{extra}
[world]
water = {{ box = [0.0, 0.0, 200.0, 200.0, 0.0] }}
[[vessels]]
name = "V"
type = "milliampere"
pose = [0.0, 0.0, 0.0]
"""


def asvsim(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "asvsim.cli.main", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=60)  # fmt: skip


def files(root: Path) -> set[str]:
    return {p.relative_to(root).as_posix() for p in root.rglob("*")}


@pytest.mark.parametrize(
    ("name", "content", "message"),
    [
        ("bomb.yaml", ALIAS_BOMB, "expands to more than 200000 values"),
        ("deep.yaml", "x: " + "[" * 3000 + "]" * 3000, "nested too deeply"),
        ("broken.yaml", "world: [unclosed\n", "not valid YAML"),
        ("broken.toml", "[world\nwater = 1\n", "not valid TOML"),
        ("binary.toml", b"\x00\xff\xfe\x81" * 64, "not a text file"),
        ("seed.toml", OPEN_WATER.format(extra="seed = -1"), "seed: must be an integer in [0, 2**63)"),
        ("dt.toml", OPEN_WATER.format(extra="physics_dt_s = 1e-9"), "physics_dt_s must be in [0.0001, 0.5] s"),
        ("huge.toml", OPEN_WATER.format(extra="").replace("200.0, 200.0", "1e300, 1e300"), "must lie within +-1e+06 m"),
        ("far.toml", OPEN_WATER.format(extra="").replace("pose = [0.0, 0.0, 0.0]", "pose = [1e300, 0.0, 0.0]"),
         "pose: x and y must lie within +-1e+06 m"),
        ("traffic.toml", OPEN_WATER.format(extra="[traffic]\nspeed_mps = [0.5, 1e300]"),
         "traffic speed_mps: must be within [0, 40] m/s"),
        ("sonar.toml", OPEN_WATER.format(extra="") + '[[vessels.sensors]]\ntype = "sonar"\nname = "s"\n',
         "vessels[0].sensors[0]: type must be one of lidar, radar, gnss, imu"),
    ],
)
def test_bad_scenario_files_are_named_errors_in_validate_and_run(tmp_path: Path, name, content, message):
    f = tmp_path / name
    f.write_bytes(content if isinstance(content, bytes) else content.encode())
    before = files(tmp_path)
    for cmd in (["scenario", "validate", name], ["run", name, "--duration", "1"]):
        res = asvsim(*cmd, cwd=tmp_path)
        assert res.returncode == 2, (cmd, res.stderr)
        assert message in res.stderr and name in res.stderr and "Traceback" not in res.stderr, res.stderr
    assert files(tmp_path) == before


def test_a_folder_is_not_called_missing(tmp_path: Path):
    (tmp_path / "scene.toml").mkdir()
    res = asvsim("scenario", "validate", "scene.toml", cwd=tmp_path)
    assert res.returncode == 2 and "is a folder, not a scenario file" in res.stderr


def test_relative_environment_resolves_from_the_scenario_folder(tmp_path: Path):
    worlds = tmp_path / "worlds"
    worlds.mkdir()
    (worlds / "base.toml").write_text(OPEN_WATER.format(extra=""))
    (worlds / "child.toml").write_text('name = "c"\n[world]\nenvironment = "base.toml"\n[[vessels]]\nname = "V"\n'
                                       'type = "milliampere"\npose = [1.0, 1.0, 0.0]\n')  # fmt: skip
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    res = asvsim("run", str(worlds / "child.toml"), "--duration", "1", "--json", cwd=elsewhere)
    assert res.returncode == 0, res.stderr


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["run", "lake", "--dt", "0"], "--dt must be in [0.0001, 0.5] s"),
        (["run", "lake", "--duration", "1", "--out", "."], "--out: path '.' must name a file, not a folder"),
        (["pcg", "--plot", "."], "--plot: path '.' must name a file, not a folder"),
        (["pcg", "--length", "1e300", "1e300"], "pcg length_m: (1e+300, 1e+300) outside the allowed range"),
        (["pcg", "--segments", "100000000"], "pcg segments: must be an integer in [1, 1000]"),
        (["trial", "speed", "--vessel", "milliampere", "--plot", "."], "--plot: path '.' must name a file"),
        (["serve", "--clock-speed", "1e12"], "--clock-speed must be in (0, 1e+06]"),
        (["serve", "--max-request-mb", "nan"], "--max-request-mb must be in [0.001, 1024] MiB, got nan"),
        (["serve", "--physics-dt", "0"], "--physics-dt must be in [0.0001, 0.5] s"),
    ],
)
def test_bad_arguments_fail_before_anything_runs(tmp_path: Path, args, message):
    res = asvsim(*args, cwd=tmp_path)
    assert res.returncode == 2 and message in res.stderr, res.stderr
    assert files(tmp_path) == set()


def test_deeply_nested_settings_json_is_a_named_error(tmp_path: Path):
    nested = "[" * 100_000 + "]" * 100_000
    (tmp_path / "s.json").write_text('{"SettingsVersion": 2, "SimMode": "Vessel", "X": ' + nested + "}")
    res = asvsim("run", "lake", "--duration", "1", "--settings", "s.json", cwd=tmp_path)
    assert res.returncode == 2 and "nested too deeply" in res.stderr and "Traceback" not in res.stderr


def test_settings_position_far_away_is_a_named_error(tmp_path: Path):
    import json

    vehicle = {"VehicleType": "MilliAmpere", "X": 1e300}
    settings = {"SettingsVersion": 2, "SimMode": "Vessel", "Vehicles": {"V": vehicle}}
    (tmp_path / "s.json").write_text(json.dumps(settings))
    res = asvsim("run", "lake", "--duration", "1", "--settings", "s.json", cwd=tmp_path)
    assert res.returncode == 2 and "Vehicles.V.X must be within +-1e+06 m" in res.stderr

