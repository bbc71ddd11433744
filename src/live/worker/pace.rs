//! The worker's pacing: slow motion at a set real-time factor, and the
//! "run to" keys (the next load reversal, the end of the stage) that run
//! at full speed and pause exactly there.

use super::*;

/// Where a "run to" key stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Goal {
    /// The next load reversal after `reversals` in stage `stage`, or the
    /// first of a cyclic stage still to come.
    Reversal { stage: usize, reversals: u32 },
    /// The end of stage `stage`.
    StageEnd { stage: usize },
}

/// How many steps [`Worker::advance`] runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Steps {
    /// A chunk sized to about 10 ms, stopping at a pause.
    Chunk,
    /// Up to `n`, stopping at a pause.
    UpTo(u64),
    /// Up to `n`, stopping at the end of the current stage.
    InStage(u64),
    /// `n` while waiting for an increment, the walls holding it.
    Held(u64),
}

impl Worker {
    /// Slow motion: the steps that keep simulated time at `rtf` times the
    /// wall clock since the pace was set, at most a chunk. Returns how long
    /// to wait for the next step when none is due yet.
    pub(super) fn advance_paced(&mut self, rtf: Real) -> Option<Duration> {
        let (t, dt) = {
            let run = self.run.as_ref()?;
            (run.total_time(), run.sim().dt())
        };
        let (wall0, sim0) = *self.pace_anchor.get_or_insert((Instant::now(), t));
        let ahead = sim0 + wall0.elapsed().as_secs_f64() * rtf - t;
        let due = (ahead / dt).floor();
        if due < 1.0 {
            // Sleep on the command channel until the next step is due.
            let s = ((dt - ahead) / rtf).clamp(1e-3, 0.05);
            return Some(Duration::from_secs_f64(s));
        }
        self.advance(Steps::UpTo((due as u64).min(self.chunk)));
        if due as u64 > 4 * self.chunk {
            // Behind the pace (a slow machine): do not race to catch up.
            self.pace_anchor = None;
        }
        None
    }

    /// Runs towards `goal` for about 10 ms, exactly to it: one step at a
    /// time to a reversal, or to the end of the stage; pauses there.
    pub(super) fn advance_to(&mut self, goal: Goal) {
        let t0 = Instant::now();
        while t0.elapsed().as_secs_f64() < 0.01 {
            match goal {
                Goal::Reversal { .. } => self.advance(Steps::UpTo(1)),
                Goal::StageEnd { .. } => self.advance(Steps::InStage(self.chunk)),
            }
            let Some(run) = self.run.as_ref() else {
                return;
            };
            let reached = match goal {
                Goal::Reversal { stage, reversals } if run.cycling() => {
                    let before = if run.current() == stage { reversals } else { 0 };
                    run.reversals() > before
                }
                // Cycling ended (or none is left to come): stop there.
                Goal::Reversal { .. } => run.liquefaction().is_some() || run.next_csr().is_none(),
                Goal::StageEnd { stage } => run.current() != stage,
            };
            let text = if reached {
                match goal {
                    Goal::Reversal { .. } if run.cycling() => format!(
                        "paused at reversal {} (N = {:.1})",
                        run.reversals(),
                        run.cycles()
                    ),
                    Goal::Reversal { .. } => "paused: cycling ended before a reversal".into(),
                    Goal::StageEnd { stage } => {
                        format!("paused at the end of stage {}", stage + 1)
                    }
                }
            } else if self.phase != Phase::Running {
                "stopped: the run is waiting or has ended".into()
            } else {
                continue;
            };
            self.goal = None;
            self.paused = self.phase == Phase::Running;
            self.pace_anchor = None;
            self.info(EventKind::Info, text);
            return;
        }
    }

    /// Starts a "run to": the next reversal (`reversal`) or the end of the
    /// current stage; refused, saying why, when there is none.
    pub(super) fn set_goal(&mut self, reversal: bool) {
        let Some(run) = self.run.as_ref() else {
            return self.info(EventKind::Info, "no sample");
        };
        if !matches!(self.phase, Phase::Running) {
            let t = match self.phase {
                Phase::WaitingForIncrement => "waiting for an increment: press i first",
                _ => "the run has ended",
            };
            return self.info(EventKind::Info, t);
        }
        let stage = run.current();
        let goal = if reversal {
            if !run.cycling() && run.next_csr().is_none() {
                return self.info(
                    EventKind::Info,
                    "no load reversal ahead: the run has no cyclic stage (u queues one)",
                );
            }
            Goal::Reversal {
                stage,
                reversals: run.reversals(),
            }
        } else {
            Goal::StageEnd { stage }
        };
        let t = match goal {
            Goal::Reversal { .. } => "running to the next reversal".to_string(),
            Goal::StageEnd { .. } => {
                format!(
                    "running to the end of stage {} ({})",
                    stage + 1,
                    run.stage_name()
                )
            }
        };
        self.goal = Some(goal);
        self.paused = false;
        self.info(EventKind::Info, t);
    }
}
