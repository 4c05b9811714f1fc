//! Fuzz harness (proptest based: this machine has only a stable toolchain, so no cargo-fuzz).
//!
//! Every target feeds random or corrupted input to a public entry point and only asks that it
//! returns (`Ok` or `Err`) without panicking. A panic fails the test and proptest prints the
//! (shrunk) input.
//!
//! Bounded by a case count per target (default 64 in debug); run longer with
//! `MEDIALMARK_FUZZ_CASES=100000 cargo test --release --test fuzz`. Nothing is persisted; the
//! mask targets write their bytes to uniquely named files in `std::env::temp_dir()` and delete
//! them.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::f64::consts::TAU;
use std::io::Cursor;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use medialmark::geometry::Point;
use medialmark::lapjv;
use medialmark::Contour;
use medialmark::MedialParams;
use medialmark::ShapeContextParams;
use medialmark::{binarize, read_mask, MaskParams, Pixels};
use medialmark::{match_inputs, MatchInput, MatchParams, Method};
use medialmark::{Error, Shape, ShapeParams};
use proptest::prelude::*;
use proptest::test_runner::Config as ProptestConfig;

/// `MEDIALMARK_FUZZ_CASES`, else `default`; the cases drawn from a fixed seed (see [`common::proptest_seed`]).
fn config(default: u32) -> ProptestConfig {
    let cases = std::env::var("MEDIALMARK_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default);
    ProptestConfig {
        cases,
        failure_persistence: None,
        // Shrinking a slow case can take long; keep it bounded.
        max_shrink_iters: 512,
        rng_seed: common::proptest_seed(),
        ..ProptestConfig::default()
    }
}

// ---------------------------------------------------------------------------------------------
// (a) Mask files
// ---------------------------------------------------------------------------------------------

/// A temp file that is removed on drop.
struct TempFile(PathBuf);

impl TempFile {
    fn new(bytes: &[u8], ext: &str) -> TempFile {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let k = COUNTER.fetch_add(1, Ordering::Relaxed);
        let name = format!("medialmark-fuzz-{}-{k}.{ext}", std::process::id());
        let path = std::env::temp_dir().join(name);
        std::fs::write(&path, bytes).unwrap();
        TempFile(path)
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

const EXTENSIONS: [&str; 9] = ["png", "gif", "bmp", "tif", "pgm", "jpg", "txt", "", "PNG"];

/// A small valid image of a disc (or an ellipse off-centre), encoded in `format` with one of
/// several colour types.
fn encoded_image(format: u8, colour: u8, w: u32, h: u32) -> (Vec<u8>, &'static str) {
    use image::{DynamicImage, ImageFormat, Luma, LumaA, Rgb, Rgba};
    let inside = |x: u32, y: u32| {
        let dx = (x as f64 - 0.45 * w as f64) / (0.35 * w as f64);
        let dy = (y as f64 - 0.5 * h as f64) / (0.3 * h as f64);
        dx * dx + dy * dy < 1.0
    };
    let v = |x, y| if inside(x, y) { 255u8 } else { 0u8 };
    let img = match colour % 5 {
        0 => DynamicImage::ImageLuma8(image::ImageBuffer::from_fn(w, h, |x, y| Luma([v(x, y)]))),
        1 => DynamicImage::ImageRgb8(image::ImageBuffer::from_fn(w, h, |x, y| {
            Rgb([v(x, y), 10, 200 - v(x, y) / 2])
        })),
        2 => DynamicImage::ImageRgba8(image::ImageBuffer::from_fn(w, h, |x, y| {
            Rgba([v(x, y), v(x, y), 0, if x % 7 == 0 { 0 } else { 255 }])
        })),
        3 => DynamicImage::ImageLumaA8(image::ImageBuffer::from_fn(w, h, |x, y| {
            LumaA([255, v(x, y)])
        })),
        _ => DynamicImage::ImageLuma16(image::ImageBuffer::from_fn(w, h, |x, y| {
            Luma([u16::from(v(x, y)) * 257])
        })),
    };
    let (fmt, ext) = match format % 6 {
        0 => (ImageFormat::Png, "png"),
        1 => (ImageFormat::Gif, "gif"),
        2 => (ImageFormat::Bmp, "bmp"),
        3 => (ImageFormat::Tiff, "tif"),
        4 => (ImageFormat::Pnm, "pgm"),
        _ => (ImageFormat::Jpeg, "jpg"),
    };
    // Not every format takes every colour type (GIF/JPEG no 16 bit, JPEG no alpha): convert.
    let img = match fmt {
        ImageFormat::Gif => DynamicImage::ImageRgba8(img.to_rgba8()),
        ImageFormat::Jpeg | ImageFormat::Bmp => DynamicImage::ImageRgb8(img.to_rgb8()),
        ImageFormat::Pnm => DynamicImage::ImageLuma8(img.to_luma8()),
        ImageFormat::Tiff if matches!(img, DynamicImage::ImageLumaA8(_)) => {
            DynamicImage::ImageRgba8(img.to_rgba8())
        }
        _ => img,
    };
    let mut out = Cursor::new(Vec::new());
    img.write_to(&mut out, fmt).unwrap();
    (out.into_inner(), ext)
}

/// A byte-level corruption of a valid file.
#[derive(Clone, Debug)]
enum Corruption {
    None,
    Truncate(usize),
    Flip(Vec<(usize, u8)>),
    Insert(usize, Vec<u8>),
    Tail(Vec<u8>),
}

fn corruption() -> impl Strategy<Value = Corruption> {
    prop_oneof![
        1 => Just(Corruption::None),
        3 => any::<usize>().prop_map(Corruption::Truncate),
        4 => prop::collection::vec((any::<usize>(), any::<u8>()), 1..8).prop_map(Corruption::Flip),
        1 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..32))
            .prop_map(|(i, b)| Corruption::Insert(i, b)),
        1 => prop::collection::vec(any::<u8>(), 0..64).prop_map(Corruption::Tail),
    ]
}

fn corrupt(mut bytes: Vec<u8>, c: &Corruption) -> Vec<u8> {
    let n = bytes.len().max(1);
    match c {
        Corruption::None => {}
        Corruption::Truncate(k) => bytes.truncate(k % n),
        Corruption::Flip(f) => {
            for &(i, b) in f {
                if !bytes.is_empty() {
                    let i = i % bytes.len();
                    bytes[i] ^= b;
                }
            }
        }
        Corruption::Insert(i, b) => {
            let i = i % n;
            let i = i.min(bytes.len());
            bytes.splice(i..i, b.iter().copied());
        }
        Corruption::Tail(t) => {
            let k = bytes.len() / 2;
            bytes.truncate(k);
            bytes.extend_from_slice(t);
        }
    }
    bytes
}

fn mask_params() -> impl Strategy<Value = MaskParams> {
    prop_oneof![
        3 => Just(MaskParams::default()),
        1 => any::<f64>().prop_map(|t| MaskParams::default().with_threshold(t)),
        1 => (-2i64..300).prop_map(|l| MaskParams::default().with_label(l)),
        1 => Just(MaskParams::default().with_invert(true)),
    ]
}

/// Reads `bytes` as a mask file and, if that works, builds the shape. Checks the error kinds.
fn read_and_build(bytes: &[u8], ext: &str, params: &MaskParams) -> Result<(), TestCaseError> {
    let file = TempFile::new(bytes, ext);
    match read_mask(&file.0, params) {
        Ok(m) => {
            let sp = ShapeParams::default().with_samples(256);
            let _ = Shape::from_mask(&m, &sp);
        }
        Err(
            Error::Image { .. }
            | Error::ColourImage { .. } // a corruption that decodes into colour pixels
            | Error::Io { .. }
            | Error::InvalidInput(_)
            | Error::InvalidParameter { .. }
            | Error::EmptyMask
            | Error::FullMask,
        ) => {}
        Err(e) => prop_assert!(false, "unexpected error kind from read_mask: {e:?}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(64))]

    /// Valid PNG/GIF/BMP/TIFF/PNM/JPEG files, truncated, with flipped or inserted bytes.
    #[test]
    fn fuzz_mask_corrupted_images(
        format in 0u8..6, colour in 0u8..5, w in 1u32..40, h in 1u32..40,
        c in corruption(), ext in 0usize..EXTENSIONS.len(), params in mask_params(),
        keep_ext in any::<bool>(),
    ) {
        let (bytes, real_ext) = encoded_image(format, colour, w, h);
        let bytes = corrupt(bytes, &c);
        let ext = if keep_ext { real_ext } else { EXTENSIONS[ext] };
        read_and_build(&bytes, ext, &params)?;
    }

    /// Random bytes, alone or after a real magic number.
    #[test]
    fn fuzz_mask_random_bytes(
        magic in 0usize..8, body in prop::collection::vec(any::<u8>(), 0..600),
        ext in 0usize..EXTENSIONS.len(), params in mask_params(),
    ) {
        const MAGIC: [&[u8]; 8] = [
            b"", b"\x89PNG\r\n\x1a\n", b"GIF89a", b"GIF87a", b"BM", b"II*\0", b"P5\n", b"\xff\xd8\xff",
        ];
        let mut bytes = MAGIC[magic].to_vec();
        bytes.extend_from_slice(&body);
        read_and_build(&bytes, EXTENSIONS[ext], &params)?;
    }

    /// Raw pixels of every type, random sizes (also mismatched), random rules.
    #[test]
    fn fuzz_binarize(
        w in 0usize..24, h in 0usize..24, extra in 0usize..3, kind in 0u8..8,
        seed in prop::collection::vec(any::<u64>(), 1..8), params in mask_params(),
    ) {
        let n = (w * h + extra).saturating_sub(1);
        let word = |i: usize| seed[i % seed.len()].rotate_left((i % 64) as u32) ^ (i as u64);
        let sp = ShapeParams::default().with_samples(128);
        let build = |p: Pixels<'_>| {
            if let Ok(m) = binarize(p, w, h, &params) {
                let _ = Shape::from_mask(&m, &sp);
            }
        };
        match kind {
            0 => build(Pixels::Bool(&(0..n).map(|i| word(i) % 3 == 0).collect::<Vec<_>>())),
            1 => build(Pixels::U8(&(0..n).map(|i| word(i) as u8).collect::<Vec<_>>())),
            2 => build(Pixels::U16(&(0..n).map(|i| word(i) as u16).collect::<Vec<_>>())),
            3 => build(Pixels::U32(&(0..n).map(|i| word(i) as u32).collect::<Vec<_>>())),
            4 => build(Pixels::I32(&(0..n).map(|i| word(i) as i32).collect::<Vec<_>>())),
            5 => build(Pixels::I64(&(0..n).map(|i| word(i) as i64).collect::<Vec<_>>())),
            6 => build(Pixels::F32(&(0..n).map(|i| f32::from_bits(word(i) as u32)).collect::<Vec<_>>())),
            _ => build(Pixels::F64(&(0..n).map(|i| f64::from_bits(word(i))).collect::<Vec<_>>())),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// (b) Polygons
// ---------------------------------------------------------------------------------------------

/// Awkward floats: NaN, infinities, huge, tiny, subnormal, signed zeros, and ordinary values.
fn awkward_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -1e3f64..1e3,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => Just(-0.0),
        1 => Just(0.0),
        1 => Just(5e-324),
        1 => Just(f64::MIN_POSITIVE),
        1 => Just(1e12),
        1 => Just(-1e12 - 1.0),
        1 => Just(f64::MAX),
        2 => any::<f64>(),
    ]
}

/// A star polygon of `n` vertices (simple, either orientation).
fn star_points(n: usize, amp: f64, freq: u32, reverse: bool) -> Vec<Point> {
    let mut v: Vec<Point> = (0..n)
        .map(|k| {
            let t = TAU * k as f64 / n as f64;
            let r = 1.0 + amp * (freq as f64 * t).cos();
            [r * t.cos(), r * t.sin()]
        })
        .collect();
    if reverse {
        v.reverse();
    }
    v
}

#[derive(Clone, Debug)]
enum PolygonCase {
    /// Entirely random coordinates.
    Random(Vec<Point>),
    /// A valid star with some coordinates replaced by awkward values.
    Poisoned(usize, Vec<(usize, usize, f64)>),
    /// A valid star scaled (1e-300 .. 1e300) and shifted.
    Scaled(usize, f64, f64),
    /// A valid star with every point repeated `k` times, plus `extra` copies of point 0.
    Duplicated(usize, usize, usize),
    /// Collinear / coincident point sets.
    Flat(usize, u8),
    /// A random-walk polygon (usually self-intersecting).
    Walk(Vec<(f64, f64)>),
}

fn polygon_case() -> impl Strategy<Value = PolygonCase> {
    prop_oneof![
        prop::collection::vec(
            (awkward_f64(), awkward_f64()).prop_map(|(x, y)| [x, y]),
            0..40
        )
        .prop_map(PolygonCase::Random),
        (
            3usize..200,
            prop::collection::vec((any::<usize>(), 0usize..2, awkward_f64()), 1..4)
        )
            .prop_map(|(n, p)| PolygonCase::Poisoned(n, p)),
        (3usize..200, -320.0f64..310.0, awkward_f64())
            .prop_map(|(n, e, s)| PolygonCase::Scaled(n, e, s)),
        (
            3usize..100,
            1usize..5,
            prop_oneof![Just(0usize), 1usize..100, Just(100_000usize)]
        )
            .prop_map(|(n, k, e)| PolygonCase::Duplicated(n, k, e)),
        (0usize..2000, 0u8..4).prop_map(|(n, k)| PolygonCase::Flat(n, k)),
        prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 3..60).prop_map(PolygonCase::Walk),
    ]
}

fn polygon(case: &PolygonCase) -> Vec<Point> {
    match case {
        PolygonCase::Random(v) => v.clone(),
        PolygonCase::Poisoned(n, p) => {
            let mut v = star_points(*n, 0.3, 5, false);
            for &(i, k, x) in p {
                let i = i % v.len();
                v[i][k] = x;
            }
            v
        }
        PolygonCase::Scaled(n, e, s) => {
            let f = 10f64.powf(*e);
            star_points(*n, 0.2, 3, true)
                .into_iter()
                .map(|p| [f * p[0] + s, f * p[1] - s])
                .collect()
        }
        PolygonCase::Duplicated(n, k, extra) => {
            let base = star_points(*n, 0.25, 4, false);
            let mut v: Vec<Point> = base
                .iter()
                .flat_map(|&p| std::iter::repeat_n(p, *k))
                .collect();
            v.extend(std::iter::repeat_n(base[0], *extra));
            v
        }
        PolygonCase::Flat(n, kind) => (0..*n)
            .map(|i| {
                let t = i as f64;
                match kind {
                    0 => [t, 2.0 * t],
                    1 => [1.0, 1.0],
                    2 => [t % 2.0, 0.0],
                    _ => [t.sin(), t.sin()],
                }
            })
            .collect(),
        PolygonCase::Walk(steps) => {
            let mut p = [0.0, 0.0];
            steps
                .iter()
                .map(|&(dx, dy)| {
                    p = [p[0] + dx, p[1] + dy];
                    p
                })
                .collect()
        }
    }
}

fn shape_params() -> impl Strategy<Value = ShapeParams> {
    let samples = prop_oneof![3 => Just(1024usize), 1 => 0usize..64, 1 => 16usize..3000];
    let smoothing = prop_oneof![3 => Just(None), 1 => awkward_f64().prop_map(Some), 1 => (0.0f64..5.0).prop_map(Some)];
    let prune = prop_oneof![4 => Just(0.03), 1 => awkward_f64(), 1 => 0.0f64..0.5];
    let protrusion = prop_oneof![4 => Just(0.1), 1 => awkward_f64(), 1 => 0.0f64..1.0];
    (samples, smoothing, prune, protrusion).prop_map(|(n, s, p, q)| {
        ShapeParams::default()
            .with_samples(n)
            .with_smoothing(s)
            .with_medial(MedialParams::default().with_prune(p).with_protrusion(q))
    })
}

proptest! {
    #![proptest_config(config(64))]

    /// `Shape::from_points` returns `Ok` or `Err` on any coordinates; when `Ok`, the γ-samples
    /// and descriptors can be computed (a built shape must be usable).
    #[test]
    fn fuzz_polygons(case in polygon_case(), params in shape_params()) {
        let pts = polygon(&case);
        if let Ok(s) = Shape::from_points(&pts, &params) {
            prop_assert!(s.contour().iter().all(|p| p[0].is_finite() && p[1].is_finite()));
            let _ = s.gamma_samples(1.0 / 3.0);
            let _ = s.even_samples(16);
            let _ = s.curvature_samples(16);
            if let Ok(g) = s.gamma_samples(0.5) {
                let _ = s.match_input(g, &ShapeContextParams::default());
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// (c) Matching entry points
// ---------------------------------------------------------------------------------------------

fn sc_params() -> impl Strategy<Value = ShapeContextParams> {
    prop_oneof![
        4 => Just(ShapeContextParams::default()),
        1 => Just(ShapeContextParams::default().with_rotation_invariant(true)),
        2 => (0usize..16, 0usize..30, awkward_f64(), awkward_f64(), any::<bool>()).prop_map(
            |(r, a, ri, ro, inv)| ShapeContextParams::default()
                .with_radial_bins(r)
                .with_angular_bins(a)
                .with_r_inner(ri)
                .with_r_outer(ro)
                .with_rotation_invariant(inv)
        ),
    ]
}

#[derive(Clone, Debug)]
struct Parts {
    n: usize,
    reverse: bool,
    poison: Option<(usize, f64)>,
    samples: Vec<usize>,
    sort: bool,
    endings: Vec<(f64, f64)>,
    tangents: Vec<(usize, usize)>,
}

fn parts() -> impl Strategy<Value = Parts> {
    (
        prop_oneof![1 => 0usize..6, 6 => 3usize..300],
        prop::bool::weighted(0.1),
        prop::option::weighted(0.1, (any::<usize>(), awkward_f64())),
        prop::collection::vec(prop_oneof![8 => 0usize..300, 1 => any::<usize>()], 0..60),
        prop::bool::weighted(0.8),
        prop::collection::vec((awkward_f64(), awkward_f64()), 0..6),
        prop::collection::vec(
            (
                prop_oneof![8 => 0usize..300, 1 => any::<usize>()],
                prop_oneof![8 => 0usize..300, 1 => any::<usize>()],
            ),
            0..6,
        ),
    )
        .prop_map(
            |(n, reverse, poison, samples, sort, endings, tangents)| Parts {
                n,
                reverse,
                poison,
                samples,
                sort,
                endings,
                tangents,
            },
        )
}

fn build_input(p: &Parts, sc: &ShapeContextParams) -> medialmark::Result<MatchInput> {
    let mut contour = star_points(p.n, 0.3, 3, p.reverse);
    if let Some((i, x)) = p.poison {
        if !contour.is_empty() {
            let k = i % contour.len();
            contour[k][i % 2] = x;
        }
    }
    let mut samples = p.samples.clone();
    if p.sort {
        samples.sort_unstable();
        samples.dedup();
    }
    let endings = p.endings.iter().map(|&(x, y)| [x, y]).collect();
    let tangents = p.tangents.iter().map(|&(a, b)| [a, b]).collect();
    MatchInput::new(Contour::new(contour)?, samples, endings, tangents, sc)
}

/// Tampering with the public fields of a valid input after construction.
#[derive(Clone, Debug)]
enum Tamper {
    None,
    Samples(Vec<usize>),
    Tangents(Vec<(usize, usize)>),
    DropEnding,
    SwapDescriptors,
    ReverseContour,
    TruncateContour(usize),
    OtherParams,
}

fn tamper() -> impl Strategy<Value = Tamper> {
    prop_oneof![
        4 => Just(Tamper::None),
        1 => prop::collection::vec(0usize..400, 0..50).prop_map(Tamper::Samples),
        1 => prop::collection::vec((0usize..400, 0usize..400), 0..6).prop_map(Tamper::Tangents),
        1 => Just(Tamper::DropEnding),
        1 => Just(Tamper::SwapDescriptors),
        1 => Just(Tamper::ReverseContour),
        1 => (0usize..300).prop_map(Tamper::TruncateContour),
        1 => Just(Tamper::OtherParams),
    ]
}

fn apply_tamper(a: &mut MatchInput, b: &MatchInput, t: &Tamper) {
    match t {
        Tamper::None => {}
        Tamper::Samples(s) => a.samples = s.clone(),
        Tamper::Tangents(v) => a.tangents = v.iter().map(|&(x, y)| [x, y]).collect(),
        Tamper::DropEnding => {
            a.endings.pop();
        }
        Tamper::SwapDescriptors => {
            a.descriptors = b.descriptors.clone();
            a.ending_descriptors = b.tangent_descriptors.clone();
        }
        Tamper::ReverseContour => {
            a.contour = Contour::new(a.contour.iter().rev().copied().collect()).unwrap();
        }
        Tamper::TruncateContour(k) => {
            // A contour of fewer than 3 points cannot be made: truncate to 3 at least.
            a.contour = Contour::new(a.contour[..(*k).clamp(3, a.contour.len())].to_vec()).unwrap();
        }
        Tamper::OtherParams => a.shape_context = a.shape_context.clone().with_radial_bins(3),
    }
}

proptest! {
    #![proptest_config(config(64))]

    /// `MatchInput::new` and `match_inputs` (all methods, random dummy costs) on random parts,
    /// and on valid inputs whose public fields were tampered with.
    #[test]
    fn fuzz_matching(
        pa in parts(), pb in parts(), sc in sc_params(), dummy in awkward_f64(),
        ta in tamper(), tb in tamper(),
    ) {
        let a = build_input(&pa, &sc);
        let b = build_input(&pb, &sc);
        if let (Ok(mut a), Ok(mut b)) = (a, b) {
            let (a0, b0) = (a.clone(), b.clone());
            apply_tamper(&mut a, &b0, &ta);
            apply_tamper(&mut b, &a0, &tb);
            for method in [Method::Medial, Method::ShapeContext, Method::ArcLength] {
                for d in [dummy, 0.25] {
                    let p = MatchParams::default().with_method(method).with_shape_context(sc.clone()).with_dummy_cost(d);
                    let _ = match_inputs(&a, &b, &p);
                    let _ = match_inputs(&b, &a, &p);
                }
            }
        }
    }

    /// `lapjv` on random matrices with NaN, ±inf, huge values and wrong lengths.
    #[test]
    fn fuzz_lapjv(
        rows in 0usize..9, cols in 0usize..9, extra in 0usize..2,
        vals in prop::collection::vec(prop_oneof![6 => -1e3f64..1e3, 1 => awkward_f64()], 0..90),
    ) {
        let len = (rows * cols + extra).min(vals.len());
        let _ = lapjv(&vals[..len], rows, cols);
    }
}

// ---------------------------------------------------------------------------------------------
// The catalogue of docs/robustness.md
// ---------------------------------------------------------------------------------------------

/// Checks the outcome kind of one catalogue entry; collects mismatches.
macro_rules! expect {
    ($fails:ident, $name:expr, $result:expr, $pat:pat) => {
        match $result {
            $pat => {}
            #[allow(unreachable_patterns)]
            other => $fails.push(format!("{}: {:?}", $name, other.map(|_| "Ok"))),
        }
    };
}

/// Every entry of the catalogue in `docs/robustness.md` gives the documented outcome.
#[test]
fn catalogue_of_bad_inputs() {
    use medialmark::synthetic::{circle, ellipse};
    use medialmark::Mask;
    use medialmark::{landmark, GroupwiseParams, Progress};
    let d = ShapeParams::default();
    let c50 = circle([0.0, 0.0], 10.0, 50);
    let scaled = |f: f64| -> Vec<Point> { c50.iter().map(|p| [p[0] * f, p[1] * f]).collect() };
    let mut f: Vec<String> = Vec::new();
    // Polygons.
    let fp = |p: &[Point]| Shape::from_points(p, &d);
    expect!(
        f,
        "2 points",
        fp(&[[0.0, 0.0], [1.0, 0.0]]),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "NaN",
        fp(&[[0.0, 0.0], [f64::NAN, 0.0], [0.0, 1.0]]),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "inf",
        fp(&[[0.0, 0.0], [f64::INFINITY, 0.0], [0.0, 1.0]]),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "1e13",
        fp(&[[0.0, 0.0], [1e13, 0.0], [0.0, 1.0]]),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "all equal",
        fp(&[[1.0, 1.0]; 100]),
        Err(Error::Degenerate(_))
    );
    expect!(
        f,
        "collinear",
        fp(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]),
        Err(Error::Degenerate(_))
    );
    expect!(
        f,
        "bow tie",
        fp(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]),
        Err(Error::Degenerate(_) | Error::SelfIntersecting { .. })
    );
    expect!(
        f,
        "spike",
        fp(&[
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 2.0],
            [1.0, 2.0],
            [1.0, 5.0],
            [1.0, 2.0],
            [0.0, 2.0]
        ]),
        Err(Error::SelfIntersecting { .. })
    );
    expect!(
        f,
        "scale 1e-300",
        fp(&scaled(1e-300)),
        Err(Error::Degenerate(_))
    );
    expect!(
        f,
        "scale 1e-160",
        fp(&scaled(1e-160)),
        Err(Error::InvalidInput(_))
    );
    expect!(f, "scale 1e-20", fp(&scaled(1e-20)), Ok(_));
    expect!(f, "scale 1e10", fp(&scaled(1e10)), Ok(_));
    expect!(
        f,
        "far from origin",
        fp(&circle([1e11, 0.0], 1.0, 100)),
        Ok(_)
    );
    expect!(
        f,
        "repeated last point",
        fp(&[c50.clone(), vec![c50[0]]].concat()),
        Ok(_)
    );
    expect!(
        f,
        "every point x1000",
        fp(&c50
            .iter()
            .flat_map(|&p| std::iter::repeat_n(p, 1000))
            .collect::<Vec<_>>()),
        Ok(_)
    );
    expect!(
        f,
        "clockwise",
        fp(&c50.iter().rev().copied().collect::<Vec<_>>()),
        Ok(_)
    );
    expect!(
        f,
        "100x0.01 sliver",
        fp(&[[0.0, 0.0], [100.0, 0.0], [100.0, 0.01], [0.0, 0.01]]),
        Ok(_)
    );
    let with = |p: ShapeParams| Shape::from_points(&c50, &p);
    expect!(
        f,
        "samples 8",
        with(d.clone().with_samples(8)),
        Err(Error::InvalidParameter {
            name: "samples",
            ..
        })
    );
    expect!(
        f,
        "samples 2^23",
        with(d.clone().with_samples(1 << 23)),
        Err(Error::InvalidParameter {
            name: "samples",
            ..
        })
    );
    expect!(
        f,
        "smoothing NaN",
        with(d.clone().with_smoothing(Some(f64::NAN))),
        Err(Error::InvalidParameter {
            name: "smoothing",
            ..
        })
    );
    expect!(
        f,
        "smoothing 1e6",
        with(d.clone().with_smoothing(Some(1e6))),
        Err(Error::InvalidParameter {
            name: "smoothing",
            ..
        })
    );
    expect!(
        f,
        "prune 0.6",
        with(
            d.clone()
                .with_medial(MedialParams::default().with_prune(0.6))
        ),
        Err(Error::InvalidParameter { name: "prune", .. })
    );
    expect!(
        f,
        "protrusion NaN",
        with(
            d.clone()
                .with_medial(MedialParams::default().with_protrusion(f64::NAN))
        ),
        Err(Error::InvalidParameter {
            name: "protrusion",
            ..
        })
    );
    // Sampling and descriptors.
    let s = Shape::from_points(&ellipse([0.0, 0.0], 30.0, 10.0, 0.0, 200), &d).unwrap();
    let sc = ShapeContextParams::default();
    for g in [0.0, 1.0, f64::NAN, -0.5] {
        expect!(
            f,
            format!("gamma {g}"),
            s.gamma_samples(g),
            Err(Error::InvalidParameter { name: "gamma", .. })
        );
    }
    expect!(
        f,
        "even 5000",
        s.even_samples(5000),
        Err(Error::InvalidParameter { .. })
    );
    expect!(
        f,
        "curvature 0",
        s.curvature_samples(0),
        Err(Error::InvalidParameter { .. })
    );
    expect!(
        f,
        "2 samples",
        s.match_input(vec![0, 5], &sc),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "unsorted samples",
        s.match_input(vec![5, 3, 9], &sc),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "sample out of range",
        s.match_input(vec![1, 3, 99_999], &sc),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "radial_bins 0",
        s.match_input(vec![1, 3, 9], &sc.clone().with_radial_bins(0)),
        Err(Error::InvalidParameter { .. })
    );
    expect!(
        f,
        "r_inner NaN",
        s.match_input(vec![1, 3, 9], &sc.clone().with_r_inner(f64::NAN)),
        Err(Error::InvalidParameter { .. })
    );
    // Matching.
    let c = circle([0.0, 0.0], 10.0, 100);
    let cw: Vec<Point> = c.iter().rev().copied().collect();
    let mi = |c: &[Point], s: Vec<usize>, e: Vec<Point>, t: Vec<[usize; 2]>| {
        MatchInput::new(Contour::new(c.to_vec())?, s, e, t, &sc)
    };
    expect!(
        f,
        "clockwise contour",
        mi(&cw, vec![0, 10, 20], vec![], vec![]),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "tangent count",
        mi(&c, vec![0, 10, 20], vec![[0.0, 0.0]], vec![]),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "tangent range",
        mi(&c, vec![0, 10, 20], vec![[0.0, 0.0]], vec![[0, 100]]),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "ending NaN",
        mi(&c, vec![0, 10, 20], vec![[f64::NAN, 0.0]], vec![[0, 1]]),
        Err(Error::InvalidInput(_))
    );
    let a = mi(&c, vec![0, 10, 20, 30], vec![], vec![]).unwrap();
    let m = |a: &MatchInput, p: MatchParams| match_inputs(a, &a.clone(), &p);
    expect!(
        f,
        "dummy NaN",
        m(&a, MatchParams::default().with_dummy_cost(f64::NAN)),
        Err(Error::InvalidParameter {
            name: "dummy_cost",
            ..
        })
    );
    expect!(
        f,
        "dummy -1",
        m(&a, MatchParams::default().with_dummy_cost(-1.0)),
        Err(Error::InvalidParameter {
            name: "dummy_cost",
            ..
        })
    );
    expect!(
        f,
        "dummy inf",
        m(&a, MatchParams::default().with_dummy_cost(f64::INFINITY)),
        Ok(_)
    );
    expect!(
        f,
        "other shape context",
        m(
            &a,
            MatchParams::default().with_shape_context(sc.clone().with_radial_bins(3))
        ),
        Err(Error::InvalidParameter {
            name: "shape_context",
            ..
        })
    );
    let mut t = a.clone();
    t.samples = vec![0, 10, 200];
    expect!(
        f,
        "tampered samples",
        match_inputs(&t, &a, &MatchParams::default()),
        Err(Error::InvalidInput(_))
    );
    let mut t = a.clone();
    t.descriptors = mi(&c, vec![0, 10, 20], vec![], vec![]).unwrap().descriptors;
    expect!(
        f,
        "tampered descriptors",
        match_inputs(&t, &a, &MatchParams::default()),
        Err(Error::InvalidInput(_))
    );
    // Assignment.
    expect!(
        f,
        "lapjv length",
        lapjv(&[1.0, 2.0, 3.0], 2, 2),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "lapjv NaN",
        lapjv(&[1.0, f64::NAN, 3.0, 4.0], 2, 2),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "lapjv -inf",
        lapjv(&[1.0, f64::NEG_INFINITY, 3.0, 4.0], 2, 2),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "lapjv infeasible",
        lapjv(&[f64::INFINITY, f64::INFINITY, 3.0, 4.0], 2, 2),
        Err(Error::Infeasible(_))
    );
    expect!(f, "lapjv 0x3", lapjv(&[], 0, 3), Ok(_));
    // Groupwise.
    let gp = GroupwiseParams::default();
    expect!(
        f,
        "1 shape",
        landmark(std::slice::from_ref(&s), &gp, None),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "density 0",
        landmark(&[s.clone(), s.clone()], &gp.clone().with_density(0), None),
        Err(Error::InvalidParameter {
            name: "density",
            ..
        })
    );
    expect!(
        f,
        "groupwise gamma 2",
        landmark(&[s.clone(), s.clone()], &gp.clone().with_gamma(2.0), None),
        Err(Error::InvalidParameter { name: "gamma", .. })
    );
    let disc = Shape::from_points(&circle([0.0, 0.0], 10.0, 300), &d).unwrap();
    expect!(
        f,
        "two discs (no endings)",
        landmark(&[disc.clone(), disc], &gp, None),
        Ok(_)
    );
    let p = Progress::new();
    p.cancel();
    expect!(
        f,
        "cancelled",
        landmark(&[s.clone(), s.clone()], &gp, Some(&p)),
        Err(Error::Cancelled)
    );
    // Masks.
    let mp = MaskParams::default();
    expect!(
        f,
        "0x0 pixels",
        binarize(Pixels::U8(&[]), 0, 0, &mp),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "size mismatch",
        binarize(Pixels::U8(&[0, 1, 2]), 2, 2, &mp),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "all 0",
        binarize(Pixels::U8(&[0; 16]), 4, 4, &mp),
        Err(Error::EmptyMask)
    );
    expect!(
        f,
        "all 255",
        binarize(Pixels::U8(&[255; 16]), 4, 4, &mp),
        Err(Error::FullMask)
    );
    expect!(
        f,
        "NaN pixel",
        binarize(Pixels::F64(&[0.0, f64::NAN, 1.0, 0.0]), 2, 2, &mp),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "inf pixel, automatic rule",
        binarize(Pixels::F64(&[0.0, f64::INFINITY, 1.0, 0.0]), 2, 2, &mp),
        Err(Error::InvalidInput(_))
    );
    expect!(
        f,
        "label and threshold",
        binarize(
            Pixels::U8(&[0, 1, 0, 0]),
            2,
            2,
            &mp.clone().with_threshold(0.5).with_label(1)
        ),
        Err(Error::InvalidParameter { name: "label", .. })
    );
    expect!(
        f,
        "threshold inf",
        binarize(
            Pixels::U8(&[0, 1, 0, 0]),
            2,
            2,
            &mp.clone().with_threshold(f64::INFINITY)
        ),
        Err(Error::InvalidParameter {
            name: "threshold",
            ..
        })
    );
    expect!(
        f,
        "Mask::new mismatch",
        Mask::new(3, 3, vec![true; 4]),
        Err(Error::InvalidInput(_))
    );
    let tiny = |w: usize, fg: &dyn Fn(usize, usize) -> bool| {
        Mask::new(w, w, (0..w * w).map(|i| fg(i % w, i / w)).collect()).unwrap()
    };
    expect!(
        f,
        "1-pixel mask",
        Shape::from_mask(&tiny(5, &|x, y| x == 2 && y == 2), &d),
        Ok(_) | Err(Error::Degenerate(_))
    );
    expect!(
        f,
        "1-pixel line",
        Shape::from_mask(&tiny(9, &|_, y| y == 4), &d),
        Ok(_) | Err(Error::Degenerate(_))
    );
    expect!(
        f,
        "touching the border",
        Shape::from_mask(&tiny(9, &|x, _| x < 5), &d),
        Ok(_)
    );
    expect!(
        f,
        "missing file",
        read_mask(std::path::Path::new("/nonexistent/x.png"), &mp),
        Err(Error::Io { .. })
    );
    let txt = TempFile::new(b"hello", "png");
    expect!(
        f,
        "text named .png",
        read_mask(&txt.0, &mp),
        Err(Error::Image { .. })
    );
    expect!(
        f,
        "a directory",
        read_mask(&std::env::temp_dir(), &mp),
        Err(Error::Io { .. })
    );
    assert!(f.is_empty(), "unexpected outcomes:\n{}", f.join("\n"));
}
