//! The command line as a user meets it: exit codes and one-line messages that name the file
//! and field, never a backtrace.

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_boximprint"))
}

fn data(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel)
}

fn scratch(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn run(args: &[&str]) -> (i32, String, String) {
    let out = bin().args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn check_reports_hole_fits() {
    let f = data("faces/synthetic/d_irregular.json");
    let (code, out, err) = run(&["check", f.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("11 hole(s)"), "{out}");
    assert!(
        out.contains("hole 10: 18 points") && out.contains("not circular"),
        "{out}"
    );
}

#[test]
fn bad_files_give_one_line_naming_the_field() {
    let cases = [
        (
            "truncated.json",
            r#"{"format": "boximprint-face/1", "element_size": 1, "outer": [[0,0],[1,0"#,
            "EOF",
        ),
        (
            "wrong_type.json",
            r#"{"format": "boximprint-face/1", "element_size": "big", "outer": []}"#,
            "element_size",
        ),
        (
            "missing.json",
            r#"{"format": "boximprint-face/1", "element_size": 1}"#,
            "outer",
        ),
        (
            "clockwise.json",
            r#"{"format": "boximprint-face/1", "element_size": 1, "outer": [[0,0],[0,1],[1,1],[1,0]]}"#,
            "clockwise",
        ),
        (
            "nan_size.json",
            r#"{"format": "boximprint-face/1", "element_size": -1, "outer": [[0,0],[1,0],[1,1]]}"#,
            "element size",
        ),
    ];
    for (name, text, needle) in cases {
        let p = scratch(name, text);
        for cmd in ["check", "mesh"] {
            let mut args = vec![cmd, p.to_str().unwrap()];
            if cmd == "mesh" {
                args.extend(["-o", "unused.json"]);
            }
            let (code, _, err) = run(&args);
            assert_eq!(code, 2, "{cmd} {name}: {err}");
            assert_eq!(err.trim_end().lines().count(), 1, "{cmd} {name}: {err}");
            assert!(
                err.contains(name) && err.contains(needle),
                "{cmd} {name}: {err}"
            );
            assert!(!err.contains("panicked"), "{err}");
        }
    }
    let (code, _, err) = run(&["check", "/no/such/face.json"]);
    assert_eq!(code, 2);
    assert!(err.contains("/no/such/face.json"), "{err}");
}

#[test]
fn quality_evaluates_a_mesh_written_by_another_tool() {
    // Only nodes, elements and element_size: the minimum a foreign mesh file carries, plus
    // a field of its own that must be ignored.
    let p = scratch(
        "foreign.json",
        r#"{"element_size": 1.0, "algo": "gmsh",
            "nodes": [[0,0],[1,0],[1,1],[0,1],[2,0],[2,1],[3,0.5]],
            "elements": [[0,1,2,3],[1,4,5,2],[4,6,5]]}"#,
    );
    let (code, out, err) = run(&["quality", p.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("min_length") && out.contains("condition number"),
        "{out}"
    );
    let (code, out, err) = run(&["quality", p.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["elements"], 3);
    assert_eq!(v["triangles"], 1);
    assert_eq!(v["inverted"], 0);
    assert!(v["criteria"]["tria_min_angle_deg"]["min"].as_f64().unwrap() > 20.0);

    let bad = scratch(
        "foreign_bad.json",
        r#"{"element_size": 1.0, "nodes": [[0,0]], "elements": [[0,1,2]]}"#,
    );
    let (code, _, err) = run(&["quality", bad.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("foreign_bad.json") && err.contains("element 0"),
        "{err}"
    );
}

#[test]
fn demo_writes_its_files_and_the_mesh_is_valid() {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("demo");
    let (code, stdout, err) = run(&["demo", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("condition number") && stdout.contains("hole 0"),
        "{stdout}"
    );
    let face =
        boximprint::io::face_json::read_face(&out.join("demo_curved_flange.face.json")).unwrap();
    assert_eq!(face, boximprint::demo::demo_face());
    let mesh =
        boximprint::io::mesh_json::read_mesh(&out.join("demo_curved_flange.mesh.json")).unwrap();
    let fm = boximprint::mesh_face(&face, &boximprint::Options::default()).unwrap();
    boximprint::mesh::check::check_mesh_with(&face, &mesh, &fm.imprint.hole_boundaries).unwrap();
    assert!(
        mesh == fm.mesh,
        "the demo's mesh file is not the library's mesh"
    );
    for ext in ["vtk", "svg"] {
        let p = out.join(format!("demo_curved_flange.{ext}"));
        assert!(
            std::fs::metadata(&p).unwrap().len() > 1000,
            "{}",
            p.display()
        );
    }
}

#[test]
fn field_draws_the_direction_and_prints_the_report() {
    let f = data("faces/synthetic/c_arcstrip.json");
    let svg = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("c_arcstrip.field.svg");
    let (code, out, err) = run(&["field", f.to_str().unwrap(), "--svg", svg.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // The arc strip has no single axis: its MOBB fails the area test.
    assert_eq!(v["method"], "cross_field");
    assert!(v["area_ratio"].as_f64().unwrap() > 2.2);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<polygon"));
}
