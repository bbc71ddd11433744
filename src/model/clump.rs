//! Mass properties of a clump (a rigid union of overlapping disks): area,
//! centroid and polar moment of inertia, by the two models of docs/physics.md §1.
//!
//! The `exact` model integrates over the *union* of the disks with Green's
//! theorem along the boundary of the union, which is made of the arcs of each
//! circle that no other disk covers. Along each arc the integrands are
//! trigonometric polynomials of degree ≤ 4, integrated by 8-point
//! Gauss–Legendre on sub-arcs of at most π/8, so the result is exact to
//! round-off (far inside the 1e-4 of docs/physics.md §1).

use crate::math::{Real, Vec2};
use crate::params::MassModel;
use std::f64::consts::{PI, TAU};

/// One member disk of a clump, in the clump's own frame.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DiskShape {
    /// Centre in the clump frame (m).
    pub offset: Vec2,
    /// Radius (m).
    pub radius: Real,
}

/// Area moments of a plane region about the frame origin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AreaMoments {
    /// ∫ dA (m²).
    pub area: Real,
    /// ∫ (x, y) dA (m³).
    pub first: Vec2,
    /// ∫ (x² + y²) dA (m⁴), the polar second moment about the origin.
    pub polar: Real,
}

impl AreaMoments {
    /// The centroid.
    pub fn centroid(&self) -> Vec2 {
        self.first / self.area
    }
    /// The polar second moment about the centroid (m⁴).
    pub fn polar_about_centroid(&self) -> Real {
        self.polar - self.first.norm_squared() / self.area
    }
}

/// Mass properties of a clump, per unit thickness already multiplied in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Mass (kg).
    pub mass: Real,
    /// Centre of mass in the input frame (m).
    pub centroid: Vec2,
    /// Polar moment of inertia about the centre of mass (kg·m²).
    pub inertia: Real,
}

