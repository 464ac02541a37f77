//! `bxi_options`: every tunable, with the paper's defaults.

use super::boundary::{need_out, write_out, Fail, FfiResult};
use super::handle::{self, Handle};
use super::status::bxi_status;
use crate::options::{DirectionMethod, Options};
use crate::template::TemplateChoice;
use std::ffi::{c_char, CStr};
use std::sync::{Mutex, PoisonError};

/// The tunables of validation, meshing and the quality report. Wherever a call takes a
/// `const bxi_options *`, NULL means the defaults, which are exactly what `bxi_options_new`
/// makes.
///
/// - Created by `bxi_options_new`; freed by the caller with `bxi_options_free`, exactly once.
/// - Calls copy what they need: options may be changed or freed as soon as a call returns.
/// - Thread-safe: calls on one options object from several threads are serialised inside.
pub struct bxi_options {
    _private: [u8; 0],
}

pub(crate) struct OptionsHandle(Mutex<Options>);

impl Handle for OptionsHandle {
    type C = bxi_options;
    const C_NAME: &'static str = "bxi_options";
}

/// The options behind a handle, or the defaults for NULL.
pub(crate) fn options_or_default(options: *const bxi_options) -> FfiResult<Options> {
    if options.is_null() {
        return Ok(Options::default());
    }
    let h = handle::get::<OptionsHandle>(options, "options")?;
    // Every change is one field assignment, so no panic can leave options half-changed.
    let o = h.0.lock().unwrap_or_else(PoisonError::into_inner).clone();
    Ok(o)
}

/// How the mesh-flow direction of a face is chosen.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum bxi_direction_method {
    /// The crash direction if set, else the MOBB axis when its area test passes, else the
    /// cross field, else the parameter axes (default).
    Auto = 0,
    Mobb = 1,
    CrossField = 2,
    /// The parameter axes (u, v).
    Uv = 3,
}

/// Makes options holding the defaults. `options_out`: required; the caller frees the
/// result with `bxi_options_free`.
#[no_mangle]
pub extern "C" fn bxi_options_new(options_out: *mut *mut bxi_options) -> bxi_status {
    ffi_guard!("bxi_options_new", {
        need_out(options_out, "options_out")?;
        let h = handle::insert(OptionsHandle(Mutex::new(Options::default())))?;
        // SAFETY: checked non-NULL.
        unsafe { write_out(options_out, h, "options_out") }
    })
}

/// Frees options. NULL is a no-op; a freed or foreign handle changes nothing and sets the
/// last error.
#[no_mangle]
pub extern "C" fn bxi_options_free(options: *mut bxi_options) {
    ffi_guard!("bxi_options_free", {
        handle::remove::<OptionsHandle>(options, "options")
    });
}

/// Sets the direction method: a `bxi_direction_method` value, else
/// `BXI_STATUS_INVALID_ARGUMENT`.
#[no_mangle]
pub extern "C" fn bxi_options_set_direction_method(
    options: *mut bxi_options,
    method: u32,
) -> bxi_status {
    ffi_guard!("bxi_options_set_direction_method", {
        let m = match method {
            0 => DirectionMethod::Auto,
            1 => DirectionMethod::Mobb,
            2 => DirectionMethod::CrossField,
            3 => DirectionMethod::Uv,
            _ => {
                return Err(Fail::invalid(format!(
                    "method {method} is not a bxi_direction_method (0 to 3)"
                )))
            }
        };
        update(options, |o| o.direction_method = m)
    })
}

fn update(options: *mut bxi_options, f: impl FnOnce(&mut Options)) -> FfiResult<()> {
    let h = handle::get::<OptionsHandle>(options, "options")?;
    f(&mut h.0.lock().unwrap_or_else(PoisonError::into_inner));
    Ok(())
}

/// A closed range of accepted values; NaN and infinities are never accepted.
fn check(name: &str, value: f64, lo: f64, hi: f64) -> FfiResult<()> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        let hi = if hi == f64::MAX {
            "inf)".to_string()
        } else {
            format!("{hi}]")
        };
        Err(Fail::invalid(format!(
            "{name} must be finite and in [{lo}, {hi}, got {value}"
        )))
    }
}

/// Smallest positive value a "> 0" parameter accepts.
const POSITIVE: f64 = f64::MIN_POSITIVE;

