"""The high-level Python API: two-shape matching and groupwise landmarks.

Inputs are coerced to shapes by :mod:`medialmark._inputs` (re-exported here); the progress bar
is :mod:`medialmark._progress`.
"""

from __future__ import annotations

import concurrent.futures
import os
import warnings
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from medialmark import _core
from medialmark._core import DEFAULTS, Correspondence, MedialmarkError, Shape
from medialmark._inputs import (
    DROPPED_SHARE_WARNING,
    IMAGE_SUFFIXES,
    OUTLINE_SUFFIXES,
    ShapeLike,
    as_shape,
    build_shapes,
    expand_inputs,
    read_outline,
    skipped_note,
)
from medialmark._progress import _progress_callback

if TYPE_CHECKING:
    from medialmark.quality import Quality

__all__ = [
    "DROPPED_SHARE_WARNING",
    "IMAGE_SUFFIXES",
    "OUTLINE_SUFFIXES",
    "Landmarks",
    "ShapeLike",
    "as_shape",
    "expand_inputs",
    "landmark",
    "match",
    "read_outline",
    "skipped_note",
]


def _gamma_for_count(shapes: list[Shape], n: int, label: str = "n_landmarks") -> float:
    """Return the gamma whose median gamma-sample count over ``shapes`` is closest to ``n``.

    The count falls as gamma grows, so a bisection on log(gamma) over (0.001, 0.999) finds it; the
    median is taken over at most 32 of the shapes, evenly spread (each count is a millisecond).
    Ties go to the larger gamma (fewer, better separated samples). Below the sparsest count
    (gamma 0.999) that gamma is returned (:func:`medialmark._count.fit_count` removes the
    rest); above the densest a ``ValueError`` says so. ``label`` names the parameter in the
    error message (``--landmarks`` on the command line).
    """
    pick = sorted({int(i) for i in np.linspace(0, len(shapes) - 1, min(len(shapes), 32))})
    subset = [shapes[i] for i in pick]

    def count(g: float) -> float:
        sizes = []
        for s in subset:
            try:
                sizes.append(len(s.gamma_samples(g)))
            except (MedialmarkError, ValueError):
                continue
        if not sizes:
            raise MedialmarkError(f"no shape can be gamma-sampled at gamma={g:.4g}")
        return float(np.median(sizes))

    lo, hi = np.log(1e-3), np.log(0.999)
    c_lo, c_hi = count(float(np.exp(lo))), count(float(np.exp(hi)))
    if n > c_lo:
        raise ValueError(
            f"{label} {n} is out of reach: these shapes have a median of {c_hi:g} to "
            f"{c_lo:g} gamma-samples for gamma in (0.001, 0.999)"
        )
    if n <= c_hi:  # fewer than the sparsest sampling: the count is then fitted by removal
        return float(np.exp(hi))
    best = min((abs(c_hi - n), -hi, hi), (abs(c_lo - n), -lo, lo))
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        c = count(float(np.exp(mid)))
        best = min(best, (abs(c - n), -mid, mid))
        if c == n:
            break
        if c > n:
            lo = mid
        else:
            hi = mid
    return float(np.exp(best[2]))


