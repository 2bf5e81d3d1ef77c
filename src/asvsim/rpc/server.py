"""A threaded msgpack-RPC server over TCP with rpclib's behaviour.

One thread accepts connections, one thread per connection reads requests and answers them in
order. Several clients are served at once (the Matlab client opens three connections). A failing
request never affects another: a handler's exception becomes rpclib's error string, a message that
is not msgpack closes only that connection, and an oversized request is answered with an error
(when its id can be read) before its connection is closed.

Binds 127.0.0.1 unless told otherwise.
"""

from __future__ import annotations

import inspect
import logging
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
        max_connections: connections served at once; more are closed on accept.
    """

    def __init__(
        self,
        host: str = "127.0.0.1",
        port: int = 41451,
        *,
        max_request_bytes: int = protocol.DEFAULT_MAX_REQUEST_BYTES,
        max_response_bytes: int = protocol.DEFAULT_MAX_RESPONSE_BYTES,
        max_connections: int = 64,
    ) -> None:
        if not 0 <= int(port) <= 65535:
            raise ValueError(f"port must be in [0, 65535], got {port}")
        if max_request_bytes < 1024 or max_response_bytes < 1024:
            raise ValueError("max_request_bytes and max_response_bytes must be >= 1024")
        self.host = host
        self.port = int(port)
        self.max_request_bytes = int(max_request_bytes)
        self.max_response_bytes = int(max_response_bytes)
        self.max_connections = int(max_connections)
        self._methods: dict[str, _Binding] = {}
        self._listener: socket.socket | None = None
        self._accept_thread: threading.Thread | None = None
        self._connections: set[socket.socket] = set()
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
            try:
                conn.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
            conn.close()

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
            with self._conn_lock:
                full = len(self._connections) >= self.max_connections
                if not full:
                    self._connections.add(conn)
            if full:
                log.warning("rpc: too many connections (%d); closing a new one", self.max_connections)
                conn.close()
                continue
            conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            threading.Thread(target=self._serve_connection, args=(conn,), name="rpc-conn", daemon=True).start()

    # ---- one connection --------------------------------------------------------------------

    def _serve_connection(self, conn: socket.socket) -> None:
        unpacker = protocol.new_unpacker(self.max_request_bytes)
        fed = 0  # bytes fed into the unpacker
        boundary = 0  # offset where the message being received starts
        head = b""  # first bytes of the message being received (for oversize answers)
        try:
            while not self._stopped.is_set():
                try:
                    data = conn.recv(1 << 16)
                except OSError:
                    break
                if not data:
                    break
                pending = fed - boundary
                if pending + len(data) > self.max_request_bytes:
                    self._reject_oversized(conn, head if pending else data, pending + len(data))
                    self._drain(conn)
                    break
                unpacker.feed(data)
                fed += len(data)
                try:
                    for msg in unpacker:
                        boundary = unpacker.tell()
                        if not self._handle(conn, msg):
                            return
                except (msgpack.FormatError, msgpack.StackError, ValueError) as exc:
                    log.info("rpc: closing a connection that sent malformed msgpack (%s)", exc)
                    break
                remaining = fed - boundary
                if remaining == 0:
                    head = b""
                elif remaining <= len(data):
                    head = data[len(data) - remaining :][:256]
                elif len(head) < 256:
                    head = head + data[: 256 - len(head)]
        finally:
            with self._conn_lock:
                self._connections.discard(conn)
            conn.close()

    def _reject_oversized(self, conn: socket.socket, head: bytes, size: int) -> None:
        msgid, method = protocol.peek_request_header(head)
        log.info("rpc: request of more than %d bytes refused", self.max_request_bytes)
        if msgid is None:
            return
        what = f"request of at least {size} bytes exceeds the server's limit of {self.max_request_bytes} bytes"
        self._send(conn, protocol.pack_response(msgid, protocol.exception_error(method, "?", what), None))

    def _drain(self, conn: socket.socket, seconds: float = 1.0) -> None:
        """Half-close and read what the peer still sends, so that the error answer arrives
        before the connection is closed (closing with unread data resets it)."""
        try:
            conn.shutdown(socket.SHUT_WR)
            conn.settimeout(0.1)
            deadline = time.monotonic() + seconds
            while time.monotonic() < deadline and conn.recv(1 << 16):
                pass
        except OSError:
            pass

    def _send(self, conn: socket.socket, payload: bytes) -> bool:
        try:
            conn.sendall(payload)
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
        becomes an error answer."""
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
