//! Files: the face and mesh JSON formats, and pictures.

pub mod svg;
