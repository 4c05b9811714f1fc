//! The cost matrix: the samples and inputs of each shape, the matches of a [`CostBlock`], and the
//! table of cost rows that the reference is chosen from.

use rayon::prelude::*;

use super::{CostBlock, GroupwiseParams, Job, PairCost, Progress, Runner};
use crate::error::{Error, Result};
use crate::matching::{match_inputs_with, turnable_for, MatchInput};
use crate::shape::Shape;

/// The samples `method` puts in correspondence on one shape.
pub(super) fn samples_for(shape: &Shape, params: &GroupwiseParams) -> Result<Vec<usize>> {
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

pub(super) fn match_input_for(
    index: usize,
    shape: &Shape,
    params: &GroupwiseParams,
) -> Result<MatchInput> {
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
/// |rows| · |cols| matches on rayon's threads; memory O((|rows| + |cols|) · n · bins), and
/// O(n · r) per column in flight for its table (r [`REFERENCE_POINTS`](crate::REFERENCE_POINTS)).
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
    let cost_params = params
        .matching
        .clone()
        .with_refine(false)
        .with_pose_candidates(1);
    // Column by column: a column's descriptors for any rotation ([`turnable_for`]) are most of
    // a one-candidate match, so they are built once for all its rows, and dropped with the
    // column (a table is a few times its descriptors' memory).
    let by_column: Vec<Vec<PairCost>> = (0..cols.len())
        .into_par_iter()
        .map(|b| {
            if progress.is_some_and(Progress::cancelled) {
                return Err(Error::Cancelled);
            }
            let column = cols[b].0;
            let table = turnable_for(&ci[b], &cost_params).map_err(|e| e.in_shape(column, None))?;
            (0..rows.len())
                .into_par_iter()
                .map(|a| {
                    if rows[a].0 == column {
                        return Ok((0.0, 0));
                    }
                    if progress.is_some_and(Progress::cancelled) {
                        return Err(Error::Cancelled);
                    }
                    let m = match_inputs_with(&ri[a], &ci[b], [None, table.as_ref()], &cost_params)
                        .map_err(|e| e.in_shape(column, None))?;
                    if let Some(p) = progress {
                        p.advance(1);
                    }
                    Ok((m.cost, m.pairs.len()))
                })
                .collect()
        })
        .collect::<Result<_>>()?;
    // Row-major, as the block's result is laid out.
    Ok((0..rows.len() * cols.len())
        .map(|k| by_column[k % cols.len()][k / cols.len()])
        .collect())
}

/// The cost rows computed so far, in the order they were computed.
pub(super) struct CostTable {
    s: usize,
    pub(super) rows: Vec<usize>,
    costs: Vec<f64>,
    counts: Vec<usize>,
    /// Summed mean cost of each computed row (the reference criterion).
    criterion: Vec<f64>,
}

impl CostTable {
    pub(super) fn new(s: usize) -> CostTable {
        CostTable {
            s,
            rows: Vec::new(),
            costs: Vec::new(),
            counts: Vec::new(),
            criterion: Vec::new(),
        }
    }

    /// Computes the rows `new` (against all S columns) through `runner`.
    pub(super) fn add(&mut self, new: &[usize], job: &Job<'_>, runner: &dyn Runner) -> Result<()> {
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
    pub(super) fn best(&self) -> Option<usize> {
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
    pub(super) fn nearest(&self, slot: usize, k: usize) -> Vec<usize> {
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
    pub(super) fn into_sorted(self) -> (Vec<usize>, Vec<f64>, Vec<usize>) {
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
