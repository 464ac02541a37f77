//! The whole-mesh quality report: failure statistics per Table I criterion, the LS-DYNA time
//! step and the mesh condition number, in the JSON layout of ../shared/formats.md ("Quality
//! report").
//!
//! Conventions the definitions leave open, fixed here:
//! - A value fails when it is beyond its threshold by more than 1e-9 * max(|threshold|, s),
//!   s = Eg for lengths and 1 otherwise, so an element built at exactly the limit does not
//!   fail on a rounding error. A value that is not finite always fails.
//! - An inverted element (see `metrics`) fails every criterion that has a threshold and
//!   applies to its kind (quad or triangle), ranks worst in every `worst` list, and is
//!   counted in `inverted`. When the mesh has `xyz`, an element whose corners turn clockwise
//!   in (u, v) is inverted too: it is flipped against its neighbours on the surface.
//! - `min`, `max`, `mean` are over the finite values of the applicable elements.
//! - `worst` ranks inverted elements first, then by how far the value lies on the failing
//!   side (smallest first for a lower limit, largest first for an upper one), ties by lower id.
//! - A mesh evaluated with an element that refers to a missing node (impossible through
//!   `Mesh::from_parts`) counts that element as inverted instead of panicking.

use super::metrics::{condition_metrics, element_metrics, ConditionMetrics, ElementMetrics};
use super::thresholds::{ConditionWeights, Thresholds};
use crate::geom::predicates::orient;
use crate::mesh::{corners, Mesh};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::fmt::Write;

/// How many element ids each criterion's `worst` list holds at most.
pub const WORST_COUNT: usize = 10;

/// Statistics of one criterion over the elements it applies to. The default is a criterion
/// that nothing was measured for.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CriterionStats {
    /// The fail level in force, Eg already applied; `None` for a reported-only metric.
    pub threshold: Option<f64>,
    /// `None` when no element has a finite value of this metric.
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub mean: Option<f64>,
    /// Elements failing this criterion.
    pub failed: usize,
    /// `failed` as a percentage of all elements of the mesh.
    pub failed_percent: f64,
    /// Up to `WORST_COUNT` element ids, worst first.
    pub worst: Vec<usize>,
}

/// One entry per criterion of ../shared/quality.md, in its order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Criteria {
    pub min_length: CriterionStats,
    /// Reported only (no threshold); absent from the formats.md layout, so optional to read.
    #[serde(default)]
    pub min_edge: CriterionStats,
    pub max_edge: CriterionStats,
    /// Quads are held to the threshold; triangles are reported only (their angle limits
    /// apply instead).
    pub scaled_jacobian: CriterionStats,
    pub aspect_ratio: CriterionStats,
    pub warpage_deg: CriterionStats,
    pub skew_deg: CriterionStats,
    pub taper: CriterionStats,
    pub quad_min_angle_deg: CriterionStats,
    pub quad_max_angle_deg: CriterionStats,
    pub tria_min_angle_deg: CriterionStats,
    pub tria_max_angle_deg: CriterionStats,
}

/// The criterion names of `Criteria::iter`, in its order (bit order of `element_failures`).
pub const CRITERION_NAMES: [&str; CRITERION_COUNT] = [
    "min_length",
    "min_edge",
    "max_edge",
    "scaled_jacobian",
    "aspect_ratio",
    "warpage_deg",
    "skew_deg",
    "taper",
    "quad_min_angle_deg",
    "quad_max_angle_deg",
    "tria_min_angle_deg",
    "tria_max_angle_deg",
];

impl Criteria {
    /// Every criterion with its JSON name, in report order.
    pub fn iter(&self) -> [(&'static str, &CriterionStats); CRITERION_COUNT] {
        let stats = [
            &self.min_length,
            &self.min_edge,
            &self.max_edge,
            &self.scaled_jacobian,
            &self.aspect_ratio,
            &self.warpage_deg,
            &self.skew_deg,
            &self.taper,
            &self.quad_min_angle_deg,
            &self.quad_max_angle_deg,
            &self.tria_min_angle_deg,
            &self.tria_max_angle_deg,
        ];
        std::array::from_fn(|i| (CRITERION_NAMES[i], stats[i]))
    }
}

/// The side on which each criterion of `Criteria::iter` fails ("<": below its threshold).
const FAIL_SIDE: [&str; CRITERION_COUNT] =
    ["<", "<", ">", "<", ">", ">", ">", ">", "<", ">", "<", ">"];

/// The LS-DYNA critical time step of the mesh and the element that controls it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TimeStep {
    /// min over elements of min_length / sound speed.
    pub seconds: f64,
    pub element: usize,
}

/// The four terms of the mesh condition number (eq. 18), each in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ConditionTerms {
    /// M_ang: fraction of elements whose angles all lie within 10 degrees of ideal.
    pub angle: f64,
    /// M_s: fraction of elements whose mean edge length exceeds 0.9 Eg.
    pub size: f64,
    /// M_dist: harmonic mean of the scaled Jacobian (0 when any is <= 0 or any element is
    /// inverted).
    pub distortion: f64,
    /// M_qd: quad fraction.
    pub quad: f64,
}

/// Table I failure statistics of a mesh (`boximprint quality --json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QualityReport {
    pub elements: usize,
    pub quads: usize,
    pub triangles: usize,
    /// triangles / elements * 100 (0 for an empty mesh).
    pub tria_percent: f64,
    /// The triangle-percentage limit in force (Table I: 5). This and the other fields
    /// beyond the formats.md layout take their defaults when a report without them is read.
    #[serde(default = "default_tria_percent_threshold")]
    pub tria_percent_threshold: f64,
    /// Whether `tria_percent` exceeds its limit: the whole mesh fails this criterion.
    #[serde(default)]
    pub tria_percent_failed: bool,
    /// Inverted, concave or degenerate elements; a valid mesh has none.
    pub inverted: usize,
    pub criteria: Criteria,
    /// Elements failing at least one criterion.
    pub failed_elements: usize,
    /// `None` for an empty mesh or a sound speed that is not finite and positive.
    pub time_step: Option<TimeStep>,
    /// Eq. 18; `None` for an empty mesh or weights that make no weighted mean.
    pub condition_number: Option<f64>,
    /// The terms the condition number is made of; `None` for an empty mesh.
    #[serde(default)]
    pub condition_terms: Option<ConditionTerms>,
    /// The paper's acceptance test of a crash mesh: no criterion failed by more than
    /// `Thresholds::goal_failed_percent` of the elements, no min_length failure, the
    /// triangle share within its limit.
    #[serde(default)]
    pub crash_goal_met: bool,
}

fn default_tria_percent_threshold() -> f64 {
    Thresholds::default().max_tria_percent
}

const CRITERION_COUNT: usize = 12;

#[derive(Clone, Copy, PartialEq)]
enum Applies {
    All,
    Quads,
    Triangles,
}

/// Which side of the threshold fails.
#[derive(Clone, Copy, PartialEq)]
enum Limit {
    /// Fails below the threshold (smaller is worse).
    Lower,
    /// Fails above the threshold (larger is worse).
    Upper,
}

struct Spec {
    applies: Applies,
    limit: Limit,
    threshold: Option<f64>,
    /// Whether the threshold is a length (its rounding tolerance scales with Eg).
    length: bool,
    /// Triangles are measured but never fail (scaled Jacobian).
    quads_only_fail: bool,
    value: fn(&ElementMetrics) -> Option<f64>,
}

