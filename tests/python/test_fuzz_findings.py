"""Bad inputs found by a fuzzing pass (QA), each with the outcome it now has.

Memory layouts that were read wrongly, sizes that aborted the interpreter, a caught panic that
still printed its text, unsigned values that wrapped, an overflowing ``density``, dtypes that
were converted silently and histograms that gave a cost of 0. The catalogue is in
docs/robustness.md (section "Python").
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm
from medialmark import _core


def disc(h: int = 40, w: int = 60, r: float = 15.0) -> np.ndarray:
    yy, xx = np.mgrid[:h, :w]
    return (xx - 30) ** 2 + (yy - 20) ** 2 < r * r


@pytest.fixture(scope="module")
def hands() -> tuple[mm.Shape, mm.Shape]:
    a, b = (mm.Shape.from_points(h) for h in mm.synthetic.hands(2, seed=0))
    return a, b


# --------------------------------------------------------------------------------------------
# memory layout of masks


@pytest.mark.parametrize("dtype", [bool, np.uint8, np.uint16, np.int32, np.int64, np.float64])
@pytest.mark.parametrize(
    "layout",
    [
        np.asfortranarray,
        lambda m: m.T.copy().T,
        lambda m: np.ascontiguousarray(m[:, ::-1])[:, ::-1],
        lambda m: np.repeat(m, 2, axis=1)[:, ::2],
    ],
    ids=["fortran", "transposed-copy", "negative-stride", "strided"],
)
def test_mask_memory_layout_does_not_change_the_shape(dtype: type, layout) -> None:
    m = disc().astype(dtype)
    a = mm.Shape.from_mask(m)
    other = layout(m)
    assert not other.flags.c_contiguous or other is m
    b = mm.Shape.from_mask(other)
    assert b.area == a.area
    np.testing.assert_array_equal(b.contour, a.contour)


def test_fortran_masks_in_landmark() -> None:
    m = disc()
    lm = mm.landmark([m, m.T.copy().T, np.asfortranarray(m)])
    areas = [s.area for s in lm.shapes]
    assert areas[1] == areas[0] and areas[2] == areas[0]
