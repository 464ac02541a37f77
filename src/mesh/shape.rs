//! Element shape measures the mesher steers by: corner angles, the eq. 17 characteristic
//! length and a single score that recombination and smoothing maximise. These are the
//! mesher's own working measures in (u, v); the quality report (crate::quality) is what
//! judges the result.

use crate::geom::predicates::orient;
use crate::quality::{angles_count_toward_condition, size_counts_toward_condition};
use glam::DVec2;

/// Whether the polygon `c` (node indices, counter-clockwise) turns left at every corner by
/// the exact predicate: the one convexity test the mesher's topology and search steps
/// share.
pub(crate) fn exactly_convex(nodes: &[DVec2], c: &[u32]) -> bool {
    // The corner count a constant inside, so the corner indices need no integer division
    // (the searches ask this of every move they keep); the same predicates in the same
    // order as for any other count.
    match *c {
        [a, b, x, d] => exactly_convex_n(&[a, b, x, d].map(|k| nodes[k as usize])),
        [a, b, x] => exactly_convex_n(&[a, b, x].map(|k| nodes[k as usize])),
        _ => {
            let m = c.len();
            (0..m).all(|k| {
                orient(
                    nodes[c[k] as usize],
                    nodes[c[(k + 1) % m] as usize],
                    nodes[c[(k + 2) % m] as usize],
                ) > 0
            })
        }
    }
}

fn exactly_convex_n<const N: usize>(p: &[DVec2; N]) -> bool {
    (0..N).all(|k| orient(p[k], p[(k + 1) % N], p[(k + 2) % N]) > 0)
}

/// Whether `pts` counts toward eq. 18's M_ang (every angle within 10 degrees of ideal)
/// and toward its M_s (mean side above 0.9 Eg), as the quality report counts them.
pub fn counts_toward_condition(pts: &[DVec2], eg: f64) -> (bool, bool) {
    let mut a = [0.0; 4];
    let n = corner_angles_deg(pts, &mut a);
    let (lo, hi) = a[..n]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        });
    (
        angles_count_toward_condition(lo, hi, n == 4),
        size_counts_toward_condition(mean_side(pts), eg),
    )
}

/// The mean side length, as eq. 18's M_s takes it.
pub fn mean_side(pts: &[DVec2]) -> f64 {
    let m = pts.len();
    (0..m)
        .map(|k| pts[(k + 1) % m].distance(pts[k]))
        .sum::<f64>()
        / m as f64
}

/// Interior corner angles in degrees, corner k at `pts[k]`. Meaningful for a
/// counter-clockwise convex polygon; a reflex or inverted corner gives a negative cross
/// product and is reported by [`is_convex`].
pub fn corner_angles_deg(pts: &[DVec2], out: &mut [f64; 4]) -> usize {
    let n = pts.len();
    for k in 0..n {
        let a = pts[(k + n - 1) % n] - pts[k];
        let b = pts[(k + 1) % n] - pts[k];
        out[k] = a.perp_dot(b).abs().atan2(a.dot(b)).to_degrees();
    }
    n
}

/// Slack on a corner's cosine before [`corner_within`] trusts it: as [`COS_SLACK`], far
/// above the rounding of the cosine and of the angle [`corner_angles_deg`] computes.
const CORNER_COS_SLACK: f64 = 1e-9;

/// Whether the corner at `at` between `prev` and `next` lies within `lo..=hi` degrees, the
/// answer [`corner_angles_deg`]'s angle gives bit for bit: decided from the corner's cosine
/// (`cos_lo`, `cos_hi` the cosines of `lo` and `hi`) where it is clearly inside or outside,
/// the inverse trigonometric call only within the slack of a limit (or for a degenerate
/// corner). Most corners the mesher asks about are far from a limit.
#[inline]
pub(crate) fn corner_within(
    prev: DVec2,
    at: DVec2,
    next: DVec2,
    (lo, hi): (f64, f64),
    (cos_lo, cos_hi): (f64, f64),
) -> bool {
    let a = prev - at;
    let b = next - at;
    let ll = a.length_squared() * b.length_squared();
    // Only where the product of squared lengths neither overflowed nor lost precision
    // below the normal range does the cosine carry its usual rounding.
    if ll.is_normal() {
        let c = a.dot(b) / ll.sqrt();
        if c < cos_lo - CORNER_COS_SLACK && c > cos_hi + CORNER_COS_SLACK {
            return true;
        }
        if c > cos_lo + CORNER_COS_SLACK || c < cos_hi - CORNER_COS_SLACK {
            return false;
        }
    }
    let x = a.perp_dot(b).abs().atan2(a.dot(b)).to_degrees();
    x >= lo && x <= hi
}

/// Corner angle limits in degrees with their cosines, worked out once for [`corner_within`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct AngleLimits {
    deg: (f64, f64),
    cos: (f64, f64),
}

impl AngleLimits {
    pub(crate) fn new(lo: f64, hi: f64) -> AngleLimits {
        AngleLimits {
            deg: (lo, hi),
            cos: (lo.to_radians().cos(), hi.to_radians().cos()),
        }
    }

    /// Table I's quad limits ([`super::limits::QUAD_ANGLES_DEG`]).
    pub(crate) fn quad() -> AngleLimits {
        let (lo, hi) = super::limits::QUAD_ANGLES_DEG;
        AngleLimits::new(lo, hi)
    }

    /// Table I's triangle limits ([`super::limits::TRIA_ANGLES_DEG`]).
    pub(crate) fn tria() -> AngleLimits {
        let (lo, hi) = super::limits::TRIA_ANGLES_DEG;
        AngleLimits::new(lo, hi)
    }

    /// Whether every corner of `pts` lies within the limits: the answer of testing every
    /// angle [`corner_angles_deg`] gives.
    pub(crate) fn corners_within(&self, pts: &[DVec2]) -> bool {
        (0..pts.len()).all(|k| self.corner_at(pts, k))
    }

    /// The limits in degrees, low and high.
    pub(crate) fn degrees(&self) -> (f64, f64) {
        self.deg
    }

    /// [`Self::corners_within`] for a corner count known at compile time: the same tests
    /// on the same corners without the runtime corner count's integer divisions (the lift
    /// asks it of every compass position it tries).
    #[inline]
    pub(crate) fn corners_within_n<const N: usize>(&self, pts: &[DVec2; N]) -> bool {
        (0..N).all(|k| {
            corner_within(
                pts[(k + N - 1) % N],
                pts[k],
                pts[(k + 1) % N],
                self.deg,
                self.cos,
            )
        })
    }

    /// Whether the corner at `at` between `prev` and `next` lies within the limits, as
    /// [`Self::corners_within`] judges a corner.
    #[inline]
    pub(crate) fn corner_between(&self, prev: DVec2, at: DVec2, next: DVec2) -> bool {
        corner_within(prev, at, next, self.deg, self.cos)
    }

    /// Whether corner `k` of `pts` lies within the limits, as [`Self::corners_within`]
    /// judges it.
    pub(crate) fn corner_at(&self, pts: &[DVec2], k: usize) -> bool {
        let n = pts.len();
        corner_within(
            pts[(k + n - 1) % n],
            pts[k],
            pts[(k + 1) % n],
            self.deg,
            self.cos,
        )
    }
}

/// The Table I quad angle limits' cosines, cos 30 and cos 150 degrees (to well within
/// [`CORNER_COS_SLACK`]).
const QUAD_LIMIT_COS: (f64, f64) = (0.866_025_403_784_438_6, -0.866_025_403_784_438_6);

/// Whether every corner turns left by a clear floating-point margin. The invariant checker
/// decides exactly; this is the fast test the mesher uses while it searches.
pub fn is_convex(pts: &[DVec2]) -> bool {
    let n = pts.len();
    (0..n).all(|k| turns_left(pts[k], pts[(k + 1) % n], pts[(k + 2) % n]))
}

/// Whether the path a -> b -> c turns left by [`is_convex`]'s clear margin.
#[inline]
fn turns_left(a: DVec2, b: DVec2, c: DVec2) -> bool {
    let cross = (b - a).perp_dot(c - b);
    cross > 1e-12 * (b - a).length_squared().max((c - b).length_squared())
}

/// [`is_convex`] for a corner count known at compile time, bit for bit (no runtime
/// modulo; the lift asks it of every star element at every position it tries).
#[inline]
pub fn is_convex_n<const N: usize>(pts: &[DVec2; N]) -> bool {
    (0..N).all(|k| turns_left(pts[k], pts[(k + 1) % N], pts[(k + 2) % N]))
}

/// [`max_edge`] for a corner count known at compile time, bit for bit.
#[inline]
pub fn max_edge_n<const N: usize>(pts: &[DVec2; N]) -> f64 {
    (0..N)
        .map(|k| pts[k].distance(pts[(k + 1) % N]))
        .fold(0.0, f64::max)
}

/// Area of a counter-clockwise polygon of 3 or 4 corners.
#[inline]
pub fn area(pts: &[DVec2]) -> f64 {
    let o = pts[0];
    let mut twice = 0.0;
    for i in 1..pts.len() - 1 {
        twice += (pts[i] - o).perp_dot(pts[i + 1] - o);
    }
    0.5 * twice
}

/// The characteristic length of eq. 17 (d_MEL): L = (1 + a) A / c, with a = 0 and c the
/// longest diagonal for a quad, a = 1 and c the longest side for a triangle.
// Inline: the lift's compass asks it of every position it tries (lift::element_passes).
#[inline]
pub fn min_length(pts: &[DVec2]) -> f64 {
    let a = area(pts);
    if pts.len() == 4 {
        let c = pts[0].distance(pts[2]).max(pts[1].distance(pts[3]));
        a / c
    } else {
        2.0 * a / max_edge(pts)
    }
}

/// The scaled Jacobian of a counter-clockwise element in the plane, as eq. 18's M_dist
/// takes it ([`crate::quality`], Verdict's definition): a quad's smallest corner sine, a
/// triangle's 2 / sqrt(3) times twice its area over its largest product of two sides.
pub fn scaled_jacobian(pts: &[DVec2]) -> f64 {
    let n = pts.len();
    if n == 4 {
        (0..4)
            .map(|k| {
                let a = pts[(k + 3) % 4] - pts[k];
                let b = pts[(k + 1) % 4] - pts[k];
                b.perp_dot(a) / (a.length() * b.length())
            })
            .fold(f64::INFINITY, f64::min)
    } else {
        let len = [0, 1, 2].map(|k| pts[(k + 1) % 3].distance(pts[k]));
        let product = (len[0] * len[1]).max(len[1] * len[2]).max(len[2] * len[0]);
        (2.0 / 3f64.sqrt()) * 2.0 * area(pts) / product
    }
}

