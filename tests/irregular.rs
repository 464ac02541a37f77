//! Irregular interior nodes (issue 6: at most half of Gmsh's), pinned where the valence
//! cleanup's look-ahead (mesh::valence: two-move sequences that carry a 3-5 pair one edge
//! on and then remove it) took them. The faces are meshed as the mesher benchmark meshes
//! them, every mesh through the shared checker ([`common::example_mesh::mesh_example`]).

mod common;

use common::example_mesh::mesh_example_with;

/// Per face: irregular % before the look-ahead and the bound now (measured after it and,
/// where it moved, after the wider second relaxation of refused operations and after the
/// second, three-move look-ahead pass, and after the retry of refused sequences with two
/// rounds of the max-min search, in the comment), then the triangles and failing
/// elements (min_length, max_edge, any
/// angle criterion, any criterion) before it, which it may not raise.
const FACES: [(&str, f64, f64, [usize; 5]); 11] = [
    // 16.5 -> 12.4 -> 11.7
    ("b_lbracket", 16.5, 12.0, [0, 0, 0, 0, 0]),
    // 23.1 -> 21.4 -> 20.0 -> 17.7 -> 17.0
    ("c_arcstrip", 23.1, 17.3, [1, 0, 0, 0, 1]),
    // 18.9 -> 15.1 -> 14.2 -> 13.46 (Gmsh blossom-fdq 27.0: within half of it)
    ("d_irregular", 18.9, 13.5, [1, 5, 8, 0, 9]),
    // 6.4 -> 5.4 -> 5.3 -> 5.1 -> 5.0 -> 3.8 (the hexagons' explicit box rings,
    // mesh::boxring, which leave 4 triangles where the look-ahead left none)
    ("e_panel", 6.4, 3.9, [4, 18, 4, 2, 31]),
    // 16.3 -> 13.6 -> 12.2 -> 10.1
    ("caxif_as1_lbracket_face2", 16.3, 10.5, [2, 6, 0, 0, 6]),
    // 7.5 -> 6.1 -> 5.9 -> 5.7 (Gmsh blossom-fdq 14.6: within half of it)
    ("caxif_as1_plate_face1", 7.5, 6.0, [2, 0, 0, 0, 0]),
    // 17.8 -> 17.1 -> 15.8 -> 14.7
    ("exhaust_face5", 17.8, 15.0, [2, 5, 0, 0, 9]),
    // 4.6 -> 3.2
    ("sw_sheet_assy_face1589", 4.6, 3.7, [4, 4, 2, 0, 4]),
    // 10.0 -> 8.8 -> 8.3
    ("sw_sheet_assy_face1599", 10.0, 8.6, [5, 1, 0, 0, 1]),
    // 3.7 -> 3.0
    ("sw_sheet_assy_face1628", 3.7, 3.4, [0, 3, 0, 0, 3]),
    // 6.3 -> 6.1
    ("sw_sheet_assy_face39", 6.3, 6.25, [6, 7, 0, 1, 8]),
];

#[test]
fn the_look_ahead_removes_irregular_nodes_and_fails_no_more() {
    for (name, before, bound, [tri, min_length, max_edge, angle, any]) in FACES {
        // Without the retry of mesh::core_variant: sw_sheet_assy_face1589 takes a core
        // there (tests/core_faces.rs), whose zones have no 3-5 pair to take.
        let (out, f) = mesh_example_with(name, |p| p.core_retry = false);
        assert!(bound < before);
        assert!(
            f.irregular_percent < bound,
            "{name}: irregular {:.2} % (before the look-ahead {before} %)",
            f.irregular_percent
        );
        assert!(out.stats.valence.lookaheads > 0, "{name}: {:?}", out.stats);
        let now = [
            f.triangles,
            f.fail_min_length,
            f.fail_max_edge,
            f.fail_angle,
            f.fail_any,
        ];
        assert!(
            now.iter()
                .zip([tri, min_length, max_edge, angle, any])
                .all(|(&n, b)| n <= b),
            "{name}: triangles, min_length, max_edge, angle, any {now:?}, before {:?}",
            [tri, min_length, max_edge, angle, any]
        );
    }
}
