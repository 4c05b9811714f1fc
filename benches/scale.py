"""Groupwise landmarking at scale (issue 6): time and peak memory of ``mm.landmark`` for S shapes.

    python benches/scale.py [--sizes 100,1000,10000] [--exact-sizes 100,1000]
        [--reference auto] [--candidates 16] [--seed 0] [--cache DIR] [--json OUT]
    python benches/scale.py --from-json OUT    # re-print the tables of a run

Shapes
------
The sources are the 1400 MPEG-7 CE-Shape-1 part B GIFs (``mpeg7_paths()``, sorted by class and
instance) followed by the 99 Kimia-99 PNGs (``kimia_paths()``): 1499 real masks. The first S
inputs of the list "originals, then augmented copies" are used, so S <= 1400 uses real MPEG-7
masks only (S = 1000: the first 50 classes, 20 masks each) and S = 10 000 adds 8501 augmented
copies. The classes are mixed: that is fine for timing (every pair is matched whatever it looks
like), but the landmarks of such a set are not a meaningful shape model.

Augmentation (numpy only, seeded, :func:`_augment.augment`, shared with reference_choice.py)
--------------------------------------------------------------------------------------------
Augmented copy ``a = 0, 1, ...`` is variant ``v = a // 1499 + 1`` of source ``a % 1499`` (one
variant of every source before the second of any), drawn with
``numpy.random.default_rng([seed, source, v])`` so a copy does not depend on how many others were
made. The source mask is cropped to its foreground bounding box and mapped by

* a similarity: rotation uniform in +-20 degrees, scale uniform in [0.8, 1.2], and a translation
  uniform within the slack of a canvas 10 % larger (plus a margin of 8 px + the elastic amplitude)
  than the transformed bounding box, so the shape stays inside the padded canvas; composed with
* a small smooth elastic displacement ``d(p) = sum_k a_k sin(2 pi (f_k . p / W) + phi_k)`` per
  axis, three terms with integer frequencies ``f_k`` in {0, 1, 2}^2 \\ {0} over the canvas,
  random phases, and amplitudes scaled so that ``sum_k |a_k|`` is 3 px (the displacement never
  exceeds 3 px; its gradient stays far below 1, so the warp is one-to-one);

applied by inverse mapping: output pixel ``p`` takes the source pixel nearest to
``similarity^-1(p + d(p))`` (nearest-neighbour sampling of the binary mask). Copies are written as
binary PGM (P5, 0 background / 255 object) into ``<cache>/aug-v1-seed<seed>/`` (default cache:
``<system temp dir>/medialmark-scale``) with a ``manifest.json`` (seed, parameters, sources,
files); a later run with the same seed, parameters and sources reuses them and only makes the
missing ones.

Measurements
------------
Each (S, reference mode) runs in a fresh subprocess, so the peak resident memory
(``getrusage(RUSAGE_SELF).ru_maxrss``) is that run's. The child first builds the S Shapes alone
(``mm.as_shape`` in a loop: "build"), drops them, then times ``mm.landmark(paths, progress=False,
reference=..., candidates=..., seed=...)`` on the paths (which builds them again: "landmark");
"matching" = landmark - build. Matches counted: ``C (S - 1) + (S - 1)``, the ``C`` cost rows
(``C = len(lm.cost_rows)``; ``C = S`` for exact, i.e. all ``S (S - 1)`` ordered pairs) plus the
``S - 1`` transfers from the reference (each of those offers ``density`` times as many
candidates on the other shape, so it costs more than a cost-row match). The
growth table gives, between consecutive sizes of the same mode, the ratios of S, time and
memory and the exponent ``log(ratio) / log(S ratio)``; memory growth is also given for the
increment over the child's resident memory right after ``import medialmark``.
"""

from __future__ import annotations

import argparse
import inspect
import json
import math
import os
import subprocess
import sys
import tempfile
import time
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from _augment import AUG_PARAMS, AUG_VERSION, augmented_copy, source_paths, write_pgm
from _support import peak_rss_mib


def default_cache() -> Path:
    """``<system temp dir>/medialmark-scale``."""
    return Path(tempfile.gettempdir()) / "medialmark-scale"


