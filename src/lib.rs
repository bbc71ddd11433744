//! grainlab: a 2D discrete-element engine for sand, with angular grains as
//! rigid clumps of overlapping disks. This library is the physics core; it
//! knows nothing of terminals.
//!
//! Layout follows the stages of a step: [`geometry`] (broad phase),
//! [`contact`] (law and history), [`control`] (walls), [`integrate`],
//! [`timestep`], [`measure`]; [`sim::Simulation::step`] runs them in order.
#![warn(missing_docs)]

pub mod bench;
pub mod contact;
pub mod control;
pub mod error;
pub mod geometry;
pub mod integrate;
pub mod io;
pub mod math;
pub mod measure;
pub mod model;
pub mod params;
pub mod scene;
pub mod sim;
pub mod timestep;

pub use error::{InputError, SimError};
pub use math::{Real, Vec2};
pub use params::Params;
pub use scene::{GrainSpec, Scene};
pub use sim::Simulation;
