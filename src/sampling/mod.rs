//! Choosing landmark candidates on a dense contour: γ-sampling by the local feature size
//! (paper section 2.2), and two baselines for comparison (even in arc length, curvature maxima).
//!
//! All functions return increasing indices into the contour, a [`Contour`] (checked when it was
//! made, not here).

use crate::contour::Contour;
use crate::error::{Error, Result};
use crate::geometry::{
    area_centroid, cumulative_arclength, dist, dist2, even_arc_stops, perimeter, Point,
};

/// The smallest γ-sample of a dense contour: the fewest contour points `S` such that every
/// contour point `p` has a sample `q` in `S` with `|p - q| <= gamma * lfs[q]`.
///
/// Each candidate `q` covers the contiguous arc of contour points around it that stay within
/// `gamma * lfs[q]` (walking the curve both ways from `q`); a ball smaller than the local feature
/// size meets the curve in a single arc, so this loses nothing on a well-sampled curve. The
/// minimum cover of the circle of points by these arcs is found exactly: for a given first arc
/// the greedy "farthest reach" cover of the rest is optimal, and the greedy cover is run from
/// *every* arc, so the family of solutions, and hence the answer, does not depend on which point
/// is index 0. Among the minimum covers the one with the smallest maximum gap (arc length between
/// consecutive samples) is returned; remaining ties go to the cover whose samples sit
/// earliest after the contour point farthest from the area centroid (a canonical point that
/// moves with the shape, unless the shape is exactly symmetric).
///
/// # Errors
///
/// [`Error::InvalidParameter`] when `gamma` is not in `(0, 1)`; [`Error::InvalidInput`] when
/// `lfs` has a different length from the contour or an LFS value is not finite and positive.
///
/// # Runtime
///
/// O(n log n + m k) for n contour points, k samples and m ≤ n greedy runs that can match the
/// best count: each arc is found by a binary search in arc length plus a short walk over the
/// points whose chord is shorter than their arc, each greedy run is counted in O(log n) by
/// binary lifting over a farthest-reach table, and only runs with a minimal count are walked.
pub fn gamma_sample(contour: &Contour, lfs: &[f64], gamma: f64) -> Result<Vec<usize>> {
    check_gamma_input(contour, lfs, gamma)?;
    let n = contour.len();
    // Arcs: start (in 0..n) and length (number of points, <= n) for each candidate q, exactly
    // as a point-by-point walk from q would find them. The chord to a point is at most the arc
    // length to it, so every point within arc length gamma lfs[q] (less a margin far above
    // rounding) is inside the ball: those are skipped by binary search and only the rest is
    // walked.
    let s = cumulative_arclength(contour);
    let total = perimeter(contour);
    let margin = 1e-9 * total;
    let unrolled = |i: usize| s[i % n] + (i / n) as f64 * total;
    let mut start = vec![0usize; n];
    let mut len = vec![0usize; n];
    for q in 0..n {
        let r = gamma * lfs[q];
        let r2 = r.powi(2);
        let sure = r - margin;
        // largest f <= n - 1 with arc(q, q + f) <= sure (f = 0 always qualifies for the walk)
        let (mut f, mut b) = (0usize, 0usize);
        if sure > 0.0 {
            let base = unrolled(q + n);
            let (mut lo, mut hi) = (0usize, n - 1);
            while lo < hi {
                let mid = (lo + hi).div_ceil(2);
                if unrolled(q + n + mid) - base <= sure {
                    lo = mid;
                } else {
                    hi = mid - 1;
                }
            }
            f = lo;
        }
        while f + 1 < n && dist2(contour[(q + f + 1) % n], contour[q]) <= r2 {
            f += 1;
        }
        if sure > 0.0 && f + 1 < n {
            let base = unrolled(q + n);
            let (mut lo, mut hi) = (0usize, n - 1 - f);
            while lo < hi {
                let mid = (lo + hi).div_ceil(2);
                if base - unrolled(q + n - mid) <= sure {
                    lo = mid;
                } else {
                    hi = mid - 1;
                }
            }
            b = lo;
        }
        while b + 1 + f < n && dist2(contour[(q + n - b - 1) % n], contour[q]) <= r2 {
            b += 1;
        }
        start[q] = (q + n - b) % n;
        len[q] = (f + b + 1).min(n);
    }
    let canon = canonical_point(contour);
    let offset = |q: usize| (q + n - canon) % n;

    if let Some(best) = single_cover(&len, offset) {
        // One sample covers everything.
        return Ok(vec![best]);
    }

    let reach = reach_table(&start, &len);

    // Greedy cover from q0: positions x = last + 1 jump to reach[x].end + 1 until past the target
    // start[q0] + n - 1. Binary lifting over the jumps (with the maximum gap and the number of
    // index descents along them) summarises every run in O(log n); only runs that may replace
    // the current best are then walked sample by sample, exactly as the reference loop does.
    let sentinel = (2 * n) as u32;
    let gapfn = |a: usize, b: usize| {
        // as in max_gap
        let d = s[b] - s[a];
        if d < 0.0 {
            d + total
        } else {
            d
        }
    };
    // Level 0: the jump x -> reach[x].end + 1, the gap from the sample chosen at x to the one
    // chosen at the next position, and whether that step is a descent of the sample index.
    let mut up0 = Vec::with_capacity(2 * n + 1);
    let mut mx0 = Vec::with_capacity(2 * n + 1);
    let mut ds0 = Vec::with_capacity(2 * n + 1);
    for x in 0..2 * n {
        let (e, q) = reach[x];
        let nx = if e < x as isize {
            x // stuck (not expected): never leaves x, so its count is huge
        } else {
            (e as usize + 1).min(2 * n)
        };
        up0.push(nx as u32);
        if nx < 2 * n {
            let qn = reach[nx].1;
            mx0.push(gapfn(q, qn));
            ds0.push(u32::from(qn <= q));
        } else {
            mx0.push(0.0);
            ds0.push(0);
        }
    }
    up0.push(sentinel);
    mx0.push(0.0);
    ds0.push(0);
    let mut up: Vec<Vec<u32>> = vec![up0];
    let mut mx: Vec<Vec<f64>> = vec![mx0];
    let mut ds: Vec<Vec<u32>> = vec![ds0];
    let mut span = 1usize;
    while span < n {
        let (pu, pm, pd) = (&up[up.len() - 1], &mx[mx.len() - 1], &ds[ds.len() - 1]);
        let nu: Vec<u32> = pu.iter().map(|&y| pu[y as usize]).collect();
        let nm: Vec<f64> = (0..pu.len())
            .map(|x| pm[x].max(pm[pu[x] as usize]))
            .collect();
        let nd: Vec<u32> = (0..pu.len())
            .map(|x| pd[x].saturating_add(pd[pu[x] as usize]))
            .collect();
        up.push(nu);
        mx.push(nm);
        ds.push(nd);
        span *= 2;
    }
    // Summary of the greedy run from q0 in O(log n): (raw sample count, max gap, cyclic
    // descents of the sample sequence). Exact when the count is at most n.
    let summary = |q0: usize| -> (usize, f64, u32) {
        let target = start[q0] + n - 1;
        let x1 = start[q0] + len[q0];
        if x1 > target {
            return (1, total, 1);
        }
        let mut x = x1;
        let mut steps = 0usize;
        let mut g = 0.0f64;
        let mut d = 0u32;
        for j in (0..up.len()).rev() {
            let y = up[j][x] as usize;
            if y <= target {
                g = g.max(mx[j][x]);
                d = d.saturating_add(ds[j][x]);
                x = y;
                steps = steps.saturating_add(1 << j);
            }
        }
        let (q1, qm) = (reach[x1].1, reach[x].1);
        g = g.max(gapfn(q0, q1)).max(gapfn(qm, q0));
        d += u32::from(q1 <= q0) + u32::from(q0 <= qm);
        (steps + 2, g, d)
    };

    let mut best: Vec<usize> = Vec::new();
    let mut best_gap = 0.0f64;
    let mut have_best = false;
    let mut chosen: Vec<usize> = Vec::new();
    let mut ko: Vec<usize> = Vec::new();
    let mut kb: Vec<usize> = Vec::new();
    let mut kb_valid = false;
    let tol = 1e-9 * total;
    for q0 in 0..n {
        let limit = if have_best { best.len() } else { usize::MAX };
        let (count, fast_gap, descents) = summary(q0);
        if count > limit {
            continue;
        }
        // With exactly one cyclic descent the samples are distinct and the sorted set is a
        // rotation of the run, so count and gap are final: decide without walking unless the
        // gaps tie (then the sample offsets decide).
        if have_best && count <= n && count >= 2 && descents == 1 {
            let worse = if count != best.len() {
                count > best.len()
            } else {
                (fast_gap - best_gap).abs() > tol && fast_gap >= best_gap
            };
            if worse {
                continue;
            }
        }
        if !greedy_cover(q0, &start, &len, &reach, limit, &mut chosen) {
            continue;
        }
        sort_cyclic_dedup(&mut chosen);
        let gap = max_gap(&chosen, &s, total);
        let replace = if !have_best {
            true
        } else if chosen.len() != best.len() {
            chosen.len() < best.len()
        } else if (gap - best_gap).abs() > tol {
            gap < best_gap
        } else {
            ko.clear();
            ko.extend(chosen.iter().map(|&q| offset(q)));
            ko.sort_unstable();
            if !kb_valid {
                kb.clear();
                kb.extend(best.iter().map(|&q| offset(q)));
                kb.sort_unstable();
                kb_valid = true;
            }
            ko < kb
        };
        if replace {
            std::mem::swap(&mut best, &mut chosen);
            best_gap = gap;
            have_best = true;
            kb_valid = false;
        }
    }
    if have_best {
        Ok(best)
    } else {
        Err(Error::Degenerate("no gamma-sample found".into()))
    }
}

