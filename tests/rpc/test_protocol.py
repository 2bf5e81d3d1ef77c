"""msgpack-RPC framing, the float32 encoder and the threaded server over a real socket."""

from __future__ import annotations

import math
import socket
import struct
import threading
import time

import msgpack
import numpy as np
import pytest

from asvsim.rpc import protocol
from asvsim.rpc.protocol import F32
from asvsim.rpc.server import MethodError, RpcServer
from asvsim.rpc.transport import RpcError, RpcTransport, TransportError


def test_f32_and_f64_are_written_with_their_own_markers():
    assert protocol.pack(F32(1.5)) == b"\xca" + struct.pack(">f", 1.5)
    assert protocol.pack(1.5) == b"\xcb" + struct.pack(">d", 1.5)
    assert protocol.pack(np.float32(2.0)) == b"\xca" + struct.pack(">f", 2.0)
    # numpy float32 arrays: one float32 per element, same bytes as msgpack's single-float mode
    values = np.array([0.1, -2.0, 3.25e7], dtype=np.float32)
    expected = msgpack.packb([float(v) for v in values], use_single_float=True)
    assert protocol.pack(values) == expected
    assert protocol.pack(np.zeros(0, dtype=np.float32)) == b"\x90"
    # beyond float32's range a C++ double-to-float conversion gives +-inf; so does the encoder
    assert protocol.pack(F32(1e300)) == b"\xca" + struct.pack(">f", math.inf)
    assert protocol.pack(F32(-1e39)) == b"\xca" + struct.pack(">f", -math.inf)


@pytest.mark.parametrize("n", [0, 15, 16, 65535, 65536])
def test_container_headers_round_trip(n):
    assert msgpack.unpackb(protocol.pack(list(range(n)))) == list(range(n))
    d = {f"k{i}": i for i in range(n)}
    assert msgpack.unpackb(protocol.pack(d)) == d


def test_dict_order_bytes_and_bin_are_kept():
    encoded = protocol.pack({"b": 1, "a": [True, None, "x", b"\x00\xff"]})
    decoded = msgpack.unpackb(encoded, raw=False)
    assert list(decoded) == ["b", "a"]
    assert decoded["a"] == [True, None, "x", b"\x00\xff"]
    assert b"\xc4\x02\x00\xff" in encoded  # bin 8, not str


def test_parse_message_accepts_the_three_kinds_and_rejects_the_rest():
    assert protocol.parse_message([0, 7, "ping", []]) == (0, 7, "ping", [])
    assert protocol.parse_message([2, "ping", []]) == (2, None, "ping", [])
    assert protocol.parse_message([1, 3, None, 5]) == (1, 3, "", [None, 5])
    for bad in (5, [], [9, 1, "x", []], [0, "id", "ping", []], [2, "x"]):
        with pytest.raises(protocol.ProtocolError):
            protocol.parse_message(bad)
    with pytest.raises(protocol.ProtocolError) as info:
        protocol.parse_message([0, 4, "ping", "not-an-array"])
    assert info.value.args[1] == 4


def test_peek_request_header():
    data = protocol.pack_request(42, "simGetImages", [[1] * 1000])
    assert protocol.peek_request_header(data[:40]) == (42, "simGetImages")
    assert protocol.peek_request_header(b"\xc1\xc1") == (None, "")


@pytest.fixture
def server():
    srv = RpcServer("127.0.0.1", 0, max_request_bytes=64 * 1024, max_response_bytes=32 * 1024)
    srv.bind("ping", lambda: True)
    srv.bind("echo", lambda value: value)
    srv.bind("add", lambda a, b: a + b)
    srv.bind("fail", _fail)
    srv.bind("crash", _crash)
    srv.bind("big", lambda n: b"x" * n)
    srv.start()
    yield srv
    srv.stop()


def _fail(name):
    raise MethodError(f"No lidar with name {name} exist on vehicle")


def _crash():
    raise RuntimeError("boom")


def _raw_exchange(addr, payload: bytes, timeout=2.0):
    """Send raw bytes, return the decoded answers until the server closes or goes quiet."""
    with socket.create_connection(addr, timeout=timeout) as sock:
        sock.sendall(payload)
        unpacker = msgpack.Unpacker(raw=False)
        answers = []
        try:
            while True:
                data = sock.recv(65536)
                if not data:
                    return answers, True
                unpacker.feed(data)
                answers.extend(unpacker)
        except TimeoutError:
            return answers, False
        except ConnectionResetError:
            return answers, True


