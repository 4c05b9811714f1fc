"""Per-shape quality flags of a groupwise landmark result.

A landmark result can look fine on average while a few shapes went wrong: the landmarks of a
finger piled onto its neighbour, a sequence that runs backwards or folds over, a shape matched
the wrong way round, a part missing on one outline. :func:`assess` measures, for every shape,
what such failures change and flags the shapes where one of the measures is out of line:

``fallback``
    The reference-to-shape match found no usable ending anchor and fell back to matching the
    whole contour (given by the caller; ``Landmarks.fallback``).
``max_gap``
    The largest along-contour gap between consecutive landmarks (cyclically, in landmark
    order), in % of the perimeter. A skipped protrusion shows up as one gap that spans it.
``order_breaks``
    How many landmarks are out of cyclic order along the contour: the landmark sequence should
    go once around the contour in the positive direction, or in the negative one on a shape
    matched as a mirror image (``reflected``, ``Landmarks.reflected``: ``reflection=True``).
``cost_score``
    A robust z-score of the shape's transfer cost (``Landmarks.transfer_costs``) against the
    group, ``(c - median) / (1.4826 MAD)``; a shape is a cost outlier when that exceeds 3.5
    *and* its cost is more than 4 times the median (``cost_ratio``).

``energy_score``
    The same robust z-score of the elastic energy of the shape's match (``Landmarks.energies``,
    ``Correspondence.energy``: how far its outline stays from the reference's once the two are
    registered); a shape is a fit outlier when that exceeds 3.5 *and* its energy is more than 4
    times the median (``energy_ratio``). It catches what leaves every landmark in order and
    the cost ordinary: the landmarks slid round a featureless stretch of outline (a disc), or a
    part missing on one outline (a slit closed, coils touching).

``pose_offset``
    How far (degrees) the rotation that brought the shape into the reference's frame
    (``Landmarks.rotations``) is from the group's circular mean. In a group whose rotations
    agree (pre-aligned data: concentration of the rotations at least 0.5), a shape turned by
    more than 60 degrees against the rest was most likely matched the wrong way round -- a
    near-circular or 2-fold outline does not fix its own rotation -- and ``pose="fixed"`` is
    the remedy. In a group of shapes in arbitrary poses the rotations do not agree and nothing
    is flagged. Nor is a shape whose outline confirms its own pose: when the pose consensus's
    re-match in the group's pose registers more than ``pose_confirm_ratio`` times worse
    (``Landmarks.consensus_ratios``), the image itself is turned.
``pose_margin``
    How sure the pose of the shape's match is (``Landmarks.pose_margins``,
    ``Correspondence.pose_margin``): the elastic energy of the best other pose tried (60 degrees
    or more away) over the chosen one's. Below 1.25 another pose fits about as well -- a
    near-symmetric outline -- and the landmarks may be a turned copy; the shape is flagged
    unless the group's rotations agree and its own agrees with them.
``mirror_margin``
    How the shape's mirror image fits (``Landmarks.mirror_margins``, without
    ``reflection=True``): the elastic energy of its best mirrored poses over the best
    unmirrored one's. Below 0.5 the mirror image fits more than twice as well: a left shape
    among right ones, whose parts run round it the other way, so no correspondence without a
    reflection can be right.

Everything here is plain numpy on the dense contours and the landmarks; nothing is rematched.

>>> import numpy as np
>>> t = np.linspace(0, 2 * np.pi, 200, endpoint=False)
>>> circle = np.c_[np.cos(t), np.sin(t)]
>>> u = np.linspace(0, 2 * np.pi, 12, endpoint=False)
>>> good = np.c_[np.cos(u), np.sin(u)]
>>> q = assess([circle, circle], np.stack([good, good[::-1]]))
>>> q.flagged.tolist(), q.reasons(1)
([False, True], ['12 order breaks'])
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from medialmark._core import CONSENSUS
from medialmark.contour import contour_parameter

if TYPE_CHECKING:
    from medialmark._api import Landmarks

__all__ = ["Quality", "assess", "assess_landmarks", "contour_fractions"]

FloatArray = npt.NDArray[np.float64]

# When at least this share of the shapes with a pose margin (and at least two) are flagged
# pose-unsure, the group's outlines likely do not fix their own rotation (Quality.advice).
_UNSURE_SHARE = 0.5

# Default pose_confirm_ratio of assess (see there).
POSE_CONFIRM_RATIO = 3.0

# Steps shorter than this fraction of the perimeter count as "no step": landmarks piled onto one
# point project to parameters that differ by rounding only, and must not read as backward steps.
_TIE = 1e-6


@dataclass(frozen=True)
class Quality:
    """Per-shape quality measures and flags of a landmark result (the result of :func:`assess`).

    Attributes
    ----------
    fallback
        (S,) bool: the whole-contour fallback matching was used for the shape.
    max_gap
        (S,) the largest along-contour gap between consecutive landmarks (cyclic, in landmark
        order; a backward step counts by its backward length), in % of the perimeter.
    gap_ratio
        (S,) ``max_gap / gap_baseline``.
    gap_baseline
        The typical largest gap: the reference's ``max_gap`` when a reference is given, else the
        group median.
    order_breaks
        (S,) int: landmarks out of cyclic order (0 when the sequence goes once around the
        contour in the positive direction).
    winding
        (S,) int: how many times the landmark sequence winds forward around the contour, the
        sum of its forward steps (1 when right; a reversed sequence of L landmarks makes
        ``L - 1``; see :func:`assess`). On a mirrored shape (``reflected``) it is counted
        backwards and negated: -1 when right.
    reflected
        (S,) bool: the shape was matched as a mirror image, so its landmarks are expected to
        run round it backwards (all False when no flags were given).
    cost_score
        (S,) robust z-score of the transfer cost against the group; NaN for the reference and
        everywhere when no (or too few) costs were given.
    cost_ratio
        (S,) the transfer cost divided by the group's median (NaN where ``cost_score`` is).
    energy_score, energy_ratio
        (S,) the same of the matches' elastic energies (NaN where no energies were given, on
        the reference, and where a match has none).
    pose_offset
        (S,) degrees between the shape's rotation and the group's circular mean rotation (NaN
        when no rotations were given).
    pose_concentration
        Length of the mean unit vector of the rotations, in [0, 1] (1: all equal; NaN without
        rotations).
    pose_margin
        (S,) the pose margin of each shape's match (NaN where it has none: the reference, a
        shape re-matched at the group's pose, ``pose="fixed"``); None when none were given.
    flagged
        (S,) bool: any of the flags below fired.
    flag_fallback, flag_gap, flag_order, flag_cost, flag_energy, flag_pose, flag_pose_unsure
        (S,) bool: which test fired.
    reference
        The reference shape's index, or None.
    thresholds
        The thresholds used, by keyword name of :func:`assess`.
    """

    fallback: npt.NDArray[np.bool_]
    max_gap: FloatArray
    gap_ratio: FloatArray
    gap_baseline: float
    order_breaks: npt.NDArray[np.int64]
    winding: npt.NDArray[np.int64]
    cost_score: FloatArray
    cost_ratio: FloatArray
    flag_fallback: npt.NDArray[np.bool_]
    flag_gap: npt.NDArray[np.bool_]
    flag_order: npt.NDArray[np.bool_]
    flag_cost: npt.NDArray[np.bool_]
    reference: int | None
    thresholds: dict[str, float]
    pose_offset: FloatArray | None = None
    pose_concentration: float = float("nan")
    flag_pose: npt.NDArray[np.bool_] | None = None
    pose_margin: FloatArray | None = None
    flag_pose_unsure: npt.NDArray[np.bool_] | None = None
    energy_score: FloatArray | None = None
    energy_ratio: FloatArray | None = None
    flag_energy: npt.NDArray[np.bool_] | None = None
    reflected: npt.NDArray[np.bool_] | None = None
    mirror_margin: FloatArray | None = None
    flag_mirror: npt.NDArray[np.bool_] | None = None

    @property
    def flag_kinds(self) -> dict[str, npt.NDArray[np.bool_]]:
        """Each test's (S,) bool flags by short name.

        ``fallback``, ``gap``, ``order``, ``cost``, ``fit`` (an energy outlier,
        ``flag_energy``), ``turned`` (against an agreeing group, ``flag_pose``), ``unsure``
        (``flag_pose_unsure``) and ``mirror`` (``flag_mirror``); the fit, pose and mirror ones
        are all False when no energies, rotations or margins were given.
        """
        none = np.zeros(len(self.max_gap), dtype=bool)
        optional = {
            "fit": self.flag_energy,
            "turned": self.flag_pose,
            "unsure": self.flag_pose_unsure,
            "mirror": self.flag_mirror,
        }
        return {
            "fallback": self.flag_fallback,
            "gap": self.flag_gap,
            "order": self.flag_order,
            "cost": self.flag_cost,
            **{name: none if f is None else f for name, f in optional.items()},
        }

    @property
    def flagged(self) -> npt.NDArray[np.bool_]:
        """(S,) bool: the shapes with at least one flag."""
        return np.asarray(np.any(list(self.flag_kinds.values()), axis=0), dtype=bool)

    @property
    def n_shapes(self) -> int:
        """Number of shapes S."""
        return len(self.max_gap)

    @property
    def flagged_indices(self) -> list[int]:
        """Indices of the flagged shapes, worst first (most flags, then highest cost score)."""
        idx = np.flatnonzero(self.flagged)
        n_flags = np.sum([f.astype(int) for f in self.flag_kinds.values()], axis=0)
        score = np.nan_to_num(self.cost_score, nan=-np.inf)
        order = sorted(idx.tolist(), key=lambda k: (-n_flags[k], -score[k], -self.max_gap[k], k))
        return [int(k) for k in order]

    @property
    def advice(self) -> list[str]:
        """Group-level hints, one sentence each (empty when there are none).

        When at least half of the shapes whose match has a pose margin (and at least two) are
        flagged pose-unsure, the group's outlines probably do not fix their own rotation
        (near-circular, or near-symmetric like a 2- or 3-fold shape): a rotation-invariant
        match then turns some shapes at random, and pre-aligned data should be compared as
        given. The command line prints these after the per-shape lines, and ``summary.json``
        keeps them (``quality.advice``).
        """
        out = []
        if self.pose_margin is not None:
            with_margin = int(np.isfinite(self.pose_margin).sum())
            unsure = int(self.flag_kinds["unsure"].sum())
            if unsure >= 2 and unsure >= _UNSURE_SHARE * with_margin:
                out.append(
                    f"{unsure} of {with_margin} shapes have an unsure pose: these outlines may "
                    "not fix their own rotation (near-circular or near-symmetric); if the "
                    "shapes are pre-aligned, compare them as given with pose='fixed' "
                    "(--pose fixed)"
                )
        mirrored = int(self.flag_kinds["mirror"].sum())
        if mirrored >= 2:
            out.append(
                f"{mirrored} shapes look like mirror images of the reference: if the group "
                "mixes left and right, landmark it with reflection=True (--reflection)"
            )
        return out

    def reasons(self, k: int) -> list[str]:
        """Why shape ``k`` is flagged, one short phrase per flag (empty when it is not).

        Examples: ``"fallback: no medial ending matched, whole-contour match"``,
        ``"gap 23.4 % of perimeter"``, ``"3 order breaks"``,
        ``"cost outlier z=5.1 (6.2x median)"``, ``"fit outlier: energy z=12.0 (5.3x median)"``.
        """
        if not -self.n_shapes <= k < self.n_shapes:
            raise IndexError(f"shape {k} out of range for {self.n_shapes} shapes")
        out = []
        kinds = self.flag_kinds
        if self.flag_fallback[k]:
            out.append("fallback: no medial ending matched, whole-contour match")
        if self.flag_gap[k]:
            out.append(f"gap {self.max_gap[k]:.1f} % of perimeter")
        if self.flag_order[k]:
            n = int(self.order_breaks[k])
            out.append(f"{n} order break" + ("" if n == 1 else "s"))
        if self.flag_cost[k]:
            out.append(
                f"cost outlier z={self.cost_score[k]:.1f} ({self.cost_ratio[k]:.1f}x median)"
            )
        if kinds["fit"][k] and self.energy_score is not None:
            ratio = np.nan if self.energy_ratio is None else self.energy_ratio[k]
            out.append(f"fit outlier: energy z={self.energy_score[k]:.1f} ({ratio:.1f}x median)")
        if kinds["turned"][k] and self.pose_offset is not None:
            out.append(
                f"turned {self.pose_offset[k]:.0f} deg against the group "
                "(pre-aligned shapes? try pose='fixed', --pose fixed)"
            )
        if kinds["unsure"][k] and self.pose_margin is not None:
            out.append(
                f"pose unsure: margin {self.pose_margin[k]:.2f}, another pose fits about as well"
            )
        if kinds["mirror"][k] and self.mirror_margin is not None:
            out.append(
                f"mirror image? it fits {1.0 / self.mirror_margin[k]:.1f}x better mirrored "
                "(try reflection=True, --reflection)"
            )
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the thresholds, the baseline and one record per shape (NaN as None)."""

        def num(x: float) -> float | None:
            return None if not np.isfinite(x) else round(float(x), 4)

        return {
            "n_flagged": int(np.sum(self.flagged)),
            "flagged": self.flagged_indices,
            "advice": self.advice,
            "reference": self.reference,
            "gap_baseline": num(self.gap_baseline),
            "thresholds": dict(self.thresholds),
            "shapes": [
                {
                    "index": k,
                    "flagged": bool(self.flagged[k]),
                    "reasons": self.reasons(k),
                    "fallback": bool(self.fallback[k]),
                    "max_gap": num(self.max_gap[k]),
                    "gap_ratio": num(self.gap_ratio[k]),
                    "order_breaks": int(self.order_breaks[k]),
                    "winding": int(self.winding[k]),
                    "reflected": self.reflected is not None and bool(self.reflected[k]),
                    "cost_score": num(self.cost_score[k]),
                    "cost_ratio": num(self.cost_ratio[k]),
                    "energy_score": None
                    if self.energy_score is None
                    else num(self.energy_score[k]),
                    "energy_ratio": None
                    if self.energy_ratio is None
                    else num(self.energy_ratio[k]),
                    "pose_offset": None if self.pose_offset is None else num(self.pose_offset[k]),
                    "pose_margin": None if self.pose_margin is None else num(self.pose_margin[k]),
                    "mirror_margin": None
                    if self.mirror_margin is None
                    else num(self.mirror_margin[k]),
                }
                for k in range(self.n_shapes)
            ],
        }


