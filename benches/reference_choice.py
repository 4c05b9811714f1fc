"""Sampled vs exact reference choice (issue 6): agreement, criterion rank and model quality.

    python benches/reference_choice.py [--seeds 10] [--candidates-small 4]
        [--candidates-large 16] [--sets hearts,mpeg7,kimia_hands,aug] [--json OUT]

For each set, ``mm.landmark(..., reference="exact")`` and ``mm.landmark(..., reference="sampled",
candidates=k, seed=s)`` for seeds ``s = 0..9`` (``k = 4`` on sets of at most 40 shapes, so that
the first round does not already hold most of the set, ``k = 16``, the default, above).

Sets
----
``hearts``
    Momocs hearts: 240 outlines with 4 human landmarks, shape options as ``medialmark evaluate
    --dataset momocs:hearts`` (1024 contour samples, Gaussian smoothing of one mean polygon edge).
``mpeg7:<class>``
    Ten MPEG-7 classes of 20 masks each (``--mpeg7-classes``), default shape options.
``kimia_hands``
    Kimia-99 class 7 (11 hands).
``aug:<class>``
    200 augmented copies of one MPEG-7 class (default ``camel``): variants 1..10 of each of its
    20 masks, made by ``benches/_augment.py``'s :func:`augment` exactly as ``scale.py`` makes them
    (same seeds), kept in memory.

Reported
--------
* agreement: the fraction of seeds whose sampled reference is the exact one;
* rank: the picked shape's rank (0 = the exact reference) in the exact criterion
  ``crit(r) = sum_j costs[r, j] / pairs[r, j]`` computed from the exact run's full cost table, and
  its excess ``crit(picked) / crit(exact) - 1``. Matches counted: ``C (S - 1)`` for the ``C``
  cost rows (``C = S`` for exact) plus the ``S - 1`` transfers from the reference; The pair counts come from ``lm.pair_counts`` when
  the result has them; otherwise they are recounted with ``mm.match`` on the same shapes (the
  pairwise costs use the gamma-samples on both sides, as ``match`` does) and the run checks that
  the recomputed criterion's argmin is the exact reference;
* model measures of the exact- and the sampled-reference landmarks: compactness ``C(3)`` (sum of
  the variances of modes 1-3), generalisation ``G(3)`` and specificity ``S(3)`` (1000 samples,
  seed 0) from :mod:`medialmark.model`, as ``medialmark evaluate`` computes them (Procrustes
  frame, mean shape at unit centroid size); for the sampled runs their mean over seeds, range,
  and the mean absolute and mean relative difference to the exact run;
* hearts only, landmark transfer through the groupwise landmarks: the reference's 4 human
  landmarks are carried to every other shape (and, second figure, shape ``a``'s to shape ``b``
  for 500 seeded ordered pairs) by piecewise arc-length interpolation between consecutive
  groupwise landmarks along the contours (:func:`medialmark.evaluate_transfer.transfer_error`
  with the groupwise landmarks' contour parameters as the pairs), error in units of
  ``sqrt(area(b))`` as in ``benches/landmark_transfer.py``.
"""

from __future__ import annotations

import argparse
import inspect
import json
import math
import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Any, cast

import numpy as np
import numpy.typing as npt
from _augment import augmented_copy, source_paths

import medialmark as mm
from medialmark import datasets
from medialmark.contour import contour_parameter
from medialmark.evaluate_transfer import sample_pairs, transfer_error
from medialmark.model import ShapeModel, compactness, generalization, specificity

FloatArray = npt.NDArray[np.float64]

MPEG7_CLASSES = (
    "apple",
    "bell",
    "Bone",
    "camel",
    "children",
    "deer",
    "elephant",
    "fish",
    "hammer",
    "horse",
)


@dataclass
class ShapeSet:
    """One test set: inputs for ``mm.landmark`` and, for hearts, human landmarks."""

    name: str
    inputs: list[Any]
    shape_options: dict[str, Any] = field(default_factory=dict)
    human: list[FloatArray] | None = None


