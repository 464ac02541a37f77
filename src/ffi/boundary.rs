//! The API boundary: every exported function's body runs through [`ffi_guard!`], so no panic
//! crosses into C, and every failure becomes a status plus a last-error message that starts
//! with the function's name. Pointer helpers here check before they read or write.

use super::error::{set_last_error, LastError};
use super::status::bxi_status;
use crate::error::{Error, PointId};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// One failed call: what the caller gets back.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Fail {
    pub status: bxi_status,
    pub message: String,
    pub location: Option<PointId>,
}

impl Fail {
    pub fn new(status: bxi_status, message: impl Into<String>) -> Fail {
        Fail {
            status,
            message: message.into(),
            location: None,
        }
    }

    pub fn null(param: &str) -> Fail {
        Fail::new(bxi_status::NullPointer, format!("{param} is NULL"))
    }

    pub fn invalid(message: impl Into<String>) -> Fail {
        Fail::new(bxi_status::InvalidArgument, message)
    }
}

impl From<Error> for Fail {
    fn from(e: Error) -> Fail {
        Fail {
            status: bxi_status::of(&e),
            message: e.to_string(),
            location: e.location(),
        }
    }
}

pub(crate) type FfiResult<T> = Result<T, Fail>;

fn record(function: &str, fail: Fail) -> bxi_status {
    set_last_error(LastError {
        message: format!("{function}: {}", fail.message),
        location: fail.location,
    });
    fail.status
}

pub(crate) fn panic_fail(payload: Box<dyn std::any::Any + Send>) -> Fail {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".to_string());
    Fail::new(
        bxi_status::Panic,
        format!("internal panic (a bug in boximprint): {what}"),
    )
}

/// Runs a call that returns a status.
pub(crate) fn run_status(function: &str, body: impl FnOnce() -> FfiResult<()>) -> bxi_status {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => bxi_status::Ok,
        Ok(Err(fail)) => record(function, fail),
        Err(payload) => record(function, panic_fail(payload)),
    }
}

/// Runs a call that returns a value (a count) and answers `fallback` on failure.
pub(crate) fn run_value<T>(function: &str, fallback: T, body: impl FnOnce() -> FfiResult<T>) -> T {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(v)) => v,
        Ok(Err(fail)) => {
            record(function, fail);
            fallback
        }
        Err(payload) => {
            record(function, panic_fail(payload));
            fallback
        }
    }
}

/// Wraps an exported function's body: `ffi_guard!("name", { ... Ok(()) })` for calls that
/// return a status, `ffi_guard!("name", fallback = 0, { ... Ok(n) })` for counts.
macro_rules! ffi_guard {
    ($name:expr, fallback = $fallback:expr, $body:block) => {
        $crate::ffi::boundary::run_value($name, $fallback, move || $body)
    };
    ($name:expr, $body:block) => {
        $crate::ffi::boundary::run_status($name, move || $body)
    };
}

/// Fails unless an output pointer is usable; checked before any work so a NULL output
/// never costs a computation that is then thrown away.
pub(crate) fn need_out<T>(ptr: *mut T, param: &str) -> FfiResult<()> {
    if ptr.is_null() {
        Err(Fail::null(param))
    } else {
        Ok(())
    }
}

/// Writes one output value.
///
/// # Safety
/// `ptr` must be NULL (then this fails) or valid for one write of `T`.
pub(crate) unsafe fn write_out<T>(ptr: *mut T, value: T, param: &str) -> FfiResult<()> {
    need_out(ptr, param)?;
    // SAFETY: non-NULL, and the caller promised it is valid for a write.
    unsafe { ptr.write(value) };
    Ok(())
}

/// The caller's input array, `len` elements (NULL is allowed only when `len` is 0).
///
/// # Safety
/// `ptr` must be NULL or point to `len` initialised, aligned values that stay unchanged for
/// the duration of the call.
pub(crate) unsafe fn input<'a, T>(ptr: *const T, len: usize, param: &str) -> FfiResult<&'a [T]> {
    if len == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(Fail::null(param));
    }
    if len > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Fail::invalid(format!("{param}: length {len} is too large")));
    }
    // SAFETY: non-NULL, size checked above, validity promised by the caller.
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// Copies `src` into the caller's buffer of `buf_len` elements and writes the count into
/// `written_out`. A short buffer is an error that writes nothing, `written_out` included.
///
/// # Safety
/// `buf` must be NULL or valid for `buf_len` writes of `T`; `written_out` NULL or valid for
/// one write.
pub(crate) unsafe fn copy_out<T: Copy>(
    src: &[T],
    buf: *mut T,
    buf_len: usize,
    written_out: *mut usize,
    what: &str,
) -> FfiResult<()> {
    need_out(written_out, "written_out")?;
    if buf_len < src.len() {
        return Err(Fail::new(
            bxi_status::BufferTooSmall,
            format!(
                "buffer holds {buf_len} values but the {what} need {}",
                src.len()
            ),
        ));
    }
    if !src.is_empty() {
        if buf.is_null() {
            return Err(Fail::null("buf"));
        }
        // SAFETY: buf is non-NULL and valid for buf_len >= src.len() writes; a caller buffer
        // cannot overlap our own storage.
        unsafe { std::ptr::copy_nonoverlapping(src.as_ptr(), buf, src.len()) };
    }
    // SAFETY: checked non-NULL above.
    unsafe { written_out.write(src.len()) };
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ffi::error::last_error;

    #[test]
    fn a_panic_becomes_a_status_and_a_message() {
        let s = run_status("bxi_test", || panic!("boom"));
        assert_eq!(s, bxi_status::Panic);
        let e = last_error().unwrap();
        assert!(
            e.message.starts_with("bxi_test: internal panic"),
            "{}",
            e.message
        );
        assert!(e.message.contains("boom"));
        let n = run_value("bxi_count", 7usize, || -> FfiResult<usize> {
            panic!("{}", String::from("owned"))
        });
        assert_eq!(n, 7);
        assert!(last_error().unwrap().message.contains("owned"));
    }

    #[test]
    fn short_buffer_writes_nothing() {
        let src = [1.0, 2.0, 3.0];
        let mut buf = [9.0; 2];
        let mut written = 42usize;
        // SAFETY: buf and written are valid for the lengths given.
        let r = unsafe { copy_out(&src, buf.as_mut_ptr(), 2, &mut written, "nodes") };
        assert_eq!(r.unwrap_err().status, bxi_status::BufferTooSmall);
        assert_eq!(buf, [9.0; 2]);
        assert_eq!(written, 42);
        let mut big = [0.0; 4];
        // SAFETY: as above.
        unsafe { copy_out(&src, big.as_mut_ptr(), 4, &mut written, "nodes") }.unwrap();
        assert_eq!((written, &big[..3]), (3, &src[..]));
    }
}
