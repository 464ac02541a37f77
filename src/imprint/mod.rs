//! The Imprinter (paper sections 3 and 6-7): boxes around washer holes, sized, turned and
//! placed without conflicts, holes clocked to their boxes, and the virtual faces that
//! result. Nothing here touches the input geometry: the boxes exist only as virtual
//! topology, and a washer hole's new nodes lie on its fitted circle.
//!
//! For each hole the outcome is one of
//! - `imprinted`: a box with its template (box-with-hole zone);
//! - `ring_only`: no box fits, the washer rings are meshed and the boolean face meets them;
//! - `not_imprinted`: neither fits; the hole stays as the host gave it, with the reason;
//! - `not_washer`: not a circle, or no washer control covers its radius.

pub mod cache;
pub mod obstacles;
pub mod place;
pub mod ring;
pub mod sizing;
pub mod topology;

use crate::error::Result;
use crate::face::{Face, ValidFace};
use crate::field::{BoxTurn, DirectionSource};
use crate::mesh::check::HoleBoundary;
use crate::mesh::Mesh;
use crate::template::{TemplateChoice, TemplateMesh, WasherSpec};
use glam::DVec2;
use place::{place_boxes, PlaceParams, Placement, Request};
use serde::Serialize;
use sizing::plain_choice;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use topology::{EdgeKind, EdgeUse, VertexKind, VirtualFace, VirtualTopology, ZoneKind};

/// Tunables of imprinting.
#[derive(Debug, Clone, PartialEq)]
pub struct ImprintParams {
    /// Smallest gap between a box or ring and anything else, times Eg (the 0.5 Eg).
    pub clearance_factor: f64,
    /// How far a box may turn away from the direction field to fit, degrees.
    pub turn_tolerance_deg: f64,
    /// Step between the turns tried, degrees.
    pub turn_step_deg: f64,
    /// A template the user asked for by name, used for every washer hole it can serve.
    pub forced_template: Option<String>,
}

