"""``medialmark model``: a point distribution model of landmark files, and its measures."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

import medialmark as mm
from medialmark.cli._common import (
    EXIT_OK,
    CliError,
    _eprint,
    _read_landmark_file,
    _y_axis,
    _y_axis_of_landmark_file,
)
from medialmark.cli._output import _csv_text, _figure, _json, _plot_module, _staging, _write_text
from medialmark.io import package_version, read_reflected
from medialmark.model import unreflect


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
        "generalization": (g[:m_max], gse[:m_max]),  # 0 to rounding past the model's modes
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


def _warn_if_mirrored_unflagged(
    points: np.ndarray, reflected: np.ndarray | None, source: str
) -> None:
    """Warn when some landmark sets run round their shape the other way and no flag says why.

    Landmarks in contour order run counter-clockwise round a shape (positive area in x, y),
    except those of a shape matched as a mirror image (``landmark --reflection``), which run
    backwards. The ``.npz`` / ``.json`` files keep those flags and the model mirrors the sets
    back; CSV, TPS and PTS files cannot, and a model of mixed sets spends its first mode on the
    mirror.
    """
    x, y = points[..., 0], points[..., 1]
    area = 0.5 * np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y, axis=1)
    backwards = area < 0.0
    if reflected is not None:
        backwards &= ~np.asarray(reflected, dtype=bool)
    if backwards.any() and not backwards.all():
        first = ", ".join(str(k) for k in np.flatnonzero(backwards)[:5])
        _eprint(
            "warning",
            f"{source}: {int(backwards.sum())} of {len(points)} landmark sets run round their "
            f"shape the other way (sets {first}{', ...' if backwards.sum() > 5 else ''}): "
            "mirror images from landmark --reflection? This file keeps no reflected flags "
            "(only landmarks.npz and landmarks.json do), so they are modelled as they are",
        )


def _cmd_model(args: argparse.Namespace) -> int:
    from medialmark.evaluate import UNITS

    points, _names = _read_landmark_file(args.landmarks, args.format, "--format")
    if points.shape[0] < 2:
        raise CliError(f"{args.landmarks}: a model needs at least 2 shapes, got {points.shape[0]}")
    # Mirror images (landmark --reflection) are mirrored back first, or mode 1 is the mirror.
    reflected = read_reflected(args.landmarks, args.format)
    _warn_if_mirrored_unflagged(points, reflected, args.landmarks)
    points = unreflect(points, reflected)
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
            "mirrored_back": [] if reflected is None else np.flatnonzero(reflected).tolist(),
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
                plot,
                "plot_modes",
                model,
                n_modes=min(3, model.n_modes),
                save=stage / "modes.png",
                title=f"model of {args.landmarks}",
                y_axis=_y_axis(args, _y_axis_of_landmark_file(args.landmarks, args.format)),
            )
            curves = {"model": {k: meas[k] for k in ("generalization", "specificity")}}
            curves["model"]["compactness"] = meas["compactness"]
            _figure(plot, "plot_measures", curves, save=stage / "measures.png")
    print(
        f"medialmark model: {model.n_shapes} shapes x {model.n_landmarks} landmarks, "
        f"{model.n_modes} modes (first: {model.explained_variance_ratio[0]:.1%} of the variance"
        + ("" if reflected is None else f"; {int(reflected.sum())} mirror images mirrored back")
        + f"); wrote {out}/"
    )
    return EXIT_OK
