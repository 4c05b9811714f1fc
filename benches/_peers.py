"""Peer correspondence methods shared by the benchmarks (never imported by the package).

- :func:`even_arclength_knots`: both contours at n points of even arc length, the cyclic shift of
  least similarity-Procrustes residual (FFT), i -> i + shift.
- :func:`elastic_knots`: fdasrsf's square-root-velocity closed-curve registration (rotation and
  dynamic-programming reparametrisation) at ``t`` points per curve, seeded at the ``seeds`` best
  Procrustes shifts (fdasrsf's own seed search, ``full=True``, runs one DP per 4th start point).

Both return knots ``(fractions on A, fractions on B)`` of perimeter, for
``medialmark.evaluate_transfer.cyclic_map``.

- :func:`belongie`: the numpy/scipy shape-context pipeline a user would otherwise write (Belongie,
  Malik & Puzicha 2002): log-polar histograms (:func:`belongie_histograms`), chi-squared costs
  (:func:`chi2`) and ``scipy.optimize.linear_sum_assignment``; timed by compare_matching.py and,
  from masks, compare_groupwise.py.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from medialmark.contour import contour_parameter

FloatArray = npt.NDArray[np.float64]


def _cum(c: FloatArray) -> tuple[FloatArray, FloatArray]:
    seg = np.linalg.norm(np.roll(c, -1, axis=0) - c, axis=1)
    return seg, np.concatenate([[0.0], np.cumsum(seg)])


def arc_fraction(c: FloatArray, t: FloatArray) -> FloatArray:
    """Perimeter fraction of contour parameters ``t`` (``contour_parameter``'s ``k + u``)."""
    seg, cum = _cum(c)
    t = np.mod(np.asarray(t, np.float64), len(c))
    k = np.minimum(np.floor(t).astype(np.int64), len(c) - 1)
    return np.asarray(np.mod((cum[k] + (t - k) * seg[k]) / cum[-1], 1.0))


def point_at_fraction(c: FloatArray, f: FloatArray) -> FloatArray:
    """Points at perimeter fractions ``f`` of the closed polyline ``c`` (from vertex 0)."""
    seg, cum = _cum(c)
    s = np.mod(np.asarray(f, np.float64), 1.0) * cum[-1]
    k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(c) - 1)
    u = ((s - cum[k]) / np.maximum(seg[k], 1e-300))[:, None]
    return np.asarray((1.0 - u) * c[k] + u * c[(k + 1) % len(c)])


def resample_even(c: FloatArray, n: int) -> FloatArray:
    return point_at_fraction(c, np.arange(n) / n)


def fraction_of_points(c: FloatArray, p: FloatArray) -> FloatArray:
    return arc_fraction(c, contour_parameter(c, p))


def even_arclength_shift(ca: FloatArray, cb: FloatArray, n: int = 1000) -> float:
    """Cyclic shift s (in samples, fractional) of least similarity-Procrustes residual, i -> i + s."""
    za = resample_even(ca, n) @ np.array([1.0, 1j])
    zb = resample_even(cb, n) @ np.array([1.0, 1j])
    za, zb = za - za.mean(), zb - zb.mean()
    # residual(s) = |zb|^2 - |sum_i conj(za_i) zb_{i+s}|^2 / |za|^2: maximise the correlation
    corr = np.abs(np.fft.ifft(np.conj(np.fft.fft(za)) * np.fft.fft(zb)))
    s = int(np.argmax(corr))
    c0, cm, cp = corr[s], corr[(s - 1) % n], corr[(s + 1) % n]
    den = cm - 2.0 * c0 + cp
    off = 0.5 * (cm - cp) / den if den < 0 else 0.0
    return s + float(np.clip(off, -0.5, 0.5))


def even_arclength_knots(
    ca: FloatArray, cb: FloatArray, n: int = 1000
) -> tuple[FloatArray, FloatArray]:
    s = even_arclength_shift(ca, cb, n)
    ka = np.arange(n) / n
    return ka, np.mod(ka + s / n, 1.0)


def _closed_beta(c: FloatArray, t: int) -> tuple[FloatArray, FloatArray]:
    """(2, t) curve of t - 1 even-arc-length points plus the first again, centred; and the centre."""
    p = resample_even(c, t - 1)
    centre = p.mean(axis=0)
    beta = (p - centre).T
    return np.ascontiguousarray(np.hstack([beta, beta[:, :1]])), centre


