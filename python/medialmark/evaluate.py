"""Model comparison in the style of Xie & Heng (2005), Table 1: medial landmarks vs. even spacing.

:func:`compare_models` builds point distribution models (:class:`~medialmark.model.ShapeModel`)
of one set of shapes from

``medial``
    medialmark's groupwise landmarks (``landmark(..., method="medial")``, the default pose
    estimation unless ``pose="fixed"``), ``L`` landmarks;
``xie_heng``
    the paper's method as published (``landmark(..., method="xie_heng", pose="fixed")``: endings
    by linear assignment, the plain segment programme on both shapes' gamma-samples, the shapes
    compared as given); its ``L`` is its own reference's gamma-sample count;
``arclength``
    the baseline: every contour resampled at the same ``L`` evenly spaced points, the start of
    each chosen by the best cyclic shift against the reference (``method="arclength"``, in the
    same ``pose`` as the medial model);
``human``
    manual landmarks, when the data have them (any ``L``),

and reports for each the variances of modes 1-3, their sum, the total variance, the same divided by
``L``, and the Davies et al. (2002) curves ``C(M)``, ``G(M)`` and ``S(M)`` with standard errors
(:mod:`medialmark.model`).

Units
-----
Every number is in the Procrustes-aligned model frame, where the mean shape has unit centroid size
(``sum_i |x_i - c|^2 = 1``). Two consequences matter when models with different ``L`` are compared:

* a variance ``lambda`` is a sum over the ``2L`` coordinates, so ``lambda / L`` (the
  "per-landmark" figure) is the mean squared displacement of one landmark;
* a landmark of a unit-size shape lies about ``1 / sqrt(L)`` from the centroid, so distances such
  as ``G(M)`` and ``S(M)`` (mean point-to-point distances) shrink like ``1 / sqrt(L)``;
  ``G(M) * sqrt(L)`` (reported as ``G_rms``) is in units of the RMS landmark radius and is
  comparable across ``L``. Likewise ``lambda`` itself, being a squared displacement relative to
  the squared centroid size, is already the displacement in units of the RMS radius squared.

Models with the same ``L`` (medial vs. arclength) are directly comparable on every figure.
"""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from medialmark._api import Landmarks, ShapeLike, _PointSet, landmark
from medialmark._core import MedialmarkError, Shape
from medialmark._inputs import build_shapes
from medialmark.evaluate_transfer import groupwise_transfer_error
from medialmark.io import package_version
from medialmark.model import ShapeModel, compactness, generalization, specificity, unreflect
from medialmark.quality import Quality, assess_landmarks, per_shape
from medialmark.semilandmarks import CRITERIA, slide_semilandmarks

__all__ = ["UNITS", "ModelResult", "Table1", "compare_models"]

FloatArray = npt.NDArray[np.float64]

#: The frame every figure of a :class:`Table1` is measured in.
UNITS = (
    "Procrustes-aligned model frame, mean shape at unit centroid size "
    "(variances: squared units summed over the 2L coordinates; G, S: mean point-to-point distance)"
)

_METHOD_LABELS = {
    "medial": "medialmark (medial)",
    "xie_heng": "Xie & Heng (paper)",
    "arclength": "even arc length",
    "medial_slid": "medialmark (medial), slid",
    "arclength_slid": "even arc length, slid",
    "human": "human landmarks",
}


