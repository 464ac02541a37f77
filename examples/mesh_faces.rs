//! Meshes example faces with the residual mesher, as the mesher bench does but once each
//! and without timing, and prints per face the figures smoothing steers by plus a hash of
//! the mesh: the driver for instruction counts (`valgrind --tool=callgrind`), where the
//! shared machine's clock is too noisy, and for checking that a change is neutral bit for
//! bit.
//!
//!   cargo run --release --example mesh_faces                 every example face
//!   cargo run --release --example mesh_faces -- NAME...      faces whose name contains NAME
//!   cargo run --release --example mesh_faces -- --repeat 20  plus the fastest of 20 runs
//!   BXI_FACES=DIR ...                                       the face files in DIR instead

#[path = "../tests/common/face_json.rs"]
mod face_json;
#[allow(dead_code)]
#[path = "../tests/common/mesh_figures.rs"]
mod mesh_figures;

use boximprint::mesh::check::check_mesh;
use boximprint::mesh::{mesh_domain, Domain, Mesh, MeshParams};
use std::hash::{Hash, Hasher};

/// A hash of every node coordinate bit and every element.
fn mesh_hash(m: &Mesh) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for p in &m.nodes {
        p.x.to_bits().hash(&mut h);
        p.y.to_bits().hash(&mut h);
    }
    m.elements.hash(&mut h);
    h.finish()
}

fn main() {
    let mut wanted: Vec<String> = std::env::args().skip(1).collect();
    // `--repeat N`: also time N more runs per face and print the fastest.
    let mut repeat = 0usize;
    if let Some(i) = wanted.iter().position(|a| a == "--repeat") {
        repeat = wanted.get(i + 1).and_then(|n| n.parse().ok()).unwrap_or(20);
        wanted.drain(i..(i + 2).min(wanted.len()));
    }
    let mut total_ms = 0.0;
    let mut total = [0usize; 7];
    println!(
        "{:<30} {:>6} {:>5} {:>5} {:>5} {:>5} {:>5} {:>5} {:>16}",
        "face", "elems", "tri", "minL", "maxE", "angle", "any", "avoid", "hash"
    );
    for (stem, path) in face_json::chosen_faces(&wanted) {
        let face = face_json::read_face(&path).expect("bad face file");
        let params = face_json::bench_params(&face);
        let domain = Domain::from_face(&face);
        let out = mesh_one(&domain, &params);
        // The fastest of `repeat` further runs: on a shared machine the least disturbed.
        let fastest = (0..repeat)
            .map(|_| mesh_one(&domain, &params).times.total_s)
            .fold(f64::INFINITY, f64::min);
        if let Err(d) = check_mesh(&face, &out.mesh) {
            println!("{stem:<30} INVALID MESH: {d}");
            continue;
        }
        let f = mesh_figures::figures(&out.mesh, &|_| 0.0);
        let row = [
            f.elements,
            f.triangles,
            f.fail_min_length,
            f.fail_max_edge,
            f.fail_angle,
            f.fail_any,
            out.stats.min_length.avoidable(),
        ];
        print!("{:<30}", stem.chars().take(30).collect::<String>());
        print_counts(&row);
        print!(" {:016x}", mesh_hash(&out.mesh));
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
    print_counts(&total);
    if repeat > 0 {
        print!(" {:>16} {total_ms:8.3} ms", "");
    }
    println!();
}

/// One meshing, never inlined: the function to count instructions in
/// (`valgrind --tool=callgrind --toggle-collect=mesh_faces::mesh_one`). Toggling on
/// `mesh_domain` itself misses the zones of a Cartesian-core face, which the core meshes
/// through a nested `mesh_domain` call (callgrind toggles off again on the nested entry).
#[inline(never)]
fn mesh_one(domain: &Domain, params: &MeshParams) -> boximprint::mesh::MeshOutcome {
    mesh_domain(domain, params).expect("mesher failed")
}

fn print_counts(c: &[usize; 7]) {
    print!(" {:>6}", c[0]);
    for x in &c[1..] {
        print!(" {x:>5}");
    }
}
