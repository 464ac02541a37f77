//! Step 1 of Algorithm I: a coarse quad-dominant background mesh of the outer loop alone
//! (the inner loops suppressed).
//!
//! This is the "simplest valid means" until the residual-face mesher can be called here:
//! interior points are marched inward from the boundary along the loop's inward normals in
//! layers of spacing `h` ([`spacing`]: `BACKGROUND_SPACING * Eg`, less on narrow faces), all
//! seeds one layer at a time so that the fronts from every side meet in the middle. Their
//! rows follow the boundary the way a paved mesh would (a uniform u-v grid would plant the
//! parameter axes in the interior frames, the very bias the cross field exists to avoid).
//! Points closer than `0.5 h` to the boundary or `0.85 h` to an earlier point are dropped.
//! A constrained Delaunay triangulation (spade) of the outer loop and these points follows,
//! without refinement, so the host's boundary points are the only boundary nodes. Adjacent
//! triangles are then paired greedily into strictly convex quads, best shape first.

use super::locate::BoxBins;
use crate::error::{Error, Result};
use crate::geom::predicates::{orient, segments_intersect};
use crate::mesh::{Mesh, NO_NODE};
use glam::DVec2;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};
use std::collections::HashMap;

/// Interior point spacing of the background mesh, in units of Eg.
pub const BACKGROUND_SPACING: f64 = 2.5;
/// Interior points of the background mesh are about area / h^2; h grows to keep them below
/// this.
pub const MAX_INTERIOR_POINTS: f64 = 2.0e6;
/// Closest two interior points may be, in units of h: above 1/sqrt 2, so rows marched from
/// two sides of a corner cannot interleave into a lattice turned by 45 degrees (its
/// diagonal spacing is h / sqrt 2), which would plant a false 45-degree cross.
const MIN_GAP: f64 = 0.85;
/// Smallest corner sine of a quad made by pairing (its angles stay within [30, 150] degrees,
/// Table I's quad angle limits).
const MIN_QUAD_SINE: f64 = 0.5;

/// The background mesh of the outer loop `outer` (counter-clockwise, validated) for the
/// global element size `element_size`. Nodes `0..outer.len()` are the outer loop points in
/// input order; `outer_nodes` says so.
pub fn background_mesh(outer: &[DVec2], element_size: f64) -> Result<Mesh> {
    if !(element_size.is_finite() && element_size > 0.0) {
        return Err(Error::InvalidElementSize(element_size));
    }
    if outer.len() < 3 {
        return Err(Error::TooFewPoints {
            loop_id: crate::error::LoopId::Outer,
            count: outer.len(),
        });
    }
    let area = crate::geom::polygon::signed_area(outer);
    if area.is_nan() || area <= 0.0 {
        return Err(Error::ClockwiseOuterLoop { signed_area: area });
    }
    let h = spacing(outer, element_size);
    let interior = interior_points(outer, h);
    let m = outer.len();
    let mut vertices: Vec<Point2<f64>> = outer.iter().map(|p| Point2::new(p.x, p.y)).collect();
    vertices.extend(interior.iter().map(|p| Point2::new(p.x, p.y)));
    let edges: Vec<[usize; 2]> = (0..m).map(|i| [i, (i + 1) % m]).collect();
    let total = vertices.len();
    let mut conflicts = 0usize;
    let cdt: ConstrainedDelaunayTriangulation<Point2<f64>> =
        ConstrainedDelaunayTriangulation::try_bulk_load_cdt(vertices, edges, |_| conflicts += 1)
            .map_err(|e| Error::MeshingFailed(format!("background triangulation: {e:?}")))?;
    if conflicts > 0 || cdt.num_vertices() != total {
        return Err(Error::MeshingFailed(format!(
            "background triangulation: {conflicts} crossing outer-loop edges, {} of {total} points kept",
            cdt.num_vertices()
        )));
    }
    let tris = inside_triangles(&cdt);
    if tris.is_empty() {
        return Err(Error::MeshingFailed(
            "background triangulation has no triangle inside the outer loop".to_string(),
        ));
    }
    let pos: Vec<DVec2> = cdt
        .vertices()
        .map(|v| DVec2::new(v.position().x, v.position().y))
        .collect();
    let elements = pair_triangles(&tris, &pos);

    // Keep the outer points first and drop points that fell outside the loop (orphans).
    let mut new_id = vec![NO_NODE; pos.len()];
    let mut nodes: Vec<DVec2> = Vec::with_capacity(pos.len());
    for (i, id) in new_id.iter_mut().enumerate().take(m) {
        *id = i as u32;
        nodes.push(pos[i]);
    }
    let mut used = vec![false; pos.len()];
    for e in &elements {
        for &k in e.iter().filter(|&&k| k != NO_NODE) {
            used[k as usize] = true;
        }
    }
    for i in m..pos.len() {
        if used[i] {
            new_id[i] = nodes.len() as u32;
            nodes.push(pos[i]);
        }
    }
    let elements = elements
        .into_iter()
        .map(|e| {
            e.map(|k| {
                if k == NO_NODE {
                    NO_NODE
                } else {
                    new_id[k as usize]
                }
            })
        })
        .collect();
    Ok(Mesh {
        name: "background".to_string(),
        element_size,
        nodes,
        xyz: None,
        elements,
        element_zone: Vec::new(),
        outer_nodes: (0..m as u32).collect(),
    })
}

