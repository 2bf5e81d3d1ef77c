"""An independent msgpack reader for the tests that keeps the wire types (f32/f64, str/bin, uint).

`typed(data)` returns a tree: maps as lists of (key, value) pairs in wire order, arrays as lists,
scalars as (tag, value) with tag in nil, bool, uint, int, f32, f64, str, bin.
"""

from __future__ import annotations

import struct


def typed(data: bytes):
    value, end = _read(data, 0)
    if end != len(data):
        raise ValueError(f"{len(data) - end} trailing bytes")
    return value


def _read(b: bytes, i: int):
    t = b[i]
    i += 1
    if t <= 0x7F:
        return ("uint", t), i
    if 0x80 <= t <= 0x8F:
        return _map(b, i, t & 0x0F)
    if 0x90 <= t <= 0x9F:
        return _arr(b, i, t & 0x0F)
    if 0xA0 <= t <= 0xBF:
        n = t & 0x1F
        return ("str", b[i : i + n].decode()), i + n
    if t >= 0xE0:
        return ("int", t - 0x100), i
    simple = {0xC0: ("nil", None), 0xC2: ("bool", False), 0xC3: ("bool", True)}
    if t in simple:
        return simple[t], i
    if t in (0xC4, 0xC5, 0xC6):
        w = {0xC4: 1, 0xC5: 2, 0xC6: 4}[t]
        n = int.from_bytes(b[i : i + w], "big")
        i += w
        return ("bin", bytes(b[i : i + n])), i + n
    if t == 0xCA:
        return ("f32", struct.unpack(">f", b[i : i + 4])[0]), i + 4
    if t == 0xCB:
        return ("f64", struct.unpack(">d", b[i : i + 8])[0]), i + 8
    if 0xCC <= t <= 0xCF:
        w = 1 << (t - 0xCC)
        return ("uint", int.from_bytes(b[i : i + w], "big")), i + w
    if 0xD0 <= t <= 0xD3:
        w = 1 << (t - 0xD0)
        return ("int", int.from_bytes(b[i : i + w], "big", signed=True)), i + w
    if t in (0xD9, 0xDA, 0xDB):
        w = {0xD9: 1, 0xDA: 2, 0xDB: 4}[t]
        n = int.from_bytes(b[i : i + w], "big")
        i += w
        return ("str", b[i : i + n].decode()), i + n
    if t in (0xDC, 0xDD):
        w = 2 if t == 0xDC else 4
        return _arr(b, i + w, int.from_bytes(b[i : i + w], "big"))
    if t in (0xDE, 0xDF):
        w = 2 if t == 0xDE else 4
        return _map(b, i + w, int.from_bytes(b[i : i + w], "big"))
    raise ValueError(f"unsupported msgpack byte 0x{t:02x}")


def _arr(b: bytes, i: int, n: int):
    out = []
    for _ in range(n):
        v, i = _read(b, i)
        out.append(v)
    return out, i


def _map(b: bytes, i: int, n: int):
    out = []
    for _ in range(n):
        k, i = _read(b, i)
        v, i = _read(b, i)
        out.append((k[1], v))
    return out, i


def keys(tree) -> list[str]:
    """Keys of a typed map in wire order."""
    return [k for k, _ in tree]


def field(tree, name: str):
    """Value of key `name` of a typed map."""
    for k, v in tree:
        if k == name:
            return v
    raise KeyError(name)
