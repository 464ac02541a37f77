//! Least-squares circle fit of a hole loop: decides which holes are washer-hole candidates
//! and gives the centre and radius the box and the clocked hole nodes are built on.

use glam::DVec2;

/// The default tolerance: a hole is circular when every point lies within 2 % of the fitted
/// radius from the circle. Coarse CAD discretizations (6 to 8 points on a bolt hole) fit
/// exactly; slots and rounded rectangles miss by 10 % or more.
pub const DEFAULT_CIRCLE_TOLERANCE: f64 = 0.02;

/// Fewer points always lie on some circle (3) or are usually a rectangle (4).
pub const MIN_CIRCLE_POINTS: usize = 5;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleFit {
    pub center: DVec2,
    pub radius: f64,
    /// Largest |distance(point, center) - radius| over the loop's points.
    pub max_deviation: f64,
    /// Root mean square of the same distances.
    pub rms_deviation: f64,
}

impl CircleFit {
    /// Whether the loop is a circle within `tolerance` (a fraction of the radius).
    pub fn is_circular(&self, point_count: usize, tolerance: f64) -> bool {
        point_count >= MIN_CIRCLE_POINTS
            && self.radius.is_finite()
            && self.radius > 0.0
            && self.max_deviation <= tolerance * self.radius
    }
}

/// Geometric least-squares fit: the algebraic (Kasa) fit as a start, then Gauss-Newton on
/// the true distances, which the algebraic fit biases on short arcs and uneven spacing.
/// Returns None when the points are collinear or fewer than 3.
pub fn fit_circle(points: &[DVec2]) -> Option<CircleFit> {
    let n = points.len();
    if n < 3 {
        return None;
    }
    let mean = points.iter().copied().sum::<DVec2>() / n as f64;
    // Kasa in centred coordinates: minimise sum (x^2 + y^2 + D x + E y + F)^2.
    let (mut sxx, mut sxy, mut syy, mut sxz, mut syz, mut sz) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for p in points {
        let d = *p - mean;
        let z = d.length_squared();
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
        sxz += d.x * z;
        syz += d.y * z;
        sz += z;
    }
    let det = sxx * syy - sxy * sxy;
    let scale = (sxx + syy).max(f64::MIN_POSITIVE);
    if !(det.abs() > 1e-12 * scale * scale) {
        return None;
    }
    // Normal equations with sum x = sum y = 0: centre c solves [sxx sxy; sxy syy] c = 0.5 [sxz; syz].
    let cx = 0.5 * (sxz * syy - syz * sxy) / det;
    let cy = 0.5 * (syz * sxx - sxz * sxy) / det;
    let mut c = DVec2::new(cx, cy);
    let mut r = ((sz / n as f64) + c.length_squared()).sqrt();

    for _ in 0..20 {
        // Residuals d_i = |p_i - c| - r; Jacobian rows [-(p-c)/|p-c|, -1].
        let (mut a11, mut a12, mut a13, mut a22, mut a23, mut a33) = (0., 0., 0., 0., 0., 0.);
        let (mut b1, mut b2, mut b3) = (0., 0., 0.);
        for p in points {
            let d = *p - mean - c;
            let len = d.length();
            if len == 0.0 {
                continue;
            }
            let j = [-d.x / len, -d.y / len, -1.0];
            let res = len - r;
            a11 += j[0] * j[0];
            a12 += j[0] * j[1];
            a13 += j[0] * j[2];
            a22 += j[1] * j[1];
            a23 += j[1] * j[2];
            a33 += j[2] * j[2];
            b1 -= j[0] * res;
            b2 -= j[1] * res;
            b3 -= j[2] * res;
        }
        let m = [[a11, a12, a13], [a12, a22, a23], [a13, a23, a33]];
        let Some(step) = solve3(m, [b1, b2, b3]) else {
            break;
        };
        c += DVec2::new(step[0], step[1]);
        r += step[2];
        if step[0].abs() + step[1].abs() + step[2].abs() <= 1e-15 * r.abs().max(1.0) {
            break;
        }
    }
    let center = c + mean;
    let mut max_dev: f64 = 0.0;
    let mut sum_sq = 0.0;
    for p in points {
        let dev = (p.distance(center) - r).abs();
        max_dev = max_dev.max(dev);
        sum_sq += dev * dev;
    }
    if !(r.is_finite() && r > 0.0 && center.is_finite()) {
        return None;
    }
    Some(CircleFit {
        center,
        radius: r,
        max_deviation: max_dev,
        rms_deviation: (sum_sq / n as f64).sqrt(),
    })
}

fn solve3(m: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(m);
    if !(d.abs() > 1e-300) || !d.is_finite() {
        return None;
    }
    let mut out = [0.0; 3];
    for (k, o) in out.iter_mut().enumerate() {
        let mut mk = m;
        for r in 0..3 {
            mk[r][k] = b[r];
        }
        *o = det(mk) / d;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(c: DVec2, r: f64, n: usize, phase: f64) -> Vec<DVec2> {
        (0..n)
            .map(|i| {
                let t = phase + i as f64 * std::f64::consts::TAU / n as f64;
                c + r * DVec2::new(t.cos(), t.sin())
            })
            .collect()
    }

    #[test]
    fn exact_circles_fit_exactly() {
        for n in [5, 6, 8, 37] {
            let c = DVec2::new(1234.5, -987.25);
            let f = fit_circle(&ring(c, 4.2, n, 0.3)).unwrap();
            assert!(f.center.distance(c) < 1e-9, "{n}: {:?}", f);
            assert!((f.radius - 4.2).abs() < 1e-9);
            assert!(f.max_deviation < 1e-9);
            assert!(f.is_circular(n, DEFAULT_CIRCLE_TOLERANCE));
        }
    }

    #[test]
    fn squares_and_slots_are_not_circles() {
        let sq = vec![
            DVec2::new(0., 0.),
            DVec2::new(1., 0.),
            DVec2::new(1., 1.),
            DVec2::new(0., 1.),
        ];
        assert!(!fit_circle(&sq)
            .unwrap()
            .is_circular(4, DEFAULT_CIRCLE_TOLERANCE));
        // A slot: two half circles joined by straight sides.
        let mut slot = Vec::new();
        for i in 0..=8 {
            let t = -std::f64::consts::FRAC_PI_2 + i as f64 * std::f64::consts::PI / 8.0;
            slot.push(DVec2::new(10.0 + 2.0 * t.cos(), 2.0 * t.sin()));
        }
        for i in 0..=8 {
            let t = std::f64::consts::FRAC_PI_2 + i as f64 * std::f64::consts::PI / 8.0;
            slot.push(DVec2::new(2.0 * t.cos(), 2.0 * t.sin()));
        }
        let f = fit_circle(&slot).unwrap();
        assert!(
            !f.is_circular(slot.len(), DEFAULT_CIRCLE_TOLERANCE),
            "{f:?}"
        );
    }

    #[test]
    fn collinear_points_have_no_circle() {
        let line: Vec<DVec2> = (0..6)
            .map(|i| DVec2::new(i as f64, 2.0 * i as f64))
            .collect();
        assert!(fit_circle(&line).is_none());
    }
}
