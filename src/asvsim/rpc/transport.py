"""The msgpack-RPC transport under `asvsim.client.VesselClient` (synchronous, one TCP connection).

`asvsim.client` is what users import (ASVSim's client API); this module is only its wire layer.

Like the original client, the TCP connection is opened lazily on the first call, calls are
synchronous, message ids start at 0 and wrap after 2**30, and an error answer raises `RpcError`
whose ``str()`` is the server's message. One `RpcTransport` may be shared by threads (calls are
serialised by a lock). A connection that the server closed while it was idle (the server's idle
timeout, or its slot given to a new client) is noticed before the next request is sent and opened
again, so that request is never lost.
"""

from __future__ import annotations

import select
import socket
import threading
from typing import Any

from asvsim.rpc import protocol
from asvsim.rpc.protocol import RpcError

__all__ = ["RpcTransport", "RpcError", "TransportError"]


class TransportError(ConnectionError):
    """The connection to the server could not be made or broke during a call."""


class RpcTransport:
    """msgpack-RPC over TCP.

    Args:
        host: server address; ``""`` means 127.0.0.1 (as in the original client).
        port: server port (41451 is ASVSim's default).
        timeout: seconds to wait for one answer; 0 or None waits forever.
        max_response_bytes: largest answer accepted (bytes).
    """

    def __init__(
        self,
        host: str = "127.0.0.1",
        port: int = 41451,
        timeout: float | None = 3600.0,
        *,
        max_response_bytes: int = 100 * 1024 * 1024,
    ) -> None:
        self.host = host or "127.0.0.1"
        self.port = int(port)
        self.timeout = None if not timeout else float(timeout)
        self.max_response_bytes = int(max_response_bytes)
        self._sock: socket.socket | None = None
        self._unpacker = protocol.new_unpacker(self.max_response_bytes)
        self._next_id = 0
        self._lock = threading.Lock()

    def _connect(self) -> socket.socket:
        if self._sock is not None and _closed_by_peer(self._sock):
            self._drop()
        if self._sock is None:
            last: OSError | None = None
            for _ in range(5):
                try:
                    sock = socket.create_connection((self.host, self.port), timeout=self.timeout or None)
                    break
                except OSError as exc:
                    last = exc
            else:
                raise TransportError(f"cannot connect to {self.host}:{self.port}: {last}") from last
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            sock.settimeout(self.timeout)
            self._sock = sock
            self._unpacker = protocol.new_unpacker(self.max_response_bytes)
        return self._sock

    def close(self) -> None:
        """Close the connection (a later call reconnects)."""
        with self._lock:
            if self._sock is not None:
                self._sock.close()
                self._sock = None

    def __enter__(self) -> RpcTransport:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def call(self, method: str, *params: Any) -> Any:
        """Call `method` with positional `params`; returns the result or raises `RpcError`."""
        with self._lock:
            sock = self._connect()
            msgid = self._next_id
            self._next_id = (self._next_id + 1) % (1 << 30)
            payload = protocol.pack_request(msgid, method, params)
            try:
                sock.sendall(payload)
                while True:
                    for msg in self._unpacker:
                        kind, rid, _, (error, result) = protocol.parse_message(msg)
                        if kind != protocol.RESPONSE or rid != msgid:
                            continue
                        if error is not None:
                            raise RpcError(error if isinstance(error, str) else repr(error))
                        return result
                    data = sock.recv(1 << 20)
                    if not data:
                        raise TransportError(f"server {self.host}:{self.port} closed the connection")
                    self._unpacker.feed(data)
            except TimeoutError as exc:
                self._drop()
                raise TimeoutError(f"Request timed out: {method}") from exc
            except OSError as exc:
                self._drop()
                raise TransportError(f"connection to {self.host}:{self.port} failed: {exc}") from exc
            except TransportError:
                self._drop()
                raise

    def notify(self, method: str, *params: Any) -> None:
        """Send a notification (no answer)."""
        with self._lock:
            sock = self._connect()
            try:
                sock.sendall(protocol.pack_notification(method, params))
            except OSError as exc:
                self._drop()
                raise TransportError(str(exc)) from exc

    def _drop(self) -> None:
        if self._sock is not None:
            self._sock.close()
            self._sock = None


def _closed_by_peer(sock: socket.socket) -> bool:
    """True if the peer has closed `sock` (readable, and a peek reads the end of the stream)."""
    try:
        readable, _, _ = select.select([sock], [], [], 0)
        if not readable:
            return False
        return sock.recv(1, socket.MSG_PEEK) == b""
    except (BlockingIOError, InterruptedError):
        return False
    except OSError:
        return True