def match(
    a: ShapeLike,
    b: ShapeLike,
    *,
    gamma: float = DEFAULTS["gamma"],
    method: str = DEFAULTS["method"],
    samples: int | None = DEFAULTS["samples"],
    dummy_cost: float = DEFAULTS["dummy_cost"],
    rotation_invariant: bool = DEFAULTS["rotation_invariant"],
    pose: str = DEFAULTS["pose"],
    reflection: bool = DEFAULTS["reflection"],
    density: int = DEFAULTS["density"],
    regularization: float = DEFAULTS["regularization"],
    refine: bool = DEFAULTS["refine"],
    pose_candidates: int = DEFAULTS["pose_candidates"],
    mirror_check: bool = DEFAULTS["mirror_check"],
    radial_bins: int = DEFAULTS["radial_bins"],
    angular_bins: int = DEFAULTS["angular_bins"],
    r_inner: float = DEFAULTS["r_inner"],
    r_outer: float = DEFAULTS["r_outer"],
) -> Correspondence:
    """Put the samples of two shapes in correspondence.

    Parameters
    ----------
    a, b
        Shapes, or anything :func:`as_shape` accepts.
    gamma
        The gamma of the gamma-samples (``method="medial"``).
    method
        ``"medial"`` (the default: endings aligned in cyclic order along the outline,
        order-consistent segments, per-segment consecutive assignment with an arc-length
        regularisation), ``"xie_heng"`` (the paper as published: endings by linear assignment,
        the plain per-segment consecutive assignment on gamma-samples of both shapes),
        ``"shape_context"`` (Belongie et al.: one global assignment of evenly spaced samples) or
        ``"arclength"`` (even spacing, best cyclic shift).
    samples
        Sample count of the baselines (default: the number of gamma-samples of ``a``).
    dummy_cost
        Cost of leaving an ending unmatched (chi-squared of normalised histograms is in [0, 1]).
    rotation_invariant
        Measure shape-context angles relative to the local tangent (rarely useful: ``pose``
        already makes the match rotation invariant, with more discriminative descriptors).
    pose
        ``"auto"`` (default): estimate the rotation of ``b`` relative to ``a`` and match in the
        aligned frame, so the result does not depend on either shape's rotation. ``"fixed"``: the
        shapes are already in a common pose; compare them as given.
    reflection
        Also try the mirror image of ``b`` (left and right hands, leaves) and keep it when it
        matches more cheaply (``Correspondence.reflected``).
    density
        ``method="medial"``: ``b`` offers ``density`` times as many evenly spaced candidate points
        as ``a`` has gamma-samples, so a partner may lie between ``b``'s gamma-samples; 1 uses
        ``b``'s gamma-samples. 1 to 4194304 (2**22, the largest dense contour; the candidates are
        capped at ``b``'s dense contour).
    regularization
        ``method="medial"``: weight of the arc-length regularisation in the segment programme.
    refine
        ``method="medial"``: move each partner on ``b`` to where an elastic registration of the
        two outlines within a band around the medial correspondence puts it (``positions_b``).
    pose_candidates
        ``pose="auto"``: the number of candidate rotations matched in full; past them, the
        rotations that fit about as well as the best (the copies of a near-symmetric shape: a
        six-armed device has six) are matched too, while fewer than 12 are. 1: the best
        rotation of the outlines' shift scan alone, no copies, no ranking.
    mirror_check
        ``pose="auto"`` without ``reflection``: also screen the best mirrored pose of ``b``,
        never to choose it, and report how it fits (``Correspondence.mirror_margin``: its energy
        over the chosen pose's; below 0.5 ``b`` is most likely a mirror image of ``a``, which
        only ``reflection=True`` can match right). About a tenth slower; ``medialmark match``
        turns it on, and groupwise landmarking runs it for every shape (``mirror_margins``).
    radial_bins, angular_bins, r_inner, r_outer
        Shape-context binning (Belongie's defaults). Each bin count is 1 to 1024, and
        ``radial_bins * angular_bins`` at most 16384.

    Returns
    -------
    Correspondence
        ``points_a``, ``points_b`` (k, 2) in curve order of ``a``, ``cost``, and for inspection the
        histograms, the ending cost matrix and assignment, the anchors, segments and DP paths.

    Notes
    -----
    With ``density=1`` (or ``method="xie_heng"``) and ``pose="fixed"``, ``match(a, b)`` and
    ``match(b, a)`` solve the same problems with the roles swapped: when every stage has a unique
    optimum (the generic case) the pairs are each other's swap and the costs are equal. By
    default ``b`` offers denser candidates than ``a`` and the pose is estimated from ``a``'s
    frame, so the two directions may differ slightly.
    """
    return _core.match_shapes(
        as_shape(a),
        as_shape(b),
        gamma=gamma,
        method=method,
        samples=samples,
        dummy_cost=dummy_cost,
        rotation_invariant=rotation_invariant,
        pose=pose,
        reflection=reflection,
        density=density,
        regularization=regularization,
        refine=refine,
        pose_candidates=pose_candidates,
        mirror_check=mirror_check,
        radial_bins=radial_bins,
        angular_bins=angular_bins,
        r_inner=r_inner,
        r_outer=r_outer,
    )


