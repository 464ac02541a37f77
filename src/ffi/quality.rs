//! `bxi_quality`: the Table I quality report of a mesh, from C.

use super::boundary::{copy_out, need_out, write_out, Fail, FfiResult};
use super::handle::{self, Handle};
use super::mesh::{bxi_mesh, mesh_of};
use super::options::{bxi_options, options_or_default};
use super::status::bxi_status;
use crate::quality::{evaluate, format_table, CriterionStats, QualityReport};
use std::ffi::c_char;
use std::sync::Arc;

/// The quality report of one mesh: per-criterion failure statistics, triangle percentage,
/// inverted elements, time step and condition number (../shared/quality.md).
///
/// - Created by `bxi_mesh_quality`; freed by the caller with `bxi_quality_free`, exactly
///   once. Independent of the mesh and options it was made from.
/// - Immutable: any number of threads may read one report at the same time.
pub struct bxi_quality {
    _private: [u8; 0],
}

pub(crate) struct QualityHandle(QualityReport);

impl Handle for QualityHandle {
    type C = bxi_quality;
    const C_NAME: &'static str = "bxi_quality";
}

/// The quality criteria, in report order (the rows of the quality table).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum bxi_criterion {
    /// Characteristic length of eq. 17 (d_MEL); fails below min_length_factor * Eg.
    MinLength = 0,
    /// Shortest edge; reported only.
    MinEdge = 1,
    /// Longest edge (d_MAXEL); fails above max_edge_factor * Eg.
    MaxEdge = 2,
    ScaledJacobian = 3,
    AspectRatio = 4,
    WarpageDeg = 5,
    SkewDeg = 6,
    Taper = 7,
    QuadMinAngleDeg = 8,
    QuadMaxAngleDeg = 9,
    TriaMinAngleDeg = 10,
    TriaMaxAngleDeg = 11,
}

/// Number of `bxi_criterion` values (0 to BXI_CRITERION_COUNT - 1).
pub const BXI_CRITERION_COUNT: u32 = 12;

fn quality_of(quality: *const bxi_quality) -> FfiResult<Arc<QualityHandle>> {
    handle::get::<QualityHandle>(quality, "quality")
}

fn criterion_of(
    report: &QualityReport,
    criterion: u32,
) -> FfiResult<(&'static str, &CriterionStats)> {
    let all = report.criteria.iter();
    all.get(criterion as usize).copied().ok_or_else(|| {
        Fail::invalid(format!(
            "criterion {criterion} is not a bxi_criterion (0 to {})",
            BXI_CRITERION_COUNT - 1
        ))
    })
}

/// Evaluates a mesh's quality.
///
/// - `options`: NULL means the default thresholds (Table I); length thresholds are factors
///   of the mesh's element size.
/// - `quality_out`: required; receives the report on success (the caller frees it).
#[no_mangle]
pub extern "C" fn bxi_mesh_quality(
    mesh: *const bxi_mesh,
    options: *const bxi_options,
    quality_out: *mut *mut bxi_quality,
) -> bxi_status {
    ffi_guard!("bxi_mesh_quality", {
        need_out(quality_out, "quality_out")?;
        let m = mesh_of(mesh)?;
        let options = options_or_default(options)?;
        let report = evaluate(&m.mesh, &options.thresholds);
        let h = handle::insert(QualityHandle(report))?;
        // SAFETY: checked non-NULL at the start.
        unsafe { write_out(quality_out, h, "quality_out") }
    })
}

/// Frees a quality report. NULL is a no-op; a freed or foreign handle changes nothing and
/// sets the last error.
#[no_mangle]
pub extern "C" fn bxi_quality_free(quality: *mut bxi_quality) {
    ffi_guard!("bxi_quality_free", {
        handle::remove::<QualityHandle>(quality, "quality")
    });
}

