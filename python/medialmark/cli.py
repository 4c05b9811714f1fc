"""The ``medialmark`` command line.

Commands: ``landmark`` (groupwise landmarks of many shapes), ``match`` (two shapes), ``model``
(a point distribution model of landmark files), ``evaluate`` (the Table 1 comparison of medial
landmarks, the paper's method, even arc length and human landmarks) and ``demo`` (the whole path
on built-in synthetic shapes). ``--pose`` and ``--reflection`` (``landmark``, ``match``,
``evaluate``) are :func:`medialmark.match`'s ``pose`` and ``reflection``.

Exit status: 0 when everything worked, 1 on an error (nothing usable, bad arguments, unreadable
landmark file, ...), 2 when some inputs failed but the rest were processed (``landmark``,
``evaluate``), 130 when interrupted. Errors are one line on stderr,
``medialmark: error: <file>: <message>``, never a traceback.

Outputs are first written into a hidden staging folder inside ``--out`` and moved into place only
when the command succeeds, so an interrupted or failed run leaves no partial files behind.

``cli.main(argv) -> int`` runs the command line in-process.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import csv
import io
import json
import math
import os
import re
import shutil
import sys
import tempfile
import time
import warnings
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

import medialmark as mm
from medialmark._api import _gamma_for_count, expand_inputs, skipped_note
from medialmark.io import FORMATS, atomic_write, package_version
from medialmark.quality import Quality, assess_landmarks

__all__ = ["EXIT_ERROR", "EXIT_INTERRUPTED", "EXIT_OK", "EXIT_PARTIAL", "main"]

EXIT_OK = 0
EXIT_ERROR = 1
EXIT_PARTIAL = 2
EXIT_INTERRUPTED = 130

#: Correspondence methods of ``--method`` (see :func:`medialmark.match`).
METHODS = ("medial", "xie_heng", "shape_context", "arclength")
#: The methods whose landmarks are gamma-samples (``--landmarks N`` sets their gamma).
GAMMA_METHODS = ("medial", "xie_heng")

LANDMARK_FILES = ("landmarks.csv", "landmarks.npz", "landmarks.json", "landmarks.tps")


class CliError(Exception):
    """An error reported as one line (``medialmark: error: <message>``) with exit status 1."""


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------


#: Python words in library messages, and what the command line calls them.
_CLI_WORDS = (
    ("(threshold= in Python, --threshold on the command line)", "(--threshold)"),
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


def _write_text(path: Path, text: str) -> None:
    atomic_write(path, text)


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
    """

    def build(p: Path) -> mm.Shape | Exception:
        try:
            shape = mm.as_shape(p, **opts)
            shape.gamma_samples(gamma)  # fail here, by name, rather than inside the matching
        except (mm.MedialmarkError, OSError, ValueError) as exc:
            return exc
        return shape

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
        if isinstance(got, Exception):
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


def _write_all_formats(stage: Path, points: np.ndarray, names: Sequence[str]) -> list[str]:
    for f in LANDMARK_FILES:
        mm.write_landmarks(stage / f, points, list(names))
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


def _executor(scheduler: str | None) -> tuple[Any, Any]:
    """Connect to the Dask scheduler of ``--scheduler ADDRESS``: (client, executor) or Nones."""
    if not scheduler:
        return None, None
    try:
        from distributed import Client
    except ImportError as exc:
        raise CliError(
            "--scheduler needs Dask's distributed package: pip install 'medialmark[dask]'"
        ) from exc
    try:
        client = Client(scheduler, timeout=30)  # type: ignore[no-untyped-call]
    except (OSError, TimeoutError) as exc:
        raise CliError(f"cannot connect to the Dask scheduler at {scheduler}: {exc}") from exc
    return client, client.get_executor()  # type: ignore[no-untyped-call]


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


def _quality(lm: mm.Landmarks, points: np.ndarray) -> Quality:
    """Quality flags of ``points`` (the landmarks of ``lm``, possibly slid along the outlines)."""
    return assess_landmarks(lm, points)


def _report_module() -> Any:
    """``medialmark.report``, after checking that matplotlib is there (for ``--report``)."""
    from medialmark import report

    _plot_module()
    return report


def _plot_module() -> Any:
    from medialmark import plot

    plot._pyplot()  # fail early (ImportError) when matplotlib is missing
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


