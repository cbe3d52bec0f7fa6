"""The anthropometric mannequin: sizes, de Leva masses, inertias, CoM, symmetry, errors."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import poise
from poise.errors import ModelError
from poise.model import build_mannequin
from poise.model.anthropometry import NECK_MASS_SHARE, TOES_MASS_SHARE
from poise.model.sites import SITE_NAMES

DATA = Path(__file__).resolve().parents[2] / "src" / "poise" / "model" / "data"
MASS_RELATIVE_TOLERANCE = 1e-9
SYMMETRY_TOLERANCE = 1e-12  # [m, kg, kg·m²]


def _de_leva_fractions(sex: str) -> dict[str, float]:
    """Read the mass fractions straight from the CSV (independently of the package)."""
    with (DATA / "de_leva_1996.csv").open(encoding="utf-8") as handle:
        return {
            row["segment"]: float(row["mass_fraction"])
            for row in csv.DictReader(handle)
            if row["sex"] == sex
        }


@pytest.fixture(scope="module", params=["male", "female"])
def mannequin(request: pytest.FixtureRequest) -> poise.Mannequin:
    return build_mannequin(1.75, 75.0, request.param)


def test_sizes_19_segments_37_joints(mannequin: poise.Mannequin) -> None:
    """The mannequin has nq = 44, nv = 43, 19 segments and 37 revolute joints."""
    assert (mannequin.nq, mannequin.nv) == (44, 43)
    assert len(mannequin.segments) == 19
    assert len(mannequin.joints) == 37
    assert mannequin.model.joints[1].shortname() == "JointModelFreeFlyer"
    assert [joint.idx_v for joint in mannequin.joints] == list(range(6, 43))
    assert mannequin.torque_limits.shape == (37,)
    assert set(mannequin.contact_sites) == set(SITE_NAMES)


def test_total_mass_is_exact(mannequin: poise.Mannequin) -> None:
    """Segment masses add up to the requested mass, in the metadata and in Pinocchio."""
    total = sum(segment.mass for segment in mannequin.segments)
    assert abs(total - 75.0) <= MASS_RELATIVE_TOLERANCE * 75.0
    assert abs(pin.computeTotalMass(mannequin.model) - 75.0) <= MASS_RELATIVE_TOLERANCE * 75.0


@pytest.mark.parametrize(("stature", "mass"), [(1.50, 48.0), (1.92, 101.3), (2.5, 140.0)])
def test_total_mass_exact_for_other_bodies(stature: float, mass: float) -> None:
    """Total mass equals the requested mass for other statures and masses too."""
    for sex in ("male", "female"):
        model = build_mannequin(stature, mass, sex).model
        assert abs(pin.computeTotalMass(model) - mass) <= MASS_RELATIVE_TOLERANCE * mass


def test_segment_masses_follow_de_leva(mannequin: poise.Mannequin) -> None:
    """Each segment's mass is its de Leva fraction (normalized to sum 1) times body mass."""
    fractions = _de_leva_fractions(mannequin.sex)
    whole = fractions["head"] + fractions["trunk"]
    whole += 2 * sum(
        fractions[n] for n in ("upperArm", "forearm", "hand", "thigh", "shank", "foot")
    )
    mass = {segment.name: segment.mass for segment in mannequin.segments}
    scale = 75.0 / whole
    expected = {
        "pelvis": fractions["lowerTrunk"],
        "abdomen": fractions["midTrunk"],
        "thorax": fractions["upperTrunk"],
        "neck": NECK_MASS_SHARE * fractions["head"],
        "head": (1 - NECK_MASS_SHARE) * fractions["head"],
    }
    for side in ("l", "r"):
        expected |= {
            f"{side}_upper_arm": fractions["upperArm"],
            f"{side}_forearm": fractions["forearm"],
            f"{side}_hand": fractions["hand"],
            f"{side}_thigh": fractions["thigh"],
            f"{side}_shank": fractions["shank"],
            f"{side}_foot": (1 - TOES_MASS_SHARE) * fractions["foot"],
            f"{side}_toes": TOES_MASS_SHARE * fractions["foot"],
        }
    assert set(expected) == set(mass)
    for name, fraction in expected.items():
        assert mass[name] == pytest.approx(fraction * scale, rel=1e-12), name
    # The three trunk parts make up de Leva's whole trunk.
    assert fractions["upperTrunk"] + fractions["midTrunk"] + fractions["lowerTrunk"] == (
        pytest.approx(fractions["trunk"], abs=1e-12)
    )


def test_inertias_are_physically_valid(mannequin: poise.Mannequin) -> None:
    """Every segment inertia is positive definite and satisfies the triangle inequality."""
    for segment in mannequin.segments:
        inertia = segment.inertia
        np.testing.assert_allclose(inertia, inertia.T, atol=0.0)
        moments = np.linalg.eigvalsh(inertia)
        assert moments.min() > 0.0, segment.name
        a, b, c = moments
        assert a + b >= c and a + c >= b and b + c >= a, segment.name


