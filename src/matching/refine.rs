//! Elastic refinement of a correspondence ([`Method::Medial`](super::Method), the last stage):
//! the partners on `b` are moved off the sample grid to where the outline's geometry says they
//! belong.
//!
//! Described in the crate root's documentation ("Elastic refinement").

use super::{pose, MatchInput};
use crate::geometry::Point;

/// Points per contour in the refinement grid (at most the dense contour's). Chosen on the
/// tuning split of `benches/correspondence_gt.py` (mean error in % of √area, clean / noisy):
/// 128 points 1.26 / 1.43, 256: 0.70 / 0.86, 512: 0.41 / 0.54, 1024: 0.29 / 0.43 — the grid
/// spacing is the error floor, so the whole dense contour is used.
pub const REFINE_POINTS: usize = 1024;
/// Half-width of the band around the medial map, as a fraction of the perimeter, for the pose
/// ranking's energies and the refinement's coarse stage. Wide, so that a pose is ranked by how well the
/// outlines register near it rather than by how well its medial map happens to run: at 0.04
/// (the earlier value; 3–8 % had measured the same on the ground-truth tuning split) the
/// energy of the right pose was often high only because its medial map was poor. On the 200
/// Momocs tuning pairs (seed 1) of `benches/landmark_transfer.py`, 0.04 → 0.2 took the hearts'
/// transfer error from 0.122 / 0.034 / 0.165 (mean / median / p90 of √area) to 0.097 / 0.032 /
/// 0.122 and the fishes' from 0.230 / 0.056 / 0.672 to 0.225 / 0.054 / 0.679 (the ranking's
/// band alone: 0.1 gave the hearts 0.108 mean, 0.2 0.099, 0.3 and wider the fishes 0.235), with
/// the ground-truth tuning split unchanged but for one pair already wrong (a near-symmetric
/// device taking another copy).
pub const REFINE_BAND: f64 = 0.2;

const STEPS: [(usize, usize); 7] = [(1, 1), (1, 2), (2, 1), (1, 3), (3, 1), (2, 3), (3, 2)];

/// `count` points of even arc length along a uniformly spaced dense closed contour, starting at
/// contour parameter 0, scaled to total length 1 (centroid unchanged).
pub(crate) fn grid(contour: &[Point], count: usize) -> Vec<Point> {
    let n = contour.len();
    let per = crate::geometry::perimeter(contour).max(f64::MIN_POSITIVE);
    (0..count)
        .map(|k| {
            let t = k as f64 * n as f64 / count as f64;
            let p = point_at(contour, t);
            [p[0] / per, p[1] / per]
        })
        .collect()
}

/// The point of a closed polyline at continuous contour parameter `t`: `k + f` is `f` of the
/// way from point `k` to `k + 1` (cyclic).
pub fn point_at(contour: &[Point], t: f64) -> Point {
    let n = contour.len();
    let t = t.rem_euclid(n as f64);
    let i = (t.floor() as usize).min(n - 1);
    let f = t - i as f64;
    let (p, q) = (contour[i], contour[(i + 1) % n]);
    [p[0] + f * (q[0] - p[0]), p[1] + f * (q[1] - p[1])]
}

/// Piecewise-linear map through knots `(x, y)` (x increasing within one period `px` from the
/// first knot, y increasing within one period `py`), extended periodically: `f(q + px) =
/// f(q) + py`.
fn knot_map(xs: &[f64], ys: &[f64], px: f64, py: f64, q: f64) -> f64 {
    let k = xs.len();
    let x0 = xs[0];
    let turns = ((q - x0) / px).floor();
    let u = q - turns * px;
    turns * py + knot_map_once(xs, ys, px, py, u, k)
}