def _landmark_sets(points: npt.ArrayLike, contours: Sequence[Any] | None = None) -> FloatArray:
    """``points`` as an (S, L, 2) float array, with one of ``contours`` per set when given.

    The check of every landmark-set argument of :func:`assess` and the landmark figures.
    """
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 3 or pts.shape[2] != 2:
        raise ValueError(f"points: expected shape (S, L, 2), got {pts.shape}")
    if contours is not None and len(contours) != pts.shape[0]:
        raise ValueError(f"{len(contours)} contours for {pts.shape[0]} landmark sets")
    return pts


def contour_fractions(contour: npt.ArrayLike, points: npt.ArrayLike) -> FloatArray:
    """Position of each point's nearest contour point, as a fraction of the perimeter.

    Parameters
    ----------
    contour
        (N, 2) closed polyline (first point not repeated).
    points
        (q, 2) points.

    Returns
    -------
    (q,) arc length from the contour's first point to the projection of each point, along the
    contour's own direction, divided by the perimeter, in ``[0, 1)``. Unlike the vertex
    parameter of :func:`~medialmark.contour.contour_parameter` this does not assume
    evenly spaced contour points.
    """
    c = np.asarray(contour, dtype=np.float64)
    if c.ndim != 2 or c.shape[1] != 2 or len(c) < 3:
        raise ValueError(f"contour: expected an (N, 2) array with N >= 3, got {c.shape}")
    t = contour_parameter(c, points)
    edges = np.linalg.norm(np.roll(c, -1, axis=0) - c, axis=1)
    cum = np.concatenate([[0.0], np.cumsum(edges)])
    perimeter = float(cum[-1])
    if not perimeter > 0:
        raise ValueError("contour: zero perimeter")
    k = np.minimum(np.floor(t).astype(np.int64), len(c) - 1)
    s = (cum[k] + (t - k) * edges[k]) / perimeter
    return np.asarray(np.mod(s, 1.0), dtype=np.float64)


