//! A study's outputs, from its run directories: `runs.csv`, the tidy table
//! (one row per run: its key, material, cell, seed, test, every factor's
//! level, its status and every number of its summary, objects flattened
//! with dots); `cells.csv` (each cell's mean and sd per material, test
//! and response); `contrasts.csv` (the study's material contrast per
//! cell, with its interval); `effects.csv` (each factor's main effect and the two-factor
//! interactions on each of the study's responses, per material and test, with
//! bootstrap 95 % intervals and, for a fraction, the aliases); and
//! `contrast_effects.csv` (the same effects on the material contrast);
//! `design.txt` (factors, cells, generators, defining relation,
//! resolution); with cyclic or undrained tests, the sweep's tables of
//! them (`crr.csv` and the rest), each cell a preparation. All written
//! atomically.

use super::design::{self, Design};
use super::effects::{contrast, effects, weighted_effects};
use super::{Plan, Study};
use crate::io::output::write_atomic;
use crate::math::Real;
use crate::sweep::Test;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Seed of the effects' bootstrap.
const BOOTSTRAP_SEED: u64 = 2024;

/// One run's row: its plan and its summary's numbers (empty when it has
/// not written one).
#[derive(Debug, Clone)]
pub struct Row {
    /// The run.
    pub plan: Plan,
    /// `finished`, `failed: …`, `interrupted` or `missing`.
    pub status: String,
    /// Every number of its summary, flattened (`fabric.rattlers`).
    pub numbers: BTreeMap<String, Real>,
    /// The directory holding it (`None`: missing).
    pub dir: Option<PathBuf>,
}

/// Summary keys left out of the table: lists, text, the wall time (not
/// a result), the seed (a column already).
const SKIPPED: &[&str] = &["stages", "events", "cell", "wall_s", "seed"];

fn flatten(prefix: &str, v: &serde_json::Value, out: &mut BTreeMap<String, Real>) {
    match v {
        serde_json::Value::Number(n) => {
            if let Some(x) = n.as_f64() {
                out.insert(prefix.to_string(), x);
            }
        }
        serde_json::Value::Bool(b) => {
            out.insert(prefix.to_string(), Real::from(u8::from(*b)));
        }
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                if !SKIPPED.contains(&k.as_str()) {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    flatten(&key, x, out);
                }
            }
        }
        _ => {}
    }
}

/// The rows of every planned run found in any of `dirs` (the first that
/// holds its summary).
pub fn collect(study: &Study, dirs: &[&Path]) -> Vec<Row> {
    study
        .plan()
        .into_iter()
        .map(|plan| {
            let found = dirs.iter().find_map(|d| {
                let dir = d.join(&plan.key);
                let t = std::fs::read_to_string(dir.join("summary.json")).ok()?;
                Some((dir, serde_json::from_str::<serde_json::Value>(&t).ok()?))
            });
            let (status, numbers, dir) = match found {
                None => ("missing".to_string(), BTreeMap::new(), None),
                Some((dir, v)) => {
                    let mut n = BTreeMap::new();
                    flatten("", &v, &mut n);
                    let status = v["status"].as_str().unwrap_or("unknown").to_string();
                    (status, n, Some(dir))
                }
            };
            Row {
                plan,
                status,
                numbers,
                dir,
            }
        })
        .collect()
}

