//! Which template: the TM_NHPQ designation of eq. 14, the box side counts it needs, and the
//! automatic choice from Wec and the box size.

use super::{BoxSpec, HoleSpec, WasherSpec};
use crate::error::{Error, Result};
use std::f64::consts::TAU;

/// H of eq. 14: how the hole nodes sit relative to the box axis (side 0's direction).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum HoleOrientation {
    /// H = 1: a hole node on the box axis, so the ring spoke there is perpendicular to the
    /// box side it faces.
    NodeOnAxis,
    /// H = 2: a hole edge centred on the box axis, parallel to the box side it faces.
    EdgeOnAxis,
    /// H = 3: any other clocking. Not built: the template places the hole nodes itself
    /// (paper-notes item 9), so the Imprinter never needs it.
    Other,
}

impl HoleOrientation {
    pub fn code(self) -> u32 {
        match self {
            HoleOrientation::NodeOnAxis => 1,
            HoleOrientation::EdgeOnAxis => 2,
            HoleOrientation::Other => 3,
        }
    }

    fn from_code(c: u32) -> Option<HoleOrientation> {
        match c {
            1 => Some(HoleOrientation::NodeOnAxis),
            2 => Some(HoleOrientation::EdgeOnAxis),
            3 => Some(HoleOrientation::Other),
            _ => None,
        }
    }
}

/// P of eq. 14: the parity class of Wec.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Parity {
    DivisibleBy4,
    Even,
    Odd,
}

impl Parity {
    pub fn of(elements: u32) -> Parity {
        if elements % 4 == 0 {
            Parity::DivisibleBy4
        } else if elements % 2 == 0 {
            Parity::Even
        } else {
            Parity::Odd
        }
    }

    pub fn code(self) -> u32 {
        match self {
            Parity::DivisibleBy4 => 1,
            Parity::Even => 2,
            Parity::Odd => 3,
        }
    }
}

/// Q of eq. 14: which element kinds the template uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum QuadClass {
    /// Q = 1, the only class built: odd Wec leaves its parity to the boolean face.
    AllQuad,
    /// Q = 2 (not built).
    QuadDominant,
    /// Q = 3 (not built).
    Triangles,
}

impl QuadClass {
    pub fn code(self) -> u32 {
        match self {
            QuadClass::AllQuad => 1,
            QuadClass::QuadDominant => 2,
            QuadClass::Triangles => 3,
        }
    }
}

/// Wec limits: below 4 a box corner has no ring node of its own; above 256 the hole is a
/// polygon finer than any crash mesh wants.
pub const MIN_ELEMENTS: u32 = 4;
pub const MAX_ELEMENTS: u32 = 256;

/// One template of the family: Wec, the hole orientation H, and how many 1-to-3 transitions
/// each box side gets. Everything else (parity, corner spokes, side counts) follows.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TemplateChoice {
    elements: u32,
    orientation: HoleOrientation,
    /// Outer-ring node index joined to each box corner, increasing, `corner_nodes[0]`
    /// possibly negative (indices are taken modulo Wec).
    corner_nodes: [i64; 4],
    transitions: [u32; 4],
    /// Rows of the mapping layer (1 = the paper's single layer); more rows split every
    /// spoke evenly so a large box keeps short radial edges.
    rows: u32,
}

/// Most mapping rows a template takes.
pub const MAX_ROWS: u32 = 16;

fn invalid(template: impl Into<String>, what: String) -> Error {
    Error::InvalidTemplate {
        template: template.into(),
        what,
    }
}

