//! A picture of a face's direction field: outer loop, holes, background mesh, the cross
//! field as small crosses and each box before and after its turn.

use super::cross::CrossField;
use super::direction::face_direction;
use super::frame::angle_of_cross;
use crate::error::Result;
use crate::face::Face;
use crate::io::svg::{colour, Style, SvgCanvas};
use crate::options::Options;
use glam::DVec2;

const WIDTH_PX: f64 = 1200.0;

/// The SVG picture of `face`'s direction under `options`, with each `(center, half_side)`
/// box of `boxes` drawn unturned (grey) and turned (blue). The background mesh and the
/// crosses are drawn whichever method oriented the face, so a person can compare them.
pub fn field_svg(face: &Face, options: &Options, boxes: &[(DVec2, f64)]) -> Result<String> {
    let dir = face_direction(face, options)?;
    let built;
    let field = match dir.field() {
        Some(f) => Some(f),
        None => {
            built = CrossField::build(&face.outer, face.element_size).ok();
            built.as_ref()
        }
    };
    let mut c = SvgCanvas::fitting(face.outer.iter().copied(), WIDTH_PX);
    if let Some(f) = field {
        c.mesh(&f.mesh, |_| "#f7f7f7", 0.4);
        // One cross per background element, at its centroid, a third of the element size.
        let arm = 0.175 * super::background::spacing(&face.outer, face.element_size);
        for e in 0..f.mesh.elements.len() {
            let pts: Vec<DVec2> = f.mesh.element_uv(e).collect();
            let g = pts.iter().copied().sum::<DVec2>() / pts.len() as f64;
            let Some(s) = f.sample(g) else { continue };
            if s.length() < 1e-9 {
                continue;
            }
            let t = angle_of_cross(s);
            let u = arm * DVec2::from_angle(t);
            let v = u.perp();
            let st = Style {
                opacity: s.length().clamp(0.2, 1.0),
                ..Style::line(colour::FIELD, 1.0)
            };
            c.line(g - u, g + u, st);
            c.line(g - v, g + v, st);
        }
    }
    c.polygon(&face.outer, Style::line(colour::OUTER, 1.6));
    for h in &face.holes {
        c.polygon(h, Style::line(colour::HOLE, 1.2));
    }
    for &(center, half) in boxes {
        let square = |deg: f64| -> Vec<DVec2> {
            let r = DVec2::from_angle(deg.to_radians());
            [(-1., -1.), (1., -1.), (1., 1.), (-1., 1.)]
                .iter()
                .map(|&(x, y)| center + r.rotate(half * DVec2::new(x, y)))
                .collect()
        };
        c.polygon(
            &square(0.0),
            Style {
                opacity: 0.6,
                ..Style::line("#999999", 1.0)
            },
        );
        let turn = dir.box_angle(center, half);
        c.polygon(&square(turn.angle_deg), Style::line(colour::BOX, 2.0));
        let label = match turn.confidence {
            Some(k) => format!("{:.1}° ({:.2})", turn.angle_deg, k),
            None => format!("{:.1}°", turn.angle_deg),
        };
        c.text(center + DVec2::new(half, half), 12.0, colour::BOX, &label);
    }
    let r = &dir.report;
    let method = serde_json::to_string(&r.method).unwrap_or_default();
    let mut caption = format!("{}  method {}", face.name, method.trim_matches('"'));
    if let Some(a) = r.angle_deg {
        caption += &format!("  axis {a:.2}°");
    }
    if let Some(ar) = r.area_ratio {
        caption += &format!("  area(MOBB)/area(loop) {ar:.3} (A_FT {})", r.area_factor);
    }
    c.caption(8.0, 18.0, 14.0, &caption);
    Ok(c.finish())
}
