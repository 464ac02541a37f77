//! Element shape measures the mesher steers by: corner angles, the eq. 17 characteristic
//! length and a single score that recombination and smoothing maximise. These are the
//! mesher's own working measures in (u, v); the quality report (crate::quality) is what
//! judges the result.

use glam::DVec2;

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

/// Whether every corner turns left by a clear floating-point margin. The invariant checker
/// decides exactly; this is the fast test the mesher uses while it searches.
pub fn is_convex(pts: &[DVec2]) -> bool {
    let n = pts.len();
    (0..n).all(|k| {
        let a = pts[k];
        let b = pts[(k + 1) % n];
        let c = pts[(k + 2) % n];
        let cross = (b - a).perp_dot(c - b);
        cross > 1e-12 * (b - a).length_squared().max((c - b).length_squared())
    })
}

/// Area of a counter-clockwise polygon of 3 or 4 corners.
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
pub fn min_length(pts: &[DVec2]) -> f64 {
    let a = area(pts);
    if pts.len() == 4 {
        let c = pts[0].distance(pts[2]).max(pts[1].distance(pts[3]));
        a / c
    } else {
        2.0 * a / max_edge(pts)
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
    // composition of is_convex, angle_score, min_length and max_edge (tested).
    let n = pts.len();
    let mut e = [DVec2::ZERO; 4];
    let mut len = [0.0; 4];
    for k in 0..n {
        e[k] = pts[(k + 1) % n] - pts[k];
        len[k] = e[k].length();
    }
    let mut cmin = f64::INFINITY;
    let mut cmax = f64::NEG_INFINITY;
    for k in 0..n {
        let (a, b) = (e[(k + n - 1) % n], e[k]);
        let cross = a.perp_dot(b);
        if cross <= 1e-12 * a.length_squared().max(b.length_squared()) {
            return -1.0;
        }
        // Cosine of the interior angle at corner k, between -a and b.
        let c = -a.dot(b) / (len[(k + n - 1) % n] * len[k]);
        cmin = cmin.min(c);
        cmax = cmax.max(c);
    }
    let angle_term = if n == 4 {
        // The corner furthest from 90 degrees has the largest |cos|.
        let m = cmax.max(-cmin).min(1.0);
        1.0 - m.asin().to_degrees() / 90.0
    } else {
        let lo = cmax.clamp(-1.0, 1.0).acos().to_degrees();
        let hi = cmin.clamp(-1.0, 1.0).acos().to_degrees();
        (1.0 - (60.0 - lo).max(0.0) / 60.0).min(1.0 - (hi - 60.0).max(0.0) / 120.0)
    };
    let longest = len[..n].iter().cloned().fold(0.0, f64::max);
    let a = area(pts);
    let l = if n == 4 {
        a / pts[0].distance(pts[2]).max(pts[1].distance(pts[3]))
    } else {
        2.0 * a / longest
    } / eg;
    let size_term = (1.0 / 3.0 + (l - 0.5) / 0.2 * (2.0 / 3.0)).min(1.0);
    let edge_term = (1.0 / 3.0 + (1.5 - longest / eg) / 0.3 * (2.0 / 3.0)).min(1.0);
    angle_term.min(size_term).min(edge_term)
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

/// Deviation in degrees, in [0, 45], of a direction from a cross at `cross_angle` (radians):
/// the angle between the line and the nearest arm of the cross.
pub fn cross_deviation_deg(dir: DVec2, cross_angle: f64) -> f64 {
    let q = std::f64::consts::FRAC_PI_2;
    let a = dir.y.atan2(dir.x) - cross_angle;
    let r = a.rem_euclid(q);
    r.min(q - r).to_degrees()
}

/// Whether every corner of the quad `q` (node ids, corners `pts`) that smoothing can never
/// change, because the corner node and both its neighbours are frozen (ids below
/// `frozen`), lies within the Table I quad angle limits. Such a corner (two loop segments
/// folded into one quad side, at ~180 degrees) would fail for good.
pub fn frozen_corners_ok(q: &[u32; 4], pts: &[DVec2; 4], frozen: usize) -> bool {
    let mut ang = [0.0; 4];
    corner_angles_deg(pts, &mut ang);
    (0..4).all(|k| {
        let fixed = [q[(k + 3) % 4], q[k], q[(k + 1) % 4]]
            .iter()
            .all(|&n| (n as usize) < frozen);
        !fixed || (30.0..=150.0).contains(&ang[k])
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

    #[test]
    fn cross_deviation_is_modulo_90() {
        assert!(cross_deviation_deg(p(1., 0.), 0.0) < 1e-12);
        assert!(cross_deviation_deg(p(0., -1.), 0.0) < 1e-12);
        assert!((cross_deviation_deg(p(1., 1.), 0.0) - 45.0).abs() < 1e-12);
        assert!((cross_deviation_deg(p(1., 0.), 100f64.to_radians()) - 10.0).abs() < 1e-9);
    }
}
