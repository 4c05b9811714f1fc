//! Groupwise landmarking (paper section 4): match the shapes pairwise, take the shape with the
//! least matching cost as the reference, and carry its samples to every other shape.
//!
//! - Reference: the shape `r` minimising `Σ_j cost(r, j) / pairs(r, j)`, the summed *mean* χ² per
//!   correspondence over its matches against all other shapes. The paper sums raw match costs; a
//!   raw sum favours the shape with the fewest samples (fewer terms), so it is normalised per
//!   correspondence here.
//! - Choosing it ([`Reference`]): [`Reference::Exact`] computes the criterion of every shape from
//!   all S² − S ordered matches, as the paper does. That is hopeless for large cohorts, so above
//!   [`AUTO_EXACT_LIMIT`] shapes the default is [`Reference::Sampled`], a medoid local search:
//!   the criterion (against all S shapes, so it is exact for every shape it is computed for) of a
//!   seeded sample of `candidates` shapes, then of the `candidates` shapes nearest to the best so
//!   far by mean cost, round after round until the best stops changing or `rounds` is reached.
//!   Shapes that match the current best cheaply are the likely better medoids; the search stops
//!   at a shape that is the best among its nearest neighbours. It costs at most
//!   `rounds · candidates · (S − 1)` matches instead of S² − S, and its cost table is
//!   `rows × S`, not S × S. `benches/reference_choice.py` measures how often it agrees with the
//!   exact choice.
//! - Landmarks: the reference's samples. On shape `k` a landmark is the sample of `k` matched to it
//!   by `match(r, k)`; where a reference sample has no partner on `k`, the default
//!   ([`Unmatched::Interpolate`]) places it by arc-length interpolation between the partners of
//!   its nearest matched neighbours along the reference curve, so every shape carries all L
//!   landmarks; [`Unmatched::Drop`] keeps only the samples matched in every shape, as the paper
//!   did.
//! - Candidates on the other shapes: for the final transfer `match(r, k)` the reference keeps its
//!   γ-samples, but shape `k` offers `density × L` evenly spaced candidate points
//!   ([`GroupwiseParams::density`], default 4) instead of its own γ-samples. The consecutive
//!   assignment then chooses, in order, which candidate each landmark lands on. With only `k`'s
//!   own (sparse) γ-samples to choose from, every landmark would be snapped to the nearest of them
//!   — a tangential jitter of up to half a sample spacing that the shape model would count as
//!   shape variation. The pairwise costs that choose the reference use the γ-samples on both sides.
//! - Poses: every match estimates the pose of its second shape ([`Pose::Auto`]). The S² (or
//!   sampled) cost-table matches take it from the Procrustes scan alone (one candidate): they
//!   only rank the shapes as references. The S − 1 final transfers run the full pose search
//!   and the elastic refinement ([`crate::matching`]).
//! - Pose consensus ([`GroupwiseParams::consensus`], with [`Pose::Auto`]): a near-circular or
//!   2-fold outline does not fix its own rotation, so a shape of a pre-aligned group can be
//!   matched turned. When the estimated rotations agree (mean resultant length ≥ 0.5, S ≥ 5),
//!   every shape turned more than 60° from the group's mean rotation is matched again near it
//!   ([`Pose::Near`]), and that match is kept when its elastic energy is at most 1.25 times the
//!   free match's. It depends on rotations relative to the reference only, so results stay
//!   invariant to the poses of the inputs wherever their outlines decide.
//! - Where the work runs ([`Runner`]): the matches are cut into [`CostBlock`]s and
//!   [`TransferBlock`]s of about [`GroupwiseParams::block_size`] matches. [`Local`] runs them here,
//!   one block at a time, each on all of rayon's threads; the Python layer has a runner that sends
//!   them to a `concurrent.futures.Executor` (a process pool, a Dask cluster). A block's result
//!   is a pure function of its shapes and the parameters ([`cost_block`], [`transfer_block`]),
//!   and the results are placed by index before anything is summed, so the output is
//!   bit-identical whatever the runner, the block size or the thread count.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::matching::{match_inputs, Correspondence, MatchInput, MatchParams, Method, Pose};
use crate::shape::Shape;

/// What to do with a reference sample that has no partner on some shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unmatched {
    /// Place it by arc-length interpolation between its matched neighbours (the default).
    Interpolate,
    /// Drop it from every shape: keep only the landmarks matched in all shapes (the paper).
    Drop,
}

/// How [`landmark`] chooses the reference shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reference {
    /// Match all S² − S ordered pairs and take the shape with the least summed mean cost (the
    /// paper's choice). Memory O(S²) for the cost table.
    Exact,
    /// A medoid local search over cost rows (see the module docs): `candidates` shapes drawn
    /// with `seed` are matched against all S shapes; then the `candidates` shapes nearest (by
    /// mean cost) to the best so far are tried, for at most `rounds` rounds in all, until the
    /// best no longer changes. At most `rounds · candidates · (S − 1)` matches, memory
    /// O(rounds · candidates · S).
    Sampled {
        /// Rows per round (at least 1).
        candidates: usize,
        /// Rounds at most (at least 1; 1 is the plain seeded sample).
        rounds: usize,
        /// Seed of the first round's sample.
        seed: u64,
    },
    /// [`Reference::Exact`] up to [`AUTO_EXACT_LIMIT`] shapes, [`Reference::SAMPLED`] above.
    Auto,
}

/// Above this many shapes [`Reference::Auto`] uses [`Reference::SAMPLED`]. At 500 shapes the
/// exact choice takes 249 500 matches and a 500 × 500 cost table — 12 s on two cores at the
/// 0.05 ms per match measured on synthetic hands, 2 min at the 0.49 ms of mixed MPEG-7 classes
/// (BENCHMARKS.md); the sampled one at most 31 936 matches. Below it the exact choice is
/// affordable, is the paper's, and gives the better model when the search would miss
/// (`benches/reference_choice.py`), so it is kept.
pub const AUTO_EXACT_LIMIT: usize = 500;

impl Reference {
    /// The sampled search [`Reference::Auto`] uses: 16 candidates, 4 rounds, seed 0.
    pub const SAMPLED: Reference = Reference::Sampled {
        candidates: 16,
        rounds: 4,
        seed: 0,
    };

    /// The choice for `s` shapes, with [`Reference::Auto`] resolved.
    pub fn resolve(self, s: usize) -> Reference {
        match self {
            Reference::Auto if s <= AUTO_EXACT_LIMIT => Reference::Exact,
            Reference::Auto => Reference::SAMPLED,
            other => other,
        }
    }
}

