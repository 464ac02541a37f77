//! The Cartesian core (mesh::cartesian) below its default share, asked for through
//! `MeshParams::core_min_share`: on the four open faces the core covers 59-71 % of, it
//! takes the condition number (eq. 18) past issue 6's 0.95, and each loses elsewhere,
//! which is why the default share stays at 0.8. The bounds are the figures measured at
//! the commit that added this file (examples/core_faces -- --share 0.5), the losses
//! pinned so a mend shows as a tightened bound.

mod common;

use common::example_mesh::{assert_at_most, mesh_example, mesh_example_with};

#[test]
fn below_the_share_the_core_gains_condition_and_loses_elsewhere() {
    // (face, least condition gain over the plain mesh, condition with at least, triangles
    // with, failing any / min_length / max_edge / angle with). Without the core: e_panel 0.926 with 0 triangles and 25 / 17 /
    // 2 / 1 failing; caxif_as1_plate_face1 0.945, 2, 0 failing; sw_sheet_assy_face1589
    // 0.895, 4, 4 / 4 / 2 / 0; sw_sheet_assy_face1628 0.929, 0, 3 / 3 / 0 / 0. With it the
    // strips and the holes of the core (small holes closed in by frozen core nodes) cost
    // triangles and failures: e_panel taper 8 -> 38, max_edge 2 -> 11; plate_face1
    // max_edge 0 -> 9; face1628 triangles 0 -> 4.
    for (name, gain, with_min, triangles, failing) in [
        // 18 triangles when pinned; 22 (0.23 %) since the merges of valence's second
        // look-ahead and the lift (not told apart), with fewer failures (40 / 4 / 9 / 12).
        // Gain 0.02 when pinned; 0.01 since the shear relaxation (mesh::shear) raised the
        // plain mesh 0.929 -> 0.941 (the core's 0.954); none since the hexagons' explicit
        // box rings (mesh::boxring) raised it 0.942 -> 0.953 (the core's 0.955): the core
        // now only has to be no worse.
        ("e_panel", 0.0, 0.95, 22, [54, 26, 11, 19]),
        // 0.01 when pinned; 0.007 since valence's last try for sequences onto a loop
        // raised the plain mesh 0.940 -> 0.945 (the core's the same, 0.952); none since
        // the box rings raised the plain mesh 0.945 -> 0.952 (mesh::boxring): the core
        // now only has to be no worse than 0.005 below it; 0.01 since the shear
        // relaxation (mesh::shear) raised the plain mesh 0.952 -> 0.959.
        ("caxif_as1_plate_face1", -0.01, 0.95, 0, [10, 0, 9, 0]),
        // 0.07 when pinned; 0.04 since the shear relaxation raised the plain mesh 0.895 ->
        // 0.924 (the core's 0.970).
        ("sw_sheet_assy_face1589", 0.04, 0.965, 4, [5, 4, 2, 0]),
        // 0.03 when pinned; 0.01 since the shear relaxation (0.929 -> 0.949; the core's
        // 0.963); 0.005 since its second relaxation round the failing elements pinned
        // (0.947 -> 0.954 in the plain mesh, the core's still 0.963).
        ("sw_sheet_assy_face1628", 0.005, 0.96, 4, [2, 1, 2, 0]),
    ] {
        // Without the retry of mesh::core_variant, which takes sw_sheet_assy_face1589's core
        // (a test of its own below).
        let (plain, f0) = mesh_example_with(name, |p| p.core_retry = false);
        assert_eq!(
            plain.stats.core_quads, 0,
            "{name}: a core at the default share"
        );
        let (out, f) = mesh_example_with(name, |p| p.core_min_share = 0.55);
        assert!(out.stats.core_quads > 300, "{name}: {:?}", out.stats);
        assert!(
            f.condition_number > with_min && f.condition_number > f0.condition_number + gain,
            "{name}: condition with the core {:.3}, without {:.3}",
            f.condition_number,
            f0.condition_number
        );
        assert_at_most(name, &f, triangles, failing);
    }
}

/// mesh::core_variant: at the default share, a face left below the condition-number target
/// is meshed again with a core of a lower share, and the core mesh kept only where no
/// figure is worse. sw_sheet_assy_face1589 keeps it (0.931 -> 0.972, irregular free nodes
/// 3.2 -> 2.1 %, the same 4 triangles and failures when this came in). exhaust_face5, whose
/// core mesh has 16 triangles its plain mesh has not, keeps the plain mesh: its outer loop
/// turns (mesh::core_variant::ALIGNED_SHARE), so no retry.
#[test]
fn the_retry_keeps_the_core_only_where_nothing_is_worse() {
    let name = "sw_sheet_assy_face1589";
    let (plain, f0) = mesh_example_with(name, |p| p.core_retry = false);
    let (out, f) = mesh_example(name);
    assert_eq!(plain.stats.core_quads, 0);
    assert!(out.stats.core_quads > 300, "{:?}", out.stats);
    assert!(
        f0.condition_number < 0.95 && f.condition_number > 0.965,
        "condition number {:.3} -> {:.3}",
        f0.condition_number,
        f.condition_number
    );
    assert!(f.irregular_percent < f0.irregular_percent - 0.5);
    let counts = |f: &common::mesh_figures::Figures| {
        [
            f.triangles,
            f.fail_min_length,
            f.fail_max_edge,
            f.fail_angle,
            f.fail_any,
            f.touching_triangles,
        ]
    };
    assert!(
        counts(&f).iter().zip(counts(&f0)).all(|(&a, b)| a <= b),
        "with the core {:?}, without {:?}",
        counts(&f),
        counts(&f0)
    );
    let (exhaust, _) = mesh_example("exhaust_face5");
    assert_eq!(exhaust.stats.core_quads, 0, "exhaust_face5 took a core");
}
