"""Exception hierarchy and the numpy boundary: Python ecosystem conventions.

Invalid input is a ``ValueError`` (and a ``MedialmarkError``), a problem without a solution is an
``InfeasibleError``, and arrays of the wrong kind (strings, complex numbers, ...) are a
``TypeError`` before anything is converted.
"""

from __future__ import annotations

import pickle
import warnings
from collections.abc import Callable
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm
from medialmark import _core


def circle(r: float = 30.0, n: int = 200) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.stack([50 + r * np.cos(t), 50 + r * np.sin(t)], axis=1)


def disc(size: int = 64, r: float = 20.0) -> np.ndarray:
    yy, xx = np.mgrid[:size, :size]
    return (xx - size / 2) ** 2 + (yy - size / 2) ** 2 <= r * r


@pytest.fixture(scope="module")
def hands() -> list[mm.Shape]:
    return [mm.Shape.from_points(h) for h in mm.synthetic.hands(2, seed=0)]


# --- the hierarchy --------------------------------------------------------------------------


def test_hierarchy() -> None:
    assert issubclass(mm.MedialmarkError, Exception)
    assert not issubclass(mm.MedialmarkError, ValueError)
    assert issubclass(mm.InvalidInputError, mm.MedialmarkError)
    assert issubclass(mm.InvalidInputError, ValueError)
    for cls in (mm.DegenerateShapeError, mm.ImageReadError):
        assert issubclass(cls, mm.InvalidInputError)
        assert issubclass(cls, mm.MedialmarkError)
        assert issubclass(cls, ValueError)
    assert issubclass(mm.InfeasibleError, mm.MedialmarkError)
    assert not issubclass(mm.InfeasibleError, ValueError)


@pytest.mark.parametrize(
    "cls",
    [
        mm.MedialmarkError,
        mm.InvalidInputError,
        mm.DegenerateShapeError,
        mm.ImageReadError,
        mm.InfeasibleError,
    ],
)
def test_classes_are_public_documented_and_picklable(cls: type[Exception]) -> None:
    assert cls.__module__ == "medialmark"
    assert getattr(mm, cls.__name__) is cls
    assert getattr(_core, cls.__name__) is cls
    assert cls.__name__ in mm.__all__
    assert cls.__doc__
    # Exceptions cross process boundaries (executors) by pickle.
    back = pickle.loads(pickle.dumps(cls("shape 3: something")))
    assert type(back) is cls and str(back) == "shape 3: something"


def test_error_raised_by_the_core_is_the_exported_class() -> None:
    with pytest.raises(mm.DegenerateShapeError) as info:
        mm.Shape.from_mask(np.zeros((10, 10), bool))
    assert type(info.value) is mm.DegenerateShapeError
    assert isinstance(info.value, ValueError) and isinstance(info.value, mm.MedialmarkError)


# --- except ValueError catches invalid input -------------------------------------------------


@pytest.mark.parametrize(
    ("call", "cls", "message"),
    [
        (lambda: mm.Shape.from_points(circle(), samples=8), mm.InvalidInputError, "samples"),
        (lambda: mm.Shape.from_points(circle(), samples=-1), mm.InvalidInputError, "samples"),
        (lambda: mm.Shape.from_points(circle(), prune=0.9), mm.InvalidInputError, "prune"),
        (lambda: mm.Shape.from_points([[0, 0], [1, 0]]), mm.InvalidInputError, "3"),
        (
            lambda: mm.Shape.from_points([[0, 0], [1, np.nan], [0, 1]]),
            mm.InvalidInputError,
            "point 1",
        ),
        (
            lambda: mm.Shape.from_points([[0, 0], [1, 1], [2, 2]]),
            mm.DegenerateShapeError,
            "area",
        ),
        (lambda: mm.Shape.from_mask(disc(), threshold=np.nan), mm.InvalidInputError, "threshold"),
        (lambda: mm.Shape.from_mask(disc(), samples=3), mm.InvalidInputError, "samples"),
        (lambda: mm.Shape.from_mask(np.ones((8, 8), bool)), mm.DegenerateShapeError, "everywhere"),
        (lambda: mm.Shape.from_mask(np.zeros(10)), mm.InvalidInputError, "2-D"),
        (lambda: mm.Shape.from_points(circle()).gamma_samples(2.0), mm.InvalidInputError, "gamma"),
    ],
    ids=[
        "samples-8",
        "samples-negative",
        "prune",
        "two-points",
        "nan-point",
        "collinear",
        "threshold-nan",
        "mask-samples",
        "full-mask",
        "mask-1d",
        "gamma",
    ],
)
def test_shape_invalid_input_is_a_value_error(
    call: Callable[[], object], cls: type[Exception], message: str
) -> None:
    with pytest.raises(ValueError, match=message) as info:
        call()
    assert isinstance(info.value, cls)
    assert isinstance(info.value, mm.MedialmarkError)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"gamma": 0.0},
        {"gamma": 1.5},
        {"samples": -1},
        {"samples": 2},
        {"radial_bins": 0},
        {"r_inner": -1.0},
        {"dummy_cost": float("nan")},
        {"method": "Medial"},
    ],
    ids=lambda kw: next(iter(kw)) + "=" + str(next(iter(kw.values()))),
)
def test_match_and_landmark_bad_params_are_value_errors(
    hands: list[mm.Shape], kwargs: dict[str, object]
) -> None:
    a, b = hands
    name = next(iter(kwargs))
    with pytest.raises(ValueError, match=name):
        mm.match(a, b, **kwargs)
    # landmark has no descriptor knobs; its medial method checks a sample count per shape later.
    if name not in ("samples", "radial_bins", "r_inner") or kwargs == {"samples": -1}:
        with pytest.raises(ValueError, match=name):
            mm.landmark([a, b], **kwargs)