fn knot_map_once(xs: &[f64], ys: &[f64], px: f64, py: f64, u: f64, k: usize) -> f64 {
    let pos = xs.partition_point(|&x| x <= u);
    let (xa, ya, xb, yb) = if pos == 0 {
        (xs[k - 1] - px, ys[k - 1] - py, xs[0], ys[0])
    } else if pos == k {
        (xs[k - 1], ys[k - 1], xs[0] + px, ys[0] + py)
    } else {
        (xs[pos - 1], ys[pos - 1], xs[pos], ys[pos])
    };
    if xb - xa <= 0.0 {
        return ya;
    }
    ya + (u - xa) / (xb - xa) * (yb - ya)
}

/// A chord `v`'s length and square-root velocity `q = v / √|v|` (zero for a point's chord).
#[inline(always)]
fn srv(v: Point) -> (f64, f64, f64) {
    let l = (v[0] * v[0] + v[1] * v[1]).sqrt();
    let s = l.sqrt();
    if s > 0.0 {
        (l, v[0] / s, v[1] / s)
    } else {
        (l, 0.0, 0.0)
    }
}

/// The square-root-velocity distance of two chords `A`, `B` from their lengths and square-root
/// velocities ([`srv`]): `|q_A − q_B|² = |A| + |B| − 2 q_A·q_B`, which is
/// `|A| + |B| − 2 A·B / √(|A| |B|)` — no square root or division per cell of the programme.
#[inline(always)]
fn step_cost(la: f64, ax: f64, ay: f64, lb: f64, bx: f64, by: f64) -> f64 {
    la + lb - 2.0 * (ax * bx + ay * by)
}

/// The chords of a closed grid for the step lengths 1..=3, so that [`pass`] does not recompute
/// them in every cell: the chord `d` of point `k` runs from point `k` to point `k + d` (indices
/// cyclic); `len[d - 1][k]` is its length and `qx`, `qy` its square-root velocity `v / √|v|`
/// (zero for a point's chord), kept apart so that a row's loop reads them contiguously.
struct Chords {
    len: [Vec<f64>; 3],
    qx: [Vec<f64>; 3],
    qy: [Vec<f64>; 3],
}

impl Chords {
    /// The chords starting at points `0..count` of the closed grid `g` (indices taken cyclically,
    /// so `count` may exceed the grid: b's columns are unrolled).
    fn new(g: &[Point], count: usize) -> Chords {
        let n = g.len();
        let make = |d: usize| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
            let mut len = Vec::with_capacity(count);
            let mut qx = Vec::with_capacity(count);
            let mut qy = Vec::with_capacity(count);
            for k in 0..count {
                let (p, q) = (g[k % n], g[(k + d) % n]);
                let (l, x, y) = srv([q[0] - p[0], q[1] - p[1]]);
                len.push(l);
                qx.push(x);
                qy.push(y);
            }
            (len, qx, qy)
        };
        let (l1, x1, y1) = make(1);
        let (l2, x2, y2) = make(2);
        let (l3, x3, y3) = make(3);
        Chords {
            len: [l1, l2, l3],
            qx: [x1, x2, x3],
            qy: [y1, y2, y3],
        }
    }
}

