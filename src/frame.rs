//! Meshing a face in another frame of its parameters, s = A ((u, v) - o), and bringing the
//! result back. Two reasons share it: a face far from the origin is meshed relative to a
//! local origin o ([`crate::local_origin`]), and a face whose surface map stretches is
//! meshed where lengths are 3D lengths, A = sqrt(mean metric) ([`crate::metric`]).
//!
//! The host's loop nodes never round-trip through the arithmetic: they come back as the
//! host's own points, found by the bits of their images. Every other position maps back by
//! the inverse, and the mesh is checked again against the host's face, where it is returned.

use crate::error::{Error, Result};
use crate::face::Face;
use crate::mesh::check::{check_mesh_with, HoleBoundary};
use crate::pipeline::FaceMesh;
use crate::surface::SurfaceEval;
use glam::{DMat2, DVec2, DVec3};
use std::collections::BTreeMap;

/// The change of parameters s = A (p - o) of a face, and its way back.
#[derive(Debug, Clone)]
pub struct Frame {
    forward: DMat2,
    inverse: DMat2,
    origin: DVec2,
    /// The host's loop points by the bits of their images: they map back to themselves
    /// exactly.
    loop_points: BTreeMap<(u64, u64), DVec2>,
}

fn bits(p: DVec2) -> (u64, u64) {
    (p.x.to_bits(), p.y.to_bits())
}

impl Frame {
    /// The frame s = `matrix` (p - `origin`) of `face`; the matrix must keep orientation.
    pub fn new(matrix: DMat2, origin: DVec2, face: &Face) -> Result<Frame> {
        if !matrix.is_finite() || matrix.determinant() <= 0.0 || !origin.is_finite() {
            return Err(Error::Internal(format!(
                "a meshing frame must be finite and keep orientation, not {matrix} about {origin}"
            )));
        }
        let mut f = Frame {
            forward: matrix,
            inverse: matrix.inverse(),
            origin,
            loop_points: BTreeMap::new(),
        };
        for p in face.outer.iter().chain(face.holes.iter().flatten()) {
            f.loop_points.entry(bits(f.forward(*p))).or_insert(*p);
        }
        Ok(f)
    }

    /// A = I: nothing but a translation, under which circles stay circles.
    fn is_translation(&self) -> bool {
        self.forward == DMat2::IDENTITY
    }

    /// A point of the host's (u, v) in this frame.
    pub fn forward(&self, p: DVec2) -> DVec2 {
        if self.is_translation() {
            // p - o alone: exact on a far axis (Sterbenz), where the translation is used.
            p - self.origin
        } else {
            self.forward * (p - self.origin)
        }
    }

    /// A point of this frame in the host's (u, v): the host's own point for the image of a
    /// loop point, bit for bit.
    pub fn back(&self, s: DVec2) -> DVec2 {
        match self.loop_points.get(&bits(s)) {
            Some(&p) => p,
            None if self.is_translation() => s + self.origin,
            None => self.inverse * s + self.origin,
        }
    }

    fn back_arr(&self, p: &mut [f64; 2]) {
        *p = self.back(DVec2::from_array(*p)).to_array();
    }

    /// The face in this frame: loops and crash direction mapped, element size and washer
    /// controls kept (they are 3D lengths), no surface map (see [`Self::surface`]).
    pub fn face(&self, face: &Face) -> Face {
        Face {
            name: face.name.clone(),
            element_size: face.element_size,
            outer: face.outer.iter().map(|&p| self.forward(p)).collect(),
            holes: face
                .holes
                .iter()
                .map(|h| h.iter().map(|&p| self.forward(p)).collect())
                .collect(),
            washer_controls: face.washer_controls.clone(),
            crash_direction: face.crash_direction.map(|d| self.forward * d),
            surface: None,
        }
    }

    /// The host's map seen from this frame.
    pub fn surface<'a>(&'a self, map: &'a dyn SurfaceEval) -> FramedSurface<'a> {
        FramedSurface { frame: self, map }
    }

