"""Peers in one run on the same pairs: OpenCV's shape-context distance, a numpy/scipy Belongie
pipeline, and medialmark.match (medial), at ~100 and ~200 points per shape.

    python benches/compare_matching.py [--pairs 20]

Also fdasrsf's elastic registration (benches/_peers.py, at n points, 5 pairs), the paper's
method in a fixed pose, and medialmark's default at gamma = 1/3.

Times are per pair (ms): the median over 7 calls after a warm-up, then the median over pairs. medialmark "shapes->corr": from two built Shapes to
the Correspondence (descriptors included; its own gamma-sample count, shown in parentheses);
"outlines->corr": Shape construction included; "shape_context n": mm's Belongie baseline on n
evenly spaced samples, the same problem size as the peers; "medial ~n": the medial method with
gamma chosen (by bisection on the first shape) so that the shapes have about n gamma-samples, from
two Shapes, sampling and descriptors included (a non-default gamma is not cached).
"""

from __future__ import annotations

import argparse

import numpy as np
from _peers import belongie
from _support import median_ms

import medialmark as mm
from medialmark.datasets import available, load_momocs
from medialmark.synthetic import hands


def resample(poly: np.ndarray, n: int) -> np.ndarray:
    closed = np.vstack([poly, poly[:1]])
    seg = np.hypot(*np.diff(closed, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    t = np.linspace(0.0, s[-1], n, endpoint=False)
    return np.stack([np.interp(t, s, closed[:, 0]), np.interp(t, s, closed[:, 1])], axis=1)


def gamma_for(shape: mm.Shape, n: int) -> float:
    """The gamma whose gamma-sample count on ``shape`` is closest to ``n`` (bisection)."""
    lo, hi = 0.02, 0.95
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if len(shape.gamma_samples(mid)) > n:
            lo = mid
        else:
            hi = mid
    return hi


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--pairs", type=int, default=20)
    args = ap.parse_args()
    try:
        import cv2

        sc = cv2.createShapeContextDistanceExtractor()
    except Exception as exc:  # pragma: no cover
        print("OpenCV unavailable:", exc)
        sc = None
    sets = {"hands": hands(args.pairs + 1, seed=0)}
    if available("momocs_outlines"):
        sets["hearts"] = list(load_momocs("hearts")[0][: args.pairs + 1])
    try:
        from _peers import elastic_knots

        elastic_knots(*(resample(np.asarray(o, float), 100) for o in sets["hands"][:2]), t=100)
    except Exception as exc:  # pragma: no cover
        print("fdasrsf unavailable:", exc)
        elastic_knots = None
    print(
        "| set | n | OpenCV | numpy/scipy | fdasrsf elastic (n points) | mm default, ~n γ-samples "
        "(γ → samples) | OpenCV / mm | numpy / mm | mm xie_heng, pose fixed, ~n | "
        "mm default, γ = 1/3 (samples) | mm shape_context, n |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name, outs in sets.items():
        for n in (100, 200):
            pts = [resample(np.asarray(o, float), n) for o in outs]
            # medialmark: dense contour 1024, gamma chosen so the sample count is ~n.
            shapes = [mm.Shape.from_points(p) for p in pts]
            t = {k: [] for k in ("cv", "np", "el", "gn", "paper", "mm", "sc")}
            ks, k_gn = [], []
            g_n = gamma_for(shapes[0], n)
            for i in range(args.pairs):
                a, b = pts[i], pts[i + 1]
                if sc is not None:
                    ca = a.reshape(-1, 1, 2).astype(np.float32)
                    cb = b.reshape(-1, 1, 2).astype(np.float32)
                    t["cv"].append(median_ms(lambda: sc.computeDistance(ca, cb), reps=1))
                t["np"].append(median_ms(lambda: belongie(a, b)))
                if elastic_knots is not None and i < 5:  # ~0.2-1 s a match: 5 pairs
                    t["el"].append(median_ms(lambda: elastic_knots(a, b, t=n), reps=1))
                sa, sb = shapes[i], shapes[i + 1]
                t["gn"].append(median_ms(lambda: mm.match(sa, sb, gamma=g_n)))
                k_gn.append(len(sa.gamma_samples(g_n)))
                t["paper"].append(
                    median_ms(lambda: mm.match(sa, sb, gamma=g_n, method="xie_heng", pose="fixed"))
                )
                t["mm"].append(median_ms(lambda: mm.match(sa, sb)))
                ks.append(len(sa.gamma_samples()))
                t["sc"].append(
                    median_ms(lambda: mm.match(sa, sb, method="shape_context", samples=n))
                )
            med = {k: float(np.median(v)) if v else float("nan") for k, v in t.items()}
            print(
                f"| {name} | {n} | {med['cv']:.2f} | {med['np']:.2f} | {med['el']:.0f} | "
                f"{med['gn']:.2f} ({g_n:.3f} → {int(np.median(k_gn))}) | "
                f"{med['cv'] / med['gn']:.1f}× | {med['np'] / med['gn']:.1f}× | "
                f"{med['paper']:.3f} | {med['mm']:.2f} ({int(np.median(ks))}) | {med['sc']:.3f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
