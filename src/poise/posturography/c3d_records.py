"""The chain of records of a C3D parameter section, walked before ezc3d reads it.

A C3D parameter section (C3D specification, "The Parameter Section") starts with
a 4-byte header (byte 3: its count of 512-byte blocks; byte 4: the processor type,
84 Intel, 85 DEC, 86 MIPS) followed by group and parameter records:

========  ==================================================================
bytes     field
========  ==================================================================
1         name length ``n`` (signed; negative when locked; 0 ends the section)
1         id: negative for a group, the positive id of its group for a parameter
``n``     name
2         pointer to the next record, counted from this field (0: last record)
--------  ------------------------------------------------------------------
group     1 byte description length ``d``, ``d`` bytes of description
parameter 1 byte type (−1 char, 1 byte, 2 int16, 4 float), 1 byte dimension
          count ``k`` ≤ 7, ``k`` bytes of dimensions, |type| · Π dims bytes of
          data (one element for ``k = 0``), 1 byte ``d``, ``d`` bytes
========  ==================================================================

ezc3d (1.6) follows the pointers without checking them: a file whose records
point outside the section, or whose dimensions ask for more data than the record
holds, can crash the interpreter (a segmentation fault) or hang it; so does a file
with analog samples and an ``ANALOG`` group but no ``ANALOG:SCALE`` or
``ANALOG:OFFSET`` (a damaged name, or a parameter whose group id names no group).
This walk checks that every record lies inside the section, that each pointer
moves forward and that those two parameters exist when the header announces
analog samples, so that such a file is refused with a
:class:`~poise.errors.DataError` instead.
"""

from __future__ import annotations

from pathlib import Path
from typing import Final, Literal

from poise.errors import DataError

__all__ = ["check_parameter_records"]

BLOCK: Final[int] = 512  # [bytes], a C3D block
PROCESSORS: Final[tuple[int, ...]] = (84, 85, 86)  # Intel, DEC, MIPS (big-endian)
PARAMETER_TYPES: Final[tuple[int, ...]] = (-1, 1, 2, 4)  # char, byte, int16, float
MAX_DIMENSIONS: Final[int] = 7
ANALOG_REQUIRED: Final[tuple[str, ...]] = ("SCALE", "OFFSET")  # ezc3d needs them for analogs


def _signed(byte: int) -> int:
    return byte - 256 if byte > 127 else byte


def _section(path: Path) -> tuple[bytes, bool, int] | None:
    """Return the parameter section's bytes, whether it is big-endian, and the
    header's analog samples per 3D frame (word 3); None if the section is not found.

    None when the header is too odd to locate the section: ezc3d then reports
    the file itself. The section runs over its own block count, or up to the data
    block of the header if that lies further (some writers leave the count short).
    """
    with path.open("rb") as handle:
        header = handle.read(BLOCK)
        if len(header) < BLOCK or header[0] < 2:
            return None
        start = (header[0] - 1) * BLOCK
        handle.seek(start)
        head = handle.read(4)
        if len(head) < 4 or head[3] not in PROCESSORS:
            return None
        big_endian = head[3] == PROCESSORS[-1]
        order: Literal["big", "little"] = "big" if big_endian else "little"
        data_block = int.from_bytes(header[16:18], order)
        analogs = int.from_bytes(header[4:6], order)
        blocks = max(head[2], data_block - header[0])
        handle.seek(start)
        return handle.read(blocks * BLOCK), big_endian, analogs


def check_parameter_records(path: Path) -> None:
    """Raise :class:`DataError` if the records of the parameter section are not a chain.

    Checked: every record (name, pointer and body) lies inside the section, each
    pointer moves forward, a parameter's type is one of the four and its dimension
    count at most 7, and its data and description end before the next record;
    with analog samples and an ``ANALOG`` group, ``ANALOG:SCALE`` and ``ANALOG:OFFSET``
    exist.
    """
    found = _section(path)
    if found is None:
        return
    section, big_endian, analogs = found
    order: Literal["big", "little"] = "big" if big_endian else "little"
    size = len(section)

    def refuse(position: int, what: str) -> DataError:
        return DataError(
            f"{path.name} is not a readable C3D file: its parameter record at byte "
            f"{position} of the parameter section {what}; the file is damaged, copy or "
            "export the trial again"
        )

    groups: dict[int, str] = {}
    parameters: list[tuple[int, str]] = []
    position = 4
    while position + 2 <= size:
        name_length = abs(_signed(section[position]))
        if name_length == 0:
            break  # the end of the records
        identifier = _signed(section[position + 1])
        name = section[position + 2 : position + 2 + name_length].decode("latin-1").upper()
        pointer_at = position + 2 + name_length
        body = pointer_at + 2
        if body > size:
            raise refuse(position, "runs past the end of the section")
        pointer = int.from_bytes(section[pointer_at:body], order)
        following = pointer_at + pointer if pointer else size
        if pointer and not body <= following <= size:
            raise refuse(position, f"points to byte {following}, outside the section")
        if identifier < 0:  # a group: its description
            groups[-identifier] = name
            end = body + 1 + section[body] if body < size else size + 1
        elif identifier > 0:  # a parameter: type, dimensions, data, description
            parameters.append((identifier, name))
            if body + 2 > following:
                raise refuse(position, "ends before its type and dimensions")
            kind, count = _signed(section[body]), section[body + 1]
            if kind not in PARAMETER_TYPES:
                raise refuse(position, f"has type {kind}, not one of {PARAMETER_TYPES}")
            if count > MAX_DIMENSIONS:
                raise refuse(position, f"has {count} dimensions, more than {MAX_DIMENSIONS}")
            elements = 1
            for dimension in section[body + 2 : body + 2 + count]:
                elements *= dimension
            data_end = body + 2 + count + abs(kind) * elements
            end = data_end + 1 + section[data_end] if data_end < following else size + 1
        else:
            raise refuse(position, "has id 0 (neither a group nor a parameter)")
        if end > following:
            raise refuse(position, "holds more bytes than lie before the next record")
        if not pointer:
            break  # the last record
        position = following
    if analogs > 0 and "ANALOG" in groups.values():
        present = {name for group, name in parameters if groups.get(group) == "ANALOG"}
        missing = [f"ANALOG:{name}" for name in ANALOG_REQUIRED if name not in present]
        if missing:
            raise DataError(
                f"{path.name} is not a readable C3D file: it holds analog samples but no "
                f"{' or '.join(missing)} parameter; the file is damaged, copy or export the "
                "trial again"
            )
