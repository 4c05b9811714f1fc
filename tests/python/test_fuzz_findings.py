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


# --------------------------------------------------------------------------------------------
# sizes that aborted the interpreter (run in a child, so a regression fails the test, not pytest)


def run_child(code: str) -> subprocess.CompletedProcess[str]:
    prelude = "import numpy as np, medialmark as mm\nfrom medialmark import _core\n"
    return subprocess.run(
        [sys.executable, "-c", prelude + code],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )


HANDS = "a, b = (mm.Shape.from_points(h) for h in mm.synthetic.hands(2, seed=0))\n"
CIRCLE = (
    "t = np.linspace(0, 2 * np.pi, 40, endpoint=False)\n"
    "circ = np.c_[np.cos(t), np.sin(t)] * 10 + 20\n"
)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (HANDS + "mm.match(a, b, radial_bins=10**6)", "`radial_bins`: must be at most 1024"),
        (HANDS + "mm.match(a, b, angular_bins=10**6)", "`angular_bins`: must be at most 1024"),
        (
            HANDS + "mm.match(a, b, radial_bins=200, angular_bins=200)",
            "radial_bins * angular_bins must be at most 16384, got 200 * 200 = 40000",
        ),
        (
            HANDS + "_core.landmark_shapes([a, b], _core.GroupwiseConfig(radial_bins=10**6))",
            "`radial_bins`: must be at most 1024",
        ),
        ("mm.synthetic.hands(10**12)", "`count`: must be at most 100000"),
        ("mm.synthetic.kidneys(10**12)", "`count`: must be at most 100000"),
        (
            CIRCLE + "mm.synthetic.rasterize(circ, 10**6, 10**6)",
            "a 1000000 x 1000000 image is too large",
        ),
        (
            CIRCLE + "mm.synthetic.rasterize(circ, 2**20, 2**12)",
            "width * height must be at most 2147483648 pixels",
        ),
        (CIRCLE + "mm.synthetic.rasterize(circ, 1, 2**40)", "`height`: must be at most 1048576"),
    ],
)
def test_huge_sizes_are_refused_by_name(call: str, message: str) -> None:
    *setup, last = call.splitlines()
    r = run_child(
        "\n".join(setup)
        + f"""
try:
    {last}
except mm.InvalidInputError as e:
    print("REFUSED:", e)
"""
    )
    assert r.returncode == 0, r.stderr[-2000:]
    assert "REFUSED:" in r.stdout and message in r.stdout, r.stdout
    assert r.stderr == ""


def test_huge_bins_in_shape_context_print_no_panic() -> None:
    # A caught panic ("capacity overflow") used to print its text and a backtrace on stderr
    # before the MedialmarkError.
    r = run_child(
        HANDS
        + """
try:
    _core.shape_context(a.contour[:50], radial_bins=2**62, angular_bins=1)
except mm.InvalidInputError as e:
    print("REFUSED:", e)
try:
    _core.landmark_shapes([a, b], _core.GroupwiseConfig(radial_bins=2**62, angular_bins=1))
except mm.InvalidInputError as e:
    print("REFUSED:", e)
"""
    )
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.count("`radial_bins`: must be at most 1024") == 2, r.stdout
    assert r.stderr == "", r.stderr


def test_bin_and_size_limits_themselves_work(hands: tuple[mm.Shape, mm.Shape]) -> None:
    a, b = hands
    ref = mm.match(a, b, radial_bins=1, angular_bins=1024, pose="fixed")
    assert len(ref) >= 3
    assert len(mm.synthetic.hands(0)) == 0
    assert mm.synthetic.rasterize([[0, 0], [3, 0], [0, 3]], 1, 4).shape == (4, 1)


# --------------------------------------------------------------------------------------------
# uint64 masks


@pytest.mark.parametrize("value", [1, 2**63 - 1, 2**63, 2**64 - 1])
def test_uint64_foreground_is_not_inverted(value: int) -> None:
    d = disc(64, 64, 20)
    ref = mm.Shape.from_mask(d)
    for order in ("<u8", ">u8"):
        m = d.astype(order) * np.array(value, dtype=order)
        s = mm.Shape.from_mask(m)
        assert s.area == ref.area
        assert mm.Shape.from_mask(m, threshold=0.5).area == ref.area
        if value < 2**63:
            assert mm.Shape.from_mask(m, label=value).area == ref.area


def test_uint64_label_beyond_int64_is_refused_with_a_hint() -> None:
    lab = np.ones((4, 4), np.uint64)
    with pytest.raises(mm.InvalidInputError, match=r"`label`: must be a 64-bit signed integer"):
        mm.Shape.from_mask(lab, label=2**63 + 5)


# --------------------------------------------------------------------------------------------
# density


@pytest.mark.parametrize("density", [2802037074487526828, 2**22 + 1, 2**63 - 1])
def test_huge_density_is_refused(hands: tuple[mm.Shape, mm.Shape], density: int) -> None:
    # 2802037074487526828 times the gamma-samples wrapped to a handful of candidates: a match of
    # 40 pairs instead of 158, silently.
    a, b = hands
    with pytest.raises(mm.InvalidInputError, match=r"`density`: must be at most 4194304"):
        mm.match(a, b, density=density)
    with pytest.raises(mm.InvalidInputError, match=r"`density`: must be at most 4194304"):
        mm.landmark([a, b], density=density)


# --------------------------------------------------------------------------------------------
# dtypes of outline files and landmark arrays


def outline() -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    return np.c_[np.cos(t), np.sin(t)] * 30


