//! The quad-dominant mesher for the boolean (residual) face, paper sections 7.4 and 8, by
//! an indirect pipeline that inherits Delaunay robustness:
//!
//! 1. placement: one paved row of points along every loop ([`super::paving`]), or round a
//!    small convex hole in the open a ring on a rectangle of the lattice
//!    ([`super::boxring`]), then interior points on a lattice aligned with the face
//!    direction ([`super::placement`]);
//! 2. triangulation: constrained Delaunay of loops plus points ([`super::triangulate`]);
//! 3. recombination: the triangulation smoothed a little, then triangles paired into
//!    quads ([`super::recombine`]);
//! 4. cleanup: triangles walked toward each other and merged, doublets dissolved
//!    ([`super::cleanup`]);
//! 5. smoothing: guarded, loop nodes frozen ([`super::smooth`]); then cleanup again on the
//!    smoothed mesh (walks and merges it opens up, triangles moved apart and off the
//!    loops), a few more sweeps, a search that opens flat corners, and a local max-min
//!    search on the nodes of elements still failing;
//! 6. orthogonality: free nodes moved toward right angles, guarded by every Table I
//!    criterion ([`super::orthogonal`]); then the regular part relaxed as a whole, which
//!    spreads sheared bands over many columns, and the orthogonality pass again, kept
//!    where the face has more near-square elements and no more failures
//!    ([`super::shear`]);
//! 7. quality gate: quads still outside the angle limits split where both triangles pass;
//!    then triangle pairs a few quads apart re-split into quads ([`super::gate`],
//!    [`super::requad`]); on a face still above 5 % triangles, once more with the
//!    valence and condition-number guards off, then pairs re-split round one new node
//!    ([`super::requad::remove_pairs_round_new_node`]); within 5 % but above the target,
//!    with the condition-number guard off, and round one new node on longer paths.
//!    Last, corners of elements outside the angle limits, then of those failing max_edge,
//!    moved where the star fails nothing more ([`super::lift::lift_elements`]).
//! 8. where a box ring's rectangle holds an element failing max_edge or an angle
//!    criterion, the region round it meshed anew with the hole's paved row, kept where
//!    fewer elements fail ([`super::ring_retry`]); the row variants refuse those rings;
//! 9. after the row variants, on a face still above the triangle target but within 5 %:
//!    pairs on longer paths, from splits the node search must make convex
//!    ([`super::requad::remove_far_triangle_pairs`]).
//! 10. on a face still below eq. 18's target (0.95) whose outer loop runs along the
//!    lattice's axes, the face meshed again with a Cartesian core of a lower share, kept
//!    only where no figure is worse ([`super::core_variant`]).
//!
//! A map-meshable face (no holes, four logical sides, equal opposite counts) goes to the
//! transfinite mesher instead ([`super::transfinite`]).
//!
//! Loop nodes come first in the mesh, outer loop then inner loops in input order, each
//! exactly as given; interior nodes follow.

use super::cleanup::{dissolve_doublets, drop_unused_nodes, migrate_triangles, relocate_triangles};
use super::core_variant;
use super::domain::{Domain, MeshParams};
use super::forced::{min_length_failures, short_loop_segments, MinLengthFailures};
use super::gate::split_failing_quads;
use super::lift::Target;
use super::orthogonal::{orthogonalize, OrthoStats};
use super::paving::{offset_rows, Rows};
use super::placement::{lattice_points, SegmentIndex};
use super::recombine::{recombine, RecombineStats};
use super::requad::{
    self, remove_far_triangle_pairs, remove_triangle_pairs_above_target,
    remove_triangle_pairs_over_limit, Judgements,
};
use super::smooth::{open_degenerate, optimize_failing, smooth, smooth_nodes, SmoothStats};
use super::transfinite::transfinite_mesh;
use super::triangulate::triangulate_with;
use super::valence::{regularize, ValenceStats};
use super::variants;
use super::{Mesh, NO_NODE};
use crate::error::{Error, Result};
use std::time::Instant;

