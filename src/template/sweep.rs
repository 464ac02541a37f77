//! The quality sweep the template documentation records: every Wec from 4 to 20, both hole
//! orientations, one and two washer rings, ring thickness 0.3 r to 1.0 r, box sizes across
//! the eq. 16 range.
//!
//! Box sizes: the smallest box the plain template of (Wec, H) accepts ([`smallest_box_side`]:
//! it holds the washer and one more ring, paper-notes item 10, and meets the quality limits)
//! is taken as the bottom of eq. 16 (0.6875 Eg), so Eg = d_min / 0.6875 and the boxes run
//! from d_min to its top, 2.727 Eg = 3.97 d_min. The template for each box is the plain one
//! with the transitions and rows that keep every box segment and spoke piece within
//! d_max = 1.5 Eg ([`TemplateChoice::fitted`]).

use super::{
    build, smallest_box_side, BoxSpec, HoleOrientation, HoleSpec, TemplateChoice, WasherSpec,
};
use crate::error::Result;
use glam::DVec2;
use std::collections::BTreeSet;
use std::fmt::Write;

pub const ELEMENTS: std::ops::RangeInclusive<u32> = 4..=20;
pub const LAYERS: [u32; 2] = [1, 2];
/// Wlthk / r.
pub const THICKNESS_RATIOS: [f64; 4] = [0.3, 0.5, 0.75, 1.0];
/// Box side / d_min, geometric from 1 to 2.727 / 0.6875.
pub const BOX_STEPS: usize = 7;
const EQ16_LOW: f64 = 0.6875;
const EQ16_HIGH: f64 = 2.727;
const D_MAX: f64 = 1.5;

/// One input of the sweep. The box is turned and away from the origin so the pictures and
/// checks see the general case, not the axis-aligned one.
#[derive(Debug, Clone)]
pub struct SweepCase {
    pub box_: BoxSpec,
    pub hole: HoleSpec,
    pub washer: WasherSpec,
    pub orientation: HoleOrientation,
    /// Which box size of the range, 0 the smallest.
    pub step: usize,
    /// Eg the box size range was derived from.
    pub element_size: f64,
    /// The fitted template, or why (Wec, H) has none for this box.
    pub choice: Result<TemplateChoice>,
}

pub fn cases() -> Vec<SweepCase> {
    let mut out = Vec::new();
    let radius = 1.0;
    let center = DVec2::new(100.0, 50.0);
    for elements in ELEMENTS {
        for orientation in [HoleOrientation::NodeOnAxis, HoleOrientation::EdgeOnAxis] {
            for layers in LAYERS {
                for ratio in THICKNESS_RATIOS {
                    let thickness = ratio * radius;
                    let washer = WasherSpec {
                        elements,
                        layers,
                        thickness,
                    };
                    let plain = TemplateChoice::new(elements, orientation);
                    let smallest = plain
                        .clone()
                        .and_then(|c| smallest_box_side(radius, &washer, &c));
                    // Without a box that takes the plain template, the range starts at the
                    // box-sizing rule and every case reports why it is refused.
                    let d_min = *smallest
                        .as_ref()
                        .unwrap_or(&(2.0 * (radius + thickness + thickness / layers as f64)));
                    let eg = d_min / EQ16_LOW;
                    let top = EQ16_HIGH / EQ16_LOW;
                    for step in 0..BOX_STEPS {
                        let side = d_min * top.powf(step as f64 / (BOX_STEPS - 1) as f64);
                        let choice = match &smallest {
                            Err(e) => Err(e.clone()),
                            Ok(_) => plain
                                .clone()
                                .and_then(|c| c.fitted(side, radius + thickness, D_MAX * eg)),
                        };
                        out.push(SweepCase {
                            box_: BoxSpec {
                                center,
                                side,
                                angle: 0.3,
                            },
                            hole: HoleSpec { center, radius },
                            washer,
                            orientation,
                            step,
                            element_size: eg,
                            choice,
                        });
                    }
                }
            }
        }
    }
    out
}

/// Worst shapes over the sweep for one (Wec, H, Wnl).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    pub elements: u32,
    pub orientation: HoleOrientation,
    pub layers: u32,
    pub built: usize,
    pub refused: usize,
    /// The first refusal's message.
    pub refusal: Option<String>,
    pub min_angle_deg: f64,
    pub max_angle_deg: f64,
    pub min_scaled_jacobian: f64,
    /// Share of built templates whose every angle lies within 45..135 degrees.
    pub within_45_135: f64,
    /// Largest over the ring thicknesses of d_min / (2 (r + Wlthk)): how much bigger than
    /// the washer the smallest accepted box is.
    pub smallest_box_ratio: f64,
    /// Worst min angle over the largest boxes of the range (2.727 Eg): how much room buys.
    pub largest_box_min_angle_deg: f64,
    pub names: BTreeSet<String>,
}

