"""The argument parser of every command."""

from __future__ import annotations

import argparse
import sys
from typing import NoReturn

import medialmark as mm
from medialmark.cli._common import EXIT_ERROR, METHODS
from medialmark.cli._demo import _cmd_demo
from medialmark.cli._evaluate import _cmd_evaluate
from medialmark.cli._landmark import _cmd_landmark
from medialmark.cli._match import _cmd_match
from medialmark.cli._model import _cmd_model
from medialmark.io import FORMATS
from medialmark.plot import Y_AXES
from medialmark.semilandmarks import CRITERIA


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


#: ``--y-axis``'s default for shape inputs (landmark, evaluate): cli._common._y_axis_of_inputs.
_Y_AXIS_OF_INPUTS = (
    "up when every input is an outline file (.csv .txt .xy .npy: x, y as digitised, y up as "
    "Momocs and tpsDig store them), down (image coordinates) when any input is an image, so "
    "a folder mixing masks and outline files is drawn y down"
)


def _add_y_axis_option(p: argparse.ArgumentParser, default: str) -> None:
    p.add_argument(
        "--y-axis",
        choices=Y_AXES,
        help="which way the figures' y axis points; only the drawing changes, never a landmark, "
        f"a model or a saved number (default: {default})",
    )


def _add_specificity_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--n-samples", type=int, default=1000, help="specificity samples per M")
    p.add_argument("--seed", type=int, default=0, help="seed of the specificity samples")


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors exit with status 1 (an error).

    Not argparse's 2, which this command line keeps for "some inputs failed".
    """

    def error(self, message: str) -> NoReturn:
        self.print_usage(sys.stderr)
        self.exit(EXIT_ERROR, f"{self.prog}: error: {message}\n")


def _parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="medialmark",
        description="Automatic landmarks and shape models of 2D shapes from the medial axis "
        "(Xie & Heng, MICCAI 2005).",
        epilog="Exit status: 0 ok, 1 error (a usage error too), 2 some inputs failed (the rest "
        "were processed), 130 interrupted.",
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
        help="exactly N landmarks instead of a gamma: the gamma whose median gamma-sample "
        "count over the shapes is closest to N, and the few landmarks by which the reference's "
        "count differs made up on every shape alike (the baselines sample N points)",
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
        choices=CRITERIA,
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
    _add_y_axis_option(lp, _Y_AXIS_OF_INPUTS + "; recorded in summary.json")
    _add_shape_options(lp)
    lp.set_defaults(func=_cmd_landmark)

    mp = sub.add_parser(
        "match",
        help="correspondence between two shapes",
        description="Match shape A to shape B; print the number of pairs, the cost, the "
        "estimated rotation (degrees), the pose margin, the elastic energy and the mirror margin, "
        "with a warning when the pose is unsure or B looks like A's mirror image.",
    )
    mp.add_argument("a", metavar="A")
    mp.add_argument("b", metavar="B")
    mp.add_argument("--gamma", type=float, default=1 / 3, help=gamma_help)
    mp.add_argument("--method", choices=METHODS, default="medial", help=method_help)
    _add_pose_options(mp)
    mp.add_argument("--samples", type=int, help="samples per shape of the baseline methods")
    mp.add_argument("--out", metavar="FILE.csv", help="write the corresponding pairs as CSV")
    mp.add_argument("--plot", metavar="FILE", help="draw the match (PNG or SVG)")
    _add_y_axis_option(
        mp,
        "up when A and B are both outline files (.csv .txt .xy .npy), down when either is an image",
    )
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
    _add_specificity_options(op)
    op.add_argument("--no-plot", action="store_true", help="write no figures")
    _add_y_axis_option(
        op,
        "that of the `medialmark landmark` run whose summary.json lies beside LANDMARKS (its "
        "files keep their inputs' coordinates in every format); otherwise up for .tps "
        "(tpsDig's origin is the bottom left), down for .pts and .csv/.npz/.json (image "
        "coordinates)",
    )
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
    _add_specificity_options(ep)
    ep.add_argument(
        "--slide",
        choices=CRITERIA,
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
    _add_y_axis_option(
        ep, _Y_AXIS_OF_INPUTS + "; --dataset: up for momocs:<set>, down for imm_cardiac_lv"
    )
    _add_shape_options(ep)
    ep.set_defaults(func=_cmd_evaluate)

    d = sub.add_parser(
        "demo",
        help="the whole path on built-in synthetic hands and kidneys",
        description="Run the whole pipeline on built-in synthetic hands and kidney shapes: "
        "medial axes, groupwise landmarks, a shape model and the Table 1 comparison. Writes to "
        "--out: summary.json, <family>_gamma_samples.csv and <family>_medial_axes.png per "
        "family, and a folder per family (hand/, kidney/) with landmarks.{csv,npz,json,tps}, "
        "pts/, costs.csv, model.npz, table1.{md,json} and the figures landmarks.png, match.png, "
        "measures.png, modes_<method>.png.",
    )
    d.add_argument("--out", default="medialmark-demo", help="output folder (default: %(default)s)")
    d.add_argument("--count", type=int, default=8, help="shapes per family (default: %(default)s)")
    d.add_argument("--seed", type=int, default=0, help="seed of the shape families")
    d.add_argument("--gamma", type=float, default=1 / 3, help="gamma of the samples")
    d.add_argument("--n-samples", type=int, default=500, help="specificity samples per M")
    d.add_argument("--no-plot", action="store_true", help="write no figures (no matplotlib needed)")
    _add_y_axis_option(d, "down: the synthetic shapes are in image coordinates")
    d.set_defaults(func=_cmd_demo)
    return p