/// Sorts and dedups `v` in place; a cyclically increasing sequence (the usual output of the
/// greedy cover) is only rotated.
fn sort_cyclic_dedup(v: &mut Vec<usize>) {
    let k = v.len();
    let descents = (0..k).filter(|&i| v[(i + 1) % k] <= v[i]).count();
    if k > 1 && descents == 1 {
        // strictly increasing except for one wrap: the rotation at the wrap is sorted, distinct
        if let Some(i) = (0..k - 1).find(|&i| v[i + 1] <= v[i]) {
            v.rotate_left(i + 1);
        }
        return;
    }
    v.sort_unstable();
    v.dedup();
}

/// Largest arc length between cyclically consecutive samples (sorted, distinct).
fn max_gap(samples: &[usize], s: &[f64], total: f64) -> f64 {
    let k = samples.len();
    if k <= 1 {
        return total;
    }
    (0..k)
        .map(|i| {
            let (a, b) = (samples[i], samples[(i + 1) % k]);
            // s is in [0, total), so the difference is in (-total, total): same as rem_euclid
            let d = s[b] - s[a];
            if d < 0.0 {
                d + total
            } else {
                d
            }
        })
        .fold(0.0, f64::max)
}

/// The contour point farthest from the area centroid (smallest index on exact ties).
fn canonical_point(contour: &[Point]) -> usize {
    let g = area_centroid(contour);
    let mut best = 0;
    let mut bd = f64::NEG_INFINITY;
    for (i, p) in contour.iter().enumerate() {
        let d = dist2(*p, g);
        if d > bd {
            bd = d;
            best = i;
        }
    }
    best
}

