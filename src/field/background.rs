//! Step 1 of Algorithm I: a coarse quad-dominant background mesh of the outer loop alone
//! (the inner loops suppressed).
//!
//! The boundary: a subset of the host's outer-loop points about `h` apart ([`spacing`]:
//! `BACKGROUND_SPACING * Eg`, less on narrow faces), every sharp corner kept, so the
//! boundary elements are as coarse as the interior ones. Keeping every host point (Eg apart
//! against rows `h` apart) made a fan of boundary slivers: 40 % of the elements were
//! triangles, and the boundary nodes were most of the cost. Kept points are host points bit
//! for bit, so the loop's own crosses are the Dirichlet data exactly where the nodes are.
//!
//! The interior: points marched inward from the coarse loop along its inward normals in
//! layers of spacing `h`, all seeds one layer at a time so that the fronts from every side
//! meet in the middle. Their rows follow the boundary the way a paved mesh would (a uniform
//! u-v grid would plant the parameter axes in the interior frames, the very bias the cross
//! field exists to avoid; so would the residual mesher's lattice and its pairing, which is
//! steered by a direction, and a direction is what we are here to find). Points closer than
//! `0.5 h` to the boundary or `0.85 h` to an earlier point are dropped.
//!
//! Then a constrained Delaunay triangulation (spade) of the coarse loop and these points,
//! without refinement, and adjacent triangles paired greedily into strictly convex quads
//! with every corner within [64, 116] degrees, best shape first (direction-neutral). That
//! coarse mesh is the ground truth: its quads' frames by eq. 3, its triangles' by their three
//! quads at the barycentre (weak, since a triangle has no direction of its own). Skewed
//! pairs are left as triangles on purpose: a parallelogram skewed by 2d carries an eq. 3
//! cross d off the flow, strongly, where a triangle says little.
//!
//! Finally every coarse element is split at its centre and edge midpoints into quads
//! (`split_into_quads`), so the background is all quads (the issue asks for at most 5 %
//! triangles; pairing and triangle migration alone left 5 to 30 % on the small example
//! faces, whose backgrounds have 30 to 150 elements). Each piece inherits its parent's
//! frame. The residual-face mesher was the first candidate and was measured instead: about
//! 14 us per element in the pipeline against about 1.5 us here, and its lattice and pairing
//! are steered by a direction, the very thing the background is meant to find.

use super::locate::BoxBins;
use crate::error::{Error, Result};
use crate::geom::predicates::{orient, segments_intersect};
use crate::mesh::{Mesh, NO_NODE};
use glam::DVec2;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

/// Element spacing of the background mesh (after the split into quads), in units of Eg.
pub const BACKGROUND_SPACING: f64 = 2.5;
/// Interior points of the background mesh are about area / h^2; h grows to keep them below
/// this.
pub const MAX_INTERIOR_POINTS: f64 = 2.0e6;
/// Closest two interior points may be, in units of h: above 1/sqrt 2, so rows marched from
/// two sides of a corner cannot interleave into a lattice turned by 45 degrees (its
/// diagonal spacing is h / sqrt 2), which would plant a false 45-degree cross.
const MIN_GAP: f64 = 0.85;
/// Smallest corner sine of a quad made by pairing: corners within [64, 116] degrees.
const MIN_QUAD_SINE: f64 = 0.9;
/// A host point where the loop turns by more than this (radians, 25 degrees) is a corner
/// and always kept: dropping it would cut the corner off the background.
const CORNER_TURN: f64 = 0.436;

