//! Small graph helpers shared by the stages: union-find over parent arrays and the CSR
//! (compressed sparse row) adjacency of an edge list.
//!
//! Union-find comes in two forms, kept apart because they are written differently (the results
//! do not depend on the compression, only the parent arrays in between do): [`find`] on `usize`
//! parents with path halving (the medial axis), [`find_u32`] on `u32` parents with path
//! splitting (the run-length components of a mask, where the array is one entry per run). Both
//! unions make the smaller root the parent, so the roots are deterministic.

/// Root of `x` in the forest `parent` (path halving: every node on the way is pointed at its
/// grandparent).
pub(crate) fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// Joins the sets of `a` and `b`: the larger root is pointed at the smaller one.
pub(crate) fn union(parent: &mut [usize], a: usize, b: usize) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        parent[ra.max(rb)] = ra.min(rb);
    }
}

/// Root of `i` in the forest `parent` of `u32` indices (path splitting: every node on the way is
/// pointed at its grandparent, and the walk goes on from its old parent).
pub(crate) fn find_u32(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let p = parent[i as usize];
        parent[i as usize] = parent[p as usize];
        i = p;
    }
    i
}

/// Joins the sets of `a` and `b` (`u32` indices): the smaller root becomes the parent, so the
/// result is deterministic.
pub(crate) fn union_u32(parent: &mut [u32], a: u32, b: u32) {
    let (a, b) = (find_u32(parent, a), find_u32(parent, b));
    if a != b {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        parent[hi as usize] = lo;
    }
}

/// CSR adjacency of an undirected edge list over `0..n` vertices: the slots of vertex `v` are
/// `start[v]..start[v + 1]`, each `(neighbour, edge index)`, in edge order (for an edge `[a, b]`
/// the slot of `a` is filled before the slot of `b`).
pub(crate) struct Csr {
    /// Offsets, `n + 1` of them.
    pub(crate) start: Vec<usize>,
    /// `(neighbour, edge index)` per slot.
    pub(crate) adj: Vec<(usize, usize)>,
}

impl Csr {
    /// The adjacency of `edges` over `n` vertices.
    pub(crate) fn new(n: usize, edges: &[[usize; 2]]) -> Csr {
        let mut start = vec![0usize; n + 1];
        for &[a, b] in edges {
            start[a + 1] += 1;
            start[b + 1] += 1;
        }
        for v in 0..n {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut adj = vec![(0usize, 0usize); start[n]];
        for (k, &[a, b]) in edges.iter().enumerate() {
            adj[fill[a]] = (b, k);
            fill[a] += 1;
            adj[fill[b]] = (a, k);
            fill[b] += 1;
        }
        Csr { start, adj }
    }

    /// Number of edge ends at `v`.
    #[inline]
    pub(crate) fn degree(&self, v: usize) -> usize {
        self.start[v + 1] - self.start[v]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn union_find_both_forms() {
        let mut p: Vec<usize> = (0..6).collect();
        let mut q: Vec<u32> = (0..6).collect();
        for (a, b) in [(5, 3), (3, 1), (4, 2)] {
            union(&mut p, a, b);
            union_u32(&mut q, a as u32, b as u32);
        }
        for v in 0..6 {
            assert_eq!(find(&mut p, v), find_u32(&mut q, v as u32) as usize);
        }
        assert_eq!(find(&mut p, 5), 1);
        assert_eq!(find(&mut p, 4), 2);
    }

    #[test]
    fn csr_slots_in_edge_order() {
        let g = Csr::new(4, &[[0, 1], [1, 2], [1, 3]]);
        assert_eq!(g.degree(1), 3);
        let s = g.start[1];
        assert_eq!(&g.adj[s..s + 3], &[(0, 0), (2, 1), (3, 2)]);
    }
}
