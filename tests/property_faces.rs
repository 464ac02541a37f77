//! Property test of the whole pipeline (issue 8): random valid faces, star-shaped or concave
//! (some radii pulled in deep), with random holes (circles and ellipses, so some are washer
//! holes and some are not) and random washer controls, meshed with a random crash
//! direction or none. Each must give a mesh that passes the invariant checker with the host
//! outer nodes bit for bit, or a documented meshing outcome (`MeshingFailed`, naming why).
//! Anything else, a panic included, is a failure proptest shrinks to a small face.

use boximprint::mesh::check::check_mesh_with;
use boximprint::{mesh_face, Error, Face, Options, WasherControl};
use glam::DVec2;
use proptest::prelude::*;
use std::f64::consts::TAU;

#[derive(Debug, Clone)]
struct HoleSpec {
    radius: f64,
    /// 1 is a circle; below it an ellipse, not a washer hole.
    aspect: f64,
    points: usize,
    turn: f64,
}

#[derive(Debug, Clone)]
struct ControlSpec {
    radius_min: f64,
    span: f64,
    elements: u32,
    layers: u32,
    thickness: f64,
}

#[derive(Debug, Clone)]
struct FaceSpec {
    eg: f64,
    /// Relative radius per outer point, and its angular jitter; 0.5 <= r <= 1.
    outer: Vec<(f64, f64)>,
    holes: Vec<HoleSpec>,
    controls: Vec<ControlSpec>,
    direction: Option<f64>,
}

const R: f64 = 50.0;

fn hole_spec() -> impl Strategy<Value = HoleSpec> {
    (
        1.0..4.0f64,
        prop_oneof![3 => Just(1.0), 1 => 0.5..1.0f64],
        6..20usize,
        0.0..TAU,
    )
        .prop_map(|(radius, aspect, points, turn)| HoleSpec {
            radius,
            aspect,
            points,
            turn,
        })
}

fn control_spec() -> impl Strategy<Value = ControlSpec> {
    (0.0..3.0f64, 0.5..3.0f64, 3..17u32, 1..3u32, 0.5..4.0f64).prop_map(
        |(radius_min, span, elements, layers, thickness)| ControlSpec {
            radius_min,
            span,
            elements,
            layers,
            thickness,
        },
    )
}

fn face_spec() -> impl Strategy<Value = FaceSpec> {
    (
        2.5..8.0f64,
        prop::collection::vec(
            (
                prop_oneof![3 => 0.85..1.0f64, 1 => 0.5..0.85f64],
                0.0..0.4f64,
            ),
            8..48,
        ),
        prop::collection::vec(hole_spec(), 0..4),
        prop::collection::vec(control_spec(), 0..3),
        prop::option::of(0.0..TAU),
    )
        .prop_map(|(eg, outer, holes, controls, direction)| FaceSpec {
            eg,
            outer,
            holes,
            controls,
            direction,
        })
}

/// A valid face by construction: the outer loop is star-shaped about the origin with
/// radii >= 0.5 R and angular gaps below 2 pi / 8 * 1.4, so it holds the disk of radius
/// 0.5 R cos(0.55) > 0.42 R; holes of radius < 4 sit on a circle of 0.2 R = 10 at least
/// 120 degrees apart (centres 17 apart), so they are disjoint and inside it.
fn build(spec: &FaceSpec) -> Face {
    let n = spec.outer.len();
    let mut face = Face::new(spec.eg);
    face.name = "property".into();
    face.outer = spec
        .outer
        .iter()
        .enumerate()
        .map(|(i, &(r, jitter))| {
            let a = TAU * (i as f64 + jitter) / n as f64;
            R * r * DVec2::new(a.cos(), a.sin())
        })
        .collect();
    face.holes = spec
        .holes
        .iter()
        .take(3)
        .enumerate()
        .map(|(k, h)| {
            let a = TAU * k as f64 / 3.0;
            let c = 0.2 * R * DVec2::new(a.cos(), a.sin());
            (0..h.points)
                .map(|i| {
                    let t = TAU * i as f64 / h.points as f64;
                    let p = h.radius * DVec2::new(t.cos(), h.aspect * t.sin());
                    c + DVec2::from_angle(h.turn).rotate(p)
                })
                .collect()
        })
        .collect();
    face.washer_controls = spec
        .controls
        .iter()
        .map(|c| WasherControl {
            radius_min: c.radius_min,
            radius_max: c.radius_min + c.span,
            elements: c.elements,
            layers: c.layers,
            thickness: c.thickness,
        })
        .collect();
    face.crash_direction = spec.direction.map(DVec2::from_angle);
    face
}

fn bits(p: DVec2) -> [u64; 2] {
    [p.x.to_bits(), p.y.to_bits()]
}

proptest! {
    // Debug builds mesh a face in tens of milliseconds: 48 cases keep this to seconds;
    // BXI_PROPTEST_CASES=N runs more (see docs/limits.md for the figures).
    #![proptest_config(ProptestConfig {
        cases: std::env::var("BXI_PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(48),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_valid_faces_mesh_validly_or_fail_as_documented(spec in face_spec()) {
        let face = build(&spec);
        let options = Options::default();
        prop_assert!(face.validate(options.circle_tolerance).is_ok(), "generator made an invalid face: {:?}", face.validate(options.circle_tolerance));
        match mesh_face(&face, &options) {
            Ok(fm) => {
                if let Err(d) = check_mesh_with(&face, &fm.mesh, &fm.imprint.hole_boundaries) {
                    prop_assert!(false, "mesh fails the invariant checker: {}", d);
                }
                prop_assert_eq!(fm.mesh.outer_nodes.len(), face.outer.len());
                for (i, (&k, p)) in fm.mesh.outer_nodes.iter().zip(&face.outer).enumerate() {
                    prop_assert_eq!(bits(fm.mesh.nodes[k as usize]), bits(*p), "outer node {} moved", i);
                }
                prop_assert_eq!(fm.holes.len(), face.holes.len());
            }
            Err(Error::MeshingFailed(why)) => prop_assert!(!why.is_empty()),
            Err(e) => prop_assert!(false, "undocumented outcome for a valid face: {}", e),
        }
    }
}
