"""Tests of sliding semilandmarks (:mod:`medialmark.semilandmarks`)."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm
from medialmark.contour import contour_parameter, point_at
from medialmark.evaluate import compare_models
from medialmark.semilandmarks import bending_energy_matrix

from .test_cli import run, write_outlines

# Runs with a small max_iter stop there on purpose; the warning itself is tested in
# test_inputs_conventions.py (and its absence on the documented call below).
pytestmark = pytest.mark.filterwarnings("ignore:slide_semilandmarks:UserWarning")


def _similar_copies(count: int, n_landmarks: int, jitter: float, seed: int):
    """Similarity copies of one outline; landmarks jittered along it, in order."""
    rng = np.random.default_rng(seed)
    base = np.asarray(mm.Shape.from_points(mm.synthetic.kidneys(1, seed=3)[0]).contour)
    n = len(base)
    spacing = n / n_landmarks
    even = np.arange(n_landmarks) * spacing
    contours, points, params = [], [], []
    for _ in range(count):
        ang = rng.uniform(-np.pi, np.pi)
        rot = np.array([[np.cos(ang), -np.sin(ang)], [np.sin(ang), np.cos(ang)]])
        c = rng.uniform(0.5, 2.0) * base @ rot.T + rng.uniform(-50, 50, 2)
        t = np.mod(even + rng.uniform(-jitter, jitter, n_landmarks) * spacing, n)
        contours.append(c)
        points.append(point_at(c, t))
        params.append(t)
    return np.stack(points), contours, np.stack(params), n


def _spread(params: np.ndarray, n: int) -> float:
    """RMS cyclic deviation of each landmark's parameter from its across-shape mean."""
    ang = np.exp(2j * np.pi * params / n)
    mean = np.angle(ang.mean(axis=0)) * n / (2 * np.pi)
    d = np.mod(params - mean + n / 2, n) - n / 2
    return float(np.sqrt(np.mean(d**2)))


def _distance_to_polyline(contour: np.ndarray, p: np.ndarray) -> np.ndarray:
    t = contour_parameter(contour, p)
    return np.linalg.norm(point_at(contour, t) - p, axis=1)


@pytest.mark.parametrize("criterion", ["procrustes", "bending"])
def test_sliding_recovers_correspondence_of_similar_copies(criterion: str) -> None:
    # Every shape is the same outline up to a similarity, so the only variance is the jitter along
    # it; sliding must remove it (up to a common shift) and bring the criterion near zero.
    points, contours, params, n = _similar_copies(8, 24, jitter=0.3, seed=1)
    before = _spread(params, n)
    res = mm.slide_semilandmarks(points, contours, criterion=criterion, min_spacing=0.0)
    assert res.objective[-1] < 1e-3 * res.objective[0]
    assert _spread(res.params, n) < 0.05 * before
    model = mm.ShapeModel.fit(res.points)
    assert model.variances[0] < 1e-3 * mm.ShapeModel.fit(points).variances[0]


def _slide_recording(*args, **kwargs):
    """Slide, and return the result with the messages of the warnings it gave."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = mm.slide_semilandmarks(*args, **kwargs)
    return res, [str(w.message) for w in caught]


@pytest.mark.parametrize("criterion", ["procrustes", "bending"])
def test_documented_call_converges_monotonically(criterion: str) -> None:
    # The README's call, defaults otherwise: it must converge well before max_iter (it crept
    # along the spacing floor and stopped at 100 unconverged on every set), without a warning,
    # and each iteration must lower the criterion.
    lm = mm.landmark(mm.synthetic.kidneys(8, seed=0))
    res, messages = _slide_recording(lm, criterion=criterion)
    assert res.converged, res
    assert not any("unconverged" in m for m in messages), messages
    assert 0 < res.iterations < 60
    assert np.all(np.diff(res.objective) < 0.0)
    assert res.objective[-1] < 0.7 * res.objective[0]


@pytest.mark.parametrize("criterion", ["procrustes", "bending"])
def test_convergence_test_is_scale_invariant(criterion: str) -> None:
    # The same shapes 1000 times larger (and 1000 times smaller, moved): the criterion lives in
    # the unit-size Procrustes frame and the test on it is relative, so the runs match.
    lm = mm.landmark(mm.synthetic.kidneys(8, seed=0))
    contours = [np.asarray(s.contour) for s in lm.shapes]
    base, _ = _slide_recording(lm, criterion=criterion)
    assert base.converged
    for factor, shift in ((1000.0, 0.0), (1e-3, 5.0)):
        scaled, messages = _slide_recording(
            lm.points * factor + shift, [c * factor + shift for c in contours], criterion=criterion
        )
        assert scaled.converged and not messages
        assert scaled.iterations == base.iterations
        np.testing.assert_allclose(scaled.objective, base.objective, rtol=1e-4)


def _arc_fraction(contour: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Arc length from vertex 0 to contour parameter ``t``, as a fraction of the perimeter."""
    edge = np.linalg.norm(np.roll(contour, -1, axis=0) - contour, axis=1)
    cum = np.concatenate([[0.0], np.cumsum(edge)])
    k = np.floor(t).astype(int) % len(contour)
    return (cum[k] + (t - np.floor(t)) * edge[k]) / cum[-1]


