//! Every tunable of the library, with the paper's defaults. A NULL options handle in the C
//! API means exactly `Options::default()`.

use crate::geom::circle::DEFAULT_CIRCLE_TOLERANCE;
use crate::quality::Thresholds;

/// How the face's mesh-flow direction is chosen (paper sections 4-5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DirectionMethod {
    /// User crash direction if given, else MOBB when its area test passes, else the cross
    /// field, else the parameter axes.
    #[default]
    Auto,
    Mobb,
    CrossField,
    /// The parameter axes (u, v).
    Uv,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// A_FT of eq. 1, read as area(MOBB) / area(outer loop) <= A_FT (paper-notes item 1).
    pub area_factor: f64,
    pub direction_method: DirectionMethod,
    /// Largest radial deviation, as a fraction of the fitted radius, for a hole to count as
    /// a circle (washer-hole candidate).
    pub circle_tolerance: f64,
    /// Table I thresholds for the quality report.
    pub thresholds: Thresholds,
    /// Forces the washer template of every box-with-hole face, by name (`TM_8_1_1_1`, see
    /// `template::TemplateChoice::from_name`); `None` lets the Imprinter choose from Wec and
    /// the box size.
    pub washer_template: Option<String>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            area_factor: 2.2,
            direction_method: DirectionMethod::Auto,
            circle_tolerance: DEFAULT_CIRCLE_TOLERANCE,
            thresholds: Thresholds::default(),
            washer_template: None,
        }
    }
}
