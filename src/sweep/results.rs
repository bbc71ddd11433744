//! Sweep results: the job directories read back into outcomes, and
//! `csr_n.csv`, `csr_n_summary.csv`, `crr.csv` (with the undrained strength
//! of the same samples beside each curve), `undrained.csv` and the CSR–N
//! figures written from them.

use crate::io::figures::{self, Axis, Look, Plot, Series};
use crate::io::output::write_atomic;
use crate::io::preset::Preset;
use crate::math::Real;
use crate::protocol::StageSpec;
use std::path::{Path, PathBuf};

/// One row of `csr_n.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Material key.
    pub material: String,
    /// Preparation.
    pub preparation: String,
    /// CSR.
    pub csr: Real,
    /// Seed.
    pub seed: u64,
    /// Void ratio when cycling began.
    pub e0: Real,
    /// Cycles to liquefaction (or run, for `none`).
    pub n: Real,
    /// `R_u`, `strain`, `none`, or `failed: …`.
    pub criterion: String,
}

/// One row of `undrained.csv`: a sample's undrained monotonic shear, its
/// stresses over the consolidation stress p0'.
#[derive(Debug, Clone, PartialEq)]
pub struct UndrainedOutcome {
    /// Material key.
    pub material: String,
    /// Preparation.
    pub preparation: String,
    /// `compression` or `extension`.
    pub direction: String,
    /// Seed.
    pub seed: u64,
    /// Void ratio (box) when shearing began.
    pub e0: Real,
    /// The largest |q| on the path, over p0'.
    pub peak_q: Real,
    /// Shear strain at the peak.
    pub peak_gamma: Real,
    /// The phase transformation: the smallest p' on the path, over p0'.
    pub pt_p: Real,
    /// |q| at the end of the path (γ = 15 %), over p0'.
    pub end_q: Real,
    /// `finished` or `failed: …`.
    pub status: String,
}

/// Everything a sweep's directories hold.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Results {
    /// The cyclic tests.
    pub cyclic: Vec<Outcome>,
    /// The undrained monotonic tests.
    pub undrained: Vec<UndrainedOutcome>,
}

/// Reads the outcome of every job directory under `dirs`.
pub fn collect(dirs: &[PathBuf]) -> Results {
    let mut runs = Vec::new();
    for d in dirs {
        let Ok(rd) = std::fs::read_dir(d) else {
            continue;
        };
        let mut entries: Vec<PathBuf> = rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.join("summary.json").exists())
            .collect();
        entries.sort();
        runs.extend(entries.into_iter().map(|e| (e, String::new())));
    }
    read_runs(&runs)
}

