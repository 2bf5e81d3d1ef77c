"""Fuzzing: >= 10,000 random requests over real sockets, then ping and the simulation state.

Hypothesis draws short byte strings; `decode_request` turns each into one msgpack-RPC request the
way atheris' FuzzedDataProvider does (every byte chooses something: method, argument count, the
type of each value, struct templates with the right keys and hostile values). Most requests are
near-valid, so they reach the handlers' type, range and name checks rather than stopping at arity.

The check of "state unchanged" is a replay on a fresh in-process service with the same settings and
seed: every request is sent to it again in order; each one the fuzzed server accepted must be
accepted again, and each one it rejected must be rejected again and leave the state
(`VesselService.state_snapshot`: simulator, flags, obstacles, generators) exactly as it was. At the
end the fuzzed server and the replay must be in exactly the same state, which holds only if no
rejected request on the fuzzed server changed anything either (no half-applied command, no random
draw, no stray flag). Wall-time effects are kept out: simPause(False) becomes simPause(True), and
stepping is bounded (at most 0.2 s or 20 frames a call, 1 to 3 PCG segments).
"""

from __future__ import annotations

import inspect
import math
import socket
import struct

import msgpack
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from state_diff import state_diff

from asvsim.rpc import protocol
from asvsim.rpc.server import RpcServer
from asvsim.rpc.service import VesselService

BATCH = 50
EXAMPLES = 205  # x BATCH = 10,250 requests
# The real-time switch would make the run depend on wall time; everything else is fuzzed.
METHODS = sorted(VesselService.METHODS) + ["nope", "", "takeoffAsync"]
ARITY = {
    m: sum(1 for p in inspect.signature(getattr(VesselService, m)).parameters.values() if p.name != "self")
    for m in VesselService.METHODS
}
PARAMS = {
    m: [p for p in inspect.signature(getattr(VesselService, m)).parameters if p != "self"]
    for m in VesselService.METHODS
}
NAMES = [
    "",
    "Drone1",
    "lidar1",
    "Gps",
    "Imu",
    "0",
    "4",
    "buoy",
    "BuoySpawn_0",
    "NPCSpawn_0",
    "V",
    ".*",
    "(",
    "port",
    "blocks",
    "Nope",
    "fpv",
    "front_center",
    "MilliAmpere",
    "\u00e9\x00",
]
FLOATS = [
    math.nan,
    math.inf,
    -math.inf,
    -0.0,
    0.0,
    1.0,
    0.5,
    -1.0,
    1e308,
    -1e308,
    5e-324,
    3.4e38,
    1e6,
    2e6,
    1e7,
    25.0,
    100.0,
    101.0,
    86401.0,
]
KEYS = [
    "x_val",
    "y_val",
    "z_val",
    "w_val",
    "position",
    "orientation",
    "thruster_forces",
    "thruster_angles",
    "rudder_thrust",
    "rudder_angle",
    "wind_force",
    "wind_angle",
    "current_velocity",
    "current_angle",
    "camera_name",
    "image_type",
    "compress",
    "pixels_as_float",
    "annotation_name",
]
STRUCTS = {
    "Vector2r": ["x_val", "y_val"],
    "Vector3r": ["x_val", "y_val", "z_val"],
    "Quaternionr": ["w_val", "x_val", "y_val", "z_val"],
    "VesselControls": ["thruster_forces", "thruster_angles", "rudder_thrust", "rudder_angle"],
    "DisturbanceControls": ["wind_force", "wind_angle", "current_velocity", "current_angle"],
    "ImageRequest": ["camera_name", "image_type", "pixels_as_float", "compress", "annotation_name"],
}
BOOL_PARAMS = {
    "is_enabled",
    "arm",
    "is_paused",
    "ned",
    "teleport",
    "ignore_collision",
    "landscape",
    "enable",
    "is_start_datetime_dst",
    "move_sun",
}
INT_PARAMS = {"frames", "distance", "seed", "length", "severity", "param", "image_type"}
FLOAT_PARAMS = {
    "seconds",
    "speed",
    "val",
    "mina",
    "maxa",
    "mind",
    "maxd",
    "celestial_clock_speed",
    "update_interval_secs",
}


