//! The quality gate after smoothing: a quad still outside the Table I angle limits is split
//! into two triangles along a diagonal, but only when both triangles pass their own limits
//! (angles 20..140 degrees, min_length, max_edge); otherwise the quad is kept as the lesser
//! failure. Then triangle pairs a few quads apart, the gate's own among them, are re-split
//! into quads where that fails no more ([`super::requad::remove_triangle_pairs`]).
//!
//! Repairing the failing quad with a neighbouring quad instead (their hexagon re-split,
//! the free nodes round it moved) was measured too: it never failed less than the split on
//! the example faces, and where no split passes it gained 2 failing elements over all of
//! them for 0.45 % of the mesher's instructions.

use super::limits::{MAX_EDGE_FACTOR, MIN_LENGTH_FACTOR};
use super::requad::{remove_triangle_pairs, Judgements};
use super::shape::{max_edge, min_length, score, AngleLimits};
use super::{Element, NO_NODE};
use glam::DVec2;

/// What the gate did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GateStats {
    /// Failing quads split into two passing triangles.
    pub split: usize,
    /// Triangle pairs re-split into quads afterwards.
    pub pairs: usize,
}

fn triangle_passes(p: &[DVec2; 3], eg: f64, limits: &AngleLimits) -> bool {
    (p[1] - p[0]).perp_dot(p[2] - p[0]) > 0.0
        && limits.corners_within(p)
        && min_length(p) >= MIN_LENGTH_FACTOR * eg
        && max_edge(p) <= MAX_EDGE_FACTOR * eg
}

/// Splits the failing quads of `elements` (angles outside the limits; the new triangles
/// replace the quad and are appended), then removes triangle pairs (judging elements
/// through `judged`). Nodes below `frozen` never move.
pub fn split_failing_quads(
    nodes: &mut [DVec2],
    elements: &mut Vec<Element>,
    frozen: usize,
    eg: f64,
    judged: &mut Judgements,
) -> GateStats {
    let mut stats = GateStats::default();
    // The gate asks this of every quad, nearly all well within the limits: decided from
    // the corners' cosines where that is sure.
    let quad_limits = AngleLimits::quad();
    let tri_limits = AngleLimits::tria();
    let n = elements.len();
    for ei in 0..n {
        let e = elements[ei];
        if e[3] == NO_NODE {
            continue;
        }
        let p = e.map(|k| nodes[k as usize]);
        if quad_limits.corners_within(&p) {
            continue;
        }
        let mut best: Option<(f64, [Element; 2])> = None;
        for d in 0..2 {
            let (a, b, c, dd) = (d, d + 1, d + 2, (d + 3) % 4);
            let t1 = [p[a], p[b], p[c]];
            let t2 = [p[a], p[c], p[dd]];
            if triangle_passes(&t1, eg, &tri_limits) && triangle_passes(&t2, eg, &tri_limits) {
                let s = score(&t1, eg).min(score(&t2, eg));
                if best.as_ref().is_none_or(|b| s > b.0) {
                    best = Some((
                        s,
                        [[e[a], e[b], e[c], NO_NODE], [e[a], e[c], e[dd], NO_NODE]],
                    ));
                }
            }
        }
        if let Some((_, [t1, t2])) = best {
            elements[ei] = t1;
            elements.push(t2);
            stats.split += 1;
        }
    }
    stats.pairs = remove_triangle_pairs(nodes, elements, frozen, eg, judged);
    stats
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kite_with_a_flat_corner_is_split_and_a_square_is_kept() {
        let mut nodes = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, -0.05),
            DVec2::new(2.0, 0.0),
            DVec2::new(1.0, 1.2),
            DVec2::new(0.0, 2.0),
            DVec2::new(2.0, 2.0),
        ];
        // Quad 0-1-2-3 has a 174 degree corner at node 1.
        let mut el = vec![[0, 1, 2, 3]];
        let s = split_failing_quads(&mut nodes, &mut el, 6, 1.2, &mut Judgements::new(1.2));
        assert_eq!((s.split, s.pairs), (1, 0));
        assert_eq!(el.len(), 2);
        assert!(el.iter().all(|e| e[3] == NO_NODE));
        let mut sq = vec![[0, 2, 5, 4]];
        assert_eq!(
            split_failing_quads(&mut nodes, &mut sq, 6, 1.5, &mut Judgements::new(1.5)),
            GateStats::default()
        );
    }
}