@pytest.mark.parametrize("criterion", ["procrustes", "bending"])
def test_sliding_removes_relative_slip_only(criterion: str) -> None:
    # The common slide of a landmark over all shapes re-samples the mean outline without
    # changing any correspondence; left free, it drifted by 0.3-0.5 spacings rms on these
    # kidneys in 100 iterations (towards landmarks bunched at the floor). Pinned, it stays ~0.
    lm = mm.landmark(mm.synthetic.kidneys(8, seed=0))
    contours = [np.asarray(s.contour) for s in lm.shapes]
    before = np.stack([contour_parameter(c, p) for c, p in zip(contours, lm.points)])
    res, _ = _slide_recording(lm, criterion=criterion)
    u0 = np.stack([_arc_fraction(c, t) for c, t in zip(contours, before)])
    u1 = np.stack([_arc_fraction(c, t) for c, t in zip(contours, res.params)])
    moved = (np.mod(u1 - u0 + 0.5, 1.0) - 0.5) * lm.n_landmarks  # in mean spacings
    common = moved.mean(axis=0)
    assert np.sqrt(np.mean(common**2)) < 0.02
    assert np.sqrt(np.mean((moved - common) ** 2)) > 0.03  # the shapes did slide


def test_slid_points_stay_on_their_contours_in_order_and_apart() -> None:
    lm = mm.landmark(mm.synthetic.hands(6, seed=2))
    res = mm.slide_semilandmarks(lm, min_spacing=0.5, max_iter=30)
    contours = [np.asarray(s.contour) for s in lm.shapes]
    before = np.stack([contour_parameter(c, p) for c, p in zip(contours, lm.points)])
    for k, c in enumerate(contours):
        assert np.max(_distance_to_polyline(c, res.points[k])) < 1e-9
        n = len(c)
        gaps = np.mod(np.roll(res.params[k], -1) - res.params[k], n)
        assert np.isclose(gaps.sum(), n)  # once round, in order
        old = np.mod(np.roll(before[k], -1) - before[k], n)
        floor = 0.5 * n / lm.n_landmarks
        assert np.all(gaps >= np.minimum(old, floor) - 1e-9)
    assert res.closest == pytest.approx(
        min(
            float(np.min(np.mod(np.roll(t, -1) - t, len(c)))) * lm.n_landmarks / len(c)
            for t, c in zip(res.params, contours)
        )
    )
    assert res.objective[-1] < res.objective[0]
    assert res.iterations <= 30 and len(res.objective) == res.iterations + 1


def test_fixed_landmarks_do_not_move_and_max_iter_zero_is_identity() -> None:
    lm = mm.landmark(mm.synthetic.kidneys(6, seed=0))
    fixed = [0, 5, lm.n_landmarks - 1]
    for criterion in ("procrustes", "bending"):
        res = mm.slide_semilandmarks(lm, criterion=criterion, fixed=fixed, max_iter=20)
        np.testing.assert_allclose(res.points[:, fixed], lm.points[:, fixed], atol=1e-9)
        assert np.max(np.abs(res.points - lm.points)) > 1e-3  # the others did slide
    same = mm.slide_semilandmarks(lm, max_iter=0)
    np.testing.assert_allclose(same.points, lm.points, atol=1e-9)
    assert same.iterations == 0 and not same.converged


