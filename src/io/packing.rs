//! Packing files (docs/physics.md §8): a CSV with header `x,y,r` (metres), optionally a
//! fourth column `grain` grouping disks into clumps, and the box in a
//! sidecar `NAME.box` holding `xmin xmax ymin ymax`. Every malformed line is
//! reported with its file and line number.

use crate::error::InputError;
use crate::math::{Real, Vec2};
use crate::model::{DiskShape, Walls};
use crate::scene::GrainSpec;
use std::path::{Path, PathBuf};

/// A packing read from disk.
#[derive(Debug, Clone, PartialEq)]
pub struct Packing {
    /// Disks: centre, radius and grain label (the line number when the file
    /// has no `grain` column).
    pub disks: Vec<(Vec2, Real, u64)>,
    /// The box `[xmin, xmax, ymin, ymax]`, if a `.box` file was found.
    pub bounds: Option<[Real; 4]>,
}

fn file_err(path: &Path, line: Option<usize>, message: impl Into<String>) -> InputError {
    InputError::File {
        path: path.to_path_buf(),
        line,
        message: message.into(),
    }
}

/// The sidecar box path of a packing: `NAME.csv` → `NAME.box`.
pub fn box_path(csv: &Path) -> PathBuf {
    csv.with_extension("box")
}

impl Packing {
    /// Reads `path` and, when present, its `.box` sidecar (`require_box`
    /// makes a missing one an error). A `packings/NAME.csv` that is not on
    /// disk is the shipped packing of that name, if there is one
    /// ([`BUILTIN`]), as a preset's name is the shipped preset.
    pub fn read(path: &Path, require_box: bool) -> Result<Packing, InputError> {
        if !path.exists() {
            if let Some((_, csv, bx)) = shipped(path) {
                let mut p = Packing::parse(csv, path)?;
                p.bounds = Some(parse_box(bx, &box_path(path))?);
                return Ok(p);
            }
        }
        let text = super::input::read_text(path)?;
        let mut p = Packing::parse(&text, path)?;
        let bp = box_path(path);
        p.bounds = if bp.exists() {
            Some(read_box(&bp)?)
        } else if require_box {
            return Err(file_err(
                &bp,
                None,
                "missing: a packing needs its box file `xmin xmax ymin ymax`",
            ));
        } else {
            None
        };
        if let Some(b) = p.bounds {
            p.check_box(b, &bp)?;
        }
        Ok(p)
    }

    /// Checks that the box holds the disks and is not so much larger than
    /// them that the walls would take for ever to reach them.
    fn check_box(&self, b: [Real; 4], path: &Path) -> Result<(), InputError> {
        let [x0, x1, y0, y1] = b;
        let (w, h) = (x1 - x0, y1 - y0);
        if !(w.is_finite() && h.is_finite()) {
            return Err(file_err(
                path,
                Some(1),
                format!("the box {w:e} m × {h:e} m overflows; its sides must be below 1e100 m"),
            ));
        }
        let mut lo = Vec2::repeat(Real::INFINITY);
        let mut hi = Vec2::repeat(Real::NEG_INFINITY);
        for (k, &(p, r, _)) in self.disks.iter().enumerate() {
            if p.x < x0 || p.x > x1 || p.y < y0 || p.y > y1 {
                return Err(file_err(
                    path,
                    Some(1),
                    format!(
                        "disk {} (line {}) at ({}, {}) lies outside the box [{x0}, {x1}] × [{y0}, {y1}] (m)",
                        k + 1,
                        k + 2,
                        p.x,
                        p.y
                    ),
                ));
            }
            if 2.0 * r > w.min(h) {
                return Err(file_err(
                    path,
                    Some(1),
                    format!(
                        "disk {} (line {}) of radius {r:e} m does not fit in the box ({w:e} m × {h:e} m)",
                        k + 1,
                        k + 2
                    ),
                ));
            }
            lo = lo.inf(&(p - Vec2::repeat(r)));
            hi = hi.sup(&(p + Vec2::repeat(r)));
        }
        let extent = hi - lo;
        const ROOMY: Real = 10.0;
        if w > ROOMY * extent.x || h > ROOMY * extent.y {
            return Err(file_err(
                path,
                Some(1),
                format!(
                    "the box ({w:e} m × {h:e} m) is more than {ROOMY} times the extent of its disks ({:e} m × {:e} m); the walls would take for ever to reach them: give the box the packing was made in",
                    extent.x, extent.y
                ),
            ));
        }
        Ok(())
    }

