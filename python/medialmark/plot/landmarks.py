"""Corresponding landmarks: all shapes overlaid, tiled, or every shape on numbered pages."""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from medialmark._api import Landmarks
    from medialmark.quality import Quality

from medialmark.quality import _landmark_sets

from ._common import YAxis, _check_y_axis, _finish, _new_axes, _pyplot, _save, _set_y_axis


def plot_landmarks(
    points: npt.ArrayLike,
    *,
    ax: Axes | None = None,
    save: str | Path | None = None,
    title: str | None = None,
    tile: bool = False,
    columns: int = 6,
    cmap: str = "viridis",
    align: bool = True,
    reference: int | None = None,
    flagged: npt.ArrayLike | None = None,
    reflected: npt.ArrayLike | None = None,
    y_axis: YAxis = "down",
) -> Figure:
    """Draw corresponding landmarks of several shapes, each landmark coloured by its index.

    Overlaid (the default), the shapes are first similarity-aligned (``align``): each is scaled
    to the size of the Procrustes mean of the unflagged shapes and moved onto it by the
    translation and rotation -- never a reflection -- that fit it best, so that shapes of
    different sizes and positions (a large mask among small ones, images of different sizes)
    overlay readably. The mean is placed on the ``reference`` shape when one is given, so the
    overlay is in that shape's input coordinates. Flagged shapes are drawn in red under the
    others.

    Parameters
    ----------
    points
        (S, L, 2) landmark positions; landmark ``l`` corresponds across shapes.
    ax
        Axes to draw into when not tiling; a new figure when None.
    save
        Write the figure to this path (PNG or SVG by suffix).
    title
        Title (of the axes, or of the figure when tiling); when overlaid and aligned, a second
        line saying so is added.
    tile
        One small panel per shape (as given, each in its own frame) instead of all shapes
        overlaid.
    columns
        Panels per row when tiling.
    cmap
        A matplotlib colormap name; the default is not cyclic, so that landmark 0 and the last
        landmark (neighbours on the outline) are told apart, and a colour bar gives the index.
    align
        Similarity-align the overlaid shapes (see above); False draws them as given.
    reference
        Index of the shape whose frame the aligned overlay is drawn in (default: the mean's
        own frame, centred, of unit centroid size).
    flagged
        (S,) booleans, e.g. ``Quality.flagged``: these shapes are drawn in red (overlaid: under
        the others, and left out of the mean; tiled: red titles).
    reflected
        (S,) booleans, e.g. ``Landmarks.reflected``: these sets are mirrored back (x -> -x,
        :func:`~medialmark.model.unreflect`) before they are aligned, as a model of them is.
    y_axis
        ``"down"`` (image coordinates: landmarks of masks) or ``"up"`` (of outline and TPS
        files digitised with y up). The alignment keeps the handedness, so it holds for the
        aligned overlay too.

    Returns
    -------
    The figure drawn into.
    """
    import matplotlib as mpl

    _check_y_axis(y_axis)
    pts = _landmark_sets(points)
    s_count, l_count = pts.shape[:2]
    flags = np.zeros(s_count, dtype=bool) if flagged is None else np.asarray(flagged, dtype=bool)
    if flags.shape != (s_count,):
        raise ValueError(f"flagged: expected {s_count} booleans, got shape {flags.shape}")
    if reference is not None and not 0 <= reference < s_count:
        raise ValueError(f"reference: expected an index below {s_count}, got {reference}")
    n_flagged = int(flags.sum())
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
            _finish(axx, f"{i} (flagged)" if flags[i] else str(i), y_axis=y_axis)
            if flags[i]:
                axx.title.set_color("tab:red")
        if title:
            fig.suptitle(title, fontsize=10)
        fig.tight_layout()
        _save(fig, save)
        return fig  # type: ignore[no-any-return]
    standalone = ax is None
    ax = _new_axes(ax, size=(5.5, 5.5))
    n_mirrored = 0 if reflected is None else int(np.sum(np.asarray(reflected, dtype=bool)))
    if align and n_mirrored:
        from medialmark.model import unreflect

        pts = unreflect(pts, reflected)
    drawn = _similarity_aligned(pts, flags, reference) if align else pts
    # Flagged shapes: a faint red polygon under the rest, visible without hiding the others.
    for p in drawn[flags]:
        closed = np.vstack([p, p[:1]])
        ax.plot(closed[:, 0], closed[:, 1], "-", color="tab:red", lw=0.5, alpha=0.45, zorder=0.5)
    for p in drawn[~flags]:
        closed = np.vstack([p, p[:1]])
        ax.plot(closed[:, 0], closed[:, 1], "-", color="0.8", lw=0.4, zorder=1)
    good = drawn[~flags].reshape(-1, 2)
    ax.scatter(good[:, 0], good[:, 1], c=np.tile(colours, (s_count - n_flagged, 1)), s=5, zorder=2)
    norm = mpl.colors.Normalize(vmin=0, vmax=max(l_count - 1, 1))
    bar = ax.figure.colorbar(
        mpl.cm.ScalarMappable(norm=norm, cmap=mpl.colormaps[cmap]), ax=ax, shrink=0.7
    )
    bar.set_label("landmark index")
    head = title if title is not None else f"{s_count} shapes, {l_count} landmarks"
    if align:
        head += "\nsimilarity-aligned to the mean shape (no reflection)"
        if n_mirrored:
            head += f";\n{n_mirrored} mirror image{'s' if n_mirrored != 1 else ''} mirrored back"
    _finish(ax, head, y_axis=y_axis)
    if align:
        frame = f"shape {reference}'s coordinates" if reference is not None else "mean's frame"
        how = (
            f"all {s_count} shapes, each moved by translation, scale and rotation (Procrustes,\n"
            f"no reflection) onto the mean of the unflagged shapes ({frame}, y {y_axis});\n"
        )
    else:
        how = f"all {s_count} shapes overlaid as given (input coordinates, y {y_axis});\n"
    how += "dots: landmarks by index; grey: the polygon through each shape's landmarks"
    if n_flagged:
        how += f";\nred: the polygons of the {n_flagged} flagged shape(s), under the rest"
    ax.set_xlabel(how, fontsize=7)
    if standalone:
        # The box keeps its place (the limits give way to the equal aspect), so that the layout
        # leaves the caption its room whatever the shapes' proportions.
        ax.set_adjustable("datalim")
        ax.figure.tight_layout()  # type: ignore[union-attr]
    _save(ax.figure, save)  # type: ignore[arg-type]
    return ax.figure  # type: ignore[return-value]


