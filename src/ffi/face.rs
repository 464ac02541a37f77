//! `bxi_face`: the face a host builds, validates and meshes.

use super::boundary::{need_out, write_out, Fail, FfiResult};
use super::handle::{self, Handle};
use super::options::bxi_options;
use super::options::options_or_default;
use super::status::bxi_status;
use super::surface::SurfaceCallback;
use crate::error::{Error, LoopId};
use crate::face::{validate_control, Face, ValidFace, WasherControl, MAX_HOLES, MAX_LOOP_POINTS};
use glam::DVec2;
use std::ffi::{c_char, CStr};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// A face in its 2D parameter space: outer loop, holes, washer controls, crash direction.
///
/// - Created by `bxi_face_new`; freed by the caller with `bxi_face_free`, exactly once.
/// - Holds copies of everything passed in: input arrays may be reused as soon as a call
///   returns. Meshes made from it do not refer to it, so it may be freed before them.
/// - Thread-safe: calls on one face from several threads are serialised inside.
/// - A surface callback's `ctx` is kept as a pointer, not copied: it must outlive every
///   mesh call on the face (`bxi_face_set_surface_callback`).
pub struct bxi_face {
    _private: [u8; 0],
}

/// The face, the host's surface callback if it gave one, and what the last validation
/// learned (cleared by every change).
pub(crate) struct FaceState {
    pub face: Face,
    /// Takes the place of `face.surface`: setting either clears the other.
    pub callback: Option<SurfaceCallback>,
    valid: Option<ValidFace>,
}

pub(crate) struct FaceHandle(Mutex<FaceState>);

impl Handle for FaceHandle {
    type C = bxi_face;
    const C_NAME: &'static str = "bxi_face";
}

