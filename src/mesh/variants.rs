//! Placement variants for faces the first placement leaves above a triangle limit (issue
//! 6). On a small face one row point more or less in a narrow gap decides whether a strip
//! section's segment counts pair up, and the outcome follows no parameter monotonically, so
//! the mesher meshes the face again with other rows ([`VARIANTS`]) and keeps a variant only
//! where it has fewer triangles and no more failing elements in min_length, max_edge, the
//! angle criteria or any criterion, no more touching triangles and a condition number
//! (eq. 18) no lower: a triangle is never traded for a failing element.
//!
//! First tier (row depth 0.9, faces below 150 elements above 5 %), measured with the
//! mesher bench: caxif_pm2_rotor_face121 6 -> 4 triangles of 126 (5.04 -> 3.17 %, failing
//! elements 52 -> 43). Deeper rows (1.05-1.2 Eg) alone only ever won with more failures on
//! these faces. Second tier (other row depths and lattice gaps, faces below 700 elements
//! above 0.5 %): over the example faces, after the patches of [`super::patch`], 74 -> 64
//! triangles, failing elements 912 -> 904 (min_length 748 -> 743, angle 93 -> 89; see
//! [`VARIANTS`]), and no face fails more in any group.
//!
//! The cost is a whole meshing per variant tried: the second tier tries up to four, on
//! every face of fewer than 700 elements above 0.5 % (16 of the 32 example faces), and on
//! 12 of them none is kept: the mesher's instructions over the example faces 2 362.5 M
//! -> 4 236.5 M (+79 %; callgrind on examples/mesh_faces), those faces 2-10 times their
//! time. A trade of speed for triangles: [`VARIANTS`] without its last four entries is
//! the first tier alone.
//! The pipeline does without ([`super::MeshParams::row_variants`] off): on its boolean
//! faces, with the boxes imprinted, the first tier re-meshed 5 of the 32 example faces and
//! won on none, for 3.5 % of the pipeline's work. Nor do a Cartesian core's zones get the
//! second tier ([`super::cartesian`] varies their rows itself).

use super::quad_dominant::MeshOutcome;
use super::MeshParams;
use super::{Mesh, NO_NODE};
use crate::quality::report::evaluate;
use crate::quality::{element_failures, Thresholds, CRITERION_NAMES};

/// One re-meshing tried on a face its first mesh leaves above a triangle limit: the row
/// depth as a factor of the requested one, the lattice's gap from the rows and from the
/// loops (in Eg, `None`: as requested); tried only on faces of fewer than
/// `max_elements` elements above `limit_percent` triangles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variant {
    pub depth_factor: f64,
    pub row_gap: Option<f64>,
    pub boundary_gap: Option<f64>,
    pub max_elements: usize,
    pub limit_percent: f64,
}

impl Variant {
    /// `params` with this variant's placement.
    pub fn apply(&self, params: &mut MeshParams) {
        params.row_depth *= self.depth_factor;
        if let Some(g) = self.row_gap {
            params.row_gap = g;
        }
        if let Some(g) = self.boundary_gap {
            params.boundary_gap = g;
        }
    }

    /// Whether `mesh` is a face this variant is for.
    fn wanted_by(&self, mesh: &Mesh) -> bool {
        let n = mesh.elements.len();
        n > 0
            && n < self.max_elements
            && 100.0 * mesh.triangle_count() as f64 > self.limit_percent * n as f64
    }
}

/// Faces with at least this many elements keep their first mesh in the first tier: a
/// variant costs a whole meshing, and on larger faces the walks have room to pair
/// triangles up themselves.
pub const SMALL_FACE_ELEMENTS: usize = 150;

/// Faces with at least this many elements keep their first mesh in the second tier.
pub const MEDIUM_FACE_ELEMENTS: usize = 700;

/// The triangle share (percent) above which a small face gets the first tier.
const TRIANGLE_LIMIT_PERCENT: f64 = 5.0;

/// The triangle share (percent) above which a face gets the second tier: Gmsh's
/// Blossom meshes none on most example faces, and the limit is Gmsh's share plus
/// half a point.
const SECOND_LIMIT_PERCENT: f64 = 0.5;

const fn second(depth_factor: f64, row_gap: f64, boundary_gap: f64) -> Variant {
    Variant {
        depth_factor,
        row_gap: Some(row_gap),
        boundary_gap: Some(boundary_gap),
        max_elements: MEDIUM_FACE_ELEMENTS,
        limit_percent: SECOND_LIMIT_PERCENT,
    }
}

