//! Test oracle of the sampling stage: the original O(n a + n k log k) γ-sampling, kept to check
//! [`gamma_sample`](super::gamma_sample) against. It shares the argument checks with it.

use crate::error::{Error, Result};
use crate::geometry::{cumulative_arclength, dist2, perimeter, Point};

use super::{canonical_point, check_gamma_input, max_gap};

/// The original O(n a + n k log k) implementation, kept to check [`gamma_sample`] against.
pub(super) fn gamma_sample_reference(
    contour: &[Point],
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

    if (0..n).any(|q| len[q] == n) {
        // One sample covers everything: the covering candidate nearest after the canonical point.
        let best = (0..n)
            .filter(|&q| len[q] == n)
            .min_by_key(|&q| offset(q))
            .unwrap_or(0);
        return Ok(vec![best]);
    }

    // Farthest reach table over unrolled positions 0..2n: reach[x] = (end, q) of the arc with the
    // largest end among arcs (in any unrolled copy) that start at or before x.
    let key = |q: usize| {
        // tie-break between arcs with equal ends: longer first, then the more centred candidate
        let centre_off = (2 * ((q + n - start[q]) % n)).abs_diff(len[q] - 1);
        (
            len[q],
            std::cmp::Reverse(centre_off),
            std::cmp::Reverse((q + n - start[q]) % n),
        )
    };
    let mut at: Vec<Option<(isize, usize)>> = vec![None; 2 * n];
    let better = |slot: &mut Option<(isize, usize)>, end: isize, q: usize| match slot {
        Some((e, p)) if *e > end || (*e == end && key(*p) >= key(q)) => {}
        _ => *slot = Some((end, q)),
    };
    for q in 0..n {
        for copy in [-1isize, 0, 1] {
            let st = start[q] as isize + copy * n as isize;
            let end = st + len[q] as isize - 1;
            if end < 0 || st >= 2 * n as isize {
                continue;
            }
            let pos = st.max(0) as usize;
            better(&mut at[pos], end, q);
        }
    }
    let mut reach: Vec<(isize, usize)> = Vec::with_capacity(2 * n);
    let mut cur: Option<(isize, usize)> = None;
    for slot in at {
        if let Some((e, q)) = slot {
            better(&mut cur, e, q);
        }
        // every point is covered by its own arc, so cur is Some and reaches x
        reach.push(cur.unwrap_or((isize::MIN, 0)));
    }

    let mut best: Option<(Vec<usize>, f64)> = None;
    let mut chosen = Vec::new();
    for q0 in 0..n {
        chosen.clear();
        chosen.push(q0);
        let target = (start[q0] + n - 1) as isize;
        let mut last = (start[q0] + len[q0] - 1) as isize;
        let limit = best.as_ref().map_or(usize::MAX, |b| b.0.len());
        let mut ok = true;
        while last < target {
            let x = (last + 1) as usize;
            let (e, q) = reach[x];
            if e <= last || chosen.len() >= limit {
                ok = false;
                break;
            }
            chosen.push(q);
            last = e;
        }
        if !ok {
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
