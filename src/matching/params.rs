//! The knobs of matching: [`Method`], [`Pose`] and [`MatchParams`].

use crate::descriptor::ShapeContextParams;
use crate::error::{Error, Result};

/// Which correspondence method [`match_inputs`](super::match_inputs) runs (see the module docs).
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

/// How [`match_inputs`](super::match_inputs) treats the pose (rotation) of the second shape
/// relative to the first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pose {
    /// Estimate the rotation (see [Pose](crate#pose)) and match in the aligned frame: the result
    /// does not depend on the rotation of either input. The default.
    Auto,
    /// The shapes are already in a common pose: compare them as given (absolute angles).
    Fixed,
    /// The rotation of `b` relative to `a` is known to be about this many radians
    /// (counter-clockwise in x, y; [`Correspondence::rotation`](super::Correspondence::rotation)'s
    /// convention): `b` is matched there (mirrored there too with
    /// [`MatchParams::reflection`], the better of the two kept), then the rotation is refined
    /// as with [`Pose::Auto`].
    /// Groupwise landmarking uses it for its pose consensus ([`GroupwiseParams::consensus`](crate::GroupwiseParams::consensus)).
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

/// Parameters of [`match_inputs`](super::match_inputs).
#[non_exhaustive]
#[derive(Clone, Debug, PartialEq)]
pub struct MatchParams {
    /// The method (default [`Method::Medial`]).
    pub method: Method,
    /// The shape context parameters the inputs must have been built with (default
    /// [`ShapeContextParams::default`]); [`match_inputs`](super::match_inputs) refuses inputs
    /// built otherwise.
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
    /// Candidate rotations tried by [`Pose::Auto`] (default 4; see [Pose](crate#pose)); past
    /// them the copies of a near-symmetric shape are tried too, while fewer than
    /// [`MAX_CANDIDATES`](super::MAX_CANDIDATES) are. With 1, the best shift of the
    /// Procrustes scan gives the rotation, with no copies, no ranking by elastic energy and no
    /// refinement: the fast estimate that groupwise landmarking uses for the cost table that
    /// chooses the reference ([`landmark`](crate::landmark)).
    pub pose_candidates: usize,
    /// Weight of the arc-length regularisation of [`Method::Medial`]'s segment programme
    /// (default [`DEFAULT_REGULARIZATION`]): a pair whose relative positions along its segment
    /// differ by δ (in fractions of the perimeter) costs `regularization · δ²` on top of its χ².
    /// 0 gives the paper's programme.
    pub regularization: f64,
    /// [`Method::Medial`]: refine the partners on `b` elastically within a band around the
    /// medial correspondence ([elastic refinement](crate#elastic-refinement)); default `true`.
    pub refine: bool,
    /// With [`Pose::Auto`], no [`reflection`](Self::reflection) and more than one pose
    /// candidate: also screen the best mirrored poses, never to choose one, only to report how
    /// the mirror image fits ([`Correspondence::mirror_margin`](super::Correspondence::mirror_margin)).
    /// Default `false` (a pairwise match is not slowed by it); groupwise landmarking turns it
    /// on for its final transfers, which feed the quality flags.
    pub mirror_check: bool,
}

/// Default [`MatchParams::regularization`].
pub const DEFAULT_REGULARIZATION: f64 = 20.0;

/// Default γ of the γ-samples that are matched: the `gamma` of
/// [`match_shapes`](super::match_shapes) and
/// [`GroupwiseParams::gamma`](crate::groupwise::GroupwiseParams::gamma).
pub const DEFAULT_GAMMA: f64 = 1.0 / 3.0;

/// Default number of candidate points per sample offered on the second shape by
/// [`Method::Medial`]: the `density` of [`match_shapes`](super::match_shapes) and
/// [`GroupwiseParams::density`](crate::groupwise::GroupwiseParams::density).
pub const DEFAULT_DENSITY: usize = 4;

/// Largest `density` accepted by [`match_shapes`](super::match_shapes) and
/// [`GroupwiseParams::density`](crate::groupwise::GroupwiseParams::density): the largest dense
/// contour ([`ShapeParams::samples`](crate::ShapeParams::samples) is at most 2²²). The candidate
/// points are capped at the dense contour anyway, so a larger density would offer no more.
pub const MAX_DENSITY: usize = 1 << 22;

/// Checks a `density`: 1 to [`MAX_DENSITY`].
pub(crate) fn validate_density(density: usize) -> Result<()> {
    if density == 0 {
        return Err(Error::param("density", "must be at least 1"));
    }
    if density > MAX_DENSITY {
        return Err(Error::param(
            "density",
            format!("must be at most {MAX_DENSITY} (the largest dense contour), got {density}"),
        ));
    }
    Ok(())
}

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
            mirror_check: false,
        }
    }
}

impl MatchParams {
    /// Whether the match estimates a pose (`a` is then taken in its canonical frame).
    pub(crate) fn estimates_pose(&self) -> bool {
        !matches!(self.pose, Pose::Fixed)
    }

    /// Whether the match turns `b` (a pose to estimate, or a reflection to try); it then takes
    /// `b`'s descriptors from its table for any rotation.
    pub(crate) fn turns_b(&self) -> bool {
        self.estimates_pose() || self.reflection
    }

    /// Sets [`method`](Self::method).
    pub fn with_method(mut self, v: Method) -> Self {
        self.method = v;
        self
    }
    /// Sets [`shape_context`](Self::shape_context).
    pub fn with_shape_context(mut self, v: ShapeContextParams) -> Self {
        self.shape_context = v;
        self
    }
    /// Sets [`dummy_cost`](Self::dummy_cost).
    pub fn with_dummy_cost(mut self, v: f64) -> Self {
        self.dummy_cost = v;
        self
    }
    /// Sets [`pose`](Self::pose).
    pub fn with_pose(mut self, v: Pose) -> Self {
        self.pose = v;
        self
    }
    /// Sets [`reflection`](Self::reflection).
    pub fn with_reflection(mut self, v: bool) -> Self {
        self.reflection = v;
        self
    }
    /// Sets [`pose_candidates`](Self::pose_candidates).
    pub fn with_pose_candidates(mut self, v: usize) -> Self {
        self.pose_candidates = v;
        self
    }
    /// Whether the match screens the mirrored poses for
    /// [`Correspondence::mirror_margin`](super::Correspondence::mirror_margin).
    pub(crate) fn checks_mirror(&self) -> bool {
        self.mirror_check && !self.reflection && self.pose == Pose::Auto && self.pose_candidates > 1
    }

    /// Sets [`mirror_check`](Self::mirror_check).
    pub fn with_mirror_check(mut self, v: bool) -> Self {
        self.mirror_check = v;
        self
    }
    /// Sets [`refine`](Self::refine).
    pub fn with_refine(mut self, v: bool) -> Self {
        self.refine = v;
        self
    }
    /// Sets [`regularization`](Self::regularization).
    pub fn with_regularization(mut self, v: f64) -> Self {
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