/// The whole-mesh figures of a quality report.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct bxi_mesh_figures {
    pub elements: usize,
    pub quads: usize,
    pub triangles: usize,
    /// triangles / elements * 100 (0 for an empty mesh), its limit, and whether it fails.
    pub tria_percent: f64,
    pub tria_percent_threshold: f64,
    pub tria_percent_failed: bool,
    /// Inverted, concave or degenerate elements; a valid mesh has none.
    pub inverted: usize,
    /// Elements failing at least one criterion.
    pub failed_elements: usize,
    /// The LS-DYNA time step (min_length / sound speed, seconds) and its controlling
    /// element; `has_time_step` is false for an empty mesh (then both are 0).
    pub has_time_step: bool,
    pub time_step: f64,
    pub time_step_element: usize,
    /// Eq. 18; `has_condition_number` false for an empty mesh or weights that make no
    /// weighted mean (then 0).
    pub has_condition_number: bool,
    pub condition_number: f64,
    /// Its terms M_ang, M_s, M_dist, M_qd, each in [0, 1] (0 for an empty mesh).
    pub condition_angle: f64,
    pub condition_size: f64,
    pub condition_distortion: f64,
    pub condition_quad: f64,
    /// The paper's acceptance test: no criterion failed by more than the goal percentage
    /// of the elements, no min_length failure, the triangle share within its limit.
    pub crash_goal_met: bool,
}

/// Writes the whole-mesh figures. `summary_out`: required.
#[no_mangle]
pub extern "C" fn bxi_quality_summary(
    quality: *const bxi_quality,
    summary_out: *mut bxi_mesh_figures,
) -> bxi_status {
    ffi_guard!("bxi_quality_summary", {
        need_out(summary_out, "summary_out")?;
        let q = quality_of(quality)?;
        let r = &q.0;
        let terms = r.condition_terms;
        let s = bxi_mesh_figures {
            elements: r.elements,
            quads: r.quads,
            triangles: r.triangles,
            tria_percent: r.tria_percent,
            tria_percent_threshold: r.tria_percent_threshold,
            tria_percent_failed: r.tria_percent_failed,
            inverted: r.inverted,
            failed_elements: r.failed_elements,
            has_time_step: r.time_step.is_some(),
            time_step: r.time_step.map_or(0.0, |t| t.seconds),
            time_step_element: r.time_step.map_or(0, |t| t.element),
            has_condition_number: r.condition_number.is_some(),
            condition_number: r.condition_number.unwrap_or(0.0),
            condition_angle: terms.map_or(0.0, |t| t.angle),
            condition_size: terms.map_or(0.0, |t| t.size),
            condition_distortion: terms.map_or(0.0, |t| t.distortion),
            condition_quad: terms.map_or(0.0, |t| t.quad),
            crash_goal_met: r.crash_goal_met,
        };
        // SAFETY: checked non-NULL at the start.
        unsafe { write_out(summary_out, s, "summary_out") }
    })
}

/// Statistics of one criterion over the elements it applies to.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct bxi_criterion_stats {
    /// The fail level in force (Eg applied); `has_threshold` false for a reported-only
    /// metric (then 0).
    pub has_threshold: bool,
    pub threshold: f64,
    /// min, max, mean over the finite values; `has_values` false when there are none
    /// (then 0).
    pub has_values: bool,
    pub min: f64,
    pub max: f64,
    pub mean: f64,
    /// Elements failing this criterion, and that as a percentage of all elements.
    pub failed: usize,
    pub failed_percent: f64,
    /// How many ids `bxi_quality_copy_worst` writes for this criterion (at most 10).
    pub worst_count: usize,
}

/// Writes the statistics of `criterion` (a `bxi_criterion`; else
/// `BXI_STATUS_INVALID_ARGUMENT`). `stats_out`: required.
#[no_mangle]
pub extern "C" fn bxi_quality_criterion(
    quality: *const bxi_quality,
    criterion: u32,
    stats_out: *mut bxi_criterion_stats,
) -> bxi_status {
    ffi_guard!("bxi_quality_criterion", {
        need_out(stats_out, "stats_out")?;
        let q = quality_of(quality)?;
        let (_, c) = criterion_of(&q.0, criterion)?;
        let s = bxi_criterion_stats {
            has_threshold: c.threshold.is_some(),
            threshold: c.threshold.unwrap_or(0.0),
            has_values: c.min.is_some(),
            min: c.min.unwrap_or(0.0),
            max: c.max.unwrap_or(0.0),
            mean: c.mean.unwrap_or(0.0),
            failed: c.failed,
            failed_percent: c.failed_percent,
            worst_count: c.worst.len(),
        };
        // SAFETY: checked non-NULL at the start.
        unsafe { write_out(stats_out, s, "stats_out") }
    })
}

