//! Step 3 of Algorithm I: the element frame of eq. 3 and its transfer to the nodes, plus
//! the 4-theta form every later step works in.
//!
//! A cross (four directions 90 degrees apart) at angle t is stored as (cos 4t, sin 4t): the
//! four arms map to the same point, so crosses add and average like plain vectors
//! (paper-notes item 6). The frame (F_u, F_v) of an element goes into this form at once,
//! because neighbouring elements have no common labelling of their sides: F_u of one is
//! +-F_v of the next, and only the cross is comparable between them.

use crate::mesh::{corner_count, Mesh};
use glam::DVec2;

/// The 4-theta form of the cross containing direction `d` (zero for a zero vector).
pub fn cross_of_direction(d: DVec2) -> DVec2 {
    let len = d.length();
    if len == 0.0 || !len.is_finite() {
        return DVec2::ZERO;
    }
    // (cos t + i sin t)^4 without a trigonometric round trip.
    let z = d / len;
    let z2 = DVec2::new(z.x * z.x - z.y * z.y, 2.0 * z.x * z.y);
    DVec2::new(z2.x * z2.x - z2.y * z2.y, 2.0 * z2.x * z2.y)
}

/// The 4-theta form of the cross at angle `t` radians.
pub fn cross_of_angle(t: f64) -> DVec2 {
    DVec2::from_angle(4.0 * t)
}

/// The angle of a cross in 4-theta form, in (-45, 45] degrees, as radians.
pub fn angle_of_cross(c: DVec2) -> f64 {
    c.y.atan2(c.x) / 4.0
}

/// The cross of a counter-clockwise quad by eq. 3: each pair of opposite sides, the second
/// flipped so both run the same way (paper-notes item 3), blended with the weight of the
/// nearer side larger; F_v's cross is F_v turned by -90 degrees, which in 4-theta form is F_v
/// itself. Length 1 when F_u and F_v are orthogonal, shorter as they skew.
pub fn quad_cross(p: [DVec2; 4]) -> DVec2 {
    let c = 0.25 * (p[0] + p[1] + p[2] + p[3]);
    let unit = |v: DVec2| v.normalize_or_zero();
    // Sides k = 1..4 of the paper: P0P1, P1P2, P2P3, P3P0; sides 3 and 4 reversed.
    let v1 = unit(p[1] - p[0]);
    let v2 = unit(p[2] - p[1]);
    let v3 = unit(p[2] - p[3]);
    let v4 = unit(p[3] - p[0]);
    let dist = |a: DVec2, v: DVec2| (c - a).perp_dot(v).abs();
    let (d1, d2, d3, d4) = (
        dist(p[0], v1),
        dist(p[1], v2),
        dist(p[3], v3),
        dist(p[0], v4),
    );
    let blend = |va: DVec2, vb: DVec2, da: f64, db: f64| {
        if da + db > 0.0 {
            (db * va + da * vb) / (da + db)
        } else {
            va + vb
        }
    };
    let fu = blend(v1, v3, d1, d3);
    let fv = blend(v2, v4, d2, d4);
    0.5 * (cross_of_direction(fu) + cross_of_direction(fv))
}

/// The cross of a counter-clockwise triangle: split at the barycentre into three quads
/// (corner, side midpoint, barycentre, side midpoint), averaged in 4-theta form. An
/// equilateral triangle has no preferred cross and gives zero, and other triangles give
/// short crosses, so quads dominate the nodal averages.
pub fn triangle_cross(p: [DVec2; 3]) -> DVec2 {
    let g = (p[0] + p[1] + p[2]) / 3.0;
    let mut sum = DVec2::ZERO;
    for k in 0..3 {
        let a = p[k];
        let next = 0.5 * (p[k] + p[(k + 1) % 3]);
        let prev = 0.5 * (p[k] + p[(k + 2) % 3]);
        sum += quad_cross([a, next, g, prev]);
    }
    sum / 3.0
}

/// The cross of every element of the mesh.
pub fn element_crosses(mesh: &Mesh) -> Vec<DVec2> {
    (0..mesh.elements.len())
        .map(|e| {
            let p: Vec<DVec2> = mesh.element_uv(e).collect();
            if corner_count(&mesh.elements[e]) == 4 {
                quad_cross([p[0], p[1], p[2], p[3]])
            } else {
                triangle_cross([p[0], p[1], p[2]])
            }
        })
        .collect()
}

