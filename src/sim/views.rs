//! What the simulation shows outside: phase timers, contact views, loads
//! on a grain, and its heap use.

use super::*;

/// Wall-clock time spent in each phase of the step since the start.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseTimers {
    /// Neighbour-list rebuilds.
    pub update_neighbors: Duration,
    /// Contact forces and time-step refresh.
    pub compute_contacts: Duration,
    /// Wall drives.
    pub apply_controllers: Duration,
    /// Force gathering, leapfrog and disk placement.
    pub integrate: Duration,
    /// Energy checks.
    pub measure: Duration,
}

/// One grain–grain contact point, for measurements and drawing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactView {
    /// First disk.
    pub disk_a: u32,
    /// Second disk.
    pub disk_b: u32,
    /// Grain of the first disk.
    pub grain_a: u32,
    /// Grain of the second disk.
    pub grain_b: u32,
    /// Contact point (m).
    pub point: Vec2,
    /// Unit normal from `a` to `b` at the current positions (for drawing).
    pub normal: Vec2,
    /// In a periodic cell, the lattice vector of the image of the cell `b`
    /// is met in (`b` sits at its position plus this); zero otherwise.
    pub image: Vec2,
    /// Force on `a` (N) as evaluated this step; `b` gets the opposite.
    pub force_on_a: Vec2,
    /// Normal force, compression positive (N), as evaluated.
    pub normal_force: Real,
    /// Shear force on `a` along the tangent `t = (−n_y, n_x)` (N).
    pub shear_force: Real,
    /// Overlap (m).
    pub overlap: Real,
}

impl Simulation {
    /// Time per phase of the step so far.
    pub fn timers(&self) -> PhaseTimers {
        self.work.timers
    }
    /// Clocks the thread team's blocks from now on, afresh (a diagnostic:
    /// it changes no result; a serial scene has no team to clock).
    pub fn clock_blocks(&mut self) {
        self.work.clocks = Some(Default::default());
    }
    /// The team's blocks as clocked since [`Simulation::clock_blocks`]:
    /// the contact phase's and the integration's.
    pub fn block_clocks(&self) -> Option<&[crate::team::BlockClock; 2]> {
        self.work.clocks.as_deref()
    }
    /// Neighbour-list builds so far (including the first).
    pub fn rebuilds(&self) -> u64 {
        self.state.rebuilds
    }
    /// Verlet skin (m).
    pub fn skin(&self) -> Real {
        self.state.skin
    }

    /// The grain–grain contacts in touch (overlap > 0) this step.
    pub fn pair_contacts(&self) -> impl Iterator<Item = ContactView> + '_ {
        let kin = &self.state.disks.kin;
        let h = self.state.cell().map(|c| c.h);
        self.state
            .contacts
            .pairs
            .iter()
            .zip(&self.state.contacts.forces)
            .enumerate()
            .filter(|(_, (_, f))| f.delta > 0.0)
            .map(move |(k, (p, f))| {
                let (a, b) = (kin[p.i as usize], kin[p.j as usize]);
                let image = self.state.contacts.image_shift(k, h.as_ref());
                let normal = (b.p + image - a.p).normalize();
                ContactView {
                    image,
                    disk_a: p.i,
                    disk_b: p.j,
                    grain_a: self.state.disks.grain[p.i as usize],
                    grain_b: self.state.disks.grain[p.j as usize],
                    point: a.p + (a.r - 0.5 * f.delta) * normal,
                    normal,
                    force_on_a: f.f,
                    normal_force: f.normal_force(p.hist, normal),
                    shear_force: p.hist,
                    overlap: f.delta,
                }
            })
    }

    /// The resultant contact force and torque on grain `g` in the last step
    /// (gravity not included; walls included).
    pub fn contact_resultant(&self, g: usize) -> (Vec2, Real) {
        contact_resultant(
            g,
            &self.state.grains.state[g],
            &self.state.grains.disk_start,
            &self.state.disks.offset,
            &self.state.contacts.loads,
            0,
        )
    }

    /// The resultant force on grain `g` in the last step: contacts and
    /// gravity (not on kinematic grains), before damping (N).
    pub fn unbalanced_force(&self, g: usize) -> Vec2 {
        let f = self.contact_resultant(g).0;
        if self.state.grains.kinematic[g] {
            f
        } else {
            f + self.state.grains.mass[g] * self.state.params.gravity
        }
    }

    /// Bytes of heap the simulation holds (state, contacts, scratch).
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        let g = &self.state.grains;
        let d = &self.state.disks;
        g.state.capacity() * size_of::<GrainState>()
            + (g.mass.capacity()
                + g.inv_mass.capacity()
                + g.inertia.capacity()
                + g.inv_inertia.capacity()
                + g.area.capacity())
                * 8
            + g.kinematic.capacity()
            + g.disk_start.capacity() * 4
            + d.kin.capacity() * size_of::<DiskKin>()
            + d.grain.capacity() * 4
            + d.offset.capacity() * 16
            + d.paper_mass.capacity() * 8
            + self.state.contacts.heap_bytes()
            + self.work.broad.heap_bytes()
            + self.work.fresh_pairs.capacity() * size_of::<Pair>()
            + self.work.fresh_walls.capacity() * size_of::<WallCandidate>()
    }
}
