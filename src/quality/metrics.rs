//! Per-element quality metrics in HyperMesh's vocabulary, with Sandia Verdict's exact formulas
//! where ../shared/quality.md says so (scaled Jacobian, interior angles, area).
//!
//! Notation follows quality.md: corners P0..P3, edges L_k = P_{k+1} - P_k, diagonals
//! D0 = P2 - P0 and D1 = P3 - P1.
//!
//! # Reference normal, and what "inverted" means
//! Signed quantities (corner areas, the quad scaled Jacobian, taper) are measured against a
//! reference normal n:
//! - a **2D element** (every corner at z = 0, the (u, v) case) has the face normal n = +z, so
//!   a clockwise element is inverted just as a concave one is;
//! - a **3D element** has no normal but its own: n is Verdict's centre normal, the unit
//!   vector along X1 x X2 with X1 = L0 - L2, X2 = L1 - L3 (parallel to D0 x D1).
//!
//! An element is `inverted` (inverted, concave or degenerate) when some corner k has a
//! corner normal L_{k-1} x L_k whose component along n is <= 0. In 2D that sign is decided
//! with the exact orientation predicate, so a corner that is collinear by construction is
//! never misjudged. In 3D a triangle is inverted only when it is degenerate (its centre
//! normal is its own normal); whether it is flipped relative to its neighbours can only be
//! seen in the (u, v) parameter space, which `report::evaluate` checks as well.
//!
//! For a degenerate element (a zero-length edge, zero area) some values are not finite; the
//! element is always `inverted` then, and the report treats it as failing every criterion.

use crate::geom::predicates::orient;
use glam::DVec3;

/// Quality of one element. Lengths and area are in the mesh's units, angles in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementMetrics {
    /// Characteristic length of eq. 17, (1 + a) A / c: the paper's d_MEL.
    pub min_length: f64,
    /// Shortest edge.
    pub min_edge: f64,
    /// Longest edge, d_MAXEL.
    pub max_edge: f64,
    /// Verdict scaled Jacobian: quad min corner sine against the reference normal; triangle
    /// (2 / sqrt 3) sin(min angle), signed by orientation in 2D.
    pub scaled_jacobian: f64,
    /// Longest edge / shortest edge (Verdict's "edge ratio").
    pub aspect_ratio: f64,
    /// Larger angle between the triangle normals of the two diagonal splits; `None` for a
    /// triangle, 0 for a 2D quad.
    pub warpage_deg: Option<f64>,
    /// Quad: 90 - the acute angle between the lines joining opposite edge midpoints.
    /// Triangle: 90 - min over vertices of the angle between its median and the line joining
    /// its two adjacent mid-sides.
    pub skew_deg: f64,
    /// 1 - min_k A_k / (A / 2) with A_k the corner triangle at P_k; `None` for a triangle.
    pub taper: Option<f64>,
    /// Quad 1/2 |D0 x D1|, triangle 1/2 |L0 x L2| (unsigned).
    pub area: f64,
    /// Smallest interior angle (a reflex corner of a concave quad counts as 360 - its angle).
    pub min_angle_deg: f64,
    /// Largest interior angle (reflex corners included, as for `min_angle_deg`).
    pub max_angle_deg: f64,
    /// Inverted, concave or degenerate: see the module documentation.
    pub inverted: bool,
}

/// Metrics of one element from its corners in order (counter-clockwise in (u, v)); a 2D
/// mesh passes z = 0. `points` must hold 3 (triangle) or 4 (quad) corners: any other count
/// gives a degenerate element (`inverted`, every value NaN) rather than a panic.
pub fn element_metrics(points: &[DVec3]) -> ElementMetrics {
    match *points {
        [a, b, c] => triangle([a, b, c]),
        [a, b, c, d] => quad([a, b, c, d]),
        _ => ElementMetrics {
            min_length: f64::NAN,
            min_edge: f64::NAN,
            max_edge: f64::NAN,
            scaled_jacobian: f64::NAN,
            aspect_ratio: f64::NAN,
            warpage_deg: None,
            skew_deg: f64::NAN,
            taper: None,
            area: f64::NAN,
            min_angle_deg: f64::NAN,
            max_angle_deg: f64::NAN,
            inverted: true,
        },
    }
}

/// The part of an element's metrics that eq. 18's condition number reads, worked out by
/// the same operations as [`element_metrics`] (the same values bit for bit) without the
/// rest: the condition number is asked for whole meshes many times (the core retry), and
/// skew, taper, warpage and the lengths cost more than these.
pub struct ConditionMetrics {
    /// As [`ElementMetrics::scaled_jacobian`].
    pub scaled_jacobian: f64,
    /// As [`ElementMetrics::inverted`].
    pub inverted: bool,
    angles: AngleRange,
}

