//! Grain outlines: closed, simple polygons and the geometry the shape
//! library needs — area, centroid, equal-arc resampling, containment,
//! distance to the boundary, convex hull. The only place outside the
//! contact code that calls parry (`parry2d-f64`).

use super::simple;
use crate::math::{cross, Real, Vec2};
use parry2d_f64::math::Point;
use parry2d_f64::query::PointQuery;
use parry2d_f64::shape::Polyline;

/// Why a list of points is not a usable outline.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OutlineError {
    /// Fewer than three distinct points.
    #[error("an outline needs at least 3 distinct points, got {0}")]
    TooFewPoints(usize),
    /// A coordinate is NaN or infinite.
    #[error("point {0} is not finite")]
    NotFinite(usize),
    /// Two edges cross.
    #[error("the outline crosses itself: edge {0} meets edge {1}")]
    SelfIntersecting(usize, usize),
    /// The enclosed area is zero.
    #[error("the outline encloses no area")]
    ZeroArea,
    /// The convex hull could not be computed.
    #[error("the convex hull of the outline could not be computed (degenerate points)")]
    Hull,
}

/// A closed, simple polygon, counter-clockwise (the last point joins the first).
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    points: Vec<Vec2>,
    /// The convex hull: indices into `points`, counter-clockwise (kept by
    /// moves, rotations and positive scalings).
    hull: Vec<usize>,
}

fn signed_area(p: &[Vec2]) -> Real {
    let n = p.len();
    0.5 * (0..n).map(|i| cross(p[i], p[(i + 1) % n])).sum::<Real>()
}

impl Outline {
    /// Checks and orients a polygon: at least three distinct points (a
    /// repeated closing point is dropped), finite, simple (no two edges
    /// cross), with area.
    pub fn new(points: Vec<Vec2>) -> Result<Outline, OutlineError> {
        let mut p: Vec<Vec2> = Vec::with_capacity(points.len());
        for (k, q) in points.iter().enumerate() {
            if !(q.x.is_finite() && q.y.is_finite()) {
                return Err(OutlineError::NotFinite(k));
            }
            if p.last() != Some(q) {
                p.push(*q);
            }
        }
        while p.len() > 1 && p.first() == p.last() {
            p.pop();
        }
        if p.len() < 3 {
            return Err(OutlineError::TooFewPoints(p.len()));
        }
        // Every test on coordinates of unit size: tolerances are relative.
        let mut unit = simple::unit_size(&p).ok_or(OutlineError::ZeroArea)?;
        if let Some((i, j)) = simple::first_crossing(&unit) {
            return Err(OutlineError::SelfIntersecting(i, j));
        }
        let a = signed_area(&unit);
        if a.abs() <= 1e-12 {
            return Err(OutlineError::ZeroArea);
        }
        if a < 0.0 {
            p.reverse();
            unit.reverse();
        }
        // parry's hull on the unit-size points, so that no square overflows;
        // a panic in it is an error of this outline, not a crash.
        let pts: Vec<Point<Real>> = unit.iter().map(|v| Point::from(*v)).collect();
        let hull = std::panic::catch_unwind(|| parry2d_f64::transformation::convex_hull_idx(&pts))
            .map_err(|_| OutlineError::Hull)?;
        if hull.len() < 3 {
            return Err(OutlineError::Hull);
        }
        Ok(Outline { points: p, hull })
    }

