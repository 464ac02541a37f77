//! Guarded smoothing: each free node moves toward the mean of its edge neighbours
//! (Laplacian), or half-way if the full step is refused, and a move is kept only if its star
//! improves by the element score (a better worst element, or the same worst and a better
//! sum) and every star element stays strictly convex by the exact predicate. Stars already
//! near ideal are not touched. Fixed nodes (loop nodes, and whatever else the caller does
//! not list as movable) never move.
//!
//! Elements are judged by [`score`]. The compass searches ([`optimize_failing`],
//! [`open_degenerate`]) work only on the nodes of failing elements, and a later round
//! only where a star changed since its last search and still fails; a search stops once
//! its star has no failing element. Candidate stars are scored element by element, the
//! worst element first, and dropped at the first element that rules them out (screened
//! against the level it must reach before its exact score: [`score_at_least`]), and the
//! exact convexity test runs only for a move that would be kept.

use super::shape::{
    angle_score, exactly_convex, is_convex, score, score_at_least, AngleLimits, Level,
    MovingElement, Screened,
};
use super::{corner_points, corners, Element};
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

/// What a search maximises per element.
#[derive(Clone, Copy, PartialEq)]
enum Measure {
    /// [`score`].
    Score,
    /// The angle term alone, -1 for an element that is not convex by a clear margin.
    Angle,
}

/// Per element, whether it has a side between two fixed nodes shorter than Eg / sqrt(2):
/// the sides [`super::forced`] counts as forcing a min_length failure.
pub fn on_short_fixed_side(
    nodes: &[DVec2],
    elements: &[Element],
    movable: &[bool],
    eg: f64,
) -> Vec<bool> {
    elements
        .iter()
        .map(|e| short_fixed_side(nodes, e, movable, eg))
        .collect()
}

/// [`on_short_fixed_side`] of one element.
fn short_fixed_side(nodes: &[DVec2], e: &Element, movable: &[bool], eg: f64) -> bool {
    let c = corners(e);
    let m = c.len();
    (0..m).any(|k| {
        let (a, b) = (c[k] as usize, c[(k + 1) % m] as usize);
        !movable[a] && !movable[b] && nodes[a].distance(nodes[b]) < eg * FRAC_1_SQRT_2
    })
}

/// A star element's corner points with the searched node's corner left to fill in: a
/// search moves one node only, so its star's other corners are gathered once per search
/// rather than once per candidate, and what they fix for the screening too
/// ([`MovingElement`]).
#[derive(Clone, Copy)]
pub(super) struct Local {
    moving: MovingElement,
}

impl Local {
    pub(super) fn new(nodes: &[DVec2], elements: &[Element], ei: u32, v: usize) -> Local {
        let (p, n) = corner_points(nodes, &elements[ei as usize]);
        let c = corners(&elements[ei as usize]);
        let at = c
            .iter()
            .position(|&k| k as usize == v)
            .expect("star element without its node");
        Local {
            moving: MovingElement::new(&p, n, at),
        }
    }

    /// The corner points with the searched node at `x`: the same points
    /// [`corner_points`] gives once the node is there.
    pub(super) fn with(&self, x: DVec2) -> ([DVec2; 4], usize) {
        self.moving.with(x)
    }

    /// With the searched node at `x`: `Below` if a `size_limit` is given and
    /// [`size_surely_below`] finds the element below it, else
    /// [`super::shape::screen_score`] at `hi`
    /// and `lo`, bit for bit.
    /// [`score`] with the searched node at `x`, bit for bit.
    fn score(&self, x: DVec2, eg: f64) -> f64 {
        self.moving.score(x, eg)
    }

    fn screen(
        &self,
        x: DVec2,
        eg: f64,
        hi: &Level,
        lo: &Level,
        size_limit: Option<f64>,
    ) -> Screened {
        self.moving.screen(x, eg, hi, lo, size_limit)
    }
}

/// The elements and their incidence: what every star evaluation needs.
struct Stars<'a> {
    elements: &'a [Element],
    inc: Incidence,
    eg: f64,
}

