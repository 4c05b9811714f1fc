"""The ground truth of ``correspondence_gt.py``: warps, masks, pairs, cases and their errors.

The method is described in that script's docstring. A source mask A is warped by W = S o D (a few
Gaussian bumps, then a similarity) into mask B (``make_warp``, ``render``), optionally with specks
and notches (``add_noise``); ``make_pairs`` draws the seeded pairs of a split of MPEG-7 or
Kimia-99, ``make_case`` carries 40 points of A's contour through W to their true partners on B's,
and ``case_errors`` measures a method's correspondence against them. Imported by the script and by
``tests/python/test_correspondence_gt.py`` (pytest puts ``benches/`` on the path, as running a
script here does).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from _peers import (
    _cum,
    even_arclength_knots,
    fraction_of_points,
    point_at_fraction,
    resample_even,
)
from scipy import ndimage

import medialmark as mm
from medialmark import datasets
from medialmark.evaluate_transfer import cyclic_map

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

# ---------------------------------------------------------------------------------------------
# Splits (fixed lists: MPEG-7 class names sorted as mpeg7_paths sorts them, alternately)

MPEG7_TUNE = (
    "Bone", "Glas", "Heart", "apple", "beetle", "bird", "brick", "camel", "carriage",
    "cellular_phone", "children", "classic", "cup", "device0", "device2", "device4", "device6",
    "device8", "dog", "face", "flatfish", "fork", "frog", "hammer", "horse", "jar", "lizzard",
    "octopus", "personal_car", "rat", "sea_snake", "spoon", "stef", "tree", "turtle",
)  # fmt: skip
MPEG7_HELDOUT = (
    "Comma", "HCircle", "Misk", "bat", "bell", "bottle", "butterfly", "car", "cattle", "chicken",
    "chopper", "crown", "deer", "device1", "device3", "device5", "device7", "device9", "elephant",
    "fish", "fly", "fountain", "guitar", "hat", "horseshoe", "key", "lmfish", "pencil", "pocket",
    "ray", "shoe", "spring", "teddy", "truck", "watch",
)  # fmt: skip
KIMIA_TUNE = (1, 3, 5, 7)  # fish, quadruped, aeroplane, hand
KIMIA_HELDOUT = (2, 4, 6, 8, 9)  # rabbit, human, blob, ray, tool
SETS = ("mpeg7", "kimia")
SPLITS = ("tune", "heldout")
CLASSES = "classes"  # the split label of pairs drawn from chosen classes (make_pairs)

N_QUERY = 40  # points carried per pair
GROSS = 5.0  # % of sqrt(area(B))
N_BINS = 8  # rotation bins of 45 degrees

# ---------------------------------------------------------------------------------------------
# Contour helpers


def polygon_area(c: FloatArray) -> float:
    x, y = c[:, 0], c[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


# ---------------------------------------------------------------------------------------------
# The warp W = S o D


@dataclass
class Warp:
    """W(x) = scale R(theta) D(x) + shift, D(x) = x + sum_k amps_k exp(-|x - c_k|^2 / (2 s_k^2))."""

    centres: FloatArray = field(default_factory=lambda: np.zeros((0, 2)))
    sigmas: FloatArray = field(default_factory=lambda: np.zeros(0))
    amps: FloatArray = field(default_factory=lambda: np.zeros((0, 2)))
    theta: float = 0.0  # radians
    scale: float = 1.0
    shift: FloatArray = field(default_factory=lambda: np.zeros(2))
    max_disp: float = 0.0  # largest |D(p) - p| on the source outline, in % of sqrt(area(A))

    @classmethod
    def identity(cls) -> Warp:
        return cls()

    def _g(self, x: FloatArray) -> tuple[FloatArray, FloatArray]:
        diff = x[:, None, :] - self.centres[None, :, :]  # (n, K, 2)
        g = np.exp(-np.sum(diff * diff, axis=2) / (2.0 * self.sigmas**2))  # (n, K)
        return diff, g

    def displacement(self, x: npt.ArrayLike) -> FloatArray:
        x = np.atleast_2d(np.asarray(x, np.float64))
        if len(self.sigmas) == 0:
            return np.zeros_like(x)
        _, g = self._g(x)
        return np.asarray(g @ self.amps)

    def jacobian_d(self, x: npt.ArrayLike) -> FloatArray:
        """(n, 2, 2) Jacobian of D: I - sum_k g_k / s_k^2 a_k (x - c_k)^T."""
        x = np.atleast_2d(np.asarray(x, np.float64))
        jac = np.broadcast_to(np.eye(2), (len(x), 2, 2)).copy()
        if len(self.sigmas) == 0:
            return jac
        diff, g = self._g(x)
        w = g / self.sigmas**2  # (n, K)
        jac -= np.einsum("nk,ki,nkj->nij", w, self.amps, diff)
        return jac

    def _rot(self) -> FloatArray:
        c, s = np.cos(self.theta), np.sin(self.theta)
        return np.array([[c, -s], [s, c]])

    def similarity(self, x: FloatArray) -> FloatArray:
        return np.asarray(self.scale * x @ self._rot().T + self.shift)

    def similarity_inverse(self, y: FloatArray) -> FloatArray:
        return np.asarray(((y - self.shift) / self.scale) @ self._rot())

    def forward(self, x: npt.ArrayLike) -> FloatArray:
        x = np.atleast_2d(np.asarray(x, np.float64))
        return self.similarity(x + self.displacement(x))

    def inverse_d(self, z: FloatArray, tol: float = 1e-10, iters: int = 60) -> FloatArray:
        """Solve D(x) = z by Newton's method (D is a diffeomorphism: det(grad D) > 0)."""
        x = np.array(z, dtype=np.float64)
        if len(self.sigmas) == 0 or len(x) == 0:
            return x
        cap = float(np.sum(np.linalg.norm(self.amps, axis=1))) + 1.0
        active = np.ones(len(x), dtype=bool)
        for _ in range(iters):
            xa = x[active]
            r = xa + self.displacement(xa) - z[active]
            done = np.max(np.abs(r), axis=1) < tol
            if np.all(done):
                break
            j = self.jacobian_d(xa)
            det = j[:, 0, 0] * j[:, 1, 1] - j[:, 0, 1] * j[:, 1, 0]
            dx = (
                np.stack(
                    [
                        j[:, 1, 1] * r[:, 0] - j[:, 0, 1] * r[:, 1],
                        -j[:, 1, 0] * r[:, 0] + j[:, 0, 0] * r[:, 1],
                    ],
                    axis=1,
                )
                / det[:, None]
            )
            norm = np.linalg.norm(dx, axis=1, keepdims=True)
            dx *= np.minimum(1.0, cap / np.maximum(norm, 1e-300))  # no wild first steps
            x[active] = xa - dx
            idx = np.flatnonzero(active)
            active[idx[done]] = False
        return x

    def inverse(self, y: npt.ArrayLike) -> FloatArray:
        y = np.atleast_2d(np.asarray(y, np.float64))
        return self.inverse_d(self.similarity_inverse(y))

    def to_json(self) -> dict[str, Any]:
        return {
            "centres": self.centres.tolist(),
            "sigmas": self.sigmas.tolist(),
            "amps": self.amps.tolist(),
            "rotation_deg": float(np.degrees(self.theta)),
            "scale": self.scale,
            "shift": self.shift.tolist(),
            "max_disp_pct": self.max_disp,
        }


