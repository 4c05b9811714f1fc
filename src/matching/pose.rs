//! Pose: the rotation (and, if asked, reflection) that brings shape `b` into the frame of shape
//! `a` before their shape contexts are compared ([`Pose::Auto`](super::Pose)).
//!
//! Described in the crate root's documentation ("Pose").

use super::dispatch::match_in_frame;
use super::input::Turnable;
use super::{reference_points_n, refine, Correspondence, MatchInput, MatchParams, Method, Pose};
use crate::contour::Contour;
use crate::error::{Error, Result};
use crate::geometry::Point;

/// Candidate poses closer than this (radians, 20°) to a better one are not tried.
pub const MIN_SEPARATION: f64 = 20.0 * std::f64::consts::PI / 180.0;

/// Past the best `pose_candidates`, the shift scan's peaks whose misfit (1 − quality) is at
/// most this multiple of the best peak's are candidates too: the copies of a near-symmetric
/// shape (step 1 of "Pose" in the crate root's documentation).
pub const COPY_MISFIT_RATIO: f64 = 5.0;

/// At most this many candidate poses, copies included (a near-circle's scan has many shallow,
/// near-equal peaks).
pub const MAX_CANDIDATES: usize = 12;

/// A pose of `b` relative to `a`: mirror `b` (x → −x) if `reflected`, then rotate it by
/// `rotation` radians (counter-clockwise in x, y) about the origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PoseCandidate {
    pub rotation: f64,
    pub reflected: bool,
    /// Similarity-fit quality in [0, 1] of the best cyclic shift at this pose.
    pub score: f64,
    /// Where that shift puts `a`'s contour point 0 on `b`'s (mirrored, if `reflected`) contour,
    /// as a fraction of its points.
    pub start: f64,
}

/// The contour mirrored (x → −x) and traversed backwards from the same start point, so that it
/// stays positively oriented: point `i` is the mirror of point `(n − i) mod n`.
pub(crate) fn mirrored(contour: &[Point]) -> Vec<Point> {
    let n = contour.len();
    (0..n)
        .map(|i| {
            let p = contour[(n - i) % n];
            [-p[0], p[1]]
        })
        .collect()
}

/// The angle of the direction from the contour's vertex centroid to its first point (for a
/// [`Shape`](crate::Shape)'s contour, the canonical start: the point farthest from the area
/// centroid), radians. 0 when they coincide.
pub(crate) fn canonical_angle(contour: &[Point]) -> f64 {
    let n = contour.len().max(1) as f64;
    let mx = contour.iter().map(|p| p[0]).sum::<f64>() / n;
    let my = contour.iter().map(|p| p[1]).sum::<f64>() / n;
    contour
        .first()
        .map_or(0.0, |p| (p[1] - my).atan2(p[0] - mx))
}

fn centred(points: &[Point]) -> Vec<Point> {
    let n = points.len().max(1) as f64;
    let mx = points.iter().map(|p| p[0]).sum::<f64>() / n;
    let my = points.iter().map(|p| p[1]).sum::<f64>() / n;
    points.iter().map(|p| [p[0] - mx, p[1] - my]).collect()
}

/// The candidate poses of `b` relative to `a`, best first (step 1 of "Pose" in the crate
/// root's documentation).
pub(crate) fn candidates(
    a: &MatchInput,
    b: &MatchInput,
    reflection: bool,
    count: usize,
) -> Vec<PoseCandidate> {
    let sides: &[bool] = if reflection { &[false, true] } else { &[false] };
    candidates_on(a, b, sides, count)
}

/// At most this many of the mirrored poses are screened for [`MatchParams::mirror_check`]
/// (the best of the mirrored shift scan's peaks). One: on the groups of `benches/group_gt.py
/// --mirror` (seed 0, held out) two gave the same flags, and `mm.landmark` of 100 mixed MPEG-7
/// masks took 7.0 s with two, 6.4 s with one and 5.8 s without the check (240 Momocs hearts:
/// 2.43, 2.37 and 2.32 s).
pub const MIRROR_CANDIDATES: usize = 1;

/// The mirrored poses that [`MatchParams::mirror_check`] screens, best first.
pub(crate) fn mirror_candidates(a: &MatchInput, b: &MatchInput) -> Vec<PoseCandidate> {
    let mut out = candidates_on(a, b, &[true], MIRROR_CANDIDATES);
    out.truncate(MIRROR_CANDIDATES);
    out
}

