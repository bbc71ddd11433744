//! Scalar and vector types shared by the whole engine, and the sign
//! conventions.
//!
//! * `Real = f64` everywhere in the physics.
//! * 2D vectors are nalgebra `Vector2<f64>`.
//! * Angles are counter-clockwise, in radians; a spin `omega > 0` turns
//!   counter-clockwise. The 2D cross product `a × b = a.x·b.y − a.y·b.x` is a
//!   scalar (the out-of-plane component).
//! * Stresses are **compression-positive**: a sample squeezed by its walls
//!   has positive wall stresses and a positive mean stress `p'`.

/// The floating-point type of all physics.
pub type Real = f64;
/// A 2D vector.
pub type Vec2 = nalgebra::Vector2<Real>;
/// A 2x2 matrix (stress tensors).
pub type Mat2 = nalgebra::Matrix2<Real>;

/// The scalar 2D cross product `a × b`.
#[inline(always)]
pub fn cross(a: Vec2, b: Vec2) -> Real {
    a.x * b.y - a.y * b.x
}

/// The velocity `ω × a` of a point at arm `a` on a body spinning at `w`.
#[inline(always)]
pub fn spin_velocity(w: Real, a: Vec2) -> Vec2 {
    Vec2::new(-w * a.y, w * a.x)
}

/// Rotates `a` by the angle whose cosine and sine are `(c, s)`.
#[inline(always)]
pub fn rotate(c: Real, s: Real, a: Vec2) -> Vec2 {
    Vec2::new(c * a.x - s * a.y, s * a.x + c * a.y)
}

/// The sign of `v` with `sign(0) = 0` (unlike `f64::signum`), as local
/// damping needs: a grain at rest gets no damping force.
#[inline(always)]
pub fn sign0(v: Real) -> Real {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Serde for measures that may be NaN (a void ratio with no window): NaN
/// is written as `null` (JSON has no NaN) and read back as NaN.
pub mod nan_as_null {
    use super::Real;
    use serde::{Deserialize, Deserializer, Serializer};

    /// Writes NaN as `null`.
    pub fn serialize<S: Serializer>(v: &Real, s: S) -> Result<S::Ok, S::Error> {
        if v.is_nan() {
            s.serialize_none()
        } else {
            s.serialize_f64(*v)
        }
    }

    /// Reads `null` as NaN.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Real, D::Error> {
        Ok(Option::<Real>::deserialize(d)?.unwrap_or(Real::NAN))
    }
}

/// Serde for a count that is whole for some uses and not for others (the
/// `cycles` of a stage result: unload/reload cycles of compaction, load
/// cycles N of cyclic shear): a whole value is written as an integer, any
/// other as a float; both read back.
pub mod whole_as_integer {
    use super::Real;
    use serde::{Deserialize, Deserializer, Serializer};

    /// Writes `3.0` as `3`, `6.95` as `6.95`.
    pub fn serialize<S: Serializer>(v: &Real, s: S) -> Result<S::Ok, S::Error> {
        if v.fract() == 0.0 && v.abs() < 9.0e15 {
            s.serialize_i64(*v as i64)
        } else {
            s.serialize_f64(*v)
        }
    }

    /// Reads an integer or a float.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Real, D::Error> {
        Real::deserialize(d)
    }
}
