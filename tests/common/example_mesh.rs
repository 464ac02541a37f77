//! An example face meshed as the mesher benchmark meshes it: every hole a frozen loop, the
//! crash direction (where the face has one) as the axis, the mesh through the shared
//! checker.

use super::face_json::{bench_params, example_faces, read_face};
use super::mesh_figures::{figures, Figures};
use boximprint::mesh::check::check_mesh;
use boximprint::mesh::{mesh_domain, Domain, MeshOutcome, MeshParams};

/// The mesher's outcome on the example face `name` and its figures, alignment measured
/// against the face's axis.
pub fn mesh_example(name: &str) -> (MeshOutcome, Figures) {
    mesh_example_with(name, |_| {})
}

/// [`mesh_example`] with the bench's parameters changed by `adjust` first.
pub fn mesh_example_with(name: &str, adjust: impl Fn(&mut MeshParams)) -> (MeshOutcome, Figures) {
    let path = example_faces()
        .into_iter()
        .find(|p| p.file_stem().is_some_and(|s| s == name))
        .unwrap_or_else(|| panic!("no example face {name}"));
    let face = read_face(&path).unwrap();
    let mut params = bench_params(&face);
    let axis = face.crash_direction.map_or(0.0, |d| d.y.atan2(d.x));
    adjust(&mut params);
    let out = mesh_domain(&Domain::from_face(&face), &params).unwrap();
    check_mesh(&face, &out.mesh).unwrap_or_else(|d| panic!("{name}: {d}"));
    let f = figures(&out.mesh, &|_| axis);
    (out, f)
}

/// Asserts that the figures `f` of the example face `name` have at most `triangles`
/// triangles and at most the failing elements given as (any criterion, min_length,
/// max_edge, angle).
pub fn assert_at_most(name: &str, f: &Figures, triangles: usize, failing: [usize; 4]) {
    let [any, min_length, max_edge, angle] = failing;
    assert!(
        f.triangles <= triangles,
        "{name}: {} triangles of {}",
        f.triangles,
        f.elements
    );
    assert!(
        f.fail_any <= any
            && f.fail_min_length <= min_length
            && f.fail_max_edge <= max_edge
            && f.fail_angle <= angle,
        "{name}: failing {} / {} / {} / {}",
        f.fail_any,
        f.fail_min_length,
        f.fail_max_edge,
        f.fail_angle
    );
}
