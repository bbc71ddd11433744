//! Geometry of contacts: the broad phase (which disks are near each other).
//! The narrow phase — overlap, normal and contact point of a disk pair or a
//! disk and a wall — is computed inside the contact law, where it is used.

pub mod broad;

pub use broad::{find_wall_candidates, BroadPhase};
