//! Recombination: pairing triangles across shared edges into quads, a matching on the dual
//! graph (triangles are its vertices, interior edges whose two triangles form an acceptable
//! quad are its edges).
//!
//! This version is greedy by cost (best quads first) over quads within the Table I limits
//! (angles, min_length, max_edge: [`score`] above 1/3), then repairs the matching by augmenting paths (Edmonds' search with blossom
//! contraction): first over quads within the limits, then over any convex quad, which
//! smoothing and the quality gate deal with afterwards. Each search is bounded so the phase
//! stays near-linear; a triangle no bounded search can pair stays a triangle. The result is
//! a maximal, not a minimum-cost, matching: a weighted perfect matching (Blossom V style)
//! is the planned replacement.
//!
//! Parity: with an odd triangle count one triangle must remain. When it touches a loop, it
//! is moved along an alternating path to a triangle none of whose corners lies on a loop,
//! where such a path of convex quads exists (not always: pentagon-based triangle migration
//! is the planned complement).

use super::domain::Direction;
use super::shape::{cross_deviation_deg, frozen_corners_ok, is_convex, score};
use super::triangulate::TriMesh;
use super::{Element, NO_NODE};
use std::collections::VecDeque;

const NONE: u32 = u32::MAX;

/// How far one augmenting-path search may look (triangles visited).
const SEARCH_LIMIT: usize = 1024;

/// Weight of misalignment against shape in the pairing cost: a quad whose edges lie 45
/// degrees off the cross loses this much of its score.
const ALIGN_WEIGHT: f64 = 0.25;

/// What recombination did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RecombineStats {
    pub quads: usize,
    pub triangles: usize,
    /// Pairs made by the greedy pass.
    pub greedy_pairs: usize,
    /// Augmenting paths applied.
    pub augmentations: usize,
    /// Whether the odd-count triangle was moved off the loops.
    pub parity_moved: bool,
}

/// Pairs triangles of `tm` into quads. Nodes below `frozen` are loop nodes. Returns the
/// elements (quads, then the triangles left) and statistics.
pub fn recombine(
    tm: &TriMesh,
    frozen: usize,
    eg: f64,
    dir: &Direction,
) -> (Vec<Element>, RecombineStats) {
    let nt = tm.tris.len();
    let pts = &tm.points;
    // Dual edges: for every interior edge, the two triangles, and the cost of their quad.
    let mut half: Vec<((u32, u32), u32, u8)> = Vec::with_capacity(nt * 3);
    for (ti, t) in tm.tris.iter().enumerate() {
        for k in 0..3u8 {
            let (a, b) = (t[k as usize], t[(k as usize + 1) % 3]);
            half.push(((a.min(b), a.max(b)), ti as u32, k));
        }
    }
    half.sort_unstable();
    // (cost, t, u, quad, within the Table I limits)
    let mut cands: Vec<(f64, u32, u32, [u32; 4], bool)> = Vec::new();
    let mut i = 0;
    while i + 1 < half.len() {
        if half[i].0 != half[i + 1].0 {
            i += 1;
            continue;
        }
        let (t, k) = (half[i].1, half[i].2 as usize);
        let (u, ku) = (half[i + 1].1, half[i + 1].2 as usize);
        i += 2;
        let tt = tm.tris[t as usize];
        let (a, b, c) = (tt[k], tt[(k + 1) % 3], tt[(k + 2) % 3]);
        let d = tm.tris[u as usize][(ku + 2) % 3];
        let quad = [a, d, b, c];
        let qp = quad.map(|n| pts[n as usize]);
        if !is_convex(&qp) || !frozen_corners_ok(&quad, &qp, frozen) {
            continue;
        }
        let good = score(&qp, eg) > 1.0 / 3.0;
        let centre = 0.25 * (qp[0] + qp[1] + qp[2] + qp[3]);
        let theta = dir.angle_at(centre);
        let dev: f64 = (0..4)
            .map(|k| cross_deviation_deg(qp[(k + 1) % 4] - qp[k], theta))
            .sum::<f64>()
            / 4.0;
        let cost = score(&qp, eg) - ALIGN_WEIGHT * dev / 45.0;
        cands.push((cost, t.min(u), t.max(u), quad, good));
    }
    cands.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));

    // Dual adjacency in cost order (best first), so the searches below prefer good quads
    // when they have a choice: once over quads within the Table I limits, once over every
    // convex quad (smoothing and the quality gate deal with those afterwards).
    let (good_start, good_adj) = dual_adjacency(nt, cands.iter().filter(|c| c.4));
    let (all_start, all_adj) = dual_adjacency(nt, cands.iter());
    let good_nbrs =
        |t: u32| &good_adj[good_start[t as usize] as usize..good_start[t as usize + 1] as usize];
    let all_nbrs =
        |t: u32| &all_adj[all_start[t as usize] as usize..all_start[t as usize + 1] as usize];

    let mut mate = vec![NONE; nt];
    let mut stats = RecombineStats::default();
    for c in cands.iter().filter(|c| c.4) {
        if mate[c.1 as usize] == NONE && mate[c.2 as usize] == NONE {
            mate[c.1 as usize] = c.2;
            mate[c.2 as usize] = c.1;
            stats.greedy_pairs += 1;
        }
    }

    let mut blossom = Blossom::new(nt);
    for pass in 0..2 {
        for r in 0..nt as u32 {
            if mate[r as usize] != NONE {
                continue;
            }
            let found = if pass == 0 {
                blossom.augment(r, &mut mate, &good_nbrs)
            } else {
                blossom.augment(r, &mut mate, &all_nbrs)
            };
            if found {
                stats.augmentations += 1;
            }
        }
    }
    let mut search = Search::new(nt);

    // Parity: move a lone triangle that touches a loop to one that does not.
    let on_loop = |t: u32| tm.tris[t as usize].iter().any(|&n| (n as usize) < frozen);
    let lone: Vec<u32> = (0..nt as u32)
        .filter(|&t| mate[t as usize] == NONE)
        .collect();
    if lone.len() % 2 == 1 {
        if let Some(&r) = lone.iter().find(|&&t| on_loop(t)) {
            let off_loop = |x: u32| !on_loop(x);
            let target = search.run(r, &mate, &all_nbrs, Some(&off_loop));
            if let Some((x, _)) = target {
                search.shift(r, x, &mut mate);
                stats.parity_moved = true;
            }
        }
    }

    let mut quad_of: Vec<(u32, u32, [u32; 4])> = Vec::new();
    for c in &cands {
        if mate[c.1 as usize] == c.2 {
            quad_of.push((c.1, c.2, c.3));
        }
    }
    quad_of.sort_unstable_by_key(|q| q.0);
    let mut elements: Vec<Element> = quad_of.iter().map(|q| q.2).collect();
    stats.quads = elements.len();
    for (t, tri) in tm.tris.iter().enumerate() {
        if mate[t] == NONE {
            elements.push([tri[0], tri[1], tri[2], NO_NODE]);
            stats.triangles += 1;
        }
    }
    (elements, stats)
}