/// The interior point spacing: `BACKGROUND_SPACING * Eg`, but never more than a third of
/// the face's mean width 2 A / P (so a narrow band still gets rows of interior points,
/// whose elements carry its direction), never less than Eg, and never so fine that the
/// interior points exceed [`MAX_INTERIOR_POINTS`].
pub fn spacing(outer: &[DVec2], element_size: f64) -> f64 {
    let area = crate::geom::polygon::signed_area(outer);
    let width = 2.0 * area / crate::geom::polygon::perimeter(outer);
    let h = (BACKGROUND_SPACING * element_size).min((width / 3.0).max(element_size));
    // A face far larger than its element size still gets a background of bounded cost.
    h.max((area / MAX_INTERIOR_POINTS).sqrt())
}

/// The outer loop's segments binned in a grid, for "is the boundary near" and "does this
/// step cross the boundary" questions while marching points inward.
struct SegmentIndex<'a> {
    pts: &'a [DVec2],
    bins: BoxBins,
}

impl<'a> SegmentIndex<'a> {
    fn new(pts: &'a [DVec2], min_cell: f64) -> SegmentIndex<'a> {
        let n = pts.len();
        let seg = |s: usize| (pts[s], pts[(s + 1) % n]);
        let lengths = (0..n).map(|s| {
            let (a, b) = seg(s);
            a.distance(b)
        });
        let (sum, largest) = lengths.fold((0.0, 0.0f64), |(t, m), l| (t + l, m.max(l)));
        let mut bins = BoxBins::new((sum / n as f64).max(min_cell), largest);
        for s in 0..n {
            let (a, b) = seg(s);
            bins.insert(s as u32, a.min(b), a.max(b));
        }
        SegmentIndex { pts, bins }
    }

    fn segment(&self, s: usize) -> (DVec2, DVec2) {
        (self.pts[s], self.pts[(s + 1) % self.pts.len()])
    }

    fn within(&self, p: DVec2, r: f64) -> bool {
        self.bins
            .any_in(p - DVec2::splat(r), p + DVec2::splat(r), |s| {
                let (a, b) = self.segment(s);
                point_segment_distance(p, a, b) < r
            })
    }

    fn crosses(&self, p: DVec2, q: DVec2) -> bool {
        self.bins.any_in(p.min(q), p.max(q), |s| {
            let (a, b) = self.segment(s);
            segments_intersect(p, q, a, b)
        })
    }
}

fn point_segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let t = ((p - a).dot(d) / d.length_squared()).clamp(0.0, 1.0);
    p.distance(a + t * d)
}

