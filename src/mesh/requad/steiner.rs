//! Triangle pairs re-split round one new node. The polygon of two triangles and the k
//! quads between them has 4 + 2k corners; [`super::quadrangulate`] fills it with k + 1
//! quads by its diagonals alone, which in a narrow or bent section often leaves no split
//! within the angle limits. With one new free node inside, spokes to four corners with an
//! even number of polygon sides between consecutive spokes, it takes k + 2 quads (as many
//! elements as before, two triangles fewer), the new node regular (valence 4); the node
//! search of [`super::resplit`] then moves it and the polygon's free nodes, and the split
//! is kept on the same terms as any re-split of the pass over the limit (no failure group
//! of the touched elements worse, no more avoidable min_length failures, every quad
//! convex; irregular nodes and the condition number unguarded). The mesher runs it last
//! in each meshing, on a face still above 5 % triangles ([`super::super::mesh_domain`]),
//! so a row variant ([`super::super::variants`]) competes with its result.
//!
//! Measured over the example faces (examples/mesh_faces, irregular_faces): only
//! nx_piattello_face36 changes, its 0.9 row variant paired round a new node and then kept,
//! 25 -> 26 elements, 5 -> 3 triangles (the two left sit in one-segment notches of the
//! outer loop), max_edge 2 -> 0 and angle 5 -> 3 failures, condition number 0.304 ->
//! 0.402, irregular interior nodes 66.7 -> 50 %; pipeline_faces the same (no variants
//! there, and the first meshing's pairs find no split). On caxif_pm2_rotor_face287 and
//! face301 no split passes: the section is so fine that one element more per pair fails
//! min_length ([1, 0, 0, 2] -> [4, 0, 0, 5] in min_length, max_edge, angle, any on
//! face287's best tries), one fewer (the star of a free corner taken in, that node gone)
//! fails max_edge, and the splits by diagonals fail the angles. Cost: callgrind on
//! examples/mesh_faces, quick profile, 2 485.1 M -> 2 506.8 M instructions (+0.9 %;
//! release 2 380.7 M -> 2 401.9 M), on the six meshings that end above the limit.
//!
//! On a face within 5 % but above the triangle target (0.5 %) it runs too, on paths of up
//! to five quads, free nodes kept as regular as on [`Pass::AboveTarget`] (session 13):
//! caxif_pm2_rotor_face128 6 -> 4 triangles of 128 -> 127 (min_length 31 -> 30, irregular
//! interior nodes 50.0 -> 48.7 %, condition number 0.359 -> 0.356), through the pipeline
//! exhaust_face5 4 -> 2 of 630 -> 629 (condition number 0.778 -> 0.779); every other line
//! of mesh_faces, irregular_faces and pipeline_faces the same. Paths of up to three or four
//! quads pair nothing there. Quick-profile callgrind of examples/mesh_faces 2 365.8 M ->
//! 2 375.5 M (+0.4 %: the pass costs 35 M on the 12 meshings it runs in, and the far pass
//! after it has two triangles fewer to pair on face128).

use super::{
    apply, compact, is_triangle, more_irregular, paths_from, quadrangulate, resplit, start,
    union_boundary, Judgements, Pass, Stamps,
};
use crate::mesh::shape::{exactly_convex, score};
use crate::mesh::Element;
use glam::DVec2;

/// Most polygon corners tried over the limit (paths of up to three quads): 12 or 14
/// paired nothing more there over the example faces, for 16 M and 73 M more instructions.
const MAX_CORNERS: usize = 10;

/// Most polygon corners tried on a face within the limit but above the target (paths of
/// up to five quads): 10 and 12 pair nothing there over the example faces.
const MAX_CORNERS_ABOVE_TARGET: usize = 14;

/// Most polygon sides between two consecutive spokes: two make one quad with the new
/// node, four a hexagon that [`quadrangulate`] splits.
const MAX_GAP: usize = 4;

/// Spoke sets of a path searched, the best placed first ([`place`]): searching every one
/// found the same pair for 30 M more instructions; two found a split failing one angle
/// more on nx_piattello_face36.
const MAX_TRIES: usize = 3;