fn check_count(contour: &Contour, n: usize) -> Result<()> {
    if n == 0 || n > contour.len() {
        return Err(Error::param(
            "n",
            format!("must be in 1..={}, got {n}", contour.len()),
        ));
    }
    Ok(())
}

/// `n` contour indices evenly spaced in arc length, starting at index 0: sample k is the point
/// nearest to arc length `k * perimeter / n` (kept strictly increasing).
///
/// # Errors
///
/// [`Error::InvalidParameter`] when `n` is 0 or larger than the number of contour points.
///
/// # Runtime
///
/// O(len + n).
pub fn even_sample(contour: &Contour, n: usize) -> Result<Vec<usize>> {
    check_count(contour, n)?;
    let m = contour.len();
    let s = cumulative_arclength(contour);
    let total = perimeter(contour);
    let mut out = Vec::with_capacity(n);
    for (k, stop) in even_arc_stops(&s, total, n).enumerate() {
        let (j, t, next_s) = (stop.seg, stop.s, stop.end);
        let mut idx = if j + 1 < m && next_s - t < t - s[j] {
            j + 1
        } else {
            j
        };
        if let Some(&prev) = out.last() {
            idx = idx.max(prev + 1);
        }
        idx = idx.min(m - (n - k));
        out.push(idx);
    }
    Ok(out)
}

