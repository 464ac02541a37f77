//! The quad-dominant mesher on every example face, all holes as frozen loops: every mesh
//! passes the shared invariant checker, and the figures the issue bounds hold where this
//! first version already meets them.

mod common;

use boximprint::mesh::check::check_mesh;
use boximprint::mesh::{mesh_domain, Direction, Domain, MeshParams};
use common::face_json::{example_faces, read_face};
use common::mesh_figures::figures;

#[test]
fn every_example_face_meshes_valid() {
    let faces = example_faces();
    assert!(faces.len() >= 30, "example faces missing: {}", faces.len());
    let (mut elements, mut triangles, mut touching) = (0usize, 0usize, 0usize);
    let (mut min_failed, mut min_forced) = (0usize, 0usize);
    for path in faces {
        let face = read_face(&path).unwrap();
        let mut params = MeshParams::new(face.element_size);
        if let Some(d) = face.crash_direction {
            params.direction = Direction::Axis(d.y.atan2(d.x));
        }
        let out = mesh_domain(&Domain::from_face(&face), &params)
            .unwrap_or_else(|e| panic!("{}: {e}", face.name));
        check_mesh(&face, &out.mesh).unwrap_or_else(|d| panic!("{}: {d}", face.name));
        let f = figures(&out.mesh, &|_| 0.0);
        assert!(f.elements > 0);
        elements += f.elements;
        triangles += f.triangles;
        touching += f.touching_triangles;
        let ml = out.stats.min_length;
        assert!(ml.forced <= ml.failed, "{}: {ml:?}", face.name);
        // The mesher's own count in (u, v) and the quality report's agree on these flat
        // faces (the report may differ only by rounding at the 0.5 Eg limit).
        assert!(
            ml.failed.abs_diff(f.fail_min_length) <= 2,
            "{}: mesher counts {} min_length failures, the report {}",
            face.name,
            ml.failed,
            f.fail_min_length
        );
        min_failed += ml.failed;
        min_forced += ml.forced;
    }
    let share = 100.0 * triangles as f64 / elements as f64;
    assert!(share <= 1.0, "triangle share over all faces {share:.2} %");
    // Measured: 8 triangle pairs sharing an edge over all faces (37 before triangles were
    // moved apart), 727 min_length failures of which 521 forced by short loop segments.
    assert!(touching <= 12, "{touching} triangle pairs share an edge");
    assert!(
        min_failed - min_forced <= 230,
        "{} avoidable min_length failures ({min_failed} in all)",
        min_failed - min_forced
    );
}

#[test]
fn a_cross_field_direction_is_followed_and_the_mesh_stays_valid() {
    let path = example_faces()
        .into_iter()
        .find(|p| p.ends_with("a_flange.json"))
        .unwrap();
    let face = read_face(&path).unwrap();
    let domain = Domain::from_face(&face);
    // A field wavering a little about the flange's axis (and given as 90 degrees, the
    // same cross): the mesher follows its 4-theta mean for now.
    let field = |p: glam::DVec2| std::f64::consts::FRAC_PI_2 + 0.02 * (p.x / 30.0).sin();
    let mut params = MeshParams::new(face.element_size);
    params.direction = Direction::Field(&field);
    let a = mesh_domain(&domain, &params).unwrap();
    check_mesh(&face, &a.mesh).unwrap();
    let b = mesh_domain(&domain, &params).unwrap();
    assert_eq!(a.mesh, b.mesh, "not deterministic");
    let f = figures(&a.mesh, &field);
    // The rings around the holes cannot follow any axis; the rest should, as well as
    // with the plain parameter axes that this field wavers about. Measured: 7.09 against
    // 6.21 degrees, then 6.71 against 5.67 once the orthogonality pass squares both
    // meshes (the one made with the u axis gains more).
    let uv = mesh_domain(&domain, &MeshParams::new(face.element_size)).unwrap();
    let g = figures(&uv.mesh, &|_| 0.0);
    assert!(
        f.align_mean_deg <= g.align_mean_deg + 1.25,
        "alignment {:.1} deg against the field, {:.1} with the u axis",
        f.align_mean_deg,
        g.align_mean_deg
    );
}