def test_standing_com_height_fraction_of_stature() -> None:
    """Standing CoM height lies between 0.53 and 0.58 of stature, for both sexes and sizes."""
    for sex in ("male", "female"):
        for stature, mass in ((1.55, 50.0), (1.75, 75.0), (1.95, 95.0)):
            mannequin = build_mannequin(stature, mass, sex)
            q = mannequin.posture("standing")
            com = pin.centerOfMass(mannequin.model, mannequin.create_data(), q)
            assert 0.53 * stature <= com[2] <= 0.58 * stature, (sex, stature, com[2] / stature)


def test_left_right_symmetry(mannequin: poise.Mannequin) -> None:
    """Left and right segments, joints and sites mirror each other through the sagittal plane."""
    mirror = np.diag([1.0, -1.0, 1.0])
    segments = {segment.name: segment for segment in mannequin.segments}
    for name, left in segments.items():
        if not name.startswith("l_"):
            continue
        right = segments["r_" + name[2:]]
        assert left.mass == right.mass
        np.testing.assert_allclose(mirror @ left.com, right.com, atol=SYMMETRY_TOLERANCE)
        np.testing.assert_allclose(
            mirror @ left.inertia @ mirror, right.inertia, atol=SYMMETRY_TOLERANCE
        )
    joints = {joint.name: joint for joint in mannequin.joints}
    for name, left in joints.items():
        if name.startswith("l_"):
            right = joints["r_" + name[2:]]
            assert (left.lower, left.upper, left.max_torque) == (
                right.lower,
                right.upper,
                right.max_torque,
            )
    data = mannequin.create_data()
    q = mannequin.posture("standing")
    pin.framesForwardKinematics(mannequin.model, data, q)
    for name in SITE_NAMES:
        if name.startswith("l_"):
            left = data.oMf[mannequin.frame_id(name)]
            right = data.oMf[mannequin.frame_id("r_" + name[2:])]
            np.testing.assert_allclose(
                mirror @ left.translation, right.translation, atol=SYMMETRY_TOLERANCE
            )
    com = pin.centerOfMass(mannequin.model, data, q)
    assert abs(com[1]) < SYMMETRY_TOLERANCE


def test_mirrored_joint_motion_is_symmetric(mannequin: poise.Mannequin) -> None:
    """The same angle on a left and a right joint gives mirror-image segment placements."""
    rng = np.random.default_rng(3)
    angles = {}
    for joint in mannequin.joints:
        if joint.name.startswith("l_"):
            value = rng.uniform(joint.lower, joint.upper)
            angles[joint.name] = value
            angles["r_" + joint.name[2:]] = value
    q = mannequin.posture(angles)
    data = mannequin.create_data()
    pin.framesForwardKinematics(mannequin.model, data, q)
    mirror = np.diag([1.0, -1.0, 1.0])
    for segment in mannequin.segments:
        if segment.name.startswith("l_"):
            left = data.oMf[mannequin.frame_id(segment.name)]
            right = data.oMf[mannequin.frame_id("r_" + segment.name[2:])]
            np.testing.assert_allclose(mirror @ left.translation, right.translation, atol=1e-12)
            np.testing.assert_allclose(mirror @ left.rotation @ mirror, right.rotation, atol=1e-12)


def test_torques_scale_with_body_mass() -> None:
    """Maximal joint torques are proportional to body mass."""
    light = build_mannequin(1.75, 60.0)
    heavy = build_mannequin(1.75, 90.0)
    np.testing.assert_allclose(heavy.torque_limits, 1.5 * light.torque_limits, rtol=1e-12)
    assert np.all(light.torque_limits > 0.0)
    np.testing.assert_allclose(light.model.effortLimit[6:], light.torque_limits, rtol=0.0)


def test_joint_limits_match_model_and_contain_zero(mannequin: poise.Mannequin) -> None:
    """Joint limits are stored in the Pinocchio model too, and the reference posture is inside."""
    model = mannequin.model
    for joint in mannequin.joints:
        assert joint.lower < joint.upper
        assert joint.lower <= 0.0 <= joint.upper, joint.name
        assert model.lowerPositionLimit[joint.idx_q] == joint.lower
        assert model.upperPositionLimit[joint.idx_q] == joint.upper
    np.testing.assert_array_equal(mannequin.lower_limits, [j.lower for j in mannequin.joints])
    with pytest.raises(ValueError):
        mannequin.lower_limits[0] = 0.0


