//! Washer rings without a box (a `ring_only` hole): Wnl rings of Wec quads on common rays,
//! the outermost ring conformal with the boolean face around it.

use crate::mesh::Mesh;
use glam::DVec2;

/// The ring mesh of a hole of `radius` about `center`: nodes on `layers + 1` circles at
/// radii r + k Wlthk / Wnl, on the rays at `angles` (increasing, counter-clockwise).
/// Returns the mesh, the hole loop and the outer ring loop, both counter-clockwise.
pub fn ring_mesh(
    center: DVec2,
    radius: f64,
    thickness: f64,
    layers: u32,
    angles: &[f64],
) -> (Mesh, Vec<DVec2>, Vec<DVec2>) {
    let n = angles.len() as u32;
    let mut nodes = Vec::with_capacity(((layers + 1) * n) as usize);
    for k in 0..=layers {
        let r = radius + thickness * k as f64 / layers as f64;
        for &a in angles {
            nodes.push(center + r * DVec2::from_angle(a));
        }
    }
    let id = |k: u32, j: u32| k * n + (j % n);
    let mut elements = Vec::with_capacity((layers * n) as usize);
    for k in 0..layers {
        for j in 0..n {
            elements.push([id(k, j), id(k + 1, j), id(k + 1, j + 1), id(k, j + 1)]);
        }
    }
    let hole = nodes[..n as usize].to_vec();
    let outer = nodes[(layers * n) as usize..].to_vec();
    let mesh = Mesh {
        nodes,
        elements,
        ..Mesh::default()
    };
    (mesh, hole, outer)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::Face;
    use crate::mesh::check::{check_mesh_with, HoleBoundary};

    #[test]
    fn rings_are_valid_meshes_of_their_annulus() {
        for (n, layers) in [(6, 1), (8, 2), (12, 1), (7, 3)] {
            let angles: Vec<f64> = (0..n)
                .map(|j| j as f64 * std::f64::consts::TAU / n as f64 + 0.1)
                .collect();
            let c = DVec2::new(10.0, -3.0);
            let (mut mesh, hole, outer) = ring_mesh(c, 2.0, 1.5, layers, &angles);
            mesh.element_size = 1.0;
            let mut face = Face::new(1.0);
            face.outer = outer;
            face.holes = vec![hole];
            check_mesh_with(&face, &mesh, &[HoleBoundary::Exact]).unwrap();
            assert_eq!(mesh.elements.len(), n * layers as usize);
        }
    }
}
