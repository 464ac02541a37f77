//! `bxi_status`: the result of every call that can fail. Numbers are stable: a code is never
//! reused, and a retired one stays here as a comment.
//!
//! Ranges: 0 ok; 1-99 API misuse; 100-199 bad input (one code per kind of problem); 200-299
//! meshing outcomes; 300-399 internal failures; 400-499 files.

use crate::error::Error;
use std::ffi::{c_char, CStr};

/// The outcome of a call. In C it is a `uint32_t` typedef with `BXI_STATUS_*` constants;
/// 0 (`BXI_STATUS_OK`) is success, anything else also sets the thread's last error
/// (`bxi_last_error_message`).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum bxi_status {
    Ok = 0,

    // ---- 1-99: API misuse ------------------------------------------------------------------
    /// A required pointer argument was NULL.
    NullPointer = 1,
    /// A caller buffer is shorter than the data; nothing was written into it.
    BufferTooSmall = 2,
    /// A handle is not a live object of the expected type: freed, never made by boximprint,
    /// or a handle of another type.
    InvalidHandle = 3,
    /// An argument is out of its documented range (NaN, infinity, unknown enum value, bad
    /// UTF-8, too large).
    InvalidArgument = 4,
    /// An index (hole, element) is past the end.
    IndexOutOfRange = 5,
    /// A query needs a validated face: call `bxi_face_validate` after the last change.
    NotValidated = 6,

    // ---- 100-199: input errors, one per input variant of the core error -------------------
    InvalidElementSize = 100,
    MissingOuterLoop = 101,
    InvalidCrashDirection = 102,
    InvalidWasherControl = 103,
    TooFewPoints = 104,
    TooManyPoints = 105,
    NonFiniteCoordinate = 106,
    RepeatedPoint = 107,
    ZeroAreaLoop = 108,
    SelfIntersectingLoop = 109,
    ClockwiseOuterLoop = 110,
    HoleOutside = 111,
    HoleInsideHole = 112,
    LoopsIntersect = 113,
    TooManyHoles = 114,
    InvalidSurface = 115,
    /// A mesh handed in has an element with a missing or repeated node.
    InvalidElement = 116,
    /// A mesh handed in has a non-finite node coordinate.
    NonFiniteNode = 117,
    /// An option value the pipeline cannot use (named in the message).
    InvalidOption = 118,
    /// A loop point has a coordinate beyond +-1e100 (`MAX_COORDINATE`), where the mesher's
    /// arithmetic would overflow.
    CoordinateOutOfRange = 119,

    // ---- 200-299: meshing outcomes ----------------------------------------------------------
    /// The face is valid but a part of the pipeline it needs has not been built yet.
    NotImplemented = 200,
    MeshingFailed = 201,
    /// A washer template cannot be built as asked (its name, box, hole or washer).
    InvalidTemplate = 202,
    /// A batch was cancelled by the caller's progress callback.
    Cancelled = 203,
    /// Some faces of a batch failed; each one's status is in its slot of `statuses_out`.
    SomeFacesFailed = 204,

    // ---- 300-399: internal -----------------------------------------------------------------
    /// A panic was caught at the API boundary (a bug in boximprint; please report it).
    Panic = 300,
    Internal = 301,

    // ---- 400-499: files --------------------------------------------------------------------
    Parse = 400,
    Io = 401,
}

impl bxi_status {
    /// Every status, for tests and for `bxi_status_str`.
    pub const ALL: [bxi_status; 36] = [
        bxi_status::Ok,
        bxi_status::NullPointer,
        bxi_status::BufferTooSmall,
        bxi_status::InvalidHandle,
        bxi_status::InvalidArgument,
        bxi_status::IndexOutOfRange,
        bxi_status::NotValidated,
        bxi_status::InvalidElementSize,
        bxi_status::MissingOuterLoop,
        bxi_status::InvalidCrashDirection,
        bxi_status::InvalidWasherControl,
        bxi_status::TooFewPoints,
        bxi_status::TooManyPoints,
        bxi_status::NonFiniteCoordinate,
        bxi_status::RepeatedPoint,
        bxi_status::ZeroAreaLoop,
        bxi_status::SelfIntersectingLoop,
        bxi_status::ClockwiseOuterLoop,
        bxi_status::HoleOutside,
        bxi_status::HoleInsideHole,
        bxi_status::LoopsIntersect,
        bxi_status::TooManyHoles,
        bxi_status::InvalidSurface,
        bxi_status::InvalidElement,
        bxi_status::NonFiniteNode,
        bxi_status::InvalidOption,
        bxi_status::CoordinateOutOfRange,
        bxi_status::NotImplemented,
        bxi_status::MeshingFailed,
        bxi_status::InvalidTemplate,
        bxi_status::Cancelled,
        bxi_status::SomeFacesFailed,
        bxi_status::Panic,
        bxi_status::Internal,
        bxi_status::Parse,
        bxi_status::Io,
    ];