def _measures(model: mm.ShapeModel, points: np.ndarray, args: argparse.Namespace) -> dict[str, Any]:
    s_count = points.shape[0]
    c, cse = mm.compactness(model)
    cl, clse = mm.compactness(model, per_landmark=True)
    g, gse = mm.generalization(points, args.modes) if s_count >= 3 else (np.zeros(0), np.zeros(0))
    sp, spse = mm.specificity(points, args.modes, n_samples=args.n_samples, seed=args.seed)
    m_max = len(c) if args.modes is None else min(args.modes, len(c))
    return {
        "compactness": (c[:m_max], cse[:m_max]),
        "compactness_per_landmark": (cl[:m_max], clse[:m_max]),
        "generalization": (g, gse),
        "specificity": (sp, spse),
    }


def _measures_csv(meas: dict[str, Any]) -> str:
    n = max(len(v[0]) for v in meas.values())
    keys = list(meas)
    rows: list[list[object]] = [["M", *[f"{k}{s}" for k in keys for s in ("", "_se")]]]
    for m in range(n):
        row: list[object] = [m + 1]
        for k in keys:
            vals, se = meas[k]
            row += [float(vals[m]), float(se[m])] if m < len(vals) else ["", ""]
        rows.append(row)
    return _csv_text(rows)


def _curve_json(meas: dict[str, Any]) -> dict[str, Any]:
    return {
        k: {"values": list(map(float, v)), "se": list(map(float, s))} for k, (v, s) in meas.items()
    }


# --------------------------------------------------------------------------------------------
# commands
# --------------------------------------------------------------------------------------------


