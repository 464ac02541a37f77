//! Shear relaxation: the regular part of the mesh relaxed as a whole, so that a shear the
//! lattice takes between two holes or a hole and a loop is spread over many columns of
//! quads instead of bending one band of them.
//!
//! Why a global step: where a lattice line meets a paved row out of step, smoothing
//! settles the mismatch into one band of parallelograms a few degrees past eq. 18's
//! 10-degree tolerance (M_ang), along a whole row or column. Every node of such a band is
//! at its star's best position for moves of its own: moving one node of a straight slanted
//! line bends it, one side steeper, the other flatter, which is worse by any sum of squared
//! corner deviations, so the node-wise searches ([`super::smooth`], [`super::orthogonal`])
//! leave it. Only moving the band's lines together helps, and Laplacian sweeps over the
//! nodes whose stars are four quads do that: on a regular grid they converge to the
//! harmonic map, whose shear is spread evenly between the fixed nodes.
//!
//! The sweeps move every regular free node, including where the mesh was fine (near curved
//! loops, the Laplacian pulls rows off their offsets); so each node then keeps its relaxed
//! position only if its star is better there than at its old one (more elements within 10
//! degrees of ideal, or as many and a smaller sum of squared deviations), and only if no
//! element of the star is worse than before the pass in any Table I criterion it fails or
//! M_s (orthogonal's `badness`). An element the result still leaves not strictly convex
//! (exact predicate) or worse in a criterion has its moved corners pinned at their old
//! positions, and the relaxation runs once more from the start round the pins, so that the
//! rest of a band bends round them; whatever the second relaxation still leaves so goes
//! back, corner by corner, until none does (the mesh before the pass passes that check, so
//! this ends).
//!
//! Why the pins: taking the corners of one failing element back leaves its neighbours'
//! corners relaxed against old ones, which makes them fail in turn, and the take-back ran
//! along a whole band. On sw_sheet_assy_face1628 the band along the left loop (rows out of
//! step with the loop's nodes by about 0.6 Eg) was undone that way from a dozen elements
//! near the hole that the relaxation took below min_length; pinned, the band stays spread.
//! Measured over the example faces (mesh_faces, irregular_faces, pipeline_faces against
//! the pass without pins): condition number face1628 0.947 -> 0.954, face1589 0.921 ->
//! 0.925, exhaust_face5 0.784 -> 0.788 (through the pipeline face1628 and face1589 the
//! same gains, exhaust_face5 0.778 unchanged), no triangle, failure or irregular count
//! changed on any face (e_panel and caxif_as1_plate_face1 meshes differ with the same
//! figures); +2.1 % mesher instructions (quick profile, 2 485 -> 2 538 M over the faces;
//! release 2 381 -> 2 435 M, +2.3 %).
//!
//! [`relax_shear_and_square`] runs it after the orthogonality pass, squares the result
//! again and keeps it only where the face gains. Measured over the example faces with the
//! mesher bench's setup: condition number (eq. 18) higher on 15 faces and lower on none
//! (sw_sheet_assy_face1589 0.895 -> 0.921, face1599 0.819 -> 0.855, face1628 0.929 ->
//! 0.947, exhaust_face5 0.748 -> 0.784, d_irregular 0.791 -> 0.821, a_flange 0.903 ->
//! 0.926, e_panel 0.929 -> 0.940), M_ang the term that moves (face1628 0.794 -> 0.849,
//! a_flange 0.729 -> 0.789); triangles and every failure count the same or lower on every
//! face (rotor_face143 one min_length and one angle failure fewer); through the pipeline
//! higher on 14 faces (e_panel 0.875 -> 0.888), no failure count higher. Cost: about 12 %
//! more mesher instructions over the faces, half of it the second orthogonality pass.
//! Tried: before the orthogonality pass (e_panel 5 more skew and taper failures at the
//! end, that pass having less to mend; nx_piattello_face36 0.304 -> 0.231), after it
//! without squaring again (lower on 9 faces), squaring again without the face-level check
//! (nx_piattello_face11 7 -> 9 triangles, lower on it and on sw_sheet_assy_face37).
//! Tried with the pins: the keep rule taking a tie in near-square count for the relaxed
//! position (face1628 0.955, face1589 0.930, but a_flange 0.926 -> 0.919), or only when
//! both stars are all within it (a_flange 0.922, exhaust_face5 0.787); pinning the
//! nodes the choice takes back too (lower on face1589 0.925 -> 0.909, e_panel one failure
//! more); the whole pass twice (face1628 0.962, higher on 9 faces, none lower, but +11 %
//! instructions), twice without the second squaring (face1628 0.961 and nothing else,
//! for a second relaxation's cost).

