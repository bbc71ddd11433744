//! Dormant candidate pairs: at a neighbour build, the candidates whose gap
//! exceeds a margin are set aside and not evaluated until the grains' motion
//! could close it. A pair whose gap at the build was `g` cannot touch while
//! twice the largest disk displacement since the build stays below `g`, so
//! leaving it out changes no force, no history and no sum: a pair apart
//! adds nothing to any load, and its stored force and history are the
//! zeros its evaluation would give. Pairs wake, in key order back among
//! the evaluated ones, before their reach comes within the margin of their
//! gap; a dormant pair's history is zero, as its evaluation apart would
//! leave it.

use super::{Contacts, Pair, PairForce};
use crate::math::Real;
use crate::model::DiskKin;

impl Contacts {
    /// Sets aside the candidate pairs whose gap at the disks' current
    /// centres (the build's) exceeds `margin` (m), and re-indexes the rest
    /// for `n_disks` disks: a neighbour build's, after the merge
    /// ([`Contacts::merge_pairs_sleeping`]); not in a periodic cell, whose
    /// strain moves image pairs without moving their disks.
    pub(super) fn sleep_far(&mut self, kin: &[DiskKin], margin: Real, n_disks: usize) {
        debug_assert!(
            self.images.is_empty(),
            "no dormant pairs in a periodic cell"
        );
        self.wake_margin = margin;
        self.next_wake = Real::INFINITY;
        let mut kept = 0;
        for k in 0..self.pairs.len() {
            let p = self.pairs[k];
            let (a, b) = (&kin[p.i as usize], &kin[p.j as usize]);
            // Beyond the margin by the squared distance: the square root
            // for the pairs set aside only. Either test may call a pair
            // at the margin to round-off; a pair set aside wakes by its
            // gap, so it never wakes late.
            let (d2, bar) = ((b.p - a.p).norm_squared(), a.r + b.r + margin);
            if d2 > bar * bar {
                let g = d2.sqrt() - (a.r + b.r);
                self.dormant.push(Pair { hist: 0.0, ..p });
                self.dormant_gap.push(g);
                self.next_wake = self.next_wake.min(g);
            } else {
                self.pairs[kept] = p;
                self.forces[kept] = self.forces[k];
                kept += 1;
            }
        }
        self.pairs.truncate(kept);
        self.forces.truncate(kept);
        self.index_pairs(n_disks);
    }

    /// Once twice the largest displacement since the build, `reach` (m),
    /// comes within half the margin of a dormant pair's gap, wakes every
    /// dormant pair it brings within the margin, into the evaluated pairs
    /// in key order (a zero force each), and re-indexes them for `n_disks`
    /// disks: so a pair wakes before its gap can close, and the next pass
    /// waits until the reach has grown by half the margin at least.
    /// Returns whether any woke: the evaluation blocks must then be cut
    /// again.
    pub fn wake(&mut self, reach: Real, n_disks: usize) -> bool {
        if self.dormant.is_empty() || reach + 0.5 * self.wake_margin < self.next_wake {
            return false;
        }
        let bar = reach + self.wake_margin;
        // Merged into the spare lists, which then trade places with the
        // evaluated ones: room for every candidate, so no allocation until
        // the next build, and no list doubled past them.
        let (mut pairs, mut forces) = (
            std::mem::take(&mut self.spare_pairs),
            std::mem::take(&mut self.spare_forces),
        );
        pairs.clear();
        forces.clear();
        let candidates = self.candidate_pairs();
        pairs.reserve_exact(candidates);
        forces.reserve_exact(candidates);
        let mut active = self.pairs.iter().zip(&self.forces).peekable();
        self.next_wake = Real::INFINITY;
        let mut kept = 0;
        for k in 0..self.dormant.len() {
            let (p, g) = (self.dormant[k], self.dormant_gap[k]);
            if g > bar {
                self.dormant[kept] = p;
                self.dormant_gap[kept] = g;
                self.next_wake = self.next_wake.min(g);
                kept += 1;
                continue;
            }
            while let Some((a, f)) = active.next_if(|(a, _)| a.key() < p.key()) {
                pairs.push(*a);
                forces.push(*f);
            }
            pairs.push(p);
            forces.push(PairForce::default());
        }
        for (a, f) in active {
            pairs.push(*a);
            forces.push(*f);
        }
        self.dormant.truncate(kept);
        self.dormant_gap.truncate(kept);
        self.spare_pairs = std::mem::replace(&mut self.pairs, pairs);
        self.spare_forces = std::mem::replace(&mut self.forces, forces);
        self.index_pairs(n_disks);
        true
    }

