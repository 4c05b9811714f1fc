"""Groupwise ground truth: are a group's landmarks right, and do the quality flags say when not?

    python benches/group_gt.py [--set mpeg7|kimia|both] [--split heldout|tune] [--groups 10]
        [--size 12] [--seed 0] [--variants clean,noisy] [--json OUT] [--kw key=value,...]
        [--span DEG] [--classes C1,C2] [--mirror]

Each group is one source silhouette A (a seeded pick of the split's shapes, as in
``correspondence_gt.py``) warped ``--size`` times by that script's warps (``make_pair``: a few
Gaussian bumps moving the outline by 3-8 % of sqrt(area), then a rotation stratified over the
full circle, a scale in 0.5-2 and a shift), each mask re-rasterised, and in the "noisy" variant
given the same specks and notches. So every member is a known warp W_k of A, and the true partner
of any point x of member r on member k is the point of k's contour nearest to W_k(W_r^-1(x)).

``mm.landmark`` runs on the members (defaults, or ``--kw``). The reference's landmarks are taken
through the warps to every other member; a landmark's error is the along-contour distance from
where medialmark put it to its true partner, in % of sqrt(area) of that member. A member is
*wrong* when its landmarks' mean error exceeds 5 % (the gross threshold of the pairwise bench),
and the table asks of ``lm.quality``: how many wrong members does it flag, and how many right
ones. A member whose re-rasterised outline is not W_k(A's outline) to within 3 px (a thin gap
closed or opened: the truth is then ill-posed) is *ill-posed*, and so is every member of a group
whose reference is: they are counted apart.

``--span 20`` draws the members' rotations over 20 degrees instead of the full circle: a
pre-aligned group, where the pose consensus (``consensus=True``, the default) can use the
group's agreeing rotations (``--kw consensus=False`` to compare).

``--mirror`` flips every second member's mask left to right before landmarking: those members
are mirror images of the others, which no correspondence without ``reflection=True`` can get
right. It reports instead how many of the members that are mirror images of the reference the
mirror flag (``lm.quality``, ``Landmarks.mirror_margins``) marks, and how many of the others.

Group seeds are 10 000 + 1000 * seed + group (the pairwise bench draws seeds 0-5), so no group
shares a warp with a pairwise pair.
"""

from __future__ import annotations

import argparse
import json
import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from _ground_truth import (
    CLASSES,
    GAP_MAX,
    GROSS,
    SETS,
    SPLITS,
    Warp,
    _nearest_distance,
    _split_key,
    make_pair,
    polygon_area,
    shape_paths,
)
from _peers import _cum, fraction_of_points

import medialmark as mm
from medialmark import datasets


@dataclass
class Member:
    """One warped copy of a group's source."""

    shape: mm.Shape
    warp: Warp
    gap: float  # px: Hausdorff distance between W(A's contour) and the member's contour


@dataclass
class GroupResult:
    """A group's landmarks against the truth, per member."""

    gid: str
    reference: int
    error: np.ndarray  # (S,) mean error of the member's landmarks, % of sqrt(area); 0 on the ref
    ill_posed: np.ndarray  # (S,) bool
    flags: dict[str, np.ndarray]  # lm.quality.flag_kinds
    reasons: list[list[str]] = field(default_factory=list)
    energies: np.ndarray = field(default_factory=lambda: np.zeros(0))  # lm.energies
    costs: np.ndarray = field(default_factory=lambda: np.zeros(0))  # lm.transfer_costs


def group_seed(seed: int, g: int) -> int:
    return 10_000 + 1000 * seed + g


