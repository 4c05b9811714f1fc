"""Tests of medialmark.model: Procrustes, the point distribution model, Davies et al. measures."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import medialmark.model as model

Array = npt.NDArray[np.float64]

L = 24
SD1, SD2 = 0.04, 0.02  # mode standard deviations relative to the unit-size mean: variances 4 : 1


def rot(a: float) -> Array:
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


def base_shape(n: int = L) -> Array:
    """An asymmetric closed shape, centred, unit centroid size."""
    t = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    r = 1.0 + 0.3 * np.cos(2 * t) + 0.15 * np.sin(3 * t) + 0.1 * np.cos(t)
    x = np.c_[1.4 * r * np.cos(t), r * np.sin(t)]
    x -= x.mean(axis=0)
    return np.asarray(x / np.sqrt(np.sum(x * x)), dtype=np.float64)


def known_modes(mean: Array, seed: int = 3) -> Array:
    """Two orthonormal (L, 2) modes orthogonal to translations, rotation and scale of ``mean``."""
    rng = np.random.default_rng(seed)
    n = mean.shape[0]
    basis = [
        np.tile([1.0, 0.0], n),
        np.tile([0.0, 1.0], n),
        mean.reshape(-1),
        (mean @ rot(np.pi / 2).T).reshape(-1),
    ]
    modes: list[Array] = []
    t = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    for v in (np.c_[np.cos(2 * t), -np.sin(t)], np.c_[np.sin(4 * t), np.cos(3 * t)]):
        w = v.reshape(-1) + 0.1 * rng.standard_normal(2 * n)
        for b in basis + modes:
            bn = b / np.linalg.norm(b)
            w = w - (w @ bn) * bn
        modes.append(w / np.linalg.norm(w))
    return np.asarray(modes).reshape(2, n, 2)


def random_similarity(points: Array, rng: np.random.Generator) -> Array:
    out = np.empty_like(points)
    for i, p in enumerate(points):
        s = rng.uniform(0.3, 5.0)
        out[i] = s * p @ rot(rng.uniform(-np.pi, np.pi)).T + rng.uniform(-50, 50, size=2)
    return out


def synthetic(
    n_shapes: int = 300, noise: float = 1e-4, seed: int = 0
) -> tuple[Array, Array, Array, Array]:
    """Shapes mean + b1 e1 + b2 e2 + noise, each under a random similarity.

    The weights are made exactly zero-mean, uncorrelated, with sample variances SD1^2, SD2^2, so
    that the recovered variances differ only by alignment effects and noise.
    Returns (posed points, clean aligned-frame shapes, mean, modes).
    """
    rng = np.random.default_rng(seed)
    mean = base_shape()
    modes = known_modes(mean)
    b = rng.standard_normal((n_shapes, 2))
    b -= b.mean(axis=0)
    q, _ = np.linalg.qr(b)  # orthonormal, zero-mean columns
    b = q * np.sqrt(n_shapes - 1) * np.array([SD1, SD2])
    clean = mean + np.einsum("sm,mlk->slk", b, modes)
    noisy = clean + noise * rng.standard_normal(clean.shape)
    return random_similarity(noisy, rng), clean, mean, modes


# ------------------------------------------------------------------------------------------
# Procrustes
# ------------------------------------------------------------------------------------------


def test_procrustes_removes_random_similarity_exactly() -> None:
    rng = np.random.default_rng(1)
    shape = base_shape() + 0.05 * rng.standard_normal((L, 2))
    points = random_similarity(np.repeat(shape[None], 12, axis=0), rng)
    aligned, mean, tr = model.generalized_procrustes(points)
    assert np.abs(aligned - aligned[0]).max() < 1e-9
    assert np.abs(aligned - mean).max() < 1e-9
    assert np.abs(mean.mean(axis=0)).max() < 1e-12
    assert np.sqrt(np.sum(mean * mean)) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(tr.apply(points), aligned, atol=1e-12)
    np.testing.assert_allclose(tr.invert(aligned), points, atol=1e-9)
    np.testing.assert_allclose(np.linalg.det(tr.rotation), 1.0, atol=1e-12)


def test_procrustes_mean_has_orientation_of_first_shape() -> None:
    rng = np.random.default_rng(2)
    shape = base_shape()
    points = random_similarity(np.repeat(shape[None], 5, axis=0), rng)
    _, mean, _ = model.generalized_procrustes(points)
    first = points[0] - points[0].mean(axis=0)
    first /= np.sqrt(np.sum(first * first))
    np.testing.assert_allclose(mean, first, atol=1e-12)


def test_procrustes_never_reflects() -> None:
    shape = base_shape()
    mirror = shape * np.array([-1.0, 1.0])
    # A rotated copy aligns perfectly; the mirror image cannot (the shape is not symmetric).
    aligned, _ = model.align_similarity(3.0 * shape @ rot(1.0).T + 7.0, shape)
    assert np.abs(aligned - shape).max() < 1e-12
    moved, tr = model.align_similarity(mirror, shape)
    assert float(np.linalg.det(tr.rotation[0])) == pytest.approx(1.0)
    assert model.mean_point_distance(moved, shape) > 0.02
    # and a reflection (det -1) would have matched the mirror exactly
    assert model.mean_point_distance(mirror * np.array([-1.0, 1.0]), shape) < 1e-15
    aligned2, _, tr2 = model.generalized_procrustes(np.stack([shape, mirror]))
    np.testing.assert_allclose(np.linalg.det(tr2.rotation), 1.0, atol=1e-12)
    assert model.mean_point_distance(aligned2[0], aligned2[1]) > 0.02


def test_procrustes_without_scale_keeps_size() -> None:
    rng = np.random.default_rng(4)
    shape = base_shape()
    sizes = np.array([1.0, 2.0, 3.5])
    points = np.stack([s * shape @ rot(a).T + 5.0 for s, a in zip(sizes, (0.1, 2.0, -1.0))])
    aligned, mean, tr = model.generalized_procrustes(points, scale=False)
    np.testing.assert_allclose(np.sqrt(np.sum(aligned**2, axis=(1, 2))), sizes, rtol=1e-12)
    np.testing.assert_allclose(tr.scale, 1.0)
    np.testing.assert_allclose(np.sqrt(np.sum(mean**2)), sizes.mean(), rtol=1e-12)
    del rng


def test_procrustes_tangent_projection_is_default() -> None:
    points, _, _, _ = synthetic(40, seed=5)
    aligned, mean, tr = model.generalized_procrustes(points)
    np.testing.assert_allclose(np.einsum("sij,ij->s", aligned, mean), 1.0, atol=1e-12)
    np.testing.assert_allclose(aligned.mean(axis=0), mean, atol=1e-9)
    np.testing.assert_allclose(tr.apply(points), aligned, atol=1e-12)
    full, mean_f, tr_f = model.generalized_procrustes(points, tangent=False)
    np.testing.assert_allclose(mean_f, mean, atol=1e-4)  # different estimators, 2nd order
    cos_rho = np.einsum("sij,ij->s", full, mean_f) / np.sqrt(np.sum(full**2, axis=(1, 2)))
    # the full Procrustes fit has |x| = cos(rho); the tangent projection has |x| = 1 / cos(rho)
    np.testing.assert_allclose(np.sqrt(np.sum(full**2, axis=(1, 2))), cos_rho, atol=1e-9)
    assert np.all(np.sqrt(np.sum(aligned**2, axis=(1, 2))) >= 1.0 - 1e-12)
    np.testing.assert_allclose(tr_f.apply(points), full, atol=1e-12)
    with pytest.raises(ValueError, match="tangent"):
        model.generalized_procrustes(points, scale=False, tangent=True)


@settings(max_examples=25, deadline=None)
@given(
    angle=st.floats(-math.pi, math.pi),
    scale=st.floats(0.01, 100.0),
    shift=st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3)),
)
def test_procrustes_distances_invariant_under_common_similarity(
    angle: float, scale: float, shift: tuple[float, float]
) -> None:
    points, _, _, _ = synthetic(8, noise=1e-3, seed=6)
    moved = scale * points @ rot(angle).T + np.asarray(shift)
    a1, _, _ = model.generalized_procrustes(points)
    a2, _, _ = model.generalized_procrustes(moved)
    d1 = model.mean_point_distance(a1[:, None], a1[None, :])
    d2 = model.mean_point_distance(a2[:, None], a2[None, :])
    np.testing.assert_allclose(d1, d2, atol=1e-9)


@pytest.mark.parametrize(
    ("bad", "msg"),
    [
        (np.zeros((3, 4, 3)), "shape"),
        (np.full((2, 4, 2), np.nan), "finite"),
        (np.zeros((2, 4, 2)), "zero centroid size"),
    ],
)
def test_procrustes_rejects_bad_input(bad: Array, msg: str) -> None:
    with pytest.raises(ValueError, match=msg):
        model.generalized_procrustes(bad)


# ------------------------------------------------------------------------------------------
# ShapeModel
# ------------------------------------------------------------------------------------------


def test_fit_recovers_known_modes_and_variances() -> None:
    points, _, mean, modes = synthetic()
    m = model.ShapeModel.fit(points)
    assert m.n_shapes == 300
    assert m.n_landmarks == L
    assert m.n_modes <= 299
    assert np.all(np.diff(m.variances) <= 0.0)
    np.testing.assert_allclose(m.variances[:2], [SD1**2, SD2**2], rtol=0.02)
    assert m.variances[2] < 1e-3 * m.variances[1]
    assert m.explained_variance_ratio[:2].sum() > 0.99
    np.testing.assert_allclose(np.sum(m.modes**2, axis=(1, 2)), 1.0, atol=1e-12)
    # the model frame has the mean's orientation fixed by the first shape: compare up to rotation
    aligned_mean, tr = model.align_similarity(mean, m.mean, scale=False)
    assert model.mean_point_distance(aligned_mean, m.mean) < 2e-3
    r = tr.rotation[0]
    for k in range(2):
        cos = float(np.sum((modes[k] @ r.T) * m.modes[k]))
        assert abs(cos) > 0.99


def test_fit_limits_modes() -> None:
    points, _, _, _ = synthetic(10)
    assert model.ShapeModel.fit(points).n_modes == 9
    assert model.ShapeModel.fit(points, n_modes=3).n_modes == 3
    with pytest.raises(ValueError, match="at least 2 shapes"):
        model.ShapeModel.fit(points[:1])


def test_project_reconstruct_round_trip() -> None:
    points, _, _, _ = synthetic(60, seed=7)
    m = model.ShapeModel.fit(points)
    b_all = m.project(points)
    assert b_all.shape == (60, m.n_modes)
    # all modes kept: the training shapes are reconstructed exactly (in the model frame)
    np.testing.assert_allclose(m.reconstruct(b_all), m.align(points), atol=1e-10)
    np.testing.assert_allclose(b_all.mean(axis=0), 0.0, atol=1e-10)
    # a shape in the model span, posed arbitrarily, projects back onto its weights
    b = np.zeros(m.n_modes)
    b[:2] = [1.5 * SD1, -0.7 * SD2]
    x = m.reconstruct(b)
    posed = 4.0 * x @ rot(2.5).T + np.array([10.0, -3.0])
    np.testing.assert_allclose(m.project(posed), b, atol=1e-12)
    np.testing.assert_allclose(m.reconstruct(m.project(posed)), x, atol=1e-12)
    np.testing.assert_allclose(m.reconstruct(b[:2]), x, atol=1e-15)
    with pytest.raises(ValueError, match="landmarks"):
        m.project(points[0, :5])


def test_instance_and_mode_shapes() -> None:
    points, _, _, _ = synthetic(30, seed=8)
    m = model.ShapeModel.fit(points)
    b = np.array([SD1, 0.0])
    inst = m.instance(b, scale=2.0, angle=0.5, translation=(3.0, 4.0))
    np.testing.assert_allclose(inst, 2.0 * m.reconstruct(b) @ rot(0.5).T + [3.0, 4.0])
    shapes = m.mode_shapes(0, sigmas=(-2.0, 0.0, 2.0))
    assert shapes.shape == (3, L, 2)
    np.testing.assert_allclose(shapes[1], m.mean)
    sd = math.sqrt(m.variances[0])
    np.testing.assert_allclose(shapes[2] - shapes[1], 2.0 * sd * m.modes[0], atol=1e-15)
    with pytest.raises(ValueError, match="mode"):
        m.mode_shapes(m.n_modes)


def test_save_load_round_trip(tmp_path: Path) -> None:
    points, _, _, _ = synthetic(20, seed=9)
    m = model.ShapeModel.fit(points, n_modes=5)
    path = tmp_path / "model.npz"
    m.save(path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model.npz"]
    back = model.ShapeModel.load(path)
    np.testing.assert_array_equal(back.mean, m.mean)
    np.testing.assert_array_equal(back.modes, m.modes)
    np.testing.assert_array_equal(back.variances, m.variances)
    assert back.n_shapes == m.n_shapes
    assert back.total_variance == m.total_variance
    assert (back.scale, back.tangent) == (m.scale, m.tangent)
    with np.load(path) as data:
        assert str(data["medialmark_version"])
    np.savez(tmp_path / "other.npz", a=np.zeros(3))
    with pytest.raises(ValueError, match="not a medialmark shape model"):
        model.ShapeModel.load(tmp_path / "other.npz")


# ------------------------------------------------------------------------------------------
# measures
# ------------------------------------------------------------------------------------------


def test_compactness() -> None:
    points, _, _, _ = synthetic(50, seed=10)
    m = model.ShapeModel.fit(points)
    c, se = model.compactness(m)
    assert c.shape == se.shape == (m.n_modes,)
    assert np.all(np.diff(c) >= 0.0)
    assert np.all(np.diff(c[:10]) > 0.0)
    np.testing.assert_allclose(c, np.cumsum(m.variances))
    np.testing.assert_allclose(se, math.sqrt(2.0 / 50) * np.cumsum(m.variances))
    c_l, se_l = model.compactness(m, per_landmark=True)
    np.testing.assert_allclose(c_l * L, c)
    np.testing.assert_allclose(se_l * L, se)


def test_generalization_decreases_on_synthetic_data() -> None:
    points, _, _, _ = synthetic(40, noise=1e-3, seed=11)
    g, se = model.generalization(points, max_modes=10)
    assert g.shape == se.shape == (10,)
    assert np.all(se > 0.0)
    assert g[0] > 2.0 * g[1]  # the second real mode helps a lot
    # after the two real modes only the noise is left: mean |N(0, s^2 I_2)| = s sqrt(pi / 2)
    assert g[1] < 1.2e-3 * math.sqrt(math.pi / 2)
    assert np.all(np.diff(g) <= 1e-12)


def test_specificity_properties() -> None:
    points, _, _, _ = synthetic(40, noise=1e-3, seed=12)
    sp, se = model.specificity(points, max_modes=6, n_samples=200, seed=3)
    assert sp.shape == se.shape == (6,)
    assert np.all(sp > 0.0)
    assert np.all(se > 0.0)
    sp2, _ = model.specificity(points, max_modes=6, n_samples=200, seed=3)
    np.testing.assert_array_equal(sp, sp2)
    sp3, _ = model.specificity(points, max_modes=6, n_samples=200, seed=4)
    assert not np.array_equal(sp, sp3)


def _slow_pca(flat: Array) -> tuple[Array, Array, Array]:
    """Mean, eigenvalues (descending) and eigenvectors (columns) from the covariance matrix."""
    mu = flat.mean(axis=0)
    cov = np.cov(flat, rowvar=False)
    w, v = np.linalg.eigh(cov)
    order = np.argsort(w)[::-1]
    return mu, w[order], v[:, order]


def _slow_dist(a: Array, b: Array) -> float:
    n = len(a) // 2
    return sum(math.hypot(a[2 * j] - b[2 * j], a[2 * j + 1] - b[2 * j + 1]) for j in range(n)) / n


def test_generalization_matches_slow_reference() -> None:
    rng = np.random.default_rng(13)
    points = base_shape(5) + 0.1 * rng.standard_normal((7, 5, 2))
    max_modes = 4
    g, se = model.generalization(points, max_modes=max_modes)
    aligned, _, _ = model.generalized_procrustes(points)
    flat = aligned.reshape(7, -1)
    errs = np.zeros((7, max_modes))
    for i in range(7):
        mu, _, vecs = _slow_pca(np.delete(flat, i, axis=0))
        for m in range(1, max_modes + 1):
            p = vecs[:, :m]
            rec = mu + p @ (p.T @ (flat[i] - mu))
            errs[i, m - 1] = _slow_dist(flat[i], rec)
    ref_g = errs.mean(axis=0)
    ref_se = np.array(
        [
            math.sqrt(sum((e - mg) ** 2 for e in errs[:, k]) / 7) / math.sqrt(6)
            for k, mg in enumerate(ref_g)
        ]
    )
    np.testing.assert_allclose(g, ref_g, rtol=1e-9, atol=1e-13)
    np.testing.assert_allclose(se, ref_se, rtol=1e-9, atol=1e-13)


def test_specificity_matches_slow_reference() -> None:
    rng = np.random.default_rng(14)
    points = base_shape(5) + 0.1 * rng.standard_normal((6, 5, 2))
    max_modes, n_samples, seed = 3, 50, 21
    sp, se = model.specificity(points, max_modes=max_modes, n_samples=n_samples, seed=seed)
    aligned, _, _ = model.generalized_procrustes(points)
    flat = aligned.reshape(6, -1)
    mu, lam, vecs = _slow_pca(flat)
    for k in range(vecs.shape[1]):  # the documented sign convention: largest entry positive
        if vecs[np.argmax(np.abs(vecs[:, k])), k] < 0:
            vecs[:, k] *= -1.0
    z = np.random.default_rng(seed).standard_normal((n_samples, max_modes))
    for m in range(1, max_modes + 1):
        dists = []
        for n in range(n_samples):
            y = mu + sum(z[n, k] * math.sqrt(lam[k]) * vecs[:, k] for k in range(m))
            dists.append(min(_slow_dist(y, flat[s]) for s in range(6)))
        d = np.asarray(dists)
        assert sp[m - 1] == pytest.approx(d.mean(), rel=1e-9)
        assert se[m - 1] == pytest.approx(d.std() / math.sqrt(n_samples), rel=1e-7)


def test_measures_reject_too_few_shapes() -> None:
    points, _, _, _ = synthetic(2)
    with pytest.raises(ValueError, match="at least 3"):
        model.generalization(points)
    with pytest.raises(ValueError, match="n_samples"):
        model.specificity(points, n_samples=0)
