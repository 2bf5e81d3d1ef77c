"""RPC abuse measurements (issue 13 §1): `python benchmarks/bench_rpc_abuse.py`.

Starts a real `asvsim serve` process on 127.0.0.1 and measures, for that process:
* the growth of its peak RSS (VmHWM) when three 16 MiB requests of nested empty arrays arrive at
  once (the server refuses them by their decoded object count);
* the time `simListSceneObjects("(.*){13}X")` takes and the worst latency of a `ping` sent from
  another connection meanwhile;
* whether a new client is served while 64 idle connections are open.
"""

from __future__ import annotations

import json
import re
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

import msgpack

from asvsim.rpc import protocol
from asvsim.rpc.transport import RpcTransport


def _peak_rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024.0
    return float("nan")


def _nested(msgid: int, outer: int = 63, inner: int = 262_144) -> bytes:
    arr = b"\xdd" + struct.pack(">I", inner) + b"\x90" * inner
    head = b"\x94\x00" + msgpack.packb(msgid) + msgpack.packb("echo")
    return head + b"\x91\xdd" + struct.pack(">I", outer) + arr * outer


def _send(addr: tuple[str, int], payload: bytes) -> None:
    with socket.create_connection(addr, timeout=60) as s:
        s.sendall(payload)
        try:
            s.recv(4096)
        except OSError:
            pass


def main() -> dict:
    cmd = [sys.executable, "-m", "asvsim.cli.main", "serve", "--port", "0", "--scenario", "port"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        line = ""
        while "serving" not in line:
            line = proc.stdout.readline()
        m = re.search(r" on (\S+):(\d+) ", line)
        assert m
        addr = (m.group(1), int(m.group(2)))
        with RpcTransport(*addr, timeout=30) as c:
            c.call("ping")
        before = _peak_rss_mb(proc.pid)
        threads = [threading.Thread(target=_send, args=(addr, _nested(k))) for k in range(3)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        grown = _peak_rss_mb(proc.pid) - before
        worst = [0.0]
        stop = threading.Event()

        def pinger() -> None:
            with RpcTransport(*addr, timeout=30) as c:
                while not stop.is_set():
                    t0 = time.perf_counter()
                    c.call("ping")
                    worst[0] = max(worst[0], time.perf_counter() - t0)
                    time.sleep(0.01)

        t = threading.Thread(target=pinger)
        t.start()
        t0 = time.perf_counter()
        with RpcTransport(*addr, timeout=60) as c:
            try:
                c.call("simListSceneObjects", "(.*){13}X")
            except protocol.RpcError:
                pass
        pattern_s = time.perf_counter() - t0
        stop.set()
        t.join()
        crowd = [socket.create_connection(addr) for _ in range(64)]
        time.sleep(0.5)
        t0 = time.perf_counter()
        try:
            with RpcTransport(*addr, timeout=10) as c:
                served = c.call("ping") is True
        except OSError:  # the transport's errors are ConnectionErrors: refused or reset
            served = False
        newcomer_s = time.perf_counter() - t0
        for s in crowd:
            s.close()
        return {
            "peak_rss_growth_mb_3x16MiB": round(grown, 1),
            "pathological_pattern_s": round(pattern_s, 3),
            "worst_ping_during_pattern_s": round(worst[0], 3),
            "new_client_served_with_64_idle": served,
            "new_client_latency_s": round(newcomer_s, 3),
        }
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=30)


if __name__ == "__main__":
    print(json.dumps(main()))