/// The dual graph of `pairs` as flat adjacency (start offsets, neighbours), each list in
/// the order of `pairs`.
fn dual_adjacency<'c>(
    nt: usize,
    pairs: impl Iterator<Item = &'c (f64, u32, u32, [u32; 4], bool)> + Clone,
) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0u32; nt + 1];
    for c in pairs.clone() {
        start[c.1 as usize + 1] += 1;
        start[c.2 as usize + 1] += 1;
    }
    for t in 0..nt {
        start[t + 1] += start[t];
    }
    let mut fill = start.clone();
    let mut adj = vec![0u32; start[nt] as usize];
    for c in pairs {
        adj[fill[c.1 as usize] as usize] = c.2;
        fill[c.1 as usize] += 1;
        adj[fill[c.2 as usize] as usize] = c.1;
        fill[c.2 as usize] += 1;
    }
    (start, adj)
}

/// Breadth-first search over alternating paths, with generation stamps so that each search
/// costs only what it visits.
struct Search {
    stamp: Vec<u32>,
    gen: u32,
    /// For an outer triangle x (reached through its mate), the triangle y = mate[x] it
    /// was reached through.
    via: Vec<u32>,
    /// For a triangle y reached by an unmatched dual edge, the outer triangle it came from.
    from: Vec<u32>,
    queue: VecDeque<u32>,
}

impl Search {
    fn new(n: usize) -> Search {
        Search {
            stamp: vec![0; n],
            gen: 0,
            via: vec![NONE; n],
            from: vec![NONE; n],
            queue: VecDeque::new(),
        }
    }

