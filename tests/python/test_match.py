"""The Python surface of medialmark.match: names, identity, symmetry, invariances, methods."""

from __future__ import annotations

import numpy as np
import pytest

import medialmark as mm
from medialmark.evaluate_transfer import transfer_landmarks
from medialmark.synthetic import hands

METHODS = ("medial", "shape_context", "arclength")


@pytest.fixture(scope="module")
def outlines() -> list[np.ndarray]:
    return hands(3, seed=11)


def _shape(pts: np.ndarray) -> mm.Shape:
    return mm.Shape.from_points(np.asarray(pts, dtype=np.float64))


def test_surface_names(outlines: list[np.ndarray]) -> None:
    a, b = _shape(outlines[0]), _shape(outlines[1])
    m = mm.match(a, b)
    k = len(m)
    assert m.points_a.shape == (k, 2) and m.points_b.shape == (k, 2)
    assert m.pairs.shape == (k, 2) and m.pair_costs.shape == (k,)
    assert m.cost == pytest.approx(float(m.pair_costs.sum()))
    assert np.all(np.diff(m.pairs[:, 0]) > 0)  # curve order of a
    np.testing.assert_allclose(m.points_a, a.contour[m.indices_a])
    # The default refines the partners off b's sample grid: points_b sit at positions_b.
    t = m.positions_b
    lo = np.floor(t).astype(int) % len(b.contour)
    hi = (lo + 1) % len(b.contour)
    f = (t - np.floor(t))[:, None]
    np.testing.assert_allclose(m.points_b, (1 - f) * b.contour[lo] + f * b.contour[hi])
    paper = mm.match(a, b, method="xie_heng")
    np.testing.assert_allclose(paper.points_b, b.contour[paper.indices_b])
    np.testing.assert_array_equal(m.indices_a, m.samples_a[m.pairs[:, 0]])
    assert m.segments.ndim == 3 and m.segments.shape[1:] == (2, 2)
    assert m.pair_segments.shape == (k,)
    assert m.histograms_a.shape[0] == len(m.samples_a)
    assert m.ending_cost.shape == (len(m.endings_a), len(m.endings_b))
    assert isinstance(m.fallback, bool)


@pytest.mark.parametrize("method", ["xie_heng", "shape_context", "arclength"])
def test_identity(outlines: list[np.ndarray], method: str) -> None:
    a = _shape(outlines[0])
    m = mm.match(a, a, method=method)
    assert len(m) == len(m.samples_a)
    np.testing.assert_array_equal(m.pairs[:, 0], m.pairs[:, 1])
    assert m.cost < 1e-9


def test_identity_default(outlines: list[np.ndarray]) -> None:
    # b offers denser candidates than a's samples, and the refinement places the partners
    # continuously: every sample goes back onto itself to well within a contour step.
    a = _shape(outlines[0])
    m = mm.match(a, a)
    assert len(m) == len(m.samples_a)
    step = a.perimeter / len(a.contour)
    assert np.abs(np.linalg.norm(m.points_b - m.points_a, axis=1)).max() < 0.5 * step


def test_swap_relation(outlines: list[np.ndarray]) -> None:
    # src/matching.rs: with unique optima, match(b, a) gives the swapped pairs and the same cost.
    a, b = _shape(outlines[0]), _shape(outlines[2])
    # In a common pose, each shape offering its own samples (see mm.match's notes).
    kw = {"pose": "fixed", "density": 1}
    ab, ba = mm.match(a, b, **kw), mm.match(b, a, **kw)
    assert ab.cost == pytest.approx(ba.cost, rel=1e-9)
    p1 = sorted(map(tuple, ab.pairs.tolist()))
    p2 = sorted((j, i) for i, j in ba.pairs.tolist())
    assert p1 == p2


def _transforms(pts: np.ndarray) -> list[tuple[str, np.ndarray, object]]:
    c = pts.mean(axis=0)
    th = 0.6
    rot = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    return [
        ("scale", pts * 2.5, lambda q: q / 2.5),
        ("translate", pts + [300.0, -120.0], lambda q: q - [300.0, -120.0]),  # noqa: RUF005
        ("restart", np.roll(pts, 37, axis=0), lambda q: q),
        ("rotate", (pts - c) @ rot.T + c, lambda q: (q - c) @ rot + c),
    ]


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("which", ["scale", "translate", "restart", "rotate"])
def test_invariance(outlines: list[np.ndarray], method: str, which: str) -> None:
    a = _shape(outlines[0])
    b_pts = outlines[1]
    name, moved, back = next(t for t in _transforms(b_pts) if t[0] == which)
    b, b2 = _shape(b_pts), _shape(moved)
    kw = {"rotation_invariant": which == "rotate", "method": method}
    m, m2 = mm.match(a, b, **kw), mm.match(a, b2, **kw)
    # Carry a's samples over both correspondences and compare on b's frame.
    probe = a.contour[a.gamma_samples()]
    p1 = transfer_landmarks(m, a, b, probe)
    p2 = back(transfer_landmarks(m2, a, b2, probe))
    spacing = b.perimeter / len(b.contour)
    d = np.hypot(*(p1 - p2).T)
    assert np.median(d) < 3 * spacing, (name, np.median(d) / spacing)
    # The order-free baseline swaps near-tied samples when the histograms change slightly (a
    # rotated shape gets a different canonical start, hence other reference points).
    need = 0.7 if method == "shape_context" and which == "rotate" else 0.9
    assert np.mean(d < 5 * spacing) > need, (name, np.mean(d < 5 * spacing))


def test_methods_differ_and_baselines_have_no_segments(outlines: list[np.ndarray]) -> None:
    a, b = _shape(outlines[0]), _shape(outlines[1])
    for method in ("shape_context", "arclength"):
        m = mm.match(a, b, method=method)
        assert m.method == method
        assert len(m.segments) == 0 and np.all(m.pair_segments == -1)
        assert len(m) == len(m.samples_a) == len(m.samples_b)
    m = mm.match(a, b, method="medial")
    assert len(m.segments) >= 1 and np.all(m.pair_segments >= 0)
    n = mm.match(a, b, method="shape_context", samples=40)
    assert len(n.samples_a) == 40


def test_bad_method_raises(outlines: list[np.ndarray]) -> None:
    a = _shape(outlines[0])
    with pytest.raises(ValueError, match="must be 'medial'"):
        mm.match(a, a, method="nope")


def test_bad_dummy_cost_raises(outlines: list[np.ndarray]) -> None:
    a = _shape(outlines[0])
    with pytest.raises((ValueError, mm.MedialmarkError), match="dummy_cost"):
        mm.match(a, a, dummy_cost=-1.0)


def test_hearts_medial_beats_baselines_on_transfer() -> None:
    from medialmark.datasets import available, load_momocs
    from medialmark.evaluate_transfer import evaluate

    if not available("momocs_outlines"):
        pytest.skip("momocs_outlines data absent (set MEDIALMARK_DATA)")
    outlines, lms, _ = load_momocs("hearts")
    # seed 7: neither the tuning pairs (seed 1) nor the reported ones (seed 0).
    r = evaluate(outlines, lms, pairs=80, seed=7)
    assert r["medial"]["mean"] < r["arclength"]["mean"]
    assert r["medial"]["mean"] < r["shape_context"]["mean"]
