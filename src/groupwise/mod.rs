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
//! - Poses: every match estimates the pose of its second shape
//!   ([`Pose::Auto`](crate::matching::Pose::Auto)). The S² (or sampled) cost-table matches take it
//!   from the Procrustes scan alone (one candidate): they
//!   only rank the shapes as references. The S − 1 final transfers run the full pose search
//!   and the elastic refinement ([`crate::matching`]).
//! - Pose consensus
//!   ([`GroupwiseParams::consensus`], with [`Pose::Auto`](crate::matching::Pose::Auto)): a
//!   near-circular or 2-fold outline does not fix its own rotation, so a shape of a pre-aligned
//!   group can be
//!   matched turned. When the estimated rotations agree (mean resultant length ≥ 0.5, S ≥ 5),
//!   every shape turned more than 60° from the group's mean rotation is matched again near it
//!   ([`Pose::Near`](crate::matching::Pose::Near)), and that match is kept when its elastic energy
//!   is at most 1.25 times the free match's. It depends on rotations relative to the reference
//!   only, so results stay
//!   invariant to the poses of the inputs wherever their outlines decide.
//! - Where the work runs ([`Runner`]): the matches are cut into [`CostBlock`]s and
//!   [`TransferBlock`]s of about [`GroupwiseParams::block_size`] matches. [`Local`] runs them here,
//!   one block at a time, each on all of rayon's threads; the Python layer has a runner that sends
//!   them to a `concurrent.futures.Executor` (a process pool, a Dask cluster). A block's result
//!   is a pure function of its shapes and the parameters ([`cost_block`], [`transfer_block`]),
//!   and the results are placed by index before anything is summed, so the output is
//!   bit-identical whatever the runner, the block size or the thread count.

mod consensus;
mod cost;
mod landmark;
mod params;
mod progress;
mod reference;
mod runner;
mod transfer;
mod unmatched;

#[cfg(test)]
mod density_tests;
#[cfg(test)]
mod runner_tests;
#[cfg(test)]
mod tests;

pub use cost::{cost_block, resolve};
pub use landmark::{landmark, landmark_with, Landmarks};
pub use params::GroupwiseParams;
pub use progress::Progress;
pub use reference::{Reference, AUTO_EXACT_LIMIT};
pub use runner::{CostBlock, Job, Local, PairCost, Runner, TransferBlock, Transferred};
pub use transfer::transfer_block;
pub use unmatched::Unmatched;