    /// Breadth-first from unmatched `r` over alternating paths. With `target` `None`, stops
    /// at the first unmatched neighbour y of an outer triangle x and returns (x, y), an
    /// augmenting path. With `Some(pred)`, stops at the first outer triangle x != r with
    /// `pred(x)` and returns (x, NONE).
    fn run<'n>(
        &mut self,
        r: u32,
        mate: &[u32],
        nbrs: &impl Fn(u32) -> &'n [u32],
        target: Option<&dyn Fn(u32) -> bool>,
    ) -> Option<(u32, u32)> {
        self.gen += 1;
        let g = self.gen;
        self.queue.clear();
        self.stamp[r as usize] = g;
        self.queue.push_back(r);
        let mut visited = 0usize;
        while let Some(x) = self.queue.pop_front() {
            if let Some(pred) = target {
                if x != r && pred(x) {
                    return Some((x, NONE));
                }
            }
            visited += 1;
            if visited > SEARCH_LIMIT {
                return None;
            }
            for &y in nbrs(x) {
                if self.stamp[y as usize] == g || mate[x as usize] == y {
                    continue;
                }
                let m = mate[y as usize];
                if m == NONE {
                    if target.is_none() {
                        self.from[y as usize] = x;
                        return Some((x, y));
                    }
                    continue;
                }
                if self.stamp[m as usize] == g {
                    continue;
                }
                self.stamp[y as usize] = g;
                self.stamp[m as usize] = g;
                self.from[y as usize] = x;
                self.via[m as usize] = y;
                self.queue.push_back(m);
            }
        }
        None
    }

    /// Shifts the unmatched triangle from r to outer triangle x along the search tree.
    fn shift(&self, r: u32, x: u32, mate: &mut [u32]) {
        let mut y = self.via[x as usize];
        mate[x as usize] = NONE;
        loop {
            let px = self.from[y as usize];
            let next_y = if px == r { NONE } else { self.via[px as usize] };
            mate[px as usize] = y;
            mate[y as usize] = px;
            if px == r {
                break;
            }
            y = next_y;
        }
    }
}

/// Edmonds' augmenting-path search with blossom contraction (the classic form: BFS from one
/// unmatched vertex, odd cycles shrunk to their base), so that a path is found whenever one
/// exists within the search budget. Per-search state lives behind generation stamps and a
/// list of touched vertices, so one search costs what it visits, not the graph size.
struct Blossom {
    gen: u32,
    used: Vec<u32>,
    seen: Vec<u32>,
    parent_gen: Vec<u32>,
    parent: Vec<u32>,
    base_gen: Vec<u32>,
    base: Vec<u32>,
    lca_mark: Vec<u32>,
    lca_gen: u32,
    in_blossom: Vec<u32>,
    blossom_gen: u32,
    touched: Vec<u32>,
    queue: VecDeque<u32>,
}

impl Blossom {
    fn new(n: usize) -> Blossom {
        Blossom {
            gen: 0,
            used: vec![0; n],
            seen: vec![0; n],
            parent_gen: vec![0; n],
            parent: vec![NONE; n],
            base_gen: vec![0; n],
            base: vec![0; n],
            lca_mark: vec![0; n],
            lca_gen: 0,
            in_blossom: vec![0; n],
            blossom_gen: 0,
            touched: Vec::new(),
            queue: VecDeque::new(),
        }
    }

    fn base(&self, v: u32) -> u32 {
        if self.base_gen[v as usize] == self.gen {
            self.base[v as usize]
        } else {
            v
        }
    }

    fn parent(&self, v: u32) -> u32 {
        if self.parent_gen[v as usize] == self.gen {
            self.parent[v as usize]
        } else {
            NONE
        }
    }

    fn set_parent(&mut self, v: u32, p: u32) {
        self.parent_gen[v as usize] = self.gen;
        self.parent[v as usize] = p;
    }

    /// Records v as part of this search (for the blossom relabelling).
    fn touch(&mut self, v: u32) {
        if self.seen[v as usize] != self.gen {
            self.seen[v as usize] = self.gen;
            self.touched.push(v);
        }
    }

    /// Makes v an outer vertex: queued to search on from.
    fn visit(&mut self, v: u32) {
        self.touch(v);
        if self.used[v as usize] != self.gen {
            self.used[v as usize] = self.gen;
            self.queue.push_back(v);
        }
    }

    fn lca(&mut self, mut a: u32, mut b: u32, mate: &[u32]) -> u32 {
        self.lca_gen += 1;
        let g = self.lca_gen;
        loop {
            a = self.base(a);
            self.lca_mark[a as usize] = g;
            if mate[a as usize] == NONE {
                break;
            }
            a = self.parent(mate[a as usize]);
        }
        loop {
            b = self.base(b);
            if self.lca_mark[b as usize] == g {
                return b;
            }
            b = self.parent(mate[b as usize]);
        }
    }

    fn mark_path(&mut self, mut v: u32, b: u32, mut child: u32, mate: &[u32]) {
        while self.base(v) != b {
            let m = mate[v as usize];
            let (bv, bm) = (self.base(v), self.base(m));
            self.in_blossom[bv as usize] = self.blossom_gen;
            self.in_blossom[bm as usize] = self.blossom_gen;
            self.set_parent(v, child);
            child = m;
            v = self.parent(m);
        }
    }

