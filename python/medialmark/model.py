"""Point distribution models and the Davies et al. model-quality measures.

A point distribution model (PDM; Cootes, Taylor, Cooper & Graham, "Active shape models - their
training and application", CVIU 61(1), 1995) is built in three steps:

1. the landmark sets are aligned by generalized Procrustes analysis
   (:func:`generalized_procrustes`),
2. the aligned shapes are flattened to vectors ``x = (x_0, y_0, x_1, y_1, ...)`` of length ``2L``,
3. principal component analysis of those vectors gives the mean shape, the modes ``P`` and their
   variances ``lambda``; a shape is then ``x = mean + P b``.

The quality of a model, and hence of the correspondences it was built from, is measured as in
Davies, Twining, Cootes, Waterton & Taylor, "A minimum description length approach to statistical
shape modeling", IEEE Trans. Med. Imaging 21(5), 2002: :func:`compactness`,
:func:`generalization` and :func:`specificity`, each as a function of the number of modes ``M``
and each with its standard error.

Distances
---------
All shape-to-shape distances in this module are the *mean point-to-point Euclidean distance*
in the aligned (model) frame::

    d(x, y) = (1 / L) * sum_i |x_i - y_i|

where ``x_i, y_i`` are the 2-D positions of landmark ``i``. With ``scale=True`` the model frame has
the mean shape at unit centroid size, so distances are fractions of the mean shape's size.
(Davies et al. use the squared Euclidean norm of the whole ``2L`` vector; the mean point-to-point
distance is the more common choice in later work and is in the units of the coordinates.)

Arrays use ``(S, L, 2)`` for ``S`` shapes of ``L`` landmarks with ``(x, y)`` coordinates.
"""

from __future__ import annotations

import contextlib
import io
import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from threadpoolctl import threadpool_limits

from .io import atomic_write, package_version

__all__ = [
    "ShapeModel",
    "SimilarityTransforms",
    "align_similarity",
    "compactness",
    "generalization",
    "generalized_procrustes",
    "mean_point_distance",
    "specificity",
]

_FORMAT_VERSION = 1
_RANK_RTOL = 1e-10
FloatArray = npt.NDArray[np.float64]


def _as_shapes(points: npt.ArrayLike, what: str = "points") -> FloatArray:
    """Validate an ``(S, L, 2)`` array of finite coordinates."""
    arr = np.asarray(points, dtype=np.float64)
    if arr.ndim != 3 or arr.shape[2] != 2:
        raise ValueError(f"{what}: expected an array of shape (S, L, 2), got {arr.shape}")
    if arr.shape[0] < 1 or arr.shape[1] < 2:
        raise ValueError(f"{what}: need at least 1 shape of at least 2 landmarks, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what}: coordinates must be finite (found NaN or inf)")
    return arr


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


def _one_blas_thread() -> contextlib.AbstractContextManager[object]:
    """Limit the BLAS library to one thread (threadpoolctl) for loops of small factorisations.

    :func:`generalization` runs S singular value decompositions of (S-1) x 2L matrices. For
    matrices this small a multi-threaded OpenBLAS spends its time synchronising: 218 folds of
    217 x 128 took 13.9 s with OpenBLAS's default threads on a loaded 2-core machine and 0.76 s
    with one (``benches`` note in BENCHMARKS.md). threadpoolctl is the standard tool for this
    (scikit-learn uses it); the results are the same either way.
    """
    limits: contextlib.AbstractContextManager[object] = threadpool_limits(limits=1, user_api="blas")
    return limits


