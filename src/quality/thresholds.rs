//! Table I of the paper, with HyperMesh's default fail levels where the table says
//! "solver dependent". Length thresholds are factors of Eg. The defaults are
//! [`crate::mesh::limits`], the levels the mesher steers by.

use crate::mesh::limits;

/// Fail levels of the quality report, and the material and weights of its whole-mesh figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds {
    /// min_length fails below this factor times Eg (d_MEL, eq. 17).
    pub min_length_factor: f64,
    /// max_edge fails above this factor times Eg (d_MAXEL).
    pub max_edge_factor: f64,
    /// A quad's scaled Jacobian fails below this (Table I: 0.48).
    pub min_scaled_jacobian: f64,
    /// Longest / shortest edge fails above this (Table I: 4).
    pub max_aspect_ratio: f64,
    /// Quad warpage fails above this many degrees (HyperMesh default: 15).
    pub max_warpage_deg: f64,
    /// Skew fails above this many degrees (HyperMesh default: 40).
    pub max_skew_deg: f64,
    /// Quad taper fails above this (HyperMesh default: 0.6).
    pub max_taper: f64,
    /// A quad angle below this many degrees fails (Table I: 30).
    pub quad_min_angle_deg: f64,
    /// A quad angle above this many degrees fails (Table I: 150).
    pub quad_max_angle_deg: f64,
    /// A triangle angle below this many degrees fails (Table I: 20).
    pub tria_min_angle_deg: f64,
    /// A triangle angle above this many degrees fails (Table I: 140).
    pub tria_max_angle_deg: f64,
    /// The whole mesh fails above this triangle percentage.
    pub max_tria_percent: f64,
    /// The crash goal: at most this percentage of elements failing any one criterion
    /// (paper section 8: 0.005 %), and none failing min_length.
    pub goal_failed_percent: f64,
    /// Sound speed c = sqrt(E / (rho (1 - nu^2))) for the time step, in length units per
    /// second (steel in mm: 5.422e6 mm/s).
    pub sound_speed: f64,
    /// Weights of the mesh condition number (eq. 18).
    pub condition_weights: ConditionWeights,
}

/// Weights w1..w4 of the mesh condition number, eq. 18 read as a weighted harmonic mean
/// (paper-notes item 12). A weight of 0 leaves its term out; the default is 1 for each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConditionWeights {
    /// w1, on M_ang: the fraction of elements whose angles all lie within 10 degrees of ideal.
    pub angle: f64,
    /// w2, on M_s: the fraction of elements whose mean edge length exceeds 0.9 Eg.
    pub size: f64,
    /// w3, on M_dist: the harmonic mean of the scaled Jacobian.
    pub distortion: f64,
    /// w4, on M_qd: the quad fraction.
    pub quad: f64,
}

impl Default for ConditionWeights {
    fn default() -> Self {
        ConditionWeights {
            angle: 1.0,
            size: 1.0,
            distortion: 1.0,
            quad: 1.0,
        }
    }
}

/// Young's modulus of steel in the t-mm-s unit system crash models use, MPa.
pub const STEEL_E: f64 = 210_000.0;
/// Density of steel, t/mm^3.
pub const STEEL_RHO: f64 = 7.85e-9;
/// Poisson's ratio of steel.
pub const STEEL_NU: f64 = 0.3;

/// Plane-stress sound speed of a shell material.
pub fn sound_speed(e: f64, rho: f64, nu: f64) -> f64 {
    (e / (rho * (1.0 - nu * nu))).sqrt()
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            min_length_factor: limits::MIN_LENGTH_FACTOR,
            max_edge_factor: limits::MAX_EDGE_FACTOR,
            min_scaled_jacobian: limits::MIN_SCALED_JACOBIAN,
            max_aspect_ratio: limits::MAX_ASPECT_RATIO,
            max_warpage_deg: limits::MAX_WARPAGE_DEG,
            max_skew_deg: limits::MAX_SKEW_DEG,
            max_taper: limits::MAX_TAPER,
            quad_min_angle_deg: limits::QUAD_ANGLES_DEG.0,
            quad_max_angle_deg: limits::QUAD_ANGLES_DEG.1,
            tria_min_angle_deg: limits::TRIA_ANGLES_DEG.0,
            tria_max_angle_deg: limits::TRIA_ANGLES_DEG.1,
            max_tria_percent: 5.0,
            goal_failed_percent: 0.005,
            sound_speed: sound_speed(STEEL_E, STEEL_RHO, STEEL_NU),
            condition_weights: ConditionWeights::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steel_sound_speed_is_the_documented_one() {
        let c = Thresholds::default().sound_speed;
        assert!((c - 5.422e6).abs() < 0.001e6, "{c}");
    }
}
