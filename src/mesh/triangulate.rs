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
use spade::handles::FixedVertexHandle;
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
    triangulate_with(points, loop_sizes, &[])
}

/// [`triangulate`] with `internal` segments (point index pairs) kept as edges too: they
/// divide the domain without bounding it.
pub fn triangulate_with(
    points: Vec<DVec2>,
    loop_sizes: &[usize],
    internal: &[[usize; 2]],
) -> Result<TriMesh> {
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
    let mut all = constraints.clone();
    all.extend_from_slice(internal);
    let divides: std::collections::HashSet<(usize, usize)> = internal
        .iter()
        .map(|c| (c[0].min(c[1]), c[0].max(c[1])))
        .collect();
    let cdt =
        ConstrainedDelaunayTriangulation::<Point2<f64>>::try_bulk_load_cdt(verts, all, |_| {
            conflicts += 1
        })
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
    let inside = classify(&cdt, &divides)?;
    let mut tris: Vec<[u32; 3]> = cdt
        .inner_faces()
        .filter(|f| inside[f.fix().index()])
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
    // Every loop segment must be an edge of the triangulation, or the mesh would cut it.
    let missing = constraints
        .iter()
        .filter(|c| {
            !cdt.exists_constraint(
                FixedVertexHandle::from_index(c[0]),
                FixedVertexHandle::from_index(c[1]),
            )
        })
        .count();
    if missing > 0 {
        return Err(Error::Internal(format!(
            "{missing} loop segment(s) missing from the triangulation"
        )));
    }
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

/// For each face of the triangulation of the convex hull (by spade's face index; the outer
/// face is index 0), whether it is inside the domain: odd number of loop segments crossed
/// from the hull's outside. The flood fill walks spade's own adjacency, so it needs no edge
/// list of its own (the parity does not depend on the order of the walk).
fn classify(
    cdt: &ConstrainedDelaunayTriangulation<Point2<f64>>,
    divides: &std::collections::HashSet<(usize, usize)>,
) -> Result<Vec<bool>> {
    let bounds =
        |e: &spade::handles::DirectedEdgeHandle<'_, Point2<f64>, (), spade::CdtEdge<()>, ()>| {
            if !e.is_constraint_edge() {
                return false;
            }
            let [a, b] = e.vertices().map(|v| v.fix().index());
            !divides.contains(&(a.min(b), a.max(b)))
        };
    // 0 unknown, 1 outside, 2 inside.
    let mut state = vec![0u8; cdt.num_all_faces()];
    let mut queue = VecDeque::new();
    for f in cdt.inner_faces() {
        for e in f.adjacent_edges() {
            if !e.rev().face().is_outer() {
                continue;
            }
            let s = if bounds(&e) { 2 } else { 1 };
            let t = f.fix().index();
            if state[t] == 0 {
                state[t] = s;
                queue.push_back(f);
            } else if state[t] != s {
                return Err(Error::Internal(
                    "a hull triangle is both inside and outside".to_string(),
                ));
            }
        }
    }
    while let Some(f) = queue.pop_front() {
        let s = state[f.fix().index()];
        for e in f.adjacent_edges() {
            let Some(u) = e.rev().face().as_inner() else {
                continue;
            };
            let su = if bounds(&e) { 3 - s } else { s };
            let ui = u.fix().index();
            if state[ui] == 0 {
                state[ui] = su;
                queue.push_back(u);
            } else if state[ui] != su {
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
    fn an_internal_square_divides_without_bounding() {
        // The same square, the inner square as internal edges instead of a hole: the whole
        // square is meshed, every internal edge is an edge of it and no triangle crosses it.
        let p = |x: f64, y: f64| DVec2::new(x, y);
        let mut pts = vec![p(0., 0.), p(3., 0.), p(3., 3.), p(0., 3.)];
        pts.extend([p(1., 1.), p(2., 1.), p(2., 2.), p(1., 2.)]);
        let internal = [[4, 5], [5, 6], [6, 7], [7, 4]];
        let tm = triangulate_with(pts, &[4], &internal).unwrap();
        let area = |t: &[u32; 3]| {
            let [a, b, c] = t.map(|k| tm.points[k as usize]);
            0.5 * (b - a).perp_dot(c - a)
        };
        assert!((tm.tris.iter().map(area).sum::<f64>() - 9.0).abs() < 1e-12);
        let inside: f64 = tm
            .tris
            .iter()
            .filter(|t| t.iter().all(|&k| k >= 4))
            .map(area)
            .sum();
        assert!((inside - 1.0).abs() < 1e-12, "{inside}");
    }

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