def jacobian_grid(contour: FloatArray, margin: float, step: float) -> FloatArray:
    lo, hi = contour.min(axis=0) - margin, contour.max(axis=0) + margin
    xs = np.arange(lo[0], hi[0] + step, step)
    ys = np.arange(lo[1], hi[1] + step, step)
    gx, gy = np.meshgrid(xs, ys)
    return np.column_stack([gx.ravel(), gy.ravel()])


def min_jacobian_det(warp: Warp, grid: FloatArray) -> float:
    j = warp.jacobian_d(grid)
    return float(np.min(j[:, 0, 0] * j[:, 1, 1] - j[:, 0, 1] * j[:, 1, 0]))


def make_deformation(
    contour: FloatArray,
    rng: np.random.Generator,
    *,
    disp_range: tuple[float, float] = (0.03, 0.08),
    bumps: tuple[int, int] = (3, 5),
    widths: tuple[float, float] = (0.2, 0.5),
    det_margin: float = 0.05,
) -> Warp:
    """Draw D (S = identity) for the source outline ``contour``; see ``correspondence_gt.py``."""
    size = np.sqrt(abs(polygon_area(contour)))
    grid = jacobian_grid(contour, 0.5 * size, size / 40.0)
    for _attempt in range(100):
        k = int(rng.integers(bumps[0], bumps[1] + 1))
        centres = contour[rng.integers(len(contour), size=k)] + rng.normal(0.0, 0.1 * size, (k, 2))
        sigmas = rng.uniform(*widths, size=k) * size
        ang = rng.uniform(0.0, 2.0 * np.pi, size=k)
        amps = np.column_stack([np.cos(ang), np.sin(ang)]) * rng.uniform(0.5, 1.0, size=(k, 1))
        warp = Warp(centres=centres, sigmas=sigmas, amps=amps)
        target = rng.uniform(*disp_range) * size
        peak = float(np.max(np.linalg.norm(warp.displacement(contour), axis=1)))
        if peak <= 0:
            continue
        warp.amps = amps * (target / peak)
        while min_jacobian_det(warp, grid) <= det_margin:
            warp.amps *= 0.9
        peak = float(np.max(np.linalg.norm(warp.displacement(contour), axis=1)))
        if peak >= disp_range[0] * size * (1.0 - 1e-9):
            warp.max_disp = 100.0 * peak / size
            return warp
    raise RuntimeError("no admissible deformation in 100 draws")


