//! Element sizes measured in 3D on stretched surface maps (issue 7): a plane with u scaled
//! by 2.5, a cylinder of radius 40 parametrised by (angle, height), both given as the
//! format's triangulation and as a callback, with and without a washer hole; and a cone,
//! whose stretch varies over the face and is reported rather than hidden. Every mesh passes
//! the shared checker in the caller's (u, v).

use boximprint::face::{Face, SurfaceMap, WasherControl};
use boximprint::imprint::HoleStatus;
use boximprint::io::mesh_json::{mesh_to_json, parse_mesh};
use boximprint::mesh::check::check_mesh_with;
use boximprint::mesh::corners;
use boximprint::pipeline::{mesh_face_on, FaceMesh};
use boximprint::quality::evaluate;
use boximprint::surface::{map_nodes, SurfaceEval};
use boximprint::{mesh_face, Options};
use glam::{DVec2, DVec3};
use std::f64::consts::TAU;

const EG: f64 = 5.0;

/// A map given by a formula, as a host callback would give it.
struct Formula(fn(DVec2) -> DVec3);

impl SurfaceEval for Formula {
    fn eval(&self, uv: DVec2) -> Option<DVec3> {
        Some((self.0)(uv))
    }
}

fn plane(p: DVec2) -> DVec3 {
    DVec3::new(2.5 * p.x, p.y, 0.0)
}

fn cylinder(p: DVec2) -> DVec3 {
    DVec3::new(40.0 * p.x.cos(), 40.0 * p.x.sin(), p.y)
}

/// Radius 30 at v = 0 growing to 45 at v = 60: the u stretch varies by half over the face.
fn cone(p: DVec2) -> DVec3 {
    let r = 30.0 + 0.25 * p.y;
    DVec3::new(r * p.x.cos(), r * p.x.sin(), p.y)
}

/// The rectangle [0, w] x [0, h] in (u, v) with nu segments at the bottom, nt at the top
/// and nv on each side: unequal counts make it no map-meshable face, so its interior is
/// sized by the mesher, not by the loop.
fn rectangle(w: f64, h: f64, nu: usize, nt: usize, nv: usize) -> Vec<DVec2> {
    let mut pts = Vec::new();
    for i in 0..nu {
        pts.push(DVec2::new(w * i as f64 / nu as f64, 0.0));
    }
    for j in 0..nv {
        pts.push(DVec2::new(w, h * j as f64 / nv as f64));
    }
    for i in 0..nt {
        pts.push(DVec2::new(w - w * i as f64 / nt as f64, h));
    }
    for j in 0..nv {
        pts.push(DVec2::new(0.0, h - h * j as f64 / nv as f64));
    }
    pts
}

/// A 3D circle of radius r about (u, v) = c on a map stretching u by `su` there: an ellipse
/// in (u, v).
fn hole(c: DVec2, r: f64, su: f64) -> Vec<DVec2> {
    (0..16)
        .map(|k| {
            let t = TAU * k as f64 / 16.0;
            c + DVec2::new(r * t.cos() / su, r * t.sin())
        })
        .collect()
}

