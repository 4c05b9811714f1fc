"""Generalized Procrustes analysis: the alignment step of a point distribution model.

Least-squares similarity alignment of landmark sets (no reflection), the iterated groupwise
alignment onto their mean with an optional tangent-space projection, and the mean point-to-point
distance used for every shape-to-shape distance in :mod:`medialmark.model`. Mirror images
(``landmark(..., reflection=True)``) are mirrored back first (:func:`unreflect`).
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = [
    "SimilarityTransforms",
    "align_similarity",
    "generalized_procrustes",
    "mean_point_distance",
    "unreflect",
]

FloatArray = npt.NDArray[np.float64]


def _check_real(raw: npt.NDArray[Any], what: str) -> None:
    """Refuse arrays that do not hold real numbers, as ``Shape.from_points`` does (``TypeError``).

    numpy would convert them silently: a complex loses its imaginary part, numeric strings are
    parsed, bools become 0 and 1.
    """
    kind = raw.dtype.kind
    if kind in "iuf":
        return
    if kind == "O":
        for i, item in enumerate(raw.flat):
            if not isinstance(item, numbers.Real):
                raise TypeError(
                    f"{what} must hold real numbers, got an object array whose element {i} is "
                    f"{item!r} ({type(item).__name__})"
                )
        return
    if kind == "b":
        raise TypeError(f"{what} must hold real numbers, got a bool array of shape {raw.shape}")
    raise TypeError(
        f"{what} must hold real numbers (int or float), got an array of dtype {raw.dtype}"
    )


def _as_shapes(points: npt.ArrayLike, what: str = "points") -> FloatArray:
    """Validate an ``(S, L, 2)`` array of finite coordinates."""
    raw = np.asarray(points)
    _check_real(raw, what)
    arr = np.asarray(raw, dtype=np.float64)
    if arr.ndim != 3 or arr.shape[2] != 2:
        raise ValueError(f"{what}: expected an array of shape (S, L, 2), got {arr.shape}")
    if arr.shape[0] < 1 or arr.shape[1] < 2:
        raise ValueError(f"{what}: need at least 1 shape of at least 2 landmarks, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what}: coordinates must be finite (found NaN or inf)")
    return arr


def unreflect(points: npt.ArrayLike, reflected: npt.ArrayLike | None) -> FloatArray:
    """Mirror back (x -> -x) the landmark sets of the shapes matched as mirror images.

    With ``reflection=True`` a shape's landmarks may correspond to the reference's through a
    reflection (a left hand to a right one: ``Landmarks.reflected``). The alignment here, as
    in geometric morphometrics, uses proper rotations only, so such a set cannot be brought
    onto the others, and a model of the raw sets would spend its first mode on the mirror.
    Mirroring those sets first (about any axis: the alignment removes the rest) is the usual
    remedy for left and right structures; it is what ``medialmark model``, the report and
    :func:`~medialmark.evaluate.evaluate` do with the flags they are given.

    Parameters
    ----------
    points : array_like, shape (S, L, 2)
        Landmark sets.
    reflected : array_like of bool, shape (S,), or None
        Which sets to mirror; None or all False returns the sets unchanged (as a copy).

    Returns
    -------
    ndarray, shape (S, L, 2)

    Raises
    ------
    ValueError
        When ``reflected`` does not hold one flag per set.

    >>> unreflect([[[1.0, 2.0], [3.0, 4.0]], [[1.0, 2.0], [3.0, 4.0]]], [False, True])[1].tolist()
    [[-1.0, 2.0], [-3.0, 4.0]]
    """
    out = np.array(points, dtype=np.float64)
    if out.ndim != 3 or out.shape[2] != 2:
        raise ValueError(f"points: expected an array of shape (S, L, 2), got {out.shape}")
    if reflected is None:
        return out
    flags = np.asarray(reflected, dtype=bool).reshape(-1)
    if flags.shape != (out.shape[0],):
        raise ValueError(f"reflected: expected {out.shape[0]} flags, got {flags.shape[0]}")
    out[flags, :, 0] *= -1.0
    return out


def _centroid_size(centred: FloatArray) -> FloatArray:
    """Centroid size ``sqrt(sum_i |x_i - c|^2)`` of centred shapes ``(..., L, 2)``."""
    return np.asarray(np.sqrt(np.sum(centred * centred, axis=(-2, -1))), dtype=np.float64)


def _rotations(source: FloatArray, target: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Optimal proper rotations taking centred ``source`` onto centred ``target``.

    Parameters
    ----------
    source, target : ndarray, shape (..., L, 2)
        Centred shapes (broadcastable).

    Returns
    -------
    rotation : ndarray, shape (..., 2, 2)
        Rotation matrices ``R`` (``det R = +1``) minimising ``|source @ R.T - target|`` in the
        least-squares sense (Kabsch/Umeyama with the reflection removed by the sign fix).
    trace : ndarray, shape (...)
        ``sum_i target_i . (R source_i)``, the numerator of the optimal scale.

    """
    cross = np.swapaxes(source, -1, -2) @ target  # (..., 2, 2) = sum_i s_i t_i^T
    u, sv, vt = np.linalg.svd(cross)
    d = np.sign(np.linalg.det(u @ vt))
    d = np.where(d == 0.0, 1.0, d)
    fix = np.ones_like(sv)
    fix[..., 1] = d
    # Row form: source @ M with M = U diag(1, d) V^T; the column-form rotation is R = M^T.
    m = (u * fix[..., None, :]) @ vt
    trace = np.sum(sv * fix, axis=-1)
    return np.swapaxes(m, -1, -2), trace


