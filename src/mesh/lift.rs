//! A late local move for min_length failures (eq. 17, L < 0.5 Eg; issue 6): a
//! quad that spans two segments of a paved row has its middle row node nearly on the line
//! between the other two, so the quad is almost a triangle of one long diagonal and too
//! little area. Lifting that node out of line adds the missing area. Smoothing and the
//! compass searches judge a move by the worst element score of its star, which the
//! neighbouring elements on short loop segments (forced to fail min_length anyway) bound,
//! so they refuse it; this move is judged by failure counts instead.
//!
//! For each element failing min_length, every free corner tries a compass of positions
//! (sixteen directions, 0.05 to 0.4 Eg), then, where none made it pass, every side with
//! two free ends tries the same compass for both ends together. A position is a candidate when the element reaches
//! L >= 0.5 Eg, every star element stays convex (clear margin and exact predicate), the
//! star has fewer elements failing min_length, no more avoidable ones (no side on a short
//! fixed segment, the classes of [`super::forced`]) and no more failing max_edge, the
//! angle limits or any Table I criterion, and the star's worst angle score does not drop.
//! Of the candidates the one with the best worst angle score is kept (then the smallest
//! step, then compass order), so the result depends on the input alone. Elements on short
//! loop segments are tried too: a 0.6 Eg segment still carries a passing quad about 1 Eg
//! deep. A few passes, since one lift can make room for the next.
//!
//! The same move for the angle limits ([`Target::Angle`], the mesher's last move in
//! each meshing): a quad outside 30..150 degrees (a triangle outside 20..140) has its free
//! corners tried on the same compass, a position a candidate when the element comes
//! within the limits, the star has fewer elements outside them and no more failing
//! min_length (nor avoidably), max_edge or any criterion, is convex and its worst angle
//! score does not drop; the candidates are ranked by the star's count toward eq. 18's
//! M_ang and M_s first (the orthogonality and shear passes squared those elements), then
//! by worst angle score. The local max-min search of the smoothing stage can trade the
//! other way: on caxif_pm2_rotor_face147 meshed with one mid row ([`super::paving`]) it
//! took min_length failures 110 -> 32 for angle failures 0 -> 14, fan quads at the inner
//! loop whose middle node it pulled into line. Measured over the example faces
//! (examples/mesh_faces, irregular_faces, pipeline_faces, session 13): angle failures
//! 85 -> 29 over the 32 faces (rotor_face152 12 -> 0, face142 10 -> 1, face136 5 -> 1,
//! face143 6 -> 1, face335 7 -> 3, face147 5 -> 0, voron10 5 -> 3), no triangle or other
//! failure more anywhere (avoidable min_length 100 -> 99); condition number up on 9 faces
//! (rotor_face142 0.264 -> 0.287, face335 0.448 -> 0.463), down on rotor_face143 0.474 ->
//! 0.468 (pipeline 0.366 -> 0.355) and in the pipeline on b_lbracket 0.629 -> 0.625 and
//! c_arcstrip 0.615 -> 0.612, where no position within the
//! angle limits keeps the star's near-square count: a Table I failure goes first.
//!
//! And for max_edge ([`Target::MaxEdge`], right after): an element's free corners moved
//! where its longest side comes within 1.5 Eg, on the same terms. Measured the same way:
//! max_edge failures 29 -> 17 over the example faces (caxif_pm2_rotor_face97 8 -> 0,
//! e_panel 2 -> 0, abc_0_13_face7 5 -> 3; pipeline 593 -> 575), nothing else failing
//! more; condition number lower on rotor_face97 (0.336 -> 0.304) and, in the pipeline,
//! abc_0_13_face15 (0.235 -> 0.216), the same or higher elsewhere: the shortened
//! elements' corners open up less square (eq. 18's M_dist), which the rank does not see.
//!
//! And for eq. 18's M_ang ([`Target::NearSquare`], last): an element with a corner more
//! than 10 degrees off ideal (but within [`SQUARE_REACH_DEG`]) has its free corners moved,
//! one at a time (a quad's only where the corner opposite lies in the band), the smallest
//! step with a candidate winning, where it comes
//! within 10 degrees, its star fails nothing more, the star's worst angle score does not
//! drop and its worth toward the condition number rises ([`Worth::linearised`]: the
//! first-order change of eq. 18 about the mesh's terms, M_dist's scaled Jacobians
//! included, so a move that squares one element by shearing its neighbours is refused).
//! Measured over the example faces (session 14): condition number up on every face, mean
//! 0.6176 -> 0.6524 (caxif_pm2_rotor_face97 0.304 -> 0.500, rotor_face301 0 -> 0.226,
//! abc_0_13_face15 0.492 -> 0.569, c_arcstrip 0.796 -> 0.809, e_panel 0.940 -> 0.942), no
//! failure more (any criterion 789 -> 786; pipeline 2 733 -> 2 729), 8.4 % more
//! quick-profile instructions, on eight of the compass's directions and in one round.
//! Once the pass was cheaper (branch lspeed14), sixteen directions and three rounds: mean
//! 0.6527 -> 0.6602 (rotor_face97 0.478 -> 0.535, rotor_face152 0.194 -> 0.246, face143
//! 0.517 -> 0.536; a_flange 0.927 -> 0.926 the one lower), min_length 630 -> 629, any
//! 787 -> 784, for 4.6 % more instructions (2 412 -> 2 522 M; three rounds alone 0.6554
//! for 1.3 %, sixteen directions alone 0.6580 for 2.6 %). The wider search still (both
//! ends of a side too, every step, no reach bound) took the mean to 0.6651 before, for
//! twice the whole mesher's instructions. A second target for elements within the band
//! whose mean side is not above 0.9 Eg (eq. 18's M_s) gained on the rotor faces only
//! (mean +0.0043, rotor_face152 0.194 -> 0.244) for 4 % more.

use super::limits::{MAX_EDGE_FACTOR, MIN_LENGTH_FACTOR};
use super::orthogonal::fails_any;
use super::shape::{
    angle_score_quick, area, is_convex_n, max_edge, max_edge_n, mean_side, min_length,
    scaled_jacobian, AngleLimits, Level,
};
use super::smooth::{on_short_fixed_side, star_exactly_convex, Incidence};
use super::{corner_points, corners, Element};
use crate::quality::size_counts_toward_condition;
use glam::DVec2;

/// Steps of the compass, in Eg: a row node must come up to about a third of Eg out of
/// line before a quad over two 0.6 Eg segments holds 0.5 Eg.
const STEPS: [f64; 8] = [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4];

/// Directions of the compass, evenly spaced from +x. Sixteen against the smoothing
/// compass's eight, over the 32 example faces: minL 725 -> 719, angle 92 -> 90, any 889 ->
/// 883, no face worse.
const DIRECTIONS: usize = 16;

/// Passes over the failing elements: a lift can make room for a neighbour's.
const ROUNDS: usize = 3;

/// [`Target::NearSquare`] tries elements whose every corner lies within this many degrees
/// of ideal (90 quad, 60 triangle): a corner further off does not come within 10 degrees
/// at the compass's steps (over the example faces, 25 against no bound: mean condition
/// number 0.6632 against 0.6651, for 58 % of the pass's instructions).
const SQUARE_REACH_DEG: f64 = 25.0;

