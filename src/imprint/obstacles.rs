//! What a box must keep clear of: the outer loop, the other holes, the boxes and washer
//! rings already placed. A uniform grid over their segments keeps each query local, so
//! imprinting a thousand holes does not test a thousand squared pairs.

use crate::geom::distance::{point_segment, segment_segment};
use crate::geom::polygon::{contains, Containment};
use glam::DVec2;

/// Whose boundary a segment is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Owner {
    Outer,
    /// An input hole loop (index in the face's holes).
    Hole(usize),
    /// The imprinted box of a hole.
    Box(usize),
    /// The washer ring of a ring-only hole (its outer ring polygon).
    Ring(usize),
}

/// The nearest obstacle found within a query's reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub distance: f64,
    /// A point of the obstacle nearest the query.
    pub at: DVec2,
    pub owner: Owner,
}

pub struct Obstacles {
    lo: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<u32>>,
    segments: Vec<(DVec2, DVec2, Owner)>,
    /// First point of each registered loop, to find loops lying wholly inside a query,
    /// bucketed in the same cells.
    loop_points: Vec<(DVec2, Owner)>,
    point_cells: Vec<Vec<u32>>,
    /// Query stamps: a segment in several cells is measured once per query.
    seen: std::cell::RefCell<(Vec<u32>, u32)>,
}

impl Obstacles {
    /// A grid over [lo, hi] with cells of about `cell` (enlarged so the grid stays within a
    /// few million cells however small the boxes are).
    pub fn new(lo: DVec2, hi: DVec2, cell: f64) -> Obstacles {
        let ext = (hi - lo).max(DVec2::splat(f64::MIN_POSITIVE));
        let max_cells = 4_000_000.0;
        let cell = cell
            .max((ext.x * ext.y / max_cells).sqrt())
            .max(ext.x.max(ext.y) / max_cells)
            .max(f64::MIN_POSITIVE);
        let nx = ((ext.x / cell) as usize + 1).max(1);
        let ny = ((ext.y / cell) as usize + 1).max(1);
        Obstacles {
            lo,
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
            point_cells: vec![Vec::new(); nx * ny],
            segments: Vec::new(),
            loop_points: Vec::new(),
            seen: std::cell::RefCell::new((Vec::new(), 0)),
        }
    }

    fn cell_range(&self, lo: DVec2, hi: DVec2) -> (usize, usize, usize, usize) {
        let f = |v: f64, n: usize| -> usize {
            if v <= 0.0 {
                0
            } else {
                ((v / self.cell) as usize).min(n - 1)
            }
        };
        (
            f(lo.x - self.lo.x, self.nx),
            f(lo.y - self.lo.y, self.ny),
            f(hi.x - self.lo.x, self.nx),
            f(hi.y - self.lo.y, self.ny),
        )
    }

