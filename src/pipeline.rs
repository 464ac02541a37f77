//! Which mesher for which face (paper Figure 21).

use crate::error::{Error, Result};
use crate::face::Face;
use crate::mesh::Mesh;
use crate::options::Options;

/// Meshes one face. The face is validated first, so bad input is always reported as such,
/// whatever parts of the pipeline exist yet.
pub fn mesh_face(face: &Face, options: &Options) -> Result<Mesh> {
    face.validate(options.circle_tolerance)?;
    Err(Error::NotImplemented(
        "face meshing (the residual-face mesher has not landed yet)".to_string(),
    ))
}
