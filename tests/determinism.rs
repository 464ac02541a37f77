//! Determinism (issue 8): the same face gives the same mesh file byte for byte, whether it
//! is meshed first (cold caches) or again (warm), alone or in a batch, and whatever the
//! number of worker threads. Only the `timing` object, seconds on a clock, may differ.

use boximprint::io::face_json::read_face;
use boximprint::io::mesh_json::mesh_to_json;
use boximprint::{mesh_face, Options};
use std::path::{Path, PathBuf};
use std::process::Command;

fn faces_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/faces/synthetic")
}

fn face_files() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(faces_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    v.sort();
    v
}

/// The file with its `timing` object (flat: no braces inside) cut out.
fn without_timing(text: &str) -> String {
    let Some(start) = text.find("\"timing\"") else {
        return text.to_string();
    };
    let close = start + text[start..].find('}').expect("timing object closes");
    format!("{}{}", &text[..start], &text[close + 1..])
}

fn mesh_file(path: &Path) -> String {
    let face = read_face(path).unwrap();
    let fm = mesh_face(&face, &Options::default()).unwrap();
    without_timing(&mesh_to_json(&fm.mesh, fm.report_fields()).unwrap())
}

#[test]
fn timing_is_the_only_part_cut() {
    let t = r#"{"a": 1, "timing": {"total_s": 0.5, "mesh_s": 0.25}, "b": [2]}"#;
    assert_eq!(without_timing(t), r#"{"a": 1, , "b": [2]}"#);
}

#[test]
fn mesh_files_are_byte_identical_across_runs_and_batches() {
    let files = face_files();
    assert!(files.len() >= 4);
    let first: Vec<String> = files.iter().map(|p| mesh_file(p)).collect();
    // Again in reverse order, so every cache is warm and filled in another order.
    for (p, want) in files.iter().zip(&first).rev() {
        assert!(mesh_file(p) == *want, "{}: second run differs", p.display());
    }
    // In a batch on 3 threads.
    let faces: Vec<_> = files.iter().map(|p| read_face(p).unwrap()).collect();
    let got =
        boximprint::batch::mesh_faces(&faces, &Options::default(), Some(3), &|_, _| true).unwrap();
    for ((p, want), r) in files.iter().zip(&first).zip(got) {
        let fm = r.unwrap();
        let text = without_timing(&mesh_to_json(&fm.mesh, fm.report_fields()).unwrap());
        assert!(text == *want, "{}: batch result differs", p.display());
    }
}

fn mesh_folder(threads: usize, out: &Path) {
    let _ = std::fs::remove_dir_all(out);
    let status = Command::new(env!("CARGO_BIN_EXE_boximprint"))
        .arg("mesh")
        .arg(faces_dir())
        .arg("-o")
        .arg(out)
        .arg("--vtk")
        .arg(out.join("vtk"))
        .args(["--threads", &threads.to_string()])
        .status()
        .unwrap();
    assert!(
        status.success(),
        "boximprint mesh --threads {threads} failed"
    );
}

/// Every file under `dir`, relative name and content, sorted by name.
fn files_under(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
                out.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn the_command_line_writes_the_same_files_on_one_and_two_threads() {
    let base = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("determinism");
    let (one, two) = (base.join("threads1"), base.join("threads2"));
    mesh_folder(1, &one);
    mesh_folder(2, &two);
    let (a, b) = (files_under(&one), files_under(&two));
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b));
    assert_eq!(
        a.len(),
        2 * face_files().len(),
        "a mesh file and a VTK file per face"
    );
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        let (x, y) = (String::from_utf8_lossy(x), String::from_utf8_lossy(y));
        assert!(
            without_timing(&x) == without_timing(&y),
            "{name} differs between --threads 1 and --threads 2"
        );
    }
}