def _pca(flat: FloatArray, n_modes: int | None) -> tuple[FloatArray, FloatArray, FloatArray, float]:
    """PCA of ``(S, D)`` data by SVD of the centred data matrix.

    Returns the mean ``(D,)``, modes ``(M, D)`` (rows, unit norm, sign fixed so the entry of
    largest magnitude is positive), variances ``(M,)`` (``s^2 / (S - 1)``) and the total variance.
    """
    s_count = flat.shape[0]
    mean = flat.mean(axis=0)
    centred = flat - mean
    _, sv, vt = np.linalg.svd(centred, full_matrices=False)
    variances = sv * sv / (s_count - 1)
    total = float(variances.sum())
    # numerically non-zero modes: singular value above 1e-10 of the largest; at most S - 1
    rank = int(np.sum(sv > (sv[0] if sv.size else 0.0) * _RANK_RTOL))
    rank = min(rank, s_count - 1)
    if n_modes is not None:
        if n_modes < 1:
            raise ValueError(f"n_modes must be >= 1, got {n_modes}")
        rank = min(rank, n_modes)
    modes = vt[:rank]
    idx = np.argmax(np.abs(modes), axis=1)
    signs = np.sign(modes[np.arange(rank), idx])
    modes = modes * np.where(signs == 0.0, 1.0, signs)[:, None]
    return mean, modes, variances[:rank].copy(), total