/// The background mesh and which host points its boundary is made of.
#[derive(Debug, Clone, PartialEq)]
pub struct Background {
    /// All quads. Nodes `0..2 * kept.len()` are its boundary, counter-clockwise: the kept
    /// host points at even positions, the midpoints of the chords between them at odd
    /// positions; `outer_nodes` lists them.
    pub mesh: Mesh,
    /// For boundary node 2k, the index in the host's outer loop of the point it is.
    pub kept: Vec<u32>,
    /// The ground-truth cross of every element, in 4-theta form: its coarse parent's.
    pub frames: Vec<DVec2>,
    /// The pieces of coarse element c are elements `children[c]..children[c + 1]` (the
    /// last entry is the element count).
    pub children: Vec<u32>,
    /// Every edge of the mesh once (node pairs), for the smoothing.
    pub edges: Vec<(u32, u32)>,
    /// The coarse loop's segments binned (segment k is boundary nodes 2k to 2k + 2), built
    /// for marching the interior points and kept for the samples just outside the mesh.
    pub(crate) boundary_bins: BoxBins,
    /// The element spacing (about half the coarse spacing the points were placed at).
    pub spacing: f64,
    /// The largest distance from a host outer-loop point to the coarse loop (the chords'
    /// sagitta): face points this close outside the background mesh still belong to it.
    pub reach: f64,
}

/// The background mesh of the outer loop `outer` (counter-clockwise, validated) for the
/// global element size `element_size`.
pub fn background_mesh(outer: &[DVec2], element_size: f64) -> Result<Background> {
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
    // The coarse mesh is made at twice the final spacing, then split in four.
    let h = spacing(outer, element_size);
    let kept = coarse_loop(outer, h);
    let coarse: Vec<DVec2> = kept.iter().map(|&i| outer[i as usize]).collect();
    let reach = chord_reach(outer, &kept);
    let index = SegmentIndex::new(&coarse, 0.5 * h);
    let interior = interior_points(&coarse, h, &index);
    let boundary_bins = index.bins;
    let m = coarse.len();
    let mut vertices: Vec<Point2<f64>> = coarse.iter().map(|p| Point2::new(p.x, p.y)).collect();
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
    let (tris, adjacent) = inside_triangles(&cdt);
    if tris.is_empty() {
        return Err(Error::MeshingFailed(
            "background triangulation has no triangle inside the outer loop".to_string(),
        ));
    }
    let pos: Vec<DVec2> = cdt
        .vertices()
        .map(|v| DVec2::new(v.position().x, v.position().y))
        .collect();
    let elements = pair_triangles(&tris, &adjacent, &pos);

    // Keep the boundary points first and drop points that fell outside the loop (orphans).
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
    let elements: Vec<[u32; 4]> = elements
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
    // The ground truth is the coarse mesh's (eq. 3 per quad, a triangle by its three quads
    // at the barycentre); the split below refines where it is smoothed and interpolated,
    // and its pieces inherit their parent's frame. Their own frames would be the triangle's
    // three corner frames, which disagree with each other and with the flow.
    let coarse = Mesh {
        nodes,
        elements,
        element_size,
        ..Mesh::default()
    };
    let parent_frames = super::frame::element_crosses(&coarse);
    let Split {
        nodes,
        elements,
        parent,
        children,
        edges,
    } = split_into_quads(&coarse.nodes, &coarse.elements, m);
    let frames = parent.iter().map(|&p| parent_frames[p as usize]).collect();
    Ok(Background {
        mesh: Mesh {
            name: "background".to_string(),
            element_size,
            nodes,
            xyz: None,
            elements,
            element_zone: Vec::new(),
            outer_nodes: (0..2 * m as u32).collect(),
        },
        kept,
        frames,
        children,
        edges,
        boundary_bins,
        spacing: 0.5 * h,
        reach,
    })
}

