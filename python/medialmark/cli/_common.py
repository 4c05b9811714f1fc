"""What every command shares: exit codes, one-line messages, and reading the inputs."""

from __future__ import annotations

import argparse
import concurrent.futures
import os
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

import medialmark as mm
from medialmark._api import _build_one, _gamma_for_count, expand_inputs, skipped_note
from medialmark.io import FORMATS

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


def _load_shapes(
    paths: Sequence[Path],
    opts: dict[str, Any],
    *,
    gamma: float,
    strict: bool,
) -> tuple[list[mm.Shape], list[str], list[tuple[str, str]]]:
    """Build a Shape from every path; report each unusable one on stderr and keep going.

    The paths are read on one thread per core (the Rust core releases the GIL); the warnings of
    the batch are recorded together and printed afterwards in input order (each names its file).
    Each input is built by the library's ``_build_one``. The batch is not
    ``_api._build_shapes``: that one silences the warnings and keeps only ``str(exc)`` of a
    failure, where the command line prints the warnings and words OS errors itself (``_message``).
    """

    def build(p: Path) -> mm.Shape | BaseException:
        return _build_one(p, opts, gamma)  # the library's per-input build, errors returned

    workers = min(os.cpu_count() or 1, max(1, len(paths)))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        if workers > 1 and len(paths) > 8:
            with concurrent.futures.ThreadPoolExecutor(workers) as pool:
                results = list(pool.map(build, paths))
        else:
            results = [build(p) for p in paths]
    order = {str(p): i for i, p in enumerate(paths)}

    def position(message: str) -> int:
        head = message.split(": ", 1)[0]
        return order.get(head, len(paths))

    for w in sorted(caught, key=lambda w: (position(str(w.message)), str(w.message))):
        _eprint("warning", str(w.message))
    shapes: list[mm.Shape] = []
    names: list[str] = []
    failed: list[tuple[str, str]] = []
    for p, got in zip(paths, results):
        if not isinstance(got, mm.Shape):
            msg = _message(got)
            if strict:
                raise CliError(_named(p, msg)) from got
            _eprint("error", _named(p, msg))
            failed.append((str(p), msg))
            continue
        shapes.append(got)
        names.append(str(p))
    return shapes, names, failed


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
    keep: list[mm.Shape] = []
    kept: list[str] = []
    failed = list(failed)
    for shape, name in zip(shapes, names):
        try:
            shape.gamma_samples(args.gamma)
        except (mm.MedialmarkError, ValueError) as exc:
            if args.strict:
                raise CliError(_named(name, _message(exc))) from exc
            _eprint("error", _named(name, _message(exc)))
            failed.append((name, _message(exc)))
            continue
        keep.append(shape)
        kept.append(name)
    return keep, kept, failed


def _short_names(paths: Sequence[str]) -> list[str]:
    """File names when they are unique, else the paths as given."""
    base = [Path(p).name for p in paths]
    return base if len(set(base)) == len(base) else list(paths)