def load_sets(names: Sequence[str], classes: Sequence[str], aug_class: str) -> list[ShapeSet]:
    out: list[ShapeSet] = []
    for name in names:
        if name == "hearts":
            # The outlines, human landmarks and shape options of ``evaluate --dataset``.
            d = datasets.load_dataset("momocs:hearts")
            if d.human_landmarks is None:
                raise ValueError("hearts: no landmarks")
            out.append(
                ShapeSet("hearts", list(d.outlines), d.shape_options, list(d.human_landmarks))
            )
        elif name == "mpeg7":
            out += [ShapeSet(f"mpeg7:{c}", list(datasets.mpeg7_paths(c))) for c in classes]
        elif name == "kimia_hands":
            out.append(ShapeSet("kimia_hands", list(datasets.kimia_paths(7))))
        elif name == "aug":
            sources = source_paths()
            members = [i for i, p in enumerate(sources) if p.stem.rsplit("-", 1)[0] == aug_class]
            if not members:
                raise ValueError(f"aug: no MPEG-7 class {aug_class!r}")
            masks = [
                augmented_copy(sources, (v - 1) * len(sources) + i, 0)[2]
                for v in range(1, 11)
                for i in members
            ]
            out.append(ShapeSet(f"aug:{aug_class}", masks))
        else:
            raise ValueError(f"unknown set {name!r}")
    return out


def run_landmark(inputs: Sequence[Any], opts: dict[str, Any], **ref: Any) -> mm.Landmarks:
    """``mm.landmark`` with a reference choice (``reference=``, ``candidates=``, ``seed=``)."""
    if "reference" not in inspect.signature(mm.landmark).parameters:
        raise RuntimeError("this medialmark has no reference= argument: rebuild it")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return mm.landmark(inputs, progress=False, shape_options=opts, **ref)


def exact_criterion(lm: mm.Landmarks) -> tuple[FloatArray, str]:
    """``crit[r] = sum_j costs[r, j] / pairs[r, j]`` of an exact run, and where the pairs came from."""
    costs = np.asarray(lm.costs, dtype=np.float64)
    s = lm.n_shapes
    if costs.shape != (s, s):
        raise ValueError(f"exact costs: expected ({s}, {s}), got {costs.shape}")
    counts = getattr(lm, "pair_counts", None)
    source = "lm.pair_counts"
    if counts is None:
        source = "recounted with mm.match"
        counts = np.zeros((s, s))
        for r in range(s):
            for j in range(s):
                if j != r:
                    m = mm.match(lm.shapes[r], lm.shapes[j], gamma=lm.gamma, method=lm.method)
                    counts[r, j] = len(m.points_a)
    counts = np.asarray(counts, dtype=np.float64).reshape(s, s)
    mean = costs / np.maximum(counts, 1)  # as groupwise.rs: max(pairs, 1)
    np.fill_diagonal(mean, 0.0)
    return np.asarray(mean.sum(axis=1), dtype=np.float64), source


def measures(points: FloatArray, n_samples: int = 1000) -> dict[str, float]:
    """``C(3)``, ``G(3)``, ``S(3)`` of a model of ``points`` (NaN where there are fewer modes)."""
    model = ShapeModel.fit(points)
    c, _ = compactness(model)
    g, _ = generalization(points, 3)
    sp, _ = specificity(points, 3, n_samples=n_samples, seed=0)

    def third(v: FloatArray) -> float:
        return float(v[min(2, len(v) - 1)]) if len(v) else math.nan

    return {"C3": third(c), "G3": third(g), "S3": third(sp)}


