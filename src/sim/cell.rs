//! The simulation's periodic cell: bringing grains back into the cell at a
//! neighbour build, the cell's stress and stiffness from this step's
//! contacts (Love–Weber, before the grains move), and the cell's own step
//! (deform, then the velocity gradient of the next step from its drive).

use super::*;
use crate::model::cell::image;

impl Simulation {
    /// The least width of a periodic cell for these disks: twice the
    /// largest grain's diameter plus the skin, so that no grain meets its
    /// own image and no pair meets through two images.
    pub(super) fn least_cell_width(&self) -> Real {
        let mut r_grain: Real = 0.0;
        for g in 0..self.grains.len() {
            for d in self.grains.disks(g) {
                r_grain = r_grain.max(self.disks.offset[d].norm() + self.disks.radius[d]);
            }
        }
        2.0 * (2.0 * r_grain + self.skin)
    }

    /// Sets the least width and the longest reach from the disks.
    pub(super) fn set_cell_limits(&mut self) {
        self.cell_min_width = self.least_cell_width();
        let r_max = self.disks.radius.iter().cloned().fold(0.0, Real::max);
        self.cell_reach = 2.0 * r_max + self.skin;
    }

    /// The error of a cell narrower than its grains need, if it is.
    pub(super) fn check_cell_width(&self) -> Result<(), SimError> {
        let Some(cell) = &self.cell else {
            return Ok(());
        };
        let (wx, wy) = cell.widths();
        let width = wx.min(wy);
        // `!(a >= b)` also catches a NaN or inverted cell.
        if !(width >= self.cell_min_width) || !(cell.area() > 0.0) {
            return Err(SimError::CellTooNarrow {
                step: self.step,
                width,
                needed: self.cell_min_width,
            });
        }
        Ok(())
    }

    /// How far a branch of the longest reach `2·r_max + skin` has been
    /// strained by the cell since the last build (m): `‖H·H₀⁻¹ − I‖_F`
    /// times the reach; 0 without a cell.
    pub(super) fn cell_displacement(&self) -> Real {
        let Some(cell) = &self.cell else {
            return 0.0;
        };
        let a = match self.cell_build_h.try_inverse() {
            Some(inv) => cell.h * inv - Mat2::identity(),
            None => return Real::INFINITY,
        };
        a.norm() * self.cell_reach
    }

    /// Brings every grain whose centre left the cell back in by a lattice
    /// vector, and places its disks (a neighbour build follows).
    pub(super) fn wrap_grains(&mut self) -> Result<(), SimError> {
        self.check_cell_width()?;
        let cell = self.cell.as_ref().expect("a periodic scene");
        let inv = cell.h.try_inverse().expect("a cell of positive area");
        for g in 0..self.grains.len() {
            let s = &mut self.grains.state[g];
            let (n, q) = cell.wrap(&inv, s.pos);
            if n == [0, 0] {
                continue;
            }
            s.pos = q;
            let s = *s;
            let (d0, d1) = (
                self.grains.disk_start[g] as usize,
                self.grains.disk_start[g + 1] as usize,
            );
            let l = cell.l;
            for d in d0..d1 {
                let kd = &mut self.disks.kin[d];
                if d1 - d0 == 1 {
                    kd.p = s.pos;
                } else {
                    place(kd, &s, self.disks.offset[d]);
                }
                // The mean-field velocity at the new place.
                if d1 - d0 == 1 {
                    kd.v = s.vel;
                }
                kd.v += l * s.pos;
            }
        }
        Ok(())
    }

    /// The cell's Love–Weber stress `σ = −(1/V) Σ_pairs l ⊗ f_a`, `l` the
    /// branch between the grains' centres through the pair's image, and
    /// its stiffness per axis `Σ k_n (l_i n_i)²/V`, from this step's
    /// forces at the positions they were computed at. One pass over the
    /// pairs in their order, so any thread count gives the same bits.
    pub(super) fn measure_cell(&mut self) {
        let Some(cell) = &self.cell else {
            return;
        };
        let h = cell.h;
        let (kin, states, grain_of) = (&self.disks.kin, &self.grains.state, &self.disks.grain);
        let kn = self.params.kn;
        let mut s = Mat2::zeros();
        let mut m = [0.0; 2];
        let mut contacts = 0u32;
        let c = &self.contacts;
        for (k, (p, f)) in c.pairs.iter().zip(&c.forces).enumerate() {
            if f.delta <= 0.0 {
                continue;
            }
            let (i, j) = (p.i as usize, p.j as usize);
            let shift = image(&h, c.images[k]);
            let l = states[grain_of[j] as usize].pos + shift - states[grain_of[i] as usize].pos;
            s += l * f.f.transpose();
            let branch = kin[j].p + shift - kin[i].p;
            let n = branch / branch.norm();
            m[0] += kn * (l.x * n.x).powi(2);
            m[1] += kn * (l.y * n.y).powi(2);
            contacts += 1;
        }
        let cell = self.cell.as_mut().expect("checked above");
        let v = cell.area() * self.params.thickness;
        cell.stress = -s / v;
        cell.modulus = [m[0] / v, m[1] / v];
        cell.contacts = contacts;
    }

    /// The cell's part of `apply_controllers`: the work of this step and
    /// the deformation by this step's `L`.
    pub(super) fn drive_cell(&mut self) -> Result<(), SimError> {
        let (dt, t) = (self.dt, self.params.thickness);
        let cell = self.cell.as_mut().expect("a periodic scene");
        self.guard.work += cell.work(t, dt);
        cell.deform(dt);
        self.check_cell_width()
    }

    /// Adds the mean-field velocity `L·x` of each grain's centre to its
    /// disks' (after they were placed from the grains' states).
    pub(super) fn add_mean_field(&mut self) {
        let Some(cell) = &self.cell else {
            return;
        };
        let l = cell.l;
        for (d, kd) in self.disks.kin.iter_mut().enumerate() {
            kd.v += l * self.grains.state[self.disks.grain[d] as usize].pos;
        }
    }
}
