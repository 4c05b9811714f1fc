//! Pixel values to foreground: the pixel types, the automatic rule (two values or Otsu's
//! threshold) and its application.

use crate::error::{Error, Result};

use super::MaskParams;

/// A pixel type: comparisons in its own type, statistics in f64.
pub(super) trait Sample: Copy + PartialOrd {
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
int_sample!(u64, None);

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
pub(super) enum Rule<T> {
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
pub(super) fn foreground<T: Sample>(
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
pub(super) fn map_pixels<T: Sample>(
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
pub(super) fn apply<T: Sample>(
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

pub(super) fn with_alpha<T: Sample>(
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
pub(super) fn auto_rule<T: Sample>(vals: &[T]) -> Option<Rule<T>> {
    let &a = vals.first()?;
    let Some(k) = vals.iter().position(|&v| v != a) else {
        return Some(Rule::Constant(!a.is_zero()));
    };
    let b = vals[k];
    let many = vals[k..]
        .chunks(1024)
        .any(|c| c.iter().fold(false, |acc, &v| acc | ((v != a) & (v != b))));
    let unit = |v: T| (0.0..=1.0).contains(&v.f());
    Some(decide(vals, a, b, many, || unit(a) && unit(b)))
}

/// The rule once the first value `a`, the first other value `b` and whether any value is
/// neither (`many`) are known: with two values, integer pixels or `unit()` (all values in
/// `[0, 1]`, asked only then) give "at least the larger"; otherwise Otsu's threshold. Shared by
/// [`auto_rule`] and its test oracle, which find `a`, `b` and `many` differently.
pub(super) fn decide<T: Sample>(
    vals: &[T],
    a: T,
    b: T,
    many: bool,
    unit: impl FnOnce() -> bool,
) -> Rule<T> {
    if !many && (T::INTEGER || unit()) {
        return Rule::AtLeast(if a > b { a } else { b });
    }
    Rule::Above(otsu(vals))
}

/// Otsu's threshold on the exact distinct values: the largest value of the background class.
pub(super) fn otsu<T: Sample>(vals: &[T]) -> T {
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
