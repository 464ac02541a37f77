//! Steps 2 and 7-8 of Algorithm I: finding the background element that holds a point, and
//! the point's natural coordinates in it.
//!
//! The paper's "voxel" field is the set of element bounding boxes; here they are binned in a
//! uniform grid, so a query tests only the few elements whose boxes share the point's cell,
//! each with an exact point-in-element test (the orientation predicate). The first element
//! in index order that holds the point wins, so a point on a shared edge always gets the
//! same element.

use crate::geom::predicates::orient;
use crate::mesh::{corner_count, Mesh};
use glam::DVec2;
use std::collections::HashMap;

/// Boxes binned in a uniform grid of square cells, stored sparsely: only cells that hold
/// something exist. The map is only looked up, never iterated, so its order decides nothing;
/// within a cell the ids keep their insertion order.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct BoxBins {
    cell: f64,
    map: HashMap<(i64, i64), Vec<u32>>,
}

impl BoxBins {
    /// Bins for boxes of typical size `typical` whose largest is `largest`: cells of about
    /// the typical size, but coarse enough that the largest box spans at most 64 cells a
    /// side (a long diagonal CAD edge would otherwise fill thousands).
    pub(crate) fn new(typical: f64, largest: f64) -> BoxBins {
        let cell = typical.max(largest / 64.0).max(f64::MIN_POSITIVE);
        BoxBins {
            cell,
            map: HashMap::new(),
        }
    }

    fn key(&self, p: DVec2) -> (i64, i64) {
        // Saturating float-to-int casts: a far-away point gets an edge cell, never a panic.
        (
            (p.x / self.cell).floor() as i64,
            (p.y / self.cell).floor() as i64,
        )
    }

    pub(crate) fn insert(&mut self, id: u32, lo: DVec2, hi: DVec2) {
        let (x0, y0) = self.key(lo);
        let (x1, y1) = self.key(hi);
        for y in y0..=y1 {
            for x in x0..=x1 {
                self.map.entry((x, y)).or_default().push(id);
            }
        }
    }

    /// The ids in the cell holding `p`.
    pub(crate) fn at(&self, p: DVec2) -> &[u32] {
        self.map.get(&self.key(p)).map_or(&[], |v| v.as_slice())
    }

