//! The minimum-area oriented bounding box (MOBB) of a point set, paper section 4.1.
//!
//! The minimum-area enclosing rectangle has a side collinear with an edge of the convex hull
//! (Freeman and Shapira), so trying every hull edge direction is exact, not a sampling. The
//! extents for each direction come from rotating calipers: three pointers that only move
//! forward around the hull, O(h) after the O(n log n) hull. Minimum area is not minimum
//! width (paper-notes item 2): the two criteria pick different boxes for a long thin
//! parallelogram.
//!
//! Defined answers for degenerate input:
//! - no points: `None`;
//! - one distinct point: a zero-size box at it, axis along u;
//! - collinear points: a zero-width box along the segment (area 0), axis along it;
//! - several hull edges giving the same minimum area (within a relative 1e-9, e.g. the three
//!   sides of a right triangle): the box whose axis angle modulo 90 degrees is smallest wins,
//!   then the smaller axis angle modulo 180, so the answer does not depend on where the loop
//!   starts;
//! - a square box (both sides equal within a relative 1e-12): the axis is the side whose
//!   direction lies in [0, 90) degrees; modulo 90 both sides are the same angle anyway.

use super::hull::convex_hull;
use glam::DVec2;

/// Relative area difference under which two candidate boxes count as a tie.
const AREA_TIE: f64 = 1e-9;
/// Relative side difference under which a box counts as a square.
const SQUARE_TIE: f64 = 1e-12;

/// A minimum-area oriented bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mobb {
    pub center: DVec2,
    /// Unit vector along the longer side (the paper's MOBB x-axis), angle in [0, 180).
    pub axis: DVec2,
    /// Longer side.
    pub length: f64,
    /// Shorter side.
    pub width: f64,
    pub area: f64,
    /// Counter-clockwise, the first two along `axis`.
    pub corners: [DVec2; 4],
}

impl Mobb {
    /// Angle of the longer side from the u axis, counter-clockwise, in [0, 180) degrees.
    pub fn axis_angle_deg(&self) -> f64 {
        angle_mod(self.axis.y.atan2(self.axis.x).to_degrees(), 180.0)
    }

    /// The box's orientation as a square-box turn: the axis angle modulo 90, in [0, 90)
    /// degrees (the convention of `box.angle_deg` in the mesh format).
    pub fn angle_deg(&self) -> f64 {
        angle_mod(self.axis_angle_deg(), 90.0)
    }
}

/// `a` reduced into [0, period).
pub fn angle_mod(a: f64, period: f64) -> f64 {
    let r = a.rem_euclid(period);
    // rem_euclid can round up to exactly `period` for tiny negative inputs.
    if r >= period {
        0.0
    } else {
        // + 0.0 turns -0.0 into 0.0, which prints without a sign.
        r + 0.0
    }
}

/// The MOBB of a point set (typically the discretized outer loop). See the module docs for
/// the degenerate cases.
pub fn min_area_box(points: &[DVec2]) -> Option<Mobb> {
    let hull = convex_hull(points);
    mobb_of_hull(&hull)
}

