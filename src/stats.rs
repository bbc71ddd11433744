//! Statistics of CSR–N results: per (material, preparation, CSR) group the
//! median and range of N and the fraction liquefied; per curve the fit
//! `CSR = a·N^(−b)` over the liquefied runs (least squares in log–log) and
//! the cyclic resistance `CRR = a·15^(−b)` at N = 15, with a percentile
//! bootstrap confidence interval (seeded: the same runs give the same
//! interval).

use crate::math::Real;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The N at which CRR is read off (the paper's and the field's choice).
pub const CRR_CYCLES: Real = 15.0;
/// Bootstrap resamples.
pub const BOOTSTRAP: usize = 2000;

/// The median of `v` (the mean of the middle two for an even count); NaN
/// when empty.
pub fn median(v: &[Real]) -> Real {
    let mut s: Vec<Real> = v.to_vec();
    s.sort_by(Real::total_cmp);
    match s.len() {
        0 => Real::NAN,
        n if n % 2 == 1 => s[n / 2],
        n => 0.5 * (s[n / 2 - 1] + s[n / 2]),
    }
}

/// A fitted `CSR = a·N^(−b)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PowerLaw {
    /// CSR at N = 1.
    pub a: Real,
    /// Exponent.
    pub b: Real,
}

impl PowerLaw {
    /// The CSR at `n` cycles.
    pub fn csr_at(&self, n: Real) -> Real {
        self.a * n.powf(-self.b)
    }
}

/// Least squares of `ln CSR = ln a − b·ln N` over `(N, CSR)` points;
/// `None` with fewer than two distinct N (no slope to fit).
pub fn fit_power_law(points: &[(Real, Real)]) -> Option<PowerLaw> {
    let pts: Vec<(Real, Real)> = points
        .iter()
        .filter(|(n, c)| *n > 0.0 && *c > 0.0 && n.is_finite() && c.is_finite())
        .map(|(n, c)| (n.ln(), c.ln()))
        .collect();
    let k = pts.len() as Real;
    if pts.len() < 2 {
        return None;
    }
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<Real>() / k,
        pts.iter().map(|p| p.1).sum::<Real>() / k,
    );
    let sxx: Real = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    if sxx <= 1e-12 {
        return None;
    }
    let sxy: Real = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let slope = sxy / sxx;
    Some(PowerLaw {
        a: (my - slope * mx).exp(),
        b: -slope,
    })
}

/// CRR at N = 15 with its 95 % bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Resistance {
    /// The fit over all points.
    pub fit: PowerLaw,
    /// `a·15^(−b)`.
    pub crr: Real,
    /// The 2.5 % and 97.5 % percentiles of the bootstrap CRRs, or why no
    /// interval can be estimated ([`interval_needs`]).
    pub interval: Result<(Real, Real), &'static str>,
    /// Points fitted.
    pub points: usize,
}

/// Why the points cannot give a bootstrap interval: fewer than three
/// points, or fewer than three distinct N (every resample of two clusters
/// of N refits nearly the same line, so the interval would look narrow
/// only because the clusters pin it); `None` when they can.
pub fn interval_needs(points: &[(Real, Real)]) -> Option<&'static str> {
    let mut n: Vec<Real> = points.iter().map(|p| p.0).collect();
    n.sort_by(Real::total_cmp);
    n.dedup();
    if points.len() < 3 {
        Some("fewer than 3 liquefied runs")
    } else if n.len() < 3 {
        Some("fewer than 3 distinct N")
    } else {
        None
    }
}

