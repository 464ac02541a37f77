//! The face file, `boximprint-face/1` (../shared/formats.md). Reading only builds a `Face`:
//! geometric validation stays in `Face::validate`, so a file and a C caller are judged by
//! the same rules.

use crate::error::{Error, Result};
use crate::face::{Face, SurfaceMap, WasherControl};
use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

pub const FACE_FORMAT: &str = "boximprint-face/1";

#[derive(Debug, Serialize, Deserialize)]
struct FaceFile {
    format: String,
    #[serde(default)]
    name: String,
    element_size: f64,
    outer: Vec<[f64; 2]>,
    #[serde(default)]
    holes: Vec<Vec<[f64; 2]>>,
    #[serde(default)]
    washer_controls: Vec<ControlFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    crash_direction: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    surface: Option<SurfaceFile>,
}

#[derive(Debug, Serialize, Deserialize)]
struct ControlFile {
    radius_min: f64,
    radius_max: f64,
    elements: u32,
    layers: u32,
    thickness: f64,
}

#[derive(Debug, Serialize, Deserialize)]
struct SurfaceFile {
    uv: Vec<[f64; 2]>,
    xyz: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
}

/// Runs a serde_json read and names the field that failed ("holes[2][5]: ...").
pub(crate) fn from_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        if path.is_empty() || path == "." {
            Error::Parse(inner.to_string())
        } else {
            Error::Parse(format!("field `{path}`: {inner}"))
        }
    })
}

fn v2(p: &[f64; 2]) -> DVec2 {
    DVec2::new(p[0], p[1])
}

/// Parses a face file's text.
pub fn parse_face(text: &str) -> Result<Face> {
    let f: FaceFile = from_json(text)?;
    if f.format != FACE_FORMAT {
        return Err(Error::Parse(format!(
            "field `format`: expected \"{FACE_FORMAT}\", got \"{}\"",
            f.format
        )));
    }
    Ok(Face {
        name: f.name,
        element_size: f.element_size,
        outer: f.outer.iter().map(v2).collect(),
        holes: f.holes.iter().map(|h| h.iter().map(v2).collect()).collect(),
        washer_controls: f
            .washer_controls
            .iter()
            .map(|c| WasherControl {
                radius_min: c.radius_min,
                radius_max: c.radius_max,
                elements: c.elements,
                layers: c.layers,
                thickness: c.thickness,
            })
            .collect(),
        crash_direction: f.crash_direction.as_ref().map(v2),
        surface: f.surface.map(|s| SurfaceMap {
            uv: s.uv.iter().map(v2).collect(),
            xyz: s.xyz.iter().map(|p| DVec3::new(p[0], p[1], p[2])).collect(),
            triangles: s.triangles,
        }),
    })
}

/// Writes a face file's text. Coordinates round-trip bit for bit (shortest exact decimal).
/// Non-finite values cannot be written in JSON and are refused.
pub fn face_to_json(face: &Face) -> Result<String> {
    let f = FaceFile {
        format: FACE_FORMAT.to_string(),
        name: face.name.clone(),
        element_size: face.element_size,
        outer: face.outer.iter().map(|p| [p.x, p.y]).collect(),
        holes: face
            .holes
            .iter()
            .map(|h| h.iter().map(|p| [p.x, p.y]).collect())
            .collect(),
        washer_controls: face
            .washer_controls
            .iter()
            .map(|c| ControlFile {
                radius_min: c.radius_min,
                radius_max: c.radius_max,
                elements: c.elements,
                layers: c.layers,
                thickness: c.thickness,
            })
            .collect(),
        crash_direction: face.crash_direction.map(|d| [d.x, d.y]),
        surface: face.surface.as_ref().map(|s| SurfaceFile {
            uv: s.uv.iter().map(|p| [p.x, p.y]).collect(),
            xyz: s.xyz.iter().map(|p| [p.x, p.y, p.z]).collect(),
            triangles: s.triangles.clone(),
        }),
    };
    let value = serde_json::to_value(&f).map_err(|e| Error::Parse(e.to_string()))?;
    if has_null_number(&value) {
        return Err(Error::Parse(
            "the face has a non-finite number, which JSON cannot hold".to_string(),
        ));
    }
    serde_json::to_string_pretty(&value).map_err(|e| Error::Parse(e.to_string()))
}

/// serde_json turns NaN and infinities into null: find them rather than write a file that
/// reads back differently.
fn has_null_number(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Array(a) => a.iter().any(|x| x.is_null() || has_null_number(x)),
        serde_json::Value::Object(o) => o
            .iter()
            .any(|(k, x)| (x.is_null() && k != "name") || has_null_number(x)),
        _ => false,
    }
}

