//! Topological cleanup after recombination: triangle migration. A triangle and a quad
//! sharing an edge form a pentagon, which splits into a quad and a triangle in five ways;
//! choosing the split whose triangle lies on the far side moves the triangle one element
//! along. Two triangles are walked toward each other this way along the shortest element
//! path between them, and merged into one quad when they meet. A walk is kept only if every
//! quad it makes is strictly convex (exact predicate) and the final pair forms a convex
//! quad; otherwise every element it touched is restored.

use super::shape::{angle_score, exactly_convex, frozen_corners_ok, score};
use super::smooth::Incidence;
use super::{corner_count, Element, NO_NODE};
use glam::DVec2;
use smallvec::SmallVec;
use std::collections::{HashSet, VecDeque};

/// Longest element path a walk may take. Measured over the example faces: 10 -> 24 (with
/// 12 goals instead of 6) takes the triangles from 0.63 % to 0.57 % (rotor_face136 2.84 ->
/// 0.96 %, rotor_face287 8.6 -> 6.8 %); 40 merged no more pairs on a long strip.
const MAX_PATH: usize = 24;

/// How many triangles within reach one triangle tries to meet.
const MAX_GOALS: usize = 12;

/// Steps one walk may take, counting those undone when a split dead-ends.
const WALK_TRIES: usize = 96;

const NONE: u32 = u32::MAX;

fn key(a: u32, b: u32) -> (u32, u32) {
    (a.min(b), a.max(b))
}

/// Edge -> the (up to two) elements using it, as a list per lower node id of (higher node
/// id, elements): a node has a handful of edges, so a scan beats hashing (the hashed map
/// was a fifth of the mesher's time on rotor_face287), and nothing depends on an
/// iteration order. The lists are inline: a heap list per node made building the map a
/// quarter of the walks' cost.
struct EdgeMap(Vec<EdgeList>);

/// One lower node's edges: (higher node id, the up to two elements using the edge).
type EdgeList = SmallVec<[(u32, [u32; 2]); 4]>;

impl EdgeMap {
    /// The map of `elements` over `node_count` nodes.
    fn new(node_count: usize, elements: &[Element]) -> EdgeMap {
        let mut map = EdgeMap(vec![EdgeList::new(); node_count]);
        for (i, e) in elements.iter().enumerate() {
            map.add(i as u32, e);
        }
        map
    }

    fn get(&self, a: u32, b: u32) -> Option<[u32; 2]> {
        let (lo, hi) = key(a, b);
        self.0
            .get(lo as usize)?
            .iter()
            .find(|s| s.0 == hi)
            .map(|s| s.1)
    }

    fn add(&mut self, id: u32, e: &Element) {
        let n = corner_count(e);
        for k in 0..n {
            let (lo, hi) = key(e[k], e[(k + 1) % n]);
            let list = &mut self.0[lo as usize];
            match list.iter_mut().find(|s| s.0 == hi) {
                Some(s) if s.1[0] == NONE => s.1[0] = id,
                Some(s) => s.1[1] = id,
                None => list.push((hi, [id, NONE])),
            }
        }
    }

    fn remove(&mut self, id: u32, e: &Element) {
        let n = corner_count(e);
        for k in 0..n {
            let (lo, hi) = key(e[k], e[(k + 1) % n]);
            let list = &mut self.0[lo as usize];
            if let Some(pos) = list.iter().position(|s| s.0 == hi) {
                let s = &mut list[pos].1;
                if s[0] == id {
                    s[0] = s[1];
                    s[1] = NONE;
                } else if s[1] == id {
                    s[1] = NONE;
                }
                if s[0] == NONE {
                    list.swap_remove(pos);
                }
            }
        }
    }

    fn other(&self, a: u32, b: u32, id: u32) -> u32 {
        match self.get(a, b) {
            Some(s) if s[0] == id => s[1],
            Some(s) if s[1] == id => s[0],
            _ => NONE,
        }
    }
}

/// Breadth-first state for [`paths_to_triangles`], kept across searches: generation
/// stamps instead of a fresh map, so a search costs what it visits.
struct PathSearch {
    stamp: Vec<u32>,
    prev: Vec<u32>,
    gen: u32,
    queue: VecDeque<(u32, usize)>,
}

