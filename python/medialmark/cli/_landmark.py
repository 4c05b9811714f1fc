"""``medialmark landmark``: groupwise landmarks of many shapes."""

from __future__ import annotations

import argparse
import re
import time
from pathlib import Path
from typing import Any

import numpy as np

import medialmark as mm
from medialmark._api import fit_landmark_count
from medialmark.cli._common import (
    EXIT_OK,
    EXIT_PARTIAL,
    CliError,
    _eprint,
    _expand_inputs,
    _gamma_for_landmarks,
    _load_shapes,
    _named,
    _shape_options,
    _short_names,
    _y_axis,
    _y_axis_of_inputs,
)
from medialmark.cli._output import (
    _close,
    _costs_csv,
    _figure,
    _json,
    _plot_module,
    _report_module,
    _staging,
    _write_all_formats,
    _write_text,
)
from medialmark.io import package_version
from medialmark.quality import Quality, assess_landmarks, per_shape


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


def _quality(lm: mm.Landmarks, points: np.ndarray) -> Quality:
    """Quality flags of ``points`` (the landmarks of ``lm``, possibly slid along the outlines)."""
    return assess_landmarks(lm, points)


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
    y_axis = _y_axis(args, _y_axis_of_inputs(paths))
    gamma = 1 / 3 if args.gamma is None else args.gamma
    warned: list[str] = []
    shapes, names, failed = _load_shapes(
        paths, opts, gamma=gamma, strict=args.strict, warned=warned
    )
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
        if args.landmarks is not None:
            lm = fit_landmark_count(lm, args.landmarks)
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
    for hint in quality.advice:
        _eprint("warning", hint)
    quality_doc = quality.to_dict()
    for rec in quality_doc["shapes"]:
        rec["name"] = short[rec["index"]]
    plot = _plot_module("without --plot") if args.plot else None
    with _staging(out) as stage:
        written = _write_all_formats(stage, points, short, per_shape(lm, "reflected"))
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
                reference=lm.reference,
                flagged=quality.flagged,
                reflected=per_shape(lm, "reflected"),
                y_axis=y_axis,
            ):
                written.append("landmarks.png")
            pages = plot.plot_all_landmarks(
                ([sh.contour for sh in lm.shapes], points, quality),
                stage / "landmarks.png",
                names=short,
                reference=lm.reference,
                y_axis=y_axis,
            )
            written += [p.name for p in pages]
            _close(
                plot.plot_gallery(
                    shapes,
                    titles=short,
                    gamma=args.gamma,
                    most=16,
                    flagged=quality.flagged,
                    save=stage / "shapes.png",
                    y_axis=y_axis,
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
                y_axis=y_axis,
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
            "input_warnings": warned,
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
                "y_axis": y_axis,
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
                inputs={
                    "inputs": " ".join(args.inputs),
                    "files found": len(paths),
                    "input warnings (in summary.json)": len(warned),
                },
                parameters=summary["parameters"],
                timings=timings,
                y_axis=y_axis,
            )
            summary["outputs"] = [*written, "report.html", "summary.json"]
        _write_text(stage / "summary.json", _json(summary))
    print(
        f"medialmark landmark: {lm.n_shapes} shapes x {lm.n_landmarks} landmarks "
        f"(reference {short[lm.reference]}), wrote {out}/"
        + (f"; {len(failed)} input(s) failed" if failed else "")
    )
    return EXIT_PARTIAL if failed else EXIT_OK
