"""Scenarios whose body is a URDF or MJCF file: analysed as the built-in mannequin is (the same
margins for the mannequin's own export), against hand-computed references for a small biped,
and simulated with tasks on the ideal, Pinocchio and MuJoCo engines."""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from poise.cli.main import main
from poise.model import build_mannequin, export_mjcf, export_urdf
from poise.scenario.analysis import analyze_scenario
from poise.scenario.build import build_scenario
from poise.scenario.load import load_scenario
from poise.scenario.simulation import run_scenario

URDF_LINK = """  <link name="{link}"><inertial><origin xyz="{com}"/><mass value="{mass}"/>
    <inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/></inertial></link>
  <joint name="{joint}" type="revolute"><origin xyz="{xyz}"/><parent link="{parent}"/>
    <child link="{link}"/><axis xyz="{axis}"/>
    <limit lower="-1.5" upper="1.5" effort="200" velocity="10"/></joint>
"""
MJCF_BODY = """<body name="{link}" pos="{xyz}">
  <joint name="{joint}" axis="{axis}" range="-1.5 1.5" actuatorfrcrange="-200 200"/>
  <inertial pos="{com}" mass="{mass}" diaginertia="{i} {i} {i}"/>
"""
TORSO_MASS, TORSO_COM = 20.0, 0.25  # [kg], [m] above the hips
SOLE = (0.03, 0.06)  # [m] the sole frame: ahead of and below the ankle
HALF_LENGTH, HALF_WIDTH = 0.1, 0.04  # [m]


def _leg(side: str, y: float) -> list[tuple[str, str, str, str, str, float, float, str]]:
    """(link, joint, axis, joint origin in the parent, CoM, mass [kg], inertia, parent)."""
    return [
        (f"{side}_hip", f"{side}_hip_roll", "1 0 0", f"0 {y} 0", "0 0 0", 0.5, 0.001, "torso"),
        (f"{side}_thigh", f"{side}_hip_pitch", "0 1 0", "0 0 0", "0 0 -0.2", 3.0, 0.04,
         f"{side}_hip"),
        (f"{side}_shank", f"{side}_knee", "0 1 0", "0 0 -0.4", "0 0 -0.2", 2.0, 0.03,
         f"{side}_thigh"),
        (f"{side}_ankle", f"{side}_ankle_pitch", "0 1 0", "0 0 -0.4", "0 0 0", 0.2, 0.0005,
         f"{side}_shank"),
        (f"{side}_foot", f"{side}_ankle_roll", "1 0 0", "0 0 0", "0.03 0 -0.03", 0.8, 0.003,
         f"{side}_ankle"),
    ]  # fmt: skip


LEGS = [("left", 0.1), ("right", -0.1)]


def _write_urdf(path: Path) -> Path:
    text = '<?xml version="1.0"?>\n<robot name="biped">\n'
    text += (
        f'  <link name="torso"><inertial><origin xyz="0 0 {TORSO_COM}"/><mass value='
        f'"{TORSO_MASS}"/><inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"/>'
        "</inertial></link>\n"
    )
    for side, y in LEGS:
        for link, joint, axis, xyz, com, mass, inertia, parent in _leg(side, y):
            text += URDF_LINK.format(
                link=link, joint=joint, axis=axis, xyz=xyz, com=com, mass=mass, i=inertia,
                parent=parent,
            )  # fmt: skip
        text += (
            f'  <link name="{side}_sole_link"/>\n  <joint name="{side}_sole_fixed" type="fixed">'
            f'<origin xyz="{SOLE[0]} 0 -{SOLE[1]}"/><parent link="{side}_foot"/>'
            f'<child link="{side}_sole_link"/></joint>\n'
        )
    path.write_text(text + "</robot>\n", encoding="utf-8")
    return path


