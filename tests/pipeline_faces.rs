//! The whole pipeline on every example face: a valid mesh (the shared invariant checker,
//! with the washer holes allowed on their circles), the same mesh bit for bit on a second
//! run, hole reports for every hole, and a mesh file that reads back.

use boximprint::imprint::HoleStatus;
use boximprint::io::face_json::read_face;
use boximprint::io::mesh_json::{mesh_to_json, parse_mesh};
use boximprint::mesh::check::check_mesh_with;
use boximprint::{mesh_face, Options};
use std::path::PathBuf;

fn face_paths() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/faces");
    let mut out = Vec::new();
    for sub in ["synthetic", "cad"] {
        let mut paths: Vec<_> = std::fs::read_dir(dir.join(sub))
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        paths.sort();
        out.extend(paths);
    }
    out
}

#[test]
fn every_example_face_meshes_validly_and_deterministically() {
    let options = Options::default();
    for path in face_paths() {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let face = read_face(&path).unwrap();
        let a = mesh_face(&face, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
        check_mesh_with(&face, &a.mesh, &a.imprint.hole_boundaries)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(a.holes.len(), face.holes.len(), "{name}");
        for h in &a.holes {
            match h.status {
                HoleStatus::Imprinted => assert!(h.box_.is_some() && h.template.is_some()),
                HoleStatus::RingOnly | HoleStatus::NotImprinted => {
                    assert!(h.reason.is_some(), "{name} hole {}", h.hole)
                }
                HoleStatus::NotWasher => {}
            }
        }
        assert_eq!(a.mesh.element_zone.len(), a.mesh.elements.len());
        assert_eq!(a.quality.inverted, 0, "{name}");
        let b = mesh_face(&face, &options).unwrap();
        assert!(a.mesh == b.mesh, "{name}: a second run gave another mesh");
        let text = mesh_to_json(&a.mesh, a.report_fields()).unwrap();
        let back = parse_mesh(&text).unwrap();
        let moved =
            back.nodes.iter().zip(&a.mesh.nodes).position(|(p, q)| {
                p.x.to_bits() != q.x.to_bits() || p.y.to_bits() != q.y.to_bits()
            });
        assert_eq!(moved, None, "{name}: a node changed through the mesh file");
        assert!(
            back.elements == a.mesh.elements,
            "{name}: elements changed through the mesh file"
        );
    }
}
