//! Large inputs: an 8192 × 8192 mask and a 10⁶-point outline must work (or fail fast with a clear
//! error); peak memory (VmHWM from `/proc/self/status`) and wall time are printed.
//!
//! The full-size tests are `#[ignore]` (heavy: ~70 MB of mask plus decoding); run them in release,
//! one at a time so that the memory figures are per test:
//!
//! ```text
//! cargo test --release --test large_input -- --ignored --nocapture --test-threads=1
//! ```
//!
//! The light variants (512² mask, 10⁴ points) run with the normal `cargo test`. The tests in this
//! file also serialise themselves with a mutex, and reset the peak-RSS counter before each
//! measurement (`echo 5 > /proc/self/clear_refs`, Linux), so the printed peak is that of the test
//! (plus whatever the process already held).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::sync::Mutex;
use std::time::Instant;

use medialmark::geometry::Point;
use medialmark::SplitMix64;
use medialmark::{binarize, MaskParams, Pixels};
use medialmark::{Shape, ShapeParams};

static SERIAL: Mutex<()> = Mutex::new(());

/// `VmHWM` (peak resident set) and `VmRSS` in MiB, when `/proc` has them.
fn memory_mib() -> Option<(f64, f64)> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let field = |name: &str| -> Option<f64> {
        let line = s.lines().find(|l| l.starts_with(name))?;
        let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kb / 1024.0)
    };
    Some((field("VmHWM:")?, field("VmRSS:")?))
}

/// Resets the peak-RSS counter to the current RSS (Linux >= 4.0); silently does nothing elsewhere.
fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// Runs `f`, printing wall time and peak memory under `label`.
fn measure<T>(label: &str, f: impl FnOnce() -> T) -> T {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    reset_peak();
    let before = memory_mib();
    let t = Instant::now();
    let out = f();
    let secs = t.elapsed().as_secs_f64();
    match (before, memory_mib()) {
        (Some((_, rss0)), Some((hwm, rss1))) => eprintln!(
            "{label}: {secs:.2} s, peak RSS {hwm:.1} MiB (RSS before {rss0:.1} MiB, after {rss1:.1} MiB)"
        ),
        _ => eprintln!("{label}: {secs:.2} s (no /proc/self/status)"),
    }
    out
}

/// A centred disc of radius `0.4 * size` in a `size` × `size` boolean image, through
/// `mask::binarize` and `Shape::from_mask`.
fn disc_mask(size: usize) {
    let label = format!("disc mask {size}x{size}");
    let shape = measure(&label, || {
        let c = 0.5 * (size as f64 - 1.0);
        let r2 = (0.4 * size as f64).powi(2);
        let pixels: Vec<bool> = (0..size * size)
            .map(|i| {
                let (x, y) = ((i % size) as f64, (i / size) as f64);
                (x - c).powi(2) + (y - c).powi(2) <= r2
            })
            .collect();
        let mask = binarize(Pixels::Bool(&pixels), size, size, &MaskParams::default())?;
        drop(pixels);
        Shape::from_mask(&mask, &ShapeParams::default())
    });
    let shape = shape.unwrap_or_else(|e| panic!("{label}: {e}"));
    let r = 0.4 * size as f64;
    let rel = (shape.area() / (std::f64::consts::PI * r * r) - 1.0).abs();
    assert!(rel < 0.01, "{label}: area off by {rel}");
    let g = shape.gamma_samples(1.0 / 3.0).unwrap();
    assert!(g.len() >= 3);
    eprintln!(
        "{label}: {} interior endings, {} γ-samples",
        shape.medial_axis().endings.len(),
        g.len()
    );
}

/// A circle of radius 1000 with radial noise of relative amplitude `noise` at `n` points
/// (star-shaped, so simple), through `Shape::from_points`. With `noise = 0.01` and 10⁶ points the
/// noise (10 units) is ~1600 times the point spacing (0.006): a zigzag of long, overlapping edges,
/// the worst case of the self-intersection check; `1e-6` is below the spacing.
fn noisy_circle(n: usize, noise: f64) {
    let label = format!("noisy circle, {n} points, noise {noise:e}");
    let mut rng = SplitMix64::new(0x5EED);
    let mut next = move || rng.next_f64();
    let pts: Vec<Point> = (0..n)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            let r = 1000.0 * (1.0 + noise * (next() - 0.5));
            [r * t.cos(), r * t.sin()]
        })
        .collect();
    let shape = measure(&label, || Shape::from_points(&pts, &ShapeParams::default()));
    let shape = shape.unwrap_or_else(|e| panic!("{label}: {e}"));
    let rel = (shape.area() / (std::f64::consts::PI * 1e6) - 1.0).abs();
    assert!(rel < 0.02, "{label}: area off by {rel}");
    let g = shape.gamma_samples(1.0 / 3.0).unwrap();
    eprintln!(
        "{label}: {} interior endings, {} γ-samples",
        shape.medial_axis().endings.len(),
        g.len()
    );
}

#[test]
#[ignore = "heavy (8192x8192 mask): cargo test --release --test large_input -- --ignored --nocapture --test-threads=1"]
fn disc_mask_8192() {
    disc_mask(8192);
}

#[test]
fn disc_mask_512() {
    disc_mask(512);
}

#[test]
#[ignore = "heavy (10^6 points): cargo test --release --test large_input -- --ignored --nocapture --test-threads=1"]
fn noisy_circle_million_points() {
    noisy_circle(1_000_000, 0.01);
}

#[test]
#[ignore = "heavy (10^6 points): cargo test --release --test large_input -- --ignored --nocapture --test-threads=1"]
fn fine_noisy_circle_million_points() {
    noisy_circle(1_000_000, 1e-6);
}

#[test]
fn noisy_circle_ten_thousand_points() {
    noisy_circle(10_000, 0.01);
}