/// The variants in the order tried; the search ends once the face is within the limit of
/// every variant left. First tier: the row 0.9 as deep on small faces above 5 % (0.8 was
/// a second try; after the valence and orthogonality passes it won on no example face,
/// and each try costs a whole meshing). Second tier, on faces of fewer than 700 elements
/// above 0.5 %: whether a narrow gap's counts pair up depends on where the row and the
/// lattice's first points fall, chaotically, so a few placements with the lattice nearer
/// the rows (row gap 0.5 instead of 0.7 Eg) and rows of other depths are tried. Over the
/// example faces a sweep of row depth 0.8-1.3 x row gap 0.5-0.8 x boundary gap 0.5-0.8
/// (96 placements per face) kept these four, each on one face and no two on the same:
/// sw_sheet_assy_face39 6 -> 2 triangles (1.3, 0.5, 0.5), caxif_pm2_rotor_face143 2 -> 0
/// (1.2, 0.5, 0.7), caxif_as1_lbracket_face2 2 -> 0 (1.0, 0.5, 0.8),
/// sw_sheet_assy_face1589 4 -> 2 (1.1, 0.5, 0.6); (1.0, 0.8, 0.6) won only on
/// exhaust_face5, at 0.31 % within the limit. No placement of the sweep was kept on the
/// other faces above 0.5 %, which pay four meshings for nothing.
pub const VARIANTS: [Variant; 5] = [
    Variant {
        depth_factor: 0.9,
        row_gap: None,
        boundary_gap: None,
        max_elements: SMALL_FACE_ELEMENTS,
        limit_percent: TRIANGLE_LIMIT_PERCENT,
    },
    second(1.3, 0.5, 0.5),
    second(1.2, 0.5, 0.7),
    second(1.0, 0.5, 0.8),
    second(1.1, 0.5, 0.6),
];

/// The variants tried: with `second_tier` off only the first tier's (a Cartesian core's
/// zones, which [`super::cartesian`] meshes again with rows of its own: the second tier
/// there, judged per zone, made voron_mic6_bed300_face10 fail 20 -> 27 elements).
fn tried(second_tier: bool) -> &'static [Variant] {
    if second_tier {
        &VARIANTS
    } else {
        &VARIANTS[..1]
    }
}

/// Whether some variant is for `mesh` (`second_tier`: [`tried`]).
pub fn wants_variants(mesh: &Mesh, second_tier: bool) -> bool {
    tried(second_tier).iter().any(|v| v.wanted_by(mesh))
}

/// Failure counts of a mesh, as the mesher bench reports them: min_length, max_edge, any
/// angle criterion, any criterion at all, triangles sharing an edge with another triangle.
/// (Single secondary criteria such as taper or aspect ratio count through "any": a variant
/// with fewer failing elements overall may trade one of them for another.)
#[derive(Debug, Clone, PartialEq)]
struct Failures {
    min_length: usize,
    max_edge: usize,
    angle: usize,
    any: usize,
    touching: usize,
    /// Eq. 18's condition number (0 where the report has none).
    condition: f64,
}

impl Failures {
    fn of(mesh: &Mesh) -> Failures {
        let bit = |name: &str| {
            CRITERION_NAMES
                .iter()
                .position(|n| *n == name)
                .map_or(0, |i| 1u16 << i)
        };
        let (min_length, max_edge) = (bit("min_length"), bit("max_edge"));
        let angle = CRITERION_NAMES
            .iter()
            .enumerate()
            .filter(|(_, n)| n.contains("angle"))
            .fold(0u16, |m, (i, _)| m | (1 << i));
        let mut f = Failures {
            min_length: 0,
            max_edge: 0,
            angle: 0,
            any: 0,
            touching: touching_triangles(mesh),
            condition: evaluate(mesh, &Thresholds::default())
                .condition_number
                .unwrap_or(0.0),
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
    fn no_worse_than(&self, other: &Failures) -> bool {
        self.min_length <= other.min_length
            && self.max_edge <= other.max_edge
            && self.angle <= other.angle
            && self.any <= other.any
            && self.touching <= other.touching
            && self.condition >= other.condition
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

/// Keeps the better of the meshes `first` and those `remesh` makes for each variant of
/// [`VARIANTS`] (or the first tier's alone, `second_tier` off: [`tried`]) whose face `first`'s mesh (or the best since) is (module doc), stopping
/// once no variant left is for it. A variant is kept only with fewer triangles, no more
/// failing elements in any group of [`Failures`], no more touching triangles and a
/// condition number (eq. 18) no lower. Every mesh's time counts in the returned total.
pub fn best_of<E>(
    first: MeshOutcome,
    second_tier: bool,
    mut remesh: impl FnMut(&Variant) -> Result<MeshOutcome, E>,
) -> Result<MeshOutcome, E> {
    let mut best = first;
    let mut best_failures = Failures::of(&best.mesh);
    let mut total_s = best.times.total_s;
    let variants = tried(second_tier);
    for (i, v) in variants.iter().enumerate() {
        if !variants[i..].iter().any(|w| w.wanted_by(&best.mesh)) {
            break;
        }
        if !v.wanted_by(&best.mesh) {
            continue;
        }
        let alt = remesh(v)?;
        total_s += alt.times.total_s;
        if alt.mesh.triangle_count() >= best.mesh.triangle_count() {
            continue;
        }
        let f = Failures::of(&alt.mesh);
        if f.no_worse_than(&best_failures) {
            best = alt;
            best_failures = f;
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
        assert!(wants_variants(&apart, false));
        assert!(!wants_variants(
            &mesh(vec![[0, 1, 2, 3], [1, 4, 5, 2]]),
            true
        ));
    }

    #[test]
    fn a_variant_must_be_no_worse_in_every_count() {
        let base = Failures {
            min_length: 5,
            max_edge: 2,
            angle: 3,
            any: 8,
            touching: 0,
            condition: 0.5,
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
        let more_angle = Failures {
            angle: 4,
            ..fewer.clone()
        };
        assert!(!more_angle.no_worse_than(&base));
        let lower_condition = Failures {
            condition: 0.4,
            ..fewer
        };
        assert!(!lower_condition.no_worse_than(&base));
    }
}