    /// Parses a packing's CSV text (`path` names it in messages), without
    /// its box.
    pub fn parse(text: &str, path: &Path) -> Result<Packing, InputError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text.lines().enumerate();
        let (_, header) = lines
            .next()
            .ok_or_else(|| file_err(path, Some(1), "empty file; expected the header `x,y,r`"))?;
        let cols: Vec<&str> = header.split(',').map(str::trim).collect();
        let with_grain = match cols.as_slice() {
            ["x", "y", "r"] => false,
            ["x", "y", "r", "grain"] => true,
            _ => {
                return Err(file_err(
                    path,
                    Some(1),
                    format!("header is `{header}`; expected `x,y,r` or `x,y,r,grain`"),
                ))
            }
        };
        let want = if with_grain { 4 } else { 3 };
        let mut disks = Vec::new();
        for (k, line) in lines {
            let ln = k + 1;
            if line.trim().is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != want {
                return Err(file_err(
                    path,
                    Some(ln),
                    format!("{} fields; expected {want}", fields.len()),
                ));
            }
            let num = |i: usize, name: &str| -> Result<Real, InputError> {
                let v: Real = fields[i].parse().map_err(|_| {
                    file_err(
                        path,
                        Some(ln),
                        format!("{name} = `{}` is not a number", fields[i]),
                    )
                })?;
                if !v.is_finite() {
                    return Err(file_err(
                        path,
                        Some(ln),
                        format!("{name} = {v} is not finite"),
                    ));
                }
                if v.abs() >= MAX_LENGTH {
                    return Err(file_err(
                        path,
                        Some(ln),
                        format!("{name} = {v:e}: must be below {MAX_LENGTH:e} in size (m)"),
                    ));
                }
                Ok(v)
            };
            let (x, y, r) = (num(0, "x")?, num(1, "y")?, num(2, "r")?);
            if r <= 0.0 {
                return Err(file_err(
                    path,
                    Some(ln),
                    format!("r = {r}: radius must be > 0 (m)"),
                ));
            }
            let grain = if with_grain {
                fields[3].parse::<u64>().map_err(|_| {
                    file_err(
                        path,
                        Some(ln),
                        format!("grain = `{}` is not a whole number >= 0", fields[3]),
                    )
                })?
            } else {
                ln as u64
            };
            disks.push((Vec2::new(x, y), r, grain));
        }
        if disks.is_empty() {
            return Err(file_err(path, None, "no disks after the header"));
        }
        Ok(Packing {
            disks,
            bounds: None,
        })
    }

    /// Groups the disks into grains by label, in order of first appearance.
    pub fn grains(&self) -> Vec<GrainSpec> {
        let mut order: Vec<u64> = Vec::new();
        let mut index = std::collections::BTreeMap::new();
        let mut members: Vec<Vec<DiskShape>> = Vec::new();
        for &(p, r, g) in &self.disks {
            let k = *index.entry(g).or_insert_with(|| {
                order.push(g);
                members.push(Vec::new());
                members.len() - 1
            });
            members[k].push(DiskShape {
                offset: p,
                radius: r,
            });
        }
        members
            .into_iter()
            .map(GrainSpec::from_world_disks)
            .collect()
    }

    /// Fixed walls on the box.
    pub fn walls(&self) -> Option<Walls> {
        self.bounds.and_then(|b| Walls::new(b).ok())
    }
}

/// The largest coordinate or radius a packing may hold (m): beyond it,
/// squares of lengths overflow.
pub const MAX_LENGTH: Real = crate::scene::MAX_LENGTH;

/// The packings shipped in the binary: name, CSV and box. The teaching
/// preset starts from one, so that it opens on a pluviated sample
/// (regenerate with `benches/teaching_packing.sh`).
pub const BUILTIN: &[(&str, &str, &str)] = &[(
    "teaching_ottawa_rounded",
    include_str!("../../presets/packings/teaching_ottawa_rounded.csv"),
    include_str!("../../presets/packings/teaching_ottawa_rounded.box"),
)];

/// The shipped packing a missing `…/packings/NAME.csv` names.
fn shipped(path: &Path) -> Option<&'static (&'static str, &'static str, &'static str)> {
    let dir = path.parent()?.file_name()?;
    let name = path.file_stem()?.to_str()?;
    if dir != "packings" || path.extension()? != "csv" {
        return None;
    }
    BUILTIN.iter().find(|b| b.0 == name)
}

/// Reads a `.box` file: four numbers `xmin xmax ymin ymax`.
pub fn read_box(path: &Path) -> Result<[Real; 4], InputError> {
    let text = super::input::read_text(path)?;
    parse_box(&text, path)
}

/// Parses a box's text (`path` names it in messages).
fn parse_box(text: &str, path: &Path) -> Result<[Real; 4], InputError> {
    let nums: Vec<&str> = text.split_whitespace().collect();
    if nums.len() != 4 {
        return Err(file_err(
            path,
            Some(1),
            format!("{} numbers; expected 4: xmin xmax ymin ymax", nums.len()),
        ));
    }
    let mut b = [0.0; 4];
    for (k, s) in nums.iter().enumerate() {
        b[k] = s
            .parse::<Real>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| file_err(path, Some(1), format!("`{s}` is not a finite number")))?;
    }
    if b[1] <= b[0] || b[3] <= b[2] {
        return Err(file_err(
            path,
            Some(1),
            format!("box {b:?} needs xmin < xmax and ymin < ymax"),
        ));
    }
    Ok(b)
}
