//! A fixed team of threads for the parallel phases of a step.
//!
//! A work-stealing pool lets idle threads sleep, and waking a sleeping
//! thread costs tens of microseconds on a virtual machine — as long as a
//! whole phase of a 20,000-disk step on two threads. The team's helpers
//! instead spin between phases for a while ([`SPIN`]) before they park, and
//! member `m` always runs the same share of the work, so a block's data stays
//! in one core's cache from phase to phase. A [`BlockClock`] given to
//! [`blocks`] times each block of a phase (the bench's diagnostic).

use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicPtr, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Helper threads are named this, then their member index. A helper's panic
/// is caught and resumed in the thread that runs the team.
pub const THREAD_PREFIX: &str = "grainlab-team-";

/// How long an idle helper spins before it parks.
pub const SPIN: Duration = Duration::from_micros(500);

/// A job: called once per member with the member's index.
type Job<'a> = &'a (dyn Fn(usize) + Sync);

struct Shared {
    /// Bumped to publish a job (or the stop).
    epoch: AtomicU64,
    /// Helpers still running the current job.
    pending: AtomicUsize,
    /// The current job: a pointer to a [`Job`] on the stack of
    /// [`Team::run`], which does not return before `pending` is zero.
    job: AtomicPtr<()>,
    stop: AtomicBool,
    /// Helpers parked (or about to park) on `wake`.
    parked: AtomicUsize,
    lock: Mutex<()>,
    wake: Condvar,
    /// The payload of the first helper panic of the current job.
    panic: Mutex<Option<Box<dyn std::any::Any + Send>>>,
}

/// `members − 1` helper threads plus the caller of [`Team::run`].
pub struct Team {
    shared: Arc<Shared>,
    helpers: Vec<JoinHandle<()>>,
}

impl Team {
    /// A team of `members` ≥ 1 (the caller is member 0).
    pub fn new(members: usize) -> std::io::Result<Team> {
        let shared = Arc::new(Shared {
            epoch: AtomicU64::new(0),
            pending: AtomicUsize::new(0),
            job: AtomicPtr::new(std::ptr::null_mut()),
            stop: AtomicBool::new(false),
            parked: AtomicUsize::new(0),
            lock: Mutex::new(()),
            wake: Condvar::new(),
            panic: Mutex::new(None),
        });
        let mut helpers = Vec::new();
        for m in 1..members.max(1) {
            let s = shared.clone();
            helpers.push(
                std::thread::Builder::new()
                    .name(format!("{THREAD_PREFIX}{m}"))
                    .spawn(move || helper(&s, m))?,
            );
        }
        Ok(Team { shared, helpers })
    }

    /// Number of members.
    pub fn members(&self) -> usize {
        self.helpers.len() + 1
    }

    /// Runs `job(m)` for every member `m`, member 0 on this thread, and
    /// returns when all are done. A panic of any member is resumed here.
    pub fn run(&self, job: &(dyn Fn(usize) + Sync)) {
        let s = &*self.shared;
        if self.helpers.is_empty() {
            return job(0);
        }
        let job: Job = job;
        s.job
            .store(&job as *const Job as *mut (), Ordering::Relaxed);
        s.pending.store(self.helpers.len(), Ordering::Relaxed);
        // SeqCst with the helpers' `parked` increment and epoch re-check: a
        // helper either sees the new epoch or is counted here and woken.
        s.epoch.fetch_add(1, Ordering::SeqCst);
        if s.parked.load(Ordering::SeqCst) > 0 {
            let _guard = s.lock.lock().unwrap_or_else(|e| e.into_inner());
            s.wake.notify_all();
        }
        let mine = catch_unwind(AssertUnwindSafe(|| job(0)));
        let mut spins = 0u32;
        while s.pending.load(Ordering::Acquire) != 0 {
            spin(&mut spins);
        }
        if let Err(p) = mine {
            resume_unwind(p);
        }
        if let Some(p) = s.panic.lock().unwrap_or_else(|e| e.into_inner()).take() {
            resume_unwind(p);
        }
    }
}

impl Drop for Team {
    fn drop(&mut self) {
        let s = &*self.shared;
        s.stop.store(true, Ordering::Relaxed);
        s.epoch.fetch_add(1, Ordering::SeqCst);
        {
            let _guard = s.lock.lock().unwrap_or_else(|e| e.into_inner());
            s.wake.notify_all();
        }
        for h in self.helpers.drain(..) {
            let _ = h.join();
        }
    }
}

impl std::fmt::Debug for Team {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Team({} members)", self.members())
    }
}

