//! Smoothing across zone borders (issue 7): after assembly, the free nodes of the washer
//! templates' mapping layers (row and transition nodes, between the outer washer ring and
//! the box) and the boolean face's free nodes next to a box are smoothed together, under a
//! guard stricter than the residual mesher's: a move is kept only if no element of its star
//! fails more Table I criteria than before, none scores worse, and the star as a whole gets
//! better (fewer failures, or a better worst score), every element staying strictly convex.
//!
//! Frozen, bit for bit: every node on a zone loop (the face's outer loop and holes, box
//! loops, ring loops), every template node on or inside the outer washer ring (the rings'
//! pattern: nodes on common rays at the ring radii), and every node of a washer-ring zone.
//! Box loop nodes are frozen, so the two kinds of free node share no element: "together"
//! means one pass over both, in node order, not a coupled move.

use crate::face::Face;
use crate::imprint::topology::ZoneKind;
use crate::imprint::Imprint;
use crate::mesh::shape::{angle_score, is_convex};
use crate::mesh::smooth::{next_sweep, Incidence, COMPASS};
use crate::mesh::{corners, Mesh};
use crate::quality::metrics::element_metrics;
use crate::quality::Thresholds;
use glam::{DVec2, DVec3};

/// What zone-border smoothing did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BorderStats {
    /// Free nodes of template mapping layers, and of the boolean face next to a box.
    pub template_nodes: usize,
    pub boolean_nodes: usize,
    /// Moves kept.
    pub moves: usize,
}

/// Sweeps over the free nodes; a sweep that keeps no move ends the smoothing, and a later
/// sweep visits only nodes next to a move.
const SWEEPS: usize = 6;

/// A star whose worst element scores at least this and fails nothing is left alone (the
/// residual mesher's smoothing uses the same level).
const GOOD_ENOUGH: f64 = 0.9;

/// A template node further than this share of the outer washer radius beyond it is in the
/// mapping layer; the ring nodes lie on their radii up to rounding (the templates are built
/// at the origin and moved into place).
const RING_TOLERANCE: f64 = 1e-9;

/// Compass steps per node and sweep, kept or not: a search that keeps finding small gains
/// at one step length is bounded too.
const COMPASS_MOVES: usize = 8;

fn key(p: DVec2) -> (u64, u64) {
    (p.x.to_bits(), p.y.to_bits())
}