/// Failure counts of a star, compared criterion by criterion.
#[derive(Clone, Copy, Default, PartialEq, Eq, Debug)]
struct Counts {
    min_length: usize,
    /// min_length failures with no side on a short fixed segment.
    avoidable: usize,
    max_edge: usize,
    angle: usize,
    any: usize,
}

/// A star's standing: its failure counts, worst angle score and worth toward eq. 18
/// ([`Worth`]); None when an element is not convex by a clear margin.
fn standing(
    nodes: &[DVec2],
    elements: &[Element],
    star: &[u32],
    forced: &[bool],
    eg: f64,
    limits: &(AngleLimits, AngleLimits),
    worth: &Worth,
) -> Option<(Counts, f64, f64)> {
    standing_of(star, |ei| {
        Share::of(nodes, elements, ei, forced, eg, limits, worth)
    })
}

/// [`standing`] from each star element's [`Share`] (None: not convex by a clear margin),
/// summed in star order: the same counts, worst score and worth bit for bit whether the
/// shares are made afresh or kept from an earlier attempt.
fn standing_of(
    star: &[u32],
    mut share: impl FnMut(usize) -> Option<Share>,
) -> Option<(Counts, f64, f64)> {
    let mut c = Counts::default();
    let mut worst = f64::INFINITY;
    let mut gain = 0.0;
    for &ei in star {
        let s = share(ei as usize)?;
        c.min_length += usize::from(s.short);
        c.avoidable += usize::from(s.short && !s.forced);
        c.max_edge += usize::from(s.long);
        c.angle += usize::from(s.outside);
        c.any += usize::from(s.fails);
        gain += s.worth;
        worst = worst.min(s.score);
    }
    Some((c, worst, gain))
}

/// One element's part of a star's [`standing`], a function of its corners alone (and of
/// the pass's constants): an attempt's stars share most elements with the attempts at
/// the element's other corners and at its neighbours', so [`lift_nodes`] keeps them
/// ([`Shares`]) until a corner moves.
#[derive(Clone, Copy, Debug)]
struct Share {
    short: bool,
    forced: bool,
    long: bool,
    outside: bool,
    fails: bool,
    worth: f64,
    score: f64,
}

impl Share {
    /// None when the element is not convex by a clear margin.
    fn of(
        nodes: &[DVec2],
        elements: &[Element],
        ei: usize,
        forced: &[bool],
        eg: f64,
        limits: &(AngleLimits, AngleLimits),
        worth: &Worth,
    ) -> Option<Share> {
        let (p, n) = corner_points(nodes, &elements[ei]);
        let p = &p[..n];
        if !convex(p) {
            return None;
        }
        let lim = if n == 4 { &limits.0 } else { &limits.1 };
        Some(Share {
            short: min_length(p) < MIN_LENGTH_FACTOR * eg,
            forced: forced[ei],
            long: longest(p) > MAX_EDGE_FACTOR * eg,
            outside: !lim.corners_within(p),
            fails: fails_any(p, eg),
            worth: worth.of(p, eg),
            score: angle_score_quick(p),
        })
    }
}

/// What one call of [`lift_elements`] keeps per element until a corner moves (None: not
/// made yet, or made stale by a move): its [`Share`] and whether it passes the target
/// ([`element_passes`], asked of every element each round and again per corner tried).
struct Kept {
    shares: Vec<Option<Option<Share>>>,
    passes: Vec<Option<bool>>,
}

impl Kept {
    fn new(n_elements: usize) -> Kept {
        Kept {
            shares: vec![None; n_elements],
            passes: vec![None; n_elements],
        }
    }

    fn passes(&mut self, ei: usize, judge: impl FnOnce() -> bool) -> bool {
        *self.passes[ei].get_or_insert_with(judge)
    }

    /// The elements of `star` have a corner moved.
    fn forget(&mut self, star: &[u32]) {
        for &ei in star {
            self.shares[ei as usize] = None;
            self.passes[ei as usize] = None;
        }
    }
}

/// What an element is worth toward eq. 18's condition number, summed over a star to rank
/// positions: [`Worth::counts`], 1 for each of M_ang and M_s that counts it;
/// [`Worth::linearised`], the condition number's first-order change about the mesh's
/// terms, up to a positive factor; or nothing ([`Worth::none`]).
#[derive(Clone, Copy, Debug)]
struct Worth {
    near: f64,
    sized: f64,
    /// Weight of the inverse scaled Jacobian (M_dist's harmonic mean sums those).
    distortion: f64,
    /// M_ang's band, 80..100 degrees for a quad and 50..70 for a triangle, decided as
    /// [`super::shape::counts_toward_condition`] does from the angles.
    band: (AngleLimits, AngleLimits),
}

impl Worth {
    fn weighted(near: f64, sized: f64, distortion: f64) -> Worth {
        Worth {
            near,
            sized,
            distortion,
            band: near_square_band(),
        }
    }

    /// Nothing ranks (min_length: the worst angle score does).
    fn none() -> Worth {
        Worth::weighted(0.0, 0.0, 0.0)
    }

    /// The count of M_ang and M_s an element counts toward.
    fn counts() -> Worth {
        Worth::weighted(1.0, 1.0, 0.0)
    }

    /// Eq. 18, sigma = 4 / (1/M_ang + 1/M_s + 1/M_dist + 1/M_qd) with M_ang = A / N,
    /// M_s = B / N, M_dist = N / J (J the sum of inverse scaled Jacobians): a move changing
    /// A, B and J by dA, dB and dJ (quads stay quads) raises sigma by
    /// (dA / M_ang^2 + dB / M_s^2 - dJ) times a positive factor. A term at 0 is taken at
    /// half an element, so a first element counting toward it ranks highest, not infinite.
    fn linearised(nodes: &[DVec2], elements: &[Element], eg: f64) -> Worth {
        let n = elements.len().max(1) as f64;
        let band = near_square_band();
        let (mut near, mut sized) = (0usize, 0usize);
        for e in elements {
            let (p, k) = corner_points(nodes, e);
            near += usize::from(in_band(&band, &p[..k]));
            sized += usize::from(size_counts_toward_condition(mean_side(&p[..k]), eg));
        }
        let weight = |count: usize| {
            let m = (count as f64).max(0.5) / n;
            1.0 / (m * m)
        };
        Worth::weighted(weight(near), weight(sized), 1.0)
    }

    fn of(&self, p: &[DVec2], eg: f64) -> f64 {
        let mut w = 0.0;
        if self.near != 0.0 && in_band(&self.band, p) {
            w += self.near;
        }
        if self.sized != 0.0 && size_counts_toward_condition(mean_side(p), eg) {
            w += self.sized;
        }
        if self.distortion != 0.0 {
            w -= self.distortion / scaled_jacobian(p);
        }
        w
    }
}

/// What a candidate position's star must clear in [`lift_nodes`]: fewer min_length
/// failures than `counts` and no more of the others ([`fewer`]), a worst angle score
/// of at least `worst`, and above `best`, the best candidate's so far.
struct Bar<'a> {
    counts: &'a Counts,
    worst: f64,
    /// `worst`'s [`Level`], whose quad threshold refuses a position without its angles.
    worst_level: &'a Level,
    /// The star's worth as it stands.
    gain: f64,
    best: Option<Rank>,
}

