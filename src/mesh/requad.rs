//! Small polygons of the mesh re-split into quads. Two triangles a few elements apart and
//! the quads between them form a polygon with an even number of sides (4 + 2k for k
//! quads), which k + 1 quads fill by diagonals between its corners: one element fewer, no
//! triangle. The best such split is found by dynamic programming over the polygon's
//! diagonals ([`quadrangulate`]); it is tried as it stands, then with the polygon's free
//! corners moved by the smoothing stage's local max-min search
//! ([`super::smooth::optimize_failing_nodes`]) and the orthogonality pass
//! ([`super::orthogonal::orthogonalize`]) on a copy of the elements round it. The walks of
//! [`super::cleanup`] try one split sequence along the path, judged by angles before any
//! node moves; this tries every split, with the nodes moved, judged by what it leaves.
//! The quality gate ([`super::gate`]) runs it last, on the triangles smoothing left and
//! those the gate made.
//!
//! A change is kept only where the elements it touches fail min_length, max_edge, an angle
//! criterion and any criterion no more often than before, as the quality report counts them
//! (crate::quality): a triangle is never traded for a failing element; where no free node
//! becomes irregular (valence other than 4) that was not; and where the face's eq. 18
//! condition number does not fall ([`Guard`]). Every new quad is convex by the exact
//! predicate, and no loop node moves, so the mesh stays valid. Measured over the example
//! faces (the mesher benchmark): 98 -> 88 triangles, rotor_face287 16 -> 12 of 212, for
//! 0.4 % more of the mesher's instructions. The mesher's last pass
//! ([`remove_far_triangle_pairs`]) takes paths of up to [`LATE_PATH_QUADS`] quads and
//! splits with concave quads for the node search to mend. On a face still above 5 %
//! triangles, or above the target, a pair may also be re-split round one new node
//! ([`steiner`]).

mod steiner;
pub use steiner::{remove_pairs_round_new_node, remove_pairs_round_new_node_above_target};

use super::limits;
use super::shape::{exactly_convex, score};
use super::{corners, Element, Mesh, NO_NODE};
use crate::quality::report::{condition_number, ConditionTerms};
use crate::quality::{
    element_failures, element_metrics, ConditionWeights, ElementJudge, Thresholds, CRITERION_NAMES,
};
use glam::{DVec2, DVec3};
use std::collections::{BTreeMap, HashMap};

/// Most quads on the path between two triangles (the polygon then has at most 16
/// corners). Measured over the example faces: 4 -> 6 paired abc_0_13_face7's two last
/// triangles (4 -> 2 of 169) for 0.3 % more of the mesher's instructions; 8 paired no more
/// at three times that.
const MAX_PATH_QUADS: usize = 6;

/// Longest path (elements, the two triangles included) on which [`resplit`] moves nodes.
const MAX_SEARCH_SLOTS: usize = 6;

/// [`MAX_PATH_QUADS`] and [`MAX_SEARCH_SLOTS`] of the last pass over a face above the
/// triangle target ([`remove_far_triangle_pairs`]), which runs on few faces: there the
/// split may also start from concave quads ([`quadrangulate`]'s `relaxed`) that the node
/// search must make convex, with no bound on how far behind it starts ([`MAX_BEHIND`]).
/// Measured over the example faces: caxif_as1_lbracket_face2's two triangles, 9 quads
/// apart, pair (2 -> 0 of 187 -> 185: the path encloses a free node, which goes); 8 quads
/// pair nothing, 12 nothing more (nor 18 on abc_0_13_face15, whose two triangles are 14
/// quads apart round a hole: every split there leaves more irregular or failing elements).
const LATE_PATH_QUADS: usize = 9;
const LATE_SEARCH_SLOTS: usize = LATE_PATH_QUADS + 2;

/// Paths tried per triangle, nearest first.
const MAX_PATHS: usize = 6;

/// How many more failing elements a split's quads may have than the elements they replace
/// before the node search ([`resplit`]) is tried on it (the pass above the target has no
/// such bound: lbracket_face2's pair starts 8 behind).
const MAX_BEHIND: isize = 3;

/// Free slots per node in [`Incidence`]: room for the elements a re-split adds round a node
/// before the overflow map is needed.
const SLACK: usize = 2;

const NONE: u32 = u32::MAX;

/// Which elements use each node: a flat list per node with some slack, stale entries (an
/// element that no longer uses the node) skipped on reading and reused on writing, and an
/// ordered overflow map for nodes that outgrow their list. Built only where there are
/// triangles to pair, in two passes over the elements.
struct Incidence {
    /// Where each node's list starts in `slots` (usize: a mesh near the u32 node limit has
    /// more corner entries than u32 counts).
    offsets: Vec<usize>,
    slots: Vec<u32>,
    overflow: BTreeMap<u32, Vec<u32>>,
}

impl Incidence {
    fn new(node_count: usize, elements: &[Element]) -> Incidence {
        let mut offsets = vec![0usize; node_count + 1];
        for e in elements {
            for &k in corners(e) {
                offsets[k as usize + 1] += 1;
            }
        }
        for i in 0..node_count {
            offsets[i + 1] += offsets[i] + SLACK;
        }
        let mut fill: Vec<usize> = offsets[..node_count].to_vec();
        let mut slots = vec![NONE; offsets[node_count]];
        for (i, e) in elements.iter().enumerate() {
            for &k in corners(e) {
                let f = &mut fill[k as usize];
                slots[*f] = i as u32;
                *f += 1;
            }
        }
        Incidence {
            offsets,
            slots,
            overflow: BTreeMap::new(),
        }
    }

    fn list(&self, v: u32) -> &[u32] {
        let v = v as usize;
        if v + 1 < self.offsets.len() {
            &self.slots[self.offsets[v]..self.offsets[v + 1]]
        } else {
            &[]
        }
    }

    /// Element slots that use node `v` now (`elements` is the current mesh).
    fn of<'a>(&'a self, v: u32, elements: &'a [Element]) -> impl Iterator<Item = u32> + 'a {
        let extra: &[u32] = self.overflow.get(&v).map_or(&[], |l| l.as_slice());
        self.list(v)
            .iter()
            .chain(extra)
            .copied()
            .filter(move |&s| s != NONE && corners(&elements[s as usize]).contains(&v))
    }

    /// The element other than `x` that has the edge (a, b).
    fn across(&self, elements: &[Element], x: u32, a: u32, b: u32) -> Option<u32> {
        self.of(a, elements)
            .find(|&y| y != x && corners(&elements[y as usize]).contains(&b))
    }

    /// Records every corner of the element in slot `s`.
    fn insert_element(&mut self, s: u32, elements: &[Element]) {
        for &k in corners(&elements[s as usize]) {
            self.insert(k, s, elements);
        }
    }

    /// Records that slot `s` uses node `v` (`elements[s]` already holds it).
    fn insert(&mut self, v: u32, s: u32, elements: &[Element]) {
        let vi = v as usize;
        if vi + 1 < self.offsets.len() {
            let range = self.offsets[vi]..self.offsets[vi + 1];
            let list = &mut self.slots[range];
            if list.contains(&s) {
                return;
            }
            if let Some(free) = list
                .iter_mut()
                .find(|x| **x == NONE || !corners(&elements[**x as usize]).contains(&v))
            {
                *free = s;
                return;
            }
        }
        let extra = self.overflow.entry(v).or_default();
        if !extra.contains(&s) {
            extra.push(s);
        }
    }
}

