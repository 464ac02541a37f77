//! Irregular interior nodes per example face, meshed as the mesher bench meshes it (once,
//! no timing): counts by valence, the figures a valence change must not make worse, the
//! valence cleanup's own counts, and a picture with every irregular interior node marked
//! (valence 3 red, 5 green, 6 and more black) in target/irregular-svg/<face>.svg: the
//! driver for looking at the defects the cleanup leaves.
//!
//!   cargo run --release --example irregular_faces [-- NAME...]
//!   BXI_FACES=DIR ...                                       the face files in DIR instead

#[path = "../tests/common/face_json.rs"]
mod face_json;
#[allow(dead_code)]
#[path = "../tests/common/mesh_figures.rs"]
mod mesh_figures;

use boximprint::io::picture::domain_mesh;
use boximprint::io::svg::{Style, SvgCanvas};
use boximprint::mesh::check::check_mesh;
use boximprint::mesh::{edge_valences, mesh_domain, Domain, Mesh};
use boximprint::quality::{element_failures, Thresholds};
use glam::DVec2;
use std::path::Path;

/// Edge valence of every node and whether it lies on a mesh boundary edge.
fn valences(mesh: &Mesh) -> (Vec<u32>, Vec<bool>) {
    edge_valences(mesh.nodes.len(), &mesh.elements)
}

fn main() {
    let wanted: Vec<String> = std::env::args().skip(1).collect();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/irregular-svg");
    let _ = std::fs::create_dir_all(&dir);
    println!(
        "{:<30} {:>6} {:>4} {:>4} {:>4} {:>5} {:>5} {:>5} {:>5} {:>5} {:>4} {:>4} {:>4} {:>5}",
        "face",
        "elems",
        "tri",
        "minL",
        "maxE",
        "angle",
        "any",
        "cond",
        "irr%",
        "inner",
        "v3",
        "v5",
        "v6+",
        "ops"
    );
    let mut total = [0usize; 4];
    for (stem, path) in face_json::chosen_faces(&wanted) {
        let face = face_json::read_face(&path).expect("bad face file");
        let params = face_json::bench_params(&face);
        let domain = Domain::from_face(&face);
        let out = mesh_domain(&domain, &params).expect("mesher failed");
        let mesh = &out.mesh;
        if let Err(d) = check_mesh(&face, mesh) {
            println!("{stem:<30} INVALID MESH: {d}");
            continue;
        }
        let f = mesh_figures::figures(mesh, &|_| 0.0);
        let (valence, boundary) = valences(mesh);
        let inner: Vec<usize> = (0..mesh.nodes.len())
            .filter(|&k| !boundary[k] && valence[k] > 0)
            .collect();
        let count =
            |pred: &dyn Fn(u32) -> bool| inner.iter().filter(|&&k| pred(valence[k])).count();
        let (v3, v5, v6) = (count(&|v| v <= 3), count(&|v| v == 5), count(&|v| v >= 6));
        let v = &out.stats.valence;
        if std::env::var("BXI_STATS").is_ok() {
            println!("{:?}", out.stats);
            for e in 0..mesh.elements.len() {
                if mesh.elements[e][3] == boximprint::mesh::NO_NODE {
                    let c = mesh.element_uv(e).sum::<DVec2>() / 3.0;
                    println!("tri at {c:?}");
                }
            }
        }
        println!(
            "{:<30} {:>6} {:>4} {:>4} {:>4} {:>5} {:>5} {:>5.3} {:>5.1} {:>5} {:>4} {:>4} {:>4} {:>5}",
            stem.chars().take(30).collect::<String>(),
            f.elements,
            f.triangles,
            f.fail_min_length,
            f.fail_max_edge,
            f.fail_angle,
            f.fail_any,
            f.condition_number,
            f.irregular_percent,
            inner.len(),
            v3,
            v5,
            v6,
            format!("{}/{}/{}", v.collapses, v.rotations, v.lookaheads)
        );
        total[0] += inner.len();
        total[1] += v3;
        total[2] += v5;
        total[3] += v6;

        let masks = element_failures(mesh, &Thresholds::default());
        // BXI_WINDOW=u0,v0,u1,v1 draws only that window of the face, larger.
        let window: Option<Vec<f64>> = std::env::var("BXI_WINDOW")
            .ok()
            .map(|w| w.split(',').filter_map(|x| x.parse().ok()).collect());
        let mut c = match window.as_deref() {
            Some([u0, v0, u1, v1]) => {
                SvgCanvas::new(DVec2::new(*u0, *v0), DVec2::new(*u1, *v1), 900.0)
            }
            _ => SvgCanvas::fitting(domain.outer.iter().copied(), 1400.0),
        };
        domain_mesh(&mut c, mesh, &domain.outer, &domain.inner, &masks);
        for &k in &inner {
            let fill = match valence[k] {
                4 => continue,
                0..=3 => "#d62728",
                5 => "#2ca02c",
                _ => "#000000",
            };
            c.dot(mesh.nodes[k], 4.0, Style::filled(fill, fill, 0.5));
        }
        let _ = std::fs::write(dir.join(format!("{stem}.svg")), c.finish());
    }
    println!(
        "# interior nodes {}, valence <= 3: {}, 5: {}, >= 6: {}; pictures in {}",
        total[0],
        total[1],
        total[2],
        total[3],
        dir.display()
    );
}