impl FaceHandle {
    pub(crate) fn lock(&self) -> MutexGuard<'_, FaceState> {
        // Every change is one assignment or push, so no panic can leave a face half-changed.
        self.0.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// A copy of the face behind a handle, with its surface callback. `param` names the
/// argument in messages.
pub(crate) fn face_of(
    face: *const bxi_face,
    param: &str,
) -> FfiResult<(Face, Option<SurfaceCallback>)> {
    let h = handle::get::<FaceHandle>(face, param)?;
    let state = h.lock();
    Ok((state.face.clone(), state.callback))
}

/// Applies a change to a face and forgets its last validation.
fn change(face: *mut bxi_face, f: impl FnOnce(&mut Face) -> FfiResult<()>) -> FfiResult<()> {
    change_state(face, |s| f(&mut s.face))
}

/// [`change`] for changes that also touch the surface callback.
pub(crate) fn change_state(
    face: *mut bxi_face,
    f: impl FnOnce(&mut FaceState) -> FfiResult<()>,
) -> FfiResult<()> {
    let h = handle::get::<FaceHandle>(face, "face")?;
    let mut state = h.lock();
    state.valid = None;
    f(&mut state)
}

/// Reads `point_count` (u, v) pairs with `stride` bytes from one pair to the next.
///
/// # Safety
/// `uv` must be NULL or valid for reading `point_count` pairs at that stride.
unsafe fn read_points(
    uv: *const f64,
    point_count: usize,
    stride: usize,
    loop_id: LoopId,
) -> FfiResult<Vec<DVec2>> {
    if point_count > MAX_LOOP_POINTS {
        return Err(Error::TooManyPoints {
            loop_id,
            count: point_count,
            limit: MAX_LOOP_POINTS,
        }
        .into());
    }
    if stride < 16 {
        return Err(Fail::invalid(format!(
            "stride is {stride} bytes; a (u, v) pair needs at least 16"
        )));
    }
    let span = point_count.checked_mul(stride);
    if !matches!(span, Some(bytes) if bytes <= isize::MAX as usize) {
        return Err(Fail::invalid(format!(
            "{point_count} points at a stride of {stride} bytes exceed the address space"
        )));
    }
    if point_count > 0 && uv.is_null() {
        return Err(Fail::null("uv"));
    }
    let base = uv.cast::<u8>();
    Ok((0..point_count)
        .map(|i| {
            // SAFETY: the caller promised point_count pairs at this stride; unaligned reads
            // let the host's own structs be read in place whatever their packing.
            unsafe {
                let p = base.add(i * stride).cast::<f64>();
                DVec2::new(p.read_unaligned(), p.add(1).read_unaligned())
            }
        })
        .collect())
}

/// Makes an empty face with element size Eg.
///
/// - `element_size`: Eg, the global target element size; finite and > 0, else
///   `BXI_STATUS_INVALID_ELEMENT_SIZE`.
/// - `face_out`: required; receives the new face on success (the caller frees it).
#[no_mangle]
pub extern "C" fn bxi_face_new(element_size: f64, face_out: *mut *mut bxi_face) -> bxi_status {
    ffi_guard!("bxi_face_new", {
        need_out(face_out, "face_out")?;
        if !(element_size.is_finite() && element_size > 0.0) {
            return Err(Error::InvalidElementSize(element_size).into());
        }
        let h = handle::insert(FaceHandle(Mutex::new(FaceState {
            face: Face::new(element_size),
            callback: None,
            valid: None,
        })))?;
        // SAFETY: face_out checked non-NULL.
        unsafe { write_out(face_out, h, "face_out") }
    })
}

/// Frees a face. NULL is a no-op; a freed or foreign handle changes nothing and sets the
/// last error.
#[no_mangle]
pub extern "C" fn bxi_face_free(face: *mut bxi_face) {
    ffi_guard!("bxi_face_free", {
        handle::remove::<FaceHandle>(face, "face")
    });
}

/// Names the face (for reports and files). `name`: required, NUL-terminated UTF-8.
#[no_mangle]
pub extern "C" fn bxi_face_set_name(face: *mut bxi_face, name: *const c_char) -> bxi_status {
    ffi_guard!("bxi_face_set_name", {
        if name.is_null() {
            return Err(Fail::null("name"));
        }
        // SAFETY: non-NULL and, as documented, NUL-terminated.
        let name = unsafe { CStr::from_ptr(name) }
            .to_str()
            .map_err(|e| Fail::invalid(format!("name is not UTF-8: {e}")))?
            .to_string();
        change(face, |f| {
            f.name = name;
            Ok(())
        })
    })
}

/// Sets (replaces) the outer loop: the host's boundary nodes, counter-clockwise, first
/// point not repeated. Its points become mesh nodes unmoved (`bxi_mesh_copy_outer_nodes`).
///
/// - `uv`: `point_count` interleaved (u, v) pairs; may be NULL only when `point_count` is 0.
/// - `point_count`: at most 2^24 (else `BXI_STATUS_TOO_MANY_POINTS`).
///
/// The loop's geometry is checked by `bxi_face_validate`.
#[no_mangle]
pub extern "C" fn bxi_face_set_outer_loop(
    face: *mut bxi_face,
    uv: *const f64,
    point_count: usize,
) -> bxi_status {
    ffi_guard!("bxi_face_set_outer_loop", {
        // SAFETY: as documented.
        let pts = unsafe { read_points(uv, point_count, 16, LoopId::Outer) }?;
        change(face, |f| {
            f.outer = pts;
            Ok(())
        })
    })
}

/// `bxi_face_set_outer_loop` reading u and v (two adjacent doubles) every `stride` bytes,
/// so an array of the host's own node structs is read in place. `stride` >= 16.
#[no_mangle]
pub extern "C" fn bxi_face_set_outer_loop_strided(
    face: *mut bxi_face,
    uv: *const f64,
    point_count: usize,
    stride: usize,
) -> bxi_status {
    ffi_guard!("bxi_face_set_outer_loop_strided", {
        // SAFETY: as documented.
        let pts = unsafe { read_points(uv, point_count, stride, LoopId::Outer) }?;
        change(face, |f| {
            f.outer = pts;
            Ok(())
        })
    })
}

fn add_hole(
    face: *mut bxi_face,
    read: impl FnOnce(LoopId) -> FfiResult<Vec<DVec2>>,
    hole_index_out: *mut usize,
) -> FfiResult<()> {
    need_out(hole_index_out, "hole_index_out")?;
    let h = handle::get::<FaceHandle>(face, "face")?;
    let mut state = h.lock();
    let index = state.face.holes.len();
    if index >= MAX_HOLES {
        return Err(Error::TooManyHoles {
            count: index + 1,
            limit: MAX_HOLES,
        }
        .into());
    }
    let pts = read(LoopId::Hole(index))?;
    state.valid = None;
    state.face.holes.push(pts);
    // SAFETY: checked non-NULL at the start.
    unsafe { write_out(hole_index_out, index, "hole_index_out") }
}

/// Adds a hole (any orientation, first point not repeated).
///
/// - `uv`: `point_count` interleaved (u, v) pairs; may be NULL only when `point_count` is 0.
/// - `hole_index_out`: required; receives the hole's index (0, 1, ... in the order added),
///   the index messages, locations and hole reports use.
#[no_mangle]
pub extern "C" fn bxi_face_add_hole(
    face: *mut bxi_face,
    uv: *const f64,
    point_count: usize,
    hole_index_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_face_add_hole", {
        add_hole(
            face,
            // SAFETY: as documented.
            |id| unsafe { read_points(uv, point_count, 16, id) },
            hole_index_out,
        )
    })
}