/// `n` contour indices at curvature maxima — the baseline of the paper's Fig. 1.
///
/// The rule: the curvature at point i is the turning angle between the chords
/// `p[i-w] -> p[i]` and `p[i] -> p[i+w]` divided by their mean length, with the window
/// `w = clamp(len / (8 n), 1, len / 8)` points (features much smaller than the spacing of n
/// samples are ignored). The local maxima of |curvature| are taken in decreasing order,
/// skipping any within `perimeter / (2 n)` of arc length of an accepted one (non-maximum
/// suppression). If fewer than `n` survive (a circle has none), the rest are filled by
/// farthest-point sampling in arc length.
///
/// # Errors
///
/// As [`even_sample`].
///
/// # Runtime
///
/// O(len log len + len · n) (the fill step is O(len) per added point).
pub fn curvature_sample(contour: &Contour, n: usize) -> Result<Vec<usize>> {
    check_count(contour, n)?;
    let m = contour.len();
    let s = cumulative_arclength(contour);
    let total = perimeter(contour);
    let w = (m / (8 * n)).clamp(1, (m / 8).max(1));
    let kappa: Vec<f64> = (0..m)
        .map(|i| {
            let a = contour[(i + m - w % m) % m];
            let p = contour[i];
            let b = contour[(i + w) % m];
            let u = [p[0] - a[0], p[1] - a[1]];
            let v = [b[0] - p[0], b[1] - p[1]];
            let ang = (u[0] * v[1] - u[1] * v[0]).atan2(u[0] * v[0] + u[1] * v[1]);
            let l = 0.5 * (dist(a, p) + dist(p, b));
            if l > 0.0 {
                (ang / l).abs()
            } else {
                0.0
            }
        })
        .collect();
    let mut maxima: Vec<usize> = (0..m)
        .filter(|&i| {
            let (l, r) = (kappa[(i + m - 1) % m], kappa[(i + 1) % m]);
            m >= 3 && kappa[i] > l && kappa[i] >= r
        })
        .collect();
    maxima.sort_by(|&a, &b| kappa[b].total_cmp(&kappa[a]).then(a.cmp(&b)));
    let arc = |a: usize, b: usize| {
        let d = (s[a] - s[b]).abs();
        d.min(total - d)
    };
    let sep = total / (2.0 * n as f64);
    let mut out: Vec<usize> = Vec::with_capacity(n);
    for &i in &maxima {
        if out.len() == n {
            break;
        }
        if out.iter().all(|&j| arc(i, j) >= sep) {
            out.push(i);
        }
    }
    if out.is_empty() {
        // No maxima at all: start from the largest |curvature| (index 0 on a perfect circle).
        let mut best = 0;
        for i in 1..m {
            if kappa[i] > kappa[best] {
                best = i;
            }
        }
        out.push(best);
    }
    // Farthest-point fill.
    let mut near: Vec<f64> = (0..m)
        .map(|i| out.iter().map(|&j| arc(i, j)).fold(f64::INFINITY, f64::min))
        .collect();
    while out.len() < n {
        let mut best = usize::MAX;
        for i in 0..m {
            if near[i] > 0.0 && (best == usize::MAX || near[i] > near[best]) {
                best = i;
            }
        }
        if best == usize::MAX {
            break;
        }
        out.push(best);
        for (i, d) in near.iter_mut().enumerate() {
            *d = d.min(arc(i, best));
        }
    }
    out.sort_unstable();
    Ok(out)
}