const GL_X: [Real; 8] = [
    -0.960_289_856_497_536_3,
    -0.796_666_477_413_626_7,
    -0.525_532_409_916_329,
    -0.183_434_642_495_649_8,
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GL_W: [Real; 8] = [
    0.101_228_536_290_376_26,
    0.222_381_034_453_374_47,
    0.313_706_645_877_887_3,
    0.362_683_783_378_362,
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_47,
    0.101_228_536_290_376_26,
];

/// Boundary integrals of Green's theorem along the arc `[a, b]` (radians,
/// counter-clockwise) of the circle `(c, r)`.
fn arc_moments(c: Vec2, r: Real, a: Real, b: Real) -> AreaMoments {
    let mut m = AreaMoments::default();
    let pieces = (((b - a) / (PI / 8.0)).ceil() as usize).max(1);
    let h = (b - a) / pieces as Real;
    for k in 0..pieces {
        let mid = a + (k as Real + 0.5) * h;
        for (x, w) in GL_X.iter().zip(GL_W.iter()) {
            let t = mid + 0.5 * h * x;
            let wt = 0.5 * h * w;
            let (s, co) = t.sin_cos();
            let px = c.x + r * co;
            let py = c.y + r * s;
            let dx = -r * s; // dx/dt
            let dy = r * co; // dy/dt
            m.area += wt * 0.5 * (px * dy - py * dx);
            m.first.x += wt * 0.5 * px * px * dy;
            m.first.y -= wt * 0.5 * py * py * dx;
            m.polar += wt * (px * px * px * dy - py * py * py * dx) / 3.0;
        }
    }
    m
}

/// The arcs `[a, b]` (a < b, within [0, 2π) after merging) of disk `i` that no
/// other disk covers.
fn free_arcs(disks: &[DiskShape], i: usize) -> Vec<(Real, Real)> {
    let di = disks[i];
    let mut covered: Vec<(Real, Real)> = Vec::new();
    for (j, dj) in disks.iter().enumerate() {
        if j == i {
            continue;
        }
        let d = (dj.offset - di.offset).norm();
        if d + di.radius <= dj.radius {
            // Disk i lies inside disk j; an identical pair keeps the first.
            let identical = d == 0.0 && di.radius == dj.radius;
            if !identical || j < i {
                return Vec::new();
            }
            continue;
        }
        if d + dj.radius <= di.radius || d >= di.radius + dj.radius {
            continue;
        }
        let cos_a = ((di.radius * di.radius + d * d - dj.radius * dj.radius)
            / (2.0 * di.radius * d))
            .clamp(-1.0, 1.0);
        let half = cos_a.acos();
        let phi = (dj.offset.y - di.offset.y).atan2(dj.offset.x - di.offset.x);
        let lo = (phi - half).rem_euclid(TAU);
        let hi = lo + 2.0 * half;
        if hi > TAU {
            covered.push((lo, TAU));
            covered.push((0.0, hi - TAU));
        } else {
            covered.push((lo, hi));
        }
    }
    covered.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut free = Vec::new();
    let mut at = 0.0;
    for (lo, hi) in covered {
        if lo > at {
            free.push((at, lo));
        }
        at = Real::max(at, hi);
    }
    if at < TAU {
        free.push((at, TAU));
    }
    free
}

/// Area moments of the union of `disks`, about the frame origin. A single
/// disk gets the closed form.
pub fn union_moments(disks: &[DiskShape]) -> AreaMoments {
    if let [d] = disks {
        let area = PI * d.radius * d.radius;
        return AreaMoments {
            area,
            first: area * d.offset,
            polar: area * (0.5 * d.radius * d.radius + d.offset.norm_squared()),
        };
    }
    let mut m = AreaMoments::default();
    for i in 0..disks.len() {
        for (a, b) in free_arcs(disks, i) {
            let arc = arc_moments(disks[i].offset, disks[i].radius, a, b);
            m.area += arc.area;
            m.first += arc.first;
            m.polar += arc.polar;
        }
    }
    m
}

/// Sum of the areas of the member disks (overlaps counted twice).
pub fn summed_disk_area(disks: &[DiskShape]) -> Real {
    disks.iter().map(|d| PI * d.radius * d.radius).sum()
}

/// Mass properties of a clump.
///
/// `true_area` is the grain's real area `A_p` (its outline's); `None` takes
/// the union of the disks. The exact model uses the union for mass,
/// centroid and inertia (the true area matters only for void ratios); the
/// paper model scales each disk's density by `A_p/ΣA_d` (Eq. 1).
pub fn mass_properties(
    disks: &[DiskShape],
    model: MassModel,
    density: Real,
    thickness: Real,
    true_area: Option<Real>,
) -> MassProperties {
    if let [d] = disks {
        // A round grain: both models agree, in closed form.
        let mass = density * thickness * true_area.unwrap_or(PI * d.radius * d.radius);
        return MassProperties {
            mass,
            centroid: d.offset,
            inertia: 0.5 * mass * d.radius * d.radius,
        };
    }
    match model {
        MassModel::Exact => {
            let m = union_moments(disks);
            let rho_t = density * thickness;
            MassProperties {
                mass: rho_t * m.area,
                centroid: m.centroid(),
                inertia: rho_t * m.polar_about_centroid(),
            }
        }
        MassModel::Paper => {
            let area_p = true_area.unwrap_or_else(|| union_moments(disks).area);
            let rho_d = density * area_p / summed_disk_area(disks);
            let disk_mass = |d: &DiskShape| rho_d * thickness * PI * d.radius * d.radius;
            let mass: Real = disks.iter().map(disk_mass).sum();
            let centroid = disks.iter().map(|d| disk_mass(d) * d.offset).sum::<Vec2>() / mass;
            let inertia = disks
                .iter()
                .map(|d| {
                    disk_mass(d)
                        * (0.5 * d.radius * d.radius + (d.offset - centroid).norm_squared())
                })
                .sum();
            MassProperties {
                mass,
                centroid,
                inertia,
            }
        }
    }
}

/// The paper's scaled mass of each member disk, `rho_d·A_d·t` with
/// `rho_d = rho·A_p/ΣA_d` — what the `disk` time-step mode uses.
pub fn paper_disk_masses(
    disks: &[DiskShape],
    density: Real,
    thickness: Real,
    true_area: Real,
) -> impl Iterator<Item = Real> + '_ {
    let rho_d = density * true_area / summed_disk_area(disks);
    disks
        .iter()
        .map(move |d| rho_d * thickness * PI * d.radius * d.radius)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disk(x: Real, y: Real, r: Real) -> DiskShape {
        DiskShape {
            offset: Vec2::new(x, y),
            radius: r,
        }
    }

    #[test]
    fn single_disk_is_exact() {
        let m = union_moments(&[disk(0.3, -0.2, 0.5)]);
        assert!((m.area - PI * 0.25).abs() < 1e-14);
        assert!((m.centroid() - Vec2::new(0.3, -0.2)).norm() < 1e-14);
        assert!((m.polar_about_centroid() - PI * 0.5f64.powi(4) / 2.0).abs() < 1e-14);
    }

    #[test]
    fn contained_and_identical_disks_count_once() {
        let one = union_moments(&[disk(0.0, 0.0, 1.0)]);
        let m = union_moments(&[
            disk(0.0, 0.0, 1.0),
            disk(0.0, 0.0, 1.0),
            disk(0.2, 0.1, 0.3),
        ]);
        assert!((m.area - one.area).abs() < 1e-13);
        assert!((m.polar - one.polar).abs() < 1e-13);
    }

    #[test]
    fn disjoint_disks_add() {
        let m = union_moments(&[disk(-2.0, 0.0, 1.0), disk(2.0, 0.0, 1.0)]);
        assert!((m.area - 2.0 * PI).abs() < 1e-13);
        // Parallel axis: 2·(π/2 + π·4) about the origin.
        assert!((m.polar - 2.0 * (PI / 2.0 + 4.0 * PI)).abs() < 1e-12);
    }
}