@dataclass(frozen=True)
class SimilarityTransforms:
    """Per-shape similarity transforms ``p' = scale * R p + translation``.

    Attributes
    ----------
    scale : ndarray, shape (S,)
        Isotropic scale factors (1 when scaling was not allowed).
    rotation : ndarray, shape (S, 2, 2)
        Proper rotation matrices (determinant +1) acting on column vectors.
    translation : ndarray, shape (S, 2)
        Translations applied after scaling and rotation.

    """

    scale: FloatArray
    rotation: FloatArray
    translation: FloatArray

    def apply(self, points: npt.ArrayLike) -> FloatArray:
        """Apply the transforms to ``(S, L, 2)`` points (shape ``i`` by transform ``i``).

        Parameters
        ----------
        points : array_like, shape (S, L, 2)
            Shapes in their original frames.

        Returns
        -------
        ndarray, shape (S, L, 2)
            ``scale[i] * points[i] @ rotation[i].T + translation[i]``.

        """
        p = np.asarray(points, dtype=np.float64)
        out = self.scale[:, None, None] * (p @ np.swapaxes(self.rotation, -1, -2))
        return np.asarray(out + self.translation[:, None, :], dtype=np.float64)

    def invert(self, aligned: npt.ArrayLike) -> FloatArray:
        """Map aligned ``(S, L, 2)`` points back to the original frames.

        Parameters
        ----------
        aligned : array_like, shape (S, L, 2)
            Shapes in the aligned frame.

        Returns
        -------
        ndarray, shape (S, L, 2)
            ``((aligned[i] - translation[i]) @ rotation[i]) / scale[i]``.

        """
        a = np.asarray(aligned, dtype=np.float64) - self.translation[:, None, :]
        return np.asarray((a @ self.rotation) / self.scale[:, None, None], dtype=np.float64)


