//! Runners, block sizes and the sampled reference choice.

use super::reference::seeded_sample;
use super::*;
use crate::error::{Error, Result};
use crate::shape::Shape;
use crate::shape::ShapeParams;
use crate::synthetic;

fn mixed(n: usize) -> Vec<Shape> {
    synthetic::hand_family(n, 4)
        .iter()
        .chain(synthetic::kidney_family(n, 4).iter())
        .map(|p| Shape::from_points(p, &ShapeParams::default()).unwrap())
        .collect()
}

fn sampled(candidates: usize, rounds: usize, seed: u64) -> GroupwiseParams {
    GroupwiseParams::default().with_reference(Reference::Sampled {
        candidates,
        rounds,
        seed,
    })
}

fn criterion(lm: &Landmarks, s: usize) -> Vec<(usize, f64)> {
    lm.cost_rows
        .iter()
        .enumerate()
        .map(|(c, &r)| {
            let v = (0..s)
                .filter(|&j| j != r)
                .map(|j| lm.costs[c * s + j] / lm.pair_counts[c * s + j].max(1) as f64)
                .sum();
            (r, v)
        })
        .collect()
}

/// Rebuilds every shape of the block from its contour (as a remote worker does after
/// unpickling) and computes the blocks in reverse order.
struct Remote;

fn rebuilt(shapes: &[Shape]) -> Vec<Shape> {
    shapes
        .iter()
        .map(|s| {
            Shape::from_contour(
                s.contour().to_vec(),
                s.perimeter(),
                s.area(),
                s.medial_params(),
                Vec::new(),
                0,
            )
            .unwrap()
        })
        .collect()
}

impl Runner for Remote {
    fn costs(&self, job: &Job<'_>, blocks: &[CostBlock]) -> Result<Vec<Vec<PairCost>>> {
        let copies = rebuilt(job.shapes);
        let mut out: Vec<Vec<PairCost>> = blocks
            .iter()
            .rev()
            .map(|b| {
                let rows: Vec<(usize, &Shape)> = b.rows.iter().map(|&i| (i, &copies[i])).collect();
                let cols: Vec<(usize, &Shape)> = b.cols.iter().map(|&i| (i, &copies[i])).collect();
                cost_block(&rows, &cols, job.params, None).unwrap()
            })
            .collect();
        out.reverse();
        Ok(out)
    }
    fn transfers(&self, job: &Job<'_>, blocks: &[TransferBlock]) -> Result<Vec<Vec<Transferred>>> {
        let copies = rebuilt(job.shapes);
        Ok(blocks
            .iter()
            .map(|b| {
                let t: Vec<(usize, &Shape)> = b.targets.iter().map(|&i| (i, &copies[i])).collect();
                transfer_block((b.reference, &copies[b.reference]), &t, job.params, None).unwrap()
            })
            .collect())
    }
}

#[test]
fn rebuilt_shapes_are_identical() {
    let shapes = mixed(2);
    for (a, b) in shapes.iter().zip(rebuilt(&shapes)) {
        assert_eq!(a.lfs(), b.lfs());
        assert_eq!(a.medial_axis().vertices, b.medial_axis().vertices);
        assert_eq!(
            a.gamma_samples(1.0 / 3.0).unwrap(),
            b.gamma_samples(1.0 / 3.0).unwrap()
        );
    }
}

#[test]
fn runner_and_block_size_do_not_change_the_result() {
    let shapes = mixed(4);
    let base = landmark(&shapes, &GroupwiseParams::default(), None).unwrap();
    for bs in [1, 5, 64] {
        let p = GroupwiseParams::default().with_block_size(bs);
        let lm = landmark_with(&shapes, &p, None, &Remote).unwrap();
        assert_eq!(lm.points, base.points, "block size {bs}");
        assert_eq!(lm.costs, base.costs);
        assert_eq!(lm.reference, base.reference);
    }
    let sp = sampled(3, 3, 1);
    let a = landmark(&shapes, &sp, None).unwrap();
    let b = landmark_with(&shapes, &sp.clone().with_block_size(4), None, &Remote).unwrap();
    assert_eq!(a.points, b.points);
    assert_eq!(a.cost_rows, b.cost_rows);
    assert_eq!(a.costs, b.costs);
}

