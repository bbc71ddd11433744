//! Studies over any preset field: a base preset, factors that each set one
//! dotted field (`"sample.fit"`, `"engine.damping"`) to one of their
//! levels, the cells of a full or fractional design ([`design`]), over
//! materials and seeds, each sample optionally sheared cyclically at some
//! CSRs and monotonically (one preparation per sample, branched as in
//! sweeps). This module owns the study file and its jobs; runs go through
//! the sweep runner, so a study resumes, shards and stops as a sweep does;
//! [`table`] writes the tidy table and the effects of [`effects`].

pub mod design;
pub mod effects;
pub mod table;

use crate::error::InputError;
use crate::io::preset::Preset;
use crate::math::Real;
use crate::protocol::stages::cyclic::Cyclic;
use crate::protocol::stages::undrained::{Direction, Undrained};
use crate::protocol::StageSpec;
use crate::sweep::{Job, Test};
use design::Design;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A study file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// Title.
    pub name: String,
    /// The base preset: a file (relative to the study file) or a built-in
    /// preset's name.
    pub base: PathBuf,
    /// Material keys, each setting `sample.material` (default: the base's).
    #[serde(default)]
    pub materials: Vec<String>,
    /// Seeds: a count `N` (seeds 1 to N) or a list.
    #[serde(deserialize_with = "crate::sweep::seeds")]
    pub seeds: Vec<u64>,
    /// Fields set in every run, before the factors' levels: dotted field
    /// to value (`"sample.fit" = "inscribed"`; a table merged as a level
    /// is). A study's fixed settings, such as the cell an earlier study
    /// picked.
    #[serde(default)]
    pub set: toml::Table,
    /// The factors, in order (named A, B, … in the design); none: one
    /// cell, the base preset over the materials and seeds.
    #[serde(rename = "factor", default)]
    pub factors: Vec<FactorSpec>,
    /// Generators of a two-level fractional design (`"E = ABC"`); none: the
    /// full factorial.
    #[serde(default)]
    pub generators: Vec<String>,
    /// The summary measures the effects and contrasts are computed on
    /// (keys of `summary.json`, dotted inside objects:
    /// `fabric.z_mechanical`). Default `["e"]`.
    #[serde(default = "void_ratio")]
    pub responses: Vec<String>,
    /// A contrast between groups of materials in every cell, with its
    /// interval (`contrasts.csv`).
    #[serde(default)]
    pub contrast: Option<ContrastSpec>,
    /// Cyclic stress ratios each prepared sample is sheared at (branched).
    #[serde(default)]
    pub csr: Vec<Real>,
    /// Cycle limit of each cyclic test. Default 30.
    #[serde(default = "thirty")]
    pub max_cycles: Real,
    /// Undrained monotonic tests of each prepared sample.
    #[serde(default)]
    pub undrained: Vec<Direction>,
}

fn void_ratio() -> Vec<String> {
    vec!["e".into()]
}

/// `[contrast]`: the mean response of the `plus` materials minus that of
/// the `minus` ones, per cell and test (`plus = ["ottawa_angular"]`,
/// `minus = ["glass_beads"]`); `threshold` names the cells where the
/// contrast is at least it and its interval excludes zero.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContrastSpec {
    /// Materials counted +.
    pub plus: Vec<String>,
    /// Materials counted −.
    pub minus: Vec<String>,
    /// The contrast a cell must reach. Default 0.
    #[serde(default)]
    pub threshold: Real,
}
fn thirty() -> Real {
    30.0
}

/// One factor: a dotted preset field and its levels (any TOML values the
/// field accepts; a table is merged into the field's table, so a level
/// may set several fields at once).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FactorSpec {
    /// The preset field, dotted: `sample.fit`, `engine.damping.beta`.
    pub field: String,
    /// Its levels, at least two.
    pub levels: Vec<toml::Value>,
}

/// One run of a study, before its preset is made.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Directory name.
    pub key: String,
    /// Material key (`""`: the base preset's).
    pub material: String,
    /// Cell index.
    pub cell: usize,
    /// Seed.
    pub seed: u64,
    /// The test its prepared sample is sheared by.
    pub test: Test,
}

/// A study: its file, design and base preset text.
#[derive(Debug, Clone)]
pub struct Study {
    /// The file's contents.
    pub spec: StudySpec,
    /// The design.
    pub design: Design,
    /// The cells: each factor's level index.
    pub cells: Vec<Vec<usize>>,
    /// The file the study was read from.
    pub path: PathBuf,
    /// The study file's text (kept in the output directory for `merge`).
    pub text: String,
}

impl Study {
    /// Reads a study file and checks its design (not its presets: see
    /// [`Study::jobs`]).
    pub fn read(path: &Path) -> Result<Study, InputError> {
        let text = crate::io::input::read_text(path)?;
        Study::parse(&text, path)
    }