/// The boundary of the union of `set` (element slots), counter-clockwise, as node ids;
/// `None` unless it is one simple cycle (each node once).
pub(crate) fn union_boundary(elements: &[Element], set: &[u32]) -> Option<Vec<u32>> {
    let mut directed: Vec<(u32, u32)> = Vec::with_capacity(4 * set.len());
    for &s in set {
        let c = corners(&elements[s as usize]);
        for k in 0..c.len() {
            directed.push((c[k], c[(k + 1) % c.len()]));
        }
    }
    let boundary: Vec<(u32, u32)> = directed
        .iter()
        .copied()
        .filter(|&(a, b)| !directed.contains(&(b, a)))
        .collect();
    let mut cycle = Vec::with_capacity(boundary.len());
    let mut at = boundary.first()?.0;
    for _ in 0..boundary.len() {
        let mut next = boundary.iter().filter(|e| e.0 == at);
        let (_, b) = *next.next()?;
        if next.next().is_some() {
            return None;
        }
        cycle.push(at);
        at = b;
    }
    let mut sorted = cycle.clone();
    sorted.sort_unstable();
    sorted.dedup();
    (at == cycle[0] && sorted.len() == cycle.len()).then_some(cycle)
}

/// How many of the elements of `mesh` fail min_length, max_edge, any angle criterion, and
/// any criterion at all, as the quality report has them (Table I defaults, in (u, v)): the
/// figures the mesher benchmark reports per face.
/// A mesh of just these elements and their corners: the quality report's own formulas and
/// tolerances apply to it.
pub(crate) fn local_mesh(nodes: &[DVec2], elements: &[Element], eg: f64) -> Mesh {
    let mut ids: Vec<u32> = elements.iter().flat_map(|e| corners(e).to_vec()).collect();
    ids.sort_unstable();
    ids.dedup();
    let local = |k: u32| ids.binary_search(&k).map_or(0, |i| i as u32);
    Mesh {
        element_size: eg,
        nodes: ids.iter().map(|&k| nodes[k as usize]).collect(),
        elements: elements
            .iter()
            .map(|e| {
                let c = corners(e);
                let mut m = [NO_NODE; 4];
                for (slot, &k) in m.iter_mut().zip(c) {
                    *slot = local(k);
                }
                m
            })
            .collect(),
        ..Mesh::default()
    }
}

pub(crate) fn failures_of(mesh: &Mesh) -> Fails {
    let groups = failure_groups();
    let mut count = [0usize; 4];
    for mask in element_failures(mesh, &Thresholds::default()) {
        for (c, g) in count.iter_mut().zip(groups) {
            *c += usize::from(mask & g != 0);
        }
    }
    count
}

/// The criterion bits of each group of [`failures_of`] in a failure mask: min_length,
/// max_edge, any angle criterion, any criterion.
fn failure_groups() -> [u16; 4] {
    let bit = |name: &str| {
        CRITERION_NAMES
            .iter()
            .position(|n| *n == name)
            .map_or(0u16, |i| 1 << i)
    };
    let angle = CRITERION_NAMES
        .iter()
        .enumerate()
        .filter(|(_, n)| n.contains("angle"))
        .fold(0u16, |m, (i, _)| m | (1 << i));
    [bit("min_length"), bit("max_edge"), angle, u16::MAX]
}

/// [`failures_of`] of one element, from the report's metrics with the Table I defaults (no
/// rounding allowance: a search's estimate; [`failures_of`] decides), and whether every
/// corner is within 10 degrees of ideal.
fn element_fails(pts: &[DVec2], eg: f64) -> (Fails, bool) {
    let mut p = [glam::DVec3::ZERO; 4];
    for (q, x) in p.iter_mut().zip(pts) {
        *q = x.extend(0.0);
    }
    let m = element_metrics(&p[..pts.len()]);
    let quad = pts.len() == 4;
    let ml = m.min_length < limits::MIN_LENGTH_FACTOR * eg;
    let me = m.max_edge > limits::MAX_EDGE_FACTOR * eg;
    let (lo, hi) = limits::angles_deg(pts.len());
    let angle = m.min_angle_deg < lo || m.max_angle_deg > hi;
    let other = m.inverted
        || (quad && m.scaled_jacobian < limits::MIN_SCALED_JACOBIAN)
        || m.aspect_ratio > limits::MAX_ASPECT_RATIO
        || m.skew_deg > limits::MAX_SKEW_DEG
        || m.taper.is_some_and(|t| t > limits::MAX_TAPER);
    let f = [ml, me, angle || m.inverted, ml || me || angle || other];
    let ideal = if quad { 90.0 } else { 60.0 };
    let near = !m.inverted && m.min_angle_deg >= ideal - 10.0 && m.max_angle_deg <= ideal + 10.0;
    (f.map(usize::from), near)
}

/// What eq. 18's condition number is made of, summed over some elements: their count,
/// those with every angle near ideal, those of mean edge above 0.9 Eg, the sum of inverse
/// scaled Jacobians (infinite if one is not positive) and the quads. Sums of regions add
/// up to the mesh's, so a change is judged by what it does to the whole face's number.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Totals {
    n: f64,
    near: f64,
    sized: f64,
    inverse_sj: f64,
    quads: f64,
}

impl Totals {
    /// The totals of `elements`, from corner cosines and sines in (u, v) (the report's
    /// definitions, without its inverse trigonometric calls: the guard sums whole faces).
    fn of(nodes: &[DVec2], elements: &[Element], eg: f64) -> Totals {
        let mut t = Totals {
            n: 0.0,
            near: 0.0,
            sized: 0.0,
            inverse_sj: 0.0,
            quads: 0.0,
        };
        for e in elements {
            let (p, n) = super::corner_points(nodes, e);
            let p = &p[..n];
            t.n += 1.0;
            let quad = n == 4;
            t.quads += f64::from(u8::from(quad));
            // Corners within 10 degrees of ideal: cosines between cos(ideal + 10) and
            // cos(ideal - 10).
            let (lo, hi) = if quad {
                (100f64.to_radians().cos(), 80f64.to_radians().cos())
            } else {
                (70f64.to_radians().cos(), 50f64.to_radians().cos())
            };
            let (mut near, mut sine, mut perimeter) = (true, f64::INFINITY, 0.0);
            for k in 0..n {
                let a = p[k] - p[(k + n - 1) % n];
                let b = p[(k + 1) % n] - p[k];
                let ll = a.length() * b.length();
                let cos = -a.dot(b) / ll;
                near &= cos >= lo && cos <= hi;
                sine = sine.min(a.perp_dot(b) / ll);
                perimeter += b.length();
            }
            // Verdict's scaled Jacobian in the plane: the least corner sine of a quad,
            // (2 / sqrt 3) times the sine of a triangle's least angle (its least sine).
            let sj = if quad { sine } else { 2.0 / 3f64.sqrt() * sine };
            t.near += f64::from(u8::from(near && sine > 0.0));
            t.sized += f64::from(u8::from(perimeter / n as f64 > 0.9 * eg));
            t.inverse_sj += if sj > 0.0 { 1.0 / sj } else { f64::INFINITY };
        }
        t
    }

    /// `self` with the elements of `old` replaced by those of `new`.
    fn replace(&self, old: &Totals, new: &Totals) -> Totals {
        Totals {
            n: self.n - old.n + new.n,
            near: self.near - old.near + new.near,
            sized: self.sized - old.sized + new.sized,
            inverse_sj: self.inverse_sj - old.inverse_sj + new.inverse_sj,
            quads: self.quads - old.quads + new.quads,
        }
    }

