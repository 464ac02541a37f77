//! What `bxi_mesh_face` reports beside the mesh: one report per hole (what the Imprinter
//! did with it and why) and the loops of every zone (box-with-hole faces, washer rings and
//! the boolean face). A host's own mesh (`bxi_mesh_new_from_arrays`) has neither.

use super::boundary::{copy_out, need_out, write_out, Fail, FfiResult};
use super::mesh::{bxi_mesh, mesh_of, MeshHandle};
use super::status::bxi_status;
use crate::imprint::HoleStatus;
use std::ffi::c_char;

/// What the Imprinter did with a hole.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum bxi_hole_status {
    /// A box was imprinted around it and meshed by a washer template.
    Imprinted = 0,
    /// No box fitted, but a washer ring was meshed around it.
    RingOnly = 1,
    /// A washer-hole candidate left as it is (the reason says why).
    NotImprinted = 2,
    /// Not a washer hole (not circular, or no washer control covers its radius).
    NotWasher = 3,
}

/// What kind of zone (face of the virtual topology) a zone is.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum bxi_zone_kind {
    /// A box with its hole, meshed by a washer template.
    BoxWithHole = 0,
    /// A washer ring around a hole that got no box.
    WasherRing = 1,
    /// The rest of the face, meshed by the quad-dominant mesher.
    Boolean = 2,
}

/// One hole of a meshed face.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct bxi_hole_report {
    /// A `bxi_hole_status` value.
    pub status: u32,
    /// The circle fit (as `bxi_face_hole_fit`); numbers 0 when `has_fit` is false.
    pub has_fit: bool,
    pub circular: bool,
    pub center_u: f64,
    pub center_v: f64,
    pub radius: f64,
    pub fit_max_deviation: f64,
    /// The washer control that applies, or -1.
    pub control: i64,
    /// The imprinted box; all 0 when `has_box` is false.
    pub has_box: bool,
    /// Corners counter-clockwise from the box's (-, -) corner, interleaved (u, v).
    pub box_corners: [f64; 8],
    pub box_center_u: f64,
    pub box_center_v: f64,
    pub box_size: f64,
    /// Side 0's angle from the u axis, degrees in [0, 90).
    pub box_angle_deg: f64,
    /// How far the box was turned away from the direction field to fit, degrees.
    pub box_turned_deg: f64,
    /// Whether the box had to be smaller than its preferred size.
    pub box_shrunk: bool,
    /// Segments on each side, side 0 from corner 0 to corner 1.
    pub box_segments: [u32; 4],
    /// Eq. 13: the clocking of the hole's first node, as a fraction of the loop; 0 when
    /// `has_clock_offset` is false.
    pub has_clock_offset: bool,
    pub clock_offset: f64,
    /// Number of warnings (`bxi_mesh_hole_warning`).
    pub warning_count: usize,
}

fn hole_of(m: &MeshHandle, hole: usize) -> FfiResult<&crate::imprint::HoleReport> {
    m.holes.get(hole).ok_or_else(|| {
        Fail::new(
            bxi_status::IndexOutOfRange,
            format!(
                "hole {hole} does not exist; the mesh reports {} holes",
                m.holes.len()
            ),
        )
    })
}

/// Copies a string NUL-terminated, with the buffer rules of `bxi_last_error_message`.
///
/// # Safety
/// As `copy_out`; `needed_out` checked non-NULL by the caller.
pub(crate) unsafe fn copy_string(
    text: &str,
    buf: *mut c_char,
    buf_len: usize,
    needed_out: *mut usize,
    what: &str,
) -> FfiResult<()> {
    let mut bytes = text.as_bytes().to_vec();
    bytes.push(0);
    // SAFETY: checked non-NULL by the caller.
    unsafe { needed_out.write(bytes.len()) };
    let mut written = 0usize;
    // SAFETY: as documented; c_char and u8 have the same layout.
    unsafe { copy_out(&bytes, buf.cast::<u8>(), buf_len, &mut written, what) }
}

/// Number of hole reports: the face's hole count for a mesh from `bxi_mesh_face`, 0 for a
/// host's own mesh and on a bad handle (which sets the last error).
#[no_mangle]
pub extern "C" fn bxi_mesh_hole_count(mesh: *const bxi_mesh) -> usize {
    ffi_guard!("bxi_mesh_hole_count", fallback = 0, {
        Ok(mesh_of(mesh)?.holes.len())
    })
}

