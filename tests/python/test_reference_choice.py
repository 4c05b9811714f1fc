"""The reference choice of groupwise landmarks: exact for small sets, the seeded sampled search.

The sampled search computes exact cost rows only; its pick is the best of the rows it computed.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import medialmark as mm

from ._groups import assert_same, hands_and_kidneys


@pytest.fixture(scope="module")
def shapes() -> list[mm.Shape]:
    return hands_and_kidneys()


@pytest.fixture(scope="module")
def serial(shapes: list[mm.Shape]) -> mm.Landmarks:
    return mm.landmark(shapes, progress=False)


def _criterion(lm: mm.Landmarks) -> dict[int, float]:
    """The reference criterion of every computed row: summed mean cost per correspondence."""
    mean = lm.costs / np.maximum(lm.pair_counts, 1)
    return {int(r): float(mean[i].sum()) for i, r in enumerate(lm.cost_rows)}


def test_auto_is_exact_for_small_sets(serial: mm.Landmarks) -> None:
    s = serial.n_shapes
    np.testing.assert_array_equal(serial.cost_rows, np.arange(s))
    assert serial.costs.shape == (s, s)


def test_sampled_with_every_candidate_is_exact(
    shapes: list[mm.Shape], serial: mm.Landmarks
) -> None:
    lm = mm.landmark(shapes, progress=False, reference="sampled", candidates=len(shapes))
    assert_same(lm, serial)


def test_sampled_rows_are_exact_rows_and_its_pick_is_their_best(
    shapes: list[mm.Shape], serial: mm.Landmarks
) -> None:
    lm = mm.landmark(shapes, progress=False, reference="sampled", candidates=3, rounds=3, seed=1)
    s = len(shapes)
    rows = lm.cost_rows
    assert 3 <= len(rows) <= 9 and len(set(rows.tolist())) == len(rows)
    assert lm.costs.shape == (len(rows), s)
    # Each computed row is the exact row, bit for bit.
    assert lm.costs.tobytes() == serial.costs[rows].tobytes()
    assert lm.reference in rows
    # The landmarks are those the chosen reference gives in the exact run's machinery.
    forced = mm.landmark(
        shapes, progress=False, reference="sampled", candidates=len(shapes), rounds=1
    )
    assert forced.reference == serial.reference


def test_sampled_search_improves_on_its_seed_sample(
    shapes: list[mm.Shape], serial: mm.Landmarks
) -> None:
    exact = _criterion(serial)
    assert serial.reference == min(exact, key=lambda r: (exact[r], r))
    improved = 0
    # Two candidates a round: with three, every seed's first round already held the best shape
    # of this set once the matching became pose invariant (the costs are more even).
    for seed in range(10):
        one = mm.landmark(
            shapes, progress=False, reference="sampled", candidates=2, rounds=1, seed=seed
        )
        more = mm.landmark(
            shapes, progress=False, reference="sampled", candidates=2, rounds=4, seed=seed
        )
        assert len(one.cost_rows) == 2
        assert set(one.cost_rows.tolist()) <= set(more.cost_rows.tolist())
        # Each pick is the best of the rows it computed, by the exact criterion.
        for lm in (one, more):
            crit = _criterion(lm)
            assert lm.reference == min(crit, key=lambda r: (crit[r], r))
            assert all(abs(crit[r] - exact[r]) <= 1e-12 * exact[r] for r in crit)
        assert exact[more.reference] <= exact[one.reference]
        improved += exact[more.reference] < exact[one.reference]
    assert improved > 0  # the local search does something on this set


def test_sampled_is_deterministic_by_seed(shapes: list[mm.Shape]) -> None:
    a = mm.landmark(shapes, progress=False, reference="sampled", candidates=2, seed=7)
    b = mm.landmark(shapes, progress=False, reference="sampled", candidates=2, seed=7)
    assert_same(a, b)
    seeds = {
        tuple(
            mm.landmark(
                shapes, progress=False, reference="sampled", candidates=2, rounds=1, seed=k
            ).cost_rows.tolist()
        )
        for k in range(6)
    }
    assert len(seeds) > 1  # the seed matters


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"reference": "nearest"}, "reference must be"),
        ({"reference": "sampled", "candidates": 0}, "candidates"),
        ({"reference": "sampled", "rounds": 0}, "rounds"),
        ({"reference": "sampled", "candidates": -1}, "candidates"),
        ({"block_size": 0}, "block_size"),
    ],
)
def test_bad_reference_parameters(
    shapes: list[mm.Shape], kwargs: dict[str, Any], message: str
) -> None:
    with pytest.raises(ValueError, match=message):
        mm.landmark(shapes[:3], progress=False, **kwargs)


def test_progress_counts_the_transfers_too(shapes: list[mm.Shape]) -> None:
    seen: list[tuple[int, int]] = []
    mm.landmark(shapes, progress=lambda d, t: seen.append((d, t)))
    s = len(shapes)
    assert seen[-1] == (s * (s - 1) + s - 1, s * (s - 1) + s - 1)
