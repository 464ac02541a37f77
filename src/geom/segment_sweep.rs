//! Whether any two segments of a set of closed loops meet, by a Shamos-Hoey sweep: O(n log n)
//! whatever the shape. The uniform grid of `segment_grid` costs the sum over its cells of
//! the squared number of segments in each, which is quadratic when segments are long and
//! crowded (a star of many thin spikes) or when a finely discretized hole sits in a large
//! face (cells sized for the face hold thousands of the hole's segments); the sweep only
//! ever compares segments that are neighbours along the sweep line.
//!
//! The sweep runs over the loop points in lexicographic (u, then v) order, which is a sweep
//! line turned by an infinitesimal angle: vertical segments need no special case. All tests
//! are exact (`orient`), so a touch is never missed or invented. The shared endpoint of two
//! consecutive segments of one loop is not a meeting unless they fold back over each other.

use super::predicates::{adjacent_segments_overlap, orient, segments_intersect};
use super::segment_grid::SegmentRef;
use glam::DVec2;
use std::cmp::Ordering;

/// The segments of `loops`, numbered globally: segment `g` of loop `l` runs from point
/// `g - start[l]` to the next point of that loop.
struct Segments<'a> {
    loops: &'a [&'a [DVec2]],
    /// `start[l]` is the global number of loop l's first segment; one more entry at the end.
    start: Vec<usize>,
}

impl Segments<'_> {
    fn at(&self, g: usize) -> SegmentRef {
        // Most faces are one outer loop with a few holes: skip the search when g is in the
        // outer loop.
        let loop_index = if g < self.start[1] {
            0
        } else {
            self.start.partition_point(|&s| s <= g) - 1
        };
        SegmentRef {
            loop_index,
            index: g - self.start[loop_index],
        }
    }

    fn point(&self, g: usize) -> DVec2 {
        let r = self.at(g);
        self.loops[r.loop_index][r.index]
    }

    /// The two ends of segment `g`, in loop order.
    fn ends(&self, g: usize) -> (DVec2, DVec2) {
        let r = self.at(g);
        let pts = self.loops[r.loop_index];
        let next = if r.index + 1 == pts.len() {
            0
        } else {
            r.index + 1
        };
        (pts[r.index], pts[next])
    }

    /// The two ends of segment `g`, lexicographically smaller first.
    fn lo_hi(&self, g: usize) -> (DVec2, DVec2) {
        let (a, b) = self.ends(g);
        if lex(a, b) == Ordering::Greater {
            (b, a)
        } else {
            (a, b)
        }
    }

    /// Whether segments `i` and `j` (distinct) meet, the shared endpoint of consecutive
    /// segments of one loop excepted unless they overlap.
    fn meet(&self, i: usize, j: usize) -> bool {
        let (ri, rj) = (self.at(i), self.at(j));
        let (a, b) = self.ends(i);
        let (c, d) = self.ends(j);
        if ri.loop_index == rj.loop_index {
            let m = self.loops[ri.loop_index].len();
            if (ri.index + 1) % m == rj.index {
                return adjacent_segments_overlap(a, b, d);
            }
            if (rj.index + 1) % m == ri.index {
                return adjacent_segments_overlap(c, d, b);
            }
        }
        segments_intersect(a, b, c, d)
    }
}

/// The segments crossing the sweep line, bottom to top, in chunks of at most `CHUNK`: a
/// plain vector would move its whole tail on every insertion, quadratic when the line
/// crosses many segments at once (the star of thin spikes crosses a third of them).
#[derive(Default)]
struct Status {
    /// Never an empty chunk.
    chunks: Vec<Vec<u32>>,
}

const CHUNK: usize = 512;

/// A place in the status: chunk and offset, the offset within the chunk unless the place
/// is the end (`chunks.len()`, 0).
type At = (usize, usize);

impl Status {
    /// The first place whose segment is not `below` (which holds for a prefix).
    fn find(&self, below: impl Fn(u32) -> bool) -> At {
        let c = self
            .chunks
            .partition_point(|ch| below(*ch.last().expect("no empty chunk")));
        if c == self.chunks.len() {
            return (c, 0);
        }
        (c, self.chunks[c].partition_point(|&g| below(g)))
    }

    /// Appends to `out` the segments from `at` on while `keep` holds.
    fn extend_while(&self, at: At, out: &mut Vec<usize>, keep: impl Fn(u32) -> bool) {
        let (c, o) = at;
        for (k, ch) in self.chunks.iter().enumerate().skip(c) {
            let from = if k == c { o } else { 0 };
            for &g in &ch[from..] {
                if !keep(g) {
                    return;
                }
                out.push(g as usize);
            }
        }
    }