def test_sliding_is_deterministic() -> None:
    lm = mm.landmark(mm.synthetic.kidneys(8, seed=4))
    a = mm.slide_semilandmarks(lm, criterion="bending", max_iter=15)
    b = mm.slide_semilandmarks(
        lm.points, [s.contour for s in lm.shapes], criterion="bending", max_iter=15
    )
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.objective, b.objective)


def test_bending_energy_matrix_is_zero_on_affine_maps() -> None:
    rng = np.random.default_rng(0)
    x = rng.normal(size=(12, 2))
    b = bending_energy_matrix(x)
    np.testing.assert_allclose(b, b.T, atol=1e-10)
    affine = x @ np.array([[1.3, 0.4], [-0.2, 0.8]]).T + [3.0, -1.0]
    assert abs(affine[:, 0] @ b @ affine[:, 0] + affine[:, 1] @ b @ affine[:, 1]) < 1e-8
    bent = x + 0.1 * x**2
    assert bent[:, 0] @ b @ bent[:, 0] + bent[:, 1] @ b @ bent[:, 1] > 1e-4
    with pytest.raises(ValueError, match="degenerate"):
        bending_energy_matrix(np.zeros((5, 2)))


def test_bending_energy_matrix_matches_morphops() -> None:
    morphops_tps = pytest.importorskip("morphops.tps", reason="morphops is in the test extra")
    rng = np.random.default_rng(5)
    for n in (4, 9, 30):
        x = rng.normal(size=(n, 2)) * rng.uniform(0.1, 10.0)
        np.testing.assert_allclose(
            bending_energy_matrix(x), morphops_tps.bending_energy_matrix(x), rtol=1e-8, atol=1e-12
        )


def test_bad_input_is_named() -> None:
    lm = mm.landmark(mm.synthetic.kidneys(4, seed=0))
    contours = [np.asarray(s.contour) for s in lm.shapes]
    with pytest.raises(ValueError, match="criterion"):
        mm.slide_semilandmarks(lm, criterion="thin")
    with pytest.raises(ValueError, match="contours: expected 4"):
        mm.slide_semilandmarks(lm.points, contours[:3])
    with pytest.raises(ValueError, match="contours: needed"):
        mm.slide_semilandmarks(lm.points)
    with pytest.raises(ValueError, match=r"contours\[2\]"):
        mm.slide_semilandmarks(lm.points, [*contours[:2], np.zeros((2, 2)), contours[3]])
    with pytest.raises(ValueError, match="min_spacing"):
        mm.slide_semilandmarks(lm, min_spacing=1.0)
    with pytest.raises(ValueError, match="fixed"):
        mm.slide_semilandmarks(lm, fixed=[lm.n_landmarks])
    backwards = lm.points.copy()
    backwards[1] = backwards[1][::-1]
    with pytest.raises(ValueError, match="shape 1: its landmarks are not in contour order"):
        mm.slide_semilandmarks(backwards, contours)
    nan = lm.points.copy()
    nan[3, 2, 0] = np.nan
    with pytest.raises(ValueError, match="shape 3"):
        mm.slide_semilandmarks(nan, contours)


def test_compare_models_adds_slid_rows_for_both_automatic_models() -> None:
    shapes = mm.synthetic.kidneys(10, seed=0)
    with pytest.raises(ValueError, match="slide"):
        compare_models(shapes, slide="nope")
    table = compare_models(shapes, slide="procrustes", n_samples=50, max_modes=3)
    assert list(table.results) == [
        "medial",
        "xie_heng",
        "arclength",
        "medial_slid",
        "arclength_slid",
    ]
    for key in ("medial", "arclength"):
        slid = table.results[f"{key}_slid"]
        assert slid.n_landmarks == table.results[key].n_landmarks
        assert "slid (procrustes)" in slid.note
        assert slid.first3() < table.results[key].first3()  # sliding removes tangential slip
    assert "even arc length, slid" in table.to_markdown()
    assert table.parameters["slide"] == "procrustes"


