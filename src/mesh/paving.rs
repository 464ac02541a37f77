//! One paved row along every loop: a point offset into the domain from each loop node, so
//! that after triangulation and recombination each loop segment carries a quad whose far
//! side is the row. Crash analysts want these rows along free edges and around holes, and
//! they move the lattice's ragged end off the boundary into the interior, where smoothing
//! can even it out (row points are free nodes; loop nodes stay frozen).
//!
//! The offset is `depth` along the corner bisector, scaled so the point lies `depth` from
//! both adjacent segments' lines. Corners sharper than [`MIN_CORNER_DEG`] get no row point
//! (the corner takes a triangle or a wedge quad). A point is dropped when it would come
//! closer than 0.9 depth to any loop segment (narrow parts, opposite sides), when its path
//! from the loop passes near another segment, or when it lies within `min_spacing` of a
//! row point kept before it (concave corners, neighbouring loops): first kept wins, in
//! loop order, so the result is a function of the input alone.
//!
//! Narrow strips: the width across each node is measured along its bisector (a ray to the
//! first other segment). A strip narrower than `strip.0` gets no row point from that node
//! (one element across); up to `strip.1` the node's point goes to mid-width instead, so
//! the strip has two layers. One layer between sides of unequal segment counts must take
//! the difference in triangles (a quad over two segments of a hole has a reflex corner);
//! two layers take it on free row nodes, and the triangulation has a perfect matching.
//! The mid row follows the finer side: points from the coarser side only fill its gaps.
//! Measured on caxif_pm2_rotor_face287 (a band 1.3-2.4 Eg wide between a big hole and the
//! outer loop): 16.95 % -> 8.6 % triangles.
//!
//! A ring a little wider than that rule reaches (a face of two loops, every node of both
//! looking across 2.5 Eg up to the 2.9 Eg two rows need, [`ring_wide`]) gets the mid row
//! too: two rows
//! would leave a middle layer under a depth wide. Measured (session 13, with
//! [`super::lift::Target::Angle`] taking the fan quads where the coarser loop meets
//! the mid row into the angle limits): caxif_pm2_rotor_face147 (2.59 Eg wide, 118 and 90
//! segments of 0.6 Eg) 312 -> 222 elements, min_length failures 107 -> 31 (avoidable 22
//! -> 13), any criterion 112 -> 32, no angle failure either way, condition number 0.025 ->
//! 0.830, irregular interior nodes 13.5 -> 11.9 % (14 valence-3 nodes, one per fan);
//! no other example face changes.

use super::placement::SegmentIndex;
use glam::DVec2;

/// Corners (interior angle, degrees) below this get no row point.
pub const MIN_CORNER_DEG: f64 = 60.0;

/// A loop node whose interior angle differs from 180 degrees by more than this (radians)
/// is a corner: its mid-strip point only fills gaps left by the straight parts.
const CORNER_TOLERANCE: f64 = std::f64::consts::PI / 6.0;

/// Row points of one face and the row polyline pieces between consecutive kept points.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Rows {
    pub points: Vec<DVec2>,
    /// Segments between consecutive kept row points of one loop (for keeping the lattice
    /// off the row), plus a zero-length segment per isolated point.
    pub segments: Vec<(DVec2, DVec2)>,
}

/// Whether the domain lies to the left of the loop as given: the outer loop is
/// counter-clockwise (domain inside, left); a hole's domain is outside it.
fn domain_on_left(points: &[DVec2], is_outer: bool) -> bool {
    let ccw = crate::geom::polygon::signed_area(points) > 0.0;
    if is_outer {
        ccw
    } else {
        !ccw
    }
}

