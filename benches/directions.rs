//! Cost of the two mesh-flow methods against outer-loop size and hole count.
//!
//! `cargo bench --bench directions` prints, for outer loops of 100 to 100 000 points, the
//! MOBB time (hull + rotating calipers; per point and per n log2 n, which stays flat when
//! the cost is O(n log n)) and the cross-field time (background mesh, frames, smoothing,
//! locator); then, on one face, the box-turning time for 1 to 1000 holes; then, on every
//! example face the cross field orients, its phases (background mesh, ground-truth frames,
//! smoothing) and the whole direction step against `mesh_face`'s total: the 5 %
//! budget.
//!
//! The faces are annulus sectors of width 20 Eg with points about Eg apart (the MOBB does
//! not fit them, so the auto method builds the cross field), and an ellipse whose every
//! point is on the hull (the calipers' worst case).

use boximprint::field::background::background_mesh;
use boximprint::field::frame::nodal_average;
use boximprint::field::smooth::screened_smooth;
use boximprint::field::{face_direction, face_direction_of_valid, CrossField};
use boximprint::geom::mobb::min_area_box;
use boximprint::io::face_json::{face_files, read_face};
use boximprint::{mesh_face, Face, Options};
use glam::DVec2;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Seconds per call: the best of several timed batches of at least 50 ms each.
fn time<T>(mut f: impl FnMut() -> T) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let mut calls = 0u32;
        let t0 = Instant::now();
        while t0.elapsed() < Duration::from_millis(50) || calls == 0 {
            black_box(f());
            calls += 1;
        }
        best = best.min(t0.elapsed().as_secs_f64() / calls as f64);
    }
    best
}

/// An annulus sector of width 20 (Eg = 1) over 270 degrees with about `n` boundary points.
fn band(n: usize) -> (Face, f64, f64) {
    let deg: f64 = 270.0;
    let t = deg.to_radians();
    let width = 20.0;
    let r1 = ((n as f64 - 2.0 * width) / t - width) / 2.0;
    let r1 = r1.max(5.0);
    let r2 = r1 + width;
    let mut v = Vec::new();
    let arc = |r: f64| ((r * t).ceil() as usize).max(3);
    let (n1, n2, nr) = (arc(r1), arc(r2), width as usize);
    for i in 0..n2 {
        v.push(r2 * DVec2::from_angle(t * i as f64 / n2 as f64));
    }
    let e = DVec2::from_angle(t);
    for i in 0..nr {
        v.push((r2 - width * i as f64 / nr as f64) * e);
    }
    for i in 0..n1 {
        v.push(r1 * DVec2::from_angle(t * (1.0 - i as f64 / n1 as f64)));
    }
    for i in 0..nr {
        v.push((r1 + width * i as f64 / nr as f64) * DVec2::X);
    }
    let mut f = Face::new(1.0);
    f.name = format!("band_{n}");
    f.outer = v;
    (f, r1, r2)
}

fn ellipse(n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / n as f64;
            DVec2::new(300.0 * a.cos(), 70.0 * a.sin())
        })
        .collect()
}