/// Writes the report of hole `hole` (index in the order the holes were added).
/// `report_out`: required. `BXI_STATUS_INDEX_OUT_OF_RANGE` past `bxi_mesh_hole_count`.
#[no_mangle]
pub extern "C" fn bxi_mesh_hole_report(
    mesh: *const bxi_mesh,
    hole: usize,
    report_out: *mut bxi_hole_report,
) -> bxi_status {
    ffi_guard!("bxi_mesh_hole_report", {
        need_out(report_out, "report_out")?;
        let m = mesh_of(mesh)?;
        let h = hole_of(&m, hole)?;
        let b = h.box_.as_ref();
        let mut corners = [0.0; 8];
        if let Some(b) = b {
            for (k, c) in b.corners.iter().enumerate() {
                corners[2 * k] = c[0];
                corners[2 * k + 1] = c[1];
            }
        }
        let r = bxi_hole_report {
            status: match h.status {
                HoleStatus::Imprinted => bxi_hole_status::Imprinted,
                HoleStatus::RingOnly => bxi_hole_status::RingOnly,
                HoleStatus::NotImprinted => bxi_hole_status::NotImprinted,
                HoleStatus::NotWasher => bxi_hole_status::NotWasher,
            } as u32,
            has_fit: h.center.is_some() && h.radius.is_some(),
            circular: h.circular,
            center_u: h.center.map_or(0.0, |c| c[0]),
            center_v: h.center.map_or(0.0, |c| c[1]),
            radius: h.radius.unwrap_or(0.0),
            fit_max_deviation: h.fit_max_deviation.unwrap_or(0.0),
            control: h.control.map_or(-1, |c| c as i64),
            has_box: b.is_some(),
            box_corners: corners,
            box_center_u: b.map_or(0.0, |b| b.center[0]),
            box_center_v: b.map_or(0.0, |b| b.center[1]),
            box_size: b.map_or(0.0, |b| b.size),
            box_angle_deg: b.map_or(0.0, |b| b.angle_deg),
            box_turned_deg: b.map_or(0.0, |b| b.turned_deg),
            box_shrunk: b.is_some_and(|b| b.shrunk),
            box_segments: b.map_or([0; 4], |b| b.segments),
            has_clock_offset: h.clock_offset.is_some(),
            clock_offset: h.clock_offset.unwrap_or(0.0),
            warning_count: h.warnings.len(),
        };
        // SAFETY: checked non-NULL at the start.
        unsafe { write_out(report_out, r, "report_out") }
    })
}

/// Copies why a hole got no box (or no washer), NUL-terminated; "" when it was imprinted.
/// Buffer rules as `bxi_last_error_message` (`needed_out` required).
#[no_mangle]
pub extern "C" fn bxi_mesh_hole_reason(
    mesh: *const bxi_mesh,
    hole: usize,
    buf: *mut c_char,
    buf_len: usize,
    needed_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_mesh_hole_reason", {
        need_out(needed_out, "needed_out")?;
        let m = mesh_of(mesh)?;
        let h = hole_of(&m, hole)?;
        let text = h.reason.as_deref().unwrap_or("");
        // SAFETY: as documented; needed_out checked above.
        unsafe { copy_string(text, buf, buf_len, needed_out, "reason bytes") }
    })
}

/// Copies the name of the washer template that meshed the hole's box ("TM_8_1_1_1"),
/// NUL-terminated; "" when there is none. Buffer rules as `bxi_last_error_message`.
#[no_mangle]
pub extern "C" fn bxi_mesh_hole_template(
    mesh: *const bxi_mesh,
    hole: usize,
    buf: *mut c_char,
    buf_len: usize,
    needed_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_mesh_hole_template", {
        need_out(needed_out, "needed_out")?;
        let m = mesh_of(mesh)?;
        let h = hole_of(&m, hole)?;
        let text = h.template.as_deref().unwrap_or("");
        // SAFETY: as documented; needed_out checked above.
        unsafe { copy_string(text, buf, buf_len, needed_out, "template name bytes") }
    })
}