/// One pass: the cheapest path from `(0, start)` to `(r, start + r)` (b unrolled) within
/// `center(i) ± band` (unrolled b grid units). Returns the path's nodes `(i, j)`, j unrolled.
///
/// Each cell tries the [`STEPS`]; a step's cost is [`step_cost`] of the two chords it joins,
/// from the chords precomputed per grid ([`Chords`]). The loop runs step by step over a row
/// (not cell by cell) and keeps only each cell's least cost, which leaves its inner loop free
/// of index wrapping, band lookups and branches, so that it compiles to vector minima; the
/// path is then followed back by finding, at each of its cells, the first step (in [`STEPS`]
/// order) whose cost, computed again the same way, gives the cell's — the step a strict `<`
/// over the steps in order would have kept.
fn pass(
    ga: &[Point],
    gb: &[Point],
    start: usize,
    center: &[f64],
    band: usize,
) -> Option<(f64, Vec<(usize, usize)>)> {
    let r = ga.len();
    let cells = Band::new(r, start, center, band)?;
    let (lo, hi, off) = (&cells.lo, &cells.hi, &cells.off);
    let mut d = cells.start_costs(start);
    // b's chords unrolled over every column the band can reach, so no index wraps below.
    let ca = Chords::new(ga, r);
    let cb = Chords::new(gb, hi.iter().copied().max().unwrap_or(0) + 1);
    for i in 1..=r {
        let (jlo, jhi) = (lo[i], hi[i]);
        if jhi < jlo {
            continue; // the band holds no cell in this row: it stays unreachable
        }
        let (done, rest) = d.split_at_mut(off[i]);
        let row = &mut rest[..jhi + 1 - jlo];
        for &(di, dj) in &STEPS {
            if di > i {
                continue;
            }
            let pi = i - di;
            let (plo, phi) = (lo[pi], hi[pi]);
            let from_j = jlo.max(plo + dj);
            let to_j = jhi.min(phi + dj);
            if phi < plo || from_j > to_j {
                continue;
            }
            let count = to_j + 1 - from_j;
            let prev = &done[off[pi] + (from_j - dj - plo)..][..count];
            let (al, ax, ay) = (ca.len[di - 1][pi], ca.qx[di - 1][pi], ca.qy[di - 1][pi]);
            let bl = &cb.len[dj - 1][from_j - dj..][..count];
            let bx = &cb.qx[dj - 1][from_j - dj..][..count];
            let by = &cb.qy[dj - 1][from_j - dj..][..count];
            let row = &mut row[from_j - jlo..][..count];
            for k in 0..count {
                let c = prev[k] + step_cost(al, ax, ay, bl[k], bx[k], by[k]);
                row[k] = if c < row[k] { c } else { row[k] };
            }
        }
    }
    cells.cheapest_path(&d, start, |(i, j), (di, dj), from| {
        let (pi, pj) = (i - di, j - dj);
        from + step_cost(
            ca.len[di - 1][pi],
            ca.qx[di - 1][pi],
            ca.qy[di - 1][pi],
            cb.len[dj - 1][pj],
            cb.qx[dj - 1][pj],
            cb.qy[dj - 1][pj],
        )
    })
}

/// [`pass`], with the band doubled until it holds a path (at most to the whole grid, where the
/// diagonal always fits). A medial map that is steeper or flatter than the steps allow over a
/// stretch (a segment compressed onto a short arc of `b`, as the whole-contour fallback can
/// give) leaves its band with no path; the energy of such a pose would otherwise be undefined
/// and rank it last however well the outlines agree there.
fn widening_pass(
    ga: &[Point],
    gb: &[Point],
    start: usize,
    center: &[f64],
    band: usize,
) -> Option<(f64, Vec<(usize, usize)>)> {
    let r = ga.len();
    let mut band = band.max(1);
    loop {
        if let Some(found) = pass(ga, gb, start, center, band) {
            return Some(found);
        }
        if band >= r {
            return None;
        }
        band = (2 * band).min(r);
    }
}

/// The cells of a banded pass: row `i` (a's grid point) holds the columns `lo[i]..=hi[i]`
/// (b's grid, unrolled), `center(i) ± band` cut to the slopes a path can take from `start`;
/// the rows are stored one after another from `off[i]`. Shared by [`pass`] and its test oracle.
struct Band {
    lo: Vec<usize>,
    hi: Vec<usize>,
    off: Vec<usize>,
    size: usize,
}

impl Band {
    /// `None` when the band misses the path's start `(0, start)` or end `(r, start + r)`.
    fn new(r: usize, start: usize, center: &[f64], band: usize) -> Option<Band> {
        let lo: Vec<usize> = (0..=r)
            .map(|i| {
                let c = center[i].round() as i64 - band as i64;
                c.max((start + i / 3) as i64) as usize
            })
            .collect();
        let hi: Vec<usize> = (0..=r)
            .map(|i| {
                let c = center[i].round() as i64 + band as i64;
                (c.max(0) as usize).min(start + 3 * i)
            })
            .collect();
        if lo[0] > start || hi[0] < start || lo[r] > start + r || hi[r] < start + r {
            return None;
        }
        let mut off = Vec::with_capacity(r + 2);
        let mut size = 0;
        for i in 0..=r {
            off.push(size);
            size += hi[i].saturating_sub(lo[i]) + 1;
        }
        Some(Band { lo, hi, off, size })
    }

