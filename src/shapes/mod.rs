//! The shape library (docs/physics.md §3): grain outlines generated or imported, their
//! descriptors, the disk clumps fitted to them, and the per-material
//! library files.

pub mod descriptors;
pub mod draw;
pub mod fit;
pub mod gallery;
pub mod generate;
pub mod image;
pub mod library;
