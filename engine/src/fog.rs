//! D3D9 fog (game-facing, no wgpu types): the fog modes of `D3DRS_FOGVERTEXMODE` and
//! `D3DRS_FOGTABLEMODE`, and which fog a frame's states and projection select
//! ([`FogSource::of`]). The states themselves are render states (`RenderStates::fog_*`).
//! Fog is applied after the texture stages and the specular add:
//! `rgb = f rgb + (1 - f) FOGCOLOR.rgb`, `f` clamped to [0, 1], alpha unchanged. The WGSL is
//! `render/shaders/fog.wgsl`; its f64 mirror `reference::fog`.

use glam::Mat4;
use serde::{Deserialize, Serialize};

/// `D3DFOGMODE`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FogMode {
    /// `D3DFOG_NONE` (default).
    #[default]
    None,
    /// `D3DFOG_EXP`: `f = exp(-density d)`.
    Exp,
    /// `D3DFOG_EXP2`: `f = exp(-(density d)^2)`.
    Exp2,
    /// `D3DFOG_LINEAR`: `f = (end - d) / (end - start)`.
    Linear,
}

impl FogMode {
    /// Its `D3DFOGMODE` value (0..=3), also its code in the shaders.
    pub fn code(self) -> u32 {
        match self {
            FogMode::None => 0,
            FogMode::Exp => 1,
            FogMode::Exp2 => 2,
            FogMode::Linear => 3,
        }
    }
}

/// LINEAR's scale `1 / (end - start)`, computed in f64 and clamped to f32's range; 0 when
/// FOGSTART == FOGEND (or their difference is below f32's smallest normal): the fog
/// shader's signal for D3D9's special case, and no inf / inf or 0 / 0 on the GPU.
pub fn linear_scale(start: f32, end: f32) -> f32 {
    let d = f64::from(end) - f64::from(start);
    if d.abs() < f64::from(f32::MIN_POSITIVE) {
        0.0
    } else {
        (1.0 / d).clamp(-f64::from(f32::MAX), f64::from(f32::MAX)) as f32
    }
}

/// Which fog a draw computes: the specialisation key of the fog code.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum FogSource {
    /// FOGENABLE off: no fog code at all.
    #[default]
    Off,
    /// FOGENABLE on, both modes NONE: `f` is the specular colour's alpha (Wine's
    /// `test_fog_interpolation`).
    Specular,
    /// Vertex fog (FOGVERTEXMODE, FOGTABLEMODE NONE): per vertex from the camera-space
    /// `|z|`, or the distance to the eye with RANGEFOGENABLE (`range`), then interpolated
    /// (with FLAT shading too).
    Vertex {
        /// The mode (not NONE).
        mode: FogMode,
        /// RANGEFOGENABLE.
        range: bool,
    },
    /// Table (pixel) fog (FOGTABLEMODE, which overrides the vertex mode): per pixel from the
    /// depth z when the projection is affine in w (`_14 = _24 = _34 = 0`, `_44 = 1`), else
    /// from the clip w (Wine's `fog_test` part 4b; MS "Pixel Fog (Direct3D 9)").
    Table {
        /// The mode (not NONE).
        mode: FogMode,
        /// From w (else from z).
        w: bool,
    },
    /// Table fog of pre-transformed (`D3DFVF_XYZRHW`) vertices: from the vertex z as given
    /// (not w = 1/rhw, independent of ZENABLE), interpolated (Wine's `test_table_fog_zw`,
    /// wined3d's fog coordinate `ec_pos.z`).
    ScreenZ {
        /// The mode (not NONE).
        mode: FogMode,
    },
    /// Vertex fog after a vertex shader: `f` is the shader's oFog, saturated per vertex and
    /// interpolated (FOGVERTEXMODE and FOGSTART / FOGEND do not apply; 0, fully fogged,
    /// when the shader does not write oFog).
    Shader,
}

