//! Meshes example faces with and without the Cartesian core (mesh::cartesian) and prints
//! the issue 6 figures of both side by side: the driver for deciding where the core pays.
//!
//!   cargo run --release --example core_faces                   every example face
//!   cargo run --release --example core_faces -- NAME...        faces whose name contains NAME
//!   cargo run --release --example core_faces -- --share 0.5    core wherever it covers 50 %
//!   cargo run --release --example core_faces -- --repeat 5     plus the fastest of 5 runs

#[path = "../tests/common/face_json.rs"]
mod face_json;
#[allow(dead_code)]
#[path = "../tests/common/mesh_figures.rs"]
mod mesh_figures;

use boximprint::io::picture::domain_mesh;
use boximprint::io::svg::SvgCanvas;
use boximprint::mesh::check::check_mesh;
use boximprint::mesh::Mesh;
use boximprint::mesh::{mesh_domain, Domain, MeshOutcome, MeshParams};
use boximprint::quality::{element_failures, Thresholds};
use glam::DVec2;

fn take_flag(args: &mut Vec<String>, flag: &str) -> Option<String> {
    let i = args.iter().position(|a| a == flag)?;
    let v = args.get(i + 1).cloned();
    args.drain(i..(i + 2).min(args.len()));
    v
}

fn main() {
    let mut wanted: Vec<String> = std::env::args().skip(1).collect();
    let share: f64 = take_flag(&mut wanted, "--share")
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.0);
    // `--only yes|no`: mesh only with (or only without) the core.
    let only = take_flag(&mut wanted, "--only");
    let repeat: usize = take_flag(&mut wanted, "--repeat")
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    // `--svg DIR`: each mesh as DIR/NAME_core.svg or _plain.svg; `--zoom x0,y0,x1,y1`
    // frames that window instead of the whole face.
    let svg = take_flag(&mut wanted, "--svg");
    let zoom: Option<Vec<f64>> = take_flag(&mut wanted, "--zoom")
        .map(|z| z.split(',').filter_map(|v| v.parse().ok()).collect());
    println!(
        "{:<30} {:>4} {:>6} {:>5} {:>5} {:>5} {:>5} {:>5} {:>6} {:>6} {:>6} {:>8}",
        "face",
        "core",
        "elems",
        "tri%",
        "minL",
        "maxE",
        "angle",
        "any",
        "irr%",
        "cond",
        "share",
        "ms"
    );
    for (stem, path) in face_json::chosen_faces(&wanted) {
        let face = face_json::read_face(&path).expect("bad face file");
        let domain = Domain::from_face(&face);
        let area = domain.area();
        for core in [false, true] {
            if only.as_deref().is_some_and(|o| (o == "yes") != core) {
                continue;
            }
            let mut params = face_json::bench_params(&face);
            params.cartesian_core = core;
            params.core_min_share = share;
            let out = mesh_one(&domain, &params);
            let fastest = (0..repeat)
                .map(|_| mesh_one(&domain, &params).times.total_s)
                .fold(out.times.total_s, f64::min);
            if let Err(d) = check_mesh(&face, &out.mesh) {
                println!("{stem:<30} INVALID MESH: {d}");
                continue;
            }
            if let Some(dir) = &svg {
                let name = format!("{dir}/{stem}_{}.svg", if core { "core" } else { "plain" });
                write_svg(&out.mesh, &domain, zoom.as_deref(), &name);
            }
            let f = mesh_figures::figures(&out.mesh, &|_| 0.0);
            // Elements failing each criterion, by the criterion's bit in element_failures.
            let masks = element_failures(&out.mesh, &Thresholds::default());
            let per: Vec<usize> = (0..boximprint::quality::CRITERION_NAMES.len())
                .map(|c| masks.iter().filter(|&&m| m & (1 << c) != 0).count())
                .collect();
            print!(
                "{:<30} {:>4} {:>6} {:>5.2} {:>5} {:>5} {:>5} {:>5} {:>6.1} {:>6.3} {:>6.2} {:>8.3}",
                stem.chars().take(30).collect::<String>(),
                if core { "yes" } else { "no" },
                f.elements,
                f.tria_percent,
                f.fail_min_length,
                f.fail_max_edge,
                f.fail_angle,
                f.fail_any,
                f.irregular_percent,
                f.condition_number,
                out.stats.core_quads as f64 * face.element_size.powi(2) / area,
                fastest * 1e3
            );
            println!("  {per:?}");
        }
    }
}

#[inline(never)]
fn mesh_one(domain: &Domain, params: &MeshParams) -> MeshOutcome {
    mesh_domain(domain, params).expect("mesher failed")
}

fn write_svg(mesh: &Mesh, domain: &Domain, zoom: Option<&[f64]>, path: &str) {
    let masks = element_failures(mesh, &Thresholds::default());
    let frame: Vec<DVec2> = match zoom {
        Some(&[x0, y0, x1, y1]) => vec![DVec2::new(x0, y0), DVec2::new(x1, y1)],
        _ => domain.outer.clone(),
    };
    let mut c = SvgCanvas::fitting(frame.into_iter(), 1400.0);
    domain_mesh(&mut c, mesh, &domain.outer, &domain.inner, &masks);
    let _ = std::fs::write(path, c.finish());
}