/// M_ang's band as [`AngleLimits`]: quads, triangles.
fn near_square_band() -> (AngleLimits, AngleLimits) {
    (AngleLimits::new(80.0, 100.0), AngleLimits::new(50.0, 70.0))
}

/// Whether every corner of `p` lies in `band` (quad limits first).
fn in_band(band: &(AngleLimits, AngleLimits), p: &[DVec2]) -> bool {
    let lim = if p.len() == 4 { &band.0 } else { &band.1 };
    lim.corners_within(p)
}

/// How a candidate position ranks: its star's [`Worth`], then its worst angle score.
type Rank = (f64, f64);

/// Whether rank `a` is above rank `b`.
fn above(a: Rank, b: Rank) -> bool {
    a.0 > b.0 || (a.0 == b.0 && a.1 > b.1)
}

/// The star's worst angle score where its [`standing`] clears `bar`, else None: the same
/// answer as comparing the full standing, but the counts only grow and the worst score
/// only falls element by element, so most positions are refused after an element or two.
#[allow(clippy::too_many_arguments)]
fn clears(
    nodes: &[DVec2],
    elements: &[Element],
    star: &[u32],
    forced: &[bool],
    eg: f64,
    limits: &(AngleLimits, AngleLimits),
    bar: &Bar,
    probe: &Probe,
) -> Option<Rank> {
    let target = probe.target;
    let old = bar.counts;
    let mut c = Counts::default();
    // The size counts first, over the whole star: they refuse most positions, and cost no
    // inverse trigonometric call.
    for &ei in star {
        let (p, n) = corner_points(nodes, &elements[ei as usize]);
        let p = &p[..n];
        // A quad whose angle score is surely below the star's worst before refuses the
        // position as the worst score below does (each refusal here is of the whole
        // position, so their order does not matter): on unseen1_00_plate (a face never
        // tuned on) 2 361 of the 4 405 positions the near-square pass judged here were
        // refused on the worst score, each after every size count and an angle score.
        if n == 4 && bar.worst_level.quad_angle_below(&[p[0], p[1], p[2], p[3]]) {
            return None;
        }
        if !convex(p) {
            return None;
        }
        let short = min_length(p) < MIN_LENGTH_FACTOR * eg;
        c.min_length += usize::from(short);
        c.avoidable += usize::from(short && !forced[ei as usize]);
        c.max_edge += usize::from(longest(p) > MAX_EDGE_FACTOR * eg);
        // The target's count must fall, and counts only grow element by element.
        if c.min_length > cap(old.min_length, target == Target::MinLength)
            || c.avoidable > old.avoidable
            || c.max_edge > cap(old.max_edge, target == Target::MaxEdge)
        {
            return None;
        }
    }
    let mut worst = f64::INFINITY;
    let mut gain = 0.0;
    for &ei in star {
        let (p, n) = corner_points(nodes, &elements[ei as usize]);
        let p = &p[..n];
        worst = worst.min(angle_score_quick(p));
        // The worst score only falls: below the best so far the rank cannot win (where
        // the near-square count does not rank first).
        if worst < bar.worst
            || (target == Target::MinLength && bar.best.is_some_and(|b| worst <= b.1))
        {
            return None;
        }
        let lim = if n == 4 { &limits.0 } else { &limits.1 };
        c.angle += usize::from(!lim.corners_within(p));
        c.any += usize::from(fails_any(p, eg));
        if c.angle > cap(old.angle, target == Target::Angle) || c.any > old.any {
            return None;
        }
        gain += probe.worth.of(p, eg);
    }
    let rank = (gain, worst);
    // The star's worth must rise, beyond the rounding of its sum.
    if target == Target::NearSquare && gain <= bar.gain + 1e-9 * bar.gain.abs().max(1.0) {
        return None;
    }
    if bar.best.is_some_and(|b| !above(rank, b)) {
        return None;
    }
    debug_assert!(fewer(&c, old, target));
    Some(rank)
}

/// The most failures of one kind a candidate's star may have: `old` less one for the kind
/// the pass takes away (its element fails it, so `old` is at least 1).
fn cap(old: usize, falls: bool) -> usize {
    if falls {
        old.saturating_sub(1)
    } else {
        old
    }
}

/// Whether `new` is no worse than `old` on any count and has fewer failures of `target`.
fn fewer(new: &Counts, old: &Counts, target: Target) -> bool {
    new.min_length <= cap(old.min_length, target == Target::MinLength)
        && new.angle <= cap(old.angle, target == Target::Angle)
        && new.max_edge <= cap(old.max_edge, target == Target::MaxEdge)
        && new.avoidable <= old.avoidable
        && new.any <= old.any
}

/// Moves free nodes (ids from `frozen` on) of elements failing `target` where the element
/// passes it and its star fails nothing more (module doc). Returns the nodes moved.
pub fn lift_elements(
    nodes: &mut [DVec2],
    elements: &[Element],
    frozen: usize,
    eg: f64,
    target: Target,
) -> usize {
    let mut probe = Probe::new(target);
    // Many meshings have no element failing the target (most none outside the angle
    // limits or over max_edge): nothing to set up for them.
    let Some(first) = elements
        .iter()
        .position(|e| !element_passes(nodes, e, eg, &probe))
    else {
        return 0;
    };
    // Ranked by the linearised condition number, the angle and max_edge passes gained
    // little (mean condition number over the example faces +0.0008) and in the pipeline
    // caxif_pm2_rotor_face128 came out with 2 max_edge failures more.
    if target == Target::NearSquare {
        probe.worth = Worth::linearised(nodes, elements, eg);
    }
    let movable: Vec<bool> = (0..nodes.len()).map(|v| v >= frozen).collect();
    let forced = on_short_fixed_side(nodes, elements, &movable, eg);
    let inc = Incidence::new(nodes.len(), elements);
    let mut moved = 0;
    let mut star: Vec<u32> = Vec::new();
    let mut memo = Attempts::new(nodes.len(), elements.len());
    let mut kept = Kept::new(elements.len());
    for ei in 0..=first {
        kept.passes[ei] = Some(ei < first);
    }
    let square = target == Target::NearSquare;
    let d = SQUARE_REACH_DEG;
    let reach = (
        AngleLimits::new(90.0 - d, 90.0 + d),
        AngleLimits::new(60.0 - d, 60.0 + d),
    );
    for round in 0..ROUNDS {
        let before = moved;
        // The first round starts at the first failing element: those before it pass,
        // and nothing has moved yet.
        let start = if round == 0 { first } else { 0 };
        for (ei, e) in elements.iter().enumerate().skip(start) {
            // Nearly every element passes, and nothing of it moves while it does.
            if kept.passes(ei, || element_passes(nodes, e, eg, &probe)) {
                continue;
            }
            if square && !in_band(&reach, &corner_points(nodes, e).0[..corners(e).len()]) {
                continue;
            }
            let c = corners(e);
            for (k, &v) in c.iter().enumerate() {
                let v = v as usize;
                if v < frozen || kept.passes(ei, || element_passes(nodes, e, eg, &probe)) {
                    continue;
                }
                // A quad's corner opposite the moving one keeps its angle.
                if square && c.len() == 4 {
                    let (p, _) = corner_points(nodes, e);
                    if !probe.worth.band.0.corner_at(&p, (k + 2) % 4) {
                        continue;
                    }
                }
                let star = inc.of(v);
                if memo.settled(ei, k, elements, star) {
                    continue;
                }
                if lift_nodes(
                    nodes,
                    elements,
                    star,
                    &forced,
                    e,
                    &[v],
                    eg,
                    &probe,
                    &mut kept,
                ) {
                    memo.moved(&[v]);
                    moved += 1;
                } else {
                    memo.failed(ei, k);
                }
            }
            // Where no single corner can, a free side moved as one: both its ends
            // lift the element's far side without folding the side's other element.
            for k in 0..c.len() {
                if square {
                    break;
                }
                let (u, w) = (c[k] as usize, c[(k + 1) % c.len()] as usize);
                if u < frozen
                    || w < frozen
                    || kept.passes(ei, || element_passes(nodes, e, eg, &probe))
                {
                    continue;
                }
                star.clear();
                star.extend_from_slice(inc.of(u));
                star.extend_from_slice(inc.of(w));
                star.sort_unstable();
                star.dedup();
                if memo.settled(ei, 4 + k, elements, &star) {
                    continue;
                }
                if lift_nodes(
                    nodes,
                    elements,
                    &star,
                    &forced,
                    e,
                    &[u, w],
                    eg,
                    &probe,
                    &mut kept,
                ) {
                    memo.moved(&[u, w]);
                    moved += 2;
                } else {
                    memo.failed(ei, 4 + k);
                }
            }
        }
        if moved == before {
            break;
        }
    }
    moved
}