class Provider:
    """Reads choices from a byte string; past its end every read gives 0."""

    def __init__(self, data: bytes) -> None:
        self.data = data
        self.pos = 0

    def byte(self) -> int:
        b = self.data[self.pos] if self.pos < len(self.data) else 0
        self.pos += 1
        return b

    def take(self, n: int) -> bytes:
        out = self.data[self.pos : self.pos + n]
        self.pos += n
        return out.ljust(n, b"\0")

    def pick(self, seq: list):
        return seq[self.byte() % len(seq)]

    def number(self) -> float | int:
        """A float, often a hostile one, sometimes an int (zero bytes give 0.0)."""
        k = self.byte() % 6
        if k <= 1:
            return self.byte() / 128.0 - (k * 1.0)
        if k == 2:
            return struct.unpack(">d", self.take(8))[0]
        if k == 3:
            return self.byte() - 128
        return self.pick(FLOATS)

    def value(self, depth: int = 0):
        """Any msgpack value."""
        tag = self.byte() % (16 if depth < 3 else 10)
        if tag == 0:
            return None
        if tag == 1:
            return bool(self.byte() & 1)
        if tag == 2:
            return self.byte() - 128
        if tag == 3:
            raw = self.take(8)
            return int.from_bytes(raw, "big", signed=bool(raw[0] & 1))
        if tag in (4, 5):
            return self.number()
        if tag == 6:
            return self.pick(NAMES)
        if tag == 7:
            return self.take(self.byte() % 12).decode("utf-8", "replace")
        if tag == 8:
            return self.take(self.byte() % 12)
        if tag == 9:
            return self.pick(FLOATS)
        if tag == 10:
            return [self.value(depth + 1) for _ in range(self.byte() % 8)]
        if tag == 11:
            return {self.pick(KEYS): self.value(depth + 1) for _ in range(self.byte() % 5)}
        return self.template(self.pick(list(STRUCTS)), depth + 1)

    def template(self, name: str, depth: int):
        """A map with (most of) the keys of struct `name` and hostile values."""
        out = {}
        for key in STRUCTS[name]:
            k = self.byte() % 8
            if k == 7:
                continue  # missing key: the default applies
            if k == 6 or depth >= 3:
                out[key] = self.value(depth + 1)
            elif key in ("thruster_forces", "thruster_angles"):
                out[key] = [self.number() for _ in range(self.byte() % 13)]
            elif key == "camera_name" or key == "annotation_name":
                out[key] = self.pick(NAMES)
            elif key == "image_type":
                out[key] = self.byte() % 12 - 1
            elif key in ("compress", "pixels_as_float"):
                out[key] = bool(self.byte() & 1)
            else:
                out[key] = self.number()
        return out

    def param(self, name: str):
        """A value shaped for parameter `name` (or, one time in four, anything)."""
        if self.byte() % 4 == 3:
            return self.value()
        if name.endswith("name") or name in (
            "type",
            "name_regex",
            "message",
            "message_param",
            "command",
            "start_datetime",
        ):
            return self.pick(NAMES)
        if name in BOOL_PARAMS:
            return bool(self.byte() & 1)
        if name in INT_PARAMS:
            b = self.byte()
            return b if b < 160 else b - 200
        if name in ("mind", "maxd"):  # segment lengths, cm
            return 1000.0 + 40.0 * self.byte()
        if name in FLOAT_PARAMS:
            return self.number()
        if name == "pose":
            return {"position": self.template("Vector3r", 1), "orientation": self.template("Quaternionr", 1)}
        if name == "controls":
            return self.template(self.pick(["VesselControls", "DisturbanceControls"]), 1)
        if name == "wind":
            return self.template("Vector3r", 1)
        if name == "initial_location":
            return self.template("Vector2r", 1)
        if name == "requests":
            return [self.template("ImageRequest", 1) for _ in range(self.byte() % 4)]
        return self.value()


def decode_request(data: bytes) -> tuple[str, list]:
    """One request from a byte string (see the module docstring)."""
    p = Provider(data)
    method = p.pick(METHODS)
    if method in ("reset", "generatePortTerrain") and p.byte() % 8:
        method = "simGetVehiclePose"  # drawn 8x less often: the final comparison then covers long runs
    names = PARAMS.get(method, [])
    if method in ARITY and p.byte() % 4 != 3:
        params = [p.param(n) for n in names]
    else:
        params = [p.value() for _ in range(p.byte() % 8)]
    return _tame(method, params)