impl TemplateChoice {
    /// The plain template (no transitions) for Wec = `elements` and orientation H.
    ///
    /// Each box corner is joined to the outer-ring node nearest it in angle. A corner
    /// exactly between two nodes (Wec = 8, H = 2 for one) takes the clockwise node at corners
    /// 0 and 2 and the counter-clockwise one at corners 1 and 3, which keeps the template
    /// symmetric about both box axes.
    pub fn new(elements: u32, orientation: HoleOrientation) -> Result<TemplateChoice> {
        let label = || format!("TM_{elements}_{}", orientation.code());
        if !(MIN_ELEMENTS..=MAX_ELEMENTS).contains(&elements) {
            return Err(invalid(
                label(),
                format!("Wec must be {MIN_ELEMENTS}..={MAX_ELEMENTS}, got {elements}"),
            ));
        }
        let h = match orientation {
            HoleOrientation::NodeOnAxis => 0,
            HoleOrientation::EdgeOnAxis => 1,
            HoleOrientation::Other => {
                return Err(Error::NotImplemented(format!(
                "{}: hole orientation H = 3 (the template clocks the hole itself; use H = 1 or 2)",
                label()
            )))
            }
        };
        // Corner k sits at angle (2k - 3) pi / 4, ring node i at (i + h / 2) 2 pi / N: in
        // units of the ring spacing the corner is at (N (2k - 3) - 4h) / 8, exactly.
        let n = elements as i64;
        let mut corner_nodes = [0i64; 4];
        for (k, c) in corner_nodes.iter_mut().enumerate() {
            let num = n * (2 * k as i64 - 3) - 4 * h;
            let (q, r) = (num.div_euclid(8), num.rem_euclid(8));
            *c = match r.cmp(&4) {
                std::cmp::Ordering::Less => q,
                std::cmp::Ordering::Greater => q + 1,
                std::cmp::Ordering::Equal => q + (k as i64 % 2),
            };
        }
        let choice = TemplateChoice {
            elements,
            orientation,
            corner_nodes,
            transitions: [0; 4],
            rows: 1,
        };
        if let Some(s) = choice.base_counts().iter().position(|&b| b == 0) {
            return Err(invalid(
                label(),
                format!(
                    "with {elements} hole nodes and H = {}, corners {s} and {} share one ring node",
                    orientation.code(),
                    (s + 1) % 4
                ),
            ));
        }
        Ok(choice)
    }

    /// The same template with `transitions[s]` 1-to-3 transitions on side `s` (each adds
    /// two box segments), placed on the ring edges nearest the side's middle. At most one
    /// per ring edge of the side.
    pub fn with_transitions(&self, transitions: [u32; 4]) -> Result<TemplateChoice> {
        let base = self.base_counts();
        for s in 0..4 {
            if transitions[s] > base[s] {
                return Err(invalid(
                    self.name(),
                    format!(
                        "side {s} has {} ring edges, so at most {} transitions, not {}",
                        base[s], base[s], transitions[s]
                    ),
                ));
            }
        }
        Ok(TemplateChoice {
            transitions,
            ..self.clone()
        })
    }

    /// The same template with `rows` rows in its mapping layer (1..=16), the transitions in
    /// the outermost.
    pub fn with_rows(&self, rows: u32) -> Result<TemplateChoice> {
        if !(1..=MAX_ROWS).contains(&rows) {
            return Err(invalid(
                self.name(),
                format!("mapping rows must be 1..={MAX_ROWS}, got {rows}"),
            ));
        }
        Ok(TemplateChoice {
            rows,
            ..self.clone()
        })
    }

    /// The same template with the given box side counts, if transitions can make them.
    pub fn with_side_counts(&self, counts: [u32; 4]) -> Result<TemplateChoice> {
        let base = self.base_counts();
        let mut t = [0u32; 4];
        for s in 0..4 {
            if counts[s] < base[s] || (counts[s] - base[s]) % 2 != 0 {
                return Err(invalid(
                    self.name(),
                    format!(
                        "side {s} has {} ring edges; its count must be that plus an even number, not {}",
                        base[s], counts[s]
                    ),
                ));
            }
            t[s] = (counts[s] - base[s]) / 2;
        }
        self.with_transitions(t)
    }

