"""Ground-truth correspondence (issue 11): known smooth warps of real masks, error along the contour.

    python benches/correspondence_gt.py [--set mpeg7|kimia|both] [--split tune|heldout]
        [--pairs 60] [--seed 0[,1,...]] [--methods LABEL,LABEL,...] [--json OUT] [--dump DIR]
        [--classes CLASS,CLASS,...] [--turns 8]

For a source mask A (a real silhouette, re-rasterised to sqrt(area) = ``--source-size`` pixels so
that Kimia-99's 128-pixel shapes and MPEG-7's larger ones are comparable) a warp W = S o D is drawn:

D(x) = x + sum_k a_k exp(-|x - c_k|^2 / (2 s_k^2))
    3-5 Gaussian bumps, centres near the outline, widths 0.2-0.5 sqrt(area(A)), amplitudes scaled so
    that the outline's largest displacement is a target drawn uniform in 3-8 % of sqrt(area(A));
    det(grad D) > 0 (with a 0.05 margin) is checked on a grid covering the shape with a margin of
    0.5 sqrt(area) and the amplitudes shrink until it holds (the draw is repeated if that pushes the
    displacement below 3 %).
S(x) = scale R(theta) x + t
    theta stratified uniform over [0, 360) (pair i of N: (i + U) 360 / N), scale uniform in 0.5-2,
    t places the result on a canvas with a margin.

Mask B is A re-rasterised through the inverse map: every output pixel centre y (x = column,
y = row, as ``Shape.contour``) goes to x = D^-1(S^-1(y)) (Newton on D) and takes A's bilinear
value >= 0.5 there. The "noisy" B adds, seeded, 3-5 specks (discs of radius 1-3 px just outside
the outline, alternately attached and detached) and 3-5 notches (discs of radius 1-3 px bitten out
of the outline, never cutting the shape in two) to the same clean B.

Truth: for a point p of A's contour (``mm.Shape.from_mask(A).contour``) the partner is the point
of B's contour nearest to W(p) (``contour.contour_parameter``). 40 points at even arc
length on A are carried to B by each method's correspondence (piecewise linear in perimeter
fraction through its knots, ``evaluate_transfer.cyclic_map``); the error is the cyclic arc-length
distance on B to the true partner, in % of sqrt(area(B)). Reported: mean, p90, gross rate (share
of points above 5 %), the worst / best ratio of the 8 rotation bins' (45 degrees each) means, and
the time per match. The tables are given over all cases and again without the flagged ones: a
case is flagged when B's clean outline is not W(A's outline) to within 3 px (Hausdorff; a thin
slit or gap closed or opened in the re-rasterisation), or when a cyclic shift at least 5 % of the
perimeter away from the truth fits B by a similarity with less than twice the residual of the
truth (a near-symmetric source: rotating devices, stars; the truth is then ambiguous).

Methods (``--methods``, comma-separated labels):

``medialmark`` / ``medialmark pose=fixed`` / ``xie_heng``
    ``mm.match(a, b, **kw)`` with ``{}``, ``{"pose": "fixed"}``, ``{"method": "xie_heng"}``
    (any ``medialmark key=value ...`` label passes those keywords, e.g. ``medialmark
    pose_candidates=6``); the
    knots are ``points_a`` / ``points_b``. ``medialmark rotation_invariant`` (shape-context angles
    from the local tangent, ``{"rotation_invariant": True}``) is a reference row. A keyword the installed build rejects (TypeError or
    ValueError on a probe pair) gives the row "skipped: not available". Timed from the two masks
    (two ``Shape.from_mask`` plus the match), fresh shapes for every method.
``even arc length``
    Both contours resampled at 1000 points of even arc length; the cyclic shift whose similarity
    Procrustes fit (complex least squares: rotation, scale, translation) has the least residual,
    found with one FFT cross-correlation and refined to a fraction of a step by a parabola.
``elastic`` / ``elastic n=100``
    fdasrsf (Srivastava et al.'s square-root velocity framework) at 200 / 100 points per curve:
    ``curve_functions.find_rotation_and_seed_coord`` does rotation and dynamic-programming
    reparametrisation for a fixed seed (``closed=0``: one DP). fdasrsf's own seed search for closed
    curves (``closed=1``) runs one DP per 4th start point, 51 DPs or about 20 s at 200 points, so
    the candidate seeds here are the ``--elastic-seeds`` (default 2) best cyclic shifts of the
    coordinate Procrustes correlation, at least 5 % of the perimeter apart, each aligned by
    fdasrsf, and the lowest elastic energy wins. ``elastic full-seed`` (not in the default list;
    about 20 s a match) is fdasrsf's exhaustive ``closed=1`` search at 200 points. The map from
    A's points to B's is read off the aligned, reparametrised curve (its points rotated back onto
    B's resampled polygon and projected onto B's contour). The bench checks once that an identical
    pair maps to the identity. Peers are timed from the two contours.

Splits: MPEG-7 classes alternately in alphabetical order (lists below), Kimia-99 classes 1, 3, 5, 7
(tune) and 2, 4, 6, 8, 9 (held out); pair i of a set draws its source shape, its warp and its noise
from ``numpy.random.default_rng([seed, set, split, i, ...])``. Pair ids are
``set:split:i:file-stem`` (``@seed`` appended when ``--seed`` lists several seeds, whose pairs
are pooled: each seed's rotations are stratified over the circle). ``--turns 8`` draws each
pair 8 times, the same source, deformation, scale and noise seed turned 0, 45, ... 315 degrees
further (ids end in ``~k``): every rotation bin then holds the same pairs, so that the bin ratio
measures the rotation alone and not which pairs fell in which bin, and a table counts the pairs
right at every turn, wrong at every turn, or mixed (the rotation decided). ``--classes device1,device3`` replaces the split by every shape of
those MPEG-7 classes in turn (ids ``mpeg7:classes:i:file-stem``, seeded apart from the splits): a
stress set such as the rotating devices, whose near-symmetric copies the splits meet only a few
times. Default run (both sets, held out, 60 pairs each, all default methods):
about 9 minutes on 2 shared cores (elastic 1.2 s a match, pair generation 70 s, medialmark 20-60 ms).
"""

