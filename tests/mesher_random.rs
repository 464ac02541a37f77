//! The mesher on faces it has never seen: random star-shaped outer loops with uneven node
//! spacing, an optional hole, random axis. Every mesh must pass the invariant checker.

use boximprint::mesh::check::check_mesh;
use boximprint::mesh::{mesh_domain, Direction, Domain, MeshParams};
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
