"""``medialmark match``: the correspondence between two shapes."""

from __future__ import annotations

import argparse
import inspect
import math
from pathlib import Path

import numpy as np

import medialmark as mm
from medialmark.cli._common import (
    EXIT_OK,
    _eprint,
    _load_shapes,
    _shape_options,
    _y_axis,
    _y_axis_of_inputs,
)
from medialmark.cli._output import _csv_text, _figure, _plot_module, _write_text
from medialmark.quality import assess

# A pose margin below this marks the match's pose as unsure, and a mirror margin below this a
# likely mirror image, as ``lm.quality`` does by default.
POSE_MARGIN_MIN: float = inspect.signature(assess).parameters["pose_margin_min"].default
MIRROR_MARGIN_MIN: float = inspect.signature(assess).parameters["mirror_margin_min"].default


def _degrees(radians: float) -> float:
    """Return ``radians`` in degrees, in (-180, 180] (``0.0``, never ``-0.0``)."""
    deg = -((-math.degrees(radians) + 180.0) % 360.0 - 180.0)
    return deg + 0.0


def _cmd_match(args: argparse.Namespace) -> int:
    opts = _shape_options(args)
    # Both are needed: read in turn, the first that fails is the error (the second is not read).
    a, b = (_load_shapes([p], opts, gamma=None, strict=True)[0][0] for p in (args.a, args.b))
    m = mm.match(
        a,
        b,
        gamma=args.gamma,
        method=args.method,
        samples=args.samples,
        pose=args.pose,
        reflection=args.reflection,
        mirror_check=True,
    )
    pa, pb = np.asarray(m.points_a), np.asarray(m.points_b)
    margin, energy, mirror = m.pose_margin, m.energy, m.mirror_margin
    print(
        f"pairs: {len(pa)}  cost: {m.cost:.6g}  rotation: {_degrees(m.rotation):.1f} deg"
        + ("  mirrored" if m.reflected else "")
        + ("" if margin is None else f"  pose margin: {margin:.2f}")
        + ("" if energy is None else f"  energy: {energy:.4g}")
        + ("" if mirror is None else f"  mirror margin: {mirror:.2f}")
    )
    if mirror is not None and mirror < MIRROR_MARGIN_MIN:
        _eprint(
            "warning",
            f"mirror image? b fits a {1.0 / mirror:.1f}x better mirrored (a left and a right "
            "shape cannot be matched right without a reflection); try --reflection",
        )
    if margin is not None and margin < POSE_MARGIN_MIN:
        _eprint(
            "warning",
            f"pose unsure: pose margin {margin:.2f}, under {POSE_MARGIN_MIN:g}: another pose fits "
            "about as well (a near-symmetric outline, "
            "or one that does not fix its own rotation); if the shapes are pre-aligned, "
            "try --pose fixed",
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
        plot = _plot_module("without --plot")
        _figure(
            plot,
            "plot_match",
            m,
            a,
            b,
            save=Path(args.plot),
            title=f"{Path(args.a).name} -> {Path(args.b).name}",
            y_axis=_y_axis(args, _y_axis_of_inputs([args.a, args.b])),
        )
    return EXIT_OK