def _write_mjcf(path: Path) -> Path:
    text = (
        '<mujoco model="biped"><compiler angle="radian"/><worldbody>\n'
        '<body name="torso" pos="0 0 1"><freejoint name="root"/>\n'
        f'<inertial pos="0 0 {TORSO_COM}" mass="{TORSO_MASS}" diaginertia="0.5 0.5 0.5"/>\n'
    )
    for side, y in LEGS:
        parts = _leg(side, y)
        for link, joint, axis, xyz, com, mass, inertia, _ in parts:
            text += MJCF_BODY.format(
                link=link, joint=joint, axis=axis, xyz=xyz, com=com, mass=mass, i=inertia
            )
        text += f'<site name="{side}_sole_site" pos="{SOLE[0]} 0 -{SOLE[1]}"/>\n'
        text += "</body>\n" * len(parts)
    path.write_text(text + "</body></worldbody></mujoco>\n", encoding="utf-8")
    return path


def _scenario(kind: str, model: str, sole_frame: str, body_extra: str = "", rest: str = "") -> str:
    sites = "".join(
        f"    {site}: {{frame: {side}{sole_frame}, shape: rectangle, "
        f"half_length: {HALF_LENGTH}, half_width: {HALF_WIDTH}}}\n"
        for site, side in (("l_sole", "left"), ("r_sole", "right"))
    )
    return (
        f"version: 1\nbody:\n  {kind}: {model}\n  contact_sites:\n{sites}{body_extra}"
        "contacts:\n  - {type: site, site: l_sole, mu: 0.8}\n"
        "  - {type: site, site: r_sole, mu: 0.8}\n" + rest
    )


def _write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


BENT = (
    "  posture: {left_hip_pitch: -20, right_hip_pitch: -20, left_knee: 40, right_knee: 40,\n"
    "            left_ankle_pitch: -20, right_ankle_pitch: -20}\n"
    "  ground: [l_sole, r_sole]\n"
)


@pytest.fixture
def biped_files(tmp_path: Path) -> tuple[Path, Path]:
    """The biped as URDF and as MJCF, the same links, joints, masses and soles."""
    return _write_urdf(tmp_path / "biped.urdf"), _write_mjcf(tmp_path / "biped.xml")


def test_the_mannequins_export_analyses_as_the_mannequin(tmp_path: Path) -> None:
    """The mannequin exported to URDF and MJCF, loaded back by a scenario with its soles,
    gives the built-in mannequin's CoM, CoM margin, support polygon and energy margin,
    standing and in a joint-angle posture."""
    mannequin = build_mannequin(1.75, 75.0, "male")
    export_urdf(mannequin, tmp_path / "models" / "mannequin.urdf")
    export_mjcf(mannequin, tmp_path / "models" / "mannequin.xml")
    sole = mannequin.contact_sites["l_sole"]
    contacts = (
        "contacts:\n  - {type: site, site: l_sole, mu: 0.8}\n"
        "  - {type: site, site: r_sole, mu: 0.6}\n"
    )
    sites = "".join(
        f"    {name}: {{frame: {name}, shape: rectangle, half_length: {sole.half_length!r}, "
        f"half_width: {sole.half_width!r}}}\n"
        for name in ("l_sole", "r_sole")
    )
    for posture in ("standing", "{l_knee: 20, r_hip_flexion: 15, l_shoulder_flexion: 90}"):
        reference = analyze_scenario(
            _write(
                tmp_path / "mannequin.yaml",
                "version: 1\nbody:\n  mannequin: {stature: 1.75, mass: 75, sex: male}\n"
                f"  posture: {posture}\n" + contacts,
            )
        )
        for kind, model in (("urdf", "models/mannequin.urdf"), ("mjcf", "models/mannequin.xml")):
            text = (
                f"version: 1\nbody:\n  {kind}: {model}\n  contact_sites:\n{sites}"
                f"  posture: {posture}\n" + contacts
            )
            report = analyze_scenario(_write(tmp_path / f"{kind}.yaml", text))
            assert reference.com_margin is not None and report.com_margin is not None
            assert report.com_margin == pytest.approx(reference.com_margin, abs=1e-10)
            assert report.energy_margin == pytest.approx(reference.energy_margin, abs=1e-10)
            np.testing.assert_allclose(report.inputs["com"], reference.inputs["com"], atol=1e-10)
            if reference.support_polygon is None:  # soles not coplanar: a knee bent
                assert report.support_polygon is None
            else:
                np.testing.assert_allclose(
                    report.support_polygon, reference.support_polygon, atol=1e-10
                )
            np.testing.assert_allclose(
                report.static_com_region, reference.static_com_region, atol=1e-9
            )
            assert report.statically_balanced == reference.statically_balanced


