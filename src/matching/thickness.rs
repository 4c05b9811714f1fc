//! How thick a shape is at each point of its outline, and how far two registered outlines
//! disagree in it: the pose ranking's second measure, beside the registration's energy
//! (step 2 of "Pose" in the crate root's documentation).
//!
//! An elongated outline registers onto another about as well end to end as the right way round:
//! a fish's back and belly are two long, gently curved stretches either way. What differs is the
//! body behind them: the head end is thick, the tail end narrows to the caudal peduncle. The
//! thickness at an outline point is the radius of the largest disc inside the shape that touches
//! it there ([`profile`]); a pose that registers the head onto the tail pairs thick with thin.

use crate::geometry::Point;

/// Thickness radii below this fraction of the perimeter are taken as this (a corner's disc
/// shrinks to nothing; its logarithm would outweigh the rest of the profile).
const MIN_RADIUS: f64 = 1e-4;

/// The logarithm of the thickness at each point of a closed, positively oriented outline `g`
/// (points of even arc length), less its mean: the radius of the largest disc that touches the
/// outline at the point from inside (centred on the inward normal there) and holds no other
/// point of `g`. The profile is the same for any rotation, translation and scale of `g`.
///
/// Runtime: O(r²) for r points.
pub(crate) fn profile(g: &[Point]) -> Vec<f64> {
    let r = g.len();
    if r < 3 {
        return vec![0.0; r];
    }
    let per = crate::geometry::perimeter(g).max(f64::MIN_POSITIVE);
    let logs: Vec<f64> = (0..r)
        .map(|k| {
            let p = g[k];
            let (prev, next) = (g[(k + r - 1) % r], g[(k + 1) % r]);
            let (tx, ty) = (next[0] - prev[0], next[1] - prev[1]);
            let norm = tx.hypot(ty);
            if norm <= 0.0 {
                return (MIN_RADIUS * per).ln();
            }
            // Inward for a positively oriented outline: the tangent turned a quarter to the left.
            let (nx, ny) = (-ty / norm, tx / norm);
            // The disc centred at p + ρ n through q has ρ = |q − p|² / (2 (q − p)·n), for q on
            // the inner side; the largest empty one is the least of those.
            let radius = g
                .iter()
                .enumerate()
                .filter(|&(m, _)| m != k)
                .filter_map(|(_, q)| {
                    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
                    let along = dx * nx + dy * ny;
                    (along > 0.0).then(|| (dx * dx + dy * dy) / (2.0 * along))
                })
                .fold(per, f64::min);
            radius.max(MIN_RADIUS * per).ln()
        })
        .collect();
    let mean = logs.iter().sum::<f64>() / r as f64;
    logs.into_iter().map(|x| x - mean).collect()
}

/// The profile of the mirror image of the outline whose profile is `p`
/// ([`pose::mirrored`](super::pose::mirrored), taken at the same number of points): point `k`
/// of the mirrored outline is point `(r − k) mod r` of the original.
pub(crate) fn mirrored(p: &[f64]) -> Vec<f64> {
    let r = p.len();
    (0..r).map(|k| p[(r - k) % r]).collect()
}

/// The mean absolute difference of the thickness profiles `pa`, `pb` (of equal length r) over
/// the nodes `(i, j)` of a registration path, `a`'s point `(i + shift) mod r` paired with `b`'s
/// `j mod r` (b unrolled). 0 when the path has no node.
pub(crate) fn misfit(pa: &[f64], pb: &[f64], path: &[(usize, usize)], shift: usize) -> f64 {
    let r = pa.len();
    if path.is_empty() || r == 0 || pb.len() != r {
        return 0.0;
    }
    // The mean, not a robust statistic: the signal is in the ends (on the Momocs tuning pairs
    // the median turned 8 fishes against 3, the mean of the 90 % smallest differences 6, the
    // mean of the differences cut at 1 (a factor e in thickness) 4).
    let sum: f64 = path
        .iter()
        .map(|&(i, j)| (pa[(i + shift) % r] - pb[j % r]).abs())
        .sum();
    sum / path.len() as f64
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn ellipse(r: usize, ax: f64, ay: f64) -> Vec<Point> {
        (0..r)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / r as f64;
                [ax * t.cos(), ay * t.sin()]
            })
            .collect()
    }

    #[test]
    fn a_circle_is_equally_thick_everywhere() {
        let p = profile(&ellipse(64, 2.0, 2.0));
        assert!(p.iter().all(|x| x.abs() < 1e-9), "{p:?}");
    }

    #[test]
    fn an_ellipse_is_thin_at_its_ends_and_thick_at_its_sides() {
        let p = profile(&ellipse(128, 4.0, 1.0));
        // The ends of the long axis (points 0 and 64) are the thinnest; the sides the thickest.
        assert!(
            p[0] < p[32] && p[64] < p[96],
            "{} {} {} {}",
            p[0],
            p[32],
            p[64],
            p[96]
        );
        assert!((p[0] - p[64]).abs() < 1e-9);
    }

    #[test]
    fn the_profile_ignores_rotation_translation_and_scale() {
        let g = ellipse(96, 3.0, 1.0);
        let (c, s) = (0.7f64.cos(), 0.7f64.sin());
        let h: Vec<Point> = g
            .iter()
            .map(|p| {
                [
                    2.5 * (c * p[0] - s * p[1]) + 7.0,
                    2.5 * (s * p[0] + c * p[1]) - 3.0,
                ]
            })
            .collect();
        for (x, y) in profile(&g).iter().zip(profile(&h)) {
            assert!((x - y).abs() < 1e-9);
        }
    }

    #[test]
    fn the_mirrored_profile_is_the_profile_of_the_mirror_image() {
        // An egg: thick at one end, thin at the other, so the mirror is not the same profile.
        let g: Vec<Point> = (0..90)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 90.0;
                [
                    3.0 * t.cos() + 0.6 * (2.0 * t).cos(),
                    (1.0 + 0.3 * t.cos()) * t.sin(),
                ]
            })
            .collect();
        let g = crate::matching::refine::grid(&g, 90);
        let m = crate::matching::refine::grid(&super::super::pose::mirrored(&g), 90);
        for (x, y) in mirrored(&profile(&g)).iter().zip(profile(&m)) {
            assert!((x - y).abs() < 1e-6, "{x} {y}");
        }
    }

    #[test]
    fn a_head_to_tail_registration_disagrees_in_thickness() {
        // An egg registered onto itself point to point, and turned end to end.
        let g = crate::matching::refine::grid(
            &(0..120)
                .map(|k| {
                    let t = std::f64::consts::TAU * k as f64 / 120.0;
                    [3.0 * t.cos(), (1.0 + 0.5 * t.cos()) * t.sin()]
                })
                .collect::<Vec<Point>>(),
            120,
        );
        let p = profile(&g);
        let same: Vec<(usize, usize)> = (0..=120).map(|i| (i, i)).collect();
        let turned: Vec<(usize, usize)> = (0..=120).map(|i| (i, i + 60)).collect();
        assert!(misfit(&p, &p, &same, 0) < 1e-12);
        assert!(
            misfit(&p, &p, &turned, 0) > 0.1,
            "{}",
            misfit(&p, &p, &turned, 0)
        );
    }
}
