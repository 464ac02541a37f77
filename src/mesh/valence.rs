//! Valence cleanup: local changes of the quads' connectivity that leave fewer irregular
//! free nodes (edge valence other than 4), the defects recombination leaves in pairs
//! where the paved rows meet the lattice, and where every element around them is off its
//! right angles for good (three quads at a valence-3 node average 120 degrees there).
//!
//! Two operations, after Kinney's quad-mesh cleanup:
//! - **diamond collapse**: a quad whose two opposite corners are free nodes of valence 3
//!   is removed and those two nodes merged into one at their mean; the merged node has
//!   valence 4 and the other two corners lose one edge each (a 3-5-3-5 diamond becomes
//!   four regular nodes);
//! - **edge rotation**: the edge shared by two quads is the diagonal of their hexagon;
//!   turning it to one of the hexagon's other two diagonals takes an edge from its two
//!   ends and gives one to the new diagonal's ends, which moves or removes 3-5 pairs.
//!
//! What single moves leave are mostly isolated 3-5 pairs: moving one by an edge rotation
//! keeps the count, and only a second move where it meets another defect or a loop lowers
//! it. A **look-ahead** after the single-move passes searches, from every free valence-3
//! node, sequences of up to [`LOOKAHEAD_DEPTH`] moves that each bring one of the nodes
//! the sequence follows nearer valence 4, all but the last keeping the irregular count,
//! the last lowering it; a sequence is judged as one operation, as below, and
//! additionally may make no Table I criterion fail more (min_length, max_edge, the
//! angles counted apart) and leave no element outside the angle limits. A second pass
//! then searches sequences of up to three moves on what the first left, kept only if they
//! also leave no fewer elements counting toward eq. 18's M_ang and M_s ([`SECOND_PASS`]).
//!
//! An operation is applied only when it lowers the count of irregular free nodes among
//! the nodes it touches (loop nodes are frozen and not counted: their valence is the
//! boundary's business), leaves no free node below valence 3, and, after the free nodes it
//! touches are relaxed to their neighbours' mean, leaves every element around it strictly
//! convex (exact predicate) with no more Table I failures than before
//! ([`super::orthogonal::fails_any`]). Where those relaxed nodes alone cannot meet that,
//! their free neighbours get the max-min search too, judged the same way over the wider
//! region, and the result is kept only if no fewer elements there count toward eq. 18's
//! M_ang and M_s ([`Topology::relax_wide`]); a look-ahead sequence that gives a loop node
//! an edge gets a last try with those neighbours relaxed together with the touched nodes
//! ([`Topology::relax_together`]); otherwise the operation is undone.
//! An element one of whose corners or edges no try moves, and that fails there (not
//! convex, a frozen corner or with the strict checks any corner outside the angle limits,
//! a quad corner or an edge that alone puts its score below the floor), refuses every try
//! at once ([`Topology::refused_for_good`]): the same decisions without the searches.
//! Candidates are taken in element and edge order, the larger gain first, so the result is
//! a function of the input.

use super::limits;
use super::orthogonal::fails_any;
#[cfg(doc)]
use super::shape::corner_angles_deg;
use super::shape::{
    counts_toward_condition, edge_term_bound, frozen_corners_ok, max_edge, min_length, score,
    score_at_least, screen_score, AngleLimits, FixedCorner, Level, MovingQuad, Screened,
};
use super::smooth::COMPASS;
use super::{corner_count, corner_points, corners, Element, NO_NODE};
use crate::geom::predicates::orient;
use glam::DVec2;
use smallvec::SmallVec;
use std::collections::hash_map::Entry;
use std::collections::{HashMap, HashSet};
use std::hash::{Hash, Hasher};
use std::sync::OnceLock;

/// An element's corners on the stack, read as a slice.
#[derive(Clone, Copy)]
struct PointBuf([DVec2; 4], usize);

impl std::ops::Deref for PointBuf {
    type Target = [DVec2];
    fn deref(&self) -> &[DVec2] {
        &self.0[..self.1]
    }
}

/// One element's min_length, max_edge and angle-limit failures (0 or 1 each): the
/// look-ahead trades no failure of one criterion for another's, and leaves no element
/// outside the angle limits (the quality gate would split such a quad into two triangles:
/// on d_irregular a sequence that cleared two failing quads left one the gate split, two
/// triangles more).
///
/// The angles are judged by [`AngleLimits::corners_within`], the answer of testing the
/// angles [`corner_angles_deg`] gives against [`limits::angles_deg`] (for finite corners),
/// from the cosines where a corner is clearly inside or outside: four inverse
/// trigonometric calls per element were most of this test's cost.
fn by_criterion(p: &[DVec2], eg: f64) -> [usize; 3] {
    [
        (min_length(p) < limits::MIN_LENGTH_FACTOR * eg) as usize,
        (max_edge(p) > limits::MAX_EDGE_FACTOR * eg) as usize,
        !angle_limits(p.len()).corners_within(p) as usize,
    ]
}

/// Table I's angle limits for an element of `corners` corners ([`limits::angles_deg`]),
/// with their cosines worked out once.
fn angle_limits(corners: usize) -> &'static AngleLimits {
    static ANGLES: OnceLock<[AngleLimits; 2]> = OnceLock::new();
    let [quad, tria] = ANGLES.get_or_init(|| {
        let [q, t] = [4, 3].map(limits::angles_deg);
        [AngleLimits::new(q.0, q.1), AngleLimits::new(t.0, t.1)]
    });
    if corners == 4 {
        quad
    } else {
        tria
    }
}

/// How many of the elements eq. 18's M_ang and M_s count ([`crate::quality`]'s tests, on
/// the mesher's (u, v) corners; the elements judged here are convex).
fn condition_counts(pts: &[PointBuf], eg: f64) -> (usize, usize) {
    let (mut near, mut sized) = (0, 0);
    for p in pts {
        let (n, s) = counts_toward_condition(p, eg);
        near += n as usize;
        sized += s as usize;
    }
    (near, sized)
}

/// The lowest of `floor` and the elements' [`score`]s, with an exact score only for the
/// elements that may be below `floor` (`level` is `floor`'s [`Level`]).
fn worst_below(pts: &[PointBuf], eg: f64, floor: f64, level: &Level) -> f64 {
    pts.iter()
        .fold(floor, |m, p| match screen_score(p, eg, level, level) {
            Screened::AtLeast { .. } => m,
            Screened::Exact(s) => m.min(s),
            Screened::Below => m.min(score(p, eg)),
        })
}

/// Whether the element's [`score`] is below `level.t()`, with the exact score only where
/// the squared lengths and cosines leave it open.
fn below(p: &[DVec2], eg: f64, level: &Level) -> bool {
    match screen_score(p, eg, level, level) {
        Screened::AtLeast { .. } => false,
        Screened::Below => true,
        Screened::Exact(s) => s < level.t(),
    }
}

/// Passes over the mesh at most; each applies non-overlapping operations.
const PASSES: usize = 6;

/// Gauss-Seidel sweeps relaxing the touched free nodes after an operation.
const RELAX_SWEEPS: usize = 4;

/// Rounds of the max-min compass over the relaxed nodes. One: a second changed the example
/// faces' totals by 2 failing elements and 0.003 of mean condition number for about 5 % of
/// the mesher's time.
const RAISE_ROUNDS: usize = 1;

/// Rounds of the max-min compass in the second try of a look-ahead sequence that the
/// one-round relaxation refused ([`Topology::attempt`]), kept only if it also leaves no
/// fewer elements counting toward eq. 18's M_ang and M_s. Measured over the 32 example
/// faces (irregular interior nodes 1 424 before, quick-profile callgrind of mesh_faces):
/// 2 rounds 1 391, mesh_faces min_length 712 -> 709 and any 878 -> 872 (no face worse),
/// valence cleanup 449 -> 564 M instructions, the mesher's +4.7 %; rotor_face287's
/// condition number 0.330 -> 0.328 with two failing elements fewer. 3 rounds 1 383, 4
/// rounds 1 386 (no face's condition number lower, but only exhaust_face5's failures
/// fewer), for +6.5 % and +7.5 % of the mesher. Without the condition test, 3 rounds
/// 1 352, but four faces' condition number lower (caxif_as1_lbracket_face2 0.870 ->
/// 0.856, c_arcstrip 0.780 -> 0.773); the retry in the second pass only, 1 390. Most of
/// the cost is the retry itself (relaxing the region again), not the rounds: of about
/// 190 retries on the faces, 20 are kept, nearly all after a refusal on the failure or
/// score limits rather than on convexity.
const RETRY_ROUNDS: usize = 2;

/// The element score ([`score`]) an operation may bring its worst element down to, if it
/// was above: well clear of the fail level 1/3, so that smoothing can still finish the
/// shapes (a collapse next to a small hole otherwise left two failing quads for good).
const KEEP_SCORE: f64 = 0.5;

/// What the cleanup did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ValenceStats {
    pub collapses: usize,
    pub rotations: usize,
    /// Look-ahead sequences kept (moves that pay only together).
    pub lookaheads: usize,
}

/// Elements at a node, inline up to a valence the meshes rarely exceed: the cleanup asks
/// for stars and neighbours of every node it tries, and a heap list per node and per call
/// cost more than the questions.
type Uses = SmallVec<[u32; 8]>;

/// Edge neighbours of a node.
type Neighbours = SmallVec<[u32; 16]>;

/// The far ends of node `v`'s two edges in the element with corners `c`, if it has `v`:
/// what [`Topology::neighbours`] and [`Topology::valence`] collect over `v`'s elements.
#[inline(always)]
fn edge_ends(c: &[u32], v: usize) -> Option<[u32; 2]> {
    let m = c.len();
    let at = c.iter().position(|&k| k as usize == v)?;
    Some([
        c[if at + 1 == m { 0 } else { at + 1 }],
        c[if at == 0 { m - 1 } else { at - 1 }],
    ])
}

/// Elements around a few nodes.
type Region = SmallVec<[u32; 32]>;

/// Inserts `x` into the sorted `out` unless it is there: the sorted, duplicate-free list a
/// sort and dedup would give, without a sort of the short lists the cleanup asks for.
fn insert_sorted<A: smallvec::Array<Item = u32>>(out: &mut SmallVec<A>, x: u32) {
    if let Err(at) = out.binary_search(&x) {
        out.insert(at, x);
    }
}

/// The mesh as the operations see it: live elements and node-to-element incidence.
struct Topology<'a> {
    nodes: &'a mut [DVec2],
    elements: Vec<Element>,
    alive: Vec<bool>,
    uses: Vec<Uses>,
    /// Valence per node as of the last accepted operation: screens candidates without
    /// walking stars (operations recount exactly).
    valence_now: Vec<u32>,
    /// Nodes an accepted operation touched or relaxed around, in the last pass and in
    /// this one.
    dirty: Vec<bool>,
    dirty_next: Vec<bool>,
    /// The nodes a relaxation may move, marked while [`Topology::refused_for_good`] asks
    /// (false otherwise).
    moving: Vec<bool>,
    frozen: usize,
    eg: f64,
    /// The levels of [`KEEP_SCORE`] and of 0, worked out once.
    keep_level: Level,
    zero_level: Level,
    /// Rounds of the max-min compass per relaxation: [`RAISE_ROUNDS`], or
    /// [`RETRY_ROUNDS`] while a refused look-ahead sequence is tried again.
    raise_rounds: usize,
    /// What the last [`Topology::relax_within`] did in its last round.
    progress: Progress,
    /// Whether the look-ahead running may carry a sequence one irregular node behind
    /// ([`LookAhead::deficit`]).
    deficit: bool,
    /// Where each max-min search made so far ended, by its star's corners
    /// ([`Topology::raise_worst`]).
    raised: RaiseMemo,
}

/// A star as [`Topology::raise_worst`] reads it: the moving node's place, then per element
/// its corner count and the places of the moving node among its corners, then its other
/// corners' bits ([`star_key`]).
type StarKey = SmallVec<[u64; 64]>;

/// Stars the memo of a [`regularize`] call holds before its table grows.
const MEMO_ROOM: usize = 256;

