//! Cyclic, order-preserving assignment of medial-axis endings ([`Method::Medial`](super::Method)).
//!
//! The paper assigns endings by a linear assignment problem, which ignores where the endings lie
//! along the outline: two neighbouring fingers can be swapped, or a finger of one shape matched
//! to a finger two places further on the other. The order check that follows then discards the
//! inconsistent anchors, and the segment between the remaining ones spans two fingers on one
//! shape and one on the other, so one finger gets no landmarks and its neighbour two fingers'
//! worth. Here the endings are instead **aligned as two cyclic sequences**, ordered by their
//! tips along the contour: each ending is either matched to one ending of the other shape or left
//! unmatched at half the dummy cost, matched pairs never cross, and the alignment may start
//! anywhere on either circle. Leaving a pair unmatched therefore costs `dummy_cost`, exactly as
//! in the dummy-padded assignment, so extra parts on one shape stay unmatched; on k-fold
//! symmetric shapes (stars) the result is a rotation of the arms, never a permutation.
//!
//! # Runtime
//! O(e_b · e_a · e_b) for e_a and e_b endings: one Needleman–Wunsch alignment per cyclic
//! rotation of the second sequence (endings are few, typically 2–30).

/// Position of an ending's tip along the contour: the midpoint of the arc from its first contact
/// point forward to its second (the arc that passes through the tip), in `[0, n)`.
pub(crate) fn tip_parameter(tangent: [usize; 2], n: usize) -> f64 {
    let span = (tangent[1] + n - tangent[0]) % n;
    (tangent[0] as f64 + span as f64 / 2.0).rem_euclid(n as f64)
}

/// Ending indices sorted by their tip parameter (ties by index).
pub(crate) fn cyclic_order(tangents: &[[usize; 2]], n: usize) -> Vec<usize> {
    let tips: Vec<f64> = tangents.iter().map(|&t| tip_parameter(t, n)).collect();
    let mut order: Vec<usize> = (0..tangents.len()).collect();
    order.sort_by(|&x, &y| tips[x].total_cmp(&tips[y]).then(x.cmp(&y)));
    order
}