/// `bxi_face_add_hole` reading u and v every `stride` bytes (>= 16).
#[no_mangle]
pub extern "C" fn bxi_face_add_hole_strided(
    face: *mut bxi_face,
    uv: *const f64,
    point_count: usize,
    stride: usize,
    hole_index_out: *mut usize,
) -> bxi_status {
    ffi_guard!("bxi_face_add_hole_strided", {
        add_hole(
            face,
            // SAFETY: as documented.
            |id| unsafe { read_points(uv, point_count, stride, id) },
            hole_index_out,
        )
    })
}

/// Adds a washer control (paper section 7.1) for circular holes whose fitted radius lies in
/// `[radius_min, radius_max]` (inclusive). Where ranges overlap, the control added first
/// applies. Checked at once (`BXI_STATUS_INVALID_WASHER_CONTROL`, message naming the
/// control's index and field):
///
/// - `radius_min`, `radius_max`: finite, 0 <= radius_min <= radius_max.
/// - `elements`: Wec, elements around the hole, >= 3.
/// - `layers`: Wnl, washer layers, >= 1.
/// - `thickness`: Wlthk, total thickness of the layers, finite and > 0.
#[no_mangle]
pub extern "C" fn bxi_face_add_washer_control(
    face: *mut bxi_face,
    radius_min: f64,
    radius_max: f64,
    elements: u32,
    layers: u32,
    thickness: f64,
) -> bxi_status {
    ffi_guard!("bxi_face_add_washer_control", {
        let c = WasherControl {
            radius_min,
            radius_max,
            elements,
            layers,
            thickness,
        };
        change(face, |f| {
            validate_control(f.washer_controls.len(), &c)?;
            f.washer_controls.push(c);
            Ok(())
        })
    })
}

/// Sets the crash direction (du, dv) in parameter space, which the mesh flow follows
/// instead of the computed one; finite and non-zero, else
/// `BXI_STATUS_INVALID_CRASH_DIRECTION`.
#[no_mangle]
pub extern "C" fn bxi_face_set_crash_direction(
    face: *mut bxi_face,
    du: f64,
    dv: f64,
) -> bxi_status {
    ffi_guard!("bxi_face_set_crash_direction", {
        let d = DVec2::new(du, dv);
        if !d.is_finite() || d.length_squared() == 0.0 {
            return Err(Error::InvalidCrashDirection(du, dv).into());
        }
        change(face, |f| {
            f.crash_direction = Some(d);
            Ok(())
        })
    })
}

/// Validates the face: every check the mesher relies on, in a fixed order, stopping at the
/// first problem, whose status names its kind and whose message (and
/// `bxi_last_error_location`) names the loop and point. On success the per-hole circle fits
/// become available through `bxi_face_hole_fit` until the face next changes.
///
/// - `options`: NULL means defaults (its circle tolerance decides which holes are circular).
#[no_mangle]
pub extern "C" fn bxi_face_validate(
    face: *const bxi_face,
    options: *const bxi_options,
) -> bxi_status {
    ffi_guard!("bxi_face_validate", {
        let h = handle::get::<FaceHandle>(face, "face")?;
        let options = options_or_default(options)?;
        let mut state = h.lock();
        let valid = state.face.validate(options.circle_tolerance)?;
        state.valid = Some(valid);
        Ok(())
    })
}

/// Number of holes added so far (0 on a bad handle, which sets the last error).
#[no_mangle]
pub extern "C" fn bxi_face_hole_count(face: *const bxi_face) -> usize {
    ffi_guard!("bxi_face_hole_count", fallback = 0, {
        Ok(handle::get::<FaceHandle>(face, "face")?
            .lock()
            .face
            .holes
            .len())
    })
}

/// What validation learned about one hole.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct bxi_hole_fit {
    /// Whether a circle could be fitted (false only for degenerate point sets; then the
    /// numbers below are 0).
    pub has_fit: bool,
    /// Whether every point lies within the circle tolerance of the circle (a washer-hole
    /// candidate; needs at least 5 points).
    pub circular: bool,
    /// Least-squares centre and radius.
    pub center_u: f64,
    pub center_v: f64,
    pub radius: f64,
    /// Largest and root-mean-square radial distance of the points from the circle.
    pub max_deviation: f64,
    pub rms_deviation: f64,
    /// The washer control that applies (first added whose range holds the radius), or -1.
    pub control: i64,
}

