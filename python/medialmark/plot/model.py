"""The shape model: modes of variation at ±k sd, and the measure curves.

Compactness, generalisation and specificity against the number of modes, with error bars.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from medialmark.model import ShapeModel

from ._common import YAxis, _check_y_axis, _finish, _pyplot, _save


def plot_modes(
    model: ShapeModel,
    *,
    n_modes: int = 3,
    sigmas: Sequence[float] = (-2, 0, 2),
    save: str | Path | None = None,
    title: str | None = None,
    y_axis: YAxis = "down",
) -> Figure:
    """Draw the main modes of variation: rows = modes, columns = multiples of the mode's sd.

    Each panel is ``model.mode_shapes(mode, sigmas)[column]`` as a closed polyline, with the mean
    shape in light grey behind it (Xie & Heng, Fig. 4/5); each title gives the mode's share of
    the model's variance. The heading names the model (``title``) and its size.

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
    title
        What the model is, e.g. the method whose landmarks it was fitted to; it starts the
        heading ("medialmark (medial): modes of 20 shapes x 326 landmarks").
    y_axis
        ``"down"`` (a model of landmarks in image coordinates: masks, ``.pts`` files) or
        ``"up"`` (of outline and TPS files digitised with y up). The Procrustes frame keeps the
        inputs' handedness, so their y direction holds for the model too.

    Returns
    -------
    The figure.
    """
    import textwrap

    _check_y_axis(y_axis)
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
            axx.set_ylim(lo[1] - pad, hi[1] + pad)  # same frame in every panel
            share = f" ({pct[r]:.0f} %)" if pct is not None else ""
            head = f"mode {r + 1}{share}, {s:+g} sd" if s else f"mode {r + 1}{share}, mean"
            _finish(axx, head, y_axis=y_axis)
    what = f"modes of {model.n_shapes} shapes x {model.n_landmarks} landmarks"
    head = textwrap.fill(f"{title}: {what}" if title else what, width=int(11 * 2.2 * len(sig)))
    fig.suptitle(
        head + "\ngrey: mean shape; blue: mean + k sd along the mode (% of the total variance)",
        fontsize=9,
    )
    fig.tight_layout()
    _save(fig, save)
    return fig  # type: ignore[no-any-return]


def _measure_lines(ax: Axes, curves: Mapping[str, Mapping[str, tuple[Any, Any]]], key: str) -> None:
    """Draw the measure ``key`` of every model against M, one line each, se as error bars.

    ``curves`` is ``{model: {measure: (values, se)}}``; a model without ``key`` is skipped. The
    panels of :func:`plot_measures` and of the report's curves. M is a count: the x ticks are
    whole numbers.

    Every curve of a model stops at the model's number of modes, the length of its compactness
    curve (``C(M)`` is a sum over the model's modes, so it has one value per mode): a model of 4
    landmarks has 4 modes, and a generalisation computed to M = 10 would otherwise draw its
    exact reconstruction (G = 0) out to 10, as if the model generalised perfectly. Values that
    are not finite (NaN: not measured) are not drawn either.
    """
    from matplotlib.ticker import MaxNLocator

    for label, measures in curves.items():
        if key not in measures:
            continue
        val, se = _measure_points(measures, key)
        modes = np.arange(1, len(val) + 1)
        keep = np.isfinite(val)
        if not keep.any():
            continue
        ax.errorbar(
            modes[keep],
            val[keep],
            yerr=np.where(np.isfinite(se), se, 0.0)[keep],
            marker="o",
            ms=3,
            capsize=2,
            lw=1.2,
            label=label,
        )
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))


def _measure_points(
    measures: Mapping[str, tuple[Any, Any]], key: str
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """One measure's values and se, cut at the model's number of modes (its compactness')."""
    val, se = (np.asarray(x, dtype=np.float64).ravel() for x in measures[key])
    n = len(val)
    if "compactness" in measures:
        n = min(n, len(np.asarray(measures["compactness"][0]).ravel()))
    return val[:n], se[:n]


def _compactness_label(per_landmark: bool) -> str:
    """Return the compactness axis label, in mathtext: the sum of the first M mode variances."""
    total = r"\Sigma_{m \leq M}\,\lambda_m"
    if per_landmark:
        return rf"$C(M)\,/\,L = {total}\,/\,L$" + "\n[unit²]"
    return rf"$C(M) = {total}$" + "\n[unit²]"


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
        missing measure is skipped for that method. Every curve of a method stops where its
        compactness does (at its model's number of modes); NaN values are not drawn.
    save
        Write the figure to this path (PNG or SVG by suffix).
    per_landmark
        The compactness values are ``C(M) / L`` (say so on the axis).
    unit
        The length unit of the shapes, for the axis labels.

    Returns
    -------
    The figure (three panels sharing the x axis, whole numbers of modes): each titled with
    "lower is better", error bars one standard error, the y axes labelled with the quantity
    and its unit; one legend for the three, under the panels, so that it covers no data.
    """
    plt = _pyplot()
    names = (
        ("compactness", "Compactness (lower is better)", _compactness_label(per_landmark)),
        (
            "generalization",
            "Generalisation (lower is better)",
            "$G(M)$: leave-one-out error\n[unit]",
        ),
        (
            "specificity",
            "Specificity (lower is better)",
            "$Sp(M)$: sample to nearest shape\n[unit]",
        ),
    )
    # Space under the panels, in inches: the legend's rows, then the footer line.
    legend_rows = -(-len(results) // 4) if results else 0
    below = 0.3 + 0.25 * legend_rows
    width, height = 12.0, 3.9 + below
    fig, axes = plt.subplots(1, 3, figsize=(width, height), sharex=True)
    for axx, (key, label, ylabel) in zip(axes, names):
        _measure_lines(axx, results, key)
        axx.set_xlabel("number of modes M")
        axx.set_ylabel(ylabel, fontsize=8)
        axx.set_title(label, fontsize=10)
        axx.grid(alpha=0.3)
    entries: dict[str, Any] = {}
    for axx in axes:
        for handle, text in zip(*axx.get_legend_handles_labels()):
            entries.setdefault(text, handle)
    if entries:
        fig.legend(
            list(entries.values()),
            list(entries),
            loc="lower center",
            bbox_to_anchor=(0.5, 0.3 / height),
            ncol=min(4, len(entries)),
            fontsize=8,
            frameon=False,
        )
    fig.text(
        0.5,
        0.06 / height,
        f"unit: {unit}; error bars: one standard error",
        ha="center",
        va="bottom",
        fontsize=8,
    )
    fig.tight_layout(rect=(0.0, below / height, 1.0, 1.0))
    _save(fig, save)
    return fig  # type: ignore[no-any-return]
