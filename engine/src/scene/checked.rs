//! Field validators used while deserializing scene files, so an out-of-domain value is
//! reported at its own line and column with its field path.
//!
//! The components' `Deserialize` derives name these with `#[serde(deserialize_with = ..)]`
//! on each checked field: serde wraps the field's value in a per-field newtype, so an error
//! is raised while the parser stands at that value (a `try_from` on the whole struct would
//! report the struct's end instead). Vectors are read as `[f32; N]`, i.e. written as RON
//! tuples `(x, y, z)` exactly as before the components carried the file format.

use glam::{Vec2, Vec3, Vec4};
use serde::de::Error;
use serde::{Deserialize, Deserializer};

fn finite_or_err<E: Error>(x: f32, what: &str) -> Result<f32, E> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(E::custom(format!(
            "{what} must be a finite number (got {x})"
        )))
    }
}

/// Any finite f32.
pub fn finite<'de, D: Deserializer<'de>>(d: D) -> Result<f32, D::Error> {
    finite_or_err(f32::deserialize(d)?, "value")
}

/// A finite f32 `>= 0`.
pub fn non_negative<'de, D: Deserializer<'de>>(d: D) -> Result<f32, D::Error> {
    let x = finite_or_err(f32::deserialize(d)?, "value")?;
    if x < 0.0 {
        return Err(D::Error::custom(format!("must be >= 0 (got {x})")));
    }
    Ok(x)
}

/// A finite f32 `> 0`.
pub fn positive<'de, D: Deserializer<'de>>(d: D) -> Result<f32, D::Error> {
    let x = finite_or_err(f32::deserialize(d)?, "value")?;
    if x <= 0.0 {
        return Err(D::Error::custom(format!("must be > 0 (got {x})")));
    }
    Ok(x)
}

/// A cone angle in radians, `0..=pi`.
pub fn cone_angle<'de, D: Deserializer<'de>>(d: D) -> Result<f32, D::Error> {
    let x = finite_or_err(f32::deserialize(d)?, "angle")?;
    if !(0.0..=std::f32::consts::PI).contains(&x) {
        return Err(D::Error::custom(format!(
            "cone angle must be in 0..=pi radians (got {x})"
        )));
    }
    Ok(x)
}

fn all_finite<E: Error, const N: usize>(v: [f32; N]) -> Result<[f32; N], E> {
    for x in v {
        finite_or_err::<E>(x, "every component")?;
    }
    Ok(v)
}

/// Three finite components.
pub fn finite3<'de, D: Deserializer<'de>>(d: D) -> Result<[f32; 3], D::Error> {
    all_finite(<[f32; 3]>::deserialize(d)?)
}

/// Four finite components (colours: unbounded but finite).
pub fn finite4<'de, D: Deserializer<'de>>(d: D) -> Result<[f32; 4], D::Error> {
    all_finite(<[f32; 4]>::deserialize(d)?)
}

/// A 4x4 matrix of 16 finite elements `_11 .. _44`.
pub fn matrix<'de, D: Deserializer<'de>>(d: D) -> Result<[f32; 16], D::Error> {
    let v = Vec::<f32>::deserialize(d)?;
    let m: [f32; 16] = v.as_slice().try_into().map_err(|_| {
        D::Error::custom(format!(
            "a matrix has 16 elements _11.._44 (got {})",
            v.len()
        ))
    })?;
    all_finite(m)
}

/// Optional four finite components.
pub fn finite4_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f32; 4]>, D::Error> {
    Option::<[f32; 4]>::deserialize(d)?
        .map(all_finite)
        .transpose()
}

/// Two finite floats.
pub fn finite2<'de, D: Deserializer<'de>>(d: D) -> Result<[f32; 2], D::Error> {
    all_finite(<[f32; 2]>::deserialize(d)?)
}

/// A `Vec2` of two finite components, written `(x, y)`.
pub fn finite_vec2<'de, D: Deserializer<'de>>(d: D) -> Result<Vec2, D::Error> {
    finite2(d).map(Vec2::from_array)
}

/// A `Vec3` of three finite components, written `(x, y, z)`.
pub fn finite_vec3<'de, D: Deserializer<'de>>(d: D) -> Result<Vec3, D::Error> {
    finite3(d).map(Vec3::from_array)
}

/// A `Vec4` of four finite components, written `(x, y, z, w)` (colours: `(r, g, b, a)`).
pub fn finite_vec4<'de, D: Deserializer<'de>>(d: D) -> Result<Vec4, D::Error> {
    finite4(d).map(Vec4::from_array)
}

/// A finite RGBA colour with every channel in [0, 1] (a D3DCOLOR render state).
pub fn unit_vec4<'de, D: Deserializer<'de>>(d: D) -> Result<Vec4, D::Error> {
    let v = finite4(d)?;
    if v.iter().any(|c| !(0.0..=1.0).contains(c)) {
        return Err(D::Error::custom(format!(
            "{v:?} has a channel outside [0, 1] (a D3DCOLOR)"
        )));
    }
    Ok(Vec4::from_array(v))
}

/// An optional image size `(width, height)` in pixels, each side at least 1.
pub fn size_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<(u32, u32)>, D::Error> {
    let size = Option::<(u32, u32)>::deserialize(d)?;
    if let Some((w, h)) = size {
        if w == 0 || h == 0 {
            return Err(D::Error::custom(format!(
                "each side must be at least 1 pixel (got {w}x{h})"
            )));
        }
    }
    Ok(size)
}

/// A scene time in seconds: finite and within [`crate::Time::MAX_SECONDS`] of 0.
pub fn time<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let x = f64::deserialize(d)?;
    crate::scene::Time::check_seconds(x).map_err(|e| D::Error::custom(e.to_string()))
}
