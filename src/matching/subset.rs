//! The largest order-consistent subset of the anchors (stage 3 of the module docs).

/// Indices (increasing in `.0`) of the largest subset of `anchors = (pos in a, pos in b, cost)`
/// whose order along a is a cyclic rotation of its order along b, strictly in both; among the
/// largest, the one of minimum summed cost (the first rotation found on exact ties). Pairs must
/// be distinct; positions must be `< na`, `< nb`.
pub(super) fn cyclic_consistent_subset(
    anchors: &[(usize, usize, f64)],
    na: usize,
    nb: usize,
) -> Vec<usize> {
    #[derive(Clone, Copy)]
    struct Key {
        count: usize,
        cost: f64,
        idx: usize,
    }
    fn better(x: &Key, y: &Key) -> bool {
        x.count > y.count || (x.count == y.count && x.cost < y.cost)
    }
    let k = anchors.len();
    if k == 0 {
        return Vec::new();
    }
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by_key(|&i| (anchors[i].0, anchors[i].1));
    let mut best: Option<(Key, Vec<usize>)> = None;
    let mut fen: Vec<Option<Key>> = vec![None; nb + 1];
    let mut pred = vec![usize::MAX; k];
    let mut seq: Vec<(usize, usize, usize)> = Vec::with_capacity(k);
    for s in 0..k {
        let (pa0, pb0, _) = anchors[order[s]];
        seq.clear();
        seq.extend(order.iter().map(|&i| {
            let (pa, pb, _) = anchors[i];
            ((pa + na - pa0) % na, (pb + nb - pb0) % nb, i)
        }));
        // Along a; equal positions of a with decreasing b so that at most one of them is taken.
        seq.sort_by(|x, y| x.0.cmp(&y.0).then(y.1.cmp(&x.1)));
        fen.iter_mut().for_each(|f| *f = None);
        let mut rot_best: Option<Key> = None;
        for &(_, pb, i) in &seq {
            // Best chain ending at b-position < pb: Fenwick prefix maximum over 1..=pb.
            let mut prev: Option<Key> = None;
            let mut x = pb;
            while x > 0 {
                if let Some(c) = fen[x] {
                    if prev.as_ref().is_none_or(|p| better(&c, p)) {
                        prev = Some(c);
                    }
                }
                x &= x - 1;
            }
            let key = match prev {
                Some(p) => {
                    pred[i] = p.idx;
                    Key {
                        count: p.count + 1,
                        cost: p.cost + anchors[i].2,
                        idx: i,
                    }
                }
                None => {
                    pred[i] = usize::MAX;
                    Key {
                        count: 1,
                        cost: anchors[i].2,
                        idx: i,
                    }
                }
            };
            let mut x = pb + 1;
            while x <= nb {
                if fen[x].as_ref().is_none_or(|f| better(&key, f)) {
                    fen[x] = Some(key);
                }
                x += x & x.wrapping_neg();
            }
            if rot_best.as_ref().is_none_or(|r| better(&key, r)) {
                rot_best = Some(key);
            }
        }
        if let Some(r) = rot_best {
            if best.as_ref().is_none_or(|(b, _)| better(&r, b)) {
                let mut chain = Vec::with_capacity(r.count);
                let mut i = r.idx;
                while i != usize::MAX {
                    chain.push(i);
                    i = pred[i];
                }
                chain.sort_by_key(|&i| (anchors[i].0, anchors[i].1));
                best = Some((r, chain));
            }
        }
    }
    best.map(|(_, c)| c).unwrap_or_default()
}