use super::orthogonal::{badness, deviation, no_worse, worst_at, Measured, CRITERIA};
use super::shape::exactly_convex;
use super::smooth::Incidence;
use super::{corner_points, corners, Element};
use glam::DVec2;

/// Gauss-Seidel sweeps and over-relaxation factor: fifteen sweeps at 1.7 spread the bands
/// of the example faces as far as a hundred plain ones (M_ang within 0.001).
const SWEEPS: usize = 15;
const OMEGA: f64 = 1.7;

/// Relaxations: after one, the moved corners of every element it leaves not convex or
/// worse in a criterion are pinned at their old positions and the relaxation runs again
/// round them; after the last, such elements go back corner by corner. Two: over the
/// example faces a third relaxation never found an element to pin (every mesh the same
/// with two, three, four or eight).
const RELAX_ROUNDS: usize = 2;

/// Rounds of the node-by-node choice between relaxed and old position: a node taken back
/// changes its neighbours' stars, which a further round judges again.
const CHOICE_ROUNDS: usize = 4;

/// M_ang's tolerance (eq. 18), as [`deviation`]'s worst-corner measure.
const NEAR_IDEAL_DEG: f64 = 10.0;

/// What the pass did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ShearStats {
    /// Free nodes whose stars are four quads (the ones the sweeps move).
    pub regular: usize,
    /// Of those, the nodes left at their relaxed position.
    pub moved: usize,
    /// Whether [`relax_shear_and_square`] kept the result.
    pub kept: bool,
}

/// Whether the star's standing (elements within M_ang's tolerance, more is better, then
/// the sum of squared corner deviations, less is better) is not [`better`] than `h`, or
/// an element of it is not convex by a clear margin. Stops as soon as the elements left
/// cannot bring the count up to `h`'s: then the answer is yes whatever they are (a lower
/// count is not better, an element not convex says yes too), and the sum, when it is
/// needed, is the same sum in the same order.
fn not_better(nodes: &[DVec2], elements: &[Element], star: &[u32], h: (usize, f64)) -> bool {
    let near = worst_at(NEAR_IDEAL_DEG);
    let (mut count, mut sum) = (0, 0.0);
    for (i, &ei) in star.iter().enumerate() {
        if count + (star.len() - i) < h.0 {
            return true;
        }
        let (buf, n) = corner_points(nodes, &elements[ei as usize]);
        let Some((worst, s)) = deviation(&buf[..n]) else {
            return true;
        };
        count += (worst <= near) as usize;
        sum += s;
    }
    !better((count, sum), h)
}

fn better(a: (usize, f64), b: (usize, f64)) -> bool {
    a.0 > b.0 || (a.0 == b.0 && a.1 < b.1)
}

