r"""Time series: margins, contact forces against friction, torques, applied wrenches.

Contact forces are shown as the normal force :math:`f_n` [N] (from zero) and as the share of
friction used, :math:`\|f_t\| / (\mu f_n)` (eq. 3.14: at most 1 without sliding);
joint torques as :math:`|\tau_j| / \tau_{j,\max}` (at most 1 within the limits); the
external wrenches applied to the body as :math:`\|f\|` [N] and :math:`\|\tau\|` [N·m].
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Final

import numpy as np
from matplotlib.figure import Figure

from poise.errors import DataError
from poise.report._arrays import as_matrix, as_series, as_times, as_vector
from poise.report.applied_wrenches import APPLIED_TORQUE
from poise.report.canvas import DEFAULT_SIZE, create_figure
from poise.report.palette import COLORS

__all__ = [
    "LINE_STYLES",
    "MARGIN_BORDER_WIDTH",
    "MARGIN_LINE_WIDTH",
    "TORQUE_LEGEND_COLUMNS",
    "TORQUE_LEGEND_ROOM",
    "UNLOADED_FORCE",
    "compute_friction_use",
    "plot_contact_forces",
    "plot_external_wrenches",
    "plot_joint_torques",
    "plot_margins",
]

UNLOADED_FORCE: Final[float] = 1e-6  # [N] below it a contact carries no load (no ratio drawn)
LINE_STYLES: Final[tuple[str, ...]] = ("-", "--", "-.", ":")  # per contact, per joint, in turn
MARGIN_LINE_WIDTH: Final[float] = 1.5  # [pt] of the last margin series
MARGIN_BORDER_WIDTH: Final[float] = 2.0  # [pt] each earlier series is wider by this
TORQUE_LEGEND_COLUMNS: Final[int] = 3  # columns of the joint torques' legend, under the axes
TORQUE_LEGEND_ROOM: Final[float] = 0.22  # [figure height] kept under the axes for it


def _line_style(index: int) -> str:
    # Solid, then dashed, dash-dotted, dotted: a series equal to an earlier one (the
    # left and right soles of a symmetric stance) lets it show through its gaps.
    return LINE_STYLES[index % len(LINE_STYLES)]


def _limit_line(axes: Any) -> None:
    line = axes.axhline(1.0, color=COLORS["limit"], linestyle=":", linewidth=1.0, label="limit")
    line.set_gid("limit")


def plot_margins(
    times: Any,
    margins: Mapping[str, Any],
    *,
    title: str = "Balance margins",
    size: tuple[int, int] = DEFAULT_SIZE,
) -> Figure:
    """Draw each margin series (n,) [m] of ``margins`` {name: series} against time [s].

    Margins are positive inside the stable region; the zero line is drawn; a NaN
    (no support, margin undefined) leaves a gap. Each series' line has gid
    ``margin:<name>``.
    """
    samples = as_times(times)
    if not margins:
        raise DataError("margins must name at least one series, got an empty mapping")
    figure = create_figure(size)
    axes = figure.add_subplot()
    # Each series thinner than the one before and drawn over it: margins that are
    # equal (a CoM at rest has its XCoM on it) show as a line inside a border.
    count = len(margins)
    for index, (name, series) in enumerate(margins.items()):
        values = as_series(f"margins[{name!r}]", series, samples.shape[0], allow_missing=True)
        width = MARGIN_LINE_WIDTH + MARGIN_BORDER_WIDTH * (count - 1 - index)
        (line,) = axes.plot(samples, 1000.0 * values, label=name, linewidth=width)
        line.set_gid(f"margin:{name}")
    axes.axhline(0.0, color=COLORS["limit"], linewidth=0.8)
    axes.set_xlabel("time [s]")
    axes.set_ylabel("margin [mm] (positive inside)")
    axes.set_title(title)
    axes.grid(True, alpha=0.3)
    axes.legend(loc="best", fontsize="small")
    return figure


def compute_friction_use(normal: Any, tangential: Any, mu: float) -> np.ndarray:
    r"""Return :math:`\|f_t\| / (\mu f_n)` per sample (NaN where :math:`f_n` ≤ UNLOADED_FORCE)."""
    normal_values = np.asarray(normal, dtype=float)
    tangential_values = np.asarray(tangential, dtype=float)
    if not (np.isfinite(mu) and mu > 0.0):
        raise DataError(f"mu must be a positive friction coefficient, got {mu!r}")
    loaded = normal_values > UNLOADED_FORCE
    ratio = np.full(normal_values.shape, np.nan)
    ratio[loaded] = tangential_values[loaded] / (mu * normal_values[loaded])
    return ratio


def plot_contact_forces(
    times: Any,
    normal_forces: Mapping[str, Any],
    tangential_forces: Mapping[str, Any],
    mu: float | Mapping[str, float],
    *,
    title: str = "Contact forces",
    size: tuple[int, int] = DEFAULT_SIZE,
) -> Figure:
    r"""Draw, per contact, :math:`f_n` [N] (top) and :math:`\|f_t\| / (\mu f_n)` (bottom).

    Args:
        times: sample times (n,) [s].
        normal_forces: {contact name: normal force series (n,) [N]}.
        tangential_forces: {contact name: tangential force magnitude (n,) [N]}, same names.
        mu: friction coefficient, one for all or {contact name: μ}.

    Lines have gids ``normal:<name>`` and ``friction_use:<name>``; the limit 1 is
    ``limit``.
    """
    samples = as_times(times)
    if set(normal_forces) != set(tangential_forces) or not normal_forces:
        raise DataError(
            "normal_forces and tangential_forces must name the same, non-empty set of "
            f"contacts, got {sorted(normal_forces)} and {sorted(tangential_forces)}"
        )
    figure = create_figure(size)
    normal_axes = figure.add_subplot(2, 1, 1)
    use_axes = figure.add_subplot(2, 1, 2, sharex=normal_axes)
    for index, name in enumerate(normal_forces):
        coefficient = mu[name] if isinstance(mu, Mapping) else mu
        normal = as_series(f"normal_forces[{name!r}]", normal_forces[name], samples.shape[0])
        tangential = as_series(
            f"tangential_forces[{name!r}]", tangential_forces[name], samples.shape[0]
        )
        style = _line_style(index)
        (line,) = normal_axes.plot(samples, normal, label=name, linestyle=style)
        line.set_gid(f"normal:{name}")
        (line,) = use_axes.plot(
            samples,
            compute_friction_use(normal, tangential, float(coefficient)),
            label=name,
            linestyle=style,
        )
        line.set_gid(f"friction_use:{name}")
    _limit_line(use_axes)
    # From zero: a steady load that varies by a few hundredths of a newton would
    # otherwise fill the axes as if it jumped.
    lowest = min([0.0, *(float(np.nanmin(line.get_ydata())) for line in normal_axes.lines)])
    normal_axes.set_ylim(bottom=lowest)
    normal_axes.set_ylabel("normal force [N]")
    normal_axes.set_title(title)
    normal_axes.legend(loc="best", fontsize="x-small")
    use_axes.set_ylabel("|f_t| / (μ f_n)")
    use_axes.set_xlabel("time [s]")
    for axes in (normal_axes, use_axes):
        axes.grid(True, alpha=0.3)
    return figure


def plot_joint_torques(
    times: Any,
    torques: Any,
    limits: Any,
    joint_names: Sequence[str],
    *,
    count: int = 8,
    title: str = "Joint torques over their limits",
    size: tuple[int, int] = DEFAULT_SIZE,
) -> Figure:
    r"""Draw :math:`|\tau_j| / \tau_{j,\max}` against time for the ``count`` most loaded joints.

    Args:
        times: sample times (n,) [s].
        torques: joint torques (n, j) [N·m].
        limits: :math:`\tau_{j,\max} > 0` (j,) [N·m].
        joint_names: the j joint names, in column order.
        count: how many joints to draw (those with the largest peak ratio first).

    Lines have gids ``torque:<joint name>``; the limit 1 is ``limit``.
    """
    samples = as_times(times)
    names = list(joint_names)
    values = as_matrix("torques", torques, len(names))
    if values.shape[0] != samples.shape[0]:
        raise DataError(
            f"torques must have one row per time, got {values.shape[0]} rows for "
            f"{samples.shape[0]} times"
        )
    bounds = as_vector("limits", limits, len(names))
    if np.any(bounds <= 0.0):
        raise DataError(f"limits must be positive torques [N·m], got minimum {bounds.min()}")
    if count < 1:
        raise DataError(f"count must be at least 1, got {count}")
    ratios = np.abs(values) / bounds
    order = np.argsort(-ratios.max(axis=0), kind="stable")[:count]
    figure = create_figure(size)
    axes = figure.add_subplot()
    for index, column in enumerate(order):
        (line,) = axes.plot(
            samples, ratios[:, column], label=names[column], linestyle=_line_style(index)
        )
        line.set_gid(f"torque:{names[column]}")
    _limit_line(axes)
    axes.set_xlabel("time [s]")
    axes.set_ylabel("|τ| / τ_max")
    axes.set_title(title)
    axes.grid(True, alpha=0.3)
    # Below the axes: inside, a legend of up to nine names hides curves or the limit.
    figure.subplots_adjust(bottom=TORQUE_LEGEND_ROOM)
    axes.legend(
        loc="upper center",
        bbox_to_anchor=(0.5, -0.1),
        fontsize="x-small",
        ncol=TORQUE_LEGEND_COLUMNS,
        frameon=False,
    )
    return figure


def plot_external_wrenches(
    times: Any,
    wrenches: Mapping[str, Any],
    *,
    title: str = "External wrenches applied to the body",
    size: tuple[int, int] = DEFAULT_SIZE,
) -> Figure:
    r"""Draw, per frame, :math:`\|f\|` [N] and, if any is non-zero, :math:`\|\tau\|` [N·m].

    Args:
        times: sample times (n,) [s].
        wrenches: {frame name: (f, τ) (n, 6) [N, N·m]} applied at the frame origin.

    The torques' axes are drawn only when some :math:`\|\tau\|` exceeds
    :data:`~poise.report.applied_wrenches.APPLIED_TORQUE` (a push is a force alone).
    Lines have gids ``external_force:<frame>`` and ``external_torque:<frame>``.
    """
    samples = as_times(times)
    if not wrenches:
        raise DataError("wrenches must name at least one frame, got an empty mapping")
    series = {}
    for name, value in wrenches.items():
        matrix = as_matrix(f"wrenches[{name!r}]", value, 6)
        if matrix.shape[0] != samples.shape[0]:
            raise DataError(
                f"wrenches[{name!r}] must have one row per time ({samples.shape[0]}), got "
                f"{matrix.shape[0]}"
            )
        series[name] = matrix
    forces = {name: np.linalg.norm(matrix[:, :3], axis=1) for name, matrix in series.items()}
    torques = {name: np.linalg.norm(matrix[:, 3:], axis=1) for name, matrix in series.items()}
    with_torques = any(float(values.max()) > APPLIED_TORQUE for values in torques.values())
    figure = create_figure(size)
    force_axes = figure.add_subplot(2, 1, 1) if with_torques else figure.add_subplot()
    panels = [(force_axes, forces, "external_force", "force |f| [N]")]
    if with_torques:
        torque_axes = figure.add_subplot(2, 1, 2, sharex=force_axes)
        panels.append((torque_axes, torques, "external_torque", "torque |τ| [N·m]"))
    color = COLORS["external_force"]
    for axes, magnitudes, kind, label in panels:
        for index, (name, values) in enumerate(magnitudes.items()):
            # Steps: a recorded wrench is applied over the step that starts at its sample.
            (line,) = axes.plot(
                samples,
                values,
                label=name,
                color=color,
                linestyle=_line_style(index),
                drawstyle="steps-post",
            )
            line.set_gid(f"{kind}:{name}")
        axes.set_ylim(bottom=0.0)
        axes.set_ylabel(label)
        axes.grid(True, alpha=0.3)
        axes.legend(loc="best", fontsize="x-small")
    force_axes.set_title(title)
    panels[-1][0].set_xlabel("time [s]")
    return figure
