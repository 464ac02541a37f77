//! Local re-meshing of triangle pairs: two triangles a few elements apart, the elements on
//! a shortest path between them and every element touching that path make a patch whose
//! boundary has an even number of edges (the two triangles' odd counts cancel), which an
//! all-quad mesh can fill. The patch is meshed anew by the mesher itself, its boundary
//! nodes frozen bit for bit, with the requested placement and a few others (the placement
//! of rows and lattice decides whether a narrow section's counts pair up, and only the
//! patch pays for each try), and the new elements replace the patch's where they have
//! fewer triangles, fail no group of the quality report more often, and leave the face's
//! condition number (eq. 18) no lower. Elements outside the patch do not change: its
//! boundary nodes stay where they are.
//!
//! Where [`super::requad`] re-splits the polygon of a path with the nodes it has, a patch
//! gets new interior nodes, rows and lattice of its own. Measured over the example faces
//! with the mesher bench: 82 -> 74 triangles, no face failing more in any group
//! (exhaust_face5 2 -> 0, voron_mic6_bed300_face20 4 -> 0, caxif_pm2_rotor_face301 5 -> 3
//! of 25, its condition number 0.123 -> 0.236), for 102 patch meshings and 20 % more of
//! the mesher's instructions (callgrind on examples/mesh_faces: 1 970.6 M -> 2 362.5 M).
//! The mesher runs it after the variants ([`super::variants`]), on the face itself and not
//! on a Cartesian core's zones, only when asked ([`super::MeshParams::pair_patches`], off
//! by default for its cost on the small faces it does not help; not measured on the
//! pipeline's boolean faces).

use super::quad_dominant::MeshOutcome;
use super::requad::{failures_of, local_mesh, no_worse, path_back, union_boundary};
use super::{corners, Domain, Element, Mesh, MeshParams, NO_NODE};
use crate::quality::report::evaluate;
use crate::quality::Thresholds;
use std::time::Instant;

/// Most elements on the path between the two triangles, the triangles included (14
/// paired no more over the example faces).
const MAX_PATH: usize = 8;

/// Rings of elements round the path a patch takes in, tried in turn: one ring paired
/// exhaust_face5's and voron_mic6_bed300_face20's triangles, two caxif_pm2_rotor_face301's
/// (and with two rings alone the first two kept theirs).
const RINGS: usize = 2;

/// Placements tried on a patch (row depth factor, row gap, boundary gap in Eg), after the
/// requested one. Over the example faces the requested placement won twice on
/// voron_mic6_bed300_face20 and this one once on exhaust_face5; three more (the deeper
/// and shallower row placements an earlier [`super::variants`] tried) won no patch and
/// cost 40 % of the mesher's instructions.
const PLACEMENTS: [(f64, f64, f64); 1] = [(1.3, 0.5, 0.5)];

fn is_triangle(e: &Element) -> bool {
    e[3] == NO_NODE
}

/// Element adjacency across edges, as (sorted edge, element) pairs sorted: the element on
/// the other side of an edge is found by binary search.
struct Edges(Vec<((u32, u32), u32)>);

impl Edges {
    fn new(elements: &[Element]) -> Edges {
        let mut v = Vec::with_capacity(4 * elements.len());
        for (i, e) in elements.iter().enumerate() {
            let c = corners(e);
            for k in 0..c.len() {
                let (a, b) = (c[k], c[(k + 1) % c.len()]);
                v.push(((a.min(b), a.max(b)), i as u32));
            }
        }
        v.sort_unstable();
        Edges(v)
    }

    fn across(&self, x: u32, a: u32, b: u32) -> Option<u32> {
        let key = (a.min(b), a.max(b));
        let i = self.0.partition_point(|(k, _)| *k < key);
        self.0[i..]
            .iter()
            .take_while(|(k, _)| *k == key)
            .map(|&(_, e)| e)
            .find(|&e| e != x)
    }
}

/// The shortest element path (breadth-first, in edge order) from triangle `t` to another
/// triangle, at most [`MAX_PATH`] elements, or `None`.
fn path_to_triangle(t: u32, elements: &[Element], edges: &Edges) -> Option<Vec<u32>> {
    let mut seen: Vec<(u32, usize)> = vec![(t, usize::MAX)];
    let mut depth = vec![1usize];
    let mut head = 0;
    while head < seen.len() {
        let (x, _) = seen[head];
        let c = corners(&elements[x as usize]);
        for k in 0..c.len() {
            let Some(y) = edges.across(x, c[k], c[(k + 1) % c.len()]) else {
                continue;
            };
            if seen.iter().any(|s| s.0 == y) {
                continue;
            }
            if is_triangle(&elements[y as usize]) {
                return Some(path_back(y, head, |i| seen[i]));
            }
            if depth[head] + 2 <= MAX_PATH {
                seen.push((y, head));
                depth.push(depth[head] + 1);
            }
        }
        head += 1;
    }
    None
}

