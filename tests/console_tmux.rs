//! Contract: the real binary in a real terminal. In tmux at 120×40,
//! `grainlab` with no arguments opens the console on the default preset;
//! it runs, pauses, takes a CSR change, starts cycling, shows force chains
//! and the help, quits on `q`, puts the terminal back, and reports the
//! bytes it wrote and the physics speed. `.ci/run` installs tmux.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// How long any wait on the screen may take: minutes, because a loaded CI
/// machine can be several times slower than a quiet one. Waits end as soon
/// as their condition holds.
const DEADLINE_S: u64 = 600;

struct Tmux {
    socket: String,
}

impl Tmux {
    fn cmd(&self, args: &[&str]) -> String {
        let out = Command::new("tmux")
            .args(["-L", &self.socket])
            .args(args)
            .output()
            .expect("tmux runs (apt-get install tmux; .ci/run installs it)");
        String::from_utf8_lossy(&out.stdout).into_owned()
    }
    fn screen(&self) -> String {
        self.cmd(&["capture-pane", "-p", "-t", "console"])
    }
    fn keys(&self, keys: &[&str]) {
        let mut a = vec!["send-keys", "-t", "console"];
        a.extend_from_slice(keys);
        self.cmd(&a);
    }
    /// Waits until the screen shows `what`; returns the screen.
    fn wait_for(&self, what: &str) -> String {
        let secs = DEADLINE_S;
        let t = Instant::now();
        loop {
            let s = self.screen();
            if s.contains(what) {
                return s;
            }
            assert!(
                t.elapsed() < Duration::from_secs(secs),
                "no {what:?} on screen after {secs} s:\n{s}"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = Command::new("tmux")
            .args(["-L", &self.socket, "kill-server"])
            .output();
    }
}

fn wait_file(p: &Path) -> String {
    let secs = DEADLINE_S;
    let t = Instant::now();
    loop {
        if let Ok(s) = std::fs::read_to_string(p) {
            if !s.is_empty() {
                return s;
            }
        }
        assert!(
            t.elapsed() < Duration::from_secs(secs),
            "{} never written",
            p.display()
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Starts `grainlab ARGS` in a new tmux server at 120×40, in `dir`; after
/// it ends, the shell records its exit code and the terminal's modes.
fn start(name: &str, dir: &Path, env: &str, args: &str) -> Tmux {
    start_at(name, dir, env, args, (120, 40))
}

fn start_at(name: &str, dir: &Path, env: &str, args: &str, (w, h): (u16, u16)) -> Tmux {
    let d = dir.display().to_string();
    let bin = env!("CARGO_BIN_EXE_grainlab");
    let t = Tmux {
        socket: format!("grainlab-{name}-{}", std::process::id()),
    };
    let script = format!(
        "cd {d} && {env} {bin} {args} 2> {d}/stderr; echo $? > {d}/exit; stty -a > {d}/stty; echo shell-after-console; sleep 60"
    );
    t.cmd(&[
        "new-session",
        "-d",
        "-s",
        "console",
        "-x",
        &w.to_string(),
        "-y",
        &h.to_string(),
        "sh",
        "-c",
        &script,
    ]);
    t
}

/// The step count on the status panel (`…  step N`; the log's lines
/// begin with `step N:`).
fn step_on(screen: &str) -> u64 {
    let at = screen.find("  step ").expect("a step count on screen") + 7;
    screen[at..]
        .split(|c: char| !c.is_ascii_digit())
        .next()
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no step count in:\n{screen}"))
}

/// The teaching preset at the smallest size: it opens on a pluviated
/// sample, paused, with its plan; waiting for an increment is a pause in
/// which `n` steps; the plan stays on screen, wrapped.
#[test]
fn teaching_opens_paused_and_says_what_comes_next() {
    let dir = tempfile::tempdir().unwrap();
    let t = start_at(
        "teach",
        dir.path(),
        "",
        "ui teaching_consolidation",
        (80, 24),
    );
    let s = t.wait_for("PAUSED");
    assert!(s.contains("ottawa_rounded · packing"), "{s}");
    assert!(s.contains("68 grains"), "the pluviated sample:\n{s}");
    assert!(
        s.contains("each started by hand (i)"),
        "the plan is on screen:\n{s}"
    );
    assert!(s.contains("step 0 "), "nothing ran while paused:\n{s}");
    t.keys(&["Space"]);
    t.wait_for("WAITING");
    // The first increment waits for i too. The plan line can reach the
    // screen a frame after the pause: wait for it rather than read the
    // first waiting frame.
    t.wait_for("first increment: servo walls to 10 kPa");
    t.keys(&["i"]);
    t.wait_for("next increment: servo walls from 10 to 20 kPa");
    let s = t.wait_for("(press i)");
    let before = step_on(&s);
    t.keys(&["n"]);
    let deadline = Instant::now() + Duration::from_secs(DEADLINE_S);
    loop {
        let s = t.screen();
        if step_on(&s) > before {
            assert!(s.contains("WAITING"), "stepping keeps the wait:\n{s}");
            assert!(s.contains("from 10 to 20 kPa"), "{s}");
            break;
        }
        assert!(Instant::now() < deadline, "n did not step:\n{s}");
        std::thread::sleep(Duration::from_millis(100));
    }
    // i goes on to the next increment, and the console waits again there.
    t.keys(&["i"]);
    t.wait_for("next increment: servo walls from 20 to 30 kPa");
    t.keys(&["q"]);
    assert_eq!(wait_file(&dir.path().join("exit")).trim(), "0");
}

#[test]
fn paused_opens_on_the_first_frame_and_runs_to_a_reversal() {
    let dir = tempfile::tempdir().unwrap();
    let t = start_at(
        "paused",
        dir.path(),
        "",
        "ui teaching_liquefaction --paused",
        (80, 24),
    );
    let s = t.wait_for("PAUSED");
    assert!(s.contains("step 0 "), "nothing ran while paused:\n{s}");
    assert!(s.contains("stage 1/7"), "{s}");
    std::thread::sleep(Duration::from_millis(500));
    let s = t.screen();
    assert!(s.contains("step 0 "), "still the first frame:\n{s}");
    t.keys(&["r"]);
    t.wait_for("paused at reversal 1");
    let s = t.wait_for("PAUSED");
    assert!(s.contains("N 0.50"), "at the first reversal:\n{s}");
    t.keys(&["q"]);
    assert_eq!(wait_file(&dir.path().join("exit")).trim(), "0");
}

#[test]
fn the_console_in_a_real_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let t = start("default", dir.path(), "", "");
    // The first snapshot has arrived once the material is named.
    t.wait_for("Sample: daytona_beach");
    let s = t.wait_for("▶ running");
    assert!(s.contains("Stress path"), "{s}");
    t.keys(&["Space"]);
    t.wait_for("PAUSED");
    t.keys(&["+"]);
    t.wait_for("CSR 0.060");
    t.keys(&["Space"]);
    t.keys(&["u"]);
    // The stress-path title stays once cycling has begun (log lines scroll).
    t.wait_for("(kPa), cyclic shear");
    t.keys(&["f"]);
    t.wait_for("force chains");
    t.keys(&["?"]);
    t.wait_for("any key closes this");
    t.keys(&["x"]);
    let t0 = Instant::now();
    while t.screen().contains("any key closes this") {
        assert!(
            t0.elapsed() < Duration::from_secs(DEADLINE_S),
            "help did not close"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    t.keys(&["q"]);
    let code = wait_file(&dir.path().join("exit"));
    assert_eq!(
        code.trim(),
        "0",
        "exit code; stderr: {:?}",
        std::fs::read_to_string(dir.path().join("stderr"))
    );
    let after = t.wait_for("shell-after-console");
    assert!(
        !after.contains("Stress path"),
        "the alternate screen was left:\n{after}"
    );
    let err = std::fs::read_to_string(dir.path().join("stderr")).unwrap();
    println!("{err}");
    assert!(
        err.contains("grainlab console:") && err.contains("KB/s") && err.contains("steps/s"),
        "{err}"
    );
}

/// The terminal is back in cooked mode with echo on.
fn assert_cooked(dir: &Path) {
    let stty = wait_file(&dir.join("stty"));
    let words: Vec<&str> = stty.split_whitespace().collect();
    assert!(
        words.contains(&"icanon") && words.contains(&"echo"),
        "raw mode left on: {stty}"
    );
}

#[test]
fn a_panic_puts_the_terminal_back_and_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let t = start("panic", dir.path(), "GRAINLAB_TEST_PANIC=1", "");
    let code = wait_file(&dir.path().join("exit"));
    assert_ne!(code.trim(), "0");
    assert_cooked(dir.path());
    let after = t.wait_for("shell-after-console");
    assert!(
        !after.contains("Stress path"),
        "the alternate screen was left:\n{after}"
    );
    let err = std::fs::read_to_string(dir.path().join("stderr")).unwrap();
    assert!(
        err.contains("panics on purpose"),
        "the panic message is lost: {err}"
    );
}