def _similarity_aligned(
    pts: npt.NDArray[np.float64], flagged: npt.NDArray[np.bool_], reference: int | None
) -> npt.NDArray[np.float64]:
    """Every landmark set similarity-aligned (no reflection) to the unflagged shapes' mean.

    The mean is the Procrustes mean of the unflagged shapes (of all when every shape is
    flagged), so that an outlier does not pull it; it is moved onto the ``reference`` shape when
    given. Each set is scaled to the mean's centroid size, then turned and moved onto it: the
    least-squares scale would shrink a poorly fitting shape (a mirror image) out of sight. A set
    whose landmarks all coincide has no size or rotation: it becomes a dot at the mean's centre.
    """
    from medialmark.model.procrustes import align_similarity, generalized_procrustes

    centred = pts - pts.mean(axis=1, keepdims=True)
    size = np.sqrt(np.sum(centred * centred, axis=(1, 2)))
    sized = size > 0.0
    if not sized.any():
        return pts.copy()
    base = sized & ~flagged
    if not base.any():
        base = sized
    if int(base.sum()) == 1:
        mean = pts[base][0]
    else:
        _, mean, _ = generalized_procrustes(pts[base], tangent=False)
    if reference is not None and sized[reference]:
        mean, _ = align_similarity(mean, pts[reference])
    mean_size = float(np.sqrt(np.sum((mean - mean.mean(axis=0)) ** 2)))
    out = np.empty_like(pts)
    scaled = centred[sized] * (mean_size / size[sized])[:, None, None]
    out[sized], _ = align_similarity(scaled, mean, scale=False)
    out[~sized] = mean.mean(axis=0)
    return out


def _nice_steps() -> list[int]:
    """Return the label steps 1, 2, 5, 10, 20, 25, 50, 100, ..., 50000."""
    return [
        int(m * base)
        for base in (1, 10, 100, 1000, 10000)
        for m in ((1, 2, 5) if base == 1 else (1, 2, 2.5, 5))
    ]


