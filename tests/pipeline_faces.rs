//! The whole pipeline on every example face: a valid mesh (the shared invariant checker,
//! with the washer holes allowed on their circles), the same mesh bit for bit on a second
//! run, hole reports for every hole, and a mesh file that reads back.

use boximprint::imprint::HoleStatus;
use boximprint::io::face_json::{face_files, read_face};
use boximprint::io::mesh_json::{mesh_to_json, parse_mesh};
use boximprint::mesh::check::check_mesh_with;
use boximprint::{mesh_face, Options};
use std::path::PathBuf;

fn face_paths() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/faces");
    face_files(&[dir.join("synthetic"), dir.join("cad")]).unwrap()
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

#[test]
fn a_face_on_a_curved_surface_gets_3d_nodes_and_3d_quality() {
    use boximprint::face::SurfaceMap;
    use glam::{DVec2, DVec3};
    // The demo flange on a cylinder of radius 400 about the v axis: u is arc length.
    let mut face = boximprint::demo::demo_face();
    let (lo, hi) = boximprint::geom::polygon::bounds(&face.outer);
    let (nu, nv) = (60usize, 40usize);
    let mut uv = Vec::new();
    for j in 0..=nv {
        for i in 0..=nu {
            uv.push(DVec2::new(
                lo.x - 1.0 + (hi.x - lo.x + 2.0) * i as f64 / nu as f64,
                lo.y - 1.0 + (hi.y - lo.y + 2.0) * j as f64 / nv as f64,
            ));
        }
    }
    let r = 400.0;
    let xyz = uv
        .iter()
        .map(|p| DVec3::new(r * (p.x / r).sin(), p.y, r * (1.0 - (p.x / r).cos())))
        .collect();
    let id = |i: usize, j: usize| (j * (nu + 1) + i) as u32;
    let mut triangles = Vec::new();
    for j in 0..nv {
        for i in 0..nu {
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    face.surface = Some(SurfaceMap { uv, xyz, triangles });
    let fm = mesh_face(&face, &Options::default()).unwrap();
    check_mesh_with(&face, &fm.mesh, &fm.imprint.hole_boundaries).unwrap();
    let xyz = fm.mesh.xyz.as_ref().expect("3D nodes");
    assert_eq!(xyz.len(), fm.mesh.nodes.len());
    // Every node lies on the cylinder (to the flat triangles' chord error).
    for (p, q) in fm.mesh.nodes.iter().zip(xyz) {
        let ideal = DVec3::new(r * (p.x / r).sin(), p.y, r * (1.0 - (p.x / r).cos()));
        assert!(p.is_finite() && q.distance(ideal) < 0.05, "{p} -> {q}");
    }
    // Quality is measured in 3D: a bent quad has some warpage, a flat one none.
    assert!(fm.quality.criteria.warpage_deg.max.unwrap() > 0.0);

    // A map that does not cover the face is an error naming a node, not a half mesh.
    let mut short = face.clone();
    let s = short.surface.as_mut().unwrap();
    let keep = s.triangles.len() / 2;
    s.triangles.truncate(keep);
    let e = mesh_face(&short, &Options::default()).unwrap_err();
    assert!(e.to_string().contains("does not cover node"), "{e}");
}
