//! The closed-form construction of one template mesh.

use super::boundary::{box_boundary_points, check_box};
use super::{
    BoxSpec, HoleSpec, TemplateChoice, TemplateMesh, TemplateQuality, WasherSpec, MAX_ANGLE_DEG,
    MIN_ANGLE_DEG, MIN_SCALED_JACOBIAN,
};
use crate::error::{Error, Result};
use crate::mesh::{corners, Element, Mesh};
use crate::quality::element_metrics;
use glam::DVec2;

/// Where between its inner edge and the box a transition's inner nodes may sit (fractions
/// of the way out): a fixed set, so the construction stays a fixed amount of arithmetic and
/// gives the same nodes everywhere.
const TRANSITION_DEPTHS: [f64; 11] = [
    0.2, 0.26, 0.32, 0.38, 0.44, 0.5, 0.56, 0.62, 0.68, 0.74, 0.8,
];

/// Builds the template mesh of `choice` for one box, hole and washer control.
///
/// Refuses, naming the reason: bad numbers; `washer.elements` other than the choice's Wec;
/// a box that does not hold the washer rings plus room for one more ring (paper-notes item
/// 10: every box side at least r + Wlthk + Wlthk / Wnl from the hole centre); and any
/// template whose worst element falls outside the quality every template promises
/// (angles within 30..150 degrees, scaled Jacobian >= 0.6).
pub fn build(
    box_: &BoxSpec,
    hole: &HoleSpec,
    washer: &WasherSpec,
    choice: &TemplateChoice,
) -> Result<TemplateMesh> {
    let name = choice.name();
    let bad = |what: String| Error::InvalidTemplate {
        template: name.clone(),
        what,
    };
    check_box(box_)?;
    if !(hole.center.is_finite() && hole.radius.is_finite() && hole.radius > 0.0) {
        return Err(bad(format!(
            "hole centre {} must be finite and its radius {} > 0",
            hole.center, hole.radius
        )));
    }
    if washer.elements != choice.elements() {
        return Err(bad(format!(
            "the washer control asks for {} hole elements, the template has {}",
            washer.elements,
            choice.elements()
        )));
    }
    if washer.layers < 1 || washer.layers > 64 {
        return Err(bad(format!(
            "washer layers must be 1..=64, got {}",
            washer.layers
        )));
    }
    if !(washer.thickness.is_finite() && washer.thickness > 0.0) {
        return Err(bad(format!(
            "washer thickness must be finite and > 0, got {}",
            washer.thickness
        )));
    }
    let axis = DVec2::from_angle(box_.angle);
    let n = choice.elements() as usize;
    let layers = washer.layers as usize;
    let ring_step = washer.thickness / layers as f64;
    let outer_radius = hole.radius + washer.thickness;
    // Room: the nearest box side must leave one more ring's thickness outside the washer.
    let offset = hole.center - box_.center;
    let clearance = 0.5 * box_.side - axis.dot(offset).abs().max(axis.perp().dot(offset).abs());
    let needed = outer_radius + ring_step;
    if clearance < needed * (1.0 - 1e-12) {
        return Err(bad(format!(
            "box side {} leaves {clearance} from the hole centre to the nearest side; the washer (r {} + Wlthk {}) and one more ring need {needed}",
            box_.side, hole.radius, washer.thickness
        )));
    }

    // Nodes: rings from the hole outwards, the box, then row loops and transition nodes.
    let angles = choice.hole_node_angles();
    let dirs: Vec<DVec2> = angles
        .iter()
        .map(|&a| axis.rotate(DVec2::from_angle(a)))
        .collect();
    let mut nodes: Vec<DVec2> = Vec::with_capacity((layers + 1) * n + 2 * n + 16);
    for k in 0..=layers {
        let rho = if k == layers {
            outer_radius
        } else {
            hole.radius + k as f64 * ring_step
        };
        nodes.extend(dirs.iter().map(|&d| hole.center + rho * d));
    }
    let ring = |k: usize, i: usize| (k * n + i % n) as u32;
    let counts = choice.side_counts();
    let box_pts = box_boundary_points(box_, counts)?;
    let m = box_pts.len();
    let box_start = nodes.len();
    nodes.extend_from_slice(&box_pts);
    let boxn = |j: usize| (box_start + j % m) as u32;

    let mut elements: Vec<Element> = Vec::with_capacity(layers * n + n + 16);
    for k in 0..layers {
        for i in 0..n {
            elements.push([
                ring(k, i),
                ring(k + 1, i),
                ring(k + 1, i + 1),
                ring(k, i + 1),
            ]);
        }
    }

    // Mapping layer: each outer-ring node's spoke goes to one box node; the corner spokes
    // bound the sides, and a ring edge with a transition spans three box segments.
    let corner_nodes = choice.corner_nodes();
    let base = choice.base_counts();
    let transitions = choice.transitions();
    let mut target = vec![0usize; n];
    let mut spans: Vec<(usize, usize, bool)> = Vec::with_capacity(n);
    let mut side_start = 0usize;
    for s in 0..4 {
        let with_transition = transition_edges(base[s], transitions[s]);
        let mut at = side_start;
        for (e, &t) in with_transition.iter().enumerate() {
            let i = (corner_nodes[s] + e as i64).rem_euclid(n as i64) as usize;
            target[i] = at;
            spans.push((i, at, t));
            at += if t { 3 } else { 1 };
        }
        side_start += counts[s] as usize;
    }
    // Rows split every spoke evenly; all but the outermost are plain quads.
    let rows = choice.rows() as usize;
    let mut row_loop: Vec<u32> = (0..n).map(|i| ring(layers, i)).collect();
    // A transition needs about two of its box segments of depth: with transitions the
    // outermost row takes two shares of the spoke, the others one.
    let shares = if transitions.iter().any(|&t| t > 0) {
        rows + 1
    } else {
        rows
    };
    for l in 1..rows {
        let frac = l as f64 / shares as f64;
        let start = nodes.len() as u32;
        for (i, &t) in target.iter().enumerate() {
            let p = nodes[ring(layers, i) as usize].lerp(box_pts[t], frac);
            nodes.push(p);
        }
        let next: Vec<u32> = (0..n as u32).map(|i| start + i).collect();
        for i in 0..n {
            let j = (i + 1) % n;
            elements.push([row_loop[i], next[i], next[j], row_loop[j]]);
        }
        row_loop = next;
    }
    for &(i, at, with_transition) in &spans {
        let (a, b) = (row_loop[i], row_loop[(i + 1) % n]);
        if !with_transition {
            elements.push([a, boxn(at), boxn(at + 1), b]);
            continue;
        }
        let (c, d, e, f) = (boxn(at), boxn(at + 1), boxn(at + 2), boxn(at + 3));
        let (p, q) = (nodes.len() as u32, nodes.len() as u32 + 1);
        let pos = |k: u32| nodes[k as usize];
        let (pp, pq) = transition_nodes([pos(a), pos(b)], [pos(c), pos(d), pos(e), pos(f)]);
        nodes.push(pp);
        nodes.push(pq);
        elements.extend_from_slice(&[[a, p, q, b], [a, c, d, p], [p, d, e, q], [q, e, f, b]]);
    }

    let quality = measure(&nodes, &elements);
    if quality.min_angle_deg < MIN_ANGLE_DEG
        || quality.max_angle_deg > MAX_ANGLE_DEG
        || quality.min_scaled_jacobian < MIN_SCALED_JACOBIAN
    {
        return Err(bad(format!(
            "for box side {:.4} and hole radius {:.4} its elements would reach angles {:.1}..{:.1} degrees and scaled Jacobian {:.3} (the limits are {MIN_ANGLE_DEG}..{MAX_ANGLE_DEG} and {MIN_SCALED_JACOBIAN}); choose another template or box size",
            box_.side, hole.radius, quality.min_angle_deg, quality.max_angle_deg, quality.min_scaled_jacobian
        )));
    }

    let box_nodes: Vec<u32> = (0..m).map(boxn).collect();
    let element_size = (0..4)
        .map(|s| box_.side / counts[s] as f64)
        .fold(0.0, f64::max);
    let mesh = Mesh {
        name: name.clone(),
        element_size,
        nodes,
        xyz: None,
        elements,
        element_zone: Vec::new(),
        outer_nodes: box_nodes.clone(),
    };
    Ok(TemplateMesh {
        mesh,
        hole_nodes: (0..n).map(|i| ring(0, i)).collect(),
        box_nodes,
        name,
        choice: choice.clone(),
        quality,
    })
}

