//! [`landmark`] and [`landmark_with`]: the stages of a run in order, and their result
//! [`Landmarks`].

use super::cost::{resolve, samples_for};
use super::{consensus, reference, unmatched};
use super::{GroupwiseParams, Job, Local, Progress, Runner, TransferBlock, Transferred, Unmatched};
use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::shape::Shape;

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
    /// The shapes whose cost rows were computed, increasing: all S for
    /// [`Reference::Exact`](super::Reference::Exact), the candidates tried for
    /// [`Reference::Sampled`](super::Reference::Sampled).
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
    /// Per shape: how sure the pose of its transfer match is
    /// ([`Correspondence::pose_margin`](crate::matching::Correspondence::pose_margin)); `None` on
    /// the reference, for a shape the pose consensus re-matched near the group's rotation, and
    /// where the match has none.
    pub pose_margins: Vec<Option<f64>>,
    /// Per shape: the elastic energy of its transfer match
    /// ([`Correspondence::energy`](crate::matching::Correspondence::energy)); `None` on the
    /// reference and where the match has none.
    pub energies: Vec<Option<f64>>,
    /// Per shape: how its mirror image fits the reference, from its free transfer match (the
    /// mirror check, [`Correspondence::mirror_margin`](crate::matching::Correspondence::mirror_margin));
    /// `None` on the reference, with `reflection` or a fixed pose, and where the match has none.
    pub mirror_margins: Vec<Option<f64>>,
    /// Per shape the pose consensus re-matched near the group's rotation
    /// ([`GroupwiseParams::consensus`](super::GroupwiseParams::consensus)): that match's elastic
    /// energy over its free match's (kept when at most 1.25); `None` for the shapes it did not
    /// try (the reference, mirrored shapes, shapes within 60° of an agreeing group, every shape
    /// of a group whose rotations do not agree) and where an energy is undefined.
    pub consensus_ratios: Vec<Option<f64>>,
    /// Row-major C × S number of corresponding pairs of each match.
    pub pair_counts: Vec<usize>,
}

/// Groupwise landmarks of `shapes` (see the module docs), computed here on rayon's threads.
///
/// # Errors
/// [`Error::InvalidInput`] for fewer than 2 shapes, [`Error::InvalidParameter`] for bad
/// parameters, [`Error::InShape`] naming the shape whose samples or descriptors fail,
/// [`Error::Cancelled`] when `progress` was cancelled.
///
/// # Runtime
/// [`Reference::Exact`](super::Reference::Exact): S² − S matches (each O(n²) for n samples) and
/// O(S²) memory for the costs; [`Reference::Sampled`](super::Reference::Sampled): at most
/// `rounds · candidates · (S − 1)` matches and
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
            "groupwise landmarking needs at least 2 usable shapes, got {s}"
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
    let table = reference::cost_rows(s, &job, runner)?;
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
    if results.len() != blocks.len() {
        return Err(Error::Runner(format!(
            "{} results for {} transfer blocks",
            results.len(),
            blocks.len()
        )));
    }
    // Each target's transfer, in shape order (None on the reference).
    let mut done: Vec<Option<Transferred>> = (0..s).map(|_| None).collect();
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
            done[k] = Some(t);
        }
    }
    let rotations = per_shape(&done, |t| t.rotation, 0.0);
    let energies = per_shape(&done, |t| t.energy, None);
    let (near, tried) = consensus::rematch(shapes, r, &params, &rotations, &energies, l)?;
    let mut consensus_ratios = vec![None; s];
    for (k, ratio) in tried {
        consensus_ratios[k] = Some(ratio);
    }
    for (k, mut t) in near {
        // Placed at the group's pose, not chosen among candidates; the mirror check of the
        // free match stands (the consensus match screens no mirror).
        t.pose_margin = None;
        t.mirror_margin = done[k].as_ref().and_then(|f| f.mirror_margin);
        done[k] = Some(t);
    }
    let rotations = per_shape(&done, |t| t.rotation, 0.0);
    let reflected = per_shape(&done, |t| t.reflected, false);
    let transfer_costs = per_shape(&done, |t| t.cost, 0.0);
    let fallback = per_shape(&done, |t| t.fallback, false);
    let pose_margins = per_shape(&done, |t| t.pose_margin, None);
    let energies = per_shape(&done, |t| t.energy, None);
    let mirror_margins = per_shape(&done, |t| t.mirror_margin, None);
    let contour = shapes[r].contour();
    let (mut points, mut matched): (Vec<Vec<Point>>, Vec<Vec<bool>>) = done
        .into_iter()
        .map(|t| t.map_or_else(|| (Vec::new(), Vec::new()), |t| (t.points, t.matched)))
        .unzip();
    points[r] = reference_samples.iter().map(|&i| contour[i]).collect();
    matched[r] = vec![true; l];
    let mut reference_samples = reference_samples;
    if params.unmatched == Unmatched::Drop {
        unmatched::keep_matched_everywhere(&mut points, &mut matched, &mut reference_samples)?;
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
        pose_margins,
        energies,
        mirror_margins,
        consensus_ratios,
    })
}

/// One field of every shape's transfer, `default` on the reference (which has none).
fn per_shape<T: Copy>(
    done: &[Option<Transferred>],
    f: impl Fn(&Transferred) -> T,
    default: T,
) -> Vec<T> {
    done.iter()
        .map(|t| t.as_ref().map_or(default, &f))
        .collect()
}