/// The angle score every quad a walk or merge makes before smoothing must reach: any
/// convex quad, smoothing brings most to the limits.
const EARLY_MERGE_SCORE: f64 = 0.0;

/// The angle score every quad a walk or merge makes after smoothing must reach ([`super::cleanup::migrate_triangles`]).
const LATE_MERGE_SCORE: f64 = 0.2;

/// Strips (width across a loop node, in Eg) narrower than STRIP_MIN get no row point (one
/// element across); up to STRIP_MAX, one row at mid-width ([`super::paving`]).
const STRIP_MIN: f64 = 1.2;
const STRIP_MAX: f64 = 2.5;

/// Seconds spent per phase.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseTimes {
    pub placement_s: f64,
    pub triangulation_s: f64,
    pub recombination_s: f64,
    pub smoothing_s: f64,
    pub total_s: f64,
}

/// What the mesher did, beside the mesh.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MeshStats {
    /// Nodes on the loops (frozen), then interior points placed.
    pub loop_nodes: usize,
    pub interior_points: usize,
    /// Triangles of the constrained Delaunay triangulation inside the domain.
    pub cdt_triangles: usize,
    pub recombine: RecombineStats,
    pub smooth: SmoothStats,
    /// The face was map-meshable and got the transfinite grid (the other figures are 0).
    pub transfinite: bool,
    /// Triangle pairs walked together and merged by cleanup.
    pub merged_triangle_pairs: usize,
    /// Nodes of failing elements moved by the local max-min optimisation.
    pub optimized_nodes: usize,
    /// Diamond collapses and edge rotations that left fewer irregular nodes
    /// ([`super::valence`]).
    pub valence: ValenceStats,
    /// Free nodes moved toward right angles ([`super::orthogonal`]).
    pub orthogonal: OrthoStats,
    /// Quads outside the angle limits split by the quality gate.
    pub gate_splits: usize,
    /// Triangle pairs a few quads apart re-split into quads ([`super::requad`]).
    pub requadded_pairs: usize,
    /// Free nodes on a straight line between the two elements using them, dissolved.
    pub doublets: usize,
    /// Single steps that moved a triangle away from another triangle or off a loop.
    pub relocation_steps: usize,
    /// Elements failing min_length, and those of them forced by loop segments shorter
    /// than Eg / sqrt(2) ([`super::forced`]).
    pub min_length: MinLengthFailures,
    /// Quads of the Cartesian core ([`super::cartesian`]).
    pub core_quads: usize,
    /// What the shear relaxation did ([`super::shear`]).
    pub shear: super::shear::ShearStats,
}

/// The mesh and how it was made.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshOutcome {
    pub mesh: Mesh,
    pub stats: MeshStats,
    pub times: PhaseTimes,
}

impl MeshOutcome {
    /// The bookkeeping of a pass run on the finished mesh of `domain` since `started`: the
    /// min_length figures counted again if the pass `changed` it, and its time added to
    /// smoothing's (the mesher's work after smoothing goes there).
    pub(super) fn after_late_pass(&mut self, domain: &Domain, changed: bool, started: Instant) {
        if changed {
            let m = &self.mesh;
            let frozen = domain.loop_point_count();
            let loop_sizes: Vec<usize> = domain.loops().map(|l| l.len()).collect();
            let short = short_loop_segments(&m.nodes, &loop_sizes, m.element_size);
            self.stats.min_length =
                min_length_failures(&m.nodes, &m.elements, &short, frozen, m.element_size);
        }
        let spent = started.elapsed().as_secs_f64();
        self.times.smoothing_s += spent;
        self.times.total_s += spent;
    }
}

