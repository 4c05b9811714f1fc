"""Helpers shared by the figures: the pyplot import with its install hint, axes, saving."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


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


#: Which way the y axis of a figure in data coordinates points: ``"down"`` as image rows do
#: (masks, ``.pts`` files), ``"up"`` as in a plot of x, y (outline files, TPS files).
YAxis = Literal["down", "up"]
Y_AXES: tuple[YAxis, ...] = ("down", "up")


def _check_y_axis(y_axis: str) -> YAxis:
    """Return ``y_axis`` if it is ``"down"`` or ``"up"``; a ValueError before anything is drawn."""
    if y_axis not in Y_AXES:
        raise ValueError(f"y_axis: expected 'down' or 'up', got {y_axis!r}")
    return y_axis


def _set_y_axis(ax: Axes, y_axis: str) -> None:
    """Point the y axis of ``ax`` down or up (the one place that does).

    Callers set increasing limits (or none); this turns them the right way up.
    """
    ax.yaxis.set_inverted(_check_y_axis(y_axis) == "down")


def _finish(ax: Axes, title: str | None, *, y_axis: str) -> None:
    ax.set_aspect("equal")
    _set_y_axis(ax, y_axis)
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
