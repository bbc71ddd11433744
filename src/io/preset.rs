//! Presets: TOML scenes (material, sample, engine, preparation,
//! consolidation, extra stages, output, seed). Unknown keys and wrong types
//! are rejected by serde with the line; out-of-range values get the file,
//! the line of the key, the field and the allowed range.

use crate::error::InputError;
use crate::io::Packing;
use crate::math::Real;
use crate::params::{DtMode, MassModel, NormalDamping, Params, TimeStep};
use crate::prep::build::{self, Orientation};
use crate::prep::psd::SizeDistribution;
use crate::protocol::{Run, StageSpec};
use crate::scene::Scene;
use crate::shapes::library::{self, MaterialFile};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A preset file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    /// Title.
    pub name: String,
    /// What it is for.
    #[serde(default)]
    pub description: String,
    /// Seed of every random choice (sizes, placement, shapes, rotations).
    #[serde(default = "one")]
    pub seed: u64,
    /// The sample.
    pub sample: SampleSpec,
    /// Engine parameters.
    #[serde(default)]
    pub engine: EngineSpec,
    /// How the sample is prepared.
    pub preparation: PreparationSpec,
    /// Isotropic consolidation after preparation (not after compaction,
    /// which consolidates itself).
    #[serde(default)]
    pub consolidation: ConsolidationSpec,
    /// Further stages, run in order after consolidation.
    #[serde(default, rename = "stage")]
    pub stages: Vec<StageSpec>,
    /// Outputs.
    #[serde(default)]
    pub output: OutputSpec,
    /// The file and text it was read from, to locate errors.
    #[serde(skip)]
    source: Option<(PathBuf, String)>,
}

fn one() -> u64 {
    1
}

/// The sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SampleSpec {
    /// Material key of the shape library, or `circles`.
    pub material: String,
    /// Width (m). Default 5 mm (paper).
    pub width: Real,
    /// Height (m). Default 5 mm.
    pub height: Real,
    /// Area-weighted D50 (m). Default 0.4 mm.
    pub d50: Real,
    /// D60/D10. Default 1.5.
    pub cu: Real,
    /// Smallest diameter (m). Default 0.2 mm.
    pub d_min: Real,
    /// Largest diameter (m). Default 0.5 mm.
    pub d_max: Real,
    /// Grain orientation: `random`, or `{ fixed = radians }`.
    pub orientation: Orientation,
}

impl Default for SampleSpec {
    fn default() -> Self {
        let p = SizeDistribution::default();
        SampleSpec {
            material: "glass_beads".into(),
            width: 5e-3,
            height: 5e-3,
            d50: p.d50,
            cu: p.cu,
            d_min: p.d_min,
            d_max: p.d_max,
            orientation: Orientation::Random,
        }
    }
}

/// Engine parameters (SPEC §1 defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EngineSpec {
    /// Normal stiffness (N/m).
    pub kn: Real,
    /// k_s / k_n.
    pub ks_ratio: Real,
    /// Friction coefficient.
    pub mu: Real,
    /// k_wall / k_n.
    pub k_wall_ratio: Real,
    /// Local damping.
    pub local_damping: Real,
    /// Viscous normal damping, fraction of critical (0: none).
    pub damping_beta: Real,
    /// Density (kg/m³).
    pub density: Real,
    /// Time step over the critical one.
    pub dt_factor: Real,
    /// `clump` or `disk`.
    pub dt_mode: DtMode,
    /// `exact` or `paper`.
    pub mass_model: MassModel,
    /// Threads.
    pub threads: usize,
}

impl Default for EngineSpec {
    fn default() -> Self {
        let p = Params::default();
        EngineSpec {
            kn: p.kn,
            ks_ratio: p.ks / p.kn,
            mu: p.mu,
            k_wall_ratio: p.k_wall / p.kn,
            local_damping: p.local_damping,
            damping_beta: 0.0,
            density: p.density,
            dt_factor: 0.8,
            dt_mode: DtMode::Clump,
            mass_model: MassModel::Exact,
            threads: 1,
        }
    }
}

impl EngineSpec {
    /// The engine parameters.
    pub fn params(&self) -> Params {
        Params {
            kn: self.kn,
            ks: self.ks_ratio * self.kn,
            mu: self.mu,
            k_wall: self.k_wall_ratio * self.kn,
            local_damping: self.local_damping,
            damping: if self.damping_beta > 0.0 {
                NormalDamping::Beta(self.damping_beta)
            } else {
                NormalDamping::None
            },
            density: self.density,
            dt: TimeStep::Auto {
                factor: self.dt_factor,
                mode: self.dt_mode,
            },
            mass_model: self.mass_model,
            threads: self.threads,
            ..Params::default()
        }
    }
}

