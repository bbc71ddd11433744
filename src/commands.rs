//! What each command does, on top of the library; errors are sorted into
//! bad input (exit code 2) and failed runs (exit code 1).

use crate::cli::{RunOptions, ShapesAction};
use grainlab::bench;
use grainlab::geometry::Outline;
use grainlab::io::output::write_atomic;
use grainlab::shapes::fit::{fit, FitParams, Method};
use grainlab::shapes::library::{self, GrainRecord, MaterialFile};
use grainlab::shapes::{draw, image, svg};
use grainlab::{InputError, Vec2};
use std::path::Path;

/// A command's failure.
pub enum Fail {
    /// The user's input is wrong: exit code 2.
    Input(String),
    /// The run failed: exit code 1.
    Run(String),
}

impl From<InputError> for Fail {
    fn from(e: InputError) -> Fail {
        Fail::Input(e.to_string())
    }
}

/// `grainlab bench`.
pub fn bench(
    packing: &Path,
    steps: u64,
    warmup: u64,
    threads: usize,
    json: bool,
) -> Result<(), Fail> {
    let r = bench::run(packing, steps, warmup, threads).map_err(|e| match e {
        bench::BenchError::Input(e) => Fail::Input(e.to_string()),
        bench::BenchError::Sim(e) => Fail::Run(e.to_string()),
    })?;
    if json {
        println!("{}", serde_json::to_string(&r).expect("report serialises"));
    } else {
        println!(
            "{} disks in {} grains; threads: {}, parallel blocks: {}; {} steps in {:.3} s\n\
             {:.1} ns per particle-step, {:.1} ns per grain-step\n\
             {} contacts, {:.3e} contacts per second, {} neighbour rebuilds, {:.0} heap bytes per disk",
            r.disks,
            r.grains,
            r.threads,
            r.parallel_blocks,
            r.steps,
            r.wall_s,
            r.ns_per_particle_step,
            r.ns_per_grain_step,
            r.contacts,
            r.contacts_per_s,
            r.rebuilds,
            r.heap_bytes_per_disk
        );
    }
    Ok(())
}

fn mean_sd(v: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = v.clone().count().max(1) as f64;
    let m = v.clone().sum::<f64>() / n;
    let var = v.map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, var.sqrt())
}

fn grain_table_line(g: &GrainRecord) -> String {
    let d = &g.descriptors;
    format!(
        "SF {:.1} %  AF {:.1} %  circularity {:.3}  aspect {:.2}  convexity {:.3}\n\
         {} disks cover {:.2} % of the outline; largest outline-to-disk gap {:.2} % of D\n\
         inertia (unit area, unit density): outline {:.5}, exact disk union {:.5}, paper Eq. 1 {:.5}",
        d.sf,
        d.af,
        d.circularity,
        d.aspect_ratio,
        d.convexity,
        g.disks.len(),
        100.0 * g.coverage,
        100.0 * g.max_gap,
        g.mass.inertia_outline,
        g.mass.inertia_exact,
        g.mass.inertia_paper
    )
}

