//! Crash mesh quality (paper section 8, Table I; definitions in ../shared/quality.md).

pub mod thresholds;

pub use thresholds::Thresholds;