def align_similarity(
    shape: npt.ArrayLike, target: npt.ArrayLike, *, scale: bool = True
) -> tuple[FloatArray, SimilarityTransforms]:
    """Align one or several shapes to a target by the least-squares similarity (no reflection).

    Parameters
    ----------
    shape : array_like, shape (L, 2) or (S, L, 2)
        Shape(s) to move.
    target : array_like, shape (L, 2)
        Target shape.
    scale : bool, default True
        Allow an isotropic scale (full Procrustes fit); otherwise only rotation + translation.

    Returns
    -------
    aligned : ndarray, same shape as ``shape``
        The moved shape(s).
    transforms : SimilarityTransforms
        One transform per shape (``S = 1`` for a single shape).

    Raises
    ------
    ValueError
        If the shapes do not match the target or a shape has all landmarks coincident.

    """
    x = np.asarray(shape, dtype=np.float64)
    single = x.ndim == 2
    xs = _as_shapes(x[None] if single else x, "shape")
    t = np.asarray(target, dtype=np.float64)
    if t.shape != xs.shape[1:]:
        raise ValueError(f"target: expected shape {xs.shape[1:]}, got {t.shape}")
    aligned, transforms = _align_to(xs, t, scale=scale)
    return (aligned[0] if single else aligned), transforms


def _align_to(
    xs: FloatArray, target: FloatArray, *, scale: bool
) -> tuple[FloatArray, SimilarityTransforms]:
    """Similarity-align ``(S, L, 2)`` shapes onto ``target (L, 2)``."""
    c = xs.mean(axis=1)
    centred = xs - c[:, None, :]
    tc = target.mean(axis=0)
    tcen = target - tc
    size2 = np.sum(centred * centred, axis=(1, 2))
    if np.any(size2 <= 0.0):
        bad = int(np.flatnonzero(size2 <= 0.0)[0])
        raise ValueError(f"shape {bad}: all landmarks coincide (zero centroid size)")
    rot, trace = _rotations(centred, tcen[None])
    s = trace / size2 if scale else np.ones(len(xs))
    moved = s[:, None, None] * (centred @ np.swapaxes(rot, -1, -2)) + tc
    trans = tc - s[:, None] * np.einsum("sij,sj->si", rot, c)
    return moved, SimilarityTransforms(scale=s, rotation=rot, translation=trans)


