"""Readers for the shared third-party shape data sets (read in place, never copied).

The data live outside the repository, by default in ``../shared/data`` relative to the
repository root; set the environment variable ``MEDIALMARK_DATA`` to use another directory.
Each data set is a folder with ``raw/`` (the files) and ``SOURCE.md`` (origin, licence, caveats):

``momocs_outlines``
    Outlines from the R package Momocs (Bonhomme et al. 2014, J. Stat. Softw. 56(13)), converted to
    CSV: ``hearts`` (240 x 80 points, 4 landmarks), ``nsfishes`` (218 x 120, 5 landmarks),
    ``charring`` (324 x 120, 2 landmarks), ``molars`` (360 x 79), ``bot`` (40, 123..197 points).
``imm_cardiac_lv``
    14 cardiac MR slices with endo- and epicardium contours of 33 points each (IMM/DTU, Stegmann;
    AAM-API ``.asf`` files).
``kimia99_rotnorm``
    99 Kimia silhouettes (Sebastian, Klein & Kimia 2004), re-rendered at 128 x 128.
``mpeg7_ce1_partb``
    1400 MPEG-7 CE-Shape-1 part B silhouettes (Latecki, Lakaemper & Eckhardt 2000), 70 classes x 20.
"""

from __future__ import annotations

import csv
import os
import re
import struct
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt

__all__ = [
    "DATA_ENV",
    "MOMOCS_SETS",
    "CardiacSet",
    "MomocsSet",
    "NamedDataset",
    "available",
    "data_root",
    "kimia_paths",
    "load_dataset",
    "load_imm_cardiac",
    "load_momocs",
    "mpeg7_paths",
]

DATA_ENV = "MEDIALMARK_DATA"
MOMOCS_SETS = ("hearts", "nsfishes", "charring", "molars", "bot")
FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]


class MomocsSet(NamedTuple):
    """Outlines of one Momocs data set.

    Attributes
    ----------
    outlines : list of ndarray, each (N, 2)
        Closed outlines in stored order (first point not repeated), in the set's own units.
    landmarks : list of ndarray of int64, or None
        Per shape, the 0-based outline point index of each landmark (in landmark order), or
        ``None`` when the set has no landmarks.
    names : list of str
        Shape names.

    """

    outlines: list[FloatArray]
    landmarks: list[IntArray] | None
    names: list[str]


class CardiacSet(NamedTuple):
    """One contour of the IMM cardiac left-ventricle set.

    Attributes
    ----------
    outlines : list of ndarray, each (33, 2)
        The contour's 33 landmarks in pixels (origin top-left, y down), in stored order.
    names : list of str
        File stems (``c4480h_s1``, ...), sorted.

    """

    outlines: list[FloatArray]
    names: list[str]


class NamedDataset(NamedTuple):
    """A shared data set by its :func:`load_dataset` name, ready for :func:`~medialmark.landmark`.

    Attributes
    ----------
    outlines : list of ndarray, each (N, 2)
        The outlines, in the set's order.
    names : list of str
        Shape names.
    human_landmarks : ndarray, shape (S, K, 2), or None
        The human landmarks of every shape, when the set has them.
    shape_options : dict
        Default keyword arguments of :func:`~medialmark.as_shape` for these outlines
        (``samples`` and ``smoothing``).

    """

    outlines: list[FloatArray]
    names: list[str]
    human_landmarks: FloatArray | None
    shape_options: dict[str, Any]


def _repo_root() -> Path | None:
    """Return the first ancestor of this file holding ``pyproject.toml`` or ``Cargo.toml``."""
    for parent in Path(__file__).resolve().parents:
        if (parent / "pyproject.toml").is_file() or (parent / "Cargo.toml").is_file():
            return parent
    return None


def data_root() -> Path:
    """Directory of the shared data sets.

    Resolution order: the ``MEDIALMARK_DATA`` environment variable; else the first ``shared/data``
    directory found next to an ancestor of this file or of the current directory (for a checkout
    at ``<work>/main`` that is ``<work>/shared/data``, i.e. ``../shared/data`` from the repository
    root); else ``<repository root>/../shared/data`` even if it does not exist.

    Returns
    -------
    Path
        The data root (check with :func:`available`).

    """
    env = os.environ.get(DATA_ENV)
    if env:
        return Path(env).expanduser()
    here = Path(__file__).resolve().parent
    for start in (here, Path.cwd().resolve()):
        for parent in (start, *start.parents):
            candidate = parent / "shared" / "data"
            if candidate.is_dir():
                return candidate
    root = _repo_root()
    base = root if root is not None else Path.cwd().resolve()
    return base.parent / "shared" / "data"


