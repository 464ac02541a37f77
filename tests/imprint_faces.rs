//! Imprinting on every example face: boxes never overlap, never cross a loop, keep their
//! clearance; every zone's topology passes the Euler check; every template mesh is valid;
//! the clocked hole nodes sit at the template's angles.

use boximprint::face::Face;
use boximprint::field::{BoxTurn, DirectionSource};
use boximprint::geom::distance::segment_segment;
use boximprint::geom::polygon::{contains, Containment};
use boximprint::imprint::{imprint, HoleStatus, ImprintParams};
use boximprint::io::face_json::{face_files, read_face};
use boximprint::mesh::check::{check_mesh_with, HoleBoundary};
use glam::DVec2;
use std::path::PathBuf;

fn faces() -> Vec<(PathBuf, Face)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/faces");
    face_files(&[dir.join("synthetic"), dir.join("cad")])
        .unwrap()
        .into_iter()
        .map(|p| {
            let f = read_face(&p).unwrap();
            (p, f)
        })
        .collect()
}

fn loop_segments(pts: &[DVec2]) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
    (0..pts.len()).map(move |i| (pts[i], pts[(i + 1) % pts.len()]))
}

fn min_distance(a: &[DVec2], b: &[DVec2]) -> f64 {
    let mut d = f64::INFINITY;
    for (p, q) in loop_segments(a) {
        for (r, s) in loop_segments(b) {
            d = d.min(segment_segment(p, q, r, s).0);
        }
    }
    d
}

#[test]
fn boxes_are_valid_on_every_example_face() {
    let uv = |_: DVec2, _: f64| BoxTurn {
        angle_deg: 0.0,
        source: DirectionSource::Uv,
        confidence: None,
    };
    let params = ImprintParams::default();
    let mut imprinted = 0;
    let mut statuses = std::collections::BTreeMap::new();
    for (path, face) in faces() {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let valid = face.validate(0.02).unwrap();
        let imp = imprint(&face, &valid, &uv, &params).unwrap_or_else(|e| panic!("{name}: {e}"));
        let clearance = params.clearance_factor * face.element_size;
        let boxes: Vec<(usize, Vec<DVec2>)> = imp
            .holes
            .iter()
            .filter_map(|h| {
                h.box_.as_ref().map(|b| {
                    (
                        h.hole,
                        b.corners.iter().map(|c| DVec2::new(c[0], c[1])).collect(),
                    )
                })
            })
            .collect();
        for h in &imp.holes {
            *statuses.entry(format!("{:?}", h.status)).or_insert(0) += 1;
            if h.status != HoleStatus::Imprinted && h.status != HoleStatus::NotWasher {
                assert!(
                    h.reason.as_ref().is_some_and(|r| !r.is_empty()),
                    "{name}: {h:?}"
                );
            }
        }
        for (i, corners) in &boxes {
            imprinted += 1;
            // Inside the outer loop, clear of it.
            for c in corners {
                assert_eq!(
                    contains(&face.outer, *c),
                    Containment::Inside,
                    "{name} box {i}"
                );
            }
            let d = min_distance(corners, &face.outer);
            assert!(
                d >= clearance - 1e-9,
                "{name} box {i}: {d} from the outer loop"
            );
            // Clear of every other hole, and holding none of them.
            for (j, hole) in face.holes.iter().enumerate() {
                if j == *i {
                    continue;
                }
                let d = min_distance(corners, hole);
                assert!(d >= clearance - 1e-9, "{name} box {i}: {d} from hole {j}");
                assert_eq!(
                    contains(corners, hole[0]),
                    Containment::Outside,
                    "{name} box {i} holds hole {j}"
                );
            }
            // Clear of every other box.
            for (j, other) in &boxes {
                if j > i {
                    let d = min_distance(corners, other);
                    assert!(d >= clearance - 1e-9, "{name} boxes {i} and {j}: {d}");
                }
            }
        }
        // Every template and ring mesh is a valid mesh of its zone.
        for zm in &imp.zone_meshes {
            let mut zface = Face::new(face.element_size);
            zface.outer = imp.topology.loop_points(zm.zone, 0);
            let mut hole = imp.topology.loop_points(zm.zone, 1);
            hole.reverse();
            zface.holes = vec![hole];
            let mut mesh = zm.mesh.clone();
            mesh.outer_nodes.clear();
            check_mesh_with(&zface, &mesh, &[HoleBoundary::Exact])
                .unwrap_or_else(|e| panic!("{name} zone {}: {e}", zm.zone));
        }
        // Clocking: each new hole node at its reported angle on the fitted circle, to 1e-9.
        for h in &imp.holes {
            let (Some(angles), Some(c), Some(r)) = (&h.hole_node_angles, h.center, h.radius) else {
                continue;
            };
            let zm = imp.zone_meshes.iter().find(|z| z.hole == h.hole).unwrap();
            let mut hole_pts = imp.topology.loop_points(zm.zone, 1);
            hole_pts.reverse();
            hole_pts.rotate_right(1);
            let c = DVec2::new(c[0], c[1]);
            for (k, a) in angles.iter().enumerate() {
                let expect = c + r * DVec2::from_angle(*a);
                assert!(
                    hole_pts[k].distance(expect) < 1e-9 * r.max(1.0),
                    "{name} hole {} node {k}",
                    h.hole
                );
            }
            let off = h.clock_offset.unwrap();
            assert!(off.abs() <= 0.5 / angles.len() as f64 + 1e-12);
        }
    }
    eprintln!("statuses over all faces: {statuses:?}");
    assert!(
        imprinted > 20,
        "only {imprinted} boxes imprinted: {statuses:?}"
    );
}

