//! One error type for the whole crate. Every variant names what is wrong in the caller's
//! terms (which loop, which point, which field), because the message is all an integrator
//! sees when a face is refused. `src/ffi/` maps each variant to one stable `bxi_status`.

use std::fmt;

/// Which input loop a problem was found on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum LoopId {
    Outer,
    /// Index into the face's holes, in input order.
    Hole(usize),
}

impl fmt::Display for LoopId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoopId::Outer => write!(f, "outer loop"),
            LoopId::Hole(i) => write!(f, "hole {i}"),
        }
    }
}

/// A point of an input loop, for messages and for structured detail through the C API.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct PointId {
    pub loop_id: LoopId,
    pub point: usize,
}

impl fmt::Display for PointId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} point {}", self.loop_id, self.point)
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    // ---- input: the face as a whole -------------------------------------------------------
    #[error("element size must be finite and > 0, got {0}")]
    InvalidElementSize(f64),
    #[error("the face has no outer loop")]
    MissingOuterLoop,
    #[error("crash direction must be finite and non-zero, got ({0}, {1})")]
    InvalidCrashDirection(f64, f64),
    #[error("washer control {index}: {what}")]
    InvalidWasherControl { index: usize, what: String },
    #[error("option {name}: {what}")]
    InvalidOption { name: &'static str, what: String },

    // ---- input: one loop ------------------------------------------------------------------
    #[error("{loop_id} has {count} points; a loop needs at least 3")]
    TooFewPoints { loop_id: LoopId, count: usize },
    #[error("{loop_id} has {count} points, more than the limit of {limit}")]
    TooManyPoints {
        loop_id: LoopId,
        count: usize,
        limit: usize,
    },
    #[error("{at} has a non-finite coordinate ({u}, {v})")]
    NonFiniteCoordinate { at: PointId, u: f64, v: f64 },
    #[error("{at} has a coordinate beyond +-{limit:e} ({u}, {v})")]
    CoordinateOutOfRange {
        at: PointId,
        u: f64,
        v: f64,
        limit: f64,
    },
    #[error("{at} repeats the point before it ({u}, {v})")]
    RepeatedPoint { at: PointId, u: f64, v: f64 },
    #[error(
        "{loop_id} encloses zero area (its points are collinear, or too close together for \
         the area to be represented)"
    )]
    ZeroAreaLoop { loop_id: LoopId },
    #[error("{loop_id} intersects itself: segment {segment} meets segment {other}")]
    SelfIntersectingLoop {
        loop_id: LoopId,
        segment: usize,
        other: usize,
    },
    #[error("outer loop is clockwise (signed area {signed_area}); it must be counter-clockwise")]
    ClockwiseOuterLoop { signed_area: f64 },
    #[error("{hole} (point 0 at ({u}, {v})) lies outside the outer loop")]
    HoleOutside { hole: LoopId, u: f64, v: f64 },
    #[error("{hole} lies inside {container}; nested holes are not allowed")]
    HoleInsideHole { hole: LoopId, container: LoopId },
    #[error("{a} segment {a_segment} meets {b} segment {b_segment} near ({u}, {v})")]
    LoopsIntersect {
        a: LoopId,
        a_segment: usize,
        b: LoopId,
        b_segment: usize,
        u: f64,
        v: f64,
    },
    #[error("too many holes: {count}, the limit is {limit}")]
    TooManyHoles { count: usize, limit: usize },
    #[error("surface map: {0}")]
    InvalidSurface(String),

    // ---- meshes handed in (for quality evaluation) ----------------------------------------
    #[error("element {element}: {what}")]
    InvalidElement { element: usize, what: String },
    #[error("node {node} has a non-finite coordinate")]
    NonFiniteNode { node: usize },

    // ---- files -----------------------------------------------------------------------------
    #[error("{0}")]
    Parse(String),
    #[error("{0}")]
    Io(String),

    // ---- meshing ---------------------------------------------------------------------------
    #[error("not implemented yet: {0}")]
    NotImplemented(String),
    #[error("meshing failed: {0}")]
    MeshingFailed(String),
    /// A washer template that cannot be built as asked (name, box, hole or washer).
    #[error("template {template}: {what}")]
    InvalidTemplate { template: String, what: String },

    #[error("cancelled by the caller")]
    Cancelled,

    // ---- internal --------------------------------------------------------------------------
    #[error("internal error: {0}")]
    Internal(String),
}

impl Error {
    /// The input point a problem refers to, when there is one: the C API exposes it so a
    /// host can highlight the offending node in its own model.
    pub fn location(&self) -> Option<PointId> {
        match self {
            Error::NonFiniteCoordinate { at, .. }
            | Error::CoordinateOutOfRange { at, .. }
            | Error::RepeatedPoint { at, .. } => Some(*at),
            Error::SelfIntersectingLoop {
                loop_id, segment, ..
            } => Some(PointId {
                loop_id: *loop_id,
                point: *segment,
            }),
            Error::LoopsIntersect { b, b_segment, .. } => Some(PointId {
                loop_id: *b,
                point: *b_segment,
            }),
            Error::HoleOutside { hole, .. } => Some(PointId {
                loop_id: *hole,
                point: 0,
            }),
            _ => None,
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;
