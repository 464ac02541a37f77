//! Narrow strips and triangles in the quad-dominant mesher.

mod common;

use boximprint::mesh::check::check_mesh;
use boximprint::mesh::{mesh_domain, Domain, MeshOutcome, MeshParams, NO_NODE};
use common::face_json::{example_faces, read_face};
use common::mesh_figures::{figures, Figures};
use glam::DVec2;

/// Points from `a` to `b` (b excluded), `n` equal segments.
fn side(a: DVec2, b: DVec2, n: usize) -> Vec<DVec2> {
    (0..n).map(|i| a.lerp(b, i as f64 / n as f64)).collect()
}

/// A strip `len` x `width` (in Eg = 1) with `bottom` and `top` segments on its long sides
/// and `ends` on each short side, counter-clockwise from the origin.
fn strip(len: f64, width: f64, bottom: usize, top: usize, ends: usize) -> Vec<DVec2> {
    let (p0, p1) = (DVec2::ZERO, DVec2::new(len, 0.0));
    let (p2, p3) = (DVec2::new(len, width), DVec2::new(0.0, width));
    let mut v = side(p0, p1, bottom);
    v.extend(side(p1, p2, ends));
    v.extend(side(p2, p3, top));
    v.extend(side(p3, p0, ends));
    v
}

/// Meshes the loops at Eg = 1, checks the mesh, and returns it with its figures.
fn mesh_checked(outer: Vec<DVec2>, inner: Vec<Vec<DVec2>>) -> (MeshOutcome, Figures, Domain) {
    let domain = Domain {
        name: "strip".into(),
        outer,
        inner,
    };
    let out = mesh_domain(&domain, &MeshParams::new(1.0)).unwrap();
    check_mesh(&domain.to_face(1.0), &out.mesh).unwrap();
    let f = figures(&out.mesh, &|_| 0.0);
    (out, f, domain)
}

fn ring(c: DVec2, r: f64, n: usize, ccw: bool) -> Vec<DVec2> {
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            let a = if ccw { a } else { -a };
            c + r * DVec2::new(a.cos(), a.sin())
        })
        .collect()
}

#[test]
fn a_strip_1_5_eg_wide_with_unequal_sides_is_all_quads() {
    // 33 segments of 0.61 Eg below, 21 of 0.95 Eg above: one layer of quads cannot take
    // the difference without triangles (before the mid-width row: 12 triangles of 34 elements).
    let (out, f, _) = mesh_checked(strip(20.0, 1.5, 33, 21, 2), vec![]);
    assert!(!out.stats.transfinite);
    assert_eq!(f.triangles, 0, "{} elements: {:?}", f.elements, out.stats);
    // Two layers: about one mid-width point per fine segment.
    assert!(out.stats.interior_points >= 30, "{:?}", out.stats);
}

#[test]
fn a_strip_1_eg_wide_stays_one_element_across() {
    // 1.0 Eg wide: one element across, no mid row (its elements would be 0.5 Eg tall).
    let (out, f, _) = mesh_checked(strip(20.0, 1.0, 20, 20, 1), vec![]);
    assert_eq!(f.triangles, 0);
    assert_eq!(f.fail_min_length, 0, "{:?}", out.stats);
}

#[test]
fn an_odd_boundary_count_leaves_one_triangle_off_the_outer_loop() {
    for (bottom, ends) in [(13, 8), (11, 8)] {
        let (out, f, d) = mesh_checked(strip(12.0, 8.0, bottom, 12, ends), vec![]);
        assert_eq!((bottom + 12 + 2 * ends) % 2, 1);
        assert_eq!(f.triangles, 1, "{bottom}: {:?}", out.stats);
        let tri = out.mesh.elements.iter().find(|e| e[3] == NO_NODE).unwrap();
        let on_outer = tri[..3]
            .iter()
            .filter(|&&k| (k as usize) < d.outer.len())
            .count();
        assert!(
            on_outer <= 1,
            "{bottom}: the triangle {tri:?} has an edge on the outer loop"
        );
    }
}

#[test]
fn a_ring_1_5_eg_wide_with_equal_sides_is_all_quads() {
    // Before the mid-width row: 18 triangles (the row at 1 Eg from each side was dropped
    // as too close to the other side, and the one layer's quads were too flat).
    let (_, f, _) = mesh_checked(
        ring(DVec2::ZERO, 11.5, 64, true),
        vec![ring(DVec2::ZERO, 10.0, 64, false)],
    );
    assert_eq!(f.triangles, 0);
    assert_eq!(f.fail_any, 0);
}

#[test]
fn the_example_rotor_band_keeps_its_triangles_down() {
    // caxif_pm2_rotor_face287: a band 1.3-2.4 Eg wide between a 94-node hole and a 78-node
    // outer loop. Measured: 16.95 % triangles before the mid-width row, 7.4 % after; 8.3 %
    // since the max-min search stops at a star without failures (two more quads fail
    // the angle limits and the gate splits them into passing triangles: 65 -> 63 failed).
    let path = example_faces()
        .into_iter()
        .find(|p| p.ends_with("caxif_pm2_rotor_face287.json"))
        .unwrap();
    let face = read_face(&path).unwrap();
    let out = mesh_domain(
        &Domain::from_face(&face),
        &MeshParams::new(face.element_size),
    )
    .unwrap();
    check_mesh(&face, &out.mesh).unwrap();
    let f = figures(&out.mesh, &|_| 0.0);
    assert!(f.tria_percent <= 8.5, "{:.2} % triangles", f.tria_percent);
    assert_eq!(f.touching_triangles, 0);
}
#[test]
fn a_ring_between_unequal_loops_is_all_quads() {
    // A 1.6 Eg ring, 70 segments outside, 90 on the hole: the mid-width row follows the
    // hole, and the outer layer takes the difference in quads over two row segments whose
    // middle node recombination moves to open its corner (14 triangles of 177 before).
    let (out, f, _) = mesh_checked(
        ring(DVec2::ZERO, 11.6, 70, true),
        vec![ring(DVec2::ZERO, 10.0, 90, false)],
    );
    assert_eq!(f.triangles, 0, "{:?}", out.stats);
    assert!(out.stats.recombine.fixed_reflex > 0, "{:?}", out.stats);
}

#[test]
fn the_rotor_face121_triangles_pair_by_backtracking_walks() {
    // caxif_pm2_rotor_face121: a disc band with small holes 1-1.2 Eg from the outer loop.
    // Greedy walks left 8 triangles of 120 (6.67 %); the backtracking pass, whose quads
    // stay within the angle limits, pairs two of them (6 of 119, 5.04 %).
    let path = example_faces()
        .into_iter()
        .find(|p| p.ends_with("caxif_pm2_rotor_face121.json"))
        .unwrap();
    let face = read_face(&path).unwrap();
    let mut params = MeshParams::new(face.element_size);
    if let Some(d) = face.crash_direction {
        params.direction = boximprint::mesh::Direction::Axis(d.y.atan2(d.x));
    }
    let out = mesh_domain(&Domain::from_face(&face), &params).unwrap();
    check_mesh(&face, &out.mesh).unwrap();
    let f = figures(&out.mesh, &|_| 0.0);
    assert!(
        f.triangles <= 6,
        "{} triangles of {}",
        f.triangles,
        f.elements
    );
    assert_eq!(f.touching_triangles, 0);
}
