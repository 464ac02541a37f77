//! Meshing a face that lies far from the origin. A host may pass a face with a large offset
//! (a part placed in a global assembly frame): at 1e12 a double resolves only 1.2e-4, and
//! washer rings of radius 4 cannot be placed to the mesher's tolerances there. Such a face
//! is meshed relative to a local origin (the centre of its outer loop's bounding box, on
//! each far axis) and every position of the result is translated back.
//!
//! On a far axis every coordinate lies within a factor 2 of the origin, so `p - o` is exact
//! (Sterbenz) and the host's loop nodes round-trip bit for bit; they are copied from the
//! input all the same, never recomputed. Nodes the mesher made land on the host's grid of
//! doubles, which is as fine as the host's own coordinates.

use crate::error::{Error, Result};
use crate::face::Face;
use crate::geom::polygon::bounds;
use crate::mesh::check::{check_mesh_with, HoleBoundary};
use crate::options::Options;
use crate::pipeline::FaceMesh;
use crate::surface::SurfaceEval;
use glam::{DVec2, DVec3};
use std::collections::BTreeMap;

/// An axis is far when its bounding-box centre is this many times the face's extent from
/// zero. Car bodies (faces of 1 mm and more, within 5e3 mm of the origin) never are, so
/// their meshes do not change; a plate of 100 at 1e6 is.
pub const FAR_FACTOR: f64 = 1e4;

/// The local origin for `face`: per axis, the outer loop's bounding-box centre when that
/// axis is far, else 0; None when no axis is far (the face is meshed where it is). Decided
/// from the outer loop's coordinates alone, so the same face always gets the same origin.
pub fn local_origin(face: &Face) -> Option<DVec2> {
    if face.outer.len() < 3 || !face.outer.iter().all(|p| p.is_finite()) {
        return None;
    }
    let (lo, hi) = bounds(&face.outer);
    let extent = (hi - lo).max_element().max(face.element_size);
    let centre = 0.5 * lo + 0.5 * hi;
    let axis = |c: f64| {
        if c.abs() > FAR_FACTOR * extent {
            c
        } else {
            0.0
        }
    };
    let o = DVec2::new(axis(centre.x), axis(centre.y));
    (o != DVec2::ZERO && o.is_finite()).then_some(o)
}

/// A host surface read in the face's own coordinates while the mesher works in local ones.
struct Shifted<'a> {
    inner: &'a dyn SurfaceEval,
    origin: DVec2,
}

impl SurfaceEval for Shifted<'_> {
    fn eval(&self, uv: DVec2) -> Option<DVec3> {
        self.inner.eval(uv + self.origin)
    }

    fn map_point(&self, uv: DVec2) -> std::result::Result<DVec3, String> {
        self.inner.map_point(uv + self.origin)
    }
}