/// Parameters of [`landmark`].
#[non_exhaustive]
#[derive(Clone, Debug)]
pub struct GroupwiseParams {
    /// γ of the γ-samples ([`Method::Medial`]); default 1/3.
    pub gamma: f64,
    /// Sample count of the baselines; `None`: the median γ-sample count of the shapes.
    pub samples: Option<usize>,
    /// Matching parameters (method, shape contexts, dummy cost).
    pub matching: MatchParams,
    /// Handling of reference samples without a partner.
    pub unmatched: Unmatched,
    /// Candidate points per landmark offered on the other shapes in the final transfer
    /// ([`Method::Medial`] only; see the module docs). 1 uses their own γ-samples. Default 4.
    pub density: usize,
    /// How the reference is chosen; default [`Reference::Auto`].
    pub reference: Reference,
    /// Matches per block handed to the [`Runner`] (a transfer counts as `density` matches).
    /// Blocks bound the memory of the descriptors in flight; the result does not depend on
    /// them. Default 4096.
    pub block_size: usize,
    /// Pose consensus (see the module docs): in a group whose estimated rotations agree, a
    /// shape turned far from the others is re-matched near the group's rotation and keeps that
    /// match when its outline fits about as well there. Default `true`; only with
    /// [`Pose::Auto`].
    pub consensus: bool,
}

impl Default for GroupwiseParams {
    fn default() -> Self {
        GroupwiseParams {
            gamma: 1.0 / 3.0,
            samples: None,
            matching: MatchParams::default(),
            unmatched: Unmatched::Interpolate,
            density: 4,
            reference: Reference::Auto,
            block_size: 4096,
            consensus: true,
        }
    }
}

impl GroupwiseParams {
    /// Sets [`GroupwiseParams::gamma`].
    pub fn with_gamma(mut self, gamma: f64) -> Self {
        self.gamma = gamma;
        self
    }
    /// Sets [`GroupwiseParams::samples`].
    pub fn with_samples(mut self, samples: Option<usize>) -> Self {
        self.samples = samples;
        self
    }
    /// Sets [`GroupwiseParams::matching`].
    pub fn with_matching(mut self, matching: MatchParams) -> Self {
        self.matching = matching;
        self
    }
    /// Sets [`GroupwiseParams::density`].
    pub fn with_density(mut self, density: usize) -> Self {
        self.density = density;
        self
    }
    /// Sets [`GroupwiseParams::unmatched`].
    pub fn with_unmatched(mut self, unmatched: Unmatched) -> Self {
        self.unmatched = unmatched;
        self
    }
    /// Sets [`GroupwiseParams::reference`].
    pub fn with_reference(mut self, reference: Reference) -> Self {
        self.reference = reference;
        self
    }
    /// Sets [`GroupwiseParams::consensus`].
    pub fn with_consensus(mut self, consensus: bool) -> Self {
        self.consensus = consensus;
        self
    }
    /// Sets [`GroupwiseParams::block_size`].
    pub fn with_block_size(mut self, block_size: usize) -> Self {
        self.block_size = block_size;
        self
    }

    /// Checks every parameter that does not depend on the shapes.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<()> {
        if !(self.gamma > 0.0 && self.gamma < 1.0) {
            return Err(Error::param(
                "gamma",
                format!("must be in (0, 1), got {}", self.gamma),
            ));
        }
        if self.density == 0 {
            return Err(Error::param("density", "must be at least 1"));
        }
        if self.block_size == 0 {
            return Err(Error::param("block_size", "must be at least 1"));
        }
        if let Reference::Sampled {
            candidates, rounds, ..
        } = self.reference
        {
            if candidates == 0 {
                return Err(Error::param("candidates", "must be at least 1"));
            }
            if rounds == 0 {
                return Err(Error::param("rounds", "must be at least 1"));
            }
        }
        self.matching.validate()
    }
}

/// Progress of a running [`landmark`] call, shared with another thread: matches done, and a flag
/// that cancels the run.
#[derive(Debug, Default)]
pub struct Progress {
    done: AtomicUsize,
    total: AtomicUsize,
    cancel: AtomicBool,
}

impl Progress {
    /// A fresh counter.
    pub fn new() -> Progress {
        Progress::default()
    }
    /// `(matches done, matches planned so far)`. The total is 0 until the run has started and
    /// grows when a [`Reference::Sampled`] search adds a round; each final transfer counts as
    /// one match.
    pub fn get(&self) -> (usize, usize) {
        (
            self.done.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed),
        )
    }
    /// Counts `n` more matches done (for [`Runner`]s that finish blocks elsewhere).
    pub fn advance(&self, n: usize) {
        self.done.fetch_add(n, Ordering::Relaxed);
    }
    /// Asks the run to stop; [`landmark`] then returns [`Error::Cancelled`].
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }
    /// Whether [`Progress::cancel`] was called.
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
    fn plan(&self, n: usize) {
        self.total.fetch_add(n, Ordering::Relaxed);
    }
}

/// The result of [`landmark`].
#[derive(Clone, Debug)]
pub struct Landmarks {
    /// `points[s][l]`: landmark `l` on shape `s`; every shape has the same count L.
    pub points: Vec<Vec<Point>>,
    /// `matched[s][l]`: whether landmark `l` on shape `s` came from a match (else interpolated).
    pub matched: Vec<Vec<bool>>,
    /// Index of the reference shape.
    pub reference: usize,
    /// The reference's contour indices that the landmarks are.
    pub reference_samples: Vec<usize>,
    /// The shapes whose cost rows were computed, increasing: all S for [`Reference::Exact`], the
    /// candidates tried for [`Reference::Sampled`].
    pub cost_rows: Vec<usize>,
    /// Row-major C × S total match costs, `costs[c * S + j]` = cost of
    /// `match(cost_rows[c], j)`; 0 where `j == cost_rows[c]`.
    pub costs: Vec<f64>,
    /// Per shape: whether its transfer match used the whole-contour fallback (false on the
    /// reference).
    pub fallback: Vec<bool>,
    /// Per shape: mean χ² per pair of the reference → shape match (0 on the reference).
    pub transfer_costs: Vec<f64>,
    /// Per shape: the rotation (radians) that brought it into the reference's frame.
    pub rotations: Vec<f64>,
    /// Per shape: whether its mirror image matched the reference.
    pub reflected: Vec<bool>,
    /// Row-major C × S number of corresponding pairs of each match.
    pub pair_counts: Vec<usize>,
}

/// A block of matches for a [`Runner`]: every `(row, column)` pair of shape indices with
/// `row != column`, in row-major order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CostBlock {
    /// Shapes matched as the first argument.
    pub rows: Vec<usize>,
    /// Shapes matched as the second argument.
    pub cols: Vec<usize>,
}

