//! Plane geometry in the face's (u, v) parameter space: exact predicates, polygons,
//! segment intersection search, circle fitting, convex hull and the minimum-area oriented
//! bounding box.

pub mod circle;
pub mod distance;
pub mod hull;
pub mod mobb;
pub mod polygon;
pub mod predicates;
pub mod segment_grid;
pub mod segment_sweep;

pub use glam::{DVec2, DVec3};