/// Longest edge (d_MAXEL).
pub fn max_edge(pts: &[DVec2]) -> f64 {
    let n = pts.len();
    (0..n)
        .map(|k| pts[k].distance(pts[(k + 1) % n]))
        .fold(0.0, f64::max)
}

/// One number per element, higher is better, on the scale of the angle limits: 1 is the
/// ideal shape, 1/3 is the Table I fail level of each term (a quad corner at 30 or 150
/// degrees, a triangle corner at 20 or 140, min_length at 0.5 Eg, max_edge at 1.5 Eg), and
/// -1 marks an inverted or concave element. Taking the minimum of the terms makes the
/// search fix whichever limit is closest to failing.
pub fn score(pts: &[DVec2], eg: f64) -> f64 {
    // One pass with one inverse trigonometric call per element: smoothing evaluates this
    // for every star it tries, so it is the mesher's hottest function. Equal to the
    // composition of is_convex, angle_score, min_length and max_edge (tested). The corner
    // count is a constant inside, so the corner indices need no integer division.
    if let Ok(q) = <&[DVec2; 4]>::try_from(pts) {
        score_n(q, eg)
    } else if let Ok(t) = <&[DVec2; 3]>::try_from(pts) {
        score_n(t, eg)
    } else {
        -1.0
    }
}

fn score_n<const N: usize>(pts: &[DVec2; N], eg: f64) -> f64 {
    let mut e = [DVec2::ZERO; N];
    let mut len = [0.0; N];
    for k in 0..N {
        e[k] = pts[(k + 1) % N] - pts[k];
        len[k] = e[k].length();
    }
    let mut cmin = f64::INFINITY;
    let mut cmax = f64::NEG_INFINITY;
    for k in 0..N {
        let (a, b) = (e[(k + N - 1) % N], e[k]);
        let cross = a.perp_dot(b);
        if cross <= 1e-12 * a.length_squared().max(b.length_squared()) {
            return -1.0;
        }
        // Cosine of the interior angle at corner k, between -a and b.
        let c = -a.dot(b) / (len[(k + N - 1) % N] * len[k]);
        cmin = cmin.min(c);
        cmax = cmax.max(c);
    }
    size_terms(pts, &len, eg, |size_term, edge_term| {
        least_term(N, cmin, cmax, size_term, edge_term)
    })
}

/// The eq. 17 length and longest edge terms of [`score`] from the side lengths, handed to
/// `f` (one definition for both score functions, so they agree bit for bit).
#[inline(always)]
fn size_terms<const N: usize, R>(
    pts: &[DVec2; N],
    len: &[f64; N],
    eg: f64,
    f: impl FnOnce(f64, f64) -> R,
) -> R {
    let longest = len.iter().cloned().fold(0.0, f64::max);
    let a = area(pts);
    let l = if N == 4 {
        a / pts[0].distance(pts[2]).max(pts[1].distance(pts[3]))
    } else {
        2.0 * a / longest
    } / eg;
    let (size_term, edge_term) = terms(l, longest, eg);
    f(size_term, edge_term)
}

/// The longest-edge term of [`score`] for a longest edge of length `longest`: a bound on
/// the score of every element with an edge of that length (as [`score`] measures it,
/// `(b - a).length()`), whatever its other corners, as the term falls while the longest
/// edge grows (each operation is monotone, so in floating point too) and the score is at
/// most it. The valence cleanup refuses a relaxation with it where an edge no node of it
/// moves is too long for the floor.
pub fn edge_term_bound(longest: f64, eg: f64) -> f64 {
    terms(0.0, longest, eg).1
}

/// The size and edge terms of [`score`] from the eq. 17 length `l` (in Eg) and the longest
/// edge: one definition for every scorer, so that they agree bit for bit.
#[inline(always)]
fn terms(l: f64, longest: f64, eg: f64) -> (f64, f64) {
    let size_term = (1.0 / 3.0 + (l - 0.5) / 0.2 * (2.0 / 3.0)).min(1.0);
    let edge_term = (1.0 / 3.0 + (1.5 - longest / eg) / 0.3 * (2.0 / 3.0)).min(1.0);
    (size_term, edge_term)
}

/// A level `t` that [`score_at_least`] tests scores against, with the corner cosines at which the
/// angle term of [`score`] crosses it worked out once, so the test needs no inverse
/// trigonometric call. Searches reject a candidate as soon as one element scores below a
/// level (the star's current worst, the fail level), and most candidates are rejected.
#[derive(Clone, Copy, Debug)]
pub struct Level {
    t: f64,
    /// Thresholds on signed squared cosines `c |c|` (monotone in the cosine, so no square
    /// root is needed): a quad corner with |c| above `quad`, a triangle whose sharpest
    /// corner's cosine is above `tri_sharp` or whose widest corner's is below `tri_wide`
    /// surely has its angle term below `t`. NaN (every comparison false) when no corner can.
    quad: f64,
    tri_sharp: f64,
    tri_wide: f64,
    /// The other side, for [`screen_score`]: every quad corner with `c |c|` below `quad_ok`
    /// in magnitude, or every triangle corner between `tri_wide_ok` and `tri_sharp_ok`,
    /// surely puts the angle term at or above `t`; so do an eq. 17 length of at least
    /// `size_ok` Eg and a longest edge of at most `edge_ok` Eg for the size terms. NaN
    /// (every comparison false) where no element can be shown to reach `t`: above 1, or at
    /// or below -1, where [`score`]'s -1 for an element that is not convex would count as
    /// reaching it.
    quad_ok: f64,
    tri_sharp_ok: f64,
    tri_wide_ok: f64,
    size_ok: f64,
    edge_ok: f64,
    /// An eq. 17 length below `size_below` Eg or a longest edge above `edge_below` Eg puts
    /// the score surely below `t` (NaN where the angle test above decides alone).
    size_below: f64,
    edge_below: f64,
}

/// Slack on the eq. 17 length and the longest edge (in Eg) before [`screen_score`] trusts
/// them: far above their rounding, and the size terms change by at most 3.4 per Eg.
const SIZE_SLACK: f64 = 1e-9;

/// Slack on a cosine before [`score_at_least`] trusts it: far above the rounding of the cosine, the
/// squared comparison and the asin in [`score`] (about 1e-15), and as the angle's rate of
/// change in its cosine is at least 1, the exact angle term is then below `t` too.
const COS_SLACK: f64 = 1e-9;

/// cos x for x in [0, pi/2], within 1e-15 of the library's: the Taylor series to x^20
/// (the first term left out is below 2e-17 there), by Horner in x^2. [`Level`]'s
/// thresholds carry [`COS_SLACK`], so they need no correctly rounded cosine, and a search
/// makes a level per star it judges: the two library calls were about 1.5 % of the
/// mesher's instructions on the smoothing-bound faces. No score moves, the thresholds
/// only decide sooner.
fn cos_quadrant(x: f64) -> f64 {
    const C: [f64; 11] = [
        1.0,
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
        -1.0 / 6_402_373_705_728_000.0,
        1.0 / 2_432_902_008_176_640_000.0,
    ];
    let x2 = x * x;
    C.iter().rev().fold(0.0, |acc, &c| acc * x2 + c)
}

fn signed_square(c: f64) -> f64 {
    c * c.abs()
}

impl Level {
    pub fn new(t: f64) -> Level {
        // size_term >= t  <=>  L >= 0.5 + (t - 1/3) 0.3 Eg; edge_term >= t  <=>  longest
        // <= 1.5 - (t - 1/3) 0.45 Eg (the caps at 1 do not matter for t <= 1).
        let reachable = t > -1.0 && t <= 1.0;
        let (size_at, edge_at) = (0.5 + (t - 1.0 / 3.0) * 0.3, 1.5 - (t - 1.0 / 3.0) * 0.45);
        let (size_ok, edge_ok) = if reachable {
            (size_at + SIZE_SLACK, edge_at - SIZE_SLACK)
        } else {
            (f64::NAN, f64::NAN)
        };
        let (size_below, edge_below) = if t <= 1.0 {
            (size_at - SIZE_SLACK, edge_at + SIZE_SLACK)
        } else {
            (f64::NAN, f64::NAN)
        };
        if !(t > 0.0 && t <= 1.0) {
            // At or below 0 no angle term is below t (each is at least 0); above 1 every
            // score is, which `score_at_least` tests first.
            let ok = if reachable { f64::INFINITY } else { f64::NAN };
            return Level {
                t,
                quad: f64::NAN,
                tri_sharp: f64::NAN,
                tri_wide: f64::NAN,
                quad_ok: ok,
                tri_sharp_ok: ok,
                tri_wide_ok: -ok,
                size_ok,
                edge_ok,
                size_below,
                edge_below,
            };
        }
        // Quad: 1 - asin(m) / 90 deg < t  <=>  m > cos(t * 90 deg).
        let q = cos_quadrant(t * std::f64::consts::FRAC_PI_2);
        // Triangle: sharpest corner below 60 t deg  <=>  cmax > cos(60 t deg) = k; widest
        // above 180 - 120 t deg  <=>  cmin < cos(180 - 120 t deg) = 1 - 2 k^2.
        let k = cos_quadrant(t * std::f64::consts::FRAC_PI_3);
        Level {
            t,
            quad: signed_square(q + COS_SLACK),
            tri_sharp: signed_square(k + COS_SLACK),
            tri_wide: signed_square(1.0 - 2.0 * k * k - COS_SLACK),
            quad_ok: signed_square(q - COS_SLACK),
            tri_sharp_ok: signed_square(k - COS_SLACK),
            tri_wide_ok: signed_square(1.0 - 2.0 * k * k + COS_SLACK),
            size_ok,
            edge_ok,
            size_below,
            edge_below,
        }
    }

    pub fn t(&self) -> f64 {
        self.t
    }

