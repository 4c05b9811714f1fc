//! The medial methods (stages 1–5 of the module docs): endings, anchors from their tangent
//! points, the order-consistent subset, the segment programmes, and the whole-contour fallback.

use super::baselines::short_long;
use super::consecutive::{consecutive_assignment, DpBuffers};
use super::cyclic::{cyclic_assignment, cyclic_assignment_within};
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
/// anchors, segments and pairs. `start`: see [`fallback`].
pub(super) fn medial(
    a: &MatchInput,
    b: &MatchInput,
    params: &MatchParams,
    start: Option<f64>,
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
        // The paper's method keeps every start: its fallback's match is its answer, where the
        // default's only seeds the elastic stages (see [`fallback`]).
        fallback(a, b, if paper { None } else { start }, out);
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
///
/// `start` ([`Method::Medial`] in a pose candidate's frame): where the pose's shift scan put
/// `a`'s contour point 0 on `b`'s contour, as a fraction of `b`'s contour points. The starts and
/// every match are then kept within ±[`FALLBACK_BAND`] of the perimeter of where that shift puts
/// them. The match only seeds the elastic energy that ranks the pose and the refinement, which
/// search within ±[`REFINE_BAND`](super::REFINE_BAND) of it anyway; only the band's χ² costs
/// are computed. Where the band holds no path, or spans the whole contour, every start is tried.
pub(super) fn fallback(
    a: &MatchInput,
    b: &MatchInput,
    start: Option<f64>,
    out: &mut Correspondence,
) {
    let (short, long, a_short) = short_long(a, b);
    let (ns, nl) = (short.samples.len(), long.samples.len());
    let banded = start.and_then(|f| {
        let shift = if a_short { f } else { -f };
        let h = (FALLBACK_BAND * nl as f64).ceil() as usize;
        (2 * h + 1 < nl && ns >= 2).then(|| banded_fallback(short, long, shift, h))?
    });
    let (s, c, chosen) = match banded {
        Some(found) => found,
        None => {
            let m = chi2_matrix(&short.descriptors, &long.descriptors);
            let Some(found) = cyclic_assignment(&m, ns, nl) else {
                return;
            };
            found
        }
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

/// Half-width of the whole-contour fallback's band in a pose candidate's frame, as a fraction
/// of the perimeter: the elastic energy's ([`REFINE_BAND`](super::REFINE_BAND)).
pub const FALLBACK_BAND: f64 = super::REFINE_BAND;

/// The fallback's programme within `±h` long samples of where the contour fraction `shift`
/// puts each short sample (`long = short + shift`); only the band's χ² costs are computed.
/// `None` when the band holds no path.
fn banded_fallback(
    short: &MatchInput,
    long: &MatchInput,
    shift: f64,
    h: usize,
) -> Option<(usize, f64, Vec<usize>)> {
    let (ns, nl) = (short.samples.len(), long.samples.len());
    let (cs, cl) = (short.contour.len() as f64, long.contour.len() as f64);
    // Each short sample's predicted long sample (nearest along the contour), unrolled so that
    // they increase from short 0's, one turn on (so that `u - h` stays positive).
    let mut unrolled = Vec::with_capacity(ns);
    let mut prev = 0;
    for (i, &t) in short.samples.iter().enumerate() {
        let at = ((t as f64 / cs + shift).rem_euclid(1.0) * cl) as usize % long.contour.len();
        let p = snap(long, at);
        let u = if i == 0 {
            p + nl
        } else {
            unrolled[i - 1] + (p + nl - prev) % nl
        };
        unrolled.push(u);
        prev = p;
    }
    let mut m = vec![f64::INFINITY; ns * nl];
    for (i, &u) in unrolled.iter().enumerate() {
        let row = short.descriptors.row(i);
        for p in u - h..=u + h {
            let q = p % nl;
            m[i * nl + q] = chi2(row, long.descriptors.row(q));
        }
    }
    let band: Vec<(usize, usize)> = unrolled[1..].iter().map(|&u| (u - h, u + h)).collect();
    let u0 = unrolled[0];
    cyclic_assignment_within(&m, ns, nl, u0 - h, u0 + h, Some(&band))
}
