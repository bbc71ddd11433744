//! Files in and out: packings (SPEC §8).

pub mod packing;

pub use packing::Packing;