@dataclass(frozen=True)
class ModelResult(_PointSet):
    """One model of a :class:`Table1`.

    Attributes
    ----------
    method
        ``"medial"``, ``"xie_heng"``, ``"arclength"``, ``"human"``, or with
        ``compare_models(slide=...)`` ``"medial_slid"`` and ``"arclength_slid"`` (the same
        landmarks after :func:`~medialmark.slide_semilandmarks`).
    points
        (S, L, 2) landmarks the model was fitted to, in each shape's own coordinates.
    reflected
        (S,) bool: the shapes matched as mirror images (``reflection=True``), whose landmark
        sets were mirrored back before the model and its measures
        (:func:`~medialmark.model.unreflect`); None for none.
    model
        The fitted :class:`ShapeModel` (all modes).
    variances
        Variances of modes 1, 2, 3 (NaN where the model has fewer modes).
    total_variance
        Sum of all mode variances.
    compactness, compactness_per_landmark, generalization, specificity
        ``(values, se)`` over ``M = 1..``; see :mod:`medialmark.model`.
    matched_fraction
        Fraction of landmarks that came from a match rather than interpolation (1 for human).
    reference
        Index of the reference shape (-1 for human landmarks).
    note
        A caveat for this model, or "".
    human_error
        Where human landmarks are given, for an automatic model: ``(mean, se)`` in % of the
        perimeter of :func:`~medialmark.evaluate_transfer.groupwise_transfer_error` -- the
        reference's human landmarks carried to every other shape by this model's landmarks,
        against that shape's own. A correspondence measure, unlike the variances. None otherwise.
    quality
        For an automatic model, the per-shape flags of its landmarks
        (:func:`~medialmark.quality.assess_landmarks`: every flag kind ``Landmarks.quality``
        has); None for human landmarks.
    transfer_costs
        For an automatic model, each shape's reference-to-shape cost
        (``Landmarks.transfer_costs``); None otherwise.

    """

    method: str
    points: FloatArray = field(repr=False)
    model: ShapeModel = field(repr=False)
    variances: FloatArray
    total_variance: float
    compactness: tuple[FloatArray, FloatArray] = field(repr=False)
    compactness_per_landmark: tuple[FloatArray, FloatArray] = field(repr=False)
    generalization: tuple[FloatArray, FloatArray] = field(repr=False)
    specificity: tuple[FloatArray, FloatArray] = field(repr=False)
    matched_fraction: float = 1.0
    reference: int = -1
    note: str = ""
    human_error: tuple[float, float] | None = None
    reflected: npt.NDArray[np.bool_] | None = field(default=None, repr=False)
    quality: Quality | None = field(default=None, repr=False)
    transfer_costs: FloatArray | None = field(default=None, repr=False)

    @property
    def label(self) -> str:
        """Human-readable name of the method."""
        return _METHOD_LABELS.get(self.method, self.method)

    def first3(self) -> float:
        """Sum of the variances of modes 1-3 (missing modes count as 0)."""
        return float(np.nansum(self.variances))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (curves as lists)."""
        n_lm = self.n_landmarks

        def curve(c: tuple[FloatArray, FloatArray]) -> dict[str, list[float]]:
            return {"values": [float(v) for v in c[0]], "se": [float(v) for v in c[1]]}

        g, gse = self.generalization
        return {
            "method": self.method,
            "label": self.label,
            "n_shapes": self.n_shapes,
            "n_landmarks": n_lm,
            "n_modes": self.model.n_modes,
            "reference": self.reference,
            "matched_fraction": self.matched_fraction,
            "variances_mode_1_3": [_num(v) for v in self.variances],
            "variance_first3": self.first3(),
            "total_variance": self.total_variance,
            "per_landmark": {
                "variances_mode_1_3": [_num(v / n_lm) for v in self.variances],
                "variance_first3": self.first3() / n_lm,
                "total_variance": self.total_variance / n_lm,
            },
            "compactness": curve(self.compactness),
            "compactness_per_landmark": curve(self.compactness_per_landmark),
            "generalization": curve(self.generalization),
            "generalization_rms": curve((g * math.sqrt(n_lm), gse * math.sqrt(n_lm))),
            "specificity": curve(self.specificity),
            "human_error_percent_perimeter": None
            if self.human_error is None
            else {"mean": _num(self.human_error[0]), "se": _num(self.human_error[1])},
            "note": self.note,
            # Each flagged shape of an automatic row, by index, with why (Quality.reasons).
            "flagged": None
            if self.quality is None
            else [
                {"index": k, "reasons": self.quality.reasons(k)}
                for k in sorted(self.quality.flagged_indices)
            ],
        }


def _num(v: float) -> float | None:
    return None if not math.isfinite(float(v)) else float(v)


@dataclass(frozen=True)
class Table1:
    """The comparison of :func:`compare_models`: one :class:`ModelResult` per method.

    Attributes
    ----------
    results
        ``{method: ModelResult}`` in the order medial, xie_heng, arclength, the slid rows,
        human.
    sources
        Names of the shapes used (inputs that failed are left out).
    failed
        ``(source, message)`` of inputs left out.
    parameters
        gamma, pose, reflection, n_samples, seed, max_modes, shape options and the dataset
        name.
    units
        The frame of every number (:data:`UNITS`).
    shapes
        The :class:`~medialmark.Shape` of each of ``sources`` (not in :meth:`to_dict`).

    """

    results: dict[str, ModelResult]
    sources: list[str]
    failed: list[tuple[str, str]]
    parameters: dict[str, Any]
    units: str = UNITS
    shapes: list[Shape] = field(default_factory=list, repr=False)

    def curves(self) -> dict[str, dict[str, tuple[FloatArray, FloatArray]]]:
        """Curves for :func:`medialmark.plot.plot_measures`.

        Compactness is per landmark (``C(M) / L``) so that models of different ``L`` share one
        axis; generalization and specificity are as measured.
        """
        return {
            r.label + f" (L={r.n_landmarks})": {
                "compactness": r.compactness_per_landmark,
                "generalization": r.generalization,
                "specificity": r.specificity,
            }
            for r in self.results.values()
        }

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready content of the table."""
        return {
            "medialmark_version": package_version(),
            "units": self.units,
            "parameters": self.parameters,
            "n_shapes": len(self.sources),
            "sources": self.sources,
            "failed": [{"source": s, "message": m} for s, m in self.failed],
            "models": {k: r.to_dict() for k, r in self.results.items()},
        }

    def to_json(self) -> str:
        """Return the table as a JSON document (see :meth:`to_dict`)."""
        return json.dumps(self.to_dict(), indent=2, allow_nan=False) + "\n"

    def to_markdown(self, modes: Sequence[int] = (1, 2, 3)) -> str:
        """Markdown tables: variances (absolute and per landmark), then G(M) and S(M) with se."""
        res = list(self.results.values())
        name = self.parameters.get("dataset") or "shapes"
        out = [
            f"### {name}: S = {len(self.sources)} shapes"
            + (f" ({len(self.failed)} inputs left out)" if self.failed else ""),
            "",
            f"Units: {self.units}. Per landmark = value / L.",
            "",
            "| model | L | λ1 | λ2 | λ3 | λ1+λ2+λ3 | total | λ1/L | λ2/L | λ3/L | (λ1..3)/L "
            "| total/L |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
        ]
        for r in res:
            n_lm = r.n_landmarks
            v = list(r.variances)
            cells = [_fmt(x) for x in v] + [_fmt(r.first3()), _fmt(r.total_variance)]
            cells += [_fmt(x / n_lm) for x in v] + [
                _fmt(r.first3() / n_lm),
                _fmt(r.total_variance / n_lm),
            ]
            out.append(f"| {r.label} | {n_lm} | " + " | ".join(cells) + " |")
        out += [
            "",
            "G(M): leave-one-out generalization, S(M): specificity "
            f"({self.parameters.get('n_samples')} samples), mean point-to-point distance ± se; "
            "G·√L in units of the RMS landmark radius (comparable across L).",
            "",
        ]
        head = "| model | L |"
        rule = "|---|---:|"
        for m in modes:
            head += f" G({m}) | G({m})·√L | S({m}) |"
            rule += "---:|---:|---:|"
        out += [head, rule]
        for r in res:
            n_lm = r.n_landmarks
            g, gse = r.generalization
            s, sse = r.specificity
            row = f"| {r.label} | {n_lm} |"
            for m in modes:
                k = m - 1
                if k < len(g):
                    root = math.sqrt(n_lm)
                    row += f" {_pm(g[k], gse[k])} | {_pm(g[k] * root, gse[k] * root)} |"
                else:
                    row += " - | - |"
                row += f" {_pm(s[k], sse[k])} |" if k < len(s) else " - |"
            out.append(row)
        errs = [r for r in res if r.human_error is not None]
        if errs:
            out += [
                "",
                "Correspondence: the reference's human landmarks carried to every other shape by "
                "each model's landmarks, along-contour distance to that shape's own, % of the "
                "perimeter (mean ± se over shapes; lower is better).",
                "",
                "| model | L | human landmark error |",
                "|---|---:|---:|",
            ]
            for r in errs:
                assert r.human_error is not None
                out.append(
                    f"| {r.label} | {r.n_landmarks} | "
                    f"{r.human_error[0]:.2f} ± {r.human_error[1]:.2f} % |"
                )
        notes = [f"- {r.label}: {r.note}" for r in res if r.note]
        matched = [
            f"{r.label} {100 * r.matched_fraction:.1f}%"
            for r in res
            if r.method in ("medial", "xie_heng", "arclength")
        ]
        if matched:
            notes.append("- landmarks from a match (rest interpolated): " + ", ".join(matched))
        if notes:
            out += ["", *notes]
        return "\n".join(out) + "\n"


