//! Recombination: pairing triangles across shared edges into quads, a matching on the dual
//! graph (triangles are its vertices, interior edges whose two triangles form an acceptable
//! quad are its edges).
//!
//! This version is greedy by cost (best quads first) over quads within the Table I limits
//! (angles, min_length, max_edge: [`score`] above 1/3), then repairs the matching by augmenting paths (Edmonds' search with blossom
//! contraction): first over quads within the limits, then over any convex quad, which
//! smoothing and the quality gate deal with afterwards, and last over pairs whose one
//! reflex corner is a free node no more than 200 degrees open: after the matching, that
//! node moves back across the line of its two neighbours to the position whose star is
//! convex and scores best, or the pair is split again. Where a strip's two layers differ
//! in count, the difference needs quads over two segments of the mid-width row, whose
//! middle node the row's curvature puts on the wrong side (a 1.6 Eg ring 70/90: 14
//! triangles -> 0; over the example faces 0.54 -> 0.51 %, rotor_face142, 147 and 158 to 0). Each search is bounded so the phase
//! stays near-linear; a triangle no bounded search can pair stays a triangle. The result is
//! a maximal, not a minimum-cost, matching: a weighted perfect matching (Blossom V style)
//! is the planned replacement.
//!
//! Parity: with an odd triangle count one triangle must remain. When it touches a loop, it
//! is moved along an alternating path to a triangle none of whose corners lies on a loop,
//! where such a path of convex quads exists (not always: pentagon-based triangle migration
//! is the planned complement).

use super::domain::Direction;
use super::shape::{cross_deviation_deg_quick, frozen_corners_ok, is_convex, score};
use super::smooth::Incidence;
use super::triangulate::TriMesh;
use super::{corners, Element, NO_NODE};
use crate::geom::predicates::orient;
use glam::DVec2;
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
    /// Pairs with one reflex free corner made convex by moving that node.
    pub fixed_reflex: usize,
}

