"""msgpack-RPC framing as AirSim/ASVSim's rpclib server speaks it.

Messages (reference `asvsim-rpc-api.md` §1.2):

* request ``[0, msgid, method, params]`` (``params`` is always an array),
* response ``[1, msgid, error, result]`` (``error`` is ``nil`` or a str),
* notification ``[2, method, params]`` (no response).

Encoding (§1.3): the original sends C++ ``float`` as msgpack float32 and ``double`` as float64.
Python's msgpack packer cannot mix the two, so this module has its own encoder: a value wrapped in
`F32` (or a numpy ``float32`` array / scalar) is written as float32, a plain Python float as float64.
Dicts keep their insertion order, which is how structs keep the original key order.

The error strings of rpclib are reproduced by `unknown_method_error`, `arity_error` and
`exception_error`.
"""

from __future__ import annotations

import math
import struct
from typing import Any

import msgpack
import numpy as np

REQUEST = 0
RESPONSE = 1
NOTIFICATION = 2

#: Largest request (bytes) a server accepts by default.
DEFAULT_MAX_REQUEST_BYTES = 16 * 1024 * 1024
#: Largest response (bytes) a server sends by default. The published client's unpacker fails above
#: 100 MiB, so replies stay well below that.
DEFAULT_MAX_RESPONSE_BYTES = 64 * 1024 * 1024


class F32(float):
    """A float that the encoder writes as msgpack float32 (C++ ``float`` / ``real_T``)."""

    __slots__ = ()


class ProtocolError(ValueError):
    """A message that is valid msgpack but not a valid msgpack-RPC message."""


class RpcError(Exception):
    """An error answer of the server: ``str(err)`` is the server's error string."""


def _array_header(n: int) -> bytes:
    if n < 16:
        return bytes((0x90 | n,))
    if n < 0x10000:
        return b"\xdc" + struct.pack(">H", n)
    return b"\xdd" + struct.pack(">I", n)


def _map_header(n: int) -> bytes:
    if n < 16:
        return bytes((0x80 | n,))
    if n < 0x10000:
        return b"\xde" + struct.pack(">H", n)
    return b"\xdf" + struct.pack(">I", n)


_F32_RECORD = np.dtype([("tag", "u1"), ("value", ">f4")])


def _f32_array(values: np.ndarray) -> bytes:
    flat = np.asarray(values, dtype=np.float32).reshape(-1)
    rec = np.empty(flat.shape[0], dtype=_F32_RECORD)
    rec["tag"] = 0xCA
    rec["value"] = flat
    return _array_header(flat.shape[0]) + rec.tobytes()


def _f32(x: float) -> bytes:
    try:
        return b"\xca" + struct.pack(">f", x)
    except OverflowError:  # beyond float32's range: +-inf, as a C++ double-to-float conversion gives
        return b"\xca" + struct.pack(">f", math.copysign(math.inf, x))


def _encode(obj: Any, out: list[bytes]) -> None:
    if obj is None or obj is True or obj is False:
        out.append(msgpack.packb(obj))
    elif type(obj) is F32:
        out.append(_f32(obj))
    elif isinstance(obj, bool | np.bool_):
        out.append(msgpack.packb(bool(obj)))
    elif isinstance(obj, int | np.integer):
        out.append(msgpack.packb(int(obj)))
    elif isinstance(obj, np.floating):
        if obj.dtype == np.float32:
            out.append(_f32(float(obj)))
        else:
            out.append(msgpack.packb(float(obj)))
    elif isinstance(obj, float):
        out.append(msgpack.packb(obj))
    elif isinstance(obj, str):
        out.append(msgpack.packb(obj))
    elif isinstance(obj, bytes | bytearray | memoryview):
        out.append(msgpack.packb(bytes(obj), use_bin_type=True))
    elif isinstance(obj, np.ndarray):
        if obj.dtype == np.float32:
            out.append(_f32_array(obj))
        elif obj.dtype == np.uint8:
            out.append(msgpack.packb(obj.tobytes(), use_bin_type=True))
        else:
            _encode(obj.tolist(), out)
    elif isinstance(obj, dict):
        out.append(_map_header(len(obj)))
        for key, value in obj.items():
            _encode(key, out)
            _encode(value, out)
    elif isinstance(obj, list | tuple):
        out.append(_array_header(len(obj)))
        for item in obj:
            _encode(item, out)
    elif hasattr(obj, "to_wire"):
        _encode(obj.to_wire(), out)
    elif hasattr(obj, "to_msgpack"):
        _encode(obj.to_msgpack(), out)
    else:
        raise TypeError(f"cannot encode a {type(obj).__name__} for msgpack-RPC")


