//! The example faces for the mesher's tests and benchmark, read with the library's own
//! face reader.

use boximprint::face::Face;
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
