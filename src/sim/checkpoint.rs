//! Checkpoints: everything needed to continue a simulation exactly where
//! it stopped (restoring and stepping gives the same bits as never
//! stopping), with the last step's contact forces so that it also measures
//! as the original does; and forks, the same copy in memory.

use super::*;
use crate::contact::{DiskLoad, PairForce};

/// Everything needed to continue a simulation exactly where it stopped:
/// restoring it and stepping gives the same bits as never stopping.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Checkpoint {
    pub(super) params: Params,
    pub(super) specs: Vec<CheckpointGrain>,
    pub(super) states: Vec<GrainState>,
    pub(super) build_pos: Vec<Vec2>,
    pub(super) walls: Option<Walls>,
    pub(super) wall_build_pos: [Real; 4],
    /// The periodic cell, its matrix at the last build, and the image of
    /// each pair (all absent in a walled scene).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) cell: Option<crate::model::Cell>,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub(super) cell_build_h: Mat2,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(super) images: Vec<[i8; 2]>,
    pub(super) pairs: Vec<Pair>,
    pub(super) wall_candidates: Vec<WallCandidate>,
    /// The last step's force of each pair, of each wall candidate and the
    /// load of each disk: not needed to go on (each step computes them
    /// anew) but to measure before the first step as the original would.
    pub(super) forces: Vec<PairForce>,
    pub(super) wall_forces: Vec<(Vec2, Real)>,
    pub(super) loads: Vec<DiskLoad>,
    pub(super) skin: Real,
    pub(super) max_disp2: Real,
    pub(super) step: u64,
    pub(super) time: Real,
    pub(super) dt: Real,
    pub(super) dt_limiter: u32,
    pub(super) guard: EnergyGuard,
    pub(super) rebuilds: u64,
}

fn is_zero(m: &Mat2) -> bool {
    *m == Mat2::zeros()
}

impl Checkpoint {
    /// The box walls, if the scene has them.
    pub fn walls(&self) -> Option<&Walls> {
        self.walls.as_ref()
    }
    /// The periodic cell, if the scene is one.
    pub fn cell(&self) -> Option<&crate::model::Cell> {
        self.cell.as_ref()
    }
}

/// The fixed part of one grain in a checkpoint.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub(super) struct CheckpointGrain {
    pub(super) disks: Vec<DiskShape>,
    pub(super) mass: Real,
    pub(super) inertia: Real,
    pub(super) area: Real,
    pub(super) kinematic: bool,
    pub(super) paper_mass: Vec<Real>,
    /// The outline's area where it is not the solid's (inscribed clumps).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) outline_area: Option<Real>,
}

impl Simulation {
    /// The member disks of grain `k` in its frame.
    pub(super) fn disk_shapes(&self, k: usize) -> Vec<DiskShape> {
        self.state
            .grains
            .disks(k)
            .map(|i| DiskShape {
                offset: self.state.disks.offset[i],
                radius: self.state.disks.radius[i],
            })
            .collect()
    }

    /// A checkpoint of the whole state.
    pub fn checkpoint(&self) -> Checkpoint {
        let g = &self.state.grains;
        let d = &self.state.disks;
        let specs = (0..g.len())
            .map(|k| CheckpointGrain {
                disks: self.disk_shapes(k),
                mass: g.mass[k],
                inertia: g.inertia[k],
                area: g.area[k],
                kinematic: g.kinematic[k],
                paper_mass: g.disks(k).map(|i| d.paper_mass[i]).collect(),
                outline_area: g.outline_of(k),
            })
            .collect();
        // The dormant pairs too, as the candidates they are.
        let (pairs, forces) = self.state.contacts.all_pairs();
        Checkpoint {
            params: self.state.params,
            specs,
            states: g.state.clone(),
            build_pos: d.kin.iter().map(|k| k.p0).collect(),
            walls: self.state.walls().cloned(),
            wall_build_pos: self.state.wall_build_pos,
            cell: self.state.cell().cloned(),
            cell_build_h: self.state.cell_build_h,
            images: self.state.contacts.images.clone(),
            pairs,
            wall_candidates: self.state.contacts.walls.clone(),
            forces,
            wall_forces: self.state.contacts.wall_forces.clone(),
            loads: self.state.contacts.loads.clone(),
            skin: self.state.skin,
            max_disp2: self.state.max_disp2,
            step: self.state.step,
            time: self.state.time,
            dt: self.state.dt,
            dt_limiter: self.state.dt_limiter,
            guard: self.state.guard,
            rebuilds: self.state.rebuilds,
        }
    }
}
