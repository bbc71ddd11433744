//! Geometry: the broad phase of the contact search (which disks are near
//! each other) and grain outlines (polygons of the shape library). The
//! narrow phase — overlap, normal and contact point of a disk pair or a disk
//! and a wall — is computed inside the contact law, where it is used.

pub mod broad;
pub mod outline;
pub mod simple;

pub use broad::{find_wall_candidates, BroadPhase};
pub use outline::{Boundary, Outline, OutlineError};