def _fmt(x: float) -> str:
    x = float(x)
    if not math.isfinite(x):
        return "-"
    return f"{x:.3g}" if abs(x) >= 1e-3 or x == 0.0 else f"{x:.2e}"


def _pm(v: float, se: float) -> str:
    return f"{_fmt(v)} ± {_fmt(se)}"


def _first3(model: ShapeModel) -> FloatArray:
    v = np.full(3, np.nan)
    k = min(3, model.n_modes)
    v[:k] = model.variances[:k]
    return v


def _evaluate(
    method: str,
    points: FloatArray,
    *,
    max_modes: int | None,
    n_samples: int,
    seed: int,
    matched_fraction: float = 1.0,
    reference: int = -1,
    note: str = "",
    human_error: tuple[float, float] | None = None,
    reflected: npt.NDArray[np.bool_] | None = None,
    quality: Quality | None = None,
    transfer_costs: FloatArray | None = None,
) -> ModelResult:
    sets = unreflect(points, reflected)
    model = ShapeModel.fit(sets)
    s_count = points.shape[0]
    gen = generalization(sets, max_modes) if s_count >= 3 else (np.zeros(0), np.zeros(0))
    spec = specificity(sets, max_modes, n_samples=n_samples, seed=seed)
    m_max = model.n_modes if max_modes is None else min(max_modes, model.n_modes)
    c, cse = compactness(model)
    cl, clse = compactness(model, per_landmark=True)
    return ModelResult(
        method=method,
        points=points,
        model=model,
        variances=_first3(model),
        total_variance=float(model.total_variance),
        compactness=(c[:m_max], cse[:m_max]),
        compactness_per_landmark=(cl[:m_max], clse[:m_max]),
        # Past the model's own modes every leave-one-out model holds its left-out shape: G is 0
        # to rounding there, which says nothing about generalisation.
        generalization=(gen[0][:m_max], gen[1][:m_max]),
        specificity=spec,
        matched_fraction=matched_fraction,
        reference=reference,
        note=note,
        human_error=human_error,
        reflected=None if reflected is None else np.asarray(reflected, dtype=bool),
        quality=quality,
        transfer_costs=transfer_costs,
    )