def pack(obj: Any) -> bytes:
    """Encode `obj` as msgpack: `F32` and numpy float32 as float32, dicts in insertion order.

    Objects with a ``to_wire()`` (server structs) or ``to_msgpack()`` (client types) method are
    encoded as what it returns.
    """
    out: list[bytes] = []
    _encode(obj, out)
    return b"".join(out)


def pack_request(msgid: int, method: str, params: list[Any] | tuple[Any, ...]) -> bytes:
    """``[0, msgid, method, params]``."""
    return pack([REQUEST, msgid, method, list(params)])


def pack_response(msgid: int, error: str | None, result: Any) -> bytes:
    """``[1, msgid, error, result]``."""
    return pack([RESPONSE, msgid, error, result])


def pack_notification(method: str, params: list[Any] | tuple[Any, ...]) -> bytes:
    """``[2, method, params]``."""
    return pack([NOTIFICATION, method, list(params)])


#: Most msgpack objects (arrays, maps and their elements) one request may decode to by default.
#: The largest legitimate requests (a path or a point plot of some thousand Vector3r) stay far
#: below; the cap bounds a request's decoded size to some tens of MB whatever its bytes.
DEFAULT_MAX_REQUEST_OBJECTS = 1 << 18


class TooManyObjects(ValueError):
    """A request decodes to more objects than the server allows."""


class ObjectBudget:
    """Counts the objects decoded for one message and stops the decoder past a limit.

    The unpacker calls `on_list` / `on_map` for every decoded array / map; each counts as one
    object plus its elements. Together with the unpacker's per-container length cap (the same
    limit, checked at the header before anything is allocated) a message never holds more than
    about twice `limit` objects, however its bytes are arranged.
    """

    def __init__(self, limit: int) -> None:
        self.limit = int(limit)
        self.count = 0

    def reset(self) -> None:
        """Start counting a new message."""
        self.count = 0

    def _add(self, n: int) -> None:
        self.count += 1 + n
        if self.count > self.limit:
            raise TooManyObjects(
                f"request decodes to more than {self.limit} msgpack objects (arrays, maps and elements); "
                "send smaller requests"
            )

    def on_list(self, items: list[Any]) -> list[Any]:
        """`list_hook` of the unpacker."""
        self._add(len(items))
        return items

    def on_map(self, pairs: dict[Any, Any]) -> dict[Any, Any]:
        """`object_hook` of the unpacker."""
        self._add(len(pairs))
        return pairs


def new_unpacker(max_buffer_size: int, budget: ObjectBudget | None = None) -> msgpack.Unpacker:
    """A streaming unpacker: str as str, bin as bytes, map keys str/bin only, buffer capped.

    str/bin lengths are not limited here (the caller caps the bytes it feeds, so an oversized
    blob is reported as an oversized request). Without a `budget`, array/map lengths are capped by
    the buffer size (an element takes at least one byte), which stops hostile headers from
    allocating; with one, each array/map is capped at `budget.limit` elements and every decoded
    container is counted against it (`TooManyObjects` past the limit; call `budget.reset()`
    after each message).
    """
    hooks: dict[str, Any] = {}
    cap_array, cap_map = max_buffer_size, max_buffer_size // 2
    if budget is not None:
        cap_array = cap_map = min(max_buffer_size, budget.limit)
        hooks = {"list_hook": budget.on_list, "object_hook": budget.on_map}
    return msgpack.Unpacker(
        raw=False,
        max_buffer_size=max_buffer_size,
        strict_map_key=True,
        max_str_len=2**31 - 1,
        max_bin_len=2**31 - 1,
        max_array_len=cap_array,
        max_map_len=cap_map,
        max_ext_len=max_buffer_size,
        **hooks,
    )