/// Every element split at its centre and its edge midpoints into quads (a quad into four, a
/// triangle into three), so the mesh is all quads whatever the pairing left. Each piece is
/// strictly convex: its corner angle is the parent's, the angles at the midpoints are below
/// 180 degrees because the centre lies strictly inside, and the angle at the centre is a
/// corner of the Varignon parallelogram of the midpoints, whose centre is the vertex centroid.
/// The `m` boundary nodes (first, in loop order) become nodes `0, 2, .., 2m - 2`, the
/// midpoint of boundary edge k node `2k + 1`; interior nodes, interior midpoints and
/// centres follow.
fn split_into_quads(nodes: &[DVec2], elements: &[[u32; 4]], m: usize) -> Split {
    let renum = |i: u32| {
        if (i as usize) < m {
            2 * i
        } else {
            i + m as u32
        }
    };
    // The coarse edges, numbered in (lower, higher) node order: each side listed under its
    // lower node, then every node's few entries sorted and deduplicated (an interior side
    // belongs to two elements). No global sort and no map.
    let nn = nodes.len();
    let mut start = vec![0u32; nn + 1];
    for e in elements {
        let c = crate::mesh::corners(e);
        for k in 0..c.len() {
            let (a, b) = (c[k], c[(k + 1) % c.len()]);
            start[a.min(b) as usize + 1] += 1;
        }
    }
    for i in 0..nn {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut higher = vec![0u32; start[nn] as usize];
    for e in elements {
        let c = crate::mesh::corners(e);
        for k in 0..c.len() {
            let (a, b) = (c[k], c[(k + 1) % c.len()]);
            let lo = a.min(b) as usize;
            higher[fill[lo] as usize] = a.max(b);
            fill[lo] += 1;
        }
    }
    // After deduplication node i's edges are higher[start[i]..ends[i]].
    let mut ends = vec![0u32; nn];
    for i in 0..nn {
        let (s, e) = (start[i] as usize, start[i + 1] as usize);
        let list = &mut higher[s..e];
        list.sort_unstable();
        let mut w = s;
        for r in s..e {
            if r == s || higher[r] != higher[w - 1] {
                higher[w] = higher[r];
                w += 1;
            }
        }
        ends[i] = w as u32;
    }
    let mut out: Vec<DVec2> = vec![DVec2::ZERO; m + nn];
    for (i, p) in nodes.iter().enumerate() {
        out[renum(i as u32) as usize] = *p;
    }
    // The midpoint node of every coarse edge, parallel to `higher`, and the two fine edges
    // each coarse edge becomes.
    let mut mid = vec![0u32; higher.len()];
    let mut edges: Vec<(u32, u32)> = Vec::with_capacity(4 * higher.len());
    for a in 0..nn {
        for r in start[a] as usize..ends[a] as usize {
            let (au, bu) = (a, higher[r] as usize);
            let boundary = bu < m && (au + 1 == bu || (au == 0 && bu == m - 1));
            let p = 0.5 * (nodes[au] + nodes[bu]);
            mid[r] = if boundary {
                // Edge (k, k + 1), or (m - 1, 0) for the last one.
                let k = if au + 1 == bu { au } else { bu };
                out[2 * k + 1] = p;
                (2 * k + 1) as u32
            } else {
                out.push(p);
                (out.len() - 1) as u32
            };
            edges.push((renum(au as u32), mid[r]));
            edges.push((mid[r], renum(bu as u32)));
        }
    }
    let mid_of = |a: u32, b: u32| {
        let lo = a.min(b) as usize;
        let r = (start[lo]..ends[lo])
            .find(|&r| higher[r as usize] == a.max(b))
            .expect("every element edge is listed");
        mid[r as usize]
    };
    let mut split = Vec::with_capacity(elements.len() * 4);
    let mut parent = Vec::with_capacity(elements.len() * 4);
    let mut children = Vec::with_capacity(elements.len() + 1);
    for (pe, e) in elements.iter().enumerate() {
        children.push(split.len() as u32);
        let c = crate::mesh::corners(e);
        let n = c.len();
        let centre = c.iter().map(|&k| nodes[k as usize]).sum::<DVec2>() / n as f64;
        out.push(centre);
        let g = (out.len() - 1) as u32;
        for k in 0..n {
            let (prev, cur, next) = (c[(k + n - 1) % n], c[k], c[(k + 1) % n]);
            let ahead = mid_of(cur, next);
            split.push([renum(cur), ahead, g, mid_of(prev, cur)]);
            parent.push(pe as u32);
            edges.push((ahead, g));
        }
    }
    children.push(split.len() as u32);
    Split {
        nodes: out,
        elements: split,
        parent,
        children,
        edges,
    }
}

/// The split mesh, each piece's parent element, where each parent's pieces start, and
/// every edge of the split mesh once.
struct Split {
    nodes: Vec<DVec2>,
    elements: Vec<[u32; 4]>,
    parent: Vec<u32>,
    children: Vec<u32>,
    edges: Vec<(u32, u32)>,
}

/// The indices of the host points the coarse loop keeps, in loop order: every corner (a
/// turn above [`CORNER_TURN`]), and between consecutive corners the points nearest to
/// even steps of about `h` of arc length. When the subset is not a simple loop (a slot or
/// neck narrower than `h`), the step is halved until it is; at worst every point is kept,
/// which is the host's own valid loop.
fn coarse_loop(outer: &[DVec2], h: f64) -> Vec<u32> {
    let n = outer.len();
    let corner: Vec<bool> = (0..n)
        .map(|i| {
            let a = outer[(i + n - 1) % n];
            let (b, c) = (outer[i], outer[(i + 1) % n]);
            let (u, v) = (b - a, c - b);
            v.perp_dot(u).atan2(u.dot(v)).abs() > CORNER_TURN
        })
        .collect();
    // Arc length from point `first` to every point, and runs between consecutive corners.
    let first = corner.iter().position(|&c| c).unwrap_or(0);
    let mut arc = vec![0.0f64; n + 1];
    for k in 0..n {
        let (i, j) = ((first + k) % n, (first + k + 1) % n);
        arc[k + 1] = arc[k] + outer[i].distance(outer[j]);
    }
    let starts: Vec<usize> = (0..n)
        .filter(|&k| corner[(first + k) % n] || k == 0)
        .collect();
    let mut step = h;
    loop {
        let mut kept: Vec<u32> = Vec::new();
        for (r, &s) in starts.iter().enumerate() {
            let e = starts.get(r + 1).copied().unwrap_or(n);
            kept.push(((first + s) % n) as u32);
            let len = arc[e] - arc[s];
            let pieces = (len / step).round() as usize;
            // Points s+1..e (exclusive) are candidates; j-th target at s + len * j / pieces.
            let mut k = s + 1;
            for j in 1..pieces {
                let target = arc[s] + len * j as f64 / pieces as f64;
                while k + 1 < e && arc[k + 1] <= target {
                    k += 1;
                }
                if k >= e {
                    break;
                }
                // The nearer of k and k + 1 to the target, never a point already kept.
                let pick = if k + 1 < e && arc[k + 1] - target < target - arc[k] {
                    k + 1
                } else {
                    k
                };
                let id = ((first + pick) % n) as u32;
                if *kept.last().unwrap() != id && pick > s {
                    kept.push(id);
                }
                k = pick + 1;
            }
        }
        if kept.len() == n || simple_ccw(outer, &kept) {
            return kept;
        }
        step *= 0.5;
        if kept.len() * 2 > n {
            return (0..n as u32).collect();
        }
    }
}

/// Whether the loop through `outer[kept]` is simple and counter-clockwise.
fn simple_ccw(outer: &[DVec2], kept: &[u32]) -> bool {
    if kept.len() < 3 {
        return false;
    }
    let pts: Vec<DVec2> = kept.iter().map(|&i| outer[i as usize]).collect();
    crate::geom::polygon::signed_area(&pts) > 0.0
        && crate::geom::segment_grid::first_intersection(&[&pts]).is_none()
}

/// The largest distance from a dropped host point to the chord of the coarse loop that
/// spans it.
fn chord_reach(outer: &[DVec2], kept: &[u32]) -> f64 {
    let n = outer.len();
    let mut reach = 0.0f64;
    for r in 0..kept.len() {
        let (a, b) = (kept[r] as usize, kept[(r + 1) % kept.len()] as usize);
        let (pa, pb) = (outer[a], outer[b]);
        let mut i = (a + 1) % n;
        while i != b {
            reach = reach.max(point_segment_distance(outer[i], pa, pb));
            i = (i + 1) % n;
        }
    }
    reach
}

/// The coarse spacing the boundary and interior points are placed at, before the split
/// into quads halves it, from the face's mean width w = 2 A / P: `2 BACKGROUND_SPACING Eg`,
/// but never more than w / 3 (so a band gets rows of interior points, whose elements carry
/// its direction) nor less than 2 Eg; a strip narrower than `2 BACKGROUND_SPACING Eg` gets
/// w itself, one quad across from side to side, which carries its direction by itself
/// (rows of 2 Eg there made the background finer than the face's own mesh; 2 w made it too
/// coarse to follow nx_piattello_face11's ring). Never so fine
/// that the interior points exceed [`MAX_INTERIOR_POINTS`].
pub fn spacing(outer: &[DVec2], element_size: f64) -> f64 {
    let area = crate::geom::polygon::signed_area(outer);
    let width = 2.0 * area / crate::geom::polygon::perimeter(outer);
    let widest = 2.0 * BACKGROUND_SPACING * element_size;
    let h = if width < widest {
        width.max(2.0 * element_size)
    } else {
        widest.min((width / 3.0).max(2.0 * element_size))
    };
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
        let sum: f64 = lengths.sum();
        let boxes: Vec<(DVec2, DVec2)> = (0..n)
            .map(|s| {
                let (a, b) = seg(s);
                (a.min(b), a.max(b))
            })
            .collect();
        let bins = BoxBins::build(&boxes, (sum / n as f64).max(min_cell));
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
fn interior_points(outer: &[DVec2], h: f64, index: &SegmentIndex) -> Vec<DVec2> {
    let n = outer.len();
    let perimeter = crate::geom::polygon::perimeter(outer);
    let seeds = ((perimeter / h).round() as usize).max(1);
    let step = perimeter / seeds as f64;
    let min_gap = MIN_GAP * h;
    let mut accepted: Vec<DVec2> = Vec::new();
    let (lo, hi) = crate::geom::polygon::bounds(outer);
    // Accepted points in a dense grid of cells at least `min_gap` a side (so a point's
    // crowd is in the 3 x 3 cells around it), chained: head per cell, next per point.
    let ext = hi - lo;
    let cap = 4.0 * (ext.x * ext.y / (h * h)).min(MAX_INTERIOR_POINTS) + 64.0;
    let cell = min_gap
        .max((ext.x * ext.y / cap).sqrt())
        .max(f64::MIN_POSITIVE);
    let (nx, ny) = ((ext.x / cell) as usize + 1, (ext.y / cell) as usize + 1);
    let mut head = vec![u32::MAX; nx * ny];
    let mut next: Vec<u32> = Vec::new();
    // Points inside the loop are inside its bounding box, so their cells exist.
    let key = |p: DVec2| {
        let c = (p - lo) / cell;
        (
            (c.x.max(0.0) as usize).min(nx - 1),
            (c.y.max(0.0) as usize).min(ny - 1),
        )
    };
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
            let mut crowded = false;
            'cells: for y in ky.saturating_sub(1)..=(ky + 1).min(ny - 1) {
                for x in kx.saturating_sub(1)..=(kx + 1).min(nx - 1) {
                    let mut i = head[y * nx + x];
                    while i != u32::MAX {
                        if accepted[i as usize].distance(q) < min_gap {
                            crowded = true;
                            break 'cells;
                        }
                        i = next[i as usize];
                    }
                }
            }
            if crowded {
                return false;
            }
            let c = ky * nx + kx;
            next.push(head[c]);
            head[c] = accepted.len() as u32;
            accepted.push(q);
            fronts[j].2 = q;
            true
        });
    }
    accepted
}