/// [`candidates`] among the poses unmirrored (`false` in `sides`) and mirrored (`true`).
fn candidates_on(
    a: &MatchInput,
    b: &MatchInput,
    sides: &[bool],
    count: usize,
) -> Vec<PoseCandidate> {
    let r = super::REFERENCE_POINTS
        .min(a.contour.len())
        .min(b.contour.len());
    let za = centred(&reference_points_n(&a.contour, r));
    let na: f64 = za.iter().map(|p| p[0] * p[0] + p[1] * p[1]).sum();
    let mut found: Vec<PoseCandidate> = Vec::new();
    for &reflected in sides {
        let zb = if reflected {
            centred(&reference_points_n(&mirrored(&b.contour), r))
        } else {
            centred(&reference_points_n(&b.contour, r))
        };
        let nb: f64 = zb.iter().map(|p| p[0] * p[0] + p[1] * p[1]).sum();
        let norm = (na * nb).sqrt();
        if norm.is_nan() || norm <= 0.0 {
            continue;
        }
        let sums = shift_scan(&za, &zb);
        let score: Vec<f64> = sums
            .iter()
            .map(|&(re, im)| f64::hypot(re, im) / norm)
            .collect();
        let angle = |s: usize| sums[s].1.atan2(sums[s].0);
        let before = found.len();
        for s in 0..r {
            let (prev, next) = (score[(s + r - 1) % r], score[(s + 1) % r]);
            if score[s] >= prev && score[s] > next {
                found.push(PoseCandidate {
                    rotation: angle(s),
                    reflected,
                    score: score[s],
                    start: s as f64 / r as f64,
                });
            }
        }
        if found.len() == before {
            // A flat scan (a circle): the first best shift.
            let s = (0..r).fold(0, |b, s| if score[s] > score[b] { s } else { b });
            found.push(PoseCandidate {
                rotation: angle(s),
                reflected,
                score: score[s],
                start: s as f64 / r as f64,
            });
        }
    }
    found.sort_by(|x, y| {
        y.score
            .total_cmp(&x.score)
            .then(x.reflected.cmp(&y.reflected))
            .then(x.rotation.total_cmp(&y.rotation))
    });
    let mut out: Vec<PoseCandidate> = Vec::new();
    // The best `count`; then, past them, the peaks that fit about as well as the best: the
    // copies of a near-symmetric shape (a k-armed device or star has k near-equal peaks, and the
    // right copy may rank anywhere among them). One candidate (the groupwise cost table's fast
    // estimate) takes no copies.
    let best_misfit = found.first().map_or(0.0, |c| 1.0 - c.score);
    for c in found {
        if out.len() >= count
            && (count <= 1
                || out.len() >= MAX_CANDIDATES
                || 1.0 - c.score > COPY_MISFIT_RATIO * best_misfit)
        {
            break;
        }
        let near = out.iter().any(|o| {
            o.reflected == c.reflected && angle_between(o.rotation, c.rotation) < MIN_SEPARATION
        });
        if !near {
            out.push(c);
        }
    }
    out
}

/// For every cyclic shift `s` of `zb`, `Σ_k za[k] · conj(zb[(k + s) mod r])` as `(re, im)`,
/// summed in the order of `k`.
///
/// The scan is most of a one-candidate match (the groupwise cost table's). `b`'s coordinates
/// are laid out twice over, so that a shift reads a plain slice with no index modulo, and in
/// two arrays, x and y, so that eight neighbouring shifts are summed side by side from
/// neighbouring values (vector arithmetic; their chains of additions overlap). Every lane's sum
/// is one shift's, in the order of `k`: the same bit for bit as one shift at a time. On the 240
/// Momocs hearts `mm.landmark` took 2.3 s, against 2.6 s with one shift at a time from the
/// doubled slice and 4.4 s with the modulo.
fn shift_scan(za: &[Point], zb: &[Point]) -> Vec<(f64, f64)> {
    const L: usize = 8;
    let r = zb.len();
    if r == 0 {
        return Vec::new();
    }
    // Twice over and L more, so that the last lanes' reads stay in bounds.
    let (bx, by): (Vec<f64>, Vec<f64>) = (0..2 * r + L)
        .map(|k| zb[k % r])
        .map(|q| (q[0], q[1]))
        .unzip();
    let mut sums = vec![(0.0, 0.0); r];
    for s0 in (0..r).step_by(L) {
        let (mut re, mut im) = ([0.0; L], [0.0; L]);
        for (k, p) in za.iter().enumerate() {
            let (qx, qy) = (&bx[s0 + k..s0 + k + L], &by[s0 + k..s0 + k + L]);
            for l in 0..L {
                // p · conj(q)
                re[l] += p[0] * qx[l] + p[1] * qy[l];
                im[l] += p[1] * qx[l] - p[0] * qy[l];
            }
        }
        for l in 0..L.min(r - s0) {
            sums[s0 + l] = (re[l], im[l]);
        }
    }
    sums
}