/// A block of final transfers for a [`Runner`]: the reference's landmarks carried to each target.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TransferBlock {
    /// The reference shape.
    pub reference: usize,
    /// The shapes to carry its landmarks to (never the reference itself).
    pub targets: Vec<usize>,
}

/// One entry of a [`CostBlock`]'s result: (total match cost, corresponding pairs); `(0, 0)` where
/// row and column are the same shape.
pub type PairCost = (f64, usize);

/// One target of a [`TransferBlock`]'s result.
#[derive(Clone, Debug, PartialEq)]
pub struct Transferred {
    /// The landmark positions on the target.
    pub points: Vec<Point>,
    /// Whether each came from a match (else it was interpolated).
    pub matched: Vec<bool>,
    /// Whether the match used the whole-contour fallback ([`Correspondence::fallback`]).
    pub fallback: bool,
    /// Mean χ² per pair of the reference → target match.
    pub cost: f64,
    /// The rotation (radians) that brought the target into the reference's frame
    /// ([`Correspondence::rotation`]).
    pub rotation: f64,
    /// Whether the target's mirror image matched ([`Correspondence::reflected`]).
    pub reflected: bool,
    /// The match's elastic energy ([`Correspondence::energy`]).
    pub energy: Option<f64>,
}

/// What a [`Runner`] works on: the shapes, the parameters (with the baselines' sample count
/// already fixed, so every block uses the same one), and the run's progress.
#[derive(Clone, Copy, Debug)]
pub struct Job<'a> {
    /// All shapes of the run; blocks refer to them by index.
    pub shapes: &'a [Shape],
    /// The parameters, [`GroupwiseParams::samples`] resolved.
    pub params: &'a GroupwiseParams,
    /// Where to count finished matches and look for cancellation.
    pub progress: Option<&'a Progress>,
}

/// Computes the blocks of matches of a [`landmark_with`] run.
///
/// [`Local`] computes them here, one block at a time, each on all of rayon's threads. Another
/// runner may compute them anywhere — a process pool, a cluster — provided each block's result
/// is what [`cost_block`] and [`transfer_block`] return for it. Every block's result is a pure
/// function of the block, its shapes and the parameters, and the blocks are combined in a fixed
/// order, so the landmarks do not depend on the runner, the block size or the worker count.
pub trait Runner: Sync {
    /// The results of `blocks`, in the order given.
    ///
    /// # Errors
    /// The first block's error; [`Error::Runner`] when the runner itself fails.
    fn costs(&self, job: &Job<'_>, blocks: &[CostBlock]) -> Result<Vec<Vec<PairCost>>>;
    /// The results of `blocks`, in the order given.
    ///
    /// # Errors
    /// As [`Runner::costs`].
    fn transfers(&self, job: &Job<'_>, blocks: &[TransferBlock]) -> Result<Vec<Vec<Transferred>>>;
}

/// The in-process [`Runner`]: blocks one after another, each on rayon's threads.
#[derive(Clone, Copy, Debug, Default)]
pub struct Local;

fn indexed<'a>(shapes: &'a [Shape], ids: &[usize]) -> Result<Vec<(usize, &'a Shape)>> {
    ids.iter()
        .map(|&i| {
            shapes.get(i).map(|s| (i, s)).ok_or_else(|| {
                Error::InvalidInput(format!("block refers to shape {i} of {}", shapes.len()))
            })
        })
        .collect()
}

impl Runner for Local {
    fn costs(&self, job: &Job<'_>, blocks: &[CostBlock]) -> Result<Vec<Vec<PairCost>>> {
        blocks
            .iter()
            .map(|b| {
                let rows = indexed(job.shapes, &b.rows)?;
                let cols = indexed(job.shapes, &b.cols)?;
                cost_block(&rows, &cols, job.params, job.progress)
            })
            .collect()
    }