fn specs(t: &Thresholds, eg: f64) -> [Spec; CRITERION_COUNT] {
    let s = |applies, limit, threshold: Option<f64>, length, value| Spec {
        applies,
        limit,
        threshold,
        length,
        quads_only_fail: false,
        value,
    };
    use Applies::*;
    use Limit::*;
    let mut sj = s(
        All,
        Lower,
        Some(t.min_scaled_jacobian),
        false,
        |m: &ElementMetrics| Some(m.scaled_jacobian),
    );
    sj.quads_only_fail = true;
    [
        s(All, Lower, Some(t.min_length_factor * eg), true, |m| {
            Some(m.min_length)
        }),
        s(All, Lower, None, true, |m| Some(m.min_edge)),
        s(All, Upper, Some(t.max_edge_factor * eg), true, |m| {
            Some(m.max_edge)
        }),
        sj,
        s(All, Upper, Some(t.max_aspect_ratio), false, |m| {
            Some(m.aspect_ratio)
        }),
        s(Quads, Upper, Some(t.max_warpage_deg), false, |m| {
            m.warpage_deg
        }),
        s(All, Upper, Some(t.max_skew_deg), false, |m| {
            Some(m.skew_deg)
        }),
        s(Quads, Upper, Some(t.max_taper), false, |m| m.taper),
        s(Quads, Lower, Some(t.quad_min_angle_deg), false, |m| {
            Some(m.min_angle_deg)
        }),
        s(Quads, Upper, Some(t.quad_max_angle_deg), false, |m| {
            Some(m.max_angle_deg)
        }),
        s(Triangles, Lower, Some(t.tria_min_angle_deg), false, |m| {
            Some(m.min_angle_deg)
        }),
        s(Triangles, Upper, Some(t.tria_max_angle_deg), false, |m| {
            Some(m.max_angle_deg)
        }),
    ]
}

/// Running statistics of one criterion; `worst` is kept sorted, worst first.
struct Acc {
    count: usize,
    sum: f64,
    min: f64,
    max: f64,
    failed: usize,
    worst: [(bool, f64, usize); WORST_COUNT],
    worst_len: usize,
}

/// Worst-first order: inverted before not, then larger badness, then lower id.
fn worse_first(a: &(bool, f64, usize), b: &(bool, f64, usize)) -> Ordering {
    b.0.cmp(&a.0).then(b.1.total_cmp(&a.1)).then(a.2.cmp(&b.2))
}

impl Acc {
    fn new() -> Acc {
        Acc {
            count: 0,
            sum: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            failed: 0,
            worst: [(false, 0.0, 0); WORST_COUNT],
            worst_len: 0,
        }
    }

    fn rank(&mut self, entry: (bool, f64, usize)) {
        if self.worst_len == WORST_COUNT {
            // The common case, decided without the full ordering: ids only grow, so an
            // entry that is not strictly worse than the last kept one stays out.
            let last = &self.worst[WORST_COUNT - 1];
            if (!entry.0 && (last.0 || entry.1 <= last.1))
                || worse_first(&entry, last) != Ordering::Less
            {
                return;
            }
        }
        let mut i = self.worst_len.min(WORST_COUNT - 1);
        self.worst_len = (self.worst_len + 1).min(WORST_COUNT);
        while i > 0 && worse_first(&entry, &self.worst[i - 1]) == Ordering::Less {
            self.worst[i] = self.worst[i - 1];
            i -= 1;
        }
        self.worst[i] = entry;
    }

    fn finish(&self, threshold: Option<f64>, elements: usize) -> CriterionStats {
        let some = |x: f64| (self.count > 0).then_some(x);
        CriterionStats {
            threshold: threshold.filter(|t| t.is_finite()),
            min: some(self.min),
            max: some(self.max),
            mean: some(self.sum / self.count as f64).filter(|m| m.is_finite()),
            failed: self.failed,
            failed_percent: percent(self.failed, elements),
            worst: self.worst[..self.worst_len].iter().map(|w| w.2).collect(),
        }
    }
}

fn percent(part: usize, whole: usize) -> f64 {
    if whole == 0 {
        0.0
    } else {
        100.0 * part as f64 / whole as f64
    }
}

/// Gathers an element's measuring points into `buf` (3D when the mesh has xyz), returning
/// how many there are, or `None` when a corner refers to a node that does not exist.
fn gather(mesh: &Mesh, element: &[u32], buf: &mut [DVec3; 4]) -> Option<usize> {
    for (slot, &k) in buf.iter_mut().zip(element) {
        *slot = match &mesh.xyz {
            Some(xyz) => *xyz.get(k as usize)?,
            None => mesh.nodes.get(k as usize)?.extend(0.0),
        };
    }
    Some(element.len())
}

/// Whether an element turns clockwise in (u, v) (its signed area there is not positive).
fn flipped_in_uv(mesh: &Mesh, element: &[u32]) -> bool {
    let uv = |i: usize| mesh.nodes.get(element[i] as usize).copied();
    match element.len() {
        3 => match (uv(0), uv(1), uv(2)) {
            (Some(a), Some(b), Some(c)) => orient(a, b, c) <= 0,
            _ => true,
        },
        _ => match (uv(0), uv(1), uv(2), uv(3)) {
            (Some(a), Some(b), Some(c), Some(d)) => (c - a).perp_dot(d - b) <= 0.0,
            _ => true,
        },
    }
}

fn mean_edge(p: &[DVec3]) -> f64 {
    let n = p.len();
    (0..n).map(|k| p[(k + 1) % n].distance(p[k])).sum::<f64>() / n as f64
}

/// Whether every interior angle lies within 10 degrees of the ideal (90 quad, 60 triangle).
fn angles_near_ideal(m: &ElementMetrics, quad: bool) -> bool {
    !m.inverted && angles_count_toward_condition(m.min_angle_deg, m.max_angle_deg, quad)
}

/// Eq. 18's M_ang counts an element whose angles (the smallest and largest, in degrees)
/// all lie within 10 degrees of the ideal, 90 for a quad and 60 for a triangle. Shared
/// with the mesher's valence pass, which judges its moves by the same count.
pub fn angles_count_toward_condition(min_deg: f64, max_deg: f64, quad: bool) -> bool {
    let ideal = ideal_angle_deg(quad);
    min_deg >= ideal - ANGLE_SLACK_DEG && max_deg <= ideal + ANGLE_SLACK_DEG
}

/// How far (degrees) eq. 18's M_ang lets an angle lie from the ideal.
const ANGLE_SLACK_DEG: f64 = 10.0;

fn ideal_angle_deg(quad: bool) -> f64 {
    if quad {
        90.0
    } else {
        60.0
    }
}

/// [`angles_near_ideal`] of the element with these condition metrics: the same comparisons
/// on the same values, each angle's acos worked out only where the answer still depends
/// on it (not for an inverted element, not the largest angle once the smallest is out).
fn condition_angles_near_ideal(m: &ConditionMetrics, quad: bool) -> bool {
    let ideal = ideal_angle_deg(quad);
    !m.inverted
        && m.min_angle_deg() >= ideal - ANGLE_SLACK_DEG
        && m.max_angle_deg() <= ideal + ANGLE_SLACK_DEG
}

/// Eq. 18's M_s counts an element whose mean edge is above 0.9 Eg.
pub fn size_counts_toward_condition(mean_edge: f64, eg: f64) -> bool {
    mean_edge > 0.9 * eg
}