/// The standing of elements `els` for [`relax_shear_and_square`]: how many fail a Table I
/// criterion or are not convex by a clear margin, are within M_ang's tolerance, count
/// toward M_s.
/// `base`, where given, holds every element's [`badness`] at `nodes`; `measured`, where
/// given, what the orthogonality pass measured at `nodes` (its deviations and criteria
/// are those measuring gives there, bit for bit).
fn counts(
    nodes: &[DVec2],
    elements: &[Element],
    els: &[usize],
    eg: f64,
    base: Option<&[[f64; CRITERIA]]>,
    measured: Option<&Measured>,
) -> (usize, usize, usize) {
    let near = worst_at(NEAR_IDEAL_DEG);
    let (mut fails, mut square, mut sized) = (0, 0, 0);
    for &ei in els {
        let (buf, n) = corner_points(nodes, &elements[ei]);
        let p = &buf[..n];
        let dev = measured
            .and_then(|m| m.deviation(ei))
            .unwrap_or_else(|| deviation(p));
        let Some((worst, _)) = dev else {
            fails += 1;
            continue;
        };
        let b = match (base, measured.and_then(|m| m.badness(ei))) {
            (Some(base), _) => base[ei],
            (None, Some(b)) => b,
            (None, None) => badness(p, eg),
        };
        fails += b[..CRITERIA - 1].iter().any(|&x| x > 0.0) as usize;
        square += (worst <= near) as usize;
        sized += (b[CRITERIA - 1] <= 0.0) as usize;
    }
    (fails, square, sized)
}

/// [`relax_shear`], then the orthogonality pass again on the free nodes; the result is
/// kept only if the face has more elements within M_ang's tolerance, no more failing a
/// Table I criterion and no fewer counting toward M_s, else every node goes back. Run
/// after the orthogonality pass: before it, the relaxed start left that pass fewer skew
/// and taper failures to mend (e_panel 5 more failing elements at the end), and without
/// the second pass the relaxation undoes some of the first's squaring.
pub fn relax_shear_and_square(
    nodes: &mut [DVec2],
    elements: &[Element],
    frozen: usize,
    eg: f64,
) -> ShearStats {
    let start = nodes.to_vec();
    let (mut stats, base) = relax_shear_measured(nodes, elements, frozen, eg);
    if stats.moved == 0 {
        return stats;
    }
    // Squared again where the relaxation moved a node: every node of an element with a
    // moved corner (the rest is where the first pass left it).
    let mut active = vec![false; nodes.len()];
    for e in elements {
        let c = corners(e);
        if c.iter().any(|&k| nodes[k as usize] != start[k as usize]) {
            for &k in c {
                active[k as usize] = true;
            }
        }
    }
    let (_, measured) =
        super::orthogonal::orthogonalize_measured(nodes, elements, frozen..nodes.len(), eg, active);
    // The face's counts change only on elements with a moved corner.
    let changed: Vec<usize> = (0..elements.len())
        .filter(|&ei| {
            corners(&elements[ei])
                .iter()
                .any(|&k| nodes[k as usize] != start[k as usize])
        })
        .collect();
    // At the start the relaxation measured every element's criteria (`base`): the same
    // function of the same points, so the same values.
    let (fails, square, sized) = counts(&start, elements, &changed, eg, Some(&base), None);
    // What the orthogonality pass measured where it left the nodes: most of the changed
    // elements' deviations and the criteria of the stars it searched (lbracket_face1: the
    // two counts were a tenth of the pass's instructions).
    let (f, q, z) = counts(nodes, elements, &changed, eg, None, Some(&measured));
    if q > square && f <= fails && z >= sized {
        stats.kept = true;
    } else {
        nodes.copy_from_slice(&start);
    }
    stats
}

/// Relaxes the free nodes (index `frozen` and up) whose stars are four quads, as the
/// module doc says; every other node stays bit for bit.
pub fn relax_shear(
    nodes: &mut [DVec2],
    elements: &[Element],
    frozen: usize,
    eg: f64,
) -> ShearStats {
    relax_shear_measured(nodes, elements, frozen, eg).0
}

