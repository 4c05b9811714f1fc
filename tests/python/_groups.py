"""Shared by test_executors.py and test_reference_choice.py: one group of shapes, one equality."""

from __future__ import annotations

import numpy as np

import medialmark as mm


def hands_and_kidneys() -> list[mm.Shape]:
    """Seven synthetic hands and seven kidneys."""
    polys = mm.synthetic.hands(7, seed=4) + mm.synthetic.kidneys(7, seed=4)
    return [mm.Shape.from_points(p) for p in polys]


def assert_same(a: mm.Landmarks, b: mm.Landmarks) -> None:
    """The two results are equal bit for bit."""
    assert a.reference == b.reference
    np.testing.assert_array_equal(a.cost_rows, b.cost_rows)
    assert a.points.tobytes() == b.points.tobytes()
    assert a.costs.tobytes() == b.costs.tobytes()
    np.testing.assert_array_equal(a.matched, b.matched)
