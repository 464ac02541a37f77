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

/// Element bounding boxes in a uniform grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementLocator {
    lo: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl ElementLocator {
    /// Bins every element of `mesh` (which must have at least one element).
    pub fn new(mesh: &Mesh) -> ElementLocator {
        let (lo, hi) = crate::geom::polygon::bounds(&mesh.nodes);
        let ext = (hi - lo).max(DVec2::splat(f64::MIN_POSITIVE));
        let ne = mesh.elements.len().max(1) as f64;
        // About two elements per cell on a uniform mesh.
        let cell = (ext.x * ext.y / (0.5 * ne))
            .sqrt()
            .max(ext.x.max(ext.y) / 4096.0);
        let nx = (ext.x / cell) as usize + 1;
        let ny = (ext.y / cell) as usize + 1;
        let mut loc = ElementLocator {
            lo,
            cell,
            nx,
            ny,
            start: Vec::new(),
            items: Vec::new(),
        };
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for e in 0..mesh.elements.len() {
            let (a, b) = crate::geom::polygon::bounds(&mesh.element_uv(e).collect::<Vec<_>>());
            let (x0, y0) = loc.cell_of(a);
            let (x1, y1) = loc.cell_of(b);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    pairs.push(((y * nx + x) as u32, e as u32));
                }
            }
        }
        pairs.sort_unstable();
        loc.start = vec![0; nx * ny + 1];
        for &(c, _) in &pairs {
            loc.start[c as usize + 1] += 1;
        }
        for c in 0..nx * ny {
            loc.start[c + 1] += loc.start[c];
        }
        loc.items = pairs.into_iter().map(|p| p.1).collect();
        loc
    }

    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let q = ((p - self.lo) / self.cell).floor();
        (
            (q.x.max(0.0) as usize).min(self.nx - 1),
            (q.y.max(0.0) as usize).min(self.ny - 1),
        )
    }

    /// The element holding `p` (inside or on its boundary), or `None` when `p` lies outside
    /// the mesh or is not finite.
    pub fn locate(&self, mesh: &Mesh, p: DVec2) -> Option<usize> {
        if !p.is_finite() {
            return None;
        }
        let q = (p - self.lo) / self.cell;
        if q.x < 0.0 || q.y < 0.0 || q.x >= self.nx as f64 || q.y >= self.ny as f64 {
            return None;
        }
        let (x, y) = self.cell_of(p);
        let c = y * self.nx + x;
        self.items[self.start[c] as usize..self.start[c + 1] as usize]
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
