//! Unit tests of `contour`.

use super::*;
use crate::geometry::perimeter;

use crate::rng::SplitMix64;

fn mask_fn(w: usize, h: usize, f: impl Fn(f64, f64) -> bool) -> Mask {
    let data = (0..w * h)
        .map(|i| f((i % w) as f64, (i / w) as f64))
        .collect();
    Mask::new(w, h, data).unwrap()
}

#[test]
fn disc_area_and_perimeter() {
    for &r in &[20.0f64, 50.0] {
        let s = (2.0 * r) as usize + 8;
        let c = s as f64 / 2.0 + 0.3;
        let m = mask_fn(s, s, |x, y| (x - c).powi(2) + (y - c).powi(2) <= r * r);
        let b = trace_boundary(&m).unwrap();
        let a = signed_area(&b);
        assert!(a > 0.0);
        let ta = std::f64::consts::PI * r * r;
        assert!((a - ta).abs() / ta < 0.01, "r {r}: area {a} vs {ta}");
        // raw marching squares overestimates length (staircase); smoothing fixes it.
        let c = resample(&b, &ContourParams::for_mask()).unwrap();
        let tp = 2.0 * std::f64::consts::PI * r;
        assert!(
            (c.perimeter - tp).abs() / tp < 0.01,
            "r {r}: per {} vs {tp}",
            c.perimeter
        );
        assert!((c.area - ta).abs() / ta < 0.01);
    }
}

#[test]
fn rectangle_and_border() {
    let m = mask_fn(10, 8, |x, y| {
        (2.0..=6.0).contains(&x) && (3.0..=4.0).contains(&y)
    });
    let b = trace_boundary(&m).unwrap();
    // 5x2 pixels: octagon-ish with area 5*2 - 4 corners * 1/8
    assert!((signed_area(&b) - 9.5).abs() < 1e-12);
    assert!(b
        .iter()
        .all(|p| p[0] >= 1.5 && p[0] <= 6.5 && p[1] >= 2.5 && p[1] <= 4.5));
    let full = Mask::new(4, 3, vec![true; 12]).unwrap();
    let b = trace_boundary(&full).unwrap();
    assert!((signed_area(&b) - 11.5).abs() < 1e-12);
    let (lo, hi) = bounding_box(&b);
    assert_eq!((lo, hi), ([-0.5, -0.5], [3.5, 2.5]));
    assert!(validate_polygon(&b).is_ok());
}

#[test]
fn diagonal_bridge_one_curve_and_single_pixel() {
    let m = mask_fn(6, 6, |x, y| {
        (x <= 1.0 && y <= 1.0) || ((2.0..=3.0).contains(&x) && (2.0..=3.0).contains(&y))
    });
    let b = trace_boundary(&m).unwrap();
    // two 2x2 blobs (3.5 each) and the bridge cell (0.75 instead of 2 x 1/8)
    let a = signed_area(&b);
    assert!((a - 7.5).abs() < 1e-12, "{a}");
    assert!(b.iter().any(|p| p[0] > 3.0) && b.iter().any(|p| p[0] < 0.0));
    assert!(validate_polygon(&b).is_ok());
    let one = mask_fn(3, 3, |x, y| x == 1.0 && y == 1.0);
    let b = trace_boundary(&one).unwrap();
    assert_eq!(b.len(), 4);
    assert!((signed_area(&b) - 0.5).abs() < 1e-12);
    let line = mask_fn(5, 1, |_, _| true);
    let b = trace_boundary(&line).unwrap();
    assert!(validate_polygon(&b).is_ok());
    assert!(matches!(
        trace_boundary(&Mask::new(2, 2, vec![false; 4]).unwrap()),
        Err(Error::EmptyMask)
    ));
}