/// The free nodes of `mesh` that zone-border smoothing may move, as (template, boolean)
/// node lists in increasing order: every free node of a template mapping layer, and the
/// boolean face's free nodes next to a box. The boolean face's other failing elements are
/// the residual mesher's to mend: taking them here too mended 0.8 % more elements of the
/// example faces for 14 % more pipeline time (`cargo bench --bench pipeline -- --bench`:
/// 2 892 against 2 915 failed, 321 against 281 ms).
pub fn border_nodes(face: &Face, imp: &Imprint, mesh: &Mesh) -> (Vec<u32>, Vec<u32>) {
    let n = mesh.nodes.len();
    let mut on_loop = vec![false; n];
    // A sorted list, searched per node (a tree set cost twice as much).
    let mut loop_points: Vec<(u64, u64)> = (0..imp.topology.faces.len())
        .flat_map(|z| {
            (0..imp.topology.faces[z].loops.len()).flat_map(move |l| {
                imp.topology
                    .loop_points(z, l)
                    .into_iter()
                    .map(key)
                    .collect::<Vec<_>>()
            })
        })
        .collect();
    loop_points.sort_unstable();
    loop_points.dedup();
    for (i, p) in mesh.nodes.iter().enumerate() {
        on_loop[i] = loop_points.binary_search(&key(*p)).is_ok();
    }
    // Per node: 0 unused, 1 boolean only, 2 template, 3 frozen (ring zone, washer ring).
    let mut class = vec![0u8; n];
    let mut box_node = vec![false; n];
    for (ei, e) in mesh.elements.iter().enumerate() {
        let z = mesh.element_zone.get(ei).copied().unwrap_or(u32::MAX) as usize;
        let kind = imp.topology.faces.get(z).map(|f| f.kind);
        for &k in corners(e) {
            let k = k as usize;
            match kind {
                Some(ZoneKind::Boolean) => class[k] = class[k].max(1),
                Some(ZoneKind::BoxWithHole) => {
                    class[k] = class[k].max(2);
                    if on_loop[k] {
                        box_node[k] = true;
                    }
                }
                _ => class[k] = 3,
            }
        }
    }
    // Template nodes on or inside the outer washer ring stay. Each zone's elements are
    // listed once (scanning every element per box cost a face with many boxes dearly).
    let by_zone = ZoneElements::new(mesh, imp.topology.faces.len());
    for zm in &imp.zone_meshes {
        if imp.topology.faces[zm.zone].kind != ZoneKind::BoxWithHole {
            continue;
        }
        let rep = &imp.holes[zm.hole];
        let (Some(c), Some(r), Some(ctl)) = (rep.center, rep.radius, rep.control) else {
            // Without the washer's circle nothing says which nodes are rings: keep all.
            for &ei in by_zone.of(zm.zone) {
                for &k in corners(&mesh.elements[ei as usize]) {
                    class[k as usize] = 3;
                }
            }
            continue;
        };
        let outer = r + face.washer_controls[ctl].thickness;
        let c = DVec2::new(c[0], c[1]);
        for &ei in by_zone.of(zm.zone) {
            for &k in corners(&mesh.elements[ei as usize]) {
                if mesh.nodes[k as usize].distance(c) <= outer * (1.0 + RING_TOLERANCE) {
                    class[k as usize] = 3;
                }
            }
        }
    }
    // Boolean nodes next to a box: sharing an element with a box loop node.
    let mut near_box = vec![false; n];
    for e in &mesh.elements {
        let c = corners(e);
        if c.iter().any(|&k| box_node[k as usize]) {
            for &k in c {
                near_box[k as usize] = true;
            }
        }
    }
    let mut template = Vec::new();
    let mut boolean = Vec::new();
    for i in 0..n {
        if on_loop[i] {
            continue;
        }
        match class[i] {
            1 if near_box[i] => boolean.push(i as u32),
            2 => template.push(i as u32),
            _ => {}
        }
    }
    (template, boolean)
}

/// Each zone's elements, in element order, in one flat array.
struct ZoneElements {
    start: Vec<u32>,
    items: Vec<u32>,
}

impl ZoneElements {
    /// Zones `0..zones`; an element of no such zone is in no list.
    fn new(mesh: &Mesh, zones: usize) -> ZoneElements {
        let zone_of = |ei: usize| {
            let z = mesh.element_zone.get(ei).copied().unwrap_or(u32::MAX) as usize;
            (z < zones).then_some(z)
        };
        let mut start = vec![0u32; zones + 1];
        for ei in 0..mesh.elements.len() {
            if let Some(z) = zone_of(ei) {
                start[z + 1] += 1;
            }
        }
        for z in 0..zones {
            start[z + 1] += start[z];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; start[zones] as usize];
        for ei in 0..mesh.elements.len() {
            if let Some(z) = zone_of(ei) {
                items[fill[z] as usize] = ei as u32;
                fill[z] += 1;
            }
        }
        ZoneElements { start, items }
    }

    fn of(&self, zone: usize) -> &[u32] {
        match (self.start.get(zone), self.start.get(zone + 1)) {
            (Some(&a), Some(&b)) => &self.items[a as usize..b as usize],
            _ => &[],
        }
    }
}

