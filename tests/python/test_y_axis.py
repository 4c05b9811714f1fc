"""Which way the figures' y axis points (``y_axis=`` of the plots and the report, ``--y-axis``).

Masks are drawn y down (image rows), outlines digitised with y up (Momocs' CSV, TPS files) y up;
the command line picks the direction from its inputs, ``--y-axis`` overrides it, and nothing but
the drawing changes.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import medialmark as mm  # noqa: E402
from medialmark import cli, plot, report  # noqa: E402
from medialmark.cli._common import (  # noqa: E402
    _y_axis_of_dataset,
    _y_axis_of_inputs,
    _y_axis_of_landmark_file,
)
from medialmark.plot import YAxis  # noqa: E402

from .test_cli import run_main, write_outline  # noqa: E402

Y_AXES: tuple[YAxis, ...] = ("down", "up")


@pytest.fixture(autouse=True)
def _close_figures() -> Iterator[None]:
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def shapes() -> list[mm.Shape]:
    return [mm.Shape.from_points(h) for h in mm.synthetic.hands(3, seed=1)]


def _shape_axes(fig: Any) -> list[Any]:
    """The axes of ``fig`` that draw shapes: equal aspect, switched on (not a colour bar)."""
    return [ax for ax in fig.axes if ax.axison and ax.get_aspect() == 1.0]


def _pointing(fig: Any) -> set[str]:
    """The directions of the y axes of ``fig``'s shape drawings ({"down"}, {"up"} or both)."""
    axes = _shape_axes(fig)
    assert axes, "no shape axes in the figure"
    return {"down" if ax.yaxis_inverted() else "up" for ax in axes}


def _higher_on_screen(ax: Any, points: np.ndarray) -> bool:
    """Whether the point of largest y is drawn above the point of smallest y."""
    top, bottom = points[np.argmax(points[:, 1])], points[np.argmin(points[:, 1])]
    return bool(ax.transData.transform(top)[1] > ax.transData.transform(bottom)[1])


# --- the plotting functions ------------------------------------------------------------------


@pytest.mark.parametrize("y_axis", Y_AXES)
def test_plot_shape_points_the_y_axis_as_asked(shapes: list[mm.Shape], y_axis: YAxis) -> None:
    ax = plot.plot_shape(shapes[0], y_axis=y_axis)
    assert ax.yaxis_inverted() == (y_axis == "down")
    # on screen too: with y up, larger y is higher up
    assert _higher_on_screen(ax, np.asarray(shapes[0].contour)) == (y_axis == "up")
    ax = plot.plot_shape(shapes[0], y_axis=y_axis, exterior=True)
    assert ax.yaxis_inverted() == (y_axis == "down")


@pytest.mark.parametrize("y_axis", Y_AXES)
def test_plot_gallery_points_every_panel_and_says_so(shapes: list[mm.Shape], y_axis: YAxis) -> None:
    fig = plot.plot_gallery(shapes, columns=2, y_axis=y_axis)
    assert _pointing(fig) == {y_axis}
    assert f"y {y_axis}" in fig.get_suptitle()


@pytest.mark.parametrize("y_axis", Y_AXES)
@pytest.mark.parametrize("tile", [False, True])
def test_plot_landmarks_points_the_y_axis_as_asked(
    shapes: list[mm.Shape], y_axis: YAxis, tile: bool
) -> None:
    points = np.stack([np.asarray(s.contour)[::32] for s in shapes])
    fig = plot.plot_landmarks(points, tile=tile, y_axis=y_axis)
    assert _pointing(fig) == {y_axis}
    if not tile:
        assert f"y {y_axis}" in fig.axes[0].get_xlabel()
        fig = plot.plot_landmarks(points, align=False, y_axis=y_axis)
        assert _pointing(fig) == {y_axis}
        assert f"y {y_axis}" in fig.axes[0].get_xlabel()


@pytest.mark.parametrize("y_axis", Y_AXES)
def test_plot_all_landmarks_points_every_panel(
    tmp_path: Path, shapes: list[mm.Shape], y_axis: YAxis, monkeypatch: pytest.MonkeyPatch
) -> None:
    saved: list[set[str]] = []
    original = Figure.savefig

    def savefig(self: Figure, *args: Any, **kwargs: Any) -> None:
        saved.append(_pointing(self))
        original(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)
    contours = [s.contour for s in shapes]
    points = np.stack([np.asarray(c)[::32] for c in contours])
    pages = plot.plot_all_landmarks(
        (contours, points, None),
        tmp_path / "lm.png",
        per_page=2,
        y_axis=y_axis,
    )
    assert len(pages) == 2
    assert saved == [{y_axis}, {y_axis}]