/// Eq. 18: the weighted harmonic mean of the four terms. A term with weight 0 is left out;
/// a weighted term equal to 0 makes the whole number 0. `None` when the weights are not
/// all finite and >= 0 with a positive sum.
pub fn condition_number(terms: &ConditionTerms, w: &ConditionWeights) -> Option<f64> {
    let pairs = [
        (w.angle, terms.angle),
        (w.size, terms.size),
        (w.distortion, terms.distortion),
        (w.quad, terms.quad),
    ];
    if pairs.iter().any(|&(wi, _)| !(wi.is_finite() && wi >= 0.0)) {
        return None;
    }
    let total: f64 = pairs.iter().map(|p| p.0).sum();
    if total <= 0.0 {
        return None;
    }
    let mut denominator = 0.0;
    for (wi, m) in pairs {
        if wi == 0.0 {
            continue;
        }
        if m <= 0.0 {
            return Some(0.0);
        }
        denominator += wi / m;
    }
    Some(total / denominator)
}

/// Eq. 18's four terms of `mesh` alone, the values [`evaluate`] reports as
/// `condition_terms` bit for bit (the same per-element values, counted and summed in the
/// same order), without the Table I criteria, their rankings or the time step: about a
/// third of the work, for callers that only compare condition numbers (the mesher's core
/// retry). `None` for an empty mesh.
pub fn condition_terms(mesh: &Mesh) -> Option<ConditionTerms> {
    let eg = mesh.element_size;
    let mut counts = ConditionCounts::default();
    let mut buf = [DVec3::ZERO; 4];
    for element in &mesh.elements {
        let element = corners(element);
        let quad = element.len() == 4;
        let (mut m, mean) = match gather(mesh, element, &mut buf) {
            Some(count) => {
                let p = &buf[..count];
                (condition_metrics(p), mean_edge(p))
            }
            None => (condition_metrics(&[]), f64::NAN),
        };
        if mesh.xyz.is_some() && flipped_in_uv(mesh, element) {
            m.inverted = true;
        }
        counts.add(
            quad,
            condition_angles_near_ideal(&m, quad),
            size_counts_toward_condition(mean, eg),
            m.scaled_jacobian,
            m.inverted,
        );
    }
    counts.terms()
}

/// Eq. 18 of `mesh` with weights `w`: [`evaluate`]'s `condition_number` bit for bit, by
/// [`condition_terms`].
pub fn mesh_condition_number(mesh: &Mesh, w: &ConditionWeights) -> Option<f64> {
    condition_terms(mesh).and_then(|t| condition_number(&t, w))
}

/// Eq. 18's counts over the elements seen so far, in element order (shared by
/// [`evaluate`] and [`condition_terms`], so both give the same terms bit for bit).
#[derive(Default)]
struct ConditionCounts {
    elements: usize,
    quads: usize,
    near_ideal: usize,
    sized: usize,
    inverse_sj_sum: f64,
    any_nonpositive_sj: bool,
}

impl ConditionCounts {
    /// One element more: whether it is a quad, its angles near ideal, its mean edge sized,
    /// its scaled Jacobian and whether it is inverted.
    fn add(&mut self, quad: bool, near_ideal: bool, sized: bool, sj: f64, inverted: bool) {
        self.elements += 1;
        self.quads += quad as usize;
        self.near_ideal += near_ideal as usize;
        self.sized += sized as usize;
        // An inverted element counts as a zero scaled Jacobian even where its own value is
        // positive (a 3D element that is flipped only in (u, v)).
        if sj > 0.0 && !inverted {
            self.inverse_sj_sum += 1.0 / sj;
        } else {
            self.any_nonpositive_sj = true;
        }
    }

    /// The terms, None before any element.
    fn terms(&self) -> Option<ConditionTerms> {
        let n = self.elements as f64;
        (self.elements > 0).then(|| ConditionTerms {
            angle: self.near_ideal as f64 / n,
            size: self.sized as f64 / n,
            distortion: if self.any_nonpositive_sj {
                0.0
            } else {
                n / self.inverse_sj_sum
            },
            quad: self.quads as f64 / n,
        })
    }
}

/// Evaluates every element of `mesh` against `thresholds` (length thresholds are factors of
/// the mesh's Eg). Measured in 3D when the mesh has xyz, in (u, v) otherwise. Runs in one
/// pass without allocating per element.
pub fn evaluate(mesh: &Mesh, thresholds: &Thresholds) -> QualityReport {
    evaluate_each(mesh, thresholds, |_| {})
}

/// Each threshold as a bound on the badness (the value, negated for a lower limit), with
/// the rounding allowance; a value fails when its badness exceeds it.
fn bounds(specs: &[Spec; CRITERION_COUNT], eg: f64) -> [Option<f64>; CRITERION_COUNT] {
    std::array::from_fn(|i| {
        let spec = &specs[i];
        spec.threshold.map(|t| {
            let tol = 1e-9 * t.abs().max(if spec.length { eg } else { 1.0 });
            match spec.limit {
                Limit::Lower => -(t - tol),
                Limit::Upper => t + tol,
            }
        })
    })
}

/// An element's value of criterion `spec` and how bad it is (larger worse; NaN is the
/// worst there is); `None` where the criterion does not apply to the element or gives no
/// value.
fn judged(spec: &Spec, m: &ElementMetrics, quad: bool) -> Option<(f64, f64)> {
    let applies = match spec.applies {
        Applies::All => true,
        Applies::Quads => quad,
        Applies::Triangles => !quad,
    };
    if !applies {
        return None;
    }
    let v = (spec.value)(m)?;
    let badness = match (v.is_nan(), spec.limit) {
        (true, _) => f64::INFINITY,
        (false, Limit::Lower) => -v,
        (false, Limit::Upper) => v,
    };
    Some((v, badness))
}

/// Whether an element with metrics `m` and that badness of criterion `spec` fails it
/// (`bound` from [`bounds`]).
fn fails(spec: &Spec, bound: Option<f64>, m: &ElementMetrics, quad: bool, badness: f64) -> bool {
    bound.is_some_and(|bound| (quad || !spec.quads_only_fail) && (m.inverted || badness > bound))
}

/// The failure mask [`element_failures`] gives one element of a mesh without 3D
/// positions, from its corners alone: no other element enters an element's mask, so a
/// caller judging many small sets of elements (the mesher's re-splits) can judge each
/// element once. The criteria and their bounds are worked out once, at `eg`.
pub struct ElementJudge {
    specs: [Spec; CRITERION_COUNT],
    bounds: [Option<f64>; CRITERION_COUNT],
}

impl ElementJudge {
    pub fn new(thresholds: &Thresholds, eg: f64) -> ElementJudge {
        let specs = specs(thresholds, eg);
        let bounds = bounds(&specs, eg);
        ElementJudge { specs, bounds }
    }

    /// The mask of the element with corners `p` (3 or 4, in order; z = 0 for (u, v)).
    pub fn mask(&self, p: &[DVec3]) -> u16 {
        self.mask_of(&element_metrics(p), p.len() == 4)
    }

    /// The mask of an element with metrics `m` (a quad or not).
    fn mask_of(&self, m: &ElementMetrics, quad: bool) -> u16 {
        let mut mask = 0u16;
        for (i, (spec, &bound)) in self.specs.iter().zip(&self.bounds).enumerate() {
            let Some((_, badness)) = judged(spec, m, quad) else {
                continue;
            };
            if fails(spec, bound, m, quad, badness) {
                mask |= 1 << i;
            }
        }
        mask
    }
}