def available(name: str) -> bool:
    """Whether the data set folder ``name`` (e.g. ``"momocs_outlines"``) exists under the root.

    Parameters
    ----------
    name : str
        Folder name of the data set.

    Returns
    -------
    bool
        ``True`` if ``data_root() / name / "raw"`` is a directory.

    """
    return (data_root() / name / "raw").is_dir()


def _raw_dir(name: str) -> Path:
    raw = data_root() / name / "raw"
    if not raw.is_dir():
        raise FileNotFoundError(
            f"data set {name!r} not found at {raw} (set {DATA_ENV} to the shared data directory)"
        )
    return raw


def _err(path: Path, line: int, msg: str) -> ValueError:
    return ValueError(f"{path}:{line}: {msg}")


def load_momocs(name: str) -> MomocsSet:
    """Load a Momocs outline set from ``momocs_outlines/raw/csv/<name>_coo.csv`` (+ ``_ldk.csv``).

    ``<name>_coo.csv`` has the columns ``shape_index, shape_name, point_index, x, y`` (one row per
    outline point); ``<name>_ldk.csv`` (hearts, nsfishes, charring) has ``shape_index, shape_name,
    landmark_number, point_index_0based``.

    Parameters
    ----------
    name : {"hearts", "nsfishes", "charring", "molars", "bot"}
        The set.

    Returns
    -------
    MomocsSet
        ``(outlines, landmarks, names)``.

    Raises
    ------
    FileNotFoundError
        If the data are not available.
    ValueError
        For an unknown set name, or malformed or inconsistent files (e.g. a landmark index
        outside its outline).

    """
    if name not in MOMOCS_SETS:
        raise ValueError(f"name: expected one of {', '.join(MOMOCS_SETS)}, got {name!r}")
    csv_dir = _raw_dir("momocs_outlines") / "csv"
    coo = csv_dir / f"{name}_coo.csv"
    points: dict[int, list[tuple[int, float, float]]] = {}
    names: dict[int, str] = {}
    with coo.open(newline="", encoding="utf-8") as fh:
        reader = csv.reader(fh)
        header = next(reader, None)
        if header != ["shape_index", "shape_name", "point_index", "x", "y"]:
            raise _err(coo, 1, f"unexpected header {header}")
        for lineno, row in enumerate(reader, start=2):
            if len(row) != 5:
                raise _err(coo, lineno, f"expected 5 fields, got {len(row)}")
            try:
                s, k = int(row[0]), int(row[2])
                x, y = float(row[3]), float(row[4])
            except ValueError as exc:
                raise _err(coo, lineno, str(exc)) from None
            points.setdefault(s, []).append((k, x, y))
            if names.setdefault(s, row[1]) != row[1]:
                raise _err(coo, lineno, f"shape {s} has two names")
    order = sorted(points)
    if order != list(range(len(order))):
        raise ValueError(f"{coo}: shape indices are not 0..{len(order) - 1}")
    outlines: list[FloatArray] = []
    for s in order:
        rows = sorted(points[s])
        if [r[0] for r in rows] != list(range(len(rows))):
            raise ValueError(f"{coo}: shape {s}: point indices are not 0..{len(rows) - 1}")
        outlines.append(np.asarray([(r[1], r[2]) for r in rows], dtype=np.float64))
    ldk = csv_dir / f"{name}_ldk.csv"
    landmarks: list[IntArray] | None = None
    if ldk.is_file():
        lms: dict[int, list[tuple[int, int]]] = {s: [] for s in order}
        with ldk.open(newline="", encoding="utf-8") as fh:
            reader = csv.reader(fh)
            header = next(reader, None)
            if header != ["shape_index", "shape_name", "landmark_number", "point_index_0based"]:
                raise _err(ldk, 1, f"unexpected header {header}")
            for lineno, row in enumerate(reader, start=2):
                if len(row) != 4:
                    raise _err(ldk, lineno, f"expected 4 fields, got {len(row)}")
                try:
                    s, num, idx = int(row[0]), int(row[2]), int(row[3])
                except ValueError as exc:
                    raise _err(ldk, lineno, str(exc)) from None
                if s not in lms:
                    raise _err(ldk, lineno, f"shape {s} is not in {coo.name}")
                if not 0 <= idx < len(outlines[s]):
                    raise _err(
                        ldk, lineno, f"point index {idx} outside outline of {len(outlines[s])}"
                    )
                lms[s].append((num, idx))
        landmarks = [np.asarray([i for _, i in sorted(lms[s])], dtype=np.int64) for s in order]
    return MomocsSet(outlines=outlines, landmarks=landmarks, names=[names[s] for s in order])


