"""A threaded msgpack-RPC server over TCP with rpclib's behaviour.

One thread accepts connections, one thread per connection reads requests and answers them in
order. Several clients are served at once (the Matlab client opens three connections). A failing
request never affects another: a handler's exception becomes rpclib's error string, a message that
is not msgpack closes only that connection, and an oversized request is answered with an error
(when its id can be read) before its connection is closed.

No peer can lock others out or exhaust memory:

* a request whose decoding would create more than `max_request_objects` msgpack objects (arrays,
  maps and their elements) is refused, so a 16 MiB request of empty arrays cannot grow the
  server by a gigabyte;
* a request that has started arriving must be complete within `request_timeout_s` (slow peers);
* a connection that sends nothing for `idle_timeout_s` is closed (0 disables);
* when all `max_connections` slots are taken, a new client takes the slot of the connection that
  was least recently active (unless it is running a request at that moment), so a crowd of idle
  connections never refuses a new client. The published clients reconnect on their next call.

Binds 127.0.0.1 unless told otherwise.
"""

from __future__ import annotations

import inspect
import logging
import math
import socket
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import msgpack

from asvsim.rpc import protocol

log = logging.getLogger("asvsim.rpc")


class MethodError(Exception):
    """Raised by a handler: its message becomes the ``what()`` part of rpclib's error string."""


@dataclass(frozen=True)
class _Binding:
    func: Callable[..., Any]
    arity: int


@dataclass
class _Peer:
    """Book-keeping of one connection (times from `time.monotonic`, s)."""

    sock: socket.socket
    last_active_s: float
    message_started_s: float | None = None  # first byte of an incomplete request
    running: bool = False  # a handler is running for it
    evicted: bool = False


#: How often a connection thread wakes up to check its deadlines, s.
_POLL_S = 0.25


def method_arity(func: Callable[..., Any]) -> int:
    """The number of positional parameters of `func` (what rpclib's arity check compares)."""
    return _arity(func)


def _arity(func: Callable[..., Any]) -> int:
    params = inspect.signature(func).parameters.values()
    return sum(1 for p in params if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD))