from __future__ import annotations

import argparse
import inspect
import json
import re
import sys
import time
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from _ground_truth import (
    GROSS,
    N_BINS,
    N_QUERY,
    SETS,
    SPLITS,
    BoolArray,
    Case,
    FloatArray,
    Pair,
    Warp,
    case_errors,
    even_arclength,
    flagged,
    make_case,
    make_pairs,
    summarize,
)
from _peers import elastic_knots, fraction_of_points

import medialmark as mm
from medialmark import datasets
from medialmark.evaluate_transfer import cyclic_map
from medialmark.quality import assess

# Methods: fn(case) -> (knots_a, knots_b) in perimeter fractions; the wall time is measured around it.
Method = Callable[[Case], tuple[FloatArray, FloatArray]]


# A pose margin below this marks a match whose pose medialmark itself is unsure of: the default
# of ``lm.quality`` (``medialmark.quality.assess``), one home for the threshold.
POSE_MARGIN_MIN: float = inspect.signature(assess).parameters["pose_margin_min"].default

# A pair whose 40 points are off by more than this on average (% of sqrt(area(B))) is a wrong
# pair in ``--turns``' report: the gross threshold of a point, applied to the pair's mean.
GROSS_PAIR: float = GROSS


def medialmark_method(kw: dict[str, Any]) -> Method:
    """A medialmark row; after each call ``run.pose_margin`` holds the match's pose margin."""

    def run(case: Case) -> tuple[FloatArray, FloatArray]:
        run.pose_margin = None  # type: ignore[attr-defined]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            sa, sb = mm.Shape.from_mask(case.a), mm.Shape.from_mask(case.b)
        m = mm.match(sa, sb, **kw)
        run.pose_margin = m.pose_margin  # type: ignore[attr-defined]
        pa, pb = np.asarray(m.points_a), np.asarray(m.points_b)
        return fraction_of_points(case.ca, pa), fraction_of_points(case.cb, pb)

    return run