#[test]
fn pictures_of_the_zones() {
    let uv = |_: DVec2, _: f64| BoxTurn {
        angle_deg: 0.0,
        source: DirectionSource::Uv,
        confidence: None,
    };
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("imprint");
    std::fs::create_dir_all(&out).unwrap();
    for (path, face) in faces() {
        let valid = face.validate(0.02).unwrap();
        let imp = imprint(&face, &valid, &uv, &ImprintParams::default()).unwrap();
        let layers = boximprint::io::picture::Layers {
            imprint: Some(&imp),
            title: Some(&face.name),
            ..Default::default()
        };
        let svg = boximprint::io::picture::face_picture(&face, &layers, 1000.0);
        assert!(svg.contains("<polygon"));
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        std::fs::write(out.join(format!("{name}.svg")), svg).unwrap();
    }
}

#[test]
fn a_washer_control_no_template_serves_gets_rings_and_says_why() {
    // Wec = 5 has no template within the quality limits (docs/templates.md).
    let mut face = Face::new(5.0);
    face.outer = vec![
        DVec2::new(0., 0.),
        DVec2::new(80., 0.),
        DVec2::new(80., 60.),
        DVec2::new(0., 60.),
    ];
    face.holes = vec![(0..10)
        .map(|i| {
            DVec2::new(40.0, 30.0)
                + 3.0 * DVec2::from_angle(i as f64 * std::f64::consts::TAU / 10.0)
        })
        .collect()];
    face.washer_controls = vec![boximprint::WasherControl {
        radius_min: 1.0,
        radius_max: 5.0,
        elements: 5,
        layers: 1,
        thickness: 2.0,
    }];
    let valid = face.validate(0.02).unwrap();
    let uv = |_: DVec2, _: f64| BoxTurn {
        angle_deg: 0.0,
        source: DirectionSource::Uv,
        confidence: None,
    };
    let imp = imprint(&face, &valid, &uv, &ImprintParams::default()).unwrap();
    let h = &imp.holes[0];
    assert_eq!(h.status, HoleStatus::RingOnly, "{h:?}");
    assert!(h.reason.as_ref().unwrap().contains("no template"), "{h:?}");
    let fm = boximprint::mesh_face(&face, &boximprint::Options::default()).unwrap();
    check_mesh_with(&face, &fm.mesh, &fm.imprint.hole_boundaries).unwrap();
}