impl PathSearch {
    fn new(element_count: usize) -> PathSearch {
        PathSearch {
            stamp: vec![0; element_count],
            prev: vec![NONE; element_count],
            gen: 0,
            queue: VecDeque::new(),
        }
    }
}

/// Whether two triangles' union `p` (4 corners) makes an acceptable quad: one
/// [`quad_ok`] whose angle score is above `min_score` too.
fn mergeable(nodes: &[DVec2], p: &[u32], frozen: usize, min_score: f64, strict: bool) -> bool {
    let q = [p[0], p[1], p[2], p[3]];
    quad_ok_score(nodes, &q, frozen).is_some_and(|s| s > min_score && passes(s, strict))
}

/// Whether a quad of angle score `s` is within the Table I angle limits, when `strict`.
fn passes(s: f64, strict: bool) -> bool {
    !strict || s > 1.0 / 3.0
}

/// A quad cleanup may create: strictly convex, and no corner fixed outside the limits.
fn quad_ok(nodes: &[DVec2], q: &[u32; 4], frozen: usize) -> bool {
    quad_ok_score(nodes, q, frozen).is_some()
}

/// [`quad_ok`], with the quad's [`angle_score`] when it is: the walks judge each quad by
/// that score two or three times, four inverse trigonometric calls each.
fn quad_ok_score(nodes: &[DVec2], q: &[u32; 4], frozen: usize) -> Option<f64> {
    if !exactly_convex(nodes, q) {
        return None;
    }
    let pts = q.map(|k| nodes[k as usize]);
    let s = angle_score(&pts);
    (s > 0.0 && frozen_corners_ok(q, &pts, frozen)).then_some(s)
}

/// The union of triangle `t` and element `q` across their shared edge, counter-clockwise,
/// starting after the shared edge on the triangle's side: for a triangle [u, v, w] sharing
/// (u, v), [v, w, u, then q's other corners].
/// Inline (at most 6 corners): the walks build one per step they try.
fn union(t: &Element, q: &Element) -> Option<SmallVec<[u32; 6]>> {
    let tn = corner_count(t);
    let qn = corner_count(q);
    for i in 0..tn {
        let (u, v) = (t[i], t[(i + 1) % tn]);
        if let Some(j) = (0..qn).find(|&j| q[j] == v && q[(j + 1) % qn] == u) {
            let mut p = SmallVec::new();
            for k in 0..tn {
                p.push(t[(i + 1 + k) % tn]);
            }
            for k in 0..qn - 2 {
                p.push(q[(j + 2 + k) % qn]);
            }
            return Some(p);
        }
    }
    None
}

