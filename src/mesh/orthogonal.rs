//! Orthogonality pass after smoothing: free nodes moved toward right-angled quads (and
//! equilateral triangles), which is what eq. 18's M_ang counts (every corner within 10
//! degrees of ideal) and what the Laplacian and the score-driven searches of
//! [`super::smooth`] leave undone: their score saturates long before the corners are
//! square, and the compass searches only visit failing elements.
//!
//! Each free node whose star has an element more than [`TOUCH_DEG`] off ideal tries the
//! position that would make every quad of its star a parallelogram on its two neighbours
//! (the mean of `a + b - c` over the star's quads, `a`, `b` the node's neighbours in the
//! quad and `c` the opposite corner; for a triangle, the apex of the equilateral triangle on
//! its far side), full, half and quarter step, then a compass search (steps 0.05 and 0.025
//! Eg); a few Gauss-Seidel sweeps, each after the first only around nodes that moved.
//! Deviations are measured through corner cosines and sines, with no inverse trigonometric
//! call: the pass tries some forty positions per node, so this is its cost, and what does not
//! depend on the searched node (a quad's far sides and opposite corner) is measured once per
//! search, not once per position (`Moving`). A move is kept only when the star's corners
//! come nearer ideal (fewer elements off by more than 10 degrees, or as many and a smaller
//! sum of squared corner deviations, and the worst element no further off unless all are
//! within 10 degrees) and the star gets no worse in any Table I criterion: no element starts
//! failing one, no failing element gets worse in it, none loses M_s (mean edge above 0.9
//! Eg), and every element stays strictly convex by the exact predicate. Loop nodes (and whatever the caller does not list) never move.
//!
//! The Table I measures are the mesher's own (u, v) copies with the default thresholds,
//! like [`super::shape`]'s: the mesh module sits below the quality module.

use super::limits;
use super::shape::min_length;
use super::smooth::{next_sweep, opposite, star_exactly_convex, Incidence, COMPASS};
use super::{corner_points, corners, Element};
use glam::DVec2;

/// Stars whose every element is within this many degrees of ideal (M_ang's own tolerance)
/// are left alone. The pass's cost is the stars it visits: over the example faces 5 degrees
/// took about 25 % more of the mesher's time than 10 for 0.005 of mean condition number.
const TOUCH_DEG: f64 = 10.0;

/// M_ang's tolerance (eq. 18): an element counts when every corner is within it of ideal.
const NEAR_IDEAL_DEG: f64 = 10.0;

/// Gauss-Seidel sweeps; later sweeps visit only nodes next to a node that moved. Four
/// gained 0.004 of mean condition number over two for 8 % more of the mesher's time,
/// which the 1.5-million-element batch (10 s on 2 threads) cannot spare.
const SWEEPS: usize = 2;

/// Compass steps, in Eg: from the first down to the last, halving when no direction helps.
/// One level: a second (0.025 Eg) gained 0.004 of mean condition number for 20 % of the
/// pass's time. A diagonal Newton step on the squared deviations instead of the compass was
/// measured too: less gain (0.558 against 0.569) for as much time.
const COMPASS_FIRST: f64 = 0.05;
const COMPASS_LAST: f64 = 0.04;

/// Compass rounds per node at most (each kept step improves the star, so this only bounds
/// the time a slowly converging star may take).
const MAX_ROUNDS: usize = 24;

/// Guarded criteria per element, each as a badness that is > 0 when the element fails it
/// (in the order of [`badness`]).
pub(super) const CRITERIA: usize = 9;

/// What the pass did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct OrthoStats {
    pub sweeps: usize,
    pub moves: usize,
}

/// One element's corners against ideal, from each corner's cosine c and sine s (no inverse
/// trigonometric call): the worst corner's 1 - cos(deviation), and the sum over corners of
/// 2 (1 - cos(deviation)), which is the squared deviation in radians to fourth order. The
/// cosine of a corner's deviation is s for a quad (ideal 90 degrees) and c/2 + s sqrt(3)/2
/// for a triangle (ideal 60). `None` if the element is not convex by a clear margin (the
/// test of [`super::shape::is_convex`]).
pub(super) fn deviation(p: &[DVec2]) -> Option<(f64, f64)> {
    deviation_within(p, f64::INFINITY)
}

/// [`deviation`] where its worst-corner measure is at most `limit`, else None: a corner
/// further off than `limit` puts the worst one further off too (the minimum cosine is at
/// most that corner's, and rounding keeps the order), so the search's candidates are
/// refused at that corner, before the others are measured. The corner count is a constant
/// inside, so the corner indices need no integer division.
fn deviation_within(p: &[DVec2], limit: f64) -> Option<(f64, f64)> {
    if let Ok(q) = <&[DVec2; 4]>::try_from(p) {
        deviation_n(q, limit)
    } else if let Ok(t) = <&[DVec2; 3]>::try_from(p) {
        deviation_n(t, limit)
    } else {
        None
    }
}

fn deviation_n<const N: usize>(p: &[DVec2; N], limit: f64) -> Option<(f64, f64)> {
    // Each side measured once for the two corners it bounds (the same operations, so the
    // same bits, as measuring it at each).
    let side: [Side; N] = std::array::from_fn(|k| Side::new(p[(k + 1) % N] - p[k]));
    let mut sum = 0.0;
    let mut worst_cos = f64::INFINITY;
    for k in 0..N {
        let cos_dev = corner_cos::<N>(&side[(k + N - 1) % N], &side[k])?;
        if 1.0 - cos_dev > limit {
            return None;
        }
        // `f64::min` without its NaN case: a NaN leaves the minimum as it is, as there.
        if cos_dev < worst_cos {
            worst_cos = cos_dev;
        }
        sum += 2.0 * (1.0 - cos_dev);
    }
    Some((1.0 - worst_cos, sum))
}

/// Whether [`deviation`] is `None`, from its convexity margins alone (its limit is
/// infinite there, so only they refuse): no square root or division.
fn not_convex_by_margin(p: &[DVec2]) -> bool {
    fn n<const N: usize>(p: &[DVec2; N]) -> bool {
        let side: [(DVec2, f64); N] = std::array::from_fn(|k| {
            let e = p[(k + 1) % N] - p[k];
            (e, 1e-12 * e.dot(e))
        });
        (0..N).any(|k| {
            let (a, a_margin) = side[(k + N - 1) % N];
            let (b, b_margin) = side[k];
            let cross = a.perp_dot(b);
            cross <= a_margin || cross <= b_margin
        })
    }
    if let Ok(q) = <&[DVec2; 4]>::try_from(p) {
        n(q)
    } else if let Ok(t) = <&[DVec2; 3]>::try_from(p) {
        n(t)
    } else {
        true
    }
}