impl Default for ImprintParams {
    fn default() -> Self {
        ImprintParams {
            clearance_factor: 0.5,
            turn_tolerance_deg: 10.0,
            turn_step_deg: 2.5,
            forced_template: None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum HoleStatus {
    Imprinted,
    RingOnly,
    NotImprinted,
    NotWasher,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoxReport {
    pub center: [f64; 2],
    pub size: f64,
    /// Side 0's angle from the u axis, degrees in [0, 90).
    pub angle_deg: f64,
    /// Counter-clockwise from the box's (-, -) corner.
    pub corners: [[f64; 2]; 4],
    /// Segments on each side, side 0 from corner 0 to corner 1.
    pub segments: [u32; 4],
    /// How far the box was turned away from the direction field to fit, degrees.
    pub turned_deg: f64,
    /// Whether it had to be smaller than its preferred size to fit.
    pub shrunk: bool,
}

/// Where the hole's geometry vertex went (paper section 6): the node that stands in for it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GhostReport {
    /// The input point 0 of the hole (the geometry vertex).
    pub vertex: [f64; 2],
    /// Index, in the new hole loop, of the ghost node associated with it.
    pub node: usize,
    pub at: [f64; 2],
}

/// One entry of the mesh file's `holes`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoleReport {
    pub hole: usize,
    /// Fitted circle (null for a hole with no fit).
    pub center: Option<[f64; 2]>,
    pub radius: Option<f64>,
    pub fit_max_deviation: Option<f64>,
    pub circular: bool,
    /// Index of the washer control that applies.
    pub control: Option<usize>,
    pub status: HoleStatus,
    pub reason: Option<String>,
    pub warnings: Vec<String>,
    #[serde(rename = "box")]
    pub box_: Option<BoxReport>,
    pub direction_source: Option<DirectionSource>,
    /// For a box turned by the cross field: the length of its five-sample average (1 when
    /// all agree).
    pub direction_confidence: Option<f64>,
    pub template: Option<String>,
    /// Eq. 13 corrected: the clocking of the hole's first node from the geometry vertex,
    /// as a fraction of the loop, reduced modulo one node spacing to [-1/2N, 1/2N).
    pub clock_offset: Option<f64>,
    pub ghost: Option<GhostReport>,
    /// Angle of each new hole node from the u axis, radians (the node-to-hole mapping).
    pub hole_node_angles: Option<Vec<f64>>,
}

/// A zone's mesh made by the imprinter (templates and rings); the boolean face is meshed
/// by the residual mesher.
#[derive(Debug, Clone, PartialEq)]
pub struct ZoneMesh {
    pub zone: usize,
    pub hole: usize,
    pub mesh: Mesh,
}

/// Everything imprinting decided.
#[derive(Debug, Clone, PartialEq)]
pub struct Imprint {
    pub holes: Vec<HoleReport>,
    pub topology: VirtualTopology,
    /// Template and ring meshes, one per box-with-hole and washer-ring zone.
    pub zone_meshes: Vec<ZoneMesh>,
    /// Index of the boolean face in `topology.faces`.
    pub boolean_zone: usize,
    /// How each hole's boundary appears in the final mesh, for the invariant checker.
    pub hole_boundaries: Vec<HoleBoundary>,
}

impl Imprint {
    /// The loops of the boolean face: outer loop first (counter-clockwise), then its inner
    /// loops (clockwise).
    pub fn boolean_loops(&self) -> Vec<Vec<DVec2>> {
        (0..self.topology.faces[self.boolean_zone].loops.len())
            .map(|l| self.topology.loop_points(self.boolean_zone, l))
            .collect()
    }
}

fn reduce_quarter(a: f64) -> f64 {
    let r = a.rem_euclid(FRAC_PI_2);
    if r >= FRAC_PI_2 {
        0.0
    } else {
        r
    }
}

fn counter_clockwise(mut pts: Vec<DVec2>) -> Vec<DVec2> {
    if crate::geom::polygon::signed_area(&pts) < 0.0 {
        pts.reverse();
        pts.rotate_right(1);
    }
    pts
}

/// Imprints boxes for every washer hole of a validated face. `turn` gives the direction
/// field's turn for a box centred at a point with a given half side.
pub fn imprint(
    face: &Face,
    valid: &ValidFace,
    turn: &dyn Fn(DVec2, f64) -> BoxTurn,
    params: &ImprintParams,
) -> Result<Imprint> {
    let eg = face.element_size;
    let forced = match &params.forced_template {
        Some(name) => Some(TemplateChoice::from_name(name)?),
        None => None,
    };
    let n = face.holes.len();
    let mut reports: Vec<HoleReport> = Vec::with_capacity(n);
    let mut requests: Vec<Request<(TemplateChoice, Vec<String>)>> = Vec::new();
    let mut turns: Vec<Option<BoxTurn>> = vec![None; n];
    // Why a washer hole gets no box before placement even starts (sizing failed).
    let mut no_template: Vec<Option<String>> = vec![None; n];
    for (i, info) in valid.holes.iter().enumerate() {
        let fit = info.fit;
        reports.push(HoleReport {
            hole: i,
            center: fit.map(|f| [f.center.x, f.center.y]),
            radius: fit.map(|f| f.radius),
            fit_max_deviation: fit.map(|f| f.max_deviation),
            circular: info.circular,
            control: info.control,
            status: HoleStatus::NotWasher,
            reason: None,
            warnings: Vec::new(),
            box_: None,
            direction_source: None,
            direction_confidence: None,
            template: None,
            clock_offset: None,
            ghost: None,
            hole_node_angles: None,
        });
        let (Some(fit), Some(ci)) = (fit, info.control) else {
            continue;
        };
        let c = face.washer_controls[ci];
        let washer = WasherSpec {
            elements: c.elements,
            layers: c.layers,
            thickness: c.thickness,
        };
        let forced_here = forced.as_ref().filter(|f| f.elements() == c.elements);
        // Boxes are sized and templates built for the quantized radius (see `cache`).
        let radius = cache::quantize_radius(fit.radius, eg);
        match cache::sizing(radius, &washer, eg, forced_here) {
            Ok(s) => {
                let t = turn(fit.center, 0.5 * s.candidates[0].side);
                turns[i] = Some(t);
                reports[i].warnings = s.warnings.clone();
                requests.push(Request {
                    hole: i,
                    center: fit.center,
                    radius,
                    ring_radius: radius + c.thickness,
                    angle: reduce_quarter(t.angle_deg.to_radians()),
                    candidates: s
                        .candidates
                        .into_iter()
                        .map(|b| (b.side, (b.choice, s.warnings.clone())))
                        .collect(),
                });
            }
            Err(why) => {
                let t = turn(fit.center, fit.radius + c.thickness);
                turns[i] = Some(t);
                no_template[i] = Some(format!("no template fits this washer control: {why}"));
                requests.push(Request {
                    hole: i,
                    center: fit.center,
                    radius,
                    ring_radius: radius + c.thickness,
                    angle: reduce_quarter(t.angle_deg.to_radians()),
                    candidates: Vec::new(),
                });
            }
        }
    }
    let place_params = PlaceParams {
        clearance: params.clearance_factor * eg,
        turn_tolerance: params.turn_tolerance_deg.to_radians(),
        turn_step: params.turn_step_deg.to_radians(),
    };
    let placements = place_boxes(face, &requests, place_params);

    let mut topo = VirtualTopology::default();
    let vo = topo.add_vertex(VertexKind::OuterStart, face.outer[0]);
    let eo = topo.add_edge(EdgeKind::Outer, vo, vo, face.outer.clone());
    let fwd = |e| EdgeUse {
        edge: e,
        reversed: false,
    };
    let bwd = |e| EdgeUse {
        edge: e,
        reversed: true,
    };
    let mut boolean_loops: Vec<Vec<EdgeUse>> = vec![vec![fwd(eo)]];
    let mut zone_meshes = Vec::new();
    let mut hole_boundaries = vec![HoleBoundary::Exact; n];
    let mut handled = vec![false; n];

    for (req, placement) in requests.iter().zip(placements) {
        let i = req.hole;
        handled[i] = true;
        let c = face.washer_controls[valid.holes[i].control.expect("requests have controls")];
        let washer = WasherSpec {
            elements: c.elements,
            layers: c.layers,
            thickness: c.thickness,
        };
        let t = turns[i].expect("every request has a turn");
        reports[i].direction_source = Some(t.source);
        reports[i].direction_confidence = t.confidence;
        let rep = &mut reports[i];
        match placement {
            Placement::Boxed {
                side,
                angle,
                turned_by,
                shrunk,
                corners,
                choice: (choice, _),
            } => {
                // A template depends on its box only through the box frame: it is built
                // at the origin (once per size and washer, see `cache`) and placed rigidly.
                let mut tm: TemplateMesh =
                    cache::template_at_origin(req.radius, side, &washer, &choice)?;
                let axis = DVec2::from_angle(angle);
                for p in tm.mesh.nodes.iter_mut() {
                    *p = req.center + axis.rotate(*p);
                }
                let hole_pts: Vec<DVec2> = tm
                    .hole_nodes
                    .iter()
                    .map(|&k| tm.mesh.nodes[k as usize])
                    .collect();
                let box_pts: Vec<DVec2> = tm
                    .box_nodes
                    .iter()
                    .map(|&k| tm.mesh.nodes[k as usize])
                    .collect();
                let counts = choice.side_counts();
                // Box sides as virtual edges sharing the template's corner nodes.
                let vc: Vec<usize> = (0..4)
                    .map(|k| {
                        topo.add_vertex(VertexKind::BoxCorner { hole: i, corner: k }, corners[k])
                    })
                    .collect();
                let mut sides = Vec::with_capacity(4);
                let mut at = 0usize;
                for s in 0..4 {
                    let m = counts[s] as usize;
                    let mut pts: Vec<DVec2> =
                        (0..=m).map(|j| box_pts[(at + j) % box_pts.len()]).collect();
                    // Corners come from the template: the vertex holds the same point.
                    pts[0] = box_pts[at];
                    topo.vertices[vc[s]].at = pts[0];
                    sides.push(topo.add_edge(
                        EdgeKind::BoxSide { hole: i, side: s },
                        vc[s],
                        vc[(s + 1) % 4],
                        pts,
                    ));
                    at += m;
                }
                let node_angles: Vec<f64> = choice
                    .hole_node_angles()
                    .iter()
                    .map(|a| angle + a)
                    .collect();
                let eh = washer_hole(&mut topo, face, req, &node_angles, &hole_pts, rep);
                hole_boundaries[i] = req.hole_boundary(hole_pts.len());
                topo.faces.push(VirtualFace {
                    kind: ZoneKind::BoxWithHole,
                    hole: Some(i),
                    loops: vec![sides.iter().map(|&e| fwd(e)).collect(), vec![bwd(eh)]],
                });
                boolean_loops.push(sides.iter().rev().map(|&e| bwd(e)).collect());
                zone_meshes.push(ZoneMesh {
                    zone: topo.faces.len() - 1,
                    hole: i,
                    mesh: tm.mesh.clone(),
                });
                rep.status = HoleStatus::Imprinted;
                rep.template = Some(tm.name.clone());
                rep.box_ = Some(BoxReport {
                    center: [req.center.x, req.center.y],
                    size: side,
                    angle_deg: reduce_quarter(angle).to_degrees(),
                    corners: corners.map(|p| [p.x, p.y]),
                    segments: counts,
                    turned_deg: turned_by.to_degrees(),
                    shrunk,
                });
            }
            Placement::RingOnly { reason } => {
                let plain = plain_choice(c.elements).ok();
                let node_angles: Vec<f64> = match &plain {
                    Some(p) => p.hole_node_angles().iter().map(|a| req.angle + a).collect(),
                    None => (0..c.elements)
                        .map(|k| req.angle + k as f64 * TAU / c.elements as f64)
                        .collect(),
                };
                let (mesh, hole_pts, ring_pts) =
                    ring::ring_mesh(req.center, req.radius, c.thickness, c.layers, &node_angles);
                let vr = topo.add_vertex(VertexKind::RingStart { hole: i }, ring_pts[0]);
                let er = topo.add_edge(EdgeKind::RingOuter { hole: i }, vr, vr, ring_pts);
                let eh = washer_hole(&mut topo, face, req, &node_angles, &hole_pts, rep);
                hole_boundaries[i] = req.hole_boundary(hole_pts.len());
                topo.faces.push(VirtualFace {
                    kind: ZoneKind::WasherRing,
                    hole: Some(i),
                    loops: vec![vec![fwd(er)], vec![bwd(eh)]],
                });
                boolean_loops.push(vec![bwd(er)]);
                zone_meshes.push(ZoneMesh {
                    zone: topo.faces.len() - 1,
                    hole: i,
                    mesh,
                });
                rep.status = HoleStatus::RingOnly;
                rep.reason = Some(no_template[i].clone().unwrap_or(reason));
            }
            Placement::NotImprinted { reason } => {
                rep.status = HoleStatus::NotImprinted;
                rep.reason = Some(no_template[i].clone().unwrap_or(reason));
                handled[i] = false;
            }
        }
    }
    // Holes kept as given: one closed edge each, clockwise in the boolean face.
    for i in 0..n {
        if handled[i] {
            continue;
        }
        let pts = counter_clockwise(face.holes[i].clone());
        let v = topo.add_vertex(VertexKind::HoleStart { hole: i }, pts[0]);
        let e = topo.add_edge(EdgeKind::Hole { hole: i }, v, v, pts);
        boolean_loops.push(vec![bwd(e)]);
    }
    topo.faces.push(VirtualFace {
        kind: ZoneKind::Boolean,
        hole: None,
        loops: boolean_loops,
    });
    let boolean_zone = topo.faces.len() - 1;
    topo.euler_check(n).map_err(|e| {
        crate::Error::Internal(format!("imprinting produced a broken topology: {e}"))
    })?;
    Ok(Imprint {
        holes: reports,
        topology: topo,
        zone_meshes,
        boolean_zone,
        hole_boundaries,
    })
}

/// The clocked hole of a washer: its ghost vertex and closed edge in the topology, and the
/// clocking in the report. Returns the edge.
fn washer_hole<C>(
    topo: &mut VirtualTopology,
    face: &Face,
    req: &Request<C>,
    node_angles: &[f64],
    hole_pts: &[DVec2],
    rep: &mut HoleReport,
) -> usize {
    let i = req.hole;
    let vh = topo.add_vertex(VertexKind::HoleGhost { hole: i }, hole_pts[0]);
    let eh = topo.add_edge(EdgeKind::Hole { hole: i }, vh, vh, hole_pts.to_vec());
    clock(face, i, req.center, node_angles, hole_pts, rep);
    eh
}

/// Eq. 12-13 corrected (paper-notes item 9): the new hole nodes sit at the angles the
/// template needs; the report keeps where the geometry vertex went.
fn clock(
    face: &Face,
    hole: usize,
    center: DVec2,
    node_angles: &[f64],
    hole_pts: &[DVec2],
    rep: &mut HoleReport,
) {
    let p = face.holes[hole][0];
    let theta_p = (p - center).to_angle();
    let n = node_angles.len() as f64;
    let spacing = TAU / n;
    // The new node nearest the geometry vertex in angle stands in for it.
    let (node, delta) = node_angles
        .iter()
        .enumerate()
        .map(|(k, a)| (k, (a - theta_p + PI).rem_euclid(TAU) - PI))
        .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()).then(a.0.cmp(&b.0)))
        .expect("a washer hole has nodes");
    let reduced = (delta + 0.5 * spacing).rem_euclid(spacing) - 0.5 * spacing;
    rep.clock_offset = Some(reduced / TAU);
    rep.ghost = Some(GhostReport {
        vertex: [p.x, p.y],
        node,
        at: [hole_pts[node].x, hole_pts[node].y],
    });
    rep.hole_node_angles = Some(node_angles.to_vec());
}