/// Where the max-min search of a star ended, by the star's corners bit for bit. The search
/// reads nothing else (Eg is the face's), so one made from the same corners ends where it
/// ended: about one search in seven the relaxations make meets a star it met before (a
/// node that did not move, its neighbours where they were, in a later round or retry).
/// Hashed by foldhash's fixed-seed hasher, as requad's judgements are (a few hundred keys
/// per face). Keys are boxed at their length: six in seven searches are new, and a table
/// of inline keys (520 bytes each) spent more on copying them in and on rehashing than
/// one allocation per key costs (release callgrind over the example faces).
type RaiseMemo = HashMap<Box<[u64]>, DVec2, foldhash::fast::FixedState>;

/// The key of the star `star` of the node at `at`: `at` once, then per element its header
/// and the corners other than the node's (those are `at`, every one: the star is read
/// from the mesh), the same stars told apart as by all corners, on a sixth less to hash.
fn star_key(star: &[(PointBuf, u8)], at: DVec2) -> StarKey {
    let mut key = StarKey::new();
    key.push(at.x.to_bits());
    key.push(at.y.to_bits());
    for (q, at_v) in star {
        key.push(q.1 as u64 | (*at_v as u64) << 8);
        for (k, c) in q.iter().enumerate() {
            if at_v & 1 << k == 0 {
                key.push(c.x.to_bits());
                key.push(c.y.to_bits());
            }
        }
    }
    key
}

/// Whether `a` and `b` are the same point bit for bit (so every score at them is the same).
fn same_bits(a: DVec2, b: DVec2) -> bool {
    a.x.to_bits() == b.x.to_bits() && a.y.to_bits() == b.y.to_bits()
}

impl Topology<'_> {
    fn add_uses(&mut self, ei: usize) {
        let e = self.elements[ei];
        for &k in corners(&e) {
            self.uses[k as usize].push(ei as u32);
        }
    }

    fn remove_uses(&mut self, ei: usize) {
        let e = self.elements[ei];
        for &k in corners(&e) {
            self.uses[k as usize].retain(|x| *x as usize != ei);
        }
    }

    /// Edge neighbours of `v`, sorted: gathered on the stack, each once (an edge is in two
    /// elements), then sorted, the list [`Topology::neighbours_inserted`] gives without its
    /// inserts (the mean-of-neighbours sweeps ask for it around every screened sequence).
    fn neighbours(&self, v: usize) -> Neighbours {
        let Some((mut seen, n)) = self.neighbours_gathered(v) else {
            return self.neighbours_inserted(v);
        };
        let seen = &mut seen[..n];
        seen.sort_unstable();
        Neighbours::from_slice(seen)
    }

    /// The edge neighbours of `v`, each once, in the order its elements give them, and how
    /// many: on the stack, None for a node of more edges than it holds.
    fn neighbours_gathered(&self, v: usize) -> Option<([u32; 24], usize)> {
        let mut seen = [0u32; 24];
        let mut n = 0;
        for &ei in &self.uses[v] {
            let Some(ends) = edge_ends(corners(&self.elements[ei as usize]), v) else {
                continue;
            };
            for x in ends {
                if !seen[..n].contains(&x) {
                    if n == seen.len() {
                        return None;
                    }
                    seen[n] = x;
                    n += 1;
                }
            }
        }
        Some((seen, n))
    }

    /// [`Topology::neighbours`] by sorted inserts, for a node of more edges than its
    /// stack holds.
    fn neighbours_inserted(&self, v: usize) -> Neighbours {
        let mut out = Neighbours::new();
        for &ei in &self.uses[v] {
            if let Some(ends) = edge_ends(corners(&self.elements[ei as usize]), v) {
                for x in ends {
                    insert_sorted(&mut out, x);
                }
            }
        }
        out
    }

    /// Whether `w` is an edge neighbour of `v` ([`Topology::neighbours`] has it), without
    /// the sorted list: the rotations ask it of every new diagonal.
    fn joined(&self, v: usize, w: u32) -> bool {
        self.uses[v].iter().any(|&ei| {
            edge_ends(corners(&self.elements[ei as usize]), v).is_some_and(|ends| ends.contains(&w))
        })
    }

    /// The number of edge neighbours of `v` ([`Topology::neighbours`]'s length), counted
    /// on the stack without the sorted list: the cleanup asks for every node's valence
    /// twice and for the touched nodes' around every operation.
    fn valence(&self, v: usize) -> usize {
        match self.neighbours_gathered(v) {
            Some((_, n)) => n,
            None => self.neighbours_inserted(v).len(),
        }
    }

    fn irregular(&self, v: usize) -> bool {
        v >= self.frozen && self.valence(v) != 4
    }

    /// Elements using any of `vs`, sorted.
    fn around(&self, vs: &[u32]) -> Region {
        let mut out = Region::new();
        for &v in vs {
            for &ei in &self.uses[v as usize] {
                insert_sorted(&mut out, ei);
            }
        }
        out
    }

    /// The element's corners, without an allocation (this is called for every candidate
    /// position the relaxation tries).
    fn points(&self, e: &Element) -> PointBuf {
        let (p, n) = corner_points(&*self.nodes, e);
        PointBuf(p, n)
    }

    /// Strictly convex by the exact predicate, with the corners at loop nodes allowed.
    fn element_valid(&self, ei: usize) -> bool {
        let e = self.elements[ei];
        let c = corners(&e);
        let m = c.len();
        let convex = (0..m).all(|k| {
            orient(
                self.nodes[c[k] as usize],
                self.nodes[c[(k + 1) % m] as usize],
                self.nodes[c[(k + 2) % m] as usize],
            ) > 0
        });
        convex
            && (m == 3 || {
                let q = [c[0], c[1], c[2], c[3]];
                let p = q.map(|k| self.nodes[k as usize]);
                frozen_corners_ok(&q, &p, self.frozen)
            })
    }

    /// Moves the free nodes among the first `lap` of `vs` (the live nodes an operation
    /// touched) toward their neighbours' mean, a few sweeps, then each free node of `vs`
    /// by a small compass search that raises its star's worst [`score`]; returns whether the
    /// elements `region` around them then meet `limits`: each element is judged as soon as
    /// the last of its free nodes that the relaxation moves has been moved, and the search
    /// stops at the first refusal (what the remaining moves do is undone anyway). Every
    /// limit is on a sum or a minimum over the elements, so the answer is that of judging
    /// the whole region after the whole relaxation.
    ///
    /// With `finish` (the nodes a second try would move after `vs`), a refusal that such a
    /// try could lift is returned only after the rest of `vs` is moved, so that the try
    /// can go on from there ([`Topology::relax_wide`]): all but one whose limit depends on
    /// the refused element's shape alone (convexity, the angle limits) with no corner in
    /// `finish`. `done` moves of `vs` (and the sweeps, if any) are made already.
    ///
    /// With `resume`, the sweeps and the first `resume.raised` searches of the first round
    /// are made already (`resume.moved`: whether one of them moved): a second try from the
    /// same start is, up to there, the one-round try it follows ([`Topology::attempt`]).
    /// [`Topology::progress`] is left with how far this call's last round got.
    #[allow(clippy::too_many_arguments)]
    fn relax_within(
        &mut self,
        vs: &[u32],
        lap: usize,
        region: &[u32],
        limits: &Limits,
        done: usize,
        finish: Option<&[u32]>,
        resume: Option<Progress>,
        swept: Option<&[(u32, DVec2)]>,
    ) -> Result<(), Refusal> {
        if done == 0 && resume.is_none() {
            match swept {
                Some(at) => {
                    for &(v, p) in at {
                        self.nodes[v as usize] = p;
                    }
                }
                None => {
                    self.laplacian(&vs[..lap]);
                }
            }
        }
        debug_assert!(resume.is_none() || (done == 0 && self.raise_rounds > 1));
        for round in 1..self.raise_rounds {
            let (from, moved_before) = match resume {
                Some(p) if round == 1 => (p.raised, p.moved),
                _ => (0, false),
            };
            // A round that moves no node leaves the next the same start.
            let moved = self.raise(&vs[from..]);
            if !(moved || moved_before) {
                break;
            }
        }
        // Per element, after how many of the last round's moves it is final (0: before any).
        let last: SmallVec<[(usize, u32); 32]> = region
            .iter()
            .map(|&ei| {
                let c = corners(&self.elements[ei as usize]);
                let at = vs
                    .iter()
                    .rposition(|&v| (v as usize) >= self.frozen && c.contains(&v))
                    .map_or(0, |i| i + 1);
                (at.max(done), ei)
            })
            .collect();
        let floor = Level::new(limits.floor);
        let (mut fails, mut by) = (0, [0; 3]);
        self.progress = Progress {
            raised: done,
            moved: false,
        };
        for step in done..=vs.len() {
            if step > done {
                let v = vs[step - 1] as usize;
                if v >= self.frozen {
                    self.progress.moved |= self.raise_worst(v);
                }
                self.progress.raised = step;
            }
            for &(at, ei) in &last {
                if at != step {
                    continue;
                }
                let p = self.points(&self.elements[ei as usize]);
                let hard = if !self.element_valid(ei as usize) {
                    Some(true)
                } else if below(&p, self.eg, &floor) {
                    Some(false)
                } else {
                    fails += fails_any(&p, self.eg) as usize;
                    if fails > limits.fails {
                        Some(false)
                    } else if let Some(before) = limits.by_criterion {
                        let f = by_criterion(&p, self.eg);
                        for k in 0..3 {
                            by[k] += f[k];
                        }
                        if f[2] > 0 {
                            Some(true)
                        } else {
                            (0..3).any(|k| by[k] > before[k]).then_some(false)
                        }
                    } else {
                        None
                    }
                };
                let Some(hard) = hard else {
                    continue;
                };
                let finished = finish.is_some_and(|ring| {
                    let lifts = (!hard
                        || corners(&self.elements[ei as usize])
                            .iter()
                            .any(|k| ring.contains(k)))
                        && !self.ring_refused_for_good(
                            vs,
                            step,
                            ring,
                            limits.floor,
                            limits.by_criterion.is_some(),
                        );
                    if lifts {
                        self.progress.moved |= self.raise(&vs[step..]);
                        self.progress.raised = vs.len();
                    }
                    lifts
                });
                return Err(Refusal { finished });
            }
        }
        Ok(())
    }

    /// Whether the second try ([`Topology::relax_wide`]) that a refusal at `step` of the
    /// touched nodes' relaxation (`live`, [`Topology::relax_within`] with `finish`) would
    /// make after moving the rest of them must refuse too, whatever its max-min searches
    /// do ([`Topology::refused_for_good`]): it moves the ring and, in this round, the
    /// touched nodes from `step` on (with more rounds, every touched node), and judges
    /// every element around both against the limits of [`Topology::with_ring`], whose
    /// floor is `floor` or lower. The refusal is then returned as one the second try cannot
    /// lift, without the searches that would finish the round: the decision is the same,
    /// and a retry ([`Topology::attempt`]) goes on from where the round stopped.
    fn ring_refused_for_good(
        &mut self,
        live: &[u32],
        step: usize,
        ring: &[u32],
        floor: f64,
        strict: bool,
    ) -> bool {
        let from = if self.raise_rounds > 1 { 0 } else { step };
        let mut both: SmallVec<[u32; 32]> = SmallVec::from_slice(live);
        both.extend_from_slice(ring);
        let region = self.around(&both);
        self.refused_for_good(&region, [&live[from..], ring], live, ring, floor, strict)
    }

    /// Whether some element of `region` fails [`Topology::relax_within`]'s checks wherever
    /// the free nodes of `movers` go, at a floor of `floor` or of [`Topology::wide_floor`]
    /// of `live` and `ring` (at most `floor`, worked out only where it can decide): one of
    /// its corners whose node and two neighbours all stay decides. Not convex there (the exact predicate, as
    /// [`Topology::element_valid`] asks it), a corner of frozen nodes outside the angle
    /// limits ([`frozen_corners_ok`]), or a quad corner that alone puts the score below
    /// the floor ([`FixedCorner::refuses`]: below it for any place of the other corners,
    /// and so for [`below`]). Every element of the region is judged unless another is
    /// refused first, so the relaxation is refused either way.
    fn refused_for_good(
        &mut self,
        region: &[u32],
        movers: [&[u32]; 2],
        live: &[u32],
        ring: &[u32],
        floor: f64,
        strict: bool,
    ) -> bool {
        let mark = |t: &mut Self, on: bool| {
            for &v in movers.iter().flat_map(|m| m.iter()) {
                if (v as usize) >= t.frozen {
                    t.moving[v as usize] = on;
                }
            }
        };
        mark(self, true);
        let refused = self.fixed_corner_refuses(region, live, ring, floor, strict);
        mark(self, false);
        refused
    }

    /// [`Topology::refused_for_good`] with the moving nodes marked.
    fn fixed_corner_refuses(
        &self,
        region: &[u32],
        live: &[u32],
        ring: &[u32],
        floor: f64,
        strict: bool,
    ) -> bool {
        let moving = |k: u32| self.moving[k as usize];
        let narrow = Level::new(floor);
        let mut wide_level: Option<Level> = None;
        for &ei in region {
            let e = self.elements[ei as usize];
            let c = corners(&e);
            let m = c.len();
            let p = self.points(&e);
            let quad = (m == 4).then(|| [p[0], p[1], p[2], p[3]]);
            if let Some(q) = &quad {
                if !frozen_corners_ok(&[c[0], c[1], c[2], c[3]], q, self.frozen) {
                    return true;
                }
            }
            for k in 0..m {
                let (a, b, d) = (c[(k + m - 1) % m], c[k], c[(k + 1) % m]);
                // The edge from corner k: too long for the floor wherever the rest goes
                // (edge_term_bound), the score then below it.
                if !moving(b) && !moving(d) {
                    let term = edge_term_bound((p[(k + 1) % m] - p[k]).length(), self.eg);
                    if term < narrow.t() {
                        let level = wide_level
                            .get_or_insert_with(|| Level::new(self.wide_floor(live, ring, floor)));
                        if level.t() > -1.0 && term < level.t() {
                            return true;
                        }
                    }
                }
                if moving(a) || moving(b) || moving(d) {
                    continue;
                }
                let [pa, pb, pd] = [a, b, d].map(|n| self.nodes[n as usize]);
                if orient(pa, pb, pd) <= 0 {
                    return true;
                }
                // With the strict checks, an element outside the angle limits is refused
                // (by_criterion's third count) once it passes the others.
                if strict && !angle_limits(m).corner_between(pa, pb, pd) {
                    return true;
                }
                let Some(q) = &quad else {
                    continue;
                };
                let corner = FixedCorner::of_quad(q, k);
                if !corner.refuses(&narrow) {
                    continue;
                }
                let level = wide_level
                    .get_or_insert_with(|| Level::new(self.wide_floor(live, ring, floor)));
                if level.t() > -1.0 && corner.refuses(level) {
                    return true;
                }
            }
        }
        false
    }

    /// The max-min compass search of [`Topology::relax_within`], one round; returns
    /// whether a node moved.
    fn raise(&mut self, vs: &[u32]) -> bool {
        let mut moved = false;
        for &v in vs {
            if (v as usize) >= self.frozen {
                moved |= self.raise_worst(v as usize);
            }
        }
        moved
    }

    /// The max-min compass search for the free node `v`: moves it while its star's worst
    /// [`score`] rises; returns whether it moved.
    fn raise_worst(&mut self, v: usize) -> bool {
        if self.uses[v].is_empty() {
            return false;
        }
        // Only `v` moves while it searches: each star element's other corners are read
        // once, with the places of `v` among its corners.
        let star: SmallVec<[(PointBuf, u8); 16]> = self.uses[v]
            .iter()
            .map(|&ei| {
                let e = &self.elements[ei as usize];
                let at_v = corners(e)
                    .iter()
                    .enumerate()
                    .filter(|&(_, &k)| k as usize == v)
                    .fold(0u8, |m, (k, _)| m | 1 << k);
                (self.points(e), at_v)
            })
            .collect();
        // One hash of the key for the look-up and the insertion both.
        let key: Box<[u64]> = Box::from(&star_key(&star, self.nodes[v])[..]);
        let pos = match self.raised.entry(key) {
            Entry::Occupied(met) => *met.get(),
            Entry::Vacant(slot) => *slot.insert(compass_raise(&star, self.nodes[v], self.eg)),
        };
        let moved = pos != self.nodes[v];
        self.nodes[v] = pos;
        moved
    }

    /// Returns where the sweeps left the nodes they moved ([`Topology::plausible`] hands
    /// them to [`Topology::attempt`], whose sweeps would give the same).
    fn laplacian(&mut self, vs: &[u32]) -> Swept {
        // The neighbour lists do not change between sweeps: gathered once (in the order
        // the sweeps visit them, so the means are the same bit for bit).
        let mut lists: SmallVec<[(usize, Neighbours); 16]> = SmallVec::new();
        for &v in vs {
            let v = v as usize;
            if v < self.frozen {
                continue;
            }
            let nb = self.neighbours(v);
            if !nb.is_empty() {
                lists.push((v, nb));
            }
        }
        for _ in 0..RELAX_SWEEPS {
            for (v, nb) in &lists {
                let mean =
                    nb.iter().map(|&k| self.nodes[k as usize]).sum::<DVec2>() / nb.len() as f64;
                self.nodes[*v] = mean;
            }
        }
        lists
            .iter()
            .map(|&(v, _)| (v as u32, self.nodes[v]))
            .collect()
    }
}