def test_cli_landmark_and_evaluate_slide(tmp_path: Path) -> None:
    inputs = write_outlines(tmp_path / "in", 6)
    out = tmp_path / "lm"
    r = run("landmark", *map(str, inputs), "--out", str(out), "--slide", "bending")
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["parameters"]["slide"] == "bending"
    assert summary["sliding"]["criterion"] == "bending"
    pts, _ = mm.read_landmarks(out / "landmarks.npz")
    plain = tmp_path / "plain"
    assert run("landmark", *map(str, inputs), "--out", str(plain)).returncode == 0
    unslid, _ = mm.read_landmarks(plain / "landmarks.npz")
    assert pts.shape == unslid.shape and np.max(np.abs(pts - unslid)) > 1e-3
    ev = tmp_path / "ev"
    r = run(
        "evaluate",
        *map(str, inputs),
        "--out",
        str(ev),
        "--slide",
        "procrustes",
        "--no-plot",
        "--n-samples",
        "50",
    )
    assert r.returncode == 0, r.stderr
    assert "medialmark (medial), slid" in (ev / "table1.md").read_text()


def test_cli_slide_refuses_an_order_free_method(tmp_path: Path) -> None:
    inputs = write_outlines(tmp_path / "in", 4)
    r = run(
        "landmark",
        *map(str, inputs),
        "--out",
        str(tmp_path / "o"),
        "--method",
        "shape_context",
        "--slide",
        "procrustes",
    )
    assert r.returncode == 1
    assert "contour order" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "o").exists()


def test_a_slide_that_cannot_start_is_reported_not_converged() -> None:
    # 60 evenly spaced landmarks of 10 MPEG-7 cattle under the bending criterion: neither the
    # Newton nor the gradient step of the local model (mean and alignment held) lowers the
    # criterion at the start, so nothing slides. That is not a minimum (with more room the same
    # landmarks slide), and it must not be reported as converged. (Such a start is found by
    # trying: the deer were one until the pose ranking weighed the thickness and turned their
    # even landmarks' poses a little; of the 59 MPEG-7 classes landmarked here, cattle is the
    # one now.)
    from medialmark import datasets

    if not datasets.available("mpeg7_ce1_partb"):
        pytest.skip("mpeg7_ce1_partb not available (set MEDIALMARK_DATA)")
    raw = datasets.data_root() / "mpeg7_ce1_partb" / "raw"
    files = sorted(str(raw / f"cattle-{k}.gif") for k in range(1, 11))
    arc = mm.landmark(files, method="arclength", samples=60)
    res, messages = _slide_recording(arc, criterion="bending")
    assert res.iterations == 0 and not res.converged
    assert any(m.startswith("slide_semilandmarks: not slid") for m in messages), messages
    roomier, messages = _slide_recording(arc, criterion="bending", min_spacing=0.25)
    assert roomier.converged and roomier.iterations > 0, messages
    assert roomier.objective[-1] < roomier.objective[0]


def test_mirror_images_slide_mirrored_back() -> None:
    # reflection=True: a mirrored hand's landmarks run round it backwards. Sliding refused them
    # ("not in contour order"), so landmark/evaluate --reflection --slide always failed. They
    # are slid mirrored back; the result is on the shape's own outline, in its own coordinates.
    from medialmark.contour import contour_parameter

    hands = [np.asarray(h) for h in mm.synthetic.hands(6, seed=2)]
    hands[4] = hands[4] * [-1.0, 1.0]
    lm = mm.landmark(hands, reflection=True)
    assert lm.reflected.tolist() == [k == 4 for k in range(6)]
    with pytest.raises(ValueError, match="not in contour order"):
        mm.slide_semilandmarks(lm.points, [s.contour for s in lm.shapes], reflected=None)
    res, messages = _slide_recording(lm, criterion="procrustes")
    assert res.converged and res.iterations > 0, messages
    c = np.asarray(lm.shapes[4].contour)
    t = contour_parameter(c, res.points[4])
    np.testing.assert_allclose(t, res.params[4], atol=1e-6)
    assert np.all(np.mod(np.diff(t), len(c)) > len(c) / 2)  # still backwards round it
    # the same as sliding the mirror image of every set by hand
    flipped = lm.points.copy()
    flipped[4, :, 0] *= -1
    contours = [np.asarray(s.contour) for s in lm.shapes]
    contours[4] = (contours[4] * [-1.0, 1.0])[::-1]
    by_hand = mm.slide_semilandmarks(flipped, contours)
    mirrored_back = by_hand.points.copy()
    mirrored_back[4, :, 0] *= -1
    np.testing.assert_allclose(res.points, mirrored_back, atol=1e-9)
