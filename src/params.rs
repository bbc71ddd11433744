//! Every tunable of the engine in one `Copy` struct. Each field states its
//! default (docs/physics.md §1), its SI unit, and what goes wrong when it is too big or
//! too small. Parameters are validated once, when a simulation is built.

use crate::error::InputError;
use crate::math::{Real, Vec2};

/// How the mass, centroid and polar inertia of a clump are computed.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum MassModel {
    /// `m = rho·t·A_union`, centroid and inertia of the union of the member
    /// disks (overlaps counted once). Exact to round-off.
    #[default]
    Exact,
    /// The paper's Eq. 1: every disk gets `rho_d = rho·A_p/ΣA_d`; mass,
    /// centroid and inertia are summed over disks, overlaps counted twice.
    /// Preserves mass, not the centroid or the inertia.
    Paper,
}

/// Optional viscous damping of the normal contact force.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NormalDamping {
    /// No viscous damping (default).
    #[default]
    None,
    /// Fraction of critical damping `beta` in [0, 1): the dashpot is
    /// `c = 2·beta·sqrt(m_eff·k)`; restitution `exp(−beta·π/sqrt(1−beta²))`.
    Beta(Real),
    /// The LAMMPS convention: `c = m_eff·gamma_n` (1/s).
    GammaN(Real),
}

/// The force local damping scales with.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum LocalDampingOn {
    /// The unbalanced force, gravity included (Cundall's; PFC's and
    /// YADE's): a grain falling freely is braked too.
    #[default]
    Total,
    /// The unbalanced force, but never more than the contact forces:
    /// `α·min(|F|, |F_contact|)` per component. A grain in flight falls
    /// freely; one at rest is left at rest, as with `total`.
    Contacts,
}

impl LocalDampingOn {
    fn is_total(&self) -> bool {
        *self == LocalDampingOn::Total
    }
}

fn is_false(b: &bool) -> bool {
    !*b
}

impl NormalDamping {
    /// The dashpot coefficient (N·s/m) of a contact of stiffness `k` between
    /// bodies of effective mass `m_eff`.
    pub fn coefficient(self, m_eff: Real, k: Real) -> Real {
        match self {
            NormalDamping::None => 0.0,
            NormalDamping::Beta(b) => 2.0 * b * (m_eff * k).sqrt(),
            NormalDamping::GammaN(g) => m_eff * g,
        }
    }

    /// The fraction of critical damping of a body of mass `m` on a contact
    /// of stiffness `k` (what `beta` is for every contact; for `gamma_n`
    /// it depends on the mass).
    pub fn fraction(self, m: Real, k: Real) -> Real {
        match self {
            NormalDamping::None => 0.0,
            NormalDamping::Beta(b) => b,
            NormalDamping::GammaN(g) => 0.5 * g * (m / k).sqrt(),
        }
    }

    /// How much the dashpot shortens the leapfrog's stable step of a
    /// body of mass `m` on a contact of stiffness `k`, in (0, 1]: the
    /// damped oscillator `x″ + 2βω·x′ + ω²x = 0`, its damping taken at the
    /// half step as the integrator does, is stable for
    /// `ω·dt ≤ 2(sqrt(1 + β²) − β)`, against 2 undamped. Exactly 1
    /// without a dashpot.
    pub fn step_scale(self, m: Real, k: Real) -> Real {
        if self == NormalDamping::None {
            return 1.0;
        }
        leapfrog_scale(self.fraction(m, k))
    }
}

/// The leapfrog's stable step of a damped oscillator of damping ratio
/// `zeta` against the undamped one's: `sqrt(1 + ζ²) − ζ`, so
/// `ω·dt ≤ 2(sqrt(1 + ζ²) − ζ)`; exactly 1 at ζ = 0.
pub fn leapfrog_scale(zeta: Real) -> Real {
    if zeta == 0.0 {
        return 1.0;
    }
    (1.0 + zeta * zeta).sqrt() - zeta
}

