"""poise.report — what a person sees: figures, the 3-D scene and the HTML report.

See ``docs/report.md``. Public names (imported lazily, so ``import poise.report``
does not load matplotlib):

* figures, each returning a :class:`matplotlib.figure.Figure` of a fixed pixel
  size: :func:`plot_support_region`, :func:`plot_wrench_section`,
  :func:`plot_force_and_moment_sets`, :func:`plot_ground_trajectories`,
  :func:`plot_margins`, :func:`plot_contact_forces`, :func:`plot_joint_torques`,
  :func:`plot_external_wrenches`;
  :func:`save_figure` writes PNG and SVG;
* :func:`compute_polytope_section` — a planar section of an H-form polytope or cone;
* :func:`build_scene` — the JSON-ready 3-D scene of a mannequin along a motion;
* :func:`write_report` — the self-contained ``report.html``;
* :func:`compute_versions` — versions of poise and of its dependencies.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS: dict[str, str] = {
    "plot_support_region": "poise.report.figure_support",
    "plot_wrench_section": "poise.report.figure_wrench_section",
    "plot_force_and_moment_sets": "poise.report.figure_wrench_sets",
    "plot_ground_trajectories": "poise.report.figure_trajectory",
    "plot_margins": "poise.report.figure_time_series",
    "plot_contact_forces": "poise.report.figure_time_series",
    "plot_joint_torques": "poise.report.figure_time_series",
    "plot_external_wrenches": "poise.report.figure_time_series",
    "save_figure": "poise.report.canvas",
    "create_figure": "poise.report.canvas",
    "compute_polytope_section": "poise.report.section",
    "build_scene": "poise.report.scene",
    "write_report": "poise.report.html",
    "compute_versions": "poise.report.versions",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'poise.report' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