/// The CRR at N = 15 of `(N, CSR)` points of liquefied runs, with a
/// percentile bootstrap over the points (`seed` fixes the resamples;
/// resamples without two distinct N are drawn again).
pub fn resistance(points: &[(Real, Real)], seed: u64) -> Option<Resistance> {
    let fit = fit_power_law(points)?;
    if let Some(why) = interval_needs(points) {
        return Some(Resistance {
            fit,
            crr: fit.csr_at(CRR_CYCLES),
            interval: Err(why),
            points: points.len(),
        });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut crrs = Vec::with_capacity(BOOTSTRAP);
    let mut sample = Vec::with_capacity(points.len());
    let mut tries = 0;
    while crrs.len() < BOOTSTRAP && tries < 20 * BOOTSTRAP {
        tries += 1;
        sample.clear();
        for _ in 0..points.len() {
            sample.push(points[rng.random_range(0..points.len())]);
        }
        if let Some(f) = fit_power_law(&sample) {
            crrs.push(f.csr_at(CRR_CYCLES));
        }
    }
    crrs.sort_by(Real::total_cmp);
    let q = |p: Real| crrs[((p * (crrs.len() - 1) as Real).round() as usize).min(crrs.len() - 1)];
    Some(Resistance {
        fit,
        crr: fit.csr_at(CRR_CYCLES),
        interval: Ok((q(0.025), q(0.975))),
        points: points.len(),
    })
}

/// Spearman's rank correlation of two equally long series (average ranks
/// for ties); NaN with fewer than two points.
pub fn spearman(x: &[Real], y: &[Real]) -> Real {
    fn ranks(v: &[Real]) -> Vec<Real> {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
        let mut r = vec![0.0; v.len()];
        let mut i = 0;
        while i < idx.len() {
            let mut j = i;
            while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
                j += 1;
            }
            let rank = 0.5 * (i + j) as Real + 1.0;
            for &k in &idx[i..=j] {
                r[k] = rank;
            }
            i = j + 1;
        }
        r
    }
    if x.len() < 2 || x.len() != y.len() {
        return Real::NAN;
    }
    let (rx, ry) = (ranks(x), ranks(y));
    let n = x.len() as Real;
    let (mx, my) = (rx.iter().sum::<Real>() / n, ry.iter().sum::<Real>() / n);
    let cov: Real = rx.iter().zip(&ry).map(|(a, b)| (a - mx) * (b - my)).sum();
    let vx: Real = rx.iter().map(|a| (a - mx).powi(2)).sum();
    let vy: Real = ry.iter().map(|b| (b - my).powi(2)).sum();
    cov / (vx * vy).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_of_odd_and_even_counts() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(&[]).is_nan());
    }

    #[test]
    fn an_exact_power_law_is_recovered_with_a_point_interval() {
        let law = PowerLaw { a: 0.3, b: 0.25 };
        let pts: Vec<_> = [1.5, 3.0, 7.5, 20.0, 48.0]
            .iter()
            .map(|&n| (n, law.csr_at(n)))
            .collect();
        let r = resistance(&pts, 1).unwrap();
        assert!((r.fit.a - 0.3).abs() < 1e-12 && (r.fit.b - 0.25).abs() < 1e-12);
        let crr = 0.3 * 15f64.powf(-0.25);
        assert!((r.crr - crr).abs() < 1e-12);
        let (lo, hi) = r.interval.unwrap();
        assert!(
            (lo - crr).abs() < 1e-12 && (hi - crr).abs() < 1e-12,
            "{r:?}"
        );
    }

    /// Two liquefied runs, or runs at two N only, give a fit but no
    /// interval, and say why rather than a zero-width one.
    #[test]
    fn too_few_points_or_n_say_so() {
        let two = [(2.0, 0.1), (10.0, 0.05)];
        let r = resistance(&two, 1).unwrap();
        assert_eq!(r.interval, Err("fewer than 3 liquefied runs"));
        let clusters = [(0.5, 0.1), (0.5, 0.12), (0.5, 0.2), (12.5, 0.03)];
        let r = resistance(&clusters, 1).unwrap();
        assert_eq!(r.interval, Err("fewer than 3 distinct N"));
        assert!(r.crr > 0.0);
    }

    #[test]
    fn scatter_widens_the_interval_around_the_fit() {
        let law = PowerLaw { a: 0.3, b: 0.25 };
        let pts: Vec<_> = (0..30)
            .map(|k| {
                let n = 1.0 + k as Real * 2.0;
                let noise = if k % 2 == 0 { 1.05 } else { 0.95 };
                (n, law.csr_at(n) * noise)
            })
            .collect();
        let r = resistance(&pts, 7).unwrap();
        let (lo, hi) = r.interval.unwrap();
        assert!(lo < r.crr && r.crr < hi, "{r:?}");
        assert!(hi - lo < 0.2 * r.crr, "{r:?}");
        assert_eq!(r, resistance(&pts, 7).unwrap(), "seeded: the same interval");
    }

    #[test]
    fn one_distinct_n_has_no_fit() {
        assert!(fit_power_law(&[(2.0, 0.1), (2.0, 0.2)]).is_none());
    }

    #[test]
    fn spearman_of_monotone_and_reversed_series() {
        let x = [0.0, 10.0, 20.0, 30.0];
        assert!((spearman(&x, &[1.0, 2.0, 5.0, 9.0]) - 1.0).abs() < 1e-12);
        assert!((spearman(&x, &[9.0, 5.0, 2.0, 1.0]) + 1.0).abs() < 1e-12);
    }
}