impl FogSource {
    /// The fog of a frame with `states`-style fog settings and `clip_from_view` (glam
    /// columns: D3D9's `_14, _24, _34, _44` are its row 3).
    pub fn of(
        enable: bool,
        vertex_mode: FogMode,
        table_mode: FogMode,
        range: bool,
        clip_from_view: &Mat4,
    ) -> FogSource {
        if !enable {
            return FogSource::Off;
        }
        if table_mode != FogMode::None {
            let r = clip_from_view.row(3);
            let affine = r.x == 0.0 && r.y == 0.0 && r.z == 0.0 && r.w == 1.0;
            return FogSource::Table {
                mode: table_mode,
                w: !affine,
            };
        }
        if vertex_mode != FogMode::None {
            return FogSource::Vertex {
                mode: vertex_mode,
                range,
            };
        }
        FogSource::Specular
    }

    /// Whether the vertex stage outputs a fog varying (vertex fog or the specular alpha,
    /// the factor; the screen z of [`FogSource::ScreenZ`]): interpolated, never flat.
    pub fn per_vertex(self) -> bool {
        matches!(
            self,
            FogSource::Vertex { .. }
                | FogSource::Specular
                | FogSource::ScreenZ { .. }
                | FogSource::Shader
        )
    }

    /// The fog of a vertex shader's draws under this frame fog (Wine's
    /// `fog_with_shader_test`): vertex fog, whatever FOGVERTEXMODE says (NONE included), is
    /// the shader's oFog ([`FogSource::Shader`]); table fog ignores oFog and is per pixel
    /// from the depth z (oPos.z / oPos.w), never w: the camera's projection does not
    /// describe the shader's oPos.
    pub fn vertex_shader(self) -> FogSource {
        match self {
            FogSource::Vertex { .. } | FogSource::Specular => FogSource::Shader,
            FogSource::Table { mode, .. } => FogSource::Table { mode, w: false },
            other => other,
        }
    }

    /// The fog of pre-transformed (`D3DFVF_XYZRHW`) vertices under this frame fog: vertex
    /// modes read the specular alpha (FOGSTART / FOGEND ignored: `fog_test` part 2), table
    /// modes the vertex z ([`FogSource::ScreenZ`]: `test_table_fog_zw`).
    pub fn pretransformed(self) -> FogSource {
        match self {
            FogSource::Vertex { .. } => FogSource::Specular,
            FogSource::Table { mode, .. } => FogSource::ScreenZ { mode },
            other => other,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fog_source_follows_d3d9s_rules() {
        let persp = Mat4::perspective_lh(1.0, 1.0, 0.1, 100.0);
        let affine = Mat4::from_translation(glam::Vec3::new(0.0, 0.0, -1.0));
        let (n, e, l) = (FogMode::None, FogMode::Exp, FogMode::Linear);
        assert_eq!(FogSource::of(false, l, l, true, &persp), FogSource::Off);
        assert_eq!(
            FogSource::of(true, n, n, false, &persp),
            FogSource::Specular
        );
        let v = FogSource::of(true, e, n, true, &persp);
        assert_eq!(
            v,
            FogSource::Vertex {
                mode: e,
                range: true
            }
        );
        // table overrides vertex; w under a perspective projection, z under an affine one
        assert_eq!(
            FogSource::of(true, e, l, true, &persp),
            FogSource::Table { mode: l, w: true }
        );
        assert_eq!(
            FogSource::of(true, n, l, false, &affine),
            FogSource::Table { mode: l, w: false }
        );
        // pre-transformed vertices: vertex fog from the specular alpha, table fog from z
        assert_eq!(v.pretransformed(), FogSource::Specular);
        assert_eq!(
            FogSource::Table { mode: l, w: true }.pretransformed(),
            FogSource::ScreenZ { mode: l }
        );
        assert_eq!(FogSource::Off.pretransformed(), FogSource::Off);
        // a vertex shader: oFog whatever the vertex mode, table fog from z
        assert_eq!(v.vertex_shader(), FogSource::Shader);
        assert_eq!(FogSource::Specular.vertex_shader(), FogSource::Shader);
        assert_eq!(
            FogSource::Table { mode: l, w: true }.vertex_shader(),
            FogSource::Table { mode: l, w: false }
        );
        assert_eq!(FogSource::Off.vertex_shader(), FogSource::Off);
        assert_eq!(linear_scale(0.5, 0.5), 0.0);
        assert_eq!(linear_scale(0.0, 4.0), 0.25);
        assert!(linear_scale(-3e38, 3e38).is_finite());
    }
}