    /// Eq. 18 with the default weights.
    fn condition_number(&self) -> f64 {
        if !(self.n > 0.0 && self.inverse_sj.is_finite()) {
            return 0.0;
        }
        let terms = ConditionTerms {
            angle: self.near / self.n,
            size: self.sized / self.n,
            distortion: self.n / self.inverse_sj,
            quad: self.quads / self.n,
        };
        condition_number(&terms, &ConditionWeights::default()).unwrap_or(0.0)
    }
}

/// The face's [`Totals`], worked out the first time a change needs them and kept current
/// as changes are made.
struct Guard {
    totals: Option<Totals>,
    /// Whether the condition number is guarded at all (see [`Pass::OverLimit`]).
    enforce: bool,
}

impl Guard {
    fn new(enforce: bool) -> Guard {
        Guard {
            totals: None,
            enforce,
        }
    }

    /// Whether replacing the elements summed in `old` by those in `new` leaves the face's
    /// condition number no lower; if so the totals take the change.
    fn admit(
        &mut self,
        nodes: &[DVec2],
        elements: &[Element],
        dead: &[bool],
        eg: f64,
        old: &Totals,
        new: &Totals,
    ) -> bool {
        if !self.enforce {
            return true;
        }
        let now = *self.totals.get_or_insert_with(|| {
            let live: Vec<Element> = elements
                .iter()
                .zip(dead)
                .filter(|(_, &d)| !d)
                .map(|(e, _)| *e)
                .collect();
            Totals::of(nodes, &live, eg)
        });
        let next = now.replace(old, new);
        if next.condition_number() < now.condition_number() {
            return false;
        }
        self.totals = Some(next);
        true
    }
}

/// Failing elements per group of [`failures_of`]; the last is "any criterion".
pub(crate) type Fails = [usize; 4];
const ANY: usize = 3;

/// Whether `new` fails no group more often than `old`.
pub(crate) fn no_worse(new: &Fails, old: &Fails) -> bool {
    new.iter().zip(old).all(|(n, o)| n <= o)
}

/// Drops the slots marked dead, keeping the order of the others.
fn compact(elements: &mut Vec<Element>, dead: &[bool]) {
    let mut k = 0;
    elements.retain(|_| {
        k += 1;
        !dead[k - 1]
    });
}

fn is_triangle(e: &Element) -> bool {
    e[3] == NO_NODE
}

/// The path of a breadth-first search from its start to `goal`, reached from entry
/// `head`: the entries' elements back along `entry`'s links (element, entry it was
/// reached from; `usize::MAX` at the start), start first.
pub(crate) fn path_back(goal: u32, head: usize, entry: impl Fn(usize) -> (u32, usize)) -> Vec<u32> {
    let mut path = vec![goal];
    let mut i = head;
    while i != usize::MAX {
        let (x, from) = entry(i);
        path.push(x);
        i = from;
    }
    path.reverse();
    path
}

/// Shortest element paths from triangle `t` through `min_quads` to `max_quads` quads to
/// another live triangle, nearest first (breadth-first in element edge order, so
/// deterministic); each is [t, quads..., goal] with at least one quad unless `adjacent`
/// (adjacent triangles merge into a quad or not at all, which is cleanup's business, save
/// in the pass over a face above the triangle limit).
fn paths_from(
    t: u32,
    elements: &[Element],
    dead: &[bool],
    inc: &Incidence,
    stamps: &mut Stamps,
    adjacent: bool,
    (min_quads, max_quads): (usize, usize),
) -> Vec<Vec<u32>> {
    stamps.next();
    let mut paths = Vec::new();
    // (element, entry it was reached from, quads on the path up to it)
    let mut seen: Vec<(u32, usize, usize)> = vec![(t, usize::MAX, 0)];
    let mut head = 0;
    while head < seen.len() {
        let (x, _, depth) = seen[head];
        let c = corners(&elements[x as usize]);
        for k in 0..c.len() {
            let Some(y) = inc.across(elements, x, c[k], c[(k + 1) % c.len()]) else {
                continue;
            };
            if dead[y as usize] || y == t {
                continue;
            }
            // A goal triangle may be reached again by another way round; a quad is
            // entered once.
            if is_triangle(&elements[y as usize]) {
                if depth >= min_quads.max(1) || adjacent {
                    paths.push(path_back(y, head, |i| (seen[i].0, seen[i].1)));
                    if paths.len() == MAX_PATHS {
                        return paths;
                    }
                }
            } else if depth < max_quads && stamps.mark(y) {
                seen.push((y, head, depth + 1));
            }
        }
        head += 1;
    }
    paths
}

/// Visit marks for [`paths_from`]: a generation stamp per element slot, so a search costs
/// what it visits.
struct Stamps {
    stamp: Vec<u32>,
    generation: u32,
}

impl Stamps {
    fn new(slots: usize) -> Stamps {
        Stamps {
            stamp: vec![0; slots],
            generation: 0,
        }
    }

    fn next(&mut self) {
        self.generation += 1;
    }

    /// Marks slot `x` visited; false if it was already.
    fn mark(&mut self, x: u32) -> bool {
        let s = &mut self.stamp[x as usize];
        let fresh = *s != self.generation;
        *s = self.generation;
        fresh
    }
}

/// A re-split of a polygon of the mesh: its quads (one per slot, from the first) and the
/// free nodes that move, with their new places.
struct Resplit {
    quads: Vec<Element>,
    moved: Vec<(u32, DVec2)>,
    /// [`Totals`] of the touched elements before and after.
    totals: (Totals, Totals),
}

/// The split of `poly`, the polygon of the elements in `slots`, into quads
/// ([`quadrangulate`]) that [`resplit`] may try: `None` if there is none, if it is the
/// elements as they are, or (where the pass keeps the guard) if it makes more free nodes
/// irregular. Worked out once per path: both tries of [`resplit`] (as it stands, then with
/// the search) start from the same split of the same nodes, since a refused try moves
/// nothing.
#[allow(clippy::too_many_arguments)]
fn split_to_try(
    nodes: &[DVec2],
    elements: &[Element],
    dead: &[bool],
    inc: &Incidence,
    slots: &[u32],
    poly: &[u32],
    frozen: usize,
    pass: Pass,
    memo: &mut Judgements,
) -> Option<Vec<Element>> {
    // Concave quads only on the last pass, where the node search follows every split and
    // must make them convex ([`resplit`] checks).
    let quads = quadrangulate(nodes, poly, memo, pass.relaxed())?;
    // The same quads again: only the node moves, which smoothing has tried already.
    if quads.len() == slots.len()
        && quads.iter().all(|q| {
            slots
                .iter()
                .any(|&s| same_corners(q, &elements[s as usize]))
        })
    {
        return None;
    }
    if pass.keeps_regular() && more_irregular(elements, dead, inc, slots, poly, &quads, frozen) {
        return None;
    }
    Some(quads)
}

/// Whether replacing the elements in `slots` by `quads` (a split of their polygon `poly`)
/// leaves more free nodes irregular (valence other than 4). A free node's valence is the
/// size of its star, which the split changes only at the polygon's corners; a node the
/// split adds inside (valence 4 by construction) is not counted.
fn more_irregular(
    elements: &[Element],
    dead: &[bool],
    inc: &Incidence,
    slots: &[u32],
    poly: &[u32],
    quads: &[Element],
    frozen: usize,
) -> bool {
    let irregular = |count: &dyn Fn(u32) -> usize| {
        poly.iter()
            .filter(|&&v| v as usize >= frozen && count(v) != 4)
            .count()
    };
    let star = |v: u32| inc.of(v, elements).filter(|&x| !dead[x as usize]).count();
    let in_slots = |v: u32| {
        slots
            .iter()
            .filter(|&&x| corners(&elements[x as usize]).contains(&v))
            .count()
    };
    let in_quads = |v: u32| quads.iter().filter(|q| q.contains(&v)).count();
    irregular(&|v| star(v) - in_slots(v) + in_quads(v)) > irregular(&star)
}

