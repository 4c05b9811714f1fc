//! The consecutive assignment: the banded dynamic programme of each segment.

/// Buffers of [`consecutive_assignment`], reused across segments.
#[derive(Default)]
pub(super) struct DpBuffers {
    d: Vec<f64>,
    take: Vec<bool>,
}

/// Consecutive assignment: each of `m` short-side elements gets a distinct long-side index among
/// `0..n` (m <= n), strictly increasing, minimising `Σ cost(i, j_i)`. Returns the total and the
/// chosen `j_i`. Ties prefer skipping later long-side elements (matches go to earlier ones).
///
/// O(m·(n−m+1)) time: `D[i][j]` (best for the first i short and first j long elements) is only
/// feasible for `i <= j <= n − m + i`, stored as a band of width `n − m + 1`.
pub(super) fn consecutive_assignment(
    m: usize,
    n: usize,
    mut cost: impl FnMut(usize, usize) -> f64,
    buf: &mut DpBuffers,
) -> (f64, Vec<usize>) {
    if m == 0 || m > n {
        return (0.0, Vec::new());
    }
    let w = n - m + 1;
    buf.d.clear();
    buf.d.resize((m + 1) * w, 0.0);
    buf.take.clear();
    buf.take.resize((m + 1) * w, false);
    let (d, take) = (&mut buf.d, &mut buf.take);
    for i in 1..=m {
        for t in 0..w {
            let matched = d[(i - 1) * w + t] + cost(i - 1, i - 1 + t);
            let skip = if t > 0 {
                d[i * w + t - 1]
            } else {
                f64::INFINITY
            };
            if skip <= matched {
                d[i * w + t] = skip;
            } else {
                d[i * w + t] = matched;
                take[i * w + t] = true;
            }
        }
    }
    let total = d[m * w + w - 1];
    let mut chosen = vec![0; m];
    let (mut i, mut t) = (m, w - 1);
    while i > 0 {
        if take[i * w + t] {
            chosen[i - 1] = i - 1 + t;
            i -= 1;
        } else {
            t -= 1;
        }
    }
    (total, chosen)
}
