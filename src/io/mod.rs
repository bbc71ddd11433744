//! Files in and out: packings (SPEC §8).

pub mod figures;
pub mod output;
pub mod packing;
pub mod preset;

pub use packing::Packing;
