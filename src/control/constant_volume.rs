//! Constant-volume (undrained) pure shear, docs/physics.md §6: the top and bottom
//! walls move in at `Vy` and the sides out (or the reverse), with the side
//! speed chosen each step so that the area after the step is exactly `A0`.

use crate::math::Real;
use crate::model::{WallDrive, Walls};

/// Sets the wall drives for one step of shear at rate `gamma_dot`
/// (`γ̇ = ε̇y − ε̇x`, 1/s) in `direction` (+1: compressing vertically) over a
/// step of `dt`, keeping the area at `area0`.
pub fn shear_at_constant_area(
    walls: &mut Walls,
    gamma_dot: Real,
    direction: Real,
    area0: Real,
    dt: Real,
) {
    let (a, b) = (walls.width(), walls.height());
    // γ̇ = ε̇y − ε̇x = 2Vy/b + 2Vx/a with Vx = (b/a)Vy (constant area).
    let vy = gamma_dot / (2.0 / b + 2.0 * b / (a * a));
    // Side walls: exactly the speed that keeps the area at A0 after this step.
    let b_next = b - 2.0 * direction * vy * dt;
    let vx_out = (area0 / b_next - a) / (2.0 * dt);
    walls.drive = [
        WallDrive::Velocity(-vx_out),
        WallDrive::Velocity(-vx_out),
        WallDrive::Velocity(direction * vy),
        WallDrive::Velocity(direction * vy),
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_area_after_a_step_is_the_area_kept() {
        let mut w = Walls::new([0.0, 5e-3, 0.0, 4e-3]).unwrap();
        let area0 = w.area();
        let dt = 1e-6;
        for direction in [1.0, -1.0] {
            shear_at_constant_area(&mut w, 0.5, direction, area0, dt);
            let v: Vec<Real> = w
                .drive
                .iter()
                .map(|d| match d {
                    WallDrive::Velocity(v) => *v,
                    _ => panic!("velocity drives"),
                })
                .collect();
            let width = w.width() - (v[0] + v[1]) * dt;
            let height = w.height() - (v[2] + v[3]) * dt;
            assert!(((width * height - area0) / area0).abs() < 1e-12);
            assert!(
                direction * v[2] > 0.0,
                "top and bottom move in when direction is +1"
            );
        }
    }
}
