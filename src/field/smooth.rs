//! Step 4 of Algorithm I: smoothing the nodal crosses over the background mesh.
//!
//! Scheme: a screened (data-weighted) Laplace solve, in 4-theta form, with the boundary
//! nodes fixed (Dirichlet) at the boundary's own crosses. Each interior node minimises
//!
//! ```text
//!   sum_j w_ij |x_i - x_j|^2 + alpha W_i |x_i - d_i|^2,   w_ij = 1 / |edge ij|,  W_i = sum_j w_ij
//! ```
//!
//! where d_i is the node's ground-truth cross (eq. 3 averaged from its elements). Why this
//! one (paper-notes item 8): a converged plain Laplace solve keeps only the boundary data
//! and forgets the interior frames the paper calls ground truth; a fixed number of sweeps
//! keeps them but makes the answer depend on the sweep count and the mesh size. The screened
//! solve converges to a unique answer that does keep them: `alpha` sets how strongly, and
//! the boundary's influence decays over a few elements rather than reaching across the face.
//! The length weights are the paper's "length-weighted" solver. Over-relaxed Gauss-Seidel in
//! node order (deterministic) converges on this symmetric positive definite system, at a
//! rate set by alpha, not by the mesh size.

use crate::mesh::{corners, Mesh};
use glam::DVec2;

/// The data weight `alpha` relative to the neighbours' total weight. The interior data are
/// kept over a screening length of about 1 / sqrt(alpha) ~ 4.5 elements: long enough that
/// the exact boundary crosses reach the middle of a band a few elements wide (with 0.25, the
/// noise of a coarse background's element frames stayed in the field: +-5 degrees along an
/// annulus sector, against 1.8 with 0.05), short enough that the interior ground truth is
/// not forgotten as in a plain Laplace solve.
pub const DATA_WEIGHT: f64 = 0.05;
/// Stop when no node moves more than this in a sweep (4-theta vectors have length <= 1).
/// The sweeps contract the error by about 0.5 each, so the error left is about the last
/// change. Measured on the example faces against a solve to 1e-12: every node within 1e-4
/// (under 0.002 degrees where the cross is at least 0.3 long), the field sampled on a grid
/// within 0.035 degrees wherever it is at least 0.5 long, in 15 or 16 sweeps instead of the
/// 22 that 1e-6 took (the issue's budget: the field must cost under 5 % of the meshing).
/// 1e-3 took 12 sweeps but moved the sampled field by up to 0.9 degrees beside the
/// singularities: nodes there are nearly zero before they are normalised, so a small error
/// turns them a lot.
pub const TOLERANCE: f64 = 1e-4;
/// Over-relaxation factor of the Gauss-Seidel sweeps (SOR converges for any factor in
/// (0, 2) on this symmetric positive definite system). Near the optimum
/// 2 / (1 + sqrt(1 - r^2)) = 1.53 for the Jacobi radius r = 1 / (1 + alpha); 1.3 or 1.4
/// stop a sweep or two earlier on some faces but leave up to 0.04 degrees, because their
/// last sweeps contract less.
const RELAXATION: f64 = 1.5;
/// A guard only: the sweeps converge well before it.
const MAX_SWEEPS: usize = 1000;

/// The smoothed nodal crosses.
#[derive(Debug, Clone, PartialEq)]
pub struct Smoothed {
    pub values: Vec<DVec2>,
    pub sweeps: usize,
    /// Largest change of any node in the last sweep.
    pub last_change: f64,
}

/// Solves the screened Laplace problem above: `data` is d_i for every node, `fixed` marks
/// the Dirichlet nodes (their `data` is kept as it is).
pub fn screened_smooth(mesh: &Mesh, data: &[DVec2], fixed: &[bool]) -> Smoothed {
    screened_smooth_on(&mesh.nodes, &unique_edges(mesh), data, fixed, TOLERANCE)
}

