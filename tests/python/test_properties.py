"""Property tests (hypothesis) on random star-shaped polygons r(theta) = R (1 + Fourier terms).

The laws, as measured on such shapes:

- Building a shape, gamma-sampling and matching raise nothing but medialmark's documented
  errors (``MedialmarkError`` subclasses, ``ValueError``).
- Every contour point is within ``gamma * lfs[q]`` of some gamma-sample ``q`` (brute force).
- A new start point (``np.roll``) changes nothing: the contour starts at a canonical point.
- Scale and translation keep the correspondence only up to the gamma-sample spacing, not
  exactly: on near-circular shapes (near-constant LFS) the minimum cover of the gamma-sampling has
  near-tied phases, and a 1e-13 change of the LFS picks another phase; the correspondence then
  moves by up to ~1.4 sample gaps (measured; the tolerance below is 2 gaps).
- Rotation (``rotation_invariant=True``) does not keep the correspondence on nearly 2-fold
  symmetric shapes (two medial-axis endings, ellipse-like): the matcher may pick the
  correspondence turned by the near-symmetry (landmarks moved by ~1/3 of the perimeter), which
  costs about the same; even away from two endings, landmarks can move by ~3 sample gaps.
  What holds is that the mean cost per pair changes little (<= 0.04 measured).
- Two runs give bit-identical results.

These laws are checked with ``pose="fixed"`` (the shapes as given): a circle has no defined pose,
so the default's estimated rotation is arbitrary there. Invariance of the default to rotation,
scale, translation and start point on real shapes is tested in ``test_pose.py``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import medialmark as mm  # noqa: E402
from medialmark.evaluate_transfer import transfer_landmarks  # noqa: E402

SETTINGS = settings(max_examples=30, deadline=None, derandomize=True)
DOCUMENTED = (mm.MedialmarkError, ValueError)


@st.composite
def star_polygons(draw: st.DrawFn, max_amplitude: float = 0.6) -> np.ndarray:
    """A star-shaped polygon: r(t) = R (1 + sum_k a_k cos(k t) + b_k sin(k t)), k = 2..K+1."""
    k = draw(st.integers(1, 4))
    coef = np.array(
        draw(st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1)), min_size=k, max_size=k)),
        dtype=np.float64,
    )
    total = float(np.abs(coef).sum())
    amp = draw(st.floats(0.02, max_amplitude))
    if total <= 1e-3:
        coef[:] = 0.0  # a circle
    else:
        coef *= amp / total  # sum of |terms| <= amp < 1: r > 0, star-shaped
    n = draw(st.integers(40, 400))
    radius = draw(st.sampled_from([1.0, 50.0, 1000.0]))
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = np.ones_like(t)
    for j, (a, b) in enumerate(coef, start=2):
        r += a * np.cos(j * t) + b * np.sin(j * t)
    return np.stack([radius * r * np.cos(t), radius * r * np.sin(t)], axis=1)


def max_gap(s: mm.Shape, gamma: float = 1 / 3) -> float:
    """Largest arc length between consecutive gamma-samples."""
    g = s.gamma_samples(gamma)
    n = len(s)
    return float(np.max(np.diff(np.r_[g, g[0] + n])) * s.perimeter / n)


@SETTINGS
@given(
    star_polygons(max_amplitude=0.95),
    star_polygons(max_amplitude=0.95),
    st.floats(0.01, 0.99),
    st.sampled_from(["medial", "shape_context", "arclength"]),
    st.booleans(),
)
def test_only_documented_errors(
    pa: np.ndarray, pb: np.ndarray, gamma: float, method: str, rot: bool
) -> None:
    try:
        a, b = mm.Shape.from_points(pa), mm.Shape.from_points(pb)
        a.gamma_samples(gamma)
        m = mm.match(a, b, gamma=gamma, method=method, rotation_invariant=rot)
    except DOCUMENTED as exc:
        failure: Exception | None = exc
    else:
        failure = None
    if failure is not None:
        assert str(failure), type(failure)  # a documented error, with a message
        return
    assert len(m) >= 3
    assert np.all(np.isfinite(m.points_a)) and np.all(np.isfinite(m.points_b))
    assert m.cost >= 0 and math.isfinite(m.cost)


@SETTINGS
@given(star_polygons(), st.sampled_from([0.15, 0.25, 1 / 3, 0.5, 0.8]))
def test_gamma_sample_condition(pts: np.ndarray, gamma: float) -> None:
    s = mm.Shape.from_points(pts)
    c, lfs = s.contour, s.lfs
    q = s.gamma_samples(gamma)
    assert np.all(np.diff(q) > 0)
    d = np.linalg.norm(c[:, None, :] - c[None, q, :], axis=2)
    covered = np.any(d <= gamma * lfs[q][None, :] * (1 + 1e-9) + 1e-12 * s.perimeter, axis=1)
    assert covered.all(), np.flatnonzero(~covered)[:5]


@SETTINGS
@given(star_polygons(), star_polygons(), st.integers(1, 399))
def test_start_point_changes_nothing(pa: np.ndarray, pb: np.ndarray, shift: int) -> None:
    a, b = mm.Shape.from_points(pa), mm.Shape.from_points(pb)
    b2 = mm.Shape.from_points(np.roll(pb, shift % len(pb), axis=0))
    size = math.sqrt(b.area)
    np.testing.assert_allclose(b2.contour, b.contour, atol=1e-9 * size, rtol=0)
    m, m2 = mm.match(a, b), mm.match(a, b2)
    np.testing.assert_array_equal(m.pairs, m2.pairs)
    np.testing.assert_allclose(m2.points_b, m.points_b, atol=1e-9 * size, rtol=0)


def _transfer_distance(
    a: mm.Shape, pb: np.ndarray, moved: np.ndarray, back: object, *, rot: bool
) -> tuple[np.ndarray, float, mm.Correspondence, mm.Correspondence]:
    b, b2 = mm.Shape.from_points(pb), mm.Shape.from_points(moved)
    # In a fixed pose: a circle (a star polygon with no Fourier terms) has no defined rotation,
    # so the estimated pose of the default may turn the correspondence by any angle.
    kw = {"rotation_invariant": rot, "pose": "fixed"}
    m, m2 = mm.match(a, b, **kw), mm.match(a, b2, **kw)
    probe = a.contour[a.gamma_samples()]
    p1 = transfer_landmarks(m, a, b, probe)
    p2 = back(transfer_landmarks(m2, a, b2, probe))  # type: ignore[operator]
    gap = max(max_gap(b), max_gap(a) * b.perimeter / a.perimeter)
    return np.hypot(*(p1 - p2).T), gap, m, m2


@SETTINGS
@given(
    star_polygons(),
    star_polygons(),
    st.sampled_from(["scale", "translate"]),
    st.floats(0.2, 20.0),
    st.tuples(st.floats(-1e4, 1e4), st.floats(-1e4, 1e4)),
)
def test_scale_and_translation_move_landmarks_less_than_two_sample_gaps(
    pa: np.ndarray,
    pb: np.ndarray,
    which: str,
    factor: float,
    offset: tuple[float, float],
) -> None:
    a = mm.Shape.from_points(pa)
    if which == "scale":
        moved, back = pb * factor, lambda q: q / factor
    else:
        off = np.asarray(offset)
        moved, back = pb + off, lambda q: q - off
    d, gap, _, _ = _transfer_distance(a, pb, moved, back, rot=False)
    assert d.max() <= 2.0 * gap, d.max() / gap


@SETTINGS
@given(star_polygons(), star_polygons(), st.floats(0.1, 2 * math.pi - 0.1))
def test_rotation_keeps_the_mean_pair_cost_not_always_the_correspondence(
    pa: np.ndarray, pb: np.ndarray, angle: float
) -> None:
    a = mm.Shape.from_points(pa)
    c = pb.mean(axis=0)
    rot = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    b, b2 = mm.Shape.from_points(pb), mm.Shape.from_points((pb - c) @ rot.T + c)
    m, m2 = mm.match(a, b, rotation_invariant=True), mm.match(a, b2, rotation_invariant=True)
    # Measured on 240 random pairs: max 0.04 (chi-squared per pair is in [0, 1]).
    assert abs(m.cost / len(m) - m2.cost / len(m2)) <= 0.08
    # The pair count follows the segments the anchors cut; with a handful of samples (a near
    # circle has ~10) one anchor more or less changes it by a few.
    assert abs(len(m2) - len(m)) <= max(4, 0.25 * len(m))


@SETTINGS
@given(star_polygons(), star_polygons(), star_polygons())
def test_bit_identical_runs(pa: np.ndarray, pb: np.ndarray, pc: np.ndarray) -> None:
    runs = []
    for _ in range(2):
        shapes = [mm.Shape.from_points(p) for p in (pa, pb, pc)]
        m = mm.match(shapes[0], shapes[1])
        lm = mm.landmark(shapes)
        runs.append((shapes[0].contour, shapes[0].lfs, m.pairs, m.points_b, m.cost, lm.points))
    for x, y in zip(*runs):
        np.testing.assert_array_equal(np.asarray(x), np.asarray(y))