class _PointSet:
    """``n_shapes`` and ``n_landmarks`` of a result whose ``points`` are (S, L, 2).

    Shared by :class:`Landmarks` and :class:`medialmark.evaluate.ModelResult`.
    """

    points: npt.NDArray[np.float64]

    @property
    def n_shapes(self) -> int:
        """Number of shapes S."""
        return int(self.points.shape[0])

    @property
    def n_landmarks(self) -> int:
        """Number of landmarks L per shape."""
        return int(self.points.shape[1])


@dataclass(frozen=True)
class Landmarks(_PointSet):
    """Corresponding landmarks of a set of shapes (the result of :func:`landmark`).

    Attributes
    ----------
    points
        (S, L, 2) landmark positions, x = column, y = row; landmark ``l`` corresponds across shapes.
    reference
        Index (into ``points``) of the reference shape whose samples became the landmarks.
    costs
        (C, S) total match costs, ``costs[c, j]`` of ``match(cost_rows[c], j)`` (0 where
        ``j == cost_rows[c]``). With ``reference="exact"`` C = S and this is the full matrix.
    cost_rows
        (C,) the shapes whose cost rows were computed: all of them for ``reference="exact"``,
        the candidates tried for ``reference="sampled"``.
    pair_counts
        (C, S) corresponding pairs of each of those matches. The reference is the row ``c``
        with the least ``sum_j costs[c, j] / max(pair_counts[c, j], 1)`` (ties: lower index).
    matched
        (S, L) bool: whether each landmark came from a match (else arc-length interpolation).
    sources
        For each shape, its path (as a string) or its index in the input.
    shapes
        The :class:`Shape` of each landmarked input.
    failed
        Inputs left out, as ``(source, message)``.
    method, gamma
        How they were made.
    cost_rows, pair_counts
        See ``costs``.
    fallback
        (S,) bool: the reference -> shape match found no usable ending pair and matched the
        whole contour instead (False on the reference).
    transfer_costs
        (S,) mean chi-squared per pair of the reference -> shape match (0 on the reference).
    rotations
        (S,) the rotation (radians, counter-clockwise in x, y) that brought each shape into the
        reference's frame (``pose="auto"``; 0 with ``pose="fixed"``).
    reflected
        (S,) bool: the shape's mirror image matched (``reflection=True`` only). Its landmarks
        then run round it backwards, which ``quality`` expects, and a model must mirror its
        set back first (``medialmark.model.unreflect(lm.points, lm.reflected)``, which
        ``medialmark model``, the report and ``evaluate`` do); ``npz`` and ``json`` files keep
        these flags.
    pose_margins
        (S,) how sure the pose of each shape's match is (``Correspondence.pose_margin``: the
        energy of the best other pose 60 degrees or more away over the chosen one's; below 1.25
        another pose fits about as well). NaN on the reference, on a shape the pose consensus
        re-matched at the group's rotation, and where the match has none (``pose="fixed"``).
    energies
        (S,) the elastic energy of each shape's match (``Correspondence.energy``: how far its
        outline is from the reference's once registered, perimeters scaled to 1; 0 for equal
        outlines). NaN on the reference and where the match has none (``refine=False`` with
        ``pose="fixed"``, methods other than ``"medial"``).
    mirror_margins
        (S,) how each shape's mirror image fits the reference: the energy of the best mirrored
        poses (screened beside the others, never chosen) over the best unmirrored one's. Well
        below 1 the shape is most likely a mirror image of the reference (a left hand among
        right ones), which cannot be matched right without ``reflection=True``. NaN on the
        reference, with ``reflection=True`` or ``pose="fixed"``, and where there is none.
    consensus_ratios
        (S,) for each shape the pose consensus re-matched near the group's rotation (turned
        more than 60 degrees against a group whose rotations agree): the energy of that match
        over its free match's. At most 1.25 the consensus match was kept; far above, the
        outline itself says the shape is turned (a rotated image), and ``quality`` does not
        flag it as turned. NaN for the shapes not re-matched.
    """

    points: npt.NDArray[np.float64]
    reference: int
    costs: npt.NDArray[np.float64]
    matched: npt.NDArray[np.bool_]
    sources: list[str]
    shapes: list[Shape] = field(repr=False)
    failed: list[tuple[str, str]]
    method: str = "medial"
    gamma: float = 1 / 3
    cost_rows: npt.NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    pair_counts: npt.NDArray[np.int64] = field(
        default_factory=lambda: np.zeros((0, 0), dtype=np.int64)
    )
    fallback: npt.NDArray[np.bool_] = field(default_factory=lambda: np.zeros(0, dtype=bool))
    transfer_costs: npt.NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    rotations: npt.NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    reflected: npt.NDArray[np.bool_] = field(default_factory=lambda: np.zeros(0, dtype=bool))
    pose_margins: npt.NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    energies: npt.NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    mirror_margins: npt.NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    consensus_ratios: npt.NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))

    @property
    def quality(self) -> Quality:
        """Per-shape quality flags: fallback, gap, order, cost, fit, turned, unsure pose, mirror.

        See :func:`medialmark.quality.assess` for the measures and thresholds.
        """
        from medialmark.quality import assess_landmarks

        return assess_landmarks(self)

    def __repr__(self) -> str:
        """Summarise in one line (the generated repr would print every array in full)."""
        failed = f", {len(self.failed)} failed" if self.failed else ""
        return (
            f"Landmarks({self.n_shapes} shapes × {self.n_landmarks} landmarks, "
            f"reference {self.reference}, method={self.method!r}{failed})"
        )