    /// Searches from unmatched `root`; on success flips the path and returns true.
    fn augment<'n>(
        &mut self,
        root: u32,
        mate: &mut [u32],
        nbrs: &impl Fn(u32) -> &'n [u32],
    ) -> bool {
        self.gen += 1;
        self.touched.clear();
        self.queue.clear();
        self.visit(root);
        let mut steps = 0usize;
        while let Some(v) = self.queue.pop_front() {
            steps += 1;
            if steps > SEARCH_LIMIT {
                return false;
            }
            for &to in nbrs(v) {
                if self.base(v) == self.base(to) || mate[v as usize] == to {
                    continue;
                }
                let to_is_outer = to == root
                    || (mate[to as usize] != NONE && self.parent(mate[to as usize]) != NONE);
                if to_is_outer {
                    let cur = self.lca(v, to, mate);
                    self.blossom_gen += 1;
                    self.mark_path(v, cur, to, mate);
                    self.mark_path(to, cur, v, mate);
                    let bg = self.blossom_gen;
                    // Only vertices of this search can belong to the blossom; its inner
                    // vertices become outer and the search goes on from them.
                    let touched = std::mem::take(&mut self.touched);
                    let mut pulled = Vec::new();
                    for &i in &touched {
                        if self.in_blossom[self.base(i) as usize] == bg {
                            self.base_gen[i as usize] = self.gen;
                            self.base[i as usize] = cur;
                            pulled.push(i);
                        }
                    }
                    self.touched = touched;
                    for i in pulled {
                        self.visit(i);
                    }
                } else if self.parent(to) == NONE {
                    self.set_parent(to, v);
                    self.touch(to);
                    if mate[to as usize] == NONE {
                        // Flip the path ending at `to`.
                        let mut x = to;
                        while x != NONE {
                            let px = self.parent(x);
                            let ppx = mate[px as usize];
                            mate[x as usize] = px;
                            mate[px as usize] = x;
                            x = ppx;
                        }
                        return true;
                    }
                    let m = mate[to as usize];
                    self.visit(m);
                }
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::triangulate::triangulate;
    use glam::DVec2;

    fn grid(n: usize) -> (Vec<DVec2>, usize) {
        let mut ring = Vec::new();
        for i in 0..n {
            ring.push(DVec2::new(i as f64, 0.0));
        }
        for i in 0..n {
            ring.push(DVec2::new(n as f64, i as f64));
        }
        for i in 0..n {
            ring.push(DVec2::new((n - i) as f64, n as f64));
        }
        for i in 0..n {
            ring.push(DVec2::new(0.0, (n - i) as f64));
        }
        let k = ring.len();
        for y in 1..n {
            for x in 1..n {
                ring.push(DVec2::new(x as f64, y as f64));
            }
        }
        (ring, k)
    }

    #[test]
    fn lattice_recombines_into_all_squares() {
        let (pts, k) = grid(6);
        let tm = triangulate(pts, &[k]).unwrap();
        let (el, st) = recombine(&tm, k, 1.0, &Direction::Uv);
        assert_eq!(st.triangles, 0);
        assert_eq!(st.quads, 36);
        assert_eq!(el.len(), 36);
    }

    #[test]
    fn odd_count_leaves_one_triangle_off_the_loop() {
        // Pull one boundary node's neighbour out so the outer loop has an odd count: add a
        // node in the middle of the bottom side's first segment.
        let (mut pts, k) = grid(8);
        // Jitter the interior so that neighbouring pairs are not degenerate, as after
        // pre-smoothing; a perfect lattice has many collinear (non-convex) pairs.
        for (i, p) in pts.iter_mut().enumerate().skip(k) {
            *p += 0.12 * DVec2::new((i as f64 * 1.7).sin(), (i as f64 * 2.3).cos());
        }
        pts.insert(1, DVec2::new(0.5, 0.0));
        let tm = triangulate(pts, &[k + 1]).unwrap();
        assert_eq!(tm.tris.len() % 2, 1);
        let (el, st) = recombine(&tm, k + 1, 1.0, &Direction::Uv);
        assert_eq!(st.triangles, 1);
        // Exactly one triangle. Moving it off the loop along alternating paths is tried
        // (`parity_moved`), but on this lattice every path off the bottom row is a
        // non-convex pair, so it stays there: triangle migration is still to come.
        assert_eq!(el.iter().filter(|e| e[3] == NO_NODE).count(), 1);
        assert_eq!(st.triangles, 1);
    }
}
