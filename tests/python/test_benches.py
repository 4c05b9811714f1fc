"""Every benchmark script runs at its smallest size, so none rots unnoticed.

Each script runs in a subprocess (``python benches/<script>.py`` with the arguments that make it
small and fast) and must exit 0. A script is skipped, with the reason, when the shared data or a
peer it cannot run without is missing; peers a script treats as optional (OpenCV, fdasrsf in
some) are left to the script.
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

from medialmark import datasets

BENCHES = Path(__file__).resolve().parents[2] / "benches"


# script -> (arguments, shared data folders it needs, modules it needs). "{tmp}" is a scratch
# folder of the test.
SMALLEST: dict[str, tuple[list[str], tuple[str, ...], tuple[str, ...]]] = {
    "compare_groupwise.py": (["--sizes", "3"], (), ("scipy", "skimage")),
    "compare_matching.py": (["--pairs", "1"], (), ("scipy",)),
    # No size options: its sizes are the comparison itself (about half a minute).
    "compare_shape_core.py": ([], (), ("scipy", "skimage", "shapely", "triangle")),
    "correspondence_gt.py": (
        [
            *("--set", "kimia", "--pairs", "2", "--turns", "2"),
            *("--methods", "medialmark,even arc length"),
        ],
        ("kimia99_rotnorm",),
        ("scipy",),
    ),
    "group_gt.py": (
        ["--set", "kimia", "--groups", "1", "--size", "6", "--variants", "noisy"],
        ("kimia99_rotnorm",),
        ("scipy",),
    ),
    "landmark_transfer.py": (
        ["--sets", "hearts", "--pairs", "3"],
        ("momocs_outlines",),
        ("fdasrsf",),
    ),
    # Hearts: the one set with human landmarks, so the transfer measures run too.
    "reference_choice.py": (
        ["--sets", "hearts", "--seeds", "1"],
        ("momocs_outlines",),
        (),
    ),
    "scale.py": (
        ["--sizes", "6", "--exact-sizes", "6", "--no-snapshot", "--cache", "{tmp}"],
        ("mpeg7_ce1_partb", "kimia99_rotnorm"),
        ("PIL",),
    ),
    "sliding.py": (
        ["--shapes", "8", "--repeats", "2", "--max-iter", "2"],
        ("momocs_outlines",),
        (),
    ),
    "table1.py": (
        ["--datasets", "imm_cardiac_lv", "--n-samples", "20", "--no-plot", "--out", "{tmp}"],
        ("imm_cardiac_lv",),
        (),
    ),
    "table1_diagnosis.py": (
        ["--datasets", "imm_cardiac_lv", "--k", "1"],
        ("imm_cardiac_lv",),
        (),
    ),
    "transfer_floor.py": (
        ["--pairs", "3", "--imm-pairs", "3"],
        ("momocs_outlines",),
        ("fdasrsf",),
    ),
}


def test_every_bench_script_is_listed() -> None:
    scripts = sorted(p.name for p in BENCHES.glob("*.py") if not p.name.startswith("_"))
    assert scripts == sorted(SMALLEST)


@pytest.mark.parametrize("script", sorted(SMALLEST))
def test_bench_runs_at_its_smallest_size(script: str, tmp_path: Path) -> None:
    args, data, modules = SMALLEST[script]
    for folder in data:
        if not datasets.available(folder):
            pytest.skip(f"{script}: shared data {folder} not found under {datasets.data_root()}")
    for name in modules:
        if importlib.util.find_spec(name) is None:
            pytest.skip(f"{script}: needs {name} (pip install '.[bench]')")
    argv = [a.replace("{tmp}", str(tmp_path / "out")) for a in args]
    env = {**os.environ, "MPLBACKEND": "Agg"}
    r = subprocess.run(
        [sys.executable, str(BENCHES / script), *argv],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=900,
        check=False,
    )
    assert r.returncode == 0, f"{script} {' '.join(argv)}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}"