/// Absolute difference of two angles, in [0, π].
pub fn angle_between(x: f64, y: f64) -> f64 {
    let d = (x - y).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

/// `b` in the pose `(rotation, reflected)`, with its descriptors recomputed there, and for each
/// sample position of the result the sample position of `b` it came from.
pub(crate) fn transformed(
    b: &MatchInput,
    rotation: f64,
    reflected: bool,
) -> Result<(MatchInput, Vec<usize>)> {
    let n = b.contour.len();
    let (c, s) = (rotation.cos(), rotation.sin());
    let rot = |p: Point| [c * p[0] - s * p[1], s * p[0] + c * p[1]];
    let mirror = |p: Point| if reflected { [-p[0], p[1]] } else { p };
    let (contour, samples, map, tangents) = if reflected {
        let contour: Vec<Point> = mirrored(&b.contour).into_iter().map(rot).collect();
        let mut idx: Vec<(usize, usize)> = b
            .samples
            .iter()
            .enumerate()
            .map(|(k, &i)| ((n - i) % n, k))
            .collect();
        idx.sort_unstable();
        let samples = idx.iter().map(|x| x.0).collect();
        let map = idx.iter().map(|x| x.1).collect();
        let tangents = b
            .tangents
            .iter()
            .map(|t| [(n - t[1]) % n, (n - t[0]) % n])
            .collect();
        (contour, samples, map, tangents)
    } else {
        let contour: Vec<Point> = b.contour.iter().map(|&p| rot(p)).collect();
        (
            contour,
            b.samples.clone(),
            (0..b.samples.len()).collect(),
            b.tangents.clone(),
        )
    };
    let endings = b.endings.iter().map(|&p| rot(mirror(p))).collect();
    // A rotation can overflow a huge coordinate: the turned points are checked again.
    let input = MatchInput::build(
        Contour::new(contour)?,
        samples,
        endings,
        tangents,
        &b.shape_context,
        Some(b.scale),
    )?;
    Ok((input, map))
}

/// The rotation (radians) that best superimposes the points `q` onto `p` (centred, least
/// squares, equal weights), or `None` when it is undetermined.
pub(crate) fn procrustes_rotation(p: &[Point], q: &[Point]) -> Option<f64> {
    if p.len() != q.len() || p.len() < 2 {
        return None;
    }
    let (p, q) = (centred(p), centred(q));
    let (mut re, mut im) = (0.0, 0.0);
    for (x, y) in p.iter().zip(&q) {
        re += x[0] * y[0] + x[1] * y[1];
        im += x[1] * y[0] - x[0] * y[1];
    }
    (re.hypot(im) > 0.0).then(|| im.atan2(re))
}

/// The rotation that best superimposes the matched samples of `b` onto those of `a`
/// ([`procrustes_rotation`] of the pairs' positions); `b_sample` maps a pair's second index to
/// the sample position of `b` it stands for.
pub(crate) fn pairs_rotation(
    a: &MatchInput,
    b: &MatchInput,
    pairs: &[[usize; 2]],
    b_sample: impl Fn(usize) -> usize,
) -> Option<f64> {
    let pa: Vec<Point> = pairs
        .iter()
        .map(|&[i, _]| a.contour[a.samples[i]])
        .collect();
    let pb: Vec<Point> = pairs
        .iter()
        .map(|&[_, j]| b.contour[b.samples[b_sample(j)]])
        .collect();
    procrustes_rotation(&pa, &pb)
}

/// The best of the candidate poses (see [`pose`]), with its refinement: the match (pairs,
/// anchors and segments in `b`'s own sample positions) and `b` turned into the chosen pose,
/// which the elastic refinement of the match registers against `a`.
///
/// `b_table`: `b`'s [`Turnable`] when the caller already has it (one `b` matched against many
/// `a`); else it is built here if an unmirrored pose needs it.
///
/// `mirrors`: mirrored poses to screen only for [`Correspondence::mirror_margin`] (never
/// chosen; [`MatchParams::mirror_check`]).
pub(super) fn best_pose(
    a: &MatchInput,
    b: &MatchInput,
    b_table: Option<&Turnable>,
    params: &MatchParams,
    poses: &[Trial],
    mirrors: &[Trial],
) -> Result<(Correspondence, Turned)> {
    // Candidates are compared by their elastic energy ([`refine::energy`]), the mean χ² per
    // pair breaking ties and standing in where the energy is undefined (see [`pose`]).
    let mut best: Option<(Key, Framed)> = None;
    // The inputs' thickness profiles at the ranking's grid (only where poses are ranked).
    let thick = (params.pose_candidates > 1).then(|| Profiles::new(a, b));
    let thick = thick.as_ref();
    // Every screened pose with its key, in the order tried.
    let mut screened: Vec<Tried> = Vec::new();
    let consider = |f: Framed, best: &mut Option<(Key, Framed)>, screened: &mut Vec<Tried>| {
        let key = f.key();
        screened.push((f.trial(), key));
        if best.as_ref().is_none_or(|(k, _)| key.better_than(k)) {
            *best = Some((key, f));
        }
    };
    // b's descriptors for any rotation (for the unmirrored poses): the table costs about as
    // many instructions as one pose's descriptors computed directly, each pose from it a tenth.
    let own;
    let table = match b_table {
        _ if poses.iter().all(|t| t.reflected) => None,
        Some(t) => Some(t),
        None => {
            own = Turnable::new(b)?;
            Some(&own)
        }
    };
    // Screening on a sparser `b`: when it offers several times as many candidates as `a` has
    // samples (the dense candidates of [`Method::Medial`]), the poses are screened on every k-th
    // of them, and only the contenders are matched on all.
    // One pose and no refinement of it (one candidate: the groupwise cost table) leave nothing
    // to screen: the sparse match would only be followed by the full one.
    let k = b.samples.len() / a.samples.len().max(1);
    let single = poses.len() == 1 && params.pose_candidates <= 1;
    let (sparse, sparse_table);
    let (screen, screen_table) = if k >= 2 && params.method == Method::Medial && !single {
        let rows: Vec<usize> = (0..b.samples.len()).step_by(k).collect();
        sparse = b.with_samples(&rows)?;
        sparse_table = table.map(|t| t.with_samples(&rows));
        (&sparse, sparse_table.as_ref())
    } else {
        (b, table)
    };
    for &trial in poses {
        consider(
            Framed::new(a, screen, screen_table, params, thick, trial)?,
            &mut best,
            &mut screened,
        );
    }
    if matches!(params.pose, Pose::Auto | Pose::Near(_)) && params.pose_candidates > 1 {
        // Refinement: the rotation that superimposes the chosen pairs (in the frame they were
        // matched in).
        let delta = best
            .as_ref()
            .and_then(|(_, f)| pairs_rotation(a, &f.bt, &f.m.pairs, |j| j).map(|d| (f.trial(), d)));
        if let Some((trial, delta)) = delta {
            if delta.abs() > REFINE_MIN_ANGLE {
                let turned = Trial {
                    rotation: trial.rotation + delta,
                    ..trial
                };
                consider(
                    Framed::new(a, screen, screen_table, params, thick, turned)?,
                    &mut best,
                    &mut screened,
                );
            }
        }
    }
    let (best_key, best) =
        best.ok_or_else(|| Error::Infeasible("no pose candidate could be matched".to_string()))?;
    let mirror = mirror_margin(a, screen, params, mirrors, best_key.energy);
    let chosen = best.trial();
    if std::ptr::eq(screen, b) {
        let (mut m, e, bt) = best.into_posed(b);
        m.energy = e;
        m.pose_margin = pose_margin(&m, &[(&screened[..], Some(best_key.energy))]);
        m.mirror_margin = mirror;
        return Ok((m, bt));
    }
    drop(best);
    // The contenders: the screened poses whose energy is within CONTENDER_RATIO of the best.
    // The sparse screen's energies are noisy (a coarser match), so when several poses are
    // close they are ranked again on all of `b`'s candidates (step 4 of "Pose").
    let mut contenders: Vec<Trial> = vec![chosen];
    if best_key.rank.is_finite() {
        for &(trial, key) in &screened {
            if key.rank <= CONTENDER_RATIO * best_key.rank
                && !contenders.iter().any(|c| c.same_pose(&trial))
            {
                contenders.push(trial);
            }
        }
    }
    let mut framed: Vec<(Key, Framed)> = Vec::new();
    for &trial in &contenders {
        let f = Framed::new(a, b, table, params, thick, trial)?;
        framed.push((f.key(), f));
    }
    let fine = tie_break(a, &framed);
    // The winner: the best of the tie-broken contenders if a tie was broken, else of all.
    let keys: Vec<(usize, Key)> = if fine.is_empty() {
        framed.iter().map(|(k, _)| *k).enumerate().collect()
    } else {
        fine
    };
    let winner = keys
        .iter()
        .fold(None, |w: Option<(usize, Key)>, &(i, k)| match w {
            Some((j, kj)) if !k.better_than(&kj) => Some((j, kj)),
            _ => Some((i, k)),
        })
        .map(|(i, _)| i)
        .ok_or_else(|| Error::Infeasible("no pose candidate could be matched".to_string()))?;
    // The margin is taken from the contenders' energies at the ranking resolution (against the
    // chosen one's) and the screened-only poses' (against the best screened), so that its scale
    // does not depend on whether a tie was broken: when the winner is one of two distinct tied
    // poses, the other is within TIE_RATIO there, so the margin stays below it.
    let ranked: Vec<Tried> = framed.iter().map(|(k, f)| (f.trial(), *k)).collect();
    let screened_only: Vec<Tried> = screened
        .into_iter()
        .filter(|(t, _)| !contenders.iter().any(|c| c.same_pose(t)))
        .collect();
    let (_, f) = framed.swap_remove(winner);
    let (mut m, e, bt) = f.into_posed(b);
    m.energy = e;
    let groups = [
        (&ranked[..], m.energy),
        (&screened_only[..], Some(best_key.energy)),
    ];
    m.pose_margin = pose_margin(&m, &groups);
    m.mirror_margin = mirror;
    Ok((m, bt))
}

/// [`Correspondence::mirror_margin`]: the least energy of the mirrored poses `mirrors`,
/// screened on `screen` as the unmirrored poses were, over `best` (the best screened energy),
/// [`MARGIN_FLOOR`] added to both. A mirrored pose that cannot be matched is passed over; `None`
/// when no energy is defined (or no mirrors were given).
fn mirror_margin(
    a: &MatchInput,
    screen: &MatchInput,
    params: &MatchParams,
    mirrors: &[Trial],
    best: f64,
) -> Option<f64> {
    if !best.is_finite() {
        return None;
    }
    mirrors
        .iter()
        .filter_map(|&t| Framed::new(a, screen, None, params, None, t).ok()?.energy)
        .filter(|e| e.is_finite())
        .reduce(f64::min)
        .map(|e| (e + MARGIN_FLOOR) / (best + MARGIN_FLOOR))
}

/// The tie-break (step 5 of "Pose"): when the contenders within [`TIE_RATIO`] of the best
/// energy include two distinct poses, those contenders with their keys at [`TIE_POINTS`]
/// (indices into `framed`); empty when no tie is broken. A near-duplicate of the best (its
/// refined rotation) is the same pose; the copies of a near-symmetric shape differ in detail
/// that the coarser grid smooths over.
fn tie_break(a: &MatchInput, framed: &[(Key, Framed)]) -> Vec<(usize, Key)> {
    let best = framed
        .iter()
        .map(|(k, _)| k.rank)
        .fold(f64::INFINITY, f64::min);
    if !best.is_finite() {
        return Vec::new();
    }
    let close: Vec<usize> = (0..framed.len())
        .filter(|&i| framed[i].0.rank <= TIE_RATIO * best)
        .collect();
    let pose = |i: usize| (framed[i].1.m.rotation, framed[i].1.m.reflected);
    let tied = close
        .iter()
        .any(|&i| close.iter().any(|&j| i < j && distinct(pose(i), pose(j))));
    let points = framed.first().map_or(0, |(_, f)| {
        TIE_POINTS.min(a.contour.len()).min(f.bt.contour.len())
    });
    if !tied || points <= POSE_ENERGY_POINTS {
        return Vec::new();
    }
    let fine: Vec<(usize, Key)> = close
        .iter()
        .filter_map(|&i| {
            let (key, f) = &framed[i];
            refine::energy(a, &f.bt, &f.m.pairs, points, TIE_BAND).map(|e| {
                let rank = e * key.weight;
                (
                    i,
                    Key {
                        rank,
                        energy: e,
                        ..*key
                    },
                )
            })
        })
        .collect();
    // Fewer than two: nothing to break a tie between, the coarser ranking stands.
    if fine.len() < 2 {
        Vec::new()
    } else {
        fine
    }
}

/// Two poses `(rotation, reflected)` are distinct when one is mirrored relative to the other or
/// they are at least [`MARGIN_SEPARATION`] apart.
fn distinct(x: (f64, bool), y: (f64, bool)) -> bool {
    x.1 != y.1 || angle_between(x.0, y.0) >= MARGIN_SEPARATION
}

/// Poses at least this far (radians, 60°) from the chosen one, or mirrored relative to it, are
/// the alternatives of [`Correspondence::pose_margin`].
pub const MARGIN_SEPARATION: f64 = std::f64::consts::FRAC_PI_3;

/// Added to both energies of a [`Correspondence::pose_margin`] ratio: energy differences below
/// this are at the resolution of the 256-point registration, and a ratio of two such energies
/// says nothing about the pose. A shape's exact symmetric copies (a four-armed star polygon,
/// turned and restarted) register at 1e-5 to 1.5e-5 through different medial maps, a ratio of
/// 1.5 with no floor; a star lopsided by 0.4 % at 1e-5 for the copy that lines up the
/// lopsidedness and 1.7e-4 to 2.4e-4 for the others, a ratio of 17. Before the ranking took the
/// registration's second pass, the first pass's fixed closing point had raised such energies
/// to 1.4e-4 to 3e-4 on all of `b`'s candidates and 1.0e-3 to 1.2e-3 on the sparse screen (a
/// lopsided star's poses), which kept their ratios near 1. A mask's own rasterisation costs more than the
/// floor: eight held-out MPEG-7 shapes against themselves turned 37° and rasterised again
/// register at 2.5e-3 to 1e-2 in the right pose.
pub const MARGIN_FLOOR: f64 = 1e-3;

/// The least energy of a distinct pose (see [`MARGIN_SEPARATION`]) over the chosen one's, each
/// ratio taken at one resolution: every group holds poses whose energies were taken alike, with
/// the energy they are measured against (the chosen match's, or the best of that group's
/// resolution); [`MARGIN_FLOOR`] is added to both energies of a ratio. `None` when the chosen energy is undefined or no distinct pose has one.
fn pose_margin(m: &Correspondence, groups: &[(&[Tried], Option<f64>)]) -> Option<f64> {
    m.energy.filter(|e| e.is_finite())?;
    let alternative =
        |&&(t, _): &&Tried| distinct((t.rotation, t.reflected), (m.rotation, m.reflected));
    let ratio = |x: f64, of: f64| (x + MARGIN_FLOOR) / (of + MARGIN_FLOOR);
    groups
        .iter()
        .filter_map(|&(entries, of)| of.filter(|e| e.is_finite()).map(|of| (entries, of)))
        .flat_map(|(entries, of)| {
            entries
                .iter()
                .filter(alternative)
                .filter(|(_, k)| k.energy.is_finite())
                .map(move |(_, k)| ratio(k.energy, of))
        })
        .fold(None, |acc: Option<f64>, x| {
            Some(acc.map_or(x, |a| a.min(x)))
        })
}

/// A tried pose and how its match ranks.
type Tried = (Trial, Key);

/// A pose to try: mirror `b` if `reflected`, then turn it by `rotation`; `start`, when the pose
/// comes from the shift scan, is where that shift puts `a`'s contour point 0 on the posed `b`'s
/// contour (a fraction of its points), which bounds the whole-contour fallback in that frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Trial {
    pub rotation: f64,
    pub reflected: bool,
    pub start: Option<f64>,
}

