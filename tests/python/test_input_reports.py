"""What a user is told about a folder of inputs: dropped mask components as one grouped warning
kind (``ComponentWarning``), and entries that cannot be read (broken symbolic links, no read
permission) as bad inputs of the batch, on the command line and in the API."""

from __future__ import annotations

import json
import os
import warnings
from pathlib import Path

import numpy as np
import pytest

import medialmark as mm
from medialmark import cli
from medialmark._inputs import ComponentWarning, InputWarning, build_shapes

from .test_cli import run_main

needs_symlinks = pytest.mark.skipif(not hasattr(os, "symlink"), reason="no os.symlink")


def _ellipse_with_specks(width: float, specks: int = 1) -> np.ndarray:
    """An 80 × 80 mask: an ellipse, and ``specks`` 3 × 3 (then 2 × 2) blobs away from it."""
    yy, xx = np.mgrid[:80, :80]
    mask = np.zeros((80, 80), np.uint8)
    mask[((xx - 38) / width) ** 2 + ((yy - 40) / 16) ** 2 < 1] = 255
    mask[70:73, 5:8] = 255  # 9 pixels
    if specks > 1:
        mask[2:4, 70:72] = 255  # 4 pixels
    return mask


def _write_masks(folder: Path, count: int) -> list[Path]:
    """``count`` masks with a speck each (mask 2 with two), written as PNG files."""
    image = pytest.importorskip("PIL.Image")
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for i in range(count):
        p = folder / f"blob{i}.png"
        image.fromarray(_ellipse_with_specks(22 + i, specks=2 if i == 2 else 1)).save(p)
        paths.append(p)
    return paths


def _cannot_lock_files_here(tmp_path: Path) -> bool:
    """True when a file of mode 000 can still be read: root (or CAP_DAC_OVERRIDE) reads all."""
    if hasattr(os, "geteuid") and os.geteuid() != 0:
        return False
    probe = tmp_path / "probe"
    probe.write_bytes(b"x")
    probe.chmod(0)
    try:
        probe.read_bytes()
    except PermissionError:
        return False
    finally:
        probe.chmod(0o600)
    return True


# ------------------------------------------------------------------------------------------
# 1. the dropped components: one warning class, grouped like the others, in summary.json
# ------------------------------------------------------------------------------------------


def test_as_shape_says_dropped_components_once_as_a_component_warning(tmp_path: Path) -> None:
    (p,) = _write_masks(tmp_path, 1)
    for x, source in ((p, str(p)), (_ellipse_with_specks(22) > 0, "mask")):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            shape = mm.as_shape(x)
        assert shape.dropped_components == [9]
        assert [(w.category, str(w.message)) for w in caught] == [
            (
                ComponentWarning,
                f"{source}: kept the largest foreground component and dropped 1 smaller one "
                "of 9 pixels",
            )
        ]
        (w,) = caught
        assert isinstance(w.message, ComponentWarning) and isinstance(w.message, InputWarning)
        assert w.message.source == source and w.message.dropped == [9]
        assert w.filename == __file__  # it points at the line that called as_shape
    # An "error" filter raises it, not the core's plain UserWarning.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ComponentWarning, match="dropped 1 smaller one of 9 pixels"):
            mm.as_shape(p)


@pytest.mark.parametrize("count", [4, 10])  # built on one thread, and on a thread pool (> 8)
def test_build_shapes_records_component_warnings_only(tmp_path: Path, count: int) -> None:
    paths = _write_masks(tmp_path, count)
    built = build_shapes(paths)
    assert [w.category for w in built.warnings] == [ComponentWarning] * count
    assert [getattr(w.message, "source", None) for w in built.warnings] == [str(p) for p in paths]
    assert "dropped 2 smaller ones of 9, 4 pixels" in str(built.warnings[2].message)


@pytest.mark.parametrize("count", [6, 10])
def test_cli_groups_the_dropped_component_warnings(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], count: int
) -> None:
    paths = _write_masks(tmp_path / "in", count)
    code, _, err = run_main(capsys, "landmark", str(tmp_path / "in"), "--out", str(tmp_path / "o"))
    assert code == cli.EXIT_OK, err
    lines = [ln for ln in err.splitlines() if "component" in ln]
    assert lines == [
        f"medialmark: warning: {count} inputs: the mask has more than one foreground "
        "component: the largest is kept, the smaller ones are dropped "
        f"({paths[0]}, {paths[1]}, {paths[2]} and {count - 3} more; every one is in "
        "summary.json)"
    ], err
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["input_warnings"] == [
        f"{p}: kept the largest foreground component and dropped "
        + ("2 smaller ones of 9, 4 pixels" if i == 2 else "1 smaller one of 9 pixels")
        for i, p in enumerate(paths)
    ]
    assert summary["failed"] == []


