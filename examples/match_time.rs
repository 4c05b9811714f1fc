//! Times a default match of synthetic hands and prints a fingerprint of the results, so that a
//! change meant to keep them bit for bit can be checked (`cargo run --release --example
//! match_time [REPS]`; `valgrind --tool=callgrind` on it counts instructions per function).
use std::time::Instant;

use medialmark::synthetic::hand_family;
use medialmark::{match_shapes, MatchParams};
use medialmark::{Shape, ShapeParams};

fn main() -> medialmark::Result<()> {
    let shapes: Vec<Shape> = hand_family(4, 1)
        .iter()
        .map(|h| Shape::from_points(h, &ShapeParams::default()))
        .collect::<medialmark::Result<_>>()?;
    let params = MatchParams::default();
    let mut fp = 0.0;
    for (i, j) in [(0, 1), (1, 2), (2, 3), (3, 0)] {
        let (_, _, m) = match_shapes(&shapes[i], &shapes[j], 1.0 / 3.0, None, 4, &params)?;
        fp += m.positions_b.iter().sum::<f64>() + m.cost;
    }
    let reps: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20);
    let t = Instant::now();
    for _ in 0..reps {
        for (i, j) in [(0, 1), (1, 2), (2, 3), (3, 0)] {
            std::hint::black_box(match_shapes(
                &shapes[i],
                &shapes[j],
                1.0 / 3.0,
                None,
                4,
                &params,
            )?);
        }
    }
    println!(
        "{:.3} ms per match, fingerprint {fp:.9}",
        t.elapsed().as_secs_f64() * 1e3 / (4 * reps) as f64
    );
    Ok(())
}
