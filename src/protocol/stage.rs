//! The stages and their parameters (SPEC §5). Every parameter has a
//! default; `validate` says the allowed range.

use crate::error::InputError;
use crate::math::Real;
use serde::{Deserialize, Serialize};

/// One stage of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum StageSpec {
    /// Dry pluviation: grains fall under gravity and settle; those whose
    /// centre is above `height` are removed and the top wall is placed.
    Pluviate {
        /// Sample height kept (m).
        height: Real,
        /// Local damping while falling (quasi-static 0.7 would brake the fall to 0.3 g).
        damping: Real,
        /// Settled when the unbalanced-force ratio is below this.
        ubf: Real,
        /// Give up after this many steps.
        max_steps: u64,
    },
    /// Grains grow from `from` of their size to full size in `steps` equal
    /// steps, relaxing each (circles to a set void ratio; relaxing the
    /// overlaps of a shape conversion).
    Grow {
        /// Starting scale, (0, 1].
        from: Real,
        /// Growth steps.
        steps: u32,
        /// Relaxation steps per growth step.
        relax_steps: u64,
    },
    /// Shape conversion (SPEC §4): every circle becomes a random grain of
    /// the run's material with the same area and centre, randomly rotated.
    /// A following `grow` stage relaxes the overlaps this creates.
    Convert,
    /// Fixed walls, relax to equilibrium.
    Relax {
        /// Done when the unbalanced-force ratio is below this.
        ubf: Real,
        /// Stop after this many steps even if not there.
        max_steps: u64,
    },
    /// Servo-controlled isotropic consolidation to `p0`, in `increment`
    /// steps (0: at once), each held to equilibrium.
    Consolidate {
        /// Target stress (Pa).
        p0: Real,
        /// Load increment (Pa); 0 for one step.
        increment: Real,
        /// Both wall stresses within this fraction of the target.
        tolerance: Real,
        /// And the unbalanced-force ratio below this.
        ubf: Real,
        /// Largest wall speed (m/s).
        max_speed: Real,
        /// Give up after this many steps.
        max_steps: u64,
    },
    /// Static compaction: consolidate to `p0`; while the void ratio is above
    /// `target_e`, unload to `unload` and reload, at most `max_cycles` times.
    Compact {
        /// Stress (Pa).
        p0: Real,
        /// Void ratio aimed at.
        target_e: Real,
        /// Unloading stress (Pa).
        unload: Real,
        /// Most unload/reload cycles.
        max_cycles: u32,
        /// As in `consolidate`.
        tolerance: Real,
        /// As in `consolidate`.
        ubf: Real,
        /// As in `consolidate`.
        max_speed: Real,
        /// Give up after this many steps.
        max_steps: u64,
    },
    /// Undrained cyclic pure shear (SPEC §6): constant volume, the top and
    /// bottom walls in, the sides out (and back), stress-controlled to
    /// `±csr·p0'`, until liquefaction (`R_u ≥ ru_limit` or
    /// `|γ| > strain_limit`) or `max_cycles`.
    Cyclic {
        /// Cyclic stress ratio `τ_cyc/p0'`.
        csr: Real,
        /// Most load cycles. Default 50.
        #[serde(default = "default_max_cycles")]
        max_cycles: Real,
        /// Pore-pressure ratio at liquefaction. Default 0.9 (paper).
        #[serde(default = "default_ru")]
        ru_limit: Real,
        /// Shear strain at liquefaction. Default 0.15 (paper).
        #[serde(default = "default_strain")]
        strain_limit: Real,
        /// Largest inertial number `γ̇·d50·sqrt(ρ/p')`. Default 1e-3.
        #[serde(default = "default_inertial")]
        inertial: Real,
        /// Slowest speed near the peak, as a fraction of the fastest. Default 0.05.
        #[serde(default = "default_min_speed")]
        min_speed: Real,
    },
    /// Walls at set strain rates (compression positive, 1/s) until the
    /// larger strain reaches `strain`.
    Strain {
        /// Horizontal strain rate (1/s).
        rate_x: Real,
        /// Vertical strain rate (1/s).
        rate_y: Real,
        /// Final strain.
        strain: Real,
    },
}

fn default_max_cycles() -> Real {
    50.0
}
fn default_ru() -> Real {
    0.9
}
fn default_strain() -> Real {
    0.15
}
fn default_inertial() -> Real {
    1e-3
}
fn default_min_speed() -> Real {
    0.05
}

/// The equilibrium and servo parameters shared by consolidate and compact.
fn servo_checks(
    at: &str,
    tolerance: Real,
    ubf: Real,
    max_speed: Real,
    max_steps: u64,
) -> Result<(), InputError> {
    let f = |n: &str| format!("{at}.{n}");
    check(
        &f("tolerance"),
        tolerance,
        tolerance > 0.0 && tolerance < 0.5,
        "must be in (0, 0.5)",
    )?;
    check(&f("ubf"), ubf, ubf > 0.0 && ubf < 1.0, "must be in (0, 1)")?;
    check(
        &f("max_speed"),
        max_speed,
        max_speed > 0.0,
        "must be finite and > 0 (m/s)",
    )?;
    if max_steps == 0 {
        return Err(InputError::range(
            &f("max_steps"),
            0,
            "must be >= 1 (steps)",
        ));
    }
    Ok(())
}

