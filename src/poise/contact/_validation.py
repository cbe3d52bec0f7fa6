"""Validation of the array and number arguments of the contact layer.

Every check raises the matching :mod:`poise.errors` class with a message naming the
argument, the expected value and the received one, and the fix.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from poise.errors import ContactError, ShapeError

__all__ = ["as_matrix", "as_nonnegative", "as_vector"]


def as_vector(name: str, value: Any, size: int = 3) -> np.ndarray:
    """Return ``value`` as a finite float vector of shape ``(size,)`` (a new array)."""
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as error:
        raise ShapeError(
            f"{name} must be a sequence of {size} numbers, got {value!r}; pass a list or array"
        ) from error
    if array.shape != (size,):
        raise ShapeError(
            f"{name} must have shape ({size},), got {array.shape}; pass {size} coordinates"
        )
    if not np.isfinite(array).all():
        raise ContactError(f"{name} must be finite, got {array.tolist()}; remove NaN or inf")
    return array


def as_matrix(name: str, value: Any, columns: int) -> np.ndarray:
    """Return ``value`` as a finite float matrix of shape ``(k, columns)`` (a new array)."""
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as error:
        raise ShapeError(
            f"{name} must be an array of shape (k, {columns}), got {value!r}; "
            "pass one row per point"
        ) from error
    if array.ndim != 2 or array.shape[1] != columns:
        raise ShapeError(
            f"{name} must have shape (k, {columns}), got {array.shape}; pass one row per point"
        )
    if not np.isfinite(array).all():
        raise ContactError(f"{name} must be finite; remove NaN or inf from its rows")
    return array


def as_nonnegative(name: str, value: Any, unit: str) -> float:
    """Return ``value`` as a finite float ≥ 0 (``unit`` is quoted in the message)."""
    try:
        number = float(value)
    except (TypeError, ValueError) as error:
        raise ContactError(f"{name} must be a number ≥ 0 {unit}, got {value!r}") from error
    if not math.isfinite(number) or number < 0.0:
        raise ContactError(
            f"{name} must be a finite number ≥ 0 {unit}, got {number}; give a non-negative {name}"
        )
    return number
