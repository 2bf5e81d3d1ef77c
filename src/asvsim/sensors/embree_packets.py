"""Embree ray packets (`rtcIntersect8`) called from a compiled loop, for coherent sensor rays.

`embreex` binds Embree's single-ray call only: its loop traces one ray at a time (~80 ns a ray
here). A LiDAR's rays are coherent (neighbouring azimuths of one channel start at one point and
point almost the same way), which is what Embree's packet kernels are made for: eight rays
traversed together through the BVH with SIMD. This module builds an Embree scene with the Embree
library that the `embreex` wheel ships (through `ctypes`, no compiler, no second copy of Embree) and
traces packets of eight from a numba loop that calls `rtcIntersect8` directly: about twice the
single-ray rate on this machine (benchmarks/RESULTS.md "LiDAR on one core").

Results: the same scene, rays and ranges as `embreex`; Embree's packet and single-ray kernels agree
to float32 rounding (distances within a few 1e-7 relative, the documented float32 error) and differ
only for rays that graze a shared triangle edge (about 3 in 10^6 rays of the port benchmark), where
either kernel may report the neighbouring triangle.

Layout (Embree 4 `rtcore_ray.h`, structure of arrays for K = 8 lanes, 4 bytes a field): the ray's
org_x, org_y, org_z, tnear, dir_x, dir_y, dir_z, time, tfar, mask, id, flags, then the hit's Ng_x,
Ng_y, Ng_z, u, v, primID, geomID, instID[1], instPrimID[1], each an array of K; the packet and the
valid mask aligned to 32 bytes. Pointers cross the compiled call as 64-bit integers (the x86-64 and
AArch64 calling conventions pass both in integer registers).

`available()` says whether the library was found; without it `raycast.MeshCaster` uses `embreex`.
"""

from __future__ import annotations

import ctypes
import glob
import os
import weakref
from functools import lru_cache
from pathlib import Path

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

#: rays per packet (Embree's 8-wide kernels: AVX2 / AVX-512 machines).
PACKET = 8
_FIELDS = 21  # ray (12) + hit (9) fields of RTCRayHit8
_INVALID_ID = 0xFFFFFFFF
_GEOMETRY_TRIANGLE = 0
_BUFFER_INDEX, _BUFFER_VERTEX = 0, 1
_FORMAT_UINT3, _FORMAT_FLOAT3 = 0x5003, 0x9003
#: set to "0" to trace with embreex's single-ray loop instead.
ENV_SWITCH = "ASVSIM_EMBREE_PACKETS"


@intrinsic
def _call4(typingctx, fn_addr, a0, a1, a2):  # noqa: ANN001, ANN202, ARG001
    """Call the C function at address `fn_addr` as void f(a0, a1, a2, NULL); all 64-bit integers."""
    sig = types.void(fn_addr, a0, a1, a2)

    def codegen(context, builder, signature, args):  # noqa: ANN001, ANN202, ARG001
        i64 = ir.IntType(64)
        fnty = ir.FunctionType(ir.VoidType(), [i64, i64, i64, i64])
        fn = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(fn, [args[1], args[2], args[3], ir.Constant(i64, 0)])
        return context.get_dummy_value()

    return sig, codegen


@njit(cache=True, nogil=True)
def _trace(
    fn_addr: int, scene: int, o: np.ndarray, d: np.ndarray, r: np.ndarray,
    tfar: np.ndarray, prim: np.ndarray, ng: np.ndarray,
) -> None:  # pragma: no cover - compiled  # fmt: skip
    """Trace (M, 3) float32 rays `o`, `d` with ranges `r` (M,) float32 in packets of `PACKET`.

    Writes per ray Embree's `tfar` (the range on a miss), the primitive id (-1 on a miss) and the
    unnormalised geometric normal (0 on a miss).
    """
    k = PACKET
    m = o.shape[0]
    raw = np.zeros((_FIELDS + 1) * k + 16, np.float32)
    start = ((64 - raw.ctypes.data % 64) % 64) // 4
    valid = raw[start : start + k].view(np.int32)
    buf = raw[start + k : start + k + _FIELDS * k]
    bits = buf.view(np.uint32)
    for s in range(0, m, k):
        n = min(k, m - s)
        for j in range(k):
            if j < n:
                i = s + j
                valid[j] = -1
                buf[j] = o[i, 0]
                buf[k + j] = o[i, 1]
                buf[2 * k + j] = o[i, 2]
                buf[3 * k + j] = 0.0
                buf[4 * k + j] = d[i, 0]
                buf[5 * k + j] = d[i, 1]
                buf[6 * k + j] = d[i, 2]
                buf[7 * k + j] = 0.0
                buf[8 * k + j] = r[i]
                bits[9 * k + j] = _INVALID_ID
                bits[10 * k + j] = 0
                bits[11 * k + j] = 0
                bits[18 * k + j] = _INVALID_ID
                bits[19 * k + j] = _INVALID_ID
            else:
                valid[j] = 0
        _call4(fn_addr, valid.ctypes.data, scene, buf.ctypes.data)  # type: ignore[call-arg]
        for j in range(n):
            i = s + j
            tfar[i] = buf[8 * k + j]
            if bits[18 * k + j] == _INVALID_ID:
                prim[i] = -1
                ng[i, 0] = 0.0
                ng[i, 1] = 0.0
                ng[i, 2] = 0.0
            else:
                prim[i] = np.int32(bits[17 * k + j])
                ng[i, 0] = buf[12 * k + j]
                ng[i, 1] = buf[13 * k + j]
                ng[i, 2] = buf[14 * k + j]


