"""A massless link that moves (between the axes of a multi-axis joint written link by link,
as a URDF must) is written to MJCF with a speck of mass, which MuJoCo requires."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin

from humanoid_files import mujoco_mass_matrix
from poise.model import build_mannequin, export_mjcf, export_urdf, load_urdf
from poise.model.mjcf import MIN_MOVING_MASS, MIN_PRINCIPAL_MOMENT, mjcf_string


def test_the_mannequins_urdf_loaded_back_runs_on_mujoco(tmp_path: Path) -> None:
    """The mannequin's URDF has massless links between the axes of its hips, shoulders…:
    loaded back and written to MJCF, MuJoCo compiles it, with the mass matrix Pinocchio
    computes to what the specks add (1 mg at the joint axes, 1e-9 kg·m²)."""
    mannequin = build_mannequin(1.75, 75.0)
    sites = {
        name: {"frame": s.frame, "shape": s.shape, "half_length": s.half_length,
               "half_width": s.half_width}
        for name, s in mannequin.contact_sites.items()
        if s.shape == "rectangle"
    }  # fmt: skip
    loaded = load_urdf(export_urdf(mannequin, tmp_path / "m.urdf"), contact_sites=sites)
    massless = [
        joint for joint in range(2, loaded.model.njoints) if loaded.model.inertias[joint].mass == 0
    ]
    assert massless  # the composite joints' intermediate links
    exported = export_mjcf(loaded, tmp_path / "m.xml")
    model = mujoco.MjModel.from_xml_path(str(exported))
    assert float(np.sum(model.body_mass)) - loaded.mass <= len(massless) * MIN_MOVING_MASS + 1e-12
    rng = np.random.default_rng(3)
    q = pin.integrate(loaded.model, loaded.posture("standing"), 0.2 * rng.standard_normal(43))
    q[3:7] = (0.0, 0.0, 0.0, 1.0)  # root upright: the free joint's velocity is Pinocchio's
    expected = pin.crba(loaded.model, loaded.create_data(), q)
    expected = np.triu(expected) + np.triu(expected, 1).T
    ours = mujoco_mass_matrix(loaded, exported, q)
    # A speck of mass m at most ~1 m from any axis adds at most m to an entry, and its
    # rotational inertia adds MIN_PRINCIPAL_MOMENT per link.
    bound = len(massless) * (MIN_MOVING_MASS * 4.0 + MIN_PRINCIPAL_MOMENT)
    np.testing.assert_allclose(ours, expected, atol=bound)


def test_the_built_in_mannequin_gets_no_speck() -> None:
    """Its composite joints are one MuJoCo body each: nothing massless moves."""
    text = mjcf_string(build_mannequin(1.75, 75.0))
    assert f'mass="{MIN_MOVING_MASS:.17g}"' not in text
