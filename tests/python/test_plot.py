"""Figures render with Agg and save non-empty PNG and SVG files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

import medialmark as mm  # noqa: E402
from medialmark import plot  # noqa: E402
from medialmark.synthetic import hands  # noqa: E402


@pytest.fixture(scope="module")
def pair() -> tuple[mm.Shape, mm.Shape]:
    h = hands(2, seed=3)
    return mm.Shape.from_points(h[0]), mm.Shape.from_points(h[1])


def _saved(tmp_path: Path, stem: str) -> list[Path]:
    return [tmp_path / f"{stem}.png", tmp_path / f"{stem}.svg"]


def _check_files(paths: list[Path]) -> None:
    for p in paths:
        assert p.exists() and p.stat().st_size > 500, p


@pytest.mark.parametrize("method", ["medial", "arclength"])
def test_plot_match(tmp_path: Path, pair: tuple[mm.Shape, mm.Shape], method: str) -> None:
    import matplotlib.pyplot as plt

    a, b = pair
    m = mm.match(a, b, method=method)
    for path in _saved(tmp_path, method):
        fig = plot.plot_match(m, a, b, save=path)
    _check_files(_saved(tmp_path, method))
    ax = fig.axes[0]
    n_seg = max(len(m.segments), 1)
    # 2 contour lines per segment, 2 sample markers, 1 ending marker, (anchors marker)
    expected = 2 * n_seg + 2 + 1 + (1 if len(m.anchors) else 0)
    assert len(ax.lines) == expected
    assert len(ax.collections) == 1  # match lines
    assert len(ax.collections[0].get_segments()) == len(m)
    plt.close(fig)


def _ellipse(width: float, height: float, centre: tuple[float, float]) -> mm.Shape:
    t = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    pts = np.stack([0.5 * width * np.cos(t), 0.5 * height * np.sin(t)], axis=1)
    return mm.Shape.from_points(pts + np.asarray(centre))


@pytest.mark.parametrize(
    ("a_box", "b_box"),
    [
        # two tall, thin shapes: a gap of a fraction of the width alone lets them touch
        ((30.0, 400.0, (0.0, 0.0)), (30.0, 380.0, (5.0, 10.0))),
        # b far to the left of a, above it, and three times its size
        ((100.0, 60.0, (500.0, 500.0)), (300.0, 180.0, (-900.0, -700.0))),
    ],
)
def test_plot_match_puts_the_shapes_side_by_side_apart(
    a_box: tuple[float, float, tuple[float, float]], b_box: tuple[float, float, tuple[float, float]]
) -> None:
    import matplotlib.pyplot as plt

    a, b = _ellipse(*a_box), _ellipse(*b_box)
    m = mm.match(a, b, method="arclength")
    fig = plot.plot_match(m, a, b)
    ax = fig.axes[0]
    # arclength has no segments: lines 0 and 1 are a's and b's contours, 2 and 3 their samples
    (ax0, ay0), (ax1, ay1) = ax.lines[0].get_xydata().min(0), ax.lines[0].get_xydata().max(0)
    (bx0, by0), (bx1, by1) = ax.lines[1].get_xydata().min(0), ax.lines[1].get_xydata().max(0)
    size = max(ax1 - ax0, ay1 - ay0, bx1 - bx0, by1 - by0)
    assert bx0 - ax1 >= 0.1 * size, "the shapes touch or overlap"
    assert (ay0 + ay1) / 2 == pytest.approx((by0 + by1) / 2), "not side by side"
    for line, (lo, hi) in ((ax.lines[2], (ax0, ax1)), (ax.lines[3], (bx0, bx1))):
        x = line.get_xdata()
        assert lo - 1e-6 <= x.min() and x.max() <= hi + 1e-6, "samples away from their shape"
    plt.close(fig)


def test_plot_landmarks(tmp_path: Path) -> None:
    import matplotlib.pyplot as plt

    rng = np.random.default_rng(0)
    t = np.linspace(0, 2 * np.pi, 20, endpoint=False)
    base = np.stack([np.cos(t), np.sin(t)], axis=1)
    pts = base[None] * rng.uniform(0.8, 1.2, size=(5, 1, 1)) + rng.normal(0, 0.02, (5, 20, 2))
    fig = plot.plot_landmarks(pts, save=tmp_path / "lm.png")
    plot.plot_landmarks(pts, save=tmp_path / "lm.svg")
    _check_files([tmp_path / "lm.png", tmp_path / "lm.svg"])
    ax = fig.axes[0]
    assert len(ax.lines) == 5 and len(ax.collections) == 1
    assert ax.collections[0].get_offsets().shape == (100, 2)
    plt.close("all")
    fig = plot.plot_landmarks(pts, tile=True, columns=3, save=tmp_path / "tile.png")
    _check_files([tmp_path / "tile.png"])
    used = [a for a in fig.axes if a.axison]
    assert len(used) == 5 and all(len(a.collections) == 1 for a in used)
    with pytest.raises(ValueError, match="S, L, 2"):
        plot.plot_landmarks(pts[0])
    with pytest.raises(ValueError, match="flagged"):
        plot.plot_landmarks(pts, flagged=[True])
    plt.close("all")


def _signed_area(p: np.ndarray) -> float:
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def test_plot_landmarks_overlays_shapes_of_any_size_and_position_aligned() -> None:
    import matplotlib.pyplot as plt

    rng = np.random.default_rng(4)
    t = np.linspace(0, 2 * np.pi, 30, endpoint=False)
    base = np.stack([np.cos(t) * (1.5 + 0.3 * np.cos(3 * t)), np.sin(t)], axis=1)
    sets = []
    for k in range(6):
        angle = 0.4 * k
        rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
        # sizes 1 to 1000, scattered far apart, turned: an overlay as given is unreadable
        sets.append(10.0**k / 2 * base @ rot.T + rng.uniform(-5e3, 5e3, 2))
    mirrored = sets[2] * np.array([-1.0, 1.0])
    pts = np.stack([*sets, mirrored]) + rng.normal(0, 1e-3, (7, 30, 2))
    flagged = np.array([False] * 6 + [True])
    fig = plot.plot_landmarks(pts, flagged=flagged, reference=0)
    ax = fig.axes[0]
    assert "aligned" in ax.get_title()
    drawn = [ln.get_xydata()[:-1] for ln in ax.lines]  # closed polygons: the first point twice
    assert len(drawn) == 7
    # the flagged shape first, in red, under the others; then the six in grey
    assert matplotlib.colors.same_color(ax.lines[0].get_color(), "tab:red")
    assert all(ln.get_zorder() > ax.lines[0].get_zorder() for ln in ax.lines[1:])
    centres = np.array([d.mean(axis=0) for d in drawn])
    sizes = [float(np.linalg.norm(d - c)) for d, c in zip(drawn, centres)]  # centroid sizes
    assert max(sizes) / min(sizes) < 1.01
    assert float(np.ptp(centres, axis=0).max()) < 0.01 * max(sizes)
    # in the reference's frame: shape 0 drawn where it was
    np.testing.assert_allclose(drawn[1], pts[0], atol=1e-2)
    # no reflection: the mirror image keeps its opposite orientation
    assert np.sign(_signed_area(drawn[0])) == -np.sign(_signed_area(drawn[2]))
    assert ax.collections[0].get_offsets().shape == (6 * 30, 2)  # landmark dots: unflagged
    # shapes a little taller than wide (the equal aspect and the layout used to fight there):
    # the caption under the panel stays inside the figure
    oval = np.stack([np.cos(t), 1.15 * np.sin(t)], axis=1)
    tall = plot.plot_landmarks(oval[None] * np.arange(1.0, 6.0)[:, None, None], reference=0)
    tall.canvas.draw()
    label = tall.axes[0].xaxis.label.get_window_extent(tall.canvas.get_renderer())
    assert tall.bbox.y0 <= label.y0 and label.y1 <= tall.bbox.y1
    as_given = plot.plot_landmarks(pts, align=False).axes[0]
    assert "as given" in as_given.get_xlabel()
    np.testing.assert_allclose(as_given.lines[0].get_xydata()[:-1], pts[0])
    plt.close("all")


def test_plot_modes(tmp_path: Path) -> None:
    import matplotlib.pyplot as plt

    from medialmark.model import ShapeModel

    rng = np.random.default_rng(1)
    t = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    shapes = np.stack(
        [
            np.stack(
                [(1 + rng.normal(0, 0.2)) * np.cos(t), (1 + rng.normal(0, 0.1)) * np.sin(t)], 1
            )
            + rng.normal(0, 0.01, (24, 2))
            for _ in range(12)
        ]
    )
    model = ShapeModel.fit(shapes)
    fig = plot.plot_modes(model, n_modes=2, sigmas=(-2, 0, 2), save=tmp_path / "modes.png")
    plot.plot_modes(model, n_modes=2, save=tmp_path / "modes.svg")
    _check_files([tmp_path / "modes.png", tmp_path / "modes.svg"])
    assert len(fig.axes) == 6 and all(len(a.lines) == 2 for a in fig.axes)
    named = plot.plot_modes(model, n_modes=2, title="Xie & Heng (paper)")
    assert _caption(named).startswith("Xie & Heng (paper): ")
    assert "12 shapes x 24 landmarks" in _caption(named)
    plt.close("all")


def test_plot_measures(tmp_path: Path) -> None:
    import matplotlib.pyplot as plt

    m = np.arange(1, 6)
    res = {
        name: {
            "compactness": (1 - 0.8 ** (m * k), 0.01 * np.ones(5)),
            "generalization": (0.5 / (m * k), 0.02 * np.ones(5)),
            "specificity": (0.3 + 0.01 * m * k, 0.01 * np.ones(5)),
        }
        for k, name in ((1, "medial"), (2, "arclength"))
    }
    fig = plot.plot_measures(res, save=tmp_path / "meas.png")
    plot.plot_measures(res, save=tmp_path / "meas.svg")
    _check_files([tmp_path / "meas.png", tmp_path / "meas.svg"])
    assert len(fig.axes) == 3
    for ax in fig.axes:
        assert len(ax.containers) == 2  # one errorbar container per method
    plt.close("all")


def test_plot_measures_layout_footer_ticks_extent_legend() -> None:
    import matplotlib.pyplot as plt
    from matplotlib.text import Text

    # as for MPEG-7 deer: 16 modes, but generalisation (leave-one-out) has 18 points
    def curve(n: int, k: float) -> tuple[np.ndarray, np.ndarray]:
        return 1.0 / (np.arange(1, n + 1) * k), 0.05 * np.ones(n)

    res = {
        name: {
            "compactness": curve(16, k),
            "generalization": curve(18, k),
            "specificity": curve(16, k),
        }
        for k, name in ((1.0, "medialmark (medial) (L=18)"), (1.3, "Xie & Heng (paper) (L=18)"))
    }
    fig = plot.plot_measures(res, per_landmark=True)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    whole = fig.bbox
    footer = [t for t in fig.findobj(Text) if "standard error" in t.get_text()]
    assert len(footer) == 1
    box = footer[0].get_window_extent(renderer)
    assert whole.x0 <= box.x0 and box.x1 <= whole.x1 and whole.y0 <= box.y0 and box.y1 <= whole.y1
    limits = {ax.get_xlim() for ax in fig.axes}
    assert len(limits) == 1, f"panels have different x extents: {limits}"
    for ax in fig.axes:
        lo, hi = ax.get_xlim()
        ticks = [t for t in ax.get_xticks() if lo <= t <= hi]
        assert ticks and all(float(t).is_integer() for t in ticks), ticks
        assert ax.get_legend() is None  # one legend for the three panels, outside them
    (legend,) = fig.legends
    assert {t.get_text() for t in legend.get_texts()} == set(res)
    drawn_legend = legend.get_window_extent(renderer)
    for ax in fig.axes:
        assert not drawn_legend.overlaps(ax.get_window_extent(renderer)), "legend over a panel"
    plt.close(fig)


def _caption(fig: object) -> str:
    title = getattr(fig, "_suptitle", None)  # Figure.get_suptitle() needs matplotlib >= 3.8
    assert title is not None
    return str(title.get_text())


def test_plot_gallery_has_legend_and_says_what_part_is_shown(tmp_path: Path) -> None:
    shapes = [mm.as_shape(c) for c in hands(5, seed=2)]
    fig = plot.plot_gallery(shapes, most=3, save=tmp_path / "g.png")
    assert (tmp_path / "g.png").stat().st_size > 0
    assert "3 of 5 shapes" in _caption(fig)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    for name in ("contour", "medial axis", "endings", "ending tangents", "γ-samples"):
        assert any(name in label for label in labels), (name, labels)
    drawn = [ax for ax in fig.axes if ax.get_visible() and ax.lines]
    assert len(drawn) == 3
    whole = plot.plot_gallery(shapes)
    assert "all 5 shapes" in _caption(whole)


def test_plot_gallery_shows_and_marks_flagged_shapes_beyond_most() -> None:
    import matplotlib.pyplot as plt

    shapes = [mm.as_shape(c) for c in hands(6, seed=2)]
    flagged = np.array([False, True, False, False, False, True])
    fig = plot.plot_gallery(shapes, titles=[f"hand{i}" for i in range(6)], most=3, flagged=flagged)
    drawn = [ax for ax in fig.axes if ax.get_visible() and ax.lines]
    heads = [ax.get_title().splitlines()[0] for ax in drawn]
    assert heads == ["0: hand0", "1: hand1", "5: hand5"]  # both flagged, then the first other
    red = [matplotlib.colors.same_color(ax.title.get_color(), "tab:red") for ax in drawn]
    assert red == [False, True, True]
    assert "3 of 6 shapes (the 2 flagged and the first 1 others)" in _caption(fig)
    assert "flagged" in _caption(fig)
    plt.close("all")


def test_plot_shape_alone_has_a_legend() -> None:
    ax = plot.plot_shape(mm.as_shape(hands(1, seed=3)[0]), exterior=True)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(t.startswith("exterior medial axis") for t in labels) and "endings" in labels


# --------------------------------------------------------------------------------------------
# b drawn in a's frame; measure curves cut at the model's modes; labels; frames; numbering
# --------------------------------------------------------------------------------------------


def _turned(points: np.ndarray, degrees: float, mirror: bool = False) -> np.ndarray:
    t = np.radians(degrees)
    rot = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
    p = points * np.array([-1.0, 1.0]) if mirror else points
    return p @ rot.T + 500.0


def _pair_directions_disagree(ax: object, m: mm.Correspondence) -> float:
    """Median angle (degrees) between the drawn pairs' directions from their shapes' centres."""
    n_seg = max(len(m.segments), 1)
    lines = ax.lines  # type: ignore[attr-defined]
    pa, pb = lines[2 * n_seg].get_xydata(), lines[2 * n_seg + 1].get_xydata()
    da, db = pa - pa.mean(axis=0), pb - pb.mean(axis=0)
    turn = (da[:, 0] + 1j * da[:, 1]) * np.conj(db[:, 0] + 1j * db[:, 1])
    return float(np.median(np.abs(np.degrees(np.angle(turn)))))


@pytest.mark.parametrize("method", ["medial", "arclength"])
@pytest.mark.parametrize("mirror", [False, True])
def test_plot_match_draws_b_turned_into_a_frame(method: str, mirror: bool) -> None:
    import matplotlib.pyplot as plt

    h = hands(2, seed=3)
    a = mm.Shape.from_points(h[0])
    b = mm.Shape.from_points(_turned(h[1], 100.0, mirror))
    m = mm.match(a, b, method=method, reflection=mirror)
    assert m.reflected == mirror
    # Correspondence.rotation turns b (mirrored first) into a's frame: about -100 degrees here
    assert abs(np.degrees(m.rotation) + (-100.0 if mirror else 100.0)) < 20.0
    fig = plot.plot_match(m, a, b)
    ax = fig.axes[0]
    assert _pair_directions_disagree(ax, m) < 15.0
    note = ax.get_title().splitlines()[-1]
    assert f"turned by {np.degrees(m.rotation):.1f}°".replace("-", "\u2212") in note
    assert ("mirrored" in note) == mirror and "a's frame" in note
    as_given = plot.plot_match(m, a, b, turn=False).axes[0]
    assert _pair_directions_disagree(as_given, m) > 60.0
    assert "turned" not in as_given.get_title()
    plt.close("all")


def test_plot_match_colours_a_mirrored_b_segment_where_its_pairs_are() -> None:
    import matplotlib.pyplot as plt

    h = hands(2, seed=3)
    a = mm.Shape.from_points(h[0])
    b = mm.Shape.from_points(_turned(h[1], 30.0, mirror=True))
    m = mm.match(a, b, reflection=True)
    assert m.reflected and len(m.segments) > 1
    ax = plot.plot_match(m, a, b).axes[0]
    n_seg = len(m.segments)
    pb = ax.lines[2 * n_seg + 1].get_xydata()
    size = float(np.ptp(pb, axis=0).max())
    of_pair = np.asarray(m.pair_segments)
    for k in range(n_seg):
        arc = ax.lines[2 * k + 1].get_xydata()  # b's piece of segment k
        mine = pb[of_pair == k]
        if len(mine) == 0:
            continue
        gap = np.min(np.linalg.norm(mine[:, None, :] - arc[None, :, :], axis=2), axis=1)
        assert np.median(gap) < 0.02 * size, f"segment {k} coloured away from its pairs"
    plt.close("all")


def test_plot_measures_stops_every_curve_at_the_model_modes_and_skips_nan() -> None:
    import matplotlib.pyplot as plt

    m = np.arange(1, 11, dtype=np.float64)
    se = np.full(10, 0.01)
    g_small = np.concatenate([[0.3, 0.2, 0.1], np.full(7, 1e-16)])  # exact past its 4 modes
    spec = np.concatenate([0.1 * m[:3], [np.nan]])
    res = {
        "wide": {"compactness": (m, se), "generalization": (1 / m, se), "specificity": (m, se)},
        "4 modes": {
            "compactness": (m[:4], se[:4]),
            "generalization": (g_small, se),
            "specificity": (spec, se[:4]),
        },
    }
    fig = plot.plot_measures(res)
    for ax, n_small in zip(fig.axes[:3], (4, 4, 3)):
        lines = {ln.get_label(): ln for ln in ax.lines if not ln.get_label().startswith("_")}
        drawn = {c.get_label(): c for c in ax.containers if c.get_label() in ("wide", "4 modes")}
        assert set(drawn) == {"wide", "4 modes"}, (lines, drawn)
        x_small = drawn["4 modes"].lines[0].get_xdata()
        assert list(x_small) == list(range(1, n_small + 1)), ax.get_title()
        assert len(drawn["wide"].lines[0].get_xdata()) == 10
    plt.close(fig)


def test_plot_measures_axis_labels_are_mathtext() -> None:
    import re

    import matplotlib.pyplot as plt

    res = {
        "m": {"compactness": (np.ones(3), np.zeros(3)), "generalization": (np.ones(3), np.zeros(3))}
    }
    for per_landmark in (False, True):
        fig = plot.plot_measures(res, per_landmark=per_landmark)
        fig.canvas.draw()  # a mathtext error would raise here
        for ax in fig.axes[:3]:
            label = ax.get_ylabel()
            outside = re.sub(r"\$[^$]*\$", "", label)
            # TeX-ish text outside $...$ is shown raw: no subscripts, braces or commands there
            assert not re.search(r"[_{}\\]", outside), label
        assert "\\lambda" in fig.axes[0].get_ylabel()
        plt.close(fig)


def test_plot_shape_frames_the_exterior_axis_with_a_margin_and_a_legend() -> None:
    import matplotlib.pyplot as plt

    shape = mm.as_shape(hands(1, seed=0)[0])
    fig, ax = plt.subplots()
    plot.plot_shape(shape, ax=ax, exterior=True, legend=True)
    c = shape.contour
    lo, hi = c.min(axis=0), c.max(axis=0)
    side = float(np.max(hi - lo))
    (x0, x1), (y1, y0) = ax.get_xlim(), ax.get_ylim()  # y down
    for inner, outer in ((x0, lo[0]), (y0, lo[1]), (hi[0], x1), (hi[1], y1)):
        assert outer - inner >= 0.15 * side if inner < outer else inner - outer >= 0.15 * side
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("exterior" in t for t in labels) and "endings" in labels
    # one polyline a branch (so that a dash pattern runs on along it), not one a Voronoi edge
    exterior = [col for col in ax.collections if "exterior" in str(col.get_label())]
    assert len(exterior) == 1
    assert len(exterior[0].get_segments()) == len(shape.exterior_axis.branches)
    plt.close(fig)


def test_label_numbering_leaves_out_the_multiple_beside_landmark_0() -> None:
    from medialmark.plot.landmarks import _numbered

    assert _numbered(168, 20).tolist() == [0, 20, 40, 60, 80, 100, 120, 140]
    assert _numbered(170, 20).tolist()[-1] == 160
    assert _numbered(7, 1).tolist() == list(range(7))


def test_plot_all_landmarks_numbers_do_not_overlap_where_landmarks_bunch(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import medialmark.plot.landmarks as plot_landmarks

    # 168 landmarks on an oval, half of them bunched in a short arc either side of landmark 0
    # (as at a fingertip); at every 20th, 140, 160, 0 and 20 sat on top of each other.
    n = 168
    u = np.linspace(0.0, 1.0, n, endpoint=False)
    t = 2 * np.pi * np.where(u < 0.5, 0.2 * (2 * u) ** 3, 1 - 0.2 * (2 * (1 - u)) ** 3)
    oval = np.stack([100 * np.cos(t), 60 * np.sin(t)], axis=1)
    s = np.linspace(0.0, 2 * np.pi, 400, endpoint=False)
    contour = np.stack([100 * np.cos(s), 60 * np.sin(s)], axis=1)
    pts = np.stack([oval, oval * 1.1, oval[:, ::-1] * [1.0, 0.7]])
    contours = [contour, contour * 1.1, contour[:, ::-1] * [1.0, 0.7]]
    figures: list[object] = []
    save = plot_landmarks._save

    def capture(fig, path):  # type: ignore[no-untyped-def]
        fig.canvas.draw()
        figures.append(
            (
                fig._suptitle.get_text(),
                [
                    (ax, [(tx.get_text(), tx.get_window_extent()) for tx in ax.texts])
                    for ax in fig.axes
                    if ax.texts
                ],
            )
        )
        save(fig, path)

    monkeypatch.setattr(plot_landmarks, "_save", capture)
    plot_landmarks.plot_all_landmarks((contours, pts, None), tmp_path / "lm.png")
    ((title, panels),) = figures
    assert len(panels) == 3
    for ax, labels in panels:
        texts = [text for text, _ in labels]
        assert texts[0] == "0"
        boxes = [box for _, box in labels]
        for i in range(len(boxes)):
            for j in range(i + 1, len(boxes)):
                assert not boxes[i].overlaps(boxes[j]), (texts[i], texts[j])
        dots = [col for col in ax.collections if len(col.get_offsets()) == n]
        assert dots, "every landmark keeps its dot"
    # the caption says which: "every 25th numbered (0, 25, 50, …)"
    step = int(title.split("every ")[1].split(" numbered")[0][:-2])
    for _, labels in panels:
        texts = [text for text, _ in labels]
        assert texts == [str(j) for j in range(0, n, step)][: len(texts)]


def test_plot_landmarks_mirrors_back_the_mirror_images_before_aligning() -> None:
    # reflection=True: a mirrored shape's set cannot be rotated onto the others; the overlay
    # mirrors it back first (as the model does), and says so.
    import matplotlib.pyplot as plt

    h = np.asarray(hands(1, seed=3)[0])
    p = h[np.linspace(0, len(h), 40, endpoint=False).astype(int)]
    pts = np.stack([p, p * [-1.0, 1.0] * 0.5 + [300.0, 40.0]])
    for reflected, apart in ((None, True), ([False, True], False)):
        fig = plot.plot_landmarks(pts, reference=0, reflected=reflected)
        ax = fig.axes[0]
        dots = np.asarray(ax.collections[0].get_offsets())
        gap = np.abs(dots[:40] - dots[40:]).max() / np.ptp(dots[:40], axis=0).max()
        assert (gap > 0.1) == apart, (reflected, gap)
        assert ("mirror image mirrored back" in ax.get_title()) == (not apart)
        plt.close(fig)


def test_plot_match_draws_a_small_b_at_a_size() -> None:
    # The match is scale invariant; b at a fifth of a's size was a blob beside it.
    import matplotlib.pyplot as plt

    h = np.asarray(hands(1, seed=5)[0])
    a = mm.Shape.from_points(h)
    b = mm.Shape.from_points(h * 0.2 + [500.0, 0.0])
    fig = plot.plot_match(mm.match(a, b), a, b)
    ax = fig.axes[0]
    sizes = [np.ptp(np.asarray(p.get_xy()), axis=0) for p in ax.patches[:2]]
    np.testing.assert_allclose(sizes[1], sizes[0], rtol=0.02)
    assert "scaled ×5" in "\n".join(t.get_text() for t in [ax.title, *fig.texts]) + ax.get_title()
    plt.close(fig)
    # and not when the sizes agree
    fig = plot.plot_match(mm.match(a, a), a, a)
    assert "scaled" not in fig.axes[0].get_title()
    plt.close(fig)