    /// The vertices, counter-clockwise.
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }

    /// Enclosed area.
    pub fn area(&self) -> Real {
        signed_area(&self.points)
    }

    /// Area centroid.
    pub fn centroid(&self) -> Vec2 {
        let p = &self.points;
        let n = p.len();
        let mut c = Vec2::zeros();
        for i in 0..n {
            let (a, b) = (p[i], p[(i + 1) % n]);
            c += (a + b) * cross(a, b);
        }
        c / (6.0 * self.area())
    }

    /// Polar second moment of area about the centroid.
    pub fn polar_moment(&self) -> Real {
        let c = self.centroid();
        let p: Vec<Vec2> = self.points.iter().map(|q| q - c).collect();
        let n = p.len();
        let mut j = 0.0;
        for i in 0..n {
            let (a, b) = (p[i], p[(i + 1) % n]);
            j += cross(a, b) * (a.norm_squared() + a.dot(&b) + b.norm_squared());
        }
        j / 12.0
    }

    /// Perimeter.
    pub fn perimeter(&self) -> Real {
        let p = &self.points;
        (0..p.len())
            .map(|i| (p[(i + 1) % p.len()] - p[i]).norm())
            .sum()
    }

    /// The same shape scaled to unit area, its centroid at the origin.
    pub fn normalized(&self) -> Outline {
        let c = self.centroid();
        let s = 1.0 / self.area().sqrt();
        Outline {
            points: self.points.iter().map(|q| (q - c) * s).collect(),
            hull: self.hull.clone(),
        }
    }

    /// Transformed copy: scaled by `s`, then rotated by `theta`, then moved by `t`.
    pub fn transformed(&self, s: Real, theta: Real, t: Vec2) -> Outline {
        let (sn, cs) = theta.sin_cos();
        Outline {
            points: self
                .points
                .iter()
                .map(|q| t + s * Vec2::new(cs * q.x - sn * q.y, sn * q.x + cs * q.y))
                .collect(),
            hull: self.hull.clone(),
        }
    }

    /// `n` points at equal arc length along the boundary, starting at the
    /// first vertex, counter-clockwise.
    pub fn resample(&self, n: usize) -> Vec<Vec2> {
        let p = &self.points;
        let m = p.len();
        let total = self.perimeter();
        let step = total / n as Real;
        let mut out = Vec::with_capacity(n);
        let (mut edge, mut along) = (0usize, 0.0);
        for k in 0..n {
            let target = k as Real * step;
            loop {
                let len = (p[(edge + 1) % m] - p[edge]).norm();
                if along + len >= target || edge == m - 1 {
                    let t = if len > 0.0 {
                        ((target - along) / len).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    out.push(p[edge] + t * (p[(edge + 1) % m] - p[edge]));
                    break;
                }
                along += len;
                edge += 1;
            }
        }
        out
    }

    /// Whether `q` is inside.
    pub fn contains(&self, q: Vec2) -> bool {
        let poly: Vec<Point<Real>> = self.points.iter().map(|v| Point::from(*v)).collect();
        parry2d_f64::utils::point_in_poly2d(&Point::from(q), &poly)
    }

    /// The boundary as a query structure (distance, containment).
    pub fn boundary(&self) -> Boundary {
        let n = self.points.len() as u32;
        let vertices: Vec<Point<Real>> = self.points.iter().map(|v| Point::from(*v)).collect();
        let indices = (0..n).map(|i| [i, (i + 1) % n]).collect();
        Boundary {
            line: Polyline::new(vertices.clone(), Some(indices)),
            bands: (vertices.len() > BANDED_FROM).then(|| Bands::of(&vertices)),
            poly: vertices,
        }
    }

    /// The convex hull, counter-clockwise.
    pub fn convex_hull(&self) -> Vec<Vec2> {
        self.hull.iter().map(|&i| self.points[i]).collect()
    }

    /// Area of the convex hull.
    pub fn convex_hull_area(&self) -> Real {
        signed_area(&self.convex_hull()).abs()
    }

    /// Bounding box `(min, max)`.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        let mut lo = Vec2::repeat(Real::INFINITY);
        let mut hi = Vec2::repeat(Real::NEG_INFINITY);
        for q in &self.points {
            lo = lo.inf(q);
            hi = hi.sup(q);
        }
        (lo, hi)
    }
}

/// An outline's boundary prepared for many point queries.
pub struct Boundary {
    line: Polyline,
    poly: Vec<Point<Real>>,
    /// For long outlines: the edges by horizontal band.
    bands: Option<Bands>,
}

/// Outlines longer than this answer containment from [`Bands`] (parry's
/// test visits every edge per query: an outline of 10⁵ points took ~50 s
/// to fit). Shorter ones, the whole shape library among them, keep
/// parry's test, so their fits do not change.
pub const BANDED_FROM: usize = 1024;

/// The edges of a polygon sorted into horizontal bands, so that a
/// crossing-number test of a point visits only the edges of its band.
struct Bands {
    y0: Real,
    height: Real,
    edges: Vec<Vec<u32>>,
}

