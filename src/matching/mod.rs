//! Correspondence between the samples of two shapes (Xie & Heng 2005, section 3), the paper's
//! method as published, and the two baselines it is compared with.
//!
//! [`Method::Medial`], medialmark's default, runs these stages; [`Method::XieHeng`] is the
//! paper's method (stages 1–5 with a linear assignment in 1 and no regularisation in 4):
//!
//! 0. **Pose** ([`pose`], [`MatchParams::pose`]). With [`Pose::Auto`] (the default) `b` is
//!    rotated (and, with [`MatchParams::reflection`], mirrored) into `a`'s frame before any
//!    descriptor is compared: candidate rotations from a Procrustes scan over cyclic shifts are
//!    each matched in full and ranked by the elastic energy of the result. Measured on the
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
//!    the two shapes is solved by [`lapjv`] on the matrix `min(cost, dummy_cost)`; pairs whose
//!    real cost is `>= dummy_cost` are then dropped. This is exactly the dummy-padded assignment in which leaving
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
//! Baselines: [`Method::ShapeContext`] (Belongie et al.) — one global [`lapjv`] assignment on the
//! sample χ² matrix, no order constraint; [`Method::ArcLength`] — the samples of the shape with
//! fewer samples at their proportional arc-length position on the other (`j = ⌊i·n_long/n_short⌋`,
//! plus a cyclic shift), with the shift of minimum summed χ².

mod endings;
pub mod pose;
pub mod refine;

use crate::assign::lapjv;
use crate::descriptor::{
    chi2, chi2_matrix, mean_pairwise_distance, shape_contexts_with_scale, ShapeContextParams,
    ShapeContexts,
};
use crate::error::{Error, Result};
use crate::geometry::Point;

/// Everything matching needs from one shape, computed once per shape (groupwise matching reuses
/// it for all pairs). Build it with [`MatchInput::new`]; [`match_inputs`] re-checks consistency.
#[derive(Clone, Debug)]
pub struct MatchInput {
    /// Dense closed contour, positive orientation, uniform spacing.
    pub contour: Vec<Point>,
    /// Strictly increasing indices into `contour`: the samples to put in correspondence.
    pub samples: Vec<usize>,
    /// Medial-axis ending positions.
    pub endings: Vec<Point>,
    /// Per ending, the contour indices of the two boundary contact points of its maximal disc,
    /// ordered so that walking the contour forward from the first to the second passes through
    /// the tip (as [`MedialAxis::tangents`](crate::medial::MedialAxis::tangents)).
    pub tangents: Vec<[usize; 2]>,
    /// Shape contexts of the samples relative to all samples (row `i` = sample `i`).
    pub descriptors: ShapeContexts,
    /// Shape contexts of the endings relative to all samples.
    pub ending_descriptors: ShapeContexts,
    /// Shape contexts of the tangent points (rows `2e` and `2e + 1` for ending `e`) relative to
    /// all samples.
    pub tangent_descriptors: ShapeContexts,
    /// The parameters the descriptors were computed with.
    pub shape_context: ShapeContextParams,
    /// The distance unit of the descriptors: the mean pairwise distance of the reference points.
    pub scale: f64,
    /// This input in its canonical frame ([`Pose::Auto`]), computed on first use: groupwise
    /// matching reuses one input for a whole row of matches.
    canonical: std::sync::OnceLock<Box<MatchInput>>,
}

const _: () = {
    const fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<MatchInput>();
    assert_send_sync::<Correspondence>();
};

impl MatchInput {
    /// Validates the parts and computes the three descriptor sets (samples, endings, tangent
    /// points), all relative to the same [`REFERENCE_POINTS`] evenly spaced contour points and
    /// with their mean pairwise distance as the unit.
    ///
    /// The reference set is independent of the samples: γ-samples are dense where the local
    /// feature size is small, so histograms counted over them would describe the sampling as
    /// much as the shape, and two shapes sampled differently would get dissimilar descriptors at
    /// corresponding points. (Measured on the Momocs hearts and fishes with the γ-samples as
    /// reference, correct ending pairs mostly cost 0.3–0.5 and fell above the dummy cost, so
    /// 40–50 % of the pairs had no anchor at all; against the even reference that fell to
    /// 15–25 % and the mean landmark-transfer error dropped by ~10 % on the fishes.)
    ///
    /// With `params.rotation_invariant` the reference angle of a sample or tangent point is the
    /// contour's tangent direction there (central difference), and that of an ending the direction
    /// from the ending to the contour point midway along the shorter arc between its two contact
    /// points (the tip of the protrusion the ending belongs to).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] when the contour has fewer than 3 points or non-finite ones or is
    /// not positively oriented (see [`signed_area`](crate::geometry::signed_area)), there
    /// are fewer than 3 samples, the samples are not strictly increasing or out of range, the
    /// ending and tangent counts differ, or a tangent index is out of range; errors of
    /// [`shape_contexts_with_scale`].
    ///
    /// # Runtime
    /// O(r² + r·(n + 3e)) for r = [`REFERENCE_POINTS`] reference points, n samples and e endings.
    pub fn new(
        contour: Vec<Point>,
        samples: Vec<usize>,
        endings: Vec<Point>,
        tangents: Vec<[usize; 2]>,
        params: &ShapeContextParams,
    ) -> Result<MatchInput> {
        MatchInput::build(contour, samples, endings, tangents, params, None)
    }

    /// [`MatchInput::new`] with the distance unit given (a rotated or mirrored copy of an input
    /// has its input's unit), skipping its O(r²) computation.
    pub(crate) fn build(
        contour: Vec<Point>,
        samples: Vec<usize>,
        endings: Vec<Point>,
        tangents: Vec<[usize; 2]>,
        params: &ShapeContextParams,
        scale: Option<f64>,
    ) -> Result<MatchInput> {
        params.validate()?;
        validate_parts(&contour, &samples, &endings, &tangents)?;
        let n = contour.len();
        let reference = reference_points(&contour);
        let pts: Vec<Point> = samples.iter().map(|&i| contour[i]).collect();
        let tangent_pts: Vec<Point> = tangents
            .iter()
            .flat_map(|t| [contour[t[0]], contour[t[1]]])
            .collect();
        let scale = match scale {
            Some(v) => v,
            None => mean_pairwise_distance(&reference)?,
        };
        let (sa, ea, ta) = if params.rotation_invariant {
            let tangent_angle = |k: usize| {
                let p = contour[(k + n - 1) % n];
                let q = contour[(k + 1) % n];
                (q[1] - p[1]).atan2(q[0] - p[0])
            };
            let sa: Vec<f64> = samples.iter().map(|&k| tangent_angle(k)).collect();
            let ta: Vec<f64> = tangents
                .iter()
                .flat_map(|t| [tangent_angle(t[0]), tangent_angle(t[1])])
                .collect();
            let ea: Vec<f64> = endings
                .iter()
                .zip(&tangents)
                .map(|(e, t)| {
                    let g = (t[1] + n - t[0]) % n;
                    let mid = if g <= n - g {
                        (t[0] + g / 2) % n
                    } else {
                        (t[1] + (n - g) / 2) % n
                    };
                    let tip = contour[mid];
                    (tip[1] - e[1]).atan2(tip[0] - e[0])
                })
                .collect();
            (Some(sa), Some(ea), Some(ta))
        } else {
            (None, None, None)
        };
        let descriptors =
            shape_contexts_with_scale(&reference, &pts, sa.as_deref(), scale, params)?;
        let ending_descriptors =
            shape_contexts_with_scale(&reference, &endings, ea.as_deref(), scale, params)?;
        let tangent_descriptors =
            shape_contexts_with_scale(&reference, &tangent_pts, ta.as_deref(), scale, params)?;
        Ok(MatchInput {
            contour,
            samples,
            endings,
            tangents,
            scale,
            canonical: std::sync::OnceLock::new(),
            descriptors,
            ending_descriptors,
            tangent_descriptors,
            shape_context: params.clone(),
        })
    }

    /// Checks that the fields are mutually consistent (as [`MatchInput::new`] leaves them).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] describing the first inconsistency.
    pub fn validate(&self) -> Result<()> {
        validate_parts(&self.contour, &self.samples, &self.endings, &self.tangents)?;
        let bins = self.shape_context.bins();
        for (what, d, rows) in [
            ("sample", &self.descriptors, self.samples.len()),
            ("ending", &self.ending_descriptors, self.endings.len()),
            ("tangent", &self.tangent_descriptors, 2 * self.endings.len()),
        ] {
            if d.len() != rows
                || (rows > 0 && d.bins() != bins)
                || d.as_slice().len() != rows * d.bins()
            {
                return Err(Error::InvalidInput(format!(
                    "{what} descriptors: {} rows of {} bins, expected {rows} rows of {bins}",
                    d.len(),
                    d.bins()
                )));
            }
        }
        Ok(())
    }
}

/// Number of evenly spaced contour points every shape context is computed against
/// ([`MatchInput::new`]); the whole contour when it has fewer points.
pub const REFERENCE_POINTS: usize = 128;

/// [`REFERENCE_POINTS`] evenly spaced points of the (uniformly spaced) dense contour.
fn reference_points(contour: &[Point]) -> Vec<Point> {
    reference_points_n(contour, REFERENCE_POINTS)
}

/// `count` (at most the contour's length) evenly spaced points of the dense contour.
fn reference_points_n(contour: &[Point], count: usize) -> Vec<Point> {
    let n = contour.len();
    let count = count.min(n);
    (0..count).map(|k| contour[k * n / count]).collect()
}

