//! The Cartesian core tried once more, at a lower share, on a face meshed without one that
//! falls short of issue 6's condition-number target (eq. 18, 0.95).
//!
//! The core ([`super::cartesian`]) is taken outright only where it covers most of the face
//! ([`super::cartesian::MIN_CORE_SHARE`]): below that share some figure lost on most faces
//! (the strips where the core meets boundaries whose spacing is not Eg take the count
//! difference in triangles or short elements). Some faces with less core still gain on every
//! figure, so a face left below the target whose core would cover at least [`RETRY_SHARE`]
//! is meshed again with it, and the core mesh is kept only where it has no more triangles,
//! fails no Table I group more often (min_length, max_edge, the angles, any criterion), has
//! no more touching triangles and no larger share of irregular free nodes, and its
//! condition number is higher: a figure is never traded for another.
//!
//! Only where most of the outer loop runs along the lattice's axes ([`ALIGNED_SHARE`]): the
//! strip between a curved or slanted loop and the core takes the turn in triangles.
//!
//! Measured over the example faces (examples/mesh_faces, irregular_faces, pipeline_faces):
//! sw_sheet_assy_face1589 (core share 0.62) condition number 0.931 -> 0.972, irregular free
//! nodes 3.2 -> 2.1 %, the same triangles and failures, in the bench setup and in the
//! pipeline alike. Without the axis rule three more faces were meshed again and each lost a
//! figure with the core (exhaust_face5, share 0.47: 0 -> 16 triangles;
//! sw_sheet_assy_face1599, 0.44: 5 -> 9; sw_sheet_assy_face39, 0.61: condition number
//! 0.932 -> 0.915). Faces at the target, with less core or a turning outer loop pay
//! nothing.

use super::domain::{Direction, Domain, MeshParams};
use super::quad_dominant::MeshOutcome;
use super::variants::Failures;
use super::{corners, Mesh};
use crate::error::Result;
use crate::quality::report::mesh_condition_number;
use crate::quality::Thresholds;
use glam::DVec2;

/// Least share of the face's area the retried core must cover. The example faces below the
/// target with a core of 0.44 to 0.62 were retried; the axis-aligned ones with less core
/// lose with it (measured at 0.1: caxif_as1_lbracket_face2, 0.23, condition number 0.886
/// -> 0.881 and 2 triangles more; a_flange, 0.15, 0.926 -> 0.843; b_lbracket, 0.14, 0.864
/// -> 0.831: on narrow faces the core's corners cost irregular nodes), so the second
/// meshing would be spent for nothing.
pub const RETRY_SHARE: f64 = 0.4;

/// Least share of the outer loop's length that must run along the lattice's axes (within
/// [`AXIS_TOLERANCE_DEG`]) for the retry: where the outer loop is curved or slanted the
/// strip between it and the core takes the turn in triangles and short elements, and the
/// three example faces the retry meshed for nothing have 0.15 (exhaust_face5), 0.58
/// (sw_sheet_assy_face1599) and 0.74 (face39), against face1589's 1.0: they paid 267 M of
/// the 2 781 M quick-profile instructions over the faces for the second meshing.
pub const ALIGNED_SHARE: f64 = 0.9;

/// How far (degrees) a segment may turn from the nearer lattice axis and still run along it.
pub const AXIS_TOLERANCE_DEG: f64 = 5.0;

/// Issue 6's per-face target for eq. 18's condition number.
pub const CONDITION_TARGET: f64 = 0.95;