def elastic_method(t: int = 200, seeds: int = 2, full: bool = False) -> Method:
    def run(case: Case) -> tuple[FloatArray, FloatArray]:
        return elastic_knots(case.ca, case.cb, t=t, seeds=seeds, full=full)

    return run


def _keyword_value(text: str) -> Any:
    """A ``key=value`` value of a method label: bool, int, float or string."""
    if text in ("True", "False"):
        return text == "True"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def method_row(label: str, elastic_seeds: int) -> tuple[str, Any] | None:
    """The row of a method label: a named one, or ``medialmark k=v k=v`` (any match keywords)."""
    named = method_table(elastic_seeds)
    if label in named:
        return named[label]
    words = label.split()
    if words and words[0] == "medialmark" and len(words) > 1 and all("=" in w for w in words[1:]):
        return ("mm", {k: _keyword_value(v) for k, v in (w.split("=", 1) for w in words[1:])})
    return None


def method_table(elastic_seeds: int) -> dict[str, tuple[str, Any]]:
    """label -> (kind, payload): medialmark rows carry their match keywords."""
    return {
        "medialmark": ("mm", {}),
        "medialmark pose=fixed": ("mm", {"pose": "fixed"}),
        "xie_heng": ("mm", {"method": "xie_heng"}),
        "medialmark rotation_invariant": ("mm", {"rotation_invariant": True}),
        "even arc length": ("peer", even_arclength),
        "elastic": ("elastic", {"t": 200, "seeds": elastic_seeds}),
        "elastic n=100": ("elastic", {"t": 100, "seeds": elastic_seeds}),
        "elastic full-seed": ("elastic", {"t": 200, "full": True}),
    }


DEFAULT_METHODS = (
    "medialmark",
    "medialmark pose=fixed",
    "xie_heng",
    "medialmark rotation_invariant",
    "even arc length",
    "elastic",
    "elastic n=100",
)


def _probe_pair() -> tuple[BoolArray, BoolArray]:
    gy, gx = np.mgrid[0:80, 0:80]
    a = (gx - 40) ** 2 / 30**2 + (gy - 40) ** 2 / 15**2 <= 1
    b = ((gx - 40) ** 2 / 15**2 + (gy - 40) ** 2 / 28**2 <= 1) | (
        (gx - 55) ** 2 + (gy - 40) ** 2 <= 36
    )
    return a, b


def resolve_method(label: str, kind: str, payload: Any) -> Method | None:
    """The runnable method, or None when the installed medialmark rejects its keywords."""
    if kind == "mm":
        a, b = _probe_pair()
        try:
            mm.match(a, b, **payload)
        except (TypeError, ValueError) as exc:
            print(f"{label}: skipped: not available ({type(exc).__name__}: {exc})", flush=True)
            return None
        return medialmark_method(payload)
    if kind == "elastic":
        try:
            return elastic_method(**payload)
        except ImportError as exc:
            print(f"{label}: skipped: not available (fdasrsf: {exc})", flush=True)
            return None
    return payload  # type: ignore[no-any-return]


def check_identity(method: Method, a: BoolArray) -> float:
    """Largest |map(f) - f| (perimeter fraction) of ``method`` on the pair (A, A)."""
    case = make_case(a, a, Warp.identity())
    ka, kb = method(case)
    f = np.linspace(0.0, 1.0, 200, endpoint=False)
    carried, _ = cyclic_map(ka, kb, f)
    return float(np.max(np.abs(np.mod(carried - f + 0.5, 1.0) - 0.5)))


# ---------------------------------------------------------------------------------------------
# Summaries


