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

/// Boxes binned in a dense uniform grid of square cells over their union, built at once in
/// compressed rows (counts, prefix sums, fill): no hashing and one allocation per array,
/// which made the cross field's locator and boundary index several times cheaper than a
/// map of cells. Within a cell the ids keep their order, ascending.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct BoxBins {
    cell: f64,
    origin: DVec2,
    nx: usize,
    ny: usize,
    /// Cell c holds `ids[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    ids: Vec<u32>,
}

impl BoxBins {
    /// Bins the boxes `(lo, hi)`, box i under id i, in cells of about `typical` a side, but
    /// coarse enough that the largest box spans at most 64 cells a side (a long diagonal CAD
    /// edge would otherwise fill thousands) and that there are at most 8 cells per box
    /// (a thin diagonal face would otherwise have a mostly empty grid).
    pub(crate) fn build(boxes: &[(DVec2, DVec2)], typical: f64) -> BoxBins {
        if boxes.is_empty() {
            return BoxBins::default();
        }
        let (mut lo, mut hi) = (boxes[0].0, boxes[0].1);
        let mut largest = 0.0f64;
        for (a, b) in boxes {
            lo = lo.min(*a);
            hi = hi.max(*b);
            largest = largest.max((*b - *a).max_element());
        }
        let ext = hi - lo;
        let cap = 8.0 * boxes.len() as f64 + 64.0;
        let cell = typical
            .max(largest / 64.0)
            .max((ext.x * ext.y / cap).sqrt())
            .max(ext.max_element() / cap)
            .max(f64::MIN_POSITIVE);
        let nx = ((ext.x / cell).floor() as usize + 1).max(1);
        let ny = ((ext.y / cell).floor() as usize + 1).max(1);
        let mut bins = BoxBins {
            cell,
            origin: lo,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            ids: Vec::new(),
        };
        let ranges: Vec<Option<[usize; 4]>> =
            boxes.iter().map(|(a, b)| bins.range(*a, *b)).collect();
        for r in ranges.iter().flatten() {
            for y in r[2]..=r[3] {
                for x in r[0]..=r[1] {
                    bins.start[y * nx + x + 1] += 1;
                }
            }
        }
        for c in 0..nx * ny {
            bins.start[c + 1] += bins.start[c];
        }
        let mut fill = bins.start.clone();
        bins.ids = vec![0; bins.start[nx * ny] as usize];
        for (id, r) in ranges.iter().enumerate() {
            let Some(r) = r else { continue };
            for y in r[2]..=r[3] {
                for x in r[0]..=r[1] {
                    let c = y * nx + x;
                    bins.ids[fill[c] as usize] = id as u32;
                    fill[c] += 1;
                }
            }
        }
        bins
    }

    /// The cells [x0, x1] x [y0, y1] meeting the box [lo, hi], or `None` when it misses the
    /// grid or is not finite.
    fn range(&self, lo: DVec2, hi: DVec2) -> Option<[usize; 4]> {
        if self.nx == 0 {
            return None;
        }
        let a = (lo - self.origin) / self.cell;
        let b = (hi - self.origin) / self.cell;
        if !(a.is_finite() && b.is_finite())
            || b.x < 0.0
            || b.y < 0.0
            || a.x >= self.nx as f64
            || a.y >= self.ny as f64
        {
            return None;
        }
        let clamp = |v: f64, n: usize| (v.floor().max(0.0) as usize).min(n - 1);
        Some([
            clamp(a.x, self.nx),
            clamp(b.x, self.nx),
            clamp(a.y, self.ny),
            clamp(b.y, self.ny),
        ])
    }

    /// The ids in the cell holding `p`.
    pub(crate) fn at(&self, p: DVec2) -> &[u32] {
        match self.range(p, p) {
            Some([x, _, y, _]) => {
                let c = y * self.nx + x;
                &self.ids[self.start[c] as usize..self.start[c + 1] as usize]
            }
            None => &[],
        }
    }

    /// Whether `f` is true for any id in a cell meeting the box [lo, hi] (ids may repeat).
    pub(crate) fn any_in(&self, lo: DVec2, hi: DVec2, mut f: impl FnMut(usize) -> bool) -> bool {
        let Some([x0, x1, y0, y1]) = self.range(lo, hi) else {
            return false;
        };
        for y in y0..=y1 {
            let row = y * self.nx;
            let cells = &self.ids[self.start[row + x0] as usize..self.start[row + x1 + 1] as usize];
            if cells.iter().any(|&i| f(i as usize)) {
                return true;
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
        let boxes: Vec<(DVec2, DVec2)> = mesh
            .elements
            .iter()
            .map(|e| {
                let c = crate::mesh::corners(e);
                let first = mesh.nodes[c[0] as usize];
                c[1..].iter().fold((first, first), |(lo, hi), &k| {
                    let p = mesh.nodes[k as usize];
                    (lo.min(p), hi.max(p))
                })
            })
            .collect();
        let sum: f64 = boxes.iter().map(|(a, b)| (*b - *a).max_element()).sum();
        let typical = sum / boxes.len().max(1) as f64;
        ElementLocator {
            bins: BoxBins::build(&boxes, typical),
        }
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