    /// Whether the quad's [`angle_score`] is surely below `self.t()`: some corner's cosine
    /// is beyond the level's quad threshold, compared as [`score_at_least`] compares it
    /// (the angle term of [`score`] is the same function of the angles as a quad's angle
    /// score, 1 - |angle - 90| / 90 at the corner furthest from 90 degrees, and the
    /// threshold carries [`COS_SLACK`]), where the squared terms are normal numbers (so
    /// carry their usual rounding). False where it cannot tell, at or below 0 or above 1.
    /// The lift refuses with it the positions whose star would fall below its worst angle
    /// score before measuring their angles.
    #[inline]
    pub fn quad_angle_below(&self, pts: &[DVec2; 4]) -> bool {
        // Edge k from corner k to k + 1; corner k between edges k - 1 and k.
        let e: [DVec2; 4] = std::array::from_fn(|k| pts[(k + 1) % 4] - pts[k]);
        let l2 = e.map(DVec2::length_squared);
        (0..4).any(|k| {
            let j = (k + 3) % 4;
            let d = e[j].dot(e[k]);
            let (s, bar) = (d * d, self.quad * (l2[j] * l2[k]));
            // A normal `bar` (quad is at most about 1) makes the product of squared lengths
            // normal; `s` above it and finite is normal too.
            s > bar && bar >= f64::MIN_POSITIVE && s <= f64::MAX
        })
    }
}

/// [`score`] where it might reach `level`: `None` only if the element is convex by a clear
/// margin and its score is surely below `level.t()`, found from squared lengths and cosines
/// before any square root or inverse trigonometric call; otherwise `Some` of exactly the
/// value [`score`] returns, bit for bit (-1 for an element that is not convex by a clear
/// margin). `Some` can come for a score below the level (within the slack, or where the
/// size terms are not reached), so callers still compare the value.
pub fn score_at_least(pts: &[DVec2], eg: f64, level: &Level) -> Option<f64> {
    if let Ok(q) = <&[DVec2; 4]>::try_from(pts) {
        score_at_least_n(q, eg, level)
    } else if let Ok(t) = <&[DVec2; 3]>::try_from(pts) {
        score_at_least_n(t, eg, level)
    } else {
        Some(-1.0)
    }
}

fn score_at_least_n<const N: usize>(pts: &[DVec2; N], eg: f64, level: &Level) -> Option<f64> {
    let mut e = [DVec2::ZERO; N];
    let mut len2 = [0.0; N];
    for k in 0..N {
        e[k] = pts[(k + 1) % N] - pts[k];
        len2[k] = e[k].length_squared();
    }
    let mut dot = [0.0; N];
    // Whether a corner's signed squared cosine crosses the level's, compared as products
    // (the squared lengths are positive) so that no division is needed either.
    let mut angle_below = level.t > 1.0;
    for k in 0..N {
        let (a, b) = (e[(k + N - 1) % N], e[k]);
        let (la, lb) = (len2[(k + N - 1) % N], len2[k]);
        if a.perp_dot(b) <= 1e-12 * la.max(lb) {
            return Some(-1.0);
        }
        dot[k] = -a.dot(b);
        let (s, p) = (signed_square(dot[k]), la * lb);
        angle_below |= if N == 4 {
            s.abs() > level.quad * p
        } else {
            s > level.tri_sharp * p || s < level.tri_wide * p
        };
    }
    if angle_below {
        return None;
    }
    // From here the same operations as `score`: `length` is the square root of
    // `length_squared`.
    let mut len = [0.0; N];
    for k in 0..N {
        len[k] = len2[k].sqrt();
    }
    let (size_term, edge_term) = size_terms(pts, &len, eg, |s, e| (s, e));
    if size_term < level.t || edge_term < level.t {
        return None;
    }
    let mut cmin = f64::INFINITY;
    let mut cmax = f64::NEG_INFINITY;
    for k in 0..N {
        let c = dot[k] / (len[(k + N - 1) % N] * len[k]);
        cmin = cmin.min(c);
        cmax = cmax.max(c);
    }
    Some(least_term(N, cmin, cmax, size_term, edge_term))
}

/// One corner of a quad as [`score_at_least`] judges it, for searches that move only the
/// corner across from it: its two edges, and so what the test finds at it, stay the same
/// bit for bit wherever that corner goes.
#[derive(Clone, Copy, Debug)]
pub struct FixedCorner {
    /// Not convex by the clear margin (`score_at_least` gives -1).
    flat: bool,
    /// The squared cosine's numerator and the squared lengths' product, as compared
    /// against [`Level`]'s quad threshold.
    s: f64,
    p: f64,
}

impl FixedCorner {
    /// Corner `k` of the quad `pts`, with the same operations as `score_at_least_n`.
    pub fn of_quad(pts: &[DVec2; 4], k: usize) -> FixedCorner {
        let a = pts[k] - pts[(k + 3) % 4];
        let b = pts[(k + 1) % 4] - pts[k];
        let (la, lb) = (a.length_squared(), b.length_squared());
        FixedCorner {
            flat: a.perp_dot(b) <= 1e-12 * la.max(lb),
            s: signed_square(-a.dot(b)).abs(),
            p: la * lb,
        }
    }

    /// Whether every quad with this corner (its two edges as given) has
    /// [`score_at_least`] `None` or -1 at `level`, so a score not above `level.t()` for
    /// `t > -1`, wherever the corner across from it is: the corner alone decides, by the
    /// comparisons `score_at_least` makes there.
    pub fn refuses(&self, level: &Level) -> bool {
        self.flat || level.t > 1.0 || self.s > level.quad * self.p
    }
}

/// A quad of which only corner `m` moves (a compass search's node), with what the other
/// corners fix worked out once: the two edges away from `m`, their lengths, the corner
/// across from `m` and the diagonal that misses it. [`MovingQuad::score_at_least`] is
/// [`score_at_least`] of the quad with `m` at a given place, bit for bit, from the same
/// operations on the same values; the search asks it of every candidate place.
#[derive(Clone, Copy, Debug)]
pub struct MovingQuad {
    pts: [DVec2; 4],
    m: usize,
    /// Edges m+1 and m+2 (edge k runs from corner k to k+1), squared and plain lengths.
    e: [DVec2; 2],
    len2: [f64; 2],
    len: [f64; 2],
    /// Corner m+2: not convex by the clear margin, its dot product's signed square (as
    /// magnitude), the squared lengths' product, its cosine.
    far_flat: bool,
    far_s: f64,
    far_p: f64,
    far_c: f64,
    /// The length of the diagonal between corners m+1 and m+3.
    diag: f64,
}

impl MovingQuad {
    pub fn new(pts: &[DVec2; 4], m: usize) -> MovingQuad {
        let (m1, m2, m3) = ((m + 1) % 4, (m + 2) % 4, (m + 3) % 4);
        let e = [pts[m2] - pts[m1], pts[m3] - pts[m2]];
        let len2 = [e[0].length_squared(), e[1].length_squared()];
        let len = [len2[0].sqrt(), len2[1].sqrt()];
        let (a, b) = (e[0], e[1]);
        let dot = -a.dot(b);
        MovingQuad {
            pts: *pts,
            m,
            e,
            len2,
            len,
            far_flat: a.perp_dot(b) <= 1e-12 * len2[0].max(len2[1]),
            far_s: signed_square(dot).abs(),
            far_p: len2[0] * len2[1],
            far_c: dot / (len[0] * len[1]),
            diag: if m % 2 == 0 {
                pts[1].distance(pts[3])
            } else {
                pts[0].distance(pts[2])
            },
        }
    }

    /// [`score_at_least`] of the quad with corner `m` at `p`.
    #[inline(always)]
    pub fn score_at_least(&self, p: DVec2, eg: f64, level: &Level) -> Option<f64> {
        // The moving corner a constant inside, so the corner indices need no arithmetic.
        match self.m {
            0 => self.score_at_least_at::<0>(p, eg, level),
            1 => self.score_at_least_at::<1>(p, eg, level),
            2 => self.score_at_least_at::<2>(p, eg, level),
            _ => self.score_at_least_at::<3>(p, eg, level),
        }
    }

    #[inline(always)]
    fn score_at_least_at<const M: usize>(&self, p: DVec2, eg: f64, level: &Level) -> Option<f64> {
        let (m1, m2, m3) = ((M + 1) % 4, (M + 2) % 4, (M + 3) % 4);
        let mut q = self.pts;
        q[M] = p;
        // Edge k from corner k to k + 1: e[m3] and e[M] move, e[m1] and e[m2] are fixed.
        let (in_e, out_e) = (p - q[m3], q[m1] - p);
        let (in_l2, out_l2) = (in_e.length_squared(), out_e.length_squared());
        let (fa, fb) = (self.e[0], self.e[1]);
        let (fla, flb) = (self.len2[0], self.len2[1]);
        // Corners M, M + 1 and M + 3 (= M - 1), each between its incoming and outgoing
        // edge, as score_at_least_n judges them; corner M + 2 is fixed.
        let flat = |a: DVec2, b: DVec2, la: f64, lb: f64| a.perp_dot(b) <= 1e-12 * la.max(lb);
        // Some(-1) for any corner not convex by the margin, whatever the others; else None
        // if any corner's cosine crosses the level's.
        if flat(in_e, out_e, in_l2, out_l2)
            || flat(out_e, fa, out_l2, fla)
            || self.far_flat
            || flat(fb, in_e, flb, in_l2)
        {
            return Some(-1.0);
        }
        let dot = [-in_e.dot(out_e), -out_e.dot(fa), -fb.dot(in_e)];
        let crosses = |d: f64, pp: f64| signed_square(d).abs() > level.quad * pp;
        if level.t > 1.0
            || crosses(dot[0], in_l2 * out_l2)
            || crosses(dot[1], out_l2 * fla)
            || self.far_s > level.quad * self.far_p
            || crosses(dot[2], flb * in_l2)
        {
            return None;
        }
        let (in_len, out_len) = (in_l2.sqrt(), out_l2.sqrt());
        let mut len = [0.0; 4];
        (len[m3], len[M], len[m1], len[m2]) = (in_len, out_len, self.len[0], self.len[1]);
        let longest = len.iter().cloned().fold(0.0, f64::max);
        let (d02, d13) = if M % 2 == 0 {
            (q[0].distance(q[2]), self.diag)
        } else {
            (self.diag, q[1].distance(q[3]))
        };
        let l = area(&q) / d02.max(d13) / eg;
        let (size_term, edge_term) = terms(l, longest, eg);
        if size_term < level.t || edge_term < level.t {
            return None;
        }
        let mut cmin = self.far_c;
        let mut cmax = self.far_c;
        for c in [
            dot[0] / (in_len * out_len),
            dot[1] / (out_len * self.len[0]),
            dot[2] / (self.len[1] * in_len),
        ] {
            cmin = cmin.min(c);
            cmax = cmax.max(c);
        }
        Some(least_term(4, cmin, cmax, size_term, edge_term))
    }
}