def _cache_dir(cache: Path, seed: int) -> Path:
    return cache / f"aug-v{AUG_VERSION}-seed{seed}"


def dataset_paths(
    count: int, cache: Path, seed: int = 0, *, create: bool = True, verbose: bool = True
) -> list[Path]:
    """The first ``count`` inputs: the real masks, then augmented copies from the cache.

    Missing copies are made and the manifest updated when ``create``; otherwise a missing copy is
    a ``FileNotFoundError``.
    """
    sources = source_paths()
    if count <= len(sources):
        return sources[:count]
    need = count - len(sources)
    folder = _cache_dir(cache, seed)
    manifest_path = folder / "manifest.json"
    header = {
        "version": AUG_VERSION,
        "seed": seed,
        "params": AUG_PARAMS,
        "sources": [str(p) for p in sources],
    }
    files: list[str] = []
    if manifest_path.is_file():
        old = json.loads(manifest_path.read_text(encoding="utf-8"))
        if all(old.get(k) == v for k, v in header.items()):
            # Keep the unbroken prefix of present files: copy i must be file i.
            for i, f in enumerate(old.get("files", [])):
                if not (f.startswith(f"{i:05d}_") and (folder / f).is_file()):
                    break
                files.append(f)
    if len(files) < need:
        if not create:
            raise FileNotFoundError(f"{folder}: {len(files)} of {need} augmented copies cached")
        folder.mkdir(parents=True, exist_ok=True)
        t0 = time.perf_counter()
        for i in range(len(files), need):
            src, variant, mask = augmented_copy(sources, i, seed)
            name = f"{i:05d}_{sources[src].stem}_v{variant}.pgm"
            write_pgm(folder / name, mask)
            files.append(name)
            if verbose and (i + 1) % 500 == 0:
                print(
                    f"  augmented {i + 1}/{need} ({time.perf_counter() - t0:.0f} s)",
                    file=sys.stderr,
                    flush=True,
                )
            if (i + 1) % 1000 == 0 or i + 1 == need:
                tmp = manifest_path.with_suffix(".tmp")
                tmp.write_text(json.dumps({**header, "files": files}, indent=1), encoding="utf-8")
                tmp.replace(manifest_path)
    return [*sources, *(folder / f for f in files[:need])]


# ------------------------------------------------------------------------------------------
# One measurement (child process)
# ------------------------------------------------------------------------------------------


def landmark_kwargs(reference: str, candidates: int, seed: int) -> dict[str, Any]:
    """Keyword arguments selecting the reference mode, or {} for the legacy API (exact only)."""
    import medialmark as mm

    if "reference" in inspect.signature(mm.landmark).parameters:
        return {"reference": reference, "candidates": candidates, "seed": seed}
    if reference != "exact":
        raise RuntimeError("this medialmark has no reference= argument (exact only)")
    return {}


def child(
    size: int, reference: str, candidates: int, seed: int, cache: Path, aug_seed: int
) -> None:
    import medialmark as mm

    base = peak_rss_mib()
    paths = dataset_paths(size, cache, aug_seed, create=False)
    kwargs = landmark_kwargs(reference, candidates, seed)

    t0 = time.perf_counter()
    n_built = 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for p in paths:
            try:
                mm.as_shape(p)
                n_built += 1
            except (mm.MedialmarkError, OSError, ValueError):
                pass
    build = time.perf_counter() - t0
    build_peak = peak_rss_mib()

    t0 = time.perf_counter()
    lm = mm.landmark(paths, progress=False, **kwargs)
    total = time.perf_counter() - t0
    peak = peak_rss_mib()

    s = lm.n_shapes
    cost_rows = np.asarray(getattr(lm, "cost_rows", np.arange(s)))
    c = len(cost_rows)
    resolved = "exact" if c == s else "sampled"
    matches = c * (s - 1) + (s - 1)  # cost rows (C = S for exact) + the transfers
    print(
        json.dumps(
            {
                "S": size,
                "S_used": s,
                "failed": len(lm.failed),
                "built": n_built,
                "reference_mode": reference,
                "resolved": resolved,
                "cost_rows": c,
                "costs_shape": list(np.shape(lm.costs)),
                "matches": matches,
                "L": lm.n_landmarks,
                "reference": lm.reference,
                "reference_source": Path(lm.sources[lm.reference]).name,
                "build_s": build,
                "landmark_s": total,
                "matching_s": total - build,
                "base_mib": base,
                "build_peak_mib": build_peak,
                "peak_mib": peak,
                "module": str(Path(mm.__file__).parent),
            }
        )
    )