/// `grainlab shapes …`.
pub fn shapes(library: Option<&Path>, action: ShapesAction) -> Result<(), Fail> {
    let dir = library::library_dir(library);
    match action {
        ShapesAction::List { json } => {
            let mut rows = Vec::new();
            for key in library::available(&dir) {
                let f = library::load(&dir, &key)?;
                let g = &f.grains;
                let (sf, sf_sd) = mean_sd(g.iter().map(|x| x.descriptors.sf));
                let (af, af_sd) = mean_sd(g.iter().map(|x| x.descriptors.af));
                let (cov, _) = mean_sd(g.iter().map(|x| x.coverage));
                let (disks, _) = mean_sd(g.iter().map(|x| x.disks.len() as f64));
                rows.push(serde_json::json!({
                    "material": key, "name": f.material, "grains": g.len(),
                    "sf_mean": sf, "sf_sd": sf_sd, "af_mean": af, "af_sd": af_sd,
                    "coverage_mean": cov, "disks_mean": disks,
                }));
            }
            if json {
                for r in rows {
                    println!("{r}");
                }
            } else {
                println!(
                    "{:<20} {:>6} {:>14} {:>14} {:>10} {:>6}",
                    "material", "grains", "SF % (sd)", "AF % (sd)", "coverage", "disks"
                );
                for r in rows {
                    println!(
                        "{:<20} {:>6} {:>7.1} ({:>4.1}) {:>7.1} ({:>4.1}) {:>9.2}% {:>6.1}",
                        r["material"].as_str().unwrap_or(""),
                        r["grains"],
                        r["sf_mean"].as_f64().unwrap_or(0.0),
                        r["sf_sd"].as_f64().unwrap_or(0.0),
                        r["af_mean"].as_f64().unwrap_or(0.0),
                        r["af_sd"].as_f64().unwrap_or(0.0),
                        100.0 * r["coverage_mean"].as_f64().unwrap_or(0.0),
                        r["disks_mean"].as_f64().unwrap_or(0.0)
                    );
                }
            }
        }
        ShapesAction::Show { material, grain } => {
            let f = library::load(&dir, &material)?;
            let g = f.grains.get(grain).ok_or_else(|| {
                Fail::Input(format!(
                    "--grain {grain}: {} has grains 0..={}",
                    material,
                    f.grains.len().saturating_sub(1)
                ))
            })?;
            println!("{} — grain {} ({})", f.material, g.id, g.provenance);
            print!("{}", draw::braille(g, 48));
            println!("{}", grain_table_line(g));
        }
        ShapesAction::Fit {
            outline,
            disks,
            into,
        } => {
            let o = read_outline_csv(&outline)?;
            add_grain(
                &dir,
                &o,
                disks as usize,
                into.as_deref(),
                &format!("imported: outline {}", outline.display()),
            )?;
        }
        ShapesAction::ImportImage {
            image: path,
            disks,
            into,
        } => {
            let mask = image::read_png(&path)
                .map_err(|e| Fail::Input(format!("{}: {e}", path.display())))?;
            let o = image::outline_of(&mask, grainlab::shapes::generate::OUTLINE_POINTS)
                .map_err(|e| Fail::Input(format!("{}: {e}", path.display())))?;
            add_grain(
                &dir,
                &o,
                disks as usize,
                into.as_deref(),
                &format!("imported: image {}", path.display()),
            )?;
        }
        ShapesAction::Svg { material, output } => {
            let f = library::load(&dir, &material)?;
            let grains: Vec<&GrainRecord> = f.grains.iter().collect();
            let text = svg::grains_svg(
                &format!("{} — {} grains", f.material, grains.len()),
                &grains,
                8,
                140.0,
            );
            write_atomic(&output, &text)
                .map_err(|e| Fail::Run(format!("{}: {e}", output.display())))?;
            println!("wrote {}", output.display());
        }
        ShapesAction::Regenerate => {
            std::fs::create_dir_all(&dir)
                .map_err(|e| Fail::Run(format!("{}: {e}", dir.display())))?;
            for m in library::MATERIALS.iter() {
                let path = dir.join(format!("{}.toml", m.key));
                let mut file = library::build_material(m, &FitParams::default());
                // Grains imported into a built-in material are kept.
                if let Ok(old) = MaterialFile::read(&path) {
                    for mut g in old
                        .grains
                        .into_iter()
                        .filter(|g| g.provenance.starts_with("imported"))
                    {
                        g.id = file.grains.len() as u32;
                        file.grains.push(g);
                    }
                }
                file.write(&path)
                    .map_err(|e| Fail::Run(format!("{}: {e}", path.display())))?;
                println!("wrote {} ({} grains)", path.display(), file.grains.len());
            }
        }
        ShapesAction::Coverage { grains, budgets } => {
            if budgets.iter().any(|&b| !(1..=64).contains(&b)) {
                return Err(Fail::Input(format!(
                    "--budgets {budgets:?}: each must be in 1..=64"
                )));
            }
            println!("mean coverage (%) of the first {grains} grains per material; fit / plain greedy inscribed");
            print!("{:<20}", "material");
            for b in &budgets {
                print!(" {:>13}", format!("{b} disks"));
            }
            println!();
            for key in library::keys() {
                let f = library::load(&dir, key)?;
                let outlines: Vec<Outline> = f
                    .grains
                    .iter()
                    .take(grains)
                    .map(|g| g.outline())
                    .collect::<Result<_, _>>()
                    .map_err(|e| Fail::Input(e.to_string()))?;
                print!("{key:<20}");
                for &b in &budgets {
                    let mean = |method| {
                        let p = FitParams {
                            budget: b,
                            method,
                            ..FitParams::default()
                        };
                        outlines.iter().map(|o| fit(o, &p).coverage).sum::<f64>()
                            / outlines.len().max(1) as f64
                    };
                    print!(
                        " {:>6.2}/{:<6.2}",
                        100.0 * mean(Method::Optimised),
                        100.0 * mean(Method::GreedyInscribed)
                    );
                }
                println!();
            }
        }
    }
    Ok(())
}

