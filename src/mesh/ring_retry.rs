//! A box ring ([`super::boxring`]) is only placed, not judged: its rectangle has n + 8
//! lattice edges whatever the size of the hole's n segments. Round a hole whose segments
//! are much shorter than Eg (CAD's 8-node holes 4-6 mm across, 16-node holes of 13-17 mm,
//! at Eg 5) the rectangle stands 1.5-2 Eg off the hole, and the ring's quads reach past
//! max_edge or close their angles. So the face is meshed once more with those holes given
//! paved rows instead, and that mesh kept where fewer elements fail a size criterion and
//! fewer fail any ([`better`]); the rings that meshed well stay.
//!
//! Measured (session 16): every line of examples/mesh_faces, irregular_faces and
//! pipeline_faces is the same (no example face's ring holds a failing element); the check
//! costs about 9 M instructions over them, mostly e_panel's 60 rings. On faces the mesher
//! was never tuned on (`examples/unseen_faces`, 25 faces a seed, bench parameters), retry
//! off -> on:
//! - seed 1: max_edge failures 307 -> 23, failing elements 689 -> 374, min_length 172 ->
//!   158, triangles 0.39 -> 0.40 %; what the rings gave goes with them: mean condition
//!   number 0.766 -> 0.749, irregular interior nodes 15.4 -> 17.0 %;
//! - seed 2 (not looked at while choosing [`better`]'s terms): max_edge 292 -> 7, failing
//!   elements 574 -> 277, triangles 56 -> 48, min_length 138 -> 124, mean condition
//!   number 0.818 -> 0.800.
//!
//! A second round ([`ROUNDS`]) took seed 1's max_edge failures 30 -> 23 on two faces.

use super::boxring::{BoxRing, Frame};
use super::quad_dominant::MeshOutcome;
use super::variants::{failure_bits, over_limit, Failures};
use super::{corner_points, Domain, Mesh, MeshParams};
use crate::error::Result;
use crate::quality::{ElementJudge, Thresholds};
use glam::{DVec2, DVec3};

/// Most meshings after the first: a hole given a paved row changes its neighbours, and a
/// ring that meshed well beside a failing one may fail once that one is gone.
const ROUNDS: usize = 2;

/// The lattice frame and box rings a meshing placed (None where it placed no lattice).
pub(super) type Placed = Option<(Frame, Vec<BoxRing>)>;

/// One meshing of a domain with no box ring round the loops listed.
pub(super) type MeshOnce = fn(&Domain, &MeshParams, &[usize]) -> Result<(MeshOutcome, Placed)>;

/// `domain` meshed by `mesh_once`, then again with paved rows round the holes whose rings
/// hold a failing element, for up to [`ROUNDS`] meshings more while each is [`better`];
/// with the holes refused rings in the mesh kept. Every meshing's time is counted.
pub(super) fn mesh_refusing_failed_rings(
    domain: &Domain,
    params: &MeshParams,
    mesh_once: MeshOnce,
) -> Result<(MeshOutcome, Vec<usize>)> {
    let (mut kept, mut placed) = mesh_once(domain, params, &[])?;
    let mut refused: Vec<usize> = Vec::new();
    let mut total_s = kept.times.total_s;
    for _ in 0..ROUNDS {
        let Some((frame, rings)) = placed.as_ref().filter(|_| params.ring_retry) else {
            break;
        };
        let failed = failing(&kept.mesh, frame, rings);
        if failed.is_empty() {
            break;
        }
        let mut more = refused.clone();
        more.extend(failed);
        let (alt, alt_placed) = mesh_once(domain, params, &more)?;
        total_s += alt.times.total_s;
        if !better(&alt.mesh, &kept.mesh) {
            break;
        }
        (kept, placed, refused) = (alt, alt_placed, more);
    }
    kept.times.total_s = total_s;
    Ok((kept, refused))
}