@dataclass(frozen=True)
class ShapeModel:
    """A linear point distribution model ``x = mean + sum_m b_m * modes[m]``.

    Build one with :meth:`ShapeModel.fit`. All coordinates are in the model (aligned) frame.

    Attributes
    ----------
    mean : ndarray, shape (L, 2)
        The mean of the aligned training shapes (the PCA centre).
    modes : ndarray, shape (M, L, 2)
        Orthonormal modes (each has unit Frobenius norm), ordered by decreasing variance.
    variances : ndarray, shape (M,)
        Mode variances ``lambda_m`` (eigenvalues of the sample covariance), descending.
    n_shapes : int
        Number of training shapes ``S``.
    total_variance : float
        Sum of all eigenvalues, including modes not kept.
    scale : bool
        Whether size was removed by the alignment.
    tangent : bool
        Whether the aligned shapes were projected to the tangent space.

    """

    mean: FloatArray
    modes: FloatArray
    variances: FloatArray
    n_shapes: int
    total_variance: float
    scale: bool = True
    tangent: bool = True

    def __repr__(self) -> str:
        """Summarise in one line (the generated repr would print every array in full)."""
        ratio = self.explained_variance_ratio
        first = f", mode 1 {ratio[0]:.1%} of the variance" if len(ratio) else ""
        return (
            f"ShapeModel({self.n_shapes} shapes × {self.n_landmarks} landmarks, "
            f"{self.n_modes} modes{first})"
        )

    @classmethod
    def fit(
        cls,
        points: npt.ArrayLike,
        *,
        n_modes: int | None = None,
        scale: bool = True,
        tangent: bool | None = None,
    ) -> ShapeModel:
        """Fit a model to landmark sets: Procrustes alignment, then PCA.

        Parameters
        ----------
        points : array_like, shape (S, L, 2)
            Corresponding landmark sets, ``S >= 2``.
        n_modes : int, optional
            Keep at most this many modes. By default all numerically non-zero modes are kept
            (singular value above ``1e-10`` times the largest; at most ``S - 1``).
        scale : bool, default True
            Remove size in the alignment (see :func:`generalized_procrustes`).
        tangent : bool, optional
            Tangent-space projection; default ``scale`` (see :func:`generalized_procrustes`).

        Returns
        -------
        ShapeModel
            The fitted model.

        Raises
        ------
        ValueError
            For fewer than 2 shapes or invalid coordinates.

        """
        xs = _as_shapes(points)
        if xs.shape[0] < 2:
            raise ValueError(f"points: need at least 2 shapes to fit a model, got {xs.shape[0]}")
        use_tangent = scale if tangent is None else tangent
        aligned, _, _ = generalized_procrustes(xs, scale=scale, tangent=use_tangent)
        return cls._from_aligned(aligned, n_modes=n_modes, scale=scale, tangent=use_tangent)

    @classmethod
    def _from_aligned(
        cls, aligned: FloatArray, *, n_modes: int | None, scale: bool, tangent: bool
    ) -> ShapeModel:
        s_count, n_lm, _ = aligned.shape
        mean, modes, variances, total = _pca(aligned.reshape(s_count, 2 * n_lm), n_modes)
        return cls(
            mean=mean.reshape(n_lm, 2),
            modes=modes.reshape(-1, n_lm, 2),
            variances=variances,
            n_shapes=int(s_count),
            total_variance=total,
            scale=scale,
            tangent=tangent,
        )

    @property
    def n_landmarks(self) -> int:
        """Number of landmarks ``L``."""
        return int(self.mean.shape[0])

    @property
    def n_modes(self) -> int:
        """Number of modes kept ``M``."""
        return int(self.modes.shape[0])

    @property
    def explained_variance_ratio(self) -> FloatArray:
        """Fraction of the total variance carried by each kept mode, shape (M,)."""
        if self.total_variance <= 0.0:
            return np.zeros_like(self.variances)
        return np.asarray(self.variances / self.total_variance, dtype=np.float64)

    def _reference(self) -> FloatArray:
        """Return the alignment target of new shapes: the mean, at unit size when ``scale``."""
        ref = self.mean - self.mean.mean(axis=0)
        if self.scale:
            size = float(_centroid_size(ref))
            if size > 0.0:
                ref = ref / size
        return np.asarray(ref, dtype=np.float64)

    def align(self, shape: npt.ArrayLike) -> FloatArray:
        """Similarity-align shape(s) into the model frame, as the training shapes were.

        The target is the mean at unit centroid size (with ``scale``); with ``tangent`` the result
        is also projected onto the tangent plane at the mean, which makes the model space a set of
        fixed points: ``align(reconstruct(b)) == reconstruct(b)``.

        Parameters
        ----------
        shape : array_like, shape (L, 2) or (S, L, 2)
            Shape(s) in any position, orientation (and size, when ``scale``).

        Returns
        -------
        ndarray, same shape as ``shape``
            The aligned shape(s).

        """
        x = np.asarray(shape, dtype=np.float64)
        single = x.ndim == 2
        xs = _as_shapes(x[None] if single else x, "shape")
        if xs.shape[1] != self.n_landmarks:
            raise ValueError(f"shape: expected {self.n_landmarks} landmarks, got {xs.shape[1]}")
        ref = self._reference()
        aligned, _ = _align_to(xs, ref, scale=self.scale)
        if self.tangent:
            aligned = aligned / np.einsum("sij,ij->s", aligned, ref)[:, None, None]
        return aligned[0] if single else aligned

    def project(self, shape: npt.ArrayLike) -> FloatArray:
        """Model weights of shape(s): :meth:`align`, then ``b = P^T (x - mean)``.

        Parameters
        ----------
        shape : array_like, shape (L, 2) or (S, L, 2)
            Shape(s) in any pose.

        Returns
        -------
        ndarray, shape (M,) or (S, M)
            Weights ``b`` (one row per shape).

        """
        x = np.asarray(shape, dtype=np.float64)
        aligned = self.align(x)
        diff = (aligned - self.mean).reshape(*aligned.shape[:-2], -1)
        return np.asarray(diff @ self.modes.reshape(self.n_modes, -1).T, dtype=np.float64)

    def reconstruct(self, weights: npt.ArrayLike) -> FloatArray:
        """Shape(s) ``mean + sum_m b_m modes[m]`` in the model frame.

        Parameters
        ----------
        weights : array_like, shape (K,) or (S, K), K <= M
            Weights of the first ``K`` modes (missing ones are zero).

        Returns
        -------
        ndarray, shape (L, 2) or (S, L, 2)
            The reconstructed shape(s).

        """
        b = np.asarray(weights, dtype=np.float64)
        if b.ndim not in (1, 2) or b.shape[-1] > self.n_modes:
            raise ValueError(
                f"weights: expected shape (K,) or (S, K) with K <= {self.n_modes}, got {b.shape}"
            )
        k = b.shape[-1]
        flat = b @ self.modes[:k].reshape(k, -1)
        return np.asarray(self.mean + flat.reshape(*b.shape[:-1], self.n_landmarks, 2))

    def instance(
        self,
        weights: npt.ArrayLike,
        *,
        scale: float = 1.0,
        angle: float = 0.0,
        translation: tuple[float, float] = (0.0, 0.0),
    ) -> FloatArray:
        """Place a model instance in an image: ``T(mean + P b)`` (Cootes et al. 1995).

        Parameters
        ----------
        weights : array_like, shape (K,), K <= M
            Mode weights.
        scale : float, default 1.0
            Isotropic scale of the pose.
        angle : float, default 0.0
            Counter-clockwise rotation in radians (in a y-up frame; clockwise on y-down images).
        translation : tuple of float, default (0, 0)
            Position of the instance's origin (the model mean's centroid is at the origin).

        Returns
        -------
        ndarray, shape (L, 2)
            The posed instance.

        """
        b = np.asarray(weights, dtype=np.float64)
        if b.ndim != 1:
            raise ValueError(f"weights: expected shape (K,), got {b.shape}")
        x = self.reconstruct(b)
        c, s = np.cos(angle), np.sin(angle)
        rot = np.array([[c, -s], [s, c]])
        return np.asarray(scale * x @ rot.T + np.asarray(translation, dtype=np.float64))

    def mode_shapes(self, mode: int, sigmas: Sequence[float] = (-2.0, 0.0, 2.0)) -> FloatArray:
        """Shapes along one mode: ``mean + k sqrt(lambda_mode) modes[mode]`` for ``k`` in sigmas.

        Parameters
        ----------
        mode : int
            Mode index, ``0 <= mode < M``.
        sigmas : sequence of float, default (-2, 0, 2)
            Multiples of the mode's standard deviation.

        Returns
        -------
        ndarray, shape (len(sigmas), L, 2)
            One shape per multiple.

        """
        if not 0 <= mode < self.n_modes:
            raise ValueError(f"mode: expected 0 <= mode < {self.n_modes}, got {mode}")
        k = np.asarray(sigmas, dtype=np.float64).reshape(-1)
        sd = np.sqrt(self.variances[mode])
        return np.asarray(self.mean + (k * sd)[:, None, None] * self.modes[mode])

    def save(self, path: str | os.PathLike[str]) -> None:
        """Save the model as ``.npz`` (atomic: temp file in the same directory, then replace).

        Parameters
        ----------
        path : str or PathLike
            Destination file (conventionally ``*.npz``).

        """
        buf = io.BytesIO()
        np.savez(
            buf,
            format_version=np.int64(_FORMAT_VERSION),
            medialmark_version=np.str_(package_version()),
            mean=self.mean,
            modes=self.modes,
            variances=self.variances,
            n_shapes=np.int64(self.n_shapes),
            total_variance=np.float64(self.total_variance),
            scale=np.bool_(self.scale),
            tangent=np.bool_(self.tangent),
        )
        atomic_write(path, buf.getvalue())

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> ShapeModel:
        """Load a model written by :meth:`save`.

        Parameters
        ----------
        path : str or PathLike
            A ``.npz`` file.

        Returns
        -------
        ShapeModel
            The model.

        Raises
        ------
        ValueError
            If the file is not a medialmark shape model or has an unknown format version.

        """
        with np.load(path, allow_pickle=False) as data:
            try:
                version = int(data["format_version"])
                if version != _FORMAT_VERSION:
                    raise ValueError(f"{path}: unsupported shape-model format version {version}")
                mean = np.asarray(data["mean"], dtype=np.float64)
                modes = np.asarray(data["modes"], dtype=np.float64)
                variances = np.asarray(data["variances"], dtype=np.float64)
                model = cls(
                    mean=mean,
                    modes=modes,
                    variances=variances,
                    n_shapes=int(data["n_shapes"]),
                    total_variance=float(data["total_variance"]),
                    scale=bool(data["scale"]),
                    tangent=bool(data["tangent"]),
                )
            except KeyError as exc:
                raise ValueError(f"{path}: not a medialmark shape model ({exc})") from exc
        if mean.ndim != 2 or modes.shape[1:] != mean.shape or variances.shape != modes.shape[:1]:
            raise ValueError(f"{path}: inconsistent array shapes in shape model")
        return model


