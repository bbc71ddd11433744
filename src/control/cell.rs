//! Drives of the periodic cell, the counterparts of the wall drives: every
//! axis servo-controlled to a stress, set strain rates, held still, and
//! undrained shear at constant area — pure shear (the paper's mode) or
//! simple shear, which walls cannot do.

use super::SERVO_GAIN;
use crate::math::Real;
use crate::model::{AxisDrive, Cell, CellDrive, CellServo};

/// How undrained shear deforms the sample.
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
pub enum ShearMode {
    /// Compress one axis, extend the other (the paper's biaxial mode;
    /// walls or cell): `τ = (σ_y − σ_x)/2`, `γ = ε_y − ε_x`.
    #[default]
    Pure,
    /// Tilt the cell at fixed lengths (a periodic cell only):
    /// `τ = τ_xy`, `γ = H_xy/H_yy`.
    Simple,
}

/// Both axes servo-controlled to `target` (Pa). `max_speed` (m/s) is the
/// walls' largest speed: a cell side may close on the opposite one at
/// twice that, as two walls do.
pub fn servo_all(cell: &mut Cell, target: Real, max_speed: Real) {
    let (w, h) = cell.lengths();
    let servo = |len: Real| {
        AxisDrive::Servo(CellServo {
            target,
            gain: SERVO_GAIN,
            max_rate: 2.0 * max_speed / len,
        })
    };
    cell.drive = CellDrive {
        x: servo(w),
        y: servo(h),
        shear_rate: 0.0,
    };
}

/// The cell at the strain rates `rate_x`, `rate_y` (1/s, compression positive).
pub fn strain_rates(cell: &mut Cell, rate_x: Real, rate_y: Real) {
    cell.drive = CellDrive {
        x: AxisDrive::Rate(rate_x),
        y: AxisDrive::Rate(rate_y),
        shear_rate: 0.0,
    };
}

/// The cell held still.
pub fn hold(cell: &mut Cell) {
    cell.drive = CellDrive::default();
}

/// Undrained shear at rate `gamma_dot` (1/s) in `direction` (+1:
/// compressing vertically, or the top moving right), keeping the area at
/// `area0` (m²).
pub fn shear_at_constant_area(
    cell: &mut Cell,
    mode: ShearMode,
    gamma_dot: Real,
    direction: Real,
    area0: Real,
) {
    cell.drive = match mode {
        // γ̇ = ε̇y − ε̇x with ε̇x ≈ −ε̇y at constant area.
        ShearMode::Pure => CellDrive {
            x: AxisDrive::Area(area0),
            y: AxisDrive::Rate(direction * 0.5 * gamma_dot),
            shear_rate: 0.0,
        },
        ShearMode::Simple => CellDrive {
            x: AxisDrive::Fixed,
            y: AxisDrive::Area(area0),
            shear_rate: direction * gamma_dot,
        },
    };
}