    /// Registers a closed loop (first point not repeated) as an obstacle.
    pub fn add_loop(&mut self, points: &[DVec2], owner: Owner) {
        let n = points.len();
        for i in 0..n {
            let (a, b) = (points[i], points[(i + 1) % n]);
            let id = self.segments.len() as u32;
            self.segments.push((a, b, owner));
            let (x0, y0, x1, y1) = self.cell_range(a.min(b), a.max(b));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    self.cells[y * self.nx + x].push(id);
                }
            }
        }
        if n > 0 {
            let (x, y, _, _) = self.cell_range(points[0], points[0]);
            self.point_cells[y * self.nx + x].push(self.loop_points.len() as u32);
            self.loop_points.push((points[0], owner));
        }
    }

    /// The nearest obstacle closer than `reach` to the closed convex polygon `poly`, ignoring
    /// owners for which `ignore` is true. A loop lying wholly inside the polygon counts as
    /// distance 0 (the polygon would swallow it).
    pub fn nearest_to_polygon(
        &self,
        poly: &[DVec2],
        reach: f64,
        ignore: impl Fn(Owner) -> bool,
    ) -> Option<Hit> {
        let (mut lo, mut hi) = crate::geom::polygon::bounds(poly);
        lo -= DVec2::splat(reach);
        hi += DVec2::splat(reach);
        let mut best: Option<Hit> = None;
        let n = poly.len();
        self.visit(lo, hi, |&(c, d, owner)| {
            if ignore(owner) {
                return;
            }
            for i in 0..n {
                let (dist, at) = segment_segment(poly[i], poly[(i + 1) % n], c, d);
                if dist < reach && best.is_none_or(|b| (dist, owner) < (b.distance, b.owner)) {
                    best = Some(Hit {
                        distance: dist,
                        at,
                        owner,
                    });
                }
            }
        });
        let (x0, y0, x1, y1) = self.cell_range(lo, hi);
        for y in y0..=y1 {
            for x in x0..=x1 {
                for &k in &self.point_cells[y * self.nx + x] {
                    let (p, owner) = self.loop_points[k as usize];
                    if !ignore(owner)
                        && contains(poly, p) == Containment::Inside
                        && best.is_none_or(|b| (0.0, owner) < (b.distance, b.owner))
                    {
                        best = Some(Hit {
                            distance: 0.0,
                            at: p,
                            owner,
                        });
                    }
                }
            }
        }
        best
    }

    /// The nearest obstacle closer than `reach` to the disc of `radius` about `center`
    /// (distance measured from the disc's edge; 0 when an obstacle enters the disc).
    pub fn nearest_to_disc(
        &self,
        center: DVec2,
        radius: f64,
        reach: f64,
        ignore: impl Fn(Owner) -> bool,
    ) -> Option<Hit> {
        let r = DVec2::splat(radius + reach);
        let mut best: Option<Hit> = None;
        self.visit(center - r, center + r, |&(c, d, owner)| {
            if ignore(owner) {
                return;
            }
            let (dc, at) = point_segment(center, c, d);
            let dist = (dc - radius).max(0.0);
            if dist < reach && best.is_none_or(|b| (dist, owner) < (b.distance, b.owner)) {
                best = Some(Hit {
                    distance: dist,
                    at,
                    owner,
                });
            }
        });
        best
    }

    fn visit(&self, lo: DVec2, hi: DVec2, mut f: impl FnMut(&(DVec2, DVec2, Owner))) {
        let (x0, y0, x1, y1) = self.cell_range(lo, hi);
        let mut seen = self.seen.borrow_mut();
        let (stamps, epoch) = &mut *seen;
        stamps.resize(self.segments.len(), 0);
        *epoch = epoch.wrapping_add(1);
        if *epoch == 0 {
            stamps.iter_mut().for_each(|s| *s = 0);
            *epoch = 1;
        }
        for y in y0..=y1 {
            for x in x0..=x1 {
                for &s in &self.cells[y * self.nx + x] {
                    if stamps[s as usize] != *epoch {
                        stamps[s as usize] = *epoch;
                        f(&self.segments[s as usize]);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(c: DVec2, h: f64) -> Vec<DVec2> {
        vec![
            c + DVec2::new(-h, -h),
            c + DVec2::new(h, -h),
            c + DVec2::new(h, h),
            c + DVec2::new(-h, h),
        ]
    }

    #[test]
    fn finds_nearest_loop_and_ignores_own() {
        let mut o = Obstacles::new(DVec2::ZERO, DVec2::splat(100.0), 10.0);
        o.add_loop(&square(DVec2::splat(50.0), 50.0), Owner::Outer);
        o.add_loop(&square(DVec2::new(30.0, 50.0), 2.0), Owner::Hole(0));
        o.add_loop(&square(DVec2::new(45.0, 50.0), 2.0), Owner::Hole(1));
        let b = square(DVec2::new(30.0, 50.0), 5.0);
        let hit = o
            .nearest_to_polygon(&b, 100.0, |w| w == Owner::Hole(0))
            .unwrap();
        assert_eq!(hit.owner, Owner::Hole(1));
        assert!((hit.distance - 8.0).abs() < 1e-12);
        // Reach limits the search.
        assert!(o
            .nearest_to_polygon(&b, 5.0, |w| w == Owner::Hole(0))
            .is_none());
        // A box swallowing hole 1 is at distance 0 from it.
        let big = square(DVec2::new(40.0, 50.0), 9.0);
        let hit = o
            .nearest_to_polygon(&big, 1.0, |w| w == Owner::Hole(0))
            .unwrap();
        assert_eq!((hit.owner, hit.distance), (Owner::Hole(1), 0.0));
    }

    #[test]
    fn disc_clearance() {
        let mut o = Obstacles::new(DVec2::ZERO, DVec2::splat(100.0), 10.0);
        o.add_loop(&square(DVec2::splat(50.0), 50.0), Owner::Outer);
        let hit = o
            .nearest_to_disc(DVec2::new(10.0, 50.0), 4.0, 20.0, |_| false)
            .unwrap();
        assert_eq!(hit.owner, Owner::Outer);
        assert!((hit.distance - 6.0).abs() < 1e-12);
    }
}
