//! The mesh a face becomes, and the checker every test runs on every mesh it makes.

pub mod boxring;
pub mod cartesian;
pub mod check;
pub mod cleanup;
pub mod core_variant;
pub mod domain;
pub mod forced;
pub mod gate;
pub mod lift;
pub mod limits;
pub mod orthogonal;
pub mod patch;
pub mod paving;
pub mod placement;
pub mod quad_dominant;
pub mod recombine;
pub mod requad;
mod ring_retry;
pub mod shape;
pub mod shear;
pub mod smooth;
#[cfg(test)]
pub(crate) mod test_loops;
pub mod transfinite;
pub mod triangulate;
pub mod valence;
pub mod variants;

pub use domain::{Direction, Domain, MeshParams};
pub use quad_dominant::{mesh_domain, MeshOutcome, MeshStats, PhaseTimes};

use crate::error::{Error, Result};
use glam::{DVec2, DVec3};

/// Marks the unused fourth slot of a triangle (the C API's `UINT32_MAX`).
pub const NO_NODE: u32 = u32::MAX;

/// Largest node count a mesh may have: node indices are `u32`, and `NO_NODE` is taken.
pub const MAX_MESH_NODES: usize = NO_NODE as usize - 1;

/// Refuses a face of `area` at element size `eg` whose mesh could not be indexed by `u32`,
/// before any stage allocates per-element work: a tiny Eg on a large face would otherwise
/// run for hours and exhaust memory instead of failing. A mesh at size Eg has about one node
/// per Eg^2 of area (quads of side Eg). Only an estimate: the mesher checks the exact count
/// again once its points are placed, before it indexes them.
pub fn check_mesh_size(area: f64, eg: f64) -> Result<()> {
    let estimate = area.abs() / (eg * eg);
    // NaN (an underflowed Eg^2 of zero over zero area) is refused too.
    if estimate.is_nan() || estimate > MAX_MESH_NODES as f64 {
        return Err(Error::MeshingFailed(format!(
            "at element size {eg} the face (area {area}) needs about {estimate:.3e} elements, \
             more than the limit of {MAX_MESH_NODES} (32-bit node indices)"
        )));
    }
    Ok(())
}

/// One element: 4 node indices counter-clockwise, the 4th `NO_NODE` for a triangle.
pub type Element = [u32; 4];

/// Corner count of an element (3 or 4).
pub fn corner_count(e: &Element) -> usize {
    if e[3] == NO_NODE {
        3
    } else {
        4
    }
}

/// The used corner indices of an element.
pub fn corners(e: &Element) -> &[u32] {
    &e[..corner_count(e)]
}

/// Per node of a mesh of `node_count` nodes, its edge valence (distinct edges) and whether
/// one of them bounds a single element (the node lies on the mesh's boundary): what the
/// irregular-node counts of the tests, examples and benches are made of.
pub fn edge_valences(node_count: usize, elements: &[Element]) -> (Vec<u32>, Vec<bool>) {
    let mut edges: Vec<(u32, u32)> = Vec::new();
    for e in elements {
        let c = corners(e);
        for k in 0..c.len() {
            let (a, b) = (c[k], c[(k + 1) % c.len()]);
            edges.push((a.min(b), a.max(b)));
        }
    }
    edges.sort_unstable();
    let mut valence = vec![0u32; node_count];
    let mut boundary = vec![false; node_count];
    let mut i = 0;
    while i < edges.len() {
        let mut j = i + 1;
        while j < edges.len() && edges[j] == edges[i] {
            j += 1;
        }
        valence[edges[i].0 as usize] += 1;
        valence[edges[i].1 as usize] += 1;
        if j - i == 1 {
            boundary[edges[i].0 as usize] = true;
            boundary[edges[i].1 as usize] = true;
        }
        i = j;
    }
    (valence, boundary)
}

