//! How `bxi_mesh_face` made a mesh: the direction report (which mesh-flow direction the
//! boxes and the boolean face follow, and why) and the seconds spent per phase, as the mesh
//! file's `direction` and `timing`. A host's own mesh (`bxi_mesh_new_from_arrays`) has
//! neither.

use super::boundary::{need_out, write_out, Fail, FfiResult};
use super::mesh::{bxi_mesh, mesh_of, MeshHandle};
use super::mesh_report::copy_string;
use super::status::bxi_status;
use crate::field::{DirectionReport, DirectionSource};
use std::ffi::c_char;

/// What oriented the face's mesh flow.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum bxi_direction_source {
    /// The longer side of the minimum-area oriented bounding box of the outer loop.
    Mobb = 0,
    /// The ground-truth cross field: every box has its own angle (`bxi_mesh_hole_report`).
    CrossField = 1,
    /// The face's crash direction (`bxi_face_set_crash_direction`).
    User = 2,
    /// The parameter axes (u, v).
    Uv = 3,
}

/// The mesh-flow direction of a meshed face. A `has_*` flag false means the value beside
/// it is 0 and was not computed.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct bxi_direction_report {
    /// A `bxi_direction_source` value.
    pub method: u32,
    /// The face axis from the u axis counter-clockwise, degrees in [0, 90); absent for the
    /// cross field, where each box has its own.
    pub has_angle: bool,
    pub angle_deg: f64,
    /// area(MOBB) / area(outer loop), the test against `area_factor`.
    pub has_area_ratio: bool,
    pub area_ratio: f64,
    pub has_mobb_area: bool,
    pub mobb_area: f64,
    /// The MOBB's own axis, degrees in [0, 90), whichever method won.
    pub has_mobb_angle: bool,
    pub mobb_angle_deg: f64,
    /// Area enclosed by the outer loop.
    pub loop_area: f64,
    /// A_FT in force.
    pub area_factor: f64,
    /// Whether the MOBB passed area_ratio <= area_factor.
    pub mobb_trusted: bool,
    /// Elements of the cross field's background mesh; 0 when no field was built.
    pub background_elements: usize,
}

/// Seconds spent per phase of `bxi_mesh_face` (wall clock; `total_s` covers them all).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct bxi_timing {
    pub total_s: f64,
    pub validate_s: f64,
    pub direction_s: f64,
    pub imprint_s: f64,
    /// The residual (boolean face) mesher.
    pub mesh_s: f64,
    /// Zone assembly, and the surface map when there is one.
    pub assemble_s: f64,
    /// The invariant checker.
    pub check_s: f64,
    pub quality_s: f64,
}

fn direction_of(m: &MeshHandle) -> FfiResult<&DirectionReport> {
    m.direction.as_ref().ok_or_else(no_report)
}

fn no_report() -> Fail {
    Fail::invalid("the mesh was not made by bxi_mesh_face (a host's own mesh has no report)")
}

fn flag(v: Option<f64>) -> (bool, f64) {
    (v.is_some(), v.unwrap_or(0.0))
}

/// Writes how the mesh-flow direction was chosen. `report_out`: required.
/// `BXI_STATUS_INVALID_ARGUMENT` for a mesh from `bxi_mesh_new_from_arrays`.
#[no_mangle]
pub extern "C" fn bxi_mesh_direction(
    mesh: *const bxi_mesh,
    report_out: *mut bxi_direction_report,
) -> bxi_status {
    ffi_guard!("bxi_mesh_direction", {
        need_out(report_out, "report_out")?;
        let m = mesh_of(mesh)?;
        let d = direction_of(&m)?;
        let (has_angle, angle_deg) = flag(d.angle_deg);
        let (has_area_ratio, area_ratio) = flag(d.area_ratio);
        let (has_mobb_area, mobb_area) = flag(d.mobb_area);
        let (has_mobb_angle, mobb_angle_deg) = flag(d.mobb_angle_deg);
        let r = bxi_direction_report {
            method: match d.method {
                DirectionSource::Mobb => bxi_direction_source::Mobb,
                DirectionSource::CrossField => bxi_direction_source::CrossField,
                DirectionSource::User => bxi_direction_source::User,
                DirectionSource::Uv => bxi_direction_source::Uv,
            } as u32,
            has_angle,
            angle_deg,
            has_area_ratio,
            area_ratio,
            has_mobb_area,
            mobb_area,
            has_mobb_angle,
            mobb_angle_deg,
            loop_area: d.loop_area,
            area_factor: d.area_factor,
            mobb_trusted: d.mobb_trusted,
            background_elements: d.background_elements.unwrap_or(0),
        };
        // SAFETY: checked non-NULL at the start.
        unsafe { write_out(report_out, r, "report_out") }
    })
}

/// Copies why a lower-priority direction method was used (for example why the MOBB was not
/// trusted), NUL-terminated; "" when the first choice was used. Buffer rules as
/// `bxi_last_error_message` (`needed_out` required).
#[no_mangle]
pub extern "C" fn bxi_mesh_direction_note(
    mesh: *const bxi_mesh,
    buf: *mut c_char,
    buf_len: usize,
    needed_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_mesh_direction_note", {
        need_out(needed_out, "needed_out")?;
        let m = mesh_of(mesh)?;
        let text = direction_of(&m)?.note.as_deref().unwrap_or("");
        // SAFETY: as documented; needed_out checked above.
        unsafe { copy_string(text, buf, buf_len, needed_out, "note bytes") }
    })
}

/// Writes the seconds spent per phase. `timing_out`: required.
/// `BXI_STATUS_INVALID_ARGUMENT` for a mesh from `bxi_mesh_new_from_arrays`.
#[no_mangle]
pub extern "C" fn bxi_mesh_timing(
    mesh: *const bxi_mesh,
    timing_out: *mut bxi_timing,
) -> bxi_status {
    ffi_guard!("bxi_mesh_timing", {
        need_out(timing_out, "timing_out")?;
        let m = mesh_of(mesh)?;
        let t = m.timing.ok_or_else(no_report)?;
        let r = bxi_timing {
            total_s: t.total_s,
            validate_s: t.validate_s,
            direction_s: t.direction_s,
            imprint_s: t.imprint_s,
            mesh_s: t.mesh_s,
            assemble_s: t.assemble_s,
            check_s: t.check_s,
            quality_s: t.quality_s,
        };
        // SAFETY: checked non-NULL at the start.
        unsafe { write_out(timing_out, r, "timing_out") }
    })
}
