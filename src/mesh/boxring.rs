//! Box rings: a small convex hole in an open, near-Cartesian part of a face gets, instead
//! of its paved row, a ring of points on a rectangle of the lattice around it, so that the
//! quads between the hole and the rectangle take the hole's turn of 360 degrees on the
//! hole itself rather than on interior nodes.
//!
//! Why: by the quad-mesh index count (sum over interior nodes of 4 - valence, plus sum
//! over boundary nodes of 2 - quads at the node, is 4 x the Euler characteristic), a hole
//! all of whose nodes carry 2 quads (the paved row: one quad per segment) leaves a net -4
//! of interior defects, four valence-5 nodes near the hole, and the valence cleanup
//! ([`super::valence`]) cannot move them onto the hole one at a time (the first such move
//! leaves its neighbours off right angles until the other three are made). If four hole
//! nodes about 90 degrees apart carry 3 quads each, the ring can be regular: a node's
//! third quad is a corner quad (the hole node and three nodes of the rectangle, one of
//! them its corner), every other ring quad spans one hole segment. The rectangle then has
//! n + 8 edges for a hole of n segments, every node of it valence 4 once the lattice
//! outside meets it. The points are only placed: triangulation, recombination, smoothing
//! and the cleanups make the quads, and do (the rectangle's nodes are free like row
//! points, so smoothing rounds the ring off). Round a hexagon they did only now and then,
//! so a hexagon's ring is explicit ([`EXPLICIT_SEGMENTS`], session 14): its rectangle's
//! sides are internal edges of the triangulation, its points stay on the lattice through
//! presmoothing, and its ten quads ([`BoxRing::quads`]: each cell round the inner block,
//! the block's nodes replaced by the hexagon's) take the place of the triangles inside;
//! e_panel (60 hexagons, frozen): condition number 0.942 -> 0.953, irregular interior
//! nodes 5.0 -> 3.8 %, min_length 11 -> 10, angle 1 -> 0, any 16 -> 17, 4 triangles (22
//! before the triangle-pair passes ran within the target too), no other example face
//! changed.
//!
//! The rectangle has n + 8 edges whatever the hole's size: round a hole of fine segments
//! it stands far off and its quads fail max_edge: [`MAX_MEAN_QUAD_AREA`] and
//! [`MAX_CORNER_REACH`] refuse the worst before meshing, and [`super::ring_retry`] meshes
//! the region round any that still fail anew with the hole's paved row.
//!
//! The rectangle's nodes are lattice positions (same anchor, axes and spacing as
//! [`super::placement::lattice_points`]), so the lattice outside continues it. A hole
//! qualifies when it has an even number of segments in
//! [`MIN_SEGMENTS`]..=[`MAX_SEGMENTS`] and is convex; its rectangle (the one of n + 8
//! edges whose centre and aspect are nearest the hole's, at most [`MAX_OFFSET`] off
//! centre) must leave [`MIN_CLEARANCE`] Eg between itself and the hole,
//! [`OUTER_CLEARANCE`] Eg to the outer loop and [`OTHER_CLEARANCE`] Eg to every other
//! hole without a ring (more from a side far from its hole, [`WIDE_GAP`]), and must not
//! overlap another ring; two rings may share a lattice line (its nodes once), each node
//! on it then carrying two quads of each ring.
//!
//! Measured with the mesher bench's setup (irregular interior nodes, valence != 4):
//! caxif_as1_lbracket_face1 (one 10-segment hole in a near-Cartesian plate) 5.6 -> 0.0 %
//! (11 -> 0 nodes, condition number 0.953 -> 0.974), caxif_as1_plate_face1 (two clusters
//! of three 10-segment holes, rings side by side) 4.9 -> 1.9 % (47 -> 18, 0.945 ->
//! 0.952), d_irregular 13.5 -> 12.3 % (0.764 -> 0.791), no other example face changed,
//! no triangle or failing element more; through the pipeline, e_panel's 20 square template
//! boxes of 8 and 12 segments take rings: condition number 0.854 -> 0.875, 1 044 -> 1 042
//! failing elements, its residual mesh's irregular interior nodes 466 -> 342, and about
//! 5.5 % fewer pipeline instructions. Tried and measured worse: rings kept one lattice
//! line apart (plate_face1's clusters then get none); without the wide-side rule, the
//! plate's outermost rings (2 Eg from the outer loop on their far side) left 8 max_edge
//! failures between the loop's row and the ring; hexagons (6 segments) took e_panel
//! 5.0 -> 3.1 % but 0 -> 18 triangles and c_arcstrip 17.0 -> 21.2 %.

use super::placement::SegmentIndex;
use glam::DVec2;

/// Fewest and most hole segments a box ring is tried for.
pub const MIN_SEGMENTS: usize = 8;
pub const MAX_SEGMENTS: usize = 16;