def _steps(s: FloatArray) -> tuple[FloatArray, int, int]:
    """Gaps, winding and order breaks of one shape's landmark fractions ``s`` (landmark order).

    Every step ``s[l] -> s[l + 1]`` (cyclically) has a forward length ``d`` in [0, 1). Their sum
    is an integer ``w``, the number of times the sequence winds around the contour: 1 when it
    goes once around in the positive direction. A step is *backward* when going back is shorter
    than going forward (``d > 1/2``); its gap is its backward length. A sequence with ``w = 1``
    has no backward steps, even with one forward gap over half the perimeter. Otherwise the
    breaks are the backward steps, or ``|w - 1|`` when that is more (a sequence that goes twice
    around without stepping back).
    """
    d = np.mod(np.roll(s, -1) - s, 1.0)
    d[(d < _TIE) | (d > 1.0 - _TIE)] = 0.0
    w = int(np.rint(np.sum(d)))
    if w == 1:
        return d, 1, 0
    back = d > 0.5
    gaps = np.where(back, 1.0 - d, d)
    return gaps, w, max(int(np.sum(back)), abs(w - 1))


def _robust_z(costs: FloatArray, use: npt.NDArray[np.bool_], rel_floor: float) -> FloatArray:
    """``(c - median) / (1.4826 MAD)`` over the shapes in ``use``; NaN elsewhere.

    The scale has a floor of ``rel_floor * |median|``: on a very uniform group the MAD can be
    almost 0, and differences of a few per cent of the typical cost are not outliers.
    """
    z = np.full(len(costs), np.nan)
    vals = costs[use]
    med = float(np.median(vals))
    mad = float(np.median(np.abs(vals - med)))
    scale = max(1.4826 * mad, rel_floor * abs(med), 1e-12)
    z[use] = (vals - med) / scale
    return z