def make_group(path: Path, set_name: str, split: str, seed: int, size: int, noisy: bool,
               source_size: float = 100.0, span: float = 360.0,
               mirror: bool = False) -> list[Member]:  # fmt: skip
    """``size`` warped copies of the source at ``path`` (``make_pair``'s B masks), their
    rotations stratified over ``span`` degrees; with ``mirror`` every odd member's mask
    flipped left to right (its ``warp`` and ``gap`` are then those of the unflipped mask)."""
    out = []
    for i in range(size):
        p = make_pair(path, set_name, split, i, size, seed, source_size, span=span)
        mask = p.b_noisy if noisy else p.b
        if mirror and i % 2 == 1:
            mask = np.ascontiguousarray(mask[:, ::-1])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            a = mm.Shape.from_mask(p.a)
            shape = mm.Shape.from_mask(mask)
            clean = shape if not noisy else mm.Shape.from_mask(p.b)
        wa = p.warp.forward(a.contour)
        cb = clean.contour
        gap = max(float(_nearest_distance(cb, wa).max()), float(_nearest_distance(wa, cb).max()))
        out.append(Member(shape, p.warp, gap))
    return out


def member_errors(members: Sequence[Member], points: np.ndarray, reference: int) -> np.ndarray:
    """(S, L) along-contour error of each member's landmarks against the reference's carried
    through the warps, % of sqrt(area) of the member."""
    base = members[reference].warp.inverse(points[reference])
    err = np.zeros(points.shape[:2])
    for k, m in enumerate(members):
        if k == reference:
            continue
        c = np.asarray(m.shape.contour)
        truth = fraction_of_points(c, m.warp.forward(base))
        got = fraction_of_points(c, points[k])
        _, cum = _cum(c)
        unit = 100.0 * cum[-1] / np.sqrt(abs(polygon_area(c)))
        err[k] = np.abs(np.mod(got - truth + 0.5, 1.0) - 0.5) * unit
    return err


def run_group(gid: str, members: list[Member], kw: dict[str, Any]) -> GroupResult:
    lm = mm.landmark([m.shape for m in members], **kw)
    if lm.failed:
        raise RuntimeError(f"{gid}: members failed: {lm.failed}")
    r = lm.reference
    err = member_errors(members, np.asarray(lm.points), r).mean(axis=1)
    gaps = np.array([m.gap for m in members])
    ill = (gaps > GAP_MAX) | (gaps[r] > GAP_MAX)
    q = lm.quality
    flags = {k: np.asarray(v, dtype=bool) for k, v in q.flag_kinds.items()}
    reasons = [q.reasons(k) for k in range(len(members))]
    energies = np.asarray(getattr(lm, "energies", np.full(len(members), np.nan)), dtype=float)
    return GroupResult(gid, r, err, ill, flags, reasons, energies, np.asarray(lm.transfer_costs))


def mirror_counts(gid: str, members: list[Member], kw: dict[str, Any]) -> dict[str, Any]:
    """``--mirror``: the mirror flags of a group whose odd members are flipped."""
    lm = mm.landmark([m.shape for m in members], **kw)
    r = lm.reference
    flipped = np.arange(len(members)) % 2 == 1
    others = np.arange(len(members)) != r
    mirror_of_ref = (flipped != flipped[r]) & others
    flag = np.asarray(lm.quality.flag_mirror, dtype=bool)
    inv = 1.0 / np.asarray(lm.mirror_margins)
    return {
        "gid": gid,
        "reference": r,
        "mirrors": int(mirror_of_ref.sum()),
        "mirrors_flagged": int((flag & mirror_of_ref).sum()),
        "others": int((~mirror_of_ref & others).sum()),
        "others_flagged": int((flag & ~mirror_of_ref & others).sum()),
        "mirrors_inverse_margin": [float(x) for x in inv[mirror_of_ref]],
        "others_inverse_margin": [float(x) for x in inv[~mirror_of_ref & others]],
    }