fn helper(s: &Shared, m: usize) {
    let mut seen = 0;
    loop {
        seen = wait(s, seen);
        if s.stop.load(Ordering::Relaxed) {
            return;
        }
        let ptr = s.job.load(Ordering::Relaxed) as *const Job;
        // SAFETY: `Team::run` published this pointer to a `Job` on its own
        // stack before bumping the epoch (Release, read here with Acquire)
        // and keeps it alive until `pending` reaches zero, which this
        // helper's decrement below is part of.
        let job: Job = unsafe { *ptr };
        if let Err(p) = catch_unwind(AssertUnwindSafe(|| job(m))) {
            let mut first = s.panic.lock().unwrap_or_else(|e| e.into_inner());
            first.get_or_insert(p);
        }
        s.pending.fetch_sub(1, Ordering::Release);
    }
}

/// One turn of a busy wait. Every 256th turn yields the core, so a team
/// sharing cores with other busy threads (sweep jobs of several threads
/// each, say) still lets the thread it waits for run.
#[inline(always)]
fn spin(spins: &mut u32) {
    *spins = spins.wrapping_add(1);
    if spins.is_multiple_of(256) {
        std::thread::yield_now();
    } else {
        std::hint::spin_loop();
    }
}

/// Waits until the epoch moves past `seen`: spins for [`SPIN`], then parks.
fn wait(s: &Shared, seen: u64) -> u64 {
    let start = Instant::now();
    let mut spins = 0u32;
    loop {
        let e = s.epoch.load(Ordering::Acquire);
        if e != seen {
            return e;
        }
        spin(&mut spins);
        if spins.is_multiple_of(1024) && start.elapsed() > SPIN {
            break;
        }
    }
    let mut guard = s.lock.lock().unwrap_or_else(|e| e.into_inner());
    s.parked.fetch_add(1, Ordering::SeqCst);
    loop {
        let e = s.epoch.load(Ordering::SeqCst);
        if e != seen {
            s.parked.fetch_sub(1, Ordering::SeqCst);
            return e;
        }
        guard = s.wake.wait(guard).unwrap_or_else(|e| e.into_inner());
    }
}

/// Most blocks a phase is cut into.
pub const MAX_BLOCKS: usize = 16;

/// How late each block of a phase started after the phase was handed out,
/// and how long it ran, summed over the phases clocked (ns): a diagnostic
/// of how evenly the members share a phase, which `grainlab bench`
/// reports. Reads no result and changes none.
#[derive(Debug, Default)]
pub struct BlockClock {
    phases: AtomicU64,
    /// Blocks the phases were cut into (the most of any).
    blocks: AtomicUsize,
    start: [AtomicU64; MAX_BLOCKS],
    work: [AtomicU64; MAX_BLOCKS],
    /// Each block's phases counted by how late it started: below each of
    /// [`START_EDGES_US`] in turn, and the last at or past them all.
    starts: [[AtomicU64; START_EDGES_US.len() + 1]; MAX_BLOCKS],
}

/// The edges (µs) of [`BlockClock::start_counts`].
pub const START_EDGES_US: [u64; 9] = [1, 2, 5, 10, 20, 50, 100, 200, 500];

impl BlockClock {
    /// The phases clocked.
    pub fn phases(&self) -> u64 {
        self.phases.load(Ordering::Relaxed)
    }

    /// Each block's mean start and work per phase (µs).
    pub fn mean_us(&self) -> Vec<(f64, f64)> {
        let n = self.phases().max(1) as f64;
        let us = |a: &AtomicU64| a.load(Ordering::Relaxed) as f64 / n / 1e3;
        let blocks = self.blocks.load(Ordering::Relaxed);
        (0..blocks)
            .map(|b| (us(&self.start[b]), us(&self.work[b])))
            .collect()
    }

    /// Each block's phases by how late it started (see [`START_EDGES_US`]).
    pub fn start_counts(&self) -> Vec<Vec<u64>> {
        let blocks = self.blocks.load(Ordering::Relaxed);
        let count = |c: &[AtomicU64]| c.iter().map(|n| n.load(Ordering::Relaxed)).collect();
        self.starts[..blocks].iter().map(|c| count(c)).collect()
    }
}

/// Cuts the first `n` elements off `rest`, which keeps the others: how a
/// phase hands each block its part of a per-disk or per-pair array.
pub fn take_front<'a, T>(rest: &mut &'a mut [T], n: usize) -> &'a mut [T] {
    let (front, back) = std::mem::take(rest).split_at_mut(n);
    *rest = back;
    front
}