fn main() {
    // `cargo bench` passes --bench; under `cargo test` the benchmark checks itself on the
    // small sizes only.
    let full = std::env::args().any(|a| a == "--bench");
    let sizes: &[usize] = if full {
        &[100, 1_000, 10_000, 100_000]
    } else {
        &[100, 1_000]
    };
    let hole_counts: &[usize] = if full { &[1, 10, 100, 1000] } else { &[1, 10] };
    println!("# MOBB (hull + rotating calipers)");
    println!(
        "{:>8} {:>12} {:>12} {:>14} {:>12} {:>14}",
        "points", "band_us", "band_ns/pt", "ns/(n log2 n)", "ellipse_us", "ns/(n log2 n)"
    );
    for &n in sizes {
        let (f, _, _) = band(n);
        let m = f.outer.len() as f64;
        let tb = time(|| min_area_box(&f.outer));
        let el = ellipse(n);
        let te = time(|| min_area_box(&el));
        let nl = |k: f64| k * k.log2();
        println!(
            "{:>8} {:>12.1} {:>12.1} {:>14.2} {:>12.1} {:>14.2}",
            f.outer.len(),
            tb * 1e6,
            tb * 1e9 / m,
            tb * 1e9 / nl(m),
            te * 1e6,
            te * 1e9 / nl(n as f64)
        );
    }

    println!();
    println!("# Cross field (background mesh + frames + smoothing + locator), Eg = 1");
    println!(
        "{:>8} {:>10} {:>10} {:>8} {:>10} {:>10} {:>12} {:>12}",
        "points",
        "bg_nodes",
        "bg_elems",
        "sweeps",
        "bg_ms",
        "field_ms",
        "us/bg_elem",
        "auto_dir_ms"
    );
    for &n in sizes {
        let (f, _, _) = band(n);
        let field = CrossField::build(&f.outer, f.element_size).expect("band field");
        let tm = time(|| background_mesh(&f.outer, f.element_size).unwrap());
        let tf = time(|| CrossField::build(&f.outer, f.element_size).unwrap());
        let opts = Options::default();
        let td = time(|| face_direction(&f, &opts).unwrap());
        println!(
            "{:>8} {:>10} {:>10} {:>8} {:>10.2} {:>10.2} {:>12.2} {:>12.2}",
            f.outer.len(),
            field.mesh.nodes.len(),
            field.mesh.elements.len(),
            field.sweeps,
            tm * 1e3,
            tf * 1e3,
            tf * 1e6 / field.mesh.elements.len() as f64,
            td * 1e3
        );
    }

    println!();
    println!("# Box turning against hole count (band of ~10 000 points, auto method)");
    println!(
        "{:>6} {:>14} {:>14} {:>12}",
        "holes", "direction_ms", "boxes_us", "us/box"
    );
    for &holes in hole_counts {
        let (mut f, r1, r2) = band(10_000);
        let rm = 0.5 * (r1 + r2);
        let centers: Vec<DVec2> = (0..holes)
            .map(|k| rm * DVec2::from_angle(4.6 * (k as f64 + 0.5) / holes as f64))
            .collect();
        f.holes = centers
            .iter()
            .map(|c| {
                (0..8)
                    .map(|i| *c + 2.0 * DVec2::from_angle(i as f64 * std::f64::consts::TAU / 8.0))
                    .collect()
            })
            .collect();
        let opts = Options::default();
        let d = face_direction(&f, &opts).expect("band direction");
        let td = time(|| face_direction(&f, &opts).unwrap());
        let tb = time(|| {
            centers
                .iter()
                .map(|c| d.box_angle(*c, 4.0).angle_deg)
                .sum::<f64>()
        });
        println!(
            "{:>6} {:>14.2} {:>14.1} {:>12.2}",
            holes,
            td * 1e3,
            tb * 1e6,
            tb * 1e6 / holes as f64
        );
    }
    println!();
    example_face_budget(full);
}

/// Every example face of tests/data/faces, in sorted order.
fn example_faces() -> Vec<Face> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/faces");
    face_files(&[dir.join("synthetic"), dir.join("cad")])
        .expect("tests/data/faces")
        .iter()
        .map(|p| read_face(p).expect("an example face"))
        .collect()
}

/// The cross field's phases and its share of the whole meshing time, on every example face
/// whose direction the cross field decides (auto method).
fn example_face_budget(full: bool) {
    println!("# The 5 % budget: cross field (all of steps 1-5 and the locator) against mesh_face");
    println!(
        "{:<28} {:>6} {:>6} {:>6} {:>7} {:>7} {:>7} {:>7} {:>7} {:>9} {:>7}",
        "face",
        "nodes",
        "elems",
        "tri%",
        "bg_ms",
        "gt_ms",
        "sm_ms",
        "sweeps",
        "dir_ms",
        "total_ms",
        "share%"
    );
    let opts = Options::default();
    for f in example_faces() {
        let d = face_direction(&f, &opts).expect("an example face's direction");
        let Some(field) = d.field() else { continue };
        let bg = time(|| background_mesh(&f.outer, f.element_size).unwrap());
        let b = background_mesh(&f.outer, f.element_size).expect("a background mesh");
        let mesh = &field.mesh;
        let gt = time(|| nodal_average(mesh, &b.frames));
        let data = nodal_average(mesh, &b.frames);
        let mut fixed = vec![false; mesh.nodes.len()];
        for &k in &mesh.outer_nodes {
            fixed[k as usize] = true;
        }
        let sm = time(|| screened_smooth(mesh, &data, &fixed));
        // The pipeline's direction step: the face is validated before it.
        let valid = f
            .validate(opts.circle_tolerance)
            .expect("a valid example face");
        let dir = time(|| face_direction_of_valid(&f, &valid, &opts).unwrap());
        // The pipeline's own figure: best of a few whole runs.
        let runs = if full { 5 } else { 1 };
        let total = (0..runs)
            .map(|_| {
                mesh_face(&f, &opts)
                    .expect("the example faces mesh")
                    .timing
                    .total_s
            })
            .fold(f64::INFINITY, f64::min);
        println!(
            "{:<28} {:>6} {:>6} {:>6.1} {:>7.3} {:>7.3} {:>7.3} {:>7} {:>7.3} {:>9.2} {:>7.2}",
            f.name,
            mesh.nodes.len(),
            mesh.elements.len(),
            100.0 * mesh.triangle_count() as f64 / mesh.elements.len() as f64,
            bg * 1e3,
            gt * 1e3,
            sm * 1e3,
            field.sweeps,
            dir * 1e3,
            total * 1e3,
            100.0 * dir / total
        );
    }
}