# --------------------------------------------------------------------------------------------
# Davies et al. (2002) measures
# --------------------------------------------------------------------------------------------


def compactness(model: ShapeModel, *, per_landmark: bool = False) -> tuple[FloatArray, FloatArray]:
    """Compactness ``C(M) = sum_{m <= M} lambda_m`` for ``M = 1..n_modes``.

    Parameters
    ----------
    model : ShapeModel
        A fitted model.
    per_landmark : bool, default False
        Divide by the number of landmarks ``L`` (``C`` grows with ``L``, so this makes models with
        different ``L`` comparable).

    Returns
    -------
    C : ndarray, shape (M,)
        Cumulative variance; ``C[k]`` uses ``k + 1`` modes.
    se : ndarray, shape (M,)
        Standard error ``sum_{m <= M} sqrt(2 / S) lambda_m`` (Davies et al. 2002).

    """
    c = np.cumsum(model.variances)
    se = np.sqrt(2.0 / model.n_shapes) * c
    if per_landmark:
        c = c / model.n_landmarks
        se = se / model.n_landmarks
    return np.asarray(c, dtype=np.float64), np.asarray(se, dtype=np.float64)


def _check_max_modes(max_modes: int | None, available: int) -> int:
    if max_modes is None:
        return available
    if max_modes < 1:
        raise ValueError(f"max_modes must be >= 1, got {max_modes}")
    return min(max_modes, available)


