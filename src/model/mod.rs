//! What a scene is made of: grains (rigid clumps of disks) with their mass
//! properties, and the four walls of the box.

pub mod clump;
pub mod grains;
pub mod walls;

pub use clump::{DiskShape, MassProperties};
pub use grains::{DiskKin, Disks, GrainId, GrainState, Grains};
pub use walls::{Servo, WallDrive, WallSide, Walls};
