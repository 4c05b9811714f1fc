//! From pixels to a clean binary mask: decoding, the foreground rule, and the largest component.
//!
//! # The foreground rule
//!
//! [`binarize`] (and [`read_mask`], which decodes a file and then applies the same rule) decides
//! which pixels are the object. Without options it does what users of mask files mean:
//!
//! - **`label` given**: foreground = pixels equal to `label` (bool pixels count as 0/1).
//! - **`threshold` given**: foreground = pixels with value `> threshold`.
//!   Giving both `label` and `threshold` is an [`Error::InvalidParameter`].
//! - **bool** pixels: `true` is foreground.
//! - **integer** pixels taking exactly two distinct values: the larger value is foreground
//!   (so 0/1 and 0/255 masks both work). More than two values: the image is grey-scale and is
//!   thresholded by Otsu's method (exact, on the distinct values; no binning), bright
//!   (`value > t`) is foreground. A caller with a label image passes `label`.
//! - **float** pixels: all values in `[0, 1]` and exactly two distinct values: the larger is
//!   foreground; otherwise Otsu as for integers. NaN pixels are an [`Error::InvalidInput`] naming
//!   the first bad pixel `(x, y)` (always); infinite pixels are rejected the same way unless
//!   `label` or `threshold` is given.
//! - **a single-valued image** (no contrast): the value `0` (or `false`) is all background, any
//!   other value is all foreground; so it always ends in [`Error::EmptyMask`] or
//!   [`Error::FullMask`].
//! - **`invert`** flips the decision above.
//! - Afterwards: no foreground pixel → [`Error::EmptyMask`]; no background pixel →
//!   [`Error::FullMask`].
//!
//! For image files, colour (RGB, palette) is converted to luminance (Rec. 709 weights), 16-bit
//! images stay 16-bit, 32-bit float images stay float. With an alpha channel, a **transparent
//! pixel (alpha below half of its maximum) is background**, always (also with `invert`); the rule
//! above is then applied to the luminance of the opaque pixels only, and if those all have the
//! same luminance (a one-colour sprite on a transparent background) they are the foreground.
//!
//! Coordinates: `x` is the column, `y` the row; the data is row-major, `data[y * width + x]`.

use std::path::Path;

use crate::error::{Error, Result};
use crate::graph::{find_u32, union_u32};

/// A binary image: `true` is foreground (the object), `false` background.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mask {
    width: usize,
    height: usize,
    data: Vec<bool>,
}

