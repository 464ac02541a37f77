//! The built-in example of `boximprint demo`: a curved flange (a band bent through 150
//! degrees, so no single axis fits it: its MOBB fails the area test) carrying a row of bolt holes of two sizes with
//! their washer controls, as a crash analyst would set them.

use crate::face::{Face, WasherControl};
use glam::DVec2;

pub fn demo_face() -> Face {
    let eg = 6.0;
    let (r_in, r_out) = (160.0, 220.0);
    let (a0, a1) = (15f64.to_radians(), 165f64.to_radians());
    let arc = |r: f64, from: f64, to: f64| -> Vec<DVec2> {
        let n = ((r * (to - from).abs()) / eg).round().max(1.0) as usize;
        (0..n)
            .map(|i| {
                let t = from + (to - from) * i as f64 / n as f64;
                r * DVec2::new(t.cos(), t.sin())
            })
            .collect()
    };
    let line = |p: DVec2, q: DVec2| -> Vec<DVec2> {
        let n = (p.distance(q) / eg).round().max(1.0) as usize;
        (0..n)
            .map(|i| p + (q - p) * (i as f64 / n as f64))
            .collect()
    };
    let polar = |r: f64, t: f64| r * DVec2::new(t.cos(), t.sin());
    let mut outer = arc(r_in, a1, a0);
    outer.extend(line(polar(r_in, a0), polar(r_out, a0)));
    outer.extend(arc(r_out, a0, a1));
    outer.extend(line(polar(r_out, a1), polar(r_in, a1)));
    let hole = |c: DVec2, r: f64| -> Vec<DVec2> {
        (0..12)
            .map(|i| c + r * DVec2::from_angle(i as f64 * std::f64::consts::TAU / 12.0))
            .collect()
    };
    let mut holes = Vec::new();
    for k in 0..8 {
        let t = (26.0 + 18.0 * k as f64).to_radians();
        let r = if k % 2 == 0 { 3.5 } else { 5.5 };
        holes.push(hole(polar(0.5 * (r_in + r_out), t), r));
    }
    Face {
        name: "demo_curved_flange".to_string(),
        element_size: eg,
        outer,
        holes,
        washer_controls: vec![
            WasherControl {
                radius_min: 2.0,
                radius_max: 4.5,
                elements: 8,
                layers: 1,
                thickness: 2.5,
            },
            WasherControl {
                radius_min: 4.5,
                radius_max: 7.0,
                elements: 12,
                layers: 1,
                thickness: 3.5,
            },
        ],
        crash_direction: None,
        surface: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_demo_face_is_valid_and_every_hole_is_a_washer() {
        let f = demo_face();
        let v = f
            .validate(crate::geom::circle::DEFAULT_CIRCLE_TOLERANCE)
            .unwrap();
        assert!(v.holes.iter().all(|h| h.circular && h.control.is_some()));
        let d = crate::field::face_direction(&f, &crate::Options::default()).unwrap();
        assert_eq!(
            d.report.method,
            crate::field::DirectionSource::CrossField,
            "{:?}",
            d.report
        );
    }
}