/// Runs `work(b, part)` on each of the (at most [`MAX_BLOCKS`]) `parts` of
/// a phase, block `b`, and folds the results in block order with `join`.
/// With a team, member `m` takes blocks `m`, `m + members`, …, and `clock`
/// (when given) times each block; without one, the blocks run in order on
/// this thread.
pub fn blocks<P: Send, R: Send>(
    team: Option<&Team>,
    clock: Option<&BlockClock>,
    parts: impl Iterator<Item = P>,
    work: impl Fn(usize, P) -> R + Sync,
    join: impl Fn(R, R) -> R,
) -> Option<R> {
    let Some(team) = team else {
        return parts.enumerate().map(|(b, p)| work(b, p)).reduce(join);
    };
    let mut slots: [Mutex<(Option<P>, Option<R>)>; MAX_BLOCKS] =
        std::array::from_fn(|_| Mutex::new((None, None)));
    let mut n = 0;
    for p in parts {
        assert!(n < MAX_BLOCKS, "a phase of more than {MAX_BLOCKS} blocks");
        slots[n].get_mut().unwrap_or_else(|e| e.into_inner()).0 = Some(p);
        n += 1;
    }
    let members = team.members();
    let clock = clock.map(|c| (c, Instant::now()));
    team.run(&|m| {
        for (b, slot) in slots[..n].iter().enumerate().skip(m).step_by(members) {
            let mut slot = slot.lock().unwrap_or_else(|e| e.into_inner());
            if let Some(p) = slot.0.take() {
                let Some((c, handed_out)) = clock else {
                    slot.1 = Some(work(b, p));
                    continue;
                };
                let start = handed_out.elapsed();
                slot.1 = Some(work(b, p));
                let ns = |d: Duration| d.as_nanos() as u64;
                c.start[b].fetch_add(ns(start), Ordering::Relaxed);
                let late = START_EDGES_US.partition_point(|&e| start.as_micros() as u64 >= e);
                c.starts[b][late].fetch_add(1, Ordering::Relaxed);
                c.work[b].fetch_add(ns(handed_out.elapsed() - start), Ordering::Relaxed);
            }
        }
    });
    if let Some((c, _)) = clock {
        c.phases.fetch_add(1, Ordering::Relaxed);
        c.blocks.fetch_max(n, Ordering::Relaxed);
    }
    slots
        .into_iter()
        .take(n)
        .filter_map(|s| s.into_inner().unwrap_or_else(|e| e.into_inner()).1)
        .reduce(join)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_member_runs_once_per_job() {
        let team = Team::new(3).unwrap();
        let hits: Vec<AtomicUsize> = (0..3).map(|_| AtomicUsize::new(0)).collect();
        for _ in 0..1000 {
            team.run(&|m| {
                hits[m].fetch_add(1, Ordering::Relaxed);
            });
        }
        // Parked helpers wake up too.
        std::thread::sleep(SPIN * 4);
        team.run(&|m| {
            hits[m].fetch_add(1, Ordering::Relaxed);
        });
        for h in &hits {
            assert_eq!(h.load(Ordering::Relaxed), 1001);
        }
    }

    #[test]
    fn blocks_fold_in_block_order_with_or_without_a_team() {
        let team = Team::new(2).unwrap();
        for t in [None, Some(&team)] {
            let mut data = vec![0u64; 10];
            let parts = data.chunks_mut(2);
            let clock = BlockClock::default();
            let r = blocks(
                t,
                Some(&clock),
                parts,
                |b, c: &mut [u64]| {
                    c.fill(b as u64);
                    vec![b]
                },
                |mut a, b| {
                    a.extend(b);
                    a
                },
            );
            assert_eq!(r, Some(vec![0, 1, 2, 3, 4]));
            assert_eq!(data, [0, 0, 1, 1, 2, 2, 3, 3, 4, 4]);
            // Only a team's blocks are clocked: all five of them, once.
            let times = clock.mean_us();
            assert_eq!(clock.phases(), t.is_some() as u64);
            assert_eq!(times.len(), if t.is_some() { 5 } else { 0 });
            assert!(
                times.iter().all(|&(s, w)| s >= 0.0 && w >= 0.0),
                "{times:?}"
            );
        }
    }

    #[test]
    fn a_helper_panic_reaches_the_caller() {
        let team = Team::new(2).unwrap();
        let r = catch_unwind(AssertUnwindSafe(|| {
            team.run(&|m| {
                if m == 1 {
                    panic!("member one fails");
                }
            })
        }));
        let p = r.unwrap_err();
        assert_eq!(p.downcast_ref::<&str>(), Some(&"member one fails"));
        // The team still works afterwards.
        let n = AtomicUsize::new(0);
        team.run(&|_| {
            n.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(n.load(Ordering::Relaxed), 2);
    }
}
