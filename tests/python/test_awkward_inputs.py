"""A catalogue of bad and awkward inputs (Python side), each with its expected outcome.

Cases already in test_shape.py / test_match.py / test_landmark.py are not repeated here (empty,
full, (0, 0) and 3-D masks, one pixel and one horizontal line, one speck + one hole, a mask
touching every border, a diagonal bridge, missing / text / truncated PNG, 2-point, NaN, inf,
collinear and bow-tie polygons, gamma 0 / 1 / -1 / NaN for ``gamma_samples``, samples=3, an
unknown method and a negative dummy_cost). The catalogue itself is in docs/robustness.md
(section "Python").

The bugs these tests found (file names missing from errors, LFS = 0 on convex polygons, negative
counts, unbounded smoothing) are fixed; each test now guards its fix.
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm

PIL = pytest.importorskip("PIL")
from PIL import Image  # noqa: E402

from .test_shape import circle  # noqa: E402


def star(n: int = 800, k: int = 7, r0: float = 50.0, r1: float = 20.0) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = r0 + r1 * np.cos(k * t)
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)


def disc(h: int = 100, w: int = 120, r: float = 30.0) -> np.ndarray:
    yy, xx = np.mgrid[:h, :w]
    return (xx - w / 2) ** 2 + (yy - h / 2) ** 2 <= r * r


DISC_AREA = math.pi * 30**2


@pytest.fixture(scope="module")
def hand() -> mm.Shape:
    return mm.Shape.from_points(mm.synthetic.hands(1, seed=0)[0])


@pytest.fixture(scope="module")
def hand2() -> mm.Shape:
    return mm.Shape.from_points(mm.synthetic.hands(2, seed=0)[1])


# --------------------------------------------------------------------------------------------
# masks (arrays)
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "mask",
    [np.zeros((0, 5), bool), np.zeros((5, 0), np.uint8), np.zeros((0,), bool)],
    ids=["0x5", "5x0", "1-D empty"],
)
def test_zero_size_masks(mask: np.ndarray) -> None:
    with pytest.raises(ValueError, match=r"empty|2-D"):
        mm.Shape.from_mask(mask)


def test_one_by_one_masks() -> None:
    with pytest.raises(mm.DegenerateShapeError, match="foreground everywhere"):
        mm.Shape.from_mask(np.ones((1, 1), bool))
    with pytest.raises(mm.DegenerateShapeError, match="no foreground"):
        mm.Shape.from_mask(np.zeros((1, 1), bool))


@pytest.mark.parametrize("kind", ["vertical", "diagonal", "one-row image", "two wide"])
def test_thin_masks_give_a_thin_shape(kind: str) -> None:
    if kind == "one-row image":
        m = np.zeros((1, 2000), bool)
        m[0, 10:20] = True
    else:
        m = np.zeros((30, 30), bool)
        if kind == "vertical":
            m[2:28, 15] = True
        elif kind == "diagonal":
            m[np.arange(3, 27), np.arange(3, 27)] = True  # 8-connected only
        else:
            m[10:12, 2:28] = True
    s = mm.Shape.from_mask(m)
    assert 0 < s.area < m.sum() + 1
    assert np.all(np.isfinite(s.lfs)) and np.all(s.lfs > 0)
    assert len(s.gamma_samples()) >= 3
    # A stick has two ends.
    assert len(s.medial_axis.endings) == 2


def test_many_components_keep_the_largest_and_say_so() -> None:
    m = np.zeros((60, 60), bool)
    for i in range(5):
        for j in range(5):
            size = 8 if (i, j) == (2, 2) else 5
            m[2 + 12 * i : 2 + 12 * i + size, 2 + 12 * j : 2 + 12 * j + size] = True
    with pytest.warns(UserWarning, match="dropped 24 smaller ones of 25, 25"):
        s = mm.Shape.from_mask(m)
    assert s.dropped_components == [25] * 24
    cx, cy = s.contour.mean(axis=0)
    assert 26 <= cx <= 33 and 26 <= cy <= 33  # the big middle square


def test_equal_components_tie_is_deterministic() -> None:
    m = np.zeros((40, 40), bool)
    m[20:30, 20:30] = True
    m[5:15, 5:15] = True
    results = []
    for _ in range(2):
        with pytest.warns(UserWarning, match="dropped 1 smaller one of 100 pixels"):
            results.append(mm.Shape.from_mask(m).contour)
    np.testing.assert_array_equal(results[0], results[1])
    assert np.all(results[0] < 16)  # the first in row-major order


def test_ring_and_several_holes_are_filled() -> None:
    yy, xx = np.mgrid[:80, :80]
    r = np.hypot(xx - 40, yy - 40)
    ring = (r < 30) & (r > 20)
    s = mm.Shape.from_mask(ring)
    assert s.area == pytest.approx(math.pi * 30**2, rel=0.03)
    swiss = r < 30
    for cx, cy in ((30, 30), (50, 30), (40, 50)):
        swiss &= np.hypot(xx - cx, yy - cy) > 4
    assert mm.Shape.from_mask(swiss).area == pytest.approx(s.area, rel=1e-9)


def test_nan_and_inf_pixels() -> None:
    m = np.zeros((20, 20))
    m[5:15, 5:15] = 1.0
    m[0, 3] = np.nan
    with pytest.raises(ValueError, match=r"pixel \(x=3, y=0\) is NaN"):
        mm.Shape.from_mask(m)
    m[0, 3] = np.inf
    with pytest.raises(ValueError, match=r"pixel \(x=3, y=0\) is infinite"):
        mm.Shape.from_mask(m)
    with pytest.warns(UserWarning, match="dropped 1 smaller one of 1 pixels"):
        s = mm.Shape.from_mask(m, threshold=0.5)  # an explicit threshold accepts inf
    assert s.area == pytest.approx(100, rel=0.1)


@pytest.mark.parametrize(
    ("kwargs", "exc", "message"),
    [
        ({"threshold": float("nan")}, ValueError, "threshold"),
        ({"threshold": float("inf")}, ValueError, "threshold"),
        ({"threshold": 1e300}, mm.DegenerateShapeError, "no foreground"),
        ({"threshold": -1e300}, mm.DegenerateShapeError, "foreground everywhere"),
        ({"threshold": 0.5, "label": 1}, ValueError, "either `label` or `threshold`"),
        ({"label": 8}, mm.DegenerateShapeError, "no foreground"),
        ({"label": -1}, mm.DegenerateShapeError, "no foreground"),
        ({"label": 7.5}, TypeError, "integer"),
    ],
    ids=["thr-nan", "thr-inf", "thr-huge", "thr-minus-huge", "both", "absent", "neg", "float"],
)
def test_threshold_and_label_limits(kwargs: dict, exc: type[Exception], message: str) -> None:
    lab = np.zeros((40, 40), np.int32)
    lab[5:35, 5:35] = 7
    with pytest.raises(exc, match=message):
        mm.Shape.from_mask(lab, **kwargs)


def test_colour_arrays_are_not_masks() -> None:
    rgb = np.zeros((30, 30, 3), np.uint8)
    with pytest.raises(ValueError, match=r"2-D array, got an array of shape \[30, 30, 3\]"):
        mm.Shape.from_mask(rgb)


# --------------------------------------------------------------------------------------------
# image files
# --------------------------------------------------------------------------------------------


def test_uint16_png_and_label_picking(tmp_path: Path) -> None:
    d = disc()
    p = tmp_path / "u16.png"
    Image.fromarray((d * 40000).astype(np.uint16)).save(p)
    with Image.open(p) as im:
        assert im.mode == "I;16"  # really a 16-bit file
    assert mm.Shape.from_mask(p).area == pytest.approx(DISC_AREA, rel=0.03)
    lab = np.zeros(d.shape, np.uint16)
    lab[d] = 300
    yy, xx = np.mgrid[: d.shape[0], : d.shape[1]]
    sq = (abs(xx - 12) < 10) & (abs(yy - 12) < 10)
    lab[sq] = 7
    q = tmp_path / "labels16.png"
    Image.fromarray(lab).save(q)
    assert mm.Shape.from_mask(q, label=300).area == pytest.approx(DISC_AREA, rel=0.03)
    assert mm.Shape.from_mask(q, label=7).area == pytest.approx(19 * 19, rel=0.05)
    # Three values: Otsu puts 7 with the background; no component is dropped, so no warning.
    assert mm.Shape.from_mask(q).area == pytest.approx(DISC_AREA, rel=0.03)
    with pytest.raises(mm.DegenerateShapeError, match="no foreground"):
        mm.Shape.from_mask(q, label=70000)


def _palette_image(d: np.ndarray, palette: list[int]) -> Image.Image:
    im = Image.new("P", (d.shape[1], d.shape[0]))
    im.putpalette(palette + [0] * (768 - len(palette)))
    im.putdata(list(d.astype(np.uint8).ravel()))
    return im


@pytest.mark.parametrize(
    "kind",
    [
        "rgba-alpha",
        "rgba-opaque",
        "rgb",
        "la",
        "bilevel",
        "palette-png",
        "palette-gif",
        "palette-gif-transparent",
        "bmp",
        "tiff",
    ],
)
def test_colour_alpha_and_palette_files(tmp_path: Path, kind: str) -> None:
    d = disc()
    h, w = d.shape
    if kind == "rgba-alpha":  # one-colour sprite on a transparent background
        a = np.zeros((h, w, 4), np.uint8)
        a[..., :3] = 255
        a[..., 3] = d * 255
        im, name = Image.fromarray(a, "RGBA"), "x.png"
    elif kind == "rgba-opaque":
        a = np.zeros((h, w, 4), np.uint8)
        a[..., 3] = 255
        a[d, :3] = 255
        im, name = Image.fromarray(a, "RGBA"), "x.png"
    elif kind == "rgb":
        a = np.zeros((h, w, 3), np.uint8)
        a[d] = [200, 30, 30]
        im, name = Image.fromarray(a), "x.png"
    elif kind == "la":
        im, name = Image.fromarray(d.astype(np.uint8) * 255).convert("LA"), "x.png"
    elif kind == "bilevel":
        im, name = Image.fromarray(d), "x.png"
    elif kind.startswith("palette"):
        im = _palette_image(d, [0, 0, 0, 255, 0, 0])
        name = "x.png" if kind == "palette-png" else "x.gif"
    elif kind == "bmp":
        im, name = Image.fromarray(d.astype(np.uint8) * 255), "x.bmp"
    else:
        im, name = Image.fromarray(d.astype(np.uint8) * 255), "x.tif"
    p = tmp_path / name
    if kind == "palette-gif-transparent":
        im.save(p, transparency=0)
    else:
        im.save(p)
    if kind in ("rgb", "palette-png", "palette-gif"):
        # Colour with no transparent pixel is a photograph: refused unless thresholded.
        with pytest.raises(mm.ImageReadError, match="a colour image"):
            mm.Shape.from_mask(p)
        assert mm.Shape.from_mask(p, threshold=10).area == pytest.approx(DISC_AREA, rel=0.03)
        return
    assert mm.Shape.from_mask(p).area == pytest.approx(DISC_AREA, rel=0.03)


def test_dark_object_palette_needs_invert(tmp_path: Path) -> None:
    d = disc()
    p = tmp_path / "inv.png"
    _palette_image(d, [255, 255, 255, 0, 0, 0]).save(p)  # index 1 (the disc) is black
    s = mm.Shape.from_mask(p)
    assert s.area > 2 * DISC_AREA  # the white background is the brighter "object"
    assert mm.Shape.from_mask(p, invert=True).area == pytest.approx(DISC_AREA, rel=0.03)


@pytest.mark.parametrize(
    ("name", "content", "exc", "message"),
    [
        ("empty.png", b"", mm.ImageReadError, "empty.png"),
        ("junk.gif", b"GIF89a garbage", mm.ImageReadError, "junk.gif"),
        ("noext", b"hello", mm.ImageReadError, "noext"),
        ("pdf.png", b"%PDF-1.4\n%\xe2\xe3\n", mm.ImageReadError, "pdf.png"),
    ],
)
def test_non_image_files(
    tmp_path: Path, name: str, content: bytes, exc: type[Exception], message: str
) -> None:
    p = tmp_path / name
    p.write_bytes(content)
    with pytest.raises(exc, match=message):
        mm.as_shape(p)


def test_float_tiff_and_directory_are_named(tmp_path: Path) -> None:
    p = tmp_path / "f32.tif"
    Image.fromarray(disc().astype(np.float32)).save(p)
    with pytest.raises(mm.ImageReadError, match=r"f32\.tif"):
        mm.Shape.from_mask(p)
    with pytest.raises(IsADirectoryError, match=re.escape(str(tmp_path))):
        mm.Shape.from_mask(tmp_path)


def test_degenerate_mask_file_error_names_the_file(tmp_path: Path) -> None:
    p = tmp_path / "blank_mask.png"
    Image.fromarray(np.zeros((20, 20), np.uint8)).save(p)
    with pytest.raises(mm.DegenerateShapeError, match=r"blank_mask\.png"):
        mm.Shape.from_mask(p)


# --------------------------------------------------------------------------------------------
# outline files
# --------------------------------------------------------------------------------------------


def test_outline_file_errors_that_name_the_file(tmp_path: Path) -> None:
    p = tmp_path / "three_cols.csv"
    p.write_text("1,2,3\n3,4,5\n")
    with pytest.raises(ValueError, match=r"three_cols\.csv"):
        mm.as_shape(p)
    q = tmp_path / "words.csv"
    q.write_text("x,y\n1,2\nfoo,bar\n")
    with pytest.raises(ValueError, match=r"words.csv:3"):
        mm.as_shape(q)
    r = tmp_path / "png_in_disguise.csv"
    Image.fromarray(disc().astype(np.uint8) * 255).save(r, format="PNG")
    with pytest.raises(ValueError, match=r"png_in_disguise\.csv"):
        mm.as_shape(r)


@pytest.mark.parametrize(
    ("name", "content"),
    [
        ("two_points.csv", "1,2\n3,4\n"),
        ("nan_point.csv", "0,0\n10,0\nnan,10\n0,10\n"),
        ("empty.csv", ""),
        ("ragged.csv", "1,2\n3,4,5\n5,6\n"),
        ("garbage.npy", "\x93NUMPY garbage"),
    ],
)
def test_outline_file_errors_name_the_file(tmp_path: Path, name: str, content: str) -> None:
    p = tmp_path / name
    p.write_text(content, encoding="latin-1")
    with pytest.raises(ValueError, match=name.replace(".", r"\.")):
        mm.as_shape(p)


# --------------------------------------------------------------------------------------------
# polygons
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("points", "exc", "message"),
    [
        (circle(1e300), ValueError, r"point 0 .* larger than 1e12"),
        (circle(1.0, center=(1e300, 0.0)), ValueError, "larger than 1e12"),
        (circle(1.0, center=(1e15, 0.0)), ValueError, "rescale"),
        (circle(1e-300), mm.DegenerateShapeError, "distinct points"),
        (np.zeros((10, 2)), mm.DegenerateShapeError, "1 distinct points"),
        (np.zeros((0, 2)), ValueError, "0 points"),
        (np.array([[0, 0], [1, 0], [2, 0], [1, 0]], float), mm.DegenerateShapeError, "area"),
        (
            np.array([[0, 0], [2, 0], [1, 1], [2, 2], [0, 2], [1, 1]], float),
            mm.DegenerateShapeError,
            "self-intersecting",
        ),
        (
            np.array([[0, 0], [4, 0], [4, 2], [2, 2], [2, 0], [1, 0], [1, -2], [0, -2]], float),
            mm.DegenerateShapeError,
            "self-intersecting",
        ),
        (np.array([[0, 0], [1, 0], ["a", 1]], object), TypeError, "real numbers.*'a'"),
    ],
    ids=[
        "1e300",
        "1e300-offset",
        "1e15-offset",
        "1e-300",
        "one-point-repeated",
        "empty",
        "collinear-back-forth",
        "touching-vertex",
        "overlapping-edge",
        "strings",
    ],
)
def test_awkward_polygons(points: np.ndarray, exc: type[Exception], message: str) -> None:
    with pytest.raises(exc, match=message):
        mm.Shape.from_points(points)


def test_empty_list_polygon() -> None:
    with pytest.raises(ValueError, match=r"\(N, 2\)|0 points"):
        mm.Shape.from_points([])


CONVEX = {
    "triangle": [[0, 0], [100, 0], [50, 80]],
    "equilateral": [[0, 0], [100, 0], [50, 86.6025]],
    "pentagon": [[50 * math.cos(a), 50 * math.sin(a)] for a in np.arange(5) * 2 * math.pi / 5],
    "hexagon": [[50 * math.cos(a), 50 * math.sin(a)] for a in np.arange(6) * 2 * math.pi / 6],
}


@pytest.mark.parametrize("name", sorted(CONVEX))
def test_convex_polygon_has_no_exterior_axis(name: str) -> None:
    s = mm.Shape.from_points(np.array(CONVEX[name], float))
    assert len(s.exterior_axis.vertices) == 0
    assert s.lfs.min() > 1e-3 * s.perimeter / len(s)


def test_three_point_triangle_can_be_sampled_and_matched() -> None:
    tri = mm.Shape.from_points(np.array(CONVEX["triangle"], float))
    assert len(tri.gamma_samples()) >= 3
    assert len(mm.match(tri, tri)) >= 3


def test_usable_awkward_polygons() -> None:
    sq = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    assert mm.Shape.from_points(sq[:3]).area == pytest.approx(50.0)  # 3 points
    # duplicated vertices (each repeated 3 times) are the same square
    dup = mm.Shape.from_points(np.repeat(sq, 3, axis=0))
    np.testing.assert_allclose(dup.contour, mm.Shape.from_points(sq).contour, atol=1e-9)
    assert mm.Shape.from_points(sq.astype(np.int64)).area == pytest.approx(100.0)
    far = mm.Shape.from_points(circle(1.0, center=(1e8, 0.0)))  # big offset, still accurate
    assert far.area == pytest.approx(math.pi, rel=1e-3)
    # collinear points along the edges are harmless
    t = np.linspace(0, 1, 50, endpoint=False)[:, None]
    edges = np.vstack([sq[i] + t * (sq[(i + 1) % 4] - sq[i]) for i in range(4)])
    assert mm.Shape.from_points(edges).area == pytest.approx(100.0, rel=1e-6)


def test_million_point_polygon_is_fast() -> None:
    t0 = time.perf_counter()
    s = mm.Shape.from_points(star(1_000_000, k=5))
    elapsed = time.perf_counter() - t0
    assert len(s.medial_axis.endings) == 5
    assert elapsed < 30, elapsed  # measured ~0.5 s; generous for slow CI


# --------------------------------------------------------------------------------------------
# shape parameters
# --------------------------------------------------------------------------------------------


def test_shape_parameter_limits() -> None:
    c = circle(30)
    assert len(mm.Shape.from_points(c, samples=16)) == 16
    for bad in (0, 15, (1 << 22) + 1):
        with pytest.raises(ValueError, match="samples"):
            mm.Shape.from_points(c, samples=bad)
    with pytest.raises(TypeError):
        mm.Shape.from_points(c, samples=1.5)  # type: ignore[arg-type]
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="smoothing"):
            mm.Shape.from_points(c, smoothing=bad)
    assert mm.Shape.from_points(c, smoothing=0.0).area == pytest.approx(
        mm.Shape.from_points(c).area
    )
    for bad in (-1.0, float("nan"), float("inf"), 0.5000001, 1.0):
        with pytest.raises(ValueError, match="prune"):
            mm.Shape.from_points(c, prune=bad)
    assert len(mm.Shape.from_points(star(), prune=0.5).medial_axis.endings) <= len(
        mm.Shape.from_points(star(), prune=0.0).medial_axis.endings
    )


@pytest.mark.parametrize("which", ["shape-samples", "match-samples", "radial_bins", "density"])
def test_negative_counts_raise_value_error(hand: mm.Shape, which: str) -> None:
    name = {"shape-samples": "samples", "match-samples": "samples"}.get(which, which)
    calls = {
        "shape-samples": lambda: mm.Shape.from_points(circle(30), samples=-1),
        "density": lambda: mm.landmark([hand, hand], density=-1),
        "match-samples": lambda: mm.match(hand, hand, samples=-1),
        "radial_bins": lambda: mm.match(hand, hand, radial_bins=-1),
    }
    with pytest.raises(ValueError, match=name):
        calls[which]()


def test_smoothing_wider_than_the_shape_is_refused_by_name() -> None:
    with pytest.raises(ValueError, match=r"`smoothing`.*perimeter / 20"):
        mm.Shape.from_points(circle(30), smoothing=100.0)


_HUGE_SMOOTHING = """
import numpy as np, medialmark as mm
t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
try:
    mm.Shape.from_points(np.stack([30 * np.cos(t), 30 * np.sin(t)], 1), smoothing=1e9)