    fn transfers(&self, job: &Job<'_>, blocks: &[TransferBlock]) -> Result<Vec<Vec<Transferred>>> {
        blocks
            .iter()
            .map(|b| {
                let r = indexed(job.shapes, &[b.reference])?;
                let targets = indexed(job.shapes, &b.targets)?;
                match r.first() {
                    Some(&reference) => {
                        transfer_block(reference, &targets, job.params, job.progress)
                    }
                    None => Ok(Vec::new()),
                }
            })
            .collect()
    }
}

/// The samples `method` puts in correspondence on one shape.
fn samples_for(shape: &Shape, params: &GroupwiseParams) -> Result<Vec<usize>> {
    match (params.matching.method, params.samples) {
        (m, _) if m.is_medial() => shape.gamma_samples(params.gamma),
        (_, Some(n)) => {
            let most = shape.contour().len();
            if !(3..=most).contains(&n) {
                return Err(Error::param(
                    "samples",
                    format!(
                        "need at least 3 samples and at most {most} (the dense contour points), \
                         got {n}"
                    ),
                ));
            }
            shape.even_samples(n)
        }
        (_, None) => Err(Error::param("samples", "a baseline needs a sample count")),
    }
}

fn match_input_for(index: usize, shape: &Shape, params: &GroupwiseParams) -> Result<MatchInput> {
    samples_for(shape, params)
        .and_then(|samples| shape.match_input(samples, &params.matching.shape_context))
        .map_err(|e| e.in_shape(index, None))
}

/// `params` with [`GroupwiseParams::samples`] fixed: for a baseline without a count, the median
/// γ-sample count of `shapes`, so that every block of the run uses the same count.
///
/// # Errors
/// The parameter errors of [`GroupwiseParams::validate`]; [`Error::InShape`] for a shape whose
/// γ-samples fail.
pub fn resolve(shapes: &[Shape], params: &GroupwiseParams) -> Result<GroupwiseParams> {
    params.validate()?;
    let mut out = params.clone();
    if !params.matching.method.is_medial() && params.samples.is_none() {
        let mut counts: Vec<usize> = shapes
            .par_iter()
            .enumerate()
            .map(|(i, s)| {
                s.gamma_samples(params.gamma)
                    .map(|v| v.len())
                    .map_err(|e| e.in_shape(i, None))
            })
            .collect::<Result<Vec<_>>>()?;
        counts.sort_unstable();
        out.samples = counts.get(counts.len() / 2).copied();
    }
    Ok(out)
}

/// The matches of one [`CostBlock`], given its shapes with their indices in the run: row-major
/// over `rows × cols`, `(0, 0)` where the indices are equal.
///
/// # Errors
/// [`Error::InShape`] naming the shape whose samples, descriptors or match fail;
/// [`Error::Cancelled`] when `progress` was cancelled.
///
/// # Runtime
/// |rows| · |cols| matches on rayon's threads; memory O((|rows| + |cols|) · n · bins).
pub fn cost_block(
    rows: &[(usize, &Shape)],
    cols: &[(usize, &Shape)],
    params: &GroupwiseParams,
    progress: Option<&Progress>,
) -> Result<Vec<PairCost>> {
    let prep = |v: &[(usize, &Shape)]| -> Result<Vec<MatchInput>> {
        v.par_iter()
            .map(|&(i, s)| match_input_for(i, s, params))
            .collect()
    };
    let (ri, ci) = (prep(rows)?, prep(cols)?);
    // Only the costs are kept: the refinement moves partners, not the χ² of the pairs.
    // The pose of a cost-table match comes from the Procrustes scan alone (one candidate, see
    // MatchParams::pose_candidates): the costs only rank the shapes as references, and the
    // full pose search would make the S² matches several times slower. The final transfers
    // use the full search.
    let cost_params = params.matching.clone().refine(false).pose_candidates(1);
    let nc = cols.len();
    (0..rows.len() * nc)
        .into_par_iter()
        .map(|k| {
            let (a, b) = (k / nc, k % nc);
            if rows[a].0 == cols[b].0 {
                return Ok((0.0, 0));
            }
            if progress.is_some_and(Progress::cancelled) {
                return Err(Error::Cancelled);
            }
            let m = match_inputs(&ri[a], &ci[b], &cost_params)
                .map_err(|e| e.in_shape(cols[b].0, None))?;
            if let Some(p) = progress {
                p.advance(1);
            }
            Ok((m.cost, m.pairs.len()))
        })
        .collect()
}

/// The final transfers of one [`TransferBlock`]: the reference's samples carried to each target
/// (see the module docs for the dense candidates), in the order of `targets`.
///
/// # Errors
/// As [`cost_block`].
///
/// # Runtime
/// |targets| matches against `density × L` candidates each, on rayon's threads.
pub fn transfer_block(
    reference: (usize, &Shape),
    targets: &[(usize, &Shape)],
    params: &GroupwiseParams,
    progress: Option<&Progress>,
) -> Result<Vec<Transferred>> {
    let ref_in = match_input_for(reference.0, reference.1, params)?;
    let l = ref_in.samples.len();
    let dense = params.matching.method == Method::Medial && params.density > 1;
    targets
        .par_iter()
        .map(|&(k, shape)| {
            if progress.is_some_and(Progress::cancelled) {
                return Err(Error::Cancelled);
            }
            let target = if dense {
                let n = (params.density * l).min(shape.contour().len());
                shape
                    .even_samples(n)
                    .and_then(|c| shape.match_input(c, &params.matching.shape_context))
                    .map_err(|e| e.in_shape(k, None))?
            } else {
                match_input_for(k, shape, params)?
            };
            let m = match_inputs(&ref_in, &target, &params.matching)
                .map_err(|e| e.in_shape(k, None))?;
            if let Some(p) = progress {
                p.advance(1);
            }
            let (points, matched) = transfer(&ref_in, &target, &m);
            Ok(Transferred {
                points,
                matched,
                fallback: m.fallback,
                cost: m.cost / m.pairs.len().max(1) as f64,
                rotation: m.rotation,
                reflected: m.reflected,
                energy: m.energy,
            })
        })
        .collect()
}

/// The cost rows computed so far, in the order they were computed.
struct CostTable {
    s: usize,
    rows: Vec<usize>,
    costs: Vec<f64>,
    counts: Vec<usize>,
    /// Summed mean cost of each computed row (the reference criterion).
    criterion: Vec<f64>,
}

impl CostTable {
    fn new(s: usize) -> CostTable {
        CostTable {
            s,
            rows: Vec::new(),
            costs: Vec::new(),
            counts: Vec::new(),
            criterion: Vec::new(),
        }
    }

    /// Computes the rows `new` (against all S columns) through `runner`.
    fn add(&mut self, new: &[usize], job: &Job<'_>, runner: &dyn Runner) -> Result<()> {
        let s = self.s;
        if let Some(p) = job.progress {
            p.plan(new.len() * (s - 1));
        }
        let bs = job.params.block_size;
        let rb = new.len().min(bs.isqrt().max(1)).max(1);
        let cb = (bs / rb).max(1);
        let all: Vec<usize> = (0..s).collect();
        let mut blocks = Vec::new();
        for rows in new.chunks(rb) {
            for cols in all.chunks(cb) {
                blocks.push(CostBlock {
                    rows: rows.to_vec(),
                    cols: cols.to_vec(),
                });
            }
        }
        let results = runner.costs(job, &blocks)?;
        if results.len() != blocks.len() {
            return Err(Error::Runner(format!(
                "{} results for {} cost blocks",
                results.len(),
                blocks.len()
            )));
        }
        let base = self.rows.len();
        self.rows.extend_from_slice(new);
        self.costs.resize(self.rows.len() * s, 0.0);
        self.counts.resize(self.rows.len() * s, 0);
        for (b, res) in blocks.iter().zip(&results) {
            if res.len() != b.rows.len() * b.cols.len() {
                return Err(Error::Runner(format!(
                    "a cost block of {} × {} returned {} results",
                    b.rows.len(),
                    b.cols.len(),
                    res.len()
                )));
            }
            for (a, &row) in b.rows.iter().enumerate() {
                let slot = base
                    + new
                        .iter()
                        .position(|&x| x == row)
                        .ok_or_else(|| Error::Runner(format!("unexpected row {row}")))?;
                for (c, &col) in b.cols.iter().enumerate() {
                    let (cost, count) = res[a * b.cols.len() + c];
                    self.costs[slot * s + col] = cost;
                    self.counts[slot * s + col] = count;
                }
            }
        }
        for (slot, &row) in self.rows.iter().enumerate().skip(base) {
            let c: f64 = (0..s)
                .filter(|&j| j != row)
                .map(|j| self.costs[slot * s + j] / self.counts[slot * s + j].max(1) as f64)
                .sum();
            self.criterion.push(c);
        }
        Ok(())
    }

    /// The computed row with the least criterion; ties go to the lower shape index.
    fn best(&self) -> Option<usize> {
        let mut best: Option<(f64, usize, usize)> = None;
        for (slot, (&row, &c)) in self.rows.iter().zip(&self.criterion).enumerate() {
            let better = match best {
                None => true,
                Some((bc, brow, _)) => c < bc || (c == bc && row < brow),
            };
            if better {
                best = Some((c, row, slot));
            }
        }
        best.map(|(_, _, slot)| slot)
    }