/// How the sample is prepared (SPEC §5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum PreparationSpec {
    /// Dry pluviation: a suspended cloud settles under gravity.
    Pluviation {
        /// Local damping while falling. Default 0.3.
        #[serde(default = "pluv_damping")]
        damping: Real,
        /// Settled below this unbalanced-force ratio. Default 1e-2.
        #[serde(default = "pluv_ubf")]
        ubf: Real,
    },
    /// Static compaction of circles at `initial_void_ratio`, converted to the
    /// material, compacted to `p0` with unload/reload cycles towards
    /// `target_void_ratio`.
    Compaction {
        /// Void ratio of the circle assembly. Default 0.3.
        #[serde(default = "e0")]
        initial_void_ratio: Real,
        /// Aimed at. Default 0.245.
        #[serde(default = "e_target")]
        target_void_ratio: Real,
        /// Unloading stress (Pa). Default 5 kPa.
        #[serde(default = "unload")]
        unload: Real,
        /// Most unload/reload cycles. Default 10.
        #[serde(default = "cycles")]
        max_cycles: u32,
    },
    /// Start from a packing file (SPEC §8), e.g. from LAMMPS or YADE.
    Packing {
        /// The CSV (relative to the preset's folder); its `.box` beside it.
        file: PathBuf,
    },
}

fn pluv_damping() -> Real {
    0.3
}
fn pluv_ubf() -> Real {
    1e-2
}
fn e0() -> Real {
    0.3
}
fn e_target() -> Real {
    0.245
}
fn unload() -> Real {
    5e3
}
fn cycles() -> u32 {
    10
}

/// Isotropic consolidation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConsolidationSpec {
    /// Target p0' (Pa). Default 40 kPa.
    pub p0: Real,
    /// Load increment (Pa); 0: at once.
    pub increment: Real,
    /// Pause at each increment for the user (the console).
    pub by_hand: bool,
    /// Both wall stresses within this fraction. Default 0.01.
    pub tolerance: Real,
    /// Unbalanced-force ratio below this. Default 1e-3.
    pub ubf: Real,
    /// Largest wall speed (m/s). Default 0.02.
    pub max_speed: Real,
}

impl Default for ConsolidationSpec {
    fn default() -> Self {
        ConsolidationSpec {
            p0: 40e3,
            increment: 0.0,
            by_hand: false,
            tolerance: 0.01,
            ubf: 1e-3,
            max_speed: 0.02,
        }
    }
}

/// Outputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// Steps between history rows. Default 1000.
    pub record_every: u64,
    /// Write `sample.svg` with force chains. Default true.
    pub svg: bool,
    /// Write `final.vtk` for ParaView. Default false.
    pub vtk: bool,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            record_every: 1000,
            svg: true,
            vtk: false,
        }
    }
}

const MAX_STEPS: u64 = 20_000_000;

/// The line of `key` under `[table]` in a TOML text, for messages.
fn line_of(text: &str, table: &str, key: &str) -> Option<usize> {
    let mut in_table = table.is_empty();
    for (k, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.starts_with('[') {
            in_table = t.trim_start_matches('[').trim_end_matches(']').trim() == table;
            continue;
        }
        if in_table && t.split('=').next().map(str::trim) == Some(key) {
            return Some(k + 1);
        }
    }
    None
}

/// The presets compiled into the binary, by name: everything in
/// `presets/` that needs no other file.
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "daytona_beach_cyclic",
        include_str!("../../presets/daytona_beach_cyclic.toml"),
    ),
    (
        "teaching_consolidation",
        include_str!("../../presets/teaching_consolidation.toml"),
    ),
    (
        "glass_beads_pluviation",
        include_str!("../../presets/glass_beads_pluviation.toml"),
    ),
    (
        "glass_beads_compaction",
        include_str!("../../presets/glass_beads_compaction.toml"),
    ),
    (
        "ottawa_rounded_pluviation",
        include_str!("../../presets/ottawa_rounded_pluviation.toml"),
    ),
    (
        "ottawa_rounded_compaction",
        include_str!("../../presets/ottawa_rounded_compaction.toml"),
    ),
    (
        "daytona_beach_pluviation",
        include_str!("../../presets/daytona_beach_pluviation.toml"),
    ),
    (
        "daytona_beach_compaction",
        include_str!("../../presets/daytona_beach_compaction.toml"),
    ),
    (
        "ottawa_angular_pluviation",
        include_str!("../../presets/ottawa_angular_pluviation.toml"),
    ),
    (
        "ottawa_angular_compaction",
        include_str!("../../presets/ottawa_angular_compaction.toml"),
    ),
];