def _cmd_landmark(args: argparse.Namespace) -> int:
    if args.slide and args.method == "shape_context":
        raise CliError(
            "--slide needs landmarks in contour order, which --method shape_context does not keep"
        )
    out = Path(args.out)
    report = _report_module() if args.report else None
    clock = time.perf_counter()
    timings: dict[str, float] = {}
    paths, bad = _expand_inputs(args.inputs)
    if bad and args.strict:
        raise CliError(_named(bad[0][0], bad[0][1]))
    for item, msg in bad:
        _eprint("error", _named(item, msg))
    opts = _shape_options(args)
    gamma = 1 / 3 if args.gamma is None else args.gamma
    shapes, names, failed = _load_shapes(paths, opts, gamma=gamma, strict=args.strict)
    failed = [*bad, *failed]
    if args.landmarks is not None and len(shapes) >= 2:
        shapes, names, failed = _gamma_for_landmarks(args, shapes, names, failed)
    args.gamma = gamma if args.gamma is None else args.gamma
    if len(shapes) < 2:
        raise CliError(f"need at least 2 usable shapes, got {len(shapes)} of {len(paths)} inputs")
    timings["reading shapes"] = time.perf_counter() - clock
    client, executor = _executor(args.scheduler)
    try:
        lm = mm.landmark(
            shapes,
            gamma=args.gamma,
            method=args.method,
            samples=args.samples,
            unmatched="drop" if args.drop_unmatched else "interpolate",
            strict=args.strict,
            reference=args.reference,
            candidates=args.candidates,
            pose=args.pose,
            reflection=args.reflection,
            executor=executor,
            progress=None,
        )
    finally:
        if client is not None:
            client.close()
    timings["landmarking"] = time.perf_counter() - clock - sum(timings.values())
    points = lm.points
    slid: dict[str, Any] | None = None
    if args.slide:
        try:
            sl = mm.slide_semilandmarks(lm, criterion=args.slide)
        except ValueError as exc:
            found = re.match(r"shape (\d+)", str(exc))
            where = f"{lm.sources[int(found.group(1))]}: " if found else ""
            raise CliError(f"sliding: {where}{exc}") from exc
        points = sl.points
        slid = {
            "criterion": sl.criterion,
            "iterations": sl.iterations,
            "converged": sl.converged,
            "closest": sl.closest,
            "objective": [float(sl.objective[0]), float(sl.objective[-1])],
        }
        timings["sliding"] = time.perf_counter() - clock - sum(timings.values())
    short = _short_names(names)
    quality = _quality(lm, points)
    for k in quality.flagged_indices:
        _eprint("warning", f"shape {k} ({names[k]}): " + "; ".join(quality.reasons(k)))
    quality_doc = quality.to_dict()
    for rec in quality_doc["shapes"]:
        rec["name"] = short[rec["index"]]
    plot = _plot_module() if args.plot else None
    with _staging(out) as stage:
        written = _write_all_formats(stage, points, short)
        _write_text(stage / "costs.csv", _costs_csv(lm.costs, short, lm.cost_rows))
        written.append("costs.csv")
        if plot is not None:
            if _figure(
                plot,
                "plot_landmarks",
                points,
                save=stage / "landmarks.png",
                title=f"{lm.n_shapes} shapes, {lm.n_landmarks} landmarks ({args.method}"
                + (f", slid: {args.slide})" if args.slide else ")"),
            ):
                written.append("landmarks.png")
            pages = plot.plot_all_landmarks(
                ([sh.contour for sh in lm.shapes], points, quality),
                stage / "landmarks.png",
                names=short,
                reference=lm.reference,
            )
            written += [p.name for p in pages]
            shown = list(range(min(len(shapes), 16)))
            _close(
                plot.plot_gallery(
                    [shapes[i] for i in shown],
                    titles=[short[i] for i in shown],
                    gamma=args.gamma,
                    save=stage / "shapes.png",
                )
            )
            written.append("shapes.png")
            r = lm.reference
            other = 1 if r == 0 else 0
            m = mm.match(
                shapes[r],
                shapes[other],
                gamma=args.gamma,
                method=args.method,
                samples=args.samples,
                pose=args.pose,
                reflection=args.reflection,
            )
            if _figure(
                plot,
                "plot_match",
                m,
                shapes[r],
                shapes[other],
                save=stage / "match.png",
                title=f"{short[r]} (reference) -> {short[other]}",
            ):
                written.append("match.png")
        summary = {
            "medialmark_version": package_version(),
            "command": "landmark",
            "n_shapes": lm.n_shapes,
            "n_landmarks": lm.n_landmarks,
            "sources": names,
            "names": short,
            "reference": {"index": lm.reference, "source": names[lm.reference]},
            "cost_rows": len(lm.cost_rows),
            "matched_fraction": float(np.mean(lm.matched)),
            "failed": [{"source": s, "message": m} for s, m in failed],
            "sliding": slid,
            "quality": quality_doc,
            "parameters": {
                "gamma": args.gamma,
                "landmarks": args.landmarks,
                "method": args.method,
                "pose": args.pose,
                "reflection": args.reflection,
                "slide": args.slide,
                "samples": args.samples,
                "unmatched": "drop" if args.drop_unmatched else "interpolate",
                "strict": args.strict,
                "reference": args.reference,
                "candidates": args.candidates,
                "scheduler": args.scheduler,
                "shape_options": opts,
            },
            "outputs": [*written, "summary.json"],
        }
        if report is not None:
            timings["writing"] = time.perf_counter() - clock - sum(timings.values())
            report.landmarks_report(
                lm,
                stage / "report.html",
                points=points,
                quality=quality,
                names=short,
                failed=failed,
                title=f"medialmark landmark: {lm.n_shapes} shapes",
                inputs={"inputs": " ".join(args.inputs), "files found": len(paths)},
                parameters=summary["parameters"],
                timings=timings,
            )
            summary["outputs"] = [*written, "report.html", "summary.json"]
        _write_text(stage / "summary.json", _json(summary))
    print(
        f"medialmark landmark: {lm.n_shapes} shapes x {lm.n_landmarks} landmarks "
        f"(reference {short[lm.reference]}), wrote {out}/"
        + (f"; {len(failed)} input(s) failed" if failed else "")
    )
    return EXIT_PARTIAL if failed else EXIT_OK


def _degrees(radians: float) -> float:
    """Return ``radians`` in degrees, in (-180, 180] (``0.0``, never ``-0.0``)."""
    deg = -((-math.degrees(radians) + 180.0) % 360.0 - 180.0)
    return deg + 0.0


