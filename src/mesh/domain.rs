//! What the quad-dominant mesher is handed: the boolean face as plain loops, all frozen,
//! and the parameters that steer it.

use super::{Element, Mesh};
use crate::error::{Error, Result};
use crate::face::Face;
use crate::geom::circle::DEFAULT_CIRCLE_TOLERANCE;
use glam::DVec2;
use std::f64::consts::FRAC_PI_2;

/// The region to mesh: an outer loop and inner loops (box loops with the template's side
/// nodes, ring-only and non-washer holes). Every loop node is frozen: the mesh contains each
/// one, bit for bit, and no other node on any loop.
#[derive(Debug, Clone, PartialEq)]
pub struct Domain {
    pub name: String,
    /// Counter-clockwise, first point not repeated.
    pub outer: Vec<DVec2>,
    /// Any orientation, first point not repeated.
    pub inner: Vec<Vec<DVec2>>,
}

impl Domain {
    /// The mesh of this domain from its nodes (the loop points first, in order) and
    /// elements: no surface map, no zones, the outer loop's nodes the first ones.
    pub fn mesh(&self, element_size: f64, nodes: Vec<DVec2>, elements: Vec<Element>) -> Mesh {
        Mesh {
            name: self.name.clone(),
            element_size,
            nodes,
            xyz: None,
            elements,
            element_zone: Vec::new(),
            outer_nodes: (0..self.outer.len() as u32).collect(),
        }
    }

    /// The face's outer loop and all its holes as frozen loops (no washer handling).
    pub fn from_face(face: &Face) -> Domain {
        Domain {
            name: face.name.clone(),
            outer: face.outer.clone(),
            inner: face.holes.clone(),
        }
    }

    /// The domain as a face (for validation and for the invariant checker), with `eg`.
    pub fn to_face(&self, eg: f64) -> Face {
        let mut f = Face::new(eg);
        f.name = self.name.clone();
        f.outer = self.outer.clone();
        f.holes = self.inner.clone();
        f
    }

    /// All loops, outer first.
    pub fn loops(&self) -> impl Iterator<Item = &[DVec2]> {
        std::iter::once(self.outer.as_slice()).chain(self.inner.iter().map(|l| l.as_slice()))
    }

    /// The area between the outer loop and the holes.
    pub fn area(&self) -> f64 {
        crate::geom::polygon::region_area(self.loops())
    }

    pub fn loop_point_count(&self) -> usize {
        self.loops().map(|l| l.len()).sum()
    }
}

/// The mesh-flow direction the quads follow.
#[derive(Clone, Copy)]
pub enum Direction<'a> {
    /// The parameter axes.
    Uv,
    /// One axis for the whole face (the MOBB case, or a user crash direction), in radians
    /// from the u axis; only its value modulo 90 degrees matters.
    Axis(f64),
    /// A cross field: the angle (radians, modulo 90 degrees) of the cross at a point.
    Field(&'a dyn Fn(DVec2) -> f64),
}

impl std::fmt::Debug for Direction<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Direction::Uv => write!(f, "Uv"),
            Direction::Axis(a) => write!(f, "Axis({a})"),
            Direction::Field(_) => write!(f, "Field(..)"),
        }
    }
}

impl Direction<'_> {
    /// The cross angle at `p`, in [0, pi/2).
    pub fn angle_at(&self, p: DVec2) -> f64 {
        let a = match self {
            Direction::Uv => 0.0,
            Direction::Axis(a) => *a,
            Direction::Field(f) => f(p),
        };
        a.rem_euclid(FRAC_PI_2)
    }

    /// One axis standing for the whole face: the axis itself, or for a field the average
    /// of the crosses at `samples` in 4-theta space (paper-notes item 6: averaging the
    /// cross vectors themselves would turn 0 and 90 degrees into 45).
    pub fn mean_angle(&self, samples: &[DVec2]) -> f64 {
        match self {
            Direction::Field(_) => {
                let mut s = DVec2::ZERO;
                for &p in samples {
                    let t = 4.0 * self.angle_at(p);
                    s += DVec2::new(t.cos(), t.sin());
                }
                if s.length_squared() == 0.0 {
                    0.0
                } else {
                    (s.y.atan2(s.x) / 4.0).rem_euclid(FRAC_PI_2)
                }
            }
            _ => self.angle_at(DVec2::ZERO),
        }
    }
}

