//! A box ring ([`super::boxring`]) is only placed, not judged: its rectangle has n + 8
//! lattice edges whatever the size of the hole's n segments. Round a hole whose segments
//! are much shorter than Eg (CAD's 8-node holes 4-6 mm across, 12-node holes of 8-12 mm,
//! at Eg 5) the rectangle stands 1.5-2 Eg off the hole, and the ring's quads reach past
//! max_edge or close their angles; boxring's area and corner-reach rules refuse the worst
//! before meshing, not all. So where a ring's rectangle holds an element failing max_edge
//! or an angle criterion, the region round it ([`REGION_LAYERS`]) is cut out of the mesh
//! and meshed anew as a face of its own, its boundary frozen and the hole given a paved
//! row, and the new elements kept where they fail fewer ([`better`]); the rings that meshed
//! well stay.
//!
//! Measured (session 16): every line of examples/mesh_faces, irregular_faces and
//! pipeline_faces is the same (no example face's ring holds a failing element). On faces
//! the mesher was never tuned on (`examples/unseen_faces`, 25 faces a seed, bench
//! parameters), repair off -> on:
//! - seed 1: max_edge failures 123 -> 26, failing elements 499 -> 384, min_length 173 ->
//!   161, triangles 72 -> 80 of about 17 600 elements, mean condition number 0.756 ->
//!   0.747 (what the rings gave goes with them), quick-profile instructions 2 437 ->
//!   2 904 M;
//! - seed 2 (not looked at while choosing [`better`]'s terms): max_edge 107 -> 17, failing
//!   elements 398 -> 293, min_length 137 -> 127, triangles 44 -> 56, mean condition
//!   number 0.806 -> 0.799, 2 420 -> 2 788 M.
//!
//! Meshing the whole face again with paved rows round those holes (and again, were more
//! rings to fail) did a little better on seed 2 (max_edge 7, failing 284, triangles 48) for
//! far more work (4 380 and 3 819 M); keeping the regions free of new triangles kept half
//! the failures (max_edge 49-64 and 60).

use super::boxring::{BoxRing, Frame};
use super::cleanup::drop_unused_nodes;
use super::patch::spliced;
use super::quad_dominant::mesh_domain;
use super::quad_dominant::MeshOutcome;
use super::requad::local_mesh;
use super::variants::{failure_bits, over_limit, Failures};
use super::{corner_points, corners, Domain, Element, Mesh, MeshParams};
use crate::error::Result;
use crate::quality::{ElementJudge, Thresholds};
use glam::{DVec2, DVec3};
use std::time::Instant;

/// The lattice frame and box rings a meshing placed (None where it placed no lattice).
pub(super) type Placed = Option<(Frame, Vec<BoxRing>)>;

/// One meshing of a domain with no box ring round the loops listed.
pub(super) type MeshOnce = fn(&Domain, &MeshParams, &[usize]) -> Result<(MeshOutcome, Placed)>;

/// `domain` meshed by `mesh_once`, then the region round each ring holding a failing
/// element meshed anew ([`repair`]); with the holes whose regions were replaced (meshings
/// of the face with other parameters refuse them rings).
pub(super) fn mesh_repairing_rings(
    domain: &Domain,
    params: &MeshParams,
    mesh_once: MeshOnce,
) -> Result<(MeshOutcome, Vec<usize>)> {
    let (mut out, placed) = mesh_once(domain, params, &[])?;
    let Some((frame, rings)) = placed.as_ref().filter(|_| params.ring_retry) else {
        return Ok((out, Vec::new()));
    };
    let started = Instant::now();
    let repaired = repair(domain, params, &mut out, frame, rings);
    out.after_late_pass(domain, !repaired.is_empty(), started);
    Ok((out, repaired))
}

/// The region round each ring of `rings` that holds a failing element (see [`failing`]),
/// in `out`, the mesh of `domain`, meshed anew with its boundary frozen and the hole given
/// a paved row, where that is [`better`] for the region; the holes whose regions were
/// replaced.
fn repair(
    domain: &Domain,
    params: &MeshParams,
    out: &mut MeshOutcome,
    frame: &Frame,
    rings: &[BoxRing],
) -> Vec<usize> {
    let frozen = domain.loop_point_count();
    let mut repaired = Vec::new();
    for li in failing(&out.mesh, frame, rings) {
        let Some(ring) = rings.iter().find(|r| r.loop_index == li) else {
            continue;
        };
        let m = &out.mesh;
        if let Some(new) = remesh_region(domain, params, m, &region(m, frame, ring), frozen) {
            out.mesh = new;
            repaired.push(li);
        }
    }
    repaired
}

/// Layers of elements round a failing ring's rectangle that its region takes in: over the
/// unseen faces' two seeds (module doc), one layer left max_edge failures at 32 and 23,
/// two 26 and 17, three 20 and 18 with more failing elements on seed 2.
const REGION_LAYERS: usize = 2;

/// The elements whose centroid `ring` covers, grown by [`REGION_LAYERS`] layers of the
/// elements sharing a node with them, sorted.
fn region(m: &Mesh, frame: &Frame, ring: &BoxRing) -> Vec<u32> {
    let mut inside = vec![false; m.nodes.len()];
    for e in &m.elements {
        let (p, n) = corner_points(&m.nodes, e);
        if ring.covers(frame, p[..n].iter().sum::<DVec2>() / n as f64) {
            corners(e).iter().for_each(|&k| inside[k as usize] = true);
        }
    }
    let touching = |inside: &[bool]| -> Vec<u32> {
        (0..m.elements.len() as u32)
            .filter(|&i| {
                corners(&m.elements[i as usize])
                    .iter()
                    .any(|&k| inside[k as usize])
            })
            .collect()
    };
    for _ in 1..REGION_LAYERS {
        for i in touching(&inside) {
            corners(&m.elements[i as usize])
                .iter()
                .for_each(|&k| inside[k as usize] = true);
        }
    }
    touching(&inside)
}