def test_match_and_landmark_core_errors_are_also_medialmark_errors(
    hands: list[mm.Shape],
) -> None:
    a, b = hands
    for call in (
        lambda: mm.match(a, b, gamma=0.0),
        lambda: mm.landmark([a, b], density=0),
        lambda: mm.landmark([a, b], gamma=1.5),
    ):
        with pytest.raises(mm.InvalidInputError):
            call()
    # The old spelling keeps working.
    with pytest.raises(mm.MedialmarkError) as info:
        mm.match(a, b, gamma=0.0)
    assert isinstance(info.value, ValueError)


def test_file_errors_are_value_errors_and_medialmark_errors(tmp_path: Path) -> None:
    junk = tmp_path / "junk.png"
    junk.write_bytes(b"not a png")
    with pytest.raises(ValueError, match=r"junk\.png") as info:
        mm.Shape.from_mask(junk)
    assert isinstance(info.value, mm.ImageReadError)
    from PIL import Image

    empty = tmp_path / "empty.png"
    Image.fromarray(np.zeros((16, 16), np.uint8)).save(empty)
    with pytest.raises(ValueError, match=r"empty\.png: mask has no foreground") as info2:
        mm.Shape.from_mask(empty)
    assert isinstance(info2.value, mm.DegenerateShapeError)
    with pytest.raises(FileNotFoundError):
        mm.Shape.from_mask(tmp_path / "missing.png")


# --- infeasible problems ---------------------------------------------------------------------


def test_infeasible_assignment() -> None:
    cost = np.array([[np.inf, np.inf], [1.0, 2.0]])
    with pytest.raises(mm.InfeasibleError, match="no feasible assignment") as info:
        _core.linear_assignment(cost)
    assert isinstance(info.value, mm.MedialmarkError)
    assert not isinstance(info.value, ValueError)


def test_nan_cost_is_invalid_input_not_infeasible() -> None:
    cost = np.array([[np.nan, 1.0], [1.0, 2.0]])
    with pytest.raises(ValueError, match="NaN") as info:
        _core.linear_assignment(cost)
    assert isinstance(info.value, mm.InvalidInputError)
    assert not isinstance(info.value, mm.InfeasibleError)


# --- the numpy boundary: dtypes --------------------------------------------------------------


@pytest.mark.parametrize(
    "points",
    [
        circle().astype(str),
        [["1", "2"], ["3", "4"], ["5", "0"]],
        circle().astype(np.bytes_),
        circle() + 1j,
        circle().astype(np.complex64),
        np.zeros((3, 2), "datetime64[s]"),
        np.zeros((3, 2), "timedelta64[s]"),
        np.array([[0, 0], [1, 0], ["a", 1]], object),
        np.array([[None, 1], [2, 3], [4, 5]], object),
        np.array([[0, 0], [1, 0], [0, 1j]], object),
    ],
    ids=[
        "str",
        "str-list",
        "bytes",
        "complex",
        "complex64",
        "datetime",
        "timedelta",
        "object-str",
        "object-none",
        "object-complex",
    ],
)
def test_points_of_the_wrong_kind_are_a_type_error(points: object) -> None:
    with pytest.raises(TypeError, match=r"points must hold real numbers"):
        mm.Shape.from_points(points)


