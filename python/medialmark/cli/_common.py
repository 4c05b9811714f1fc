"""What every command shares: exit codes, one-line messages, and reading the inputs."""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

import medialmark as mm
from medialmark._api import _gamma_for_count, expand_inputs, skipped_note
from medialmark._inputs import OUTLINE_SUFFIXES, InputWarning, build_shapes
from medialmark.io import FORMATS
from medialmark.plot import Y_AXES, YAxis

EXIT_OK = 0
EXIT_ERROR = 1
EXIT_PARTIAL = 2
EXIT_INTERRUPTED = 130

#: Correspondence methods of ``--method`` (see :func:`medialmark.match`).
METHODS = ("medial", "xie_heng", "shape_context", "arclength")
#: The methods whose landmarks are gamma-samples (``--landmarks N`` sets their gamma).
GAMMA_METHODS = ("medial", "xie_heng")


class CliError(Exception):
    """An error reported as one line (``medialmark: error: <message>``) with exit status 1."""


#: Python words in library messages, and what the command line calls them.
_CLI_WORDS = (
    ("give a threshold to read", "give --threshold to read"),
    ("pass `threshold` or `label`", "give --threshold or --label"),
    ("n_landmarks", "--landmarks"),
)


def _eprint(kind: str, message: str) -> None:
    for python_words, cli_words in _CLI_WORDS:
        message = message.replace(python_words, cli_words)
    print(f"medialmark: {kind}: {message}", file=sys.stderr)


def _message(exc: BaseException) -> str:
    """One line for an exception: ``<file>: <reason>`` for OS errors, else its text.

    ``str(OSError)`` reads ``[Errno 2] cannot open X: ... (os error 2): 'X'``, naming the file
    twice and the error three times; here it is ``X: no such file``.
    """
    if isinstance(exc, OSError) and exc.filename is not None:
        if isinstance(exc, FileNotFoundError):
            reason = "no such file"
        elif exc.errno:
            reason = os.strerror(exc.errno).lower()
        else:
            reason = exc.strerror or str(exc)
        return f"{exc.filename}: {reason}"
    return str(exc) or type(exc).__name__


def _show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: Any = None,
    line: str | None = None,
) -> None:
    """``warnings.showwarning`` of the command line: ``medialmark: warning: <message>``."""
    _eprint("warning", str(message))


def _named(path: object, message: str) -> str:
    """``<path>: <message>`` unless the message already names the path."""
    p = str(path)
    return message if p in message else f"{p}: {message}"


def _expand_inputs(items: Sequence[str]) -> tuple[list[Path], list[tuple[str, str]]]:
    """Files, folders and globs (:func:`medialmark.expand_inputs`); one note on skipped files."""
    paths, bad, skipped = expand_inputs(items)
    if skipped:
        _eprint("warning", skipped_note(skipped))
    return paths, bad


def _shape_options(args: argparse.Namespace) -> dict[str, Any]:
    opts: dict[str, Any] = {}
    for key in ("threshold", "label", "smoothing"):
        value = getattr(args, key, None)
        if value is not None:
            opts[key] = value
    if getattr(args, "invert", False):
        opts["invert"] = True
    if getattr(args, "contour_samples", None) is not None:
        opts["samples"] = args.contour_samples
    return opts


#: More warnings of one kind (:class:`~medialmark._inputs.InputWarning`) than this are printed
#: as one line naming the first few inputs, so that they do not hide the error lines (masks
#: cropped tight to the shape touch the border one after another).
GROUP_WARNINGS = 3


def _print_input_warnings(messages: Sequence[Any]) -> None:
    """Print the warnings of a batch, those of a frequent kind grouped (:data:`GROUP_WARNINGS`)."""
    by_kind: dict[type, list[InputWarning]] = {}
    for m in messages:
        if isinstance(m, InputWarning):
            by_kind.setdefault(type(m), []).append(m)
    grouped = {k for k, ws in by_kind.items() if len(ws) > GROUP_WARNINGS}
    shown: set[type] = set()
    for m in messages:
        kind = type(m)
        if kind not in grouped:
            _eprint("warning", str(m))
        elif kind not in shown:
            shown.add(kind)
            ws = by_kind[kind]
            first = ", ".join(w.source for w in ws[:GROUP_WARNINGS])
            _eprint(
                "warning",
                f"{len(ws)} inputs: {kind.summary} ({first} and {len(ws) - GROUP_WARNINGS} more; "
                "every one is in summary.json)",
            )