fn add_grain(
    dir: &Path,
    outline: &Outline,
    disks: usize,
    into: Option<&str>,
    provenance: &str,
) -> Result<(), Fail> {
    let params = FitParams {
        budget: disks,
        ..FitParams::default()
    };
    let mut g = GrainRecord::build(0, provenance.to_string(), outline, &params);
    match into {
        None => {
            print!("{}", draw::braille(&g, 48));
            println!("{}", grain_table_line(&g));
        }
        Some(key) => {
            if key.is_empty()
                || !key
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return Err(Fail::Input(format!(
                    "--into `{key}`: a material key is letters, digits, `_` or `-`"
                )));
            }
            let path = dir.join(format!("{key}.toml"));
            let mut file = match library::load(dir, key) {
                Ok(f) => f,
                Err(_) if !path.exists() && library::builtin(key).is_none() => MaterialFile {
                    material: key.to_string(),
                    key: key.to_string(),
                    description: "imported grains".to_string(),
                    generator: None,
                    grains: Vec::new(),
                },
                Err(e) => return Err(e.into()),
            };
            g.id = file.grains.len() as u32;
            file.grains.push(g.clone());
            std::fs::create_dir_all(dir)
                .map_err(|e| Fail::Run(format!("{}: {e}", dir.display())))?;
            file.write(&path)
                .map_err(|e| Fail::Run(format!("{}: {e}", path.display())))?;
            print!("{}", draw::braille(&g, 48));
            println!("{}", grain_table_line(&g));
            println!("added as grain {} of {}", g.id, path.display());
        }
    }
    Ok(())
}

fn read_outline_csv(path: &Path) -> Result<Outline, Fail> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Fail::Input(format!("{}: cannot read: {e}", path.display())))?;
    let mut pts = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || (k == 0 && line.replace(' ', "") == "x,y") {
            continue;
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let num = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite());
        match (
            f.len(),
            f.first().and_then(|s| num(s)),
            f.get(1).and_then(|s| num(s)),
        ) {
            (2, Some(x), Some(y)) => pts.push(Vec2::new(x, y)),
            _ => {
                return Err(Fail::Input(format!(
                    "{}:{}: expected two finite numbers `x,y`, got `{line}`",
                    path.display(),
                    k + 1
                )))
            }
        }
    }
    Outline::new(pts).map_err(|e| Fail::Input(format!("{}: {e}", path.display())))
}