def _bmp_size(path: Path) -> tuple[int, int] | None:
    """(width, height) from a BMP header, or None if the file is missing or not a BMP."""
    try:
        with path.open("rb") as fh:
            head = fh.read(26)
    except OSError:
        return None
    if len(head) < 26 or head[:2] != b"BM":
        return None
    width, height = struct.unpack("<ii", head[18:26])
    return abs(width), abs(height)


def _read_asf(path: Path) -> tuple[FloatArray, list[int], str]:
    """Parse an AAM-API ``.asf`` file: relative points ``(n, 2)``, path ids, host image name."""
    lines = [
        (i, ln.strip())
        for i, ln in enumerate(path.read_text(encoding="latin-1").splitlines(), start=1)
    ]
    data = [(i, ln) for i, ln in lines if ln and not ln.startswith("#")]
    if not data:
        raise ValueError(f"{path}: empty .asf file")
    try:
        n = int(data[0][1])
    except ValueError:
        raise _err(path, data[0][0], "expected the number of points") from None
    if len(data) < n + 1:
        raise ValueError(f"{path}: {n} points announced but the file is shorter")
    pts = np.empty((n, 2))
    paths: list[int] = []
    for k, (lineno, ln) in enumerate(data[1 : n + 1]):
        f = ln.split()
        if len(f) != 7:
            raise _err(path, lineno, f"expected 7 fields, got {len(f)}")
        try:
            paths.append(int(f[0]))
            pts[k] = (float(f[2]), float(f[3]))
            if int(f[4]) != k:
                raise _err(path, lineno, f"point number {f[4]}, expected {k}")
        except ValueError as exc:
            if str(exc).startswith(str(path)):
                raise
            raise _err(path, lineno, str(exc)) from None
    host = data[n + 1][1] if len(data) > n + 1 else ""
    return pts, paths, host


def load_imm_cardiac(contour: str = "endo") -> CardiacSet:
    """Load one contour of the 14 IMM cardiac MR slices from their AAM-API ``.asf`` files.

    Each file lists 66 points ``<path> <type> <x rel> <y rel> <point> <from> <to>``; path 0 is the
    endocardium (33 points, closed), path 1 the epicardium (33 points, closed). Relative
    coordinates are converted to pixels by multiplying with the host image's width and height
    (read from the BMP header; 256 x 256 for all 14), origin top-left, y down.

    Parameters
    ----------
    contour : {"endo", "epi"}
        Which contour.

    Returns
    -------
    CardiacSet
        ``(outlines, names)``, sorted by file name.

    Raises
    ------
    FileNotFoundError
        If the data are not available.
    ValueError
        For an unknown contour or a malformed file.

    """
    ids = {"endo": 0, "epi": 1}
    if contour not in ids:
        raise ValueError(f"contour: expected 'endo' or 'epi', got {contour!r}")
    raw = _raw_dir("imm_cardiac_lv")
    outlines: list[FloatArray] = []
    names: list[str] = []
    for f in sorted(raw.glob("*.asf")):
        pts, paths, host = _read_asf(f)
        sel = np.asarray(paths) == ids[contour]
        if not np.any(sel):
            raise ValueError(f"{f}: no points on path {ids[contour]} ({contour})")
        size = _bmp_size(raw / host) if host else None
        w, h = size if size is not None else (256, 256)
        outlines.append(pts[sel] * np.array([w, h], dtype=np.float64))
        names.append(f.stem)
    if not outlines:
        raise FileNotFoundError(f"no .asf files in {raw}")
    return CardiacSet(outlines=outlines, names=names)


