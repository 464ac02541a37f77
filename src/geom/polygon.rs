//! Simple polygons given as point loops (first point not repeated).

use super::predicates::orient;
use glam::DVec2;

/// Signed area by the shoelace formula: positive for a counter-clockwise loop.
pub fn signed_area(points: &[DVec2]) -> f64 {
    let n = points.len();
    if n < 3 {
        return 0.0;
    }
    // Relative to the first point, so large offsets (car-body coordinates in mm far from
    // the origin) do not cancel catastrophically.
    let o = points[0];
    let mut twice = 0.0;
    for i in 1..n - 1 {
        twice += (points[i] - o).perp_dot(points[i + 1] - o);
    }
    0.5 * twice
}

/// Area of the region a counter-clockwise outer loop (the first) bounds less its holes
/// (the rest, either orientation).
pub fn region_area<'a>(mut loops: impl Iterator<Item = &'a [DVec2]>) -> f64 {
    let Some(outer) = loops.next() else {
        return 0.0;
    };
    signed_area(outer) - loops.map(|l| signed_area(l).abs()).sum::<f64>()
}

/// Perimeter of the closed loop.
pub fn perimeter(points: &[DVec2]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| points[i].distance(points[(i + 1) % n]))
        .sum()
}

/// Where a point lies relative to a closed loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Containment {
    Inside,
    Outside,
    OnBoundary,
}

/// Exact point-in-polygon by winding number (orientation-independent).
pub fn contains(points: &[DVec2], p: DVec2) -> Containment {
    let n = points.len();
    let mut winding = 0i64;
    for i in 0..n {
        let a = points[i];
        let b = points[(i + 1) % n];
        let o = orient(a, b, p);
        if o == 0
            && p.x >= a.x.min(b.x)
            && p.x <= a.x.max(b.x)
            && p.y >= a.y.min(b.y)
            && p.y <= a.y.max(b.y)
        {
            return Containment::OnBoundary;
        }
        if a.y <= p.y {
            if b.y > p.y && o > 0 {
                winding += 1;
            }
        } else if b.y <= p.y && o < 0 {
            winding -= 1;
        }
    }
    if winding != 0 {
        Containment::Inside
    } else {
        Containment::Outside
    }
}

/// Axis-aligned bounding box (min, max) of a non-empty point set.
pub fn bounds(points: &[DVec2]) -> (DVec2, DVec2) {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for &p in points {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<DVec2> {
        vec![
            DVec2::new(0., 0.),
            DVec2::new(2., 0.),
            DVec2::new(2., 2.),
            DVec2::new(0., 2.),
        ]
    }

    #[test]
    fn area_sign_follows_orientation() {
        let mut s = square();
        assert_eq!(signed_area(&s), 4.0);
        s.reverse();
        assert_eq!(signed_area(&s), -4.0);
        assert_eq!(perimeter(&s), 8.0);
    }

    #[test]
    fn containment_of_inside_outside_and_boundary_points() {
        let s = square();
        assert_eq!(contains(&s, DVec2::new(1., 1.)), Containment::Inside);
        assert_eq!(contains(&s, DVec2::new(3., 1.)), Containment::Outside);
        assert_eq!(contains(&s, DVec2::new(2., 1.)), Containment::OnBoundary);
        assert_eq!(contains(&s, DVec2::new(0., 0.)), Containment::OnBoundary);
        let mut r = s.clone();
        r.reverse();
        assert_eq!(contains(&r, DVec2::new(1., 1.)), Containment::Inside);
    }
}