impl Mask {
    /// A mask of `width` columns and `height` rows from row-major data (`data[y * width + x]`).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] if `width` or `height` is zero or `data.len() != width * height`.
    pub fn new(width: usize, height: usize, data: Vec<bool>) -> Result<Mask> {
        check_size(width, height, data.len())?;
        Ok(Mask {
            width,
            height,
            data,
        })
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The pixel at column `x`, row `y`. Pixels outside the mask are background (`false`).
    pub fn get(&self, x: usize, y: usize) -> bool {
        x < self.width && y < self.height && self.data[y * self.width + x]
    }

    /// The row-major pixels, `data[y * width + x]`.
    pub fn data(&self) -> &[bool] {
        &self.data
    }

    /// Number of foreground pixels.
    pub fn count(&self) -> usize {
        count_true(&self.data)
    }
}

/// Borrowed row-major pixels of one of the supported types (what numpy arrays and decoded images
/// hold).
#[derive(Clone, Copy, Debug)]
pub enum Pixels<'a> {
    /// Boolean pixels: `true` is foreground.
    Bool(&'a [bool]),
    /// 8-bit unsigned pixels.
    U8(&'a [u8]),
    /// 16-bit unsigned pixels.
    U16(&'a [u16]),
    /// 32-bit unsigned pixels.
    U32(&'a [u32]),
    /// 32-bit signed pixels.
    I32(&'a [i32]),
    /// 64-bit signed pixels.
    I64(&'a [i64]),
    /// 32-bit float pixels.
    F32(&'a [f32]),
    /// 64-bit float pixels.
    F64(&'a [f64]),
}

impl Pixels<'_> {
    /// Number of pixels.
    pub fn len(&self) -> usize {
        match self {
            Pixels::Bool(v) => v.len(),
            Pixels::U8(v) => v.len(),
            Pixels::U16(v) => v.len(),
            Pixels::U32(v) => v.len(),
            Pixels::I32(v) => v.len(),
            Pixels::I64(v) => v.len(),
            Pixels::F32(v) => v.len(),
            Pixels::F64(v) => v.len(),
        }
    }

    /// `true` if there are no pixels.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// How [`binarize`] and [`read_mask`] pick the foreground (see the [module docs](self)).
#[non_exhaustive]
#[derive(Clone, Debug, Default)]
pub struct MaskParams {
    /// Foreground = pixels with value `> threshold`. `None` (default): automatic rule.
    pub threshold: Option<f64>,
    /// Foreground = pixels equal to `label` (for label images). `None` (default): automatic rule.
    pub label: Option<i64>,
    /// Flip foreground and background after the rule (default `false`).
    pub invert: bool,
}

impl MaskParams {
    /// Sets [`MaskParams::threshold`].
    pub fn with_threshold(mut self, threshold: f64) -> Self {
        self.threshold = Some(threshold);
        self
    }

    /// Sets [`MaskParams::label`].
    pub fn with_label(mut self, label: i64) -> Self {
        self.label = Some(label);
        self
    }

    /// Sets [`MaskParams::invert`].
    pub fn with_invert(mut self, invert: bool) -> Self {
        self.invert = invert;
        self
    }

    fn validate(&self) -> Result<()> {
        if self.label.is_some() && self.threshold.is_some() {
            return Err(Error::param(
                "label",
                "give either `label` or `threshold`, not both",
            ));
        }
        if let Some(t) = self.threshold {
            if !t.is_finite() {
                return Err(Error::param(
                    "threshold",
                    format!("must be finite, got {t}"),
                ));
            }
        }
        Ok(())
    }
}

/// Turns pixels into a [`Mask`] by the foreground rule of the [module docs](self).
///
/// # Errors
/// [`Error::InvalidInput`] for a zero size, `width * height != pixels.len()`, or a NaN (or, for the
/// automatic rule, infinite) pixel; [`Error::InvalidParameter`] for both `label` and `threshold`
/// or a non-finite threshold; [`Error::EmptyMask`] / [`Error::FullMask`] when no pixel is
/// foreground / background.
///
/// # Runtime
/// O(n) for bool, u8, u16 and two-valued images; O(n log n) (a sort) for Otsu on wider types.
pub fn binarize(
    pixels: Pixels<'_>,
    width: usize,
    height: usize,
    params: &MaskParams,
) -> Result<Mask> {
    check_size(width, height, pixels.len())?;
    params.validate()?;
    let data = match pixels {
        Pixels::Bool(v) => foreground(v, width, None, params)?,
        Pixels::U8(v) => foreground(v, width, None, params)?,
        Pixels::U16(v) => foreground(v, width, None, params)?,
        Pixels::U32(v) => foreground(v, width, None, params)?,
        Pixels::I32(v) => foreground(v, width, None, params)?,
        Pixels::I64(v) => foreground(v, width, None, params)?,
        Pixels::F32(v) => foreground(v, width, None, params)?,
        Pixels::F64(v) => foreground(v, width, None, params)?,
    };
    finish(width, height, data)
}

/// Reads an image file (PNG, GIF, BMP, TIFF, JPEG, PNM) and applies the foreground rule of the
/// [module docs](self) (colour → luminance, 16-bit kept, transparent pixels are background).
///
/// # Errors
/// [`Error::Io`] if the file cannot be read (missing, permissions); [`Error::Image`] if it is not
/// a decodable image (unknown format, truncated, corrupt); otherwise as [`binarize`].
///
/// # Runtime
/// Decoding plus O(n) (O(n log n) for Otsu on float images).
pub fn read_mask(path: &Path, params: &MaskParams) -> Result<Mask> {
    use image::DynamicImage as D;
    params.validate()?;
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let img_err = |source| Error::Image {
        path: path.to_path_buf(),
        source,
    };
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
    if reader.format().is_none() {
        if let Ok(f) = image::ImageFormat::from_path(path) {
            reader.set_format(f);
        }
    }
    let img = reader.decode().map_err(img_err)?;
    let (w, h) = (img.width() as usize, img.height() as usize);
    check_size(w, h, w.saturating_mul(h))?;
    let data = match img {
        D::ImageLuma8(b) => foreground(b.as_raw(), w, None, params)?,
        D::ImageLuma16(b) => foreground(b.as_raw(), w, None, params)?,
        D::ImageLumaA8(b) => {
            let (l, a): (Vec<u8>, Vec<bool>) = b
                .as_raw()
                .chunks_exact(2)
                .map(|c| (c[0], c[1] < 128))
                .unzip();
            with_alpha(&l, w, a, params)?
        }
        D::ImageLumaA16(b) => {
            let (l, a): (Vec<u16>, Vec<bool>) = b
                .as_raw()
                .chunks_exact(2)
                .map(|c| (c[0], c[1] < 32768))
                .unzip();
            with_alpha(&l, w, a, params)?
        }
        D::ImageRgb8(b) => {
            let l: Vec<u8> = b.as_raw().chunks_exact(3).map(luma8).collect();
            foreground(&l, w, None, params)?
        }
        D::ImageRgba8(b) => {
            let (l, a): (Vec<u8>, Vec<bool>) = b
                .as_raw()
                .chunks_exact(4)
                .map(|c| (luma8(c), c[3] < 128))
                .unzip();
            with_alpha(&l, w, a, params)?
        }
        D::ImageRgb16(b) => {
            let l: Vec<u16> = b.as_raw().chunks_exact(3).map(luma16).collect();
            foreground(&l, w, None, params)?
        }
        D::ImageRgba16(b) => {
            let (l, a): (Vec<u16>, Vec<bool>) = b
                .as_raw()
                .chunks_exact(4)
                .map(|c| (luma16(c), c[3] < 32768))
                .unzip();
            with_alpha(&l, w, a, params)?
        }
        D::ImageRgb32F(b) => {
            let l: Vec<f32> = b.as_raw().chunks_exact(3).map(lumaf).collect();
            foreground(&l, w, None, params)?
        }
        other => {
            // Rgba32F and any future variant.
            let b = other.into_rgba32f();
            let (l, a): (Vec<f32>, Vec<bool>) = b
                .as_raw()
                .chunks_exact(4)
                .map(|c| (lumaf(c), c[3].is_nan() || c[3] < 0.5))
                .unzip();
            with_alpha(&l, w, a, params)?
        }
    };
    finish(w, h, data)
}

/// The result of [`largest_component`].
#[derive(Clone, Debug)]
pub struct Component {
    /// The largest 8-connected foreground component with its holes filled.
    pub mask: Mask,
    /// Pixel counts of the other (dropped) components, largest first.
    pub dropped: Vec<usize>,
    /// Number of background pixels that were holes of the component and are now foreground.
    pub holes_filled: usize,
}

/// Keeps the largest 8-connected foreground component (ties: the one whose first pixel comes
/// first in raster order) and fills its holes: background pixels not 4-connected to the outside
/// of the image become foreground. (8-connected foreground with 4-connected background is the
/// consistent pair, so a one-pixel diagonal gap closes a hole.)
///
/// # Errors
/// [`Error::EmptyMask`] if the mask has no foreground pixel.
///
/// # Runtime
/// O(width × height), two flood fills.
pub fn largest_component(mask: &Mask) -> Result<Component> {
    let (w, h) = (mask.width, mask.height);
    // Foreground runs (row, x0, x1 inclusive) in raster order, labelled by union-find: a run
    // joins the runs of the previous row that overlap it or touch it diagonally.
    let fg = runs(&mask.data, w, h, true);
    let mut parent: Vec<u32> = (0..fg.len() as u32).collect();
    link_rows(&fg, &mut parent, 1);
    let root_of: Vec<u32> = (0..fg.len() as u32)
        .map(|i| find_u32(&mut parent, i))
        .collect();
    // Components in order of their first run (= first pixel in raster order).
    let mut comp_of_root = vec![u32::MAX; fg.len()];
    let mut sizes: Vec<usize> = Vec::new();
    for (i, r) in fg.iter().enumerate() {
        let root = root_of[i] as usize;
        if comp_of_root[root] == u32::MAX {
            comp_of_root[root] = sizes.len() as u32;
            sizes.push(0);
        }
        sizes[comp_of_root[root] as usize] += (r.x1 - r.x0 + 1) as usize;
    }
    if sizes.is_empty() {
        return Err(Error::EmptyMask);
    }
    let mut best = 0;
    for (k, &s) in sizes.iter().enumerate() {
        if s > sizes[best] {
            best = k;
        }
    }
    let mut dropped: Vec<usize> = sizes
        .iter()
        .enumerate()
        .filter(|&(k, _)| k != best)
        .map(|(_, &s)| s)
        .collect();
    dropped.sort_unstable_by(|a, b| b.cmp(a));

    // Background runs (complement of the kept component's runs), 4-connected; those reaching
    // the image border are the outside, the others are holes.
    let keep: Vec<Run> = fg
        .iter()
        .enumerate()
        .filter(|&(i, _)| comp_of_root[root_of[i] as usize] == best as u32)
        .map(|(_, r)| *r)
        .collect();
    let mut bg: Vec<Run> = Vec::new();
    let mut k = 0;
    for y in 0..h as u32 {
        let mut x = 0u32;
        while k < keep.len() && keep[k].y == y {
            if keep[k].x0 > x {
                bg.push(Run {
                    y,
                    x0: x,
                    x1: keep[k].x0 - 1,
                });
            }
            x = keep[k].x1 + 1;
            k += 1;
        }
        if (x as usize) < w {
            bg.push(Run {
                y,
                x0: x,
                x1: w as u32 - 1,
            });
        }
    }
    let mut parent: Vec<u32> = (0..bg.len() as u32).collect();
    link_rows(&bg, &mut parent, 0);
    let mut outside = vec![false; bg.len()];
    for (i, r) in bg.iter().enumerate() {
        if r.y == 0 || r.y as usize == h - 1 || r.x0 == 0 || r.x1 as usize == w - 1 {
            let root = find_u32(&mut parent, i as u32) as usize;
            outside[root] = true;
        }
    }
    let mut data = vec![true; w * h];
    let mut holes_filled = 0;
    for (i, r) in bg.iter().enumerate() {
        let root = find_u32(&mut parent, i as u32) as usize;
        let row = r.y as usize * w;
        if outside[root] {
            data[row + r.x0 as usize..=row + r.x1 as usize].fill(false);
        } else {
            holes_filled += (r.x1 - r.x0 + 1) as usize;
        }
    }
    Ok(Component {
        mask: Mask {
            width: w,
            height: h,
            data,
        },
        dropped,
        holes_filled,
    })
}

/// A horizontal run of pixels `x0..=x1` in row `y`.
#[derive(Clone, Copy, Debug)]
struct Run {
    y: u32,
    x0: u32,
    x1: u32,
}

/// The runs of pixels equal to `value`, in raster order.
fn runs(data: &[bool], w: usize, h: usize, value: bool) -> Vec<Run> {
    /// Block size of the branch-free scans (vectorised `any` over a block).
    const B: usize = 32;
    let mut out = Vec::new();
    for y in 0..h {
        let row = &data[y * w..(y + 1) * w];
        let mut x = 0;
        while x < w {
            // skip whole blocks without `value`, then single pixels
            while x + B <= w && !row[x..x + B].iter().fold(false, |a, &b| a | (b == value)) {
                x += B;
            }
            if x == w {
                break;
            }
            if row[x] != value {
                x += 1;
                continue;
            }
            let x0 = x;
            while x + B <= w && row[x..x + B].iter().fold(true, |a, &b| a & (b == value)) {
                x += B;
            }
            while x < w && row[x] == value {
                x += 1;
            }
            out.push(Run {
                y: y as u32,
                x0: x0 as u32,
                x1: (x - 1) as u32,
            });
        }
    }
    out
}

/// Unions every run with the runs of the previous row that overlap it, widened by `reach`
/// pixels on each side (1: 8-connectivity, 0: 4-connectivity). Runs must be in raster order.
fn link_rows(runs: &[Run], parent: &mut [u32], reach: u32) {
    let mut prev = 0; // first run of the previous row
    let mut cur = 0; // first run of the current row
    while cur < runs.len() {
        let y = runs[cur].y;
        let mut end = cur;
        while end < runs.len() && runs[end].y == y {
            end += 1;
        }
        if cur > 0 && runs[cur - 1].y + 1 == y {
            let mut j = prev;
            for i in cur..end {
                let (x0, x1) = (runs[i].x0, runs[i].x1);
                // skip previous-row runs entirely left of this one
                while j < cur && runs[j].x1 + reach < x0 {
                    j += 1;
                }
                let mut t = j;
                while t < cur && runs[t].x0 <= x1 + reach {
                    // the smaller index becomes the root: deterministic
                    union_u32(parent, i as u32, t as u32);
                    t += 1;
                }
            }
        }
        prev = cur;
        cur = end;
    }
}

fn check_size(width: usize, height: usize, len: usize) -> Result<()> {
    if width == 0 || height == 0 {
        return Err(Error::InvalidInput(format!(
            "mask size {width}x{height} is empty"
        )));
    }
    match width.checked_mul(height) {
        Some(n) if n == len => Ok(()),
        _ => Err(Error::InvalidInput(format!(
            "mask of {width}x{height} pixels needs {} values, got {len}",
            width as u128 * height as u128
        ))),
    }
}

fn finish(width: usize, height: usize, data: Vec<bool>) -> Result<Mask> {
    let fg = count_true(&data);
    if fg == 0 {
        return Err(Error::EmptyMask);
    }
    if fg == data.len() {
        return Err(Error::FullMask);
    }
    Mask::new(width, height, data)
}

/// Number of `true` values, in blocks whose byte sums cannot overflow (vectorises).
fn count_true(data: &[bool]) -> usize {
    data.chunks(255)
        .map(|c| c.iter().fold(0u8, |acc, &b| acc + u8::from(b)) as usize)
        .sum()
}

fn luma8(c: &[u8]) -> u8 {
    ((2126 * c[0] as u32 + 7152 * c[1] as u32 + 722 * c[2] as u32 + 5000) / 10000) as u8
}

fn luma16(c: &[u16]) -> u16 {
    ((2126 * c[0] as u64 + 7152 * c[1] as u64 + 722 * c[2] as u64 + 5000) / 10000) as u16
}

fn lumaf(c: &[f32]) -> f32 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

/// A pixel type: comparisons in its own type, statistics in f64.
trait Sample: Copy + PartialOrd {
    const INTEGER: bool;
    fn f(self) -> f64;
    fn is_nan(self) -> bool {
        false
    }
    fn is_inf(self) -> bool {
        false
    }
    fn eq_label(self, label: i64) -> bool;
    fn is_zero(self) -> bool;
    /// Size of a histogram indexed by the value, for narrow types.
    fn bins() -> Option<usize> {
        None
    }
    fn bin(self) -> usize {
        0
    }
}

macro_rules! int_sample {
    ($t:ty, $bins:expr) => {
        impl Sample for $t {
            const INTEGER: bool = true;
            fn f(self) -> f64 {
                self as f64
            }
            fn eq_label(self, label: i64) -> bool {
                i128::from(self) == i128::from(label)
            }
            fn is_zero(self) -> bool {
                self == 0
            }
            fn bins() -> Option<usize> {
                $bins
            }
            fn bin(self) -> usize {
                self as usize
            }
        }
    };
}
int_sample!(u8, Some(256));
int_sample!(u16, Some(65536));
int_sample!(u32, None);
int_sample!(i32, None);
int_sample!(i64, None);

impl Sample for bool {
    const INTEGER: bool = true;
    fn f(self) -> f64 {
        f64::from(u8::from(self))
    }
    fn eq_label(self, label: i64) -> bool {
        i64::from(self) == label
    }
    fn is_zero(self) -> bool {
        !self
    }
    fn bins() -> Option<usize> {
        Some(2)
    }
    fn bin(self) -> usize {
        usize::from(self)
    }
}

macro_rules! float_sample {
    ($t:ty) => {
        impl Sample for $t {
            const INTEGER: bool = false;
            fn f(self) -> f64 {
                self as f64
            }
            fn is_nan(self) -> bool {
                <$t>::is_nan(self)
            }
            fn is_inf(self) -> bool {
                <$t>::is_infinite(self)
            }
            fn eq_label(self, label: i64) -> bool {
                self as f64 == label as f64
            }
            fn is_zero(self) -> bool {
                self == 0.0
            }
        }
    };
}
float_sample!(f32);
float_sample!(f64);

/// The decision for one image.
enum Rule<T> {
    Label(i64),
    Threshold(f64),
    /// Foreground = value equal to (i.e. not below) the larger of two values.
    AtLeast(T),
    /// Foreground = value strictly above (Otsu).
    Above(T),
    Constant(bool),
}

/// Foreground (with `invert` applied) of `vals`; `transparent`, when given, marks pixels that are
/// background regardless and are left out of the automatic rule.
fn foreground<T: Sample>(
    vals: &[T],
    width: usize,
    transparent: Option<&[bool]>,
    params: &MaskParams,
) -> Result<Vec<bool>> {
    let auto = params.label.is_none() && params.threshold.is_none();
    for (i, &v) in vals.iter().enumerate() {
        if v.is_nan() || (auto && v.is_inf()) {
            let what = if v.is_nan() { "NaN" } else { "infinite" };
            let hint = if v.is_nan() {
                ""
            } else {
                " (pass `threshold` or `label` for images with infinite values)"
            };
            return Err(Error::InvalidInput(format!(
                "pixel (x={}, y={}) is {what}{hint}",
                i % width,
                i / width
            )));
        }
    }
    let rule = if let Some(l) = params.label {
        Rule::Label(l)
    } else if let Some(t) = params.threshold {
        Rule::Threshold(t)
    } else {
        match transparent {
            Some(tr) => {
                let opaque: Vec<T> = vals
                    .iter()
                    .zip(tr)
                    .filter(|(_, &t)| !t)
                    .map(|(&v, _)| v)
                    .collect();
                match auto_rule(&opaque) {
                    // A one-colour sprite on a transparent background is the object.
                    Some(Rule::Constant(_)) => Rule::Constant(true),
                    Some(r) => r,
                    None => Rule::Constant(false),
                }
            }
            None => auto_rule(vals).unwrap_or(Rule::Constant(false)),
        }
    };
    Ok(apply(vals, transparent, &rule, params.invert))
}

/// `f` applied to every pixel (`false` for transparent ones): one tight loop per rule, so the
/// rule is decided once per image and the common cases vectorise.
#[inline(always)]
fn map_pixels<T: Sample>(
    vals: &[T],
    transparent: Option<&[bool]>,
    f: impl Fn(T) -> bool,
) -> Vec<bool> {
    let mut out = vec![false; vals.len()];
    match transparent {
        Some(tr) => {
            for ((o, &v), &t) in out.iter_mut().zip(vals).zip(tr) {
                *o = !t & f(v);
            }
        }
        None => {
            for (o, &v) in out.iter_mut().zip(vals) {
                *o = f(v);
            }
        }
    }
    out
}

/// The foreground of `vals` by `rule`, flipped by `inv`; transparent pixels are background.
fn apply<T: Sample>(
    vals: &[T],
    transparent: Option<&[bool]>,
    rule: &Rule<T>,
    inv: bool,
) -> Vec<bool> {
    match *rule {
        Rule::Label(l) => map_pixels(vals, transparent, |v| inv ^ v.eq_label(l)),
        Rule::Threshold(t) => map_pixels(vals, transparent, |v| inv ^ (v.f() > t)),
        Rule::AtLeast(m) => map_pixels(vals, transparent, |v| inv ^ (v >= m)),
        Rule::Above(t) => map_pixels(vals, transparent, |v| inv ^ (v > t)),
        Rule::Constant(c) => map_pixels(vals, transparent, |_| inv ^ c),
    }
}

fn with_alpha<T: Sample>(
    vals: &[T],
    width: usize,
    transparent: Vec<bool>,
    params: &MaskParams,
) -> Result<Vec<bool>> {
    if transparent.iter().any(|&t| t) {
        foreground(vals, width, Some(&transparent), params)
    } else {
        foreground(vals, width, None, params)
    }
}

/// The automatic rule; `None` for no values.
///
/// One read-only pass in blocks that vectorise: the first value `a`, the first other value `b`,
/// then whether any pixel is neither. With only `a` and `b` present, "all values in `[0, 1]`"
/// is a check on those two.
fn auto_rule<T: Sample>(vals: &[T]) -> Option<Rule<T>> {
    let &a = vals.first()?;
    let Some(k) = vals.iter().position(|&v| v != a) else {
        return Some(Rule::Constant(!a.is_zero()));
    };
    let b = vals[k];
    let many = vals[k..]
        .chunks(1024)
        .any(|c| c.iter().fold(false, |acc, &v| acc | ((v != a) & (v != b))));
    let unit = |v: T| (0.0..=1.0).contains(&v.f());
    if !many && (T::INTEGER || (unit(a) && unit(b))) {
        return Some(Rule::AtLeast(if a > b { a } else { b }));
    }
    Some(Rule::Above(otsu(vals)))
}

/// Otsu's threshold on the exact distinct values: the largest value of the background class.
fn otsu<T: Sample>(vals: &[T]) -> T {
    let mut distinct: Vec<(T, f64)> = Vec::new();
    if let Some(nb) = T::bins() {
        let mut hist = vec![0u64; nb];
        let mut rep: Vec<Option<T>> = vec![None; nb];
        for &v in vals {
            let k = v.bin();
            hist[k] += 1;
            rep[k] = Some(v);
        }
        for (c, r) in hist.iter().zip(rep) {
            if let Some(r) = r {
                distinct.push((r, *c as f64));
            }
        }
    } else {
        let mut s = vals.to_vec();
        s.sort_unstable_by(|x, y| x.partial_cmp(y).unwrap_or(std::cmp::Ordering::Equal));
        for v in s {
            match distinct.last_mut() {
                Some((last, c)) if *last == v => *c += 1.0,
                _ => distinct.push((v, 1.0)),
            }
        }
    }
    let base = distinct.first().map_or(0.0, |d| d.0.f());
    let total_w: f64 = distinct.iter().map(|d| d.1).sum();
    let total_s: f64 = distinct.iter().map(|d| d.1 * (d.0.f() - base)).sum();
    let (mut w0, mut s0) = (0.0, 0.0);
    let mut best = (f64::NEG_INFINITY, distinct[0].0);
    for &(v, c) in &distinct[..distinct.len() - 1] {
        w0 += c;
        s0 += c * (v.f() - base);
        let w1 = total_w - w0;
        let m0 = s0 / w0;
        let m1 = (total_s - s0) / w1;
        let var = w0 * w1 * (m0 - m1) * (m0 - m1);
        if var > best.0 {
            best = (var, v);
        }
    }
    best.1
}

/// The original automatic rule, kept to check [`auto_rule`] against.
#[cfg(test)]
fn auto_rule_reference<T: Sample>(vals: &[T]) -> Option<Rule<T>> {
    let &a = vals.first()?;
    let mut b: Option<T> = None;
    let mut many = false;
    let mut unit = true;
    for &v in vals {
        let fv = v.f();
        if !(0.0..=1.0).contains(&fv) {
            unit = false;
        }
        if v != a {
            match b {
                None => b = Some(v),
                Some(bb) if bb != v => many = true,
                _ => {}
            }
        }
        if many && !unit {
            break;
        }
    }
    let Some(b) = b else {
        return Some(Rule::Constant(!a.is_zero()));
    };
    if !many && (T::INTEGER || unit) {
        return Some(Rule::AtLeast(if a > b { a } else { b }));
    }
    Some(Rule::Above(otsu(vals)))
}

/// The original two-flood-fill implementation, kept to check [`largest_component`] against.
#[cfg(test)]
fn largest_component_reference(mask: &Mask) -> Result<Component> {
    let (w, h) = (mask.width, mask.height);
    let n = w * h;
    let mut label = vec![0u32; n];
    let mut sizes: Vec<usize> = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    for start in 0..n {
        if !mask.data[start] || label[start] != 0 {
            continue;
        }
        sizes.push(0);
        let id = sizes.len() as u32;
        label[start] = id;
        stack.push(start);
        let mut size = 0usize;
        while let Some(i) = stack.pop() {
            size += 1;
            let (x, y) = (i % w, i / w);
            let (x0, x1) = (x.saturating_sub(1), (x + 1).min(w - 1));
            let (y0, y1) = (y.saturating_sub(1), (y + 1).min(h - 1));
            for yy in y0..=y1 {
                for xx in x0..=x1 {
                    let j = yy * w + xx;
                    if mask.data[j] && label[j] == 0 {
                        label[j] = id;
                        stack.push(j);
                    }
                }
            }
        }
        if let Some(s) = sizes.last_mut() {
            *s = size;
        }
    }
    if sizes.is_empty() {
        return Err(Error::EmptyMask);
    }
    let mut best = 0;
    for (k, &s) in sizes.iter().enumerate() {
        if s > sizes[best] {
            best = k;
        }
    }
    let keep = best as u32 + 1;
    let mut dropped: Vec<usize> = sizes
        .iter()
        .enumerate()
        .filter(|&(k, _)| k != best)
        .map(|(_, &s)| s)
        .collect();
    dropped.sort_unstable_by(|a, b| b.cmp(a));

    // Flood the outside (4-connected background from the border).
    let comp: Vec<bool> = label.iter().map(|&l| l == keep).collect();
    let mut outside = vec![false; n];
    let push = |i: usize, outside: &mut Vec<bool>, stack: &mut Vec<usize>| {
        if !comp[i] && !outside[i] {
            outside[i] = true;
            stack.push(i);
        }
    };
    for x in 0..w {
        push(x, &mut outside, &mut stack);
        push((h - 1) * w + x, &mut outside, &mut stack);
    }
    for y in 0..h {
        push(y * w, &mut outside, &mut stack);
        push(y * w + w - 1, &mut outside, &mut stack);
    }
    while let Some(i) = stack.pop() {
        let (x, y) = (i % w, i / w);
        if x > 0 {
            push(i - 1, &mut outside, &mut stack);
        }
        if x + 1 < w {
            push(i + 1, &mut outside, &mut stack);
        }
        if y > 0 {
            push(i - w, &mut outside, &mut stack);
        }
        if y + 1 < h {
            push(i + w, &mut outside, &mut stack);
        }
    }
    let mut holes_filled = 0;
    let data: Vec<bool> = comp
        .iter()
        .zip(&outside)
        .map(|(&c, &o)| {
            if !c && !o {
                holes_filled += 1;
            }
            !o
        })
        .collect();
    Ok(Component {
        mask: Mask {
            width: w,
            height: h,
            data,
        },
        dropped,
        holes_filled,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn auto() -> MaskParams {
        MaskParams::default()
    }

    #[test]
    fn bool_and_two_valued_integers() {
        let m = binarize(Pixels::Bool(&[true, false, false, true]), 2, 2, &auto()).unwrap();
        assert_eq!(m.data(), &[true, false, false, true]);
        let m = binarize(Pixels::U8(&[0, 1, 1, 0]), 2, 2, &auto()).unwrap();
        assert_eq!(m.data(), &[false, true, true, false]);
        let m = binarize(Pixels::U8(&[0, 255, 255, 0]), 2, 2, &auto()).unwrap();
        assert_eq!(m.data(), &[false, true, true, false]);
        let m = binarize(Pixels::U16(&[7, 7, 65535, 7]), 2, 2, &auto()).unwrap();
        assert_eq!(m.data(), &[false, false, true, false]);
        let m = binarize(Pixels::I32(&[-5, 3, -5, -5]), 2, 2, &auto()).unwrap();
        assert_eq!(m.data(), &[false, true, false, false]);
        let m = binarize(Pixels::I64(&[i64::MAX, i64::MAX - 1, 0, 0]), 2, 2, &auto());
        // three values: Otsu puts the two huge values together in the bright class.
        assert_eq!(m.unwrap().data(), &[true, true, false, false]);
        let m = binarize(Pixels::U32(&[4, 9, 9, 9]), 2, 2, &auto()).unwrap();
        assert_eq!(m.count(), 3);
        assert_eq!(m.width(), 2);
        assert_eq!(m.height(), 2);
        assert!(m.get(1, 0) && !m.get(0, 0) && !m.get(5, 5));
    }

    #[test]
    fn greyscale_otsu() {
        // Dark cluster around 20, bright cluster around 200, a gradient of noise.
        let mut v: Vec<u8> = Vec::new();
        for i in 0..50u8 {
            v.push(10 + i % 20);
            v.push(190 + i % 20);
        }
        let m = binarize(Pixels::U8(&v), 10, 10, &auto()).unwrap();
        for (i, &p) in v.iter().enumerate() {
            assert_eq!(m.data()[i], p > 100, "pixel {i} value {p}");
        }
        let f: Vec<f64> = v.iter().map(|&x| x as f64 / 100.0).collect();
        let m2 = binarize(Pixels::F64(&f), 10, 10, &auto()).unwrap();
        assert_eq!(m.data(), m2.data());
        let u: Vec<u16> = v.iter().map(|&x| x as u16 * 200).collect();
        let m3 = binarize(Pixels::U16(&u), 10, 10, &auto()).unwrap();
        assert_eq!(m.data(), m3.data());
        let u: Vec<i64> = v.iter().map(|&x| x as i64 - 1000).collect();
        let m4 = binarize(Pixels::I64(&u), 10, 10, &auto()).unwrap();
        assert_eq!(m.data(), m4.data());
    }

    #[test]
    fn floats() {
        let m = binarize(Pixels::F32(&[0.0, 1.0, 0.0, 0.0]), 2, 2, &auto()).unwrap();
        assert_eq!(m.data(), &[false, true, false, false]);
        let m = binarize(Pixels::F64(&[0.25, 0.75, 0.25, 0.25]), 2, 2, &auto()).unwrap();
        assert_eq!(m.data(), &[false, true, false, false]);
        // outside [0, 1]: Otsu, which for two values also picks the larger.
        let m = binarize(Pixels::F64(&[-3.0, 8.0, -3.0, 8.0]), 2, 2, &auto()).unwrap();
        assert_eq!(m.data(), &[false, true, false, true]);
        let e = binarize(Pixels::F64(&[0.0, 1.0, f64::NAN, 0.0]), 2, 2, &auto()).unwrap_err();
        assert!(
            matches!(&e, Error::InvalidInput(s) if s.contains("x=0, y=1")),
            "{e}"
        );
        let e = binarize(Pixels::F32(&[0.0, f32::INFINITY, 0.0, 0.0]), 2, 2, &auto()).unwrap_err();
        assert!(
            matches!(&e, Error::InvalidInput(s) if s.contains("x=1, y=0")),
            "{e}"
        );
        // with a threshold, inf is a value like any other; NaN is still rejected.
        let p = auto().with_threshold(0.5);
        let m = binarize(Pixels::F32(&[0.0, f32::INFINITY, 0.0, 0.0]), 2, 2, &p).unwrap();
        assert_eq!(m.count(), 1);
        assert!(binarize(Pixels::F32(&[0.0, f32::NAN, 1.0, 0.0]), 2, 2, &p).is_err());
    }

    #[test]
    fn label_threshold_invert() {
        let v: [i32; 6] = [0, 1, 2, 2, 1, 0];
        let m = binarize(Pixels::I32(&v), 3, 2, &auto().with_label(2)).unwrap();
        assert_eq!(m.data(), &[false, false, true, true, false, false]);
        let m = binarize(
            Pixels::I32(&v),
            3,
            2,
            &auto().with_label(1).with_invert(true),
        )
        .unwrap();
        assert_eq!(m.data(), &[true, false, true, true, false, true]);
        let m = binarize(Pixels::I32(&v), 3, 2, &auto().with_threshold(0.5)).unwrap();
        assert_eq!(m.data(), &[false, true, true, true, true, false]);
        let m = binarize(Pixels::U8(&[0, 255, 0, 0]), 2, 2, &auto().with_invert(true)).unwrap();
        assert_eq!(m.data(), &[true, false, true, true]);
        let m = binarize(Pixels::Bool(&[true, false]), 2, 1, &auto().with_label(0)).unwrap();
        assert_eq!(m.data(), &[false, true]);
        let e = binarize(Pixels::I32(&v), 3, 2, &auto().with_label(7)).unwrap_err();
        assert!(matches!(e, Error::EmptyMask));
        let e = binarize(Pixels::I32(&v), 3, 2, &auto().with_threshold(-1.0)).unwrap_err();
        assert!(matches!(e, Error::FullMask));
        let both = auto().with_threshold(1.0).with_label(1);
        assert!(matches!(
            binarize(Pixels::I32(&v), 3, 2, &both),
            Err(Error::InvalidParameter { name: "label", .. })
        ));
        let nan = auto().with_threshold(f64::NAN);
        assert!(matches!(
            binarize(Pixels::I32(&v), 3, 2, &nan),
            Err(Error::InvalidParameter {
                name: "threshold",
                ..
            })
        ));
    }

    #[test]
    fn size_and_constant_errors() {
        assert!(matches!(
            binarize(Pixels::U8(&[0, 1, 1]), 2, 2, &auto()),
            Err(Error::InvalidInput(_))
        ));
        assert!(matches!(
            binarize(Pixels::U8(&[]), 0, 0, &auto()),
            Err(Error::InvalidInput(_))
        ));
        assert!(matches!(
            binarize(Pixels::U8(&[0; 4]), usize::MAX, 2, &auto()),
            Err(Error::InvalidInput(_))
        ));
        assert!(Mask::new(2, 2, vec![true; 3]).is_err());
        assert!(Mask::new(0, 3, vec![]).is_err());
        assert!(matches!(
            binarize(Pixels::U8(&[0; 4]), 2, 2, &auto()),
            Err(Error::EmptyMask)
        ));
        assert!(matches!(
            binarize(Pixels::U8(&[9; 4]), 2, 2, &auto()),
            Err(Error::FullMask)
        ));
        assert!(matches!(
            binarize(Pixels::U8(&[0; 4]), 2, 2, &auto().with_invert(true)),
            Err(Error::FullMask)
        ));
        assert!(matches!(
            binarize(Pixels::Bool(&[false; 4]), 2, 2, &auto()),
            Err(Error::EmptyMask)
        ));
        assert!(matches!(
            binarize(Pixels::F64(&[1.0; 4]), 2, 2, &auto()),
            Err(Error::FullMask)
        ));
    }

    #[test]
    fn transparency_is_background() {
        // A black sprite (opaque) on a transparent background.
        let vals = [0u8, 0, 0, 0];
        let tr = vec![true, false, false, true];
        let fg = with_alpha(&vals, 2, tr.clone(), &auto()).unwrap();
        assert_eq!(fg, vec![false, true, true, false]);
        // white-on-black with some transparent pixels: transparent stays background.
        let vals = [255u8, 255, 0, 255];
        let fg = with_alpha(&vals, 2, vec![true, false, false, false], &auto()).unwrap();
        assert_eq!(fg, vec![false, true, false, true]);
        let inv = with_alpha(
            &vals,
            2,
            vec![true, false, false, false],
            &auto().with_invert(true),
        );
        assert_eq!(inv.unwrap(), vec![false, false, true, false]);
    }

    fn mask_from(rows: &[&str]) -> Mask {
        let w = rows[0].len();
        let data = rows
            .iter()
            .flat_map(|r| r.bytes().map(|b| b == b'#'))
            .collect();
        Mask::new(w, rows.len(), data).unwrap()
    }

    #[test]
    fn largest_component_drops_specks_and_fills_holes() {
        let m = mask_from(&[
            "#.........#",
            "..#######..",
            "..#.....#.#",
            "..#..#..#.#",
            "..#.....#..",
            "..#######..",
        ]);
        let c = largest_component(&m).unwrap();
        assert_eq!(c.dropped, vec![2, 1, 1, 1]);
        // the 5x3 hole (the speck inside it included) is filled
        assert_eq!(c.holes_filled, 15);
        assert_eq!(c.mask.count(), 35);
        assert!(c.mask.get(3, 2) && c.mask.get(5, 3) && !c.mask.get(0, 0) && !c.mask.get(10, 2));
    }

    #[test]
    fn largest_component_matches_reference() {
        let mut rng = crate::rng::SplitMix64::new(0x1234_5678);
        let mut next = || rng.next_u64();
        for trial in 0..300 {
            let w = 1 + (next() % 40) as usize;
            let h = 1 + (next() % 40) as usize;
            // densities from sparse specks to nearly full, so holes and ties both occur
            let p = (trial % 10) as u64 * 10 + 5;
            let data: Vec<bool> = (0..w * h).map(|_| next() % 100 < p).collect();
            let m = Mask::new(w, h, data).unwrap();
            match (largest_component(&m), largest_component_reference(&m)) {
                (Ok(a), Ok(b)) => {
                    assert_eq!(a.mask.data(), b.mask.data(), "trial {trial}");
                    assert_eq!(a.dropped, b.dropped, "trial {trial}");
                    assert_eq!(a.holes_filled, b.holes_filled, "trial {trial}");
                }
                (a, b) => assert_eq!(a.is_err(), b.is_err(), "trial {trial}"),
            }
        }
    }

    #[test]
    fn auto_rule_matches_reference() {
        let mut rng = crate::rng::SplitMix64::new(0x9876_5432);
        let mut next = || rng.next_u64();
        fn same<T: Sample>(v: &[T]) -> bool {
            let (a, b) = (auto_rule(v), auto_rule_reference(v));
            match (a, b) {
                (Some(a), Some(b)) => {
                    apply(v, None, &a, false) == apply(v, None, &b, false)
                        && apply(v, None, &a, true) == apply(v, None, &b, true)
                }
                (a, b) => a.is_none() && b.is_none(),
            }
        }
        assert!(same::<u8>(&[]));
        for trial in 0..400 {
            let n = 1 + (next() % 3000) as usize;
            let k = 1 + (next() % 4); // number of distinct values
            let vals: Vec<u64> = (0..k).map(|_| next()).collect();
            let pick: Vec<usize> = (0..n)
                .map(|_| {
                    // long constant stretches, so the first other value may come late
                    if next() % 50 == 0 {
                        (next() % k) as usize
                    } else {
                        0
                    }
                })
                .collect();
            let u: Vec<u8> = pick.iter().map(|&i| vals[i] as u8).collect();
            let b: Vec<bool> = pick.iter().map(|&i| vals[i] % 2 == 1).collect();
            let i: Vec<i64> = pick.iter().map(|&i| vals[i] as i64).collect();
            let f: Vec<f64> = pick
                .iter()
                .map(|&i| {
                    if trial % 2 == 0 {
                        (vals[i] % 1000) as f64 / 999.0
                    } else {
                        (vals[i] % 1000) as f64 - 500.0
                    }
                })
                .collect();
            let g: Vec<f32> = f.iter().map(|&x| x as f32).collect();
            assert!(same(&u) && same(&b) && same(&i), "trial {trial}");
            assert!(same(&f) && same(&g), "trial {trial}");
        }
    }

    #[test]
    fn largest_component_matches_reference_on_blobs() {
        // wide masks of rectangles: long runs exercise the block scans of `runs`
        let mut rng = crate::rng::SplitMix64::new(0x5555_1234);
        let mut next = || rng.next_u64();
        for trial in 0..60 {
            let w = 1 + (next() % 200) as usize;
            let h = 1 + (next() % 60) as usize;
            let mut data = vec![trial % 7 == 0; w * h];
            for _ in 0..(next() % 12) {
                let (x0, y0) = ((next() % w as u64) as usize, (next() % h as u64) as usize);
                let (x1, y1) = (
                    (x0 + (next() % 120) as usize).min(w),
                    (y0 + (next() % 30) as usize).min(h),
                );
                let v = next() % 3 != 0;
                for y in y0..y1 {
                    data[y * w + x0..y * w + x1].fill(v);
                }
            }
            let m = Mask::new(w, h, data).unwrap();
            match (largest_component(&m), largest_component_reference(&m)) {
                (Ok(a), Ok(b)) => {
                    assert_eq!(a.mask.data(), b.mask.data(), "trial {trial}");
                    assert_eq!(a.dropped, b.dropped, "trial {trial}");
                    assert_eq!(a.holes_filled, b.holes_filled, "trial {trial}");
                }
                (a, b) => assert_eq!(a.is_err(), b.is_err(), "trial {trial}"),
            }
        }
    }

    #[test]
    fn diagonal_bridge_is_connected_and_ties_pick_first() {
        let m = mask_from(&["##...", "##...", "..###", "..###"]);
        let c = largest_component(&m).unwrap();
        assert_eq!(c.mask.count(), 10);
        assert!(c.dropped.is_empty());
        let m = mask_from(&["##..", "....", "..##"]);
        let c = largest_component(&m).unwrap();
        assert!(c.mask.get(0, 0) && !c.mask.get(2, 2));
        assert_eq!(c.dropped, vec![2]);
        // A one-pixel diagonal gap does not let the background out (4-connected background).
        let m = mask_from(&[".#.", "#.#", ".#."]);
        let c = largest_component(&m).unwrap();
        assert_eq!((c.mask.count(), c.holes_filled), (5, 1));
        let m = mask_from(&["###", "#.#", "###"]);
        assert_eq!(largest_component(&m).unwrap().holes_filled, 1);
        assert!(matches!(
            largest_component(&mask_from(&["..."])),
            Err(Error::EmptyMask)
        ));
    }
}
