"""The `asvsim` command, run as a real subprocess."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

import pytest

from asvsim.cli.main import build_parser, main, run_command

ASVSIM = [sys.executable, "-m", "asvsim.cli.main"]


def run(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    proc = subprocess.run([*ASVSIM, *args], capture_output=True, text=True, timeout=300)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def _subcommands(parser: argparse.ArgumentParser, prefix: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
    """Every (nested) subcommand path of `parser`, read from its registered sub-parsers."""
    paths: list[tuple[str, ...]] = []
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                paths.append((*prefix, name))
                paths.extend(_subcommands(sub, (*prefix, name)))
    return paths


SUBCOMMANDS = _subcommands(build_parser())


def test_help_lists_every_subcommand() -> None:
    out = run("--help").stdout
    top = [p[0] for p in SUBCOMMANDS if len(p) == 1]
    assert {"demo", "trial", "bench", "run", "serve", "train", "eval"} <= set(top)
    for name in top:
        assert name in out


@pytest.mark.parametrize("path", SUBCOMMANDS, ids=" ".join)
def test_every_subcommand_has_help(path: tuple[str, ...], capsys) -> None:
    """`asvsim X --help` (and `asvsim X Y --help`) prints its usage and exits 0, for every registered one."""
    with pytest.raises(SystemExit) as exit_info:
        main([*path, "--help"])
    assert exit_info.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: asvsim {' '.join(path)}")


def test_internal_key_error_is_not_a_user_error() -> None:
    """A KeyError inside a subcommand is a bug: it propagates (traceback, exit 1), unlike a ValueError (exit 2)."""

    def buggy(args: argparse.Namespace) -> int:
        return {"a": 1}["b"]

    def bad_value(args: argparse.Namespace) -> int:
        raise ValueError("thrust: must be in [0, 1], got 2")

    with pytest.raises(KeyError, match="b"):
        run_command(argparse.Namespace(command="demo", func=buggy))
    assert run_command(argparse.Namespace(command="demo", func=bad_value)) == 2
    code = ("import argparse, sys; from asvsim.cli.main import run_command; "
            "sys.exit(run_command(argparse.Namespace(command='demo', func=lambda a: {}['missing'])))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1
    assert "Traceback" in proc.stderr and "KeyError: 'missing'" in proc.stderr


def test_trial_turning_circle_json_and_plot(tmp_path) -> None:
    png = tmp_path / "tc.png"
    proc = run("trial", "turning-circle", "--vessel", "mariner", "--rudder", "-35", "--json", "--plot", str(png))
    result = json.loads(proc.stdout)
    assert set(result) == {"advance_m", "transfer_m", "tactical_diameter_m", "steady_radius_m", "final_speed_mps",
                           "final_yaw_rate_dps"}
    assert result["tactical_diameter_m"] == pytest.approx(1027, rel=0.01)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_trial_run_with_current_json() -> None:
    proc = run("trial", "run", "--vessel", "milliampere", "--thrusts", "0,0", "--angles", "0.5,0.5",
               "--duration", "600", "--current", "0.5", "90", "--json")
    result = json.loads(proc.stdout)
    assert set(result) == {"x_m", "y_m", "psi_deg", "u_mps", "v_mps", "r_dps"}
    assert result["y_m"] > 250  # drifted east with the current


@pytest.mark.parametrize(("args", "message"), [
    (["trial", "speed", "--vessel", "titanic"], "unknown vessel 'titanic'"),
    (["trial", "run", "--vessel", "milliampere", "--thrusts", "1,2", "--angles", "0.5,0.5", "--duration", "10"],
     r"thrust[1]"),
    (["trial", "run", "--vessel", "milliampere", "--thrusts", "1,nan", "--angles", "0.5,0.5", "--duration", "10"],
     "thrust must be finite"),
    (["trial", "zigzag", "--vessel", "mariner", "--dt", "0"], "dt must be in [0.0001, 1] s"),
])
def test_bad_input_gives_a_clear_error(args, message) -> None:
    proc = run(*args, check=False)
    assert proc.returncode == 2
    assert message in proc.stderr
    assert "Traceback" not in proc.stderr


def test_demo_parts_write_their_files(tmp_path) -> None:
    run("demo", "--parts", "pcg", "--out", str(tmp_path))
    summary = json.loads((tmp_path / "summary.json").read_text())
    port = json.loads((tmp_path / "pcg_port.json").read_text())
    assert set(summary) == {"mode", "pcg", "wall_time_s"}
    assert summary["pcg"]["hash"] == port["hash"] and len(port["goals"]) == 20
    assert (tmp_path / "pcg_port.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    bad = run("demo", "--parts", "pcg,nope", "--out", str(tmp_path / "x"), check=False)
    assert bad.returncode != 0 and "nope" in bad.stderr and "trials" in bad.stderr