/// Where [`Topology::laplacian`]'s sweeps left the nodes they moved.
type Swept = SmallVec<[(u32, DVec2); 16]>;

/// The max-min compass search of [`Topology::raise_worst`] for the node at `from` in the
/// star `star` (each element's corners and the node's places among them): where it ends.
/// A function of its own, so that the compass's scoring is compiled as it was before the
/// memo around it (inlined into the search).
#[inline(never)]
fn compass_raise(star: &[(PointBuf, u8)], from: DVec2, eg: f64) -> DVec2 {
    let with = |i: usize, p: DVec2| -> PointBuf {
        let (mut q, at_v) = star[i];
        for k in 0..q.1 {
            if at_v & 1 << k != 0 {
                q.0[k] = p;
            }
        }
        q
    };
    // The star's worst (the first such element) where the node is now.
    let mut pos = from;
    let (mut best, mut at) = (f64::INFINITY, 0);
    for i in 0..star.len() {
        let s = score(&with(i, pos), eg);
        if s < best {
            (best, at) = (s, i);
        }
    }
    // The star's worst score (and its place) with the node at `p` if it is above `level`,
    // else None: elements surely below it are found without the exact score
    // ([`super::shape::score_at_least`]), so the decision is the one the exact worst
    // gives, bit for bit. The element at place `first` is judged first: the star's
    // worst before the move, which a move that does not raise it fails on (the answer
    // does not depend on the order).
    // A quad with the node at one corner has what its other corners fix worked out once
    // (MovingQuad, the same answers as score_at_least bit for bit); other elements are
    // scored whole.
    let moving: SmallVec<[Option<MovingQuad>; 16]> = star
        .iter()
        .map(|(q, at_v)| {
            (q.1 == 4 && at_v.count_ones() == 1).then(|| {
                MovingQuad::new(
                    &[q.0[0], q.0[1], q.0[2], q.0[3]],
                    at_v.trailing_zeros() as usize,
                )
            })
        })
        .collect();
    let above = |p: DVec2, level: &Level, first: usize| -> Option<(f64, usize)> {
        let judge = |i: usize| -> Option<f64> {
            let s = match &moving[i] {
                Some(mq) => mq.score_at_least(p, eg, level),
                None => score_at_least(&with(i, p), eg, level),
            }?;
            (s > level.t()).then_some(s)
        };
        let mut worst = (judge(first)?, first);
        for i in 0..star.len() {
            if i == first {
                continue;
            }
            let s = judge(i)?;
            if s < worst.0 || (s == worst.0 && i < worst.1) {
                worst = (s, i);
            }
        }
        Some(worst)
    };
    // The corner of each star quad across from the node keeps its two edges wherever it
    // goes: once one of them alone puts its quad below the level
    // ([`FixedCorner::refuses`]), every candidate is refused until the level changes,
    // which only an accepted candidate does, so the search ends where it is (the
    // star's worst is that quad's, at that corner's angle, beyond the node's reach).
    let fixed: SmallVec<[FixedCorner; 16]> = star
        .iter()
        .filter(|(q, at_v)| q.1 == 4 && at_v.count_ones() == 1)
        .map(|(q, at_v)| {
            let far = (at_v.trailing_zeros() as usize + 2) % 4;
            FixedCorner::of_quad(&[q.0[0], q.0[1], q.0[2], q.0[3]], far)
        })
        .collect();
    // So do the star's edges that do not end at the node: the longest of each element
    // bounds its score by its edge term ([`edge_term_bound`]), and once the lowest of
    // those bounds is below the level every candidate is refused the same way. Over the
    // faces never tuned on (unseen1_00_plate) about a quarter of the judgements refused a
    // candidate on such an edge, a long side away from the node.
    let edge_cap = star
        .iter()
        .map(|(q, at_v)| fixed_edge_bound(q, *at_v, eg))
        .fold(f64::INFINITY, f64::min);
    let stuck = |level: &Level| edge_cap < level.t() || fixed.iter().any(|f| f.refuses(level));
    let mut level = Level::new(best + 1e-9);
    let mut step = if stuck(&level) { 0.0 } else { 0.2 * eg };
    // The positions the search has left: each move raised the star's worst above the
    // level of the position before, so a candidate that lands on one of them again, bit
    // for bit (most often the step back, (c + s d) - s d rounding to c), has its worst
    // below the level now and is refused without judging it.
    let mut left: SmallVec<[DVec2; 8]> = SmallVec::new();
    while step >= 0.025 * eg {
        let centre = pos;
        let mut moved = false;
        for d in COMPASS {
            let p = centre + step * d;
            if left.iter().any(|&q| same_bits(q, p)) {
                continue;
            }
            if let Some((s, i)) = above(p, &level, at) {
                (best, at) = (s, i);
                level = Level::new(best + 1e-9);
                left.push(centre);
                pos = p;
                moved = true;
                break;
            }
        }
        if !moved {
            step *= 0.5;
        } else if stuck(&level) {
            break;
        }
    }
    pos
}

/// The [`edge_term_bound`] of the longest edge of the element `q` with neither end among
/// the corners `at_v` (bits by corner), infinite where every edge has one: the score of
/// the element with those corners anywhere is at most it. The length is [`score`]'s (and
/// [`MovingQuad`]'s) of that edge, `length_squared().sqrt()` of the same difference, and
/// the edge term falls as the longest edge grows (each operation monotone), so an element
/// the bound puts below a level is below it wherever the corners go.
fn fixed_edge_bound(q: &PointBuf, at_v: u8, eg: f64) -> f64 {
    let n = q.1;
    let moves = |k: usize| at_v & 1 << k != 0;
    let mut longest: Option<f64> = None;
    for k in 0..n {
        let next = if k + 1 == n { 0 } else { k + 1 };
        if moves(k) || moves(next) {
            continue;
        }
        let len = (q.0[next] - q.0[k]).length_squared().sqrt();
        longest = Some(longest.map_or(len, |l: f64| l.max(len)));
    }
    longest.map_or(f64::INFINITY, |l| edge_term_bound(l, eg))
}

/// What an operation's relaxed region may not exceed ([`Topology::attempt`]): failing
/// elements, the lowest score (below which no element may fall), and with the strict
/// checks the failures per criterion (none outside the angle limits).
struct Limits {
    fails: usize,
    floor: f64,
    by_criterion: Option<[usize; 3]>,
}

impl Limits {
    /// The limits an operation's region keeps: those of its elements before the operation,
    /// `before` (the floor is [`KEEP_SCORE`] or their lowest score below it).
    fn before(before: &[PointBuf], eg: f64, keep_level: &Level, strict: bool) -> Limits {
        Limits {
            fails: before.iter().filter(|p| fails_any(p, eg)).count(),
            floor: worst_below(before, eg, KEEP_SCORE, keep_level),
            by_criterion: strict.then(|| {
                before.iter().fold([0; 3], |mut acc, p| {
                    let f = by_criterion(p, eg);
                    for k in 0..3 {
                        acc[k] += f[k];
                    }
                    acc
                })
            }),
        }
    }
}