/// The split `quads` of `poly`, the polygon of the elements in `slots` ([`split_to_try`]);
/// with `search`, the polygon's free nodes then moved by the local max-min search over
/// their stars. `None` unless the elements it touches fail no group of [`failures_of`]
/// more often than before.
#[allow(clippy::too_many_arguments)]
fn resplit(
    nodes: &[DVec2],
    elements: &[Element],
    dead: &[bool],
    inc: &Incidence,
    slots: &[u32],
    poly: &[u32],
    quads: &[Element],
    (frozen, eg): (usize, f64),
    search: bool,
    pass: Pass,
    memo: &mut Judgements,
    extra: Option<u32>,
) -> Option<Resplit> {
    // The node search only on short paths: on paths of 5 and 6 quads it cost 0.5 % of the
    // mesher's instructions over the example faces and won no pair there.
    if search && slots.len() > pass.max_search_slots() {
        return None;
    }
    // (The last pass has no such bound: caxif_as1_lbracket_face2's pair starts 8 behind.)
    if search && !pass.relaxed() {
        // A split whose quads fail far more often than the elements they replace is out of
        // the search's reach (measured over the example faces: no pair it removed started
        // more than 3 failing elements behind); skip the search's cost there. (Decided
        // before the region is gathered: it depends on the path's elements alone.)
        let behind = quads
            .iter()
            .map(|q| memo.fails(&q.map(|k| nodes[k as usize]))[ANY])
            .sum::<usize>() as isize
            - slots
                .iter()
                .map(|&x| element_fails(&corner_pts(nodes, &elements[x as usize]), eg).0[ANY])
                .sum::<usize>() as isize;
        if behind > MAX_BEHIND {
            return None;
        }
    }
    // The region: the polygon's elements and the stars of its free nodes, which may move.
    // (A second ring of free nodes moved too paired fewer triangles over the example
    // faces, at twice the cost.)
    let mut free: Vec<u32> = if search {
        poly.iter()
            .copied()
            .filter(|&v| v as usize >= frozen)
            .chain(extra)
            .collect()
    } else {
        Vec::new()
    };
    free.sort_unstable();
    let mut region: Vec<u32> = slots.to_vec();
    for &v in &free {
        region.extend(inc.of(v, elements).filter(|&x| !dead[x as usize]));
    }
    region.sort_unstable();
    region.dedup();
    let around: Vec<Element> = region
        .iter()
        .filter(|x| !slots.contains(x))
        .map(|&x| elements[x as usize])
        .collect();
    let mut before = around.clone();
    before.extend(slots.iter().map(|&x| elements[x as usize]));
    let old = memo.failures(nodes, &before);
    // A local copy of the region's corners, so the searches cost what the region has; the
    // free nodes last, so they are a range.
    let mut fixed: Vec<u32> = before
        .iter()
        .flat_map(|e| corners(e).to_vec())
        .filter(|k| free.binary_search(k).is_err())
        .collect();
    fixed.sort_unstable();
    fixed.dedup();
    let ids: Vec<u32> = fixed.iter().chain(&free).copied().collect();
    let local = |k: u32| match free.binary_search(&k) {
        Ok(i) => (fixed.len() + i) as u32,
        Err(_) => fixed.binary_search(&k).map_or(0, |i| i as u32),
    };
    let remap = |e: &Element| {
        let mut m = [NO_NODE; 4];
        for (slot, &k) in m.iter_mut().zip(corners(e)) {
            *slot = local(k);
        }
        m
    };
    let mut pts: Vec<DVec2> = ids.iter().map(|&k| nodes[k as usize]).collect();
    let mut after: Vec<Element> = around.iter().map(remap).collect();
    after.extend(quads.iter().map(remap));
    if search {
        // The max-min search makes the new quads pass where it can; the orthogonality
        // pass then squares their corners, which eq. 18's M_ang counts and the triangles
        // it replaces often had (it makes no element fail).
        let movable: Vec<u32> = free.iter().map(|&v| local(v)).collect();
        super::smooth::optimize_failing_nodes(&mut pts, &after, &movable, eg, 1.0 / 3.0);
        super::orthogonal::orthogonalize(&mut pts, &after, fixed.len()..ids.len(), eg);
    }
    if !after.iter().all(|e| exactly_convex(&pts, corners(e))) {
        return None;
    }
    let fails = memo.failures(&pts, &after);
    if !no_worse(&fails, &old) {
        return None;
    }
    // As many min_length failures may still be more of them avoidable: a split that moves
    // a short side off a fixed one.
    let frozen_local = |k: u32| (ids[k as usize] as usize) < frozen;
    let avoidable = avoidable_short(&pts, &after, frozen_local, eg);
    if avoidable > 0 && avoidable > avoidable_short(nodes, &before, |k| (k as usize) < frozen, eg) {
        return None;
    }
    let totals = (Totals::of(nodes, &before, eg), Totals::of(&pts, &after, eg));
    let moved = free
        .iter()
        .map(|&v| (v, pts[local(v) as usize]))
        .filter(|&(v, p)| p != nodes[v as usize])
        .collect();
    Some(Resplit {
        quads: quads.to_vec(),
        moved,
        totals,
    })
}

/// Elements of `elements` failing min_length with no side shorter than Eg / sqrt(2)
/// between two fixed nodes (`fixed`): the failures no free node forces, as
/// [`super::forced`] and [`super::lift`] count them.
fn avoidable_short(
    nodes: &[DVec2],
    elements: &[Element],
    fixed: impl Fn(u32) -> bool,
    eg: f64,
) -> usize {
    let short_side = eg * std::f64::consts::FRAC_1_SQRT_2;
    elements
        .iter()
        .filter(|e| {
            let c = corners(e);
            let mut p = [DVec2::ZERO; 4];
            for (q, &k) in p.iter_mut().zip(c) {
                *q = nodes[k as usize];
            }
            let p = &p[..c.len()];
            super::shape::min_length(p) < limits::MIN_LENGTH_FACTOR * eg
                && !(0..c.len()).any(|k| {
                    let (a, b) = (c[k], c[(k + 1) % c.len()]);
                    fixed(a) && fixed(b) && p[k].distance(p[(k + 1) % c.len()]) < short_side
                })
        })
        .count()
}

/// An element's corner positions.
fn corner_pts(nodes: &[DVec2], e: &Element) -> Vec<DVec2> {
    corners(e).iter().map(|&k| nodes[k as usize]).collect()
}

/// Whether two quads have the same corners in the same cyclic order.
fn same_corners(a: &Element, b: &Element) -> bool {
    (0..4).any(|r| (0..4).all(|k| a[k] == b[(k + r) % 4]))
}

/// Puts `r` in place of the elements in `slots` (as many quads or one fewer: the last slot
/// is then marked dead) and moves its nodes.
fn apply(
    nodes: &mut [DVec2],
    elements: &mut [Element],
    dead: &mut [bool],
    inc: &mut Incidence,
    slots: &[u32],
    r: Resplit,
) {
    for (v, p) in r.moved {
        nodes[v as usize] = p;
    }
    for (i, &s) in slots.iter().enumerate() {
        match r.quads.get(i) {
            Some(&q) => {
                elements[s as usize] = q;
                inc.insert_element(s, elements);
            }
            None => dead[s as usize] = true,
        }
    }
}