/// An element's standing: how many Table I criteria it fails (an inverted element fails
/// them all), and its shape: the worst of the angle score ([`angle_score`]), 1 - taper and
/// 1 - skew / 90 degrees.
fn standing(nodes: &[DVec2], c: &[u32], eg: f64, th: &Thresholds) -> (u32, f64) {
    let mut p2 = [DVec2::ZERO; 4];
    let mut p3 = [DVec3::ZERO; 4];
    for (k, &i) in c.iter().enumerate() {
        p2[k] = nodes[i as usize];
        p3[k] = p2[k].extend(0.0);
    }
    let m = element_metrics(&p3[..c.len()]);
    if m.inverted || !is_convex(&p2[..c.len()]) {
        return (u32::MAX, -1.0);
    }
    // Shape alone: the template's sizes are the washer control's, not Eg's, and sizes
    // are in the failure count already.
    let s = angle_score(&p2[..c.len()])
        .min(1.0 - m.taper.unwrap_or(0.0))
        .min(1.0 - m.skew_deg / 90.0);
    let quad = c.len() == 4;
    let mut f = 0;
    f += (m.min_length < th.min_length_factor * eg) as u32;
    f += (m.max_edge > th.max_edge_factor * eg) as u32;
    f += (m.aspect_ratio > th.max_aspect_ratio) as u32;
    f += (m.skew_deg > th.max_skew_deg) as u32;
    if quad {
        f += (m.scaled_jacobian < th.min_scaled_jacobian) as u32;
        f += m.taper.is_some_and(|t| t > th.max_taper) as u32;
        f += (m.min_angle_deg < th.quad_min_angle_deg) as u32;
        f += (m.max_angle_deg > th.quad_max_angle_deg) as u32;
    } else {
        f += (m.min_angle_deg < th.tria_min_angle_deg) as u32;
        f += (m.max_angle_deg > th.tria_max_angle_deg) as u32;
    }
    (f, s)
}

/// The standing of the elements of `star` into `out`, element by element, and whether
/// they pass the guard against `before` ([`guard_passes`]): it stops at the first element
/// that fails more criteria or scores worse (then `out` is incomplete and not to be used),
/// which the whole star's standing would refuse all the same.
fn guarded_standing(
    mesh: &Mesh,
    star: &[u32],
    th: &Thresholds,
    before: &[(u32, f64)],
    out: &mut Vec<(u32, f64)>,
) -> bool {
    out.clear();
    for (&e, b) in star.iter().zip(before) {
        let a = standing(
            &mesh.nodes,
            corners(&mesh.elements[e as usize]),
            mesh.element_size,
            th,
        );
        if !element_no_worse(b, &a) {
            return false;
        }
        out.push(a);
    }
    guard_passes(before, out)
}

/// An element's part of the guard: no more failures, no worse score.
fn element_no_worse(before: &(u32, f64), after: &(u32, f64)) -> bool {
    after.0 <= before.0 && after.1 >= before.1 - 1e-12
}