/// No neighbour across a side (it is the outer loop).
const NO_TRIANGLE: u32 = u32::MAX;

/// The triangles of the CDT inside the outer loop, counter-clockwise, as vertex indices:
/// faces reachable from the outside without crossing a constraint edge are outside. With
/// them, for each side k (from vertex k to vertex k + 1) the inside triangle across it, or
/// [`NO_TRIANGLE`], read from the triangulation's own adjacency.
type Triangles = (Vec<[u32; 3]>, Vec<[u32; 3]>);
fn inside_triangles(cdt: &ConstrainedDelaunayTriangulation<Point2<f64>>) -> Triangles {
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
    // Our index of every inside face, in the triangulation's face order.
    let mut ours = vec![NO_TRIANGLE; nf];
    let mut tris = Vec::with_capacity(faces.len());
    for f in &faces {
        if !outside[f.fix().index()] {
            ours[f.fix().index()] = tris.len() as u32;
            tris.push(f.vertices().map(|v| v.fix().index() as u32));
        }
    }
    let mut adjacent = vec![[NO_TRIANGLE; 3]; tris.len()];
    for f in &faces {
        let t = ours[f.fix().index()];
        if t == NO_TRIANGLE {
            continue;
        }
        let tri = tris[t as usize];
        for e in f.adjacent_edges() {
            let from = e.from().fix().index() as u32;
            if let Some(k) = tri.iter().position(|&v| v == from) {
                adjacent[t as usize][k] = e
                    .rev()
                    .face()
                    .as_inner()
                    .map_or(NO_TRIANGLE, |g| ours[g.fix().index()]);
            }
        }
    }
    (tris, adjacent)
}