#[test]
fn validate_errors_and_orientation() {
    let sq = vec![[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]];
    assert!(signed_area(&sq) < 0.0);
    let v = validate_polygon(&sq).unwrap();
    assert!(signed_area(&v) > 0.0 && v.len() == 4);
    let mut closed = sq.clone();
    closed.push(sq[0]);
    closed.insert(2, sq[1]);
    assert_eq!(validate_polygon(&closed).unwrap().len(), 4);
    assert!(matches!(
        validate_polygon(&sq[..2]),
        Err(Error::InvalidInput(_))
    ));
    let mut bad = sq.clone();
    bad[2][1] = f64::NAN;
    assert!(matches!(validate_polygon(&bad), Err(Error::InvalidInput(s)) if s.contains("point 2")));
    bad[2][1] = f64::INFINITY;
    assert!(matches!(validate_polygon(&bad), Err(Error::InvalidInput(s)) if s.contains("point 2")));
    bad[2][1] = 1e300;
    assert!(matches!(validate_polygon(&bad), Err(Error::InvalidInput(s)) if s.contains("point 2")));
    let dup = vec![[0.0, 0.0], [1.0, 1.0], [0.0, 0.0], [1.0, 1.0]];
    assert!(matches!(validate_polygon(&dup), Err(Error::Degenerate(_))));
    let line = vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
    assert!(matches!(validate_polygon(&line), Err(Error::Degenerate(_))));
    let thin = vec![[0.0, 0.0], [1.0, 0.0], [2.0, 1e-12]];
    assert!(matches!(validate_polygon(&thin), Err(Error::Degenerate(_))));
    let bow = vec![[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 1.0]];
    assert!(matches!(
        validate_polygon(&bow),
        Err(Error::SelfIntersecting {
            first: 0,
            second: 2
        })
    ));
    // a spike doubling back on itself
    let spike = vec![
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 2.0],
        [2.0, 3.0],
        [2.0, 1.0],
        [0.0, 2.0],
    ];
    assert!(matches!(
        validate_polygon(&spike),
        Err(Error::SelfIntersecting { .. })
    ));
    // touching at a vertex (pinched)
    let pinch = vec![
        [0.0, 0.0],
        [2.0, 0.0],
        [1.0, 1.0],
        [2.0, 2.0],
        [0.0, 2.0],
        [1.0, 1.0],
    ];
    assert!(matches!(
        validate_polygon(&pinch),
        Err(Error::SelfIntersecting { .. })
    ));
    // indices refer to the input, duplicates included
    let bow2 = vec![[0.0, 0.0], [0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 1.0]];
    assert!(matches!(
        validate_polygon(&bow2),
        Err(Error::SelfIntersecting {
            first: 1,
            second: 3
        })
    ));
}

fn random_polygon(rng: &mut SplitMix64, n: usize, star: bool) -> Vec<Point> {
    (0..n)
        .map(|i| {
            if star {
                let t = (i as f64 + 0.8 * rng.next_f64()) / n as f64 * std::f64::consts::TAU;
                let r = 1.0 + 3.0 * rng.next_f64();
                [r * t.cos(), r * t.sin()]
            } else {
                [
                    (rng.next_f64() * 8.0).round(),
                    (rng.next_f64() * 8.0).round(),
                ]
            }
        })
        .collect()
}

#[test]
fn intersection_grid_matches_brute_force() {
    let mut rng = SplitMix64::new(42);
    let mut hits = 0;
    for trial in 0..3000 {
        let n = 3 + (rng.next_u64() % 40) as usize;
        let mut p = random_polygon(&mut rng, n, trial % 2 == 0);
        if trial % 4 == 0 {
            // a few random perturbations of a simple star
            let k = (rng.next_u64() % n as u64) as usize;
            p[k] = [rng.next_f64() * 6.0 - 3.0, rng.next_f64() * 6.0 - 3.0];
        }
        let g = find_self_intersection(&p);
        let b = brute_force(&p);
        assert_eq!(g, b, "trial {trial}: {p:?}");
        hits += usize::from(b.is_some());
    }
    assert!(hits > 500 && hits < 2900, "{hits}");
}

#[test]
fn intersection_fast_for_large_polygons() {
    let n = 100_000;
    let circle: Vec<Point> = (0..n)
        .map(|i| {
            let t = i as f64 / n as f64 * std::f64::consts::TAU;
            [1000.0 * t.cos(), 1000.0 * t.sin()]
        })
        .collect();
    assert_eq!(find_self_intersection(&circle), None);
    let mut c2 = circle.clone();
    c2.swap(500, 501);
    assert_eq!(find_self_intersection(&c2), Some((499, 501)));
}

fn test_shape() -> Vec<Point> {
    (0..300)
        .map(|i| {
            let t = i as f64 / 300.0 * std::f64::consts::TAU;
            let r =
                10.0 + 3.0 * (3.0 * t).cos() + 1.5 * (2.0 * t + 0.7).sin() + (5.0 * t).cos() * 0.5;
            [r * t.cos() + 0.3, 0.6 * r * t.sin()]
        })
        .collect()
}

fn max_diff(a: &[Point], b: &[Point]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(p, q)| dist(*p, *q))
        .fold(0.0, f64::max)
}

