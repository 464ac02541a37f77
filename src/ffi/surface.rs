//! The surface map of a `bxi_face` from C: the format's piecewise-linear triangulation
//! (`bxi_face_set_surface_mesh`) or a host callback (`bxi_face_set_surface_callback`). With
//! either, mesh nodes get 3D coordinates (`bxi_mesh_copy_xyz`) and quality is measured in
//! 3D. A map that fails for any node fails the whole call: there is never a half-mapped mesh.

use super::boundary::{input, need_out, write_out, Fail};
use super::face::{bxi_face, change_state};
use super::mesh::{bxi_mesh, mesh_of};
use super::mesh_report::copy_string;
use super::status::bxi_status;
use crate::face::{validate_surface, Face, SurfaceMap};
use crate::options::Options;
use crate::pipeline::{mesh_face, mesh_face_on, FaceMesh};
use crate::surface::SurfaceEval;
use glam::{DVec2, DVec3};
use std::ffi::{c_char, c_int, c_void};

/// A host surface map: writes the 3D point of parameter (u, v) into `xyz_out[0..3]` and
/// returns 0, or returns non-zero where it cannot (the mesh call then fails with
/// `BXI_STATUS_INVALID_SURFACE`, naming the value returned and the node). Writing a
/// non-finite value, or returning 0 without writing all three, fails the same way.
///
/// Called from the thread that meshes the face: the caller's thread for `bxi_mesh_face`,
/// the worker threads of a batch for `bxi_mesh_faces`, where it may run on several threads
/// at once and must be thread-safe. It must return normally: a C++ exception or a
/// `longjmp` out of it cannot be caught and is undefined behaviour.
pub type bxi_surface_fn =
    Option<unsafe extern "C" fn(ctx: *mut c_void, u: f64, v: f64, xyz_out: *mut f64) -> c_int>;

/// A callback and its context, as the host gave them.
#[derive(Clone, Copy)]
pub(crate) struct SurfaceCallback {
    map: unsafe extern "C" fn(*mut c_void, f64, f64, *mut f64) -> c_int,
    ctx: *mut c_void,
}

// SAFETY: the callback and its context belong to the host, which promised (as
// `bxi_surface_fn` documents) that the callback may be called from any thread, also from
// several at once; we never touch `ctx` ourselves.
unsafe impl Send for SurfaceCallback {}
// SAFETY: as above.
unsafe impl Sync for SurfaceCallback {}

impl SurfaceEval for SurfaceCallback {
    fn eval(&self, uv: DVec2) -> Option<DVec3> {
        self.map_point(uv).ok()
    }

    fn map_point(&self, uv: DVec2) -> Result<DVec3, String> {
        // NaN until written: a callback that claims success without writing is caught by
        // the non-finite check of `map_nodes`.
        let mut out = [f64::NAN; 3];
        // SAFETY: the host promised a callback that writes at most three doubles.
        let code = unsafe { (self.map)(self.ctx, uv.x, uv.y, out.as_mut_ptr()) };
        if code != 0 {
            return Err(format!("(the host's surface callback) returned {code} for"));
        }
        Ok(DVec3::from_array(out))
    }
}

/// Meshes a face with the host's callback if it gave one, else with the face's own
/// triangulation (if any): the one path `bxi_mesh_face` and `bxi_mesh_faces` share, so a
/// batch gives exactly what one-by-one calls give.
pub(crate) fn mesh_with_surface(
    face: &Face,
    callback: Option<&SurfaceCallback>,
    options: &Options,
) -> crate::error::Result<FaceMesh> {
    match callback {
        Some(c) => mesh_face_on(face, options, Some(c)),
        None => mesh_face(face, options),
    }
}

