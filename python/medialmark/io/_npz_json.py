"""The ``npz`` and ``json`` landmark formats (one array or document per file)."""

from __future__ import annotations

import contextlib
import io
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from medialmark.io._common import (
    FloatArray,
    PathLike,
    _check_points,
    _decode,
    _err,
    _stack,
    atomic_write,
    package_version,
)

__all__ = ["read_json", "read_npz", "read_reflected", "write_json", "write_npz"]


_JSON_MAX_DEPTH = 64


def _json_too_deep(text: str) -> tuple[int, int] | None:
    """(line, column) where ``text`` first nests deeper than :data:`_JSON_MAX_DEPTH`, or None.

    A linear scan over brackets outside strings, run when the standard parser (which recurses
    once per level) has raised RecursionError, which carries no position.
    """
    depth = 0
    in_string = escaped = False
    line, col0 = 1, 0
    for i, ch in enumerate(text):
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            if depth > _JSON_MAX_DEPTH:
                return line, i - col0 + 1
        elif ch in "]}":
            depth -= 1
        if ch == "\n":
            line, col0 = line + 1, i + 1
    return None


def _check_reflected(reflected: npt.ArrayLike | None, s_count: int) -> npt.NDArray[np.bool_] | None:
    """``reflected`` as (S,) bools, or None when it is None or flags no shape."""
    if reflected is None:
        return None
    flags = np.asarray(reflected, dtype=bool).reshape(-1)
    if flags.shape != (s_count,):
        raise ValueError(f"reflected: expected {s_count} flags, got {flags.shape[0]}")
    return flags if flags.any() else None


def write_npz(
    path: PathLike,
    points: npt.ArrayLike,
    names: Sequence[str] | None = None,
    reflected: npt.ArrayLike | None = None,
) -> None:
    """Write landmarks as ``.npz`` with ``points``, optional ``names`` and ``medialmark_version``.

    Parameters
    ----------
    path : str or PathLike
        Destination file.
    points : array_like, shape (S, L, 2)
        Landmark sets.
    names : sequence of str, optional
        Shape names.
    reflected : array_like of bool, shape (S,), optional
        The shapes matched as mirror images (``Landmarks.reflected``); stored as a
        ``reflected`` array when any is (:func:`read_reflected`).

    """
    arr = _check_points(points, names)
    flags = _check_reflected(reflected, arr.shape[0])
    arrays: dict[str, Any] = {"points": arr, "medialmark_version": np.str_(package_version())}
    if names is not None:
        arrays["names"] = np.asarray(list(names), dtype=np.str_)
    if flags is not None:
        arrays["reflected"] = flags
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    atomic_write(path, buf.getvalue())


def read_npz(path: PathLike) -> tuple[FloatArray, list[str] | None]:
    """Read landmarks from ``.npz`` (no pickles are loaded).

    Parameters
    ----------
    path : str or PathLike
        ``.npz`` file with ``points`` and optionally ``names``.

    Returns
    -------
    points : ndarray, shape (S, L, 2)
        Landmark sets.
    names : list of str or None
        Shape names.

    """
    import zipfile

    p = Path(path)
    member = None
    try:
        # Opened here: np.load leaks its own file handle when the archive is truncated.
        with p.open("rb") as fh, contextlib.ExitStack() as stack:
            data = np.load(fh, allow_pickle=False)
            if not isinstance(data, np.lib.npyio.NpzFile):
                raise _err(p, None, "a single .npy array, not an .npz archive")
            stack.enter_context(data)
            if "points" not in data:
                raise _err(p, None, "no 'points' array")
            member = "points"
            arr = np.asarray(data["points"], dtype=np.float64)
            member = "names"
            names = [str(n) for n in data["names"]] if "names" in data else None
            member = None
            return _check_points(arr, names), names
    except FileNotFoundError:
        raise
    except (OSError, EOFError, ValueError, TypeError, zipfile.BadZipFile) as exc:
        if str(p) in str(exc):
            raise
        where = f"{p}[{member!r}]" if member else str(p)
        raise ValueError(f"{where}: not a readable .npz landmark file ({exc})") from exc