def test_cli_names_each_of_a_few_dropped_component_warnings(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    paths = _write_masks(tmp_path / "in", 3)  # GROUP_WARNINGS: not grouped
    code, _, err = run_main(capsys, "landmark", str(tmp_path / "in"), "--out", str(tmp_path / "o"))
    assert code == cli.EXIT_OK, err
    lines = [ln for ln in err.splitlines() if "component" in ln]
    assert lines == [
        f"medialmark: warning: {p}: kept the largest foreground component and dropped "
        + ("2 smaller ones of 9, 4 pixels" if i == 2 else "1 smaller one of 9 pixels")
        for i, p in enumerate(paths)
    ], err


# ------------------------------------------------------------------------------------------
# 2. entries that cannot be read are bad inputs, with the reason
# ------------------------------------------------------------------------------------------


@needs_symlinks
def test_broken_symlink_of_a_folder_is_a_bad_input(tmp_path: Path) -> None:
    paths = _write_masks(tmp_path / "in", 3)
    gone = tmp_path / "in" / "gone.png"
    os.symlink(tmp_path / "elsewhere.png", gone)
    os.symlink("loop.csv", tmp_path / "in" / "loop.csv")
    os.symlink(tmp_path / "notes.md", tmp_path / "in" / "notes.md")  # not an input suffix
    found, bad, skipped = mm.expand_inputs(tmp_path / "in")
    assert found == paths
    assert bad == [
        (str(gone), f"broken symbolic link to {tmp_path / 'elsewhere.png'}"),
        (str(tmp_path / "in" / "loop.csv"), "a loop of symbolic links, through loop.csv"),
    ]
    assert skipped == [tmp_path / "in" / "notes.md"]  # named in the note on skipped files
    # a glob, and the link given by name
    assert mm.expand_inputs(str(tmp_path / "in" / "*.png"))[:2] == (paths, bad[:1])
    assert mm.expand_inputs([gone])[1] == bad[:1]
    assert mm.expand_inputs(str(tmp_path / "in" / "gone*"))[:2] == ([], bad[:1])


@needs_symlinks
def test_api_landmark_of_a_folder_leaves_out_a_broken_symlink(tmp_path: Path) -> None:
    paths = _write_masks(tmp_path / "in", 3)
    gone = tmp_path / "in" / "gone.png"
    os.symlink(tmp_path / "elsewhere.png", gone)
    reason = f"broken symbolic link to {tmp_path / 'elsewhere.png'}"
    with pytest.warns(UserWarning, match=r"^landmark: left out 1 of 4 inputs: ") as record:
        lm = mm.landmark(str(tmp_path / "in"))
    assert lm.sources == [str(p) for p in paths]
    assert lm.failed == [(str(gone), reason)]
    assert any(f"{gone} ({reason})" in str(w.message) for w in record)


@needs_symlinks
def test_cli_reports_a_broken_symlink_and_finishes_the_rest(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _write_masks(tmp_path / "in", 3)
    gone = tmp_path / "in" / "gone.png"
    os.symlink(tmp_path / "elsewhere.png", gone)
    line = f"medialmark: error: {gone}: broken symbolic link to {tmp_path / 'elsewhere.png'}"
    code, out, err = run_main(
        capsys, "landmark", str(tmp_path / "in"), "--out", str(tmp_path / "o")
    )
    assert code == cli.EXIT_PARTIAL, err
    assert line in err.splitlines(), err
    assert "3 shapes" in out and "1 input(s) failed" in out
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["n_shapes"] == 3
    assert summary["failed"] == [
        {"source": str(gone), "message": f"broken symbolic link to {tmp_path / 'elsewhere.png'}"}
    ]
    code, _, err = run_main(
        capsys, "landmark", str(tmp_path / "in"), "--out", str(tmp_path / "s"), "--strict"
    )
    assert code == cli.EXIT_ERROR and err.splitlines()[-1] == line, err


def test_unreadable_files_of_a_folder_are_bad_inputs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    if _cannot_lock_files_here(tmp_path):
        pytest.skip("running as root (or with CAP_DAC_OVERRIDE): a file of mode 000 is readable")
    paths = _write_masks(tmp_path / "in", 3)
    locked = [tmp_path / "in" / "locked.csv", tmp_path / "in" / "locked.png"]
    locked[0].write_text("x,y\n0,0\n1,0\n1,1\n0,1\n")
    locked[1].write_bytes(paths[0].read_bytes())
    for p in locked:
        p.chmod(0)
    try:
        found, bad, _ = mm.expand_inputs(tmp_path / "in")
        assert found == paths
        assert bad == [(str(p), "permission denied") for p in locked]
        code, _, err = run_main(
            capsys, "landmark", str(tmp_path / "in"), "--out", str(tmp_path / "o")
        )
        assert code == cli.EXIT_PARTIAL, err
        for p in locked:
            assert f"medialmark: error: {p}: permission denied" in err.splitlines(), err
        summary = json.loads((tmp_path / "o" / "summary.json").read_text())
        assert summary["failed"] == [
            {"source": str(p), "message": "permission denied"} for p in locked
        ]
        assert summary["n_shapes"] == 3
    finally:
        for p in locked:
            p.chmod(0o600)