    /// The template a name designates: `TM_N_H_P_Q`, optionally followed by
    /// `_b<n0>-<n1>-<n2>-<n3>` for box side counts with transitions and `_r<rows>` for a
    /// mapping layer of several rows (what [`Self::name`] writes).
    pub fn from_name(name: &str) -> Result<TemplateChoice> {
        let bad = |what: &str| invalid(name, what.to_string());
        let parts: Vec<&str> = name.split('_').collect();
        if parts.len() < 5 || parts.len() > 7 || parts[0] != "TM" {
            return Err(bad(
                "a template name is TM_N_H_P_Q, then optionally _b<n0>-<n1>-<n2>-<n3> and _r<rows>",
            ));
        }
        let num = |s: &str, what: &str| {
            s.parse::<u32>()
                .map_err(|_| invalid(name, format!("{what} '{s}' is not a number")))
        };
        let n = num(parts[1], "N")?;
        let h = num(parts[2], "H")?;
        let p = num(parts[3], "P")?;
        let q = num(parts[4], "Q")?;
        let orientation =
            HoleOrientation::from_code(h).ok_or_else(|| bad("H must be 1, 2 or 3"))?;
        if p != Parity::of(n).code() {
            return Err(invalid(
                name,
                format!(
                    "P = {p} does not match N = {n} (its parity class is {})",
                    Parity::of(n).code()
                ),
            ));
        }
        match q {
            1 => {}
            2 | 3 => {
                return Err(Error::NotImplemented(format!(
                    "{name}: quad class Q = {q} (templates are all-quad; odd Wec leaves its parity to the boolean face)"
                )))
            }
            _ => return Err(bad("Q must be 1, 2 or 3")),
        }
        let mut choice = TemplateChoice::new(n, orientation)?;
        let mut rest = &parts[5..];
        if let Some(b) = rest.first().and_then(|p| p.strip_prefix('b')) {
            let counts: Vec<u32> = b
                .split('-')
                .map(|c| num(c, "side count"))
                .collect::<Result<_>>()?;
            let counts: [u32; 4] = counts
                .try_into()
                .map_err(|_| bad("the side-count suffix has 4 counts"))?;
            choice = choice.with_side_counts(counts)?;
            rest = &rest[1..];
        }
        if let Some(r) = rest.first().and_then(|p| p.strip_prefix('r')) {
            choice = choice.with_rows(num(r, "rows")?)?;
            rest = &rest[1..];
        }
        if !rest.is_empty() {
            return Err(bad(
                "after TM_N_H_P_Q only _b<n0>-<n1>-<n2>-<n3> then _r<rows> may follow",
            ));
        }
        Ok(choice)
    }

    /// The automatic choice from Wec and the box size: the orientation whose box sides are
    /// most even (H = 1 on a tie), then what [`Self::fitted`] adds for `max_box_segment`
    /// (d_max of eq. 15, or Eg for d_b <= d_g).
    pub fn automatic(
        box_: &BoxSpec,
        hole: &HoleSpec,
        washer: &WasherSpec,
        max_box_segment: f64,
    ) -> Result<TemplateChoice> {
        let wec = washer.elements;
        let spread = |c: &TemplateChoice| {
            let b = c.base_counts();
            b.iter().max().unwrap_or(&0) - b.iter().min().unwrap_or(&0)
        };
        let plain = [HoleOrientation::NodeOnAxis, HoleOrientation::EdgeOnAxis]
            .into_iter()
            .filter_map(|h| TemplateChoice::new(wec, h).ok())
            .min_by_key(spread);
        let Some(plain) = plain else {
            // Both orientations fail for the same reason: report it.
            return TemplateChoice::new(wec, HoleOrientation::NodeOnAxis);
        };
        plain.fitted(box_.side, hole.radius + washer.thickness, max_box_segment)
    }