/// [`relax_shear`], and every element's [`badness`] at the positions it started from
/// (empty if it moved nothing).
fn relax_shear_measured(
    nodes: &mut [DVec2],
    elements: &[Element],
    frozen: usize,
    eg: f64,
) -> (ShearStats, Vec<[f64; CRITERIA]>) {
    let inc = Incidence::new(nodes.len(), elements);
    // Each regular node with its four edge neighbours.
    let mut regular: Vec<(u32, [u32; 4])> = Vec::new();
    for v in frozen..nodes.len() {
        let star = inc.of(v);
        if star.len() != 4
            || star
                .iter()
                .any(|&ei| corners(&elements[ei as usize]).len() != 4)
        {
            continue;
        }
        // The edge neighbours, in an array rather than a list per node (no allocation):
        // sorted, and kept if there are four different ones.
        let mut nb = [0u32; 8];
        for (j, &ei) in star.iter().enumerate() {
            let e = &elements[ei as usize];
            let k = e
                .iter()
                .position(|&c| c as usize == v)
                .expect("star element holds its node");
            nb[2 * j] = e[(k + 1) % 4];
            nb[2 * j + 1] = e[(k + 3) % 4];
        }
        nb.sort_unstable();
        let mut distinct = [0u32; 4];
        let mut count = 0;
        for (i, &k) in nb.iter().enumerate() {
            if i == 0 || k != nb[i - 1] {
                if count < 4 {
                    distinct[count] = k;
                }
                count += 1;
            }
        }
        if count == 4 {
            regular.push((v as u32, distinct));
        }
    }
    let mut stats = ShearStats {
        regular: regular.len(),
        ..ShearStats::default()
    };
    if regular.is_empty() {
        return (stats, Vec::new());
    }
    let old: Vec<DVec2> = nodes.to_vec();
    let base: Vec<[f64; CRITERIA]> = elements
        .iter()
        .map(|e| {
            let (buf, n) = corner_points(&old, e);
            badness(&buf[..n], eg)
        })
        .collect();

    // Nodes held at their old positions in the next relaxation.
    let mut pinned = vec![false; nodes.len()];
    for round in 0..RELAX_ROUNDS {
        nodes.copy_from_slice(&old);
        sweep(nodes, &regular, &pinned);
        // What the choice measures at the positions it leaves, the check after it reuses.
        let mut current = Current::new(elements.len());
        choose(
            nodes,
            elements,
            &inc,
            &regular,
            &old,
            &base,
            eg,
            &mut current,
        );
        let failing = failing_corners(nodes, elements, &old, &base, eg, &mut current);
        if failing.is_empty() {
            break;
        }
        if round + 1 == RELAX_ROUNDS {
            take_back(nodes, elements, &inc, &old, &base, eg, &mut current);
            break;
        }
        for k in failing {
            pinned[k] = true;
        }
    }
    stats.moved = regular
        .iter()
        .filter(|&&(v, _)| nodes[v as usize] != old[v as usize])
        .count();
    (stats, base)
}

/// SOR sweeps over the regular nodes not pinned, from where they are.
fn sweep(nodes: &mut [DVec2], regular: &[(u32, [u32; 4])], pinned: &[bool]) {
    for _ in 0..SWEEPS {
        for &(v, nb) in regular {
            if pinned[v as usize] {
                continue;
            }
            let mean = nb.iter().map(|&k| nodes[k as usize]).sum::<DVec2>() * 0.25;
            let p = nodes[v as usize];
            nodes[v as usize] = p + OMEGA * (mean - p);
        }
    }
}

/// What one relaxation's choice and checks ([`choose`], [`failing_corners`],
/// [`take_back`]) measured of each element at the current positions: its deviation
/// ([`deviation`]), criteria ([`badness`]) and whether it is acceptable. An element is in
/// the stars of up to four regular nodes, and between two take-backs its corners stay where
/// they are, so it is measured once rather than once per star and once more per check (the
/// same function of the same points, so the same values bit for bit). A take-back forgets
/// the elements of the node's star. Why: on sw_sheet_assy_face1628 the choice's star
/// standings and guards were about 8 % of the mesher's instructions, most of it measuring
/// elements again at unchanged positions; measured once, the mesher's instructions over the
/// example faces fall 1.8 % (release callgrind of examples/mesh_faces, 2 295.6 -> 2 254.7 M;
/// caxif_as1_plate_face1 -4.3 %, face1628 -4.1 %, face1589 -3.2 %), every mesh the same.
struct Current {
    dev: Vec<Option<Option<(f64, f64)>>>,
    bad: Vec<Option<[f64; CRITERIA]>>,
    /// [`Current::acceptable`]'s answer.
    ok: Vec<Option<bool>>,
}

