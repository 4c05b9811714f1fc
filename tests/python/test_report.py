"""The HTML report (``medialmark.report``; ``landmark --report``, ``evaluate --report``): it is
self-contained, every image decodes, the flagged shapes come first and can be filtered, and a
headless browser runs its script without errors."""

from __future__ import annotations

import base64
import io
import json
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm

from .test_cli import run

pytest.importorskip("matplotlib")


class _Page(HTMLParser):
    """Every tag with its attributes, and the text of inline scripts."""

    def __init__(self) -> None:
        super().__init__()
        self.tags: list[tuple[str, dict[str, str | None]]] = []
        self.scripts: list[str] = []
        self._in_script = False

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.tags.append((tag, dict(attrs)))
        self._in_script = tag == "script"

    def handle_endtag(self, tag: str) -> None:
        if tag == "script":
            self._in_script = False

    def handle_data(self, data: str) -> None:
        if self._in_script:
            self.scripts.append(data)


def parse(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


def check_self_contained(path: Path) -> _Page:
    from matplotlib.image import imread

    page = parse(path)
    text = path.read_text(encoding="utf-8")
    assert not re.search(r"""(src|href)\s*=\s*["']?\s*(https?:)?//""", text, re.I)
    assert "@import" not in text and "url(" not in text
    for tag, attrs in page.tags:
        if tag == "script":
            assert "src" not in attrs  # inline only
        if tag == "link":
            raise AssertionError(f"external resource {attrs}")
    imgs = [a["src"] for t, a in page.tags if t == "img"]
    assert imgs
    for src in imgs:
        assert src is not None and src.startswith("data:image/png;base64,")
        raw = base64.b64decode(src.split(",", 1)[1], validate=True)
        img = imread(io.BytesIO(raw), format="png")
        assert img.shape[0] > 20 and img.shape[1] > 20
    return page


def rows(page: _Page) -> list[dict[str, str | None]]:
    return [a for t, a in page.tags if t == "tr" and "data-index" in a]


@pytest.fixture(scope="module")
def bad_group() -> tuple[list[mm.Shape], np.ndarray, list[str]]:
    """Eight hands with even landmarks; shape 3 reversed, shape 6 with ten landmarks piled."""
    shapes = [mm.Shape.from_points(h) for h in mm.synthetic.hands(8, seed=2)]
    pts = []
    for s in shapes:
        c = s.contour
        pts.append(c[np.linspace(0, len(c), 40, endpoint=False).astype(int)])
    points = np.stack(pts)
    points[3] = points[3, ::-1]
    points[6, 10:20] = points[6, 20]
    return shapes, points, [f"hand{i}.png" for i in range(len(shapes))]


def test_report_is_self_contained_and_flagged_first(
    bad_group: tuple[list[mm.Shape], np.ndarray, list[str]], tmp_path: Path
) -> None:
    from medialmark.report import write_report

    shapes, points, names = bad_group
    out = write_report(
        tmp_path / "report.html",
        contours=[s.contour for s in shapes],
        points=points,
        names=names,
        reference=0,
        failed=[("broken.png", "mask has no foreground pixels")],
        parameters={"gamma": 1 / 3, "method": "medial"},
        timings={"landmark": 1.5},
    )
    page = check_self_contained(out)
    # thumbnails of all shapes, the reference, the modes
    assert len([1 for t, _ in page.tags if t == "img"]) == len(shapes) + 2
    got = rows(page)
    # flagged first, worst first: one flag each, then the larger gap
    assert [r["data-index"] for r in got[:2]] == ["6", "3"]
    assert [r["data-flagged"] for r in got] == ["1", "1"] + ["0"] * 6
    assert got[0]["data-flags"] == "gap" and got[1]["data-flags"] == "order"
    ids = {a.get("id") for _, a in page.tags}
    assert {"flagged-only", "flag-kind", "name-filter", "shapes-table"} <= ids
    assert "#flagged" in "".join(page.scripts)
    text = out.read_text(encoding="utf-8")
    assert "broken.png" in text and "mask has no foreground pixels" in text
    assert "2 of 8 shapes flagged" in text
    assert "% of the variance" in text
    assert 'id="measures"' not in text  # no curves without a Table1


def test_report_shows_pose_flags_and_the_groups_advice(
    bad_group: tuple[list[mm.Shape], np.ndarray, list[str]], tmp_path: Path
) -> None:
    """Shapes flagged only for their pose carry that kind (the filter finds them), and the
    group-level advice of most shapes' poses being unsure heads the table."""
    from medialmark.quality import assess
    from medialmark.report import write_report

    shapes, points, names = bad_group
    contours = [s.contour for s in shapes]
    margins = np.array([np.nan, 1.1, 1.05, 3.0, 1.2, 1.0, 3.0, 1.1])
    spread = np.linspace(0.0, 2.0 * np.pi, len(shapes), endpoint=False)
    quality = assess(contours, points, rotations=spread, pose_margins=margins, reference=0)
    out = write_report(
        tmp_path / "report.html",
        contours=contours,
        points=points,
        names=names,
        quality=quality,
        reference=0,
    )
    page = check_self_contained(out)
    flags = {r["data-index"]: r["data-flags"] for r in rows(page)}
    assert flags["1"] == "unsure" and flags["3"] == "order" and flags["6"] == "gap"
    assert flags["2"] == "unsure" and flags["0"] == ""
    text = out.read_text(encoding="utf-8")
    assert '<option value="unsure">' in text and '<option value="turned">' in text
    assert '<option value="mirror">' in text
    assert "5 of 7 shapes have an unsure pose" in text
    assert "pose=&#x27;fixed&#x27;" in text


def test_landmarks_report_and_evaluate_curves(tmp_path: Path) -> None:
    from medialmark.evaluate import compare_models
    from medialmark.report import landmarks_report, write_report

    outlines = mm.synthetic.hands(6, seed=0)
    lm = mm.landmark(outlines, progress=False)
    out = landmarks_report(lm, tmp_path / "lm.html", title="landmarks")
    check_self_contained(out)
    assert len(rows(parse(out))) == 6

    table = compare_models(outlines, n_samples=50, max_modes=3, names=[f"h{i}" for i in range(6)])
    med = table.results["medial"]
    out = write_report(
        tmp_path / "eval.html",
        contours=[s.contour for s in lm.shapes],
        points=med.points,
        names=table.sources,
        reference=med.reference,
        model=med.model,
        table=table,
    )
    page = check_self_contained(out)
    text = out.read_text(encoding="utf-8")
    assert 'id="measures"' in text and "lower is better" in text
    assert table.units in text
    assert "even arc length" in text  # the Table 1 rows
    assert len([1 for t, _ in page.tags if t == "img"]) == 6 + 3


# --------------------------------------------------------------------------------------------
# the command line
# --------------------------------------------------------------------------------------------


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return run(*args, timeout=600)  # a report takes longer than the other commands


def write_hands(folder: Path, count: int) -> None:
    folder.mkdir(parents=True)
    for i, h in enumerate(mm.synthetic.hands(count, seed=4)):
        np.savetxt(folder / f"hand{i:02d}.csv", np.asarray(h), delimiter=",")
    # three collinear points: an outline, but one with no inside (a shorter file is a note)
    (folder / "zz_broken.csv").write_text("x,y\n0,0\n1,1\n2,2\n")


def test_cli_landmark_report(tmp_path: Path) -> None:
    write_hands(tmp_path / "in", 5)
    r = run_cli("landmark", str(tmp_path / "in"), "--out", str(tmp_path / "out"), "--report")
    assert r.returncode == 2, r.stderr  # the broken input
    report = tmp_path / "out" / "report.html"
    page = check_self_contained(report)
    assert len(rows(page)) == 5
    text = report.read_text(encoding="utf-8")
    assert "zz_broken.csv" in text
    assert "Timings" in text and "Parameters" in text
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert "report.html" in summary["outputs"]


def test_cli_evaluate_report(tmp_path: Path) -> None:
    write_hands(tmp_path / "in", 5)
    r = run_cli(
        "evaluate",
        str(tmp_path / "in"),
        "--out",
        str(tmp_path / "out"),
        "--report",
        "--n-samples",
        "50",
        "--max-modes",
        "3",
    )
    assert r.returncode == 2, r.stderr
    report = tmp_path / "out" / "report.html"
    page = check_self_contained(report)
    assert len(rows(page)) == 5
    text = report.read_text(encoding="utf-8")
    assert "lower is better" in text and "zz_broken.csv" in text


# --------------------------------------------------------------------------------------------
# a real browser
# --------------------------------------------------------------------------------------------


def _browser() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    pytest.skip("no chromium on PATH (apt-get install chromium; .ci/run installs it)")


def test_report_in_a_headless_browser(
    bad_group: tuple[list[mm.Shape], np.ndarray, list[str]], tmp_path: Path
) -> None:
    from medialmark.report import write_report

    browser = _browser()
    shapes, points, names = bad_group
    out = write_report(
        tmp_path / "report.html",
        contours=[s.contour for s in shapes],
        points=points,
        names=names,
        reference=0,
    )
    common = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run"]
    shot = tmp_path / "report.png"
    r = subprocess.run(
        [
            *common,
            "--enable-logging=stderr",
            "--v=0",
            f"--screenshot={shot}",
            "--window-size=1400,2000",
            out.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    console = [ln for ln in r.stderr.splitlines() if "CONSOLE" in ln or "Uncaught" in ln]
    assert not console, "\n".join(console)
    assert shot.exists() and shot.stat().st_size > 10_000, r.stderr[-2000:]
    # the script ran: with #flagged only the two flagged rows stay visible
    r = subprocess.run(
        [*common, "--dump-dom", out.as_uri() + "#flagged"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    dom = r.stdout
    assert 'data-ready="1"' in dom, r.stderr[-2000:]
    visible = re.findall(r'<tr class="[^"]*" data-index="(\d+)"(?![^>]*hidden)[^>]*>', dom)
    assert visible == ["6", "3"], visible
    assert "2 of 8 shapes shown" in dom
