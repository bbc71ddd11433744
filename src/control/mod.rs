//! Controllers: what sets the wall speeds each step. A controller never
//! teleports a wall; it sets a speed and the wall moves by `speed·dt`.
//! [`servo`] holds walls at a stress; [`constant_volume`] shears the box
//! at constant area (undrained); [`servo_all`] and [`strain_rates`] are the
//! drives stages hand to the walls; [`cell`] drives a periodic cell.

pub mod cell;
pub mod constant_volume;
pub mod servo;

pub use servo::drive_walls;

use crate::math::Real;
use crate::model::{Servo, WallDrive, Walls};

/// The servo gain of docs/physics.md §5, `G = 0.5·L/(k_wall·N_c·dt)`.
pub const SERVO_GAIN: Real = 0.5;

/// Every wall servo-controlled to `target` (Pa), at most `max_speed` (m/s).
pub fn servo_all(walls: &mut Walls, target: Real, max_speed: Real) {
    walls.drive = [WallDrive::Servo(Servo {
        target,
        gain: SERVO_GAIN,
        max_speed,
    }); 4];
}

/// Walls moving inward at the strain rates `rate_x`, `rate_y` (1/s,
/// compression positive) of the box as it is now.
pub fn strain_rates(walls: &mut Walls, rate_x: Real, rate_y: Real) {
    let (vx, vy) = (0.5 * rate_x * walls.width(), 0.5 * rate_y * walls.height());
    walls.drive = [
        WallDrive::Velocity(vx),
        WallDrive::Velocity(vx),
        WallDrive::Velocity(vy),
        WallDrive::Velocity(vy),
    ];
}
