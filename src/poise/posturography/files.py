"""Read the force plates of a file by its kind (C3D or text export) and select one."""

from __future__ import annotations

import inspect
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from poise.errors import DataError
from poise.posturography.c3d import read_c3d_force_plates
from poise.posturography.recording import ForcePlateRecording
from poise.posturography.text_export import read_text_export

__all__ = ["EXAMPLE_RECORDING", "TEXT_SUFFIXES", "read_force_plates", "select_plate"]

TEXT_SUFFIXES: tuple[str, ...] = (".csv", ".tsv", ".txt")

EXAMPLE_RECORDING: Path = Path(__file__).resolve().parent / "data" / "quiet_standing_example.csv"
"""A synthetic 20 s quiet-standing text export (see examples/make_quiet_standing_example.py)."""


def read_force_plates(path: str | Path, **text_options: Any) -> tuple[ForcePlateRecording, ...]:
    """Return the plates of ``path``: every plate of a ``.c3d``, the one plate of a text export.

    ``text_options`` go to :func:`~poise.posturography.text_export.read_text_export`.

    Raises:
        DataError: unknown file kind, an unknown option or one given for a C3D file,
            or any reading error of the readers.
    """
    file_path = Path(path)
    suffix = file_path.suffix.lower()
    accepted = [
        name
        for name, parameter in inspect.signature(read_text_export).parameters.items()
        if parameter.kind is inspect.Parameter.KEYWORD_ONLY
    ]
    unknown = sorted(set(text_options) - set(accepted))
    if unknown:
        raise DataError(
            f"read_force_plates got unknown options {unknown}; the text-export options are "
            f"{accepted}"
        )
    if suffix == ".c3d":
        if text_options:
            raise DataError(
                f"{file_path.name} is a C3D file, which carries its own rates, units and plate "
                f"geometry; the text-export options {sorted(text_options)} do not apply to it"
            )
        return read_c3d_force_plates(file_path)
    if suffix in TEXT_SUFFIXES:
        return (read_text_export(file_path, **text_options),)
    raise DataError(
        f"{file_path.name}: unknown file kind {suffix!r}; expected .c3d or a text export "
        f"{TEXT_SUFFIXES}"
    )


def select_plate(
    recordings: Sequence[ForcePlateRecording], plate_number: int
) -> ForcePlateRecording:
    """Return plate ``plate_number`` (counted from 1, as C3D numbers them).

    Raises:
        DataError: ``plate_number`` is not in ``1..len(recordings)``.
    """
    if not isinstance(plate_number, (int, np.integer)) or not 1 <= plate_number <= len(recordings):
        raise DataError(
            f"plate number must be in 1..{len(recordings)} (the file has {len(recordings)} "
            f"force plate(s)), got {plate_number!r}"
        )
    return recordings[plate_number - 1]