/// The MOBB of a convex hull as returned by [`convex_hull`] (counter-clockwise, strictly
/// convex).
pub fn mobb_of_hull(hull: &[DVec2]) -> Option<Mobb> {
    match hull.len() {
        0 => None,
        1 => Some(make_box(hull[0], DVec2::X, 0.0, 0.0)),
        2 => {
            let d = hull[1] - hull[0];
            let len = d.length();
            let (o, e) = oriented(hull[0], hull[1], d / len);
            Some(make_box(o, e, len, 0.0))
        }
        n => {
            let at = |i: usize| hull[i % n];
            let edge_dir = |i: usize| (at(i + 1) - at(i)).normalize();
            // Pointers to the extreme points: max along e, max along the inward normal,
            // min along e. Initialised by a scan for edge 0, then only advanced.
            let e0 = edge_dir(0);
            let n0 = e0.perp();
            let arg = |f: &dyn Fn(DVec2) -> f64, better: fn(f64, f64) -> bool| {
                let mut best = 0;
                for k in 1..n {
                    if better(f(hull[k]), f(hull[best])) {
                        best = k;
                    }
                }
                best
            };
            let mut i_max = arg(&|p| (p - hull[0]).dot(e0), |a, b| a > b);
            let mut i_top = arg(&|p| (p - hull[0]).dot(n0), |a, b| a > b);
            let mut i_min = arg(&|p| (p - hull[0]).dot(e0), |a, b| a < b);
            let mut cands: Vec<(f64, Mobb)> = Vec::with_capacity(n);
            for i in 0..n {
                let o = at(i);
                let e = edge_dir(i);
                let nrm = e.perp();
                let pe = |k: usize| (at(k) - o).dot(e);
                let pn = |k: usize| (at(k) - o).dot(nrm);
                // Each pointer moves at most n steps in total over all edges; the bound per
                // edge guards against a cycle on a plateau of equal projections.
                for _ in 0..n {
                    if pe(i_max + 1) > pe(i_max) {
                        i_max = (i_max + 1) % n;
                    } else {
                        break;
                    }
                }
                for _ in 0..n {
                    if pn(i_top + 1) > pn(i_top) {
                        i_top = (i_top + 1) % n;
                    } else {
                        break;
                    }
                }
                for _ in 0..n {
                    if pe(i_min + 1) < pe(i_min) {
                        i_min = (i_min + 1) % n;
                    } else {
                        break;
                    }
                }
                let lo = pe(i_min);
                let along = pe(i_max) - lo;
                let across = pn(i_top);
                let origin = o + lo * e;
                let b = if along >= across * (1.0 + SQUARE_TIE) {
                    make_box(origin, e, along, across)
                } else if across >= along * (1.0 + SQUARE_TIE) {
                    // The longer side is the normal: start the box at its corner on the edge
                    // line's far end so the corners stay counter-clockwise.
                    make_box(origin + along * e, nrm, across, along)
                } else {
                    square_box(origin, e, along, across)
                };
                cands.push((along * across, b));
            }
            let best = cands.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
            cands
                .into_iter()
                .filter(|c| c.0 <= best + AREA_TIE * best.abs())
                .map(|c| c.1)
                .min_by(|a, b| {
                    a.angle_deg()
                        .total_cmp(&b.angle_deg())
                        .then(a.axis_angle_deg().total_cmp(&b.axis_angle_deg()))
                })
        }
    }
}

/// A box whose sides tie: pick the side direction in [0, 90) degrees as the axis.
fn square_box(origin: DVec2, e: DVec2, along: f64, across: f64) -> Mobb {
    let nrm = e.perp();
    let a = angle_mod(e.y.atan2(e.x).to_degrees(), 180.0);
    if a < 90.0 {
        make_box(origin, e, along, across)
    } else {
        make_box(origin + along * e, nrm, across, along)
    }
}

/// Flips a segment's direction so its angle lies in [0, 180), moving the origin with it.
fn oriented(a: DVec2, b: DVec2, e: DVec2) -> (DVec2, DVec2) {
    if e.y < 0.0 || (e.y == 0.0 && e.x < 0.0) {
        (b, -e)
    } else {
        (a, e)
    }
}

