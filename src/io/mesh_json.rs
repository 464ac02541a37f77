//! The mesh file, `boximprint-mesh/1` (../shared/formats.md). Reading accepts a mesh made by
//! any tool: only `nodes`, `elements` and `element_size` are needed.

use super::face_json::from_json;
use crate::error::{Error, Result};
use crate::mesh::{corners, Element, Mesh, NO_NODE};
use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

pub const MESH_FORMAT: &str = "boximprint-mesh/1";

#[derive(Debug, Deserialize)]
struct MeshIn {
    #[serde(default)]
    format: Option<String>,
    #[serde(default)]
    name: String,
    element_size: f64,
    nodes: Vec<[f64; 2]>,
    #[serde(default)]
    xyz: Option<Vec<[f64; 3]>>,
    elements: Vec<Vec<u32>>,
    #[serde(default)]
    element_zone: Vec<u32>,
    #[serde(default)]
    outer_nodes: Vec<u32>,
}

#[derive(Debug, Serialize)]
struct MeshOut<'a> {
    format: &'static str,
    name: &'a str,
    element_size: f64,
    nodes: Vec<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    xyz: Option<Vec<[f64; 3]>>,
    elements: Vec<Vec<u32>>,
    #[serde(skip_serializing_if = "<[u32]>::is_empty")]
    element_zone: &'a [u32],
    #[serde(skip_serializing_if = "<[u32]>::is_empty")]
    outer_nodes: &'a [u32],
    #[serde(flatten)]
    extra: serde_json::Map<String, serde_json::Value>,
}

/// Parses a mesh file's text.
pub fn parse_mesh(text: &str) -> Result<Mesh> {
    let m: MeshIn = from_json(text)?;
    if let Some(f) = &m.format {
        if f != MESH_FORMAT {
            return Err(Error::Parse(format!(
                "field `format`: expected \"{MESH_FORMAT}\", got \"{f}\""
            )));
        }
    }
    let mut elements: Vec<Element> = Vec::with_capacity(m.elements.len());
    for (i, e) in m.elements.iter().enumerate() {
        match e.len() {
            3 => elements.push([e[0], e[1], e[2], NO_NODE]),
            4 => elements.push([e[0], e[1], e[2], e[3]]),
            k => {
                return Err(Error::Parse(format!(
                    "field `elements[{i}]`: {k} nodes; an element has 3 or 4"
                )))
            }
        }
    }
    let nodes = m.nodes.iter().map(|p| DVec2::new(p[0], p[1])).collect();
    let mut mesh = Mesh::from_parts(m.element_size, nodes, elements)?;
    mesh.name = m.name;
    if let Some(xyz) = m.xyz {
        if xyz.len() != mesh.nodes.len() {
            return Err(Error::Parse(format!(
                "field `xyz`: {} points for {} nodes",
                xyz.len(),
                mesh.nodes.len()
            )));
        }
        if let Some(i) = xyz.iter().position(|p| p.iter().any(|c| !c.is_finite())) {
            return Err(Error::NonFiniteNode { node: i });
        }
        mesh.xyz = Some(xyz.iter().map(|p| DVec3::new(p[0], p[1], p[2])).collect());
    }
    if !m.element_zone.is_empty() && m.element_zone.len() != mesh.elements.len() {
        return Err(Error::Parse(format!(
            "field `element_zone`: {} entries for {} elements",
            m.element_zone.len(),
            mesh.elements.len()
        )));
    }
    if let Some(&k) = m
        .outer_nodes
        .iter()
        .find(|&&k| k as usize >= mesh.nodes.len())
    {
        return Err(Error::Parse(format!(
            "field `outer_nodes`: node {k} does not exist"
        )));
    }
    mesh.element_zone = m.element_zone;
    mesh.outer_nodes = m.outer_nodes;
    Ok(mesh)
}

/// Writes a mesh file. `extra` holds the report fields (zones, holes, direction, quality,
/// timing) that the stages producing them add; they are written as given.
pub fn mesh_to_json(
    mesh: &Mesh,
    extra: serde_json::Map<String, serde_json::Value>,
) -> Result<String> {
    let out = MeshOut {
        format: MESH_FORMAT,
        name: &mesh.name,
        element_size: mesh.element_size,
        nodes: mesh.nodes.iter().map(|p| [p.x, p.y]).collect(),
        xyz: mesh
            .xyz
            .as_ref()
            .map(|x| x.iter().map(|p| [p.x, p.y, p.z]).collect()),
        elements: mesh.elements.iter().map(|e| corners(e).to_vec()).collect(),
        element_zone: &mesh.element_zone,
        outer_nodes: &mesh.outer_nodes,
        extra,
    };
    serde_json::to_string(&out).map_err(|e| Error::Internal(format!("writing mesh JSON: {e}")))
}

/// Reads a mesh file from disk.
pub fn read_mesh(path: &std::path::Path) -> Result<Mesh> {
    let text =
        std::fs::read_to_string(path).map_err(|e| Error::Io(format!("{}: {e}", path.display())))?;
    // Every problem of a file is reported against the file, whatever stage found it.
    parse_mesh(&text).map_err(|e| match e {
        Error::Parse(m) => Error::Parse(format!("{}: {m}", path.display())),
        other => Error::Parse(format!("{}: {other}", path.display())),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_mesh_written_by_another_tool() {
        let text = r#"{"element_size": 1.0, "nodes": [[0,0],[1,0],[1,1],[0,1],[2,0]],
            "elements": [[0,1,2,3],[1,4,2]]}"#;
        let m = parse_mesh(text).unwrap();
        assert_eq!(m.elements.len(), 2);
        assert_eq!(m.elements[1][3], NO_NODE);
        assert_eq!(m.triangle_count(), 1);
    }

    #[test]
    fn round_trips_bit_for_bit() {
        let text = r#"{"element_size": 1.0, "nodes": [[0,0],[1,0],[1,1],[0.30000000000000004,1]],
            "elements": [[0,1,2,3]], "outer_nodes": [0,1,2,3], "element_zone": [0]}"#;
        let m = parse_mesh(text).unwrap();
        let mut extra = serde_json::Map::new();
        extra.insert("timing".into(), serde_json::json!({"total_s": 0.5}));
        let back_text = mesh_to_json(&m, extra).unwrap();
        assert!(back_text.contains("\"timing\""));
        let back = parse_mesh(&back_text).unwrap();
        assert_eq!(back, m);
    }

    #[test]
    fn bad_meshes_name_the_problem() {
        let cases = [
            (
                r#"{"element_size": 1, "nodes": [[0,0]], "elements": [[0,1]]}"#,
                "elements[0]",
            ),
            (
                r#"{"element_size": 1, "nodes": [[0,0],[1,0],[0,1]], "elements": [[0,1,7]]}"#,
                "element 0",
            ),
            (
                r#"{"element_size": 1, "nodes": [[0,0],[1,0],[0,1]], "elements": [[0,1,1]]}"#,
                "appears twice",
            ),
            (
                r#"{"element_size": 0, "nodes": [], "elements": []}"#,
                "element size",
            ),
            (r#"{"nodes": [], "elements": []}"#, "element_size"),
            (
                r#"{"element_size": 1, "nodes": [[0,0],[1,0],[0,1]], "elements": [[0,1,2]], "xyz": [[0,0,0]]}"#,
                "xyz",
            ),
        ];
        for (text, needle) in cases {
            let e = parse_mesh(text).unwrap_err();
            assert!(e.to_string().contains(needle), "{text} -> {e}");
        }
    }
}