/// What [`screen_score`] found about an element's [`score`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Screened {
    /// Surely below the high level (convex by a clear margin).
    Below,
    /// Surely at or above the high level, and surely below the low level or surely not.
    AtLeast { below_low: bool },
    /// Exactly the value [`score`] returns, bit for bit.
    Exact(f64),
}

/// Places an element's [`score`] against two levels, `hi` at or above `lo`, at the cost of
/// squared lengths and cosines where it can: `Below` if surely below `hi`, `AtLeast` if
/// surely at or above `hi` and surely on one side of `lo`; otherwise the exact score.
/// Searches need an exact score only where it can decide: an element that is neither
/// below the star's worst (`hi`) nor undecided at the fail level (`lo`) changes neither
/// which candidate fails nor how many elements fail.
// Inlined into each caller: smoothing's compass search calls it for every element it
// judges, and the valence cleanup's calls left it a call of its own there (rotor_face147
// 28.6 -> 31.8 M instructions in the compass search).
#[inline(always)]
pub fn screen_score(pts: &[DVec2], eg: f64, hi: &Level, lo: &Level) -> Screened {
    if let Ok(q) = <&[DVec2; 4]>::try_from(pts) {
        screen_n(q, eg, hi, lo)
    } else if let Ok(t) = <&[DVec2; 3]>::try_from(pts) {
        screen_n(t, eg, hi, lo)
    } else {
        Screened::Exact(-1.0)
    }
}

#[inline(always)]
fn screen_n<const N: usize>(pts: &[DVec2; N], eg: f64, hi: &Level, lo: &Level) -> Screened {
    let mut e = [DVec2::ZERO; N];
    let mut len2 = [0.0; N];
    for k in 0..N {
        e[k] = pts[(k + 1) % N] - pts[k];
        len2[k] = e[k].length_squared();
    }
    let levels = [hi, lo];
    let mut below = levels.map(|l| l.t > 1.0);
    let mut at_least = [true; 2];
    for k in 0..N {
        let (a, b) = (e[(k + N - 1) % N], e[k]);
        let (la, lb) = (len2[(k + N - 1) % N], len2[k]);
        if a.perp_dot(b) <= 1e-12 * la.max(lb) {
            // Not convex by a clear margin: the exact score says how (-1).
            return Screened::Exact(score_n(pts, eg));
        }
        let (s, p) = (signed_square(-a.dot(b)), la * lb);
        for (j, level) in levels.iter().enumerate() {
            if N == 4 {
                below[j] |= s.abs() > level.quad * p;
                at_least[j] &= s.abs() < level.quad_ok * p;
            } else {
                below[j] |= s > level.tri_sharp * p || s < level.tri_wide * p;
                at_least[j] &= s < level.tri_sharp_ok * p && s > level.tri_wide_ok * p;
            }
        }
    }
    if !below[0] {
        // The size terms from squared lengths: L = A / longest diagonal (quad) or
        // 2 A / longest edge (triangle), with A > 0 for a convex element, so L >= x Eg
        // <=> num^2 >= x^2 Eg^2 den2 where x > 0.
        let longest2 = len2.iter().cloned().fold(0.0, f64::max);
        let a = area(pts);
        let (num, den2) = if N == 4 {
            let d2 = pts[0]
                .distance_squared(pts[2])
                .max(pts[1].distance_squared(pts[3]));
            (a, d2)
        } else {
            (2.0 * a, longest2)
        };
        let (num2, eg2) = (num * num, eg * eg);
        for (j, level) in levels.iter().enumerate() {
            let (lb, lo_ok) = (level.size_below, level.size_ok);
            below[j] |= lb > 0.0 && num2 < lb * lb * eg2 * den2;
            below[j] |=
                level.edge_below <= 0.0 || longest2 > level.edge_below * level.edge_below * eg2;
            at_least[j] &= lo_ok <= 0.0 || num2 >= lo_ok * lo_ok * eg2 * den2;
            at_least[j] &= level.edge_ok > 0.0 && longest2 <= level.edge_ok * level.edge_ok * eg2;
        }
    }
    if below[0] {
        return Screened::Below;
    }
    if at_least[0] && (at_least[1] || below[1]) {
        return Screened::AtLeast {
            below_low: below[1],
        };
    }
    Screened::Exact(score_n(pts, eg))
}

/// An element (3 or 4 corners) of which only corner `m` moves, with what the other
/// corners fix worked out once, for [`MovingElement::screen`]: [`screen_score`] of the
/// element with `m` at a given place, bit for bit, from the same operations on the same
/// values. Smoothing's compass search screens every star element at every place it tries
/// (eight directions, four step lengths), and the fixed edges, the corner between them
/// and the diagonal that misses `m` were worked out again at each.
#[derive(Clone, Copy, Debug)]
pub struct MovingElement {
    pts: [DVec2; 4],
    n: usize,
    m: usize,
    /// Edge m+1 (from corner m+1 to m+2) and, for a quad, edge m+2, with their squared
    /// lengths: the edges that do not end at `m`.
    fe: [DVec2; 2],
    fl2: [f64; 2],
    /// A quad's corner m+2, between the fixed edges: not convex by the clear margin, its
    /// dot product's signed square and the squared lengths' product, as `screen_n` finds
    /// them.
    far_flat: bool,
    far_s: f64,
    far_p: f64,
    /// A quad's squared diagonal between corners m+1 and m+3.
    diag2: f64,
    /// For [`MovingElement::score`]: the fixed edges' lengths, the cosine at a quad's
    /// corner m+2 and its diagonal's length, as `score_n` finds them.
    fl: [f64; 2],
    far_c: f64,
    diag: f64,
}

impl MovingElement {
    /// The element of the first `n` points of `pts` (3 or 4), corner `m` moving.
    pub fn new(pts: &[DVec2; 4], n: usize, m: usize) -> MovingElement {
        assert!((n == 3 || n == 4) && m < n, "{n} corners, moving {m}");
        let (m1, m2, m3) = ((m + 1) % n, (m + 2) % n, (m + n - 1) % n);
        let fe0 = pts[m2] - pts[m1];
        let fe1 = if n == 4 {
            pts[m3] - pts[m2]
        } else {
            DVec2::ZERO
        };
        let fl2 = [fe0.length_squared(), fe1.length_squared()];
        // `length` is the square root of `length_squared`, `distance` that of
        // `distance_squared`: the values `score_n` computes, bit for bit.
        let fl = [fl2[0].sqrt(), fl2[1].sqrt()];
        let diag2 = if m % 2 == 0 {
            pts[1].distance_squared(pts[3])
        } else {
            pts[0].distance_squared(pts[2])
        };
        MovingElement {
            pts: *pts,
            n,
            m,
            fe: [fe0, fe1],
            fl2,
            far_flat: fe0.perp_dot(fe1) <= 1e-12 * fl2[0].max(fl2[1]),
            far_s: signed_square(-fe0.dot(fe1)),
            far_p: fl2[0] * fl2[1],
            diag2,
            fl,
            far_c: -fe0.dot(fe1) / (fl[0] * fl[1]),
            diag: diag2.sqrt(),
        }
    }

    /// [`score`] of the element with corner `m` at `x`, bit for bit.
    #[inline(always)]
    pub fn score(&self, x: DVec2, eg: f64) -> f64 {
        match (self.n, self.m) {
            (4, 0) => self.score_at::<4, 0>(x, eg),
            (4, 1) => self.score_at::<4, 1>(x, eg),
            (4, 2) => self.score_at::<4, 2>(x, eg),
            (4, _) => self.score_at::<4, 3>(x, eg),
            (_, 0) => self.score_at::<3, 0>(x, eg),
            (_, 1) => self.score_at::<3, 1>(x, eg),
            _ => self.score_at::<3, 2>(x, eg),
        }
    }

    /// `score_n` with the fixed parts taken from `self`, as [`Self::screen_at`] does.
    #[inline(always)]
    fn score_at<const N: usize, const M: usize>(&self, x: DVec2, eg: f64) -> f64 {
        let (m1, m2) = ((M + 1) % N, (M + 2) % N);
        let mut q = [DVec2::ZERO; N];
        q.copy_from_slice(&self.pts[..N]);
        q[M] = x;
        let mut e = [DVec2::ZERO; N];
        let mut len2 = [0.0; N];
        let mut len = [0.0; N];
        for k in 0..N {
            if k == m1 {
                (e[k], len2[k], len[k]) = (self.fe[0], self.fl2[0], self.fl[0]);
            } else if N == 4 && k == m2 {
                (e[k], len2[k], len[k]) = (self.fe[1], self.fl2[1], self.fl[1]);
            } else {
                e[k] = q[(k + 1) % N] - q[k];
                len2[k] = e[k].length_squared();
                len[k] = len2[k].sqrt();
            }
        }
        let mut cmin = f64::INFINITY;
        let mut cmax = f64::NEG_INFINITY;
        for k in 0..N {
            let c = if N == 4 && k == m2 {
                if self.far_flat {
                    return -1.0;
                }
                self.far_c
            } else {
                let (a, b) = (e[(k + N - 1) % N], e[k]);
                if a.perp_dot(b) <= 1e-12 * len2[(k + N - 1) % N].max(len2[k]) {
                    return -1.0;
                }
                -a.dot(b) / (len[(k + N - 1) % N] * len[k])
            };
            cmin = cmin.min(c);
            cmax = cmax.max(c);
        }
        // `size_terms` with the fixed diagonal.
        let longest = len.iter().cloned().fold(0.0, f64::max);
        let a = area(&q);
        let l = if N == 4 {
            let (d02, d13) = if M % 2 == 0 {
                (q[0].distance(q[2]), self.diag)
            } else {
                (self.diag, q[1].distance(q[3]))
            };
            a / d02.max(d13)
        } else {
            2.0 * a / longest
        } / eg;
        let (size_term, edge_term) = terms(l, longest, eg);
        least_term(N, cmin, cmax, size_term, edge_term)
    }