# ------------------------------------------------------------------------------------------
# Driver
# ------------------------------------------------------------------------------------------


def run_child(args: argparse.Namespace, size: int, reference: str) -> dict[str, Any]:
    cmd = [
        sys.executable,
        str(Path(__file__).resolve()),
        "--child",
        "--sizes",
        str(size),
        "--reference",
        reference,
        "--candidates",
        str(args.candidates),
        "--seed",
        str(args.seed),
        "--aug-seed",
        str(args.aug_seed),
        "--cache",
        str(args.cache),
    ]
    env = dict(os.environ)
    if args.snapshot is not None:
        env["PYTHONPATH"] = os.pathsep.join(
            [str(args.snapshot), *filter(None, [env.get("PYTHONPATH")])]
        )
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(
            cmd, capture_output=True, text=True, timeout=args.timeout, check=False, env=env
        )
    except subprocess.TimeoutExpired:
        return {"S": size, "reference_mode": reference, "error": f"timeout after {args.timeout} s"}
    wall = time.perf_counter() - t0
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("{")]
    if proc.returncode != 0 or not lines:
        tail = (proc.stderr.strip().splitlines() or ["no stderr"])[-1]
        code = proc.returncode
        why = f"signal {-code}" if code < 0 else f"exit {code}"
        return {
            "S": size,
            "reference_mode": reference,
            "error": f"{why} after {wall:.0f} s: {tail}",
        }
    out: dict[str, Any] = json.loads(lines[-1])
    out["child_wall_s"] = wall
    return out


def _f(x: float, digits: int = 1) -> str:
    return f"{x:.{digits}f}"


def table(results: Sequence[dict[str, Any]]) -> str:
    head = (
        "| S | reference | resolved | cost rows C | matches | L | ref (source) | build s "
        "| landmark s | matching s | µs/match | peak MiB | peak − base MiB |"
    )
    out = [head, "|" + "---:|" * 13]
    for r in results:
        if "error" in r:
            out.append(f"| {r['S']} | {r['reference_mode']} | error: {r['error']} |")
            continue
        r["matches"] = r["cost_rows"] * (r["S_used"] - 1) + r["S_used"] - 1
        per = 1e6 * r["matching_s"] / max(r["matches"], 1)
        out.append(
            f"| {r['S']} | {r['reference_mode']} | {r['resolved']} | {r['cost_rows']} "
            f"| {r['matches']:,} | {r['L']} | {r['reference']} ({r['reference_source']}) "
            f"| {_f(r['build_s'])} | {_f(r['landmark_s'])} | {_f(r['matching_s'])} "
            f"| {_f(per)} | {_f(r['peak_mib'], 0)} | {_f(r['peak_mib'] - r['base_mib'], 0)} |"
        )
    return "\n".join(out)