    /// This template fitted to a box of side `side` around a washer of outer radius
    /// `washer_radius` (r + Wlthk) so that no edge outside the washer is longer than
    /// `max_box_segment`: on each side the fewest transitions that bring its segments down to
    /// it, rounded up to keep the side symmetric where the ring edges allow, and enough
    /// mapping rows to split the longest (corner) spoke into pieces no longer than it (at
    /// least two when there are transitions).
    pub fn fitted(
        &self,
        side: f64,
        washer_radius: f64,
        max_box_segment: f64,
    ) -> Result<TemplateChoice> {
        if !(side.is_finite() && side > 0.0 && max_box_segment.is_finite() && max_box_segment > 0.0)
        {
            return Err(invalid(
                self.name(),
                format!(
                    "box side {side} and largest box segment {max_box_segment} must be finite and > 0"
                ),
            ));
        }
        let base = self.base_counts();
        let mut t = [0u32; 4];
        for s in 0..4 {
            // The fewest segments that keep side / n <= max (a hair of slack for rounding).
            let need = ((side / max_box_segment) * (1.0 - 1e-12)).ceil().max(1.0);
            if need > (3 * base[s]) as f64 {
                return Err(invalid(
                    self.name(),
                    format!(
                        "box side {side} needs {need} segments of at most {max_box_segment}; side {s} can have at most {} (one transition per ring edge)",
                        3 * base[s]
                    ),
                ));
            }
            let need = need as u32;
            if need > base[s] {
                let mut ts = (need - base[s]).div_ceil(2);
                if (base[s] - ts) % 2 == 1 && ts < base[s] {
                    ts += 1;
                }
                t[s] = ts;
            }
        }
        let spoke = (side * std::f64::consts::FRAC_1_SQRT_2 - washer_radius).max(0.0);
        let mut rows = ((spoke / max_box_segment) * (1.0 - 1e-12)).ceil().max(1.0);
        if t.iter().any(|&x| x > 0) {
            // A transition straight off the ring flares too much: it gets a row of its own.
            rows = rows.max(2.0);
        }
        if rows > MAX_ROWS as f64 {
            return Err(invalid(
                self.name(),
                format!(
                    "a corner spoke of {spoke} needs {rows} rows of at most {max_box_segment}; the limit is {MAX_ROWS}"
                ),
            ));
        }
        self.with_transitions(t)?.with_rows(rows as u32)
    }

    /// Every template for Wec = `elements` (one mapping row) that is symmetric about both box
    /// axes or as near as the ring allows (sides 0, 2 alike and sides 1, 3 alike, transitions
    /// centred on each side), fewest box segments first: what the Imprinter can ask for.
    /// Whether one builds depends on the box ([`crate::template::build`] says). Empty when
    /// Wec is out of range.
    pub fn candidates(elements: u32) -> Vec<TemplateChoice> {
        let mut out = Vec::new();
        for h in [HoleOrientation::NodeOnAxis, HoleOrientation::EdgeOnAxis] {
            let Ok(plain) = TemplateChoice::new(elements, h) else {
                continue;
            };
            let b = plain.base_counts();
            let centred = |edges: u32| -> Vec<u32> {
                (0..=edges)
                    .filter(|t| *t == 0 || (edges - t) % 2 == 0)
                    .collect()
            };
            for &t02 in &centred(b[0].min(b[2])) {
                for &t13 in &centred(b[1].min(b[3])) {
                    if let Ok(c) = plain.with_transitions([t02, t13, t02, t13]) {
                        out.push(c);
                    }
                }
            }
        }
        out.sort_by_key(|c| (c.box_segments(), c.clone()));
        out.dedup();
        out
    }

    /// `TM_N_H_P_Q`, with `_b<n0>-<n1>-<n2>-<n3>` appended when the template has transitions
    /// and `_r<rows>` when its mapping layer has more than one row.
    pub fn name(&self) -> String {
        let mut s = format!(
            "TM_{}_{}_{}_{}",
            self.elements,
            self.orientation.code(),
            self.parity().code(),
            self.quad_class().code()
        );
        if self.transitions != [0; 4] {
            let c = self.side_counts();
            s.push_str(&format!("_b{}-{}-{}-{}", c[0], c[1], c[2], c[3]));
        }
        if self.rows > 1 {
            s.push_str(&format!("_r{}", self.rows));
        }
        s
    }

