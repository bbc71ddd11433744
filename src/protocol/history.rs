//! The history of a run (docs/physics.md §7): one row per recording interval and at
//! every stage change, with strains, stresses, pore pressure, void ratio,
//! coordination, unbalanced force, kinetic energy and time step; strains
//! since the stage began and since the run began.

use crate::math::Real;
use crate::measure;
use crate::sim::Simulation;
use serde::{Deserialize, Serialize};

/// What a row is measured against: the reference boxes, the consolidation
/// stress (0: none yet) and the interior window's inset from the walls (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Boxes strains are measured from.
    pub reference: Reference,
    /// Reference mean stress for `u` (Pa); 0 before consolidation.
    pub p0: Real,
    /// Inset of the interior window from every wall (m).
    pub interior_inset: Real,
}

/// The boxes `(width, height)` strains are measured from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// The box when the current stage began.
    pub stage: (Real, Real),
    /// The box when the run began (for a pluviated sample: when it was
    /// cropped, where the sample first has a box).
    pub run: (Real, Real),
}

/// One row of `history.csv`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct HistoryRow {
    /// Steps since the start of the run.
    pub step: u64,
    /// Simulated time since the start of the run (s).
    pub time: Real,
    /// Stage name.
    pub stage: String,
    /// Load cycle, in halves (0 before cycling).
    pub cycle: Real,
    /// Horizontal strain since the stage started, compression positive.
    pub eps_x: Real,
    /// Vertical strain since the stage started, compression positive.
    pub eps_y: Real,
    /// Shear strain `eps_y − eps_x`.
    pub gamma: Real,
    /// Mean stress on the left and right walls (Pa).
    pub sigma_x: Real,
    /// Mean stress on the bottom and top walls (Pa).
    pub sigma_y: Real,
    /// Mean effective stress `(σx+σy)/2` (Pa).
    pub p: Real,
    /// Deviator `(σy−σx)/2` (Pa).
    pub q: Real,
    /// Pore pressure `p0' − p'` (Pa); 0 before a reference p0' exists.
    pub u: Real,
    /// `u/p0'`.
    pub r_u: Real,
    /// Void ratio.
    #[serde(with = "crate::math::nan_as_null")]
    pub e: Real,
    /// Coordination number.
    pub z: Real,
    /// Unbalanced-force ratio.
    pub ubf: Real,
    /// Kinetic energy (J).
    pub ke: Real,
    /// Time step (s).
    pub dt: Real,
    /// Cyclic stress ratio in force (0 outside cyclic shear).
    pub csr: Real,
    /// Area (volumetric) strain since the stage started, compression positive.
    #[serde(default)]
    pub eps_v: Real,
    /// Horizontal strain since the run started.
    #[serde(default)]
    pub eps_x_total: Real,
    /// Vertical strain since the run started.
    #[serde(default)]
    pub eps_y_total: Real,
    /// Area strain since the run started.
    #[serde(default)]
    pub eps_v_total: Real,
    /// Mean stress of the grain–grain contacts alone (Pa): the pair virial.
    #[serde(default)]
    pub p_contacts: Real,
    /// Void ratio in the interior window (NaN without one).
    #[serde(default = "nan", with = "crate::math::nan_as_null")]
    pub e_interior: Real,
    /// Coordination number with rattlers removed.
    #[serde(default)]
    pub z_mechanical: Real,
    /// Fraction of contact points sliding.
    #[serde(default)]
    pub sliding_fraction: Real,
    /// Shear stress `τ_xy` of a periodic cell (Pa); 0 with walls.
    #[serde(default)]
    pub tau_xy: Real,
    /// Simple-shear strain `H_xy/H_yy` of a periodic cell; 0 with walls.
    #[serde(default)]
    pub gamma_xy: Real,
    /// Void ratio over the box on the grains' outline areas (what a scan
    /// counts); `e` unless the grains are inscribed clumps.
    #[serde(default = "nan", with = "crate::math::nan_as_null")]
    pub e_outline: Real,
    /// Void ratio in the interior window on the outline areas.
    #[serde(default = "nan", with = "crate::math::nan_as_null")]
    pub e_interior_outline: Real,
}

