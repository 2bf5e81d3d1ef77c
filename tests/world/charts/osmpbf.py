"""Write small OSM files by hand, as OSM XML and as OSM PBF, from one set of nodes and ways (tests).

GDAL reads .pbf but cannot write it, so the PBF is encoded here from the format's definition
(OSM wiki "PBF Format"; fileformat.proto and osmformat.proto), protobuf wire format by hand:

- the file is a sequence of blocks: a 4-byte big-endian length, a `BlobHeader` (type 1: "OSMHeader"
  or "OSMData", datasize 3), then a `Blob` (raw_size 2, zlib_data 3: the zlib-compressed block);
- the first block is a `HeaderBlock` (required_features 4: "OsmSchema-V0.6", "DenseNodes";
  writingprogram 16); the next a `PrimitiveBlock` (stringtable 1, primitivegroup 2, granularity 17);
- a `PrimitiveGroup` holds one kind: `DenseNodes` (field 2: ids 1, lats 8, lons 9 as delta-coded
  packed sint64, keys_vals 10 packed int32 string indices, 0 ends a node's tags), plain `Node`s
  (field 1: id 1 sint64, keys 2 / vals 3 packed uint32, lat 8 / lon 9 sint64) or `Way`s (field 3:
  id 1 int64, keys 2, vals 3, refs 8 delta-coded packed sint64);
- coordinates: degrees = 1e-9 * (offset + granularity * value); here granularity 100, offsets 0,
  so values are 1e-7 degrees and the XML writes the same values with 7 decimals.

Wire format: keys are varints (field << 3 | wire type; 0 varint, 2 length-delimited); sint64
zigzag-encoded ((n << 1) ^ (n >> 63)); packed repeated fields are one length-delimited run of varints.
"""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass, field
from pathlib import Path

GRANULARITY = 100  # nanodegrees per unit: 1e-7 degrees


@dataclass
class OsmData:
    """Nodes (id -> (lat, lon) in 1e-7 degrees, tags) and ways (id -> node ids, tags)."""

    nodes: dict[int, tuple[int, int, dict[str, str]]] = field(default_factory=dict)
    ways: dict[int, tuple[list[int], dict[str, str]]] = field(default_factory=dict)

    def node(self, i: int, lat_deg: float, lon_deg: float, tags: dict[str, str] | None = None) -> None:
        """Add a node at (lat, lon) degrees, rounded to 1e-7 degrees (the PBF's resolution here)."""
        self.nodes[i] = (round(lat_deg * 1e7), round(lon_deg * 1e7), dict(tags or {}))

    def way(self, i: int, refs: list[int], tags: dict[str, str]) -> None:
        """Add a way through the nodes `refs` (closed when the last equals the first)."""
        self.ways[i] = (list(refs), dict(tags))


# --- protobuf wire format ---------------------------------------------------------------------
def varint(n: int) -> bytes:
    """Unsigned varint (7 bits a byte, low first, high bit = more); n >= 0."""
    if n < 0:
        raise ValueError(f"varint of a negative number {n}")
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        if n:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


def zigzag(n: int) -> int:
    """sint64 zigzag: 0, -1, 1, -2, ... -> 0, 1, 2, 3, ..."""
    return (n << 1) ^ (n >> 63)


def key(fieldno: int, wire: int) -> bytes:
    return varint((fieldno << 3) | wire)


def f_varint(fieldno: int, n: int) -> bytes:
    return key(fieldno, 0) + varint(n)


def f_bytes(fieldno: int, data: bytes) -> bytes:
    return key(fieldno, 2) + varint(len(data)) + data


def f_packed(fieldno: int, values: list[int]) -> bytes:
    return f_bytes(fieldno, b"".join(varint(v) for v in values))


def deltas(values: list[int]) -> list[int]:
    return [v - p for v, p in zip(values, [0, *values[:-1]], strict=True)]


# --- PBF blocks -------------------------------------------------------------------------------
def _block(kind: str, raw: bytes) -> bytes:
    blob = f_varint(2, len(raw)) + f_bytes(3, zlib.compress(raw))
    header = f_bytes(1, kind.encode()) + f_varint(3, len(blob))
    return struct.pack(">I", len(header)) + header + blob


