"""medialmark._core.linear_assignment against scipy and brute force."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import medialmark as mm
from medialmark import _core

scipy_opt = pytest.importorskip("scipy.optimize")


def _check(cost: np.ndarray) -> None:
    rows, cols, total = _core.linear_assignment(cost)
    r, c = scipy_opt.linear_sum_assignment(cost)
    want = float(cost[r, c].sum())
    k = min(cost.shape)
    assert len(rows) == len(cols) == k
    assert len(set(rows.tolist())) == k and len(set(cols.tolist())) == k
    got = float(cost[rows, cols].sum())
    tol = 1e-9 * max(1.0, abs(want))
    assert abs(got - want) <= tol, (cost.shape, got, want)
    assert abs(total - want) <= tol, (cost.shape, total, want)


@pytest.mark.parametrize("kind", ["uniform", "ties", "wide"])
def test_random_matrices_agree_with_scipy(kind: str) -> None:
    rng = np.random.default_rng({"uniform": 1, "ties": 2, "wide": 3}[kind])
    for _ in range(1000):
        n = int(rng.integers(1, 61))
        m = int(rng.integers(1, 61)) if rng.random() < 0.5 else n
        if kind == "uniform":
            cost = rng.random((n, m))
        elif kind == "ties":
            cost = rng.integers(0, 4, size=(n, m)).astype(np.float64)
        else:
            cost = rng.random((n, m)) * 10.0 ** rng.integers(-3, 6)
        _check(cost)


def test_chi2_matrices_from_real_histograms() -> None:
    from medialmark.synthetic import hands

    outlines = hands(6, seed=4)
    rng = np.random.default_rng(5)
    for k in range(1000):
        a, b = outlines[k % 6], outlines[(k + 1 + k // 6) % 6]
        na, nb = int(rng.integers(5, 61)), int(rng.integers(5, 61))
        pa = a[np.linspace(0, len(a), na, endpoint=False).astype(int)]
        pb = b[np.linspace(0, len(b), nb, endpoint=False).astype(int)]
        ha, hb = _core.shape_context(pa), _core.shape_context(pb)
        _check(np.asarray(_core.chi2_cost(ha, hb)))


def test_brute_force_small() -> None:
    rng = np.random.default_rng(6)
    for _ in range(300):
        n = int(rng.integers(1, 6))
        m = int(rng.integers(n, 7))
        cost = rng.integers(0, 5, size=(n, m)).astype(np.float64) + rng.random((n, m)) * 0.01
        best = min(
            sum(cost[i, p[i]] for i in range(n)) for p in itertools.permutations(range(m), n)
        )
        _, _, total = _core.linear_assignment(cost)
        assert abs(total - best) <= 1e-9 * max(1.0, best)
        _, _, total_t = _core.linear_assignment(cost.T.copy())
        assert abs(total_t - best) <= 1e-9 * max(1.0, best)


@pytest.mark.parametrize(("bad", "words"), [(-np.inf, "-inf"), (np.nan, "nan")])
def test_nan_and_minus_inf_raise_naming_the_cell(bad: float, words: str) -> None:
    cost = np.ones((3, 3))
    cost[1, 2] = bad
    with pytest.raises(mm.MedialmarkError) as info:
        _core.linear_assignment(cost)
    msg = str(info.value).lower()
    assert words in msg and "row 1" in msg and "column 2" in msg, msg


def test_inf_is_forbidden() -> None:
    inf = np.inf
    cost = np.array([[1.0, inf, 5.0], [inf, 2.0, inf], [inf, 3.0, 1.0]])
    rows, cols, total = _core.linear_assignment(cost)
    assert np.isfinite(cost[rows, cols]).all()
    r, c = scipy_opt.linear_sum_assignment(np.where(np.isinf(cost), 1e6, cost))
    assert total == pytest.approx(cost[r, c].sum())


def test_infeasible_inf_raises_clearly() -> None:
    cost = np.full((2, 2), np.inf)
    cost[0, 0] = 1.0
    with pytest.raises(mm.MedialmarkError, match="no feasible assignment"):
        _core.linear_assignment(cost)
