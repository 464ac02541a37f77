//! Crash mesh quality (paper section 8, Table I; definitions in ../shared/quality.md).

pub mod metrics;
pub mod thresholds;

pub use metrics::{element_metrics, ElementMetrics};
pub use thresholds::Thresholds;