/// Meshes `face` relative to `origin` with `mesh_here` (the pipeline on a face near the
/// origin), then translates the result back: mesh nodes, zone loops, hole reports and the
/// imprint's geometry. The returned mesh passes the invariant checker against the host's
/// face, or the face fails with `MeshingFailed`.
pub fn mesh_relative(
    face: &Face,
    options: &Options,
    surface: Option<&dyn SurfaceEval>,
    origin: DVec2,
    mesh_here: impl FnOnce(&Face, &Options, Option<&dyn SurfaceEval>) -> Result<FaceMesh>,
) -> Result<FaceMesh> {
    // Validation errors name points in the host's coordinates.
    face.validate(options.circle_tolerance)?;
    let mut local = face.clone();
    for p in local
        .outer
        .iter_mut()
        .chain(local.holes.iter_mut().flatten())
    {
        *p -= origin;
    }
    // Loop nodes go back to the host's own values, found by their exact local coordinates.
    let key = |p: DVec2| (p.x.to_bits(), p.y.to_bits());
    let mut host: BTreeMap<(u64, u64), DVec2> = BTreeMap::new();
    for (l, h) in local
        .outer
        .iter()
        .chain(local.holes.iter().flatten())
        .zip(face.outer.iter().chain(face.holes.iter().flatten()))
    {
        host.insert(key(*l), *h);
    }
    let back = |p: DVec2| host.get(&key(p)).copied().unwrap_or(p + origin);
    let back2 = |p: [f64; 2]| back(DVec2::from(p)).to_array();

    let shifted = surface.map(|inner| Shifted { inner, origin });
    let mut fm = mesh_here(
        &local,
        options,
        shifted.as_ref().map(|s| s as &dyn SurfaceEval),
    )?;

    for p in &mut fm.mesh.nodes {
        *p = back(*p);
    }
    for z in &mut fm.zones {
        for p in z.loops.iter_mut().flatten() {
            *p = back2(*p);
        }
    }
    let imp = &mut fm.imprint;
    for h in fm.holes.iter_mut().chain(imp.holes.iter_mut()) {
        if let Some(c) = &mut h.center {
            *c = (DVec2::from(*c) + origin).to_array();
        }
        if let Some(b) = &mut h.box_ {
            b.center = (DVec2::from(b.center) + origin).to_array();
            for c in &mut b.corners {
                *c = back2(*c);
            }
        }
        if let Some(g) = &mut h.ghost {
            g.vertex = back2(g.vertex);
            g.at = back2(g.at);
        }
    }
    for v in &mut imp.topology.vertices {
        v.at = back(v.at);
    }
    for p in imp
        .topology
        .edges
        .iter_mut()
        .flat_map(|e| e.points.iter_mut())
    {
        *p = back(*p);
    }
    for p in imp
        .zone_meshes
        .iter_mut()
        .flat_map(|z| z.mesh.nodes.iter_mut())
    {
        *p = back(*p);
    }
    for b in &mut imp.hole_boundaries {
        if let HoleBoundary::OnCircle { center, .. } = b {
            *center += origin;
        }
    }
    // Translating back rounds every node the mesher made to the host's grid: the mesh must
    // pass the checker again, there, against the host's own face.
    check_mesh_with(face, &fm.mesh, &imp.hole_boundaries).map_err(|d| {
        Error::MeshingFailed(format!(
            "the mesh made relative to the local origin ({}, {}) is not valid back at the \
             face's coordinates, refusing it: {d}",
            origin.x, origin.y
        ))
    })?;
    Ok(fm)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(at: DVec2, side: f64) -> Vec<DVec2> {
        [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .iter()
            .map(|&(x, y)| at + side * DVec2::new(x, y))
            .collect()
    }

    #[test]
    fn only_far_axes_are_moved() {
        let mut f = Face::new(5.0);
        f.outer = square(DVec2::new(0.0, 0.0), 100.0);
        assert_eq!(local_origin(&f), None);
        // Car-body coordinates stay where they are.
        f.outer = square(DVec2::new(4000.0, -2500.0), 10.0);
        assert_eq!(local_origin(&f), None);
        f.outer = square(DVec2::new(1e12, 3.0), 100.0);
        assert_eq!(local_origin(&f), Some(DVec2::new(1e12 + 50.0, 0.0)));
        f.outer = square(DVec2::new(-1e9, -1e9), 100.0);
        assert_eq!(local_origin(&f), Some(DVec2::splat(-1e9 + 50.0)));
    }

    #[test]
    fn loop_points_round_trip_exactly_on_far_axes() {
        // Sterbenz: within a factor 2 of the origin, p - o is exact, so (p - o) + o == p.
        let mut f = Face::new(5.0);
        f.outer = square(DVec2::new(1e12 + 0.1, 7e9 - 0.3), 100.0);
        f.outer.insert(1, DVec2::new(1e12 + 33.3, 7e9 - 0.3));
        let o = local_origin(&f).unwrap();
        for p in &f.outer {
            assert_eq!((*p - o) + o, *p);
        }
    }
}