def test_complex_points_are_refused_before_any_conversion() -> None:
    # Before issue 12 the imaginary part was dropped (a ComplexWarning at most).
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(TypeError, match="complex128"):
            mm.Shape.from_points(circle() + 0j)


def test_bool_array_as_points_points_to_from_mask() -> None:
    with pytest.raises(TypeError, match=r"bool array of shape \[64, 64\].*Shape\.from_mask"):
        mm.Shape.from_points(disc())


@pytest.mark.parametrize(
    "mask",
    [
        disc().astype(str),
        disc().astype(np.bytes_),
        disc().astype(complex),
        disc().astype(np.complex64),
        disc().astype("datetime64[s]"),
        np.zeros((8, 8), dtype=[("a", "i4"), ("b", "f4")]),
    ],
    ids=["str", "bytes", "complex", "complex64", "datetime", "structured"],
)
def test_masks_of_the_wrong_kind_are_a_type_error(mask: np.ndarray) -> None:
    with pytest.raises(TypeError, match=r"mask must hold bool, integer or float values"):
        mm.Shape.from_mask(mask)


def test_object_mask_with_none_is_a_type_error() -> None:
    m = np.where(disc(), 1, None).astype(object)
    with pytest.raises(TypeError, match=r"mask must hold real numbers.*None"):
        mm.Shape.from_mask(m)


# --- the numpy boundary: shapes --------------------------------------------------------------


@pytest.mark.parametrize(
    ("points", "received"),
    [
        (np.zeros(10), r"1-D array of shape \[10\]; a flat list of x, y values\? use \.reshape"),
        (np.zeros(7), r"1-D array of shape \[7\]$"),
        ([], r"1-D array of shape \[0\]$"),
        (5.0, r"0-D array of shape \[\]"),
        (np.zeros((3, 2, 2)), r"3-D array of shape \[3, 2, 2\]"),
        (np.zeros((5, 3)), r"2-D array of shape \[5, 3\]"),
    ],
    ids=["1-d-even", "1-d-odd", "empty", "scalar", "3-d", "3-columns"],
)
def test_points_of_the_wrong_shape_name_what_was_received(points: object, received: str) -> None:
    with pytest.raises(ValueError, match=r"points must have shape \(N, 2\), got a " + received):
        mm.Shape.from_points(points)


@pytest.mark.parametrize(
    ("mask", "received"),
    [(np.zeros(10), r"\[10\]"), (np.zeros((4, 4, 4)), r"\[4, 4, 4\]"), (3, r"\[\]")],
    ids=["1-d", "3-d", "scalar"],
)
def test_masks_of_the_wrong_shape_name_what_was_received(mask: object, received: str) -> None:
    with pytest.raises(mm.InvalidInputError, match=r"mask must be a 2-D array, got .*" + received):
        mm.Shape.from_mask(mask)


# --- good input is unchanged -----------------------------------------------------------------


@pytest.mark.parametrize(
    "convert",
    [
        lambda c: c,
        lambda c: c.tolist(),
        lambda c: [tuple(p) for p in c.tolist()],
        lambda c: c.astype(np.float32),
        lambda c: c.astype(np.float16).astype(np.float64),
        lambda c: np.round(c).astype(np.int64),
        lambda c: np.round(c).astype(np.int16),
        lambda c: np.round(c).astype(np.uint32),
        lambda c: np.round(c).astype(int).tolist(),
        lambda c: c.astype(object),
        lambda c: np.array([[Fraction(x).limit_denominator(1000) for x in r] for r in c], object),
        lambda c: np.asfortranarray(c),
        lambda c: c[::-1][::-1],
        lambda c: c.astype(">f8"),
    ],
    ids=[
        "float64",
        "list",
        "tuples",
        "float32",
        "float16",
        "int64",
        "int16",
        "uint32",
        "int-list",
        "object",
        "fractions",
        "fortran",
        "strided",
        "big-endian",
    ],
)
def test_good_points_are_accepted_as_before(convert: Callable[[np.ndarray], object]) -> None:
    c = np.round(circle(), 0)
    ref = mm.Shape.from_points(c)
    s = mm.Shape.from_points(convert(c))
    assert s.area == pytest.approx(ref.area, rel=1e-3)
    assert s.perimeter == pytest.approx(ref.perimeter, rel=1e-3)