    /// Parses and checks the text of a study file read from `path`.
    pub fn parse(text: &str, path: &Path) -> Result<Study, InputError> {
        let spec: StudySpec = toml::from_str(text).map_err(|e| InputError::toml(path, text, &e))?;
        let bad = |m: String| InputError::File {
            path: path.to_path_buf(),
            line: None,
            message: m,
        };
        if spec.seeds.is_empty() {
            return Err(bad("seeds: list at least one seed".into()));
        }
        for (i, f) in spec.factors.iter().enumerate() {
            if f.levels.len() < 2 {
                return Err(bad(format!(
                    "factor {} ({}): levels must list at least two values",
                    design::letter(i),
                    f.field
                )));
            }
            if f.field.split('.').any(str::is_empty) {
                return Err(bad(format!(
                    "factor {}: field `{}` is not a dotted preset field",
                    design::letter(i),
                    f.field
                )));
            }
            if ["seed", "sample.material", "name"].contains(&f.field.as_str()) {
                return Err(bad(format!(
                    "factor {}: `{}` is set by the study itself (seeds, materials)",
                    design::letter(i),
                    f.field
                )));
            }
        }
        for field in spec.set.keys() {
            if field.split('.').any(str::is_empty) {
                return Err(bad(format!("set: `{field}` is not a dotted preset field")));
            }
            if ["seed", "sample.material", "name"].contains(&field.as_str()) {
                return Err(bad(format!(
                    "set: `{field}` is set by the study itself (seeds, materials)"
                )));
            }
            if let Some(i) = spec.factors.iter().position(|f| &f.field == field) {
                return Err(bad(format!(
                    "set: `{field}` is also factor {}: a field is either set or varied",
                    design::letter(i)
                )));
            }
        }
        if spec.responses.is_empty() {
            return Err(bad("responses: name at least one summary key".into()));
        }
        if let Some(c) = &spec.contrast {
            let unknown = c
                .plus
                .iter()
                .chain(&c.minus)
                .find(|m| !spec.materials.contains(m));
            if let Some(m) = unknown {
                return Err(bad(format!(
                    "contrast: `{m}` is not one of the study's materials"
                )));
            }
            if c.plus.is_empty() || c.minus.is_empty() {
                return Err(bad(
                    "contrast: plus and minus must each name a material".into()
                ));
            }
        }
        let design = if spec.generators.is_empty() {
            Design::Full
        } else {
            if let Some(f) = spec.factors.iter().find(|f| f.levels.len() != 2) {
                return Err(bad(format!(
                    "generators: a fractional design needs two levels per factor; `{}` has {}",
                    f.field,
                    f.levels.len()
                )));
            }
            Design::fractional(&spec.generators, spec.factors.len())
                .map_err(|m| bad(format!("generators: {m}")))?
        };
        let levels: Vec<usize> = spec.factors.iter().map(|f| f.levels.len()).collect();
        let cells = design.cells(&levels);
        Ok(Study {
            spec,
            design,
            cells,
            path: path.to_path_buf(),
            text: text.to_string(),
        })
    }

    /// Every run, in a fixed order: per material, cell and seed, the
    /// CSRs and then the undrained tests (or the base preset's own stages
    /// when the study names no test).
    pub fn plan(&self) -> Vec<Plan> {
        let s = &self.spec;
        let materials = if s.materials.is_empty() {
            vec![String::new()]
        } else {
            s.materials.clone()
        };
        let mut tests: Vec<Test> = s.csr.iter().map(|&c| Test::Cyclic(c)).collect();
        tests.extend(s.undrained.iter().map(|&d| Test::Undrained(d)));
        if tests.is_empty() {
            tests.push(Test::Preset);
        }
        let mut out = Vec::new();
        for m in &materials {
            for cell in 0..self.cells.len() {
                for &seed in &s.seeds {
                    for &test in &tests {
                        let head = if m.is_empty() {
                            "base".to_string()
                        } else {
                            m.clone()
                        };
                        let tail = match test {
                            Test::Cyclic(c) => format!("_csr{c:.3}"),
                            Test::Undrained(d) => format!("_undrained_{}", d.name()),
                            Test::Preset => String::new(),
                        };
                        out.push(Plan {
                            key: format!("{head}_c{cell:02}_seed{seed}{tail}"),
                            material: m.clone(),
                            cell,
                            seed,
                            test,
                        });
                    }
                }
            }
        }
        out
    }

