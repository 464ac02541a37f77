//! Interior point placement: a square lattice of spacing Eg aligned with the face axis,
//! clipped to the domain and kept a gap away from every loop segment. The constrained
//! Delaunay triangulation of loops plus lattice gives pairs of right triangles in the
//! interior, which recombination turns back into the lattice's squares; smoothing then
//! spreads the uneven strip between the loops and the first lattice rows.
//!
//! Inside/outside is decided per lattice row by a scanline over the loop segments (even-odd,
//! loops are simple and holes do not nest), so placement costs O(segments x rows they span
//! + points), not a point-in-polygon test per point.

use glam::DVec2;

/// Segments binned on a uniform grid for "is any segment closer than r" queries.
pub struct SegmentIndex {
    lo: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Per cell, the range into `items`.
    start: Vec<u32>,
    items: Vec<u32>,
    segs: Vec<(DVec2, DVec2)>,
}

impl SegmentIndex {
    /// Indexes `segs` on cells of about `cell` (> 0).
    pub fn new(segs: Vec<(DVec2, DVec2)>, cell: f64) -> SegmentIndex {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for (a, b) in &segs {
            lo = lo.min(a.min(*b));
            hi = hi.max(a.max(*b));
        }
        if segs.is_empty() {
            lo = DVec2::ZERO;
            hi = DVec2::ONE;
        }
        // Never more cells than a few per segment: a huge face with a fine gap must not
        // allocate a grid far larger than its boundary.
        let ext = (hi - lo).max(DVec2::splat(1e-300));
        let max_cells = (4 * segs.len()).max(16) as f64;
        let mut cell = cell.max(1e-300);
        if (ext.x / cell + 1.0) * (ext.y / cell + 1.0) > max_cells {
            cell = (ext.x * ext.y / max_cells)
                .sqrt()
                .max(ext.x.max(ext.y) / max_cells);
        }
        let nx = ((ext.x / cell) as usize + 1).max(1);
        let ny = ((ext.y / cell) as usize + 1).max(1);
        let mut idx = SegmentIndex {
            lo,
            cell,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            items: Vec::new(),
            segs,
        };
        // Two passes (count, then fill) keep the bins in one flat array, in segment order.
        let mut counts = vec![0u32; nx * ny];
        for (a, b) in &idx.segs {
            let (x0, y0, x1, y1) = idx.cell_range(a.min(*b), a.max(*b));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    counts[y * nx + x] += 1;
                }
            }
        }
        for (c, &k) in counts.iter().enumerate() {
            idx.start[c + 1] = idx.start[c] + k;
        }
        idx.items = vec![0; idx.start[nx * ny] as usize];
        let mut fill = idx.start.clone();
        for (si, (a, b)) in idx.segs.iter().enumerate() {
            let (x0, y0, x1, y1) = idx.cell_range(a.min(*b), a.max(*b));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let c = y * nx + x;
                    idx.items[fill[c] as usize] = si as u32;
                    fill[c] += 1;
                }
            }
        }
        idx
    }

    fn cell_of(&self, v: f64, lo: f64, n: usize) -> usize {
        cell_index((v - lo) / self.cell, n)
    }

    fn cell_range(&self, lo: DVec2, hi: DVec2) -> (usize, usize, usize, usize) {
        (
            self.cell_of(lo.x, self.lo.x, self.nx),
            self.cell_of(lo.y, self.lo.y, self.ny),
            self.cell_of(hi.x, self.lo.x, self.nx),
            self.cell_of(hi.y, self.lo.y, self.ny),
        )
    }

    /// Whether some segment lies closer than `r` to `p`.
    pub fn any_within(&self, p: DVec2, r: f64) -> bool {
        self.any_within_where(p, r, |_| true)
    }

    /// Whether some segment for whose index (in the order given to [`Self::new`]) `counts`
    /// holds lies closer than `r` to `p`.
    pub fn any_within_where(&self, p: DVec2, r: f64, counts: impl Fn(usize) -> bool) -> bool {
        let (x0, y0, x1, y1) = self.cell_range(p - DVec2::splat(r), p + DVec2::splat(r));
        let r2 = r * r;
        for y in y0..=y1 {
            for x in x0..=x1 {
                let c = y * self.nx + x;
                for &si in &self.items[self.start[c] as usize..self.start[c + 1] as usize] {
                    if !counts(si as usize) {
                        continue;
                    }
                    let (a, b) = self.segs[si as usize];
                    if point_segment_distance_sq(p, a, b) < r2 {
                        return true;
                    }
                }
            }
        }
        false
    }
}

