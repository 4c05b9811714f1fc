"""A correspondence between two shapes, side by side."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from medialmark._core import Correspondence, Shape

from ._common import YAxis, _check_y_axis, _finish, _new_axes, _save


def _arc(start: int, end: int, n: int) -> npt.NDArray[np.int64]:
    """Contour indices from ``start`` to ``end`` inclusive, forward cyclically.

    The whole loop when they are equal.
    """
    length = (end - start) % n or n
    return (start + np.arange(length + 1)) % n


def _side_by_side(
    a: npt.NDArray[np.float64], b: npt.NDArray[np.float64], gap: float
) -> npt.NDArray[np.float64]:
    """Return the shift that puts the points ``b`` to the right of the points ``a``.

    ``b``'s bounding box starts ``gap`` times the larger box's larger side to the right of
    ``a``'s, vertically centred on it.
    """
    lo_a, hi_a = a.min(axis=0), a.max(axis=0)
    lo_b, hi_b = b.min(axis=0), b.max(axis=0)
    size = float(max(np.max(hi_a - lo_a), np.max(hi_b - lo_b))) or 1.0
    return np.array(
        [
            hi_a[0] + gap * size - lo_b[0],
            0.5 * (lo_a[1] + hi_a[1]) - 0.5 * (lo_b[1] + hi_b[1]),
        ]
    )


def _into_a_frame(
    points: npt.NDArray[np.float64],
    centre: npt.NDArray[np.float64],
    rotation: float,
    reflected: bool,
    scale: float = 1.0,
) -> npt.NDArray[np.float64]:
    """Return ``b``'s points as the match saw them: in ``a``'s frame, about ``centre``.

    Mirrored first (x -> -x) when ``reflected``, then turned by ``rotation`` radians
    (counter-clockwise in x, y: ``Correspondence.rotation``) and scaled by ``scale``, all about
    ``centre``, so that the points stay where the shape was.
    """
    q = points - centre
    if reflected:
        q = q * np.array([-1.0, 1.0])
    c, s = np.cos(rotation), np.sin(rotation)
    return np.asarray(scale * (q @ np.array([[c, s], [-s, c]])) + centre, dtype=np.float64)


def _pose_note(rotation: float, reflected: bool, scale: float = 1.0) -> str:
    """Say what :func:`plot_match` did to ``b``, for the figure ("b turned by −101.5° ...")."""
    deg = float(np.degrees(rotation))
    angle = f"{deg:+.1f}".replace("-", "\u2212").lstrip("+")
    turn = f"turned by {angle}°" if round(deg, 1) != 0.0 else ""
    size = f"scaled ×{scale:.2g}" if abs(scale - 1.0) > 0.05 else ""
    how = ", ".join(w for w in ("mirrored" if reflected else "", turn, size) if w)
    return f"b (right) {how} about its centroid into a's frame, as matched" if how else ""


def plot_match(
    m: Correspondence,
    a: Shape,
    b: Shape,
    *,
    ax: Axes | None = None,
    save: str | Path | None = None,
    title: str | None = None,
    gap: float = 0.3,
    turn: bool = True,
    y_axis: YAxis = "down",
) -> Figure:
    """Draw a correspondence: ``a`` on the left, ``b`` to its right at ``a``'s size.

    ``b`` is drawn in ``a``'s frame (``turn``): mirrored when ``m.reflected``, then turned by
    ``m.rotation`` and scaled to ``a``'s area about its centroid, as the match compared them
    (it is invariant to scale too), so that the pair lines run
    side by side rather than across each other for shapes in different poses; a second title
    line says so ("b (right) turned by −101.5° ..."). It is then moved (whatever the two shapes'
    sizes and positions) so that its bounding box starts a gap to the right of ``a``'s, the two
    boxes centred on one horizontal line: the shapes never overlap.

    Corresponding contour segments (``m.segments``) have the same colour on both shapes; for the
    baselines (no segments) both contours are drawn in one colour. Thin grey lines join the
    matched samples, anchors are black squares and medial-axis endings red dots; the shapes'
    insides are light grey.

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
        Horizontal gap between the two bounding boxes, as a fraction of the larger shape's
        larger side (so that two tall, thin shapes are kept apart too).
    turn
        Draw ``b`` in ``a``'s frame (see above); False draws it in its input pose.
    y_axis
        ``"down"`` (image coordinates: masks) or ``"up"`` (outline and TPS files digitised
        with y up). Only the drawing turns over: ``b`` is turned by ``m.rotation`` either way.

    Returns
    -------
    The figure drawn into.
    """
    from matplotlib.collections import LineCollection

    _check_y_axis(y_axis)
    ax = _new_axes(ax, size=(9.0, 4.5))
    ca = np.asarray(a.contour, dtype=np.float64)
    cb = np.asarray(b.contour, dtype=np.float64)
    pa = np.asarray(m.points_a, dtype=np.float64).reshape(-1, 2)
    pb = np.asarray(m.points_b, dtype=np.float64).reshape(-1, 2)
    ea = np.asarray(m.endings_a, dtype=np.float64).reshape(-1, 2)
    eb = np.asarray(m.endings_b, dtype=np.float64).reshape(-1, 2)
    # The match is scale invariant too: b is drawn at a's size (the square root of their areas'
    # ratio), so a small b is not a blob beside a large a.
    scale = float(np.sqrt(a.area / b.area)) if turn and b.area > 0.0 else 1.0
    note = _pose_note(float(m.rotation), bool(m.reflected), scale) if turn else ""
    if note:
        centre = cb.mean(axis=0)
        cb, pb, eb = (
            _into_a_frame(x, centre, float(m.rotation), bool(m.reflected), scale)
            for x in (cb, pb, eb)
        )
    shift = _side_by_side(np.vstack([ca, pa, ea]), np.vstack([cb, pb, eb]), gap)
    cb, pb, eb = cb + shift, pb + shift, eb + shift
    sa = np.asarray(m.samples_a, dtype=np.int64)
    sb = np.asarray(m.samples_b, dtype=np.int64)
    segs = np.asarray(m.segments, dtype=np.int64).reshape(-1, 2, 2)
    # Light silhouettes: the two shapes read as two, however dense the match lines between them.
    for c in (ca, cb):
        ax.fill(c[:, 0], c[:, 1], color="0.92", lw=0, zorder=0)
    if len(segs) == 0:
        for c in (ca, cb):
            closed = np.vstack([c, c[:1]])
            ax.plot(closed[:, 0], closed[:, 1], "-", color="tab:blue", lw=1.6, zorder=1)
    else:
        import matplotlib as mpl

        cmap = mpl.colormaps["tab10" if len(segs) <= 10 else "tab20"]
        # A mirrored b's segments run forward on its mirror image: backwards on b's contour.
        back = bool(m.reflected)
        for k, seg in enumerate(segs):
            colour = cmap(k % cmap.N)
            for c, samples, (s0, s1), rev in ((ca, sa, seg[0], False), (cb, sb, seg[1], back)):
                i0, i1 = int(samples[s0]), int(samples[s1])
                idx = _arc(i1, i0, len(c)) if rev else _arc(i0, i1, len(c))
                ax.plot(c[idx, 0], c[idx, 1], "-", color=colour, lw=2.0, zorder=1)
    if len(pa):
        lines = np.stack([pa, pb], axis=1)
        ax.add_collection(LineCollection(list(lines), colors="0.6", linewidths=0.5, zorder=2))
        ax.plot(pa[:, 0], pa[:, 1], ".", ms=3, color="0.25", zorder=3)
        ax.plot(pb[:, 0], pb[:, 1], ".", ms=3, color="0.25", zorder=3)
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
    _finish(ax, f"{title}\n{note}" if note else title, y_axis=y_axis)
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
