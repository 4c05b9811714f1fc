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

    from medialmark._api import Landmarks
    from medialmark._core import Correspondence, Shape
    from medialmark.model import ShapeModel
    from medialmark.quality import Quality

__all__ = [
    "plot_all_landmarks",
    "plot_gallery",
    "plot_landmarks",
    "plot_match",
    "plot_measures",
    "plot_modes",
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
        if hasattr(os, "fchmod"):  # mkstemp makes 0600; use the mode open() would
            mask = os.umask(0o022)
            os.umask(mask)
            os.fchmod(fd, 0o666 & ~mask)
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
    standalone = ax is None
    ax = _new_axes(ax)
    c = shape.contour
    closed = np.vstack([c, c[:1]])
    ax.plot(closed[:, 0], closed[:, 1], "-", color="0.35", lw=1.0, zorder=1, label="contour")
    _draw_axis(ax, shape.medial_axis, color="tab:blue", ls="-", label="medial axis (pruned)")
    if exterior:
        _draw_axis(ax, shape.exterior_axis, color="tab:cyan", ls="--", label="exterior axis")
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
    # The exterior axis runs out of the convex hull towards infinity: frame the shape, not it.
    lo, hi = c.min(axis=0), c.max(axis=0)
    pad = 0.05 * float(np.max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(hi[1] + pad, lo[1] - pad)
    label = title if title is not None else (Path(shape.source).name if shape.source else None)
    subtitle = f"{len(axis.endings)} endings, {len(samples)} γ-samples"
    _finish(ax, f"{label}\n{subtitle}" if label else subtitle)
    if standalone:
        ax.legend(
            loc="upper center", bbox_to_anchor=(0.5, -0.02), fontsize=7, ncol=2, frameon=False
        )
        ax.figure.tight_layout()  # type: ignore[union-attr]
    _save(ax.figure, save)  # type: ignore[arg-type]
    return ax


def _draw_axis(ax: Axes, axis: Any, *, color: str, ls: str, label: str | None = None) -> None:
    v = axis.vertices
    e = axis.edges
    if len(e) == 0:
        return
    from matplotlib.collections import LineCollection

    segs = np.stack([v[e[:, 0]], v[e[:, 1]]], axis=1)
    ax.add_collection(
        LineCollection(
            list(segs), colors=color, linewidths=1.0, linestyles=ls, zorder=2, label=label
        )
    )


def plot_gallery(
    shapes: Sequence[Shape],
    *,
    titles: Sequence[str] | None = None,
    gamma: float = 1 / 3,
    columns: int = 4,
    most: int | None = None,
    save: str | Path | None = None,
) -> Figure:
    """Draw shapes with :func:`plot_shape` in a grid, with one legend and a caption; return it.

    ``most`` draws only the first ``most`` shapes; the caption then says how many of how many
    are shown ("16 of 40 shapes").
    """
    plt = _pyplot()
    total = len(shapes)
    n = total if most is None else max(0, min(int(most), total))
    cols = max(1, min(columns, n))
    rows = max(1, -(-n // cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.4 * rows + 0.7), squeeze=False)
    for i, axx in enumerate(axes.flat):
        if i < n:
            plot_shape(shapes[i], gamma=gamma, ax=axx, title=None if titles is None else titles[i])
        else:
            axx.axis("off")
    shown = f"all {total} shapes" if n == total else f"{n} of {total} shapes (the first {n})"
    caption = (
        f"{shown}: contour, pruned medial axis, its endings with their two ending tangents "
        f"(dotted), and the γ-samples; image coordinates (px, y down)"
    )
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


def _arc(start: int, end: int, n: int) -> npt.NDArray[np.int64]:
    """Contour indices from ``start`` to ``end`` inclusive, forward cyclically.

    The whole loop when they are equal.
    """
    length = (end - start) % n or n
    return (start + np.arange(length + 1)) % n


def plot_match(
    m: Correspondence,
    a: Shape,
    b: Shape,
    *,
    ax: Axes | None = None,
    save: str | Path | None = None,
    title: str | None = None,
    gap: float = 0.15,
) -> Figure:
    """Draw a correspondence: ``a`` on the left, ``b`` to its right at the same scale.

    Corresponding contour segments (``m.segments``) have the same colour on both shapes; for the
    baselines (no segments) both contours are drawn in one colour. Thin grey lines join the
    matched samples, anchors are black squares and medial-axis endings red dots.

    Parameters
    ----------
    m
        The correspondence, ``match(a, b)``.
    a, b
        The shapes it was computed on.
    ax
        Axes to draw into; a new figure when None.
    save
        Write the figure to this path (PNG or SVG by suffix).
    title
        Axes title (default: method, pair count and cost).
    gap
        Horizontal gap between the shapes, as a fraction of the wider one's width.

    Returns
    -------
    The figure drawn into.
    """
    from matplotlib.collections import LineCollection

    ax = _new_axes(ax, size=(9.0, 4.5))
    ca = np.asarray(a.contour, dtype=np.float64)
    cb = np.asarray(b.contour, dtype=np.float64)
    wa = np.ptp(ca[:, 0])
    wb = np.ptp(cb[:, 0])
    # b's left edge sits gap * width to the right of a's right edge, vertically centred on a.
    shift = np.array(
        [
            ca[:, 0].max() + gap * max(wa, wb) - cb[:, 0].min(),
            ca[:, 1].mean() - cb[:, 1].mean(),
        ]
    )
    cb = cb + shift
    sa = np.asarray(m.samples_a, dtype=np.int64)
    sb = np.asarray(m.samples_b, dtype=np.int64)
    segs = np.asarray(m.segments, dtype=np.int64).reshape(-1, 2, 2)
    if len(segs) == 0:
        for c in (ca, cb):
            closed = np.vstack([c, c[:1]])
            ax.plot(closed[:, 0], closed[:, 1], "-", color="tab:blue", lw=1.6, zorder=1)
    else:
        import matplotlib as mpl

        cmap = mpl.colormaps["tab10" if len(segs) <= 10 else "tab20"]
        for k, seg in enumerate(segs):
            colour = cmap(k % cmap.N)
            for c, samples, (s0, s1) in ((ca, sa, seg[0]), (cb, sb, seg[1])):
                idx = _arc(int(samples[s0]), int(samples[s1]), len(c))
                ax.plot(c[idx, 0], c[idx, 1], "-", color=colour, lw=2.0, zorder=1)
    pa = np.asarray(m.points_a, dtype=np.float64)
    pb = np.asarray(m.points_b, dtype=np.float64) + shift
    if len(pa):
        lines = np.stack([pa, pb], axis=1)
        ax.add_collection(LineCollection(list(lines), colors="0.6", linewidths=0.5, zorder=2))
        ax.plot(pa[:, 0], pa[:, 1], ".", ms=3, color="0.25", zorder=3)
        ax.plot(pb[:, 0], pb[:, 1], ".", ms=3, color="0.25", zorder=3)
    ea = np.asarray(m.endings_a, dtype=np.float64).reshape(-1, 2)
    eb = np.asarray(m.endings_b, dtype=np.float64).reshape(-1, 2) + shift
    ends = np.vstack([ea, eb])
    ax.plot(ends[:, 0], ends[:, 1], "o", ms=4, color="tab:red", zorder=4)
    anchors = np.asarray(m.anchors, dtype=np.int64).reshape(-1, 2)
    if len(anchors):
        qa = ca[sa[anchors[:, 0]]]
        qb = cb[sb[anchors[:, 1]]]
        q = np.vstack([qa, qb])
        ax.plot(q[:, 0], q[:, 1], "s", ms=6, mfc="none", mec="k", mew=1.2, zorder=5)
    if title is None:
        title = f"{m.method}: {len(pa)} pairs, cost {m.cost:.2f}"
        title += " (fallback: no ending pair, the whole contour matched)" if m.fallback else ""
    _finish(ax, title)
    ax.legend(
        handles=_match_legend(bool(len(segs)), bool(len(anchors))),
        loc="upper center",
        bbox_to_anchor=(0.5, -0.01),
        ncol=2,
        fontsize=7,
        frameon=False,
    )
    _save(ax.figure, save)  # type: ignore[arg-type]
    return ax.figure  # type: ignore[return-value]


def _match_legend(segments: bool, anchors: bool) -> list[Any]:
    """Legend entries of :func:`plot_match`: what each mark means."""
    from matplotlib.lines import Line2D

    items = [
        Line2D(
            [],
            [],
            color="0.6",
            lw=0.8,
            marker=".",
            mfc="0.25",
            mec="0.25",
            label="matched pair (left shape -> right shape)",
        ),
        Line2D([], [], ls="none", marker="o", ms=4, color="tab:red", label="medial-axis ending"),
    ]
    if anchors:
        items.append(
            Line2D(
                [],
                [],
                ls="none",
                marker="s",
                ms=6,
                mfc="none",
                mec="k",
                label="anchor: matched ending tangent",
            )
        )
    items.append(
        Line2D(
            [],
            [],
            color="tab:blue",
            lw=2.0,
            label="corresponding segments (one colour per pair)" if segments else "contour",
        )
    )
    return items


def plot_landmarks(
    points: npt.ArrayLike,
    *,
    ax: Axes | None = None,
    save: str | Path | None = None,
    title: str | None = None,
    tile: bool = False,
    columns: int = 6,
    cmap: str = "viridis",
) -> Figure:
    """Draw corresponding landmarks of several shapes, each landmark coloured by its index.

    Parameters
    ----------
    points
        (S, L, 2) landmark positions; landmark ``l`` corresponds across shapes.
    ax
        Axes to draw into when not tiling; a new figure when None.
    save
        Write the figure to this path (PNG or SVG by suffix).
    title
        Title (of the axes, or of the figure when tiling).
    tile
        One small panel per shape instead of all shapes overlaid.
    columns
        Panels per row when tiling.
    cmap
        A matplotlib colormap name; the default is not cyclic, so that landmark 0 and the last
        landmark (neighbours on the outline) are told apart, and a colour bar gives the index.

    Returns
    -------
    The figure drawn into.
    """
    import matplotlib as mpl

    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 3 or pts.shape[2] != 2:
        raise ValueError(f"points: expected shape (S, L, 2), got {pts.shape}")
    s_count, l_count = pts.shape[:2]
    colours = mpl.colormaps[cmap](np.arange(l_count) / max(l_count, 1))
    if tile:
        plt = _pyplot()
        cols = max(1, min(columns, s_count))
        rows = max(1, -(-s_count // cols))
        fig, axes = plt.subplots(rows, cols, figsize=(2.0 * cols, 2.0 * rows), squeeze=False)
        for i, axx in enumerate(axes.flat):
            if i >= s_count:
                axx.axis("off")
                continue
            p = pts[i]
            closed = np.vstack([p, p[:1]])
            axx.plot(closed[:, 0], closed[:, 1], "-", color="0.7", lw=0.6, zorder=1)
            axx.scatter(p[:, 0], p[:, 1], c=colours, s=8, zorder=2)
            _finish(axx, str(i))
        if title:
            fig.suptitle(title, fontsize=10)
        fig.tight_layout()
        _save(fig, save)
        return fig  # type: ignore[no-any-return]
    ax = _new_axes(ax)
    for p in pts:
        closed = np.vstack([p, p[:1]])
        ax.plot(closed[:, 0], closed[:, 1], "-", color="0.8", lw=0.4, zorder=1)
    flat = pts.reshape(-1, 2)
    ax.scatter(flat[:, 0], flat[:, 1], c=np.tile(colours, (s_count, 1)), s=5, zorder=2)
    norm = mpl.colors.Normalize(vmin=0, vmax=max(l_count - 1, 1))
    bar = ax.figure.colorbar(
        mpl.cm.ScalarMappable(norm=norm, cmap=mpl.colormaps[cmap]), ax=ax, shrink=0.7
    )
    bar.set_label("landmark index")
    _finish(ax, title if title is not None else f"{s_count} shapes, {l_count} landmarks")
    ax.set_xlabel(
        f"all {s_count} shapes overlaid as given (input coordinates, y down);\n"
        "dots: landmarks by index; grey: the polygon through each shape's landmarks",
        fontsize=7,
    )
    _save(ax.figure, save)  # type: ignore[arg-type]
    return ax.figure  # type: ignore[return-value]


def plot_modes(
    model: ShapeModel,
    *,
    n_modes: int = 3,
    sigmas: Sequence[float] = (-2, 0, 2),
    save: str | Path | None = None,
) -> Figure:
    """Draw the main modes of variation: rows = modes, columns = multiples of the mode's sd.

    Each panel is ``model.mode_shapes(mode, sigmas)[column]`` as a closed polyline, with the mean
    shape in light grey behind it (Xie & Heng, Fig. 4/5); each title gives the mode's share of
    the model's variance.

    Parameters
    ----------
    model
        A fitted :class:`~medialmark.model.ShapeModel`.
    n_modes
        Number of modes (rows); at most ``model.n_modes``.
    sigmas
        Multiples of the standard deviation (columns).
    save
        Write the figure to this path (PNG or SVG by suffix).

    Returns
    -------
    The figure.
    """
    plt = _pyplot()
    rows = max(1, min(int(n_modes), model.n_modes))
    sig = list(sigmas)
    fig, axes = plt.subplots(rows, len(sig), figsize=(2.2 * len(sig), 2.2 * rows), squeeze=False)
    mean = np.vstack([model.mean, model.mean[:1]])
    all_shapes = [model.mode_shapes(r, sig) for r in range(rows)]
    stacked = np.concatenate([s.reshape(-1, 2) for s in all_shapes] + [mean])
    lo, hi = stacked.min(axis=0), stacked.max(axis=0)
    pad = 0.05 * float(np.max(hi - lo))
    var = np.asarray(model.variances, dtype=np.float64)
    pct = 100.0 * var / var.sum() if var.size and var.sum() > 0 else None
    for r in range(rows):
        shapes = all_shapes[r]
        for c, s in enumerate(sig):
            axx = axes[r, c]
            axx.plot(mean[:, 0], mean[:, 1], "-", color="0.82", lw=2.0, zorder=1)
            p = np.vstack([shapes[c], shapes[c][:1]])
            axx.plot(p[:, 0], p[:, 1], "-", color="tab:blue", lw=1.2, zorder=2)
            axx.set_xlim(lo[0] - pad, hi[0] + pad)
            axx.set_ylim(hi[1] + pad, lo[1] - pad)  # same frame in every panel, y down
            share = f" ({pct[r]:.0f} %)" if pct is not None else ""
            _finish(axx, f"mode {r + 1}{share}, {s:+g} sd" if s else f"mode {r + 1}{share}, mean")
    fig.suptitle(
        "grey: mean shape; blue: mean + k sd along the mode (% of the total variance)", fontsize=8
    )
    fig.tight_layout()
    _save(fig, save)
    return fig  # type: ignore[no-any-return]


def plot_measures(
    results: dict[str, dict[str, tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]]],
    *,
    save: str | Path | None = None,
    per_landmark: bool = False,
    unit: str = "Procrustes units (mean shape of unit centroid size)",
) -> Figure:
    """Compactness, generalisation and specificity against the number of modes, per method.

    Parameters
    ----------
    results
        ``{method: {"compactness": (values, se), "generalization": (values, se),
        "specificity": (values, se)}}``; ``values[k]`` is the measure with ``k + 1`` modes. A
        missing measure is skipped for that method.
    save
        Write the figure to this path (PNG or SVG by suffix).
    per_landmark
        The compactness values are ``C(M) / L`` (say so on the axis).
    unit
        The length unit of the shapes, for the axis labels.

    Returns
    -------
    The figure (three panels): each titled with "lower is better", error bars one standard
    error, the y axes labelled with the quantity and its unit.
    """
    plt = _pyplot()
    c_label = "C(M) / L = Σ λ_m / L" if per_landmark else "C(M) = Σ_{m ≤ M} λ_m"
    names = (
        ("compactness", "Compactness (lower is better)", f"{c_label}\n[unit²]"),
        ("generalization", "Generalisation (lower is better)", "G(M): leave-one-out error\n[unit]"),
        ("specificity", "Specificity (lower is better)", "Sp(M): sample to nearest shape\n[unit]"),
    )
    fig, axes = plt.subplots(1, 3, figsize=(12.0, 3.9))
    for axx, (key, label, ylabel) in zip(axes, names):
        for method, measures in results.items():
            if key not in measures:
                continue
            val, se = (np.asarray(x, dtype=np.float64).ravel() for x in measures[key])
            modes = np.arange(1, len(val) + 1)
            axx.errorbar(modes, val, yerr=se, marker="o", ms=3, capsize=2, lw=1.2, label=method)
        axx.set_xlabel("number of modes M")
        axx.set_ylabel(ylabel, fontsize=8)
        axx.set_title(label, fontsize=10)
        axx.grid(alpha=0.3)
        if len(results) > 0:
            axx.legend(fontsize=8)
    fig.suptitle(f"unit: {unit}; error bars: one standard error", fontsize=8, y=0.02)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    _save(fig, save)
    return fig  # type: ignore[no-any-return]


def _label_step(n: int, most: int = 12) -> int:
    """Return the smallest step of 1, 2, 5, 10, 20, 25, 50, ... giving at most ``most`` labels."""
    for base in (1, 10, 100, 1000, 10000):
        for m in (1, 2, 5) if base == 1 else (1, 2, 2.5, 5):
            step = int(m * base)
            if -(-n // step) <= most:
                return step
    return max(1, n // most)


def _page_path(pattern: str | Path, page: int) -> Path:
    text = str(pattern)
    if "{page}" in text:
        return Path(text.format(page=page))
    p = Path(text)
    return p.with_name(f"{p.stem}_p{page}{p.suffix or '.png'}")


def _landmark_panel(
    ax: Axes,
    contour: npt.NDArray[np.float64],
    points: npt.NDArray[np.float64],
    colours: npt.NDArray[np.float64],
    step: int,
    *,
    fontsize: float = 6.0,
    size: float = 9.0,
) -> None:
    """One shape: contour, landmark sequence, landmarks by colour, every ``step``-th numbered."""
    c = np.vstack([contour, contour[:1]])
    p = points
    ax.plot(c[:, 0], c[:, 1], "-", color="0.55", lw=0.9, zorder=1)
    ax.plot(p[:, 0], p[:, 1], "-", color="0.8", lw=0.5, zorder=2)
    ax.scatter(p[:, 0], p[:, 1], c=colours, s=size, zorder=3, linewidths=0)
    ax.scatter(p[:1, 0], p[:1, 1], s=4.5 * size, facecolors="none", edgecolors="k", zorder=4)
    span = float(np.max(np.ptp(c, axis=0))) or 1.0
    centre = c.mean(axis=0)
    for j in range(0, len(p), step):
        # the number sits just outside the contour, along the ray from the centroid
        out = p[j] - centre
        out = out / (np.linalg.norm(out) or 1.0)
        q = p[j] + 0.045 * span * out
        ax.annotate(str(j), q, fontsize=fontsize, ha="center", va="center", color="0.1", zorder=5)
    lo, hi = np.minimum(c.min(0), p.min(0)), np.maximum(c.max(0), p.max(0))
    pad = 0.09 * float(np.max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(hi[1] + pad, lo[1] - pad)


def plot_all_landmarks(
    result: Landmarks | tuple[Sequence[npt.ArrayLike], npt.ArrayLike, Quality | None],
    out_path_pattern: str | Path,
    *,
    per_page: int = 16,
    columns: int = 4,
    names: Sequence[str] | None = None,
    reference: int | None = None,
    cmap: str = "viridis",
) -> list[Path]:
    """Draw every shape with its numbered landmarks, in pages of a grid; mark flagged shapes.

    Each panel shows the shape's contour (grey), the landmark sequence as a thin line, the
    landmarks coloured by index on a non-cyclic colour map (so that the first and the last
    landmark are told apart; a colour bar gives the scale) and the numbers of every k-th
    landmark (every one when there are few; landmark 0 always, with a black ring). A flagged
    shape (:class:`~medialmark.quality.Quality`) has a red frame and its reasons in red in the
    title; the reference has a blue frame. Panels are titled with the shape's index (from 0, as
    in ``summary.json`` and the command line's warnings) and name.

    Parameters
    ----------
    result
        A :class:`~medialmark.Landmarks` (its shapes' contours, points and ``quality`` when it
        has one), or a tuple ``(contours, points, quality)`` with ``quality`` possibly None.
    out_path_pattern
        Where to write the pages: a path containing ``{page}`` (formatted with the page
        number, from 1), or a path such as ``out/landmarks.png``, written as
        ``out/landmarks_p1.png``, ``out/landmarks_p2.png``, ...
    per_page
        Shapes per page.
    columns
        Panels per row.
    names
        A name per shape for the panel titles (default: a Landmarks' file names, else none).
    reference
        Index of the reference shape (default: a Landmarks' reference or the quality's).
    cmap
        Matplotlib colour map of the landmark index; use a sequential one.

    Returns
    -------
    The paths written, one per page.
    """
    import matplotlib as mpl

    plt = _pyplot()
    quality: Quality | None
    if isinstance(result, tuple):
        contours_in, points_in, quality = result
        contours = [np.asarray(c, dtype=np.float64) for c in contours_in]
        pts = np.asarray(points_in, dtype=np.float64)
    else:
        contours = [np.asarray(s.contour, dtype=np.float64) for s in result.shapes]
        pts = np.asarray(result.points, dtype=np.float64)
        quality = getattr(result, "quality", None)
        if names is None:
            names = [Path(s).name for s in result.sources]
        if reference is None:
            reference = result.reference
    if reference is None and quality is not None:
        reference = quality.reference
    if pts.ndim != 3 or pts.shape[2] != 2:
        raise ValueError(f"points: expected shape (S, L, 2), got {pts.shape}")
    s_count, l_count = pts.shape[:2]
    if len(contours) != s_count:
        raise ValueError(f"{len(contours)} contours for {s_count} landmark sets")
    if per_page < 1:
        raise ValueError(f"per_page must be at least 1, got {per_page}")
    step = _label_step(l_count)
    colour_map = mpl.colormaps[cmap]
    norm = mpl.colors.Normalize(vmin=0, vmax=max(l_count - 1, 1))
    colours = colour_map(norm(np.arange(l_count)))
    n_flagged = int(np.sum(quality.flagged)) if quality is not None else 0
    pages = -(-s_count // per_page)
    cols = max(1, min(columns, per_page, s_count))
    written = []
    for page in range(pages):
        first = page * per_page
        last = min(first + per_page, s_count)
        rows = -(-(last - first) // cols)  # a short last page gets only the rows it fills
        fig, axes = plt.subplots(
            rows, cols, figsize=(3.3 * cols + 0.9, 3.5 * rows + 0.6), squeeze=False
        )
        for slot, axx in enumerate(axes.flat):
            k = first + slot
            if k >= last:
                axx.axis("off")
                continue
            _landmark_panel(axx, contours[k], pts[k], colours, step)
            # the index, as in summary.json and the command line's warnings
            head = f"{k}" + (f": {names[k]}" if names is not None else "")
            if k == reference:
                head += " (reference)"
            flagged = quality is not None and bool(quality.flagged[k])
            reasons = quality.reasons(k) if quality is not None else []
            _finish(axx, None)
            if flagged:
                axx.set_title(
                    head + "\n" + "; ".join(reasons), fontsize=7.5, color="tab:red", wrap=True
                )
            else:
                axx.set_title(head, fontsize=8)
            frame = "tab:red" if flagged else ("tab:blue" if k == reference else None)
            for spine in axx.spines.values():
                spine.set_visible(frame is not None)
                if frame is not None:
                    spine.set_edgecolor(frame)
                    spine.set_linewidth(2.5)
        title = (
            f"shapes {first + 1}\u2013{last} of {s_count} (index {first}\u2013{last - 1}), "
            f"{l_count} landmarks"
        )
        if quality is not None:
            title += f"; {n_flagged} flagged (red)"
        if step > 1:
            title += f"; landmarks 0, {step}, {2 * step}, … numbered"
        fig.suptitle(title, fontsize=11)
        width = 3.3 * cols + 0.9
        fig.tight_layout(rect=(0.0, 0.0, 1.0 - 1.2 / width, 0.97))
        bar_ax = fig.add_axes((1.0 - 1.0 / width, 0.15, 0.012, 0.7))
        bar = fig.colorbar(mpl.cm.ScalarMappable(norm=norm, cmap=colour_map), cax=bar_ax)
        bar.set_label("landmark index")
        path = _page_path(out_path_pattern, page + 1)
        _save(fig, path)
        plt.close(fig)
        written.append(path)
    return written
