//! The fog code of a variant: the `FOG_*` constants `fog.wgsl` reads, the fog varying of
//! the vertex outputs and the fog factor's expression in the pixel stage, per
//! [`FogSource`]. A variant without fog gets `D3D9_FOG_KIND = 0` and nothing else.

use crate::fog::{FogMode, FogSource};

/// The `D3D9_FOG_KIND`, `D3D9_FOG_MODE`, `D3D9_FOG_RANGE` and `D3D9_FOG_W` constants of `fog.wgsl`.
pub fn fog_constants(fog: FogSource) -> String {
    let (kind, mode, range, w) = match fog {
        FogSource::Off => (0, FogMode::None, false, false),
        FogSource::Specular => (1, FogMode::None, false, false),
        FogSource::Vertex { mode, range } => (2, mode, range, false),
        FogSource::Table { mode, w } => (3, mode, false, w),
        FogSource::ScreenZ { mode } => (4, mode, false, false),
        FogSource::Shader => (5, FogMode::None, false, false),
    };
    format!(
        "\n// this variant's fog ({fog:?})\nconst D3D9_FOG_KIND: u32 = {kind}u;\nconst D3D9_FOG_MODE: u32 = {}u;\n\
         const D3D9_FOG_RANGE: bool = {range};\nconst D3D9_FOG_W: bool = {w};\n",
        mode.code()
    )
}

/// The fog varying of the vertex outputs at `location` (perspective-interpolated whatever
/// SHADEMODE says: Wine's `test_fog_interpolation`), empty without one.
pub fn fog_field(fog: FogSource, location: u32) -> String {
    if fog.per_vertex() {
        format!("    @location({location}) @interpolate(perspective, center) fog: f32,\n")
    } else {
        String::new()
    }
}

/// The constructor argument filling [`fog_field`] (a leading comma; `eye` is the
/// camera-space position, the screen position of a pre-transformed vertex;
/// `specular_alpha` the vertex's specular alpha).
pub fn fog_arg(fog: FogSource, specular_alpha: &str) -> String {
    match fog {
        FogSource::Vertex { .. } => ", d3d9_vertex_fog(eye)".to_string(),
        FogSource::ScreenZ { .. } => ", eye.z".to_string(),
        FogSource::Specular => format!(", {specular_alpha}"),
        // a vertex shader's oFog (`v`: its outputs in templates/shaded.wgsl)
        FogSource::Shader => ", saturate(v.fog)".to_string(),
        _ => String::new(),
    }
}

/// The fog factor in the pixel stage (an interpolated factor saturated again: the
/// interpolation of factors in [0, 1] may round just outside).
pub fn fog_expr(fog: FogSource) -> &'static str {
    match fog {
        FogSource::Off => "1.0",
        FogSource::Specular | FogSource::Vertex { .. } | FogSource::Shader => "saturate(input.fog)",
        FogSource::Table { .. } => "d3d9_table_fog(input.position)",
        FogSource::ScreenZ { .. } => "d3d9_fog_factor(D3D9_FOG_MODE, input.fog, true)",
    }
}

/// Every fog source a lit variant may have (a vertex shader's [`FogSource::Shader`] is
/// the vertex-shader kind's alone: `vs_asm` validates it): off, the specular alpha, each vertex mode with
/// and without RANGEFOGENABLE, each table mode from z, from w and from the screen z.
pub fn all_fog_sources() -> Vec<FogSource> {
    let modes = [FogMode::Exp, FogMode::Exp2, FogMode::Linear];
    let mut out = vec![FogSource::Off, FogSource::Specular];
    for mode in modes {
        for flag in [false, true] {
            out.push(FogSource::Vertex { mode, range: flag });
            out.push(FogSource::Table { mode, w: flag });
        }
        out.push(FogSource::ScreenZ { mode });
    }
    out
}