    /// A mesh made in this frame, in the host's (u, v): every node and reported position
    /// mapped back, washer holes expected on their circles seen through the frame, then
    /// the whole mesh checked again against the host's `face`. `made_in` names the frame in
    /// the refusal.
    pub fn restore(&self, mut fm: FaceMesh, face: &Face, made_in: &str) -> Result<FaceMesh> {
        fm.mesh.nodes.iter_mut().for_each(|p| *p = self.back(*p));
        for z in &mut fm.zones {
            z.loops.iter_mut().flatten().for_each(|p| self.back_arr(p));
        }
        for h in &mut fm.holes {
            if let Some(c) = &mut h.center {
                self.back_arr(c);
            }
            if let Some(b) = &mut h.box_ {
                self.back_arr(&mut b.center);
                b.corners.iter_mut().for_each(|p| self.back_arr(p));
            }
            if let Some(g) = &mut h.ghost {
                self.back_arr(&mut g.vertex);
                self.back_arr(&mut g.at);
            }
        }
        let imp = &mut fm.imprint;
        imp.holes = fm.holes.clone();
        imp.topology
            .vertices
            .iter_mut()
            .for_each(|v| v.at = self.back(v.at));
        imp.topology
            .edges
            .iter_mut()
            .flat_map(|e| e.points.iter_mut())
            .for_each(|p| *p = self.back(*p));
        imp.zone_meshes
            .iter_mut()
            .flat_map(|z| z.mesh.nodes.iter_mut())
            .for_each(|p| *p = self.back(*p));
        for hb in &mut imp.hole_boundaries {
            *hb = match *hb {
                HoleBoundary::OnCircle {
                    center,
                    radius,
                    count,
                } if self.is_translation() => HoleBoundary::OnCircle {
                    center: self.back(center),
                    radius,
                    count,
                },
                HoleBoundary::OnCircle {
                    center,
                    radius,
                    count,
                } => HoleBoundary::OnMappedCircle {
                    center: self.back(center),
                    radius,
                    count,
                    to_circle: self.forward,
                },
                ref other => other.clone(),
            };
        }
        // Mapping back rounds every node the mesher made: the mesh must pass the checker
        // again, where it is returned.
        check_mesh_with(face, &fm.mesh, &imp.hole_boundaries).map_err(|d| {
            Error::MeshingFailed(format!(
                "the mesh made in {made_in} is not valid back in the face's (u, v), \
                 refusing it: {d}"
            ))
        })?;
        Ok(fm)
    }
}

/// A host surface map evaluated at a frame's coordinates (through [`Frame::back`], so a
/// loop node gets exactly the host point's image).
pub struct FramedSurface<'a> {
    frame: &'a Frame,
    map: &'a dyn SurfaceEval,
}

impl SurfaceEval for FramedSurface<'_> {
    fn eval(&self, s: DVec2) -> Option<DVec3> {
        self.map.eval(self.frame.back(s))
    }

    fn map_point(&self, s: DVec2) -> std::result::Result<DVec3, String> {
        self.map.map_point(self.frame.back(s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_face() -> Face {
        let mut f = Face::new(1.0);
        f.outer = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(0.0, 2.0),
        ];
        f
    }

    #[test]
    fn loop_points_come_back_bit_for_bit() {
        let mut face = square_face();
        face.outer[1] = DVec2::new(2.0000000000000004, 0.1);
        let a = DMat2::from_cols(DVec2::new(2.5, 0.3), DVec2::new(0.3, 1.1));
        for origin in [DVec2::ZERO, DVec2::new(0.3, -7.1)] {
            let f = Frame::new(a, origin, &face).unwrap();
            let moved = f.face(&face);
            for (p, s) in face.outer.iter().zip(&moved.outer) {
                assert_eq!(bits(f.back(*s)), bits(*p));
            }
            let inside = f.back(f.forward(DVec2::new(0.7, 0.9)));
            assert!(inside.distance(DVec2::new(0.7, 0.9)) < 1e-14);
        }
        let swap = DMat2::from_cols(DVec2::Y, DVec2::X);
        assert!(Frame::new(swap, DVec2::ZERO, &face).is_err());
        assert!(Frame::new(DMat2::IDENTITY, DVec2::NAN, &face).is_err());
    }

    #[test]
    fn a_translation_far_away_is_exact() {
        // Sterbenz: within a factor 2 of the origin, p - o is exact, so (p - o) + o == p,
        // for the mesher's own nodes too, not only the loop points in the table.
        let mut face = square_face();
        for p in &mut face.outer {
            *p = *p * 50.0 + DVec2::new(1e12 + 0.1, 7e9 - 0.3);
        }
        let o = DVec2::new(1e12 + 50.0, 7e9 + 50.0);
        let f = Frame::new(DMat2::IDENTITY, o, &face).unwrap();
        let inner = DVec2::new(1e12 + 33.3, 7e9 + 12.7);
        assert_eq!(f.back(f.forward(inner)), inner);
        for (p, s) in face.outer.iter().zip(&f.face(&face).outer) {
            assert_eq!(*s, *p - o);
        }
    }
}
