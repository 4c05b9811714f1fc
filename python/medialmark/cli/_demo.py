"""``medialmark demo``: the whole path on built-in synthetic hands and kidneys."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

import medialmark as mm
from medialmark.cli._common import EXIT_OK
from medialmark.cli._evaluate import _write_table
from medialmark.cli._output import (
    _close,
    _costs_csv,
    _csv_text,
    _figure,
    _json,
    _plot_module,
    _staging,
    _write_all_formats,
    _write_text,
)
from medialmark.io import package_version
from medialmark.plot import YAxis


def _cmd_demo(args: argparse.Namespace) -> int:
    from medialmark.evaluate import compare_models

    out = Path(args.out)
    families = {
        "hand": mm.synthetic.hands(args.count, seed=args.seed),
        "kidney": mm.synthetic.kidneys(args.count, seed=args.seed),
    }
    plot = None if args.no_plot else _plot_module()
    # The synthetic shapes are in image coordinates (y = row).
    y_axis: YAxis = "down" if args.y_axis is None else args.y_axis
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
            _write_table(fam, table, plot, y_axis)
            if plot is not None:
                _close(
                    plot.plot_gallery(
                        shapes,
                        titles=[f"{name} {i}" for i in range(len(shapes))],
                        gamma=args.gamma,
                        save=stage / f"{name}_medial_axes.png",
                        y_axis=y_axis,
                    )
                )
                _figure(
                    plot,
                    "plot_landmarks",
                    lm.points,
                    save=fam / "landmarks.png",
                    title=f"{name}s: {lm.n_landmarks} landmarks",
                    y_axis=y_axis,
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
                    y_axis=y_axis,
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