impl Limits {
    /// The limits of two sets of elements together, as [`Limits::before`] gives them over
    /// both at once: failure counts add up, the floor is the lower one (the minimum over
    /// the elements, [`worst_below`], does not depend on their order).
    fn and(&self, other: &Limits) -> Limits {
        Limits {
            fails: self.fails + other.fails,
            floor: self.floor.min(other.floor),
            by_criterion: self.by_criterion.zip(other.by_criterion).map(|(a, b)| {
                let mut s = a;
                for k in 0..3 {
                    s[k] += b[k];
                }
                s
            }),
        }
    }
}

/// A relaxation's refusal ([`Topology::relax_within`]): whether its moves were then
/// finished for a second try.
#[derive(Clone, Copy)]
struct Refusal {
    finished: bool,
}

/// How far the last round of a [`Topology::relax_within`] got: the first `raised` of its
/// nodes searched in order, and whether one of them moved.
#[derive(Clone, Copy, Debug, Default)]
struct Progress {
    raised: usize,
    moved: bool,
}

/// The state an operation may have to restore.
struct Undo {
    positions: Vec<(u32, DVec2)>,
    elements: Vec<(usize, Element, bool)>,
}

impl Topology<'_> {
    fn snapshot(&self, vs: &[u32], els: &[usize]) -> Undo {
        Undo {
            positions: vs.iter().map(|&v| (v, self.nodes[v as usize])).collect(),
            elements: els
                .iter()
                .map(|&e| (e, self.elements[e], self.alive[e]))
                .collect(),
        }
    }

    fn set_element(&mut self, ei: usize, e: Element, alive: bool) {
        if self.alive[ei] {
            self.remove_uses(ei);
        }
        self.elements[ei] = e;
        self.alive[ei] = alive;
        if alive {
            self.add_uses(ei);
        }
    }

    fn restore(&mut self, u: Undo) {
        for &(e, el, alive) in u.elements.iter().rev() {
            self.set_element(e, el, alive);
        }
        for (v, p) in u.positions {
            self.nodes[v as usize] = p;
        }
    }

    /// Applies `changes` (element, new corners, alive) and `moves`, relaxes the touched free
    /// nodes, and keeps the result
    /// if the irregular count over `counted` falls and the elements around stay valid with
    /// no more failures; otherwise restores everything. Returns whether it was kept.
    /// With `keep_condition`, a result the touched nodes' relaxation alone reaches must
    /// also leave no fewer elements around them counting toward eq. 18's M_ang and M_s
    /// (the test [`Topology::relax_wide`] always makes). `swept`: where the
    /// mean-of-neighbours sweeps leave the live nodes after the change, if worked out
    /// already from the same positions ([`Topology::plausible`]): the same bit for bit.
    fn attempt(
        &mut self,
        changes: &[(usize, Element, bool)],
        moves: &[(u32, DVec2)],
        touched: &[u32],
        strict: bool,
        keep_condition: bool,
        swept: Option<&[(u32, DVec2)]>,
    ) -> bool {
        let before_irr = touched
            .iter()
            .filter(|&&v| self.irregular(v as usize))
            .count();
        let region_before = self.around(touched);
        // The shapes before the change, measured only if the valences allow it: most
        // operations are refused on valences alone.
        let before: SmallVec<[PointBuf; 24]> = region_before
            .iter()
            .map(|&ei| self.points(&self.elements[ei as usize]))
            .collect();
        let els: Vec<usize> = changes.iter().map(|c| c.0).collect();
        let undo = self.snapshot(touched, &els);
        // The loop nodes' valences, for a sequence only (the last try below is for them).
        let loop_before: SmallVec<[(u32, usize); 4]> = if strict {
            touched
                .iter()
                .filter(|&&v| (v as usize) < self.frozen)
                .map(|&v| (v, self.valence(v as usize)))
                .collect()
        } else {
            SmallVec::new()
        };
        for &(ei, e, alive) in changes {
            self.set_element(ei, e, alive);
        }
        for &(v, p) in moves {
            self.nodes[v as usize] = p;
        }
        let live: Vec<u32> = touched
            .iter()
            .copied()
            .filter(|&v| !self.uses[v as usize].is_empty())
            .collect();
        // Each live node's valence walked once for both questions.
        let (mut after_irr, mut out_of_range) = (0, false);
        for &v in &live {
            if (v as usize) < self.frozen {
                continue;
            }
            let val = self.valence(v as usize);
            after_irr += (val != 4) as usize;
            out_of_range |= !(3..=5).contains(&val);
        }
        if after_irr >= before_irr || out_of_range {
            self.restore(undo);
            return false;
        }
        let region = self.around(&live);
        let limits = Limits::before(&before, self.eg, &self.keep_level, strict);
        let ring = self.ring(&live);
        // Every try below moves only the free nodes of `live` and `ring`, and judges at
        // least the elements `region` at a floor no lower than with_ring's: what refuses
        // one of them wherever those nodes go refuses them all.
        if self.refused_for_good(&region, [&live, &ring], &live, &ring, limits.floor, strict) {
            self.restore(undo);
            return false;
        }
        let start: SmallVec<[DVec2; 16]> = live.iter().map(|&v| self.nodes[v as usize]).collect();
        let (mut wide, first) = self.relax_checked(
            &live,
            &ring,
            &region,
            &limits,
            &before,
            strict,
            keep_condition,
            None,
            swept,
        );
        if wide.is_none() && strict {
            // A look-ahead sequence the one-round relaxation refused: again from the same
            // start with more rounds of the max-min search, held to the condition counts
            // (RETRY_ROUNDS). Its sweeps and first round begin as the one-round try did,
            // from the same positions (the ring is back in place, nothing else moved):
            // that try's sweeps and searches, in the same order, are where it left the
            // live nodes, so the retry goes on from there rather than making them again
            // (the same positions bit for bit; measured over the example faces, a fifth
            // of the look-ahead's relaxation).
            self.raise_rounds = RETRY_ROUNDS;
            (wide, _) = self.relax_checked(
                &live,
                &ring,
                &region,
                &limits,
                &before,
                strict,
                true,
                Some(first),
                None,
            );
            self.raise_rounds = RAISE_ROUNDS;
        }
        if wide.is_none()
            && loop_before
                .iter()
                .any(|&(v, n)| self.valence(v as usize) > n)
        {
            // A sequence that gives a loop node an edge: once more from the same start,
            // the ring relaxed with the touched nodes (relax_together).
            for (&v, &p) in live.iter().zip(&start) {
                self.nodes[v as usize] = p;
            }
            if self.relax_together(&live, &ring, &before, &limits) {
                wide = Some(true);
            }
        }
        let Some(wide) = wide else {
            self.restore(undo);
            return false;
        };
        let mut moved = live.clone();
        if wide {
            moved.extend_from_slice(&ring);
        }
        for &v in touched {
            self.valence_now[v as usize] = self.valence(v as usize) as u32;
        }
        for &v in &moved {
            self.dirty_next[v as usize] = true;
            for k in self.neighbours(v as usize) {
                self.dirty_next[k as usize] = true;
            }
        }
        true
    }
}

impl Topology<'_> {
    /// [`Topology::attempt`]'s relaxation and checks: the live nodes, then, if refused,
    /// the ring too ([`Topology::relax_wide`]). Some(whether the ring moved) if kept; None
    /// if refused, with the ring back in place and the live nodes where the search left
    /// them. With the [`Progress`] of the live nodes' relaxation (`resume` as in
    /// [`Topology::relax_within`]).
    #[allow(clippy::too_many_arguments)]
    fn relax_checked(
        &mut self,
        live: &[u32],
        ring: &[u32],
        region: &[u32],
        limits: &Limits,
        before: &[PointBuf],
        strict: bool,
        keep_condition: bool,
        resume: Option<Progress>,
        swept: Option<&[(u32, DVec2)]>,
    ) -> (Option<bool>, Progress) {
        let finish = (!ring.is_empty()).then_some(ring);
        let relaxed = self.relax_within(live, live.len(), region, limits, 0, finish, resume, swept);
        let progress = self.progress;
        let kept = match relaxed {
            Err(refused) => (refused.finished
                && self.relax_wide(live, ring, before, limits, strict))
            .then_some(true),
            Ok(()) if keep_condition && !self.keeps_condition(before, region) => None,
            Ok(()) => Some(false),
        };
        (kept, progress)
    }

    /// Whether the elements `region` leave no fewer counting toward eq. 18's M_ang and M_s
    /// ([`condition_counts`]) than the shapes `before` did.
    fn keeps_condition(&self, before: &[PointBuf], region: &[u32]) -> bool {
        let after: SmallVec<[PointBuf; 32]> = region
            .iter()
            .map(|&ei| self.points(&self.elements[ei as usize]))
            .collect();
        let (near0, sized0) = condition_counts(before, self.eg);
        let (near1, sized1) = condition_counts(&after, self.eg);
        near1 >= near0 && sized1 >= sized0
    }

    /// The free neighbours of the free nodes among `live` that are not in it, sorted: the
    /// ring [`Topology::relax_wide`] moves.
    fn ring(&self, live: &[u32]) -> Vec<u32> {
        let mut ring: Vec<u32> = Vec::new();
        for &v in live {
            if (v as usize) < self.frozen {
                continue;
            }
            for k in self.neighbours(v as usize) {
                if (k as usize) >= self.frozen && !live.contains(&k) {
                    ring.push(k);
                }
            }
        }
        ring.sort_unstable();
        ring.dedup();
        ring
    }

    /// The last try of [`Topology::attempt`] for a look-ahead sequence that gives a loop
    /// node an edge, from the touched nodes' (`live`) start: they and their free
    /// neighbours (`ring`) moved toward their neighbours' mean together, then each by the
    /// max-min compass search, judged as [`Topology::relax_wide`] judges (every element
    /// around both, against the same elements before the change, the condition counts
    /// held). Returns whether it is kept; if not, the ring is back where it was and the
    /// caller restores the rest.
    ///
    /// Such a sequence moves a defect onto the loop (a hole node with a second interior
    /// edge, a box corner), and the quads that then reach the loop node were the second
    /// row's: their far corners must come a row nearer, which the touched nodes' own
    /// relaxation cannot do while the ring stays (on caxif_as1_lbracket_face1 a move
    /// removing three irregular nodes left its hole quad's longest edge 1.43 Eg, score
    /// 0.470 against 0.497 before). Measured over the 32 example faces: irregular interior
    /// nodes 1 385 -> 1 377 (caxif_as1_plate_face1 53 -> 46, e_panel 437 -> 436), no face
    /// with more triangles or failures or a lower condition number in mesh_faces,
    /// pipeline_faces or irregular_faces; of 58 tries 3 kept, for the mesher's instructions
    /// 2 121.3 -> 2 151.7 M (+1.4 %, quick-profile callgrind of mesh_faces). The targets
    /// of the hole defects, caxif_as1_lbracket_face1 and sw_sheet_assy_face1589, are not
    /// among the changed faces: there the sequences onto the hole fail the screen
    /// ([`Topology::plausible`]; let through, this try refuses them too), and a single
    /// move that would remove three, given this try, is refused on the condition counts
    /// (M_ang's near-right-angled elements 5 -> 1 of 22 around it: the first box corner
    /// leaves its neighbours off right angles until the others are made). The same try
    /// for the single moves too: also
    /// 1 377, but abc_0_13_face15's pipeline condition number 0.234 -> 0.215; for every
    /// refused operation, loop or not, 1 371 and two faces lower (exhaust_face5 0.748 ->
    /// 0.740); two rings instead of one 1 381, two rounds of the max-min search 1 374,
    /// each with a face lower (nx_piattello_face11 0.333 -> 0.301 with two rounds);
    /// without the condition counts 1 370, but caxif_as1_lbracket_face2 0.880 -> 0.838.
    fn relax_together(
        &mut self,
        live: &[u32],
        ring: &[u32],
        before: &[PointBuf],
        before_limits: &Limits,
    ) -> bool {
        self.relax_ring(live, ring, before, before_limits, true, true)
    }

    /// The shapes `before` (around the touched nodes `live`, before the change) with
    /// those of the elements around `ring` that have no live corner (unchanged by the
    /// operation, whose touched nodes that are not live have no element left), and the
    /// limits of them all, from `before_limits` (those of `before`): sums and a minimum,
    /// so the same values as over all of them at once.
    fn with_ring(
        &self,
        live: &[u32],
        ring: &[u32],
        before: &[PointBuf],
        before_limits: &Limits,
        strict: bool,
    ) -> (SmallVec<[PointBuf; 64]>, Limits) {
        let extra = self.ring_extra(live, ring);
        let all = before.iter().chain(extra.iter()).copied().collect();
        let limits = before_limits.and(&Limits::before(&extra, self.eg, &self.keep_level, strict));
        (all, limits)
    }

    /// The elements around `ring` with no corner in `live`, as [`Topology::with_ring`] adds
    /// them.
    fn ring_extra(&self, live: &[u32], ring: &[u32]) -> SmallVec<[PointBuf; 32]> {
        self.around(ring)
            .iter()
            .filter(|&&ei| {
                !corners(&self.elements[ei as usize])
                    .iter()
                    .any(|k| live.contains(k))
            })
            .map(|&ei| self.points(&self.elements[ei as usize]))
            .collect()
    }

    /// The floor of [`Topology::with_ring`]'s limits, from `floor` (that of the shapes
    /// before): the same minimum, without the failure counts.
    fn wide_floor(&self, live: &[u32], ring: &[u32], floor: f64) -> f64 {
        let extra = self.ring_extra(live, ring);
        floor.min(worst_below(&extra, self.eg, KEEP_SCORE, &self.keep_level))
    }

    /// The second try of [`Topology::attempt`] once relaxing only the touched nodes
    /// (`live`) failed, from where that left them ([`Topology::relax_within`] with
    /// `finish`): their free neighbours (`ring`) each moved by the max-min compass search
    /// only, judged over every element around both against the same elements before the
    /// change (`before`, around the touched nodes, and the unchanged ones around the
    /// ring), and kept only if no fewer of those elements count toward eq. 18's M_ang and
    /// M_s ([`condition_counts`]). Returns whether it is kept; if not, the ring is back
    /// where it was and the caller restores the rest.
    ///
    /// Measured over the 32 example faces against the narrow relaxation alone: irregular
    /// interior nodes 1 503 -> 1 457, no face with more triangles or failures or a lower
    /// condition number. Without the M_ang / M_s check 1 394 (1 365 with the ring also
    /// pulled to its neighbours' mean), but the condition number fell on five faces
    /// (caxif_as1_lbracket_face2 0.857 -> 0.842 and 0.837, b_lbracket 0.854 -> 0.845 and
    /// 0.837) and voron20 and rotor_face128 got triangles or failures more. A ring of the
    /// refused element's free corners only: 1 462, and five faces worse.
    fn relax_wide(
        &mut self,
        live: &[u32],
        ring: &[u32],
        before: &[PointBuf],
        before_limits: &Limits,
        strict: bool,
    ) -> bool {
        self.relax_ring(live, ring, before, before_limits, strict, false)
    }

    /// [`Topology::relax_together`] (`together`: every node of `live` and `ring` pulled to
    /// its neighbours' mean, then the max-min search, from the same start) or
    /// [`Topology::relax_wide`] (the ring only searched, the live nodes where the first
    /// try left them), judged against `before` and the unchanged elements around the ring
    /// ([`Topology::with_ring`]); the ring is put back if refused.
    fn relax_ring(
        &mut self,
        live: &[u32],
        ring: &[u32],
        before: &[PointBuf],
        before_limits: &Limits,
        strict: bool,
        together: bool,
    ) -> bool {
        let ring_at: SmallVec<[DVec2; 16]> = ring.iter().map(|&v| self.nodes[v as usize]).collect();
        let (all, limits) = self.with_ring(live, ring, before, before_limits, strict);
        let mut vs: Vec<u32> = live.to_vec();
        vs.extend_from_slice(ring);
        let region = self.around(&vs);
        // Together: all of `vs` get the mean sweeps, nothing done yet; wide: the live nodes'
        // moves (and sweeps) are made already, the ring goes on from there.
        let (lap, done) = if together {
            (vs.len(), 0)
        } else {
            (live.len(), live.len())
        };
        if self
            .relax_within(&vs, lap, &region, &limits, done, None, None, None)
            .is_ok()
            && self.keeps_condition(&all, &region)
        {
            return true;
        }
        for (&v, &p) in ring.iter().zip(&ring_at) {
            self.nodes[v as usize] = p;
        }
        false
    }
}