/// `out`, or the face meshed with a core of at least [`RETRY_SHARE`] where that is better in
/// the module doc's terms. Only where the retry and the core are on, the face has no core
/// and its share threshold is above [`RETRY_SHARE`], the direction is one axis (a field
/// has no lattice for a core), the outer loop runs along the lattice's axes
/// ([`ALIGNED_SHARE`]) and the condition number is below the target; the second
/// meshing's time counts in the total either way.
pub fn retry(
    domain: &Domain,
    params: &MeshParams,
    out: MeshOutcome,
    mesh_zone: fn(&Domain, &MeshParams) -> Result<MeshOutcome>,
) -> Result<MeshOutcome> {
    let wanted = params.core_retry
        && params.cartesian_core
        && params.core_min_share > RETRY_SHARE
        && out.stats.core_quads == 0
        && !out.stats.transfinite
        && !matches!(params.direction, Direction::Field(_));
    if !wanted {
        return Ok(out);
    }
    let theta = super::quad_dominant::face_angle(domain, params)?;
    if along_axes(&domain.outer, theta) < ALIGNED_SHARE {
        return Ok(out);
    }
    let base_condition = condition_number(&out.mesh);
    if base_condition >= CONDITION_TARGET {
        return Ok(out);
    }
    let mut p = *params;
    p.core_min_share = RETRY_SHARE;
    let most = Some(out.mesh.triangle_count());
    let Some(mut alt) =
        super::cartesian::mesh_with_core_within(domain, &p, theta, mesh_zone, most)?
    else {
        return Ok(out);
    };
    let frozen = domain.loop_point_count();
    let total_s = out.times.total_s + alt.times.total_s;
    let mut kept = if better(&alt.mesh, &out.mesh, base_condition, frozen) {
        alt.times = out.times;
        alt
    } else {
        out
    };
    kept.times.total_s = total_s;
    Ok(kept)
}

/// Whether `alt` beats `base` (both meshes of one face, `frozen` loop nodes first; the
/// condition number of `base` given): no more triangles, no failure count above, no larger
/// irregular share, a higher condition number.
fn better(alt: &Mesh, base: &Mesh, base_condition: f64, frozen: usize) -> bool {
    alt.triangle_count() <= base.triangle_count()
        && condition_number(alt) > base_condition
        && Failures::of(alt).no_worse_than(&Failures::of(base))
        && irregular_share(alt, frozen) <= irregular_share(base, frozen)
}

/// The share of the length of loop `l` whose segments lie within [`AXIS_TOLERANCE_DEG`] of
/// an axis of the lattice at angle `theta` (radians).
fn along_axes(l: &[DVec2], theta: f64) -> f64 {
    let (mut along, mut total) = (0.0, 0.0);
    for (k, &a) in l.iter().enumerate() {
        let d = l[(k + 1) % l.len()] - a;
        let len = d.length();
        let turn = (d.y.atan2(d.x) - theta).to_degrees().rem_euclid(90.0);
        if turn.min(90.0 - turn) <= AXIS_TOLERANCE_DEG {
            along += len;
        }
        total += len;
    }
    if total > 0.0 {
        along / total
    } else {
        0.0
    }
}

/// Eq. 18 with the default weights (0 where a term is 0), the quality report's figure
/// without the rest of the report.
fn condition_number(mesh: &Mesh) -> f64 {
    mesh_condition_number(mesh, &Thresholds::default().condition_weights).unwrap_or(0.0)
}

