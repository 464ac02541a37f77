//! Triangles left by the quad-dominant mesher on example faces (issue 6: at most 5 %, and no
//! more than Gmsh's Blossom on the same face plus 0.5 point), pinned as upper bounds, each
//! mesh through the invariant checker.

mod common;

use common::example_mesh::{assert_at_most, mesh_example};

#[test]
fn abc_face15_keeps_the_row_round_its_arcs() {
    // Strips round the outer loop's arcs at both ends: row points closer than the loop's
    // spacing were dropped, and each gap left a triangle on the outer loop (8 of 129,
    // 6.2 %); the spacing now shrinks with the arc (2 of 134).
    let (_, f) = mesh_example("abc_0_13_face15");
    assert!(
        f.triangles <= 2,
        "{} triangles of {}",
        f.triangles,
        f.elements
    );
    assert!(f.fail_any <= 2, "{} failing elements", f.fail_any);
    assert_eq!(f.touching_triangles, 0);
}

#[test]
fn small_rotor_faces_keep_the_shallower_row_variant() {
    // Small faces above 5 % triangles are meshed again with rows at 0.9 of the depth, the
    // variant kept only with fewer triangles and no more failures (mesh::variants).
    // rotor_face121 without it: 6 of 119 (5.04 %, 52 failing); with it: 4 of 126, 43
    // failing. (rotor_face301 won 5 -> 3 triangles at 0.8 before the valence and
    // orthogonality passes; no variant wins there now.)
    let (_, f) = mesh_example("caxif_pm2_rotor_face121");
    assert!(
        f.triangles <= 4 && 20 * f.triangles <= f.elements,
        "{} triangles of {}",
        f.triangles,
        f.elements
    );
    assert!(f.fail_any <= 43, "{} failing elements", f.fail_any);
    assert!(f.fail_min_length <= 33 && f.fail_max_edge <= 4 && f.fail_angle <= 3);
    assert_eq!(f.touching_triangles, 0);
}

#[test]
fn triangle_pairs_a_few_quads_apart_are_re_split_into_quads() {
    // mesh::requad: two triangles and the quads between them (at most four) form a polygon
    // with an even number of sides; its best split into quads by diagonals, as it stands or
    // with the free nodes round it moved, is kept where the elements it touches fail no
    // more, the face's condition number is no lower and no node more is irregular. Before
    // it (triangles, failing any / min_length / max_edge / angle):
    //   rotor_face287       16 of 216, 64 / 49 / 0 / 0
    //   e_panel              2 of 9274, 31 / 18 / 4 / 2
    //   abc_0_13_face7       4 of 172, 53 / 50 / 5 / 7 (a path of 5 quads)
    // (their gate splits among them: 2, 1 and 1 quads). voron_bed300_face10, where it
    // paired 8 -> 4, now has the Cartesian core and no triangle to pair (pinned in
    // tests/mesh_structure.rs); e_panel, since the valence look-ahead, no gate split and
    // no triangle to pair (0 triangles, 25 / 17 / 2 / 1, pinned in tests/irregular.rs).
    let cases = [
        ("caxif_pm2_rotor_face287", 12, [64, 49, 0, 0]),
        ("abc_0_13_face7", 2, [52, 49, 5, 7]),
    ];
    for (name, triangles, failing) in cases {
        let (out, f) = mesh_example(name);
        assert_at_most(name, &f, triangles, failing);
        assert_eq!(f.touching_triangles, 0, "{name}");
        assert!(out.stats.requadded_pairs > 0, "{name}: {:?}", out.stats);
    }
}

#[test]
fn a_face_above_the_limit_trades_irregular_nodes_for_triangle_pairs() {
    // mesh::requad's pass over faces the gate leaves above 5 % triangles, with the valence
    // and condition-number guards off: rotor_face301 (29 loop segments, one triangle
    // forced) had 5 of 25 with two touching in the corner between the outer loop and the
    // hole (5 min_length, 6 failing any); the touching pair and the quad beside it are
    // re-split into two quads of loop nodes only, failing no more. Its condition number
    // goes to 0 with it (the one quad within 10 degrees of square is replaced).
    let (_, f) = mesh_example("caxif_pm2_rotor_face301");
    assert!(
        f.triangles <= 3,
        "{} triangles of {}",
        f.triangles,
        f.elements
    );
    assert_eq!(f.touching_triangles, 0);
    assert!(f.fail_any <= 6 && f.fail_min_length <= 5, "{f:?}");
    assert!(f.fail_max_edge == 0 && f.fail_angle == 0, "{f:?}");
}

#[test]
fn a_face_above_the_target_trades_condition_number_for_triangle_pairs() {
    // mesh::requad's pass over faces within 5 % but above 0.5 % triangles, with the
    // condition-number guard off and the valence guard on: nx_piattello_face11 had 9 of
    // 194 (24 min_length, 2 max_edge, 2 angle, 29 failing any; condition number 0.333,
    // irregular interior nodes 38.8 %); a pair is re-split into quads failing no more.
    let (_, f) = mesh_example("nx_piattello_face11");
    assert!(
        f.triangles <= 7,
        "{} triangles of {}",
        f.triangles,
        f.elements
    );
    assert_eq!(f.touching_triangles, 0);
    assert!(f.fail_any <= 29 && f.fail_min_length <= 24, "{f:?}");
    assert!(f.fail_max_edge <= 2 && f.fail_angle <= 2, "{f:?}");
    assert!(f.irregular_percent <= 35.3 + 0.05, "{f:?}");
}
