//! Factor effects of a two-level study on one response: each factor's main
//! effect and every two-factor interaction, as the difference between the
//! mean response of the cells at the effect's + and − sign (the cells'
//! means first, so a cell with more runs weighs no more), with a
//! percentile bootstrap 95 % interval that resamples the runs within each
//! cell (seeded: the same runs give the same interval).

use crate::math::Real;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeSet;

/// Bootstrap resamples.
const BOOTSTRAP: usize = 2000;

/// One estimated effect.
#[derive(Debug, Clone, PartialEq)]
pub struct Effect {
    /// The factors whose product it is (one: a main effect; two: an
    /// interaction).
    pub factors: BTreeSet<usize>,
    /// Mean response at + minus mean response at −.
    pub estimate: Real,
    /// The 95 % interval's ends (equal to the estimate when every cell has
    /// one run, so nothing can be resampled).
    pub interval: (Real, Real),
}

/// The sign (±1) of `effect` in a cell of coded levels (level 1 is +).
fn sign(cell: &[usize], effect: &BTreeSet<usize>) -> Real {
    let minus = effect.iter().filter(|&&i| cell[i] == 0).count();
    if minus % 2 == 0 {
        1.0
    } else {
        -1.0
    }
}

/// The effects of a two-level design: `cells` the coded levels of each
/// cell, `runs` (cell, response) pairs (non-finite responses, failed runs,
/// left out). `None` when some cell has no run, so no contrast is
/// balanced.
pub fn effects(cells: &[Vec<usize>], runs: &[(usize, Real)], seed: u64) -> Option<Vec<Effect>> {
    let mut by_cell: Vec<Vec<Real>> = vec![Vec::new(); cells.len()];
    for &(c, y) in runs {
        if y.is_finite() {
            by_cell[c].push(y);
        }
    }
    let groups: Vec<Vec<(Real, Vec<Real>)>> = by_cell.into_iter().map(|v| vec![(1.0, v)]).collect();
    weighted_effects(cells, &groups, seed)
}

/// The effects on a combination of groups: each cell's value is the sum
/// of its groups' weights times their mean (a material contrast: the
/// `plus` materials at +1/n, the `minus` ones at −1/m), the bootstrap
/// resampling the runs within each group. `None` when some group has no
/// run.
pub fn weighted_effects(
    cells: &[Vec<usize>],
    groups: &[Vec<(Real, Vec<Real>)>],
    seed: u64,
) -> Option<Vec<Effect>> {
    let k = cells.first()?.len();
    if groups.iter().flatten().any(|(_, v)| v.is_empty()) {
        return None;
    }
    let mut list: Vec<BTreeSet<usize>> = (0..k).map(|i| BTreeSet::from([i])).collect();
    for i in 0..k {
        for j in i + 1..k {
            list.push(BTreeSet::from([i, j]));
        }
    }
    let contrast = |means: &[Real], e: &BTreeSet<usize>| {
        let (mut plus, mut minus, mut np, mut nm) = (0.0, 0.0, 0usize, 0usize);
        for (c, &m) in cells.iter().zip(means) {
            if sign(c, e) > 0.0 {
                plus += m;
                np += 1;
            } else {
                minus += m;
                nm += 1;
            }
        }
        plus / np as Real - minus / nm as Real
    };
    let mean = |v: &[Real]| v.iter().sum::<Real>() / v.len() as Real;
    let value = |g: &[(Real, Vec<Real>)]| g.iter().map(|(w, v)| w * mean(v)).sum::<Real>();
    let means: Vec<Real> = groups.iter().map(|g| value(g)).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut draws: Vec<Vec<Real>> = vec![Vec::with_capacity(BOOTSTRAP); list.len()];
    let resamplable = groups.iter().flatten().any(|(_, v)| v.len() > 1);
    if resamplable {
        let mut resampled = vec![0.0; cells.len()];
        for _ in 0..BOOTSTRAP {
            for (m, g) in resampled.iter_mut().zip(groups) {
                *m = g
                    .iter()
                    .map(|(w, v)| {
                        w * ((0..v.len())
                            .map(|_| v[rng.random_range(0..v.len())])
                            .sum::<Real>()
                            / v.len() as Real)
                    })
                    .sum::<Real>();
            }
            for (d, e) in draws.iter_mut().zip(&list) {
                d.push(contrast(&resampled, e));
            }
        }
    }
    Some(
        list.iter()
            .zip(draws.iter_mut())
            .map(|(e, d)| {
                let estimate = contrast(&means, e);
                let interval = if d.is_empty() {
                    (estimate, estimate)
                } else {
                    d.sort_by(Real::total_cmp);
                    let q = |p: Real| d[(p * (d.len() - 1) as Real).round() as usize];
                    (q(0.025), q(0.975))
                };
                Effect {
                    factors: e.clone(),
                    estimate,
                    interval,
                }
            })
            .collect(),
    )
}

