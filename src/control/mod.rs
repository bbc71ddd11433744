//! Controllers: what sets the wall speeds each step. A controller never
//! teleports a wall; it sets a speed and the wall moves by `speed·dt`.

pub mod servo;

pub use servo::drive_walls;
