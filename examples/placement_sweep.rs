//! Meshes the named example faces with every placement of a sweep (row depth 0.8-1.3 x
//! row gap 0.5-0.8 x boundary gap 0.5-0.8 Eg, 96 placements, variants and patches off) and prints the
//! mesher's own mesh and the best placements that would be kept against it: fewer
//! triangles, no failure group worse, no more touching triangles, a condition number no
//! lower (the rules of mesh::variants). A second tier of four such placements, one win
//! each, was measured and dropped: +79 % mesher instructions for 10 triangles over the 32
//! faces, and a choice fitted to those faces.
//!
//!   cargo run --release --example placement_sweep -- NAME...

#[path = "../tests/common/face_json.rs"]
mod face_json;
#[allow(dead_code)]
#[path = "../tests/common/mesh_figures.rs"]
mod mesh_figures;

use boximprint::mesh::check::check_mesh;
use boximprint::mesh::{mesh_domain, Domain};

fn main() {
    let wanted: Vec<String> = std::env::args().skip(1).collect();
    for path in face_json::example_faces() {
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        if !wanted.iter().any(|w| stem.contains(w.as_str())) {
            continue;
        }
        let face = face_json::read_face(&path).expect("bad face file");
        let domain = Domain::from_face(&face);
        let base = face_json::bench_params(&face);
        let first = mesh_domain(&domain, &base).expect("mesher failed");
        let f0 = mesh_figures::figures(&first.mesh, &|_| 0.0);
        println!(
            "{stem}: {} triangles of {}, failing {} / {} / {} / {}, cond {:.3}",
            f0.triangles,
            f0.elements,
            f0.fail_any,
            f0.fail_min_length,
            f0.fail_max_edge,
            f0.fail_angle,
            f0.condition_number
        );
        let mut kept = Vec::new();
        for rd in [0.8, 0.9, 1.0, 1.1, 1.2, 1.3] {
            for rg in [0.5, 0.6, 0.7, 0.8] {
                for bg in [0.5, 0.6, 0.7, 0.8] {
                    let mut p = base;
                    p.row_depth = rd;
                    p.row_gap = rg;
                    p.boundary_gap = bg;
                    p.row_variants = false;
                    let out = mesh_domain(&domain, &p).expect("mesher failed");
                    check_mesh(&face, &out.mesh).expect("invalid mesh");
                    let f = mesh_figures::figures(&out.mesh, &|_| 0.0);
                    if f.triangles < f0.triangles
                        && f.fail_any <= f0.fail_any
                        && f.fail_min_length <= f0.fail_min_length
                        && f.fail_max_edge <= f0.fail_max_edge
                        && f.fail_angle <= f0.fail_angle
                        && f.touching_triangles <= f0.touching_triangles
                        && f.condition_number >= f0.condition_number
                    {
                        kept.push((f.triangles, f.fail_any, rd, rg, bg, f.condition_number));
                    }
                }
            }
        }
        kept.sort_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)).then(b.5.total_cmp(&a.5)));
        for (t, any, rd, rg, bg, c) in kept.iter().take(8) {
            println!("  {t} triangles, failing {any}, cond {c:.3}: row depth {rd}, row gap {rg}, boundary gap {bg}");
        }
    }
}