impl SegmentIndex {
    /// Distance from `p` along the unit direction `d` to the first segment the ray meets
    /// beyond `min_t` and within `max_t`, and that segment's length, or `None`. Used to
    /// measure how wide the domain is across a loop node and how finely the far side is
    /// divided (the ray starts on the loop, so its own segments are met at t = 0 and
    /// skipped by `min_t`).
    pub fn ray_hit(&self, p: DVec2, d: DVec2, min_t: f64, max_t: f64) -> Option<(f64, f64)> {
        let q = p + max_t * d;
        let (x0, y0, x1, y1) = self.cell_range(p.min(q), p.max(q));
        let mut best: Option<(f64, f64)> = None;
        for y in y0..=y1 {
            for x in x0..=x1 {
                let c = y * self.nx + x;
                for &si in &self.items[self.start[c] as usize..self.start[c + 1] as usize] {
                    let (a, b) = self.segs[si as usize];
                    let ab = b - a;
                    let den = d.perp_dot(ab);
                    if den == 0.0 {
                        continue;
                    }
                    let ap = a - p;
                    let t = ap.perp_dot(ab) / den;
                    let u = ap.perp_dot(d) / den;
                    if t > min_t
                        && t <= max_t
                        && (0.0..=1.0).contains(&u)
                        && best.is_none_or(|b: (f64, f64)| t < b.0)
                    {
                        best = Some((t, ab.length()));
                    }
                }
            }
        }
        best
    }
}

/// The cell `floor(t)` clamped to `0..n` (`n` >= 1; NaN gives 0), as
/// `if floor(t) <= 0 { 0 } else { (floor(t) as usize).min(n - 1) }` answers, without the
/// floor (a library call on the baseline target) or a saturating cast of a huge value:
/// floor(t) <= 0 exactly when t < 1, and for t in [1, n - 1) the truncation is the floor
/// and below n - 1, while from n - 1 on (an integer, exact below 2^53) the floor is at
/// least n - 1. Every query and every segment of the index asks this four times (and
/// the paved rows' point grid, [`super::paving`], as often).
pub(super) fn cell_index(t: f64, n: usize) -> usize {
    // Written so that NaN, which fails every comparison, lands on 0 as the floor did.
    if !(t >= 1.0) {
        return 0;
    }
    // Through i64, whose conversions are single instructions on the baseline target
    // where usize's take several (the values agree: n - 1 is below 2^63, being a count of
    // cells, and t below it truncates exactly).
    let top = (n - 1) as i64 as f64;
    if t >= top {
        n - 1
    } else {
        t as i64 as usize
    }
}

pub fn point_segment_distance_sq(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let l2 = ab.length_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + t * ab).distance_squared(p)
}

