//! The mesher on faces it has never seen: random star-shaped outer loops with uneven node
//! spacing, an optional hole, random axis. Every mesh must pass the invariant checker.

use boximprint::mesh::check::check_mesh;
use boximprint::mesh::{mesh_domain, Direction, Domain, MeshParams};
use boximprint::quality::{evaluate, Thresholds};
use glam::DVec2;
use std::f64::consts::TAU;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn star(rng: &mut Rng, centre: DVec2, r: f64, n: usize, wobble: f64) -> Vec<DVec2> {
    // Uneven angular steps, radius varying smoothly: a simple loop by construction.
    let mut angles: Vec<f64> = (0..n)
        .map(|i| (i as f64 + 0.4 * rng.next()) / n as f64)
        .collect();
    angles.sort_by(f64::total_cmp);
    let (a1, a2) = (rng.next() * TAU, rng.next() * TAU);
    angles
        .iter()
        .map(|&t| {
            let a = t * TAU;
            let rr = r * (1.0 + wobble * (0.6 * (3.0 * a + a1).sin() + 0.4 * (5.0 * a + a2).sin()));
            centre + rr * DVec2::new(a.cos(), a.sin())
        })
        .collect()
}

#[test]
fn random_faces_mesh_valid() {
    let mut rng = Rng(0x5eed);
    for case in 0..40 {
        let eg = 1.0 + 4.0 * rng.next();
        let r = eg * (4.0 + 12.0 * rng.next());
        let n = ((TAU * r / eg) * (0.7 + 0.8 * rng.next())) as usize + 3;
        let wobble = 0.25 * rng.next();
        let outer = star(&mut rng, DVec2::new(100.0, -40.0), r, n, wobble);
        let mut inner = Vec::new();
        if case % 2 == 0 {
            let hr = r * (0.1 + 0.25 * rng.next());
            let hn = ((TAU * hr / eg) * (0.6 + 0.8 * rng.next())) as usize + 4;
            inner.push(star(&mut rng, DVec2::new(100.0, -40.0), hr, hn, 0.1));
        }
        let domain = Domain {
            name: format!("random {case}"),
            outer,
            inner,
        };
        let mut params = MeshParams::new(eg);
        params.direction = Direction::Axis(rng.next() * 1.6);
        let out = mesh_domain(&domain, &params).unwrap_or_else(|e| panic!("case {case}: {e}"));
        check_mesh(&domain.to_face(eg), &out.mesh)
            .unwrap_or_else(|d| panic!("case {case} (Eg {eg}, {n} outer nodes): {d}"));
        let share = out.mesh.triangle_count() as f64 / out.mesh.elements.len() as f64;
        assert!(share < 0.5, "case {case}: triangle share {share}");
    }
}

/// A rectangle's loop, counter-clockwise from (x0, y0), each side split into segments of
/// about `eg` with uneven spacing (up to 10 % short).
fn rectangle(rng: &mut Rng, (x0, y0): (f64, f64), (w, h): (f64, f64), eg: f64) -> Vec<DVec2> {
    let corners = [
        DVec2::new(x0, y0),
        DVec2::new(x0 + w, y0),
        DVec2::new(x0 + w, y0 + h),
        DVec2::new(x0, y0 + h),
    ];
    let mut out = Vec::new();
    for k in 0..4 {
        let (a, b) = (corners[k], corners[(k + 1) % 4]);
        let n = (a.distance(b) / (eg * (0.9 + 0.1 * rng.next())))
            .round()
            .max(1.0) as usize;
        // Steps of uneven length, scaled to the side.
        let steps: Vec<f64> = (0..n).map(|_| 0.9 + 0.1 * rng.next()).collect();
        let total: f64 = steps.iter().sum();
        let mut t = 0.0;
        for s in &steps {
            out.push(a.lerp(b, t / total));
            t += s;
        }
    }
    out
}

/// Axis-aligned rectangles with round holes, the faces the Cartesian core's retry
/// (mesh::core_variant) meshes again: every mesh passes the invariant checker, the same
/// input gives the same mesh bit for bit, and where the retry took a core (1 of the 12
/// cases when this came in) its mesh has no more triangles and a higher condition number.
#[test]
fn random_rectangles_with_holes_mesh_valid_and_deterministic() {
    let mut rng = Rng(0xc0de);
    let mut retried = 0;
    for case in 0..12 {
        let eg = 5.0;
        let (w, h) = (
            eg * (10.0 + 20.0 * rng.next()),
            eg * (10.0 + 30.0 * rng.next()),
        );
        let outer = rectangle(&mut rng, (0.0, 0.0), (w, h), eg);
        let mut inner: Vec<Vec<DVec2>> = Vec::new();
        let mut circles: Vec<(DVec2, f64)> = Vec::new();
        for _ in 0..(1 + case % 3) {
            let r = eg * (0.8 + 1.5 * rng.next());
            let c = DVec2::new(
                r + 0.5 * eg + (w - 2.0 * r - eg) * rng.next(),
                r + 0.5 * eg + (h - 2.0 * r - eg) * rng.next(),
            );
            if circles
                .iter()
                .any(|&(o, s)| o.distance(c) < r + s + 2.0 * eg)
            {
                continue;
            }
            let n = 2 * ((std::f64::consts::PI * r / eg).ceil() as usize).max(3);
            inner.push(
                (0..n)
                    .map(|i| {
                        let a = TAU * i as f64 / n as f64;
                        c + r * DVec2::new(a.cos(), a.sin())
                    })
                    .collect(),
            );
            circles.push((c, r));
        }
        let domain = Domain {
            name: format!("rectangle {case}"),
            outer,
            inner,
        };
        let params = MeshParams::new(eg);
        let out = mesh_domain(&domain, &params).unwrap_or_else(|e| panic!("case {case}: {e}"));
        check_mesh(&domain.to_face(eg), &out.mesh)
            .unwrap_or_else(|d| panic!("case {case} ({w:.0} x {h:.0}): {d}"));
        let again = mesh_domain(&domain, &params).unwrap();
        assert_eq!(out.mesh.elements, again.mesh.elements, "case {case}");
        assert!(
            out.mesh
                .nodes
                .iter()
                .zip(&again.mesh.nodes)
                .all(|(a, b)| a.x.to_bits() == b.x.to_bits() && a.y.to_bits() == b.y.to_bits()),
            "case {case}: nodes differ"
        );
        // Where the retry took a core, it is better than the plain mesh: no more triangles,
        // a higher condition number.
        let mut plain = params;
        plain.core_retry = false;
        let without = mesh_domain(&domain, &plain).unwrap();
        if out.stats.core_quads > 0 && without.stats.core_quads == 0 {
            let condition = |m: &boximprint::mesh::Mesh| {
                evaluate(m, &Thresholds::default())
                    .condition_number
                    .unwrap_or(0.0)
            };
            assert!(out.mesh.triangle_count() <= without.mesh.triangle_count());
            assert!(
                condition(&out.mesh) > condition(&without.mesh),
                "case {case}"
            );
            retried += 1;
        }
    }
    // Not a target, a check that the cases reach the retry at all.
    assert!(retried > 0, "no case took the retry's core");
}
