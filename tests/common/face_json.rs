//! Reads a `boximprint-face/1` file into a `Face` with serde_json::Value, for tests and
//! benchmarks of the mesher until the crate's own reader lands (then use that instead).

use boximprint::Face;
use glam::DVec2;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn point(v: &Value) -> Result<DVec2, String> {
    let a = v.as_array().ok_or("point is not an array")?;
    if a.len() != 2 {
        return Err(format!("point has {} coordinates", a.len()));
    }
    let c = |i: usize| {
        a[i].as_f64()
            .ok_or_else(|| "coordinate is not a number".to_string())
    };
    Ok(DVec2::new(c(0)?, c(1)?))
}

fn points(v: &Value) -> Result<Vec<DVec2>, String> {
    v.as_array()
        .ok_or("loop is not an array")?
        .iter()
        .map(point)
        .collect()
}

/// The face's name, Eg, loops and crash direction (washer controls and surface ignored).
pub fn read_face(path: &Path) -> Result<Face, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let v: Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let eg = v["element_size"].as_f64().ok_or("element_size missing")?;
    let mut face = Face::new(eg);
    face.name = v["name"]
        .as_str()
        .map(str::to_string)
        .unwrap_or_else(|| path.file_stem().unwrap().to_string_lossy().into_owned());
    face.outer = points(&v["outer"])?;
    if let Some(h) = v["holes"].as_array() {
        face.holes = h.iter().map(points).collect::<Result<_, _>>()?;
    }
    if !v["crash_direction"].is_null() {
        face.crash_direction = Some(point(&v["crash_direction"])?);
    }
    Ok(face)
}

/// Every example face under tests/data/faces/, sorted by path.
pub fn example_faces() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/faces");
    let mut out = Vec::new();
    for sub in ["synthetic", "cad"] {
        let Ok(rd) = std::fs::read_dir(root.join(sub)) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "json") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}