/// The circle fit of hole `hole` from the last successful `bxi_face_validate`.
///
/// - `fit_out`: required.
/// - `BXI_STATUS_NOT_VALIDATED` when the face changed since (or was never) validated;
///   `BXI_STATUS_INDEX_OUT_OF_RANGE` when `hole` >= `bxi_face_hole_count(face)`.
#[no_mangle]
pub extern "C" fn bxi_face_hole_fit(
    face: *const bxi_face,
    hole: usize,
    fit_out: *mut bxi_hole_fit,
) -> bxi_status {
    ffi_guard!("bxi_face_hole_fit", {
        need_out(fit_out, "fit_out")?;
        let h = handle::get::<FaceHandle>(face, "face")?;
        let state = h.lock();
        let count = state.face.holes.len();
        let valid = state.valid.as_ref().ok_or_else(|| {
            Fail::new(
                bxi_status::NotValidated,
                "the face changed since it was last validated (call bxi_face_validate)",
            )
        })?;
        let info = valid.holes.get(hole).ok_or_else(|| {
            Fail::new(
                bxi_status::IndexOutOfRange,
                format!("hole {hole} does not exist; the face has {count} holes"),
            )
        })?;
        let fit = info.fit;
        let out = bxi_hole_fit {
            has_fit: fit.is_some(),
            circular: info.circular,
            center_u: fit.map_or(0.0, |f| f.center.x),
            center_v: fit.map_or(0.0, |f| f.center.y),
            radius: fit.map_or(0.0, |f| f.radius),
            max_deviation: fit.map_or(0.0, |f| f.max_deviation),
            rms_deviation: fit.map_or(0.0, |f| f.rms_deviation),
            control: info.control.map_or(-1, |c| c as i64),
        };
        // SAFETY: checked non-NULL at the start.
        unsafe { write_out(fit_out, out, "fit_out") }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Coordinates that include the awkward cases: repeats, NaN, infinities, huge values.
    fn coordinate() -> impl Strategy<Value = f64> {
        prop_oneof![
            4 => (-3i32..4).prop_map(f64::from),
            2 => -1.0e3..1.0e3f64,
            1 => Just(f64::NAN),
            1 => Just(f64::INFINITY),
            1 => Just(-f64::MAX),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// Whatever loops a host hands over, every call answers a status, never a panic,
        /// and a failure always leaves a message naming the call.
        #[test]
        fn arbitrary_loops_never_panic(
            outer in prop::collection::vec(coordinate(), 0..24),
            holes in prop::collection::vec(prop::collection::vec(coordinate(), 0..16), 0..4),
            eg in prop_oneof![Just(1.0), Just(0.0), Just(f64::NAN)],
        ) {
            let mut face: *mut bxi_face = std::ptr::null_mut();
            let s = bxi_face_new(eg, &mut face);
            if s != bxi_status::Ok {
                prop_assert_eq!(s, bxi_status::InvalidElementSize);
                return Ok(());
            }
            prop_assert_eq!(
                bxi_face_set_outer_loop(face, outer.as_ptr(), outer.len() / 2),
                bxi_status::Ok
            );
            for h in &holes {
                let mut index = 0usize;
                prop_assert_eq!(
                    bxi_face_add_hole(face, h.as_ptr(), h.len() / 2, &mut index),
                    bxi_status::Ok
                );
            }
            let last = || crate::ffi::error::last_error().unwrap().message;
            let v = bxi_face_validate(face, std::ptr::null());
            prop_assert_ne!(v, bxi_status::Panic);
            if v != bxi_status::Ok {
                prop_assert!(last().starts_with("bxi_face_validate: "), "{}", last());
            }
            let mut mesh = std::ptr::null_mut();
            let m = crate::ffi::mesh::bxi_mesh_face(face, std::ptr::null(), &mut mesh);
            // Meshing validates first: an invalid face gets the same status, and a valid one
            // a mesh, an honest "not implemented" or a meshing failure, nothing else.
            if v == bxi_status::Ok {
                prop_assert!(
                    matches!(
                        m,
                        bxi_status::Ok | bxi_status::NotImplemented | bxi_status::MeshingFailed
                    ),
                    "{:?}",
                    m
                );
            } else {
                prop_assert_eq!(m, v);
            }
            prop_assert_eq!(mesh.is_null(), m != bxi_status::Ok);
            if m == bxi_status::Ok {
                crate::ffi::mesh::bxi_mesh_free(mesh);
            } else {
                prop_assert!(last().starts_with("bxi_mesh_face: "), "{}", last());
            }
            bxi_face_free(face);
        }
    }
}
