//! What a run reports as it goes: typed [`RunEvent`]s and the liquefaction
//! [`Criterion`]. Events are rendered to text here and nowhere else; the
//! console and the logs match on the enum, never on the words.

use crate::math::Real;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Which liquefaction criterion ended a cyclic test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Criterion {
    /// The pore-pressure ratio reached its limit (`R_u ≥ ru_limit`).
    #[serde(rename = "R_u")]
    PorePressure,
    /// The shear strain passed its limit (`|γ| > strain_limit`).
    #[serde(rename = "strain")]
    Strain,
    /// Neither, within the cycle limit: no liquefaction.
    #[serde(rename = "none")]
    NotLiquefied,
}

impl Criterion {
    /// The name used in summaries and `csr_n.csv`: `R_u`, `strain`, `none`.
    pub fn name(self) -> &'static str {
        match self {
            Criterion::PorePressure => "R_u",
            Criterion::Strain => "strain",
            Criterion::NotLiquefied => "none",
        }
    }

    /// Whether the sample liquefied.
    pub fn liquefied(self) -> bool {
        self != Criterion::NotLiquefied
    }
}

impl fmt::Display for Criterion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Something that happened in a run, at a step since the run's start.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum RunEvent {
    /// A stage began (`index` counts from 1).
    StageBegan {
        /// Step.
        step: u64,
        /// Stage number, from 1.
        index: usize,
        /// Stage name.
        stage: String,
    },
    /// A stage reached its end condition.
    StageDone {
        /// Step.
        step: u64,
        /// Stage number, from 1.
        index: usize,
        /// Stage name.
        stage: String,
    },
    /// Pluviation settled and was cropped.
    Settled {
        /// Step.
        step: u64,
        /// Grains kept.
        kept: usize,
        /// Grains before cropping.
        of: usize,
        /// Crop height (m).
        height: Real,
        /// Top wall (m).
        top: Real,
    },
    /// A consolidation increment was reached at equilibrium.
    IncrementReached {
        /// Step.
        step: u64,
        /// Its stress (Pa).
        target: Real,
        /// Void ratio there.
        e: Real,
    },
    /// Static compaction was back at its stress after some unload/reload cycles.
    CompactionCycle {
        /// Step.
        step: u64,
        /// Stress (Pa).
        stress: Real,
        /// Unload/reload cycles so far.
        cycles: u32,
        /// Void ratio there.
        e: Real,
    },
    /// Compaction done at p0: the void ratio reached and whether it is
    /// within the tolerance of the target.
    Compacted {
        /// Step.
        step: u64,
        /// Void ratio on the compaction's measure.
        e: Real,
        /// The target.
        target_e: Real,
        /// Within `TARGET_TOLERANCE`.
        reached: bool,
    },
    /// Friction ladder: the friction was lowered one rung.
    FrictionLowered {
        /// Step.
        step: u64,
        /// The friction coefficient now.
        mu: Real,
        /// Void ratio (on the compaction's measure) that was still above
        /// the target.
        e: Real,
    },
    /// Friction-controlled compaction done: the sample's friction is back.
    FrictionRestored {
        /// Step.
        step: u64,
        /// The friction coefficient restored.
        mu: Real,
        /// Void ratio (on the compaction's measure) when it was restored.
        e: Real,
    },
    /// Cyclic shear reversed at a peak.
    Reversal {
        /// Step.
        step: u64,
        /// Reversals so far (half cycles).
        half_cycles: u32,
        /// Pore-pressure ratio at the reversal.
        r_u: Real,
        /// Shear strain at the reversal.
        gamma: Real,
    },
    /// A CSR change was asked for; it applies at the next reversal.
    CsrPending {
        /// Step.
        step: u64,
        /// The new CSR.
        csr: Real,
    },
    /// A pending CSR change took effect at a reversal.
    CsrApplied {
        /// Step.
        step: u64,
        /// CSR before.
        from: Real,
        /// CSR after.
        to: Real,
        /// The reversal it applied at.
        reversal: u32,
    },
    /// The cyclic test ended, by a criterion or the cycle limit.
    Liquefied {
        /// Step.
        step: u64,
        /// What ended it.
        criterion: Criterion,
        /// Load cycles run, in halves.
        cycles: Real,
        /// CSR in force.
        csr: Real,
    },
    /// The run stopped with an error.
    Failed {
        /// Step.
        step: u64,
        /// The error.
        message: String,
    },
}

