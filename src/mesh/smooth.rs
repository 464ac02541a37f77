//! Guarded smoothing: each free node moves toward the mean of its edge neighbours
//! (Laplacian), or half-way if the full step is refused, and a move is kept only if its star
//! improves by [`score`] (a better worst element, or the same worst and a better sum) and
//! every star element stays strictly convex by the exact predicate. Stars already near
//! ideal are not touched. Loop nodes never move.

use super::shape::{angle_score, score};
use super::{corners, Element};
use crate::geom::predicates::orient;
use glam::DVec2;
use std::f64::consts::FRAC_1_SQRT_2;

/// Node-to-element incidence in one flat array.
pub struct Incidence {
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Incidence {
    pub fn new(n_nodes: usize, elements: &[Element]) -> Incidence {
        let mut start = vec![0u32; n_nodes + 1];
        for e in elements {
            for &k in corners(e) {
                start[k as usize + 1] += 1;
            }
        }
        for i in 0..n_nodes {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; start[n_nodes] as usize];
        for (ei, e) in elements.iter().enumerate() {
            for &k in corners(e) {
                items[fill[k as usize] as usize] = ei as u32;
                fill[k as usize] += 1;
            }
        }
        Incidence { start, items }
    }

    pub fn of(&self, node: usize) -> &[u32] {
        &self.items[self.start[node] as usize..self.start[node + 1] as usize]
    }
}

/// Stars whose worst element scores at least this are left alone.
const GOOD_ENOUGH: f64 = 0.9;

/// What smoothing did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SmoothStats {
    pub sweeps: usize,
    pub moves: usize,
}

fn element_pts(nodes: &[DVec2], e: &Element, buf: &mut Vec<DVec2>) {
    buf.clear();
    buf.extend(corners(e).iter().map(|&k| nodes[k as usize]));
}

/// The worst score of the star and the sum of its scores; each element's score is left in
/// `out`, in star order.
fn star_scores(
    nodes: &[DVec2],
    elements: &[Element],
    star: &[u32],
    eg: f64,
    out: &mut Vec<f64>,
) -> (f64, f64) {
    star_measures(nodes, elements, star, eg, out, score)
}

/// [`star_scores`] by any per-element measure.
fn star_measures(
    nodes: &[DVec2],
    elements: &[Element],
    star: &[u32],
    eg: f64,
    out: &mut Vec<f64>,
    measure: fn(&[DVec2], f64) -> f64,
) -> (f64, f64) {
    let mut buf = Vec::with_capacity(4);
    let mut m = f64::INFINITY;
    let mut sum = 0.0;
    out.clear();
    for &ei in star {
        element_pts(nodes, &elements[ei as usize], &mut buf);
        let s = measure(&buf, eg);
        out.push(s);
        m = m.min(s);
        sum += s;
    }
    (m, sum)
}

/// Better worst element, or the same worst element and a better star overall. Never "the
/// same worst and a worse rest", which lets a regular lattice drift.
fn improves(new: (f64, f64), old: (f64, f64)) -> bool {
    new.0 > old.0 + 1e-9 || (new.0 >= old.0 - 1e-12 && new.1 > old.1 + 1e-9)
}

fn star_exactly_convex(nodes: &[DVec2], elements: &[Element], star: &[u32]) -> bool {
    star.iter().all(|&ei| {
        let c = corners(&elements[ei as usize]);
        let m = c.len();
        (0..m).all(|k| {
            orient(
                nodes[c[k] as usize],
                nodes[c[(k + 1) % m] as usize],
                nodes[c[(k + 2) % m] as usize],
            ) > 0
        })
    })
}