/// The cheapest order-preserving cyclic alignment of endings `order_a` with `order_b`, `cost`
/// the row-major `e_a × e_b` matrix (indices into it are ending indices). A matched pair costs
/// its entry, an unmatched ending `dummy_cost / 2`; pairs costing `dummy_cost` or more are never
/// matched. Returns the matched pairs `(ending of a, ending of b)` sorted by ending of `a`.
///
/// Deterministic: among equal totals the first rotation of `order_b` (in order) is kept, and
/// within one alignment a match is preferred to a gap on exact ties.
pub(crate) fn align_cyclic(
    cost: &[f64],
    order_a: &[usize],
    order_b: &[usize],
    eb: usize,
    dummy_cost: f64,
) -> Vec<[usize; 2]> {
    let (na, nb) = (order_a.len(), order_b.len());
    if na == 0 || nb == 0 {
        return Vec::new();
    }
    let gap = if dummy_cost.is_finite() {
        dummy_cost / 2.0
    } else {
        f64::MAX / 4.0
    };
    let w = nb + 1;
    let mut d = vec![0.0f64; (na + 1) * w];
    // 0 = match (diagonal), 1 = gap in b (skip a), 2 = gap in a (skip b).
    let mut step = vec![0u8; (na + 1) * w];
    let mut best: Option<(f64, Vec<[usize; 2]>)> = None;
    for s in 0..nb {
        let bj = |j: usize| order_b[(s + j) % nb];
        for i in 0..=na {
            for j in 0..=nb {
                let k = i * w + j;
                if i == 0 && j == 0 {
                    d[k] = 0.0;
                    continue;
                }
                let mut v = f64::INFINITY;
                let mut how = 0u8;
                if i > 0 && j > 0 {
                    let c = cost[order_a[i - 1] * eb + bj(j - 1)];
                    if c < dummy_cost {
                        v = d[(i - 1) * w + j - 1] + c;
                    }
                }
                if i > 0 {
                    let g = d[(i - 1) * w + j] + gap;
                    if g < v {
                        v = g;
                        how = 1;
                    }
                }
                if j > 0 {
                    let g = d[i * w + j - 1] + gap;
                    if g < v {
                        v = g;
                        how = 2;
                    }
                }
                d[k] = v;
                step[k] = how;
            }
        }
        let total = d[na * w + nb];
        if best.as_ref().is_none_or(|(b, _)| total < *b) {
            let mut pairs = Vec::new();
            let (mut i, mut j) = (na, nb);
            while i > 0 || j > 0 {
                match step[i * w + j] {
                    0 if i > 0 && j > 0 => {
                        pairs.push([order_a[i - 1], bj(j - 1)]);
                        i -= 1;
                        j -= 1;
                    }
                    1 if i > 0 => i -= 1,
                    _ if j > 0 => j -= 1,
                    _ => i -= 1,
                }
            }
            pairs.sort_unstable();
            best = Some((total, pairs));
        }
    }
    best.map(|(_, p)| p).unwrap_or_default()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    /// Every order-preserving cyclic partial matching, by enumeration: the oracle.
    fn brute(cost: &[f64], ea: usize, eb: usize, dummy: f64) -> f64 {
        // Subsets of a (bitmask) matched in order to a cyclic rotation of an increasing subset
        // of b: enumerate b-subsets of the same size and rotations.
        let mut best = (ea + eb) as f64 * dummy / 2.0;
        for ma in 0u32..(1 << ea) {
            let ia: Vec<usize> = (0..ea).filter(|&i| ma >> i & 1 == 1).collect();
            for mb in 0u32..(1 << eb) {
                let ib: Vec<usize> = (0..eb).filter(|&j| mb >> j & 1 == 1).collect();
                if ia.len() != ib.len() || ia.is_empty() {
                    continue;
                }
                for r in 0..ib.len() {
                    let mut total = (ea + eb - 2 * ia.len()) as f64 * dummy / 2.0;
                    let mut ok = true;
                    for (t, &i) in ia.iter().enumerate() {
                        let c = cost[i * eb + ib[(t + r) % ib.len()]];
                        if c >= dummy {
                            ok = false;
                        }
                        total += c;
                    }
                    if ok && total < best {
                        best = total;
                    }
                }
            }
        }
        best
    }

    fn total(cost: &[f64], pairs: &[[usize; 2]], ea: usize, eb: usize, dummy: f64) -> f64 {
        let c: f64 = pairs.iter().map(|&[i, j]| cost[i * eb + j]).sum();
        c + (ea + eb - 2 * pairs.len()) as f64 * dummy / 2.0
    }

    fn is_cyclic_order(pairs: &[[usize; 2]], eb: usize) -> bool {
        // Sorted by a; the b sequence must be a rotation of an increasing one.
        let drops = (0..pairs.len())
            .filter(|&k| {
                let (x, y) = (pairs[k][1], pairs[(k + 1) % pairs.len()][1]);
                y <= x
            })
            .count();
        pairs.len() <= 1 || (drops <= 1 && pairs.iter().all(|p| p[1] < eb))
    }

    #[test]
    fn optimal_and_order_preserving_against_enumeration() {
        let mut state = 7u64;
        let mut unit = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for ea in 1..=5 {
            for eb in 1..=5 {
                for _ in 0..20 {
                    let cost: Vec<f64> = (0..ea * eb).map(|_| unit() * 0.4).collect();
                    let oa: Vec<usize> = (0..ea).collect();
                    let ob: Vec<usize> = (0..eb).collect();
                    let pairs = align_cyclic(&cost, &oa, &ob, eb, 0.25);
                    let got = total(&cost, &pairs, ea, eb, 0.25);
                    let want = brute(&cost, ea, eb, 0.25);
                    assert!((got - want).abs() < 1e-12, "{ea}x{eb}: {got} vs {want}");
                    assert!(is_cyclic_order(&pairs, eb), "{pairs:?}");
                    assert!(pairs.iter().all(|&[i, j]| cost[i * eb + j] < 0.25));
                }
            }
        }
    }

    #[test]
    fn a_shifted_five_fold_star_is_matched_as_a_rotation() {
        // Costs that favour a scrambled permutation slightly; order forces a rotation.
        let e = 5;
        let mut cost = vec![0.2; e * e];
        for i in 0..e {
            cost[i * e + (i + 2) % e] = 0.05; // the true rotation by two arms
        }
        cost[e + 4] = 0.01; // one tempting pair out of order
        let o: Vec<usize> = (0..e).collect();
        let pairs = align_cyclic(&cost, &o, &o, e, 0.25);
        assert_eq!(pairs.len(), 5);
        assert!(pairs.iter().all(|&[i, j]| j == (i + 2) % e), "{pairs:?}");
    }

    #[test]
    fn tips_and_order() {
        assert!((tip_parameter([10, 20], 100) - 15.0).abs() < 1e-12);
        assert!((tip_parameter([90, 10], 100) - 0.0).abs() < 1e-12);
        assert_eq!(
            cyclic_order(&[[50, 60], [90, 10], [20, 30]], 100),
            vec![1, 2, 0]
        );
    }
}
