//! Prints the time of each pipeline stage on the synthetic hand at a few contour sizes.
use std::time::Instant;

use medialmark::synthetic::{hand, HandParams};
use medialmark::{gamma_sample, local_feature_size, medial_axis, MedialParams};
use medialmark::{resample, ContourParams};

fn main() -> medialmark::Result<()> {
    let outline = hand(&HandParams::default());
    for n in std::env::args()
        .skip(1)
        .filter_map(|a| a.parse::<usize>().ok())
        .chain(std::iter::once(0))
        .take_while(|&n| n > 0)
    {
        let t = Instant::now();
        let c = resample(&outline, &ContourParams::default().with_samples(n))?;
        let t_res = t.elapsed();
        let t = Instant::now();
        let sk = medial_axis(&c.points, &MedialParams::default())?;
        let t_med = t.elapsed();
        let t = Instant::now();
        let l = local_feature_size(&c.points, &sk)?;
        let t_lfs = t.elapsed();
        let t = Instant::now();
        let g = gamma_sample(&c.points, &l, 1.0 / 3.0)?;
        let t_g = t.elapsed();
        println!(
            "n={n:6} resample {:8.3} ms  medial {:8.3} ms  lfs {:8.3} ms  gamma {:8.3} ms ({} samples)",
            t_res.as_secs_f64() * 1e3,
            t_med.as_secs_f64() * 1e3,
            t_lfs.as_secs_f64() * 1e3,
            t_g.as_secs_f64() * 1e3,
            g.len()
        );
    }
    Ok(())
}