/// The row at `depth` along each loop (`loops[0]` is the outer loop), points kept at least
/// `min_spacing` apart (or 3/4 of the local loop spacing where that is finer) and
/// consecutive row points at most `max_gap` apart; across strips between `strip.0` and
/// `strip.1` wide, one row at mid-width (module doc).
pub fn offset_rows(
    loops: &[&[DVec2]],
    index: &SegmentIndex,
    depth: f64,
    min_spacing: f64,
    max_gap: f64,
    strip: (f64, f64),
) -> Rows {
    let mut rows = Rows::default();
    let mut grid = PointGrid::new(loops, min_spacing);
    let mut kept: Vec<Vec<Option<DVec2>>> = loops.iter().map(|l| vec![None; l.len()]).collect();
    // Mid-row points from the coarser side of a strip: tried after every loop's own
    // points, in loop order, so they only fill gaps the finer side left.
    let mut deferred: Vec<(usize, usize, DVec2, f64)> = Vec::new();
    // A ring (two loops) both of whose loops look across a width just too wide for the
    // strip rule gets one mid row from both sides ([`ring_wide`]). Judged for the face,
    // not per loop: a hole alone in such a width (a Cartesian core's zone round it) would
    // meet its surroundings' own row with a mid row and leave triangles.
    let ring = loops.len() == 2
        && loops
            .iter()
            .enumerate()
            .all(|(li, lp)| ring_wide(lp, domain_on_left(lp, li == 0), index, depth, strip));
    let reach = if ring { f64::INFINITY } else { strip.1 };
    for (li, lp) in loops.iter().enumerate() {
        let n = lp.len();
        let left = domain_on_left(lp, li == 0);
        for i in 0..n {
            let Some((n_in, interior)) = bisector(lp, i, left) else {
                continue;
            };
            let (a, v, b) = (lp[(i + n - 1) % n], lp[i], lp[(i + 1) % n]);
            let local = 0.5 * ((v - a).length() + (b - v).length());
            let mut dist = depth / (0.5 * interior).sin();
            // How far the point must stay from every segment: 0.9 depth for a row, 3/4
            // of the half-width across a strip (the strip's own ends may come closer
            // than its sides).
            let mut clear = 0.9 * depth;
            let mut path_clear = 0.49 * depth;
            // Across a strip too narrow for a row on each side, one row at mid-width:
            // two layers whose triangulation has a perfect matching even where the two
            // sides carry different segment counts (one layer cannot absorb the
            // difference without triangles).
            let mut coarse_side = false;
            let reach = reach.min(2.0 * dist + 0.9 * depth).max(strip.1);
            if let Some((w, far)) = index.ray_hit(v, n_in, 1e-9 * depth, reach) {
                if w < strip.0 {
                    continue;
                }
                if w < 2.0 * dist + 0.9 * depth {
                    dist = 0.5 * w;
                    let half = 0.5 * w * (0.5 * interior).sin();
                    clear = 0.75 * half;
                    path_clear = 0.49 * half;
                    // The mid row follows the finer side: its layer then needs no fan of
                    // two loop segments (a reflex corner on a hole), and the coarser
                    // side's layer takes the difference on free row nodes.
                    // A corner's bisector crosses the strip at a slant: its point would
                    // take the place of its neighbours' own, so it only fills gaps too.
                    coarse_side = local > 1.1 * far
                        || (interior - std::f64::consts::PI).abs() > CORNER_TOLERANCE;
                }
            }
            let p = v + dist * n_in;
            // Where the loop is finer than the row spacing, the row follows the loop's
            // spacing: one row point per loop node, so each segment gets its quad.
            // Along a convex arc the row is shorter than the loop: consecutive row points
            // lie about `dist` times the turn closer than their loop nodes, so the spacing
            // they must keep shrinks with it (abc_0_13_face15, a strip round the arc at
            // each end: 8 -> 2 triangles, its 2 failing elements to 0). Corners keep the
            // loop's spacing: their neighbours' points would crowd them. At most half the
            // loop's spacing is given up (a row deeper than the arc's radius).
            let exterior = std::f64::consts::PI - interior;
            let row_local = if exterior > 0.0 && exterior < CORNER_TOLERANCE {
                (local - dist * exterior).max(0.5 * local)
            } else {
                local
            };
            let spacing = min_spacing.min(0.75 * row_local);
            if !p.is_finite()
                || index.any_within(p, clear)
                || index.any_within(0.5 * (v + p), path_clear)
            {
                continue;
            }
            if coarse_side {
                deferred.push((li, i, p, spacing));
                continue;
            }
            if grid.any_within(p, spacing) {
                continue;
            }
            grid.insert(p);
            kept[li][i] = Some(p);
            rows.points.push(p);
        }
    }
    for (li, i, p, spacing) in deferred {
        if !grid.any_within(p, spacing) {
            grid.insert(p);
            kept[li][i] = Some(p);
            rows.points.push(p);
        }
    }
    for (li, lp) in loops.iter().enumerate() {
        let n = lp.len();
        let kept = &kept[li];
        // Row pieces between consecutive kept points; a piece longer than `max_gap`
        // (the row around a small hole is longer than the hole) gets evenly spaced extra
        // points so no row edge exceeds it.
        for i in 0..n {
            let Some(p) = kept[i] else { continue };
            match kept[(i + 1) % n] {
                Some(q) if n > 1 => {
                    let len = p.distance(q);
                    // A piece whose length overflowed (points near the float range)
                    // gets no extra points: the cast would saturate to usize::MAX and the
                    // loop below would never end.
                    let extra = (len / max_gap).ceil();
                    let extra = if extra.is_finite() { extra as usize } else { 1 };
                    let mut prev = p;
                    for k in 1..extra {
                        let m = p + (q - p) * (k as f64 / extra as f64);
                        if !index.any_within(m, 0.9 * depth) && !grid.any_within(m, min_spacing) {
                            grid.insert(m);
                            rows.points.push(m);
                            rows.segments.push((prev, m));
                            prev = m;
                        }
                    }
                    rows.segments.push((prev, q));
                }
                _ => {
                    if kept[(i + n - 1) % n].is_none() {
                        rows.segments.push((p, p));
                    }
                }
            }
        }
    }
    rows
}

