"""Sliding semilandmarks: let landmarks move along their outlines to remove tangential slip.

A landmark between two anatomical points on an outline is a *semilandmark* (Bookstein 1997):
its position across the outline is meaningful, its position *along* it is only as good as the
correspondence that put it there. Geometric morphometrics therefore lets semilandmarks slide along
the curve to the positions that minimise a criterion against the sample's mean (Bookstein,
"Landmark methods for forms without landmarks", Med. Image Anal. 1(3), 1997; Gunz, Mitteroecker &
Bookstein, "Semilandmarks in three dimensions", 2005; Gunz & Mitteroecker, "Semilandmarks: a
method for quantifying curves and surfaces", Hystrix 24(1), 2013). geomorph's ``gpagen`` and
Morpho's ``slider2d`` do this; medialmark does it on the dense contour of each shape, so a slid
landmark stays exactly on the outline (it moves along the polyline, never off it).

Two criteria, as in geomorph (``ProcD=TRUE`` / ``ProcD=FALSE``):

``"procrustes"``
    each landmark moves along its tangent to the point nearest to the Procrustes mean, i.e. the
    summed squared Procrustes distance of the sample to its mean is minimised. This is the
    quantity the point distribution model's PCA decomposes (the criterion consistent with
    :class:`~medialmark.model.ShapeModel`).
``"bending"``
    the thin-plate-spline bending energy of the deformation from the mean to each shape is
    minimised (Bookstein 1997): smooth deformations are preferred, not small residuals.

Only relative slip. Sliding every shape's landmark ``l`` the same way along the outlines changes
no correspondence -- it re-samples the mean outline -- yet it lowers both criteria, towards
degenerate minima: landmarks pile up where the shapes agree and leave the parts where they
differ. Left free, the iteration drifted that way without converging: in 100 iterations the
landmarks' common slide reached 0.4 to 1.9 landmark spacings rms on the synthetic hands and
kidneys, 11 Kimia-99 hands and the Momocs hearts, the share of neighbouring pairs at the spacing
floor below rose to up to 73 % (from 34 %, Kimia hands), gaps of up to 24 spacings opened
(Kimia hands; hearts 10), and the result depended on ``max_iter``. Each step therefore *pins*
the landmarks: the arc-length slides (in the aligned frame) of each landmark sum to zero over
the shapes, so the mean's landmarks stay where the landmarking put them (to first order:
measured, they drift by at most 0.04 spacings rms) and sliding removes the tangential slip
*between* the shapes.

One iteration aligns the current landmarks by generalized Procrustes analysis
(:func:`~medialmark.model.generalized_procrustes`) and, holding the alignment and the mean,
minimises the criterion's local model over the tangential moves of the free landmarks subject
to the pin and the spacing box below: in closed form per landmark for ``"procrustes"``, by one
projected Newton step (Bertsekas 1982) for ``"bending"``, whose systems couple the landmarks of
a shape and, through the pin, the shapes; where that step is no descent (a Newton step cut to
a tight box), the gradient step scaled by the Hessian's diagonal is tried. Each landmark moves
that far along its contour polyline. The step, or the largest of its halvings (at most 6) that
lowers the criterion, is taken, so the criterion decreases monotonically. Iterations stop when
it falls by less than ``tol`` times its value in one iteration (converged: a relative test of a
criterion evaluated in the unit-size Procrustes frame, so it does not depend on the shapes'
scale), after ``max_iter``, or when no halving of either step lowers it: the end of the descent
along the steps the local model proposes (it holds the mean and the alignment, which move with
the slides), also counted as converged, unless it happens before any step was taken. Then the
landmarks are not slid at all, ``converged`` is False and a warning says so: 60 evenly spaced
landmarks on 10 MPEG-7 deer under ``"bending"`` (``min_spacing=0.25`` lets them slide: 30
iterations).

One degenerate direction is not pinned: on a near-circular outline a slide of all of one
shape's landmarks the same way is nearly a rotation, which the alignment undoes, so the
Procrustes criterion hardly changes along it. There ``"procrustes"`` creeps and may stop at
``max_iter`` (even arc-length landmarks of the IMM endocardia: still falling by 1e-3 per
iteration at 100), and the longer it runs the further the landmarks move from the anatomical
ones (1.5, 2.5, 5.0 % of the perimeter after 25, 100, 1000 iterations); ``"bending"``
converges there.

Spacing. Pinned, the landmarks of one shape can still pile up: with ``min_spacing=0`` the
closest pair of a Kimia-99 hand comes to 0.00 of its mean spacing. ``min_spacing`` (default
0.5) is therefore a hard constraint: a step is clipped so that no two neighbouring landmarks of
a shape come closer than that fraction of its mean spacing (and a pair that starts closer never
gets closer), which also keeps their cyclic order. The box it sets is conservative (a landmark
may use half the room to either neighbour), so landmarks that start closer than the floor, as
medialmark's clustered ones do, slide less; ``min_spacing=0.25`` lowers the bending energy of 8
synthetic hands by half.

What it does to the measures. Sliding lowers the Davies et al. compactness and generalisation
of *any* landmark set a lot -- of even arc-length samples as much as of medialmark's -- because
it minimises (for ``"procrustes"``) the very variance they measure; a slid model must therefore
be compared with a slid baseline, never with an unslid one (``compare_models(slide=...)`` adds
both rows). Whether the slid points are closer to anatomical landmarks depends on the data: see
``docs/table1-diagnosis.md``.

This is numpy code rather than Rust: a few vectorised array operations per iteration
(``O(S L)`` for ``"procrustes"``, a few batched ``(L, L)`` solves, ``O(S L^3)``, for
``"bending"``) next to the Procrustes fit it needs, which lives in :mod:`medialmark.model`.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ._api import Landmarks
from .contour import contour_parameter
from .model import generalized_procrustes
from .quality import per_shape

__all__ = ["CRITERIA", "Sliding", "bending_energy_matrix", "slide_semilandmarks"]

FloatArray = npt.NDArray[np.float64]

#: The sliding criteria :func:`slide` knows.
CRITERIA = ("procrustes", "bending")
# Relative ridge that keeps the bending-energy systems positive definite (B has an affine null
# space, and a shape with few sliding landmarks can be nearly singular along it).
_RIDGE = 1e-10
# Bisections of each landmark's multiplier when a step is projected onto the box and the pin.
_BISECTIONS = 60
# A criterion at most this (times S, in the unit-size Procrustes frame) has nothing to remove.
_NOTHING = 1e-20
# Halvings of a step that does not lower the criterion before the iteration stops.
_HALVINGS = 6
# A landmark with less room on one side than this fraction of the mean room is at that bound.
_ROOM = 1e-3
# Rounds of holding what the Newton step moves out of the box.
_ROUNDS = 3


@dataclass(frozen=True)
class Sliding:
    """The result of :func:`slide`.

    Attributes
    ----------
    points
        (S, L, 2) slid landmarks, on each shape's contour.
    params
        (S, L) their contour parameters: ``t = k + u`` is the point ``u`` of the way from vertex
        ``k`` to vertex ``k + 1`` of that shape's contour.
    criterion
        ``"procrustes"`` or ``"bending"``.
    objective
        The criterion before the first iteration and after each one (summed squared Procrustes
        residual to the mean, or summed bending energy, in the unit-size aligned frame).
    iterations
        Number of iterations run.
    converged
        Whether it stopped before ``max_iter``: the criterion fell by less than ``tol`` times
        its value in one iteration, or no step lowered it any more after at least one did (or it
        is 0: nothing to slide). False, with a warning, when no step lowered it at all.
    closest
        The closest pair of neighbouring landmarks over all shapes, as a fraction of its shape's
        mean landmark spacing (1 for evenly spaced landmarks; see ``min_spacing``).
    """

    points: FloatArray
    params: FloatArray
    criterion: str
    objective: FloatArray
    iterations: int
    converged: bool
    closest: float

    def __repr__(self) -> str:
        """Summarise in one line (the generated repr would print every array in full)."""
        s_count, n_lm = self.points.shape[:2]
        state = "converged" if self.converged else "not converged"
        return (
            f"Sliding({s_count} shapes × {n_lm} landmarks, criterion={self.criterion!r}, "
            f"{self.iterations} iterations, {state}, closest pair {self.closest:.2f})"
        )


class _Contours:
    """The S contours concatenated, for vectorised evaluation at (S, L) parameters."""

    def __init__(self, contours: Sequence[FloatArray]) -> None:
        self.n = np.array([len(c) for c in contours], dtype=np.int64)
        self.offset = np.concatenate([[0], np.cumsum(self.n)[:-1]]).astype(np.int64)
        self.xy = np.concatenate(list(contours), axis=0)
        self.edge = np.concatenate([np.roll(c, -1, axis=0) - c for c in contours], axis=0)

    def _index(self, t: FloatArray) -> tuple[npt.NDArray[np.int64], FloatArray]:
        n = self.n[:, None]
        t = np.mod(t, n)
        k = np.minimum(np.floor(t).astype(np.int64), n - 1)
        return self.offset[:, None] + k, t - k

    def point(self, t: FloatArray) -> FloatArray:
        """(S, L, 2) points at parameters ``t``."""
        return self.point_and_tangent(t)[0]

    def point_and_tangent(self, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(S, L, 2) points at ``t`` and their derivatives with respect to it (edge vectors)."""
        idx, f = self._index(t)
        edge = self.edge[idx]
        return np.asarray(self.xy[idx] + f[..., None] * edge), np.asarray(edge)