fn validate_parts(
    contour: &[Point],
    samples: &[usize],
    endings: &[Point],
    tangents: &[[usize; 2]],
) -> Result<()> {
    let n = contour.len();
    if n < 3 {
        return Err(Error::InvalidInput(format!(
            "contour needs at least 3 points, got {n}"
        )));
    }
    if let Some(i) = contour
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(Error::InvalidInput(format!(
            "contour point {i} is not finite"
        )));
    }
    if crate::geometry::signed_area(contour) <= 0.0 {
        return Err(Error::InvalidInput(
            "contour must have positive orientation (signed area > 0)".to_string(),
        ));
    }
    if samples.len() < 3 {
        return Err(Error::InvalidInput(format!(
            "matching needs at least 3 samples, got {}",
            samples.len()
        )));
    }
    if let Some(k) = (1..samples.len()).find(|&k| samples[k] <= samples[k - 1]) {
        return Err(Error::InvalidInput(format!(
            "sample indices must be strictly increasing: sample {k} is {} after {}",
            samples[k],
            samples[k - 1]
        )));
    }
    if let Some(&last) = samples.last() {
        if last >= n {
            return Err(Error::InvalidInput(format!(
                "sample index {last} out of range for a contour of {n} points"
            )));
        }
    }
    if tangents.len() != endings.len() {
        return Err(Error::InvalidInput(format!(
            "{} tangent pairs for {} endings",
            tangents.len(),
            endings.len()
        )));
    }
    if let Some(i) = endings
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(Error::InvalidInput(format!("ending {i} is not finite")));
    }
    if let Some(i) = tangents.iter().position(|t| t[0] >= n || t[1] >= n) {
        return Err(Error::InvalidInput(format!(
            "tangent indices {:?} of ending {i} out of range for a contour of {n} points",
            tangents[i]
        )));
    }
    Ok(())
}

/// Which correspondence method [`match_inputs`] runs (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// medialmark's default: endings aligned in cyclic order, order-consistent anchors, and a
    /// per-segment dynamic programme with an arc-length regularisation.
    Medial,
    /// Xie & Heng as published: endings by linear assignment, order-consistent anchors, and the
    /// plain per-segment dynamic programme on χ².
    XieHeng,
    /// Belongie et al.: one global assignment of the samples on χ², no order constraint.
    ShapeContext,
    /// Proportional arc-length positions with the best cyclic shift.
    ArcLength,
}

impl Method {
    /// The name used on the Python side and the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Medial => "medial",
            Method::XieHeng => "xie_heng",
            Method::ShapeContext => "shape_context",
            Method::ArcLength => "arclength",
        }
    }
    /// `true` for the two methods built on the medial axis ([`Method::Medial`],
    /// [`Method::XieHeng`]): they match γ-samples and use endings.
    pub fn is_medial(self) -> bool {
        matches!(self, Method::Medial | Method::XieHeng)
    }
}

impl std::str::FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Method> {
        match s {
            "medial" => Ok(Method::Medial),
            "xie_heng" => Ok(Method::XieHeng),
            "shape_context" => Ok(Method::ShapeContext),
            "arclength" => Ok(Method::ArcLength),
            other => Err(Error::param(
                "method",
                format!(
                    "must be 'medial', 'xie_heng', 'shape_context' or 'arclength', got {other:?}"
                ),
            )),
        }
    }
}

/// How [`match_inputs`] treats the pose (rotation) of the second shape relative to the first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pose {
    /// Estimate the rotation (see [`pose`]) and match in the aligned frame: the result does not
    /// depend on the rotation of either input. The default.
    Auto,
    /// The shapes are already in a common pose: compare them as given (absolute angles).
    Fixed,
    /// The rotation of `b` relative to `a` is known to be about this many radians
    /// (counter-clockwise in x, y; [`Correspondence::rotation`]'s convention): `b` is matched
    /// there, then the rotation is refined as with [`Pose::Auto`]. Groupwise landmarking uses it
    /// for its pose consensus ([`crate::groupwise`]).
    Near(f64),
}

impl Pose {
    /// `"auto"` or `"fixed"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Pose::Auto => "auto",
            Pose::Fixed => "fixed",
            Pose::Near(_) => "near",
        }
    }
}

impl std::str::FromStr for Pose {
    type Err = Error;
    fn from_str(s: &str) -> Result<Pose> {
        match s {
            "auto" => Ok(Pose::Auto),
            "fixed" => Ok(Pose::Fixed),
            other => Err(Error::param(
                "pose",
                format!("must be 'auto' or 'fixed', got {other:?}"),
            )),
        }
    }
}

/// Parameters of [`match_inputs`].
#[non_exhaustive]
#[derive(Clone, Debug, PartialEq)]
pub struct MatchParams {
    /// The method (default [`Method::Medial`]).
    pub method: Method,
    /// The shape context parameters the inputs must have been built with (default
    /// [`ShapeContextParams::default`]); [`match_inputs`] refuses inputs built otherwise.
    pub shape_context: ShapeContextParams,
    /// Cost of leaving a pair of endings unmatched (default 0.25, the dummy cost of Belongie et
    /// al.'s outlier handling; χ² of normalised histograms lies in [0, 1]). Ending pairs costing
    /// this much or more are never matched. `+inf` keeps every assigned pair.
    pub dummy_cost: f64,
    /// Pose handling (default [`Pose::Auto`]).
    pub pose: Pose,
    /// Also try the mirror image of the second shape (left and right hands, leaves); default
    /// `false`. The mirrored pose is kept when it matches more cheaply.
    pub reflection: bool,
    /// Candidate rotations tried by [`Pose::Auto`] (default 4; see [`pose`]). With 1, the best
    /// shift of the Procrustes scan gives the rotation, with no ranking by elastic energy and no
    /// refinement: the fast estimate that groupwise landmarking uses for the cost table that
    /// chooses the reference ([`crate::groupwise`]).
    pub pose_candidates: usize,
    /// Weight of the arc-length regularisation of [`Method::Medial`]'s segment programme
    /// (default [`DEFAULT_REGULARIZATION`]): a pair whose relative positions along its segment
    /// differ by δ (in fractions of the perimeter) costs `regularization · δ²` on top of its χ².
    /// 0 gives the paper's programme.
    pub regularization: f64,
    /// [`Method::Medial`]: refine the partners on `b` elastically within a band around the
    /// medial correspondence ([`refine`]); default `true`.
    pub refine: bool,
}

/// Default [`MatchParams::regularization`].
pub const DEFAULT_REGULARIZATION: f64 = 20.0;

impl Default for MatchParams {
    fn default() -> Self {
        MatchParams {
            method: Method::Medial,
            shape_context: ShapeContextParams::default(),
            dummy_cost: 0.25,
            pose: Pose::Auto,
            reflection: false,
            pose_candidates: 4,
            regularization: DEFAULT_REGULARIZATION,
            refine: true,
        }
    }
}

impl MatchParams {
    /// Sets [`method`](Self::method).
    pub fn method(mut self, v: Method) -> Self {
        self.method = v;
        self
    }
    /// Sets [`shape_context`](Self::shape_context).
    pub fn shape_context(mut self, v: ShapeContextParams) -> Self {
        self.shape_context = v;
        self
    }
    /// Sets [`dummy_cost`](Self::dummy_cost).
    pub fn dummy_cost(mut self, v: f64) -> Self {
        self.dummy_cost = v;
        self
    }
    /// Sets [`pose`](Self::pose).
    pub fn pose(mut self, v: Pose) -> Self {
        self.pose = v;
        self
    }
    /// Sets [`reflection`](Self::reflection).
    pub fn reflection(mut self, v: bool) -> Self {
        self.reflection = v;
        self
    }
    /// Sets [`pose_candidates`](Self::pose_candidates).
    pub fn pose_candidates(mut self, v: usize) -> Self {
        self.pose_candidates = v;
        self
    }
    /// Sets [`refine`](Self::refine).
    pub fn refine(mut self, v: bool) -> Self {
        self.refine = v;
        self
    }
    /// Sets [`regularization`](Self::regularization).
    pub fn regularization(mut self, v: f64) -> Self {
        self.regularization = v;
        self
    }
    /// Checks the ranges.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `dummy_cost` is NaN or negative, `pose_candidates` is 0,
    /// `regularization` is negative or not finite, or the shape context parameters are invalid.
    pub fn validate(&self) -> Result<()> {
        self.shape_context.validate()?;
        if self.dummy_cost.is_nan() || self.dummy_cost < 0.0 {
            return Err(Error::param(
                "dummy_cost",
                format!("must be >= 0, got {}", self.dummy_cost),
            ));
        }
        if self.pose_candidates == 0 {
            return Err(Error::param("pose_candidates", "must be at least 1"));
        }
        if !(self.regularization.is_finite() && self.regularization >= 0.0) {
            return Err(Error::param(
                "regularization",
                format!("must be finite and >= 0, got {}", self.regularization),
            ));
        }
        Ok(())
    }
}

/// A pair of corresponding pieces of the two contours between two consecutive kept anchors.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Sample positions in `a` of the start and end anchor; the piece runs forward (cyclically)
    /// from `a[0]` to `a[1]`, and is the whole contour when they are equal (one anchor).
    pub a: [usize; 2],
    /// The same in `b`.
    pub b: [usize; 2],
    /// The dynamic programme's objective over the interior pairs (anchors excluded): their summed
    /// χ², plus the arc-length regularisation of [`Method::Medial`].
    pub cost: f64,
}