/// Reads the outcome of each run directory, its preparation labelled by
/// its preset's preparation followed by the run's suffix (a study's cell,
/// `_c03`, so that each cell is a curve of its own).
pub fn read_runs(runs: &[(PathBuf, String)]) -> Results {
    let mut out = Results::default();
    for (e, suffix) in runs {
        let Ok(v) = std::fs::read_to_string(e.join("summary.json"))
            .map(|t| serde_json::from_str::<serde_json::Value>(&t).unwrap_or_default())
        else {
            continue;
        };
        let Ok(p) = std::fs::read_to_string(e.join("preset.toml")) else {
            continue;
        };
        let Ok(preset) = toml::from_str::<Preset>(&p) else {
            continue;
        };
        let status = v["status"].as_str().unwrap_or("").to_string();
        let material = preset.sample.material.clone();
        let preparation = format!("{}{suffix}", preset.preparation.label());
        let f = |x: &serde_json::Value| x.as_f64().unwrap_or(Real::NAN);
        for s in &preset.stages {
            match s {
                StageSpec::Cyclic(c) => {
                    let l = &v["liquefaction"];
                    out.cyclic.push(Outcome {
                        material: material.clone(),
                        preparation: preparation.clone(),
                        csr: c.csr,
                        seed: preset.seed,
                        e0: f(&l["e0"]),
                        n: f(&l["cycles"]),
                        criterion: if status == "finished" {
                            l["criterion"].as_str().unwrap_or("none").to_string()
                        } else {
                            status.clone()
                        },
                    })
                }
                StageSpec::Undrained(u) => {
                    let r = &v["undrained"];
                    let p0 = f(&r["p0"]);
                    let stages = v["stages"].as_array();
                    // The last preparation stage's e: where shearing began.
                    let e0 = stages
                        .and_then(|s| s.len().checked_sub(2).and_then(|k| s.get(k)))
                        .map_or(Real::NAN, |s| f(&s["e"]));
                    out.undrained.push(UndrainedOutcome {
                        material: material.clone(),
                        preparation: preparation.clone(),
                        direction: u.direction.name().to_string(),
                        seed: preset.seed,
                        e0,
                        peak_q: f(&r["peak"]["q"]).abs() / p0,
                        peak_gamma: f(&r["peak"]["gamma"]).abs(),
                        pt_p: f(&r["phase_transformation"]["p"]) / p0,
                        end_q: f(&r["end"]["q"]).abs() / p0,
                        status: status.clone(),
                    })
                }
                _ => {}
            }
        }
    }
    out.cyclic.sort_by(|a, b| {
        (&a.material, &a.preparation, a.seed)
            .cmp(&(&b.material, &b.preparation, b.seed))
            .then(a.csr.total_cmp(&b.csr))
    });
    out.undrained.sort_by(|a, b| {
        (&a.material, &a.preparation, &a.direction, a.seed).cmp(&(
            &b.material,
            &b.preparation,
            &b.direction,
            b.seed,
        ))
    });
    out
}

/// Writes `csr_n.csv`, `csr_n_summary.csv`, `crr.csv`, `undrained.csv`
/// and `csr_n_{preparation}.svg` into `into`.
pub fn write_results(results: &Results, into: &Path) -> std::io::Result<()> {
    let outcomes = &results.cyclic;
    let mut csv = String::from("material,preparation,csr,seed,e0,N,criterion\n");
    for o in outcomes {
        csv += &format!(
            "{},{},{},{},{},{},{}\n",
            o.material,
            o.preparation,
            o.csr,
            o.seed,
            o.e0,
            o.n,
            o.criterion.replace(',', ";")
        );
    }
    write_atomic(&into.join("csr_n.csv"), &csv)?;
    write_atomic(&into.join("csr_n_summary.csv"), &summary_csv(outcomes))?;
    write_atomic(&into.join("crr.csv"), &crr_csv(results))?;
    write_atomic(
        &into.join("undrained.csv"),
        &undrained_csv(&results.undrained),
    )?;
    let mut preps: Vec<&str> = outcomes.iter().map(|o| o.preparation.as_str()).collect();
    preps.sort();
    preps.dedup();
    for prep in preps {
        let fig = csr_n_figure(outcomes, prep).map_err(std::io::Error::other)?;
        figures::write(into, &format!("csr_n_{prep}"), &fig)?;
    }
    Ok(())
}

/// N drawn for a test that liquefied before the first reversal (N = 0),
/// which a log axis cannot show.
const N_ZERO_AT: f64 = 0.25;

/// Run-outs at one CSR are drawn this fraction of the largest CSR apart.
const RUN_OUT_STACK: f64 = 0.012;

