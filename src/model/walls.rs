//! The four rigid, straight, frictionless walls of the box and how each is
//! driven: fixed, at a set speed, or by a stress servo (docs/physics.md §5).
//!
//! Wall speeds are *inward-positive*: a positive speed closes the box.

use crate::error::InputError;
use crate::math::{Real, Vec2};

/// Which wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum WallSide {
    /// At `x = xmin`, facing +x.
    Left = 0,
    /// At `x = xmax`, facing −x.
    Right = 1,
    /// At `y = ymin`, facing +y.
    Bottom = 2,
    /// At `y = ymax`, facing −y.
    Top = 3,
}

impl WallSide {
    /// All four, in index order.
    pub const ALL: [WallSide; 4] = [
        WallSide::Left,
        WallSide::Right,
        WallSide::Bottom,
        WallSide::Top,
    ];

    /// From an index 0..4.
    pub fn from_index(i: usize) -> WallSide {
        WallSide::ALL[i]
    }

    /// The unit normal pointing into the box.
    pub fn inward(self) -> Vec2 {
        match self {
            WallSide::Left => Vec2::new(1.0, 0.0),
            WallSide::Right => Vec2::new(-1.0, 0.0),
            WallSide::Bottom => Vec2::new(0.0, 1.0),
            WallSide::Top => Vec2::new(0.0, -1.0),
        }
    }

    /// Lower-case name, for messages.
    pub fn name(self) -> &'static str {
        match self {
            WallSide::Left => "left",
            WallSide::Right => "right",
            WallSide::Bottom => "bottom",
            WallSide::Top => "top",
        }
    }
}

/// A stress servo: `v = G·(σ_target − σ)` inward with
/// `G = gain·L·t / (k_wall·N_c·dt)`, capped at `max_speed` (docs/physics.md §5). `σ` is
/// the elastic wall stress (dashpots excluded), equal to the total at rest.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Servo {
    /// Target wall stress (Pa), compression positive.
    pub target: Real,
    /// Gain factor; 0.5 by default (docs/physics.md §5). Above 1 the wall overshoots and oscillates.
    pub gain: Real,
    /// Largest wall speed (m/s).
    pub max_speed: Real,
}

/// How one wall moves.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub enum WallDrive {
    /// Does not move.
    #[default]
    Fixed,
    /// Moves at this inward speed (m/s).
    Velocity(Real),
    /// Servo-controlled to a stress.
    Servo(Servo),
}

/// The box walls.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Walls {
    /// Positions `[xmin, xmax, ymin, ymax]` (m).
    pub pos: [Real; 4],
    /// Inward speed of each wall during the current step (m/s).
    pub speed: [Real; 4],
    /// How each wall is driven.
    pub drive: [WallDrive; 4],
    /// Normal force the grains exert on each wall in the last step (N),
    /// dashpots included.
    pub force: [Real; 4],
    /// Its elastic part `k_wall·Σδ` (N): what a servo controls, since a
    /// dashpot force depends on the wall's own speed and would feed back.
    pub elastic: [Real; 4],
    /// Number of disks touching each wall in the last step.
    pub contacts: [u32; 4],
}

impl Walls {
    /// Fixed walls on the box `[xmin, xmax, ymin, ymax]`.
    pub fn new(bounds: [Real; 4]) -> Result<Walls, InputError> {
        let [x0, x1, y0, y1] = bounds;
        if !bounds.iter().all(|b| b.is_finite()) || x1 <= x0 || y1 <= y0 {
            return Err(InputError::range(
                "walls.bounds",
                format!("{bounds:?}"),
                "must be finite with xmin < xmax and ymin < ymax (m)",
            ));
        }
        Ok(Walls {
            pos: bounds,
            speed: [0.0; 4],
            drive: [WallDrive::Fixed; 4],
            force: [0.0; 4],
            elastic: [0.0; 4],
            contacts: [0; 4],
        })
    }

    /// Width `xmax − xmin` (m).
    pub fn width(&self) -> Real {
        self.pos[1] - self.pos[0]
    }
    /// Height `ymax − ymin` (m).
    pub fn height(&self) -> Real {
        self.pos[3] - self.pos[2]
    }
    /// Area of the box (m²).
    pub fn area(&self) -> Real {
        self.width() * self.height()
    }
    /// Length of a wall: the box's extent along it (m).
    pub fn length(&self, side: WallSide) -> Real {
        match side {
            WallSide::Left | WallSide::Right => self.height(),
            WallSide::Bottom | WallSide::Top => self.width(),
        }
    }
    /// Stress on a wall, force / (length · thickness) (Pa).
    pub fn stress(&self, side: WallSide, thickness: Real) -> Real {
        self.force[side as usize] / (self.length(side) * thickness)
    }
    /// Signed distance from the wall plane to `p`, positive inside the box.
    #[inline(always)]
    pub fn distance(&self, w: usize, p: Vec2) -> Real {
        match w {
            0 => p.x - self.pos[0],
            1 => self.pos[1] - p.x,
            2 => p.y - self.pos[2],
            _ => self.pos[3] - p.y,
        }
    }
}
