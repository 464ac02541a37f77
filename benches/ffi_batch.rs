//! What the C API costs on a batch: the example faces, repeated to about 300 000 elements,
//! meshed by the Rust batch (`batch::mesh_faces`), by `bxi_mesh_faces` (2D, and with a
//! surface callback on every face), and one by one with `bxi_mesh_face`; elements per
//! second for each. The C path adds the handle registry and the copy of each face, the
//! callback one C call per node.
//! Run: cargo bench --bench ffi_batch (under `cargo test`: four faces, once).

use boximprint::batch::mesh_faces;
use boximprint::ffi::batch::bxi_mesh_faces;
use boximprint::ffi::face::{
    bxi_face, bxi_face_add_hole, bxi_face_add_washer_control, bxi_face_free, bxi_face_new,
    bxi_face_set_crash_direction, bxi_face_set_outer_loop,
};
use boximprint::ffi::mesh::{bxi_mesh, bxi_mesh_element_count, bxi_mesh_face, bxi_mesh_free};
use boximprint::ffi::status::bxi_status;
use boximprint::ffi::surface::{bxi_face_set_surface_callback, bxi_face_set_surface_mesh};
use boximprint::io::face_json::{face_files, read_face};
use boximprint::{Face, Options};
use std::ffi::{c_int, c_void};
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

fn ok(s: bxi_status) {
    assert_eq!(s, bxi_status::Ok);
}

/// The face as a C host would build it.
fn handle_of(f: &Face) -> *mut bxi_face {
    let flat = |pts: &[glam::DVec2]| pts.iter().flat_map(|p| [p.x, p.y]).collect::<Vec<_>>();
    let mut h = std::ptr::null_mut();
    ok(bxi_face_new(f.element_size, &mut h));
    let outer = flat(&f.outer);
    ok(bxi_face_set_outer_loop(h, outer.as_ptr(), f.outer.len()));
    for hole in &f.holes {
        let uv = flat(hole);
        let mut index = 0;
        ok(bxi_face_add_hole(h, uv.as_ptr(), hole.len(), &mut index));
    }
    for c in &f.washer_controls {
        ok(bxi_face_add_washer_control(
            h,
            c.radius_min,
            c.radius_max,
            c.elements,
            c.layers,
            c.thickness,
        ));
    }
    if let Some(d) = f.crash_direction {
        ok(bxi_face_set_crash_direction(h, d.x, d.y));
    }
    if let Some(s) = &f.surface {
        let uv = flat(&s.uv);
        let xyz: Vec<f64> = s.xyz.iter().flat_map(|p| p.to_array()).collect();
        let tri: Vec<u32> = s.triangles.iter().flatten().copied().collect();
        ok(bxi_face_set_surface_mesh(
            h,
            uv.as_ptr(),
            xyz.as_ptr(),
            s.uv.len(),
            tri.as_ptr(),
            s.triangles.len(),
        ));
    }
    h
}

/// A host map: the plane lifted onto a gentle bend.
unsafe extern "C" fn bend(_: *mut c_void, u: f64, v: f64, xyz: *mut f64) -> c_int {
    let p = [u, v, 1e-3 * u * u];
    // SAFETY: the library passes room for three doubles.
    unsafe { std::ptr::copy_nonoverlapping(p.as_ptr(), xyz, 3) };
    0
}

/// Meshes through `bxi_mesh_faces`; returns the elements and frees the meshes.
fn c_batch(handles: &[*const bxi_face]) -> usize {
    let n = handles.len();
    let mut meshes: Vec<*mut bxi_mesh> = vec![std::ptr::null_mut(); n];
    let mut statuses = vec![bxi_status::Ok; n];
    let s = bxi_mesh_faces(
        handles.as_ptr(),
        n,
        std::ptr::null(),
        0,
        None,
        std::ptr::null_mut(),
        meshes.as_mut_ptr(),
        statuses.as_mut_ptr(),
    );
    assert!(matches!(s, bxi_status::Ok | bxi_status::SomeFacesFailed));
    let elements = meshes.iter().map(|&m| bxi_mesh_element_count(m)).sum();
    for m in meshes {
        bxi_mesh_free(m);
    }
    elements
}

fn report(what: &str, elements: usize, seconds: f64) {
    println!(
        "{what:<40} {elements:>9} elements {:>8.3} s {:>10.0} elements/s",
        seconds,
        elements as f64 / seconds
    );
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let options = Options::default();
    let mut base = faces();
    let copies = if full {
        let per_copy: usize = base
            .iter()
            .filter_map(|f| boximprint::mesh_face(f, &options).ok())
            .map(|m| m.mesh.elements.len())
            .sum();
        (300_000 / per_copy.max(1)).max(1)
    } else {
        // Under `cargo test` a few faces show every path runs and agrees, cheaply.
        base.truncate(4);
        1
    };
    let all: Vec<Face> = (0..copies).flat_map(|_| base.iter().cloned()).collect();
    println!(
        "{} faces ({} copies of {}), {} cores",
        all.len(),
        copies,
        base.len(),
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );

    let t = Instant::now();
    let rust = mesh_faces(&all, &options, None, &|_, _| true).expect("the batch runs");
    let rust_elements: usize = rust
        .iter()
        .filter_map(|r| r.as_ref().ok())
        .map(|m| m.mesh.elements.len())
        .sum();
    report(
        "batch::mesh_faces (Rust)",
        rust_elements,
        t.elapsed().as_secs_f64(),
    );
    drop(rust);

    let handles: Vec<*mut bxi_face> = all.iter().map(handle_of).collect();
    let consts: Vec<*const bxi_face> = handles.iter().map(|&h| h.cast_const()).collect();
    let t = Instant::now();
    let c = c_batch(&consts);
    report(
        "bxi_mesh_faces, 0 = all cores",
        c,
        t.elapsed().as_secs_f64(),
    );
    assert_eq!(
        c, rust_elements,
        "the C batch must mesh what the Rust one does"
    );

    let t = Instant::now();
    let mut one = 0;
    for &h in &consts {
        let mut m = std::ptr::null_mut();
        if bxi_mesh_face(h, std::ptr::null(), &mut m) == bxi_status::Ok {
            one += bxi_mesh_element_count(m);
            bxi_mesh_free(m);
        }
    }
    report(
        "bxi_mesh_face one by one (1 thread)",
        one,
        t.elapsed().as_secs_f64(),
    );
    assert_eq!(one, c);

    for &h in &handles {
        ok(bxi_face_set_surface_callback(
            h,
            Some(bend),
            std::ptr::null_mut(),
        ));
    }
    let t = Instant::now();
    let c3 = c_batch(&consts);
    report(
        "bxi_mesh_faces with a surface callback",
        c3,
        t.elapsed().as_secs_f64(),
    );
    for h in handles {
        bxi_face_free(h);
    }
}
