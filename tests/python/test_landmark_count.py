"""``n_landmarks`` gives exactly that many landmarks, and the landmarks it adds correspond."""

from __future__ import annotations

import numpy as np
import pytest

import medialmark as mm
from medialmark._count import fit_count
from medialmark.contour import contour_parameter, point_at
from medialmark.synthetic import hands


@pytest.fixture(scope="module")
def group() -> list[np.ndarray]:
    return hands(6, seed=4)


@pytest.mark.parametrize("method", ["medial", "xie_heng", "arclength"])
@pytest.mark.parametrize("n", [12, 41, 77])
def test_exact_count(group: list[np.ndarray], method: str, n: int) -> None:
    lm = mm.landmark(group, n_landmarks=n, method=method)
    assert lm.points.shape == (len(group), n, 2)
    assert lm.matched.shape == (len(group), n)
    # Every landmark lies on its shape's contour.
    for s, sh in enumerate(lm.shapes):
        c = sh.contour
        on = point_at(c, contour_parameter(c, lm.points[s]))
        assert np.abs(on - lm.points[s]).max() < 1e-6


def test_fit_keeps_the_other_landmarks(group: list[np.ndarray]) -> None:
    free = mm.landmark(group, gamma=0.5)
    big = free.points.shape[1]
    contours = [s.contour for s in free.shapes]
    more, ok = fit_count(free.points, free.matched, contours, free.reference, big + 3)
    assert more.shape[1] == big + 3 and int((~ok).sum()) == 3 * len(group) + int(
        (~free.matched).sum()
    )
    # The original landmarks are all still there, in order.
    assert np.array_equal(more[:, ok[free.reference]], free.points[:, free.matched[free.reference]])
    fewer, _ = fit_count(free.points, free.matched, contours, free.reference, big - 5)
    assert fewer.shape[1] == big - 5
    rows = [
        np.flatnonzero((free.points[free.reference] == p).all(axis=1))[0]
        for p in fewer[free.reference]
    ]
    assert np.all(np.diff(rows) > 0), "removal keeps the cyclic order"
    assert np.array_equal(fewer, free.points[:, rows])


def _similarity(points: np.ndarray, angle: float, scale: float, shift: np.ndarray) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return scale * points @ np.array([[c, -s], [s, c]]).T + shift


def test_inserted_landmarks_correspond_under_a_similarity() -> None:
    """Copies of one hand under similarities: every landmark, the inserted ones too, maps back."""
    base = hands(1, seed=7)[0]
    poses = [(0.0, 1.0), (0.7, 1.3), (2.5, 0.8), (-1.9, 1.6)]
    shift = np.array([40.0, -25.0])
    group = [_similarity(base, a, k, shift * i) for i, (a, k) in enumerate(poses)]
    lm = mm.landmark(group, gamma=1 / 3)
    n = lm.points.shape[1] + 4
    contours = [s.contour for s in lm.shapes]
    pts, ok = fit_count(lm.points, lm.matched, contours, lm.reference, n)
    assert int((~ok).sum()) == 4 * len(group)
    size = np.sqrt(abs(mm.as_shape(base).area))
    back = [
        _similarity(pts[i] - shift * i, -a, 1.0, np.zeros(2)) / k for i, (a, k) in enumerate(poses)
    ]
    inserted = ~ok[lm.reference]
    for i in range(len(group)):
        err = np.linalg.norm(back[i] - back[lm.reference], axis=1) / size
        assert err[inserted].max() < 0.005, (i, err[inserted])