def bending_energy_matrix(points: npt.ArrayLike) -> FloatArray:
    """Return the (L, L) thin-plate-spline bending energy matrix of a 2-D configuration.

    ``B`` is the upper-left block of the inverse of ``[[K, P], [P^T, 0]]`` with
    ``K_ij = r_ij^2 log r_ij^2`` and ``P = [1, x, y]`` (Bookstein 1989); the bending energy of a
    deformation taking ``points`` to ``y`` is ``y_x^T B y_x + y_y^T B y_y``, zero for affine maps.

    Raises
    ------
    ValueError
        If two points coincide or all are collinear (the system is singular).
    """
    x = np.asarray(points, dtype=np.float64)
    n = len(x)
    r2 = np.sum((x[:, None, :] - x[None, :, :]) ** 2, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(r2 > 0.0, r2 * np.log(r2), 0.0)
    p = np.hstack([np.ones((n, 1)), x])
    a = np.zeros((n + 3, n + 3))
    a[:n, :n] = k
    a[:n, n:] = p
    a[n:, :n] = p.T
    try:
        inv = np.linalg.inv(a)
    except np.linalg.LinAlgError as exc:
        raise ValueError("bending energy: the configuration is degenerate") from exc
    if not np.all(np.isfinite(inv)):
        raise ValueError("bending energy: the configuration is degenerate")
    return np.asarray(inv[:n, :n])


def _check_order(params: FloatArray, n: npt.NDArray[np.int64]) -> None:
    """Each shape's landmarks must go once round its contour, in contour order."""
    steps = np.mod(np.roll(params, -1, axis=1) - params, n[:, None])
    turns = np.sum(steps, axis=1) / n
    bad = np.flatnonzero(np.abs(turns - 1.0) > 1e-6)
    if len(bad):
        raise ValueError(
            f"shape {int(bad[0])}: its landmarks are not in contour order (they go "
            f"{turns[bad[0]]:.2f} times round the outline); sliding needs landmarks ordered "
            "along the contour"
        )


def _fixed_mask(fixed: Sequence[int] | npt.ArrayLike, n_landmarks: int) -> npt.NDArray[np.bool_]:
    idx = np.asarray(fixed, dtype=np.int64).ravel()
    if idx.size and (idx.min() < -n_landmarks or idx.max() >= n_landmarks):
        raise ValueError(f"fixed: landmark indices must be in [0, {n_landmarks}), got {idx}")
    mask = np.zeros(n_landmarks, dtype=bool)
    mask[idx] = True
    return mask


def slide_semilandmarks(
    points: npt.ArrayLike | Landmarks,
    contours: Sequence[npt.ArrayLike] | None = None,
    *,
    criterion: str = "procrustes",
    fixed: Sequence[int] | npt.ArrayLike = (),
    min_spacing: float = 0.5,
    max_iter: int = 100,
    tol: float = 1e-6,
    reflected: npt.ArrayLike | None = None,
) -> Sliding:
    """Slide landmarks along their contours to minimise a criterion against the mean.

    Only the slip between the shapes is removed: each landmark's slides sum to zero over the
    shapes (see the module docs), so the mean's landmarks stay where they were.

    Parameters
    ----------
    points : array_like, shape (S, L, 2), or Landmarks
        Landmarks; those of shape ``s`` must lie on ``contours[s]`` (they are projected onto it)
        and go round it once, in contour order. A :class:`~medialmark.Landmarks` (the result of
        :func:`medialmark.landmark`) brings its shapes' contours.
    contours : sequence of (N_s, 2) arrays, optional
        Each shape's closed contour (first point not repeated), e.g. ``Shape.contour``; needed
        unless ``points`` is a Landmarks.
    min_spacing : float in [0, 1)
        No two neighbouring landmarks of a shape come closer (along its contour) than this
        fraction of the shape's mean landmark spacing; pairs that start closer never get closer.
        Without it the criteria have degenerate minima where landmarks bunch up (see the module
        docs).
    criterion : {"procrustes", "bending"}
        What is minimised (see the module docs).
    fixed : sequence of int
        Landmarks that do not slide (anatomical landmarks); the rest are semilandmarks.
    max_iter : int
        Maximum number of iterations.
    tol : float
        Stop when the criterion falls by less than ``tol`` times its value in one iteration (a
        relative test, independent of the shapes' scale).
    reflected : array_like of bool, shape (S,), optional
        The shapes matched as mirror images (``Landmarks.reflected``, the default for a
        Landmarks): their landmarks run round them backwards, and they are slid mirrored back
        (x -> -x), then mirrored again, so the result is in each shape's own coordinates.

    Returns
    -------
    Sliding

    Raises
    ------
    ValueError
        On a malformed array, a contour count that differs from S, a contour with fewer than 3
        points, landmarks out of contour order, an unknown criterion or bad parameters.

    Warns
    -----
    UserWarning
        When it stops at ``max_iter > 0`` iterations without converging (``Sliding.converged``
        is False; the result then depends on ``max_iter``).
    """
    if criterion not in CRITERIA:
        raise ValueError(f"criterion must be one of {CRITERIA}, got {criterion!r}")
    if max_iter < 0:
        raise ValueError(f"max_iter must be >= 0, got {max_iter}")
    if not 0.0 <= min_spacing < 1.0:
        raise ValueError(f"min_spacing must be in [0, 1), got {min_spacing}")
    if not tol >= 0.0:
        raise ValueError(f"tol must be >= 0, got {tol}")
    if isinstance(points, Landmarks):
        if contours is None:
            contours = [np.asarray(s.contour) for s in points.shapes]
        if reflected is None:
            reflected = per_shape(points, "reflected")
        points = points.points
    if contours is None:
        raise ValueError("contours: needed unless points is a Landmarks")
    x = np.asarray(points, dtype=np.float64)
    if x.ndim != 3 or x.shape[2] != 2 or x.shape[0] < 2 or x.shape[1] < 3:
        raise ValueError(f"points: expected (S >= 2, L >= 3, 2), got {x.shape}")
    if not np.all(np.isfinite(x)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(x), axis=(1, 2)))[0])
        raise ValueError(f"points: shape {bad} has non-finite coordinates")
    if len(contours) != len(x):
        raise ValueError(f"contours: expected {len(x)} (one per shape), got {len(contours)}")
    cs = []
    for s, c in enumerate(contours):
        arr = np.asarray(c, dtype=np.float64)
        if arr.ndim != 2 or arr.shape[1] != 2 or len(arr) < 3 or not np.all(np.isfinite(arr)):
            raise ValueError(f"contours[{s}]: expected a finite (N >= 3, 2) array, got {arr.shape}")
        cs.append(arr)
    # The shapes matched as mirror images (reflection=True) are slid mirrored back (x -> -x,
    # their contours traversed the other way): their landmarks then run round them forwards and
    # their sets align with the others' by a rotation. The result is mirrored again at the end.
    mirror = np.zeros(len(x), dtype=bool)
    if reflected is not None:
        mirror = np.asarray(reflected, dtype=bool).reshape(-1)
        if mirror.shape != (len(x),):
            raise ValueError(f"reflected: expected ({len(x)},) flags, got {mirror.shape}")
        x = x.copy()
        for k in np.flatnonzero(mirror):
            x[k, :, 0] *= -1.0
            cs[k] = (cs[k] * [-1.0, 1.0])[::-1].copy()
    free = ~_fixed_mask(fixed, x.shape[1])
    geo = _Contours(cs)
    t = np.stack([contour_parameter(c, p) for c, p in zip(cs, x)])
    _check_order(t, geo.n)

    n = geo.n[:, None].astype(np.float64)
    # The closest two neighbours may come, in contour-parameter units of each shape.
    floor = min_spacing * n / x.shape[1]
    state = _evaluate(geo, t, criterion)
    history = [state.value]
    converged = stalled = False
    change = float("nan")
    for _ in range(max_iter):
        ahead = np.mod(np.roll(t, -1, axis=1) - t, n)
        behind = np.mod(t - np.roll(t, 1, axis=1), n)
        # Each landmark may use at most half of the slack above the floor on either side, so no
        # gap ends below the floor (or below itself, if it already was).
        lo = np.where(free, -0.5 * np.maximum(behind - floor, 0.0), 0.0)
        hi = np.where(free, 0.5 * np.maximum(ahead - floor, 0.0), 0.0)
        # Take the step, or the largest of its halvings, that lowers the criterion. A bending
        # step is a Newton step cut to the box, which need not be a descent where the box is
        # tight (evenly spaced landmarks at the floor): then the scaled gradient is tried.
        new = None
        for step in _steps(state, criterion, free, lo, hi):
            for halving in range(_HALVINGS + 1):
                cand_t = np.mod(t + 0.5**halving * step, n)
                cand = _evaluate(geo, cand_t, criterion)
                if cand.value < state.value:
                    new = cand
                    break
            if new is not None:
                break
        if new is None:
            # No move along either step lowers the criterion: the end of the descent along the
            # steps the local model (the mean and the alignment held) proposes. After some
            # descent that is where sliding ends; with none at all (the criterion is not 0, as
            # for identical shapes) the landmarks were not slid, and that is reported.
            stalled = len(history) == 1 and state.value > _NOTHING * len(x)
            converged = not stalled
            break
        change = (state.value - new.value) / max(abs(state.value), 1e-300)
        t, state = cand_t, new
        history.append(state.value)
        if change <= tol:
            converged = True
            break
    if stalled:
        warnings.warn(
            "slide_semilandmarks: not slid: no slide the local model proposes lowers the "
            "criterion from the start (its mean and alignment move with the slides); a lower "
            "min_spacing leaves the landmarks more room",
            UserWarning,
            stacklevel=2,
        )
    elif not converged and max_iter > 0:
        warnings.warn(
            f"slide_semilandmarks: stopped unconverged after max_iter={max_iter} iterations "
            f"(last relative change {change:.2g}, tol={tol:g})",
            UserWarning,
            stacklevel=2,
        )
    gaps = np.mod(np.roll(t, -1, axis=1) - t, n) * (x.shape[1] / n)
    slid = geo.point(t)
    params = t.copy()
    for k in np.flatnonzero(mirror):
        slid[k, :, 0] *= -1.0
        # Point i of the reversed contour is point N - 1 - i of the shape's own.
        params[k] = np.mod(geo.n[k] - 1 - t[k], geo.n[k])
    return Sliding(
        closest=float(gaps.min()),
        points=slid,
        params=params,
        criterion=criterion,
        objective=np.asarray(history),
        iterations=len(history) - 1,
        converged=converged,
    )


