//! Interim mesh figures for the mesher's tests and benchmark, until crate::quality lands
//! (then `quality::evaluate` replaces this file). Measured in (u, v).

use boximprint::mesh::shape::{corner_angles_deg, cross_deviation_deg, max_edge, min_length};
use boximprint::mesh::{corners, Mesh};
use glam::DVec2;

#[derive(Debug, Clone, Default)]
pub struct Figures {
    pub elements: usize,
    pub triangles: usize,
    pub tria_percent: f64,
    pub fail_min_length: usize,
    pub fail_max_edge: usize,
    pub fail_angle: usize,
    pub quad_min_angle: f64,
    pub quad_max_angle: f64,
    pub irregular_percent: f64,
    pub align_mean_deg: f64,
    pub align_p95_deg: f64,
    pub condition_number: f64,
    /// Triangles sharing an edge with another triangle.
    pub touching_triangles: usize,
}

/// Figures of `mesh` at size `eg`, with the cross angle (radians) at a point from `cross`.
pub fn figures(mesh: &Mesh, eg: f64, cross: &dyn Fn(DVec2) -> f64) -> Figures {
    let mut f = Figures {
        elements: mesh.elements.len(),
        quad_min_angle: 180.0,
        ..Figures::default()
    };
    let (mut m_ang, mut m_s, mut inv_sj, mut sj_zero) = (0usize, 0usize, 0.0f64, false);
    let mut devs: Vec<f64> = Vec::new();
    let mut ang = [0.0; 4];
    for e in 0..mesh.elements.len() {
        let p: Vec<DVec2> = mesh.element_uv(e).collect();
        let n = corner_angles_deg(&p, &mut ang);
        let a = &ang[..n];
        let (lo, hi) = (
            a.iter().cloned().fold(180.0, f64::min),
            a.iter().cloned().fold(0.0, f64::max),
        );
        if n == 3 {
            f.triangles += 1;
            if lo < 20.0 || hi > 140.0 {
                f.fail_angle += 1;
            }
            if a.iter().all(|x| (x - 60.0).abs() <= 10.0) {
                m_ang += 1;
            }
        } else {
            f.quad_min_angle = f.quad_min_angle.min(lo);
            f.quad_max_angle = f.quad_max_angle.max(hi);
            if lo < 30.0 || hi > 150.0 {
                f.fail_angle += 1;
            }
            if a.iter().all(|x| (x - 90.0).abs() <= 10.0) {
                m_ang += 1;
            }
            let c = 0.25 * p.iter().sum::<DVec2>();
            let th = cross(c);
            devs.push(
                (0..4)
                    .map(|k| cross_deviation_deg(p[(k + 1) % 4] - p[k], th))
                    .sum::<f64>()
                    / 4.0,
            );
        }
        if min_length(&p) < 0.5 * eg {
            f.fail_min_length += 1;
        }
        if max_edge(&p) > 1.5 * eg {
            f.fail_max_edge += 1;
        }
        let mean_edge = (0..n).map(|k| p[k].distance(p[(k + 1) % n])).sum::<f64>() / n as f64;
        if mean_edge > 0.9 * eg {
            m_s += 1;
        }
        let sj = if n == 4 {
            (0..4)
                .map(|k| {
                    let a = p[k] - p[(k + 3) % 4];
                    let b = p[(k + 1) % 4] - p[k];
                    a.perp_dot(b) / (a.length() * b.length())
                })
                .fold(1.0, f64::min)
        } else {
            2.0 / 3f64.sqrt() * lo.to_radians().sin()
        };
        if sj <= 0.0 {
            sj_zero = true;
        } else {
            inv_sj += 1.0 / sj;
        }
    }
    let ne = f.elements.max(1) as f64;
    f.tria_percent = 100.0 * f.triangles as f64 / ne;
    devs.sort_by(f64::total_cmp);
    if !devs.is_empty() {
        f.align_mean_deg = devs.iter().sum::<f64>() / devs.len() as f64;
        f.align_p95_deg = devs[((devs.len() as f64 * 0.95) as usize).min(devs.len() - 1)];
    }
    let ms = [
        m_ang as f64 / ne,
        m_s as f64 / ne,
        if sj_zero { 0.0 } else { ne / inv_sj },
        (f.elements - f.triangles) as f64 / ne,
    ];
    f.condition_number = if ms.iter().any(|&m| m <= 0.0) {
        0.0
    } else {
        4.0 / ms.iter().map(|m| 1.0 / m).sum::<f64>()
    };

    // Edges: boundary nodes, valences, touching triangles.
    let mut edges: Vec<(u32, u32, u32)> = Vec::new();
    for (ei, e) in mesh.elements.iter().enumerate() {
        let c = corners(e);
        for k in 0..c.len() {
            let (a, b) = (c[k], c[(k + 1) % c.len()]);
            edges.push((a.min(b), a.max(b), ei as u32));
        }
    }
    edges.sort_unstable();
    let nn = mesh.nodes.len();
    let mut valence = vec![0u32; nn];
    let mut boundary = vec![false; nn];
    let mut i = 0;
    while i < edges.len() {
        let mut j = i + 1;
        while j < edges.len() && edges[j].0 == edges[i].0 && edges[j].1 == edges[i].1 {
            j += 1;
        }
        valence[edges[i].0 as usize] += 1;
        valence[edges[i].1 as usize] += 1;
        if j - i == 1 {
            boundary[edges[i].0 as usize] = true;
            boundary[edges[i].1 as usize] = true;
        } else if j - i == 2 {
            let tri = |e: u32| mesh.elements[e as usize][3] == boximprint::mesh::NO_NODE;
            if tri(edges[i].2) && tri(edges[i + 1].2) {
                f.touching_triangles += 1;
            }
        }
        i = j;
    }
    let interior: Vec<usize> = (0..nn)
        .filter(|&k| !boundary[k] && valence[k] > 0)
        .collect();
    let irregular = interior.iter().filter(|&&k| valence[k] != 4).count();
    f.irregular_percent = 100.0 * irregular as f64 / interior.len().max(1) as f64;
    f
}