impl ConditionMetrics {
    /// As [`ElementMetrics::min_angle_deg`] (one acos, only when asked).
    pub fn min_angle_deg(&self) -> f64 {
        self.angles.min_deg()
    }

    /// As [`ElementMetrics::max_angle_deg`].
    pub fn max_angle_deg(&self) -> f64 {
        self.angles.max_deg()
    }
}

/// [`ConditionMetrics`] of the element with corners `points` (as [`element_metrics`]: 3 or
/// 4, any other count degenerate).
pub fn condition_metrics(points: &[DVec3]) -> ConditionMetrics {
    match *points {
        [a, b, c] => {
            let p = [a, b, c];
            let (l, len) = triangle_edges(&p);
            let t = triangle_corners(&p, &l, &len);
            ConditionMetrics {
                scaled_jacobian: t.scaled_jacobian,
                inverted: t.inverted,
                angles: t.angles,
            }
        }
        [a, b, c, d] => {
            let p = [a, b, c, d];
            let (l, len) = quad_edges(&p);
            let q = quad_corners(&p, &l, &len);
            ConditionMetrics {
                scaled_jacobian: q.min_sj,
                inverted: q.inverted,
                angles: q.angles,
            }
        }
        _ => ConditionMetrics {
            scaled_jacobian: f64::NAN,
            inverted: true,
            // No cosine added: both angles NaN, as element_metrics gives.
            angles: AngleRange::new(),
        },
    }
}

fn is_2d(p: &[DVec3]) -> bool {
    p.iter().all(|q| q.z == 0.0)
}

/// Cosine of the interior angle between the edge arriving at a corner and the edge leaving
/// it, as Verdict computes the angle: acos(-(a . b) / (|a| |b|)).
fn corner_cosine(arriving: DVec3, leaving: DVec3, la: f64, lb: f64) -> f64 {
    (-arriving.dot(leaving) / (la * lb)).clamp(-1.0, 1.0)
}

/// Smallest and largest interior angle from the corner cosines with two acos calls in all
/// (acos dominates the cost of a whole evaluation): acos is decreasing, and a reflex corner,
/// 360 - acos(c), is larger than every convex one.
struct AngleRange {
    convex: (f64, f64),
    reflex: (f64, f64),
}

impl AngleRange {
    fn new() -> AngleRange {
        let empty = (f64::INFINITY, f64::NEG_INFINITY);
        AngleRange {
            convex: empty,
            reflex: empty,
        }
    }

    fn add(&mut self, cosine: f64, reflex: bool) {
        let r = if reflex {
            &mut self.reflex
        } else {
            &mut self.convex
        };
        r.0 = r.0.min(cosine);
        r.1 = r.1.max(cosine);
    }

    fn min_deg(&self) -> f64 {
        if self.convex.1 >= -1.0 {
            self.convex.1.acos().to_degrees()
        } else if self.reflex.0 <= 1.0 {
            360.0 - self.reflex.0.acos().to_degrees()
        } else {
            f64::NAN
        }
    }

    fn max_deg(&self) -> f64 {
        if self.reflex.1 >= -1.0 {
            360.0 - self.reflex.1.acos().to_degrees()
        } else if self.convex.0 <= 1.0 {
            self.convex.0.acos().to_degrees()
        } else {
            f64::NAN
        }
    }
}

/// Cosine of the angle between two vectors.
fn vector_cosine(a: DVec3, b: DVec3) -> f64 {
    (a.dot(b) / (a.length() * b.length())).clamp(-1.0, 1.0)
}

/// Cosine of the acute angle between two lines with directions a and b, in [0, 1].
fn line_cosine(a: DVec3, b: DVec3) -> f64 {
    (a.dot(b).abs() / (a.length() * b.length())).clamp(0.0, 1.0)
}

/// What a quad's corners give: the part of its metrics eq. 18 reads (scaled Jacobian,
/// angles, inverted) and the corner areas taper needs. Shared by [`quad`] and
/// [`condition_metrics`], so both read the same values from the same operations.
struct QuadCorners {
    flat: bool,
    inverted: bool,
    min_sj: f64,
    min_corner: f64,
    corner_sum: f64,
    angles: AngleRange,
}

