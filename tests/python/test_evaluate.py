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
    assert list(table.results) == ["medial", "arclength", "human"]
    med, arc, hum = (table.results[k] for k in ("medial", "arclength", "human"))
    assert med.n_landmarks == arc.n_landmarks == table.parameters["L"]
    assert hum.n_landmarks == 12
    for r in (med, arc, hum):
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
    assert set(doc["models"]) == {"medial", "arclength", "human"}
    assert doc["parameters"]["n_samples"] == 200
    md = table.to_markdown()
    assert "| medialmark (medial) |" in md
    assert "| even arc length |" in md
    assert "unit centroid size" in md
    assert "λ1/L" in md
    assert "G(3)" in md
    curves = table.curves()
    assert len(curves) == 3
    for c in curves.values():
        assert set(c) == {"compactness", "generalization", "specificity"}
        for values, se in c.values():
            assert len(values) == len(se) >= 1


def test_few_human_landmarks_get_a_note(hands: list[np.ndarray]) -> None:
    t = compare_models(hands[:5], human_landmarks=_human(hands[:5], 4), n_samples=50)
    assert "too few" in t.results["human"].note
    assert t.results["human"].model.n_modes <= 4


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
