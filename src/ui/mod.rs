//! The lab console: renders [`crate::live::Snapshot`]s with ratatui and
//! maps keys to [`crate::live::Command`]s. It owns no physics: everything
//! it shows comes from the worker's snapshots.

pub mod app;
pub mod console;

pub mod gauges;
pub mod help;
pub mod keys;
pub mod layout;
pub mod log;
pub mod sample;
pub mod status;
pub mod stress_path;
pub mod theme;

pub use app::App;
pub use keys::{action, Action};
pub use layout::draw;
