//! Integration tests of the input stages: mask files → largest component → traced boundary →
//! resampled contour, on the shared MPEG-7 and Kimia-99 sets, plus the measurement behind
//! `DEFAULT_MASK_SMOOTHING` and a timing of the whole input stage.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::time::Instant;

use medialmark::geometry::{dist, point_segment_dist, signed_area, Point};
use medialmark::Error;
use medialmark::SplitMix64;
use medialmark::{binarize, largest_component, read_mask, Mask, MaskParams, Pixels};
use medialmark::{
    resample, trace_boundary, validate_polygon, ContourParams, DEFAULT_MASK_SMOOTHING,
};

fn data_root() -> PathBuf {
    match std::env::var_os("MEDIALMARK_DATA") {
        Some(p) => PathBuf::from(p),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data"),
    }
}

/// Sorted files of `set/raw` with extension `ext`, or `None` (and a message) if absent.
fn files(set: &str, ext: &str) -> Option<Vec<PathBuf>> {
    let dir = data_root().join(set).join("raw");
    let Ok(rd) = std::fs::read_dir(&dir) else {
        eprintln!(
            "skipping: {} not found (set MEDIALMARK_DATA)",
            dir.display()
        );
        return None;
    };
    let mut v: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    v.sort();
    Some(v)
}

struct Outcome {
    dropped: usize,
    points: Vec<Point>,
}

fn pipeline(path: &Path, params: &ContourParams) -> Result<Outcome, Error> {
    let m = read_mask(path, &MaskParams::default())?;
    let c = largest_component(&m)?;
    let b = trace_boundary(&c.mask)?;
    let r = resample(&b, params)?;
    Ok(Outcome {
        dropped: c.dropped.len(),
        points: r.points.into_points(),
    })
}

fn run_set(paths: &[PathBuf]) {
    let params = ContourParams::for_mask();
    let mut with_specks = 0;
    for p in paths {
        match pipeline(p, &params) {
            Ok(o) => {
                assert_eq!(o.points.len(), params.samples);
                assert!(signed_area(&o.points) > 0.0);
                with_specks += usize::from(o.dropped > 0);
            }
            Err(e) => panic!("{}: {e}", p.display()),
        }
    }
    eprintln!(
        "{} shapes ok, {with_specks} had dropped components",
        paths.len()
    );
}

#[test]
fn kimia_all() {
    let Some(f) = files("kimia99_rotnorm", "png") else {
        return;
    };
    assert_eq!(f.len(), 99);
    run_set(&f);
    // 1-bit PNG: the object is the 1 (white) pixels.
    let m = read_mask(&f[0], &MaskParams::default()).unwrap();
    assert_eq!((m.width(), m.height()), (128, 128));
    assert!(
        m.count() > 500 && m.count() < 128 * 128 / 2,
        "{}",
        m.count()
    );
}

#[test]
fn mpeg7_subset() {
    let Some(f) = files("mpeg7_ce1_partb", "gif") else {
        return;
    };
    assert_eq!(f.len(), 1400);
    // one shape of every class (the -1 instance), fast enough for debug builds
    let subset: Vec<PathBuf> = f
        .iter()
        .filter(|p| {
            let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned());
            stem.and_then(|s| s.rsplit('-').next().map(|n| n.parse::<u32>() == Ok(1))) == Some(true)
        })
        .cloned()
        .collect();
    assert_eq!(subset.len(), 70);
    run_set(&subset);
    let m = read_mask(&f[0], &MaskParams::default()).unwrap();
    // object (255) is a minority of the frame, background 0
    assert!(m.count() < m.width() * m.height() / 2);
}