impl Trial {
    /// The same rotation and mirroring (whatever the start).
    fn same_pose(&self, other: &Trial) -> bool {
        self.rotation == other.rotation && self.reflected == other.reflected
    }
}

/// How a pose candidate's match ranks: by its elastic energy times its thickness weight
/// ([`thickness_weight`]; infinite where the energy is undefined), then by the mean χ² per pair.
#[derive(Clone, Copy, Debug)]
struct Key {
    rank: f64,
    /// The registration energy alone (infinite where undefined): what
    /// [`Correspondence::pose_margin`] and [`Correspondence::mirror_margin`] compare, so that
    /// they say how well another pose registers, whatever the thicknesses.
    energy: f64,
    mean_cost: f64,
    /// The thickness weight the energy was multiplied by (the tie-break's energy at another
    /// resolution takes the same).
    weight: f64,
}

impl Key {
    fn better_than(&self, other: &Key) -> bool {
        self.rank < other.rank || (self.rank == other.rank && self.mean_cost < other.mean_cost)
    }
}

/// The factor a pose's energy is multiplied by for its rank, `1 + misfit / THICKNESS_SCALE`:
/// the misfit is the mean absolute difference of the two outlines' log-thickness profiles along
/// the energy's registration path ([`thickness::misfit`](super::thickness::misfit)), so outlines
/// equally thick all along keep their energy (step 2 of "Pose" in the crate root's
/// documentation).
fn thickness_weight(misfit: f64) -> f64 {
    1.0 + misfit / THICKNESS_SCALE
}

