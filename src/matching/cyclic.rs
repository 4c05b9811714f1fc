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
    cyclic_assignment_within(m, ns, nl, 0, nl, None)
}

/// [`cyclic_assignment`] over the starts `lo..=hi` only (unrolled long positions, `lo < hi`; a
/// span of `nl` or more is every start), each short `i >= 1` restricted to the unrolled
/// positions `band[i - 1]` (inclusive) as well: the whole-contour fallback in a pose candidate's
/// frame, where the pose says roughly where each short goes. The start is returned modulo `nl`;
/// `None` when no start in the range has a finite cost (the band holds no path). The cells
/// outside the band are never read.
///
/// The divide and conquer is the same: a band is a range per row, the same for every start, so
/// swapping the tails of two crossing paths keeps both inside it.
pub(super) fn cyclic_assignment_within(
    m: &[f64],
    ns: usize,
    nl: usize,
    lo: usize,
    hi: usize,
    band: Option<&[(usize, usize)]>,
) -> Option<(usize, f64, Vec<usize>)> {
    if ns == 0 || ns > nl || hi <= lo {
        return None;
    }
    // Every start: the last is the first one turn on, its path the first's shifted.
    let whole = hi - lo >= nl;
    let hi = if whole { lo + nl } else { hi };
    let span = hi - lo;
    let band_of = |i: usize| band.map_or((0, usize::MAX), |b| b[i]);
    // Paths in unrolled long coordinates: path[s - lo][i - 1] = position of short i (i >= 1),
    // in (s, s + nl).
    let mut paths: Vec<Option<Vec<usize>>> = vec![None; span + 1];
    let mut totals = vec![f64::INFINITY; span + 1];
    let mut costs = vec![0.0; span + 1];
    let mut dp = BoundedDp::default();
    let mut bounds: Vec<(usize, usize)> = (0..ns - 1).map(band_of).collect();
    let run = |s: usize, bounds: &[(usize, usize)], dp: &mut BoundedDp| {
        let (c, p) = dp.solve(m, ns, nl, s, bounds);
        (m[s % nl] + c, c, p)
    };
    let (t0, c0, p0) = run(lo, &bounds, &mut dp);
    (totals[0], costs[0]) = (t0, c0);
    if whole {
        paths[span] = Some(p0.iter().map(|&p| p + nl).collect());
    } else {
        let (t, c, p) = run(hi, &bounds, &mut dp);
        (totals[span], costs[span]) = (t, c);
        paths[span] = Some(p);
    }
    paths[0] = Some(p0);
    // Explicit stack of (lo, hi) start intervals (offsets from `lo`) whose ends are solved.
    let mut stack = vec![(0usize, span)];
    while let Some((l, h)) = stack.pop() {
        if h - l < 2 {
            continue;
        }
        let mid = l + (h - l) / 2;
        bounds.clear();
        if let (Some(pl), Some(ph)) = (&paths[l], &paths[h]) {
            bounds.extend(pl.iter().zip(ph).enumerate().map(|(i, (&x, &y))| {
                let (bl, bh) = band_of(i);
                (x.max(bl), y.min(bh))
            }));
        }
        let (t, c, p) = run(lo + mid, &bounds, &mut dp);
        (totals[mid], costs[mid]) = (t, c);
        paths[mid] = Some(p);
        stack.push((mid, h));
        stack.push((l, mid));
    }
    // The first start of least total (the last, when it is the first one turn on, is not another).
    let last = if whole { span - 1 } else { span };
    let mut best = 0;
    for s in 1..=last {
        if totals[s] < totals[best] {
            best = s;
        }
    }
    if !totals[best].is_finite() {
        return None;
    }
    let path = paths[best].take()?;
    let start = lo + best;
    let chosen = path.iter().map(|&p| p - (start + 1)).collect();
    Some((start % nl, costs[best], chosen))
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