def print_tables(results: dict[str, Any], labels: Sequence[str], title: str) -> None:
    print(f"\n### {title}\n")
    print(
        "| method | clean mean | clean p90 | clean gross % | clean bin ratio "
        "| noisy mean | noisy p90 | noisy gross % | noisy bin ratio | ms / match |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for label in labels:
        r = results.get(label)
        if r is None:
            print(f"| {label} | skipped: not available | | | | | | | | |")
            continue
        c, n = r["clean"], r["noisy"]
        fails = r["failures"]
        note = f" ({fails} failed)" if fails else ""
        print(
            f"| {label}{note} | {c['mean']:.2f} | {c['p90']:.2f} | {c['gross_pct']:.1f} "
            f"| {c['bin_ratio']:.2f} | {n['mean']:.2f} | {n['p90']:.2f} | {n['gross_pct']:.1f} "
            f"| {n['bin_ratio']:.2f} | {r['ms_per_match']:.1f} |"
        )
    print(f"\nMean error per rotation bin ({360 // N_BINS}° each, from 0°), clean / noisy:\n")
    heads = " | ".join(f"{k * 360 // N_BINS}°" for k in range(N_BINS))
    print(f"| method | variant | {heads} |")
    print("|---|---|" + "---:|" * N_BINS)
    for label in labels:
        r = results.get(label)
        if r is None:
            continue
        for v in ("clean", "noisy"):
            cells = " | ".join(f"{m:.2f}" for m in r[v]["bin_means"])
            print(f"| {label} | {v} | {cells} |")


def print_turns(pids: Sequence[str], per_pair: dict[str, Any], turns: int) -> None:
    """How each pair's turns agree (``pids``: the turned pairs' ids, ``~k`` marking the turn):
    pairs right (mean error <= GROSS_PAIR) at every turn, wrong at every turn, or right at
    some turns and wrong at others (the rotation decided), and the largest spread of a pair's
    mean error over its turns."""
    groups: dict[str, list[int]] = {}
    for i, pid in enumerate(pids):
        groups.setdefault(re.sub(r"~\d+", "", pid), []).append(i)
    print(f"\n### Each pair at {turns} turns (wrong: mean error above {GROSS_PAIR} %)\n")
    print("| method | variant | pairs | right at every turn | wrong at every turn | mixed "
          "| median / largest spread (max - min mean over the turns) |")  # fmt: skip
    print("|---|---|---:|---:|---:|---:|---|")
    mixed_lines = []
    for label, pp in per_pair.items():
        for variant, means in pp.items():
            m = np.asarray(means)
            right = wrong = 0
            spreads = []
            for b, idx in groups.items():
                wrongs = m[idx] > GROSS_PAIR
                spreads.append(float(m[idx].max() - m[idx].min()))
                if wrongs.all():
                    wrong += 1
                elif not wrongs.any():
                    right += 1
                else:
                    turns_text = " ".join(f"{x:.1f}" for x in m[idx])
                    mixed_lines.append(f"- {label}, {variant}: {b}: {turns_text}")
            mixed = len(groups) - right - wrong
            print(f"| {label} | {variant} | {len(groups)} | {right} | {wrong} | {mixed} "
                  f"| {np.median(spreads):.2f} / {max(spreads):.2f} |")  # fmt: skip
    if mixed_lines:
        print("\nMixed pairs, mean error (% of sqrt(area(B))) at turn 0, 1, ...:\n")
        print("\n".join(mixed_lines))


# ---------------------------------------------------------------------------------------------


def main(argv: Sequence[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--set", choices=("mpeg7", "kimia", "both"), default="both")
    ap.add_argument("--split", choices=SPLITS, default="heldout")
    ap.add_argument("--pairs", type=int, default=60, help="pairs per set (default 60)")
    ap.add_argument(
        "--classes",
        default="",
        help="comma-separated MPEG-7 classes: every shape of them in turn instead of a split "
        "(a stress set, e.g. the rotating devices device1,device3,device5,device7)",
    )
    ap.add_argument(
        "--seed",
        default="0",
        help="seed, or comma-separated seeds whose pairs are pooled (ids then end in @seed)",
    )
    ap.add_argument(
        "--turns",
        type=int,
        default=1,
        help="each pair this many times, turned evenly round the circle (8: every rotation "
        "bin holds the same pairs, so the bin ratio measures the rotation alone)",
    )
    ap.add_argument("--methods", default=",".join(DEFAULT_METHODS), help="comma-separated labels")
    ap.add_argument(
        "--source-size", type=float, default=100.0, help="sqrt(area(A)) in px; 0 = as stored"
    )
    ap.add_argument(
        "--elastic-seeds", type=int, default=2, help="candidate seeds per elastic match"
    )
    ap.add_argument("--json", type=Path, default=None, help="write all numbers here")
    ap.add_argument("--dump", type=Path, default=None, help="write each pair's masks (npz) here")
    ap.add_argument("--worst", type=int, default=5, help="list the worst pairs of each method")
    args = ap.parse_args(argv)

    labels = [s.strip() for s in args.methods.split(",") if s.strip()]
    rows = {x: method_row(x, args.elastic_seeds) for x in labels}
    unknown = [x for x, row in rows.items() if row is None]
    if unknown:
        known = ", ".join(method_table(args.elastic_seeds))
        ap.error(f"unknown methods {unknown}; known: {known}, or 'medialmark key=value ...'")
    table = {x: row for x, row in rows.items() if row is not None}
    classes = tuple(c.strip() for c in args.classes.split(",") if c.strip())
    sets = SETS if args.set == "both" else (args.set,)
    if classes:
        sets = ("mpeg7",)
    sets = tuple(s for s in sets if _available(s))
    if not sets:
        print(f"no data under {datasets.data_root()}: nothing to do")
        return

    t0 = time.perf_counter()
    pairs: list[Pair] = []
    seeds = [int(x) for x in str(args.seed).split(",") if x.strip()]
    for seed in seeds:
        for s in sets:
            drawn = make_pairs(
                s, args.split, args.pairs, seed, args.source_size, classes, args.turns
            )
            if len(seeds) > 1:
                for p in drawn:
                    p.pid = f"{p.pid}@{seed}"
            pairs += drawn
    t_pairs = time.perf_counter() - t0
    split = f"classes {','.join(classes)}" if classes else args.split
    print(
        f"{len(pairs)} pairs ({', '.join(sets)}, {split}, seed {args.seed}) in {t_pairs:.1f} s",
        flush=True,
    )
    cases = {
        "clean": [make_case(p.a, p.b, p.warp) for p in pairs],
        "noisy": [make_case(p.a, p.b_noisy, p.warp) for p in pairs],
    }
    rot = np.array([np.degrees(p.warp.theta) for p in pairs])
    flags = {
        v: [flagged(cases["clean"][i], c) for i, c in enumerate(cs)] for v, cs in cases.items()
    }
    for v, fl in flags.items():
        listed = [f"{pairs[i].pid} {f}" for i, f in enumerate(fl) if f]
        print(f"flagged ({v}, {len(listed)}): {'; '.join(listed) or 'none'}", flush=True)
    if args.dump is not None:
        args.dump.mkdir(parents=True, exist_ok=True)
        for p in pairs:
            np.savez_compressed(
                args.dump / f"{p.pid.replace(':', '_')}.npz", a=p.a, b=p.b, b_noisy=p.b_noisy
            )

    results: dict[str, Any] = {}
    per_pair: dict[str, Any] = {}
    for label in labels:
        kind, payload = table[label]
        method = resolve_method(label, kind, payload)
        if method is None:
            continue
        if kind == "elastic":
            t1 = time.perf_counter()
            dev = check_identity(method, pairs[0].a)
            print(f"{label}: identical pair -> max |map - id| = {dev:.2e} of the perimeter "
                  f"({1e3 * (time.perf_counter() - t1):.0f} ms)", flush=True)  # fmt: skip
        out: dict[str, Any] = {"failures": 0}
        times: list[float] = []
        pp: dict[str, list[float]] = {}
        for variant, cs in cases.items():
            err = np.empty((len(cs), N_QUERY))
            unsure = np.zeros(len(cs), dtype=bool)
            for i, case in enumerate(cs):
                t1 = time.perf_counter()
                try:
                    ka, kb = method(case)
                    err[i] = case_errors(case, ka, kb)
                    margin = getattr(method, "pose_margin", None)
                    unsure[i] = margin is not None and margin < POSE_MARGIN_MIN
                except Exception as exc:  # a failed match counts as the worst error
                    out["failures"] += 1
                    err[i] = 0.5 * case.unit
                    print(f"  {label} {variant} {pairs[i].pid}: {type(exc).__name__}: {exc}")
                times.append(time.perf_counter() - t1)
            out[variant] = summarize(err, rot)
            keep = np.array([not f for f in flags[variant]])
            out[f"{variant}_unflagged"] = summarize(err[keep], rot[keep])
            if hasattr(method, "pose_margin"):
                out[f"{variant}_sure"] = summarize(err[~unsure], rot[~unsure])
                out[f"{variant}_unsure"] = [pairs[i].pid for i in np.flatnonzero(unsure)]
            for s in sets:
                sel = np.array([p.pid.startswith(s + ":") for p in pairs])
                out[f"{variant}_{s}"] = summarize(err[sel], rot[sel])
            pp[variant] = err.mean(axis=1).tolist()
        out["ms_per_match"] = 1e3 * float(np.mean(times))
        results[label] = out
        per_pair[label] = pp
        print(
            f"{label}: clean {out['clean']['mean']:.2f}, noisy {out['noisy']['mean']:.2f} "
            f"({out['ms_per_match']:.0f} ms/match)",
            flush=True,
        )

    print_tables(
        results, labels, f"{' + '.join(sets)}, {split}, {len(pairs)} pairs, seed {args.seed}"
    )
    n_flag = {v: sum(map(bool, fl)) for v, fl in flags.items()}
    sub = {
        k: {**v, "clean": v["clean_unflagged"], "noisy": v["noisy_unflagged"]}
        for k, v in results.items()
    }
    print_tables(
        sub,
        labels,
        f"unflagged cases only ({n_flag['clean']} clean, {n_flag['noisy']} noisy set aside)",
    )
    marked = {k: v for k, v in results.items() if "clean_sure" in v}
    if marked:
        for k, v in marked.items():
            for variant in ("clean", "noisy"):
                ids = v[f"{variant}_unsure"]
                print(f"{k}, {variant}: pose unsure (pose_margin < {POSE_MARGIN_MIN}): "
                      f"{len(ids)}: {'; '.join(ids) or 'none'}")  # fmt: skip
        sub = {
            k: {**v, "clean": v["clean_sure"], "noisy": v["noisy_sure"]} for k, v in marked.items()
        }
        print_tables(
            sub,
            list(marked),
            f"without the pairs medialmark marks pose-unsure (pose_margin < {POSE_MARGIN_MIN})",
        )
    if len(sets) > 1:
        for s in sets:
            sub = {
                k: {**v, "clean": v[f"clean_{s}"], "noisy": v[f"noisy_{s}"]}
                for k, v in results.items()
            }
            print_tables(sub, labels, f"{s} only")
    if args.turns > 1:
        print_turns([p.pid for p in pairs], per_pair, args.turns)
    if args.worst > 0:
        print("\nWorst pairs (mean error of the 40 points, % of sqrt(area(B))):\n")
        for label, pp in per_pair.items():
            for variant, means in pp.items():
                order = np.argsort(means)[::-1][: args.worst]
                worst = ", ".join(f"{pairs[i].pid} {means[i]:.1f}" for i in order)
                print(f"- {label}, {variant}: {worst}")
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")
    if args.json is not None:
        doc = {
            "args": {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()},
            "pairs": [
                {
                    "id": p.pid,
                    "warp": p.warp.to_json(),
                    "shape_b": list(p.b.shape),
                    "gap_px": cases["clean"][i].gap,
                    "symmetry": {v: cases[v][i].symmetry for v in cases},
                    "flag": {v: flags[v][i] for v in cases},
                }
                for i, p in enumerate(pairs)
            ],
            "results": results,
            "per_pair_mean": per_pair,
        }
        args.json.write_text(json.dumps(doc, indent=1))
        print(f"wrote {args.json}")


def _available(set_name: str) -> bool:
    name = "mpeg7_ce1_partb" if set_name == "mpeg7" else "kimia99_rotnorm"
    if not datasets.available(name):
        print(f"skip {set_name}: {name} not found under {datasets.data_root()}", file=sys.stderr)
        return False
    return True


if __name__ == "__main__":
    main()