/// A kept correspondence of a tangent point of a matched ending pair, snapped to samples.
#[derive(Clone, Debug, PartialEq)]
pub struct Anchor {
    /// Sample position in `a`.
    pub a: usize,
    /// Sample position in `b`.
    pub b: usize,
    /// The ending pair `(ending of a, ending of b)` it comes from.
    pub ending: [usize; 2],
    /// χ² between the two tangent-point descriptors.
    pub cost: f64,
}

/// The result of [`match_inputs`].
#[derive(Clone, Debug, PartialEq)]
pub struct Correspondence {
    /// The method that produced it.
    pub method: Method,
    /// `(i, j)`: sample `i` of `a` corresponds to sample `j` of `b`; increasing in `i`.
    pub pairs: Vec<[usize; 2]>,
    /// χ² between the shape contexts of the two samples of each pair.
    pub pair_costs: Vec<f64>,
    /// Sum of `pair_costs`.
    pub cost: f64,
    /// Row-major `a.endings.len() × b.endings.len()` χ² matrix of the ending descriptors
    /// ([`Method::Medial`] only; empty otherwise).
    pub ending_cost: Vec<f64>,
    /// Ending pairs chosen by the assignment with cost below `dummy_cost`, before the order check.
    pub ending_assignment: Vec<[usize; 2]>,
    /// Ending pairs of which at least one anchor survived the order check.
    pub ending_matches: Vec<[usize; 2]>,
    /// The kept, order-consistent anchors, in increasing order of `a`.
    pub anchors: Vec<Anchor>,
    /// Corresponding segments between consecutive anchors ([`Method::Medial`]; one whole-contour
    /// segment from the best start in the fallback; empty for the baselines).
    pub segments: Vec<Segment>,
    /// `true` when a medial method found no usable anchor and used the whole-contour fallback.
    pub fallback: bool,
    /// The rotation (radians, counter-clockwise in x, y) applied to `b` — after mirroring it when
    /// [`reflected`](Self::reflected) — to bring it into `a`'s frame; 0 with [`Pose::Fixed`].
    pub rotation: f64,
    /// The elastic energy ([`refine`]'s square-root-velocity distance at 256 points, near this
    /// correspondence) that ranked the pose candidates; `None` with [`Pose::Fixed`] or where
    /// it is undefined. Lower means the outlines agree better in this pose.
    pub energy: Option<f64>,
    /// Per pair, the partner's position on `b` as a continuous contour parameter (contour index
    /// `k + f` is `f` of the way from point `k` to `k + 1`). The sample's own index for every
    /// method but [`Method::Medial`] with [`MatchParams::refine`], which moves it to where the
    /// elastic refinement puts it ([`refine`]).
    pub positions_b: Vec<f64>,
    /// `true` when the mirror image of `b` matched (only with [`MatchParams::reflection`]). The
    /// pairs still index `b`'s own samples, but run backwards along `b`; [`Segment::b`] and
    /// [`Anchor::b`] index them too.
    pub reflected: bool,
}

