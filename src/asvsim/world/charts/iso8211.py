"""ISO/IEC 8211 records of S-57 files: the record keys (FRID / VRID) and the data set's DSID.

S-57 (IHO S-57 3.1, part 3) stores every record as an ISO 8211 data record: a 24-byte leader
(record length in bytes 0-4, base address of the field area in 12-16, the sizes of the directory's
length / position / tag entries in 20, 21, 23), a directory of (tag, length, position) entries
ending with the field terminator 0x1e, then the fields. The first record of a file is the data
descriptive record (leader identifier "L"), the others data records ("D" / "R").

The key fields are binary (S-57 part 3, 7.6.1 and 7.7.1):

- FRID (feature record): RCNM b11 (100), RCID b14, PRIM b11, GRUP b11, OBJL b12, RVER b12, RUIN b11;
- VRID (vector record): RCNM b11 (110 / 120 / 130 / 140), RCID b14, RVER b12, RUIN b11;

RVER is the record's version (1 when inserted, +1 with each update), RUIN the update instruction
(1 insert, 2 delete, 3 modify). DSID holds, after RCNM b11, RCID b14, EXPP b11, INTU b11, the
unit-terminated (0x1f) text subfields DSNM, EDTN, UPDN, UADT, ISDT.

`asvsim.world.charts.reader` uses this to check update files before GDAL applies them (GDAL skips
an update it cannot apply with a warning only); `asvsim.world.charts.s57write` to write delete and
modify records (GDAL's writer writes inserts only).
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path

RUIN_INSERT, RUIN_DELETE, RUIN_MODIFY = 1, 2, 3
_FIELD_END = 0x1E
_UNIT_END = 0x1F


class Iso8211Error(ValueError):
    """A byte sequence that is not a well-formed ISO 8211 record."""


@dataclass(frozen=True)
class RecordKey:
    """The key of one S-57 data record.

    Attributes:
        tag: "FRID" or "VRID".
        rcnm: record name (100 feature; 110 isolated node, 120 connected node, 130 edge, 140 face).
        rcid: record id.
        rver: record version.
        ruin: update instruction (1 insert, 2 delete, 3 modify).
        offset: byte offset of the key field's data in the file (RVER and RUIN sit at +9 / +11 in a
            FRID, +5 / +7 in a VRID).
    """

    tag: str
    rcnm: int
    rcid: int
    rver: int
    ruin: int
    offset: int

    @property
    def ident(self) -> tuple[int, int]:
        """(rcnm, rcid): what identifies the record across a cell and its updates."""
        return self.rcnm, self.rcid


def fields(data: bytes) -> list[tuple[bytes, list[tuple[str, int, int]]]]:
    """Every record of an ISO 8211 file: (leader, [(tag, start, length) of each field])."""
    out = []
    pos = 0
    while pos < len(data):
        leader = data[pos : pos + 24]
        if len(leader) < 24 or not leader[:5].isdigit():
            raise Iso8211Error(f"bad record leader at byte {pos}")
        length = int(leader[:5])
        try:
            base = int(leader[12:17])
            s_len, s_pos, s_tag = int(leader[20:21]), int(leader[21:22]), int(leader[23:24])
        except ValueError:
            raise Iso8211Error(f"bad record leader at byte {pos}") from None
        if length < 24 or pos + length > len(data) or not 24 < base <= length:
            raise Iso8211Error(f"record at byte {pos} does not fit the file")
        entry = s_tag + s_len + s_pos
        entries = []
        d = pos + 24
        while d + entry <= pos + base and data[d] != _FIELD_END:
            tag = data[d : d + s_tag].decode("ascii", "replace")
            f_len = int(data[d + s_tag : d + s_tag + s_len])
            f_pos = int(data[d + s_tag + s_len : d + entry])
            entries.append((tag, pos + base + f_pos, f_len))
            d += entry
        out.append((leader, entries))
        pos += length
    return out


def record_keys(path: str | Path) -> list[RecordKey]:
    """The FRID / VRID key of every data record of an S-57 file, in file order."""
    data = Path(path).read_bytes()
    keys = []
    for leader, entries in fields(data)[1:]:
        del leader
        for tag, start, length in entries:
            if tag == "FRID" and length >= 12:
                rcnm, rcid, _prim, _grup, _objl, rver, ruin = struct.unpack_from("<BIBBHHB", data, start)
                keys.append(RecordKey(tag, rcnm, rcid, rver, ruin, start))
            elif tag == "VRID" and length >= 8:
                rcnm, rcid, rver, ruin = struct.unpack_from("<BIHB", data, start)
                keys.append(RecordKey(tag, rcnm, rcid, rver, ruin, start))
    return keys


def dsid_text(path: str | Path) -> dict[str, str]:
    """DSNM, EDTN, UPDN, UADT, ISDT of the file's DSID field ({} when it has none)."""
    data = Path(path).read_bytes()
    for _leader, entries in fields(data)[1:]:
        for tag, start, length in entries:
            if tag == "DSID":
                text = data[start + 7 : start + length].split(bytes([_UNIT_END]))
                names = ("DSNM", "EDTN", "UPDN", "UADT", "ISDT")
                return {n: t.decode("ascii", "replace") for n, t in zip(names, text, strict=False)}
    return {}


def set_versions(path: str | Path, changes: dict[tuple[str, int], tuple[int, int]]) -> int:
    """Rewrite RVER and RUIN of records in place: {(tag, rcid): (rver, ruin)}; returns how many changed.

    The record lengths do not change (both are fixed-width binary subfields).
    """
    p = Path(path)
    data = bytearray(p.read_bytes())
    done = 0
    for k in record_keys(p):
        want = changes.get((k.tag, k.rcid))
        if want is None:
            continue
        rver, ruin = want
        at = k.offset + (9 if k.tag == "FRID" else 5)
        struct.pack_into("<HB", data, at, rver, ruin)
        done += 1
    p.write_bytes(bytes(data))
    return done
