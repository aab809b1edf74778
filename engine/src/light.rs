//! `Light`: a D3DLIGHT9 as an ECS component.

use glam::{Vec3, Vec4};
use serde::{Deserialize, Serialize};

use crate::scene::checked;

/// The three D3D9 light types (`D3DLIGHTTYPE`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum LightKind {
    /// `D3DLIGHT_POINT`: radiates from `position` in all directions, attenuated and ranged.
    Point,
    /// `D3DLIGHT_SPOT`: a point light restricted to a cone around `direction`.
    Spot,
    /// `D3DLIGHT_DIRECTIONAL` (D3D9's default): parallel rays along `direction`, no attenuation.
    #[default]
    Directional,
}

/// A D3D9 light (`D3DLIGHT9`), field for field.
///
/// Positions and directions are in **world space**; the renderer transforms them by the view
/// matrix into camera space, where D3D9 evaluates lighting. Colours are unbounded floats:
/// negative ("dark") lights and values above 1 are legal; only the lit vertex colours saturate.
///
/// This is also a scene file's light block (`lights: [(kind: Spot, range: 5.0, ..)]`): every
/// field may be omitted and takes its [`Default`] (D3D9's); each field is checked for its
/// domain where it is written (see [`crate::scene::checked`]); cross-field checks
/// (`theta <= phi`, a non-zero direction) run in the loader.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Light {
    /// Light type. Default: [`LightKind::Directional`].
    pub kind: LightKind,
    /// Diffuse colour `Ld` (r, g, b, a). Default: (1, 1, 1, 0), as D3D9's default light.
    #[serde(deserialize_with = "checked::finite_vec4")]
    pub diffuse: Vec4,
    /// Specular colour `Ls`. Default: 0.
    #[serde(deserialize_with = "checked::finite_vec4")]
    pub specular: Vec4,
    /// Ambient colour `La`. Default: 0.
    #[serde(deserialize_with = "checked::finite_vec4")]
    pub ambient: Vec4,
    /// Position in world units (point and spot lights). Default: origin.
    #[serde(deserialize_with = "checked::finite_vec3")]
    pub position: Vec3,
    /// Direction the light points in, world space (spot and directional lights; need not be
    /// unit length, must not be zero). Default: (0, 0, 1).
    #[serde(deserialize_with = "checked::finite_vec3")]
    pub direction: Vec3,
    /// Distance in camera-space units beyond which the light has no effect, `0..`.
    /// A vertex at exactly `range` is still lit. Default: 0 (lights nothing: a load warning).
    #[serde(deserialize_with = "checked::non_negative")]
    pub range: f32,
    /// Spot falloff exponent between the inner and outer cone, any finite value (negative
    /// values give a spot factor above 1 that is clamped to 1, as DXVK). Default: 0.
    #[serde(deserialize_with = "checked::finite")]
    pub falloff: f32,
    /// Constant attenuation `att0`, `0..`. Default: 0.
    #[serde(deserialize_with = "checked::non_negative")]
    pub attenuation0: f32,
    /// Linear attenuation `att1` (per unit distance), `0..`. Default: 0.
    #[serde(deserialize_with = "checked::non_negative")]
    pub attenuation1: f32,
    /// Quadratic attenuation `att2` (per squared unit distance), `0..`. Default: 0.
    #[serde(deserialize_with = "checked::non_negative")]
    pub attenuation2: f32,
    /// Umbra (inner cone) FULL angle in radians, `0..=phi`. Default: 0.
    #[serde(deserialize_with = "checked::cone_angle")]
    pub theta: f32,
    /// Penumbra (outer cone) FULL angle in radians, `theta..=pi`. Default: 0.
    #[serde(deserialize_with = "checked::cone_angle")]
    pub phi: f32,
    /// It casts shadows (the engine's extension, `crate::shadow`: spot and directional
    /// lights; ignored for point lights). Default: off.
    #[serde(default)]
    pub casts_shadows: bool,
}

impl Light {
    /// D3D9's default diffuse colour for a light: (1, 1, 1, 0).
    pub const DEFAULT_DIFFUSE: Vec4 = Vec4::new(1.0, 1.0, 1.0, 0.0);
    /// D3D9's default light direction: +z, the way the default camera looks.
    pub const DEFAULT_DIRECTION: Vec3 = Vec3::Z;

    /// A directional light shining along `direction` with the given diffuse colour.
    pub fn directional(direction: Vec3, diffuse: Vec4) -> Self {
        Self {
            direction,
            diffuse,
            ..Self::default()
        }
    }

    /// A point light at `position` with range and attenuation (constant, linear, quadratic).
    pub fn point(position: Vec3, diffuse: Vec4, range: f32, attenuation: [f32; 3]) -> Self {
        Self {
            kind: LightKind::Point,
            position,
            diffuse,
            range,
            attenuation0: attenuation[0],
            attenuation1: attenuation[1],
            attenuation2: attenuation[2],
            ..Self::default()
        }
    }

    /// A spot light; `theta`/`phi` are full cone angles in radians.
    #[allow(clippy::too_many_arguments)] // reason: mirrors the D3DLIGHT9 spot parameters one to one
    pub fn spot(
        position: Vec3,
        direction: Vec3,
        diffuse: Vec4,
        range: f32,
        attenuation: [f32; 3],
        theta: f32,
        phi: f32,
        falloff: f32,
    ) -> Self {
        Self {
            kind: LightKind::Spot,
            direction,
            theta,
            phi,
            falloff,
            ..Self::point(position, diffuse, range, attenuation)
        }
    }
}

impl Default for Light {
    fn default() -> Self {
        Self {
            kind: LightKind::Directional,
            diffuse: Self::DEFAULT_DIFFUSE,
            specular: Vec4::ZERO,
            ambient: Vec4::ZERO,
            position: Vec3::ZERO,
            direction: Self::DEFAULT_DIRECTION,
            range: 0.0,
            falloff: 0.0,
            attenuation0: 0.0,
            attenuation1: 0.0,
            attenuation2: 0.0,
            theta: 0.0,
            phi: 0.0,
            casts_shadows: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The constructors set every D3DLIGHT9 member they take, field by field, and leave
    /// the rest at the defaults.
    #[test]
    fn the_constructors_fill_every_member_they_take() {
        let (p, d, c) = (
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(0.0, -1.0, 0.0),
            Vec4::ONE,
        );
        let point = Light::point(p, c, 7.0, [0.5, 0.25, 0.125]);
        let want = Light {
            kind: LightKind::Point,
            position: p,
            diffuse: c,
            range: 7.0,
            attenuation0: 0.5,
            attenuation1: 0.25,
            attenuation2: 0.125,
            ..Light::default()
        };
        assert_eq!(point, want);
        let spot = Light::spot(p, d, c, 7.0, [0.5, 0.25, 0.125], 0.5, 1.0, 2.0);
        assert_eq!(
            spot,
            Light {
                kind: LightKind::Spot,
                direction: d,
                theta: 0.5,
                phi: 1.0,
                falloff: 2.0,
                ..want
            }
        );
        let sun = Light::directional(d, c);
        assert_eq!(
            (sun.kind, sun.direction, sun.diffuse),
            (LightKind::Directional, d, c)
        );
    }
}