    /// The corner points with corner `m` at `x`, and their count.
    #[inline(always)]
    pub fn with(&self, x: DVec2) -> ([DVec2; 4], usize) {
        let mut p = self.pts;
        p[self.m] = x;
        (p, self.n)
    }

    /// [`screen_score`] of the element with corner `m` at `x`, `hi` and `lo` as there;
    /// with a `size_limit_sq`, first `Below` if the element's area is not positive or its
    /// eq. 17 length's square, from its area and squared diagonals (quad) or sides
    /// (triangle), is below `size_limit_sq` Eg^2-scaled as the caller made it: the
    /// operations of smoothing's `size_surely_below`, on the same values.
    #[inline(always)]
    pub fn screen(
        &self,
        x: DVec2,
        eg: f64,
        hi: &Level,
        lo: &Level,
        size_limit_sq: Option<f64>,
    ) -> Screened {
        // The corner count and the moving corner constants inside, so the corner indices
        // need no arithmetic and the fixed parts are chosen at compile time.
        match (self.n, self.m) {
            (4, 0) => self.screen_at::<4, 0>(x, eg, hi, lo, size_limit_sq),
            (4, 1) => self.screen_at::<4, 1>(x, eg, hi, lo, size_limit_sq),
            (4, 2) => self.screen_at::<4, 2>(x, eg, hi, lo, size_limit_sq),
            (4, _) => self.screen_at::<4, 3>(x, eg, hi, lo, size_limit_sq),
            (_, 0) => self.screen_at::<3, 0>(x, eg, hi, lo, size_limit_sq),
            (_, 1) => self.screen_at::<3, 1>(x, eg, hi, lo, size_limit_sq),
            _ => self.screen_at::<3, 2>(x, eg, hi, lo, size_limit_sq),
        }
    }

    /// `screen_n` with the fixed parts taken from `self`: the same expressions in the same
    /// order wherever a value is computed, so the same bits.
    #[inline(always)]
    fn screen_at<const N: usize, const M: usize>(
        &self,
        x: DVec2,
        eg: f64,
        hi: &Level,
        lo: &Level,
        size_limit_sq: Option<f64>,
    ) -> Screened {
        let (m1, m2) = ((M + 1) % N, (M + 2) % N);
        let mut q = [DVec2::ZERO; N];
        q.copy_from_slice(&self.pts[..N]);
        q[M] = x;
        let mut e = [DVec2::ZERO; N];
        let mut len2 = [0.0; N];
        for k in 0..N {
            if k == m1 {
                (e[k], len2[k]) = (self.fe[0], self.fl2[0]);
            } else if N == 4 && k == m2 {
                (e[k], len2[k]) = (self.fe[1], self.fl2[1]);
            } else {
                e[k] = q[(k + 1) % N] - q[k];
                len2[k] = e[k].length_squared();
            }
        }
        // The area and the squared denominator of the eq. 17 length, which both the size
        // limit and `screen_n`'s size terms use.
        let longest2 = len2.iter().cloned().fold(0.0, f64::max);
        let a = area(&q);
        let (num, den2) = if N == 4 {
            let (d02, d13) = if M % 2 == 0 {
                (q[0].distance_squared(q[2]), self.diag2)
            } else {
                (self.diag2, q[1].distance_squared(q[3]))
            };
            (a, d02.max(d13))
        } else {
            (2.0 * a, longest2)
        };
        if let Some(limit) = size_limit_sq {
            if a <= 0.0 || num * num < limit * den2 {
                return Screened::Below;
            }
        }
        // `screen_n`'s answer, its tests in an order that stops sooner: a corner not convex
        // by the margin makes it `Exact(-1)` whatever the rest, so every corner is tested
        // for that first; then the high level alone (`Below` as soon as a test finds the
        // element surely below it, `Exact` if it is not surely at or above it); the low
        // level only for an element surely at or above the high one. Each flag is the same
        // OR or AND of the same comparisons as there, so the same answer.
        let mut sp = [(0.0, 0.0); N];
        for k in 0..N {
            sp[k] = if N == 4 && k == m2 {
                if self.far_flat {
                    return Screened::Exact(-1.0);
                }
                (self.far_s, self.far_p)
            } else {
                let (a, b) = (e[(k + N - 1) % N], e[k]);
                let (la, lb) = (len2[(k + N - 1) % N], len2[k]);
                if a.perp_dot(b) <= 1e-12 * la.max(lb) {
                    // `score_n` finds the same corner not convex.
                    return Screened::Exact(-1.0);
                }
                (signed_square(-a.dot(b)), la * lb)
            };
        }
        // The corner tests and the size tests at `level`: surely below, surely at or above.
        let corners_at = |level: &Level| {
            let mut below = level.t > 1.0;
            let mut at_least = true;
            for &(s, p) in &sp {
                if N == 4 {
                    below |= s.abs() > level.quad * p;
                    at_least &= s.abs() < level.quad_ok * p;
                } else {
                    below |= s > level.tri_sharp * p || s < level.tri_wide * p;
                    at_least &= s < level.tri_sharp_ok * p && s > level.tri_wide_ok * p;
                }
            }
            (below, at_least)
        };
        let (num2, eg2) = (num * num, eg * eg);
        let sizes_at = |level: &Level, (mut below, mut at_least): (bool, bool)| {
            let (lb, lo_ok) = (level.size_below, level.size_ok);
            below |= lb > 0.0 && num2 < lb * lb * eg2 * den2;
            below |=
                level.edge_below <= 0.0 || longest2 > level.edge_below * level.edge_below * eg2;
            at_least &= lo_ok <= 0.0 || num2 >= lo_ok * lo_ok * eg2 * den2;
            at_least &= level.edge_ok > 0.0 && longest2 <= level.edge_ok * level.edge_ok * eg2;
            (below, at_least)
        };
        let (below_hi, at_least_hi) = corners_at(hi);
        if below_hi {
            return Screened::Below;
        }
        let (below_hi, at_least_hi) = sizes_at(hi, (below_hi, at_least_hi));
        if below_hi {
            return Screened::Below;
        }
        if at_least_hi {
            let (below_lo, at_least_lo) = sizes_at(lo, corners_at(lo));
            if at_least_lo || below_lo {
                return Screened::AtLeast {
                    below_low: below_lo,
                };
            }
        }
        Screened::Exact(self.score_at::<N, M>(x, eg))
    }
}

/// `angle_term(n, cmin, cmax).min(size_term).min(edge_term)`, bit for bit, without the
/// inverse trigonometric calls where [`angle_term_floor`] shows the angle term above the
/// smaller size term: then the minimum is that term whatever the angle term's exact value.
/// Elements a little smaller or longer than Eg, and the loop elements the compass searches
/// judge, have their score set by a size term.
#[inline(always)]
fn least_term(n: usize, cmin: f64, cmax: f64, size_term: f64, edge_term: f64) -> f64 {
    let size = size_term.min(edge_term);
    if angle_term_floor(n, cmin, cmax) > size {
        size
    } else {
        angle_term(n, cmin, cmax).min(size_term).min(edge_term)
    }
}

/// The Taylor coefficients of asin x (x^1, x^3, x^5, x^7) and a bound on what the rest adds
/// for x in [0, 1]: every coefficient is positive and together they sum to pi/2, so the
/// rest is at most x^9 (pi/2 - the four), 0.284486802985..., rounded up.
const ASIN_HEAD: [f64; 4] = [1.0, 1.0 / 6.0, 3.0 / 40.0, 5.0 / 112.0];
const ASIN_REST: f64 = 0.284_486_803;

/// An upper bound on asin x for x in [0, 1], up to rounding in the last unit (within 0.02
/// at x = 0.76, 0.031 at x = 0.8, exact at 0 and 1).
#[inline(always)]
fn asin_above(x: f64) -> f64 {
    let x2 = x * x;
    let tail = ASIN_HEAD[1] + x2 * (ASIN_HEAD[2] + x2 * (ASIN_HEAD[3] + x2 * ASIN_REST));
    x * (ASIN_HEAD[0] + x2 * tail)
}

/// Slack below [`angle_term_floor`]'s bound: far above the rounding of the bound and of
/// [`angle_term`] (a few units in 1e-16).
const FLOOR_SLACK: f64 = 1e-9;

/// A value [`angle_term`] surely exceeds (or equals): the same expression with asin bounded
/// by [`asin_above`] (acos x = 90 degrees - asin x), less [`FLOOR_SLACK`]. No inverse
/// trigonometric call.
#[inline(always)]
fn angle_term_floor(n: usize, cmin: f64, cmax: f64) -> f64 {
    let to_deg = 180.0 / std::f64::consts::PI;
    if n == 4 {
        // asin is odd and at most its argument below 0, so the bound at max(m, 0) holds.
        let m = cmax.max(-cmin).clamp(0.0, 1.0);
        1.0 - asin_above(m) * to_deg / 90.0 - FLOOR_SLACK
    } else {
        // asin x <= x below 0 (and >= x above), so the sharpest corner is at least and the
        // widest at most what the bounds give.
        let (sharp, wide) = (cmax.clamp(-1.0, 1.0), cmin.clamp(-1.0, 1.0));
        let asin_hi = if sharp >= 0.0 {
            asin_above(sharp)
        } else {
            sharp
        };
        let asin_lo = if wide >= 0.0 {
            wide
        } else {
            -asin_above(-wide)
        };
        let lo = 90.0 - asin_hi * to_deg;
        let hi = 90.0 - asin_lo * to_deg;
        (1.0 - (60.0 - lo).max(0.0) / 60.0).min(1.0 - (hi - 60.0).max(0.0) / 120.0) - FLOOR_SLACK
    }
}