def _label_step(n: int, most: int = 12) -> int:
    """Return the smallest step of 1, 2, 5, 10, 20, 25, 50, ... giving at most ``most`` labels."""
    for step in _nice_steps():
        if -(-n // step) <= most:
            return step
    return max(1, n // most)


def _numbered(n: int, step: int) -> npt.NDArray[np.int64]:
    """Return the landmarks numbered at ``step``: 0, step, 2 step, ..., less one too near 0.

    The last multiple is left out when fewer than ``step / 2`` landmarks separate it from
    landmark 0 round the loop (168 landmarks at step 20: 160 sits 8 from 0, beside its label).
    """
    idx = np.arange(0, n, max(1, step), dtype=np.int64)
    return np.asarray(idx[(idx == 0) | (n - idx >= step / 2)], dtype=np.int64)


def _label_places(
    contour: npt.NDArray[np.float64], points: npt.NDArray[np.float64], idx: npt.NDArray[np.int64]
) -> npt.NDArray[np.float64]:
    """Return where the numbers of ``idx`` go: just outside, on the ray from the centroid."""
    span = float(np.max(np.ptp(contour, axis=0))) or 1.0
    out = points[idx] - contour.mean(axis=0)
    norm = np.linalg.norm(out, axis=1, keepdims=True)
    out = out / np.where(norm > 0, norm, 1.0)
    return np.asarray(points[idx] + 0.045 * span * out, dtype=np.float64)


def _labels_collide(
    places: npt.NDArray[np.float64], texts: Sequence[str], char: float, height: float
) -> bool:
    """Return whether two labels' boxes (``char`` wide a character, ``height`` tall) clash.

    Two boxes clash when they keep less than a character's width apart across and less than a
    tenth of a line apart up or down: numbers that touch do not read.
    """
    if len(places) < 2:
        return False
    half = 0.5 * char * np.array([len(t) for t in texts], dtype=np.float64)
    dx = np.abs(places[:, None, 0] - places[None, :, 0])
    dy = np.abs(places[:, None, 1] - places[None, :, 1])
    clash = (dx < half[:, None] + half[None, :] + char) & (dy < 1.1 * height)
    np.fill_diagonal(clash, False)
    return bool(clash.any())


def _arc_gaps(
    points: npt.NDArray[np.float64], idx: npt.NDArray[np.int64]
) -> npt.NDArray[np.float64]:
    """Return the lengths along the landmark polygon from each numbered landmark to the next.

    Cyclic: the last gap runs from the last numbered landmark round to landmark 0.
    """
    closed = np.vstack([points, points[:1]])
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(closed, axis=0), axis=1))])
    at = np.append(arc[idx], arc[-1])
    return np.asarray(np.diff(at), dtype=np.float64)


def _readable_step(
    contours: Sequence[npt.NDArray[np.float64]],
    points: npt.NDArray[np.float64],
    *,
    most: int = 12,
    fontsize: float = 6.0,
    panel_inches: float = 3.0,
    widths: float = 2.0,
) -> int:
    """Return the smallest nice label step at which every shape's numbers read apart.

    It starts at :func:`_label_step` (at most ``most`` numbers) and grows until, in every
    panel, no two numbers' boxes clash (:func:`_labels_collide`) and consecutive numbered
    landmarks (round to 0 again) lie at least ``widths`` label widths apart along the landmark
    polygon. A label is ``fontsize`` points a line, 0.6 of it a digit, on a panel about
    ``panel_inches`` across that shows the shape's box widened by 9 % each side (as
    :func:`_landmark_panel` draws it). It stops growing when 4 numbers would be left (0 and
    three more), whatever then still clashes.
    """
    n = points.shape[1]
    start = _label_step(n, most)
    steps = [k for k in _nice_steps() if k >= start] or [start]
    height_in = fontsize / 72.0
    for step in steps:
        idx = _numbered(n, step)
        if len(idx) <= 4:
            return step
        texts = [str(j) for j in idx]
        width = max(len(t) for t in texts)
        clear = True
        for c, p in zip(contours, points):
            lo = np.minimum(c.min(0), p.min(0))
            hi = np.maximum(c.max(0), p.max(0))
            per_inch = 1.18 * float(np.max(hi - lo) or 1.0) / panel_inches
            char = 0.6 * height_in * per_inch
            if np.min(_arc_gaps(p, idx)) < widths * width * char or _labels_collide(
                _label_places(c, p, idx), texts, char, height_in * per_inch
            ):
                clear = False
                break
        if clear:
            return step
    return steps[-1]