/// Which lift attempts failed and when, so a later round skips an attempt whose star no
/// lift has touched since: [`lift_nodes`] reads nothing but the positions of its star's
/// corners, so it would fail again, the nodes unmoved. Most attempts of a round after the
/// first are such repeats (abc_0_13_face7, rotor faces: dozens of elements on short loop
/// segments that no position makes pass).
struct Attempts {
    /// Moves made so far; `stamp[v]` is the count when node v last moved (0: never).
    clock: u32,
    stamp: Vec<u32>,
    /// Per element, per attempt (corner k, then side k at 4 + k): the clock when it
    /// failed, or `u32::MAX` when it has not failed yet.
    failed_at: Vec<[u32; 8]>,
}

impl Attempts {
    fn new(n_nodes: usize, n_elements: usize) -> Attempts {
        Attempts {
            clock: 0,
            stamp: vec![0; n_nodes],
            failed_at: vec![[u32::MAX; 8]; n_elements],
        }
    }

    /// Whether attempt `slot` of element `ei` failed before and no corner of its `star`
    /// has moved since.
    fn settled(&self, ei: usize, slot: usize, elements: &[Element], star: &[u32]) -> bool {
        let at = self.failed_at[ei][slot];
        at != u32::MAX
            && star.iter().all(|&s| {
                corners(&elements[s as usize])
                    .iter()
                    .all(|&v| self.stamp[v as usize] <= at)
            })
    }

    fn failed(&mut self, ei: usize, slot: usize) {
        self.failed_at[ei][slot] = self.clock;
    }

    fn moved(&mut self, nodes: &[usize]) {
        self.clock += 1;
        for &v in nodes {
            self.stamp[v] = self.clock;
        }
    }
}

/// Whether `e` is clear of the failure `probe` targets.
fn element_passes(nodes: &[DVec2], e: &Element, eg: f64, probe: &Probe) -> bool {
    let (p, n) = corner_points(nodes, e);
    match probe.target {
        Target::MinLength => min_length(&p[..n]) >= MIN_LENGTH_FACTOR * eg,
        Target::Angle => within_n(&probe.limits, &p, n),
        Target::MaxEdge => longest(&p[..n]) <= MAX_EDGE_FACTOR * eg,
        Target::NearSquare => within_n(&probe.worth.band, &p, n),
    }
}

/// [`super::shape::is_convex`] of a quad's or triangle's corners, the corner count a
/// constant inside ([`is_convex_n`]).
fn convex(p: &[DVec2]) -> bool {
    match *p {
        [a, b, c, d] => is_convex_n(&[a, b, c, d]),
        [a, b, c] => is_convex_n(&[a, b, c]),
        _ => super::shape::is_convex(p),
    }
}

/// [`max_edge`] of a quad's or triangle's corners, the corner count a constant inside
/// ([`max_edge_n`]).
fn longest(p: &[DVec2]) -> f64 {
    match *p {
        [a, b, c, d] => max_edge_n(&[a, b, c, d]),
        [a, b, c] => max_edge_n(&[a, b, c]),
        _ => max_edge(p),
    }
}

/// Whether the first `n` of `p` lie within `limits` (quad limits first): [`in_band`]'s
/// answer, the corner count a constant inside.
fn within_n(limits: &(AngleLimits, AngleLimits), p: &[DVec2; 4], n: usize) -> bool {
    if n == 4 {
        limits.0.corners_within_n(p)
    } else {
        limits.1.corners_within_n(&[p[0], p[1], p[2]])
    }
}

/// The angle limits and the compass's unit directions, worked out once per call of
/// [`lift_elements`] rather than per attempt (two trigonometric calls per position).
struct Probe {
    limits: (AngleLimits, AngleLimits),
    compass: [DVec2; DIRECTIONS],
    target: Target,
    worth: Worth,
}

/// The failure a pass of [`lift_elements`] takes away.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Target {
    /// min_length (eq. 17): free corners lifted out of line, steps the element's reach
    /// rules out skipped.
    MinLength,
    /// The angle limits: free corners (one, or both ends of a side) moved where the element
    /// comes within them, ranked by the star's count toward eq. 18's M_ang and M_s.
    Angle,
    /// max_edge (longest side above 1.5 Eg), ranked as [`Target::Angle`].
    MaxEdge,
    /// An element with a corner more than 10 degrees off ideal (outside eq. 18's M_ang):
    /// free corners moved where it comes within, no failure more and the star's
    /// linearised condition number higher ([`Worth::linearised`]), which ranks them.
    NearSquare,
}

impl Probe {
    fn new(target: Target) -> Probe {
        Probe {
            target,
            worth: if target == Target::MinLength {
                Worth::none()
            } else {
                Worth::counts()
            },
            limits: (AngleLimits::quad(), AngleLimits::tria()),
            compass: std::array::from_fn(|k| {
                let a = std::f64::consts::TAU * k as f64 / DIRECTIONS as f64;
                DVec2::new(a.cos(), a.sin())
            }),
        }
    }
}

/// How far element `e`'s eq. 17 length ([`min_length`]) can grow when the nodes `moving`
/// (corners of it) are displaced together by any vector of a given length: its area is
/// linear in the displacement, `2 dA = G x d` (G from the corners next to the moving ones),
/// and each diagonal (quad) or side (triangle) with one end moving shortens by at most
/// the displacement, those with both or no ends moving not at all. Most lift attempts are
/// on elements that no step up to the first few can make pass (a short loop segment),
/// and every position tried at such a step is refused on [`element_passes`] alone.
struct Reach {
    /// The area, `|G|`, the longest unchanged and the longest shortening length.
    area: f64,
    grad: f64,
    /// G itself: `2 dA = G x d` ([`Self::surely_short_towards`]).
    g: DVec2,
    fixed: f64,
    shrinking: f64,
    triangle: bool,
    /// The largest coordinate magnitude and the largest corner distance, for the rounding
    /// allowance.
    coord: f64,
    extent: f64,
}

