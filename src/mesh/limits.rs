//! Table I's fail levels (paper, with HyperMesh's defaults where the table says "solver
//! dependent"), as the mesher's passes steer by them before any quality report exists. The
//! report's defaults ([`crate::quality::Thresholds`]) are these same constants, so a pass
//! that judges an element cannot drift from the report that judges the mesh. Lengths are
//! factors of Eg.

/// min_length (eq. 17, d_MEL) fails below this times Eg.
pub const MIN_LENGTH_FACTOR: f64 = 0.5;
/// max_edge (d_MAXEL) fails above this times Eg.
pub const MAX_EDGE_FACTOR: f64 = 1.5;
/// A quad corner angle outside this range, in degrees, fails.
pub const QUAD_ANGLES_DEG: (f64, f64) = (30.0, 150.0);
/// A triangle corner angle outside this range, in degrees, fails.
pub const TRIA_ANGLES_DEG: (f64, f64) = (20.0, 140.0);
/// A quad's scaled Jacobian fails below this.
pub const MIN_SCALED_JACOBIAN: f64 = 0.48;
/// Longest over shortest edge fails above this.
pub const MAX_ASPECT_RATIO: f64 = 4.0;
/// Skew fails above this many degrees.
pub const MAX_SKEW_DEG: f64 = 40.0;
/// A quad's taper fails above this.
pub const MAX_TAPER: f64 = 0.6;
/// A quad's warpage fails above this many degrees (out of plane: the report's alone, the
/// mesher works in the face's (u, v)).
pub const MAX_WARPAGE_DEG: f64 = 15.0;

/// The angle range of an element with `corners` corners (4: quad, else triangle).
pub fn angles_deg(corners: usize) -> (f64, f64) {
    if corners == 4 {
        QUAD_ANGLES_DEG
    } else {
        TRIA_ANGLES_DEG
    }
}