/// An element's corner positions on the stack, with their count: the searches evaluate
/// element after element for every candidate position, so no allocation per element.
pub(crate) fn corner_points(nodes: &[DVec2], e: &Element) -> ([DVec2; 4], usize) {
    let c = corners(e);
    let mut p = [DVec2::ZERO; 4];
    for (k, &i) in c.iter().enumerate() {
        p[k] = nodes[i as usize];
    }
    (p, c.len())
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    pub name: String,
    /// Eg of the face it was made for (quality thresholds depend on it).
    pub element_size: f64,
    /// (u, v) of every node.
    pub nodes: Vec<DVec2>,
    /// 3D position of every node, when the face has a surface map.
    pub xyz: Option<Vec<DVec3>>,
    pub elements: Vec<Element>,
    /// Zone index per element (empty for meshes made by other tools).
    pub element_zone: Vec<u32>,
    /// For each outer-loop point of the face, in input order, its node (empty for meshes
    /// made by other tools).
    pub outer_nodes: Vec<u32>,
}

impl Mesh {
    /// A mesh from plain arrays (a host's own mesh, or one read from a file), checked for
    /// what quality evaluation needs: finite nodes, elements of 3 or 4 distinct, valid nodes.
    /// Orientation and conformity are not required here: quality reports inverted elements.
    pub fn from_parts(
        element_size: f64,
        nodes: Vec<DVec2>,
        elements: Vec<Element>,
    ) -> Result<Mesh> {
        if !(element_size.is_finite() && element_size > 0.0) {
            return Err(Error::InvalidElementSize(element_size));
        }
        if nodes.len() >= NO_NODE as usize {
            return Err(Error::InvalidElement {
                element: 0,
                what: format!("{} nodes do not fit 32-bit indices", nodes.len()),
            });
        }
        if let Some(node) = nodes.iter().position(|p| !p.is_finite()) {
            return Err(Error::NonFiniteNode { node });
        }
        for (i, e) in elements.iter().enumerate() {
            let c = corners(e);
            if let Some(&k) = c.iter().find(|&&k| k as usize >= nodes.len()) {
                return Err(Error::InvalidElement {
                    element: i,
                    what: format!("node {k} does not exist ({} nodes)", nodes.len()),
                });
            }
            for a in 0..c.len() {
                for b in a + 1..c.len() {
                    if c[a] == c[b] {
                        return Err(Error::InvalidElement {
                            element: i,
                            what: format!("node {} appears twice", c[a]),
                        });
                    }
                }
            }
        }
        Ok(Mesh {
            element_size,
            nodes,
            elements,
            ..Mesh::default()
        })
    }

    /// The element's corners in (u, v).
    pub fn element_uv(&self, e: usize) -> impl Iterator<Item = DVec2> + '_ {
        corners(&self.elements[e])
            .iter()
            .map(|&k| self.nodes[k as usize])
    }

    /// The element's corners where quality is measured: 3D when the mesh has xyz, else
    /// (u, v) lifted to z = 0.
    pub fn element_points(&self, e: usize) -> Vec<DVec3> {
        let c = corners(&self.elements[e]);
        match &self.xyz {
            Some(xyz) => c.iter().map(|&k| xyz[k as usize]).collect(),
            None => c
                .iter()
                .map(|&k| self.nodes[k as usize].extend(0.0))
                .collect(),
        }
    }

    pub fn quad_count(&self) -> usize {
        self.elements
            .iter()
            .filter(|e| corner_count(e) == 4)
            .count()
    }

    pub fn triangle_count(&self) -> usize {
        self.elements.len() - self.quad_count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mesh_size_limit_refuses_only_faces_past_u32_indices() {
        assert!(check_mesh_size(100.0 * 50.0, 5.0).is_ok());
        // 4.29e9 nodes fit, exactly at the limit; twice that does not.
        assert!(check_mesh_size(MAX_MESH_NODES as f64, 1.0).is_ok());
        let e = check_mesh_size(2.0 * MAX_MESH_NODES as f64, 1.0).unwrap_err();
        assert!(e.to_string().contains("32-bit node indices"), "{e}");
        let e = check_mesh_size(5000.0, 1e-9).unwrap_err();
        assert!(e.to_string().contains("5.000e21 elements"), "{e}");
        // A size so small its square underflows is refused, not divided by zero into NaN.
        assert!(check_mesh_size(5000.0, 1e-200).is_err());
    }
}