    /// The status for a core error. The match has no wildcard on purpose: a new variant
    /// must be given its own code here.
    pub fn of(e: &Error) -> bxi_status {
        match e {
            Error::InvalidElementSize(_) => bxi_status::InvalidElementSize,
            Error::MissingOuterLoop => bxi_status::MissingOuterLoop,
            Error::InvalidCrashDirection(..) => bxi_status::InvalidCrashDirection,
            Error::InvalidWasherControl { .. } => bxi_status::InvalidWasherControl,
            Error::TooFewPoints { .. } => bxi_status::TooFewPoints,
            Error::TooManyPoints { .. } => bxi_status::TooManyPoints,
            Error::NonFiniteCoordinate { .. } => bxi_status::NonFiniteCoordinate,
            Error::RepeatedPoint { .. } => bxi_status::RepeatedPoint,
            Error::ZeroAreaLoop { .. } => bxi_status::ZeroAreaLoop,
            Error::SelfIntersectingLoop { .. } => bxi_status::SelfIntersectingLoop,
            Error::ClockwiseOuterLoop { .. } => bxi_status::ClockwiseOuterLoop,
            Error::HoleOutside { .. } => bxi_status::HoleOutside,
            Error::HoleInsideHole { .. } => bxi_status::HoleInsideHole,
            Error::LoopsIntersect { .. } => bxi_status::LoopsIntersect,
            Error::TooManyHoles { .. } => bxi_status::TooManyHoles,
            Error::InvalidSurface(_) => bxi_status::InvalidSurface,
            Error::InvalidElement { .. } => bxi_status::InvalidElement,
            Error::NonFiniteNode { .. } => bxi_status::NonFiniteNode,
            Error::InvalidOption { .. } => bxi_status::InvalidOption,
            Error::CoordinateOutOfRange { .. } => bxi_status::CoordinateOutOfRange,
            Error::Cancelled => bxi_status::Cancelled,
            Error::Parse(_) => bxi_status::Parse,
            Error::Io(_) => bxi_status::Io,
            Error::NotImplemented(_) => bxi_status::NotImplemented,
            Error::MeshingFailed(_) => bxi_status::MeshingFailed,
            Error::InvalidTemplate { .. } => bxi_status::InvalidTemplate,
            Error::Internal(_) => bxi_status::Internal,
        }
    }

    fn describe(self) -> &'static CStr {
        match self {
            bxi_status::Ok => c"ok",
            bxi_status::NullPointer => c"a required pointer argument is NULL",
            bxi_status::BufferTooSmall => c"the buffer is too small; nothing was written",
            bxi_status::InvalidHandle => c"the handle is freed, foreign or of another type",
            bxi_status::InvalidArgument => c"an argument is out of its range",
            bxi_status::IndexOutOfRange => c"an index is out of range",
            bxi_status::NotValidated => c"the face has not been validated since its last change",
            bxi_status::InvalidElementSize => c"element size must be finite and > 0",
            bxi_status::MissingOuterLoop => c"the face has no outer loop",
            bxi_status::InvalidCrashDirection => c"crash direction must be finite and non-zero",
            bxi_status::InvalidWasherControl => c"invalid washer control",
            bxi_status::TooFewPoints => c"a loop has fewer than 3 points",
            bxi_status::TooManyPoints => c"a loop has more points than the limit",
            bxi_status::NonFiniteCoordinate => c"a loop point has a non-finite coordinate",
            bxi_status::RepeatedPoint => c"a loop point repeats the point before it",
            bxi_status::ZeroAreaLoop => c"a loop encloses zero area",
            bxi_status::SelfIntersectingLoop => c"a loop intersects itself",
            bxi_status::ClockwiseOuterLoop => c"the outer loop is clockwise",
            bxi_status::HoleOutside => c"a hole lies outside the outer loop",
            bxi_status::HoleInsideHole => c"a hole lies inside another hole",
            bxi_status::LoopsIntersect => c"two loops intersect",
            bxi_status::TooManyHoles => c"the face has more holes than the limit",
            bxi_status::InvalidSurface => c"invalid surface map",
            bxi_status::InvalidElement => c"a mesh element has a missing or repeated node",
            bxi_status::NonFiniteNode => c"a mesh node has a non-finite coordinate",
            bxi_status::InvalidOption => c"an option value cannot be used",
            bxi_status::CoordinateOutOfRange => c"a loop point has a coordinate beyond 1e100",
            bxi_status::NotImplemented => c"not implemented yet",
            bxi_status::MeshingFailed => c"meshing failed",
            bxi_status::InvalidTemplate => c"a washer template cannot be built as asked",
            bxi_status::Cancelled => c"cancelled by the caller",
            bxi_status::SomeFacesFailed => c"some faces of the batch failed; see their statuses",
            bxi_status::Panic => c"internal panic caught at the API boundary",
            bxi_status::Internal => c"internal error",
            bxi_status::Parse => c"file could not be parsed",
            bxi_status::Io => c"file could not be read or written",
        }
    }
}

/// A static, NUL-terminated English description of a status code (any `uint32_t`;
/// unknown codes give "unknown status"). Never NULL; the string must not be freed.
#[no_mangle]
pub extern "C" fn bxi_status_str(status: u32) -> *const c_char {
    bxi_status::ALL
        .iter()
        .find(|s| **s as u32 == status)
        .map_or(c"unknown status", |s| s.describe())
        .as_ptr()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_in_their_ranges() {
        let mut codes: Vec<u32> = bxi_status::ALL.iter().map(|s| *s as u32).collect();
        codes.sort();
        codes.dedup();
        assert_eq!(codes.len(), bxi_status::ALL.len());
        let of = |e: Error| bxi_status::of(&e) as u32;
        assert!((100..200).contains(&of(Error::MissingOuterLoop)));
        assert!((100..200).contains(&of(Error::NonFiniteNode { node: 3 })));
        assert_eq!(of(Error::NotImplemented("x".into())), 200);
        assert!((300..400).contains(&of(Error::Internal("x".into()))));
        assert!((400..500).contains(&of(Error::Io("x".into()))));
    }

    #[test]
    fn every_status_has_its_own_description() {
        let mut seen: Vec<&CStr> = bxi_status::ALL.iter().map(|s| s.describe()).collect();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), bxi_status::ALL.len());
        // SAFETY: bxi_status_str returns a static NUL-terminated string.
        let unknown = unsafe { CStr::from_ptr(bxi_status_str(99_999)) };
        assert_eq!(unknown, c"unknown status");
    }
}