/// The console's preset when none is named.
pub const DEFAULT_PRESET: &str = "daytona_beach_cyclic";

impl Preset {
    /// A preset file, or else a built-in preset by name (`presets/NAME.toml`
    /// names it too). Returns it with the directory that resolves its files.
    pub fn open(arg: &Path) -> Result<(Preset, PathBuf), InputError> {
        if arg.exists() {
            let dir = arg.parent().unwrap_or(Path::new(".")).to_path_buf();
            return Ok((Preset::read(arg)?, dir));
        }
        let name = arg.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
        match BUILTIN.iter().find(|(n, _)| *n == name) {
            Some((n, text)) => Ok((
                Preset::parse(text, &PathBuf::from(format!("presets/{n}.toml (built in)")))?,
                PathBuf::from("presets"),
            )),
            None => Err(InputError::File {
                path: arg.to_path_buf(),
                line: None,
                message: format!(
                    "no such file, nor a built-in preset (built in: {})",
                    BUILTIN.iter().map(|b| b.0).collect::<Vec<_>>().join(", ")
                ),
            }),
        }
    }

    /// The text the preset was read from.
    pub fn source_text(&self) -> Option<&str> {
        self.source.as_ref().map(|s| s.1.as_str())
    }

    /// Reads and checks a preset file.
    pub fn read(path: &Path) -> Result<Preset, InputError> {
        let text = std::fs::read_to_string(path).map_err(|e| InputError::File {
            path: path.to_path_buf(),
            line: None,
            message: format!("cannot read: {e}"),
        })?;
        Preset::parse(&text, path)
    }

    /// Parses and checks a preset text; `path` names it in messages.
    pub fn parse(text: &str, path: &Path) -> Result<Preset, InputError> {
        let preset: Preset = toml::from_str(text).map_err(|e| InputError::toml(path, text, &e))?;
        let mut preset = preset;
        preset.source = Some((path.to_path_buf(), text.to_string()));
        preset.validate().map_err(|e| preset.locate(e))?;
        Ok(preset)
    }

    /// A preset made in code (sweeps): the defaults of every section but
    /// those given.
    pub fn new(
        name: String,
        seed: u64,
        sample: SampleSpec,
        preparation: PreparationSpec,
        stages: Vec<StageSpec>,
        output: OutputSpec,
    ) -> Preset {
        Preset {
            name,
            description: String::new(),
            seed,
            sample,
            engine: EngineSpec::default(),
            preparation,
            consolidation: ConsolidationSpec::default(),
            stages,
            output,
            source: None,
        }
    }

    /// Checks a preset made in code.
    pub fn check(&self) -> Result<(), InputError> {
        self.validate()
    }

    /// The default pluviation or compaction.
    pub fn preparation_named(name: &str) -> Option<PreparationSpec> {
        match name {
            "pluviation" => Some(PreparationSpec::Pluviation {
                damping: pluv_damping(),
                ubf: pluv_ubf(),
            }),
            "compaction" => Some(PreparationSpec::Compaction {
                initial_void_ratio: e0(),
                target_void_ratio: e_target(),
                unload: unload(),
                max_cycles: cycles(),
            }),
            _ => None,
        }
    }

    /// An error with the preset's file and the line of its field.
    fn locate(&self, e: InputError) -> InputError {
        let Some((path, text)) = &self.source else {
            return e;
        };
        match e {
            InputError::OutOfRange {
                field,
                value,
                allowed,
            } => {
                let (table, key) = field.rsplit_once('.').unwrap_or(("", &field));
                InputError::File {
                    path: path.clone(),
                    line: line_of(text, table, key),
                    message: format!("{field} = {value}: {allowed}"),
                }
            }
            InputError::File { .. } => e,
            other => InputError::File {
                path: path.clone(),
                line: None,
                message: other.to_string(),
            },
        }
    }

    fn psd(&self) -> SizeDistribution {
        SizeDistribution {
            d50: self.sample.d50,
            cu: self.sample.cu,
            d_min: self.sample.d_min,
            d_max: self.sample.d_max,
        }
    }