#[test]
fn sampled_rows_are_exact_rows_and_pick_their_best() {
    let shapes = mixed(4);
    let s = shapes.len();
    let exact = landmark(
        &shapes,
        &GroupwiseParams::default().with_reference(Reference::Exact),
        None,
    )
    .unwrap();
    assert_eq!(exact.cost_rows, (0..s).collect::<Vec<_>>());
    for seed in 0..4 {
        let lm = landmark(&shapes, &sampled(2, 3, seed), None).unwrap();
        assert!(lm.cost_rows.len() >= 2 && lm.cost_rows.len() <= 6);
        assert!(lm.cost_rows.windows(2).all(|w| w[0] < w[1]));
        for (c, &r) in lm.cost_rows.iter().enumerate() {
            assert_eq!(
                lm.costs[c * s..(c + 1) * s],
                exact.costs[r * s..(r + 1) * s]
            );
        }
        let crit = criterion(&lm, s);
        let best = crit
            .iter()
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
            .unwrap();
        assert_eq!(best.0, lm.reference);
    }
    let all = landmark(&shapes, &sampled(s, 1, 9), None).unwrap();
    assert_eq!(all.reference, exact.reference);
    assert_eq!(all.points, exact.points);
}

#[test]
fn seeded_sample_is_distinct_sorted_and_seeded() {
    let a = seeded_sample(100, 10, 3);
    assert_eq!(a.len(), 10);
    assert!(a.windows(2).all(|w| w[0] < w[1]));
    assert!(a.iter().all(|&i| i < 100));
    assert_eq!(a, seeded_sample(100, 10, 3));
    assert_ne!(a, seeded_sample(100, 10, 4));
    assert_eq!(seeded_sample(5, 10, 0), vec![0, 1, 2, 3, 4]);
    // Roughly uniform: every index is drawn about equally often over many seeds.
    let mut hits = [0usize; 20];
    for seed in 0..2000 {
        for i in seeded_sample(20, 5, seed) {
            hits[i] += 1;
        }
    }
    assert!(hits.iter().all(|&h| (350..650).contains(&h)), "{hits:?}");
}

#[test]
fn auto_switches_above_the_limit() {
    assert_eq!(Reference::Auto.resolve(AUTO_EXACT_LIMIT), Reference::Exact);
    assert_eq!(
        Reference::Auto.resolve(AUTO_EXACT_LIMIT + 1),
        Reference::SAMPLED
    );
    assert_eq!(Reference::Exact.resolve(10_000), Reference::Exact);
}

#[test]
fn bad_parameters_are_named() {
    let shapes = mixed(2);
    for (p, name) in [
        (sampled(0, 1, 0), "candidates"),
        (sampled(1, 0, 0), "rounds"),
        (GroupwiseParams::default().with_block_size(0), "block_size"),
        (GroupwiseParams::default().with_density(0), "density"),
        (
            GroupwiseParams::default().with_density(crate::MAX_DENSITY + 1),
            "density",
        ),
        // `density * samples` used to overflow (a panic in debug, a wrapped count in release).
        (
            GroupwiseParams::default().with_density(usize::MAX / 3),
            "density",
        ),
    ] {
        let e = landmark(&shapes, &p, None).unwrap_err();
        assert!(
            matches!(e, Error::InvalidParameter { name: n, .. } if n == name),
            "{e}"
        );
    }
}

#[test]
fn progress_counts_matches_and_transfers() {
    let shapes = mixed(2);
    let s = shapes.len();
    let p = Progress::new();
    let lm = landmark(&shapes, &sampled(2, 2, 0), Some(&p)).unwrap();
    let planned = lm.cost_rows.len() * (s - 1) + (s - 1);
    assert_eq!(p.get(), (planned, planned));
}

#[test]
fn huge_density_in_a_pairwise_match_is_refused() {
    // 2802037074487526828 times the 40-odd γ-samples wrapped to a handful in release: the match
    // silently offered 40 candidates instead of 158.
    let shapes = mixed(1);
    let p = crate::MatchParams::default();
    for density in [2802037074487526828, crate::MAX_DENSITY + 1, usize::MAX] {
        let e =
            crate::match_shapes(&shapes[0], &shapes[1], 1.0 / 3.0, None, density, &p).unwrap_err();
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    name: "density",
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("at most 4194304"), "{e}");
    }
    // The largest density is accepted: the candidates are capped at the dense contour.
    let (_, ib, _) = crate::match_shapes(
        &shapes[0],
        &shapes[1],
        1.0 / 3.0,
        None,
        crate::MAX_DENSITY,
        &p,
    )
    .unwrap();
    assert_eq!(ib.samples.len(), shapes[1].contour().len());
}