/// Parameters of [`super::quad_dominant::mesh_domain`].
#[derive(Debug, Clone, Copy)]
pub struct MeshParams<'a> {
    /// Eg, the target element size (> 0).
    pub element_size: f64,
    pub direction: Direction<'a>,
    /// Interior points are kept at least this many Eg from every loop segment.
    pub boundary_gap: f64,
    /// Pave one row of points `row_depth` Eg inside every loop before the lattice
    /// ([`super::paving`]); the lattice then keeps `row_gap` Eg from the rows.
    pub paved_row: bool,
    pub row_depth: f64,
    pub row_gap: f64,
    /// Mesh a hole-free four-sided face with equal opposite side counts by transfinite
    /// interpolation (all quads) instead ([`super::transfinite`]).
    pub transfinite: bool,
    /// Recombine triangles into quads; `false` gives the triangulation itself (the
    /// background mesh of the cross field).
    pub recombine: bool,
    /// Smoothing sweeps over the triangulation before recombination (0: none). Two, not
    /// three, since the valence and orthogonality passes follow: over the example faces
    /// 110 -> 98 triangles and 939 -> 922 failing elements, for less time; one or none
    /// gave more of both.
    pub presmooth_sweeps: usize,
    /// Smoothing sweeps over the interior nodes (0 turns smoothing off).
    pub smoothing_sweeps: usize,
    /// Mesh a small face left above 5 % triangles again with shallower rows and keep the
    /// better mesh ([`super::variants`]). The pipeline turns this off: on its boolean faces
    /// (boxes imprinted) the variant won on none of the example faces and cost about 3.5 %
    /// of the whole pipeline's work.
    pub row_variants: bool,
    /// On a single-axis direction, mesh the interior away from the loops as a Cartesian
    /// block of quads and only the rest with the mesher, on faces the core covers for the
    /// most part ([`super::cartesian`]).
    pub cartesian_core: bool,
    /// The least share of the face's area the core must cover to be used
    /// ([`super::cartesian::MIN_CORE_SHARE`] by default).
    pub core_min_share: f64,
    /// On a face meshed without a core and left below the condition-number target, mesh
    /// it again with a core of a lower share and keep the better ([`super::core_variant`]).
    pub core_retry: bool,
    /// After meshing, re-mesh the elements round a short path between two triangles as a
    /// patch with its boundary frozen, kept only where it has fewer triangles and nothing
    /// worse ([`super::patch`]). Off by default: over the example faces it took 82 -> 74
    /// triangles but brought no face under a target it missed (caxif_pm2_rotor_face301
    /// 20 -> 12 %, still above 5 %), and it made the small faces 2-5 times slower
    /// (rotor_face287 6.4 -> 23.8 ms, nx_piattello_face36 0.9 -> 4.0 ms) where it won
    /// nothing. Never on the patches themselves or a Cartesian core's zones (the face's
    /// own pass sees their triangles).
    pub pair_patches: bool,
    /// Give a small convex hole in an open part of the face a ring of points on a
    /// rectangle of the lattice instead of its paved row ([`super::boxring`]).
    pub box_rings: bool,
    /// Where a box ring's rectangle holds an element failing max_edge or an angle
    /// criterion, mesh the region round it anew with the hole's paved row and keep the
    /// better ([`super::ring_retry`]).
    pub ring_retry: bool,
    /// After the orthogonality pass, relax the regular part of the mesh as a whole and
    /// square it again, kept where the face gains near-square elements ([`super::shear`]).
    pub shear_relax: bool,
    /// Pair the triangles of a face left above the triangle target across longer paths,
    /// last ([`super::requad::remove_far_triangle_pairs`]), and those of a meshing left
    /// above 5 % round a new node ([`super::requad::remove_pairs_round_new_node`]). Off
    /// for a Cartesian core's zones and for patches, whose callers choose between
    /// meshings by their triangles.
    pub far_pairs: bool,
}