def make_warp(
    contour: FloatArray,
    rng: np.random.Generator,
    *,
    rotation_deg: float | None = None,
    scale_range: tuple[float, float] = (0.5, 2.0),
    margin: float = 0.0,
    **deformation: Any,
) -> tuple[Warp, tuple[int, int]]:
    """Draw W = S o D and the (rows, cols) canvas that holds W(contour) with ``margin`` (+ the
    relative margin 0.15 sqrt(area(B)))."""
    warp = make_deformation(contour, rng, **deformation)
    theta = rng.uniform(0.0, 360.0) if rotation_deg is None else rotation_deg
    warp.theta = float(np.radians(theta))
    warp.scale = float(rng.uniform(*scale_range))
    moved = warp.forward(contour)
    size_b = warp.scale * np.sqrt(abs(polygon_area(contour)))
    pad = margin + 0.15 * size_b
    warp.shift = pad - moved.min(axis=0) + rng.uniform(0.0, 1.0, size=2)
    hi = warp.forward(contour).max(axis=0) + pad
    return warp, (int(np.ceil(hi[1])) + 1, int(np.ceil(hi[0])) + 1)


def sample_bilinear(img: FloatArray, pts: FloatArray) -> FloatArray:
    """Bilinear value of ``img`` (pixel centres at integer (x = col, y = row)) at ``pts``; 0 outside."""
    pad = np.pad(img.astype(np.float64), 1)
    x = np.clip(pts[:, 0] + 1.0, 0.0, pad.shape[1] - 1.000001)
    y = np.clip(pts[:, 1] + 1.0, 0.0, pad.shape[0] - 1.000001)
    x0, y0 = np.floor(x).astype(np.int64), np.floor(y).astype(np.int64)
    fx, fy = x - x0, y - y0
    return np.asarray(
        (1 - fy) * ((1 - fx) * pad[y0, x0] + fx * pad[y0, x0 + 1])
        + fy * ((1 - fx) * pad[y0 + 1, x0] + fx * pad[y0 + 1, x0 + 1])
    )


def render(a: BoolArray, warp: Warp, canvas: tuple[int, int]) -> BoolArray:
    """Mask B = A o W^-1 on a canvas of ``canvas`` (rows, cols): bilinear >= 0.5."""
    rows, cols = canvas
    gy, gx = np.mgrid[0:rows, 0:cols]
    y = np.column_stack([gx.ravel(), gy.ravel()]).astype(np.float64)
    z = warp.similarity_inverse(y)
    fy, fx = np.nonzero(a)
    reach = float(np.sum(np.linalg.norm(warp.amps, axis=1))) + 2.0 if len(warp.sigmas) else 2.0
    near = (
        (z[:, 0] >= fx.min() - reach)
        & (z[:, 0] <= fx.max() + reach)
        & (z[:, 1] >= fy.min() - reach)
        & (z[:, 1] <= fy.max() + reach)
    )
    out = np.zeros(rows * cols, dtype=bool)
    x = warp.inverse_d(z[near])
    out[near] = sample_bilinear(a.astype(np.float64), x) >= 0.5
    return out.reshape(rows, cols)


