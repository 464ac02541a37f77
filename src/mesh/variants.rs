//! Row-depth variants for small faces the first placement leaves above the 5 % triangle
//! limit (issue 6). On a face of a few dozen elements one row point more or less in a
//! narrow gap decides whether a strip section's segment counts pair up, and the outcome
//! does not follow the depth monotonically, so the mesher meshes the face again with the
//! row a little shallower and keeps a variant only where it has fewer triangles and no
//! more failing elements in min_length, max_edge, the angle criteria or any criterion,
//! and no more touching triangles: a triangle is never traded for a failing element.
//!
//! Measured with the mesher bench: caxif_pm2_rotor_face121 6 -> 4 triangles of 126 (5.04
//! -> 3.17 %, failing elements 52 -> 43); when it came in (before the valence and
//! orthogonality passes) also caxif_pm2_rotor_face301 5 -> 3 of 26, which no longer wins.
//! Deeper rows (1.05-1.2 Eg) only ever won with more failures on these faces.
//!
//! The cost is one more meshing of the faces that get variants, all small (rotor_face121
//! about 3.8 -> 6.9 ms; nx_piattello_face36 pays it for nothing, no variant is no worse
//! there); faces within the limit or of 150 elements and more pay nothing.
//!
//! The pipeline does without ([`super::MeshParams::row_variants`] off): on its boolean
//! faces, with the boxes imprinted, the variant re-meshed 5 of the 32 example faces and won
//! on none, for 3.5 % of the pipeline's work.

use super::quad_dominant::MeshOutcome;
use super::{Mesh, NO_NODE};
use crate::quality::{element_failures, Thresholds, CRITERION_NAMES};

/// Faces with at least this many elements keep their first mesh: a variant costs a whole
/// meshing, and on larger faces the walks have room to pair triangles up themselves.
pub const SMALL_FACE_ELEMENTS: usize = 150;

/// Row depths tried, as factors of the requested one, in this order (the first variant
/// that brings the face within the limit ends the search). 0.8 was a second try; after the
/// valence and orthogonality passes it won on no example face, and each try costs a whole
/// meshing (the 1.5-million-element batch spent 13 % of its time in two tries).
pub const DEPTH_FACTORS: [f64; 1] = [0.9];

/// The triangle share (percent) above which a small face gets variants.
const TRIANGLE_LIMIT_PERCENT: f64 = 5.0;

/// The triangle share (percent) above which a face may trade condition number for fewer
/// triangles ([`super::requad::remove_triangle_pairs_above_target`]): issue 6's "Gmsh's
/// Blossom plus 0.5 point", Blossom's own share being near 0 on faces like ours.
pub const TRIANGLE_TARGET_PERCENT: f64 = 0.5;

/// Whether `mesh` is a small face above the triangle limit.
pub fn wants_variants(mesh: &Mesh) -> bool {
    mesh.elements.len() < SMALL_FACE_ELEMENTS && over_limit(&mesh.elements)
}

/// Whether more than 5 % of `elements` are triangles.
pub fn over_limit(elements: &[super::Element]) -> bool {
    triangles_above(elements, TRIANGLE_LIMIT_PERCENT)
}

/// Whether more than [`TRIANGLE_TARGET_PERCENT`] of `elements` are triangles.
pub fn above_target(elements: &[super::Element]) -> bool {
    triangles_above(elements, TRIANGLE_TARGET_PERCENT)
}

fn triangles_above(elements: &[super::Element], percent: f64) -> bool {
    let n = elements.len();
    let tris = elements.iter().filter(|e| e[3] == NO_NODE).count();
    n > 0 && 100.0 * tris as f64 > percent * n as f64
}

/// Failure counts of a mesh, as the mesher bench reports them: min_length, max_edge, any
/// angle criterion, any criterion at all, triangles sharing an edge with another triangle.
/// (Single secondary criteria such as taper or aspect ratio count through "any": a variant
/// with fewer failing elements overall may trade one of them for another.)
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Failures {
    pub(super) min_length: usize,
    pub(super) max_edge: usize,
    pub(super) angle: usize,
    pub(super) any: usize,
    pub(super) touching: usize,
}

/// The bits of [`element_failures`]' masks for min_length, max_edge and any angle
/// criterion.
pub(super) fn failure_bits() -> (u16, u16, u16) {
    let bit = |name: &str| {
        CRITERION_NAMES
            .iter()
            .position(|n| *n == name)
            .map_or(0, |i| 1u16 << i)
    };
    let angle = CRITERION_NAMES
        .iter()
        .enumerate()
        .filter(|(_, n)| n.contains("angle"))
        .fold(0u16, |m, (i, _)| m | (1 << i));
    (bit("min_length"), bit("max_edge"), angle)
}