def _landmark_inputs(
    shapes: Iterable[ShapeLike] | str | os.PathLike[str],
) -> tuple[list[ShapeLike], list[tuple[str, str]]]:
    """Return the inputs of :func:`landmark`: one string or path is expanded (folder, glob)."""
    if not isinstance(shapes, (str, os.PathLike)):
        return list(shapes), []
    paths, bad, skipped = expand_inputs(shapes)
    if skipped:
        warnings.warn(skipped_note(skipped), UserWarning, stacklevel=3)
    return list(paths), bad


def _failed_note(failed: list[tuple[str, str]], total: int) -> str:
    """Return the one-line warning on the inputs :func:`landmark` left out."""
    shown = "; ".join(f"{n} ({m})" for n, m in failed[:10])
    more = f"; and {len(failed) - 10} more (see Landmarks.failed)" if len(failed) > 10 else ""
    return f"landmark: left out {len(failed)} of {total} inputs: {shown}{more}"


def _build_shapes(
    items: list[ShapeLike],
    opts: dict[str, Any],
    strict: bool,
    gamma: float,
    *,
    names: list[str] | None = None,
    label: str = "shape",
) -> tuple[list[Shape], list[str], list[tuple[str, str]]]:
    """:func:`build_shapes` as the API reports it: ``(shapes, sources, failed)``.

    The warnings of the batch are dropped unless ``strict``; with ``strict`` they are shown and
    the first failure is raised, naming the input: ``shape <i> (<source>): <message>``, or
    ``<source>: <message>`` with ``label=""`` (the recheck of built shapes at another gamma).
    """
    built = build_shapes(items, opts, gamma=gamma, names=names)
    if strict:
        for w in built.warnings:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno, source=w.source)
        if built.errors:
            i, name, exc = built.errors[0]
            where = f"{label} {i} ({name})" if label else name
            raise type(exc)(f"{where}: {exc}") from exc
    return built.shapes, built.sources, built.failed()


