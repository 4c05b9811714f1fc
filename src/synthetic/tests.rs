//! Unit tests of the synthetic shapes.
#![allow(clippy::unwrap_used)]

use super::hands::hand_fitted;
use super::implicit::*;
use super::raster::*;
use super::*;
use crate::error::Error;
use crate::geometry::perimeter;
use crate::geometry::{dist, signed_area, Point};

fn segments_cross(a: Point, b: Point, c: Point, d: Point) -> bool {
    let orient = |p: Point, q: Point, r: Point| {
        (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    };
    let (d1, d2) = (orient(a, b, c), orient(a, b, d));
    let (d3, d4) = (orient(c, d, a), orient(c, d, b));
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

/// First pair of crossing non-adjacent edges, brute force O(n²).
fn self_intersection(poly: &[Point]) -> Option<(usize, usize)> {
    let n = poly.len();
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            if segments_cross(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]) {
                return Some((i, j));
            }
        }
    }
    None
}

fn check_polygon(poly: &[Point], what: &str) {
    assert!(poly.len() >= 3, "{what}: {} points", poly.len());
    assert!(
        signed_area(poly) > 0.0,
        "{what}: area {}",
        signed_area(poly)
    );
    assert_eq!(self_intersection(poly), None, "{what} self-intersects");
    // Evenly spaced: every edge within 50 % of the mean length.
    let mean = perimeter(poly) / poly.len() as f64;
    let n = poly.len();
    for i in 0..n {
        let l = dist(poly[i], poly[(i + 1) % n]);
        assert!(
            l > 0.5 * mean && l < 1.5 * mean,
            "{what}: edge {i} has length {l}, mean {mean}"
        );
    }
}

fn raster_area(poly: &[Point], w: usize, h: usize) -> f64 {
    let (_, _, data) = rasterize_raw(poly, w, h).unwrap();
    data.iter().filter(|&&b| b).count() as f64
}

/// Number of times the circle of radius `rho` around `c` crosses the closed outline.
fn circle_crossings(poly: &[Point], c: Point, rho: f64) -> usize {
    let n = poly.len();
    (0..n)
        .filter(|&i| (dist(poly[i], c) < rho) != (dist(poly[(i + 1) % n], c) < rho))
        .count()
}

#[test]
fn default_hand_is_valid_and_fits_512() {
    let h = hand(&HandParams::default());
    assert_eq!(h.len(), 1200);
    check_polygon(&h, "default hand");
    for p in &h {
        assert!(
            p[0] > 10.0 && p[0] < 502.0 && p[1] > 10.0 && p[1] < 502.0,
            "{p:?}"
        );
    }
}

#[test]
fn hand_has_five_fingers_and_a_wrist() {
    let d = HandParams::default();
    let h = hand(&d);
    let min_len = d.finger_lengths[1..]
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let rho = d.palm_radius + 0.5 * min_len;
    assert_eq!(circle_crossings(&h, d.center, rho), 12);
    for (k, h) in hand_family(8, 3).iter().enumerate() {
        // Radii conservative for the family's jitter (palm ±6 %, lengths ±12 %, scale ±5 %).
        for rho in [115.0, 125.0] {
            assert_eq!(
                circle_crossings(h, d.center, rho),
                12,
                "hand {k}, rho {rho}"
            );
        }
    }
}

#[test]
fn hand_family_is_valid_deterministic_and_varied() {
    let a = hand_family(5, 42);
    let b = hand_family(5, 42);
    let c = hand_family(5, 43);
    assert_eq!(a.len(), 5);
    for (k, h) in a.iter().enumerate() {
        check_polygon(h, &format!("hand {k}"));
    }
    for (p, q) in a.iter().zip(&b) {
        assert_eq!(p.len(), q.len());
        assert!(p.iter().zip(q).all(|(u, v)| dist(*u, *v) < 1e-12));
    }
    let differ = |p: &[Point], q: &[Point]| {
        p.iter().zip(q).map(|(u, v)| dist(*u, *v)).sum::<f64>() / p.len() as f64
    };
    assert!(differ(&a[0], &c[0]) > 1.0);
    // Varied within the family: areas spread by more than 3 %.
    let areas: Vec<f64> = a.iter().map(|h| signed_area(h)).collect();
    let (lo, hi) = areas
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
    assert!(hi / lo > 1.03, "areas {areas:?}");
}

