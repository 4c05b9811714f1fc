//! Unit tests of the medial-axis stage.

use super::triangulation::EXTERIOR_FAR;
use super::*;
use crate::contour::{resample, ContourParams};
use crate::testutil::{
    circle, contour, data_root, ellipse, hand, image_contour, noisy_circle, rectangle, star,
};

#[test]
fn circle_has_no_endings() {
    let c = circle(100.0, 1000);
    let sk = medial_axis(&c, &MedialParams::default()).unwrap();
    let ax = &sk.interior;
    assert!(ax.endings.len() <= 1, "endings {:?}", ax.endings);
    assert!(ax.vertices.len() <= 3);
    for (v, r) in ax.vertices.iter().zip(&ax.radii) {
        assert!(v[0].hypot(v[1]) < 1.0);
        assert!((r - 100.0).abs() < 0.5);
    }
    assert!(sk.exterior.is_empty());
}

#[test]
fn ellipse_two_endings_near_foci_of_evolute() {
    let (a, b) = (200.0, 100.0);
    let c = ellipse(a, b, 2000);
    let sk = medial_axis(&c, &MedialParams::default()).unwrap();
    let ax = &sk.interior;
    assert_eq!(ax.endings.len(), 2, "{:?}", ax.endings);
    assert!(ax.junctions.is_empty());
    assert_eq!(ax.branches.len(), 1);
    let xe = (a * a - b * b) / a;
    let mut xs: Vec<f64> = ax.endings.iter().map(|&v| ax.vertices[v][0]).collect();
    xs.sort_by(f64::total_cmp);
    // The pruned ending lies a little inside the true end of the axis.
    assert!(xs[0] < -0.8 * xe && xs[0] > -xe - 1.0, "{xs:?}");
    assert!(xs[1] > 0.8 * xe && xs[1] < xe + 1.0, "{xs:?}");
    for &v in &ax.endings {
        assert!(ax.vertices[v][1].abs() < 1.0);
    }
    // All axis vertices on the major axis segment.
    for v in &ax.vertices {
        assert!(v[1].abs() < 1.0 && v[0].abs() <= xe + 1.0);
    }
    // Tangent arcs: forward from t0 to t1 is the short arc through the tip.
    let s = cumulative_arclength(&c);
    let total = perimeter(&c);
    for (k, &v) in ax.endings.iter().enumerate() {
        let [t0, t1] = ax.tangents[k];
        let fwd = (s[t1] - s[t0]).rem_euclid(total);
        assert!(fwd < 0.5 * total);
        // the tip (x = ±a) lies on that arc
        let tip = if ax.vertices[v][0] > 0.0 { 0 } else { 1000 };
        let ft = (s[tip] - s[t0]).rem_euclid(total);
        assert!(ft <= fwd, "tip not on the tangent arc");
    }
}

#[test]
fn rectangle_four_endings_at_corners() {
    for rc in [0.0, 10.0] {
        let c = rectangle(300.0, 150.0, rc, 1800);
        let sk = medial_axis(&c, &MedialParams::default()).unwrap();
        let ax = &sk.interior;
        assert_eq!(ax.endings.len(), 4, "rc {rc}: {:?}", ax.endings);
        assert_eq!(ax.junctions.len(), 2, "rc {rc}");
        for &v in &ax.endings {
            let p = ax.vertices[v];
            let corner_dist = [[0.0, 0.0], [300.0, 0.0], [300.0, 150.0], [0.0, 150.0]]
                .iter()
                .map(|&q| dist(p, q))
                .fold(f64::INFINITY, f64::min);
            assert!(corner_dist < 40.0, "rc {rc}: ending {p:?}");
        }
        assert!(sk.exterior.is_empty() || sk.exterior.edges.is_empty());
    }
}

#[test]
fn star_five_endings_and_exterior_concavities() {
    let c = star(100.0, 0.3, 2000);
    let sk = medial_axis(&c, &MedialParams::default()).unwrap();
    assert_eq!(sk.interior.endings.len(), 5);
    assert_eq!(sk.exterior.endings.len(), 5, "{:?}", sk.exterior);
    assert_eq!(sk.exterior.open_ends.len(), 5);
}

#[test]
fn synthetic_hand_one_ending_per_finger() {
    let c = hand(2000);
    let sk = medial_axis(&c, &MedialParams::default()).unwrap();
    let ax = &sk.interior;
    let tips: Vec<Point> = ax.endings.iter().map(|&v| ax.vertices[v]).collect();
    let fingers = [150.0f64, 105.0, 85.0, 65.0, 40.0];
    for ang in fingers {
        let t = ang.to_radians();
        let hits = tips
            .iter()
            .filter(|p| {
                let along = p[0] * t.cos() + p[1] * t.sin();
                let across = (-p[0] * t.sin() + p[1] * t.cos()).abs();
                along > 60.0 && across < 6.0
            })
            .count();
        assert_eq!(hits, 1, "finger at {ang}: {tips:?}");
    }
}

