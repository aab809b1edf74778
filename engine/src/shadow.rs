//! Shadow maps, the engine's extension of D3D9's lighting (D3D9 has no shadows):
//! [`ShadowSettings`] (a scene's `states: (shadows: (..))`), a light's
//! [`crate::Light::casts_shadows`] and an entity's [`ShadowFlags`] (game-facing, no wgpu
//! types).
//!
//! Where the shadow enters D3D9's equations: a light `k` that casts shadows has a shadow
//! factor `S_k` in [0, 1] at each pixel (1: lit), and its terms become
//! `Diffuse += Ld_k * (N.L_k) * Atten_k * Spot_k * S_k` and
//! `Specular += Ls_k * (N.H_k)^P * Atten_k * Spot_k * S_k`; its ambient term
//! `La_k * Atten_k * Spot_k` is not shadowed. A shadowed light is evaluated per pixel in
//! both lighting modes (a per-vertex shadow would smear across triangles): in per-vertex
//! mode, the lights without a shadow map are summed per vertex *unsaturated*, those sums are
//! interpolated, the shadowed lights' sums are added per pixel, and the colours are composed
//! and saturated once per pixel. With every light shadowed and nothing in shadow, that is
//! per-pixel mode exactly.
//!
//! Spot and directional lights cast shadows; point lights (cube shadow maps) do not yet
//! (their `casts_shadows` is ignored, with a scene warning).

use serde::{Deserialize, Serialize};

/// Most lights with a shadow map in one frame (the first in entity order get one).
pub const MAX_SHADOWED_LIGHTS: usize = 8;

/// The range of [`ShadowSettings::map_size`], texels per side.
pub const MAP_SIZES: std::ops::RangeInclusive<u32> = 64..=4096;

/// Widest spot cone a shadow map covers: 170 degrees (full angle). A wider penumbra `phi`
/// (up to pi) is clamped to this for the shadow frustum; what lies outside it is lit.
pub const MAX_SPOT_SHADOW_ANGLE: f32 = 170.0 * std::f32::consts::PI / 180.0;

/// How a shadow map is filtered.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ShadowFilter {
    /// One comparison sample with linear filtering: the adapter's 2x2 percentage-closer
    /// filter (bilinear weights of four compares).
    Hardware2x2,
    /// `size` x `size` comparison samples one texel apart (odd `size`, 1..=7), each the
    /// hardware 2x2, averaged: a box of (size + 1)^2 texels.
    Pcf {
        /// Samples per side (odd, 1..=7).
        size: u8,
    },
    /// Four hardware 2x2 samples at half-texel diagonals: a 3 x 3 tent filter from four
    /// fetches (the default: most of a 3 x 3 PCF's smoothing at under half its fetches).
    #[default]
    Tent4,
}

impl ShadowFilter {
    /// The comparison samples per lookup.
    pub fn taps(self) -> u32 {
        match self {
            ShadowFilter::Hardware2x2 => 1,
            ShadowFilter::Pcf { size } => u32::from(size) * u32::from(size),
            ShadowFilter::Tent4 => 4,
        }
    }

    /// The shader's code of the filter: 0 hardware, 1 tent, 2 + size for PCF.
    pub fn code(self) -> u32 {
        match self {
            ShadowFilter::Hardware2x2 => 0,
            ShadowFilter::Tent4 => 1,
            ShadowFilter::Pcf { size } => 2 + u32::from(size),
        }
    }
}

/// The scene's shadow-map settings (`states: (shadows: (..))` in a scene file).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShadowSettings {
    /// Texels per side of each light's map ([`MAP_SIZES`]). Default 1024.
    pub map_size: u32,
    /// Constant bias subtracted from a receiver's light-space depth before the compare,
    /// in the map's depth units (0..1 over the light's near..far; orthographic maps are
    /// linear). `0..=0.1`. Default 0.0005.
    pub depth_bias: f32,
    /// Receiver normal offset in shadow texels (the world-space size of one texel at the
    /// receiver, along its normal): the slope-scaled part of the bias, done in the shader so
    /// it holds on any adapter. `0..=8`. Default 1.5.
    pub normal_offset: f32,
    /// The filter.
    pub filter: ShadowFilter,
}

impl Default for ShadowSettings {
    fn default() -> Self {
        Self {
            map_size: 1024,
            depth_bias: 0.0005,
            normal_offset: 1.5,
            filter: ShadowFilter::default(),
        }
    }
}

/// A setting out of its range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("shadows.{field}: {message}")]
pub struct ShadowSettingsError {
    /// The field.
    pub field: &'static str,
    /// What is wrong.
    pub message: String,
}

impl ShadowSettings {
    /// Checks every field's range.
    pub fn check(&self) -> Result<(), ShadowSettingsError> {
        let fail = |field, message: String| Err(ShadowSettingsError { field, message });
        if !MAP_SIZES.contains(&self.map_size) {
            return fail(
                "map_size",
                format!("{} is outside 64..=4096 texels", self.map_size),
            );
        }
        if !(0.0..=0.1).contains(&self.depth_bias) {
            return fail(
                "depth_bias",
                format!("{} is outside 0..=0.1", self.depth_bias),
            );
        }
        if !(0.0..=8.0).contains(&self.normal_offset) {
            return fail(
                "normal_offset",
                format!("{} is outside 0..=8 texels", self.normal_offset),
            );
        }
        if let ShadowFilter::Pcf { size } = self.filter {
            if size % 2 == 0 || !(1..=7).contains(&size) {
                return fail("filter", format!("Pcf size {size} is not odd in 1..=7"));
            }
        }
        Ok(())
    }
}

/// An entity's part in shadowing (absent: both on).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShadowFlags {
    /// It is drawn into the shadow maps (with its own vertex program).
    pub casts_shadow: bool,
    /// Its lighting reads the shadow maps.
    pub receives_shadow: bool,
}

impl Default for ShadowFlags {
    fn default() -> Self {
        Self {
            casts_shadow: true,
            receives_shadow: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_are_checked_field_by_field() {
        assert!(ShadowSettings::default().check().is_ok());
        let bad = |s: ShadowSettings| s.check().unwrap_err().to_string();
        let d = ShadowSettings::default();
        assert!(bad(ShadowSettings { map_size: 32, ..d }).starts_with("shadows.map_size"));
        assert!(bad(ShadowSettings {
            depth_bias: f32::NAN,
            ..d
        })
        .starts_with("shadows.depth_bias"));
        assert!(bad(ShadowSettings {
            normal_offset: 9.0,
            ..d
        })
        .starts_with("shadows.normal_offset"));
        assert!(bad(ShadowSettings {
            filter: ShadowFilter::Pcf { size: 4 },
            ..d
        })
        .contains("not odd"));
        assert_eq!(ShadowFilter::Pcf { size: 5 }.taps(), 25);
    }
}
