"""Tests of medialmark.landmark (groupwise landmarks) on the built-in synthetic shapes."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm

DEGENERATE = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]])  # zero area


@pytest.fixture(scope="module")
def hands() -> list[np.ndarray]:
    return [np.asarray(h) for h in mm.synthetic.hands(6, seed=0)]


@pytest.fixture(scope="module")
def result(hands: list[np.ndarray]) -> mm.Landmarks:
    return mm.landmark(hands)


def test_shapes_reference_costs_sources(result: mm.Landmarks) -> None:
    s, n_lm = result.n_shapes, result.n_landmarks
    assert s == 6
    assert n_lm >= 20
    assert result.points.shape == (s, n_lm, 2)
    assert np.all(np.isfinite(result.points))
    assert 0 <= result.reference < s
    assert result.costs.shape == (s, s)
    assert np.all(np.abs(np.diag(result.costs)) < 1e-12)
    off = result.costs[~np.eye(s, dtype=bool)]
    assert np.all(off > 0.0)
    assert result.matched.shape == (s, n_lm)
    assert result.matched.dtype == np.bool_
    assert result.matched[result.reference].all()
    assert result.sources == [str(i) for i in range(s)]
    assert result.failed == []
    assert len(result.shapes) == s
    # the reference's landmarks are its own gamma-samples
    ref = result.shapes[result.reference]
    expected = ref.contour[ref.gamma_samples(1 / 3)]
    np.testing.assert_allclose(result.points[result.reference], expected, atol=1e-9)


def test_landmarks_lie_on_their_contours(result: mm.Landmarks) -> None:
    for shape, pts in zip(result.shapes, result.points):
        c = shape.contour
        d = np.sqrt(((pts[:, None, :] - c[None, :, :]) ** 2).sum(-1)).min(axis=1)
        spacing = np.median(np.linalg.norm(np.roll(c, -1, 0) - c, axis=1))
        assert d.max() <= 1.01 * spacing


def test_drop_keeps_only_common_matched_samples(
    hands: list[np.ndarray], result: mm.Landmarks
) -> None:
    dropped = mm.landmark(hands, unmatched="drop")
    assert dropped.matched.all()
    assert dropped.reference == result.reference
    assert 3 <= dropped.n_landmarks <= result.n_landmarks
    # every kept landmark is one of the interpolating run's landmarks (same reference samples)
    keep = result.matched.all(axis=0)
    assert int(keep.sum()) == dropped.n_landmarks
    np.testing.assert_allclose(dropped.points, result.points[:, keep], atol=1e-12)


def test_bad_unmatched_value(hands: list[np.ndarray]) -> None:
    with pytest.raises(ValueError, match="unmatched"):
        mm.landmark(hands[:2], unmatched="nope")


def test_degenerate_input_is_left_out_and_reported(hands: list[np.ndarray]) -> None:
    inputs = [hands[0], hands[1], DEGENERATE, hands[2]]
    with pytest.warns(UserWarning, match=r"left out 1 of 4 inputs: 2 \("):
        lm = mm.landmark(inputs)
    assert lm.n_shapes == 3
    assert lm.sources == ["0", "1", "3"]
    assert len(lm.failed) == 1
    name, message = lm.failed[0]
    assert name == "2"
    assert "area" in message


def test_strict_raises_naming_the_index(hands: list[np.ndarray]) -> None:
    with pytest.raises(mm.MedialmarkError, match=r"shape 2\b"):
        mm.landmark([hands[0], hands[1], DEGENERATE, hands[2]], strict=True)


def test_fewer_than_two_usable_raises(hands: list[np.ndarray]) -> None:
    with pytest.raises(mm.MedialmarkError, match="at least 2"):
        mm.landmark([hands[0], DEGENERATE])


def test_paths_are_sources(tmp_path: Path, hands: list[np.ndarray]) -> None:
    paths = []
    for i, h in enumerate(hands[:3]):
        p = tmp_path / f"hand{i}.csv"
        np.savetxt(p, h, delimiter=",", header="x,y", comments="")
        paths.append(p)
    lm = mm.landmark(paths)
    assert lm.sources == [str(p) for p in paths]
    direct = mm.landmark(hands[:3])
    np.testing.assert_allclose(lm.points, direct.points, atol=1e-9)


def test_arclength_baseline_uses_the_given_count(hands: list[np.ndarray]) -> None:
    lm = mm.landmark(hands[:4], method="arclength", samples=17)
    assert lm.points.shape == (4, 17, 2)
    assert lm.matched.all()
    assert lm.method == "arclength"


_THREAD_SCRIPT = """
import sys, numpy as np, medialmark as mm
lm = mm.landmark(mm.synthetic.hands(7, seed=3))
np.savez(sys.argv[1], points=lm.points, costs=lm.costs, matched=lm.matched,
         reference=np.int64(lm.reference))
"""


def test_identical_results_on_one_and_two_threads(tmp_path: Path) -> None:
    out = {}
    for threads in ("1", "2"):
        env = {**os.environ, "RAYON_NUM_THREADS": threads}
        path = tmp_path / f"t{threads}.npz"
        subprocess.run(
            [sys.executable, "-c", _THREAD_SCRIPT, str(path)],
            env=env,
            check=True,
            capture_output=True,
            timeout=120,
        )
        with np.load(path) as d:
            out[threads] = {k: d[k].copy() for k in d.files}
    a, b = out["1"], out["2"]
    assert int(a["reference"]) == int(b["reference"])
    for key in ("points", "costs", "matched"):
        assert a[key].shape == b[key].shape
        assert np.array_equal(a[key], b[key]), key
