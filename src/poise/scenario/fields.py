"""Readers of scenario fields that reject bad values with a message naming the field.

Every reader takes the parsed YAML value, the dotted path of the field in the file
(``contacts[2].mu``) and returns a clean Python value, or raises
:class:`~poise.errors.ScenarioError` whose message names the field, the value
expected, the value received and the fix, e.g.::

    contacts[2].mu must be a number >= 0, got -0.3; give a Coulomb coefficient >= 0
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, Final

from poise.errors import ScenarioError

__all__ = [
    "LONGEST_RECEIVED",
    "MINIMUM_NORMAL_NORM",
    "check_keys",
    "fail",
    "read_choice",
    "read_integer",
    "read_mapping",
    "read_number",
    "read_points",
    "read_string",
    "read_unit_vector",
    "read_vector",
    "require",
]

MINIMUM_NORMAL_NORM: Final[float] = 1e-9  # [-], below this a normal counts as zero
LONGEST_RECEIVED: Final[int] = 120  # [characters] of a received value quoted in an error


def _quote(received: Any) -> str:
    """Return ``repr(received)``, cut to :data:`LONGEST_RECEIVED` characters (one line)."""
    text = repr(received)
    if len(text) <= LONGEST_RECEIVED:
        return text
    return f"{text[: LONGEST_RECEIVED - 20]}... ({len(text)} characters)"


def fail(path: str, expected: str, received: Any, fix: str) -> ScenarioError:
    """Return the error for field ``path``: what was expected, what came, how to fix it."""
    return ScenarioError(f"{path} must be {expected}, got {_quote(received)}; {fix}")


def check_keys(mapping: Mapping[str, Any], path: str, accepted: Sequence[str]) -> None:
    """Raise naming the first key of ``mapping`` (at ``path``) that is not in ``accepted``."""
    for key in mapping:
        if key not in accepted:
            raise fail(
                f"{path}.{key}",
                f"one of the keys {tuple(accepted)}",
                key,
                "remove it or check its spelling",
            )


def require(mapping: Mapping[str, Any], key: str, path: str, expected: str) -> Any:
    """Return ``mapping[key]`` or raise naming the missing field ``path.key``."""
    if key not in mapping:
        where = f"{path}.{key}" if path else key
        raise ScenarioError(f"{where} is missing; add it ({expected})")
    return mapping[key]


def read_mapping(value: Any, path: str, expected: str = "a mapping") -> Mapping[str, Any]:
    """Return ``value`` if it is a mapping with string keys."""
    if not isinstance(value, Mapping):
        raise fail(path, expected, value, "write it as `key: value` lines")
    for key in value:
        if not isinstance(key, str):
            raise fail(f"{path} keys", "names", key, "write the key as a name, or quote it")
    return value


def read_number(
    value: Any,
    path: str,
    *,
    minimum: float | None = None,
    strictly_positive: bool = False,
    fix: str = "give a number",
) -> float:
    """Return ``value`` as a finite float, optionally ``>= minimum`` or ``> 0``."""
    expected = "a finite number"
    if strictly_positive:
        expected = "a number > 0"
    elif minimum is not None:
        expected = f"a number >= {minimum:g}"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise fail(path, expected, value, fix)
    number = float(value)
    if not math.isfinite(number):
        raise fail(path, expected, value, fix)
    if strictly_positive and number <= 0.0:
        raise fail(path, expected, value, fix)
    if minimum is not None and number < minimum:
        raise fail(path, expected, value, fix)
    return number


def read_integer(value: Any, path: str, *, minimum: int, fix: str) -> int:
    """Return ``value`` as an int ``>= minimum``."""
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise fail(path, f"an integer >= {minimum}", value, fix)
    return int(value)


def read_string(value: Any, path: str, *, fix: str) -> str:
    """Return ``value`` if it is a non-empty string."""
    if not isinstance(value, str) or not value:
        raise fail(path, "a non-empty string", value, fix)
    return value


def read_choice(value: Any, path: str, choices: Sequence[str]) -> str:
    """Return ``value`` if it is one of ``choices``."""
    listed = ", ".join(repr(choice) for choice in choices)
    if not isinstance(value, str) or value not in choices:
        raise fail(path, f"one of {listed}", value, f"use one of {listed}")
    return value


def read_vector(value: Any, path: str, *, length: int = 3) -> tuple[float, ...]:
    """Return ``value`` as a tuple of ``length`` finite floats."""
    expected = f"a list of {length} numbers"
    if (
        isinstance(value, (str, bytes, Mapping))
        or not isinstance(value, Sequence)
        or len(value) != length
    ):
        raise fail(path, expected, value, f"write it as [{', '.join(['x', 'y', 'z'][:length])}]")
    return tuple(
        read_number(item, f"{path}[{index}]", fix=f"write {path} as {length} numbers")
        for index, item in enumerate(value)
    )


def read_unit_vector(value: Any, path: str) -> tuple[float, float, float]:
    """Return ``value`` (3 numbers, not all zero) normalised to unit length."""
    x, y, z = read_vector(value, path, length=3)
    norm = math.sqrt(x * x + y * y + z * z)
    if norm < MINIMUM_NORMAL_NORM:
        raise fail(
            path,
            "a non-zero vector",
            list(value),
            "give the contact normal, pointing from the environment into the body",
        )
    return (x / norm, y / norm, z / norm)


def read_points(value: Any, path: str, *, minimum_count: int) -> tuple[tuple[float, ...], ...]:
    """Return ``value`` as a tuple of at least ``minimum_count`` 3-D points."""
    if (
        isinstance(value, (str, bytes, Mapping))
        or not isinstance(value, Sequence)
        or len(value) < minimum_count
    ):
        raise fail(
            path,
            f"a list of at least {minimum_count} points [x, y, z]",
            value,
            "list the vertices of the contact surface, one [x, y, z] per vertex",
        )
    return tuple(read_vector(item, f"{path}[{index}]") for index, item in enumerate(value))