impl Reach {
    fn new(nodes: &[DVec2], e: &Element, moving: &[usize]) -> Reach {
        let c = corners(e);
        let n = c.len();
        let (p, _) = corner_points(nodes, e);
        let moves = |k: usize| moving.contains(&(c[k % n] as usize));
        // Relative to the first corner: G does not depend on the origin.
        let mut g = DVec2::ZERO;
        for i in 0..n {
            let (a, b) = (p[i] - p[0], p[(i + 1) % n] - p[0]);
            if moves(i + 1) {
                g += a;
            }
            if moves(i) {
                g -= b;
            }
        }
        let pairs: &[(usize, usize)] = if n == 4 {
            &[(0, 2), (1, 3)]
        } else {
            &[(0, 1), (1, 2), (2, 0)]
        };
        let (mut fixed, mut shrinking) = (0.0f64, 0.0f64);
        for &(i, j) in pairs {
            let len = p[i].distance(p[j]);
            if moves(i) == moves(j) {
                fixed = fixed.max(len);
            } else {
                shrinking = shrinking.max(len);
            }
        }
        let mut extent = 0.0f64;
        let mut coord = 0.0f64;
        for i in 0..n {
            coord = coord.max(p[i].x.abs()).max(p[i].y.abs());
            for j in 0..n {
                extent = extent.max(p[i].distance(p[j]));
            }
        }
        Reach {
            area: area(&p[..n]),
            grad: g.length(),
            g,
            fixed,
            shrinking,
            triangle: n == 3,
            coord,
            extent,
        }
    }

    /// Whether every displacement of length `s` leaves the element's [`min_length`], as
    /// computed at the displaced corners, below [`MIN_LENGTH_FACTOR`] `eg`: the bound in
    /// exact arithmetic, less an allowance far above the rounding of the displaced
    /// corners (relative to the coordinates' magnitude) and of the length itself.
    fn surely_short(&self, s: f64, eg: f64) -> bool {
        let s = s * (1.0 + 1e-12);
        let c = self.fixed.max(self.shrinking - s);
        // No bound without a positive length to divide by (NaN included).
        if c.is_nan() || c <= 0.0 {
            return false;
        }
        let k = if self.triangle { 2.0 } else { 1.0 };
        let bound = k * (self.area + 0.5 * self.grad * s) / c;
        let allowance = 1e-12 * (self.coord + s) * (self.extent + s + eg) / c + 1e-12 * eg;
        bound + allowance < MIN_LENGTH_FACTOR * eg
    }

    /// [`Self::surely_short`] for the one displacement `s` times the unit vector `dir`: the
    /// area is linear in it, `A + (G x dir) s / 2`, where the step's bound takes the
    /// largest `|G| s / 2`. Most positions the compass tries at a step the bound keeps
    /// lower the area or raise it too little, and [`element_passes`] would refuse them.
    fn surely_short_towards(&self, s: f64, dir: DVec2, eg: f64) -> bool {
        let s = s * (1.0 + 1e-12);
        let c = self.fixed.max(self.shrinking - s);
        if c.is_nan() || c <= 0.0 {
            return false;
        }
        let k = if self.triangle { 2.0 } else { 1.0 };
        // The direction's share of |G| s, plus the rounding of G x dir and of the unit
        // direction (relative 1e-16 of |G|) at the allowance's margin.
        let rise = 0.5 * s * (self.g.perp_dot(dir) + 1e-12 * self.grad);
        let bound = k * (self.area + rise) / c;
        let allowance = 1e-12 * (self.coord + s) * (self.extent + s + eg) / c + 1e-12 * eg;
        bound + allowance < MIN_LENGTH_FACTOR * eg
    }
}

/// The best common displacement of the nodes `moving` (one, or both ends of a side) for
/// element `e` (module doc), applied; false and the nodes unmoved when there is none.
/// `star` holds every element of any moving node.
#[allow(clippy::too_many_arguments)]
fn lift_nodes(
    nodes: &mut [DVec2],
    elements: &[Element],
    star: &[u32],
    forced: &[bool],
    e: &Element,
    moving: &[usize],
    eg: f64,
    probe: &Probe,
    kept: &mut Kept,
) -> bool {
    let limits = &probe.limits;
    let mut old = [DVec2::ZERO; 2];
    for (o, &v) in old.iter_mut().zip(moving) {
        *o = nodes[v];
    }
    let old = &old[..moving.len()];
    // The star's standing as it is, made when a first position passes the element's
    // test (most attempts have none at some steps, many at every step); None inside: the
    // star is not convex by a clear margin, and the attempt fails as it would have.
    let mut standing_before: Option<Option<(Counts, f64, f64)>> = None;
    // Its worst angle score's level, made with it.
    let mut worst_level: Option<Level> = None;
    // (worst angle score, displacement): the first of equal scores wins, smallest step
    // first.
    let mut best: Option<(Rank, DVec2)> = None;
    let square = probe.target == Target::NearSquare;
    let reach = (probe.target == Target::MinLength).then(|| Reach::new(nodes, e, moving));
    let turn = match probe.target {
        Target::NearSquare => Some(Turn::new(nodes, e, moving, &probe.worth.band)),
        Target::Angle => Some(Turn::new(nodes, e, moving, limits)),
        _ => None,
    };
    for &step in &STEPS {
        // A step at which no direction can make the element pass tries none: each would
        // be refused by the first test below.
        if reach
            .as_ref()
            .is_some_and(|r| r.surely_short(step * eg, eg))
            || turn.as_ref().is_some_and(|t| t.surely_outside(step * eg))
        {
            continue;
        }
        for &dir in &probe.compass {
            if reach
                .as_ref()
                .is_some_and(|r| r.surely_short_towards(step * eg, dir, eg))
            {
                continue;
            }
            let d = step * eg * dir;
            for (&v, &o) in moving.iter().zip(old) {
                nodes[v] = o + d;
            }
            let passes = match &turn {
                Some(t) => t.passes(nodes),
                None => element_passes(nodes, e, eg, probe),
            };
            if !passes {
                continue;
            }
            let standing_now = *standing_before.get_or_insert_with(|| {
                for (&v, &o) in moving.iter().zip(old) {
                    nodes[v] = o;
                }
                let s = standing_of(star, |ei| {
                    *kept.shares[ei].get_or_insert_with(|| {
                        Share::of(nodes, elements, ei, forced, eg, limits, &probe.worth)
                    })
                });
                for (&v, &o) in moving.iter().zip(old) {
                    nodes[v] = o + d;
                }
                s
            });
            let Some((before, worst_before, gain_before)) = standing_now else {
                break;
            };
            let worst_level = worst_level.get_or_insert_with(|| Level::new(worst_before));
            let bar = Bar {
                counts: &before,
                worst: worst_before,
                worst_level,
                gain: gain_before,
                best: best.map(|(w, _)| w),
            };
            let Some(rank) = clears(nodes, elements, star, forced, eg, limits, &bar, probe) else {
                continue;
            };
            if star_exactly_convex(nodes, elements, star) {
                best = Some((rank, d));
            }
        }
        // The smallest step that brings the element in wins (with every step tried, the
        // mean condition number over the example faces 0.6632 against 0.6630, for 2 %
        // more instructions).
        if (square && best.is_some()) || matches!(standing_before, Some(None)) {
            break;
        }
    }
    let d = best.map_or(DVec2::ZERO, |(_, d)| d);
    // Made up front, a standing of None returned with the nodes untouched, any other put
    // them back at `o + d`, which differs from `o` bit for bit only for a -0.0 coordinate
    // (it comes back +0.0): that case asks whether the standing would have been None.
    let negative_zero = |o: &DVec2| {
        (o.x == 0.0 && o.x.is_sign_negative()) || (o.y == 0.0 && o.y.is_sign_negative())
    };
    let untouched = best.is_none()
        && old.iter().any(negative_zero)
        && match standing_before {
            Some(s) => s.is_none(),
            None => {
                for (&v, &o) in moving.iter().zip(old) {
                    nodes[v] = o;
                }
                standing(nodes, elements, star, forced, eg, limits, &probe.worth).is_none()
            }
        };
    let mut changed = false;
    for (&v, &o) in moving.iter().zip(old) {
        nodes[v] = if untouched { o } else { o + d };
        changed |= nodes[v].to_array().map(f64::to_bits) != o.to_array().map(f64::to_bits);
    }
    // The star holds every element of a moving node: the shares a move (or a -0.0 put
    // back as +0.0) leaves stale.
    if changed {
        kept.forget(star);
    }
    best.is_some()
}

