//! The whole pipeline over the example faces: per face, time per phase, the share of
//! imprinting and direction fields (paper Appendix II: 7.3 %; our goal under 3 %), elements
//! per second and the quality figures; then a body-in-white sized batch (1.5 million
//! elements of these faces on every core) with its wall time and peak memory.
//! Run: cargo bench --bench pipeline (under `cargo test`: the table only, small batch).

use boximprint::batch::mesh_faces;
use boximprint::io::face_json::{face_files, read_face};
use boximprint::{mesh_face, Face, Options};
use std::path::PathBuf;
use std::time::Instant;

fn faces() -> Vec<Face> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/faces");
    face_files(&[dir.join("synthetic"), dir.join("cad")])
        .expect("tests/data/faces")
        .iter()
        .map(|p| read_face(p).expect("an example face"))
        .collect()
}

/// Peak resident memory of this process (VmHWM), in MiB, where /proc tells.
fn peak_rss_mib() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let options = Options::default();
    let faces = faces();
    println!(
        "{:<28} {:>7} {:>6} {:>7} {:>7} {:>7} {:>8} {:>8} {:>8} {:>9} {:>7} {:>6}",
        "face",
        "elems",
        "tri%",
        "failed",
        "minlen",
        "maxedge",
        "dir ms",
        "impr ms",
        "mesh ms",
        "total ms",
        "share%",
        "cond"
    );
    let (mut total_s, mut share_s, mut elements) = (0.0, 0.0, 0usize);
    for f in &faces {
        let runs = if full { 3 } else { 1 };
        let mut best = None;
        for _ in 0..runs {
            let fm = mesh_face(f, &options).expect("the example faces mesh");
            if best
                .as_ref()
                .is_none_or(|b: &boximprint::FaceMesh| fm.timing.total_s < b.timing.total_s)
            {
                best = Some(fm);
            }
        }
        let fm = best.expect("one run");
        let t = fm.timing;
        let q = &fm.quality;
        let share = (t.direction_s + t.imprint_s) / t.total_s;
        total_s += t.total_s;
        share_s += t.direction_s + t.imprint_s;
        elements += q.elements;
        println!(
            "{:<28} {:>7} {:>6.2} {:>7} {:>7} {:>7} {:>8.2} {:>8.2} {:>8.2} {:>9.2} {:>7.2} {:>6.3}",
            f.name,
            q.elements,
            q.tria_percent,
            q.failed_elements,
            q.criteria.min_length.failed,
            q.criteria.max_edge.failed,
            t.direction_s * 1e3,
            t.imprint_s * 1e3,
            t.mesh_s * 1e3,
            t.total_s * 1e3,
            100.0 * share,
            q.condition_number.unwrap_or(f64::NAN)
        );
    }
    println!(
        "{:<28} {:>7} {:>64.2} {:>7.2}   {:.0} elements/s",
        "total",
        elements,
        total_s * 1e3,
        100.0 * share_s / total_s,
        elements as f64 / total_s
    );

    // The batch: copies of the example faces until 1.5 million elements.
    let target: usize = if full { 1_500_000 } else { 20_000 };
    let per_round = elements.max(1);
    let rounds = target.div_ceil(per_round);
    let batch: Vec<Face> = (0..rounds).flat_map(|_| faces.iter().cloned()).collect();
    let start = Instant::now();
    let results = mesh_faces(&batch, &options, None, &|_, _| true).expect("the batch runs");
    let wall = start.elapsed().as_secs_f64();
    let made: usize = results
        .iter()
        .map(|r| r.as_ref().map_or(0, |m| m.mesh.elements.len()))
        .sum();
    let failed = results.iter().filter(|r| r.is_err()).count();
    println!(
        "batch: {} faces, {made} elements, {failed} failed, {:.2} s wall on {} threads ({:.0} elements/s), peak memory {}",
        batch.len(),
        wall,
        rayon::current_num_threads(),
        made as f64 / wall,
        peak_rss_mib().map_or("unknown".to_string(), |m| format!("{m:.0} MiB"))
    );
}