/// One star element as the search sees it while only its corner `at` moves: the corner
/// points, and what does not depend on that corner, measured once per searched node (the
/// same operations on the same points as [`deviation_n`]'s, so the same bits). A quad's
/// corner opposite `at` and its two far sides stay; a triangle's far side does.
#[derive(Clone, Copy)]
struct Moving {
    p: [DVec2; 4],
    n: usize,
    at: usize,
    /// The far sides `e[at + 1]`, `e[at + 2]` (quads; a triangle has only the first).
    far: [Side; 2],
    /// A quad's opposite corner: its cosine of deviation, `None` when it is not convex
    /// by a clear margin (then every position is refused, as [`deviation_n`] refuses it).
    opposite: Option<f64>,
    /// At most the element's sum of squared corner deviations wherever `at` is: a quad's
    /// opposite corner's term, less an allowance for the other terms (each 2 (1 - c)
    /// with c within a few ulps of at most 1, so not below -1e-14) and their rounded sum.
    sq_floor: f64,
}

impl Moving {
    fn new(nodes: &[DVec2], elements: &[Element], ei: u32, v: usize) -> Moving {
        let (p, n) = corner_points(nodes, &elements[ei as usize]);
        let at = corners(&elements[ei as usize])
            .iter()
            .position(|&k| k as usize == v)
            .expect("star element without its node");
        let side = |k: usize| p[(k + 1) % n] - p[k % n];
        let far = [Side::new(side(at + 1)), Side::new(side(at + 2))];
        let mut m = Moving {
            p,
            n,
            at,
            far,
            opposite: None,
            sq_floor: -1e-12,
        };
        if n == 4 {
            m.opposite = corner_cos::<4>(&far[0], &far[1]);
            if let Some(c) = m.opposite {
                m.sq_floor = 2.0 * (1.0 - c) - 1e-12;
            }
        }
        m
    }

    /// The corner points with the searched node at `x`.
    fn with(&self, x: DVec2) -> ([DVec2; 4], usize) {
        let mut p = self.p;
        p[self.at] = x;
        (p, self.n)
    }

    /// [`deviation_within`] of the element with the searched node at `x`, bit for bit
    /// (tested): the corners at and next to `x` measured first (a candidate is refused
    /// there most often), the stored far ones after, the sum in corner order.
    #[inline(always)]
    fn deviation_within(&self, x: DVec2, limit: f64) -> Option<(f64, f64)> {
        if self.n == 4 {
            self.deviation_n::<4>(x, limit)
        } else {
            self.deviation_n::<3>(x, limit)
        }
    }

    #[inline(always)]
    fn deviation_n<const N: usize>(&self, x: DVec2, limit: f64) -> Option<(f64, f64)> {
        let a = self.at % N;
        // e[a - 1] (into x) and e[a] (out of x).
        let e_in = Side::new(x - self.p[(a + N - 1) % N]);
        let e_out = Side::new(self.p[(a + 1) % N] - x);
        // As `1.0 - cos_dev > limit` refuses (a NaN passes, as there).
        let ok = |c: Option<f64>| c.filter(|&c| !(1.0 - c > limit));
        let mut cd = [0.0; N];
        cd[a] = ok(corner_cos::<N>(&e_in, &e_out))?;
        let f = &self.far[0];
        cd[(a + 1) % N] = ok(corner_cos::<N>(&e_out, f))?;
        // The corner before x follows the last far side: e[a + 2] for a quad, e[a + 1]
        // for a triangle.
        let g = if N == 4 { &self.far[1] } else { f };
        cd[(a + N - 1) % N] = ok(corner_cos::<N>(g, &e_in))?;
        if N == 4 {
            cd[(a + 2) % N] = ok(self.opposite)?;
        }
        let mut sum = 0.0;
        let mut worst_cos = f64::INFINITY;
        for c in cd {
            // `f64::min` without its NaN case: a NaN `c` leaves the minimum as it is,
            // as there (and it never becomes NaN).
            if c < worst_cos {
                worst_cos = c;
            }
            sum += 2.0 * (1.0 - c);
        }
        Some((1.0 - worst_cos, sum))
    }
}

/// One side of an element: the vector, its squared length (`length_squared`), its length
/// (`length`: the square root of the same dot product) and 1e-12 times the squared length,
/// [`deviation_n`]'s convexity margin.
#[derive(Clone, Copy)]
struct Side {
    e: DVec2,
    len: f64,
    margin: f64,
}

impl Side {
    #[inline(always)]
    fn new(e: DVec2) -> Side {
        let l2 = e.dot(e);
        Side {
            e,
            len: l2.sqrt(),
            margin: 1e-12 * l2,
        }
    }
}

/// The cosine of a corner's deviation from ideal, between sides `a` (into the corner) and
/// `b` (out of it), as [`deviation_n`] computes it; `None` if not convex by a clear margin.
/// Its test `cross <= 1e-12 * max(|a|^2, |b|^2)` is taken as either side's margin at least
/// `cross`: rounding is monotone, so 1e-12 times the larger is the larger of the products,
/// and `f64::max` ignores a NaN as the `||` does.
#[inline(always)]
fn corner_cos<const N: usize>(a: &Side, b: &Side) -> Option<f64> {
    let cross = a.e.perp_dot(b.e);
    if cross <= a.margin || cross <= b.margin {
        return None;
    }
    let ll = a.len * b.len;
    let s = cross / ll;
    Some(if N == 4 {
        s
    } else {
        0.5 * (-a.e.dot(b.e) / ll) + 0.5 * 3f64.sqrt() * s
    })
}

/// [`deviation`]'s worst-corner measure at a deviation of `deg` degrees.
pub(super) fn worst_at(deg: f64) -> f64 {
    1.0 - deg.to_radians().cos()
}

/// The Table I criteria (defaults) and M_s of one convex element in (u, v), as badness
/// values that are > 0 where the element fails: min_length, max_edge, scaled Jacobian
/// (quads), aspect ratio, skew, taper (quads), min angle, max angle, mean edge (M_s).
/// Angles enter through their cosines (monotone, so "fails" and "no worse" read the same),
/// which keeps inverse trigonometric calls out of the search.
pub(super) fn badness(p: &[DVec2], eg: f64) -> [f64; CRITERIA] {
    // The corner count a constant inside, as in [`deviation_within`].
    if let Ok(q) = <&[DVec2; 4]>::try_from(p) {
        badness_n(q, eg)
    } else if let Ok(t) = <&[DVec2; 3]>::try_from(p) {
        badness_n(t, eg)
    } else {
        [f64::INFINITY; CRITERIA]
    }
}