/// What [`quadrangulate`] asks of a candidate quad: its [`element_fails`] and score.
#[derive(Clone, Copy)]
struct Judgement {
    fails: Fails,
    near: bool,
    score: f64,
}

/// The elements the passes over one mesh have judged, by their corner positions' bit
/// patterns: for a
/// candidate quad of [`quadrangulate`], whether it is strictly convex by the exact
/// predicate and, if so (or once the last pass asks for a concave one, [`Quad`]), its
/// [`Judgement`]; for an element a split is judged by, its
/// failure mask as the quality report has it ([`ElementJudge`]). All are pure functions
/// of the corner positions and Eg (fixed for the mesh). The pass after the gate's
/// ([`remove_triangle_pairs_over_limit`], [`remove_triangle_pairs_above_target`]) meets
/// the polygons the gate's pass refused again, nodes unmoved, so most of its elements
/// come up again; each is judged once. (Keyed by positions, not node ids, so a moved node
/// can never return a stale judgement. Measured on nx_piattello_face36: 766 quad
/// judgements per pass, 660 distinct, the second pass the same 660.) Hashed by foldhash's
/// fixed-seed hasher: the keys are a few hundred per pass, and SipHash cost more than the
/// judgements it saved.
pub struct Judgements {
    eg: f64,
    judged: FastMap<Quad>,
    masks: FastMap<u16>,
    report: ElementJudge,
    groups: [u16; 4],
}

/// A candidate quad of [`quadrangulate`] as judged: a concave one's [`Judgement`] only
/// once the last pass, which may take concave quads, has asked for it (the other passes
/// never pay for it).
#[derive(Clone, Copy)]
enum Quad {
    Convex(Judgement),
    Concave(Option<Judgement>),
}

type FastMap<V> = HashMap<[u64; 8], V, foldhash::fast::FixedState>;

impl Judgements {
    /// No element judged yet, at element size `eg`.
    pub fn new(eg: f64) -> Judgements {
        Judgements {
            eg,
            judged: FastMap::default(),
            masks: FastMap::default(),
            report: ElementJudge::new(&Thresholds::default(), eg),
            groups: failure_groups(),
        }
    }

    /// Room for the judgements of a small face's passes, made at the first pass that has
    /// pairs to try (most meshes have none): growing the maps from empty rehashed every
    /// key several times (2.4 % of nx_piattello_face36's instructions).
    fn reserve(&mut self) {
        if self.judged.capacity() == 0 {
            self.judged.reserve(1024);
            self.masks.reserve(256);
        }
    }

    /// The key of an element with corners `p` (a triangle's fourth corner all ones, a NaN
    /// no node has).
    fn key(p: &[DVec2]) -> [u64; 8] {
        std::array::from_fn(|i| {
            p.get(i / 2)
                .map_or(u64::MAX, |c| if i % 2 == 0 { c.x } else { c.y }.to_bits())
        })
    }

    /// The judgement of quad `q` (node ids into `nodes`) and whether it is strictly convex
    /// by the exact predicate; `None` for a concave quad unless `relaxed`.
    fn judge(&mut self, nodes: &[DVec2], q: &[u32; 4], relaxed: bool) -> Option<(Judgement, bool)> {
        let p = q.map(|k| nodes[k as usize]);
        let eg = self.eg;
        let of = |p: &[DVec2; 4]| {
            let (fails, near) = element_fails(p, eg);
            Judgement {
                fails,
                near,
                score: score(p, eg),
            }
        };
        let quad = self.judged.entry(Self::key(&p)).or_insert_with(|| {
            if exactly_convex(nodes, q) {
                Quad::Convex(of(&p))
            } else {
                Quad::Concave(None)
            }
        });
        match quad {
            Quad::Convex(j) => Some((*j, true)),
            Quad::Concave(_) if !relaxed => None,
            Quad::Concave(j) => Some((*j.get_or_insert_with(|| of(&p)), false)),
        }
    }

    /// [`element_fails`] of the quad with corners `p`.
    fn fails(&mut self, p: &[DVec2; 4]) -> Fails {
        match self.judged.get(&Self::key(p)) {
            Some(Quad::Convex(j) | Quad::Concave(Some(j))) => j.fails,
            _ => element_fails(p, self.eg).0,
        }
    }

    /// [`failures_of`] the mesh of `elements` (ids into `nodes`) would give, element by
    /// element.
    fn failures(&mut self, nodes: &[DVec2], elements: &[Element]) -> Fails {
        let mut count = [0usize; 4];
        for e in elements {
            let c = corners(e);
            let mut p = [DVec2::ZERO; 4];
            for (q, &k) in p.iter_mut().zip(c) {
                *q = nodes[k as usize];
            }
            let p = &p[..c.len()];
            let report = &self.report;
            let mask = *self.masks.entry(Self::key(p)).or_insert_with(|| {
                let mut xyz = [DVec3::ZERO; 4];
                for (x, q) in xyz.iter_mut().zip(p) {
                    *x = q.extend(0.0);
                }
                report.mask(&xyz[..p.len()])
            });
            for (n, g) in count.iter_mut().zip(self.groups) {
                *n += usize::from(mask & g != 0);
            }
        }
        count
    }
}

/// Most polygon corners [`quadrangulate`] takes on (its cost grows with the fourth power):
/// the polygon of [`LATE_PATH_QUADS`] quads and two triangles.
const MAX_DP_CORNERS: usize = 4 + 2 * LATE_PATH_QUADS;

/// What a concave quad costs a relaxed split ([`quadrangulate`]), in failing quads: more
/// than a convex split of [`MAX_DP_CORNERS`] corners can fail, so a concave quad is chosen
/// only where no split is convex.
const CONCAVE_COST: usize = MAX_DP_CORNERS;