impl Current {
    fn new(n_elements: usize) -> Current {
        Current {
            dev: vec![None; n_elements],
            bad: vec![None; n_elements],
            ok: vec![None; n_elements],
        }
    }

    /// The corners of `star`'s elements moved: measure them again when asked.
    fn forget(&mut self, star: &[u32]) {
        for &ei in star {
            self.dev[ei as usize] = None;
            self.bad[ei as usize] = None;
            self.ok[ei as usize] = None;
        }
    }

    /// The criteria of element `ei` at the current positions.
    fn badness(
        &mut self,
        nodes: &[DVec2],
        elements: &[Element],
        ei: usize,
        eg: f64,
    ) -> &[f64; CRITERIA] {
        self.bad[ei].get_or_insert_with(|| {
            let (buf, n) = corner_points(nodes, &elements[ei]);
            badness(&buf[..n], eg)
        })
    }

    /// Whether element `ei`, which has a moved corner, is strictly convex (exact predicate)
    /// and no worse than `base` in a criterion it fails, at the current positions.
    fn acceptable(
        &mut self,
        nodes: &[DVec2],
        elements: &[Element],
        ei: usize,
        base: &[[f64; CRITERIA]],
        eg: f64,
    ) -> bool {
        if let Some(ok) = self.ok[ei] {
            return ok;
        }
        let ok = exactly_convex(nodes, corners(&elements[ei]))
            && no_worse(self.badness(nodes, elements, ei, eg), &base[ei]);
        self.ok[ei] = Some(ok);
        ok
    }

    /// [`standing`] of `star` at the current positions.
    fn standing(
        &mut self,
        nodes: &[DVec2],
        elements: &[Element],
        star: &[u32],
    ) -> Option<(usize, f64)> {
        let near = worst_at(NEAR_IDEAL_DEG);
        let (mut count, mut sum) = (0, 0.0);
        for &ei in star {
            let d = *self.dev[ei as usize].get_or_insert_with(|| {
                let (buf, n) = corner_points(nodes, &elements[ei as usize]);
                deviation(&buf[..n])
            });
            let (worst, s) = d?;
            count += (worst <= near) as usize;
            sum += s;
        }
        Some((count, sum))
    }

    /// Whether no element of `star` is worse than `base` in a criterion it fails, at the
    /// current positions.
    fn guarded(
        &mut self,
        nodes: &[DVec2],
        elements: &[Element],
        star: &[u32],
        base: &[[f64; CRITERIA]],
        eg: f64,
    ) -> bool {
        star.iter().all(|&ei| {
            let ei = ei as usize;
            no_worse(self.badness(nodes, elements, ei, eg), &base[ei])
        })
    }
}