/// The thickness misfit at which a pose's rank is twice its energy (a pose ranks by its energy
/// times `1 + misfit / THICKNESS_SCALE`; step 2 of "Pose" in the crate root's documentation).
/// Chosen on the 200 Momocs tuning pairs of `benches/landmark_transfer.py` (seed 1): 0.05 and
/// 0.1 measured the same, 0.3 turned 5 of the fishes instead of 3. The weight's power was tried
/// too: `(1 + misfit / 0.1)` squared turned 12 hearts against 9 and 5 fishes, to the power 1.5
/// 11 and 5, its square root 9 and 5.
pub const THICKNESS_SCALE: f64 = 0.1;

/// The thickness profiles ([`thickness::profile`](super::thickness::profile)) of `a` and `b` at
/// the pose ranking's grid, `b`'s for its mirror image too; a turned `b` has `b`'s.
pub(super) struct Profiles {
    a: Vec<f64>,
    b: Vec<f64>,
    b_mirrored: Vec<f64>,
}

impl Profiles {
    fn new(a: &MatchInput, b: &MatchInput) -> Profiles {
        let r = POSE_ENERGY_POINTS.min(a.contour.len()).min(b.contour.len());
        let pa = super::thickness::profile(&refine::grid(&a.contour, r));
        let pb = super::thickness::profile(&refine::grid(&b.contour, r));
        Profiles {
            a: pa,
            b_mirrored: super::thickness::mirrored(&pb),
            b: pb,
        }
    }

