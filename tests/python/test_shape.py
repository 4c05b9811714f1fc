"""The shape core through the Python surface: input rules, geometry, errors."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm


def disc_mask(r: float, size: int = 128, dtype: type = bool) -> np.ndarray:
    yy, xx = np.mgrid[:size, :size]
    m = (xx - size / 2) ** 2 + (yy - size / 2) ** 2 <= r * r
    return m.astype(dtype)


def circle(r: float, n: int = 400, center: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.stack([center[0] + r * np.cos(t), center[1] + r * np.sin(t)], axis=1)


def test_surface_names_and_dtypes() -> None:
    s = mm.Shape.from_points(circle(50))
    assert s.contour.dtype == np.float64 and s.contour.shape == (1024, 2)
    assert s.lfs.shape == (1024,)
    ax = s.medial_axis
    assert ax.vertices.shape[1] == 2 and ax.radii.shape == (len(ax.vertices),)
    assert ax.edges.dtype == np.int64 and ax.edges.shape[1] == 2
    assert ax.endings.dtype == np.int64
    assert ax.tangents.shape == (len(ax.endings), 2, 2)
    g = s.gamma_samples(1 / 3)
    assert g.dtype == np.int64 and np.all(np.diff(g) > 0)
    assert "Shape(" in repr(s) and "MedialAxis(" in repr(ax)


def test_fixed_orientation_either_input_orientation() -> None:
    c = circle(30)
    for pts in (c, c[::-1]):
        s = mm.Shape.from_points(pts)
        x, y = s.contour[:, 0], s.contour[:, 1]
        area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
        assert area > 0


def test_repeated_last_point_is_dropped() -> None:
    c = circle(30, 200)
    a = mm.Shape.from_points(c)
    b = mm.Shape.from_points(np.vstack([c, c[:1]]))
    assert np.allclose(a.contour, b.contour, atol=1e-9)


def test_circle_lfs_is_radius() -> None:
    s = mm.Shape.from_points(circle(80.0, 2000))
    assert np.allclose(s.lfs, 80.0, rtol=0.01)


@pytest.mark.parametrize(
    "mask",
    [
        disc_mask(30, dtype=bool),
        disc_mask(30, dtype=np.uint8),  # 0/1
        disc_mask(30, dtype=np.uint8) * 255,  # 0/255
        disc_mask(30, dtype=np.uint16) * 1000,
        disc_mask(30, dtype=np.float64),
        disc_mask(30, dtype=np.float32) * 0.8 + 0.1,  # grey-scale: Otsu
    ],
    ids=["bool", "u8-01", "u8-0255", "u16", "f64", "f32-grey"],
)
def test_foreground_rule_does_what_users_mean(mask: np.ndarray) -> None:
    s = mm.Shape.from_mask(mask)
    assert s.area == pytest.approx(math.pi * 30**2, rel=0.03)


def test_label_threshold_and_invert() -> None:
    lab = np.zeros((100, 200), np.int32)
    lab[20:80, 10:60] = 3
    lab[30:70, 120:190] = 7
    s3 = mm.Shape.from_mask(lab, label=3)
    s7 = mm.Shape.from_mask(lab, label=7)
    assert s3.contour[:, 0].max() < 70 and s7.contour[:, 0].min() > 110
    grey = np.full((64, 64), 200, np.uint8)
    grey[16:48, 16:48] = 40  # a dark object on a bright background
    s = mm.Shape.from_mask(grey, invert=True)
    assert s.area == pytest.approx(32 * 32, rel=0.05)
    s_thr = mm.Shape.from_mask(grey, threshold=100, invert=True)
    assert s_thr.area == pytest.approx(s.area, rel=1e-9)


def test_largest_component_with_warning_and_hole_filled() -> None:
    m = disc_mask(30)
    m[5:8, 5:8] = True  # a speck
    m[60:68, 60:68] = False  # a hole
    with pytest.warns(UserWarning, match="dropped 1 smaller one of 9 pixels"):
        s = mm.Shape.from_mask(m)
    assert s.dropped_components == [9]
    assert s.area == pytest.approx(math.pi * 30**2, rel=0.03)


def test_mask_touching_every_border_and_diagonal_bridge() -> None:
    full_border = np.ones((40, 50), bool)
    full_border[10:30, 10:40] = True
    full_border[0, 0] = False  # not entirely foreground
    s = mm.Shape.from_mask(full_border)
    assert s.area > 0.9 * 40 * 50
    m = np.zeros((40, 40), bool)
    m[5:20, 5:20] = True
    m[20:35, 20:35] = True  # touches the first square at one corner only
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        s = mm.Shape.from_mask(m)
    assert s.area > 1.8 * 15 * 15


def test_image_file_and_path_errors(tmp_path: Path) -> None:
    from PIL import Image

    p = tmp_path / "disc.png"
    Image.fromarray(disc_mask(30, dtype=np.uint8) * 255).save(p)
    s = mm.Shape.from_mask(p)
    assert s.source == str(p)
    assert s.area == pytest.approx(math.pi * 900, rel=0.03)
    with pytest.raises(FileNotFoundError, match=r"missing\.png"):
        mm.Shape.from_mask(tmp_path / "missing.png")
    bad = tmp_path / "not_an_image.png"
    bad.write_text("hello")
    with pytest.raises(mm.ImageReadError, match=r"not_an_image\.png"):
        mm.Shape.from_mask(bad)
    trunc = tmp_path / "truncated.png"
    trunc.write_bytes(p.read_bytes()[:60])
    with pytest.raises(mm.ImageReadError, match=r"truncated\.png"):
        mm.Shape.from_mask(trunc)


@pytest.mark.parametrize(
    ("mask", "exc", "message"),
    [
        (np.zeros((20, 20), bool), mm.DegenerateShapeError, "no foreground"),
        (np.ones((20, 20), bool), mm.DegenerateShapeError, "foreground everywhere"),
        (np.zeros((0, 0), bool), ValueError, "zero|empty|size"),
        (np.zeros((4, 4, 4), bool), ValueError, "2-D"),
    ],
    ids=["empty", "full", "zero-size", "3-D"],
)
def test_bad_masks(mask: np.ndarray, exc: type[Exception], message: str) -> None:
    with pytest.raises(exc, match=message):
        mm.Shape.from_mask(mask)


@pytest.mark.parametrize("kind", ["pixel", "line"])
def test_pixel_and_thin_line_masks_error_clearly(kind: str) -> None:
    m = np.zeros((20, 20), bool)
    if kind == "pixel":
        m[10, 10] = True
    else:
        m[10, 2:18] = True
    # Either a (tiny) shape or a DegenerateShapeError that says why: never a crash.
    try:
        s = mm.Shape.from_mask(m)
    except mm.DegenerateShapeError as e:
        message = str(e)
        assert message
    else:
        assert s.area > 0 and np.all(np.isfinite(s.lfs))


@pytest.mark.parametrize(
    ("points", "exc", "message"),
    [
        (np.array([[0.0, 0.0], [1.0, 0.0]]), ValueError, "3"),
        (np.array([[0.0, 0.0], [1.0, np.nan], [0.0, 1.0]]), ValueError, "point 1"),
        (np.array([[0.0, 0.0], [np.inf, 0.0], [0.0, 1.0]]), ValueError, "point 1"),
        (np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]), mm.DegenerateShapeError, "area"),
        (
            np.array([[0.0, 0.0], [3.0, 2.0], [3.0, 0.0], [0.0, 3.0]]),
            mm.DegenerateShapeError,
            "self-intersecting",
        ),
        (np.zeros((5, 3)), ValueError, r"\(N, 2\)"),
    ],
    ids=["two-points", "nan", "inf", "collinear", "bowtie", "wrong-shape"],
)
def test_bad_polygons(points: np.ndarray, exc: type[Exception], message: str) -> None:
    with pytest.raises(exc, match=message):
        mm.Shape.from_points(points)


def test_bad_parameters() -> None:
    s = mm.Shape.from_points(circle(30))
    for g in (0.0, 1.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="gamma"):
            s.gamma_samples(g)
    with pytest.raises(ValueError, match="samples"):
        mm.Shape.from_points(circle(30), samples=3)


def gamma_condition_holds(s: mm.Shape, gamma: float) -> bool:
    c, lfs = s.contour, s.lfs
    q = s.gamma_samples(gamma)
    d = np.linalg.norm(c[:, None, :] - c[None, q, :], axis=2)
    return bool(np.all(np.any(d <= gamma * lfs[q][None, :] + 1e-9, axis=1)))


@pytest.mark.parametrize("family", ["hands", "kidneys"])
def test_gamma_condition_and_monotone_count(family: str) -> None:
    outline = getattr(mm.synthetic, family)(1, seed=4)[0]
    s = mm.Shape.from_points(outline)
    counts = []
    for g in (0.15, 0.25, 1 / 3, 0.5, 0.8):
        assert gamma_condition_holds(s, g)
        counts.append(len(s.gamma_samples(g)))
    assert all(a >= b for a, b in zip(counts, counts[1:]))
    assert counts[0] > counts[-1]


def test_hand_has_an_ending_per_finger() -> None:
    for outline in mm.synthetic.hands(4, seed=1):
        s = mm.Shape.from_points(outline)
        ends = s.medial_axis.vertices[s.medial_axis.endings]
        # Fingertips are the topmost parts of an upright hand: five endings in the upper half.
        c = s.contour
        ymid = (c[:, 1].min() + c[:, 1].max()) / 2
        assert (ends[:, 1] < ymid).sum() >= 5


def rotate(p: np.ndarray, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return p @ np.array([[c, s], [-s, c]])


def test_invariance_of_endings_and_samples() -> None:
    outline = mm.synthetic.hands(1, seed=2)[0]
    base = mm.Shape.from_points(outline)
    n_end = len(base.medial_axis.endings)
    q0 = base.contour[base.gamma_samples()]
    scale_ref = math.sqrt(base.area)
    variants = [
        (rotate(outline, 0.7), lambda p: rotate(p, -0.7)),
        (outline * 2.5 + 13.0, lambda p: (p - 13.0) / 2.5),
        (np.roll(outline, 137, axis=0), lambda p: p),
        (outline[::-1], lambda p: p),
    ]
    for pts, back in variants:
        s = mm.Shape.from_points(pts)
        assert len(s.medial_axis.endings) == n_end
        q = back(s.contour[s.gamma_samples()])
        # Each sample of the variant lies near a sample of the original (relative to the size).
        d = np.linalg.norm(q[:, None, :] - q0[None, :, :], axis=2).min(axis=1)
        assert np.median(d) / scale_ref < 0.01
        assert abs(len(q) - len(q0)) <= max(2, 0.03 * len(q0))


def test_gil_is_released_during_shape_construction() -> None:
    import threading
    import time

    outline = mm.synthetic.hands(1, seed=0)[0]
    ticks = 0
    stop = False

    def count() -> None:
        nonlocal ticks
        while not stop:
            ticks += 1
            time.sleep(0)

    t = threading.Thread(target=count)
    t.start()
    t0 = time.perf_counter()
    n = 0
    while time.perf_counter() - t0 < 0.3:
        mm.Shape.from_points(outline, samples=8192)
        n += 1
    stop = True
    t.join()
    assert n > 0 and ticks > 100