/// Smooths nodes `movable` of `nodes` in place (all others stay), `sweeps` Gauss-Seidel
/// sweeps in index order.
pub fn smooth(
    nodes: &mut [DVec2],
    elements: &[Element],
    movable: std::ops::Range<usize>,
    eg: f64,
    sweeps: usize,
) -> SmoothStats {
    let inc = Incidence::new(nodes.len(), elements);
    let mut stats = SmoothStats::default();
    let mut nbr: Vec<u32> = Vec::new();
    // Only nodes with a neighbour that moved in the last sweep can gain anything: later
    // sweeps cost what changed, not the mesh size.
    let mut active = vec![true; nodes.len()];
    // Element scores, kept current as nodes move, so a node's "before" costs nothing.
    let mut buf = Vec::with_capacity(4);
    let mut cache: Vec<f64> = elements
        .iter()
        .map(|e| {
            element_pts(nodes, e, &mut buf);
            score(&buf, eg)
        })
        .collect();
    let mut fresh: Vec<f64> = Vec::new();
    let mut next_active = vec![false; nodes.len()];
    for _ in 0..sweeps {
        let mut moved = 0;
        for v in movable.clone() {
            if !active[v] {
                continue;
            }
            let star = inc.of(v);
            if star.is_empty() {
                continue;
            }
            nbr.clear();
            for &ei in star {
                let c = corners(&elements[ei as usize]);
                let m = c.len();
                let at = c.iter().position(|&k| k as usize == v).unwrap_or(0);
                nbr.push(c[(at + 1) % m]);
                nbr.push(c[(at + m - 1) % m]);
            }
            nbr.sort_unstable();
            nbr.dedup();
            let target = nbr.iter().map(|&k| nodes[k as usize]).sum::<DVec2>() / nbr.len() as f64;
            let old = nodes[v];
            // A node already at its neighbours' mean (the regular lattice interior) has
            // nothing to gain; skipping it keeps later sweeps proportional to the changes.
            if target.distance_squared(old) <= (1e-4 * eg) * (1e-4 * eg) {
                continue;
            }
            let before = star
                .iter()
                .map(|&e| cache[e as usize])
                .fold((f64::INFINITY, 0.0), |(m, t), x| (m.min(x), t + x));
            // A star that is already near-ideal stays as it is: moving it could only trade
            // its alignment and regularity for nothing (the lattice drifts otherwise).
            if before.0 >= GOOD_ENOUGH {
                continue;
            }
            let mut accepted = false;
            for step in [1.0, 0.5] {
                nodes[v] = old + step * (target - old);
                if star_exactly_convex(nodes, elements, star)
                    && improves(star_scores(nodes, elements, star, eg, &mut fresh), before)
                {
                    accepted = true;
                    break;
                }
            }
            if accepted {
                for (&e, &x) in star.iter().zip(&fresh) {
                    cache[e as usize] = x;
                }
                moved += 1;
                next_active[v] = true;
                for &k in &nbr {
                    next_active[k as usize] = true;
                }
            } else {
                nodes[v] = old;
            }
        }
        std::mem::swap(&mut active, &mut next_active);
        next_active.iter_mut().for_each(|a| *a = false);
        stats.sweeps += 1;
        stats.moves += moved;
        if moved == 0 {
            break;
        }
    }
    stats
}

/// Local max-min optimisation on the free nodes of elements scoring below `below`: a
/// compass search (eight directions, steps from 0.3 Eg down to 0.02 Eg) keeps each move
/// that leaves fewer failing elements in the node's star, or as many and a better star
/// (worst element first, then the sum), and every star element strictly convex. Runs where smoothing is stuck, so only few nodes.
pub fn optimize_failing(
    nodes: &mut [DVec2],
    elements: &[Element],
    movable: std::ops::Range<usize>,
    eg: f64,
    below: f64,
) -> usize {
    compass_search(nodes, elements, movable, eg, below, true, score)
}

/// Angle score below which an element is near degenerate: a corner within about 4
/// degrees of 0 or 180.
pub const DEGENERATE_SCORE: f64 = 0.05;

/// The same compass search on the free nodes of near-degenerate elements (angle score
/// below [`DEGENERATE_SCORE`]), judged by the star's worst angle alone. Such an element
/// usually also fails a size limit its frozen corners fix (an edge across a narrow part),
/// which dominates [`score`] whatever the free node does, so nothing else ever opens its
/// flat corner.
pub fn open_degenerate(
    nodes: &mut [DVec2],
    elements: &[Element],
    movable: std::ops::Range<usize>,
    eg: f64,
) -> usize {
    compass_search(
        nodes,
        elements,
        movable,
        eg,
        DEGENERATE_SCORE,
        false,
        |p, _| angle_score(p),
    )
}