/// CSR against N of one preparation: a marker per liquefied test, an
/// arrow at the last cycle for each that ran out.
fn csr_n_figure(outcomes: &[Outcome], prep: &str) -> Result<figures::Figure, String> {
    let mut mats: Vec<&str> = outcomes
        .iter()
        .filter(|o| o.preparation == prep)
        .map(|o| o.material.as_str())
        .collect();
    mats.sort();
    mats.dedup();
    let mut series = Vec::new();
    fn of<'a>(
        outcomes: &'a [Outcome],
        prep: &'a str,
        m: &'a str,
    ) -> impl Iterator<Item = &'a Outcome> + 'a {
        outcomes
            .iter()
            .filter(move |o| o.preparation == prep && o.material == m)
    }
    for (k, m) in mats.iter().enumerate() {
        series.push(Series {
            name: m.to_string(),
            points: of(outcomes, prep, m)
                .filter(|o| liquefied(o))
                .map(|o| (o.n.max(N_ZERO_AT), o.csr))
                .collect(),
            colour: figures::COLOURS[k % figures::COLOURS.len()],
            look: Look::Markers(figures::marker(k)),
        });
    }
    // Run-outs share their N (the cycle limit): at one CSR they would lie
    // on each other, so each further one is stacked a little higher.
    let csr_max = outcomes.iter().map(|o| o.csr).fold(0.0, f64::max);
    let step = RUN_OUT_STACK * csr_max.max(1e-3);
    let mut stacked: Vec<(f64, usize)> = Vec::new();
    for (k, m) in mats.iter().enumerate() {
        let out: Vec<(f64, f64)> = of(outcomes, prep, m)
            .filter(|o| o.criterion == "none")
            .map(|o| {
                let i = match stacked.iter_mut().find(|(c, _)| *c == o.csr) {
                    Some((_, count)) => {
                        *count += 1;
                        *count - 1
                    }
                    None => {
                        stacked.push((o.csr, 1));
                        0
                    }
                };
                (o.n.max(N_ZERO_AT), o.csr + i as f64 * step)
            })
            .collect();
        if !out.is_empty() {
            series.push(Series {
                name: String::new(),
                points: out,
                colour: figures::COLOURS[k % figures::COLOURS.len()],
                look: Look::RunOut,
            });
        }
    }
    let nmax = outcomes.iter().map(|o| o.n).fold(1.0, f64::max);
    series.push(Series {
        name: format!("no liquefaction in {nmax:.0} cycles"),
        points: Vec::new(),
        colour: figures::COLOURS[6],
        look: Look::RunOut,
    });
    let stack_max = stacked.iter().map(|s| s.1).max().unwrap_or(1);
    let y_max = (csr_max + stack_max as f64 * step).max(1.15 * csr_max);
    let plot = Plot {
        title: format!("CSR against cycles to liquefaction — {prep}"),
        x: Axis::log("cycles to liquefaction N").range(0.1, 10f64.powf((1.5 * nmax).log10().ceil())),
        y: Axis::linear("CSR = τ_cyc / p0' (–)").range(0.0, y_max.max(1e-3)),
        series,
        notes: vec![
            format!("liquefaction: R_u ≥ 0.9 or |γ| > 15 %; N = 0 (before the first reversal) drawn at {N_ZERO_AT}"),
            "one point per seed; run-outs at one CSR stacked upwards from it".into(),
        ],
    };
    figures::render(&plot, (900, 560))
}

/// Whether an outcome liquefied (by either criterion).
fn liquefied(o: &Outcome) -> bool {
    o.criterion == "R_u" || o.criterion == "strain"
}

/// Whether an outcome is a finished test (liquefied or run out).
fn finished_test(o: &Outcome) -> bool {
    liquefied(o) || o.criterion == "none"
}

/// The (material, preparation) curves, and their CSR groups, in order.
fn groups(outcomes: &[Outcome]) -> Vec<((String, String), Vec<&Outcome>)> {
    let mut out: Vec<((String, String), Vec<&Outcome>)> = Vec::new();
    for o in outcomes.iter().filter(|o| finished_test(o)) {
        let key = (o.material.clone(), o.preparation.clone());
        match out.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push(o),
            None => out.push((key, vec![o])),
        }
    }
    out
}

