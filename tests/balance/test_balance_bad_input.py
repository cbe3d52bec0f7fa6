"""Bad input to the balance layer: a precise error or an answer, never NaN or a deep traceback."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from poise import balance
from poise.balance.analyze import analyze
from poise.contact import Contact, Stance
from poise.errors import ModelError, ShapeError

MASS = 70.0  # [kg]
COM = (0.0, 0.0, 0.9)  # [m]
LENGTH = 0.9  # [m]


def _feet() -> Stance:
    return Stance(
        [
            Contact.rectangle([0.0, 0.1, 0.0], [0, 0, 1], 0.1, 0.05, 0.7),
            Contact.rectangle([0.0, -0.1, 0.0], [0, 0, 1], 0.1, 0.05, 0.7),
        ]
    )


def _wall() -> Stance:
    """Two points on a vertical wall: no CoM position is statically balanced."""
    return Stance(
        [Contact.point([0.0, 0.0, 0.0], [1, 0, 0], 0.5), Contact.point([0, 0, 1.0], [1, 0, 0], 0.5)]
    )


def test_an_empty_static_region_is_a_report_not_an_error() -> None:
    """analyze on a stance that holds no CoM says "not balanced" with its reason."""
    report = analyze(_wall(), MASS, COM, com_velocity=[0.1, 0.0, 0.0])
    assert report.statically_balanced is False
    assert report.static_com_region == ()
    assert report.com_margin is None
    assert "empty static CoM region" in report.reason
    assert report.to_dict()["static_com_region"] == []


_NON_FINITE = st.sampled_from([math.nan, math.inf, -math.inf])


@given(value=_NON_FINITE, index=st.integers(0, 2), which=st.sampled_from(["com", "com_velocity"]))
def test_xcom_rejects_non_finite_input(value: float, index: int, which: str) -> None:
    """xcom raises ShapeError naming com or com_velocity for any NaN or inf, never returns NaN."""
    arrays = {"com": np.array(COM), "com_velocity": np.zeros(3)}
    arrays[which][index] = value
    with pytest.raises(ShapeError, match=f"^{which} must be finite"):
        balance.xcom(arrays["com"], arrays["com_velocity"], LENGTH)


def test_xcom_names_the_row_of_a_non_finite_sample() -> None:
    """In an (n, 3) trajectory the message gives the first non-finite row."""
    com = np.tile(COM, (4, 1))
    com[2, 0] = math.nan
    with pytest.raises(ShapeError, match="at row 2"):
        balance.xcom(com, np.zeros((4, 3)), LENGTH)


def test_analyze_rejects_a_mass_that_is_not_a_number() -> None:
    """A mass given as text is a ShapeError naming mass, not a bare float() ValueError."""
    with pytest.raises(ShapeError, match="mass must be a positive number of kg, got 'abc'"):
        analyze(_feet(), "abc", COM)  # type: ignore[arg-type]


def test_analyze_names_the_missing_inputs() -> None:
    """Without mass or com the message shows what was received."""
    with pytest.raises(ShapeError, match=r"got mass=None, com=\(0.0, 0.0, 0.9\)"):
        analyze(_feet(), None, COM)


def test_analyze_shows_the_non_finite_com() -> None:
    """A NaN CoM is reported with its value."""
    with pytest.raises(ShapeError, match=r"com must be 3 finite numbers, got \[nan, 0.0, 1.0\]"):
        analyze(_feet(), MASS, [math.nan, 0.0, 1.0])


def test_analyze_explains_a_com_below_the_contacts() -> None:
    """With the default leg length and a CoM below the feet, the error says to pass leg_length."""
    with pytest.raises(ModelError, match="pass leg_length"):
        analyze(_feet(), MASS, [0.0, 0.0, -1.0], com_velocity=[0.0, 0.0, 0.0])