    /// Rows of the mapping layer.
    pub fn rows(&self) -> u32 {
        self.rows
    }

    pub fn elements(&self) -> u32 {
        self.elements
    }

    pub fn orientation(&self) -> HoleOrientation {
        self.orientation
    }

    pub fn parity(&self) -> Parity {
        Parity::of(self.elements)
    }

    pub fn quad_class(&self) -> QuadClass {
        QuadClass::AllQuad
    }

    /// Transitions per box side.
    pub fn transitions(&self) -> [u32; 4] {
        self.transitions
    }

    /// Outer-ring edges between the spokes of corner s and corner s + 1: the side counts
    /// without transitions.
    pub fn base_counts(&self) -> [u32; 4] {
        let j = self.corner_nodes;
        let next = |s: usize| {
            if s == 3 {
                j[0] + self.elements as i64
            } else {
                j[s + 1]
            }
        };
        std::array::from_fn(|s| (next(s) - j[s]).max(0) as u32)
    }

    /// Segments on each box side (side 0 from corner 0 to corner 1, corners
    /// counter-clockwise from the box's (-, -) corner): what the Imprinter puts on the box.
    pub fn side_counts(&self) -> [u32; 4] {
        let b = self.base_counts();
        std::array::from_fn(|s| b[s] + 2 * self.transitions[s])
    }

    /// Total box boundary segments (odd exactly when Wec is odd).
    pub fn box_segments(&self) -> u32 {
        self.side_counts().iter().sum()
    }

    /// Angles of the hole nodes in radians from the box axis (side 0's direction),
    /// counter-clockwise, node 0 first: `(k + h / 2) 2 pi / Wec`, h = 0 for H = 1 and 1 for
    /// H = 2. Add the box angle to get angles from the u axis.
    pub fn hole_node_angles(&self) -> Vec<f64> {
        let half = match self.orientation {
            HoleOrientation::EdgeOnAxis => 0.5,
            _ => 0.0,
        };
        let n = self.elements as f64;
        (0..self.elements)
            .map(|k| (k as f64 + half) * TAU / n)
            .collect()
    }

    /// Outer-ring node joined to each box corner (indices modulo Wec).
    pub(crate) fn corner_nodes(&self) -> [i64; 4] {
        self.corner_nodes
    }
}

/// Box side counts of the plain template for Wec and H (the lead's `box_side_counts`).
pub fn box_side_counts(elements: u32, orientation: HoleOrientation) -> Result<[u32; 4]> {
    Ok(TemplateChoice::new(elements, orientation)?.side_counts())
}

#[cfg(test)]
mod tests {
    use super::*;
    use HoleOrientation::*;

    #[test]
    fn side_counts_follow_the_issue() {
        // N divisible by 4: N / 4 per side, corners at ring nodes.
        for n in [4, 12, 20] {
            assert_eq!(box_side_counts(n, EdgeOnAxis).unwrap(), [n / 4; 4]);
        }
        for n in [8, 16] {
            assert_eq!(box_side_counts(n, NodeOnAxis).unwrap(), [n / 4; 4]);
        }
        // N = 4m + 2: (m, m + 1, m, m + 1) or its turn.
        assert_eq!(box_side_counts(6, NodeOnAxis).unwrap(), [1, 2, 1, 2]);
        assert_eq!(box_side_counts(10, EdgeOnAxis).unwrap(), [2, 3, 2, 3]);
        assert_eq!(box_side_counts(10, NodeOnAxis).unwrap(), [3, 2, 3, 2]);
        // Odd: sides 0 and 2 alike (mirror about the axis), odd total.
        let c = box_side_counts(7, NodeOnAxis).unwrap();
        assert_eq!(c[0], c[2]);
        assert_eq!(c.iter().sum::<u32>(), 7);
        // A corner midway between ring nodes: the symmetric tie break.
        assert_eq!(box_side_counts(8, EdgeOnAxis).unwrap(), [3, 1, 3, 1]);
        assert!(TemplateChoice::new(4, NodeOnAxis).is_err());
        assert!(TemplateChoice::new(3, NodeOnAxis).is_err());
        assert!(matches!(
            TemplateChoice::new(8, Other),
            Err(Error::NotImplemented(_))
        ));
    }