/// Forces the washer template of every box-with-hole face, by name (`TM_N_H_P_Q`, for
/// example "TM_8_1_1_1", optionally with `_b<n0>-<n1>-<n2>-<n3>` and `_r<rows>`); NULL
/// restores the default, the Imprinter's choice from Wec and the box size. A malformed
/// name is `BXI_STATUS_INVALID_TEMPLATE` at once, options unchanged; whether the template
/// fits a given hole is decided when meshing.
#[no_mangle]
pub extern "C" fn bxi_options_set_washer_template(
    options: *mut bxi_options,
    name: *const c_char,
) -> bxi_status {
    ffi_guard!("bxi_options_set_washer_template", {
        let name = if name.is_null() {
            None
        } else {
            // SAFETY: non-NULL and, as documented, NUL-terminated.
            let s = unsafe { CStr::from_ptr(name) }
                .to_str()
                .map_err(|e| Fail::invalid(format!("name is not UTF-8: {e}")))?;
            TemplateChoice::from_name(s)?;
            Some(s.to_string())
        };
        update(options, |o| o.washer_template = name)
    })
}

/// Checks and applies one tunable; an out-of-range, NaN or infinite value is
/// `BXI_STATUS_INVALID_ARGUMENT` and leaves the options unchanged.
fn set(
    options: *mut bxi_options,
    function: &'static str,
    name: &str,
    value: f64,
    range: (f64, f64),
    apply: impl FnOnce(&mut Options, f64),
) -> bxi_status {
    super::boundary::run_status(function, move || {
        check(name, value, range.0, range.1)?;
        update(options, |o| apply(o, value))
    })
}

// The setters are written out rather than made by a macro: cbindgen reads the source
// without expanding macros, and each one needs its own documented prototype in the header.

/// A_FT of eq. 1: the MOBB axis is used when area(MOBB) / area(outer loop) <= this.
/// Default 2.2; range (0, inf) (below 1 the MOBB never qualifies).
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_area_factor(options: *mut bxi_options, value: f64) -> bxi_status {
    set(
        options,
        "bxi_options_set_area_factor",
        "area_factor",
        value,
        (POSITIVE, f64::MAX),
        |o, v| o.area_factor = v,
    )
}

/// Largest radial deviation, as a fraction of the fitted radius, for a hole to be
/// circular (a washer-hole candidate). Default 0.02; range [0, 1].
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_circle_tolerance(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_circle_tolerance",
        "circle_tolerance",
        value,
        (0.0, 1.0),
        |o, v| o.circle_tolerance = v,
    )
}

/// min_length fails below this factor times Eg. Default 0.5; range (0, inf).
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_min_length_factor(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_min_length_factor",
        "min_length_factor",
        value,
        (POSITIVE, f64::MAX),
        |o, v| o.thresholds.min_length_factor = v,
    )
}

/// max_edge fails above this factor times Eg. Default 1.5; range (0, inf).
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_max_edge_factor(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_max_edge_factor",
        "max_edge_factor",
        value,
        (POSITIVE, f64::MAX),
        |o, v| o.thresholds.max_edge_factor = v,
    )
}

/// Quads fail below this scaled Jacobian. Default 0.48; range [-1, 1].
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_min_scaled_jacobian(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_min_scaled_jacobian",
        "min_scaled_jacobian",
        value,
        (-1.0, 1.0),
        |o, v| o.thresholds.min_scaled_jacobian = v,
    )
}

/// Elements fail above this aspect ratio. Default 4; range [1, inf).
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_max_aspect_ratio(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_max_aspect_ratio",
        "max_aspect_ratio",
        value,
        (1.0, f64::MAX),
        |o, v| o.thresholds.max_aspect_ratio = v,
    )
}

/// Quads fail above this warpage in degrees. Default 15; range [0, 180].
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_max_warpage_deg(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_max_warpage_deg",
        "max_warpage_deg",
        value,
        (0.0, 180.0),
        |o, v| o.thresholds.max_warpage_deg = v,
    )
}

/// Elements fail above this skew in degrees. Default 40; range [0, 90].
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_max_skew_deg(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_max_skew_deg",
        "max_skew_deg",
        value,
        (0.0, 90.0),
        |o, v| o.thresholds.max_skew_deg = v,
    )
}

/// Quads fail above this taper. Default 0.6; range [0, 1].
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_max_taper(options: *mut bxi_options, value: f64) -> bxi_status {
    set(
        options,
        "bxi_options_set_max_taper",
        "max_taper",
        value,
        (0.0, 1.0),
        |o, v| o.thresholds.max_taper = v,
    )
}

/// Quads fail below this interior angle in degrees. Default 30; range [0, 180].
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_quad_min_angle_deg(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_quad_min_angle_deg",
        "quad_min_angle_deg",
        value,
        (0.0, 180.0),
        |o, v| o.thresholds.quad_min_angle_deg = v,
    )
}

/// Quads fail above this interior angle in degrees. Default 150; range [0, 360].
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_quad_max_angle_deg(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_quad_max_angle_deg",
        "quad_max_angle_deg",
        value,
        (0.0, 360.0),
        |o, v| o.thresholds.quad_max_angle_deg = v,
    )
}

