//! Building samples (docs/physics.md §2, §4): grain sizes, initial placements, and the
//! conversion of circles into clumps of the shape library.

pub mod build;
pub mod capacity;
pub mod psd;