def _ordinal(k: int) -> str:
    """Return 1st, 2nd, 3rd, 4th, ..., 11th, 12th, 13th, 20th, 21st, 25th."""
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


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
    y_axis: YAxis = "down",
) -> None:
    """One shape: contour, landmark sequence, landmarks by colour, every ``step``-th numbered.

    Every landmark has its dot; the numbers are those of :func:`_numbered` (0 always). The
    frame is the shape's box widened by 9 % each side, with the y axis pointing ``y_axis``.
    """
    c = np.vstack([contour, contour[:1]])
    p = points
    ax.plot(c[:, 0], c[:, 1], "-", color="0.55", lw=0.9, zorder=1)
    ax.plot(p[:, 0], p[:, 1], "-", color="0.8", lw=0.5, zorder=2)
    ax.scatter(p[:, 0], p[:, 1], c=colours, s=size, zorder=3, linewidths=0)
    ax.scatter(p[:1, 0], p[:1, 1], s=4.5 * size, facecolors="none", edgecolors="k", zorder=4)
    from matplotlib.patheffects import withStroke

    idx = _numbered(len(p), step)
    # The number sits just outside the contour, along the ray from the centroid; a white halo
    # keeps it legible where it falls on dots or lines.
    halo = [withStroke(linewidth=2.0, foreground="white")]
    for j, q in zip(idx, _label_places(contour, p, idx)):
        ax.annotate(
            str(j),
            tuple(q),
            fontsize=fontsize,
            ha="center",
            va="center",
            color="0.1",
            zorder=5,
            path_effects=halo,
        )
    lo, hi = np.minimum(c.min(0), p.min(0)), np.maximum(c.max(0), p.max(0))
    pad = 0.09 * float(np.max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    _set_y_axis(ax, y_axis)


def plot_all_landmarks(
    result: Landmarks | tuple[Sequence[npt.ArrayLike], npt.ArrayLike, Quality | None],
    out_path_pattern: str | Path,
    *,
    per_page: int = 16,
    columns: int = 4,
    names: Sequence[str] | None = None,
    reference: int | None = None,
    cmap: str = "viridis",
    y_axis: YAxis = "down",
) -> list[Path]:
    """Draw every shape with its numbered landmarks, in pages of a grid; mark flagged shapes.

    Each panel shows the shape's contour (grey), the landmark sequence as a thin line, the
    landmarks coloured by index on a non-cyclic colour map (so that the first and the last
    landmark are told apart; a colour bar gives the scale) and the numbers of every k-th
    landmark (every one when there are few; landmark 0 always, with a black ring; the last
    multiple of k left out when it falls just before 0). k is the smallest of 1, 2, 5, 10, 20,
    25, 50, ... at which, on every shape, no two numbers touch and consecutive numbers lie a
    few label widths apart along the landmarks, where they bunch (fingertips) as where they do
    not; the title says "every k-th numbered". Every landmark keeps its dot. A flagged
    shape (:class:`~medialmark.quality.Quality`) has a red frame and its reasons in red in the
    title; the reference has a blue frame. The group's hints
    (:attr:`~medialmark.quality.Quality.advice`) are written in red under the panels of every
    page. Panels are titled with the shape's index (from 0, as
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
    y_axis
        ``"down"`` (image coordinates: masks) or ``"up"`` (outline and TPS files digitised
        with y up).

    Returns
    -------
    The paths written, one per page.
    """
    import matplotlib as mpl

    _check_y_axis(y_axis)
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
    pts = _landmark_sets(pts, contours)
    s_count, l_count = pts.shape[:2]
    if per_page < 1:
        raise ValueError(f"per_page must be at least 1, got {per_page}")
    step = _readable_step(contours, pts)
    colour_map = mpl.colormaps[cmap]
    norm = mpl.colors.Normalize(vmin=0, vmax=max(l_count - 1, 1))
    colours = colour_map(norm(np.arange(l_count)))
    n_flagged = int(np.sum(quality.flagged)) if quality is not None else 0
    advice = quality.advice if quality is not None else []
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
            _landmark_panel(axx, contours[k], pts[k], colours, step, y_axis=y_axis)
            # the index, as in summary.json and the command line's warnings
            head = f"{k}" + (f": {names[k]}" if names is not None else "")
            if k == reference:
                head += " (reference)"
            flagged = quality is not None and bool(quality.flagged[k])
            reasons = quality.reasons(k) if quality is not None else []
            _finish(axx, None, y_axis=y_axis)
            if flagged:
                # Wrapped to the panel (3.3 in: about 55 characters at 7.5 pt).
                why = textwrap.fill("; ".join(reasons), width=55)
                axx.set_title(head + "\n" + why, fontsize=7.5, color="tab:red")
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
            title += f"; every {_ordinal(step)} numbered (0, {step}, {2 * step}, …)"
        fig.suptitle(title, fontsize=11)
        width = 3.3 * cols + 0.9
        height = 3.5 * rows + 0.6
        bottom = 0.0
        if advice:
            # The group's hints (Quality.advice) under the panels, on every page.
            lines = [ln for a in advice for ln in textwrap.wrap(a, width=int(15 * width))]
            fig.text(
                0.5,
                0.01,
                "\n".join(lines),
                ha="center",
                va="bottom",
                fontsize=9,
                color="tab:red",
            )
            bottom = (0.15 + 0.17 * len(lines)) / height
        fig.tight_layout(rect=(0.0, bottom, 1.0 - 1.2 / width, 0.97))
        bar_ax = fig.add_axes((1.0 - 1.0 / width, 0.15, 0.012, 0.7))
        bar = fig.colorbar(mpl.cm.ScalarMappable(norm=norm, cmap=colour_map), cax=bar_ax)
        bar.set_label("landmark index")
        path = _page_path(out_path_pattern, page + 1)
        _save(fig, path)
        plt.close(fig)
        written.append(path)
    return written
