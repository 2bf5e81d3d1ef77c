"""A real `asvsim serve` process for tests: started, its address read from the banner, stopped."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def serve(args: list[str], cwd: Path) -> Iterator[tuple[subprocess.Popen, str, int, str]]:
    """`asvsim serve ARGS` in `cwd`; yields (process, host, port, banner line); SIGTERM on exit."""
    cmd = [sys.executable, "-m", "asvsim.cli.main", "serve", *args]
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        line = ""
        while time.monotonic() < deadline:
            line = proc.stdout.readline()
            if "serving" in line or proc.poll() is not None:
                break
        found = re.search(r" on (\S+):(\d+) ", line)
        assert found, (line, proc.poll(), proc.stderr.read() if proc.poll() is not None else "")
        yield proc, found.group(1), int(found.group(2)), line
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
