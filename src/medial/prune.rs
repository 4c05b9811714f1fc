//! Pruning of a raw Voronoi graph: the boundary-length residual, contraction of zero-length
//! edges, the largest component, and the scale-axis removal of insignificant leaf branches.

use crate::geometry::dist;
use crate::graph::{find, union, Csr};

use super::topology::classify;
use super::voronoi::RawSide;
use super::{MedialAxis, Side};

impl RawSide {
    /// Prune (keep edges for which `keep(generators)`), contract zero-length edges, select the
    /// largest component (`largest_only`), compact, classify.
    pub(super) fn build(
        self,
        keep: impl Fn([usize; 2]) -> bool,
        largest_only: bool,
        tol: f64,
        protrusion: f64,
    ) -> MedialAxis {
        let nv = self.pos.len();
        let interior = self.side == Some(Side::Interior);
        let kept: Vec<usize> = (0..self.edges.len())
            .filter(|&k| keep(self.gens[k]))
            .collect();
        if kept.is_empty() {
            if !interior || nv == 0 {
                return MedialAxis::default();
            }
            // A disc: the axis is the centre of the largest inscribed circle.
            let mut best = 0;
            for v in 1..nv {
                if self.radius[v] > self.radius[best] {
                    best = v;
                }
            }
            return MedialAxis {
                vertices: vec![self.pos[best]],
                radii: vec![self.radius[best]],
                ..MedialAxis::default()
            };
        }
        // Contract zero-length edges.
        let mut parent: Vec<usize> = (0..nv).collect();
        for &k in &kept {
            let [a, b] = self.edges[k];
            if dist(self.pos[a], self.pos[b]) <= tol {
                union(&mut parent, a, b);
            }
        }
        // Components over all kept edges (on the contracted graph).
        let mut comp = parent.clone();
        for &k in &kept {
            let [a, b] = self.edges[k];
            union(&mut comp, a, b);
        }
        let mut weight = vec![0.0f64; nv];
        let mut used = vec![false; nv];
        for &k in &kept {
            let [a, b] = self.edges[k];
            let r = find(&mut comp, a);
            weight[r] += dist(self.pos[a], self.pos[b]);
            used[a] = true;
            used[b] = true;
        }
        let chosen = if largest_only {
            let mut best = usize::MAX;
            for v in 0..nv {
                if used[v]
                    && find(&mut comp, v) == v
                    && (best == usize::MAX || weight[v] > weight[best])
                {
                    best = v;
                }
            }
            Some(best)
        } else {
            None
        };
        // Cluster representative: the member with the largest radius.
        let mut best_member = vec![usize::MAX; nv];
        for (v, &u) in used.iter().enumerate() {
            if !u {
                continue;
            }
            if let Some(c) = chosen {
                if find(&mut comp, v) != c {
                    continue;
                }
            }
            let r = find(&mut parent, v);
            let bm = best_member[r];
            if bm == usize::MAX || self.radius[v] > self.radius[bm] {
                best_member[r] = v;
            }
        }
        let mut new_id = vec![usize::MAX; nv];
        let mut axis = MedialAxis::default();
        let mut hull_flag = Vec::new();
        for r in 0..nv {
            let bm = best_member[r];
            if bm != usize::MAX {
                new_id[r] = axis.vertices.len();
                axis.vertices.push(self.pos[bm]);
                axis.radii.push(self.radius[bm]);
                hull_flag.push(false);
            }
        }
        for v in 0..nv {
            if self.hull[v] {
                let r = find(&mut parent, v);
                if new_id[r] != usize::MAX {
                    hull_flag[new_id[r]] = true;
                }
            }
        }
        // Edges between clusters; `left[k]` = new id of the vertex left of the generator edge.
        let mut left = Vec::new();
        let mut pairs: Vec<([usize; 2], usize)> = Vec::new();
        for &k in &kept {
            let [a, b] = self.edges[k];
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            let (ia, ib) = (new_id[ra], new_id[rb]);
            if ia == usize::MAX || ib == usize::MAX || ia == ib {
                continue;
            }
            pairs.push(([ia.min(ib), ia.max(ib)], pairs.len()));
            axis.edges.push([ia, ib]);
            axis.generators.push(self.gens[k]);
            left.push(ia);
        }
        // Drop parallel edges (cannot happen on a tree; kept as a guard): first one wins.
        pairs.sort_unstable();
        let mut drop = vec![false; axis.edges.len()];
        for w in pairs.windows(2) {
            if w[0].0 == w[1].0 {
                drop[w[1].1] = true;
            }
        }
        if drop.iter().any(|&d| d) {
            let mut k = 0;
            axis.edges.retain(|_| {
                k += 1;
                !drop[k - 1]
            });
            let mut k = 0;
            axis.generators.retain(|_| {
                k += 1;
                !drop[k - 1]
            });
            let mut k = 0;
            left.retain(|_| {
                k += 1;
                !drop[k - 1]
            });
        }
        if protrusion > 0.0 && interior {
            simplify(&mut axis, &mut left, &mut hull_flag, interior, protrusion);
        }
        classify(&mut axis, &left, &hull_flag, interior);
        axis
    }
}

