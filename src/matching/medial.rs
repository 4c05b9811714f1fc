//! The medial methods (stages 1–5 of the module docs): endings, anchors from their tangent
//! points, the order-consistent subset, the segment programmes, and the whole-contour fallback.

use super::baselines::short_long_matrix;
use super::consecutive::{consecutive_assignment, DpBuffers};
use super::cyclic::cyclic_assignment;
use super::subset::cyclic_consistent_subset;
use super::{endings, Anchor, Correspondence, MatchInput, MatchParams, Method, Segment};
use crate::assign::lapjv;
use crate::descriptor::{chi2, chi2_matrix};
use crate::error::Result;

/// Nearest sample position to contour index `t` along the closed contour (earlier on a tie).
pub(super) fn snap(input: &MatchInput, t: usize) -> usize {
    let s = &input.samples;
    let n = input.contour.len();
    let k = s.len();
    let pos = s.partition_point(|&x| x < t);
    let after = pos % k;
    let before = (pos + k - 1) % k;
    let d = |x: usize| {
        let g = s[x].abs_diff(t);
        g.min(n - g)
    };
    if d(after) < d(before) {
        after
    } else {
        before
    }
}

/// [`Method::Medial`] and [`Method::XieHeng`] in a common frame: fills `out`'s endings,
/// anchors, segments and pairs.
pub(super) fn medial(
    a: &MatchInput,
    b: &MatchInput,
    params: &MatchParams,
    out: &mut Correspondence,
) -> Result<()> {
    let (ea, eb) = (a.endings.len(), b.endings.len());
    out.ending_cost = chi2_matrix(&a.ending_descriptors, &b.ending_descriptors);
    let paper = params.method == Method::XieHeng;
    if ea > 0 && eb > 0 && !paper {
        let order_a = endings::cyclic_order(&a.tangents, a.contour.len());
        let order_b = endings::cyclic_order(&b.tangents, b.contour.len());
        out.ending_assignment =
            endings::align_cyclic(&out.ending_cost, &order_a, &order_b, eb, params.dummy_cost);
    } else if ea > 0 && eb > 0 {
        let clamped: Vec<f64> = out
            .ending_cost
            .iter()
            .map(|&c| c.min(params.dummy_cost))
            .collect();
        out.ending_assignment = lapjv(&clamped, ea, eb)?
            .pairs()
            .into_iter()
            .filter(|&[i, j]| out.ending_cost[i * eb + j] < params.dummy_cost)
            .collect();
    }

    // Anchors from the tangent points.
    let mut anchors: Vec<Anchor> = Vec::with_capacity(2 * out.ending_assignment.len());
    for &[i, j] in &out.ending_assignment {
        let d = |x: usize, y: usize| {
            chi2(
                a.tangent_descriptors.row(2 * i + x),
                b.tangent_descriptors.row(2 * j + y),
            )
        };
        let map = [(0, 0), (1, 1)];
        for (x, y) in map {
            anchors.push(Anchor {
                a: snap(a, a.tangents[i][x]),
                b: snap(b, b.tangents[j][y]),
                ending: [i, j],
                cost: d(x, y),
            });
        }
    }
    anchors.sort_by(|p, q| {
        (p.a, p.b)
            .cmp(&(q.a, q.b))
            .then(p.cost.total_cmp(&q.cost))
            .then(p.ending.cmp(&q.ending))
    });
    anchors.dedup_by(|q, p| p.a == q.a && p.b == q.b);

    let (na, nb) = (a.samples.len(), b.samples.len());
    let keys: Vec<(usize, usize, f64)> = anchors.iter().map(|x| (x.a, x.b, x.cost)).collect();
    let kept = cyclic_consistent_subset(&keys, na, nb);
    out.anchors = kept.iter().map(|&k| anchors[k].clone()).collect();
    let mut em: Vec<[usize; 2]> = out.anchors.iter().map(|x| x.ending).collect();
    em.sort_unstable();
    em.dedup();
    out.ending_matches = em;

    if out.anchors.is_empty() {
        out.fallback = true;
        fallback(a, b, out);
        return Ok(());
    }

    let k = out.anchors.len();
    let mut dp = DpBuffers::default();
    let mut pairs: Vec<[usize; 2]> = Vec::with_capacity(na.min(nb));
    for s in 0..k {
        let (p, q) = (&out.anchors[s], &out.anchors[(s + 1) % k]);
        pairs.push([p.a, p.b]);
        let gap = |x: usize, y: usize, n: usize| if k == 1 { n } else { (y + n - x) % n };
        let ia = gap(p.a, q.a, na).saturating_sub(1); // interior sample counts
        let ib = gap(p.b, q.b, nb).saturating_sub(1);
        let (a0, b0) = (p.a + 1, p.b + 1);
        // Arc-length regularisation: relative position along the segment, in perimeter units.
        let (nca, ncb) = (a.contour.len(), b.contour.len());
        let span = |c: usize, d: usize, n: usize| if k == 1 { n } else { (d + n - c) % n };
        let (sa, sb) = (a.samples[p.a], b.samples[p.b]);
        let la = span(sa, a.samples[q.a], nca).max(1) as f64;
        let lb = span(sb, b.samples[q.b], ncb).max(1) as f64;
        let scale = 0.5 * (la / nca as f64 + lb / ncb as f64);
        let fa: Vec<f64> = (0..ia)
            .map(|i| ((a.samples[(a0 + i) % na] + nca - sa) % nca) as f64 / la)
            .collect();
        let fb: Vec<f64> = (0..ib)
            .map(|j| ((b.samples[(b0 + j) % nb] + ncb - sb) % ncb) as f64 / lb)
            .collect();
        let lambda = if paper { 0.0 } else { params.regularization };
        let pair_cost = |i: usize, j: usize| {
            let c = chi2(
                a.descriptors.row((a0 + i) % na),
                b.descriptors.row((b0 + j) % nb),
            );
            if lambda > 0.0 {
                let d = (fa[i] - fb[j]) * scale;
                c + lambda * d * d
            } else {
                c
            }
        };
        let cost = if ia <= ib {
            let (c, chosen) = consecutive_assignment(ia, ib, pair_cost, &mut dp);
            pairs.extend(
                chosen
                    .iter()
                    .enumerate()
                    .map(|(i, &j)| [(a0 + i) % na, (b0 + j) % nb]),
            );
            c
        } else {
            let (c, chosen) = consecutive_assignment(ib, ia, |j, i| pair_cost(i, j), &mut dp);
            pairs.extend(
                chosen
                    .iter()
                    .enumerate()
                    .map(|(j, &i)| [(a0 + i) % na, (b0 + j) % nb]),
            );
            c
        };
        out.segments.push(Segment {
            a: [p.a, q.a],
            b: [p.b, q.b],
            cost,
        });
    }
    out.pairs = pairs;
    Ok(())
}

/// Whole-contour order-preserving matching for every cyclic start (see the module docs).
pub(super) fn fallback(a: &MatchInput, b: &MatchInput, out: &mut Correspondence) {
    let (m, a_short) = short_long_matrix(a, b);
    let (ns, nl) = if a_short {
        (a.samples.len(), b.samples.len())
    } else {
        (b.samples.len(), a.samples.len())
    };
    let Some((s, c, chosen)) = cyclic_assignment(&m, ns, nl) else {
        return;
    };
    let mut pairs = vec![[0, s]];
    pairs.extend(
        chosen
            .iter()
            .enumerate()
            .map(|(i, &j)| [i + 1, (s + 1 + j) % nl]),
    );
    if !a_short {
        pairs.iter_mut().for_each(|p| p.swap(0, 1));
    }
    let (pa, pb) = (pairs[0][0], pairs[0][1]);
    out.segments.push(Segment {
        a: [pa, pa],
        b: [pb, pb],
        cost: c,
    });
    out.pairs = pairs;
}