/// Brute-force check of the γ-sampling condition: does every contour point `p` have a sample `q`
/// with `|p - q| <= gamma * lfs[q]`? `false` for inconsistent input (lengths, indices).
///
/// # Runtime
///
/// O(n · |samples|).
pub fn satisfies_gamma(contour: &[Point], lfs: &[f64], samples: &[usize], gamma: f64) -> bool {
    if lfs.len() != contour.len() || samples.iter().any(|&q| q >= contour.len()) {
        return false;
    }
    contour.iter().all(|&p| {
        samples.iter().any(|&q| {
            let r = gamma * lfs[q];
            dist(p, contour[q]) <= r * (1.0 + 1e-12)
        })
    })
}

/// The candidate whose arc covers the whole contour and comes first after the canonical point
/// (`offset`), if any arc does. Shared by [`gamma_sample`] and its test oracle.
fn single_cover(len: &[usize], offset: impl Fn(usize) -> usize) -> Option<usize> {
    let n = len.len();
    if (0..n).any(|q| len[q] == n) {
        let best = (0..n)
            .filter(|&q| len[q] == n)
            .min_by_key(|&q| offset(q))
            .unwrap_or(0);
        return Some(best);
    }
    None
}

/// The greedy cover from candidate `q0`: starting with its arc, repeatedly the candidate of the
/// farthest reach ([`reach_table`]) until the contour is covered, in `chosen` (cleared first).
/// `false` when a step gains nothing or the cover would need more than `limit` candidates.
/// Shared by [`gamma_sample`] and its test oracle.
fn greedy_cover(
    q0: usize,
    start: &[usize],
    len: &[usize],
    reach: &[(isize, usize)],
    limit: usize,
    chosen: &mut Vec<usize>,
) -> bool {
    let n = start.len();
    chosen.clear();
    chosen.push(q0);
    let target = (start[q0] + n - 1) as isize;
    let mut last = (start[q0] + len[q0] - 1) as isize;
    while last < target {
        let x = (last + 1) as usize;
        let (e, q) = reach[x];
        if e <= last || chosen.len() >= limit {
            return false;
        }
        chosen.push(q);
        last = e;
    }
    true
}

/// Farthest reach table over unrolled positions `0..2n` from the arcs (`start`, `len`) of the
/// candidates: `reach[x] = (end, q)` of the arc with the largest end among arcs (in any unrolled
/// copy) that start at or before `x`. Shared by [`gamma_sample`] and its test oracle.
fn reach_table(start: &[usize], len: &[usize]) -> Vec<(isize, usize)> {
    let n = start.len();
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
    reach
}

/// Checks the arguments of [`gamma_sample`] (shared with its test oracle, which checks only the
/// sampling).
fn check_gamma_input(contour: &Contour, lfs: &[f64], gamma: f64) -> Result<()> {
    if !(gamma > 0.0 && gamma < 1.0) {
        return Err(Error::param(
            "gamma",
            format!("must be in (0, 1), got {gamma}"),
        ));
    }
    let n = contour.len();
    if lfs.len() != n {
        return Err(Error::InvalidInput(format!(
            "lfs has {} values for {} contour points",
            lfs.len(),
            n
        )));
    }
    if let Some(i) = lfs.iter().position(|l| !(l.is_finite() && *l > 0.0)) {
        return Err(Error::InvalidInput(format!(
            "lfs[{i}] = {} is not finite and positive",
            lfs[i]
        )));
    }
    Ok(())
}

#[cfg(test)]
mod reference;
#[cfg(test)]
mod tests;