@dataclass(frozen=True)
class _State:
    """The landmarks aligned at one set of contour parameters, and the criterion there."""

    value: float
    aligned: FloatArray  # (S, L, 2) in the unit-size Procrustes frame
    mean: FloatArray  # (L, 2)
    tan: FloatArray  # (S, L, 2): d aligned / d t
    bend: FloatArray | None  # (L, L) bending energy matrix of the mean, for "bending"


def _evaluate(geo: _Contours, t: FloatArray, criterion: str) -> _State:
    """Align the landmarks at ``t`` by GPA and evaluate the criterion in the aligned frame."""
    pts, dpdt = geo.point_and_tangent(t)
    aligned, mean, tr = generalized_procrustes(pts)
    # The tangent of each landmark in the aligned frame: aligned = scale * R p + shift.
    tan = tr.scale[:, None, None] * np.einsum("sij,slj->sli", tr.rotation, dpdt)
    if criterion == "procrustes":
        return _State(float(np.sum((aligned - mean) ** 2)), aligned, mean, tan, None)
    bend = bending_energy_matrix(mean)
    value = float(np.einsum("sli,lm,smi->", aligned, bend, aligned))
    return _State(value, aligned, mean, tan, bend)


def _steps(
    state: _State, criterion: str, free: npt.NDArray[np.bool_], lo: FloatArray, hi: FloatArray
) -> Iterator[FloatArray]:
    """Yield the steps to try in turn: :func:`_step`, then for ``"bending"`` the gradient's."""
    yield _step(state, criterion, free, lo, hi)
    if criterion == "bending":
        yield _gradient_step(state, free, lo, hi)