impl Failures {
    pub(super) fn of(mesh: &Mesh) -> Failures {
        let (min_length, max_edge, angle) = failure_bits();
        let mut f = Failures {
            min_length: 0,
            max_edge: 0,
            angle: 0,
            any: 0,
            touching: touching_triangles(mesh),
        };
        for m in element_failures(mesh, &Thresholds::default()) {
            f.min_length += usize::from(m & min_length != 0);
            f.max_edge += usize::from(m & max_edge != 0);
            f.angle += usize::from(m & angle != 0);
            f.any += usize::from(m != 0);
        }
        f
    }

    /// No count above `other`'s.
    pub(super) fn no_worse_than(&self, other: &Failures) -> bool {
        self.min_length <= other.min_length
            && self.max_edge <= other.max_edge
            && self.angle <= other.angle
            && self.any <= other.any
            && self.touching <= other.touching
    }
}

/// Triangles sharing an edge with another triangle (sorted edge list: no hashing order).
fn touching_triangles(mesh: &Mesh) -> usize {
    let mut edges: Vec<(u32, u32, usize)> = Vec::new();
    for (i, e) in mesh.elements.iter().enumerate() {
        if e[3] != NO_NODE {
            continue;
        }
        for k in 0..3 {
            let (a, b) = (e[k], e[(k + 1) % 3]);
            edges.push((a.min(b), a.max(b), i));
        }
    }
    edges.sort_unstable();
    let mut touching = vec![false; mesh.elements.len()];
    for w in edges.windows(2) {
        if w[0].0 == w[1].0 && w[0].1 == w[1].1 {
            touching[w[0].2] = true;
            touching[w[1].2] = true;
        }
    }
    touching.iter().filter(|&&t| t).count()
}

/// Keeps the better of the meshes `first` and those `remesh` makes for each depth factor
/// of [`DEPTH_FACTORS`] (module doc), stopping once within the limit. Every mesh's time
/// counts in the returned total.
pub fn best_of<E>(
    first: MeshOutcome,
    mut remesh: impl FnMut(f64) -> Result<MeshOutcome, E>,
) -> Result<MeshOutcome, E> {
    let mut best = first;
    // Worked out only for a variant with fewer triangles: most variants have as many or
    // more and are dropped on that alone.
    let mut best_failures: Option<Failures> = None;
    let mut total_s = best.times.total_s;
    for factor in DEPTH_FACTORS {
        if !wants_variants(&best.mesh) {
            break;
        }
        let alt = remesh(factor)?;
        total_s += alt.times.total_s;
        if alt.mesh.triangle_count() >= best.mesh.triangle_count() {
            continue;
        }
        let f = Failures::of(&alt.mesh);
        if f.no_worse_than(best_failures.get_or_insert_with(|| Failures::of(&best.mesh))) {
            best = alt;
            best_failures = Some(f);
        }
    }
    best.times.total_s = total_s;
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mesh(elements: Vec<[u32; 4]>) -> Mesh {
        Mesh {
            name: "t".into(),
            element_size: 1.0,
            nodes: vec![
                glam::DVec2::new(0.0, 0.0),
                glam::DVec2::new(1.0, 0.0),
                glam::DVec2::new(1.0, 1.0),
                glam::DVec2::new(0.0, 1.0),
                glam::DVec2::new(2.0, 0.0),
                glam::DVec2::new(2.0, 1.0),
            ],
            xyz: None,
            elements,
            element_zone: Vec::new(),
            outer_nodes: Vec::new(),
        }
    }

    #[test]
    fn touching_triangles_share_an_edge() {
        let two = mesh(vec![[0, 1, 2, NO_NODE], [0, 2, 3, NO_NODE], [1, 4, 5, 2]]);
        assert_eq!(touching_triangles(&two), 2);
        let apart = mesh(vec![[0, 1, 2, 3], [1, 4, 5, NO_NODE]]);
        assert_eq!(touching_triangles(&apart), 0);
        assert!(wants_variants(&apart));
        assert!(!wants_variants(&mesh(vec![[0, 1, 2, 3], [1, 4, 5, 2]])));
    }

    #[test]
    fn a_variant_must_be_no_worse_in_every_count() {
        let base = Failures {
            min_length: 5,
            max_edge: 2,
            angle: 3,
            any: 8,
            touching: 0,
        };
        assert!(base.no_worse_than(&base));
        let fewer = Failures {
            min_length: 4,
            any: 7,
            ..base.clone()
        };
        assert!(fewer.no_worse_than(&base));
        let touching = Failures {
            touching: 2,
            ..fewer.clone()
        };
        assert!(!touching.no_worse_than(&base));
        let more_angle = Failures { angle: 4, ..fewer };
        assert!(!more_angle.no_worse_than(&base));
    }
}
