"""The Davies et al. (2002) model-quality measures: compactness, generalization, specificity.

Each is a function of the number of modes ``M`` and comes with its standard error; distances are
the mean point-to-point distance in the aligned frame (see :mod:`medialmark.model`).
"""

from __future__ import annotations

import contextlib

import numpy as np
import numpy.typing as npt
from threadpoolctl import threadpool_limits

from medialmark.model.pca import ShapeModel, _pca
from medialmark.model.procrustes import FloatArray, _as_shapes, generalized_procrustes

__all__ = ["compactness", "generalization", "specificity"]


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
    if isinstance(seed, (int, np.integer)) and seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed}")
    aligned, _, _ = generalized_procrustes(xs, scale=scale)
    s_count, n_lm, _ = aligned.shape
    model = ShapeModel._from_aligned(aligned, n_modes=None, scale=scale, tangent=scale)
    if model.n_modes == 0:
        raise ValueError(
            f"points: the {s_count} shapes have no variation once aligned (identical up to "
            "translation, rotation and scale): the model has no modes to sample, so "
            "specificity is undefined"
        )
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
