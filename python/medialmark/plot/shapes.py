"""Shapes: contour, medial axis, endings, ending tangents and γ-samples, one or a gallery."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from medialmark._core import Shape

from ._common import YAxis, _check_y_axis, _finish, _new_axes, _pyplot, _save


def plot_shape(
    shape: Shape,
    *,
    gamma: float = 1 / 3,
    ax: Axes | None = None,
    title: str | None = None,
    exterior: bool = False,
    save: str | Path | None = None,
    legend: bool | None = None,
    margin: float = 0.2,
    y_axis: YAxis = "down",
) -> Axes:
    """Draw a shape: contour, pruned medial axis, endings, ending tangents and gamma-samples.

    Parameters
    ----------
    shape
        The shape to draw.
    gamma
        The gamma of the samples shown.
    ax
        Axes to draw into; a new figure when None.
    title
        Axes title.
    exterior
        Also draw the pruned exterior medial axis (dashed). It runs out of the convex hull
        towards infinity, so the frame is the shape's box widened by ``margin`` and the exterior
        axis is cut at it (the legend says so).
    save
        Write the figure to this path (PNG or SVG by suffix).
    legend
        Put a legend under the axes (default: only when the figure is a new one).
    margin
        With ``exterior``: the frame's margin around the shape's bounding box, as a fraction of
        its larger side.
    y_axis
        ``"down"`` (image coordinates: a mask's rows) or ``"up"`` (outline and TPS files
        digitised with y up, as Momocs and tpsDig store them).

    Returns
    -------
    The axes drawn into.
    """
    _check_y_axis(y_axis)
    standalone = ax is None
    ax = _new_axes(ax)
    c = shape.contour
    closed = np.vstack([c, c[:1]])
    ax.plot(closed[:, 0], closed[:, 1], "-", color="0.35", lw=1.0, zorder=1, label="contour")
    _draw_axis(ax, shape.medial_axis, color="tab:blue", ls="-", label="medial axis (pruned)")
    if exterior:
        _draw_axis(
            ax,
            shape.exterior_axis,
            color="tab:cyan",
            ls="--",
            label="exterior medial axis (cut at the frame)",
        )
    axis = shape.medial_axis
    ends = axis.vertices[axis.endings] if len(axis.endings) else np.zeros((0, 2))
    tangents = axis.tangents
    for e, t in zip(ends, tangents):
        for q in t:
            ax.plot([e[0], q[0]], [e[1], q[1]], ":", color="tab:red", lw=0.9, zorder=2)
    if len(tangents):
        tp = tangents.reshape(-1, 2)
        ax.plot(
            tp[:, 0],
            tp[:, 1],
            "s",
            ms=4,
            mfc="none",
            mec="tab:red",
            zorder=4,
            label="ending tangents (contact points)",
        )
    ax.plot(ends[:, 0], ends[:, 1], "o", ms=5, color="tab:red", zorder=4, label="endings")
    samples = shape.gamma_samples(gamma)
    sp = c[samples]
    ax.plot(
        sp[:, 0],
        sp[:, 1],
        ".",
        ms=4,
        color="tab:green",
        zorder=3,
        label=f"γ-samples (γ = {gamma:.3g})",
    )
    # The exterior axis runs out of the convex hull towards infinity: frame the shape with a
    # margin that shows where the exterior axis leaves it, and cut it there.
    lo, hi = c.min(axis=0), c.max(axis=0)
    pad = (margin if exterior else 0.05) * float(np.max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    label = title if title is not None else (Path(shape.source).name if shape.source else None)
    subtitle = f"{len(axis.endings)} endings, {len(samples)} γ-samples"
    _finish(ax, f"{label}\n{subtitle}" if label else subtitle, y_axis=y_axis)
    if legend if legend is not None else standalone:
        ax.legend(
            loc="upper center", bbox_to_anchor=(0.5, -0.02), fontsize=7, ncol=2, frameon=False
        )
    if standalone:
        ax.figure.tight_layout()  # type: ignore[union-attr]
    _save(ax.figure, save)  # type: ignore[arg-type]
    return ax


def _draw_axis(ax: Axes, axis: Any, *, color: str, ls: str, label: str | None = None) -> None:
    """Draw a medial axis, one polyline per branch (a dash pattern runs on along a branch)."""
    v = np.asarray(axis.vertices, dtype=np.float64)
    e = np.asarray(axis.edges, dtype=np.int64).reshape(-1, 2)
    if len(e) == 0:
        return
    from matplotlib.collections import LineCollection

    branches = [np.asarray(b, dtype=np.int64) for b in axis.branches]
    covered = sum(max(len(b) - 1, 0) for b in branches)
    if branches and covered == len(e):
        segs = [v[b] for b in branches if len(b) > 1]
    else:  # branches that do not cover the edges: draw the edges one by one
        segs = list(np.stack([v[e[:, 0]], v[e[:, 1]]], axis=1))
    ax.add_collection(
        LineCollection(segs, colors=color, linewidths=1.0, linestyles=ls, zorder=2, label=label)
    )


def plot_gallery(
    shapes: Sequence[Shape],
    *,
    titles: Sequence[str] | None = None,
    gamma: float = 1 / 3,
    columns: int = 4,
    most: int | None = None,
    flagged: npt.ArrayLike | None = None,
    save: str | Path | None = None,
    y_axis: YAxis = "down",
) -> Figure:
    """Draw shapes with :func:`plot_shape` in a grid, with one legend and a caption; return it.

    Panels are titled with the shape's index (from 0, as in ``summary.json``) and its title.
    ``most`` draws only ``most`` of the shapes: the flagged ones first (``flagged``, e.g.
    ``Quality.flagged``; a flagged shape has a red frame and title), then the first of the
    others, in index order; the caption says how many of how many are shown and which
    ("16 of 40 shapes (the 3 flagged and the first 13 others)"). ``y_axis`` is
    :func:`plot_shape`'s: ``"down"`` for masks, ``"up"`` for outlines digitised with y up.
    """
    _check_y_axis(y_axis)
    plt = _pyplot()
    total = len(shapes)
    flags = np.zeros(total, dtype=bool) if flagged is None else np.asarray(flagged, dtype=bool)
    if flags.shape != (total,):
        raise ValueError(f"flagged: expected {total} booleans, got shape {flags.shape}")
    n = total if most is None else max(0, min(int(most), total))
    order = np.concatenate([np.flatnonzero(flags), np.flatnonzero(~flags)])
    shown = np.sort(order[:n])
    n_bad = int(flags[shown].sum())
    cols = max(1, min(columns, n))
    rows = max(1, -(-n // cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.4 * rows + 0.7), squeeze=False)
    for slot, axx in enumerate(axes.flat):
        if slot >= n:
            axx.axis("off")
            continue
        i = int(shown[slot])
        name = titles[i] if titles is not None else Path(shapes[i].source or "").name
        plot_shape(
            shapes[i],
            gamma=gamma,
            ax=axx,
            title=f"{i}: {name}" if name else str(i),
            y_axis=y_axis,
        )
        if flags[i]:
            axx.title.set_color("tab:red")
            for spine in axx.spines.values():
                spine.set_edgecolor("tab:red")
                spine.set_linewidth(2.5)
    if n == total:
        what = f"all {total} shapes"
    elif n_bad and n_bad < int(flags.sum()):
        what = f"{n} of {total} shapes (the first {n} of the {int(flags.sum())} flagged)"
    elif n_bad:
        what = f"{n} of {total} shapes (the {n_bad} flagged and the first {n - n_bad} others)"
    else:
        what = f"{n} of {total} shapes (the first {n})"
    frame = "image coordinates (px, y down)" if y_axis == "down" else "input coordinates (y up)"
    caption = (
        f"{what}: contour, pruned medial axis, its endings with their two ending tangents "
        f"(dotted), and the γ-samples; {frame}"
    )
    if flags.any():
        caption += f"\nred frame: flagged ({int(flags.sum())} of {total})"
    handles, labels = axes.flat[0].get_legend_handles_labels() if n else ([], [])
    fig.legend(
        handles,
        labels,
        loc="lower center",
        ncol=max(1, len(labels)),
        fontsize=8,
        frameon=False,
        bbox_to_anchor=(0.5, 0.0),
    )
    fig.suptitle(caption, fontsize=9)
    fig.tight_layout(rect=(0.0, 0.05, 1.0, 0.97))
    _save(fig, save)
    return fig  # type: ignore[no-any-return]
