"""Reading and writing 2-D landmark sets.

A landmark set is an ``(S, L, 2)`` float array (``S`` shapes, ``L`` corresponding landmarks,
``(x, y)`` coordinates) with optional shape names (``S`` strings, e.g. image file names).

Formats (chosen by the file suffix, or ``fmt=``):

``csv``
    Long format, one row per landmark, header ``shape,landmark,x,y``; ``shape`` is the name or,
    without names, the 0-based shape index; ``landmark`` is the 0-based landmark index.
``npz``
    NumPy archive with ``points`` ``(S, L, 2)``, optionally ``names`` (a unicode array),
    ``reflected`` (``S`` booleans) and ``medialmark_version``.
``json``
    ``{"medialmark_version": ..., "shapes": [{"name": ..., "landmarks": [[x, y], ...]}, ...]}``;
    ``name`` is ``null`` when there are no names; each shape also has ``"reflected"`` when some
    shape is flagged.

Only these two formats keep which shapes were matched as mirror images (``Landmarks.reflected``,
:func:`read_reflected`): the others hold coordinates only.
``tps``
    F. J. Rohlf's tpsDig format (Rohlf 2015, "The tps series of software", Hystrix 26(1): 9-12;
    read by geomorph ``readland.tps``, MorphoJ, Momocs ``import_tps``). See :func:`read_tps`.
``pts``
    The ISBE / Tim Cootes ``.pts`` format (AAM/ASM tools, menpo, the ibug 300-W annotations), one
    file per shape. See :func:`read_pts`.

Coordinates are written with ``repr(float)`` (the shortest string that round-trips exactly), so
every format reproduces the array bit for bit. Every writer is atomic (:func:`atomic_write`).

One module per format family (``_csv``, ``_npz_json``, ``_tps``, ``_pts``) and ``_common`` for what
they share; every name is importable from here.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy.typing as npt

from medialmark.io._common import FloatArray, PathLike, atomic_write, package_version
from medialmark.io._csv import read_csv, write_csv
from medialmark.io._npz_json import read_json, read_npz, read_reflected, write_json, write_npz
from medialmark.io._pts import read_pts, write_pts
from medialmark.io._tps import read_tps, write_tps

if TYPE_CHECKING:
    from collections.abc import Sequence

    from medialmark._api import Landmarks

__all__ = [
    "FORMATS",
    "atomic_write",
    "package_version",
    "read_csv",
    "read_json",
    "read_landmarks",
    "read_npz",
    "read_pts",
    "read_reflected",
    "read_tps",
    "write_csv",
    "write_json",
    "write_landmarks",
    "write_npz",
    "write_pts",
    "write_tps",
]

FORMATS = ("csv", "npz", "json", "tps", "pts")


def _infer_format(p: Path, fmt: str | None) -> str:
    if fmt is not None:
        f = fmt.lower().lstrip(".")
        if f not in FORMATS:
            raise ValueError(f"fmt: expected one of {', '.join(FORMATS)}, got {fmt!r}")
        return f
    if p.is_dir():
        return "pts"
    suffix = p.suffix.lower().lstrip(".")
    if suffix in FORMATS:
        return suffix
    raise ValueError(f"{p}: cannot infer the landmark format from the suffix; pass fmt=")


def write_landmarks(
    path: PathLike,
    points: npt.ArrayLike | Landmarks,
    names: Sequence[str] | None = None,
    fmt: str | None = None,
    reflected: npt.ArrayLike | None = None,
) -> None:
    """Write landmark sets, choosing the format from ``fmt`` or the suffix of ``path``.

    Parameters
    ----------
    path : str or PathLike
        Destination file, or a directory for ``pts`` (an existing directory implies ``pts``).
    points : array_like, shape (S, L, 2), or Landmarks
        Landmark sets, or the result of :func:`medialmark.landmark` (its ``points``, its
        ``sources`` as the names unless ``names`` is given, and its ``reflected`` unless
        ``reflected`` is given).
    names : sequence of str, optional
        Shape names.
    fmt : {"csv", "npz", "json", "tps", "pts"}, optional
        Format; by default the suffix of ``path``.
    reflected : array_like of bool, shape (S,), optional
        The shapes matched as mirror images, kept by ``npz`` and ``json`` (ignored by the
        other formats, which hold coordinates only).

    """
    from medialmark._api import Landmarks
    from medialmark.quality import per_shape

    if isinstance(points, Landmarks):
        if names is None:
            names = list(points.sources)
        if reflected is None:
            reflected = per_shape(points, "reflected")
        points = points.points
    p = Path(path)
    f = _infer_format(p, fmt)
    if f in ("npz", "json"):
        (write_npz if f == "npz" else write_json)(p, points, names, reflected)
        return
    writers = {"csv": write_csv, "tps": write_tps, "pts": write_pts}
    writers[f](p, points, names)


def read_landmarks(path: PathLike, fmt: str | None = None) -> tuple[FloatArray, list[str] | None]:
    """Read landmark sets, choosing the format from ``fmt`` or the suffix (a directory = ``pts``).

    Parameters
    ----------
    path : str or PathLike
        A file, or a directory of ``.pts`` files.
    fmt : {"csv", "npz", "json", "tps", "pts"}, optional
        Format; by default the suffix of ``path``.

    Returns
    -------
    points : ndarray, shape (S, L, 2)
        Landmark sets.
    names : list of str or None
        Shape names, when the file has them.

    Raises
    ------
    ValueError
        On malformed content (the message names the file and, where known, the line).

    """
    p = Path(path)
    readers = {
        "csv": read_csv,
        "npz": read_npz,
        "json": read_json,
        "tps": read_tps,
        "pts": read_pts,
    }
    return readers[_infer_format(p, fmt)](p)