/// Which criteria each element fails: bit i set when it fails criterion i of
/// `Criteria::iter` (`CRITERION_NAMES`), for pictures and for finding what to fix.
pub fn element_failures(mesh: &Mesh, thresholds: &Thresholds) -> Vec<u16> {
    // Each element's metrics and mask as the report makes them (the same metrics, the
    // uv flip, the same judged and fails per criterion), without its statistics,
    // rankings and time step: the mesher's variant and core comparisons ask for the masks
    // alone.
    let judge = ElementJudge::new(thresholds, mesh.element_size);
    let mut buf = [DVec3::ZERO; 4];
    mesh.elements
        .iter()
        .map(|element| {
            let element = corners(element);
            let mut m = match gather(mesh, element, &mut buf) {
                Some(count) => element_metrics(&buf[..count]),
                None => element_metrics(&[]),
            };
            if mesh.xyz.is_some() && flipped_in_uv(mesh, element) {
                m.inverted = true;
            }
            judge.mask_of(&m, element.len() == 4)
        })
        .collect()
}

/// [`element_failures`] as the whole report makes the masks (the reference its faster
/// path is tested against).
#[cfg(test)]
fn element_failures_by_report(mesh: &Mesh, thresholds: &Thresholds) -> Vec<u16> {
    let mut masks = Vec::with_capacity(mesh.elements.len());
    evaluate_each(mesh, thresholds, |mask| masks.push(mask));
    masks
}

/// The report, telling `failed` each element's failure mask, in element order.
fn evaluate_each(
    mesh: &Mesh,
    thresholds: &Thresholds,
    mut failed: impl FnMut(u16),
) -> QualityReport {
    let eg = mesh.element_size;
    let specs = specs(thresholds, eg);
    let mut accs: [Acc; CRITERION_COUNT] = std::array::from_fn(|_| Acc::new());
    let bounds = bounds(&specs, eg);
    let n = mesh.elements.len();
    let (mut inverted, mut failed_elements) = (0usize, 0usize);
    let mut counts = ConditionCounts::default();
    let mut best_step: Option<(f64, usize)> = None;
    let mut buf = [DVec3::ZERO; 4];

    for (id, element) in mesh.elements.iter().enumerate() {
        let element = corners(element);
        let quad = element.len() == 4;
        let (mut m, mean) = match gather(mesh, element, &mut buf) {
            Some(count) => {
                let p = &buf[..count];
                (element_metrics(p), mean_edge(p))
            }
            None => (element_metrics(&[]), f64::NAN),
        };
        if mesh.xyz.is_some() && flipped_in_uv(mesh, element) {
            m.inverted = true;
        }
        inverted += m.inverted as usize;

        let mut mask = 0u16;
        for (i, ((spec, acc), &bound)) in specs.iter().zip(accs.iter_mut()).zip(&bounds).enumerate()
        {
            let Some((v, badness)) = judged(spec, &m, quad) else {
                continue;
            };
            if v.is_finite() {
                acc.count += 1;
                acc.sum += v;
                acc.min = acc.min.min(v);
                acc.max = acc.max.max(v);
            }
            acc.rank((m.inverted, badness, id));
            if fails(spec, bound, &m, quad, badness) {
                acc.failed += 1;
                mask |= 1 << i;
            }
        }
        failed_elements += (mask != 0) as usize;
        failed(mask);

        counts.add(
            quad,
            angles_near_ideal(&m, quad),
            size_counts_toward_condition(mean, eg),
            m.scaled_jacobian,
            m.inverted,
        );
        let step = m.min_length / thresholds.sound_speed;
        let better = match best_step {
            None => true,
            Some((s, _)) => step < s,
        };
        if step.is_finite() && step >= 0.0 && better {
            best_step = Some((step, id));
        }
    }

    let criteria = {
        let [a, b, c, d, e, f, g, h, i, j, k, l] =
            std::array::from_fn(|x| accs[x].finish(specs[x].threshold, n));
        Criteria {
            min_length: a,
            min_edge: b,
            max_edge: c,
            scaled_jacobian: d,
            aspect_ratio: e,
            warpage_deg: f,
            skew_deg: g,
            taper: h,
            quad_min_angle_deg: i,
            quad_max_angle_deg: j,
            tria_min_angle_deg: k,
            tria_max_angle_deg: l,
        }
    };
    let condition_terms = counts.terms();
    let quads = counts.quads;
    let tria_percent = percent(n - quads, n);
    let tria_percent_failed = tria_percent > thresholds.max_tria_percent;
    let crash_goal_met = !tria_percent_failed
        && criteria.min_length.failed == 0
        && criteria
            .iter()
            .iter()
            .all(|(_, c)| c.failed_percent <= thresholds.goal_failed_percent);
    QualityReport {
        elements: n,
        quads,
        triangles: n - quads,
        tria_percent,
        tria_percent_threshold: thresholds.max_tria_percent,
        tria_percent_failed,
        inverted,
        criteria,
        failed_elements,
        time_step: best_step
            .filter(|_| thresholds.sound_speed.is_finite() && thresholds.sound_speed > 0.0)
            .map(|(seconds, element)| TimeStep { seconds, element }),
        condition_number: condition_terms
            .as_ref()
            .and_then(|t| condition_number(t, &thresholds.condition_weights)),
        condition_terms,
        crash_goal_met,
    }
}

/// A number in a fixed-width column: 4 decimals in the everyday range, scientific outside.
fn num(x: f64) -> String {
    if x == 0.0 || (1e-2..1e6).contains(&x.abs()) {
        format!("{x:.4}")
    } else {
        format!("{x:.3e}")
    }
}

fn opt(x: Option<f64>) -> String {
    x.map(num).unwrap_or_else(|| "-".to_string())
}