fn quad_corners(p: &[DVec3; 4], l: &[DVec3; 4], len: &[f64; 4]) -> QuadCorners {
    let flat = is_2d(p);
    let n = if flat {
        DVec3::Z
    } else {
        (l[0] - l[2]).cross(l[1] - l[3]).normalize_or_zero()
    };

    let mut inverted = n == DVec3::ZERO;
    let mut min_sj = f64::INFINITY;
    let mut min_corner = f64::INFINITY;
    let mut corner_sum = 0.0;
    let mut angles = AngleRange::new();
    for k in 0..4 {
        let prev = (k + 3) % 4;
        // Twice the signed area of the corner triangle at P_k.
        let alpha = n.dot(l[prev].cross(l[k]));
        let convex = if flat {
            orient(
                p[prev].truncate(),
                p[k].truncate(),
                p[(k + 1) % 4].truncate(),
            ) > 0
        } else {
            alpha > 0.0
        };
        inverted |= !convex;
        min_sj = min_sj.min(alpha / (len[prev] * len[k]));
        min_corner = min_corner.min(alpha);
        corner_sum += alpha;
        angles.add(corner_cosine(l[prev], l[k], len[prev], len[k]), alpha < 0.0);
    }
    QuadCorners {
        flat,
        inverted,
        min_sj,
        min_corner,
        corner_sum,
        angles,
    }
}

fn quad_edges(p: &[DVec3; 4]) -> ([DVec3; 4], [f64; 4]) {
    let l = [p[1] - p[0], p[2] - p[1], p[3] - p[2], p[0] - p[3]];
    let len = [l[0].length(), l[1].length(), l[2].length(), l[3].length()];
    (l, len)
}

fn quad(p: [DVec3; 4]) -> ElementMetrics {
    let (l, len) = quad_edges(&p);
    let d0 = p[2] - p[0];
    let d1 = p[3] - p[1];
    let area = 0.5 * d0.cross(d1).length();
    let QuadCorners {
        flat,
        inverted,
        min_sj,
        min_corner,
        corner_sum,
        angles,
    } = quad_corners(&p, &l, &len);
    let min_edge = len[0].min(len[1]).min(len[2]).min(len[3]);
    let max_edge = len[0].max(len[1]).max(len[2]).max(len[3]);

    let warpage = if flat {
        0.0
    } else {
        // The larger angle has the smaller cosine.
        let split02 = vector_cosine(l[0].cross(d0), d0.cross(p[3] - p[0]));
        let split13 = vector_cosine(l[1].cross(d1), d1.cross(p[0] - p[1]));
        split02.min(split13).acos().to_degrees()
    };

    let x1 = (p[1] + p[2]) - (p[0] + p[3]);
    let x2 = (p[2] + p[3]) - (p[0] + p[1]);
    let skew = 90.0 - line_cosine(x1, x2).acos().to_degrees();

    // A_k / (A / 2) with A = half the sum of the corner areas (exact for a planar quad,
    // and measured against the same normal as the corners in 3D).
    let taper = 1.0 - min_corner / (0.25 * corner_sum);

    ElementMetrics {
        min_length: area / d0.length().max(d1.length()),
        min_edge,
        max_edge,
        scaled_jacobian: min_sj,
        aspect_ratio: max_edge / min_edge,
        warpage_deg: Some(warpage),
        skew_deg: skew,
        taper: Some(taper),
        area,
        min_angle_deg: angles.min_deg(),
        max_angle_deg: angles.max_deg(),
        inverted,
    }
}

/// What a triangle's corners give: eq. 18's part of its metrics (scaled Jacobian, angles,
/// inverted) and its area. Shared by [`triangle`] and [`condition_metrics`].
struct TriangleCorners {
    area: f64,
    scaled_jacobian: f64,
    inverted: bool,
    angles: AngleRange,
}

fn triangle_edges(p: &[DVec3; 3]) -> ([DVec3; 3], [f64; 3]) {
    let l = [p[1] - p[0], p[2] - p[1], p[0] - p[2]];
    let len = [l[0].length(), l[1].length(), l[2].length()];
    (l, len)
}

fn triangle_corners(p: &[DVec3; 3], l: &[DVec3; 3], len: &[f64; 3]) -> TriangleCorners {
    let cross = l[0].cross(-l[2]);
    let area = 0.5 * cross.length();
    let flat = is_2d(p);
    let (twice_signed_area, inverted) = if flat {
        let o = orient(p[0].truncate(), p[1].truncate(), p[2].truncate());
        (cross.z, o <= 0)
    } else {
        (2.0 * area, area == 0.0)
    };

    let mut angles = AngleRange::new();
    for k in 0..3 {
        let prev = (k + 2) % 3;
        angles.add(corner_cosine(l[prev], l[k], len[prev], len[k]), false);
    }
    let max_product = (len[0] * len[1]).max(len[1] * len[2]).max(len[2] * len[0]);
    TriangleCorners {
        area,
        scaled_jacobian: (2.0 / 3f64.sqrt()) * twice_signed_area / max_product,
        inverted,
        angles,
    }
}

