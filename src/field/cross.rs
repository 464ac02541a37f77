//! Steps 1-9 of Algorithm I put together: the ground-truth cross field of a face's outer
//! loop, sampled at points and averaged over boxes.

use super::background::{background_mesh, Background};
use super::frame::{cross_of_direction, loop_tangent_crosses, nodal_average};
use super::locate::{shape_weights, BoxBins, ElementLocator};
use super::smooth::{screened_smooth_on, TOLERANCE};
use crate::error::Result;
use crate::mesh::{corners, Mesh};
use glam::DVec2;

/// The cross field: unit crosses in 4-theta form at the nodes of the background mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossField {
    /// The background mesh of the outer loop (inner loops suppressed).
    pub mesh: Mesh,
    /// Per node, (cos 4t, sin 4t) of the smoothed cross; zero where no cross is defined.
    pub nodal: Vec<DVec2>,
    /// Gauss-Seidel sweeps the smoothing took.
    pub sweeps: usize,
    /// For boundary node 2k of the background mesh, the host outer-loop point it is (odd
    /// boundary nodes are chord midpoints).
    pub kept: Vec<u32>,
    /// Face points at most this far outside the background mesh (between a chord of the
    /// coarse loop and the host loop) take the field of the nearest boundary edge.
    pub reach: f64,
    locator: ElementLocator,
    /// The coarse loop's segments binned (segment s is boundary edges 2s and 2s + 1), for
    /// the points within `reach` outside.
    edges: BoxBins,
}

/// The five-sample average of the field over a box (eq. 9 in 4-theta form).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxSample {
    /// Average of the samples that fell inside the background mesh, in 4-theta form; its
    /// angle / 4 is the box's cross, its length (<= 1) the confidence.
    pub average: DVec2,
    /// How many of the five points (four corners, centre) lay inside the background mesh.
    pub samples: usize,
}

/// The smoothing's data: every node's ground-truth cross (its elements' frames averaged),
/// and on the boundary nodes, marked fixed, the boundary's own cross instead, which any
/// mesh that conforms to the loop has along it (Dirichlet data).
pub(crate) fn dirichlet_data(outer: &[DVec2], bg: &Background) -> (Vec<DVec2>, Vec<bool>) {
    let mesh = &bg.mesh;
    let mut data = nodal_average(mesh, &bg.frames);
    let tangents = loop_tangent_crosses(outer);
    let m = bg.kept.len();
    for (k, &host) in bg.kept.iter().enumerate() {
        data[2 * k] = tangents[host as usize];
        // A chord midpoint has the chord's own cross.
        data[2 * k + 1] = cross_of_direction(mesh.nodes[2 * ((k + 1) % m)] - mesh.nodes[2 * k]);
    }
    let mut fixed = vec![false; mesh.nodes.len()];
    for &node in &mesh.outer_nodes {
        fixed[node as usize] = true;
    }
    (data, fixed)
}

impl CrossField {
    /// Builds the field of the outer loop `outer` (counter-clockwise, validated) at global
    /// element size `element_size`.
    pub fn build(outer: &[DVec2], element_size: f64) -> Result<CrossField> {
        let bg = background_mesh(outer, element_size)?;
        let (data, fixed) = dirichlet_data(outer, &bg);
        let mesh = bg.mesh;
        let s = screened_smooth_on(&mesh.nodes, &bg.edges, &data, &fixed, TOLERANCE);
        let nodal = s
            .values
            .into_iter()
            .map(|c| {
                let l = c.length();
                if l > 1e-12 {
                    c / l
                } else {
                    DVec2::ZERO
                }
            })
            .collect();
        let locator = ElementLocator::grouped(&mesh, &bg.children);
        let edges = bg.boundary_bins;
        Ok(CrossField {
            mesh,
            nodal,
            sweeps: s.sweeps,
            kept: bg.kept,
            reach: bg.reach,
            locator,
            edges,
        })
    }

    /// The coarse outer loop the background mesh is made of (a subset of the host points).
    pub fn outline(&self) -> &[DVec2] {
        &self.mesh.nodes[..self.mesh.outer_nodes.len()]
    }

    /// The field on the nearest boundary edge of the background mesh, for a point at most
    /// `reach` outside it, interpolated linearly along the edge.
    fn sample_near_boundary(&self, p: DVec2) -> Option<DVec2> {
        if self.reach <= 0.0 || !p.is_finite() {
            return None;
        }
        let m = self.mesh.outer_nodes.len();
        let r = DVec2::splat(self.reach);
        let mut best: Option<(f64, usize, f64)> = None;
        self.edges.any_in(p - r, p + r, |s| {
            // A coarse segment's box holds both of its halves', so no edge within reach is
            // missed.
            for k in [2 * s, 2 * s + 1] {
                let (a, b) = (self.mesh.nodes[k], self.mesh.nodes[(k + 1) % m]);
                let d = b - a;
                let t = ((p - a).dot(d) / d.length_squared()).clamp(0.0, 1.0);
                let dist = p.distance(a + t * d);
                // Ties go to the lower edge index, whatever order the bins hold them in.
                if dist <= self.reach && best.is_none_or(|(bd, bk, _)| (dist, k) < (bd, bk)) {
                    best = Some((dist, k, t));
                }
            }
            false
        });
        let (_, k, t) = best?;
        let (a, b) = (self.nodal[k], self.nodal[(k + 1) % m]);
        Some((1.0 - t) * a + t * b)
    }

    /// The field at `p` interpolated with the element's shape functions, in 4-theta form
    /// (length <= 1); for a point at most [`CrossField::reach`] outside the background mesh
    /// (inside the face, beyond a chord of the coarse loop), the field of the nearest
    /// boundary edge; `None` farther out.
    pub fn sample(&self, p: DVec2) -> Option<DVec2> {
        let Some(e) = self.locator.locate(&self.mesh, p) else {
            return self.sample_near_boundary(p);
        };
        let w = shape_weights(&self.mesh, e, p);
        Some(
            corners(&self.mesh.elements[e])
                .iter()
                .zip(w)
                .map(|(&k, w)| w * self.nodal[k as usize])
                .sum(),
        )
    }

    /// The angle of the field's cross at `p`, in radians in (-pi/4, pi/4] (a cross is the
    /// same turned by 90 degrees): [`CrossField::sample`] read as an angle. `None` where
    /// the field has no sample (outside the face) or vanishes (a singularity, where no
    /// direction is preferred).
    pub fn angle_at(&self, p: DVec2) -> Option<f64> {
        self.sample(p)
            .filter(|c| c.length_squared() > 0.0)
            .map(super::frame::angle_of_cross)
    }

    /// Steps 6-9: the field at the four corners and the centre of the axis-aligned box of
    /// half side `half_side` around `center`, averaged in 4-theta form. Samples outside the
    /// background mesh (a corner beyond the outer loop) are left out.
    pub fn box_sample(&self, center: DVec2, half_side: f64) -> BoxSample {
        let h = half_side;
        let pts = [
            center + DVec2::new(-h, -h),
            center + DVec2::new(h, -h),
            center + DVec2::new(h, h),
            center + DVec2::new(-h, h),
            center,
        ];
        let mut sum = DVec2::ZERO;
        let mut samples = 0;
        for p in pts {
            if let Some(c) = self.sample(p) {
                sum += c;
                samples += 1;
            }
        }
        BoxSample {
            average: if samples > 0 {
                sum / samples as f64
            } else {
                DVec2::ZERO
            },
            samples,
        }
    }
}