def _cmd_match(args: argparse.Namespace) -> int:
    opts = _shape_options(args)
    shapes = []
    for p in (args.a, args.b):
        try:
            shapes.append(mm.as_shape(p, **opts))
        except (mm.MedialmarkError, OSError, ValueError) as exc:
            raise CliError(_named(p, _message(exc))) from exc
    a, b = shapes
    m = mm.match(
        a,
        b,
        gamma=args.gamma,
        method=args.method,
        samples=args.samples,
        pose=args.pose,
        reflection=args.reflection,
    )
    pa, pb = np.asarray(m.points_a), np.asarray(m.points_b)
    print(
        f"pairs: {len(pa)}  cost: {m.cost:.6g}  rotation: {_degrees(m.rotation):.1f} deg"
        + ("  mirrored" if m.reflected else "")
    )
    if args.out:
        rows: list[list[object]] = [["pair", "index_a", "index_b", "xa", "ya", "xb", "yb"]]
        ia, ib = np.asarray(m.indices_a), np.asarray(m.indices_b)
        for k in range(len(pa)):
            rows.append(
                [
                    k,
                    int(ia[k]),
                    int(ib[k]),
                    float(pa[k, 0]),
                    float(pa[k, 1]),
                    float(pb[k, 0]),
                    float(pb[k, 1]),
                ]
            )
        _write_text(Path(args.out), _csv_text(rows))
    if args.plot:
        plot = _plot_module()
        _figure(
            plot,
            "plot_match",
            m,
            a,
            b,
            save=Path(args.plot),
            title=f"{Path(args.a).name} -> {Path(args.b).name}",
        )
    return EXIT_OK


def _cmd_model(args: argparse.Namespace) -> int:
    from medialmark.evaluate import UNITS

    points, _names = _read_landmark_file(args.landmarks, args.format, "--format")
    if points.shape[0] < 2:
        raise CliError(f"{args.landmarks}: a model needs at least 2 shapes, got {points.shape[0]}")
    model = mm.ShapeModel.fit(points, n_modes=args.modes)
    meas = _measures(model, points, args)
    plot = None if args.no_plot else _plot_module()
    out = Path(args.out)
    with _staging(out) as stage:
        model.save(stage / "model.npz")
        doc = {
            "medialmark_version": package_version(),
            "source": str(args.landmarks),
            "n_shapes": model.n_shapes,
            "n_landmarks": model.n_landmarks,
            "n_modes": model.n_modes,
            "variances": model.variances.tolist(),
            "total_variance": model.total_variance,
            "explained_variance_ratio": model.explained_variance_ratio.tolist(),
            "units": UNITS,
            "specificity_samples": args.n_samples,
            "seed": args.seed,
            "measures": _curve_json(meas),
        }
        _write_text(stage / "measures.json", _json(doc))
        _write_text(stage / "measures.csv", _measures_csv(meas))
        if plot is not None:
            _figure(
                plot, "plot_modes", model, n_modes=min(3, model.n_modes), save=stage / "modes.png"
            )
            curves = {"model": {k: meas[k] for k in ("generalization", "specificity")}}
            curves["model"]["compactness"] = meas["compactness"]
            _figure(plot, "plot_measures", curves, save=stage / "measures.png")
    print(
        f"medialmark model: {model.n_shapes} shapes x {model.n_landmarks} landmarks, "
        f"{model.n_modes} modes (first: {model.explained_variance_ratio[0]:.1%} of the variance); "
        f"wrote {out}/"
    )
    return EXIT_OK


def _dataset(name: str) -> tuple[list[np.ndarray], list[str], np.ndarray | None, dict[str, Any]]:
    """Outlines, names, human landmarks and default shape options of a shared data set."""
    from medialmark import datasets

    def edge(outlines: Sequence[np.ndarray]) -> float:
        # Smoothing rule fixed in advance (not tuned on the results): one mean polygon edge.
        return float(
            np.mean([np.mean(np.linalg.norm(np.roll(o, -1, 0) - o, axis=1)) for o in outlines])
        )

    key = name.lower().replace("-", "_")
    if key in ("imm_cardiac_lv", "imm_cardiac_lv:endo", "imm_cardiac_lv:epi", "imm", "cardiac"):
        contour = key.split(":")[1] if ":" in key else "endo"
        c = datasets.load_imm_cardiac(contour)
        return (
            c.outlines,
            c.names,
            np.stack(c.outlines),
            {"samples": 1024, "smoothing": edge(c.outlines)},
        )
    if key.startswith("momocs"):
        set_name = key.split(":", 1)[1] if ":" in key else key.partition("_")[2] or "hearts"
        s = datasets.load_momocs(set_name)
        human = np.stack([o[i] for o, i in zip(s.outlines, s.landmarks)]) if s.landmarks else None
        return s.outlines, s.names, human, {"samples": 1024, "smoothing": edge(s.outlines)}
    raise CliError(
        f"unknown dataset {name!r} "
        "(use imm_cardiac_lv[:endo|:epi] or momocs:<set>, e.g. momocs:hearts)"
    )