    /// Up to `k` shapes not yet computed, nearest to the row in `slot` by mean cost (ties by
    /// index), increasing.
    fn nearest(&self, slot: usize, k: usize) -> Vec<usize> {
        let s = self.s;
        let row = self.rows[slot];
        let mut cand: Vec<(f64, usize)> = (0..s)
            .filter(|j| *j != row && !self.rows.contains(j))
            .map(|j| {
                let c = self.costs[slot * s + j] / self.counts[slot * s + j].max(1) as f64;
                (c, j)
            })
            .collect();
        cand.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        let mut out: Vec<usize> = cand.into_iter().take(k).map(|(_, j)| j).collect();
        out.sort_unstable();
        out
    }

    /// Rows sorted by shape index, as the result reports them.
    fn into_sorted(self) -> (Vec<usize>, Vec<f64>, Vec<usize>) {
        let s = self.s;
        let mut order: Vec<usize> = (0..self.rows.len()).collect();
        order.sort_by_key(|&i| self.rows[i]);
        let rows = order.iter().map(|&i| self.rows[i]).collect();
        let costs = order
            .iter()
            .flat_map(|&i| self.costs[i * s..(i + 1) * s].iter().copied())
            .collect();
        let counts = order
            .iter()
            .flat_map(|&i| self.counts[i * s..(i + 1) * s].iter().copied())
            .collect();
        (rows, costs, counts)
    }
}

/// `k` distinct indices of `0..s` drawn with `seed` (a partial Fisher–Yates shuffle driven by
/// splitmix64), increasing.
fn seeded_sample(s: usize, k: usize, seed: u64) -> Vec<usize> {
    let mut state = seed;
    let mut next = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let mut idx: Vec<usize> = (0..s).collect();
    let k = k.min(s);
    for i in 0..k {
        // Multiply-shift maps the 64 random bits onto i..s without modulo bias worth noting.
        let span = (s - i) as u128;
        let j = i + ((u128::from(next()) * span) >> 64) as usize;
        idx.swap(i, j);
    }
    let mut out = idx[..k].to_vec();
    out.sort_unstable();
    out
}

/// Groupwise landmarks of `shapes` (see the module docs), computed here on rayon's threads.
///
/// # Errors
/// [`Error::InvalidInput`] for fewer than 2 shapes, [`Error::InvalidParameter`] for bad
/// parameters, [`Error::InShape`] naming the shape whose samples or descriptors fail,
/// [`Error::Cancelled`] when `progress` was cancelled.
///
/// # Runtime
/// [`Reference::Exact`]: S² − S matches (each O(n²) for n samples) and O(S²) memory for the
/// costs; [`Reference::Sampled`]: at most `rounds · candidates · (S − 1)` matches and
/// O(rounds · candidates · S) memory. Then S − 1 transfers. Descriptors are held for one block
/// at a time (correspondences are not kept).
pub fn landmark(
    shapes: &[Shape],
    params: &GroupwiseParams,
    progress: Option<&Progress>,
) -> Result<Landmarks> {
    landmark_with(shapes, params, progress, &Local)
}

/// [`landmark`] with the blocks of matches computed by `runner`. The result is the same for
/// every runner that computes the blocks correctly.
///
/// # Errors
/// As [`landmark`], and the runner's errors.
pub fn landmark_with(
    shapes: &[Shape],
    params: &GroupwiseParams,
    progress: Option<&Progress>,
    runner: &dyn Runner,
) -> Result<Landmarks> {
    let s = shapes.len();
    if s < 2 {
        return Err(Error::InvalidInput(format!(
            "groupwise landmarking needs at least 2 shapes, got {s}"
        )));
    }
    let params = resolve(shapes, params)?;
    let job = Job {
        shapes,
        params: &params,
        progress,
    };
    // The final transfers (S − 1 of them) are counted from the start, so that with the exact
    // reference choice the total never changes during the run.
    if let Some(p) = progress {
        p.plan(s - 1);
    }
    let mut table = CostTable::new(s);
    match params.reference.resolve(s) {
        Reference::Sampled {
            candidates,
            rounds,
            seed,
        } => {
            table.add(&seeded_sample(s, candidates, seed), &job, runner)?;
            let mut best = table.best();
            for _ in 1..rounds {
                let Some(slot) = best else { break };
                let next = table.nearest(slot, candidates);
                if next.is_empty() {
                    break;
                }
                table.add(&next, &job, runner)?;
                let now = table.best();
                let same = now.map(|i| table.rows[i]) == Some(table.rows[slot]);
                best = now;
                if same {
                    break;
                }
            }
        }
        _ => table.add(&(0..s).collect::<Vec<_>>(), &job, runner)?,
    }
    let reference = table
        .best()
        .map(|slot| table.rows[slot])
        .ok_or_else(|| Error::Runner("no cost rows were computed".into()))?;
    let (cost_rows, costs, pair_counts) = table.into_sorted();

    // The final transfer, in blocks of targets.
    let r = reference;
    let reference_samples = samples_for(&shapes[r], &params).map_err(|e| e.in_shape(r, None))?;
    let l = reference_samples.len();
    let targets: Vec<usize> = (0..s).filter(|&k| k != r).collect();
    let tb = (params.block_size / params.density).max(1);
    let blocks: Vec<TransferBlock> = targets
        .chunks(tb)
        .map(|t| TransferBlock {
            reference: r,
            targets: t.to_vec(),
        })
        .collect();
    let results = runner.transfers(&job, &blocks)?;
    let mut points: Vec<Vec<Point>> = vec![Vec::new(); s];
    let mut matched: Vec<Vec<bool>> = vec![Vec::new(); s];
    let mut fallback = vec![false; s];
    let mut transfer_costs = vec![0.0; s];
    let mut rotations = vec![0.0; s];
    let mut reflected = vec![false; s];
    let mut energies: Vec<Option<f64>> = vec![None; s];
    let contour = shapes[r].contour();
    points[r] = reference_samples.iter().map(|&i| contour[i]).collect();
    matched[r] = vec![true; l];
    if results.len() != blocks.len() {
        return Err(Error::Runner(format!(
            "{} results for {} transfer blocks",
            results.len(),
            blocks.len()
        )));
    }
    for (b, res) in blocks.iter().zip(results) {
        if res.len() != b.targets.len() {
            return Err(Error::Runner(format!(
                "a transfer block of {} targets returned {} results",
                b.targets.len(),
                res.len()
            )));
        }
        for (&k, t) in b.targets.iter().zip(res) {
            if t.points.len() != l || t.matched.len() != l {
                return Err(Error::Runner(format!(
                    "shape {k}: {} landmarks returned, {l} expected",
                    t.points.len()
                )));
            }
            points[k] = t.points;
            matched[k] = t.matched;
            fallback[k] = t.fallback;
            transfer_costs[k] = t.cost;
            rotations[k] = t.rotation;
            reflected[k] = t.reflected;
            energies[k] = t.energy;
        }
    }
    if params.consensus && params.matching.pose == Pose::Auto && s >= CONSENSUS_MIN_SHAPES {
        let near = consensus_outliers(&rotations, &reflected, r);
        if let Some((mean, outliers)) = near {
            let mut p = params.clone();
            p.matching.pose = Pose::Near(mean);
            let targets: Vec<(usize, &Shape)> = outliers.iter().map(|&k| (k, &shapes[k])).collect();
            let redo = transfer_block((r, &shapes[r]), &targets, &p, None)?;
            for (&k, t) in outliers.iter().zip(redo) {
                let keep = match (t.energy, energies[k]) {
                    (Some(e_near), Some(e_free)) => e_near <= CONSENSUS_TOLERANCE * e_free,
                    _ => false,
                };
                if keep && t.points.len() == l {
                    points[k] = t.points;
                    matched[k] = t.matched;
                    fallback[k] = t.fallback;
                    transfer_costs[k] = t.cost;
                    rotations[k] = t.rotation;
                    reflected[k] = t.reflected;
                }
            }
        }
    }
    let mut reference_samples = reference_samples;
    if params.unmatched == Unmatched::Drop {
        let keep: Vec<bool> = (0..l).map(|i| matched.iter().all(|m| m[i])).collect();
        let filter = |v: &mut Vec<Point>| {
            let mut it = keep.iter();
            v.retain(|_| it.next().copied().unwrap_or(false));
        };
        points.iter_mut().for_each(filter);
        for m in matched.iter_mut() {
            let mut it = keep.iter();
            m.retain(|_| it.next().copied().unwrap_or(false));
        }
        let mut it = keep.iter();
        reference_samples.retain(|_| it.next().copied().unwrap_or(false));
        if reference_samples.len() < 3 {
            return Err(Error::Degenerate(format!(
                "only {} reference samples are matched in every shape; use interpolation",
                reference_samples.len()
            )));
        }
    }
    Ok(Landmarks {
        points,
        matched,
        reference,
        reference_samples,
        cost_rows,
        costs,
        pair_counts,
        fallback,
        transfer_costs,
        rotations,
        reflected,
    })
}

/// Position on a dense, uniformly spaced closed contour at continuous index `t` (mod n).
/// Fewest shapes for a pose consensus.
const CONSENSUS_MIN_SHAPES: usize = 5;
/// The rotations agree when their mean resultant length is at least this: with a share p of a
/// pre-aligned group flipped by 180° it is 1 − 2p, so up to a quarter of the group.
const CONSENSUS_CONCENTRATION: f64 = 0.5;
/// A shape turned more than this (radians, 60°) from the group's mean rotation is re-matched.
const CONSENSUS_OFFSET: f64 = std::f64::consts::PI / 3.0;
/// The consensus match is kept when its elastic energy is at most this multiple of the free
/// match's: the outline fits about as well in the group's pose, so the outline alone does not
/// decide and the group does. Measured (groupwise human-landmark error, % of the perimeter):
/// IMM endocardium 14.9 → 8.7, 40 Momocs fishes 5.2 → 4.2, hearts unchanged (0.79); looser
/// rules (20°, 3×) reached 5.4 on IMM but turned a correctly matched, genuinely rotated hand
/// (2 of the 11 Kimia-99 hands turned by 180°: 24.6 % of √area), this rule none. `pose="fixed"`
/// stays far better on pre-aligned near-circular contours (IMM 1.5).
const CONSENSUS_TOLERANCE: f64 = 1.25;

/// The group's mean rotation and the shapes (not the reference, not mirrored) turned more than
/// [`CONSENSUS_OFFSET`] from it, when the rotations agree ([`CONSENSUS_CONCENTRATION`]).
fn consensus_outliers(
    rotations: &[f64],
    reflected: &[bool],
    reference: usize,
) -> Option<(f64, Vec<usize>)> {
    let n = rotations.len().max(1) as f64;
    let (c, s) = rotations
        .iter()
        .fold((0.0, 0.0), |(c, s), &t| (c + t.cos(), s + t.sin()));
    let (c, s) = (c / n, s / n);
    if c.hypot(s) < CONSENSUS_CONCENTRATION {
        return None;
    }
    let mean = s.atan2(c);
    let out: Vec<usize> = (0..rotations.len())
        .filter(|&k| {
            k != reference
                && !reflected[k]
                && crate::matching::pose::angle_between(rotations[k], mean) > CONSENSUS_OFFSET
        })
        .collect();
    (!out.is_empty()).then_some((mean, out))
}

fn at(contour: &[Point], t: f64) -> Point {
    let n = contour.len();
    let t = t.rem_euclid(n as f64);
    let i = (t.floor() as usize).min(n - 1);
    let f = t - i as f64;
    let p = contour[i];
    let q = contour[(i + 1) % n];
    [p[0] + f * (q[0] - p[0]), p[1] + f * (q[1] - p[1])]
}

/// Carries every sample of the reference `a` to `b` through `m`: matched samples to their
/// partners, the others by arc-length interpolation between the partners of the nearest matched
/// samples before and after them along `a`.
fn transfer(a: &MatchInput, b: &MatchInput, m: &Correspondence) -> (Vec<Point>, Vec<bool>) {
    let l = a.samples.len();
    let (na, nb) = (a.contour.len() as f64, b.contour.len() as f64);
    let mut partner: Vec<Option<usize>> = vec![None; l];
    let mut position: Vec<f64> = vec![0.0; l];
    for (&[i, j], &t) in m.pairs.iter().zip(&m.positions_b) {
        if i < l {
            partner[i] = Some(j);
            position[i] = t;
        }
    }
    let matched: Vec<bool> = partner.iter().map(Option::is_some).collect();
    let anchors: Vec<usize> = (0..l).filter(|&i| partner[i].is_some()).collect();
    let mut points = Vec::with_capacity(l);
    for i in 0..l {
        if partner[i].is_some() {
            points.push(at(&b.contour, position[i]));
            continue;
        }
        if anchors.is_empty() {
            // Nothing matched: proportional arc length from the start points.
            let t = a.samples[i] as f64 / na * nb;
            points.push(at(&b.contour, t));
            continue;
        }
        // The matched samples before (i0) and after (i1) i, cyclically.
        let pos = anchors.partition_point(|&x| x < i);
        let i1 = anchors[pos % anchors.len()];
        let i0 = anchors[(pos + anchors.len() - 1) % anchors.len()];
        let ta = |k: usize| a.samples[k] as f64;
        let span_a = (ta(i1) - ta(i0)).rem_euclid(na);
        let off_a = (ta(i) - ta(i0)).rem_euclid(na);
        let f = if span_a > 0.0 { off_a / span_a } else { 0.0 };
        let (tb0, tb1) = (position[i0], position[i1]);
        // Forward along b, or backward when b's mirror image matched.
        let dir = if m.reflected { -1.0 } else { 1.0 };
        let mut span_b = dir * (dir * (tb1 - tb0)).rem_euclid(nb);
        if i0 == i1 {
            span_b = dir * nb;
        }
        points.push(at(&b.contour, tb0 + f * span_b));
    }
    (points, matched)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn consensus_needs_agreeing_rotations_and_picks_the_turned_ones() {
        let pi = std::f64::consts::PI;
        // Pre-aligned, one flipped: the flipped one (not the reference) is the outlier.
        let rot = [0.0, 0.05, -0.04, pi, 0.02, 0.01];
        let (mean, out) = consensus_outliers(&rot, &[false; 6], 0).unwrap();
        assert!(mean.abs() < 0.1);
        assert_eq!(out, vec![3]);
        // Mirrored shapes are left alone.
        let mut refl = [false; 6];
        refl[3] = true;
        assert!(consensus_outliers(&rot, &refl, 0).is_none());
        // Arbitrary poses do not agree.
        let spread: Vec<f64> = (0..8).map(|k| k as f64 * pi / 4.0).collect();
        assert!(consensus_outliers(&spread, &[false; 8], 0).is_none());
    }
    use crate::shape::ShapeParams;
    use crate::synthetic;

    fn hands(n: usize) -> Vec<Shape> {
        synthetic::hand_family(n, 3)
            .iter()
            .map(|p| Shape::from_points(p, &ShapeParams::default()).unwrap())
            .collect()
    }

    #[test]
    fn every_shape_gets_all_landmarks_and_reference_is_itself() {
        let shapes = hands(4);
        let lm = landmark(&shapes, &GroupwiseParams::default(), None).unwrap();
        let l = lm.reference_samples.len();
        assert!(l > 10);
        assert!(lm.points.iter().all(|p| p.len() == l));
        let r = lm.reference;
        let c = shapes[r].contour();
        for (p, &i) in lm.points[r].iter().zip(&lm.reference_samples) {
            assert!(crate::geometry::dist(*p, c[i]) < 1e-12);
        }
        // Landmarks lie on their shapes' contours.
        for (k, s) in shapes.iter().enumerate() {
            let c = s.contour();
            for p in &lm.points[k] {
                let d = c
                    .iter()
                    .map(|q| crate::geometry::dist(*p, *q))
                    .fold(f64::INFINITY, f64::min);
                assert!(d < 2.0 * s.perimeter() / c.len() as f64);
            }
        }
        assert_eq!(lm.costs.len(), 16);
        assert_eq!(lm.cost_rows, vec![0, 1, 2, 3]);
        assert!((0..4).all(|i| lm.costs[i * 4 + i] == 0.0));
    }

    #[test]
    fn same_result_on_one_thread_and_many() {
        let shapes = hands(5);
        let params = GroupwiseParams::default();
        let many = landmark(&shapes, &params, None).unwrap();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let one = pool.install(|| landmark(&shapes, &params, None).unwrap());
        assert_eq!(one.reference, many.reference);
        assert_eq!(one.costs, many.costs);
        assert_eq!(one.points, many.points);
    }

    #[test]
    fn drop_keeps_only_common_samples() {
        let shapes = hands(4);
        let params = GroupwiseParams::default().with_unmatched(Unmatched::Drop);
        let lm = landmark(&shapes, &params, None).unwrap();
        assert!(lm.matched.iter().all(|m| m.iter().all(|&x| x)));
        let all = landmark(&shapes, &GroupwiseParams::default(), None).unwrap();
        assert!(lm.reference_samples.len() <= all.reference_samples.len());
    }

    #[test]
    fn progress_counts_every_match_and_cancel_stops() {
        let shapes = hands(3);
        let p = Progress::new();
        landmark(&shapes, &GroupwiseParams::default(), Some(&p)).unwrap();
        // 6 matches choose the reference, 2 transfers follow.
        assert_eq!(p.get(), (8, 8));
        let q = Progress::new();
        q.cancel();
        let e = landmark(&shapes, &GroupwiseParams::default(), Some(&q)).unwrap_err();
        assert!(matches!(e, Error::Cancelled));
    }

    #[test]
    fn baselines_use_one_count() {
        let shapes = hands(3);
        let params = GroupwiseParams::default()
            .with_matching(MatchParams::default().method(Method::ArcLength))
            .with_samples(Some(40));
        let lm = landmark(&shapes, &params, None).unwrap();
        assert_eq!(lm.reference_samples.len(), 40);
        assert!(lm.matched.iter().all(|m| m.iter().all(|&x| x)));
    }

    #[test]
    fn too_few_shapes_is_an_error() {
        let shapes = hands(1);
        assert!(landmark(&shapes, &GroupwiseParams::default(), None).is_err());
    }
}

#[cfg(test)]
mod density_tests {
    use super::*;
    use crate::shape::ShapeParams;
    use crate::synthetic;

