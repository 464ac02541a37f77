//! Meshes every example face once through the whole pipeline (`pipeline::mesh_face`:
//! validation, direction, imprint, templates, the residual mesher, assembly, zone-border
//! smoothing, the invariant check, the quality report) and prints per face the report's
//! failure counts and a hash of the mesh: the pipeline's driver for instruction counts
//! (`valgrind --tool=callgrind`), where the shared machine's clock is too noisy, and for
//! checking that a change is neutral bit for bit. `examples/mesh_faces.rs` is the same for
//! the residual mesher alone.
//!
//!   cargo run --release --example pipeline_faces                 every example face
//!   cargo run --release --example pipeline_faces -- NAME...      faces whose name contains NAME
//!   cargo run --release --example pipeline_faces -- --repeat 20  plus the fastest of 20 runs

use boximprint::io::face_json::{face_files, read_face};
use boximprint::mesh::Mesh;
use boximprint::{mesh_face, Options};
use std::hash::{Hash, Hasher};
use std::path::Path;

/// A hash of every node coordinate bit, every element and every element's zone.
fn mesh_hash(m: &Mesh) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for p in &m.nodes {
        p.x.to_bits().hash(&mut h);
        p.y.to_bits().hash(&mut h);
    }
    m.elements.hash(&mut h);
    m.element_zone.hash(&mut h);
    h.finish()
}

fn main() {
    let mut wanted: Vec<String> = std::env::args().skip(1).collect();
    let mut repeat = 0usize;
    if let Some(i) = wanted.iter().position(|a| a == "--repeat") {
        repeat = wanted.get(i + 1).and_then(|n| n.parse().ok()).unwrap_or(20);
        wanted.drain(i..(i + 2).min(wanted.len()));
    }
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/faces");
    let files = face_files(&[dir.join("synthetic"), dir.join("cad")]).expect("tests/data/faces");
    let options = Options::default();
    println!(
        "{:<30} {:>6} {:>5} {:>5} {:>5} {:>5} {:>6} {:>16}",
        "face", "elems", "tri", "minL", "maxE", "fail", "cond", "hash"
    );
    let mut total = [0usize; 5];
    let mut total_ms = 0.0;
    for path in files {
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        if !wanted.is_empty() && !wanted.iter().any(|w| stem.contains(w.as_str())) {
            continue;
        }
        let face = read_face(&path).expect("bad face file");
        // mesh_face refuses any mesh the invariant checker rejects: a mesh here is valid.
        let fm = match mesh_face(&face, &options) {
            Ok(fm) => fm,
            Err(e) => {
                println!("{stem:<30} FAILED: {e}");
                continue;
            }
        };
        let fastest = (0..repeat)
            .map(|_| {
                mesh_face(&face, &options)
                    .expect("meshed once already")
                    .timing
                    .total_s
            })
            .fold(f64::INFINITY, f64::min);
        let q = &fm.quality;
        let row = [
            q.elements,
            q.triangles,
            q.criteria.min_length.failed,
            q.criteria.max_edge.failed,
            q.failed_elements,
        ];
        print!("{:<30}", stem.chars().take(30).collect::<String>());
        for x in row {
            print!(" {x:>5}");
        }
        print!(
            " {:>6.3} {:016x}",
            q.condition_number.unwrap_or(f64::NAN),
            mesh_hash(&fm.mesh)
        );
        if repeat > 0 {
            print!(" {:8.3} ms", fastest * 1e3);
            total_ms += fastest * 1e3;
        }
        println!();
        for (t, x) in total.iter_mut().zip(row) {
            *t += x;
        }
    }
    print!("{:<30}", "total");
    for x in total {
        print!(" {x:>5}");
    }
    if repeat > 0 {
        print!(" {:>23} {total_ms:8.3} ms", "");
    }
    println!();
}
