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

One iteration aligns the current landmarks by generalized Procrustes analysis
(:func:`~medialmark.model.generalized_procrustes`), then, holding the alignment and the mean
fixed, solves for each shape's tangential displacements (in closed form per landmark for
``"procrustes"``; one linear system per shape for ``"bending"``), and moves each landmark that far
along its contour polyline. Iterations stop when the relative change of the criterion drops below
``tol`` or after ``max_iter``.

Spacing. Both criteria have degenerate minima on real outlines: landmarks bunch up where the
shapes agree and leave the rest of the outline unsampled, and the model's variances fall towards
zero while its correspondence gets worse. Measured by ``python benches/table1_diagnosis.py``
(the whole table is in ``docs/table1-diagnosis.md``): procrustes sliding of medialmark's landmarks
without a floor (``min_spacing=0``) leaves the closest pair of some hearts shape at 0.00 of the
mean spacing after 100 iterations, and on the IMM contours moves them further from the human
landmarks (2.0 % of the perimeter, against 1.6 % with the floor).
``min_spacing`` (default 0.5) is therefore a hard constraint: a step is clipped so that no two
neighbouring landmarks of a shape come closer than that fraction of its mean spacing (and a pair
that starts closer never gets closer), which also keeps their cyclic order. Even so the sliding
rarely converges within 100 iterations on real data (it creeps along the constraint), so
``Sliding.converged`` is reported, and the result depends on ``max_iter``.

What it does to the measures. Sliding lowers the Davies et al. compactness and generalisation
of *any* landmark set a lot -- of even arc-length samples as much as of medialmark's -- because
it minimises (for ``"procrustes"``) the very variance they measure; a slid model must therefore
be compared with a slid baseline, never with an unslid one (``compare_models(slide=...)`` adds
both rows). Whether the slid points are closer to anatomical landmarks depends on the data: see
``docs/table1-diagnosis.md``.

This is numpy code rather than Rust: it is a few vectorised array operations per iteration
(``O(S L)`` for ``"procrustes"``, ``O(S L^3)`` for ``"bending"``) next to the Procrustes fit
it needs, which lives in :mod:`medialmark.model`.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ._api import Landmarks
from .contour import contour_parameter
from .model import generalized_procrustes

__all__ = ["CRITERIA", "Sliding", "bending_energy_matrix", "slide_semilandmarks"]

FloatArray = npt.NDArray[np.float64]

#: The sliding criteria :func:`slide` knows.
CRITERIA = ("procrustes", "bending")
# Relative ridge that keeps the bending-energy systems positive definite (B has an affine null
# space, and a shape with few sliding landmarks can be nearly singular along it).
_RIDGE = 1e-10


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
        Whether the relative change fell below ``tol`` before ``max_iter``.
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
) -> Sliding:
    """Slide landmarks along their contours to minimise a criterion against the mean.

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
        Stop when the criterion changes by less than ``tol`` times its value in one iteration.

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
    free = ~_fixed_mask(fixed, x.shape[1])
    geo = _Contours(cs)
    t = np.stack([contour_parameter(c, p) for c, p in zip(cs, x)])
    _check_order(t, geo.n)

    n = geo.n[:, None].astype(np.float64)
    # The closest two neighbours may come, in contour-parameter units of each shape.
    floor = min_spacing * n / x.shape[1]
    history = []
    converged = False
    iterations = 0
    for it in range(max_iter + 1):
        pts, dpdt = geo.point_and_tangent(t)
        aligned, mean, tr = generalized_procrustes(pts)
        # The tangent of each landmark in the aligned frame: aligned = scale * R p + shift.
        tan = tr.scale[:, None, None] * np.einsum("sij,slj->sli", tr.rotation, dpdt)
        if criterion == "procrustes":
            value = float(np.sum((aligned - mean) ** 2))
        else:
            bend = bending_energy_matrix(mean)
            value = float(np.einsum("sli,lm,smi->", aligned, bend, aligned))
        history.append(value)
        if it > 0 and abs(history[-2] - value) <= tol * max(abs(history[-2]), 1e-300):
            converged = True
            break
        if it == max_iter:
            break
        if criterion == "procrustes":
            step = _procrustes_step(aligned, mean, tan)
        else:
            step = _bending_step(aligned, tan, bend, free)
        step[:, ~free] = 0.0
        ahead = np.mod(np.roll(t, -1, axis=1) - t, n)
        behind = np.mod(t - np.roll(t, 1, axis=1), n)
        # Each landmark may use at most half of the slack above the floor on either side, so no
        # gap ends below the floor (or below itself, if it already was).
        step = np.clip(
            step,
            -0.5 * np.maximum(behind - floor, 0.0),
            0.5 * np.maximum(ahead - floor, 0.0),
        )
        t = np.mod(t + step, n)
        iterations += 1
    if not converged and max_iter > 0:
        change = abs(history[-2] - history[-1]) / max(abs(history[-2]), 1e-300)
        warnings.warn(
            f"slide_semilandmarks: stopped unconverged after max_iter={max_iter} iterations "
            f"(last relative change {change:.2g}, tol={tol:g})",
            UserWarning,
            stacklevel=2,
        )
    gaps = np.mod(np.roll(t, -1, axis=1) - t, n) * (x.shape[1] / n)
    return Sliding(
        closest=float(gaps.min()),
        points=geo.point(t),
        params=t,
        criterion=criterion,
        objective=np.asarray(history),
        iterations=iterations,
        converged=converged,
    )


def _procrustes_step(aligned: FloatArray, mean: FloatArray, tan: FloatArray) -> FloatArray:
    """Per landmark, the tangential move onto the foot of the perpendicular from the mean."""
    norm2 = np.maximum(np.einsum("sli,sli->sl", tan, tan), 1e-300)
    return np.asarray(np.einsum("sli,sli->sl", mean[None] - aligned, tan) / norm2)


def _bending_step(
    aligned: FloatArray, tan: FloatArray, bend: FloatArray, free: npt.NDArray[np.bool_]
) -> FloatArray:
    """Per shape, the tangential moves of the free landmarks minimising the bending energy.

    ``E(d) = sum_i (x_i + T_i d)^T B (x_i + T_i d)`` over the coordinates ``i``, with
    ``T_i = diag(tan_i)``: the minimiser solves ``(sum_i T_i B T_i) d = -sum_i T_i B x_i``.
    """
    s, n_lm, _ = aligned.shape
    f = np.flatnonzero(free)
    step = np.zeros((s, n_lm))
    if len(f) == 0:
        return step
    bff = bend[np.ix_(f, f)]
    tf = tan[:, f, :]  # (S, F, 2)
    # Chunks bound the (chunk, F, F) systems' memory.
    chunk = max(1, int(2**25 // max(len(f) ** 2, 1)))
    for lo in range(0, s, chunk):
        hi = min(s, lo + chunk)
        tt = tf[lo:hi]
        h = np.einsum("cfi,fg,cgi->cfg", tt, bff, tt)
        g = np.einsum("cfi,fl,cli->cf", tt, bend[f], aligned[lo:hi])
        ridge = _RIDGE * np.maximum(np.trace(h, axis1=1, axis2=2), 1e-300) / len(f)
        h = h + ridge[:, None, None] * np.eye(len(f))[None]
        step[lo:hi, f] = -np.linalg.solve(h, g[..., None])[..., 0]
    return step
