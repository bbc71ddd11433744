//! Dense storage of grains and their member disks (structure of arrays for
//! grains, one small struct per disk for the contact loop).
//!
//! The disks of grain `g` are the contiguous range
//! `disk_start[g]..disk_start[g+1]`. Grain state lives at the centre of mass;
//! member disks carry their world position and velocity, refreshed after
//! every integration, so the contact loop touches disk data only.

use crate::math::{Real, Vec2};

/// Index of a grain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct GrainId(pub u32);

/// World-frame kinematics of one disk: what the contact loop reads. One
/// aligned 64-byte cache line.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(64))]
pub struct DiskKin {
    /// Centre (m).
    pub p: Vec2,
    /// Velocity of the centre (m/s).
    pub v: Vec2,
    /// Spin of its grain (rad/s).
    pub w: Real,
    /// Radius (m).
    pub r: Real,
    /// Centre at the last neighbour-list build (m).
    pub p0: Vec2,
}

/// All disks.
#[derive(Debug, Clone, Default)]
pub struct Disks {
    /// World kinematics, refreshed every step.
    pub kin: Vec<DiskKin>,
    /// Owning grain of each disk.
    pub grain: Vec<u32>,
    /// Centre in the grain frame, about the grain's centre of mass (m).
    pub offset: Vec<Vec2>,
    /// The paper's scaled disk mass `rho_d·A_d·t` (kg), for `dt_mode = disk`.
    pub paper_mass: Vec<Real>,
    /// Radius (m), the same as in `kin`, for readers that must not touch
    /// `kin` while it is being written.
    pub radius: Vec<Real>,
    /// Equivalent radius of the disk's grain (m): the depth of a wall
    /// overlap that means the grain went through the wall.
    pub grain_radius: Vec<Real>,
}

impl Disks {
    /// Number of disks.
    pub fn len(&self) -> usize {
        self.kin.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.kin.is_empty()
    }
}

/// The changing state of one grain.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[repr(C)]
pub struct GrainState {
    /// Centre of mass (m).
    pub pos: Vec2,
    /// Velocity (m/s), at the half step in leapfrog.
    pub vel: Vec2,
    /// Orientation (rad, counter-clockwise).
    pub theta: Real,
    /// Spin (rad/s), at the half step in leapfrog.
    pub omega: Real,
    /// `cos θ`, kept with `theta`.
    pub cos: Real,
    /// `sin θ`, kept with `theta`.
    pub sin: Real,
}

/// All grains (rigid clumps).
#[derive(Debug, Clone, Default)]
pub struct Grains {
    /// State, one entry per grain.
    pub state: Vec<GrainState>,
    /// Mass (kg).
    pub mass: Vec<Real>,
    /// 1/mass, 0 for kinematic grains.
    pub inv_mass: Vec<Real>,
    /// Polar moment of inertia about the centre of mass (kg·m²).
    pub inertia: Vec<Real>,
    /// 1/inertia, 0 for kinematic grains.
    pub inv_inertia: Vec<Real>,
    /// True area `A_p` of the grain (m²), for void ratios.
    pub area: Vec<Real>,
    /// Area of each grain's outline (m²): its `area` unless the grain's
    /// solid is smaller than its outline (an inscribed clump).
    pub outline_area: Vec<Real>,
    /// A kinematic grain moves at its set velocity and ignores forces.
    pub kinematic: Vec<bool>,
    /// Member disks: `disk_start[g]..disk_start[g+1]`; length `len()+1`.
    pub disk_start: Vec<u32>,
}

impl Grains {
    /// Grain `k`'s outline area where it is not its solid's, else `None`.
    pub fn outline_of(&self, k: usize) -> Option<Real> {
        (self.outline_area[k] != self.area[k]).then_some(self.outline_area[k])
    }

    /// Number of grains.
    pub fn len(&self) -> usize {
        self.state.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.state.is_empty()
    }
    /// The member disk indices of grain `g`.
    pub fn disks(&self, g: usize) -> std::ops::Range<usize> {
        self.disk_start[g] as usize..self.disk_start[g + 1] as usize
    }
    /// Kinetic energy of grain `g` (J).
    pub fn kinetic_energy(&self, g: usize) -> Real {
        let s = &self.state[g];
        0.5 * self.mass[g] * s.vel.norm_squared() + 0.5 * self.inertia[g] * s.omega * s.omega
    }
}