def landmark(
    shapes: Iterable[ShapeLike] | str | os.PathLike[str],
    *,
    gamma: float | None = None,
    n_landmarks: int | None = None,
    method: str = DEFAULTS["method"],
    samples: int | None = DEFAULTS["samples"],
    unmatched: str = DEFAULTS["unmatched"],
    strict: bool = False,
    dummy_cost: float = DEFAULTS["dummy_cost"],
    rotation_invariant: bool = DEFAULTS["rotation_invariant"],
    pose: str = DEFAULTS["pose"],
    reflection: bool = DEFAULTS["reflection"],
    regularization: float = DEFAULTS["regularization"],
    refine: bool = DEFAULTS["refine"],
    pose_candidates: int = DEFAULTS["pose_candidates"],
    consensus: bool = DEFAULTS["consensus"],
    density: int = DEFAULTS["density"],
    reference: str = DEFAULTS["reference"],
    candidates: int = DEFAULTS["candidates"],
    rounds: int = DEFAULTS["rounds"],
    seed: int = DEFAULTS["seed"],
    executor: concurrent.futures.Executor | None = None,
    block_size: int | None = None,
    progress: bool | Callable[[int, int], None] | None = None,
    shape_options: dict[str, Any] | None = None,
) -> Landmarks:
    """Groupwise landmarks: match the shapes, take a reference, carry its samples to the others.

    Parameters
    ----------
    shapes
        Shapes, paths (masks or outline files) or arrays; see :func:`as_shape`. A single string
        or path is a file, a folder or a glob pattern, expanded as on the command line
        (:func:`expand_inputs`; files of a folder that are not outlines are skipped with one
        warning).
    gamma
        The gamma of the gamma-samples (default 1/3).
    n_landmarks
        Instead of ``gamma``: exactly how many landmarks to make. With the medial methods gamma
        is chosen by bisection so that the median gamma-sample count over (up to 32 of) the
        shapes is closest to ``n_landmarks`` (the result's ``gamma`` says which); the reference
        chosen then may have a few gamma-samples more or fewer, and the difference is made up
        the same way on every shape: the reference landmarks carrying the least shape are
        removed, or new ones are inserted where the reference's contour strays farthest from
        the chord of a gap, at the same arc-length fraction on every shape (marked unmatched;
        see ``medialmark._count``). The baselines take exactly ``n_landmarks`` samples.
    method
        ``"medial"``, ``"shape_context"`` or ``"arclength"`` (see :func:`match`).
    samples
        Sample count of the baselines (default: the median gamma-sample count).
    unmatched
        ``"interpolate"`` (default): a reference sample with no partner on some shape is placed by
        arc-length interpolation between its matched neighbours, so every shape carries all L
        landmarks. ``"drop"``: keep only the samples matched in every shape (the paper).
    strict
        Raise on the first unreadable or degenerate input instead of leaving it out.
    dummy_cost, rotation_invariant, pose, reflection, regularization, refine, pose_candidates
        As in :func:`match`. With ``pose="auto"`` every shape may be in any rotation.
    consensus
        ``pose="auto"``: when the shapes' estimated rotations agree (a pre-aligned group), a shape
        turned more than 60 degrees from the others is re-matched near the group's rotation and
        keeps that match when its outline fits about as well there (elastic energy at most 1.25
        times the free match's): near-circular or 2-fold outlines do not fix their own rotation,
        and the group does. Shapes in arbitrary poses do not agree, and nothing changes.
    density
        ``method="medial"``: candidate points per landmark offered on the other shapes when the
        reference's samples are carried to them (evenly spaced); the consecutive assignment picks
        among them in order, so landmarks are not snapped to the other shapes' sparse
        gamma-samples. 1 uses their gamma-samples. At most 4194304 (2**22), as in :func:`match`.
    reference
        How the reference shape is chosen. ``"exact"``: from all S(S-1) ordered matches (the
        paper). ``"sampled"``: a medoid local search -- ``candidates`` shapes drawn with ``seed``
        are matched against all S shapes, then the ``candidates`` shapes nearest to the best so
        far, for at most ``rounds`` rounds, until the best stops changing; at most
        ``rounds * candidates * (S - 1)`` matches and a cost table of that many rows instead of
        S x S. ``"auto"`` (default): exact up to 500 shapes, sampled above.
    candidates, rounds, seed
        Parameters of ``reference="sampled"``.
    executor
        A :class:`concurrent.futures.Executor` (a ``ProcessPoolExecutor``, or a Dask cluster's
        ``distributed.Client(...).get_executor()``) to compute the blocks of matches on; each
        block runs in Rust on all cores of its worker. None: here, on all cores. The result is
        identical either way. Shapes travel pickled (their dense contours).
    block_size
        Matches per block (default 4096 here, 256 with an executor). Does not change the result.
    progress
        ``True`` for a progress bar on stderr (when it is a terminal), or a callable
        ``progress(done, total)``; None: a bar only when stderr is a terminal and the run is long.
    shape_options
        Keyword arguments for :func:`as_shape` (``samples``, ``smoothing``, ``threshold``, ...).

    Returns
    -------
    Landmarks

    Raises
    ------
    MedialmarkError
        When fewer than two inputs are usable (or any is unusable with ``strict=True``).
    ValueError
        On bad parameters, ``gamma`` together with ``n_landmarks``, or an ``n_landmarks`` that
        no gamma in (0, 1) reaches.

    Warns
    -----
    UserWarning
        Once, listing them, when inputs are left out (they are also in ``Landmarks.failed``);
        once when a folder's files that are not outlines are skipped.
    """
    if n_landmarks is not None:
        if gamma is not None:
            raise ValueError("give gamma or n_landmarks, not both")
        if isinstance(n_landmarks, bool) or not isinstance(n_landmarks, (int, np.integer)):
            raise ValueError(f"n_landmarks must be an integer, got {n_landmarks!r}")
        if n_landmarks < 3:
            raise ValueError(f"n_landmarks must be >= 3, got {n_landmarks}")
        if method != "medial" and samples is None:
            samples = int(n_landmarks)
    gamma = DEFAULTS["gamma"] if gamma is None else gamma
    if block_size is None:
        block_size = DEFAULTS["block_size"] if executor is None else 256
    # Built first: every parameter is checked before any file is read.
    settings: dict[str, Any] = dict(
        gamma=gamma,
        method=method,
        samples=samples,
        unmatched=unmatched,
        dummy_cost=dummy_cost,
        rotation_invariant=rotation_invariant,
        pose=pose,
        reflection=reflection,
        regularization=regularization,
        refine=refine,
        pose_candidates=pose_candidates,
        consensus=consensus,
        density=density,
        reference=reference,
        candidates=candidates,
        rounds=rounds,
        seed=seed,
        block_size=block_size,
    )
    config = _core.GroupwiseConfig(**settings)
    items, bad = _landmark_inputs(shapes)
    built, sources, failed = _build_shapes(items, dict(shape_options or {}), strict, gamma)
    failed = [*bad, *failed]
    if n_landmarks is not None and method == "medial" and len(built) >= 2:
        gamma = _gamma_for_count(built, int(n_landmarks))
        config = _core.GroupwiseConfig(**{**settings, "gamma": gamma})
        # The shapes again, at the chosen gamma: the ones it does not sample are left out too.
        built, sources, more = _build_shapes(
            list(built), {}, strict, gamma, names=sources, label=""
        )
        failed = [*failed, *more]
    # Fewer than 2 usable shapes are refused by the core, with the count; the inputs left out
    # are named in that error, or in a warning once the run has succeeded.
    note = _failed_note(failed, len(built) + len(failed)) if failed else None
    runner = None
    if executor is not None:
        from medialmark._executor import ExecutorRunner

        runner = ExecutorRunner(executor, built, config)
    callback = _progress_callback(progress, len(built))
    try:
        raw = _core.landmark_shapes(built, config, runner=runner, progress=callback)
    except MedialmarkError as exc:
        if note is None:
            raise
        raise type(exc)(f"{exc} ({note})") from exc
    finally:
        close = getattr(callback, "close", None)
        if close is not None:
            close()
    if note is not None:
        warnings.warn(note, UserWarning, stacklevel=2)
    lm = Landmarks(
        points=raw.points,
        reference=raw.reference,
        costs=raw.costs,
        matched=raw.matched,
        sources=sources,
        shapes=built,
        failed=failed,
        method=method,
        gamma=gamma,
        cost_rows=raw.cost_rows,
        pair_counts=raw.pair_counts,
        fallback=raw.fallback,
        transfer_costs=raw.transfer_costs,
        rotations=raw.rotations,
        reflected=raw.reflected,
        pose_margins=raw.pose_margins,
        energies=raw.energies,
        mirror_margins=raw.mirror_margins,
        consensus_ratios=raw.consensus_ratios,
    )
    return lm if n_landmarks is None else fit_landmark_count(lm, int(n_landmarks))


def fit_landmark_count(lm: Landmarks, n: int) -> Landmarks:
    """``lm`` with exactly ``n`` landmarks per shape (see :mod:`medialmark._count`)."""
    if lm.points.shape[1] == n:
        return lm
    from ._count import fit_count

    points, matched = fit_count(
        lm.points, lm.matched, [s.contour for s in lm.shapes], lm.reference, n
    )
    return replace(lm, points=points, matched=matched)
