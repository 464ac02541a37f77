//! Meshing a face that lies far from the origin. A host may pass a face with a large offset
//! (a part placed in a global assembly frame): at 1e12 a double resolves only 1.2e-4, and
//! washer rings of radius 4 cannot be placed to the mesher's tolerances there. Such a face
//! is meshed relative to a local origin (the centre of its outer loop's bounding box, on
//! each far axis) and every position of the result is translated back, by
//! [`crate::frame::Frame`].
//!
//! On a far axis every coordinate lies within a factor 2 of the origin, so `p - o` is exact
//! (Sterbenz) and the host's loop nodes round-trip bit for bit; they are copied from the
//! input all the same, never recomputed. Nodes the mesher made land on the host's grid of
//! doubles, which is as fine as the host's own coordinates.

use crate::face::Face;
use crate::geom::polygon::bounds;
use glam::DVec2;

/// An axis is far when its bounding-box centre is this many times the face's extent from
/// zero. Car bodies (faces of 1 mm and more, within 5e3 mm of the origin) never are, so
/// their meshes do not change; a plate of 100 at 1e6 is.
pub const FAR_FACTOR: f64 = 1e4;

/// The local origin for `face`: per axis, the outer loop's bounding-box centre when that
/// axis is far, else 0; None when no axis is far (the face is meshed where it is). Decided
/// from the outer loop's coordinates alone, so the same face always gets the same origin.
pub fn local_origin(face: &Face) -> Option<DVec2> {
    if face.outer.len() < 3 || !face.outer.iter().all(|p| p.is_finite()) {
        return None;
    }
    let (lo, hi) = bounds(&face.outer);
    let extent = (hi - lo).max_element().max(face.element_size);
    let centre = 0.5 * lo + 0.5 * hi;
    let axis = |c: f64| {
        if c.abs() > FAR_FACTOR * extent {
            c
        } else {
            0.0
        }
    };
    let o = DVec2::new(axis(centre.x), axis(centre.y));
    (o != DVec2::ZERO && o.is_finite()).then_some(o)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(at: DVec2, side: f64) -> Vec<DVec2> {
        [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .iter()
            .map(|&(x, y)| at + side * DVec2::new(x, y))
            .collect()
    }

    #[test]
    fn only_far_axes_are_moved() {
        let mut f = Face::new(5.0);
        f.outer = square(DVec2::new(0.0, 0.0), 100.0);
        assert_eq!(local_origin(&f), None);
        // Car-body coordinates stay where they are.
        f.outer = square(DVec2::new(4000.0, -2500.0), 10.0);
        assert_eq!(local_origin(&f), None);
        f.outer = square(DVec2::new(1e12, 3.0), 100.0);
        assert_eq!(local_origin(&f), Some(DVec2::new(1e12 + 50.0, 0.0)));
        f.outer = square(DVec2::new(-1e9, -1e9), 100.0);
        assert_eq!(local_origin(&f), Some(DVec2::splat(-1e9 + 50.0)));
    }

    #[test]
    fn loop_points_round_trip_exactly_on_far_axes() {
        // Sterbenz: within a factor 2 of the origin, p - o is exact, so (p - o) + o == p.
        let mut f = Face::new(5.0);
        f.outer = square(DVec2::new(1e12 + 0.1, 7e9 - 0.3), 100.0);
        f.outer.insert(1, DVec2::new(1e12 + 33.3, 7e9 - 0.3));
        let o = local_origin(&f).unwrap();
        for p in &f.outer {
            assert_eq!((*p - o) + o, *p);
        }
    }
}