def _human_for(path: str, names: Sequence[str], n_inputs: int) -> np.ndarray:
    pts, file_names = _read_landmark_file(path, None, None)
    if file_names is not None:
        index: dict[str, int] = {}
        for i, n in enumerate(file_names):
            index.setdefault(n, i)
            index.setdefault(Path(n).stem, i)
        order: list[int] = []
        for n in names:
            hit = index.get(n, index.get(Path(n).name, index.get(Path(n).stem)))
            if hit is None:
                break
            order.append(hit)
        if len(order) == n_inputs:
            return np.asarray(pts[order])
    if pts.shape[0] != n_inputs:
        raise CliError(
            f"{path}: {pts.shape[0]} landmark sets for {n_inputs} inputs "
            "(and the names do not match them)"
        )
    return np.asarray(pts)


def _write_table(stage: Path, table: Any, plot: Any) -> list[str]:
    written = ["table1.md", "table1.json"]
    _write_text(stage / "table1.md", table.to_markdown())
    _write_text(stage / "table1.json", table.to_json())
    if plot is not None:
        if _figure(
            plot, "plot_measures", table.curves(), save=stage / "measures.png", per_landmark=True
        ):
            written.append("measures.png")
        for key, r in table.results.items():
            if r.model.n_modes >= 1 and _figure(
                plot,
                "plot_modes",
                r.model,
                n_modes=min(3, r.model.n_modes),
                save=stage / f"modes_{key}.png",
            ):
                written.append(f"modes_{key}.png")
    return written


def _evaluate_report(
    report: Any,
    path: Path,
    table: Any,
    items: Sequence[Any],
    names: Sequence[str],
    opts: dict[str, Any],
    failed: Sequence[tuple[str, str]],
    seconds: float,
    args: argparse.Namespace,
) -> None:
    """Write the ``evaluate --report`` page: the medial landmarks on every shape, the curves."""
    med = table.results["medial"]
    used: list[Any] = []
    left = iter(zip(names, items))
    for source in table.sources:  # the shapes compare_models kept, in input order
        used.append(next(x for n, x in left if n == source))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # reported when compare_models read them
        contours = [mm.as_shape(x, **opts).contour for x in used]
    report.write_report(
        path,
        contours=contours,
        points=med.points,
        names=_short_names(table.sources),
        reference=med.reference,
        model=med.model,
        table=table,
        failed=failed,
        title=f"medialmark evaluate: {table.parameters.get('dataset') or 'shapes'}",
        inputs={"inputs": " ".join(args.inputs) or args.dataset},
        parameters=table.parameters,
        timings={"models and measures": seconds},
    )


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from medialmark.evaluate import compare_models

    if not args.inputs and not args.dataset:
        raise CliError("give INPUT files/folders or --dataset")
    opts = _shape_options(args)
    bad: list[tuple[str, str]] = []
    human = None
    if args.dataset:
        inputs, names, human, defaults = _dataset(args.dataset)
        opts = {**defaults, **opts}
        dataset = args.dataset
        items: list[Any] = list(inputs)
    else:
        paths, bad = _expand_inputs(args.inputs)
        for item, msg in bad:
            _eprint("error", _named(item, msg))
        items = list(paths)
        names = [str(p) for p in paths]
        dataset = ", ".join(args.inputs) if len(args.inputs) <= 2 else f"{len(paths)} files"
    if args.human:
        human = _human_for(args.human, names, len(items))
    if args.no_human:
        human = None
    plot = None if args.no_plot else _plot_module()
    report = _report_module() if args.report else None
    clock = time.perf_counter()
    table = compare_models(
        items,
        human_landmarks=human,
        gamma=args.gamma,
        max_modes=args.max_modes,
        n_samples=args.n_samples,
        seed=args.seed,
        progress=None,
        shape_options=opts,
        names=names,
        dataset=dataset,
        slide=args.slide,
        pose=args.pose,
        reflection=args.reflection,
    )
    for src, msg in table.failed:
        _eprint("error", _named(src, msg))
    failed = [*bad, *table.failed]
    out = Path(args.out)
    seconds = time.perf_counter() - clock
    with _staging(out) as stage:
        _write_table(stage, table, plot)
        if report is not None:
            _evaluate_report(
                report, stage / "report.html", table, items, names, opts, failed, seconds, args
            )
    print(table.to_markdown())
    print(
        f"medialmark evaluate: wrote {out}/"
        + (f"; {len(failed)} input(s) failed" if failed else "")
    )
    return EXIT_PARTIAL if failed else EXIT_OK


