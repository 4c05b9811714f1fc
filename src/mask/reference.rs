//! Test oracles of the mask stage: the original implementations of the automatic rule and of
//! the largest component, kept to check the fast ones against. Each shares with the code it
//! checks the part it does not check ([`decide`], [`pick_largest`]).

use crate::error::Result;

use super::component::pick_largest;
use super::threshold::{decide, Rule, Sample};
use super::{Component, Mask};

/// The original automatic rule, kept to check [`auto_rule`] against.
pub(super) fn auto_rule_reference<T: Sample>(vals: &[T]) -> Option<Rule<T>> {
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
    Some(decide(vals, a, b, many, || unit))
}

/// The original two-flood-fill implementation, kept to check [`largest_component`] against.
pub(super) fn largest_component_reference(mask: &Mask) -> Result<Component> {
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
    let (best, dropped) = pick_largest(&sizes)?;
    let keep = best as u32 + 1;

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
