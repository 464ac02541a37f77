//! Triangles on example faces above Gmsh's share plus half a point or above 5 % (issue 6),
//! removed by re-meshing triangle pairs in patches (mesh::patch): the elements round a
//! short path between two triangles meshed anew, boundary nodes frozen, kept only with
//! fewer triangles, no failure group worse and the face's condition number no lower.
//! The patches are off by default (MeshParams::pair_patches): these tests turn them on.
//! Every mesh goes through the invariant checker (common::example_mesh).

mod common;

use common::example_mesh::{assert_at_most, mesh_example_with};

/// (face, triangles at most, failing any / min_length / max_edge / angle at most, the
/// condition number at least, touching triangle pairs at most): the figures with the
/// patches; before them, in the comments.
///
/// caxif_pm2_rotor_face301 was a third case (5 -> 3 of 25): since the late lift and
/// requad's pass over faces above 5 % (tests/triangles.rs) its plain mesh has those 3
/// triangles, and no patch wins there any more.
const PATCHED: [(&str, usize, [usize; 4], f64, usize); 2] = [
    // 2 of 635 (0.31 %), 9 / 5 / 0 / 0, cond 0.733: a pair next to the hole.
    ("exhaust_face5", 0, [9, 5, 0, 0], 0.733, 0),
    // 4 of 3743 (0.11 %), 14 / 9 / 0 / 2, cond 0.986: two pairs by the small holes.
    ("voron_mic6_bed300_face20", 0, [14, 9, 0, 2], 0.986, 0),
];

fn check(cases: &[(&str, usize, [usize; 4], f64, usize)]) {
    for &(name, triangles, failing, cond, touching) in cases {
        let (_, f) = mesh_example_with(name, |p| p.pair_patches = true);
        assert_at_most(name, &f, triangles, failing);
        assert!(
            f.condition_number >= cond,
            "{name}: condition number {}",
            f.condition_number
        );
        assert!(
            f.touching_triangles <= touching,
            "{name}: {} touching",
            f.touching_triangles
        );
    }
}

#[test]
fn triangle_pairs_are_re_meshed_in_patches() {
    check(&PATCHED);
}