def _natural_key(path: Path) -> tuple[object, ...]:
    parts = re.split(r"(\d+)", path.stem)
    return tuple(int(p) if p.isdigit() else p for p in parts)


def kimia_paths(cls: int | None = None) -> list[Path]:
    """PNG files of the Kimia-99 (rotation-normalised) set, ``trainimage<class>_<instance>.png``.

    Parameters
    ----------
    cls : int, optional
        Class 1..9; all classes by default.

    Returns
    -------
    list of Path
        Sorted by (class, instance) numerically.

    Raises
    ------
    FileNotFoundError
        If the data are not available.

    """
    raw = _raw_dir("kimia99_rotnorm")
    pattern = f"trainimage{cls}_*.png" if cls is not None else "trainimage*_*.png"
    return sorted(raw.glob(pattern), key=_natural_key)


def mpeg7_paths(cls: str | None = None) -> list[Path]:
    """GIF files of MPEG-7 CE-Shape-1 part B, ``<class>-<n>.gif``.

    Parameters
    ----------
    cls : str, optional
        Class name exactly as in the file names (e.g. ``"Bone"``, ``"apple"``); all by default.

    Returns
    -------
    list of Path
        Sorted by class name, then instance number.

    Raises
    ------
    FileNotFoundError
        If the data are not available.

    """
    raw = _raw_dir("mpeg7_ce1_partb")
    files = [p for p in raw.glob("*.gif") if cls is None or p.stem.rsplit("-", 1)[0] == cls]

    def key(p: Path) -> tuple[str, int]:
        stem, _, n = p.stem.rpartition("-")
        return stem, int(n) if n.isdigit() else -1

    return sorted(files, key=key)


#: The names :func:`load_dataset` accepts for the IMM cardiac set (``:endo`` is the default).
_IMM_NAMES = ("imm_cardiac_lv", "imm_cardiac_lv:endo", "imm_cardiac_lv:epi", "imm", "cardiac")


def _mean_edge(outlines: list[FloatArray]) -> float:
    """Mean polygon edge length over ``outlines``."""
    return float(
        np.mean([np.mean(np.linalg.norm(np.roll(o, -1, 0) - o, axis=1)) for o in outlines])
    )


def load_dataset(name: str) -> NamedDataset:
    """Load a shared data set by the name ``medialmark evaluate --dataset`` takes.

    Names: ``imm_cardiac_lv`` (or ``imm_cardiac_lv:endo``, ``imm_cardiac_lv:epi``, ``imm``,
    ``cardiac``; the 33 contour points are the human landmarks) and ``momocs:<set>`` (one of
    :data:`MOMOCS_SETS`, e.g. ``momocs:hearts``; human landmarks when the set has them). Case and
    ``-``/``_`` do not matter.

    The default shape options are fixed in advance, not tuned on the results: a dense contour of
    1024 points and a Gaussian smoothing of one mean polygon edge.

    Parameters
    ----------
    name : str
        The data set's name.

    Returns
    -------
    NamedDataset
        Outlines, names, human landmarks (or None) and default shape options.

    Raises
    ------
    ValueError
        For an unknown name.
    FileNotFoundError
        If the data are not available.

    """
    key = name.lower().replace("-", "_")
    if key in _IMM_NAMES:
        contour = key.split(":")[1] if ":" in key else "endo"
        c = load_imm_cardiac(contour)
        return NamedDataset(
            c.outlines,
            c.names,
            np.stack(c.outlines),
            {"samples": 1024, "smoothing": _mean_edge(c.outlines)},
        )
    if key.startswith("momocs"):
        set_name = key.split(":", 1)[1] if ":" in key else key.partition("_")[2] or "hearts"
        s = load_momocs(set_name)
        human = np.stack([o[i] for o, i in zip(s.outlines, s.landmarks)]) if s.landmarks else None
        return NamedDataset(
            s.outlines, s.names, human, {"samples": 1024, "smoothing": _mean_edge(s.outlines)}
        )
    raise ValueError(
        f"unknown dataset {name!r} "
        "(use imm_cardiac_lv[:endo|:epi] or momocs:<set>, e.g. momocs:hearts)"
    )