def _gradient_step(
    state: _State, free: npt.NDArray[np.bool_], lo: FloatArray, hi: FloatArray
) -> FloatArray:
    """Return the bending energy's gradient step, scaled by its Hessian's diagonal, on the pin.

    With ``H`` and ``g`` as in :func:`_step`, the move ``-g / diag(H)`` per component (a Jacobi
    step), projected onto the pin and the box in the metric ``diag(H)``: a descent direction of
    the local model (see :func:`_project`), whose halvings the caller tries.
    """
    bend, aligned, tan = state.bend, state.aligned, state.tan
    assert bend is not None
    w = np.sqrt(np.maximum(np.einsum("sli,sli->sl", tan, tan), 1e-300))
    g = np.einsum("sli,lm,smi->sl", tan, bend, aligned)
    diag = np.einsum("sli,sli->sl", tan, tan) * np.diag(bend)[None]
    diag = np.maximum(diag, 1e-300)
    target = np.where(free, -g / diag, 0.0)
    return np.where(free, _project(target, w, lo, hi, metric=diag), 0.0)


def _step(
    state: _State, criterion: str, free: npt.NDArray[np.bool_], lo: FloatArray, hi: FloatArray
) -> FloatArray:
    """(S, L) contour-parameter moves minimising the criterion's local model, mean held.

    Each step satisfies the pin (the aligned-frame arc-length slides of each landmark sum to zero
    over the shapes, see the module docs) and the box ``lo <= d <= hi``.

    ``"procrustes"``
        A landmark's squared distance to the mean, moved by ``d`` along its tangent ``tan``, is
        ``|tan|^2 (d - d0)^2`` plus a constant, ``d0`` the foot of the perpendicular from the
        mean: the problem separates by landmark, and the step is the exact projection of ``d0``
        onto the pin and the box.
    ``"bending"``
        Shape ``s``'s bending energy after moving its free landmarks by ``d`` is
        ``sum_i (x_i + T_i d)^T B (x_i + T_i d)`` over the coordinates ``i``, with
        ``T_i = diag(tan_i)``: ``d^T H d + 2 g^T d`` plus a constant, ``H = sum_i T_i B T_i``,
        ``g = sum_i T_i B x_i``. One projected Newton step (Bertsekas 1982): the components
        with no room in the direction their gradient pulls them are held, the others take the
        Newton step of the pinned problem; what that moves out of the box is held at its bound
        and the rest solved again (up to ``_ROUNDS`` times), then projected onto the pin and
        the box.
    """
    aligned, tan = state.aligned, state.tan
    norm2 = np.maximum(np.einsum("sli,sli->sl", tan, tan), 1e-300)
    w = np.sqrt(norm2)
    if criterion == "procrustes":
        # Separable: the box and pin projection of the feet of the perpendiculars is exact.
        target = np.einsum("sli,sli->sl", state.mean[None] - aligned, tan) / norm2
        return np.where(free, _project(target, w, lo, hi), 0.0)
    s, n_lm, _ = aligned.shape
    f = np.flatnonzero(free)
    step = np.zeros((s, n_lm))
    if len(f) == 0:
        return step
    bend = state.bend
    assert bend is not None
    tf = tan[:, f, :]  # (S, F, 2)
    h = np.einsum("sfi,fg,sgi->sfg", tf, bend[np.ix_(f, f)], tf)
    g = np.einsum("sfi,fl,sli->sf", tf, bend[f], aligned)
    ridge = _RIDGE * np.maximum(np.trace(h, axis1=1, axis2=2), 1e-300) / len(f)
    h = h + ridge[:, None, None] * np.eye(len(f))[None]
    w = w[:, f]
    lof, hif = lo[:, f], hi[:, f]
    room = _ROOM * float(np.mean(hif - lof))
    held = ((lof > -room) & (g > 0.0)) | ((hif < room) & (g < 0.0))
    value = np.zeros_like(g)
    for _ in range(_ROUNDS):
        d = _pinned_newton(h, g, w, held, value)
        out = ~held & ((d < lof) | (d > hif))
        if not out.any():
            break
        # Hold what left the box at its bound, and solve again for the rest.
        value = np.where(out, np.clip(d, lof, hif), value)
        held = held | out
    step[:, f] = _project(d, w, lof, hif)
    return step


