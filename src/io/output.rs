//! Run outputs, each written atomically (a temporary file, then renamed):
//! `history.csv` (SPEC §7), `summary.json`, the final state
//! (`final_state.json`, a resumable checkpoint, and `final_packing.csv` with
//! its `.box`), `sample.svg` with force chains (thickness ∝ force, the
//! paper's Fig. 8) and, on request, `final.vtk` for ParaView.

use crate::math::Real;
use crate::model::WallSide;
use crate::protocol::{history, Run};
use crate::sim::Simulation;
use std::fmt::Write as _;
use std::path::Path;

/// Writes `text` to `path` atomically.
pub fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, path)
}

/// `history.csv`.
pub fn history_csv(run: &Run) -> String {
    let mut s = String::from(history::HEADER);
    s.push('\n');
    for r in run.history() {
        s.push_str(&r.csv());
        s.push('\n');
    }
    s
}

/// The packing of the final state: `x,y,r,grain` and its box.
pub fn packing_csv(sim: &Simulation) -> (String, Option<String>) {
    let mut s = String::from("x,y,r,grain\n");
    for (k, d) in sim.disks().kin.iter().enumerate() {
        let _ = writeln!(s, "{},{},{},{}", d.p.x, d.p.y, d.r, sim.disks().grain[k]);
    }
    let bx = sim
        .walls()
        .map(|w| format!("{} {} {} {}\n", w.pos[0], w.pos[1], w.pos[2], w.pos[3]));
    (s, bx)
}

/// The sample as SVG: grains (their disks), walls and force chains, each
/// grain–grain contact a line between the two grain centres through the
/// contact point, as thick as its force relative to the strongest.
pub fn sample_svg(sim: &Simulation, title: &str) -> String {
    let (w, h) = sim.walls().map_or((1.0, 1.0), |w| (w.width(), w.height()));
    let (x0, y0) = sim.walls().map_or((0.0, 0.0), |w| (w.pos[0], w.pos[2]));
    let px = 640.0 / w.max(h);
    let (sw, sh) = (w * px + 20.0, h * px + 40.0);
    let tx = |x: Real| 10.0 + (x - x0) * px;
    let ty = |y: Real| 30.0 + (h - (y - y0)) * px;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{sw:.0}" height="{sh:.0}" viewBox="0 0 {sw:.0} {sh:.0}">"#
    );
    let _ = writeln!(
        s,
        r#"<rect width="100%" height="100%" fill="white"/><text x="10" y="20" font-family="sans-serif" font-size="13">{}</text>"#,
        title.replace('&', "&amp;").replace('<', "&lt;")
    );
    let _ = writeln!(
        s,
        r##"<rect x="10" y="30" width="{:.2}" height="{:.2}" fill="none" stroke="#333" stroke-width="2"/>"##,
        w * px,
        h * px
    );
    let kin = &sim.disks().kin;
    for d in kin {
        let _ = writeln!(
            s,
            r##"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" fill="#d9c9a3" fill-opacity="0.55" stroke="#a08a5a" stroke-width="0.4"/>"##,
            tx(d.p.x),
            ty(d.p.y),
            d.r * px
        );
    }
    let contacts: Vec<_> = sim.pair_contacts().collect();
    let fmax = contacts
        .iter()
        .map(|c| c.force_on_a.norm())
        .fold(0.0, Real::max)
        .max(1e-300);
    let states = &sim.grains().state;
    for c in &contacts {
        let f = c.force_on_a.norm() / fmax;
        if f < 0.05 {
            continue;
        }
        let (a, b) = (
            states[c.grain_a as usize].pos,
            states[c.grain_b as usize].pos,
        );
        let _ = writeln!(
            s,
            r##"<polyline points="{:.2},{:.2} {:.2},{:.2} {:.2},{:.2}" fill="none" stroke="#b0202a" stroke-opacity="0.85" stroke-width="{:.2}"/>"##,
            tx(a.x),
            ty(a.y),
            tx(c.point.x),
            ty(c.point.y),
            tx(b.x),
            ty(b.y),
            0.3 + 4.0 * f
        );
    }
    s.push_str("</svg>\n");
    s
}

/// Legacy VTK polydata: disks as points (radius, grain), grain–grain
/// contacts as lines (normal force).
pub fn vtk(sim: &Simulation) -> String {
    let kin = &sim.disks().kin;
    let contacts: Vec<_> = sim.pair_contacts().collect();
    let mut s =
        String::from("# vtk DataFile Version 3.0\ngrainlab state\nASCII\nDATASET POLYDATA\n");
    let _ = writeln!(s, "POINTS {} double", kin.len());
    for d in kin {
        let _ = writeln!(s, "{} {} 0", d.p.x, d.p.y);
    }
    let _ = writeln!(s, "LINES {} {}", contacts.len(), 3 * contacts.len());
    for c in &contacts {
        let _ = writeln!(s, "2 {} {}", c.disk_a, c.disk_b);
    }
    let _ = writeln!(
        s,
        "POINT_DATA {}\nSCALARS radius double 1\nLOOKUP_TABLE default",
        kin.len()
    );
    for d in kin {
        let _ = writeln!(s, "{}", d.r);
    }
    let _ = writeln!(s, "SCALARS grain int 1\nLOOKUP_TABLE default");
    for g in &sim.disks().grain {
        let _ = writeln!(s, "{g}");
    }
    let _ = writeln!(
        s,
        "CELL_DATA {}\nSCALARS normal_force double 1\nLOOKUP_TABLE default",
        contacts.len()
    );
    for c in &contacts {
        let _ = writeln!(s, "{}", c.normal_force);
    }
    s
}

/// The summary of a run.
pub fn summary(
    run: &Run,
    preset_name: &str,
    preset_path: &str,
    seed: u64,
    status: &str,
    wall_s: f64,
) -> serde_json::Value {
    let sim = run.sim();
    let stresses = crate::measure::wall_stresses(sim).unwrap_or([0.0; 4]);
    serde_json::json!({
        "grainlab_version": env!("CARGO_PKG_VERSION"),
        "preset": preset_path,
        "name": preset_name,
        "seed": seed,
        "status": status,
        "steps": run.total_steps(),
        "simulated_time_s": run.total_time(),
        "wall_s": wall_s,
        "grains": sim.grains().len(),
        "disks": sim.disks().len(),
        "p0": run.p0(),
        "e": crate::measure::void_ratio(sim),
        "e_interior": run.interior_void_ratio(),
        "z": crate::measure::coordination(sim).z,
        "fabric": crate::measure::fabric(sim),
        "wall_stresses": WallSide::ALL.iter().zip(stresses).map(|(w, s)| (w.name(), s)).collect::<std::collections::BTreeMap<_, _>>(),
        "stages": run.results(),
        "liquefaction": run.liquefaction(),
        "undrained": run.undrained(),
        "events": run.events().iter().filter(|e| e.in_summary()).map(|e| e.to_string()).collect::<Vec<_>>(),
    })
}
