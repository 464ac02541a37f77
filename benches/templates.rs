//! Microseconds per template build: `cargo bench --bench templates` (under `cargo test` a
//! few runs each, to check the benchmark works).

use boximprint::template::{
    build, smallest_box_side, BoxSpec, HoleSpec, TemplateChoice, WasherSpec,
};
use glam::DVec2;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    // `cargo bench` passes --bench; `cargo test --all-targets` does not.
    let runs_div: u32 = if std::env::args().any(|a| a == "--bench") {
        1
    } else {
        1000
    };
    let hole = HoleSpec {
        center: DVec2::new(120.0, 40.0),
        radius: 4.0,
    };
    println!(
        "{:<28} {:>4} {:>9} {:>12}",
        "template", "Wnl", "elements", "us / build"
    );
    // (template, Wnl, box side / the plain template's smallest box)
    let cases: &[(&str, u32, f64)] = &[
        ("TM_4_2_1_1", 1, 1.3),
        ("TM_8_1_1_1", 1, 1.3),
        ("TM_8_1_1_1", 2, 1.3),
        ("TM_12_2_1_1", 1, 1.3),
        ("TM_16_1_1_1", 2, 1.3),
        ("TM_20_2_1_1", 2, 1.3),
        ("TM_10_1_2_1", 1, 1.3),
        ("TM_9_1_3_1", 1, 1.3),
        ("TM_4_2_1_1_b3-3-3-3_r2", 1, 2.5),
        ("TM_12_2_1_1_b5-5-5-5", 1, 1.5),
    ];
    for &(name, layers, scale) in cases {
        let choice = TemplateChoice::from_name(name).expect("a valid name");
        let washer = WasherSpec {
            elements: choice.elements(),
            layers,
            thickness: 3.0,
        };
        let plain = TemplateChoice::new(choice.elements(), choice.orientation()).expect("plain");
        let side = scale * smallest_box_side(hole.radius, &washer, &plain).expect("a box size");
        let box_ = BoxSpec {
            center: hole.center,
            side,
            angle: 0.35,
        };
        let t = build(&box_, &hole, &washer, &choice).unwrap_or_else(|e| panic!("{e}"));
        let runs = 20_000u32 / runs_div;
        let start = Instant::now();
        for _ in 0..runs {
            black_box(build(black_box(&box_), &hole, &washer, &choice).ok());
        }
        let us = start.elapsed().as_secs_f64() * 1e6 / runs as f64;
        println!(
            "{:<28} {:>4} {:>9} {:>12.2}",
            name,
            layers,
            t.mesh.elements.len(),
            us
        );
    }
    println!();
    println!(
        "{:<28} {:>4} {:>22}",
        "smallest_box_side", "Wnl", "us / search"
    );
    for name in ["TM_8_1_1_1", "TM_10_1_2_1", "TM_8_2_1_1", "TM_20_2_1_1"] {
        let choice = TemplateChoice::from_name(name).expect("a valid name");
        let washer = WasherSpec {
            elements: choice.elements(),
            layers: 1,
            thickness: 3.0,
        };
        let runs = (500u32 / runs_div).max(1);
        let start = Instant::now();
        for _ in 0..runs {
            black_box(smallest_box_side(black_box(hole.radius), &washer, &choice).ok());
        }
        let us = start.elapsed().as_secs_f64() * 1e6 / runs as f64;
        println!("{:<28} {:>4} {:>22.1}", name, 1, us);
    }
}
