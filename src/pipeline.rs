//! Which mesher for which face (paper Figure 21), and the assembly of the zones into one
//! mesh: validate, choose the mesh-flow direction, imprint the boxes, mesh every
//! box-with-hole face by its template and every washer ring directly, mesh the boolean face
//! quad-dominant around them, stitch the zones through their shared nodes, check the result
//! with the shared invariant checker, and report.
//!
//! A map-meshable face (four logical sides, equal opposite counts, no holes) is meshed by
//! the transfinite mesher inside `mesh_domain`; every other boolean face quad-dominant.

use crate::error::{Error, Result};
use crate::face::{Face, ValidFace};
use crate::field::frame::angle_of_cross;
use crate::field::{face_direction_of_valid, DirectionReport};
use crate::frame::Frame;
use crate::imprint::{imprint, HoleReport, Imprint, ImprintParams};
use crate::mesh::check::check_mesh_with;
use crate::mesh::{corners, mesh_domain, Direction, Domain, Mesh, MeshParams, MeshStats, NO_NODE};
use crate::metric::MetricReport;
use crate::options::Options;
use crate::quality::{evaluate, QualityReport};
use crate::surface::{map_nodes, SurfaceEval, TriangulatedSurface};
use glam::{DMat2, DVec2};
use serde::Serialize;
use std::collections::BTreeMap;
use std::time::Instant;

/// One entry of the mesh file's `zones`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ZoneReport {
    pub kind: &'static str,
    pub hole: Option<usize>,
    /// Outer loop first (counter-clockwise), then inner loops (clockwise), as (u, v).
    pub loops: Vec<Vec<[f64; 2]>>,
    pub elements: usize,
}

/// Seconds per phase (the mesh file's `timing`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Timing {
    pub total_s: f64,
    pub validate_s: f64,
    pub direction_s: f64,
    pub imprint_s: f64,
    pub mesh_s: f64,
    pub assemble_s: f64,
    pub check_s: f64,
    pub quality_s: f64,
}

/// A meshed face: the mesh and everything the mesh file reports about it.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceMesh {
    pub mesh: Mesh,
    pub zones: Vec<ZoneReport>,
    pub holes: Vec<HoleReport>,
    pub direction: DirectionReport,
    pub quality: QualityReport,
    pub timing: Timing,
    /// What the residual mesher did (points placed, recombination, smoothing).
    pub boolean_stats: MeshStats,
    /// The imprint decisions, for pictures and the C API's per-zone queries.
    pub imprint: Imprint,
    /// For a face with a surface map: its metric, the correction the face was meshed in,
    /// and a warning where the stretch varies.
    pub surface_metric: Option<MetricReport>,
}

impl FaceMesh {
    /// The report fields of the mesh file, beside nodes and elements.
    pub fn report_fields(&self) -> serde_json::Map<String, serde_json::Value> {
        let mut m = serde_json::Map::new();
        let mut put = |k: &str, v: serde_json::Result<serde_json::Value>| {
            if let Ok(v) = v {
                m.insert(k.to_string(), v);
            }
        };
        put("zones", serde_json::to_value(&self.zones));
        put("holes", serde_json::to_value(&self.holes));
        put("direction", serde_json::to_value(&self.direction));
        put("quality", serde_json::to_value(&self.quality));
        put("timing", serde_json::to_value(self.timing));
        if let Some(r) = &self.surface_metric {
            put("surface_metric", serde_json::to_value(r));
        }
        m
    }
}

/// Meshes one face. Every mesh returned has passed the shared invariant checker; a face
/// the library cannot mesh validly is an error, never a silently wrong mesh. A face with a
/// surface map gets 3D nodes and 3D quality.
pub fn mesh_face(face: &Face, options: &Options) -> Result<FaceMesh> {
    match &face.surface {
        // The point location indexes the map's triangles: a map that refers to points it
        // does not have must be refused before it is built, not panic inside it.
        Some(map) => {
            crate::face::validate_surface(map)?;
            mesh_face_on(face, options, Some(&TriangulatedSurface::new(map)))
        }
        None => mesh_face_on(face, options, None),
    }
}