/// `grainlab run`.
pub fn run(preset_path: &Path, out: &Path, options: &RunOptions) -> Result<(), Fail> {
    use grainlab::io::preset::Preset;
    let (preset, preset_dir) = Preset::open(preset_path)?;
    let lib = library::library_dir(options.library.as_deref());
    let run = preset.build(&lib, &preset_dir)?;
    std::fs::create_dir_all(out)
        .map_err(|e| Fail::Input(format!("{}: cannot create: {e}", out.display())))?;
    let text = preset
        .source_text()
        .expect("a preset read from text keeps it");
    write_atomic(&out.join("preset.toml"), text)
        .map_err(|e| Fail::Run(format!("{}: {e}", out.display())))?;
    let _ = std::fs::remove_file(out.join("checkpoint.json"));
    drive(
        run,
        &preset,
        &preset_path.display().to_string(),
        out,
        options,
    )
}

/// `grainlab resume`.
pub fn resume(dir: &Path, options: &RunOptions) -> Result<(), Fail> {
    use grainlab::io::preset::Preset;
    use grainlab::protocol::{Run, RunCheckpoint};
    let preset = Preset::read(&dir.join("preset.toml"))?;
    let lib = library::library_dir(options.library.as_deref());
    let ck = dir.join("checkpoint.json");
    let text = std::fs::read_to_string(&ck).map_err(|e| {
        Fail::Input(format!(
            "{}: cannot read ({e}); was the run started with --checkpoint-every?",
            ck.display()
        ))
    })?;
    let c: RunCheckpoint =
        serde_json::from_str(&text).map_err(|e| Fail::Input(format!("{}: {e}", ck.display())))?;
    let run = Run::restore(c, preset.material(&lib)?)?;
    drive(
        run,
        &preset,
        &dir.join("preset.toml").display().to_string(),
        dir,
        options,
    )
}

fn drive(
    mut run: grainlab::protocol::Run,
    preset: &grainlab::io::preset::Preset,
    preset_path: &str,
    out: &Path,
    options: &RunOptions,
) -> Result<(), Fail> {
    let RunOptions {
        quiet,
        checkpoint_every,
        ..
    } = *options;
    use grainlab::io::output;
    use grainlab::protocol::Status;
    let t0 = std::time::Instant::now();
    let n = run.stages().len() as u64;
    let bar = if quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(1000 * n)
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{prefix:>12} [{bar:32}] {percent:>3}% {msg} ETA {eta}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    let chunk = checkpoint_every.unwrap_or(5_000).min(5_000);
    let mut since_checkpoint = 0;
    let result = loop {
        match run.advance(chunk) {
            Ok(Status::Finished) => break Ok(()),
            Ok(Status::WaitingForIncrement) => run.next_increment(),
            Ok(Status::Running) => {}
            Err(e) => break Err(e),
        }
        since_checkpoint += chunk;
        if let Some(every) = checkpoint_every {
            if since_checkpoint >= every {
                since_checkpoint = 0;
                let c = serde_json::to_string(&run.checkpoint()).expect("checkpoints serialise");
                write_atomic(&out.join("checkpoint.json"), &c)
                    .map_err(|e| Fail::Run(format!("{}: {e}", out.display())))?;
            }
        }
        let stage = run.stages().get(run.current()).map_or("done", |s| s.name());
        bar.set_prefix(stage.to_string());
        bar.set_message(format!("step {}", run.total_steps()));
        bar.set_position((1000.0 * (run.current() as f64 + run.stage_progress())) as u64);
    };
    bar.finish_and_clear();
    let status = match &result {
        Ok(()) => "finished".to_string(),
        Err(e) => format!("failed: {e}"),
    };
    // Whatever happened, keep what there is.
    let wall = t0.elapsed().as_secs_f64();
    let io = |name: &str, text: &str| {
        write_atomic(&out.join(name), text)
            .map_err(|e| Fail::Run(format!("{}: {e}", out.join(name).display())))
    };
    io("history.csv", &output::history_csv(&run))?;
    let summary = output::summary(&run, &preset.name, preset_path, preset.seed, &status, wall);
    io(
        "summary.json",
        &serde_json::to_string_pretty(&summary).expect("summaries serialise"),
    )?;
    io(
        "final_state.json",
        &serde_json::to_string(&run.checkpoint()).expect("checkpoints serialise"),
    )?;
    let (csv, bx) = output::packing_csv(run.sim());
    io("final_packing.csv", &csv)?;
    if let Some(b) = bx {
        io("final_packing.box", &b)?;
    }
    if preset.output.svg {
        io("sample.svg", &output::sample_svg(run.sim(), &preset.name))?;
    }
    if preset.output.vtk {
        io("final.vtk", &output::vtk(run.sim()))?;
    }
    if let Some(grainlab::protocol::StageSpec::Cyclic {
        ru_limit,
        strain_limit,
        ..
    }) = run
        .stages()
        .iter()
        .find(|s| matches!(s, grainlab::protocol::StageSpec::Cyclic { .. }))
    {
        use grainlab::io::figures;
        io(
            "stress_path.svg",
            &figures::stress_path(
                run.history(),
                &format!("{} — effective stress path", preset.name),
                run.p0(),
            ),
        )?;
        io(
            "ru_gamma.svg",
            &figures::ru_gamma(
                run.history(),
                &format!("{} — R_u and shear strain", preset.name),
                *ru_limit,
                *strain_limit,
            ),
        )?;
    }
    match result {
        Ok(()) => {
            if !quiet {
                let e = grainlab::measure::void_ratio(run.sim()).unwrap_or(f64::NAN);
                println!(
                    "{}: {} grains, e = {:.4}, Z = {:.2}, p' = {:.0} Pa after {} steps ({:.1} s); wrote {}",
                    preset.name,
                    run.sim().grains().len(),
                    e,
                    grainlab::measure::coordination(run.sim()).z,
                    summary["wall_stresses"].as_object().map_or(0.0, |m| m.values().filter_map(|v| v.as_f64()).sum::<f64>() / 4.0),
                    run.total_steps(),
                    wall,
                    out.display()
                );
            }
            Ok(())
        }
        Err(e) => Err(Fail::Run(format!(
            "{e} (outputs so far written to {})",
            out.display()
        ))),
    }
}

