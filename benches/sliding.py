"""Time of sliding semilandmarks (``mm.slide_semilandmarks``) as S grows.

    python benches/sliding.py [--repeats 10,40] [--max-iter 100]

Inputs: medialmark's groupwise landmarks of the Momocs hearts (240 shapes, L = 25, contours of
1024 points) and, for larger S, that set repeated (the same landmarks and contours, so every
run does the same work per shape). Each criterion runs ``--max-iter`` iterations with
``tol=0`` (no early stop), so the time is per fixed amount of work. Python peers: none slide
semilandmarks (geomorph and Morpho are R packages), so there is no ratio to print. The peak is
``tracemalloc``'s peak of Python-side (numpy) allocations during the call.
Skips with a message when the Momocs data are absent.
"""

from __future__ import annotations

import argparse
import sys
import time
import tracemalloc
import warnings

import numpy as np

import medialmark as mm
from medialmark import datasets


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--repeats", default="10,40", help="copies of the hearts set for larger S")
    p.add_argument("--max-iter", type=int, default=100, help="iterations per run")
    p.add_argument("--shapes", type=int, help="use the first N hearts only (default: all 240)")
    args = p.parse_args(argv)
    if not datasets.available("momocs_outlines"):
        print(f"skipping: momocs_outlines not found under {datasets.data_root()}", file=sys.stderr)
        return 0
    outlines, _names, _human, opts = datasets.load_dataset("momocs:hearts")
    outlines = outlines[: args.shapes]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lm = mm.landmark([mm.as_shape(o, **opts) for o in outlines])
    contours = [np.asarray(s.contour) for s in lm.shapes]
    print(f"hearts: S = {lm.n_shapes}, L = {lm.n_landmarks}, contour points {len(contours[0])}")
    print()
    print("| S | criterion | iterations | time | per iteration | peak (numpy) |")
    print("|---:|---|---:|---:|---:|---:|")
    for rep in [1, *(int(r) for r in args.repeats.split(","))]:
        pts = np.concatenate([lm.points] * rep)
        cs = contours * rep
        for criterion in ("procrustes", "bending"):
            tracemalloc.start()
            t0 = time.perf_counter()
            res = mm.slide_semilandmarks(
                pts, cs, criterion=criterion, max_iter=args.max_iter, tol=0.0
            )
            dt = time.perf_counter() - t0
            _cur, peak = tracemalloc.get_traced_memory()
            tracemalloc.stop()
            print(
                f"| {len(pts)} | {criterion} | {res.iterations} | {dt:.2f} s "
                f"| {1000 * dt / max(res.iterations, 1):.1f} ms | {peak / 2**20:.0f} MiB |",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