/// An element's side vectors (corner k to k + 1) and their lengths.
fn sides<const N: usize>(p: &[DVec2; N]) -> ([DVec2; N], [f64; N]) {
    let mut e = [DVec2::ZERO; N];
    let mut len = [0.0; N];
    for k in 0..N {
        e[k] = p[(k + 1) % N] - p[k];
        len[k] = e[k].length();
    }
    (e, len)
}

/// What the corner criteria read: the extremes of the corner cosines, the least corner
/// sine, and the least and the sum of the corners' cross products.
struct Corners {
    cmin: f64,
    cmax: f64,
    smin: f64,
    corner_min: f64,
    corner_sum: f64,
}

fn corners_of<const N: usize>(e: &[DVec2; N], len: &[f64; N]) -> Corners {
    let (mut cmin, mut cmax, mut smin) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY);
    let mut corner_min = f64::INFINITY;
    let mut corner_sum = 0.0;
    for k in 0..N {
        let prev = (k + N - 1) % N;
        let ll = len[prev] * len[k];
        let c = -e[prev].dot(e[k]) / ll;
        let cross = e[prev].perp_dot(e[k]);
        cmin = cmin.min(c);
        cmax = cmax.max(c);
        smin = smin.min(cross / ll);
        corner_min = corner_min.min(cross);
        corner_sum += cross;
    }
    Corners {
        cmin,
        cmax,
        smin,
        corner_min,
        corner_sum,
    }
}

/// The cosine skew reads (Table I): for a quad between the lines joining opposite side
/// midpoints, for a triangle the largest between a median and the line of the other two
/// midpoints.
fn skew_cos(p: &[DVec2]) -> f64 {
    let line = |a: DVec2, b: DVec2| (a.dot(b).abs() / (a.length() * b.length())).clamp(0.0, 1.0);
    if p.len() == 4 {
        let x1 = (p[1] + p[2]) - (p[0] + p[3]);
        let x2 = (p[2] + p[3]) - (p[0] + p[1]);
        line(x1, x2)
    } else {
        let m01 = 0.5 * (p[0] + p[1]);
        let m12 = 0.5 * (p[1] + p[2]);
        let m20 = 0.5 * (p[2] + p[0]);
        line(m12 - p[0], m20 - m01)
            .max(line(m20 - p[1], m12 - m01))
            .max(line(m01 - p[2], m20 - m12))
    }
}

fn badness_n<const N: usize>(p: &[DVec2; N], eg: f64) -> [f64; CRITERIA] {
    let (e, len) = sides(p);
    let [min_len, max_edge, aspect] = side_criteria(p, &len, eg);
    let [sj, taper, lo, hi] = corner_criteria(N == 4, &corners_of(&e, &len));
    [
        min_len,
        max_edge,
        sj,
        aspect,
        skew_criterion(p),
        taper,
        lo,
        hi,
        size_miss(&len, eg),
    ]
}

/// The side criteria of the element with corners `p` and side lengths `len`: min_length,
/// max_edge and aspect ratio (slots 0, 1 and 3 of [`badness`]).
fn side_criteria(p: &[DVec2], len: &[f64], eg: f64) -> [f64; 3] {
    let lmin = len.iter().cloned().fold(f64::INFINITY, f64::min);
    let lmax = len.iter().cloned().fold(0.0, f64::max);
    [
        limits::MIN_LENGTH_FACTOR - min_length(p) / eg,
        lmax / eg - limits::MAX_EDGE_FACTOR,
        lmax / lmin - limits::MAX_ASPECT_RATIO,
    ]
}

/// The corner criteria: scaled Jacobian, taper, least and largest angle (slots 2, 5, 6
/// and 7 of [`badness`]). A triangle's scaled Jacobian is reported only and taper does
/// not apply to it: those two never fail.
fn corner_criteria(quad: bool, c: &Corners) -> [f64; 4] {
    if quad {
        let taper = 1.0 - c.corner_min / (0.25 * c.corner_sum);
        [
            limits::MIN_SCALED_JACOBIAN - c.smin,
            taper - limits::MAX_TAPER,
            c.cmax - limits::QUAD_ANGLES_DEG.0.to_radians().cos(),
            limits::QUAD_ANGLES_DEG.1.to_radians().cos() - c.cmin,
        ]
    } else {
        [
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
            c.cmax - limits::TRIA_ANGLES_DEG.0.to_radians().cos(),
            limits::TRIA_ANGLES_DEG.1.to_radians().cos() - c.cmin,
        ]
    }
}

/// The skew criterion (slot 4): skew above 40 degrees is a line cosine above cos 50.
fn skew_criterion(p: &[DVec2]) -> f64 {
    skew_cos(p) - (90.0 - limits::MAX_SKEW_DEG).to_radians().cos()
}

/// Slot 8: M_s counts a mean edge above 0.9 Eg, at or below it is a miss.
fn size_miss(len: &[f64], eg: f64) -> f64 {
    let mean = len.iter().sum::<f64>() / len.len() as f64;
    0.9 - mean / eg + f64::EPSILON
}

/// [`badness`] where it is [`no_worse`] than `was`, else None: each criterion the same
/// operations on the same values as there, so the same bits, and compared as soon as it
/// is known (the sides' criteria first), so a refused element is refused before the rest
/// is measured. The orthogonality search asks it of every star element of a candidate
/// its angles would keep, and a refused candidate is mostly refused at one criterion.
/// Not inlined: inlined into the search's candidate test, it made that test dearer than
/// the criteria it saved on the faces with few refusals (caxif_as1_plate_face1 +0.08 %).
#[inline(never)]
fn badness_if_no_worse(p: &[DVec2], eg: f64, was: &[f64; CRITERIA]) -> Option<[f64; CRITERIA]> {
    if let Ok(q) = <&[DVec2; 4]>::try_from(p) {
        badness_if_no_worse_n(q, eg, was)
    } else if let Ok(t) = <&[DVec2; 3]>::try_from(p) {
        badness_if_no_worse_n(t, eg, was)
    } else {
        let b = badness(p, eg);
        no_worse(&b, was).then_some(b)
    }
}

fn badness_if_no_worse_n<const N: usize>(
    p: &[DVec2; N],
    eg: f64,
    was: &[f64; CRITERIA],
) -> Option<[f64; CRITERIA]> {
    // `no_worse` for one criterion.
    let ok = |i: usize, n: f64| n <= 0.0 || n <= was[i] + 1e-12;
    let mut b = [0.0; CRITERIA];
    let (e, len) = sides(p);
    [b[0], b[1], b[3]] = side_criteria(p, &len, eg);
    b[8] = size_miss(&len, eg);
    if !(ok(0, b[0]) && ok(1, b[1]) && ok(3, b[3]) && ok(8, b[8])) {
        return None;
    }
    [b[2], b[5], b[6], b[7]] = corner_criteria(N == 4, &corners_of(&e, &len));
    if !(ok(2, b[2]) && ok(5, b[5]) && ok(6, b[6]) && ok(7, b[7])) {
        return None;
    }
    b[4] = skew_criterion(p);
    ok(4, b[4]).then_some(b)
}

