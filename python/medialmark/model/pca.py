"""The point distribution model itself: PCA of the aligned shapes, :class:`ShapeModel`."""

from __future__ import annotations

import io
import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from medialmark.io import atomic_write, package_version
from medialmark.model.procrustes import (
    FloatArray,
    _align_to,
    _as_shapes,
    _centroid_size,
    generalized_procrustes,
)

__all__ = ["ShapeModel"]

_FORMAT_VERSION = 1
_RANK_RTOL = 1e-10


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
        TypeError
            For an array that does not hold real numbers (complex, bool, strings).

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
