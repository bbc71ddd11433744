//! The accuracy report: `accuracy.md` (a table per study with its notes),
//! `STUDY.csv`, and `STUDY.svg`, error against wall time on log–log axes.

use super::Study;
use crate::io::figures::{self, marker, render, Axis, Figure, Look, Plot, Series, COLOURS};
use crate::io::output::write_atomic;
use std::fmt::Write as _;
use std::path::Path;

fn cell(v: f64) -> String {
    if v.is_nan() {
        "—".into()
    } else if v.is_infinite() {
        "unstable".into()
    } else if v.fract() == 0.0 && v.abs() < 1e6 {
        format!("{v:.0}")
    } else if (1e-2..1e4).contains(&v.abs()) {
        format!("{v:.4}")
    } else {
        format!("{v:.2e}")
    }
}

/// The markdown of one study.
pub fn markdown(s: &Study) -> String {
    let mut m = format!("## {}\n\n| {} | wall s |", s.title, s.setting);
    for q in &s.quantities {
        let _ = write!(m, " {q} |");
    }
    m.push_str("\n|---|---|");
    m.push_str(&"---|".repeat(s.quantities.len()));
    m.push('\n');
    for r in &s.rows {
        let _ = write!(m, "| {} | {} |", r.setting, cell(r.wall_s));
        for v in &r.values {
            let _ = write!(m, " {} |", cell(*v));
        }
        m.push('\n');
    }
    m.push('\n');
    for n in &s.notes {
        let _ = writeln!(m, "- {n}");
    }
    m
}

/// The CSV of one study.
pub fn csv(s: &Study) -> String {
    let mut c = String::from("setting,wall_s");
    for q in &s.quantities {
        let _ = write!(c, ",{}", q.replace(',', ";"));
    }
    c.push('\n');
    for r in &s.rows {
        let _ = write!(c, "{},{}", r.setting, r.wall_s);
        for v in &r.values {
            let _ = write!(c, ",{v}");
        }
        c.push('\n');
    }
    c
}

/// Error against wall time, log10 on both axes, one line per plotted
/// quantity and per group of settings (the setting's first word, e.g. the
/// bound), in order of wall time; zero, unstable and missing values and
/// the noise floor are left out.
pub fn figure(s: &Study) -> Result<Figure, String> {
    let mut groups: Vec<&str> = Vec::new();
    for r in &s.rows {
        let g = r.setting.split_whitespace().next().unwrap_or("");
        if !groups.contains(&g) && !r.setting.contains("noise") {
            groups.push(g);
        }
    }
    let grouped = groups.len() > 1;
    let names: Vec<String> = s
        .plotted
        .iter()
        .flat_map(|&q| {
            groups.iter().map(move |g| {
                if grouped {
                    format!("{g}: {}", s.quantities[q])
                } else {
                    s.quantities[q].clone()
                }
            })
        })
        .collect();
    let mut series = Vec::new();
    for (k, (q, g)) in s
        .plotted
        .iter()
        .flat_map(|&q| groups.iter().map(move |g| (q, *g)))
        .enumerate()
    {
        let mut points: Vec<(f64, f64)> = s
            .rows
            .iter()
            .filter(|r| {
                r.setting.split_whitespace().next() == Some(g) && !r.setting.contains("noise")
            })
            .filter(|r| r.wall_s > 0.0 && r.values[q] > 0.0 && r.values[q].is_finite())
            .map(|r| (r.wall_s, r.values[q]))
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        series.push(Series {
            name: names[k].clone(),
            points,
            colour: COLOURS[k % COLOURS.len()],
            look: Look::LineMarkers(marker(k)),
        });
    }
    let plot = Plot {
        title: format!("{}: error against wall time", s.title),
        x: Axis::log("wall time (s)"),
        y: Axis::log("relative error (–)"),
        series,
        notes: vec!["each point one setting; faster settings to the left".into()],
    };
    render(&plot, (900, 560))
}

/// Writes the whole report into `dir`.
pub fn write(dir: &Path, studies: &[Study], header: &str) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut md = format!("# grainlab accuracy\n\n{header}\n\n");
    for s in studies {
        md.push_str(&markdown(s));
        md.push('\n');
        write_atomic(&dir.join(format!("{}.csv", s.key)), &csv(s))?;
        let fig = figure(s).map_err(std::io::Error::other)?;
        figures::write(dir, s.key, &fig)?;
    }
    write_atomic(&dir.join("accuracy.md"), &md)
}