    #[test]
    fn dense_candidates_change_where_landmarks_land() {
        let shapes: Vec<Shape> = synthetic::kidney_family(4, 5)
            .iter()
            .map(|p| Shape::from_points(p, &ShapeParams::default()).unwrap())
            .collect();
        let sparse = landmark(&shapes, &GroupwiseParams::default().with_density(1), None).unwrap();
        let dense = landmark(&shapes, &GroupwiseParams::default().with_density(8), None).unwrap();
        assert_eq!(sparse.reference, dense.reference);
        let moved = sparse
            .points
            .iter()
            .flatten()
            .zip(dense.points.iter().flatten())
            .filter(|(p, q)| crate::geometry::dist(**p, **q) > 1e-9)
            .count();
        eprintln!("moved {moved}");
        assert!(moved > 0);
    }
}

#[cfg(test)]
mod runner_tests {
    use super::*;
    use crate::shape::ShapeParams;
    use crate::synthetic;

    fn mixed(n: usize) -> Vec<Shape> {
        synthetic::hand_family(n, 4)
            .iter()
            .chain(synthetic::kidney_family(n, 4).iter())
            .map(|p| Shape::from_points(p, &ShapeParams::default()).unwrap())
            .collect()
    }

    fn sampled(candidates: usize, rounds: usize, seed: u64) -> GroupwiseParams {
        GroupwiseParams::default().with_reference(Reference::Sampled {
            candidates,
            rounds,
            seed,
        })
    }