def assess(
    contours: Sequence[npt.ArrayLike],
    points: npt.ArrayLike,
    *,
    fallback: npt.ArrayLike | None = None,
    transfer_costs: npt.ArrayLike | None = None,
    reference: int | None = None,
    gap_ratio: float = 2.5,
    min_gap: float = 8.0,
    max_order_breaks: int = 0,
    cost_z: float = 3.5,
    min_cost_ratio: float = 4.0,
    cost_floor: float = 0.05,
    min_cost_group: int = 5,
    flag_fallback: bool = True,
    rotations: npt.ArrayLike | None = None,
    pose_offset: float = CONSENSUS["offset"],
    pose_concentration: float = CONSENSUS["concentration"],
    consensus_ratios: npt.ArrayLike | None = None,
    pose_confirm_ratio: float = POSE_CONFIRM_RATIO,
    pose_margins: npt.ArrayLike | None = None,
    pose_margin_min: float = 1.25,
    energies: npt.ArrayLike | None = None,
    energy_z: float = 3.5,
    min_energy_ratio: float = 4.0,
    reflected: npt.ArrayLike | None = None,
    mirror_margins: npt.ArrayLike | None = None,
    mirror_margin_min: float = 0.5,
    mirror_min_energy_ratio: float = 0.5,
) -> Quality:
    """Measure and flag, per shape, the usual failures of a groupwise landmark result.

    Parameters
    ----------
    contours
        S dense closed contours, each (N_k, 2), positively oriented (``Shape.contour``).
    points
        (S, L, 2) landmarks in correspondence; on the reference they run in increasing contour
        order.
    fallback
        (S,) bool: the whole-contour fallback matching was used (``Landmarks.fallback``). None:
        no fallback flags.
    transfer_costs
        (S,) the reference-to-shape match cost, mean chi-squared per pair
        (``Landmarks.transfer_costs``). None: no cost scores.
    reference
        The reference shape's index: its cost is left out of the group statistics (it is 0) and
        its largest gap is the gap baseline. None: the group median is the baseline.
    gap_ratio, min_gap
        A shape's largest gap is flagged when it is more than ``gap_ratio`` times the baseline
        **and** more than ``min_gap`` % of the perimeter. Skipping a protrusion merges the gaps
        around it with the whole protrusion's outline: on a hand whose landmarks are spaced like
        the reference's, the gap at least doubles plus a finger's length, so 2.5 times the
        reference's largest gap is comfortably above the gap-to-gap variation between shapes
        of one class (1.0-1.6 times on the synthetic hands and the shared data sets) and below
        a skipped finger (3-6 times). The absolute floor keeps shapes with few landmarks (100/L
        % apart even when perfect) and near-perfect references from flagging ordinary spacing:
        below 8 % of the perimeter a gap skips too little outline to hide a part.
    max_order_breaks
        Flag a shape with more order breaks than this (default 0: a correct correspondence
        never steps back along the contour).
    cost_z, min_cost_ratio
        Flag a shape whose robust cost z-score exceeds ``cost_z`` **and** whose cost is more
        than ``min_cost_ratio`` times the group's median. 3.5 is Iglewicz & Hoaglin's cut-off
        for the modified z-score. The z-score alone is not enough: transfer costs are skewed
        to the right, and on clean groups (synthetic hands and kidneys, MPEG-7 bell, bat,
        apple) shapes reached z = 3.8-5.7 with costs 1.5-3.3 times the median; the failures
        seen (a kidney among hands, a hand or a bell matched upside down) cost 6-10 times the
        median. 4 sits between. Only high costs are flagged; a low cost is not a failure.
    cost_floor
        Lower bound of the z-score's scale, as a fraction of the median cost (or energy), so
        that a group of almost identical costs does not turn a small difference into a large z.
    min_cost_group
        Fewest shapes with a cost (or energy; the reference excluded) for a median and MAD to
        mean anything; fewer gives NaN scores and no cost (or fit) flags.
    flag_fallback
        Flag shapes matched by the fallback (the fallback is a weaker match: it has no ending
        anchors, so protrusions can slide).
    rotations
        (S,) radians: the rotation that brought each shape into the reference's frame
        (``Landmarks.rotations``). None: no pose flags.
    pose_offset, pose_concentration
        Flag a shape turned more than ``pose_offset`` degrees from the group's circular mean
        rotation, when the rotations' concentration (mean resultant length) is at least
        ``pose_concentration``. With a share p of a pre-aligned group flipped by 180 degrees
        the concentration is 1 - 2p, so 0.5 flags up to a quarter of the group; shapes in
        arbitrary poses have a concentration near 0. The defaults (60 and 0.5) are the pose
        consensus's own rule (``medialmark._core.CONSENSUS``), so the shapes flagged as turned
        are the ones it re-matched and did not move.
    consensus_ratios, pose_confirm_ratio
        (S,) the energy of the pose consensus's re-match in the group's pose over the free
        match's (``Landmarks.consensus_ratios``; NaN where none), and the ratio above which a
        turned shape is not flagged: its outline fits the group's pose that much worse, so the
        image is turned, not the match. None: every turned shape is flagged.
    pose_margins
        (S,) each shape's pose margin (``Landmarks.pose_margins``; NaN where none). None: no
        pose-margin flags.
    pose_margin_min
        Flag a shape whose pose margin is below this, unless the group's rotations agree
        (concentration at least ``pose_concentration``) and the shape is within
        ``pose_offset`` of them. 1.25 was chosen on the tuning split of the ground-truth
        benchmark (``benches/correspondence_gt.py``): held out over three seeds it marks 2 of
        the 4 clean and 5 of the 6 noisy pairs with a gross error (near-symmetric devices whose
        turned copy was taken) and 2 of 356 clean and 7 of 354 noisy right pairs.
    energies
        (S,) the elastic energy of each shape's match (``Landmarks.energies``; NaN where none).
        None: no fit flags.
    energy_z, min_energy_ratio
        Flag a shape whose energy's robust z-score exceeds ``energy_z`` **and** whose energy is
        more than ``min_energy_ratio`` times the group's median: a fit outlier. Chosen on the
        tuning split of the groupwise ground truth (``benches/group_gt.py``): there the right
        members reached 1.9 times the median clean and 2.7 times noisy (specks and notches),
        and 4 leaves room above that, as for the cost. Held out, the wrong members it flagged
        were at 4.3-8.9 times; no right member of those groups, and no shape of the Momocs
        hearts and fishes, the IMM contours or 40 synthetic hands, was above 3.5 times.
    reflected
        (S,) bool: the shape was matched as a mirror image (``Landmarks.reflected``), so its
        landmarks go round it in the negative direction, and its order and gaps are measured
        that way. None: no shape is mirrored.
    mirror_margins, mirror_margin_min, mirror_min_energy_ratio
        (S,) each shape's mirror margin (``Landmarks.mirror_margins``; NaN where none), and
        the margin below which it is flagged as a likely mirror image, unless (with
        ``energies``) its own match's energy is under ``mirror_min_energy_ratio`` times the
        group's median: a shape that registers with the reference far better than the group
        does is matched right either way (an exact mirror copy of a mirror-symmetric
        reference: MPEG-7 has such bells, jars and flies, at 0.04-0.4 times the median; the
        mirror images of asymmetric shapes seen were at 0.87-7 times). None: no mirror flags.
        0.5 (the mirror fits twice as well): against the group's reference, the largest ratio
        of the unmirrored over the mirrored energy of a shape was 1.4 on groups with no mirror
        images (40 Momocs hearts and 40 fishes, the IMM contours, the 99 Kimia shapes by class,
        20 synthetic hands), and 3.3 to 4.0 for the mirror images among 20 MPEG-7 deer, horses
        and elephants.

    Returns
    -------
    Quality

    Raises
    ------
    ValueError
        When the shapes of the arguments disagree or a contour is degenerate.
    """
    pts = _landmark_sets(points, contours)
    s_count, l_count = pts.shape[:2]
    if l_count < 2:
        raise ValueError(f"points: need at least 2 landmarks per shape, got {l_count}")
    if reference is not None and not 0 <= reference < s_count:
        raise ValueError(f"reference {reference} out of range for {s_count} shapes")

    mirrored = np.zeros(s_count, dtype=bool)
    if reflected is not None:
        mirrored = np.asarray(reflected, dtype=bool).reshape(-1)
        if mirrored.shape != (s_count,):
            raise ValueError(f"reflected: expected shape ({s_count},), got {mirrored.shape}")
    max_gap = np.zeros(s_count)
    winding = np.zeros(s_count, dtype=np.int64)
    breaks = np.zeros(s_count, dtype=np.int64)
    for k in range(s_count):
        try:
            s = contour_fractions(contours[k], pts[k])
        except ValueError as exc:
            raise ValueError(f"shape {k}: {exc}") from exc
        # A mirror image's landmarks run round it backwards: measured along -s, that is once
        # round forwards, and its winding is reported negated (-1 when right).
        gaps, w, b = _steps(np.mod(-s, 1.0) if mirrored[k] else s)
        max_gap[k] = 100.0 * float(np.max(gaps))
        winding[k] = -w if mirrored[k] else w
        breaks[k] = b

    baseline = float(max_gap[reference]) if reference is not None else float(np.median(max_gap))
    ratio = max_gap / max(baseline, 1e-12)
    flag_gap = (ratio > gap_ratio) & (max_gap > min_gap)
    flag_order = breaks > max_order_breaks

    fb = np.zeros(s_count, dtype=bool)
    if fallback is not None:
        fb = np.asarray(fallback, dtype=bool).reshape(-1)
        if fb.shape != (s_count,):
            raise ValueError(f"fallback: expected shape ({s_count},), got {fb.shape}")
    flag_fb = fb.copy() if flag_fallback else np.zeros(s_count, dtype=bool)
    if reference is not None:
        flag_fb[reference] = False  # the reference is not matched to itself

    def outliers(
        values: npt.ArrayLike, name: str, z_cut: float, ratio_cut: float
    ) -> tuple[FloatArray, FloatArray, npt.NDArray[np.bool_]]:
        """Return the robust z-scores, ratios to the median and flags of one per-shape value."""
        v = np.asarray(values, dtype=np.float64).reshape(-1)
        if v.shape != (s_count,):
            raise ValueError(f"{name}: expected shape ({s_count},), got {v.shape}")
        score, ratio = np.full(s_count, np.nan), np.full(s_count, np.nan)
        use = np.isfinite(v)
        if reference is not None:
            use[reference] = False
        if int(np.sum(use)) >= min_cost_group:
            score = _robust_z(v, use, cost_floor)
            ratio[use] = v[use] / max(float(np.median(v[use])), 1e-300)
        flag = (np.nan_to_num(score, nan=-np.inf) > z_cut) & (
            np.nan_to_num(ratio, nan=-np.inf) > ratio_cut
        )
        return score, ratio, np.asarray(flag, dtype=bool)

    score = np.full(s_count, np.nan)
    cost_ratio = np.full(s_count, np.nan)
    flag_cost = np.zeros(s_count, dtype=bool)
    if transfer_costs is not None:
        score, cost_ratio, flag_cost = outliers(
            transfer_costs, "transfer_costs", cost_z, min_cost_ratio
        )
    energy = None
    if energies is not None:
        energy = outliers(energies, "energies", energy_z, min_energy_ratio)

    offsets: FloatArray | None = None
    conc = float("nan")
    flag_pose: npt.NDArray[np.bool_] | None = None
    if rotations is not None:
        rot = np.asarray(rotations, dtype=np.float64).reshape(-1)
        if rot.shape != (s_count,):
            raise ValueError(f"rotations: expected shape ({s_count},), got {rot.shape}")
        z = np.exp(1j * rot)
        mean = complex(np.mean(z))
        conc = abs(mean)
        offsets = np.degrees(np.abs(np.angle(z * np.conj(mean) / max(conc, 1e-300))))
        flag_pose = np.asarray((offsets > pose_offset) & (conc >= pose_concentration), dtype=bool)
        if consensus_ratios is not None:
            ratios = np.asarray(consensus_ratios, dtype=np.float64).reshape(-1)
            if ratios.shape != (s_count,):
                raise ValueError(
                    f"consensus_ratios: expected shape ({s_count},), got {ratios.shape}"
                )
            # The group's pose fits far worse: the outline confirms the shape's own pose.
            flag_pose &= ~(np.nan_to_num(ratios, nan=-np.inf) > pose_confirm_ratio)
        if reference is not None:
            # The reference's landmarks are its own samples, however it is turned (the pose
            # consensus leaves it alone too).
            flag_pose[reference] = False

    margins: FloatArray | None = None
    flag_unsure: npt.NDArray[np.bool_] | None = None
    if pose_margins is not None:
        margins = np.asarray(pose_margins, dtype=np.float64).reshape(-1)
        if margins.shape != (s_count,):
            raise ValueError(f"pose_margins: expected shape ({s_count},), got {margins.shape}")
        unsure = np.nan_to_num(margins, nan=np.inf) < pose_margin_min
        if offsets is not None and conc >= pose_concentration:
            unsure &= offsets > pose_offset  # the group's agreeing pose confirms this one
        flag_unsure = np.asarray(unsure, dtype=bool)

    mirror: FloatArray | None = None
    flag_mirror: npt.NDArray[np.bool_] | None = None
    if mirror_margins is not None:
        mirror = np.asarray(mirror_margins, dtype=np.float64).reshape(-1)
        if mirror.shape != (s_count,):
            raise ValueError(f"mirror_margins: expected shape ({s_count},), got {mirror.shape}")
        flag_mirror = np.asarray(np.nan_to_num(mirror, nan=np.inf) < mirror_margin_min)
        if energy is not None:
            # Registers far better than the group: the correspondence is not in doubt.
            flag_mirror &= ~(np.nan_to_num(energy[1], nan=np.inf) < mirror_min_energy_ratio)
        if reference is not None:
            flag_mirror[reference] = False

    return Quality(
        reflected=mirrored,
        mirror_margin=mirror,
        flag_mirror=flag_mirror,
        energy_score=None if energy is None else energy[0],
        energy_ratio=None if energy is None else energy[1],
        flag_energy=None if energy is None else energy[2],
        pose_offset=offsets,
        pose_concentration=conc,
        flag_pose=flag_pose,
        pose_margin=margins,
        flag_pose_unsure=flag_unsure,
        fallback=fb,
        max_gap=max_gap,
        gap_ratio=ratio,
        gap_baseline=baseline,
        order_breaks=breaks,
        winding=winding,
        cost_score=score,
        cost_ratio=cost_ratio,
        flag_fallback=flag_fb,
        flag_gap=np.asarray(flag_gap, dtype=bool),
        flag_order=np.asarray(flag_order, dtype=bool),
        flag_cost=np.asarray(flag_cost, dtype=bool),
        reference=reference,
        thresholds={
            "gap_ratio": gap_ratio,
            "min_gap": min_gap,
            "max_order_breaks": max_order_breaks,
            "cost_z": cost_z,
            "min_cost_ratio": min_cost_ratio,
            "cost_floor": cost_floor,
            "min_cost_group": min_cost_group,
            "flag_fallback": flag_fallback,
            "pose_offset": pose_offset,
            "pose_concentration": pose_concentration,
            "pose_confirm_ratio": pose_confirm_ratio,
            "pose_margin_min": pose_margin_min,
            "energy_z": energy_z,
            "min_energy_ratio": min_energy_ratio,
            "mirror_margin_min": mirror_margin_min,
            "mirror_min_energy_ratio": mirror_min_energy_ratio,
        },
    )


