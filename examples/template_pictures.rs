//! Draws one picture per template family into docs/templates/ with the library's own SVG
//! writer: `cargo run --example template_pictures`.

use boximprint::io::svg::{colour, Style, SvgCanvas};
use boximprint::template::{
    box_boundary_points, build, smallest_box_side, BoxSpec, HoleSpec, TemplateChoice, WasherSpec,
};
use glam::DVec2;

/// (file, title, templates as (name, Wnl, box side / smallest box side)).
type Family = (
    &'static str,
    &'static str,
    &'static [(&'static str, u32, f64)],
);

const FAMILIES: &[Family] = &[
    (
        "div4",
        "P = 1 (Wec divisible by 4): N / 4 segments per side, corners on ring spokes",
        &[
            ("TM_4_2_1_1", 1, 1.3),
            ("TM_8_1_1_1", 1, 1.3),
            ("TM_12_2_1_1", 2, 1.3),
            ("TM_16_1_1_1", 1, 1.3),
            ("TM_20_2_1_1", 2, 1.3),
        ],
    ),
    (
        "even",
        "P = 2 (Wec = 4m + 2): side counts (m, m+1, m, m+1) or turned",
        &[
            ("TM_6_1_2_1", 1, 1.2),
            ("TM_10_2_2_1", 1, 1.3),
            ("TM_10_1_2_1", 2, 1.3),
            ("TM_14_1_2_1", 1, 1.3),
            ("TM_18_2_2_1", 2, 1.3),
        ],
    ),
    (
        "odd",
        "P = 3 (odd Wec): all-quad, odd box count left to the boolean face; mirror about the axis",
        &[
            ("TM_7_1_3_1", 1, 1.2),
            ("TM_9_1_3_1", 1, 1.3),
            ("TM_11_2_3_1", 2, 1.3),
            ("TM_15_1_3_1", 1, 1.3),
            ("TM_19_2_3_1", 1, 1.3),
        ],
    ),
    (
        "orientation",
        "The other hole orientation for Wec divisible by 4: corners between ring spokes",
        &[
            ("TM_8_2_1_1", 1, 1.2),
            ("TM_12_1_1_1", 1, 1.3),
            ("TM_16_2_1_1", 1, 1.3),
            ("TM_20_1_1_1", 1, 1.3),
        ],
    ),
    (
        "transitions",
        "Large boxes: 1-to-3 transitions (more box nodes) and mapping rows (shorter spokes)",
        &[
            ("TM_4_2_1_1_b3-3-3-3_r2", 1, 2.5),
            ("TM_6_1_2_1_b3-2-3-2_r2", 1, 2.0),
            ("TM_8_1_1_1_b6-6-6-6_r2", 1, 2.6),
            ("TM_12_2_1_1_b5-5-5-5", 1, 1.6),
            ("TM_16_1_1_1_r2", 2, 2.0),
        ],
    ),
];

fn main() {
    let out = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/templates");
    std::fs::create_dir_all(out).expect("create docs/templates");
    for (file, title, members) in FAMILIES {
        let mut panels = Vec::new();
        for &(name, layers, scale) in members.iter() {
            let choice = TemplateChoice::from_name(name).unwrap_or_else(|e| panic!("{e}"));
            let washer = WasherSpec {
                elements: choice.elements(),
                layers,
                thickness: 0.5,
            };
            let plain = TemplateChoice::new(choice.elements(), choice.orientation()).unwrap();
            let side =
                scale * smallest_box_side(1.0, &washer, &plain).unwrap_or_else(|e| panic!("{e}"));
            panels.push((choice, washer, side));
        }
        let cell = panels.iter().map(|p| p.2).fold(0.0, f64::max) * 1.15;
        let mut meshes = Vec::new();
        for (k, (choice, washer, side)) in panels.iter().enumerate() {
            let center = DVec2::new(k as f64 * cell, 0.0);
            let box_ = BoxSpec {
                center,
                side: *side,
                angle: 0.0,
            };
            let hole = HoleSpec {
                center,
                radius: 1.0,
            };
            let t = build(&box_, &hole, washer, choice)
                .unwrap_or_else(|e| panic!("{}: {e}", choice.name()));
            meshes.push((t, box_, washer.layers));
        }
        let lo = DVec2::new(-0.5 * cell, -0.5 * cell - 0.12 * cell);
        let hi = DVec2::new((panels.len() as f64 - 0.5) * cell, 0.5 * cell);
        let mut c = SvgCanvas::new(lo, hi, 260.0 * panels.len() as f64);
        for (t, box_, layers) in &meshes {
            let rings = (layers * t.choice.elements()) as usize;
            c.mesh(
                &t.mesh,
                |e| {
                    if e < rings {
                        colour::BOX_ZONE
                    } else {
                        colour::QUAD
                    }
                },
                1.0,
            );
            let hole: Vec<DVec2> = t
                .hole_nodes
                .iter()
                .map(|&k| t.mesh.nodes[k as usize])
                .collect();
            c.polygon(&hole, Style::filled(colour::HOLE, "#ffffff", 1.5));
            let outline = box_boundary_points(box_, t.choice.side_counts()).unwrap();
            c.polygon(&outline, Style::line(colour::BOX, 2.0));
            for p in &outline {
                c.dot(*p, 2.5, Style::filled(colour::BOX, colour::BOX, 0.5));
            }
            let q = t.quality;
            c.text(
                box_.center + DVec2::new(-0.5 * box_.side, -0.5 * box_.side - 0.06 * cell),
                13.0,
                "#000",
                &format!("{}  Wnl {}", t.name, layers),
            );
            c.text(
                box_.center + DVec2::new(-0.5 * box_.side, -0.5 * box_.side - 0.11 * cell),
                11.0,
                "#444",
                &format!(
                    "angles {:.1}..{:.1}, scaled Jacobian {:.3}",
                    q.min_angle_deg, q.max_angle_deg, q.min_scaled_jacobian
                ),
            );
        }
        c.caption(8.0, 16.0, 14.0, title);
        let path = format!("{out}/{file}.svg");
        std::fs::write(&path, c.finish()).expect("write svg");
        println!("{path}");
    }
}