    fn criterion(lm: &Landmarks, s: usize) -> Vec<(usize, f64)> {
        lm.cost_rows
            .iter()
            .enumerate()
            .map(|(c, &r)| {
                let v = (0..s)
                    .filter(|&j| j != r)
                    .map(|j| lm.costs[c * s + j] / lm.pair_counts[c * s + j].max(1) as f64)
                    .sum();
                (r, v)
            })
            .collect()
    }

    /// Rebuilds every shape of the block from its contour (as a remote worker does after
    /// unpickling) and computes the blocks in reverse order.
    struct Remote;

    fn rebuilt(shapes: &[Shape]) -> Vec<Shape> {
        shapes
            .iter()
            .map(|s| {
                Shape::from_contour(
                    s.contour().to_vec(),
                    s.perimeter(),
                    s.area(),
                    s.medial_params(),
                    Vec::new(),
                    0,
                )
                .unwrap()
            })
            .collect()
    }

    impl Runner for Remote {
        fn costs(&self, job: &Job<'_>, blocks: &[CostBlock]) -> Result<Vec<Vec<PairCost>>> {
            let copies = rebuilt(job.shapes);
            let mut out: Vec<Vec<PairCost>> = blocks
                .iter()
                .rev()
                .map(|b| {
                    let rows: Vec<(usize, &Shape)> =
                        b.rows.iter().map(|&i| (i, &copies[i])).collect();
                    let cols: Vec<(usize, &Shape)> =
                        b.cols.iter().map(|&i| (i, &copies[i])).collect();
                    cost_block(&rows, &cols, job.params, None).unwrap()
                })
                .collect();
            out.reverse();
            Ok(out)
        }
        fn transfers(
            &self,
            job: &Job<'_>,
            blocks: &[TransferBlock],
        ) -> Result<Vec<Vec<Transferred>>> {
            let copies = rebuilt(job.shapes);
            Ok(blocks
                .iter()
                .map(|b| {
                    let t: Vec<(usize, &Shape)> =
                        b.targets.iter().map(|&i| (i, &copies[i])).collect();
                    transfer_block((b.reference, &copies[b.reference]), &t, job.params, None)
                        .unwrap()
                })
                .collect())
        }
    }

