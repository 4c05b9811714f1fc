"""The ``csv`` landmark format: long format, one row per landmark."""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from pathlib import Path

import numpy.typing as npt

from medialmark.io._common import (
    FloatArray,
    PathLike,
    _check_points,
    _decode,
    _err,
    _num,
    _parse_float,
    _stack,
    atomic_write,
)

__all__ = ["read_csv", "write_csv"]


_CSV_HEADER = ["shape", "landmark", "x", "y"]


def write_csv(path: PathLike, points: npt.ArrayLike, names: Sequence[str] | None = None) -> None:
    """Write landmarks as long-format CSV (``shape,landmark,x,y``; RFC 4180 quoting).

    Parameters
    ----------
    path : str or PathLike
        Destination file.
    points : array_like, shape (S, L, 2)
        Landmark sets.
    names : sequence of str, optional
        Shape names; without them the ``shape`` column holds the 0-based shape index.

    """
    arr = _check_points(points, names)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(_CSV_HEADER)
    for s in range(arr.shape[0]):
        label = names[s] if names is not None else str(s)
        for j in range(arr.shape[1]):
            w.writerow([label, j, _num(arr[s, j, 0]), _num(arr[s, j, 1])])
    atomic_write(path, buf.getvalue())


def read_csv(path: PathLike) -> tuple[FloatArray, list[str] | None]:
    """Read long-format CSV written by :func:`write_csv`.

    Shapes appear in order of first occurrence; rows of a shape may come in any order but its
    landmark indices must be exactly ``0..L-1``. If every ``shape`` value equals its position
    (``"0"``, ``"1"``, ...) the file is taken to have no names and ``None`` is returned.

    Parameters
    ----------
    path : str or PathLike
        CSV file.

    Returns
    -------
    points : ndarray, shape (S, L, 2)
        Landmark sets.
    names : list of str or None
        Shape names.

    Raises
    ------
    ValueError
        On a missing header, a malformed row, or inconsistent landmark indices (the message names
        the file and line).

    """
    p = Path(path)
    reader = csv.reader(io.StringIO(_decode(p), newline=""))
    try:
        rows = list(reader)
    except csv.Error as exc:
        raise _err(p, reader.line_num, f"malformed CSV ({exc})") from None
    if not rows or [c.strip().lower() for c in rows[0]] != _CSV_HEADER:
        raise _err(p, 1, f"expected the header {','.join(_CSV_HEADER)}")
    order: list[str] = []
    data: dict[str, dict[int, tuple[float, float]]] = {}
    for lineno, row in enumerate(rows[1:], start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != 4:
            raise _err(p, lineno, f"expected 4 fields, got {len(row)}")
        label = row[0]
        try:
            lm = int(row[1])
        except ValueError:
            raise _err(p, lineno, f"landmark index must be an integer, got {row[1]!r}") from None
        xy = (_parse_float(row[2], p, lineno), _parse_float(row[3], p, lineno))
        if label not in data:
            data[label] = {}
            order.append(label)
        if lm in data[label]:
            raise _err(p, lineno, f"duplicate landmark {lm} of shape {label!r}")
        data[label][lm] = xy
    shapes: list[list[tuple[float, float]]] = []
    for label in order:
        lms = data[label]
        if sorted(lms) != list(range(len(lms))):
            raise _err(p, None, f"shape {label!r}: landmark indices are not 0..{len(lms) - 1}")
        shapes.append([lms[j] for j in range(len(lms))])
    arr = _stack(shapes, p)
    names = None if order == [str(i) for i in range(len(order))] else order
    return arr, names