impl<'a> MeshParams<'a> {
    pub fn new(element_size: f64) -> MeshParams<'a> {
        MeshParams {
            element_size,
            direction: Direction::Uv,
            boundary_gap: 0.6,
            paved_row: true,
            row_depth: 1.0,
            row_gap: 0.7,
            transfinite: true,
            recombine: true,
            presmooth_sweeps: 2,
            smoothing_sweeps: 8,
            row_variants: true,
            cartesian_core: true,
            core_min_share: super::cartesian::MIN_CORE_SHARE,
            pair_patches: false,
            box_rings: true,
            ring_retry: true,
            shear_relax: true,
            far_pairs: true,
            core_retry: true,
        }
    }

    pub(crate) fn validate(&self, domain: &Domain) -> Result<()> {
        self.validate_values()?;
        domain
            .to_face(self.element_size)
            .validate(DEFAULT_CIRCLE_TOLERANCE)?;
        Ok(())
    }

    /// [`Self::validate`] without the domain: for a domain already validated at the same
    /// element size (a row-depth variant of the same face).
    pub(crate) fn validate_values(&self) -> Result<()> {
        let eg = self.element_size;
        if !(eg.is_finite() && eg > 0.0) {
            return Err(Error::InvalidElementSize(eg));
        }
        if !(self.boundary_gap.is_finite() && self.boundary_gap > 0.0 && self.boundary_gap < 1.5) {
            return Err(Error::MeshingFailed(format!(
                "boundary_gap must lie in (0, 1.5) Eg, got {}",
                self.boundary_gap
            )));
        }
        for (what, v) in [("row_depth", self.row_depth), ("row_gap", self.row_gap)] {
            if !(v.is_finite() && v > 0.0 && v <= 2.0) {
                return Err(Error::MeshingFailed(format!(
                    "{what} must lie in (0, 2] Eg, got {v}"
                )));
            }
        }
        if !(0.0..=1.0).contains(&self.core_min_share) {
            return Err(Error::MeshingFailed(format!(
                "core_min_share must lie in [0, 1], got {}",
                self.core_min_share
            )));
        }
        if let Direction::Axis(a) = self.direction {
            if !a.is_finite() {
                return Err(Error::MeshingFailed(format!(
                    "direction axis must be finite, got {a}"
                )));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_angle_of_a_field_is_taken_in_4_theta_space() {
        let near_zero = |p: DVec2| FRAC_PI_2 + 0.02 * (p.x / 30.0).sin();
        let pts: Vec<DVec2> = (0..200).map(|i| DVec2::new(i as f64, 0.0)).collect();
        let m = Direction::Field(&near_zero).mean_angle(&pts);
        let dev = m.min(FRAC_PI_2 - m);
        assert!(dev < 0.02, "{m}");
        // 0 and 90 degrees are one cross: their mean is not 45.
        let split = |p: DVec2| if p.x < 100.0 { 0.0 } else { FRAC_PI_2 };
        let m = Direction::Field(&split).mean_angle(&pts);
        assert!(m.min(FRAC_PI_2 - m) < 1e-9, "{m}");
    }

    #[test]
    fn a_core_share_outside_0_1_is_named_in_the_error() {
        for share in [-0.5, 1.5, f64::NAN] {
            let mut p = MeshParams::new(1.0);
            p.core_min_share = share;
            let e = p.validate_values().unwrap_err().to_string();
            assert!(e.contains("core_min_share"), "{share}: {e}");
        }
        assert!(MeshParams::new(1.0).validate_values().is_ok());
    }
}