/// `csr_n_summary.csv`: per (material, preparation, CSR), the runs, how
/// many liquefied, the median and range of N over all runs (a run-out
/// counts with the cycles it ran, a lower bound) and the mean e0.
pub fn summary_csv(outcomes: &[Outcome]) -> String {
    let mut s = String::from(
        "material,preparation,csr,runs,liquefied,fraction_liquefied,N_median,N_min,N_max,e0_mean\n",
    );
    for ((m, p), runs) in groups(outcomes) {
        let mut csrs: Vec<Real> = runs.iter().map(|o| o.csr).collect();
        csrs.sort_by(Real::total_cmp);
        csrs.dedup();
        for csr in csrs {
            let at: Vec<&&Outcome> = runs.iter().filter(|o| o.csr == csr).collect();
            let n: Vec<Real> = at.iter().map(|o| o.n).collect();
            let liq = at.iter().filter(|o| liquefied(o)).count();
            let e0 = at.iter().map(|o| o.e0).sum::<Real>() / at.len() as Real;
            s += &format!(
                "{m},{p},{csr},{},{liq},{:.3},{},{},{},{:.4}\n",
                at.len(),
                liq as Real / at.len() as Real,
                crate::stats::median(&n),
                n.iter().copied().fold(Real::INFINITY, Real::min),
                n.iter().copied().fold(Real::NEG_INFINITY, Real::max),
                e0
            );
        }
    }
    s
}

/// `undrained.csv`: one row per undrained test.
pub fn undrained_csv(rows: &[UndrainedOutcome]) -> String {
    let mut s = String::from(
        "material,preparation,direction,seed,e0,peak_q_p0,peak_gamma,pt_p_p0,end_q_p0,status\n",
    );
    for u in rows {
        s += &format!(
            "{},{},{},{},{},{},{},{},{},{}\n",
            u.material,
            u.preparation,
            u.direction,
            u.seed,
            u.e0,
            u.peak_q,
            u.peak_gamma,
            u.pt_p,
            u.end_q,
            u.status.replace(',', ";")
        );
    }
    s
}

/// The undrained compression strength of a curve's samples: the mean peak
/// q/p0' and phase-transformation p'/p0' over its finished tests, and how
/// many there were.
fn strength(rows: &[UndrainedOutcome], material: &str, preparation: &str) -> (Real, Real, usize) {
    let at: Vec<&UndrainedOutcome> = rows
        .iter()
        .filter(|u| {
            u.material == material
                && u.preparation == preparation
                && u.direction == "compression"
                && u.status == "finished"
        })
        .collect();
    let n = at.len();
    let mean = |f: fn(&UndrainedOutcome) -> Real| at.iter().map(|u| f(u)).sum::<Real>() / n as Real;
    (mean(|u| u.peak_q), mean(|u| u.pt_p), n)
}

/// `crr.csv`: per (material, preparation), the fit `CSR = a·N^(−b)` over
/// the liquefied runs and CRR at N = 15 with its 95 % bootstrap interval
/// (empty fields where fewer than two distinct N liquefied), and beside it
/// the same samples' undrained compression: mean peak q/p0' and phase
/// transformation p'/p0' (empty without undrained tests).
pub fn crr_csv(results: &Results) -> String {
    let mut s = String::from(
        "material,preparation,points,a,b,CRR15,CRR15_lo,CRR15_hi,CRR15_interval,undrained_tests,peak_q_p0,pt_p_p0\n",
    );
    for (k, ((m, p), runs)) in groups(&results.cyclic).into_iter().enumerate() {
        let pts: Vec<(Real, Real)> = runs
            .iter()
            .filter(|o| liquefied(o))
            .map(|o| (o.n.max(0.5), o.csr))
            .collect();
        s += &match crate::stats::resistance(&pts, k as u64 + 1) {
            Some(r) => {
                let interval = match r.interval {
                    Ok((lo, hi)) => format!("{lo:.5},{hi:.5},bootstrap 95 %"),
                    Err(why) => format!(",,none: {why}"),
                };
                format!(
                    "{m},{p},{},{:.5},{:.5},{:.5},{interval}",
                    r.points, r.fit.a, r.fit.b, r.crr
                )
            }
            None => format!(
                "{m},{p},{},,,,,,none: {}",
                pts.len(),
                if pts.is_empty() {
                    "no liquefied run"
                } else {
                    "fewer than 2 distinct N: no fit"
                }
            ),
        };
        s += &match strength(&results.undrained, &m, &p) {
            (_, _, 0) => ",0,,\n".to_string(),
            (q, pt, n) => format!(",{n},{q:.4},{pt:.4}\n"),
        };
    }
    s
}