/// A HyperMesh-style quality summary for a terminal: one fixed-width row per criterion
/// (threshold with its fail side, min, max, failed count and percent, worst element), then
/// the whole-mesh figures.
pub fn format_table(report: &QualityReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<20} {:>13} {:>12} {:>12} {:>8} {:>9} {:>8}",
        "criterion", "fails", "min", "max", "failed", "failed %", "worst"
    );
    let _ = writeln!(s, "{}", "-".repeat(87));
    for ((name, c), side) in report.criteria.iter().into_iter().zip(FAIL_SIDE) {
        let threshold = match c.threshold {
            Some(t) => format!("{side} {}", num(t)),
            None => "-".to_string(),
        };
        let worst = c
            .worst
            .first()
            .map(|w| w.to_string())
            .unwrap_or_else(|| "-".to_string());
        let _ = writeln!(
            s,
            "{:<20} {:>13} {:>12} {:>12} {:>8} {:>9.4} {:>8}",
            name,
            threshold,
            opt(c.min),
            opt(c.max),
            c.failed,
            c.failed_percent,
            worst
        );
    }
    let _ = writeln!(s, "{}", "-".repeat(87));
    let verdict = if report.tria_percent_failed {
        "FAIL"
    } else {
        "ok"
    };
    let rows: [(&str, String); 9] = [
        ("elements", report.elements.to_string()),
        ("quads", report.quads.to_string()),
        ("trias", report.triangles.to_string()),
        (
            "tria %",
            format!(
                "{:.3} (fails > {}: {verdict})",
                report.tria_percent,
                num(report.tria_percent_threshold)
            ),
        ),
        ("inverted", report.inverted.to_string()),
        ("failed elements", report.failed_elements.to_string()),
        (
            "time step",
            match report.time_step {
                Some(t) => format!("{:.4e} s (element {})", t.seconds, t.element),
                None => "-".to_string(),
            },
        ),
        ("condition number", opt(report.condition_number)),
        (
            "crash goal",
            if report.crash_goal_met {
                "met"
            } else {
                "NOT met"
            }
            .to_string(),
        ),
    ];
    for (label, value) in rows {
        let _ = writeln!(s, "{label:<20} {value}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::Face;
    use crate::mesh::check::check_mesh;
    use crate::mesh::NO_NODE;
    use glam::DVec2;

    #[test]
    fn an_element_judge_gives_each_element_its_mask_in_the_mesh() {
        // Jittered quads and triangles, from near squares to folded ones, with every
        // criterion failing somewhere: each element's mask on its own is its mask in the
        // whole mesh's report.
        let mut next = crate::test_random::uniform(0x9e37_79b9_7f4a_7c15);
        let eg = 1.5;
        let mut nodes = Vec::new();
        let mut elements = Vec::new();
        for i in 0..4000u32 {
            let n = if i % 3 == 0 { 3 } else { 4 };
            let origin = DVec2::new(next() - 0.5, next() - 0.5) * 100.0;
            let mut e = [NO_NODE; 4];
            for (k, slot) in e.iter_mut().enumerate().take(n) {
                let a = std::f64::consts::TAU * (k as f64 + 0.9 * (next() - 0.5)) / n as f64;
                let r = eg * (0.1 + 1.4 * next());
                *slot = nodes.len() as u32;
                nodes.push(origin + r * DVec2::new(a.cos(), a.sin()));
            }
            elements.push(e);
        }
        let mesh = Mesh {
            element_size: eg,
            nodes,
            elements,
            ..Mesh::default()
        };
        let th = Thresholds::default();
        let masks = element_failures(&mesh, &th);
        let judge = ElementJudge::new(&th, eg);
        let mut seen = 0u16;
        for (e, &mask) in mesh.elements.iter().zip(&masks) {
            let p: Vec<DVec3> = corners(e)
                .iter()
                .map(|&k| mesh.nodes[k as usize].extend(0.0))
                .collect();
            assert_eq!(judge.mask(&p), mask, "{p:?}");
            seen |= mask;
        }
        assert_eq!(seen.count_ones(), 11, "{seen:b}");
    }

    /// Random quads and triangles round random origins, `spread` the share of a full
    /// turn each corner's angle may stray (near 0: near-regular elements, 0.9: folded and
    /// clockwise ones among them).
    fn random_elements(seed: u64, count: u32, eg: f64, spread: f64) -> Mesh {
        let mut next = crate::test_random::uniform(seed);
        let mut nodes = Vec::new();
        let mut elements = Vec::new();
        for i in 0..count {
            let n = if i % 3 == 0 { 3 } else { 4 };
            let origin = DVec2::new(next() - 0.5, next() - 0.5) * 100.0;
            let mut e = [NO_NODE; 4];
            for (k, slot) in e.iter_mut().enumerate().take(n) {
                let a = std::f64::consts::TAU * (k as f64 + spread * (next() - 0.5)) / n as f64;
                let r = eg * (0.5 + 0.8 * next());
                *slot = nodes.len() as u32;
                nodes.push(origin + r * DVec2::new(a.cos(), a.sin()));
            }
            elements.push(e);
        }
        Mesh {
            element_size: eg,
            nodes,
            elements,
            ..Mesh::default()
        }
    }

    /// The terms bit for bit (NaN or not).
    fn same_terms(a: &Option<ConditionTerms>, b: &Option<ConditionTerms>) -> bool {
        let bits = |t: &Option<ConditionTerms>| {
            t.map(|t| [t.angle, t.size, t.distortion, t.quad].map(f64::to_bits))
        };
        bits(a) == bits(b)
    }

    #[test]
    fn condition_terms_alone_are_the_reports_bit_for_bit() {
        let th = Thresholds::default();
        let w = th.condition_weights;
        let mut checked = 0;
        for (seed, spread) in [(0x51u64, 0.05), (0x52, 0.2), (0x53, 0.5), (0x54, 0.9)] {
            for count in [1u32, 2, 7, 300] {
                let flat = random_elements(seed + 16 * count as u64, count, 1.3, spread);
                // In 3D: z from a bumpy surface, so warped quads; every fifth node also
                // mirrored in (u, v), so some elements are flipped there and not in 3D.
                let mut next = crate::test_random::uniform(seed ^ 0xabc);
                let mut lifted = flat.clone();
                lifted.xyz = Some(
                    flat.nodes
                        .iter()
                        .map(|p| DVec3::new(p.x, p.y, 0.3 * (p.x * 0.7).sin() + 0.2 * next()))
                        .collect(),
                );
                for (k, p) in lifted.nodes.iter_mut().enumerate() {
                    if k % 5 == 0 {
                        p.x = -p.x;
                    }
                }
                // A corner that refers to no node counts as inverted in both.
                let mut broken = flat.clone();
                broken.elements[0][1] = 1_000_000;
                for mesh in [&flat, &lifted, &broken] {
                    let report = evaluate(mesh, &th);
                    let alone = condition_terms(mesh);
                    assert!(
                        same_terms(&alone, &report.condition_terms),
                        "{alone:?} against {:?}",
                        report.condition_terms
                    );
                    let (a, b) = (mesh_condition_number(mesh, &w), report.condition_number);
                    assert_eq!(
                        a.map(f64::to_bits),
                        b.map(f64::to_bits),
                        "{a:?} against {b:?}"
                    );
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 48);
        // The near-regular meshes give every term a value strictly inside (0, 1] and the
        // folded ones a zero distortion, so neither path is compared on zeros alone.
        let calm = condition_terms(&random_elements(0x99, 300, 1.3, 0.05)).unwrap();
        assert!(
            calm.angle > 0.0 && calm.size > 0.0 && calm.distortion > 0.0,
            "{calm:?}"
        );
        let wild = condition_terms(&random_elements(0x98, 300, 1.3, 0.9)).unwrap();
        assert_eq!(wild.distortion, 0.0);
        assert_eq!(condition_terms(&Mesh::default()), None);
    }

    #[test]
    fn element_failures_are_the_reports_masks() {
        let th = Thresholds::default();
        let mut seen = 0u16;
        for (seed, spread) in [(0x61u64, 0.05), (0x62, 0.5), (0x63, 0.9)] {
            let flat = random_elements(seed, 400, 1.3, spread);
            let mut lifted = flat.clone();
            lifted.xyz = Some(
                flat.nodes
                    .iter()
                    .map(|p| DVec3::new(p.x, p.y, 0.4 * (p.y * 0.9).cos()))
                    .collect(),
            );
            for (k, p) in lifted.nodes.iter_mut().enumerate() {
                if k % 7 == 0 {
                    p.y = -p.y;
                }
            }
            let mut broken = flat.clone();
            broken.elements[3][0] = 1_000_000;
            for mesh in [&flat, &lifted, &broken] {
                let fast = element_failures(mesh, &th);
                assert_eq!(fast, element_failures_by_report(mesh, &th));
                seen |= fast.iter().fold(0, |a, &m| a | m);
            }
        }
        // Every criterion with a limit (all but min_edge, reported only) fails somewhere,
        // so no bit is compared on zeros alone.
        let limited = specs(&th, 1.3)
            .iter()
            .filter(|s| s.threshold.is_some())
            .count();
        assert_eq!(limited, CRITERION_NAMES.len() - 1);
        assert_eq!(seen.count_ones() as usize, limited, "{seen:b}");
    }

    /// An nx x ny grid of eg x eg squares with its face (outer loop = the boundary nodes,
    /// counter-clockwise from the origin).
    fn grid(nx: u32, ny: u32, eg: f64) -> (Face, Mesh) {
        let id = |x: u32, y: u32| y * (nx + 1) + x;
        let mut nodes = Vec::new();
        for y in 0..=ny {
            for x in 0..=nx {
                nodes.push(DVec2::new(x as f64 * eg, y as f64 * eg));
            }
        }
        let mut elements = Vec::new();
        for y in 0..ny {
            for x in 0..nx {
                elements.push([id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1)]);
            }
        }
        let mut ring: Vec<u32> = (0..nx).map(|x| id(x, 0)).collect();
        ring.extend((0..ny).map(|y| id(nx, y)));
        ring.extend((1..=nx).rev().map(|x| id(x, ny)));
        ring.extend((1..=ny).rev().map(|y| id(0, y)));
        let mesh = Mesh::from_parts(eg, nodes, elements).unwrap();
        let face = face_of(&mesh, &ring);
        (face, mesh)
    }

    fn face_of(mesh: &Mesh, ring: &[u32]) -> Face {
        let mut face = Face::new(mesh.element_size);
        face.outer = ring.iter().map(|&k| mesh.nodes[k as usize]).collect();
        face
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }

    #[test]
    fn regular_grid_passes_everything_with_condition_number_one() {
        let eg = 5.0;
        let (face, mesh) = grid(4, 3, eg);
        check_mesh(&face, &mesh).unwrap();
        let t = Thresholds::default();
        let r = evaluate(&mesh, &t);
        assert_eq!((r.elements, r.quads, r.triangles), (12, 12, 0));
        assert_eq!((r.inverted, r.failed_elements), (0, 0));
        assert!(!r.tria_percent_failed && r.tria_percent == 0.0);
        assert!(r.crash_goal_met);
        for (name, c) in r.criteria.iter() {
            assert_eq!(c.failed, 0, "{name}");
            assert_eq!(c.failed_percent, 0.0, "{name}");
        }
        let c = &r.criteria;
        assert_eq!(c.min_length.threshold, Some(2.5));
        assert_eq!(c.max_edge.threshold, Some(7.5));
        assert_eq!(c.min_edge.threshold, None);
        assert!(close(c.min_length.min.unwrap(), eg / 2f64.sqrt()));
        assert!(close(c.quad_min_angle_deg.mean.unwrap(), 90.0));
        // No triangle: the triangle criteria have nothing to say.
        assert_eq!(c.tria_min_angle_deg.min, None);
        assert_eq!(c.tria_max_angle_deg.mean, None);
        assert!(c.tria_max_angle_deg.worst.is_empty());
        // All elements tie: the ten lowest ids, in order.
        assert_eq!(c.skew_deg.worst, (0..10).collect::<Vec<_>>());
        let ts = r.time_step.unwrap();
        assert_eq!(ts.element, 0);
        assert!(close(ts.seconds, eg / 2f64.sqrt() / t.sound_speed));
        assert!((r.condition_number.unwrap() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn one_distorted_element_fails_alone() {
        // Drag the grid's corner node (shared by element 0 only) out to (-2, -2) Eg: a kite
        // with a 22.6 degree corner.
        let (_, mut mesh) = grid(3, 3, 1.0);
        mesh.nodes[0] = DVec2::new(-2.0, -2.0);
        let ring = [0, 1, 2, 3, 7, 11, 15, 14, 13, 12, 8, 4];
        check_mesh(&face_of(&mesh, &ring), &mesh).unwrap();
        let r = evaluate(&mesh, &Thresholds::default());
        assert_eq!((r.inverted, r.failed_elements), (0, 1));
        let c = &r.criteria;
        // Corner at P0 between (3, 2) and (2, 3): sin = 5/13, angle atan(3/2) - atan(2/3).
        let min_angle = (1.5f64.atan() - (2.0f64 / 3.0).atan()).to_degrees();
        assert!(close(c.quad_min_angle_deg.min.unwrap(), min_angle));
        assert!(close(c.scaled_jacobian.min.unwrap(), 5.0 / 13.0));
        assert!(close(c.max_edge.max.unwrap(), 13f64.sqrt()));
        for (name, stats) in [
            ("quad_min_angle_deg", &c.quad_min_angle_deg),
            ("scaled_jacobian", &c.scaled_jacobian),
            ("max_edge", &c.max_edge),
        ] {
            assert_eq!(stats.failed, 1, "{name}");
            assert!(close(stats.failed_percent, 100.0 / 9.0), "{name}");
            assert_eq!(stats.worst[0], 0, "{name}");
        }
        // Aspect ratio sqrt 13 = 3.6 and the 123.7 degree corners stay within limits.
        assert_eq!(c.aspect_ratio.failed, 0);
        assert_eq!(c.quad_max_angle_deg.failed, 0);
        // The other eight are still ideal squares; element 0 is only larger, so M_s = 1.
        let terms = r.condition_terms.unwrap();
        assert!(close(terms.angle, 8.0 / 9.0));
        assert!(close(terms.size, 1.0));
    }

    #[test]
    fn triangles_are_counted_and_held_to_their_own_limits() {
        // A unit quad and two right triangles: [0 1 4 3], [1 2 5], [1 5 4].
        let nodes = [
            (0.0, 0.0),
            (1.0, 0.0),
            (2.0, 0.0),
            (0.0, 1.0),
            (1.0, 1.0),
            (2.0, 1.0),
        ]
        .map(|(x, y)| DVec2::new(x, y))
        .to_vec();
        let elements = vec![[0, 1, 4, 3], [1, 2, 5, NO_NODE], [1, 5, 4, NO_NODE]];
        let mesh = Mesh::from_parts(1.0, nodes, elements).unwrap();
        check_mesh(&face_of(&mesh, &[0, 1, 2, 5, 4, 3]), &mesh).unwrap();
        let r = evaluate(&mesh, &Thresholds::default());
        assert_eq!((r.quads, r.triangles), (1, 2));
        assert!(close(r.tria_percent, 200.0 / 3.0));
        assert!(r.tria_percent_failed && !r.crash_goal_met);
        let c = &r.criteria;
        assert_eq!(
            (c.tria_min_angle_deg.failed, c.tria_max_angle_deg.failed),
            (0, 0)
        );
        assert!(close(c.tria_max_angle_deg.max.unwrap(), 90.0));
        assert!(close(c.tria_min_angle_deg.min.unwrap(), 45.0));
        assert_eq!(c.warpage_deg.worst, vec![0], "warpage is a quad criterion");
        // The triangles' scaled Jacobian sqrt(2/3) is reported, not failed.
        assert!(close(c.scaled_jacobian.min.unwrap(), (2.0f64 / 3.0).sqrt()));
        assert_eq!(c.scaled_jacobian.worst, vec![1, 2, 0]);
        // The quad's A / diagonal and the triangles' smallest altitude are all 1/sqrt 2:
        // the lowest id controls the time step.
        assert_eq!(r.time_step.unwrap().element, 0);
        assert!(close(c.min_length.min.unwrap(), 0.5f64.sqrt()));
        // Eq. 18 by hand: M_ang = 1/3 (the triangles' 45-90 degree corners are far from 60),
        // M_s = 1, M_dist = 3 / (1 + 2 / sqrt(2/3)) = 3 / (1 + sqrt 6), M_qd = 1/3.
        let terms = r.condition_terms.unwrap();
        assert!(close(terms.angle, 1.0 / 3.0));
        assert!(close(terms.size, 1.0));
        assert!(close(terms.distortion, 3.0 / (1.0 + 6f64.sqrt())));
        assert!(close(terms.quad, 1.0 / 3.0));
        let expected = 4.0 / (3.0 + 1.0 + (1.0 + 6f64.sqrt()) / 3.0 + 3.0);
        assert!(close(r.condition_number.unwrap(), expected));
    }

    #[test]
    fn concave_quad_is_inverted_and_fails_every_criterion() {
        // A unit square [0 1 2 3] and an arrowhead [1 4 5 2] whose corner at node 5 is reflex.
        let nodes = [
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (3.0, 0.0),
            (1.5, 0.5),
        ]
        .map(|(x, y)| DVec2::new(x, y))
        .to_vec();
        let mesh = Mesh::from_parts(1.0, nodes, vec![[0, 1, 2, 3], [1, 4, 5, 2]]).unwrap();
        let defects = check_mesh(&face_of(&mesh, &[0, 1, 4, 5, 2, 3]), &mesh).unwrap_err();
        assert!(
            defects.to_string().contains("element 1 is inverted"),
            "{defects}"
        );
        let r = evaluate(&mesh, &Thresholds::default());
        assert_eq!((r.inverted, r.failed_elements), (1, 1));
        for (name, c) in r.criteria.iter() {
            match name {
                "min_edge" => assert_eq!(c.failed, 0),
                "tria_min_angle_deg" | "tria_max_angle_deg" => assert!(c.worst.is_empty()),
                _ => {
                    assert_eq!(c.failed, 1, "{name}");
                    assert_eq!(c.worst[0], 1, "{name}");
                }
            }
        }
        assert!(r.criteria.quad_max_angle_deg.max.unwrap() > 180.0);
        assert_eq!(r.condition_terms.unwrap().distortion, 0.0);
        assert_eq!(r.condition_number, Some(0.0));
    }

    #[test]
    fn clockwise_triangle_in_uv_is_inverted_in_2d_and_3d() {
        let nodes = vec![DVec2::ZERO, DVec2::new(0.0, 1.0), DVec2::new(1.0, 0.0)];
        let mut mesh = Mesh::from_parts(1.0, nodes, vec![[0, 1, 2, NO_NODE]]).unwrap();
        assert_eq!(evaluate(&mesh, &Thresholds::default()).inverted, 1);
        // Lifted to 3D the triangle alone looks fine; its (u, v) orientation gives it away.
        mesh.xyz = Some(vec![
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(0.0, 1.0, 1.0),
            DVec3::new(1.0, 0.0, 1.0),
        ]);
        let r = evaluate(&mesh, &Thresholds::default());
        assert_eq!(r.inverted, 1);
        assert!(r.criteria.scaled_jacobian.min.unwrap() > 0.0);
        assert_eq!(r.condition_number, Some(0.0));
    }

    #[test]
    fn a_rigidly_moved_3d_copy_measures_like_the_2d_mesh() {
        let (_, mut mesh) = grid(3, 2, 2.0);
        mesh.nodes[5] += DVec2::new(0.3, -0.2);
        let flat = evaluate(&mesh, &Thresholds::default());
        let (s, c) = 0.6f64.sin_cos();
        mesh.xyz = Some(
            mesh.nodes
                .iter()
                .map(|p| DVec3::new(c * p.x, p.y, s * p.x) + DVec3::new(10.0, -3.0, 7.0))
                .collect(),
        );
        let lifted = evaluate(&mesh, &Thresholds::default());
        for ((name, a), (_, b)) in flat.criteria.iter().into_iter().zip(lifted.criteria.iter()) {
            for (x, y) in [(a.min, b.min), (a.max, b.max), (a.mean, b.mean)] {
                match (x, y) {
                    (Some(x), Some(y)) => {
                        assert!(
                            (x - y).abs() <= 1e-9 * x.abs().max(1.0),
                            "{name}: {x} vs {y}"
                        )
                    }
                    _ => assert_eq!(x, y, "{name}"),
                }
            }
            assert_eq!(a.failed, b.failed, "{name}");
        }
        assert!(lifted.criteria.warpage_deg.max.unwrap() < 1e-6);
    }

    #[test]
    fn warped_3d_quads_report_warpage() {
        let (_, mut mesh) = grid(2, 2, 1.0);
        // z = 0.5 u v: each quad's corners are no longer coplanar.
        mesh.xyz = Some(
            mesh.nodes
                .iter()
                .map(|p| DVec3::new(p.x, p.y, 0.5 * p.x * p.y))
                .collect(),
        );
        let r = evaluate(&mesh, &Thresholds::default());
        let w = &r.criteria.warpage_deg;
        assert!(w.min.unwrap() > 1.0, "{w:?}");
        // Quad 0, split along P0-P2, has triangle normals (0, -0.5, 1) and (-0.5, 0, 1):
        // acos(0.8); the split along P1-P3 gives (-0.5, -0.5, 1) and (0, 0, 1), less.
        // The steeper quads away from the origin warp less.
        assert!(close(w.max.unwrap(), 0.8f64.acos().to_degrees()), "{w:?}");
        assert_eq!(w.worst[0], 0);
        assert_eq!(r.inverted, 0);
    }

    #[test]
    fn crash_goal_allows_one_bad_element_in_twenty_thousand_but_no_short_one() {
        // The corner kite of `one_distorted_element_fails_alone` (its min_length 0.71 Eg
        // passes) in a 150 x 150 grid: 1 / 22500 = 0.0044 % <= 0.005 %.
        let kite = |n: u32| {
            let (_, mut mesh) = grid(n, n, 1.0);
            mesh.nodes[0] = DVec2::new(-2.0, -2.0);
            mesh
        };
        let t = Thresholds::default();
        let big = evaluate(&kite(150), &t);
        assert_eq!(
            (big.failed_elements, big.criteria.min_length.failed),
            (1, 0)
        );
        assert!(big.crash_goal_met);
        // In a 100 x 100 grid the same element is 0.01 %.
        assert!(!evaluate(&kite(100), &t).crash_goal_met);
        // A single min_length failure is never acceptable: pull the corner in to (0.4, 0.4),
        // A = 0.6 over the diagonal sqrt 2: 0.42 Eg.
        let mut short = kite(150);
        short.nodes[0] = DVec2::new(0.4, 0.4);
        let r = evaluate(&short, &t);
        assert_eq!((r.criteria.min_length.failed, r.inverted), (1, 0));
        assert!(close(r.criteria.min_length.min.unwrap(), 0.6 / 2f64.sqrt()));
        assert!(!r.crash_goal_met);
    }

    #[test]
    fn empty_mesh_reports_nothing_without_panicking() {
        let r = evaluate(&Mesh::default(), &Thresholds::default());
        assert_eq!((r.elements, r.failed_elements), (0, 0));
        assert_eq!(r.criteria.min_length.min, None);
        assert_eq!(r.time_step, None);
        assert_eq!(r.condition_number, None);
        assert_eq!(r.tria_percent, 0.0);
    }

    #[test]
    fn broken_references_count_as_inverted_instead_of_panicking() {
        let mut mesh = grid(1, 1, 1.0).1;
        mesh.elements.push([0, 1, 99, NO_NODE]);
        mesh.xyz = Some(vec![DVec3::ZERO; 2]);
        let r = evaluate(&mesh, &Thresholds::default());
        assert_eq!(r.inverted, 2);
    }

    #[test]
    fn condition_number_is_the_weighted_harmonic_mean() {
        let terms = ConditionTerms {
            angle: 0.5,
            size: 1.0,
            distortion: 0.8,
            quad: 1.0,
        };
        let w = ConditionWeights::default();
        let expected = 4.0 / (2.0 + 1.0 + 1.25 + 1.0);
        assert!(close(condition_number(&terms, &w).unwrap(), expected));
        let only_angle = ConditionWeights {
            angle: 2.0,
            size: 0.0,
            distortion: 0.0,
            quad: 0.0,
        };
        assert!(close(condition_number(&terms, &only_angle).unwrap(), 0.5));
        let no_quads = ConditionTerms { quad: 0.0, ..terms };
        assert_eq!(condition_number(&no_quads, &w), Some(0.0));
        // Weighted out, a zero term no longer matters.
        let ignore_quads = ConditionWeights { quad: 0.0, ..w };
        assert!(close(
            condition_number(&no_quads, &ignore_quads).unwrap(),
            3.0 / 4.25
        ));
        let negative = ConditionWeights { size: -1.0, ..w };
        assert_eq!(condition_number(&terms, &negative), None);
        let zero = ConditionWeights {
            angle: 0.0,
            size: 0.0,
            distortion: 0.0,
            quad: 0.0,
        };
        assert_eq!(condition_number(&terms, &zero), None);
    }

    #[test]
    fn a_value_at_its_limit_passes_and_just_beyond_fails() {
        // A 1 x 1.5 rectangle at Eg = 1: max_edge is exactly the 1.5 Eg limit.
        let nodes = [(0.0, 0.0), (1.5, 0.0), (1.5, 1.0), (0.0, 1.0)]
            .map(|(x, y)| DVec2::new(x, y))
            .to_vec();
        let mesh = Mesh::from_parts(1.0, nodes, vec![[0, 1, 2, 3]]).unwrap();
        check_mesh(&face_of(&mesh, &[0, 1, 2, 3]), &mesh).unwrap();
        let mut t = Thresholds::default();
        assert_eq!(evaluate(&mesh, &t).criteria.max_edge.failed, 0);
        t.max_edge_factor = 1.4999;
        assert_eq!(evaluate(&mesh, &t).criteria.max_edge.failed, 1);
    }

    #[test]
    fn json_has_the_formats_md_layout_and_round_trips() {
        let (_, mesh) = grid(2, 1, 1.0);
        let r = evaluate(&mesh, &Thresholds::default());
        let v = serde_json::to_value(&r).unwrap();
        for key in [
            "elements",
            "quads",
            "triangles",
            "tria_percent",
            "inverted",
            "criteria",
            "failed_elements",
            "time_step",
            "condition_number",
        ] {
            assert!(v.get(key).is_some(), "{key}");
        }
        let names: Vec<&str> = v["criteria"]
            .as_object()
            .unwrap()
            .keys()
            .map(|k| k.as_str())
            .collect();
        let mut expected = vec![
            "min_length",
            "min_edge",
            "max_edge",
            "scaled_jacobian",
            "aspect_ratio",
            "warpage_deg",
            "skew_deg",
            "taper",
            "quad_min_angle_deg",
            "quad_max_angle_deg",
            "tria_min_angle_deg",
            "tria_max_angle_deg",
        ];
        expected.sort_unstable();
        let mut names = names;
        names.sort_unstable();
        assert_eq!(names, expected);
        let c = &v["criteria"]["tria_min_angle_deg"];
        assert!(c["min"].is_null() && c["max"].is_null() && c["mean"].is_null());
        assert_eq!(c["failed"], 0);
        for field in [
            "threshold",
            "min",
            "max",
            "mean",
            "failed",
            "failed_percent",
            "worst",
        ] {
            assert!(v["criteria"]["min_length"].get(field).is_some(), "{field}");
        }
        assert!(v["time_step"]["seconds"].is_f64() && v["time_step"]["element"] == 0);
        let back: QualityReport = serde_json::from_value(v).unwrap();
        assert_eq!(back, r);
    }

    #[test]
    fn a_report_in_the_bare_formats_md_layout_reads() {
        let stats = r#"{"threshold": 2.5, "min": 2.9, "max": 7.1, "mean": 5.2, "failed": 0,
                        "failed_percent": 0.0, "worst": [17, 4]}"#;
        let names = [
            "min_length",
            "max_edge",
            "scaled_jacobian",
            "aspect_ratio",
            "warpage_deg",
            "skew_deg",
            "taper",
            "quad_min_angle_deg",
            "quad_max_angle_deg",
            "tria_min_angle_deg",
            "tria_max_angle_deg",
        ];
        let criteria: Vec<String> = names.iter().map(|n| format!("\"{n}\": {stats}")).collect();
        let json = format!(
            r#"{{"elements": 1200, "quads": 1190, "triangles": 10, "tria_percent": 0.83,
                "inverted": 0, "criteria": {{{}}}, "failed_elements": 0,
                "time_step": {{"seconds": 5.2e-7, "element": 17}}, "condition_number": 0.97}}"#,
            criteria.join(", ")
        );
        let r: QualityReport = serde_json::from_str(&json).unwrap();
        assert_eq!(r.criteria.min_length.worst, vec![17, 4]);
        assert_eq!(r.criteria.min_edge, CriterionStats::default());
        assert_eq!(r.time_step.unwrap().element, 17);
        assert_eq!((r.tria_percent_threshold, r.condition_terms), (5.0, None));
    }

    #[test]
    fn evaluation_is_deterministic() {
        let (_, mut mesh) = grid(5, 4, 1.0);
        for (i, p) in mesh.nodes.iter_mut().enumerate() {
            *p += DVec2::new(((i * 7) % 5) as f64 * 0.05, ((i * 3) % 4) as f64 * 0.04);
        }
        let a = serde_json::to_string(&evaluate(&mesh, &Thresholds::default())).unwrap();
        let b = serde_json::to_string(&evaluate(&mesh, &Thresholds::default())).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn table_snapshot() {
        // Eg = 5: the quad's 8.5 top edge is too long and the sliver [1 5 4] (edges 7.07,
        // 5.70, 1.5; smallest altitude 1.06) fails min_length, aspect ratio and skew.
        let nodes = [
            (0.0, 0.0),
            (5.0, 0.0),
            (10.0, 0.0),
            (0.0, 5.0),
            (8.5, 5.0),
            (10.0, 5.0),
        ]
        .map(|(x, y)| DVec2::new(x, y))
        .to_vec();
        let elements = vec![[0, 1, 4, 3], [1, 2, 5, NO_NODE], [1, 5, 4, NO_NODE]];
        let mesh = Mesh::from_parts(5.0, nodes, elements).unwrap();
        check_mesh(&face_of(&mesh, &[0, 1, 2, 5, 4, 3]), &mesh).unwrap();
        insta::assert_snapshot!(format_table(&evaluate(&mesh, &Thresholds::default())));
    }
}
