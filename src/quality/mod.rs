//! Crash mesh quality (paper section 8, Table I; definitions in ../shared/quality.md).

pub mod metrics;
pub mod report;
pub mod thresholds;

pub use metrics::{element_metrics, ElementMetrics};
pub use report::{
    element_failures, evaluate, format_table, CriterionStats, QualityReport, TimeStep,
    CRITERION_NAMES,
};
pub use thresholds::{ConditionWeights, Thresholds};
