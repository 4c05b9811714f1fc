//! Test oracle of the sampling stage: the original O(n a + n k log k) γ-sampling, kept to check
//! [`gamma_sample`](super::gamma_sample) against: it checks the arcs (found by a plain walk) and
//! the greedy cover (every start tried, no binary lifting), and shares the rest with it: the
//! argument checks, the single-sample case and the farthest-reach table.

use crate::contour::Contour;
use crate::error::{Error, Result};
use crate::geometry::{cumulative_arclength, dist2, perimeter};

use super::{canonical_point, check_gamma_input, greedy_cover, max_gap, reach_table, single_cover};

/// The original O(n a + n k log k) implementation, kept to check [`gamma_sample`] against.
pub(super) fn gamma_sample_reference(
    contour: &Contour,
    lfs: &[f64],
    gamma: f64,
) -> Result<Vec<usize>> {
    check_gamma_input(contour, lfs, gamma)?;
    let n = contour.len();
    // Arcs: start (in 0..n) and length (number of points, <= n) for each candidate q.
    let mut start = vec![0usize; n];
    let mut len = vec![0usize; n];
    for q in 0..n {
        let r2 = (gamma * lfs[q]).powi(2);
        let mut f = 0;
        while f + 1 < n && dist2(contour[(q + f + 1) % n], contour[q]) <= r2 {
            f += 1;
        }
        let mut b = 0;
        while b + 1 + f < n && dist2(contour[(q + n - b - 1) % n], contour[q]) <= r2 {
            b += 1;
        }
        start[q] = (q + n - b) % n;
        len[q] = (f + b + 1).min(n);
    }
    let s = cumulative_arclength(contour);
    let total = perimeter(contour);
    let canon = canonical_point(contour);
    let offset = |q: usize| (q + n - canon) % n;

    if let Some(best) = single_cover(&len, offset) {
        // One sample covers everything.
        return Ok(vec![best]);
    }

    let reach = reach_table(&start, &len);

    let mut best: Option<(Vec<usize>, f64)> = None;
    let mut chosen = Vec::new();
    for q0 in 0..n {
        let limit = best.as_ref().map_or(usize::MAX, |b| b.0.len());
        if !greedy_cover(q0, &start, &len, &reach, limit, &mut chosen) {
            continue;
        }
        let mut cand = chosen.clone();
        cand.sort_unstable();
        cand.dedup();
        let gap = max_gap(&cand, &s, total);
        let replace = match &best {
            None => true,
            Some((b, bgap)) => {
                if cand.len() != b.len() {
                    cand.len() < b.len()
                } else if (gap - bgap).abs() > 1e-9 * total {
                    gap < *bgap
                } else {
                    let mut ko: Vec<usize> = cand.iter().map(|&q| offset(q)).collect();
                    let mut kb: Vec<usize> = b.iter().map(|&q| offset(q)).collect();
                    ko.sort_unstable();
                    kb.sort_unstable();
                    ko < kb
                }
            }
        };
        if replace {
            best = Some((cand, gap));
        }
    }
    best.map(|b| b.0)
        .ok_or_else(|| Error::Degenerate("no gamma-sample found".into()))
}
