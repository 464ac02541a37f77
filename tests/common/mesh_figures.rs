//! Mesh figures for the mesher's tests and benchmark: the quality report's failure counts
//! and condition number (crate::quality), plus what the report does not cover: irregular
//! interior nodes, alignment with the cross field, triangles touching triangles.

use boximprint::mesh::shape::cross_deviation_deg;
use boximprint::mesh::{edge_valences, Mesh};
use boximprint::quality::{element_failures, evaluate, Thresholds, CRITERION_NAMES};
use glam::DVec2;

#[derive(Debug, Clone, Default)]
pub struct Figures {
    pub elements: usize,
    pub triangles: usize,
    pub tria_percent: f64,
    pub fail_min_length: usize,
    pub fail_max_edge: usize,
    /// Elements failing any of the four angle criteria.
    pub fail_angle: usize,
    /// Elements failing any criterion of the report.
    pub fail_any: usize,
    pub irregular_percent: f64,
    pub align_mean_deg: f64,
    pub align_p95_deg: f64,
    pub condition_number: f64,
    /// Eq. 18's terms M_ang, M_s, M_dist, M_qd: which one holds the condition number down.
    pub condition_terms: [f64; 4],
    /// Triangles sharing an edge with another triangle.
    pub touching_triangles: usize,
    /// Triangles with an edge on the outer loop (issue 6: none where avoidable).
    pub outer_triangles: usize,
}

/// Bit mask of the angle criteria in `element_failures` masks.
pub fn angle_mask() -> u16 {
    CRITERION_NAMES
        .iter()
        .enumerate()
        .filter(|(_, n)| n.contains("angle"))
        .fold(0, |m, (i, _)| m | (1 << i))
}

/// Figures of `mesh` (its `element_size` is Eg), with the cross angle (radians) at a point
/// from `cross`.
pub fn figures(mesh: &Mesh, cross: &dyn Fn(DVec2) -> f64) -> Figures {
    let th = Thresholds::default();
    let report = evaluate(mesh, &th);
    let masks = element_failures(mesh, &th);
    let am = angle_mask();
    let mut f = Figures {
        elements: report.elements,
        triangles: report.triangles,
        tria_percent: report.tria_percent,
        fail_min_length: report.criteria.min_length.failed,
        fail_max_edge: report.criteria.max_edge.failed,
        fail_angle: masks.iter().filter(|&&m| m & am != 0).count(),
        fail_any: report.failed_elements,
        condition_number: report.condition_number.unwrap_or(0.0),
        condition_terms: report
            .condition_terms
            .map_or([0.0; 4], |t| [t.angle, t.size, t.distortion, t.quad]),
        ..Figures::default()
    };
    let mut devs: Vec<f64> = Vec::new();
    for e in 0..mesh.elements.len() {
        if mesh.elements[e][3] == boximprint::mesh::NO_NODE {
            continue;
        }
        let p: Vec<DVec2> = mesh.element_uv(e).collect();
        let c = 0.25 * p.iter().sum::<DVec2>();
        let th = cross(c);
        devs.push(
            (0..4)
                .map(|k| cross_deviation_deg(p[(k + 1) % 4] - p[k], th))
                .sum::<f64>()
                / 4.0,
        );
    }
    devs.sort_by(f64::total_cmp);
    if !devs.is_empty() {
        f.align_mean_deg = devs.iter().sum::<f64>() / devs.len() as f64;
        f.align_p95_deg = devs[((devs.len() as f64 * 0.95) as usize).min(devs.len() - 1)];
    }

    // Valences and boundary nodes, then triangles sharing an edge.
    let nn = mesh.nodes.len();
    let (valence, boundary) = edge_valences(nn, &mesh.elements);
    let mut tri_edges: Vec<(u32, u32)> = Vec::new();
    for e in mesh
        .elements
        .iter()
        .filter(|e| e[3] == boximprint::mesh::NO_NODE)
    {
        for k in 0..3 {
            let (a, b) = (e[k], e[(k + 1) % 3]);
            tri_edges.push((a.min(b), a.max(b)));
        }
    }
    tri_edges.sort_unstable();
    f.touching_triangles = tri_edges.windows(2).filter(|w| w[0] == w[1]).count();
    let on = &mesh.outer_nodes;
    let mut outer_edges: Vec<(u32, u32)> = (0..on.len())
        .map(|k| {
            let (a, b) = (on[k], on[(k + 1) % on.len()]);
            (a.min(b), a.max(b))
        })
        .collect();
    outer_edges.sort_unstable();
    f.outer_triangles = mesh
        .elements
        .iter()
        .filter(|e| e[3] == boximprint::mesh::NO_NODE)
        .filter(|e| {
            (0..3).any(|k| {
                let (a, b) = (e[k], e[(k + 1) % 3]);
                outer_edges.binary_search(&(a.min(b), a.max(b))).is_ok()
            })
        })
        .count();
    let interior: Vec<usize> = (0..nn)
        .filter(|&k| !boundary[k] && valence[k] > 0)
        .collect();
    let irregular = interior.iter().filter(|&&k| valence[k] != 4).count();
    f.irregular_percent = 100.0 * irregular as f64 / interior.len().max(1) as f64;
    f
}