def parse_message(msg: Any) -> tuple[int, int | None, str, list[Any]]:
    """Check a decoded message and return ``(type, msgid, method, params)``.

    A response gives ``method = ""`` and ``params = [error, result]``; a notification gives
    ``msgid = None``. Raises `ProtocolError` (with the message id when one could be read, in
    ``err.args[1]``) for anything else.
    """
    if not isinstance(msg, list) or not msg:
        raise ProtocolError("message is not a msgpack-rpc array", None)
    kind = msg[0]
    if kind == REQUEST and type(kind) is int:
        msgid = msg[1] if len(msg) > 1 and type(msg[1]) is int else None
        if len(msg) != 4 or msgid is None:
            raise ProtocolError("request must be [0, msgid:int, method:str, params:array]", msgid)
        method, params = msg[2], msg[3]
        if isinstance(method, bytes):
            method = method.decode("utf-8", "replace")
        if not isinstance(method, str):
            raise ProtocolError("request method name must be a str", msgid)
        if not isinstance(params, list):
            raise ProtocolError(f"params of '{method}' must be an array", msgid)
        return REQUEST, msgid, method, params
    if kind == NOTIFICATION and type(kind) is int:
        if len(msg) != 3 or not isinstance(msg[1], str) or not isinstance(msg[2], list):
            raise ProtocolError("notification must be [2, method:str, params:array]", None)
        return NOTIFICATION, None, msg[1], msg[2]
    if kind == RESPONSE and type(kind) is int:
        if len(msg) != 4 or type(msg[1]) is not int:
            raise ProtocolError("response must be [1, msgid:int, error, result]", None)
        return RESPONSE, msg[1], "", [msg[2], msg[3]]
    raise ProtocolError(f"unknown msgpack-rpc message type {kind!r}", None)


def peek_request_header(data: bytes) -> tuple[int | None, str]:
    """Read the message id and method name from the first bytes of a request, if possible.

    Used to answer an oversized request that cannot be decoded whole. Returns ``(None, "")``
    when the header cannot be read.
    """
    unpacker = msgpack.Unpacker(raw=False, max_buffer_size=max(len(data), 1024))
    unpacker.feed(data)
    try:
        if unpacker.read_array_header() != 4 or unpacker.unpack() != REQUEST:
            return None, ""
        msgid = unpacker.unpack()
        method = unpacker.unpack()
    except Exception:  # noqa: BLE001 - any decoding failure means "no header"
        return None, ""
    if type(msgid) is not int:
        return None, ""
    return msgid, method if isinstance(method, str) else ""


# ---- rpclib error strings (reference §1.2) -------------------------------------------------------


def unknown_method_error(name: str, argc: int) -> str:
    """The rpclib answer to a method name it does not bind."""
    return f"rpclib: server could not find function '{name}' with argument count {argc}."


def arity_error(name: str, expected: int, got: int) -> str:
    """The rpclib answer to a call with the wrong number of arguments."""
    return f"rpclib: Function '{name}' was called with an invalid number of arguments. Expected: {expected}, got: {got}"


def exception_error(name: str, argc: int | str, what: str) -> str:
    """The rpclib answer when the bound function threw; `what` is the exception's text."""
    return (
        f"rpclib: function '{name}' (called with {argc} arg(s)) threw an exception. "
        f"The exception contained this information: {what}."
    )


def is_finite_number(value: Any) -> bool:
    """True for an int or float (not bool) that is finite."""
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