    /// The storage index of cell `(i, j)`, if the band holds it.
    fn idx(&self, i: usize, j: usize) -> Option<usize> {
        (j >= self.lo[i] && j <= self.hi[i]).then(|| self.off[i] + j - self.lo[i])
    }

    /// The path costs: 0 at the start cell, infinite elsewhere.
    fn start_costs(&self, start: usize) -> Vec<f64> {
        let mut d = vec![f64::INFINITY; self.size];
        if let Some(k) = self.idx(0, start) {
            d[k] = 0.0;
        }
        d
    }

    /// The cost of the cheapest path to `(r, start + r)` and its nodes, followed back from the
    /// end through `step(cell, its storage index)`, the step the path took into that cell;
    /// `None` when the end was not reached.
    fn follow_back(
        &self,
        d: &[f64],
        start: usize,
        step: impl Fn((usize, usize), usize) -> Option<(usize, usize)>,
    ) -> Option<(f64, Vec<(usize, usize)>)> {
        let r = self.lo.len() - 1;
        let end = self.idx(r, start + r)?;
        if !d[end].is_finite() {
            return None;
        }
        let mut path = vec![(r, start + r)];
        let (mut i, mut j) = (r, start + r);
        while i > 0 {
            let (di, dj) = step((i, j), self.idx(i, j)?)?;
            i -= di;
            j -= dj;
            path.push((i, j));
        }
        path.reverse();
        Some((d[end], path))
    }

    /// [`Band::follow_back`] finding each step again from the path costs `d`: the first of the
    /// [`STEPS`] whose `cost(cell, step, cost of the cell it comes from)` equals the cell's.
    fn cheapest_path(
        &self,
        d: &[f64],
        start: usize,
        cost: impl Fn((usize, usize), (usize, usize), f64) -> f64,
    ) -> Option<(f64, Vec<(usize, usize)>)> {
        self.follow_back(d, start, |(i, j), k| {
            STEPS.iter().copied().find(|&(di, dj)| {
                di <= i
                    && dj <= j
                    && self
                        .idx(i - di, j - dj)
                        .is_some_and(|p| cost((i, j), (di, dj), d[p]) == d[k])
            })
        })
    }
}

/// The grids and the medial map of a refinement at `points` grid points.
struct Setup {
    r: usize,
    ga: Vec<Point>,
    gb: Vec<Point>,
    xs: Vec<f64>,
    ys: Vec<f64>,
    band: usize,
    scale_a: f64,
    scale_b: f64,
}

impl Setup {
    fn new(a: &MatchInput, bt: &MatchInput, pairs: &[[usize; 2]], points: usize) -> Option<Setup> {
        if pairs.len() < 3 {
            return None;
        }
        let (na, nb) = (a.contour.len(), bt.contour.len());
        let r = points.min(na).min(nb);
        let ga = grid(&a.contour, r);
        let mut gb = grid(&bt.contour, r);
        // Correct the pose by the rotation that superimposes the matched pairs.
        if let Some(delta) = pose::pairs_rotation(a, bt, pairs, |j| j) {
            let (c, s) = (delta.cos(), delta.sin());
            for p in &mut gb {
                *p = [c * p[0] - s * p[1], s * p[0] + c * p[1]];
            }
        }
        // The medial map in grid units: knots (a grid position, b grid position unrolled).
        let scale_a = r as f64 / na as f64;
        let scale_b = r as f64 / nb as f64;
        let xs: Vec<f64> = pairs
            .iter()
            .map(|&[i, _]| a.samples[i] as f64 * scale_a)
            .collect();
        let mut ys: Vec<f64> = Vec::with_capacity(xs.len());
        for &[_, j] in pairs {
            let y = bt.samples[j] as f64 * scale_b;
            let y = match ys.last() {
                Some(&prev) => prev + (y - prev).rem_euclid(r as f64),
                None => y,
            };
            ys.push(y);
        }
        if ys[ys.len() - 1] - ys[0] >= r as f64 {
            return None; // the medial map goes round more than once: not a reparametrisation
        }
        let band = grid_band(REFINE_BAND, r);
        Some(Setup {
            r,
            ga,
            gb,
            xs,
            ys,
            band,
            scale_a,
            scale_b,
        })
    }
}

