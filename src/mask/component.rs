//! The largest 8-connected component of a mask with its holes filled, by run-length union-find.

use crate::error::{Error, Result};
use crate::graph::{find_u32, union_u32};

use super::Mask;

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
    let (best, dropped) = pick_largest(&sizes)?;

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

/// The largest of the components with pixel counts `sizes` (ties: the first) and the counts of
/// the others, largest first. Shared by [`largest_component`] and its test oracle.
///
/// # Errors
/// [`Error::EmptyMask`] when there are no components.
pub(super) fn pick_largest(sizes: &[usize]) -> Result<(usize, Vec<usize>)> {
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
    Ok((best, dropped))
}
