//! Quick start: landmark a synthetic hand, then match two hands.
//!
//! Run with `cargo run --example quickstart`.
use medialmark::synthetic::{hand, hand_family, HandParams};
use medialmark::{match_shapes, MatchParams, DEFAULT_DENSITY, DEFAULT_GAMMA};
use medialmark::{Shape, ShapeParams};

fn main() -> medialmark::Result<()> {
    // A Shape holds the dense contour (1024 points by default), the pruned medial axis and the
    // local feature size (LFS). It can also be built from a mask or an image file.
    let params = ShapeParams::default();
    let shape = Shape::from_points(&hand(&HandParams::default()), &params)?;
    let contour = shape.contour();
    println!("contour points: {}", contour.len());

    // Endings of the interior medial axis (finger tips, the wrist) and the two contour points
    // where each ending's maximal disc touches the boundary.
    let axis = shape.medial_axis();
    println!("endings: {}", axis.endings.len());
    for (&v, &[t0, t1]) in axis.endings.iter().zip(&axis.tangents) {
        let [x, y] = axis.vertices[v];
        let ([x0, y0], [x1, y1]) = (contour[t0], contour[t1]);
        println!("  ({x:6.1}, {y:6.1})  tangent points ({x0:6.1}, {y0:6.1}) ({x1:6.1}, {y1:6.1})");
    }

    // γ-sampling: dense where the shape is thin or curved, sparse elsewhere.
    let samples = shape.gamma_samples(DEFAULT_GAMMA)?;
    println!("gamma-samples at gamma = 1/3: {}", samples.len());
    let mut lfs = shape.lfs().to_vec();
    lfs.sort_by(f64::total_cmp);
    println!("LFS min {:.2}, median {:.2}", lfs[0], lfs[lfs.len() / 2]);

    // Correspondence between two hands (medialmark's medial method): the first offers its
    // γ-samples, the second `DEFAULT_DENSITY` times as many evenly spaced candidates.
    let hands = hand_family(2, 0)
        .iter()
        .map(|outline| Shape::from_points(outline, &params))
        .collect::<medialmark::Result<Vec<_>>>()?;
    let (a, b, m) = match_shapes(
        &hands[0],
        &hands[1],
        DEFAULT_GAMMA,
        None,
        DEFAULT_DENSITY,
        &MatchParams::default(),
    )?;
    println!(
        "matched {} samples to {} candidates: {} pairs, cost {:.3}",
        a.samples.len(),
        b.samples.len(),
        m.pairs.len(),
        m.cost
    );
    Ok(())
}