/// The two quads on each side of every edge shared by two live quads with an end of
/// screening valence 5 or more (only such an end can lose an edge to gain), in edge order.
fn quad_pairs(t: &Topology) -> Vec<(u32, u32, usize, usize)> {
    let mut sides: Vec<(u32, u32, usize)> = Vec::new();
    for (ei, e) in t.elements.iter().enumerate() {
        if !t.alive[ei] || corner_count(e) != 4 {
            continue;
        }
        for k in 0..4 {
            let (a, b) = (e[k], e[(k + 1) % 4]);
            if t.valence_now[a as usize].max(t.valence_now[b as usize]) >= 5 {
                sides.push((a.min(b), a.max(b), ei));
            }
        }
    }
    sides.sort_unstable();
    sides
        .windows(2)
        .filter(|w| (w[0].0, w[0].1) == (w[1].0, w[1].1))
        .map(|w| (w[0].0, w[0].1, w[0].2, w[1].2))
        .collect()
}

/// Rotates `e` so that it starts at node `v`.
fn starting_at(e: &Element, v: u32) -> Option<[u32; 4]> {
    let at = e.iter().position(|&k| k == v)?;
    Some(std::array::from_fn(|j| e[(at + j) % 4]))
}

fn try_collapse(t: &mut Topology, ei: usize) -> bool {
    let e = t.elements[ei];
    for d in 0..2 {
        let (a, b, c, dd) = (e[d], e[d + 1], e[(d + 2) % 4], e[(d + 3) % 4]);
        if (a as usize) < t.frozen || (c as usize) < t.frozen {
            continue;
        }
        if t.valence_now[a as usize] != 3 || t.valence_now[c as usize] != 3 {
            continue;
        }
        // No other element may hold both: merging would fold it.
        if t.uses[a as usize]
            .iter()
            .any(|&x| x as usize != ei && t.uses[c as usize].contains(&x))
        {
            continue;
        }
        let mut changes = vec![(ei, [NO_NODE; 4], false)];
        for &x in &t.uses[c as usize] {
            if x as usize == ei {
                continue;
            }
            let mut el = t.elements[x as usize];
            for k in el.iter_mut() {
                if *k == c {
                    *k = a;
                }
            }
            changes.push((x as usize, el, true));
        }
        let mid = 0.5 * (t.nodes[a as usize] + t.nodes[c as usize]);
        if t.attempt(&changes, &[(a, mid)], &[a, b, dd, c], false, false, None) {
            return true;
        }
    }
    false
}

/// The two rotations of the edge (u, w) between quads `q1` and `q2`: the new quads and
/// the nodes whose valence changes.
fn rotations(t: &Topology, u: u32, w: u32, q1: usize, q2: usize) -> Option<[[Element; 2]; 2]> {
    // q1 = [u, w, x1, x2] and q2 = [w, u, y1, y2] counter-clockwise, or the other way round.
    let (q1, q2) = if starting_at(&t.elements[q1], u)?[1] == w {
        (q1, q2)
    } else {
        (q2, q1)
    };
    let [_, w1, x1, x2] = starting_at(&t.elements[q1], u)?;
    let [_, u2, y1, y2] = starting_at(&t.elements[q2], w)?;
    if w1 != w || u2 != u {
        return None;
    }
    let hex = [u, y1, y2, w, x1, x2];
    for i in 0..6 {
        for j in i + 1..6 {
            if hex[i] == hex[j] {
                return None;
            }
        }
    }
    Some([
        [[y1, y2, w, x1], [x1, x2, u, y1]],
        [[y2, w, x1, x2], [x2, u, y1, y2]],
    ])
}

/// What rotation `option` of the edge (u, w) would gain by the screening valences:
/// irregular free nodes among the four whose valence changes, before less after.
fn rotation_gain(t: &Topology, u: u32, w: u32, new: [u32; 2]) -> i32 {
    let irr = |v: u32, val: u32| (v as usize >= t.frozen && val != 4) as i32;
    let val = |v: u32| t.valence_now[v as usize];
    let before =
        irr(u, val(u)) + irr(w, val(w)) + irr(new[0], val(new[0])) + irr(new[1], val(new[1]));
    let after = irr(u, val(u) - 1)
        + irr(w, val(w) - 1)
        + irr(new[0], val(new[0]) + 1)
        + irr(new[1], val(new[1]) + 1);
    before - after
}

fn try_rotation(t: &mut Topology, u: u32, w: u32, q1: usize, q2: usize, option: usize) -> bool {
    let Some(options) = rotations(t, u, w, q1, q2) else {
        return false;
    };
    let [n1, n2] = options[option];
    // The new diagonal's ends are n1[0] and n1[3]; they must not be joined already.
    let (p, q) = (n1[0], n1[3]);
    if t.joined(p as usize, q) {
        return false;
    }
    let mut touched: Vec<u32> = n1.iter().chain(n2.iter()).copied().collect();
    touched.sort_unstable();
    touched.dedup();
    // `rotations` orders q1 before q2 by which holds u -> w; either way the pair is
    // replaced.
    t.attempt(
        &[(q1, n1, true), (q2, n2, true)],
        &[],
        &touched,
        false,
        false,
        None,
    )
}

/// A move the look-ahead strings together: an edge rotation (the quads `q`, their new
/// corners `new`, the edge's ends `ends` that lose an edge, the new diagonal's `diag` that
/// gain one, the hexagon `hex`), or a diamond collapse of quad `q[0]` merging `gone` into
/// `keep`, whose other corners `sides` lose an edge.
#[derive(Clone, Copy)]
enum Move {
    Rotate {
        q: [usize; 2],
        new: [Element; 2],
        ends: [u32; 2],
        diag: [u32; 2],
        hex: [u32; 6],
    },
    Collapse {
        q: usize,
        keep: u32,
        gone: u32,
        sides: [u32; 2],
    },
}

/// A sequence of moves found by the look-ahead, in the form [`Topology::attempt`] takes.
/// Inline up to what [`LOOKAHEAD_DEPTH`] and [`SECOND_PASS`]'s three moves give (two
/// changes and six touched nodes a rotation, a collapse's quad and the few around its
/// merged node, one move): the search gathers up to 16 sequences per start node and
/// tries at most 8, and heap lists per sequence were most of its cost.
#[derive(Default)]
struct Plan {
    gain: i32,
    changes: SmallVec<[(usize, Element, bool); 12]>,
    moves: SmallVec<[(u32, DVec2); 1]>,
    touched: SmallVec<[u32; 24]>,
}

/// The moves [`Topology::moves_fixing`] finds from a few nodes, inline up to what a
/// valence-6 node or a valence-3 node's edges give.
type Moves = SmallVec<[Move; 16]>;

/// Moves in a look-ahead sequence at most: the last lowers the irregular count, the ones
/// before leave it as it is (a 3-5 pair carried one edge on). Three (measured with eight
/// tries from every irregular node) regularized more nodes on some faces and fewer on
/// others, the greedy order deciding which sequences block which: b_lbracket irregular
/// 12.1 -> 12.7 %, e_panel 5.2 -> 5.0 %, d_irregular two failing elements more.
const LOOKAHEAD_DEPTH: usize = 2;

/// Sequences tried with the geometric checks per start node at most, the larger gain
/// first: the rest of the search is on valences alone. Eight kept 91 sequences on the
/// example faces, three 78, for about a third less of the look-ahead's work.
const LOOKAHEAD_TRIES: usize = 3;

/// One look-ahead pass over the free valence-3 nodes ([`try_lookahead`]): sequences of up
/// to `depth` moves, at most `found` of them gathered per start node and the `tries` of
/// larger gain given the geometric checks, kept with `keep_condition` only if they leave
/// no fewer elements counting toward eq. 18's M_ang and M_s ([`Topology::attempt`]).
#[derive(Clone, Copy)]
struct LookAhead {
    depth: usize,
    tries: usize,
    found: usize,
    keep_condition: bool,
    /// Whether a sequence of three moves may have its first leave one irregular node
    /// more, for a last move that removes two or more.
    deficit: bool,
}

