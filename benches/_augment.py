"""The seeded augmentation of the shared MPEG-7 / Kimia-99 masks (benches/scale.py describes it).

Used by ``scale.py`` (augmented copies beyond the 1499 real masks) and ``reference_choice.py``
(an augmented class). Never imported by the package.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt

BoolArray = npt.NDArray[np.bool_]

#: Bumped whenever :func:`augment` changes what it produces (part of the cache folder name).
AUG_VERSION = 1
#: Augmentation parameters (recorded in the manifest; a cache with other values is not reused).
AUG_PARAMS: dict[str, float] = {
    "max_rotation_deg": 20.0,
    "scale_min": 0.8,
    "scale_max": 1.2,
    "elastic_px": 3.0,
    "elastic_terms": 3,
    "margin_px": 8,
    "slack_fraction": 0.1,
}


# ------------------------------------------------------------------------------------------
# Augmentation
# ------------------------------------------------------------------------------------------


def read_mask(path: str | os.PathLike[str]) -> BoolArray:
    """Read a mask file as a bool array (object = bright, as medialmark's two-value rule)."""
    from PIL import Image  # Pillow: only to decode the GIF/PNG sources

    with Image.open(path) as im:
        grey = np.asarray(im.convert("L"))
    lo, hi = int(grey.min()), int(grey.max())
    return np.asarray(grey > (lo + hi) / 2, dtype=bool)


def write_pgm(path: str | os.PathLike[str], mask: npt.ArrayLike) -> None:
    """Write a binary PGM (P5, maxval 255): 255 where ``mask`` is true, else 0."""
    m = np.asarray(mask, dtype=bool)
    h, w = m.shape
    data = np.where(m, np.uint8(255), np.uint8(0)).astype(np.uint8)
    tmp = Path(f"{path}.tmp")
    with tmp.open("wb") as fh:
        fh.write(f"P5\n{w} {h}\n255\n".encode("ascii"))
        fh.write(data.tobytes())
    tmp.replace(path)


def augment(
    mask: npt.ArrayLike, rng: np.random.Generator, params: dict[str, float] | None = None
) -> BoolArray:
    """One augmented copy of a binary mask: random similarity + small elastic warp (see module).

    Parameters
    ----------
    mask
        2-D bool (or 0/1) mask, object true.
    rng
        The generator of this copy's random numbers.
    params
        Augmentation parameters (default :data:`AUG_PARAMS`).

    Returns
    -------
    A bool mask on a new canvas with a background margin on every side.
    """
    p = {**AUG_PARAMS, **(params or {})}
    src = np.asarray(mask, dtype=bool)
    rows, cols = np.nonzero(src)
    if rows.size == 0:
        raise ValueError("empty mask")
    crop = src[rows.min() : rows.max() + 1, cols.min() : cols.max() + 1]
    h, w = crop.shape
    theta = math.radians(rng.uniform(-p["max_rotation_deg"], p["max_rotation_deg"]))
    scale = rng.uniform(p["scale_min"], p["scale_max"])
    c, s = math.cos(theta), math.sin(theta)
    # Half extents of the transformed crop box (pixel centres span w - 1, h - 1; +0.5 each side).
    ex = scale * (abs(c) * w + abs(s) * h) / 2
    ey = scale * (abs(s) * w + abs(c) * h) / 2
    margin = p["margin_px"] + p["elastic_px"] + 1
    slack_x = math.ceil(p["slack_fraction"] * 2 * ex)
    slack_y = math.ceil(p["slack_fraction"] * 2 * ey)
    width = math.ceil(2 * ex + 2 * margin) + slack_x
    height = math.ceil(2 * ey + 2 * margin) + slack_y
    # Centre of the transformed shape: canvas centre + a translation within the slack.
    cx = width / 2 + rng.uniform(-slack_x / 2, slack_x / 2)
    cy = height / 2 + rng.uniform(-slack_y / 2, slack_y / 2)

    # Elastic displacement on the output canvas: a few low-frequency sine terms per axis.
    k = int(p["elastic_terms"])
    freqs = np.array([(fx, fy) for fx in range(3) for fy in range(3) if (fx, fy) != (0, 0)])
    disp = []
    ys, xs = np.mgrid[0:height, 0:width].astype(np.float64)
    for _axis in range(2):
        f = freqs[rng.choice(len(freqs), size=k, replace=False)]
        phase = rng.uniform(0, 2 * math.pi, size=k)
        amp = rng.uniform(-1.0, 1.0, size=k)
        amp *= p["elastic_px"] / max(float(np.sum(np.abs(amp))), 1e-12)
        d = np.zeros_like(xs)
        for (fx, fy), ph, a in zip(f, phase, amp):
            d += a * np.sin(2 * math.pi * (fx * xs / width + fy * ys / height) + ph)
        disp.append(d)
    # Inverse mapping: p -> p + d(p) -> similarity^-1 -> nearest source pixel.
    u = xs + disp[0] - cx
    v = ys + disp[1] - cy
    sx = (c * u + s * v) / scale + (w - 1) / 2
    sy = (-s * u + c * v) / scale + (h - 1) / 2
    ix = np.rint(sx).astype(np.int64)
    iy = np.rint(sy).astype(np.int64)
    inside = (ix >= 0) & (ix < w) & (iy >= 0) & (iy < h)
    out = np.zeros((height, width), dtype=bool)
    out[inside] = crop[iy[inside], ix[inside]]
    return out


def source_paths() -> list[Path]:
    """The 1499 real masks: MPEG-7 (sorted by class, instance), then Kimia-99."""
    from medialmark.datasets import kimia_paths, mpeg7_paths

    return [*mpeg7_paths(), *kimia_paths()]


def augmented_copy(sources: Sequence[Path], index: int, seed: int) -> tuple[int, int, BoolArray]:
    """Augmented copy number ``index``: ``(source index, variant, mask)``."""
    n = len(sources)
    src, variant = index % n, index // n + 1
    rng = np.random.default_rng([seed, src, variant])
    return src, variant, augment(read_mask(sources[src]), rng)
