"""Reading and writing 2-D landmark sets.

A landmark set is an ``(S, L, 2)`` float array (``S`` shapes, ``L`` corresponding landmarks,
``(x, y)`` coordinates) with optional shape names (``S`` strings, e.g. image file names).

Formats (chosen by the file suffix, or ``fmt=``):

``csv``
    Long format, one row per landmark, header ``shape,landmark,x,y``; ``shape`` is the name or,
    without names, the 0-based shape index; ``landmark`` is the 0-based landmark index.
``npz``
    NumPy archive with ``points`` ``(S, L, 2)``, optionally ``names`` (a unicode array) and
    ``medialmark_version``.
``json``
    ``{"medialmark_version": ..., "shapes": [{"name": ..., "landmarks": [[x, y], ...]}, ...]}``;
    ``name`` is ``null`` when there are no names.
``tps``
    F. J. Rohlf's tpsDig format (Rohlf 2015, "The tps series of software", Hystrix 26(1): 9-12;
    read by geomorph ``readland.tps``, MorphoJ, Momocs ``import_tps``). See :func:`read_tps`.
``pts``
    The ISBE / Tim Cootes ``.pts`` format (AAM/ASM tools, menpo, the ibug 300-W annotations), one
    file per shape. See :func:`read_pts`.

Coordinates are written with ``repr(float)`` (the shortest string that round-trips exactly), so
every format reproduces the array bit for bit. Every writer is atomic (:func:`atomic_write`).
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Union

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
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
    "read_tps",
    "write_csv",
    "write_json",
    "write_landmarks",
    "write_npz",
    "write_pts",
    "write_tps",
]

FORMATS = ("csv", "npz", "json", "tps", "pts")
FloatArray = npt.NDArray[np.float64]
PathLike = Union[str, "os.PathLike[str]"]


def package_version() -> str:
    """Return the installed medialmark version (``importlib.metadata``), or ``"unknown"``.

    Returns
    -------
    str
        The version string.

    """
    from importlib import metadata

    try:
        return metadata.version("medialmark")
    except metadata.PackageNotFoundError:
        return "unknown"


def _umask() -> int:
    """Return the process umask (read by setting and restoring it)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def atomic_write(path: PathLike, data: bytes | str) -> None:
    """Write a file atomically: temp file in the destination directory, fsync, ``os.replace``.

    Either the complete new content is at ``path`` or (on any failure) the previous state is
    untouched and no temporary file is left behind. ``str`` data is encoded as UTF-8 and written
    unchanged (no newline translation).

    Parameters
    ----------
    path : str or PathLike
        Destination file; its directory must exist.
    data : bytes or str
        The whole content.

    """
    dest = Path(path)
    payload = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    fd, tmp = tempfile.mkstemp(dir=dest.parent, prefix=f".{dest.name}.", suffix=".tmp")
    try:
        # mkstemp creates the file 0600; give it the mode an ordinary open() would.
        if hasattr(os, "fchmod"):
            os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as fh:
            fh.write(payload)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, dest)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------