def groupwise_transfer(
    lm: mm.Landmarks, human: Sequence[FloatArray], pairs: Sequence[tuple[int, int]]
) -> FloatArray:
    """Transfer errors of human landmarks from ``a`` to ``b`` through the groupwise landmarks.

    The pairs of :func:`transfer_error` are the groupwise landmarks' contour parameters on ``a``
    and on ``b`` (landmark ``l`` of ``a`` corresponds to landmark ``l`` of ``b``).
    """
    params = [
        contour_parameter(np.asarray(sh.contour), lm.points[k]) for k, sh in enumerate(lm.shapes)
    ]
    errs = []
    for a, b in pairs:
        # The groupwise landmarks run the same way round on every shape (no reflection here).
        corr = SimpleNamespace(indices_a=params[a], positions_b=params[b], reflected=False)
        errs.append(transfer_error(cast(Any, corr), lm.shapes[a], lm.shapes[b], human[a], human[b]))
    return np.asarray(np.concatenate(errs), dtype=np.float64)


def evaluate_set(ss: ShapeSet, seeds: int, k_small: int, k_large: int) -> dict[str, Any]:
    t0 = time.perf_counter()
    exact = run_landmark(ss.inputs, ss.shape_options, reference="exact")
    t_exact = time.perf_counter() - t0
    s = exact.n_shapes
    human = ss.human
    if human is not None and exact.failed:
        kept = set(exact.sources)
        human = [h for i, h in enumerate(human) if str(i) in kept]
    crit, crit_source = exact_criterion(exact)
    order = np.argsort(crit, kind="stable")
    rank_of = np.empty(s, dtype=np.int64)
    rank_of[order] = np.arange(s)
    best = exact.reference
    k = k_small if s <= 40 else k_large
    pair_list = sample_pairs(s, 500, seed=0)

    cache: dict[int, tuple[FloatArray, dict[str, float]]] = {}

    def quality(lm: mm.Landmarks) -> dict[str, float]:
        pts = np.asarray(lm.points, dtype=np.float64)
        hit = cache.get(lm.reference)
        if hit is not None:
            diff = float(np.max(np.abs(hit[0] - pts)))
            if diff > 1e-9:  # same reference, different landmarks: measure it anyway
                print(f"  note: reference {lm.reference} gave landmarks {diff:.3g} apart")
            else:
                return hit[1]
        q = measures(pts)
        if human is not None:
            others = [(lm.reference, j) for j in range(s) if j != lm.reference]
            q["transfer_ref"] = float(np.mean(groupwise_transfer(lm, human, others)))
            q["transfer_pairs"] = float(np.mean(groupwise_transfer(lm, human, pair_list)))
        cache[lm.reference] = (pts, q)
        return q

    q_exact = quality(exact)
    runs = []
    for seed in range(seeds):
        t0 = time.perf_counter()
        lm = run_landmark(ss.inputs, ss.shape_options, reference="sampled", candidates=k, seed=seed)
        dt = time.perf_counter() - t0
        if lm.sources != exact.sources:
            raise RuntimeError(f"{ss.name}: sampled run kept other shapes than the exact run")
        rows = len(np.asarray(getattr(lm, "cost_rows", np.arange(s))))
        r = lm.reference
        runs.append(
            {
                "seed": seed,
                "reference": r,
                "same": r == best,
                "rank": int(rank_of[r]),
                "excess": float(crit[r] / crit[best] - 1.0),
                "cost_rows": rows,
                "matches": rows * (s - 1) + (s - 1),
                "seconds": dt,
                "measures": quality(lm),
            }
        )
    return {
        "set": ss.name,
        "S": s,
        "L": exact.n_landmarks,
        "failed": len(exact.failed),
        "candidates": k,
        "exact_reference": best,
        "exact_reference_source": Path(exact.sources[best]).name,
        "criterion_argmin": int(order[0]),
        "criterion_source": crit_source,
        "exact_seconds": t_exact,
        "exact_matches": s * (s - 1) + (s - 1),
        "exact_measures": q_exact,
        "sampled": runs,
    }