/// The inward bisector of loop node `i` and its interior angle (radians), or None for a
/// corner sharper than [`MIN_CORNER_DEG`] or a degenerate one (no row point).
fn bisector(lp: &[DVec2], i: usize, left: bool) -> Option<(DVec2, f64)> {
    let n = lp.len();
    let (a, v, b) = (lp[(i + n - 1) % n], lp[i], lp[(i + 1) % n]);
    let t1 = (v - a).normalize_or_zero();
    let t2 = (b - v).normalize_or_zero();
    // Interior angle on the domain side.
    let turn = t1.perp_dot(t2).atan2(t1.dot(t2)); // left turn positive
    let interior = if left {
        std::f64::consts::PI - turn
    } else {
        std::f64::consts::PI + turn
    };
    if interior.to_degrees() < MIN_CORNER_DEG {
        return None;
    }
    let n_in = (t1 + t2).perp();
    if n_in.length_squared() < 1e-24 {
        return None;
    }
    let n_in = n_in.normalize();
    Some((if left { n_in } else { -n_in }, interior))
}

/// Whether every row node of the loop looks across a strip wider than `strip.1` but
/// narrower than two rows need (2 depth + 0.9 depth): one loop of a ring of nearly even
/// width just too wide for the per-node rule. Two rows there leave a middle layer
/// under a depth wide whose quads fail min_length wherever the loop segments are short
/// (caxif_pm2_rotor_face147, a ring 2.59 Eg wide at 0.6 Eg segments); one mid row gives
/// two layers of half the width. Judged per loop, not per node: a band whose width
/// crosses `strip.1` here and there would switch layouts along it, each switch a fan
/// (caxif_pm2_rotor_face97, 2.0-2.8 Eg wide: 2 -> 6 triangles when judged per node).
fn ring_wide(
    lp: &[DVec2],
    left: bool,
    index: &SegmentIndex,
    depth: f64,
    strip: (f64, f64),
) -> bool {
    for i in 0..lp.len() {
        let Some((n_in, interior)) = bisector(lp, i, left) else {
            continue;
        };
        let two_rows = 2.0 * depth / (0.5 * interior).sin() + 0.9 * depth;
        match index.ray_hit(lp[i], n_in, 1e-9 * depth, two_rows) {
            Some((w, _)) if w > strip.1 => {}
            _ => return false,
        }
    }
    true
}

/// Points binned on a uniform grid for "is any point closer than r" queries.
struct PointGrid {
    lo: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<DVec2>>,
}

impl PointGrid {
    fn new(loops: &[&[DVec2]], cell: f64) -> PointGrid {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        let mut count = 0usize;
        for l in loops {
            for &p in l.iter() {
                lo = lo.min(p);
                hi = hi.max(p);
            }
            count += l.len();
        }
        if !lo.is_finite() {
            lo = DVec2::ZERO;
            hi = DVec2::ONE;
        }
        let ext = (hi - lo).max(DVec2::splat(1e-300));
        let max_cells = (4 * count).max(16) as f64;
        let mut cell = cell.max(1e-300);
        if (ext.x / cell + 1.0) * (ext.y / cell + 1.0) > max_cells {
            cell = (ext.x * ext.y / max_cells)
                .sqrt()
                .max(ext.x.max(ext.y) / max_cells);
        }
        let nx = (ext.x / cell) as usize + 1;
        let ny = (ext.y / cell) as usize + 1;
        PointGrid {
            lo,
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
        }
    }

    fn coord(&self, v: f64, lo: f64, n: usize) -> usize {
        super::placement::cell_index((v - lo) / self.cell, n)
    }