/// The first look-ahead pass ([`LOOKAHEAD_DEPTH`], [`LOOKAHEAD_TRIES`]). Its sequences
/// are not held to the condition counts: with that test, irregular interior nodes on the
/// example faces went 1 457 -> 1 552 and eight faces ended with a lower condition number
/// (the orthogonalization after the cleanup finishes shapes a sequence leaves off right
/// angles).
const FIRST_PASS: LookAhead = LookAhead {
    depth: LOOKAHEAD_DEPTH,
    tries: LOOKAHEAD_TRIES,
    found: 4 * LOOKAHEAD_TRIES,
    keep_condition: false,
    deficit: false,
};

/// The second pass, on what the first leaves: sequences of up to three moves (a 3-5 pair
/// carried two edges on, or two pairs carried toward each other), held to the condition
/// counts. Measured over the 32 example faces after the first pass: irregular interior
/// nodes 1 457 -> 1 424, no face with more triangles or failures or a lower condition
/// number. Without the condition test 1 394, but sw_sheet_assy_face1599's condition
/// number 0.819 -> 0.814; at depth 3 in the first pass instead (8 tries) 1 400 and three
/// faces lower (b_lbracket 0.854 -> 0.852, c_arcstrip 0.755 -> 0.750, face1599 0.814).
/// Here 8 tries of at most 16 sequences gathered give the meshes of 12 of 32 bit for bit
/// with fewer checks; 8 of 12 1 426, 6 of 32 1 428. Depth 4 (24 tries of 64) 1 410 with
/// no face worse, but the valence cleanup's instructions up 68 %, the mesher's 18 %.
/// With a first move that leaves one irregular node more (`deficit`, a 3-5 pair split to
/// meet two others, on the retry of [`RETRY_ROUNDS`]): 1 391 -> 1 385, mesh_faces
/// triangles 82 -> 78 (voron_mic6_bed300_face20 4 -> 0), any 872 -> 871, no face worse,
/// no condition number lower, for the mesher's instructions 2 485 -> 2 513 M (+1.1 %).
const SECOND_PASS: LookAhead = LookAhead {
    depth: 3,
    tries: 8,
    found: 16,
    keep_condition: true,
    deficit: true,
};

/// Failing elements more than before that a sequence may leave after the
/// mean-of-neighbours sweeps alone and still be given the max-min search
/// ([`Topology::plausible`]): of the sequences the full checks kept, 7 in 104 were above
/// 2 there, of those they refused, 1 037 in 1 649.
const SCREEN_FAILURES: usize = 2;

/// How far below the worst score the full checks ask for a sequence's worst element may
/// be after the mean-of-neighbours sweeps alone and still be given the max-min search:
/// of the sequences the full checks kept, 4 in 95 were further below there, of those
/// they refused, 110 in 342.
const SCREEN_SCORE: f64 = 0.3;

impl Topology<'_> {
    fn irr_at(&self, v: u32, val: u32) -> i32 {
        (v as usize >= self.frozen && val != 4) as i32
    }

    /// Irregular free nodes the move removes, by the screening valences (exact while the
    /// look-ahead runs: it keeps them up to date).
    fn move_gain(&self, m: &Move) -> i32 {
        let val = |v: u32| self.valence_now[v as usize];
        match *m {
            Move::Rotate { ends, diag, .. } => {
                let mut g = 0;
                for v in ends {
                    g += self.irr_at(v, val(v)) - self.irr_at(v, val(v) - 1);
                }
                for v in diag {
                    g += self.irr_at(v, val(v)) - self.irr_at(v, val(v) + 1);
                }
                g
            }
            Move::Collapse {
                keep, gone, sides, ..
            } => {
                let mut g = self.irr_at(keep, val(keep)) + self.irr_at(gone, val(gone))
                    - self.irr_at(keep, val(keep) + val(gone) - 2);
                for v in sides {
                    g += self.irr_at(v, val(v)) - self.irr_at(v, val(v) - 1);
                }
                g
            }
        }
    }

    /// Whether every free node the move changes stays at valence 3..5.
    fn move_in_range(&self, m: &Move) -> bool {
        let ok = |v: u32, val: u32| (v as usize) < self.frozen || (3..=5).contains(&val);
        let val = |v: u32| self.valence_now[v as usize];
        match *m {
            Move::Rotate { ends, diag, .. } => {
                ends.iter().all(|&v| ok(v, val(v) - 1)) && diag.iter().all(|&v| ok(v, val(v) + 1))
            }
            Move::Collapse { sides, .. } => sides.iter().all(|&v| ok(v, val(v) - 1)),
        }
    }

    /// The other element on the edge (a, b) of element `ei`, if there is one.
    fn across(&self, ei: usize, a: u32, b: u32) -> Option<usize> {
        self.uses[a as usize]
            .iter()
            .map(|&x| x as usize)
            .find(|&x| x != ei && self.elements[x].contains(&b))
    }

    /// The moves that bring the irregular free node `v` one edge nearer valence 4,
    /// appended to `out` in element order: above 4, the rotations of its edges; at 3, the
    /// rotations that end a new diagonal at it and the collapses of its quads with the
    /// opposite corner also at 3. `skip` is a quad pair not to rotate again. (A move that
    /// regularizes none of the nodes the search follows is one the single-move passes
    /// see.)
    fn moves_fixing(&self, v: u32, skip: [usize; 2], out: &mut Moves) {
        let val = self.valence_now[v as usize];
        if (v as usize) < self.frozen || val == 4 || val == 0 {
            return;
        }
        for &ei in &self.uses[v as usize] {
            let ei = ei as usize;
            let e = self.elements[ei];
            if corner_count(&e) != 4 {
                continue;
            }
            let Some(s) = starting_at(&e, v) else {
                continue;
            };
            let opposite = [(s[1], s[2]), (s[2], s[3])];
            let edges: &[(u32, u32)] = if val > 4 { &[(s[0], s[1])] } else { &opposite };
            for &(a, b) in edges {
                let Some(x) = self.across(ei, a, b) else {
                    continue;
                };
                if corner_count(&self.elements[x]) != 4 || [ei.min(x), ei.max(x)] == skip {
                    continue;
                }
                let Some(options) = rotations(self, a, b, ei, x) else {
                    continue;
                };
                for [n1, n2] in options {
                    let diag = [n1[0], n1[3]];
                    if val < 4 && !diag.contains(&v) {
                        continue;
                    }
                    out.push(Move::Rotate {
                        q: [ei, x],
                        new: [n1, n2],
                        ends: [a, b],
                        diag,
                        hex: [n1[0], n1[1], n1[2], n1[3], n2[1], n2[2]],
                    });
                }
            }
            let c = s[2];
            if val == 3 && c as usize >= self.frozen && self.valence_now[c as usize] == 3 {
                out.push(Move::Collapse {
                    q: ei,
                    keep: v,
                    gone: c,
                    sides: [s[1], s[3]],
                });
            }
        }
    }

    /// The element changes, node moves and touched nodes of `m` on the current topology,
    /// or None where it cannot be made (the new diagonal is an edge already, or the
    /// collapse would fold an element holding both merged nodes).
    fn move_changes(&self, m: &Move, plan: &mut Plan) -> bool {
        match *m {
            Move::Rotate {
                q, new, diag, hex, ..
            } => {
                if self.joined(diag[0] as usize, diag[1]) {
                    return false;
                }
                plan.changes.push((q[0], new[0], true));
                plan.changes.push((q[1], new[1], true));
                plan.touched.extend_from_slice(&hex);
            }
            Move::Collapse {
                q,
                keep,
                gone,
                sides,
            } => {
                if self.uses[keep as usize]
                    .iter()
                    .any(|&x| x as usize != q && self.uses[gone as usize].contains(&x))
                {
                    return false;
                }
                plan.changes.push((q, [NO_NODE; 4], false));
                for &x in &self.uses[gone as usize] {
                    if x as usize == q {
                        continue;
                    }
                    let mut el = self.elements[x as usize];
                    for k in el.iter_mut() {
                        if *k == gone {
                            *k = keep;
                        }
                    }
                    plan.changes.push((x as usize, el, true));
                }
                let mid = 0.5 * (self.nodes[keep as usize] + self.nodes[gone as usize]);
                plan.moves.push((keep, mid));
                plan.touched
                    .extend_from_slice(&[keep, sides[0], sides[1], gone]);
            }
        }
        true
    }

    /// Applies rotation `m` to the topology and the screening valences, for the search
    /// only; returns what [`Topology::untry`] needs to take it back.
    fn try_rotate(&mut self, m: &Move) -> [(usize, Element); 2] {
        let Move::Rotate {
            q, new, ends, diag, ..
        } = *m
        else {
            unreachable!("only rotations are tried ahead");
        };
        let old = [(q[0], self.elements[q[0]]), (q[1], self.elements[q[1]])];
        self.set_element(q[0], new[0], true);
        self.set_element(q[1], new[1], true);
        for v in ends {
            self.valence_now[v as usize] -= 1;
        }
        for v in diag {
            self.valence_now[v as usize] += 1;
        }
        old
    }

    fn untry(&mut self, m: &Move, old: [(usize, Element); 2]) {
        let Move::Rotate { ends, diag, .. } = *m else {
            unreachable!("only rotations are tried ahead");
        };
        for &(ei, e) in old.iter().rev() {
            self.set_element(ei, e, true);
        }
        for v in ends {
            self.valence_now[v as usize] += 1;
        }
        for v in diag {
            self.valence_now[v as usize] -= 1;
        }
    }

    /// Whether `plan`, its free nodes moved to their neighbours' mean, leaves every
    /// element around it convex, none below score 0 and at most [`SCREEN_FAILURES`]
    /// failing elements more: sequences touch more nodes than single moves and most fail
    /// the checks, which this finds without [`Topology::attempt`]'s max-min search (the
    /// costly part). Of the sequences the full checks kept on the example faces, 2 in 104
    /// had an element below score 0 here. Leaves the mesh as it was; returns, if
    /// plausible, where the sweeps left the live nodes (what [`Topology::attempt`]'s
    /// sweeps give from the same positions).
    fn plausible(&mut self, plan: &Plan) -> Option<Swept> {
        let els: Vec<usize> = plan.changes.iter().map(|c| c.0).collect();
        let undo = self.snapshot(&plan.touched, &els);
        for &(ei, e, alive) in &plan.changes {
            self.set_element(ei, e, alive);
        }
        for &(v, p) in &plan.moves {
            self.nodes[v as usize] = p;
        }
        let live: Vec<u32> = plan
            .touched
            .iter()
            .copied()
            .filter(|&v| !self.uses[v as usize].is_empty())
            .collect();
        let swept = self.laplacian(&live);
        let region = self.around(&live);
        // Convexity and a score of at least 0 first, on the changed mesh; the limits that
        // need the shapes before, on copies of the relaxed shapes.
        let eg = self.eg;
        let mut after: SmallVec<[PointBuf; 32]> = SmallVec::new();
        let mut fit = true;
        for &ei in &region {
            let p = self.points(&self.elements[ei as usize]);
            if !self.element_valid(ei as usize) || below(&p, eg, &self.zero_level) {
                fit = false;
                break;
            }
            after.push(p);
        }
        self.restore(undo);
        if !fit {
            return None;
        }
        let before: SmallVec<[PointBuf; 32]> = self
            .around(&plan.touched)
            .iter()
            .map(|&ei| self.points(&self.elements[ei as usize]))
            .collect();
        let allowed = before.iter().filter(|p| fails_any(p, eg)).count() + SCREEN_FAILURES;
        // At least 0 (above) and at least the floor: the higher of the two.
        let floor =
            (worst_below(&before, eg, KEEP_SCORE, &self.keep_level) - SCREEN_SCORE).max(0.0);
        let level = Level::new(floor);
        let mut fails = 0;
        for p in &after {
            if below(p, eg, &level) {
                return None;
            }
            fails += fails_any(p, eg) as usize;
            if fails > allowed {
                return None;
            }
        }
        Some(swept)
    }

    /// Depth-first search for move sequences from the nodes `at`: every move but the
    /// last must leave the irregular count at `gain` (0), the last must lower it. The
    /// prefix of moves applied so far is in `prefix` (applied to the topology); complete
    /// sequences go to `found`, up to its cap.
    fn search(
        &mut self,
        at: &[u32],
        skip: [usize; 2],
        depth: usize,
        gain: i32,
        prefix: &mut Plan,
        found: &mut Found,
    ) {
        let mut cands = Moves::new();
        for &v in at {
            self.moves_fixing(v, skip, &mut cands);
        }
        for m in cands {
            if found.plans.len() >= found.cap {
                return;
            }
            let g = self.move_gain(&m);
            if gain + g > 0 {
                if !self.move_in_range(&m) {
                    continue;
                }
                // The last move on the prefix, copied out only if it can be made.
                let (nc, nm, nt) = (
                    prefix.changes.len(),
                    prefix.moves.len(),
                    prefix.touched.len(),
                );
                if self.move_changes(&m, prefix) {
                    // `touched` sorted and deduplicated only for the plans tried
                    // (try_lookahead).
                    found.plans.push(Plan {
                        gain: gain + g,
                        changes: prefix.changes.clone(),
                        moves: prefix.moves.clone(),
                        touched: prefix.touched.clone(),
                    });
                }
                prefix.changes.truncate(nc);
                prefix.moves.truncate(nm);
                prefix.touched.truncate(nt);
            } else if depth > 1 && (gain + g == 0 || (gain + g == -1 && depth > 2 && self.deficit))
            {
                let Move::Rotate { q, ends, diag, .. } = m else {
                    continue;
                };
                if !self.move_in_range(&m) {
                    continue;
                }
                let (nc, nm, nt) = (
                    prefix.changes.len(),
                    prefix.moves.len(),
                    prefix.touched.len(),
                );
                if !self.move_changes(&m, prefix) {
                    continue;
                }
                let old = self.try_rotate(&m);
                let next = [ends[0], ends[1], diag[0], diag[1]];
                let pair = [q[0].min(q[1]), q[0].max(q[1])];
                self.search(&next, pair, depth - 1, gain + g, prefix, found);
                self.untry(&m, old);
                prefix.changes.truncate(nc);
                prefix.moves.truncate(nm);
                prefix.touched.truncate(nt);
            }
        }
    }
}

