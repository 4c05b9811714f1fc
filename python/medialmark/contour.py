"""Geometry of closed outlines shared by modelling and evaluation.

:func:`contour_parameter` places points on a closed polyline by a continuous parameter and
:func:`point_at` is its inverse; sliding
semilandmarks (:mod:`medialmark.semilandmarks`), the quality flags (:mod:`medialmark.quality`) and
the landmark-transfer evaluation (:mod:`medialmark.evaluate_transfer`) all use it.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

__all__ = ["contour_parameter", "point_at"]

FloatArray = npt.NDArray[np.float64]


def contour_parameter(contour: npt.ArrayLike, points: npt.ArrayLike) -> FloatArray:
    """Continuous contour parameter of the nearest contour point to each of ``points``.

    Parameters
    ----------
    contour
        (N, 2) closed polyline (first point not repeated).
    points
        (q, 2) query points.

    Returns
    -------
    (q,) parameters ``t`` in ``[0, N)``: ``t = k + u`` is the point ``u`` of the way along the edge
    from vertex ``k`` to vertex ``k + 1`` (cyclically) that is nearest to the query.
    """
    c = np.asarray(contour, dtype=np.float64)
    p = np.atleast_2d(np.asarray(points, dtype=np.float64))
    n = len(c)
    # Every (query, edge) pair, in matrix products rather than (q, N, 2) temporaries (4x faster
    # at L = 26, N = 1024). Coordinates are centred on the contour first so that the expanded
    # squared distances below do not lose precision far from the origin.
    origin = c.mean(axis=0)
    c = c - origin
    p = p - origin
    d = np.roll(c, -1, axis=0) - c  # (N, 2) edge vectors
    dd = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)
    rel_d = p @ d.T - np.einsum("ij,ij->i", c, d)  # (q, N): (p - c_k) . d_k
    u = np.clip(rel_d / dd, 0.0, 1.0)
    # |p - c_k - u d_k|^2 = |p - c_k|^2 - 2 u (p - c_k) . d_k + u^2 |d_k|^2
    rel2 = np.einsum("ij,ij->i", p, p)[:, None] - 2.0 * (p @ c.T) + np.einsum("ij,ij->i", c, c)
    dist = rel2 - 2.0 * u * rel_d + u * u * dd
    k = np.argmin(dist, axis=1)
    t = k + u[np.arange(len(p)), k]
    return np.asarray(np.mod(t, n), dtype=np.float64)


def point_at(contour: npt.ArrayLike, t: npt.ArrayLike) -> FloatArray:
    """Return the points of a closed polyline at continuous contour parameters ``t``.

    The inverse of :func:`contour_parameter`: ``t = k + u`` is the point ``u`` of the way along
    the edge from vertex ``k`` to vertex ``k + 1`` (cyclically; ``t`` is taken modulo N).
    Returns (q, 2) for (q,) parameters.
    """
    c = np.asarray(contour, dtype=np.float64)
    n = len(c)
    tt = np.mod(np.atleast_1d(np.asarray(t, dtype=np.float64)), n)
    k = np.floor(tt).astype(np.int64) % n
    u = (tt - np.floor(tt))[:, None]
    return np.asarray((1.0 - u) * c[k] + u * c[(k + 1) % n], dtype=np.float64)
