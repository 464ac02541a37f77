//! Which min_length failures (eq. 17, L < 0.5 Eg) the loops force. A loop segment shorter
//! than Eg / sqrt(2) cannot carry a passing element of sound shape: the best quad on a
//! side s within max_edge is about an s x s square, whose L is s / sqrt(2). An element on
//! such a segment fails because the frozen input says so; any other failure is the
//! mesher's own and counts as avoidable, except one more case the loops force: an element
//! with a side shorter than Eg / sqrt(2) joining two loop nodes that are not neighbours on
//! a loop (a chord across a part of the face that narrow, such as a strip 0.1 Eg wide
//! between the outer loop and a hole). No free node can widen such an element, and any
//! element across that part is at most as wide; these are counted apart as `narrow`.

use super::shape::min_length;
use super::{corners, Element};
use glam::DVec2;

/// min_length failures of a mesh, split by cause.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MinLengthFailures {
    /// Elements with L below 0.5 Eg.
    pub failed: usize,
    /// Of those, elements with a side on a loop segment shorter than Eg / sqrt(2).
    pub forced: usize,
    /// Of the others, elements with a side shorter than Eg / sqrt(2) between two loop
    /// nodes that is no loop segment: the face is that narrow there.
    pub narrow: usize,
}

impl MinLengthFailures {
    /// Failures the mesher could have avoided.
    pub fn avoidable(&self) -> usize {
        self.failed - self.forced - self.narrow
    }
}

/// Loop segments shorter than Eg / sqrt(2), as sorted node pairs (smaller id first). Loop
/// nodes are numbered loop after loop from 0, with `loop_sizes` nodes each.
pub fn short_loop_segments(nodes: &[DVec2], loop_sizes: &[usize], eg: f64) -> Vec<(u32, u32)> {
    let limit = eg * std::f64::consts::FRAC_1_SQRT_2;
    let mut out = Vec::new();
    let mut first = 0usize;
    for &n in loop_sizes {
        for i in 0..n {
            let (a, b) = (first + i, first + (i + 1) % n);
            if nodes[a].distance(nodes[b]) < limit {
                out.push(((a.min(b)) as u32, (a.max(b)) as u32));
            }
        }
        first += n;
    }
    out.sort_unstable();
    out
}

/// Counts the min_length failures of `elements`, those forced by a short loop segment, and
/// those across a narrow part of the face. Nodes below `loop_nodes` are the loop nodes.
pub fn min_length_failures(
    nodes: &[DVec2],
    elements: &[Element],
    short: &[(u32, u32)],
    loop_nodes: usize,
    eg: f64,
) -> MinLengthFailures {
    let mut f = MinLengthFailures::default();
    let mut pts = Vec::with_capacity(4);
    for e in elements {
        let c = corners(e);
        pts.clear();
        pts.extend(c.iter().map(|&k| nodes[k as usize]));
        if min_length(&pts) >= super::limits::MIN_LENGTH_FACTOR * eg {
            continue;
        }
        f.failed += 1;
        let on_short = (0..c.len()).any(|k| {
            let (a, b) = (c[k], c[(k + 1) % c.len()]);
            short.binary_search(&(a.min(b), a.max(b))).is_ok()
        });
        if on_short {
            f.forced += 1;
            continue;
        }
        let narrow = (0..c.len()).any(|k| {
            let (a, b) = (c[k] as usize, c[(k + 1) % c.len()] as usize);
            a < loop_nodes
                && b < loop_nodes
                && nodes[a].distance(nodes[b]) < eg * std::f64::consts::FRAC_1_SQRT_2
        });
        if narrow {
            f.narrow += 1;
        }
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::NO_NODE;

    #[test]
    fn a_failure_on_a_short_loop_segment_is_forced_and_another_is_not() {
        // A loop of 4 nodes with one short side (0-1, 0.4 long at Eg 1), and a free node.
        let nodes = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(0.4, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(1.0, 0.3),
        ];
        let short = short_loop_segments(&nodes[..4], &[4], 1.0);
        assert_eq!(short, vec![(0, 1)]);
        let elements = vec![
            // Thin triangle on the short segment: forced.
            [0, 1, 4, NO_NODE],
            // Sliver between node 1, the free node and node 2: fails, not forced.
            [1, 4, 2, NO_NODE],
            // A sound triangle: passes.
            [0, 2, 3, NO_NODE],
        ];
        let f = min_length_failures(&nodes, &elements, &short, 4, 1.0);
        assert_eq!(
            f,
            MinLengthFailures {
                failed: 2,
                forced: 1,
                narrow: 0
            }
        );
        assert_eq!(f.avoidable(), 1);
    }

    #[test]
    fn a_failure_across_a_narrow_strip_is_narrow() {
        // A strip 0.2 wide at Eg 1: its quad's short sides 1-2 and 3-0 join loop nodes
        // but are no loop segments (none given as short), so they are chords across it.
        let nodes = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(3.0, 0.0),
            DVec2::new(3.0, 0.2),
            DVec2::new(0.0, 0.2),
            DVec2::new(1.5, 0.1),
        ];
        let f = min_length_failures(&nodes, &[[0, 1, 2, 3]], &[], 4, 1.0);
        assert_eq!((f.failed, f.forced, f.narrow, f.avoidable()), (1, 0, 1, 0));
        // A thin triangle on the free node 4 is the mesher's own failure.
        let g = min_length_failures(&nodes, &[[0, 1, 4, NO_NODE]], &[], 4, 1.0);
        assert_eq!((g.failed, g.narrow, g.avoidable()), (1, 0, 1));
    }
}
