//! The thread's last error: a message for people and a structured location (which loop,
//! which point) for programs, as Gmsh reports which entity failed.
//!
//! A failing call replaces it; a successful call leaves it alone (like `errno`). The two
//! query calls below never replace it, not even when they fail, so a short buffer cannot
//! destroy the message being asked for.

use super::boundary::need_out;
use super::status::bxi_status;
use crate::error::{LoopId, PointId};
use std::cell::RefCell;
use std::ffi::c_char;

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LastError {
    pub message: String,
    pub location: Option<PointId>,
}

thread_local! {
    static LAST_ERROR: RefCell<Option<LastError>> = const { RefCell::new(None) };
}

pub(crate) fn set_last_error(e: LastError) {
    LAST_ERROR.with(|l| *l.borrow_mut() = Some(e));
}

pub(crate) fn last_error() -> Option<LastError> {
    LAST_ERROR.with(|l| l.borrow().clone())
}

/// Which loop a `bxi_location` refers to.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum bxi_loop_kind {
    /// The last error has no input location (or there was no error).
    None = 0,
    Outer = 1,
    Hole = 2,
}

/// Where in the input the last error was found.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct bxi_location {
    /// A `bxi_loop_kind` value.
    pub loop_kind: u32,
    /// The hole index, in the order the holes were added (0 for the outer loop and for none).
    pub loop_index: usize,
    /// The point index within the loop, in input order (0 for none).
    pub point_index: usize,
}

/// Copies the calling thread's last error message, NUL-terminated, into `buf`.
///
/// - `buf`: where to write; may be NULL only when `buf_len` is 0.
/// - `buf_len`: capacity of `buf` in bytes.
/// - `needed_out`: required; receives the bytes the message needs including the NUL, both
///   on success and on `BXI_STATUS_BUFFER_TOO_SMALL` (call with `buf_len` 0 to size a
///   buffer). With no error so far the message is empty and `*needed_out` is 1.
///
/// A short buffer writes nothing into `buf`. This call never changes the last error.
#[no_mangle]
pub extern "C" fn bxi_last_error_message(
    buf: *mut c_char,
    buf_len: usize,
    needed_out: *mut usize,
) -> bxi_status {
    // No ffi_guard here: recording a failure of this call would replace the very message
    // the caller is trying to read.
    let r = std::panic::catch_unwind(|| -> Result<(), bxi_status> {
        need_out(needed_out, "needed_out").map_err(|f| f.status)?;
        let message = last_error().map(|e| e.message).unwrap_or_default();
        // SAFETY: needed_out checked non-NULL; buf as documented.
        unsafe { write_message(&message, buf, buf_len, needed_out) }
    });
    match r {
        Ok(Ok(())) => bxi_status::Ok,
        Ok(Err(s)) => s,
        Err(_) => bxi_status::Panic,
    }
}

/// Writes `message` and its NUL into `buf` the way every message query does without
/// touching the last error: `*needed_out` always, nothing into a short `buf`.
///
/// # Safety
/// `needed_out` non-NULL and writable; `buf` NULL or valid for `buf_len` bytes.
pub(crate) unsafe fn write_message(
    message: &str,
    buf: *mut c_char,
    buf_len: usize,
    needed_out: *mut usize,
) -> Result<(), bxi_status> {
    let needed = message.len() + 1;
    // SAFETY: needed_out non-NULL and writable, as the caller promised.
    unsafe { needed_out.write(needed) };
    if buf_len < needed {
        return Err(bxi_status::BufferTooSmall);
    }
    if buf.is_null() {
        return Err(bxi_status::NullPointer);
    }
    // SAFETY: buf is non-NULL and valid for buf_len >= needed bytes.
    unsafe {
        std::ptr::copy_nonoverlapping(message.as_ptr(), buf.cast::<u8>(), message.len());
        buf.add(message.len()).write(0);
    }
    Ok(())
}

/// Writes where in the input the calling thread's last error was found: the loop and the
/// point, for errors about one point or segment (non-finite coordinate, repeated point,
/// self-intersection, loops crossing, hole outside). For any other error, or none,
/// `loop_kind` is `BXI_LOOP_KIND_NONE`.
///
/// - `location_out`: required.
///
/// This call never changes the last error.
#[no_mangle]
pub extern "C" fn bxi_last_error_location(location_out: *mut bxi_location) -> bxi_status {
    if location_out.is_null() {
        return bxi_status::NullPointer;
    }
    let location = location_of(last_error().and_then(|e| e.location));
    // SAFETY: checked non-NULL; the caller promised it is writable.
    unsafe { location_out.write(location) };
    bxi_status::Ok
}

/// The C form of a location (`BXI_LOOP_KIND_NONE` for none).
pub(crate) fn location_of(at: Option<PointId>) -> bxi_location {
    match at {
        None => bxi_location {
            loop_kind: bxi_loop_kind::None as u32,
            loop_index: 0,
            point_index: 0,
        },
        Some(PointId { loop_id, point }) => {
            let (kind, index) = match loop_id {
                LoopId::Outer => (bxi_loop_kind::Outer, 0),
                LoopId::Hole(i) => (bxi_loop_kind::Hole, i),
            };
            bxi_location {
                loop_kind: kind as u32,
                loop_index: index,
                point_index: point,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_buffer_keeps_the_message_and_reports_the_size() {
        set_last_error(LastError {
            message: "bxi_x: hole 2 point 5 is bad".into(),
            location: Some(PointId {
                loop_id: LoopId::Hole(2),
                point: 5,
            }),
        });
        let mut needed = 0usize;
        let mut buf = [b'#' as c_char; 4];
        let s = bxi_last_error_message(buf.as_mut_ptr(), 4, &mut needed);
        assert_eq!(s, bxi_status::BufferTooSmall);
        assert_eq!(needed, "bxi_x: hole 2 point 5 is bad".len() + 1);
        assert!(buf.iter().all(|&c| c == b'#' as c_char));
        let mut big = vec![0 as c_char; needed];
        assert_eq!(
            bxi_last_error_message(big.as_mut_ptr(), needed, &mut needed),
            bxi_status::Ok
        );
        // SAFETY: written NUL-terminated just above.
        let s = unsafe { std::ffi::CStr::from_ptr(big.as_ptr()) };
        assert_eq!(s.to_str().unwrap(), "bxi_x: hole 2 point 5 is bad");
        let mut loc = bxi_location {
            loop_kind: 9,
            loop_index: 9,
            point_index: 9,
        };
        assert_eq!(bxi_last_error_location(&mut loc), bxi_status::Ok);
        assert_eq!(
            (loc.loop_kind, loc.loop_index, loc.point_index),
            (bxi_loop_kind::Hole as u32, 2, 5)
        );
    }
}
