"""Inputs as people give them: files, folders and globs, masks and outline files, arrays.

:func:`as_shape` turns any of them into a :class:`~medialmark.Shape` (with the warnings a user
needs: a shape touching the image border, dropped components), :func:`expand_inputs`
expands folders and globs as the command line does (and names the files it cannot read),
:func:`read_outline` reads a two-column outline file, :func:`build_shapes` builds a whole list
of inputs and collects the ones that fail. :mod:`medialmark._api` re-exports them; the API and
every command line command build their inputs with :func:`build_shapes` and only report its
failures their own way.
"""

from __future__ import annotations

import concurrent.futures
import errno
import glob
import os
import re
import stat
import threading
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Union

import numpy as np
import numpy.typing as npt

from medialmark._core import InvalidInputError, MedialmarkError, Shape

__all__ = [
    "DROPPED_SHARE_WARNING",
    "IMAGE_SUFFIXES",
    "OUTLINE_SUFFIXES",
    "SMALL_AREA_WARNING",
    "BorderWarning",
    "BuiltShapes",
    "ComponentWarning",
    "FragmentWarning",
    "InputWarning",
    "ShapeLike",
    "SmallShapeWarning",
    "as_shape",
    "build_shapes",
    "expand_inputs",
    "read_outline",
    "skipped_note",
]

ShapeLike = Union[Shape, str, "os.PathLike[str]", npt.ArrayLike]

#: File suffixes read as masks (by the ``image`` crate).
IMAGE_SUFFIXES = frozenset(
    {".png", ".gif", ".bmp", ".tif", ".tiff", ".jpg", ".jpeg", ".pgm", ".pbm", ".ppm", ".pnm"}
)
#: File suffixes read as outline polygons: two numeric columns x, y (CSV/whitespace) or ``.npy``.
OUTLINE_SUFFIXES = frozenset({".csv", ".txt", ".xy", ".npy"})


