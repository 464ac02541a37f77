//! Crash mesh quality (paper section 8, Table I; definitions in ../shared/quality.md): the
//! measuring stick every mesh is judged by.
//!
//! - [`element_metrics`]: one element's metrics, Verdict's formulas where they exist.
//! - [`evaluate`]: the whole-mesh [`QualityReport`] (failure statistics per criterion, LS-DYNA
//!   time step, mesh condition number), serialised in the formats.md layout.
//! - [`format_table`]: the same report as a HyperMesh-style terminal table.
//! - [`element_failures`]: which criteria each element fails, for pictures.

pub mod metrics;
pub mod report;
pub mod thresholds;

pub use metrics::{element_metrics, ElementMetrics};
pub use report::{
    angles_count_toward_condition, condition_terms, element_failures, evaluate, format_table,
    mesh_condition_number, size_counts_toward_condition, CriterionStats, ElementJudge,
    QualityReport, TimeStep, CRITERION_NAMES,
};
pub use thresholds::{ConditionWeights, Thresholds};
