"""Groupwise landmarking, masks to landmarks, against a numpy/scipy Belongie pipeline.

    pip install '.[bench]' && python benches/compare_groupwise.py [--sizes 20 40 100 200]
        [--reference exact|auto|sampled]

For S synthetic hand masks (256 x 256, deterministic family): medialmark's ``mm.landmark`` from
the masks (shape construction, gamma-samples, descriptors, all S^2 - S matches, reference,
landmark transfer; ``--reference exact`` by default, so every size does the paper's S^2 - S
matches) — time and peak resident memory, each size in a fresh subprocess — and, for
S <= 40, the numpy/scipy pipeline a user would otherwise write: 100 uniform samples per shape
from skimage's ``find_contours``, log-polar histograms, chi-squared, ``linear_sum_assignment`` for
every ordered pair. Growth with S is printed as the time per match.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

import numpy as np
from _peers import belongie_assignment, belongie_histograms
from _support import hand_masks, peak_rss_mib


def child(count: int, reference: str) -> None:
    import medialmark as mm

    ms = hand_masks(count)
    t0 = time.perf_counter()
    lm = mm.landmark(ms, progress=False, reference=reference)
    dt = time.perf_counter() - t0
    peak = peak_rss_mib()
    # Matches done: every computed cost row against the other shapes, then the transfers.
    matches = (len(lm.cost_rows) + 1) * (count - 1)
    out = {"seconds": dt, "peak_mib": peak, "L": lm.n_landmarks, "matches": matches}
    print(json.dumps(out))


def belongie(ms: list[np.ndarray], n: int = 100) -> float:
    """Seconds of the numpy/scipy pipeline: contours, n samples, histograms, every ordered pair."""
    from skimage.measure import find_contours

    t0 = time.perf_counter()
    hists = []
    for m in ms:
        c = max(find_contours(m.astype(float), 0.5), key=len)
        seg = np.linalg.norm(np.diff(c, axis=0, append=c[:1]), axis=1)
        s = np.concatenate([[0], np.cumsum(seg)[:-1]])
        t = np.linspace(0, s[-1] + seg[-1], n, endpoint=False)
        pts = np.stack([np.interp(t, s, c[:, 1]), np.interp(t, s, c[:, 0])], axis=1)
        hists.append(belongie_histograms(pts))
    for i, hi in enumerate(hists):
        for j, hj in enumerate(hists):
            if i != j:
                belongie_assignment(hi, hj)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="+", default=[20, 40, 100, 200])
    ap.add_argument("--reference", default="exact", choices=("exact", "auto", "sampled"))
    ap.add_argument("--child", type=int, default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child is not None:
        child(args.child, args.reference)
        return
    print(
        f"{'S':>5} {'matches':>8} {'medialmark s':>13} {'ms/match':>9} {'peak MiB':>9}"
        f" {'L':>5} {'numpy/scipy s':>14} {'ratio':>7}"
    )
    for s in args.sizes:
        out = subprocess.run(
            [sys.executable, __file__, "--child", str(s), "--reference", args.reference],
            capture_output=True,
            text=True,
            check=True,
        )
        r = json.loads(out.stdout.strip().splitlines()[-1])
        pairs = r["matches"]
        peer = ""
        if s <= 40:
            t_peer = belongie(hand_masks(s))
            peer = f"{t_peer:>14.2f} {t_peer / r['seconds']:>6.1f}x"
        print(
            f"{s:>5} {pairs:>8} {r['seconds']:>13.3f} {r['seconds'] / pairs * 1e3:>9.3f}"
            f" {r['peak_mib']:>9.1f} {r['L']:>5} {peer}"
        )


if __name__ == "__main__":
    main()