/// Every edge of the mesh once, as (lower, higher) node pairs in ascending order: each side
/// listed under its lower node (counting, no global sort), then every node's few entries
/// sorted and deduplicated, an interior side being listed by both of its elements.
pub fn unique_edges(mesh: &Mesh) -> Vec<(u32, u32)> {
    let n = mesh.nodes.len();
    let mut start = vec![0u32; n + 1];
    for e in &mesh.elements {
        let c = corners(e);
        for k in 0..c.len() {
            start[c[k].min(c[(k + 1) % c.len()]) as usize + 1] += 1;
        }
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut higher = vec![0u32; start[n] as usize];
    for e in &mesh.elements {
        let c = corners(e);
        for k in 0..c.len() {
            let (a, b) = (c[k], c[(k + 1) % c.len()]);
            let lo = a.min(b) as usize;
            higher[fill[lo] as usize] = a.max(b);
            fill[lo] += 1;
        }
    }
    let mut edges = Vec::with_capacity(higher.len() / 2 + n);
    for i in 0..n {
        let list = &mut higher[start[i] as usize..start[i + 1] as usize];
        list.sort_unstable();
        for (r, &j) in list.iter().enumerate() {
            if r == 0 || list[r - 1] != j {
                edges.push((i as u32, j));
            }
        }
    }
    edges
}

/// One free node's row of the system, divided by its diagonal: x_i = sum_j c_ij x_j + r_i.
struct Row {
    node: u32,
    /// Its neighbours' entries are `nbr[start..end]`.
    start: u32,
    end: u32,
    rhs: DVec2,
}

/// [`screened_smooth`] on the mesh given by its `nodes` and its `edges` (each once), stopping
/// when no node moves more than `tolerance` in a sweep.
pub fn screened_smooth_on(
    nodes: &[DVec2],
    edges: &[(u32, u32)],
    data: &[DVec2],
    fixed: &[bool],
    tolerance: f64,
) -> Smoothed {
    let n = nodes.len();
    // A compressed neighbour list per node, with the weights 1 / |edge|.
    let mut start = vec![0u32; n + 1];
    for &(a, b) in edges {
        start[a as usize + 1] += 1;
        start[b as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut nbr = vec![(0u32, 0.0f64); start[n] as usize];
    for &(a, b) in edges {
        let w = 1.0 / nodes[a as usize].distance(nodes[b as usize]);
        nbr[fill[a as usize] as usize] = (b, w);
        fill[a as usize] += 1;
        nbr[fill[b as usize] as usize] = (a, w);
        fill[b as usize] += 1;
    }
    // The rows of the free nodes, in node order (the Gauss-Seidel order), with the
    // neighbour weights divided by the diagonal (1 + alpha) W_i.
    let mut rows: Vec<Row> = Vec::with_capacity(n);
    for i in 0..n {
        let (s, e) = (start[i], start[i + 1]);
        if fixed[i] || s == e {
            continue;
        }
        let list = &mut nbr[s as usize..e as usize];
        let wsum: f64 = list.iter().map(|&(_, w)| w).sum();
        let diag = (1.0 + DATA_WEIGHT) * wsum;
        for entry in list.iter_mut() {
            entry.1 /= diag;
        }
        rows.push(Row {
            node: i as u32,
            start: s,
            end: e,
            rhs: (DATA_WEIGHT * wsum / diag) * data[i],
        });
    }
    let mut x = data.to_vec();
    let mut sweeps = 0;
    let mut last_change = 0.0;
    let tol2 = tolerance * tolerance;
    while sweeps < MAX_SWEEPS {
        sweeps += 1;
        let mut worst = 0.0f64;
        for r in &rows {
            let mut gs = r.rhs;
            for &(j, c) in &nbr[r.start as usize..r.end as usize] {
                gs += c * x[j as usize];
            }
            let i = r.node as usize;
            let step = RELAXATION * (gs - x[i]);
            worst = worst.max(step.length_squared());
            x[i] += step;
        }
        last_change = worst.sqrt();
        if worst <= tol2 {
            break;
        }
    }
    Smoothed {
        values: x,
        sweeps,
        last_change,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A strip of unit squares, nodes 0..=k along the bottom and k+1..=2k+1 along the top.
    fn strip(k: usize) -> Mesh {
        let mut nodes = Vec::new();
        for y in 0..2 {
            for x in 0..=k {
                nodes.push(DVec2::new(x as f64, y as f64));
            }
        }
        let r = (k + 1) as u32;
        let elements = (0..k as u32)
            .map(|i| [i, i + 1, r + i + 1, r + i])
            .collect();
        Mesh {
            nodes,
            elements,
            element_size: 1.0,
            ..Mesh::default()
        }
    }

    #[test]
    fn keeps_interior_data_and_converges() {
        // Two chains of nodes: fix the two end columns at one cross, give the middle
        // another; the middle keeps a share of its own data (plain Laplace would not).
        let m = strip(40);
        let n = m.nodes.len();
        let mut data = vec![DVec2::X; n];
        let mut fixed = vec![false; n];
        for i in [0, 40, 41, 81] {
            fixed[i] = true;
        }
        // A coherent block of other ground truth in the middle (columns 13..=27). Plain
        // Laplace with these boundary values would give X everywhere.
        for x in 13..=27 {
            data[x] = -DVec2::X;
            data[41 + x] = -DVec2::X;
        }
        let s = screened_smooth_on(&m.nodes, &unique_edges(&m), &data, &fixed, 1e-12);
        assert!(s.last_change <= 1e-12 && s.sweeps < MAX_SWEEPS, "{s:?}");
        assert!(
            s.values[20].x < -0.5,
            "interior data forgotten: {}",
            s.values[20]
        );
        assert!(s.values[3].x > 0.5, "{}", s.values[3]);
        assert!(s.values[0] == DVec2::X && s.values[81] == DVec2::X);
        // The answer solves the screened equations.
        let mut row = 3usize;
        let nb = [2usize, 4, 44];
        let w: f64 = 3.0;
        let sum: DVec2 = nb.iter().map(|&j| s.values[j]).sum();
        let lhs = (sum + DATA_WEIGHT * w * data[row]) / ((1.0 + DATA_WEIGHT) * w);
        assert!(lhs.distance(s.values[row]) < 1e-10);
        row = 0;
        assert_eq!(s.values[row], data[row]);
        // The default tolerance stops early but within about one last change of it.
        let d = screened_smooth(&m, &data, &fixed);
        assert!(d.last_change <= TOLERANCE && d.sweeps < s.sweeps, "{d:?}");
        for (a, b) in d.values.iter().zip(&s.values) {
            assert!(a.distance(*b) < 2.0 * TOLERANCE, "{a} against {b}");
        }
    }

    #[test]
    fn the_tolerance_costs_the_example_fields_under_a_hundredth_of_a_degree_at_the_nodes() {
        use crate::field::background::background_mesh;
        use crate::field::cross::dirichlet_data;
        use crate::field::frame::angle_of_cross;
        for (name, face) in crate::field::tests::example_faces() {
            let bg = background_mesh(&face.outer, face.element_size).unwrap();
            let (data, fixed) = dirichlet_data(&face.outer, &bg);
            let tight = screened_smooth_on(&bg.mesh.nodes, &bg.edges, &data, &fixed, 1e-12);
            let s = screened_smooth(&bg.mesh, &data, &fixed);
            for (a, b) in s.values.iter().zip(&tight.values) {
                // Where the cross is weak its angle means little (and is not used alone).
                if b.length() < 0.3 {
                    continue;
                }
                let d = (angle_of_cross(*a) - angle_of_cross(*b)).to_degrees().abs();
                let d = d.min(90.0 - d);
                assert!(d < 0.01, "{name}: {a} against {b}, {d} degrees");
            }
        }
    }
}