/// `grainlab sweep`.
pub fn sweep(a: crate::cli::SweepArgs) -> Result<(), Fail> {
    use grainlab::sweep;
    if let Some(crate::cli::SweepCommand::Merge { dirs }) = a.merge {
        let outcomes = sweep::collect(&dirs);
        sweep::write_results(&outcomes, &dirs[0])
            .map_err(|e| Fail::Run(format!("{}: {e}", dirs[0].display())))?;
        println!(
            "merged {} runs into {}",
            outcomes.len(),
            dirs[0].join("csr_n.csv").display()
        );
        return Ok(());
    }
    let file = a
        .file
        .ok_or_else(|| Fail::Input("sweep: give a sweep file, or `merge DIR...`".into()))?;
    let out = a
        .out
        .ok_or_else(|| Fail::Input("sweep: --out DIR is required".into()))?;
    let shard = a
        .shard
        .split_once('/')
        .and_then(|(k, n)| Some((k.parse::<usize>().ok()?, n.parse::<usize>().ok()?)))
        .filter(|&(k, n)| n >= 1 && (1..=n).contains(&k))
        .ok_or_else(|| {
            Fail::Input(format!(
                "--shard `{}`: expected K/N with 1 <= K <= N",
                a.shard
            ))
        })?;
    let spec = sweep::SweepSpec::read(&file)?;
    let lib = library::library_dir(a.library.as_deref());
    std::fs::create_dir_all(&out).map_err(|e| Fail::Input(format!("{}: {e}", out.display())))?;
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let t0 = std::time::Instant::now();
    let (ran, skipped, failed) = sweep::run(&spec, &out, &lib, shard, jobs);
    let outcomes = sweep::collect(std::slice::from_ref(&out));
    sweep::write_results(&outcomes, &out)
        .map_err(|e| Fail::Run(format!("{}: {e}", out.display())))?;
    println!(
        "{}: ran {ran} jobs ({failed} failed), skipped {skipped} finished ones, in {:.1} s; wrote {}",
        spec.name,
        t0.elapsed().as_secs_f64(),
        out.join("csr_n.csv").display()
    );
    if failed > 0 {
        return Err(Fail::Run(format!(
            "{failed} jobs failed; see their summary.json"
        )));
    }
    Ok(())
}

