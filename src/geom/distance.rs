//! Distances between points, segments and convex polygons: the clearance tests of box
//! imprinting ("does this box stay 0.5 Eg away from the outer loop?").

use super::predicates::segments_intersect;
use glam::DVec2;

/// Distance from p to the closed segment [a, b], and the closest point on it.
pub fn point_segment(p: DVec2, a: DVec2, b: DVec2) -> (f64, DVec2) {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = a + t * ab;
    (p.distance(q), q)
}

/// Distance between the closed segments [a, b] and [c, d] (0 when they meet, exactly), and
/// a point of [c, d] closest to [a, b].
pub fn segment_segment(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> (f64, DVec2) {
    if segments_intersect(a, b, c, d) {
        // Any shared point will do for a message; the endpoint nearest the other segment is
        // one when they touch, and close when they cross.
        let (_, q) = point_segment(a, c, d);
        return (0.0, q);
    }
    let mut best = point_segment(a, c, d);
    for cand in [point_segment(b, c, d)] {
        if cand.0 < best.0 {
            best = cand;
        }
    }
    for p in [c, d] {
        let (dist, _) = point_segment(p, a, b);
        if dist < best.0 {
            best = (dist, p);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_of_simple_configurations() {
        let o = DVec2::ZERO;
        let x = DVec2::X;
        assert_eq!(point_segment(DVec2::new(0.5, 2.0), o, x).0, 2.0);
        assert_eq!(point_segment(DVec2::new(3.0, 0.0), o, x).0, 2.0);
        let (d, _) = segment_segment(o, x, DVec2::new(0.5, 1.0), DVec2::new(0.5, 3.0));
        assert_eq!(d, 1.0);
        let (d, _) = segment_segment(o, x, DVec2::new(0.5, -1.0), DVec2::new(0.5, 3.0));
        assert_eq!(d, 0.0);
        let (d, _) = segment_segment(o, x, DVec2::new(2.0, 1.0), DVec2::new(3.0, 1.0));
        assert!((d - 2f64.sqrt()).abs() < 1e-15);
    }
}