/// Walks triangles toward each other and merges them where the merged quad's angle score
/// ([`angle_score`]: 1 square, 1/3 at the Table I limits) is above `min_score`. Returns the
/// number of merges; the elements vector is compacted (merged-away triangles removed).
///
/// With `strict` a walk whose better split dead-ends further on tries the other one
/// (backtracking, [`walk`]), and every quad it makes, the merged one included, must be
/// within the Table I angle limits ([`angle_score`] above 1/3), so these extra merges add
/// no angle failure. Run after the greedy passes, it pairs triangles their first choices
/// could not. Measured over the example faces: backtracking in the late greedy passes
/// themselves, with their limits, takes the triangles from 0.51 to 0.45 % but makes more
/// failing elements (rotor_face287 65 -> 77, nx_piattello_face11 31 -> 37); this pass
/// after them, 0.51 -> 0.50 % (rotor_face121 6.67 -> 5.04 %, failing 50 -> 49). Requiring min_length as well (a
/// full [`score`] above 1/3) merged nothing: the strips' loop segments are short.
pub fn migrate_triangles(
    nodes: &[DVec2],
    elements: &mut Vec<Element>,
    frozen: usize,
    min_score: f64,
    strict: bool,
) -> usize {
    if elements.iter().filter(|e| e[3] == NO_NODE).take(2).count() < 2 {
        return 0;
    }
    let mut map = EdgeMap::new(nodes.len(), elements);
    let rules = Rules {
        frozen,
        min_score,
        strict,
    };
    let mut removed = vec![false; elements.len()];
    let mut merges = 0;
    let tris: Vec<u32> = (0..elements.len() as u32)
        .filter(|&i| elements[i as usize][3] == NO_NODE)
        .collect();
    let mut search = PathSearch::new(elements.len());
    let mut alive_tri = vec![false; elements.len()];
    for &t in &tris {
        alive_tri[t as usize] = true;
    }
    // Walks that failed since the last merge, each as its path in walking order. A walk
    // and its merge test depend only on the path and the elements, which a failed walk
    // restores exactly, so until the next merge the same walk would fail again: the walk
    // from one triangle to another is tried again, reversed, when the other triangle's
    // turn comes (its shortest path back is usually the same one). Only membership is
    // asked of the set, never an order.
    let mut failed: HashSet<Vec<u32>> = HashSet::new();
    for &start in &tris {
        if !alive_tri[start as usize] {
            continue;
        }
        // Every live triangle within reach, nearest first; for each, the walk from this
        // triangle to it and then the walk the other way, until one merges.
        'goals: for path in paths_to_triangles(start, elements, &map, &alive_tri, &mut search) {
            for reverse in [false, true] {
                let mut path = path.clone();
                if reverse {
                    path.reverse();
                }
                if failed.contains(&path) {
                    continue;
                }
                let goal = *path.last().unwrap();
                let mut undo: Vec<(u32, Element)> = Vec::new();
                let ok = walk(nodes, elements, &mut map, &path, &mut undo, rules);
                if let Some(t) = ok {
                    // Triangle now at slot t, adjacent to the goal triangle.
                    let (et, eg) = (elements[t as usize], elements[goal as usize]);
                    if let Some(p) = union(&et, &eg) {
                        if p.len() == 4 && mergeable(nodes, &p, frozen, min_score, strict) {
                            map.remove(t, &et);
                            map.remove(goal, &eg);
                            elements[t as usize] = [p[0], p[1], p[2], p[3]];
                            map.add(t, &elements[t as usize]);
                            removed[goal as usize] = true;
                            alive_tri[path[0] as usize] = false;
                            alive_tri[t as usize] = false;
                            alive_tri[goal as usize] = false;
                            merges += 1;
                            failed.clear();
                            break 'goals;
                        }
                    }
                }
                // Restore, newest first.
                for (slot, old) in undo.into_iter().rev() {
                    map.remove(slot, &elements[slot as usize]);
                    elements[slot as usize] = old;
                    map.add(slot, &old);
                }
                failed.insert(path);
            }
        }
    }
    if merges > 0 {
        let mut k = 0;
        elements.retain(|_| {
            let keep = !removed[k];
            k += 1;
            keep
        });
    }
    merges
}

/// Shortest element paths (by shared edges) from triangle `start` through quads to every
/// other live triangle at most MAX_PATH away, nearest first (breadth-first order, so
/// deterministic); each is [start, quads..., goal].
fn paths_to_triangles(
    start: u32,
    elements: &[Element],
    map: &EdgeMap,
    alive_tri: &[bool],
    search: &mut PathSearch,
) -> Vec<Vec<u32>> {
    search.gen += 1;
    let g = search.gen;
    let mut paths = Vec::new();
    search.queue.clear();
    search.queue.push_back((start, 0usize));
    search.stamp[start as usize] = g;
    search.prev[start as usize] = NONE;
    while let Some((x, d)) = search.queue.pop_front() {
        if d >= MAX_PATH {
            continue;
        }
        let e = elements[x as usize];
        let n = corner_count(&e);
        for k in 0..n {
            let y = map.other(e[k], e[(k + 1) % n], x);
            if y == NONE || search.stamp[y as usize] == g {
                continue;
            }
            search.stamp[y as usize] = g;
            search.prev[y as usize] = x;
            if alive_tri[y as usize] {
                let mut path = vec![y];
                let mut c = x;
                while c != NONE {
                    path.push(c);
                    c = search.prev[c as usize];
                }
                path.reverse();
                paths.push(path);
                if paths.len() >= MAX_GOALS {
                    return paths;
                }
            } else if elements[y as usize][3] != NO_NODE {
                search.queue.push_back((y, d + 1));
            }
        }
    }
    paths
}

