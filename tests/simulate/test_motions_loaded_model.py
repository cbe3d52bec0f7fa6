"""The ready-made motions on a model loaded from URDF: sites named, or a clear error."""

from __future__ import annotations

from pathlib import Path

import pytest

from humanoid_files import WALKER_SOLES, write_walker
from poise.errors import ModelError
from poise.model import load_urdf
from poise.simulate.motions import build_quiet_standing, build_reaching


@pytest.fixture(scope="module")
def urdf(tmp_path_factory) -> Path:
    return write_walker(Path(tmp_path_factory.mktemp("walker")) / "walker.urdf")


def test_a_missing_site_is_named_with_how_to_give_it(urdf):
    walker = load_urdf(urdf, contact_sites=WALKER_SOLES)
    with pytest.raises(ModelError, match=r"\['r_grasp'\], it has \['l_sole', 'r_sole'\];.*"
                       r"contact_sites=\{name: \{'frame'"):  # fmt: skip
        build_reaching(walker)


def test_the_motions_build_on_a_loaded_model_with_the_sites_named(urdf):
    hand = {"frame": "torso", "shape": "point", "position": [0.2, -0.1, 0.3]}
    walker = load_urdf(urdf, contact_sites={**WALKER_SOLES, "r_grasp": hand})
    q = walker.posture({"left_knee": 0.1, "right_knee": 0.1})
    setup = build_quiet_standing(walker, duration=0.1)
    assert {str(c.name) for c in setup.controller.active_contacts()} == {"l_sole", "r_sole"}
    assert build_reaching(walker).controller.tasks[0].frame == walker.contact_sites["r_grasp"].frame
    assert q.shape == (walker.nq,)