fn test_label(t: Test) -> String {
    match t {
        Test::Cyclic(c) => format!("csr {c:.3}"),
        Test::Undrained(d) => format!("undrained {}", d.name()),
        Test::Preset => "preparation".into(),
    }
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `runs.csv`.
pub fn runs_csv(study: &Study, rows: &[Row]) -> String {
    let columns: BTreeSet<&String> = rows.iter().flat_map(|r| r.numbers.keys()).collect();
    let mut s = String::from("key,material,cell,seed,test");
    for f in &study.spec.factors {
        s += &format!(",{}", quote(&f.field));
    }
    s += ",status";
    for c in &columns {
        s += &format!(",{c}");
    }
    s.push('\n');
    for r in rows {
        let p = &r.plan;
        s += &format!(
            "{},{},{},{},{}",
            p.key,
            p.material,
            p.cell,
            p.seed,
            test_label(p.test)
        );
        for f in 0..study.spec.factors.len() {
            s += &format!(",{}", quote(&study.level_text(f, p.cell)));
        }
        s += &format!(",{}", quote(&r.status));
        for c in &columns {
            s.push(',');
            if let Some(x) = r.numbers.get(*c) {
                s += &format!("{x}");
            }
        }
        s.push('\n');
    }
    s
}

/// The (material, test) groups of the rows, in their order.
fn groups(rows: &[Row]) -> Vec<(String, Test)> {
    let mut out: Vec<(String, Test)> = Vec::new();
    for r in rows {
        let g = (r.plan.material.clone(), r.plan.test);
        if !out.contains(&g) {
            out.push(g);
        }
    }
    out
}

/// The finished runs' values of `response` for `material` and `test` in
/// `cell` (any cell: `None`).
fn values(
    rows: &[Row],
    material: &str,
    test: Test,
    cell: Option<usize>,
    response: &str,
) -> Vec<(usize, Real)> {
    rows.iter()
        .filter(|r| r.plan.material == material && r.plan.test == test && r.status == "finished")
        .filter(|r| cell.is_none_or(|c| r.plan.cell == c))
        .filter_map(|r| Some((r.plan.cell, *r.numbers.get(response)?)))
        .collect()
}

/// Why a study has no effects, if it has none: no factors, or a factor
/// of more than two levels.
fn no_effects(study: &Study) -> Option<&'static str> {
    let f = &study.spec.factors;
    if f.is_empty() {
        Some("# a study without factors has no effects\n")
    } else if f.iter().any(|f| f.levels.len() != 2) {
        Some("# effects are estimated for two-level factors only\n")
    } else {
        None
    }
}

/// The lines of `effects`, each after `head`, `runs` the runs behind them.
fn effect_lines(
    study: &Study,
    head: &str,
    list: Vec<super::effects::Effect>,
    runs: usize,
) -> String {
    let spec = &study.spec;
    let mut s = String::new();
    for e in list {
        let fields = e
            .factors
            .iter()
            .map(|&i| spec.factors[i].field.as_str())
            .collect::<Vec<_>>()
            .join(" x ");
        let aliases = study
            .design
            .aliases(&e.factors)
            .iter()
            .map(design::word)
            .collect::<Vec<_>>()
            .join(" = ");
        s += &format!(
            "{head},{},{},{},{},{},{runs},{aliases}\n",
            design::word(&e.factors),
            quote(&fields),
            e.estimate,
            e.interval.0,
            e.interval.1,
        );
    }
    s
}

/// `effects.csv`: per material, test and response, the effects (two-level
/// studies only: otherwise a line saying why).
pub fn effects_csv(study: &Study, rows: &[Row]) -> String {
    let mut s =
        String::from("material,test,response,effect,fields,estimate,lo95,hi95,runs,aliases\n");
    if let Some(why) = no_effects(study) {
        return s + why;
    }
    for (material, test) in groups(rows) {
        for response in &study.spec.responses {
            let runs = values(rows, &material, test, None, response);
            let head = format!("{},{},{}", material, quote(&test_label(test)), response);
            match effects(&study.cells, &runs, BOOTSTRAP_SEED) {
                None => {
                    s += &format!(
                        "{head},,,,,,{},\"some cell has no finished run\"\n",
                        runs.len()
                    )
                }
                Some(list) => s += &effect_lines(study, &head, list, runs.len()),
            }
        }
    }
    s
}

/// `contrast_effects.csv`: with a `[contrast]`, per test and response,
/// every main effect and two-factor interaction on the contrast itself
/// (each cell's plus materials' mean minus its minus ones'): which factors
/// drive it, with bootstrap intervals resampling each material's runs in
/// each cell, and the aliases.
pub fn contrast_effects_csv(study: &Study, rows: &[Row]) -> String {
    let mut s = String::from("test,response,effect,fields,estimate,lo95,hi95,runs,aliases\n");
    let Some(c) = &study.spec.contrast else {
        return s;
    };
    if let Some(why) = no_effects(study) {
        return s + why;
    }
    let mut tests: Vec<Test> = Vec::new();
    for r in rows {
        if !tests.contains(&r.plan.test) {
            tests.push(r.plan.test);
        }
    }
    for &test in &tests {
        for response in &study.spec.responses {
            let head = format!("{},{response}", quote(&test_label(test)));
            let side = |ms: &[String], w: Real, cell: usize| -> Vec<(Real, Vec<Real>)> {
                ms.iter()
                    .map(|m| {
                        let v = values(rows, m, test, Some(cell), response);
                        (
                            w,
                            v.into_iter()
                                .map(|x| x.1)
                                .filter(|y| y.is_finite())
                                .collect(),
                        )
                    })
                    .collect()
            };
            let groups: Vec<Vec<(Real, Vec<Real>)>> = (0..study.cells.len())
                .map(|cell| {
                    let mut g = side(&c.plus, 1.0 / c.plus.len() as Real, cell);
                    g.extend(side(&c.minus, -1.0 / c.minus.len() as Real, cell));
                    g
                })
                .collect();
            let runs: usize = groups.iter().flatten().map(|(_, v)| v.len()).sum();
            match weighted_effects(&study.cells, &groups, BOOTSTRAP_SEED) {
                None => {
                    s += &format!(
                        "{head},,,,,,{runs},\"some material has no finished run in some cell\"\n"
                    )
                }
                Some(list) => s += &effect_lines(study, &head, list, runs),
            }
        }
    }
    s
}