/// A band of `fraction` of the perimeter in grid units of a grid of `r` points (at least 2).
fn grid_band(fraction: f64, r: usize) -> usize {
    ((fraction * r as f64).round() as usize).max(2)
}

impl Setup {
    /// The medial map in grid units (a's grid position → b's, unrolled).
    fn medial_map(&self) -> impl Fn(f64) -> f64 + '_ {
        let rf = self.r as f64;
        move |q| knot_map(&self.xs, &self.ys, rf, rf, q)
    }
}

/// The elastic energy of a correspondence's `pairs` (sample positions of `a` and `bt`) at
/// `points` grid points: how far the two outlines are apart once registered near them (0 for
/// equal outlines), the cost of the cheapest closed path within `band` (a fraction of the
/// perimeter, at least 2 grid points) of the medial map. That path is the second of
/// [`register`]'s two passes: closed half-way round, at the first pass's partner there. The
/// first pass is closed at the medial map's partner of `a`'s grid point 0, and where the map is
/// off there (a speck or notch near that point, or a part's end matched a little aside) its
/// cost is that of a registration forced through a wrong point, not of the pose. `None` as for
/// [`refine`].
pub(crate) fn energy(
    a: &MatchInput,
    bt: &MatchInput,
    pairs: &[[usize; 2]],
    points: usize,
    band: f64,
) -> Option<f64> {
    energy_and_path(a, bt, pairs, points, band).map(|(c, _)| c)
}

/// [`energy`] with the path whose cost it is. At [`COARSE_POINTS`] and [`REFINE_BAND`] that
/// path is the second pass of [`refine`]'s coarse stage for the same inputs ([`CoarsePath`]),
/// which the pose ranking's energy of the chosen pose has already run.
pub(crate) fn energy_and_path(
    a: &MatchInput,
    bt: &MatchInput,
    pairs: &[[usize; 2]],
    points: usize,
    band: f64,
) -> Option<(f64, CoarsePath)> {
    let st = Setup::new(a, bt, pairs, points)?;
    let band = grid_band(band, st.r);
    let (cost, path) = two_passes(&st.ga, &st.gb, st.medial_map(), band)?;
    Some((
        cost,
        CoarsePath {
            points,
            r: st.r,
            band,
            path,
            cost,
        },
    ))
}

/// The path of an [`energy_and_path`]'s second pass, with the grid and band it was found at:
/// handed to [`refine`] for the same inputs, it stands for the coarse stage's two passes when
/// those are the coarse stage's own ([`COARSE_POINTS`], [`REFINE_BAND`]); the same path, not
/// recomputed.
#[derive(Clone, Debug)]
pub(crate) struct CoarsePath {
    points: usize,
    /// The grid's size (`points`, or fewer for shorter contours).
    r: usize,
    band: usize,
    /// The second pass's nodes, `a`'s positions counted from the half-way point.
    path: Vec<(usize, usize)>,
    /// The second pass's cost (the energy).
    cost: f64,
}

impl CoarsePath {
    /// [`thickness::misfit`](super::thickness::misfit) of the profiles `pa`, `pb` (at this
    /// path's grid) along the path, each of `a`'s grid points once; 0 when the profiles are at
    /// another grid.
    pub(crate) fn thickness_misfit(&self, pa: &[f64], pb: &[f64]) -> f64 {
        if pa.len() != self.r || pb.len() != self.r {
            return 0.0;
        }
        let nodes = &self.path[..self.path.len().saturating_sub(1)];
        super::thickness::misfit(pa, pb, nodes, self.r / 2)
    }
}