    fn get(&self, (c, o): At) -> Option<u32> {
        self.chunks.get(c).map(|ch| ch[o])
    }

    fn before(&self, (c, o): At) -> Option<u32> {
        if o > 0 {
            Some(self.chunks[c][o - 1])
        } else if c > 0 {
            self.chunks[c - 1].last().copied()
        } else {
            None
        }
    }

    /// Removes `count` segments from `at` on; returns the place of the one after them.
    fn remove(&mut self, (mut c, mut o): At, count: usize) -> At {
        for _ in 0..count {
            self.chunks[c].remove(o);
            if self.chunks[c].is_empty() {
                self.chunks.remove(c);
            }
            if c < self.chunks.len() && o == self.chunks[c].len() {
                (c, o) = (c + 1, 0);
            }
        }
        (c, o)
    }

    /// Inserts `items` (in order) before place `at`.
    fn insert(&mut self, (mut c, mut o): At, items: &[usize]) {
        if items.is_empty() {
            return;
        }
        if c == self.chunks.len() {
            match self.chunks.last() {
                Some(last) => (c, o) = (c - 1, last.len()),
                None => self.chunks.push(Vec::new()),
            }
        }
        let ch = &mut self.chunks[c];
        ch.splice(o..o, items.iter().map(|&g| g as u32));
        if ch.len() > CHUNK {
            let tail = ch.split_off(ch.len() / 2);
            self.chunks.insert(c + 1, tail);
        }
    }
}

/// Lexicographic order of points, -0 taken as 0 (they are the same point).
fn lex(a: DVec2, b: DVec2) -> Ordering {
    let z = |v: f64| v + 0.0;
    z(a.x)
        .total_cmp(&z(b.x))
        .then_with(|| z(a.y).total_cmp(&z(b.y)))
}

