//! Files: the face and mesh JSON formats, and pictures.

pub mod decks;
pub mod face_json;
pub mod mesh_json;
pub mod picture;
pub mod svg;
pub mod vtk;
