//! Pose consensus (see the module docs): shapes turned against an agreeing group are re-matched
//! near the group's rotation.

use super::transfer::transfer_block;
use super::{GroupwiseParams, Transferred};
use crate::error::Result;
use crate::matching::Pose;
use crate::shape::Shape;

/// Fewest shapes for a pose consensus.
const CONSENSUS_MIN_SHAPES: usize = 5;
/// The rotations agree when their mean resultant length is at least this: with a share p of a
/// pre-aligned group flipped by 180° it is 1 − 2p, so up to a quarter of the group.
pub const CONSENSUS_CONCENTRATION: f64 = 0.5;
/// A shape turned more than this (degrees) from the group's mean rotation is re-matched.
pub const CONSENSUS_OFFSET_DEGREES: f64 = 60.0;
/// The consensus match is kept when its elastic energy is at most this multiple of the free
/// match's: the outline fits about as well in the group's pose, so the outline alone does not
/// decide and the group does. Measured (groupwise human-landmark error, % of the perimeter):
/// IMM endocardium 14.9 → 8.7, 40 Momocs fishes 5.2 → 4.2, hearts unchanged (0.79); looser
/// rules (20°, 3×) reached 5.4 on IMM but turned a correctly matched, genuinely rotated hand
/// (2 of the 11 Kimia-99 hands turned by 180°: 24.6 % of √area), this rule none. `pose="fixed"`
/// stays far better on pre-aligned near-circular contours (IMM 1.5).
const CONSENSUS_TOLERANCE: f64 = 1.25;

/// The group's mean rotation and the shapes (not the reference) turned more than
/// [`CONSENSUS_OFFSET_DEGREES`] from it, when the rotations agree ([`CONSENSUS_CONCENTRATION`]). A
/// mirrored shape's rotation (after its mirroring, x → −x) is that of its unmirrored partner
/// in a pre-aligned group, so mirrored shapes are counted and re-matched alike (mirrored
/// again, or not, near the group's rotation: [`Pose::Near`] with `reflection`).
pub(super) fn consensus_outliers(rotations: &[f64], reference: usize) -> Option<(f64, Vec<usize>)> {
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
                && crate::matching::pose::angle_between(rotations[k], mean)
                    > CONSENSUS_OFFSET_DEGREES.to_radians()
        })
        .collect();
    (!out.is_empty()).then_some((mean, out))
}

/// With [`GroupwiseParams::consensus`] (and [`Pose::Auto`], at least [`CONSENSUS_MIN_SHAPES`]
/// shapes): the shapes turned against an agreeing group, re-matched to the reference `r` near
/// the group's rotation, as `(shape, transfer)` for those whose consensus match is kept (elastic
/// energy at most [`CONSENSUS_TOLERANCE`] times the free match's, `l` landmarks), in increasing
/// order of the shape; and `(shape, that energy over the free match's)` for every shape
/// re-matched where both energies are defined, kept or not.
///
/// # Errors
/// The errors of [`transfer_block`].
pub(super) fn rematch(
    shapes: &[Shape],
    r: usize,
    params: &GroupwiseParams,
    rotations: &[f64],
    energies: &[Option<f64>],
    l: usize,
) -> Result<Rematched> {
    let s = shapes.len();
    let mut kept = Vec::new();
    let mut ratios = Vec::new();
    if params.consensus && params.matching.pose == Pose::Auto && s >= CONSENSUS_MIN_SHAPES {
        let near = consensus_outliers(rotations, r);
        if let Some((mean, outliers)) = near {
            let mut p = params.clone();
            p.matching.pose = Pose::Near(mean);
            let targets: Vec<(usize, &Shape)> = outliers.iter().map(|&k| (k, &shapes[k])).collect();
            let redo = transfer_block((r, &shapes[r]), &targets, &p, None)?;
            for (&k, t) in outliers.iter().zip(redo) {
                let ratio = match (t.energy, energies[k]) {
                    (Some(e_near), Some(e_free)) if e_free > 0.0 => Some(e_near / e_free),
                    (Some(e_near), Some(_)) => Some(if e_near > 0.0 { f64::INFINITY } else { 1.0 }),
                    _ => None,
                };
                if let Some(x) = ratio {
                    ratios.push((k, x));
                }
                let keep = ratio.is_some_and(|x| x <= CONSENSUS_TOLERANCE);
                if keep && t.points.len() == l {
                    kept.push((k, t));
                }
            }
        }
    }
    Ok((kept, ratios))
}

/// [`rematch`]'s result: the kept consensus transfers, and every re-matched shape's energy
/// ratio (consensus over free).
type Rematched = (Vec<(usize, Transferred)>, Vec<(usize, f64)>);
