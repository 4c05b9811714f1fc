//! Criterion benchmarks of the pipeline, one group per stage; ids read `group/parameter`, where the
//! parameter is the input size (mask side in pixels, contour points or matrix order).
//!
//! Run with `cargo bench --bench pipeline`; a single stage with e.g.
//! `cargo bench --bench pipeline -- medial_axis`.
//!
//! The constrained Delaunay triangulation inside [`medialmark::medial_axis`] is not
//! public, so it has no group of its own; `raw_medial_axis/<n>` (triangulation + unpruned
//! skeleton) next to `medial_axis/<n>` shows what the pruning costs.
// Benchmark set-up may panic: unwrap keeps the timed closures short and readable.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use medialmark::synthetic::{self, HandParams};
use medialmark::Contour;
use medialmark::SplitMix64;
use medialmark::{
    gamma_sample, lapjv, largest_component, local_feature_size, medial_axis, raw_medial_axis,
    resample, trace_boundary, ContourParams, MedialParams, Point, Shape, ShapeParams,
};
use medialmark::{match_inputs, MatchInput, MatchParams};
use medialmark::{shape_contexts, ShapeContextParams};

const MASK_SIZES: [usize; 4] = [256, 512, 1024, 2048];
const CONTOUR_SIZES: [usize; 6] = [500, 1000, 2000, 4000, 8000, 20000];
const MATRIX_SIZES: [usize; 4] = [50, 100, 200, 500];

/// The default synthetic hand resampled at `n` points (no smoothing).
fn dense_hand(n: usize) -> Contour {
    let hand = synthetic::hand(&HandParams::default());
    match resample(&hand, &ContourParams::default().with_samples(n)) {
        Ok(c) => c.points,
        Err(e) => panic!("resampling the hand at {n} points: {e}"),
    }
}

/// A fixed-seed splitmix64 stream of uniform numbers in [0, 1).
fn uniform_stream(seed: u64, len: usize) -> Vec<f64> {
    let mut rng = SplitMix64::new(seed);
    (0..len).map(|_| rng.next_f64()).collect()
}

fn bench_contour(c: &mut Criterion) {
    let mut group = c.benchmark_group("contour");
    let params = ContourParams::for_mask();
    for size in MASK_SIZES {
        let m = synthetic::hand_mask(size).unwrap();
        group.throughput(Throughput::Elements((size * size) as u64));
        group.bench_with_input(BenchmarkId::from_parameter(size), &m, |b, m| {
            b.iter(|| {
                let component = largest_component(black_box(m)).unwrap();
                let outline = trace_boundary(&component.mask).unwrap();
                resample(&outline, &params).unwrap()
            })
        });
    }
    group.finish();
}

fn bench_medial_axis(c: &mut Criterion) {
    let params = MedialParams::default();
    let mut group = c.benchmark_group("medial_axis");
    for n in CONTOUR_SIZES {
        let pts = dense_hand(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &pts, |b, pts| {
            b.iter(|| medial_axis(black_box(pts), &params).unwrap())
        });
    }
    group.finish();

    let mut group = c.benchmark_group("raw_medial_axis");
    for n in CONTOUR_SIZES {
        let pts = dense_hand(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &pts, |b, pts| {
            b.iter(|| raw_medial_axis(black_box(pts)).unwrap())
        });
    }
    group.finish();
}

fn bench_lfs_and_sampling(c: &mut Criterion) {
    let params = MedialParams::default();
    let inputs: Vec<_> = CONTOUR_SIZES
        .iter()
        .map(|&n| {
            let pts = dense_hand(n);
            let skeleton = medial_axis(&pts, &params).unwrap();
            let lfs = local_feature_size(&pts, &skeleton).unwrap();
            (n, pts, skeleton, lfs)
        })
        .collect();

    let mut group = c.benchmark_group("lfs");
    for (n, pts, skeleton, _) in &inputs {
        group.throughput(Throughput::Elements(*n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), n, |b, _| {
            b.iter(|| local_feature_size(black_box(pts), black_box(skeleton)).unwrap())
        });
    }
    group.finish();

    let mut group = c.benchmark_group("sampling");
    for (n, pts, _, lfs) in &inputs {
        group.throughput(Throughput::Elements(*n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), n, |b, _| {
            b.iter(|| gamma_sample(black_box(pts), black_box(lfs), 1.0 / 3.0).unwrap())
        });
    }
    group.finish();
}

