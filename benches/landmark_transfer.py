"""Landmark transfer: carry human landmarks from shape a to shape b through match(a, b).

Error = distance to b's own landmark / sqrt(area(b)), over a fixed seeded set of ordered pairs.
Sets: Momocs hearts (240 outlines, 4 landmarks) and nsfishes (218, 5), 500 ordered pairs each
(seed 0); IMM cardiac LV endo / epi (14 shapes, all 33 points are landmarks), all 14*13 = 182
ordered pairs. Tuning was done on seed 1 (200 pairs); report on seed 0.

    python benches/landmark_transfer.py [--pairs 500] [--seed 0] [--imm-smoothing S] [--rotate]

``--rotate``: every outline (with its landmarks) is first rotated about its centroid by an angle
drawn uniformly over the full circle (seeded, numpy default_rng(12345)), so every pair is in a
random relative pose. Rows: medialmark's default (``medial``, pose estimated), the paper's
method (``xie_heng``) and the baselines, all with the default ``pose="auto"``, and the default
with ``pose="fixed"`` (comparing the shapes as given).

As given (no ``--rotate``) the sets are pre-aligned, so the true relative rotation of every pair
is near 0: the script also counts the pairs the default turns by more than 60 degrees, and how
many of those and of the others ``Correspondence.pose_margin`` marks as unsure (below the
``lm.quality`` default, 1.25).
"""

from __future__ import annotations

import argparse
import inspect
import time

import numpy as np
from _peers import elastic_knots, even_arclength_knots, fraction_of_points, point_at_fraction

import medialmark as mm
from medialmark.datasets import available, load_imm_cardiac, load_momocs
from medialmark.evaluate_transfer import cyclic_map, evaluate, summarize
from medialmark.quality import assess

METHODS = ("medial", "xie_heng", "shape_context", "arclength")
FIXED = "medial pose=fixed"


def rotated(outlines: list[np.ndarray], seed: int = 12345) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    out = []
    for o in outlines:
        o = np.asarray(o, dtype=np.float64)
        t = rng.uniform(0.0, 2.0 * np.pi)
        rot = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
        c = o.mean(axis=0)
        out.append((o - c) @ rot.T + c)
    return out


PEERS = {
    "even arc length (similarity)": lambda ca, cb: even_arclength_knots(ca, cb, 1000),
    "elastic n=200": lambda ca, cb: elastic_knots(ca, cb, t=200),
    "elastic n=100": lambda ca, cb: elastic_knots(ca, cb, t=100),
}


POSE_MARGIN_MIN: float = inspect.signature(assess).parameters["pose_margin_min"].default


def pose_check(outlines, pairs, shape_options) -> tuple[int, int, int, int]:
    """On pre-aligned outlines: (pairs turned > 60 deg by the default, of those marked unsure,
    pairs not turned, of those marked unsure)."""
    shapes = [mm.Shape.from_points(np.asarray(o, np.float64), **shape_options) for o in outlines]
    turned = marked_turned = kept = marked_kept = 0
    for i, j in pairs:
        m = mm.match(shapes[i], shapes[j])
        unsure = m.pose_margin is not None and m.pose_margin < POSE_MARGIN_MIN
        if abs((np.degrees(m.rotation) + 180.0) % 360.0 - 180.0) > 60.0:
            turned += 1
            marked_turned += unsure
        else:
            kept += 1
            marked_kept += unsure
    return turned, marked_turned, kept, marked_kept


def peer_errors(outlines, lms, pairs, shape_options, peer) -> dict:
    """Transfer errors of a peer that maps perimeter fractions (benches/_peers.py)."""
    shapes = [mm.Shape.from_points(np.asarray(o, np.float64), **shape_options) for o in outlines]
    human = [np.asarray(o, np.float64)[np.asarray(li)] for o, li in zip(outlines, lms)]
    errs = []
    for i, j in pairs:
        ca, cb = np.asarray(shapes[i].contour), np.asarray(shapes[j].contour)
        ka, kb = peer(ca, cb)
        f = cyclic_map(ka, kb, fraction_of_points(ca, human[i]))[0]
        d = np.linalg.norm(point_at_fraction(cb, f) - human[j], axis=1)
        errs.append(d / np.sqrt(shapes[j].area))
    return summarize(np.stack(errs))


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
    ap.add_argument("--rotate", action="store_true", help="rotate every outline by a seeded angle")
    ap.add_argument(
        "--peers",
        default=",".join(PEERS),
        help="peer rows (fdasrsf for the elastic ones: pip install '.[bench]'); '' for none",
    )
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
        if args.rotate:
            outlines = rotated(outlines)
        t0 = time.perf_counter()
        fixed = evaluate(
            outlines,
            lms,
            pairs=n_pairs,
            seed=args.seed,
            methods=("medial",),
            shape_options=shape_options,
            pose="fixed",
        )["medial"]
        res = evaluate(
            outlines,
            lms,
            pairs=n_pairs,
            seed=args.seed,
            methods=METHODS,
            shape_options=shape_options,
        )
        dt = time.perf_counter() - t0
        res[FIXED] = fixed
        peers = [p for p in args.peers.split(",") if p]
        pair_list = res["pairs"]
        for p in peers:
            t1 = time.perf_counter()
            res[p] = peer_errors(outlines, lms, pair_list, shape_options, PEERS[p])
            print(f"  {p}: {(time.perf_counter() - t1) / len(pair_list) * 1000:.0f} ms/pair")
        for m in (*METHODS, FIXED, *peers):
            r = res[m]
            rows.append((name, len(res["pairs"]), m, r["mean"], r["median"], r["p90"]))
        print(f"{name}: {len(res['pairs'])} pairs, {dt:.1f} s", flush=True)
        if not args.rotate:
            t, mt, k, mk = pose_check(outlines, pair_list, shape_options)
            print(
                f"  {name}: the default turned {t} of {len(pair_list)} pairs by > 60 deg; "
                f"pose_margin < {POSE_MARGIN_MIN} marks {mt} of them and {mk} of the other {k}",
                flush=True,
            )
    print()
    print("| set | pairs | method | mean | median | p90 |")
    print("|---|---|---|---|---|---|")
    for name, n, m, mean, med, p90 in rows:
        print(f"| {name} | {n} | {m} | {mean:.4f} | {med:.4f} | {p90:.4f} |")


if __name__ == "__main__":
    main()