/// The format's triangulation of [lo, hi] on a grid, each vertex lifted by `f`.
fn triangulated(lo: DVec2, hi: DVec2, n: usize, f: fn(DVec2) -> DVec3) -> SurfaceMap {
    let mut uv = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            uv.push(lo + (hi - lo) * DVec2::new(i as f64, j as f64) / n as f64);
        }
    }
    let xyz = uv.iter().map(|&p| f(p)).collect();
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut triangles = Vec::new();
    for j in 0..n {
        for i in 0..n {
            triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    SurfaceMap { uv, xyz, triangles }
}

fn face(name: &str, outer: Vec<DVec2>, holes: Vec<Vec<DVec2>>) -> Face {
    Face {
        name: name.to_string(),
        element_size: EG,
        outer,
        holes,
        washer_controls: vec![WasherControl {
            radius_min: 3.0,
            radius_max: 5.0,
            elements: 8,
            layers: 1,
            thickness: 3.0,
        }],
        crash_direction: None,
        surface: None,
    }
}

/// The scaled plane: 100 x 50 in 3D, u = x / 2.5.
fn plane_face(with_hole: bool) -> Face {
    let holes = if with_hole {
        vec![hole(DVec2::new(20.0, 25.0), 4.0, 2.5)]
    } else {
        vec![]
    };
    face("plane_u2.5", rectangle(40.0, 50.0, 20, 18, 10), holes)
}

/// The cylinder: 60 of arc (1.5 radians) by 80 of height.
fn cylinder_face(with_hole: bool) -> Face {
    let holes = if with_hole {
        vec![hole(DVec2::new(0.75, 40.0), 4.0, 40.0)]
    } else {
        vec![]
    };
    face("cylinder_r40", rectangle(1.5, 80.0, 12, 11, 16), holes)
}

/// The cone: 1.2 radians by 60 of height (arc 36 at the bottom, 54 at the top).
fn cone_face() -> Face {
    face(
        "cone",
        rectangle(1.2, 60.0, 9, 12, 12),
        vec![hole(DVec2::new(0.6, 30.0), 4.0, 37.5)],
    )
}

/// Per-mesh 3D figures: edge lengths over Eg and the failed elements per criterion.
#[derive(Debug)]
struct Figures3d {
    mean: f64,
    min: f64,
    max: f64,
    min_length: usize,
    max_edge: usize,
    aspect: usize,
    angles: usize,
    failed: usize,
}

fn figures(fm: &FaceMesh) -> Figures3d {
    let flat: Vec<DVec3> = fm.mesh.nodes.iter().map(|p| p.extend(0.0)).collect();
    let xyz = fm.mesh.xyz.as_ref().unwrap_or(&flat);
    let (mut sum, mut n, mut min, mut max) = (0.0, 0usize, f64::INFINITY, 0.0f64);
    for e in &fm.mesh.elements {
        let c = corners(e);
        for k in 0..c.len() {
            let l = xyz[c[k] as usize].distance(xyz[c[(k + 1) % c.len()] as usize]) / EG;
            sum += l;
            n += 1;
            min = min.min(l);
            max = max.max(l);
        }
    }
    let q = &fm.quality.criteria;
    Figures3d {
        mean: sum / n as f64,
        min,
        max,
        min_length: q.min_length.failed,
        max_edge: q.max_edge.failed,
        aspect: q.aspect_ratio.failed,
        angles: q.quad_min_angle_deg.failed
            + q.quad_max_angle_deg.failed
            + q.tria_min_angle_deg.failed
            + q.tria_max_angle_deg.failed,
        failed: fm.quality.failed_elements,
    }
}

/// Meshes with the face's own triangulation, checks the mesh in (u, v) and returns it.
fn mesh_triangulated(mut f: Face, lo: DVec2, hi: DVec2, map: fn(DVec2) -> DVec3) -> FaceMesh {
    f.surface = Some(triangulated(lo, hi, 60, map));
    let fm = mesh_face(&f, &Options::default()).unwrap_or_else(|e| panic!("{}: {e}", f.name));
    check_mesh_with(&f, &fm.mesh, &fm.imprint.hole_boundaries)
        .unwrap_or_else(|e| panic!("{}: {e}", f.name));
    fm
}

fn mesh_callback(f: Face, map: fn(DVec2) -> DVec3) -> FaceMesh {
    let fm = mesh_face_on(&f, &Options::default(), Some(&Formula(map)))
        .unwrap_or_else(|e| panic!("{}: {e}", f.name));
    check_mesh_with(&f, &fm.mesh, &fm.imprint.hole_boundaries)
        .unwrap_or_else(|e| panic!("{}: {e}", f.name));
    // Every node is the map's point of its (u, v), loop nodes included.
    for (p, q) in fm.mesh.nodes.iter().zip(fm.mesh.xyz.as_ref().unwrap()) {
        assert_eq!(map(*p), *q);
    }
    fm
}

/// The figures of `face` meshed in its (u, v) with the map applied only to the nodes, as
/// the pipeline did before the correction.
fn meshed_in_uv(face: &Face, map: fn(DVec2) -> DVec3) -> Figures3d {
    let mut plain = face.clone();
    plain.surface = None;
    let mut before = mesh_face(&plain, &Options::default()).unwrap();
    before.mesh.xyz = Some(map_nodes(&before.mesh.nodes, &Formula(map)).unwrap());
    before.quality = evaluate(&before.mesh, &Options::default().thresholds);
    figures(&before)
}

/// Mean 3D edge length within 10 % of Eg, no element failing a size, aspect or angle
/// criterion; and the figures of the same face meshed in its (u, v) with the map applied
/// only afterwards (what the pipeline did before the correction), which are far off.
fn assert_sized(name: &str, fm: &FaceMesh, face: &Face, map: fn(DVec2) -> DVec3) {
    let f = figures(fm);
    let b = meshed_in_uv(face, map);
    eprintln!("{name}: {f:?}\n  meshed in (u, v): {b:?}");
    assert!(
        (f.mean - 1.0).abs() < 0.1,
        "{name}: mean 3D edge {:.3} Eg",
        f.mean
    );
    assert!(f.min > 0.5 && f.max < 1.5, "{name}: {f:?}");
    assert_eq!(
        (f.min_length, f.max_edge, f.aspect, f.angles),
        (0, 0, 0, 0),
        "{name}"
    );
    assert!(
        (b.mean - 1.0).abs() > 0.5,
        "{name}: the (u, v) mesh was right already"
    );
}

/// A constant-stretch face meshes as well as its flat development (the same face drawn in
/// 3D lengths, no map): about as many elements and failures, the same edge lengths (the
/// callback's metric is measured to ~1e-9, the chords of a triangulated cylinder are a
/// little short, so the meshes are not bit for bit the same).
fn assert_as_developed(name: &str, fm: &FaceMesh, developed: &Face) {
    let d = mesh_face(developed, &Options::default()).unwrap();
    check_mesh_with(developed, &d.mesh, &d.imprint.hole_boundaries).unwrap();
    let (f, g) = (figures(fm), figures(&d));
    eprintln!("{name}: {f:?}\n  developed: {g:?}");
    let (n, m) = (fm.mesh.elements.len() as f64, d.mesh.elements.len() as f64);
    assert!(
        (n / m - 1.0).abs() < 0.03,
        "{name}: {n} elements, developed {m}"
    );
    assert!(
        f.max_edge <= g.max_edge + 2 && f.min_length <= g.min_length + 2,
        "{name}"
    );
    assert!(f.failed <= g.failed + 2, "{name}");
    assert!(
        (f.mean - g.mean).abs() < 0.01 && (f.max - g.max).abs() < 0.02,
        "{name}"
    );
}

/// The flat development of a face: (u, v) scaled by (su, 1), with 3D circles as holes.
fn developed(f: &Face, su: f64) -> Face {
    let s = |p: &DVec2| DVec2::new(su * p.x, p.y);
    Face {
        name: format!("{} developed", f.name),
        outer: f.outer.iter().map(s).collect(),
        holes: f.holes.iter().map(|h| h.iter().map(s).collect()).collect(),
        ..f.clone()
    }
}

fn svg(name: &str, fm: &FaceMesh, develop: impl Fn(DVec3) -> DVec2) {
    if std::env::var_os("BXI_SURFACE_SVG").is_none() {
        return;
    }
    use boximprint::io::picture::{face_picture, Layers};
    let xyz = fm.mesh.xyz.as_ref().unwrap();
    let mut mesh = fm.mesh.clone();
    mesh.nodes = xyz.iter().map(|&q| develop(q)).collect();
    let outer = fm
        .mesh
        .outer_nodes
        .iter()
        .map(|&k| mesh.nodes[k as usize])
        .collect();
    let f = Face {
        outer,
        ..Face::default()
    };
    let failed = boximprint::quality::element_failures(&mesh, &Options::default().thresholds);
    let layers = Layers {
        mesh: Some(&mesh),
        failed: Some(&failed),
        title: Some(name),
        ..Layers::default()
    };
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/surface-svg");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join(format!("{}.svg", name.replace([' ', ',', '*'], "_"))),
        face_picture(&f, &layers, 900.0),
    )
    .unwrap();
}