/// The holes (loop indices) whose ring's rectangle holds an element failing max_edge or
/// an angle criterion, in the order of `rings`. min_length is left out: a hole's own short
/// segments force it, ring or paved row alike.
pub(super) fn failing(mesh: &Mesh, frame: &Frame, rings: &[BoxRing]) -> Vec<usize> {
    let (_, max_edge, angle) = failure_bits();
    // Only the elements inside a ring are judged: the face's others do not decide.
    let judge = ElementJudge::new(&Thresholds::default(), mesh.element_size);
    let mut failed = vec![false; rings.len()];
    for e in &mesh.elements {
        let (p, n) = corner_points(&mesh.nodes, e);
        let centroid = p[..n].iter().sum::<DVec2>() / n as f64;
        let inside: Vec<usize> = (0..rings.len())
            .filter(|&k| !failed[k] && rings[k].covers(frame, centroid))
            .collect();
        if inside.is_empty() {
            continue;
        }
        let corners: Vec<DVec3> = p[..n].iter().map(|q| q.extend(0.0)).collect();
        if judge.mask(&corners) & (max_edge | angle) != 0 {
            inside.into_iter().for_each(|k| failed[k] = true);
        }
    }
    rings
        .iter()
        .zip(failed)
        .filter(|(_, f)| *f)
        .map(|(r, _)| r.loop_index)
        .collect()
}

/// Whether `alt` (the face meshed with the failing rings refused) beats `base`: fewer
/// elements failing a size criterion (min_length or max_edge), fewer failing any, no more
/// touching triangles, and within 5 % triangles, any triangles it adds fewer than the
/// failing elements it removes. An angle failure more is allowed where the rest falls (it
/// counts in "any"): the rings refused fail max_edge by the dozen (module doc), and a
/// failing element is the worse defect for a crash mesh than a triangle.
pub(super) fn better(alt: &Mesh, base: &Mesh) -> bool {
    let (a, b) = (Failures::of(alt), Failures::of(base));
    let added = alt.triangle_count().saturating_sub(base.triangle_count());
    a.min_length + a.max_edge < b.min_length + b.max_edge
        && a.any < b.any
        && a.touching <= b.touching
        && added < b.any - a.any
        && !over_limit(&alt.elements)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::check::check_mesh;
    use crate::mesh::mesh_domain;
    use crate::mesh::test_loops::{circle, rect};

    /// A 100 x 80 plate at Eg 5 with one round hole in the open.
    fn plate(radius: f64, segments: usize) -> Domain {
        Domain {
            name: "plate".into(),
            outer: rect(100.0, 80.0, 5.0),
            inner: vec![circle(DVec2::new(50.4, 40.3), radius, segments)],
        }
    }

    fn meshed(domain: &Domain, ring_retry: bool) -> MeshOutcome {
        let mut p = MeshParams::new(5.0);
        p.ring_retry = ring_retry;
        let out = mesh_domain(domain, &p).unwrap();
        check_mesh(&domain.to_face(5.0), &out.mesh).unwrap();
        out
    }

    fn bits(out: &MeshOutcome) -> (Vec<[u64; 2]>, Vec<crate::mesh::Element>) {
        let nodes = out
            .mesh
            .nodes
            .iter()
            .map(|p| [p.x.to_bits(), p.y.to_bits()]);
        (nodes.collect(), out.mesh.elements.clone())
    }

    #[test]
    fn a_ring_round_a_fine_hole_gives_way_to_a_paved_row() {
        // 12 segments round 12 mm: its ring passes boxring's area rule (the rectangle of 24
        // cells less the hole leaves its 16 quads 1.2-1.3 cells each) but they fail
        // max_edge once meshed.
        let domain = plate(6.0, 12);
        let ringed = meshed(&domain, false);
        let retried = meshed(&domain, true);
        let (a, b) = (Failures::of(&retried.mesh), Failures::of(&ringed.mesh));
        assert!(
            b.max_edge > 0,
            "the ring's quads should fail max_edge: {b:?}"
        );
        assert!(better(&retried.mesh, &ringed.mesh), "{a:?} against {b:?}");
        assert_eq!(a.max_edge, 0, "{a:?}");
        assert_eq!(bits(&retried), bits(&meshed(&domain, true)));
    }

    #[test]
    fn a_ring_that_meshes_well_is_kept_as_it_is() {
        // 10 segments of about Eg round a hole 2 Eg across: the ring fits.
        let domain = plate(5.0, 10);
        let (on, off) = (meshed(&domain, true), meshed(&domain, false));
        assert_eq!(Failures::of(&on.mesh).any, 0);
        assert_eq!(bits(&on), bits(&off));
    }
}