def test_joint_names_follow_hanim_with_suffix(mannequin: poise.Mannequin) -> None:
    """Joint names are H-Anim joint names with a suffix naming the positive sense."""
    hanim = {
        "vl3",
        "vt10",
        "vc7",
        "skullbase",
        "shoulder",
        "elbow",
        "radiocarpal",
        "hip",
        "knee",
        "talocrural",
        "subtalar",
        "metatarsophalangeal_2",
    }
    suffixes = {
        "flexion",
        "abduction",
        "rotation",
        "lateral_bending",
        "pronation",
        "dorsiflexion",
        "inversion",
        "extension",
    }
    for joint in mannequin.joints:
        name = joint.name[2:] if joint.name[:2] in ("l_", "r_") else joint.name
        assert any(name == f"{base}_{suffix}" for base in hanim for suffix in suffixes), joint.name
    assert "l_hip_flexion" in mannequin.joint_names
    assert mannequin.joint("l_knee").name == "l_knee_flexion"
    assert mannequin.joint("r_ankle_dorsiflexion").name == "r_talocrural_dorsiflexion"


def test_hip_flexion_moves_the_thigh_forward(mannequin: poise.Mannequin) -> None:
    """Positive flexion/abduction/dorsiflexion move segments in the anatomical sense."""
    data = mannequin.create_data()

    def position(angles: dict[str, float], frame: str) -> np.ndarray:
        q = mannequin.posture(angles, degrees=True)
        pin.framesForwardKinematics(mannequin.model, data, q)
        return data.oMf[mannequin.frame_id(frame)].translation - q[:3]

    base_knee = position({}, "l_shank")
    assert position({"l_hip_flexion": 30}, "l_shank")[0] > base_knee[0] + 0.1
    assert position({"l_hip_abduction": 30}, "l_shank")[1] > base_knee[1] + 0.1
    assert position({"r_hip_abduction": 30}, "r_shank")[1] < -base_knee[1] - 0.1
    base_tip = position({}, "l_toe_tip")
    assert position({"l_talocrural_dorsiflexion": 20}, "l_toe_tip")[2] > base_tip[2] + 0.03
    base_hand = position({}, "l_hand")
    assert position({"l_shoulder_flexion": 90}, "l_hand")[0] > base_hand[0] + 0.3
    assert position({"vl3_flexion": 30}, "head")[0] > 0.2


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"stature": 0.0, "mass": 70.0}, "stature"),
        ({"stature": -1.7, "mass": 70.0}, "stature"),
        ({"stature": 2.6, "mass": 70.0}, "stature"),
        ({"stature": float("nan"), "mass": 70.0}, "stature"),
        ({"stature": 1.7, "mass": 0.0}, "mass"),
        ({"stature": 1.7, "mass": -3.0}, "mass"),
        ({"stature": 1.7, "mass": 7500.0}, r"mass must be in \(0, 650\] kg, got 7500.0; give"),
        ({"stature": 1.7, "mass": 70.0, "sex": "unknown"}, "sex"),
        ({"stature": "tall", "mass": 70.0}, "stature"),
    ],
)
def test_bad_inputs_raise_model_error_naming_the_field(kwargs: dict, field: str) -> None:
    """Bad stature, mass or sex raise ModelError whose message names the field."""
    with pytest.raises(ModelError, match=field):
        build_mannequin(**kwargs)


def test_public_exports() -> None:
    """build_mannequin, Mannequin and ContactSite are exported by the package root."""
    assert poise.build_mannequin is build_mannequin
    assert isinstance(build_mannequin(1.7, 70.0), poise.Mannequin)
    site = build_mannequin(1.7, 70.0).contact_sites["l_sole"]
    assert isinstance(site, poise.ContactSite)


def test_descriptions_validate_on_construction() -> None:
    """ContactSite, Joint and Segment reject inconsistent values with a precise message."""
    with pytest.raises(ModelError, match="shape must be one of"):
        poise.ContactSite("x", "pelvis", "disc")
    with pytest.raises(ModelError, match="a point has half_length = half_width = 0"):
        poise.ContactSite("x", "pelvis", "point", 0.1, 0.0)
    with pytest.raises(ModelError, match="a rectangle needs half_length > 0"):
        poise.ContactSite("x", "pelvis", "rectangle", 0.1, 0.0)
    with pytest.raises(ModelError, match=r"lower limit 1\.0 must not exceed upper 0\.5"):
        poise.model.Joint("j", 1.0, 0.5, 10.0, 7, 6)
    with pytest.raises(ModelError, match="mass must be positive"):
        poise.model.Segment("s", 0.0, 0.1, np.zeros(3), np.eye(3), "s", "j")
    mannequin = build_mannequin(1.7, 70.0)
    with pytest.raises(ModelError, match="unknown segment 'tail'"):
        mannequin.segment("tail")
    corners = mannequin.contact_sites["l_sole"].corners()
    assert corners.shape == (4, 3)
    np.testing.assert_allclose(np.abs(corners[:, 0]), mannequin.contact_sites["l_sole"].half_length)


