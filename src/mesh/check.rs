//! The mesh invariant checker: one function that every test making a mesh calls, so that
//! "valid" means the same thing everywhere. It trusts nothing the mesher says about its
//! mesh beyond the arrays themselves.
//!
//! Valid means: indices in range; every element counter-clockwise and strictly convex
//! (exact predicates); conformal (each edge used once on the boundary, or twice in opposite
//! directions inside); no orphan or duplicated nodes; the boundary edges forming exactly the
//! face's loops, with every host outer-loop point a node, bit for bit, in input order and
//! nothing else on the outer loop; element areas summing to the face area.
//!
//! Conformity plus positive orientation plus a boundary equal to the face's loops implies
//! the elements cover the face exactly once (the covering count at any point is the winding
//! number of the boundary), so no separate overlap search is needed.

use super::{corners, Element, Mesh};
use crate::face::Face;
use crate::geom::polygon::signed_area;
use crate::geom::predicates::orient;
use glam::{DMat2, DVec2};
use std::collections::BTreeMap;
use std::fmt;

/// How a hole's boundary may appear in the mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HoleBoundary {
    /// The hole's input points, bit for bit, in cyclic order.
    Exact,
    /// Re-discretized (a clocked washer hole): `count` nodes on the circle.
    OnCircle {
        center: DVec2,
        radius: f64,
        count: usize,
    },
    /// Re-discretized on a circle seen through a linear map (a washer hole sized where the
    /// surface map stretches, see `crate::metric`): `count` nodes p with
    /// |to_circle (p - center)| = radius.
    OnMappedCircle {
        center: DVec2,
        radius: f64,
        count: usize,
        to_circle: DMat2,
    },
}

/// Everything found wrong with a mesh (the first few of each kind).
#[derive(Debug, Clone, PartialEq)]
pub struct Defects(pub Vec<String>);

