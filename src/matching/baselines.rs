//! The baselines: [`Method::ShapeContext`](super::Method::ShapeContext) (one global assignment) and
//! [`Method::ArcLength`](super::Method::ArcLength) (proportional positions, best shift).

use super::{Correspondence, MatchInput};
use crate::assign::lapjv;
use crate::descriptor::chi2_matrix;
use crate::error::Result;

/// [`Method::ShapeContext`]: one global linear assignment of the samples on their χ² matrix.
pub(super) fn shape_context(
    a: &MatchInput,
    b: &MatchInput,
    out: &mut Correspondence,
) -> Result<()> {
    let (na, nb) = (a.samples.len(), b.samples.len());
    let m = chi2_matrix(&a.descriptors, &b.descriptors);
    out.pairs = lapjv(&m, na, nb)?.pairs();
    Ok(())
}

/// The input with fewer samples (`a` on a tie), the other, and whether the first is `a`.
pub(super) fn short_long<'a>(
    a: &'a MatchInput,
    b: &'a MatchInput,
) -> (&'a MatchInput, &'a MatchInput, bool) {
    if a.samples.len() <= b.samples.len() {
        (a, b, true)
    } else {
        (b, a, false)
    }
}

/// Full χ² matrix between the descriptors of the shape with fewer samples (rows) and the other
/// ([`short_long`]); returns `(matrix, a_is_short)`.
pub(super) fn short_long_matrix(a: &MatchInput, b: &MatchInput) -> (Vec<f64>, bool) {
    let (short, long, a_short) = short_long(a, b);
    (chi2_matrix(&short.descriptors, &long.descriptors), a_short)
}

/// [`Method::ArcLength`]: the samples of the shape with fewer samples at their proportional
/// arc-length positions on the other, with the cyclic shift of least summed χ².
pub(super) fn arc_length(a: &MatchInput, b: &MatchInput, out: &mut Correspondence) {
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