/// Pairs triangles of `tm` into quads. Nodes below `frozen` are loop nodes. Returns the
/// elements (quads, then the triangles left) and statistics.
pub fn recombine(
    tm: &mut TriMesh,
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
    sort_by_edge(&mut half, pts.len());
    // (cost, t, u, quad, within the Table I limits)
    let mut cands: Vec<(f64, u32, u32, [u32; 4], bool)> = Vec::new();
    // (t, u, quad, its one reflex corner), a free node: see [`fixable_corner`].
    let mut fixable: Vec<(u32, u32, [u32; 4], usize)> = Vec::new();
    // The cross angle, where it is one for the whole face (computed once; `angle_at`
    // ignores the point then), and the deviation of each half-edge from it, computed the
    // first time a quad side asks: each half-edge is a side of up to two candidates.
    let fixed_theta = match dir {
        Direction::Field(_) => None,
        _ => Some(dir.angle_at(DVec2::ZERO)),
    };
    let mut side_devs = SideDeviations::new(if fixed_theta.is_some() { nt } else { 0 });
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
        if !frozen_corners_ok(&quad, &qp, frozen) {
            continue;
        }
        if !is_convex(&qp) {
            if let Some(k) = fixable_corner(&quad, &qp, frozen) {
                fixable.push((t.min(u), t.max(u), quad, k));
            }
            continue;
        }
        let shape = score(&qp, eg);
        let good = shape > 1.0 / 3.0;
        let side_dev = match (fixed_theta, side_half_edges(&tm.tris, t, k, u, ku, &quad)) {
            // The quad's sides are the triangles' own half-edges, in their orientation,
            // so each side's deviation is its half-edge's (same subtraction, same angle).
            (Some(theta), Some(sides)) => {
                sides.map(|(tri, side)| side_devs.get(&tm.tris, pts, tri, side, theta))
            }
            _ => {
                let centre = 0.25 * (qp[0] + qp[1] + qp[2] + qp[3]);
                let theta = fixed_theta.unwrap_or_else(|| dir.angle_at(centre));
                [0, 1, 2, 3].map(|k| cross_deviation_deg_quick(qp[(k + 1) % 4] - qp[k], theta))
            }
        };
        let dev: f64 = side_dev.into_iter().sum::<f64>() / 4.0;
        let cost = shape - ALIGN_WEIGHT * dev / 45.0;
        cands.push((cost, t.min(u), t.max(u), quad, good));
    }
    // A pair (t, u) is one candidate, so the order is total and an unstable sort gives
    // the same order as a stable one, for less.
    // Sorted by an integer key in the order of (cost by `total_cmp`, descending; t; u),
    // the candidates gathered in [`candidate_order`].
    let cands: Vec<(f64, u32, u32, [u32; 4], bool)> = candidate_order(&cands)
        .into_iter()
        .map(|i| cands[i as usize])
        .collect();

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
    // Last resort, after every convex pair and only where triangles remain: pairs whose
    // one reflex corner is a free node, made convex below by moving that node (or split
    // again where no move works).
    if !fixable.is_empty() && mate.iter().filter(|&&m| m == NONE).take(2).count() == 2 {
        let fix_cands: Vec<(f64, u32, u32, [u32; 4], bool)> = fixable
            .iter()
            .map(|f| (-2.0, f.0, f.1, f.2, false))
            .collect();
        let (fix_start, fix_adj) = dual_adjacency(nt, cands.iter().chain(fix_cands.iter()));
        let fix_nbrs =
            |t: u32| &fix_adj[fix_start[t as usize] as usize..fix_start[t as usize + 1] as usize];
        for r in 0..nt as u32 {
            if mate[r as usize] == NONE && blossom.augment(r, &mut mate, &fix_nbrs) {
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

    // A pair may be both a convex candidate and (never) fixable: convex wins.
    let mut quad_of: Vec<(u32, u32, [u32; 4], Option<usize>)> = Vec::new();
    for c in &cands {
        if mate[c.1 as usize] == c.2 {
            quad_of.push((c.1, c.2, c.3, None));
        }
    }
    for f in &fixable {
        if mate[f.0 as usize] == f.1 {
            quad_of.push((f.0, f.1, f.2, Some(f.3)));
        }
    }
    // In the order of the first triangle, one per triangle (a matching): counted into
    // place, the order sort_unstable_by_key gave.
    let quad_of = by_first_triangle(&quad_of, nt);
    let mut elements: Vec<Element> = Vec::with_capacity(nt / 2 + 1);
    let mut pending: Vec<(usize, u32, u32, usize)> = Vec::new();
    for q in &quad_of {
        if let Some(k) = q.3 {
            pending.push((elements.len(), q.0, q.1, k));
        }
        elements.push(q.2);
    }
    for (t, tri) in tm.tris.iter().enumerate() {
        if mate[t] == NONE {
            elements.push([tri[0], tri[1], tri[2], NO_NODE]);
        }
    }
    if !pending.is_empty() {
        stats.fixed_reflex = repair_reflex(&mut tm.points, &mut elements, &pending, &tm.tris, eg);
    }
    stats.quads = elements.iter().filter(|e| e[3] != NO_NODE).count();
    stats.triangles = elements.len() - stats.quads;
    (elements, stats)
}

/// An integer whose ascending order is the descending order of `f64::total_cmp` (the
/// standard library's own mapping of the bits to a signed integer, then reversed).
fn descending_key(x: f64) -> i64 {
    let mut bits = x.to_bits() as i64;
    bits ^= (((bits >> 63) as u64) >> 1) as i64;
    !bits
}

/// The candidates' indices in the order of (`descending_key(cost)`, t, u), the order of
/// [`candidate_key`]: the cost keys by a least-significant-digit radix sort (8 bits a
/// pass, each pass stable; a pass whose digit is the same for every key moves nothing and
/// is skipped, as the sign and exponent bytes mostly are), then each run of equal costs
/// by (t, u), distinct as a pair is one candidate. The comparison sort of the full key it
/// replaces was a seventh of recombination; ties are rare but real (lattice faces).
fn candidate_order(cands: &[(f64, u32, u32, [u32; 4], bool)]) -> Vec<u32> {
    let mut items: Vec<(u64, u32)> = cands
        .iter()
        .enumerate()
        .map(|(i, c)| ((descending_key(c.0) as u64) ^ (1 << 63), i as u32))
        .collect();
    radix_sort_stable(&mut items);
    let tu = |&(_, i): &(u64, u32)| (cands[i as usize].1, cands[i as usize].2);
    let mut s = 0;
    while s < items.len() {
        let mut e = s + 1;
        while e < items.len() && items[e].0 == items[s].0 {
            e += 1;
        }
        if e - s > 1 {
            items[s..e].sort_unstable_by_key(tu);
        }
        s = e;
    }
    items.into_iter().map(|(_, i)| i).collect()
}

/// Stable sort of (key, index) pairs by key: LSD radix, 8 bits a pass, constant digits
/// skipped; short lists by a stable comparison sort.
fn radix_sort_stable(items: &mut Vec<(u64, u32)>) {
    let n = items.len();
    if n < 64 {
        items.sort_by_key(|x| x.0);
        return;
    }
    let mut counts = [[0u32; 256]; 8];
    for &(k, _) in items.iter() {
        for (d, c) in counts.iter_mut().enumerate() {
            c[((k >> (8 * d)) & 0xff) as usize] += 1;
        }
    }
    let mut buf = vec![(0u64, 0u32); n];
    for (d, c) in counts.iter_mut().enumerate() {
        if c.iter().any(|&x| x as usize == n) {
            continue;
        }
        let mut sum = 0u32;
        for x in c.iter_mut() {
            let v = *x;
            *x = sum;
            sum += v;
        }
        for &it in items.iter() {
            let b = ((it.0 >> (8 * d)) & 0xff) as usize;
            buf[c[b] as usize] = it;
            c[b] += 1;
        }
        std::mem::swap(items, &mut buf);
    }
}

/// The quads (t, u, corners, reflex corner) in ascending t, stable: for distinct t (each
/// triangle is in one matched pair at most) the order of any sort by t.
fn by_first_triangle(
    quads: &[(u32, u32, [u32; 4], Option<usize>)],
    nt: usize,
) -> Vec<(u32, u32, [u32; 4], Option<usize>)> {
    let mut start = vec![0u32; nt + 1];
    for q in quads {
        start[q.0 as usize + 1] += 1;
    }
    for t in 0..nt {
        start[t + 1] += start[t];
    }
    let mut out = vec![(0, 0, [0; 4], None); quads.len()];
    for q in quads {
        let at = &mut start[q.0 as usize];
        out[*at as usize] = *q;
        *at += 1;
    }
    out
}

/// One unsigned integer in the order of (`descending_key(cost)`, t, u): the signed key
/// with its sign bit flipped keeps its order as unsigned, above the two triangle ids.
#[cfg(test)]
fn candidate_key(cost: f64, t: u32, u: u32) -> u128 {
    let k = (descending_key(cost) as u64) ^ (1 << 63);
    ((k as u128) << 64) | ((t as u128) << 32) | u as u128
}

/// The half-edges (triangle, side: from corner `side` to the next) that are the sides of
/// the quad [a, d, b, c] of triangle t = (a, b, c) (shared edge a-b at its side k) and
/// triangle u (shared edge at its side ku, d its third corner), in the quad's side order,
/// where u runs the shared edge b -> a as a consistent orientation has it (`None`
/// otherwise, and the caller measures the sides itself).
fn side_half_edges(
    tris: &[[u32; 3]],
    t: u32,
    k: usize,
    u: u32,
    ku: usize,
    quad: &[u32; 4],
) -> Option<[(u32, usize); 4]> {
    let tu = tris[u as usize];
    if tu[ku] != quad[2] || tu[(ku + 1) % 3] != quad[0] {
        return None;
    }
    Some([
        (u, (ku + 1) % 3),
        (u, (ku + 2) % 3),
        (t, (k + 1) % 3),
        (t, (k + 2) % 3),
    ])
}

/// The deviation from one cross angle of each half-edge, computed on first use
/// ([`cross_deviation_deg_quick`] of the half-edge's vector, the same value a quad side
/// along it gets); NaN marks one not computed yet (a computed NaN, from NaN corners, is
/// computed again: the same bits).
struct SideDeviations {
    dev: Vec<f64>,
}

impl SideDeviations {
    fn new(nt: usize) -> SideDeviations {
        SideDeviations {
            dev: vec![f64::NAN; 3 * nt],
        }
    }

    #[inline]
    fn get(&mut self, tris: &[[u32; 3]], pts: &[DVec2], tri: u32, side: usize, theta: f64) -> f64 {
        let slot = &mut self.dev[3 * tri as usize + side];
        if slot.is_nan() {
            let tt = tris[tri as usize];
            let e = pts[tt[(side + 1) % 3] as usize] - pts[tt[side] as usize];
            *slot = cross_deviation_deg_quick(e, theta);
        }
        *slot
    }
}

/// Sorts half-edges ((lo, hi), triangle, side) as `sort_unstable` would (the tuples are
/// distinct), by counting them into one bucket per lower node first: each bucket holds a
/// node's few edges, so the sort is linear in the mesh where a comparison sort of the whole
/// list was a sixth of recombination.
fn sort_by_edge(half: &mut Vec<((u32, u32), u32, u8)>, node_count: usize) {
    let mut start = vec![0u32; node_count + 1];
    for h in half.iter() {
        start[h.0 .0 as usize + 1] += 1;
    }
    for i in 0..node_count {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut out = vec![((0, 0), 0, 0); half.len()];
    for h in half.iter() {
        let at = &mut fill[h.0 .0 as usize];
        out[*at as usize] = *h;
        *at += 1;
    }
    for w in start.windows(2) {
        out[w[0] as usize..w[1] as usize].sort_unstable();
    }
    *half = out;
}

/// Largest interior angle (degrees) a reflex corner of a fixable pair may have: a free
/// node this little past straight moves a short way to open it.
const MAX_FIXABLE_DEG: f64 = 200.0;

/// The one corner of a non-convex quad that is reflex (or straight), when it is a free
/// node no more than MAX_FIXABLE_DEG open and every other corner is convex: moving that
/// node back across the line through its neighbours makes the quad convex.
fn fixable_corner(quad: &[u32; 4], qp: &[DVec2; 4], frozen: usize) -> Option<usize> {
    let mut bad = None;
    for k in 0..4 {
        let (a, b, c) = (qp[(k + 3) % 4], qp[k], qp[(k + 1) % 4]);
        let cross = (b - a).perp_dot(c - b);
        if cross > 1e-12 * (b - a).length_squared().max((c - b).length_squared()) {
            continue;
        }
        if bad.is_some() || (quad[k] as usize) < frozen {
            return None;
        }
        let (u, v) = (a - b, c - b);
        let inner = 360.0 - u.perp_dot(v).atan2(u.dot(v)).to_degrees().rem_euclid(360.0);
        if inner > MAX_FIXABLE_DEG {
            return None;
        }
        bad = Some(k);
    }
    bad
}

/// Makes each pending quad (slot, its two triangles, its reflex corner) convex by moving
/// its reflex free node across the line through its two neighbours, away from the
/// opposite corner, to the position whose star (every
/// element using the node) is strictly convex by the exact predicate and scores best.
/// A quad no such move opens is split back into its two triangles. Returns how many were
/// opened. Quads are taken in slot order, so the result depends on the input alone.
fn repair_reflex(
    points: &mut [DVec2],
    elements: &mut Vec<Element>,
    pending: &[(usize, u32, u32, usize)],
    tris: &[[u32; 3]],
    eg: f64,
) -> usize {
    // Each node's elements in element order: the incidence of the elements as they come
    // in (one flat array; a list per node cost an allocation per node), then the triangles
    // appended where a quad is split back, (node, element) in the order they are added.
    let uses = Incidence::new(points.len(), elements);
    let mut added: Vec<(u32, u32)> = Vec::new();
    let star_ok = |points: &[DVec2], elements: &[Element], star: &[u32], node: u32| {
        let mut worst = f64::INFINITY;
        for &ei in star {
            let e = &elements[ei as usize];
            let c = corners(e);
            if !c.contains(&node) {
                continue;
            }
            let m = c.len();
            let convex = (0..m).all(|k| {
                orient(
                    points[c[k] as usize],
                    points[c[(k + 1) % m] as usize],
                    points[c[(k + 2) % m] as usize],
                ) > 0
            });
            if !convex {
                return None;
            }
            let pts: Vec<DVec2> = c.iter().map(|&k| points[k as usize]).collect();
            worst = worst.min(score(&pts, eg));
        }
        Some(worst)
    };
    let mut opened = 0;
    for &(slot, t, u, k) in pending {
        let q = elements[slot];
        let r = q[k];
        let (p, nq, s) = (q[(k + 3) % 4], q[(k + 1) % 4], q[(k + 2) % 4]);
        let m = 0.5 * (points[p as usize] + points[nq as usize]);
        let old = points[r as usize];
        // A reflex corner lies on the far corner's side of the line through its two
        // neighbours: it opens on the other side.
        let away = m - points[s as usize];
        let star: Vec<u32> = uses
            .of(r as usize)
            .iter()
            .copied()
            .chain(added.iter().filter(|a| a.0 == r).map(|a| a.1))
            .collect();
        let mut best: Option<(f64, DVec2)> = None;
        for alpha in [0.1, 0.2, 0.3, 0.4] {
            let cand = m + alpha * away;
            points[r as usize] = cand;
            if let Some(w) = star_ok(points, elements, &star, r) {
                if best.is_none_or(|b| w > b.0) {
                    best = Some((w, cand));
                }
            }
        }
        match best {
            Some((_, pos)) => {
                points[r as usize] = pos;
                opened += 1;
            }
            None => {
                points[r as usize] = old;
                let (a, b) = (tris[t as usize], tris[u as usize]);
                elements[slot] = [a[0], a[1], a[2], NO_NODE];
                let ub = elements.len() as u32;
                elements.push([b[0], b[1], b[2], NO_NODE]);
                for &n in &b {
                    added.push((n, ub));
                }
            }
        }
    }
    opened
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
    /// For a touched vertex that is a base, the first and last touch position (index
    /// into `touched`) of the vertices it is the base of, linked through `next_member`
    /// (by position): a vertex is its own base when touched, and a shrunk blossom hands
    /// its marked bases' members to the new base.
    members: Vec<(u32, u32)>,
    next_member: Vec<u32>,
    /// The bases `mark_path` marked for the blossom being shrunk.
    marked: Vec<u32>,
    /// The touch positions a shrunk blossom makes outer (kept to reuse its allocation).
    pulled: Vec<u32>,
    /// Blossoms shrunk (tests only).
    #[cfg(test)]
    shrunk: usize,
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
            members: vec![(NONE, NONE); n],
            next_member: Vec::new(),
            marked: Vec::new(),
            pulled: Vec::new(),
            #[cfg(test)]
            shrunk: 0,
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
            let j = self.touched.len() as u32;
            self.touched.push(v);
            self.members[v as usize] = (j, j);
            self.next_member.push(NONE);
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
            for b in [bv, bm] {
                if self.in_blossom[b as usize] != self.blossom_gen {
                    self.in_blossom[b as usize] = self.blossom_gen;
                    self.marked.push(b);
                }
            }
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
        self.next_member.clear();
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
                    self.marked.clear();
                    self.mark_path(v, cur, to, mate);
                    self.mark_path(to, cur, v, mate);
                    // Only vertices of this search can belong to the blossom; its inner
                    // vertices become outer and the search goes on from them.
                    // These are the touched vertices whose base was marked, in the order
                    // they were touched: the members of the marked bases (each base
                    // keeps its members' touch positions), sorted by position, rather
                    // than a scan of every touched vertex per blossom.
                    let mut at = std::mem::take(&mut self.pulled);
                    at.clear();
                    let marked = std::mem::take(&mut self.marked);
                    for &mb in &marked {
                        if self.seen[mb as usize] != self.gen {
                            continue; // no touched vertex has an untouched base
                        }
                        let mut j = self.members[mb as usize].0;
                        while j != NONE {
                            at.push(j);
                            j = self.next_member[j as usize];
                        }
                        if mb != cur {
                            // The marked base's members are now cur's.
                            let (h, t) = self.members[mb as usize];
                            let ct = self.members[cur as usize].1;
                            self.next_member[ct as usize] = h;
                            self.members[cur as usize].1 = t;
                        }
                    }
                    self.marked = marked;
                    at.sort_unstable();
                    // The unit tests check it against the scan it replaces.
                    #[cfg(test)]
                    {
                        let bg = self.blossom_gen;
                        let scan: Vec<u32> = (0..self.touched.len() as u32)
                            .filter(|&j| {
                                self.in_blossom[self.base(self.touched[j as usize]) as usize] == bg
                            })
                            .collect();
                        assert_eq!(scan, at);
                        self.shrunk += 1;
                    }
                    for &j in &at {
                        let i = self.touched[j as usize];
                        self.base_gen[i as usize] = self.gen;
                        self.base[i as usize] = cur;
                    }
                    for &j in &at {
                        self.visit(self.touched[j as usize]);
                    }
                    self.pulled = at;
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
    use crate::mesh::shape::cross_deviation_deg;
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
    fn descending_key_orders_as_total_cmp_reversed() {
        let xs = [
            f64::NEG_INFINITY,
            -2.5,
            -1.0,
            -f64::MIN_POSITIVE,
            -0.0,
            0.0,
            f64::MIN_POSITIVE,
            1.0 / 3.0,
            1.0,
            f64::INFINITY,
            f64::NAN,
            -f64::NAN,
        ];
        for &a in &xs {
            for &b in &xs {
                assert_eq!(
                    descending_key(a).cmp(&descending_key(b)),
                    b.total_cmp(&a),
                    "{a} {b}"
                );
            }
        }
    }

    #[test]
    fn candidate_key_orders_as_the_tuple_key() {
        let costs = [
            f64::NEG_INFINITY,
            -2.0,
            -0.0,
            0.0,
            1.0 / 3.0,
            0.5,
            1.0,
            f64::NAN,
        ];
        let ids = [0u32, 1, 7, u32::MAX - 1, u32::MAX];
        let mut all = Vec::new();
        for &c in &costs {
            for &t in &ids {
                for &u in &ids {
                    all.push((c, t, u));
                }
            }
        }
        for a in &all {
            for b in &all {
                assert_eq!(
                    candidate_key(a.0, a.1, a.2).cmp(&candidate_key(b.0, b.1, b.2)),
                    (descending_key(a.0), a.1, a.2).cmp(&(descending_key(b.0), b.1, b.2)),
                    "{a:?} {b:?}"
                );
            }
        }
    }

    #[test]
    fn candidate_order_is_the_order_of_the_full_key() {
        // Costs from a few values (many ties, broken by (t, u)), from every bit pattern
        // (all digits varying, both signs, infinities and NaN), and short lists sorted by
        // comparison: the order of sorting by candidate_key, which the unit test above
        // ties to (descending_key, t, u).
        let mut next = crate::test_random::bits(0x9e37_79b9_7f4a_7c15);
        let few = [0.25, -0.5, 1.0 / 3.0, 0.0, -0.0, 1.0];
        for (n, ties) in [
            (10, true),
            (63, false),
            (64, true),
            (1000, false),
            (3000, true),
        ] {
            let mut pairs = std::collections::BTreeSet::new();
            while pairs.len() < n {
                let t = (next() % 5000) as u32;
                let u = t + 1 + (next() % 7) as u32;
                pairs.insert((t, u));
            }
            let mut pairs: Vec<(u32, u32)> = pairs.into_iter().collect();
            // A scrambled start.
            for i in (1..pairs.len()).rev() {
                pairs.swap(i, (next() % (i as u64 + 1)) as usize);
            }
            let cands: Vec<(f64, u32, u32, [u32; 4], bool)> = pairs
                .iter()
                .map(|&(t, u)| {
                    let c = if ties {
                        few[(next() % few.len() as u64) as usize]
                    } else {
                        match next() % 50 {
                            0 => f64::NAN,
                            1 => f64::NEG_INFINITY,
                            2 => f64::INFINITY,
                            _ => f64::from_bits(next()),
                        }
                    };
                    (c, t, u, [0; 4], false)
                })
                .collect();
            let mut want: Vec<u32> = (0..n as u32).collect();
            want.sort_unstable_by_key(|&i| {
                let c = &cands[i as usize];
                candidate_key(c.0, c.1, c.2)
            });
            assert_eq!(candidate_order(&cands), want, "{n} {ties}");
        }
    }

    #[test]
    fn by_first_triangle_is_the_sort_by_first_triangle() {
        let q = |t: u32, k: Option<usize>| (t, t + 1, [t, t + 1, t + 2, t + 3], k);
        let quads = vec![
            q(7, None),
            q(0, Some(2)),
            q(9, None),
            q(3, Some(1)),
            q(4, None),
        ];
        let mut want = quads.clone();
        want.sort_unstable_by_key(|q| q.0);
        assert_eq!(by_first_triangle(&quads, 11), want);
        assert!(by_first_triangle(&[], 5).is_empty());
    }

    /// Maximum matching size of a small graph, by exhaustion over vertex subsets.
    fn max_matching(n: usize, adj: &[Vec<u32>]) -> usize {
        let mut best = vec![0usize; 1 << n];
        for m in 1..(1usize << n) {
            let v = m.trailing_zeros() as usize;
            let rest = m & !(1 << v);
            let mut b = best[rest];
            for &w in &adj[v] {
                if rest & (1 << w) != 0 {
                    b = b.max(1 + best[rest & !(1 << w)]);
                }
            }
            best[m] = b;
        }
        best[(1 << n) - 1]
    }

    #[test]
    fn blossom_member_lists_pull_what_the_scan_pulled() {
        // Random sparse graphs full of odd cycles, searched from every free vertex after a
        // poor greedy start: every shrink's pulled vertices are checked against a scan of
        // all touched ones (inside `augment`, under cfg(test)), and the matching reached
        // is maximum (Edmonds' search finds a path whenever one exists; these are far
        // inside the search budget).
        let mut bits = crate::test_random::bits(0x5851_f42d_4c95_7f2d);
        let mut next = move |k: u64| (bits() >> 33) % k;
        let mut shrunk = 0;
        for round in 0..300 {
            let n = 6 + (round % 9) as usize;
            let mut adj = vec![Vec::new(); n];
            let edges = n + next(n as u64 + 1) as usize;
            for _ in 0..edges {
                let (a, b) = (next(n as u64) as u32, next(n as u64) as u32);
                if a != b && !adj[a as usize].contains(&b) {
                    adj[a as usize].push(b);
                    adj[b as usize].push(a);
                }
            }
            let mut mate = vec![NONE; n];
            for a in 0..n as u32 {
                for &b in &adj[a as usize] {
                    if mate[a as usize] == NONE && mate[b as usize] == NONE && next(3) == 0 {
                        mate[a as usize] = b;
                        mate[b as usize] = a;
                    }
                }
            }
            let nbrs = |t: u32| adj[t as usize].as_slice();
            let mut blossom = Blossom::new(n);
            for r in 0..n as u32 {
                if mate[r as usize] == NONE {
                    blossom.augment(r, &mut mate, &nbrs);
                }
            }
            shrunk += blossom.shrunk;
            for v in 0..n {
                let m = mate[v];
                if m != NONE {
                    assert_eq!(mate[m as usize], v as u32);
                    assert!(adj[v].contains(&m));
                }
            }
            let size = mate.iter().filter(|&&m| m != NONE).count() / 2;
            assert_eq!(size, max_matching(n, &adj), "round {round}");
        }
        assert!(shrunk > 100, "only {shrunk} blossoms shrunk");
    }

    /// A jittered lattice, triangulated: pairs of every shape, no two costs alike.
    fn jittered(n: usize, amp: f64) -> (TriMesh, usize) {
        let (mut pts, k) = grid(n);
        for (i, p) in pts.iter_mut().enumerate().skip(k) {
            *p += amp * DVec2::new((i as f64 * 1.7).sin(), (i as f64 * 2.3).cos());
        }
        (triangulate(pts, &[k]).unwrap(), k)
    }

    #[test]
    fn cached_side_deviations_are_the_quad_sides_own() {
        // Every pair across an interior edge: the half-edges named for its quad's sides
        // run along those sides, and the cached deviation of each (asked twice, once per
        // quad it bounds) is the side's own, bit for bit.
        let (tm, _) = jittered(9, 0.2);
        let theta = 0.3;
        let mut devs = SideDeviations::new(tm.tris.len());
        let mut checked = 0;
        for (t, tt) in tm.tris.iter().enumerate() {
            for (u, tu) in tm.tris.iter().enumerate() {
                if u == t {
                    continue;
                }
                for k in 0..3 {
                    for ku in 0..3 {
                        let (a, b, c) = (tt[k], tt[(k + 1) % 3], tt[(k + 2) % 3]);
                        if tu[ku] != b || tu[(ku + 1) % 3] != a {
                            continue;
                        }
                        let quad = [a, tu[(ku + 2) % 3], b, c];
                        let qp = quad.map(|n| tm.points[n as usize]);
                        let sides = side_half_edges(&tm.tris, t as u32, k, u as u32, ku, &quad)
                            .expect("a consistent orientation");
                        for (j, &(tri, side)) in sides.iter().enumerate() {
                            let want = cross_deviation_deg(qp[(j + 1) % 4] - qp[j], theta);
                            let got = devs.get(&tm.tris, &tm.points, tri, side, theta);
                            assert_eq!(got.to_bits(), want.to_bits());
                        }
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 200, "{checked}");
        // A triangle listed the other way round is refused, not misread.
        let (t, u) = (0u32, 1u32);
        let tris = [[0, 1, 2], [0, 1, 3]];
        assert_eq!(side_half_edges(&tris, t, 0, u, 0, &[0, 3, 1, 2]), None);
    }

    #[test]
    fn one_axis_recombines_as_the_same_constant_field() {
        // The one-axis path takes cached per-half-edge deviations, a field measures each
        // candidate's sides itself: a field that is that axis everywhere gives the same
        // mesh and statistics, so the cache changed no cost.
        for (n, amp, theta) in [(9, 0.2, 0.3), (8, 0.12, 0.0), (10, 0.25, 1.2)] {
            let axis = Direction::Axis(theta);
            let f = move |_: DVec2| theta;
            let field = Direction::Field(&f);
            let (mut a, k) = jittered(n, amp);
            let (mut b, _) = jittered(n, amp);
            let ra = recombine(&mut a, k, 1.0, &axis);
            let rb = recombine(&mut b, k, 1.0, &field);
            assert_eq!(ra, rb);
            assert!(ra.1.quads > 0);
            assert_eq!(
                a.points.iter().map(|p| p.to_array()).collect::<Vec<_>>(),
                b.points.iter().map(|p| p.to_array()).collect::<Vec<_>>()
            );
        }
    }

    #[test]
    fn lattice_recombines_into_all_squares() {
        let (pts, k) = grid(6);
        let mut tm = triangulate(pts, &[k]).unwrap();
        let (el, st) = recombine(&mut tm, k, 1.0, &Direction::Uv);
        assert_eq!(st.triangles, 0);
        assert_eq!(st.quads, 36);
        assert_eq!(el.len(), 36);
    }

    #[test]
    fn a_pair_reflex_at_a_free_node_is_opened_by_moving_it() {
        // Quad 0-1-2-3 with node 3 inside triangle 0-1-2: reflex at 3 (190 degrees), a
        // free node.
        let p = |x: f64, y: f64| DVec2::new(x, y);
        let mut pts = vec![p(0., 0.), p(2., 0.), p(2., 2.), p(1., 0.85)];
        let quad = [0, 1, 2, 3];
        let qp = quad.map(|k| pts[k as usize]);
        assert!(!is_convex(&qp));
        assert_eq!(fixable_corner(&quad, &qp, 3), Some(3));
        // A frozen reflex corner cannot move.
        assert_eq!(fixable_corner(&quad, &qp, 4), None);
        let tris = [[0, 1, 3], [1, 2, 3]];
        let mut el: Vec<Element> = vec![quad];
        assert_eq!(
            repair_reflex(&mut pts, &mut el, &[(0, 0, 1, 3)], &tris, 2.0),
            1
        );
        assert_eq!(el, vec![quad]);
        assert!(is_convex(&quad.map(|k| pts[k as usize])), "{:?}", pts[3]);
        assert_eq!(pts[..3], [p(0., 0.), p(2., 0.), p(2., 2.)]);
        // Where the node's other elements forbid every move, the pair is split again:
        // a triangle 3-0-4 hugging node 3 from the side it would move to.
        let mut pts = vec![p(0., 0.), p(2., 0.), p(2., 2.), p(1., 0.85), p(0.3, 0.6)];
        let mut el: Vec<Element> = vec![quad, [3, 2, 4, NO_NODE], [0, 3, 4, NO_NODE]];
        let n = repair_reflex(&mut pts, &mut el, &[(0, 0, 1, 3)], &tris, 2.0);
        assert_eq!(n, 0);
        assert_eq!(pts[3], p(1., 0.85));
        assert_eq!(el.len(), 4);
        assert!(el.iter().all(|e| e[3] == NO_NODE));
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
        let mut tm = triangulate(pts, &[k + 1]).unwrap();
        assert_eq!(tm.tris.len() % 2, 1);
        let (el, st) = recombine(&mut tm, k + 1, 1.0, &Direction::Uv);
        assert_eq!(st.triangles, 1);
        // Exactly one triangle. Moving it off the loop along alternating paths is tried
        // (`parity_moved`), but on this lattice every path off the bottom row is a
        // non-convex pair, so it stays there: triangle migration is still to come.
        assert_eq!(el.iter().filter(|e| e[3] == NO_NODE).count(), 1);
        assert_eq!(st.triangles, 1);
    }
}