/// The node-by-node choice between relaxed and `old` position (the module doc's keep
/// rule), in rounds: a node is judged again only after a neighbour went back (its star
/// changed).
#[allow(clippy::too_many_arguments)]
fn choose(
    nodes: &mut [DVec2],
    elements: &[Element],
    inc: &Incidence,
    regular: &[(u32, [u32; 4])],
    old: &[DVec2],
    base: &[[f64; CRITERIA]],
    eg: f64,
    current: &mut Current,
) {
    let mut open = vec![true; nodes.len()];
    let mut open_next = vec![false; nodes.len()];
    for _ in 0..CHOICE_ROUNDS {
        let mut changed = false;
        for &(v, nb) in regular {
            let v = v as usize;
            let relaxed = nodes[v];
            if relaxed == old[v] || !open[v] {
                continue;
            }
            let star = inc.of(v);
            // The criteria only for a position the angles would keep: taking a node back
            // is always safe (the caller's last check mends what it leaves).
            // A relaxed star that is not convex by a clear margin is refused whatever the
            // old one's standing, so that is measured only for one that is.
            let here = current.standing(nodes, elements, star);
            nodes[v] = old[v];
            let keep = here.is_some_and(|h| not_better(nodes, elements, star, h)) && {
                nodes[v] = relaxed;
                current.guarded(nodes, elements, star, base, eg)
            };
            if !keep {
                nodes[v] = old[v];
                current.forget(star);
                changed = true;
                for k in nb {
                    open_next[k as usize] = true;
                }
            }
        }
        if !changed {
            break;
        }
        std::mem::swap(&mut open, &mut open_next);
        open_next.iter_mut().for_each(|o| *o = false);
    }
}