def agreement_table(results: Sequence[dict[str, Any]]) -> str:
    out = [
        "| set | S | L | k | exact ref | picks (seeds 0..) | agree | mean rank | max rank "
        "| mean excess | mean rows C | matches sampled / exact | time sampled / exact s |",
        "|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in results:
        runs = r["sampled"]
        picks = ",".join(str(x["reference"]) for x in runs)
        agree = np.mean([x["same"] for x in runs])
        ranks = [x["rank"] for x in runs]
        out.append(
            f"| {r['set']} | {r['S']} | {r['L']} | {r['candidates']} | {r['exact_reference']} "
            f"| {picks} | {agree:.0%} | {np.mean(ranks):.1f} | {max(ranks)} "
            f"| {100 * np.mean([x['excess'] for x in runs]):.2f}% "
            f"| {np.mean([x['cost_rows'] for x in runs]):.1f} "
            f"| {np.mean([x['matches'] for x in runs]):,.0f} / {r['exact_matches']:,} "
            f"| {np.mean([x['seconds'] for x in runs]):.1f} / {r['exact_seconds']:.1f} |"
        )
    return "\n".join(out)


def _g(x: float) -> str:
    return "-" if not math.isfinite(x) else f"{x:.4g}"


def measures_table(results: Sequence[dict[str, Any]]) -> str:
    out = [
        "| set | measure | exact | sampled mean | sampled min – max | mean abs. diff "
        "| mean rel. diff | max rel. diff |",
        "|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for r in results:
        for key in r["exact_measures"]:
            e = r["exact_measures"][key]
            v = np.array([x["measures"][key] for x in r["sampled"]])
            rel = (v - e) / e if e else np.full_like(v, math.nan)
            out.append(
                f"| {r['set']} | {key} | {_g(e)} | {_g(float(np.mean(v)))} "
                f"| {_g(float(v.min()))} – {_g(float(v.max()))} "
                f"| {_g(float(np.mean(np.abs(v - e))))} | {100 * np.mean(rel):+.2f}% "
                f"| {100 * np.max(np.abs(rel)):.2f}% |"
            )
    return "\n".join(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--seeds", type=int, default=10, help="sampled runs with seeds 0..N-1")
    ap.add_argument("--candidates-small", type=int, default=4, help="k for sets of <= 40 shapes")
    ap.add_argument("--candidates-large", type=int, default=16, help="k for larger sets")
    ap.add_argument("--sets", default="hearts,mpeg7,kimia_hands,aug")
    ap.add_argument("--mpeg7-classes", default=",".join(MPEG7_CLASSES))
    ap.add_argument("--aug-class", default="camel", help="MPEG-7 class of the augmented set")
    ap.add_argument("--json", type=Path, help="write all results to this JSON file")
    args = ap.parse_args()
    print(f"medialmark {mm.__version__}")
    sets = load_sets(args.sets.split(","), args.mpeg7_classes.split(","), args.aug_class)
    results = []
    for ss in sets:
        t0 = time.perf_counter()
        r = evaluate_set(ss, args.seeds, args.candidates_small, args.candidates_large)
        note = (
            ""
            if r["criterion_argmin"] == r["exact_reference"]
            else f" (criterion argmin {r['criterion_argmin']} != reference!)"
        )
        print(
            f"{ss.name}: S={r['S']}, exact ref {r['exact_reference']}, picks "
            f"{[x['reference'] for x in r['sampled']]}, criterion from "
            f"{r['criterion_source']}{note}, {time.perf_counter() - t0:.0f} s",
            flush=True,
        )
        results.append(r)
    print()
    print(
        "Rank: position of the picked shape in the exact criterion sum_j costs[r,j]/pairs[r,j] "
        "(0 = the exact reference); excess = crit(picked)/crit(exact) - 1."
    )
    print()
    print(agreement_table(results))
    print()
    print(
        "C3 = variance of modes 1-3, G3 = G(3), S3 = S(3) (1000 samples, seed 0), Procrustes "
        "frame at unit mean size; transfer_ref = mean error of the reference's human landmarks "
        "carried to the other shapes, transfer_pairs = over 500 seeded ordered pairs, both in "
        "units of sqrt(area)."
    )
    print()
    print(measures_table(results))
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