#: The command-line option of each shape parameter the core names in its errors.
_OPTION_OF = {
    "samples": "--contour-samples",
    "gamma": "--gamma",
    "smoothing": "--smoothing",
    "threshold": "--threshold",
    "label": "--label",
}


def _refuse_a_bad_option(errors: Sequence[tuple[int, str, BaseException]]) -> None:
    """One usage error, naming the option, when every input failed on the same parameter.

    The core checks the parameters (one rule, one home) and names them in its own words
    (``invalid parameter `samples`: ...``); an option that is wrong for every input is the
    user's option, not a fault of each file.
    """
    messages = {str(exc).removeprefix(f"{name}: ") for _, name, exc in errors}
    if not errors or len(messages) != 1:
        return
    (message,) = messages
    match = re.match(r"invalid parameter `(\w+)`: (.*)", message)
    if match is None:
        return
    option = _OPTION_OF.get(match.group(1))
    if option is not None:
        raise CliError(f"{option}: {match.group(2)}")


def _load_shapes(
    items: Sequence[Any],
    opts: dict[str, Any],
    *,
    gamma: float | None,
    strict: bool,
    names: Sequence[str] | None = None,
    warned: list[str] | None = None,
) -> tuple[list[mm.Shape], list[str], list[tuple[str, str]]]:
    """:func:`medialmark._inputs.build_shapes` as the command line reports it.

    The warnings of the batch are printed in input order (each names its file; a frequent kind
    as one line, :func:`_print_input_warnings`) and appended to ``warned``, then each unusable
    input as one error line (``strict``: the first one is the error of the command), with OS
    errors worded by ``_message``; the rest are kept. Returns ``(shapes, names, failed)``.
    """
    built = build_shapes(items, opts, gamma=gamma, names=names)
    _refuse_a_bad_option(built.errors)
    _print_input_warnings([w.message for w in built.warnings])
    if warned is not None:
        warned.extend(str(w.message) for w in built.warnings)
    failed: list[tuple[str, str]] = []
    for _, name, exc in built.errors:
        msg = _message(exc)
        if strict:
            raise CliError(_named(name, msg)) from exc
        _eprint("error", _named(name, msg))
        failed.append((name, msg))
    return built.shapes, built.sources, failed


def _read_landmark_file(
    path: str, fmt: str | None, option: str | None
) -> tuple[np.ndarray, list[str] | None]:
    """``mm.read_landmarks``, with the format hint in command-line words (``option``)."""
    p = Path(path)
    if fmt is None and not p.is_dir() and p.suffix.lower().lstrip(".") not in FORMATS:
        hint = (
            f"give {option} {'|'.join(FORMATS)}"
            if option
            else "give it a .csv, .npz, .json or .tps suffix"
        )
        raise CliError(f"{p}: cannot tell the landmark format from the file name; {hint}")
    return mm.read_landmarks(p, fmt=fmt)


def _gamma_for_landmarks(
    args: argparse.Namespace,
    shapes: list[mm.Shape],
    names: list[str],
    failed: list[tuple[str, str]],
) -> tuple[list[mm.Shape], list[str], list[tuple[str, str]]]:
    """``--landmarks N``: set ``args.gamma`` (or ``args.samples``) and recheck the shapes at it."""
    n = args.landmarks
    if n < 3:
        raise CliError(f"--landmarks must be >= 3, got {n}")
    if args.method not in GAMMA_METHODS:
        args.samples = n if args.samples is None else args.samples
        return shapes, names, failed
    try:
        args.gamma = _gamma_for_count(shapes, n, label="--landmarks")
    except ValueError as exc:
        raise CliError(str(exc)) from exc
    # The shapes again, at that gamma: the ones it does not sample are reported and left out.
    shapes, names, more = _load_shapes(
        shapes, {}, gamma=args.gamma, strict=args.strict, names=names
    )
    return shapes, names, [*failed, *more]


