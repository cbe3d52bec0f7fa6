"""Argument types of the ``poise`` sub-commands: checked when the command line is parsed.

Each factory returns a callable for ``argparse``'s ``type=``: it turns the text of
an option into its value or raises :class:`argparse.ArgumentTypeError`, which
argparse prints as ``poise CMD: error: argument --OPTION: MESSAGE`` with exit status
2, before any computation starts. The messages name what was expected, what was
received and the fix, like the library's errors.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Final

__all__ = [
    "FIGURE_SUFFIXES",
    "output_directory",
    "output_file",
    "positive_number",
]

FIGURE_SUFFIXES: Final[tuple[str, ...]] = (".png", ".svg", ".pdf", ".jpg", ".jpeg", ".eps", ".tif")
"""Figure files the Matplotlib back-end ``Agg`` writes, chosen by the file's suffix."""


def _blocking_file(path: Path) -> Path | None:
    """Return the first ancestor of ``path`` that exists and is not a directory, if any."""
    for parent in path.parents:
        if parent.exists():
            return None if parent.is_dir() else parent
    return None


def output_file(suffixes: Sequence[str]) -> Callable[[str], Path]:
    """Return the type of an option naming a file to write, ending in one of ``suffixes``."""
    listed = (
        " or ".join(suffixes)
        if len(suffixes) < 3
        else f"{', '.join(suffixes[:-1])} or {suffixes[-1]}"
    )

    def parse(text: str) -> Path:
        path = Path(text)
        if path.is_dir():
            raise argparse.ArgumentTypeError(
                f"must name a file ending in {listed}, got {text!r}, which is a directory; "
                f"give a file name such as {str(path / ('poise' + suffixes[0]))!r}"
            )
        if path.suffix.lower() not in suffixes:
            raise argparse.ArgumentTypeError(
                f"must name a file ending in {listed}, got {text!r}; add the suffix"
            )
        blocking = _blocking_file(path)
        if blocking is not None:
            raise argparse.ArgumentTypeError(
                f"must name a file in a directory, got {text!r}, but {str(blocking)!r} is a "
                "file; choose another folder"
            )
        return path

    return parse


def output_directory(text: str) -> Path:
    """Type of an option naming a directory to write into (created if it does not exist)."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise argparse.ArgumentTypeError(
            f"must name a directory, got {text!r}, which is a file; give a new or an "
            "existing directory"
        )
    blocking = _blocking_file(path)
    if blocking is not None:
        raise argparse.ArgumentTypeError(
            f"must name a directory, got {text!r}, but {str(blocking)!r} is a file; "
            "choose another folder"
        )
    return path


def positive_number(unit: str) -> Callable[[str], float]:
    """Return the type of an option holding a finite number > 0 in ``unit``."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and value > 0.0):
            raise argparse.ArgumentTypeError(
                f"must be a number > 0 in {unit}, got {text!r}; give a positive value"
            )
        return value

    return parse
