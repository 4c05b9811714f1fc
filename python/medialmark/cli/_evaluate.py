"""``medialmark evaluate``: Table 1, models of medial, paper, arc-length and human landmarks."""

from __future__ import annotations

import argparse
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from medialmark.cli._common import (
    EXIT_OK,
    EXIT_PARTIAL,
    CliError,
    _eprint,
    _expand_inputs,
    _named,
    _read_landmark_file,
    _shape_options,
    _short_names,
    _y_axis,
    _y_axis_of_dataset,
    _y_axis_of_inputs,
)
from medialmark.cli._output import _figure, _plot_module, _report_module, _staging, _write_text
from medialmark.datasets import load_dataset
from medialmark.plot import YAxis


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


def _write_table(stage: Path, table: Any, plot: Any, y_axis: YAxis = "down") -> list[str]:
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
                title=r.label,
                y_axis=y_axis,
            ):
                written.append(f"modes_{key}.png")
    return written


def _evaluate_report(
    report: Any,
    path: Path,
    table: Any,
    failed: Sequence[tuple[str, str]],
    seconds: float,
    args: argparse.Namespace,
    y_axis: YAxis,
) -> None:
    """Write the ``evaluate --report`` page: the medial landmarks on every shape, the curves."""
    med = table.results["medial"]
    report.write_report(
        path,
        contours=[s.contour for s in table.shapes],  # the shapes compare_models kept
        points=med.points,
        reflected=med.reflected,
        names=_short_names(table.sources),
        reference=med.reference,
        quality=med.quality,
        transfer_costs=med.transfer_costs,
        model=med.model,
        table=table,
        failed=failed,
        title=f"medialmark evaluate: {table.parameters.get('dataset') or 'shapes'}",
        inputs={"inputs": " ".join(args.inputs) or args.dataset},
        parameters=table.parameters,
        timings={"models and measures": seconds},
        y_axis=y_axis,
    )


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from medialmark.evaluate import compare_models

    if not args.inputs and not args.dataset:
        raise CliError("give INPUT files/folders or --dataset")
    opts = _shape_options(args)
    bad: list[tuple[str, str]] = []
    human = None
    if args.dataset:
        inputs, names, human, defaults = load_dataset(args.dataset)
        opts = {**defaults, **opts}
        dataset = args.dataset
        items: list[Any] = list(inputs)
        y_axis = _y_axis(args, _y_axis_of_dataset(args.dataset))
    else:
        paths, bad = _expand_inputs(args.inputs)
        for item, msg in bad:
            _eprint("error", _named(item, msg))
        items = list(paths)
        names = [str(p) for p in paths]
        y_axis = _y_axis(args, _y_axis_of_inputs(paths))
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
    # The medial landmarks' flags, as `medialmark landmark` prints them: the model rows are
    # only as good as the correspondence under them.
    quality = table.results["medial"].quality
    if quality is not None:
        for k in quality.flagged_indices:
            _eprint(
                "warning",
                f"shape {k} ({table.sources[k]}): medial landmarks: "
                + "; ".join(quality.reasons(k)),
            )
        for hint in quality.advice:
            _eprint("warning", hint)
    out = Path(args.out)
    seconds = time.perf_counter() - clock
    with _staging(out) as stage:
        _write_table(stage, table, plot, y_axis)
        if report is not None:
            _evaluate_report(report, stage / "report.html", table, failed, seconds, args, y_axis)
    print(table.to_markdown())
    print(
        f"medialmark evaluate: wrote {out}/"
        + (f"; {len(failed)} input(s) failed" if failed else "")
    )
    return EXIT_PARTIAL if failed else EXIT_OK