def generalized_procrustes(
    points: npt.ArrayLike,
    *,
    scale: bool = True,
    tangent: bool | None = None,
    max_iter: int = 100,
    tol: float = 1e-10,
) -> tuple[FloatArray, FloatArray, SimilarityTransforms]:
    """Generalized Procrustes analysis: align shapes to their common mean.

    Each shape is moved by a similarity (translation, rotation and, with ``scale=True``, an
    isotropic scale) that minimises its squared distance to the current mean; reflections are
    never used (rotations are proper, ``det R = +1``, via the SVD with a sign fix). The mean is
    re-estimated and the process repeats until the mean moves less than ``tol`` (Cootes et al.
    1995, appendix A).

    Gauge (the mean is only defined up to a similarity) is fixed as follows: the mean is centred at
    the origin, has unit centroid size when ``scale=True`` (otherwise its size is the average size
    of the shapes), and is rotated (after each iteration) onto the first shape, i.e. the mean has
    the orientation of ``points[0]`` in the least-squares sense.

    Parameters
    ----------
    points : array_like, shape (S, L, 2)
        Landmark sets in corresponding order.
    scale : bool, default True
        Remove size (shapes are scaled to fit the unit-size mean). With ``False`` only position
        and orientation are removed ("form" rather than "shape").
    tangent : bool, optional
        Project the aligned shapes onto the tangent space at the mean, ``x -> x / (x . m)``, inside
        every iteration (Cootes et al. 1995). Default: ``True`` when ``scale`` is true, else
        ``False`` (it needs ``scale=True``). Why by default: the tangent-space shapes satisfy three
        *linear* constraints (zero centroid, zero rotation against the mean, ``x . m = 1``), so
        their mean is exactly the unit-size Procrustes mean and every linear model built on them
        stays in that space -- ``ShapeModel.project(ShapeModel.reconstruct(b)) == b`` holds exactly
        and the PCA shows no spurious mode from the curvature of the shape sphere. The price is
        that a shape at Procrustes angle ``rho`` is enlarged by ``1 / cos(rho)`` (second order).
        With ``tangent=False`` the aligned shapes are the full Procrustes fits (``|x| = cos rho``).
    max_iter : int, default 100
        Maximum number of iterations.
    tol : float, default 1e-10
        Stop when the Frobenius norm of the change of the mean is below ``tol``.

    Returns
    -------
    aligned : ndarray, shape (S, L, 2)
        The aligned shapes; ``aligned == transforms.apply(points)``.
    mean : ndarray, shape (L, 2)
        The Procrustes mean (centred; unit centroid size when ``scale=True``).
    transforms : SimilarityTransforms
        The per-shape transforms.

    Raises
    ------
    ValueError
        On a malformed array, non-finite values, a shape with zero centroid size, or
        ``tangent=True`` with ``scale=False``.

    Notes
    -----
    Runtime is ``O(n_iter * S * L)``; noise-free similarity copies converge in one iteration.

    """
    xs = _as_shapes(points)
    use_tangent = scale if tangent is None else tangent
    if use_tangent and not scale:
        raise ValueError("tangent=True requires scale=True")
    if max_iter < 1:
        raise ValueError(f"max_iter must be >= 1, got {max_iter}")
    centred = xs - xs.mean(axis=1, keepdims=True)
    sizes = _centroid_size(centred)
    if np.any(sizes <= 0.0):
        bad = int(np.flatnonzero(sizes <= 0.0)[0])
        raise ValueError(f"shape {bad}: all landmarks coincide (zero centroid size)")
    ref = centred[0] / sizes[0] if scale else centred[0].copy()
    mean = ref.copy()
    for _ in range(max_iter):
        aligned, transforms = _align_to(xs, mean, scale=scale)
        if use_tangent:
            aligned, transforms = _to_tangent(aligned, transforms, mean)
        new = aligned.mean(axis=0)
        new = new - new.mean(axis=0)
        if scale:
            size = float(_centroid_size(new))
            if size <= 0.0:
                raise ValueError("the Procrustes mean collapsed to a point")
            new = new / size
        rot, _ = _rotations(new[None], ref[None])
        new = new @ rot[0].T
        change = float(np.linalg.norm(new - mean))
        mean = new
        if change < tol:
            break
    aligned, transforms = _align_to(xs, mean, scale=scale)
    if use_tangent:
        aligned, transforms = _to_tangent(aligned, transforms, mean)
    return aligned, mean, transforms


def _to_tangent(
    aligned: FloatArray, transforms: SimilarityTransforms, mean: FloatArray
) -> tuple[FloatArray, SimilarityTransforms]:
    """Scale centred aligned shapes so that ``x . mean = |mean|^2`` (tangent plane at the mean)."""
    dots = np.einsum("sij,ij->s", aligned, mean)
    if np.any(dots <= 0.0):
        bad = int(np.flatnonzero(dots <= 0.0)[0])
        raise ValueError(f"shape {bad}: more than 90 degrees from the mean, no tangent projection")
    factor = float(np.sum(mean * mean)) / dots
    return aligned * factor[:, None, None], SimilarityTransforms(
        scale=transforms.scale * factor,
        rotation=transforms.rotation,
        translation=transforms.translation * factor[:, None],
    )


def mean_point_distance(a: npt.ArrayLike, b: npt.ArrayLike) -> FloatArray:
    """Mean point-to-point Euclidean distance ``(1/L) sum_i |a_i - b_i|``.

    Parameters
    ----------
    a, b : array_like, shape (..., L, 2)
        Broadcastable shape arrays.

    Returns
    -------
    ndarray, shape (...)
        The distances.

    """
    d = np.asarray(a, dtype=np.float64) - np.asarray(b, dtype=np.float64)
    return np.asarray(np.sqrt(np.sum(d * d, axis=-1)).mean(axis=-1), dtype=np.float64)
