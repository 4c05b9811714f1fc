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


def test_plot_shape_alone_has_a_legend() -> None:
    ax = plot.plot_shape(mm.as_shape(hands(1, seed=3)[0]), exterior=True)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "exterior axis" in labels and "endings" in labels