def largest_component(m: BoolArray) -> BoolArray:
    lab, n = ndimage.label(m, structure=np.ones((3, 3)))
    if n <= 1:
        return m.astype(bool)
    sizes = np.bincount(lab.ravel())[1:]
    return np.asarray(lab == (1 + int(np.argmax(sizes))))


def normalise_source(m: BoolArray, size: float, margin: int = 8) -> BoolArray:
    """Largest component of ``m`` re-rasterised (a pure scaling) to sqrt(area) = ``size`` px."""
    m = largest_component(m)
    if size <= 0:
        return np.pad(m, margin)
    f = size / np.sqrt(m.sum())
    fy, fx = np.nonzero(m)
    lo = np.array([fx.min(), fy.min()], dtype=np.float64)
    span = np.array([fx.max(), fy.max()], dtype=np.float64) - lo
    cols, rows = (np.ceil(span * f) + 2 * margin + 1).astype(int)
    warp = Warp(scale=f, shift=margin - f * lo)
    return largest_component(render(m, warp, (rows, cols)))


def _disc(shape: tuple[int, int], cx: float, cy: float, r: float) -> BoolArray:
    gy, gx = np.ogrid[0 : shape[0], 0 : shape[1]]
    return np.asarray((gx - cx) ** 2 + (gy - cy) ** 2 <= r * r)


def n_components(m: BoolArray) -> int:
    return int(ndimage.label(m, structure=np.ones((3, 3)))[1])


def _outline_kept(old: BoolArray, new: BoolArray, r: float) -> bool:
    """Whether the filled shape changed by at most a disc's area (a speck that bridges two parts
    of the outline, or a notch that opens a hole to the outside, changes the outline globally)."""
    fo, fn = ndimage.binary_fill_holes(old), ndimage.binary_fill_holes(new)
    return int(np.sum(fo ^ fn)) <= int(np.pi * r * r) + 4


def add_noise(
    b: BoolArray,
    rng: np.random.Generator,
    *,
    specks: tuple[int, int] = (3, 5),
    notches: tuple[int, int] = (3, 5),
    radius: tuple[float, float] = (1.0, 3.0),
) -> BoolArray:
    """Specks just outside the outline (even ones attached, odd ones detached) and notches."""
    out = b.copy()
    for i in range(int(rng.integers(specks[0], specks[1] + 1))):
        attached = i % 2 == 0
        for _ in range(50):
            r = float(rng.uniform(*radius))
            dist_out = ndimage.distance_transform_edt(~out)
            lo, hi = (1.0, max(1.0, r)) if attached else (r + 2.0, r + 4.0)
            cand = np.argwhere((dist_out >= lo) & (dist_out <= hi))
            if len(cand) == 0:
                continue
            cy, cx = cand[rng.integers(len(cand))]
            disc = _disc(out.shape, cx, cy, r)
            new = out | disc
            if not _outline_kept(out, new, r):
                continue
            if attached and n_components(new) == n_components(out):
                out = new
                break
            if not attached and n_components(new) == n_components(out) + 1:
                out = new
                break
    for _ in range(int(rng.integers(notches[0], notches[1] + 1))):
        for _ in range(50):
            r = float(rng.uniform(*radius))
            main = ndimage.binary_fill_holes(largest_component(out))  # the outer outline only
            dist_in = ndimage.distance_transform_edt(main)
            cand = np.argwhere((dist_in >= 1.0) & (dist_in <= 1.5))
            if len(cand) == 0:
                continue
            cy, cx = cand[rng.integers(len(cand))]
            new = out & ~_disc(out.shape, cx, cy, r)
            if n_components(new) == n_components(out) and _outline_kept(out, new, r):
                out = new
                break
    return out


# ---------------------------------------------------------------------------------------------
# Pairs


@dataclass
class Pair:
    pid: str
    a: BoolArray
    b: BoolArray
    b_noisy: BoolArray
    warp: Warp


def _load_mask(path: Path) -> BoolArray:
    from PIL import Image  # pillow: a matplotlib dependency (bench extra)

    with Image.open(path) as im:
        return np.asarray(im.convert("L")) > 0