/// The angle term of [`score`] from the extreme corner cosines.
fn angle_term(n: usize, cmin: f64, cmax: f64) -> f64 {
    if n == 4 {
        // The corner furthest from 90 degrees has the largest |cos|.
        let m = cmax.max(-cmin).min(1.0);
        1.0 - m.asin().to_degrees() / 90.0
    } else {
        let lo = cmax.clamp(-1.0, 1.0).acos().to_degrees();
        let hi = cmin.clamp(-1.0, 1.0).acos().to_degrees();
        (1.0 - (60.0 - lo).max(0.0) / 60.0).min(1.0 - (hi - 60.0).max(0.0) / 120.0)
    }
}

/// The angle term of [`score`] alone: 1 for right-angled quads and equilateral triangles,
/// 1/3 at the Table I angle limits.
pub fn angle_score(pts: &[DVec2]) -> f64 {
    let mut ang = [0.0; 4];
    let n = corner_angles_deg(pts, &mut ang);
    if n == 4 {
        ang.iter()
            .map(|a| 1.0 - (a - 90.0).abs() / 90.0)
            .fold(1.0, f64::min)
    } else {
        // Triangle: 20 and 140 degrees both map to 1/3 (60 - 20 = 40 = 2/3 of 60; 140 is
        // further from 60, so the upper side is scaled by its own span).
        ang[..3]
            .iter()
            .map(|&a| {
                if a < 60.0 {
                    1.0 - (60.0 - a) / 60.0
                } else {
                    1.0 - (a - 60.0) / 120.0
                }
            })
            .fold(1.0, f64::min)
    }
}

/// [`angle_score`], bit for bit, with one inverse trigonometric call per quad where its
/// corners' cosines single out the worst one: a quad's score is that of its corner with
/// the largest |cos| (furthest from 90 degrees), so only corners within [`CORNER_COS_SLACK`]
/// of the largest |cos| are measured. The slack is far above the rounding of the cosine
/// and of the angle, so every corner left out scores clearly above the minimum taken.
/// Triangles (and quads with a side too short or too long for the cosine to carry its
/// usual rounding) take [`angle_score`].
pub fn angle_score_quick(pts: &[DVec2]) -> f64 {
    let [p0, p1, p2, p3] = match *pts {
        [a, b, c, d] => [a, b, c, d],
        _ => return angle_score(pts),
    };
    let q = [p0, p1, p2, p3];
    let mut cos = [0.0f64; 4];
    for k in 0..4 {
        let a = q[(k + 3) % 4] - q[k];
        let b = q[(k + 1) % 4] - q[k];
        let ll = a.length_squared() * b.length_squared();
        if !ll.is_normal() {
            return angle_score(pts);
        }
        cos[k] = (a.dot(b) / ll.sqrt()).abs();
    }
    let m = cos.iter().fold(0.0f64, |m, &c| m.max(c));
    let mut score = 1.0f64;
    for k in 0..4 {
        if cos[k] >= m - CORNER_COS_SLACK {
            // The angle exactly as corner_angles_deg computes it, the score as angle_score.
            let a = q[(k + 3) % 4] - q[k];
            let b = q[(k + 1) % 4] - q[k];
            let deg = a.perp_dot(b).abs().atan2(a.dot(b)).to_degrees();
            score = score.min(1.0 - (deg - 90.0).abs() / 90.0);
        }
    }
    score
}

/// Deviation in degrees, in [0, 45], of a direction from a cross at `cross_angle` (radians):
/// the angle between the line and the nearest arm of the cross.
pub fn cross_deviation_deg(dir: DVec2, cross_angle: f64) -> f64 {
    let q = std::f64::consts::FRAC_PI_2;
    let a = dir.y.atan2(dir.x) - cross_angle;
    let r = a.rem_euclid(q);
    r.min(q - r).to_degrees()
}

/// `a.rem_euclid(FRAC_PI_2)` bit for bit, without the `fmod` call for |a| below 3 pi / 2
/// (every angle [`cross_deviation_deg`] reduces: an `atan2` less a cross angle in
/// [0, pi/2)). `fmod` is exact: |a| less the largest whole number of quarter turns, with
/// the sign of a. Below three quarter turns that is |a|, |a| - q or |a| - 2q, and each
/// subtraction is exact where it is taken (Sterbenz: q/2 <= |a| <= 2q, and pi/2 <= |a| <= 2 pi
/// for 2q = pi, a double), so the same remainder comes out; elsewhere (larger, infinite or
/// NaN) the library call decides. Recombination reduces four per candidate quad.
#[inline]
pub fn rem_quarter_turn(a: f64) -> f64 {
    const Q: f64 = std::f64::consts::FRAC_PI_2;
    const HALF: f64 = std::f64::consts::PI; // 2 Q exactly
    let m = a.abs();
    let r = if m < Q {
        m
    } else {
        let d = m - Q;
        if d < Q {
            d
        } else {
            let d2 = m - HALF;
            if m <= 2.0 * HALF && d2 < Q {
                d2
            } else {
                return a.rem_euclid(Q);
            }
        }
    };
    // The remainder takes the sign of a (-0.0 for a = -q, as fmod gives), then
    // rem_euclid's own step.
    let f = r.copysign(a);
    if f < 0.0 {
        f + Q
    } else {
        f
    }
}

/// [`cross_deviation_deg`] bit for bit, its reduction by [`rem_quarter_turn`].
#[inline]
pub fn cross_deviation_deg_quick(dir: DVec2, cross_angle: f64) -> f64 {
    let q = std::f64::consts::FRAC_PI_2;
    let a = dir.y.atan2(dir.x) - cross_angle;
    let r = rem_quarter_turn(a);
    r.min(q - r).to_degrees()
}