    fn validate(&self) -> Result<(), InputError> {
        let s = &self.sample;
        let pos = |f: &str, v: Real, unit: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(InputError::range(
                    f,
                    v,
                    &format!("must be finite and > 0 ({unit})"),
                ))
            }
        };
        pos("sample.width", s.width, "m")?;
        pos("sample.height", s.height, "m")?;
        self.psd().validate()?;
        if s.width < 4.0 * s.d_max || s.height < 4.0 * s.d_max {
            return Err(InputError::range(
                "sample.width",
                s.width,
                "the sample must be at least 4 largest diameters wide and high",
            ));
        }
        let e = &self.engine;
        if !(e.ks_ratio.is_finite() && e.ks_ratio >= 0.0 && e.ks_ratio <= 10.0) {
            return Err(InputError::range(
                "engine.ks_ratio",
                e.ks_ratio,
                "must be in [0, 10]",
            ));
        }
        if !(e.k_wall_ratio.is_finite() && e.k_wall_ratio > 0.0 && e.k_wall_ratio <= 10.0) {
            return Err(InputError::range(
                "engine.k_wall_ratio",
                e.k_wall_ratio,
                "must be in (0, 10]",
            ));
        }
        if !(e.damping_beta.is_finite() && (0.0..1.0).contains(&e.damping_beta)) {
            return Err(InputError::range(
                "engine.damping_beta",
                e.damping_beta,
                "must be in [0, 1)",
            ));
        }
        if !(e.dt_factor.is_finite() && e.dt_factor > 0.0 && e.dt_factor <= 2.0) {
            return Err(InputError::range(
                "engine.dt_factor",
                e.dt_factor,
                "must be in (0, 2]",
            ));
        }
        e.params().validate().map_err(|err| match err {
            InputError::OutOfRange {
                field,
                value,
                allowed,
            } => InputError::OutOfRange {
                field: format!("engine.{field}"),
                value,
                allowed,
            },
            o => o,
        })?;
        if self.output.record_every == 0 {
            return Err(InputError::range(
                "output.record_every",
                0,
                "must be >= 1 (steps)",
            ));
        }
        let c = &self.consolidation;
        StageSpec::Consolidate {
            p0: c.p0,
            increment: c.increment,
            tolerance: c.tolerance,
            ubf: c.ubf,
            max_speed: c.max_speed,
            max_steps: MAX_STEPS,
        }
        .validate("consolidation")?;
        match &self.preparation {
            PreparationSpec::Pluviation { damping, ubf } => {
                StageSpec::Pluviate {
                    height: s.height,
                    damping: *damping,
                    ubf: *ubf,
                    max_steps: MAX_STEPS,
                }
                .validate("preparation")?;
            }
            PreparationSpec::Compaction {
                initial_void_ratio,
                target_void_ratio,
                unload,
                max_cycles,
            } => {
                if !(initial_void_ratio.is_finite() && (0.2..=1.0).contains(initial_void_ratio)) {
                    return Err(InputError::range(
                        "preparation.initial_void_ratio",
                        initial_void_ratio,
                        "must be in [0.2, 1] (random circle placement needs room)",
                    ));
                }
                StageSpec::Compact {
                    p0: c.p0,
                    target_e: *target_void_ratio,
                    unload: *unload,
                    max_cycles: *max_cycles,
                    tolerance: c.tolerance,
                    ubf: c.ubf,
                    max_speed: c.max_speed,
                    max_steps: MAX_STEPS,
                }
                .validate("preparation")?;
            }
            PreparationSpec::Packing { .. } => {}
        }
        for (k, st) in self.stages.iter().enumerate() {
            st.validate(&format!("stage[{k}]"))?;
        }
        Ok(())
    }

    /// The material file (`None` for `circles`), from `library_dir`.
    pub fn material(&self, library_dir: &Path) -> Result<Option<MaterialFile>, InputError> {
        if self.sample.material == "circles" {
            return Ok(None);
        }
        library::load(library_dir, &self.sample.material)
            .map(Some)
            .map_err(|e| match e {
                InputError::OutOfRange { value, allowed, .. } => InputError::OutOfRange {
                    field: "sample.material".into(),
                    value,
                    allowed: format!("{allowed}, or circles"),
                },
                o => o,
            })
    }

    /// Builds the run: initial scene and stages. `preset_dir` resolves a
    /// packing file.
    pub fn build(&self, library_dir: &Path, preset_dir: &Path) -> Result<Run, InputError> {
        self.build_unlocated(library_dir, preset_dir)
            .map_err(|e| self.locate(e))
    }

    fn build_unlocated(&self, library_dir: &Path, preset_dir: &Path) -> Result<Run, InputError> {
        let material = self.material(library_dir)?;
        let params = self.engine.params();
        let c = &self.consolidation;
        let consolidate = StageSpec::Consolidate {
            p0: c.p0,
            increment: c.increment,
            tolerance: c.tolerance,
            ubf: c.ubf,
            max_speed: c.max_speed,
            max_steps: MAX_STEPS,
        };
        let (scene, mut stages) = match &self.preparation {
            PreparationSpec::Pluviation { damping, ubf } => {
                let (circles, walls) = build::cloud(
                    &self.psd(),
                    material.as_ref(),
                    self.sample.width,
                    self.sample.height,
                    self.seed,
                );
                let grains = build::convert(
                    &circles,
                    material.as_ref(),
                    self.sample.orientation,
                    self.seed,
                );
                (
                    Scene {
                        params,
                        grains,
                        walls: Some(walls),
                    },
                    vec![
                        StageSpec::Pluviate {
                            height: self.sample.height,
                            damping: *damping,
                            ubf: *ubf,
                            max_steps: MAX_STEPS,
                        },
                        consolidate,
                    ],
                )
            }
            PreparationSpec::Compaction {
                initial_void_ratio,
                target_void_ratio,
                unload,
                max_cycles,
            } => {
                // Circles are placed at random at 70 % of their size, then
                // grown to full size (and the set void ratio) in steps.
                let scale = 0.7;
                let (circles, walls) = build::box_of_circles(
                    &self.psd(),
                    self.sample.width,
                    self.sample.height,
                    *initial_void_ratio,
                    scale,
                    self.seed,
                );
                let full: Vec<_> = circles.iter().map(|&(p, d)| (p, d / scale)).collect();
                let grains = build::convert(&full, None, self.sample.orientation, self.seed);
                let mut st = vec![
                    StageSpec::Grow {
                        from: scale,
                        steps: 6,
                        relax_steps: 3000,
                    },
                    StageSpec::Relax {
                        ubf: 1e-3,
                        max_steps: 200_000,
                    },
                ];
                if material.is_some() {
                    // Shape conversion, then shrunk to 60 % and grown back, so
                    // the overlaps it creates relax gently.
                    st.push(StageSpec::Convert);
                    st.push(StageSpec::Grow {
                        from: 0.6,
                        steps: 8,
                        relax_steps: 3000,
                    });
                    st.push(StageSpec::Relax {
                        ubf: 1e-3,
                        max_steps: 200_000,
                    });
                }
                st.push(StageSpec::Compact {
                    p0: c.p0,
                    target_e: *target_void_ratio,
                    unload: *unload,
                    max_cycles: *max_cycles,
                    tolerance: c.tolerance,
                    ubf: c.ubf,
                    max_speed: c.max_speed,
                    max_steps: MAX_STEPS,
                });
                (
                    Scene {
                        params,
                        grains,
                        walls: Some(walls),
                    },
                    st,
                )
            }
            PreparationSpec::Packing { file } => {
                let path = if file.is_absolute() {
                    file.clone()
                } else {
                    preset_dir.join(file)
                };
                let p = Packing::read(&path, true)?;
                let mut grains = p.grains();
                if let Some(m) = material.as_ref() {
                    // A packing of circles can be converted to the material.
                    if grains.iter().all(|g| g.disks.len() == 1)
                        && m.grains.iter().any(|g| g.disks.len() > 1)
                    {
                        let circles: Vec<_> = grains
                            .iter()
                            .map(|g| (g.disks[0].offset, 2.0 * g.disks[0].radius))
                            .collect();
                        grains =
                            build::convert(&circles, Some(m), self.sample.orientation, self.seed);
                    }
                }
                (
                    Scene {
                        params,
                        grains,
                        walls: p.walls(),
                    },
                    vec![
                        StageSpec::Relax {
                            ubf: 1e-3,
                            max_steps: 200_000,
                        },
                        consolidate,
                    ],
                )
            }
        };
        stages.extend(self.stages.iter().cloned());
        Run::new(
            scene,
            stages,
            material,
            self.sample.orientation,
            self.seed,
            self.output.record_every,
            c.by_hand,
        )
    }
}
