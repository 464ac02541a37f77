//! The decks crash solvers load, read back by parsers that are not ours (meshio for VTK
//! and Nastran; tests/read_decks.py for LS-DYNA keyword). Needs python3 with meshio
//! (`pip install meshio`; .ci/run installs it).

use std::path::PathBuf;
use std::process::Command;

#[test]
fn vtk_nastran_and_lsdyna_decks_read_back_with_independent_parsers() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("decks");
    std::fs::create_dir_all(&dir).unwrap();
    let face = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/faces/synthetic/d_irregular.json");
    let p = |ext: &str| dir.join(format!("d_irregular.{ext}"));
    let out = Command::new(env!("CARGO_BIN_EXE_boximprint"))
        .arg("mesh")
        .arg(&face)
        .arg("-o")
        .arg(p("mesh.json"))
        .arg("--vtk")
        .arg(p("vtk"))
        .arg("--nastran")
        .arg(p("nas"))
        .arg("--dyna")
        .arg(p("k"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/read_decks.py");
    let check = Command::new("python3")
        .arg(script)
        .args([p("mesh.json"), p("vtk"), p("nas"), p("k")])
        .output()
        .expect("python3 is needed to read the decks back (with meshio: pip install meshio)");
    assert!(
        check.status.success(),
        "{}{}",
        String::from_utf8_lossy(&check.stdout),
        String::from_utf8_lossy(&check.stderr)
    );
}
