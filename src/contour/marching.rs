//! Marching squares, written once: the curves where a grid of inside/outside nodes changes, as
//! loops of grid edges.
//!
//! The one tracer behind the three places that follow a boundary across a grid: the outline of a
//! mask ([`super::trace_boundary`]), the zero level set of the synthetic shapes' implicit
//! functions (`synthetic::implicit::trace_largest_loop`) and the test helper
//! `testutil::marching`. Each caller brings its inside test, its rule for saddle cells and its
//! crossing point on an edge ([`Grid::ends`] gives the edge's two nodes); the walk through the
//! cells, the edge numbering, the order of the loops and where each starts are this module's.
//!
//! # The grid
//! Nodes `(i, j)` with `i < nx`, `j < ny`, node id `j * nx + i`. Edge ids: `2 * node` for the
//! edge from `(i, j)` to `(i + 1, j)`, `2 * node + 1` for the edge from `(i, j)` to `(i, j + 1)`.
//! Cell `(i, j)` (`i < nx - 1`, `j < ny - 1`) has the corners 0 = `(i, j)`, 1 = `(i + 1, j)`,
//! 2 = `(i + 1, j + 1)`, 3 = `(i, j + 1)`, and side `k` runs from corner `k` to corner `k + 1`
//! (mod 4).
//!
//! # The walk
//! The curve arrives in a cell by a side that runs from an inside corner to an outside one and
//! leaves by a side that runs from an outside corner to an inside one. With two crossed sides
//! that pairing is the only one; in a saddle cell (corners alternate) the caller decides whether
//! the two inside corners are joined (the curve cuts off each outside corner) or not (it cuts off
//! each inside corner). Across the side it leaves by, the neighbouring cell runs that side the
//! other way, so the curve arrives there. Inside is always on the left of the walk in `(x, y) =
//! (i, j)` coordinates: the loop around an inside region has positive
//! [`signed_area`](crate::geometry::signed_area), the loop around a hole negative.

/// A node `(i, j)`.
pub(crate) type Node = (usize, usize);

/// A grid edge id (see the [module docs](self)).
pub(crate) type Edge = usize;

const NONE: u32 = u32::MAX;

/// A grid of `nx` × `ny` nodes with an inside test and a saddle rule.
pub(crate) struct Grid<I, S> {
    nx: usize,
    ny: usize,
    inside: I,
    joins_inside: S,
}