#[test]
fn a_plane_with_u_scaled_gets_elements_of_eg_in_3d() {
    let (lo, hi) = (DVec2::new(-1.0, -1.0), DVec2::new(41.0, 51.0));
    let flat = |q: DVec3| q.truncate();
    for with_hole in [false, true] {
        let name = format!("plane u*2.5, hole {with_hole}");
        let a = mesh_triangulated(plane_face(with_hole), lo, hi, plane);
        let b = mesh_callback(plane_face(with_hole), plane);
        svg(&name, &a, flat);
        if with_hole {
            // The ellipse in (u, v) is the 3D circle of radius 4: a washer hole.
            for fm in [&a, &b] {
                assert_eq!(fm.holes[0].status, HoleStatus::Imprinted, "{name}");
                assert!((fm.holes[0].radius.unwrap() - 4.0).abs() < 1e-6, "{name}");
                // Its Wec = 8 new nodes lie on the 3D circle, not on a (u, v) circle.
                let centre = DVec3::new(50.0, 25.0, 0.0);
                let on_circle = fm.mesh.xyz.as_ref().unwrap().iter();
                let on_circle = on_circle.filter(|q| (q.distance(centre) - 4.0).abs() < 1e-6);
                assert_eq!(on_circle.count(), 8, "{name}");
                assert_as_developed(&name, fm, &developed(&plane_face(true), 2.5));
                eprintln!(
                    "  meshed in (u, v): {:?}",
                    meshed_in_uv(&plane_face(true), plane)
                );
            }
        } else {
            assert_sized(&name, &a, &plane_face(false), plane);
            assert_sized(&format!("{name}, callback"), &b, &plane_face(false), plane);
        }
        // The mesh is deterministic.
        assert!(a.mesh == mesh_triangulated(plane_face(with_hole), lo, hi, plane).mesh);
    }
}