fn bench_shape_context(c: &mut Criterion) {
    let params = ShapeContextParams::default();
    let mut group = c.benchmark_group("shape_context");
    for n in MATRIX_SIZES {
        let pts = dense_hand(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &pts, |b, pts| {
            b.iter(|| shape_contexts(black_box(pts), pts, None, &params).unwrap())
        });
    }
    group.finish();
}

fn bench_lapjv(c: &mut Criterion) {
    let mut group = c.benchmark_group("lapjv");
    for n in MATRIX_SIZES {
        let cost = uniform_stream(n as u64, n * n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &cost, |b, cost| {
            b.iter(|| lapjv(black_box(cost), n, n).unwrap())
        });
    }
    group.finish();
}

fn bench_shape(c: &mut Criterion) {
    let params = ShapeParams::default();
    let mut group = c.benchmark_group("shape");
    for size in MASK_SIZES {
        let m = synthetic::hand_mask(size).unwrap();
        group.throughput(Throughput::Elements((size * size) as u64));
        group.bench_with_input(BenchmarkId::from_parameter(size), &m, |b, m| {
            b.iter(|| Shape::from_mask(black_box(m), &params).unwrap())
        });
    }
    group.finish();
}

/// The matching input of a hand outline: a default [`Shape`], γ-samples at γ = 1/3.
fn match_input(outline: &[Point]) -> MatchInput {
    let shape = Shape::from_points(outline, &ShapeParams::default()).unwrap();
    let samples = shape.gamma_samples(1.0 / 3.0).unwrap();
    shape
        .match_input(samples, &ShapeContextParams::default())
        .unwrap()
}

fn bench_match(c: &mut Criterion) {
    let hands = synthetic::hand_family(2, 0);
    let a = match_input(&hands[0]);
    let b = match_input(&hands[1]);
    let params = MatchParams::default();
    let mut group = c.benchmark_group("match");
    // The parameter is the sample count of the first shape.
    group.bench_with_input(
        BenchmarkId::from_parameter(a.samples.len()),
        &(a, b),
        |bench, (a, b)| bench.iter(|| match_inputs(black_box(a), black_box(b), &params).unwrap()),
    );
    group.finish();

    // The whole-contour fallback (no anchor: dummy cost 0 leaves every ending unmatched), short
    // side n against a long side 4n: the cyclic programme over every start.
    let mut group = c.benchmark_group("match_fallback");
    let fallback = MatchParams::default().with_dummy_cost(0.0);
    for n in [50, 100, 200] {
        let sa = Shape::from_points(&hands[0], &ShapeParams::default()).unwrap();
        let sb = Shape::from_points(&hands[1], &ShapeParams::default()).unwrap();
        let sc = ShapeContextParams::default();
        let a = sa.match_input(sa.even_samples(n).unwrap(), &sc).unwrap();
        let b = sb
            .match_input(sb.even_samples(4 * n).unwrap(), &sc)
            .unwrap();
        group.bench_with_input(BenchmarkId::from_parameter(n), &(a, b), |bench, (a, b)| {
            bench.iter(|| match_inputs(black_box(a), black_box(b), &fallback).unwrap())
        });
    }
    group.finish();
}

criterion_group! {
    name = pipeline;
    config = Criterion::default()
        .sample_size(20)
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500));
    targets = bench_contour,
        bench_medial_axis,
        bench_lfs_and_sampling,
        bench_shape,
        bench_shape_context,
        bench_lapjv,
        bench_match
}
criterion_main!(pipeline);
