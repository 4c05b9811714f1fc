"""Figures (matplotlib, the ``plot`` extra): shapes, matches, landmarks, modes and measures.

Every function draws into the given axes (or a new figure), returns the axes or figure, and saves
PNG or SVG when ``save`` is a path. Images are drawn with y pointing down, as in the image the
shape came from.
"""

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

__all__ = [
    "plot_gallery",
    "plot_shape",
]


def _pyplot() -> Any:
    try:
        import matplotlib

        if matplotlib.get_backend().lower() not in ("agg", "svg", "pdf") and not _has_display():
            matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "medialmark's plots need matplotlib: pip install 'medialmark[plot]'"
        ) from exc
    return plt


def _has_display() -> bool:
    import os

    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _new_axes(ax: Axes | None, size: tuple[float, float] = (5.0, 5.0)) -> Axes:
    if ax is not None:
        return ax
    plt = _pyplot()
    _, new = plt.subplots(figsize=size)
    return new  # type: ignore[no-any-return]


def _finish(ax: Axes, title: str | None) -> None:
    ax.set_aspect("equal")
    if not ax.yaxis_inverted():
        ax.invert_yaxis()
    ax.set_xticks([])
    ax.set_yticks([])
    if title:
        ax.set_title(title, fontsize=9)


def _save(fig: Figure, save: str | Path | None) -> None:
    """Save atomically: render to a temporary file beside the target, then rename it."""
    if save is None:
        return
    import os
    import tempfile

    path = Path(save)
    fmt = path.suffix.lstrip(".").lower() or "png"
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent or ".")
    try:
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, format=fmt, dpi=130)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def plot_shape(
    shape: Shape,
    *,
    gamma: float = 1 / 3,
    ax: Axes | None = None,
    title: str | None = None,
    exterior: bool = False,
    save: str | Path | None = None,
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
        Also draw the pruned exterior medial axis (dashed).
    save
        Write the figure to this path (PNG or SVG by suffix).

    Returns
    -------
    The axes drawn into.
    """
    ax = _new_axes(ax)
    c = shape.contour
    closed = np.vstack([c, c[:1]])
    ax.plot(closed[:, 0], closed[:, 1], "-", color="0.35", lw=1.0, zorder=1)
    _draw_axis(ax, shape.medial_axis, color="tab:blue", ls="-")
    if exterior:
        _draw_axis(ax, shape.exterior_axis, color="tab:cyan", ls="--")
    axis = shape.medial_axis
    ends = axis.vertices[axis.endings] if len(axis.endings) else np.zeros((0, 2))
    tangents = axis.tangents
    for e, t in zip(ends, tangents):
        for q in t:
            ax.plot([e[0], q[0]], [e[1], q[1]], ":", color="tab:red", lw=0.9, zorder=2)
    if len(tangents):
        tp = tangents.reshape(-1, 2)
        ax.plot(tp[:, 0], tp[:, 1], "s", ms=4, mfc="none", mec="tab:red", zorder=4)
    ax.plot(ends[:, 0], ends[:, 1], "o", ms=5, color="tab:red", zorder=4)
    samples = shape.gamma_samples(gamma)
    sp = c[samples]
    ax.plot(sp[:, 0], sp[:, 1], ".", ms=4, color="tab:green", zorder=3)
    # The exterior axis runs out of the convex hull towards infinity: frame the shape, not it.
    lo, hi = c.min(axis=0), c.max(axis=0)
    pad = 0.05 * float(np.max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(hi[1] + pad, lo[1] - pad)
    label = title if title is not None else (Path(shape.source).name if shape.source else None)
    subtitle = f"{len(axis.endings)} endings, {len(samples)} γ-samples"
    _finish(ax, f"{label}\n{subtitle}" if label else subtitle)
    _save(ax.figure, save)  # type: ignore[arg-type]
    return ax


def _draw_axis(ax: Axes, axis: Any, *, color: str, ls: str) -> None:
    v = axis.vertices
    e = axis.edges
    if len(e) == 0:
        return
    from matplotlib.collections import LineCollection

    segs = np.stack([v[e[:, 0]], v[e[:, 1]]], axis=1)
    ax.add_collection(LineCollection(segs, colors=color, linewidths=1.0, linestyles=ls, zorder=2))


def plot_gallery(
    shapes: Sequence[Shape],
    *,
    titles: Sequence[str] | None = None,
    gamma: float = 1 / 3,
    columns: int = 4,
    save: str | Path | None = None,
) -> Figure:
    """Draw several shapes with :func:`plot_shape` in a grid and return the figure."""
    plt = _pyplot()
    n = len(shapes)
    cols = max(1, min(columns, n))
    rows = max(1, -(-n // cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.4 * rows), squeeze=False)
    for i, axx in enumerate(axes.flat):
        if i < n:
            plot_shape(shapes[i], gamma=gamma, ax=axx, title=None if titles is None else titles[i])
        else:
            axx.axis("off")
    fig.tight_layout()
    _save(fig, save)
    return fig  # type: ignore[no-any-return]


def _as_points(x: npt.ArrayLike) -> npt.NDArray[np.float64]:
    return np.asarray(x, dtype=np.float64)