impl<I, S> Grid<I, S>
where
    I: Fn(usize, usize) -> bool,
    S: Fn(usize, usize) -> bool,
{
    /// `inside(i, j)` tells whether node `(i, j)` is inside; `joins_inside(i, j)`, asked only for
    /// saddle cells `(i, j)`, whether the cell's two inside corners are connected. Grids with
    /// fewer than 2 nodes along a side have no cell.
    pub(crate) fn new(nx: usize, ny: usize, inside: I, joins_inside: S) -> Self {
        Grid {
            nx,
            ny,
            inside,
            joins_inside,
        }
    }

    /// The two nodes of edge `e`, the one with the smaller id first.
    pub(crate) fn ends(&self, e: Edge) -> (Node, Node) {
        let (i, j) = ((e / 2) % self.nx, (e / 2) / self.nx);
        if e % 2 == 0 {
            ((i, j), (i + 1, j))
        } else {
            ((i, j), (i, j + 1))
        }
    }

    /// The edge from node `(i, j)` to `(i, j + 1)`.
    pub(crate) fn vertical(&self, i: usize, j: usize) -> Edge {
        2 * (j * self.nx + i) + 1
    }

    /// The edge id of side `k` of cell `(i, j)`.
    fn side(&self, i: usize, j: usize, k: usize) -> Edge {
        let k0 = j * self.nx + i;
        match k {
            0 => 2 * k0,
            1 => 2 * (k0 + 1) + 1,
            2 => 2 * (k0 + self.nx),
            _ => 2 * k0 + 1,
        }
    }

    /// For each side of cell `(i, j)` the curve arrives by, the side it leaves by.
    fn exits(&self, i: usize, j: usize) -> [Option<usize>; 4] {
        let c = [
            (self.inside)(i, j),
            (self.inside)(i + 1, j),
            (self.inside)(i + 1, j + 1),
            (self.inside)(i, j + 1),
        ];
        let arrives = |k: usize| c[k] && !c[(k + 1) % 4];
        let leaves = |k: usize| !c[k] && c[(k + 1) % 4];
        let mut out = [None; 4];
        let crossed = (0..4).filter(|&k| c[k] != c[(k + 1) % 4]).count();
        if crossed == 4 {
            // Joined inside corners: cut off the outside corner k + 1 between sides k and k + 1;
            // otherwise cut off the inside corner k between sides k - 1 and k.
            let turn = if (self.joins_inside)(i, j) { 1 } else { 3 };
            for k in (0..4).filter(|&k| arrives(k)) {
                out[k] = Some((k + turn) % 4);
            }
        } else if crossed == 2 {
            if let (Some(a), Some(l)) = ((0..4).find(|&k| arrives(k)), (0..4).find(|&k| leaves(k)))
            {
                out[a] = Some(l);
            }
        }
        out
    }

    /// Every curve, each as the edges it crosses in walking order, starting at its smallest edge
    /// id; the curves in increasing order of those ids.
    ///
    /// The curves are closed when the border nodes are outside (callers pad the grid or force
    /// its border outside). A curve that runs into the border is returned as walked from its
    /// smallest unvisited edge up to where it leaves the grid, possibly in pieces.
    ///
    /// # Runtime
    /// O(nx × ny), with a table of 2 × nx × ny edges.
    pub(crate) fn loops(&self) -> Vec<Vec<Edge>> {
        if self.nx < 2 || self.ny < 2 {
            return Vec::new();
        }
        let mut next = vec![NONE; 2 * self.nx * self.ny];
        for j in 0..self.ny - 1 {
            for i in 0..self.nx - 1 {
                for (k, exit) in self.exits(i, j).into_iter().enumerate() {
                    if let Some(l) = exit {
                        next[self.side(i, j, k)] = self.side(i, j, l) as u32;
                    }
                }
            }
        }
        let mut visited = vec![false; next.len()];
        let mut out = Vec::new();
        for start in 0..next.len() {
            if next[start] == NONE || visited[start] {
                continue;
            }
            let mut lp = Vec::new();
            let mut e = start;
            while !visited[e] {
                visited[e] = true;
                lp.push(e);
                match next[e] {
                    NONE => break,
                    n => e = n as usize,
                }
            }
            out.push(lp);
        }
        out
    }

    /// The closed curve through edge `start`, as the edges it crosses in walking order from
    /// `start`, cell by cell (no table: O(length of the curve)). `None` when `start` is not
    /// crossed or the curve runs into the grid's border.
    pub(crate) fn follow(&self, start: Edge) -> Option<Vec<Edge>> {
        let ((i, j), (i1, j1)) = self.ends(start);
        let (a, b) = ((self.inside)(i, j), (self.inside)(i1, j1));
        if a == b {
            return None;
        }
        // The cell where `start` runs from its inside node to its outside node, and its side.
        let (mut cell, mut side) = match (start % 2 == 0, a) {
            (true, true) => ((i, j), 0),
            (true, false) => ((i, j.checked_sub(1)?), 2),
            (false, true) => ((i.checked_sub(1)?, j), 1),
            (false, false) => ((i, j), 3),
        };
        let mut out = vec![start];
        loop {
            let (ci, cj) = cell;
            if ci + 1 >= self.nx || cj + 1 >= self.ny {
                return None;
            }
            let exit = self.exits(ci, cj)[side]?;
            let e = self.side(ci, cj, exit);
            if e == start {
                return Some(out);
            }
            if out.len() >= 2 * self.nx * self.ny {
                return None;
            }
            out.push(e);
            cell = match exit {
                0 => (ci, cj.checked_sub(1)?),
                1 => (ci + 1, cj),
                2 => (ci, cj + 1),
                _ => (ci.checked_sub(1)?, cj),
            };
            side = (exit + 2) % 4;
        }
    }
}