pub fn run() -> Vec<SweepRow> {
    let mut rows: Vec<SweepRow> = Vec::new();
    for case in cases() {
        let key = (case.washer.elements, case.orientation, case.washer.layers);
        if rows
            .last()
            .map_or(true, |r| (r.elements, r.orientation, r.layers) != key)
        {
            rows.push(SweepRow {
                elements: key.0,
                orientation: key.1,
                layers: key.2,
                built: 0,
                refused: 0,
                refusal: None,
                min_angle_deg: f64::INFINITY,
                max_angle_deg: f64::NEG_INFINITY,
                min_scaled_jacobian: f64::INFINITY,
                within_45_135: 0.0,
                smallest_box_ratio: 0.0,
                largest_box_min_angle_deg: f64::INFINITY,
                names: BTreeSet::new(),
            });
        }
        let row = rows.last_mut().expect("pushed above");
        if case.step == 0 && case.choice.is_ok() {
            let washer_d = 2.0 * (case.hole.radius + case.washer.thickness);
            row.smallest_box_ratio = row.smallest_box_ratio.max(case.box_.side / washer_d);
        }
        let built = case
            .choice
            .and_then(|c| build(&case.box_, &case.hole, &case.washer, &c));
        match built {
            Ok(t) => {
                row.built += 1;
                row.min_angle_deg = row.min_angle_deg.min(t.quality.min_angle_deg);
                if case.step == BOX_STEPS - 1 {
                    row.largest_box_min_angle_deg =
                        row.largest_box_min_angle_deg.min(t.quality.min_angle_deg);
                }
                row.max_angle_deg = row.max_angle_deg.max(t.quality.max_angle_deg);
                row.min_scaled_jacobian =
                    row.min_scaled_jacobian.min(t.quality.min_scaled_jacobian);
                // 1e-9: the 45-degree corners of exact templates must not miss by rounding.
                if t.quality.min_angle_deg >= 45.0 - 1e-9 && t.quality.max_angle_deg <= 135.0 + 1e-9
                {
                    row.within_45_135 += 1.0;
                }
                row.names.insert(t.name);
            }
            Err(e) => {
                row.refused += 1;
                if row.refusal.is_none() {
                    row.refusal = Some(e.to_string());
                }
            }
        }
    }
    for r in &mut rows {
        if r.built > 0 {
            r.within_45_135 /= r.built as f64;
        }
    }
    rows
}

/// The table of the documentation and of the snapshot test.
pub fn markdown(rows: &[SweepRow]) -> String {
    let mut s = String::new();
    s.push_str("| Wec | H | Wnl | smallest box / washer | built | refused | min angle | max angle | min scaled Jacobian | within 45..135 | min angle, largest boxes | templates |\n");
    s.push_str("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
    for r in rows {
        if r.built == 0 {
            let _ = writeln!(
                s,
                "| {} | {} | {} | - | 0 | {} | - | - | - | - | - | none: {} |",
                r.elements,
                r.orientation.code(),
                r.layers,
                r.refused,
                r.refusal.as_deref().unwrap_or("")
            );
            continue;
        }
        let names: Vec<&str> = r.names.iter().map(|n| n.as_str()).collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.2} | {} | {} | {:.1} | {:.1} | {:.3} | {:.0} % | {:.1} | {} |",
            r.elements,
            r.orientation.code(),
            r.layers,
            r.smallest_box_ratio,
            r.built,
            r.refused,
            r.min_angle_deg,
            r.max_angle_deg,
            r.min_scaled_jacobian,
            100.0 * r.within_45_135,
            r.largest_box_min_angle_deg,
            names.join(", ")
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::Face;
    use crate::mesh::check::{check_mesh_with, HoleBoundary};
    use crate::template::{box_boundary_points, MAX_ANGLE_DEG, MIN_ANGLE_DEG, MIN_SCALED_JACOBIAN};

    /// Every template the sweep builds passes the shared invariant checker on the face the
    /// Imprinter would give it, keeps its hole edges where H puts them, and meets the limits.
    #[test]
    fn every_swept_template_is_valid() {
        let mut built = 0;
        for case in cases() {
            let Ok(choice) = &case.choice else { continue };
            let Ok(t) = build(&case.box_, &case.hole, &case.washer, choice) else {
                continue;
            };
            built += 1;
            let mut face = Face::new(case.element_size);
            face.outer = box_boundary_points(&case.box_, choice.side_counts()).unwrap();
            face.holes = vec![t
                .hole_nodes
                .iter()
                .map(|&k| t.mesh.nodes[k as usize])
                .collect()];
            let on_circle = HoleBoundary::OnCircle {
                center: case.hole.center,
                radius: case.hole.radius,
                count: case.washer.elements as usize,
            };
            check_mesh_with(&face, &t.mesh, &[on_circle])
                .unwrap_or_else(|d| panic!("{} {:?}: {d}", t.name, case.box_));
            let q = t.quality;
            assert!(q.min_angle_deg >= MIN_ANGLE_DEG && q.max_angle_deg <= MAX_ANGLE_DEG);
            assert!(q.min_scaled_jacobian >= MIN_SCALED_JACOBIAN, "{}", t.name);
            // H: the spoke (H = 1) or hole edge (H = 2) at angle 0 is perpendicular or
            // parallel to box side 1, exactly up to rounding.
            let axis = glam::DVec2::from_angle(case.box_.angle);
            let p0 = t.mesh.nodes[t.hole_nodes[0] as usize];
            let n = case.washer.elements as usize;
            let dir = match case.orientation {
                HoleOrientation::NodeOnAxis => t.mesh.nodes[t.hole_nodes[0] as usize + n] - p0,
                _ => p0 - t.mesh.nodes[t.hole_nodes[n - 1] as usize],
            };
            let expect = match case.orientation {
                HoleOrientation::NodeOnAxis => axis,
                _ => axis.perp(),
            };
            assert!(
                dir.normalize().perp_dot(expect).abs() < 1e-9,
                "{}: hole-adjacent edge off its direction",
                t.name
            );
        }
        assert!(built > 1500, "only {built} templates built");
    }

    #[test]
    fn quality_table() {
        let table = markdown(&run());
        insta::assert_snapshot!(table);
        // The documentation shows the same table.
        let docs =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/templates.md"))
                .expect("docs/templates.md");
        assert!(
            docs.contains(&table),
            "docs/templates.md does not hold the current quality table; paste the output of `cargo run --example template_table`"
        );
    }
}
