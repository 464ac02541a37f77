//! Valence cleanup: local changes of the quads' connectivity that leave fewer irregular
//! free nodes (edge valence other than 4), the defects recombination leaves in pairs
//! where the paved rows meet the lattice, and where every element around them is off its
//! right angles for good (three quads at a valence-3 node average 120 degrees there).
//!
//! Two operations, after Kinney's quad-mesh cleanup:
//! - **diamond collapse**: a quad whose two opposite corners are free nodes of valence 3
//!   is removed and those two nodes merged into one at their mean; the merged node has
//!   valence 4 and the other two corners lose one edge each (a 3-5-3-5 diamond becomes
//!   four regular nodes);
//! - **edge rotation**: the edge shared by two quads is the diagonal of their hexagon;
//!   turning it to one of the hexagon's other two diagonals takes an edge from its two
//!   ends and gives one to the new diagonal's ends, which moves or removes 3-5 pairs.
//!
//! An operation is applied only when it lowers the count of irregular free nodes among
//! the nodes it touches (loop nodes are frozen and not counted: their valence is the
//! boundary's business), leaves no free node below valence 3, and, after the free nodes it
//! touches are relaxed to their neighbours' mean, leaves every element around it strictly
//! convex (exact predicate) with no more Table I failures than before
//! ([`super::orthogonal::fails_any`]); otherwise it is undone. Candidates are taken in
//! element and edge order, the larger gain first, so the result is a function of the input.

use super::orthogonal::fails_any;
use super::shape::{frozen_corners_ok, score, score_at_least, Level};
use super::smooth::COMPASS;
use super::{corner_count, corner_points, corners, Element, NO_NODE};
use crate::geom::predicates::orient;
use glam::DVec2;
use smallvec::SmallVec;

/// An element's corners on the stack, read as a slice.
struct PointBuf([DVec2; 4], usize);

impl std::ops::Deref for PointBuf {
    type Target = [DVec2];
    fn deref(&self) -> &[DVec2] {
        &self.0[..self.1]
    }
}

/// Passes over the mesh at most; each applies non-overlapping operations.
const PASSES: usize = 6;

/// Gauss-Seidel sweeps relaxing the touched free nodes after an operation.
const RELAX_SWEEPS: usize = 4;

/// Rounds of the max-min compass over the relaxed nodes. One: a second changed the example
/// faces' totals by 2 failing elements and 0.003 of mean condition number for about 5 % of
/// the mesher's time.
const RAISE_ROUNDS: usize = 1;

/// The element score ([`score`]) an operation may bring its worst element down to, if it
/// was above: well clear of the fail level 1/3, so that smoothing can still finish the
/// shapes (a collapse next to a small hole otherwise left two failing quads for good).
const KEEP_SCORE: f64 = 0.5;

/// What the cleanup did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ValenceStats {
    pub collapses: usize,
    pub rotations: usize,
}

/// Elements at a node, inline up to a valence the meshes rarely exceed: the cleanup asks
/// for stars and neighbours of every node it tries, and a heap list per node and per call
/// cost more than the questions.
type Uses = SmallVec<[u32; 8]>;

/// Edge neighbours of a node.
type Neighbours = SmallVec<[u32; 16]>;

/// The mesh as the operations see it: live elements and node-to-element incidence.
struct Topology<'a> {
    nodes: &'a mut [DVec2],
    elements: Vec<Element>,
    alive: Vec<bool>,
    uses: Vec<Uses>,
    /// Valence per node as of the last accepted operation: screens candidates without
    /// walking stars (operations recount exactly).
    valence_now: Vec<u32>,
    /// Nodes an accepted operation touched or relaxed around, in the last pass and in
    /// this one.
    dirty: Vec<bool>,
    dirty_next: Vec<bool>,
    frozen: usize,
    eg: f64,
}