/// The mean over the `plus` groups' means minus that over the `minus`
/// groups' (each group the runs of one material in one cell), with a
/// percentile bootstrap 95 % interval resampling the runs of each group;
/// `None` when a group has no run.
pub fn contrast(plus: &[Vec<Real>], minus: &[Vec<Real>], seed: u64) -> Option<Effect> {
    if plus.iter().chain(minus).any(Vec::is_empty) || plus.is_empty() || minus.is_empty() {
        return None;
    }
    let mean = |v: &[Real]| v.iter().sum::<Real>() / v.len() as Real;
    let of = |p: &[Real], m: &[Real]| mean(p) - mean(m);
    let means = |g: &[Vec<Real>]| g.iter().map(|v| mean(v)).collect::<Vec<_>>();
    let estimate = of(&means(plus), &means(minus));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut draw = |g: &[Vec<Real>]| {
        g.iter()
            .map(|v| {
                (0..v.len())
                    .map(|_| v[rng.random_range(0..v.len())])
                    .sum::<Real>()
                    / v.len() as Real
            })
            .collect::<Vec<_>>()
    };
    let mut d: Vec<Real> = (0..BOOTSTRAP)
        .map(|_| {
            let p = draw(plus);
            let m = draw(minus);
            of(&p, &m)
        })
        .collect();
    d.sort_by(Real::total_cmp);
    let q = |p: Real| d[(p * (d.len() - 1) as Real).round() as usize];
    Some(Effect {
        factors: BTreeSet::new(),
        estimate,
        interval: (q(0.025), q(0.975)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::design::Design;

    /// A synthetic 2³ table, y = 10 + 2·A − 1.5·B + 0.5·A·C (coded ±1),
    /// plus seeded noise of sd 0.1 on 5 runs a cell: the effects (twice
    /// the coefficients) are recovered within their intervals, the null
    /// ones' intervals hold zero.
    #[test]
    fn known_effects_are_recovered_from_a_synthetic_table() {
        let cells = Design::Full.cells(&[2, 2, 2]);
        let x = |l: usize| if l == 1 { 1.0 } else { -1.0 };
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut runs = Vec::new();
        for (i, c) in cells.iter().enumerate() {
            for _ in 0..5 {
                let noise: Real = (0..12).map(|_| rng.random::<Real>()).sum::<Real>() - 6.0;
                let y = 10.0 + 2.0 * x(c[0]) - 1.5 * x(c[1]) + 0.5 * x(c[0]) * x(c[2]);
                runs.push((i, y + 0.1 * noise));
            }
        }
        let e = effects(&cells, &runs, 1).unwrap();
        let find = |f: &[usize]| {
            let f: BTreeSet<usize> = f.iter().copied().collect();
            e.iter().find(|x| x.factors == f).unwrap().clone()
        };
        for (f, want) in [
            (&[0][..], 4.0),
            (&[1], -3.0),
            (&[2], 0.0),
            (&[0, 1], 0.0),
            (&[0, 2], 1.0),
            (&[1, 2], 0.0),
        ] {
            let got = find(f);
            assert!(
                (got.estimate - want).abs() < 0.1,
                "{f:?}: {} against {want}",
                got.estimate
            );
            assert!(
                got.interval.0 <= want && want <= got.interval.1,
                "{f:?}: {want} outside {:?}",
                got.interval
            );
            assert!(
                got.interval.1 - got.interval.0 < 0.3,
                "{f:?}: {:?}",
                got.interval
            );
        }
        assert_eq!(e.len(), 6, "3 main effects and 3 interactions");
        assert_eq!(effects(&cells, &runs, 1), Some(e), "seeded");
        assert!(
            effects(&cells, &runs[5..], 1).is_none(),
            "a cell without runs"
        );
    }

    /// Two materials 0.03 apart with noise of sd 0.005: the contrast is
    /// 0.03 within its interval, which excludes zero; equal groups give an
    /// interval about zero.
    #[test]
    fn a_material_contrast_and_its_interval() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut group = |m: Real| {
            (0..5)
                .map(|_| m + 0.005 * ((0..12).map(|_| rng.random::<Real>()).sum::<Real>() - 6.0))
                .collect::<Vec<_>>()
        };
        let (a, b, c) = (group(0.28), group(0.25), group(0.25));
        let e = contrast(&[a], std::slice::from_ref(&b), 1).unwrap();
        assert!((e.estimate - 0.03).abs() < 0.006, "{e:?}");
        assert!(
            e.interval.0 > 0.0 && e.interval.0 <= e.estimate && e.estimate <= e.interval.1,
            "{e:?}"
        );
        let e = contrast(&[b], &[c], 1).unwrap();
        assert!(e.interval.0 < 0.0 && 0.0 < e.interval.1, "{e:?}");
        assert!(contrast(&[vec![]], &[vec![1.0]], 1).is_none());
    }

    /// A contrast that grows with A only: plus = 0.28 + 0.01·A + 0.01·B,
    /// minus = 0.25 + 0.01·B (coded ±1, noise sd 0.002, 5 runs a group):
    /// the contrast's A effect is 0.02 with an interval excluding zero, B's
    /// and AB's are zero although B moves both materials.
    #[test]
    fn effects_on_a_contrast_are_recovered() {
        let cells = Design::Full.cells(&[2, 2]);
        let x = |l: usize| if l == 1 { 1.0 } else { -1.0 };
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut runs = |m: Real| -> Vec<Real> {
            (0..5)
                .map(|_| m + 0.002 * ((0..12).map(|_| rng.random::<Real>()).sum::<Real>() - 6.0))
                .collect()
        };
        let groups: Vec<Vec<(Real, Vec<Real>)>> = cells
            .iter()
            .map(|c| {
                let plus = 0.28 + 0.01 * x(c[0]) + 0.01 * x(c[1]);
                let minus = 0.25 + 0.01 * x(c[1]);
                vec![(1.0, runs(plus)), (-1.0, runs(minus))]
            })
            .collect();
        let e = weighted_effects(&cells, &groups, 1).unwrap();
        let get = |f: &[usize]| {
            let f: BTreeSet<usize> = f.iter().copied().collect();
            e.iter().find(|x| x.factors == f).unwrap().clone()
        };
        // The estimates' sd is about 0.0013: bounds of 4 sd.
        let a = get(&[0]);
        assert!((a.estimate - 0.02).abs() < 0.005, "{a:?}");
        assert!(
            a.interval.0 > 0.0 && a.interval.0 < a.estimate && a.estimate < a.interval.1,
            "{a:?}"
        );
        for f in [&[1][..], &[0, 1]] {
            let g = get(f);
            assert!(g.estimate.abs() < 0.005, "{f:?}: {g:?}");
        }
        let mut short = groups.clone();
        short[2][1].1.clear();
        assert!(
            weighted_effects(&cells, &short, 1).is_none(),
            "a group without runs"
        );
    }
}