/// Some meeting pair of segments (lower global number first), or None when the loops are
/// simple and pairwise disjoint. Which pair is found when several meet depends only on the
/// input, never on anything else. Loops must have at least 2 finite points.
pub fn any_intersection(loops: &[&[DVec2]]) -> Option<(SegmentRef, SegmentRef)> {
    let mut start = Vec::with_capacity(loops.len() + 1);
    let mut total = 0usize;
    for l in loops {
        start.push(total);
        total += l.len();
    }
    start.push(total);
    let segs = Segments { loops, start };
    let pair = |i: usize, j: usize| Some((segs.at(i.min(j)), segs.at(i.max(j))));

    // The points in sweep order; the stable sort keeps equal points in input order (so the
    // answer is reproducible) and runs in near-linear time on the long monotone runs of a
    // discretized curve.
    let mut order: Vec<u32> = (0..total as u32).collect();
    order.sort_by(|&a, &b| lex(segs.point(a as usize), segs.point(b as usize)));

    // Segments crossing the sweep line, bottom to top.
    let mut status = Status::default();
    let mut group: Vec<usize> = Vec::new();
    let mut starting: Vec<usize> = Vec::new();
    let mut at_p: Vec<usize> = Vec::new();
    let mut k = 0;
    while k < order.len() {
        let p = segs.point(order[k] as usize);
        // Every segment with an end at p: the two of each loop point equal to p.
        group.clear();
        while k < order.len() && lex(segs.point(order[k] as usize), p) == Ordering::Equal {
            let g = order[k] as usize;
            let r = segs.at(g);
            let before = segs.start[r.loop_index]
                + (r.index + loops[r.loop_index].len() - 1) % loops[r.loop_index].len();
            group.push(before);
            group.push(g);
            k += 1;
        }
        group.sort_unstable();
        group.dedup();

        // The status segments through p: those ending here and any p lies inside of.
        let below = |g: u32| {
            let (lo, hi) = segs.lo_hi(g as usize);
            orient(lo, hi, p) > 0
        };
        let at = status.find(below);
        at_p.clear();
        status.extend_while(at, &mut at_p, |g| {
            let (lo, hi) = segs.lo_hi(g as usize);
            orient(lo, hi, p) == 0
        });
        let through = at_p.len();
        starting.clear();
        starting.extend(
            group
                .iter()
                .copied()
                .filter(|&g| lex(segs.lo_hi(g).0, p) == Ordering::Equal),
        );
        // Everything at p must be pairwise apart but for consecutive segments of a loop;
        // when it is, the segments through p are exactly those ending at p.
        at_p.extend(&starting);
        at_p.sort_unstable();
        at_p.dedup();
        for (x, &i) in at_p.iter().enumerate() {
            for &j in &at_p[x + 1..] {
                if segs.meet(i, j) {
                    return pair(i, j);
                }
            }
        }
        let at = status.remove(at, through);
        // Segments leaving p upwards in the order they will lie on the sweep line: by the
        // turn between their far ends (no two are collinear: they would have met above).
        starting.sort_by(|&a, &b| {
            let (_, ha) = segs.lo_hi(a);
            let (_, hb) = segs.lo_hi(b);
            match orient(p, ha, hb) {
                1 => Ordering::Less,
                -1 => Ordering::Greater,
                _ => a.cmp(&b),
            }
        });
        // New neighbours on the sweep line.
        let under = status.before(at).map(|g| g as usize);
        let over = status.get(at).map(|g| g as usize);
        status.insert(at, &starting);
        let (bottom, top) = match (starting.first(), starting.last()) {
            (Some(&b), Some(&t)) => (Some(b), Some(t)),
            _ => (over, under),
        };
        for (i, j) in [(under, bottom), (top, over)] {
            if let (Some(i), Some(j)) = (i, j) {
                if segs.meet(i, j) {
                    return pair(i, j);
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute_meets(loops: &[&[DVec2]]) -> bool {
        let mut start = vec![0];
        for l in loops {
            start.push(start.last().unwrap() + l.len());
        }
        let segs = Segments { loops, start };
        let n = *segs.start.last().unwrap();
        (0..n).any(|i| (i + 1..n).any(|j| segs.meet(i, j)))
    }

    #[test]
    fn agrees_with_all_pairs_on_degenerate_random_loops() {
        // Points on a 5 x 5 integer lattice: collinear runs, vertical segments, shared
        // points and touching loops are the rule, not the exception.
        let mut rnd = crate::test_random::uniform(0x2545f4914f6cdd1d);
        let mut meets = 0;
        for _ in 0..4000 {
            let mut lp = |n: usize| -> Vec<DVec2> {
                (0..n)
                    .map(|_| DVec2::new((rnd() * 5.0).floor(), (rnd() * 5.0).floor()))
                    .collect()
            };
            let na = 3 + (lp(1)[0].x as usize) % 4;
            let a = lp(na);
            let b = lp(3);
            for loops in [vec![a.as_slice()], vec![a.as_slice(), b.as_slice()]] {
                let expect = brute_meets(&loops);
                meets += expect as usize;
                assert_eq!(any_intersection(&loops).is_some(), expect, "{loops:?}");
            }
        }
        assert!(meets > 1000 && meets < 7000, "{meets}");
    }

    #[test]
    fn simple_polygons_and_nested_loops_are_apart() {
        let mut rnd = crate::test_random::uniform(0x9e3779b97f4a7c15);
        for _ in 0..200 {
            // A star-shaped loop around the origin with a square hole well inside it, then
            // the same hole moved across the loop.
            let n = 8 + (rnd() * 40.0) as usize;
            let outer: Vec<DVec2> = (0..n)
                .map(|i| {
                    let t = std::f64::consts::TAU * (i as f64 + 0.5 * rnd()) / n as f64;
                    (2.0 + 8.0 * rnd()) * DVec2::from_angle(t)
                })
                .collect();
            let s = 0.5;
            let hole = vec![
                DVec2::new(-s, -s),
                DVec2::new(-s, s),
                DVec2::new(s, s),
                DVec2::new(s, -s),
            ];
            assert_eq!(
                any_intersection(&[&outer, &hole]).is_some(),
                brute_meets(&[&outer, &hole])
            );
            let moved: Vec<DVec2> = hole.iter().map(|p| *p + DVec2::new(20.0, 0.0)).collect();
            // Centred on a point of the loop, which leaves it (radius >= 2): they cross.
            let across: Vec<DVec2> = hole.iter().map(|p| *p + outer[n / 2]).collect();
            assert_eq!(any_intersection(&[&outer]), None);
            assert_eq!(any_intersection(&[&outer, &moved]), None);
            assert!(any_intersection(&[&outer, &across]).is_some());
        }
    }

    #[test]
    fn crowded_long_spikes_are_swept() {
        // The shape that made the grid quadratic: a star of 20 000 thin spikes.
        let n = 20_000;
        let star: Vec<DVec2> = (0..n)
            .map(|i| {
                let r = if i % 2 == 0 { 100.0 } else { 60.0 };
                r * DVec2::from_angle(std::f64::consts::TAU * i as f64 / n as f64)
            })
            .collect();
        assert_eq!(any_intersection(&[&star]), None);
        let mut bent = star.clone();
        bent[7] = bent[9];
        bent[7].y += 1e-3;
        assert!(any_intersection(&[&bent]).is_some());
    }
}