/// Smooths the border nodes of an assembled mesh in place (see the module doc). The mesh
/// must be in (u, v) (3D coordinates, if any, are mapped afterwards).
pub fn smooth_zone_borders(
    face: &Face,
    imp: &Imprint,
    mesh: &mut Mesh,
    thresholds: &Thresholds,
) -> BorderStats {
    let eg = mesh.element_size;
    let (template, boolean) = border_nodes(face, imp, mesh);
    let mut stats = BorderStats {
        template_nodes: template.len(),
        boolean_nodes: boolean.len(),
        moves: 0,
    };
    let mut movable: Vec<u32> = template.iter().chain(&boolean).copied().collect();
    movable.sort_unstable();
    let mut in_template = vec![false; mesh.nodes.len()];
    template
        .iter()
        .for_each(|&v| in_template[v as usize] = true);
    if movable.is_empty() {
        return stats;
    }
    let inc = Incidence::new(mesh.nodes.len(), &mesh.elements);
    // Standings only of the elements around movable nodes: no other is ever read, and the
    // full Table I metrics of every element cost more than the smoothing itself on a large
    // boolean face (over the example faces 120 -> 73 M instructions in this pass).
    let mut value: Vec<(u32, f64)> = vec![(u32::MAX, -1.0); mesh.elements.len()];
    let mut known = vec![false; mesh.elements.len()];
    for &v in &movable {
        for &e in inc.of(v as usize) {
            if !std::mem::replace(&mut known[e as usize], true) {
                value[e as usize] = standing(
                    &mesh.nodes,
                    corners(&mesh.elements[e as usize]),
                    eg,
                    thresholds,
                );
            }
        }
    }
    let mut active = vec![true; mesh.nodes.len()];
    let mut next_active = vec![false; mesh.nodes.len()];
    let mut fresh: Vec<(u32, f64)> = Vec::new();
    let mut nbr: Vec<u32> = Vec::new();
    for _ in 0..SWEEPS {
        let mut moved = 0;
        for &v in &movable {
            let v = v as usize;
            if !active[v] {
                continue;
            }
            let star = inc.of(v);
            // A star with no failure and a good worst element has nothing to gain.
            if star.iter().all(|&e| {
                let x = value[e as usize];
                x.0 == 0 && x.1 >= GOOD_ENOUGH
            }) {
                continue;
            }
            nbr.clear();
            for &ei in star {
                let c = corners(&mesh.elements[ei as usize]);
                let m = c.len();
                let at = c.iter().position(|&k| k as usize == v).unwrap_or(0);
                nbr.push(c[(at + 1) % m]);
                nbr.push(c[(at + m - 1) % m]);
            }
            nbr.sort_unstable();
            nbr.dedup();
            if nbr.is_empty() {
                continue;
            }
            let target =
                nbr.iter().map(|&k| mesh.nodes[k as usize]).sum::<DVec2>() / nbr.len() as f64;
            let old = mesh.nodes[v];
            if target.distance_squared(old) <= (1e-6 * eg) * (1e-6 * eg) {
                continue;
            }
            let before: Vec<(u32, f64)> = star.iter().map(|&e| value[e as usize]).collect();
            let mut kept = false;
            for step in [1.0, 0.5, 0.25] {
                mesh.nodes[v] = old + step * (target - old);
                if guarded_standing(mesh, star, thresholds, &before, &mut fresh)
                    && star_convex(&mesh.nodes, &mesh.elements, star)
                {
                    kept = true;
                    break;
                }
            }
            // Where the Laplacian step is refused and an element fails, a compass search
            // (eight directions, steps 0.2 Eg down to 0.025 Eg) under the same guard, for
            // template nodes only: on the boolean face's nodes next to a box, which the
            // residual mesher has optimised already, it mended 1 of 2 916 failing elements
            // of the example faces for 10 % more pipeline time.
            if !kept && in_template[v] && before.iter().any(|x| x.0 > 0) {
                mesh.nodes[v] = old;
                let mut base = before.clone();
                let mut step = 0.2 * eg;
                let mut tries = 0;
                while step >= 0.025 * eg && tries < COMPASS_MOVES {
                    tries += 1;
                    let centre = mesh.nodes[v];
                    let mut found = false;
                    for d in COMPASS {
                        mesh.nodes[v] = centre + step * d;
                        if guarded_standing(mesh, star, thresholds, &base, &mut fresh)
                            && star_convex(&mesh.nodes, &mesh.elements, star)
                        {
                            found = true;
                            break;
                        }
                    }
                    if found {
                        base.clone_from(&fresh);
                        kept = true;
                    } else {
                        mesh.nodes[v] = centre;
                        step *= 0.5;
                    }
                }
                fresh.clone_from(&base);
            }
            if kept {
                for (&e, &x) in star.iter().zip(&fresh) {
                    value[e as usize] = x;
                }
                moved += 1;
                next_active[v] = true;
                for &k in &nbr {
                    next_active[k as usize] = true;
                }
            } else {
                mesh.nodes[v] = old;
            }
        }
        next_sweep(&mut active, &mut next_active);
        stats.moves += moved;
        if moved == 0 {
            break;
        }
    }
    stats
}

/// No element fails more criteria or scores worse, and the star gets fewer failures or a
/// better worst score.
fn guard_passes(before: &[(u32, f64)], after: &[(u32, f64)]) -> bool {
    let each = before
        .iter()
        .zip(after)
        .all(|(b, a)| element_no_worse(b, a));
    let fails = |s: &[(u32, f64)]| s.iter().map(|x| x.0 as u64).sum::<u64>();
    let worst = |s: &[(u32, f64)]| s.iter().map(|x| x.1).fold(f64::INFINITY, f64::min);
    each && (fails(after) < fails(before) || worst(after) > worst(before) + 1e-9)
}