def elastic_knots(
    ca: FloatArray, cb: FloatArray, t: int = 200, seeds: int = 2, full: bool = False
) -> tuple[FloatArray, FloatArray]:
    import fdasrsf.curve_functions as cf  # bench-only peer

    beta1, _ = _closed_beta(ca, t)
    beta2, centre2 = _closed_beta(cb, t)
    m = t - 1
    q1 = cf.curve_to_q(beta1)[0]
    if full:
        best, _, rot, _ = cf.find_rotation_and_seed_coord(beta1, beta2, closed=1)
    else:
        # Candidate seeds: cf.shift_f(f, tau)[k] = f[k - tau]; score(tau) = |sum_k conj(z1_k)
        # z2_{k - tau}| (rotation-optimal coordinate correlation), best ones >= 5 % apart.
        z1 = beta1[0, :m] + 1j * beta1[1, :m]
        z2 = beta2[0, :m] + 1j * beta2[1, :m]
        corr = np.abs(np.fft.ifft(np.conj(np.fft.fft(z1)) * np.fft.fft(z2)))  # index s = -tau
        taus: list[int] = []
        for s in np.argsort(-corr):
            tau = int(-s) % m
            if all(min((tau - u) % m, (u - tau) % m) >= 0.05 * m for u in taus):
                taus.append(tau)
            if len(taus) == seeds:
                break
        best_e = np.inf
        for tau in taus:
            b2n = cf.shift_f(beta2, tau)
            b2best, q2best, r, _ = cf.find_rotation_and_seed_coord(beta1, b2n, closed=0)
            e = float(np.arccos(np.clip(cf.innerprod_q2(q1, cf.project_curve(q2best)), -1, 1)))
            if e < best_e:
                best_e, best, rot = e, b2best, r
    pts = best.T @ rot + centre2  # R^T applied to each column, back in B's frame
    ka = np.arange(m) / m
    kb = fraction_of_points(cb, pts[:m])
    return ka, kb


def belongie_histograms(
    p: FloatArray, nr: int = 5, nt: int = 12, r_in: float = 0.125, r_out: float = 2.0
) -> FloatArray:
    """Log-polar shape-context histograms (n, nr * nt) of the points ``p`` (n, 2), normalised."""
    d = p[None, :, :] - p[:, None, :]
    r = np.hypot(d[..., 0], d[..., 1])
    r = r / r[np.triu_indices(len(p), 1)].mean()
    th = np.mod(np.arctan2(d[..., 1], d[..., 0]), 2 * np.pi)
    edges = np.geomspace(r_in, r_out, nr)
    rb = np.searchsorted(edges, r, side="right")  # 0..nr; nr = out of range
    tb = np.minimum((th / (2 * np.pi) * nt).astype(int), nt - 1)
    ok = (rb < nr) & ~np.eye(len(p), dtype=bool)
    rows = np.repeat(np.arange(len(p)), len(p)).reshape(len(p), len(p))
    h = np.zeros((len(p), nr * nt))
    np.add.at(h, (rows[ok], (rb * nt + tb)[ok]), 1.0)
    return np.asarray(h / np.maximum(h.sum(axis=1, keepdims=True), 1e-12))


def chi2(ha: FloatArray, hb: FloatArray) -> FloatArray:
    """Chi-squared cost matrix between two sets of histograms."""
    num = (ha[:, None, :] - hb[None, :, :]) ** 2
    den = ha[:, None, :] + hb[None, :, :]
    return np.asarray(
        0.5 * np.sum(np.where(den > 0, num / np.where(den > 0, den, 1.0), 0.0), axis=2)
    )


def belongie_assignment(ha: FloatArray, hb: FloatArray) -> float:
    """Optimal one-to-one matching cost between two sets of histograms."""
    from scipy.optimize import linear_sum_assignment  # bench-only peer

    c = chi2(ha, hb)
    r, k = linear_sum_assignment(c)
    return float(c[r, k].sum())


def belongie(a: FloatArray, b: FloatArray) -> float:
    """Shape-context matching cost of the point sets ``a`` and ``b``."""
    return belongie_assignment(belongie_histograms(a), belongie_histograms(b))