/// Meshes `domain` quad-dominant at size `params.element_size`. Every loop node is a mesh
/// node, bit for bit, and no other node lies on a loop. The region round a box ring that
/// holds a failing element is meshed anew with the hole's paved row where that fails fewer
/// elements ([`super::ring_retry`]), unless `params.ring_retry` is off. A small face left above 5 %
/// triangles is meshed again with shallower rows, the variant kept only where it has
/// fewer triangles and no more failures ([`super::variants`]), unless
/// `params.row_variants` is off; then triangle pairs are re-meshed in patches
/// ([`super::patch`]) unless `params.pair_patches` is off; last, a face below the
/// condition-number target may take a core of a lower share ([`super::core_variant`])
/// unless `params.core_retry` is off.
pub fn mesh_domain(domain: &Domain, params: &MeshParams) -> Result<MeshOutcome> {
    params.validate(domain)?;
    let (first, refused) = super::ring_retry::mesh_repairing_rings(domain, params, mesh_once)?;
    if first.stats.transfinite || !params.recombine || !params.paved_row {
        return Ok(first);
    }
    let mut out = if params.row_variants && variants::wants_variants(&first.mesh) {
        variants::best_of(first, |factor| {
            let mut p = *params;
            p.row_depth = params.row_depth * factor;
            // The domain was validated above, with the same element size.
            p.validate_values()?;
            Ok(mesh_once(domain, &p, &refused)?.0)
        })?
    } else {
        first
    };
    // Not on faces above 5 %: the far pass won no pair on the example faces there, and on
    // the smallest it cost most (nx_piattello_face36, 25 elements: 9.1 -> 25.6 M
    // instructions).
    if params.far_pairs
        && out.stats.core_quads == 0
        && variants::above_target(&out.mesh.elements)
        && !variants::over_limit(&out.mesh.elements)
    {
        out.stats.requadded_pairs += remove_far_pairs(domain, params, &mut out);
    }
    if params.pair_patches {
        out.stats.requadded_pairs +=
            super::patch::remesh_triangle_pairs(domain, params, &mut out, mesh_domain);
    }
    core_variant::retry(domain, params, out, mesh_domain)
}

/// The last pass over a face still above the triangle target, after the variants
/// ([`super::requad::remove_far_triangle_pairs`]): the pairs removed.
fn remove_far_pairs(domain: &Domain, params: &MeshParams, out: &mut MeshOutcome) -> usize {
    let started = Instant::now();
    let frozen = domain.loop_point_count();
    let eg = params.element_size;
    let m = &mut out.mesh;
    // A memo of its own, as the passes of mesh_once share one: the kept meshing's stayed
    // there, and the long paths' polygons are others than the ones it judged.
    let mut judged = Judgements::new(eg);
    let pairs = remove_far_triangle_pairs(&mut m.nodes, &mut m.elements, frozen, eg, &mut judged);
    if pairs > 0 {
        // A path round a free node re-splits without it.
        drop_unused_nodes(&mut m.nodes, &mut m.elements, frozen);
    }
    out.after_late_pass(domain, pairs > 0, started);
    pairs
}

/// The lattice's angle for `domain`: the direction's mean over the loop nodes.
pub(super) fn face_angle(domain: &Domain, params: &MeshParams) -> Result<f64> {
    let samples: Vec<glam::DVec2> = domain.loops().flat_map(|l| l.iter().copied()).collect();
    let theta = params.direction.mean_angle(&samples);
    if !theta.is_finite() {
        return Err(Error::MeshingFailed(
            "the direction field gave a non-finite angle".to_string(),
        ));
    }
    Ok(theta)
}