    fn b(&self, reflected: bool) -> &[f64] {
        if reflected {
            &self.b_mirrored
        } else {
            &self.b
        }
    }
}

/// Screened poses whose energy is within this factor of the best are ranked again on all of
/// `b`'s candidates (step 4 of "Pose" in the crate root's documentation). 2 rather than the
/// earlier 1.5 since the ranking's band is wide: on the 200 Momocs tuning pairs the fishes'
/// transfer error fell from 0.225 / 0.054 / 0.679 (mean / median / p90 of √area) to 0.211 /
/// 0.053 / 0.653 (3: the same as 2), the hearts, the ground-truth tuning split and the tuning
/// devices the same or better, at no time measurable in `benches/compare_matching.py`.
pub const CONTENDER_RATIO: f64 = 2.0;

/// Grid points of the elastic energy that ranks pose candidates.
const POSE_ENERGY_POINTS: usize = 256;

/// Contenders whose energy is within this factor of the best are ranked again by their energy
/// at 1024 points (step 5 of "Pose" in the crate root's documentation).
pub const TIE_RATIO: f64 = 1.25;

/// Half-width of the tie-break's band around each contender's medial map, as a fraction of the
/// perimeter: narrower than the ranking's ([`refine::REFINE_BAND`], 20 %), so that it compares
/// the copies of a near-symmetric shape near their own medial maps. (The wide band there, found
/// coarse to fine, measured worse on the tuning devices: clean mean 16.7 against 16.2 % of
/// √area, as many pairs wrong.)
const TIE_BAND: f64 = 0.04;

