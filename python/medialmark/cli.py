"""The ``medialmark`` command line.

``cli.main(argv) -> int``: errors of medialmark (and unreadable files) become one line on stderr and
exit status 1, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np

import medialmark as mm

__all__ = ["main"]


def _write_text(path: Path, text: str) -> None:
    import os
    import tempfile

    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _cmd_demo(args: argparse.Namespace) -> int:
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    families = {
        "hand": mm.synthetic.hands(args.count, seed=args.seed),
        "kidney": mm.synthetic.kidneys(args.count, seed=args.seed),
    }
    summary: dict[str, list[dict[str, object]]] = {}
    for name, outlines in families.items():
        shapes = [mm.Shape.from_points(o) for o in outlines]
        rows = []
        lines = ["shape,sample,contour_index,x,y,lfs"]
        for i, s in enumerate(shapes):
            idx = s.gamma_samples(args.gamma)
            c = s.contour
            for k, j in enumerate(idx):
                lines.append(f"{name}{i},{k},{j},{c[j, 0]!r},{c[j, 1]!r},{s.lfs[j]!r}")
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
        summary[name] = rows
        _write_text(out / f"{name}_gamma_samples.csv", "\n".join(lines) + "\n")
        if not args.no_plot:
            from medialmark import plot

            fig = plot.plot_gallery(
                shapes,
                titles=[f"{name} {i}" for i in range(len(shapes))],
                gamma=args.gamma,
                save=out / f"{name}_medial_axes.png",
            )
            import matplotlib.pyplot as plt

            plt.close(fig)
    _write_text(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    print(f"medialmark demo: wrote {out}/ (summary.json, *_gamma_samples.csv", end="")
    print(")" if args.no_plot else ", *_medial_axes.png)")
    return 0


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="medialmark",
        description="Automatic landmarks and shape models of 2D shapes from the medial axis.",
    )
    p.add_argument("--version", action="version", version=f"medialmark {mm.__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    d = sub.add_parser(
        "demo",
        help="run the pipeline on the built-in synthetic hands and kidneys",
        description="Run the pipeline on built-in synthetic hands and kidney shapes and write "
        "figures and files to --out.",
    )
    d.add_argument("--out", default="medialmark-demo", help="output folder (default: %(default)s)")
    d.add_argument("--count", type=int, default=8, help="shapes per family (default: %(default)s)")
    d.add_argument("--seed", type=int, default=0, help="seed of the shape families")
    d.add_argument("--gamma", type=float, default=1 / 3, help="gamma of the samples")
    d.add_argument("--no-plot", action="store_true", help="write no figures (no matplotlib needed)")
    d.set_defaults(func=_cmd_demo)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line with ``argv`` (default: ``sys.argv[1:]``); return the exit status."""
    args = _parser().parse_args(argv)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            return int(args.func(args))
    except (mm.MedialmarkError, OSError, ValueError) as exc:
        print(f"medialmark: error: {exc}", file=sys.stderr)
        return 1
    except ImportError as exc:
        print(f"medialmark: error: {exc}", file=sys.stderr)
        return 1
