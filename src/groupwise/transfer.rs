//! The final transfer: the reference's samples carried to every other shape.

use rayon::prelude::*;

use super::cost::match_input_for;
use super::{GroupwiseParams, Progress, Transferred};
use crate::error::{Error, Result};
use crate::geometry::Point;
use crate::matching::refine::point_at;
use crate::matching::{match_inputs_with, Correspondence, MatchInput, Method};
use crate::shape::Shape;

/// The final transfers of one [`TransferBlock`](super::TransferBlock): the reference's samples
/// carried to each target (see the module docs for the dense candidates), in the order of
/// `targets`.
///
/// # Errors
/// As [`cost_block`](super::cost_block).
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
    // The mirror check (quality flags): a target that is the reference's mirror image.
    let matching = params.matching.clone().with_mirror_check(true);
    let dense = params.matching.method == Method::Medial && params.density > 1;
    targets
        .par_iter()
        .map(|&(k, shape)| {
            if progress.is_some_and(Progress::cancelled) {
                return Err(Error::Cancelled);
            }
            // A turned target's own descriptors are binned from the table its pose search
            // turns it with (as in `match_shapes`).
            let (target, table) = if dense {
                let n = params.density.saturating_mul(l).min(shape.contour().len());
                shape
                    .even_samples(n)
                    .and_then(|c| {
                        shape.match_input_with_table(
                            c,
                            &params.matching.shape_context,
                            params.matching.turns_b(),
                        )
                    })
                    .map_err(|e| e.in_shape(k, None))?
            } else {
                (match_input_for(k, shape, params)?, None)
            };
            let m = match_inputs_with(&ref_in, &target, [None, table.as_ref()], &matching)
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
                pose_margin: m.pose_margin,
                mirror_margin: m.mirror_margin,
            })
        })
        .collect()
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
            points.push(point_at(&b.contour, position[i]));
            continue;
        }
        if anchors.is_empty() {
            // Nothing matched: proportional arc length from the start points.
            let t = a.samples[i] as f64 / na * nb;
            points.push(point_at(&b.contour, t));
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
        points.push(point_at(&b.contour, tb0 + f * span_b));
    }
    (points, matched)
}