/// The share of free nodes (every node from `frozen` on, none of them on a loop) whose edge
/// valence is not 4, as the mesher bench counts interior nodes.
fn irregular_share(mesh: &Mesh, frozen: usize) -> f64 {
    let mut edges: Vec<(u32, u32)> = Vec::with_capacity(4 * mesh.elements.len());
    for e in &mesh.elements {
        let c = corners(e);
        for k in 0..c.len() {
            let (a, b) = (c[k], c[(k + 1) % c.len()]);
            edges.push((a.min(b), a.max(b)));
        }
    }
    edges.sort_unstable();
    edges.dedup();
    let mut valence = vec![0u32; mesh.nodes.len()];
    for &(a, b) in &edges {
        valence[a as usize] += 1;
        valence[b as usize] += 1;
    }
    let free = &valence[frozen.min(valence.len())..];
    let used = free.iter().filter(|&&v| v > 0).count();
    let irregular = free.iter().filter(|&&v| v > 0 && v != 4).count();
    irregular as f64 / used.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::NO_NODE;

    /// A 3 x 3 grid of unit squares (16 nodes, the 12 on the rim first as loop nodes), then
    /// `centre` moved to `at`.
    fn grid() -> Mesh {
        let mut nodes = Vec::new();
        let rim = [
            (0, 0),
            (1, 0),
            (2, 0),
            (3, 0),
            (3, 1),
            (3, 2),
            (3, 3),
            (2, 3),
            (1, 3),
            (0, 3),
            (0, 2),
            (0, 1),
        ];
        let inner = [(1, 1), (2, 1), (2, 2), (1, 2)];
        let mut id = std::collections::HashMap::new();
        for &(i, j) in rim.iter().chain(&inner) {
            id.insert((i, j), nodes.len() as u32);
            nodes.push(DVec2::new(i as f64, j as f64));
        }
        let mut elements = Vec::new();
        for j in 0..3 {
            for i in 0..3 {
                elements.push([
                    id[&(i, j)],
                    id[&(i + 1, j)],
                    id[&(i + 1, j + 1)],
                    id[&(i, j + 1)],
                ]);
            }
        }
        Mesh {
            name: "grid".into(),
            element_size: 1.0,
            nodes,
            xyz: None,
            elements,
            element_zone: Vec::new(),
            outer_nodes: (0..12).collect(),
        }
    }

    #[test]
    fn a_grid_is_regular_and_a_split_quad_is_not() {
        let g = grid();
        assert_eq!(irregular_share(&g, 12), 0.0);
        // The centre quad split on its diagonal: two of the four free nodes get a fifth
        // edge.
        let mut split = g.clone();
        let c = split.elements[4];
        split.elements[4] = [c[0], c[1], c[2], NO_NODE];
        split.elements.push([c[0], c[2], c[3], NO_NODE]);
        assert_eq!(irregular_share(&split, 12), 0.5);
        // The split has more triangles and a lower condition number: never better; the
        // grid is better than the split only if it is strictly better in condition number,
        // which it is (M_qd 1 against 8/10).
        let c = |m: &Mesh| condition_number(m);
        assert!(!better(&split, &g, c(&g), 12));
        assert!(better(&g, &split, c(&split), 12));
        // A mesh is not better than itself: the condition number must rise.
        assert!(!better(&g, &g, c(&g), 12));
    }

    #[test]
    fn a_rectangle_runs_along_its_axes_and_a_rhombus_does_not() {
        let rect = [
            DVec2::new(0.0, 0.0),
            DVec2::new(4.0, 0.0),
            DVec2::new(4.0, 1.0),
            DVec2::new(0.0, 1.0),
        ];
        assert_eq!(along_axes(&rect, 0.0), 1.0);
        // Turned 30 degrees against the lattice: no side within 5 degrees of an axis.
        assert_eq!(along_axes(&rect, 30f64.to_radians()), 0.0);
        // Turned a whole quarter: the same axes.
        assert_eq!(along_axes(&rect, 90f64.to_radians()), 1.0);
        // Two of four unit sides slanted 45 degrees (a parallelogram on the x axis).
        let slanted = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0 + 0.5f64.sqrt(), 0.5f64.sqrt()),
            DVec2::new(0.5f64.sqrt(), 0.5f64.sqrt()),
        ];
        assert!((along_axes(&slanted, 0.0) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn a_sheared_interior_loses_to_the_square_one() {
        let g = grid();
        let mut sheared = g.clone();
        for p in &mut sheared.nodes[12..] {
            p.x += 0.3 * (p.y - 1.5);
        }
        let (cs, cg) = (condition_number(&sheared), condition_number(&g));
        assert!(cs < cg);
        assert!(better(&g, &sheared, cs, 12));
        assert!(!better(&sheared, &g, cg, 12));
    }
}
