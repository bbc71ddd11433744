//! Grain sizes (docs/physics.md §2): an area-weighted distribution with a given D50 and
//! uniformity coefficient `Cu = D60/D10`, truncated to `[d_min, d_max]`.
//!
//! The area-weighted distribution is log-normal, `ln D ~ N(μ, σ)`, truncated
//! to `[d_min, d_max]`; `μ` and `σ` are solved so that the *truncated*
//! distribution has exactly the asked D50 and Cu. Grains are then drawn from
//! the number-weighted density `f_N(D) ∝ f_A(D)/D²` by stratified quantiles
//! (one grain per `1/n` of the number CDF), so even a sample of ~150 grains
//! has its D50 and Cu close to the target; the seeded stream only shuffles
//! their order.

use crate::error::InputError;
use crate::math::Real;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The size distribution asked for.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SizeDistribution {
    /// Area-weighted median diameter (m). Default 0.4 mm.
    pub d50: Real,
    /// Uniformity coefficient D60/D10, > 1. Default 1.5.
    pub cu: Real,
    /// Smallest diameter (m). Default 0.2 mm.
    pub d_min: Real,
    /// Largest diameter (m). Default 0.5 mm (paper).
    pub d_max: Real,
}

impl Default for SizeDistribution {
    fn default() -> Self {
        SizeDistribution {
            d50: 4e-4,
            cu: 1.5,
            d_min: 2e-4,
            d_max: 5e-4,
        }
    }
}

fn erf(x: Real) -> Real {
    // Abramowitz & Stegun 7.1.26, |error| < 1.5e-7.
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let y = 1.0
        - (((((1.061_405_429 * t - 1.453_152_027) * t) + 1.421_413_741) * t - 0.284_496_736) * t
            + 0.254_829_592)
            * t
            * (-x * x).exp();
    if x >= 0.0 {
        y
    } else {
        -y
    }
}

fn phi(z: Real) -> Real {
    0.5 * (1.0 + erf(z / std::f64::consts::SQRT_2))
}

/// Area-weighted CDF of the truncated log-normal at `d`.
fn cdf(mu: Real, sigma: Real, lo: Real, hi: Real, d: Real) -> Real {
    let f = |x: Real| phi((x.ln() - mu) / sigma);
    ((f(d) - f(lo)) / (f(hi) - f(lo))).clamp(0.0, 1.0)
}