/// All 1400 MPEG-7 shapes with a per-stage timing: about 6.5 s in release on a loaded 2-core box
/// (read 2.1 s, largest_component 3.1 s, trace 0.05 s, resample 1.1 s); far slower in debug,
/// hence ignored (`mpeg7_subset`, one shape per class, is the fast stand-in).
#[test]
#[ignore]
fn mpeg7_all() {
    let Some(f) = files("mpeg7_ce1_partb", "gif") else {
        return;
    };
    let params = ContourParams::for_mask();
    let mut t = [0.0f64; 4];
    let mut dropped = 0;
    for p in &f {
        let t0 = Instant::now();
        let m = read_mask(p, &MaskParams::default()).unwrap();
        let t1 = Instant::now();
        let c = largest_component(&m).unwrap();
        let t2 = Instant::now();
        let b = trace_boundary(&c.mask).unwrap();
        let t3 = Instant::now();
        let r = resample(&b, &params).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let t4 = Instant::now();
        assert!(signed_area(&r.points) > 0.0);
        dropped += usize::from(!c.dropped.is_empty());
        for (k, (a, b)) in [(t0, t1), (t1, t2), (t2, t3), (t3, t4)].iter().enumerate() {
            t[k] += (*b - *a).as_secs_f64();
        }
    }
    eprintln!(
        "mpeg7_all: {} shapes ok ({dropped} with dropped components); read {:.2} s, \
         largest_component {:.2} s, trace {:.2} s, resample {:.2} s",
        f.len(),
        t[0],
        t[1],
        t[2],
        t[3]
    );
}

#[test]
fn read_errors() {
    let dir = std::env::temp_dir().join(format!("medialmark-contour-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing.png");
    match read_mask(&missing, &MaskParams::default()) {
        Err(Error::Io { path, .. }) => assert_eq!(path, missing),
        other => panic!("{other:?}"),
    }
    let text = dir.join("not_an_image.png");
    std::fs::write(&text, b"hello, this is not a png").unwrap();
    let err = read_mask(&text, &MaskParams::default()).unwrap_err();
    assert!(matches!(err, Error::Image { .. }), "{err:?}");
    // The message starts with the file, as every error naming one does.
    let message = err.to_string();
    assert!(
        message.starts_with(&format!("{}: not a readable image: ", text.display())),
        "{message}"
    );
    // An empty file says so, not what a decoder makes of no bytes.
    let empty = dir.join("empty.png");
    std::fs::write(&empty, b"").unwrap();
    let err = read_mask(&empty, &MaskParams::default()).unwrap_err();
    assert!(matches!(err, Error::Image { .. }), "{err:?}");
    assert!(
        err.to_string().ends_with("the file is empty (0 bytes)"),
        "{err}"
    );
    // a truncated real file
    if let Some(f) = files("kimia99_rotnorm", "png") {
        let bytes = std::fs::read(&f[0]).unwrap();
        let cut = dir.join("cut.png");
        std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
        assert!(matches!(
            read_mask(&cut, &MaskParams::default()),
            Err(Error::Image { .. })
        ));
    }
    // a PGM written here: grey-scale, Otsu
    let pgm = dir.join("g.pgm");
    let mut b = b"P5 4 2 255\n".to_vec();
    b.extend_from_slice(&[10, 20, 200, 210, 15, 220, 5, 230]);
    std::fs::write(&pgm, &b).unwrap();
    let m = read_mask(&pgm, &MaskParams::default()).unwrap();
    assert_eq!(
        m.data(),
        &[false, false, true, true, false, true, false, true]
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn public_api_round_trip() {
    // a u8 0/255 disc, through every stage
    let (w, h) = (64usize, 48usize);
    let px: Vec<u8> = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f64, (i / w) as f64);
            if (x - 30.0).powi(2) + (y - 22.0).powi(2) <= 15.0f64.powi(2) {
                255
            } else {
                0
            }
        })
        .collect();
    let m = binarize(Pixels::U8(&px), w, h, &MaskParams::default()).unwrap();
    let c = largest_component(&m).unwrap();
    assert!(c.dropped.is_empty() && c.holes_filled == 0);
    let b = trace_boundary(&c.mask).unwrap();
    assert!(validate_polygon(&b).is_ok());
    let r = resample(&b, &ContourParams::for_mask().with_samples(200)).unwrap();
    assert_eq!(r.points.len(), 200);
    let a = std::f64::consts::PI * 225.0;
    assert!((r.area - a).abs() / a < 0.01);
}

// ---------------------------------------------------------------------------------------------
// Measurements (ignored; run with --release -- --ignored --nocapture)