def _cmd_demo(args: argparse.Namespace) -> int:
    from medialmark.evaluate import compare_models

    out = Path(args.out)
    families = {
        "hand": mm.synthetic.hands(args.count, seed=args.seed),
        "kidney": mm.synthetic.kidneys(args.count, seed=args.seed),
    }
    plot = None if args.no_plot else _plot_module()
    summary: dict[str, Any] = {"medialmark_version": package_version(), "families": {}}
    with _staging(out) as stage:
        for name, outlines in families.items():
            shapes = [mm.Shape.from_points(o) for o in outlines]
            rows = []
            lines: list[list[object]] = [["shape", "sample", "contour_index", "x", "y", "lfs"]]
            for i, s in enumerate(shapes):
                idx = s.gamma_samples(args.gamma)
                c, lfs = s.contour, s.lfs
                for k, j in enumerate(idx):
                    lines.append([f"{name}{i}", k, j, c[j, 0], c[j, 1], lfs[j]])
                rows.append(
                    {
                        "shape": f"{name}{i}",
                        "contour_points": len(c),
                        "area": s.area,
                        "perimeter": s.perimeter,
                        "endings": len(s.medial_axis.endings),
                        "junctions": len(s.medial_axis.junctions),
                        "gamma_samples": len(idx),
                        "lfs_min": float(np.min(s.lfs)),
                        "lfs_median": float(np.median(s.lfs)),
                    }
                )
            _write_text(stage / f"{name}_gamma_samples.csv", _csv_text(lines))
            # groupwise landmarks, every format
            lm = mm.landmark(shapes, gamma=args.gamma, progress=None)
            names = [f"{name}{i}" for i in range(len(shapes))]
            fam = stage / name
            fam.mkdir()
            _write_all_formats(fam, lm.points, names)
            _write_text(fam / "costs.csv", _costs_csv(lm.costs, names, lm.cost_rows))
            # model and the Table-1 comparison
            model = mm.ShapeModel.fit(lm.points)
            model.save(fam / "model.npz")
            table = compare_models(
                shapes,
                gamma=args.gamma,
                n_samples=args.n_samples,
                seed=args.seed,
                names=names,
                dataset=f"synthetic {name}s",
            )
            _write_table(fam, table, plot)
            if plot is not None:
                _close(
                    plot.plot_gallery(
                        shapes,
                        titles=[f"{name} {i}" for i in range(len(shapes))],
                        gamma=args.gamma,
                        save=stage / f"{name}_medial_axes.png",
                    )
                )
                _figure(
                    plot,
                    "plot_landmarks",
                    lm.points,
                    save=fam / "landmarks.png",
                    title=f"{name}s: {lm.n_landmarks} landmarks",
                )
                r = lm.reference
                o = 1 if r == 0 else 0
                _figure(
                    plot,
                    "plot_match",
                    mm.match(shapes[r], shapes[o], gamma=args.gamma),
                    shapes[r],
                    shapes[o],
                    save=fam / "match.png",
                    title=f"{names[r]} (reference) -> {names[o]}",
                )
            summary["families"][name] = {
                "shapes": rows,
                "n_landmarks": lm.n_landmarks,
                "reference": lm.reference,
                "model_modes": model.n_modes,
                "variances_mode_1_3": model.variances[:3].tolist(),
                "table1": {k: r.to_dict() for k, r in table.results.items()},
            }
            summary[name] = rows  # the original demo's per-shape list, kept for compatibility
        _write_text(stage / "summary.json", _json(summary))
    print(
        f"medialmark demo: wrote {out}/ (summary.json, *_gamma_samples.csv, hand/ and kidney/: "
        "landmarks in every format, costs.csv, model.npz, table1.md/json"
        + (")" if args.no_plot else ", figures)")
    )
    return EXIT_OK


# --------------------------------------------------------------------------------------------
# parser
# --------------------------------------------------------------------------------------------


def _add_shape_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("reading shapes")
    g.add_argument("--threshold", type=float, help="mask threshold (grey images; default: Otsu)")
    g.add_argument("--label", type=int, help="use the pixels of this value as the foreground")
    g.add_argument("--invert", action="store_true", help="the foreground is dark")
    g.add_argument(
        "--smoothing", type=float, help="Gaussian smoothing of the outline (input units)"
    )
    g.add_argument(
        "--contour-samples", type=int, help="dense contour points per shape (default 1024)"
    )


