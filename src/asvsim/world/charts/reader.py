"""Read chart and map files with pyogrio (GDAL): S-57 cells with their updates, OSM, other vectors.

`read_source(path) -> SourceData`: every feature of every layer, geometry in WGS84 (lon, lat)
degrees as shapely, attributes as a dict. Formats:

- S-57 (`.000`; GDAL's S57 driver): update files `.001`, `.002`, ... next to the base cell are
  applied by GDAL while reading (`UPDATES=APPLY`): records inserted, deleted (RUIN 2) and modified
  (RUIN 3: attributes, spatial pointers, coordinates); they are listed in `SourceData.files` (and
  so in the content hash). Before that every update is checked against the cell and the updates
  before it (`check_s57_updates`): its DSID UPDN must be its number, an insert must use a new record
  id, a delete or modify must name a record there is, with RVER one above the record's version.
  GDAL itself only warns and goes on when an update does not apply, which would leave a world
  updated in part; here it is an error naming the update file and the record. The file is checked
  as ISO 8211 first (every record's length field must add up to the file size), so a truncated
  cell is refused instead of read in part. The horizontal datum
  (DSPM HDAT) must be 2 (WGS 84).
- OSM (`.osm` XML, `.pbf`; GDAL's OSM driver): layers points, lines, multilinestrings,
  multipolygons; the `other_tags` column is unpacked into the attribute dict, so every OSM tag is a
  key.
- Any other vector file GDAL reads (GeoJSON, GeoPackage, shapefile): must carry a CRS that is
  WGS 84 geographic (EPSG:4326 / OGC:CRS84). See `asvsim.world.charts.vector` for the mapping of
  its attributes to classes.

Every problem raises `ChartError` (a ValueError) that names the file and the problem.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import shapely

Format = Literal["s57", "osm", "vector"]

#: S-57 layers that describe the data set, not the world (read for the metadata only).
S57_META_LAYERS = frozenset({"DSID"})
_OSM_SUFFIXES = (".osm", ".pbf")
_S57_SUFFIX = re.compile(r"^\.\d{3}$")
_WGS84_CRS = {"EPSG:4326", "OGC:CRS84", "urn:ogc:def:crs:OGC:1.3:CRS84"}


class ChartError(ValueError):
    """A chart or map file that cannot be turned into a world (the message names file and problem)."""


@dataclass(frozen=True)
class SourceFeature:
    """One feature of a source file.

    Attributes:
        layer: layer name (the S-57 object class acronym, or the OSM / vector layer).
        index: position within its layer.
        geometry: shapely geometry in (lon, lat) degrees, WGS84; z (soundings: depth, m) kept.
        attrs: attribute name -> value (None for unset values).
    """

    layer: str
    index: int
    geometry: Any
    attrs: dict[str, Any]


@dataclass(frozen=True)
class SourceData:
    """Everything read from one source.

    Attributes:
        path: the file named by the user.
        format: "s57", "osm" or "vector".
        files: every file that went into it (an S-57 cell with its update files).
        features: the features of every layer, layer by layer.
        info: format metadata (S-57: scale, edition, update number, issue and update dates).
    """

    path: Path
    format: Format
    files: tuple[Path, ...]
    features: tuple[SourceFeature, ...]
    info: dict[str, Any] = field(default_factory=dict)

    def layer_counts(self) -> dict[str, int]:
        """Features per layer."""
        out: dict[str, int] = {}
        for f in self.features:
            out[f.layer] = out.get(f.layer, 0) + 1
        return out

    def bounds_lonlat(self) -> tuple[float, float, float, float] | None:
        """(west, south, east, north) degrees over every feature, or None when there is none."""
        geoms = [f.geometry for f in self.features if f.geometry is not None and not f.geometry.is_empty]
        if not geoms:
            return None
        b = shapely.total_bounds(np.array(geoms, dtype=object))
        return float(b[0]), float(b[1]), float(b[2]), float(b[3])


def detect_format(path: Path) -> Format:
    """The format a file name implies: S-57 for `.000`, OSM for `.osm` / `.pbf`, else generic vector."""
    suffix = path.suffix.lower()
    if _S57_SUFFIX.match(suffix):
        if suffix != ".000":
            raise ChartError(f"{path}: an S-57 update file; name the base cell ({path.with_suffix('.000').name})")
        return "s57"
    if suffix in _OSM_SUFFIXES:
        return "osm"
    return "vector"


def check_iso8211(path: Path) -> None:
    """Raise ChartError unless `path` is a complete ISO 8211 file (S-57's container).

    Each record starts with a 24-byte leader whose first five characters give the record length;
    the lengths must add up to the file size exactly.
    """
    data = path.read_bytes()
    if len(data) < 24 or data[5:6] not in (b"1", b"2", b"3") or data[6:7] != b"L":
        raise ChartError(f"{path}: not an S-57 cell (no ISO 8211 header)")
    pos = 0
    records = 0
    while pos < len(data):
        head = data[pos : pos + 5]
        if len(head) < 5 or not head.isdigit():
            raise ChartError(f"{path}: truncated or corrupt S-57 cell (bad record header at byte {pos})")
        length = int(head)
        if length < 24:
            raise ChartError(f"{path}: corrupt S-57 cell (record of {length} bytes at byte {pos})")
        pos += length
        records += 1
    if pos != len(data):
        raise ChartError(
            f"{path}: truncated S-57 cell (the last record needs {pos - len(data)} more bytes than the file has)"
        )
    if records < 2:
        raise ChartError(f"{path}: an S-57 cell without data records")


def s57_update_files(base: Path) -> tuple[Path, ...]:
    """Update files `.001`, `.002`, ... next to a base cell, in order (stopping at the first gap)."""
    out = []
    for k in range(1, 1000):
        cands = [base.with_suffix(f".{k:03d}"), base.with_suffix(f".{k:03d}".upper())]
        hit = next((c for c in cands if c.is_file()), None)
        if hit is None:
            break
        out.append(hit)
    return tuple(out)


def check_s57_updates(base: Path, updates: tuple[Path, ...]) -> list[dict[str, Any]]:
    """Check that every update applies to the cell as updated before it (see the module docstring).

    Returns per update file its name, UPDN and the feature records it inserts, deletes and modifies
    (vector records are checked alike, not counted). Raises ChartError naming the file and record.
    """
    from asvsim.world.charts.iso8211 import RUIN_DELETE, RUIN_INSERT, RUIN_MODIFY, Iso8211Error, dsid_text, record_keys

    what = {100: "feature", 110: "isolated node", 120: "connected node", 130: "edge", 140: "face"}
    try:
        version = {k.ident: k.rver for k in record_keys(base)}
    except Iso8211Error as exc:
        raise ChartError(f"{base}: corrupt S-57 cell: {exc}") from None
    out: list[dict[str, Any]] = []
    for n, u in enumerate(updates, start=1):
        try:
            keys = record_keys(u)
            updn = dsid_text(u).get("UPDN", "").strip()
        except Iso8211Error as exc:
            raise ChartError(f"{u}: corrupt S-57 update file: {exc}") from None
        if updn and (not updn.isdigit() or int(updn) != n):
            raise ChartError(f"{u}: update number (DSID UPDN) is {updn!r}, the file name says {n}")
        counts: dict[str, Any] = {"file": u.name, "update": n, "inserted": 0, "deleted": 0, "modified": 0}
        for k in keys:
            rec = f"{what.get(k.rcnm, f'RCNM {k.rcnm}')} record RCID {k.rcid}"
            cur = version.get(k.ident)
            if k.ruin == RUIN_INSERT:
                if cur is not None:
                    raise ChartError(f"{u}: inserts {rec}, which the cell already has (version {cur})")
                version[k.ident] = k.rver
                counts["inserted"] += int(k.rcnm == 100)
            elif k.ruin in (RUIN_DELETE, RUIN_MODIFY):
                verb = "deletes" if k.ruin == RUIN_DELETE else "modifies"
                if cur is None:
                    raise ChartError(f"{u}: {verb} {rec}, which the cell does not have (deleted or never inserted)")
                if k.rver != cur + 1:
                    raise ChartError(f"{u}: {verb} {rec} with RVER {k.rver}; the record is at version {cur}, "
                                     f"so the update must have RVER {cur + 1}")  # fmt: skip
                if k.ruin == RUIN_DELETE:
                    del version[k.ident]
                    counts["deleted"] += int(k.rcnm == 100)
                else:
                    version[k.ident] = k.rver
                    counts["modified"] += int(k.rcnm == 100)
            else:
                raise ChartError(f"{u}: {rec} has update instruction RUIN {k.ruin}; S-57 knows 1, 2 and 3")
        out.append(counts)
    return out


def _value(v: Any) -> Any:
    """A plain Python value from a pyogrio field value (None for unset / NaN)."""
    if v is None:
        return None
    if isinstance(v, np.ndarray):
        return [_value(x) for x in v.tolist()]
    if isinstance(v, (np.floating, float)):
        f = float(v)
        return None if math.isnan(f) else f
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    return v


_HSTORE = re.compile(r'"((?:[^"\\]|\\.)*)"=>"((?:[^"\\]|\\.)*)"')


def parse_other_tags(text: str | None) -> dict[str, str]:
    """OSM `other_tags` (`"k"=>"v","k2"=>"v2"`) as a dict."""
    if not text:
        return {}
    return {m.group(1).replace('\\"', '"'): m.group(2).replace('\\"', '"') for m in _HSTORE.finditer(text)}


def _read_layer(path: Path, layer: str, fmt: Format) -> tuple[list[SourceFeature], Any]:
    import pyogrio  # type: ignore[import-untyped]

    try:
        meta, _fids, geoms, fields = pyogrio.raw.read(path, layer=layer)
    except Exception as exc:  # pyogrio raises its own DataSourceError / DataLayerError
        raise ChartError(f"{path}: layer {layer}: GDAL could not read it: {exc}") from None
    names = [str(n) for n in meta["fields"]]
    out: list[SourceFeature] = []
    n = len(geoms) if geoms is not None else (len(fields[0]) if len(fields) else 0)
    shp = shapely.from_wkb(geoms) if geoms is not None else np.full(n, None, dtype=object)
    if geoms is not None:
        shp = shapely.remove_repeated_points(shp, 0.0)  # S-57 rings repeat the vertex where two edges meet
    for i in range(n):
        attrs = {k: _value(col[i]) for k, col in zip(names, fields, strict=True)}
        if fmt == "osm":
            attrs.update(parse_other_tags(attrs.pop("other_tags", None)))
        out.append(SourceFeature(layer, i, shp[i], attrs))
    return out, meta.get("crs")


def read_source(path: str | Path) -> SourceData:
    """Read every layer of a chart or map file (see the module docstring); ChartError on any problem."""
    import pyogrio

    p = Path(path)
    if not p.exists():
        raise FileNotFoundError(f"chart file {str(p)!r} does not exist")
    if not p.is_file():
        raise ChartError(f"{p}: not a file")
    fmt = detect_format(p)
    files: tuple[Path, ...] = (p,)
    if fmt == "s57":
        check_iso8211(p)
        updates = s57_update_files(p)
        for u in updates:
            check_iso8211(u)
        update_counts = check_s57_updates(p, updates)
        files = (p, *updates)
    try:
        layers = [str(row[0]) for row in pyogrio.list_layers(p)]
        driver = pyogrio.read_info(p, layer=layers[0])["driver"] if layers else None
    except Exception as exc:
        what = "an S-57 cell" if fmt == "s57" else "a vector file GDAL can read"
        raise ChartError(f"{p}: not {what}: {' '.join(str(exc).split())}") from None
    expected = {"s57": "S57", "osm": "OSM"}.get(fmt)
    if expected is not None and driver != expected:
        raise ChartError(f"{p}: not {'an S-57 cell' if fmt == 's57' else 'an OSM file'} (GDAL reads it as {driver})")
    features: list[SourceFeature] = []
    info: dict[str, Any] = {"driver": driver}
    for layer in layers:
        feats, crs = _read_layer(p, layer, fmt)
        if fmt == "s57" and layer in S57_META_LAYERS:
            if feats:
                info.update(_s57_info(p, feats[0].attrs))
            continue
        if fmt == "vector" and feats:
            _check_crs(p, layer, crs)
        features.extend(feats)
    if fmt == "s57" and "scale" not in info:
        raise ChartError(f"{p}: an S-57 cell without a data set identification record (DSID)")
    if fmt == "s57":
        info["updates"] = update_counts
    return SourceData(p, fmt, files, tuple(features), info)


def _s57_info(path: Path, dsid: dict[str, Any]) -> dict[str, Any]:
    hdat = dsid.get("DSPM_HDAT")
    if hdat is not None and int(hdat) != 2:
        raise ChartError(
            f"{path}: unknown horizontal datum (DSPM HDAT = {int(hdat)}); asvsim reads cells in WGS 84 (HDAT = 2) only"
        )
    return {
        "scale": dsid.get("DSPM_CSCL"),
        "edition": dsid.get("DSID_EDTN"),
        "update": dsid.get("DSID_UPDN"),
        "issue_date": dsid.get("DSID_ISDT"),
        "update_date": dsid.get("DSID_UADT"),
        "name": dsid.get("DSID_DSNM"),
        "agency": dsid.get("DSID_AGEN"),
        "horizontal_datum": "WGS 84",
    }


def _check_crs(path: Path, layer: str, crs: Any) -> None:
    if crs is None:
        raise ChartError(f"{path}: layer {layer}: unknown CRS (the file names none); use WGS 84 lon/lat (EPSG:4326)")
    if str(crs) not in _WGS84_CRS:
        raise ChartError(
            f"{path}: layer {layer}: CRS {crs} is not supported; reproject to WGS 84 lon/lat (EPSG:4326) first"
        )