@pytest.mark.parametrize(
    "convert",
    [
        lambda m: m,
        lambda m: m.tolist(),
        lambda m: m.astype(np.uint8) * 255,
        lambda m: m.astype(np.int8),
        lambda m: m.astype(np.uint64),
        lambda m: m.astype(np.float16),
        lambda m: m.astype(np.float32),
        lambda m: m.astype(">f8"),
        lambda m: m.astype(">i4"),
        lambda m: m.astype(object),
        lambda m: m.astype(int).astype(object),
        lambda m: np.asfortranarray(m),
    ],
    ids=[
        "bool",
        "list",
        "uint8",
        "int8",
        "uint64",
        "float16",
        "float32",
        "big-endian-f8",
        "big-endian-i4",
        "object-bool",
        "object-int",
        "fortran",
    ],
)
def test_good_masks_are_accepted_as_before(convert: Callable[[np.ndarray], object]) -> None:
    m = disc()
    ref = mm.Shape.from_mask(m)
    s = mm.Shape.from_mask(convert(m))
    assert s.area == pytest.approx(ref.area, rel=1e-9)


# ------------------------------------------------------------------------------------------
# The array arguments of the lower-level functions: the same boundary as points and masks
# ------------------------------------------------------------------------------------------

_TRIANGLE = [[0.0, 0.0], [4.0, 0.0], [0.0, 3.0]]


@pytest.mark.parametrize(
    ("call", "what"),
    [
        (lambda x: _core.linear_assignment(x), "cost"),
        (lambda x: _core.chi2_cost(x, np.ones((2, 2))), "a"),
        (lambda x: _core.chi2_cost(np.ones((2, 2)), x), "b"),
        (lambda x: _core.shape_context(x), "points"),
        (lambda x: _core.shape_context(_TRIANGLE, x), "queries"),
        (lambda x: mm.synthetic.rasterize(x, 8, 8), "polygon"),
    ],
    ids=[
        "linear_assignment",
        "chi2_cost a",
        "chi2_cost b",
        "shape_context",
        "queries",
        "rasterize",
    ],
)
@pytest.mark.parametrize(
    "bad",
    [
        np.array([["1", "2"], ["3", "4"]]),
        np.array([[1, 2], [3, 4]], dtype=complex),
        np.array([[True, False], [False, True]]),
        np.array([[1, None], [3, 4]], dtype=object),
    ],
    ids=["str", "complex", "bool", "object None"],
)
def test_matrix_arguments_of_the_wrong_kind_are_a_type_error(
    call: Callable[[object], object], what: str, bad: np.ndarray
) -> None:
    with pytest.raises(TypeError, match=rf"^{what} must hold real numbers"):
        call(bad)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: _core.linear_assignment([1.0, 2.0]), r"cost must be a matrix \(2-D\), got a 1-D"),
        (lambda: _core.chi2_cost(np.ones(3), np.ones((2, 3))), r"a must be a matrix \(2-D\)"),
        (lambda: _core.shape_context(_TRIANGLE, None, [[0.1]]), r"query_angles must be a vector"),
        (lambda: mm.synthetic.rasterize([0.0, 1.0, 2.0, 3.0], 8, 8), r"polygon must have shape"),
    ],
    ids=["linear_assignment", "chi2_cost", "shape_context angles", "rasterize"],
)
def test_arguments_of_the_wrong_dimension_are_a_value_error(
    call: Callable[[], object], message: str
) -> None:
    with pytest.raises(mm.InvalidInputError, match=message) as info:
        call()
    assert isinstance(info.value, ValueError)


def test_matrix_arguments_still_take_lists_and_ints() -> None:
    rows, cols, total = _core.linear_assignment([[1, 2], [3, 0]])
    assert list(rows) == [0, 1] and list(cols) == [0, 1] and total == 1.0
    assert _core.chi2_cost([[1, 0]], np.array([[0.5, 0.5]], np.float32)).shape == (1, 1)
    assert mm.synthetic.rasterize(np.array(_TRIANGLE) * 2, 8, 8).any()
