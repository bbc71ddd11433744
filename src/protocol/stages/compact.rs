//! Static compaction (SPEC §5): servo to `p0`; while the void ratio is
//! above `target_e`, unload to `unload` and reload, at most `max_cycles`
//! times. The void ratio reached is reported as it is, above or below.
//!
//! Friction-controlled compaction (`mu_prep`, a documented deviation from
//! the paper, the standard DEM remedy when cycles alone cannot densify):
//! the same, with the friction coefficient lowered to `mu_prep`; then the
//! friction is restored and the sample re-equilibrated at `p0`.
//! `measure` says on which void ratio the target is stated.

use super::consolidate::servo_checks;
use super::{check, check_stress, Stage};
use crate::error::InputError;
use crate::math::Real;
use crate::protocol::events::RunEvent;
use crate::protocol::rig::{stage_err, Rig};
use crate::protocol::run::RunError;
use serde::{Deserialize, Serialize};

/// The compaction stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Compact {
    /// Stress (Pa), > 0. Default 40 kPa.
    pub p0: Real,
    /// Void ratio aimed at, (0, 2). Default 0.245 (paper).
    pub target_e: Real,
    /// Unloading stress (Pa), in (0, p0). Default 5 kPa.
    pub unload: Real,
    /// Most unload/reload cycles. Default 10.
    pub max_cycles: u32,
    /// As in `consolidate`. Default 0.01.
    pub tolerance: Real,
    /// As in `consolidate`. Default 1e-3.
    pub ubf: Real,
    /// As in `consolidate`. Default 0.02 m/s.
    pub max_speed: Real,
    /// Give up after this many steps. Default 20 000 000.
    pub max_steps: u64,
    /// Friction coefficient while compacting, [0, μ); none (default): the
    /// paper's compaction at the sample's friction.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mu_prep: Option<Real>,
    /// The void ratio `target_e` is stated on: `box` (default) or `interior`.
    pub measure: Measure,
}

/// Which void ratio a target is stated on.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// Over the whole box.
    #[default]
    Box,
    /// In the interior window.
    Interior,
}

impl Default for Compact {
    fn default() -> Self {
        let c = super::consolidate::Consolidate::default();
        Compact {
            p0: c.p0,
            target_e: 0.245,
            unload: 5e3,
            max_cycles: 10,
            tolerance: c.tolerance,
            ubf: c.ubf,
            max_speed: c.max_speed,
            max_steps: c.max_steps,
            mu_prep: None,
            measure: Measure::Box,
        }
    }
}

/// Where compaction is in its cycles.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CompactState {
    /// Stress servoed to now (Pa).
    pub target: Real,
    /// Unloading (true) or loading.
    pub unloading: bool,
    /// Unload/reload cycles done.
    pub cycles: u32,
    /// Friction-controlled: the sample's own friction, restored at the end.
    pub mu: Real,
    /// Friction-controlled: restored, re-equilibrating at p0.
    pub restored: bool,
}

impl Stage for Compact {
    type State = CompactState;
    const NAME: &'static str = "compact";

    fn validate(&self, at: &str) -> Result<(), InputError> {
        let f = |n: &str| format!("{at}.{n}");
        check_stress(&f("p0"), self.p0)?;
        check(
            &f("target_e"),
            self.target_e,
            self.target_e > 0.0 && self.target_e < 2.0,
            "must be in (0, 2)",
        )?;
        check(
            &f("unload"),
            self.unload,
            self.unload > 0.0 && self.unload < self.p0,
            "must be in (0, p0) (Pa)",
        )?;
        if let Some(m) = self.mu_prep {
            check(
                &f("mu_prep"),
                m,
                (0.0..10.0).contains(&m),
                "must be in [0, 10) (friction while compacting)",
            )?;
        }
        servo_checks(at, self.tolerance, self.ubf, self.max_speed, self.max_steps)
    }

    fn enter(&self, st: &mut CompactState, rig: &mut Rig) -> Result<(), RunError> {
        st.target = self.p0;
        st.mu = rig.sim.params().mu;
        if let Some(m) = self.mu_prep {
            rig.sim.set_friction(m);
        }
        rig.set_servo(self.p0, self.max_speed);
        Ok(())
    }

    fn check(&self, st: &mut CompactState, rig: &mut Rig) -> Result<bool, RunError> {
        if rig.at_equilibrium(st.target, self.tolerance, self.ubf) {
            if st.unloading {
                st.unloading = false;
                st.target = self.p0;
                rig.set_servo(self.p0, self.max_speed);
            } else if st.restored {
                rig.d.p0 = self.p0;
                return Ok(true);
            } else {
                let e = match self.measure {
                    Measure::Box => rig.void_ratio(),
                    Measure::Interior => rig.interior_void_ratio(),
                };
                rig.event(RunEvent::CompactionCycle {
                    step: rig.total_steps(),
                    stress: self.p0,
                    cycles: st.cycles,
                    e,
                });
                rig.record(Self::NAME);
                if e <= self.target_e || st.cycles >= self.max_cycles {
                    if self.mu_prep.is_none() {
                        rig.d.p0 = self.p0;
                        return Ok(true);
                    }
                    // Friction back, then equilibrium again at p0.
                    st.restored = true;
                    rig.sim.set_friction(st.mu);
                    rig.event(RunEvent::FrictionRestored {
                        step: rig.total_steps(),
                        mu: st.mu,
                        e,
                    });
                } else {
                    st.cycles += 1;
                    st.unloading = true;
                    st.target = self.unload;
                    rig.set_servo(self.unload, self.max_speed);
                }
            }
        }
        if rig.d.stage_steps >= self.max_steps {
            return Err(stage_err(
                Self::NAME,
                rig.not_reached(st.target, self.max_steps),
            ));
        }
        Ok(false)
    }

    fn describe(&self, st: Option<&CompactState>, _rig: &Rig) -> String {
        let how = match self.mu_prep {
            Some(m) if st.is_some_and(|s| s.restored) => {
                format!("friction restored after compaction at mu = {m}, re-equilibrating; ")
            }
            Some(m) => format!("friction-controlled (mu = {m}) "),
            None => String::new(),
        };
        format!(
            "{how}static compaction at {:.0} kPa, unload/reload towards e = {}{} ({} of {} cycles)",
            self.p0 / 1e3,
            self.target_e,
            if self.measure == Measure::Interior {
                " (interior)"
            } else {
                ""
            },
            st.map_or(0, |s| s.cycles),
            self.max_cycles
        )
    }

    fn progress(&self, st: &CompactState, _rig: &Rig) -> f64 {
        st.cycles as f64 / (self.max_cycles as f64 + 1.0)
    }
}
