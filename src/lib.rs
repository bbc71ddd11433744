//! grainlab: a 2D discrete-element engine for sand, with angular grains as
//! rigid clumps of overlapping disks. This library is the physics core; it
//! knows nothing of terminals. The console ([`ui`]) is behind the cargo
//! feature `console` (on by default): `cargo build --no-default-features`
//! builds the library and the headless commands without ratatui or
//! crossterm.
//!
//! Layout follows the phases of a step: [`geometry`] (broad phase),
//! [`contact`] (law and history), [`control`] (the boundary's drives),
//! [`integrate`], [`timestep`], [`measure`]; [`sim::Simulation::step`]
//! runs them in order. [`model`] holds what a scene is made of, one
//! [`model::Boundary`] (walls or a periodic cell) among it; [`protocol`]
//! the stages of a run.
//!
//! ```
//! use grainlab::model::{Servo, WallDrive, Walls};
//! use grainlab::{GrainSpec, Params, Scene, Simulation, Vec2};
//!
//! // Four disks in a 2 mm box, the top wall servo-controlled to 40 kPa.
//! let mut walls = Walls::new([0.0, 2e-3, 0.0, 2e-3]).unwrap();
//! walls.drive[3] = WallDrive::Servo(Servo { target: 40e3, gain: 0.5, max_speed: 0.05 });
//! let r = 4.9e-4;
//! let grains = [(5e-4, 5e-4), (1.5e-3, 5e-4), (5e-4, 1.5e-3), (1.5e-3, 1.5e-3)]
//!     .map(|(x, y)| GrainSpec::disk(Vec2::new(x, y), r))
//!     .to_vec();
//! let mut sim = Simulation::new(Scene { params: Params::default(), grains, boundary: Some(walls.into()) }).unwrap();
//! sim.run(20_000).unwrap();
//! let top = grainlab::measure::wall_stresses(&sim).unwrap()[3];
//! assert!((top - 40e3).abs() < 400.0, "top wall at {top} Pa");
//! ```
#![warn(missing_docs)]

pub mod accuracy;
pub mod bench;
pub mod contact;
pub mod control;
pub mod error;
pub mod geometry;
pub mod integrate;
pub mod io;
mod lanes;
pub mod live;
pub mod math;
pub mod measure;
pub mod model;
pub mod params;
pub mod prep;
pub mod protocol;
pub mod scene;
pub mod shapes;
pub mod sim;
pub mod stats;
pub mod study;
pub mod sweep;
pub mod team;
pub mod timestep;
#[cfg(feature = "console")]
pub mod ui;

pub use error::{InputError, SimError};
pub use math::{Real, Vec2};
pub use params::Params;
pub use scene::{GrainSpec, Scene};
pub use sim::Simulation;