/// Ellipse with semi-axes a (x) and b (y) rasterised by pixel-centre inclusion.
fn ellipse_mask(a: f64, b: f64, c: Point) -> Mask {
    let w = (c[0] + a + 4.0).ceil() as usize;
    let h = (c[1] + b + 4.0).ceil() as usize;
    let data = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f64 - c[0], (i / w) as f64 - c[1]);
            (x / a).powi(2) + (y / b).powi(2) <= 1.0
        })
        .collect();
    Mask::new(w, h, data).unwrap()
}

/// (max deviation, rms deviation, rms curvature error in 1/px) of a contour against the ellipse.
fn ellipse_errors(pts: &[Point], a: f64, b: f64, c: Point) -> (f64, f64, f64) {
    let n = pts.len();
    let (mut dmax, mut d2, mut k2) = (0.0f64, 0.0, 0.0);
    for i in 0..n {
        let p = [pts[i][0] - c[0], pts[i][1] - c[1]];
        // distance to the ellipse: first-order (algebraic / gradient)
        let f = (p[0] / a).powi(2) + (p[1] / b).powi(2) - 1.0;
        let g = (2.0 * p[0] / (a * a)).hypot(2.0 * p[1] / (b * b));
        let d = (f / g).abs();
        dmax = dmax.max(d);
        d2 += d * d;
        let (q, r) = (pts[(i + n - 1) % n], pts[(i + 1) % n]);
        let e1 = [pts[i][0] - q[0], pts[i][1] - q[1]];
        let e2 = [r[0] - pts[i][0], r[1] - pts[i][1]];
        let turn = (e1[0] * e2[1] - e1[1] * e2[0]).atan2(e1[0] * e2[0] + e1[1] * e2[1]);
        let k = turn / (0.5 * (dist(q, pts[i]) + dist(pts[i], r)));
        let t = (p[1] / b).atan2(p[0] / a);
        let kt = a * b / (a * a * t.sin().powi(2) + b * b * t.cos().powi(2)).powf(1.5);
        k2 += (k - kt).powi(2);
    }
    (dmax, (d2 / n as f64).sqrt(), (k2 / n as f64).sqrt())
}

const SIGMAS: [f64; 9] = [0.0, 0.5, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0];

#[test]
#[ignore]
fn measure_mask_smoothing() {
    println!("synthetic discs and 2:1 ellipses, R = 20, 50, 100, 200 px, 4 sub-pixel centres each");
    println!("sigma | max dev px (worst) | rms dev px (worst) | rms curvature err 1/px (worst) | same, R=20 disc, x R");
    let mut rng = SplitMix64::new(7);
    let mut shapes = Vec::new();
    for &r in &[20.0, 50.0, 100.0, 200.0] {
        for k in 0..8 {
            let (a, b) = if k % 2 == 0 { (r, r) } else { (r, r / 2.0) };
            let c = [a + 3.0 + rng.next_f64(), b + 3.0 + rng.next_f64()];
            shapes.push((a, b, c, trace_boundary(&ellipse_mask(a, b, c)).unwrap()));
        }
    }
    for &s in &SIGMAS {
        let (mut m1, mut m2, mut m3, mut m4) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for (a, b, c, raw) in &shapes {
            let per = medialmark::geometry::perimeter(raw);
            let p = ContourParams::default()
                .with_smoothing(s)
                .with_samples(per.ceil() as usize);
            let r = resample(raw, &p).unwrap();
            let (d, rms, k) = ellipse_errors(&r.points, *a, *b, *c);
            m1 = m1.max(d);
            m2 = m2.max(rms);
            m3 = m3.max(k);
            if *a == 20.0 && *b == 20.0 {
                m4 = m4.max(k * 20.0);
            }
        }
        println!("{s:5.2} | {m1:18.3} | {m2:18.3} | {m3:30.4} | {m4:.2}");
    }

    // Real shapes: how far does smoothing move the contour from the raw traced one?
    let mut real: Vec<Vec<Point>> = Vec::new();
    if let Some(f) = files("kimia99_rotnorm", "png") {
        for p in &f {
            let m = read_mask(p, &MaskParams::default()).unwrap();
            real.push(trace_boundary(&largest_component(&m).unwrap().mask).unwrap());
        }
    }
    if let Some(f) = files("mpeg7_ce1_partb", "gif") {
        for p in f.iter().step_by(7) {
            let m = read_mask(p, &MaskParams::default()).unwrap();
            real.push(trace_boundary(&largest_component(&m).unwrap().mask).unwrap());
        }
    }
    println!(
        "{} real shapes (Kimia-99 all, MPEG-7 every 7th): largest distance smoothed -> raw contour",
        real.len()
    );
    println!("sigma | median over shapes | 90th pct | max");
    for &s in &SIGMAS[1..] {
        let mut per_shape: Vec<f64> = real
            .iter()
            .map(|raw| {
                let per = medialmark::geometry::perimeter(raw);
                let p = ContourParams::default()
                    .with_smoothing(s)
                    .with_samples(per.ceil() as usize);
                let r = resample(raw, &p).unwrap();
                max_dist_to_polyline(&r.points, raw)
            })
            .collect();
        per_shape.sort_by(f64::total_cmp);
        let q = |f: f64| per_shape[((per_shape.len() - 1) as f64 * f) as usize];
        println!("{s:5.2} | {:18.3} | {:8.3} | {:.3}", q(0.5), q(0.9), q(1.0));
    }
    println!("DEFAULT_MASK_SMOOTHING = {DEFAULT_MASK_SMOOTHING}");
}