/// Moves the triangle at path[0] through the quads path[1..len-1]; returns the slot the
/// triangle ends in (adjacent to the last path element), or None if no sequence of steps
/// is valid. Each step has two splits that leave the triangle next to the following path
/// element; the better-scoring one is taken. In a `strict` walk, where it dead-ends
/// further on the other is tried (this paired two of rotor_face121's triangles), up to
/// WALK_TRIES steps per walk so a long path stays cheap.
fn walk(
    nodes: &[DVec2],
    elements: &mut [Element],
    map: &mut EdgeMap,
    path: &[u32],
    undo: &mut Vec<(u32, Element)>,
    rules: Rules,
) -> Option<u32> {
    let mut tries = WALK_TRIES;
    let mut step = Step {
        nodes,
        path,
        frozen: rules.frozen,
        min_score: rules.min_score,
        strict: rules.strict,
        tries: &mut tries,
    };
    walk_from(&mut step, elements, map, 1, path[0], undo)
}

/// What a walk's quads must satisfy (see [`migrate_triangles`]).
#[derive(Clone, Copy)]
struct Rules {
    frozen: usize,
    min_score: f64,
    strict: bool,
}

/// What every step of one walk shares.
struct Step<'a> {
    nodes: &'a [DVec2],
    path: &'a [u32],
    frozen: usize,
    min_score: f64,
    strict: bool,
    /// Steps left, counting those undone.
    tries: &'a mut usize,
}

/// One step of [`walk`]: the triangle at slot `t` through the quad path[w], then the rest.
/// On failure every element this call changed is restored and `undo` is as it was.
fn walk_from(
    st: &mut Step,
    elements: &mut [Element],
    map: &mut EdgeMap,
    w: usize,
    t: u32,
    undo: &mut Vec<(u32, Element)>,
) -> Option<u32> {
    let (nodes, path, frozen, min_score, strict) =
        (st.nodes, st.path, st.frozen, st.min_score, st.strict);
    if w + 1 >= path.len() {
        return Some(t);
    }
    let q = path[w];
    let next = path[w + 1];
    let (et, eq) = (elements[t as usize], elements[q as usize]);
    let p = union(&et, &eq)?;
    if p.len() != 5 {
        return None;
    }
    // The pentagon edge shared with `next`.
    let k = (0..5).find(|&k| map.other(p[k], p[(k + 1) % 5], q) == next)?;
    let mut options: SmallVec<[(f64, Element, Element); 2]> = SmallVec::new();
    for tri_start in [(k + 4) % 5, k] {
        let tri = [p[tri_start], p[(tri_start + 1) % 5], p[(tri_start + 2) % 5]];
        let quad = [
            p[(tri_start + 2) % 5],
            p[(tri_start + 3) % 5],
            p[(tri_start + 4) % 5],
            p[tri_start],
        ];
        if !exactly_convex(nodes, &tri) {
            continue;
        }
        let Some(s) = quad_ok_score(nodes, &quad, frozen).filter(|&s| passes(s, strict)) else {
            continue;
        };
        // The last step must leave a triangle that merges with the goal.
        if w + 2 == path.len() {
            let tri_el = [tri[0], tri[1], tri[2], NO_NODE];
            let goal = elements[next as usize];
            if !union(&tri_el, &goal)
                .is_some_and(|m| m.len() == 4 && mergeable(nodes, &m, frozen, min_score, strict))
            {
                continue;
            }
        }
        options.push((s, [tri[0], tri[1], tri[2], NO_NODE], quad));
    }
    // Better score first; equal scores keep the pentagon order (deterministic).
    if options.len() == 2 && options[1].0 > options[0].0 {
        options.swap(0, 1);
    }
    if !strict {
        options.truncate(1);
    }
    for (_, tri, quad) in options {
        if *st.tries == 0 {
            return None;
        }
        *st.tries -= 1;
        let mark = undo.len();
        undo.push((t, et));
        undo.push((q, eq));
        map.remove(t, &et);
        map.remove(q, &eq);
        // The triangle moves into the quad's slot, the quad into the triangle's.
        elements[q as usize] = tri;
        elements[t as usize] = quad;
        map.add(q, &tri);
        map.add(t, &quad);
        if let Some(end) = walk_from(st, elements, map, w + 1, q, undo) {
            return Some(end);
        }
        // Dead end further on: put this step back and try the other split.
        for (slot, old) in undo.drain(mark..).rev() {
            map.remove(slot, &elements[slot as usize]);
            elements[slot as usize] = old;
            map.add(slot, &old);
        }
    }
    None
}

