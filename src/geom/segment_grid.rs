//! Finding intersecting segments among many loops in near-linear time. Whether any pair
//! meets is decided by the sweep of `segment_sweep` (O(n log n) on any shape); only when one
//! does, a uniform grid over segment bounding boxes finds the first meeting pair in input
//! order, so the message names the same segments however the loops are laid out. The grid
//! is bounded: on shapes where it would turn quadratic (long crowded segments) the sweep's
//! own pair is reported instead.

use super::predicates::{adjacent_segments_overlap, segments_intersect};
use super::segment_sweep::any_intersection;
use glam::DVec2;

/// A segment of a closed loop: point `index` to point `index + 1` (cyclically) of loop `loop_index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct SegmentRef {
    pub loop_index: usize,
    pub index: usize,
}

/// An intersecting pair among the segments of `loops`, ignoring the shared endpoint of
/// consecutive segments of one loop: the first in the order of `(loop, segment)` when the
/// grid can find it within its work bound (every face of the suite), otherwise the pair the
/// sweep found. Either way the answer depends on the input alone. Loops must have at least
/// 3 points, all finite.
pub fn first_intersection(loops: &[&[DVec2]]) -> Option<(SegmentRef, SegmentRef)> {
    let found = any_intersection(loops)?;
    Some(first_by_grid(loops).unwrap_or(found))
}

/// Work the grid may do, per segment, before it gives up: bounding-box cells entered and
/// pairs tested. Generous for any discretized curve (a few cells and pairs per segment).
const GRID_WORK_PER_SEGMENT: usize = 64;