def generalization(
    points: npt.ArrayLike, max_modes: int | None = None, *, scale: bool = True
) -> tuple[FloatArray, FloatArray]:
    """Leave-one-out generalization ability ``G(M)`` (Davies et al. 2002).

    All shapes are Procrustes-aligned once (:func:`generalized_procrustes`); then for each shape
    ``i`` a PCA model is built from the other ``S - 1`` aligned shapes (alignment is *not* redone
    per fold, so every fold works in the same frame), the left-out aligned shape ``y`` is
    projected, ``b = P^T (y - mean_i)``, and reconstructed with the first ``M`` modes,
    ``y_M = mean_i + P_M b_M``. Its error is the mean point-to-point distance
    ``e_i(M) = (1/L) sum_j |y_j - y_M,j|`` in the aligned frame.

    Parameters
    ----------
    points : array_like, shape (S, L, 2)
        Corresponding landmark sets, ``S >= 3``.
    max_modes : int, optional
        Largest ``M`` (default: ``S - 2``, the most a model of ``S - 1`` shapes can have).
    scale : bool, default True
        Remove size in the alignment.

    Returns
    -------
    G : ndarray, shape (M_max,)
        ``G(M) = (1/S) sum_i e_i(M)``; ``G[k]`` uses ``k + 1`` modes.
    se : ndarray, shape (M_max,)
        ``std(e(M)) / sqrt(S - 1)`` with the population standard deviation (ddof = 0), i.e. the
        standard error of the mean.

    Notes
    -----
    A fold whose model has fewer than ``M`` non-zero modes reconstructs with all it has.
    Runtime ``O(S * (S * L * min(S, L) + M_max * L))``.

    """
    xs = _as_shapes(points)
    s_count = xs.shape[0]
    if s_count < 3:
        raise ValueError(f"points: generalization needs at least 3 shapes, got {s_count}")
    m_max = _check_max_modes(max_modes, s_count - 2)
    aligned, _, _ = generalized_procrustes(xs, scale=scale)
    with _one_blas_thread():
        return _loo_errors(aligned, m_max)


def _loo_errors(aligned: FloatArray, m_max: int) -> tuple[FloatArray, FloatArray]:
    """Run the leave-one-out loop of :func:`generalization` on aligned shapes."""
    s_count, n_lm, _ = aligned.shape
    flat = aligned.reshape(s_count, 2 * n_lm)
    errors = np.empty((s_count, m_max))
    keep = np.ones(s_count, dtype=bool)
    for i in range(s_count):
        keep[i] = False
        mean, modes, _, _ = _pca(flat[keep], m_max)
        keep[i] = True
        resid0 = flat[i] - mean
        b = modes @ resid0
        partial = np.cumsum(b[:, None] * modes, axis=0)  # (k, 2L): reconstruction offsets
        resid = resid0[None, :] - partial
        if partial.shape[0] < m_max:  # rank-deficient fold: pad with its best reconstruction
            last = resid[-1:] if partial.shape[0] else resid0[None, :]
            resid = np.vstack([resid, np.repeat(last, m_max - partial.shape[0], axis=0)])
        r = resid.reshape(m_max, n_lm, 2)
        errors[i] = np.sqrt(np.sum(r * r, axis=-1)).mean(axis=-1)
    g = errors.mean(axis=0)
    se = errors.std(axis=0) / np.sqrt(s_count - 1)
    return np.asarray(g, dtype=np.float64), np.asarray(se, dtype=np.float64)