/// Gives the face the format's piecewise-linear surface map: a triangulation of its
/// parameter space with a 3D point per vertex. It replaces any surface map or callback set
/// before. Checked at once (`BXI_STATUS_INVALID_SURFACE`, naming the point or triangle):
/// finite coordinates, at least one triangle, every index below `point_count`. Whether it
/// covers every mesh node is known only when meshing (then `BXI_STATUS_INVALID_SURFACE`
/// naming the node). Points just outside every triangle (1e-6 of the map's extent) take the
/// nearest one, since loops and triangulation are usually rounded apart.
///
/// - `uv`: `point_count` interleaved (u, v) pairs; NULL only when `point_count` is 0.
/// - `xyz`: `point_count` interleaved (x, y, z) triples, the 3D point of each (u, v).
/// - `triangles`: `triangle_count` * 3 point indices (any orientation).
///
/// The arrays are copied: they may be reused as soon as the call returns.
#[no_mangle]
pub extern "C" fn bxi_face_set_surface_mesh(
    face: *mut bxi_face,
    uv: *const f64,
    xyz: *const f64,
    point_count: usize,
    triangles: *const u32,
    triangle_count: usize,
) -> bxi_status {
    ffi_guard!("bxi_face_set_surface_mesh", {
        let too_many = |what: &str, n: usize| Fail::invalid(format!("{what} {n} is too large"));
        let uv_len = point_count
            .checked_mul(2)
            .ok_or_else(|| too_many("point_count", point_count))?;
        let xyz_len = point_count
            .checked_mul(3)
            .ok_or_else(|| too_many("point_count", point_count))?;
        let tri_len = triangle_count
            .checked_mul(3)
            .ok_or_else(|| too_many("triangle_count", triangle_count))?;
        // SAFETY: as documented, the arrays hold these many values.
        let uv = unsafe { input(uv, uv_len, "uv") }?;
        // SAFETY: as above.
        let xyz = unsafe { input(xyz, xyz_len, "xyz") }?;
        // SAFETY: as above.
        let tri = unsafe { input(triangles, tri_len, "triangles") }?;
        let map = SurfaceMap {
            uv: uv.chunks_exact(2).map(|p| DVec2::new(p[0], p[1])).collect(),
            xyz: xyz.chunks_exact(3).map(DVec3::from_slice).collect(),
            triangles: tri.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
        };
        validate_surface(&map)?;
        change_state(face, |s| {
            s.face.surface = Some(map);
            s.callback = None;
            Ok(())
        })
    })
}

/// Gives the face a host surface map (see `bxi_surface_fn`, also for the threads it is
/// called from). It replaces any surface map or callback set before; `map` NULL removes
/// both, and the face's meshes are then 2D only.
///
/// - `ctx`: passed to every call of `map` unchanged; boximprint never reads it. It must
///   stay valid as long as the face may be meshed (the face keeps the pointer, not a copy).
#[no_mangle]
pub extern "C" fn bxi_face_set_surface_callback(
    face: *mut bxi_face,
    map: bxi_surface_fn,
    ctx: *mut c_void,
) -> bxi_status {
    ffi_guard!("bxi_face_set_surface_callback", {
        change_state(face, |s| {
            s.callback = map.map(|map| SurfaceCallback { map, ctx });
            s.face.surface = None;
            Ok(())
        })
    })
}

/// How the surface map of a meshed face stretches (see `bxi_mesh_surface_metric`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct bxi_surface_metric {
    /// The area-weighted mean metric [[e, f], [f, g]] of (u, v): e, f, g.
    pub mean_metric: [f64; 3],
    /// Length factors of the mean metric (3D length per unit of (u, v)), least first.
    pub stretch_min: f64,
    pub stretch_max: f64,
    /// Whether the face was meshed in the corrected frame s = A (u, v) so that element
    /// sizes are 3D sizes; then hole radii and box sizes are 3D lengths.
    pub corrected: bool,
    /// A by rows (a00, a01, a10, a11); the identity when not corrected.
    pub correction: [f64; 4],
    /// The worst factor by which a length of the (corrected) frame differs from its 3D
    /// length anywhere on the face: 1 for a constant-stretch map, and above 1.1 the mesh
    /// carries a warning (`bxi_mesh_surface_warning`).
    pub worst_ratio: f64,
    /// Where that is, in (u, v).
    pub worst_u: f64,
    pub worst_v: f64,
}

/// Writes how the face's surface map stretches and whether the face was meshed in a
/// corrected frame. `metric_out`: required. `BXI_STATUS_INVALID_ARGUMENT` for a mesh made
/// without a surface map or by `bxi_mesh_new_from_arrays`.
#[no_mangle]
pub extern "C" fn bxi_mesh_surface_metric(
    mesh: *const bxi_mesh,
    metric_out: *mut bxi_surface_metric,
) -> bxi_status {
    ffi_guard!("bxi_mesh_surface_metric", {
        need_out(metric_out, "metric_out")?;
        let m = mesh_of(mesh)?;
        let r = m.surface_metric.as_ref().ok_or_else(|| {
            Fail::invalid("the mesh was not made by bxi_mesh_face on a face with a surface map")
        })?;
        let a = r.correction.unwrap_or([[1.0, 0.0], [0.0, 1.0]]);
        let out = bxi_surface_metric {
            mean_metric: r.mean_metric,
            stretch_min: r.stretch[0],
            stretch_max: r.stretch[1],
            corrected: r.correction.is_some(),
            correction: [a[0][0], a[0][1], a[1][0], a[1][1]],
            worst_ratio: r.worst_ratio,
            worst_u: r.worst_at[0],
            worst_v: r.worst_at[1],
        };
        // SAFETY: checked non-NULL at the start.
        unsafe { write_out(metric_out, out, "metric_out") }
    })
}

