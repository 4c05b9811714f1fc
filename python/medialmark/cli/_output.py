"""Writing the outputs: the staging folder, CSV and JSON text, landmark files and figures."""

from __future__ import annotations

import csv
import io
import json
import os
import re
import shutil
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

import medialmark as mm
from medialmark.cli._common import CliError, _eprint
from medialmark.io import atomic_write

LANDMARK_FILES = ("landmarks.csv", "landmarks.npz", "landmarks.json", "landmarks.tps")


def _write_text(path: Path, text: str) -> None:
    atomic_write(path, text)


def _pts_names(names: Sequence[str]) -> list[str]:
    stems = [re.sub(r'[/\\:*?"<>|\s]+', "_", Path(n).stem) or "shape" for n in names]
    if len(set(stems)) != len(stems):
        stems = [f"{i:04d}_{s}" for i, s in enumerate(stems)]
    return stems


@contextmanager
def _staging(out: Path) -> Iterator[Path]:
    """Yield a hidden folder inside ``out``; its entries replace those of ``out`` on success."""
    out.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".medialmark-", suffix=".tmp", dir=out))
    try:
        yield tmp
        umask = os.umask(0)
        os.umask(umask)
        for path in tmp.rglob("*"):  # mkstemp files are 0600; give them the usual permissions
            if path.is_file():
                path.chmod(0o666 & ~umask)
        for entry in sorted(tmp.iterdir()):
            dest = out / entry.name
            if entry.is_dir() and dest.is_dir():
                shutil.rmtree(dest)
            os.replace(entry, dest)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _write_all_formats(
    stage: Path, points: np.ndarray, names: Sequence[str], reflected: np.ndarray | None = None
) -> list[str]:
    for f in LANDMARK_FILES:
        mm.write_landmarks(stage / f, points, list(names), reflected=reflected)
    mm.write_landmarks(stage / "pts", points, _pts_names(names), fmt="pts")
    return [*LANDMARK_FILES, "pts/"]


def _cell(x: object) -> object:
    """Return a CSV cell: numbers as plain numbers (numpy 2 scalars repr as ``np.float64(...)``)."""
    if isinstance(x, (bool, np.bool_)):
        return int(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return repr(float(x))
    return x


def _csv_text(rows: Sequence[Sequence[object]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    for r in rows:
        w.writerow([_cell(x) for x in r])
    return buf.getvalue()


def _costs_csv(costs: np.ndarray, names: Sequence[str], rows_of: Iterable[int]) -> str:
    """One row per computed cost row (all shapes for the exact reference choice)."""
    rows: list[list[object]] = [["shape", *names]]
    rows += [[names[i], *(float(c) for c in row)] for i, row in zip(rows_of, costs)]
    return _csv_text(rows)


def _json(obj: Any) -> str:
    return json.dumps(obj, indent=2, allow_nan=False, default=_jsonable) + "\n"


def _jsonable(x: Any) -> Any:
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, Path):
        return str(x)
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")


def _report_module() -> Any:
    """``medialmark.report``, after checking that matplotlib is there (for ``--report``)."""
    from medialmark import report

    _plot_module("without --report")
    return report


def _plot_module(instead: str = "with --no-plot") -> Any:
    """``medialmark.plot``, failing early when matplotlib is missing.

    The error says how to install it, or how to run the command without figures (``instead``).
    """
    from medialmark import plot

    try:
        plot._pyplot()
    except ImportError as exc:
        raise CliError(f"{exc}; or run {instead}") from exc
    return plot


def _close(fig: Any) -> None:
    import matplotlib.pyplot as plt

    if hasattr(fig, "savefig"):
        plt.close(fig)
    elif hasattr(fig, "figure"):
        plt.close(fig.figure)


def _figure(plot: Any, name: str, *args: Any, **kwargs: Any) -> bool:
    """Call ``plot.<name>`` if that function exists; tell the user when it does not."""
    fn = getattr(plot, name, None)
    if fn is None:
        _eprint(
            "warning", f"this medialmark has no plot.{name}; figure {kwargs.get('save')} skipped"
        )
        return False
    _close(fn(*args, **kwargs))
    return True