/// How far element `e`'s corner angles can turn when the nodes `moving` (corners of it)
/// are displaced together by any vector of a given length s: a side with exactly one end
/// moving turns by at most asin(s / its length) (the angle a circle of radius s subtends
/// from its far end), and the angle between two sides, as [`super::shape::corner_angles_deg`]
/// measures it, by at most the sum of its sides' turns (the angle between directions is a
/// metric). A corner further outside the limits than that cannot come within them: for
/// [`Target::NearSquare`] (corners 10 to 25 degrees off, steps from 0.05 Eg) and
/// [`Target::Angle`] most attempts have their first steps ruled out, every position of
/// which [`element_passes`] would refuse.
struct Turn {
    /// Per corner, degrees outside the limits (0 within) and the lengths of its two sides
    /// (to the corner before, after), infinite where the side does not turn.
    off: [f64; 4],
    sides: [[f64; 2]; 4],
    n: usize,
    /// The largest coordinate magnitude and the shortest side, for the rounding allowance.
    coord: f64,
    shortest: f64,
    /// The element's limits, and per corner the node ids before, at and after it.
    lim: AngleLimits,
    ids: [[usize; 3]; 4],
    /// The corners with a moving node among those three, the ones outside the limits
    /// first (the likeliest to refuse a position): the corners [`Self::passes`] tests.
    order: [usize; 4],
    moved: usize,
    /// A corner with no moving node lies outside the limits: no position passes.
    never: bool,
}

impl Turn {
    fn new(
        nodes: &[DVec2],
        e: &Element,
        moving: &[usize],
        limits: &(AngleLimits, AngleLimits),
    ) -> Turn {
        let c = corners(e);
        let n = c.len();
        let (p, _) = corner_points(nodes, e);
        let (lo, hi) = if n == 4 {
            limits.0.degrees()
        } else {
            limits.1.degrees()
        };
        let moves = |k: usize| moving.contains(&(c[k % n] as usize));
        let mut t = Turn {
            off: [0.0; 4],
            sides: [[f64::INFINITY; 2]; 4],
            n,
            coord: 0.0,
            shortest: f64::INFINITY,
            lim: if n == 4 { limits.0 } else { limits.1 },
            ids: [[0; 3]; 4],
            order: [0; 4],
            moved: 0,
            never: false,
        };
        for k in 0..n {
            let (before, after) = ((k + n - 1) % n, (k + 1) % n);
            let a = p[before] - p[k];
            let b = p[after] - p[k];
            let deg = a.perp_dot(b).abs().atan2(a.dot(b)).to_degrees();
            t.off[k] = (lo - deg).max(deg - hi).max(0.0);
            if moves(before) != moves(k) {
                t.sides[k][0] = a.length();
            }
            if moves(after) != moves(k) {
                t.sides[k][1] = b.length();
            }
            t.coord = t.coord.max(p[k].x.abs()).max(p[k].y.abs());
            t.shortest = t.shortest.min(a.length());
            t.ids[k] = [c[before] as usize, c[k] as usize, c[after] as usize];
        }
        for outside in [true, false] {
            for k in 0..n {
                if (t.off[k] > 0.0) != outside {
                    continue;
                }
                if moves(k + n - 1) || moves(k) || moves(k + 1) {
                    t.order[t.moved] = k;
                    t.moved += 1;
                } else if outside {
                    // Its corners never move, so its verdict is the same at every
                    // position: the one it has now.
                    let [u, v, w] = t.ids[k];
                    t.never |= !t.lim.corner_between(nodes[u], nodes[v], nodes[w]);
                }
            }
        }
        t
    }

    /// [`element_passes`] for the target whose limits the turn holds (corners within
    /// them), the nodes at a tried position: the corners with no moving node keep the
    /// verdict they have, the others are tested, the likeliest to fail first.
    fn passes(&self, nodes: &[DVec2]) -> bool {
        !self.never
            && self.order[..self.moved].iter().all(|&k| {
                let [u, v, w] = self.ids[k];
                self.lim.corner_between(nodes[u], nodes[v], nodes[w])
            })
    }