    #[test]
    fn names_round_trip() {
        let c = TemplateChoice::new(8, NodeOnAxis).unwrap();
        assert_eq!(c.name(), "TM_8_1_1_1");
        assert_eq!(TemplateChoice::from_name("TM_8_1_1_1").unwrap(), c);
        let t = TemplateChoice::new(4, EdgeOnAxis)
            .unwrap()
            .with_transitions([1; 4])
            .unwrap();
        assert_eq!(t.name(), "TM_4_2_1_1_b3-3-3-3");
        assert_eq!(TemplateChoice::from_name(&t.name()).unwrap(), t);
        assert_eq!(
            TemplateChoice::new(7, NodeOnAxis).unwrap().name(),
            "TM_7_1_3_1"
        );
        for bad in [
            "TM_8_1_2_1",
            "TM_8_4_1_1",
            "XX_8_1_1_1",
            "TM_8_1_1",
            "TM_4_2_1_1_b2-3-3-3",
        ] {
            assert!(TemplateChoice::from_name(bad).is_err(), "{bad}");
        }
        assert!(matches!(
            TemplateChoice::from_name("TM_8_1_1_2"),
            Err(Error::NotImplemented(_))
        ));
    }

    #[test]
    fn hole_angles_per_orientation() {
        let a = TemplateChoice::new(8, NodeOnAxis)
            .unwrap()
            .hole_node_angles();
        assert_eq!(a[0], 0.0);
        let b = TemplateChoice::new(12, EdgeOnAxis)
            .unwrap()
            .hole_node_angles();
        assert!((b[0] - TAU / 24.0).abs() < 1e-15 && b.len() == 12);
    }

    #[test]
    fn automatic_adds_transitions_for_big_boxes() {
        let w = WasherSpec {
            elements: 4,
            layers: 1,
            thickness: 0.5,
        };
        let small = BoxSpec {
            center: glam::DVec2::ZERO,
            side: 4.0,
            angle: 0.0,
        };
        let hole = HoleSpec {
            center: glam::DVec2::ZERO,
            radius: 1.0,
        };
        let c = TemplateChoice::automatic(&small, &hole, &w, 5.0).unwrap();
        assert_eq!(c.name(), "TM_4_2_1_1");
        let big = BoxSpec {
            side: 12.0,
            ..small
        };
        let c = TemplateChoice::automatic(&big, &hole, &w, 5.0).unwrap();
        assert_eq!(c.side_counts(), [3; 4]);
        // Corner spoke 12 / sqrt 2 - 1.5 = 6.99: two rows of at most 5.
        assert_eq!(c.name(), "TM_4_2_1_1_b3-3-3-3_r2");
        assert_eq!(TemplateChoice::from_name(&c.name()).unwrap(), c);
        assert!(TemplateChoice::automatic(&big, &hole, &w, 1.0).is_err());
        let w8 = WasherSpec { elements: 8, ..w };
        assert_eq!(
            TemplateChoice::automatic(&small, &hole, &w8, 5.0)
                .unwrap()
                .name(),
            "TM_8_1_1_1"
        );
    }

    #[test]
    fn candidates_are_sorted_and_named_uniquely() {
        for n in 4..=20 {
            let c = TemplateChoice::candidates(n);
            assert!(!c.is_empty(), "{n}");
            let mut names: Vec<String> = c.iter().map(|c| c.name()).collect();
            assert!(c
                .windows(2)
                .all(|w| w[0].box_segments() <= w[1].box_segments()));
            names.sort();
            names.dedup();
            assert_eq!(names.len(), c.len());
        }
    }
}