/// The split of the polygon `poly` (counter-clockwise, an even number of corners) into
/// quads by its diagonals that fails fewest quads by [`score`] (below 1/3), then has the
/// best worst score; each quad strictly convex by the exact predicate, so they tile the
/// polygon. With `relaxed`, a quad may be concave at the nodes' present places, counted
/// [`CONCAVE_COST`] failing quads: where no split is convex, one the node search can make
/// so (the caller checks every quad is convex after the search). Dynamic programming over
/// the sub-polygons cut off by a diagonal: the quad on diagonal (i, j) is (i, a, b, j) with
/// an odd number of sides between consecutive corners. Each candidate quad is judged
/// through `memo` (at its Eg).
pub(crate) fn quadrangulate(
    nodes: &[DVec2],
    poly: &[u32],
    memo: &mut Judgements,
    relaxed: bool,
) -> Option<Vec<Element>> {
    let n = poly.len();
    if n % 2 != 0 || !(4..=MAX_DP_CORNERS).contains(&n) {
        return None;
    }
    // best[i][j] for j - i odd: (failing quads, failures in the other groups, minus the
    // quads with every corner near ideal (eq. 18's M_ang), minus the worst score; split)
    // of the sub-polygon i..=j closed by diagonal (i, j); j = i + 1 is a polygon side,
    // nothing to fill.
    type Cost = (usize, usize, isize, f64);
    type Cell = Option<(Cost, (usize, usize))>;
    let mut best: Vec<Vec<Cell>> = vec![vec![None; n]; n];
    let mut span = 3;
    while span < n {
        for i in 0..n - span {
            let j = i + span;
            let mut cell: Cell = None;
            let mut a = i + 1;
            while a < j {
                let mut b = a + 1;
                while b < j {
                    let sub = |x: usize, y: usize| -> Option<Cost> {
                        if y == x + 1 {
                            Some((0, 0, 0, f64::NEG_INFINITY))
                        } else {
                            best[x][y].map(|c| c.0)
                        }
                    };
                    let q = [poly[i], poly[a], poly[b], poly[j]];
                    if let (Some(s1), Some(s2), Some(s3)) = (sub(i, a), sub(a, b), sub(b, j)) {
                        // The sub-polygons' costs bound the quad's from below (every term
                        // the quad adds is at least 0, or -1 for M_ang, and the worst score
                        // is a maximum): a quad whose bound cannot beat the cell's best is
                        // not judged, and its cost, were it judged, could not replace it.
                        let floor = (
                            s1.0 + s2.0 + s3.0,
                            s1.1 + s2.1 + s3.1,
                            s1.2 + s2.2 + s3.2 - 1,
                            s1.3.max(s2.3).max(s3.3),
                        );
                        if cell.is_some_and(|c| cannot_beat(&floor, &c.0)) {
                            b += 2;
                            continue;
                        }
                        if let Some((j, convex)) = memo.judge(nodes, &q, relaxed) {
                            let f = j.fails;
                            let concave = if convex { 0 } else { CONCAVE_COST };
                            let cost = (
                                s1.0 + s2.0 + s3.0 + f[ANY] + concave,
                                s1.1 + s2.1 + s3.1 + f[0] + f[1] + f[2],
                                s1.2 + s2.2 + s3.2 - isize::from(j.near),
                                s1.3.max(s2.3).max(s3.3).max(-j.score),
                            );
                            if cell.is_none_or(|c| cost < c.0) {
                                cell = Some((cost, (a, b)));
                            }
                        }
                    }
                    b += 2;
                }
                a += 2;
            }
            best[i][j] = cell;
        }
        span += 2;
    }
    best[0][n - 1]?;
    let mut out = Vec::with_capacity(n / 2 - 1);
    let mut stack = vec![(0, n - 1)];
    while let Some((i, j)) = stack.pop() {
        if j == i + 1 {
            continue;
        }
        let (_, (a, b)) = best[i][j]?;
        out.push([poly[i], poly[a], poly[b], poly[j]]);
        stack.extend([(i, a), (a, b), (b, j)]);
    }
    Some(out)
}

/// Whether no cost at or above `floor` in each term can be below `best` ([`quadrangulate`]'s
/// lexicographic order): its integer terms already above `best`'s, or equal to them with
/// the worst-score term not below. A NaN term proves nothing (the cost is then judged).
fn cannot_beat(floor: &(usize, usize, isize, f64), best: &(usize, usize, isize, f64)) -> bool {
    let head = (floor.0, floor.1, floor.2);
    let best_head = (best.0, best.1, best.2);
    head > best_head || (head == best_head && floor.3 >= best.3)
}

/// The signature the pair passes share: nodes, elements, frozen node count, Eg, the mesh's
/// judgements; returns the pairs removed.
pub type Pairing = fn(&mut [DVec2], &mut Vec<Element>, usize, f64, &mut Judgements) -> usize;

/// A pass of [`steiner`], which may add nodes.
pub type NewNodePairing =
    fn(&mut Vec<DVec2>, &mut Vec<Element>, usize, f64, &mut Judgements) -> usize;

/// Removes triangle pairs: for each triangle in element order, the paths to triangles at
/// most [`MAX_PATH_QUADS`] quads away, nearest first; the first whose polygon takes a
/// no-worse re-split ([`resplit`]) is re-split. Nodes below `frozen` never move. Returns
/// the pairs removed (each one element fewer).
pub fn remove_triangle_pairs(
    nodes: &mut [DVec2],
    elements: &mut Vec<Element>,
    frozen: usize,
    eg: f64,
    judged: &mut Judgements,
) -> usize {
    remove_pairs(nodes, elements, frozen, eg, Pass::Gate, judged)
}

/// [`remove_triangle_pairs`] for a face the gate leaves above the 5 % triangle limit, with
/// two guards off: free nodes may become irregular and the face's condition number may
/// fall. The triangle share and two triangles touching are issue 6's hard targets, the
/// irregular nodes a target over all faces; no group of [`failures_of`] fails more often
/// still. Two touching triangles are tried as a path too: the walks of
/// [`super::cleanup`] judged their merge before the last passes moved the nodes.
///
/// Measured over the example faces (examples/mesh_faces): only caxif_pm2_rotor_face301
/// changes, 5 -> 3 triangles of 25 -> 23 elements, no touching pair left, no failure group
/// worse; its condition number 0.119 -> 0 (its one quad within 10 degrees of square, and
/// with it eq. 18's M_ang, goes: both new quads have loop nodes only, nothing can square
/// them) and irregular interior nodes 62.5 -> 71.4 %. Keeping either guard pairs nothing
/// on the three faces above the limit. On the pipeline's faces also
/// caxif_pm2_rotor_face121 10 -> 8 of 140 -> 138, condition number 0.294 -> 0.280.
pub fn remove_triangle_pairs_over_limit(
    nodes: &mut [DVec2],
    elements: &mut Vec<Element>,
    frozen: usize,
    eg: f64,
    judged: &mut Judgements,
) -> usize {
    remove_pairs(nodes, elements, frozen, eg, Pass::OverLimit, judged)
}

/// [`remove_triangle_pairs`] for a face the gate leaves within the 5 % limit but above
/// [`super::variants::TRIANGLE_TARGET_PERCENT`], with the condition-number guard off: issue
/// 6 asks for no more triangles than Gmsh's Blossom plus 0.5 point, and Blossom leaves
/// 0-0.4 % on faces like ours. Free nodes may not become irregular (that guard alone pairs
/// nothing more on the example faces).
///
/// Measured over the example faces (examples/irregular_faces, mesh_faces, pipeline_faces):
/// nx_piattello_face11 9 -> 7 triangles of 194 -> 193 (4.64 -> 3.63 %), condition number
/// 0.333 -> 0.324, irregular interior nodes 38.8 -> 35.3 %; in the pipeline d_irregular
/// 8 -> 6 of 664 -> 662, condition number 0.492 -> 0.491; no failure count higher, for
/// 0.75 % of the mesher's instructions (13 faces run the pass). sw_sheet_assy_face39's
/// 6 -> 4 (within Gmsh's 0.33 % plus 0.5) is refused: its re-split kept the min_length
/// count but made 3 of those failures avoidable ([`avoidable_short`]). On
/// caxif_as1_lbracket_face2 and abc_0_13_face15 (2 triangles each, Gmsh 0) no re-split is
/// no worse even so.
pub fn remove_triangle_pairs_above_target(
    nodes: &mut [DVec2],
    elements: &mut Vec<Element>,
    frozen: usize,
    eg: f64,
    judged: &mut Judgements,
) -> usize {
    remove_pairs(nodes, elements, frozen, eg, Pass::AboveTarget, judged)
}