/// The patch round `path`: its elements and every element sharing a node with them.
fn patch_of(path: &[u32], elements: &[Element]) -> Vec<u32> {
    let mut nodes: Vec<u32> = path
        .iter()
        .flat_map(|&x| corners(&elements[x as usize]).to_vec())
        .collect();
    nodes.sort_unstable();
    nodes.dedup();
    (0..elements.len() as u32)
        .filter(|&i| {
            corners(&elements[i as usize])
                .iter()
                .any(|k| nodes.binary_search(k).is_ok())
        })
        .collect()
}

/// Eq. 18's condition number of `m` (0 where the report has none).
fn condition(m: &Mesh) -> f64 {
    evaluate(m, &Thresholds::default())
        .condition_number
        .unwrap_or(0.0)
}

/// The new mesh of the face with `patch` (element slots of `m`, sorted) re-meshed by
/// `mesh`, where some placement ([`PLACEMENTS`]) gives it fewer triangles, no failure
/// group worse and a condition number no lower than `cond`; with its condition number.
#[allow(clippy::too_many_arguments)]
fn remesh_patch(
    domain: &Domain,
    params: &MeshParams,
    m: &Mesh,
    patch: &[u32],
    frozen: usize,
    cond: &mut Option<f64>,
    mesh: fn(&Domain, &MeshParams) -> crate::error::Result<MeshOutcome>,
) -> Option<(Mesh, f64)> {
    let eg = params.element_size;
    let boundary = union_boundary(&m.elements, patch)?;
    // Nodes inside the patch go away with it: never a loop node.
    let mut inside: Vec<u32> = patch
        .iter()
        .flat_map(|&x| corners(&m.elements[x as usize]).to_vec())
        .filter(|k| !boundary.contains(k))
        .collect();
    inside.sort_unstable();
    inside.dedup();
    if inside.iter().any(|&k| (k as usize) < frozen) {
        return None;
    }
    let old: Vec<Element> = patch.iter().map(|&x| m.elements[x as usize]).collect();
    let old_tris = old.iter().filter(|e| is_triangle(e)).count();
    let old_fails = failures_of(&local_mesh(&m.nodes, &old, eg));
    let sub = Domain {
        name: format!("{} patch", domain.name),
        outer: boundary.iter().map(|&k| m.nodes[k as usize]).collect(),
        inner: Vec::new(),
    };
    let mut tries = vec![*params];
    for (depth, row_gap, gap) in PLACEMENTS {
        let mut p = *params;
        p.row_depth *= depth;
        p.row_gap = row_gap;
        p.boundary_gap = gap;
        tries.push(p);
    }
    for mut p in tries {
        p.row_variants = false;
        p.cartesian_core = false;
        p.far_pairs = false;
        p.pair_patches = false;
        let Ok(new) = mesh(&sub, &p) else {
            continue;
        };
        let nm = &new.mesh;
        if nm.triangle_count() >= old_tris
            || nm.nodes.len() < boundary.len()
            || (0..boundary.len())
                .any(|k| nm.nodes[k].to_array() != m.nodes[boundary[k] as usize].to_array())
        {
            continue;
        }
        let fails = failures_of(&local_mesh(&nm.nodes, &nm.elements, eg));
        if !no_worse(&fails, &old_fails) {
            continue;
        }
        // The face with the patch replaced.
        let (mut nodes, mut elements) = spliced(m, patch, &boundary, nm);
        super::cleanup::drop_unused_nodes(&mut nodes, &mut elements, frozen);
        let candidate = Mesh {
            nodes,
            elements,
            ..m.clone()
        };
        let c = condition(&candidate);
        if c >= *cond.get_or_insert_with(|| condition(m)) {
            return Some((candidate, c));
        }
    }
    None
}

/// The nodes and elements of `m` with the elements in the sorted slots `patch` replaced by
/// those of `new`, a mesh whose first nodes are `m`'s nodes `boundary` (bit for bit) and
/// whose other nodes are appended. Nodes only the patch used stay, unused.
pub(super) fn spliced(
    m: &Mesh,
    patch: &[u32],
    boundary: &[u32],
    new: &Mesh,
) -> (Vec<glam::DVec2>, Vec<Element>) {
    let mut nodes = m.nodes.clone();
    let mut map: Vec<u32> = boundary.to_vec();
    for &q in &new.nodes[boundary.len()..] {
        map.push(nodes.len() as u32);
        nodes.push(q);
    }
    let mut elements: Vec<Element> = m
        .elements
        .iter()
        .enumerate()
        .filter(|(i, _)| patch.binary_search(&(*i as u32)).is_err())
        .map(|(_, e)| *e)
        .collect();
    for e in &new.elements {
        let mut g = *e;
        for k in g.iter_mut().take(super::corner_count(e)) {
            *k = map[*k as usize];
        }
        elements.push(g);
    }
    (nodes, elements)
}