fn check(field: &str, v: Real, ok: bool, allowed: &str) -> Result<(), InputError> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(InputError::range(field, v, allowed))
    }
}

impl StageSpec {
    /// The stage's name in the history.
    pub fn name(&self) -> &'static str {
        match self {
            StageSpec::Pluviate { .. } => "pluviate",
            StageSpec::Grow { .. } => "grow",
            StageSpec::Convert => "convert",
            StageSpec::Relax { .. } => "relax",
            StageSpec::Consolidate { .. } => "consolidate",
            StageSpec::Compact { .. } => "compact",
            StageSpec::Strain { .. } => "strain",
            StageSpec::Cyclic { .. } => "cyclic",
        }
    }

    /// Checks every parameter; `at` names the stage in messages.
    pub fn validate(&self, at: &str) -> Result<(), InputError> {
        let f = |n: &str| format!("{at}.{n}");
        let steps = |n: &str, v: u64| {
            if v == 0 {
                Err(InputError::range(&f(n), v, "must be >= 1 (steps)"))
            } else {
                Ok(())
            }
        };
        match *self {
            StageSpec::Pluviate {
                height,
                damping,
                ubf,
                max_steps,
            } => {
                check(
                    &f("height"),
                    height,
                    height > 0.0,
                    "must be finite and > 0 (m)",
                )?;
                check(
                    &f("damping"),
                    damping,
                    (0.0..1.0).contains(&damping),
                    "must be in [0, 1)",
                )?;
                check(&f("ubf"), ubf, ubf > 0.0 && ubf < 1.0, "must be in (0, 1)")?;
                steps("max_steps", max_steps)
            }
            StageSpec::Grow {
                from,
                steps: s,
                relax_steps,
            } => {
                check(
                    &f("from"),
                    from,
                    from > 0.0 && from <= 1.0,
                    "must be in (0, 1]",
                )?;
                if s == 0 {
                    return Err(InputError::range(&f("steps"), s, "must be >= 1"));
                }
                steps("relax_steps", relax_steps)
            }
            StageSpec::Convert => Ok(()),
            StageSpec::Relax { ubf, max_steps } => {
                check(&f("ubf"), ubf, ubf > 0.0 && ubf < 1.0, "must be in (0, 1)")?;
                steps("max_steps", max_steps)
            }
            StageSpec::Consolidate {
                p0,
                increment,
                tolerance,
                ubf,
                max_speed,
                max_steps,
            } => {
                check(&f("p0"), p0, p0 > 0.0, "must be finite and > 0 (Pa)")?;
                check(
                    &f("increment"),
                    increment,
                    (0.0..=p0).contains(&increment),
                    "must be in [0, p0] (Pa)",
                )?;
                servo_checks(at, tolerance, ubf, max_speed, max_steps)
            }
            StageSpec::Compact {
                p0,
                target_e,
                unload,
                tolerance,
                ubf,
                max_speed,
                max_steps,
                ..
            } => {
                check(&f("p0"), p0, p0 > 0.0, "must be finite and > 0 (Pa)")?;
                check(
                    &f("target_e"),
                    target_e,
                    target_e > 0.0 && target_e < 2.0,
                    "must be in (0, 2)",
                )?;
                check(
                    &f("unload"),
                    unload,
                    unload > 0.0 && unload < p0,
                    "must be in (0, p0) (Pa)",
                )?;
                servo_checks(at, tolerance, ubf, max_speed, max_steps)
            }
            StageSpec::Cyclic {
                csr,
                max_cycles,
                ru_limit,
                strain_limit,
                inertial,
                min_speed,
            } => {
                check(&f("csr"), csr, csr > 0.0 && csr <= 2.0, "must be in (0, 2]")?;
                check(
                    &f("max_cycles"),
                    max_cycles,
                    (0.5..=1e5).contains(&max_cycles),
                    "must be in [0.5, 1e5] (cycles)",
                )?;
                check(
                    &f("ru_limit"),
                    ru_limit,
                    ru_limit > 0.0 && ru_limit <= 1.0,
                    "must be in (0, 1]",
                )?;
                check(
                    &f("strain_limit"),
                    strain_limit,
                    strain_limit > 0.0 && strain_limit < 1.0,
                    "must be in (0, 1)",
                )?;
                check(
                    &f("inertial"),
                    inertial,
                    inertial > 0.0 && inertial <= 0.1,
                    "must be in (0, 0.1]",
                )?;
                check(
                    &f("min_speed"),
                    min_speed,
                    min_speed > 0.0 && min_speed <= 1.0,
                    "must be in (0, 1]",
                )
            }
            StageSpec::Strain {
                rate_x,
                rate_y,
                strain,
            } => {
                check(
                    &f("rate_x"),
                    rate_x,
                    rate_x.abs() < 1e3,
                    "must be finite, |rate| < 1000 (1/s)",
                )?;
                check(
                    &f("rate_y"),
                    rate_y,
                    rate_y.abs() < 1e3,
                    "must be finite, |rate| < 1000 (1/s)",
                )?;
                check(
                    &f("strain"),
                    strain,
                    strain > 0.0 && strain < 0.5,
                    "must be in (0, 0.5)",
                )?;
                if rate_x == 0.0 && rate_y == 0.0 {
                    return Err(InputError::range(
                        &f("rate_x"),
                        0,
                        "rate_x and rate_y cannot both be 0",
                    ));
                }
                Ok(())
            }
        }
    }
}