impl Topology<'_> {
    fn add_uses(&mut self, ei: usize) {
        let e = self.elements[ei];
        for &k in corners(&e) {
            self.uses[k as usize].push(ei as u32);
        }
    }

    fn remove_uses(&mut self, ei: usize) {
        let e = self.elements[ei];
        for &k in corners(&e) {
            self.uses[k as usize].retain(|x| *x as usize != ei);
        }
    }

    /// Edge neighbours of `v`, sorted.
    fn neighbours(&self, v: usize) -> Neighbours {
        let mut out = Neighbours::new();
        for &ei in &self.uses[v] {
            let c = corners(&self.elements[ei as usize]);
            let m = c.len();
            if let Some(at) = c.iter().position(|&k| k as usize == v) {
                out.push(c[(at + 1) % m]);
                out.push(c[(at + m - 1) % m]);
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    fn valence(&self, v: usize) -> usize {
        self.neighbours(v).len()
    }

    fn irregular(&self, v: usize) -> bool {
        v >= self.frozen && self.valence(v) != 4
    }

    /// Elements using any of `vs`, sorted.
    fn around(&self, vs: &[u32]) -> Vec<u32> {
        let mut out: Vec<u32> = vs
            .iter()
            .flat_map(|&v| self.uses[v as usize].iter().copied())
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The element's corners, without an allocation (this is called for every candidate
    /// position the relaxation tries).
    fn points(&self, e: &Element) -> PointBuf {
        let (p, n) = corner_points(&*self.nodes, e);
        PointBuf(p, n)
    }

    /// The lowest [`score`] among `els`.
    fn worst_score(&self, els: &[u32]) -> f64 {
        els.iter()
            .map(|&ei| score(&self.points(&self.elements[ei as usize]), self.eg))
            .fold(f64::INFINITY, f64::min)
    }

    fn failures(&self, els: &[u32]) -> usize {
        els.iter()
            .filter(|&&ei| fails_any(&self.points(&self.elements[ei as usize]), self.eg))
            .count()
    }

    fn valid(&self, els: &[u32]) -> bool {
        els.iter().all(|&ei| {
            let e = self.elements[ei as usize];
            let c = corners(&e);
            let m = c.len();
            let convex = (0..m).all(|k| {
                orient(
                    self.nodes[c[k] as usize],
                    self.nodes[c[(k + 1) % m] as usize],
                    self.nodes[c[(k + 2) % m] as usize],
                ) > 0
            });
            convex
                && (m == 3 || {
                    let q = [c[0], c[1], c[2], c[3]];
                    let p = q.map(|k| self.nodes[k as usize]);
                    frozen_corners_ok(&q, &p, self.frozen)
                })
        })
    }

    /// Moves the free nodes among `vs` toward their neighbours' mean, a few sweeps, then
    /// each by a small compass search that raises its star's worst [`score`].
    fn relax(&mut self, vs: &[u32]) {
        self.laplacian(vs);
        for _ in 0..RAISE_ROUNDS {
            for &v in vs {
                if (v as usize) >= self.frozen {
                    self.raise_worst(v as usize);
                }
            }
        }
    }

    /// The lowest [`score`] in the star of `v`, and where in the star it is (the first
    /// such element).
    fn star_worst(&self, v: usize) -> (f64, usize) {
        let mut worst = (f64::INFINITY, 0);
        for (i, &ei) in self.uses[v].iter().enumerate() {
            let s = score(&self.points(&self.elements[ei as usize]), self.eg);
            if s < worst.0 {
                worst = (s, i);
            }
        }
        worst
    }

    /// The star's worst score (and its place) if it is above `level`, else None: elements
    /// surely below it are found without the exact score ([`score_at_least`]), so the
    /// decision is the one `star_worst(v) > level` gives, bit for bit. The element at
    /// place `first` is judged first: the star's worst before the move, which a move that
    /// does not raise it fails on (the answer does not depend on the order).
    fn star_worst_above(&self, v: usize, level: &Level, first: usize) -> Option<(f64, usize)> {
        let star = &self.uses[v];
        let judge = |i: usize| -> Option<f64> {
            let ei = star[i];
            let s = score_at_least(&self.points(&self.elements[ei as usize]), self.eg, level)?;
            (s > level.t()).then_some(s)
        };
        let mut worst = (judge(first)?, first);
        for i in 0..star.len() {
            if i == first {
                continue;
            }
            let s = judge(i)?;
            if s < worst.0 || (s == worst.0 && i < worst.1) {
                worst = (s, i);
            }
        }
        Some(worst)
    }

    fn raise_worst(&mut self, v: usize) {
        if self.uses[v].is_empty() {
            return;
        }
        let (mut best, mut at) = self.star_worst(v);
        let mut level = Level::new(best + 1e-9);
        let mut step = 0.2 * self.eg;
        while step >= 0.025 * self.eg {
            let centre = self.nodes[v];
            let mut moved = false;
            for d in COMPASS {
                self.nodes[v] = centre + step * d;
                if let Some((s, i)) = self.star_worst_above(v, &level, at) {
                    best = s;
                    at = i;
                    level = Level::new(best + 1e-9);
                    moved = true;
                    break;
                }
            }
            if !moved {
                self.nodes[v] = centre;
                step *= 0.5;
            }
        }
    }

    fn laplacian(&mut self, vs: &[u32]) {
        for _ in 0..RELAX_SWEEPS {
            for &v in vs {
                let v = v as usize;
                if v < self.frozen {
                    continue;
                }
                let nb = self.neighbours(v);
                if nb.is_empty() {
                    continue;
                }
                let mean =
                    nb.iter().map(|&k| self.nodes[k as usize]).sum::<DVec2>() / nb.len() as f64;
                self.nodes[v] = mean;
            }
        }
    }
}

/// The state an operation may have to restore.
struct Undo {
    positions: Vec<(u32, DVec2)>,
    elements: Vec<(usize, Element, bool)>,
}

impl Topology<'_> {
    fn snapshot(&self, vs: &[u32], els: &[usize]) -> Undo {
        Undo {
            positions: vs.iter().map(|&v| (v, self.nodes[v as usize])).collect(),
            elements: els
                .iter()
                .map(|&e| (e, self.elements[e], self.alive[e]))
                .collect(),
        }
    }

    fn set_element(&mut self, ei: usize, e: Element, alive: bool) {
        if self.alive[ei] {
            self.remove_uses(ei);
        }
        self.elements[ei] = e;
        self.alive[ei] = alive;
        if alive {
            self.add_uses(ei);
        }
    }

    fn restore(&mut self, u: Undo) {
        for &(e, el, alive) in u.elements.iter().rev() {
            self.set_element(e, el, alive);
        }
        for (v, p) in u.positions {
            self.nodes[v as usize] = p;
        }
    }

    /// Applies `changes` (element, new corners, alive) and `moves`, relaxes the touched free
    /// nodes, and keeps the result
    /// if the irregular count over `counted` falls and the elements around stay valid with
    /// no more failures; otherwise restores everything. Returns whether it was kept.
    fn attempt(
        &mut self,
        changes: &[(usize, Element, bool)],
        moves: &[(u32, DVec2)],
        touched: &[u32],
    ) -> bool {
        let before_irr = touched
            .iter()
            .filter(|&&v| self.irregular(v as usize))
            .count();
        let region_before = self.around(touched);
        let fails_before = self.failures(&region_before);
        let worst_before = self.worst_score(&region_before);
        let els: Vec<usize> = changes.iter().map(|c| c.0).collect();
        let undo = self.snapshot(touched, &els);
        for &(ei, e, alive) in changes {
            self.set_element(ei, e, alive);
        }
        for &(v, p) in moves {
            self.nodes[v as usize] = p;
        }
        let live: Vec<u32> = touched
            .iter()
            .copied()
            .filter(|&v| !self.uses[v as usize].is_empty())
            .collect();
        let after_irr = live.iter().filter(|&&v| self.irregular(v as usize)).count();
        let out_of_range = live
            .iter()
            .any(|&v| v as usize >= self.frozen && !(3..=5).contains(&self.valence(v as usize)));
        if after_irr >= before_irr || out_of_range {
            self.restore(undo);
            return false;
        }
        self.relax(&live);
        let region = self.around(&live);
        if !self.valid(&region)
            || self.failures(&region) > fails_before
            || self.worst_score(&region) < worst_before.min(KEEP_SCORE)
        {
            self.restore(undo);
            return false;
        }
        for &v in touched {
            self.valence_now[v as usize] = self.valence(v as usize) as u32;
        }
        for &v in &live {
            self.dirty_next[v as usize] = true;
            for k in self.neighbours(v as usize) {
                self.dirty_next[k as usize] = true;
            }
        }
        true
    }
}

/// The two quads on each side of every edge shared by two live quads with an end of
/// screening valence 5 or more (only such an end can lose an edge to gain), in edge order.
fn quad_pairs(t: &Topology) -> Vec<(u32, u32, usize, usize)> {
    let mut sides: Vec<(u32, u32, usize)> = Vec::new();
    for (ei, e) in t.elements.iter().enumerate() {
        if !t.alive[ei] || corner_count(e) != 4 {
            continue;
        }
        for k in 0..4 {
            let (a, b) = (e[k], e[(k + 1) % 4]);
            if t.valence_now[a as usize].max(t.valence_now[b as usize]) >= 5 {
                sides.push((a.min(b), a.max(b), ei));
            }
        }
    }
    sides.sort_unstable();
    sides
        .windows(2)
        .filter(|w| (w[0].0, w[0].1) == (w[1].0, w[1].1))
        .map(|w| (w[0].0, w[0].1, w[0].2, w[1].2))
        .collect()
}

/// Rotates `e` so that it starts at node `v`.
fn starting_at(e: &Element, v: u32) -> Option<[u32; 4]> {
    let at = e.iter().position(|&k| k == v)?;
    Some(std::array::from_fn(|j| e[(at + j) % 4]))
}

fn try_collapse(t: &mut Topology, ei: usize) -> bool {
    let e = t.elements[ei];
    for d in 0..2 {
        let (a, b, c, dd) = (e[d], e[d + 1], e[(d + 2) % 4], e[(d + 3) % 4]);
        if (a as usize) < t.frozen || (c as usize) < t.frozen {
            continue;
        }
        if t.valence_now[a as usize] != 3 || t.valence_now[c as usize] != 3 {
            continue;
        }
        // No other element may hold both: merging would fold it.
        if t.uses[a as usize]
            .iter()
            .any(|&x| x as usize != ei && t.uses[c as usize].contains(&x))
        {
            continue;
        }
        let mut changes = vec![(ei, [NO_NODE; 4], false)];
        for &x in &t.uses[c as usize] {
            if x as usize == ei {
                continue;
            }
            let mut el = t.elements[x as usize];
            for k in el.iter_mut() {
                if *k == c {
                    *k = a;
                }
            }
            changes.push((x as usize, el, true));
        }
        let mid = 0.5 * (t.nodes[a as usize] + t.nodes[c as usize]);
        if t.attempt(&changes, &[(a, mid)], &[a, b, dd, c]) {
            return true;
        }
    }
    false
}

/// The two rotations of the edge (u, w) between quads `q1` and `q2`: the new quads and
/// the nodes whose valence changes.
fn rotations(t: &Topology, u: u32, w: u32, q1: usize, q2: usize) -> Option<[[Element; 2]; 2]> {
    // q1 = [u, w, x1, x2] and q2 = [w, u, y1, y2] counter-clockwise, or the other way round.
    let (q1, q2) = if starting_at(&t.elements[q1], u)?[1] == w {
        (q1, q2)
    } else {
        (q2, q1)
    };
    let [_, w1, x1, x2] = starting_at(&t.elements[q1], u)?;
    let [_, u2, y1, y2] = starting_at(&t.elements[q2], w)?;
    if w1 != w || u2 != u {
        return None;
    }
    let hex = [u, y1, y2, w, x1, x2];
    for i in 0..6 {
        for j in i + 1..6 {
            if hex[i] == hex[j] {
                return None;
            }
        }
    }
    Some([
        [[y1, y2, w, x1], [x1, x2, u, y1]],
        [[y2, w, x1, x2], [x2, u, y1, y2]],
    ])
}

/// What rotation `option` of the edge (u, w) would gain by the screening valences:
/// irregular free nodes among the four whose valence changes, before less after.
fn rotation_gain(t: &Topology, u: u32, w: u32, new: [u32; 2]) -> i32 {
    let irr = |v: u32, val: u32| (v as usize >= t.frozen && val != 4) as i32;
    let val = |v: u32| t.valence_now[v as usize];
    let before =
        irr(u, val(u)) + irr(w, val(w)) + irr(new[0], val(new[0])) + irr(new[1], val(new[1]));
    let after = irr(u, val(u) - 1)
        + irr(w, val(w) - 1)
        + irr(new[0], val(new[0]) + 1)
        + irr(new[1], val(new[1]) + 1);
    before - after
}

fn try_rotation(t: &mut Topology, u: u32, w: u32, q1: usize, q2: usize, option: usize) -> bool {
    let Some(options) = rotations(t, u, w, q1, q2) else {
        return false;
    };
    let [n1, n2] = options[option];
    // The new diagonal's ends are n1[0] and n1[3]; they must not be joined already.
    let (p, q) = (n1[0], n1[3]);
    if t.neighbours(p as usize).contains(&q) {
        return false;
    }
    let mut touched: Vec<u32> = n1.iter().chain(n2.iter()).copied().collect();
    touched.sort_unstable();
    touched.dedup();
    // `rotations` orders q1 before q2 by which holds u -> w; either way the pair is
    // replaced.
    t.attempt(&[(q1, n1, true), (q2, n2, true)], &[], &touched)
}

/// Lowers the count of irregular free nodes (ids from `frozen` on) of the mesh in place
/// (module doc). Nodes merged away are left unused ([`super::cleanup::drop_unused_nodes`]);
/// `elements` is compacted.
pub fn regularize(
    nodes: &mut [DVec2],
    elements: &mut Vec<Element>,
    frozen: usize,
    eg: f64,
) -> ValenceStats {
    let mut uses: Vec<Uses> = vec![Uses::new(); nodes.len()];
    for (ei, e) in elements.iter().enumerate() {
        for &k in corners(e) {
            uses[k as usize].push(ei as u32);
        }
    }
    let n = elements.len();
    let n_nodes = nodes.len();
    let mut t = Topology {
        nodes,
        elements: std::mem::take(elements),
        alive: vec![true; n],
        uses,
        valence_now: Vec::new(),
        dirty: vec![false; n_nodes],
        dirty_next: vec![false; n_nodes],
        frozen,
        eg,
    };
    t.valence_now = (0..t.nodes.len()).map(|v| t.valence(v) as u32).collect();
    let mut stats = ValenceStats::default();
    for pass in 0..PASSES {
        let mut changed = 0;
        // After the first pass, only candidates next to a change: the others would be
        // refused again.
        let open = |t: &Topology, e: &Element| {
            pass == 0 || corners(e).iter().any(|&k| t.dirty[k as usize])
        };
        for ei in 0..t.elements.len() {
            if t.alive[ei]
                && corner_count(&t.elements[ei]) == 4
                && open(&t, &t.elements[ei])
                && try_collapse(&mut t, ei)
            {
                stats.collapses += 1;
                changed += 1;
            }
        }
        // Rotations by screening gain, the largest first (edge order among equals).
        let mut candidates: Vec<(i32, u32, u32, usize, usize, usize)> = Vec::new();
        for (u, w, q1, q2) in quad_pairs(&t) {
            if !open(&t, &t.elements[q1]) && !open(&t, &t.elements[q2]) {
                continue;
            }
            let Some(options) = rotations(&t, u, w, q1, q2) else {
                continue;
            };
            for (k, [n1, _]) in options.iter().enumerate() {
                let gain = rotation_gain(&t, u, w, [n1[0], n1[3]]);
                if gain > 0 {
                    candidates.push((gain, u, w, q1, q2, k));
                }
            }
        }
        candidates.sort_by_key(|c| std::cmp::Reverse(c.0));
        for (_, u, w, q1, q2, k) in candidates {
            // An earlier operation of this pass may have changed either quad.
            let still = |q: usize| {
                t.alive[q] && corner_count(&t.elements[q]) == 4 && {
                    let c = &t.elements[q];
                    c.contains(&u) && c.contains(&w)
                }
            };
            if still(q1) && still(q2) && try_rotation(&mut t, u, w, q1, q2, k) {
                stats.rotations += 1;
                changed += 1;
            }
        }
        if changed == 0 {
            break;
        }
        std::mem::swap(&mut t.dirty, &mut t.dirty_next);
        t.dirty_next.iter_mut().for_each(|d| *d = false);
    }
    let Topology {
        elements: els,
        alive,
        ..
    } = t;
    *elements = els
        .into_iter()
        .zip(alive)
        .filter_map(|(e, a)| a.then_some(e))
        .collect();
    stats
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::Face;
    use crate::mesh::check::check_mesh;
    use crate::mesh::cleanup::drop_unused_nodes;
    use crate::mesh::Mesh;

    /// An n x n grid of unit quads: the boundary loop first (counter-clockwise from the
    /// origin, as the mesher orders loop nodes), then the interior row by row. Returns
    /// nodes, elements, the loop length and the node id at each grid point.
    fn grid(n: usize) -> (Vec<DVec2>, Vec<Element>, usize, Vec<Vec<u32>>) {
        let mut id = vec![vec![u32::MAX; n + 1]; n + 1];
        let mut nodes = Vec::new();
        let mut put = |x: usize, y: usize, nodes: &mut Vec<DVec2>| {
            id[x][y] = nodes.len() as u32;
            nodes.push(DVec2::new(x as f64, y as f64));
        };
        for x in 0..n {
            put(x, 0, &mut nodes);
        }
        for y in 0..n {
            put(n, y, &mut nodes);
        }
        for x in (1..=n).rev() {
            put(x, n, &mut nodes);
        }
        for y in (1..=n).rev() {
            put(0, y, &mut nodes);
        }
        let frozen = nodes.len();
        for y in 1..n {
            for x in 1..n {
                put(x, y, &mut nodes);
            }
        }
        let mut el = Vec::new();
        for y in 0..n {
            for x in 0..n {
                el.push([id[x][y], id[x + 1][y], id[x + 1][y + 1], id[x][y + 1]]);
            }
        }
        (nodes, el, frozen, id)
    }

    fn irregular_count(nodes: &[DVec2], el: &[Element], frozen: usize) -> usize {
        let mut nb: Vec<Vec<u32>> = vec![Vec::new(); nodes.len()];
        for e in el {
            let c = corners(e);
            for k in 0..c.len() {
                nb[c[k] as usize].push(c[(k + 1) % c.len()]);
                nb[c[(k + 1) % c.len()] as usize].push(c[k]);
            }
        }
        (frozen..nodes.len())
            .filter(|&v| {
                let mut l = nb[v].clone();
                l.sort_unstable();
                l.dedup();
                !l.is_empty() && l.len() != 4
            })
            .count()
    }

    fn check(nodes: &[DVec2], el: &[Element], frozen: usize) {
        let mut face = Face::new(1.0);
        face.outer = nodes[..frozen].to_vec();
        let mesh = Mesh {
            element_size: 1.0,
            nodes: nodes.to_vec(),
            elements: el.to_vec(),
            outer_nodes: (0..frozen as u32).collect(),
            ..Mesh::default()
        };
        check_mesh(&face, &mesh).unwrap();
    }

    #[test]
    fn a_diamond_is_collapsed_into_regular_nodes() {
        // The centre node of a 4 x 4 grid split into two valence-3 nodes joined through a
        // diamond quad to its north and south neighbours, which get valence 5.
        let (mut nodes, mut el, frozen, id) = grid(4);
        let m = id[2][2];
        let c = nodes.len() as u32;
        nodes.push(nodes[m as usize] + DVec2::new(0.3, 0.0));
        nodes[m as usize].x -= 0.3;
        for e in el.iter_mut() {
            let east = corners(e).iter().any(|&k| nodes[k as usize].x > 2.5);
            if east && e.contains(&m) {
                e.iter_mut().filter(|k| **k == m).for_each(|k| *k = c);
            }
        }
        el.push([m, id[2][1], c, id[2][3]]);
        check(&nodes, &el, frozen);
        assert_eq!(irregular_count(&nodes, &el, frozen), 4);
        let st = regularize(&mut nodes, &mut el, frozen, 1.0);
        assert_eq!(st.collapses, 1, "{st:?}");
        drop_unused_nodes(&mut nodes, &mut el, frozen);
        check(&nodes, &el, frozen);
        assert_eq!(irregular_count(&nodes, &el, frozen), 0);
        assert_eq!(el.len(), 16);
    }

    #[test]
    fn a_turned_edge_is_turned_back() {
        // The edge between two interior quads of a 4 x 4 grid turned to a diagonal of
        // their hexagon: its ends drop to valence 3, the diagonal's ends rise to 5.
        let (mut nodes, mut el, frozen, id) = grid(4);
        let (u, w) = (id[2][1], id[2][2]);
        let q1 = el
            .iter()
            .position(|e| e == &[id[1][1], u, w, id[1][2]])
            .unwrap();
        let q2 = el
            .iter()
            .position(|e| e == &[u, id[3][1], id[3][2], w])
            .unwrap();
        // Hexagon id[1][1], u, id[3][1], id[3][2], w, id[1][2]: diagonal id[1][1]-id[3][2].
        // u and w move off the diagonal's side so that both new quads are convex.
        el[q1] = [id[1][1], u, id[3][1], id[3][2]];
        el[q2] = [id[1][1], id[3][2], w, id[1][2]];
        nodes[u as usize].y -= 0.25;
        nodes[w as usize].y += 0.25;
        check(&nodes, &el, frozen);
        let before = irregular_count(&nodes, &el, frozen);
        assert_eq!(before, 4);
        let st = regularize(&mut nodes, &mut el, frozen, 1.0);
        assert!(st.rotations >= 1, "{st:?}");
        check(&nodes, &el, frozen);
        assert_eq!(irregular_count(&nodes, &el, frozen), 0);
        // Loop nodes never move.
        let (fresh, ..) = grid(4);
        assert_eq!(nodes[..frozen], fresh[..frozen]);
    }

    #[test]
    fn a_regular_grid_is_left_alone() {
        let (mut nodes, mut el, frozen, _) = grid(5);
        let (n0, e0) = (nodes.clone(), el.clone());
        let st = regularize(&mut nodes, &mut el, frozen, 1.0);
        assert_eq!(st, ValenceStats::default());
        assert_eq!((nodes, el), (n0, e0));
    }
}