    /// The base preset's text: a file beside the study file, or a
    /// built-in preset.
    fn base_text(&self) -> Result<(String, PathBuf), InputError> {
        let dir = self.path.parent().unwrap_or(Path::new("."));
        let beside = dir.join(&self.spec.base);
        let arg = if beside.exists() {
            beside
        } else {
            self.spec.base.clone()
        };
        let (preset, _) = Preset::open(&arg).map_err(|e| self.blame(format!("base: {e}")))?;
        let text = preset
            .source_text()
            .expect("a preset read from a file keeps its text")
            .to_string();
        Ok((text, arg))
    }

    fn blame(&self, message: String) -> InputError {
        InputError::File {
            path: self.path.clone(),
            line: None,
            message,
        }
    }

    /// The value of factor `f` in `cell`, as TOML text.
    pub fn level_text(&self, f: usize, cell: usize) -> String {
        let v = &self.spec.factors[f].levels[self.cells[cell][f]];
        match v {
            toml::Value::String(s) => s.clone(),
            v => v.to_string(),
        }
    }

    /// Every job with its preset: the base preset with the cell's levels,
    /// the material and the seed set, no SVG or VTK written, the test
    /// appended. Each preset is checked as a preset file is; an error
    /// names the study file, the cell and the field.
    pub fn jobs(&self) -> Result<Vec<Job>, InputError> {
        let (text, base_path) = self.base_text()?;
        let base: toml::Table =
            toml::from_str(&text).map_err(|e| InputError::toml(&base_path, &text, &e))?;
        let mut out = Vec::new();
        for p in self.plan() {
            let mut t = base.clone();
            for (field, v) in &self.spec.set {
                set(&mut t, field, v.clone())
                    .map_err(|m| self.blame(format!("set: {field}: {m}")))?;
            }
            for (f, factor) in self.spec.factors.iter().enumerate() {
                let v = factor.levels[self.cells[p.cell][f]].clone();
                set(&mut t, &factor.field, v).map_err(|m| {
                    self.blame(format!(
                        "factor {} ({}): {m}",
                        design::letter(f),
                        factor.field
                    ))
                })?;
            }
            if !p.material.is_empty() {
                set(&mut t, "sample.material", p.material.clone().into())
                    .map_err(|m| self.blame(m))?;
            }
            set(&mut t, "seed", toml::Value::Integer(p.seed as i64)).map_err(|m| self.blame(m))?;
            set(&mut t, "name", p.key.clone().into()).map_err(|m| self.blame(m))?;
            set(&mut t, "output.svg", false.into()).map_err(|m| self.blame(m))?;
            set(&mut t, "output.vtk", false.into()).map_err(|m| self.blame(m))?;
            let label = PathBuf::from(format!(
                "{} (cell {}: {})",
                self.path.display(),
                p.cell,
                (0..self.spec.factors.len())
                    .map(|f| format!(
                        "{} = {}",
                        self.spec.factors[f].field,
                        self.level_text(f, p.cell)
                    ))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            let preset_text = toml::to_string(&t).map_err(|e| self.blame(e.to_string()))?;
            let mut preset = Preset::parse(&preset_text, &label)?;
            match p.test {
                Test::Cyclic(csr) => preset.stages.push(StageSpec::Cyclic(Cyclic {
                    csr,
                    max_cycles: self.spec.max_cycles,
                    ..Cyclic::default()
                })),
                Test::Undrained(direction) => preset.stages.push(StageSpec::Undrained(Undrained {
                    direction,
                    ..Undrained::default()
                })),
                Test::Preset => {}
            }
            preset.check()?;
            out.push(Job {
                key: p.key,
                preset,
                material: p.material,
                preparation: format!("c{:02}", p.cell),
                seed: p.seed,
                test: p.test,
            });
        }
        Ok(out)
    }
}

/// Sets the dotted `field` of a TOML table to `v`, making tables on the
/// way; a table `v` is merged into a table already there (so one level can
/// set `{ width = 1e-2, height = 1e-2 }` of `sample`). `Err` when a part
/// of the path is not a table.
fn set(t: &mut toml::Table, field: &str, v: toml::Value) -> Result<(), String> {
    let mut parts: Vec<&str> = field.split('.').collect();
    let last = parts.pop().expect("split gives at least one part");
    let mut at = t;
    for (i, p) in parts.iter().enumerate() {
        let next = at
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        at = next.as_table_mut().ok_or_else(|| {
            format!(
                "`{}` is not a table in the base preset",
                parts[..=i].join(".")
            )
        })?;
    }
    match (at.get_mut(last), v) {
        // A table level is merged into the table it names, key by key.
        (Some(toml::Value::Table(have)), toml::Value::Table(give)) => {
            for (k, x) in give {
                set(have, &k, x)?;
            }
        }
        (_, v) => {
            at.insert(last.to_string(), v);
        }
    }
    Ok(())
}