/// Scale-axis style removal of insignificant leaf branches, least significant first.
///
/// A leaf branch runs from an ending to its base node (a junction, the open end of an exterior
/// pocket, or the other end of a lone path — then the end with the larger disc). Its protrusion is
/// `max over its vertices v of (|x_v - x_base| + r_v - r_base) / r_base`: how far its discs reach
/// beyond the base disc, relative to that disc. A branch whose discs all lie inside the base disc
/// scaled by `1 + protrusion` adds nothing to the shape (Giesen et al.'s scale axis) and is removed.
fn simplify(
    axis: &mut MedialAxis,
    left: &mut Vec<usize>,
    hull: &mut Vec<bool>,
    interior: bool,
    tau: f64,
) {
    loop {
        let nv = axis.vertices.len();
        let g = Csr::new(nv, &axis.edges);
        let (start, deg) = (&g.start, |v: usize| g.degree(v));
        let adj = |slot: usize| g.adj[slot].0;
        let open = |v: usize| !interior && hull[v] && deg(v) == 1;
        // (relative protrusion, path without its base, base or MAX when the path is collapsed)
        let mut best: Option<(f64, Vec<usize>, usize)> = None;
        let mut path = Vec::new();
        for v0 in 0..nv {
            if deg(v0) != 1 || open(v0) {
                continue;
            }
            path.clear();
            path.push(v0);
            let (mut prev, mut cur) = (v0, adj(start[v0]));
            while deg(cur) == 2 && cur != v0 {
                path.push(cur);
                let (n0, n1) = (adj(start[cur]), adj(start[cur] + 1));
                let nx = if n0 == prev { n1 } else { n0 };
                prev = cur;
                cur = nx;
            }
            let base;
            let mut collapse = usize::MAX;
            if deg(cur) == 1 && !open(cur) {
                // A lone path between two endings: measured from its larger end disc, collapsed to
                // its largest disc (interior) when insignificant. Visit it once.
                if cur < v0 {
                    continue;
                }
                path.push(cur);
                let (a, b) = (v0, cur);
                base = if axis.radii[a] >= axis.radii[b] { a } else { b };
                let mut big = path[0];
                for &v in path.iter() {
                    if axis.radii[v] > axis.radii[big] {
                        big = v;
                    }
                }
                collapse = big;
            } else {
                base = cur;
            }
            let (xb, rb) = (axis.vertices[base], axis.radii[base].max(f64::MIN_POSITIVE));
            let prot = path
                .iter()
                .filter(|&&v| v != base)
                .map(|&v| (dist(axis.vertices[v], xb) + axis.radii[v] - rb) / rb)
                .fold(f64::NEG_INFINITY, f64::max);
            if prot < tau && best.as_ref().is_none_or(|b| prot < b.0) {
                let mut p = path.clone();
                if collapse != usize::MAX {
                    p.retain(|&v| v != collapse || !interior);
                    if !interior {
                        p.push(base);
                        p.dedup();
                    }
                } else if !interior && open(cur) && deg(cur) == 1 {
                    // an exterior pocket that is a single path to the hull: remove it whole
                    p.push(cur);
                }
                best = Some((prot, p, base));
            }
        }
        let Some((_, remove, _)) = best else { return };
        let mut gone = vec![false; nv];
        for v in remove {
            gone[v] = true;
        }
        let mut new_id = vec![usize::MAX; nv];
        let mut verts = Vec::new();
        let mut radii = Vec::new();
        let mut hull2 = Vec::new();
        for v in 0..nv {
            if !gone[v] {
                new_id[v] = verts.len();
                verts.push(axis.vertices[v]);
                radii.push(axis.radii[v]);
                hull2.push(hull[v]);
            }
        }
        let mut edges = Vec::new();
        let mut gens = Vec::new();
        let mut left2 = Vec::new();
        for (k, &[a, b]) in axis.edges.iter().enumerate() {
            if !gone[a] && !gone[b] {
                edges.push([new_id[a], new_id[b]]);
                gens.push(axis.generators[k]);
                left2.push(new_id[left[k]]);
            }
        }
        axis.vertices = verts;
        axis.radii = radii;
        axis.edges = edges;
        axis.generators = gens;
        *left = left2;
        *hull = hull2;
    }
}