/// The smallest box side (to a relative 1e-6) for which [`build`] accepts `choice` around a
/// centred hole of `radius` with `washer`: where the box-sizing rule and the template's
/// quality limits both hold. A search over whole builds (steps of 10 %, then bisection: up
/// to about 60 builds), for the Imprinter's box sizing; Err when no box up to 8 times the
/// washer diameter will do.
pub fn smallest_box_side(radius: f64, washer: &WasherSpec, choice: &TemplateChoice) -> Result<f64> {
    let outer = radius + washer.thickness;
    let floor = 2.0 * (outer + washer.thickness / washer.layers.max(1) as f64);
    let hole = HoleSpec {
        center: DVec2::ZERO,
        radius,
    };
    let fits = |side: f64| {
        let b = BoxSpec {
            center: DVec2::ZERO,
            side,
            angle: 0.0,
        };
        build(&b, &hole, washer, choice).map(|_| ())
    };
    let mut last_err = match fits(floor) {
        Ok(()) => return Ok(floor),
        Err(e) => e,
    };
    if !(floor.is_finite() && floor > 0.0) {
        return Err(last_err);
    }
    let (mut lo, mut hi) = (floor, None);
    let mut side = floor;
    while side < 8.0 * 2.0 * outer {
        side *= 1.1;
        match fits(side) {
            Ok(()) => {
                hi = Some(side);
                break;
            }
            Err(e) => {
                lo = side;
                last_err = e;
            }
        }
    }
    let Some(mut hi) = hi else {
        return Err(last_err);
    };
    while hi - lo > 1e-6 * hi {
        let mid = 0.5 * (lo + hi);
        if fits(mid).is_ok() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(hi)
}

/// The inner nodes (p, q) of a 1-to-3 transition from the inner edge (a, b) to the box nodes
/// (c, d, e, f), c across from a and f across from b; its quads are (a, p, q, b),
/// (a, c, d, p), (p, d, e, q), (q, e, f, b). Two placements, each at several depths: on the
/// line between the sector's spokes (right for a symmetric sector), or under the inner box
/// nodes (right for a skewed one); for each the best common depth, then each node's depth
/// alone. The best-shaped candidate wins.
fn transition_nodes([pa, pb]: [DVec2; 2], [pc, pd, pe, pf]: [DVec2; 4]) -> (DVec2, DVec2) {
    let score = |pp: DVec2, pq: DVec2| {
        [
            [pa, pp, pq, pb],
            [pa, pc, pd, pp],
            [pp, pd, pe, pq],
            [pq, pe, pf, pb],
        ]
        .iter()
        .map(min_corner_sine)
        .fold(f64::INFINITY, f64::min)
    };
    let between = |dp: f64, dq: f64| {
        let (ma, mb) = (pa.lerp(pc, dp), pb.lerp(pf, dq));
        (ma.lerp(mb, 1.0 / 3.0), ma.lerp(mb, 2.0 / 3.0))
    };
    let under = |dp: f64, dq: f64| {
        (
            pa.lerp(pb, 1.0 / 3.0).lerp(pd, dp),
            pa.lerp(pb, 2.0 / 3.0).lerp(pe, dq),
        )
    };
    let (p0, q0) = between(0.5, 0.5);
    let mut best = (score(p0, q0), p0, q0);
    let placements: [&dyn Fn(f64, f64) -> (DVec2, DVec2); 2] = [&between, &under];
    for place in placements {
        let mut try_at = |dp: f64, dq: f64| {
            let (pp, pq) = place(dp, dq);
            let sc = score(pp, pq);
            if sc > best.0 {
                best = (sc, pp, pq);
            }
            sc
        };
        let pick = |f: &mut dyn FnMut(f64) -> f64| {
            let mut top = (f64::NEG_INFINITY, TRANSITION_DEPTHS[0]);
            for &d in &TRANSITION_DEPTHS {
                let sc = f(d);
                if sc > top.0 {
                    top = (sc, d);
                }
            }
            top.1
        };
        let common = pick(&mut |d| try_at(d, d));
        let dq = pick(&mut |d| try_at(common, d));
        pick(&mut |d| try_at(d, dq));
    }
    (best.1, best.2)
}

/// The placement objective of a transition's inner nodes: the smallest corner sine of a
/// counter-clockwise quad, negative at a reflex or inverted corner (maximising it maximises
/// min(angle, 180 - angle)). It is the 2D scaled Jacobian, written out because the search
/// scores four quads for each of about 70 candidates per transition, and `element_metrics`,
/// which measures the result, computes every other metric too (30 times slower).
fn min_corner_sine(q: &[DVec2; 4]) -> f64 {
    let mut lo = f64::INFINITY;
    for k in 0..4 {
        let to_next = q[(k + 1) % 4] - q[k];
        let to_prev = q[(k + 3) % 4] - q[k];
        lo = lo.min(to_next.perp_dot(to_prev) / (to_next.length() * to_prev.length()));
    }
    lo
}

/// Which of a side's `edges` ring edges carry a transition: the `count` nearest the middle
/// (the lower one first where two are equally near).
fn transition_edges(edges: u32, count: u32) -> Vec<bool> {
    let mut order: Vec<u32> = (0..edges).collect();
    order.sort_by_key(|&e| ((2 * e as i64 - (edges as i64 - 1)).abs(), e));
    let mut chosen = vec![false; edges as usize];
    for &e in order.iter().take(count as usize) {
        chosen[e as usize] = true;
    }
    chosen
}

fn measure(nodes: &[DVec2], elements: &[Element]) -> TemplateQuality {
    let mut q = TemplateQuality {
        min_angle_deg: f64::INFINITY,
        max_angle_deg: f64::NEG_INFINITY,
        min_scaled_jacobian: f64::INFINITY,
    };
    for e in elements {
        let pts: Vec<glam::DVec3> = corners(e)
            .iter()
            .map(|&i| nodes[i as usize].extend(0.0))
            .collect();
        let m = element_metrics(&pts);
        // NaN (a degenerate element) must not pass for good: min / max skip NaN.
        if m.inverted {
            q.min_scaled_jacobian = f64::NEG_INFINITY;
        }
        q.min_angle_deg = q.min_angle_deg.min(m.min_angle_deg);
        q.max_angle_deg = q.max_angle_deg.max(m.max_angle_deg);
        q.min_scaled_jacobian = q.min_scaled_jacobian.min(m.scaled_jacobian);
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::Face;
    use crate::mesh::check::{check_mesh_with, HoleBoundary};
    use crate::template::HoleOrientation;

    /// The face the Imprinter would hand the template: the box boundary as its outer loop,
    /// the hole as a circle re-discretized with Wec nodes.
    pub(crate) fn check(t: &TemplateMesh, box_: &BoxSpec, hole: &HoleSpec) {
        let mut face = Face::new(t.mesh.element_size);
        face.outer = box_boundary_points(box_, t.choice.side_counts()).unwrap();
        face.holes = vec![t
            .hole_nodes
            .iter()
            .map(|&k| t.mesh.nodes[k as usize])
            .collect()];
        let on_circle = HoleBoundary::OnCircle {
            center: hole.center,
            radius: hole.radius,
            count: t.choice.elements() as usize,
        };
        check_mesh_with(&face, &t.mesh, &[on_circle]).unwrap_or_else(|d| panic!("{}: {d}", t.name));
        check_mesh_with(&face, &t.mesh, &[HoleBoundary::Exact])
            .unwrap_or_else(|d| panic!("{}: {d}", t.name));
    }

    fn specs(n: u32, side: f64) -> (BoxSpec, HoleSpec, WasherSpec) {
        (
            BoxSpec {
                center: DVec2::new(30.0, -12.0),
                side,
                angle: 0.4,
            },
            HoleSpec {
                center: DVec2::new(30.0, -12.0),
                radius: 2.0,
            },
            WasherSpec {
                elements: n,
                layers: 1,
                thickness: 1.0,
            },
        )
    }

    #[test]
    fn plain_template_is_valid_and_counts_match() {
        let (b, h, w) = specs(8, 10.0);
        let c = TemplateChoice::new(8, HoleOrientation::NodeOnAxis).unwrap();
        let t = build(&b, &h, &w, &c).unwrap();
        check(&t, &b, &h);
        assert_eq!(t.name, "TM_8_1_1_1");
        assert_eq!(t.mesh.elements.len(), 16);
        assert_eq!(t.mesh.triangle_count(), 0);
        assert_eq!(t.box_nodes.len(), 8);
        // Hole nodes exactly at the promised angles, on the circle.
        for (k, a) in c.hole_node_angles().iter().enumerate() {
            let p = t.mesh.nodes[t.hole_nodes[k] as usize] - h.center;
            assert!((p.length() - h.radius).abs() < 1e-12);
            let turn = DVec2::from_angle(b.angle + a);
            assert!(p.normalize().perp_dot(turn).abs() < 1e-12);
        }
        // Box nodes are the shared points, bit for bit.
        let pts = box_boundary_points(&b, c.side_counts()).unwrap();
        for (k, p) in pts.iter().enumerate() {
            assert_eq!(t.mesh.nodes[t.box_nodes[k] as usize], *p);
        }
    }

    #[test]
    fn transitions_are_all_quad_and_valid() {
        let (b, h, w) = specs(4, 24.0);
        let c = TemplateChoice::new(4, HoleOrientation::EdgeOnAxis)
            .unwrap()
            .with_transitions([1; 4])
            .unwrap();
        // A box eight times the hole: straight off the ring the transitions flare, ...
        let one_row = build(&b, &h, &w, &c).unwrap();
        check(&one_row, &b, &h);
        assert_eq!(one_row.mesh.elements.len(), 4 + 16);
        // ... a row of their own makes them the flat 1-to-3 pattern again.
        let c = c.with_rows(2).unwrap();
        let t = build(&b, &h, &w, &c).unwrap();
        check(&t, &b, &h);
        assert!(t.quality.min_scaled_jacobian > one_row.quality.min_scaled_jacobian + 0.05);
        assert_eq!(t.mesh.elements.len(), 4 + 4 + 16);
        assert!(t.quality.min_angle_deg >= 30.0, "{:?}", t.quality);
    }

    #[test]
    fn odd_wec_leaves_an_odd_box_count() {
        let (b, h, w) = specs(7, 16.0);
        let c = TemplateChoice::new(7, HoleOrientation::NodeOnAxis).unwrap();
        let t = build(&b, &h, &w, &c).unwrap();
        check(&t, &b, &h);
        assert_eq!(t.box_nodes.len() % 2, 1);
        assert_eq!(t.mesh.triangle_count(), 0);
    }

    #[test]
    fn refusals_name_the_reason() {
        let (b, h, w) = specs(8, 10.0);
        let c = TemplateChoice::new(8, HoleOrientation::NodeOnAxis).unwrap();
        let small = BoxSpec { side: 7.0, ..b };
        let e = build(&small, &h, &w, &c).unwrap_err();
        assert!(e.to_string().contains("one more ring"), "{e}");
        let e = build(&b, &h, &WasherSpec { elements: 12, ..w }, &c).unwrap_err();
        assert!(e.to_string().contains("12 hole elements"), "{e}");
        let e = build(
            &b,
            &HoleSpec {
                radius: f64::NAN,
                ..h
            },
            &w,
            &c,
        )
        .unwrap_err();
        assert!(e.to_string().contains("radius"), "{e}");
        let e = build(&b, &h, &WasherSpec { layers: 0, ..w }, &c).unwrap_err();
        assert!(e.to_string().contains("layers"), "{e}");
        let off = HoleSpec {
            center: h.center + DVec2::new(1.5, 0.0),
            ..h
        };
        assert!(build(&b, &off, &w, &c).is_err());
    }

    #[test]
    fn smallest_box_is_the_edge_of_acceptance() {
        let (b, h, w) = specs(10, 1.0);
        let c = TemplateChoice::new(10, HoleOrientation::NodeOnAxis).unwrap();
        let d = smallest_box_side(h.radius, &w, &c).unwrap();
        assert!(d >= 2.0 * (h.radius + 2.0 * w.thickness));
        build(&BoxSpec { side: d, ..b }, &h, &w, &c).unwrap();
        assert!(build(
            &BoxSpec {
                side: 0.999 * d,
                ..b
            },
            &h,
            &w,
            &c
        )
        .is_err());
    }

    #[test]
    fn placement_objective_is_the_scaled_jacobian() {
        let quads = [
            [(0., 0.), (3., 0.), (2., 1.), (1., 1.)],
            [(0., 0.), (2., 0.), (1., 0.5), (1., 2.)],
            [(0., 0.), (1., 0.), (1.2, 0.9), (-0.3, 1.1)],
        ];
        for q in quads {
            let q = q.map(|(x, y)| DVec2::new(x, y));
            let m = element_metrics(&q.map(|p| p.extend(0.0)));
            assert!(
                (min_corner_sine(&q) - m.scaled_jacobian).abs() < 1e-12,
                "{q:?}"
            );
        }
    }

    #[test]
    fn offset_hole_and_large_wec() {
        let (b, h, w) = specs(8, 14.0);
        let c = TemplateChoice::new(8, HoleOrientation::NodeOnAxis).unwrap();
        let off = HoleSpec {
            center: h.center + DVec2::new(0.8, -0.5),
            ..h
        };
        let t = build(&b, &off, &w, &c).unwrap();
        check(&t, &b, &off);
        // Beyond the paper's 20: every Wec up to 64 builds at 1.3 times its smallest box.
        for n in 21..=64 {
            let w = WasherSpec { elements: n, ..w };
            for o in [HoleOrientation::NodeOnAxis, HoleOrientation::EdgeOnAxis] {
                let c = TemplateChoice::new(n, o).unwrap();
                let d = smallest_box_side(h.radius, &w, &c).unwrap();
                let b = BoxSpec { side: 1.3 * d, ..b };
                let t = build(&b, &h, &w, &c).unwrap();
                check(&t, &b, &h);
            }
        }
    }

    proptest::proptest! {
        /// Any numbers in, a valid mesh or a named refusal out; never a panic.
        #[test]
        fn never_panics(
            n in 0u32..70,
            h in 1u32..4,
            layers in 0u32..4,
            t in -1.0f64..6.0,
            side in -1.0f64..60.0,
            angle in -7.0f64..7.0,
            dx in -3.0f64..3.0,
            extra in proptest::array::uniform4(0u32..4),
            rows in 0u32..5,
        ) {
            let orientation = match h { 1 => HoleOrientation::NodeOnAxis, 2 => HoleOrientation::EdgeOnAxis, _ => HoleOrientation::Other };
            let b = BoxSpec { center: DVec2::new(5.0, 7.0), side, angle };
            let hole = HoleSpec { center: DVec2::new(5.0 + dx, 7.0), radius: 2.0 };
            let w = WasherSpec { elements: n, layers, thickness: t };
            let choice = TemplateChoice::new(n, orientation)
                .and_then(|c| c.with_transitions(extra))
                .and_then(|c| c.with_rows(rows));
            if let Ok(c) = choice {
                if let Ok(tm) = build(&b, &hole, &w, &c) {
                    check(&tm, &b, &hole);
                }
                let _ = TemplateChoice::automatic(&b, &hole, &w, 0.3 * side.abs() + 0.1);
            }
        }
    }

    #[test]
    fn same_input_same_bits() {
        let (b, h, w) = specs(12, 11.0);
        let c = TemplateChoice::new(12, HoleOrientation::EdgeOnAxis)
            .unwrap()
            .with_transitions([1, 1, 1, 1])
            .unwrap();
        let one = build(&b, &h, &w, &c);
        let two = build(&b, &h, &w, &c);
        assert_eq!(one, two);
    }
}