#[test]
fn a_cylinder_parametrised_by_angle_gets_elements_of_eg_in_3d() {
    let (lo, hi) = (DVec2::new(-0.05, -1.0), DVec2::new(1.55, 81.0));
    let unrolled = |q: DVec3| DVec2::new(40.0 * q.y.atan2(q.x), q.z);
    for with_hole in [false, true] {
        let name = format!("cylinder r40, hole {with_hole}");
        let a = mesh_triangulated(cylinder_face(with_hole), lo, hi, cylinder);
        let b = mesh_callback(cylinder_face(with_hole), cylinder);
        svg(&name, &b, unrolled);
        if with_hole {
            for fm in [&a, &b] {
                assert_eq!(fm.holes[0].status, HoleStatus::Imprinted, "{name}");
                assert_as_developed(&name, fm, &developed(&cylinder_face(true), 40.0));
                eprintln!(
                    "  meshed in (u, v): {:?}",
                    meshed_in_uv(&cylinder_face(true), cylinder)
                );
            }
        } else {
            assert_sized(&name, &a, &cylinder_face(false), cylinder);
            assert_sized(
                &format!("{name}, callback"),
                &b,
                &cylinder_face(false),
                cylinder,
            );
        }
    }
}

#[test]
fn a_cone_is_meshed_and_its_varying_stretch_reported() {
    let fm = mesh_callback(cone_face(), cone);
    svg("cone", &fm, |q| DVec2::new(37.5 * q.y.atan2(q.x), q.z));
    let f = figures(&fm);
    eprintln!(
        "cone: {f:?}\n  meshed in (u, v): {:?}",
        meshed_in_uv(&cone_face(), cone)
    );
    // The mean metric sizes the middle of the face: the mean edge is near Eg.
    assert!((f.mean - 1.0).abs() < 0.15, "cone: {f:?}");
    let m = fm.surface_metric.as_ref().expect("a metric report");
    // Stretch 30 to 45 around a mean near 37.5: the ends are some 20 % off.
    assert!(
        m.worst_ratio > 1.15 && m.worst_ratio < 1.3,
        "{}",
        m.worst_ratio
    );
    let w = m.warning.as_ref().expect("a warning");
    // The mesh file carries the report, and reads back.
    let text = mesh_to_json(&fm.mesh, fm.report_fields()).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(json["surface_metric"]["warning"].as_str(), Some(w.as_str()));
    assert!(json["surface_metric"]["correction"].is_array());
    assert_eq!(parse_mesh(&text).unwrap().nodes, fm.mesh.nodes);
    eprintln!(
        "cone: worst ratio {:.3}, stretch {:?}: {w}",
        m.worst_ratio, m.stretch
    );
    assert!(w.contains("departs"), "{w}");
}