    #[test]
    fn rebuilt_shapes_are_identical() {
        let shapes = mixed(2);
        for (a, b) in shapes.iter().zip(rebuilt(&shapes)) {
            assert_eq!(a.lfs(), b.lfs());
            assert_eq!(a.medial_axis().vertices, b.medial_axis().vertices);
            assert_eq!(
                a.gamma_samples(1.0 / 3.0).unwrap(),
                b.gamma_samples(1.0 / 3.0).unwrap()
            );
        }
    }

    #[test]
    fn runner_and_block_size_do_not_change_the_result() {
        let shapes = mixed(4);
        let base = landmark(&shapes, &GroupwiseParams::default(), None).unwrap();
        for bs in [1, 5, 64] {
            let p = GroupwiseParams::default().with_block_size(bs);
            let lm = landmark_with(&shapes, &p, None, &Remote).unwrap();
            assert_eq!(lm.points, base.points, "block size {bs}");
            assert_eq!(lm.costs, base.costs);
            assert_eq!(lm.reference, base.reference);
        }
        let sp = sampled(3, 3, 1);
        let a = landmark(&shapes, &sp, None).unwrap();
        let b = landmark_with(&shapes, &sp.clone().with_block_size(4), None, &Remote).unwrap();
        assert_eq!(a.points, b.points);
        assert_eq!(a.cost_rows, b.cost_rows);
        assert_eq!(a.costs, b.costs);
    }

    #[test]
    fn sampled_rows_are_exact_rows_and_pick_their_best() {
        let shapes = mixed(4);
        let s = shapes.len();
        let exact = landmark(
            &shapes,
            &GroupwiseParams::default().with_reference(Reference::Exact),
            None,
        )
        .unwrap();
        assert_eq!(exact.cost_rows, (0..s).collect::<Vec<_>>());
        for seed in 0..4 {
            let lm = landmark(&shapes, &sampled(2, 3, seed), None).unwrap();
            assert!(lm.cost_rows.len() >= 2 && lm.cost_rows.len() <= 6);
            assert!(lm.cost_rows.windows(2).all(|w| w[0] < w[1]));
            for (c, &r) in lm.cost_rows.iter().enumerate() {
                assert_eq!(
                    lm.costs[c * s..(c + 1) * s],
                    exact.costs[r * s..(r + 1) * s]
                );
            }
            let crit = criterion(&lm, s);
            let best = crit
                .iter()
                .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
                .unwrap();
            assert_eq!(best.0, lm.reference);
        }
        let all = landmark(&shapes, &sampled(s, 1, 9), None).unwrap();
        assert_eq!(all.reference, exact.reference);
        assert_eq!(all.points, exact.points);
    }

    #[test]
    fn seeded_sample_is_distinct_sorted_and_seeded() {
        let a = seeded_sample(100, 10, 3);
        assert_eq!(a.len(), 10);
        assert!(a.windows(2).all(|w| w[0] < w[1]));
        assert!(a.iter().all(|&i| i < 100));
        assert_eq!(a, seeded_sample(100, 10, 3));
        assert_ne!(a, seeded_sample(100, 10, 4));
        assert_eq!(seeded_sample(5, 10, 0), vec![0, 1, 2, 3, 4]);
        // Roughly uniform: every index is drawn about equally often over many seeds.
        let mut hits = [0usize; 20];
        for seed in 0..2000 {
            for i in seeded_sample(20, 5, seed) {
                hits[i] += 1;
            }
        }
        assert!(hits.iter().all(|&h| (350..650).contains(&h)), "{hits:?}");
    }

    #[test]
    fn auto_switches_above_the_limit() {
        assert_eq!(Reference::Auto.resolve(AUTO_EXACT_LIMIT), Reference::Exact);
        assert_eq!(
            Reference::Auto.resolve(AUTO_EXACT_LIMIT + 1),
            Reference::SAMPLED
        );
        assert_eq!(Reference::Exact.resolve(10_000), Reference::Exact);
    }

    #[test]
    fn bad_parameters_are_named() {
        let shapes = mixed(2);
        for (p, name) in [
            (sampled(0, 1, 0), "candidates"),
            (sampled(1, 0, 0), "rounds"),
            (GroupwiseParams::default().with_block_size(0), "block_size"),
            (GroupwiseParams::default().with_density(0), "density"),
        ] {
            let e = landmark(&shapes, &p, None).unwrap_err();
            assert!(
                matches!(e, Error::InvalidParameter { name: n, .. } if n == name),
                "{e}"
            );
        }
    }

    #[test]
    fn progress_counts_matches_and_transfers() {
        let shapes = mixed(2);
        let s = shapes.len();
        let p = Progress::new();
        let lm = landmark(&shapes, &sampled(2, 2, 0), Some(&p)).unwrap();
        let planned = lm.cost_rows.len() * (s - 1) + (s - 1);
        assert_eq!(p.get(), (planned, planned));
    }
}