/// Whether every corner of the quad `q` (node ids, corners `pts`) that smoothing can never
/// change, because the corner node and both its neighbours are frozen (ids below
/// `frozen`), lies within the Table I quad angle limits. Such a corner (two loop segments
/// folded into one quad side, at ~180 degrees) would fail for good.
pub fn frozen_corners_ok(q: &[u32; 4], pts: &[DVec2; 4], frozen: usize) -> bool {
    // Most quads have no such corner: the angles (four inverse trigonometric calls) only
    // for those that do. Recombination and cleanup ask this of every candidate quad.
    let fixed = |k: usize| {
        [q[(k + 3) % 4], q[k], q[(k + 1) % 4]]
            .iter()
            .all(|&n| (n as usize) < frozen)
    };
    if !(0..4).any(fixed) {
        return true;
    }
    (0..4).all(|k| {
        !fixed(k)
            || corner_within(
                pts[(k + 3) % 4],
                pts[k],
                pts[(k + 1) % 4],
                super::limits::QUAD_ANGLES_DEG,
                QUAD_LIMIT_COS,
            )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn unit_square_measures() {
        let q = [p(0., 0.), p(1., 0.), p(1., 1.), p(0., 1.)];
        let mut a = [0.0; 4];
        corner_angles_deg(&q, &mut a);
        assert!(a.iter().all(|x| (x - 90.0).abs() < 1e-12));
        assert!((min_length(&q) - 1.0 / 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(max_edge(&q), 1.0);
        assert!(is_convex(&q));
        // Eg = 1: the square's eq. 17 length is 0.707 Eg, above 0.7 Eg, so the size term
        // does not limit it.
        assert!((score(&q, 1.0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn fail_levels_score_one_third() {
        // A rhombus with 30 degree corners.
        let s = 30f64.to_radians();
        let q = [
            p(0., 0.),
            p(1., 0.),
            p(1. + s.cos(), s.sin()),
            p(s.cos(), s.sin()),
        ];
        assert!((angle_score(&q) - 1.0 / 3.0).abs() < 1e-9);
        // Eg = 1: min_length 0.5 / 1.932 = 0.259 Eg fails, and the score says so.
        assert!(score(&q, 1.0) < 0.0);
        // An equilateral triangle of side Eg is ideal; a reversed one is inverted.
        let t = [p(0., 0.), p(1., 0.), p(0.5, 0.75f64.sqrt())];
        assert!((score(&t, 1.0) - 1.0).abs() < 1e-9);
        let r = [t[0], t[2], t[1]];
        assert_eq!(score(&r, 1.0), -1.0);
    }

    /// The composition `score` stands for.
    fn score_reference(pts: &[DVec2], eg: f64) -> f64 {
        if !is_convex(pts) {
            return -1.0;
        }
        let l = min_length(pts) / eg;
        let size_term = (1.0 / 3.0 + (l - 0.5) / 0.2 * (2.0 / 3.0)).min(1.0);
        let m = max_edge(pts) / eg;
        let edge_term = (1.0 / 3.0 + (1.5 - m) / 0.3 * (2.0 / 3.0)).min(1.0);
        angle_score(pts).min(size_term).min(edge_term)
    }

    #[test]
    fn fast_score_equals_its_definition() {
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for i in 0..2000 {
            let n = if i % 3 == 0 { 3 } else { 4 };
            let base = [p(0., 0.), p(1., 0.), p(1., 1.), p(0., 1.)];
            let pts: Vec<DVec2> = (0..n)
                .map(|k| {
                    let b = if n == 3 {
                        [p(0., 0.), p(1., 0.), p(0.5, 0.9)][k]
                    } else {
                        base[k]
                    };
                    b + 0.6 * DVec2::new(rnd() - 0.5, rnd() - 0.5)
                })
                .collect();
            let eg = 0.5 + rnd();
            let (a, b) = (score(&pts, eg), score_reference(&pts, eg));
            assert!((a - b).abs() < 1e-9, "{pts:?}: {a} vs {b}");
        }
    }

    /// Uniform numbers in [0, 1) from a linear congruential generator seeded with `seed`.
    fn lcg(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// A triangle (every third `i`) or quad with each corner moved up to 0.3 from a unit
    /// shape, and an Eg in [0.5, 1.5): the screens' random cases.
    fn jittered_element(i: usize, rnd: &mut impl FnMut() -> f64) -> (Vec<DVec2>, f64) {
        let base: &[DVec2] = if i % 3 == 0 {
            &[p(0., 0.), p(1., 0.), p(0.5, 0.9)]
        } else {
            &[p(0., 0.), p(1., 0.), p(1., 1.), p(0., 1.)]
        };
        let pts = base
            .iter()
            .map(|&b| b + 0.6 * DVec2::new(rnd() - 0.5, rnd() - 0.5))
            .collect();
        (pts, 0.5 + rnd())
    }

    #[test]
    fn a_moving_quad_scores_as_score_at_least_bit_for_bit() {
        // Random quads, moving corners, places (some far enough to fold the quad) and
        // levels: the same answer, None or the same bits; every branch taken.
        let mut rnd = lcg(5);
        let (mut none, mut folded, mut exact) = (0, 0, 0);
        for i in 0..20_000 {
            let (pts, eg) = jittered_element(3 * i + 1, &mut rnd);
            let q: [DVec2; 4] = pts[..].try_into().unwrap();
            let m = i % 4;
            let mq = MovingQuad::new(&q, m);
            let level = Level::new(-0.9 + 2.0 * rnd());
            for _ in 0..4 {
                let reach = if rnd() < 0.2 { 1.5 } else { 0.3 };
                let p = q[m] + reach * DVec2::new(rnd() - 0.5, rnd() - 0.5);
                let mut moved = q;
                moved[m] = p;
                let want = score_at_least(&moved, eg, &level);
                let got = mq.score_at_least(p, eg, &level);
                assert_eq!(
                    want.map(f64::to_bits),
                    got.map(f64::to_bits),
                    "{moved:?} corner {m} level {}",
                    level.t()
                );
                match want {
                    None => none += 1,
                    Some(x) if x == -1.0 => folded += 1,
                    Some(_) => exact += 1,
                }
            }
        }
        assert!(
            none > 5000 && folded > 1000 && exact > 5000,
            "{none} none, {folded} folded, {exact} exact"
        );
    }

    #[test]
    fn a_fixed_corner_refuses_only_quads_the_exact_score_refuses() {
        // Random quads and levels: where one corner alone refuses, no place of the corner
        // across from it gives a score above the level (by the exact score, and
        // score_at_least agrees), and the refusal is not rare.
        let mut rnd = lcg(11);
        let (mut refused, mut kept) = (0, 0);
        for i in 0..6000 {
            let (pts, eg) = jittered_element(3 * i + 1, &mut rnd);
            let q: [DVec2; 4] = pts[..].try_into().unwrap();
            let k = i % 4;
            let level = Level::new(-0.9 + 2.0 * rnd());
            if !FixedCorner::of_quad(&q, k).refuses(&level) {
                kept += 1;
                continue;
            }
            refused += 1;
            for _ in 0..40 {
                let mut m = q;
                m[(k + 2) % 4] += 1.2 * DVec2::new(rnd() - 0.5, rnd() - 0.5);
                let s = score(&m, eg);
                assert!(s <= level.t(), "{m:?} {k}: {s} above {}", level.t());
                match score_at_least(&m, eg, &level) {
                    None => {}
                    Some(x) => assert!(x <= level.t() && x.to_bits() == s.to_bits()),
                }
            }
        }
        assert!(
            refused > 500 && kept > 1000,
            "{refused} refused, {kept} kept"
        );
    }

    #[test]
    fn the_asin_bound_is_above_asin_and_close() {
        let n = 200_000;
        for i in 0..=n {
            let x = i as f64 / n as f64;
            let (b, a) = (asin_above(x), x.asin());
            // Up to rounding: near 0 the polynomial and libm's asin may differ in the last
            // unit, far below the FLOOR_SLACK the bound's user subtracts.
            assert!(b >= a * (1.0 - 4.0 * f64::EPSILON), "{x}: {b} < {a}");
            if x <= 0.8 {
                assert!(b - a < 0.031, "{x}: {b} vs {a}");
            }
        }
    }

    #[test]
    fn the_angle_floor_is_below_the_angle_term_and_decides_both_ways() {
        // Extreme cosines of every kind, the quadrant limits and the clamps included.
        let mut rnd = lcg(0x9e37_79b9_7f4a_7c15);
        let (mut skipped, mut total) = (0, 0);
        for i in 0..200_000 {
            let n = if i % 3 == 0 { 3 } else { 4 };
            let (a, b) = (2.2 * rnd() - 1.1, 2.2 * rnd() - 1.1);
            let (cmin, cmax) = (a.min(b), a.max(b));
            let floor = angle_term_floor(n, cmin, cmax);
            let exact = angle_term(n, cmin, cmax);
            assert!(floor <= exact, "{n} {cmin} {cmax}: {floor} > {exact}");
            // The least term is the composition bit for bit, whichever way it goes.
            let (size, edge) = (1.2 * rnd() - 0.1, 1.2 * rnd() - 0.1);
            let least = least_term(n, cmin, cmax, size, edge);
            assert_eq!(least.to_bits(), exact.min(size).min(edge).to_bits());
            total += 1;
            skipped += (floor > size.min(edge)) as usize;
        }
        assert!(
            skipped > total / 10 && skipped < total * 9 / 10,
            "{skipped} of {total}"
        );
    }

    #[test]
    fn the_quadrant_cosine_is_the_library_cosine_well_within_the_slack() {
        let n = 100_000;
        let worst = (0..=n)
            .map(|i| {
                let x = std::f64::consts::FRAC_PI_2 * i as f64 / n as f64;
                (cos_quadrant(x) - x.cos()).abs()
            })
            .fold(0.0, f64::max);
        assert!(worst < 1e-15, "{worst}");
        assert!(worst < COS_SLACK * 1e-5);
    }

    #[test]
    fn a_quad_angle_surely_below_the_level_is_below_it() {
        // Jittered parallelograms from square to far sheared, at four scales, against
        // levels across (0, 1] and outside it: where the screen says below, the angle
        // score is below, and it says so wherever the score is clearly below.
        let mut rnd = lcg(17);
        let (mut fired, mut clear) = (0, 0);
        for i in 0..40_000 {
            let scale = [1e-3, 1.0, 5.0, 1e3][i % 4];
            let skew = 1.2 * rnd();
            let q: [DVec2; 4] = [
                p(0.0, 0.0),
                p(1.0 + 0.3 * (rnd() - 0.5), 0.2 * (rnd() - 0.5)),
                p(1.0 + skew + 0.3 * (rnd() - 0.5), 1.0 + 0.3 * (rnd() - 0.5)),
                p(skew + 0.3 * (rnd() - 0.5), 1.0 + 0.3 * (rnd() - 0.5)),
            ]
            .map(|c| c * scale);
            let t = [0.0f64, 1.0, 1.2, -0.5][i % 7 % 4].max(rnd());
            let level = Level::new(t);
            let s = angle_score_quick(&q);
            let below = level.quad_angle_below(&q);
            if below {
                assert!(s < t, "{q:?} at {t}: {s}");
                fired += 1;
            }
            if t > 0.0 && t <= 1.0 && s < t - 1e-6 {
                assert!(below, "{q:?} at {t}: {s} not screened");
                clear += 1;
            }
        }
        assert!(fired > 5_000 && clear > 5_000, "{fired} {clear}");
        // Sides of no length and levels outside (0, 1] tell nothing.
        let point = [p(2.0, 3.0); 4];
        assert!(!Level::new(0.9).quad_angle_below(&point));
        let sheared = [p(0.0, 0.0), p(1.0, 0.0), p(3.0, 1.0), p(2.0, 1.0)];
        assert!(!Level::new(0.0).quad_angle_below(&sheared));
        assert!(!Level::new(1.5).quad_angle_below(&sheared));
        assert!(Level::new(0.9).quad_angle_below(&sheared));
    }

    #[test]
    fn score_at_least_is_the_score_or_surely_below() {
        let mut rnd = lcg(987654321);
        let (mut missed, mut below) = (0, 0);
        for i in 0..20000 {
            let (pts, eg) = jittered_element(i, &mut rnd);
            let exact = score(&pts, eg);
            // Levels right at the score probe the slack; the others spread over the range.
            let t = match i % 4 {
                0 => exact,
                1 => exact + 1e-12,
                _ => 1.4 * rnd() - 0.2,
            };
            let level = Level::new(t);
            match score_at_least(&pts, eg, &level) {
                Some(x) => {
                    assert_eq!(x.to_bits(), exact.to_bits(), "{pts:?}");
                    missed += (exact < t - 1e-6) as usize;
                }
                None => assert!(exact < t, "{pts:?}: {exact} screened out at {t}"),
            }
            below += (exact < t - 1e-6) as usize;
        }
        // The screen catches every score clearly below its level but for angles within
        // the slack's reach of 0 or 180 degrees.
        assert!(
            below > 5000 && missed * 1000 <= below,
            "{missed} of {below} missed"
        );
    }

    #[test]
    fn screen_score_is_the_score_or_surely_on_its_side() {
        let mut rnd = lcg(55555);
        let mut decided = 0;
        for i in 0..20000 {
            let (pts, eg) = jittered_element(i, &mut rnd);
            let exact = score(&pts, eg);
            // Levels at the score probe the slack; the others spread over [-1.5, 1.2].
            let mut level = || match i % 5 {
                0 => exact,
                1 => exact - 1e-12,
                _ => 2.7 * rnd() - 1.5,
            };
            let (hi, lo) = (Level::new(level()), Level::new(level()));
            match screen_score(&pts, eg, &hi, &lo) {
                Screened::Exact(x) => assert_eq!(x.to_bits(), exact.to_bits(), "{pts:?}"),
                Screened::Below => {
                    assert!(exact < hi.t(), "{pts:?}: {exact} not below {}", hi.t());
                    decided += 1;
                }
                Screened::AtLeast { below_low } => {
                    assert!(
                        exact >= hi.t() && exact > -1.0,
                        "{pts:?}: {exact} vs {}",
                        hi.t()
                    );
                    assert_eq!(exact < lo.t(), below_low, "{pts:?}: {exact} vs {}", lo.t());
                    decided += 1;
                }
            }
        }
        // Measured: 9031 placed without their exact score (the rest are not convex, or
        // at a level within the slack of their score).
        assert!(decided > 8000, "only {decided} of 20000 decided");
    }

    #[test]
    fn corner_limits_decide_as_the_angles_do() {
        // Corners at every angle and near each limit (within a few 1e-9 degrees, where the
        // cosine alone cannot decide), with sides of unequal length and scale, and
        // degenerate corners (a zero side): the answer of the angles themselves, always.
        let mut rnd = lcg(2468);
        let limits = [(30.0, 150.0), (20.0, 140.0), (5.0, 175.0)];
        let mut near = 0;
        for i in 0..40000 {
            let (lo, hi) = limits[i % 3];
            let deg = match i % 4 {
                0 => rnd() * 180.0,
                1 => lo + (rnd() - 0.5) * 1e-8,
                2 => hi + (rnd() - 0.5) * 1e-8,
                _ => [lo, hi][i % 2] + (rnd() - 0.5) * 1e-3,
            };
            let scale = 10f64.powf(rnd() * 8.0 - 4.0);
            let at = p(rnd() - 0.5, rnd() - 0.5) * scale;
            let turn = rnd() * std::f64::consts::TAU;
            let (la, lb) = (scale * (0.1 + rnd()), scale * (0.1 + rnd()));
            let a = DVec2::from_angle(turn) * la;
            let b = DVec2::from_angle(turn + deg.to_radians()) * if i % 97 == 0 { 0.0 } else { lb };
            let (prev, next) = (at + a, at + b);
            let x = (prev - at)
                .perp_dot(next - at)
                .abs()
                .atan2((prev - at).dot(next - at));
            let x = x.to_degrees();
            let limits_cos = (lo.to_radians().cos(), hi.to_radians().cos());
            let within = corner_within(prev, at, next, (lo, hi), limits_cos);
            assert_eq!(
                within,
                x >= lo && x <= hi,
                "{prev} {at} {next}: {x} in {lo}..{hi}"
            );
            near += usize::from((x - lo).abs() < 1e-6 || (x - hi).abs() < 1e-6);
        }
        assert!(near > 10000, "only {near} corners near a limit");
        // Whole elements as the quality gate sees them.
        let sq = [p(0., 0.), p(1., 0.), p(1., 1.), p(0., 1.)];
        assert!(AngleLimits::quad().corners_within(&sq));
        let flat = [p(0., 0.), p(1., -0.05), p(2., 0.), p(1., 1.2)];
        assert!(!AngleLimits::quad().corners_within(&flat));
        let tri = [p(0., 0.), p(1., 0.), p(0.5, 0.8)];
        assert!(AngleLimits::tria().corners_within(&tri));
    }

    #[test]
    fn cross_deviation_is_modulo_90() {
        assert!(cross_deviation_deg(p(1., 0.), 0.0) < 1e-12);
        assert!(cross_deviation_deg(p(0., -1.), 0.0) < 1e-12);
        assert!((cross_deviation_deg(p(1., 1.), 0.0) - 45.0).abs() < 1e-12);
        assert!((cross_deviation_deg(p(1., 0.), 100f64.to_radians()) - 10.0).abs() < 1e-9);
    }

    #[test]
    fn rem_quarter_turn_is_rem_euclid_bit_for_bit() {
        use std::f64::consts::{FRAC_PI_2, PI};
        let same = |a: f64| {
            let (x, y) = (rem_quarter_turn(a), a.rem_euclid(FRAC_PI_2));
            assert!(
                x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
                "{a:e}: {x:e} {y:e}"
            );
        };
        // The branch ends (0, q, 2q, 3q, 2 pi and a few ulps either side), signed zeros,
        // infinities and NaN, then random angles over (-4q, 4q) and far beyond.
        let edges = [0.0, FRAC_PI_2, PI, 1.5 * PI, 2.0 * PI, 3.0 * FRAC_PI_2 + PI];
        for &e in &edges {
            let mut x = e;
            let mut y = e;
            for _ in 0..64 {
                for v in [x, y, -x, -y] {
                    same(v);
                }
                x = x.next_up();
                y = y.next_down();
            }
        }
        for v in [
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE,
            1e300,
        ] {
            same(v);
            same(-v);
        }
        let mut rnd = lcg(97531);
        for i in 0..200_000 {
            let a = (rnd() - 0.5) * if i % 10 == 0 { 1e3 } else { 4.0 * PI };
            same(a);
        }
    }

    #[test]
    fn cross_deviation_quick_is_cross_deviation_bit_for_bit() {
        // Every direction (and the axis ones exactly) against cross angles over [0, pi/2),
        // 0 and just below pi/2 included.
        let mut rnd = lcg(8642);
        let thetas = [0.0, 0.2, 1e-300, std::f64::consts::FRAC_PI_2.next_down()];
        for i in 0..100_000 {
            let d = match i % 5 {
                0 => p(rnd() - 0.5, rnd() - 0.5),
                1 => p(rnd() - 0.5, 0.0),
                2 => p(0.0, rnd() - 0.5),
                3 => p(1.0, if i % 2 == 0 { 1.0 } else { -1.0 }) * (rnd() - 0.5),
                _ => p((rnd() - 0.5) * 1e-200, (rnd() - 0.5) * 1e200),
            };
            let theta = if i % 3 == 0 {
                thetas[i % 4]
            } else {
                rnd() * std::f64::consts::FRAC_PI_2
            };
            let (x, y) = (
                cross_deviation_deg_quick(d, theta),
                cross_deviation_deg(d, theta),
            );
            assert_eq!(x.to_bits(), y.to_bits(), "{d:?} {theta}");
        }
    }

    mod scaled_jacobian {
        use super::super::{is_convex, scaled_jacobian};
        use glam::DVec2;
        use proptest::prelude::*;

        proptest! {
            #[test]
            fn is_the_quality_reports(
                turns in prop::collection::vec(0.0..0.8f64, 3..=4),
                radii in prop::collection::vec(0.5..1.5f64, 4),
                scale in 1e-2..1e2f64,
            ) {
                // A convex quad or triangle, corners in turn round the origin: the plane
                // formula gives what crate::quality measures (Verdict's scaled Jacobian,
                // which eq. 18's M_dist takes).
                let n = turns.len();
                let pts: Vec<DVec2> = (0..n)
                    .map(|k| {
                        let a = std::f64::consts::TAU * (k as f64 + turns[k]) / n as f64;
                        scale * radii[k] * DVec2::new(a.cos(), a.sin())
                    })
                    .collect();
                prop_assume!(is_convex(&pts));
                let flat: Vec<glam::DVec3> = pts.iter().map(|q| q.extend(0.0)).collect();
                let reference = crate::quality::element_metrics(&flat).scaled_jacobian;
                let ours = scaled_jacobian(&pts);
                prop_assert!((ours - reference).abs() < 1e-12, "{:?}: {} vs {}", pts, ours, reference);
            }
        }
    }

    mod fixed_count {
        use super::super::{
            angle_score, angle_score_quick, is_convex, is_convex_n, max_edge, max_edge_n,
        };
        use glam::DVec2;
        use proptest::prelude::*;

        proptest! {
            #[test]
            fn convexity_and_longest_side_are_the_slices(
                xy in prop::collection::vec(-1.0..1.0f64, 8),
                scale in 1e-3..1e3f64,
                repeat in any::<bool>(),
            ) {
                // Any quad (convex or not, a corner repeated) and its first three corners:
                // is_convex_n and max_edge_n give is_convex's and max_edge's bits.
                let mut q: [DVec2; 4] =
                    std::array::from_fn(|k| scale * DVec2::new(xy[2 * k], xy[2 * k + 1]));
                if repeat {
                    q[2] = q[1];
                }
                let t = [q[0], q[1], q[2]];
                prop_assert_eq!(is_convex_n(&q), is_convex(&q));
                prop_assert_eq!(is_convex_n(&t), is_convex(&t));
                prop_assert_eq!(max_edge_n(&q).to_bits(), max_edge(&q).to_bits());
                prop_assert_eq!(max_edge_n(&t).to_bits(), max_edge(&t).to_bits());
            }

            #[test]
            fn angle_score_quick_is_angle_score(
                kind in 0..6usize,
                w in 0.2..1.2f64,
                h in 0.2..1.2f64,
                t in -0.5..0.5f64,
                xy in prop::collection::vec(0.0..1.0f64, 8),
                scale in 1e-3..1e3f64,
                offset in prop::collection::vec(-1e3..1e3f64, 2),
                jitter in prop::collection::vec(-1e-15..1e-15f64, 4),
            ) {
                // Quads with exactly tied corners (rectangles, parallelograms, rhombi,
                // trapezoids), nearly tied ones (an ulp or two of jitter), a nearly
                // degenerate one and any other (convex or not), scaled and moved, and
                // their first three corners: the same bits as angle_score.
                let p = DVec2::new;
                let q = match kind {
                    0 => [p(0.0, 0.0), p(w, 0.0), p(w, h), p(0.0, h)],
                    1 => [p(0.0, 0.0), p(w, 0.0), p(w + t, h), p(t, h)],
                    2 => [p(0.0, -h), p(w, 0.0), p(0.0, h), p(-w, 0.0)],
                    3 => [p(0.0, 0.0), p(w, 0.0), p(w - t.abs() * w, h), p(t.abs() * w, h)],
                    4 => [p(0.0, 0.0), p(w, 0.0), p(w, h), p(w, h + 1e-9 * xy[0])],
                    _ => [
                        p(xy[0], xy[1] - 1.0),
                        p(1.0 + xy[2], xy[3]),
                        p(xy[4], 1.0 + xy[5]),
                        p(xy[6] - 1.0, xy[7]),
                    ],
                };
                let off = p(offset[0], offset[1]);
                let q: [DVec2; 4] =
                    std::array::from_fn(|k| q[k] * (1.0 + jitter[k]) * scale + off);
                prop_assert_eq!(angle_score_quick(&q).to_bits(), angle_score(&q).to_bits());
                let tri = [q[0], q[1], q[2]];
                prop_assert_eq!(angle_score_quick(&tri).to_bits(), angle_score(&tri).to_bits());
            }
        }

        #[test]
        fn angle_score_quick_takes_degenerate_quads_as_angle_score() {
            // A repeated corner, a point, sides whose squares fall below the normal range.
            let p = DVec2::new;
            for q in [
                [p(0.0, 0.0), p(0.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)],
                [p(0.0, 0.0); 4],
                [
                    p(0.0, 0.0),
                    p(1e-170, 0.0),
                    p(1e-170, 1e-170),
                    p(0.0, 1e-170),
                ],
            ] {
                assert_eq!(angle_score_quick(&q).to_bits(), angle_score(&q).to_bits());
            }
        }
    }
}