def write_json(
    path: PathLike,
    points: npt.ArrayLike,
    names: Sequence[str] | None = None,
    reflected: npt.ArrayLike | None = None,
) -> None:
    """Write landmarks as JSON (see the module docstring for the layout).

    Parameters
    ----------
    path : str or PathLike
        Destination file.
    points : array_like, shape (S, L, 2)
        Landmark sets.
    names : sequence of str, optional
        Shape names (``null`` when absent).
    reflected : array_like of bool, shape (S,), optional
        The shapes matched as mirror images; when any is, every shape's object has a
        ``"reflected"`` true or false (:func:`read_reflected`).

    """
    arr = _check_points(points, names)
    flags = _check_reflected(reflected, arr.shape[0])
    shapes: list[dict[str, Any]] = []
    for s in range(arr.shape[0]):
        item: dict[str, Any] = {"name": names[s] if names is not None else None}
        if flags is not None:
            item["reflected"] = bool(flags[s])
        item["landmarks"] = [[float(x), float(y)] for x, y in arr[s]]
        shapes.append(item)
    doc = {"medialmark_version": package_version(), "shapes": shapes}
    atomic_write(path, json.dumps(doc, indent=1) + "\n")


def read_json(path: PathLike) -> tuple[FloatArray, list[str] | None]:
    """Read landmarks from JSON written by :func:`write_json`.

    Parameters
    ----------
    path : str or PathLike
        JSON file.

    Returns
    -------
    points : ndarray, shape (S, L, 2)
        Landmark sets.
    names : list of str or None
        Shape names (``None`` when no shape has a name).

    """
    p = Path(path)
    text = _decode(p)
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise _err(p, exc.lineno, f"column {exc.colno}: invalid JSON ({exc.msg})") from None
    except RecursionError:
        line, col = _json_too_deep(text) or (None, 0)
        raise _err(
            p, line, f"column {col}: JSON nested deeper than {_JSON_MAX_DEPTH} levels"
        ) from None
    if not isinstance(doc, dict) or not isinstance(doc.get("shapes"), list):
        raise _err(p, None, "expected an object with a 'shapes' list")
    shapes: list[list[tuple[float, float]]] = []
    raw_names: list[str | None] = []
    for i, item in enumerate(doc["shapes"]):
        if not isinstance(item, dict) or not isinstance(item.get("landmarks"), list):
            raise _err(p, None, f"shapes[{i}]: expected an object with a 'landmarks' list")
        name = item.get("name")
        if name is not None and not isinstance(name, str):
            raise _err(p, None, f"shapes[{i}].name: expected a string or null")
        pts: list[tuple[float, float]] = []
        for j, xy in enumerate(item["landmarks"]):
            ok = isinstance(xy, list) and len(xy) == 2
            ok = ok and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in xy)
            if not ok or not all(math.isfinite(v) for v in xy):
                raise _err(p, None, f"shapes[{i}].landmarks[{j}]: expected [x, y] finite numbers")
            pts.append((float(xy[0]), float(xy[1])))
        shapes.append(pts)
        raw_names.append(name)
    arr = _stack(shapes, p)
    if all(n is None for n in raw_names):
        return arr, None
    return arr, [n if n is not None else str(i) for i, n in enumerate(raw_names)]


def read_reflected(path: PathLike, fmt: str | None = None) -> npt.NDArray[np.bool_] | None:
    """Read which shapes of an ``.npz`` or ``.json`` landmark file are mirror images.

    Written by :func:`write_npz` / :func:`write_json` (and so by ``medialmark landmark
    --reflection``) when some shape was matched as a mirror image; ``medialmark model``
    mirrors those landmark sets back before the model (:func:`medialmark.model.unreflect`).

    Parameters
    ----------
    path : str or PathLike
        An ``.npz`` or ``.json`` landmark file (any other format: None).
    fmt : str, optional
        The format, when the suffix does not say it.

    Returns
    -------
    ndarray of bool, shape (S,), or None
        None when the file flags no shape (or its format cannot hold flags).

    Raises
    ------
    ValueError
        When the file is not a readable landmark file, or its flags are malformed.
    """
    p = Path(path)
    kind = (fmt if fmt is not None else p.suffix).lower().lstrip(".")
    if kind == "npz":
        s_count = read_npz(p)[0].shape[0]
        with p.open("rb") as fh, np.load(fh, allow_pickle=False) as data:
            if "reflected" not in data:
                return None
            flags = np.asarray(data["reflected"])
        if flags.dtype != np.bool_ or flags.shape != (s_count,):
            raise _err(p, None, f"'reflected': expected {s_count} booleans, got {flags.shape}")
        return flags
    if kind == "json":
        s_count = read_json(p)[0].shape[0]
        doc = json.loads(_decode(p))
        raw = [item.get("reflected", False) for item in doc["shapes"]]
        for i, v in enumerate(raw):
            if not isinstance(v, bool):
                raise _err(p, None, f"shapes[{i}].reflected: expected true or false")
        flags = np.asarray(raw, dtype=bool).reshape(s_count)
        return flags if flags.any() else None
    return None