def print_mirror_summary(variant: str, groups: Sequence[dict[str, Any]]) -> None:
    m = sum(g["mirrors"] for g in groups)
    mf = sum(g["mirrors_flagged"] for g in groups)
    o = sum(g["others"] for g in groups)
    of = sum(g["others_flagged"] for g in groups)
    inv_m = [x for g in groups for x in g["mirrors_inverse_margin"]]
    inv_o = [x for g in groups for x in g["others_inverse_margin"] if np.isfinite(x)]
    print(f"\n### {variant}: mirror images of the reference among {len(groups)} groups\n")
    print(f"mirror images flagged: {mf} of {m}; other members flagged: {of} of {o}")
    print(f"1 / mirror margin: mirror images min {min(inv_m, default=np.nan):.2f}, "
          f"median {np.median(inv_m) if inv_m else np.nan:.2f}; "
          f"others max {max(inv_o, default=np.nan):.2f}")  # fmt: skip
    for g in groups:
        if g["mirrors_flagged"] < g["mirrors"] or g["others_flagged"]:
            print(f"- {g['gid']}: {g['mirrors_flagged']} of {g['mirrors']} mirror images, "
                  f"{g['others_flagged']} of {g['others']} others flagged; mirror images' "
                  f"1 / margin {np.round(sorted(g['mirrors_inverse_margin']), 2).tolist()}")  # fmt: skip


def group_json(g: GroupResult) -> dict[str, Any]:
    return {
        "id": g.gid,
        "reference": g.reference,
        "error": g.error.tolist(),
        "ill_posed": g.ill_posed.tolist(),
        "flags": {k: v.tolist() for k, v in g.flags.items()},
        "energies": g.energies.tolist(),
        "costs": g.costs.tolist(),
    }


def summary_rows(results: Sequence[GroupResult]) -> list[dict[str, Any]]:
    """Per subset (all members, well-posed only): counts of wrong / right members flagged."""
    rows = []
    for subset in ("all", "well-posed"):
        err, wrong, flagged, kinds = [], [], [], {}
        for g in results:
            keep = np.ones(len(g.error), bool) if subset == "all" else ~g.ill_posed
            keep[g.reference] = False
            err.append(g.error[keep])
            wrong.append(g.error[keep] > GROSS)
            any_flag = np.any(list(g.flags.values()), axis=0)[keep]
            flagged.append(any_flag)
            for k, v in g.flags.items():
                kinds.setdefault(k, []).append(v[keep])
        e, w, f = np.concatenate(err), np.concatenate(wrong), np.concatenate(flagged)
        row = {
            "subset": subset,
            "members": len(e),
            "mean": float(e.mean()),
            "median": float(np.median(e)),
            "p90": float(np.percentile(e, 90)),
            "wrong": int(w.sum()),
            "wrong_flagged": int((w & f).sum()),
            "right_flagged": int((~w & f).sum()),
            "by_flag": {
                k: [int((np.concatenate(v) & w).sum()), int((np.concatenate(v) & ~w).sum())]
                for k, v in kinds.items()
            },
        }
        rows.append(row)
    return rows


def print_summary(variant: str, rows: Sequence[dict[str, Any]]) -> None:
    print(f"\n### {variant}\n")
    print("| members | n | mean / median / p90 error (% of sqrt(area)) | wrong (> 5 %) "
          "| wrong flagged | right flagged |")  # fmt: skip
    print("|---|---:|---|---:|---:|---:|")
    for r in rows:
        print(f"| {r['subset']} | {r['members']} | {r['mean']:.2f} / {r['median']:.2f} / "
              f"{r['p90']:.2f} | {r['wrong']} | {r['wrong_flagged']} of {r['wrong']} | "
              f"{r['right_flagged']} of {r['members'] - r['wrong']} |")  # fmt: skip
    for r in rows:
        parts = ", ".join(f"{k} {v[0]} / {v[1]}" for k, v in r["by_flag"].items())
        print(f"\n{r['subset']}, by flag (wrong / right members it flags): {parts}")


