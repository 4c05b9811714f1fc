"""The ISBE / Tim Cootes ``.pts`` landmark format, one file per shape."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy.typing as npt

from medialmark.io._common import (
    FloatArray,
    PathLike,
    _check_points,
    _err,
    _num,
    _parse_float,
    _read_text,
    _stack,
    atomic_write,
)

__all__ = ["read_pts", "write_pts"]


def _pts_text(shape: FloatArray) -> str:
    body = "\n".join(f"{_num(x)} {_num(y)}" for x, y in shape)
    return f"version: 1\nn_points: {shape.shape[0]}\n{{\n{body}\n}}\n"


def _pts_stem(name: str) -> str:
    stem = Path(name).stem if Path(name).suffix else name
    if not stem or stem in (".", "..") or any(c in stem for c in '/\\:*?"<>|\n\r\0'):
        raise ValueError(f"cannot make a .pts file name from shape name {name!r}")
    return stem


def write_pts(path: PathLike, points: npt.ArrayLike, names: Sequence[str] | None = None) -> None:
    """Write landmarks in the ISBE/Cootes ``.pts`` format.

    Each file is ``version: 1``, ``n_points: N``, ``{``, ``N`` lines ``x y``, ``}``. If ``path``
    ends in ``.pts`` a single shape is written to that file; otherwise ``path`` is a directory
    (created if needed) receiving one file per shape, named after the shape name without its
    suffix (``img01.png`` -> ``img01.pts``) or ``shape_0000.pts``... without names. Each file is
    written atomically; the directory as a whole is not.

    Coordinates are written as given (x, then y). Note that menpo's importer swaps them to
    ``(y, x)`` and subtracts 1 (it assumes 1-based pixel coordinates, as in the ibug annotations);
    the file itself holds ``x y``.

    Parameters
    ----------
    path : str or PathLike
        A ``.pts`` file (for one shape) or a directory.
    points : array_like, shape (S, L, 2)
        Landmark sets.
    names : sequence of str, optional
        Shape names, used for the file names.

    """
    arr = _check_points(points, names)
    p = Path(path)
    if p.suffix.lower() == ".pts" and not p.is_dir():
        if arr.shape[0] != 1:
            raise ValueError(f"{p}: a single .pts file holds one shape, got {arr.shape[0]}")
        atomic_write(p, _pts_text(arr[0]))
        return
    stems = (
        [_pts_stem(n) for n in names]
        if names is not None
        else [f"shape_{i:04d}" for i in range(arr.shape[0])]
    )
    if len(set(stems)) != len(stems):
        raise ValueError("shape names give duplicate .pts file names")
    p.mkdir(parents=True, exist_ok=True)
    for stem, shape in zip(stems, arr):
        atomic_write(p / f"{stem}.pts", _pts_text(shape))


def _read_pts_file(p: Path) -> list[tuple[float, float]]:
    lines = _read_text(p)
    n_points: int | None = None
    i = 0
    while i < len(lines):
        text = lines[i].strip()
        i += 1
        if not text or text.startswith("#"):
            continue
        if text.startswith("{"):
            break
        key, sep, value = text.partition(":")
        if not sep:
            raise _err(p, i, f"expected 'key: value' or '{{', got {text!r}")
        if key.strip().lower() == "n_points":
            try:
                n_points = int(value.strip())
            except ValueError:
                raise _err(p, i, f"n_points must be an integer, got {value.strip()!r}") from None
    else:
        raise _err(p, None, "no '{' opening the point list")
    if n_points is None:
        raise _err(p, None, "no n_points: header")
    pts: list[tuple[float, float]] = []
    while True:
        if i >= len(lines):
            raise _err(p, None, "no '}' closing the point list")
        text = lines[i].strip()
        i += 1
        if not text:
            continue
        if text.startswith("}"):
            break
        parts = text.split()
        if len(parts) != 2:
            raise _err(p, i, f"expected 'x y', got {text!r}")
        pts.append((_parse_float(parts[0], p, i), _parse_float(parts[1], p, i)))
    if len(pts) != n_points:
        raise _err(p, None, f"n_points: {n_points} but {len(pts)} points listed")
    return pts


def read_pts(path: PathLike) -> tuple[FloatArray, list[str] | None]:
    """Read ``.pts`` landmarks: one file, or every ``*.pts`` file of a directory.

    The reader tolerates any whitespace, CRLF line endings, extra ``key: value`` header lines and
    blank lines; ``n_points`` must match the listed points. Values are returned as stored (no
    axis swap, no 1-based offset; see :func:`write_pts`).

    Parameters
    ----------
    path : str or PathLike
        A ``.pts`` file or a directory of them (read in sorted file-name order).

    Returns
    -------
    points : ndarray, shape (S, L, 2)
        Landmark sets.
    names : list of str
        File stems.

    """
    p = Path(path)
    files = sorted(p.glob("*.pts")) if p.is_dir() else [p]
    if not files:
        raise _err(p, None, "directory has no .pts files")
    shapes = [_read_pts_file(f) for f in files]
    return _stack(shapes, p), [f.stem for f in files]