@pytest.mark.parametrize(
    ("make", "what"),
    [
        (lambda z: z + 1j * z[:, ::-1], "dtype complex128"),
        (lambda z: z > 0, "a bool array of shape (60, 2)"),
        (lambda z: z.astype(str), "dtype <U"),
    ],
    ids=["complex", "bool", "str"],
)
def test_npy_outlines_of_other_dtypes_are_refused(tmp_path: Path, make, what: str) -> None:
    f = tmp_path / "o.npy"
    np.save(f, make(outline()))
    for read in (mm.read_outline, mm.as_shape):
        with pytest.raises(ValueError, match="must hold real numbers") as e:
            read(f)
        assert str(e.value).startswith(str(f)) and what in str(e.value)


def test_npy_outlines_of_real_dtypes_still_work(tmp_path: Path) -> None:
    z = outline()
    ref = mm.Shape.from_points(z)
    for dtype in (np.float64, np.float32, np.int64, np.uint16):
        f = tmp_path / f"o_{np.dtype(dtype).name}.npy"
        np.save(f, (z + 40).astype(dtype))
        assert mm.as_shape(f).area == pytest.approx(
            mm.Shape.from_points((z + 40).astype(dtype)).area
        )
    assert ref.area > 0


@pytest.mark.parametrize(
    ("make", "what"),
    [
        (lambda p: p + 1j, "dtype complex128"),
        (lambda p: p > 0, "a bool array of shape (6, 10, 2)"),
        (lambda p: p.astype(str), "dtype <U"),
        (lambda p: p.astype(object) * 1j, "element 0 is"),
    ],
    ids=["complex", "bool", "str", "object-complex"],
)
def test_model_inputs_of_other_dtypes_are_refused(make, what: str) -> None:
    p = np.random.default_rng(0).normal(size=(6, 10, 2))
    with pytest.raises(TypeError, match="points must hold real numbers") as e:
        mm.ShapeModel.fit(make(p))
    assert what in str(e.value)


def test_model_inputs_of_real_dtypes_still_work() -> None:
    p = np.random.default_rng(0).normal(size=(6, 10, 2))
    ref = mm.ShapeModel.fit(p)
    np.testing.assert_array_equal(mm.ShapeModel.fit(p.astype(object)).variances, ref.variances)
    assert len(mm.ShapeModel.fit((p * 100).astype(np.int32)).variances) > 0


# --------------------------------------------------------------------------------------------
# chi2_cost


@pytest.mark.parametrize(
    ("a", "message"),
    [
        (np.full((3, 60), np.nan), "a: histogram 0, bin 0 is NaN"),
        (-np.ones((3, 60)), "a: histogram 0, bin 0 is -1"),
        (np.r_[np.ones((2, 60)), [[1.0] * 59 + [np.inf]]], "a: histogram 2, bin 59 is inf"),
    ],
)
def test_chi2_cost_refuses_nan_and_negative_histograms(a: np.ndarray, message: str) -> None:
    with pytest.raises(mm.InvalidInputError, match="histograms must hold finite, non-negative"):
        _core.chi2_cost(a, np.ones((3, 60)))
    with pytest.raises(mm.InvalidInputError) as e:
        _core.chi2_cost(a, np.ones((3, 60)))
    assert message in str(e.value)
    with pytest.raises(mm.InvalidInputError, match="b: histogram"):
        _core.chi2_cost(np.ones((3, 60)), a)


def test_chi2_cost_of_valid_histograms_is_unchanged() -> None:
    h = np.random.default_rng(1).random((4, 60))
    c = _core.chi2_cost(h, h[::-1])
    assert c.shape == (4, 4) and np.all(np.diag(c[:, ::-1]) == 0)
    assert _core.chi2_cost(np.zeros((2, 60)), np.zeros((1, 60))).tolist() == [[0.0], [0.0]]


# --------------------------------------------------------------------------------------------
# clearer messages


def test_synthetic_count_and_seed_are_named() -> None:
    with pytest.raises(mm.InvalidInputError, match=r"`count`: must be a non-negative integer"):
        mm.synthetic.hands(-1)
    with pytest.raises(mm.InvalidInputError, match=r"`seed`: must be an integer from 0 to 2\*\*64"):
        mm.synthetic.kidneys(2, seed=-1)
    with pytest.raises(mm.InvalidInputError, match=r"`seed`: .* got 18446744073709551616"):
        mm.synthetic.hands(2, seed=2**64)
    assert len(mm.synthetic.hands(1, seed=2**64 - 1)) == 1


def test_specificity_seed_and_identical_shapes() -> None:
    p = np.random.default_rng(0).normal(size=(6, 10, 2))
    with pytest.raises(ValueError, match="seed must be a non-negative integer, got -1"):
        mm.specificity(p, seed=-1)
    same = np.tile(np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float), (5, 1, 1))
    with pytest.raises(ValueError, match="the 5 shapes have no variation once aligned"):
        mm.specificity(same)


def test_sliver_polygon_says_why_it_has_two_points() -> None:
    with pytest.raises(mm.DegenerateShapeError, match="count as one: the polygon is a sliver"):
        mm.Shape.from_points([[0, 0], [1e9, 0], [1e9, 1e-6]])


@pytest.mark.parametrize(
    ("x", "what"),
    [(3, "int 3"), (None, "NoneType None"), (b"/tmp/x.png", "bytes b'/tmp/x.png'")],
)
def test_non_arrays_are_named(hands: tuple[mm.Shape, mm.Shape], x: object, what: str) -> None:
    with pytest.raises(mm.InvalidInputError, match="mask must be a 2-D array, got") as e:
        mm.Shape.from_mask(x)
    assert what in str(e.value)
    with pytest.raises(mm.InvalidInputError) as e:
        mm.match(x, hands[0])  # type: ignore[arg-type]
    text = str(e.value)
    assert "a Shape, an (N, 2) outline array" in text or "as bytes" in text, text
