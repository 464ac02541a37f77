//! Corner angles and scaled Jacobian of one element in (u, v).
//!
//! Stand-in until `crate::quality::metrics::element_metrics` lands on this branch; then the
//! templates measure with it and this module goes.

use glam::DVec2;

/// (min angle, max angle) in degrees and the scaled Jacobian (min corner sine, Verdict's
/// definition in 2D) of a counter-clockwise polygon. A reflex or inverted corner gives an
/// angle above 180 and a negative Jacobian.
pub(crate) fn shape(pts: &[DVec2]) -> (f64, f64, f64) {
    let m = pts.len();
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut jac = f64::INFINITY;
    for k in 0..m {
        let p = pts[k];
        let to_next = pts[(k + 1) % m] - p;
        let to_prev = pts[(k + m - 1) % m] - p;
        let cross = to_next.perp_dot(to_prev);
        let mut a = cross.atan2(to_next.dot(to_prev));
        if a < 0.0 {
            a += std::f64::consts::TAU;
        }
        let deg = a.to_degrees();
        lo = lo.min(deg);
        hi = hi.max(deg);
        jac = jac.min(cross / (to_next.length() * to_prev.length()));
    }
    if m == 3 {
        // Verdict scales a triangle's Jacobian so the equilateral one scores 1.
        jac *= 2.0 / 3f64.sqrt();
    }
    (lo, hi, jac)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_trapezoid_and_reflex() {
        let sq = [
            DVec2::new(0., 0.),
            DVec2::new(1., 0.),
            DVec2::new(1., 1.),
            DVec2::new(0., 1.),
        ];
        let (lo, hi, j) = shape(&sq);
        assert!((lo - 90.0).abs() < 1e-12 && (hi - 90.0).abs() < 1e-12 && (j - 1.0).abs() < 1e-12);
        let tr = [
            DVec2::new(0., 0.),
            DVec2::new(3., 0.),
            DVec2::new(2., 1.),
            DVec2::new(1., 1.),
        ];
        let (lo, hi, j) = shape(&tr);
        assert!((lo - 45.0).abs() < 1e-12 && (hi - 135.0).abs() < 1e-12);
        assert!((j - 0.5f64.sqrt()).abs() < 1e-12);
        let dart = [
            DVec2::new(0., 0.),
            DVec2::new(2., 0.),
            DVec2::new(1., 0.5),
            DVec2::new(1., 2.),
        ];
        let (_, hi, j) = shape(&dart);
        assert!(hi > 180.0 && j < 0.0);
    }
}