fn triangle(p: [DVec3; 3]) -> ElementMetrics {
    let (l, len) = triangle_edges(&p);
    let TriangleCorners {
        area,
        scaled_jacobian,
        inverted,
        angles,
    } = triangle_corners(&p, &l, &len);
    let min_edge = len[0].min(len[1]).min(len[2]);
    let max_edge = len[0].max(len[1]).max(len[2]);

    let m01 = 0.5 * (p[0] + p[1]);
    let m12 = 0.5 * (p[1] + p[2]);
    let m20 = 0.5 * (p[2] + p[0]);
    // The smallest of the three median-midline angles has the largest cosine.
    let c0 = line_cosine(m12 - p[0], m20 - m01);
    let c1 = line_cosine(m20 - p[1], m12 - m01);
    let c2 = line_cosine(m01 - p[2], m20 - m12);

    ElementMetrics {
        min_length: 2.0 * area / max_edge,
        min_edge,
        max_edge,
        scaled_jacobian,
        aspect_ratio: max_edge / min_edge,
        warpage_deg: None,
        skew_deg: 90.0 - c0.max(c1).max(c2).acos().to_degrees(),
        taper: None,
        area,
        min_angle_deg: angles.min_deg(),
        max_angle_deg: angles.max_deg(),
        inverted,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts2(c: &[(f64, f64)]) -> Vec<DVec3> {
        c.iter().map(|&(x, y)| DVec3::new(x, y, 0.0)).collect()
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }

    #[test]
    fn unit_square_is_ideal() {
        let m = element_metrics(&pts2(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]));
        assert!(!m.inverted);
        assert!(close(m.scaled_jacobian, 1.0));
        assert!(close(m.area, 1.0));
        assert!(close(m.min_length, 1.0 / 2f64.sqrt()));
        assert_eq!(m.warpage_deg, Some(0.0));
        assert_eq!(m.taper, Some(0.0));
        assert_eq!(m.skew_deg, 0.0);
        assert!(close(m.min_angle_deg, 90.0) && close(m.max_angle_deg, 90.0));
    }

    #[test]
    fn equilateral_triangle_is_ideal() {
        let h = 3f64.sqrt() / 2.0;
        let m = element_metrics(&pts2(&[(0.0, 0.0), (1.0, 0.0), (0.5, h)]));
        assert!(!m.inverted);
        assert!(close(m.scaled_jacobian, 1.0));
        assert!(close(m.min_length, h), "smallest altitude");
        assert!(m.skew_deg.abs() < 1e-12);
        assert!(close(m.min_angle_deg, 60.0) && close(m.max_angle_deg, 60.0));
        assert_eq!((m.warpage_deg, m.taper), (None, None));
    }

    #[test]
    fn clockwise_2d_elements_are_inverted() {
        let q = element_metrics(&pts2(&[(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 0.0)]));
        assert!(q.inverted && q.scaled_jacobian < 0.0);
        let t = element_metrics(&pts2(&[(0.0, 0.0), (0.0, 1.0), (1.0, 0.0)]));
        assert!(t.inverted && t.scaled_jacobian < 0.0);
    }

    #[test]
    fn concave_quad_is_inverted_with_a_reflex_angle() {
        // Arrowhead: P2 pushed inside, the corner there is reflex.
        let m = element_metrics(&pts2(&[(0.0, 0.0), (2.0, 0.0), (0.5, 0.5), (0.0, 2.0)]));
        assert!(m.inverted);
        assert!(m.scaled_jacobian < 0.0);
        // The edges at P2 meet at acos(-0.6); the interior angle is the reflex one.
        let reflex = 360.0 - (-0.6f64).acos().to_degrees();
        assert!(close(m.max_angle_deg, reflex), "{}", m.max_angle_deg);
    }

    #[test]
    fn collinear_corner_is_degenerate_exactly() {
        // P1 lies on the segment P0-P2: a zero corner, found by the exact predicate.
        let m = element_metrics(&pts2(&[(0.0, 0.0), (0.1, 0.1), (0.3, 0.3), (0.0, 1.0)]));
        assert!(m.inverted);
    }

    #[test]
    fn folded_3d_quad_has_warpage_and_bow_tie_is_inverted() {
        // A unit square with P3 lifted by 1: the two halves of the split along P0-P2 have
        // normals (0, 0, 1) and (1, -1, 1) / sqrt 3.
        let p = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 1.0),
        ];
        let m = element_metrics(&p);
        assert!(!m.inverted);
        let w02 = (1.0 / 3f64.sqrt()).acos().to_degrees();
        assert!(m.warpage_deg.unwrap() >= w02 - 1e-12);
        // A bow tie in 3D: corners alternate against the centre normal.
        let b = [
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(0.0, 1.0, 1.0),
        ];
        assert!(element_metrics(&b).inverted);
    }

    #[test]
    fn degenerate_input_does_not_panic() {
        let m = element_metrics(&pts2(&[(0.0, 0.0), (0.0, 0.0), (1.0, 1.0), (0.0, 1.0)]));
        assert!(m.inverted);
        let m = element_metrics(&[DVec3::ZERO; 3]);
        assert!(m.inverted);
        let m = element_metrics(&[DVec3::ZERO; 5]);
        assert!(m.inverted && m.area.is_nan());
    }
}