/// Grid points of the tie-break's energy (at most the dense contours' points; no tie-break
/// when that is not more than [`POSE_ENERGY_POINTS`]).
const TIE_POINTS: usize = 1024;

/// Refinement rotations smaller than this (radians, 1°) are not re-matched.
const REFINE_MIN_ANGLE: f64 = std::f64::consts::PI / 180.0;

/// A pose's match in the frame of the turned `b` (`bt`: `b` mirrored if asked, then rotated,
/// its descriptors taken there; `map` from `bt`'s sample positions to `b`'s), kept whole so that
/// its energy can be taken again at another resolution ([`best_pose`]'s tie-break).
struct Framed {
    m: Correspondence,
    energy: Option<f64>,
    /// The thickness weight of that energy ([`thickness_weight`]; 1 without profiles).
    weight: f64,
    /// The path of that energy, which the refinement's coarse stage starts from.
    coarse: Option<refine::CoarsePath>,
    bt: MatchInput,
    map: Vec<usize>,
    /// The start the fallback was bounded by (see [`Trial`]).
    start: Option<f64>,
}

impl Framed {
    /// `table`: `b`'s descriptors for any rotation, used for an unmirrored pose.
    fn new(
        a: &MatchInput,
        b: &MatchInput,
        table: Option<&Turnable>,
        params: &MatchParams,
        thick: Option<&Profiles>,
        Trial {
            rotation,
            reflected,
            start,
        }: Trial,
    ) -> Result<Framed> {
        let (bt, map) = match table {
            Some(t) if !reflected => (b.turned(rotation, t)?, (0..b.samples.len()).collect()),
            _ => transformed(b, rotation, reflected)?,
        };
        let mut m = match_in_frame(a, &bt, params, start)?;
        // One candidate has nothing to be ranked against (see MatchParams::pose_candidates).
        let (energy, coarse) = if params.pose_candidates > 1 {
            refine::energy_and_path(a, &bt, &m.pairs, POSE_ENERGY_POINTS, refine::REFINE_BAND)
                .unzip()
        } else {
            (None, None)
        };
        let weight = match (thick, &coarse) {
            (Some(p), Some(c)) => thickness_weight(c.thickness_misfit(&p.a, p.b(reflected))),
            _ => 1.0,
        };
        m.rotation = rotation;
        m.reflected = reflected;
        Ok(Framed {
            m,
            energy,
            weight,
            coarse,
            bt,
            map,
            start,
        })
    }

    /// How this pose ranks.
    fn key(&self) -> Key {
        Key {
            rank: self.energy.map_or(f64::INFINITY, |e| e * self.weight),
            energy: self.energy.unwrap_or(f64::INFINITY),
            mean_cost: self.m.cost / self.m.pairs.len().max(1) as f64,
            weight: self.weight,
        }
    }

