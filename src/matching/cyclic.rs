//! The cyclic consecutive assignment of the whole-contour fallback (divide and conquer over the
//! starts, Maes 1990).

/// The best cyclic consecutive assignment of the `ns` short-side samples to the `nl >= ns`
/// long-side ones, `m` the row-major ns × nl cost matrix: short 0 goes to some long `s`, shorts
/// `1..ns` to strictly increasing positions after it, at most one turn around the long side.
/// Returns `(s, cost of shorts 1.., their positions j as offsets after s + 1)` for the first `s`
/// of least total cost — what running
/// [`consecutive_assignment`](super::consecutive::consecutive_assignment) from every start gives.
///
/// Divide and conquer over the starts (Maes, "On a cyclic string-to-string correction problem",
/// IPL 1990): the optimal paths of two starts s1 < s2 do not cross (two crossing monotone paths
/// share a cell and can swap tails), and the tie rule (leftmost path) picks such non-crossing
/// ones. So the path of a start between s1 and s2 lies between theirs, and the programme of each
/// start runs only on that strip. O(ns · nl · log nl) instead of O(ns · nl · (nl − ns + 1)).
/// With floating-point costs a near-tie within rounding can, in principle, let two optimal
/// paths cross; the result is then still a valid assignment whose cost is optimal up to that
/// rounding.
pub(super) fn cyclic_assignment(
    m: &[f64],
    ns: usize,
    nl: usize,
) -> Option<(usize, f64, Vec<usize>)> {
    if ns == 0 || ns > nl {
        return None;
    }
    // Paths in unrolled long coordinates: path[s][i - 1] = position of short i (i >= 1), in
    // (s, s + nl).
    let mut paths: Vec<Option<Vec<usize>>> = vec![None; nl + 1];
    let mut totals = vec![f64::INFINITY; nl];
    let mut costs = vec![0.0; nl];
    let mut dp = BoundedDp::default();
    let free = vec![(0, usize::MAX); ns.saturating_sub(1)];
    let (c0, p0) = dp.solve(m, ns, nl, 0, &free);
    totals[0] = m[0] + c0;
    costs[0] = c0;
    paths[nl] = Some(p0.iter().map(|&p| p + nl).collect());
    paths[0] = Some(p0);
    // Explicit stack of (lo, hi) start intervals whose ends are solved.
    let mut stack = vec![(0usize, nl)];
    let mut bounds = Vec::with_capacity(ns);
    while let Some((lo, hi)) = stack.pop() {
        if hi - lo < 2 {
            continue;
        }
        let mid = lo + (hi - lo) / 2;
        bounds.clear();
        if let (Some(pl), Some(ph)) = (&paths[lo], &paths[hi]) {
            bounds.extend(pl.iter().zip(ph).map(|(&l, &h)| (l, h)));
        }
        let (c, p) = dp.solve(m, ns, nl, mid, &bounds);
        totals[mid] = m[mid] + c;
        costs[mid] = c;
        paths[mid] = Some(p);
        stack.push((mid, hi));
        stack.push((lo, mid));
    }
    let mut best = 0;
    for s in 1..nl {
        if totals[s] < totals[best] {
            best = s;
        }
    }
    let path = paths[best].take()?;
    let chosen = path.iter().map(|&p| p - (best + 1)).collect();
    Some((best, costs[best], chosen))
}

/// Buffers of [`BoundedDp::solve`].
#[derive(Default)]
struct BoundedDp {
    /// Per short i (1-based row i - 1): first feasible position and offset into `d`/`take`.
    rows: Vec<(usize, usize, usize)>,
    d: Vec<f64>,
    take: Vec<bool>,
}

impl BoundedDp {
    /// The consecutive assignment of shorts `1..ns` for start `s` (short 0 at long `s`), each
    /// short `i` restricted to unrolled positions `bounds[i - 1]` (inclusive) as well as to
    /// `(s, s + nl)`. Same recurrence and tie rule as
    /// [`consecutive_assignment`](super::consecutive::consecutive_assignment)
    /// (ties skip, so matches go to earlier positions). Returns the cost and the positions.
    fn solve(
        &mut self,
        m: &[f64],
        ns: usize,
        nl: usize,
        s: usize,
        bounds: &[(usize, usize)],
    ) -> (f64, Vec<usize>) {
        let k = ns - 1; // shorts to place
        if k == 0 {
            return (0.0, Vec::new());
        }
        self.rows.clear();
        let mut size = 0;
        let mut prev_lo = s;
        for i in 1..=k {
            let (bl, bh) = bounds.get(i - 1).copied().unwrap_or((0, usize::MAX));
            let lo = (s + i).max(bl).max(prev_lo + 1);
            let hi = (s + nl - ns + i).min(bh);
            let hi = hi.max(lo); // bounds from valid paths never cross; guard anyway
            self.rows.push((lo, hi, size));
            size += hi - lo + 1;
            prev_lo = lo;
        }
        self.d.clear();
        self.d.resize(size, f64::INFINITY);
        self.take.clear();
        self.take.resize(size, false);
        let cost = |i: usize, p: usize| m[i * nl + p % nl];
        for r in 0..k {
            let (lo, hi, off) = self.rows[r];
            let i = r + 1;
            for p in lo..=hi {
                // Best for shorts 1..i-1 with the last at or before p - 1.
                let before = if r == 0 {
                    if p > s {
                        0.0
                    } else {
                        f64::INFINITY
                    }
                } else {
                    let (plo, phi, poff) = self.rows[r - 1];
                    if p == 0 || p - 1 < plo {
                        f64::INFINITY
                    } else {
                        self.d[poff + (p - 1).min(phi) - plo]
                    }
                };
                let matched = before + cost(i, p);
                let skip = if p > lo {
                    self.d[off + p - 1 - lo]
                } else {
                    f64::INFINITY
                };
                if skip <= matched {
                    self.d[off + p - lo] = skip;
                } else {
                    self.d[off + p - lo] = matched;
                    self.take[off + p - lo] = true;
                }
            }
        }
        let (lo, hi, off) = self.rows[k - 1];
        let total = self.d[off + hi - lo];
        let mut path = vec![0; k];
        let (mut r, mut p) = (k - 1, hi);
        loop {
            let (lo, hi, off) = self.rows[r];
            let p_here = p.min(hi);
            if p_here < lo {
                break; // infeasible strip (not reached with valid bounds)
            }
            if self.take[off + p_here - lo] {
                path[r] = p_here;
                if r == 0 {
                    break;
                }
                r -= 1;
                p = p_here - 1;
            } else {
                p = p_here - 1;
            }
        }
        (total, path)
    }
}
