//! Steps 1-9 of Algorithm I put together: the ground-truth cross field of a face's outer
//! loop, sampled at points and averaged over boxes.

use super::background::background_mesh;
use super::frame::{element_crosses, loop_tangent_crosses, nodal_average};
use super::locate::{shape_weights, ElementLocator};
use super::smooth::screened_smooth;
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
    locator: ElementLocator,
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

impl CrossField {
    /// Builds the field of the outer loop `outer` (counter-clockwise, validated) at global
    /// element size `element_size`.
    pub fn build(outer: &[DVec2], element_size: f64) -> Result<CrossField> {
        let mesh = background_mesh(outer, element_size)?;
        let ground_truth = nodal_average(&mesh, &element_crosses(&mesh));
        let mut data = ground_truth;
        let mut fixed = vec![false; mesh.nodes.len()];
        // Dirichlet data: the boundary's own cross, which any mesh that conforms to the
        // loop has along it.
        for (k, c) in loop_tangent_crosses(outer).into_iter().enumerate() {
            let node = mesh.outer_nodes[k] as usize;
            data[node] = c;
            fixed[node] = true;
        }
        let s = screened_smooth(&mesh, &data, &fixed);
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
        let locator = ElementLocator::new(&mesh);
        Ok(CrossField {
            mesh,
            nodal,
            sweeps: s.sweeps,
            locator,
        })
    }

    /// The field at `p` interpolated with the element's shape functions, in 4-theta form
    /// (length <= 1), or `None` outside the background mesh.
    pub fn sample(&self, p: DVec2) -> Option<DVec2> {
        let e = self.locator.locate(&self.mesh, p)?;
        let w = shape_weights(&self.mesh, e, p);
        Some(
            corners(&self.mesh.elements[e])
                .iter()
                .zip(w)
                .map(|(&k, w)| w * self.nodal[k as usize])
                .sum(),
        )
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
