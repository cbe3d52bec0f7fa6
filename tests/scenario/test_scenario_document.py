"""Reading a scenario file's text: YAML 1.2 numbers, duplicate keys, errors located by line."""

from __future__ import annotations

from pathlib import Path

import pytest

from poise.errors import ScenarioError
from poise.scenario.build import build_scenario
from poise.scenario.load import load_scenario, parse_scenario

BOX = """\
version: 1
body: {mass: 10.0, com: [0.0, 0.0, 1.0]}
contacts:
  - {type: point, position: [0, 0, 0], normal: [0, 0, 1], mu: MU}
"""


def _write(tmp_path: Path, text: str, name: str = "scenario.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize(("written", "value"), [("5e-1", 0.5), ("1E0", 1.0), ("1.5e1", 15.0)])
def test_exponent_numbers_are_numbers(tmp_path: Path, written: str, value: float) -> None:
    """mu: 5e-1 is 0.5 (YAML 1.2), not the string '5e-1' that PyYAML's YAML 1.1 returns."""
    scenario = load_scenario(_write(tmp_path, BOX.replace("MU", written)))
    assert scenario.contacts[0].mu == value


def test_a_key_written_twice_is_an_error_naming_both_lines(tmp_path: Path) -> None:
    """Two `mu:` in one contact were silently the last one; now both lines are named."""
    text = BOX.replace("mu: MU}", "mu: 0.5, mu: 0.9}")
    path = _write(tmp_path, text)
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    assert str(caught.value) == (
        f"scenario file {str(path)!r}: key 'mu' must appear once in its mapping, got it at "
        "line 4 and again at line 4; keep one of them"
    )
    block = "version: 1\nversion: 1\n"
    with pytest.raises(
        ScenarioError,
        match="key 'version' must appear once in its mapping, got it at line 1 and again at line 2",
    ):
        load_scenario(_write(tmp_path, block, "twice.yaml"))


def test_a_syntax_error_is_one_line_with_line_and_column(tmp_path: Path) -> None:
    """Malformed YAML gives the file, line and column on one line, not PyYAML's multi-line text."""
    path = _write(tmp_path, "version: 1\nbody: [\n")
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    message = str(caught.value)
    assert "\n" not in message
    assert message == (
        f"scenario file {str(path)!r} must be valid YAML, got a syntax error at line 3, "
        "column 1: expected the node content, but found '<stream end>'; fix the text there"
    )


def test_a_bad_field_is_located_by_its_line(tmp_path: Path) -> None:
    """A field error starts with FILE, line N: and then names the field."""
    path = _write(tmp_path, BOX.replace("MU", "-0.2"))
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    assert str(caught.value) == (
        f"{path}, line 4: contacts[0].mu must be a number >= 0, got -0.2; "
        "give a Coulomb coefficient >= 0"
    )


def test_a_missing_field_is_located_at_its_entry(tmp_path: Path) -> None:
    """A missing key is located at the entry that lacks it."""
    text = BOX.replace(", mu: MU}", "}").replace("version: 1\n", "version: 1\n\n")
    path = _write(tmp_path, text)
    with pytest.raises(ScenarioError, match=r", line 5: contacts\[0\]\.mu is missing; add it"):
        load_scenario(path)


def test_an_unknown_site_found_when_building_is_located(tmp_path: Path) -> None:
    """An unknown site is found when the mannequin is built; the error still gives its line."""
    text = (
        "version: 1\nbody:\n  mannequin: {stature: 1.75, mass: 75.0}\ncontacts:\n"
        "  - {type: site, site: l_sole, mu: 0.7}\n  - {type: site, site: l_foot, mu: 0.7}\n"
    )
    path = _write(tmp_path, text)
    with pytest.raises(ScenarioError) as caught:
        build_scenario(load_scenario(path))
    assert str(caught.value).startswith(f"{path}, line 6: contacts[1].site must be one of")
    assert "got 'l_foot'" in str(caught.value)


def test_a_scenario_without_a_file_is_not_located() -> None:
    """parse_scenario on a document (no file) keeps the bare message."""
    with pytest.raises(ScenarioError) as caught:
        parse_scenario({"version": 1, "body": {"mass": -1.0, "com": [0, 0, 1]}, "contacts": []})
    assert str(caught.value).startswith("body.mass must be a number > 0, got -1.0")


@pytest.mark.parametrize("name", ["recording.csv", "scenario.txt", "scenario"])
def test_a_file_that_is_not_yaml_is_refused_by_its_suffix(tmp_path: Path, name: str) -> None:
    """A CSV export given as a scenario is refused by name, without quoting its whole text."""
    path = _write(tmp_path, "time,Fx,Fy,Fz\n" + "0.0,1.0,2.0,700.0\n" * 200, name)
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    assert str(caught.value) == (
        f"scenario path must name a YAML file ending in .yaml or .yml, got {str(path)!r}; "
        "give a scenario file (force-plate recordings go to `poise sway`)"
    )


def test_a_long_received_value_is_cut(tmp_path: Path) -> None:
    """A document that is one long string is quoted in at most 120 characters."""
    text = "x" * 5000
    path = _write(tmp_path, text)
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    message = str(caught.value)
    assert message.startswith(
        "scenario must be a mapping with keys version, body, contacts, got 'xxx"
    )
    assert "... (5002 characters); write it as `key: value` lines" in message
    assert len(message) < 250


def test_an_unknown_top_level_key_is_located(tmp_path: Path) -> None:
    """A misspelt section (`fricton`) is named with its line."""
    path = _write(tmp_path, BOX.replace("MU", "0.5") + "fricton: {model: exact}\n")
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    assert str(caught.value).startswith(f"{path}, line 5: top-level key 'fricton' must be one of")


def test_a_merged_key_may_be_overridden(tmp_path: Path) -> None:
    """`<<: *foot` then `site:` overrides the merged site: not a duplicate key."""
    text = (
        "version: 1\nbody:\n  mannequin: {stature: 1.75, mass: 75.0}\ncontacts:\n"
        "  - &foot {type: site, site: l_sole, mu: 0.7}\n  - {<<: *foot, site: r_sole}\n"
    )
    scenario = load_scenario(_write(tmp_path, text))
    assert [(c.site, c.mu) for c in scenario.contacts] == [("l_sole", 0.7), ("r_sole", 0.7)]


def test_a_number_as_a_key_is_named(tmp_path: Path) -> None:
    """`1: 2` at the top level names the key, not the whole document."""
    path = _write(tmp_path, "version: 1\n1: 2\n" + BOX.replace("MU", "0.5").split("\n", 1)[1])
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    assert str(caught.value) == (
        "scenario keys must be names, got 1; write the key as a name, or quote it"
    )


def test_two_documents_say_so(tmp_path: Path) -> None:
    """A second `---` document is reported as such, with its line."""
    path = _write(tmp_path, "---\nversion: 1\n---\nversion: 2\n")
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    assert str(caught.value).endswith(
        "got a syntax error at line 3, column 1: expected a single document in the stream, "
        "but found another document; fix the text there"
    )
