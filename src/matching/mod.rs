//! Correspondence between the samples of two shapes (Xie & Heng 2005, section 3), the paper's
//! method as published, and the two baselines it is compared with.
//!
//! [`Method::Medial`], medialmark's default, runs these stages; [`Method::XieHeng`] is the
//! paper's method (stages 1–5 with a linear assignment in 1 and no regularisation in 4):
//!
//! 0. **Pose** ([`pose`], [`MatchParams::pose`]). With [`Pose::Auto`] (the default) `b` is
//!    rotated (and, with [`MatchParams::reflection`], mirrored) into `a`'s frame before any
//!    descriptor is compared: candidate rotations from a Procrustes scan over cyclic shifts are
//!    each matched (on a sparser `b`, the close ones again on all of it) and ranked by the
//!    elastic energy of the result. Measured on the
//!    ground-truth benchmark (`benches/correspondence_gt.py`, tuning split, mean error in % of
//!    √area): with a fixed frame the error is 190 % over the full circle of rotations, with
//!    tangent-relative descriptors (`rotation_invariant`) 1.35 % on held-out shapes but with
//!    whole-contour slips, with the estimated pose 1.49 % before and 0.29 % after the elastic
//!    refinement (stage 6). Ranking candidates by mean χ² instead of elastic energy picked a
//!    wrong 120° rotation on 12 of 80 pairs of the 3-fold Momocs hearts (p90 of the human
//!    landmark transfer 1.01 against 0.14 of √area).
//! 1. **Endings.** [`Method::Medial`]: the endings, ordered by their tips along the contour,
//!    are aligned as two cyclic sequences (the module `endings`): matched pairs never cross, an
//!    unmatched ending costs half the dummy cost, so a finger is never skipped while its
//!    neighbour gets two, and k-fold symmetric shapes get a rotation of their arms.
//!    [`Method::XieHeng`]: the χ² cost between the shape contexts of the medial-axis endings of
//!    the two shapes is solved by [`lapjv`](crate::assign::lapjv) on the matrix
//!    `min(cost, dummy_cost)`; pairs whose real cost is `>= dummy_cost` are then dropped. This is
//!    exactly the dummy-padded assignment in which leaving
//!    a pair of endings unmatched costs `dummy_cost` (so endings may stay unmatched when the counts
//!    differ and also when their best real cost is too high), without building the padded matrix.
//! 2. **Tangent points.** Each matched ending pair maps its two boundary contact points
//!    `t0 → t0'` and `t1 → t1'`. The contact points are ordered as in
//!    [`MedialAxis::tangents`](crate::medial::MedialAxis::tangents) (walking the contour forward
//!    from `t0` to `t1` passes through the tip) and both contours are positively oriented, so this
//!    is the only orientation-preserving mapping; the paper's alternative, the crossed mapping
//!    `t0 → t1', t1 → t0'`, would reverse the direction of travel at the tip and make the two
//!    anchors of one ending pair enclose a short arc on one shape and nearly the whole contour on
//!    the other (measured on the Momocs hearts: choosing by χ² picked it for many sharp tips,
//!    whose two contact points have near-identical descriptors, and those pairs gave the largest
//!    landmark-transfer errors). Contact points are contour indices; each is
//!    **snapped to the nearest sample** along the contour (so the landmarks stay the γ-samples), the
//!    earlier sample on a tie. Each mapping is an *anchor* `(sample of a, sample of b)`; repeated
//!    anchors are merged.
//! 3. **Order consistency.** Anchors that would break the common cyclic order would make the
//!    segments cross. The kept anchors are the **largest subset whose order along a's contour is a
//!    cyclic rotation of their order along b's** (both strictly increasing), and among subsets of
//!    that size the one with the smallest summed anchor χ². Found exactly: for every rotation a
//!    maximum-size / minimum-cost increasing subsequence with a Fenwick tree, O(k² log k) for k
//!    anchors.
//! 4. **Segments.** Consecutive kept anchors cut both contours into corresponding segments. Inside
//!    each, the side with fewer interior samples (m) has every sample matched, in order, to m of the
//!    other side's n interior samples, minimising the summed χ² — a dynamic programme over the
//!    O(m·(n−m+1)) band of feasible cells; ties prefer the earlier sample of the longer side.
//!    [`Method::Medial`] adds to each pair's χ² an arc-length regularisation
//!    ([`MatchParams::regularization`]): on smooth stretches, where neighbouring shape contexts
//!    barely differ, the plain programme pushes the matches to the start of the segment.
//! 5. **Fallback.** With no kept anchor (e.g. a circle has no medial endings) the same order
//!    preserving programme runs over the whole contour for every cyclic start: sample 0 of the
//!    shape with fewer samples is matched to each sample of the other in turn and the cheapest
//!    result is kept ([`Correspondence::fallback`] is then `true`). Optimal paths of different
//!    starts do not cross, so a divide and conquer over the starts (Maes 1990) confines each
//!    start's programme to the strip between two solved ones: O(n·m·log n), not O(n·m·(n − m)).
//!
//! 6. **Refinement** ([`Method::Medial`], [`MatchParams::refine`]; the module [`refine`]): the
//!    partners on `b` are moved to where an elastic (square-root-velocity) registration of the
//!    two outlines within a band around the medial map puts them: continuous contour positions
//!    ([`Correspondence::positions_b`]), between `b`'s samples.
//!
//! [`match_shapes`] picks the samples: `a`'s γ-samples, and on `b` its γ-samples
//! ([`Method::XieHeng`]) or `density ×` as many evenly spaced candidates ([`Method::Medial`]).
//!
//! The pairs are returned in the curve order of `a` (increasing sample index of `a`); every pair's
//! cost is the χ² of the two samples' shape contexts and [`Correspondence::cost`] is their sum.
//! Every sample of the shape with fewer samples within each segment is matched, so there are at most
//! `min(a.samples.len(), b.samples.len())` pairs.
//!
//! **Symmetry.** With [`Pose::Fixed`] and each shape offering its own samples, when every stage
//! has a unique optimum — the generic case for real-valued
//! descriptors — `match_inputs(b, a)` gives the same pairs with the roles swapped and the same
//! cost: χ² is exactly symmetric, the assignment, the subset and the
//! segment programme (whose shorter/longer roles do not depend on the argument order) are all
//! symmetric problems. With ties (e.g. equal integer costs) the tie rules may pick different
//! optima in the two directions.
//!
//! Baselines: [`Method::ShapeContext`] (Belongie et al.) — one global
//! [`lapjv`](crate::assign::lapjv) assignment on the sample χ² matrix, no order constraint;
//! [`Method::ArcLength`] — the samples of the shape with
//! fewer samples at their proportional arc-length position on the other (`j = ⌊i·n_long/n_short⌋`,
//! plus a cyclic shift), with the shift of minimum summed χ².

mod baselines;
mod consecutive;
mod correspondence;
mod cyclic;
mod dispatch;
mod endings;
mod input;
mod medial;
mod params;
pub mod pose;
pub mod refine;
mod subset;
#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests;

pub use correspondence::{Anchor, Correspondence, Segment};
pub use dispatch::{match_inputs, match_shapes};
pub use input::{MatchInput, REFERENCE_POINTS};
pub use params::{
    MatchParams, Method, Pose, DEFAULT_DENSITY, DEFAULT_GAMMA, DEFAULT_REGULARIZATION,
};

use input::reference_points_n;

const _: () = {
    const fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<MatchInput>();
    assert_send_sync::<Correspondence>();
};