@pytest.mark.parametrize("y_axis", Y_AXES)
def test_plot_match_points_the_y_axis_as_asked(shapes: list[mm.Shape], y_axis: YAxis) -> None:
    a, b = shapes[:2]
    fig = plot.plot_match(mm.match(a, b), a, b, y_axis=y_axis)
    assert _pointing(fig) == {y_axis}
    ax = fig.axes[0]
    assert _higher_on_screen(ax, np.asarray(ax.lines[0].get_xydata())) == (y_axis == "up")


@pytest.mark.parametrize("y_axis", Y_AXES)
def test_plot_modes_points_every_panel(shapes: list[mm.Shape], y_axis: YAxis) -> None:
    lm = mm.landmark(shapes, progress=None)
    fig = plot.plot_modes(mm.ShapeModel.fit(lm.points), n_modes=2, y_axis=y_axis)
    assert len(_shape_axes(fig)) == 2 * 3
    assert _pointing(fig) == {y_axis}


def test_every_plot_defaults_to_y_down_and_refuses_other_words(shapes: list[mm.Shape]) -> None:
    a, b = shapes[:2]
    points = np.stack([np.asarray(s.contour)[::32] for s in shapes])
    model = mm.ShapeModel.fit(points)
    m = mm.match(a, b)
    assert plot.plot_shape(a).yaxis_inverted()
    for fig in (
        plot.plot_gallery(shapes),
        plot.plot_landmarks(points),
        plot.plot_landmarks(points, tile=True),
        plot.plot_match(m, a, b),
        plot.plot_modes(model),
    ):
        assert _pointing(fig) == {"down"}
    for call in (
        lambda: plot.plot_shape(a, y_axis="upwards"),  # type: ignore[arg-type]
        lambda: plot.plot_gallery(shapes, y_axis="UP"),  # type: ignore[arg-type]
        lambda: plot.plot_landmarks(points, y_axis=True),  # type: ignore[arg-type]
        lambda: plot.plot_match(m, a, b, y_axis="y up"),  # type: ignore[arg-type]
        lambda: plot.plot_modes(model, y_axis=""),  # type: ignore[arg-type]
    ):
        with pytest.raises(ValueError, match="y_axis: expected 'down' or 'up'"):
            call()


# --- the report --------------------------------------------------------------------------------


def _record_report_figures(monkeypatch: pytest.MonkeyPatch) -> list[set[str]]:
    """Record the y directions of every shape figure the report encodes (not the curves)."""
    seen: list[set[str]] = []
    original = report._png

    def png(fig: Figure, dpi: float = 100.0) -> str:
        if _shape_axes(fig):
            seen.append(_pointing(fig))
        return original(fig, dpi)

    monkeypatch.setattr(report, "_png", png)
    return seen


@pytest.mark.parametrize("y_axis", [*Y_AXES, None])
def test_report_draws_thumbnails_reference_and_modes_as_asked(
    tmp_path: Path, shapes: list[mm.Shape], y_axis: str | None, monkeypatch: pytest.MonkeyPatch
) -> None:
    seen = _record_report_figures(monkeypatch)
    lm = mm.landmark(shapes, progress=None)
    kwargs = {} if y_axis is None else {"y_axis": y_axis}
    page = report.landmarks_report(lm, tmp_path / "r.html", **kwargs)
    # a thumbnail per shape, the reference, the modes
    assert len(seen) == len(shapes) + 2
    want = y_axis or "down"
    assert all(s == {want} for s in seen), seen
    assert f"<th>figures&#x27; y axis</th><td>{want}</td>" in page.read_text(encoding="utf-8")


def test_report_refuses_another_y_axis(tmp_path: Path, shapes: list[mm.Shape]) -> None:
    lm = mm.landmark(shapes, progress=None)
    with pytest.raises(ValueError, match="y_axis"):
        report.landmarks_report(lm, tmp_path / "r.html", y_axis="sideways")
    assert not (tmp_path / "r.html").exists()


# --- the command line's rule -------------------------------------------------------------------