/// The sequences a look-ahead search found, and how many it gathers at most.
struct Found {
    plans: Vec<Plan>,
    cap: usize,
}

/// A hash of a sequence's element changes (a collision only skips a sequence).
fn plan_key(plan: &Plan) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    plan.changes.hash(&mut h);
    h.finish()
}

/// Look-ahead from the irregular free node `v`: sequences of moves that lower the
/// irregular count only at their last move, tried the larger gain first (then in the
/// order found) through [`Topology::plausible`] and [`Topology::attempt`]'s checks, the
/// strict ones (no criterion fails more, nothing outside the angle limits). Returns
/// whether one was kept.
fn try_lookahead(t: &mut Topology, v: u32, pass: LookAhead, tried: &mut HashSet<u64>) -> bool {
    t.deficit = pass.deficit;
    let mut found = Found {
        plans: Vec::with_capacity(pass.found),
        cap: pass.found,
    };
    let mut prefix = Plan::default();
    t.search(
        &[v],
        [usize::MAX; 2],
        pass.depth,
        0,
        &mut prefix,
        &mut found,
    );
    found.plans.sort_by_key(|p| std::cmp::Reverse(p.gain));
    for mut plan in found.plans.into_iter().take(pass.tries) {
        // The same sequence is found again from the pair's other node.
        if !tried.insert(plan_key(&plan)) {
            continue;
        }
        plan.touched.sort_unstable();
        plan.touched.dedup();
        let Some(swept) = t.plausible(&plan) else {
            continue;
        };
        if t.attempt(
            &plan.changes,
            &plan.moves,
            &plan.touched,
            true,
            pass.keep_condition,
            Some(&swept),
        ) {
            return true;
        }
    }
    false
}