/// Interior points in layers marched inward from seeds spaced `h` along the loop, every
/// seed one layer per round.
fn interior_points(outer: &[DVec2], h: f64) -> Vec<DVec2> {
    let n = outer.len();
    let index = SegmentIndex::new(outer, 0.5 * h);
    let perimeter = crate::geom::polygon::perimeter(outer);
    let seeds = ((perimeter / h).round() as usize).max(1);
    let step = perimeter / seeds as f64;
    let min_gap = MIN_GAP * h;
    let mut accepted: Vec<DVec2> = Vec::new();
    // Looked up, never iterated: its order decides nothing.
    let mut near: HashMap<(i64, i64), Vec<u32>> = HashMap::new();
    let key = |p: DVec2| {
        (
            (p.x / min_gap).floor() as i64,
            (p.y / min_gap).floor() as i64,
        )
    };
    let (lo, hi) = crate::geom::polygon::bounds(outer);
    // No march inside the loop is longer than its bounding box's diagonal.
    let max_layers = (lo.distance(hi) / h).ceil() as usize + 1;
    // Seeds: a point on the loop and its inward normal, `step` apart along the loop.
    let mut fronts: Vec<(DVec2, DVec2, DVec2)> = Vec::with_capacity(seeds);
    let mut seg = 0usize;
    let mut seg_start = 0.0;
    for j in 0..seeds {
        let s = (j as f64 + 0.5) * step;
        let mut len = outer[seg].distance(outer[(seg + 1) % n]);
        while seg_start + len < s && seg + 1 < n {
            seg_start += len;
            seg += 1;
            len = outer[seg].distance(outer[(seg + 1) % n]);
        }
        let (a, b) = (outer[seg], outer[(seg + 1) % n]);
        let dir = (b - a) / len;
        let inward = dir.perp();
        let base = a + dir * (s - seg_start).clamp(0.0, len);
        fronts.push((base, inward, base + 1e-6 * h * inward));
    }
    // All seeds advance one layer at a time, so the fronts from every side meet in the
    // middle as a paver's would; marching seed by seed instead lets the first side's rows
    // run across the whole face and plant its direction everywhere. A seed stops at the
    // boundary or where it meets another front.
    let mut active: Vec<usize> = (0..fronts.len()).collect();
    for k in 1..=max_layers {
        if active.is_empty() {
            break;
        }
        active.retain(|&j| {
            let (base, inward, prev) = fronts[j];
            let q = base + (k as f64 * h) * inward;
            if !q.is_finite() || index.crosses(prev, q) || index.within(q, 0.5 * h) {
                return false;
            }
            let (kx, ky) = key(q);
            let crowded = (-1..=1).any(|dy| {
                (-1..=1).any(|dx| {
                    near.get(&(kx + dx, ky + dy)).is_some_and(|v| {
                        v.iter()
                            .any(|&i| accepted[i as usize].distance(q) < min_gap)
                    })
                })
            });
            if crowded {
                return false;
            }
            near.entry((kx, ky))
                .or_default()
                .push(accepted.len() as u32);
            accepted.push(q);
            fronts[j].2 = q;
            true
        });
    }
    accepted
}