def test_the_rule_of_each_input_kind() -> None:
    assert _y_axis_of_inputs(["a.png", "b.gif", "c.tif"]) == "down"
    assert _y_axis_of_inputs(["a.csv", "b.txt", "c.xy", "d.npy", "E.CSV"]) == "up"
    assert _y_axis_of_inputs(["a.tps"]) == "up"
    assert _y_axis_of_inputs(["a.pts"]) == "down"
    assert _y_axis_of_inputs(["mask_without_suffix"]) == "down"  # read as an image
    assert _y_axis_of_inputs(["a.csv", "b.png"]) == "down"  # any image: y down
    assert _y_axis_of_inputs([]) == "down"
    assert _y_axis_of_dataset("momocs:hearts") == "up"
    assert _y_axis_of_dataset("Momocs-nsfishes") == "up"
    assert _y_axis_of_dataset("imm_cardiac_lv:epi") == "down"


def test_the_rule_of_each_landmark_file(tmp_path: Path) -> None:
    points = np.stack([np.asarray(h)[::64] for h in mm.synthetic.hands(3)])
    for name in ("lm.tps", "lm.csv", "lm.npz", "lm.json"):
        mm.write_landmarks(tmp_path / name, points)
    mm.write_landmarks(tmp_path / "pts", points, fmt="pts")
    assert _y_axis_of_landmark_file(tmp_path / "lm.tps", None) == "up"
    assert _y_axis_of_landmark_file(tmp_path / "lm.csv", "tps") == "up"
    for name in ("lm.csv", "lm.npz", "lm.json", "pts"):
        assert _y_axis_of_landmark_file(tmp_path / name, None) == "down", name


@pytest.fixture
def record_figures(monkeypatch: pytest.MonkeyPatch) -> dict[str, set[str]]:
    """Every figure a command saves: file name -> the directions of its shape axes.

    Figures without shape axes (the measure curves) are left out; the report's inline figures
    are recorded under ``report.html``.
    """
    from medialmark.plot import landmarks, match, model, shapes

    seen: dict[str, set[str]] = {}
    for module in (landmarks, match, model, shapes):
        original = module._save

        def save(fig: Figure, path: Any, original: Any = original) -> None:
            if path is not None and _shape_axes(fig):
                seen.setdefault(Path(path).name, set()).update(_pointing(fig))
            original(fig, path)

        monkeypatch.setattr(module, "_save", save)
    encode = report._png

    def png(fig: Figure, dpi: float = 100.0) -> str:
        if _shape_axes(fig):
            seen.setdefault("report.html", set()).update(_pointing(fig))
        return encode(fig, dpi)

    monkeypatch.setattr(report, "_png", png)
    return seen


def _mask_folder(folder: Path, count: int) -> list[Path]:
    from PIL import Image

    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for i, h in enumerate(mm.synthetic.hands(count, seed=4)):
        mask = mm.synthetic.rasterize(h, 512, 512)
        paths.append(folder / f"hand{i}.png")
        Image.fromarray(mask.astype(np.uint8) * 255).save(paths[-1])
    return paths


def _outline_folder(folder: Path, count: int) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    return [
        write_outline(folder / f"hand{i}.csv", h)
        for i, h in enumerate(mm.synthetic.hands(count, seed=4))
    ]


LANDMARK_FIGURES = {"landmarks.png", "landmarks_p1.png", "shapes.png", "match.png", "report.html"}


@pytest.mark.parametrize(
    ("kind", "given", "want"),
    [
        ("outlines", None, "up"),
        ("masks", None, "down"),
        ("mixed", None, "down"),
        ("outlines", "down", "down"),
        ("masks", "up", "up"),
    ],
)
def test_landmark_picks_the_y_axis_from_its_inputs(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    record_figures: dict[str, set[str]],
    kind: str,
    given: str | None,
    want: str,
) -> None:
    folder = tmp_path / "in"
    if kind in ("outlines", "mixed"):
        _outline_folder(folder, 3)
    if kind in ("masks", "mixed"):
        _mask_folder(folder, 3 if kind == "masks" else 1)
    out = tmp_path / "out"
    extra = [] if given is None else ["--y-axis", given]
    code, _, err = run_main(
        capsys, "landmark", str(folder), "--out", str(out), "--plot", "--report", *extra
    )
    assert code == cli.EXIT_OK, err
    assert set(record_figures) == LANDMARK_FIGURES
    assert all(v == {want} for v in record_figures.values()), record_figures
    assert json.loads((out / "summary.json").read_text())["parameters"]["y_axis"] == want


