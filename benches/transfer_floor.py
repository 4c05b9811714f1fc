"""What the human landmarks let any outline correspondence reach (issue 11).

Issue 11 asks medialmark's human-landmark transfer error (median and p90) to be at most 0.7x the
best peer's on every set (``landmark_transfer.py``). This script measures what the data allow:

1. **Per landmark** (Momocs hearts and nsfishes, the pairs of ``landmark_transfer.py``): the
   default's and elastic registration's (fdasrsf, 200 points) median and p90 error, and their
   ratio. It shows which landmarks carry the overall median.
2. **The humans' own scatter** (hearts' lobe tops, landmarks 0 and 2): how many outline points each
   human lobe top lies from the point that a geometric rule picks within 12 points of it: the
   highest point in the given (upright) frame, the highest along the shape's own tip-to-cleft axis,
   the farthest from the tip, the farthest from the centroid, the sharpest turn. Momocs stores a
   landmark as one of the outline's 80 points, so one point is the landmark's resolution.
3. **Chance on IMM** (endo, epi; all 33 points are landmarks): the error of every landmark carried
   to each of the 33 landmark positions of its own outline in turn, which is what a rotation that
   the outline does not fix costs; beside it the default's error with every outline turned by a
   seeded angle (``landmark_transfer.py --rotate``'s outlines and pairs).

Errors are distances / sqrt(area(b)), as in ``landmark_transfer.py``.

    python benches/transfer_floor.py [--pairs 60] [--seed 0] [--peer-points 200] [--imm-pairs N]
"""

from __future__ import annotations

import argparse

import numpy as np
from _peers import elastic_knots
from landmark_transfer import peer_errors, rotated

from medialmark.datasets import available, load_imm_cardiac, load_momocs
from medialmark.evaluate_transfer import evaluate

WINDOW = 12  # outline points either side of a human lobe top searched by a rule


def shoelace_area(o: np.ndarray) -> float:
    x, y = o[:, 0], o[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def per_landmark(pairs: int, seed: int, peer_points: int) -> None:
    print("## Per landmark: median / p90 of sqrt(area), the default against elastic")
    print()
    print("| set | landmark | default | elastic | ratio median / p90 |")
    print("|---|---:|---|---|---|")
    for name in ("hearts", "nsfishes"):
        outlines, lms, _ = load_momocs(name)
        q = len(lms[0])
        res = evaluate(outlines, lms, pairs=pairs, seed=seed, methods=("medial",))
        e = res["medial"]["all"].reshape(-1, q)
        peer = peer_errors(
            outlines, lms, res["pairs"], {}, lambda ca, cb: elastic_knots(ca, cb, t=peer_points)
        )
        p = peer["all"].reshape(-1, q)
        for k in range(q):
            em, e9 = np.median(e[:, k]), np.percentile(e[:, k], 90)
            pm, p9 = np.median(p[:, k]), np.percentile(p[:, k], 90)
            print(
                f"| {name} | {k} | {em:.4f} / {e9:.4f} | {pm:.4f} / {p9:.4f} "
                f"| {em / pm:.2f} / {e9 / p9:.2f} |"
            )
        print(
            f"| {name} | all | {np.median(e):.4f} / {np.percentile(e, 90):.4f} "
            f"| {np.median(p):.4f} / {np.percentile(p, 90):.4f} "
            f"| {np.median(e) / np.median(p):.2f} / "
            f"{np.percentile(e, 90) / np.percentile(p, 90):.2f} |"
        )
    print()


def _turn(o: np.ndarray) -> np.ndarray:
    """Turning angle at each point over chords two points long (the sharpest turn is a corner)."""
    a = o - np.roll(o, 2, axis=0)
    b = np.roll(o, -2, axis=0) - o
    return np.abs(np.arctan2(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], (a * b).sum(axis=1)))


def _up_axis(o: np.ndarray, lm: np.ndarray) -> np.ndarray:
    v = o[lm[1]] - o[lm[3]]
    return np.asarray(o @ (v / np.linalg.norm(v)))


RULES = {
    "highest, given frame": lambda o, lm: o[:, 1],
    "highest along tip-to-cleft": _up_axis,
    "farthest from the tip": lambda o, lm: np.linalg.norm(o - o[lm[3]], axis=1),
    "farthest from the centroid": lambda o, lm: np.linalg.norm(o - o.mean(axis=0), axis=1),
    "sharpest turn": lambda o, lm: _turn(o),
}


def lobe_scatter() -> None:
    outlines, lms, _ = load_momocs("hearts")
    spacing = [
        np.linalg.norm(np.roll(o, -1, axis=0) - o, axis=1).mean() / np.sqrt(shoelace_area(o))
        for o in (np.asarray(o, np.float64) for o in outlines)
    ]
    print(
        f"## Hearts' lobe tops: outline points from the human landmark to a rule's point "
        f"({len(outlines)} hearts x 2 lobes; one point = {np.median(spacing):.4f} sqrt(area), "
        f"median)"
    )
    print()
    print("| rule | median | mean | share within 0 / 1 / 2 points |")
    print("|---|---:|---:|---|")
    for rule, score_of in RULES.items():
        off = []
        for o, lm in zip(outlines, lms):
            o, lm = np.asarray(o, np.float64), np.asarray(lm)
            n, h = len(o), score_of(o, lm)
            for k in (0, 2):
                w = (lm[k] + np.arange(-WINDOW, WINDOW + 1)) % n
                j = w[int(np.argmax(h[w]))]
                off.append(abs((j - lm[k] + n // 2) % n - n // 2))
        a = np.asarray(off)
        within = " / ".join(f"{np.mean(a <= d):.2f}" for d in (0, 1, 2))
        print(f"| {rule} | {np.median(a):.0f} | {a.mean():.2f} | {within} |")
    print()


def imm_chance(pairs: int | None) -> None:
    print(
        "## IMM: chance (every landmark carried to each landmark position in turn) and the default"
    )
    print()
    print("| part | chance median / p90 | default, rotated, median / p90 |")
    print("|---|---|---|")
    for part in ("endo", "epi"):
        outlines, _ = load_imm_cardiac(part)
        errs = []
        for o in (np.asarray(o, np.float64) for o in outlines):
            root = np.sqrt(shoelace_area(o))
            errs += [
                np.linalg.norm(np.roll(o, -s, axis=0) - o, axis=1) / root for s in range(len(o))
            ]
        chance = np.concatenate(errs)
        turned = rotated(outlines)
        n = len(outlines)
        res = evaluate(
            turned,
            [np.arange(len(o)) for o in outlines],
            pairs=n * (n - 1) if pairs is None else pairs,
            methods=("medial",),
        )["medial"]
        print(
            f"| {part} | {np.median(chance):.3f} / {np.percentile(chance, 90):.3f} "
            f"| {res['median']:.3f} / {res['p90']:.3f} |"
        )
    print()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--pairs", type=int, default=60)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--peer-points", type=int, default=200)
    ap.add_argument("--imm-pairs", type=int, default=None, help="IMM pairs (default: all ordered)")
    args = ap.parse_args()
    if available("momocs_outlines"):
        per_landmark(args.pairs, args.seed, args.peer_points)
        lobe_scatter()
    else:
        print("skip the Momocs sets: data absent (set MEDIALMARK_DATA)")
    if available("imm_cardiac_lv"):
        imm_chance(args.imm_pairs)
    else:
        print("skip IMM: data absent (set MEDIALMARK_DATA)")


if __name__ == "__main__":
    main()