/// The original smoothing (kernel indexed modulo n), to check [`smooth`] against.
fn smooth_reference(poly: &[Point], sigma: f64, samples: usize) -> Vec<Point> {
    let per = perimeter(poly);
    let ds = (sigma / 4.0).min(per / (2.0 * samples as f64));
    let n = ((per / ds).ceil() as usize).clamp(16, 1 << 21);
    let dense = uniform(poly, n, per);
    let sd = sigma / (per / n as f64);
    let h = (4.0 * sd).ceil() as usize;
    let mut kern: Vec<(usize, f64)> = Vec::new();
    if 2 * h + 1 >= n {
        let mut w = vec![0.0; n];
        for o in -(h as i64)..=(h as i64) {
            w[o.rem_euclid(n as i64) as usize] += (-(o as f64).powi(2) / (2.0 * sd * sd)).exp();
        }
        kern.extend(w.into_iter().enumerate());
    } else {
        for o in -(h as i64)..=(h as i64) {
            let wgt = (-(o as f64).powi(2) / (2.0 * sd * sd)).exp();
            kern.push((o.rem_euclid(n as i64) as usize, wgt));
        }
    }
    let total: f64 = kern.iter().map(|k| k.1).sum();
    (0..n)
        .map(|i| {
            let (mut x, mut y) = (0.0, 0.0);
            for &(o, wgt) in &kern {
                let p = dense[(i + o) % n];
                x += wgt * p[0];
                y += wgt * p[1];
            }
            [x / total, y / total]
        })
        .collect()
}

#[test]
fn smooth_matches_reference() {
    let shape = test_shape();
    let per = perimeter(&shape);
    // narrow kernels (padded path) and kernels wrapping around the whole curve
    for &(sigma, samples) in &[
        (0.05, 1024),
        (0.5, 257),
        (1.5, 64),
        (per / 3.0, 16),
        (per, 3),
    ] {
        let a = smooth(&shape, sigma, samples);
        let b = smooth_reference(&shape, sigma, samples);
        assert_eq!(a.len(), b.len());
        let d = max_diff(&a, &b);
        assert!(d <= 1e-12 * per, "sigma {sigma}: {d}");
    }
}

#[test]
fn resample_invariances() {
    let shape = test_shape();
    for &sigma in &[0.0, 0.5] {
        let params = ContourParams::default()
            .with_samples(257)
            .with_smoothing(sigma);
        let base = resample(&shape, &params).unwrap();
        assert_eq!(base.points.len(), 257);
        assert!(signed_area(&base.points) > 0.0);
        let step = base.perimeter / 257.0;
        for i in 0..257 {
            let d = dist(base.points[i], base.points[(i + 1) % 257]);
            assert!(d <= step + 1e-9 && d > 0.9 * step, "{d} {step}");
        }
        // start point
        let mut rolled = shape.clone();
        rolled.rotate_left(123);
        let r = resample(&rolled, &params).unwrap();
        assert!(
            max_diff(&r.points, &base.points) < 1e-3,
            "{}",
            max_diff(&r.points, &base.points)
        );
        // orientation
        let rev: Vec<Point> = shape.iter().rev().copied().collect();
        let r = resample(&rev, &params).unwrap();
        assert!(max_diff(&r.points, &base.points) < 1e-3);
        // rotation + translation + scale (smoothing scaled along)
        let (th, s, t) = (0.9f64, 3.5, [1e4, -2e3]);
        let tf = |p: &Point| {
            [
                s * (th.cos() * p[0] - th.sin() * p[1]) + t[0],
                s * (th.sin() * p[0] + th.cos() * p[1]) + t[1],
            ]
        };
        let moved: Vec<Point> = shape.iter().map(tf).collect();
        let r = resample(&moved, &params.clone().with_smoothing(sigma * s)).unwrap();
        let expect: Vec<Point> = base.points.iter().map(tf).collect();
        assert!(
            max_diff(&r.points, &expect) < 1e-3 * s,
            "{}",
            max_diff(&r.points, &expect)
        );
        assert!((r.perimeter - s * base.perimeter).abs() < 1e-6 * r.perimeter);
        assert!((r.area - s * s * base.area).abs() < 1e-6 * r.area);
    }
}