def shape_paths(set_name: str, split: str) -> list[Path]:
    if set_name == "mpeg7":
        classes = MPEG7_TUNE if split == "tune" else MPEG7_HELDOUT
        every = datasets.mpeg7_paths()  # one directory scan, sorted by class then instance
        return [p for p in every if p.stem.rsplit("-", 1)[0] in classes]
    classes_k = KIMIA_TUNE if split == "tune" else KIMIA_HELDOUT
    return [p for c in classes_k for p in datasets.kimia_paths(c)]


def contour_of(mask: BoolArray) -> FloatArray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "kept the largest foreground component" (specks)
        return np.asarray(mm.Shape.from_mask(mask).contour, dtype=np.float64)


def _split_key(split: str) -> int:
    """The split's place in the seeds: a listed split, or ``CLASSES`` (a chosen class list)."""
    return SPLITS.index(split) if split in SPLITS else len(SPLITS)


def make_pair(
    path: Path,
    set_name: str,
    split: str,
    i: int,
    n: int,
    seed: int,
    source_size: float,
    turn: int = 0,
    turns: int = 1,
    span: float = 360.0,
) -> Pair:
    """Pair ``i`` of ``n``. With ``turns`` > 1, turn ``k`` of it is the same source, deformation,
    scale and noise seed, rotated ``k * 360 / turns`` degrees further (id suffix ``~k``): the
    rotation is all that differs between a pair's turns, up to the re-rasterisation (and the
    specks and notches, placed on the rasterised outline). The rotations of the ``n`` pairs are
    stratified over ``[0, span)`` degrees (the full circle by default; a small span makes a
    pre-aligned set)."""
    si, sp = SETS.index(set_name), _split_key(split)
    rng = np.random.default_rng([seed, si, sp, i])
    a = normalise_source(_load_mask(path), source_size)
    ca = contour_of(a)
    rot = (i + rng.uniform()) * span / n
    if turn:
        rot += turn * 360.0 / turns
    warp, canvas = make_warp(ca, rng, rotation_deg=rot, margin=8.0)
    b = render(a, warp, canvas)
    b_noisy = add_noise(b, np.random.default_rng([seed, si, sp, i, 1]))
    suffix = f"~{turn}" if turns > 1 else ""
    return Pair(f"{set_name}:{split}:{i}:{path.stem}{suffix}", a, b, b_noisy, warp)


def make_pairs(
    set_name: str,
    split: str,
    n: int,
    seed: int,
    source_size: float,
    classes: Sequence[str] = (),
    turns: int = 1,
) -> list[Pair]:
    """The seeded pairs of a split; with ``classes`` (MPEG-7 class names), instead every shape of
    those classes in turn (a stress set such as the near-symmetric devices; ids ``mpeg7:classes:i``).
    With ``turns`` > 1 each pair comes ``turns`` times, turned evenly round the circle
    (``make_pair``): every rotation bin then holds the same pairs."""
    if classes:
        if set_name != "mpeg7":
            raise ValueError("classes select MPEG-7 shapes")
        chosen = set(classes)
        paths = [p for p in datasets.mpeg7_paths() if p.stem.rsplit("-", 1)[0] in chosen]
        if not paths:
            raise ValueError(f"no MPEG-7 shapes of the classes {sorted(chosen)}")
        return [
            make_pair(paths[i % len(paths)], set_name, CLASSES, i, n, seed, source_size, k, turns)
            for i in range(n)
            for k in range(turns)
        ]
    paths = shape_paths(set_name, split)
    si, sp = SETS.index(set_name), _split_key(split)
    pick = np.random.default_rng([seed, si, sp]).integers(len(paths), size=n)
    return [
        make_pair(paths[k], set_name, split, i, n, seed, source_size, t, turns)
        for i, k in enumerate(pick)
        for t in range(turns)
    ]


# ---------------------------------------------------------------------------------------------
# Truth and evaluation


@dataclass
class Case:
    """One (A, B) instance: masks, contours, the 40 query fractions on A and their true partners."""

    a: BoolArray
    b: BoolArray
    ca: FloatArray
    cb: FloatArray
    query: FloatArray  # perimeter fractions on A
    truth: FloatArray  # perimeter fractions on B
    unit: float  # perimeter(B) / sqrt(area(B)) * 100: fraction -> % of sqrt(area(B))
    gap: float = 0.0  # px: Hausdorff distance between W(A's contour) and B's contour
    symmetry: float = np.inf  # best similarity residual away from the truth / residual at it