def compare_models(
    outlines_or_shapes: Sequence[ShapeLike],
    *,
    human_landmarks: npt.ArrayLike | None = None,
    gamma: float = 1 / 3,
    max_modes: int | None = 10,
    n_samples: int = 1000,
    seed: int = 0,
    progress: bool | Callable[[int, int], None] | None = None,
    shape_options: dict[str, Any] | None = None,
    names: Sequence[str] | None = None,
    dataset: str | None = None,
    slide: str | None = None,
    slide_options: dict[str, Any] | None = None,
    pose: str = "auto",
    reflection: bool = False,
) -> Table1:
    """Compare models from medial landmarks, the paper's method, even spacing and human landmarks.

    Parameters
    ----------
    outlines_or_shapes
        Shapes, paths or (N, 2) outlines (anything :func:`medialmark.as_shape` accepts).
    human_landmarks
        (S, Lh, 2) manual landmarks in the order of the inputs, or None.
    gamma
        The gamma of the gamma-samples (sets ``L`` of the medial model; the arclength model gets
        the same ``L``; the paper's model has its own reference's gamma-sample count).
    max_modes
        Largest ``M`` of the curves (capped by what each model has; None: all).
    n_samples
        Model instances per ``M`` for specificity.
    seed
        Seed of the specificity draws.
    progress
        As in :func:`medialmark.landmark`.
    shape_options
        Keyword arguments of :func:`medialmark.as_shape` (``samples``, ``smoothing``, ...),
        used for both medial and arclength (they see the same contours).
    names
        Names of the inputs (default: paths, shape sources or indices).
    dataset
        A name for the table's heading.
    slide
        ``"procrustes"`` or ``"bending"``: also report the medial and the arclength landmarks
        after sliding them as semilandmarks (:func:`medialmark.slide_semilandmarks`) -- both, so
        that a slid model is compared with a slid baseline. None (default): no sliding.
    slide_options
        Further keyword arguments of :func:`~medialmark.slide_semilandmarks` (``min_spacing``,
        ``max_iter``, ``tol``).
    pose
        Pose handling of the medial and the arclength model (:func:`medialmark.landmark`):
        ``"auto"`` (default) estimates each shape's rotation, ``"fixed"`` compares the shapes as
        given (pre-aligned data). The paper's model is always made in the given pose (the method
        as published has no pose step).
    reflection
        Let the medial and the arclength model match mirror images too.

    Returns
    -------
    Table1

    Raises
    ------
    MedialmarkError
        When fewer than 3 inputs are usable.
    ValueError
        When ``human_landmarks`` does not have one landmark set per input, or ``pose`` is not
        ``"auto"`` or ``"fixed"``.

    """
    if pose not in ("auto", "fixed"):
        raise ValueError(f"pose must be 'auto' or 'fixed', got {pose!r}")
    if slide is not None and slide not in CRITERIA:
        raise ValueError(f"slide must be None or one of {CRITERIA}, got {slide!r}")
    opts = dict(shape_options or {})
    if names is not None and len(names) != len(outlines_or_shapes):
        raise ValueError(f"names: expected {len(outlines_or_shapes)}, got {len(names)}")
    built = build_shapes(outlines_or_shapes, opts, names=names)  # its warnings are not shown
    shapes, keep, sources = built.shapes, built.kept, built.sources
    if len(shapes) < 3:
        raise MedialmarkError(
            f"a model comparison needs at least 3 usable shapes, got {len(shapes)}"
        )
    human = None
    if human_landmarks is not None:
        human = np.asarray(human_landmarks, dtype=np.float64)
        if human.ndim != 3 or human.shape[2] != 2 or human.shape[0] != len(outlines_or_shapes):
            raise ValueError(
                f"human_landmarks: expected ({len(outlines_or_shapes)}, L, 2), got {human.shape}"
            )
        human = human[keep]

    common: dict[str, Any] = {"max_modes": max_modes, "n_samples": n_samples, "seed": seed}

    def human_error(points: FloatArray, reference: int) -> tuple[float, float] | None:
        if human is None:
            return None
        mean, se, _ = groupwise_transfer_error(shapes, points, human, reference)
        return mean, se

    def automatic(
        key: str, lms: Landmarks, points: FloatArray | None = None, note: str = ""
    ) -> ModelResult:
        """Return the model of the landmarks ``lms`` (``points``: the same ones, slid)."""
        pts = lms.points if points is None else points
        return _evaluate(
            key,
            pts,
            matched_fraction=float(np.mean(lms.matched)),
            reference=lms.reference,
            human_error=human_error(pts, lms.reference),
            note=note,
            reflected=per_shape(lms, "reflected"),
            quality=assess_landmarks(lms, pts),
            transfer_costs=per_shape(lms, "transfer_costs"),
            **common,
        )

    results: dict[str, ModelResult] = {}
    med = landmark(
        shapes,
        gamma=gamma,
        method="medial",
        pose=pose,
        reflection=reflection,
        progress=progress,
    )
    n_lm = med.n_landmarks
    results["medial"] = automatic("medial", med)
    paper = landmark(shapes, gamma=gamma, method="xie_heng", pose="fixed", progress=progress)
    results["xie_heng"] = automatic(
        "xie_heng",
        paper,
        note=""
        if paper.n_landmarks == n_lm
        else f"L = {paper.n_landmarks} (its reference's gamma-samples), not the medial L = {n_lm}.",
    )
    arc = landmark(
        shapes,
        gamma=gamma,
        method="arclength",
        samples=n_lm,
        pose=pose,
        reflection=reflection,
        progress=progress,
    )
    results["arclength"] = automatic("arclength", arc)
    if slide is not None:
        for key, lms in (("medial_slid", med), ("arclength_slid", arc)):
            with warnings.catch_warnings():
                # Convergence is reported in the row's note instead.
                warnings.filterwarnings("ignore", "slide_semilandmarks: stopped", UserWarning)
                sl = slide_semilandmarks(lms, criterion=slide, **dict(slide_options or {}))
            results[key] = automatic(
                key,
                lms,
                sl.points,
                note=(
                    f"slid ({slide}): {sl.iterations} iterations, "
                    + ("converged" if sl.converged else "not converged")
                    + f", closest pair {sl.closest:.2f} of the mean spacing"
                ),
            )
    if human is not None:
        lh = human.shape[1]
        dof = 2 * lh - 4
        note = f"L = {lh} differs from the automatic models' L = {n_lm}: compare per landmark."
        if lh < 8:
            note = (
                f"only {lh} landmarks: at most {max(dof, 0)} shape modes, and they describe just "
                f"those {lh} points, not the outline -- too few for an outline model; reported "
                "for completeness, not comparable with the automatic models."
            )
        results["human"] = _evaluate("human", human, note=note, **common)
    params: dict[str, Any] = {
        "dataset": dataset,
        "gamma": gamma,
        "pose": pose,
        "reflection": reflection,
        "max_modes": max_modes,
        "n_samples": n_samples,
        "seed": seed,
        "shape_options": {k: v for k, v in opts.items()},
        "L": n_lm,
        "unmatched": "interpolate",
        "slide": slide,
        "slide_options": dict(slide_options or {}),
    }
    return Table1(
        results=results,
        sources=sources,
        failed=built.failed(),
        parameters=params,
        shapes=shapes,
    )
