//! Plane geometry in the face's (u, v) parameter space: exact predicates, polygons,
//! segment intersection search, circle fitting.

pub mod circle;
pub mod distance;
pub mod polygon;
pub mod predicates;
pub mod segment_grid;

pub use glam::{DVec2, DVec3};
