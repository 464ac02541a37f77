//! The constrained Delaunay triangulation of the loops and the interior points, by spade.
//! Only the plain CDT is used, never spade's refinement: refinement splits constraint edges,
//! and every loop node and segment is frozen.
//!
//! Triangles outside the outer loop and inside holes are dropped by a flood fill over the
//! triangle adjacency that flips inside/outside whenever it crosses a loop segment: loops
//! are simple and holes do not nest, so the parity of crossings is the answer and no
//! point-in-polygon test is needed.

use crate::error::{Error, Result};
use glam::DVec2;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation as _};
use std::collections::VecDeque;

/// Triangles over `points`, counter-clockwise.
#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    pub points: Vec<DVec2>,
    pub tris: Vec<[u32; 3]>,
}

/// Triangulates `points`, whose first `loop_sizes.iter().sum()` entries are the loops in
/// order (each closed implicitly), the rest interior points. Keeps the triangles inside.
pub fn triangulate(points: Vec<DVec2>, loop_sizes: &[usize]) -> Result<TriMesh> {
    let mut constraints: Vec<[usize; 2]> = Vec::new();
    let mut base = 0;
    for &n in loop_sizes {
        for i in 0..n {
            constraints.push([base + i, base + (i + 1) % n]);
        }
        base += n;
    }
    let verts: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p.x, p.y)).collect();
    let mut conflicts = 0usize;
    let cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::try_bulk_load_cdt(
        verts,
        constraints.clone(),
        |_| conflicts += 1,
    )
    .map_err(|e| Error::MeshingFailed(format!("triangulation refused a point: {e:?}")))?;
    if cdt.num_vertices() != points.len() {
        return Err(Error::Internal(format!(
            "triangulation merged points: {} in, {} vertices",
            points.len(),
            cdt.num_vertices()
        )));
    }
    if conflicts > 0 {
        return Err(Error::Internal(format!(
            "{conflicts} loop segment(s) conflict in the triangulation"
        )));
    }
    let mut tris: Vec<[u32; 3]> = cdt
        .inner_faces()
        .map(|f| {
            let v = f.vertices();
            [
                v[0].fix().index() as u32,
                v[1].fix().index() as u32,
                v[2].fix().index() as u32,
            ]
        })
        .collect();
    // spade's faces are counter-clockwise; make sure, since everything after relies on it.
    for t in &mut tris {
        let [a, b, c] = t.map(|k| points[k as usize]);
        if (b - a).perp_dot(c - a) < 0.0 {
            t.swap(1, 2);
        }
    }
    let inside = classify(&tris, &constraints)?;
    let mut tris: Vec<[u32; 3]> = tris
        .into_iter()
        .zip(inside)
        .filter_map(|(t, keep)| keep.then_some(t))
        .collect();
    let n_loop: usize = loop_sizes.iter().sum();
    let mut used = vec![false; points.len()];
    for t in &tris {
        for &k in t {
            used[k as usize] = true;
        }
    }
    if let Some(k) = used[..n_loop].iter().position(|u| !u) {
        return Err(Error::Internal(format!(
            "loop node {k} is in no triangle of the domain"
        )));
    }
    // An interior point that ended up outside (it should not) is dropped, not left as an
    // orphan node.
    if used.iter().any(|u| !u) {
        let mut remap = vec![u32::MAX; points.len()];
        let mut kept = Vec::with_capacity(points.len());
        for (i, p) in points.iter().enumerate() {
            if used[i] {
                remap[i] = kept.len() as u32;
                kept.push(*p);
            }
        }
        for t in &mut tris {
            *t = t.map(|k| remap[k as usize]);
        }
        return Ok(TriMesh { points: kept, tris });
    }
    Ok(TriMesh { points, tris })
}

/// Edge key (lo, hi).
fn key(a: u32, b: u32) -> (u32, u32) {
    (a.min(b), a.max(b))
}