/// Reads a face file from disk.
pub fn read_face(path: &std::path::Path) -> Result<Face> {
    let text =
        std::fs::read_to_string(path).map_err(|e| Error::Io(format!("{}: {e}", path.display())))?;
    parse_face(&text).map_err(|e| match e {
        Error::Parse(m) => Error::Parse(format!("{}: {m}", path.display())),
        other => other,
    })
}

/// The face files named by `inputs`: files as given, folders expanded to their `*.json`
/// files in sorted order, so a batch is the same batch on every machine.
pub fn face_files(inputs: &[std::path::PathBuf]) -> Result<Vec<std::path::PathBuf>> {
    let mut out = Vec::new();
    for p in inputs {
        if p.is_dir() {
            let mut v: Vec<std::path::PathBuf> = std::fs::read_dir(p)
                .map_err(|e| Error::Io(format!("{}: {e}", p.display())))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|q| q.extension().is_some_and(|x| x == "json"))
                .collect();
            v.sort();
            out.extend(v);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = r#"{"format": "boximprint-face/1", "name": "sq", "element_size": 2.5,
        "outer": [[0,0],[10,0],[10,10],[0,10]],
        "holes": [[[4,4],[6,4],[6,6],[4,6]]],
        "washer_controls": [{"radius_min": 1, "radius_max": 2, "elements": 8, "layers": 1, "thickness": 1.5}],
        "crash_direction": [1, 0], "extra_field_from_the_future": 7}"#;

    #[test]
    fn reads_every_field_and_ignores_unknown_ones() {
        let f = parse_face(SMALL).unwrap();
        assert_eq!(f.name, "sq");
        assert_eq!(f.element_size, 2.5);
        assert_eq!(f.outer.len(), 4);
        assert_eq!(f.holes[0][2], DVec2::new(6.0, 6.0));
        assert_eq!(f.washer_controls[0].elements, 8);
        assert_eq!(f.crash_direction, Some(DVec2::X));
    }

    #[test]
    fn round_trips_bit_for_bit() {
        let mut f = parse_face(SMALL).unwrap();
        f.outer[1] = DVec2::new(0.1 + 0.2, 1.0 / 3.0);
        let back = parse_face(&face_to_json(&f).unwrap()).unwrap();
        assert_eq!(back, f);
        assert_eq!(back.outer[1].x.to_bits(), (0.1f64 + 0.2).to_bits());
    }

    #[test]
    fn bad_files_name_the_field() {
        let cases = [
            (
                r#"{"format": "boximprint-face/1", "element_size": 1, "outer": [[0,0],[1,"x"]]}"#,
                "outer[1][1]",
            ),
            (
                r#"{"format": "boximprint-face/1", "outer": [[0,0]]}"#,
                "element_size",
            ),
            (
                r#"{"format": "boximprint-face/1", "element_size": 1, "outer": [[0,0,0]]}"#,
                "outer[0]",
            ),
            (
                r#"{"format": "boximprint-face/9", "element_size": 1, "outer": []}"#,
                "format",
            ),
            (
                r#"{"format": "boximprint-face/1", "element_size": 1, "outer": [], "washer_controls": [{"radius_min": 1}]}"#,
                "washer_controls[0]",
            ),
            (
                r#"{"format": "boximprint-face/1", "element_size": 1e999, "outer": []}"#,
                "element_size",
            ),
            (
                r#"{"format": "boximprint-face/1", "element_size": 1, "outer": [[0,0],[1,0"#,
                "EOF",
            ),
        ];
        for (text, needle) in cases {
            let e = parse_face(text).unwrap_err();
            assert!(e.to_string().contains(needle), "{text} -> {e}");
        }
    }

    #[test]
    fn hostile_nesting_is_refused_not_overflowed() {
        let deep = "[".repeat(100_000);
        let text =
            format!(r#"{{"format": "boximprint-face/1", "element_size": 1, "outer": {deep}"#);
        assert!(parse_face(&text).is_err());
    }

    #[test]
    fn non_finite_faces_are_not_written() {
        let mut f = parse_face(SMALL).unwrap();
        f.outer[0].x = f64::NAN;
        assert!(face_to_json(&f).is_err());
    }

    #[test]
    fn every_example_face_reads_and_validates() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/faces");
        let paths = face_files(&[dir.join("synthetic"), dir.join("cad")]).unwrap();
        for p in &paths {
            let f = read_face(p).unwrap();
            f.validate(crate::geom::circle::DEFAULT_CIRCLE_TOLERANCE)
                .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        }
        assert_eq!(paths.len(), 32);
    }
}
