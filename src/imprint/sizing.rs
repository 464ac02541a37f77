//! Box sizing (paper section 7.3, with paper-notes item 10): which box sides a washer hole
//! may get, preferred first, and which of the paper's size rules the user's washer control
//! makes impossible (warnings, not failures: the washer is meshed as asked).
//!
//! The sizes in play, with Eg the global element size:
//! - d_ec = 2 pi r / Wec, the hole segment the washer control dictates;
//! - d_b = d_box / (segments per side), the box-side segment;
//! - d_mel = 0.5 Eg and d_max = 1.5 Eg, the smallest and largest element lengths;
//! - eq. 15: Eg >= d_b >= d_ec, d_mel <= d_b <= d_max, d_ec > d_mel;
//! - eq. 16: 2 k2 d_max > d_box > 1.25 k1 d_mel (k1 = 1.1, k2 = 0.909), that is
//!   0.6875 Eg < d_box < 2.727 Eg.
//!
//! The box must also hold the washer rings with room for the template's mapping layer; the
//! template itself knows the smallest box it can be built in (`smallest_box_side`). The
//! preferred side puts the box segments at Eg (as many segments per side as the plain
//! template has), held inside eq. 16; the washer may force it larger, which is a warning.
//! Shrinking, when a box does not fit, goes down to the larger of the template's smallest
//! box and eq. 16's lower bound.

use crate::mesh::limits::{MAX_EDGE_FACTOR, MIN_LENGTH_FACTOR};
use crate::template::{
    build, smallest_box_side, BoxSpec, HoleOrientation, HoleSpec, TemplateChoice, WasherSpec,
};
use glam::DVec2;

pub const K_TOL1: f64 = 1.1;
pub const K_TOL2: f64 = 0.909;