def _short_names(paths: Sequence[str]) -> list[str]:
    """File names when they are unique, else the paths as given."""
    base = [Path(p).name for p in paths]
    return base if len(set(base)) == len(base) else list(paths)


# Which way the figures' y axis points (``--y-axis``; only the drawing, never a coordinate).
# Masks are pixel rows (y down), and so are ISBE/Cootes ``.pts`` files (annotations of images:
# IMM, ASM, ibug). Outline files hold x, y as digitised, which is y up wherever their origin is
# known (Momocs' CSV, R and tpsDig's exports), and TPS files are y up by the format's convention
# (tpsDig's origin is the image's bottom-left corner); _inputs reads an outline file as "x, y"
# with nothing tying it to a raster, so those are drawn y up.
_Y_UP_SUFFIXES = frozenset(OUTLINE_SUFFIXES | {".tps"})


def _y_axis_of_file(path: str | os.PathLike[str]) -> YAxis:
    """Return one input file's y direction by its suffix: up for outline and TPS files.

    Images, ``.pts`` files and folders of them, and files of any other suffix (read as images
    by their bytes) are down.
    """
    return "up" if Path(path).suffix.lower() in _Y_UP_SUFFIXES else "down"


def _y_axis_of_inputs(paths: Sequence[str | os.PathLike[str]]) -> YAxis:
    """One y direction for a batch: down when any input is an image (or no input), else up.

    A mask's figures are never turned over: a mixed folder of masks and outline files is drawn
    in the masks' image coordinates.
    """
    kinds = {_y_axis_of_file(p) for p in paths}
    return "up" if kinds == {"up"} else "down"


def _y_axis_of_dataset(name: str) -> YAxis:
    """``evaluate --dataset``: Momocs outlines are y up, the IMM cardiac contours image pixels."""
    return "up" if name.lower().replace("-", "_").startswith("momocs") else "down"


def _recorded_y_axis(path: Path) -> YAxis | None:
    """Return the y direction of a landmark file ``medialmark landmark`` wrote (its summary).

    Such a file keeps its inputs' coordinates whatever its format (a ``landmarks.tps`` of masks
    is y down, a ``pts/`` of Momocs outlines y up), so the summary beside it decides: its
    recorded ``y_axis``, else (an older summary) the rule of its ``sources``. None when there is
    no such summary naming the file among its outputs.
    """
    try:
        doc = json.loads((path.parent / "summary.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(doc, dict) or doc.get("command") != "landmark":
        return None
    outputs = doc.get("outputs")
    if not isinstance(outputs, list) or path.name not in {str(o).rstrip("/") for o in outputs}:
        return None
    params = doc.get("parameters")
    recorded = params.get("y_axis") if isinstance(params, dict) else None
    if recorded in Y_AXES:
        return recorded  # type: ignore[no-any-return]
    sources = doc.get("sources")
    if isinstance(sources, list) and sources:
        return _y_axis_of_inputs([str(s) for s in sources])
    return None


def _y_axis_of_landmark_file(path: str | os.PathLike[str], fmt: str | None) -> YAxis:
    """``model``'s y direction: the landmark run's (:func:`_recorded_y_axis`), else the format's.

    TPS is y up (tpsDig), ``.pts`` and medialmark's own csv/npz/json are down (image
    coordinates, as the figures always drew them).
    """
    p = Path(path)
    recorded = _recorded_y_axis(p)
    if recorded is not None:
        return recorded
    kind = (fmt or ("pts" if p.is_dir() else p.suffix.lstrip("."))).lower()
    return "up" if kind == "tps" else "down"


def _y_axis(args: argparse.Namespace, default: YAxis) -> YAxis:
    """``--y-axis`` when given, else ``default`` (the inputs' own)."""
    given = getattr(args, "y_axis", None)
    return default if given is None else given