/// The spoke sets of a polygon of `n` corners: four corners, every cyclic gap even and
/// within 2..=[`MAX_GAP`], in lexicographic order.
fn spoke_sets(n: usize) -> Vec<[usize; 4]> {
    let ok = |g: usize| g % 2 == 0 && (2..=MAX_GAP).contains(&g);
    let mut sets = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            for c in b + 1..n {
                for d in c + 1..n {
                    if ok(b - a) && ok(c - b) && ok(d - c) && ok(n + a - d) {
                        sets.push([a, b, c, d]);
                    }
                }
            }
        }
    }
    sets
}

/// The quads of `poly` round node `c` with spokes to the corners `spokes`; `None` if a
/// hexagon between two spokes has no split.
fn star_quads(
    nodes: &[DVec2],
    poly: &[u32],
    spokes: &[usize; 4],
    c: u32,
    memo: &mut Judgements,
) -> Option<Vec<Element>> {
    let n = poly.len();
    let mut quads = Vec::with_capacity(n / 2);
    for k in 0..4 {
        let (a, b) = (spokes[k], spokes[(k + 1) % 4]);
        let gap = (b + n - a) % n;
        // The sub-polygon c, poly[a], ..., poly[b]: counter-clockwise as `poly` is, with c
        // inside.
        let sub: Vec<u32> = std::iter::once(c)
            .chain((0..=gap).map(|i| poly[(a + i) % n]))
            .collect();
        if sub.len() == 4 {
            quads.push([sub[0], sub[1], sub[2], sub[3]]);
        } else {
            quads.extend(quadrangulate(nodes, &sub, memo, true)?);
        }
    }
    Some(quads)
}

/// Puts the new node `c` (the last of `nodes`) where its star by [`star_quads`] is
/// convex with the better worst score, of two candidate places: where the lines between
/// opposite spokes' corners cross (four quads meeting square-ish), and the spokes' mean. Returns that star's worst score
/// at the new node and its quads; `None` if no candidate makes every quad at the new node
/// convex.
fn place(
    nodes: &mut [DVec2],
    poly: &[u32],
    spokes: &[usize; 4],
    c: u32,
    eg: f64,
    memo: &mut Judgements,
) -> Option<(f64, Vec<Element>)> {
    let at = |i: usize| nodes[poly[spokes[i]] as usize];
    let (a, b, p, q) = (at(0), at(2), at(1), at(3));
    let mean = (a + b + p + q) / 4.0;
    // Lines a + s (b - a) and p + t (q - p).
    let (d, e) = (b - a, q - p);
    let den = d.perp_dot(e);
    let cross = (den.abs() > 1e-12 * d.length_squared().max(e.length_squared()))
        .then(|| a + d * ((p - a).perp_dot(e) / den))
        .filter(|x| x.is_finite());
    let candidates = [cross.unwrap_or(mean), mean];
    let mut best: Option<(f64, DVec2, Vec<Element>)> = None;
    for x in candidates {
        nodes[c as usize] = x;
        let Some(quads) = star_quads(nodes, poly, spokes, c, memo) else {
            continue;
        };
        let mut worst = f64::INFINITY;
        let mut convex = true;
        for qd in quads.iter().filter(|qd| qd.contains(&c)) {
            convex &= exactly_convex(nodes, qd);
            worst = worst.min(score(&qd.map(|k| nodes[k as usize]), eg));
        }
        if convex && best.as_ref().is_none_or(|b| worst > b.0) {
            best = Some((worst, x, quads));
        }
    }
    let (worst, x, quads) = best?;
    nodes[c as usize] = x;
    Some((worst, quads))
}

/// Removes triangle pairs of a face over the 5 % limit by re-splits round a new node
/// (module doc), on the guards of [`Pass::NewNode`]. Nodes below `frozen` never move;
/// new nodes are appended. Returns the pairs removed (each two triangles fewer).
pub fn remove_pairs_round_new_node(
    nodes: &mut Vec<DVec2>,
    elements: &mut Vec<Element>,
    frozen: usize,
    eg: f64,
    memo: &mut Judgements,
) -> usize {
    round_new_node(nodes, elements, frozen, eg, memo, Pass::NewNode)
}

/// [`remove_pairs_round_new_node`] for a face within the 5 % limit but above the triangle
/// target, on the guards of [`Pass::NewNodeAboveTarget`]: no free node becomes irregular
/// (module doc for what it measured).
pub fn remove_pairs_round_new_node_above_target(
    nodes: &mut Vec<DVec2>,
    elements: &mut Vec<Element>,
    frozen: usize,
    eg: f64,
    memo: &mut Judgements,
) -> usize {
    round_new_node(nodes, elements, frozen, eg, memo, Pass::NewNodeAboveTarget)
}

