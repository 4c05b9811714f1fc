//! Medial axis, local feature size and gamma-sampling through the public API.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use medialmark::geometry::{dist, Point};
use medialmark::local_feature_size;
use medialmark::synthetic::{circle, ellipse, hand, rectangle, HandParams};
use medialmark::Contour;
use medialmark::{gamma_sample, satisfies_gamma};
use medialmark::{largest_component, read_mask, MaskParams};
use medialmark::{medial_axis, MedialParams, Skeleton};
use medialmark::{resample, trace_boundary, ContourParams};

fn skel(c: &Contour) -> Skeleton {
    medial_axis(c, &MedialParams::default()).unwrap()
}

fn closed(points: Vec<Point>) -> Contour {
    Contour::new(points).unwrap()
}

#[test]
fn rectangle_has_four_endings_near_its_corners() {
    let (w, h) = (300.0, 150.0);
    let c = closed(rectangle([200.0, 100.0], w, h, 1800));
    let sk = skel(&c);
    let ax = &sk.interior;
    assert_eq!(ax.endings.len(), 4, "{:?}", ax.endings);
    let corners = [[50.0, 25.0], [350.0, 25.0], [350.0, 175.0], [50.0, 175.0]];
    for &q in &corners {
        let d = ax
            .endings
            .iter()
            .map(|&v| dist(ax.vertices[v], q))
            .fold(f64::INFINITY, f64::min);
        assert!(d < 0.2 * h, "corner {q:?}: nearest ending {d}");
    }
}

#[test]
fn circle_has_no_endings_and_lfs_is_the_radius() {
    let c = closed(circle([0.0, 0.0], 80.0, 1000));
    let sk = skel(&c);
    assert!(sk.interior.endings.len() <= 1);
    let lfs = local_feature_size(&c, &sk).unwrap();
    assert!(
        lfs.iter().all(|l| (l - 80.0).abs() < 0.8),
        "{:?}",
        &lfs[..5]
    );
}

#[test]
fn ellipse_has_two_endings_near_the_ends_of_its_axis() {
    let (a, b) = (200.0, 100.0);
    let theta: f64 = 0.4;
    let centre = [300.0, 250.0];
    let c = closed(ellipse(centre, a, b, theta, 2000));
    let sk = skel(&c);
    let ax = &sk.interior;
    assert_eq!(ax.endings.len(), 2, "{:?}", ax.endings);
    let xe = (a * a - b * b) / a;
    for &v in &ax.endings {
        let p = ax.vertices[v];
        let (dx, dy) = (p[0] - centre[0], p[1] - centre[1]);
        let along = dx * theta.cos() + dy * theta.sin();
        let across = -dx * theta.sin() + dy * theta.cos();
        assert!(across.abs() < 1.0, "{p:?}");
        assert!(
            (along.abs() - xe).abs() < 0.1 * xe,
            "along {along}, expected ±{xe}"
        );
    }
}

/// Fingertips of the default hand are the interior endings far above the palm centre.
fn tip_count(sk: &Skeleton, centre: Point, palm: f64, up: Point) -> usize {
    sk.interior
        .endings
        .iter()
        .filter(|&&v| {
            let p = sk.interior.vertices[v];
            (p[0] - centre[0]) * up[0] + (p[1] - centre[1]) * up[1] > 0.8 * palm
        })
        .count()
}

#[test]
fn synthetic_hand_has_one_ending_per_finger() {
    let p = HandParams::default();
    let c = closed(hand(&p));
    let sk = skel(&c);
    let n = sk.interior.endings.len();
    let tips = tip_count(&sk, p.center, p.palm_radius, [0.0, -1.0]);
    eprintln!(
        "default hand: {n} interior endings, {tips} above the palm, exterior {}",
        sk.exterior.endings.len()
    );
    // five digits (the thumb points up-left) plus one or two at the wrist stump
    assert!(tips >= 4, "{tips}");
    assert!((6..=7).contains(&n), "{n}");
    assert!(sk.exterior.endings.len() >= 4);
}

#[test]
fn ending_count_is_invariant_to_pose_and_start() {
    let base = closed(hand(&HandParams::default()));
    let sk = skel(&base);
    let (ni, ne) = (sk.interior.endings.len(), sk.exterior.endings.len());
    for (k, (rot, scale, shift)) in [(0.7, 1.0, 0usize), (2.0, 0.5, 311), (-1.2, 2.5, 977)]
        .into_iter()
        .enumerate()
    {
        let mut p = HandParams::default();
        p.rotation = rot;
        p.scale = scale;
        p.center = [1000.0, -400.0];
        let mut c = hand(&p);
        let len = c.len();
        c.rotate_left(shift % len);
        let s2 = skel(&closed(c));
        assert_eq!(s2.interior.endings.len(), ni, "pose {k}");
        assert!(
            s2.exterior.endings.len().abs_diff(ne) <= 1,
            "pose {k}: {} vs {ne}",
            s2.exterior.endings.len()
        );
    }
}

#[test]
fn gamma_sampling_of_a_hand() {
    let c = closed(hand(&HandParams::default()));
    let sk = skel(&c);
    let lfs = local_feature_size(&c, &sk).unwrap();
    let mut prev = usize::MAX;
    for g in [0.2, 0.4, 0.6] {
        let s = gamma_sample(&c, &lfs, g).unwrap();
        assert!(satisfies_gamma(&c, &lfs, &s, g));
        assert!(s.len() <= prev);
        prev = s.len();
    }
}

/// The Kimia hands through the whole front end (mask -> contour -> medial axis).
#[test]
fn kimia_hands_through_the_contour_stage() {
    let Some(root) = common::data_root() else {
        return;
    };
    let dir = root.join("kimia99_rotnorm/raw");
    let mut counts = Vec::new();
    for k in 1..=11 {
        let path = dir.join(format!("trainimage7_{k}.png"));
        if !path.exists() {
            eprintln!("skipping: {} missing", path.display());
            return;
        }
        let mask = read_mask(&path, &MaskParams::default()).unwrap();
        let comp = largest_component(&mask).unwrap();
        let poly = trace_boundary(&comp.mask).unwrap();
        let c = resample(&poly, &ContourParams::for_mask()).unwrap();
        let sk = skel(&c.points);
        let lfs = local_feature_size(&c.points, &sk).unwrap();
        assert!(lfs.iter().all(|l| l.is_finite() && *l > 0.0));
        counts.push(sk.interior.endings.len());
    }
    eprintln!("kimia hands, interior endings (contour::resample for_mask): {counts:?}");
    assert!(counts.iter().all(|&n| (5..=8).contains(&n)), "{counts:?}");
}
