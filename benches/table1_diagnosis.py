"""Table 1 diagnosis: landmark placement vs correspondence quality (medial vs even arc length).

    python benches/table1_diagnosis.py [--out FILE] [--k K | --k-grid 0,1,2,3,5]
        [--reference auto|exact|sampled] [--pose auto|fixed] [--gamma 0.3333]

Why do medialmark's groupwise landmarks give a less compact shape model than even arc-length
samples on IMM cardiac (LV endocardium) and Momocs hearts? A landmark set is two things:
*placement* (where the L points sit on the reference shape) and a *correspondence map* (where each
reference point goes on every other shape). Both are varied independently here, on the shapes,
shape options and reference of ``medialmark evaluate --dataset NAME`` (loaded by
``medialmark.datasets.load_dataset``, landmarked by ``mm.landmark`` with its defaults):

placement (on the reference shape ``r`` of the medial landmarks)
    ``γ``: its gamma-samples (the medial landmarks' own placement); ``even``: L points at even arc
    length from the canonical start point.
correspondence (reference contour parameter -> contour parameter on shape ``k``)
    ``medial``: piecewise arc length through the medial landmarks (``γ × medial`` *is*
    ``mm.landmark(method="medial")``); ``χ² shift``: through the pairs of
    ``mm.match(ref, k, method="arclength")`` (even samples, χ²-best cyclic shift; ``even × χ²`` is
    ``mm.landmark(method="arclength")`` up to the reference); ``canonical start``: arc length
    from each shape's canonical start point (the vertex farthest from the centroid); ``Procrustes
    shift``: arc length with the cyclic shift (1/N steps) that minimises the similarity-Procrustes
    residual of 64 even points to the reference's; ``human``: piecewise arc length through the
    human landmarks; ``medial smoothed K``: the medial map's offset (shape ``k``'s parameter minus
    the reference's, per landmark) replaced by its least-squares Fourier series with K harmonics
    (K = 0: one constant shift per shape).

K is chosen before looking at IMM / hearts, on Momocs nsfishes + 30 synthetic kidneys (seed 0):
the K of ``--k-grid`` minimising, summed over the two sets, λ1..3 / λ1..3(arclength) +
G(3) / G(3)(arclength), γ placement (``--k K`` skips the choice).

Each cell is ``λ1+λ2+λ3 / G(3)``: the first three variances of ``ShapeModel.fit`` (Procrustes
frame, unit centroid size) and the leave-one-out generalisation error with 3 modes
(``medialmark.model.generalization``), as ``medialmark evaluate`` computes them. ``human err``:
mean over shapes ``k != r`` and human landmarks of the arc-length distance, in % of the perimeter,
between the reference's human landmarks carried by the map and shape ``k``'s own (0 for the human
map by construction). ``tang.``: share of the Procrustes residual variance along the mean
contour's tangent, γ placement. The decomposition splits the gap ``γ × medial - even × χ²`` into
placement and correspondence by averaging each factor's effect over both levels of the other.
Runs in about 20 s on 2 cores (about 50 s with ``--reference exact``: all ordered pairs).
A data set whose folder is missing (``medialmark.datasets.available``) is skipped with a message.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

import medialmark as mm
from medialmark import datasets
from medialmark.contour import contour_parameter
from medialmark.evaluate_transfer import cyclic_map, groupwise_transfer_error
from medialmark.model import ShapeModel, generalization, generalized_procrustes

FloatArray = npt.NDArray[np.float64]
# (shape index k, reference contour parameters as fractions of the perimeter) -> shape k's.
Map = Callable[[int, FloatArray], FloatArray]

DATASETS = (
    ("imm_cardiac_lv", "imm_cardiac_lv", "IMM endo"),
    ("momocs:hearts", "momocs_outlines", "hearts"),
)
TUNING = (
    ("momocs:nsfishes", "momocs_outlines", "nsfishes"),
    ("synthetic:kidneys", None, "kidneys (30, seed 0)"),
)
PROCRUSTES_POINTS = 64


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


@dataclass
class Setup:
    """One data set, landmarked as ``medialmark evaluate`` does."""

    label: str
    shapes: list[mm.Shape]
    human: FloatArray | None  # (S, Lh, 2)
    med: mm.Landmarks
    arc: mm.Landmarks
    g: FloatArray  # (L,) reference gamma-sample parameters, fractions of the perimeter
    pose: str = "auto"  # the pose of every match (mm.landmark's and the χ² shift's)

    @property
    def r(self) -> int:
        return self.med.reference

    @property
    def n_landmarks(self) -> int:
        return self.med.n_landmarks


@dataclass
class Score:
    lam3: float
    g3: float
    tangential: float

    def cell(self) -> str:
        return f"{self.lam3:.4f} / {self.g3:.4f}"


def load(name: str) -> tuple[list[FloatArray], FloatArray | None, dict[str, Any]]:
    """Outlines, human landmarks and shape options, exactly as ``evaluate --dataset`` gets them."""
    if name.startswith("synthetic:"):
        family = getattr(mm.synthetic, name.split(":", 1)[1])
        return list(family(30, seed=0)), None, {}
    outlines, _names, human, opts = datasets.load_dataset(name)
    return list(outlines), human, opts


def prepare(label: str, name: str, gamma: float, lm_kwargs: dict[str, Any]) -> Setup:
    outlines, human, opts = load(name)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        shapes = [mm.as_shape(o, **opts) for o in outlines]
    med = mm.landmark(shapes, gamma=gamma, method="medial", **lm_kwargs)
    arc = mm.landmark(shapes, gamma=gamma, method="arclength", samples=med.n_landmarks, **lm_kwargs)
    if med.failed or arc.failed:
        raise RuntimeError(f"{name}: shapes left out by mm.landmark: {med.failed[:3]}")
    ref = shapes[med.reference]
    idx = np.asarray(ref.gamma_samples(gamma))
    contour = np.asarray(ref.contour)
    if len(idx) != med.n_landmarks or not np.allclose(contour[idx], med.points[med.reference]):
        raise RuntimeError(f"{name}: the reference's landmarks are not its gamma-samples")
    g = idx.astype(np.float64) / len(contour)
    return Setup(label, shapes, human, med, arc, g, lm_kwargs.get("pose", "auto"))


# ---------------------------------------------------------------- contour parameters and maps


def params_of(shape: mm.Shape, points: FloatArray) -> FloatArray:
    contour = np.asarray(shape.contour)
    return contour_parameter(contour, points) / len(contour)


def point_at(shape: mm.Shape, u: FloatArray) -> FloatArray:
    """Points at perimeter fractions ``u`` (linear between dense contour vertices)."""
    c = np.asarray(shape.contour)
    t = np.mod(u, 1.0) * len(c)
    k = np.floor(t).astype(np.int64) % len(c)
    f = (t - np.floor(t))[:, None]
    return np.asarray((1.0 - f) * c[k] + f * c[(k + 1) % len(c)])


def circular(d: FloatArray) -> FloatArray:
    """Signed cyclic difference in [-1/2, 1/2)."""
    return np.asarray(np.mod(d + 0.5, 1.0) - 0.5)


def knot_map(setup: Setup, knots: Sequence[tuple[FloatArray, FloatArray] | None]) -> Map:
    def f(k: int, u: FloatArray) -> FloatArray:
        pair = knots[k]
        return u if pair is None else cyclic_map(pair[0], pair[1], u)[0]

    return f


def medial_knots(setup: Setup) -> list[tuple[FloatArray, FloatArray] | None]:
    return [
        None if k == setup.r else (setup.g, params_of(s, setup.med.points[k]))
        for k, s in enumerate(setup.shapes)
    ]


def medial_map(setup: Setup) -> Map:
    return knot_map(setup, medial_knots(setup))


def chi2_map(setup: Setup) -> Map:
    ref = setup.shapes[setup.r]
    knots: list[tuple[FloatArray, FloatArray] | None] = []
    for k, s in enumerate(setup.shapes):
        if k == setup.r:
            knots.append(None)
            continue
        m = mm.match(
            ref,
            s,
            gamma=setup.med.gamma,
            method="arclength",
            samples=setup.n_landmarks,
            pose=setup.pose,
        )
        knots.append(
            (
                np.asarray(m.indices_a, dtype=np.float64) / len(ref.contour),
                np.asarray(m.indices_b, dtype=np.float64) / len(s.contour),
            )
        )
    return knot_map(setup, knots)


def canonical_map(setup: Setup) -> Map:
    return lambda k, u: u


def procrustes_shift_map(setup: Setup) -> Map:
    dense = np.arange(PROCRUSTES_POINTS) / PROCRUSTES_POINTS
    y = point_at(setup.shapes[setup.r], dense)
    yc = (y[:, 0] - y[:, 0].mean()) + 1j * (y[:, 1] - y[:, 1].mean())
    shift = np.zeros(len(setup.shapes))
    for k, s in enumerate(setup.shapes):
        n = len(s.contour)
        cand = np.arange(n) / n
        x = point_at(s, (cand[:, None] + dense[None, :]).ravel()).reshape(n, PROCRUSTES_POINTS, 2)
        xc = x[..., 0] + 1j * x[..., 1]
        xc = xc - xc.mean(axis=1, keepdims=True)
        fit = np.abs(np.sum(np.conj(xc) * yc, axis=1)) ** 2
        cost = 1.0 - fit / (np.sum(np.abs(xc) ** 2, axis=1) * np.sum(np.abs(yc) ** 2))
        shift[k] = cand[int(np.argmin(cost))]
    return lambda k, u: u + shift[k]


def human_params(setup: Setup) -> FloatArray:
    assert setup.human is not None
    return np.stack([params_of(s, h) for s, h in zip(setup.shapes, setup.human)])


def human_map(setup: Setup) -> Map:
    h = human_params(setup)
    return knot_map(
        setup, [None if k == setup.r else (h[setup.r], h[k]) for k in range(len(setup.shapes))]
    )


def fourier_basis(u: FloatArray, harmonics: int) -> FloatArray:
    cols = [np.ones_like(u)]
    for h in range(1, harmonics + 1):
        cols += [np.cos(2 * np.pi * h * u), np.sin(2 * np.pi * h * u)]
    return np.stack(cols, axis=1)


def smoothed_medial_map(setup: Setup, harmonics: int) -> Map:
    coefs: dict[int, FloatArray] = {}
    for k, pair in enumerate(medial_knots(setup)):
        if pair is None:
            continue
        d = np.mod(pair[1] - pair[0], 1.0)
        centre = float(np.angle(np.mean(np.exp(2j * np.pi * d)))) / (2 * np.pi)
        d = circular(d - centre) + centre
        coefs[k] = np.linalg.lstsq(fourier_basis(pair[0], harmonics), d, rcond=None)[0]

    def f(k: int, u: FloatArray) -> FloatArray:
        if k not in coefs:
            return u
        return np.asarray(u + fourier_basis(u, harmonics) @ coefs[k])

    return f


# ---------------------------------------------------------------- scores


def carry(setup: Setup, placement: FloatArray, f: Map) -> FloatArray:
    return np.stack([point_at(s, f(k, placement)) for k, s in enumerate(setup.shapes)])


def tangential_share(points: FloatArray) -> float:
    aligned, _, _ = generalized_procrustes(points, scale=True, tangent=True)
    mean = aligned.mean(axis=0)
    tan = np.roll(mean, -1, axis=0) - np.roll(mean, 1, axis=0)
    tan /= np.linalg.norm(tan, axis=1, keepdims=True)
    res = aligned - mean
    along = np.einsum("slj,lj->sl", res, tan)
    return float(np.sum(along**2) / np.sum(res**2))


def score(points: FloatArray, tangential: bool = True) -> Score:
    model = ShapeModel.fit(points)
    lam3 = float(np.sum(model.variances[:3]))
    g, _se = generalization(points, 3)
    tan = tangential_share(points) if tangential else float("nan")
    return Score(lam3, float(g[min(2, len(g) - 1)]), tan)


def human_error(setup: Setup, f: Map) -> float:
    h = human_params(setup)
    errs = [
        np.abs(circular(f(k, h[setup.r]) - h[k])) for k in range(len(setup.shapes)) if k != setup.r
    ]
    return 100.0 * float(np.mean(errs))


# ---------------------------------------------------------------- the choice of K


def choose_k(grid: Sequence[int], gamma: float, lm_kwargs: dict[str, Any]) -> tuple[int, str]:
    totals = np.zeros(len(grid))
    lines = []
    used = []
    for name, folder, label in TUNING:
        if folder is not None and not datasets.available(folder):
            log(
                f"K choice: skipping {name}: data set {folder} not found under {datasets.data_root()}"
            )
            continue
        t0 = time.monotonic()
        setup = prepare(label, name, gamma, lm_kwargs)
        base = score(setup.arc.points, tangential=False)
        parts = []
        for i, harmonics in enumerate(grid):
            sc = score(
                carry(setup, setup.g, smoothed_medial_map(setup, harmonics)), tangential=False
            )
            part = sc.lam3 / base.lam3 + sc.g3 / base.g3
            totals[i] += part
            parts.append(f"K={harmonics}: {part:.3f}")
        used.append(label)
        lines.append(f"{label} (S={len(setup.shapes)}, L={setup.n_landmarks}): " + ", ".join(parts))
        log(f"K choice: {label} done in {time.monotonic() - t0:.0f} s")
    if not used:
        raise RuntimeError("no data for the choice of K (give --k)")
    best = int(grid[int(np.argmin(totals))])
    summary = ", ".join(f"K={k}: {t:.3f}" for k, t in zip(grid, totals))
    text = (
        f"K chosen on {' + '.join(used)} (criterion: sum of λ1..3/λ1..3(arclength) + "
        f"G(3)/G(3)(arclength), γ placement; lower is better): {summary} -> **K = {best}**\n\n"
        + "\n".join(f"- {line}" for line in lines)
    )
    return best, text


# ---------------------------------------------------------------- sliding semilandmarks

# (row label, which landmarks, criterion, min_spacing)
SLIDING = (
    ("medial, slid: procrustes", "medial", "procrustes", 0.5),
    ("even (χ² shift), slid: procrustes", "arclength", "procrustes", 0.5),
    ("medial, slid: bending", "medial", "bending", 0.5),
    ("even (χ² shift), slid: bending", "arclength", "bending", 0.5),
    ("medial, slid: procrustes, no spacing floor", "medial", "procrustes", 0.0),
)


@dataclass
class Slid:
    score: Score
    human_err: float | None
    closest: float
    iterations: int
    converged: bool


def sliding(setup: Setup) -> dict[str, Slid]:
    out = {}
    for label, which, criterion, min_spacing in SLIDING:
        lms = setup.med if which == "medial" else setup.arc
        res = mm.slide_semilandmarks(lms, criterion=criterion, min_spacing=min_spacing)
        err = (
            None
            if setup.human is None
            else groupwise_transfer_error(setup.shapes, res.points, setup.human, setup.r)[0]
        )
        out[label] = Slid(score(res.points), err, res.closest, res.iterations, res.converged)
    return out


# ---------------------------------------------------------------- the table


@dataclass
class DatasetResult:
    setup: Setup
    cells: dict[str, dict[str, Score]]  # correspondence -> placement -> score
    errors: dict[str, float]  # correspondence -> human err, % perimeter
    arclength: Score
    human: Score | None
    folds: int
    slid: dict[str, Slid]


def diagnose(setup: Setup, k_best: int) -> DatasetResult:
    maps: dict[str, Map] = {
        "medial": medial_map(setup),
        "arc length, χ²-best shift": chi2_map(setup),
        "arc length, canonical start": canonical_map(setup),
        "arc length, Procrustes-best shift": procrustes_shift_map(setup),
    }
    if setup.human is not None:
        maps["human landmarks"] = human_map(setup)
    for harmonics in sorted({0, k_best}):
        tag = "constant shift" if harmonics == 0 else "chosen on other data"
        maps[f"medial smoothed, K = {harmonics} ({tag})"] = smoothed_medial_map(setup, harmonics)
    n = setup.n_landmarks
    placements = {"γ": setup.g, "even": np.arange(n) / n}
    cells: dict[str, dict[str, Score]] = {}
    errors: dict[str, float] = {}
    for name, f in maps.items():
        cells[name] = {p: score(carry(setup, u, f)) for p, u in placements.items()}
        if setup.human is not None:
            errors[name] = human_error(setup, f)
    folds = sum(
        cyclic_map(pair[0], pair[1], pair[0])[1] for pair in medial_knots(setup) if pair is not None
    )
    human = None if setup.human is None else score(setup.human, tangential=False)
    return DatasetResult(
        setup,
        cells,
        errors,
        score(setup.arc.points, tangential=False),
        human,
        folds,
        sliding(setup),
    )


def decomposition(res: DatasetResult) -> list[str]:
    c = res.cells
    med, chi = c["medial"], c["arc length, χ²-best shift"]
    rows = []
    for measure, get in (("λ1..3", lambda s: s.lam3), ("G(3)", lambda s: s.g3)):
        gap = get(med["γ"]) - get(chi["even"])
        placement = 0.5 * ((get(med["γ"]) - get(med["even"])) + (get(chi["γ"]) - get(chi["even"])))
        corr = 0.5 * ((get(med["γ"]) - get(chi["γ"])) + (get(med["even"]) - get(chi["even"])))
        share = (lambda x: f"{100 * x / gap:.0f} %") if gap > 0 else (lambda x: "-")
        rows.append(
            f"| {res.setup.label} | {measure} | {gap:.4f} | {placement:.4f} ({share(placement)}) "
            f"| {corr:.4f} ({share(corr)}) |"
        )
    return rows


def markdown(results: Sequence[DatasetResult], k_text: str, lm_kwargs: dict[str, Any]) -> str:
    out = ["## Table 1 diagnosis: placement × correspondence", ""]
    ref = lm_kwargs.get("reference", "default")
    pose = lm_kwargs.get("pose", "auto")
    out.append(
        f"Cells: λ1+λ2+λ3 / G(3). mm.landmark reference choice: {ref}; pose: {pose}. "
        "Human err: % of the perimeter; tang.: tangential share of the residual variance (γ)."
    )
    out.append("")
    head = "| correspondence |"
    rule = "|---|"
    for res in results:
        head += f" {res.setup.label} γ | {res.setup.label} even | human err | tang. |"
        rule += "---:|---:|---:|---:|"
    out += [head, rule]
    names: list[str] = []
    for res in results:
        names += [n for n in res.cells if n not in names]
    for name in names:
        row = f"| {name} |"
        for res in results:
            cell = res.cells.get(name)
            if cell is None:
                row += " - | - | - | - |"
                continue
            err = res.errors.get(name)
            row += (
                f" {cell['γ'].cell()} | {cell['even'].cell()} | "
                f"{'-' if err is None else f'{err:.1f}'} | {100 * cell['γ'].tangential:.0f} % |"
            )
        out.append(row)
    out += [
        "",
        "| data set | S | L | reference | folds of the medial map | Table 1 medial "
        "| Table 1 arclength | human landmarks (Lh) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for res in results:
        s = res.setup
        hum = (
            "-"
            if res.human is None or s.human is None
            else f"{res.human.cell()} ({s.human.shape[1]})"
        )
        out.append(
            f"| {s.label} | {len(s.shapes)} | {s.n_landmarks} | {s.r} | {res.folds} "
            f"| {res.cells['medial']['γ'].cell()} | {res.arclength.cell()} | {hum} |"
        )
    out += [
        "",
        "Gap γ × medial − even × χ² split by placement (γ → even) and correspondence "
        "(medial → χ² shift), each averaged over the other factor's two levels:",
        "",
        "| data set | measure | gap | placement | correspondence |",
        "|---|---|---:|---:|---:|",
    ]
    for res in results:
        out += decomposition(res)
    out += ["", k_text, ""]
    out += [
        "### Sliding semilandmarks (`mm.slide_semilandmarks`, 100 iterations at most)",
        "",
        "Cells: λ1+λ2+λ3 / G(3) of the slid landmarks; human err and tang. as above; closest: "
        "the closest neighbouring pair of any shape, in units of its mean landmark spacing "
        "(min_spacing 0.5 unless said); it.: iterations (* = converged).",
        "",
    ]
    head, rule = "| landmarks |", "|---|"
    for res in results:
        head += f" {res.setup.label} | human err | tang. | closest | it. |"
        rule += "---:|---:|---:|---:|---:|"
    out += [head, rule]
    for label, *_ in SLIDING:
        row = f"| {label} |"
        for res in results:
            sl = res.slid[label]
            err = "-" if sl.human_err is None else f"{sl.human_err:.1f}"
            row += (
                f" {sl.score.cell()} | {err} | {100 * sl.score.tangential:.0f} % "
                f"| {sl.closest:.2f} | {sl.iterations}{'*' if sl.converged else ''} |"
            )
        out.append(row)
    out.append("")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--out", metavar="FILE", help="also write the markdown table to FILE")
    p.add_argument("--gamma", type=float, default=1 / 3, help="gamma of the gamma-samples")
    p.add_argument("--k", type=int, help="harmonics of the smoothed medial map (skip the choice)")
    p.add_argument("--k-grid", default="0,1,2,3,5", help="K values tried by the choice")
    p.add_argument(
        "--reference",
        choices=("auto", "exact", "sampled"),
        help="mm.landmark reference choice (default: mm.landmark's own default)",
    )
    p.add_argument(
        "--pose",
        choices=("auto", "fixed"),
        default="auto",
        help="pose of every match: auto (the default) or fixed (the shapes as given)",
    )
    p.add_argument(
        "--datasets",
        default=",".join(name for name, _, _ in DATASETS),
        help="comma-separated data sets to diagnose (default: %(default)s)",
    )
    args = p.parse_args(argv)
    chosen = args.datasets.split(",")
    lm_kwargs: dict[str, Any] = {} if args.reference is None else {"reference": args.reference}
    lm_kwargs["pose"] = args.pose
    t_start = time.monotonic()
    todo = []
    for name, folder, label in DATASETS:
        if name not in chosen:
            continue
        if datasets.available(folder):
            todo.append((name, label))
        else:
            log(f"skipping {name}: data set {folder} not found under {datasets.data_root()}")
    if not todo:
        log("no data set available: nothing to diagnose")
        return 1
    if args.k is not None:
        k_best, k_text = args.k, f"K = {args.k} given with --k (no choice run)."
    else:
        grid = [int(x) for x in args.k_grid.split(",")]
        k_best, k_text = choose_k(grid, args.gamma, lm_kwargs)
    results = []
    for name, label in todo:
        t0 = time.monotonic()
        results.append(diagnose(prepare(label, name, args.gamma, lm_kwargs), k_best))
        log(f"{name} done in {time.monotonic() - t0:.0f} s")
    text = markdown(results, k_text, lm_kwargs)
    print(text)
    if args.out:
        from medialmark.io import atomic_write

        atomic_write(args.out, text)
    log(f"total {time.monotonic() - t_start:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