#[test]
fn kidney_is_valid_concave_and_fits_256() {
    let k = kidney(&KidneyParams::default());
    check_polygon(&k, "default kidney");
    for p in &k {
        assert!(
            p[0] > 5.0 && p[0] < 251.0 && p[1] > 5.0 && p[1] < 251.0,
            "{p:?}"
        );
    }
    // The hilum: on the middle row the left boundary lies well right of the convex hull.
    let hull = convex_hull_area(&k);
    assert!(
        hull / signed_area(&k) > 1.04,
        "hull ratio {}",
        hull / signed_area(&k)
    );
}

fn convex_hull_area(points: &[Point]) -> f64 {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let cross = |o: Point, a: Point, b: Point| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<Point> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let it: Box<dyn Iterator<Item = &Point>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in it {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    signed_area(&hull).abs()
}

#[test]
fn kidney_family_is_valid_deterministic_and_varied() {
    let a = kidney_family(6, 1);
    let b = kidney_family(6, 1);
    let c = kidney_family(6, 2);
    for (k, p) in a.iter().enumerate() {
        check_polygon(p, &format!("kidney {k}"));
    }
    assert!(a
        .iter()
        .zip(&b)
        .all(|(p, q)| p.iter().zip(q).all(|(u, v)| dist(*u, *v) < 1e-12)));
    assert!(
        a[0].iter()
            .zip(&c[0])
            .map(|(u, v)| dist(*u, *v))
            .sum::<f64>()
            / 600.0
            > 1.0
    );
    let areas: Vec<f64> = a.iter().map(|h| signed_area(h)).collect();
    let (lo, hi) = areas
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
    assert!(hi / lo > 1.05, "areas {areas:?}");
}

#[test]
fn raster_area_matches_polygon_area() {
    let h = hand(&HandParams::default());
    let (ra, pa) = (raster_area(&h, 512, 512), signed_area(&h));
    assert!(
        (ra / pa - 1.0).abs() < 0.01,
        "hand raster {ra} polygon {pa}"
    );
    let k = kidney(&KidneyParams::default());
    let (ra, pa) = (raster_area(&k, 256, 256), signed_area(&k));
    assert!(
        (ra / pa - 1.0).abs() < 0.01,
        "kidney raster {ra} polygon {pa}"
    );
    let e = ellipse([60.0, 50.0], 40.0, 25.0, 0.3, 500);
    let (ra, pa) = (raster_area(&e, 128, 128), signed_area(&e));
    assert!(
        (ra / pa - 1.0).abs() < 0.01,
        "ellipse raster {ra} polygon {pa}"
    );
}

#[test]
fn rasterize_small_cases() {
    // Square [0.5, 3.5]²: pixel centres 1, 2, 3 in each direction.
    let sq = [[0.5, 0.5], [3.5, 0.5], [3.5, 3.5], [0.5, 3.5]];
    let (w, h, data) = rasterize_raw(&sq, 5, 5).unwrap();
    assert_eq!((w, h), (5, 5));
    for y in 0..5 {
        for x in 0..5 {
            let inside = (1..=3).contains(&x) && (1..=3).contains(&y);
            assert_eq!(data[y * 5 + x], inside, "pixel ({x}, {y})");
        }
    }
    // Clipping: a polygon larger than the image fills it.
    let big = rectangle([2.0, 2.0], 100.0, 100.0, 40);
    assert!(rasterize_raw(&big, 4, 4).unwrap().2.iter().all(|&b| b));
    // Orientation does not matter.
    let rev: Vec<Point> = sq.iter().rev().copied().collect();
    assert_eq!(rasterize_raw(&rev, 5, 5).unwrap().2, data);
    assert!(matches!(
        rasterize_raw(&sq[..2], 5, 5),
        Err(Error::InvalidInput(_))
    ));
    assert!(matches!(
        rasterize_raw(&sq, 0, 5),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(matches!(
        rasterize_raw(&[[0.0, 0.0], [f64::NAN, 1.0], [1.0, 1.0]], 5, 5),
        Err(Error::InvalidInput(_))
    ));
}

#[test]
fn ellipse_is_uniform_in_arc_length() {
    let e = ellipse([100.0, 80.0], 60.0, 20.0, 0.7, 400);
    assert_eq!(e.len(), 400);
    assert!(signed_area(&e) > 0.0);
    let mean = perimeter(&e) / 400.0;
    for i in 0..400 {
        let l = dist(e[i], e[(i + 1) % 400]);
        assert!((l / mean - 1.0).abs() < 0.01, "edge {i}: {l} vs {mean}");
    }
    let area = std::f64::consts::PI * 60.0 * 20.0;
    assert!((signed_area(&e) / area - 1.0).abs() < 0.005);
    // Points lie on the ellipse.
    let (sn, cs) = 0.7f64.sin_cos();
    for p in &e {
        let (dx, dy) = (p[0] - 100.0, p[1] - 80.0);
        let (u, v) = (cs * dx + sn * dy, -sn * dx + cs * dy);
        assert!(((u / 60.0).powi(2) + (v / 20.0).powi(2) - 1.0).abs() < 1e-9);
    }
}

#[test]
fn circle_and_rectangle() {
    let c = circle([10.0, 20.0], 5.0, 64);
    assert_eq!(c.len(), 64);
    check_polygon(&c, "circle");
    assert!(c
        .iter()
        .all(|p| (dist(*p, [10.0, 20.0]) - 5.0).abs() < 1e-12));
    let r = rectangle([50.0, 40.0], 60.0, 20.0, 160);
    assert_eq!(r.len(), 160);
    check_polygon(&r, "rectangle");
    assert!((signed_area(&r) - 1200.0).abs() < 1e-9);
    assert!((perimeter(&r) - 160.0).abs() < 1e-9);
    for corner in [[20.0, 30.0], [80.0, 30.0], [80.0, 50.0], [20.0, 50.0]] {
        assert!(
            r.iter().any(|p| dist(*p, corner) < 1e-12),
            "corner {corner:?}"
        );
    }
    assert_eq!(rectangle([0.0, 0.0], 1.0, 1.0, 2).len(), 4);
}

#[test]
fn hand_mask_sizes() {
    for size in [64usize, 256] {
        let m = hand_mask(size).unwrap();
        assert_eq!((m.width(), m.height()), (size, size));
        let fill = m.data().iter().filter(|&&b| b).count() as f64 / (size * size) as f64;
        assert!(fill > 0.15 && fill < 0.5, "size {size}: fill {fill}");
        // The margin: the image border is background.
        assert!((0..size)
            .all(|i| !m.get(i, 0) && !m.get(0, i) && !m.get(i, size - 1) && !m.get(size - 1, i)));
    }
    assert!(hand_mask(0).is_err());
    let r = rasterize(&circle([8.0, 8.0], 5.0, 100), 16, 16).unwrap();
    assert!(r.get(8, 8) && !r.get(0, 0));
}

#[test]
fn fitted_hand_fits_each_size() {
    for size in [256usize, 512, 1024, 2048] {
        let h = hand_fitted(size);
        let s = size as f64;
        for p in &h {
            assert!(p[0] > 0.02 * s && p[0] < 0.98 * s && p[1] > 0.02 * s && p[1] < 0.98 * s);
        }
        let mut bbox = EMPTY_BOX;
        for &p in &h {
            grow_box(&mut bbox, p, 0.0);
        }
        let extent = (bbox[2] - bbox[0]).max(bbox[3] - bbox[1]);
        assert!(
            (extent / (0.9 * s) - 1.0).abs() < 0.02,
            "size {size}: extent {extent}"
        );
    }
}

#[test]
fn bad_params_fall_back() {
    let h = hand(
        &HandParams::default()
            .with_finger_width(-3.0)
            .with_scale(f64::NAN),
    );
    check_polygon(&h, "hand with bad params");
    let k = kidney(
        &KidneyParams::default()
            .with_length(0.0)
            .with_hilum_depth(5.0),
    );
    check_polygon(&k, "kidney with bad params");
}

/// Writes /tmp/synthetic_hands.png and /tmp/synthetic_kidneys.png for a visual check:
/// `cargo test --lib synthetic -- --ignored render`.
#[test]
#[ignore]
fn render_png() {
    let tile = |polys: &[Vec<Point>], size: usize, path: &str| {
        let cols = 3;
        let rows = polys.len().div_ceil(cols);
        let mut img = image::GrayImage::new((cols * size) as u32, (rows * size) as u32);
        for (k, p) in polys.iter().enumerate() {
            let (_, _, data) = rasterize_raw(p, size, size).unwrap();
            let (ox, oy) = ((k % cols) * size, (k / cols) * size);
            for y in 0..size {
                for x in 0..size {
                    let border = x == 0 || y == 0;
                    let v = if data[y * size + x] {
                        255
                    } else if border {
                        128
                    } else {
                        0
                    };
                    img.put_pixel((ox + x) as u32, (oy + y) as u32, image::Luma([v]));
                }
            }
        }
        img.save(path).unwrap();
    };
    let mut hands = vec![hand(&HandParams::default())];
    hands.extend(hand_family(5, 11));
    tile(&hands, 512, "/tmp/synthetic_hands.png");
    let mut kidneys = vec![kidney(&KidneyParams::default())];
    kidneys.extend(kidney_family(5, 11));
    tile(&kidneys, 256, "/tmp/synthetic_kidneys.png");
}

/// The level-set tracer's own output, to the bit (checksum computed before the three tracers
/// were written once): two discs meeting at a point (saddle cells), a NaN hole, nothing inside.
#[test]
fn level_set_tracer_is_pinned() {
    let mut all = crate::testutil::Checksum::default();
    let discs = |p: Point| {
        let a = ((p[0] - 10.0).powi(2) + (p[1] - 10.0).powi(2)).sqrt() - 5.0;
        let b = ((p[0] - 17.5).powi(2) + (p[1] - 17.5).powi(2)).sqrt() - 5.6;
        a.min(b)
    };
    all.poly(&trace_largest_loop(discs, [0.0, 0.0, 30.0, 30.0], 60));
    all.poly(&trace_largest_loop(discs, [0.0, 0.0, 30.0, 30.0], 61));
    let holed = |p: Point| {
        if (p[0] - 1.0).abs() < 0.3 && p[1] > 0.0 {
            f64::NAN
        } else {
            p[0].hypot(p[1] * 1.7) - 3.0
        }
    };
    all.poly(&trace_largest_loop(holed, [-4.0, -3.0, 4.0, 3.0], 90));
    all.poly(&trace_largest_loop(
        |p: Point| {
            smin(
                capsule_sd(p, [0.0, 0.0], [5.0, 1.0], 1.0),
                p[0].hypot(p[1]) - 2.0,
                0.8,
            )
        },
        [-3.0, -3.0, 7.0, 3.0],
        133,
    ));
    assert!(trace_largest_loop(|_: Point| 1.0, [0.0, 0.0, 1.0, 1.0], 10).is_empty());
    assert_eq!(all.0, 13899742821805454470, "trace_largest_loop");
}

#[test]
fn rasterize_refuses_images_too_large_to_allocate() {
    // Each of these used to abort the process ("memory allocation of ... failed").
    let sq = rectangle([2.0, 2.0], 3.0, 3.0, 4);
    for (w, h, name) in [
        (1_000_000, 1_000_000, "width"),
        (1, 1 << 21, "height"),
        (1 << 21, 1, "width"),
        (usize::MAX, 2, "width"),
    ] {
        match rasterize_raw(&sq, w, h) {
            Err(Error::InvalidParameter { name: n, reason }) => {
                assert_eq!(n, name, "{w} x {h}: {reason}");
            }
            other => panic!("{w} x {h}: {other:?}"),
        }
    }
    let msg = rasterize_raw(&sq, 1_000_000, 1_000_000)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("at most 2147483648 pixels"), "{msg}");
    // At the limits, a small image still works.
    assert_eq!(rasterize_raw(&sq, 1, 4).unwrap().2.len(), 4);
}
