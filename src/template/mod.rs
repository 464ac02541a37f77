//! Washer templates TM_NHPQ for box-with-hole faces (paper section 7.2, eq. 14).
//!
//! A template is built from a box and a hole alone and knows nothing of imprinting: the
//! Imprinter asks [`TemplateChoice`] which box side counts a template needs, picks one, puts
//! exactly [`box_boundary_points`] on the box edges it shares with the boolean face, and
//! calls [`build`].
//!
//! Every template has the same structure, in the box's own frame (u along side 0):
//! - `Wnl` washer rings of `Wec` quads each, between concentric circles at radii
//!   `r + k Wlthk / Wnl`, every ring's nodes on the same `Wec` rays from the hole centre, the
//!   hole nodes at the angles of [`TemplateChoice::hole_node_angles`];
//! - a mapping layer from the outer ring to the box boundary: each box corner is joined to
//!   the outer-ring node nearest it in angle, and each outer-ring edge between two corner
//!   spokes spans one box segment (a quad) or three (a 1-to-3 transition: four quads and two
//!   inner nodes), so a box larger than the ring can span gets more side nodes, all-quad;
//!   a large box splits the mapping layer into rows so its spokes stay short.
//!
//! [`build`] refuses any template whose elements would leave 30..150 degrees or scaled
//! Jacobian 0.6, so every template it returns meets them; [`smallest_box_side`] says from
//! which box size on a template fits.
//!
//! Odd `Wec`: the template stays all-quad and its box boundary has an odd segment count;
//! the residual (boolean) face absorbs the parity with one triangle of its own.
//!
//! See `docs/templates.md` for the family, the pictures and the quality table.

mod boundary;
mod build;
mod choice;
pub mod sweep;

pub use boundary::box_boundary_points;
pub(crate) use boundary::box_corners;
pub use build::{build, smallest_box_side};
pub use choice::{box_side_counts, HoleOrientation, Parity, QuadClass, TemplateChoice};

use crate::mesh::Mesh;
use glam::DVec2;

/// The imprinted box: a square in the face's (u, v) space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxSpec {
    pub center: DVec2,
    /// Side length d_box.
    pub side: f64,
    /// Radians: the direction of side 0 (corner 0 to corner 1) from the u axis,
    /// counter-clockwise. Corner 0 is the box's (-, -) corner in its own frame.
    pub angle: f64,
}

/// The washer hole, as its fitted circle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoleSpec {
    /// Normally the box centre; an offset hole is allowed while its washer fits the box.
    pub center: DVec2,
    pub radius: f64,
}

/// The washer mesh control of the hole (paper section 7.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WasherSpec {
    /// Wec: elements around the hole (at least 4).
    pub elements: u32,
    /// Wnl: washer rings (at least 1).
    pub layers: u32,
    /// Wlthk: total radial thickness of the rings, > 0.
    pub thickness: f64,
}

/// Worst element shape in a template, as the quality report measures it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TemplateQuality {
    pub min_angle_deg: f64,
    pub max_angle_deg: f64,
    pub min_scaled_jacobian: f64,
}

/// A built template: the mesh of one box-with-hole face.
#[derive(Debug, Clone, PartialEq)]
pub struct TemplateMesh {
    /// Nodes in (u, v) and counter-clockwise elements. `element_size` is the longest box
    /// segment (the template has no Eg of its own); `outer_nodes` lists the box nodes.
    pub mesh: Mesh,
    /// The hole loop, counter-clockwise, node `k` at `hole_node_angles()[k]`.
    pub hole_nodes: Vec<u32>,
    /// The box boundary, counter-clockwise from corner 0: the nodes at
    /// `box_boundary_points(box, choice.side_counts())`, bit for bit.
    pub box_nodes: Vec<u32>,
    /// `TM_N_H_P_Q` (with a side-count suffix for transition variants), for the hole report.
    pub name: String,
    pub choice: TemplateChoice,
    pub quality: TemplateQuality,
}

/// Quality every built template meets; [`build`] refuses a template that would not.
pub const MIN_ANGLE_DEG: f64 = 30.0;
pub const MAX_ANGLE_DEG: f64 = 150.0;
pub const MIN_SCALED_JACOBIAN: f64 = 0.6;