def read_outline(path: str | os.PathLike[str]) -> npt.NDArray[np.float64]:
    """Read an outline file: ``.npy`` (N, 2) or text with two numeric columns x, y.

    Text files may be comma, semicolon, tab or space separated and may have one header line.

    Raises
    ------
    ValueError
        When the file does not hold an (N, 2) table of numbers (the message names the file).
    """
    p = Path(path)
    if p.suffix.lower() == ".npy":
        try:
            arr = np.load(p, allow_pickle=False)
        except (ValueError, OSError) as exc:
            if isinstance(exc, FileNotFoundError):
                raise
            raise ValueError(f"{p}: not a readable .npy outline ({exc})") from exc
        # As Shape.from_points refuses them; numpy would convert them silently (a complex loses
        # its imaginary part, strings are parsed, bools become 0 and 1). A ValueError, as for any
        # other bad contents: batches and the CLI then report this one file as failed.
        if arr.dtype.kind == "b":
            raise ValueError(
                f"{p}: an outline must hold real numbers (int or float), got a bool array of "
                f"shape {arr.shape} (a mask? save it as an image)"
            )
        if arr.dtype.kind not in "iuf":
            raise ValueError(
                f"{p}: an outline must hold real numbers (int or float), got an array of dtype "
                f"{arr.dtype}"
            )
    else:
        text = p.read_text(encoding="utf-8", errors="replace")
        rows = []
        for lineno, line in enumerate(text.splitlines(), 1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            parts = s.replace(",", " ").replace(";", " ").replace("\t", " ").split()
            try:
                rows.append([float(v) for v in parts])
            except ValueError:
                if not rows and lineno == 1:
                    continue  # a header line
                raise ValueError(f"{p}:{lineno}: not a number in {s!r}") from None
        widths = {len(r) for r in rows}
        if len(widths) > 1:
            raise ValueError(f"{p}: rows have different numbers of columns {sorted(widths)}")
        arr = np.asarray(rows, dtype=np.float64) if rows else np.zeros((0, 2))
    arr = np.asarray(arr, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{p}: an outline must be an (N, 2) table of x, y; got shape {arr.shape}")
    return arr


#: Share of the foreground pixels in dropped components above which :func:`as_shape` warns.
DROPPED_SHARE_WARNING = 0.2


#: Area (px²) of a mask's shape below which :func:`as_shape` warns: a 4 × 4 pixel blob is
#: about 15 px² once smoothed, a single pixel 0.5.
SMALL_AREA_WARNING = 16.0


class InputWarning(UserWarning):
    """A warning about one input, which it names (``source``) at the start of its message."""

    #: What is wrong, for a line that reports several inputs at once.
    summary = ""

    def __init__(self, source: str, message: str) -> None:
        super().__init__(f"{source}: {message}")
        self.source = source


class BorderWarning(InputWarning):
    """A mask's kept component touches the image border (:func:`as_shape`)."""

    summary = (
        "the shape touches the image border: it may be cut off, or the foreground may be the "
        "background (invert?)"
    )


class SmallShapeWarning(InputWarning):
    """A mask's shape is a speck (area under :data:`SMALL_AREA_WARNING`, :func:`as_shape`)."""

    summary = (
        f"the shape is a speck (under {SMALL_AREA_WARNING:g} px²): an empty or failed segmentation?"
    )


class ComponentWarning(InputWarning):
    """A mask has several foreground components: the largest is kept (:func:`as_shape`).

    It replaces the core's own note (a plain ``UserWarning`` of :meth:`Shape.from_mask`), in
    the same words, so that the command line groups it like the other input warnings.
    ``dropped`` is the pixel count of each dropped component, largest first.
    """

    summary = (
        "the mask has more than one foreground component: the largest is kept, the smaller "
        "ones are dropped"
    )

    def __init__(self, source: str, dropped: Sequence[int]) -> None:
        self.dropped = list(dropped)
        n = len(self.dropped)
        shown = ", ".join(str(c) for c in self.dropped[:5]) + (", ..." if n > 5 else "")
        super().__init__(
            source,
            f"kept the largest foreground component and dropped {n} smaller "
            f"one{'' if n == 1 else 's'} of {shown} pixels",
        )


class FragmentWarning(InputWarning):
    """A mask's dropped components held a large share of its foreground (:func:`as_shape`)."""

    summary = (
        f"the dropped components held over {DROPPED_SHARE_WARNING:.0%} of the foreground: a "
        "fragmented mask, or the wrong threshold?"
    )


def _check_kept(
    shape: Shape, source: str, size: tuple[int, int] | None, stacklevel: int = 3
) -> None:
    """Warn on dropped components (a large share), a speck, or a shape touching the border.

    ``size`` is the image's (height, width). The contour runs along pixel edges, so a component
    with a pixel in column 0 has contour points at x = -0.5; smoothing keeps the contour inside
    the convex hull of the traced one, so a component one pixel away stays at x >= 0.5.
    ``stacklevel`` is that of the warnings, counted from here (3: the caller of the function
    that called this one).
    """
    if shape.area < SMALL_AREA_WARNING:
        warnings.warn(
            SmallShapeWarning(
                source,
                f"the shape is a speck of {shape.area:.2g} px² (under {SMALL_AREA_WARNING:g}): "
                "its outline cannot carry meaningful landmarks; an empty or failed "
                "segmentation?",
            ),
            stacklevel=stacklevel,
        )
    dropped = list(shape.dropped_components)
    if dropped:
        warnings.warn(ComponentWarning(source, dropped), stacklevel=stacklevel)
        lost = float(sum(dropped))
        share = lost / (lost + shape.area)
        if share > DROPPED_SHARE_WARNING:
            warnings.warn(
                FragmentWarning(
                    source,
                    f"the dropped components held {share:.0%} of the foreground (only the "
                    f"largest of {len(dropped) + 1} is kept): a fragmented mask, or the wrong "
                    "threshold?",
                ),
                stacklevel=stacklevel,
            )
    if size is None:
        return
    c = np.asarray(shape.contour)
    height, width = size
    lo, hi = c.min(axis=0), c.max(axis=0)
    sides = [
        name
        for name, hit in (
            ("left", lo[0] < 0.49),
            ("top", lo[1] < 0.49),
            ("right", hi[0] > width - 1.49),
            ("bottom", hi[1] > height - 1.49),
        )
        if hit
    ]
    if sides:
        warnings.warn(
            BorderWarning(
                source,
                f"the shape touches the image border ({', '.join(sides)}): it may be cut off, "
                "or the foreground may be the background (invert?)",
            ),
            stacklevel=stacklevel,
        )


#: The core's note on dropped components (``src/python/shape.rs``), which :func:`_check_kept`
#: replaces by a :class:`ComponentWarning`.
_CORE_COMPONENT_NOTE = re.compile(
    r"(?s).*: kept the largest foreground component and dropped \d+ smaller one"
)

#: ``batch`` is set on the threads of :func:`build_shapes` while they build.
_building = threading.local()


def _from_mask(mask: Any, kwargs: dict[str, Any]) -> Shape:
    """:meth:`Shape.from_mask` without the core's note on dropped components.

    Inside :func:`build_shapes` the note is left to it, which records every warning of the
    batch and drops these notes: a ``catch_warnings`` here, on its worker threads, would race
    with the others' (it swaps process-wide state).
    """
    if getattr(_building, "batch", False):
        return Shape.from_mask(mask, **kwargs)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", _CORE_COMPONENT_NOTE.pattern, UserWarning)
        return Shape.from_mask(mask, **kwargs)


def _is_core_note(w: warnings.WarningMessage) -> bool:
    return w.category is UserWarning and bool(_CORE_COMPONENT_NOTE.match(str(w.message)))


def _mask_file(p: Path, kwargs: dict[str, Any]) -> Shape:
    """:meth:`Shape.from_mask` of an image file, with the warnings of :func:`_check_kept`.

    The core refuses a colour image (pixels whose channels differ) without a threshold, unless
    it has transparent pixels (a sprite: they are the background).
    """
    from medialmark._image import image_info

    if not p.exists():
        raise FileNotFoundError(errno.ENOENT, "no such file", str(p))
    info = image_info(p)
    shape = _from_mask(p, kwargs)
    # The warnings point at the line that called as_shape (as_shape -> _mask_file -> here).
    _check_kept(shape, str(p), None if info is None else (info.height, info.width), stacklevel=4)
    return shape


def _os_reason(p: Path, exc: OSError) -> str:
    """Say in a few words why ``p`` cannot be read (``broken symbolic link to <target>``)."""
    try:
        target = os.readlink(p)
    except OSError:
        target = None  # not a link (or not even lstat-able: a folder that cannot be searched)
    if target is not None and exc.errno == errno.ENOENT:
        return f"broken symbolic link to {target}"
    if target is not None and exc.errno == errno.ELOOP:
        return f"a loop of symbolic links, through {target}"
    reason = os.strerror(exc.errno).lower() if exc.errno else str(exc)
    return reason if target is None else f"{reason}, through a symbolic link to {target}"


def _entry_kind(p: Path) -> tuple[str, str]:
    """Tell a readable file from an unreadable one and from what is not a file.

    ``("file", "")``: a regular file that opens; ``("bad", reason)``: one that cannot be read
    (a broken symbolic link, no permission); ``("other", "")``: folders, pipes, devices. Only
    regular files are opened: opening a named pipe would wait for a writer.
    """
    try:
        mode = p.stat().st_mode
    except OSError as exc:
        return "bad", _os_reason(p, exc)
    if not stat.S_ISREG(mode):
        return "other", ""
    try:
        with open(p, "rb"):
            pass
    except OSError as exc:
        return "bad", _os_reason(p, exc)
    return "file", ""


def _natural_key(path: Path) -> tuple[Any, ...]:
    parts = re.split(r"(\d+)", str(path))
    return tuple((0, int(p)) if p.isdigit() else (1, p) for p in parts)


def expand_inputs(
    items: str | os.PathLike[str] | Iterable[str | os.PathLike[str]],
) -> tuple[list[Path], list[tuple[str, str]], list[Path]]:
    """Expand files, folders and glob patterns into the input files, as the command line does.

    A folder gives every image (:data:`IMAGE_SUFFIXES`) and outline file
    (:data:`OUTLINE_SUFFIXES`) inside it, naturally sorted (``a2`` before ``a10``); since
    ``.csv`` and ``.txt`` are also the suffixes of notes and tables, an outline-suffixed file of a
    folder that does not parse as an outline (:func:`read_outline`), or holds fewer than 3
    points, is skipped rather than failed. An image or outline entry of a folder, or a file a
    glob matches, that cannot be read (a broken symbolic link, no read permission) is a bad
    item, with the reason (``broken symbolic link to <target>``, ``permission denied``).
    A glob gives every file it matches, a path itself. Duplicates are dropped.

    Parameters
    ----------
    items
        One path, folder or pattern, or several.

    Returns
    -------
    paths : list of Path
        The input files, in order.
    bad : list of (str, str)
        Items that name nothing, and files of a folder or a glob that cannot be read, with the
        reason.
    skipped : list of Path
        Files of a folder listing that are not read: outline-suffixed files that are not
        outlines, and files of any other suffix (hidden files aside; see :func:`skipped_note`).
    """
    if isinstance(items, (str, os.PathLike)):
        items = [items]
    suffixes = IMAGE_SUFFIXES | OUTLINE_SUFFIXES
    found: list[Path] = []
    bad: list[tuple[str, str]] = []
    skipped: list[Path] = []
    for raw in items:
        item = os.fspath(raw)
        p = Path(item)
        try:
            is_dir, missing = p.is_dir(), None
        except OSError as exc:  # a path under a folder that cannot be searched
            is_dir, missing = False, _os_reason(p, exc)
        if is_dir:
            try:
                # Hidden files (".DS_Store", macOS "._name" resource forks) are not inputs, as
                # a glob's "*" does not match them either.
                entries = [f for f in p.iterdir() if not f.name.startswith(".")]
            except OSError as exc:
                bad.append((item, f"cannot list this folder: {_os_reason(p, exc)}"))
                continue
            kinds = {f: _entry_kind(f) for f in entries}
            files = sorted(
                (f for f in entries if kinds[f][0] == "file" and f.suffix.lower() in suffixes),
                key=_natural_key,
            )
            # An input that cannot be read is a bad one, named with the reason, like a missing
            # file given by name: a broken link or a locked file must not vanish from a batch.
            unreadable = sorted(
                (f for f in entries if kinds[f][0] == "bad" and f.suffix.lower() in suffixes),
                key=_natural_key,
            )
            # Files of other kinds are not read, but named (one note), so none vanishes unseen.
            passed = [
                f for f in entries if kinds[f][0] != "other" and f.suffix.lower() not in suffixes
            ]
            before = len(found)
            for f in files:
                if f.suffix.lower() in OUTLINE_SUFFIXES:
                    try:
                        rows = len(read_outline(f))
                    except ValueError:
                        rows = 0
                    except OSError as exc:  # went away, or locked, since it was opened above
                        bad.append((str(f), _os_reason(f, exc)))
                        continue
                    if rows < 3:  # a note of a word or two, a table of one row: no polygon
                        passed.append(f)
                        continue
                found.append(f)
            bad.extend((str(f), kinds[f][1]) for f in unreadable)
            skipped.extend(sorted(passed, key=_natural_key))
            if not files and not unreadable:
                bad.append((item, "no image or outline files in this folder"))
            elif len(found) == before and not unreadable:
                bad.append((item, "no usable image or outline file in this folder (all skipped)"))
        elif missing is None and p.exists():
            found.append(p)
        elif glob.has_magic(item):
            matched: list[Path] = []
            unmatched = len(bad)
            for f in sorted(map(Path, glob.glob(item)), key=_natural_key):
                kind, reason = _entry_kind(f)
                if kind == "file":
                    matched.append(f)
                elif kind == "bad":
                    bad.append((str(f), reason))
            if not matched and len(bad) == unmatched:
                bad.append((item, "no files match this pattern"))
            found.extend(matched)
        elif missing is not None:
            bad.append((item, missing))
        else:  # "no such file or directory", or a broken symbolic link (to what)
            bad.append((item, _entry_kind(p)[1] or "no such file or directory"))
    seen: set[str] = set()
    unique = []
    for f in found:
        key = str(f.resolve())
        if key not in seen:
            seen.add(key)
            unique.append(f)
    return unique, bad, skipped


def skipped_note(skipped: list[Path]) -> str:
    """Return the one-line note on the files :func:`expand_inputs` skipped."""
    suffixes = IMAGE_SUFFIXES | OUTLINE_SUFFIXES
    images, outlines = " ".join(sorted(IMAGE_SUFFIXES)), " ".join(sorted(OUTLINE_SUFFIXES))
    kinds = (
        (
            (
                "is not an outline (two numeric columns x, y, at least 3 rows)",
                "are not outlines (two numeric columns x, y, at least 3 rows)",
            ),
            [f for f in skipped if f.suffix.lower() in suffixes],
        ),
        (
            (
                f"is neither an image ({images}) nor an outline ({outlines})",
                f"are neither images ({images}) nor outlines ({outlines})",
            ),
            [f for f in skipped if f.suffix.lower() not in suffixes],
        ),
    )
    parts: list[str] = []
    for (one, many), files in kinds:
        if files:
            where = "" if parts else " of the input folders"
            n = len(files)
            parts.append(
                f"{n} file{'s' if n != 1 else ''}{where} that {one if n == 1 else many}: "
                + ", ".join(map(str, files))
            )
    return "skipped " + "; and ".join(parts)


def as_shape(x: ShapeLike, **kwargs: Any) -> Shape:
    """Coerce ``x`` to a :class:`Shape`.

    A Shape is returned as is. A path is read as a mask when its suffix is an image suffix
    (:data:`IMAGE_SUFFIXES`) and as an outline otherwise (:data:`OUTLINE_SUFFIXES`). A float
    array of shape (N, 2) is an outline; any other 2-D array (or a bool/integer one) is a mask.
    Keyword arguments go to :meth:`Shape.from_mask` / :meth:`Shape.from_points`.

    A colour image file (a pixel whose channels differ; an RGB file of grey pixels is grey) is
    refused like an (H, W, 3) array unless a ``threshold`` is given, which reads it as grey
    levels, or it has transparent pixels (they are the background, as :meth:`Shape.from_mask`
    documents). Masks are checked more than :meth:`Shape.from_mask` does: a ``UserWarning``
    naming the input says when smaller components were dropped (:class:`ComponentWarning`, in
    place of the core's plain ``UserWarning``), when the kept component is a speck
    (:class:`SmallShapeWarning`), when it touches the image border (:class:`BorderWarning`) or
    when the smaller components dropped held more than :data:`DROPPED_SHARE_WARNING` of the
    foreground (:class:`FragmentWarning`).

    Raises
    ------
    FileNotFoundError
        When a path does not exist.
    ValueError
        On a colour image without ``threshold``, and on unusable input.
    """
    if isinstance(x, Shape):
        return x
    if isinstance(x, (str, os.PathLike)):
        p = Path(x)
        if p.suffix.lower() in IMAGE_SUFFIXES:
            return _mask_file(p, kwargs)
        if p.suffix.lower() in OUTLINE_SUFFIXES:
            mask_only = {"threshold", "label", "invert"}
            try:
                outline = read_outline(p)
                return Shape.from_points(
                    outline, **{k: v for k, v in kwargs.items() if k not in mask_only}
                )
            except FileNotFoundError:
                raise
            except (MedialmarkError, ValueError, OSError) as exc:
                if str(p) in str(exc):
                    raise
                raise type(exc)(f"{p}: {exc}") from exc
        # Another suffix (or none): read as an image if its bytes are one (the decoder guesses
        # the format from them); if not, say which files are read instead of the decoder's
        # "format could not be determined".
        try:
            return _mask_file(p, kwargs)
        except MedialmarkError as exc:
            text = str(exc)
            if "format could not be determined" not in text and "is not supported" not in text:
                raise
            raise type(exc)(
                f"{p}: not a supported file: masks are read from "
                f"{', '.join(sorted(IMAGE_SUFFIXES))} images and outlines from "
                f"{', '.join(sorted(OUTLINE_SUFFIXES))} files"
            ) from exc
    if isinstance(x, bytes):
        raise InvalidInputError(
            f"a path given as bytes ({x!r}): pass a str or a pathlib.Path (decode the bytes)"
        )
    arr = np.asarray(x)
    if arr.ndim == 0:
        raise InvalidInputError(
            f"expected a Shape, an (N, 2) outline array, a 2-D mask array or a file path, got "
            f"{type(x).__name__} {x!r}"
        )
    if arr.ndim == 2 and arr.shape[1] == 2 and arr.dtype.kind == "f":
        mask_only = {"threshold", "label", "invert"}
        return Shape.from_points(arr, **{k: v for k, v in kwargs.items() if k not in mask_only})
    if arr.ndim == 3 and arr.shape[2] in (3, 4):
        raise ValueError(
            f"mask: an (H, W, {arr.shape[2]}) colour image; a mask must be grey or binary: make "
            "one first, e.g. image.mean(axis=2) > t, or pass a single channel"
        )
    shape = _from_mask(arr, kwargs)
    _check_kept(shape, "mask", arr.shape[:2] if arr.ndim == 2 else None)
    return shape


@dataclass(frozen=True)
class BuiltShapes:
    """What :func:`build_shapes` made of a list of inputs, in input order.

    Attributes
    ----------
    shapes
        The Shape of every usable input.
    sources
        The name of each of ``shapes``: its path, its ``Shape.source``, or its index.
    kept
        The input index of each of ``shapes``.
    errors
        ``(index, source, exception)`` of every input that failed.
    warnings
        The warnings raised while building (each names its input), in input order.
    """

    shapes: list[Shape]
    sources: list[str]
    kept: list[int]
    errors: list[tuple[int, str, BaseException]]
    warnings: list[warnings.WarningMessage]

    def failed(self) -> list[tuple[str, str]]:
        """``(source, message)`` of every input that failed, as the API reports them."""
        return [(name, str(exc)) for _, name, exc in self.errors]


def _source_name(x: object, index: int) -> str:
    if isinstance(x, (str, os.PathLike)):
        return str(x)
    if isinstance(x, Shape) and x.source:
        return str(x.source)
    return str(index)


def _build_one(x: ShapeLike, opts: dict[str, Any], gamma: float | None) -> Shape | BaseException:
    _building.batch = True
    try:
        shape = as_shape(x, **opts)
        if gamma is not None:
            # Fail here, by name, rather than inside the matching (and warm the gamma-sample cache).
            shape.gamma_samples(gamma)
    except (MedialmarkError, OSError, ValueError) as exc:
        return exc
    finally:
        _building.batch = False
    return shape


def build_shapes(
    items: Sequence[ShapeLike],
    shape_options: dict[str, Any] | None = None,
    *,
    gamma: float | None = None,
    names: Sequence[str] | None = None,
) -> BuiltShapes:
    """Build the Shape of every input (:func:`as_shape`); the ones that fail are collected.

    Nothing is raised or shown: an unusable input goes to ``errors`` and the rest are finished,
    and the warnings of the batch are recorded. Each caller reports them its own way (the API
    warns or raises, the command line prints one line per input). With ``gamma``, each shape is
    also gamma-sampled at it, so that a shape that cannot be fails here, by name (passing the
    shapes of a :class:`BuiltShapes` again checks them at another gamma).

    The inputs are built on one thread per core: mask decoding, tracing, the medial axis and the
    gamma-samples run in Rust with the GIL released, so threads overlap them (the Shape objects
    are made here, not pickled across processes). The warning filter is process-wide, so it is
    set once, here, around the whole batch; the warnings are then put in input order (by the
    input each names; the others last).

    Parameters
    ----------
    items
        Anything :func:`as_shape` accepts.
    shape_options
        Keyword arguments of :func:`as_shape`.
    gamma
        Also gamma-sample every shape at this gamma; None: do not.
    names
        The source name of each input (default: its path, its ``Shape.source`` or its index).
    """
    opts = dict(shape_options or {})
    workers = min(os.cpu_count() or 1, max(1, len(items)))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        if workers > 1 and len(items) > 8:
            with concurrent.futures.ThreadPoolExecutor(workers) as pool:
                results = list(pool.map(lambda x: _build_one(x, opts, gamma), items))
        else:
            results = [_build_one(x, opts, gamma) for x in items]
    sources = [
        str(names[i]) if names is not None else _source_name(x, i) for i, x in enumerate(items)
    ]
    order: dict[str, int] = {}
    for i, name in enumerate(sources):
        order.setdefault(name, i)

    def position(w: warnings.WarningMessage) -> tuple[int, str]:
        message = str(w.message)
        return order.get(message.split(": ", 1)[0], len(items)), message

    # The core's notes on dropped components are ComponentWarnings by now (_check_kept).
    kept = [w for w in caught if not _is_core_note(w)]
    built = BuiltShapes([], [], [], [], sorted(kept, key=position))
    for i, (name, got) in enumerate(zip(sources, results)):
        if isinstance(got, Shape):
            built.shapes.append(got)
            built.sources.append(name)
            built.kept.append(i)
        else:
            built.errors.append((i, name, got))
    return built