#[cfg(test)]
mod properties {
    use super::*;
    use proptest::prelude::*;

    fn point() -> impl Strategy<Value = DVec3> {
        (-10.0..10.0f64, -10.0..10.0f64, -3.0..3.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
    }

    fn near(a: f64, b: f64, scale: f64) -> bool {
        (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-7 * scale.max(a.abs()).max(1.0)
    }

    proptest! {
        #[test]
        fn any_corners_give_an_answer_without_panicking(
            p in prop::collection::vec(point(), 0..6),
        ) {
            let m = element_metrics(&p);
            if p.len() != 3 && p.len() != 4 {
                prop_assert!(m.inverted);
            }
        }

        #[test]
        fn a_rigid_motion_and_scaling_change_only_what_they_should(
            p in prop::collection::vec(point(), 4),
            shift in point(),
            turn in 0.0..std::f64::consts::TAU,
            scale in 0.1..10.0f64,
        ) {
            let a = element_metrics(&p);
            prop_assume!(!a.inverted && a.area > 1e-3);
            let (s, c) = turn.sin_cos();
            // A turn about the x axis, so that every element stays 3D.
            let moved: Vec<DVec3> = p
                .iter()
                .map(|q| DVec3::new(q.x, c * q.y - s * q.z, s * q.y + c * q.z) * scale + shift)
                .collect();
            prop_assume!(!is_2d(&p) && !is_2d(&moved));
            let b = element_metrics(&moved);
            prop_assert!(!b.inverted);
            prop_assert!(near(b.min_length, a.min_length * scale, scale));
            prop_assert!(near(b.max_edge, a.max_edge * scale, scale));
            prop_assert!(near(b.area, a.area * scale * scale, scale * scale));
            prop_assert!(near(b.scaled_jacobian, a.scaled_jacobian, 1.0));
            prop_assert!(near(b.aspect_ratio, a.aspect_ratio, 1.0));
            prop_assert!(near(b.skew_deg, a.skew_deg, 90.0));
            prop_assert!(near(b.min_angle_deg, a.min_angle_deg, 180.0));
            prop_assert!(near(b.max_angle_deg, a.max_angle_deg, 180.0));
            prop_assert!(near(b.warpage_deg.unwrap(), a.warpage_deg.unwrap(), 180.0));
            prop_assert!(near(b.taper.unwrap(), a.taper.unwrap(), 1.0));
        }

        #[test]
        fn convex_counter_clockwise_2d_quads_are_valid(
            r in prop::collection::vec(0.5..2.0f64, 4),
            start in 0.0..std::f64::consts::TAU,
            gaps in prop::collection::vec(0.3..1.2f64, 4),
        ) {
            // Corners at increasing angles around the origin, the gaps making one full turn:
            // a simple counter-clockwise quad, convex or concave.
            let total: f64 = gaps.iter().sum();
            let mut angle = start;
            let mut p = Vec::new();
            for k in 0..4 {
                p.push(DVec3::new(r[k] * angle.cos(), r[k] * angle.sin(), 0.0));
                angle += gaps[k] / total * std::f64::consts::TAU;
            }
            let m = element_metrics(&p);
            // The corner sum of a simple quad is 360 degrees with reflex corners counted as
            // such; a convex one has every corner below 180 and is not inverted.
            if m.max_angle_deg < 180.0 {
                prop_assert!(!m.inverted);
                prop_assert!(m.scaled_jacobian > 0.0);
                prop_assert!(m.taper.unwrap() < 1.0);
            } else {
                prop_assert!(m.inverted);
            }
        }
    }
}