/// The moved corners of the elements not [`Current::acceptable`], each once, in node order.
fn failing_corners(
    nodes: &[DVec2],
    elements: &[Element],
    old: &[DVec2],
    base: &[[f64; CRITERIA]],
    eg: f64,
    current: &mut Current,
) -> Vec<usize> {
    let mut out = Vec::new();
    for (ei, e) in elements.iter().enumerate() {
        let c = corners(e);
        if c.iter().all(|&k| nodes[k as usize] == old[k as usize])
            || current.acceptable(nodes, elements, ei, base, eg)
        {
            continue;
        }
        out.extend(
            c.iter()
                .map(|&k| k as usize)
                .filter(|&k| nodes[k] != old[k]),
        );
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// Every element not [`Current::acceptable`] goes back, corner by corner, until none is;
/// after the first sweep only elements next to a node taken back are judged again. The mesh
/// at `old` passes, so this ends.
fn take_back(
    nodes: &mut [DVec2],
    elements: &[Element],
    inc: &Incidence,
    old: &[DVec2],
    base: &[[f64; CRITERIA]],
    eg: f64,
    current: &mut Current,
) {
    let mut check: Vec<usize> = (0..elements.len()).collect();
    loop {
        let mut reverted = false;
        let mut again: Vec<usize> = Vec::new();
        for &ei in &check {
            let c = corners(&elements[ei]);
            if c.iter().all(|&k| nodes[k as usize] == old[k as usize])
                || current.acceptable(nodes, elements, ei, base, eg)
            {
                continue;
            }
            for &k in c {
                nodes[k as usize] = old[k as usize];
                current.forget(inc.of(k as usize));
                again.extend(inc.of(k as usize).iter().map(|&x| x as usize));
            }
            reverted = true;
        }
        if !reverted {
            break;
        }
        again.sort_unstable();
        again.dedup();
        check = again;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::test_loops::unit_grid as grid;

    fn near_count(nodes: &[DVec2], el: &[Element]) -> usize {
        el.iter()
            .filter(|e| {
                let (buf, n) = corner_points(nodes, e);
                deviation(&buf[..n]).is_some_and(|(w, _)| w <= worst_at(10.0))
            })
            .count()
    }

    #[test]
    fn not_better_answers_as_the_whole_standing() {
        // Jittered grids (some elements folded, counts within tolerance from 0 to 4) and
        // standings to compare with, near and away from each star's own: the early answer
        // is the whole standing's, and every kind of answer occurs.
        let mut next = crate::test_random::uniform(0x5851_f42d_4c95_7f2d);
        let near = worst_at(NEAR_IDEAL_DEG);
        let standing = |nodes: &[DVec2], el: &[Element], star: &[u32]| {
            let (mut count, mut sum) = (0, 0.0);
            for &ei in star {
                let (buf, n) = corner_points(nodes, &el[ei as usize]);
                let (worst, s) = deviation(&buf[..n])?;
                count += (worst <= near) as usize;
                sum += s;
            }
            Some((count, sum))
        };
        let mut seen = [0usize; 3];
        for round in 0..300 {
            let (mut nodes, el, frozen, _) = grid(6);
            let jitter = [0.05, 0.3, 1.1][round % 3];
            for p in nodes.iter_mut().skip(frozen) {
                *p += jitter * DVec2::new(next() - 0.5, next() - 0.5);
            }
            let inc = Incidence::new(nodes.len(), &el);
            for v in frozen..nodes.len() {
                let star = inc.of(v);
                let own = standing(&nodes, &el, star);
                for _ in 0..4 {
                    let count = (next() * 5.0) as usize;
                    let sum = match own {
                        Some((_, s)) if next() < 0.5 => s * (0.9 + 0.2 * next()),
                        _ => next(),
                    };
                    let h = (count, sum);
                    let want = own.is_none_or(|b| !better(b, h));
                    assert_eq!(not_better(&nodes, &el, star, h), want, "node {v} {h:?}");
                    seen[match own {
                        None => 0,
                        Some(_) if want => 1,
                        Some(_) => 2,
                    }] += 1;
                }
            }
        }
        assert!(seen.iter().all(|&c| c > 300), "{seen:?}");
    }

    #[test]
    fn a_sheared_band_is_spread_over_the_columns() {
        // One column line of a 10 x 10 grid slanted by 0.35 (about 19 degrees) at the
        // top, the rest straight: the two columns beside it are out of M_ang's tolerance.
        let n = 10;
        let (mut nodes, el, frozen, id) = grid(n);
        for j in 1..n {
            let k = id[5][j] as usize;
            nodes[k].x += 0.35 * j as f64 / n as f64;
        }
        let before = near_count(&nodes, &el);
        let st = relax_shear(&mut nodes, &el, frozen, 1.0);
        let after = near_count(&nodes, &el);
        assert_eq!(st.regular, (n - 1) * (n - 1));
        assert!(after > before, "near-ideal quads {before} -> {after}");
        for e in &el {
            assert!(exactly_convex(&nodes, corners(e)));
        }
        // Loop nodes never move.
        for (x, column) in id.iter().enumerate() {
            for (y, &k) in column.iter().enumerate() {
                if (k as usize) < frozen {
                    assert_eq!(nodes[k as usize], DVec2::new(x as f64, y as f64));
                }
            }
        }
    }

    #[test]
    fn a_regular_grid_stays_bit_for_bit() {
        let (mut nodes, el, frozen, _) = grid(6);
        let start = nodes.clone();
        let st = relax_shear(&mut nodes, &el, frozen, 1.0);
        assert_eq!(st.moved, 0);
        assert_eq!(nodes, start);
    }

    #[test]
    fn no_element_is_left_worse_in_a_criterion_it_fails() {
        // The sheared band of the test above, with Eg such that an element whose mean edge
        // the relaxation shortens below 0.9 Eg misses M_s: such elements must keep their
        // old shape (pinned, or taken back by the last check), the others still gain.
        let n = 10;
        let (mut nodes, el, frozen, id) = grid(n);
        for j in 1..n {
            nodes[id[5][j] as usize].x += 0.35 * j as f64 / n as f64;
        }
        // At 1.11 one element of the band's fringe would miss M_s (a node fewer moves than
        // at 1.0); at 1.2 every element misses it from the start and nothing may move.
        let eg = 1.11;
        let old = nodes.clone();
        let before = near_count(&nodes, &el);
        let st = relax_shear(&mut nodes, &el, frozen, eg);
        assert_eq!(st.moved, 34);
        assert!(near_count(&nodes, &el) > before);
        for e in &el {
            assert!(exactly_convex(&nodes, corners(e)));
            let (b, k) = corner_points(&nodes, e);
            let (o, _) = corner_points(&old, e);
            assert!(no_worse(&badness(&b[..k], eg), &badness(&o[..k], eg)));
        }
        assert_eq!(nodes[..frozen], old[..frozen]);
    }
}
