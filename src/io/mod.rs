//! Files in and out: packings (docs/physics.md §8), outlines, presets, the run
//! directory and its figures.

pub mod checkpoint_file;
pub mod dir_lock;
pub mod figures;
pub mod input;
pub mod outline_csv;
pub mod output;
pub mod packing;
pub mod preset;
pub mod run_dir;

pub use packing::Packing;