/// [`mesh_face`] with the surface map given apart from the face (a host's callback), which
/// takes the place of the face's own. A face far from the origin is meshed relative to a
/// local origin ([`crate::local_origin`]), and where the map stretches, in the corrected
/// frame of [`crate::metric`] so that Eg is Eg in 3D: both by one [`Frame`].
pub fn mesh_face_on(
    face: &Face,
    options: &Options,
    surface: Option<&dyn SurfaceEval>,
) -> Result<FaceMesh> {
    let t = Instant::now();
    // Errors in the host's terms first, and loops sound enough to sample the map inside.
    let valid = face.validate(options.circle_tolerance)?;
    let origin = crate::local_origin::local_origin(face);
    let shift = match origin {
        Some(o) => Some(Frame::new(DMat2::IDENTITY, o, face)?),
        None => None,
    };
    // The metric is surveyed near the origin too, where the map's differences resolve.
    let report = match (surface, &shift) {
        (None, _) => None,
        (Some(map), None) => Some(crate::metric::survey(face, map)?),
        (Some(map), Some(f)) => Some(crate::metric::survey(&f.face(face), &f.surface(map))?),
    };
    let validate_s = t.elapsed().as_secs_f64();
    let matrix = report.as_ref().and_then(|r| r.correction_matrix());
    let mut fm = match (origin, matrix) {
        (None, None) => mesh_face_in(face, valid, validate_s, options, surface)?,
        _ => {
            let frame = Frame::new(
                matrix.unwrap_or(DMat2::IDENTITY),
                origin.unwrap_or(DVec2::ZERO),
                face,
            )?;
            let local = frame.face(face);
            let t = Instant::now();
            let local_valid = local.validate(options.circle_tolerance)?;
            let validate_s = validate_s + t.elapsed().as_secs_f64();
            let framed = surface.map(|m| frame.surface(m));
            let framed = framed.as_ref().map(|s| s as &dyn SurfaceEval);
            let fm = mesh_face_in(&local, local_valid, validate_s, options, framed)?;
            let t = Instant::now();
            let made_in = match (origin, matrix) {
                (Some(o), None) => format!("coordinates relative to ({}, {})", o.x, o.y),
                _ => "the surface metric's corrected frame".to_string(),
            };
            let mut fm = frame.restore(fm, face, &made_in)?;
            let s = t.elapsed().as_secs_f64();
            fm.timing.check_s += s;
            fm.timing.total_s += s;
            fm
        }
    };
    fm.surface_metric = report;
    Ok(fm)
}

