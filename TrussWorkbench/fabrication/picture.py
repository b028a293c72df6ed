"""Headless pictures: the truss coloured by cut-list group, and the solver's convergence.

Figures are drawn on matplotlib's Agg canvas directly (``matplotlib.figure.Figure``), which
never touches pyplot's global backend, so this works under FreeCADCmd, in the GUI and in CI.
"""

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..core.errors import TrussError

LEGEND_ROWS = 30


def axonometric(V, azimuth=-60.0, elevation=30.0):
    """(n, 2) screen coordinates and (n,) depth of points ``V`` (n, 3) in a parallel view.

    The view looks down at ``elevation`` degrees from the direction ``azimuth`` degrees about
    +Z (z up on the screen).
    """
    a, e = np.radians(azimuth), np.radians(elevation)
    right = np.array([-np.sin(a), np.cos(a), 0.0])
    toward = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    up = np.cross(toward, right)
    V = np.asarray(V, dtype=np.float64)
    return np.c_[V @ right, V @ up], V @ toward


def group_colours(count):
    """(count, 4) RGBA, distinct for up to 20 groups, a sampled colour ramp beyond."""
    from matplotlib import colormaps    # heavy: only when a picture is drawn
    if count <= 10:
        return colormaps["tab10"](np.arange(count))
    if count <= 20:
        return colormaps["tab20"](np.arange(count))
    return colormaps["turbo"](np.linspace(0.05, 0.95, count))


def save_figure(figure, path):
    FigureCanvasAgg(figure)
    figure.savefig(path, format="png")
    return path


def figure_height(screen, width, legend_rows):
    """Inches of height that fit the drawing's aspect at ``width`` and the legend's rows."""
    extent = np.ptp(screen, axis=0) if len(screen) else np.ones(2)
    drawing = 0.70 * width * extent[1] / max(extent[0], 1e-12) / 0.90
    return float(np.clip(max(drawing, 0.24 * legend_rows + 1.2), 4.0, 12.0))


def structure_png(V, E, group_of_member, groups, path, title="", width=10.0, dpi=120):
    """Draw the members coloured by length group with a legend (id, length, count).

    Args:
        V: (n, 3) node positions.
        E: (k, 2) member node ids.
        group_of_member: (k,) index into ``groups`` per member.
        groups: list of cutlist.Group.
        path: the .png to write.
        title: drawn above the picture.

    Returns:
        path.
    """
    V = np.asarray(V, dtype=np.float64)
    E = np.asarray(E, dtype=np.int64).reshape(-1, 2)
    group_of_member = np.asarray(group_of_member, dtype=np.int64)
    if group_of_member.shape != (len(E),):
        raise TrussError(f"structure picture: {len(group_of_member)} group indices for "
                         f"{len(E)} members; give one per member")
    screen, depth = axonometric(V)
    # far members first, so near ones are drawn over them
    order = np.argsort(depth[E].mean(axis=1))
    colours = group_colours(len(groups))
    legend_rows = min(len(groups), LEGEND_ROWS)
    figure = Figure(figsize=(width, figure_height(screen, width, legend_rows)), dpi=dpi)
    axes = figure.add_axes([0.02, 0.02, 0.70, 0.90] if groups else [0.02, 0.02, 0.96, 0.90])
    width = 2.0 if len(E) < 500 else 1.0
    axes.add_collection(LineCollection(screen[E[order]], colors=colours[group_of_member[order]],
                                       linewidths=width, capstyle="round"))
    axes.scatter(screen[:, 0], screen[:, 1], s=4 if len(V) < 1000 else 1, c="0.25", zorder=3)
    axes.set_aspect("equal")
    axes.autoscale_view()
    axes.margins(0.03)
    axes.set_axis_off()
    figure.suptitle(title or f"{len(E)} members, {len(groups)} length groups")
    shown = groups if len(groups) <= LEGEND_ROWS else groups[:LEGEND_ROWS - 1]
    handles = [Line2D([0], [0], color=colours[i], lw=3) for i in range(len(shown))]
    names = [f"{g.id}  L = {g.length:.6g}  \u00d7 {g.count}" for g in shown]
    if len(shown) < len(groups):
        handles.append(Line2D([0], [0], color="none"))
        names.append(f"... {len(groups) - len(shown)} more groups")
    if handles:
        figure.legend(handles, names, loc="upper left", bbox_to_anchor=(0.73, 0.92),
                      fontsize="small", frameon=False, title="cut-list groups")
    return save_figure(figure, path)


def convergence_png(history, path, title="", size=(8, 5), dpi=110):
    """Plot the length error and the area change against the step on a log axis.

    Args:
        history: dict with per-step arrays "length_error" and/or "area_change" (others are
            ignored); non-positive and non-finite values are left out (log scale).
        path: the .png to write.

    Returns:
        path.
    """
    figure = Figure(figsize=size, dpi=dpi)
    axes = figure.add_subplot(1, 1, 1)
    plotted = 0
    for key, label in (("length_error", "length error"),
                       ("area_change", "relative area change")):
        values = np.abs(np.asarray(history.get(key, ()), dtype=np.float64).ravel())
        steps = np.arange(1, len(values) + 1)
        keep = np.isfinite(values) & (values > 0)
        if keep.any():
            axes.semilogy(steps[keep], values[keep], label=label)
            plotted += 1
    if plotted:
        axes.legend()
    else:
        axes.text(0.5, 0.5, "no positive length error or area change recorded",
                  ha="center", va="center", transform=axes.transAxes)
    axes.set_xlabel("step")
    axes.set_ylabel("value")
    axes.grid(True, which="both", alpha=0.3)
    axes.set_title(title or "convergence")
    return save_figure(figure, path)
