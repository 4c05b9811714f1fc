"""Exactly ``n_landmarks`` landmarks: make up the difference left by the choice of gamma.

Groupwise landmarking takes the reference's gamma-samples as the landmarks (as the paper does),
so the count L is a step function of gamma: :func:`medialmark.landmark` picks the gamma whose
median gamma-sample count is closest to the requested N, and the reference chosen afterwards
may have a few samples more or fewer. The difference (usually a few landmarks) is made up here,
the same way on every shape, so the correspondence is kept:

1. **Too many** (L > N): remove, one at a time, the reference landmark that carries the least
   shape, the one whose triangle with its two neighbours has the smallest area (Visvalingam &
   Whyatt's effective area), and the same landmark on every shape.
2. **Too few** (L < N): insert, one at a time, into the reference's gap (between consecutive
   landmarks) where the contour strays farthest from the chord joining them (the
   Douglas-Peucker criterion; ties by the longer arc), at that farthest contour point. Every
   other shape gets its new landmark at the same fraction of arc length between its own two
   corresponding landmarks, walking the contour the way that shape's landmarks run.

Both are O((|L - N| + 1) · (L + contour points)) per shape. A new landmark is marked unmatched
(``matched`` False): it comes from interpolation along the contour, not from a match.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .contour import contour_parameter, point_at

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]


def fit_count(
    points: FloatArray,
    matched: BoolArray,
    contours: list[FloatArray],
    reference: int,
    n: int,
) -> tuple[FloatArray, BoolArray]:
    """Return ``(points, matched)`` with exactly ``n`` landmarks per shape (see the module doc).

    ``points`` is (S, L, 2), ``matched`` (S, L), ``contours[s]`` the (M_s, 2) closed contour of
    shape ``s`` on which its landmarks lie; ``reference`` the shape whose landmarks are its
    samples. ``n`` must be at least 3.
    """
    pts = np.array(points, dtype=np.float64)
    ok = np.array(matched, dtype=bool)
    while pts.shape[1] > n:
        drop = _least_area(pts[reference])
        pts = np.delete(pts, drop, axis=1)
        ok = np.delete(ok, drop, axis=1)
    if pts.shape[1] < n:
        params = [contour_parameter(c, p) for c, p in zip(contours, pts)]
        while pts.shape[1] < n:
            gap, t_new = _widest_gap(contours[reference], params[reference])
            frac = _fraction(contours[reference], params[reference], gap, t_new)
            new = np.empty((len(pts), 2))
            for s, (c, t) in enumerate(zip(contours, params)):
                t_s = t_new if s == reference else _at_fraction(c, t, gap, frac)
                new[s] = point_at(c, t_s)[0]
                params[s] = np.insert(t, gap + 1, t_s)
            pts = np.insert(pts, gap + 1, new, axis=1)
            ok = np.insert(ok, gap + 1, False, axis=1)
    return pts, ok


def _least_area(ring: FloatArray) -> int:
    """Index of the point whose triangle with its cyclic neighbours has the smallest area."""
    prev, nxt = np.roll(ring, 1, axis=0), np.roll(ring, -1, axis=0)
    u, v = prev - ring, nxt - ring
    area = 0.5 * np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
    return int(np.argmin(area))  # ties: the first


def _cumulative(contour: FloatArray) -> FloatArray:
    """Arc length at each vertex, with the closing edge: (M + 1,) from 0 to the perimeter."""
    closed = np.vstack([contour, contour[:1]])
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(closed, axis=0), axis=1))])


def _arclength(contour: FloatArray, t: FloatArray | float) -> FloatArray:
    """Arc length from vertex 0 of the contour parameter(s) ``t`` (``k + u`` along edge k)."""
    cum = _cumulative(contour)
    m = len(contour)
    tt = np.mod(np.asarray(t, dtype=np.float64), m)
    k = np.minimum(np.floor(tt).astype(np.int64), m - 1)
    return np.asarray(cum[k] + (tt - k) * (cum[k + 1] - cum[k]), dtype=np.float64)


def _parameter(contour: FloatArray, s: float) -> float:
    """Return the contour parameter at arc length ``s`` (the inverse of :func:`_arclength`)."""
    cum = _cumulative(contour)
    s = float(np.mod(s, cum[-1]))
    k = int(np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(contour) - 1))
    edge = cum[k + 1] - cum[k]
    return k + (0.0 if edge <= 0 else (s - cum[k]) / edge)


def _direction(contour: FloatArray, t: FloatArray) -> float:
    """+1 when the landmarks run forward along the contour (mostly), -1 when backward."""
    m = len(contour)
    step = np.mod(np.diff(np.append(t, t[0])) + 0.5 * m, m) - 0.5 * m
    return 1.0 if float(np.sum(step)) >= 0 else -1.0


def _span(contour: FloatArray, t: FloatArray, gap: int) -> tuple[float, float, float]:
    """Start (arc length), signed length and direction of the arc from landmark gap to gap+1."""
    per = _cumulative(contour)[-1]
    sign = _direction(contour, t)
    a = float(_arclength(contour, t[gap]))
    b = float(_arclength(contour, t[(gap + 1) % len(t)]))
    length = float(np.mod(sign * (b - a), per))
    return a, length, sign


def _widest_gap(contour: FloatArray, t: FloatArray) -> tuple[int, float]:
    """Return the reference gap to fill and the contour parameter of its new landmark."""
    m = len(contour)
    pts = point_at(contour, t)
    best: tuple[float, float, int, float] | None = None
    for g in range(len(t)):
        a, length, sign = _span(contour, t, g)
        if length <= 0:
            continue
        # The contour vertices strictly inside the arc, and the arc's midpoint as a fallback.
        s0 = float(_arclength(contour, t[g]))
        svert = _cumulative(contour)[:m]
        along = np.mod(sign * (svert - s0), _cumulative(contour)[-1])
        inside = np.flatnonzero((along > 0) & (along < length))
        p, q = pts[g], pts[(g + 1) % len(t)]
        chord = q - p
        norm = float(np.hypot(*chord))
        if len(inside):
            rel = contour[inside] - p
            if norm > 0:
                dev = np.abs(rel[:, 0] * chord[1] - rel[:, 1] * chord[0]) / norm
            else:
                dev = np.hypot(rel[:, 0], rel[:, 1])
            k = int(np.argmax(dev))
            score, t_new = float(dev[k]), float(inside[k])
        else:
            score, t_new = 0.0, _parameter(contour, a + sign * 0.5 * length)
        key = (score, length, -g, t_new)
        if best is None or key[:3] > best[:3]:
            best = key
    if best is None:
        raise ValueError("the reference's landmarks do not span its contour")
    return -best[2], best[3]


def _fraction(contour: FloatArray, t: FloatArray, gap: int, t_new: float) -> float:
    """Fraction of the gap's arc length at which ``t_new`` lies on the reference."""
    a, length, sign = _span(contour, t, gap)
    per = _cumulative(contour)[-1]
    return float(np.mod(sign * (float(_arclength(contour, t_new)) - a), per) / length)


def _at_fraction(contour: FloatArray, t: FloatArray, gap: int, frac: float) -> float:
    """Return the contour parameter ``frac`` of the way along this shape's arc of the gap."""
    a, length, sign = _span(contour, t, gap)
    return _parameter(contour, a + sign * frac * length)