def group_sources(args: argparse.Namespace, sets: Sequence[str]) -> list[tuple[str, str, list[Path], list[int]]]:
    """Per set: its name, the split label, the candidate source paths and the seeded picks."""
    if args.classes:
        chosen = set(args.classes.split(","))
        paths = [p for p in datasets.mpeg7_paths() if p.stem.rsplit("-", 1)[0] in chosen]
        if not paths:
            raise SystemExit(f"no MPEG-7 shapes of the classes {sorted(chosen)}")
        rng = np.random.default_rng([args.seed, 0, 2, 7])
        pick = rng.choice(len(paths), size=min(args.groups, len(paths)), replace=False)
        return [("mpeg7", CLASSES, paths, [int(k) for k in pick])]
    out = []
    for set_name in sets:
        paths = shape_paths(set_name, args.split)
        rng = np.random.default_rng([args.seed, SETS.index(set_name), _split_key(args.split), 7])
        pick = rng.choice(len(paths), size=min(args.groups, len(paths)), replace=False)
        out.append((set_name, args.split, paths, [int(k) for k in pick]))
    return out


def _keyword(text: str) -> tuple[str, Any]:
    key, _, value = text.partition("=")
    for kind in (int, float):
        try:
            return key, kind(value)
        except ValueError:
            pass
    return key, {"True": True, "False": False}.get(value, value)


def main(argv: Sequence[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--set", choices=(*SETS, "both"), default="both")
    ap.add_argument("--split", choices=SPLITS, default="heldout")
    ap.add_argument("--groups", type=int, default=10, help="groups per set")
    ap.add_argument("--size", type=int, default=12, help="members per group")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--variants", default="clean,noisy")
    ap.add_argument("--span", type=float, default=360.0,
                    help="the members' rotations are stratified over this many degrees "
                         "(360: any pose; 20: a pre-aligned group)")  # fmt: skip
    ap.add_argument("--classes", default="",
                    help="MPEG-7 classes instead of a split (a stress set): every shape of them")
    ap.add_argument("--kw", default="", help="mm.landmark keywords, key=value,...")
    ap.add_argument("--mirror", action="store_true",
                    help="flip every second member left to right; count the mirror flags")  # fmt: skip
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args(argv)
    kw = dict(_keyword(t) for t in args.kw.split(",") if t)
    sets = SETS if args.set == "both" else (args.set,)
    variants = [v for v in args.variants.split(",") if v]
    t0 = time.perf_counter()
    doc: dict[str, Any] = {"args": vars(args) | {"json": str(args.json)}, "variants": {}}
    for variant in variants:
        results = []
        mirrored = []
        for set_name, split, paths, pick in group_sources(args, sets):
            for g, k in enumerate(pick):
                seed = group_seed(args.seed, g)
                gid = f"{set_name}:{split}:{paths[k].stem}#{seed}"
                members = make_group(paths[k], set_name, split, seed, args.size,
                                     variant == "noisy", span=args.span,
                                     mirror=args.mirror)  # fmt: skip
                if args.mirror:
                    mirrored.append(mirror_counts(gid, members, kw))
                else:
                    results.append(run_group(gid, members, kw))
        if args.mirror:
            print_mirror_summary(variant, mirrored)
            doc["variants"][variant] = {"mirror": mirrored}
            continue
        rows = summary_rows(results)
        print_summary(variant, rows)
        wrong = [
            (g.gid, k, float(g.error[k]), bool(g.ill_posed[k]), g.reasons[k])
            for g in results
            for k in range(len(g.error))
            if g.error[k] > GROSS
        ]
        print(f"\nwrong members ({variant}, {len(wrong)}):")
        for gid, k, e, ill, why in sorted(wrong, key=lambda x: -x[2]):
            tag = " [ill-posed]" if ill else ""
            print(f"- {gid} member {k}: {e:.1f} %{tag}; flags: {', '.join(why) or 'none'}")
        doc["variants"][variant] = {
            "summary": rows,
            "groups": [group_json(g) for g in results],
        }
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")
    if args.json is not None:
        args.json.write_text(json.dumps(doc, indent=1))
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
