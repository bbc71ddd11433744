//! Parallel blocks: the grains cut into blocks for the thread team, and
//! the per-block finish of a step (wall contacts, leapfrog, placement).

use super::*;

/// Smallest number of grains worth a parallel block of its own.
pub(super) const MIN_BLOCK_GRAINS: usize = 2048;

/// A team of one member per parallel block (none for one block: a scene
/// too small to split starts no thread). The block count is fixed for the
/// life of a simulation: it follows the grain count and `threads`.
pub(super) fn team(blocks: usize) -> Result<Option<Team>, InputError> {
    if blocks <= 1 {
        return Ok(None);
    }
    Team::new(blocks)
        .map(Some)
        .map_err(|e| InputError::Scene(format!("cannot start {blocks} threads: {e}")))
}

/// What phase 2 reads.
pub(super) struct BlockCtx<'a> {
    pub(super) contacts: &'a Contacts,
    pub(super) walls: Option<&'a Walls>,
    pub(super) radius: &'a [Real],
    pub(super) grain_radius: &'a [Real],
    pub(super) offset: &'a [Vec2],
    pub(super) consts: GrainConsts<'a>,
    pub(super) step: StepConsts,
    pub(super) k_wall: Real,
    /// Clip the wall contacts' damped force at zero.
    pub(super) damping_limit: bool,
    /// Times the blocks run on a team.
    pub(super) clock: Option<&'a BlockClock>,
}

/// What phase 2 found.
#[derive(Clone, Copy)]
pub(super) struct BlockOut {
    pub(super) bad: u32,
    pub(super) max_disp2: Real,
    pub(super) deep_wall: bool,
}

impl BlockOut {
    pub(super) fn join(self, o: BlockOut) -> BlockOut {
        BlockOut {
            bad: self.bad.min(o.bad),
            max_disp2: self.max_disp2.max(o.max_disp2),
            deep_wall: self.deep_wall || o.deep_wall,
        }
    }
}

/// Phase 2 over all blocks, on the team when there is one. Each block is
/// computed by the same code whatever the thread count.
pub(super) fn finish_blocks(
    ctx: &BlockCtx,
    team: Option<&Team>,
    mut states: &mut [GrainState],
    mut kin: &mut [DiskKin],
    mut loads: &mut [crate::contact::DiskLoad],
    mut wall_forces: &mut [(Vec2, Real)],
    mut arm_moment: &mut [[Real; 4]],
) -> BlockOut {
    let periodic = !arm_moment.is_empty();
    let parts = (0..ctx.contacts.blocks()).map(move |b| {
        let r = ctx.contacts.block(b);
        let chunks = if periodic {
            ctx.contacts.block_chunks(b).len()
        } else {
            0
        };
        (
            take_front(&mut states, r.grains.len()),
            take_front(&mut kin, r.disks.len()),
            take_front(&mut loads, r.disks.len()),
            take_front(&mut wall_forces, r.walls.len()),
            take_front(&mut arm_moment, chunks),
        )
    });
    crate::team::blocks(
        team,
        ctx.clock,
        parts,
        |b, (s, k, l, w, m)| finish_block(ctx, b, s, k, l, w, m),
        BlockOut::join,
    )
    .expect("at least one block")
}

/// Phase 2 of one block (the slices start at the block's first grain, disk
/// and wall candidate).
pub(super) fn finish_block(
    ctx: &BlockCtx,
    b: usize,
    states: &mut [GrainState],
    kin: &mut [DiskKin],
    loads: &mut [crate::contact::DiskLoad],
    wall_forces: &mut [(Vec2, Real)],
    arm_moment: &mut [[Real; 4]],
) -> BlockOut {
    let range = ctx.contacts.block(b);
    let d0 = range.disks.start;
    ctx.contacts.fix_boundary(b, loads, ctx.radius);
    let mut deep_wall = false;
    if let Some(walls) = ctx.walls {
        let cands = &ctx.contacts.walls[range.walls.clone()];
        for (c, out) in cands.iter().zip(wall_forces.iter_mut()) {
            let d = c.disk as usize;
            let k = &kin[d - d0];
            let w = c.wall as usize;
            let n_in = WallSide::from_index(w).inward();
            *out = law::disk_wall(
                k,
                walls.distance(w, k.p),
                n_in,
                walls.speed[w],
                ctx.k_wall,
                c.damp,
                ctx.damping_limit,
            );
            loads[d - d0].f += out.0;
            deep_wall |= out.1 > ctx.grain_radius[d];
        }
    }
    // The integrator indexes loads by global disk: hand it a view that
    // starts at the block's first disk.
    let (bad, max_disp2) = integrate_grains(
        range.grains.start,
        states,
        kin,
        ctx.consts,
        ctx.offset,
        loads,
        d0,
        ctx.step,
        arm_moment,
    );
    BlockOut {
        bad,
        max_disp2,
        deep_wall,
    }
}

impl State {
    /// Cuts the grains into one parallel block per thread, each of at least
    /// `MIN_BLOCK_GRAINS` grains (one block when single-threaded).
    pub(super) fn set_blocks(&mut self) {
        let blocks = (self.grains.len() / MIN_BLOCK_GRAINS)
            .min(self.params.threads)
            .clamp(1, MAX_BLOCKS);
        self.contacts.set_blocks(blocks, &self.grains.disk_start);
    }
}

impl Simulation {
    /// [`State::set_blocks`], and the cell's arm moments per chunk.
    pub(super) fn set_blocks(&mut self) {
        self.state.set_blocks();
        if self.state.cell().is_some() {
            self.work
                .cell_arm_moment
                .resize(self.state.contacts.chunks(), [0.0; 4]);
        }
    }
}