/// The triangles of the CDT inside the outer loop, counter-clockwise, as vertex indices:
/// faces reachable from the outside without crossing a constraint edge are outside.
fn inside_triangles(cdt: &ConstrainedDelaunayTriangulation<Point2<f64>>) -> Vec<[u32; 3]> {
    let nf = cdt.num_all_faces();
    let mut outside = vec![false; nf];
    let mut stack: Vec<usize> = Vec::new();
    for f in cdt.inner_faces() {
        for e in f.adjacent_edges() {
            if e.rev().face().is_outer() && !e.is_constraint_edge() && !outside[f.fix().index()] {
                outside[f.fix().index()] = true;
                stack.push(f.fix().index());
            }
        }
    }
    let faces: Vec<_> = cdt.inner_faces().collect();
    let mut by_index: Vec<Option<usize>> = vec![None; nf];
    for (k, f) in faces.iter().enumerate() {
        by_index[f.fix().index()] = Some(k);
    }
    while let Some(fi) = stack.pop() {
        let Some(k) = by_index[fi] else { continue };
        for e in faces[k].adjacent_edges() {
            if e.is_constraint_edge() {
                continue;
            }
            if let Some(g) = e.rev().face().as_inner() {
                let gi = g.fix().index();
                if !outside[gi] {
                    outside[gi] = true;
                    stack.push(gi);
                }
            }
        }
    }
    faces
        .iter()
        .filter(|f| !outside[f.fix().index()])
        .map(|f| f.vertices().map(|v| v.fix().index() as u32))
        .collect()
}