/// The CSV header, docs/physics.md §7 order.
pub const HEADER: &str = "step,time,stage,cycle,eps_x,eps_y,gamma,sigma_x,sigma_y,p,q,u,R_u,e,Z,unbalanced_force_ratio,kinetic_energy,dt,CSR,eps_v,eps_x_total,eps_y_total,eps_v_total,p_contacts,e_interior,Z_mechanical,sliding_fraction,tau_xy,gamma_xy,e_outline,e_interior_outline";

impl HistoryRow {
    /// Measures a row against `frame`.
    pub fn measure(
        sim: &Simulation,
        step: u64,
        time: Real,
        stage: &str,
        cycle: Real,
        frame: Frame,
    ) -> HistoryRow {
        let Frame {
            reference,
            p0,
            interior_inset,
        } = frame;
        let strains = |(w0, h0): (Real, Real), w: Real, h: Real| {
            (1.0 - w / w0, 1.0 - h / h0, 1.0 - (w * h) / (w0 * h0))
        };
        let ((sx, sy, txy), (ex, ey, ev), total) =
            match (measure::boundary_stresses(sim), measure::extent(sim)) {
                (Some(s), Some((w, h))) => (
                    s,
                    strains(reference.stage, w, h),
                    strains(reference.run, w, h),
                ),
                _ => ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
            };
        let (p, q) = (0.5 * (sx + sy), 0.5 * (sy - sx));
        let u = if p0 > 0.0 { p0 - p } else { 0.0 };
        let fabric = measure::fabric(sim);
        let [e_interior, e_interior_outline] = measure::interior::void_ratios(sim, interior_inset);
        HistoryRow {
            step,
            time,
            stage: stage.to_string(),
            cycle,
            eps_x: ex,
            eps_y: ey,
            gamma: ey - ex,
            sigma_x: sx,
            sigma_y: sy,
            p,
            q,
            u,
            r_u: if p0 > 0.0 { u / p0 } else { 0.0 },
            e: measure::void_ratio(sim).unwrap_or(Real::NAN),
            z: measure::coordination(sim).z,
            ubf: measure::unbalanced_force_ratio(sim),
            ke: sim.kinetic_energy(),
            dt: sim.dt(),
            csr: 0.0,
            eps_v: ev,
            eps_x_total: total.0,
            eps_y_total: total.1,
            eps_v_total: total.2,
            p_contacts: measure::pair_pressure(sim).unwrap_or(0.0),
            e_interior: e_interior.unwrap_or(Real::NAN),
            z_mechanical: fabric.z_mechanical,
            sliding_fraction: fabric.sliding_fraction,
            tau_xy: txy,
            gamma_xy: sim.cell().map_or(0.0, |c| c.shear()),
            e_outline: measure::void_ratio_outline(sim).unwrap_or(Real::NAN),
            e_interior_outline: e_interior_outline.unwrap_or(Real::NAN),
        }
    }

    /// The row as CSV.
    pub fn csv(&self) -> String {
        format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            self.step,
            self.time,
            self.stage,
            self.cycle,
            self.eps_x,
            self.eps_y,
            self.gamma,
            self.sigma_x,
            self.sigma_y,
            self.p,
            self.q,
            self.u,
            self.r_u,
            self.e,
            self.z,
            self.ubf,
            self.ke,
            self.dt,
            self.csr,
            self.eps_v,
            self.eps_x_total,
            self.eps_y_total,
            self.eps_v_total,
            self.p_contacts,
            self.e_interior,
            self.z_mechanical,
            self.sliding_fraction,
            self.tau_xy,
            self.gamma_xy,
            self.e_outline,
            self.e_interior_outline
        )
    }
}

impl HistoryRow {
    /// The first measure that must be finite and is not: its name and value.
    /// (`e` and `e_interior` are NaN by design without walls or a window.)
    pub fn non_finite(&self) -> Option<(&'static str, Real)> {
        [
            ("stress sigma_x", self.sigma_x),
            ("stress sigma_y", self.sigma_y),
            ("mean stress p'", self.p),
            ("deviator stress q", self.q),
            ("contact mean stress", self.p_contacts),
            ("unbalanced-force ratio", self.ubf),
            ("kinetic energy", self.ke),
            ("coordination number", self.z),
            ("time step", self.dt),
            ("shear strain", self.gamma),
            ("volumetric strain", self.eps_v),
            ("shear stress tau_xy", self.tau_xy),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite())
    }
}

fn nan() -> Real {
    Real::NAN
}