/// Re-meshes triangle pairs of `out` (the mesh of `domain`) in patches (module doc), each
/// patch by `mesh` with the core and the variants off: for each triangle in element order,
/// the path to its nearest triangle, the patch of the elements touching the path, then
/// (where that fails) of those touching the patch. Returns the triangles removed, halved.
pub fn remesh_triangle_pairs(
    domain: &Domain,
    params: &MeshParams,
    out: &mut MeshOutcome,
    mesh: fn(&Domain, &MeshParams) -> crate::error::Result<MeshOutcome>,
) -> usize {
    let started = Instant::now();
    let frozen = domain.loop_point_count();
    let before = out.mesh.triangle_count();
    // The face's condition number, worked out when a patch first needs it.
    let mut cond: Option<f64> = None;
    let mut edges: Option<Edges> = None;
    // The path from the other triangle back often makes the same patch: each is tried
    // once until the mesh changes.
    let mut tried: Vec<Vec<u32>> = Vec::new();
    let mut t = 0;
    while t < out.mesh.elements.len() {
        let m = &out.mesh;
        if !is_triangle(&m.elements[t]) {
            t += 1;
            continue;
        }
        let adjacency = edges.get_or_insert_with(|| Edges::new(&m.elements));
        let Some(path) = path_to_triangle(t as u32, &m.elements, adjacency) else {
            t += 1;
            continue;
        };
        let mut patch = path;
        let mut done = None;
        for _ in 0..RINGS {
            patch = patch_of(&patch, &m.elements);
            if tried.contains(&patch) {
                continue;
            }
            tried.push(patch.clone());
            done = remesh_patch(domain, params, m, &patch, frozen, &mut cond, mesh);
            if done.is_some() {
                break;
            }
        }
        match done {
            // Slot `t` now holds another element and is looked at again (each change
            // removes a triangle, so this ends).
            Some((new, c)) => {
                out.mesh = new;
                cond = Some(c);
                edges = None;
                tried.clear();
            }
            None => t += 1,
        }
    }
    let removed = (before - out.mesh.triangle_count()) / 2;
    out.after_late_pass(domain, removed > 0, started);
    removed
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::check::check_mesh;
    use crate::mesh::mesh_domain;
    use crate::mesh::test_loops::rect;

    #[test]
    fn a_split_quad_is_meshed_again_without_triangles() {
        let domain = Domain {
            name: "plate".into(),
            outer: rect(12.0, 8.0, 1.0),
            inner: Vec::new(),
        };
        let mut p = MeshParams::new(1.0);
        p.transfinite = false;
        p.row_variants = false;
        let mut out = mesh_domain(&domain, &p).unwrap();
        assert_eq!(out.mesh.triangle_count(), 0);
        // Split the quads of two free nodes' stars into triangle pairs: two pairs to
        // re-mesh, each a patch whose boundary has an even number of edges.
        let frozen = domain.loop_point_count();
        let mut split = 0;
        for i in 0..out.mesh.elements.len() {
            let e = out.mesh.elements[i];
            if split < 2 && e.iter().all(|&k| k as usize >= frozen) && e[3] != NO_NODE {
                out.mesh.elements[i] = [e[0], e[1], e[2], NO_NODE];
                out.mesh.elements.push([e[0], e[2], e[3], NO_NODE]);
                split += 1;
            }
        }
        assert_eq!(out.mesh.triangle_count(), 2 * split);
        let removed = remesh_triangle_pairs(&domain, &p, &mut out, mesh_domain);
        assert!(removed >= 1, "no pair re-meshed");
        assert!(out.mesh.triangle_count() < 2 * split);
        check_mesh(&domain.to_face(1.0), &out.mesh).unwrap();
        assert_eq!(out.mesh.nodes[..domain.outer.len()], domain.outer[..]);
        // Same input, same mesh.
        let mut again = mesh_domain(&domain, &p).unwrap();
        let mut split = 0;
        for i in 0..again.mesh.elements.len() {
            let e = again.mesh.elements[i];
            if split < 2 && e.iter().all(|&k| k as usize >= frozen) && e[3] != NO_NODE {
                again.mesh.elements[i] = [e[0], e[1], e[2], NO_NODE];
                again.mesh.elements.push([e[0], e[2], e[3], NO_NODE]);
                split += 1;
            }
        }
        remesh_triangle_pairs(&domain, &p, &mut again, mesh_domain);
        assert_eq!(again.mesh, out.mesh);
    }
}
