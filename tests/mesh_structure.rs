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
    // 0.765 / 9.6 %, e_panel 0.725 / 7.4 %; measured after the single-move valence cleanup
    // 0.608 / 16.5 %, 0.804 / 7.5 %, 0.778 / 6.4 %. The bounds sit between; the
    // look-ahead's lower irregular shares (12.4, 6.1, 5.4 %) are pinned in
    // tests/irregular.rs.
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
fn the_cartesian_core_squares_the_open_plates() {
    // The voron faces, where the Cartesian core (mesh::cartesian) covers 85 % of the face:
    // at 7d274e4, before the core, condition number 0.982 / 0.981, irregular 1.0 / 0.8 %,
    // triangles 8 / 4, failing elements 32 / 15; measured with it 0.991 / 0.986,
    // 0.2 / 0.8 %, 0 / 4, 20 / 14.
    for (name, condition_min, irregular_max, triangles_max, failing_max) in [
        ("voron_mic6_bed300_face10", 0.988, 0.5, 0, 20),
        ("voron_mic6_bed300_face20", 0.984, 0.9, 4, 14),
    ] {
        let (out, f) = mesh_example(name);
        assert!(out.stats.core_quads > 3000, "{name}: {:?}", out.stats);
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
        assert!(
            f.triangles <= triangles_max && f.fail_any <= failing_max,
            "{name}: {} triangles, {} failing",
            f.triangles,
            f.fail_any
        );
    }
}