/// The box with one corner at `origin`, sides `length` along `e` and `width` along its left
/// normal; the axis is normalised into [0, 180) degrees.
fn make_box(origin: DVec2, e: DVec2, length: f64, width: f64) -> Mobb {
    let nrm = e.perp();
    let c = [
        origin,
        origin + length * e,
        origin + length * e + width * nrm,
        origin + width * nrm,
    ];
    let center = origin + 0.5 * (length * e + width * nrm);
    // Turning the axis by 180 degrees is the same box: relabel the corners so the first two
    // still run along the (flipped) axis.
    let (axis, corners) = if e.y < 0.0 || (e.y == 0.0 && e.x < 0.0) {
        (-e, [c[2], c[3], c[0], c[1]])
    } else {
        (e, c)
    };
    Mobb {
        center,
        axis,
        length,
        width,
        area: length * width,
        corners,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::polygon::signed_area;

    fn rotate(pts: &[DVec2], deg: f64, shift: DVec2) -> Vec<DVec2> {
        let r = DVec2::from_angle(deg.to_radians());
        pts.iter().map(|p| r.rotate(*p) + shift).collect()
    }

    /// A rectangle discretized like a host loop: `k` points per side.
    fn rectangle(a: f64, b: f64, k: usize) -> Vec<DVec2> {
        let mut v = Vec::new();
        let corners = [
            DVec2::ZERO,
            DVec2::new(a, 0.),
            DVec2::new(a, b),
            DVec2::new(0., b),
        ];
        for s in 0..4 {
            let (p, q) = (corners[s], corners[(s + 1) % 4]);
            for i in 0..k {
                v.push(p.lerp(q, i as f64 / k as f64));
            }
        }
        v
    }

    /// Difference of two angles modulo `period`, in [0, period / 2].
    fn mod_diff(a: f64, b: f64, period: f64) -> f64 {
        let d = angle_mod(a - b, period);
        d.min(period - d)
    }

    #[test]
    fn rotated_rectangles_exact_to_1e9_degrees() {
        let mut rng = crate::test_random::uniform(12345);
        for _ in 0..200 {
            let deg = rng() * 360.0 - 180.0;
            let shift = DVec2::new(rng() * 2000.0 - 1000.0, rng() * 500.0);
            let r = rotate(&rectangle(120.0, 37.0, 9), deg, shift);
            let m = min_area_box(&r).unwrap();
            assert!(mod_diff(m.angle_deg(), deg, 90.0) < 1e-9, "{deg} {m:?}");
            // The longer side is the 120 side: the full axis angle is right modulo 180 too.
            assert!(
                mod_diff(m.axis_angle_deg(), deg, 180.0) < 1e-9,
                "{deg} {m:?}"
            );
            assert!((m.area - 120.0 * 37.0).abs() < 1e-8 * 4440.0);
            assert!((m.length - 120.0).abs() < 1e-9 * 120.0);
            assert!((signed_area(&m.corners) - m.area).abs() < 1e-6);
            assert!(
                m.center.distance(
                    shift + DVec2::from_angle(deg.to_radians()).rotate(DVec2::new(60., 18.5))
                ) < 1e-9 * 1000.0
            );
        }
    }

    #[test]
    fn rotated_l_shapes_exact_to_1e9_degrees() {
        // 100 x 60 L with 30-wide arms: its MOBB is its own bounding rectangle.
        let l = vec![
            DVec2::new(0., 0.),
            DVec2::new(100., 0.),
            DVec2::new(100., 30.),
            DVec2::new(30., 30.),
            DVec2::new(30., 60.),
            DVec2::new(0., 60.),
        ];
        let mut rng = crate::test_random::uniform(777);
        for _ in 0..100 {
            let deg = rng() * 360.0;
            let m = min_area_box(&rotate(&l, deg, DVec2::new(5., -7.))).unwrap();
            assert!(mod_diff(m.axis_angle_deg(), deg, 180.0) < 1e-9, "{deg}");
            assert!((m.area - 6000.0).abs() < 1e-9 * 6000.0);
        }
    }

    /// Area of the bounding box of `pts` in a frame turned by `deg`.
    fn box_area_at(pts: &[DVec2], deg: f64) -> f64 {
        let e = DVec2::from_angle(deg.to_radians());
        let n = e.perp();
        let (mut a0, mut a1, mut b0, mut b1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in pts {
            a0 = a0.min(p.dot(e));
            a1 = a1.max(p.dot(e));
            b0 = b0.min(p.dot(n));
            b1 = b1.max(p.dot(n));
        }
        (a1 - a0) * (b1 - b0)
    }

    #[test]
    fn random_polygons_match_brute_force_over_0_01_degree_steps() {
        let mut rng = crate::test_random::uniform(4242);
        for case in 0..40 {
            let n = 5 + (rng() * 40.0) as usize;
            // A random star-shaped polygon: sorted angles, random radii.
            let mut ang: Vec<f64> = (0..n).map(|_| rng() * std::f64::consts::TAU).collect();
            ang.sort_by(f64::total_cmp);
            let pts: Vec<DVec2> = ang
                .iter()
                .map(|&t| (10.0 + 90.0 * rng()) * DVec2::from_angle(t) + DVec2::new(300., -40.))
                .collect();
            let m = min_area_box(&pts).unwrap();
            let brute = (0..9000)
                .map(|k| box_area_at(&pts, k as f64 * 0.01))
                .fold(f64::INFINITY, f64::min);
            // Exact search can only do better than sampling, and sampling at 0.01 degree
            // steps comes within a small fraction of it.
            assert!(
                m.area <= brute * (1.0 + 1e-12),
                "case {case}: {} > {brute}",
                m.area
            );
            assert!(
                brute <= m.area * (1.0 + 1e-3),
                "case {case}: {brute} vs {}",
                m.area
            );
            // The reported angle is the one that gives the reported area.
            let at = box_area_at(&pts, m.angle_deg());
            assert!(
                (at - m.area).abs() <= 1e-9 * m.area,
                "case {case}: {at} vs {}",
                m.area
            );
            // And no sampled direction beats it.
            assert!(m.length >= m.width);
        }
    }

    #[test]
    fn degenerate_answers_are_the_documented_ones() {
        assert!(min_area_box(&[]).is_none());
        let one = min_area_box(&[DVec2::new(3., 4.)]).unwrap();
        assert_eq!(
            (one.area, one.axis, one.center),
            (0.0, DVec2::X, DVec2::new(3., 4.))
        );
        let line =
            min_area_box(&[DVec2::new(2., 2.), DVec2::new(0., 0.), DVec2::new(1., 1.)]).unwrap();
        assert_eq!(line.area, 0.0);
        assert!((line.axis_angle_deg() - 45.0).abs() < 1e-12);
        assert!((line.length - 8f64.sqrt()).abs() < 1e-12);
        // A square turned by 30 degrees: its sides lie at 30 and 120; the axis is the side
        // in [0, 90).
        let sq = rotate(&rectangle(10.0, 10.0, 3), 120.0, DVec2::ZERO);
        let m = min_area_box(&sq).unwrap();
        assert!(
            (m.axis_angle_deg() - 30.0).abs() < 1e-9,
            "{}",
            m.axis_angle_deg()
        );
        // A right triangle: both legs and the hypotenuse give area a * b; the smallest angle
        // modulo 90 wins (the legs, at 10 degrees, against the hypotenuse).
        let tri = rotate(
            &[DVec2::ZERO, DVec2::new(40., 0.), DVec2::new(0., 30.)],
            10.0,
            DVec2::ZERO,
        );
        let m = min_area_box(&tri).unwrap();
        assert!((m.area - 1200.0).abs() < 1e-9 * 1200.0);
        assert!((m.angle_deg() - 10.0).abs() < 1e-9, "{}", m.angle_deg());
        assert!(
            (m.axis_angle_deg() - 10.0).abs() < 1e-9,
            "{}",
            m.axis_angle_deg()
        );
    }

    #[test]
    fn independent_of_loop_start_and_point_order() {
        let mut rng = crate::test_random::uniform(99);
        let pts: Vec<DVec2> = (0..60)
            .map(|_| DVec2::new(rng() * 50., rng() * 20.))
            .collect();
        let a = min_area_box(&pts).unwrap();
        let mut rev = pts.clone();
        rev.reverse();
        rev.rotate_left(17);
        let b = min_area_box(&rev).unwrap();
        assert_eq!(a, b);
    }
}