/// Whether the element with corners `p` fails a Table I criterion (defaults, in (u, v)) or
/// is not convex by a clear margin.
pub(crate) fn fails_any(p: &[DVec2], eg: f64) -> bool {
    if not_convex_by_margin(p) {
        return true;
    }
    if let Ok(q) = <&[DVec2; 4]>::try_from(p) {
        fails_any_n(q, eg)
    } else if let Ok(t) = <&[DVec2; 3]>::try_from(p) {
        fails_any_n(t, eg)
    } else {
        true
    }
}

/// Whether one of [`badness_n`]'s Table I criteria (all but M_s) is above 0: each
/// criterion is the same operations on the same values as there, so the same bits, and is
/// tested as soon as what it needs is known. The lift asks this of every star element it
/// ranks, and those elements fail min_length or max_edge more often than not (the sides
/// come first, the corners and the skew's diagonals only for an element they pass).
fn fails_any_n<const N: usize>(p: &[DVec2; N], eg: f64) -> bool {
    let (e, len) = sides(p);
    if side_criteria(p, &len, eg).iter().any(|&c| c > 0.0) {
        return true;
    }
    if corner_criteria(N == 4, &corners_of(&e, &len))
        .iter()
        .any(|&c| c > 0.0)
    {
        return true;
    }
    skew_criterion(p) > 0.0
}

/// Whether `new` is no worse than `old` in any criterion: a value that fails (> 0) must
/// not exceed what it was.
pub(super) fn no_worse(new: &[f64; CRITERIA], old: &[f64; CRITERIA]) -> bool {
    new.iter()
        .zip(old)
        .all(|(&n, &o)| n <= 0.0 || n <= o + 1e-12)
}

/// What is cached per element: its deviation (None: not convex by a clear margin) and,
/// once a search needs them, its criteria. Both are pure functions of the corners, and a
/// move replaces the states of its whole star, so a state made when first asked for is
/// the one made at the start and kept current: the pass makes them only for the stars it
/// visits, and the criteria only for the stars it searches (after the shear relaxation it
/// visits a few, and most stars are within [`TOUCH_DEG`]).
#[derive(Clone, Copy)]
struct State {
    dev: Option<(f64, f64)>,
    bad: Option<[f64; CRITERIA]>,
}

/// A star's standing: elements off by more than 10 degrees, the worst deviation, the sum
/// of squared deviations.
#[derive(Clone, Copy, Debug)]
struct Standing {
    misses: usize,
    worst: f64,
    sq: f64,
}

fn standing(states: impl Iterator<Item = (f64, f64)>) -> Standing {
    let near = worst_at(NEAR_IDEAL_DEG);
    let mut s = Standing {
        misses: 0,
        worst: 0.0,
        sq: 0.0,
    };
    for (w, q) in states {
        s.misses += (w > near) as usize;
        s.worst = s.worst.max(w);
        s.sq += q;
    }
    s
}

/// Whether `new` is nearer ideal than `old` (module doc).
fn better(new: &Standing, old: &Standing) -> bool {
    if new.misses > old.misses || new.worst > old.worst.max(worst_at(NEAR_IDEAL_DEG)) + 1e-12 {
        return false;
    }
    new.misses < old.misses || new.sq < old.sq - 1e-6 * (1.0 + old.sq)
}

/// Where node `v` would make each element of its star a parallelogram (quads) or
/// equilateral (triangles), averaged.
fn square_target(nodes: &[DVec2], elements: &[Element], star: &[u32], v: usize) -> DVec2 {
    let mut sum = DVec2::ZERO;
    for &ei in star {
        let c = corners(&elements[ei as usize]);
        let m = c.len();
        let at = c.iter().position(|&k| k as usize == v).unwrap_or(0);
        let next = nodes[c[(at + 1) % m] as usize];
        let prev = nodes[c[(at + m - 1) % m] as usize];
        sum += if m == 4 {
            next + prev - nodes[c[(at + 2) % m] as usize]
        } else {
            // Counter-clockwise v, next, prev: v lies to the right of next -> prev.
            let mid = 0.5 * (next + prev);
            mid - (prev - next).perp() * (3f64.sqrt() / 2.0)
        };
    }
    sum / star.len() as f64
}

/// Moves nodes `movable` (all others stay) toward right angles (module doc). Returns how
/// many moves were kept and how many sweeps ran.
pub fn orthogonalize(
    nodes: &mut [DVec2],
    elements: &[Element],
    movable: std::ops::Range<usize>,
    eg: f64,
) -> OrthoStats {
    let active = vec![true; nodes.len()];
    orthogonalize_from(nodes, elements, movable, eg, active)
}

/// [`orthogonalize`] whose first sweep visits only the nodes flagged in `active` (later
/// sweeps, as always, only nodes next to a move).
pub(super) fn orthogonalize_from(
    nodes: &mut [DVec2],
    elements: &[Element],
    movable: std::ops::Range<usize>,
    eg: f64,
    active: Vec<bool>,
) -> OrthoStats {
    orthogonalize_measured(nodes, elements, movable, eg, active).0
}

/// What [`orthogonalize_measured`] measured of the elements of the stars it visited, at
/// the positions it left: per element, its [`deviation`] and, where a search needed them,
/// its [`badness`] criteria, the same values measuring them there gives (a state is made
/// from the corners and replaced with its star's at every move).
pub(super) struct Measured {
    cache: Vec<Option<State>>,
}

impl Measured {
    /// Element `ei`'s deviation (`Some(None)`: not convex by a clear margin), if measured.
    pub(super) fn deviation(&self, ei: usize) -> Option<Option<(f64, f64)>> {
        self.cache[ei].map(|s| s.dev)
    }

    /// Element `ei`'s criteria, if measured.
    pub(super) fn badness(&self, ei: usize) -> Option<[f64; CRITERIA]> {
        self.cache[ei].and_then(|s| s.bad)
    }
}