/// The first intersecting pair by the grid, or None when the grid would exceed its work
/// bound (then nothing is known from it).
fn first_by_grid(loops: &[&[DVec2]]) -> Option<(SegmentRef, SegmentRef)> {
    let mut segs: Vec<(SegmentRef, DVec2, DVec2)> = Vec::new();
    for (li, pts) in loops.iter().enumerate() {
        let n = pts.len();
        for i in 0..n {
            segs.push((
                SegmentRef {
                    loop_index: li,
                    index: i,
                },
                pts[i],
                pts[(i + 1) % n],
            ));
        }
    }
    let n = segs.len();
    if n == 0 {
        return None;
    }
    let budget = GRID_WORK_PER_SEGMENT * n + 4096;
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    let mut total_len = 0.0;
    for (_, a, b) in &segs {
        lo = lo.min(a.min(*b));
        hi = hi.max(a.max(*b));
        total_len += a.distance(*b);
    }
    let ext = (hi - lo).max(DVec2::splat(f64::MIN_POSITIVE));
    let max_cells = (4 * n).max(16) as f64;
    let mut cell = (2.0 * total_len / n as f64)
        .max((ext.x * ext.y / max_cells).sqrt())
        .max(ext.x.max(ext.y) / max_cells);
    if !(cell.is_finite() && cell > 0.0) {
        cell = ext.x.max(ext.y).max(1.0);
    }
    let nx = ((ext.x / cell).floor() as usize + 1).max(1);
    let ny = ((ext.y / cell).floor() as usize + 1).max(1);
    let cell_of = |p: DVec2| -> (usize, usize) {
        let cx = (((p.x - lo.x) / cell) as usize).min(nx - 1);
        let cy = (((p.y - lo.y) / cell) as usize).min(ny - 1);
        (cx, cy)
    };

    // Counting sort of (cell, segment) into compressed rows.
    let mut counts = vec![0u32; nx * ny + 1];
    let ranges: Vec<((usize, usize), (usize, usize))> = segs
        .iter()
        .map(|(_, a, b)| (cell_of(a.min(*b)), cell_of(a.max(*b))))
        .collect();
    let entries: usize = ranges
        .iter()
        .map(|&((x0, y0), (x1, y1))| (x1 - x0 + 1).saturating_mul(y1 - y0 + 1))
        .fold(0, usize::saturating_add);
    if entries > budget {
        return None;
    }
    for &((x0, y0), (x1, y1)) in &ranges {
        for y in y0..=y1 {
            for x in x0..=x1 {
                counts[y * nx + x + 1] += 1;
            }
        }
    }
    for i in 1..counts.len() {
        counts[i] += counts[i - 1];
    }
    let mut fill = counts.clone();
    let mut items = vec![0u32; counts[nx * ny] as usize];
    for (s, &((x0, y0), (x1, y1))) in ranges.iter().enumerate() {
        for y in y0..=y1 {
            for x in x0..=x1 {
                let c = y * nx + x;
                items[fill[c] as usize] = s as u32;
                fill[c] += 1;
            }
        }
    }

    let adjacent = |i: usize, j: usize| -> Option<bool> {
        // Some(true): j follows i in the same loop; Some(false): i follows j.
        let (ri, rj) = (segs[i].0, segs[j].0);
        if ri.loop_index != rj.loop_index {
            return None;
        }
        let m = loops[ri.loop_index].len();
        if (ri.index + 1) % m == rj.index {
            Some(true)
        } else if (rj.index + 1) % m == ri.index {
            Some(false)
        } else {
            None
        }
    };
    let pairs: usize = (0..nx * ny)
        .map(|c| {
            let m = (counts[c + 1] - counts[c]) as usize;
            m * m.saturating_sub(1) / 2
        })
        .fold(0, usize::saturating_add);
    if pairs > budget {
        return None;
    }
    let mut best: Option<(usize, usize)> = None;
    for c in 0..nx * ny {
        let row = &items[counts[c] as usize..counts[c + 1] as usize];
        for (k, &i) in row.iter().enumerate() {
            for &j in &row[k + 1..] {
                let (i, j) = (i.min(j) as usize, i.max(j) as usize);
                if let Some((bi, bj)) = best {
                    if (i, j) >= (bi, bj) {
                        continue;
                    }
                }
                let (_, a, b) = segs[i];
                let (_, c2, d) = segs[j];
                let hit = match adjacent(i, j) {
                    Some(true) => adjacent_segments_overlap(a, b, d),
                    Some(false) => adjacent_segments_overlap(c2, d, b),
                    None => segments_intersect(a, b, c2, d),
                };
                if hit {
                    best = Some((i, j));
                }
            }
        }
    }
    best.map(|(i, j)| (segs[i].0, segs[j].0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[(f64, f64)]) -> Vec<DVec2> {
        v.iter().map(|&(x, y)| DVec2::new(x, y)).collect()
    }

    fn brute(loops: &[&[DVec2]]) -> Option<(SegmentRef, SegmentRef)> {
        let mut all = Vec::new();
        for (li, l) in loops.iter().enumerate() {
            for i in 0..l.len() {
                all.push((li, i));
            }
        }
        for x in 0..all.len() {
            for y in x + 1..all.len() {
                let (li, i) = all[x];
                let (lj, j) = all[y];
                let (a, b) = (loops[li][i], loops[li][(i + 1) % loops[li].len()]);
                let (c, d) = (loops[lj][j], loops[lj][(j + 1) % loops[lj].len()]);
                let m = loops[li].len();
                let hit = if li == lj && (i + 1) % m == j {
                    adjacent_segments_overlap(a, b, d)
                } else if li == lj && (j + 1) % m == i {
                    adjacent_segments_overlap(c, d, b)
                } else {
                    segments_intersect(a, b, c, d)
                };
                if hit {
                    return Some((
                        SegmentRef {
                            loop_index: li,
                            index: i,
                        },
                        SegmentRef {
                            loop_index: lj,
                            index: j,
                        },
                    ));
                }
            }
        }
        None
    }

    #[test]
    fn simple_square_has_no_intersection() {
        let s = pts(&[(0., 0.), (1., 0.), (1., 1.), (0., 1.)]);
        assert_eq!(first_intersection(&[&s]), None);
    }

    #[test]
    fn bow_tie_is_found() {
        let s = pts(&[(0., 0.), (1., 1.), (1., 0.), (0., 1.)]);
        let (a, b) = first_intersection(&[&s]).unwrap();
        assert_eq!((a.index, b.index), (0, 2));
    }

    #[test]
    fn hole_touching_outer_loop_is_found() {
        let outer = pts(&[(0., 0.), (10., 0.), (10., 10.), (0., 10.)]);
        let hole = pts(&[(5., 0.), (6., 1.), (4., 1.)]);
        let (a, b) = first_intersection(&[&outer, &hole]).unwrap();
        assert_eq!(a.loop_index, 0);
        assert_eq!(b.loop_index, 1);
    }

    #[test]
    fn matches_brute_force_on_random_loops() {
        let mut rnd = crate::test_random::uniform(0x9e3779b97f4a7c15);
        for _ in 0..300 {
            let n = 3 + (rnd() * 9.0) as usize;
            let a: Vec<DVec2> = (0..n)
                .map(|_| DVec2::new(rnd() * 10., rnd() * 10.))
                .collect();
            let m = 3 + (rnd() * 5.0) as usize;
            let b: Vec<DVec2> = (0..m)
                .map(|_| DVec2::new((rnd() * 10.).round(), (rnd() * 10.).round()))
                .collect();
            assert_eq!(first_intersection(&[&a, &b]), brute(&[&a, &b]));
        }
    }
}
