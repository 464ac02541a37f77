//! The pictures a person looks at: the face, its zones and boxes, the mesh with triangles
//! and failing elements coloured, ghost vertices marked. Drawn with the one SVG canvas.

use super::svg::{colour, Style, SvgCanvas};
use crate::face::Face;
use crate::imprint::topology::ZoneKind;
use crate::imprint::Imprint;
use crate::mesh::{corner_count, Mesh};
use glam::DVec2;

/// What to draw besides the face's own loops.
#[derive(Default)]
pub struct Layers<'a> {
    pub imprint: Option<&'a Imprint>,
    pub mesh: Option<&'a Mesh>,
    /// Per element: non-zero when it fails a quality criterion.
    pub failed: Option<&'a [u16]>,
    pub title: Option<&'a str>,
}

/// A mesh of a domain (outer loop and holes, no imprint) drawn onto `c`: failing elements
/// (`failed[e] != 0`) and triangles coloured, then the loops on top. The mesher's benches
/// and examples draw every face this way, each on a canvas framed as it needs.
pub fn domain_mesh(
    c: &mut SvgCanvas,
    mesh: &Mesh,
    outer: &[DVec2],
    holes: &[Vec<DVec2>],
    failed: &[u16],
) {
    c.mesh(
        mesh,
        |e| {
            if failed.get(e).is_some_and(|&b| b != 0) {
                colour::FAILED
            } else if corner_count(&mesh.elements[e]) == 3 {
                colour::TRIANGLE
            } else {
                colour::QUAD
            }
        },
        0.6,
    );
    c.polygon(outer, Style::line(colour::OUTER, 1.5));
    for h in holes {
        c.polygon(h, Style::line(colour::HOLE, 1.5));
    }
}

pub fn face_picture(face: &Face, layers: &Layers, width_px: f64) -> String {
    let mut c = SvgCanvas::fitting(face.outer.iter().copied(), width_px);
    let zone_kind = |z: u32| -> Option<ZoneKind> {
        layers
            .imprint
            .and_then(|imp| imp.topology.faces.get(z as usize).map(|f| f.kind))
    };
    match layers.mesh {
        Some(mesh) => {
            let fill = |e: usize| -> &'static str {
                if layers
                    .failed
                    .is_some_and(|f| f.get(e).is_some_and(|&b| b != 0))
                {
                    colour::FAILED
                } else if corner_count(&mesh.elements[e]) == 3 {
                    colour::TRIANGLE
                } else {
                    match mesh.element_zone.get(e).and_then(|&z| zone_kind(z)) {
                        Some(ZoneKind::BoxWithHole) => colour::BOX_ZONE,
                        Some(ZoneKind::WasherRing) => colour::RING_ZONE,
                        _ => colour::QUAD,
                    }
                }
            };
            c.mesh(mesh, fill, 0.6);
        }
        None => {
            if let Some(imp) = layers.imprint {
                for (z, f) in imp.topology.faces.iter().enumerate() {
                    if f.kind == ZoneKind::Boolean {
                        continue;
                    }
                    let fill = if f.kind == ZoneKind::BoxWithHole {
                        colour::BOX_ZONE
                    } else {
                        colour::RING_ZONE
                    };
                    c.polygon(
                        &imp.topology.loop_points(z, 0),
                        Style::filled(colour::BOX, fill, 1.0),
                    );
                }
            }
        }
    }
    c.polygon(&face.outer, Style::line(colour::OUTER, 1.5));
    for h in &face.holes {
        c.polygon(h, Style::line(colour::HOLE, 1.0));
    }
    if let Some(imp) = layers.imprint {
        for (z, f) in imp.topology.faces.iter().enumerate() {
            if f.kind == ZoneKind::BoxWithHole {
                c.polygon(
                    &imp.topology.loop_points(z, 0),
                    Style::line(colour::BOX, 1.8),
                );
            }
        }
        for h in &imp.holes {
            if let Some(g) = &h.ghost {
                c.dot(
                    DVec2::new(g.vertex[0], g.vertex[1]),
                    2.0,
                    Style::filled("#777", "#fff", 1.0),
                );
                c.dot(
                    DVec2::new(g.at[0], g.at[1]),
                    2.5,
                    Style::filled(colour::FAILED, colour::FAILED, 0.5),
                );
            }
            if let (Some(ctr), Some(r)) = (h.center, h.radius) {
                let label = match h.status {
                    crate::imprint::HoleStatus::Imprinted => h.template.clone().unwrap_or_default(),
                    s => format!("{s:?}"),
                };
                c.text(
                    DVec2::new(ctr[0] + 1.2 * r, ctr[1] + 1.2 * r),
                    9.0,
                    "#333",
                    &format!("{} {label}", h.hole),
                );
            }
        }
    }
    if let Some(t) = layers.title {
        c.caption(6.0, 14.0, 12.0, t);
    }
    c.finish()
}