impl RunEvent {
    /// Whether the event belongs in `summary.json`'s list: reversals and
    /// pending CSR changes are live notices (each reversal has its history
    /// row).
    pub fn in_summary(&self) -> bool {
        !matches!(
            self,
            RunEvent::Reversal { .. } | RunEvent::CsrPending { .. }
        )
    }
}

impl fmt::Display for RunEvent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunEvent::StageBegan { step, index, stage } => {
                write!(f, "step {step}: stage {index} ({stage}) begins")
            }
            RunEvent::StageDone { step, index, stage } => {
                write!(f, "step {step}: stage {index} ({stage}) done")
            }
            RunEvent::Settled {
                step,
                kept,
                of,
                height,
                top,
            } => write!(
                f,
                "step {step}: settled; kept {kept} of {of} grains below {:.3} mm; top wall at {:.3} mm",
                height * 1e3,
                top * 1e3
            ),
            RunEvent::IncrementReached { step, target, e } => {
                write!(f, "step {step}: increment to {target:.0} Pa reached, e = {e:.4}")
            }
            RunEvent::CompactionCycle {
                step,
                stress,
                cycles,
                e,
            } => write!(
                f,
                "step {step}: at {stress:.0} Pa after {cycles} unload/reload cycles, e = {e:.4}"
            ),
            RunEvent::Compacted {
                step,
                e,
                target_e,
                reached,
            } => write!(
                f,
                "step {step}: compacted to e = {e:.4}; target {target_e} ± {} {}",
                crate::protocol::stages::compact::TARGET_TOLERANCE,
                match (reached, e > target_e) {
                    (true, _) => "reached",
                    (false, true) => "not reached (looser)",
                    (false, false) => "not reached (denser)",
                }
            ),
            RunEvent::FrictionLowered { step, mu, e } => write!(
                f,
                "step {step}: e = {e:.4} above the target; friction lowered to mu = {mu:.4}"
            ),
            RunEvent::FrictionRestored { step, mu, e } => write!(
                f,
                "step {step}: friction restored to mu = {mu} at e = {e:.4}; re-equilibrating"
            ),
            RunEvent::Reversal {
                step,
                half_cycles,
                r_u,
                gamma,
            } => write!(
                f,
                "step {step}: reversal {half_cycles}: N = {:.1}, R_u = {r_u:.3}, gamma = {:.2} %",
                *half_cycles as Real / 2.0,
                gamma * 100.0
            ),
            RunEvent::CsrPending { step, csr } => write!(
                f,
                "step {step}: CSR {csr:.3} pending: applies at the next reversal"
            ),
            RunEvent::CsrApplied {
                step,
                from,
                to,
                reversal,
            } => write!(f, "step {step}: CSR {from:.3} -> {to:.3} at reversal {reversal}"),
            RunEvent::Liquefied {
                step,
                criterion: Criterion::NotLiquefied,
                cycles,
                csr,
            } => write!(
                f,
                "step {step}: no liquefaction in {cycles} cycles at CSR {csr:.3}"
            ),
            RunEvent::Liquefied {
                step,
                criterion,
                cycles,
                csr,
            } => write!(
                f,
                "step {step}: liquefied by {criterion} after N = {cycles:.2} cycles at CSR {csr:.3}"
            ),
            RunEvent::Failed { step, message } => write!(f, "step {step}: run stopped: {message}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_render_as_the_logs_have_always_read() {
        let e = RunEvent::Liquefied {
            step: 7,
            criterion: Criterion::PorePressure,
            cycles: 2.5,
            csr: 0.16,
        };
        assert_eq!(
            e.to_string(),
            "step 7: liquefied by R_u after N = 2.50 cycles at CSR 0.160"
        );
        let e = RunEvent::CsrApplied {
            step: 3,
            from: 0.05,
            to: 0.08,
            reversal: 2,
        };
        assert_eq!(e.to_string(), "step 3: CSR 0.050 -> 0.080 at reversal 2");
        assert!(!RunEvent::CsrPending { step: 1, csr: 0.1 }.in_summary());
    }

    #[test]
    fn criteria_serialise_by_their_summary_names() {
        let s = serde_json::to_string(&Criterion::PorePressure).unwrap();
        assert_eq!(s, "\"R_u\"");
        let c: Criterion = serde_json::from_str("\"none\"").unwrap();
        assert_eq!(c, Criterion::NotLiquefied);
    }
}
