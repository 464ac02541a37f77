//! Quality evaluation speed: a 1.5 million element mesh (a jittered 1225 x 1225 quad grid,
//! every 50th quad split into two triangles), in (u, v) and lifted to 3D.
//! Run: cargo bench --bench quality

use boximprint::mesh::{Mesh, NO_NODE};
use boximprint::quality::{evaluate, Thresholds};
use glam::{DVec2, DVec3};
use std::time::Instant;

/// A small deterministic generator, so every run measures the same mesh.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn mesh(n: u32) -> Mesh {
    let mut rng = Lcg(7);
    let mut nodes = Vec::with_capacity(((n + 1) * (n + 1)) as usize);
    for y in 0..=n {
        for x in 0..=n {
            let j = DVec2::new(rng.next() - 0.5, rng.next() - 0.5) * 0.3;
            nodes.push(DVec2::new(x as f64, y as f64) + j);
        }
    }
    let id = |x: u32, y: u32| y * (n + 1) + x;
    let mut elements = Vec::new();
    for y in 0..n {
        for x in 0..n {
            let (a, b, c, d) = (id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1));
            if (x + y * n) % 50 == 0 {
                elements.push([a, b, c, NO_NODE]);
                elements.push([a, c, d, NO_NODE]);
            } else {
                elements.push([a, b, c, d]);
            }
        }
    }
    Mesh::from_parts(1.0, nodes, elements).expect("benchmark mesh")
}

/// Seconds this thread has run on a CPU (Linux schedstat), so the figure does not depend on
/// how many others share the machine; `None` where that is not available.
fn cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

fn time(label: &str, mesh: &Mesh) {
    let t = Thresholds::default();
    let (mut best_wall, mut best_cpu) = (f64::INFINITY, f64::INFINITY);
    let mut report = None;
    for _ in 0..5 {
        let cpu = cpu_seconds();
        let start = Instant::now();
        let r = evaluate(mesh, &t);
        best_wall = best_wall.min(start.elapsed().as_secs_f64());
        if let (Some(a), Some(b)) = (cpu, cpu_seconds()) {
            best_cpu = best_cpu.min(b - a);
        }
        report = Some(r);
    }
    let r = report.expect("ran");
    println!(
        "{label}: {} elements ({} quads, {} trias), best of 5: wall {:.3} s, CPU {:.3} s \
         ({:.1} M elements per CPU second; failed {}, condition number {:.4})",
        r.elements,
        r.quads,
        r.triangles,
        best_wall,
        best_cpu,
        r.elements as f64 / best_cpu / 1e6,
        r.failed_elements,
        r.condition_number.unwrap_or(f64::NAN)
    );
}

fn main() {
    let mut m = mesh(1213);
    time("2D (u, v)", &m);
    m.xyz = Some(
        m.nodes
            .iter()
            .map(|p| DVec3::new(p.x, p.y, 0.01 * (p.x * 0.05).sin() * p.y))
            .collect(),
    );
    time("3D (xyz)", &m);
}