def test_the_biped_analyses_as_its_hand_computed_support(biped_files: tuple[Path, Path]) -> None:
    """Standing straight, the biped's CoM is the mass-weighted mean written in the file and
    its CoM margin the distance to the back edge of the soles' rectangle hull."""
    urdf, _ = biped_files
    report = analyze_scenario(
        _write(urdf.parent / "s.yaml", _scenario("urdf", urdf.name, "_sole_link"))
    )
    leg = _leg("left", 0.1)
    leg_mass = sum(part[5] for part in leg)
    mass = TORSO_MASS + 2.0 * leg_mass
    hip = 0.4 + 0.4 + SOLE[1]  # [m] above the ground, legs straight
    moment_x = 2.0 * 0.8 * 0.03  # [kg·m] the feet's CoMs ahead of the ankles
    moment_z = TORSO_MASS * (hip + TORSO_COM) + 2.0 * (
        0.5 * hip + 3.0 * (hip - 0.2) + 2.0 * (hip - 0.6) + 0.2 * SOLE[1] + 0.8 * (SOLE[1] - 0.03)
    )
    com = np.array([moment_x / mass, 0.0, moment_z / mass])
    np.testing.assert_allclose(report.inputs["com"], com, atol=1e-12)
    assert report.inputs["mass"] == pytest.approx(mass)
    back = SOLE[0] - HALF_LENGTH  # [m] heel edge, x
    assert report.statically_balanced
    assert report.com_margin == pytest.approx(com[0] - back, abs=1e-9)
    polygon = np.asarray(report.support_polygon)[:, :2]
    x0, x1, y1 = back, SOLE[0] + HALF_LENGTH, 0.1 + HALF_WIDTH
    expected = {(x0, y1), (x0, -y1), (x1, y1), (x1, -y1)}
    assert {(round(x, 9), round(y, 9)) for x, y in polygon} == expected
    body = report.inputs["body"]
    assert (body["urdf"], body["path"], body["mass"]) == ("biped.urdf", str(urdf), mass)


def test_the_urdf_and_the_mjcf_of_one_body_agree(biped_files: tuple[Path, Path]) -> None:
    """The same biped written as URDF and as MJCF, in a bent posture resting its soles flat:
    the same configuration, CoM and CoM margin."""
    folder = biped_files[0].parent
    from_urdf = build_scenario(
        load_scenario(
            _write(folder / "u.yaml", _scenario("urdf", "biped.urdf", "_sole_link", BENT))
        )
    )
    from_mjcf = build_scenario(
        load_scenario(_write(folder / "m.yaml", _scenario("mjcf", "biped.xml", "_sole_site", BENT)))
    )
    np.testing.assert_allclose(from_urdf.com, from_mjcf.com, atol=1e-12)
    assert from_urdf.com[0] > 0.02  # the bent knees carry the hips forward
    for built in (from_urdf, from_mjcf):
        corners = np.vstack([contact.points for contact in built.placed_stance.contacts])
        np.testing.assert_allclose(corners[:, 2], 0.0, atol=1e-9)
    margins = [analyze_scenario(built).com_margin for built in (from_urdf, from_mjcf)]
    assert margins[0] == pytest.approx(margins[1], abs=1e-12)


