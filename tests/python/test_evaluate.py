"""Tests of medialmark.evaluate (the Table 1 comparison) on synthetic shapes."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import medialmark as mm
from medialmark.evaluate import UNITS, Table1, compare_models

DEGENERATE = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]])


def _human(outlines: list[np.ndarray], n: int) -> np.ndarray:
    return np.stack([o[np.linspace(0, len(o), n, endpoint=False).astype(int)] for o in outlines])


@pytest.fixture(scope="module")
def hands() -> list[np.ndarray]:
    return [np.asarray(h) for h in mm.synthetic.hands(7, seed=1)]


@pytest.fixture(scope="module")
def table(hands: list[np.ndarray]) -> Table1:
    return compare_models(
        hands, human_landmarks=_human(hands, 12), max_modes=4, n_samples=200, dataset="hands"
    )


def test_models_built_with_the_same_l(table: Table1) -> None:
    assert list(table.results) == ["medial", "xie_heng", "arclength", "human"]
    med, paper, arc, hum = (table.results[k] for k in ("medial", "xie_heng", "arclength", "human"))
    assert med.n_landmarks == arc.n_landmarks == table.parameters["L"]
    assert hum.n_landmarks == 12
    for r in (med, paper, arc, hum):
        assert r.n_shapes == 7
        assert r.points.shape == (7, r.n_landmarks, 2)
        assert r.model.n_landmarks == r.n_landmarks
    assert 0 <= med.reference < 7
    assert arc.matched_fraction == 1.0
    assert 0.0 < med.matched_fraction <= 1.0
    assert "differs" in hum.note
    assert table.sources == [str(i) for i in range(7)]
    assert table.failed == []
    assert table.units == UNITS


def test_variances_and_per_landmark_figures(table: Table1) -> None:
    for r in table.results.values():
        n_lm = r.n_landmarks
        assert r.variances.shape == (3,)
        np.testing.assert_allclose(r.variances, r.model.variances[:3])
        assert np.all(np.diff(r.variances) <= 0.0)
        assert math.isclose(r.first3(), float(r.variances.sum()))
        assert math.isclose(r.total_variance, r.model.total_variance)
        assert r.first3() <= r.total_variance * (1 + 1e-12)
        d = r.to_dict()
        pl = d["per_landmark"]
        np.testing.assert_allclose(pl["variances_mode_1_3"], r.variances / n_lm, rtol=1e-12)
        assert math.isclose(pl["variance_first3"], r.first3() / n_lm, rel_tol=1e-12)
        assert math.isclose(pl["total_variance"], r.total_variance / n_lm, rel_tol=1e-12)
        c, cse = r.compactness
        cl, clse = r.compactness_per_landmark
        np.testing.assert_allclose(cl, c / n_lm, rtol=1e-12)
        np.testing.assert_allclose(clse, cse / n_lm, rtol=1e-12)
        np.testing.assert_allclose(c[:3], np.cumsum(r.variances)[: len(c[:3])], rtol=1e-12)
        g, gse = r.generalization
        s, sse = r.specificity
        assert len(c) == len(s) <= 4
        assert 1 <= len(g) <= 4
        assert np.all(g > 0)
        assert np.all(gse >= 0)
        assert np.all(s > 0)
        assert np.all(sse >= 0)
        np.testing.assert_allclose(
            d["generalization_rms"]["values"], g * math.sqrt(n_lm), rtol=1e-12
        )


def test_serialisations(table: Table1) -> None:
    doc = json.loads(table.to_json())
    assert doc["units"] == UNITS
    assert doc["n_shapes"] == 7
    assert list(doc["models"]) == ["medial", "xie_heng", "arclength", "human"]
    assert doc["parameters"]["n_samples"] == 200
    assert (doc["parameters"]["pose"], doc["parameters"]["reflection"]) == ("auto", False)
    md = table.to_markdown()
    assert "| medialmark (medial) |" in md
    assert "| Xie & Heng (paper) |" in md
    assert "| even arc length |" in md
    assert "unit centroid size" in md
    assert "λ1/L" in md
    assert "G(3)" in md
    curves = table.curves()
    assert len(curves) == 4
    assert any(k.startswith("Xie & Heng (paper) (L=") for k in curves)
    for c in curves.values():
        assert set(c) == {"compactness", "generalization", "specificity"}
        for values, se in c.values():
            assert len(values) == len(se) >= 1


def test_few_human_landmarks_get_a_note(hands: list[np.ndarray]) -> None:
    t = compare_models(hands[:5], human_landmarks=_human(hands[:5], 4), n_samples=50)
    assert "too few" in t.results["human"].note
    assert t.results["human"].model.n_modes <= 4
    # 7 shapes, 4 landmarks: 4 modes; G(M) stops there (past it, 0 to rounding, drawn as a
    # perfect generalisation out to M = 10 before)
    t = compare_models(hands, human_landmarks=_human(hands, 4), n_samples=50)
    human = t.results["human"]
    assert human.model.n_modes == 4
    assert len(human.generalization[0]) == len(human.compactness[0]) == 4


def test_failed_input_left_out_and_human_rows_follow(hands: list[np.ndarray]) -> None:
    inputs = [hands[0], DEGENERATE, hands[1], hands[2], hands[3]]
    human = _human([hands[0], hands[0], hands[1], hands[2], hands[3]], 10)
    t = compare_models(inputs, human_landmarks=human, n_samples=50, names=list("abcde"))
    assert t.sources == ["a", "c", "d", "e"]
    assert [s for s, _ in t.failed] == ["b"]
    np.testing.assert_array_equal(t.results["human"].points, human[[0, 2, 3, 4]])


def test_errors(hands: list[np.ndarray]) -> None:
    with pytest.raises(ValueError, match="human_landmarks"):
        compare_models(hands[:4], human_landmarks=np.zeros((3, 5, 2)))
    with pytest.raises(mm.MedialmarkError, match="at least 3"):
        compare_models([hands[0], hands[1], DEGENERATE])


def test_cyclic_map_identity_shift_and_folds() -> None:
    from medialmark.evaluate_transfer import cyclic_map

    knots = np.array([0.05, 0.3, 0.55, 0.8])
    q = np.linspace(0, 1, 17, endpoint=False)
    img, folds = cyclic_map(knots, knots, q)
    np.testing.assert_allclose(img, q, atol=1e-12)
    assert folds == 0
    img, _ = cyclic_map(knots, np.mod(knots + 0.9, 1.0), q)  # a rigid shift, across 0
    np.testing.assert_allclose(np.mod(img - q - 0.9 + 0.5, 1.0) - 0.5, 0.0, atol=1e-12)
    _, folds = cyclic_map(knots, knots[[0, 2, 1, 3]], q)
    assert folds == 1
    with pytest.raises(ValueError, match="knots"):
        cyclic_map(knots, knots[:3], q)


def test_groupwise_transfer_error_is_zero_through_the_human_points_and_sees_a_slip() -> None:
    from medialmark.contour import contour_parameter
    from medialmark.evaluate_transfer import groupwise_transfer_error

    shapes = [mm.Shape.from_points(k) for k in mm.synthetic.kidneys(5, seed=2)]
    contours = [np.asarray(s.contour) for s in shapes]
    rng = np.random.default_rng(0)
    # Human landmarks at shape-dependent arc lengths; dense landmarks through them.
    human_t = [np.sort(rng.uniform(0, len(c), 6)) for c in contours]
    human = np.stack([c[t.astype(int)] for c, t in zip(contours, human_t)])
    mean, _se, per = groupwise_transfer_error(shapes, human, human, reference=0)
    assert mean < 1e-9 and per.shape == (4,)
    # Landmarks of shapes 1.. slipped forward by 2 % of the perimeter: the error is 2 %.
    slipped = []
    for k, c in enumerate(contours):
        t = contour_parameter(c, human[k])
        if k > 0:
            t = np.mod(t + 0.02 * len(c), len(c))
        i = np.floor(t).astype(int)
        f = (t - i)[:, None]
        slipped.append((1 - f) * c[i % len(c)] + f * c[(i + 1) % len(c)])
    mean, _, per = groupwise_transfer_error(shapes, np.stack(slipped), human, reference=0)
    assert mean == pytest.approx(2.0, abs=0.01)
    np.testing.assert_allclose(per, 2.0, atol=0.01)
    with pytest.raises(ValueError, match="reference"):
        groupwise_transfer_error(shapes, human, human, reference=5)


def test_table_reports_the_human_landmark_error_of_the_automatic_models(table: Table1) -> None:
    for key in ("medial", "arclength"):
        err = table.results[key].human_error
        assert err is not None and 0.0 <= err[0] < 50.0 and err[1] >= 0.0
    assert table.results["human"].human_error is None
    assert "human landmark error" in table.to_markdown()
    doc = json.loads(table.to_json())
    assert doc["models"]["medial"]["human_error_percent_perimeter"]["mean"] == pytest.approx(
        table.results["medial"].human_error[0]  # type: ignore[index]
    )
    assert doc["models"]["human"]["human_error_percent_perimeter"] is None


def test_contour_parameter_is_the_nearest_point_of_the_polyline() -> None:
    from medialmark.contour import contour_parameter

    rng = np.random.default_rng(3)
    for shape in mm.synthetic.hands(3, seed=4):
        c = np.asarray(mm.Shape.from_points(shape).contour) + rng.uniform(-1e4, 1e4, 2)
        n = len(c)
        q = rng.uniform(c.min(axis=0) - 5, c.max(axis=0) + 5, (40, 2))
        t = contour_parameter(c, q)
        k = np.floor(t).astype(int)
        got = c[k % n] + (t - k)[:, None] * (c[(k + 1) % n] - c[k % n])
        # Brute force: the nearest point of every edge, sampled finely.
        f = np.linspace(0.0, 1.0, 201)
        dense = (c[:, None] + f[None, :, None] * (np.roll(c, -1, axis=0) - c)[:, None]).reshape(
            -1, 2
        )
        best = np.min(np.linalg.norm(q[:, None] - dense[None], axis=2), axis=1)
        near = np.linalg.norm(q - got, axis=1)
        assert np.all(near <= best + 1e-6)
        # A point on the contour gets its own parameter back.
        on = np.array([0.25, 17.5, n - 0.5])
        i = np.floor(on).astype(int)
        pts = c[i] + (on - i)[:, None] * (c[(i + 1) % n] - c[i])
        np.testing.assert_allclose(contour_parameter(c, pts), on, atol=1e-6)
