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
    /// from the clip w (Wine's `test_table_fog_zw`).
    Table {
        /// The mode (not NONE).
        mode: FogMode,
        /// From w (else from z).
        w: bool,
    },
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

    /// Whether the vertex stage outputs a fog factor (vertex fog, or the specular alpha:
    /// both interpolated, never flat).
    pub fn per_vertex(self) -> bool {
        matches!(self, FogSource::Vertex { .. } | FogSource::Specular)
    }
}