/// Greedy pairing of edge-adjacent triangles into strictly convex quads, best smallest
/// corner sine first, ties broken by triangle indices; unpaired triangles stay triangles.
fn pair_triangles(tris: &[[u32; 3]], pos: &[DVec2]) -> Vec<[u32; 4]> {
    let mut edge_owner: Vec<(u32, u32, u32, u8)> = Vec::with_capacity(tris.len() * 3);
    for (t, tri) in tris.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            edge_owner.push((a.min(b), a.max(b), t as u32, k as u8));
        }
    }
    edge_owner.sort_unstable();
    let mut cands: Vec<(f64, u32, u32, [u32; 4])> = Vec::new();
    for w in edge_owner.windows(2) {
        let (x, y) = (w[0], w[1]);
        if (x.0, x.1) != (y.0, y.1) {
            continue;
        }
        let (t, k) = (x.2 as usize, x.3 as usize);
        let (u, l) = (y.2 as usize, y.3 as usize);
        let (a, b, c) = (tris[t][k], tris[t][(k + 1) % 3], tris[t][(k + 2) % 3]);
        let d = tris[u][(l + 2) % 3];
        let quad = [a, d, b, c];
        if let Some(q) = quad_quality(&quad, pos) {
            if q >= MIN_QUAD_SINE {
                cands.push((q, x.2.min(y.2), x.2.max(y.2), quad));
            }
        }
    }
    cands.sort_by(|p, q| q.0.total_cmp(&p.0).then((p.1, p.2).cmp(&(q.1, q.2))));
    let mut partner: Vec<Option<(u32, [u32; 4])>> = vec![None; tris.len()];
    for (_, t, u, quad) in cands {
        if partner[t as usize].is_none() && partner[u as usize].is_none() {
            partner[t as usize] = Some((u, quad));
            partner[u as usize] = Some((t, quad));
        }
    }
    let mut out = Vec::with_capacity(tris.len());
    for (t, tri) in tris.iter().enumerate() {
        match partner[t] {
            Some((u, quad)) if (u as usize) > t => out.push(quad),
            Some(_) => {}
            None => out.push([tri[0], tri[1], tri[2], NO_NODE]),
        }
    }
    out
}
/// Smallest corner sine of a quad, or `None` when it is not strictly convex (exact test).
fn quad_quality(q: &[u32; 4], pos: &[DVec2]) -> Option<f64> {
    let p = q.map(|k| pos[k as usize]);
    let mut worst = f64::INFINITY;
    for i in 0..4 {
        let (a, b, c) = (p[(i + 3) % 4], p[i], p[(i + 1) % 4]);
        if orient(a, b, c) <= 0 {
            return None;
        }
        let (u, v) = (c - b, a - b);
        worst = worst.min(u.perp_dot(v) / (u.length() * v.length()));
    }
    Some(worst)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::Face;
    use crate::mesh::check::check_mesh;

    /// The fraction of the mesh's area covered by quads.
    fn quad_area_share(m: &Mesh) -> f64 {
        let area =
            |e: usize| crate::geom::polygon::signed_area(&m.element_uv(e).collect::<Vec<_>>());
        let quads: f64 = (0..m.elements.len())
            .filter(|&e| m.elements[e][3] != NO_NODE)
            .map(area)
            .sum();
        quads / (0..m.elements.len()).map(area).sum::<f64>()
    }

    fn outer_only(outer: Vec<DVec2>, eg: f64) -> Face {
        let mut f = Face::new(eg);
        f.outer = outer;
        f
    }

    /// The band between radii r1 < r2 over angles [0, deg], counter-clockwise, points
    /// about `eg` apart.
    fn annulus_sector(r1: f64, r2: f64, deg: f64, eg: f64) -> Vec<DVec2> {
        let mut v = Vec::new();
        let arc = |r: f64| ((r * deg.to_radians()) / eg).ceil() as usize;
        let (n1, n2) = (arc(r1), arc(r2));
        let nr = ((r2 - r1) / eg).ceil() as usize;
        let e = DVec2::from_angle(deg.to_radians());
        for i in 0..n2 {
            v.push(r2 * DVec2::from_angle((deg * i as f64 / n2 as f64).to_radians()));
        }
        for i in 0..nr {
            v.push((r2 - (r2 - r1) * i as f64 / nr as f64) * e);
        }
        for i in 0..n1 {
            v.push(r1 * DVec2::from_angle((deg * (1.0 - i as f64 / n1 as f64)).to_radians()));
        }
        for i in 0..nr {
            v.push((r1 + (r2 - r1) * i as f64 / nr as f64) * DVec2::X);
        }
        v
    }

    #[test]
    fn rectangle_background_mesh_is_valid_and_quad_dominant() {
        let mut outer = Vec::new();
        for i in 0..20 {
            outer.push(DVec2::new(i as f64 * 5.0, 0.0));
        }
        for i in 0..10 {
            outer.push(DVec2::new(100.0, i as f64 * 5.0));
        }
        for i in 0..20 {
            outer.push(DVec2::new(100.0 - i as f64 * 5.0, 50.0));
        }
        for i in 0..10 {
            outer.push(DVec2::new(0.0, 50.0 - i as f64 * 5.0));
        }
        let face = outer_only(outer.clone(), 5.0);
        let m = background_mesh(&outer, 5.0).unwrap();
        check_mesh(&face, &m).unwrap_or_else(|d| panic!("{d}"));
        assert!(m.nodes.len() > outer.len(), "no interior points");
        // The boundary row is a fan of slivers (host points Eg apart against rows h apart),
        // so quads dominate by area rather than by count.
        let share = quad_area_share(&m);
        assert!(share > 0.7, "quads cover only {share} of the face");
        // Deterministic, bit for bit.
        assert_eq!(m, background_mesh(&outer, 5.0).unwrap());
    }

    #[test]
    fn curved_band_and_example_faces_give_valid_meshes() {
        let outer = annulus_sector(100.0, 160.0, 120.0, 5.0);
        let m = background_mesh(&outer, 5.0).unwrap();
        check_mesh(&outer_only(outer, 5.0), &m).unwrap_or_else(|d| panic!("{d}"));
        for (name, face) in crate::field::tests::example_faces() {
            let m = background_mesh(&face.outer, face.element_size)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            check_mesh(&outer_only(face.outer.clone(), face.element_size), &m)
                .unwrap_or_else(|d| panic!("{name}: {d}"));
            let share = quad_area_share(&m);
            assert!(share > 0.5, "{name}: quads cover only {share} of the face");
        }
    }

    #[test]
    fn coarse_loop_of_a_triangle_is_meshed() {
        let outer = vec![DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(0.0, 1.0)];
        let m = background_mesh(&outer, 5.0).unwrap();
        check_mesh(&outer_only(outer.clone(), 5.0), &m).unwrap();
        assert_eq!(m.elements.len(), 1);
        assert!(background_mesh(&outer, 0.0).is_err());
        assert!(background_mesh(&outer[..2], 1.0).is_err());
    }
}