    /// Whether `f` is true for any id in a cell meeting the box [lo, hi] (ids may repeat).
    pub(crate) fn any_in(&self, lo: DVec2, hi: DVec2, mut f: impl FnMut(usize) -> bool) -> bool {
        let (x0, y0) = self.key(lo);
        let (x1, y1) = self.key(hi);
        for y in y0..=y1 {
            for x in x0..=x1 {
                if let Some(v) = self.map.get(&(x, y)) {
                    if v.iter().any(|&i| f(i as usize)) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// Element bounding boxes (the paper's voxel cells) binned in a uniform grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementLocator {
    bins: BoxBins,
}

impl ElementLocator {
    /// Bins every element of `mesh`.
    pub fn new(mesh: &Mesh) -> ElementLocator {
        let boxes: Vec<(DVec2, DVec2)> = (0..mesh.elements.len())
            .map(|e| crate::geom::polygon::bounds(&mesh.element_uv(e).collect::<Vec<_>>()))
            .collect();
        let sizes = boxes.iter().map(|(a, b)| (*b - *a).max_element());
        let (sum, largest) = sizes.fold((0.0, 0.0f64), |(s, m), x| (s + x, m.max(x)));
        let typical = sum / boxes.len().max(1) as f64;
        let mut bins = BoxBins::new(typical, largest);
        for (e, (a, b)) in boxes.iter().enumerate() {
            bins.insert(e as u32, *a, *b);
        }
        ElementLocator { bins }
    }

    /// The element holding `p` (inside or on its boundary), or `None` when `p` lies outside
    /// the mesh or is not finite.
    pub fn locate(&self, mesh: &Mesh, p: DVec2) -> Option<usize> {
        if !p.is_finite() {
            return None;
        }
        self.bins
            .at(p)
            .iter()
            .map(|&e| e as usize)
            .find(|&e| element_holds(mesh, e, p))
    }
}

/// Exact test: `p` is inside or on the boundary of the (convex, counter-clockwise) element.
pub fn element_holds(mesh: &Mesh, e: usize, p: DVec2) -> bool {
    let c: Vec<DVec2> = mesh.element_uv(e).collect();
    (0..c.len()).all(|k| orient(c[k], c[(k + 1) % c.len()], p) >= 0)
}

/// Interpolation weights of the element's corners at `p` (which it holds): linear shape
/// functions on a triangle, bilinear on a quad at the natural coordinates found by
/// [`inverse_bilinear`]. The weights sum to 1 (paper-notes item 4: no factor 1/4).
pub fn shape_weights(mesh: &Mesh, e: usize, p: DVec2) -> [f64; 4] {
    let c: Vec<DVec2> = mesh.element_uv(e).collect();
    if corner_count(&mesh.elements[e]) == 3 {
        let b = barycentric(c[0], c[1], c[2], p);
        return [b[0], b[1], b[2], 0.0];
    }
    let q = [c[0], c[1], c[2], c[3]];
    match inverse_bilinear(q, p) {
        Some((xi, eta)) => bilinear(xi, eta),
        None => {
            // Newton did not converge (a nearly degenerate quad): interpolate linearly on
            // whichever half holds the point, which is still exact at the corners.
            if orient(q[0], q[2], p) >= 0 {
                let b = barycentric(q[0], q[2], q[3], p);
                [b[0], 0.0, b[1], b[2]]
            } else {
                let b = barycentric(q[0], q[1], q[2], p);
                [b[0], b[1], b[2], 0.0]
            }
        }
    }
}

fn barycentric(a: DVec2, b: DVec2, c: DVec2, p: DVec2) -> [f64; 3] {
    let area = (b - a).perp_dot(c - a);
    let wa = (b - p).perp_dot(c - p) / area;
    let wb = (c - p).perp_dot(a - p) / area;
    [wa, wb, 1.0 - wa - wb]
}

/// Bilinear shape functions at (xi, eta) for corners at (-1,-1), (1,-1), (1,1), (-1,1).
pub fn bilinear(xi: f64, eta: f64) -> [f64; 4] {
    [
        0.25 * (1.0 - xi) * (1.0 - eta),
        0.25 * (1.0 + xi) * (1.0 - eta),
        0.25 * (1.0 + xi) * (1.0 + eta),
        0.25 * (1.0 - xi) * (1.0 + eta),
    ]
}

/// Natural coordinates of `p` in the quad `q` (eqs. 6-8 with paper-notes item 5): Newton
/// from (0, 0) with the update [d xi, d eta] = -J^-1 [f, g], J22 = dg/d eta, stopping when
/// the residual is below 1e-12 of the quad's size. `None` when it does not converge in 30
/// steps or the Jacobian is singular.
pub fn inverse_bilinear(q: [DVec2; 4], p: DVec2) -> Option<(f64, f64)> {
    let size = q[0].distance(q[2]).max(q[1].distance(q[3]));
    let tol = 1e-12 * size;
    let (mut xi, mut eta) = (0.0f64, 0.0f64);
    for _ in 0..30 {
        let n = bilinear(xi, eta);
        let x = n[0] * q[0] + n[1] * q[1] + n[2] * q[2] + n[3] * q[3];
        let r = x - p; // (f, g)
        if r.length() <= tol {
            return Some((xi, eta));
        }
        // Columns d x / d xi and d x / d eta.
        let dxi = 0.25 * ((1.0 - eta) * (q[1] - q[0]) + (1.0 + eta) * (q[2] - q[3]));
        let deta = 0.25 * ((1.0 - xi) * (q[3] - q[0]) + (1.0 + xi) * (q[2] - q[1]));
        let det = dxi.perp_dot(deta);
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        // J^-1 r by Cramer's rule.
        let d_xi = -(r.perp_dot(deta)) / det;
        let d_eta = -(dxi.perp_dot(r)) / det;
        xi += d_xi;
        eta += d_eta;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::NO_NODE;

    #[test]
    fn newton_inverts_a_skewed_quad() {
        let q = [
            DVec2::new(0., 0.),
            DVec2::new(10., 1.),
            DVec2::new(12., 9.),
            DVec2::new(-1., 7.),
        ];
        for (xi, eta) in [
            (0.3, -0.7),
            (-1.0, -1.0),
            (0.99, 0.5),
            (0.0, 0.0),
            (-0.5, 1.0),
        ] {
            let n = bilinear(xi, eta);
            let p = n[0] * q[0] + n[1] * q[1] + n[2] * q[2] + n[3] * q[3];
            let (a, b) = inverse_bilinear(q, p).unwrap();
            assert!((a - xi).abs() < 1e-10 && (b - eta).abs() < 1e-10, "{a} {b}");
        }
    }

    #[test]
    fn locates_points_in_a_mixed_mesh() {
        // Two quads and a triangle.
        let nodes = vec![
            DVec2::new(0., 0.),
            DVec2::new(1., 0.),
            DVec2::new(2., 0.),
            DVec2::new(0., 1.),
            DVec2::new(1., 1.),
            DVec2::new(2., 1.),
            DVec2::new(1., 2.),
        ];
        let m = Mesh {
            nodes,
            elements: vec![[0, 1, 4, 3], [1, 2, 5, 4], [3, 4, 6, NO_NODE]],
            element_size: 1.0,
            ..Mesh::default()
        };
        let loc = ElementLocator::new(&m);
        assert_eq!(loc.locate(&m, DVec2::new(0.5, 0.5)), Some(0));
        assert_eq!(loc.locate(&m, DVec2::new(1.5, 0.2)), Some(1));
        assert_eq!(loc.locate(&m, DVec2::new(0.8, 1.5)), Some(2));
        // On the shared edge: the lower index wins.
        assert_eq!(loc.locate(&m, DVec2::new(1.0, 0.5)), Some(0));
        assert_eq!(loc.locate(&m, DVec2::new(1.9, 1.5)), None);
        assert_eq!(loc.locate(&m, DVec2::new(-5., 0.5)), None);
        assert_eq!(loc.locate(&m, DVec2::new(f64::NAN, 0.5)), None);
        let w = shape_weights(&m, 1, DVec2::new(1.5, 0.5));
        assert!(w.iter().all(|x| (x - 0.25).abs() < 1e-12), "{w:?}");
        let w = shape_weights(&m, 2, DVec2::new(1.0, 2.0));
        assert!((w[2] - 1.0).abs() < 1e-12 && w[3] == 0.0);
    }
}