/// [`remove_triangle_pairs_above_target`] on paths of up to [`LATE_PATH_QUADS`] quads, the
/// split allowed to start from concave quads that the node search must make convex, and
/// then no bound on how far behind its failures start ([`MAX_BEHIND`]). The mesher runs it
/// last ([`super::mesh_domain`]), after the row variants: on a first meshing it would
/// pair triangles the variant that follows removes with fewer failures, and a variant
/// is kept only with fewer triangles (over the limit it took caxif_pm2_rotor_face121's
/// first meshing 6 -> 4 triangles, any criterion 43 -> 52 against the variant's; in a
/// Cartesian core's zone it took sw_sheet_assy_face1628's core mesh 4 -> 2 triangles for
/// 3 min_length failures the zone variant it kept out had not, tests/core_faces.rs).
///
/// Measured over the example faces: caxif_as1_lbracket_face2 2 -> 0 triangles, nothing else
/// changes; callgrind on examples/mesh_faces, quick profile: 2 390 M -> 2 484 M
/// instructions (+3.9 %; about a third judging candidate quads, a third the node search),
/// a cost still to cut, spent on the faces above the target where it wins nothing. Off
/// above 5 % triangles ([`super::mesh_domain`]): there it won nothing and cost most
/// (2 509 M with it on). Its judgements go
/// through a [`Judgements`] of its own, concave quads included ([`Quad`]).
pub fn remove_far_triangle_pairs(
    nodes: &mut [DVec2],
    elements: &mut Vec<Element>,
    frozen: usize,
    eg: f64,
    judged: &mut Judgements,
) -> usize {
    remove_pairs(nodes, elements, frozen, eg, Pass::Far, judged)
}

/// Which guards a pass of [`remove_pairs`] keeps.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Pass {
    /// Every guard of the module doc, on paths of at least one quad.
    Gate,
    /// A face still above the 5 % triangle limit after the gate
    /// ([`remove_triangle_pairs_over_limit`]): free nodes may become irregular, the
    /// condition number may fall, and two touching triangles are a path too.
    OverLimit,
    /// A face within the limit but above the triangle target after the gate
    /// ([`remove_triangle_pairs_above_target`]): the condition number may fall, free nodes
    /// stay as regular.
    AboveTarget,
    /// The mesher's last look at a face above the target ([`remove_far_triangle_pairs`]):
    /// as [`Pass::AboveTarget`], on longer paths from concave splits.
    Far,
    /// A face still above the 5 % limit after the pass over the limit, pairs re-split
    /// round a new node ([`remove_pairs_round_new_node`]): as [`Pass::OverLimit`], the
    /// node search on every split with no [`MAX_BEHIND`] bound (the new node's first
    /// place is only a start).
    NewNode,
    /// [`Pass::NewNode`] on a face within the limit but above the target
    /// ([`remove_pairs_round_new_node_above_target`]): free nodes stay as regular, as on
    /// [`Pass::AboveTarget`].
    NewNodeAboveTarget,
}

impl Pass {
    fn keeps_regular(self) -> bool {
        !matches!(self, Pass::OverLimit | Pass::NewNode)
    }

    fn keeps_condition(self) -> bool {
        self == Pass::Gate
    }

    fn takes_touching(self) -> bool {
        self == Pass::OverLimit
    }

    /// Concave starting splits, longer searches and no [`MAX_BEHIND`] bound (and on the
    /// far pass longer paths, [`Pass::path_quads`]).
    fn relaxed(self) -> bool {
        matches!(self, Pass::Far | Pass::NewNode | Pass::NewNodeAboveTarget)
    }

    /// Fewest and most quads on a path. The last pass takes only the paths the pass
    /// above the target did not reach: concave starting splits on those paired nothing
    /// over the example faces, for 40 M instructions (callgrind on examples/mesh_faces,
    /// release, before the judgements' memo: 2 244 M -> 2 204 M).
    fn path_quads(self) -> (usize, usize) {
        if self == Pass::Far {
            (MAX_PATH_QUADS + 1, LATE_PATH_QUADS)
        } else {
            (1, MAX_PATH_QUADS)
        }
    }

    fn max_search_slots(self) -> usize {
        if self.relaxed() {
            LATE_SEARCH_SLOTS
        } else {
            MAX_SEARCH_SLOTS
        }
    }
}

fn remove_pairs(
    nodes: &mut [DVec2],
    elements: &mut Vec<Element>,
    frozen: usize,
    eg: f64,
    pass: Pass,
    memo: &mut Judgements,
) -> usize {
    let Some((mut inc, mut dead)) = start(nodes, elements, eg, memo) else {
        return 0;
    };
    let mut guard = Guard::new(pass.keeps_condition());
    let mut ctx = Ctx {
        guard: &mut guard,
        frozen,
        eg,
        pass,
        memo,
    };
    let removed = remove_pairs_with(nodes, elements, &mut dead, &mut inc, &mut ctx);
    compact(elements, &dead);
    removed
}

/// What a pass of [`remove_pairs_with`] judges by.
struct Ctx<'a> {
    guard: &'a mut Guard,
    frozen: usize,
    eg: f64,
    pass: Pass,
    memo: &'a mut Judgements,
}

/// [`remove_triangle_pairs`] with the caller's incidence of `elements`, dead marks
/// (removed elements are marked, not dropped) and guard.
fn remove_pairs_with(
    nodes: &mut [DVec2],
    elements: &mut [Element],
    dead: &mut [bool],
    inc: &mut Incidence,
    ctx: &mut Ctx,
) -> usize {
    let (frozen, eg) = (ctx.frozen, ctx.eg);
    // Over the limit two touching triangles are a path too (their merged quad): the walks
    // judged that merge before the last passes moved the nodes.
    let adjacent = ctx.pass.takes_touching();
    let tris: Vec<u32> = (0..elements.len() as u32)
        .filter(|&i| !dead[i as usize] && is_triangle(&elements[i as usize]))
        .collect();
    let mut removed = 0;
    let mut stamps = Stamps::new(elements.len());
    for &t in &tris {
        if dead[t as usize] || !is_triangle(&elements[t as usize]) {
            continue;
        }
        let quads = ctx.pass.path_quads();
        for path in paths_from(t, elements, dead, inc, &mut stamps, adjacent, quads) {
            let Some(poly) = union_boundary(elements, &path) else {
                continue;
            };
            let Some(quads) = split_to_try(
                nodes, elements, dead, inc, &path, &poly, frozen, ctx.pass, ctx.memo,
            ) else {
                continue;
            };
            // The split as it stands first: no node moves, so nothing round it changes. (The
            // last pass's long paths go straight to the search, which must also mend the
            // concave quads its splits may have: as they stood, none split over the example
            // faces.)
            let tries: &[bool] = if ctx.pass.relaxed() {
                &[true]
            } else {
                &[false, true]
            };
            let done = tries.iter().any(|&search| {
                let Some(r) = resplit(
                    nodes,
                    elements,
                    dead,
                    inc,
                    &path,
                    &poly,
                    &quads,
                    (frozen, eg),
                    search,
                    ctx.pass,
                    ctx.memo,
                    None,
                ) else {
                    return false;
                };
                if !ctx
                    .guard
                    .admit(nodes, elements, dead, eg, &r.totals.0, &r.totals.1)
                {
                    return false;
                }
                apply(nodes, elements, dead, inc, &path, r);
                true
            });
            if done {
                removed += 1;
                break;
            }
        }
    }
    removed
}