def _pinned_newton(
    h: FloatArray,
    g: FloatArray,
    w: FloatArray,
    held: npt.NDArray[np.bool_],
    value: FloatArray,
) -> FloatArray:
    """Minimise ``sum_s d_s^T h_s d_s / 2 + g_s^T d_s`` s.t. ``sum_s w_s d_s = 0``, held fixed.

    ``h`` is (S, F, F) positive definite, the rest (S, F); the equality holds per column (one per
    landmark), the held components keep ``value``. Given the multipliers ``lam``,
    ``d_s = h_s^-1 (-g_s - w_s lam)`` on each shape's free components; the pin is then one
    (F, F) system for ``lam``. A landmark held in every shape has nothing to pin (multiplier 0).
    """
    s, m = g.shape
    eye = np.eye(m)
    x0 = np.zeros((s, m))
    xw = np.zeros((s, m, m))
    # Chunks bound the (chunk, F, F + 1) systems' memory.
    chunk = max(1, int(2**24 // (m * (m + 1))))
    for c0 in range(0, s, chunk):
        c1 = min(s, c0 + chunk)
        hc, free, val = h[c0:c1], ~held[c0:c1], value[c0:c1]
        both = free[:, :, None] & free[:, None, :]
        # Held rows and columns become the identity (scaled), the held values move to the
        # right-hand side.
        diag = np.einsum("sii->si", hc)
        a = np.where(both, hc, eye[None] * diag[:, :, None])
        fixed = np.where(free, 0.0, val)
        b0 = np.where(free, -g[c0:c1] - np.einsum("sij,sj->si", hc, fixed), diag * fixed)
        rhs = np.concatenate(
            [b0[:, :, None], eye[None] * (free * w[c0:c1])[:, :, None]],
            axis=2,
        )
        sol = np.linalg.solve(a, rhs)
        x0[c0:c1], xw[c0:c1] = sol[:, :, 0], sol[:, :, 1:]
    mat = np.einsum("sf,sfg->fg", w, xw)
    none_free = np.all(held, axis=0)
    mat = np.where(none_free[:, None] | none_free[None, :], eye, mat)
    lam = np.linalg.solve(mat, np.where(none_free, 0.0, np.einsum("sf,sf->f", w, x0)))
    return np.asarray(x0 - np.einsum("sfg,g->sf", xw, lam))


def _project(
    v: FloatArray,
    w: FloatArray,
    lo: FloatArray,
    hi: FloatArray,
    metric: FloatArray | None = None,
) -> FloatArray:
    """Return the point nearest ``v`` (S, F) with ``lo <= d <= hi``, ``sum_s w d = 0`` per column.

    In the norm ``sum m d^2``, by default ``m = w^2`` (arc length in the aligned frame, ``w`` the
    tangents' lengths): ``d = clip(v - lam w / m, lo, hi)``, each column's multiplier ``lam``
    found by bisection (``sum_s w d`` decreases in it, and ``d = 0`` is feasible, so it has a
    root). Projected in the metric that scaled a gradient step (``v = -g / m``), the result is a
    descent direction of the gradient ``g``: ``g . d = -sum m v d <= 0``.
    """
    w = np.maximum(w, 1e-300)
    m = w * w if metric is None else np.maximum(metric, 1e-300)
    k = w / m  # d = clip(v - lam k, lo, hi)
    lam_lo = np.min((v - hi) / k, axis=0)
    lam_hi = np.max((v - lo) / k, axis=0)
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lam_lo + lam_hi)
        above = np.sum(w * np.clip(v - mid * k, lo, hi), axis=0) > 0.0
        lam_lo = np.where(above, mid, lam_lo)
        lam_hi = np.where(above, lam_hi, mid)
    return np.asarray(np.clip(v - 0.5 * (lam_lo + lam_hi) * k, lo, hi))
