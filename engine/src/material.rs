//! `Material`: a D3DMATERIAL9 as an ECS component, and where its colours come from.

use glam::Vec4;
use serde::{Deserialize, Serialize};

use crate::scene::checked;

/// A D3D9 material (`D3DMATERIAL9`). All colours default to (0, 0, 0, 0) and `power` to 0,
/// as the seed's parameter tables give; an all-zero material renders black (a load warning).
///
/// This is also an object's `material: (..)` block in a scene file: every field may be
/// omitted and takes its default; values are checked where they are written.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Material {
    /// Diffuse reflectance `Cd`; its alpha becomes the vertex alpha.
    #[serde(deserialize_with = "checked::finite_vec4")]
    pub diffuse: Vec4,
    /// Ambient reflectance `Ca`.
    #[serde(deserialize_with = "checked::finite_vec4")]
    pub ambient: Vec4,
    /// Specular reflectance `Cs`.
    #[serde(deserialize_with = "checked::finite_vec4")]
    pub specular: Vec4,
    /// Emitted colour `Ce`, added unlit.
    #[serde(deserialize_with = "checked::finite_vec4")]
    pub emissive: Vec4,
    /// Specular exponent `P`, `0..` (0 gives a specular factor of 1 wherever N.L > 0 and N.H > 0).
    #[serde(deserialize_with = "checked::non_negative")]
    pub power: f32,
}

impl Material {
    /// True when every colour is zero: with lighting on this draws black.
    pub fn is_black(&self) -> bool {
        self.diffuse == Vec4::ZERO
            && self.ambient == Vec4::ZERO
            && self.specular == Vec4::ZERO
            && self.emissive == Vec4::ZERO
    }
}

/// `D3DMATERIALCOLORSOURCE`: where a lighting input colour is taken from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum MaterialSource {
    /// `D3DMCS_MATERIAL`: the material's colour.
    #[default]
    Material,
    /// `D3DMCS_COLOR1`: the vertex diffuse colour (falls back to the material when absent).
    Color1,
    /// `D3DMCS_COLOR2`: the vertex specular colour (falls back to the material when absent).
    Color2,
}

impl MaterialSource {
    /// The source actually used for a mesh: `Material` when COLORVERTEX is off or the named
    /// vertex colour is absent (D3D9 semantics).
    pub fn resolve(self, color_vertex: bool, has_color1: bool, has_color2: bool) -> Self {
        match self {
            _ if !color_vertex => Self::Material,
            Self::Color1 if has_color1 => Self::Color1,
            Self::Color2 if has_color2 => Self::Color2,
            _ => Self::Material,
        }
    }

    /// Index used by the shaders: 0 material, 1 colour1, 2 colour2.
    pub fn index(self) -> u32 {
        match self {
            Self::Material => 0,
            Self::Color1 => 1,
            Self::Color2 => 2,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Black means all four colours zero: any one of them non-zero is not black.
    #[test]
    fn a_material_is_black_only_with_every_colour_zero() {
        assert!(Material::default().is_black());
        let c = Vec4::new(0.0, 0.0, 0.0, 0.5);
        for m in [
            Material {
                diffuse: c,
                ..Material::default()
            },
            Material {
                ambient: c,
                ..Material::default()
            },
            Material {
                specular: c,
                ..Material::default()
            },
            Material {
                emissive: c,
                ..Material::default()
            },
        ] {
            assert!(!m.is_black(), "{m:?}");
        }
    }
}