/// A hexagon gets an explicit ring ([`BoxRing::explicit`]): its ten quads are emitted as
/// they are, not left to recombination, and only where they fit (session 14, measured with
/// examples/mesh_faces, irregular_faces and pipeline_faces): recombination made rings of
/// n + 8 = 14 points round e_panel's hexagons only now and then (condition number 0.942
/// -> 0.949 but 12 triangles, 8 max_edge failures), as it makes them round larger holes.
pub const EXPLICIT_SEGMENTS: usize = 6;

/// An explicit ring's inner block (the rectangle less a cell each side, whose nodes the
/// hexagon's take the place of) may differ from the hexagon's extent by at most this many
/// Eg along either axis: a hexagon much smaller than its block leaves the ring's corner
/// quads long (e_panel's hexagons of radius 0.3 Eg in a 2 x 1 block: max_edge and angle
/// failures). Over the example faces 0.7 against 0.6: condition number of e_panel 0.953
/// against 0.950, against 1.0: 0.956 but 4 angle failures and 11 more failing elements.
pub const EXPLICIT_FIT: f64 = 0.7;

/// Least distance (Eg) from an explicit ring's points to the outer loop. At the common
/// [`OUTER_CLEARANCE`], c_arcstrip's hexagons between its curved loops took rings and the
/// face lost (condition number 0.809 -> 0.760, irregular nodes 17.0 -> 19.8 %, 2 triangles
/// more); at 2.5 (or 3.0) no face but e_panel changes, at 3.5 e_panel keeps fewer rings
/// (0.952).
pub const EXPLICIT_OUTER_CLEARANCE: f64 = 2.5;

/// Largest mean area (cells) of a ring's quads, the rectangle less the hole over n + 4:
/// a ring round a hole of fine segments is refused before it is meshed, where
/// [`super::ring_retry`] would mesh its region once more without it. Measured (session 16):
/// no example face changes at 1.3 (at 1.2 one does, max_edge failures 17 -> 35 over them);
/// over examples/unseen_faces' 25 faces, rule off -> on, seed 1: triangles 96 -> 80,
/// failing elements 398 -> 384, quick-profile instructions 3 219 -> 2 904 M; seed 2:
/// triangles 74 -> 56, max_edge failures 33 -> 17, failing elements 288 -> 293, 3 200 ->
/// 2 787 M.
pub const MAX_MEAN_QUAD_AREA: f64 = 1.3;

/// Largest reach (Eg) of a ring's corner: the distance from a corner of the hole's extent
/// to the rectangle's, were the rectangle centred on the hole (half its width less half the
/// hole's, along each axis), at most the diagonal of a square of max_edge sides (Table I's
/// 1.5 Eg). Beyond it a right-angled corner quad would need sides past max_edge, and the
/// quads recombination and smoothing made there failed max_edge or an angle criterion on
/// almost every such ring, whose region [`super::ring_retry`] then meshed again: a ring
/// refused here saves that meshing. Centred, not as placed: a rectangle of odd
/// width round a hole of even extent sits half a cell off, and the example faces' decagons
/// (n = 10, 0.62 Eg segments, reach 1.84 in their 5 x 4 rectangles, 2.26 at the far
/// corner as placed) mesh well. Measured (session 17) over examples/unseen_faces' seeds
/// 1, 2 and 3 (25 faces each, bench parameters), rule off -> on: every example face the
/// same; triangles 80 -> 70, 56 -> 46, 62 -> 56; failing elements 384 -> 380, 293 -> 284,
/// 459 -> 474; mean condition number 0.747 -> 0.750, 0.799 -> 0.802, 0.772 -> 0.775.
/// The rings it refuses are round 8-node holes of 0.31 Eg segments (reach 2.28 in 4 x 4;
/// on seeds 1 and 2, 18 of 19 such rings failed and their regions were meshed again) and
/// 12-node holes of 0.44-0.54 Eg segments in 6 x 4 and 7 x 3 rectangles (reach 2.17-2.75;
/// all 22 failed); it keeps 8-node holes of 0.46 Eg segments (1.98 in 4 x 4, 5 of 18
/// failed).
pub const MAX_CORNER_REACH: f64 = super::limits::MAX_EDGE_FACTOR * std::f64::consts::SQRT_2;

/// Least distance (Eg) from every hole node to the rectangle's sides.
pub const MIN_CLEARANCE: f64 = 0.5;

/// Largest offset (Eg) of the rectangle's centre from the hole's along either axis.
pub const MAX_OFFSET: f64 = 0.5 + 1e-9;

/// Least distance (Eg) from every rectangle node to the outer loop: its paved row lies at
/// 1 Eg, the lattice line between row and rectangle at 1.5 Eg or more is kept.
pub const OUTER_CLEARANCE: f64 = 1.5;