/// For each triangle of the triangulation of the convex hull, whether it is inside the
/// domain: odd number of loop segments crossed from the hull's outside.
fn classify(tris: &[[u32; 3]], constraints: &[[usize; 2]]) -> Result<Vec<bool>> {
    let mut cons: Vec<(u32, u32)> = constraints
        .iter()
        .map(|c| key(c[0] as u32, c[1] as u32))
        .collect();
    cons.sort_unstable();
    let is_con = |e: (u32, u32)| cons.binary_search(&e).is_ok();
    let mut edges: Vec<((u32, u32), u32)> = Vec::with_capacity(tris.len() * 3);
    for (ti, t) in tris.iter().enumerate() {
        for k in 0..3 {
            edges.push((key(t[k], t[(k + 1) % 3]), ti as u32));
        }
    }
    edges.sort_unstable();
    // Every loop segment must be an edge of the triangulation, or the mesh would cut it.
    let mut found = 0usize;
    let mut i = 0;
    let mut nbr: Vec<Vec<(u32, bool)>> = vec![Vec::with_capacity(3); tris.len()];
    let mut hull: Vec<(u32, bool)> = Vec::new();
    while i < edges.len() {
        let e = edges[i].0;
        let c = is_con(e);
        if c {
            found += 1;
        }
        if i + 1 < edges.len() && edges[i + 1].0 == e {
            let (a, b) = (edges[i].1, edges[i + 1].1);
            nbr[a as usize].push((b, c));
            nbr[b as usize].push((a, c));
            i += 2;
        } else {
            hull.push((edges[i].1, c));
            i += 1;
        }
    }
    if found != cons.len() {
        return Err(Error::Internal(format!(
            "{} loop segment(s) missing from the triangulation",
            cons.len() - found
        )));
    }
    // 0 unknown, 1 outside, 2 inside.
    let mut state = vec![0u8; tris.len()];
    let mut queue = VecDeque::new();
    hull.sort_unstable();
    for &(t, c) in &hull {
        let s = if c { 2 } else { 1 };
        if state[t as usize] == 0 {
            state[t as usize] = s;
            queue.push_back(t);
        } else if state[t as usize] != s {
            return Err(Error::Internal(
                "a hull triangle is both inside and outside".to_string(),
            ));
        }
    }
    while let Some(t) = queue.pop_front() {
        let s = state[t as usize];
        for &(u, c) in &nbr[t as usize] {
            let su = if c { 3 - s } else { s };
            if state[u as usize] == 0 {
                state[u as usize] = su;
                queue.push_back(u);
            } else if state[u as usize] != su {
                return Err(Error::Internal(
                    "inside/outside flood fill is inconsistent".to_string(),
                ));
            }
        }
    }
    Ok(state.into_iter().map(|s| s == 2).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_with_square_hole() {
        let p = |x: f64, y: f64| DVec2::new(x, y);
        let mut pts = vec![p(0., 0.), p(3., 0.), p(3., 3.), p(0., 3.)];
        pts.extend([p(1., 1.), p(1., 2.), p(2., 2.), p(2., 1.)]);
        let tm = triangulate(pts, &[4, 4]).unwrap();
        assert_eq!(tm.tris.len(), 8);
        let area: f64 = tm
            .tris
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|k| tm.points[k as usize]);
                0.5 * (b - a).perp_dot(c - a)
            })
            .sum();
        assert!((area - 8.0).abs() < 1e-12);
    }

    #[test]
    fn concave_outer_drops_the_notch() {
        // An L: the hull triangle across the notch must go.
        let p = |x: f64, y: f64| DVec2::new(x, y);
        let pts = vec![
            p(0., 0.),
            p(2., 0.),
            p(2., 1.),
            p(1., 1.),
            p(1., 2.),
            p(0., 2.),
        ];
        let tm = triangulate(pts, &[6]).unwrap();
        assert_eq!(tm.tris.len(), 4);
    }
}