/// Triangles fail below this interior angle in degrees. Default 20; range [0, 180].
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_tria_min_angle_deg(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_tria_min_angle_deg",
        "tria_min_angle_deg",
        value,
        (0.0, 180.0),
        |o, v| o.thresholds.tria_min_angle_deg = v,
    )
}

/// Triangles fail above this interior angle in degrees. Default 140; range [0, 180].
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_tria_max_angle_deg(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_tria_max_angle_deg",
        "tria_max_angle_deg",
        value,
        (0.0, 180.0),
        |o, v| o.thresholds.tria_max_angle_deg = v,
    )
}

/// The mesh fails above this triangle percentage. Default 5; range [0, 100].
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_max_tria_percent(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_max_tria_percent",
        "max_tria_percent",
        value,
        (0.0, 100.0),
        |o, v| o.thresholds.max_tria_percent = v,
    )
}

/// The crash goal: at most this percentage of the elements may fail any one criterion
/// (paper section 8). Default 0.005; range [0, 100].
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_goal_failed_percent(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_goal_failed_percent",
        "goal_failed_percent",
        value,
        (0.0, 100.0),
        |o, v| o.thresholds.goal_failed_percent = v,
    )
}

/// Sound speed for the time step, length units per second. Default steel in mm,
/// 5.422e6; range (0, inf).
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_sound_speed(options: *mut bxi_options, value: f64) -> bxi_status {
    set(
        options,
        "bxi_options_set_sound_speed",
        "sound_speed",
        value,
        (POSITIVE, f64::MAX),
        |o, v| o.thresholds.sound_speed = v,
    )
}

/// Weight w1, on M_ang, in the mesh condition number (eq. 18); 0 leaves the term out.
/// Default 1; range [0, inf).
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_condition_weight_angle(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_condition_weight_angle",
        "condition weight angle",
        value,
        (0.0, f64::MAX),
        |o, v| o.thresholds.condition_weights.angle = v,
    )
}

/// Weight w2, on M_s, in the mesh condition number (eq. 18); 0 leaves the term out.
/// Default 1; range [0, inf).
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_condition_weight_size(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_condition_weight_size",
        "condition weight size",
        value,
        (0.0, f64::MAX),
        |o, v| o.thresholds.condition_weights.size = v,
    )
}

/// Weight w3, on M_dist, in the mesh condition number (eq. 18); 0 leaves the term out.
/// Default 1; range [0, inf).
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_condition_weight_distortion(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_condition_weight_distortion",
        "condition weight distortion",
        value,
        (0.0, f64::MAX),
        |o, v| o.thresholds.condition_weights.distortion = v,
    )
}

/// Weight w4, on M_qd, in the mesh condition number (eq. 18); 0 leaves the term out.
/// Default 1; range [0, inf).
/// Out of range: `BXI_STATUS_INVALID_ARGUMENT`, options unchanged.
#[no_mangle]
pub extern "C" fn bxi_options_set_condition_weight_quad(
    options: *mut bxi_options,
    value: f64,
) -> bxi_status {
    set(
        options,
        "bxi_options_set_condition_weight_quad",
        "condition weight quad",
        value,
        (0.0, f64::MAX),
        |o, v| o.thresholds.condition_weights.quad = v,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn setters_change_their_field_and_refuse_bad_values() {
        let mut o: *mut bxi_options = std::ptr::null_mut();
        assert_eq!(bxi_options_new(&mut o), bxi_status::Ok);
        assert_eq!(bxi_options_set_max_taper(o, 0.25), bxi_status::Ok);
        assert_eq!(bxi_options_set_direction_method(o, 3), bxi_status::Ok);
        assert_eq!(bxi_options_set_sound_speed(o, 1.0e6), bxi_status::Ok);
        for bad in [f64::NAN, f64::INFINITY, -0.5, 1.5] {
            assert_eq!(
                bxi_options_set_max_taper(o, bad),
                bxi_status::InvalidArgument
            );
        }
        assert_eq!(
            bxi_options_set_sound_speed(o, 0.0),
            bxi_status::InvalidArgument
        );
        assert_eq!(
            bxi_options_set_direction_method(o, 4),
            bxi_status::InvalidArgument
        );
        let got = options_or_default(o).unwrap();
        assert_eq!(got.thresholds.max_taper, 0.25);
        assert_eq!(got.thresholds.sound_speed, 1.0e6);
        assert_eq!(got.direction_method, DirectionMethod::Uv);
        assert_eq!(
            got.thresholds.min_length_factor,
            Options::default().thresholds.min_length_factor
        );
        bxi_options_free(o);
        assert_eq!(
            options_or_default(std::ptr::null()).unwrap(),
            Options::default()
        );
    }
}