/// The refined partner positions (continuous contour parameters of `bt`, the second input in
/// the pose of the match) of a correspondence's `pairs` (sample positions of `a` and `bt`), with
/// the cost of the coarse stage's registration (the [`energy`] of the pairs at
/// [`COARSE_POINTS`] and [`REFINE_BAND`]); `None` when the refinement cannot run (too few pairs,
/// or a map that goes round more than once).
///
/// `ranked`: the path of [`energy_and_path`] on the same `a`, `bt` and `pairs` if the caller has
/// it; it stands for the coarse stage's two passes when it was found at that stage's grid and
/// band.
pub(crate) fn refine(
    a: &MatchInput,
    bt: &MatchInput,
    pairs: &[[usize; 2]],
    ranked: Option<&CoarsePath>,
) -> Option<(Vec<f64>, f64)> {
    // Coarse to fine: the band around the medial map at COARSE_POINTS, then a narrow band
    // around the coarse path at the full resolution (the band's cost grows with its width times
    // the grid: 1024 points in a ±20 % band would be ~30 times the work of this).
    let coarse = Setup::new(a, bt, pairs, COARSE_POINTS)?;
    let rc = coarse.r as f64;
    let reuse =
        ranked.filter(|f| f.points == COARSE_POINTS && f.r == coarse.r && f.band == coarse.band);
    let (cost, (cx, cy)) = match reuse {
        Some(f) => (f.cost, knots(&f.path, f.r / 2)),
        None => {
            let (cost, path) =
                two_passes(&coarse.ga, &coarse.gb, coarse.medial_map(), coarse.band)?;
            (cost, knots(&path, coarse.r / 2))
        }
    };
    let fine = Setup::new(a, bt, pairs, REFINE_POINTS)?;
    let rf = fine.r as f64;
    let up = rf / rc;
    let (fx, fy) = register(
        &fine.ga,
        &fine.gb,
        |q| up * knot_map(&cx, &cy, rc, rc, q / up),
        FINE_BAND,
    )?;
    let nb = bt.contour.len();
    let positions = pairs
        .iter()
        .map(|&[i, _]| {
            let u = a.samples[i] as f64 * fine.scale_a;
            let v = knot_map(&fx, &fy, rf, rf, u);
            (v / fine.scale_b).rem_euclid(nb as f64)
        })
        .collect();
    Some((positions, cost))
}

/// The knots of [`refine`]'s coarse stage as it runs its two passes from scratch (what
/// [`energy_and_path`]'s second path must give at the stage's grid and band).
#[cfg(test)]
pub(crate) fn coarse_knots(
    a: &MatchInput,
    bt: &MatchInput,
    pairs: &[[usize; 2]],
) -> Option<(Vec<f64>, Vec<f64>)> {
    let coarse = Setup::new(a, bt, pairs, COARSE_POINTS)?;
    register(&coarse.ga, &coarse.gb, coarse.medial_map(), coarse.band)
}

/// The cost of the first of [`energy_and_path`]'s two passes alone (closed where the medial
/// map puts `a`'s grid point 0), which the energy was before it took the second pass's.
#[cfg(test)]
pub(crate) fn first_pass_cost(
    a: &MatchInput,
    bt: &MatchInput,
    pairs: &[[usize; 2]],
    points: usize,
    band: f64,
) -> Option<f64> {
    let st = Setup::new(a, bt, pairs, points)?;
    closed_pass(&st.ga, &st.gb, st.medial_map(), grid_band(band, st.r)).map(|(c, _)| c)
}

#[cfg(test)]
impl CoarsePath {
    /// The coarse stage's knots that this path gives.
    pub(crate) fn knots(&self) -> (Vec<f64>, Vec<f64>) {
        knots(&self.path, self.r / 2)
    }
}