/// One box size a hole may get, with the template that fits it.
#[derive(Debug, Clone, PartialEq)]
pub struct SizedBox {
    pub side: f64,
    pub choice: TemplateChoice,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Sizing {
    /// Preferred first, then smaller ones for conflict resolution.
    pub candidates: Vec<SizedBox>,
    /// The size rules of eq. 15-16 the washer control forces to break.
    pub warnings: Vec<String>,
}

/// How many sizes between the preferred one and the smallest are tried when shrinking.
const SHRINK_STEPS: usize = 4;

/// Sizes the box of a washer hole of `radius` under `washer`, Eg = `element_size`.
/// `forced` is a template the user asked for by name. Err names why no box can be built.
pub fn size_box(
    radius: f64,
    washer: &WasherSpec,
    element_size: f64,
    forced: Option<&TemplateChoice>,
) -> Result<Sizing, String> {
    let eg = element_size;
    let d_mel = MIN_LENGTH_FACTOR * eg;
    let d_max = MAX_EDGE_FACTOR * eg;
    let lo16 = 1.25 * K_TOL1 * d_mel;
    let hi16 = 2.0 * K_TOL2 * d_max;
    let hole = HoleSpec {
        center: DVec2::ZERO,
        radius,
    };
    let plain = match forced {
        Some(c) => c.clone(),
        None => plain_choice(washer.elements)?,
    };
    let per_side = plain.base_counts().iter().sum::<u32>() as f64 / 4.0;
    let smallest = smallest_box_side(radius, washer, &plain).map_err(|e| e.to_string())?;
    let mut warnings = Vec::new();
    let d_ec = std::f64::consts::TAU * radius / washer.elements as f64;
    if d_ec <= d_mel {
        warnings.push(format!(
            "hole segment d_ec = {d_ec:.4} (2 pi r / Wec) is not above d_mel = {d_mel:.4} (eq. 15): the washer control forces short elements at the hole"
        ));
    }
    // A ring quad of sides a and b has min_length a b / sqrt(a^2 + b^2): both sides must be
    // about 0.71 Eg or more for eq. 17's 0.5 Eg.
    let layer = washer.thickness / washer.layers as f64;
    let (a, b) = (d_ec.min(layer), d_ec.max(layer));
    let ring_min_length = a * b / (a * a + b * b).sqrt();
    if ring_min_length < d_mel {
        warnings.push(format!(
            "washer rings of {} elements and {layer:.4} per layer give elements of min_length about {ring_min_length:.4}, below 0.5 Eg = {d_mel:.4} (eq. 17): the washer control forces it",
            washer.elements
        ));
    }
    let ideal = (per_side * eg).clamp(lo16, hi16);
    let preferred = ideal.max(smallest);
    if preferred > hi16 {
        warnings.push(format!(
            "the washer rings need a box of side {preferred:.4}, above eq. 16's {hi16:.4} (2.727 Eg)"
        ));
    }
    let floor = smallest.max(lo16).min(preferred);
    let mut sides = vec![preferred];
    if floor < preferred {
        for k in 1..=SHRINK_STEPS {
            let t = k as f64 / SHRINK_STEPS as f64;
            sides.push(preferred + (floor - preferred) * t);
        }
    }
    let mut candidates = Vec::new();
    let mut last_err = None;
    for side in sides {
        let b = BoxSpec {
            center: DVec2::ZERO,
            side,
            angle: 0.0,
        };
        // Box segments at Eg if the template can make them well, else up to d_max, else
        // the plain template's own segments (a warning below says what that costs).
        let tries: Vec<Result<TemplateChoice, crate::Error>> = match forced {
            Some(c) if c.transitions() != [0; 4] || c.rows() != 1 => vec![Ok(c.clone())],
            Some(c) => vec![
                c.fitted(side, radius + washer.thickness, eg),
                c.fitted(side, radius + washer.thickness, d_max),
                Ok(c.clone()),
            ],
            None => vec![
                TemplateChoice::automatic(&b, &hole, washer, eg),
                TemplateChoice::automatic(&b, &hole, washer, d_max),
                Ok(plain.clone()),
            ],
        };
        // Of the templates that build, the one whose box segments come nearest Eg (in
        // ratio), those within [d_mel, d_max] first: a transition that halves the segments
        // below d_mel would put failing elements on both sides of the box.
        // Rank what builds: fewest template elements failing min_length or max_edge first
        // (rows that split a short mid-side spoke make thin elements), then box segments
        // within [d_mel, d_max], then nearest Eg.
        let mut built: Option<((usize, bool, f64), TemplateChoice)> = None;
        for choice in tries {
            match choice.and_then(|c| build(&b, &hole, washer, &c).map(|t| (c, t))) {
                Ok((c, t)) => {
                    let counts = c.side_counts();
                    let segs: Vec<f64> = counts.iter().map(|&n| side / n as f64).collect();
                    let inside = segs.iter().all(|&d| d >= d_mel && d <= d_max);
                    let off = segs
                        .iter()
                        .map(|&d| (d / eg).ln().abs())
                        .fold(0.0, f64::max);
                    let fails = size_failures(&t.mesh, d_mel, d_max);
                    let key = (fails, !inside, off);
                    let better = match &built {
                        None => true,
                        Some((k, _)) => (key.0, key.1, key.2) < (k.0, k.1, k.2),
                    };
                    if better {
                        built = Some((key, c));
                    }
                }
                Err(e) => last_err = Some(e.to_string()),
            }
        }
        let built = built.map(|(_, c)| c);
        if let Some(choice) = built {
            candidates.push(SizedBox { side, choice });
        }
    }
    if candidates.is_empty() {
        return Err(last_err.unwrap_or_else(|| "no box size fits".to_string()));
    }
    let first = &candidates[0];
    let counts = first.choice.side_counts();
    let d_b_max = counts
        .iter()
        .map(|&n| first.side / n as f64)
        .fold(0.0, f64::max);
    let d_b_min = counts
        .iter()
        .map(|&n| first.side / n as f64)
        .fold(f64::INFINITY, f64::min);
    if d_b_min < d_mel {
        warnings.push(format!(
            "box segment d_b = {d_b_min:.4} is below d_mel = {d_mel:.4} (eq. 15)"
        ));
    }
    if d_b_max > d_max {
        warnings.push(format!(
            "box segment d_b = {d_b_max:.4} is above d_max = {d_max:.4} (eq. 15)"
        ));
    }
    if d_ec > d_b_max * (1.0 + 1e-12) {
        warnings.push(format!(
            "hole segment d_ec = {d_ec:.4} is longer than the box segment d_b = {d_b_max:.4} (eq. 15 wants d_b >= d_ec)"
        ));
    }
    Ok(Sizing {
        candidates,
        warnings,
    })
}

/// Elements of a template mesh failing min_length (< d_mel) or max_edge (> d_max).
fn size_failures(mesh: &crate::mesh::Mesh, d_mel: f64, d_max: f64) -> usize {
    (0..mesh.elements.len())
        .filter(|&e| {
            let m = crate::quality::element_metrics(&mesh.element_points(e));
            m.min_length < d_mel || m.max_edge > d_max
        })
        .count()
}

/// The plain template for Wec: the hole orientation whose box sides are most even, node on
/// the axis on a tie (what `TemplateChoice::automatic` picks, without a box yet).
pub fn plain_choice(elements: u32) -> Result<TemplateChoice, String> {
    let spread = |c: &TemplateChoice| {
        let b = c.base_counts();
        b.iter().max().unwrap_or(&0) - b.iter().min().unwrap_or(&0)
    };
    let mut err = None;
    let mut best: Option<TemplateChoice> = None;
    for h in [HoleOrientation::NodeOnAxis, HoleOrientation::EdgeOnAxis] {
        match TemplateChoice::new(elements, h) {
            Ok(c) => {
                if best.as_ref().is_none_or(|b| spread(&c) < spread(b)) {
                    best = Some(c);
                }
            }
            Err(e) => err = Some(e.to_string()),
        }
    }
    best.ok_or_else(|| err.unwrap_or_default())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn washer(elements: u32, layers: u32, thickness: f64) -> WasherSpec {
        WasherSpec {
            elements,
            layers,
            thickness,
        }
    }

    #[test]
    fn candidates_shrink_and_every_one_builds() {
        // Eg 10 and a small washer: the preferred box is 2 Eg for Wec = 8 (2 segments a side).
        let s = size_box(2.0, &washer(8, 1, 1.5), 10.0, None).unwrap();
        assert!((s.candidates[0].side - 20.0).abs() < 1e-12, "{s:?}");
        for w in s.candidates.windows(2) {
            assert!(w[1].side < w[0].side);
        }
        let lo16 = 1.25 * K_TOL1 * 5.0;
        assert!(s.candidates.iter().all(|c| c.side >= lo16 - 1e-12));
    }

    #[test]
    fn sweep_respects_eq_15_16_or_warns() {
        let (mut total, mut failures) = (0, 0);
        for eg in [2.0, 5.0, 8.0] {
            for r in [1.0, 2.5, 4.0, 6.0] {
                for wec in 4..=20 {
                    for layers in 1..=2 {
                        for ratio in [0.3, 0.6, 1.0] {
                            let w = washer(wec, layers, ratio * r);
                            let s = match size_box(r, &w, eg, None) {
                                Ok(s) => s,
                                // Some odd counts have no template good enough (the hole
                                // then gets washer rings without a box); even ones must.
                                Err(e) if wec % 2 == 1 => {
                                    assert!(e.contains("TM_"), "{e}");
                                    failures += 1;
                                    continue;
                                }
                                Err(e) => {
                                    panic!("r {r} Wec {wec} Wnl {layers} t {ratio} Eg {eg}: {e}")
                                }
                            };
                            total += 1;
                            let side = s.candidates[0].side;
                            let hi16 = 2.0 * K_TOL2 * 1.5 * eg;
                            let lo16 = 1.25 * K_TOL1 * 0.5 * eg;
                            // Inside eq. 16, or above it with the warning that says why.
                            assert!(side > lo16 - 1e-9);
                            assert!(
                                side <= hi16 + 1e-9
                                    || s.warnings.iter().any(|w| w.contains("eq. 16")),
                                "{side} {:?}",
                                s.warnings
                            );
                            // The washer rings fit with room for one more ring.
                            assert!(
                                0.5 * side >= r + w.thickness + w.thickness / layers as f64 - 1e-9
                            );
                            let d_ec = std::f64::consts::TAU * r / wec as f64;
                            if d_ec <= 0.5 * eg {
                                assert!(s.warnings.iter().any(|w| w.contains("d_ec")));
                            }
                        }
                    }
                }
            }
        }
        assert!(
            failures < total / 4,
            "{failures} of {} sized cases have no box",
            total + failures
        );
    }
}