def _nearest_distance(c: FloatArray, p: FloatArray) -> FloatArray:
    return np.asarray(np.linalg.norm(point_at_fraction(c, fraction_of_points(c, p)) - p, axis=1))


def symmetry_ratio(ca: FloatArray, cb: FloatArray, shift: float, n: int = 1000) -> float:
    """Similarity-Procrustes residual of the best cyclic shift >= 5 % of the perimeter away from
    ``shift`` (perimeter fraction), over the least residual within 1 % of it. Below 2, a
    (near-)symmetric copy explains B about as well as the truth does: the case is ambiguous."""
    za = resample_even(ca, n) @ np.array([1.0, 1j])
    zb = resample_even(cb, n) @ np.array([1.0, 1j])
    za, zb = za - za.mean(), zb - zb.mean()
    corr = np.abs(np.fft.ifft(np.conj(np.fft.fft(za)) * np.fft.fft(zb)))
    resid = 1.0 - corr**2 / (np.sum(np.abs(za) ** 2) * np.sum(np.abs(zb) ** 2))
    k = np.arange(n)
    d = np.abs(np.mod((k - shift * n) / n + 0.5, 1.0) - 0.5)
    return float(resid[d >= 0.05].min() / max(resid[d <= 0.01].min(), 1e-12))


def make_case(a: BoolArray, b: BoolArray, warp: Warp, n_query: int = N_QUERY) -> Case:
    ca, cb = contour_of(a), contour_of(b)
    query = np.arange(n_query) / n_query
    pa = point_at_fraction(ca, query)
    truth = fraction_of_points(cb, warp.forward(pa))
    _, cum = _cum(cb)
    unit = 100.0 * cum[-1] / np.sqrt(abs(polygon_area(cb)))
    wa = warp.forward(ca)
    gap = max(float(_nearest_distance(cb, wa).max()), float(_nearest_distance(wa, cb).max()))
    shift = float(np.angle(np.mean(np.exp(2j * np.pi * (truth - query)))) / (2 * np.pi))
    return Case(a, b, ca, cb, query, truth, float(unit), gap, symmetry_ratio(ca, cb, shift))


GAP_MAX = 3.0  # px: beyond this B's outline is not W(A's) (a thin gap closed or opened)
SYMMETRY_MIN = 2.0


def flagged(clean: Case, case: Case) -> str:
    """Why a case is set aside in the "unflagged" table ('' if it is not)."""
    if clean.gap > GAP_MAX:
        return f"outline changed ({clean.gap:.1f} px)"
    if case.symmetry < SYMMETRY_MIN:
        return f"near-symmetric ({case.symmetry:.2f})"
    return ""


def case_errors(case: Case, knots_a: FloatArray, knots_b: FloatArray) -> FloatArray:
    """Along-contour error (% of sqrt(area(B))) of the 40 points carried through the knots."""
    carried, _ = cyclic_map(knots_a, knots_b, case.query)
    d = np.abs(np.mod(carried - case.truth + 0.5, 1.0) - 0.5)
    return np.asarray(d * case.unit)


def even_arclength(case: Case, n: int = 1000) -> tuple[FloatArray, FloatArray]:
    return even_arclength_knots(case.ca, case.cb, n)


# ---------------------------------------------------------------------------------------------
# Summaries


def summarize(err: FloatArray, rot_deg: FloatArray) -> dict[str, Any]:
    """err (pairs, 40); rot_deg (pairs,)."""
    flat = err.ravel()
    bins = np.minimum((np.mod(rot_deg, 360.0) // (360.0 / N_BINS)).astype(int), N_BINS - 1)
    bin_means = [
        float(err[bins == k].mean()) if np.any(bins == k) else float("nan") for k in range(N_BINS)
    ]
    finite = [m for m in bin_means if np.isfinite(m)]
    ratio = max(finite) / min(finite) if finite and min(finite) > 0 else float("nan")
    return {
        "mean": float(flat.mean()),
        "p90": float(np.percentile(flat, 90)),
        "gross_pct": 100.0 * float(np.mean(flat > GROSS)),
        "bin_means": bin_means,
        "bin_ratio": ratio,
    }