impl Bands {
    fn of(poly: &[Point<Real>]) -> Bands {
        let n = poly.len();
        let (lo, hi) = poly
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), p| {
                (a.min(p.y), b.max(p.y))
            });
        let count = (n / 8).clamp(1, 8192);
        let height = ((hi - lo) / count as Real).max(Real::MIN_POSITIVE);
        let band = |y: Real| (((y - lo) / height) as usize).min(count - 1);
        let mut edges = vec![Vec::new(); count];
        for k in 0..n {
            let (a, b) = (poly[k].y, poly[(k + 1) % n].y);
            for e in &mut edges[band(a.min(b))..=band(a.max(b))] {
                e.push(k as u32);
            }
        }
        Bands {
            y0: lo,
            height,
            edges,
        }
    }

    /// Even-odd crossings of the ray from `q` towards +x.
    fn contains(&self, poly: &[Point<Real>], q: Vec2) -> bool {
        let n = poly.len();
        let k = (q.y - self.y0) / self.height;
        if !(k >= 0.0 && k < self.edges.len() as Real + 1.0) {
            return false;
        }
        let band = &self.edges[(k as usize).min(self.edges.len() - 1)];
        let mut inside = false;
        for &e in band {
            let (a, b) = (poly[e as usize], poly[(e as usize + 1) % n]);
            if (a.y > q.y) != (b.y > q.y) {
                let x = a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if q.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }
}

impl Boundary {
    /// Distance from `q` to the boundary (positive inside and outside).
    pub fn distance(&self, q: Vec2) -> Real {
        self.line.distance_to_local_point(&Point::from(q), false)
    }

    /// Whether `q` is inside.
    pub fn contains(&self, q: Vec2) -> bool {
        match &self.bands {
            Some(b) => b.contains(&self.poly, q),
            None => parry2d_f64::utils::point_in_poly2d(&Point::from(q), &self.poly),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The banded containment of a long outline answers as parry's test,
    /// inside, outside and around a concave star.
    #[test]
    fn banded_containment_is_parrys() {
        let n = 5000;
        let star: Vec<Vec2> = (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as Real / n as Real;
                let r = 1.0 + 0.4 * (7.0 * t).sin() + 0.02 * (173.0 * t).cos();
                Vec2::new(r * t.cos(), 0.6 * r * t.sin())
            })
            .collect();
        let o = Outline::new(star).unwrap();
        let b = o.boundary();
        assert!(b.bands.is_some(), "{n} points are banded");
        let poly = &b.poly;
        let mut disagree = 0;
        for i in 0..200 {
            for j in 0..200 {
                let q = Vec2::new(
                    -1.6 + 3.2 * i as Real / 199.0,
                    -1.0 + 2.0 * j as Real / 199.0,
                );
                let parry = parry2d_f64::utils::point_in_poly2d(&Point::from(q), poly);
                disagree += (b.contains(q) != parry) as u32;
            }
        }
        assert_eq!(disagree, 0, "of 40,000 points");
    }

    #[test]
    fn square_geometry_and_validation() {
        let sq = Outline::new(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 2.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(2.0, 0.0),
        ])
        .unwrap();
        assert!(
            (sq.area() - 4.0).abs() < 1e-12,
            "oriented counter-clockwise"
        );
        assert!((sq.centroid() - Vec2::new(1.0, 1.0)).norm() < 1e-12);
        assert!((sq.polar_moment() - 4.0 * 8.0 / 12.0).abs() < 1e-12);
        let b = sq.boundary();
        assert!((b.distance(Vec2::new(1.0, 0.5)) - 0.5).abs() < 1e-12);
        assert!(b.contains(Vec2::new(1.0, 1.0)) && !b.contains(Vec2::new(3.0, 1.0)));
        let r = sq.resample(8);
        assert_eq!(r.len(), 8);
        assert!((sq.normalized().area() - 1.0).abs() < 1e-12);
        let bow = Outline::new(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 1.0),
        ]);
        assert!(matches!(bow, Err(OutlineError::SelfIntersecting(..))));
        assert!(matches!(
            Outline::new(vec![Vec2::zeros(), Vec2::x()]),
            Err(OutlineError::TooFewPoints(2))
        ));
    }
}
