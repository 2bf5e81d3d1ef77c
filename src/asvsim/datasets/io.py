"""Crash-safe, deterministic file writing for datasets: atomic writes, PNG and PLY encoders.

`atomic_write(path, data)` writes to a temporary file in the same folder, flushes and fsyncs it and
renames it over `path`, so a reader (or a resumed run) sees either the old file, or the complete new
one, never a half-written file. Temporary names are `.tmp-<name>.<pid>`; a resumed dataset removes
its own leftovers (`asvsim.datasets.folder.remove_own_temporaries`), never anyone else's.

`encode_png()` is a small PNG encoder (zlib level 3 by default, PNG "Up" filter on every row) whose bytes are a
pure function of the pixels (no timestamps, no metadata), so equal images give equal files.
"""

from __future__ import annotations

import hashlib
import json
import os
import struct
import zlib
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO

import numpy as np

TMP_PREFIX = ".tmp-"


def atomic_write(path: str | os.PathLike, data: bytes) -> None:
    """Write `data` to `path` atomically (temporary file, fsync, rename); creates parent folders."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.parent / f"{TMP_PREFIX}{p.name}.{os.getpid()}"
    with open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, p)


@contextmanager
def atomic_open(path: str | os.PathLike) -> Iterator[IO[str]]:
    r"""A text file (UTF-8, "\n" line ends) that replaces `path` atomically when the block ends.

    `path` is replaced only when the block ends without an error; on an error the temporary is
    removed and `path` is left as it was.
    """
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.parent / f"{TMP_PREFIX}{p.name}.{os.getpid()}"
    try:
        with open(tmp, "w", encoding="utf-8", newline="\n") as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, p)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def atomic_write_json(path: str | os.PathLike, obj: object) -> None:
    """Atomically write `obj` as canonical JSON (sorted keys, 1-space indent, trailing newline)."""
    atomic_write(path, (json.dumps(obj, sort_keys=True, indent=1) + "\n").encode())


def can_create_in(folder: str | os.PathLike) -> bool:
    """True if a file can really be created in `folder`.

    A probe file is made and removed at once: permission bits alone say nothing for root, read-only
    mounts or special file systems.
    """
    import tempfile

    try:
        with tempfile.NamedTemporaryFile(dir=os.fspath(folder), prefix=".asvsim-probe-"):
            return True
    except OSError:
        return False


def sha256_file(path: str | os.PathLike) -> str:
    """Hex sha256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def encode_png(img: np.ndarray, level: int = 3) -> bytes:
    """PNG bytes of an image.

    Args:
        img: (H, W) uint8 or uint16 grey, or (H, W, 3) uint8 RGB, or (H, W, 4) uint8 RGBA; top row
            first.
        level: zlib compression level 0..9.
    """
    a = np.asarray(img)
    if a.ndim == 2:
        a = a[..., None]
    if a.ndim != 3 or a.shape[2] not in (1, 3, 4):
        raise ValueError(f"img must be (H, W), (H, W, 3) or (H, W, 4), got shape {np.shape(img)}")
    if a.dtype == np.uint8:
        depth = 8
    elif a.dtype == np.uint16:
        if a.shape[2] != 1:
            raise ValueError("uint16 PNGs must be single-channel (H, W)")
        depth = 16
        a = a.astype(">u2")
    else:
        raise ValueError(f"img dtype must be uint8 or uint16, got {a.dtype}")
    h, w, c = a.shape
    color_type = {1: 0, 3: 2, 4: 6}[c]
    rows = np.ascontiguousarray(a).view(np.uint8).reshape(h, -1)
    up = rows.copy()
    up[1:] -= rows[:-1]  # "Up" filter: byte minus the byte above, modulo 256
    raw = np.concatenate([np.full((h, 1), 2, dtype=np.uint8), up], axis=1).tobytes()
    ihdr = struct.pack(">IIBBBBB", w, h, depth, color_type, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", zlib.compress(raw, level)) + _chunk(b"IEND", b"")
    )


def encode_ply(points: np.ndarray, labels: np.ndarray | None = None) -> bytes:
    """Binary little-endian PLY of points (M, 3) float32 with an optional int32 `label` per point."""
    p = np.asarray(points, dtype="<f4").reshape(-1, 3)
    head = [
        "ply",
        "format binary_little_endian 1.0",
        f"element vertex {len(p)}",
        "property float x",
        "property float y",
        "property float z",
    ]
    if labels is not None:
        head.append("property int label")
        rec = np.zeros(len(p), dtype=[("p", "<f4", 3), ("l", "<i4")])
        rec["p"] = p
        rec["l"] = np.asarray(labels, dtype="<i4")
        body = rec.tobytes()
    else:
        body = p.tobytes()
    head.append("end_header")
    return ("\n".join(head) + "\n").encode() + body


def encode_npz(**arrays: np.ndarray) -> bytes:
    """Deterministic .npz bytes (deflated members in sorted order, fixed zip timestamps)."""
    import io
    import zipfile

    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name in sorted(arrays):
            arr_buf = io.BytesIO()
            np.lib.format.write_array(arr_buf, np.asarray(arrays[name]), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            zf.writestr(info, arr_buf.getvalue())
    return buf.getvalue()