/// Puts the samples of `a` and `b` in correspondence with `params.method` (see the module docs).
///
/// ```
/// use medialmark::descriptor::ShapeContextParams;
/// use medialmark::matching::{match_inputs, MatchInput, MatchParams};
///
/// // An ellipse, 200 contour points, counter-clockwise; the two ends of its major axis are the
/// // medial-axis endings, touching the contour at one point each.
/// let contour: Vec<[f64; 2]> = (0..200)
///     .map(|k| {
///         let t = std::f64::consts::TAU * k as f64 / 200.0;
///         [30.0 * t.cos(), 10.0 * t.sin()]
///     })
///     .collect();
/// let samples: Vec<usize> = (0..200).step_by(4).collect();
/// let endings = vec![[30.0 - 10.0 / 3.0, 0.0], [-30.0 + 10.0 / 3.0, 0.0]];
/// let tangents = vec![[0, 0], [100, 100]];
/// let sc = ShapeContextParams::default();
/// let a = MatchInput::new(contour.clone(), samples.clone(), endings.clone(), tangents.clone(), &sc)?;
/// let m = match_inputs(&a, &a, &MatchParams::default())?;
/// assert_eq!(m.pairs.len(), 50);
/// assert!(m.pairs.iter().all(|&[i, j]| i == j));
/// # Ok::<(), medialmark::Error>(())
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`] from [`MatchParams::validate`], or (`shape_context`) when the
/// inputs were not built with `params.shape_context`; [`Error::InvalidInput`] when an input is
/// inconsistent ([`MatchInput::validate`]); [`Error::Assignment`] should the assignment fail (not
/// expected: χ² costs are finite).
///
/// # Runtime
/// Medial: O(e_a·e_b·bins) for the endings, O(k² log k) for k anchors and O(Σ m·(n−m+1)·bins) over
/// the segments — near-linear in the sample count when the anchors are well spread; the fallback
/// is O(n_a·n_b·(bins + log(max(n_a, n_b)))). ShapeContext: O(n_a·n_b·bins + n³) (assignment).
/// ArcLength: O(n_a·n_b·bins).
pub fn match_inputs(
    a: &MatchInput,
    b: &MatchInput,
    params: &MatchParams,
) -> Result<Correspondence> {
    params.validate()?;
    a.validate()?;
    b.validate()?;
    if a.shape_context != params.shape_context || b.shape_context != params.shape_context {
        return Err(Error::param(
            "shape_context",
            "the inputs were built with other shape context parameters than the match parameters",
        ));
    }
    // With an estimated pose, `a`'s descriptors are taken in its own canonical frame (the
    // direction from its centroid to its first contour point, the canonical start, along +x),
    // so that rotating `a` does not move its histograms' bin boundaries either: the result is
    // then invariant to the rotation of both inputs, not only to their relative rotation.
    let (frame, af) = match params.pose {
        Pose::Auto | Pose::Near(_) => {
            let phi = pose::canonical_angle(&a.contour);
            let canonical = match a.canonical.get() {
                Some(c) => c,
                None => {
                    let c = Box::new(pose::transformed(a, -phi, false)?.0);
                    a.canonical.get_or_init(|| c)
                }
            };
            (phi, canonical.as_ref())
        }
        Pose::Fixed => (0.0, a),
    };
    let poses: Vec<(f64, bool)> = match params.pose {
        Pose::Fixed if params.reflection => vec![(0.0, false), (0.0, true)],
        Pose::Fixed => vec![(0.0, false)],
        Pose::Near(r) => vec![(r - frame, false)],
        Pose::Auto => pose::candidates(a, b, params.reflection, params.pose_candidates)
            .into_iter()
            .map(|c| (c.rotation - frame, c.reflected))
            .collect(),
    };
    let mut m = if poses == [(0.0, false)] {
        match_in_frame(a, b, params)?
    } else {
        best_pose(af, b, params, &poses)?
    };
    if params.method == Method::Medial && params.refine && !m.fallback {
        let n = b.contour.len();
        let refined = if m.rotation == 0.0 && !m.reflected {
            refine::refine(af, b, &m)
        } else {
            let (bt, map) = pose::transformed(b, m.rotation, m.reflected)?;
            let mut inverse = vec![0; map.len()];
            for (new, &old) in map.iter().enumerate() {
                inverse[old] = new;
            }
            let mut local = m.clone();
            local.pairs.iter_mut().for_each(|p| p[1] = inverse[p[1]]);
            refine::refine(af, &bt, &local).map(|v| {
                if m.reflected {
                    v.into_iter()
                        .map(|t| (n as f64 - t).rem_euclid(n as f64))
                        .collect()
                } else {
                    v
                }
            })
        };
        if let Some(v) = refined {
            m.positions_b = v;
        }
    }
    // Report the rotation between the inputs as given.
    m.rotation += frame;
    Ok(m)
}

/// The best of the candidate poses (see [`pose`]), with its refinement.
fn best_pose(
    a: &MatchInput,
    b: &MatchInput,
    params: &MatchParams,
    poses: &[(f64, bool)],
) -> Result<Correspondence> {
    // Candidates are compared by their elastic energy ([`refine::energy`]), the mean χ² per
    // pair breaking ties and standing in where the energy is undefined (see [`pose`]).
    let mut best: Option<((f64, f64), Correspondence)> = None;
    let consider = |(m, e): (Correspondence, Option<f64>),
                    best: &mut Option<((f64, f64), Correspondence)>| {
        let mean = m.cost / m.pairs.len().max(1) as f64;
        let key = (e.unwrap_or(f64::INFINITY), mean);
        let better = best
            .as_ref()
            .is_none_or(|(k, _)| key.0 < k.0 || (key.0 == k.0 && key.1 < k.1));
        if better {
            *best = Some((key, m));
        }
    };
    // Screening on a sparser `b`: when it offers several times as many candidates as `a` has
    // samples (the dense candidates of [`Method::Medial`]), the pose is chosen on every k-th of
    // them, and only the winner is matched on all.
    let k = b.samples.len() / a.samples.len().max(1);
    let sparse;
    let screen = if k >= 2 && params.method == Method::Medial {
        let samples: Vec<usize> = b.samples.iter().step_by(k).copied().collect();
        sparse = MatchInput::build(
            b.contour.clone(),
            samples,
            b.endings.clone(),
            b.tangents.clone(),
            &b.shape_context,
            Some(b.scale),
        )?;
        &sparse
    } else {
        b
    };
    for &(rotation, reflected) in poses {
        consider(posed(a, screen, params, rotation, reflected)?, &mut best);
    }
    if matches!(params.pose, Pose::Auto | Pose::Near(_)) && params.pose_candidates > 1 {
        if let Some((_, m)) = &best {
            // Refinement: the rotation that superimposes the chosen pairs.
            let (rotation, reflected) = (m.rotation, m.reflected);
            let (bt, map) = pose::transformed(screen, rotation, reflected)?;
            let mut inverse = vec![0; map.len()];
            for (new, &old) in map.iter().enumerate() {
                inverse[old] = new;
            }
            let pa: Vec<Point> = m
                .pairs
                .iter()
                .map(|&[i, _]| a.contour[a.samples[i]])
                .collect();
            let pb: Vec<Point> = m
                .pairs
                .iter()
                .map(|&[_, j]| bt.contour[bt.samples[inverse[j]]])
                .collect();
            if let Some(delta) = pose::procrustes_rotation(&pa, &pb) {
                if delta.abs() > REFINE_MIN_ANGLE {
                    consider(
                        posed(a, screen, params, rotation + delta, reflected)?,
                        &mut best,
                    );
                }
            }
        }
    }
    let (rotation, reflected) = best
        .as_ref()
        .map(|(_, m)| (m.rotation, m.reflected))
        .ok_or_else(|| Error::Degenerate("no pose candidate could be matched".to_string()))?;
    if !std::ptr::eq(screen, b) {
        let (mut m, e) = posed(a, b, params, rotation, reflected)?;
        m.energy = e;
        return Ok(m);
    }
    best.map(|((e, _), mut m)| {
        m.energy = e.is_finite().then_some(e);
        m
    })
    .ok_or_else(|| Error::Degenerate("no pose candidate could be matched".to_string()))
}

/// Grid points of the elastic energy that ranks pose candidates.
const POSE_ENERGY_POINTS: usize = 256;

/// Matches two [`Shape`](crate::Shape)s with `params`: the samples a method puts in
/// correspondence are chosen, the inputs built and [`match_inputs`] run. Returns the two inputs
/// (their samples index the pairs) and the correspondence.
///
/// - Medial methods: `a` offers its γ-samples (`gamma`). [`Method::XieHeng`] matches them with
///   `b`'s γ-samples, as the paper does; [`Method::Medial`] offers on `b` `density ×` as many
///   evenly spaced candidate points (at most the dense contour), so that a sample's partner may
///   lie between `b`'s γ-samples (`density = 1`: `b`'s γ-samples).
/// - Baselines: `samples` evenly spaced samples on both (default: as many as `a` has γ-samples).
///
/// # Errors
/// [`Error::InvalidParameter`] (`samples`) for a sample count below 3 or above the dense contour,
/// (`density`) for 0; the errors of [`Shape::gamma_samples`](crate::Shape::gamma_samples),
/// [`MatchInput::new`] and [`match_inputs`].
pub fn match_shapes(
    a: &crate::Shape,
    b: &crate::Shape,
    gamma: f64,
    samples: Option<usize>,
    density: usize,
    params: &MatchParams,
) -> Result<(MatchInput, MatchInput, Correspondence)> {
    params.validate()?;
    if density == 0 {
        return Err(Error::param("density", "must be at least 1"));
    }
    let most = a.contour().len().min(b.contour().len());
    if let Some(n) = samples {
        if !(3..=most).contains(&n) {
            return Err(Error::param(
                "samples",
                format!(
                    "need at least 3 samples and at most {most} (the dense contour points), got {n}"
                ),
            ));
        }
    }
    // A given sample count replaces the γ-samples of the medial methods too (evenly spaced).
    let own = |s: &crate::Shape| match samples {
        Some(n) => s.even_samples(n),
        None => s.gamma_samples(gamma),
    };
    let (sa, sb) = match params.method {
        Method::XieHeng => (own(a)?, own(b)?),
        Method::Medial => {
            let sa = own(a)?;
            let sb = if density > 1 {
                b.even_samples((density * sa.len()).min(b.contour().len()))?
            } else {
                own(b)?
            };
            (sa, sb)
        }
        Method::ShapeContext | Method::ArcLength => {
            let n = match samples {
                Some(n) => n,
                None => a.gamma_samples(gamma)?.len().clamp(3, most),
            };
            (a.even_samples(n)?, b.even_samples(n)?)
        }
    };
    let ia = a.match_input(sa, &params.shape_context)?;
    let ib = b.match_input(sb, &params.shape_context)?;
    let m = match_inputs(&ia, &ib, params)?;
    Ok((ia, ib, m))
}

/// Refinement rotations smaller than this (radians, 1°) are not re-matched.
const REFINE_MIN_ANGLE: f64 = std::f64::consts::PI / 180.0;

/// The match of `a` with `b` mirrored (if `reflected`) and rotated by `rotation`, with the pairs,
/// anchors and segments expressed in `b`'s own sample positions.
fn posed(
    a: &MatchInput,
    b: &MatchInput,
    params: &MatchParams,
    rotation: f64,
    reflected: bool,
) -> Result<(Correspondence, Option<f64>)> {
    let (bt, map) = pose::transformed(b, rotation, reflected)?;
    let mut m = match_in_frame(a, &bt, params)?;
    // One candidate has nothing to be ranked against (see MatchParams::pose_candidates).
    let energy = if params.pose_candidates > 1 {
        refine::energy(a, &bt, &m, POSE_ENERGY_POINTS)
    } else {
        None
    };
    m.rotation = rotation;
    m.reflected = reflected;
    if reflected {
        for p in &mut m.pairs {
            p[1] = map[p[1]];
        }
        m.positions_b = m.pairs.iter().map(|&[_, j]| b.samples[j] as f64).collect();
        for x in &mut m.anchors {
            x.b = map[x.b];
        }
        for g in &mut m.segments {
            g.b = [map[g.b[0]], map[g.b[1]]];
        }
    }
    Ok((m, energy))
}

/// [`match_inputs`] for two inputs already in a common frame.
fn match_in_frame(a: &MatchInput, b: &MatchInput, params: &MatchParams) -> Result<Correspondence> {
    let mut out = Correspondence {
        method: params.method,
        pairs: Vec::new(),
        pair_costs: Vec::new(),
        cost: 0.0,
        ending_cost: Vec::new(),
        ending_assignment: Vec::new(),
        ending_matches: Vec::new(),
        anchors: Vec::new(),
        segments: Vec::new(),
        fallback: false,
        rotation: 0.0,
        energy: None,
        positions_b: Vec::new(),
        reflected: false,
    };
    match params.method {
        Method::Medial | Method::XieHeng => medial(a, b, params, &mut out)?,
        Method::ShapeContext => {
            let (na, nb) = (a.samples.len(), b.samples.len());
            let m = chi2_matrix(&a.descriptors, &b.descriptors);
            out.pairs = lapjv(&m, na, nb)?.pairs();
        }
        Method::ArcLength => arc_length(a, b, &mut out),
    }
    out.pairs.sort_unstable();
    out.pair_costs = out
        .pairs
        .iter()
        .map(|&[i, j]| chi2(a.descriptors.row(i), b.descriptors.row(j)))
        .collect();
    out.cost = out.pair_costs.iter().sum();
    out.positions_b = out
        .pairs
        .iter()
        .map(|&[_, j]| b.samples[j] as f64)
        .collect();
    Ok(out)
}

/// Full χ² matrix between the descriptors of the shape with fewer samples (rows) and the other;
/// returns `(matrix, a_is_short)`.
fn short_long_matrix(a: &MatchInput, b: &MatchInput) -> (Vec<f64>, bool) {
    if a.samples.len() <= b.samples.len() {
        (chi2_matrix(&a.descriptors, &b.descriptors), true)
    } else {
        (chi2_matrix(&b.descriptors, &a.descriptors), false)
    }
}

fn arc_length(a: &MatchInput, b: &MatchInput, out: &mut Correspondence) {
    let (m, a_short) = short_long_matrix(a, b);
    let (ns, nl) = if a_short {
        (a.samples.len(), b.samples.len())
    } else {
        (b.samples.len(), a.samples.len())
    };
    let base: Vec<usize> = (0..ns).map(|i| i * nl / ns).collect();
    let mut best = (f64::INFINITY, 0);
    for s in 0..nl {
        let c: f64 = (0..ns).map(|i| m[i * nl + (base[i] + s) % nl]).sum();
        if c < best.0 {
            best = (c, s);
        }
    }
    out.pairs = (0..ns)
        .map(|i| {
            let j = (base[i] + best.1) % nl;
            if a_short {
                [i, j]
            } else {
                [j, i]
            }
        })
        .collect();
}

/// Nearest sample position to contour index `t` along the closed contour (earlier on a tie).
fn snap(input: &MatchInput, t: usize) -> usize {
    let s = &input.samples;
    let n = input.contour.len();
    let k = s.len();
    let pos = s.partition_point(|&x| x < t);
    let after = pos % k;
    let before = (pos + k - 1) % k;
    let d = |x: usize| {
        let g = s[x].abs_diff(t);
        g.min(n - g)
    };
    if d(after) < d(before) {
        after
    } else {
        before
    }
}

fn medial(
    a: &MatchInput,
    b: &MatchInput,
    params: &MatchParams,
    out: &mut Correspondence,
) -> Result<()> {
    let (ea, eb) = (a.endings.len(), b.endings.len());
    out.ending_cost = chi2_matrix(&a.ending_descriptors, &b.ending_descriptors);
    let paper = params.method == Method::XieHeng;
    if ea > 0 && eb > 0 && !paper {
        let order_a = endings::cyclic_order(&a.tangents, a.contour.len());
        let order_b = endings::cyclic_order(&b.tangents, b.contour.len());
        out.ending_assignment =
            endings::align_cyclic(&out.ending_cost, &order_a, &order_b, eb, params.dummy_cost);
    } else if ea > 0 && eb > 0 {
        let clamped: Vec<f64> = out
            .ending_cost
            .iter()
            .map(|&c| c.min(params.dummy_cost))
            .collect();
        out.ending_assignment = lapjv(&clamped, ea, eb)?
            .pairs()
            .into_iter()
            .filter(|&[i, j]| out.ending_cost[i * eb + j] < params.dummy_cost)
            .collect();
    }

    // Anchors from the tangent points.
    let mut anchors: Vec<Anchor> = Vec::with_capacity(2 * out.ending_assignment.len());
    for &[i, j] in &out.ending_assignment {
        let d = |x: usize, y: usize| {
            chi2(
                a.tangent_descriptors.row(2 * i + x),
                b.tangent_descriptors.row(2 * j + y),
            )
        };
        let map = [(0, 0), (1, 1)];
        for (x, y) in map {
            anchors.push(Anchor {
                a: snap(a, a.tangents[i][x]),
                b: snap(b, b.tangents[j][y]),
                ending: [i, j],
                cost: d(x, y),
            });
        }
    }
    anchors.sort_by(|p, q| {
        (p.a, p.b)
            .cmp(&(q.a, q.b))
            .then(p.cost.total_cmp(&q.cost))
            .then(p.ending.cmp(&q.ending))
    });
    anchors.dedup_by(|q, p| p.a == q.a && p.b == q.b);

    let (na, nb) = (a.samples.len(), b.samples.len());
    let keys: Vec<(usize, usize, f64)> = anchors.iter().map(|x| (x.a, x.b, x.cost)).collect();
    let kept = cyclic_consistent_subset(&keys, na, nb);
    out.anchors = kept.iter().map(|&k| anchors[k].clone()).collect();
    let mut em: Vec<[usize; 2]> = out.anchors.iter().map(|x| x.ending).collect();
    em.sort_unstable();
    em.dedup();
    out.ending_matches = em;

    if out.anchors.is_empty() {
        out.fallback = true;
        fallback(a, b, out);
        return Ok(());
    }

    let k = out.anchors.len();
    let mut dp = DpBuffers::default();
    let mut pairs: Vec<[usize; 2]> = Vec::with_capacity(na.min(nb));
    for s in 0..k {
        let (p, q) = (&out.anchors[s], &out.anchors[(s + 1) % k]);
        pairs.push([p.a, p.b]);
        let gap = |x: usize, y: usize, n: usize| if k == 1 { n } else { (y + n - x) % n };
        let ia = gap(p.a, q.a, na).saturating_sub(1); // interior sample counts
        let ib = gap(p.b, q.b, nb).saturating_sub(1);
        let (a0, b0) = (p.a + 1, p.b + 1);
        // Arc-length regularisation: relative position along the segment, in perimeter units.
        let (nca, ncb) = (a.contour.len(), b.contour.len());
        let span = |c: usize, d: usize, n: usize| if k == 1 { n } else { (d + n - c) % n };
        let (sa, sb) = (a.samples[p.a], b.samples[p.b]);
        let la = span(sa, a.samples[q.a], nca).max(1) as f64;
        let lb = span(sb, b.samples[q.b], ncb).max(1) as f64;
        let scale = 0.5 * (la / nca as f64 + lb / ncb as f64);
        let fa: Vec<f64> = (0..ia)
            .map(|i| ((a.samples[(a0 + i) % na] + nca - sa) % nca) as f64 / la)
            .collect();
        let fb: Vec<f64> = (0..ib)
            .map(|j| ((b.samples[(b0 + j) % nb] + ncb - sb) % ncb) as f64 / lb)
            .collect();
        let lambda = if paper { 0.0 } else { params.regularization };
        let pair_cost = |i: usize, j: usize| {
            let c = chi2(
                a.descriptors.row((a0 + i) % na),
                b.descriptors.row((b0 + j) % nb),
            );
            if lambda > 0.0 {
                let d = (fa[i] - fb[j]) * scale;
                c + lambda * d * d
            } else {
                c
            }
        };
        let cost = if ia <= ib {
            let (c, chosen) = consecutive_assignment(ia, ib, pair_cost, &mut dp);
            pairs.extend(
                chosen
                    .iter()
                    .enumerate()
                    .map(|(i, &j)| [(a0 + i) % na, (b0 + j) % nb]),
            );
            c
        } else {
            let (c, chosen) = consecutive_assignment(ib, ia, |j, i| pair_cost(i, j), &mut dp);
            pairs.extend(
                chosen
                    .iter()
                    .enumerate()
                    .map(|(j, &i)| [(a0 + i) % na, (b0 + j) % nb]),
            );
            c
        };
        out.segments.push(Segment {
            a: [p.a, q.a],
            b: [p.b, q.b],
            cost,
        });
    }
    out.pairs = pairs;
    Ok(())
}

/// Whole-contour order-preserving matching for every cyclic start (see the module docs).
fn fallback(a: &MatchInput, b: &MatchInput, out: &mut Correspondence) {
    let (m, a_short) = short_long_matrix(a, b);
    let (ns, nl) = if a_short {
        (a.samples.len(), b.samples.len())
    } else {
        (b.samples.len(), a.samples.len())
    };
    let Some((s, c, chosen)) = cyclic_assignment(&m, ns, nl) else {
        return;
    };
    let mut pairs = vec![[0, s]];
    pairs.extend(
        chosen
            .iter()
            .enumerate()
            .map(|(i, &j)| [i + 1, (s + 1 + j) % nl]),
    );
    if !a_short {
        pairs.iter_mut().for_each(|p| p.swap(0, 1));
    }
    let (pa, pb) = (pairs[0][0], pairs[0][1]);
    out.segments.push(Segment {
        a: [pa, pa],
        b: [pb, pb],
        cost: c,
    });
    out.pairs = pairs;
}

/// The best cyclic consecutive assignment of the `ns` short-side samples to the `nl >= ns`
/// long-side ones, `m` the row-major ns × nl cost matrix: short 0 goes to some long `s`, shorts
/// `1..ns` to strictly increasing positions after it, at most one turn around the long side.
/// Returns `(s, cost of shorts 1.., their positions j as offsets after s + 1)` for the first `s`
/// of least total cost — what running [`consecutive_assignment`] from every start gives.
///
/// Divide and conquer over the starts (Maes, "On a cyclic string-to-string correction problem",
/// IPL 1990): the optimal paths of two starts s1 < s2 do not cross (two crossing monotone paths
/// share a cell and can swap tails), and the tie rule (leftmost path) picks such non-crossing
/// ones. So the path of a start between s1 and s2 lies between theirs, and the programme of each
/// start runs only on that strip. O(ns · nl · log nl) instead of O(ns · nl · (nl − ns + 1)).
/// With floating-point costs a near-tie within rounding can, in principle, let two optimal
/// paths cross; the result is then still a valid assignment whose cost is optimal up to that
/// rounding.
fn cyclic_assignment(m: &[f64], ns: usize, nl: usize) -> Option<(usize, f64, Vec<usize>)> {
    if ns == 0 || ns > nl {
        return None;
    }
    // Paths in unrolled long coordinates: path[s][i - 1] = position of short i (i >= 1), in
    // (s, s + nl).
    let mut paths: Vec<Option<Vec<usize>>> = vec![None; nl + 1];
    let mut totals = vec![f64::INFINITY; nl];
    let mut costs = vec![0.0; nl];
    let mut dp = BoundedDp::default();
    let free = vec![(0, usize::MAX); ns.saturating_sub(1)];
    let (c0, p0) = dp.solve(m, ns, nl, 0, &free);
    totals[0] = m[0] + c0;
    costs[0] = c0;
    paths[nl] = Some(p0.iter().map(|&p| p + nl).collect());
    paths[0] = Some(p0);
    // Explicit stack of (lo, hi) start intervals whose ends are solved.
    let mut stack = vec![(0usize, nl)];
    let mut bounds = Vec::with_capacity(ns);
    while let Some((lo, hi)) = stack.pop() {
        if hi - lo < 2 {
            continue;
        }
        let mid = lo + (hi - lo) / 2;
        bounds.clear();
        if let (Some(pl), Some(ph)) = (&paths[lo], &paths[hi]) {
            bounds.extend(pl.iter().zip(ph).map(|(&l, &h)| (l, h)));
        }
        let (c, p) = dp.solve(m, ns, nl, mid, &bounds);
        totals[mid] = m[mid] + c;
        costs[mid] = c;
        paths[mid] = Some(p);
        stack.push((mid, hi));
        stack.push((lo, mid));
    }
    let mut best = 0;
    for s in 1..nl {
        if totals[s] < totals[best] {
            best = s;
        }
    }
    let path = paths[best].take()?;
    let chosen = path.iter().map(|&p| p - (best + 1)).collect();
    Some((best, costs[best], chosen))
}

/// Buffers of [`BoundedDp::solve`].
#[derive(Default)]
struct BoundedDp {
    /// Per short i (1-based row i - 1): first feasible position and offset into `d`/`take`.
    rows: Vec<(usize, usize, usize)>,
    d: Vec<f64>,
    take: Vec<bool>,
}

impl BoundedDp {
    /// The consecutive assignment of shorts `1..ns` for start `s` (short 0 at long `s`), each
    /// short `i` restricted to unrolled positions `bounds[i - 1]` (inclusive) as well as to
    /// `(s, s + nl)`. Same recurrence and tie rule as [`consecutive_assignment`] (ties skip, so
    /// matches go to earlier positions). Returns the cost and the positions.
    fn solve(
        &mut self,
        m: &[f64],
        ns: usize,
        nl: usize,
        s: usize,
        bounds: &[(usize, usize)],
    ) -> (f64, Vec<usize>) {
        let k = ns - 1; // shorts to place
        if k == 0 {
            return (0.0, Vec::new());
        }
        self.rows.clear();
        let mut size = 0;
        let mut prev_lo = s;
        for i in 1..=k {
            let (bl, bh) = bounds.get(i - 1).copied().unwrap_or((0, usize::MAX));
            let lo = (s + i).max(bl).max(prev_lo + 1);
            let hi = (s + nl - ns + i).min(bh);
            let hi = hi.max(lo); // bounds from valid paths never cross; guard anyway
            self.rows.push((lo, hi, size));
            size += hi - lo + 1;
            prev_lo = lo;
        }
        self.d.clear();
        self.d.resize(size, f64::INFINITY);
        self.take.clear();
        self.take.resize(size, false);
        let cost = |i: usize, p: usize| m[i * nl + p % nl];
        for r in 0..k {
            let (lo, hi, off) = self.rows[r];
            let i = r + 1;
            for p in lo..=hi {
                // Best for shorts 1..i-1 with the last at or before p - 1.
                let before = if r == 0 {
                    if p > s {
                        0.0
                    } else {
                        f64::INFINITY
                    }
                } else {
                    let (plo, phi, poff) = self.rows[r - 1];
                    if p == 0 || p - 1 < plo {
                        f64::INFINITY
                    } else {
                        self.d[poff + (p - 1).min(phi) - plo]
                    }
                };
                let matched = before + cost(i, p);
                let skip = if p > lo {
                    self.d[off + p - 1 - lo]
                } else {
                    f64::INFINITY
                };
                if skip <= matched {
                    self.d[off + p - lo] = skip;
                } else {
                    self.d[off + p - lo] = matched;
                    self.take[off + p - lo] = true;
                }
            }
        }
        let (lo, hi, off) = self.rows[k - 1];
        let total = self.d[off + hi - lo];
        let mut path = vec![0; k];
        let (mut r, mut p) = (k - 1, hi);
        loop {
            let (lo, hi, off) = self.rows[r];
            let p_here = p.min(hi);
            if p_here < lo {
                break; // infeasible strip (not reached with valid bounds)
            }
            if self.take[off + p_here - lo] {
                path[r] = p_here;
                if r == 0 {
                    break;
                }
                r -= 1;
                p = p_here - 1;
            } else {
                p = p_here - 1;
            }
        }
        (total, path)
    }
}

#[derive(Default)]
struct DpBuffers {
    d: Vec<f64>,
    take: Vec<bool>,
}

/// Consecutive assignment: each of `m` short-side elements gets a distinct long-side index among
/// `0..n` (m <= n), strictly increasing, minimising `Σ cost(i, j_i)`. Returns the total and the
/// chosen `j_i`. Ties prefer skipping later long-side elements (matches go to earlier ones).
///
/// O(m·(n−m+1)) time: `D[i][j]` (best for the first i short and first j long elements) is only
/// feasible for `i <= j <= n − m + i`, stored as a band of width `n − m + 1`.
fn consecutive_assignment(
    m: usize,
    n: usize,
    mut cost: impl FnMut(usize, usize) -> f64,
    buf: &mut DpBuffers,
) -> (f64, Vec<usize>) {
    if m == 0 || m > n {
        return (0.0, Vec::new());
    }
    let w = n - m + 1;
    buf.d.clear();
    buf.d.resize((m + 1) * w, 0.0);
    buf.take.clear();
    buf.take.resize((m + 1) * w, false);
    let (d, take) = (&mut buf.d, &mut buf.take);
    for i in 1..=m {
        for t in 0..w {
            let matched = d[(i - 1) * w + t] + cost(i - 1, i - 1 + t);
            let skip = if t > 0 {
                d[i * w + t - 1]
            } else {
                f64::INFINITY
            };
            if skip <= matched {
                d[i * w + t] = skip;
            } else {
                d[i * w + t] = matched;
                take[i * w + t] = true;
            }
        }
    }
    let total = d[m * w + w - 1];
    let mut chosen = vec![0; m];
    let (mut i, mut t) = (m, w - 1);
    while i > 0 {
        if take[i * w + t] {
            chosen[i - 1] = i - 1 + t;
            i -= 1;
        } else {
            t -= 1;
        }
    }
    (total, chosen)
}

/// Indices (increasing in `.0`) of the largest subset of `anchors = (pos in a, pos in b, cost)`
/// whose order along a is a cyclic rotation of its order along b, strictly in both; among the
/// largest, the one of minimum summed cost (the first rotation found on exact ties). Pairs must
/// be distinct; positions must be `< na`, `< nb`.
fn cyclic_consistent_subset(anchors: &[(usize, usize, f64)], na: usize, nb: usize) -> Vec<usize> {
    #[derive(Clone, Copy)]
    struct Key {
        count: usize,
        cost: f64,
        idx: usize,
    }
    fn better(x: &Key, y: &Key) -> bool {
        x.count > y.count || (x.count == y.count && x.cost < y.cost)
    }
    let k = anchors.len();
    if k == 0 {
        return Vec::new();
    }
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by_key(|&i| (anchors[i].0, anchors[i].1));
    let mut best: Option<(Key, Vec<usize>)> = None;
    let mut fen: Vec<Option<Key>> = vec![None; nb + 1];
    let mut pred = vec![usize::MAX; k];
    let mut seq: Vec<(usize, usize, usize)> = Vec::with_capacity(k);
    for s in 0..k {
        let (pa0, pb0, _) = anchors[order[s]];
        seq.clear();
        seq.extend(order.iter().map(|&i| {
            let (pa, pb, _) = anchors[i];
            ((pa + na - pa0) % na, (pb + nb - pb0) % nb, i)
        }));
        // Along a; equal positions of a with decreasing b so that at most one of them is taken.
        seq.sort_by(|x, y| x.0.cmp(&y.0).then(y.1.cmp(&x.1)));
        fen.iter_mut().for_each(|f| *f = None);
        let mut rot_best: Option<Key> = None;
        for &(_, pb, i) in &seq {
            // Best chain ending at b-position < pb: Fenwick prefix maximum over 1..=pb.
            let mut prev: Option<Key> = None;
            let mut x = pb;
            while x > 0 {
                if let Some(c) = fen[x] {
                    if prev.as_ref().is_none_or(|p| better(&c, p)) {
                        prev = Some(c);
                    }
                }
                x &= x - 1;
            }
            let key = match prev {
                Some(p) => {
                    pred[i] = p.idx;
                    Key {
                        count: p.count + 1,
                        cost: p.cost + anchors[i].2,
                        idx: i,
                    }
                }
                None => {
                    pred[i] = usize::MAX;
                    Key {
                        count: 1,
                        cost: anchors[i].2,
                        idx: i,
                    }
                }
            };
            let mut x = pb + 1;
            while x <= nb {
                if fen[x].as_ref().is_none_or(|f| better(&key, f)) {
                    fen[x] = Some(key);
                }
                x += x & x.wrapping_neg();
            }
            if rot_best.as_ref().is_none_or(|r| better(&key, r)) {
                rot_best = Some(key);
            }
        }
        if let Some(r) = rot_best {
            if best.as_ref().is_none_or(|(b, _)| better(&r, b)) {
                let mut chain = Vec::with_capacity(r.count);
                let mut i = r.idx;
                while i != usize::MAX {
                    chain.push(i);
                    i = pred[i];
                }
                chain.sort_by_key(|&i| (anchors[i].0, anchors[i].1));
                best = Some((r, chain));
            }
        }
    }
    best.map(|(_, c)| c).unwrap_or_default()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        fn unit(&mut self) -> f64 {
            (self.next() >> 11) as f64 / (1u64 << 53) as f64
        }
        fn below(&mut self, n: usize) -> usize {
            (self.next() % n as u64) as usize
        }
    }

    /// The cyclic programme by brute force over the starts (the implementation before the
    /// divide and conquer): the oracle of `cyclic_assignment`.
    fn cyclic_by_every_start(m: &[f64], ns: usize, nl: usize) -> (usize, f64, Vec<usize>) {
        let mut dp = DpBuffers::default();
        let mut best: Option<(f64, usize, f64, Vec<usize>)> = None;
        for s in 0..nl {
            let (c, chosen) = consecutive_assignment(
                ns - 1,
                nl - 1,
                |i, j| m[(i + 1) * nl + (s + 1 + j) % nl],
                &mut dp,
            );
            let total = m[s] + c;
            if best.as_ref().is_none_or(|b| total < b.0) {
                best = Some((total, s, c, chosen));
            }
        }
        let (_, s, c, chosen) = best.unwrap();
        (s, c, chosen)
    }

    #[test]
    fn cyclic_divide_and_conquer_equals_every_start() {
        let mut rng = Rng(11);
        let mut cases = 0;
        for nl in 1usize..=40 {
            for ns in [1, 2, 3, nl / 3, nl / 2, nl.saturating_sub(1), nl] {
                if ns == 0 || ns > nl {
                    continue;
                }
                for trial in 0..6 {
                    let m: Vec<f64> = (0..ns * nl)
                        .map(|_| {
                            if trial % 2 == 0 {
                                rng.unit()
                            } else {
                                rng.below(4) as f64 // many exact ties
                            }
                        })
                        .collect();
                    let want = cyclic_by_every_start(&m, ns, nl);
                    let got = cyclic_assignment(&m, ns, nl).unwrap();
                    assert_eq!(got.0, want.0, "start, ns {ns} nl {nl} trial {trial}");
                    assert_eq!(got.2, want.2, "path, ns {ns} nl {nl} trial {trial}");
                    assert_eq!(got.1.to_bits(), want.1.to_bits());
                    cases += 1;
                }
            }
        }
        assert!(cases > 1000);
        // Larger, chi-squared-like costs with structure (a smooth valley plus noise).
        for (ns, nl) in [(87, 672), (200, 230), (150, 150)] {
            let m: Vec<f64> = (0..ns * nl)
                .map(|k| {
                    let (i, j) = (k / nl, k % nl);
                    let d = (i as f64 / ns as f64 - j as f64 / nl as f64 + 0.3).rem_euclid(1.0);
                    (d - 0.5).abs() + 0.2 * rng.unit()
                })
                .collect();
            let want = cyclic_by_every_start(&m, ns, nl);
            let got = cyclic_assignment(&m, ns, nl).unwrap();
            assert_eq!((got.0, &got.2), (want.0, &want.2), "ns {ns} nl {nl}");
        }
    }

    #[test]
    fn dp_matches_exhaustive_enumeration() {
        fn combos(
            n: usize,
            m: usize,
            start: usize,
            cur: &mut Vec<usize>,
            out: &mut Vec<Vec<usize>>,
        ) {
            if cur.len() == m {
                out.push(cur.clone());
                return;
            }
            for j in start..n {
                cur.push(j);
                combos(n, m, j + 1, cur, out);
                cur.pop();
            }
        }
        let mut rng = Rng(3);
        let mut buf = DpBuffers::default();
        for n in 0..=8 {
            for m in 0..=n {
                for trial in 0..5 {
                    let c: Vec<f64> = (0..m * n)
                        .map(|_| {
                            if trial % 2 == 0 {
                                rng.unit()
                            } else {
                                rng.below(3) as f64
                            }
                        })
                        .collect();
                    let (total, chosen) =
                        consecutive_assignment(m, n, |i, j| c[i * n + j], &mut buf);
                    let mut all = Vec::new();
                    combos(n, m, 0, &mut Vec::new(), &mut all);
                    let best = all
                        .iter()
                        .map(|s| {
                            s.iter()
                                .enumerate()
                                .map(|(i, &j)| c[i * n + j])
                                .sum::<f64>()
                        })
                        .fold(f64::INFINITY, f64::min);
                    let best = if m == 0 { 0.0 } else { best };
                    assert!(
                        (total - best).abs() < 1e-12,
                        "m={m} n={n}: {total} vs {best}"
                    );
                    assert_eq!(chosen.len(), m);
                    assert!(chosen.windows(2).all(|w| w[0] < w[1]));
                    assert!(chosen.iter().all(|&j| j < n));
                    let s: f64 = chosen.iter().enumerate().map(|(i, &j)| c[i * n + j]).sum();
                    assert!((s - total).abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn cyclic_subset_matches_brute_force() {
        let mut rng = Rng(17);
        for trial in 0..300 {
            let (na, nb) = (5 + rng.below(6), 5 + rng.below(6));
            let k = 1 + rng.below(7);
            let mut anchors: Vec<(usize, usize, f64)> = Vec::new();
            while anchors.len() < k {
                let p = (rng.below(na), rng.below(nb), rng.unit());
                if !anchors.iter().any(|q| q.0 == p.0 && q.1 == p.1) {
                    anchors.push(p);
                }
            }
            let consistent = |set: &[usize]| -> bool {
                let mut s: Vec<usize> = set.to_vec();
                s.sort_by_key(|&i| anchors[i].0);
                if s.windows(2).any(|w| anchors[w[0]].0 == anchors[w[1]].0) {
                    return false;
                }
                if s.len() <= 1 {
                    return true;
                }
                // b positions must be a rotation of a strictly increasing sequence: at most one
                // descent, cyclically.
                let descents = (0..s.len())
                    .filter(|&t| anchors[s[(t + 1) % s.len()]].1 <= anchors[s[t]].1)
                    .count();
                descents <= 1
            };
            let mut best = (0usize, f64::INFINITY);
            for mask in 1u32..(1 << k) {
                let set: Vec<usize> = (0..k).filter(|&i| mask >> i & 1 == 1).collect();
                if consistent(&set) {
                    let c: f64 = set.iter().map(|&i| anchors[i].2).sum();
                    if set.len() > best.0 || (set.len() == best.0 && c < best.1) {
                        best = (set.len(), c);
                    }
                }
            }
            let got = cyclic_consistent_subset(&anchors, na, nb);
            assert!(
                consistent(&got),
                "trial {trial}: inconsistent {got:?} of {anchors:?}"
            );
            let c: f64 = got.iter().map(|&i| anchors[i].2).sum();
            assert_eq!(got.len(), best.0, "trial {trial}: {anchors:?}");
            assert!((c - best.1).abs() < 1e-12, "trial {trial}");
        }
    }

    // ---- synthetic shapes built here (no dependency on other modules) ----

    /// A closed curve r(θ) = 1 + amps[0]·cos(lobes·θ) + amps[1]·cos(θ − 1) (the second term makes
    /// the lobes distinguishable), resampled to `n` points at uniform arc length, counter-clockwise
    /// in (x, y) (positive signed area), starting at θ = 0.
    fn star(n: usize, lobes: f64, amps: [f64; 2], scale: f64, center: Point) -> Vec<Point> {
        let m = 8 * n;
        let dense: Vec<Point> = (0..m)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / m as f64;
                let r = 1.0 + amps[0] * (lobes * t).cos() + amps[1] * (t - 1.0).cos();
                [
                    center[0] + scale * r * t.cos(),
                    center[1] + scale * r * t.sin(),
                ]
            })
            .collect();
        resample(&dense, n)
    }

    fn resample(p: &[Point], n: usize) -> Vec<Point> {
        let m = p.len();
        let mut s = vec![0.0; m + 1];
        for i in 0..m {
            s[i + 1] = s[i] + crate::geometry::dist(p[i], p[(i + 1) % m]);
        }
        let total = s[m];
        let mut out = Vec::with_capacity(n);
        let mut seg = 0;
        for k in 0..n {
            let target = total * k as f64 / n as f64;
            while s[seg + 1] < target {
                seg += 1;
            }
            let f = (target - s[seg]) / (s[seg + 1] - s[seg]);
            let (a, b) = (p[seg], p[(seg + 1) % m]);
            out.push([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]);
        }
        out
    }

    /// Endings at local maxima of the distance to the centroid (lobe tips), placed at the centre
    /// of the osculating-ish disc: `depth` inward along the direction to the centroid; contact
    /// points `spread` indices either side of the tip.
    fn endings_of(contour: &[Point], spread: usize) -> (Vec<Point>, Vec<[usize; 2]>) {
        let n = contour.len();
        let c = crate::geometry::area_centroid(contour);
        let r: Vec<f64> = contour
            .iter()
            .map(|p| crate::geometry::dist(*p, c))
            .collect();
        let w = 5;
        let mut e = Vec::new();
        let mut t = Vec::new();
        for i in 0..n {
            if (1..=w).all(|d| r[i] > r[(i + n - d) % n] && r[i] >= r[(i + d) % n]) {
                let p = contour[i];
                let f = 0.3;
                e.push([p[0] + f * (c[0] - p[0]), p[1] + f * (c[1] - p[1])]);
                t.push([(i + n - spread) % n, (i + spread) % n]);
            }
        }
        (e, t)
    }

    fn input_from(
        contour: Vec<Point>,
        step: usize,
        offset: usize,
        p: &ShapeContextParams,
    ) -> MatchInput {
        let samples: Vec<usize> = (offset..contour.len()).step_by(step).collect();
        let (e, t) = endings_of(&contour, 6);
        MatchInput::new(contour, samples, e, t, p).unwrap()
    }

    fn restart(c: &[Point], r: usize) -> Vec<Point> {
        (0..c.len()).map(|k| c[(k + r) % c.len()]).collect()
    }

    fn shape_a() -> Vec<Point> {
        star(400, 5.0, [0.3, 0.15], 50.0, [100.0, 80.0])
    }

    #[test]
    fn identity_match_is_diagonal_with_zero_cost() {
        let p = ShapeContextParams::default();
        let a = input_from(shape_a(), 4, 0, &p);
        assert!(a.endings.len() >= 4, "{} endings", a.endings.len());
        for method in [Method::Medial, Method::ShapeContext, Method::ArcLength] {
            let m = match_inputs(&a, &a, &MatchParams::default().method(method)).unwrap();
            assert_eq!(m.pairs.len(), a.samples.len(), "{method:?}");
            assert!(m.pairs.iter().all(|&[i, j]| i == j), "{method:?}");
            assert!(m.cost.abs() < 1e-12, "{method:?}: {}", m.cost);
            assert!(!m.fallback);
        }
        let m = match_inputs(&a, &a, &MatchParams::default()).unwrap();
        assert_eq!(m.ending_matches.len(), a.endings.len());
        assert!(m.ending_matches.iter().all(|&[i, j]| i == j));
        assert_eq!(m.segments.len(), m.anchors.len());
    }

    /// Restarting the contour (other start index) and shifting the samples: matched positions
    /// must be the same points.
    #[test]
    fn invariant_to_start_point() {
        let p = ShapeContextParams::default();
        let ca = shape_a();
        let a = input_from(ca.clone(), 4, 0, &p);
        for r in [4usize, 100, 236] {
            let b = input_from(restart(&ca, r), 4, 0, &p);
            for method in [Method::Medial, Method::ArcLength, Method::ShapeContext] {
                let m = match_inputs(&a, &b, &MatchParams::default().method(method)).unwrap();
                assert_eq!(
                    m.pairs.len(),
                    100,
                    "{method:?} r={r} {:?} {:?}",
                    m.anchors,
                    m.segments
                );
                for &[i, j] in &m.pairs {
                    let pa = a.contour[a.samples[i]];
                    let pb = b.contour[b.samples[j]];
                    assert!(
                        crate::geometry::dist(pa, pb) < 1e-9,
                        "{method:?} r={r}: {i}->{j}"
                    );
                }
                // The 128 evenly spaced reference points of a restarted 400-point contour are
                // a different (phase-shifted) subset, so the histograms differ slightly.
                assert!(m.cost / 100.0 < 0.02, "{method:?} r={r}: cost {}", m.cost);
            }
        }
    }

    /// A deformed, scaled, translated, restarted version with another sample count.
    fn shape_b() -> Vec<Point> {
        restart(&star(360, 5.0, [0.25, 0.2], 80.0, [-40.0, 10.0]), 77)
    }

    fn cyclically_monotone(pairs: &[[usize; 2]], nb: usize) -> bool {
        let k = pairs.len();
        let descents = (0..k)
            .filter(|&t| {
                let (x, y) = (pairs[t][1], pairs[(t + 1) % k][1]);
                (y + nb - x) % nb == 0
            })
            .count();
        let wraps = (0..k)
            .filter(|&t| pairs[(t + 1) % k][1] < pairs[t][1])
            .count();
        descents == 0 && wraps <= 1
    }

    #[test]
    fn deformed_shape_matches_in_order_and_symmetrically() {
        let p = ShapeContextParams::default();
        let a = input_from(shape_a(), 4, 0, &p);
        let b = input_from(shape_b(), 4, 1, &p);
        assert_eq!(b.samples.len(), 90);
        let ab = match_inputs(&a, &b, &MatchParams::default()).unwrap();
        assert!(!ab.fallback);
        assert_eq!(ab.pairs.len(), 90);
        assert!(cyclically_monotone(&ab.pairs, b.samples.len()));
        assert!(ab.anchors.len() >= 4, "{:?}", ab.anchors);
        // Matched points point the same way from the centroids (same lobe): the shapes differ by
        // scale and translation only up to the deformation.
        let (ca, cb) = (
            crate::geometry::area_centroid(&a.contour),
            crate::geometry::area_centroid(&b.contour),
        );
        let mut worst: f64 = 0.0;
        for &[i, j] in &ab.pairs {
            let pa = a.contour[a.samples[i]];
            let pb = b.contour[b.samples[j]];
            let ta = (pa[1] - ca[1]).atan2(pa[0] - ca[0]);
            let tb = (pb[1] - cb[1]).atan2(pb[0] - cb[0]);
            let d = (ta - tb).rem_euclid(std::f64::consts::TAU);
            worst = worst.max(d.min(std::f64::consts::TAU - d));
        }
        assert!(worst < 0.25, "worst angular offset {worst}");

        // Symmetric in a common pose (the estimated pose is a's frame, so not bit-symmetric).
        for method in [Method::Medial, Method::XieHeng] {
            let fixed = MatchParams::default().pose(Pose::Fixed).method(method);
            let ab = match_inputs(&a, &b, &fixed).unwrap();
            let ba = match_inputs(&b, &a, &fixed).unwrap();
            assert!(
                (ab.cost - ba.cost).abs() < 1e-9,
                "{method:?}: {} vs {}",
                ab.cost,
                ba.cost
            );
            let mut swapped: Vec<[usize; 2]> = ba.pairs.iter().map(|&[j, i]| [i, j]).collect();
            swapped.sort_unstable();
            assert_eq!(swapped, ab.pairs, "{method:?}");
        }
    }

    #[test]
    fn rotation_invariant_option_handles_rotated_shapes() {
        let p = ShapeContextParams::default().rotation_invariant(true);
        let ca = shape_a();
        let phi = 0.9_f64;
        let (c, s) = (phi.cos(), phi.sin());
        let rot: Vec<Point> = restart(&ca, 52)
            .iter()
            .map(|q| [c * q[0] - s * q[1] + 7.0, s * q[0] + c * q[1] - 3.0])
            .collect();
        let a = input_from(ca.clone(), 4, 0, &p);
        let b = input_from(rot, 4, 0, &p);
        let params = MatchParams::default().shape_context(p.clone());
        let m = match_inputs(&a, &b, &params).unwrap();
        assert!(!m.fallback);
        for &[i, j] in &m.pairs {
            // sample j of b is contour point (4j + 52) of a
            let k = (b.samples[j] + 52) % ca.len();
            assert_eq!(a.samples[i], k, "{i} -> {j}");
        }
        // Absolute angles (the default) would be fooled; the inputs must agree with the params.
        assert!(matches!(
            match_inputs(&a, &b, &MatchParams::default()),
            Err(Error::InvalidParameter { .. })
        ));
    }

    #[test]
    fn circle_falls_back_to_cyclic_dp() {
        let p = ShapeContextParams::default();
        let circle: Vec<Point> = (0..240)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 240.0;
                [10.0 * t.cos(), 10.0 * t.sin()]
            })
            .collect();
        let a = MatchInput::new(
            circle.clone(),
            (0..240).step_by(3).collect(),
            vec![],
            vec![],
            &p,
        )
        .unwrap();
        let b = MatchInput::new(
            restart(&circle, 30),
            (0..240).step_by(4).collect(),
            vec![],
            vec![],
            &p,
        )
        .unwrap();
        let m = match_inputs(&a, &b, &MatchParams::default()).unwrap();
        assert!(m.fallback);
        assert_eq!(m.pairs.len(), 60);
        assert!(cyclically_monotone(&m.pairs, 60));
        assert_eq!(m.segments.len(), 1);
        let ba = match_inputs(&b, &a, &MatchParams::default()).unwrap();
        assert!(ba.fallback);
        assert_eq!(ba.pairs.len(), 60);
    }

    #[test]
    fn unmatched_endings_and_dummy_cost() {
        let p = ShapeContextParams::default();
        let a = input_from(shape_a(), 4, 0, &p);
        let b = input_from(shape_b(), 4, 1, &p);
        // dummy_cost 0: nothing matched → fallback.
        let m = match_inputs(&a, &b, &MatchParams::default().dummy_cost(0.0)).unwrap();
        assert!(m.ending_assignment.is_empty() && m.fallback);
        assert_eq!(m.pairs.len(), 90);
        // A surplus ending in a stays unmatched.
        let mut a2 = a.clone();
        let extra = MatchInput::new(
            a.contour.clone(),
            a.samples.clone(),
            [a.endings.clone(), vec![[100.0, 80.0]]].concat(),
            [a.tangents.clone(), vec![[10, 20]]].concat(),
            &p,
        )
        .unwrap();
        a2.clone_from(&extra);
        let m = match_inputs(&a2, &b, &MatchParams::default().dummy_cost(f64::INFINITY)).unwrap();
        assert_eq!(
            m.ending_assignment.len(),
            b.endings.len().min(a2.endings.len())
        );
        assert_eq!(m.ending_cost.len(), a2.endings.len() * b.endings.len());
    }

    #[test]
    fn invalid_inputs_are_rejected() {
        let p = ShapeContextParams::default();
        let c = shape_a();
        assert!(MatchInput::new(c.clone(), vec![0, 1], vec![], vec![], &p).is_err());
        assert!(MatchInput::new(c.clone(), vec![0, 5, 5, 9], vec![], vec![], &p).is_err());
        assert!(MatchInput::new(c.clone(), vec![0, 5, 400], vec![], vec![], &p).is_err());
        assert!(MatchInput::new(c.clone(), vec![0, 5, 9], vec![[0.0, 0.0]], vec![], &p).is_err());
        assert!(MatchInput::new(
            c.clone(),
            vec![0, 5, 9],
            vec![[0.0, 0.0]],
            vec![[0, 400]],
            &p
        )
        .is_err());
        let rev: Vec<Point> = c.iter().rev().copied().collect();
        assert!(MatchInput::new(rev, vec![0, 5, 9], vec![], vec![], &p).is_err());
        let a = input_from(c, 4, 0, &p);
        let mut bad = a.clone();
        bad.samples.pop();
        assert!(matches!(
            match_inputs(&a, &bad, &MatchParams::default()),
            Err(Error::InvalidInput(_))
        ));
        assert!(match_inputs(&a, &a, &MatchParams::default().dummy_cost(f64::NAN)).is_err());
    }
}