TASKS = (
    "duration: 0.2\ntime_step: 0.001\ntasks:\n"
    "  - {type: com, offset: [0.01, 0.0, 0.0], move_time: 0.2, level: 0, stiffness: 50}\n"
    "  - {type: posture, level: 1, weight: 0.01}\n"
    "  - {type: contact_forces, level: 1}\n"
)


@pytest.mark.parametrize("engine", ["ideal", "pinocchio", "mujoco"])
def test_the_biped_moves_its_com_on_every_engine(
    biped_files: tuple[Path, Path], engine: str
) -> None:
    """A URDF body with tasks: the CoM goes 1 cm forward in 0.2 s with no relaxed step, no
    event and no slip, on the ideal, Pinocchio and MuJoCo engines."""
    urdf, _ = biped_files
    path = _write(
        urdf.parent / "move.yaml", _scenario("urdf", "biped.urdf", "_sole_link", BENT, TASKS)
    )
    run = run_scenario(path, engine=engine)
    summary = run.summary
    assert summary["engine"] == engine
    assert (summary["qp_failures"], summary["events"]) == (0, [])
    assert summary["max_slip"] < 1e-4
    com_task = next(task for task in summary["tasks"] if task["name"] == "com")
    assert com_task["final_error"] < 1e-4
    record = run.result.record
    start = build_scenario(load_scenario(path)).com
    assert record.com[-1][0] - start[0] == pytest.approx(0.01, abs=2e-4)


def test_the_commands_take_a_model_body(
    biped_files: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    """`poise analyze` and `poise simulate` read a scenario with a MJCF body."""
    _, mjcf = biped_files
    path = _write(
        mjcf.parent / "cli.yaml", _scenario("mjcf", "biped.xml", "_sole_site", BENT, TASKS)
    )
    assert main(["analyze", str(path), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["inputs"]["body"]["mjcf"] == "biped.xml"
    assert report["statically_balanced"] is True
    assert (
        main(["simulate", str(path), "--engine", "pinocchio", "--duration", "0.05", "--json"]) == 0
    )
    summary = json.loads(capsys.readouterr().out)
    assert (summary["engine"], summary["qp_failures"]) == ("pinocchio", 0)


PAGE = Path(__file__).resolve().parents[2] / "docs" / "scenarios.md"
SECTION = "## A body from a URDF or MJCF file\n"


def _section() -> str:
    text = PAGE.read_text(encoding="utf-8")
    start = text.index(SECTION)
    end = text.index("\n## ", start + len(SECTION))
    return text[start:end]


def test_the_pages_example_runs_and_gives_what_it_says(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """docs/scenarios.md's example of a URDF body runs from an empty folder; each `→ value`
    it states is what the line gives (to the digits shown); its commands succeed (the
    simulation shortened to 0.05 s)."""
    section = _section()
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.DOTALL)
    assert len(blocks) == 1
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, Any] = {}
    checked = 0
    source = blocks[0]
    for statement in ast.parse(source).body:
        line = source.splitlines()[(statement.end_lineno or 1) - 1]
        stated = line.partition("→")[2].strip()
        if not stated:
            exec(compile(ast.Module([statement], []), "scenarios.md", "exec"), namespace)
            continue
        assert isinstance(statement, ast.Expr)
        value = eval(compile(ast.Expression(statement.value), "scenarios.md", "eval"), namespace)
        decimals = len(stated.partition(".")[2])
        assert round(float(value), decimals) == float(stated), (line, value)
        checked += 1
    assert checked == 2
    commands = re.findall(r"^    (poise .*)$", section, flags=re.MULTILINE)
    assert commands == [
        "poise analyze reach_urdf.yaml",
        "poise simulate reach_urdf.yaml --engine pinocchio",
    ]
    for command in commands:
        arguments = command.split()[1:]
        if arguments[0] == "simulate":
            arguments += ["--duration", "0.05"]  # the 0.5 s of the file take about 2 s
        assert main(arguments) == 0, command
    assert "statically balanced: BALANCED" in capsys.readouterr().out
