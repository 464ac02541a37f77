//! The example faces for the mesher's tests and benchmark, read with the library's own
//! face reader.

use boximprint::face::Face;
use boximprint::mesh::{Direction, MeshParams};
use std::path::{Path, PathBuf};

/// Reads a face file, the error as a message.
pub fn read_face(path: &Path) -> Result<Face, String> {
    boximprint::io::face_json::read_face(path).map_err(|e| e.to_string())
}

/// Every example face file, synthetic first, each folder in sorted order.
pub fn example_faces() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/faces");
    boximprint::io::face_json::face_files(&[dir.join("synthetic"), dir.join("cad")])
        .expect("tests/data/faces")
}

/// The face files `BXI_FACES` names (a folder, e.g. one examples/unseen_faces wrote, or
/// one file), else the example faces: what the mesher bench and the drivers measure.
#[allow(dead_code)]
pub fn measured_faces() -> Vec<PathBuf> {
    match std::env::var_os("BXI_FACES") {
        Some(dir) => boximprint::io::face_json::face_files(&[dir.into()])
            .unwrap_or_else(|e| panic!("BXI_FACES: {e}")),
        None => example_faces(),
    }
}

/// The faces of [`measured_faces`] whose file stem contains one of `wanted` (every face
/// if it is empty), as (stem, path): the examples' command-line face selection.
#[allow(dead_code)]
pub fn chosen_faces(wanted: &[String]) -> Vec<(String, PathBuf)> {
    measured_faces()
        .into_iter()
        .map(|path| {
            (
                path.file_stem().unwrap().to_string_lossy().to_string(),
                path,
            )
        })
        .filter(|(stem, _)| wanted.is_empty() || wanted.iter().any(|w| stem.contains(w.as_str())))
        .collect()
}

/// The mesher's parameters for an example face as the benchmark meshes it: the face's
/// element size, and its crash direction as the axis where it has one (else u).
pub fn bench_params(face: &Face) -> MeshParams<'static> {
    let mut params = MeshParams::new(face.element_size);
    if let Some(d) = face.crash_direction {
        params.direction = Direction::Axis(d.y.atan2(d.x));
    }
    params
}
