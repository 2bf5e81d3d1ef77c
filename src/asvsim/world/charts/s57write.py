"""Write S-57 cells with GDAL's own S-57 writer (for tests, benchmarks and demo cells).

pyogrio cannot write S-57: GDAL's S-57 data source creates one layer per object class when it is
created and refuses `CreateLayer`, which pyogrio's writer always calls. This module drives the very
same writer through GDAL's C API (ctypes on the libgdal that the pyogrio wheel ships), the way
`ogr2ogr -f S57` does: vector primitives first (isolated nodes, connected nodes, edges), then
feature records that point at them.

Geometry: lon/lat degrees (WGS84). Areas: each ring is two edges between two connected nodes.
Soundings: one isolated node carrying a 3-D multipoint (lon, lat, depth in metres).

GDAL's writer writes every record as an insert (RUIN = 1, RVER = 1). For update files this module
also writes deletions and modifications of feature records (`delete_feature`, `modify_feature`):
GDAL writes them as feature records with the target's record id (FRID + FOID, and ATTF with the
changed attributes for a modification), and `close()` then sets their RUIN (2 delete, 3 modify)
and RVER (the target's version + 1) in the file itself (`asvsim.world.charts.iso8211.set_versions`:
fixed-width binary subfields, the records keep their lengths). GDAL's reader applies such updates.

Usage::

    with S57CellWriter("/tmp/TEST0001.000", scale=5000) as w:
        w.add_area("LNDARE", [(10.0, 59.0), (10.01, 59.0), (10.01, 59.01)], OBJNAM="Island")
        w.add_point("BOYLAT", (10.005, 59.02), BOYSHP=2, CATLAM=1, COLOUR=["3"])
"""

from __future__ import annotations

import ctypes
import ctypes.util
import glob
import os
from collections.abc import Iterable, Sequence
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np
import shapely
from shapely.geometry import LineString, MultiPoint, Point

_VP = ctypes.c_void_p
_LIB: ctypes.CDLL | None = None

# OGR field types (ogr_core.h) and S-57 record names (RCNM).
_OFT_INTEGER, _OFT_INTEGER_LIST, _OFT_REAL, _OFT_REAL_LIST, _OFT_STRING, _OFT_STRING_LIST = 0, 1, 2, 3, 4, 5
RCNM_VI, RCNM_VC, RCNM_VE = 110, 120, 130
#: PRIM values of feature records.
PRIM_POINT, PRIM_LINE, PRIM_AREA = 1, 2, 3


def _gdal() -> ctypes.CDLL:
    """The libgdal that pyogrio uses, with the C functions this module calls declared."""
    global _LIB
    if _LIB is not None:
        return _LIB
    import pyogrio  # type: ignore[import-untyped]  # noqa: F401  (loads libgdal, sets GDAL_DATA: the S-57 tables)

    base = Path(pyogrio.__file__).resolve().parent
    found = sorted(glob.glob(str(base.parent / "pyogrio.libs" / "libgdal*"))) + sorted(
        glob.glob(str(base / ".dylibs" / "libgdal*"))
    )
    if not found:
        name = ctypes.util.find_library("gdal")
        if name is None:
            raise RuntimeError("S-57 writing needs the libgdal of the pyogrio wheel (not found)")
        found = [name]
    lib = ctypes.CDLL(found[0])
    lib.GDALAllRegister()
    sig: dict[str, tuple[Any, list[Any]]] = {
        "GDALGetDriverByName": (_VP, [ctypes.c_char_p]),
        "GDALCreate": (
            _VP,
            [
                _VP,
                ctypes.c_char_p,
                ctypes.c_int,
                ctypes.c_int,
                ctypes.c_int,
                ctypes.c_int,
                ctypes.POINTER(ctypes.c_char_p),
            ],
        ),  # fmt: skip
        "GDALDatasetGetLayerByName": (_VP, [_VP, ctypes.c_char_p]),
        "GDALClose": (None, [_VP]),
        "OGR_L_GetLayerDefn": (_VP, [_VP]),
        "OGR_L_CreateFeature": (ctypes.c_int, [_VP, _VP]),
        "OGR_FD_GetFieldDefn": (_VP, [_VP, ctypes.c_int]),
        "OGR_Fld_GetType": (ctypes.c_int, [_VP]),
        "OGR_F_Create": (_VP, [_VP]),
        "OGR_F_Destroy": (None, [_VP]),
        "OGR_F_GetFieldIndex": (ctypes.c_int, [_VP, ctypes.c_char_p]),
        "OGR_F_SetFieldInteger": (None, [_VP, ctypes.c_int, ctypes.c_int]),
        "OGR_F_SetFieldDouble": (None, [_VP, ctypes.c_int, ctypes.c_double]),
        "OGR_F_SetFieldString": (None, [_VP, ctypes.c_int, ctypes.c_char_p]),
        "OGR_F_SetFieldIntegerList": (None, [_VP, ctypes.c_int, ctypes.c_int, ctypes.POINTER(ctypes.c_int)]),
        "OGR_F_SetFieldStringList": (None, [_VP, ctypes.c_int, ctypes.POINTER(ctypes.c_char_p)]),
        "OGR_F_SetGeometryDirectly": (ctypes.c_int, [_VP, _VP]),
        "OGR_G_CreateFromWkb": (ctypes.c_int, [ctypes.c_char_p, _VP, ctypes.POINTER(_VP), ctypes.c_int]),
        "CPLGetLastErrorMsg": (ctypes.c_char_p, []),
        "CPLErrorReset": (None, []),
    }
    for fname, (res, args) in sig.items():
        fn = getattr(lib, fname)
        fn.restype = res
        fn.argtypes = args
    _LIB = lib
    return lib