#[test]
fn noisy_circle_few_endings() {
    let c = noisy_circle(100.0, 0.01, 1500, 7);
    let sk = medial_axis(&c, &MedialParams::default()).unwrap();
    assert!(sk.interior.endings.len() <= 3, "{:?}", sk.interior.endings);
    let raw = raw_medial_axis(&c).unwrap();
    assert!(raw.interior.endings.len() > 50);
}

#[test]
fn raw_axis_is_a_tree_with_graph_invariants() {
    let c = star(100.0, 0.3, 600);
    let raw = raw_medial_axis(&c).unwrap();
    for ax in [&raw.interior, &raw.exterior] {
        assert_eq!(ax.vertices.len(), ax.radii.len());
        assert_eq!(ax.edges.len(), ax.generators.len());
        assert_eq!(ax.endings.len(), ax.tangents.len());
        for e in &ax.edges {
            assert!(e[0] < ax.vertices.len() && e[1] < ax.vertices.len() && e[0] != e[1]);
        }
        for v in &ax.vertices {
            assert!(v[0].is_finite() && v[1].is_finite());
        }
        let nb: usize = ax.branches.iter().map(|b| b.len() - 1).sum();
        assert_eq!(nb, ax.edges.len());
    }
    // interior of a simple polygon: a tree
    assert_eq!(raw.interior.edges.len() + 1, raw.interior.vertices.len());
    // Radii: each vertex's disc touches the generators of its edges.
    let ax = &raw.interior;
    for (k, &[a, _]) in ax.edges.iter().enumerate() {
        let [g0, g1] = ax.generators[k];
        assert!((dist(ax.vertices[a], c[g0]) - ax.radii[a]).abs() < 1e-6 * 100.0);
        assert!((dist(ax.vertices[a], c[g1]) - ax.radii[a]).abs() < 1e-6 * 100.0);
    }
}

#[test]
fn invariance_of_ending_count() {
    let c = star(100.0, 0.3, 1500);
    let base = medial_axis(&c, &MedialParams::default()).unwrap();
    let (ni, ne) = (base.interior.endings.len(), base.exterior.endings.len());
    let th: f64 = 0.7;
    let moved: Vec<Point> = c
        .iter()
        .map(|p| {
            [
                3.0 * (th.cos() * p[0] - th.sin() * p[1]) + 500.0,
                3.0 * (th.sin() * p[0] + th.cos() * p[1]) - 20.0,
            ]
        })
        .collect();
    let mut shifted = moved.clone();
    shifted.rotate_left(377);
    let shifted = contour(shifted);
    let sk = medial_axis(&shifted, &MedialParams::default()).unwrap();
    assert_eq!(sk.interior.endings.len(), ni);
    assert_eq!(sk.exterior.endings.len(), ne);
}

#[test]
fn errors() {
    // Too few or non-finite points cannot reach the stage: `Contour::new` refuses them (its
    // unit test in `contour::tests`).
    let p = MedialParams::default();
    let c = contour(circle(10.0, 50).iter().rev().copied().collect());
    assert!(matches!(medial_axis(&c, &p), Err(Error::InvalidInput(_))));
    let c = circle(10.0, 50);
    assert!(matches!(
        medial_axis(&c, &MedialParams::default().with_prune(0.7)),
        Err(Error::InvalidParameter { name: "prune", .. })
    ));
    let line = contour(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]);
    assert!(matches!(medial_axis(&line, &p), Err(Error::Degenerate(_))));
    // A bow tie with positive net area: self-intersecting.
    let bow = contour(vec![
        [0.0, 0.0],
        [4.0, 0.0],
        [4.0, 2.0],
        [1.0, -1.0],
        [0.0, 2.0],
    ]);
    let r = medial_axis(&bow, &p);
    assert!(
        matches!(
            r,
            Err(Error::SelfIntersecting { .. })
                | Err(Error::Degenerate(_))
                | Err(Error::InvalidInput(_))
        ),
        "{r:?}"
    );
}

#[test]
fn duplicate_points_are_tolerated() {
    let mut c = circle(50.0, 400).into_points();
    c.insert(10, c[10]);
    let c = contour(c);
    let sk = medial_axis(&c, &MedialParams::default()).unwrap();
    assert!(sk.interior.endings.len() <= 1);
    for g in &sk.interior.generators {
        assert!(g[0] < c.len() && g[1] < c.len());
    }
}

/// Measurement behind the default `prune` (prints a table; asserts only sanity).
#[test]
fn kimia_hand_endings() {
    let Some(root) = data_root() else { return };
    let dir = root.join("kimia99_rotnorm/raw");
    let prunes = [0.01, 0.015, 0.02, 0.025, 0.03, 0.04, 0.05, 0.06];
    for smooth in [0.0, 1.0] {
        for prot in [0.0, 0.05, 0.1, 0.2] {
            eprintln!("smooth sigma = {smooth} samples (spacing 1 px), protrusion = {prot}");
            eprintln!("prune | interior endings, hands 1..11 | exterior endings | junctions");
            for &pr in &prunes {
                let mut ie = Vec::new();
                let mut ee = Vec::new();
                let mut jn = Vec::new();
                for k in 1..=11 {
                    let path = dir.join(format!("trainimage7_{k}.png"));
                    if !path.exists() {
                        eprintln!("skipping: {} missing", path.display());
                        return;
                    }
                    let c = image_contour(&path, smooth, 1.0);
                    let p = MedialParams::default().with_prune(pr).with_protrusion(prot);
                    let sk = medial_axis(&c, &p).unwrap();
                    ie.push(sk.interior.endings.len());
                    ee.push(sk.exterior.endings.len());
                    jn.push(sk.interior.junctions.len());
                }
                eprintln!("{pr:.3} | {ie:?} | {ee:?} | {jn:?}");
            }
        }
    }
}