/// max over `pts` of the distance to the closed polyline `poly` (bucketed by 4 px cells).
fn max_dist_to_polyline(pts: &[Point], poly: &[Point]) -> f64 {
    const CELL: f64 = 4.0;
    let key = |p: Point| ((p[0] / CELL).floor() as i64, (p[1] / CELL).floor() as i64);
    let mut grid: std::collections::BTreeMap<(i64, i64), Vec<usize>> = Default::default();
    for (i, &p) in poly.iter().enumerate() {
        grid.entry(key(p)).or_default().push(i);
    }
    let n = poly.len();
    let mut worst = 0.0f64;
    for &p in pts {
        let (kx, ky) = key(p);
        let mut best = f64::INFINITY;
        for rad in 1..=8i64 {
            for dx in -rad..=rad {
                for dy in -rad..=rad {
                    if let Some(v) = grid.get(&(kx + dx, ky + dy)) {
                        for &i in v {
                            best = best.min(point_segment_dist(p, poly[i], poly[(i + 1) % n]));
                            best = best.min(point_segment_dist(p, poly[(i + n - 1) % n], poly[i]));
                        }
                    }
                }
            }
            if best <= (rad - 1) as f64 * CELL {
                break;
            }
        }
        worst = worst.max(best);
    }
    worst
}

/// Timing of binarize + largest_component + trace_boundary + resample on a 512x512 u8 mask.
#[test]
#[ignore]
fn time_input_stage_512() {
    let n = 512usize;
    // a blob with a wavy boundary, 0/255
    let px: Vec<u8> = (0..n * n)
        .map(|i| {
            let (x, y) = ((i % n) as f64 - 256.0, (i / n) as f64 - 256.0);
            let t = y.atan2(x);
            let r = 180.0 + 40.0 * (5.0 * t).sin() + 15.0 * (13.0 * t).cos();
            if x.hypot(y) <= r {
                255
            } else {
                0
            }
        })
        .collect();
    let reps = 20;
    let mut times = [0.0f64; 4];
    let mut npts = 0;
    for _ in 0..reps {
        let t0 = Instant::now();
        let m = binarize(Pixels::U8(&px), n, n, &MaskParams::default()).unwrap();
        let t1 = Instant::now();
        let c = largest_component(&m).unwrap();
        let t2 = Instant::now();
        let b = trace_boundary(&c.mask).unwrap();
        let t3 = Instant::now();
        let r = resample(&b, &ContourParams::for_mask()).unwrap();
        let t4 = Instant::now();
        npts = b.len();
        assert_eq!(r.points.len(), 1024);
        for (k, (a, b)) in [(t0, t1), (t1, t2), (t2, t3), (t3, t4)].iter().enumerate() {
            times[k] += (*b - *a).as_secs_f64() * 1e3 / reps as f64;
        }
    }
    println!(
        "512x512 (traced {npts} points): binarize {:.2} ms, largest_component {:.2} ms, \
         trace {:.2} ms, resample(1024, sigma {DEFAULT_MASK_SMOOTHING}) {:.2} ms, total {:.2} ms",
        times[0],
        times[1],
        times[2],
        times[3],
        times.iter().sum::<f64>()
    );
}