#[test]
fn resample_start_is_farthest_point_and_params() {
    let shape = test_shape();
    let c = resample(&shape, &ContourParams::default()).unwrap();
    let cen = area_centroid(&shape);
    let dmax = shape.iter().map(|p| dist(*p, cen)).fold(0.0, f64::max);
    assert!((dist(c.points[0], cen) - dmax).abs() < 1e-9);
    assert!((c.perimeter - perimeter(&shape)).abs() < 1e-9);
    assert!(matches!(
        resample(&shape, &ContourParams::default().with_samples(2)),
        Err(Error::InvalidParameter {
            name: "samples",
            ..
        })
    ));
    assert!(matches!(
        resample(&shape, &ContourParams::default().with_smoothing(-1.0)),
        Err(Error::InvalidParameter {
            name: "smoothing",
            ..
        })
    ));
    // smoothing wider than perimeter / 20 is refused, by name
    let per = crate::geometry::perimeter(&shape);
    let too_big = ContourParams::default().with_smoothing(per / 19.0);
    assert!(matches!(
        resample(&shape, &too_big),
        Err(Error::InvalidParameter {
            name: "smoothing",
            ..
        })
    ));
    // and a huge one fails at once, not after O(perimeter²) work
    let huge = ContourParams::default().with_smoothing(1e9);
    assert!(resample(&shape, &huge).is_err());
    // the largest allowed one keeps a valid curve, or reports a collapse
    match resample(&shape, &ContourParams::default().with_smoothing(per / 21.0)) {
        Ok(big) => assert!(big.area > 0.5 * c.area),
        Err(e) => assert!(matches!(e, Error::Degenerate(_)), "{e}"),
    }
}

#[test]
fn smoothing_reduces_staircase() {
    let r = 30.0;
    let m = mask_fn(70, 70, |x, y| {
        (x - 35.2).powi(2) + (y - 34.9).powi(2) <= r * r
    });
    let b = trace_boundary(&m).unwrap();
    let dev = |pts: &[Point]| {
        pts.iter()
            .map(|p| (dist(*p, [35.2, 34.9]) - r).abs())
            .fold(0.0, f64::max)
    };
    let raw = resample(&b, &ContourParams::default()).unwrap();
    let sm = resample(&b, &ContourParams::for_mask()).unwrap();
    assert!(dev(&sm.points) < dev(&raw.points));
    assert!(
        dev(&sm.points) < 0.45,
        "{} {}",
        dev(&sm.points),
        dev(&raw.points)
    );
}

#[test]
fn contour_new_refuses_each_invalid_contour_with_its_message() {
    let msg = |points: Vec<Point>| match Contour::new(points) {
        Err(Error::InvalidInput(m)) => m,
        other => panic!("expected InvalidInput, got {other:?}"),
    };
    assert_eq!(msg(vec![]), "contour is empty");
    assert_eq!(
        msg(vec![[0.0, 0.0]]),
        "contour needs at least 3 points, got 1"
    );
    assert_eq!(
        msg(vec![[0.0, 0.0], [1.0, 0.0]]),
        "contour needs at least 3 points, got 2"
    );
    let tri = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for coord in 0..2 {
            let mut p = tri.clone();
            p[2][coord] = bad;
            assert_eq!(msg(p), "contour point 2 is not finite");
        }
    }
    // The first non-finite point is named.
    let mut p = tri.clone();
    p[1][0] = f64::NAN;
    p[2][1] = f64::NAN;
    assert_eq!(msg(p), "contour point 1 is not finite");
    // Accepted: the points come back unchanged, whatever the orientation or area (stages that
    // need more check it themselves).
    let line = vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
    let c = Contour::new(line.clone()).unwrap();
    assert_eq!(c.as_slice(), &line[..]);
    assert_eq!((c.len(), c[1]), (3, [1.0, 0.0]));
    assert_eq!(Contour::try_from(&line[..]).unwrap(), c);
    assert_eq!(c.into_points(), line);
}

#[test]
fn sliver_merged_by_the_tolerance_says_why() {
    // Three distinct points, two of them 1e-6 apart in a polygon 1e9 across: the tolerance
    // merges them, and the message says so instead of a bare "2 distinct points".
    let e = validate_polygon(&[[0.0, 0.0], [1e9, 0.0], [1e9, 1e-6]]).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, Error::Degenerate(_)), "{msg}");
    assert!(msg.contains("polygon has 2 distinct points"), "{msg}");
    assert!(
        msg.contains("count as one") && msg.contains("zero area at this scale"),
        "{msg}"
    );
    // Exact copies of one point: the short message, as before.
    let e = validate_polygon(&[[1.0, 2.0]; 5]).unwrap_err().to_string();
    assert_eq!(
        e,
        "degenerate shape: polygon has 1 distinct points, at least 3 are needed"
    );
}
