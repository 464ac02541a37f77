//! What the fuzz targets check, apart from libFuzzer so a crash input can be replayed by
//! any test or by `cargo fuzz run TARGET CRASH_FILE`.

use boximprint::io::face_json::parse_face;
use boximprint::mesh::check::check_mesh_with;
use boximprint::{mesh_face, Error, Face, Options, WasherControl};
use glam::DVec2;

/// Faces larger than this are validated but not meshed: the fuzzer looks for crashes, not
/// for slow inputs the size limits already document.
const MESH_POINT_BUDGET: usize = 400;

/// Meshes a face that validates, and holds the result to the pipeline's promise.
fn mesh_and_check(face: &Face) {
    let options = Options::default();
    if face.validate(options.circle_tolerance).is_err() {
        return;
    }
    let points = face.outer.len() + face.holes.iter().map(Vec::len).sum::<usize>();
    // A mesh has about area / Eg^2 elements: keep each run short.
    let area = boximprint::geom::polygon::signed_area(&face.outer);
    if points > MESH_POINT_BUDGET || area / (face.element_size * face.element_size) > 4000.0 {
        return;
    }
    match mesh_face(face, &options) {
        Ok(fm) => {
            if let Err(d) = check_mesh_with(face, &fm.mesh, &fm.imprint.hole_boundaries) {
                panic!("mesh_face returned a mesh that fails the checker: {d}");
            }
            for (&k, p) in fm.mesh.outer_nodes.iter().zip(&face.outer) {
                let q = fm.mesh.nodes[k as usize];
                assert!(
                    q.x.to_bits() == p.x.to_bits() && q.y.to_bits() == p.y.to_bits(),
                    "outer node moved"
                );
            }
        }
        Err(Error::Internal(e)) => panic!("internal error on a valid face: {e}"),
        Err(_) => {}
    }
}

/// The face reader on arbitrary bytes.
pub fn face_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(face) = parse_face(text) {
        mesh_and_check(&face);
    }
}

/// Reads bytes as numbers in ranges chosen to make mostly valid faces.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }
    /// A value in [lo, hi].
    fn unit(&mut self, lo: f64, hi: f64) -> f64 {
        let v = u16::from_le_bytes([self.u8(), self.u8()]) as f64 / u16::MAX as f64;
        lo + (hi - lo) * v
    }
    fn f64(&mut self) -> f64 {
        let mut b = [0u8; 8];
        for x in &mut b {
            *x = self.u8();
        }
        f64::from_le_bytes(b)
    }
}

/// A face from fuzzer bytes. The first byte picks the mode: mostly a star-shaped outer
/// loop (radii from the bytes, so concave too) with circular or squashed holes placed
/// where they may touch, cross or nest, and washer controls from the bytes; sometimes raw
/// doubles for every coordinate (NaN, infinities, huge and tiny values), which validation
/// must refuse cleanly.
pub fn face_from_bytes(data: &[u8]) -> Face {
    let mut b = Bytes(data);
    let mode = b.u8();
    let mut face = Face::new(b.unit(0.5, 20.0));
    let raw = mode % 8 == 7;
    let n = 3 + (b.u8() % 60) as usize;
    face.outer = (0..n)
        .map(|i| {
            if raw {
                DVec2::new(b.f64(), b.f64())
            } else {
                let a = std::f64::consts::TAU * (i as f64 + b.unit(0.0, 0.9)) / n as f64;
                b.unit(20.0, 100.0) * DVec2::from_angle(a)
            }
        })
        .collect();
    let holes = b.u8() % 5;
    for _ in 0..holes {
        let c = DVec2::new(b.unit(-60.0, 60.0), b.unit(-60.0, 60.0));
        let r = b.unit(0.5, 15.0);
        let squash = if b.u8() % 3 == 0 { b.unit(0.3, 1.0) } else { 1.0 };
        let m = 3 + (b.u8() % 30) as usize;
        face.holes.push(
            (0..m)
                .map(|i| {
                    let t = std::f64::consts::TAU * i as f64 / m as f64;
                    if raw {
                        DVec2::new(b.f64(), b.f64())
                    } else {
                        c + r * DVec2::new(t.cos(), squash * t.sin())
                    }
                })
                .collect(),
        );
    }
    let controls = b.u8() % 3;
    for _ in 0..controls {
        let lo = b.unit(0.0, 12.0);
        face.washer_controls.push(WasherControl {
            radius_min: lo,
            radius_max: lo + b.unit(0.0, 6.0),
            elements: (b.u8() % 24) as u32,
            layers: (b.u8() % 4) as u32,
            thickness: b.unit(0.0, 6.0),
        });
    }
    if b.u8() % 4 == 0 {
        face.crash_direction = Some(DVec2::from_angle(b.unit(0.0, 7.0)));
    }
    face
}

/// Faces built from bytes, validated and meshed.
pub fn mesh_bytes(data: &[u8]) {
    mesh_and_check(&face_from_bytes(data));
}