/// How much a triangle's position costs in [`relocate_triangles`]: an edge shared with
/// another triangle costs most (two triangles that touch are what crash analysts reject),
/// an edge on a loop (a free edge or a box side) less, a corner on a loop least.
fn placement_cost(
    map: &EdgeMap,
    elements: &[Element],
    tri: &[u32; 3],
    frozen: usize,
    ignore: [u32; 2],
) -> u32 {
    let mut cost = 0;
    for k in 0..3 {
        let (a, b) = (tri[k], tri[(k + 1) % 3]);
        // An edge not in the map is the new diagonal inside the pentagon.
        let Some(s) = map.get(a, b) else {
            continue;
        };
        let mut others = s
            .iter()
            .copied()
            .filter(|&x| x != NONE && !ignore.contains(&x));
        match others.next() {
            Some(x) if elements[x as usize][3] == NO_NODE => cost += 16,
            Some(_) => {}
            // Only the elements being rearranged use it: a boundary (loop) edge.
            None => cost += 4,
        }
        if (a as usize) < frozen {
            cost += 1;
        }
    }
    cost
}

/// Moves triangles that touch another triangle, or lie on a loop, one element at a time:
/// a triangle and a neighbouring quad form a pentagon, re-split into the quad and triangle
/// that cost least by [`placement_cost`]. A step is taken only if it lowers the cost and
/// both new elements pass the Table I limits (score above 1/3, so no failure is made);
/// triangles are visited in element order and rounds repeat while steps are taken, so the
/// result depends on the input alone. Returns the number of steps.
pub fn relocate_triangles(
    nodes: &[DVec2],
    elements: &mut [Element],
    frozen: usize,
    eg: f64,
) -> usize {
    if !elements.iter().any(|e| e[3] == NO_NODE) {
        return 0;
    }
    let mut map = EdgeMap::new(nodes.len(), elements);
    let mut steps = 0;
    for _round in 0..6 {
        let mut moved = false;
        for t in 0..elements.len() as u32 {
            let et = elements[t as usize];
            if et[3] != NO_NODE {
                continue;
            }
            let here = placement_cost(&map, elements, &[et[0], et[1], et[2]], frozen, [t, NONE]);
            if here == 0 {
                continue;
            }
            // (cost, -quad score, quad slot, triangle, quad)
            let mut best: Option<(u32, f64, u32, Element, Element)> = None;
            for k in 0..3 {
                let q = map.other(et[k], et[(k + 1) % 3], t);
                if q == NONE || elements[q as usize][3] == NO_NODE {
                    continue;
                }
                let eq = elements[q as usize];
                let Some(p) = union(&et, &eq) else { continue };
                if p.len() != 5 {
                    continue;
                }
                let old_q = {
                    let qp = eq.map(|n| nodes[n as usize]);
                    score(&qp, eg)
                };
                for i in 1..5 {
                    let tri = [p[i], p[(i + 1) % 5], p[(i + 2) % 5]];
                    let quad = [p[(i + 2) % 5], p[(i + 3) % 5], p[(i + 4) % 5], p[i]];
                    let tp = tri.map(|n| nodes[n as usize]);
                    let qp = quad.map(|n| nodes[n as usize]);
                    let (st, sq) = (score(&tp, eg), score(&qp, eg));
                    if !exactly_convex(nodes, &tri)
                        || !quad_ok(nodes, &quad, frozen)
                        || st <= 1.0 / 3.0
                        || sq <= (1.0 / 3.0f64).min(old_q)
                    {
                        continue;
                    }
                    let c = placement_cost(&map, elements, &tri, frozen, [t, q]);
                    if c >= here {
                        continue;
                    }
                    let better = best.as_ref().is_none_or(|b| (c, -sq) < (b.0, b.1));
                    if better {
                        best = Some((c, -sq, q, [tri[0], tri[1], tri[2], NO_NODE], quad));
                    }
                }
            }
            if let Some((_, _, q, tri, quad)) = best {
                let eq = elements[q as usize];
                map.remove(t, &et);
                map.remove(q, &eq);
                elements[t as usize] = tri;
                elements[q as usize] = quad;
                map.add(t, &tri);
                map.add(q, &quad);
                steps += 1;
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
    steps
}

/// Dissolves doublets: a free node used by exactly two elements that share both its
/// edges sits on a straight line between them (a corner near 180 degrees in each), which
/// no smoothing can open. The two elements become one, their union without the node,
/// where that is a strictly convex quad or triangle. Returns how many were dissolved; the
/// node is left unused ([`drop_unused_nodes`]) and the elements vector compacted.
pub fn dissolve_doublets(nodes: &[DVec2], elements: &mut Vec<Element>, frozen: usize) -> usize {
    // Each node's elements in element order, in one flat array (a list per node cost an
    // allocation per node).
    let uses = Incidence::new(nodes.len(), elements);
    let mut removed = vec![false; elements.len()];
    let mut count = 0;
    for n in frozen..nodes.len() {
        let [e1, e2] = uses.of(n)[..] else { continue };
        if removed[e1 as usize] || removed[e2 as usize] {
            continue;
        }
        // Each element's corners after n, n itself left out: [b, .., a] and [a, .., b].
        let tail = |e: &Element| -> Vec<u32> {
            let c = &e[..corner_count(e)];
            let i = c.iter().position(|&k| k as usize == n).unwrap_or(0);
            (1..c.len()).map(|j| c[(i + j) % c.len()]).collect()
        };
        let (t1, t2) = (tail(&elements[e1 as usize]), tail(&elements[e2 as usize]));
        if t1.first() != t2.last() || t1.last() != t2.first() {
            continue;
        }
        let mut p = t1.clone();
        p.extend_from_slice(&t2[1..t2.len() - 1]);
        let ok = match p.len() {
            3 => exactly_convex(nodes, &p),
            4 => quad_ok(nodes, &[p[0], p[1], p[2], p[3]], frozen),
            _ => false,
        };
        if !ok {
            continue;
        }
        elements[e1 as usize] = [p[0], p[1], p[2], *p.get(3).unwrap_or(&NO_NODE)];
        removed[e2 as usize] = true;
        count += 1;
    }
    if count > 0 {
        let mut k = 0;
        elements.retain(|_| {
            let keep = !removed[k];
            k += 1;
            keep
        });
    }
    count
}

/// Removes free nodes (ids from `frozen` on) that no element uses, renumbering the rest in
/// their order; loop nodes keep their ids.
pub fn drop_unused_nodes(nodes: &mut Vec<DVec2>, elements: &mut [Element], frozen: usize) {
    let mut used = vec![false; nodes.len()];
    for e in elements.iter() {
        for &k in &e[..corner_count(e)] {
            used[k as usize] = true;
        }
    }
    if used[frozen..].iter().all(|&u| u) {
        return;
    }
    let mut new_id = vec![NONE; nodes.len()];
    let mut kept = frozen;
    for i in 0..nodes.len() {
        if i < frozen {
            new_id[i] = i as u32;
        } else if used[i] {
            new_id[i] = kept as u32;
            nodes[kept] = nodes[i];
            kept += 1;
        }
    }
    nodes.truncate(kept);
    for e in elements.iter_mut() {
        let n = corner_count(e);
        for k in e[..n].iter_mut() {
            *k = new_id[*k as usize];
        }
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn a_doublet_node_is_dissolved_and_dropped() {
        // A square cut along its diagonal 1-3 by two quads that share node 4 in the
        // diagonal's middle: a straight corner in each.
        let mut nodes = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(1.0, 1.0),
        ];
        // Quad 0-1-4-3 and quad 1-2-3-4: node 4 between 1 and 3 in both.
        let mut el: Vec<Element> = vec![[0, 1, 4, 3], [1, 2, 3, 4]];
        assert_eq!(dissolve_doublets(&nodes, &mut el, 4), 1);
        assert_eq!(el, vec![[3, 0, 1, 2]]);
        let mut c = el[0].to_vec();
        c.sort_unstable();
        assert_eq!(c, vec![0, 1, 2, 3]);
        drop_unused_nodes(&mut nodes, &mut el, 4);
        assert_eq!(nodes.len(), 4);
        // A node with three elements is no doublet.
        let nodes = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(1.0, 0.7),
        ];
        let mut el: Vec<Element> = vec![[0, 1, 3, NO_NODE], [1, 2, 3, NO_NODE], [2, 0, 3, NO_NODE]];
        assert_eq!(dissolve_doublets(&nodes, &mut el, 3), 0);
    }
    use super::*;

    #[test]
    fn two_triangles_three_quads_apart_merge() {
        // A 5 x 1 strip of unit squares; the first and last split into triangles.
        let mut nodes = Vec::new();
        for x in 0..=5 {
            nodes.push(DVec2::new(x as f64, 0.0));
        }
        for x in 0..=5 {
            nodes.push(DVec2::new(x as f64, 1.0));
        }
        let (b, t) = (|x: u32| x, |x: u32| x + 6);
        let mut el: Vec<Element> = Vec::new();
        el.push([b(0), b(1), t(1), NO_NODE]);
        el.push([b(0), t(1), t(0), NO_NODE]);
        for x in 1..4 {
            el.push([b(x), b(x + 1), t(x + 1), t(x)]);
        }
        el.push([b(4), b(5), t(5), NO_NODE]);
        el.push([b(4), t(5), t(4), NO_NODE]);
        // Four triangles: two pairs merge, directly or after a walk.
        let merges = migrate_triangles(&nodes, &mut el, 0, 0.0, false);
        assert_eq!(merges, 2);
        assert!(el.iter().all(|e| e[3] != NO_NODE), "{el:?}");
        assert_eq!(el.len(), 5);
    }

    #[test]
    fn pentagon_of_a_triangle_and_a_quad() {
        let t: Element = [0, 1, 2, NO_NODE];
        let q: Element = [1, 3, 4, 2];
        assert_eq!(union(&t, &q).unwrap().as_slice(), &[2, 0, 1, 3, 4]);
    }

    #[test]
    fn a_triangle_walks_through_quads_to_meet_another() {
        // A strip over x in [0, 6] with one triangle at each end and quads between (top
        // nodes t1 and t5 unused). The bottom zigzags a little so that no three nodes are
        // collinear, as in a smoothed mesh.
        let mut nodes = Vec::new();
        for x in 0..=6 {
            nodes.push(DVec2::new(x as f64, if x % 2 == 1 { -0.15 } else { 0.0 }));
        }
        for x in 0..=6 {
            nodes.push(DVec2::new(x as f64, 1.0));
        }
        let (b, t) = (|x: u32| x, |x: u32| x + 7);
        let mut el: Vec<Element> = vec![[b(0), b(1), t(0), NO_NODE], [b(1), b(2), t(2), t(0)]];
        for x in 2..4 {
            el.push([b(x), b(x + 1), t(x + 1), t(x)]);
        }
        el.push([b(4), b(5), t(6), t(4)]);
        el.push([b(5), b(6), t(6), NO_NODE]);
        assert!(el
            .iter()
            .all(|e| exactly_convex(&nodes, &e[..corner_count(e)])));
        let area: f64 = el.iter().map(|e| element_area(&nodes, e)).sum();
        let merges = migrate_triangles(&nodes, &mut el, 0, 0.0, false);
        assert_eq!(merges, 1, "{el:?}");
        assert_eq!(el.len(), 5);
        assert!(el.iter().all(|e| e[3] != NO_NODE));
        let after: f64 = el.iter().map(|e| element_area(&nodes, e)).sum();
        assert!((after - area).abs() < 1e-12);
        assert!(el.iter().all(|e| exactly_convex(&nodes, &e[..])));
    }

    fn element_area(nodes: &[DVec2], e: &Element) -> f64 {
        let c = &e[..corner_count(e)];
        let pts: Vec<DVec2> = c.iter().map(|&k| nodes[k as usize]).collect();
        crate::geom::polygon::signed_area(&pts)
    }
}
