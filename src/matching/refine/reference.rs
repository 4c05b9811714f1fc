//! The cell-by-cell dynamic programme [`pass`](super::pass) replaced (its first version),
//! kept as a test oracle: the same band, start and path ([`Band`](super::Band)), each cell's
//! steps tried one by one with the chord cost computed on the spot.

use super::{pass, srv, step_cost, widening_pass, Band, STEPS};
use crate::geometry::Point;
use crate::rng::SplitMix64;

/// The square-root-velocity cost of matching chord `a0 → a1` with chord `b0 → b1`.
pub(super) fn chord_cost(a0: Point, a1: Point, b0: Point, b1: Point) -> f64 {
    let (la, ax, ay) = srv([a1[0] - a0[0], a1[1] - a0[1]]);
    let (lb, bx, by) = srv([b1[0] - b0[0], b1[1] - b0[1]]);
    step_cost(la, ax, ay, lb, bx, by)
}

fn pass_reference(
    ga: &[Point],
    gb: &[Point],
    start: usize,
    center: &[f64],
    band: usize,
) -> Option<(f64, Vec<(usize, usize)>)> {
    let r = ga.len();
    let cells = Band::new(r, start, center, band)?;
    let mut d = cells.start_costs(start);
    let mut from = vec![u8::MAX; d.len()];
    let at = |g: &[Point], j: usize| g[j % g.len()];
    for i in 1..=r {
        for j in cells.lo[i]..=cells.hi[i] {
            let mut best = f64::INFINITY;
            let mut how = u8::MAX;
            for (s, &(di, dj)) in STEPS.iter().enumerate() {
                if di > i || dj > j {
                    continue;
                }
                let Some(p) = cells.idx(i - di, j - dj) else {
                    continue;
                };
                let prev = d[p];
                if !prev.is_finite() {
                    continue;
                }
                let c = prev + chord_cost(at(ga, i - di), at(ga, i), at(gb, j - dj), at(gb, j));
                if c < best {
                    best = c;
                    how = s as u8;
                }
            }
            let k = cells.off[i] + j - cells.lo[i];
            d[k] = best;
            from[k] = how;
        }
    }
    // Followed back through the step stored at each cell, as the programme did before it found
    // the steps again instead.
    cells.follow_back(&d, start, |_, k| STEPS.get(from[k] as usize).copied())
}

fn wobbly(n: usize, phase: f64, amp: f64) -> Vec<Point> {
    (0..n)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            let r = 1.0 + amp * (3.0 * t + phase).sin();
            [r * t.cos() / 7.0, r * t.sin() / 7.0]
        })
        .collect()
}

#[test]
fn pass_matches_the_cell_by_cell_programme_bit_for_bit() {
    let mut rng = SplitMix64::new(7);
    let mut next = || rng.next_f64();
    for case in 0..40 {
        let r = 24 + case % 7;
        let ga = wobbly(r, next(), 0.3 * next());
        let gb = wobbly(r, 6.0 * next(), 0.3 * next());
        let start = (next() * r as f64) as usize % r;
        let band = 2 + case % 4;
        // A map that wanders off the diagonal, so some rows' bands are empty.
        let push = 8.0 * next();
        let center: Vec<f64> = (0..=r)
            .map(|i| {
                let x = i as f64 / r as f64;
                start as f64 + i as f64 + push * (std::f64::consts::PI * x).sin()
            })
            .collect();
        let got = pass(&ga, &gb, start, &center, band);
        let want = pass_reference(&ga, &gb, start, &center, band);
        match (got, want) {
            (None, None) => {}
            (Some((c1, p1)), Some((c2, p2))) => {
                assert_eq!(c1.to_bits(), c2.to_bits(), "case {case}");
                assert_eq!(p1, p2, "case {case}");
            }
            (g, w) => panic!(
                "case {case}: {:?} against {:?}",
                g.map(|x| x.0),
                w.map(|x| x.0)
            ),
        }
    }
}

#[test]
fn pass_survives_a_row_with_an_empty_band() {
    let r = 12;
    let (ga, gb) = (wobbly(r, 0.0, 0.2), wobbly(r, 1.0, 0.2));
    let mut center: Vec<f64> = (0..=r).map(|i| i as f64).collect();
    center[1] = 8.0; // lo[1] = 6 > hi[1] = 3
    let got = pass(&ga, &gb, 0, &center, 2);
    let want = pass_reference(&ga, &gb, 0, &center, 2);
    assert_eq!(got.map(|x| x.0.to_bits()), want.map(|x| x.0.to_bits()));
}

#[test]
fn a_band_too_narrow_for_its_map_is_widened_until_a_path_fits() {
    // Equal outlines, and a map that sends the first half of a onto a fortieth of b: flatter and
    // steeper than the steps allow for most of the way, so the band around it holds no path.
    let r = 40;
    let g = wobbly(r, 0.5, 0.2);
    let center: Vec<f64> = (0..=r)
        .map(|i| {
            let x = i as f64 / r as f64;
            r as f64
                * if x < 0.5 {
                    0.05 * x
                } else {
                    0.025 + 1.95 * (x - 0.5)
                }
        })
        .collect();
    assert!(pass(&g, &g, 0, &center, 2).is_none());
    let (cost, path) = widening_pass(&g, &g, 0, &center, 2).unwrap();
    assert!(cost.is_finite() && cost >= 0.0, "{cost}");
    assert_eq!(path.first(), Some(&(0, 0)));
    assert_eq!(path.last(), Some(&(r, r)));
    assert!(path
        .windows(2)
        .all(|w| STEPS.contains(&(w[1].0 - w[0].0, w[1].1 - w[0].1))));
    // At the whole grid's width the diagonal fits, which costs nothing for equal outlines.
    let (full, _) = widening_pass(&g, &g, 0, &center, r).unwrap();
    assert!(full.abs() < 1e-12 && full <= cost, "{full}");
}

#[test]
fn the_step_cost_is_the_square_root_velocity_distance_of_the_chords() {
    // |A| + |B| − 2 A·B / √(|A| |B|), computed the direct way, and 0 against a point's chord
    // beyond the other's length.
    let mut rng = SplitMix64::new(11);
    for _ in 0..200 {
        let a = [rng.next_f64() - 0.5, rng.next_f64() - 0.5];
        let b = [rng.next_f64() - 0.5, rng.next_f64() - 0.5];
        let (la, lb) = (a[0].hypot(a[1]), b[0].hypot(b[1]));
        let direct = la + lb - 2.0 * (a[0] * b[0] + a[1] * b[1]) / (la * lb).sqrt();
        let got = chord_cost([0.0, 0.0], a, [1.0, 2.0], [1.0 + b[0], 2.0 + b[1]]);
        assert!((got - direct).abs() < 1e-12, "{got} against {direct}");
        assert!(got >= -1e-15);
    }
    let point = chord_cost([0.0, 0.0], [0.3, 0.4], [1.0, 1.0], [1.0, 1.0]);
    assert!((point - 0.5).abs() < 1e-15, "{point}");
}
