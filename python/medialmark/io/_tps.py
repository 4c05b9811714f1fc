"""F. J. Rohlf's tpsDig ``tps`` landmark format."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from medialmark.io._common import (
    FloatArray,
    PathLike,
    _check_points,
    _err,
    _num,
    _parse_float,
    _read_text,
    atomic_write,
)

__all__ = ["read_tps", "write_tps"]


def write_tps(path: PathLike, points: npt.ArrayLike, names: Sequence[str] | None = None) -> None:
    """Write landmarks in Rohlf's TPS format.

    Per specimen: ``LM=<L>``, ``L`` lines ``x y``, then ``IMAGE=<name>`` (when names are given)
    and ``ID=<index>``. Coordinates are written **as given**: medialmark uses image coordinates
    (origin top-left, y down), whereas tpsDig stores y up from the bottom-left corner of the
    image, so a file written from image coordinates appears vertically mirrored in tpsDig. Flip
    (``y -> image_height - y``) yourself before writing if that matters; nothing is flipped here.

    Parameters
    ----------
    path : str or PathLike
        Destination file.
    points : array_like, shape (S, L, 2)
        Landmark sets.
    names : sequence of str, optional
        Image names for the ``IMAGE=`` lines (must not contain line breaks).

    """
    arr = _check_points(points, names)
    lines: list[str] = []
    for s in range(arr.shape[0]):
        lines.append(f"LM={arr.shape[1]}")
        lines.extend(f"{_num(x)} {_num(y)}" for x, y in arr[s])
        if names is not None:
            if "\n" in names[s] or "\r" in names[s]:
                raise ValueError(f"names[{s}]: a TPS IMAGE= name cannot contain line breaks")
            lines.append(f"IMAGE={names[s]}")
        lines.append(f"ID={s}")
    atomic_write(path, "\n".join(lines) + "\n")


def _tps_key(line: str) -> tuple[str, str] | None:
    if "=" not in line:
        return None
    key, _, value = line.partition("=")
    key = key.strip().upper()
    if not key or not key.replace("_", "").isalnum() or key[0].isdigit():
        return None
    return key, value.strip()


def _tps_count(value: str, key: str, path: Path, line: int) -> int:
    try:
        n = int(value)
    except ValueError:
        raise _err(path, line, f"{key}= needs a non-negative integer, got {value!r}") from None
    if n < 0:
        raise _err(path, line, f"{key}= needs a non-negative integer, got {value!r}")
    return n


def read_tps(path: PathLike, *, apply_scale: bool = False) -> tuple[FloatArray, list[str] | None]:
    """Read a TPS file (Rohlf's tpsDig format, 2-D landmarks).

    Accepted: ``LM=<n>`` followed by ``n`` lines ``x y``; the per-specimen keys ``IMAGE=``,
    ``ID=``, ``SCALE=``, ``COMMENT=`` and any other ``KEY=value`` line; ``CURVES=<k>`` and
    ``OUTLINES=<k>`` blocks (each of ``k`` curves is ``POINTS=<p>`` and ``p`` coordinate lines)
    are **skipped** (they are semilandmarks / outlines, not landmarks); keys are case-insensitive;
    LF/CRLF/CR line endings, blank lines, and ``#`` comment lines are ignored. ``LM3=`` (3-D) is
    rejected with a ``ValueError``. Coordinates are returned as stored (tpsDig's y axis points
    up from the image's bottom-left corner; nothing is flipped).

    Parameters
    ----------
    path : str or PathLike
        TPS file.
    apply_scale : bool, default False
        Multiply each specimen's coordinates by its ``SCALE=`` (as geomorph does); requires every
        specimen to have one.

    Returns
    -------
    points : ndarray, shape (S, L, 2)
        Landmark sets (all specimens must have the same ``L``).
    names : list of str or None
        The ``IMAGE=`` values if every specimen has one, else the ``ID=`` values if every
        specimen has one, else ``None``.

    Raises
    ------
    ValueError
        On malformed content; the message names the file and line.

    """
    p = Path(path)
    lines = _read_text(p)
    specimens: list[dict[str, Any]] = []
    i = 0

    def coords(count: int, key: str, key_line: int) -> list[tuple[float, float]]:
        nonlocal i
        out: list[tuple[float, float]] = []
        while len(out) < count:
            if i >= len(lines):
                raise _err(p, key_line, f"{key}={count} but the file ends after {len(out)} points")
            text = lines[i].strip()
            i += 1
            if not text or text.startswith("#"):
                continue
            parts = text.replace(",", " ").split()
            if _tps_key(text) is not None or len(parts) != 2:
                raise _err(
                    p, i, f"expected 'x y' (point {len(out) + 1} of {key}={count}), got {text!r}"
                )
            out.append((_parse_float(parts[0], p, i), _parse_float(parts[1], p, i)))
        return out

    while i < len(lines):
        text = lines[i].strip()
        i += 1
        lineno = i
        if not text or text.startswith("#"):
            continue
        kv = _tps_key(text)
        if kv is None:
            raise _err(p, lineno, f"expected a KEY=value line, got {text!r}")
        key, value = kv
        if key == "LM":
            n = _tps_count(value, key, p, lineno)
            specimens.append({"points": coords(n, key, lineno), "line": lineno})
        elif key == "LM3":
            raise _err(p, lineno, "LM3= (3-D landmarks) is not supported; only 2-D LM=")
        elif key in ("CURVES", "OUTLINES"):
            if not specimens:
                raise _err(p, lineno, f"{key}= before any LM= line")
            for _ in range(_tps_count(value, key, p, lineno)):
                while i < len(lines) and (not lines[i].strip() or lines[i].strip()[0] == "#"):
                    i += 1
                if i >= len(lines):
                    raise _err(p, lineno, f"{key}= block ends before all POINTS= blocks")
                inner = _tps_key(lines[i].strip())
                i += 1
                if inner is None or inner[0] != "POINTS":
                    raise _err(p, i, f"expected POINTS=<n> inside {key}=, got {lines[i - 1]!r}")
                coords(_tps_count(inner[1], "POINTS", p, i), "POINTS", i)
        else:
            if not specimens:
                raise _err(p, lineno, f"{key}= before any LM= line")
            if key in ("IMAGE", "ID", "SCALE"):
                specimens[-1][key] = value
    if not specimens:
        raise _err(p, None, "no LM= specimens found")
    shapes = [sp["points"] for sp in specimens]
    n0 = len(shapes[0])
    for sp in specimens:
        if len(sp["points"]) != n0:
            raise _err(p, sp["line"], f"LM={len(sp['points'])} but the first specimen has {n0}")
    arr = np.asarray(shapes, dtype=np.float64).reshape(len(shapes), n0, 2)
    if apply_scale:
        scales = []
        for sp in specimens:
            if "SCALE" not in sp:
                raise _err(p, sp["line"], "apply_scale=True but this specimen has no SCALE=")
            scales.append(_parse_float(sp["SCALE"], p, sp["line"]))
        arr = arr * np.asarray(scales)[:, None, None]
    for key in ("IMAGE", "ID"):
        if all(key in sp for sp in specimens):
            return arr, [str(sp[key]) for sp in specimens]
    return arr, None