/// How the time step is chosen.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeStep {
    /// `dt = factor · min tc`, refreshed every `Params::dt_refresh` steps.
    /// `factor` default 0.8 (paper); above ~2 leapfrog is unstable.
    Auto {
        /// Safety factor on the critical step.
        factor: Real,
        /// Which critical-step bound.
        mode: DtMode,
    },
    /// A fixed step (s), e.g. to reproduce another code's run.
    Fixed(Real),
}

/// Which bound on the critical time step (docs/physics.md §1).
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum DtMode {
    /// Per clump: `tc = min(sqrt(m/K_t), sqrt(I/K_r))` (the paper's fix).
    #[default]
    Clump,
    /// Per disk, the paper's over-conservative Eq. 2: scaled disk mass
    /// against the disk's own contact stiffness.
    Disk,
}

/// All engine parameters. `Params::default()` gives docs/physics.md §1.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Params {
    /// Grain density (kg/m³). Default 2650 (quartz).
    pub density: Real,
    /// Out-of-plane thickness (m). Default 1. Masses and stresses scale with it.
    pub thickness: Real,
    /// Normal contact stiffness between grains (N/m). Default 1e8. Stiffer
    /// means smaller overlaps but a smaller time step (dt ∝ 1/sqrt(k_n)).
    pub kn: Real,
    /// Tangential (shear) stiffness (N/m). Default 0.5·k_n.
    pub ks: Real,
    /// Coulomb friction coefficient between grains. Default 0.25 (14°). Zero
    /// gives frictionless grains; large values make contacts stick.
    pub mu: Real,
    /// Viscous normal damping of grain contacts and wall contacts. Default none.
    pub damping: NormalDamping,
    /// Clip the damped normal force at zero so a separating contact never
    /// pulls (LAMMPS's `limit_damping`). Default false: the textbook
    /// dashpot, as LAMMPS's `gran/hooke` without the keyword.
    #[serde(default, skip_serializing_if = "is_false")]
    pub damping_limit: bool,
    /// Normal stiffness of the walls (N/m). Default 0.1·k_n (paper). Walls are
    /// frictionless.
    pub k_wall: Real,
    /// Local non-viscous (Cundall) damping `alpha` in [0, 1). Default 0.7 for
    /// quasi-static work; 0 for dynamics. Near 1 the grains barely move.
    pub local_damping: Real,
    /// Which force local damping scales with. Default `total` (Cundall's
    /// unbalanced force, gravity included: a falling grain is braked).
    #[serde(default, skip_serializing_if = "LocalDampingOn::is_total")]
    pub local_damping_on: LocalDampingOn,
    /// Gravity (m/s²). Default zero: only stages that need it switch it on.
    pub gravity: Vec2,
    /// Clump mass model. Default `Exact`.
    pub mass_model: MassModel,
    /// Time-step rule. Default `Auto { factor: 0.8, mode: Clump }`.
    pub dt: TimeStep,
    /// Steps between refreshes of an automatic time step (it is also
    /// refreshed at every neighbour-list rebuild). Default 100.
    pub dt_refresh: u32,
    /// Verlet skin as a fraction of the mean disk diameter. Default 0.1. A
    /// larger skin rebuilds less often but keeps more candidate pairs.
    pub skin_factor: Real,
    /// Worker threads for force evaluation. Default 1. Results are
    /// bit-identical for any count.
    pub threads: usize,
    /// Steps between energy-balance checks for instability. Default 50.
    pub energy_check: u32,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            density: 2650.0,
            thickness: 1.0,
            kn: 1e8,
            ks: 0.5e8,
            mu: 0.25,
            damping: NormalDamping::None,
            damping_limit: false,
            k_wall: 1e7,
            local_damping: 0.7,
            local_damping_on: LocalDampingOn::Total,
            gravity: Vec2::zeros(),
            mass_model: MassModel::Exact,
            dt: TimeStep::Auto {
                factor: 0.8,
                mode: DtMode::Clump,
            },
            dt_refresh: 100,
            skin_factor: 0.1,
            threads: 1,
            energy_check: 50,
        }
    }
}

fn positive(field: &str, v: Real, unit: &str) -> Result<(), InputError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(InputError::range(
            field,
            v,
            &format!("must be finite and > 0 ({unit})"),
        ))
    }
}

