//! Legacy VTK (ASCII) for ParaView: points in 3D (the surface map's xyz when present, else
//! (u, v, 0)), quads and triangles, the zone of each element as cell data.

use crate::mesh::{corners, Mesh};
use std::fmt::Write;

pub fn mesh_to_vtk(mesh: &Mesh) -> String {
    let mut s = String::new();
    let title = if mesh.name.is_empty() {
        "boximprint mesh"
    } else {
        &mesh.name
    };
    // The title line must be one line of at most 256 characters.
    let title: String = title.chars().filter(|c| *c != '\n').take(200).collect();
    let _ = write!(
        s,
        "# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET UNSTRUCTURED_GRID\n"
    );
    let _ = writeln!(s, "POINTS {} double", mesh.nodes.len());
    for (i, p) in mesh.nodes.iter().enumerate() {
        match &mesh.xyz {
            Some(x) => {
                let q = x[i];
                let _ = writeln!(s, "{} {} {}", q.x, q.y, q.z);
            }
            None => {
                let _ = writeln!(s, "{} {} 0", p.x, p.y);
            }
        }
    }
    let size: usize = mesh.elements.iter().map(|e| corners(e).len() + 1).sum();
    let _ = writeln!(s, "CELLS {} {}", mesh.elements.len(), size);
    for e in &mesh.elements {
        let c = corners(e);
        let _ = write!(s, "{}", c.len());
        for k in c {
            let _ = write!(s, " {k}");
        }
        s.push('\n');
    }
    let _ = writeln!(s, "CELL_TYPES {}", mesh.elements.len());
    for e in &mesh.elements {
        s.push_str(if corners(e).len() == 4 { "9\n" } else { "5\n" });
    }
    if mesh.element_zone.len() == mesh.elements.len() && !mesh.elements.is_empty() {
        let _ = writeln!(
            s,
            "CELL_DATA {}\nSCALARS zone int 1\nLOOKUP_TABLE default",
            mesh.elements.len()
        );
        for z in &mesh.element_zone {
            let _ = writeln!(s, "{z}");
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::NO_NODE;
    use glam::DVec2;

    #[test]
    fn writes_points_cells_and_types() {
        let mut m = Mesh::from_parts(
            1.0,
            vec![
                DVec2::ZERO,
                DVec2::X,
                DVec2::ONE,
                DVec2::Y,
                DVec2::new(2.0, 0.0),
            ],
            vec![[0, 1, 2, 3], [1, 4, 2, NO_NODE]],
        )
        .unwrap();
        m.element_zone = vec![0, 1];
        let v = mesh_to_vtk(&m);
        assert!(v.contains("POINTS 5 double"));
        assert!(v.contains("CELLS 2 9"));
        assert!(v.contains("4 0 1 2 3\n3 1 4 2\n"));
        assert!(v.contains("CELL_TYPES 2\n9\n5\n"));
        assert!(v.contains("SCALARS zone int 1"));
    }
}