/// Lattice points strictly inside the domain bounded by `loops` (even-odd), at spacing `h`
/// along the axes at angle `theta`, anchored at the first point of the first loop (so a
/// face whose boundary nodes already sit on the lattice gets a perfect grid), and at least
/// `gap` from every segment. Rows are emitted bottom to top, points left to right in the
/// rotated frame: the order is a function of the input alone. Points are also kept
/// `keep_off.1` away from the segments `keep_off.0` (the paved rows).
pub fn lattice_points(
    loops: &[&[DVec2]],
    h: f64,
    theta: f64,
    gap: f64,
    keep_off: (&[(DVec2, DVec2)], f64),
) -> Vec<DVec2> {
    let e1 = DVec2::new(theta.cos(), theta.sin());
    let e2 = e1.perp();
    let Some(anchor) = loops.first().and_then(|l| l.first()).copied() else {
        return Vec::new();
    };
    // Rotated coordinates relative to the anchor, so far-from-origin faces keep precision.
    let to_frame = |p: DVec2| {
        let d = p - anchor;
        DVec2::new(d.dot(e1), d.dot(e2))
    };
    let from_frame = |q: DVec2| anchor + q.x * e1 + q.y * e2;
    let mut segs = Vec::new();
    let mut frame_segs = Vec::new();
    for l in loops {
        let n = l.len();
        for i in 0..n {
            segs.push((l[i], l[(i + 1) % n]));
            frame_segs.push((to_frame(l[i]), to_frame(l[(i + 1) % n])));
        }
    }
    let (mut ylo, mut yhi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (a, b) in &frame_segs {
        ylo = ylo.min(a.y.min(b.y));
        yhi = yhi.max(a.y.max(b.y));
    }
    let j0 = (ylo / h).ceil() as i64;
    let j1 = (yhi / h).floor() as i64;
    if j1 < j0 {
        return Vec::new();
    }
    let rows = (j1 - j0 + 1) as usize;
    // Bin each segment into the rows its half-open y range [min, max) crosses.
    let mut row_segs: Vec<Vec<u32>> = vec![Vec::new(); rows];
    for (si, (a, b)) in frame_segs.iter().enumerate() {
        let (y0, y1) = (a.y.min(b.y), a.y.max(b.y));
        if y0 == y1 {
            continue;
        }
        let ja = ((y0 / h).ceil() as i64).max(j0);
        let jb = ((y1 / h).ceil() as i64 - 1).min(j1);
        for j in ja..=jb {
            let y = j as f64 * h;
            if y >= y0 && y < y1 {
                row_segs[(j - j0) as usize].push(si as u32);
            }
        }
    }
    let index = SegmentIndex::new(segs, gap.max(h * 0.5));
    let rows = (!keep_off.0.is_empty())
        .then(|| SegmentIndex::new(keep_off.0.to_vec(), keep_off.1.max(h * 0.5)));
    let mut out = Vec::new();
    let mut xs: Vec<f64> = Vec::new();
    for (r, ids) in row_segs.iter().enumerate() {
        let y = (j0 + r as i64) as f64 * h;
        xs.clear();
        for &si in ids {
            let (a, b) = frame_segs[si as usize];
            xs.push(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
        }
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            let i0 = (pair[0] / h).floor() as i64 + 1;
            let i1 = (pair[1] / h).ceil() as i64 - 1;
            for i in i0..=i1 {
                let x = i as f64 * h;
                if x <= pair[0] || x >= pair[1] {
                    continue;
                }
                let p = from_frame(DVec2::new(x, y));
                if !index.any_within(p, gap)
                    && !rows.as_ref().is_some_and(|r| r.any_within(p, keep_off.1))
                {
                    out.push(p);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(s: f64, n: usize) -> Vec<DVec2> {
        // n segments per side, counter-clockwise from the origin.
        let mut v = Vec::new();
        let d = s / n as f64;
        for i in 0..n {
            v.push(DVec2::new(i as f64 * d, 0.0));
        }
        for i in 0..n {
            v.push(DVec2::new(s, i as f64 * d));
        }
        for i in 0..n {
            v.push(DVec2::new(s - i as f64 * d, s));
        }
        for i in 0..n {
            v.push(DVec2::new(0.0, s - i as f64 * d));
        }
        v
    }

    #[test]
    fn cell_index_is_the_clamped_floor() {
        let slow = |t: f64, n: usize| {
            let c = t.floor();
            if c <= 0.0 {
                0
            } else {
                (c as usize).min(n - 1)
            }
        };
        let mut next = crate::test_random::uniform(0x6a09_e667_f3bc_c908);
        let mut bits = crate::test_random::bits(0xbb67_ae85_84ca_a73b);
        let mut checked = 0;
        for n in [1usize, 2, 3, 7, 100, 4096] {
            let top = (n - 1) as f64;
            let mut cases = vec![
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                0.0,
                -0.0,
                1.0,
                top,
                n as f64,
                1e300,
                -1e300,
                f64::MIN_POSITIVE,
            ];
            for x in [1.0, top, n as f64, 0.0] {
                cases.extend([x.next_down(), x.next_up()]);
            }
            for _ in 0..2000 {
                cases.push((next() - 0.2) * 1.3 * n as f64);
                cases.push(f64::from_bits(bits()));
            }
            for t in cases {
                assert_eq!(cell_index(t, n), slow(t, n), "t = {t:e}, n = {n}");
                checked += 1;
            }
        }
        assert!(checked > 24_000);
    }

    #[test]
    fn grid_square_gets_its_interior_lattice() {
        let sq = square(10.0, 10);
        let pts = lattice_points(&[&sq], 1.0, 0.0, 0.6, (&[], 0.0));
        assert_eq!(pts.len(), 81);
        assert!(pts
            .iter()
            .all(|p| p.x >= 1.0 && p.x <= 9.0 && p.y >= 1.0 && p.y <= 9.0));
    }

    #[test]
    fn holes_and_gap_exclude_points() {
        let sq = square(10.0, 10);
        let hole: Vec<DVec2> = [(4.0, 4.0), (6.0, 4.0), (6.0, 6.0), (4.0, 6.0)]
            .iter()
            .map(|&(x, y)| DVec2::new(x, y))
            .collect();
        let pts = lattice_points(&[&sq, &hole], 1.0, 0.0, 0.6, (&[], 0.0));
        // The hole removes the lattice point inside it and the 8 on its boundary; the
        // next ring is 1.0 away, beyond the gap.
        assert_eq!(pts.len(), 81 - 9);
        let idx = SegmentIndex::new((0..4).map(|i| (hole[i], hole[(i + 1) % 4])).collect(), 1.0);
        assert!(pts.iter().all(|&p| !idx.any_within(p, 0.6)));
    }

    #[test]
    fn rotated_lattice_keeps_spacing() {
        let sq = square(20.0, 20);
        let pts = lattice_points(&[&sq], 1.0, 0.3, 0.6, (&[], 0.0));
        assert!(pts.len() > 300);
        let e1 = DVec2::new(0.3f64.cos(), 0.3f64.sin());
        for p in &pts[..20] {
            let d = *p - sq[0];
            let (u, v) = (d.dot(e1), d.dot(e1.perp()));
            assert!((u - u.round()).abs() < 1e-9 && (v - v.round()).abs() < 1e-9);
        }
    }
}
