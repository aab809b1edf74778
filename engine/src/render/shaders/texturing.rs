//! The texture stages' WGSL, generated per [`Texturing`]: for each stage of the layout a
//! texture and sampler binding in group 1 (bindings `2s`, `2s + 1`), its interpolated
//! texture coordinates in the vertex outputs, and `sample_stage{s}`: wgpu's sampler
//! (`textureSampleGrad`, with MIPMAPLODBIAS applied as a 2^bias scale of the derivatives,
//! which adds exactly `bias` to the LOD) or the manual sampler of `sampling.wgsl` (BORDER
//! with any colour, MIRRORONCE). Untextured variants get none of it: their placeholders
//! become empty, so their code is what it was before textures existed.

use std::fmt::Write;

use crate::render::frame::texture_sets::Texturing;

/// Most texture stages a layout binds (D3D9's 8).
pub const MAX_STAGES: u8 = crate::sampler::MAX_TEXTURE_STAGES as u8;

/// The vertex-output fields of the stages' texture coordinates (`texcoord{s}` from
/// location `first`), and with `instance` a flat `tex_instance` after them.
pub fn texcoord_fields(t: Texturing, first: u32, instance: bool) -> String {
    let mut out = String::new();
    for s in 0..t.stages as u32 {
        let _ = writeln!(
            out,
            "    @location({}) @interpolate(perspective, center) texcoord{s}: vec4<f32>,",
            first + s
        );
    }
    if instance && t.reads_blocks() {
        let _ = writeln!(
            out,
            "    @location({}) @interpolate(flat) tex_instance: u32,",
            first + t.stages as u32
        );
    }
    out
}

/// The constructor arguments that fill [`texcoord_fields`] (each with a leading comma;
/// `eye` and `n` are the camera-space position and normal in the caller).
pub fn texcoord_args(t: Texturing, instance: bool) -> String {
    let mut out = String::new();
    for s in 0..t.stages {
        let _ = write!(out, ", stage{s}_coords(input, eye, n)");
    }
    if instance && t.reads_blocks() {
        out.push_str(", input.instance");
    }
    out
}

/// [`texcoord_args`] of a vertex-shader program (`templates/shaded.wgsl`): stage s reads
/// oT[s] as the shader wrote it (TEXCOORDINDEX stays at its default with a vertex shader,
/// and neither COUNT nor the matrix applies: D3D9 divides by w under every PROJECTED flag,
/// COUNT3 | PROJECTED included; Wine's `test_texture_transform_flags` and
/// `projected_textures_test`).
pub fn shaded_texcoord_args(t: Texturing) -> String {
    let mut out = String::new();
    for s in 0..t.stages {
        let _ = write!(out, ", v.tex[{s}]");
    }
    if t.reads_blocks() {
        out.push_str(", input.instance");
    }
    out
}