def _add_pose_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--pose",
        choices=("auto", "fixed"),
        default="auto",
        help="auto: estimate each shape's rotation (results do not depend on the shapes' poses); "
        "fixed: the shapes are pre-aligned, compare them as given (default: %(default)s)",
    )
    p.add_argument("--reflection", action="store_true", help="also match mirror images")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="medialmark",
        description="Automatic landmarks and shape models of 2D shapes from the medial axis "
        "(Xie & Heng, MICCAI 2005).",
        epilog="Exit status: 0 ok, 1 error, 2 some inputs failed (the rest were processed).",
    )
    p.add_argument("--version", action="version", version=f"medialmark {mm.__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    gamma_help = "gamma of the gamma-samples (default: 1/3)"
    method_help = (
        "correspondence method: medial (default), xie_heng (the paper as published), "
        "shape_context, arclength (baselines)"
    )

    lp = sub.add_parser(
        "landmark",
        help="groupwise landmarks of many shapes",
        description="Groupwise landmarks of masks / outline files. INPUT: files, folders (every "
        "image or outline file inside, sorted) or glob patterns. Writes landmarks.{csv,npz,json,"
        "tps}, pts/, costs.csv and summary.json (and figures with --plot) to --out. Unusable "
        "inputs are reported on stderr and in summary.json; the rest are processed.",
        epilog="Exit status: 0 all inputs ok, 1 error (e.g. fewer than 2 usable shapes), "
        "2 some inputs failed.",
    )
    lp.add_argument("inputs", nargs="+", metavar="INPUT")
    lp.add_argument("--out", required=True, help="output folder")
    count = lp.add_mutually_exclusive_group()
    count.add_argument("--gamma", type=float, help=gamma_help)
    count.add_argument(
        "--landmarks",
        type=int,
        metavar="N",
        help="about N landmarks instead of a gamma: the gamma whose median gamma-sample count "
        "over the shapes is closest to N (L is the reference's count; exactly N for the "
        "baseline methods)",
    )
    lp.add_argument("--method", choices=METHODS, default="medial", help=method_help)
    _add_pose_options(lp)
    lp.add_argument("--samples", type=int, help="samples per shape of the baseline methods")
    lp.add_argument(
        "--drop-unmatched",
        action="store_true",
        help="keep only landmarks matched on every shape (default: interpolate)",
    )
    lp.add_argument("--strict", action="store_true", help="stop at the first unusable input")
    lp.add_argument(
        "--reference",
        choices=("auto", "exact", "sampled"),
        default="auto",
        help="how the reference is chosen: from all pairs (exact), by a medoid search from a "
        "seeded sample (sampled), or exact up to 500 shapes (auto, the default)",
    )
    lp.add_argument(
        "--candidates", type=int, default=16, help="shapes per round of the sampled search"
    )
    lp.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="compute the matches on a running Dask cluster (e.g. tcp://host:8786)",
    )
    lp.add_argument(
        "--slide",
        choices=("procrustes", "bending"),
        help="then slide the landmarks along the outlines as semilandmarks, minimising this "
        "criterion (default: no sliding; see medialmark.semilandmarks)",
    )
    lp.add_argument(
        "--plot",
        action="store_true",
        help="also write landmarks.png, landmarks_p1.png, ... (every shape, flagged ones in red), "
        "shapes.png, match.png",
    )
    lp.add_argument(
        "--report",
        action="store_true",
        help="also write report.html: one self-contained page with every shape, its landmarks "
        "and quality flags (flagged first), the reference, the mean shape and modes",
    )
    _add_shape_options(lp)
    lp.set_defaults(func=_cmd_landmark)

    mp = sub.add_parser(
        "match",
        help="correspondence between two shapes",
        description="Match shape A to shape B; print the number of pairs and the cost.",
    )
    mp.add_argument("a", metavar="A")
    mp.add_argument("b", metavar="B")
    mp.add_argument("--gamma", type=float, default=1 / 3, help=gamma_help)
    mp.add_argument("--method", choices=METHODS, default="medial", help=method_help)
    _add_pose_options(mp)
    mp.add_argument("--samples", type=int, help="samples per shape of the baseline methods")
    mp.add_argument("--out", metavar="FILE.csv", help="write the corresponding pairs as CSV")
    mp.add_argument("--plot", metavar="FILE", help="draw the match (PNG or SVG)")
    _add_shape_options(mp)
    mp.set_defaults(func=_cmd_match)

    op = sub.add_parser(
        "model",
        help="point distribution model of landmark files",
        description="Fit a point distribution model to LANDMARKS (csv, npz, json, tps or a pts/ "
        "folder) and write model.npz, measures.json, measures.csv, modes.png and measures.png.",
    )
    op.add_argument("landmarks", metavar="LANDMARKS")
    op.add_argument(
        "--format", choices=FORMATS, help="format of LANDMARKS (default: from its suffix)"
    )
    op.add_argument("--out", required=True, help="output folder")
    op.add_argument("--modes", type=int, help="number of modes kept (default: all)")
    op.add_argument("--n-samples", type=int, default=1000, help="specificity samples per M")
    op.add_argument("--seed", type=int, default=0, help="seed of the specificity samples")
    op.add_argument("--no-plot", action="store_true", help="write no figures")
    op.set_defaults(func=_cmd_model)

    ep = sub.add_parser(
        "evaluate",
        help="Table 1: medial vs the paper's method vs even arc-length (vs human) models",
        description="Build shape models from medialmark's landmarks, from the paper's method as "
        "published (xie_heng, in the given pose), from even arc-length samples with the same L "
        "and (with --human or a --dataset that has them) from human landmarks; "
        "write table1.md, table1.json, measures.png and modes_*.png. Figures are in the "
        "Procrustes frame (unit centroid size); compare models of different L per landmark.",
    )
    ep.add_argument("inputs", nargs="*", metavar="INPUT")
    ep.add_argument("--out", required=True, help="output folder")
    ep.add_argument(
        "--dataset",
        help="a shared data set instead of INPUT: imm_cardiac_lv[:epi], "
        "momocs:hearts, ... (human landmarks included)",
    )
    ep.add_argument("--human", metavar="LANDMARKS_FILE", help="human landmarks of the inputs")
    ep.add_argument("--no-human", action="store_true", help="leave the human model out")
    ep.add_argument("--gamma", type=float, default=1 / 3, help=gamma_help)
    ep.add_argument("--max-modes", type=int, default=10, help="largest M of the curves")
    ep.add_argument("--n-samples", type=int, default=1000, help="specificity samples per M")
    ep.add_argument("--seed", type=int, default=0, help="seed of the specificity samples")
    ep.add_argument(
        "--slide",
        choices=("procrustes", "bending"),
        help="also report both automatic models after sliding their landmarks as semilandmarks",
    )
    _add_pose_options(ep)
    ep.add_argument("--no-plot", action="store_true", help="write no figures")
    ep.add_argument(
        "--report",
        action="store_true",
        help="also write report.html: every shape with the medial landmarks and their quality "
        "flags, the mean shape and modes, the measure curves and the table, in one page",
    )
    _add_shape_options(ep)
    ep.set_defaults(func=_cmd_evaluate)

    d = sub.add_parser(
        "demo",
        help="the whole path on built-in synthetic hands and kidneys",
        description="Run the whole pipeline on built-in synthetic hands and kidney shapes: "
        "medial axes, groupwise landmarks, a shape model and the Table 1 comparison; write "
        "figures and files to --out.",
    )
    d.add_argument("--out", default="medialmark-demo", help="output folder (default: %(default)s)")
    d.add_argument("--count", type=int, default=8, help="shapes per family (default: %(default)s)")
    d.add_argument("--seed", type=int, default=0, help="seed of the shape families")
    d.add_argument("--gamma", type=float, default=1 / 3, help="gamma of the samples")
    d.add_argument("--n-samples", type=int, default=500, help="specificity samples per M")
    d.add_argument("--no-plot", action="store_true", help="write no figures (no matplotlib needed)")
    d.set_defaults(func=_cmd_demo)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line with ``argv`` (default: ``sys.argv[1:]``); return the exit status."""
    args = _parser().parse_args(argv)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            warnings.showwarning = _show_warning
            return int(args.func(args))
    except KeyboardInterrupt:
        _eprint("error", "interrupted")
        return EXIT_INTERRUPTED
    except CliError as exc:
        _eprint("error", str(exc))
        return EXIT_ERROR
    except (mm.MedialmarkError, OSError, ValueError, ImportError) as exc:
        _eprint("error", _message(exc))
        return EXIT_ERROR
    except Exception as exc:  # last resort: still one line, never a traceback
        _eprint("error", f"{type(exc).__name__}: {exc}")
        return EXIT_ERROR