/// Debug figure: MEDIALMARK_FIG=dir renders the Kimia hands with their axes (not a test of
/// anything; skipped unless the variable is set).
#[test]
fn kimia_hand_figures() {
    let Some(out) = std::env::var_os("MEDIALMARK_FIG") else {
        return;
    };
    let Some(root) = data_root() else { return };
    let env = |k: &str, d: f64| {
        std::env::var(k)
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let params = MedialParams::default()
        .with_prune(env("MEDIALMARK_PRUNE", 0.03))
        .with_protrusion(env("MEDIALMARK_PROTRUSION", 0.1));
    for k in 1..=11 {
        let path = root.join(format!("kimia99_rotnorm/raw/trainimage7_{k}.png"));
        let c = image_contour(&path, 0.0, 1.0);
        let sk = medial_axis(&c, &params).unwrap();
        let s = 4.0;
        let mut img = image::RgbImage::from_pixel(128 * 4, 128 * 4, image::Rgb([255, 255, 255]));
        let mut plot = |p: Point, col: [u8; 3], rad: i64| {
            for dx in -rad..=rad {
                for dy in -rad..=rad {
                    let (x, y) = ((p[0] * s) as i64 + dx, (p[1] * s) as i64 + dy);
                    if x >= 0 && y >= 0 && x < 512 && y < 512 {
                        img.put_pixel(x as u32, y as u32, image::Rgb(col));
                    }
                }
            }
        };
        for p in c.iter() {
            plot(*p, [0, 0, 0], 0);
        }
        for (ax, col) in [(&sk.interior, [0, 0, 255]), (&sk.exterior, [0, 160, 0])] {
            for &[a, b] in &ax.edges {
                for t in 0..20 {
                    let u = t as f64 / 20.0;
                    let (pa, pb) = (ax.vertices[a], ax.vertices[b]);
                    plot(
                        [pa[0] + u * (pb[0] - pa[0]), pa[1] + u * (pb[1] - pa[1])],
                        col,
                        0,
                    );
                }
            }
            for (i, &e) in ax.endings.iter().enumerate() {
                plot(ax.vertices[e], [255, 0, 0], 3);
                for t in ax.tangents[i] {
                    plot(c[t], [255, 128, 0], 2);
                }
            }
            for &e in &ax.junctions {
                plot(ax.vertices[e], [200, 0, 200], 2);
            }
        }
        img.save(std::path::Path::new(&out).join(format!("hand{k}.png")))
            .unwrap();
    }
}

#[test]
fn timing_report() {
    let c = star(100.0, 0.3, 2000);
    let p = MedialParams::default();
    let _ = medial_axis(&c, &p).unwrap();
    let reps = 20;
    let t0 = std::time::Instant::now();
    for _ in 0..reps {
        std::hint::black_box(medial_axis(std::hint::black_box(&c), &p).unwrap());
    }
    let dt = t0.elapsed().as_secs_f64() / reps as f64;
    eprintln!(
        "medial_axis: 2000 points star: {:.3} ms ({:.3} us/point)",
        dt * 1e3,
        dt * 1e6 / 2000.0
    );
}

/// Sampled straight sides give sliver exterior triangles; their circumcentres must not make
/// an exterior axis that reaches the shape (it gave LFS = 0 mid-side before EXTERIOR_FAR).
#[test]
fn convex_polygons_have_positive_lfs() {
    let polys: [&[Point]; 3] = [
        &[[0.0, 0.0], [100.0, 0.0], [50.0, 80.0]],
        &[[0.0, 0.0], [100.0, 0.0], [50.0, 86.602_540_378]],
        &[
            [0.0, 0.0],
            [60.0, -10.0],
            [110.0, 30.0],
            [80.0, 90.0],
            [10.0, 70.0],
        ],
    ];
    for poly in polys {
        let c = resample(poly, &ContourParams::default()).unwrap();
        let sk = medial_axis(&c.points, &MedialParams::default()).unwrap();
        let lfs = crate::lfs::local_feature_size(&c.points, &sk).unwrap();
        let min = lfs.iter().copied().fold(f64::INFINITY, f64::min);
        let spacing = c.perimeter / c.points.len() as f64;
        // Only at a corner does the LFS of a polygon go to zero; a sample next to a corner
        // is at least about a spacing from it.
        assert!(min > 0.05 * spacing, "min LFS {min} (spacing {spacing})");
        assert!(sk.exterior.radii.iter().all(|&r| r <= EXTERIOR_FAR * 200.0));
    }
}