/// The diameter at area-weighted quantile `q`.
fn quantile(mu: Real, sigma: Real, lo: Real, hi: Real, q: Real) -> Real {
    let (mut a, mut b) = (lo, hi);
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if cdf(mu, sigma, lo, hi, m) < q {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

impl SizeDistribution {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), InputError> {
        let pos = |f: &str, v: Real| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(InputError::range(f, v, "must be finite and > 0 (m)"))
            }
        };
        pos("sample.d50", self.d50)?;
        pos("sample.d_min", self.d_min)?;
        pos("sample.d_max", self.d_max)?;
        if !(self.cu.is_finite() && self.cu > 1.0 && self.cu < 10.0) {
            return Err(InputError::range(
                "sample.cu",
                self.cu,
                "must be in (1, 10)",
            ));
        }
        if !(self.d_min < self.d50 && self.d50 < self.d_max) {
            return Err(InputError::range(
                "sample.d50",
                self.d50,
                &format!(
                    "must lie between d_min = {} and d_max = {} (m)",
                    self.d_min, self.d_max
                ),
            ));
        }
        let (d10, d60) = (self.d50 / self.cu.powf(0.6), self.d50 * self.cu.powf(0.1));
        if d10 <= self.d_min * 1.001 || d60 >= self.d_max * 0.999 {
            return Err(InputError::range(
                "sample.cu",
                self.cu,
                "too wide for [d_min, d_max]: widen the bounds or lower cu",
            ));
        }
        Ok(())
    }

    /// `(μ, σ)` of the area-weighted log-normal whose truncation to
    /// `[d_min, d_max]` has the asked D50 and Cu.
    pub fn solve(&self) -> (Real, Real) {
        let (lo, hi) = (self.d_min, self.d_max);
        let (mut mu, mut sigma) = (self.d50.ln(), self.cu.ln() / 1.5349);
        for _ in 0..200 {
            // Fixed-point on μ for the median, then on σ for Cu.
            let d50 = quantile(mu, sigma, lo, hi, 0.5);
            mu += (self.d50 / d50).ln();
            let cu = quantile(mu, sigma, lo, hi, 0.6) / quantile(mu, sigma, lo, hi, 0.1);
            sigma *= (self.cu.ln() / cu.ln()).clamp(0.5, 2.0);
        }
        (mu, sigma)
    }

    /// `n` diameters, stratified over the number distribution, shuffled by `seed`.
    pub fn sample(&self, n: usize, seed: u64) -> Vec<Real> {
        let (mu, sigma) = self.solve();
        let (lo, hi) = (self.d_min, self.d_max);
        // Number CDF on a fine log grid: f_N ∝ f_A/D², f_A ∝ pdf of ln D /D.
        let m = 4000;
        let grid: Vec<Real> = (0..=m)
            .map(|k| lo * (hi / lo).powf(k as Real / m as Real))
            .collect();
        let mut cum = vec![0.0; m + 1];
        for k in 0..m {
            let (a, b) = (grid[k], grid[k + 1]);
            let mass = cdf(mu, sigma, lo, hi, b) - cdf(mu, sigma, lo, hi, a);
            let d = (a * b).sqrt();
            cum[k + 1] = cum[k] + mass / (d * d);
        }
        let total = cum[m];
        let mut out: Vec<Real> = (0..n)
            .map(|i| {
                let q = (i as Real + 0.5) / n as Real * total;
                let k = cum.partition_point(|&c| c < q).clamp(1, m);
                let t = (q - cum[k - 1]) / (cum[k] - cum[k - 1]).max(1e-300);
                grid[k - 1] * (grid[k] / grid[k - 1]).powf(t)
            })
            .collect();
        out.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
        out
    }

    /// Number of grains whose areas add up to about `area` (m²).
    pub fn count_for_area(&self, area: Real) -> usize {
        (area / self.mean_area()).round().max(1.0) as usize
    }

    /// The mean solid area of one grain (m²), from a fixed probe of 2000
    /// diameters.
    pub fn mean_area(&self) -> Real {
        let probe = self.sample(2000, 0);
        probe
            .iter()
            .map(|d| std::f64::consts::PI * d * d / 4.0)
            .sum::<Real>()
            / 2000.0
    }
}

/// Area-weighted `D_p` (the diameter below which a fraction `p` of the
/// solid area lies) of a set of diameters.
pub fn area_quantile(diameters: &[Real], p: Real) -> Real {
    let mut d: Vec<Real> = diameters.to_vec();
    d.sort_by(Real::total_cmp);
    let total: Real = d.iter().map(|x| x * x).sum();
    let mut acc = 0.0;
    for (k, x) in d.iter().enumerate() {
        let w = x * x;
        if acc + w >= p * total {
            // Interpolate within this grain's share.
            let prev = if k == 0 { *x } else { d[k - 1] };
            let t = (p * total - acc) / w;
            return prev + t * (x - prev);
        }
        acc += w;
    }
    *d.last().unwrap_or(&0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_hits_d50_and_cu() {
        let s = SizeDistribution::default();
        for n in [150, 1000] {
            let d = s.sample(n, 7);
            let (d10, d50, d60) = (
                area_quantile(&d, 0.1),
                area_quantile(&d, 0.5),
                area_quantile(&d, 0.6),
            );
            assert!((d50 / 4e-4 - 1.0).abs() < 0.02, "n {n}: D50 {d50}");
            assert!(
                (d60 / d10 / 1.5 - 1.0).abs() < 0.03,
                "n {n}: Cu {}",
                d60 / d10
            );
            assert!(d.iter().all(|&x| (2e-4..=5e-4).contains(&x)));
        }
    }
}