    fn insert(&mut self, p: DVec2) {
        let x = self.coord(p.x, self.lo.x, self.nx);
        let y = self.coord(p.y, self.lo.y, self.ny);
        self.cells[y * self.nx + x].push(p);
    }

    fn any_within(&self, p: DVec2, r: f64) -> bool {
        let x0 = self.coord(p.x - r, self.lo.x, self.nx);
        let x1 = self.coord(p.x + r, self.lo.x, self.nx);
        let y0 = self.coord(p.y - r, self.lo.y, self.ny);
        let y1 = self.coord(p.y + r, self.lo.y, self.ny);
        for y in y0..=y1 {
            for x in x0..=x1 {
                if self.cells[y * self.nx + x]
                    .iter()
                    .any(|q| q.distance_squared(p) < r * r)
                {
                    return true;
                }
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loop_segments(loops: &[&[DVec2]]) -> Vec<(DVec2, DVec2)> {
        let mut s = Vec::new();
        for l in loops {
            for i in 0..l.len() {
                s.push((l[i], l[(i + 1) % l.len()]));
            }
        }
        s
    }

    #[test]
    fn square_row_is_the_inner_ring() {
        // 10 x 10 square, nodes every 1: the row at depth 1 is the ring of points at
        // distance 1 from the sides, corners included (90 degrees >= 60).
        let mut sq = Vec::new();
        for i in 0..10 {
            sq.push(DVec2::new(i as f64, 0.0));
        }
        for i in 0..10 {
            sq.push(DVec2::new(10.0, i as f64));
        }
        for i in 0..10 {
            sq.push(DVec2::new(10.0 - i as f64, 10.0));
        }
        for i in 0..10 {
            sq.push(DVec2::new(0.0, 10.0 - i as f64));
        }
        let loops: [&[DVec2]; 1] = [&sq];
        let idx = SegmentIndex::new(loop_segments(&loops), 1.0);
        let rows = offset_rows(&loops, &idx, 1.0, 0.7, 1.4, (1.2, 2.5));
        // Each side's end nodes next to a corner would land where the corner's own point
        // goes: the first kept wins. The ring at distance 1 has 32 lattice positions.
        assert_eq!(rows.points.len(), 32, "{:?}", rows.points);
        for p in &rows.points {
            let d = p.x.min(p.y).min(10.0 - p.x).min(10.0 - p.y);
            assert!((d - 1.0).abs() < 1e-9, "{p}");
        }
    }

    #[test]
    fn a_convex_arc_keeps_a_row_point_per_loop_node() {
        // A disc of radius 3 with 24 segments of 0.78: the row at depth 1 is a circle of
        // radius 2 whose points lie 0.52 apart, closer than the loop's own spacing rule
        // (0.75 x 0.78 = 0.59) would allow: every other one was dropped.
        let disc: Vec<DVec2> = (0..24)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 24.0;
                3.0 * DVec2::new(a.cos(), a.sin())
            })
            .collect();
        let loops: [&[DVec2]; 1] = [&disc];
        let idx = SegmentIndex::new(loop_segments(&loops), 1.0);
        let rows = offset_rows(&loops, &idx, 1.0, 0.7, 1.3, (1.2, 2.5));
        assert_eq!(rows.points.len(), 24, "{:?}", rows.points);
        for p in &rows.points {
            assert!(
                (p.length() - 2.0 / (std::f64::consts::PI / 24.0).cos()).abs() < 0.1,
                "{p}"
            );
        }
    }

    #[test]
    fn hole_rows_point_away_from_the_hole() {
        let outer = vec![
            DVec2::new(-20.0, -20.0),
            DVec2::new(20.0, -20.0),
            DVec2::new(20.0, 20.0),
            DVec2::new(-20.0, 20.0),
        ];
        for sign in [1.0, -1.0] {
            let hole: Vec<DVec2> = (0..12)
                .map(|i| {
                    let a = sign * std::f64::consts::TAU * i as f64 / 12.0;
                    4.0 * DVec2::new(a.cos(), a.sin())
                })
                .collect();
            let loops: [&[DVec2]; 2] = [&outer, &hole];
            let idx = SegmentIndex::new(loop_segments(&loops), 1.0);
            let rows = offset_rows(&loops, &idx, 2.0, 1.4, 4.0, (2.4, 5.0));
            let around: Vec<&DVec2> = rows.points.iter().filter(|p| p.length() < 10.0).collect();
            assert_eq!(around.len(), 12);
            assert!(around.iter().all(|p| p.length() > 5.9));
        }
    }
}