def _tame(method: str, params: list) -> tuple[str, list]:
    """Keep the run short and independent of wall time: no real-time running, bounded stepping."""
    if method == "simPause" and params == [False]:
        params = [True]
    if method == "simContinueForTime" and params and isinstance(params[0], float) and params[0] > 0.2:
        params = [math.fmod(params[0], 0.2) if math.isfinite(params[0]) else params[0]]
    if method == "simContinueForTime" and params and type(params[0]) is int and params[0] > 0:
        params = [0]
    if method == "simContinueForFrames" and params and type(params[0]) is int and params[0] > 20:
        params = [params[0] % 20]
    if method == "generatePortTerrain" and len(params) > 2 and type(params[2]) is int:
        params = [*params[:2], params[2] % 3 + 1, *params[3:]]  # 1 to 3 segments
    return method, params


def _exchange(address, payload: bytes, n: int) -> list:
    with socket.create_connection(address, timeout=60) as sock:
        sock.sendall(payload)
        unpacker = msgpack.Unpacker(raw=False, strict_map_key=False)
        answers: list = []
        while len(answers) < n:
            data = sock.recv(1 << 20)
            assert data, "server closed a connection that sent valid msgpack-rpc"
            unpacker.feed(data)
            answers.extend(unpacker)
        return answers


def _answer(server: RpcServer, method: str, params: list) -> str | None:
    """The error string (or None) the server answers to one request, without a socket."""
    return msgpack.unpackb(server.answer(0, method, params), raw=False, strict_map_key=False)[2]


@pytest.mark.slow
def test_fuzz_ten_thousand_requests(served, served_factory):
    sent: list[tuple[str, list, str | None]] = []  # method, params, error

    @settings(
        max_examples=EXAMPLES, deadline=None, database=None, derandomize=True, suppress_health_check=list(HealthCheck)
    )
    @given(st.lists(st.binary(min_size=2, max_size=64), min_size=BATCH, max_size=BATCH))
    def batch(blobs):
        reqs = [decode_request(b) for b in blobs]
        payload = b"".join(protocol.pack_request(i, m, p) for i, (m, p) in enumerate(reqs))
        answers = _exchange(served.address, payload, len(reqs))
        assert len(answers) == len(reqs)
        # what the server decoded (tuples became arrays, and so on)
        wire = msgpack.Unpacker(raw=False, strict_map_key=False)
        wire.feed(payload)
        for (_, i, method, params), ans in zip(wire, answers, strict=True):
            assert ans[0] == 1 and ans[1] == i
            assert ans[2] is None or (isinstance(ans[2], str) and ans[2].startswith("rpclib: ")), ans
            sent.append((method, params, ans[2]))

    batch()
    ok = sum(1 for *_, err in sent if err is None)
    assert len(sent) >= 10_000
    assert 0.1 * len(sent) < ok < 0.9 * len(sent), ok  # both paths were exercised a lot
    assert len({m for m, _, err in sent if err is None}) > 40  # most methods were reached with valid input

    # random bytes on their own connections close only those
    rng = np.random.default_rng(0)
    for _ in range(50):
        with socket.create_connection(served.address, timeout=5) as sock:
            sock.sendall(rng.integers(0, 256, int(rng.integers(1, 200)), dtype=np.uint8).tobytes())

    # the server answers, and a fresh service that gets only the accepted requests ends in the same state
    assert _exchange(served.address, protocol.pack_request(7, "ping", []), 1) == [[1, 7, None, True]]
    svc = served.service
    replay = served_factory().service  # same settings, scenario and seed; its socket is not used
    local = RpcServer("127.0.0.1", 0)
    replay.bind(local)
    for method, params, wire_error in sent:
        if wire_error is None:
            error = _answer(local, method, params)
            assert error is None, (method, params, error)
        else:  # a rejected request on its own changes nothing
            before = replay.state_snapshot()
            error = _answer(local, method, params)
            assert error is not None, (method, params)
            diff = state_diff(before, replay.state_snapshot())
            assert diff is None, (method, params, error, diff)
    diff = state_diff(svc.state_snapshot(), replay.state_snapshot())
    assert diff is None, diff

    # and the fuzzed simulation is sane and still steps
    svc.simContinueForTime(1.0)
    for name in svc.sim.vessel_names:
        s = svc.sim.vessel_state(name)
        assert np.all(np.isfinite(s.eta_n)) and np.all(np.isfinite(s.nu_b))
    for o in svc.sim.traffic:
        assert np.all(np.isfinite(o.pose_at(svc.sim.time_s)))
