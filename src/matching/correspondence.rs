//! The result of a match: [`Correspondence`], its [`Anchor`]s and [`Segment`]s.

use super::Method;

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

/// The result of [`match_inputs`](super::match_inputs).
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
    /// [`reflected`](Self::reflected) — to bring it into `a`'s frame; 0 with
    /// [`Pose::Fixed`](super::Pose::Fixed).
    pub rotation: f64,
    /// The elastic energy (the elastic refinement's square-root-velocity distance at 256
    /// points, near this correspondence) that ranked the pose candidates; with
    /// [`Pose::Fixed`](super::Pose::Fixed), where no pose is ranked, the same energy of this
    /// correspondence, from the refinement's coarse stage. `None` where it is undefined or not
    /// computed (in a fixed pose: [`Method::Medial`](super::Method::Medial) with `refine` off,
    /// the other methods). Lower means the outlines agree better in this pose.
    /// It is for comparing the matches of a group (the Python layer's fit flag): what counts
    /// as high depends on how alike the shapes are.
    pub energy: Option<f64>,
    /// How sure the pose is: the least [`energy`](Self::energy) of a pose candidate at least 60°
    /// from this one (or mirrored relative to it) over this one's, [`MARGIN_FLOOR`](crate::MARGIN_FLOOR)
    /// added to both (so that two registrations at the grid's resolution compare as equal).
    /// Each ratio is taken at one resolution: a pose matched on all of `b`'s candidates against
    /// this one's energy (at least 1, unless the tie-break at a finer grid chose this pose
    /// over a better one there: see [`TIE_RATIO`](crate::TIE_RATIO)), a pose only screened on
    /// the sparser `b` (see [`CONTENDER_RATIO`](crate::CONTENDER_RATIO)) against the best
    /// screened energy (above 1 by construction: its energy is over `CONTENDER_RATIO` times the
    /// best's). Near 1 (or below), a clearly different
    /// pose fits about as well — a near-symmetric shape, or an outline that does not fix its
    /// own rotation — and the pose may be wrong. `None` with
    /// [`Pose::Fixed`](super::Pose::Fixed), a single pose candidate, or no distinct candidate
    /// with a defined energy.
    pub pose_margin: Option<f64>,
    /// How far the mirror image stays from fitting better, with
    /// [`MatchParams::mirror_check`](super::MatchParams::mirror_check): the least energy of the
    /// best mirrored poses (at most [`MIRROR_CANDIDATES`](crate::MIRROR_CANDIDATES), screened
    /// as the unmirrored ones were, never chosen) over the best unmirrored one's at the same
    /// resolution, [`MARGIN_FLOOR`](crate::MARGIN_FLOOR) added to both. Well below 1, `b`'s
    /// mirror image fits `a` far better than `b` does: a left shape matched to a right one
    /// without [`reflection`](super::MatchParams::reflection), whose correspondence cannot be
    /// right. `None` without the check, with a single pose candidate, or with no energy.
    pub mirror_margin: Option<f64>,
    /// Per pair, the partner's position on `b` as a continuous contour parameter (contour index
    /// `k + f` is `f` of the way from point `k` to `k + 1`). The sample's own index for every
    /// method but [`Method::Medial`] with [`MatchParams::refine`](super::MatchParams::refine),
    /// which moves it to where the elastic refinement puts it ([`MatchParams::refine`](crate::MatchParams::refine)).
    pub positions_b: Vec<f64>,
    /// `true` when the mirror image of `b` matched
    /// (only with [`MatchParams::reflection`](super::MatchParams::reflection)). The pairs still
    /// index `b`'s own samples, but run backwards along `b`; [`Segment::b`] and
    /// [`Anchor::b`] index them too.
    pub reflected: bool,
}

impl Correspondence {
    /// For each pair, the index into [`segments`](Self::segments) of the segment whose dynamic
    /// programme placed it: the first segment whose piece of `a` (from its start anchor up to,
    /// not including, its end anchor, cyclically; the whole contour for a single anchor) holds
    /// the pair's sample of `a`. `None` for the baselines, which have no segments.
    pub fn pair_segments(&self) -> Vec<Option<usize>> {
        let segment_of = |i: usize| {
            self.segments.iter().position(|s| {
                let (lo, hi) = (s.a[0], s.a[1]);
                if lo < hi {
                    i >= lo && i < hi
                } else {
                    // wraps (or the whole contour when lo == hi)
                    i >= lo || i < hi || lo == hi
                }
            })
        };
        self.pairs.iter().map(|q| segment_of(q[0])).collect()
    }
}
