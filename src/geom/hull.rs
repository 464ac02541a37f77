//! Convex hull by Andrew's monotone chain, with exact orientation so that the collinear
//! points a discretized straight flange is full of never turn into zero-length hull edges.

use super::predicates::orient;
use glam::DVec2;

/// The convex hull of `points`, counter-clockwise, starting at the lowest-x (then lowest-y)
/// point, with collinear and repeated points removed (every corner turns strictly left).
///
/// Degenerate inputs have defined answers: no points give an empty hull, one distinct point
/// gives that point, and collinear points give the two extreme points of the segment.
/// O(n log n) for the sort, O(n) after it.
pub fn convex_hull(points: &[DVec2]) -> Vec<DVec2> {
    let mut pts: Vec<DVec2> = points.to_vec();
    // Unstable is enough: points that compare equal are bit for bit equal, and dedup
    // keeps one of them. (The stable sort cost half the MOBB of a 150-point loop.)
    pts.sort_unstable_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut hull: Vec<DVec2> = Vec::with_capacity(pts.len() + 1);
    // Lower chain, then upper chain; each pops every corner that does not turn left.
    for &p in &pts {
        while hull.len() >= 2 && orient(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0 {
            hull.pop();
        }
        hull.push(p);
    }
    let lower = hull.len() + 1;
    for &p in pts.iter().rev().skip(1) {
        while hull.len() >= lower && orient(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0 {
            hull.pop();
        }
        hull.push(p);
    }
    // The last point closes the loop onto the first.
    hull.pop();
    hull
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::polygon::{contains, signed_area, Containment};

    fn p(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn square_with_collinear_and_interior_points() {
        let pts = vec![
            p(0., 0.),
            p(1., 0.),
            p(2., 0.),
            p(2., 1.),
            p(2., 2.),
            p(1., 1.),
            p(0., 2.),
            p(0., 1.),
            p(2., 2.),
        ];
        let h = convex_hull(&pts);
        assert_eq!(h, vec![p(0., 0.), p(2., 0.), p(2., 2.), p(0., 2.)]);
        assert_eq!(signed_area(&h), 4.0);
    }

    #[test]
    fn degenerate_inputs() {
        assert!(convex_hull(&[]).is_empty());
        assert_eq!(convex_hull(&[p(1., 1.), p(1., 1.)]), vec![p(1., 1.)]);
        let line = convex_hull(&[p(0., 0.), p(3., 3.), p(1., 1.), p(2., 2.)]);
        assert_eq!(line, vec![p(0., 0.), p(3., 3.)]);
    }

    #[test]
    fn random_points_are_all_inside_a_strictly_convex_hull() {
        let mut rnd = crate::test_random::uniform(0x9e3779b97f4a7c15);
        let pts: Vec<DVec2> = (0..500).map(|_| p(rnd() * 10.0, rnd() * 3.0)).collect();
        let h = convex_hull(&pts);
        let n = h.len();
        for i in 0..n {
            assert_eq!(orient(h[i], h[(i + 1) % n], h[(i + 2) % n]), 1);
        }
        for q in &pts {
            assert_ne!(contains(&h, *q), Containment::Outside);
        }
    }
}