except ValueError as e:
    assert "smoothing" in str(e)
else:
    raise SystemExit("no error")
"""


def test_huge_smoothing_fails_fast() -> None:
    try:
        subprocess.run([sys.executable, "-c", _HUGE_SMOOTHING], timeout=5, check=True)
    except subprocess.TimeoutExpired:
        pytest.fail("smoothing=1e9 did not finish within 5 s")


# --------------------------------------------------------------------------------------------
# matching and groupwise parameters
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("gamma", [0.0, 1.0, -0.5, float("nan"), 1.5, float("inf")])
def test_gamma_out_of_range_in_match_and_landmark(
    hand: mm.Shape, hand2: mm.Shape, gamma: float
) -> None:
    with pytest.raises(ValueError, match=r"gamma.*\(0, 1\)"):
        mm.match(hand, hand2, gamma=gamma)
    with pytest.raises(ValueError, match="gamma"):
        mm.landmark([hand, hand2], gamma=gamma)
    with pytest.raises(ValueError, match="gamma"):
        hand.gamma_samples(gamma)


def test_gamma_at_the_edges_of_the_range(hand: mm.Shape, hand2: mm.Shape) -> None:
    assert len(hand.gamma_samples(1e-6)) == len(hand)  # every contour point
    m = mm.match(hand, hand2, gamma=0.999)
    assert 3 <= len(m) <= len(hand.gamma_samples(0.999))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"radial_bins": 0}, "radial_bins"),
        ({"angular_bins": 0}, "angular_bins"),
        ({"r_inner": 2.0}, "r_outer.*> r_inner"),
        ({"r_inner": 3.0}, "r_outer.*> r_inner"),
        ({"r_inner": 0.0}, "r_inner"),
        ({"r_inner": -1.0}, "r_inner"),
        ({"r_inner": float("nan")}, "r_inner"),
        ({"r_outer": float("inf")}, "r_outer"),
        ({"dummy_cost": float("nan")}, "dummy_cost"),
        ({"samples": 1}, "at least 3 samples"),
        ({"samples": 2}, "at least 3 samples"),
        ({"method": "Medial"}, "must be 'medial'"),
        ({"method": "shape-context"}, "must be 'medial'"),
        ({"method": ""}, "must be 'medial'"),
    ],
)
@pytest.mark.parametrize("method", ["medial", "shape_context", "arclength"])
def test_match_parameter_limits(
    hand: mm.Shape, hand2: mm.Shape, kwargs: dict, message: str, method: str
) -> None:
    kw = {"method": method, **kwargs}
    with pytest.raises(ValueError, match=message):
        mm.match(hand, hand2, **kw)


@pytest.mark.parametrize("samples", [0, 10**6])
def test_match_samples_message_names_samples(hand: mm.Shape, hand2: mm.Shape, samples: int) -> None:
    with pytest.raises(ValueError, match="`samples`"):
        mm.match(hand, hand2, method="arclength", samples=samples)


@pytest.mark.parametrize("method", ["medial", "shape_context", "arclength"])
def test_match_parameters_at_their_limits_work(
    hand: mm.Shape, hand2: mm.Shape, method: str
) -> None:
    assert len(mm.match(hand, hand2, method=method, samples=3)) == 3
    assert len(mm.match(hand, hand2, method=method, samples=len(hand))) >= 3
    for cost in (0.0, float("inf"), 1e9):
        m = mm.match(hand, hand2, method=method, dummy_cost=cost)
        assert len(m) >= 3 and math.isfinite(m.cost)
    m = mm.match(hand, hand2, method=method, radial_bins=1, angular_bins=1)
    assert len(m) >= 3
    m = mm.match(hand, hand2, method=method, r_inner=1e-9, r_outer=1e9)
    assert len(m) >= 3


def test_landmark_parameter_limits(hand: mm.Shape, hand2: mm.Shape) -> None:
    with pytest.raises(ValueError, match="density"):
        mm.landmark([hand, hand2], density=0)
    with pytest.raises(ValueError, match="must be 'medial'"):
        mm.landmark([hand, hand2], method="x")
    a = mm.landmark([hand, hand2], density=1)
    b = mm.landmark([hand, hand2], density=1000)
    assert a.points.shape == b.points.shape
    with pytest.raises(ValueError, match="at least 3 samples"):
        mm.landmark([hand, hand2], method="arclength", samples=2)
    assert mm.landmark([hand, hand2], method="arclength", samples=3).points.shape == (2, 3, 2)


# --------------------------------------------------------------------------------------------
# shapes without medial-axis endings, and very different ending counts
# --------------------------------------------------------------------------------------------


def _check_sensible(m: mm.Correspondence, a: mm.Shape, b: mm.Shape) -> None:
    k = len(m)
    assert k >= 3
    assert k <= min(len(m.samples_a), len(m.samples_b))
    assert np.all(np.diff(m.pairs[:, 0]) > 0)  # a's curve order
    assert len(np.unique(m.pairs[:, 1])) == k  # one-to-one
    # b's side is in cyclic order too: at most one wrap-around
    j = m.pairs[:, 1]
    assert int(np.sum(np.diff(np.r_[j, j[0]]) < 0)) <= 1
    assert math.isfinite(m.cost) and m.cost >= 0
    # the matched points of b are spread around b, not bunched in one place
    ang = np.arctan2(*(m.points_b - b.contour.mean(axis=0)).T[::-1])
    ang = np.sort(ang)
    gaps = np.diff(np.r_[ang, ang[0] + 2 * np.pi])
    assert gaps.max() < np.pi


@pytest.mark.parametrize("order", ["circle-first", "circle-second"])
@pytest.mark.parametrize("other", ["star", "hand"])
def test_no_endings_matched_against_many(hand: mm.Shape, order: str, other: str) -> None:
    c = mm.Shape.from_points(circle(50))
    assert len(c.medial_axis.endings) == 0
    o = mm.Shape.from_points(star()) if other == "star" else hand
    assert len(o.medial_axis.endings) >= 5
    a, b = (c, o) if order == "circle-first" else (o, c)
    m = mm.match(a, b)
    assert m.fallback
    _check_sensible(m, a, b)
    # Symmetric in a common pose and on both shapes' own samples (see mm.match's notes).
    sym = {"pose": "fixed", "density": 1}
    back, there = mm.match(b, a, **sym), mm.match(a, b, **sym)
    assert back.cost == pytest.approx(there.cost, rel=1e-9)


def test_very_different_ending_counts(hand: mm.Shape) -> None:
    rect = mm.Shape.from_points(np.array([[0, 0], [100, 0], [100, 30], [0, 30]], float))
    spiky = mm.Shape.from_points(star(2000, k=12, r0=60, r1=25))
    assert len(rect.medial_axis.endings) == 4 and len(spiky.medial_axis.endings) == 12
    for a, b in ((rect, spiky), (spiky, rect), (hand, spiky)):
        m = mm.match(a, b)
        _check_sensible(m, a, b)
    lm = mm.landmark([rect, spiky, hand, mm.Shape.from_points(circle(40))])
    assert lm.n_shapes == 4 and np.all(np.isfinite(lm.points))


def test_landmark_warnings_do_not_leak_when_not_strict() -> None:
    m = np.zeros((60, 60), bool)
    m[10:50, 10:50] = True
    m[2:4, 2:4] = True  # a speck: a warning from as_shape
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        lm = mm.landmark([m, m.T.copy()])
    assert lm.n_shapes == 2


# --------------------------------------------------------------------------------------------
# batches through the command line (test_cli.py covers 3 outlines + 1 truncated PNG, and an
# interrupt simulated by monkeypatching; these use 50 masks and a real SIGINT)
# --------------------------------------------------------------------------------------------


def _write_masks(folder: Path, n_hands: int, n_kidneys: int) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    outlines = mm.synthetic.hands(n_hands, seed=3) + mm.synthetic.kidneys(n_kidneys, seed=3)
    for i, p in enumerate(outlines):
        mask = mm.synthetic.rasterize(np.asarray(p) * 0.5, 240, 240)
        path = folder / f"mask{i:03d}.png"
        Image.fromarray(mask.astype(np.uint8) * 255).save(path)
        paths.append(path)
    return paths


def _cli(*args: str) -> list[str]:
    return [sys.executable, "-m", "medialmark", *args]


def test_batch_of_fifty_with_one_corrupt_file(tmp_path: Path) -> None:
    import json

    folder = tmp_path / "in"
    good = _write_masks(folder, 25, 24)
    bad = folder / "mask024_truncated.png"
    bad.write_bytes(good[0].read_bytes()[:80])
    out = tmp_path / "out"
    r = subprocess.run(
        _cli("landmark", str(folder), "--out", str(out)),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    errors = [ln for ln in r.stderr.splitlines() if ln.startswith("medialmark: error:")]
    assert len(errors) == 1 and bad.name in errors[0], r.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["n_shapes"] == 49
    assert [Path(f["source"]).name for f in summary["failed"]] == [bad.name]
    names = [p.name for p in good]
    ref, got = mm.read_landmarks(out / "landmarks.npz")
    assert got == names and ref.shape[0] == 49 and np.all(np.isfinite(ref))
    for f in ("landmarks.csv", "landmarks.json", "landmarks.tps"):
        pts, got = mm.read_landmarks(out / f)
        assert got == names, f
        np.testing.assert_array_equal(pts, ref, err_msg=f)
    pts, got = mm.read_landmarks(out / "pts")
    assert got is not None and sorted(got) == sorted(p.stem for p in good)
    np.testing.assert_array_equal(pts[[got.index(p.stem) for p in good]], ref)
    costs = np.loadtxt(out / "costs.csv", delimiter=",", skiprows=1, usecols=range(1, 50))
    assert costs.shape == (49, 49)
    assert not list(out.rglob("*.tmp"))


def test_sigint_leaves_no_partial_files(tmp_path: Path) -> None:
    import signal

    folder = tmp_path / "in"
    # 300 masks: about 7 s on two cores (60 took 0.7 s once the fallback was sped up, and the
    # run finished before the signal).
    _write_masks(folder, 150, 150)
    out = tmp_path / "out"
    # Ctrl-C's default disposition in the child: a test runner started in the background of a
    # non-interactive shell has SIGINT ignored, the child inherits that, and Python then installs
    # no KeyboardInterrupt handler (the CLI ran to the end, exit 0).
    proc = subprocess.Popen(
        _cli("landmark", str(folder), "--out", str(out)),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    try:
        _, stderr = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        pytest.fail("the CLI did not stop within 60 s of SIGINT")
    assert proc.returncode != 0
    assert "Traceback" not in stderr, stderr
    if proc.returncode == 130:
        assert stderr.strip().splitlines()[-1] == "medialmark: error: interrupted", stderr
    if out.exists():
        assert not list(out.rglob("*.tmp")), list(out.rglob("*"))
        written = sorted(p.name for p in out.iterdir())
        if written:  # the run had already finished: then everything is there and complete
            assert proc.returncode == 130 or "landmarks.npz" in written
            if "summary.json" in written:
                pts, names = mm.read_landmarks(out / "landmarks.npz")
                assert pts.shape[0] == 300 and names is not None
