//! Wall drives: fixed, set speed, or the stress servo of docs/physics.md §5,
//! `v = G·(σ_target − σ)` inward with `G = gain·L·t/(k_wall·N_c·dt)`, capped.

use crate::error::SimError;
use crate::math::Real;
use crate::model::{WallDrive, WallSide, Walls};

/// Sets each wall's inward speed from its drive and the wall forces of this
/// step, then moves the walls by `speed·dt`. Returns the work the walls did
/// on the grains during the step (J).
pub fn drive_walls(
    walls: &mut Walls,
    k_wall: Real,
    thickness: Real,
    dt: Real,
    step: u64,
) -> Result<Real, SimError> {
    let mut work = 0.0;
    for side in WallSide::ALL {
        let w = side as usize;
        walls.speed[w] = match walls.drive[w] {
            WallDrive::Fixed => 0.0,
            WallDrive::Velocity(v) => v,
            WallDrive::Servo(s) => {
                let nc = walls.contacts[w];
                if nc == 0 {
                    // Nothing touches the wall: close in at full speed.
                    s.max_speed.copysign(s.target)
                } else {
                    let len = walls.length(side);
                    let sigma = walls.elastic[w] / (len * thickness);
                    let gain = s.gain * len * thickness / (k_wall * nc as Real * dt);
                    (gain * (s.target - sigma)).clamp(-s.max_speed, s.max_speed)
                }
            }
        };
        work += walls.force[w] * walls.speed[w] * dt;
    }
    walls.pos[0] += walls.speed[0] * dt;
    walls.pos[1] -= walls.speed[1] * dt;
    walls.pos[2] += walls.speed[2] * dt;
    walls.pos[3] -= walls.speed[3] * dt;
    if walls.width() <= 0.0 {
        return Err(SimError::WallsInverted {
            step,
            axis: "horizontal",
            extent: walls.width(),
        });
    }
    if walls.height() <= 0.0 {
        return Err(SimError::WallsInverted {
            step,
            axis: "vertical",
            extent: walls.height(),
        });
    }
    Ok(work)
}
