//! The face's surface map (u, v) -> (x, y, z): the format's piecewise-linear triangulation,
//! or a host callback through the C API. Nodes get 3D positions and quality is measured in
//! 3D. A node the map does not cover, or a map that answers with non-finite values, is an
//! error naming the node: never a half-mapped mesh.

use crate::error::{Error, Result};
use crate::face::SurfaceMap;
use glam::{DVec2, DVec3};

/// Any map from the parameter space to 3D.
pub trait SurfaceEval: Sync {
    /// The 3D point at (u, v), or None when the map is not defined there.
    fn eval(&self, uv: DVec2) -> Option<DVec3>;

    /// The 3D point at (u, v), or why there is none, in words that complete "the map ...
    /// for node i" (a host callback says what it returned rather than "does not cover").
    fn map_point(&self, uv: DVec2) -> std::result::Result<DVec3, String> {
        self.eval(uv).ok_or_else(|| "does not cover".to_string())
    }

    /// The format's piecewise-linear map behind this one, when it is one: its metric is
    /// then known exactly per triangle (`crate::metric`), not by sampling.
    fn triangulation(&self) -> Option<&SurfaceMap> {
        None
    }
}

/// Point location over the triangles of a `SurfaceMap`, by a uniform grid of their boxes.
pub struct TriangulatedSurface<'a> {
    map: &'a SurfaceMap,
    lo: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<u32>>,
    /// How far outside every triangle (relative to the map's extent) a point may be and
    /// still be mapped by its nearest triangle: host loops and their triangulation come from
    /// the same CAD tessellation but are rounded independently.
    tolerance: f64,
}

impl<'a> TriangulatedSurface<'a> {
    pub fn new(map: &'a SurfaceMap) -> TriangulatedSurface<'a> {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for p in &map.uv {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let ext = (hi - lo).max(DVec2::splat(f64::MIN_POSITIVE));
        let n = map.triangles.len().max(1) as f64;
        let cell = (ext.x * ext.y / n)
            .sqrt()
            .max(ext.x.max(ext.y) / (4.0 * n))
            .max(f64::MIN_POSITIVE);
        let nx = ((ext.x / cell) as usize + 1).clamp(1, 4096);
        let ny = ((ext.y / cell) as usize + 1).clamp(1, 4096);
        let cell = (ext.x / nx as f64)
            .max(ext.y / ny as f64)
            .max(f64::MIN_POSITIVE);
        let mut s = TriangulatedSurface {
            map,
            lo,
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
            tolerance: 1e-6 * ext.x.max(ext.y),
        };
        for (t, tri) in map.triangles.iter().enumerate() {
            let pts = tri.map(|k| map.uv[k as usize]);
            let (a, b) = (
                pts[0].min(pts[1]).min(pts[2]),
                pts[0].max(pts[1]).max(pts[2]),
            );
            let (x0, y0) = s.cell_of(a - DVec2::splat(s.tolerance));
            let (x1, y1) = s.cell_of(b + DVec2::splat(s.tolerance));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    s.cells[y * nx + x].push(t as u32);
                }
            }
        }
        s
    }

    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let f = |v: f64, n: usize| ((v / self.cell).max(0.0) as usize).min(n - 1);
        (f(p.x - self.lo.x, self.nx), f(p.y - self.lo.y, self.ny))
    }
}

/// Barycentric coordinates of p in triangle (a, b, c), None for a degenerate triangle.
fn barycentric(a: DVec2, b: DVec2, c: DVec2, p: DVec2) -> Option<[f64; 3]> {
    let d = (b - a).perp_dot(c - a);
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    let l1 = (p - a).perp_dot(c - a) / d;
    let l2 = (b - a).perp_dot(p - a) / d;
    Some([1.0 - l1 - l2, l1, l2])
}

impl SurfaceEval for TriangulatedSurface<'_> {
    fn triangulation(&self) -> Option<&SurfaceMap> {
        Some(self.map)
    }

    fn eval(&self, p: DVec2) -> Option<DVec3> {
        let (x, y) = self.cell_of(p);
        // The triangle holding p, else the one it lies nearest outside of (within tolerance).
        let mut best: Option<(f64, usize, [f64; 3])> = None;
        for &t in &self.cells[y * self.nx + x] {
            let tri = self.map.triangles[t as usize];
            let [a, b, c] = tri.map(|k| self.map.uv[k as usize]);
            let Some(l) = barycentric(a, b, c, p) else {
                continue;
            };
            let outside = -l.iter().copied().fold(f64::INFINITY, f64::min);
            let scale = (b - a).length().max((c - a).length());
            let gap = outside.max(0.0) * scale;
            if gap <= self.tolerance && best.is_none_or(|(g, bt, _)| (gap, t as usize) < (g, bt)) {
                best = Some((gap, t as usize, l));
            }
        }
        let (_, t, l) = best?;
        let tri = self.map.triangles[t];
        let l = l.map(|v| v.max(0.0));
        let sum = l[0] + l[1] + l[2];
        let q = (0..3)
            .map(|k| l[k] / sum * self.map.xyz[tri[k] as usize])
            .sum::<DVec3>();
        Some(q)
    }
}

/// 3D positions of `nodes` under `map`.
pub fn map_nodes(nodes: &[DVec2], map: &dyn SurfaceEval) -> Result<Vec<DVec3>> {
    nodes
        .iter()
        .enumerate()
        .map(|(i, &p)| match map.map_point(p) {
            Ok(q) if q.is_finite() => Ok(q),
            Ok(q) => Err(Error::InvalidSurface(format!(
                "the map gives a non-finite point {q} for node {i} at ({}, {})",
                p.x, p.y
            ))),
            Err(why) => Err(Error::InvalidSurface(format!(
                "the map {why} node {i} at ({}, {})",
                p.x, p.y
            ))),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit square as two triangles, lifted onto the plane z = 2x + 3y.
    fn square() -> SurfaceMap {
        let uv = vec![DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        let xyz = uv
            .iter()
            .map(|p| DVec3::new(p.x, p.y, 2.0 * p.x + 3.0 * p.y))
            .collect();
        SurfaceMap {
            uv,
            xyz,
            triangles: vec![[0, 1, 2], [0, 2, 3]],
        }
    }

    #[test]
    fn linear_maps_are_reproduced_inside_and_refused_outside() {
        let m = square();
        let s = TriangulatedSurface::new(&m);
        for p in [
            DVec2::new(0.25, 0.5),
            DVec2::new(0.9, 0.1),
            DVec2::ZERO,
            DVec2::ONE,
        ] {
            let q = s.eval(p).unwrap();
            assert!((q.z - (2.0 * p.x + 3.0 * p.y)).abs() < 1e-12, "{p} -> {q}");
        }
        assert!(s.eval(DVec2::new(1.5, 0.5)).is_none());
        let e = map_nodes(&[DVec2::new(0.5, 0.5), DVec2::new(3.0, 3.0)], &s).unwrap_err();
        assert!(e.to_string().contains("node 1"), "{e}");
    }
}