/// Copies the ids of the worst elements of `criterion`, worst first (inverted elements,
/// then by how far they lie on the failing side): `worst_count` values of
/// `bxi_quality_criterion`. `buf_len` counts `size_t`s; buffer rules as
/// `bxi_mesh_copy_nodes`.
#[no_mangle]
pub extern "C" fn bxi_quality_copy_worst(
    quality: *const bxi_quality,
    criterion: u32,
    buf: *mut usize,
    buf_len: usize,
    written_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_quality_copy_worst", {
        need_out(written_out, "written_out")?;
        let q = quality_of(quality)?;
        let (name, c) = criterion_of(&q.0, criterion)?;
        // SAFETY: as documented.
        unsafe {
            copy_out(
                &c.worst,
                buf,
                buf_len,
                written_out,
                &format!("worst {name} ids"),
            )
        }
    })
}

/// The name of a criterion as in the quality JSON and table ("min_length", ...), a static
/// NUL-terminated string; NULL for a value that is not a `bxi_criterion`.
#[no_mangle]
pub extern "C" fn bxi_criterion_name(criterion: u32) -> *const c_char {
    const NAMES: [&std::ffi::CStr; BXI_CRITERION_COUNT as usize] = [
        c"min_length",
        c"min_edge",
        c"max_edge",
        c"scaled_jacobian",
        c"aspect_ratio",
        c"warpage_deg",
        c"skew_deg",
        c"taper",
        c"quad_min_angle_deg",
        c"quad_max_angle_deg",
        c"tria_min_angle_deg",
        c"tria_max_angle_deg",
    ];
    NAMES
        .get(criterion as usize)
        .map_or(std::ptr::null(), |n| n.as_ptr())
}

/// Copies the report as a HyperMesh-style table (one row per criterion with threshold,
/// min, max, failed count and percent; then the whole-mesh figures), NUL-terminated.
/// Buffer rules as `bxi_last_error_message`: `needed_out` (required) receives the bytes
/// needed including the NUL, also on `BXI_STATUS_BUFFER_TOO_SMALL`, when nothing is
/// written into `buf`.
#[no_mangle]
pub extern "C" fn bxi_quality_format_table(
    quality: *const bxi_quality,
    buf: *mut c_char,
    buf_len: usize,
    needed_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_quality_format_table", {
        need_out(needed_out, "needed_out")?;
        let q = quality_of(quality)?;
        let mut table = format_table(&q.0).into_bytes();
        table.push(0);
        // SAFETY: checked non-NULL at the start.
        unsafe { needed_out.write(table.len()) };
        let mut written = 0usize;
        // SAFETY: as documented; c_char and u8 have the same layout.
        unsafe {
            copy_out(
                &table,
                buf.cast::<u8>(),
                buf_len,
                &mut written,
                "table bytes",
            )
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn criterion_enum_names_and_report_rows_agree() {
        let m = crate::Mesh::from_parts(
            1.0,
            vec![
                glam::DVec2::ZERO,
                glam::DVec2::X,
                glam::DVec2::ONE,
                glam::DVec2::Y,
            ],
            vec![[0, 1, 2, 3]],
        )
        .unwrap();
        let r = evaluate(&m, &Default::default());
        let rows = r.criteria.iter();
        assert_eq!(rows.len(), BXI_CRITERION_COUNT as usize);
        for (i, (name, _)) in rows.iter().enumerate() {
            // SAFETY: a static NUL-terminated string for every valid criterion.
            let c = unsafe { std::ffi::CStr::from_ptr(bxi_criterion_name(i as u32)) };
            assert_eq!(c.to_str().unwrap(), *name);
        }
        assert_eq!(
            bxi_criterion::TriaMaxAngleDeg as u32,
            BXI_CRITERION_COUNT - 1
        );
        assert!(bxi_criterion_name(BXI_CRITERION_COUNT).is_null());
    }
}