class _Strings:
    def __init__(self) -> None:
        self.table: list[bytes] = [b""]  # index 0 is the empty string (DenseNodes' tag end)
        self.index: dict[str, int] = {}

    def __call__(self, s: str) -> int:
        if s not in self.index:
            self.index[s] = len(self.table)
            self.table.append(s.encode())
        return self.index[s]


def write_pbf(data: OsmData, path: Path, plain_tagged_nodes: bool = True) -> Path:
    """The data as an OSM PBF file: untagged nodes as DenseNodes, tagged ones as plain Nodes
    (`plain_tagged_nodes`, else DenseNodes too), then the ways; one PrimitiveBlock."""
    st = _Strings()
    ids = sorted(data.nodes)
    dense_ids = [i for i in ids if not (plain_tagged_nodes and data.nodes[i][2])]
    plain_ids = [i for i in ids if i not in set(dense_ids)]
    groups = []
    if dense_ids:
        kv: list[int] = []
        for i in dense_ids:
            for k, v in data.nodes[i][2].items():
                kv += [st(k), st(v)]
            kv.append(0)
        lats = [data.nodes[i][0] for i in dense_ids]
        lons = [data.nodes[i][1] for i in dense_ids]
        dense = (
            f_packed(1, [zigzag(d) for d in deltas(dense_ids)])
            + f_packed(8, [zigzag(d) for d in deltas(lats)])
            + f_packed(9, [zigzag(d) for d in deltas(lons)])
            + f_packed(10, kv)
        )
        groups.append(f_bytes(2, dense))
    if plain_ids:
        nodes = b""
        for i in plain_ids:
            lat, lon, tags = data.nodes[i]
            msg = (
                f_varint(1, zigzag(i))
                + f_packed(2, [st(k) for k in tags])
                + f_packed(3, [st(v) for v in tags.values()])
                + f_varint(8, zigzag(lat))
                + f_varint(9, zigzag(lon))
            )
            nodes += f_bytes(1, msg)
        groups.append(nodes)
    if data.ways:
        ways = b""
        for i in sorted(data.ways):
            refs, tags = data.ways[i]
            msg = (
                f_varint(1, i)
                + f_packed(2, [st(k) for k in tags])
                + f_packed(3, [st(v) for v in tags.values()])
                + f_packed(8, [zigzag(d) for d in deltas(refs)])
            )
            ways += f_bytes(3, msg)
        groups.append(ways)
    table = f_bytes(1, b"".join(f_bytes(1, s) for s in st.table))
    block = table + b"".join(f_bytes(2, g) for g in groups) + f_varint(17, GRANULARITY)
    header = f_bytes(4, b"OsmSchema-V0.6") + f_bytes(4, b"DenseNodes") + f_bytes(16, b"asvsim-tests")
    path.write_bytes(_block("OSMHeader", header) + _block("OSMData", block))
    return path


def write_xml(data: OsmData, path: Path) -> Path:
    """The same data as OSM XML (coordinates with 7 decimals: the same values as the PBF)."""

    def esc(s: str) -> str:
        return s.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;").replace(">", "&gt;")

    out = ['<?xml version="1.0" encoding="UTF-8"?>', '<osm version="0.6" generator="asvsim-tests">']
    for i in sorted(data.nodes):
        lat, lon, tags = data.nodes[i]
        attrs = f'id="{i}" version="1" lat="{lat / 1e7:.7f}" lon="{lon / 1e7:.7f}"'
        if tags:
            out.append(f"<node {attrs}>")
            out += [f'<tag k="{esc(k)}" v="{esc(v)}"/>' for k, v in tags.items()]
            out.append("</node>")
        else:
            out.append(f"<node {attrs}/>")
    for i in sorted(data.ways):
        refs, tags = data.ways[i]
        out.append(f'<way id="{i}" version="1">')
        out += [f'<nd ref="{r}"/>' for r in refs]
        out += [f'<tag k="{esc(k)}" v="{esc(v)}"/>' for k, v in tags.items()]
        out.append("</way>")
    out.append("</osm>")
    path.write_text("\n".join(out) + "\n")
    return path
