"""Landmark-transfer evaluation: carry human landmarks from one shape to another through a match.

For an ordered pair ``(a, b)`` of outlines with human landmarks, :func:`transfer_landmarks` places
every landmark of ``a`` on ``b`` through the correspondence ``match(a, b)``: the landmark's position
along ``a``'s contour is bracketed by two consecutive matched samples of ``a`` (cyclically, in
``a``'s curve order), and the landmark is put at the same fraction of the arc of ``b`` between the
two partners (running forward, cyclically). :func:`transfer_error` measures the distance to ``b``'s
own landmark, divided by ``sqrt(area(b))`` so that sets of different scale are comparable.
:func:`evaluate` runs this over a seeded set of ordered pairs for several methods.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from medialmark._core import Correspondence, Shape
from medialmark.contour import contour_parameter, point_at

__all__ = [
    "contour_parameter",  # re-exported; its home is medialmark.contour
    "cyclic_map",
    "evaluate",
    "groupwise_transfer_error",
    "sample_pairs",
    "summarize",
    "transfer_error",
    "transfer_landmarks",
]

FloatArray = npt.NDArray[np.float64]


def cyclic_map(
    knots_a: npt.ArrayLike, knots_b: npt.ArrayLike, query: npt.ArrayLike
) -> tuple[FloatArray, int]:
    """Piecewise-linear map of the circle through knot pairs; returns ``(image, folds)``.

    Parameters are perimeter fractions (period 1). The knots are taken in ``a``'s order and each
    step to the next knot goes forward on ``b``; ``query`` points of ``a`` are mapped by linear
    interpolation between the bracketing knots. ``folds`` counts the steps longer than half the
    perimeter (order inversions of the knots on ``b``).
    """
    ka, kb = (
        np.mod(np.asarray(knots_a, np.float64), 1.0),
        np.mod(np.asarray(knots_b, np.float64), 1.0),
    )
    if ka.shape != kb.shape or ka.ndim != 1 or len(ka) == 0:
        raise ValueError(f"knots: expected two equal 1-D arrays, got {ka.shape} and {kb.shape}")
    order = np.argsort(ka, kind="stable")
    ka, kb = ka[order], kb[order]
    steps = np.mod(np.diff(kb, append=kb[:1]), 1.0)
    folds = int(np.sum(steps > 0.5))
    kbu = kb[0] + np.concatenate([[0.0], np.cumsum(steps[:-1])])
    total = float(np.sum(steps)) or 1.0
    xa = np.concatenate([ka[-1:] - 1.0, ka, ka[:1] + 1.0])
    xb = np.concatenate([kbu[-1:] - total, kbu, kbu[:1] + total])
    q = np.mod(np.asarray(query, np.float64) - ka[0], 1.0) + ka[0]
    return np.asarray(np.mod(np.interp(q, xa, xb), 1.0)), folds


def groupwise_transfer_error(
    shapes: Sequence[Shape], points: npt.ArrayLike, human: npt.ArrayLike, reference: int
) -> tuple[float, float, FloatArray]:
    """How well groupwise landmarks carry the reference's human landmarks to every other shape.

    For each shape ``k != reference`` the landmarks define a map from the reference's contour to
    ``k``'s (piecewise linear in arc length through the corresponding landmarks, in the
    reference's contour order: :func:`cyclic_map`); the reference's human landmarks are carried
    by it and compared with ``k``'s own along the contour.

    Parameters
    ----------
    shapes
        The S shapes (their dense contours, uniformly spaced, give the arc length).
    points
        (S, L, 2) groupwise landmarks on them, e.g. ``Landmarks.points``.
    human
        (S, H, 2) human landmarks of the same shapes (projected onto the dense contours).
    reference
        The shape whose human landmarks are carried.

    Returns
    -------
    (mean, se, per_shape): the mean over shapes of each shape's mean along-contour distance, in
    % of its perimeter, its standard error over shapes, and the (S - 1,) per-shape means.
    """
    pts = np.asarray(points, dtype=np.float64)
    hum = np.asarray(human, dtype=np.float64)
    n = len(shapes)
    if pts.ndim != 3 or pts.shape[0] != n or hum.ndim != 3 or hum.shape[0] != n:
        raise ValueError(f"points and human must be (S={n}, ., 2), got {pts.shape} and {hum.shape}")
    if not 0 <= reference < n or n < 2:
        raise ValueError(f"reference {reference} is not one of {n} shapes (need at least 2)")
    contours = [np.asarray(s.contour, dtype=np.float64) for s in shapes]
    u = [contour_parameter(c, p) / len(c) for c, p in zip(contours, pts)]
    h = [contour_parameter(c, q) / len(c) for c, q in zip(contours, hum)]
    per_shape = []
    for k in range(n):
        if k == reference:
            continue
        carried, _ = cyclic_map(u[reference], u[k], h[reference])
        d = np.mod(carried - h[k] + 0.5, 1.0) - 0.5
        per_shape.append(100.0 * float(np.mean(np.abs(d))))
    arr = np.asarray(per_shape)
    se = float(np.std(arr, ddof=1) / np.sqrt(len(arr))) if len(arr) > 1 else float("nan")
    return float(np.mean(arr)), se, arr


def transfer_landmarks(
    m: Correspondence, a: Shape, b: Shape, landmarks_a: npt.ArrayLike
) -> FloatArray:
    """Carry landmark positions from ``a`` to ``b`` through the correspondence ``m = match(a, b)``.

    Parameters
    ----------
    m
        A correspondence from ``a`` to ``b`` (``m.indices_a`` and ``m.positions_b``, the partners'
        continuous contour parameters, are used).
    a, b
        The two shapes the correspondence was computed on.
    landmarks_a
        (q, 2) landmark positions near ``a``'s contour (e.g. on its original outline).

    Returns
    -------
    (q, 2) positions on ``b``'s dense contour.

    Notes
    -----
    Each landmark is projected onto ``a``'s dense contour (continuous parameter ``t``). The matched
    pairs are taken in ``a``'s curve order; the two consecutive pairs ``(i_k, j_k)``,
    ``(i_{k+1}, j_{k+1})`` with ``i_k <= t < i_{k+1}`` (cyclically) bracket it, and the landmark
    goes to ``j_k + f * ((j_{k+1} - j_k) mod N_b)`` with ``f`` the fraction of the arc from
    ``i_k`` to ``i_{k+1}``. The dense contours are uniformly spaced, so index differences are
    arc lengths.
    For an order-free correspondence (``shape_context``) a crossed pair makes the forward arc on
    ``b`` long: that is the cost of having no order constraint, and it is kept as is.
    """
    ca = np.asarray(a.contour, dtype=np.float64)
    cb = np.asarray(b.contour, dtype=np.float64)
    na, nb = len(ca), len(cb)
    ia = np.asarray(m.indices_a, dtype=np.float64)
    ib = np.asarray(m.positions_b, dtype=np.float64)
    if len(ia) == 0:
        raise ValueError("the correspondence has no pairs")
    order = np.argsort(ia, kind="stable")
    ia, ib = ia[order], ib[order]
    t = contour_parameter(ca, landmarks_a)
    k = np.searchsorted(ia, t, side="right") - 1  # -1: before the first pair -> last pair
    k = np.mod(k, len(ia))
    k1 = (k + 1) % len(ia)
    span_a = np.mod(ia[k1] - ia[k], na)
    span_a = np.where(span_a == 0, na, span_a)  # a single pair: the whole contour
    f = np.mod(t - ia[k], na) / span_a
    # Forward along b, or backward when b's mirror image matched (``reflection=True``).
    sign = -1.0 if m.reflected else 1.0
    span_b = sign * np.mod(sign * (ib[k1] - ib[k]), nb)
    span_b = np.where((span_b == 0) & (len(ia) == 1), sign * nb, span_b)
    tb = ib[k] + f * span_b
    return point_at(cb, tb)


def transfer_error(
    m: Correspondence,
    a: Shape,
    b: Shape,
    landmarks_a: npt.ArrayLike,
    landmarks_b: npt.ArrayLike,
) -> FloatArray:
    """Distance of each transferred landmark to ``b``'s own landmark, over ``sqrt(b.area)``.

    Returns
    -------
    (q,) errors, in units of ``sqrt(area(b))``.
    """
    got = transfer_landmarks(m, a, b, landmarks_a)
    want = np.asarray(landmarks_b, dtype=np.float64)
    return np.asarray(np.hypot(*(got - want).T) / np.sqrt(b.area), dtype=np.float64)


def sample_pairs(n: int, count: int, seed: int = 0) -> list[tuple[int, int]]:
    """Draw ``count`` distinct ordered pairs ``(i, j)``, ``i != j``, with the given seed.

    All ``n (n - 1)`` pairs (in order) when ``count`` is at least that.
    """
    total = n * (n - 1)
    if count >= total:
        return [(i, j) for i in range(n) for j in range(n) if i != j]
    rng = np.random.default_rng(seed)
    flat = rng.choice(total, size=count, replace=False)
    out = []
    for f in flat:
        i, r = divmod(int(f), n - 1)
        out.append((i, r if r < i else r + 1))
    return out


def summarize(errors: npt.ArrayLike) -> dict[str, Any]:
    """Mean, median and 90th percentile of a set of errors (plus the errors themselves)."""
    e = np.asarray(errors, dtype=np.float64).ravel()
    return {
        "all": e,
        "mean": float(np.mean(e)),
        "median": float(np.median(e)),
        "p90": float(np.percentile(e, 90)),
        "n": int(e.size),
    }


def evaluate(
    outlines: Sequence[npt.ArrayLike],
    landmark_indices: Sequence[npt.ArrayLike],
    pairs: int | Sequence[tuple[int, int]] = 500,
    seed: int = 0,
    methods: Sequence[str] = ("medial", "shape_context", "arclength"),
    *,
    shape_options: dict[str, Any] | None = None,
    **match_kwargs: Any,
) -> dict[str, dict[str, Any]]:
    """Landmark-transfer errors of several matching methods over ordered pairs of outlines.

    Parameters
    ----------
    outlines
        (N_i, 2) outlines.
    landmark_indices
        Per outline, the indices (into that outline) of its human landmarks, in corresponding
        order across outlines.
    pairs
        Number of ordered pairs drawn with ``seed`` (:func:`sample_pairs`), or explicit pairs.
    seed
        Seed of the pair draw.
    methods
        Method names for :func:`medialmark.match`.
    shape_options
        Keyword arguments of :meth:`Shape.from_points` (``samples``, ``smoothing``, ``prune``).
    **match_kwargs
        Passed to :func:`medialmark.match` (``gamma``, ``dummy_cost``, ...). A per-method dict is
        accepted as ``method_kwargs={"medial": {...}}``.

    Returns
    -------
    ``{method: {"all": (pairs * q,) errors, "mean", "median", "p90", "n", "per_landmark": (q,)
    mean errors}}`` plus the key ``"pairs"`` holding the list of pairs used.
    """
    from medialmark._api import match

    per_method = match_kwargs.pop("method_kwargs", {}) or {}
    opts = dict(shape_options or {})
    shapes = [Shape.from_points(np.asarray(o, dtype=np.float64), **opts) for o in outlines]
    lms = [
        np.asarray(o, dtype=np.float64)[np.asarray(li, dtype=np.int64)]
        for o, li in zip(outlines, landmark_indices)
    ]
    pair_list = sample_pairs(len(shapes), pairs, seed) if isinstance(pairs, int) else list(pairs)
    out: dict[str, Any] = {"pairs": pair_list}
    for method in methods:
        kw = {**match_kwargs, **per_method.get(method, {})}
        errs = []
        for i, j in pair_list:
            m = match(shapes[i], shapes[j], method=method, **kw)
            errs.append(transfer_error(m, shapes[i], shapes[j], lms[i], lms[j]))
        e = np.stack(errs)
        res = summarize(e)
        res["per_landmark"] = e.mean(axis=0)
        out[method] = res
    return out
