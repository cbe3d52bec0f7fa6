"""Bad options of every command: one line naming the option, exit status 2, no traceback."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest

from poise.cli.main import main

SCENARIOS = resources.files("poise.scenario").joinpath("files")
LADDER = str(SCENARIOS.joinpath("ladder.yaml"))
RECORDING = str(
    resources.files("poise.posturography").joinpath("data", "quiet_standing_example.csv")
)


def _status(argv: list[str]) -> int:
    """Return the exit status of ``poise ARGV``: main's value, or argparse's SystemExit code."""
    try:
        return main(argv)
    except SystemExit as stop:
        return int(stop.code or 0)


def _error_line(capsys: pytest.CaptureFixture[str]) -> str:
    """Return the last line on stderr after checking that no traceback was printed."""
    error = capsys.readouterr().err
    assert "Traceback" not in error
    return error.strip().splitlines()[-1]


@pytest.fixture
def a_file(tmp_path: Path) -> Path:
    """A plain file where the options below expect a directory."""
    path = tmp_path / "plain"
    path.write_text("not a directory\n", encoding="utf-8")
    return path


def test_model_file_under_a_file_is_refused(capsys, a_file: Path) -> None:
    """--urdf FILE/x.urdf names the option and the file in the way, status 2."""
    assert _status(["model", "--urdf", str(a_file / "x.urdf")]) == 2
    line = _error_line(capsys)
    assert line.startswith("poise model: error: argument --urdf: must name a file in a directory")
    assert f"but {str(a_file)!r} is a file" in line


def test_model_file_with_the_wrong_suffix_is_refused(capsys, tmp_path: Path) -> None:
    """--mjcf m.txt asks for the .mjcf suffix and writes nothing."""
    target = tmp_path / "m.txt"
    assert _status(["model", "--mjcf", str(target)]) == 2
    assert "argument --mjcf: must name a file ending in .mjcf or .xml" in _error_line(capsys)
    assert not target.exists()


def test_simulate_out_into_a_file_is_refused_before_simulating(capsys, a_file: Path) -> None:
    """--out FILE is refused when the options are parsed: no summary is printed."""
    assert _status(["simulate", "quiet_standing", "--duration", "0.05", "--out", str(a_file)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "argument --out: must name a directory" in captured.err
    assert "which is a file" in captured.err


def test_simulate_report_into_a_directory_is_refused(capsys, tmp_path: Path) -> None:
    """--report DIR asks for a file name ending in .html."""
    assert (
        _status(["simulate", "quiet_standing", "--duration", "0.05", "--report", str(tmp_path)])
        == 2
    )
    line = _error_line(capsys)
    assert "argument --report: must name a file ending in .html or .htm" in line
    assert "which is a directory" in line


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "soon"])
def test_simulate_duration_must_be_positive(capsys, value: str) -> None:
    """--duration 0 (once silently the scenario's 3 s), negative or not a number: status 2."""
    assert _status(["simulate", "quiet_standing", "--duration", value, "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert f"argument --duration: must be a number > 0 in s, got {value!r}" in captured.err


def test_analyze_figure_into_a_directory_writes_nothing_beside_it(capsys, tmp_path: Path) -> None:
    """--figure DIR was saved as DIR.png and reported as DIR; now it is refused."""
    folder = tmp_path / "figures"
    folder.mkdir()
    assert _status(["analyze", LADDER, "--figure", str(folder)]) == 2
    assert "argument --figure: must name a file ending in .png, .svg" in _error_line(capsys)
    assert not folder.with_suffix(".png").exists()


def test_analyze_figure_with_an_unknown_format_is_refused(capsys, tmp_path: Path) -> None:
    """--figure x.foo (once a Matplotlib traceback after the summary) is refused up front."""
    assert _status(["analyze", LADDER, "--figure", str(tmp_path / "x.foo")]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "argument --figure: must name a file ending in" in captured.err
    assert "got " + repr(str(tmp_path / "x.foo")) in captured.err


def test_analyze_report_into_a_directory_is_refused(capsys, tmp_path: Path) -> None:
    """--report DIR is refused with the option named."""
    assert _status(["analyze", LADDER, "--report", str(tmp_path)]) == 2
    assert "argument --report: must name a file ending in .html" in _error_line(capsys)


def test_demo_output_into_a_file_is_refused(capsys, a_file: Path) -> None:
    """demo --output FILE is refused before the mannequin is built."""
    assert _status(["demo", "--output", str(a_file)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "argument --output: must name a directory" in captured.err


def test_sway_figures_into_a_file_is_refused(capsys, a_file: Path) -> None:
    """sway --figures FILE is refused before the table is printed."""
    assert _status(["sway", RECORDING, "--figures", str(a_file)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "argument --figures: must name a directory" in captured.err


@pytest.mark.parametrize(("option", "value"), [("--lowpass", "-3"), ("--resample", "0")])
def test_sway_rates_must_be_positive(capsys, option: str, value: str) -> None:
    """A negative cut-off or a zero rate names the option and its unit."""
    assert _status(["sway", RECORDING, option, value]) == 2
    line = _error_line(capsys)
    assert line.endswith(
        f"argument {option}: must be a number > 0 in Hz, got {value!r}; give a positive value"
    )


def test_an_unwritable_file_is_one_line_and_status_2(capsys, monkeypatch, tmp_path) -> None:
    """An OSError while writing (here: permission denied) is reported in one line, status 2."""

    def refuse(mannequin: object, path: Path) -> Path:
        raise PermissionError(13, "Permission denied", str(path))

    monkeypatch.setattr("poise.cli.model.export_urdf", refuse)
    target = tmp_path / "x.urdf"
    assert _status(["model", "--urdf", str(target)]) == 2
    error = capsys.readouterr().err
    assert error == (
        f"poise model: error: cannot access {str(target)!r}: Permission denied; "
        "check the path and its permissions\n"
    )


def test_simulate_draws_no_progress_bar_into_a_log(capsys) -> None:
    """With stderr not a terminal (a log, a pipe), simulate writes nothing to it."""
    assert _status(["simulate", "quiet_standing", "--duration", "0.02"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    assert captured.out.startswith("# quiet_standing: 0.02 s on the ideal engine")


def test_simulate_push_recovery_shorter_than_its_push_is_an_error(capsys) -> None:
    """--duration 0.2 ends as the push starts: a clear error, not a 3840 N·s bisection failure."""
    assert _status(["simulate", "push_recovery", "--duration", "0.2", "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err == (
        "poise simulate: error: the duration asked for must be longer than the push of "
        "perturbations[0], which ends at 0.3 s, for the recovery bisection to see its effect, "
        "got 0.2 s; simulate longer (e.g. --duration 0.6)\n"
    )


def test_analyze_takes_a_shipped_name_like_simulate(capsys) -> None:
    """`poise analyze ladder` reads the shipped file, as `poise simulate reaching` does."""
    assert _status(["analyze", "ladder"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first == f"scenario: {LADDER}"


@pytest.mark.parametrize(
    ("argument", "reason"), [("nothing.yaml", " (no such file)"), ("cartwheel", "")]
)
def test_analyze_an_unknown_file_or_name_lists_the_shipped_names(
    capsys, argument: str, reason: str
) -> None:
    """A missing file or an unknown name: status 2, the shipped names listed, and why."""
    assert _status(["analyze", argument]) == 2
    line = _error_line(capsys)
    assert line.startswith(
        "poise analyze: error: SCENARIO must be a scenario file or one of the shipped names"
    )
    assert "'lean_on_wall'" in line
    assert line.endswith(f"got {argument!r}{reason}; check the path or run `poise scenarios`")


def test_analyze_a_directory_says_so(capsys, tmp_path: Path) -> None:
    """A directory given as SCENARIO is named as one."""
    assert _status(["analyze", str(tmp_path)]) == 2
    assert _error_line(capsys).endswith(
        f"got {str(tmp_path)!r} (a directory); check the path or run `poise scenarios`"
    )


def test_a_zero_margin_is_printed_without_a_minus_sign(capsys, tmp_path: Path) -> None:
    """A CoM right above a single point has margin -0.0: printed +0.0000, CoM 0.0000."""
    path = tmp_path / "on_a_point.yaml"
    path.write_text(
        "version: 1\nbody: {mass: 10.0, com: [0.0, 0.0, 1.0]}\ncontacts:\n"
        "  - {type: point, position: [0, 0, 0], normal: [0, 0, 1], mu: 0.5}\n",
        encoding="utf-8",
    )
    assert _status(["analyze", str(path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "CoM margin: +0.0000 m (positive inside)" in lines
    assert "body: 10.000 kg, CoM (0.0000, 0.0000, 1.0000) m" in lines
    assert "CoP: (0.0000, 0.0000, 0.0000) m" in lines


def test_no_command_is_a_usage_error(capsys) -> None:
    """`poise` alone lists the commands on stderr and exits 2, printing nothing on stdout."""
    assert _status([]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "simulate" in captured.err and "scenarios" in captured.err
    assert (
        captured.err.splitlines()[-1] == "poise: error: a COMMAND is required; see the list above"
    )


def test_analyze_figure_into_a_new_folder_creates_it(capsys, tmp_path: Path) -> None:
    """--figure new/sub/x.png creates the folders, as --report does, and says where."""
    target = tmp_path / "new" / "sub" / "x.png"
    assert _status(["analyze", "ladder", "--figure", str(target)]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == f"figure: {target}"
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_parser_loads_neither_matplotlib_nor_scipy_signal() -> None:
    """`poise --help` and option errors do not wait for the figures' and filters' imports."""
    import subprocess
    import sys

    probe = (
        "import sys\n"
        "from poise.cli.main import build_parser\n"
        "build_parser()\n"
        "print(sorted(name for name in ('matplotlib', 'scipy.signal') if name in sys.modules))\n"
    )
    completed = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True
    )
    assert completed.stdout.strip() == "[]"