    /// Whether every displacement of length `s` leaves some corner outside the limits
    /// the allowance apart: no position at that step passes [`element_passes`].
    fn surely_outside(&self, s: f64) -> bool {
        if self.never {
            return true;
        }
        let s = s * (1.0 + 1e-9);
        (0..self.n).any(|k| {
            let off = self.off[k];
            if off <= 0.0 {
                return false;
            }
            let mut turn = 0.0;
            for &len in &self.sides[k] {
                if len.is_infinite() {
                    continue;
                }
                // The far end can come round the corner: no bound (NaN lengths too).
                if len.is_nan() || s >= len {
                    return false;
                }
                turn += (s / len).asin().to_degrees();
            }
            // The allowance, in degrees: far above the rounding of the angles measured
            // (relative 1e-16) and of the displaced corners (relative 1e-16 to the
            // coordinates, turning a side by that over its length); a degenerate side
            // leaves no bound (a NaN or infinite allowance refuses nothing).
            let allowance = 1e-9 + 1e-9 * (self.coord + s) / self.shortest;
            off > turn + allowance
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniform numbers in [0, 1) from a xorshift generator: the bound tests' elements, the
    /// same on every run.
    fn xorshift(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The element of corners 0..n (a quad or a triangle) and what a bound test moves in
    /// case `case`: one corner, then both ends of the side after it.
    fn element_and_moves(n: usize, case: usize) -> (Element, [Vec<usize>; 2]) {
        let e: Element = if n == 4 {
            [0, 1, 2, 3]
        } else {
            [0, 1, 2, u32::MAX]
        };
        let k = case % n;
        (e, [vec![k], vec![k, (k + 1) % n]])
    }

    /// `nodes` with the `moving` ones displaced by `d` from `old`.
    fn displaced(nodes: &[DVec2], moving: &[usize], old: &[DVec2], d: DVec2) -> Vec<DVec2> {
        let mut q = nodes.to_vec();
        for (&v, &o) in moving.iter().zip(old) {
            q[v] = o + d;
        }
        q
    }

    /// Directions beyond the compass's, for a bound's refusals: 64 evenly spaced.
    fn fine_directions() -> impl Iterator<Item = DVec2> {
        (0..64).map(|j| {
            let a = std::f64::consts::TAU * j as f64 / 64.0;
            DVec2::new(a.cos(), a.sin())
        })
    }

    #[test]
    fn a_step_the_reach_rules_out_has_no_passing_position() {
        // Random quads and triangles near the min_length limit, at scales 1e-3..1e3 and
        // offsets up to 1e3 Eg: wherever the reach says a step cannot pass, no compass
        // position of it (or of many other directions) passes, for one moving corner and
        // for both ends of a side; and the reach rules steps out often enough to matter.
        let mut rnd = xorshift(0x2545_f491_4f6c_dd1du64);
        let probe = Probe::new(Target::MinLength);
        let (mut ruled_out, mut near_miss) = (0, 0.0f64);
        let (mut towards, mut towards_near) = (0, 0.0f64);
        for case in 0..4000 {
            let eg = 10f64.powf(6.0 * rnd() - 3.0);
            let offset = DVec2::new(rnd() - 0.5, rnd() - 0.5) * 2e3 * eg * rnd().powi(3);
            let n = if case % 3 == 0 { 3 } else { 4 };
            let depth = (0.05 + 0.9 * rnd()) * eg;
            let width = (0.3 + 1.5 * rnd()) * eg;
            let mut nodes: Vec<DVec2> = if n == 4 {
                vec![
                    DVec2::new(0.0, 0.0),
                    DVec2::new(width, 0.0),
                    DVec2::new(width * (0.8 + 0.4 * rnd()), depth * (0.5 + rnd())),
                    DVec2::new(width * (0.4 * rnd() - 0.2), depth * (0.5 + rnd())),
                ]
            } else {
                vec![
                    DVec2::new(0.0, 0.0),
                    DVec2::new(width, 0.0),
                    DVec2::new(width * rnd(), depth),
                ]
            };
            for p in nodes.iter_mut() {
                *p += offset;
            }
            let (e, moves) = element_and_moves(n, case);
            for moving in moves.iter().map(|m| &m[..]) {
                let reach = Reach::new(&nodes, &e, moving);
                let old: Vec<DVec2> = moving.iter().map(|&v| nodes[v]).collect();
                for &step in &STEPS {
                    // Per direction: never a position that passes.
                    for &dir in &probe.compass {
                        let q = displaced(&nodes, moving, &old, step * eg * dir);
                        if reach.surely_short_towards(step * eg, dir, eg) {
                            towards += 1;
                            assert!(
                                !element_passes(&q, &e, eg, &probe),
                                "case {case} step {step} dir {dir}"
                            );
                            let (p, m) = corner_points(&q, &e);
                            towards_near =
                                towards_near.max(min_length(&p[..m]) / (MIN_LENGTH_FACTOR * eg));
                        }
                    }
                    if !reach.surely_short(step * eg, eg) {
                        continue;
                    }
                    ruled_out += 1;
                    for dir in probe.compass.iter().copied().chain(fine_directions()) {
                        let q = displaced(&nodes, moving, &old, step * eg * dir);
                        let (p, m) = corner_points(&q, &e);
                        let l = min_length(&p[..m]);
                        assert!(
                            !element_passes(&q, &e, eg, &probe),
                            "case {case} step {step}"
                        );
                        near_miss = near_miss.max(l / (MIN_LENGTH_FACTOR * eg));
                    }
                }
            }
        }
        assert!(ruled_out > 2000, "{ruled_out}");
        // The direction's bound rules out more, some narrowly.
        assert!(towards > 16 * ruled_out, "{towards} {ruled_out}");
        assert!(towards_near > 0.95, "{towards_near}");
        // The bound is not slack for nothing: some ruled-out steps come close.
        assert!(near_miss > 0.9, "{near_miss}");
    }

    #[test]
    fn a_step_the_turn_rules_out_has_no_position_within_the_limits() {
        // Random quads and triangles with corners up to ~35 degrees off ideal, at scales
        // 1e-3..1e3 and offsets up to 1e3 Eg: wherever the turn bound says a step cannot
        // bring the element within M_ang's band (or the Table I angle limits), no compass
        // position of it (nor of 64 other directions) does, for one moving corner and for
        // both ends of a side; the bound rules out many steps and some narrowly.
        let mut rnd = xorshift(0x9e37_79b9_7f4a_7c15u64);
        let (mut ruled_out, mut closest, mut passing) = (0, f64::INFINITY, 0);
        for case in 0..3000 {
            let target = if case % 2 == 0 {
                Target::NearSquare
            } else {
                Target::Angle
            };
            let mut probe = Probe::new(target);
            probe.worth.band = near_square_band();
            let limits = match target {
                Target::NearSquare => probe.worth.band,
                _ => probe.limits,
            };
            let eg = 10f64.powf(6.0 * rnd() - 3.0);
            let offset = DVec2::new(rnd() - 0.5, rnd() - 0.5) * 2e3 * eg * rnd().powi(3);
            let n = if case % 3 == 0 { 3 } else { 4 };
            let spread = if target == Target::Angle { 0.9 } else { 0.35 };
            let mut nodes: Vec<DVec2> = (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * (k as f64 + spread * (rnd() - 0.5)) / n as f64;
                    let r = eg * (0.7 + 0.5 * rnd());
                    DVec2::new(a.cos(), a.sin()) * r
                })
                .collect();
            for p in nodes.iter_mut() {
                *p += offset;
            }
            let (e, moves) = element_and_moves(n, case);
            for moving in moves.iter().map(|m| &m[..]) {
                let turn = Turn::new(&nodes, &e, moving, &limits);
                let old: Vec<DVec2> = moving.iter().map(|&v| nodes[v]).collect();
                for &step in &STEPS {
                    // The turn's verdict is element_passes', at every position.
                    for &dir in &probe.compass {
                        let q = displaced(&nodes, moving, &old, step * eg * dir);
                        let pass = element_passes(&q, &e, eg, &probe);
                        assert_eq!(turn.passes(&q), pass, "case {case} step {step}");
                        passing += usize::from(pass);
                    }
                    if !turn.surely_outside(step * eg) {
                        continue;
                    }
                    ruled_out += 1;
                    for dir in probe.compass.iter().copied().chain(fine_directions()) {
                        let q = displaced(&nodes, moving, &old, step * eg * dir);
                        assert!(
                            !element_passes(&q, &e, eg, &probe),
                            "case {case} step {step} {moving:?}"
                        );
                        // How far the corner furthest out lies outside the limits.
                        let (p, m) = corner_points(&q, &e);
                        let mut a = [0.0; 4];
                        crate::mesh::shape::corner_angles_deg(&p[..m], &mut a);
                        let (lo, hi) = if m == 4 { limits.0 } else { limits.1 }.degrees();
                        let out = a[..m]
                            .iter()
                            .map(|&x| (lo - x).max(x - hi))
                            .fold(f64::NEG_INFINITY, f64::max);
                        closest = closest.min(out);
                    }
                }
            }
        }
        assert!(ruled_out > 3000, "{ruled_out}");
        assert!(passing > 1000, "{passing}");
        // Not slack for nothing: some ruled-out step comes within a degree of the limits.
        assert!(closest < 1.0, "{closest}");
    }

    #[test]
    fn a_quad_over_two_row_segments_is_lifted_to_pass() {
        // Loop nodes 0..4 (frozen); free row nodes 4, 5, 6 almost on one line, so the quad
        // [0, 6, 5, 4] is nearly the triangle 0-6-4 and fails min_length at Eg 1.
        let nodes = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(-1.0, 2.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(-0.65, 0.8),
            DVec2::new(0.0, 0.82),
            DVec2::new(0.65, 0.8),
        ];
        let elements: Vec<Element> = vec![[0, 6, 5, 4], [4, 5, 2, 1], [5, 6, 3, 2]];
        let limits = (AngleLimits::quad(), AngleLimits::tria());
        let star = [0, 1, 2];
        let before = standing(
            &nodes,
            &elements,
            &star,
            &[false; 3],
            1.0,
            &limits,
            &Worth::none(),
        )
        .unwrap();
        assert_eq!(before.0.min_length, 1);
        let mut lifted = nodes.clone();
        assert!(lift_elements(&mut lifted, &elements, 4, 1.0, Target::MinLength) >= 1);
        let after = standing(
            &lifted,
            &elements,
            &star,
            &[false; 3],
            1.0,
            &limits,
            &Worth::none(),
        )
        .unwrap();
        assert_eq!(after.0.min_length, 0);
        assert!(after.0.any <= before.0.any && after.0.angle <= before.0.angle);
        assert!(after.1 >= before.1);
        assert!(elements
            .iter()
            .all(|e| crate::mesh::shape::exactly_convex(&lifted, corners(e))));
        // Loop nodes stay bit for bit.
        assert_eq!(lifted[..4], nodes[..4]);
    }

    #[test]
    fn a_failure_that_cannot_pass_moves_nothing() {
        // A quad like the one above standing on a short loop segment 0-4 (0.3 Eg): no
        // position within the compass gives it 0.5 Eg, so nothing moves (a lift is never
        // traded for a star that is merely different).
        let nodes = vec![
            DVec2::new(-0.15, 0.0),
            DVec2::new(-1.0, 2.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(0.15, 0.0),
            DVec2::new(-0.65, 0.8),
            DVec2::new(0.0, 0.82),
            DVec2::new(0.65, 0.8),
        ];
        let elements: Vec<Element> = vec![[0, 4, 6, 5], [5, 6, 2, 1], [6, 7, 3, 2]];
        let mut same = nodes.clone();
        let _ = lift_elements(&mut same, &elements, 5, 1.0, Target::MinLength);
        assert_eq!(same[5..], nodes[5..]);
    }

    /// A fan quad (tip on a loop node, its middle node nearly in line with the two beside
    /// it) gets the middle node lifted within the angle limits; the quads above it keep
    /// passing every criterion.
    #[test]
    fn a_fan_quad_nearly_in_line_is_straightened() {
        let mut nodes = vec![
            DVec2::new(0.0, 0.0),  // 0 tip, on the loop
            DVec2::new(1.0, 2.0),  // 1 b
            DVec2::new(-1.0, 2.0), // 2 a
            DVec2::new(-1.0, 4.0), // 3
            DVec2::new(0.0, 4.0),  // 4
            DVec2::new(1.0, 4.0),  // 5
            DVec2::new(0.0, 2.05), // 6 c, the only free node
        ];
        let elements: Vec<Element> = vec![[0, 1, 6, 2], [2, 6, 4, 3], [6, 1, 5, 4]];
        let eg = 1.5;
        let probe = Probe::new(Target::Angle);
        assert!(!element_passes(&nodes, &elements[0], eg, &probe));
        let moved = lift_elements(&mut nodes, &elements, 6, eg, Target::Angle);
        assert_eq!(moved, 1);
        assert!(nodes[6].y > 2.05 + 0.2, "c at {}", nodes[6]);
        for e in &elements {
            let (p, n) = corner_points(&nodes, e);
            assert!(probe.limits.0.corners_within(&p[..n]), "{e:?}");
            assert!(!fails_any(&p[..n], eg), "{e:?}");
        }
        // Loop nodes and the other fixed ones unmoved.
        assert_eq!(nodes[2], DVec2::new(-1.0, 2.0));
    }

    /// A quad whose top side runs past 1.5 Eg has its free corner moved back, and the
    /// quad beside it, squeezed by that corner, comes out no worse.
    #[test]
    fn a_long_side_is_shortened() {
        let mut nodes = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(0.0, 1.0),
            DVec2::new(1.7, 1.0), // 5, the only free node
        ];
        let elements: Vec<Element> = vec![[0, 1, 5, 4], [1, 2, 3, 5]];
        let eg = 1.0;
        let probe = Probe::new(Target::MaxEdge);
        assert!(!element_passes(&nodes, &elements[0], eg, &probe));
        assert_eq!(
            lift_elements(&mut nodes, &elements, 5, eg, Target::MaxEdge),
            1
        );
        for e in &elements {
            let (p, n) = corner_points(&nodes, e);
            assert!(
                max_edge(&p[..n]) <= MAX_EDGE_FACTOR * eg,
                "{e:?} {:?}",
                &p[..n]
            );
        }
        assert!(nodes[5].x < 1.5, "{}", nodes[5]);
    }

    #[test]
    #[rustfmt::skip]
    fn an_element_off_square_is_brought_within_ten_degrees() {
        // A 3 x 3 grid of unit quads, its 12 boundary nodes frozen (a loop), the free node
        // at (1, 1) pushed to (1.25, 1.2): its four quads have corners 10-15 degrees off
        // 90, none failing Table I. The pass squares them, moves no loop node and leaves
        // every element convex, the grid's near-square count back at 9.
        let mut nodes: Vec<DVec2> = [
            (0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (3, 2),
            (3, 3), (2, 3), (1, 3), (0, 3), (0, 2), (0, 1),
            (1, 1), (2, 1), (2, 2), (1, 2),
        ]
        .iter()
        .map(|&(x, y)| DVec2::new(x as f64, y as f64))
        .collect();
        nodes[12] = DVec2::new(1.25, 1.2);
        let elements: Vec<Element> = vec![
            [0, 1, 12, 11], [1, 2, 13, 12], [2, 3, 4, 13],
            [11, 12, 15, 10], [12, 13, 14, 15], [13, 4, 5, 14],
            [10, 15, 8, 9], [15, 14, 7, 8], [14, 5, 6, 7],
        ];
        let near = |nodes: &[DVec2]| {
            elements
                .iter()
                .filter(|e| {
                    let (p, n) = corner_points(nodes, e);
                    crate::mesh::shape::counts_toward_condition(&p[..n], 1.0).0
                })
                .count()
        };
        let before = near(&nodes);
        assert!(before <= 6, "{before}");
        let original = nodes.clone();
        assert!(lift_elements(&mut nodes, &elements, 12, 1.0, Target::NearSquare) >= 1);
        assert!(near(&nodes) > before, "{} <= {before}", near(&nodes));
        assert_eq!(nodes[..12], original[..12]);
        assert!(elements
            .iter()
            .all(|e| crate::mesh::shape::exactly_convex(&nodes, corners(e))));
        // A square grid has nothing to gain: nothing moves.
        let mut square = original.clone();
        square[12] = DVec2::new(1.0, 1.0);
        assert_eq!(lift_elements(&mut square, &elements, 12, 1.0, Target::NearSquare), 0);
    }
}
