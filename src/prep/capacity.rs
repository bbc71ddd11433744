//! Whether a sample fits: the grains and memory a sample of a given size
//! would need, estimated before anything is built, against what the
//! machine can hold. A sample beyond [`LARGE_GRAINS`] needs an explicit
//! `--allow-large`; one beyond the machine's memory, or beyond what disk
//! indices can count, is refused outright.

use crate::error::InputError;
use crate::math::Real;

/// Grains above which a sample is built only when asked for explicitly:
/// 500 times the paper's box, minutes per thousand steps on 2 cores.
pub const LARGE_GRAINS: Real = 100_000.0;

/// Memory per disk (bytes), for the estimate. Measured: a run of 6,649
/// Daytona grains (79,352 disks) peaked at 50 MB resident, 20 MB of it the
/// program itself, so about 400 B per disk (state, contacts, neighbour
/// list); doubled for the history and the figures written at the end.
pub const BYTES_PER_DISK: Real = 1024.0;

/// What a sample of `grains` grains of `disks_per_grain` disks would
/// need; `field` and `value` name the input that sets the size.
pub fn check(
    grains: Real,
    disks_per_grain: Real,
    allow_large: bool,
    field: &str,
    value: Real,
) -> Result<(), InputError> {
    let disks = grains * disks_per_grain;
    let bytes = disks * BYTES_PER_DISK;
    let size = format!(
        "the sample would hold about {} grains ({} disks, about {} of memory)",
        count(grains),
        count(disks),
        memory(bytes)
    );
    if !disks.is_finite() || disks > u32::MAX as Real {
        return Err(InputError::range(
            field,
            value,
            &format!(
                "{size}: more than the {} disks grainlab can index",
                u32::MAX
            ),
        ));
    }
    if let Some(free) = available_memory() {
        if bytes > free {
            return Err(InputError::range(
                field,
                value,
                &format!(
                    "{size}: more than this machine's {} available",
                    memory(free)
                ),
            ));
        }
    }
    if grains > LARGE_GRAINS && !allow_large {
        return Err(InputError::range(
            field,
            value,
            &format!(
                "{size}: more than {} grains; check the units (m), or pass --allow-large to build it",
                count(LARGE_GRAINS)
            ),
        ));
    }
    Ok(())
}

/// `MemAvailable` of `/proc/meminfo` (bytes), where there is one.
fn available_memory() -> Option<Real> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: Real = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

fn count(n: Real) -> String {
    if n < 1e6 {
        format!("{n:.0}")
    } else {
        format!("{n:.1e}")
    }
}

fn memory(bytes: Real) -> String {
    match bytes {
        b if b < 1e6 => format!("{:.0} kB", b / 1e3),
        b if b < 1e9 => format!("{:.0} MB", b / 1e6),
        b if b < 1e12 => format!("{:.1} GB", b / 1e9),
        b => format!("{:.1e} GB", b / 1e9),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_passes_large_needs_asking_and_huge_is_refused() {
        assert!(check(185.0, 12.0, false, "sample.width", 5e-3).is_ok());
        let e = check(2.7e5, 12.0, false, "sample.width", 0.15)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("270000 grains") && (e.contains("--allow-large") || e.contains("available")),
            "{e}"
        );
        let e = check(Real::INFINITY, 12.0, true, "sample.width", 1e308)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("sample.width = 1e308") && e.contains("can index"),
            "{e}"
        );
        let e = check(1e9, 12.0, true, "sample.width", 50.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("can index") || e.contains("available"), "{e}");
    }
}