/// Grid of the coarse stage of [`refine`].
const COARSE_POINTS: usize = 256;
/// Half-width (grid points) of the fine stage's band around the coarse path.
const FINE_BAND: usize = 12;

/// The cheapest closed path through grids `ga`, `gb` within `band` of `map` (a's grid position
/// → b's, unrolled, increasing by one period per period), closed at a's point 0 and its partner
/// under `map` (rounded): its cost and nodes (see [`widening_pass`]).
fn closed_pass(
    ga: &[Point],
    gb: &[Point],
    map: impl Fn(f64) -> f64,
    band: usize,
) -> Option<(f64, Vec<(usize, usize)>)> {
    let r = ga.len();
    let rf = r as f64;
    let c0 = map(0.0);
    let start = c0.round().rem_euclid(rf) as usize;
    let center: Vec<f64> = (0..=r)
        .map(|i| start as f64 + (map(i as f64) - c0))
        .collect();
    widening_pass(ga, gb, start, &center, band)
}

/// A closed path's nodes as the knots of a map (its last node, the first one period on,
/// dropped), a's positions shifted by `shift`.
fn knots(path: &[(usize, usize)], shift: usize) -> (Vec<f64>, Vec<f64>) {
    path[..path.len() - 1]
        .iter()
        .map(|&(i, j)| ((i + shift) as f64, j as f64))
        .unzip()
}

/// Two passes of the banded registration of grids `ga`, `gb` around `map` (a's grid position →
/// b's, unrolled, increasing by one period per period): the first closed at a's point 0, the
/// second half-way round at the first's partner there. Returns the second's cost and path (its
/// nodes' a positions counted from the half-way point).
fn two_passes(
    ga: &[Point],
    gb: &[Point],
    map: impl Fn(f64) -> f64,
    band: usize,
) -> Option<(f64, Vec<(usize, usize)>)> {
    let r = ga.len();
    let rf = r as f64;
    let (_, path1) = closed_pass(ga, gb, map, band)?;
    let (xs1, ys1) = knots(&path1, 0);
    let h = r / 2;
    let ga2: Vec<Point> = (0..r).map(|k| ga[(k + h) % r]).collect();
    closed_pass(
        &ga2,
        gb,
        |q| knot_map(&xs1, &ys1, rf, rf, q + h as f64),
        band,
    )
}

/// The knots of [`two_passes`]' second path: the registration of `ga`, `gb` around `map`, no
/// point keeping the error of the first pass's arbitrary start.
fn register(
    ga: &[Point],
    gb: &[Point],
    map: impl Fn(f64) -> f64,
    band: usize,
) -> Option<(Vec<f64>, Vec<f64>)> {
    let (_, path2) = two_passes(ga, gb, map, band)?;
    Some(knots(&path2, ga.len() / 2))
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod reference;

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::reference::chord_cost;
    use super::*;

    #[test]
    fn knot_map_interpolates_and_wraps() {
        let xs = [1.0, 5.0];
        let ys = [2.0, 4.0];
        assert!((knot_map(&xs, &ys, 10.0, 10.0, 3.0) - 3.0).abs() < 1e-12);
        // From 5 -> 4 to 11 -> 12 (the first knot one period on).
        assert!((knot_map(&xs, &ys, 10.0, 10.0, 8.0) - 8.0).abs() < 1e-12);
        assert!((knot_map(&xs, &ys, 10.0, 10.0, 0.0) - 2.0 / 3.0).abs() < 1e-12);
        assert!((knot_map(&xs, &ys, 10.0, 10.0, 13.0) - 13.0).abs() < 1e-12);
    }

    #[test]
    fn equal_chords_cost_nothing_and_stretching_costs() {
        let z = chord_cost([0.0, 0.0], [1.0, 0.0], [3.0, 3.0], [4.0, 3.0]);
        assert!(z.abs() < 1e-15);
        assert!(chord_cost([0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [2.0, 0.0]) > 0.1);
        assert!(chord_cost([0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 1.0]) > 1.0);
    }
}
