//! Pins, to the bit, what every marching-squares caller and every arc-length resampler returns.
//!
//! The checksums were computed with the three separate tracers (`trace_boundary`, the synthetic
//! shapes' `trace_largest_loop` and the test helper `marching`) and the resampling loops as they
//! stood before they were written once (`contour::marching`, `geometry::even_arc_stops`). The
//! synthetic shapes and the traced masks feed every result of the project, so a change to any of
//! these numbers is a change of output, never a refactoring.
#![allow(clippy::unwrap_used)]

use super::trace_boundary;
use crate::geometry::resample_closed;
use crate::mask::Mask;
use crate::rng::SplitMix64;
use crate::sampling::even_sample;
use crate::synthetic::{
    ellipse, hand, hand_family, hand_mask, kidney, kidney_family, HandParams, KidneyParams,
};
use crate::testutil::{self, Checksum};

/// Masks with every kind of cell: random pixels (saddles everywhere, several components, holes),
/// blobs touching the border, a single pixel, a line, a diagonal bridge, the synthetic hand.
fn masks() -> Vec<Mask> {
    let mut out = Vec::new();
    let mut st = SplitMix64::new(13);
    for &(w, h, density) in &[
        (7usize, 5usize, 0.5f64),
        (23, 17, 0.45),
        (40, 31, 0.6),
        (64, 64, 0.3),
    ] {
        let data = (0..w * h).map(|_| st.next_f64() < density).collect();
        out.push(Mask::new(w, h, data).unwrap());
    }
    let blob = |w: usize, h: usize, f: &dyn Fn(f64, f64) -> bool| {
        let data = (0..w * h)
            .map(|i| f((i % w) as f64, (i / w) as f64))
            .collect();
        Mask::new(w, h, data).unwrap()
    };
    out.push(blob(50, 40, &|x, y| {
        (x - 3.0).powi(2) / 400.0 + (y - 20.0).powi(2) / 150.0 <= 1.0
    }));
    out.push(blob(3, 3, &|x, y| x == 1.0 && y == 1.0));
    out.push(blob(5, 1, &|_, _| true));
    out.push(blob(6, 6, &|x, y| {
        (x <= 1.0 && y <= 1.0) || ((2.0..=3.0).contains(&x) && (2.0..=3.0).contains(&y))
    }));
    out.push(blob(9, 9, &|x, y| {
        ((x as i64 + y as i64) % 2 == 0) && x > 0.0
    }));
    out.push(hand_mask(160).unwrap());
    out
}

#[test]
fn traced_masks_are_pinned() {
    let mut all = Checksum::default();
    for m in masks() {
        all.poly(&trace_boundary(&m).unwrap());
    }
    assert_eq!(all.0, 6004949979709854562, "trace_boundary");
}

#[test]
fn synthetic_shapes_are_pinned() {
    let mut all = Checksum::default();
    all.poly(&hand(&HandParams::default()));
    all.poly(&hand(
        &HandParams::default()
            .with_rotation(0.7)
            .with_scale(0.3)
            .with_n_points(333),
    ));
    all.poly(&kidney(&KidneyParams::default()));
    all.poly(&kidney(
        &KidneyParams::default().with_angle(-1.1).with_n_points(257),
    ));
    for p in hand_family(3, 7).iter().chain(&kidney_family(3, 11)) {
        all.poly(p);
    }
    all.poly(&ellipse([3.0, -2.0], 40.0, 11.0, 0.4, 301));
    all.poly(&ellipse([0.0, 0.0], 5.0, 5.0, 0.0, 7));
    assert_eq!(all.0, 16496547836904535726, "synthetic shapes");
}

#[test]
fn test_tracer_and_resamplers_are_pinned() {
    let mut all = Checksum::default();
    all.poly(&testutil::hand(500));
    // The test tracer on a pixel grid, as `image_contour` calls it.
    for m in masks() {
        let (w, h) = (m.width(), m.height());
        let inside =
            |i: usize, j: usize| i >= 1 && j >= 1 && i <= w && j <= h && m.get(i - 1, j - 1);
        let cut = |(i0, j0): (usize, usize), (i1, j1): (usize, usize)| {
            [0.5 * (i0 + i1) as f64 - 1.0, 0.5 * (j0 + j1) as f64 - 1.0]
        };
        let poly = testutil::marching(w + 2, h + 2, &inside, &cut);
        all.poly(&poly);
        all.poly(&resample_closed(&poly, 97));
    }
    let mut idx = Checksum::default();
    let c = testutil::star(10.0, 0.3, 400);
    let noisy = testutil::noisy_circle(5.0, 0.2, 300, 3);
    for (poly, n) in [
        (&c, 7usize),
        (&c, 400),
        (&c, 133),
        (&noisy, 50),
        (&noisy, 299),
    ] {
        let s = even_sample(poly, n).unwrap();
        idx.word(s.len() as u64);
        for k in s {
            idx.word(k as u64);
        }
    }
    assert_eq!(
        (all.0, idx.0),
        (8665255701524725860, 16565340145122062272),
        "test tracer, resample_closed, even_sample"
    );
}