/// Element crosses transferred to the nodes: each node the plain average of the elements
/// around it.
pub fn nodal_average(mesh: &Mesh, element: &[DVec2]) -> Vec<DVec2> {
    let mut sum = vec![DVec2::ZERO; mesh.nodes.len()];
    let mut count = vec![0u32; mesh.nodes.len()];
    for (e, c) in mesh.elements.iter().zip(element) {
        for &k in crate::mesh::corners(e) {
            sum[k as usize] += *c;
            count[k as usize] += 1;
        }
    }
    sum.iter()
        .zip(&count)
        .map(|(s, &n)| if n > 0 { *s / n as f64 } else { DVec2::ZERO })
        .collect()
}

/// The boundary's own cross at each point of a closed loop: the length-weighted average of
/// the two adjacent segments' crosses (zero at a 45-degree corner, where no cross fits both).
pub fn loop_tangent_crosses(points: &[DVec2]) -> Vec<DVec2> {
    let n = points.len();
    (0..n)
        .map(|i| {
            let a = points[(i + n - 1) % n];
            let b = points[i];
            let c = points[(i + 1) % n];
            let (l0, l1) = (a.distance(b), b.distance(c));
            (l0 * cross_of_direction(b - a) + l1 * cross_of_direction(c - b)) / (l0 + l1)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deg_of(c: DVec2) -> f64 {
        angle_of_cross(c).to_degrees()
    }

    #[test]
    fn four_theta_form_identifies_the_four_arms() {
        for t in [0.0f64, 10.0, 33.0, -20.0] {
            let base = cross_of_direction(DVec2::from_angle(t.to_radians()));
            for k in 1..4 {
                let arm = cross_of_direction(DVec2::from_angle((t + 90.0 * k as f64).to_radians()));
                assert!(base.distance(arm) < 1e-12);
            }
            assert!(base.distance(cross_of_angle(t.to_radians())) < 1e-12);
            assert!((deg_of(base) - t).abs() < 1e-9);
        }
        // 0 and 90 degrees are one cross: they average to 0, not to 45 (paper-notes item 6).
        let avg = cross_of_direction(DVec2::X) + cross_of_direction(DVec2::Y);
        assert!(deg_of(avg).abs() < 1e-12);
        assert_eq!(cross_of_direction(DVec2::ZERO), DVec2::ZERO);
    }

    #[test]
    fn rotated_rectangle_and_parallelogram_frames() {
        for t in [0.0f64, 17.0, 44.0, 71.0] {
            let r = DVec2::from_angle(t.to_radians());
            let q = [
                DVec2::ZERO,
                DVec2::new(8., 0.),
                DVec2::new(8., 3.),
                DVec2::new(0., 3.),
            ]
            .map(|p| r.rotate(p) + DVec2::new(5., 5.));
            let c = quad_cross(q);
            assert!((c.length() - 1.0).abs() < 1e-12);
            let d = deg_of(c) - t;
            assert!(
                (d - 90.0 * (d / 90.0).round()).abs() < 1e-9,
                "{t}: {}",
                deg_of(c)
            );
        }
        // A trapezoid: the blend leans to the nearer of the two (unequal) opposite sides, and
        // without the sign correction the frame would vanish instead.
        let q = [
            DVec2::ZERO,
            DVec2::new(10., 0.),
            DVec2::new(6., 4.),
            DVec2::new(4., 4.),
        ];
        assert!(quad_cross(q).length() > 0.5);
    }

    #[test]
    fn triangles_split_into_three_quads() {
        let s3 = 3f64.sqrt();
        let eq = triangle_cross([DVec2::ZERO, DVec2::new(2., 0.), DVec2::new(1., s3)]);
        assert!(eq.length() < 1e-12, "{eq}");
        let right = triangle_cross([DVec2::ZERO, DVec2::new(2., 0.), DVec2::new(0., 2.)]);
        // Symmetric about its 45-degree bisector, so its cross is at 0 (the legs) or 45; the
        // three-quad split makes it nearly neutral (|c| ~ 0.04): triangles carry little of
        // the field, quads carry it.
        assert!(right.y.abs() < 1e-12 && right.length() < 0.1, "{right}");
    }

    #[test]
    fn loop_tangents_and_corners() {
        let sq = [
            DVec2::ZERO,
            DVec2::new(1., 0.),
            DVec2::new(1., 1.),
            DVec2::new(0., 1.),
        ];
        for c in loop_tangent_crosses(&sq) {
            assert!(c.distance(DVec2::X) < 1e-12);
        }
        let oct: Vec<DVec2> = (0..8)
            .map(|k| DVec2::from_angle(k as f64 * 0.25 * std::f64::consts::PI))
            .collect();
        // Turning 45 degrees at every corner: no cross fits both sides.
        for c in loop_tangent_crosses(&oct) {
            assert!(c.length() < 1e-9);
        }
    }
}
