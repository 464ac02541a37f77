//! The box boundary nodes: the one place they are computed, so the box-with-hole face and
//! the boolean face around it get bit-identical nodes on every shared box edge.

use super::BoxSpec;
use crate::error::{Error, Result};
use glam::DVec2;

/// The box corners, counter-clockwise from corner 0, the (-, -) corner in the box frame.
pub(crate) fn box_corners(box_: &BoxSpec) -> [DVec2; 4] {
    let h = 0.5 * box_.side;
    let axis = DVec2::from_angle(box_.angle);
    [(-h, -h), (h, -h), (h, h), (-h, h)].map(|(x, y)| box_.center + axis.rotate(DVec2::new(x, y)))
}

pub(crate) fn check_box(box_: &BoxSpec) -> Result<()> {
    let bad = |what: String| {
        Err(Error::InvalidTemplate {
            template: "box".to_string(),
            what,
        })
    };
    if !box_.center.is_finite() || !box_.angle.is_finite() {
        return bad(format!(
            "centre {} and angle {} must be finite",
            box_.center, box_.angle
        ));
    }
    if !(box_.side.is_finite() && box_.side > 0.0) {
        return bad(format!("side must be finite and > 0, got {}", box_.side));
    }
    Ok(())
}

/// The box boundary, counter-clockwise from corner 0: each corner, then the evenly spaced
/// inner nodes of the side that starts there, `counts[s]` segments on side `s` (side 0 runs
/// from corner 0 to corner 1). Side node `j` of side `s` is
/// `corner[s] + (corner[s + 1] - corner[s]) * (j / counts[s])`.
pub fn box_boundary_points(box_: &BoxSpec, counts: [u32; 4]) -> Result<Vec<DVec2>> {
    check_box(box_)?;
    if let Some(s) = counts.iter().position(|&n| n == 0) {
        return Err(Error::InvalidTemplate {
            template: "box".to_string(),
            what: format!("side {s} has 0 segments; every side needs at least 1"),
        });
    }
    let c = box_corners(box_);
    let total: u32 = counts.iter().sum();
    let mut pts = Vec::with_capacity(total as usize);
    for s in 0..4 {
        let (a, b) = (c[s], c[(s + 1) % 4]);
        pts.push(a);
        let n = counts[s] as f64;
        for j in 1..counts[s] {
            pts.push(a + (b - a) * (j as f64 / n));
        }
    }
    Ok(pts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_and_side_nodes_counter_clockwise() {
        let b = BoxSpec {
            center: DVec2::new(1.0, 2.0),
            side: 4.0,
            angle: 0.0,
        };
        let p = box_boundary_points(&b, [2, 1, 3, 1]).unwrap();
        assert_eq!(p.len(), 7);
        assert_eq!(p[0], DVec2::new(-1.0, 0.0));
        assert_eq!(p[1], DVec2::new(1.0, 0.0));
        assert_eq!(p[2], DVec2::new(3.0, 0.0));
        assert_eq!(p[3], DVec2::new(3.0, 4.0));
        assert!(crate::geom::polygon::signed_area(&p) > 0.0);
        let turned = BoxSpec { angle: 0.5, ..b };
        let q = box_boundary_points(&turned, [1, 1, 1, 1]).unwrap();
        let d = q[1] - q[0];
        assert!((d.y.atan2(d.x) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn bad_boxes_are_named() {
        let b = BoxSpec {
            center: DVec2::ZERO,
            side: 1.0,
            angle: 0.0,
        };
        let e = box_boundary_points(&b, [1, 0, 1, 1]).unwrap_err();
        assert!(e.to_string().contains("side 1 has 0 segments"), "{e}");
        let e = box_boundary_points(&BoxSpec { side: -1.0, ..b }, [1; 4]).unwrap_err();
        assert!(e.to_string().contains("side must be"), "{e}");
    }
}
