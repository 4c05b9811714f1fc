//! Dense linear assignment (Jonker & Volgenant, LAPJV).
//!
//! What a user needs to know is on [`lapjv`] (the stage is used through the crate root).

use crate::error::{Error, Result};

/// An optimal assignment returned by [`lapjv`].
#[derive(Clone, Debug, PartialEq)]
pub struct Assignment {
    /// For each row, its column (`None` only for surplus rows of a matrix with more rows than
    /// columns).
    pub row_to_col: Vec<Option<usize>>,
    /// For each column, its row (`None` only for surplus columns).
    pub col_to_row: Vec<Option<usize>>,
    /// Sum of the costs of the assigned entries.
    pub total: f64,
}

impl Assignment {
    /// The assigned `(row, col)` pairs in increasing row order.
    pub fn pairs(&self) -> Vec<[usize; 2]> {
        self.row_to_col
            .iter()
            .enumerate()
            .filter_map(|(r, c)| c.map(|c| [r, c]))
            .collect()
    }
}

/// Minimum-cost assignment of `min(rows, cols)` pairs in a row-major `rows × cols` cost matrix:
/// every row is assigned a distinct column when `rows <= cols`, every column a distinct row
/// otherwise. `+inf` entries are forbidden pairs. Costs may be negative. See the module docs for
/// how ties are broken.
///
/// # Errors
/// [`Error::InvalidInput`] when `cost.len() != rows * cols` or an entry is NaN or `-inf` (naming
/// its row and column); [`Error::Infeasible`] when no assignment avoiding every `+inf` entry
/// exists. A matrix with no rows or no columns gives the empty assignment.
///
/// # Runtime
/// O(k² · l) for k = min(rows, cols) and l = max(rows, cols) in the worst case (k Dijkstra
/// searches over l columns, each step O(l)); O(k · l) memory when the matrix is transposed, O(l)
/// otherwise.
///
/// Dense linear assignment: the shortest augmenting path form of Jonker & Volgenant (LAPJV) as
/// described by Crouse, *On implementing 2D rectangular assignment algorithms* (IEEE TAES 2016),
/// the algorithm behind `scipy.optimize.linear_sum_assignment`.
///
/// Why it is written here rather than taken from a crate: the `lapjv` crate is square-only, takes
/// an `ndarray` matrix and has no notion of forbidden (+inf) entries; `pathfinding`'s
/// `kuhn_munkres` needs a weight type with `Ord` (so not `f64`) and maximises. Matching needs f64
/// costs, rectangular matrices, +inf as "forbidden", clear errors on NaN, and deterministic ties
/// (ideally scipy's, so that the Python tests can compare against it) — about 150 lines.
///
/// Tie rule (deterministic, the same as scipy's): rows are inserted in increasing index order (for
/// a matrix with more rows than columns, the transpose is solved, so "rows" are the columns); each
/// insertion runs a Dijkstra search over the columns, scanning the not-yet-reached columns in the
/// order of an array that starts as `cols-1, ..., 1, 0` and from which reached columns are removed
/// by swapping in the last entry; among columns at equal tentative distance the first in that scan
/// wins, except that a free column beats an assigned one. A constant matrix thus gives the identity.
pub fn lapjv(cost: &[f64], rows: usize, cols: usize) -> Result<Assignment> {
    if rows.checked_mul(cols) != Some(cost.len()) {
        return Err(Error::InvalidInput(format!(
            "cost matrix has {} entries, expected {rows} x {cols}",
            cost.len()
        )));
    }
    if let Some(k) = cost
        .iter()
        .position(|c| c.is_nan() || *c == f64::NEG_INFINITY)
    {
        return Err(Error::InvalidInput(format!(
            "cost at row {}, column {} is {}",
            k / cols,
            k % cols,
            cost[k]
        )));
    }
    let mut row_to_col = vec![None; rows];
    let mut col_to_row = vec![None; cols];
    if rows == 0 || cols == 0 {
        return Ok(Assignment {
            row_to_col,
            col_to_row,
            total: 0.0,
        });
    }
    let transpose = cols < rows;
    let transposed;
    let (c, nr, nc) = if transpose {
        let mut t = vec![0.0; rows * cols];
        for i in 0..rows {
            for j in 0..cols {
                t[j * rows + i] = cost[i * cols + j];
            }
        }
        transposed = t;
        (&transposed[..], cols, rows)
    } else {
        (cost, rows, cols)
    };
    let col4row = solve_wide(c, nr, nc)?;
    let mut total = 0.0;
    for (i, &j) in col4row.iter().enumerate() {
        let (r, cc) = if transpose { (j, i) } else { (i, j) };
        row_to_col[r] = Some(cc);
        col_to_row[cc] = Some(r);
        total += cost[r * cols + cc];
    }
    Ok(Assignment {
        row_to_col,
        col_to_row,
        total,
    })
}