def specificity(
    points: npt.ArrayLike,
    max_modes: int | None = None,
    n_samples: int = 1000,
    seed: int = 0,
    *,
    scale: bool = True,
) -> tuple[FloatArray, FloatArray]:
    """Specificity ``Sp(M)``: how close random model instances are to real shapes.

    A model is fitted to all shapes (:meth:`ShapeModel.fit`). For each ``M``, ``n_samples``
    instances ``y = mean + sum_{m <= M} b_m P_m`` with ``b_m ~ N(0, lambda_m)`` are drawn and each
    one's distance to the *nearest* aligned training shape is measured by the mean point-to-point
    distance ``(1/L) sum_j |y_j - x_j|`` in the aligned frame (Davies et al. 2002).

    The same standard-normal draws ``z`` (``numpy.random.default_rng(seed)``) are used for every
    ``M``, with ``b_m = z_m sqrt(lambda_m)`` (common random numbers: the curve is smooth in ``M``).

    Parameters
    ----------
    points : array_like, shape (S, L, 2)
        Corresponding landmark sets, ``S >= 2``.
    max_modes : int, optional
        Largest ``M`` (default: all modes of the fitted model).
    n_samples : int, default 1000
        Instances per ``M``.
    seed : int, default 0
        Seed of the random generator.
    scale : bool, default True
        Remove size in the alignment.

    Returns
    -------
    Sp : ndarray, shape (M_max,)
        Mean nearest-shape distance; ``Sp[k]`` uses ``k + 1`` modes.
    se : ndarray, shape (M_max,)
        ``std / sqrt(n_samples)`` (population standard deviation of the ``n_samples`` distances).

    Notes
    -----
    Runtime ``O(M_max * n_samples * S * L)``; the work is chunked to bound memory.

    """
    xs = _as_shapes(points)
    if n_samples < 1:
        raise ValueError(f"n_samples must be >= 1, got {n_samples}")
    if xs.shape[0] < 2:
        raise ValueError(f"points: specificity needs at least 2 shapes, got {xs.shape[0]}")
    aligned, _, _ = generalized_procrustes(xs, scale=scale)
    s_count, n_lm, _ = aligned.shape
    model = ShapeModel._from_aligned(aligned, n_modes=None, scale=scale, tangent=scale)
    m_max = _check_max_modes(max_modes, model.n_modes)
    rng = np.random.default_rng(seed)
    z = rng.standard_normal((n_samples, m_max))
    b = z * np.sqrt(model.variances[:m_max])
    modes = model.modes[:m_max].reshape(m_max, -1)
    train_x = np.ascontiguousarray(aligned[:, :, 0])
    train_y = np.ascontiguousarray(aligned[:, :, 1])
    chunk = max(1, 4_000_000 // (s_count * n_lm))
    sp = np.empty(m_max)
    se = np.empty(m_max)
    for m in range(m_max):
        inst = (model.mean.reshape(-1) + b[:, : m + 1] @ modes[: m + 1]).reshape(-1, n_lm, 2)
        best = np.empty(n_samples)
        for start in range(0, n_samples, chunk):
            part = inst[start : start + chunk]
            # (chunk, S, L) point distances, computed in place to limit temporaries
            dx = part[:, None, :, 0] - train_x[None]
            dy = part[:, None, :, 1] - train_y[None]
            dx *= dx
            dy *= dy
            dx += dy
            np.sqrt(dx, out=dx)
            best[start : start + chunk] = dx.sum(axis=-1).min(axis=1) / n_lm
        sp[m] = best.mean()
        se[m] = best.std() / np.sqrt(n_samples)
    return sp, se