    /// The pose this match was made in.
    fn trial(&self) -> Trial {
        Trial {
            rotation: self.m.rotation,
            reflected: self.m.reflected,
            start: self.start,
        }
    }

    /// The match with its pairs, anchors and segments in `b`'s own sample positions, its energy,
    /// and `b` in the pose with the pairs in its sample positions.
    fn into_posed(self, b: &MatchInput) -> (Correspondence, Option<f64>, Turned) {
        let Framed {
            mut m,
            energy,
            coarse,
            bt,
            map,
            ..
        } = self;
        let turned = Turned {
            input: bt,
            pairs: m.pairs.clone(),
            coarse,
        };
        if m.reflected {
            for p in &mut m.pairs {
                p[1] = map[p[1]];
            }
            m.positions_b = m.pairs.iter().map(|&[_, j]| b.samples[j] as f64).collect();
            for x in &mut m.anchors {
                x.b = map[x.b];
            }
            for g in &mut m.segments {
                g.b = [map[g.b[0]], map[g.b[1]]];
            }
        }
        (m, energy, turned)
    }
}

/// `b` in a pose (mirrored if asked, then rotated, with all of the candidates it was given),
/// and the match's pairs in its sample positions (the order of the match's own pairs).
pub(super) struct Turned {
    pub input: MatchInput,
    pub pairs: Vec<[usize; 2]>,
    /// The path of the pose's ranking energy ([`refine::energy_and_path`]) on `input` and
    /// `pairs`, if it was taken.
    pub coarse: Option<refine::CoarsePath>,
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn mirrored_contour_stays_positive_and_starts_at_the_same_point() {
        let c: Vec<Point> = (0..40)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 40.0;
                [3.0 * t.cos() + 0.5 * (2.0 * t).cos(), t.sin()]
            })
            .collect();
        let m = mirrored(&c);
        assert!(crate::geometry::signed_area(&m) > 0.0);
        assert_eq!(m[0], [-c[0][0], c[0][1]]);
        assert_eq!(mirrored(&m), c);
    }

    #[test]
    fn the_shift_scan_sums_as_one_shift_at_a_time() {
        let mut rng = crate::rng::SplitMix64::new(5);
        for r in [1usize, 2, 7, 128] {
            let mut pts = || -> Vec<Point> {
                (0..r)
                    .map(|_| [rng.next_f64() - 0.5, 3.0 * rng.next_f64()])
                    .collect()
            };
            let (za, zb) = (pts(), pts());
            let got = shift_scan(&za, &zb);
            for (s, &(re, im)) in got.iter().enumerate() {
                let (mut x, mut y) = (0.0f64, 0.0f64);
                for (k, p) in za.iter().enumerate() {
                    let q = zb[(k + s) % r];
                    x += p[0] * q[0] + p[1] * q[1];
                    y += p[1] * q[0] - p[0] * q[1];
                }
                assert_eq!(
                    (re.to_bits(), im.to_bits()),
                    (x.to_bits(), y.to_bits()),
                    "r {r} s {s}"
                );
            }
        }
    }

    #[test]
    fn equal_energies_rank_by_how_well_the_thicknesses_agree() {
        assert_eq!(thickness_weight(0.0), 1.0);
        assert!((thickness_weight(THICKNESS_SCALE) - 2.0).abs() < 1e-12);
        let key = |energy: f64, misfit: f64| Key {
            rank: energy * thickness_weight(misfit),
            energy,
            mean_cost: 0.5,
            weight: thickness_weight(misfit),
        };
        // The same registration energy: the pose that pairs thick with thick wins; an energy
        // far lower still wins over a small misfit.
        assert!(key(0.02, 0.05).better_than(&key(0.02, 0.2)));
        assert!(key(0.005, 0.2).better_than(&key(0.02, 0.05)));
    }

    #[test]
    fn procrustes_rotation_recovers_a_rotation() {
        let p: Vec<Point> = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.5, 3.0]];
        for deg in [-170.0f64, -45.0, 0.0, 30.0, 179.0] {
            let t = deg.to_radians();
            let q: Vec<Point> = p
                .iter()
                .map(|v| {
                    [
                        t.cos() * v[0] - t.sin() * v[1] + 5.0,
                        t.sin() * v[0] + t.cos() * v[1] - 2.0,
                    ]
                })
                .collect();
            // Rotating q by the answer gives p's orientation back: answer = -t.
            let r = procrustes_rotation(&p, &q).unwrap();
            assert!(angle_between(r, -t) < 1e-12, "{deg}: {r}");
        }
    }
}