def test_calls_and_rpclib_error_strings(server):
    client = RpcTransport(*server.address, timeout=5)
    assert client.call("ping") is True
    assert client.call("echo", {"k": [1, 2.5, "s", b"b"]}) == {"k": [1, 2.5, "s", b"b"]}
    assert client.call("add", 2, 3) == 5
    with pytest.raises(RpcError) as info:
        client.call("takeoffAsync", 1.0, "")
    assert str(info.value) == "rpclib: server could not find function 'takeoffAsync' with argument count 2."
    with pytest.raises(RpcError) as info:
        client.call("add", 1)
    assert str(info.value) == (
        "rpclib: Function 'add' was called with an invalid number of arguments. Expected: 2, got: 1"
    )
    with pytest.raises(RpcError) as info:
        client.call("fail", "L9")
    assert str(info.value) == (
        "rpclib: function 'fail' (called with 1 arg(s)) threw an exception. The exception contained "
        "this information: No lidar with name L9 exist on vehicle."
    )
    with pytest.raises(RpcError, match="RuntimeError: boom"):
        client.call("crash")
    assert client.call("ping") is True  # the connection survived every error
    client.close()


def test_notification_gets_no_answer_and_ids_are_matched(server):
    payload = protocol.pack_notification("echo", [1]) + protocol.pack_request(9, "echo", ["x"])
    answers, _ = _raw_exchange(server.address, payload, timeout=0.5)
    assert answers == [[1, 9, None, "x"]]


def test_pipelined_requests_are_answered_in_order(server):
    payload = b"".join(protocol.pack_request(i, "add", [i, 1]) for i in range(50))
    answers, _ = _raw_exchange(server.address, payload, timeout=0.5)
    assert answers == [[1, i, None, i + 1] for i in range(50)]


def test_malformed_msgpack_closes_only_that_connection(server):
    other = RpcTransport(*server.address, timeout=5)
    assert other.call("ping") is True
    answers, closed = _raw_exchange(server.address, b"\xc1\xc1\xc1garbage")
    assert answers == [] and closed
    # a message that is msgpack but not a request, with a readable id, gets an error answer
    answers, _ = _raw_exchange(server.address, msgpack.packb([0, 5, "echo", "oops"]), timeout=0.5)
    assert answers[0][:2] == [1, 5] and "params" in answers[0][2]
    # int map keys are refused like msgpack-c's str-keyed maps
    answers, closed = _raw_exchange(server.address, msgpack.packb([0, 6, "echo", [{1: 2}]]))
    assert closed
    assert other.call("add", 1, 1) == 2


def test_oversized_request_gets_an_error_and_server_stays_up(server):
    payload = protocol.pack_request(3, "echo", [b"y" * (200 * 1024)])
    answers, closed = _raw_exchange(server.address, payload)
    assert closed
    assert answers and answers[0][1] == 3 and "exceeds the server's limit" in answers[0][2]
    client = RpcTransport(*server.address, timeout=5)
    with pytest.raises(RpcError, match="response of .* bytes exceeds"):
        client.call("big", 100 * 1024)
    assert client.call("big", 10) == b"x" * 10
    assert client.call("ping") is True


def test_concurrent_clients(server):
    errors: list[BaseException] = []

    def work(k: int) -> None:
        try:
            c = RpcTransport(*server.address, timeout=10)
            for i in range(100):
                assert c.call("add", k, i) == k + i
            c.close()
        except BaseException as exc:  # noqa: BLE001
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors


def test_published_msgpackrpc_client_talks_to_our_server(server):
    msgpackrpc = pytest.importorskip("msgpackrpc")
    client = msgpackrpc.Client(msgpackrpc.Address(*server.address), timeout=5)
    assert client.call("ping") is True
    assert client.call("echo", [1.0, "a"]) == [1.0, "a"]
    with pytest.raises(msgpackrpc.error.RPCError) as info:
        client.call("nothing")
    assert "could not find function 'nothing' with argument count 0" in str(info.value)
    client.close()


def test_client_reports_a_missing_server():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    start = time.monotonic()
    with pytest.raises(TransportError):
        RpcTransport("127.0.0.1", port, timeout=1).call("ping")
    assert time.monotonic() - start < 5


def test_server_binds_loopback_by_default():
    srv = RpcServer(port=0)
    srv.listen()
    try:
        assert srv.address[0] == "127.0.0.1"
    finally:
        srv.stop()
    with pytest.raises(ValueError, match="port"):
        RpcServer(port=70000)
