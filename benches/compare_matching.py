"""Peers in one run on the same pairs: OpenCV's shape-context distance, a numpy/scipy Belongie
pipeline, and medialmark.match (medial), at ~100 and ~200 points per shape.

    python benches/compare_matching.py [--pairs 20]

Times are per pair (ms): the median over 7 calls after a warm-up, then the median over pairs. medialmark "shapes->corr": from two built Shapes to
the Correspondence (descriptors included; its own gamma-sample count, shown in parentheses);
"outlines->corr": Shape construction included; "shape_context n": mm's Belongie baseline on n
evenly spaced samples, the same problem size as the peers; "medial ~n": the medial method with
gamma chosen (by bisection on the first shape) so that the shapes have about n gamma-samples, from
two Shapes, sampling and descriptors included (a non-default gamma is not cached).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.optimize import linear_sum_assignment

import medialmark as mm
from medialmark.datasets import available, load_momocs
from medialmark.synthetic import hands


def resample(poly: np.ndarray, n: int) -> np.ndarray:
    closed = np.vstack([poly, poly[:1]])
    seg = np.hypot(*np.diff(closed, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    t = np.linspace(0.0, s[-1], n, endpoint=False)
    return np.stack([np.interp(t, s, closed[:, 0]), np.interp(t, s, closed[:, 1])], axis=1)


def belongie_histograms(
    p: np.ndarray, nr: int = 5, nt: int = 12, r_in: float = 0.125, r_out: float = 2.0
) -> np.ndarray:
    d = p[None, :, :] - p[:, None, :]
    r = np.hypot(d[..., 0], d[..., 1])
    r = r / r[np.triu_indices(len(p), 1)].mean()
    th = np.mod(np.arctan2(d[..., 1], d[..., 0]), 2 * np.pi)
    edges = np.geomspace(r_in, r_out, nr)
    rb = np.searchsorted(edges, r, side="right")  # 0..nr; nr = out of range
    tb = np.minimum((th / (2 * np.pi) * nt).astype(int), nt - 1)
    ok = (rb < nr) & ~np.eye(len(p), dtype=bool)
    rows = np.repeat(np.arange(len(p)), len(p)).reshape(len(p), len(p))
    h = np.zeros((len(p), nr * nt))
    np.add.at(h, (rows[ok], (rb * nt + tb)[ok]), 1.0)
    return h / np.maximum(h.sum(axis=1, keepdims=True), 1e-12)


def chi2(ha: np.ndarray, hb: np.ndarray) -> np.ndarray:
    num = (ha[:, None, :] - hb[None, :, :]) ** 2
    den = ha[:, None, :] + hb[None, :, :]
    return 0.5 * np.sum(np.where(den > 0, num / np.where(den > 0, den, 1.0), 0.0), axis=2)


def belongie(a: np.ndarray, b: np.ndarray) -> float:
    c = chi2(belongie_histograms(a), belongie_histograms(b))
    r, k = linear_sum_assignment(c)
    return float(c[r, k].sum())


def timed(f, reps: int = 7) -> float:
    """Median ms of ``reps`` calls after one warm-up call."""
    f()
    times = []
    for _ in range(reps):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return float(np.median(times)) * 1e3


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
    print(
        "| set | points | opencv ms | numpy/scipy ms | mm medial shapes->corr ms (γ-samples) "
        "| mm medial outlines->corr ms | mm shape_context n ms | opencv/mm | numpy/mm "
        "| opencv/mm_sc | numpy/mm_sc | mm medial ~n ms (γ, samples) | opencv/medial~n "
        "| numpy/medial~n |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, outs in sets.items():
        for n in (100, 200):
            pts = [resample(np.asarray(o, float), n) for o in outs]
            # medialmark: dense contour 1024, gamma chosen so the sample count is ~n.
            shapes = [mm.Shape.from_points(p) for p in pts]
            t_cv, t_np, t_mm, t_mm_full, t_sc, ks = [], [], [], [], [], []
            g_n = gamma_for(shapes[0], n)
            t_gn, k_gn = [], []
            for i in range(args.pairs):
                a, b = pts[i], pts[i + 1]
                if sc is not None:
                    ca = a.reshape(-1, 1, 2).astype(np.float32)
                    cb = b.reshape(-1, 1, 2).astype(np.float32)
                    t_cv.append(timed(lambda: sc.computeDistance(ca, cb), reps=1))
                t_np.append(timed(lambda: belongie(a, b)))
                sa, sb = shapes[i], shapes[i + 1]
                t_mm.append(timed(lambda: mm.match(sa, sb, method="medial")))
                t_sc.append(timed(lambda: mm.match(sa, sb, method="shape_context", samples=n)))
                ks.append(len(sa.gamma_samples()))
                t_gn.append(timed(lambda: mm.match(sa, sb, gamma=g_n)))
                k_gn.append(len(sa.gamma_samples(g_n)))
                t_mm_full.append(
                    timed(lambda: mm.match(mm.Shape.from_points(a), mm.Shape.from_points(b)))
                )
            med = {
                k: float(np.median(v)) if v else float("nan")
                for k, v in (
                    ("cv", t_cv),
                    ("np", t_np),
                    ("mm", t_mm),
                    ("full", t_mm_full),
                    ("sc", t_sc),
                )
            }
            print(
                f"| {name} | {n} | {med['cv']:.2f} | {med['np']:.2f} | {med['mm']:.3f} "
                f"({int(np.median(ks))}) | {med['full']:.2f} | {med['sc']:.3f} | "
                f"{med['cv'] / med['mm']:.1f} | {med['np'] / med['mm']:.1f} | "
                f"{med['cv'] / med['sc']:.1f} | {med['np'] / med['sc']:.1f} | "
                f"{float(np.median(t_gn)):.3f} ({g_n:.3f}, {int(np.median(k_gn))}) | "
                f"{med['cv'] / float(np.median(t_gn)):.1f} | "
                f"{med['np'] / float(np.median(t_gn)):.1f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
