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
/// Stop when no node moves more than this (4-theta vectors have length <= 1; 1e-6 is an
/// angle error below 1e-5 degrees).
const TOLERANCE: f64 = 1e-6;
/// Over-relaxation factor of the Gauss-Seidel sweeps (SOR converges for any factor in
/// (0, 2) on this symmetric positive definite system; 1.5 takes the sweep count on the
/// example faces from about 80 to about 25).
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
    let n = mesh.nodes.len();
    // Unique undirected edges, then a compressed neighbour list per node.
    let mut edges: Vec<(u32, u32)> = Vec::with_capacity(mesh.elements.len() * 4);
    for e in &mesh.elements {
        let c = corners(e);
        for k in 0..c.len() {
            let (a, b) = (c[k], c[(k + 1) % c.len()]);
            edges.push((a.min(b), a.max(b)));
        }
    }
    edges.sort_unstable();
    edges.dedup();
    let mut start = vec![0usize; n + 1];
    for &(a, b) in &edges {
        start[a as usize + 1] += 1;
        start[b as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut nbr = vec![(0u32, 0.0f64); start[n]];
    for &(a, b) in &edges {
        let w = 1.0 / mesh.nodes[a as usize].distance(mesh.nodes[b as usize]);
        nbr[fill[a as usize]] = (b, w);
        fill[a as usize] += 1;
        nbr[fill[b as usize]] = (a, w);
        fill[b as usize] += 1;
    }
    let mut x = data.to_vec();
    let mut sweeps = 0;
    let mut last_change = 0.0;
    while sweeps < MAX_SWEEPS {
        sweeps += 1;
        last_change = 0.0f64;
        for i in 0..n {
            if fixed[i] || start[i] == start[i + 1] {
                continue;
            }
            let mut sum = DVec2::ZERO;
            let mut wsum = 0.0;
            for &(j, w) in &nbr[start[i]..start[i + 1]] {
                sum += w * x[j as usize];
                wsum += w;
            }
            let gs = (sum + DATA_WEIGHT * wsum * data[i]) / ((1.0 + DATA_WEIGHT) * wsum);
            let new = x[i] + RELAXATION * (gs - x[i]);
            last_change = last_change.max(new.distance(x[i]));
            x[i] = new;
        }
        if last_change <= TOLERANCE {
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
        let s = screened_smooth(&m, &data, &fixed);
        assert!(s.last_change <= TOLERANCE && s.sweeps < MAX_SWEEPS, "{s:?}");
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
        assert!(lhs.distance(s.values[row]) < 1e-5);
        row = 0;
        assert_eq!(s.values[row], data[row]);
    }
}