/// What a pair pass starts from: an incidence of `elements` and its dead marks (none yet),
/// `memo` made ready; none where fewer than two triangles leave nothing to pair.
fn start(
    nodes: &[DVec2],
    elements: &[Element],
    eg: f64,
    memo: &mut Judgements,
) -> Option<(Incidence, Vec<bool>)> {
    if elements.iter().filter(|e| is_triangle(e)).take(2).count() < 2 {
        return None;
    }
    // The judgements hold for the size they were made at.
    assert_eq!(
        memo.eg.to_bits(),
        eg.to_bits(),
        "judgements of another size"
    );
    memo.reserve();
    Some((
        Incidence::new(nodes.len(), elements),
        vec![false; elements.len()],
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    fn p(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn incidence_follows_changes() {
        // Five nodes, three triangles.
        let mut el = vec![[0, 1, 2, NO_NODE], [0, 2, 3, NO_NODE], [1, 4, 2, NO_NODE]];
        let mut inc = Incidence::new(5, &el);
        assert_eq!(inc.across(&el, 0, 0, 2), Some(1));
        assert_eq!(inc.across(&el, 0, 1, 2), Some(2));
        assert_eq!(inc.across(&el, 0, 0, 1), None);
        // Merge 0 and 1 into a quad in slot 0, slot 1 now a triangle elsewhere.
        el[0] = [0, 1, 2, 3];
        el[1] = [9, 10, 11, NO_NODE];
        for k in [0, 1, 2, 3] {
            inc.insert(k, 0, &el);
        }
        assert_eq!(inc.across(&el, 0, 2, 3), None);
        assert_eq!(inc.across(&el, 2, 1, 2), Some(0));
        // A node beyond the built range goes to the overflow map.
        inc.insert(7, 2, &[[0; 4], [0; 4], [7, 1, 2, NO_NODE]]);
        assert_eq!(
            inc.of(7, &[[0; 4], [0; 4], [7, 1, 2, NO_NODE]])
                .collect::<Vec<_>>(),
            vec![2]
        );
    }

    #[test]
    fn union_boundary_of_a_strip_and_a_pinched_set() {
        // Triangle, quad, triangle in a row: a hexagon.
        let el = vec![
            [0, 1, 5, NO_NODE],
            [1, 2, 4, 5],
            [2, 3, 4, NO_NODE],
            [6, 7, 1, NO_NODE],
        ];
        assert_eq!(
            union_boundary(&el, &[0, 1, 2]),
            Some(vec![0, 1, 2, 3, 4, 5])
        );
        // Elements 0 and 3 meet at node 1 only.
        assert_eq!(union_boundary(&el, &[0, 3]), None);
    }

    #[test]
    fn a_triangle_pair_across_a_sheared_quad_becomes_two_squares() {
        // A 2 x 1 rectangle meshed as a triangle, a parallelogram and a triangle: the
        // hexagon's best split is the two unit squares, every node fixed.
        let mut nodes = vec![
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(2.0, 0.0),
            p(2.0, 1.0),
            p(1.0, 1.0),
            p(0.0, 1.0),
        ];
        let before = nodes.clone();
        let mut el = vec![[0, 1, 5, NO_NODE], [1, 2, 4, 5], [2, 3, 4, NO_NODE]];
        assert_eq!(
            remove_triangle_pairs(&mut nodes, &mut el, 6, 1.0, &mut Judgements::new(1.0)),
            1
        );
        assert_eq!(nodes, before);
        let mut sorted: Vec<Vec<u32>> = el
            .iter()
            .map(|e| {
                let mut c = e.to_vec();
                c.sort_unstable();
                c
            })
            .collect();
        sorted.sort();
        assert_eq!(sorted, vec![vec![0, 1, 4, 5], vec![1, 2, 3, 4]]);
        for e in &el {
            assert!(exactly_convex(&nodes, e));
            assert_eq!(
                element_fails(&e.map(|k| nodes[k as usize]), 1.0),
                ([0; 4], true)
            );
        }
    }

    #[test]
    fn quadrangulate_finds_the_square_split_of_a_hexagon() {
        // A 2 x 1 rectangle with a node in the middle of each long side: the split across
        // the middle (two unit squares) beats the two kites across the diagonal.
        let nodes = vec![
            p(0.0, 0.0),
            p(1.0, -0.05),
            p(2.0, 0.0),
            p(2.0, 1.0),
            p(1.0, 1.05),
            p(0.0, 1.0),
        ];
        let q = quadrangulate(
            &nodes,
            &[0, 1, 2, 3, 4, 5],
            &mut Judgements::new(1.0),
            false,
        )
        .unwrap();
        let mut q: Vec<Vec<u32>> = q
            .iter()
            .map(|e| {
                let mut c = e.to_vec();
                c.sort_unstable();
                c
            })
            .collect();
        q.sort();
        assert_eq!(q, vec![vec![0, 1, 4, 5], vec![1, 2, 3, 4]]);
        // An odd polygon has no split into quads.
        assert!(
            quadrangulate(&nodes, &[0, 1, 2, 3, 4], &mut Judgements::new(1.0), false).is_none()
        );
    }

    #[test]
    fn a_relaxed_split_takes_a_concave_quad_where_no_split_is_convex() {
        // A hexagon with a reflex corner (3) that every split into two quads keeps as a
        // reflex quad corner: no convex split, a relaxed one for the node search to mend.
        let nodes = vec![
            p(0.0, 0.0),
            p(3.0, 0.0),
            p(3.0, 2.0),
            p(1.5, 0.5),
            p(0.0, 2.0),
            p(-0.1, 1.0),
        ];
        let poly = [0, 1, 2, 3, 4, 5];
        // One memo for all three: a concave quad judged unrelaxed first, its judgement made
        // when the relaxed split asks, and still no convex split unrelaxed after that.
        let mut memo = Judgements::new(1.0);
        assert!(quadrangulate(&nodes, &poly, &mut memo, false).is_none());
        let q = quadrangulate(&nodes, &poly, &mut memo, true).unwrap();
        assert!(quadrangulate(&nodes, &poly, &mut memo, false).is_none());
        assert_eq!(q.len(), 2);
        assert_eq!(
            q.iter().filter(|e| !exactly_convex(&nodes, &e[..])).count(),
            1
        );
        let mut used: Vec<u32> = q.iter().flatten().copied().collect();
        used.sort_unstable();
        used.dedup();
        assert_eq!(used, poly);
    }

    #[test]
    fn a_lone_triangle_is_left_alone() {
        let mut nodes = vec![p(0.0, 0.0), p(1.0, 0.0), p(0.0, 1.0)];
        let mut el = vec![[0, 1, 2, NO_NODE]];
        assert_eq!(
            remove_triangle_pairs(&mut nodes, &mut el, 0, 1.0, &mut Judgements::new(1.0)),
            0
        );
        assert_eq!(el.len(), 1);
    }

    #[test]
    fn a_short_side_between_fixed_nodes_makes_a_failure_forced() {
        // Eg 1: a quad on a fixed side 0.4 long, a free quad 0.4 wide, a unit square.
        let nodes = vec![
            p(0.0, 0.0),
            p(0.4, 0.0),
            p(0.4, 1.0),
            p(0.0, 1.0),
            p(2.0, 0.0),
            p(2.4, 0.0),
            p(2.4, 1.0),
            p(2.0, 1.0),
            p(4.0, 0.0),
            p(5.0, 0.0),
            p(5.0, 1.0),
            p(4.0, 1.0),
        ];
        let el = vec![[0, 1, 2, 3], [4, 5, 6, 7], [8, 9, 10, 11]];
        // Nodes 0 and 1 fixed: only the free narrow quad is avoidable.
        assert_eq!(avoidable_short(&nodes, &el, |k| k < 2, 1.0), 1);
        // Nothing fixed: both narrow quads are.
        assert_eq!(avoidable_short(&nodes, &el, |_| false, 1.0), 2);
        // 4 and 5 fixed too: neither is.
        assert_eq!(
            avoidable_short(&nodes, &el, |k| k < 2 || k == 4 || k == 5, 1.0),
            0
        );
    }
}
