//! Topology of a pruned axis: endings with their tangent points, open ends, junctions and
//! branches.

use super::MedialAxis;
use crate::graph::Csr;

/// Fills endings, tangents, open ends, junctions and branches from vertices and edges.
pub(super) fn classify(axis: &mut MedialAxis, left: &[usize], hull: &[bool], interior: bool) {
    let nv = axis.vertices.len();
    // CSR adjacency: (neighbour, edge index).
    let g = Csr::new(nv, &axis.edges);
    let (start, adj) = (&g.start, &g.adj);
    let deg = |v: usize| g.degree(v);
    for v in 0..nv {
        match deg(v) {
            1 => {
                if !interior && hull[v] {
                    axis.open_ends.push(v);
                    continue;
                }
                let k = adj[start[v]].1;
                let [a, b] = axis.generators[k];
                // Interior: the region left of a->b is bounded by the contour from b forward to
                // a; exterior: from a forward to b.
                let on_left = left[k] == v;
                let t = if on_left == interior { [b, a] } else { [a, b] };
                axis.endings.push(v);
                axis.tangents.push(t);
            }
            d if d >= 3 => axis.junctions.push(v),
            _ => {}
        }
    }
    // Branches.
    let mut edge_used = vec![false; axis.edges.len()];
    let walk = |from: usize, first: usize, edge_used: &mut Vec<bool>| -> Vec<usize> {
        let mut path = vec![from];
        let (mut prev_edge, mut cur) = (adj[first].1, adj[first].0);
        edge_used[prev_edge] = true;
        path.push(cur);
        while deg(cur) == 2 && cur != from {
            let (n0, e0) = adj[start[cur]];
            let (n1, e1) = adj[start[cur] + 1];
            let (nx, ex) = if e0 == prev_edge { (n1, e1) } else { (n0, e0) };
            if edge_used[ex] {
                break;
            }
            edge_used[ex] = true;
            prev_edge = ex;
            cur = nx;
            path.push(cur);
        }
        path
    };
    for v in 0..nv {
        if deg(v) == 2 {
            continue;
        }
        for slot in start[v]..start[v + 1] {
            if !edge_used[adj[slot].1] {
                let p = walk(v, slot, &mut edge_used);
                axis.branches.push(p);
            }
        }
    }
    for v in 0..nv {
        for slot in start[v]..start[v + 1] {
            if !edge_used[adj[slot].1] {
                let p = walk(v, slot, &mut edge_used);
                axis.branches.push(p);
            }
        }
    }
}