/// The closed boundary loops of the elements `set` of `elements`, each as node ids in the
/// elements' orientation (the region on the left); None where a node is pinched (two
/// boundary edges leave it).
fn boundary_loops(elements: &[Element], set: &[u32]) -> Option<Vec<Vec<u32>>> {
    let mut directed: Vec<(u32, u32)> = set
        .iter()
        .flat_map(|&s| {
            let c = corners(&elements[s as usize]);
            (0..c.len()).map(move |k| (c[k], c[(k + 1) % c.len()]))
        })
        .collect();
    directed.sort_unstable();
    let mut edges: Vec<(u32, u32)> = directed
        .iter()
        .copied()
        .filter(|&(a, b)| directed.binary_search(&(b, a)).is_err())
        .collect();
    edges.sort_unstable();
    if edges.windows(2).any(|w| w[0].0 == w[1].0) {
        return None;
    }
    let mut used = vec![false; edges.len()];
    let mut loops = Vec::new();
    for start in 0..edges.len() {
        if used[start] {
            continue;
        }
        let mut lp = Vec::new();
        let mut k = start;
        while !used[k] {
            used[k] = true;
            lp.push(edges[k].0);
            k = edges.binary_search_by(|e| e.0.cmp(&edges[k].1)).ok()?;
        }
        loops.push(lp);
    }
    Some(loops)
}

/// The face `m` with the elements `region` (sorted) meshed anew as a domain of
/// their boundary loops, all frozen (the loop of largest area outside, counter-clockwise
/// as the elements are); None where the region cannot be cut out or the new elements are
/// not [`better`].
fn remesh_region(
    domain: &Domain,
    params: &MeshParams,
    m: &Mesh,
    region: &[u32],
    frozen: usize,
) -> Option<Mesh> {
    let mut loops = boundary_loops(&m.elements, region)?;
    let on_boundary: std::collections::BTreeSet<u32> = loops.iter().flatten().copied().collect();
    if region
        .iter()
        .flat_map(|&x| corners(&m.elements[x as usize]).to_vec())
        .any(|k| (k as usize) < frozen && !on_boundary.contains(&k))
    {
        return None;
    }
    let area = |l: &Vec<u32>| {
        let pts: Vec<DVec2> = l.iter().map(|&k| m.nodes[k as usize]).collect();
        crate::geom::polygon::signed_area(&pts)
    };
    let outer = (0..loops.len()).max_by(|&a, &b| area(&loops[a]).total_cmp(&area(&loops[b])))?;
    let outer_loop = loops.remove(outer);
    let ids: Vec<u32> = outer_loop
        .iter()
        .chain(loops.iter().flatten())
        .copied()
        .collect();
    let sub = Domain {
        name: format!("{} ring region", domain.name),
        outer: outer_loop.iter().map(|&k| m.nodes[k as usize]).collect(),
        inner: loops
            .iter()
            .map(|l| l.iter().map(|&k| m.nodes[k as usize]).collect())
            .collect(),
    };
    let mut p = *params;
    p.box_rings = false;
    p.ring_retry = false;
    p.row_variants = false;
    p.cartesian_core = false;
    p.far_pairs = false;
    p.pair_patches = false;
    p.core_retry = false;
    let new = mesh_domain(&sub, &p).ok()?.mesh;
    if new.nodes.len() < ids.len()
        || (0..ids.len()).any(|k| new.nodes[k].to_array() != m.nodes[ids[k] as usize].to_array())
    {
        return None;
    }
    let old: Vec<Element> = region.iter().map(|&x| m.elements[x as usize]).collect();
    let eg = m.element_size;
    let (after, before) = (
        local_mesh(&new.nodes, &new.elements, eg),
        local_mesh(&m.nodes, &old, eg),
    );
    if !better(&after, &before) {
        return None;
    }
    let (mut nodes, mut elements) = spliced(m, region, &ids, &new);
    if over_limit(&elements) {
        return None;
    }
    drop_unused_nodes(&mut nodes, &mut elements, frozen);
    Some(Mesh {
        nodes,
        elements,
        ..m.clone()
    })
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

/// Whether `alt`, a region meshed with the hole's paved row, beats `base`, the same region
/// as the ring left it: fewer elements failing a size criterion (min_length or max_edge),
/// fewer failing any, no more touching triangles, and any triangles it adds fewer than
/// the failing elements it removes (the face must stay within 5 % as well). An angle
/// failure more is allowed where the rest falls (it counts in "any"): the rings it replaces
/// fail max_edge by the dozen (module doc), and a failing element is the worse defect for
/// a crash mesh than a triangle.
fn better(alt: &Mesh, base: &Mesh) -> bool {
    let (a, b) = (Failures::of(alt), Failures::of(base));
    let added = alt.triangle_count().saturating_sub(base.triangle_count());
    a.min_length + a.max_edge < b.min_length + b.max_edge
        && a.any < b.any
        && a.touching <= b.touching
        && added < b.any - a.any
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
        assert!(
            a.any < b.any && a.min_length <= b.min_length,
            "{a:?} against {b:?}"
        );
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
