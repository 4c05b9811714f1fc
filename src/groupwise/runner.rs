//! Where the matches run: the blocks of work, the [`Runner`] trait and the in-process [`Local`].

use super::cost::cost_block;
use super::transfer::transfer_block;
use super::{GroupwiseParams, Progress};
use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::shape::Shape;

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
    /// Whether the match used the whole-contour fallback
    /// ([`Correspondence::fallback`](crate::matching::Correspondence::fallback)).
    pub fallback: bool,
    /// Mean χ² per pair of the reference → target match.
    pub cost: f64,
    /// The rotation (radians) that brought the target into the reference's frame
    /// ([`Correspondence::rotation`](crate::matching::Correspondence::rotation)).
    pub rotation: f64,
    /// Whether the target's mirror image matched
    /// ([`Correspondence::reflected`](crate::matching::Correspondence::reflected)).
    pub reflected: bool,
    /// The match's elastic energy
    /// ([`Correspondence::energy`](crate::matching::Correspondence::energy)).
    pub energy: Option<f64>,
    /// How sure the match's pose is
    /// ([`Correspondence::pose_margin`](crate::matching::Correspondence::pose_margin)).
    pub pose_margin: Option<f64>,
    /// How the target's mirror image fits
    /// ([`Correspondence::mirror_margin`](crate::matching::Correspondence::mirror_margin)).
    pub mirror_margin: Option<f64>,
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

/// Computes the blocks of matches of a [`landmark_with`](super::landmark_with) run.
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
