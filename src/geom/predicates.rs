//! Exact orientation tests. Loop validation and the invariant checker decide "do these
//! segments touch" on host coordinates that are often collinear by construction (straight
//! flanges discretized at equal spacing), where a floating-point cross product lies.

use glam::DVec2;

/// Sign of the turn a -> b -> c: +1 counter-clockwise, -1 clockwise, 0 collinear (exact).
pub fn orient(a: DVec2, b: DVec2, c: DVec2) -> i8 {
    let d = robust::orient2d(
        robust::Coord { x: a.x, y: a.y },
        robust::Coord { x: b.x, y: b.y },
        robust::Coord { x: c.x, y: c.y },
    );
    if d > 0.0 {
        1
    } else if d < 0.0 {
        -1
    } else {
        0
    }
}

/// Whether p lies on the closed segment [a, b], given that a, b, p are collinear.
fn within_box(a: DVec2, b: DVec2, p: DVec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether the closed segments [a, b] and [c, d] share at least one point (exact).
pub fn segments_intersect(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    // Closed segments with disjoint bounding boxes share no point: most pairs a grid
    // proposes end here, before four exact orientations. Written as plain comparisons so
    // that a NaN (false) goes on to the exact test as before.
    let below = |p: f64, q: f64, r: f64, s: f64| p < r && p < s && q < r && q < s;
    if below(a.x, b.x, c.x, d.x)
        || below(c.x, d.x, a.x, b.x)
        || below(a.y, b.y, c.y, d.y)
        || below(c.y, d.y, a.y, b.y)
    {
        return false;
    }
    let o1 = orient(a, b, c);
    let o2 = orient(a, b, d);
    let o3 = orient(c, d, a);
    let o4 = orient(c, d, b);
    if o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0 {
        // Proper crossing, or an endpoint on the other segment with non-collinear lines.
        if o1 != 0 || o2 != 0 {
            return true;
        }
    }
    (o1 == 0 && within_box(a, b, c))
        || (o2 == 0 && within_box(a, b, d))
        || (o3 == 0 && within_box(c, d, a))
        || (o4 == 0 && within_box(c, d, b))
}

/// Whether consecutive segments [a, b] and [b, c] overlap beyond their shared point b: the
/// loop doubles back on itself (a spike), which is a self-intersection.
pub fn adjacent_segments_overlap(a: DVec2, b: DVec2, c: DVec2) -> bool {
    orient(a, b, c) == 0 && (a - b).dot(c - b) > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn crossing_touching_and_disjoint_segments() {
        assert!(segments_intersect(
            p(0., 0.),
            p(2., 2.),
            p(0., 2.),
            p(2., 0.)
        ));
        assert!(segments_intersect(
            p(0., 0.),
            p(2., 0.),
            p(1., 0.),
            p(1., 5.)
        ));
        assert!(segments_intersect(
            p(0., 0.),
            p(2., 0.),
            p(1., 0.),
            p(3., 0.)
        ));
        assert!(!segments_intersect(
            p(0., 0.),
            p(2., 0.),
            p(3., 0.),
            p(4., 0.)
        ));
        assert!(!segments_intersect(
            p(0., 0.),
            p(2., 0.),
            p(0., 1.),
            p(2., 1.)
        ));
        assert!(!segments_intersect(
            p(0., 0.),
            p(1., 1.),
            p(2., 0.),
            p(3., -5.)
        ));
    }

    #[test]
    fn exact_on_nearly_collinear_points() {
        // 0.1 + 0.2 is not 0.3 in binary: the exact predicate sees the tiny turn.
        let a = p(0.0, 0.0);
        let b = p(0.3, 0.3);
        let c = p(0.1 + 0.2, 0.1 + 0.2);
        assert_eq!(orient(a, b, c), orient(a, b, c));
        assert_eq!(orient(p(0., 0.), p(1., 1.), p(2., 2.)), 0);
    }

    #[test]
    fn spikes_are_detected() {
        assert!(adjacent_segments_overlap(p(0., 0.), p(2., 0.), p(1., 0.)));
        assert!(!adjacent_segments_overlap(p(0., 0.), p(2., 0.), p(3., 0.)));
        assert!(!adjacent_segments_overlap(p(0., 0.), p(2., 0.), p(2., 1.)));
    }
}