/// The pipeline on a face that `valid` validated (in `validate_s` seconds), in the face's
/// own coordinates.
fn mesh_face_in(
    face: &Face,
    valid: ValidFace,
    validate_s: f64,
    options: &Options,
    surface: Option<&dyn SurfaceEval>,
) -> Result<FaceMesh> {
    let t_all = Instant::now();
    let mut timing = Timing::default();
    let eg = face.element_size;

    let t = Instant::now();
    crate::mesh::check_mesh_size(valid.area, eg)?;
    timing.validate_s = validate_s + t.elapsed().as_secs_f64();

    let t = Instant::now();
    let flow = face_direction_of_valid(face, &valid, options)?;
    timing.direction_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let turn = |c: DVec2, half: f64| flow.box_angle(c, half);
    let imprint_params = ImprintParams {
        forced_template: options.washer_template.clone(),
        ..ImprintParams::default()
    };
    let imp = imprint(face, &valid, &turn, &imprint_params)?;
    timing.imprint_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let loops = imp.boolean_loops();
    let domain = Domain {
        name: face.name.clone(),
        outer: loops[0].clone(),
        inner: loops[1..].to_vec(),
    };
    let mut params = MeshParams::new(eg);
    // The row-depth variant re-meshes small faces above 5 % triangles; on the boolean
    // faces the boxes leave it won on none of the example faces (the 1.5-million-element
    // batch spent about 5 % of its time in it), so the pipeline does without.
    params.row_variants = false;
    // The residual mesher follows the same flow as the boxes: the face axis, or the cross
    // field sampled where the mesher asks (the axes where the field has no sample).
    let field_angle = |p: DVec2| {
        flow.field()
            .and_then(|f| f.sample(p))
            .filter(|c| c.length_squared() > 0.0)
            .map_or(0.0, angle_of_cross)
    };
    params.direction = match flow.field() {
        Some(_) => Direction::Field(&field_angle),
        None => Direction::Axis(flow.report.angle_deg.unwrap_or(0.0).to_radians()),
    };
    let outcome = mesh_domain(&domain, &params)?;
    timing.mesh_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let mut mesh = assemble(face, &imp, outcome.mesh)?;
    crate::zone_smooth::smooth_zone_borders(face, &imp, &mut mesh, &options.thresholds);
    if let Some(map) = surface {
        mesh.xyz = Some(map_nodes(&mesh.nodes, map)?);
    }
    timing.assemble_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    check_mesh_with(face, &mesh, &imp.hole_boundaries).map_err(|d| {
        Error::MeshingFailed(format!("the assembled mesh is not valid, refusing it: {d}"))
    })?;
    timing.check_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let quality = evaluate(&mesh, &options.thresholds);
    timing.quality_s = t.elapsed().as_secs_f64();

    let mut per_zone = vec![0usize; imp.topology.faces.len()];
    for &z in &mesh.element_zone {
        per_zone[z as usize] += 1;
    }
    let zones = imp
        .topology
        .faces
        .iter()
        .enumerate()
        .map(|(z, f)| ZoneReport {
            kind: f.kind.name(),
            hole: f.hole,
            loops: (0..f.loops.len())
                .map(|l| {
                    imp.topology
                        .loop_points(z, l)
                        .iter()
                        .map(|p| [p.x, p.y])
                        .collect()
                })
                .collect(),
            elements: per_zone[z],
        })
        .collect();
    timing.total_s = validate_s + t_all.elapsed().as_secs_f64();
    Ok(FaceMesh {
        mesh,
        zones,
        holes: imp.holes.clone(),
        direction: flow.report.clone(),
        quality,
        timing,
        boolean_stats: outcome.stats,
        imprint: imp,
        surface_metric: None,
    })
}

/// Stitches the boolean-face mesh and the zone meshes into one: nodes the zones share (the
/// box and ring loops) are the same points bit for bit by construction, and are merged by
/// their exact coordinates.
fn assemble(face: &Face, imp: &Imprint, boolean: Mesh) -> Result<Mesh> {
    let key = |p: DVec2| (p.x.to_bits(), p.y.to_bits());
    let mut nodes = boolean.nodes;
    let mut index: BTreeMap<(u64, u64), u32> = BTreeMap::new();
    for (i, p) in nodes.iter().enumerate() {
        index.insert(key(*p), i as u32);
    }
    let mut elements = boolean.elements;
    let mut element_zone = vec![imp.boolean_zone as u32; elements.len()];
    for zm in &imp.zone_meshes {
        let map: Vec<u32> = zm
            .mesh
            .nodes
            .iter()
            .map(|p| {
                *index.entry(key(*p)).or_insert_with(|| {
                    nodes.push(*p);
                    (nodes.len() - 1) as u32
                })
            })
            .collect();
        for e in &zm.mesh.elements {
            let mut out = [NO_NODE; 4];
            for (k, &c) in corners(e).iter().enumerate() {
                out[k] = map[c as usize];
            }
            elements.push(out);
            element_zone.push(zm.zone as u32);
        }
    }
    if nodes.len() >= NO_NODE as usize {
        return Err(Error::MeshingFailed(format!(
            "{} nodes do not fit 32-bit node indices",
            nodes.len()
        )));
    }
    let outer_nodes = face
        .outer
        .iter()
        .map(|p| index.get(&key(*p)).copied())
        .collect::<Option<Vec<u32>>>()
        .ok_or_else(|| {
            Error::Internal("an outer loop point is missing from the mesh".to_string())
        })?;
    Ok(Mesh {
        name: face.name.clone(),
        element_size: face.element_size,
        nodes,
        xyz: None,
        elements,
        element_zone,
        outer_nodes,
    })
}
