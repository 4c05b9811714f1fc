"""Reproduce the Table 1 comparison (Xie & Heng 2005) on the shared data sets with one command.

    python benches/table1.py [--out DIR] [--n-samples N] [--slide procrustes|bending]
                             [--pose auto|fixed]

For each data set it runs ``medialmark evaluate --dataset <name>`` (the same code path as the CLI):
models from medialmark's medial landmarks, from the paper's method as published (``xie_heng``, in
the given pose), from even arc-length samples at the same L, and from the human landmarks, with the shape options fixed in advance (1024 contour points, Gaussian smoothing
of one mean polygon edge -- the outlines are 33- and 80-point polygons; the rule is not tuned on the
results). Writes ``DIR/<dataset>/table1.{md,json}``, figures, and ``DIR/table1.md`` (all tables).
``--slide`` adds both automatic models after sliding their landmarks as semilandmarks; ``--pose
fixed`` compares the medial and arc-length landmarks in the data's own (pre-aligned) pose.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from medialmark import cli, datasets

DATASETS = (("imm_cardiac_lv", "imm_cardiac_lv"), ("momocs:hearts", "momocs_outlines"))


def main(argv: list[str] | None = None) -> int:
    """Run the comparison on every available data set; return the worst exit status."""
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--out", default="table1-results", help="output folder")
    p.add_argument("--n-samples", type=int, default=1000, help="specificity samples per M")
    p.add_argument("--no-plot", action="store_true")
    p.add_argument(
        "--datasets",
        default=",".join(name for name, _ in DATASETS),
        help="comma-separated data sets to run (default: %(default)s)",
    )
    p.add_argument("--smoothing", type=float, help="override the smoothing rule (sensitivity runs)")
    p.add_argument("--slide", choices=("procrustes", "bending"), help="add slid rows")
    p.add_argument(
        "--pose", choices=("auto", "fixed"), default="auto", help="pose of the automatic models"
    )
    args = p.parse_args(argv)
    chosen = args.datasets.split(",")
    out = Path(args.out)
    tables = []
    status = 0
    for name, folder in DATASETS:
        if name not in chosen:
            continue
        if not datasets.available(folder):
            print(f"skipping {name}: data set {folder} not found", file=sys.stderr)
            continue
        sub = out / name.replace(":", "_")
        cmd = ["evaluate", "--dataset", name, "--out", str(sub), "--n-samples", str(args.n_samples)]
        if args.no_plot:
            cmd.append("--no-plot")
        if args.smoothing is not None:
            cmd += ["--smoothing", str(args.smoothing)]
        if args.slide is not None:
            cmd += ["--slide", args.slide]
        cmd += ["--pose", args.pose]
        t0 = time.monotonic()
        rc = cli.main(cmd)
        print(f"[{name}: exit {rc}, {time.monotonic() - t0:.1f} s]", file=sys.stderr)
        status = max(status, rc)
        if rc in (0, 2):
            tables.append((sub / "table1.md").read_text(encoding="utf-8"))
    if tables:
        from medialmark.io import atomic_write

        atomic_write(out / "table1.md", "\n".join(tables))
    return status


if __name__ == "__main__":
    raise SystemExit(main())