/// The nodes of a side of the rectangle farther than WIDE_GAP Eg from the hole need
/// WIDE_GAP_FACTOR times the excess more clearance from other loops: smoothing pulls such
/// a side toward its hole and stretches the cells beyond it (caxif_as1_plate_face1's
/// outermost rings, 2 Eg from the outer loop on a side 2 Eg from the hole: 8 max_edge
/// failures without the rule, a factor of 1 lets them through).
pub const WIDE_GAP: f64 = 1.5;
pub const WIDE_GAP_FACTOR: f64 = 2.0;

/// Least distance (Eg) from every rectangle node to every other hole without a ring.
/// 2.0 -> 1.5 (session 13, measured with examples/irregular_faces, mesh_faces and
/// pipeline_faces): caxif_as1_lbracket_face2's middle hole, 1.5-2 Eg below two holes near
/// the outer loop, gets a ring: irregular interior nodes 10.1 -> 7.0 % (14 of 138 -> 10 of
/// 142; Gmsh fdq 17.2 %), condition number 0.873 -> 0.879, no triangle and the same
/// failures (6 min_length, forced); no other line of the three drivers changed. (Session
/// 10 had measured the same clearance at 0.880 -> 0.873, before the far-pair pass and the
/// shear relaxation.)
pub const OTHER_CLEARANCE: f64 = 1.5;

/// The ring of one hole: its points (counter-clockwise) and the rectangle in lattice
/// coordinates (node indices, lower-left and upper-right).
#[derive(Debug, Clone, PartialEq)]
pub struct BoxRing {
    /// Index of the hole in the face's loops (outer loop 0).
    pub loop_index: usize,
    pub points: Vec<DVec2>,
    lo: (i64, i64),
    hi: (i64, i64),
    /// Whether the mesher emits the ring's quads itself ([`BoxRing::quads`]) instead of
    /// leaving the ring to recombination ([`EXPLICIT_SEGMENTS`]).
    pub explicit: bool,
}

/// The lattice frame: anchor, axes and spacing.
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    anchor: DVec2,
    e1: DVec2,
    e2: DVec2,
    h: f64,
}

impl Frame {
    pub fn new(anchor: DVec2, theta: f64, h: f64) -> Frame {
        let e1 = DVec2::new(theta.cos(), theta.sin());
        Frame {
            anchor,
            e1,
            e2: e1.perp(),
            h,
        }
    }

    /// Lattice coordinates (in units of h).
    fn coords(&self, p: DVec2) -> DVec2 {
        let d = p - self.anchor;
        DVec2::new(d.dot(self.e1), d.dot(self.e2)) / self.h
    }

    /// Position of lattice node (i, j), by the lattice's own formula.
    fn node(&self, i: i64, j: i64) -> DVec2 {
        let x = i as f64 * self.h;
        let y = j as f64 * self.h;
        self.anchor + x * self.e1 + y * self.e2
    }
}

impl BoxRing {
    /// Whether `p` lies inside the rectangle or within half a cell of it (lattice points
    /// there would crowd the ring).
    pub fn covers(&self, frame: &Frame, p: DVec2) -> bool {
        let q = frame.coords(p);
        q.x > self.lo.0 as f64 - 0.5
            && q.x < self.hi.0 as f64 + 0.5
            && q.y > self.lo.1 as f64 - 0.5
            && q.y < self.hi.1 as f64 + 0.5
    }

    /// The ring's closed polyline as segments.
    pub fn segments(&self) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
        let n = self.points.len();
        (0..n).map(move |k| (self.points[k], self.points[(k + 1) % n]))
    }
}

fn is_convex(l: &[DVec2]) -> bool {
    let n = l.len();
    let mut sign = 0.0f64;
    for i in 0..n {
        let a = l[(i + n - 1) % n];
        let v = l[i];
        let b = l[(i + 1) % n];
        let c = (v - a).perp_dot(b - v);
        if c == 0.0 {
            continue;
        }
        if sign == 0.0 {
            sign = c.signum();
        } else if c.signum() != sign {
            return false;
        }
    }
    sign != 0.0
}

/// Whether rectangles `p` and `q` (lattice node indices) do not overlap (they may share
/// a side or part of one).
fn apart(p: &BoxRing, q: &BoxRing) -> bool {
    p.hi.0 <= q.lo.0 || q.hi.0 <= p.lo.0 || p.hi.1 <= q.lo.1 || q.hi.1 <= p.lo.1
}

