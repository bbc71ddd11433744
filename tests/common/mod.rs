//! Scene builders shared by the contract tests.
#![allow(dead_code)]

use grainlab::model::{DiskShape, Walls};
use grainlab::params::{Params, TimeStep};
use grainlab::{GrainSpec, Scene, Simulation, Vec2};

/// SplitMix64: a tiny seeded generator for test scenes.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Parameters for dynamics tests: no local damping, a fixed step.
pub fn dynamic_params(dt: f64) -> Params {
    Params {
        local_damping: 0.0,
        dt: TimeStep::Fixed(dt),
        ..Params::default()
    }
}

/// A 3-disk L-shaped clump of size ~`r`.
pub fn l_clump(r: f64) -> Vec<DiskShape> {
    vec![
        DiskShape {
            offset: Vec2::new(0.0, 0.0),
            radius: r,
        },
        DiskShape {
            offset: Vec2::new(1.2 * r, 0.0),
            radius: 0.7 * r,
        },
        DiskShape {
            offset: Vec2::new(0.0, 1.3 * r),
            radius: 0.6 * r,
        },
    ]
}

/// A dense, jammed random sample in a box under gravity: `n` grains on a
/// jittered lattice with random velocities, every third one a clump, with
/// friction, damping, side walls closing in at 0.5 m/s and a servo on the
/// top wall. Neighbour lists are rebuilt and contacts made and broken.
pub fn settling_scene(n: usize, seed: u64, threads: usize) -> Scene {
    let mut rng = Rng(seed);
    let r = 2e-4;
    let cols = (n as f64).sqrt().ceil() as usize;
    let pitch = 2.0 * r;
    let width = cols as f64 * pitch;
    let mut grains = Vec::new();
    for k in 0..n {
        let (cx, cy) = ((k % cols) as f64 + 0.5, (k / cols) as f64 + 0.5);
        let pos = Vec2::new(
            cx * pitch + rng.uniform(-0.02, 0.02) * r,
            cy * pitch + rng.uniform(-0.02, 0.02) * r,
        );
        let scale = rng.uniform(1.0, 1.04);
        let spec = if k % 3 == 0 {
            GrainSpec::clump(l_clump(0.55 * scale * r), pos)
                .rotated(rng.uniform(0.0, std::f64::consts::TAU))
        } else {
            GrainSpec::disk(pos, scale * r)
        };
        grains.push(spec.with_velocity(Vec2::new(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3))));
    }
    let height = (n / cols + 1) as f64 * pitch;
    let mut walls = Walls::new([0.0, width, 0.0, height]).unwrap();
    walls.drive[0] = grainlab::model::WallDrive::Velocity(0.5);
    walls.drive[1] = grainlab::model::WallDrive::Velocity(0.5);
    walls.drive[3] = grainlab::model::WallDrive::Servo(grainlab::model::Servo {
        target: 2e4,
        gain: 0.5,
        max_speed: 0.5,
    });
    Scene {
        params: Params {
            gravity: Vec2::new(0.0, -9.81),
            damping: grainlab::params::NormalDamping::Beta(0.2),
            threads,
            ..Params::default()
        },
        grains,
        boundary: Some(walls.into()),
    }
}

/// [`settling_scene`] in a periodic cell of the same box, without gravity
/// (a cell has no up), both axes servo-controlled to 20 kPa.
pub fn periodic_scene(n: usize, seed: u64, threads: usize) -> Scene {
    let mut scene = settling_scene(n, seed, threads);
    let Some(grainlab::model::Boundary::Walls(w)) = scene.boundary.take() else {
        panic!("a walled scene");
    };
    let cell = grainlab::model::Cell::rectangle(w.width(), w.height()).unwrap();
    let mut boundary = grainlab::model::Boundary::Cell(cell);
    grainlab::control::Drive::Servo {
        target: 2e4,
        max_speed: 0.5,
    }
    .apply(&mut boundary, 0.0);
    scene.boundary = Some(boundary);
    scene.params.gravity = Vec2::zeros();
    scene
}

/// A square lattice of `n × n` equal disks of radius `r` overlapping their
/// neighbours by `overlap`, the box walls touching the outer disks with the
/// same overlap.
pub fn square_lattice(n: usize, r: f64, overlap: f64, params: Params) -> Scene {
    let pitch = 2.0 * r - overlap;
    let mut grains = Vec::new();
    for i in 0..n {
        for j in 0..n {
            grains.push(GrainSpec::disk(
                Vec2::new(
                    r - overlap + i as f64 * pitch,
                    r - overlap + j as f64 * pitch,
                ),
                r,
            ));
        }
    }
    let side = 2.0 * (r - overlap) + (n - 1) as f64 * pitch;
    Scene {
        params,
        grains,
        boundary: Some(Walls::new([0.0, side, 0.0, side]).unwrap().into()),
    }
}

/// Every grain's state as bits, for exact comparisons.
pub fn state_bits(sim: &Simulation) -> Vec<u64> {
    let mut v = Vec::new();
    for s in &sim.grains().state {
        for x in [s.pos.x, s.pos.y, s.vel.x, s.vel.y, s.theta, s.omega] {
            v.push(x.to_bits());
        }
    }
    for c in &sim.contacts().pairs {
        v.push(c.hist.to_bits());
    }
    if let Some(w) = sim.walls() {
        for x in w.pos {
            v.push(x.to_bits());
        }
    }
    if let Some(c) = sim.cell() {
        for x in c.h.iter().chain(c.stress.iter()) {
            v.push(x.to_bits());
        }
    }
    v.push(sim.dt().to_bits());
    v
}

/// Starts `cmd`, waits until a line of its stderr satisfies `ready`, sends
/// it SIGINT (as Ctrl-C) and waits for it to end. Returns its exit code
/// and its whole stderr.
pub fn interrupt_when(
    cmd: &mut std::process::Command,
    ready: impl Fn(&str) -> bool,
) -> (Option<i32>, String) {
    use std::io::{BufRead, BufReader, Read};
    use std::process::Stdio;
    let mut child = cmd
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut seen = String::new();
    loop {
        let mut line = String::new();
        assert!(
            err.read_line(&mut line).unwrap() > 0,
            "it ended before it was ready: {seen}"
        );
        seen.push_str(&line);
        if ready(&line) {
            break;
        }
    }
    let kill = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    err.read_to_string(&mut seen).unwrap();
    (child.wait().unwrap().code(), seen)
}

/// The JSON of a checkpoint without its wall-clock times (which differ
/// between any two runs) and so without the checksum of its body.
pub fn physics(text: &str) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.remove("wall_s");
                m.remove("sha256");
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    strip(&mut v);
    v
}

/// Runs the `grainlab` binary with `args` and the shipped shape library:
/// its exit code and its stderr then stdout (progress goes to stderr, the
/// closing line to stdout: both are read).
pub fn grainlab_cli(args: &[&str]) -> (Option<i32>, String) {
    let lib = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shape_library");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_grainlab"))
        .args(args)
        .arg("--library")
        .arg(lib)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stderr),
        String::from_utf8_lossy(&out.stdout)
    );
    (out.status.code(), text)
}

/// [`grainlab_cli`] that must succeed: its output.
pub fn grainlab_ok(args: &[&str]) -> String {
    let (code, text) = grainlab_cli(args);
    assert_eq!(code, Some(0), "{args:?}: {text}");
    text
}
