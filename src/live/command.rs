//! What the console can ask of the worker.

use crate::math::Real;

/// How a new sample is prepared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preparation {
    /// Dry pluviation under gravity.
    Pluviation,
    /// Static compaction with unload/reload cycles.
    Compaction,
}

impl Preparation {
    /// The preset's name for it.
    pub fn key(self) -> &'static str {
        match self {
            Preparation::Pluviation => "pluviation",
            Preparation::Compaction => "compaction",
        }
    }
}

/// A command from the console to the worker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    /// Pause or resume the physics.
    TogglePause,
    /// Run this many steps, while paused.
    Step(u64),
    /// Change the cyclic stress ratio by this much, at the next reversal
    /// (or when cycling starts).
    AdjustCsr(Real),
    /// Throw the sample away and prepare a new one.
    NewSample(Preparation),
    /// Consolidation by hand: apply the next load increment.
    NextIncrement,
    /// Start undrained cyclic shear as soon as the sample is consolidated.
    StartCycling,
    /// A new sample of the next material of the shape library.
    NextMaterial,
    /// Send the strongest contact forces with every snapshot, or stop.
    ForceChains(bool),
    /// Write the sample (SVG) and a resumable state to the save directory.
    Save,
    /// Stop the worker.
    Quit,
}