class S57CellWriter:
    """An S-57 cell (or update file) being written; use as a context manager or call `close()`.

    Args:
        path: output file (`.000` for a base cell, `.001`, `.002`, ... for updates).
        scale: compilation scale 1:scale (DSPM CSCL).
        agency: producing agency code (AGEN).
        update_number: DSID UPDN (0 for a base cell, n for the update `.00n`).
        edition: DSID EDTN.
        issue_date: DSID ISDT (YYYYMMDD).
        horizontal_datum: DSPM HDAT (2 = WGS 84; anything else is a datum asvsim refuses).
        first_record_id: record ids (RCID, FIDN) count from here (an update file's records must
            not reuse its base cell's ids).
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        scale: int = 5000,
        agency: int = 550,
        update_number: int = 0,
        edition: int = 1,
        issue_date: str = "20260101",
        horizontal_datum: int = 2,
        first_record_id: int = 1,
    ) -> None:
        self.path = Path(path)
        self.agency = int(agency)
        lib = _gdal()
        drv = lib.GDALGetDriverByName(b"S57")
        if not drv:
            raise RuntimeError("GDAL has no S57 driver")
        opts = [
            f"S57_CSCL={int(scale)}", f"S57_AGEN={self.agency}", f"S57_UPDN={int(update_number)}",
            f"S57_EDTN={int(edition)}", f"S57_ISDT={issue_date}", f"S57_UADT={issue_date}",
            f"S57_HDAT={int(horizontal_datum)}",
        ]  # fmt: skip
        arr = (ctypes.c_char_p * (len(opts) + 1))(*[o.encode() for o in opts], None)
        lib.CPLErrorReset()
        self._ds = lib.GDALCreate(drv, str(self.path).encode(), 0, 0, 0, 0, arr)
        if not self._ds:
            raise RuntimeError(f"{self.path}: GDAL could not create the cell: {lib.CPLGetLastErrorMsg().decode()}")
        self._rcid = {RCNM_VI: 0, RCNM_VC: 0, RCNM_VE: 0, 100: 0}
        self._versions: dict[tuple[str, int], tuple[int, int]] = {}
        self._fidn = 0
        self.rcid_base = int(first_record_id) - 1

    # --- records --------------------------------------------------------------------------
    def _next(self, rcnm: int) -> int:
        self._rcid[rcnm] += 1
        return self.rcid_base + self._rcid[rcnm]

    def _write(self, layer: str, values: dict[str, Any], geom: Any | None = None) -> None:
        lib = _gdal()
        lyr = lib.GDALDatasetGetLayerByName(self._ds, layer.encode())
        if not lyr:
            raise ValueError(f"S-57 writer: {layer!r} is not an S-57 object class or primitive layer")
        defn = lib.OGR_L_GetLayerDefn(lyr)
        f = lib.OGR_F_Create(defn)
        try:
            for key, value in values.items():
                if value is None:
                    continue
                i = lib.OGR_F_GetFieldIndex(f, key.encode())
                if i < 0:
                    raise ValueError(f"S-57 writer: {layer} has no attribute {key!r}")
                self._set(f, i, lib.OGR_Fld_GetType(lib.OGR_FD_GetFieldDefn(defn, i)), value)
            if geom is not None:
                wkb = shapely.to_wkb(geom, output_dimension=3 if geom.has_z else 2)
                gp = _VP()
                if lib.OGR_G_CreateFromWkb(wkb, None, ctypes.byref(gp), len(wkb)) != 0:
                    raise ValueError(f"S-57 writer: bad geometry for {layer}")
                lib.OGR_F_SetGeometryDirectly(f, gp)
            lib.CPLErrorReset()
            if lib.OGR_L_CreateFeature(lyr, f) != 0:
                raise RuntimeError(f"S-57 writer: {layer}: {lib.CPLGetLastErrorMsg().decode()}")
        finally:
            lib.OGR_F_Destroy(f)

    @staticmethod
    def _set(f: Any, i: int, ftype: int, value: Any) -> None:
        lib = _gdal()
        if ftype == _OFT_INTEGER:
            lib.OGR_F_SetFieldInteger(f, i, int(value))
        elif ftype == _OFT_REAL:
            lib.OGR_F_SetFieldDouble(f, i, float(value))
        elif ftype == _OFT_INTEGER_LIST:
            vals = [int(v) for v in value]
            lib.OGR_F_SetFieldIntegerList(f, i, len(vals), (ctypes.c_int * len(vals))(*vals))
        elif ftype in (_OFT_STRING_LIST, _OFT_REAL_LIST):
            items = [str(v) for v in (value if isinstance(value, (list, tuple)) else [value])]
            lib.OGR_F_SetFieldStringList(f, i, (ctypes.c_char_p * (len(items) + 1))(*[s.encode() for s in items], None))
        else:
            lib.OGR_F_SetFieldString(f, i, str(value).encode())

    def _feature(self, objl: str, prim: int, spatial: Sequence[tuple[int, int, int, int, int]],
                 attrs: dict[str, Any]) -> int:  # fmt: skip
        """A feature record of class `objl` pointing at `spatial` (rcnm, rcid, ornt, usag, mask) records."""
        rcid = self._next(100)
        self._fidn += 1
        self._write(objl, {
            "RCID": rcid, "PRIM": prim, "GRUP": 1 if objl in _GROUP1 else 2, "AGEN": self.agency,
            "FIDN": self.rcid_base + self._fidn, "FIDS": 1,
            "NAME_RCNM": [s[0] for s in spatial], "NAME_RCID": [s[1] for s in spatial],
            "ORNT": [s[2] for s in spatial], "USAG": [s[3] for s in spatial], "MASK": [s[4] for s in spatial],
            **attrs,
        })  # fmt: skip
        return rcid

    def _node(self, lonlat: np.ndarray) -> int:
        """A connected node at (lon, lat); returns its record id."""
        rcid = self._next(RCNM_VC)
        self._write("ConnectedNode", {"RCNM": RCNM_VC, "RCID": rcid}, Point(lonlat))
        return rcid

    def _edge(self, coords: np.ndarray, n0: int, n1: int) -> int:
        """An edge along `coords` (K, 2) lon/lat from node `n0` (at coords[0]) to node `n1` (at coords[-1])."""
        inner = coords[1:-1]
        e = self._next(RCNM_VE)
        values = {
            "RCNM": RCNM_VE, "RCID": e,
            "NAME_RCNM_0": RCNM_VC, "NAME_RCID_0": n0, "ORNT_0": 255, "USAG_0": 255, "TOPI_0": 1, "MASK_0": 255,
            "NAME_RCNM_1": RCNM_VC, "NAME_RCID_1": n1, "ORNT_1": 255, "USAG_1": 255, "TOPI_1": 2, "MASK_1": 255,
        }  # fmt: skip
        geom = None
        if len(inner) >= 2:
            geom = LineString(inner)
        elif len(inner) == 1:
            geom = LineString([inner[0], inner[0]])
        self._write("Edge", values, geom)
        return e

    # --- public ---------------------------------------------------------------------------
    def add_point(self, objl: str, lonlat: Sequence[float], **attrs: Any) -> int:
        """A point feature of class `objl` at (lon, lat) degrees; returns its record id."""
        node = self._next(RCNM_VI)
        self._write("IsolatedNode", {"RCNM": RCNM_VI, "RCID": node}, Point(float(lonlat[0]), float(lonlat[1])))
        return self._feature(objl, PRIM_POINT, [(RCNM_VI, node, 255, 255, 255)], attrs)

    def add_soundings(self, lonlatdepth: Iterable[Sequence[float]], **attrs: Any) -> int:
        """One SOUNDG feature: (lon, lat, depth m) points (depth > 0 below the datum)."""
        pts = np.asarray(list(lonlatdepth), dtype=float).reshape(-1, 3)
        node = self._next(RCNM_VI)
        self._write("IsolatedNode", {"RCNM": RCNM_VI, "RCID": node}, MultiPoint([tuple(p) for p in pts]))
        return self._feature("SOUNDG", PRIM_POINT, [(RCNM_VI, node, 255, 255, 255)], attrs)

    def add_line(self, objl: str, coords: Sequence[Sequence[float]] | np.ndarray, **attrs: Any) -> int:
        """A line feature along (lon, lat) points."""
        c = np.asarray(coords, dtype=float).reshape(-1, 2)
        if len(c) < 2:
            raise ValueError(f"S-57 writer: a line ({objl}) needs at least 2 points")
        e = self._edge(c, self._node(c[0]), self._node(c[-1]))
        return self._feature(objl, PRIM_LINE, [(RCNM_VE, e, 1, 255, 255)], attrs)

    def add_area(self, objl: str, exterior: Sequence[Sequence[float]] | np.ndarray,
                 holes: Sequence[Sequence[Sequence[float]]] = (), **attrs: Any) -> int:  # fmt: skip
        """An area feature: exterior ring and holes of (lon, lat) points (closed or not)."""
        rings = []
        for k, ring in enumerate([exterior, *holes]):
            r = np.asarray(ring, dtype=float).reshape(-1, 2)
            if not np.array_equal(r[0], r[-1]):
                r = np.vstack([r, r[:1]])
            if len(r) < 4:
                raise ValueError(f"S-57 writer: an area ({objl}) ring needs at least 3 points")
            # Two edges per ring, between two connected nodes.
            m = (len(r) - 1) // 2
            a, b = self._node(r[0]), self._node(r[m])
            usag = 1 if k == 0 else 2
            rings += [(self._edge(r[: m + 1], a, b), usag), (self._edge(r[m:], b, a), usag)]
        return self._feature(objl, PRIM_AREA, [(RCNM_VE, e, 1, usag, 255) for e, usag in rings], attrs)

    def delete_feature(self, objl: str, rcid: int, rver: int, prim: int, fidn: int | None = None) -> None:
        """An update record deleting feature record `rcid` (class `objl`, primitive `prim`), now at `rver`.

        The record written has RVER = rver + 1 and RUIN = 2. `fidn`: its FOID FIDN (default `rcid`:
        this writer gives feature records FIDN = RCID).
        """
        self._update(objl, rcid, rver, prim, fidn, 2, {})

    def modify_feature(self, objl: str, rcid: int, rver: int, prim: int, fidn: int | None = None,
                       **attrs: Any) -> None:  # fmt: skip
        """An update record modifying feature record `rcid` (now at version `rver`).

        The given attributes replace the feature's (RVER = rver + 1, RUIN = 3); its geometry stays.
        """
        if not attrs:
            raise ValueError("S-57 writer: modify_feature needs at least one attribute to change")
        self._update(objl, rcid, rver, prim, fidn, 3, attrs)

    def _update(self, objl: str, rcid: int, rver: int, prim: int, fidn: int | None, ruin: int,
                attrs: dict[str, Any]) -> None:  # fmt: skip
        if int(rver) < 1:
            raise ValueError(f"S-57 writer: rver must be >= 1 (the target's current version), got {rver}")
        if ("FRID", int(rcid)) in self._versions:
            raise ValueError(f"S-57 writer: record {rcid} is already updated in this file")
        self._write(objl, {
            "RCID": int(rcid), "PRIM": int(prim), "GRUP": 1 if objl in _GROUP1 else 2, "AGEN": self.agency,
            "FIDN": int(rcid if fidn is None else fidn), "FIDS": 1, **attrs,
        })  # fmt: skip
        self._versions[("FRID", int(rcid))] = (int(rver) + 1, ruin)

    def close(self) -> None:
        """Finish the file (GDAL writes it out on close), then mark the delete / modify records."""
        if self._ds:
            _gdal().GDALClose(self._ds)
            self._ds = None
            if self._versions:
                from asvsim.world.charts.iso8211 import set_versions

                done = set_versions(self.path, self._versions)
                if done != len(self._versions):
                    raise RuntimeError(f"{self.path}: marked {done} of {len(self._versions)} update records")

    def __enter__(self) -> S57CellWriter:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:  # fmt: skip
        self.close()


def synthetic_cell(path: str | os.PathLike[str], half_m: float, tiles: int, islands: int, buoys: int,
                   soundings: int, seed: int, lat0: float = 53.55, lon0: float = 9.95) -> Path:  # fmt: skip
    """A synthetic approach-like cell over [-half_m, half_m]^2 metres around (lat0, lon0) (benchmarks, tests).

    Seeded (`numpy.random.default_rng(seed)`): `tiles` x `tiles` depth areas (DEPARE, 2..25 m, edges of
    40 points), `islands` noisy round islands (LNDARE, 300 points, radius 1..3 % of `half_m`) with
    three buildings (BUISGL) and a pier (SLCONS line) each, `buoys` lateral buoys (BOYLAT, red/green,
    shapes 1..5) and `soundings` soundings (SOUNDG, 3..30 m).
    """
    import math

    import pymap3d

    def ll(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        lat, lon, _ = pymap3d.ned2geodetic(x, y, 0.0, lat0, lon0, 0.0)
        return np.c_[np.asarray(lon), np.asarray(lat)]

    out = Path(path)
    rng = np.random.default_rng(seed)
    step = 2 * half_m / tiles
    sub = 40
    with S57CellWriter(out, scale=12000 if half_m > 2000 else 4000) as w:
        corners = np.array([-half_m, -half_m, half_m, half_m])
        w.add_area("M_NSYS", ll(corners, np.roll(corners, -1)), MARSYS=1)
        for i in range(tiles):
            for j in range(tiles):
                x0, y0 = -half_m + i * step, -half_m + j * step
                t = np.linspace(0.0, 1.0, sub, endpoint=False)
                xs = np.r_[x0 + step * t, np.full(sub, x0 + step), x0 + step - step * t, np.full(sub, x0)]
                ys = np.r_[np.full(sub, y0), y0 + step * t, np.full(sub, y0 + step), y0 + step - step * t]
                d1 = float(rng.uniform(2.0, 25.0))
                w.add_area("DEPARE", ll(xs, ys), DRVAL1=round(d1, 1), DRVAL2=round(d1 + 5.0, 1))
        centres = rng.uniform(-0.9 * half_m, 0.9 * half_m, (islands, 2))
        for k, (cx, cy) in enumerate(centres):
            r0 = float(rng.uniform(0.01, 0.03) * half_m)
            a = np.linspace(0, 2 * math.pi, 300, endpoint=False)
            r = r0 * (1.0 + 0.15 * np.sin(3 * a + k) + 0.05 * rng.standard_normal(len(a)))
            w.add_area("LNDARE", ll(cx + r * np.cos(a), cy + r * np.sin(a)), OBJNAM=f"Island {k}")
            for _ in range(3):
                bx, by = cx + rng.uniform(-0.4, 0.4) * r0, cy + rng.uniform(-0.4, 0.4) * r0
                s = float(rng.uniform(5.0, 15.0))
                w.add_area("BUISGL", ll(np.array([bx, bx, bx + s, bx + s]), np.array([by, by + s, by + s, by])),
                           HEIGHT=round(float(rng.uniform(5, 30)), 1))  # fmt: skip
            w.add_line("SLCONS", ll(np.array([cx + r0 * 1.1, cx + r0 * 1.6]), np.array([cy, cy])), CATSLC=4)
        pts = rng.uniform(-half_m, half_m, (buoys, 2))
        for k, (x, y) in enumerate(pts):
            side = int(rng.integers(1, 3))
            lon, lat = ll(np.array([x]), np.array([y]))[0]
            w.add_point("BOYLAT", (lon, lat), BOYSHP=int(rng.integers(1, 6)), CATLAM=side,
                        COLOUR=["3" if side == 1 else "4"], OBJNAM=f"B{k}")  # fmt: skip
        per = 1000
        for k in range(0, soundings, per):
            n = min(per, soundings - k)
            xy = rng.uniform(-half_m, half_m, (n, 2))
            w.add_soundings(np.c_[ll(xy[:, 0], xy[:, 1]), rng.uniform(3.0, 30.0, n).round(1)])
    return out


#: Object classes of S-57 group 1 (skin of the earth); every other class is group 2.
_GROUP1 = frozenset({"DEPARE", "DRGARE", "FLODOC", "HULKES", "LNDARE", "PONTON", "UNSARE"})