/// [`orthogonalize_from`], and what it measured.
pub(super) fn orthogonalize_measured(
    nodes: &mut [DVec2],
    elements: &[Element],
    movable: std::ops::Range<usize>,
    eg: f64,
    mut active: Vec<bool>,
) -> (OrthoStats, Measured) {
    let inc = Incidence::new(nodes.len(), elements);
    let near = worst_at(NEAR_IDEAL_DEG);
    let touch = worst_at(TOUCH_DEG);
    let mut cache: Vec<Option<State>> = vec![None; elements.len()];
    // The cached state of an element that has one.
    let got = |cache: &[Option<State>], e: u32| cache[e as usize].expect("state made");
    let mut stats = OrthoStats::default();
    let mut next_active = vec![false; nodes.len()];
    let mut fresh: Vec<State> = Vec::new();
    let mut best_fresh: Vec<State> = Vec::new();
    let mut devs_new: Vec<(f64, f64)> = Vec::new();
    let mut local: Vec<Moving> = Vec::new();
    let mut order: Vec<usize> = Vec::new();
    let mut rest: Vec<f64> = Vec::new();
    // Whether a node's search can be skipped: its outcome is a function of the positions
    // of its star's corners alone (the cached states are functions of them too), so a node
    // searched and left where it was stays so until a corner of its star moves. `clock`
    // counts the moves, `changed[e]` is the count at the last move of a corner of element
    // e, and `left[v]` the count when v's search last left it in place.
    let mut clock: u64 = 0;
    let mut changed: Vec<u64> = vec![0; elements.len()];
    let mut left: Vec<Option<u64>> = vec![None; nodes.len()];
    for _ in 0..SWEEPS {
        let mut moved = 0;
        for v in movable.clone() {
            if !active[v] {
                continue;
            }
            let star = inc.of(v);
            if star.is_empty() {
                continue;
            }
            if left[v].is_some_and(|t| star.iter().all(|&e| changed[e as usize] <= t)) {
                continue;
            }
            // A star with an element that is not convex by a clear margin is left to the
            // searches that judge by convexity first.
            for &e in star {
                cache[e as usize].get_or_insert_with(|| {
                    let (p, n) = corner_points(nodes, &elements[e as usize]);
                    State {
                        dev: deviation(&p[..n]),
                        bad: None,
                    }
                });
            }
            if star.iter().any(|&e| got(&cache, e).dev.is_none()) {
                continue;
            }
            let mut best = standing(star.iter().filter_map(|&e| got(&cache, e).dev));
            if best.worst <= touch {
                continue;
            }
            for &e in star {
                if let Some(s) = &mut cache[e as usize] {
                    s.bad.get_or_insert_with(|| {
                        let (p, n) = corner_points(nodes, &elements[e as usize]);
                        badness(&p[..n], eg)
                    });
                }
            }
            let old = nodes[v];
            // Only `v` moves while it is searched: its star's other corners are gathered
            // once, not once per candidate (the same points, so the same measures).
            local.clear();
            local.extend(star.iter().map(|&e| Moving::new(nodes, elements, e, v)));
            // The elements are judged furthest off (now) first: a candidate that makes the
            // worst one worse is out, and most do. A refusal at any element is a refusal
            // of the whole star (below), so the order changes what is measured, not the
            // outcome; the states are kept in star order. `rest[j]` is at most what the
            // elements after the j-th in that order add to the sum of squared deviations.
            order.clear();
            order.extend(0..star.len());
            order.sort_by(|&a, &b| {
                let dev = |i: usize| got(&cache, star[i]).dev.map_or(0.0, |d| d.0);
                dev(b).total_cmp(&dev(a)).then(a.cmp(&b))
            });
            devs_new.clear();
            devs_new.resize(star.len(), (0.0, 0.0));
            rest.clear();
            rest.resize(star.len(), 0.0);
            for j in (0..star.len().saturating_sub(1)).rev() {
                rest[j] = rest[j + 1] + local[order[j + 1]].sq_floor;
            }
            // Tries `p`: keeps it in `best`/`best_fresh` when it is better and guarded.
            // The angles first (most candidates fail there), the criteria only for a
            // candidate that would be kept, the exact convexity test last.
            let mut bad_first = 0;
            let mut try_at = |nodes: &mut [DVec2], p: DVec2, best: &mut Standing| -> bool {
                nodes[v] = p;
                let bound = best.worst.max(near) + 1e-12;
                // A candidate is out if an element is not convex by a clear margin, further
                // off than `bound`, or off by more than 10 degrees once the misses it may
                // have are spent: each element is measured against the limit that is left
                // (the first one, the likeliest to refuse, before the others).
                let limit = |misses: usize| {
                    if misses >= best.misses {
                        near.min(bound)
                    } else {
                        bound
                    }
                };
                // Once the misses reach the best's, only a smaller sum of squared deviations
                // is better (`better`), and the sum only grows element by element: a
                // partial sum already at the bound, with at least what the elements left
                // add (`rest`), refuses the candidate. (Summed here in the order measured:
                // the star-order sum of these non-negative terms and more is within far
                // less than the 1e-12 allowed of at least this one.)
                let sq_floor = best.sq - 1e-6 * (1.0 + best.sq);
                let spent = |misses: usize, partial: f64| {
                    misses >= best.misses && partial * (1.0 - 1e-12) >= sq_floor
                };
                let mut misses = 0;
                let mut partial = 0.0;
                for (j, &i) in order.iter().enumerate() {
                    let Some(d) = local[i].deviation_within(p, limit(misses)) else {
                        return false;
                    };
                    misses += (d.0 > near) as usize;
                    partial += d.1;
                    if spent(misses, partial + rest[j]) {
                        return false;
                    }
                    devs_new[i] = d;
                }
                let st = standing(devs_new.iter().copied());
                if !better(&st, best) {
                    return false;
                }
                // The element that refused the last candidate here is judged first: the
                // next ones are its neighbours, and a move that makes an element fail a
                // criterion tends to make it fail there too. The states go in star order.
                fresh.clear();
                fresh.resize(
                    star.len(),
                    State {
                        dev: None,
                        bad: None,
                    },
                );
                let n_star = star.len();
                for i in (0..n_star).map(|j| (j + bad_first) % n_star) {
                    let (q, n) = local[i].with(p);
                    let was = got(&cache, star[i]).bad.expect("criteria made");
                    let Some(bad) = badness_if_no_worse(&q[..n], eg, &was) else {
                        bad_first = i;
                        return false;
                    };
                    fresh[i] = State {
                        dev: Some(devs_new[i]),
                        bad: Some(bad),
                    };
                }
                if !star_exactly_convex(nodes, elements, star) {
                    return false;
                }
                *best = st;
                std::mem::swap(&mut best_fresh, &mut fresh);
                true
            };
            let mut at = old;
            let target = square_target(nodes, elements, star, v);
            if target.is_finite() {
                for step in [1.0, 0.5, 0.25] {
                    let p = old + step * (target - old);
                    if try_at(nodes, p, &mut best) {
                        at = p;
                        break;
                    }
                }
            }
            // Opportunistic compass: the first direction that helps is taken, and tried
            // first again from the new position. The direction back to where the last move
            // came from is not polled: that position's standing is the one the move just
            // beat, and `better` is strict (fewer misses, or a smaller sum by a margin).
            {
                let mut step = COMPASS_FIRST * eg;
                let mut first = 0;
                let mut back: Option<usize> = None;
                let mut rounds = 0;
                while step >= COMPASS_LAST * eg && rounds < MAX_ROUNDS {
                    rounds += 1;
                    let centre = at;
                    for j in 0..COMPASS.len() {
                        let k = (first + j) % COMPASS.len();
                        if back == Some(k) {
                            continue;
                        }
                        let p = centre + step * COMPASS[k];
                        if try_at(nodes, p, &mut best) {
                            at = p;
                            first = k;
                            back = Some(opposite(k));
                            break;
                        }
                    }
                    if at == centre {
                        step *= 0.5;
                        back = None;
                    }
                }
            }
            nodes[v] = at;
            if at == old {
                left[v] = Some(clock);
            } else {
                for (&e, s) in star.iter().zip(&best_fresh) {
                    cache[e as usize] = Some(*s);
                }
                clock += 1;
                for &e in star {
                    changed[e as usize] = clock;
                }
                moved += 1;
                for &e in star {
                    for &k in corners(&elements[e as usize]) {
                        next_active[k as usize] = true;
                    }
                }
            }
        }
        next_sweep(&mut active, &mut next_active);
        stats.sweeps += 1;
        stats.moves += moved;
        if moved == 0 {
            break;
        }
    }
    (stats, Measured { cache })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Worst-deviation limits round `w` for the bounded measures: at it, a rounding either
    /// side, one bit below, well inside and outside, and zero.
    fn limits_round(w: f64) -> [f64; 7] {
        [
            w,
            w + 1e-15,
            w - 1e-15,
            f64::from_bits(w.to_bits().wrapping_sub(1)),
            0.5 * w,
            2.0 * w + 1e-3,
            0.0,
        ]
    }
    use crate::mesh::shape::corner_angles_deg;

    /// An n x n grid of unit quads; the interior nodes come last (loop nodes first, as the
    /// mesher orders them), sheared by `shear` times their height.
    fn sheared_grid(n: usize, shear: f64) -> (Vec<DVec2>, Vec<Element>, usize) {
        let id = |x: usize, y: usize| y * (n + 1) + x;
        let interior = |x: usize, y: usize| x > 0 && y > 0 && x < n && y < n;
        let mut order: Vec<usize> = Vec::new();
        for y in 0..=n {
            for x in 0..=n {
                if !interior(x, y) {
                    order.push(id(x, y));
                }
            }
        }
        let frozen = order.len();
        for y in 0..=n {
            for x in 0..=n {
                if interior(x, y) {
                    order.push(id(x, y));
                }
            }
        }
        let mut new_id = vec![0u32; order.len()];
        let mut nodes = vec![DVec2::ZERO; order.len()];
        for (k, &o) in order.iter().enumerate() {
            new_id[o] = k as u32;
            let (x, y) = ((o % (n + 1)) as f64, (o / (n + 1)) as f64);
            let s = if interior(o % (n + 1), o / (n + 1)) {
                shear * y
            } else {
                0.0
            };
            nodes[k] = DVec2::new(x + s, y);
        }
        let mut el = Vec::new();
        for y in 0..n {
            for x in 0..n {
                el.push([
                    new_id[id(x, y)],
                    new_id[id(x + 1, y)],
                    new_id[id(x + 1, y + 1)],
                    new_id[id(x, y + 1)],
                ]);
            }
        }
        (nodes, el, frozen)
    }

    fn worst_deviation(nodes: &[DVec2], el: &[Element]) -> f64 {
        el.iter()
            .filter_map(|e| {
                let (p, n) = corner_points(nodes, e);
                deviation(&p[..n])
            })
            .fold(0.0, |m: f64, d| m.max(d.0))
    }

    fn near_ideal(nodes: &[DVec2], el: &[Element]) -> usize {
        el.iter()
            .filter(|e| {
                let (p, n) = corner_points(nodes, e);
                let mut a = [0.0; 4];
                corner_angles_deg(&p[..n], &mut a);
                a[..n].iter().all(|x| (x - 90.0).abs() <= NEAR_IDEAL_DEG)
            })
            .count()
    }

    /// [`deviation`] as it was written before the corner count became a constant and the
    /// limit was added: the reference the fast form must match bit for bit.
    fn deviation_reference(p: &[DVec2]) -> Option<(f64, f64)> {
        let n = p.len();
        let mut e = [DVec2::ZERO; 4];
        let mut len = [0.0; 4];
        for k in 0..n {
            e[k] = p[(k + 1) % n] - p[k];
            len[k] = e[k].length();
        }
        let mut sum = 0.0;
        let mut worst_cos = f64::INFINITY;
        for k in 0..n {
            let prev = (k + n - 1) % n;
            let (a, b) = (e[prev], e[k]);
            let cross = a.perp_dot(b);
            if cross <= 1e-12 * a.length_squared().max(b.length_squared()) {
                return None;
            }
            let ll = len[prev] * len[k];
            let s = cross / ll;
            let cos_dev = if n == 4 {
                s
            } else {
                0.5 * (-a.dot(b) / ll) + 0.5 * 3f64.sqrt() * s
            };
            worst_cos = worst_cos.min(cos_dev);
            sum += 2.0 * (1.0 - cos_dev);
        }
        Some((1.0 - worst_cos, sum))
    }

    #[test]
    fn deviation_within_refuses_exactly_beyond_the_limit() {
        // Random quads and triangles (some not convex) at scales 1e-3..1e3, each against
        // limits at, just above and just below its worst-corner measure and far off; the
        // margin-only convexity test refuses exactly the elements deviation refuses.
        let mut next = crate::test_random::uniform(0x2545_f491_4f6c_dd1d);
        let (mut refused, mut not_convex) = (0, 0);
        for case in 0..20_000 {
            let n = 3 + case % 2;
            let scale = 10f64.powf(6.0 * next() - 3.0);
            let mut p = [DVec2::ZERO; 4];
            for (k, q) in p.iter_mut().enumerate().take(n) {
                let a = std::f64::consts::TAU * (k as f64 + 0.8 * next() - 0.4) / n as f64;
                let r = scale * (0.3 + next());
                *q = DVec2::new(r * a.cos(), r * a.sin());
            }
            let p = &p[..n];
            let exact = deviation_reference(p);
            let bits = |d: Option<(f64, f64)>| d.map(|(w, s)| (w.to_bits(), s.to_bits()));
            assert_eq!(bits(deviation(p)), bits(exact), "{p:?}");
            assert_eq!(not_convex_by_margin(p), exact.is_none(), "{p:?}");
            not_convex += exact.is_none() as usize;
            let Some((w, _)) = exact else {
                assert!(deviation_within(p, f64::INFINITY).is_none());
                continue;
            };
            for limit in limits_round(w) {
                let got = deviation_within(p, limit);
                if w > limit {
                    assert!(got.is_none(), "{p:?} {limit} {w}");
                    refused += 1;
                } else {
                    assert_eq!(bits(got), bits(exact), "{p:?} {limit}");
                }
            }
        }
        assert!(refused > 10_000, "{refused}");
        assert!(not_convex > 200, "{not_convex}");
    }

    #[test]
    fn a_moving_element_measures_as_the_element_does() {
        // Random quads and triangles (some not convex) at scales 1e-3..1e3, one corner
        // moved to random positions round it: Moving's deviation, at each limit of the
        // test above, is deviation_within's of the element with the corner there, bit for
        // bit (refusing exactly where it refuses), and its `sq_floor` is at most the sum
        // it gives. A quarter of the elements are rotated rectangles and equilateral
        // triangles with the corner moved by 1e-9 of their size at most, where rounding
        // puts corner terms just below zero.
        let mut next = crate::test_random::uniform(0x9e37_79b9_7f4a_7c15);
        let (mut refused, mut kept) = (0, 0);
        let mut min_sq = f64::INFINITY;
        for case in 0..20_000 {
            let n = 3 + case % 2;
            let scale = 10f64.powf(6.0 * next() - 3.0);
            let mut nodes = vec![DVec2::ZERO; n];
            let exact_shape = case % 8 < 2;
            let turn = std::f64::consts::TAU * next();
            let (w, h) = (scale * (0.5 + next()), scale * (0.5 + next()));
            for (k, q) in nodes.iter_mut().enumerate() {
                *q = if exact_shape {
                    let local = if n == 4 {
                        [
                            DVec2::ZERO,
                            DVec2::new(w, 0.0),
                            DVec2::new(w, h),
                            DVec2::new(0.0, h),
                        ][k]
                    } else {
                        let a = std::f64::consts::TAU * k as f64 / 3.0;
                        w * DVec2::new(a.cos(), a.sin())
                    };
                    DVec2::from_angle(turn).rotate(local)
                } else {
                    let a = std::f64::consts::TAU * (k as f64 + 0.8 * next() - 0.4) / n as f64;
                    let r = scale * (0.3 + next());
                    DVec2::new(r * a.cos(), r * a.sin())
                };
            }
            let element: Element = if n == 4 {
                [0, 1, 2, 3]
            } else {
                [0, 1, 2, crate::mesh::NO_NODE]
            };
            let v = (next() * n as f64) as usize % n;
            let m = Moving::new(&nodes, &[element], 0, v);
            for _ in 0..4 {
                let reach = if exact_shape { 1e-9 } else { 0.6 };
                let x = nodes[v] + scale * reach * DVec2::new(next() - 0.5, next() - 0.5);
                let mut p = nodes.clone();
                p[v] = x;
                let exact = deviation_within(&p, f64::INFINITY);
                let bits = |d: Option<(f64, f64)>| d.map(|(w, s)| (w.to_bits(), s.to_bits()));
                assert_eq!(
                    bits(m.deviation_within(x, f64::INFINITY)),
                    bits(exact),
                    "{p:?}"
                );
                let (q, k) = m.with(x);
                assert_eq!(q[..k], p[..]);
                let Some((w, sq)) = exact else {
                    continue;
                };
                assert!(m.sq_floor <= sq, "{p:?} {} {sq}", m.sq_floor);
                min_sq = min_sq.min(sq);
                for limit in limits_round(w) {
                    let got = m.deviation_within(x, limit);
                    assert_eq!(
                        bits(got),
                        bits(deviation_within(&p, limit)),
                        "{p:?} {limit}"
                    );
                    if got.is_none() {
                        refused += 1;
                    } else {
                        kept += 1;
                    }
                }
            }
        }
        assert!(refused > 50_000 && kept > 50_000, "{refused} {kept}");
        // The near-exact shapes reach sums at (or, by rounding, below) zero.
        assert!(min_sq < 1e-15, "{min_sq}");
    }

    /// A unit square (n = 4) or equilateral triangle (n = 3) scaled by Eg times a random
    /// size in 0.4..1.8, each corner moved by up to `jitter` / 2 of it along each axis; the
    /// draws from `next` in that order (size, then each corner's x and y).
    fn jittered_element(
        n: usize,
        eg: f64,
        jitter: f64,
        next: &mut dyn FnMut() -> f64,
    ) -> Vec<DVec2> {
        let ideal: [DVec2; 4] = if n == 4 {
            [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
        } else {
            [(0.0, 0.0), (1.0, 0.0), (0.5, 0.866), (0.0, 0.0)]
        }
        .map(|(x, y)| DVec2::new(x, y));
        let size = 0.4 + 1.4 * next();
        ideal[..n]
            .iter()
            .map(|&c| eg * size * (c + jitter * DVec2::new(next() - 0.5, next() - 0.5)))
            .collect()
    }

    #[test]
    fn fails_any_answers_as_the_criteria() {
        // Quads and triangles from near-ideal to folded, at scales about Eg and far from
        // the origin: the answer of every criterion (M_s aside) measured by `badness`.
        let mut next = crate::test_random::uniform(0x510e_527f_ade6_82d1);
        let (mut fails, mut passes) = (0, 0);
        let mut seen = [0usize; CRITERIA - 1];
        for i in 0..60_000 {
            let n = if i % 3 == 0 { 3 } else { 4 };
            let eg = [1.0, 0.7, 1.6, 1e-3, 1e3][i % 5];
            let origin = DVec2::new(next() - 0.5, next() - 0.5) * 1e4 * eg;
            let jitter = [0.05, 0.2, 0.45, 0.9][i % 4];
            let p: Vec<DVec2> = jittered_element(n, eg, jitter, &mut next)
                .into_iter()
                .map(|q| origin + q)
                .collect();
            let bad = badness(&p, eg);
            let want = not_convex_by_margin(&p) || bad[..CRITERIA - 1].iter().any(|&b| b > 0.0);
            assert_eq!(fails_any(&p, eg), want, "{p:?} at {eg}");
            if want {
                fails += 1;
            } else {
                passes += 1;
            }
            if !not_convex_by_margin(&p) {
                for (c, &b) in seen.iter_mut().zip(&bad) {
                    *c += usize::from(b > 0.0);
                }
            }
        }
        // Every criterion fails somewhere (taper and the scaled Jacobian on quads only).
        assert!(fails > 5000 && passes > 5000, "{fails} fail, {passes} pass");
        assert!(seen.iter().all(|&c| c > 50), "{seen:?}");
    }

    #[test]
    fn badness_if_no_worse_answers_as_badness_then_no_worse() {
        // Quads and triangles from near-ideal to folded, against the criteria of a nearby
        // element (the search's case, often within the 1e-12 allowance) or of another
        // one: the criteria bit for bit where they are no worse, None where they are.
        let mut next = crate::test_random::uniform(0x1f83_d9ab_fb41_bd6b);
        let (mut kept, mut refused) = (0, 0);
        for i in 0..60_000 {
            let n = if i % 3 == 0 { 3 } else { 4 };
            let eg = [1.0, 0.7, 1.6][i % 3];
            let jitter = [0.05, 0.2, 0.45, 0.9][i % 4];
            let p = jittered_element(n, eg, jitter, &mut next);
            let was = if i % 2 == 0 {
                let mut o = p.clone();
                let k = i % n;
                o[k] += 1e-3 * eg * DVec2::new(next() - 0.5, next() - 0.5);
                badness(&o, eg)
            } else {
                badness(&jittered_element(n, eg, jitter, &mut next), eg)
            };
            let bad = badness(&p, eg);
            let want = no_worse(&bad, &was).then_some(bad);
            let got = badness_if_no_worse(&p, eg, &was);
            assert_eq!(
                got.map(|b| b.map(f64::to_bits)),
                want.map(|b| b.map(f64::to_bits)),
                "{p:?} against {was:?}"
            );
            if want.is_some() {
                kept += 1;
            } else {
                refused += 1;
            }
        }
        assert!(
            kept > 5000 && refused > 5000,
            "{kept} kept, {refused} refused"
        );
    }

    #[test]
    fn deviation_matches_the_angles() {
        let sq = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        assert_eq!(deviation(&sq).unwrap().0, 0.0);
        // A rhombus with 80 and 100 degree corners is exactly at M_ang's tolerance.
        let a = 80f64.to_radians();
        let rh = [
            DVec2::ZERO,
            DVec2::X,
            DVec2::X + DVec2::new(a.cos(), a.sin()),
            DVec2::new(a.cos(), a.sin()),
        ];
        let (w, _) = deviation(&rh).unwrap();
        assert!((w - worst_at(10.0)).abs() < 1e-12, "{w}");
        let h = 3f64.sqrt() / 2.0;
        let tri = [DVec2::ZERO, DVec2::X, DVec2::new(0.5, h)];
        assert!(deviation(&tri).unwrap().0.abs() < 1e-12);
        let flat = [DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0), DVec2::Y];
        assert!(deviation(&flat).is_none());
    }

    #[test]
    fn a_sheared_patch_comes_back_square_and_loop_nodes_stay() {
        // A square grid with two interior nodes pushed 0.3 off their places: the corners
        // around them are 15-20 degrees off (beyond TOUCH_DEG), pulled back to right angles.
        let (mut nodes, el, frozen) = sheared_grid(6, 0.0);
        nodes[frozen + 6] += DVec2::new(0.3, 0.2);
        nodes[frozen + 18] += DVec2::new(-0.25, 0.3);
        let before = nodes.clone();
        let worst_before = worst_deviation(&nodes, &el);
        let all = frozen..nodes.len();
        let st = orthogonalize(&mut nodes, &el, all, 1.0);
        assert!(st.moves > 0);
        assert_eq!(nodes[..frozen], before[..frozen]);
        let worst_after = worst_deviation(&nodes, &el);
        assert!(
            worst_after < 0.5 * worst_before,
            "{worst_before} -> {worst_after}"
        );
        assert_eq!(near_ideal(&nodes, &el), el.len());
    }

    #[test]
    fn what_the_pass_measured_is_measured_where_it_left_the_nodes() {
        // Jittered sheared grids, every node active or some: each deviation and criteria
        // the pass hands back is the element's, measured at the nodes as the pass left
        // them, bit for bit (so stale states after a move would fail here).
        let mut next = crate::test_random::uniform(0x9b05_688c_2b3e_6c1f);
        let (mut moves, mut with_bad, mut with_dev) = (0, 0, 0);
        for round in 0..200 {
            let (mut nodes, el, frozen) = sheared_grid(7, [0.0, 0.15, 0.3][round % 3]);
            let jitter = [0.1, 0.3, 0.5][round % 3];
            for p in nodes.iter_mut().skip(frozen) {
                *p += jitter * DVec2::new(next() - 0.5, next() - 0.5);
            }
            let active: Vec<bool> = (0..nodes.len())
                .map(|_| round % 2 == 0 || next() < 0.5)
                .collect();
            let all = frozen..nodes.len();
            let (st, measured) = orthogonalize_measured(&mut nodes, &el, all, 1.0, active);
            moves += st.moves;
            for (ei, e) in el.iter().enumerate() {
                let (p, n) = corner_points(&nodes, e);
                let bits = |d: Option<(f64, f64)>| d.map(|(a, b)| (a.to_bits(), b.to_bits()));
                if let Some(d) = measured.deviation(ei) {
                    assert_eq!(
                        bits(d),
                        bits(deviation(&p[..n])),
                        "round {round}, element {ei}"
                    );
                    with_dev += 1;
                }
                if let Some(b) = measured.badness(ei) {
                    let want = badness(&p[..n], 1.0);
                    assert_eq!(b.map(f64::to_bits), want.map(f64::to_bits), "element {ei}");
                    with_bad += 1;
                }
            }
        }
        assert!(
            moves > 500 && with_bad > 1000 && with_dev > 5000,
            "{moves} {with_bad} {with_dev}"
        );
    }

    #[test]
    fn the_guard_refuses_a_new_or_a_worse_failure() {
        // Badness in criteria order: min_length and max_edge fail already, the rest pass.
        let old = [0.5, 0.5, 0.1, 0.0, 0.0, 0.0, -1.0, 0.0, -0.01];
        let mut worse = old;
        worse[1] = 0.6; // failing max_edge grows
        assert!(!no_worse(&worse, &old));
        let mut newly = old;
        newly[3] = 0.01; // aspect ratio starts failing
        assert!(!no_worse(&newly, &old));
        let mut lost_ms = old;
        lost_ms[8] = 0.001; // mean edge drops to 0.9 Eg
        assert!(!no_worse(&lost_ms, &old));
        let mut better = old;
        better[0] = 0.4;
        better[3] = -0.5;
        assert!(no_worse(&better, &old));
    }
}