fn star_convex(nodes: &[DVec2], elements: &[crate::mesh::Element], star: &[u32]) -> bool {
    star.iter().all(|&ei| {
        let c = corners(&elements[ei as usize]);
        let m = c.len();
        (0..m).all(|k| {
            crate::geom::predicates::orient(
                nodes[c[k] as usize],
                nodes[c[(k + 1) % m] as usize],
                nodes[c[(k + 2) % m] as usize],
            ) > 0
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::check::check_mesh_with;
    use crate::{mesh_face, Options};
    use std::collections::BTreeSet;

    fn demo(template: Option<&str>) -> (Face, crate::FaceMesh) {
        let face = crate::demo::demo_face();
        let options = Options {
            washer_template: template.map(str::to_string),
            ..Options::default()
        };
        let fm = mesh_face(&face, &options).unwrap();
        (face, fm)
    }

    #[test]
    fn mapping_layer_nodes_are_free_and_washer_rings_stay_bit_for_bit() {
        // Two-row mapping layers: 8 free nodes per box between the outer ring and the box.
        let (face, fm) = demo(Some("TM_8_1_1_1_r2"));
        let (template, _) = border_nodes(&face, &fm.imprint, &fm.mesh);
        let boxes = fm
            .holes
            .iter()
            .filter(|h| h.template.as_deref() == Some("TM_8_1_1_1_r2"))
            .count();
        assert!(boxes > 0);
        assert_eq!(template.len(), 8 * boxes);
        let at: BTreeSet<(u64, u64)> = fm.mesh.nodes.iter().map(|&p| key(p)).collect();
        for zm in &fm.imprint.zone_meshes {
            let rep = &fm.imprint.holes[zm.hole];
            let c = rep.center.map(|c| DVec2::new(c[0], c[1])).unwrap();
            let outer = rep.radius.unwrap() + face.washer_controls[rep.control.unwrap()].thickness;
            for (i, p) in zm.mesh.nodes.iter().enumerate() {
                let ring = p.distance(c) <= outer * (1.0 + RING_TOLERANCE);
                let on_box = zm.mesh.outer_nodes.contains(&(i as u32));
                if ring || on_box {
                    assert!(at.contains(&key(*p)), "hole {}: node {i} moved", zm.hole);
                }
            }
        }
        for &v in &template {
            let p = fm.mesh.nodes[v as usize];
            assert!(fm.imprint.holes.iter().any(|h| {
                h.center.is_some_and(|c| {
                    let r = h.radius.unwrap() + face.washer_controls[h.control.unwrap()].thickness;
                    p.distance(DVec2::new(c[0], c[1])) > r
                })
            }));
        }
    }

    #[test]
    fn displaced_border_nodes_come_back_without_a_new_failure() {
        let (face, fm) = demo(Some("TM_8_1_1_1_r2"));
        let mut mesh = fm.mesh.clone();
        let th = Thresholds::default();
        let eg = mesh.element_size;
        let (template, boolean) = border_nodes(&face, &fm.imprint, &mesh);
        let inc = Incidence::new(mesh.nodes.len(), &mesh.elements);
        // Push every border node 0.15 Eg along a fixed direction where its star stays
        // convex.
        for &v in template.iter().chain(&boolean) {
            let old = mesh.nodes[v as usize];
            mesh.nodes[v as usize] = old + 0.15 * eg * DVec2::new(0.6, 0.8);
            if !star_convex(&mesh.nodes, &mesh.elements, inc.of(v as usize)) {
                mesh.nodes[v as usize] = old;
            }
        }
        check_mesh_with(&face, &mesh, &fm.imprint.hole_boundaries).unwrap();
        let before: Vec<u32> = mesh
            .elements
            .iter()
            .map(|e| standing(&mesh.nodes, corners(e), eg, &th).0)
            .collect();
        let st = smooth_zone_borders(&face, &fm.imprint, &mut mesh, &th);
        assert!(st.moves > 0 && st.template_nodes > 0, "{st:?}");
        check_mesh_with(&face, &mesh, &fm.imprint.hole_boundaries).unwrap();
        let after: Vec<u32> = mesh
            .elements
            .iter()
            .map(|e| standing(&mesh.nodes, corners(e), eg, &th).0)
            .collect();
        for (e, (a, b)) in after.iter().zip(&before).enumerate() {
            assert!(a <= b, "element {e} fails {a} criteria, {b} before");
        }
        assert!(after.iter().sum::<u32>() < before.iter().sum::<u32>());
        // Same input, same output.
        let mut again = fm.mesh.clone();
        let mut once = fm.mesh.clone();
        smooth_zone_borders(&face, &fm.imprint, &mut again, &th);
        smooth_zone_borders(&face, &fm.imprint, &mut once, &th);
        assert_eq!(again, once);
    }
}