/// `grainlab accuracy`.
pub fn accuracy(
    out: &Path,
    quick: bool,
    only: Option<&str>,
    library: Option<&Path>,
) -> Result<(), Fail> {
    use grainlab::accuracy::{self, clumps, rate, report, timestep, AccuracyError, Options};
    let opts = Options {
        quick,
        library: library::library_dir(library),
        work: out.join("work"),
        verbose: true,
    };
    let fail = |e: AccuracyError| match e {
        AccuracyError::Input(e) => Fail::Input(e.to_string()),
        e => Fail::Run(e.to_string()),
    };
    let t = std::time::Instant::now();
    let studies = match only {
        None => accuracy::run(&opts).map_err(fail)?,
        Some("timestep") => vec![timestep::study(&opts).map_err(fail)?],
        Some("clumps") => vec![clumps::study(&opts).map_err(fail)?],
        Some(_) => vec![rate::study(&opts).map_err(fail)?],
    };
    let header = format!(
        "`grainlab accuracy{}{}` took {:.0} s (grainlab {}).",
        if quick { " --quick" } else { "" },
        only.map(|s| format!(" --study {s}")).unwrap_or_default(),
        t.elapsed().as_secs_f64(),
        env!("CARGO_PKG_VERSION")
    );
    report::write(out, &studies, &header)
        .map_err(|e| Fail::Run(format!("{}: {e}", out.display())))?;
    for s in &studies {
        println!("{}", report::markdown(s));
    }
    println!("{header} Report: {}", out.join("accuracy.md").display());
    Ok(())
}

/// `grainlab presets`.
pub fn presets(speed: Option<f64>, library: Option<&Path>) -> Result<(), Fail> {
    use grainlab::io::preset::{Preset, BUILTIN};
    use grainlab::protocol::{Status, Subsystems};
    let lib = library::library_dir(library);
    println!(
        "Headless, no preset renders or copies force chains; the console does, while shown.\n"
    );
    println!(
        "| preset | grains | disks | builds (headless) |{}",
        if speed.is_some() {
            " steps/s | grain-steps/s |"
        } else {
            ""
        }
    );
    println!(
        "|---|---|---|---|{}",
        if speed.is_some() { "---|---|" } else { "" }
    );
    for (name, _) in BUILTIN {
        let (preset, dir) = Preset::open(Path::new(name))?;
        let mut run = preset.build(&lib, &dir)?;
        // Headless, none of them renders or copies force chains: only the
        // console does (tests/lean_scenes.rs counts the copies).
        let mut line = format!(
            "| {name} | {} | {} | {} |",
            run.sim().grains().len(),
            run.sim().disks().len(),
            Subsystems::of_run(&run).names()
        );
        if let Some(s) = speed {
            let t = std::time::Instant::now();
            let (mut steps, mut grain_steps) = (0u64, 0.0);
            while t.elapsed().as_secs_f64() < s {
                let before = run.total_steps();
                let status = run.advance(1000).map_err(|e| Fail::Run(e.to_string()))?;
                let n = run.total_steps() - before;
                steps += n;
                grain_steps += n as f64 * run.sim().grains().len() as f64;
                if status != Status::Running {
                    break;
                }
            }
            let secs = t.elapsed().as_secs_f64();
            line += &format!(" {:.0} | {:.3e} |", steps as f64 / secs, grain_steps / secs);
        }
        println!("{line}");
    }
    Ok(())
}