impl fmt::Display for Defects {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} mesh defect(s):", self.0.len())?;
        for m in &self.0 {
            write!(f, "\n  - {m}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Defects {}

const MAX_MESSAGES: usize = 20;

struct Sink(Vec<String>);

impl Sink {
    fn push(&mut self, m: String) {
        if self.0.len() < MAX_MESSAGES {
            self.0.push(m);
        } else if self.0.len() == MAX_MESSAGES {
            self.0.push("... (further defects not listed)".to_string());
        }
    }
}

/// Checks a mesh of `face` whose holes all keep their input points.
pub fn check_mesh(face: &Face, mesh: &Mesh) -> Result<(), Defects> {
    let holes = vec![HoleBoundary::Exact; face.holes.len()];
    check_mesh_with(face, mesh, &holes)
}

/// Checks a mesh of `face`, with each hole's expected boundary given in `holes`.
pub fn check_mesh_with(face: &Face, mesh: &Mesh, holes: &[HoleBoundary]) -> Result<(), Defects> {
    let mut s = Sink(Vec::new());
    check_into(face, mesh, holes, &mut s);
    if s.0.is_empty() {
        Ok(())
    } else {
        Err(Defects(s.0))
    }
}

/// Every element side as (lower node, higher node, whether it runs upward, element), in
/// the order of a full sort of those tuples: counted into one bucket per lower node (every
/// corner is below `n`, checked before), then each bucket sorted, which costs a few sides
/// per bucket instead of a sort of all of them.
fn sorted_edges(mesh: &Mesh, n: usize) -> Vec<(u32, u32, bool, u32)> {
    let side = |e: &Element, k: usize| {
        let c = corners(e);
        let (a, b) = (c[k], c[(k + 1) % c.len()]);
        (a.min(b), a.max(b), a < b)
    };
    let mut start = vec![0u32; n + 1];
    for e in &mesh.elements {
        for k in 0..corners(e).len() {
            start[side(e, k).0 as usize + 1] += 1;
        }
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut edges = vec![(0, 0, false, 0); start[n] as usize];
    for (ei, e) in mesh.elements.iter().enumerate() {
        for k in 0..corners(e).len() {
            let (lo, hi, up) = side(e, k);
            let at = &mut fill[lo as usize];
            edges[*at as usize] = (lo, hi, up, ei as u32);
            *at += 1;
        }
    }
    for w in start.windows(2) {
        edges[w[0] as usize..w[1] as usize].sort_unstable();
    }
    edges
}

/// Node ids by exact coordinates, sorted by (coordinates, id).
struct NodeIndex(Vec<((u64, u64), u32)>);

impl NodeIndex {
    /// The last node at exactly `key`.
    fn get(&self, key: &(u64, u64)) -> Option<&u32> {
        let end = self.0.partition_point(|e| e.0 <= *key);
        self.0[..end].last().filter(|e| e.0 == *key).map(|e| &e.1)
    }
}

fn check_into(face: &Face, mesh: &Mesh, holes: &[HoleBoundary], s: &mut Sink) {
    let n = mesh.nodes.len();
    if holes.len() != face.holes.len() {
        s.push(format!(
            "checker called with {} hole expectations for {} holes",
            holes.len(),
            face.holes.len()
        ));
        return;
    }
    if mesh.elements.is_empty() {
        s.push("mesh has no elements".to_string());
        return;
    }
    // --- structure ---
    let mut structural = false;
    for (i, p) in mesh.nodes.iter().enumerate() {
        if !p.is_finite() {
            s.push(format!("node {i} is not finite"));
            structural = true;
        }
    }
    for (ei, e) in mesh.elements.iter().enumerate() {
        let c = corners(e);
        if c.iter().any(|&k| k as usize >= n) {
            s.push(format!("element {ei} refers to a node >= {n}"));
            structural = true;
            continue;
        }
        for a in 0..c.len() {
            for b in a + 1..c.len() {
                if c[a] == c[b] {
                    s.push(format!("element {ei} repeats node {}", c[a]));
                    structural = true;
                }
            }
        }
    }
    if !mesh.element_zone.is_empty() && mesh.element_zone.len() != mesh.elements.len() {
        s.push(format!(
            "element_zone has {} entries for {} elements",
            mesh.element_zone.len(),
            mesh.elements.len()
        ));
    }
    if structural {
        return;
    }

    // --- orientation and convexity, exactly ---
    for (ei, e) in mesh.elements.iter().enumerate() {
        let c = corners(e);
        let m = c.len();
        for k in 0..m {
            let a = mesh.nodes[c[k] as usize];
            let b = mesh.nodes[c[(k + 1) % m] as usize];
            let d = mesh.nodes[c[(k + 2) % m] as usize];
            if orient(a, b, d) <= 0 {
                s.push(format!(
                    "element {ei} is inverted, degenerate or concave at node {}",
                    c[(k + 1) % m]
                ));
                break;
            }
        }
    }

    // --- orphans and duplicated coordinates ---
    let mut used = vec![false; n];
    for e in &mesh.elements {
        for &k in corners(e) {
            used[k as usize] = true;
        }
    }
    if let Some(k) = used.iter().position(|u| !u) {
        let count = used.iter().filter(|u| !**u).count();
        s.push(format!("{count} orphan node(s), first node {k}"));
    }
    let key = |p: DVec2| (p.x.to_bits(), p.y.to_bits());
    // Nodes by their exact coordinates: a sorted list (a tree map cost a fifth of the
    // check), each point answering for its last node, as a map filled in node order would.
    let mut sorted: Vec<((u64, u64), u32)> = mesh
        .nodes
        .iter()
        .enumerate()
        .map(|(i, p)| (key(*p), i as u32))
        .collect();
    sorted.sort_unstable();
    let mut repeated: Vec<(u32, u32)> = sorted
        .windows(2)
        .filter(|w| w[0].0 == w[1].0)
        .map(|w| (w[1].1, w[0].1))
        .collect();
    repeated.sort_unstable();
    for (i, prev) in repeated {
        let p = mesh.nodes[i as usize];
        s.push(format!("nodes {prev} and {i} are at the same point {p}"));
    }
    let by_coord = NodeIndex(sorted);

    // --- conformity ---
    let edges = sorted_edges(mesh, n);
    let mut next: BTreeMap<u32, u32> = BTreeMap::new();
    let mut incoming: BTreeMap<u32, u32> = BTreeMap::new();
    let mut i = 0;
    while i < edges.len() {
        let mut j = i + 1;
        while j < edges.len() && edges[j].0 == edges[i].0 && edges[j].1 == edges[i].1 {
            j += 1;
        }
        let (lo, hi) = (edges[i].0, edges[i].1);
        match j - i {
            1 => {
                let (a, b) = if edges[i].2 { (lo, hi) } else { (hi, lo) };
                if next.insert(a, b).is_some() {
                    s.push(format!("node {a} starts two boundary edges (non-manifold)"));
                }
                if incoming.insert(b, a).is_some() {
                    s.push(format!("node {b} ends two boundary edges (non-manifold)"));
                }
            }
            2 => {
                if edges[i].2 == edges[i + 1].2 {
                    s.push(format!(
                        "edge {lo}-{hi} runs the same way in elements {} and {} (flipped neighbour)",
                        edges[i].3,
                        edges[i + 1].3
                    ));
                }
            }
            k => s.push(format!("edge {lo}-{hi} is shared by {k} elements")),
        }
        i = j;
    }
    if next.len() != incoming.len() || next.keys().any(|k| !incoming.contains_key(k)) {
        s.push("boundary edges do not form closed loops".to_string());
        return;
    }

    // --- boundary loops ---
    let mut loops: Vec<Vec<u32>> = Vec::new();
    let mut seen: BTreeMap<u32, usize> = BTreeMap::new();
    for &start in next.keys() {
        if seen.contains_key(&start) {
            continue;
        }
        let mut lp = vec![start];
        seen.insert(start, loops.len());
        let mut cur = next[&start];
        while cur != start {
            if seen.insert(cur, loops.len()).is_some() || lp.len() > next.len() {
                s.push(format!("boundary loop through node {cur} is not simple"));
                return;
            }
            lp.push(cur);
            cur = next[&cur];
        }
        loops.push(lp);
    }

    // --- outer loop: host nodes, bit for bit, in order, nothing else ---
    let mut outer_ids = Vec::with_capacity(face.outer.len());
    for (pi, p) in face.outer.iter().enumerate() {
        match by_coord.get(&key(*p)) {
            Some(&k) => outer_ids.push(k),
            None => {
                s.push(format!(
                    "outer loop point {pi} {p} is not a node (moved or missing)"
                ));
                return;
            }
        }
    }
    if !mesh.outer_nodes.is_empty() && mesh.outer_nodes != outer_ids {
        s.push("outer_nodes does not list the nodes at the outer loop points".to_string());
    }
    let Some(&outer_loop) = seen.get(&outer_ids[0]) else {
        s.push("outer loop point 0 is not on the mesh boundary".to_string());
        return;
    };
    let lp = &loops[outer_loop];
    let at = lp.iter().position(|&k| k == outer_ids[0]).unwrap_or(0);
    let ok = lp.len() == outer_ids.len()
        && (0..lp.len()).all(|i| lp[(at + i) % lp.len()] == outer_ids[i]);
    if !ok {
        s.push(format!(
            "mesh outer boundary has {} nodes; it must be exactly the {} outer loop points in order",
            lp.len(),
            outer_ids.len()
        ));
    }

    // --- holes ---
    let mut claimed = vec![false; loops.len()];
    claimed[outer_loop] = true;
    let mut hole_area = 0.0;
    for (hi, (hole, expect)) in face.holes.iter().zip(holes).enumerate() {
        match *expect {
            HoleBoundary::Exact => {
                let ids: Option<Vec<u32>> = hole
                    .iter()
                    .map(|p| by_coord.get(&key(*p)).copied())
                    .collect();
                let Some(ids) = ids else {
                    s.push(format!("hole {hi}: an input point is not a node"));
                    continue;
                };
                let Some(&li) = seen.get(&ids[0]) else {
                    s.push(format!("hole {hi}: point 0 is not on the mesh boundary"));
                    continue;
                };
                let lp = &loops[li];
                let at = lp.iter().position(|&k| k == ids[0]).unwrap_or(0);
                let m = lp.len();
                let fwd = m == ids.len() && (0..m).all(|i| lp[(at + i) % m] == ids[i]);
                let bwd = m == ids.len() && (0..m).all(|i| lp[(at + m - i) % m] == ids[i]);
                if !(fwd || bwd) || claimed[li] {
                    s.push(format!(
                        "hole {hi}: the mesh boundary there is not exactly its {} points",
                        ids.len()
                    ));
                }
                claimed[li] = true;
                hole_area += signed_area(hole).abs();
            }
            HoleBoundary::OnCircle {
                center,
                radius,
                count,
            }
            | HoleBoundary::OnMappedCircle {
                center,
                radius,
                count,
                ..
            } => {
                let to_circle = match *expect {
                    HoleBoundary::OnMappedCircle { to_circle, .. } => to_circle,
                    _ => DMat2::IDENTITY,
                };
                // Far from the origin the nodes cannot sit closer to the circle than the
                // coordinates' own spacing (1.2e-4 at 1e12): a few units in the last place.
                let ulp = (center.abs().max_element() + radius) * f64::EPSILON;
                let tol = (1e-6 * radius).max(1e-9 * mesh.element_size).max(8.0 * ulp);
                let found = (0..loops.len()).find(|&li| {
                    !claimed[li]
                        && loops[li].len() == count
                        && loops[li].iter().all(|&k| {
                            let d = to_circle * (mesh.nodes[k as usize] - center);
                            (d.length() - radius).abs() <= tol
                        })
                });
                match found {
                    Some(li) => {
                        claimed[li] = true;
                        let pts: Vec<DVec2> =
                            loops[li].iter().map(|&k| mesh.nodes[k as usize]).collect();
                        hole_area += signed_area(&pts).abs();
                    }
                    None => s.push(format!(
                        "hole {hi}: no boundary loop of {count} nodes on its circle (r = {radius})"
                    )),
                }
            }
        }
    }
    if let Some(li) = claimed.iter().position(|c| !c) {
        s.push(format!(
            "a boundary loop of {} nodes through node {} belongs to no face loop (a gap or T-junction)",
            loops[li].len(),
            loops[li][0]
        ));
    }

    // --- area ---
    let expected = signed_area(&face.outer) - hole_area;
    let total: f64 = mesh
        .elements
        .iter()
        .map(|e| {
            let (pts, n) = crate::mesh::corner_points(&mesh.nodes, e);
            signed_area(&pts[..n])
        })
        .sum();
    if (total - expected).abs() > 1e-9 * expected.abs().max(f64::MIN_POSITIVE) {
        s.push(format!(
            "element areas sum to {total}, the face area is {expected}"
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::NO_NODE;

    /// A 2 x 2 grid of quads on [0, 2]^2; the outer loop lists the 8 boundary nodes.
    fn grid() -> (Face, Mesh) {
        let mut face = Face::new(1.0);
        let mut nodes = Vec::new();
        for y in 0..3 {
            for x in 0..3 {
                nodes.push(DVec2::new(x as f64, y as f64));
            }
        }
        let id = |x: u32, y: u32| y * 3 + x;
        let ring = [
            (0, 0),
            (1, 0),
            (2, 0),
            (2, 1),
            (2, 2),
            (1, 2),
            (0, 2),
            (0, 1),
        ];
        face.outer = ring
            .iter()
            .map(|&(x, y)| DVec2::new(x as f64, y as f64))
            .collect();
        let mut elements = Vec::new();
        for y in 0..2 {
            for x in 0..2 {
                elements.push([id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1)]);
            }
        }
        let mesh = Mesh {
            element_size: 1.0,
            nodes,
            elements,
            outer_nodes: ring.iter().map(|&(x, y)| id(x, y)).collect(),
            ..Mesh::default()
        };
        (face, mesh)
    }

    #[test]
    fn a_valid_grid_passes() {
        let (face, mesh) = grid();
        check_mesh(&face, &mesh).unwrap();
    }

    #[test]
    fn split_quad_into_triangles_still_passes() {
        let (face, mut mesh) = grid();
        let q = mesh.elements[0];
        mesh.elements[0] = [q[0], q[1], q[2], NO_NODE];
        mesh.elements.push([q[0], q[2], q[3], NO_NODE]);
        check_mesh(&face, &mesh).unwrap();
    }

    #[test]
    fn clockwise_element_fails() {
        let (face, mut mesh) = grid();
        mesh.elements[1].reverse();
        let d = check_mesh(&face, &mesh).unwrap_err();
        assert!(d.to_string().contains("inverted"), "{d}");
    }

    #[test]
    fn moved_host_node_fails() {
        let (face, mut mesh) = grid();
        mesh.nodes[1].x += 1e-12;
        let d = check_mesh(&face, &mesh).unwrap_err();
        assert!(d.to_string().contains("outer loop point 1"), "{d}");
    }

    #[test]
    fn missing_element_fails() {
        let (face, mut mesh) = grid();
        mesh.elements.pop();
        assert!(check_mesh(&face, &mesh).is_err());
    }

    #[test]
    fn t_junction_fails() {
        // Split the right column's left edge with a node that the left column ignores.
        let (face, mut mesh) = grid();
        let mid = mesh.nodes.len() as u32;
        mesh.nodes.push(DVec2::new(1.0, 0.5));
        mesh.elements[1] = [1, 2, 5, NO_NODE];
        mesh.elements.push([1, 5, mid, NO_NODE]);
        mesh.elements.push([mid, 5, 4, NO_NODE]);
        let d = check_mesh(&face, &mesh).unwrap_err();
        assert!(!d.0.is_empty());
    }

    #[test]
    fn extra_node_on_outer_loop_fails() {
        let (face, mut mesh) = grid();
        let mid = mesh.nodes.len() as u32;
        mesh.nodes.push(DVec2::new(0.5, 0.0));
        mesh.elements[0] = [0, mid, 4, 3];
        mesh.elements.push([mid, 1, 4, NO_NODE]);
        let d = check_mesh(&face, &mesh).unwrap_err();
        assert!(
            d.to_string().contains("exactly the 8 outer loop points"),
            "{d}"
        );
    }

    #[test]
    fn wrong_outer_nodes_fails() {
        let (face, mut mesh) = grid();
        mesh.outer_nodes.swap(0, 1);
        assert!(check_mesh(&face, &mesh).is_err());
    }

    #[test]
    fn square_hole_exact_and_on_circle() {
        // 4 x 4 outer, 1 x 1 hole in the middle, 8 quads around it.
        let mut face = Face::new(1.0);
        let o = [(0., 0.), (3., 0.), (3., 3.), (0., 3.)];
        let h = [(1., 1.), (2., 1.), (2., 2.), (1., 2.)];
        face.outer = o.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
        face.holes = vec![h.iter().map(|&(x, y)| DVec2::new(x, y)).collect()];
        let mut nodes: Vec<DVec2> = face.outer.clone();
        nodes.extend(face.holes[0].iter().copied());
        let elements = vec![[0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]];
        let mesh = Mesh {
            element_size: 1.0,
            nodes,
            elements,
            ..Mesh::default()
        };
        check_mesh(&face, &mesh).unwrap();
        let circle = HoleBoundary::OnCircle {
            center: DVec2::new(1.5, 1.5),
            radius: 0.5f64.sqrt(),
            count: 4,
        };
        check_mesh_with(&face, &mesh, &[circle]).unwrap();
        let wrong = HoleBoundary::OnCircle {
            center: DVec2::new(1.5, 1.5),
            radius: 0.5,
            count: 4,
        };
        assert!(check_mesh_with(&face, &mesh, &[wrong]).is_err());
    }
}