    /// Every candidate pair, the dormant ones too, in key order, with its
    /// force (zero for a dormant pair): the list as a checkpoint keeps it.
    pub fn all_pairs(&self) -> (Vec<Pair>, Vec<PairForce>) {
        let n = self.pairs.len() + self.dormant.len();
        let (mut pairs, mut forces) = (Vec::with_capacity(n), Vec::with_capacity(n));
        let mut dormant = self.dormant.iter().peekable();
        for (a, f) in self.pairs.iter().zip(&self.forces) {
            while let Some(p) = dormant.next_if(|p| p.key() < a.key()) {
                pairs.push(*p);
                forces.push(PairForce::default());
            }
            pairs.push(*a);
            forces.push(*f);
        }
        for p in dormant {
            pairs.push(*p);
            forces.push(PairForce::default());
        }
        (pairs, forces)
    }

    /// Number of candidate pairs, the dormant ones included.
    pub fn candidate_pairs(&self) -> usize {
        self.pairs.len() + self.dormant.len()
    }
}

#[cfg(test)]
/// The gap between the two disks of `p` (m; negative when they overlap).
fn gap(kin: &[DiskKin], p: &Pair) -> Real {
    let (a, b) = (&kin[p.i as usize], &kin[p.j as usize]);
    (b.p - a.p).norm() - (a.r + b.r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::eval::tests::law;
    use crate::math::Vec2;

    /// 12 × 12 disks of radii 1–1.04 on a lattice whose pitch varies from
    /// row to row and column to column (2.0–2.3), so neighbours overlap or
    /// stand apart by up to 0.3, moving and spinning.
    fn scene() -> Vec<DiskKin> {
        let pitch = |k: usize| 2.0 + 0.1 * (k % 4) as Real;
        let at = |k: usize| (0..k).map(pitch).sum::<Real>();
        (0..144)
            .map(|k| {
                let (x, y) = (k % 12, k / 12);
                let p = Vec2::new(at(x), at(y) + 0.03 * (x % 3) as Real);
                DiskKin {
                    p,
                    v: Vec2::new(0.3 * y as Real - 0.1, 0.05 * x as Real - 0.2),
                    w: 0.7 - 0.01 * (x * y) as Real,
                    r: 1.0 + 0.02 * (k % 3) as Real,
                    p0: p,
                }
            })
            .collect()
    }

    /// The candidates within `skin` of touching, with some shear history.
    fn candidates(kin: &[DiskKin], skin: Real) -> Vec<Pair> {
        let mut out = Vec::new();
        for i in 0..kin.len() {
            for j in i + 1..kin.len() {
                let p = Pair {
                    i: i as u32,
                    j: j as u32,
                    damp: 0.3,
                    limit: 1.0,
                    hist: 0.01 * (i as Real - j as Real),
                };
                if gap(kin, &p) < skin {
                    out.push(p);
                }
            }
        }
        out
    }

    /// The bits of the loads, and of every candidate's history and force.
    fn bits(c: &Contacts) -> Vec<u64> {
        let mut out = Vec::new();
        for l in &c.loads {
            out.extend([l.f.x, l.f.y, l.t].map(Real::to_bits));
        }
        let (pairs, forces) = c.all_pairs();
        for (p, f) in pairs.iter().zip(&forces) {
            out.push(p.key());
            out.extend([p.hist, f.f.x, f.f.y, f.delta].map(Real::to_bits));
        }
        out
    }

    /// The candidates within `skin` of `kin` twice: every one evaluated,
    /// and those beyond a quarter of the skin dormant (merged as a build
    /// merges them).
    fn lists(kin: &[DiskKin], skin: Real) -> (Contacts, Contacts) {
        let n = kin.len();
        let mut every = Contacts::default();
        every.merge_pairs(&mut candidates(kin, skin), n);
        every.set_walls(&mut Vec::new(), n);
        let mut sleepy = Contacts::default();
        sleepy.merge_pairs_sleeping(&mut candidates(kin, skin), kin, 0.25 * skin, n);
        sleepy.set_walls(&mut Vec::new(), n);
        (every, sleepy)
    }

    /// Evaluates both lists on `kin` and checks that they give the same
    /// bits.
    fn evaluate_both(every: &mut Contacts, sleepy: &mut Contacts, kin: &[DiskKin], step: usize) {
        let disk_start: Vec<u32> = (0..=kin.len() as u32).collect();
        for c in [&mut *every, &mut *sleepy] {
            c.set_blocks(1, &disk_start);
            c.evaluate(kin, &law(), None, None, None);
        }
        let (a, b) = (bits(sleepy), bits(every));
        let first = a.iter().zip(&b).position(|(x, y)| x != y);
        assert!(
            a.len() == b.len() && first.is_none(),
            "step {step}: {} and {} bits, the first to differ at {first:?}",
            a.len(),
            b.len()
        );
    }

    /// A dormant pair that the reach brings into touch at once wakes with
    /// no history, in touch in the very step it wakes: the same bits as
    /// evaluating every candidate.
    #[test]
    fn a_pair_woken_in_touch_gives_the_same_bits() {
        let (skin, mut kin) = (0.5, scene());
        let n = kin.len();
        let (mut every, mut sleepy) = lists(&kin, skin);
        evaluate_both(&mut every, &mut sleepy, &kin, 0);
        let (k, g) = (0..sleepy.dormant.len())
            .map(|k| (k, sleepy.dormant_gap[k]))
            .find(|&(_, g)| g < 0.2)
            .expect("a dormant pair within 0.2 of touching");
        let p = sleepy.dormant[k];
        let (i, j) = (p.i as usize, p.j as usize);
        let towards = (kin[j].p - kin[i].p).normalize();
        kin[i].p += (g + 0.02) * towards;
        assert!(sleepy.wake(2.0 * (g + 0.02), n), "the pair wakes");
        evaluate_both(&mut every, &mut sleepy, &kin, 1);
        let touching = sleepy
            .pairs
            .iter()
            .zip(&sleepy.forces)
            .any(|(q, f)| q.key() == p.key() && f.delta > 0.0);
        assert!(touching, "the woken pair {:?} is in touch", (i, j));
    }

    /// Leaving the far candidates dormant, and waking them as the disks
    /// move, gives the bits of evaluating every candidate: loads,
    /// histories and forces, step after step, while the disks drift apart
    /// and together by up to half the skin (no rebuild due). Dormant pairs
    /// are apart at every step, some wake and come into touch, and the
    /// list the checkpoint keeps is every candidate in key order.
    #[test]
    fn dormant_pairs_change_no_bit() {
        let (skin, mut kin) = (0.5, scene());
        let n = kin.len();
        let (mut every, mut sleepy) = lists(&kin, skin);
        let first_dormant: Vec<u64> = sleepy.dormant.iter().map(Pair::key).collect();
        assert!(
            first_dormant.len() > 50 && sleepy.pairs.len() > 100,
            "{} dormant of {}",
            first_dormant.len(),
            sleepy.candidate_pairs()
        );
        assert_eq!(sleepy.candidate_pairs(), every.pairs.len());
        assert!(!sleepy.wake(0.25 * 0.125, n), "nothing within reach yet");
        let (mut wakes, mut woken_in_touch) = (0, 0);
        for step in 0..=40 {
            evaluate_both(&mut every, &mut sleepy, &kin, step);
            for p in &sleepy.dormant {
                assert!(gap(&kin, p) > 0.0, "dormant pair {:?} in touch", (p.i, p.j));
            }
            woken_in_touch += sleepy
                .pairs
                .iter()
                .zip(&sleepy.forces)
                .filter(|(p, f)| f.delta > 0.0 && first_dormant.contains(&p.key()))
                .count();
            // Each disk drifts its own way, by up to 0.24 at the end.
            for (k, d) in kin.iter_mut().enumerate() {
                let a = 2.399 * k as Real;
                d.p = d.p0 + 0.006 * step as Real * Vec2::new(a.cos(), a.sin());
            }
            let disp = kin.iter().map(|d| (d.p - d.p0).norm()).fold(0.0, Real::max);
            assert!(2.0 * disp < skin, "no rebuild due");
            // A wake merges into the spare lists with room for every
            // candidate, not more: a pair woken past a power of two
            // doubles neither.
            let candidates = sleepy.candidate_pairs();
            let room = (
                sleepy.spare_pairs.capacity().max(candidates),
                sleepy.spare_forces.capacity().max(candidates),
            );
            if sleepy.wake(2.0 * disp, n) {
                wakes += 1;
                let held = (sleepy.pairs.capacity(), sleepy.forces.capacity());
                assert!(
                    held.0 <= room.0 && held.1 <= room.1,
                    "a wake left room for {held:?} pairs and forces, not {room:?}"
                );
            }
        }
        assert!(wakes >= 2, "woke {wakes} times");
        assert!(woken_in_touch > 0, "no woken pair came into touch");
        let (pairs, _) = sleepy.all_pairs();
        assert!(pairs.windows(2).all(|w| w[0].key() < w[1].key()));
        assert_eq!(pairs.len(), every.pairs.len());
    }
}
