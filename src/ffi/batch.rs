//! `bxi_mesh_faces`: many faces meshed in parallel, each exactly as `bxi_mesh_face` alone
//! would mesh it, one failing face reported in its own slot without losing the others.

use super::boundary::{input, need_out, panic_fail, Fail, FfiResult};
use super::error::{bxi_location, location_of, write_message, LastError};
use super::face::{bxi_face, face_of};
use super::handle;
use super::mesh::{bxi_mesh, MeshHandle};
use super::options::{bxi_options, options_or_default};
use super::status::bxi_status;
use super::surface::mesh_with_surface;
use crate::batch::run_batch;
use crate::error::Error;
use std::cell::RefCell;
use std::ffi::{c_char, c_int, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

thread_local! {
    /// Each slot's failure in the calling thread's last `bxi_mesh_faces` (None: it meshed),
    /// for `bxi_last_batch_error_message` and `bxi_last_batch_error_location`.
    static LAST_BATCH: RefCell<Vec<Option<LastError>>> = const { RefCell::new(Vec::new()) };
}

fn set_last_batch(slots: Vec<Option<LastError>>) {
    LAST_BATCH.with(|b| *b.borrow_mut() = slots);
}

/// One slot's failure as the batch reports it: the message starts with the function's name,
/// like every message of the API.
fn slot_error(fail: &Fail) -> LastError {
    LastError {
        message: format!("bxi_mesh_faces: {}", fail.message),
        location: fail.location,
    }
}

/// Progress of a batch: called once after each face, with `done` rising by one from 1 to
/// `total`. Calls come from the batch's worker threads but never two at once, so the
/// callback need not be thread-safe, only callable from another thread. A non-zero return
/// cancels the batch (`BXI_STATUS_CANCELLED`). It must return normally (no C++ exception,
/// no `longjmp`).
pub type bxi_progress_fn =
    Option<unsafe extern "C" fn(ctx: *mut c_void, done: usize, total: usize) -> c_int>;

/// The host's progress callback and its context.
struct Progress {
    call: unsafe extern "C" fn(*mut c_void, usize, usize) -> c_int,
    ctx: *mut c_void,
}

// SAFETY: the batch calls the callback from one thread at a time (under its lock), which is
// what `bxi_progress_fn` asks of the host; we never touch `ctx` ourselves.
unsafe impl Sync for Progress {}

/// Threads beyond this are refused: each is an OS thread, and a mistaken huge count
/// should fail clearly rather than exhaust the machine.
const MAX_THREADS: usize = 1024;

/// Meshes `count` faces on `threads` worker threads, each exactly as `bxi_mesh_face` would
/// (the results are bit-identical, whatever the thread count), with `options` for all.
///
/// - `faces`: `count` face handles; NULL only when `count` is 0. A NULL, freed or foreign
///   handle fails only its own slot.
/// - `options`: NULL means defaults.
/// - `threads`: 0 means one per core; at most 1024.
/// - `progress`: may be NULL; see `bxi_progress_fn`. `ctx` is passed to it unchanged.
/// - `meshes_out`, `statuses_out`: `count` slots each, required when `count` > 0.
///
/// Surface callbacks of the faces are called from the worker threads, several at once:
/// they must be thread-safe.
///
/// Returns:
/// - `BXI_STATUS_OK`: every face meshed; every slot holds a mesh and `BXI_STATUS_OK`.
/// - `BXI_STATUS_SOME_FACES_FAILED`: every slot holds its face's outcome: a mesh and
///   `BXI_STATUS_OK`, or NULL and the status `bxi_mesh_face` would return for that face.
///   The last error names how many failed and gives the first failure's message (and
///   `bxi_last_error_location` its location); every failed slot's own message and
///   location are read with `bxi_last_batch_error_message` and
///   `bxi_last_batch_error_location`. Meshing that face alone with `bxi_mesh_face` gives
///   the same status and message.
/// - `BXI_STATUS_CANCELLED`: `progress` returned non-zero. Every mesh slot is NULL and
///   every status slot `BXI_STATUS_CANCELLED`: meshes made before the cancel are freed
///   inside, so the caller has nothing to free.
/// - any other status (a NULL array, a bad `options`, `threads` too large, worker threads
///   that cannot start): nothing is written into either array.
///
/// With `BXI_STATUS_OK` and `BXI_STATUS_SOME_FACES_FAILED` the caller frees every non-NULL
/// mesh slot with `bxi_mesh_free`. Every call replaces the calling thread's per-slot
/// errors: with the `count` slots' outcomes when the arrays were filled, with none
/// otherwise.
#[no_mangle]
pub extern "C" fn bxi_mesh_faces(
    faces: *const *const bxi_face,
    count: usize,
    options: *const bxi_options,
    threads: usize,
    progress: bxi_progress_fn,
    ctx: *mut c_void,
    meshes_out: *mut *mut bxi_mesh,
    statuses_out: *mut bxi_status,
) -> bxi_status {
    // Until this call fills the arrays, no slot of an earlier batch may be read as its own.
    set_last_batch(Vec::new());
    ffi_guard!("bxi_mesh_faces", {
        if count > 0 {
            need_out(meshes_out, "meshes_out")?;
            need_out(statuses_out, "statuses_out")?;
        }
        if threads > MAX_THREADS {
            return Err(Fail::invalid(format!(
                "threads is {threads}; use 0 (one per core) up to {MAX_THREADS}"
            )));
        }
        // SAFETY: as documented, `faces` holds `count` handles.
        let handles = unsafe { input(faces, count, "faces") }?;
        let options = options_or_default(options)?;
        // Handles are read here, on the caller's thread, so a face changed by the host
        // while the batch runs cannot give a half-changed face to a worker.
        let inputs: Vec<_> = handles
            .iter()
            .enumerate()
            .map(|(i, &f)| face_of(f, &format!("faces[{i}]")))
            .collect();
        let progress = progress.map(|call| Progress { call, ctx });
        let report = |done: usize, total: usize| match &progress {
            // SAFETY: the host's callback, called as `bxi_progress_fn` documents.
            Some(p) => (unsafe { (p.call)(p.ctx, done, total) }) == 0,
            None => true,
        };
        let job = |i: usize| -> crate::error::Result<FfiResult<MeshHandle>> {
            let (face, callback) = match &inputs[i] {
                Ok(input) => input,
                Err(fail) => return Ok(Err(fail.clone())),
            };
            // A panic meshing one face (a bug) fails that face only.
            let meshed = catch_unwind(AssertUnwindSafe(|| {
                mesh_with_surface(face, callback.as_ref(), &options)
            }));
            Ok(match meshed {
                Ok(Ok(m)) => Ok(MeshHandle::of_face_mesh(m)),
                Ok(Err(e)) => Err(Fail::from(e)),
                Err(payload) => Err(panic_fail(payload)),
            })
        };
        let threads = (threads > 0).then_some(threads);
        let results = match run_batch(count, threads, &report, &job) {
            Ok(r) => r,
            Err(Error::Cancelled) => {
                let cancelled = Fail::new(
                    bxi_status::Cancelled,
                    "the progress callback cancelled the batch; no mesh was kept",
                );
                set_last_batch(vec![Some(slot_error(&cancelled)); count]);
                for i in 0..count {
                    // SAFETY: both arrays hold `count` slots, checked non-NULL above.
                    unsafe {
                        meshes_out.add(i).write(std::ptr::null_mut());
                        statuses_out.add(i).write(bxi_status::Cancelled);
                    }
                }
                return Err(cancelled);
            }
            Err(e) => return Err(e.into()),
        };
        let mut failed: Vec<(usize, Fail)> = Vec::new();
        let mut slots: Vec<Option<LastError>> = Vec::with_capacity(count);
        for (i, r) in results.into_iter().enumerate() {
            let outcome = r
                .unwrap_or_else(|e| Err(Fail::from(e)))
                .and_then(handle::insert);
            let (mesh, status) = match outcome {
                Ok(h) => {
                    slots.push(None);
                    (h, bxi_status::Ok)
                }
                Err(fail) => {
                    let s = fail.status;
                    slots.push(Some(slot_error(&fail)));
                    failed.push((i, fail));
                    (std::ptr::null_mut(), s)
                }
            };
            // SAFETY: both arrays hold `count` slots, checked non-NULL above.
            unsafe {
                meshes_out.add(i).write(mesh);
                statuses_out.add(i).write(status);
            }
        }
        set_last_batch(slots);
        match failed.first() {
            None => Ok(()),
            Some((i, first)) => Err(Fail {
                status: bxi_status::SomeFacesFailed,
                message: format!(
                    "{} of {count} faces failed; the first, faces[{i}]: {}",
                    failed.len(),
                    first.message
                ),
                location: first.location,
            }),
        }
    })
}

/// The slot's failure in the calling thread's last batch: Err(status) when there is no such
/// slot.
fn batch_slot(slot: usize) -> Result<Option<LastError>, bxi_status> {
    LAST_BATCH.with(|b| {
        b.borrow()
            .get(slot)
            .cloned()
            .ok_or(bxi_status::IndexOutOfRange)
    })
}

/// Copies the message of slot `slot` of the calling thread's last `bxi_mesh_faces`,
/// NUL-terminated, into `buf`: the message `bxi_mesh_face` gives for that face alone, after
/// `bxi_mesh_faces: ` instead of `bxi_mesh_face: ` (`bxi_mesh_faces: faces[3] is NULL` for
/// a NULL handle). A slot that meshed has the empty message.
///
/// - `slot`: 0 up to the last batch's `count` - 1; a larger index (or no batch on this
///   thread, or a batch that failed before filling its arrays) is
///   `BXI_STATUS_INDEX_OUT_OF_RANGE`.
/// - `buf`, `buf_len`, `needed_out`: as in `bxi_last_error_message` (`*needed_out` is also
///   written on `BXI_STATUS_BUFFER_TOO_SMALL`; pass `buf_len` 0 to ask the size).
///
/// The slot's status is the batch's `statuses_out[slot]`. Like the last-error queries, this
/// call never changes the last error, nor the slots.
#[no_mangle]
pub extern "C" fn bxi_last_batch_error_message(
    slot: usize,
    buf: *mut c_char,
    buf_len: usize,
    needed_out: *mut usize,
) -> bxi_status {
    // No ffi_guard: a failure of this query must not replace the batch's last error.
    let r = catch_unwind(|| -> Result<(), bxi_status> {
        if needed_out.is_null() {
            return Err(bxi_status::NullPointer);
        }
        let message = batch_slot(slot)?.map(|e| e.message).unwrap_or_default();
        // SAFETY: needed_out checked non-NULL; buf as documented.
        unsafe { write_message(&message, buf, buf_len, needed_out) }
    });
    match r {
        Ok(Ok(())) => bxi_status::Ok,
        Ok(Err(s)) => s,
        Err(_) => bxi_status::Panic,
    }
}

/// Writes where in its face's input slot `slot` of the calling thread's last
/// `bxi_mesh_faces` failed, as `bxi_last_error_location` does for the last error: the loop
/// and point for errors about one point or segment, `BXI_LOOP_KIND_NONE` for any other
/// error and for a slot that meshed.
///
/// - `slot`: as in `bxi_last_batch_error_message`.
/// - `location_out`: required.
///
/// This call never changes the last error, nor the slots.
#[no_mangle]
pub extern "C" fn bxi_last_batch_error_location(
    slot: usize,
    location_out: *mut bxi_location,
) -> bxi_status {
    if location_out.is_null() {
        return bxi_status::NullPointer;
    }
    match batch_slot(slot) {
        Ok(e) => {
            let location = location_of(e.and_then(|e| e.location));
            // SAFETY: checked non-NULL; the caller promised it is writable.
            unsafe { location_out.write(location) };
            bxi_status::Ok
        }
        Err(s) => s,
    }
}