def per_shape(lm: Landmarks, name: str) -> npt.NDArray[Any] | None:
    """Return ``lm.<name>`` when it holds one value per shape, else None.

    A :class:`~medialmark.Landmarks` made by hand (or by an older medialmark) may lack the
    per-shape fields, or hold them empty.
    """
    value = getattr(lm, name, None)
    if value is None or len(value) != lm.n_shapes:
        return None
    return np.asarray(value)


def assess_landmarks(
    lm: Landmarks, points: npt.ArrayLike | None = None, **thresholds: Any
) -> Quality:
    """:func:`assess` a :func:`~medialmark.landmark` result.

    Parameters
    ----------
    lm
        The result: its shapes' contours, ``fallback``, ``transfer_costs``, ``rotations``,
        ``consensus_ratios``, ``pose_margins``, ``energies``, ``reflected``,
        ``mirror_margins`` and reference.
    points
        Landmarks to assess instead of ``lm.points`` (e.g. slid along the outlines).
    **thresholds
        Keyword arguments of :func:`assess` (``gap_ratio``, ``cost_z``, ...).

    Returns
    -------
    Quality
    """
    return assess(
        [s.contour for s in lm.shapes],
        lm.points if points is None else points,
        fallback=per_shape(lm, "fallback"),
        transfer_costs=per_shape(lm, "transfer_costs"),
        rotations=per_shape(lm, "rotations"),
        consensus_ratios=per_shape(lm, "consensus_ratios"),
        pose_margins=per_shape(lm, "pose_margins"),
        energies=per_shape(lm, "energies"),
        reflected=per_shape(lm, "reflected"),
        mirror_margins=per_shape(lm, "mirror_margins"),
        reference=lm.reference,
        **thresholds,
    )
