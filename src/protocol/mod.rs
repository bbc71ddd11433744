//! Protocols: a run is a list of stages (pluviate, grow, relax, consolidate,
//! compact, strain, cyclic), each with enter, per-step and done logic, switching
//! only between steps. [`Run`] advances them in chunks and records history.

pub mod history;
pub mod run;
pub mod stage;
pub mod subsystems;

pub use history::HistoryRow;
pub use run::{Liquefaction, Run, RunCheckpoint, RunError, StageResult, Status};
pub use stage::StageSpec;
pub use subsystems::Subsystems;
