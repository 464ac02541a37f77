//! Structure of the residual mesh (issue 6): right angles and regular nodes. The faces are
//! meshed as the mesher benchmark does (all holes frozen loops, the crash direction as the
//! axis), every mesh through the shared checker, and the figures pinned where the
//! orthogonality pass and the valence cleanup moved them.

mod common;

use common::example_mesh::mesh_example;

#[test]
fn a_flange_is_square_and_regular() {
    // Measured before the orthogonality pass and the valence cleanup: M_ang 0.540,
    // condition number 0.813, 8.4 % irregular interior nodes (Gmsh blossom-fdq: 11.5 %);
    // after: 0.729, 0.903, 4.2 % (0.765, 0.918, 5.1 % with the orthogonality pass at full
    // cost, cut to fit the batch's time).
    let (out, f) = mesh_example("a_flange");
    let [m_ang, ..] = f.condition_terms;
    assert!(m_ang > 0.72, "M_ang {m_ang:.3}");
    assert!(
        f.condition_number > 0.9,
        "condition {:.3}",
        f.condition_number
    );
    assert!(
        f.irregular_percent < 5.75,
        "irregular {:.1} %",
        f.irregular_percent
    );
    assert_eq!((f.triangles, f.fail_any), (0, 0));
    assert!(
        out.stats.orthogonal.moves > 0
            && out.stats.valence.collapses + out.stats.valence.rotations > 0
    );
}

#[test]
fn the_panels_gain_right_angles_and_lose_irregular_nodes() {
    // M_ang and irregular % at 40e0cd3: b_lbracket 0.477 / 22.2 %, plate_face1
    // 0.765 / 9.6 %, e_panel 0.725 / 7.4 %; measured now 0.608 / 16.5 %, 0.804 / 7.5 %,
    // 0.778 / 6.4 %. The bounds sit between.
    for (name, m_ang_min, irregular_max) in [
        ("b_lbracket", 0.58, 17.0),
        ("caxif_as1_plate_face1", 0.79, 8.0),
        ("e_panel", 0.76, 6.9),
    ] {
        let (_, f) = mesh_example(name);
        let [m_ang, ..] = f.condition_terms;
        assert!(m_ang > m_ang_min, "{name}: M_ang {m_ang:.3}");
        assert!(
            f.irregular_percent < irregular_max,
            "{name}: irregular {:.1} %",
            f.irregular_percent
        );
    }
}

#[test]
fn the_cartesian_core_reaches_the_condition_target_on_open_faces() {
    // The opt-in Cartesian core (mesh::cartesian), meshed as the mesher benchmark meshes
    // (holes frozen, u axis): measured 0.952 / 3.8 % on e_panel (0.921 / 6.4 % without)
    // and 0.970 / 2.1 % on sw_sheet_assy_face1589 (0.881 / 4.6 %); Gmsh blossom-fdq has
    // 18.5 % irregular nodes on e_panel.
    use boximprint::mesh::check::check_mesh;
    use boximprint::mesh::{mesh_domain, Domain, MeshParams};
    for (name, condition_min, irregular_max) in [
        ("e_panel", 0.95, 4.5),
        ("sw_sheet_assy_face1589", 0.96, 3.0),
    ] {
        let path = common::face_json::example_faces()
            .into_iter()
            .find(|p| p.file_stem().is_some_and(|s| s == name))
            .unwrap();
        let face = common::face_json::read_face(&path).unwrap();
        let mut params = MeshParams::new(face.element_size);
        params.cartesian_core = true;
        let out = mesh_domain(&Domain::from_face(&face), &params).unwrap();
        check_mesh(&face, &out.mesh).unwrap_or_else(|d| panic!("{name}: {d}"));
        assert!(out.stats.core_quads > 0, "{name}: no core");
        let f = common::mesh_figures::figures(&out.mesh, &|_| 0.0);
        assert!(
            f.condition_number > condition_min,
            "{name}: condition {:.3}",
            f.condition_number
        );
        assert!(
            f.irregular_percent < irregular_max,
            "{name}: irregular {:.1} %",
            f.irregular_percent
        );
    }
}