fn within(field: &str, v: Real, lo: Real, hi: Real, what: &str) -> Result<(), InputError> {
    if v.is_finite() && v >= lo && v < hi {
        Ok(())
    } else {
        Err(InputError::range(
            field,
            v,
            &format!("must be in [{lo}, {hi}) {what}"),
        ))
    }
}

impl Params {
    /// Checks every field against its allowed range.
    pub fn validate(&self) -> Result<(), InputError> {
        positive("density", self.density, "kg/m^3")?;
        positive("thickness", self.thickness, "m")?;
        positive("kn", self.kn, "N/m")?;
        within("ks", self.ks, 0.0, Real::INFINITY, "(N/m)")?;
        within("mu", self.mu, 0.0, Real::INFINITY, "(friction coefficient)")?;
        positive("k_wall", self.k_wall, "N/m")?;
        within("local_damping", self.local_damping, 0.0, 1.0, "(fraction)")?;
        if !(self.gravity.x.is_finite() && self.gravity.y.is_finite()) {
            return Err(InputError::range(
                "gravity",
                format!("{:?}", self.gravity),
                "must be finite (m/s^2)",
            ));
        }
        match self.damping {
            NormalDamping::None => {}
            NormalDamping::Beta(b) => {
                within("damping.beta", b, 0.0, 1.0, "(fraction of critical)")?
            }
            NormalDamping::GammaN(g) => within("damping.gamma_n", g, 0.0, Real::INFINITY, "(1/s)")?,
        }
        match self.dt {
            TimeStep::Auto { factor, .. } => {
                // Above about 1.4 the leapfrog goes unstable; up to 4 is
                // allowed so that the instability can be shown.
                if !(factor.is_finite() && factor > 0.0 && factor <= 4.0) {
                    return Err(InputError::range(
                        "dt.factor",
                        factor,
                        "must be in (0, 4] (fraction of the critical step)",
                    ));
                }
            }
            TimeStep::Fixed(dt) => positive("dt.fixed", dt, "s")?,
        }
        if self.dt_refresh == 0 {
            return Err(InputError::range("dt_refresh", 0, "must be >= 1 (steps)"));
        }
        if self.energy_check == 0 {
            return Err(InputError::range("energy_check", 0, "must be >= 1 (steps)"));
        }
        positive(
            "skin_factor",
            self.skin_factor,
            "fraction of the mean disk diameter",
        )?;
        if self.threads == 0 || self.threads > 1024 {
            return Err(InputError::range(
                "threads",
                self.threads,
                "must be in 1..=1024",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The damped leapfrog `v' = v + dt(−ω²x − 2βω v)`, `x' = x + dt v'`
    /// stays bounded just below `step_scale`'s bound and grows just above.
    #[test]
    fn the_damped_step_bound_is_the_leapfrogs() {
        assert_eq!(NormalDamping::None.step_scale(1.0, 1.0), 1.0);
        assert_eq!(NormalDamping::Beta(0.0).step_scale(1.0, 1.0), 1.0);
        let grows = |beta: Real, h: Real| {
            let (mut x, mut v) = (1.0, 0.0);
            for _ in 0..20_000 {
                v += -h * x - 2.0 * beta * h * v;
                x += h * v;
                if x.abs() + v.abs() > 1e10 {
                    return true;
                }
            }
            x.abs() + v.abs() > 1.0
        };
        for beta in [0.1, 0.3, 0.5, 0.7, 0.9, 0.99] {
            let h = 2.0 * NormalDamping::Beta(beta).step_scale(1.0, 1.0);
            assert!(!grows(beta, 0.99 * h), "beta {beta}: unstable below {h}");
            assert!(grows(beta, 1.01 * h), "beta {beta}: stable above {h}");
        }
        let h07 = 2.0 * NormalDamping::Beta(0.7).step_scale(1.0, 1.0);
        assert!((h07 - 1.0413).abs() < 1e-4, "{h07}");
        // gamma_n: the fraction of a body of mass m on stiffness k.
        let g = NormalDamping::GammaN(2.0);
        assert!((g.fraction(4.0, 1.0) - 2.0).abs() < 1e-15);
    }
}