fn round_new_node(
    nodes: &mut Vec<DVec2>,
    elements: &mut Vec<Element>,
    frozen: usize,
    eg: f64,
    memo: &mut Judgements,
    pass: Pass,
) -> usize {
    let Some((mut inc, mut dead)) = start(nodes, elements, eg, memo) else {
        return 0;
    };
    let tris: Vec<u32> = (0..elements.len() as u32)
        .filter(|&i| is_triangle(&elements[i as usize]))
        .collect();
    let mut stamps = Stamps::new(elements.len());
    let mut removed = 0;
    for &t in &tris {
        if dead[t as usize] || !is_triangle(&elements[t as usize]) {
            continue;
        }
        let max_corners = if pass == Pass::NewNode {
            MAX_CORNERS
        } else {
            MAX_CORNERS_ABOVE_TARGET
        };
        let most_quads = (max_corners - 4) / 2;
        'paths: for path in paths_from(
            t,
            elements,
            &dead,
            &inc,
            &mut stamps,
            false,
            (1, most_quads),
        ) {
            let Some(poly) = union_boundary(elements, &path) else {
                continue;
            };
            let c = nodes.len() as u32;
            nodes.push(DVec2::ZERO);
            // Every spoke set placed, the best few by their worst score at the new node
            // searched (ties in spoke order).
            let mut tries: Vec<(f64, DVec2, Vec<Element>)> = spoke_sets(poly.len())
                .iter()
                .filter_map(|spokes| {
                    let (worst, quads) = place(nodes, &poly, spokes, c, eg, memo)?;
                    Some((worst, nodes[c as usize], quads))
                })
                .collect();
            tries.sort_by(|x, y| y.0.total_cmp(&x.0));
            for (_, at, quads) in tries.into_iter().take(MAX_TRIES) {
                if pass.keeps_regular()
                    && more_irregular(elements, &dead, &inc, &path, &poly, &quads, frozen)
                {
                    continue;
                }
                nodes[c as usize] = at;
                let r = resplit(
                    nodes,
                    elements,
                    &dead,
                    &inc,
                    &path,
                    &poly,
                    &quads,
                    (frozen, eg),
                    true,
                    pass,
                    memo,
                    Some(c),
                );
                if let Some(r) = r {
                    apply(nodes, elements, &mut dead, &mut inc, &path, r);
                    removed += 1;
                    break 'paths;
                }
            }
            nodes.pop();
        }
    }
    compact(elements, &dead);
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles and two quads filling an octagon, all its nodes frozen: no split by
    /// diagonals passes, four kites round a new centre node do.
    #[test]
    fn an_octagon_pair_takes_a_new_centre_node() {
        let mut nodes: Vec<DVec2> = (0..8)
            .map(|k| {
                let a = std::f64::consts::FRAC_PI_4 * k as f64;
                DVec2::new(a.cos(), a.sin())
            })
            .collect();
        let none = crate::mesh::NO_NODE;
        let mut elements = vec![[0, 1, 2, none], [0, 2, 3, 7], [3, 4, 6, 7], [4, 5, 6, none]];
        let eg = 0.9;
        let pairs =
            remove_pairs_round_new_node(&mut nodes, &mut elements, 8, eg, &mut Judgements::new(eg));
        assert_eq!(pairs, 1);
        assert_eq!(nodes.len(), 9);
        assert!(nodes[8].length() < 1e-9, "centre at {}", nodes[8]);
        assert_eq!(elements.len(), 4);
        for e in &elements {
            assert!(!is_triangle(e) && e.contains(&8) && exactly_convex(&nodes, e));
        }
        // Loop nodes unmoved.
        assert!((nodes[3] - DVec2::new(-1.0, 1.0).normalize()).length() < 1e-15);
    }

    #[test]
    fn spoke_sets_have_even_gaps() {
        assert_eq!(spoke_sets(8), vec![[0, 2, 4, 6], [1, 3, 5, 7]]);
        assert!(spoke_sets(12)
            .iter()
            .all(|s| s.windows(2).all(|w| (w[1] - w[0]) % 2 == 0)));
        assert!(spoke_sets(6).is_empty());
    }
}