/// Solves `nr <= nc`; returns the column of each row.
fn solve_wide(cost: &[f64], nr: usize, nc: usize) -> Result<Vec<usize>> {
    const NONE: usize = usize::MAX;
    let mut u = vec![0.0; nr];
    let mut v = vec![0.0; nc];
    let mut shortest = vec![f64::INFINITY; nc];
    let mut path = vec![NONE; nc];
    let mut col4row = vec![NONE; nr];
    let mut row4col = vec![NONE; nc];
    let mut in_sr = vec![false; nr];
    let mut in_sc = vec![false; nc];
    let mut remaining: Vec<usize> = Vec::with_capacity(nc);

    for cur_row in 0..nr {
        // Dijkstra from cur_row over reduced costs until a free column is reached.
        remaining.clear();
        remaining.extend((0..nc).rev());
        in_sr.iter_mut().for_each(|x| *x = false);
        in_sc.iter_mut().for_each(|x| *x = false);
        shortest.iter_mut().for_each(|x| *x = f64::INFINITY);
        let mut min_val = 0.0;
        let mut i = cur_row;
        let sink = loop {
            in_sr[i] = true;
            let row = &cost[i * nc..(i + 1) * nc];
            let mut best = NONE;
            let mut lowest = f64::INFINITY;
            for (it, &j) in remaining.iter().enumerate() {
                let r = min_val + row[j] - u[i] - v[j];
                if r < shortest[j] {
                    path[j] = i;
                    shortest[j] = r;
                }
                if shortest[j] < lowest || (shortest[j] == lowest && row4col[j] == NONE) {
                    lowest = shortest[j];
                    best = it;
                }
            }
            min_val = lowest;
            if best == NONE || min_val == f64::INFINITY {
                return Err(Error::Infeasible(format!(
                    "no feasible assignment: row {cur_row} cannot be assigned without a forbidden (+inf) entry"
                )));
            }
            let j = remaining.swap_remove(best);
            in_sc[j] = true;
            if row4col[j] == NONE {
                break j;
            }
            i = row4col[j];
        };

        // Dual update.
        u[cur_row] += min_val;
        for (r, &seen) in in_sr.iter().enumerate() {
            if seen && r != cur_row {
                u[r] += min_val - shortest[col4row[r]];
            }
        }
        for (j, &seen) in in_sc.iter().enumerate() {
            if seen {
                v[j] -= min_val - shortest[j];
            }
        }

        // Augment along the path back to cur_row.
        let mut j = sink;
        loop {
            let r = path[j];
            row4col[j] = r;
            std::mem::swap(&mut col4row[r], &mut j);
            if r == cur_row {
                break;
            }
        }
    }
    Ok(col4row)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    use crate::rng::SplitMix64;

    /// Minimum over all injective maps of the smaller side into the larger (None if all infinite).
    fn brute(cost: &[f64], rows: usize, cols: usize) -> Option<f64> {
        fn rec(
            cost: &[f64],
            rows: usize,
            cols: usize,
            i: usize,
            used: &mut Vec<bool>,
            acc: f64,
            best: &mut Option<f64>,
        ) {
            let small = rows.min(cols);
            if i == small {
                if acc.is_finite() && best.is_none_or(|b| acc < b) {
                    *best = Some(acc);
                }
                return;
            }
            for j in 0..rows.max(cols) {
                if !used[j] {
                    let c = if rows <= cols {
                        cost[i * cols + j]
                    } else {
                        cost[j * cols + i]
                    };
                    if c.is_finite() {
                        used[j] = true;
                        rec(cost, rows, cols, i + 1, used, acc + c, best);
                        used[j] = false;
                    }
                }
            }
        }
        let mut best = None;
        rec(
            cost,
            rows,
            cols,
            0,
            &mut vec![false; rows.max(cols)],
            0.0,
            &mut best,
        );
        best
    }

    fn check(cost: &[f64], rows: usize, cols: usize) {
        let want = brute(cost, rows, cols);
        match lapjv(cost, rows, cols) {
            Ok(a) => {
                let w = want.expect("lapjv found an assignment brute force did not");
                assert!(
                    (a.total - w).abs() <= 1e-9 * (1.0 + w.abs()),
                    "{rows}x{cols}: {} vs {w}",
                    a.total
                );
                // Structure: min(rows, cols) pairs, consistent maps, finite entries, total.
                let pairs = a.pairs();
                assert_eq!(pairs.len(), rows.min(cols));
                let mut s = 0.0;
                for [r, c] in pairs {
                    assert_eq!(a.col_to_row[c], Some(r));
                    assert!(cost[r * cols + c].is_finite());
                    s += cost[r * cols + c];
                }
                assert!((s - a.total).abs() < 1e-12);
                assert_eq!(a.col_to_row.iter().flatten().count(), rows.min(cols));
            }
            Err(e) => {
                assert!(
                    want.is_none(),
                    "{rows}x{cols}: {e} but brute force found {want:?}"
                );
                assert!(matches!(e, Error::Infeasible(_)));
            }
        }
    }

    #[test]
    fn brute_force_random_real_costs() {
        let mut rng = SplitMix64::new(1);
        for rows in 1..=7 {
            for cols in 1..=7 {
                for _ in 0..6 {
                    let cost: Vec<f64> = (0..rows * cols)
                        .map(|_| rng.next_f64() * 10.0 - 3.0)
                        .collect();
                    check(&cost, rows, cols);
                }
            }
        }
    }

    #[test]
    fn brute_force_integer_ties_and_inf() {
        let mut rng = SplitMix64::new(42);
        for rows in 1..=7 {
            for cols in 1..=7 {
                for trial in 0..8 {
                    let p_inf = [0, 10, 30, 60][trial % 4];
                    let cost: Vec<f64> = (0..rows * cols)
                        .map(|_| {
                            if (rng.below(100) as usize) < p_inf {
                                f64::INFINITY
                            } else {
                                rng.below(4) as f64
                            }
                        })
                        .collect();
                    check(&cost, rows, cols);
                }
            }
        }
    }

    #[test]
    fn deterministic_and_constant_matrix_gives_identity() {
        let a = lapjv(&[1.0; 16], 4, 4).unwrap();
        assert_eq!(a.pairs(), vec![[0, 0], [1, 1], [2, 2], [3, 3]]);
        let a = lapjv(&[0.0; 12], 3, 4).unwrap();
        assert_eq!(a.pairs(), vec![[0, 0], [1, 1], [2, 2]]);
        assert_eq!(a.col_to_row[3], None);
        let a = lapjv(&[0.0; 12], 4, 3).unwrap();
        assert_eq!(a.pairs(), vec![[0, 0], [1, 1], [2, 2]]);
        assert_eq!(a.row_to_col[3], None);
        let mut rng = SplitMix64::new(9);
        let cost: Vec<f64> = (0..30).map(|_| rng.below(3) as f64).collect();
        assert_eq!(lapjv(&cost, 5, 6).unwrap(), lapjv(&cost, 5, 6).unwrap());
    }

    #[test]
    fn hand_case() {
        // Classic 3x3: optimum 0->1, 1->0, 2->2 with cost 1 + 2 + 2 = 5.
        let c = [4.0, 1.0, 3.0, 2.0, 0.0, 5.0, 3.0, 2.0, 2.0];
        let a = lapjv(&c, 3, 3).unwrap();
        assert_eq!(a.row_to_col, vec![Some(1), Some(0), Some(2)]);
        assert!((a.total - 5.0).abs() < 1e-12);
    }

    #[test]
    fn empty_and_errors() {
        let a = lapjv(&[], 0, 5).unwrap();
        assert_eq!(a.col_to_row, vec![None; 5]);
        assert!(a.row_to_col.is_empty() && a.total == 0.0);
        let a = lapjv(&[], 3, 0).unwrap();
        assert_eq!(a.row_to_col, vec![None; 3]);
        assert!(matches!(
            lapjv(&[1.0; 5], 2, 3),
            Err(Error::InvalidInput(_))
        ));
        let e = lapjv(&[0.0, 1.0, f64::NAN, 2.0], 2, 2).unwrap_err();
        assert!(e.to_string().contains("row 1, column 0"), "{e}");
        let e = lapjv(&[0.0, f64::NEG_INFINITY, 1.0, 2.0], 2, 2).unwrap_err();
        assert!(e.to_string().contains("row 0, column 1"), "{e}");
        let inf = f64::INFINITY;
        let e = lapjv(&[1.0, inf, 2.0, inf], 2, 2).unwrap_err();
        assert!(e.to_string().contains("no feasible assignment"), "{e}");
        // All-infinite surplus rows are fine when the columns can still be covered.
        let a = lapjv(&[inf, inf, 1.0, 2.0, 3.0, 1.0], 3, 2).unwrap();
        assert_eq!(a.col_to_row, vec![Some(1), Some(2)]);
        assert!((a.total - 2.0).abs() < 1e-12);
    }

    #[test]
    fn larger_random_is_consistent_with_transpose() {
        let mut rng = SplitMix64::new(5);
        let (r, c) = (40, 57);
        let cost: Vec<f64> = (0..r * c).map(|_| rng.next_f64()).collect();
        let mut t = vec![0.0; r * c];
        for i in 0..r {
            for j in 0..c {
                t[j * r + i] = cost[i * c + j];
            }
        }
        let a = lapjv(&cost, r, c).unwrap();
        let b = lapjv(&t, c, r).unwrap();
        assert!((a.total - b.total).abs() < 1e-9);
        // Generic costs: the optimum is unique, so the assignments agree.
        assert_eq!(a.row_to_col, b.col_to_row);
    }
}
