//! Helpers shared by the integration tests (and, by path, the benchmarks).
#![allow(dead_code)]

pub mod example_mesh;
pub mod face_json;
pub mod mesh_figures;