def test_only_the_drawing_changes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "in"
    _outline_folder(folder, 3)
    outs = {}
    for y in Y_AXES:
        outs[y] = tmp_path / y
        code, _, err = run_main(
            capsys, "landmark", str(folder), "--out", str(outs[y]), "--plot", "--y-axis", y
        )
        assert code == cli.EXIT_OK, err
    for name in ("landmarks.csv", "landmarks.npz", "landmarks.json", "landmarks.tps", "costs.csv"):
        assert (outs["down"] / name).read_bytes() == (outs["up"] / name).read_bytes(), name
    for p in (outs["down"] / "pts").iterdir():
        assert p.read_bytes() == (outs["up"] / "pts" / p.name).read_bytes()
    assert (outs["down"] / "shapes.png").read_bytes() != (outs["up"] / "shapes.png").read_bytes()


@pytest.mark.parametrize(
    ("kind", "given", "want"),
    [("outlines", None, "up"), ("masks", None, "down"), ("outlines", "down", "down")],
)
def test_match_picks_the_y_axis_from_a_and_b(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    record_figures: dict[str, set[str]],
    kind: str,
    given: str | None,
    want: str,
) -> None:
    make = _outline_folder if kind == "outlines" else _mask_folder
    a, b = make(tmp_path / "in", 2)
    extra = [] if given is None else ["--y-axis", given]
    code, _, err = run_main(
        capsys, "match", str(a), str(b), "--plot", str(tmp_path / "m.png"), *extra
    )
    assert code == cli.EXIT_OK, err
    assert record_figures == {"m.png": {want}}


@pytest.mark.parametrize(
    ("source", "given", "want"),
    [
        ("tps", None, "up"),  # a TPS file of its own: tpsDig's y up
        ("pts", None, "down"),  # ISBE .pts: image coordinates
        ("masks", None, "down"),  # landmarks.tps of a landmark run on masks: its inputs' y down
        ("outlines", None, "up"),  # landmarks.csv of a run on outline files
        ("tps", "down", "down"),
        ("masks", "up", "up"),
    ],
)
def test_model_picks_the_y_axis_of_its_landmark_file(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    record_figures: dict[str, set[str]],
    source: str,
    given: str | None,
    want: str,
) -> None:
    if source in ("tps", "pts"):
        points = np.stack([np.asarray(h)[::64] for h in mm.synthetic.hands(4)])
        path = tmp_path / ("lm.tps" if source == "tps" else "pts")
        mm.write_landmarks(path, points, fmt=source)
    else:
        make = _outline_folder if source == "outlines" else _mask_folder
        make(tmp_path / "in", 3)
        lm_out = tmp_path / "lm"
        code, _, err = run_main(capsys, "landmark", str(tmp_path / "in"), "--out", str(lm_out))
        assert code == cli.EXIT_OK, err
        path = lm_out / ("landmarks.tps" if source == "masks" else "landmarks.csv")
    extra = [] if given is None else ["--y-axis", given]
    code, _, err = run_main(
        capsys, "model", str(path), "--out", str(tmp_path / "m"), "--n-samples", "20", *extra
    )
    assert code == cli.EXIT_OK, err
    assert record_figures == {"modes.png": {want}}


@pytest.mark.parametrize(("given", "want"), [(None, "up"), ("down", "down")])
def test_evaluate_picks_the_y_axis_from_its_inputs(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    record_figures: dict[str, set[str]],
    given: str | None,
    want: str,
) -> None:
    _outline_folder(tmp_path / "in", 4)
    extra = [] if given is None else ["--y-axis", given]
    code, _, err = run_main(
        capsys,
        "evaluate",
        str(tmp_path / "in"),
        "--out",
        str(tmp_path / "e"),
        "--n-samples",
        "20",
        "--max-modes",
        "2",
        "--report",
        *extra,
    )
    assert code == cli.EXIT_OK, err
    assert {"modes_medial.png", "modes_arclength.png", "report.html"} <= set(record_figures)
    assert all(v == {want} for v in record_figures.values()), record_figures


@pytest.mark.parametrize("command", ["landmark", "match", "model", "evaluate", "demo"])
def test_help_documents_the_y_axis_rule(capsys: pytest.CaptureFixture[str], command: str) -> None:
    with pytest.raises(SystemExit):
        cli.main([command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--y-axis {down,up}" in text
    assert "only the drawing changes" in text
    rule = {
        "landmark": "down (image coordinates) when any input is an image",
        "match": "down when either is an image",
        "model": "up for .tps",
        "evaluate": "up for momocs:<set>, down for imm_cardiac_lv",
        "demo": "the synthetic shapes are in image coordinates",
    }[command]
    assert rule in text


def test_a_wrong_y_axis_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["match", "a.csv", "b.csv", "--y-axis", "sideways"])
    assert exc.value.code == cli.EXIT_ERROR
    assert "--y-axis" in capsys.readouterr().err