fn compass_search(
    nodes: &mut [DVec2],
    elements: &[Element],
    movable: std::ops::Range<usize>,
    eg: f64,
    below: f64,
    count_failures_first: bool,
    measure: fn(&[DVec2], f64) -> f64,
) -> usize {
    let inc = Incidence::new(nodes.len(), elements);
    let mut buf = Vec::with_capacity(4);
    let mut targets: Vec<u32> = Vec::new();
    for e in elements {
        element_pts(nodes, e, &mut buf);
        if measure(&buf, eg) < below {
            targets.extend(
                corners(e)
                    .iter()
                    .filter(|&&k| movable.contains(&(k as usize))),
            );
        }
    }
    targets.sort_unstable();
    targets.dedup();
    let dirs: [DVec2; 8] = [
        DVec2::new(1.0, 0.0),
        DVec2::new(0.0, 1.0),
        DVec2::new(-1.0, 0.0),
        DVec2::new(0.0, -1.0),
        DVec2::new(FRAC_1_SQRT_2, FRAC_1_SQRT_2),
        DVec2::new(-FRAC_1_SQRT_2, FRAC_1_SQRT_2),
        DVec2::new(-FRAC_1_SQRT_2, -FRAC_1_SQRT_2),
        DVec2::new(FRAC_1_SQRT_2, -FRAC_1_SQRT_2),
    ];
    let mut fresh = Vec::new();
    let mut moved = 0;
    for _round in 0..2 {
        for &v in &targets {
            let v = v as usize;
            let star = inc.of(v);
            let s0 = star_measures(nodes, elements, star, eg, &mut fresh, measure);
            let fails0 = if count_failures_first {
                fresh.iter().filter(|&&x| x < below).count()
            } else {
                0
            };
            let mut best = (fails0, s0);
            let mut improved = false;
            let mut step = 0.3 * eg;
            while step >= 0.02 * eg {
                let centre = nodes[v];
                let mut best_here: Option<DVec2> = None;
                for d in dirs {
                    nodes[v] = centre + step * d;
                    if !star_exactly_convex(nodes, elements, star) {
                        continue;
                    }
                    let s = star_measures(nodes, elements, star, eg, &mut fresh, measure);
                    let fails = if count_failures_first {
                        fresh.iter().filter(|&&x| x < below).count()
                    } else {
                        0
                    };
                    // Fewer failing elements first; then the usual star improvement.
                    if fails < best.0 || (fails == best.0 && improves(s, best.1)) {
                        best = (fails, s);
                        best_here = Some(nodes[v]);
                    }
                }
                match best_here {
                    Some(p) => {
                        nodes[v] = p;
                        improved = true;
                    }
                    None => {
                        nodes[v] = centre;
                        step *= 0.5;
                    }
                }
            }
            if improved {
                moved += 1;
            }
        }
    }
    moved
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pulls_a_displaced_centre_node_back() {
        // 3 x 3 nodes, four quads, the centre node displaced.
        let mut nodes = Vec::new();
        for y in 0..3 {
            for x in 0..3 {
                nodes.push(DVec2::new(x as f64, y as f64));
            }
        }
        nodes[4] = DVec2::new(1.3, 0.8);
        // Frozen first: reorder so the centre is last.
        nodes.swap(4, 8);
        let id = |x: u32, y: u32| -> u32 {
            let k = y * 3 + x;
            match k {
                4 => 8,
                8 => 4,
                k => k,
            }
        };
        let mut el = Vec::new();
        for y in 0..2 {
            for x in 0..2 {
                el.push([id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1)]);
            }
        }
        let st = smooth(&mut nodes, &el, 8..9, 1.0, 10);
        assert!(st.moves > 0);
        assert!(
            nodes[8].distance(DVec2::new(1.0, 1.0)) < 1e-6,
            "{}",
            nodes[8]
        );
        assert_eq!(nodes[4], DVec2::new(2.0, 2.0));
    }
}