/// Lowers the count of irregular free nodes (ids from `frozen` on) of the mesh in place
/// (module doc). Nodes merged away are left unused ([`super::cleanup::drop_unused_nodes`]);
/// `elements` is compacted.
pub fn regularize(
    nodes: &mut [DVec2],
    elements: &mut Vec<Element>,
    frozen: usize,
    eg: f64,
) -> ValenceStats {
    let mut uses: Vec<Uses> = vec![Uses::new(); nodes.len()];
    for (ei, e) in elements.iter().enumerate() {
        for &k in corners(e) {
            uses[k as usize].push(ei as u32);
        }
    }
    let n = elements.len();
    let n_nodes = nodes.len();
    let mut t = Topology {
        nodes,
        elements: std::mem::take(elements),
        alive: vec![true; n],
        uses,
        valence_now: Vec::new(),
        dirty: vec![false; n_nodes],
        dirty_next: vec![false; n_nodes],
        moving: vec![false; n_nodes],
        frozen,
        eg,
        keep_level: Level::new(KEEP_SCORE),
        zero_level: Level::new(0.0),
        raise_rounds: RAISE_ROUNDS,
        progress: Progress::default(),
        deficit: false,
        // Room for the searches of a typical face (about 210 per call over the example
        // faces): growing the table rehashes every key met so far.
        raised: RaiseMemo::with_capacity_and_hasher(MEMO_ROOM, Default::default()),
    };
    t.valence_now = (0..t.nodes.len()).map(|v| t.valence(v) as u32).collect();
    let mut stats = ValenceStats::default();
    for pass in 0..PASSES {
        let mut changed = 0;
        // After the first pass, only candidates next to a change: the others would be
        // refused again.
        let open = |t: &Topology, e: &Element| {
            pass == 0 || corners(e).iter().any(|&k| t.dirty[k as usize])
        };
        for ei in 0..t.elements.len() {
            if t.alive[ei]
                && corner_count(&t.elements[ei]) == 4
                && open(&t, &t.elements[ei])
                && try_collapse(&mut t, ei)
            {
                stats.collapses += 1;
                changed += 1;
            }
        }
        // Rotations by screening gain, the largest first (edge order among equals).
        let mut candidates: Vec<(i32, u32, u32, usize, usize, usize)> = Vec::new();
        for (u, w, q1, q2) in quad_pairs(&t) {
            if !open(&t, &t.elements[q1]) && !open(&t, &t.elements[q2]) {
                continue;
            }
            let Some(options) = rotations(&t, u, w, q1, q2) else {
                continue;
            };
            for (k, [n1, _]) in options.iter().enumerate() {
                let gain = rotation_gain(&t, u, w, [n1[0], n1[3]]);
                if gain > 0 {
                    candidates.push((gain, u, w, q1, q2, k));
                }
            }
        }
        candidates.sort_by_key(|c| std::cmp::Reverse(c.0));
        for (_, u, w, q1, q2, k) in candidates {
            // An earlier operation of this pass may have changed either quad.
            let still = |q: usize| {
                t.alive[q] && corner_count(&t.elements[q]) == 4 && {
                    let c = &t.elements[q];
                    c.contains(&u) && c.contains(&w)
                }
            };
            if still(q1) && still(q2) && try_rotation(&mut t, u, w, q1, q2, k) {
                stats.rotations += 1;
                changed += 1;
            }
        }
        if changed == 0 {
            break;
        }
        std::mem::swap(&mut t.dirty, &mut t.dirty_next);
        t.dirty_next.iter_mut().for_each(|d| *d = false);
    }
    // Look-ahead for what single moves leave (module doc). The search reads the
    // screening valences as exact. It starts at the valence-3 nodes only: the 3-5 pairs
    // are found from either end, and starting at both kept 96 -> 104 sequences on the
    // example faces (eight tries, no screen) for twice the search.
    t.valence_now = (0..t.nodes.len()).map(|v| t.valence(v) as u32).collect();
    // A sequence refused in the first pass is not tried again in the second (`tried`):
    // retrying them gave the same meshes bit for bit on the example faces.
    let mut tried = HashSet::new();
    for pass in [FIRST_PASS, SECOND_PASS] {
        for v in frozen..t.nodes.len() {
            if t.valence_now[v] == 3 && try_lookahead(&mut t, v as u32, pass, &mut tried) {
                stats.lookaheads += 1;
            }
        }
    }
    let Topology {
        elements: els,
        alive,
        ..
    } = t;
    *elements = els
        .into_iter()
        .zip(alive)
        .filter_map(|(e, a)| a.then_some(e))
        .collect();
    stats
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::Face;
    use crate::mesh::check::check_mesh;
    use crate::mesh::cleanup::drop_unused_nodes;
    use crate::mesh::test_loops::unit_grid as grid;
    use crate::mesh::Mesh;

    fn irregular_count(nodes: &[DVec2], el: &[Element], frozen: usize) -> usize {
        let (valence, _) = crate::mesh::edge_valences(nodes.len(), el);
        valence[frozen..]
            .iter()
            .filter(|&&v| v != 0 && v != 4)
            .count()
    }

    fn check(nodes: &[DVec2], el: &[Element], frozen: usize) {
        let mut face = Face::new(1.0);
        face.outer = nodes[..frozen].to_vec();
        let mesh = Mesh {
            element_size: 1.0,
            nodes: nodes.to_vec(),
            elements: el.to_vec(),
            outer_nodes: (0..frozen as u32).collect(),
            ..Mesh::default()
        };
        check_mesh(&face, &mesh).unwrap();
    }

    #[test]
    fn a_diamond_is_collapsed_into_regular_nodes() {
        // The centre node of a 4 x 4 grid split into two valence-3 nodes joined through a
        // diamond quad to its north and south neighbours, which get valence 5.
        let (mut nodes, mut el, frozen, id) = grid(4);
        let m = id[2][2];
        let c = nodes.len() as u32;
        nodes.push(nodes[m as usize] + DVec2::new(0.3, 0.0));
        nodes[m as usize].x -= 0.3;
        for e in el.iter_mut() {
            let east = corners(e).iter().any(|&k| nodes[k as usize].x > 2.5);
            if east && e.contains(&m) {
                e.iter_mut().filter(|k| **k == m).for_each(|k| *k = c);
            }
        }
        el.push([m, id[2][1], c, id[2][3]]);
        check(&nodes, &el, frozen);
        assert_eq!(irregular_count(&nodes, &el, frozen), 4);
        let st = regularize(&mut nodes, &mut el, frozen, 1.0);
        assert_eq!(st.collapses, 1, "{st:?}");
        drop_unused_nodes(&mut nodes, &mut el, frozen);
        check(&nodes, &el, frozen);
        assert_eq!(irregular_count(&nodes, &el, frozen), 0);
        assert_eq!(el.len(), 16);
    }

    #[test]
    fn a_turned_edge_is_turned_back() {
        // The edge between two interior quads of a 4 x 4 grid turned to a diagonal of
        // their hexagon: its ends drop to valence 3, the diagonal's ends rise to 5.
        let (mut nodes, mut el, frozen, id) = grid(4);
        let (u, w) = (id[2][1], id[2][2]);
        let q1 = el
            .iter()
            .position(|e| e == &[id[1][1], u, w, id[1][2]])
            .unwrap();
        let q2 = el
            .iter()
            .position(|e| e == &[u, id[3][1], id[3][2], w])
            .unwrap();
        // Hexagon id[1][1], u, id[3][1], id[3][2], w, id[1][2]: diagonal id[1][1]-id[3][2].
        // u and w move off the diagonal's side so that both new quads are convex.
        el[q1] = [id[1][1], u, id[3][1], id[3][2]];
        el[q2] = [id[1][1], id[3][2], w, id[1][2]];
        nodes[u as usize].y -= 0.25;
        nodes[w as usize].y += 0.25;
        check(&nodes, &el, frozen);
        let before = irregular_count(&nodes, &el, frozen);
        assert_eq!(before, 4);
        let st = regularize(&mut nodes, &mut el, frozen, 1.0);
        assert!(st.rotations >= 1, "{st:?}");
        check(&nodes, &el, frozen);
        assert_eq!(irregular_count(&nodes, &el, frozen), 0);
        // Loop nodes never move.
        let (fresh, ..) = grid(4);
        assert_eq!(nodes[..frozen], fresh[..frozen]);
    }

    /// Turns the edge (u, w) of `el` to one of its hexagon's other diagonals, as
    /// [`rotations`] numbers them; false where (u, w) is not between two quads.
    fn rotate(el: &mut [Element], u: u32, w: u32, option: usize) -> bool {
        let side = |a: u32, b: u32| {
            el.iter()
                .position(|e| starting_at(e, a).is_some_and(|s| s[1] == b))
        };
        let (Some(q1), Some(q2)) = (side(u, w), side(w, u)) else {
            return false;
        };
        let [_, _, x1, x2] = starting_at(&el[q1], u).unwrap();
        let [_, _, y1, y2] = starting_at(&el[q2], w).unwrap();
        let new = [
            [[y1, y2, w, x1], [x1, x2, u, y1]],
            [[y2, w, x1, x2], [x2, u, y1, y2]],
        ][option];
        el[q1] = new[0];
        el[q2] = new[1];
        true
    }

    /// Free nodes moved to their neighbours' mean until they settle.
    fn settle(nodes: &mut [DVec2], el: &[Element], frozen: usize) {
        let mut nb: Vec<Vec<u32>> = vec![Vec::new(); nodes.len()];
        for e in el {
            for k in 0..4 {
                nb[e[k] as usize].push(e[(k + 1) % 4]);
                nb[e[(k + 1) % 4] as usize].push(e[k]);
            }
        }
        for l in nb.iter_mut() {
            l.sort_unstable();
            l.dedup();
        }
        for _ in 0..200 {
            for v in frozen..nodes.len() {
                let m = nb[v].iter().map(|&k| nodes[k as usize]).sum::<DVec2>();
                nodes[v] = m / nb[v].len() as f64;
            }
        }
    }

    #[test]
    fn a_pair_carried_one_edge_on_meets_the_other_and_both_go() {
        // Two edges of an 8 x 8 grid turned one after the other, the second carrying one
        // of the first's 3-5 pairs a row on: four irregular nodes the single-move passes
        // leave as they are, and a two-move sequence removes.
        let (mut nodes, mut el, frozen, id) = grid(8);
        assert!(rotate(&mut el, id[3][3], id[4][3], 0));
        assert!(rotate(&mut el, id[3][4], id[4][4], 0));
        settle(&mut nodes, &el, frozen);
        check(&nodes, &el, frozen);
        assert_eq!(irregular_count(&nodes, &el, frozen), 4);
        let loops = nodes[..frozen].to_vec();
        let st = regularize(&mut nodes, &mut el, frozen, 1.0);
        assert_eq!(
            (st.collapses, st.rotations, st.lookaheads),
            (0, 0, 1),
            "{st:?}"
        );
        drop_unused_nodes(&mut nodes, &mut el, frozen);
        check(&nodes, &el, frozen);
        assert_eq!(irregular_count(&nodes, &el, frozen), 0);
        assert_eq!(nodes[..frozen], loops[..]);
    }

    /// The max-min compass search as it was before the positions left and the fixed
    /// corners ended it early ([`compass_raise`]): every candidate judged.
    fn compass_raise_plain(star: &[(PointBuf, u8)], from: DVec2, eg: f64) -> DVec2 {
        let with = |i: usize, p: DVec2| {
            let (mut q, at_v) = star[i];
            for k in 0..q.1 {
                if at_v & 1 << k != 0 {
                    q.0[k] = p;
                }
            }
            q
        };
        let worst = |p: DVec2| {
            (0..star.len()).fold((f64::INFINITY, 0), |w, i| {
                let s = score(&with(i, p), eg);
                if s < w.0 {
                    (s, i)
                } else {
                    w
                }
            })
        };
        let (mut pos, mut best) = (from, worst(from).0);
        let mut step = 0.2 * eg;
        while step >= 0.025 * eg {
            let centre = pos;
            let mut moved = false;
            for d in COMPASS {
                let p = centre + step * d;
                let (s, _) = worst(p);
                if s > best + 1e-9 {
                    (best, pos, moved) = (s, p, true);
                    break;
                }
            }
            if !moved {
                step *= 0.5;
            }
        }
        pos
    }

    #[test]
    fn the_compass_ends_where_judging_every_candidate_ends() {
        // Stars of a jittered unit grid's middle node: its four quads, or a triangle for
        // one of them (the quad split along a diagonal through the node), with the fixed
        // corners often far off right angles so that the search often stops on one.
        let mut seed = 7u64;
        let mut rnd = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut stopped, mut moved, mut capped) = (0, 0, 0);
        for case in 0..2000 {
            let jitter = if case % 2 == 0 { 0.25 } else { 0.6 };
            let mut g = [[DVec2::ZERO; 3]; 3];
            for (x, col) in g.iter_mut().enumerate() {
                for (y, c) in col.iter_mut().enumerate() {
                    let r = DVec2::new(rnd() - 0.5, rnd() - 0.5);
                    *c = DVec2::new(x as f64, y as f64) + jitter * r;
                }
            }
            let v = g[1][1];
            let quads = [
                [g[1][1], g[2][1], g[2][2], g[1][2]],
                [g[0][1], g[1][1], g[1][2], g[0][2]],
                [g[0][0], g[1][0], g[1][1], g[0][1]],
                [g[1][0], g[2][0], g[2][1], g[1][1]],
            ];
            let mut star: Vec<(PointBuf, u8)> = quads
                .iter()
                .map(|q| {
                    let at = q.iter().position(|&c| c == v).unwrap();
                    (PointBuf(*q, 4), 1u8 << at)
                })
                .collect();
            if case % 5 == 0 {
                // The first quad as two triangles at the node.
                let q = quads[0];
                star[0] = (PointBuf([q[0], q[1], q[2], DVec2::ZERO], 3), 1);
                star.push((PointBuf([q[0], q[2], q[3], DVec2::ZERO], 3), 1));
            }
            let eg = 0.8 + 0.4 * rnd();
            let plain = compass_raise_plain(&star, v, eg);
            let fast = compass_raise(&star, v, eg);
            assert!(same_bits(plain, fast), "case {case}: {plain} vs {fast}");
            moved += (plain != v) as usize;
            let fixed = star.iter().filter(|(q, _)| q.1 == 4).any(|(q, at_v)| {
                let far = (at_v.trailing_zeros() as usize + 2) % 4;
                let q = [q.0[0], q.0[1], q.0[2], q.0[3]];
                let best = star
                    .iter()
                    .map(|(p, _)| score(p, eg))
                    .fold(f64::INFINITY, f64::min);
                FixedCorner::of_quad(&q, far).refuses(&Level::new(best + 1e-9))
            });
            stopped += fixed as usize;
            // A long side away from the node ends it too, checked against a score of the
            // star with the node anywhere near.
            let best = star
                .iter()
                .map(|(p, _)| score(p, eg))
                .fold(f64::INFINITY, f64::min);
            let cap = star
                .iter()
                .map(|(q, at_v)| fixed_edge_bound(q, *at_v, eg))
                .fold(f64::INFINITY, f64::min);
            if cap < best + 1e-9 {
                capped += 1;
                for _ in 0..20 {
                    let p = v + 0.5 * DVec2::new(rnd() - 0.5, rnd() - 0.5);
                    let worst = (0..star.len())
                        .map(|i| {
                            let (mut q, at_v) = star[i];
                            for k in 0..q.1 {
                                if at_v & 1 << k != 0 {
                                    q.0[k] = p;
                                }
                            }
                            score(&q, eg)
                        })
                        .fold(f64::INFINITY, f64::min);
                    assert!(worst <= cap, "case {case}: {worst} above {cap}");
                }
            }
        }
        // No shortcut idle: searches that move, and stars a fixed corner or a fixed side
        // ends at once.
        assert!(
            moved > 500 && stopped > 10 && capped > 10,
            "moved {moved}, stopped {stopped}, capped {capped}"
        );
    }

    #[test]
    fn a_search_met_again_ends_where_it_ended() {
        // A node off its grid place: the relaxation's search from the same star, once
        // searched and once from the memo, ends at the same place bit for bit.
        let (mut nodes, el, frozen, id) = grid(4);
        let v = id[2][2] as usize;
        nodes[v] += DVec2::new(0.31, -0.17);
        let start = nodes[v];
        let mut t = topology(&mut nodes, el, frozen);
        assert!(t.raise_worst(v));
        let searched = t.nodes[v];
        assert_eq!(t.raised.len(), 1);
        t.nodes[v] = start;
        assert!(t.raise_worst(v));
        assert!(same_bits(t.nodes[v], searched));
        assert_eq!(t.raised.len(), 1);
    }

    /// The cleanup's view of `nodes` and `el` (Eg 1), as [`regularize`] sets it up.
    fn topology(nodes: &mut [DVec2], el: Vec<Element>, frozen: usize) -> Topology<'_> {
        let n = el.len();
        let mut uses: Vec<Uses> = vec![Uses::new(); nodes.len()];
        for (ei, e) in el.iter().enumerate() {
            for &k in corners(e) {
                uses[k as usize].push(ei as u32);
            }
        }
        let n_nodes = nodes.len();
        Topology {
            nodes,
            elements: el,
            alive: vec![true; n],
            uses,
            valence_now: Vec::new(),
            dirty: vec![false; n_nodes],
            dirty_next: vec![false; n_nodes],
            moving: vec![false; n_nodes],
            frozen,
            eg: 1.0,
            keep_level: Level::new(KEEP_SCORE),
            zero_level: Level::new(0.0),
            raise_rounds: RAISE_ROUNDS,
            progress: Progress::default(),
            deficit: false,
            raised: RaiseMemo::default(),
        }
    }

    #[test]
    fn a_relaxation_refused_for_good_is_refused_wherever_its_nodes_go() {
        // Jittered 4 x 4 grids (loop nodes too, so frozen corners go off their limits), a
        // random set of moving free nodes, a random floor, strict checks or not: wherever
        // the shortcut refuses, every random place of the moving nodes (near their start
        // and far off) leaves an element around them that relax_within refuses (not
        // convex, below the floor, or with the strict checks outside the angle limits).
        let mut rnd = crate::test_random::uniform(0x2545_f491_4f6c_dd1d);
        let (mut refused, mut kept) = (0, 0);
        for case in 0..800 {
            let (mut nodes, el, frozen, _) = grid(4);
            let jitter = 0.2 + 0.6 * rnd();
            for p in nodes.iter_mut() {
                *p += jitter * DVec2::new(rnd() - 0.5, rnd() - 0.5);
            }
            let n_nodes = nodes.len() as u32;
            let mut t = topology(&mut nodes, el, frozen);
            let live: Vec<u32> = (frozen as u32..n_nodes).filter(|_| rnd() < 0.4).collect();
            if live.is_empty() {
                continue;
            }
            let region = t.around(&live);
            let floor = -0.3 + 0.8 * rnd();
            let strict = case % 2 == 0;
            // No ring: with_ring's floor is `floor` itself (at most KEEP_SCORE).
            if !t.refused_for_good(&region, [&live, &[]], &live, &[], floor, strict) {
                kept += 1;
                continue;
            }
            refused += 1;
            let start: Vec<DVec2> = live.iter().map(|&v| t.nodes[v as usize]).collect();
            let level = Level::new(floor);
            for trial in 0..40 {
                let reach = if trial % 2 == 0 { 0.5 } else { 2.5 };
                for (&v, &p) in live.iter().zip(&start) {
                    t.nodes[v as usize] = p + reach * DVec2::new(rnd() - 0.5, rnd() - 0.5);
                }
                let fails = region.iter().any(|&ei| {
                    let p = t.points(&t.elements[ei as usize]);
                    !t.element_valid(ei as usize)
                        || below(&p, 1.0, &level)
                        || (strict && !angle_limits(p.len()).corners_within(&p))
                });
                assert!(fails, "case {case}, trial {trial}: no element refused");
            }
            assert!(t.moving.iter().all(|&m| !m), "case {case}: marks left");
        }
        // Both answers common on these grids.
        assert!(refused > 50 && kept > 200, "refused {refused}, kept {kept}");
    }

    #[test]
    fn a_regular_grid_is_left_alone() {
        let (mut nodes, mut el, frozen, _) = grid(5);
        let (n0, e0) = (nodes.clone(), el.clone());
        let st = regularize(&mut nodes, &mut el, frozen, 1.0);
        assert_eq!(st, ValenceStats::default());
        assert_eq!((nodes, el), (n0, e0));
    }
}