def _check_points(points: npt.ArrayLike, names: Sequence[str] | None) -> FloatArray:
    arr = np.asarray(points, dtype=np.float64)
    if arr.ndim != 3 or arr.shape[2] != 2:
        raise ValueError(f"points: expected an array of shape (S, L, 2), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("points: coordinates must be finite (found NaN or inf)")
    if names is not None:
        if len(names) != arr.shape[0]:
            raise ValueError(f"names: expected {arr.shape[0]} names, got {len(names)}")
        for i, n in enumerate(names):
            if not isinstance(n, str):
                raise ValueError(f"names[{i}]: expected str, got {type(n).__name__}")
    return arr


def _num(v: float) -> str:
    return repr(float(v))


def _err(path: Path, line: int | None, msg: str) -> ValueError:
    where = f"{path}:{line}" if line is not None else str(path)
    return ValueError(f"{where}: {msg}")


def _parse_float(token: str, path: Path, line: int) -> float:
    try:
        v = float(token)
    except ValueError:
        raise _err(path, line, f"expected a number, got {token!r}") from None
    if not math.isfinite(v):
        raise _err(path, line, f"coordinate is not finite: {token!r}")
    return v


def _decode(path: Path) -> str:
    """Return the file as UTF-8 text, a BOM dropped; ValueError naming the line if it is not."""
    data = path.read_bytes()
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise _err(path, line, f"not UTF-8 text (byte {exc.start}: {exc.reason})") from None


def _read_text(path: Path) -> list[str]:
    """File lines without line terminators (LF, CRLF or CR) and without a UTF-8 BOM."""
    return _decode(path).splitlines()


#: The nesting depth reported when Python's JSON parser gives up (RecursionError, near 1000
#: levels); the landmark layout itself needs 4.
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


def _stack(shapes: list[list[tuple[float, float]]], path: Path) -> FloatArray:
    if not shapes:
        raise _err(path, None, "no shapes found")
    n = len(shapes[0])
    for i, s in enumerate(shapes):
        if len(s) != n:
            raise _err(path, None, f"shape {i} has {len(s)} landmarks, shape 0 has {n}")
    return np.asarray(shapes, dtype=np.float64).reshape(len(shapes), n, 2)


# --------------------------------------------------------------------------------------------
# CSV
# --------------------------------------------------------------------------------------------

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


# --------------------------------------------------------------------------------------------
# NPZ / JSON
# --------------------------------------------------------------------------------------------


def write_npz(path: PathLike, points: npt.ArrayLike, names: Sequence[str] | None = None) -> None:
    """Write landmarks as ``.npz`` with ``points``, optional ``names`` and ``medialmark_version``.

    Parameters
    ----------
    path : str or PathLike
        Destination file.
    points : array_like, shape (S, L, 2)
        Landmark sets.
    names : sequence of str, optional
        Shape names.

    """
    arr = _check_points(points, names)
    arrays: dict[str, Any] = {"points": arr, "medialmark_version": np.str_(package_version())}
    if names is not None:
        arrays["names"] = np.asarray(list(names), dtype=np.str_)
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


def write_json(path: PathLike, points: npt.ArrayLike, names: Sequence[str] | None = None) -> None:
    """Write landmarks as JSON (see the module docstring for the layout).

    Parameters
    ----------
    path : str or PathLike
        Destination file.
    points : array_like, shape (S, L, 2)
        Landmark sets.
    names : sequence of str, optional
        Shape names (``null`` when absent).

    """
    arr = _check_points(points, names)
    doc = {
        "medialmark_version": package_version(),
        "shapes": [
            {
                "name": names[s] if names is not None else None,
                "landmarks": [[float(x), float(y)] for x, y in arr[s]],
            }
            for s in range(arr.shape[0])
        ],
    }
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


# --------------------------------------------------------------------------------------------
# TPS
# --------------------------------------------------------------------------------------------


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


# --------------------------------------------------------------------------------------------
# PTS
# --------------------------------------------------------------------------------------------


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


# --------------------------------------------------------------------------------------------
# dispatch
# --------------------------------------------------------------------------------------------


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
) -> None:
    """Write landmark sets, choosing the format from ``fmt`` or the suffix of ``path``.

    Parameters
    ----------
    path : str or PathLike
        Destination file, or a directory for ``pts`` (an existing directory implies ``pts``).
    points : array_like, shape (S, L, 2), or Landmarks
        Landmark sets, or the result of :func:`medialmark.landmark` (its ``points``, and its
        ``sources`` as the names unless ``names`` is given).
    names : sequence of str, optional
        Shape names.
    fmt : {"csv", "npz", "json", "tps", "pts"}, optional
        Format; by default the suffix of ``path``.

    """
    from medialmark._api import Landmarks

    if isinstance(points, Landmarks):
        if names is None:
            names = list(points.sources)
        points = points.points
    p = Path(path)
    writers = {
        "csv": write_csv,
        "npz": write_npz,
        "json": write_json,
        "tps": write_tps,
        "pts": write_pts,
    }
    writers[_infer_format(p, fmt)](p, points, names)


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