/// Copies the warning about a surface map whose stretch varies over the face (how far the
/// local metric departs from the corrected mean, and where), NUL-terminated; "" when there
/// is none or the face had no map. Buffer rules as `bxi_last_error_message` (`needed_out`
/// required).
#[no_mangle]
pub extern "C" fn bxi_mesh_surface_warning(
    mesh: *const bxi_mesh,
    buf: *mut c_char,
    buf_len: usize,
    needed_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_mesh_surface_warning", {
        need_out(needed_out, "needed_out")?;
        let m = mesh_of(mesh)?;
        let text = m
            .surface_metric
            .as_ref()
            .and_then(|r| r.warning.as_deref())
            .unwrap_or("");
        // SAFETY: as documented; needed_out checked above.
        unsafe { copy_string(text, buf, buf_len, needed_out, "warning bytes") }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ffi::face::{bxi_face_free, bxi_face_new, bxi_face_set_outer_loop};
    use crate::ffi::mesh::{bxi_mesh_copy_xyz, bxi_mesh_face, bxi_mesh_free, bxi_mesh_has_xyz};

    unsafe extern "C" fn lift(ctx: *mut c_void, u: f64, v: f64, xyz: *mut f64) -> c_int {
        let limit = *ctx.cast::<f64>();
        if u > limit {
            return 7;
        }
        for (k, x) in [u, v, 0.5 * u * u].into_iter().enumerate() {
            *xyz.add(k) = x;
        }
        0
    }

    fn plate() -> *mut bxi_face {
        let mut face = std::ptr::null_mut();
        assert_eq!(bxi_face_new(5.0, &mut face), bxi_status::Ok);
        let pts = [0.0, 0.0, 40.0, 0.0, 40.0, 20.0, 0.0, 20.0];
        assert_eq!(
            bxi_face_set_outer_loop(face, pts.as_ptr(), 4),
            bxi_status::Ok
        );
        face
    }

    #[test]
    fn callback_maps_every_node_or_fails_the_whole_mesh() {
        let face = plate();
        let limit = Box::into_raw(Box::new(f64::INFINITY));
        let ctx = limit.cast::<c_void>();
        assert_eq!(
            bxi_face_set_surface_callback(face, Some(lift), ctx),
            bxi_status::Ok
        );
        let mut mesh = std::ptr::null_mut();
        assert_eq!(
            bxi_mesh_face(face, std::ptr::null(), &mut mesh),
            bxi_status::Ok
        );
        assert!(bxi_mesh_has_xyz(mesh));
        let (n, mut written) = (crate::ffi::mesh::bxi_mesh_node_count(mesh), 0usize);
        let mut xyz = vec![0.0; 3 * n];
        assert_eq!(
            bxi_mesh_copy_xyz(mesh, xyz.as_mut_ptr(), xyz.len(), &mut written),
            bxi_status::Ok
        );
        assert_eq!(written, 3 * n);
        assert!(xyz.chunks(3).all(|p| p[2] == 0.5 * p[0] * p[0]));
        bxi_mesh_free(mesh);

        // SAFETY: made by Box::into_raw above, freed only at the end.
        unsafe { *limit = 30.0 };
        let mut mesh = std::ptr::null_mut();
        assert_eq!(
            bxi_mesh_face(face, std::ptr::null(), &mut mesh),
            bxi_status::InvalidSurface
        );
        assert!(mesh.is_null());
        let m = crate::ffi::error::last_error().unwrap().message;
        assert!(
            m.contains("surface callback) returned 7 for the point"),
            "{m}"
        );
        bxi_face_free(face);
        // SAFETY: made by Box::into_raw above; the face that used it is gone.
        drop(unsafe { Box::from_raw(limit) });
    }

    #[test]
    fn a_bad_triangulation_is_refused_at_once() {
        let face = plate();
        let uv = [0.0, 0.0, 40.0, 0.0, 40.0, 20.0];
        let xyz = [0.0; 9];
        let s =
            bxi_face_set_surface_mesh(face, uv.as_ptr(), xyz.as_ptr(), 3, [0, 1, 5].as_ptr(), 1);
        assert_eq!(s, bxi_status::InvalidSurface);
        let m = crate::ffi::error::last_error().unwrap().message;
        assert!(m.contains("triangle 0 refers to point 5"), "{m}");
        bxi_face_free(face);
    }
}
