"""`asvsim bench dwa` runs from an installed package, with no source checkout around it (regression: it used
to look for ``benchmarks/dwa_reference.py`` above the package and failed outside an editable install)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import asvsim

SCRIPT = """
import json, sys
import asvsim
from asvsim.cli.bench.dwa import run_benchmark
print(json.dumps({"file": asvsim.__file__, "result": run_benchmark(n_states=1, repeats=1)}))
"""


@pytest.mark.slow
def test_dwa_benchmark_runs_from_a_copy_of_the_package_outside_the_source_tree(tmp_path: Path):
    site = tmp_path / "site"
    shutil.copytree(Path(asvsim.__file__).parent, site / "asvsim", ignore=shutil.ignore_patterns("__pycache__"))
    env = {**os.environ, "PYTHONPATH": str(site)}
    proc = subprocess.run([sys.executable, "-c", SCRIPT], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=240)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.splitlines()[-1])
    assert Path(out["file"]).is_relative_to(site)  # the copy ran, not the checkout
    res = out["result"]
    assert res["same_command"] is True and res["states"] == 1 and res["candidates"] == 4800
