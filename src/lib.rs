//! boximprint: mesher-native box imprinting around washer holes for crash shell meshes.
//!
//! Data flows one way (see the README for the full picture):
//!
//! ```text
//! Face (validated input)
//!   -> direction : MOBB axis | ground-truth cross field | user direction
//!   -> imprint   : boxes sized, placed, conflicts resolved, holes clocked, virtual faces
//!   -> zone meshes: box-with-hole faces by templates, the boolean face by the quad mesher
//!   -> assembly  : zones stitched, cleanup, smoothing that never moves a frozen node
//!   -> report    : quality (Table I), holes, zones, direction, timing
//! Mesh (result)
//! ```
//!
//! Dependence runs from low to high: `geom`, `error` -> `face`, `mesh` -> `field`, `quality`
//! -> `pipeline` -> `io`, `ffi`. Only `ffi` contains `unsafe` code.

#![deny(unsafe_code)]

pub mod batch;
pub mod demo;
pub mod error;
pub mod face;
pub mod ffi;
pub mod field;
pub mod frame;
pub mod geom;
pub mod imprint;
pub mod io;
pub mod local_origin;
pub mod mesh;
pub mod metric;
pub mod options;
pub mod pipeline;
pub mod quality;
pub mod surface;
pub mod template;
#[cfg(test)]
mod test_random;
pub mod zone_smooth;

pub use error::{Error, LoopId, PointId, Result};
pub use face::{Face, WasherControl};
pub use mesh::Mesh;
pub use options::{DirectionMethod, Options};
pub use pipeline::{mesh_face, FaceMesh};