def growth(results: Sequence[dict[str, Any]]) -> str:
    ok = [r for r in results if "error" not in r]
    out = [
        "| mode | S → S' | S ratio | landmark time ratio (exp.) | matches ratio "
        "| peak ratio (exp.) | peak − base ratio (exp.) |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    for mode in ("exact", "sampled"):
        rows = sorted((r for r in ok if r["resolved"] == mode), key=lambda r: r["S"])
        for a, b in zip(rows, rows[1:]):
            rs = b["S"] / a["S"]
            if rs <= 1:
                continue

            def ratio(x: float, y: float) -> str:
                q = y / x if x > 0 else float("nan")
                e = math.log(q) / math.log(rs) if q > 0 else float("nan")
                return f"{q:.2f} ({e:.2f})"

            out.append(
                f"| {mode} | {a['S']} → {b['S']} | {rs:.0f} "
                f"| {ratio(a['landmark_s'], b['landmark_s'])} "
                f"| {b['matches'] / a['matches']:.1f} "
                f"| {ratio(a['peak_mib'], b['peak_mib'])} "
                f"| {ratio(a['peak_mib'] - a['base_mib'], b['peak_mib'] - b['base_mib'])} |"
            )
    return "\n".join(out)


def snapshot_package(dest_root: Path) -> Path:
    """Copy the imported ``medialmark`` package (with its compiled extension) under ``dest_root``.

    The children import the copy, so a rebuild of the extension in the source tree while a long
    run is going (the file overwritten in place under a mapped library) cannot crash or change it.
    Returns the directory to put first on ``PYTHONPATH``.
    """
    import shutil

    import medialmark as mm

    src = Path(mm.__file__).resolve().parent
    dest = dest_root / "medialmark"
    if dest.exists():
        shutil.rmtree(dest)
    shutil.copytree(src, dest, ignore=shutil.ignore_patterns("__pycache__"))
    return dest_root


def _ints(text: str) -> list[int]:
    return [int(t) for t in text.replace(" ", "").split(",") if t]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--sizes", default="100,1000,10000", help="S values (comma separated)")
    ap.add_argument(
        "--exact-sizes", default="100,1000", help="S values also run with reference='exact'"
    )
    ap.add_argument("--reference", default="auto", choices=("auto", "exact", "sampled"))
    ap.add_argument("--candidates", type=int, default=16, help="sampled: candidate shapes")
    ap.add_argument("--seed", type=int, default=0, help="seed of the sampled reference search")
    ap.add_argument("--aug-seed", type=int, default=0, help="seed of the augmentation")
    ap.add_argument("--cache", type=Path, default=default_cache(), help="augmented-mask cache")
    ap.add_argument("--timeout", type=float, default=4 * 3600, help="per-run limit, seconds")
    ap.add_argument("--json", type=Path, help="write all results to this JSON file")
    ap.add_argument(
        "--no-snapshot",
        action="store_true",
        help="children import medialmark in place instead of from a copy made at the start",
    )
    ap.add_argument("--from-json", type=Path, help="only print the tables of a saved --json file")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.from_json:
        saved = json.loads(args.from_json.read_text(encoding="utf-8"))["results"]
        print(table(saved), growth(saved), sep="\n\n")
        return
    sizes = _ints(args.sizes)
    if args.child:
        child(sizes[0], args.reference, args.candidates, args.seed, args.cache, args.aug_seed)
        return

    import medialmark as mm

    print(f"medialmark {mm.__version__}, python {sys.version.split()[0]}, {os.cpu_count()} CPUs")
    runs = [(s, args.reference) for s in sizes]
    runs += [(s, "exact") for s in _ints(args.exact_sizes) if (s, "exact") not in runs]
    runs.sort(key=lambda r: (r[0], r[1] != "exact"))
    dataset_paths(max(s for s, _ in runs), args.cache, args.aug_seed)  # make the cache first
    args.snapshot = None
    if not args.no_snapshot:
        args.snapshot = snapshot_package(Path(tempfile.mkdtemp(prefix="medialmark-snapshot-")))
        print(f"children import the package copy in {args.snapshot}", file=sys.stderr)
    results = []
    for size, ref in runs:
        print(f"S = {size}, reference = {ref} ...", file=sys.stderr, flush=True)
        r = run_child(args, size, ref)
        print(f"  {json.dumps(r)}", file=sys.stderr, flush=True)
        results.append(r)
    if args.snapshot is not None:
        import shutil

        shutil.rmtree(args.snapshot, ignore_errors=True)
    print()
    print(table(results))
    print()
    print(growth(results))
    big = [r for r in results if "error" not in r and r["S"] >= 10000]
    for r in big:
        print(
            f"\nS = {r['S']} ({r['resolved']}): {r['landmark_s'] / 60:.1f} min "
            f"({'under' if r['landmark_s'] < 3600 else 'OVER'} the one-hour target), "
            f"peak {r['peak_mib']:.0f} MiB"
        )
    if args.json:
        doc = {
            "medialmark_version": mm.__version__,
            "cpus": os.cpu_count(),
            "augmentation": {"version": AUG_VERSION, "seed": args.aug_seed, **AUG_PARAMS},
            "candidates": args.candidates,
            "seed": args.seed,
            "results": results,
        }
        args.json.write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