class RpcServer:
    """msgpack-RPC server: `bind` methods, then `start` (background) or `serve_forever`.

    Args:
        host: address to bind; 127.0.0.1 by default (never all interfaces unless asked).
        port: TCP port; 0 picks a free ephemeral port (see `address` after `start`).
        max_request_bytes: largest request accepted (bytes); larger ones get an error.
        max_response_bytes: largest response sent (bytes); larger ones become an error answer.
        max_connections: connections served at once; at the limit a new client replaces the
            least recently active connection that is not running a request.
        max_request_objects: most msgpack objects one request may decode to (arrays, maps and
            their elements, counted as they are decoded); more is refused.
        idle_timeout_s: a connection silent for this long is closed, s (0 disables).
        request_timeout_s: a request must arrive whole within this time of its first byte, s.
    """

    def __init__(
        self,
        host: str = "127.0.0.1",
        port: int = 41451,
        *,
        max_request_bytes: int = protocol.DEFAULT_MAX_REQUEST_BYTES,
        max_response_bytes: int = protocol.DEFAULT_MAX_RESPONSE_BYTES,
        max_connections: int = 64,
        max_request_objects: int = protocol.DEFAULT_MAX_REQUEST_OBJECTS,
        idle_timeout_s: float = 600.0,
        request_timeout_s: float = 30.0,
    ) -> None:
        if not 0 <= int(port) <= 65535:
            raise ValueError(f"port must be in [0, 65535], got {port}")
        if max_request_bytes < 1024 or max_response_bytes < 1024:
            raise ValueError("max_request_bytes and max_response_bytes must be >= 1024")
        if not 1 <= int(max_connections) <= 4096:
            raise ValueError(f"max_connections must be in [1, 4096], got {max_connections}")
        if not 64 <= int(max_request_objects) <= 2**24:
            raise ValueError(f"max_request_objects must be in [64, 2**24], got {max_request_objects}")
        if not (math.isfinite(idle_timeout_s) and idle_timeout_s >= 0):
            raise ValueError(f"idle_timeout_s must be >= 0 s (0 disables), got {idle_timeout_s}")
        if not (math.isfinite(request_timeout_s) and request_timeout_s > 0):
            raise ValueError(f"request_timeout_s must be > 0 s, got {request_timeout_s}")
        self.host = host
        self.port = int(port)
        self.max_request_bytes = int(max_request_bytes)
        self.max_response_bytes = int(max_response_bytes)
        self.max_connections = int(max_connections)
        self.max_request_objects = int(max_request_objects)
        self.idle_timeout_s = float(idle_timeout_s)
        self.request_timeout_s = float(request_timeout_s)
        self._methods: dict[str, _Binding] = {}
        self._listener: socket.socket | None = None
        self._accept_thread: threading.Thread | None = None
        self._connections: dict[socket.socket, _Peer] = {}
        self._conn_lock = threading.Lock()
        self._stopped = threading.Event()

    # ---- binding ---------------------------------------------------------------------------

    def bind(self, name: str, func: Callable[..., Any], arity: int | None = None) -> None:
        """Bind `func` under RPC name `name`; it takes exactly `arity` positional arguments."""
        self._methods[name] = _Binding(func, _arity(func) if arity is None else int(arity))

    @property
    def method_names(self) -> list[str]:
        """The bound RPC names, sorted."""
        return sorted(self._methods)

    # ---- lifecycle -------------------------------------------------------------------------

    @property
    def address(self) -> tuple[str, int]:
        """(host, port) actually bound (after `start` / `listen`)."""
        if self._listener is None:
            return self.host, self.port
        host, port = self._listener.getsockname()[:2]
        return host, port

    def listen(self) -> None:
        """Open the listening socket (done by `start` / `serve_forever` when needed)."""
        if self._listener is not None:
            return
        family = socket.AF_INET6 if ":" in self.host else socket.AF_INET
        sock = socket.socket(family, socket.SOCK_STREAM)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((self.host, self.port))
        sock.listen(64)
        sock.settimeout(0.2)
        self._listener = sock

    def start(self) -> tuple[str, int]:
        """Listen and accept in a background thread; returns the bound address."""
        self.listen()
        self._accept_thread = threading.Thread(target=self._accept_loop, name="rpc-accept", daemon=True)
        self._accept_thread.start()
        return self.address

    def serve_forever(self) -> None:
        """Listen and accept in this thread until `stop` is called."""
        self.listen()
        self._accept_loop()

    def stop(self) -> None:
        """Stop accepting, close every connection, wait for the accept thread."""
        self._stopped.set()
        if self._accept_thread is not None and self._accept_thread is not threading.current_thread():
            self._accept_thread.join(timeout=2.0)
        if self._listener is not None:
            self._listener.close()
        with self._conn_lock:
            conns = list(self._connections)
        for conn in conns:
            _shutdown(conn)

    @property
    def connection_count(self) -> int:
        """Connections open now."""
        with self._conn_lock:
            return len(self._connections)

    def __enter__(self) -> RpcServer:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def _accept_loop(self) -> None:
        assert self._listener is not None
        while not self._stopped.is_set():
            try:
                conn, _ = self._listener.accept()
            except TimeoutError:
                continue
            except OSError:
                break
            now = time.monotonic()
            victim: _Peer | None = None
            with self._conn_lock:
                if len(self._connections) >= self.max_connections:
                    victim = self._least_recently_active()
                    if victim is not None:
                        victim.evicted = True
                        del self._connections[victim.sock]
                full = len(self._connections) >= self.max_connections
                if not full:
                    peer = _Peer(conn, now)
                    self._connections[conn] = peer
            if victim is not None:
                log.info("rpc: %d connections open; closing the least recently active one", self.max_connections)
                _shutdown(victim.sock)
            if full:
                log.warning("rpc: %d connections all running requests; closing a new one", self.max_connections)
                conn.close()
                continue
            conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            conn.settimeout(_POLL_S)
            threading.Thread(target=self._serve_connection, args=(peer,), name="rpc-conn", daemon=True).start()

    def _least_recently_active(self) -> _Peer | None:
        """The open connection that was active longest ago and is not running a request (lock held)."""
        idle = [p for p in self._connections.values() if not p.running]
        return min(idle, key=lambda p: p.last_active_s) if idle else None

    def _expired(self, peer: _Peer, now: float) -> str | None:
        """Why a connection that sent nothing in the last poll is to be closed, if it is."""
        if peer.message_started_s is not None:
            if now - peer.message_started_s > self.request_timeout_s:
                return f"a request did not arrive whole within {self.request_timeout_s:g} s"
            return None
        if self.idle_timeout_s > 0 and now - peer.last_active_s > self.idle_timeout_s:
            return f"idle for more than {self.idle_timeout_s:g} s"
        return None

    # ---- one connection --------------------------------------------------------------------

    def _serve_connection(self, peer: _Peer) -> None:
        conn = peer.sock
        budget = protocol.ObjectBudget(self.max_request_objects)
        unpacker = protocol.new_unpacker(self.max_request_bytes, budget)
        fed = 0  # bytes fed into the unpacker
        boundary = 0  # offset where the message being received starts
        head = b""  # first bytes of the message being received (for error answers)
        try:
            while not self._stopped.is_set() and not peer.evicted:
                try:
                    data = conn.recv(1 << 16)
                except TimeoutError:
                    why = self._expired(peer, time.monotonic())
                    if why is not None:
                        log.info("rpc: closing a connection: %s", why)
                        break
                    continue
                except OSError:
                    break
                if not data:
                    break
                now = time.monotonic()
                peer.last_active_s = now
                pending = fed - boundary
                if pending == 0:
                    peer.message_started_s = now
                if pending + len(data) > self.max_request_bytes:
                    self._reject_oversized(conn, head if pending else data, pending + len(data))
                    self._drain(conn)
                    break
                unpacker.feed(data)
                fed += len(data)
                try:
                    for msg in unpacker:
                        boundary = unpacker.tell()
                        budget.reset()
                        peer.running = True
                        try:
                            if not self._handle(conn, msg):
                                return
                        finally:
                            peer.running = False
                            peer.last_active_s = time.monotonic()
                except (msgpack.FormatError, msgpack.StackError, ValueError) as exc:
                    self._reject_undecodable(conn, head if pending else data, exc)
                    break
                remaining = fed - boundary
                if remaining == 0:
                    head = b""
                    peer.message_started_s = None
                elif remaining <= len(data):
                    head = data[len(data) - remaining :][:256]
                    if remaining < len(data):
                        peer.message_started_s = now  # a new message began inside this chunk
                elif len(head) < 256:
                    head = head + data[: 256 - len(head)]
                if peer.message_started_s is not None and now - peer.message_started_s > self.request_timeout_s:
                    log.info("rpc: closing a connection: a request took more than %g s", self.request_timeout_s)
                    break
        finally:
            with self._conn_lock:
                if self._connections.get(conn) is peer:
                    del self._connections[conn]
            conn.close()

    def _reject_undecodable(self, conn: socket.socket, head: bytes, exc: Exception) -> None:
        """Answer a request that cannot be decoded when its id can be read, then close the connection.

        Such a request has too many objects, a container longer than allowed or malformed msgpack.
        """
        msgid, method = protocol.peek_request_header(head)
        log.info("rpc: closing a connection whose request cannot be decoded (%s)", exc)
        if msgid is not None:
            what = f"request cannot be decoded: {exc}"
            self._send(conn, protocol.pack_response(msgid, protocol.exception_error(method, "?", what), None))
            self._drain(conn)

    def _reject_oversized(self, conn: socket.socket, head: bytes, size: int) -> None:
        msgid, method = protocol.peek_request_header(head)
        log.info("rpc: request of more than %d bytes refused", self.max_request_bytes)
        if msgid is None:
            return
        what = f"request of at least {size} bytes exceeds the server's limit of {self.max_request_bytes} bytes"
        self._send(conn, protocol.pack_response(msgid, protocol.exception_error(method, "?", what), None))

    def _drain(self, conn: socket.socket, seconds: float = 1.0) -> None:
        """Half-close the connection and read what the peer still sends.

        This way the error answer arrives before the connection is closed (closing with unread data
        resets it).
        """
        try:
            conn.shutdown(socket.SHUT_WR)
            conn.settimeout(0.1)
            deadline = time.monotonic() + seconds
            while time.monotonic() < deadline and conn.recv(1 << 16):
                pass
        except OSError:
            pass

    def _send(self, conn: socket.socket, payload: bytes) -> bool:
        """Send an answer; a peer that does not read it within `request_timeout_s` is dropped."""
        try:
            conn.settimeout(self.request_timeout_s)
            conn.sendall(payload)
            conn.settimeout(_POLL_S)
        except OSError:
            return False
        return True

    def _handle(self, conn: socket.socket, msg: Any) -> bool:
        """Answer one decoded message; False closes the connection."""
        try:
            kind, msgid, method, params = protocol.parse_message(msg)
        except protocol.ProtocolError as exc:
            msgid = exc.args[1] if len(exc.args) > 1 else None
            if msgid is None:
                log.info("rpc: closing a connection after an invalid message (%s)", exc.args[0])
                return False
            return self._send(conn, protocol.pack_response(msgid, f"rpclib: {exc.args[0]}", None))
        if kind == protocol.RESPONSE:
            return True  # a server never asked anything: ignore stray responses
        if kind == protocol.NOTIFICATION:
            error, _ = self.dispatch(method, params)
            if error is not None:
                log.info("rpc: notification %s failed: %s", method, error)
            return True
        assert msgid is not None
        return self._send(conn, self.answer(msgid, method, params))

    def answer(self, msgid: int, method: str, params: list[Any]) -> bytes:
        """Run one request and return its encoded response ``[1, msgid, error, result]``.

        A result that cannot be encoded, or whose encoding is larger than `max_response_bytes`,
        becomes an error answer.
        """
        error, result = self.dispatch(method, params)
        try:
            payload = protocol.pack_response(msgid, error, result)
        except (TypeError, ValueError, OverflowError) as exc:
            log.exception("rpc: cannot encode the result of %s", method)
            payload = protocol.pack_response(
                msgid, protocol.exception_error(method, len(params), f"result cannot be encoded: {exc}"), None
            )
        if len(payload) > self.max_response_bytes:
            what = (
                f"response of {len(payload)} bytes exceeds the server's limit of "
                f"{self.max_response_bytes} bytes (ask for fewer or smaller images)"
            )
            payload = protocol.pack_response(msgid, protocol.exception_error(method, len(params), what), None)
        return payload

    def dispatch(self, method: str, params: list[Any]) -> tuple[str | None, Any]:
        """Run one call; returns ``(error string or None, result)``."""
        binding = self._methods.get(method)
        if binding is None:
            return protocol.unknown_method_error(method, len(params)), None
        if len(params) != binding.arity:
            return protocol.arity_error(method, binding.arity, len(params)), None
        try:
            return None, binding.func(*params)
        except MethodError as exc:
            return protocol.exception_error(method, len(params), str(exc)), None
        except (ValueError, TypeError, KeyError, IndexError, LookupError) as exc:
            what = exc.args[0] if isinstance(exc, KeyError) and exc.args else str(exc)
            return protocol.exception_error(method, len(params), str(what)), None
        except Exception as exc:  # noqa: BLE001 - the server must survive any handler failure
            log.exception("rpc: %s failed", method)
            return protocol.exception_error(method, len(params), f"{type(exc).__name__}: {exc}"), None


def _shutdown(conn: socket.socket) -> None:
    """Shut a socket down both ways (its serving thread then sees the end and closes it)."""
    try:
        conn.shutdown(socket.SHUT_RDWR)
    except OSError:
        pass
