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
        let nx = ((ext.x / cell) as usize + 1).max(1);
        let ny = ((ext.y / cell) as usize + 1).max(1);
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
        // Truncation is the floor once negatives are clamped to 0, and much cheaper than
        // `floor` (a library call on baseline x86-64), which every query paid.
        let clamp = |v: f64, n: usize| (v.max(0.0) as usize).min(n - 1);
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
    /// Bin entry g stands for elements `groups[g]..groups[g + 1]`; empty when every
    /// element is binned alone.
    groups: Vec<u32>,
}

impl ElementLocator {
    /// Bins every element of `mesh`.
    pub fn new(mesh: &Mesh) -> ElementLocator {
        let boxes: Vec<(DVec2, DVec2)> = (0..mesh.elements.len())
            .map(|e| element_box(mesh, e))
            .collect();
        ElementLocator {
            bins: BoxBins::build(&boxes, typical_size(&boxes)),
            groups: Vec::new(),
        }
    }

    /// Bins runs of consecutive elements together: run g is elements
    /// `groups[g]..groups[g + 1]` (ascending, the last entry the element count), binned by
    /// the union of their boxes. The background mesh bins each coarse element's pieces as
    /// one, a quarter of the entries to build; [`ElementLocator::locate`] answers exactly
    /// as with every element binned alone, since a point inside a piece is inside the
    /// union of the boxes.
    pub fn grouped(mesh: &Mesh, groups: &[u32]) -> ElementLocator {
        let boxes: Vec<(DVec2, DVec2)> = groups
            .windows(2)
            .map(|w| {
                (w[0] as usize..w[1] as usize)
                    .map(|e| element_box(mesh, e))
                    .reduce(|(a, b), (c, d)| (a.min(c), b.max(d)))
                    .unwrap_or((DVec2::ZERO, DVec2::ZERO))
            })
            .collect();
        ElementLocator {
            bins: BoxBins::build(&boxes, typical_size(&boxes)),
            groups: groups.to_vec(),
        }
    }

    /// The element holding `p` (inside or on its boundary), or `None` when `p` lies outside
    /// the mesh or is not finite.
    pub fn locate(&self, mesh: &Mesh, p: DVec2) -> Option<usize> {
        if !p.is_finite() {
            return None;
        }
        let found = |e: usize| element_holds(mesh, e, p);
        if self.groups.is_empty() {
            return self
                .bins
                .at(p)
                .iter()
                .map(|&e| e as usize)
                .find(|&e| found(e));
        }
        // Groups are runs of ascending elements and the cell lists them in ascending order,
        // so the first hit is the lowest element holding p, as when binned alone.
        self.bins.at(p).iter().find_map(|&g| {
            let (a, b) = (self.groups[g as usize], self.groups[g as usize + 1]);
            (a as usize..b as usize).find(|&e| found(e))
        })
    }
}

/// The bounding box of element `e`.
fn element_box(mesh: &Mesh, e: usize) -> (DVec2, DVec2) {
    let c = crate::mesh::corners(&mesh.elements[e]);
    let first = mesh.nodes[c[0] as usize];
    c[1..].iter().fold((first, first), |(lo, hi), &k| {
        let p = mesh.nodes[k as usize];
        (lo.min(p), hi.max(p))
    })
}

/// The mean largest side of the boxes: the locator's cell size.
fn typical_size(boxes: &[(DVec2, DVec2)]) -> f64 {
    let sum: f64 = boxes.iter().map(|(a, b)| (*b - *a).max_element()).sum();
    sum / boxes.len().max(1) as f64
}

/// The corners of element `e`, and how many there are (3 or 4).
fn element_corners(mesh: &Mesh, e: usize) -> ([DVec2; 4], usize) {
    let el = &mesh.elements[e];
    let n = corner_count(el);
    let mut c = [DVec2::ZERO; 4];
    for (k, p) in c.iter_mut().enumerate().take(n) {
        *p = mesh.nodes[el[k] as usize];
    }
    (c, n)
}

/// Exact test: `p` is inside or on the boundary of the (convex, counter-clockwise) element.
pub fn element_holds(mesh: &Mesh, e: usize, p: DVec2) -> bool {
    let (c, n) = element_corners(mesh, e);
    (0..n).all(|k| orient(c[k], c[(k + 1) % n], p) >= 0)
}

/// Interpolation weights of the element's corners at `p` (which it holds): linear shape
/// functions on a triangle, bilinear on a quad at the natural coordinates found by
/// [`inverse_bilinear`]. The weights sum to 1 (paper-notes item 4: no factor 1/4).
pub fn shape_weights(mesh: &Mesh, e: usize, p: DVec2) -> [f64; 4] {
    let (q, n) = element_corners(mesh, e);
    if n == 3 {
        let b = barycentric(q[0], q[1], q[2], p);
        return [b[0], b[1], b[2], 0.0];
    }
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
    fn grouped_locator_answers_as_the_plain_one() {
        // The background mesh bins each coarse element's pieces as one run; every query
        // must find the same element as with every piece binned alone.
        let outer = crate::field::tests::annulus_sector(100.0, 160.0, 120.0, 5.0);
        let bg = crate::field::background::background_mesh(&outer, 5.0).unwrap();
        let m = &bg.mesh;
        let (plain, grouped) = (
            ElementLocator::new(m),
            ElementLocator::grouped(m, &bg.children),
        );
        let mut rnd = crate::test_random::uniform(0x2545f4914f6cdd1d);
        let mut inside = 0;
        for _ in 0..4000 {
            let p = DVec2::new(-90.0 + 260.0 * rnd(), -10.0 + 170.0 * rnd());
            let e = plain.locate(m, p);
            assert_eq!(grouped.locate(m, p), e, "{p}");
            inside += e.is_some() as usize;
        }
        // Points on nodes and edge midpoints (shared by several pieces) too.
        for p in &m.nodes {
            assert_eq!(grouped.locate(m, *p), plain.locate(m, *p), "{p}");
        }
        assert!(inside > 1000, "{inside} of 4000 inside");
    }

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