/// The 3D circle of radius 4 about (u, v) = (10, 20) on the sheared plane:
/// c + 4 R^-1 (cos t, sin t) with M = R^T R.
fn sheared_hole() -> Vec<DVec2> {
    let (e, f, g) = (4.25f64, 1.6, 1.64);
    let (r11, r12) = (e.sqrt(), f / e.sqrt());
    let r22 = (g - r12 * r12).sqrt();
    let c = DVec2::new(10.0, 20.0);
    (0..16)
        .map(|k| {
            let t = TAU * k as f64 / 16.0;
            let w = 4.0 * DVec2::new(t.cos(), t.sin());
            c + DVec2::new(w.x / r11 - r12 * w.y / (r11 * r22), w.y / r22)
        })
        .collect()
}

/// x = 2u + 0.8v, y = v, z = 0.5u: a plane whose metric [[4.25, 1.6], [1.6, 1.64]] shears,
/// so the correction is a full matrix, not a scaling of u.
fn sheared(p: DVec2) -> DVec3 {
    DVec3::new(2.0 * p.x + 0.8 * p.y, p.y, 0.5 * p.x)
}

#[test]
fn a_sheared_plane_gets_its_washer_hole_on_the_3d_circle() {
    let c = DVec2::new(10.0, 20.0);
    let hole = sheared_hole();
    let fm = mesh_callback(
        face("sheared", rectangle(20.0, 40.0, 8, 9, 10), vec![hole]),
        sheared,
    );
    let m = fm.surface_metric.as_ref().unwrap();
    let a = m.correction.expect("a correction");
    assert!(
        a[0][1].abs() > 0.1 && (a[0][1] - a[1][0]).abs() < 1e-9,
        "{a:?}"
    );
    assert_eq!(fm.holes[0].status, HoleStatus::Imprinted);
    assert!((fm.holes[0].radius.unwrap() - 4.0).abs() < 1e-6);
    let centre = sheared(c);
    let on_circle = fm.mesh.xyz.as_ref().unwrap().iter();
    let on_circle = on_circle.filter(|q| (q.distance(centre) - 4.0).abs() < 1e-6);
    assert_eq!(on_circle.count(), 8);
    // It meshes as the face drawn in 3D plane coordinates does (A is an isometry onto them).
    let input = face(
        "sheared",
        rectangle(20.0, 40.0, 8, 9, 10),
        vec![sheared_hole()],
    );
    let to_plane =
        |p: &DVec2| DVec2::new(a[0][0] * p.x + a[0][1] * p.y, a[1][0] * p.x + a[1][1] * p.y);
    let developed = Face {
        outer: input.outer.iter().map(to_plane).collect(),
        holes: input
            .holes
            .iter()
            .map(|h| h.iter().map(to_plane).collect())
            .collect(),
        ..input.clone()
    };
    assert_as_developed("sheared", &fm, &developed);
}
