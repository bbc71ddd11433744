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

/// The pace ladder: simulated seconds per wall-clock second (the real-time
/// factor) the worker keeps to, from full speed (`None`) down to a few
/// steps a second at a typical time step of 3e-7 s.
pub const PACES: [Option<Real>; 8] = [
    None,
    Some(1e-3),
    Some(3e-4),
    Some(1e-4),
    Some(3e-5),
    Some(1e-5),
    Some(3e-6),
    Some(1e-6),
];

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
    /// Slower (−1) or faster (+1) along the pace ladder ([`PACES`]).
    Pace(i8),
    /// Run (at full speed) to the next load reversal, then pause.
    RunToReversal,
    /// Run (at full speed) to the end of the current stage, then pause.
    RunToStageEnd,
    /// Stop the worker.
    Quit,
}