/// Copies warning `warning` (< `warning_count` of the hole's report) of a hole,
/// NUL-terminated. Buffer rules as `bxi_last_error_message`.
#[no_mangle]
pub extern "C" fn bxi_mesh_hole_warning(
    mesh: *const bxi_mesh,
    hole: usize,
    warning: usize,
    buf: *mut c_char,
    buf_len: usize,
    needed_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_mesh_hole_warning", {
        need_out(needed_out, "needed_out")?;
        let m = mesh_of(mesh)?;
        let h = hole_of(&m, hole)?;
        let text = h.warnings.get(warning).ok_or_else(|| {
            Fail::new(
                bxi_status::IndexOutOfRange,
                format!(
                    "warning {warning} of hole {hole} does not exist; it has {}",
                    h.warnings.len()
                ),
            )
        })?;
        // SAFETY: as documented; needed_out checked above.
        unsafe { copy_string(text, buf, buf_len, needed_out, "warning bytes") }
    })
}

/// One zone of a meshed face.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct bxi_zone_info {
    /// A `bxi_zone_kind` value.
    pub kind: u32,
    /// The hole the zone belongs to, or -1 (the boolean face).
    pub hole: i64,
    /// Elements in the zone (those with this zone id in `bxi_mesh_copy_element_zones`).
    pub element_count: usize,
    /// Loops bounding the zone: the outer one (counter-clockwise) first, then the inner
    /// ones (clockwise).
    pub loop_count: usize,
}

fn zone_of(m: &MeshHandle, zone: usize) -> FfiResult<&crate::pipeline::ZoneReport> {
    m.zones.get(zone).ok_or_else(|| {
        Fail::new(
            bxi_status::IndexOutOfRange,
            format!(
                "zone {zone} does not exist; the mesh has {} zones",
                m.zones.len()
            ),
        )
    })
}

fn zone_loop(m: &MeshHandle, zone: usize, loop_index: usize) -> FfiResult<&Vec<[f64; 2]>> {
    let z = zone_of(m, zone)?;
    z.loops.get(loop_index).ok_or_else(|| {
        Fail::new(
            bxi_status::IndexOutOfRange,
            format!(
                "loop {loop_index} of zone {zone} does not exist; it has {}",
                z.loops.len()
            ),
        )
    })
}

/// Writes what zone `zone` is (< `bxi_mesh_zone_count`). `info_out`: required.
#[no_mangle]
pub extern "C" fn bxi_mesh_zone_info(
    mesh: *const bxi_mesh,
    zone: usize,
    info_out: *mut bxi_zone_info,
) -> bxi_status {
    ffi_guard!("bxi_mesh_zone_info", {
        need_out(info_out, "info_out")?;
        let m = mesh_of(mesh)?;
        let z = zone_of(&m, zone)?;
        let kind = match z.kind {
            "box_with_hole" => bxi_zone_kind::BoxWithHole,
            "washer_ring" => bxi_zone_kind::WasherRing,
            "boolean" => bxi_zone_kind::Boolean,
            other => {
                return Err(Fail::new(
                    bxi_status::Internal,
                    format!("zone {zone} has a kind the C API does not know: {other}"),
                ))
            }
        };
        let info = bxi_zone_info {
            kind: kind as u32,
            hole: z.hole.map_or(-1, |h| h as i64),
            element_count: z.elements,
            loop_count: z.loops.len(),
        };
        // SAFETY: checked non-NULL at the start.
        unsafe { write_out(info_out, info, "info_out") }
    })
}

/// Writes the number of points of loop `loop_index` of zone `zone`. `count_out`: required.
#[no_mangle]
pub extern "C" fn bxi_mesh_zone_loop_point_count(
    mesh: *const bxi_mesh,
    zone: usize,
    loop_index: usize,
    count_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_mesh_zone_loop_point_count", {
        need_out(count_out, "count_out")?;
        let m = mesh_of(mesh)?;
        let n = zone_loop(&m, zone, loop_index)?.len();
        // SAFETY: checked non-NULL at the start.
        unsafe { write_out(count_out, n, "count_out") }
    })
}

/// Copies loop `loop_index` of zone `zone` as interleaved (u, v): 2 * its point count
/// doubles. Buffer rules as `bxi_mesh_copy_nodes`.
#[no_mangle]
pub extern "C" fn bxi_mesh_copy_zone_loop(
    mesh: *const bxi_mesh,
    zone: usize,
    loop_index: usize,
    buf: *mut f64,
    buf_len: usize,
    written_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_mesh_copy_zone_loop", {
        need_out(written_out, "written_out")?;
        let m = mesh_of(mesh)?;
        let flat: Vec<f64> = zone_loop(&m, zone, loop_index)?
            .iter()
            .flat_map(|p| *p)
            .collect();
        // SAFETY: as documented.
        unsafe { copy_out(&flat, buf, buf_len, written_out, "loop coordinates") }
    })
}
