//! The mesher on CAD-like faces it was never tuned on (tests/common/unseen.rs, seed 1):
//! every mesh valid, and the box-ring repair ([`boximprint::mesh::MeshParams::ring_retry`])
//! never leaves more failing elements than the rings alone.

#[path = "common/unseen.rs"]
mod unseen;

use boximprint::mesh::check::check_mesh;
use boximprint::mesh::{mesh_domain, Domain, MeshParams};
use boximprint::quality::{evaluate, Thresholds};

#[test]
fn unseen_faces_mesh_valid_and_the_ring_retry_fails_fewer_elements() {
    let (mut on_failed, mut off_failed, mut on_max_edge, mut off_max_edge) = (0, 0, 0, 0);
    // Two faces of each kind (debug builds mesh slowly): since boxring's corner-reach rule,
    // most rings that would fail are refused before meshing, and the first five faces
    // leave the repair nothing to do.
    for face in unseen::faces(10, 1) {
        let domain = Domain::from_face(&face);
        let mut counts = [(0usize, 0usize); 2];
        for (k, retry) in [false, true].into_iter().enumerate() {
            let mut params = MeshParams::new(face.element_size);
            params.ring_retry = retry;
            let out =
                mesh_domain(&domain, &params).unwrap_or_else(|e| panic!("{}: {e}", face.name));
            check_mesh(&face, &out.mesh).unwrap_or_else(|d| panic!("{}: {d}", face.name));
            let r = evaluate(&out.mesh, &Thresholds::default());
            counts[k] = (r.failed_elements, r.criteria.max_edge.failed);
        }
        assert!(counts[1].0 <= counts[0].0, "{}: {:?}", face.name, counts);
        (off_failed, off_max_edge) = (off_failed + counts[0].0, off_max_edge + counts[0].1);
        (on_failed, on_max_edge) = (on_failed + counts[1].0, on_max_edge + counts[1].1);
    }
    // Measured (session 17): 5 -> 2 max_edge failures, 102 -> 99 failing elements (session
    // 16, before the corner-reach rule, on the first five faces: 34 -> 2 and 108 -> 68).
    assert!(
        on_max_edge < off_max_edge,
        "max_edge {off_max_edge} -> {on_max_edge}"
    );
    assert!(
        on_failed < off_failed,
        "failing {off_failed} -> {on_failed}"
    );
}
