//! Whether a polygon is simple, in time close to `n log n`: its points are
//! first brought to unit size (so every tolerance is relative, and a grain
//! drawn in metres, micrometres or light years is judged alike), then the
//! edges are swept by their x-extent (sort and prune), and only edges whose
//! extents overlap in x and in y are tested, with orientation signs.

use crate::math::{cross, Real, Vec2};

/// Orientations smaller than this (in unit-size coordinates) count as
/// collinear.
const EPS: Real = 1e-12;

/// The points moved and scaled so that their bounding box is centred on
/// the origin with a half-width of 1 along its longer side. `None` when
/// every point is the same.
pub fn unit_size(p: &[Vec2]) -> Option<Vec<Vec2>> {
    let m = p
        .iter()
        .map(|q| q.x.abs().max(q.y.abs()))
        .fold(0.0, Real::max);
    if m == 0.0 {
        return None;
    }
    // Divide by the largest coordinate first: nothing below can overflow.
    let q: Vec<Vec2> = p.iter().map(|v| v / m).collect();
    let mut lo = Vec2::repeat(Real::INFINITY);
    let mut hi = Vec2::repeat(Real::NEG_INFINITY);
    for v in &q {
        lo = lo.inf(v);
        hi = hi.sup(v);
    }
    let half = 0.5 * (hi - lo).max();
    if half <= 0.0 || !half.is_normal() {
        return None;
    }
    let c = 0.5 * (lo + hi);
    Some(q.iter().map(|v| (v - c) / half).collect())
}

fn sign(v: Real) -> i8 {
    if v > EPS {
        1
    } else if v < -EPS {
        -1
    } else {
        0
    }
}

/// Whether `q`, collinear with `a`–`b`, lies within its extent.
fn within(a: Vec2, b: Vec2, q: Vec2) -> bool {
    q.x >= a.x.min(b.x) - EPS
        && q.x <= a.x.max(b.x) + EPS
        && q.y >= a.y.min(b.y) - EPS
        && q.y <= a.y.max(b.y) + EPS
}

/// Whether the segments `a`–`b` and `c`–`d` cross or touch.
pub fn segments_meet(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let o1 = sign(cross(b - a, c - a));
    let o2 = sign(cross(b - a, d - a));
    let o3 = sign(cross(d - c, a - c));
    let o4 = sign(cross(d - c, b - c));
    if o1 * o2 < 0 && o3 * o4 < 0 {
        return true;
    }
    (o1 == 0 && within(a, b, c))
        || (o2 == 0 && within(a, b, d))
        || (o3 == 0 && within(c, d, a))
        || (o4 == 0 && within(c, d, b))
}

/// The first pair of non-adjacent edges `(i, j)`, `i < j`, that meet, in
/// the sweep's order; edge `i` runs from point `i` to point `i + 1`. `p`
/// should be of unit size ([`unit_size`]).
pub fn first_crossing(p: &[Vec2]) -> Option<(usize, usize)> {
    let n = p.len();
    let end = |e: usize| (p[e], p[(e + 1) % n]);
    let x_lo = |e: usize| p[e].x.min(p[(e + 1) % n].x);
    let x_hi = |e: usize| p[e].x.max(p[(e + 1) % n].x);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| x_lo(a).total_cmp(&x_lo(b)).then(a.cmp(&b)));
    let mut active: Vec<usize> = Vec::new();
    for &e in &order {
        let x = x_lo(e);
        active.retain(|&a| x_hi(a) >= x - EPS);
        let (a, b) = end(e);
        let (y0, y1) = (a.y.min(b.y), a.y.max(b.y));
        for &f in &active {
            let adjacent = (e + 1) % n == f || (f + 1) % n == e;
            if adjacent {
                continue;
            }
            let (c, d) = end(f);
            if c.y.max(d.y) < y0 - EPS || c.y.min(d.y) > y1 + EPS {
                continue;
            }
            if segments_meet(a, b, c, d) {
                return Some((e.min(f), e.max(f)));
            }
        }
        active.push(e);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(p: &[Vec2]) -> bool {
        let n = p.len();
        (0..n).any(|i| {
            (i + 1..n).any(|j| {
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                !adjacent && segments_meet(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])
            })
        })
    }

    #[test]
    fn sweep_agrees_with_all_pairs_on_random_polygons() {
        let mut s: u64 = 11;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as Real / (1u64 << 53) as Real
        };
        let (mut simple, mut crossing) = (0, 0);
        for _ in 0..2000 {
            let n = 4 + (rnd() * 9.0) as usize;
            // Star-shaped polygons with jittered angles: some simple, some not.
            let p: Vec<Vec2> = (0..n)
                .map(|k| {
                    let t = (k as Real + 1.6 * (rnd() - 0.5)) / n as Real * std::f64::consts::TAU;
                    let r = 0.3 + rnd();
                    Vec2::new(r * t.cos(), r * t.sin())
                })
                .collect();
            let q = unit_size(&p).unwrap();
            let want = brute(&q);
            assert_eq!(first_crossing(&q).is_some(), want, "{p:?}");
            if want {
                crossing += 1;
            } else {
                simple += 1;
            }
        }
        assert!(
            simple > 100 && crossing > 100,
            "{simple} simple, {crossing} crossing"
        );
    }

    #[test]
    fn unit_size_survives_extreme_scales() {
        for s in [1e-300, 1e-20, 1.0, 1e200, 1e300] {
            let p = [
                Vec2::new(0.0, 0.0),
                Vec2::new(s, 0.0),
                Vec2::new(s, s),
                Vec2::new(0.0, s),
            ];
            let q = unit_size(&p).unwrap();
            assert!(q
                .iter()
                .all(|v| v.x.abs() <= 1.0 + 1e-15 && v.y.abs() <= 1.0 + 1e-15));
            assert_eq!(first_crossing(&q), None, "a square of side {s} is simple");
        }
    }
}