def _de_leva_rows(sex: str) -> dict[str, dict[str, float]]:
    with (DATA / "de_leva_1996.csv").open(encoding="utf-8") as handle:
        return {
            row["segment"]: {
                key: float(value) for key, value in row.items() if key.endswith(("_m", "fraction"))
            }
            for row in csv.DictReader(handle)
            if row["sex"] == sex
        }


def test_segment_coms_and_inertias_follow_de_leva(mannequin: poise.Mannequin) -> None:
    """Limb and trunk CoMs sit at de Leva's fractions; their inertias are m (r L)² per axis."""
    rows = _de_leva_rows(mannequin.sex)
    scale = mannequin.stature / {"male": 1.741, "female": 1.735}[mannequin.sex]
    # Limb frames are at the proximal (upper) joint centre; the CoM lies below it.
    limbs = {
        "l_upper_arm": "upperArm",
        "l_forearm": "forearm",
        "l_hand": "hand",
        "l_thigh": "thigh",
        "r_shank": "shank2",
    }
    for name, source in limbs.items():
        row = rows[source]
        length = row["length_m"] * scale
        segment = mannequin.segment(name)
        np.testing.assert_allclose(
            segment.com, [0.0, 0.0, -row["com_from_proximal_fraction"] * length], atol=1e-15
        )
        radii = [
            row["r_sagittal_fraction"],
            row["r_transverse_fraction"],
            row["r_longitudinal_fraction"],
        ]
        expected = np.diag([segment.mass * (r * length) ** 2 for r in radii])
        np.testing.assert_allclose(segment.inertia, expected, rtol=1e-12)
    trunk = {"pelvis": "lowerTrunk", "abdomen": "midTrunk", "thorax": "upperTrunk"}
    for name, source in trunk.items():
        row = rows[source]
        length = row["length_m"] * scale
        # Trunk frames are at the lower landmark; de Leva measures from the upper one.
        expected_z = length * (1.0 - row["com_from_proximal_fraction"])
        np.testing.assert_allclose(mannequin.segment(name).com, [0, 0, expected_z], atol=1e-15)
        assert mannequin.segment(name).length == pytest.approx(length, rel=1e-12)


def test_split_pairs_keep_de_leva_mass_and_com(mannequin: poise.Mannequin) -> None:
    """Head + neck and foot + toes keep de Leva's combined mass and CoM in standing."""
    rows = _de_leva_rows(mannequin.sex)
    scale = mannequin.stature / {"male": 1.741, "female": 1.735}[mannequin.sex]
    data = mannequin.create_data()
    q = mannequin.posture("standing")
    pin.framesForwardKinematics(mannequin.model, data, q)

    def world_com(name: str) -> np.ndarray:
        segment = mannequin.segment(name)
        return data.oMf[mannequin.frame_id(segment.frame)].act(segment.com)

    head, neck = mannequin.segment("head"), mannequin.segment("neck")
    pair_mass = head.mass + neck.mass
    pair_com = (head.mass * world_com("head") + neck.mass * world_com("neck")) / pair_mass
    head_length = rows["head"]["length_m"] * scale
    # de Leva's head CoM is measured from the vertex, which is at the stature.
    expected_z = mannequin.stature - rows["head"]["com_from_proximal_fraction"] * head_length
    assert pair_com[2] == pytest.approx(expected_z, abs=1e-12)
    assert data.oMf[mannequin.frame_id("head")].translation[2] + head_length == pytest.approx(
        mannequin.stature, abs=1e-12
    )
    foot, toes = mannequin.segment("l_foot"), mannequin.segment("l_toes")
    pair_mass = foot.mass + toes.mass
    pair_com = (foot.mass * world_com("l_foot") + toes.mass * world_com("l_toes")) / pair_mass
    sole = mannequin.contact_sites["l_sole"]
    sole_placement = data.oMf[mannequin.frame_id(sole.frame)]
    heel = sole_placement.act(np.array([-sole.half_length, 0.0, 0.0]))
    foot_length = rows["foot"]["length_m"] * scale
    assert 2 * sole.half_length == pytest.approx(foot_length, rel=1e-12)
    along = pair_com[0] - heel[0]
    assert along == pytest.approx(
        rows["foot"]["com_from_proximal_fraction"] * foot_length, abs=1e-12
    )


def test_repr_is_short() -> None:
    """The repr names the body and its sizes on one line (no dump of the Pinocchio model)."""
    text = repr(build_mannequin(1.75, 75.0, "female"))
    assert text.startswith("Mannequin(name='poise_mannequin_female_1.750m_75.0kg', sex='female'")
    assert "nq=44, nv=43, segments=19, joints=37, contact_sites=14" in text
    assert "\n" not in text