impl<'a> Stars<'a> {
    fn new(nodes: &[DVec2], elements: &'a [Element], eg: f64) -> Stars<'a> {
        Stars {
            elements,
            inc: Incidence::new(nodes.len(), elements),
            eg,
        }
    }

    fn corner_points(&self, nodes: &[DVec2], ei: usize) -> ([DVec2; 4], usize) {
        corner_points(nodes, &self.elements[ei])
    }

    /// [`score_at_least`] of element `ei`: `None` if it is surely below `level`.
    fn score_at_least(&self, nodes: &[DVec2], ei: usize, level: &Level) -> Option<f64> {
        let (p, n) = self.corner_points(nodes, ei);
        score_at_least(&p[..n], self.eg, level)
    }

    fn measure(&self, nodes: &[DVec2], ei: usize, how: Measure) -> f64 {
        measure(nodes, &self.elements[ei], self.eg, how)
    }

    /// The failure cost, worst value and sum of values of the star as it is now, if that
    /// beats `best`: a lower cost, or the same cost and [`improves`]. `None` as soon as it
    /// cannot (the cost only grows and the worst only falls as elements are added), or
    /// when an element is not convex by a clear margin.
    ///
    /// For [`Measure::Score`], `levels` are `below` and the best star's worst less 1e-12,
    /// the two levels a score is compared with: an element surely below both rules the
    /// candidate out without its exact score once the failures it adds reach the best's.
    /// [`Self::bounded_exact`], with the same answer (a survivor is scored exactly reusing
    /// the exact scores the screening found), but most candidates are ruled out
    /// without the exact score of every element: one surely at or above the best's worst
    /// (and surely on one side of `below`) cannot rule a candidate out by its worst, and its
    /// exact value matters only to a candidate that survives every element, which is then
    /// scored exactly. Measured on rotor_face147: 96 % of the candidates are ruled out, and
    /// of their elements 3 % need the exact score; the rotor faces mesh 10 % faster.
    /// `local` holds the star's elements in star order, and where the searched
    /// node now is, `pos` (the score path reads the corners from them).
    #[allow(clippy::too_many_arguments)]
    fn bounded(
        &self,
        nodes: &[DVec2],
        star: &[u32],
        local: &[Local],
        pos: DVec2,
        how: Measure,
        below: f64,
        fail_cost: &[usize],
        best: (usize, (f64, f64)),
        levels: &[Level; 2],
        known: &mut [Option<f64>],
    ) -> Option<(usize, (f64, f64))> {
        if how != Measure::Score {
            return self.bounded_exact(nodes, star, how, below, fail_cost, best, levels);
        }
        let mut cost = 0;
        let mut m = f64::INFINITY;
        // Exact scores found while screening, in star order (None: only known to be at
        // or above the best's worst, or surely failing below it): a candidate that
        // survives is then scored exactly without computing them again. The caller's
        // buffer, one slot per star element, written in place: a candidate is mostly ruled
        // out at its first element, and growing a list per candidate cost more than that.
        debug_assert_eq!(local.len(), star.len());
        debug_assert_eq!(known.len(), star.len());
        // Where the best star fails, its worst element mostly fails by its length term, a
        // loop segment too short for any element on it to pass (src/mesh/forced.rs), and
        // most candidates shorten it: each element is tested on that term alone before
        // its corners are. `Below` is all the branches below ask of it there: an
        // element surely below the best's worst (a non-convex one is too, at -1), so
        // surely failing; a survivor is scored exactly all the same. Measured on
        // rotor_face147: -3.6 % instructions (-3.2 % testing the first element only), the
        // same meshes.
        let size_limit = (levels[1].t() <= levels[0].t())
            .then(|| size_limit_sq(levels[1].t(), self.eg))
            .flatten();
        for ((&e, l), slot) in star.iter().zip(local).zip(known.iter_mut()) {
            let screened = l.screen(pos, self.eg, &levels[1], &levels[0], size_limit);
            let x = match screened {
                Screened::AtLeast { below_low } => {
                    if below_low {
                        cost += fail_cost[e as usize];
                    }
                    if cost > best.0 || (cost == best.0 && m < best.1 .0 - 1e-12) {
                        return None;
                    }
                    *slot = None;
                    continue;
                }
                // As in `bounded_exact`.
                Screened::Below if cost >= best.0 => return None,
                // Here the best star fails (its cost is above 0), so its worst, which this
                // element is surely below, is below `below`: the element fails too, and
                // the test against `below` that `bounded_exact` makes would only find
                // that out again. Its exact score matters only to a candidate that
                // survives every element, which is then scored exactly: until then it is
                // surely below the best's worst, all the rejections above ask of it.
                Screened::Below if levels[1].t() <= levels[0].t() => {
                    cost += fail_cost[e as usize];
                    if cost >= best.0 {
                        return None;
                    }
                    m = f64::NEG_INFINITY;
                    *slot = None;
                    continue;
                }
                Screened::Below => {
                    let (p, n) = l.with(pos);
                    match score_at_least(&p[..n], self.eg, &levels[0]) {
                        Some(x) => x,
                        None if cost + fail_cost[e as usize] >= best.0 => return None,
                        None => l.score(pos, self.eg),
                    }
                }
                Screened::Exact(x) => x,
            };
            if x <= -1.0 {
                return None;
            }
            if x < below {
                cost += fail_cost[e as usize];
            }
            m = m.min(x);
            if cost > best.0 || (cost == best.0 && m < best.1 .0 - 1e-12) {
                return None;
            }
            *slot = Some(x);
        }
        // `bounded_exact` on the exact scores: every score it would find is the exact one
        // (`score_at_least` returns it bit for bit where it returns one), and where it
        // rules a candidate out early on a score surely below a level, the exact score
        // below that level rules it out at the same element here.
        // Every exact score is left in `known`: for a candidate that is kept, they are the
        // star's values at its place.
        let mut cost = 0;
        let mut m = f64::INFINITY;
        let mut sum = 0.0;
        for ((&e, k), l) in star.iter().zip(known.iter_mut()).zip(local) {
            let x = *k.get_or_insert_with(|| l.score(pos, self.eg));
            if x <= -1.0 {
                return None;
            }
            if x < below {
                cost += fail_cost[e as usize];
            }
            m = m.min(x);
            sum += x;
            if cost > best.0 || (cost == best.0 && m < best.1 .0 - 1e-12) {
                return None;
            }
        }
        (cost < best.0 || improves((m, sum), best.1)).then_some((cost, (m, sum)))
    }

    #[allow(clippy::too_many_arguments)]
    fn bounded_exact(
        &self,
        nodes: &[DVec2],
        star: &[u32],
        how: Measure,
        below: f64,
        fail_cost: &[usize],
        best: (usize, (f64, f64)),
        levels: &[Level; 2],
    ) -> Option<(usize, (f64, f64))> {
        let mut cost = 0;
        let mut m = f64::INFINITY;
        let mut sum = 0.0;
        for &e in star {
            let x = if how == Measure::Score {
                match self.score_at_least(nodes, e as usize, &levels[1]) {
                    Some(x) => x,
                    // Surely below the best worst: the candidate is out if the failures
                    // reach the best's (they only grow), even more so if this one fails.
                    None if cost >= best.0 => return None,
                    None => match self.score_at_least(nodes, e as usize, &levels[0]) {
                        Some(x) => x,
                        None if cost + fail_cost[e as usize] >= best.0 => return None,
                        // Fewer failures could still win: the exact worst and sum decide.
                        None => self.measure(nodes, e as usize, how),
                    },
                }
            } else {
                self.measure(nodes, e as usize, how)
            };
            if x <= -1.0 {
                return None;
            }
            if x < below {
                cost += fail_cost[e as usize];
            }
            m = m.min(x);
            sum += x;
            if cost > best.0 || (cost == best.0 && m < best.1 .0 - 1e-12) {
                return None;
            }
        }
        (cost < best.0 || improves((m, sum), best.1)).then_some((cost, (m, sum)))
    }

    /// Whether the star's scores as it is now [`improves`] on `before`, every element
    /// convex by a clear margin; the scores are left in `out`, in star order, when it does.
    /// Stops at the first element that rules it out.
    /// `level` is `before.0 - 1e-12`, the level no element may fall below.
    /// `first` (a position in `star`) is judged before the others: the element most likely
    /// to rule the move out. Its score is the same wherever it is computed, and each way
    /// out is a fact about one element (surely or exactly below the level, not convex), so
    /// the answer and `out` are those of the plain star order whichever it is.
    /// `ruled_out` is set to the position of the element that ruled the move out, if one
    /// did.
    #[allow(clippy::too_many_arguments)]
    fn improving(
        &self,
        nodes: &[DVec2],
        star: &[u32],
        first: usize,
        before: (f64, f64),
        level: &Level,
        out: &mut Vec<f64>,
        ruled_out: &mut Option<usize>,
    ) -> bool {
        out.clear();
        *ruled_out = Some(first);
        let Some(x_first) = self.score_at_least(nodes, star[first] as usize, level) else {
            return false;
        };
        if x_first <= -1.0 || x_first < before.0 - 1e-12 {
            return false;
        }
        let mut m = f64::INFINITY;
        let mut sum = 0.0;
        for (i, &e) in star.iter().enumerate() {
            *ruled_out = Some(i);
            let x = if i == first {
                x_first
            } else {
                match self.score_at_least(nodes, e as usize, level) {
                    Some(x) => x,
                    None => return false,
                }
            };
            m = m.min(x);
            if x <= -1.0 || m < before.0 - 1e-12 {
                return false;
            }
            sum += x;
            out.push(x);
        }
        *ruled_out = None;
        improves((m, sum), before)
    }
}

/// The square of the eq. 17 length (times Eg) below which [`score`]'s length term is
/// surely below `t`, with the slack [`Level`] allows; `None` where no length is.
fn size_limit_sq(t: f64, eg: f64) -> Option<f64> {
    // size_term < t  <=>  L < 0.5 + (t - 1/3) 0.3 Eg (`Level::new`).
    let limit = 0.5 + (t - 1.0 / 3.0) * 0.3 - 1e-9;
    (limit > 0.0 && t <= 1.0).then(|| (limit * eg) * (limit * eg))
}

/// Whether an element's eq. 17 length is below the length whose square is `limit_sq`,
/// so its score surely below the level that limit came from, or it is not convex (its
/// score is -1): from its area and squared diagonals or sides alone, no square root.
/// The limit's slack is far above the rounding of these products.
/// The compass search asks it of [`Local::screen`], which works it out from the values it
/// shares with the screening; this is the plain form that is tested against.
#[cfg(test)]
fn size_surely_below(p: &[DVec2], limit_sq: f64) -> bool {
    let a = super::shape::area(p);
    if a <= 0.0 {
        return true;
    }
    // L = A / longest diagonal (quad), 2 A / longest side (triangle).
    let (num, den_sq) = if p.len() == 4 {
        (
            a,
            p[0].distance_squared(p[2]).max(p[1].distance_squared(p[3])),
        )
    } else {
        let longest_sq = (0..3)
            .map(|k| p[k].distance_squared(p[(k + 1) % 3]))
            .fold(0.0, f64::max);
        (2.0 * a, longest_sq)
    };
    num * num < limit_sq * den_sq
}

/// What `how` gives element `e`.
fn measure(nodes: &[DVec2], e: &Element, eg: f64, how: Measure) -> f64 {
    let (p, n) = corner_points(nodes, e);
    let p = &p[..n];
    match how {
        Measure::Score => score(p, eg),
        Measure::Angle => {
            if is_convex(p) {
                angle_score(p)
            } else {
                -1.0
            }
        }
    }
}

/// Better worst element, or the same worst element and a better star overall. Never "the
/// same worst and a worse rest", which lets a regular lattice drift.
fn improves(new: (f64, f64), old: (f64, f64)) -> bool {
    new.0 > old.0 + 1e-9 || (new.0 >= old.0 - 1e-12 && new.1 > old.1 + 1e-9)
}

/// The nodes marked for the next Gauss-Seidel sweep become the active ones, and the marks
/// are cleared: the active-set step the guarded sweeps (here, across zone borders and in
/// the orthogonality pass) share.
pub(crate) fn next_sweep(active: &mut Vec<bool>, next: &mut Vec<bool>) {
    std::mem::swap(active, next);
    next.iter_mut().for_each(|a| *a = false);
}

/// Whether every element of `star` is exactly convex ([`exactly_convex`]).
pub(crate) fn star_exactly_convex(nodes: &[DVec2], elements: &[Element], star: &[u32]) -> bool {
    star.iter()
        .all(|&ei| exactly_convex(nodes, corners(&elements[ei as usize])))
}

fn flags(n: usize, movable: &[u32]) -> Vec<bool> {
    let mut f = vec![false; n];
    for &v in movable {
        f[v as usize] = true;
    }
    f
}

fn range_list(r: std::ops::Range<usize>) -> Vec<u32> {
    r.map(|v| v as u32).collect()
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
    smooth_nodes(nodes, elements, &range_list(movable), eg, sweeps)
}

/// [`smooth`] on the listed nodes, visited in list order; every other node is fixed.
pub fn smooth_nodes(
    nodes: &mut [DVec2],
    elements: &[Element],
    movable: &[u32],
    eg: f64,
    sweeps: usize,
) -> SmoothStats {
    let stars = Stars::new(nodes, elements, eg);
    let mut stats = SmoothStats::default();
    let mut nbr_items: Vec<u32> = Vec::new();
    let mut nbr_span = vec![(0u32, u32::MAX); nodes.len()];
    // Only nodes with a neighbour that moved in the last sweep can gain anything: later
    // sweeps cost what changed, not the mesh size.
    let mut active = vec![true; nodes.len()];
    // Element scores, kept current as nodes move, so a node's "before" costs nothing.
    let mut cache: Vec<f64> = (0..elements.len())
        .map(|e| stars.measure(nodes, e, Measure::Score))
        .collect();
    let mut fresh: Vec<f64> = Vec::new();
    let mut next_active = vec![false; nodes.len()];
    for _ in 0..sweeps {
        let mut moved = 0;
        for &v in movable {
            let v = v as usize;
            if !active[v] {
                continue;
            }
            let star = stars.inc.of(v);
            if star.is_empty() {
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
            // The element that is worst now is judged first (most refused moves fail
            // there); found only for a star that is judged.
            let worst = (0..star.len())
                .min_by(|&a, &b| cache[star[a] as usize].total_cmp(&cache[star[b] as usize]))
                .unwrap_or(0);
            // The edge neighbours, found once per node: the elements do not change here.
            let (at, len) = nbr_span[v];
            let nbr: &[u32] = if len != u32::MAX {
                &nbr_items[at as usize..(at + len) as usize]
            } else {
                let first = nbr_items.len();
                for &ei in star {
                    let c = corners(&elements[ei as usize]);
                    let m = c.len();
                    let at = c.iter().position(|&k| k as usize == v).unwrap_or(0);
                    nbr_items.push(c[(at + 1) % m]);
                    nbr_items.push(c[(at + m - 1) % m]);
                }
                nbr_items[first..].sort_unstable();
                let mut kept = first;
                for i in first..nbr_items.len() {
                    if i == first || nbr_items[i] != nbr_items[kept - 1] {
                        nbr_items[kept] = nbr_items[i];
                        kept += 1;
                    }
                }
                nbr_items.truncate(kept);
                nbr_span[v] = (first as u32, (kept - first) as u32);
                &nbr_items[first..kept]
            };
            let target = nbr.iter().map(|&k| nodes[k as usize]).sum::<DVec2>() / nbr.len() as f64;
            let old = nodes[v];
            // A node already at its neighbours' mean (the regular lattice interior) has
            // nothing to gain; skipping it keeps later sweeps proportional to the changes.
            if target.distance_squared(old) <= (1e-4 * eg) * (1e-4 * eg) {
                continue;
            }
            let mut accepted = false;
            let level = Level::new(before.0 - 1e-12);
            // The half step is judged first on the element that ruled the full step out:
            // the two places are close, so it mostly rules the half step out too.
            let mut first = worst;
            for step in [1.0, 0.5] {
                nodes[v] = old + step * (target - old);
                // The floating-point scores first (an element that is not convex by a
                // clear margin scores -1): the exact test only for a move worth keeping.
                let mut ruled_out = None;
                if stars.improving(
                    nodes,
                    star,
                    first,
                    before,
                    &level,
                    &mut fresh,
                    &mut ruled_out,
                ) && star_exactly_convex(nodes, elements, star)
                {
                    accepted = true;
                    break;
                }
                first = ruled_out.unwrap_or(first);
            }
            if accepted {
                for (&e, &x) in star.iter().zip(&fresh) {
                    cache[e as usize] = x;
                }
                moved += 1;
                next_active[v] = true;
                for &k in nbr {
                    next_active[k as usize] = true;
                }
            } else {
                nodes[v] = old;
            }
        }
        next_sweep(&mut active, &mut next_active);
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
/// (worst element first, then the sum), and every star element strictly convex. Runs where
/// smoothing is stuck, so only few nodes.
pub fn optimize_failing(
    nodes: &mut [DVec2],
    elements: &[Element],
    movable: std::ops::Range<usize>,
    eg: f64,
    below: f64,
) -> usize {
    optimize_failing_nodes(nodes, elements, &range_list(movable), eg, below)
}

/// [`optimize_failing`] on the listed nodes; every other node is fixed.
pub fn optimize_failing_nodes(
    nodes: &mut [DVec2],
    elements: &[Element],
    movable: &[u32],
    eg: f64,
    below: f64,
) -> usize {
    compass_search(nodes, elements, movable, eg, below, true, Measure::Score)
}

/// Angle score below which an element is near degenerate: a corner within about 4
/// degrees of 0 or 180.
pub const DEGENERATE_SCORE: f64 = 0.05;

/// The same compass search on the free nodes of near-degenerate elements (angle score
/// below [`DEGENERATE_SCORE`]), judged by the star's worst angle alone. Such an element
/// usually also fails a size limit its frozen corners fix (an edge across a narrow part),
/// which dominates the score whatever the free node does, so nothing else ever opens its
/// flat corner.
pub fn open_degenerate(
    nodes: &mut [DVec2],
    elements: &[Element],
    movable: std::ops::Range<usize>,
    eg: f64,
) -> usize {
    open_degenerate_nodes(nodes, elements, &range_list(movable), eg)
}

/// [`open_degenerate`] on the listed nodes; every other node is fixed.
pub fn open_degenerate_nodes(
    nodes: &mut [DVec2],
    elements: &[Element],
    movable: &[u32],
    eg: f64,
) -> usize {
    compass_search(
        nodes,
        elements,
        movable,
        eg,
        DEGENERATE_SCORE,
        false,
        Measure::Angle,
    )
}

/// The movable corners of the elements valued below `below` (each once per element, in
/// element order), and the values measured on the way (NaN for the `surely_above`
/// elements, which by the angle are nearly all: their values, four inverse trigonometric
/// calls each, are made only where a search asks for them). By the score every element is
/// measured: screening at `below` first placed most of them without their exact score,
/// but the searches then needed most of those scores (rotor_face147 +0.6 % instructions).
fn targets_below(
    nodes: &[DVec2],
    elements: &[Element],
    eg: f64,
    below: f64,
    how: Measure,
    is_movable: &[bool],
    surely_above: impl Fn(&Element) -> bool,
) -> (Vec<u32>, Vec<f64>) {
    let mut targets: Vec<u32> = Vec::new();
    let mut value: Vec<f64> = vec![f64::NAN; elements.len()];
    for (ei, e) in elements.iter().enumerate() {
        if surely_above(e) {
            continue;
        }
        let x = measure(nodes, e, eg, how);
        value[ei] = x;
        if x < below {
            targets.extend(corners(e).iter().filter(|&&k| is_movable[k as usize]));
        }
    }
    (targets, value)
}

/// What an avoidable failure (an element with no short fixed side) costs the compass
/// search, against 1 for an element on a short fixed side. Measured over the example
/// faces: 2 trades 30 avoidable min_length failures for 70 more forced ones; 1 keeps the
/// total lowest.
const AVOIDABLE_COST: usize = 1;

/// Rounds of the compass search; a node is searched again only if its star changed since.
const COMPASS_ROUNDS: usize = 6;

/// The eight directions of a compass search, axes first.
pub(crate) const COMPASS: [DVec2; 8] = [
    DVec2::new(1.0, 0.0),
    DVec2::new(0.0, 1.0),
    DVec2::new(-1.0, 0.0),
    DVec2::new(0.0, -1.0),
    DVec2::new(FRAC_1_SQRT_2, FRAC_1_SQRT_2),
    DVec2::new(-FRAC_1_SQRT_2, FRAC_1_SQRT_2),
    DVec2::new(-FRAC_1_SQRT_2, -FRAC_1_SQRT_2),
    DVec2::new(FRAC_1_SQRT_2, -FRAC_1_SQRT_2),
];

/// The index in [`COMPASS`] of the direction opposite direction `k`.
pub(crate) fn opposite(k: usize) -> usize {
    if k < 4 {
        (k + 2) % 4
    } else {
        4 + (k - 2) % 4
    }
}

fn compass_search(
    nodes: &mut [DVec2],
    elements: &[Element],
    movable: &[u32],
    eg: f64,
    below: f64,
    count_failures_first: bool,
    how: Measure,
) -> usize {
    let is_movable = flags(nodes.len(), movable);
    // By the angle term, nearly every element is clearly above `below`, which its corners'
    // cosines show without the inverse trigonometric calls of its exact value: the corner
    // ranges where the term is at least `below`, half a degree narrower on each side.
    let screen = (how == Measure::Angle && below > 0.0 && below < 0.9).then(|| {
        (
            AngleLimits::new(90.0 * below + 0.5, 180.0 - 90.0 * below - 0.5),
            AngleLimits::new(60.0 * below + 0.5, 180.0 - 120.0 * below - 0.5),
        )
    });
    let surely_above = |e: &Element| {
        screen.as_ref().is_some_and(|(quad, tri)| {
            let (p, n) = corner_points(nodes, e);
            let p = &p[..n];
            is_convex(p) && if n == 4 { quad } else { tri }.corners_within(p)
        })
    };
    // Element values, kept current as nodes move. Those the screening above left out are
    // made when a searched star first asks for them (`late`, NaN until then; a NaN value
    // is made again, the same bits): a value is a function of the element's corners, and
    // a move sets the values of its whole star, so one made late is the one made at the
    // start and kept current. The searches ask only for the stars of the targets' nodes.
    let late = screen.is_some();
    let (mut targets, mut value) =
        targets_below(nodes, elements, eg, below, how, &is_movable, surely_above);
    // Most calls on a small face find no target: the element values, the incidence and
    // the short sides are worked out only for a search that runs.
    if targets.is_empty() {
        return 0;
    }
    let value_of = |value: &mut [f64], nodes: &[DVec2], e: u32| -> f64 {
        let x = &mut value[e as usize];
        if late && x.is_nan() {
            *x = measure(nodes, &elements[e as usize], eg, how);
        }
        *x
    };
    let stars = Stars::new(nodes, elements, eg);
    targets.sort_unstable();
    targets.dedup();
    let dirs = COMPASS;
    // What a failing element costs: an element on a short fixed side may fail rather
    // than one that need not (see AVOIDABLE_COST). While both cost the same, the short
    // sides are not looked for: they were about 4 % of the search's instructions over
    // the example faces, for costs that were all 1.
    let fail_cost: Vec<usize> = elements
        .iter()
        .map(|e| {
            if !count_failures_first {
                0
            } else if AVOIDABLE_COST == 1 || short_fixed_side(nodes, e, &is_movable, eg) {
                1
            } else {
                AVOIDABLE_COST
            }
        })
        .collect();
    let below_level = Level::new(below);
    let mut moved = 0;
    // A search is a pure function of the node's star: one whose star has not changed since
    // its last search would find nothing again. A move clock says which: a node's star last
    // changed at `changed_at` and was last searched at `searched_at`, so a node searched
    // after its neighbour moved, in the same round, is not searched again for that move.
    let mut clock = 1u32;
    let mut changed_at = vec![1u32; nodes.len()];
    let mut searched_at = vec![0u32; nodes.len()];
    // The star of the node being searched, worst element first: most candidates are ruled
    // out by the element that is worst now, so they are dropped at their first element.
    let mut star: Vec<u32> = Vec::new();
    let mut local: Vec<Local> = Vec::new();
    // Exact scores a candidate's screening found, one slot per star element (`bounded`).
    let mut known: Vec<Option<f64>> = Vec::new();
    // The star's exact scores at the last kept candidate's place, in star order.
    let mut kept_values: Vec<f64> = Vec::new();
    for round in 0..COMPASS_ROUNDS {
        for &v in &targets {
            let v = v as usize;
            if changed_at[v] <= searched_at[v] {
                continue;
            }
            let incident = stars.inc.of(v);
            // After the first round, only stars that still fail are worth the search.
            if round > 0
                && incident
                    .iter()
                    .all(|&e| value_of(&mut value, nodes, e) >= below)
            {
                continue;
            }
            if late {
                for &e in incident {
                    value_of(&mut value, nodes, e);
                }
            }
            let known_value = |e: u32| value[e as usize];
            // The tests check what makes the late values exact: a kept value is the one
            // measuring gives at the nodes as they are.
            #[cfg(test)]
            for &e in incident {
                assert_eq!(
                    known_value(e).to_bits(),
                    measure(nodes, &elements[e as usize], eg, how).to_bits(),
                    "element {e}: a stale value"
                );
            }
            star.clear();
            star.extend_from_slice(incident);
            star.sort_unstable_by(|&a, &b| {
                known_value(a).total_cmp(&known_value(b)).then(a.cmp(&b))
            });
            let mut best = (0usize, (f64::INFINITY, 0.0));
            for &e in &star {
                let x = known_value(e);
                if x < below {
                    best.0 += fail_cost[e as usize];
                }
                best.1 .0 = best.1 .0.min(x);
                best.1 .1 += x;
            }
            searched_at[v] = clock;
            if how == Measure::Score {
                local.clear();
                local.extend(star.iter().map(|&e| Local::new(nodes, elements, e, v)));
            }
            known.clear();
            known.resize(star.len(), None);
            let mut improved = false;
            let mut levels = [below_level, Level::new(best.1 .0 - 1e-12)];
            let mut step = 0.3 * eg;
            // The direction leading back to where the last move came from: that point's
            // star is the one the move just beat, so it cannot win the next poll.
            let mut back: Option<usize> = None;
            while step >= 0.02 * eg {
                let centre = nodes[v];
                let mut best_here: Option<(DVec2, usize)> = None;
                for (k, d) in dirs.iter().enumerate() {
                    if back == Some(k) {
                        continue;
                    }
                    let x = centre + step * *d;
                    nodes[v] = x;
                    let Some(c) = stars.bounded(
                        nodes, &star, &local, x, how, below, &fail_cost, best, &levels, &mut known,
                    ) else {
                        continue;
                    };
                    // The exact convexity test only for a candidate that would be kept.
                    if star_exactly_convex(nodes, elements, &star) {
                        if how == Measure::Score {
                            kept_values.clear();
                            kept_values.extend(known.iter().map(|x| x.expect("scored")));
                        }
                        best = c;
                        levels[1] = Level::new(best.1 .0 - 1e-12);
                        best_here = Some((nodes[v], k));
                    }
                }
                match best_here {
                    Some((p, k)) => {
                        nodes[v] = p;
                        improved = true;
                        back = Some(opposite(k));
                        // A star with no failing element left is done: polishing its worst
                        // element further only takes margin from the neighbouring stars.
                        // Measured over the example faces: 11 % fewer candidates, and 5
                        // fewer elements failing any criterion.
                        if count_failures_first && best.0 == 0 {
                            break;
                        }
                    }
                    None => {
                        nodes[v] = centre;
                        step *= 0.5;
                        back = None;
                    }
                }
            }
            if improved {
                moved += 1;
                clock += 1;
                for (i, &e) in star.iter().enumerate() {
                    // By the score, the node is where the last kept candidate put it, whose
                    // exact scores `kept_values` holds: the values measuring gives.
                    value[e as usize] = if how == Measure::Score {
                        kept_values[i]
                    } else {
                        stars.measure(nodes, e as usize, how)
                    };
                    for &k in corners(&elements[e as usize]) {
                        changed_at[k as usize] = clock;
                    }
                }
            }
        }
    }
    moved
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_length_surely_below_a_level_puts_the_score_below_it() {
        // Quads and triangles of every shape round the limit, at scales 1e-3..1e3 and far
        // from the origin: whenever the test says below, the score is below the level.
        let mut next = crate::test_random::uniform(0x2545_f491_4f6c_dd1d);
        let (mut below, mut total) = (0, 0);
        for i in 0..40_000 {
            let eg = 10f64.powi(i % 7 - 3);
            let origin = DVec2::new(next() - 0.5, next() - 0.5) * 1e3 * eg;
            let n = if i % 3 == 0 { 3 } else { 4 };
            let mut p = [DVec2::ZERO; 4];
            for (k, q) in p.iter_mut().enumerate().take(n) {
                let a = std::f64::consts::TAU * (k as f64 + 0.6 * (next() - 0.5)) / n as f64;
                let r = eg * (0.2 + 0.8 * next());
                *q = origin + r * DVec2::new(a.cos(), a.sin());
            }
            let t = 0.9 * next() - 0.2;
            let Some(limit) = size_limit_sq(t, eg) else {
                continue;
            };
            total += 1;
            if size_surely_below(&p[..n], limit) {
                below += 1;
                assert!(score(&p[..n], eg) < t, "element {i}: {:?} at {t}", &p[..n]);
            }
        }
        // Both answers occur, so the test tests something.
        assert!(
            below > total / 10 && below < total * 9 / 10,
            "{below} of {total}"
        );
    }

    #[test]
    fn a_local_star_element_screens_and_scores_as_the_plain_functions() {
        // Random quads and triangles, moving corners, places (some far enough to fold the
        // element), level pairs either way round and size limits: the same answer as the
        // size test followed by screen_score, and the same score, bit for bit; every
        // answer occurs.
        use crate::mesh::shape::screen_score;
        let mut next = crate::test_random::uniform(0x9e37_79b9_7f4a_7c15);
        let mut seen = [0usize; 5];
        for i in 0..40_000 {
            let eg = 0.5 + next();
            let n = if i % 3 == 0 { 3 } else { 4 };
            let mut pts = [DVec2::ZERO; 4];
            for (k, q) in pts.iter_mut().enumerate().take(n) {
                let a = std::f64::consts::TAU * (k as f64 + 0.5 * (next() - 0.5)) / n as f64;
                let r = eg * (0.3 + 0.7 * next());
                *q = DVec2::new(3.0, -2.0) + r * DVec2::new(a.cos(), a.sin());
            }
            let m = i % n;
            let moving = MovingElement::new(&pts, n, m);
            let (hi, lo) = (
                Level::new(-1.5 + 2.7 * next()),
                Level::new(-1.5 + 2.7 * next()),
            );
            let limit = if next() < 0.5 {
                size_limit_sq(0.9 * next() - 0.2, eg)
            } else {
                None
            };
            for _ in 0..3 {
                let reach = if next() < 0.2 { 2.0 } else { 0.4 };
                let x = pts[m] + reach * eg * DVec2::new(next() - 0.5, next() - 0.5);
                let (p, k) = moving.with(x);
                let mut q = pts;
                q[m] = x;
                assert_eq!((p, k), (q, n));
                let want = match limit {
                    Some(l) if size_surely_below(&q[..n], l) => Screened::Below,
                    _ => screen_score(&q[..n], eg, &hi, &lo),
                };
                let got = moving.screen(x, eg, &hi, &lo, limit);
                assert_eq!(
                    moving.score(x, eg).to_bits(),
                    score(&q[..n], eg).to_bits(),
                    "{q:?} corner {m}"
                );
                let bits = |s: Screened| match s {
                    Screened::Exact(v) => Err(v.to_bits()),
                    other => Ok(other),
                };
                assert_eq!(
                    bits(want),
                    bits(got),
                    "{q:?} corner {m}, {} {}",
                    hi.t(),
                    lo.t()
                );
                seen[match want {
                    Screened::Below => 0,
                    Screened::AtLeast { below_low: false } => 1,
                    Screened::AtLeast { below_low: true } => 2,
                    Screened::Exact(v) if v == -1.0 => 3,
                    Screened::Exact(_) => 4,
                }] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c > 500), "{seen:?}");
    }

    #[test]
    fn improving_answers_the_same_whichever_element_is_judged_first() {
        // Jittered grids, a node moved about its place and the star's own standing (or one
        // near it) to beat: the answer and the scores left are the same for every first
        // element, and the element named as ruling the move out does rule it out alone.
        use crate::mesh::test_loops::unit_grid;
        let mut next = crate::test_random::uniform(0x2f6b_8e1d_93c4_5a07);
        let (mut yes, mut no) = (0, 0);
        for round in 0..200 {
            let (mut nodes, el, frozen, _) = unit_grid(5);
            let jitter = [0.1, 0.4, 0.8][round % 3];
            for p in nodes.iter_mut().skip(frozen) {
                *p += jitter * DVec2::new(next() - 0.5, next() - 0.5);
            }
            let stars = Stars::new(&nodes, &el, 1.0);
            for v in frozen..nodes.len() {
                let star = stars.inc.of(v).to_vec();
                let before = star
                    .iter()
                    .map(|&e| score(&corner_points(&nodes, &el[e as usize]).0, 1.0))
                    .fold((f64::INFINITY, 0.0), |(m, t), x| (m.min(x), t + x));
                let before = (before.0 - 0.05 * next(), before.1 - 0.1 * next());
                let level = Level::new(before.0 - 1e-12);
                let old = nodes[v];
                nodes[v] = old + 0.3 * DVec2::new(next() - 0.5, next() - 0.5);
                let (mut out0, mut ruled0) = (Vec::new(), None);
                let want =
                    stars.improving(&nodes, &star, 0, before, &level, &mut out0, &mut ruled0);
                for first in 0..star.len() {
                    let (mut out, mut ruled) = (Vec::new(), None);
                    let got =
                        stars.improving(&nodes, &star, first, before, &level, &mut out, &mut ruled);
                    assert_eq!(got, want, "node {v}, first {first}");
                    if got {
                        let bits = |o: &[f64]| o.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                        assert_eq!(bits(&out), bits(&out0));
                    }
                    if let Some(i) = ruled {
                        let s = stars.score_at_least(&nodes, star[i] as usize, &level);
                        assert!(s.is_none_or(|x| x <= -1.0 || x < before.0 - 1e-12));
                    }
                }
                if want {
                    yes += 1;
                } else {
                    no += 1;
                }
                nodes[v] = old;
            }
        }
        assert!(yes > 200 && no > 200, "{yes} improving, {no} not");
    }

    #[test]
    fn targets_below_are_those_of_the_elements_measured_below() {
        // Jittered grids from near-ideal to folded, by the score and by the angle at
        // several levels: the targets are those measuring every element gives, each value
        // found on the way is the measured one bit for bit, and only elements surely above
        // are left without one.
        use crate::mesh::test_loops::unit_grid;
        let mut next = crate::test_random::uniform(0x6a09_e667_f3bc_c908);
        let (mut found, mut screened) = (0, 0);
        for round in 0..300 {
            let (mut nodes, el, frozen, _) = unit_grid(5);
            let jitter = [0.02, 0.2, 0.5, 0.9][round % 4];
            for p in nodes.iter_mut().skip(frozen) {
                *p += jitter * DVec2::new(next() - 0.5, next() - 0.5);
            }
            let movable: Vec<bool> = (0..nodes.len()).map(|v| v >= frozen).collect();
            let eg = [1.0, 0.8, 1.3][round % 3];
            let below = [1.0 / 3.0, 0.5, 0.9, 0.05][round % 4];
            let how = [Measure::Score, Measure::Angle][round % 2];
            // Every third element said to be surely above (as the angle's screen says of
            // nearly all), the rest measured.
            let above = |e: &Element| {
                how == Measure::Angle && e[0] % 3 == 0 && measure(&nodes, e, eg, how) >= below
            };
            let (targets, value) = targets_below(&nodes, &el, eg, below, how, &movable, above);
            let mut want: Vec<u32> = Vec::new();
            for (ei, e) in el.iter().enumerate() {
                let x = measure(&nodes, e, eg, how);
                if x < below {
                    want.extend(corners(e).iter().filter(|&&k| movable[k as usize]));
                }
                if above(e) {
                    assert!(value[ei].is_nan(), "element {ei} measured");
                    screened += 1;
                } else {
                    assert_eq!(value[ei].to_bits(), x.to_bits(), "element {ei}");
                }
            }
            assert_eq!(targets, want, "round {round}");
            found += targets.len();
        }
        assert!(
            found > 1000 && screened > 200,
            "{found} targets, {screened} left"
        );
    }

    #[test]
    fn the_searches_read_only_current_values() {
        // Jittered grids with folded and near-flat elements, searched by the angle and by
        // the score: every value a search reads (made late or kept since) is checked
        // against the element measured where its nodes are (the cfg(test) checks in
        // compass_search); and the search moves nodes, so kept values are read too.
        use crate::mesh::test_loops::unit_grid;
        let mut next = crate::test_random::uniform(0x3c6e_f372_fe94_f82b);
        let mut moved = 0;
        for round in 0..120 {
            let (mut nodes, el, frozen, _) = unit_grid(6);
            let jitter = [0.3, 0.6, 0.9][round % 3];
            for p in nodes.iter_mut().skip(frozen) {
                *p += jitter * DVec2::new(next() - 0.5, next() - 0.5);
            }
            let free = frozen..nodes.len();
            moved += open_degenerate(&mut nodes, &el, free.clone(), 1.0);
            moved += optimize_failing(&mut nodes, &el, free, 1.0, 1.0 / 3.0);
        }
        assert!(moved > 100, "only {moved} nodes moved");
    }

    #[test]
    fn a_local_star_element_has_the_corners_of_its_element() {
        let mut nodes = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
        ];
        let elements = [[0, 1, 2, 3], [2, 3, 0, super::super::NO_NODE]];
        for ei in 0..2u32 {
            let l = Local::new(&nodes, &elements, ei, 2);
            let x = DVec2::new(1.3, 0.8);
            let moved = l.with(x);
            let old = nodes[2];
            nodes[2] = x;
            assert_eq!(moved, corner_points(&nodes, &elements[ei as usize]));
            nodes[2] = old;
        }
    }

    #[test]
    fn opposite_directions_cancel() {
        for (k, d) in COMPASS.iter().enumerate() {
            assert_eq!(COMPASS[opposite(k)], -*d, "direction {k}");
        }
    }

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