/// Whether the unboxed loop `l`, whose bounding box is `bounds`, comes within `r` of ring
/// `b` or lies inside it.
fn crowds(b: &BoxRing, frame: &Frame, l: &[DVec2], bounds: (DVec2, DVec2), r: f64) -> bool {
    // The cheap test first: a face may have many holes, most far from any one ring.
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for p in &b.points {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    if bounds.0.cmpgt(hi + r).any() || bounds.1.cmplt(lo - r).any() {
        return false;
    }
    let n = l.len();
    b.covers(frame, l[0])
        || b.points.iter().any(|&p| {
            (0..n).any(|k| {
                super::placement::point_segment_distance_sq(p, l[k], l[(k + 1) % n]) < r * r
            })
        })
}

/// The rectangles a hole could take, best first: every one with n + 8 edges that keeps
/// [`MIN_CLEARANCE`] from the hole and, for each `(r, counts)` of `clear`, `r` from every
/// segment `counts` holds (by index), ranked by how far its centre and aspect are from
/// the hole's (`clear[0]` the outer loop's, which a hexagon's explicit ring keeps
/// [`EXPLICIT_OUTER_CLEARANCE`] from; its quads must fit, [`EXPLICIT_FIT`]).
fn candidates(
    li: usize,
    l: &[DVec2],
    frame: &Frame,
    index: &SegmentIndex,
    clear: &[(f64, &dyn Fn(usize) -> bool)],
) -> Vec<BoxRing> {
    let n = l.len();
    let q: Vec<DVec2> = l.iter().map(|&p| frame.coords(p)).collect();
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for p in &q {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let ext = hi - lo;
    let centre = 0.5 * (lo + hi);
    let hole_area = crate::geom::polygon::signed_area(&q).abs();
    // Half the rectangle's perimeter, in cells: n + 8 edges in all.
    let half = ((n + 8) / 2) as i64;
    let mut ranked: Vec<(f64, BoxRing)> = Vec::new();
    for a in 2..=half - 2 {
        let b = half - a;
        let aspect = ((a - b) as f64 - (ext.x - ext.y)).abs();
        let i_lo = (hi.x + MIN_CLEARANCE - a as f64).ceil() as i64;
        let i_hi = (lo.x - MIN_CLEARANCE).floor() as i64;
        let j_lo = (hi.y + MIN_CLEARANCE - b as f64).ceil() as i64;
        let j_hi = (lo.y - MIN_CLEARANCE).floor() as i64;
        for i0 in i_lo..=i_hi {
            for j0 in j_lo..=j_hi {
                let (i1, j1) = (i0 + a, j0 + b);
                let off = DVec2::new(
                    (0.5 * (i0 + i1) as f64 - centre.x).abs(),
                    (0.5 * (j0 + j1) as f64 - centre.y).abs(),
                );
                // Off centre by more than the lattice's rounding, one side's quads grow
                // long.
                if off.max_element() > MAX_OFFSET {
                    continue;
                }
                let off = off.x + off.y;
                let ij = perimeter((i0, j0), (i1, j1));
                let points: Vec<DVec2> = ij.iter().map(|&(i, j)| frame.node(i, j)).collect();
                let middle = frame.node(i0, j0).lerp(frame.node(i1, j1), 0.5);
                let half_diag = 0.5 * frame.h * ((a * a + b * b) as f64).sqrt();
                // A side far from the hole: smoothing pulls it in and stretches the cells
                // outside it, which need the more room (along its normal: its corners
                // stand on the sides next to it).
                let gaps = [
                    lo.y - j0 as f64,
                    i1 as f64 - hi.x,
                    j1 as f64 - hi.y,
                    lo.x - i0 as f64,
                ];
                let extra = |k: usize| {
                    let (i, j) = ij[k];
                    let (inside_i, inside_j) = (i > i0 && i < i1, j > j0 && j < j1);
                    let on = [
                        j == j0 && inside_i,
                        i == i1 && inside_j,
                        j == j1 && inside_i,
                        i == i0 && inside_j,
                    ];
                    (0..4)
                        .filter(|&s| on[s])
                        .map(|s| (WIDE_GAP_FACTOR * (gaps[s] - WIDE_GAP)).max(0.0))
                        .fold(0.0, f64::max)
                        * frame.h
                };
                let crowded = clear.iter().any(|(r, counts)| {
                    points
                        .iter()
                        .enumerate()
                        .any(|(k, &p)| index.any_within_where(p, *r + extra(k), counts))
                        || index.any_within_where(middle, half_diag, counts)
                });
                if crowded {
                    continue;
                }
                let explicit = n == EXPLICIT_SEGMENTS;
                // The ring's n + 4 quads share the rectangle less the hole: on average
                // much above a cell, they are stretched to reach the hole.
                if !explicit && ((a * b) as f64 - hole_area) / (n + 4) as f64 > MAX_MEAN_QUAD_AREA {
                    continue;
                }
                // The ring's corner quads span from the hole to the rectangle's corners.
                let reach = (0.5 * (a as f64 - ext.x)).hypot(0.5 * (b as f64 - ext.y));
                if !explicit && reach > MAX_CORNER_REACH {
                    continue;
                }
                let ring = BoxRing {
                    loop_index: li,
                    points,
                    lo: (i0, j0),
                    hi: (i1, j1),
                    explicit,
                };
                if explicit {
                    let fit = ((a - 2) as f64 - ext.x)
                        .abs()
                        .max(((b - 2) as f64 - ext.y).abs());
                    let (_, outer) = clear[0];
                    let r = EXPLICIT_OUTER_CLEARANCE * frame.h;
                    if fit > EXPLICIT_FIT
                        || !ring.quads_convex(frame, l)
                        || ring
                            .points
                            .iter()
                            .any(|&p| index.any_within_where(p, r, outer))
                    {
                        continue;
                    }
                }
                ranked.push((aspect + off, ring));
            }
        }
    }
    // Stable: ties keep the enumeration order, a function of the input alone.
    ranked.sort_by(|x, y| x.0.total_cmp(&y.0));
    ranked.into_iter().map(|(_, r)| r).collect()
}

/// Box rings for the qualifying inner loops of `loops` (outer first), on the lattice
/// `frame`; `index` holds every loop segment in loop order. Holes are taken in order, each
/// its best rectangle not overlapping those taken before and clear of the holes left
/// without one; the loops listed in `refused` (indices into `loops`) get none. Rings
/// sharing a side list its nodes each: the caller keeps one of each.
pub fn box_rings(
    loops: &[&[DVec2]],
    frame: &Frame,
    index: &SegmentIndex,
    refused: &[usize],
) -> Vec<BoxRing> {
    let mut seg_loop: Vec<usize> = Vec::new();
    for (li, l) in loops.iter().enumerate() {
        seg_loop.extend(std::iter::repeat_n(li, l.len()));
    }
    let qualifies: Vec<bool> = loops
        .iter()
        .enumerate()
        .map(|(li, l)| {
            let n = l.len();
            li > 0
                && !refused.contains(&li)
                && (n == EXPLICIT_SEGMENTS || (MIN_SEGMENTS..=MAX_SEGMENTS).contains(&n))
                && n % 2 == 0
                && is_convex(l)
        })
        .collect();
    if !qualifies.iter().any(|&q| q) {
        return Vec::new();
    }
    let r_outer = OUTER_CLEARANCE * frame.h;
    let r = OTHER_CLEARANCE * frame.h;
    let outer = |si: usize| seg_loop[si] == 0;
    let inner = |si: usize| seg_loop[si] > 0 && !qualifies[seg_loop[si]];
    let clear: [(f64, &dyn Fn(usize) -> bool); 2] = [(r_outer, &outer), (r, &inner)];
    let cands: Vec<Vec<BoxRing>> = loops
        .iter()
        .enumerate()
        .map(|(li, l)| {
            if qualifies[li] {
                candidates(li, l, frame, index, &clear)
            } else {
                Vec::new()
            }
        })
        .collect();
    let bounds: Vec<(DVec2, DVec2)> = loops
        .iter()
        .map(|l| {
            l.iter().fold(
                (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                |(lo, hi), p| (lo.min(*p), hi.max(*p)),
            )
        })
        .collect();
    // A hole left without a ring is a plain loop to every other ring: rings are chosen
    // again, in order, until no hole loses its ring.
    let mut plain = vec![false; loops.len()];
    loop {
        let mut taken: Vec<BoxRing> = Vec::new();
        let mut lost = false;
        for (li, c) in cands.iter().enumerate() {
            if !qualifies[li] || plain[li] {
                continue;
            }
            let fits = |b: &BoxRing| {
                taken.iter().all(|t| apart(b, t))
                    && loops.iter().enumerate().all(|(lj, l)| {
                        !plain[lj] || !qualifies[lj] || !crowds(b, frame, l, bounds[lj], r)
                    })
            };
            match c.iter().find(|b| fits(b)) {
                Some(b) => taken.push(b.clone()),
                None => {
                    plain[li] = true;
                    lost = true;
                }
            }
        }
        if !lost {
            return taken;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::check::check_mesh;
    use crate::mesh::test_loops::{circle, rect};
    use crate::mesh::{mesh_domain, Domain, Mesh, MeshParams};

    fn rings_of(domain: &Domain, eg: f64) -> Vec<BoxRing> {
        let loops: Vec<&[DVec2]> = domain.loops().collect();
        let mut segs = Vec::new();
        for l in &loops {
            for i in 0..l.len() {
                segs.push((l[i], l[(i + 1) % l.len()]));
            }
        }
        let index = SegmentIndex::new(segs, eg);
        box_rings(&loops, &Frame::new(loops[0][0], 0.0, eg), &index, &[])
    }

    /// Interior nodes whose edge valence is not 4.
    fn irregular(mesh: &Mesh, frozen: usize) -> usize {
        let (valence, _) = crate::mesh::edge_valences(mesh.nodes.len(), &mesh.elements);
        valence[frozen..].iter().filter(|&&v| v != 4).count()
    }

    fn plate(holes: Vec<Vec<DVec2>>) -> Domain {
        Domain {
            name: "plate".into(),
            outer: rect(40.0, 30.0, 2.0),
            inner: holes,
        }
    }

    #[test]
    fn a_round_hole_in_the_open_gets_a_ring_of_n_plus_8_lattice_points() {
        let domain = plate(vec![circle(DVec2::new(20.3, 15.2), 2.0, 10)]);
        let rings = rings_of(&domain, 2.0);
        assert_eq!(rings.len(), 1);
        assert_eq!(rings[0].loop_index, 1);
        assert_eq!(rings[0].points.len(), 18);
        for p in &rings[0].points {
            assert!((p.x / 2.0 - (p.x / 2.0).round()).abs() < 1e-9, "{p}");
            assert!((p.y / 2.0 - (p.y / 2.0).round()).abs() < 1e-9, "{p}");
            assert!(p.distance(DVec2::new(20.3, 15.2)) > 3.0, "{p}");
        }
    }

    #[test]
    fn a_ring_whose_corners_reach_past_max_edge_is_refused() {
        // Eight segments of 0.31 Eg round a hole 0.8 Eg across: a 4 x 4 rectangle reaches
        // 2.28 Eg from the hole's extent to its corners, past 1.5 sqrt(2).
        let fine = plate(vec![circle(DVec2::new(20.3, 15.2), 0.8, 8)]);
        assert!(rings_of(&fine, 2.0).is_empty());
        // Eight of 0.46 Eg round 1.2 Eg: 1.98, within it.
        let wider = plate(vec![circle(DVec2::new(20.3, 15.2), 1.2, 8)]);
        let rings = rings_of(&wider, 2.0);
        assert_eq!(rings.len(), 1);
        assert_eq!(rings[0].points.len(), 16);
    }

    #[test]
    fn the_ring_takes_the_holes_turn_off_the_interior_nodes() {
        let domain = plate(vec![circle(DVec2::new(20.3, 15.2), 2.0, 10)]);
        let (ringed, a) = ring_beats_paved_row(&domain);
        assert!(a <= 2, "ring {a} irregular nodes");
        assert_eq!(ringed.triangle_count(), 0);
    }

    /// The domain meshed with box rings (checked) and its irregular interior nodes, which
    /// must be fewer than with paved rows instead.
    fn ring_beats_paved_row(domain: &Domain) -> (Mesh, usize) {
        let frozen = domain.loop_point_count();
        let mut p = MeshParams::new(2.0);
        p.cartesian_core = false;
        let ringed = mesh_domain(domain, &p).unwrap().mesh;
        check_mesh(&domain.to_face(2.0), &ringed).unwrap();
        p.box_rings = false;
        let paved = mesh_domain(domain, &p).unwrap().mesh;
        let (a, b) = (irregular(&ringed, frozen), irregular(&paved, frozen));
        assert!(a < b, "ring {a}, paved row {b} irregular nodes");
        (ringed, a)
    }

    #[test]
    fn holes_side_by_side_share_a_side_of_their_rings() {
        let domain = plate(vec![
            circle(DVec2::new(14.0, 15.0), 2.0, 10),
            circle(DVec2::new(22.0, 15.0), 2.0, 10),
        ]);
        let rings = rings_of(&domain, 2.0);
        assert_eq!(rings.len(), 2);
        let shared = rings[0]
            .points
            .iter()
            .filter(|p| rings[1].points.contains(p))
            .count();
        assert!(shared >= 2, "{shared} shared nodes");
        let mut p = MeshParams::new(2.0);
        p.cartesian_core = false;
        let out = mesh_domain(&domain, &p).unwrap();
        check_mesh(&domain.to_face(2.0), &out.mesh).unwrap();
        assert_eq!(out.mesh.triangle_count(), 0);
    }

    #[test]
    fn a_hexagon_gets_its_ring_quads_as_they_are() {
        // A hexagon 1.6 Eg across, vertices along x: a 3 x 4 rectangle whose inner block
        // (1 x 2) has a node where each vertex points. Its ten quads: four hexagon nodes
        // carry three of them (the corner quads), two carry two; every quad convex.
        let hex = circle(DVec2::new(20.6, 15.4), 1.6, 6);
        let domain = plate(vec![hex.clone()]);
        let frame = Frame::new(domain.outer[0], 0.0, 2.0);
        let rings = rings_of(&domain, 2.0);
        assert_eq!(rings.len(), 1);
        assert!(rings[0].explicit);
        assert_eq!(rings[0].points.len(), 14);
        let quads = rings[0].quads(&frame, &hex).unwrap();
        assert_eq!(quads.len(), 10);
        let mut uses = [0; 6];
        for q in &quads {
            for c in q {
                if let RingCorner::Hole(k) = c {
                    uses[*k] += 1;
                }
            }
        }
        let mut sorted = uses;
        sorted.sort_unstable();
        assert_eq!(sorted, [2, 2, 3, 3, 3, 3], "{uses:?}");
        assert!(rings[0].quads_convex(&frame, &hex));
        // Meshed: the ring's quads are in the mesh, and the mesh is valid with no
        // triangle and fewer irregular nodes than the paved row leaves.
        let hole_nodes = domain.outer.len()..domain.loop_point_count();
        let (ringed, _) = ring_beats_paved_row(&domain);
        assert_eq!(ringed.triangle_count(), 0);
        let hole_quads = ringed
            .elements
            .iter()
            .filter(|e| e.iter().any(|&v| hole_nodes.contains(&(v as usize))))
            .count();
        assert_eq!(hole_quads, 10);
    }

    #[test]
    fn a_small_hexagon_keeps_its_paved_row() {
        // 0.6 Eg across: its 1 x 2 block is far larger than it, the corner quads long.
        let domain = plate(vec![circle(DVec2::new(20.6, 15.4), 0.6, 6)]);
        assert!(rings_of(&domain, 2.0).is_empty());
    }

    #[test]
    fn crowded_holes_keep_their_paved_rows() {
        // Near the outer loop, and two holes too close for rectangles that do not
        // overlap.
        let near_edge = plate(vec![circle(DVec2::new(4.0, 15.0), 2.0, 10)]);
        assert!(rings_of(&near_edge, 2.0).is_empty());
        let pair = plate(vec![
            circle(DVec2::new(14.0, 15.0), 2.0, 10),
            circle(DVec2::new(19.0, 15.0), 2.0, 10),
        ]);
        assert!(rings_of(&pair, 2.0).is_empty());
        // A concave or odd loop never gets one.
        let mut odd = circle(DVec2::new(20.3, 15.2), 2.0, 9);
        assert!(rings_of(&plate(vec![odd.clone()]), 2.0).is_empty());
        odd.push(DVec2::new(20.3, 15.2));
        assert!(rings_of(&plate(vec![odd]), 2.0).is_empty());
    }
}

/// Where a corner of a ring quad lies: hole node k (in the hole loop's own order), or
/// ring point k ([`BoxRing::points`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RingCorner {
    Hole(usize),
    Point(usize),
}

impl BoxRing {
    /// The ring's quads, counter-clockwise: every lattice cell of the rectangle outside its
    /// inner block (the rectangle less a cell each side, whose perimeter has as many nodes
    /// as the hole), each block node replaced by the hole node matched to it, in order round
    /// both at the cyclic shift whose angles about the two centres differ least. None where
    /// the inner block is not at least a cell each way or its perimeter count is not the
    /// hole's.
    pub fn quads(&self, frame: &Frame, hole: &[DVec2]) -> Option<Vec<[RingCorner; 4]>> {
        let (i0, j0, i1, j1) = (self.lo.0 + 1, self.lo.1 + 1, self.hi.0 - 1, self.hi.1 - 1);
        if i1 <= i0 || j1 <= j0 {
            return None;
        }
        let block = perimeter((i0, j0), (i1, j1));
        let n = hole.len();
        if block.len() != n {
            return None;
        }
        let ring = perimeter(self.lo, self.hi);
        // The hole counter-clockwise, by its indices (inner loops come either way round).
        let q: Vec<DVec2> = hole.iter().map(|&p| frame.coords(p)).collect();
        let twice_area: f64 = (0..n).map(|k| q[k].perp_dot(q[(k + 1) % n])).sum();
        let order: Vec<usize> = if twice_area > 0.0 {
            (0..n).collect()
        } else {
            (0..n).rev().collect()
        };
        let hc = q.iter().copied().sum::<DVec2>() / n as f64;
        let bc = 0.5 * DVec2::new((i0 + i1) as f64, (j0 + j1) as f64);
        let ha: Vec<f64> = order.iter().map(|&k| (q[k] - hc).to_angle()).collect();
        let ba: Vec<f64> = block
            .iter()
            .map(|&(i, j)| (DVec2::new(i as f64, j as f64) - bc).to_angle())
            .collect();
        let tau = std::f64::consts::TAU;
        let wrap = |d: f64| d - tau * (d / tau).round();
        let cost = |s: usize| {
            (0..n)
                .map(|k| wrap(ha[k] - ba[(k + s) % n]).powi(2))
                .sum::<f64>()
        };
        let shift = (0..n)
            .min_by(|&a, &b| cost(a).total_cmp(&cost(b)))
            .unwrap_or(0);
        let corner = |i: i64, j: i64| -> Option<RingCorner> {
            if let Some(k) = ring.iter().position(|&c| c == (i, j)) {
                return Some(RingCorner::Point(k));
            }
            let b = block.iter().position(|&c| c == (i, j))?;
            Some(RingCorner::Hole(order[(b + n - shift) % n]))
        };
        let mut quads = Vec::with_capacity(n + 4);
        for j in self.lo.1..self.hi.1 {
            for i in self.lo.0..self.hi.0 {
                if (i0..i1).contains(&i) && (j0..j1).contains(&j) {
                    continue;
                }
                quads.push([
                    corner(i, j)?,
                    corner(i + 1, j)?,
                    corner(i + 1, j + 1)?,
                    corner(i, j + 1)?,
                ]);
            }
        }
        Some(quads)
    }

    /// Whether the ring's quads ([`BoxRing::quads`]) are all convex by a clear margin with
    /// the ring's points where they are placed.
    fn quads_convex(&self, frame: &Frame, hole: &[DVec2]) -> bool {
        let Some(quads) = self.quads(frame, hole) else {
            return false;
        };
        quads.iter().all(|q| {
            let p = q.map(|c| match c {
                RingCorner::Hole(k) => hole[k],
                RingCorner::Point(k) => self.points[k],
            });
            super::shape::is_convex(&p)
        })
    }
}

/// The lattice nodes round the rectangle `lo`..`hi`, counter-clockwise from `lo`: the
/// order of [`BoxRing::points`].
fn perimeter(lo: (i64, i64), hi: (i64, i64)) -> Vec<(i64, i64)> {
    let (i0, j0, i1, j1) = (lo.0, lo.1, hi.0, hi.1);
    let mut v = Vec::with_capacity(2 * (i1 - i0 + j1 - j0).max(0) as usize);
    v.extend((i0..i1).map(|i| (i, j0)));
    v.extend((j0..j1).map(|j| (i1, j)));
    v.extend((i0 + 1..=i1).rev().map(|i| (i, j1)));
    v.extend((j0 + 1..=j1).rev().map(|j| (i0, j)));
    v
}

/// Takes out, for each explicit ring, the triangles between its hole and its rectangle
/// (the rectangle's sides are edges of the triangulation, so those are the triangles whose
/// every corner is a hole node or a ring point) and returns the ring's quads
/// ([`BoxRing::quads`]) to put in their place, where they are all strictly convex and
/// cover the same area. `ring_ids` are the node ids of each ring's points, `loops` the
/// face's loops in node order (their nodes the first of `nodes`).
pub fn take_ring_regions(
    rings: &[BoxRing],
    ring_ids: &[Vec<u32>],
    frame: &Frame,
    loops: &[&[DVec2]],
    nodes: &[DVec2],
    tris: &mut Vec<[u32; 3]>,
) -> Vec<super::Element> {
    use super::{shape, Element};
    let mut offsets = Vec::with_capacity(loops.len());
    let mut at = 0;
    for l in loops {
        offsets.push(at);
        at += l.len();
    }
    let area_of = |c: &[u32]| {
        let p: Vec<DVec2> = c.iter().map(|&v| nodes[v as usize]).collect();
        shape::area(&p)
    };
    let mut out = Vec::new();
    let mut in_ring = vec![false; nodes.len()];
    for (r, ids) in rings.iter().zip(ring_ids).filter(|(r, _)| r.explicit) {
        let hole = loops[r.loop_index];
        let Some(quads) = r.quads(frame, hole) else {
            continue;
        };
        let id = |c: RingCorner| match c {
            RingCorner::Hole(k) => Some((offsets[r.loop_index] + k) as u32),
            RingCorner::Point(k) => ids.get(k).copied(),
        };
        let new: Option<Vec<Element>> = quads
            .iter()
            .map(|q| Some([id(q[0])?, id(q[1])?, id(q[2])?, id(q[3])?]))
            .collect();
        let Some(new) = new else { continue };
        if !new.iter().all(|e| shape::exactly_convex(nodes, e)) {
            continue;
        }
        for &v in new.iter().flatten() {
            in_ring[v as usize] = true;
        }
        let inside = |t: &[u32; 3]| t.iter().all(|&v| in_ring[v as usize]);
        let old_area: f64 = tris.iter().filter(|t| inside(t)).map(|t| area_of(t)).sum();
        let new_area: f64 = new.iter().map(|e| area_of(e)).sum();
        let fits = (old_area - new_area).abs() <= 1e-9 * new_area;
        if fits {
            tris.retain(|t| !inside(t));
        }
        // Cleared ring by ring: a face may have many rings and many nodes.
        for &v in new.iter().flatten() {
            in_ring[v as usize] = false;
        }
        if fits {
            out.extend(new);
        }
    }
    out
}