/// Greedy pairing of edge-adjacent triangles into strictly convex quads, best smallest
/// corner sine first, ties broken by triangle indices; unpaired triangles stay triangles.
fn pair_triangles(tris: &[[u32; 3]], adjacent: &[[u32; 3]], pos: &[DVec2]) -> Vec<[u32; 4]> {
    let mut cands: Vec<(f64, u32, u32, [u32; 4])> = Vec::new();
    for (t, tri) in tris.iter().enumerate() {
        for k in 0..3 {
            let u = adjacent[t][k];
            if u == NO_TRIANGLE || (u as usize) <= t {
                continue;
            }
            // Side k of t runs a -> b; u has it as b -> a, and d opposite.
            let (a, b, c) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
            let other = &tris[u as usize];
            let Some(l) = other.iter().position(|&v| v == b) else {
                continue;
            };
            let quad = [a, other[(l + 2) % 3], b, c];
            if let Some(q) = quad_quality(&quad, pos) {
                if q >= MIN_QUAD_SINE {
                    cands.push((q, t as u32, u, quad));
                }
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

    fn outer_only(outer: Vec<DVec2>, eg: f64) -> Face {
        let mut f = Face::new(eg);
        f.outer = outer;
        f
    }

    use crate::field::tests::annulus_sector;

    /// The coarse loop as a face, for the invariant checker.
    fn outline_face(b: &Background, eg: f64) -> Face {
        outer_only(b.mesh.nodes[..b.mesh.outer_nodes.len()].to_vec(), eg)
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
        let b = background_mesh(&outer, 5.0).unwrap();
        let m = &b.mesh;
        check_mesh(&outline_face(&b, 5.0), m).unwrap_or_else(|d| panic!("{d}"));
        // Kept points are host points, corners among them, in loop order.
        for (k, &i) in b.kept.iter().enumerate() {
            assert_eq!(m.nodes[2 * k], outer[i as usize]);
        }
        for corner in [0u32, 20, 30, 50] {
            assert!(b.kept.contains(&corner), "corner {corner} dropped");
        }
        assert!(b.kept.len() < outer.len() / 2, "{} kept", b.kept.len());
        assert_eq!(b.reach, 0.0, "a rectangle's chords lie on its sides");
        assert!(m.nodes.len() > m.outer_nodes.len(), "no interior points");
        assert_eq!(m.triangle_count(), 0);
        // Deterministic, bit for bit.
        assert_eq!(b, background_mesh(&outer, 5.0).unwrap());
    }

    #[test]
    fn curved_band_and_example_faces_give_valid_quad_dominant_meshes() {
        let outer = annulus_sector(100.0, 160.0, 120.0, 5.0);
        let b = background_mesh(&outer, 5.0).unwrap();
        check_mesh(&outline_face(&b, 5.0), &b.mesh).unwrap_or_else(|d| panic!("{d}"));
        // The sagitta of a chord about 12.5 long on the inner arc of radius 100.
        assert!(b.reach > 0.0 && b.reach < 1.0, "{}", b.reach);
        for (name, face) in crate::field::tests::example_faces() {
            let eg = face.element_size;
            let b = background_mesh(&face.outer, eg).unwrap_or_else(|e| panic!("{name}: {e}"));
            check_mesh(&outline_face(&b, eg), &b.mesh).unwrap_or_else(|d| panic!("{name}: {d}"));
            assert_eq!(b.mesh.triangle_count(), 0, "{name}");
            // Every host point lies inside the coarse loop or within `reach` of it.
            let outline = &b.mesh.nodes[..b.mesh.outer_nodes.len()];
            for p in &face.outer {
                let d = (0..outline.len())
                    .map(|k| {
                        point_segment_distance(*p, outline[k], outline[(k + 1) % outline.len()])
                    })
                    .fold(f64::INFINITY, f64::min);
                // (The reach is measured to whole chords, here to their halves.)
                assert!(
                    d <= b.reach * (1.0 + 1e-9),
                    "{name}: {p} is {d} from the coarse loop"
                );
            }
        }
    }

    #[test]
    fn a_neck_narrower_than_the_spacing_keeps_the_loop_simple() {
        // Two 60 x 60 squares joined by a neck 2 wide (spacing 12.5): chords across the neck
        // would cross; the coarse loop must stay simple and the mesh valid.
        let corners = [
            (0., 0.),
            (60., 0.),
            (60., 29.),
            (120., 29.),
            (120., 0.),
            (180., 0.),
            (180., 60.),
            (120., 60.),
            (120., 31.),
            (60., 31.),
            (60., 60.),
            (0., 60.),
        ]
        .map(|(x, y)| DVec2::new(x, y));
        let mut outer = Vec::new();
        for i in 0..corners.len() {
            let (a, c) = (corners[i], corners[(i + 1) % corners.len()]);
            let k = (a.distance(c) / 1.0).ceil() as usize;
            for j in 0..k {
                outer.push(a.lerp(c, j as f64 / k as f64));
            }
        }
        let b = background_mesh(&outer, 5.0).unwrap();
        check_mesh(&outline_face(&b, 5.0), &b.mesh).unwrap_or_else(|d| panic!("{d}"));
        assert!(b.kept.len() < outer.len());
    }

    #[test]
    fn coarse_loop_of_a_triangle_is_meshed() {
        let outer = vec![DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(0.0, 1.0)];
        let b = background_mesh(&outer, 5.0).unwrap();
        check_mesh(&outline_face(&b, 5.0), &b.mesh).unwrap();
        // One triangle, split into three quads.
        assert_eq!((b.mesh.elements.len(), b.mesh.triangle_count()), (3, 0));
        assert!(background_mesh(&outer, 0.0).is_err());
        assert!(background_mesh(&outer[..2], 1.0).is_err());
    }
}
