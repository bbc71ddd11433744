//! The periodic cell: a parallelogram spanned by the columns `a1, a2` of
//! the cell matrix `H`, with its corner at the origin, tiling the plane.
//! It deforms by a velocity gradient `L` (`H ← (I + L·dt)·H` each step)
//! and the grains move affinely with it (YADE's `Cell`, PFC's periodic
//! space): a grain's velocity is the fluctuation about the mean field
//! `L·x`. How each strain component is driven — fixed, at a set rate, by
//! a stress servo, or keeping the area — and the cell's stress of the last
//! step (Love–Weber, over the cell's area).
//!
//! Strain rates are *compression-positive*, like wall speeds: a positive
//! rate shortens the cell along that axis (`L_ii = −rate`).

use crate::error::InputError;
use crate::math::{Mat2, Real, Vec2};

/// A stress servo on one axis of the cell: each step the strain rate is
/// `gain·(target − σ)/(M·dt)`, `M` the cell's current contact stiffness on
/// that axis (the stress change per unit strain), capped at `max_rate`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CellServo {
    /// Target stress (Pa), compression positive.
    pub target: Real,
    /// Fraction of the stress error closed per step; 0.5 like the walls.
    pub gain: Real,
    /// Largest strain rate (1/s).
    pub max_rate: Real,
}

/// How one normal strain of the cell is driven.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub enum AxisDrive {
    /// The cell's length along this axis does not change.
    #[default]
    Fixed,
    /// At this strain rate (1/s, compression positive).
    Rate(Real),
    /// Servo-controlled to a stress.
    Servo(CellServo),
    /// Whatever rate keeps the cell's area at this value (m²) after the
    /// step, given the other axis (constant volume, undrained).
    Area(Real),
}

/// How the cell is driven: its two normal strains and the simple-shear
/// rate `γ̇ = L_xy` (1/s; the top of the cell moves right for `γ̇ > 0`).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct CellDrive {
    /// Along x.
    pub x: AxisDrive,
    /// Along y.
    pub y: AxisDrive,
    /// Simple-shear rate (1/s).
    pub shear_rate: Real,
}

/// The periodic cell.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cell {
    /// Cell matrix: its columns are the cell vectors (m).
    pub h: Mat2,
    /// Velocity gradient during the current step (1/s).
    pub l: Mat2,
    /// How it is driven.
    pub drive: CellDrive,
    /// Love–Weber stress of the grains over the cell in the last step
    /// (Pa), compression positive.
    pub stress: Mat2,
    /// Contact stiffness of the cell along x and y in the last step (Pa
    /// per unit strain): `Σ k_n (l_i n_i)² / V`, what the servo divides by.
    pub modulus: [Real; 2],
    /// Disk–disk contact points in the last step.
    pub contacts: u32,
}

impl Cell {
    /// A fixed rectangular cell `width × height` with its corner at the origin.
    pub fn rectangle(width: Real, height: Real) -> Result<Cell, InputError> {
        if !(width.is_finite() && height.is_finite() && width > 0.0 && height > 0.0) {
            return Err(InputError::range(
                "cell",
                format!("{width} x {height}"),
                "must have a finite width and height > 0 (m)",
            ));
        }
        Ok(Cell {
            h: Mat2::new(width, 0.0, 0.0, height),
            l: Mat2::zeros(),
            drive: CellDrive::default(),
            stress: Mat2::zeros(),
            modulus: [0.0; 2],
            contacts: 0,
        })
    }

    /// Checks a cell given in a scene: finite, of positive area, and
    /// finite rates.
    pub fn check(&self) -> Result<(), InputError> {
        let finite = self.h.iter().chain(self.l.iter()).all(|v| v.is_finite());
        if !(finite && self.area() > 0.0 && self.area() < crate::scene::MAX_LENGTH) {
            return Err(InputError::range(
                "cell",
                format!("H = {:?}", self.h.as_slice()),
                "must be finite with a positive area (m^2)",
            ));
        }
        Ok(())
    }

    /// Area `det H` (m²).
    pub fn area(&self) -> Real {
        self.h.determinant()
    }

    /// The cell's extent along x and y (m): `H_xx` and `H_yy`, the lengths
    /// strains are measured on.
    pub fn lengths(&self) -> (Real, Real) {
        (self.h[(0, 0)], self.h[(1, 1)])
    }

    /// The simple-shear strain of the cell, `H_xy/H_yy`.
    pub fn shear(&self) -> Real {
        self.h[(0, 1)] / self.h[(1, 1)]
    }

    /// The widths of the cell across its two pairs of sides (m): the
    /// distance between the lines through `0` and `a1`, parallel to `a2`,
    /// and likewise for `a1`. Pairs closer than these meet at most once.
    pub fn widths(&self) -> (Real, Real) {
        let a = self.area();
        let (a1, a2) = (self.h.column(0).norm(), self.h.column(1).norm());
        (a / a2, a / a1)
    }

    /// The lattice vector `H·n` of image `n`.
    #[inline(always)]
    pub fn image(&self, n: [i8; 2]) -> Vec2 {
        image(&self.h, n)
    }