/// The bindings, `stage{s}_coords` (vertex stage: its coordinate, `texcoord.wgsl`) and
/// `sample_stage{s}` (pixel stage) functions of every stage of the layout, each with the
/// stage's modes as constants.
pub fn stage_functions(t: Texturing) -> String {
    let mut out = String::new();
    for s in 0..t.stages {
        let manual = t.manual & (1 << s) != 0;
        let cube = t.cube & (1 << s) != 0;
        let code = u32::from(t.coords[s as usize]);
        let (generate, count, projected) = (code & 7, (code >> 3) & 7, code & 64 != 0);
        let _ = write!(
            out,
            "
@group(1) @binding({tb}) var stage{s}_texture: {texture_type};
@group(1) @binding({sb}) var stage{s}_sampler: sampler;

// Stage {s}'s coordinate (generation {generate}, count {count}, projected {projected}).
fn stage{s}_coords(input: VertexInput, eye: vec3<f32>, n: vec3<f32>) -> vec4<f32> {{
    let p = stage_params[instances[input.instance].stage_offset + {s}u];
    let c = source_texcoord(input, p.texcoord, {generate}u, eye, n);
    let dims = source_dims(input, p.texcoord, {generate}u);
    return transformed_texcoord(c, dims, p.transform, {count}u, {projected});
}}

// Stage {s}'s texel at `texcoord` ({how}).
fn sample_stage{s}(texcoord: vec4<f32>, instance: u32) -> vec4<f32> {{
    return sample_stage{s}_at(texcoord, vec2<f32>(0.0), instance);
}}

// Stage {s}'s texel at `texcoord` moved by `offset` after the projective divide (the
// previous stage's BUMPENVMAP).
fn sample_stage{s}_at(texcoord: vec4<f32>, offset: vec2<f32>, instance: u32) -> vec4<f32> {{
    var uv = projected_texcoord(texcoord, {projected}).{swizzle};
    uv = vec{n}<f32>(uv.xy + offset{rest});
    let ddx = dpdx(uv);
    let ddy = dpdy(uv);
    let p = stage_params[instances[instance].stage_offset + {s}u];
{body}}}
",
            tb = 2 * s as u32,
            texture_type = if cube {
                "texture_cube<f32>"
            } else {
                "texture_2d<f32>"
            },
            swizzle = if cube { "xyz" } else { "xy" },
            n = if cube { 3 } else { 2 },
            rest = if cube { ", uv.z" } else { "" },
            sb = 2 * s as u32 + 1,
            how = if manual {
                "manual sampler: sampling.wgsl"
            } else if cube {
                "a cube map, wgpu's sampler: the direction's face, always clamped"
            } else {
                "wgpu's sampler; MIPMAPLODBIAS as a 2^bias scale of the footprint"
            },
            body = if manual {
                let codes = t.manual_codes[s as usize];
                format!(
                    "    // the stage's address and filter modes as constants (the pipeline is specialised \
                     to them)\n    \
                     return sample_manual(stage{s}_texture, uv, ddx, ddy, p, {}u, {}u);\n",
                    codes & 0xfff,
                    codes >> 12
                )
            } else {
                format!(
                    "    let scale = exp2(p.size.w);\n    return textureSampleGrad(stage{s}_texture, \
                     stage{s}_sampler, uv, ddx * scale, ddy * scale);\n"
                )
            },
        );
    }
    out
}

/// `probe_texcoord0` / `probe_texcoord1` for the texture-coordinate probe: a bound
/// stage's vertex coordinates (a bound stage is in the layout), zeros for a stage without a
/// texture (as `reference::texcoord::texcoord_entity` has it).
pub fn texcoord_probes(t: Texturing) -> String {
    let mut out = String::new();
    for s in 0..2u8 {
        let body = if t.bound & (1 << s) != 0 {
            format!("stage{s}_coords(input, eye, n)")
        } else {
            "vec4<f32>(0.0)".to_string()
        };
        let _ = write!(
            out,
            "\nfn probe_texcoord{s}(input: VertexInput, eye: vec3<f32>, n: vec3<f32>) -> vec4<f32> {{\n    return {body};\n}}\n"
        );
    }
    out
}

/// The G-buffer's texture probes `texture_probe0` / `texture_probe1` (per-pixel variants of
/// lit programs): the stage's interpolated texture coordinates and its sampled value,
/// zeros where the stage is not bound (its coordinates still, when in the layout).
pub fn texture_probes(t: Texturing) -> String {
    let mut out = String::new();
    for s in 0..2u8 {
        // a bound stage is in the layout
        let body = if t.bound & (1 << s) != 0 {
            format!(
                "    return GBufferTargets(input.texcoord{s}, sample_stage{s}(input.texcoord{s}, \
                 input.instance));"
            )
        } else if s < t.stages {
            // a stage in the layout without a texture (a pixel shader reads its coordinate)
            format!("    return GBufferTargets(input.texcoord{s}, vec4<f32>(0.0));")
        } else {
            "    return GBufferTargets(vec4<f32>(0.0), vec4<f32>(0.0));".to_string()
        };
        let _ = write!(
            out,
            "\nfn texture_probe{s}(input: PixelVertex) -> GBufferTargets {{\n{body}\n}}\n"
        );
    }
    out
}