/// `cells.csv`: per material, test, cell and response, the finished
/// runs, their mean and standard deviation.
pub fn cells_csv(study: &Study, rows: &[Row]) -> String {
    let mut s = String::from("material,test,cell,levels,response,runs,mean,sd\n");
    for (material, test) in groups(rows) {
        for cell in 0..study.cells.len() {
            for response in &study.spec.responses {
                let v: Vec<Real> = values(rows, &material, test, Some(cell), response)
                    .into_iter()
                    .map(|x| x.1)
                    .collect();
                let (mean, sd) = mean_sd(&v);
                s += &format!(
                    "{material},{},c{cell:02},{},{response},{},{mean},{sd}\n",
                    quote(&test_label(test)),
                    quote(&levels(study, cell)),
                    v.len()
                );
            }
        }
    }
    s
}

fn mean_sd(v: &[Real]) -> (String, String) {
    if v.is_empty() {
        return (String::new(), String::new());
    }
    let m = v.iter().sum::<Real>() / v.len() as Real;
    let sd = if v.len() > 1 {
        (v.iter().map(|x| (x - m).powi(2)).sum::<Real>() / (v.len() - 1) as Real)
            .sqrt()
            .to_string()
    } else {
        String::new()
    };
    (m.to_string(), sd)
}