/// One meshing of `domain` with `params` as given, both validated
/// ([`MeshParams::validate`]), no box ring round the loops `refused` lists (indices of
/// [`Domain::loops`]); with the rings it placed.
fn mesh_once(
    domain: &Domain,
    params: &MeshParams,
    refused: &[usize],
) -> Result<(MeshOutcome, super::ring_retry::Placed)> {
    super::check_mesh_size(domain.area(), params.element_size)?;
    let t_start = Instant::now();
    let eg = params.element_size;
    let mut times = PhaseTimes::default();
    let mut stats = MeshStats::default();

    let loops: Vec<&[glam::DVec2]> = domain.loops().collect();
    let loop_sizes: Vec<usize> = loops.iter().map(|l| l.len()).collect();
    let frozen: usize = loop_sizes.iter().sum();
    if frozen >= NO_NODE as usize {
        return Err(Error::MeshingFailed(format!(
            "{frozen} loop nodes do not fit 32-bit node indices"
        )));
    }
    if params.transfinite && params.recombine && domain.inner.is_empty() {
        if let Some(mut mesh) = transfinite_mesh(&domain.outer, eg) {
            mesh.name = domain.name.clone();
            stats.loop_nodes = frozen;
            stats.interior_points = mesh.nodes.len() - frozen;
            stats.transfinite = true;
            let short = short_loop_segments(&mesh.nodes, &loop_sizes, eg);
            stats.min_length = min_length_failures(&mesh.nodes, &mesh.elements, &short, frozen, eg);
            times.total_s = t_start.elapsed().as_secs_f64();
            return Ok((MeshOutcome { mesh, stats, times }, None));
        }
    }
    let theta = face_angle(domain, params)?;
    if params.cartesian_core && !matches!(params.direction, super::Direction::Field(_)) {
        if let Some(out) = super::cartesian::mesh_with_core(domain, params, theta, mesh_domain)? {
            return Ok((out, None));
        }
    }

    let t = Instant::now();
    let mut loop_segs = Vec::with_capacity(frozen);
    for l in &loops {
        for i in 0..l.len() {
            loop_segs.push((l[i], l[(i + 1) % l.len()]));
        }
    }
    let frame = super::boxring::Frame::new(loops[0][0], theta, eg);
    let mut rings: Vec<super::boxring::BoxRing> = Vec::new();
    // Node ids of each ring's points: the rows' points come first among the free nodes.
    let mut ring_ids: Vec<Vec<u32>> = Vec::new();
    let rows = if params.paved_row {
        let index = SegmentIndex::new(loop_segs, eg);
        if params.box_rings {
            rings = super::boxring::box_rings(&loops, &frame, &index, refused);
        }
        // A boxed hole gets its ring instead of a paved row.
        let paved: Vec<&[glam::DVec2]> = loops
            .iter()
            .enumerate()
            .filter(|(li, _)| !rings.iter().any(|r| r.loop_index == *li))
            .map(|(_, l)| *l)
            .collect();
        let mut rows = offset_rows(
            &paved,
            &index,
            params.row_depth * eg,
            0.7 * eg,
            1.3 * eg,
            (STRIP_MIN * eg, STRIP_MAX * eg),
        );
        // Rings sharing a side list its nodes each (bit for bit the same positions): one
        // node, whose id every ring sharing it keeps.
        let mut seen = std::collections::HashMap::new();
        for r in &rings {
            let ids = r
                .points
                .iter()
                .map(|p| {
                    *seen
                        .entry([p.x.to_bits(), p.y.to_bits()])
                        .or_insert_with(|| {
                            rows.points.push(*p);
                            (frozen + rows.points.len() - 1) as u32
                        })
                })
                .collect();
            ring_ids.push(ids);
            rows.segments.extend(r.segments());
        }
        rows
    } else {
        Rows::default()
    };
    let mut lattice = lattice_points(
        &loops,
        eg,
        theta,
        params.boundary_gap * eg,
        (&rows.segments, params.row_gap * eg),
    );
    if !rings.is_empty() {
        lattice.retain(|&p| !rings.iter().any(|r| r.covers(&frame, p)));
    }
    let mut interior = rows.points;
    interior.extend(lattice);
    times.placement_s = t.elapsed().as_secs_f64();
    if frozen + interior.len() >= NO_NODE as usize {
        return Err(Error::MeshingFailed(format!(
            "{} nodes do not fit 32-bit node indices",
            frozen + interior.len()
        )));
    }
    stats.loop_nodes = frozen;
    stats.interior_points = interior.len();

    let t = Instant::now();
    let mut points: Vec<glam::DVec2> = loops.iter().flat_map(|l| l.iter().copied()).collect();
    points.extend(interior);
    // An explicit ring's rectangle divides the triangulation, so the triangles inside it
    // are the ring's alone ([`super::boxring::take_ring_regions`]).
    let internal: Vec<[usize; 2]> = rings
        .iter()
        .zip(&ring_ids)
        .filter(|(r, _)| r.explicit)
        .flat_map(|(_, ids)| {
            (0..ids.len()).map(move |k| [ids[k] as usize, ids[(k + 1) % ids.len()] as usize])
        })
        .collect();
    let n_points = points.len();
    let tm = triangulate_with(points, &loop_sizes, &internal)?;
    times.triangulation_s = t.elapsed().as_secs_f64();
    stats.cdt_triangles = tm.tris.len();

    let t = Instant::now();
    let mut tm = tm;
    // Smoothing the triangulation first makes more neighbouring pairs convex, which leaves
    // recombination more quads to choose from. Measured over the example faces: 2.2 % ->
    // 1.5 % triangles with fewer size failures; smoothing only the paved rows' points
    // keeps the lattice more regular but leaves 2.0 % triangles.
    let t_pre = Instant::now();
    if params.recombine && params.presmooth_sweeps > 0 {
        let tris: Vec<super::Element> = tm
            .tris
            .iter()
            .map(|t| [t[0], t[1], t[2], NO_NODE])
            .collect();
        // Explicit rings' points stay on the lattice, where their quads were judged.
        let mut fixed = vec![false; tm.points.len()];
        for (r, ids) in rings.iter().zip(&ring_ids) {
            if r.explicit {
                ids.iter().for_each(|&v| fixed[v as usize] = true);
            }
        }
        let free: Vec<u32> = (frozen as u32..tm.points.len() as u32)
            .filter(|&v| !fixed[v as usize])
            .collect();
        smooth_nodes(&mut tm.points, &tris, &free, eg, params.presmooth_sweeps);
    }
    let presmooth_s = t_pre.elapsed().as_secs_f64();
    // The triangulation keeps every point here, so the ring ids hold.
    let ring_quads = if params.recombine && tm.points.len() == n_points {
        super::boxring::take_ring_regions(
            &rings,
            &ring_ids,
            &frame,
            &loops,
            &tm.points,
            &mut tm.tris,
        )
    } else {
        Vec::new()
    };
    let elements = if params.recombine {
        let (el, rs) = recombine(&mut tm, frozen, eg, &params.direction);
        stats.recombine = rs;
        el
    } else {
        tm.tris
            .iter()
            .map(|t| [t[0], t[1], t[2], NO_NODE])
            .collect()
    };
    times.recombination_s = t.elapsed().as_secs_f64() - presmooth_s;

    let t = Instant::now();
    let mut nodes = tm.points;
    let mut elements = elements;
    elements.extend(ring_quads);
    if params.recombine {
        stats.merged_triangle_pairs =
            migrate_triangles(&nodes, &mut elements, frozen, EARLY_MERGE_SCORE, false);
        stats.doublets = dissolve_doublets(&nodes, &mut elements, frozen);
    }
    let all = frozen..nodes.len();
    stats.smooth = smooth(&mut nodes, &elements, all, eg, params.smoothing_sweeps);
    if params.recombine {
        // Smoothing opens up walks that the raw recombined mesh refused: migrate again,
        // then move the triangles left apart and off the loops.
        // Smoothing will not run in full again, so these merges must come out near the
        // limits already (angle score 0.2: corners within 18..162 degrees), and the stars
        // they touch get a few more guarded sweeps.
        let late_merges = migrate_triangles(&nodes, &mut elements, frozen, LATE_MERGE_SCORE, false);
        stats.merged_triangle_pairs += late_merges;
        stats.relocation_steps = relocate_triangles(&nodes, &mut elements, frozen, eg);
        // Again after the moves, where anything changed: a migration that merges nothing
        // leaves every element as it was (each failed walk is undone exactly) and a
        // relocation that takes no step changes none, so the same call on the same nodes
        // and elements would merge nothing again.
        if late_merges > 0 || stats.relocation_steps > 0 {
            stats.merged_triangle_pairs +=
                migrate_triangles(&nodes, &mut elements, frozen, LATE_MERGE_SCORE, false);
        }
        // Pairs the greedy walks could not reach: backtracking walks whose quads are all
        // within the angle limits (rotor_face121 8 -> 6 triangles, one fewer failure).
        stats.merged_triangle_pairs +=
            migrate_triangles(&nodes, &mut elements, frozen, LATE_MERGE_SCORE, true);
        stats.doublets += dissolve_doublets(&nodes, &mut elements, frozen);
        let free = frozen..nodes.len();
        let s2 = smooth(&mut nodes, &elements, free, eg, 3);
        stats.smooth.moves += s2.moves;
        stats.smooth.sweeps += s2.sweeps;
        let free = frozen..nodes.len();
        stats.optimized_nodes = open_degenerate(&mut nodes, &elements, free, eg);
        let free = frozen..nodes.len();
        stats.optimized_nodes += optimize_failing(&mut nodes, &elements, free, eg, 1.0 / 3.0);
        stats.valence = regularize(&mut nodes, &mut elements, frozen, eg);
        let free = frozen..nodes.len();
        stats.orthogonal = orthogonalize(&mut nodes, &elements, free, eg);
        if params.shear_relax {
            stats.shear = super::shear::relax_shear_and_square(&mut nodes, &elements, frozen, eg);
        }
        stats.optimized_nodes +=
            super::lift::lift_elements(&mut nodes, &elements, frozen, eg, Target::MinLength);
        // One set of element judgements for the gate's pair pass and the one after it:
        // the second meets most of the first's polygons again ([`Judgements`]).
        let mut judged = Judgements::new(eg);
        let gate = split_failing_quads(&mut nodes, &mut elements, frozen, eg, &mut judged);
        (stats.gate_splits, stats.requadded_pairs) = (gate.split, gate.pairs);
        if stats.gate_splits > 0 {
            stats.relocation_steps += relocate_triangles(&nodes, &mut elements, frozen, eg);
        }
        // Still above 5 % triangles (issue 6's hard limit): pairs worth an irregular node or
        // a lower condition number, never a failing element ([`super::requad`]). Within the
        // limit: pairs worth a lower condition number, not an irregular node; within the
        // triangle target too, since crash analysts take a quad over a triangle pair
        // wherever it costs no failure (session 14: e_panel's explicit box rings left 22
        // triangles within the target, 4 after both passes; exhaust_face5 2 -> 0; no
        // other face changed).
        let any_triangle = elements.iter().any(|e| e[3] == NO_NODE);
        let late_pairs = if variants::over_limit(&elements) {
            Some(remove_triangle_pairs_over_limit as requad::Pairing)
        } else if any_triangle {
            Some(remove_triangle_pairs_above_target as requad::Pairing)
        } else {
            None
        };
        if let Some(pairing) = late_pairs {
            stats.requadded_pairs += pairing(&mut nodes, &mut elements, frozen, eg, &mut judged);
        }
        // Pairs left: re-split round a new node, in each meshing, so the row variants
        // compete with the result (nx_piattello_face36's 0.9 variant wins that way, 5 -> 3
        // triangles). Off where the far pass is (a core's zones).
        let round_new_node = if !params.far_pairs {
            None
        } else if variants::over_limit(&elements) {
            Some(requad::remove_pairs_round_new_node as requad::NewNodePairing)
        } else if elements.iter().any(|e| e[3] == NO_NODE) {
            Some(requad::remove_pairs_round_new_node_above_target as requad::NewNodePairing)
        } else {
            None
        };
        if let Some(pairing) = round_new_node {
            stats.requadded_pairs += pairing(&mut nodes, &mut elements, frozen, eg, &mut judged);
        }
    }
    if params.recombine {
        // Last, so no pass after it trades its fixes back: corners of elements outside the
        // angle limits, then of those failing max_edge, moved where no other failure
        // grows ([`super::lift`]).
        for target in [Target::Angle, Target::MaxEdge, Target::NearSquare] {
            stats.optimized_nodes +=
                super::lift::lift_elements(&mut nodes, &elements, frozen, eg, target);
        }
    }
    drop_unused_nodes(&mut nodes, &mut elements, frozen);
    let short = short_loop_segments(&nodes, &loop_sizes, eg);
    stats.min_length = min_length_failures(&nodes, &elements, &short, frozen, eg);
    times.smoothing_s = t.elapsed().as_secs_f64() + presmooth_s;

    times.total_s = t_start.elapsed().as_secs_f64();
    let mesh = domain.mesh(eg, nodes, elements);
    Ok((MeshOutcome { mesh, stats, times }, Some((frame, rings))))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::check::check_mesh;
    use crate::mesh::test_loops::{circle, rect};
    use glam::DVec2;

    #[test]
    fn plate_with_holes_is_valid_and_quad_dominant() {
        let domain = Domain {
            name: "plate".into(),
            outer: rect(100.0, 60.0, 5.0),
            inner: vec![
                circle(DVec2::new(30.0, 30.0), 6.0, 12),
                circle(DVec2::new(70.0, 25.0), 4.0, 8),
            ],
        };
        let out = mesh_domain(&domain, &MeshParams::new(5.0)).unwrap();
        check_mesh(&domain.to_face(5.0), &out.mesh).unwrap();
        let tri = out.mesh.triangle_count() as f64 / out.mesh.elements.len() as f64;
        assert!(tri < 0.05, "triangle share {tri}: {:?}", out.stats);
        // Loop nodes are untouched and first.
        assert_eq!(out.mesh.nodes[..domain.outer.len()], domain.outer[..]);
    }

    #[test]
    fn same_input_same_mesh_bit_for_bit() {
        let domain = Domain {
            name: "r".into(),
            outer: rect(40.0, 30.0, 4.0),
            inner: vec![circle(DVec2::new(20.0, 15.0), 5.0, 10)],
        };
        let mut p = MeshParams::new(4.0);
        p.direction = crate::mesh::domain::Direction::Axis(0.2);
        let a = mesh_domain(&domain, &p).unwrap();
        let b = mesh_domain(&domain, &p).unwrap();
        check_mesh(&domain.to_face(4.0), &a.mesh).unwrap();
        assert_eq!(a.mesh, b.mesh);
    }

    #[test]
    fn a_rectangle_goes_to_the_transfinite_mesher() {
        let domain = Domain {
            name: "rect".into(),
            outer: rect(30.0, 20.0, 2.5),
            inner: vec![],
        };
        let out = mesh_domain(&domain, &MeshParams::new(2.5)).unwrap();
        check_mesh(&domain.to_face(2.5), &out.mesh).unwrap();
        assert!(out.stats.transfinite);
        assert_eq!(out.mesh.triangle_count(), 0);
        assert_eq!(out.mesh.elements.len(), 12 * 8);
        let mut p = MeshParams::new(2.5);
        p.transfinite = false;
        let free = mesh_domain(&domain, &p).unwrap();
        assert!(!free.stats.transfinite);
        check_mesh(&domain.to_face(2.5), &free.mesh).unwrap();
    }

    #[test]
    fn triangulation_only_for_the_background_mesh() {
        let domain = Domain {
            name: "t".into(),
            outer: rect(20.0, 20.0, 2.0),
            inner: vec![],
        };
        let mut p = MeshParams::new(2.0);
        p.recombine = false;
        let out = mesh_domain(&domain, &p).unwrap();
        check_mesh(&domain.to_face(2.0), &out.mesh).unwrap();
        assert_eq!(out.mesh.quad_count(), 0);
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let domain = Domain {
            name: "bad".into(),
            outer: vec![DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)],
            inner: vec![],
        };
        assert!(mesh_domain(&domain, &MeshParams::new(1.0)).is_err());
        let ok = Domain {
            name: "ok".into(),
            outer: rect(10.0, 10.0, 1.0),
            inner: vec![],
        };
        assert!(mesh_domain(&ok, &MeshParams::new(f64::NAN)).is_err());
        let mut p = MeshParams::new(1.0);
        p.boundary_gap = -1.0;
        assert!(mesh_domain(&ok, &p).is_err());
    }
}
