"""Landmark transfer: carry human landmarks from shape a to shape b through match(a, b).

Error = distance to b's own landmark / sqrt(area(b)), over a fixed seeded set of ordered pairs.
Sets: Momocs hearts (240 outlines, 4 landmarks) and nsfishes (218, 5), 500 ordered pairs each
(seed 0); IMM cardiac LV endo / epi (14 shapes, all 33 points are landmarks), all 14*13 = 182
ordered pairs. Tuning was done on seed 1 (200 pairs); report on seed 0.

    python benches/landmark_transfer.py [--pairs 500] [--seed 0] [--imm-smoothing S]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from medialmark.datasets import available, load_imm_cardiac, load_momocs
from medialmark.evaluate_transfer import evaluate

METHODS = ("medial", "shape_context", "arclength")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--pairs", type=int, default=500)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--imm-smoothing",
        type=float,
        default=None,
        help="Gaussian smoothing (input units) of the 33-point IMM polygons",
    )
    ap.add_argument("--sets", default="hearts,nsfishes,imm_endo,imm_epi")
    args = ap.parse_args()
    rows = []
    for name in args.sets.split(","):
        shape_options = {}
        if name in ("hearts", "nsfishes"):
            if not available("momocs_outlines"):
                print(f"skip {name}: data absent")
                continue
            outlines, lms, _ = load_momocs(name)
            n_pairs = args.pairs
        else:
            if not available("imm_cardiac_lv"):
                print(f"skip {name}: data absent")
                continue
            outlines, _ = load_imm_cardiac(name.split("_")[1])
            lms = [np.arange(len(o)) for o in outlines]
            n_pairs = len(outlines) * (len(outlines) - 1)  # all ordered pairs
            if args.imm_smoothing is not None:
                shape_options["smoothing"] = args.imm_smoothing
        t0 = time.perf_counter()
        res = evaluate(
            outlines,
            lms,
            pairs=n_pairs,
            seed=args.seed,
            methods=METHODS,
            shape_options=shape_options,
        )
        dt = time.perf_counter() - t0
        for m in METHODS:
            r = res[m]
            rows.append((name, len(res["pairs"]), m, r["mean"], r["median"], r["p90"]))
        print(f"{name}: {len(res['pairs'])} pairs, {dt:.1f} s", flush=True)
    print()
    print("| set | pairs | method | mean | median | p90 |")
    print("|---|---|---|---|---|---|")
    for name, n, m, mean, med, p90 in rows:
        print(f"| {name} | {n} | {m} | {mean:.4f} | {med:.4f} | {p90:.4f} |")


if __name__ == "__main__":
    main()