/// A cell's levels as `field = value; …`.
fn levels(study: &Study, cell: usize) -> String {
    (0..study.spec.factors.len())
        .map(|f| {
            format!(
                "{} = {}",
                study.spec.factors[f].field,
                study.level_text(f, cell)
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// `contrasts.csv`: per test, cell and response, the `[contrast]` with its
/// interval, and whether it reaches the threshold with an interval
/// excluding zero (never on one run of some material, whose interval is
/// the estimate). Empty (a header) without a `[contrast]`.
pub fn contrasts_csv(study: &Study, rows: &[Row]) -> String {
    let mut s = String::from("test,cell,levels,response,plus,minus,estimate,lo95,hi95,passes\n");
    let Some(c) = &study.spec.contrast else {
        return s;
    };
    let mut tests: Vec<Test> = Vec::new();
    for r in rows {
        if !tests.contains(&r.plan.test) {
            tests.push(r.plan.test);
        }
    }
    for &test in &tests {
        for cell in 0..study.cells.len() {
            for response in &study.spec.responses {
                let group = |ms: &[String]| -> Vec<Vec<Real>> {
                    ms.iter()
                        .map(|m| {
                            values(rows, m, test, Some(cell), response)
                                .into_iter()
                                .map(|x| x.1)
                                .collect()
                        })
                        .collect()
                };
                let head = format!(
                    "{},c{cell:02},{},{response},{},{}",
                    quote(&test_label(test)),
                    quote(&levels(study, cell)),
                    c.plus.join(" "),
                    c.minus.join(" ")
                );
                let (plus, minus) = (group(&c.plus), group(&c.minus));
                // One run a material has no spread to resample: its
                // interval is the estimate itself and proves nothing.
                let replicated = plus.iter().chain(&minus).all(|v| v.len() > 1);
                s += &match contrast(&plus, &minus, BOOTSTRAP_SEED) {
                    None => format!("{head},,,,no runs in some group\n"),
                    Some(e) => format!(
                        "{head},{},{},{},{}\n",
                        e.estimate,
                        e.interval.0,
                        e.interval.1,
                        replicated
                            && e.estimate >= c.threshold
                            && (e.interval.0 > 0.0 || e.interval.1 < 0.0)
                    ),
                };
            }
        }
    }
    s
}

/// `design.csv`: one row per cell and factor — the cell, the factor's
/// letter and field, the level's index (0 is −, 1 is +) and the level as
/// TOML — what scripts read to rebuild a cell's preset fields.
pub fn design_csv(study: &Study) -> String {
    let mut s = String::from("cell,factor,field,index,level\n");
    for (c, cell) in study.cells.iter().enumerate() {
        for (f, &i) in cell.iter().enumerate() {
            let factor = &study.spec.factors[f];
            s += &format!(
                "c{c:02},{},{},{i},{}\n",
                design::letter(f),
                quote(&factor.field),
                quote(&factor.levels[i].to_string())
            );
        }
    }
    s
}

/// `design.txt`.
pub fn design_txt(study: &Study) -> String {
    let spec = &study.spec;
    let mut s = format!("study: {}\nbase: {}\n", spec.name, spec.base.display());
    if !spec.set.is_empty() {
        s += "set in every run:\n";
        for (field, v) in &spec.set {
            s += &format!("  {field} = {v}\n");
        }
    }
    s += "factors:\n";
    for (i, f) in spec.factors.iter().enumerate() {
        let levels: Vec<String> = f.levels.iter().map(ToString::to_string).collect();
        s += &format!(
            "  {} = {}: {}\n",
            design::letter(i),
            f.field,
            levels.join(" | ")
        );
    }
    match &study.design {
        Design::Full => s += &format!("design: full factorial, {} cells\n", study.cells.len()),
        Design::Fractional(_) => {
            let words: Vec<String> = study
                .design
                .defining_relation()
                .iter()
                .map(design::word)
                .collect();
            s += &format!(
                "design: two-level fraction 2^({}-{}), {} cells, resolution {}\n",
                spec.factors.len(),
                spec.generators.len(),
                study.cells.len(),
                study.design.resolution().unwrap_or(0)
            );
            s += &format!("generators: {}\n", spec.generators.join(", "));
            s += &format!("defining relation: I = {}\n", words.join(" = "));
        }
    }
    s += "cells (level index of each factor):\n";
    for (c, cell) in study.cells.iter().enumerate() {
        let l: Vec<String> = cell.iter().map(ToString::to_string).collect();
        s += &format!("  c{c:02}: {}\n", l.join(" "));
    }
    s
}

/// The sweep's tables of a study's cyclic and undrained tests: each cell
/// a preparation of its own (`pluviation_c03`; the preparation alone when
/// the study has one cell).
pub fn test_results(study: &Study, rows: &[Row]) -> crate::sweep::Results {
    let runs: Vec<(PathBuf, String)> = rows
        .iter()
        .filter(|r| r.plan.test != Test::Preset)
        .filter_map(|r| {
            let suffix = if study.cells.len() > 1 {
                format!("_c{:02}", r.plan.cell)
            } else {
                String::new()
            };
            Some((r.dir.clone()?, suffix))
        })
        .collect();
    crate::sweep::read_runs(&runs)
}

/// Writes `runs.csv`, `cells.csv`, `contrasts.csv`, `effects.csv`,
/// `contrast_effects.csv`, `design.txt`, `design.csv` and `study.toml` (the study file, for `study merge`) into
/// `into`; and for a study with cyclic or undrained tests the sweep's
/// tables (`csr_n.csv`, `csr_n_summary.csv`, `crr.csv`, `undrained.csv`
/// and the CSR–N figures), each cell a preparation of its own.
pub fn write(study: &Study, rows: &[Row], into: &Path) -> std::io::Result<()> {
    write_atomic(&into.join("study.toml"), &study.text)?;
    write_atomic(&into.join("design.txt"), &design_txt(study))?;
    write_atomic(&into.join("design.csv"), &design_csv(study))?;
    write_atomic(&into.join("runs.csv"), &runs_csv(study, rows))?;
    write_atomic(&into.join("cells.csv"), &cells_csv(study, rows))?;
    write_atomic(&into.join("contrasts.csv"), &contrasts_csv(study, rows))?;
    write_atomic(&into.join("effects.csv"), &effects_csv(study, rows))?;
    write_atomic(
        &into.join("contrast_effects.csv"),
        &contrast_effects_csv(study, rows),
    )?;
    if !study.spec.csr.is_empty() || !study.spec.undrained.is_empty() {
        crate::sweep::write_results(&test_results(study, rows), into)?;
    }
    Ok(())
}