    /// The image `n` of the cell that holds `p`, and `p` brought into the
    /// cell (fractional coordinates in `[0, 1)`).
    pub fn wrap(&self, inv: &Mat2, p: Vec2) -> ([i32; 2], Vec2) {
        let s = inv * p;
        let n = [s.x.floor() as i32, s.y.floor() as i32];
        let shift = self.h * Vec2::new(n[0] as Real, n[1] as Real);
        (n, p - shift)
    }

    /// Sets `L` for the next step from the drive, the stress of this step
    /// and the step `dt`.
    pub fn set_rate(&mut self, dt: Real) {
        let rate = |d: AxisDrive, sigma: Real, m: Real| match d {
            AxisDrive::Fixed | AxisDrive::Area(_) => 0.0,
            AxisDrive::Rate(r) => r,
            AxisDrive::Servo(s) => {
                if m <= 0.0 {
                    // Nothing touches: close in at full rate.
                    s.max_rate.copysign(s.target)
                } else {
                    (s.gain * (s.target - sigma) / (m * dt)).clamp(-s.max_rate, s.max_rate)
                }
            }
        };
        let mut lx = -rate(self.drive.x, self.stress[(0, 0)], self.modulus[0]);
        let mut ly = -rate(self.drive.y, self.stress[(1, 1)], self.modulus[1]);
        // det((I + L·dt)·H) = (1 + Lxx·dt)(1 + Lyy·dt)·det H, whatever L_xy.
        let a = self.area();
        if let AxisDrive::Area(a0) = self.drive.x {
            lx = (a0 / (a * (1.0 + ly * dt)) - 1.0) / dt;
        }
        if let AxisDrive::Area(a0) = self.drive.y {
            ly = (a0 / (a * (1.0 + lx * dt)) - 1.0) / dt;
        }
        self.l = Mat2::new(lx, self.drive.shear_rate, 0.0, ly);
    }

    /// Deforms the cell by this step's `L`: `H ← (I + L·dt)·H`.
    pub fn deform(&mut self, dt: Real) {
        self.h += dt * (self.l * self.h);
    }

    /// The work the cell does on the grains in a step of `dt` at its
    /// current stress and `L` (J): `−V·σ:L·dt` for the compression-positive
    /// stress of a cell `thickness` thick.
    pub fn work(&self, thickness: Real, dt: Real) -> Real {
        -self.area() * thickness * self.stress.component_mul(&self.l).sum() * dt
    }
}

/// The box `[x0, x1, y0, y1]` around the cell spanned by `h` (its corner
/// at the origin), for drawing.
pub fn bounding_box(h: &Mat2) -> [Real; 4] {
    let xs = [0.0, h[(0, 0)], h[(0, 1)], h[(0, 0)] + h[(0, 1)]];
    let ys = [0.0, h[(1, 0)], h[(1, 1)], h[(1, 0)] + h[(1, 1)]];
    let lo = |v: [Real; 4]| v.iter().cloned().fold(Real::INFINITY, Real::min);
    let hi = |v: [Real; 4]| v.iter().cloned().fold(Real::NEG_INFINITY, Real::max);
    [lo(xs), hi(xs), lo(ys), hi(ys)]
}

/// The lattice vector `h·n`.
#[inline(always)]
pub fn image(h: &Mat2, n: [i8; 2]) -> Vec2 {
    let (a, b) = (n[0] as Real, n[1] as Real);
    Vec2::new(h[(0, 0)] * a + h[(0, 1)] * b, h[(1, 0)] * a + h[(1, 1)] * b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn area_drive_keeps_the_area_after_the_step() {
        let mut c = Cell::rectangle(5e-3, 4e-3).unwrap();
        c.h[(0, 1)] = 3e-4;
        let a0 = c.area();
        c.drive = CellDrive {
            x: AxisDrive::Area(a0),
            y: AxisDrive::Rate(0.7),
            shear_rate: 0.2,
        };
        let dt = 1e-5;
        for _ in 0..1000 {
            c.set_rate(dt);
            c.deform(dt);
        }
        assert!(((c.area() - a0) / a0).abs() < 1e-12, "{}", c.area());
        assert!(c.lengths().1 < 4e-3, "y compressed");
    }

    #[test]
    fn wrap_brings_points_into_a_sheared_cell() {
        let mut c = Cell::rectangle(2.0, 1.0).unwrap();
        c.h[(0, 1)] = 0.5;
        let inv = c.h.try_inverse().unwrap();
        for p in [
            Vec2::new(-0.1, 0.2),
            Vec2::new(2.9, 1.7),
            Vec2::new(0.3, -0.4),
        ] {
            let (n, q) = c.wrap(&inv, p);
            let s = inv * q;
            assert!(
                (0.0..1.0).contains(&s.x) && (0.0..1.0).contains(&s.y),
                "{p:?} → {s:?}"
            );
            let back = q + c.h * Vec2::new(n[0] as Real, n[1] as Real);
            assert!((back - p).norm() < 1e-12);
        }
    }

    #[test]
    fn a_servo_with_nothing_to_push_closes_at_full_rate() {
        let mut c = Cell::rectangle(1.0, 1.0).unwrap();
        let s = CellServo {
            target: 40e3,
            gain: 0.5,
            max_rate: 2.0,
        };
        c.drive.x = AxisDrive::Servo(s);
        c.drive.y = AxisDrive::Servo(s);
        c.set_rate(1e-6);
        assert_eq!(c.l, Mat2::new(-2.0, 0.0, 0.0, -2.0));
    }
}