def _find_library() -> str | None:
    """Path of the Embree 4 library of the installed `embreex` wheel, or None."""
    try:
        import embreex
    except ImportError:  # pragma: no cover - embreex is a dependency
        return None
    for folder in embreex.__path__:
        for pattern in ("embreex.libs/libembree4*", ".dylibs/libembree4*", "libembree4*"):
            hits = sorted(glob.glob(str(Path(folder).parent / pattern)) + glob.glob(str(Path(folder) / pattern)))
            if hits:
                return hits[0]
    return None


class _Embree:
    """The C functions of the Embree library, with their argument types."""

    def __init__(self, path: str) -> None:
        lib = ctypes.CDLL(path)
        vp, ui, sz = ctypes.c_void_p, ctypes.c_uint, ctypes.c_size_t
        for name, res, args in (
            ("rtcNewDevice", vp, [ctypes.c_char_p]),
            ("rtcGetDeviceError", ctypes.c_int, [vp]),
            ("rtcNewScene", vp, [vp]),
            ("rtcNewGeometry", vp, [vp, ui]),
            ("rtcSetNewGeometryBuffer", vp, [vp, ui, ui, ui, sz, sz]),
            ("rtcCommitGeometry", None, [vp]),
            ("rtcAttachGeometry", ui, [vp, vp]),
            ("rtcReleaseGeometry", None, [vp]),
            ("rtcCommitScene", None, [vp]),
            ("rtcReleaseScene", None, [vp]),
        ):
            fn = getattr(lib, name)
            fn.restype, fn.argtypes = res, args
        self.lib = lib
        self.intersect8 = ctypes.cast(lib.rtcIntersect8, ctypes.c_void_p).value or 0
        self.device = lib.rtcNewDevice(None)
        if not self.device or not self.intersect8:
            raise OSError(f"Embree at {path}: no device or no rtcIntersect8")


@lru_cache(maxsize=1)
def _embree() -> _Embree | None:
    path = _find_library()
    if path is None:
        return None
    try:
        return _Embree(path)
    except (OSError, AttributeError):
        return None


def available() -> bool:
    """Whether packet tracing can be used (the library was found and `ASVSIM_EMBREE_PACKETS` != "0")."""
    return os.environ.get(ENV_SWITCH, "1") != "0" and _embree() is not None


class PacketScene:
    """One Embree scene of triangles, traced in packets; thread-safe `run`.

    Args:
        vertices: (V, 3) vertex positions (float32 copies are made), world NED, metres.
        triangles: (T, 3) vertex indices, T >= 1.
    """

    def __init__(self, vertices: np.ndarray, triangles: np.ndarray) -> None:
        emb = _embree()
        if emb is None:
            raise RuntimeError("Embree packet tracing is not available (see embree_packets.available())")
        verts = np.ascontiguousarray(vertices, dtype=np.float32).reshape(-1, 3)
        tris = np.ascontiguousarray(triangles, dtype=np.uint32).reshape(-1, 3)
        if len(tris) == 0:
            raise ValueError("triangles: at least one triangle is needed")
        lib = emb.lib
        scene = lib.rtcNewScene(emb.device)
        geom = lib.rtcNewGeometry(emb.device, _GEOMETRY_TRIANGLE)
        vbuf = lib.rtcSetNewGeometryBuffer(geom, _BUFFER_VERTEX, 0, _FORMAT_FLOAT3, 12, len(verts))
        ibuf = lib.rtcSetNewGeometryBuffer(geom, _BUFFER_INDEX, 0, _FORMAT_UINT3, 12, len(tris))
        if not scene or not geom or not vbuf or not ibuf:
            raise MemoryError(f"Embree could not allocate a scene of {len(tris)} triangles")
        ctypes.memmove(vbuf, verts.ctypes.data, verts.nbytes)
        ctypes.memmove(ibuf, tris.ctypes.data, tris.nbytes)
        lib.rtcCommitGeometry(geom)
        lib.rtcAttachGeometry(scene, geom)
        lib.rtcReleaseGeometry(geom)
        lib.rtcCommitScene(scene)
        error = lib.rtcGetDeviceError(emb.device)
        if error:
            lib.rtcReleaseScene(scene)
            raise RuntimeError(f"Embree error {error} while building a scene of {len(tris)} triangles")
        self._fn = emb.intersect8
        self._scene = int(scene)
        self._release = weakref.finalize(self, lib.rtcReleaseScene, scene)

    def run(self, o32: np.ndarray, d32: np.ndarray, r32: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Trace (M, 3) float32 origins and unit directions with (M,) float32 ranges.

        Returns `tfar` (M,) float32 (the range on a miss), `prim` (M,) int32 (-1 on a miss) and the
        unnormalised geometric normal (M, 3) float32 (cross(v1 - v0, v2 - v0), 0 on a miss).
        """
        if not self._release.alive:
            raise RuntimeError("PacketScene: used after close()")
        m = len(o32)
        tfar = np.empty(m, np.float32)
        prim = np.empty(m, np.int32)
        ng = np.empty((m, 3), np.float32)
        _trace(self._fn, self._scene, o32, d32, r32, tfar, prim, ng)
        return tfar, prim, ng

    def close(self) -> None:
        """Release the Embree scene (idempotent)."""
        self._release()
